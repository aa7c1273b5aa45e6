/* k_sad_stereo_u8_neon.c - the NEON path of k_sad_stereo_u8's prefilter,
 * cost sweep and choice (k_sad_stereo_u8_internal.h) for aarch64: 16
 * disparities per step as two registers of 8 u16 lanes, byte absolute
 * differences widened on the add; the same modulo-2^16 sums as the
 * portable C, so bit-identical.  Built for aarch64 only; the dispatcher
 * runs it for ctx->path == LRV_PATH_NEON. */
#include "k_sad_stereo_u8_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_NEON
#error "k_sad_stereo_u8_neon.c is built for aarch64 only (Makefile: FLIGHT_SRC)"
#endif
#include <arm_neon.h>

static inline int16x8_t sobel8(uint8x8_t u1, uint8x8_t u0, uint8x8_t m1, uint8x8_t m0, uint8x8_t v1,
                               uint8x8_t v0, int16x8_t hi, int16x8_t lo)
{
    int16x8_t du = vreinterpretq_s16_u16(vsubl_u8(u1, u0));
    int16x8_t dm = vreinterpretq_s16_u16(vsubl_u8(m1, m0));
    int16x8_t dv = vreinterpretq_s16_u16(vsubl_u8(v1, v0));
    int16x8_t s = vaddq_s16(vaddq_s16(du, dv), vaddq_s16(dm, dm));
    return vaddq_s16(vmaxq_s16(vminq_s16(s, hi), lo), hi);
}

void k_sad_stereo_prefilter_neon(const k_sad_stereo_prefilter_t *a)
{
    const uint8_t *u = a->above, *m = a->row, *v = a->below;
    const int w = a->w, cap = a->cap;
    const int16x8_t hi = vdupq_n_s16((int16_t)cap), lo = vdupq_n_s16((int16_t)-cap);
    int x;
    a->out[0] = a->out[w - 1] = (uint8_t)cap;
    for (x = 1; x + 16 <= w - 1; x += 16) {
        uint8x16_t u1 = vld1q_u8(u + x + 1), u0 = vld1q_u8(u + x - 1);
        uint8x16_t m1 = vld1q_u8(m + x + 1), m0 = vld1q_u8(m + x - 1);
        uint8x16_t v1 = vld1q_u8(v + x + 1), v0 = vld1q_u8(v + x - 1);
        int16x8_t sl = sobel8(vget_low_u8(u1), vget_low_u8(u0), vget_low_u8(m1), vget_low_u8(m0),
                              vget_low_u8(v1), vget_low_u8(v0), hi, lo);
        int16x8_t sh = sobel8(vget_high_u8(u1), vget_high_u8(u0), vget_high_u8(m1), vget_high_u8(m0),
                              vget_high_u8(v1), vget_high_u8(v0), hi, lo);
        uint8x16_t b = vcombine_u8(vqmovun_s16(sl), vqmovun_s16(sh));
        if (a->reversed) {
            b = vrev64q_u8(b);
            vst1q_u8(a->out + (w - 1 - x - 15), vextq_u8(b, b, 8));
        } else {
            vst1q_u8(a->out + x, b);
        }
    }
    k_sad_stereo_prefilter_tail(a, x);
}

static inline void col_update(const k_sad_stereo_sweep_t *a, int x, uint16_t *c)
{
    const int li8 = a->l_in[x], lo8 = a->l_out[x];
    const uint8x16_t li = vdupq_n_u8((uint8_t)li8), lo = vdupq_n_u8((uint8_t)lo8);
    const uint8_t *ri = a->r_in + (a->w - 1 - x), *ro = a->r_out + (a->w - 1 - x);
    int j;
    for (j = 0; j < a->nd; j += 16) {
        uint8x16_t ain = vabdq_u8(li, vld1q_u8(ri + j)), aout = vabdq_u8(lo, vld1q_u8(ro + j));
        uint16x8_t c0 = vld1q_u16(c + j), c1 = vld1q_u16(c + j + 8);
        c0 = vsubw_u8(vaddw_u8(c0, vget_low_u8(ain)), vget_low_u8(aout));
        c1 = vsubw_high_u8(vaddw_high_u8(c1, ain), aout);
        vst1q_u16(c + j, c0);
        vst1q_u16(c + j + 8, c1);
    }
    a->texcol[x] = (uint16_t)(a->texcol[x] + k_sad_stereo_tex_of(li8, a->cap) -
                              k_sad_stereo_tex_of(lo8, a->cap));
}

