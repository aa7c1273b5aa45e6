/* k_logreg_s16_neon.c - the NEON path of the forward sums and the weight
 * update of k_logreg_forward_s16 and k_logreg_sgd_s16 for aarch64 (see
 * k_logreg_s16_internal.h for why it is bit-identical to the portable C):
 * 4 features per register, signed 32 x 32 -> 64 widening multiplies, the
 * rounded shifts on the product's magnitude with its sign put back, as the
 * AVX2 path.  Built for aarch64 only (Makefile, FLIGHT_SRC). */
#include "k_logreg_s16_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_NEON
#error "k_logreg_s16_neon.c is built for aarch64 only (Makefile: FLIGHT_SRC)"
#endif
#include <arm_neon.h>

#if K_LOGREG_FEATURES % 4 != 0
#error "k_logreg_s16_neon.c assumes a multiple of 4 features"
#endif

void k_logreg_acc_neon(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES])
{
    int64x2_t a[K_LOGREG_CLASSES];
    int c, j;
    for (c = 0; c < K_LOGREG_CLASSES; c++)
        a[c] = vdupq_n_s64(0);
    for (j = 0; j < K_LOGREG_FEATURES; j += 4) {
        const int32x4_t xv = vmovl_s16(vld1_s16(x + j));
        for (c = 0; c < K_LOGREG_CLASSES; c++) {
            const int32x4_t wv = vld1q_s32(w->w[c] + j);
            a[c] = vmlal_s32(a[c], vget_low_s32(wv), vget_low_s32(xv));
            a[c] = vmlal_high_s32(a[c], wv, xv);
        }
    }
    for (c = 0; c < K_LOGREG_CLASSES; c++)
        acc[c] = vaddvq_s64(a[c]) + (int64_t)w->b[c] * K_LOGREG_ONE_Q1_14;
}

/* sign(m) * ((|m| * k + 2^(n-1)) >> n) per lane, |m| <= 2^31 as uint32,
 * 0 <= k < 2^31, the result within 31 bits. */
static inline int32x4_t mag_round_shift(int32x4_t m, uint32x4_t k, int n)
{
    const uint32x4_t am = vreinterpretq_u32_s32(vabsq_s32(m));   /* INT32_MIN -> 2^31 */
    const uint64x2_t r = vdupq_n_u64((uint64_t)1 << (n - 1));
    uint64x2_t lo = vmlal_u32(r, vget_low_u32(am), vget_low_u32(k));
    uint64x2_t hi = vmlal_high_u32(r, am, k);
    int32x4_t q;
    if (n == 38) {
        lo = vshrq_n_u64(lo, 38);
        hi = vshrq_n_u64(hi, 38);
    } else {
        lo = vshrq_n_u64(lo, 31);
        hi = vshrq_n_u64(hi, 31);
    }
    q = vreinterpretq_s32_u32(vcombine_u32(vmovn_u64(lo), vmovn_u64(hi)));
    /* negate where m < 0 (q is 0 where m is 0) */
    {
        const int32x4_t neg = vshrq_n_s32(m, 31);   /* -1 or 0 */
        return vsubq_s32(veorq_s32(q, neg), neg);
    }
}

int k_logreg_update_neon(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                         int32_t decay)
{
    const int32x4_t ev = vdupq_n_s32(e);
    const uint32x4_t lrv = vdupq_n_u32((uint32_t)lr), dcv = vdupq_n_u32((uint32_t)decay);
    const int32x4_t wmax = vdupq_n_s32(K_LOGREG_W_MAX), wmin = vdupq_n_s32(-K_LOGREG_W_MAX);
    const int32x4_t smax = vdupq_n_s32(K_LOGREG_W_MAX + (1 << 25));
    const int32x4_t smin = vdupq_n_s32(-K_LOGREG_W_MAX - (1 << 25));
    int32x4_t ovf = vdupq_n_s32(0);
    int j;
    for (j = 0; j < K_LOGREG_FEATURES; j += 4) {
        const int32x4_t wv = vld1q_s32(w + j), w0v = vld1q_s32(w0 + j), d = vsubq_s32(wv, w0v);
        ovf = vorrq_s32(ovf, vandq_s32(veorq_s32(wv, w0v), veorq_s32(wv, d)));
    }
    if (vminvq_s32(ovf) < 0)
        return 0;
    for (j = 0; j < K_LOGREG_FEATURES; j += 4) {
        const int32x4_t wv = vld1q_s32(w + j), w0v = vld1q_s32(w0 + j);
        const int32x4_t xv = vmovl_s16(vld1_s16(x + j));
        const int32x4_t dg = mag_round_shift(vmulq_s32(ev, xv), lrv, 38);
        const int32x4_t dd = mag_round_shift(vsubq_s32(wv, w0v), dcv, 31);
        int32x4_t s = vsubq_s32(wv, dd);
        s = vmaxq_s32(vminq_s32(s, smax), smin);
        s = vaddq_s32(s, dg);
        s = vmaxq_s32(vminq_s32(s, wmax), wmin);
        vst1q_s32(w + j, s);
    }
    return 1;
}

