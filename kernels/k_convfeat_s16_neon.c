/* k_convfeat_s16_neon.c - the NEON path of k_convfeat_s16 for aarch64 (see
 * k_convfeat_s16_internal.h): 8 columns per block as two int32x4
 * accumulators, one widening multiply-add (vmlal_n_s16) of a kernel tap by
 * 8 input columns per step; pooling by pairwise max, the requantisation on
 * the magnitude with the sign put back, the saturating narrow and the clamp
 * in int16, as the x86 paths.  The last block of a row is moved back to end
 * at the row's end (it overlaps the one before and writes the same values).
 * Rows with fewer than 8 feature columns run layer 2 in the portable C.
 * Built for aarch64 only (Makefile, FLIGHT_SRC). */
#include "k_convfeat_s16_internal.h"

#include <string.h>

#include "lrv_simd.h"
#if !LRV_BUILD_NEON
#error "k_convfeat_s16_neon.c is built for aarch64 only (Makefile: FLIGHT_SRC)"
#endif
#include <arm_neon.h>

#define BN 8                          /* columns per block */

/* sign(a) * ((|a| + rnd) >> shift) per lane (|a| < 2^31); nsh = -shift */
static inline int32x4_t requant(int32x4_t a, uint32x4_t rnd, int32x4_t nsh)
{
    const int32x4_t neg = vshrq_n_s32(a, 31);   /* -1 or 0 */
    uint32x4_t m = vreinterpretq_u32_s32(vabsq_s32(a));
    int32x4_t q;
    m = vshlq_u32(vaddq_u32(m, rnd), nsh);
    q = vreinterpretq_s32_u32(m);
    return vsubq_s32(veorq_s32(q, neg), neg);
}

static inline int16x8_t clamp16(int16x8_t v)
{
    return vminq_s16(vmaxq_s16(v, vdupq_n_s16(-K_CONVFEAT_ONE)), vdupq_n_s16(K_CONVFEAT_ONE));
}

void k_convfeat_layer1_neon(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled)
{
    const int pw = K_CONVFEAT_POOLED_W(row_w);
    const int nl1 = K_CONVFEAT_POOL * pw;       /* >= 20 for row_w >= 25 */
    const int shift = w->w1_frac - 4;
    const uint32x4_t rnd = vdupq_n_u32(shift > 0 ? UINT32_C(1) << (shift - 1) : 0u);
    const int32x4_t nsh = vdupq_n_s32(-shift);
    int m, r, i, j, x;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        const int16_t *plane = yuv + (size_t)K_CONVFEAT_MAP_CHANNEL(m) * K_CONVFEAT_IN_H * (size_t)row_w;
        const int32x4_t bias = vdupq_n_s32(w->b1[m]);
        for (r = 0; r < K_CONVFEAT_L1_H; r++) {
            const int16_t *src = plane + (size_t)r * (size_t)row_w;
            int16_t *dst = pooled + ((size_t)m * K_CONVFEAT_L1_H + (size_t)r) * (size_t)pw;
            for (x = 0; x < nl1; x += BN) {
                int32x4_t lo = bias, hi = bias, mx;
                int16x8_t q;
                if (x + BN > nl1)
                    x = nl1 - BN;               /* a multiple of 4: the pools stay aligned */
                for (i = 0; i < K_CONVFEAT_K1_H; i++) {
                    const int16_t *s = src + (size_t)i * (size_t)row_w + (size_t)x;
                    for (j = 0; j < K_CONVFEAT_K1_W; j++) {
                        const int16x8_t v = vld1q_s16(s + j);
                        const int16_t k = w->w1[m][i][j];
                        lo = vmlal_n_s16(lo, vget_low_s16(v), k);
                        hi = vmlal_high_n_s16(hi, v, k);
                    }
                }
                mx = vpmaxq_s32(lo, hi);        /* max of pairs: l01 l23 h01 h23 */
                mx = vpmaxq_s32(mx, mx);        /* pool 0, pool 1, pool 0, pool 1 */
                mx = requant(mx, rnd, nsh);
                q = clamp16(vcombine_s16(vqmovn_s32(mx), vqmovn_s32(mx)));
                {
                    const int32_t two = vgetq_lane_s32(vreinterpretq_s32_s16(q), 0);
                    memcpy(dst + x / K_CONVFEAT_POOL, &two, sizeof two);
                }
            }
        }
    }
}

void k_convfeat_layer2_neon(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                            int16_t *features)
{
    const int shift = w->w2_frac;
    const uint32x4_t rnd = vdupq_n_u32(shift > 0 ? UINT32_C(1) << (shift - 1) : 0u);
    const int32x4_t nsh = vdupq_n_s32(-shift);
    int first[K_CONVFEAT_FEATURES + 1];
    int o, t, i, j, c, l;
    if (n < BN) {
        k_convfeat_layer2_portable(w, pw, n, pooled, features);
        return;
    }
    k_convfeat_out_runs(first);
    for (o = 0; o < K_CONVFEAT_FEATURES; o++) {
        const int t0 = first[o], t1 = first[o + 1];
        const int32x4_t bias = vdupq_n_s32(w->b2[o]);
        for (c = 0; c < n; c += BN) {
            int32x4_t lo = bias, hi = bias;
            int16_t out[BN];
            if (c + BN > n)
                c = n - BN;
            for (t = t0; t < t1; t++) {
                const int16_t *pl = pooled + (size_t)k_convfeat_table[t][0] * K_CONVFEAT_L1_H * (size_t)pw;
                for (i = 0; i < K_CONVFEAT_K2_H; i++) {
                    const int16_t *s = pl + (size_t)i * (size_t)pw + (size_t)c;
                    for (j = 0; j < K_CONVFEAT_K2_W; j++) {
                        const int16x8_t v = vld1q_s16(s + j);
                        const int16_t k = w->w2[t][i][j];
                        lo = vmlal_n_s16(lo, vget_low_s16(v), k);
                        hi = vmlal_high_n_s16(hi, v, k);
                    }
                }
            }
            vst1q_s16(out, clamp16(vcombine_s16(vqmovn_s32(requant(lo, rnd, nsh)),
                                                vqmovn_s32(requant(hi, rnd, nsh)))));
            for (l = 0; l < BN; l++)
                features[(size_t)(c + l) * K_CONVFEAT_FEATURES + (size_t)o] = out[l];
        }
    }
}

