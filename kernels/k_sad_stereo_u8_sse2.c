/* k_sad_stereo_u8_sse2.c - the SSE2 path of k_sad_stereo_u8's prefilter,
 * cost sweep and choice (k_sad_stereo_u8_internal.h): the x86-64 baseline,
 * and i686 built with -msse2.  16 disparities per step as two registers of
 * 8 u16 lanes; the same modulo-2^16 sums as the portable C, so
 * bit-identical.  SSE2 has no unsigned 16-bit minimum: min(a, b) =
 * a - sat(a - b).  Built for x86 only; the dispatcher runs it for
 * ctx->path == LRV_PATH_SSE2. */
#include "k_sad_stereo_u8_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_X86
#error "k_sad_stereo_u8_sse2.c is built for x86 with SSE2 only (Makefile: FLIGHT_SRC)"
#endif
#include <emmintrin.h>

#define INL static inline __attribute__((always_inline))
#define LD(p) _mm_load_si128((const __m128i *)(const void *)(p))
#define ST(p, v) _mm_store_si128((__m128i *)(void *)(p), (v))

INL __m128i minu16(__m128i a, __m128i b)
{
    return _mm_sub_epi16(a, _mm_subs_epu16(a, b));
}

/* |l - r[0..15]| as bytes */
INL __m128i absdiff8(__m128i lv, const uint8_t *r)
{
    __m128i rv = _mm_loadu_si128((const __m128i *)(const void *)r);
    return _mm_or_si128(_mm_subs_epu8(lv, rv), _mm_subs_epu8(rv, lv));
}

/* lanes moved up by one: [below[7], v[0..6]] */
INL __m128i shift_up1(__m128i v, __m128i below)
{
    return _mm_or_si128(_mm_slli_si128(v, 2), _mm_srli_si128(below, 14));
}

/* ---- prefilter ----------------------------------------------------------- */

INL __m128i sobel8(const uint8_t *u, const uint8_t *m, const uint8_t *v, int x, __m128i hi, __m128i lo)
{
    const __m128i z = _mm_setzero_si128();
#define LX(p) _mm_unpacklo_epi8(_mm_loadl_epi64((const __m128i *)(const void *)(p)), z)
    __m128i du = _mm_sub_epi16(LX(u + x + 1), LX(u + x - 1));
    __m128i dm = _mm_sub_epi16(LX(m + x + 1), LX(m + x - 1));
    __m128i dv = _mm_sub_epi16(LX(v + x + 1), LX(v + x - 1));
#undef LX
    __m128i s = _mm_add_epi16(_mm_add_epi16(du, dv), _mm_add_epi16(dm, dm));
    return _mm_add_epi16(_mm_max_epi16(_mm_min_epi16(s, hi), lo), hi);
}

void k_sad_stereo_prefilter_sse2(const k_sad_stereo_prefilter_t *a)
{
    const uint8_t *u = a->above, *m = a->row, *v = a->below;
    const int w = a->w, cap = a->cap;
    const __m128i hi = _mm_set1_epi16((short)cap), lo = _mm_set1_epi16((short)-cap);
    int x;
    a->out[0] = a->out[w - 1] = (uint8_t)cap;
    for (x = 1; x + 16 <= w - 1; x += 16) {
        __m128i b = _mm_packus_epi16(sobel8(u, m, v, x, hi, lo), sobel8(u, m, v, x + 8, hi, lo));
        if (a->reversed) {
            b = _mm_shuffle_epi32(b, _MM_SHUFFLE(0, 1, 2, 3));
            b = _mm_shufflelo_epi16(b, _MM_SHUFFLE(2, 3, 0, 1));
            b = _mm_shufflehi_epi16(b, _MM_SHUFFLE(2, 3, 0, 1));
            b = _mm_or_si128(_mm_srli_epi16(b, 8), _mm_slli_epi16(b, 8));
            _mm_storeu_si128((__m128i *)(void *)(a->out + (w - 1 - x - 15)), b);
        } else {
            _mm_storeu_si128((__m128i *)(void *)(a->out + x), b);
        }
    }
    k_sad_stereo_prefilter_tail(a, x);
}

/* ---- sweep ----------------------------------------------------------------- */

