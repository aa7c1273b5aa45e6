/* k_rbf_u8.h - the radial-basis-function feature extractor of seed 4.5.2:
 * 100 fixed centres K^j on 10x10 YUV windows, feature
 * D_j = exp(-beta_j * ||X - K^j||^2), in fixed point.
 *
 * Window vector.  A window at (x0, y0) of three u8 planes Y, U, V (same
 * width, height and row stride in bytes) is the 300-vector
 *   X[c * 100 + r * 10 + k] = plane_c[(y0 + r) * stride + x0 + k],
 * c = 0 Y, 1 U, 2 V; r, k in 0..9.  Centres use the same order.  (The
 * pyramid's normalised Y is passed as u8 like U and V; the extractor does
 * not care what the bytes mean.)
 *
 * Model.  k_rbf_model_init() copies the centres into rows of K_RBF_DIM_PAD =
 * 320 bytes (the 20 pad bytes are zero in the centre and in the gathered
 * window, so they add 0; 320 = 20 x 16 lets gcc -O2 vectorize the distance
 * loop), stores the widths and builds the exp table:
 *   E[i] = round(2^30 * exp(-i / 128)), i = 0..2048 (z in [0, 16]),
 * with lrv_exp_det (double, + - * / only: bit-identical on every IEEE
 * target).  beta_uq0_32[j] is uint32_t Q0.32: beta_j * 2^32, so beta in
 * [0, 1 - 2^-32] with resolution 2.3e-10 (beta is an inverse variance of a
 * 300-dimensional squared distance, ~1e-6..1e-3 for u8 data; beta 1e-6 is
 * 4295 in Q0.32, relative quantization <= 1.2e-4).
 *
 * Features, per centre j:
 *   d2 = sum_i (X_i - K_i)^2           uint32, exact: <= 300 * 255^2 = 19507500 < 2^25
 *   z  = beta_uq0_32[j] * d2              uint64, Q32 (z = beta d2 exactly), < 2^57
 *   i  = z >> 25 (units of 1/128), f = (z >> 9) & 0xffff (16 fraction bits)
 *   v  = i >= 2048 ? 0 : E[i] - (((E[i] - E[i+1]) * f + 2^15) >> 16)    Q2.30
 *   D  = (v + 2^15) >> 16              int16_t Q1.14, 0..16384
 * Output format int16_t Q1.14 so that 1.0 (a window equal to its centre,
 * or beta = 0) is exact (16384), and because it is the online classifier's
 * input format (k_logreg_s16.h) with no conversion.  Rounding: to nearest,
 * ties away from zero (all terms are non-negative, so + half then shift).
 * No saturation is needed: 0 <= v <= 2^30.
 * Error against exp(-beta d2) with the same (quantized) beta: table
 * rounding 2^-31, linear interpolation <= (1/128)^2 / 8 = 7.6e-6 = 0.125
 * LSB (always upward: the chord lies above the convex exp), truncation of z
 * to 2^-23 <= 0.002 LSB, the tail z >= 16 <= 0.002 LSB, final rounding 0.5
 * LSB: <= 0.63 LSB of Q1.14 (tests/test_rbf.c measures it).
 *
 * Cost: 100 x 320 subtract-square-adds per window (four centres per pass
 * share the window's loads), 100 table lookups; see
 * platform/timing/lrv_timing_learn.c for the measured time per window and
 * per 512-wide strip.  Paths (k_rbf_u8_paths.h, chosen at run time by
 * lrv_simd.h): portable C, AVX2 and NEON for the distances, bit-identical
 * (tests/test_rbf_paths.c).
 *
 * All functions are pure apart from writing their outputs; no allocation;
 * loops bounded by the compile-time sizes and the image width.
 */
#ifndef K_RBF_U8_H
#define K_RBF_U8_H

#include <stdint.h>

#include "lrv_status.h"

