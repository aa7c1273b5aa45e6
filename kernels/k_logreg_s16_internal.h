/* k_logreg_s16_internal.h - internal to k_logreg_forward_s16 and
 * k_logreg_sgd_s16 (k_logreg_*.c and tests/test_logreg_paths.c), not for
 * callers: the stepped functions of every path, the sigmoid and update
 * arithmetic both kernels share, and the float twins' shared forward pass.
 *
 * The shared code is static inline here; the sigmoid table is
 * k_logreg_sigmoid_uq2_30 in k_logreg_s16.c, so neither kernel's file calls
 * into the other's.  Paths: k_logreg_s16_portable.c (the plain C),
 * k_logreg_s16_avx2.c (x86), k_logreg_s16_neon.c (aarch64).  Every path
 * computes the integer formulas of k_logreg_s16.h exactly, so all are
 * bit-identical (tests/test_logreg_paths.c compares them on random and
 * extreme inputs).
 *
 * How the SIMD paths stay exact (the portable C does int64 per term):
 *  - forward: w[j] * x[j] as a signed 32 x 32 -> 64 product per lane, summed
 *    in int64 lanes in a different order; integer addition is associative
 *    and no partial sum reaches 2^53, so the total is the same.
 *  - gradient term round(g x / 2^38) with g = lr e, e = t - p in
 *    [-65535, 65536]: e x is exact in int32 (its extremes are -2^31 and
 *    2^31 - 65536), g x = lr (e x) as an unsigned 32 x 32 -> 64 product of
 *    lr (>= 0) and |e x| (<= 2^31), rounded by + 2^37 then >> 38 (half
 *    away from zero on the magnitude), sign put back: |result| <= 2^24.
 *  - decay term round(decay (w - w0) / 2^31): w - w0 in int32 lanes; a lane
 *    where it overflows (w and w0 of opposite signs with |w - w0| >= 2^31,
 *    impossible for weights within +-K_LOGREG_W_MAX) makes the whole class
 *    redo its update with the portable C, before anything is stored.  Then
 *    the magnitude product + 2^30 >> 31, sign put back.
 *  - w - (decay term) lies between w and w0 (decay < 1), so it is exact in
 *    int32; clamping it to +-(2^30 + 2^25) before adding the gradient term
 *    (|.| <= 2^24) cannot change the final clamp to +-K_LOGREG_W_MAX, and
 *    keeps that sum inside int32.
 */
#ifndef K_LOGREG_S16_INTERNAL_H
#define K_LOGREG_S16_INTERNAL_H

#include <stdint.h>

#include "k_logreg_s16.h"
#include "lrv_fixed.h"
#include "lrv_math.h"

/* S[i] = round(2^30 / (1 + exp(-i / 128))), i = 0..2048 (k_logreg_s16.h). */
extern const uint32_t k_logreg_sigmoid_uq2_30[K_LOGREG_SIG_N + 1];

/* ---- the stepped functions (arguments checked by the kernels) ------------ */

/* acc[c] = sum_j w[c][j] x[j] + b[c] * 2^14, exact (Q37). */
void k_logreg_acc_portable(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES]);
/* The weight update of one class c (its 100 weights, not the bias) with
 * gradient factor e = t - p in [-65535, 65536]; lr, decay >= 0.  The SIMD
 * versions return 0 without writing anything when a lane's w - w0
 * overflows int32 (the caller then runs the portable one), else 1. */
void k_logreg_update_portable(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                              int32_t decay);
#if LRV_BUILD_X86
void k_logreg_acc_avx2(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES]);
int k_logreg_update_avx2(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                         int32_t decay);
#endif
#if LRV_BUILD_NEON
void k_logreg_acc_neon(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES]);
int k_logreg_update_neon(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                         int32_t decay);
#endif

/* ---- shared fixed-point arithmetic ---------------------------------------- */

/* p in Q0.16 from acc in Q37 (k_logreg_s16.h). */
static inline uint16_t k_logreg_sigmoid_uq0_16(int64_t acc)
{
    uint64_t m = acc < 0 ? (uint64_t)0 - (uint64_t)acc : (uint64_t)acc;
    uint64_t i = m >> 30;
    uint32_t q, v;
    if (i >= K_LOGREG_SIG_N) {
        v = (uint32_t)1 << 30;
    } else {
        uint64_t f = (m >> 14) & 0xffffu;
        uint32_t lo = k_logreg_sigmoid_uq2_30[i], hi = k_logreg_sigmoid_uq2_30[i + 1];
        v = lo + (uint32_t)lrv_udiv_round_u64((uint64_t)(hi - lo) * f, 65536u);
    }
    q = (uint32_t)lrv_udiv_round_u64(v, 16384u);   /* 0..65536 */
    if (acc >= 0)
        return (uint16_t)(q > 65535u ? 65535u : q);
    return (uint16_t)(65536u - q);
}

/* The five probabilities of one vector, the sums on the best path not
 * above path (AVX2 > portable on x86, NEON > portable on aarch64). */
static inline void k_logreg_probs(lrv_path_t path, const k_logreg_weights_t *w, const int16_t *x,
                                  uint16_t p[K_LOGREG_CLASSES])
{
    int64_t acc[K_LOGREG_CLASSES];
    int c;
    switch (path) {
#if LRV_BUILD_X86
    case LRV_PATH_AVX2: k_logreg_acc_avx2(w, x, acc); break;
#endif
#if LRV_BUILD_NEON
    case LRV_PATH_NEON: k_logreg_acc_neon(w, x, acc); break;
#endif
    default:            k_logreg_acc_portable(w, x, acc); break;
    }
    for (c = 0; c < K_LOGREG_CLASSES; c++)
        p[c] = k_logreg_sigmoid_uq0_16(acc[c]);
}

/* clamp(w + round(g * x / 2^38) - round(decay * (w - w0) / 2^31)), exact
 * for any int32 w, w0: |g x| < 2^62 (the domain of
 * lrv_rshift_round_s64_bounded), |w - w0| < 2^32 so |decay (w - w0)| <
 * 2^63, and the sum is far inside int64. */
static inline int32_t k_logreg_step_one(int32_t w, int32_t w0, int64_t g, int32_t x, int32_t decay)
{
    int64_t dg = lrv_rshift_round_s64_bounded(g * (int64_t)x, 38);
    int64_t dd = lrv_rshift_round_s64((int64_t)decay * ((int64_t)w - (int64_t)w0), 31);
    return (int32_t)lrv_clamp_s64((int64_t)w + dg - dd, -K_LOGREG_W_MAX, K_LOGREG_W_MAX);
}

/* ---- the float twins' forward pass ---------------------------------------- */

static inline double k_logreg_sigmoid_ref(double z)
{
    if (z >= 0.0)
        return 1.0 / (1.0 + lrv_exp_det(-z));
    {
        double e = lrv_exp_det(z);
        return e / (1.0 + e);
    }
}

static inline void k_logreg_probs_ref(const k_logreg_weights_ref_t *w, const double *x,
                                      double p[K_LOGREG_CLASSES])
{
    int c, j;
    for (c = 0; c < K_LOGREG_CLASSES; c++) {
        double z = w->b[c];
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            z += w->w[c][j] * x[j];
        p[c] = k_logreg_sigmoid_ref(z);
    }
}

#endif