/* c[0..15] += ain - aout (bytes widened to u16) */
INL void add_diff(uint16_t *c, __m128i ain, __m128i aout, __m128i *c_lo, __m128i *c_hi)
{
    const __m128i z = _mm_setzero_si128();
    __m128i lo = LD(c), hi = LD(c + 8);
    lo = _mm_sub_epi16(_mm_add_epi16(lo, _mm_unpacklo_epi8(ain, z)), _mm_unpacklo_epi8(aout, z));
    hi = _mm_sub_epi16(_mm_add_epi16(hi, _mm_unpackhi_epi8(ain, z)), _mm_unpackhi_epi8(aout, z));
    ST(c, lo);
    ST(c + 8, hi);
    *c_lo = lo;
    *c_hi = hi;
}

INL void col_update(const k_sad_stereo_sweep_t *a, int x, uint16_t *c)
{
    const int li8 = a->l_in[x], lo8 = a->l_out[x];
    const __m128i li = _mm_set1_epi8((char)li8), lo = _mm_set1_epi8((char)lo8);
    const uint8_t *ri = a->r_in + (a->w - 1 - x), *ro = a->r_out + (a->w - 1 - x);
    __m128i t0, t1;
    int j;
    for (j = 0; j < a->nd; j += 16)
        add_diff(c + j, absdiff8(li, ri + j), absdiff8(lo, ro + j), &t0, &t1);
    a->texcol[x] = (uint16_t)(a->texcol[x] + k_sad_stereo_tex_of(li8, a->cap) -
                              k_sad_stereo_tex_of(lo8, a->cap));
}

INL void sweep_nb(const k_sad_stereo_sweep_t *a, const int nb)
{
    const int nd = 16 * nb, r = a->r, cap = a->cap, w = a->w;
    uint16_t *col0 = a->col - (size_t)(nd - 2) * (size_t)nd;
    uint16_t *rm = a->rm;
    uint32_t t = 0;
    int x, j;
    for (j = 0; j < nd; j += 8)
        ST(a->sad + j, _mm_setzero_si128());
    for (x = nd - 1; x < a->x0 + r; x++) {
        uint16_t *c = col0 + (size_t)x * (size_t)nd;
        col_update(a, x, c);
        for (j = 0; j < nd; j += 8)
            ST(a->sad + j, _mm_add_epi16(LD(a->sad + j), LD(c + j)));
        t += a->texcol[x];
    }
    for (j = 0; j < nd; j += 8)
        ST(rm + 16 + j, _mm_set1_epi16(-1));
    for (x = a->x0; x <= a->x1; x++) {
        const int xc = x + r, li8 = a->l_in[xc], lo8 = a->l_out[xc];
        uint16_t *cin = col0 + (size_t)xc * (size_t)nd;
        const uint16_t *cout = col0 + (size_t)(x - r - 1) * (size_t)nd;
        uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        const uint16_t *prev = x == a->x0 ? s : s - nd;
        const __m128i li = _mm_set1_epi8((char)li8), lo = _mm_set1_epi8((char)lo8);
        const uint8_t *ri = a->r_in + (w - 1 - xc), *ro = a->r_out + (w - 1 - xc);
        uint16_t tc;
        a->rmin[x - nd] = rm[16 + nd - 1];
#pragma GCC unroll 8
        for (j = nd - 16; j >= 0; j -= 16) {
            __m128i c_lo, c_hi, v_lo, v_hi, o_lo, o_hi;
            add_diff(cin + j, absdiff8(li, ri + j), absdiff8(lo, ro + j), &c_lo, &c_hi);
            v_lo = _mm_sub_epi16(_mm_add_epi16(LD(prev + j), c_lo), LD(cout + j));
            v_hi = _mm_sub_epi16(_mm_add_epi16(LD(prev + j + 8), c_hi), LD(cout + j + 8));
            ST(s + j, v_lo);
            ST(s + j + 8, v_hi);
            o_hi = LD(rm + 16 + j + 8);
            o_lo = LD(rm + 16 + j);
            ST(rm + 16 + j + 8, minu16(shift_up1(o_hi, o_lo), v_hi));
            ST(rm + 16 + j, minu16(shift_up1(o_lo, LD(rm + 8 + j)), v_lo));
        }
        tc = (uint16_t)(a->texcol[xc] + k_sad_stereo_tex_of(li8, cap) - k_sad_stereo_tex_of(lo8, cap));
        a->texcol[xc] = tc;
        t += tc;
        a->tex[x] = (uint16_t)t;
        t -= a->texcol[x - r];
    }
    for (j = 0; j < nd; j++)
        a->rmin[a->x1 - j] = rm[16 + j];
}