void k_sad_stereo_sweep_neon(const k_sad_stereo_sweep_t *a)
{
    const int nd = a->nd, r = a->r, cap = a->cap;
    uint16_t *col0 = a->col - (size_t)(nd - 2) * (size_t)nd;
    uint16_t *rm = a->rm;
    uint32_t t = 0;
    int x, j;
    if (!a->sad) {
        for (x = nd - 1; x < a->w; x++)
            col_update(a, x, col0 + (size_t)x * (size_t)nd);
        return;
    }
    for (j = 0; j < nd; j += 8)
        vst1q_u16(a->sad + j, vdupq_n_u16(0));
    for (x = nd - 1; x < a->x0 + r; x++) {
        uint16_t *c = col0 + (size_t)x * (size_t)nd;
        col_update(a, x, c);
        for (j = 0; j < nd; j += 8)
            vst1q_u16(a->sad + j, vaddq_u16(vld1q_u16(a->sad + j), vld1q_u16(c + j)));
        t += a->texcol[x];
    }
    for (j = 0; j < nd; j += 8)
        vst1q_u16(rm + 16 + j, vdupq_n_u16(0xffffu));
    for (x = a->x0; x <= a->x1; x++) {
        uint16_t *cin = col0 + (size_t)(x + r) * (size_t)nd;
        const uint16_t *cout = col0 + (size_t)(x - r - 1) * (size_t)nd;
        uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        const uint16_t *prev = x == a->x0 ? s : s - nd;
        const int xc = x + r, li8 = a->l_in[xc], lo8 = a->l_out[xc];
        const uint8x16_t li = vdupq_n_u8((uint8_t)li8), lo = vdupq_n_u8((uint8_t)lo8);
        const uint8_t *ri = a->r_in + (a->w - 1 - xc), *ro = a->r_out + (a->w - 1 - xc);
        uint16_t tc = (uint16_t)(a->texcol[xc] + k_sad_stereo_tex_of(li8, cap) - k_sad_stereo_tex_of(lo8, cap));
        a->texcol[xc] = tc;
        t += tc;
        a->tex[x] = (uint16_t)t;
        t -= a->texcol[x - r];
        a->rmin[x - nd] = rm[16 + nd - 1];
        for (j = nd - 16; j >= 0; j -= 16) {
            uint8x16_t ain = vabdq_u8(li, vld1q_u8(ri + j)), aout = vabdq_u8(lo, vld1q_u8(ro + j));
            uint16x8_t c0 = vld1q_u16(cin + j), c1 = vld1q_u16(cin + j + 8), v0, v1, o0, o1, b;
            c0 = vsubw_u8(vaddw_u8(c0, vget_low_u8(ain)), vget_low_u8(aout));
            c1 = vsubw_high_u8(vaddw_high_u8(c1, ain), aout);
            vst1q_u16(cin + j, c0);
            vst1q_u16(cin + j + 8, c1);
            v0 = vsubq_u16(vaddq_u16(vld1q_u16(prev + j), c0), vld1q_u16(cout + j));
            v1 = vsubq_u16(vaddq_u16(vld1q_u16(prev + j + 8), c1), vld1q_u16(cout + j + 8));
            vst1q_u16(s + j, v0);
            vst1q_u16(s + j + 8, v1);
            o1 = vld1q_u16(rm + 16 + j + 8);
            o0 = vld1q_u16(rm + 16 + j);
            b = vld1q_u16(rm + 8 + j);
            o1 = vminq_u16(vextq_u16(o0, o1, 7), v1);
            o0 = vminq_u16(vextq_u16(b, o0, 7), v0);
            vst1q_u16(rm + 16 + j + 8, o1);
            vst1q_u16(rm + 16 + j, o0);
        }
    }
    for (j = 0; j < nd; j++)
        a->rmin[a->x1 - j] = rm[16 + j];
}

void k_sad_stereo_select_neon(const k_sad_stereo_select_t *a)
{
    static const uint16_t lane_init[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
    const int nd = a->nd;
    const uint16x8_t lane = vld1q_u16(lane_init);
    int x, j;
    for (x = a->x0; x <= a->x1; x++) {
        const uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        uint16x8_t m, bv;
        uint32_t best, thr;
        int bd = 0;
        if (a->tex[x] < a->tex_thr) {
            a->dsel[x] = -1;
            continue;
        }
        m = vld1q_u16(s);
        for (j = 8; j < nd; j += 8)
            m = vminq_u16(m, vld1q_u16(s + j));
        best = vminvq_u16(m);
        bv = vdupq_n_u16((uint16_t)best);
        for (j = 0; j < nd; j += 8) {
            uint64_t eq = vget_lane_u64(vreinterpret_u64_u8(vshrn_n_u16(vceqq_u16(vld1q_u16(s + j), bv), 4)), 0);
            if (eq) {
                bd = j + __builtin_ctzll(eq) / 8;
                break;
            }
        }
        if (a->uniq_pct >= 0) {
            uint16x8_t tv, bdv, bad = vdupq_n_u16(0);
            thr = best * (uint32_t)(100 + a->uniq_pct) / 100u;
            tv = vdupq_n_u16((uint16_t)(thr > 0xffffu ? 0xffffu : thr));
            bdv = vdupq_n_u16((uint16_t)bd);
            for (j = 0; j < nd; j += 8) {
                uint16x8_t d = vaddq_u16(lane, vdupq_n_u16((uint16_t)j));
                uint16x8_t le = vcleq_u16(vld1q_u16(s + j), tv);
                uint16x8_t far = vcgtq_u16(vabdq_u16(d, bdv), vdupq_n_u16(1));
                bad = vorrq_u16(bad, vandq_u16(le, far));
            }
            if (vmaxvq_u16(bad)) {
                a->dsel[x] = -1;
                continue;
            }
        }
        a->dsel[x] = (int16_t)bd;
    }
}