#define K_RBF_CENTRES   100
#define K_RBF_WIN       10                 /* window is K_RBF_WIN x K_RBF_WIN per plane */
#define K_RBF_PLANES    3
#define K_RBF_DIM       300                /* K_RBF_PLANES * K_RBF_WIN * K_RBF_WIN */
#define K_RBF_DIM_PAD   320
#define K_RBF_ONE_Q1_14   16384
#define K_RBF_EXP_STEP_LOG2 7              /* table step 1/128 in z */
#define K_RBF_EXP_N     2048               /* z in [0, 16) interpolated */
#define K_RBF_MAX_DIM   8192               /* bound on width, height and stride */
#define K_RBF_MODEL_MAGIC 0x52424631u      /* "RBF1": set by k_rbf_model_init */

/* Caller-owned (static) model, about 41 KB; fill it with k_rbf_model_init. */
typedef struct {
    uint8_t centre[K_RBF_CENTRES][K_RBF_DIM_PAD];   /* window order, zero padded */
    uint32_t beta_uq0_32[K_RBF_CENTRES];               /* Q0.32 */
    uint32_t exp_uq2_30[K_RBF_EXP_N + 1];              /* E[i] above, Q2.30 */
    uint32_t magic;                                 /* K_RBF_MODEL_MAGIC once built */
} k_rbf_model_t;

/* Number of windows k_rbf_row_u8 writes: (width - 10) / x_step + 1, or 0
 * when width < 10 or x_step < 1. */
#define K_RBF_ROW_WINDOWS(width, x_step) \
    ((width) < K_RBF_WIN || (x_step) < 1 ? 0 : ((width) - K_RBF_WIN) / (x_step) + 1)

/* Builds the model from centres in window order and their widths.
 * LRV_ERR_ARG on NULL. */
lrv_status_t k_rbf_model_init(const uint8_t centres[K_RBF_CENTRES][K_RBF_DIM],
                           const uint32_t beta_uq0_32[K_RBF_CENTRES], k_rbf_model_t *model);

/* The 100 features of the window whose top-left pixel is (x0, y0).
 * width, height in 10..K_RBF_MAX_DIM, stride in width..K_RBF_MAX_DIM
 * (LRV_ERR_SIZE), the window inside the image (LRV_ERR_RANGE), an
 * initialized model (LRV_ERR_STATE), no NULLs (LRV_ERR_ARG). */
lrv_status_t k_rbf_u8(const k_rbf_model_t *model, int width, int height, int stride,
                      const uint8_t *y, const uint8_t *u, const uint8_t *v, int x0, int y0,
                      int16_t feat_q1_14[K_RBF_CENTRES]);

/* Every window of the 10-row strip starting at row y0, at columns
 * x = 0, x_step, 2 x_step, ... while x + 10 <= width: *n_windows =
 * K_RBF_ROW_WINDOWS(width, x_step) feature vectors written to
 * feat_q1_14[n][100], each identical to k_rbf_u8 at (x, y0).  x_step >= 1
 * (LRV_ERR_ARG); max_windows below the count is LRV_ERR_SIZE (nothing
 * written, *n_windows still set to the count needed); other errors as
 * k_rbf_u8. */
lrv_status_t k_rbf_row_u8(const k_rbf_model_t *model, int width, int height, int stride,
                          const uint8_t *y, const uint8_t *u, const uint8_t *v, int y0, int x_step,
                          int max_windows, int16_t *feat_q1_14, int *n_windows);

/* Float twin: exp(-beta[j] * ||X - K^j||^2) in double (exp by
 * lrv_exp_det, no libm), straight from the unpadded centres. */
lrv_status_t k_rbf_u8_ref(const uint8_t centres[K_RBF_CENTRES][K_RBF_DIM], const double beta[K_RBF_CENTRES],
                       int width, int height, int stride, const uint8_t *y, const uint8_t *u,
                       const uint8_t *v, int x0, int y0, double feat[K_RBF_CENTRES]);

#endif