void k_sad_stereo_sweep_sse2(const k_sad_stereo_sweep_t *a)
{
    int x;
    if (!a->sad) {
        uint16_t *col0 = a->col - (size_t)(a->nd - 2) * (size_t)a->nd;
        for (x = a->nd - 1; x < a->w; x++)
            col_update(a, x, col0 + (size_t)x * (size_t)a->nd);
        return;
    }
    switch (a->nd / 16) {
    case 1: sweep_nb(a, 1); break;
    case 2: sweep_nb(a, 2); break;
    case 3: sweep_nb(a, 3); break;
    case 4: sweep_nb(a, 4); break;
    default: sweep_nb(a, a->nd / 16); break;
    }
}

/* ---- choice ---------------------------------------------------------------- */

INL void select_nb(const k_sad_stereo_select_t *a, const int nb)
{
    const int nd = 16 * nb;
    const __m128i lane = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
    const __m128i zero = _mm_setzero_si128();
    int x, j;
    for (x = a->x0; x <= a->x1; x++) {
        const uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        __m128i m, bv;
        uint64_t w0 = 0, w1 = 0;
        uint32_t best;
        int bd;
        if (a->tex[x] < a->tex_thr) {
            a->dsel[x] = -1;
            continue;
        }
        m = LD(s);
#pragma GCC unroll 16
        for (j = 8; j < nd; j += 8)
            m = minu16(m, LD(s + j));
        m = minu16(m, _mm_srli_si128(m, 8));
        m = minu16(m, _mm_srli_si128(m, 4));
        m = minu16(m, _mm_srli_si128(m, 2));
        best = (uint32_t)_mm_cvtsi128_si32(m) & 0xffffu;
        bv = _mm_set1_epi16((short)best);
        /* first lane equal to the minimum: one bit per lane, in order */
#pragma GCC unroll 8
        for (j = 0; j < nb; j++) {
            uint64_t mm = (uint32_t)_mm_movemask_epi8(
                _mm_packs_epi16(_mm_cmpeq_epi16(LD(s + 16 * j), bv), _mm_cmpeq_epi16(LD(s + 16 * j + 8), bv)));
            if (j < 4) w0 |= mm << (16 * j);
            else w1 |= mm << (16 * (j - 4));
        }
        bd = w0 ? __builtin_ctzll(w0) : 64 + __builtin_ctzll(w1);
        if (a->uniq_pct >= 0) {
            uint32_t thr = best * (uint32_t)(100 + a->uniq_pct) / 100u;
            const __m128i tv = _mm_set1_epi16((short)(thr > 0xffffu ? 0xffffu : thr));
            const __m128i dlo = _mm_set1_epi16((short)(bd - 1)), dhi = _mm_set1_epi16((short)(bd + 1));
            __m128i bad = zero;
#pragma GCC unroll 16
            for (j = 0; j < nd; j += 8) {
                __m128i d = _mm_add_epi16(lane, _mm_set1_epi16((short)j));
                __m128i le = _mm_cmpeq_epi16(_mm_subs_epu16(LD(s + j), tv), zero);
                __m128i far = _mm_or_si128(_mm_cmplt_epi16(d, dlo), _mm_cmpgt_epi16(d, dhi));
                bad = _mm_or_si128(bad, _mm_and_si128(le, far));
            }
            bd = _mm_movemask_epi8(bad) ? -1 : bd;
        }
        a->dsel[x] = (int16_t)bd;
    }
}

void k_sad_stereo_select_sse2(const k_sad_stereo_select_t *a)
{
    switch (a->nd / 16) {
    case 1: select_nb(a, 1); break;
    case 2: select_nb(a, 2); break;
    case 3: select_nb(a, 3); break;
    case 4: select_nb(a, 4); break;
    default: select_nb(a, a->nd / 16); break;
    }
}

