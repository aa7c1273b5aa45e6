/* k_logreg_s16_paths.h - internal: the SIMD paths of k_logreg_s16.c (for
 * k_logreg_s16*.c and the tests, not for callers).
 *
 * k_logreg_forward_s16, k_logreg_forward_batch_s16 and k_logreg_sgd_s16 run
 * the fastest path available (K_LOGREG_PATH_AUTO): AVX2 on x86 CPUs that
 * have it (chosen at run time, __builtin_cpu_supports), NEON on aarch64,
 * else the portable C.  Every path computes the integer formulas of
 * k_logreg_s16.h exactly, so all are bit-identical (tests/test_logreg_paths.c
 * compares them on random and extreme inputs).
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
#ifndef K_LOGREG_S16_PATHS_H
#define K_LOGREG_S16_PATHS_H

#include <stdint.h>

#include "k_logreg_s16.h"

typedef enum {
    K_LOGREG_PATH_AUTO = 0,           /* the fastest available (what the kernels use) */
    K_LOGREG_PATH_PORTABLE,
    K_LOGREG_PATH_AVX2,
    K_LOGREG_PATH_NEON,
    K_LOGREG_PATH_COUNT
} k_logreg_path_t;

/* 1 if this build and CPU can run the path. */
int k_logreg_path_available(k_logreg_path_t path);
/* Which path AUTO resolves to here. */
k_logreg_path_t k_logreg_path_auto(void);

/* The public kernels on a chosen path: LRV_ERR_STATE if it is not
 * available, else exactly as k_logreg_forward_batch_s16 / k_logreg_sgd_s16. */
lrv_status_t k_logreg_forward_batch_s16_path(k_logreg_path_t path, const k_logreg_weights_t *w, int n,
                                             const int16_t *x_q1_14, uint16_t *p_uq0_16);
lrv_status_t k_logreg_sgd_s16_path(k_logreg_path_t path, const k_logreg_sgd_t *cfg,
                                   const k_logreg_weights_t *w0, const int16_t *x_q1_14,
                                   const uint32_t t_uq1_16[K_LOGREG_CLASSES], uint8_t active_mask,
                                   k_logreg_weights_t *w, uint16_t p_q16_out[K_LOGREG_CLASSES]);

/* ---- the path functions (arguments checked by the caller) ---------------- */

/* acc[c] = sum_j w[c][j] x[j] + b[c] * 2^14, exact (Q37). */
void k_logreg_acc_portable(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES]);
void k_logreg_acc_avx2(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES]);
void k_logreg_acc_neon(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES]);

/* The weight update of one class c (its 100 weights, not the bias) with
 * gradient factor e = t - p in [-65535, 65536]; lr, decay >= 0.  The SIMD
 * versions return 0 without writing anything when a lane's w - w0
 * overflows int32 (the caller then runs the portable one), else 1. */
void k_logreg_update_portable(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                              int32_t decay);
int k_logreg_update_avx2(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                         int32_t decay);
int k_logreg_update_neon(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                         int32_t decay);

#endif
