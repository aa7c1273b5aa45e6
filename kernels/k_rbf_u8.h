/* k_rbf_u8.h - the radial-basis-function feature extractor of seed 4.5.2:
 * 100 fixed centres K^j on 10x10 YUV windows, feature
 * D_j = exp(-beta_j * ||X - K^j||^2), in fixed point.  Two kernels share the
 * model and this header: k_rbf_u8 (one window, k_rbf_u8.c) and
 * k_rbf_row_u8 (every window of a 10-row strip, k_rbf_row_u8.c).
 *
 * Window vector.  A window at (x0, y0) of three u8 planes Y, U, V (same
 * width, height and row stride in bytes, k_rbf_planes_t) is the 300-vector
 *   X[c * 100 + r * 10 + k] = plane_c[(y0 + r) * stride + x0 + k],
 * c = 0 Y, 1 U, 2 V; r, k in 0..9.  Centres use the same order.  (The
 * pyramid's normalised Y is passed as u8 like U and V; the extractor does
 * not care what the bytes mean.)
 *
 * Model.  k_rbf_model_init() copies the centres into rows of K_RBF_DIM_PAD =
 * 320 bytes (the 20 pad bytes are zero in the centre and in the gathered
 * window, so they add 0; 320 = 20 x 16 bytes for the SIMD paths), stores
 * the widths and builds the exp table:
 *   E[i] = round(2^30 * exp(-i / 128)), i = 0..2048 (z in [0, 16]),
 * with lrv_exp_det (double, + - * / only: bit-identical on every IEEE
 * target), rounded half up (e * 2^30 > 0).  beta_uq0_32[j] is uint32_t
 * Q0.32: beta_j * 2^32, so beta in [0, 1 - 2^-32] with resolution 2^-32
 * (docs/tuning/rbf.md: why this format).
 *
 * Features, per centre j:
 *   d2 = sum_i (X_i - K_i)^2           uint32, exact: <= 300 * 255^2 = 19507500 < 2^25
 *   z  = beta_uq0_32[j] * d2           uint64, Q32 (z = beta d2 exactly), < 2^57
 *   i  = z >> 25 (units of 1/128), f = (z >> 9) & 0xffff (16 fraction bits)
 *   v  = i >= 2048 ? 0 : E[i] - (((E[i] - E[i+1]) * f + 2^15) >> 16)    Q2.30
 *   D  = (v + 2^15) >> 16              int16_t Q1.14, 0..16384
 * Output format int16_t Q1.14 so that 1.0 (a window equal to its centre,
 * or beta = 0) is exact (16384), and because it is the online classifier's
 * input format (k_logreg_s16.h) with no conversion.  Rounding: to nearest,
 * ties away from zero; every term is non-negative, so it is + half then
 * shift (lrv_udiv_round_u64's half-up rule, written as a shift).  No
 * saturation is needed: 0 <= v <= 2^30.
 * Error against exp(-beta d2) with the same (quantized) beta: table
 * rounding 2^-31, linear interpolation <= (1/128)^2 / 8 = 7.6e-6 = 0.125
 * LSB (always upward: the chord lies above the convex exp), truncation of z
 * to 2^-23 <= 0.002 LSB, the tail z >= 16 <= 0.002 LSB, final rounding 0.5
 * LSB: <= 0.63 LSB of Q1.14 (tests/test_rbf.c checks it).
 *
 * Cost: 100 x 320 subtract-square-adds per window (four centres per pass
 * share the window's loads), 100 table lookups; timings in
 * docs/tuning/rbf.md.  SIMD paths for the distances: K_RBF_U8_PATHS (AVX2
 * on x86, NEON on aarch64; both kernels), bit-identical to the portable C
 * (tests/test_rbf_paths.c).
 *
 * All functions are pure apart from writing their outputs; no allocation;
 * loops bounded by the compile-time sizes and the image width.
 */
#ifndef K_RBF_U8_H
#define K_RBF_U8_H

#include <stdint.h>

#include "lrv_kernel.h"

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

/* The SIMD paths k_rbf_u8 and k_rbf_row_u8 have in this build (LRV_PATH_BIT mask). */
#define K_RBF_U8_PATHS                                      \
    (LRV_PATH_BIT(LRV_PATH_PORTABLE)                        \
     | (LRV_BUILD_X86 ? LRV_PATH_BIT(LRV_PATH_AVX2) : 0u)   \
     | (LRV_BUILD_NEON ? LRV_PATH_BIT(LRV_PATH_NEON) : 0u))

/* Caller-owned (static) model, 40600 bytes; fill it with k_rbf_model_init. */
typedef struct {
    uint8_t centre[K_RBF_CENTRES][K_RBF_DIM_PAD];   /* window order, zero padded */
    uint32_t beta_uq0_32[K_RBF_CENTRES];            /* Q0.32 */
    uint32_t exp_uq2_30[K_RBF_EXP_N + 1];           /* E[i] above, Q2.30 */
    uint32_t magic;                                 /* K_RBF_MODEL_MAGIC once built */
} k_rbf_model_t;
_Static_assert(sizeof(k_rbf_model_t) == 40600, "k_rbf_model_t is 40600 bytes");

/* The float twin's model: the unpadded centres and real widths. */
typedef struct {
    uint8_t centre[K_RBF_CENTRES][K_RBF_DIM];       /* window order */
    double beta[K_RBF_CENTRES];                     /* >= 0 */
} k_rbf_model_ref_t;

/* The three u8 planes a window is read from: each dims.w x dims.h, rows
 * stride bytes apart (dims.w <= stride <= K_RBF_MAX_DIM).  Read only. */
typedef struct {
    const uint8_t *y, *u, *v;
    int32_t stride;
} k_rbf_planes_t;

/* A window's top-left pixel. */
typedef struct {
    int32_t x0, y0;
} k_rbf_window_t;

/* Settings of k_rbf_row_u8: the strip's first row y0 and the column step
 * between windows (>= 1). */
typedef struct {
    int32_t y0;
    int32_t x_step;
} k_rbf_row_params_t;

/* Number of windows k_rbf_row_u8 writes: (width - 10) / x_step + 1, or 0
 * when width < 10 or x_step < 1. */
#define K_RBF_ROW_WINDOWS(width, x_step) \
    ((width) < K_RBF_WIN || (x_step) < 1 ? 0 : ((width) - K_RBF_WIN) / (x_step) + 1)

/* Builds the model from centres in window order and their widths (an
 * init-time builder: 2049 calls of lrv_exp_det).  LRV_ERR_ARG on NULL;
 * model untouched on error. */
lrv_status_t k_rbf_model_init(const uint8_t centres[K_RBF_CENTRES][K_RBF_DIM],
                              const uint32_t beta_uq0_32[K_RBF_CENTRES], k_rbf_model_t *model);

/* The 100 features of the window whose top-left pixel is win.
 *   ctx   ctx->path, the highest SIMD path to use (no scratch: buf may be
 *         NULL)
 *   m     a model built by k_rbf_model_init (read only)
 *   dims  width and height of the planes, 10..K_RBF_MAX_DIM
 *   img   the planes and their stride
 *   win   0 <= x0 <= dims.w - 10, 0 <= y0 <= dims.h - 10
 *   feat_q1_14  the features D_j, Q1.14 0..16384
 * LRV_ERR_ARG on a NULL pointer (ctx, m, img, a plane, feat_q1_14);
 * LRV_ERR_SIZE on dims or the stride; LRV_ERR_RANGE on ctx->path outside
 * lrv_path_t or a window not inside the image; LRV_ERR_STATE on a model not
 * built.  feat_q1_14 is untouched on error. */
lrv_status_t k_rbf_u8(const k_ctx_t *ctx, const k_rbf_model_t *m, k_dims_t dims, const k_rbf_planes_t *img,
                      k_rbf_window_t win, int16_t feat_q1_14[K_RBF_CENTRES]);

/* Every window of the 10-row strip starting at row params->y0, at columns
 * x = 0, x_step, 2 x_step, ... while x + 10 <= dims.w: *n_windows =
 * K_RBF_ROW_WINDOWS(dims.w, x_step) feature vectors written to
 * feat_q1_14[n][100], each identical to k_rbf_u8 at (x, y0).  ctx, m, dims
 * and img as k_rbf_u8; max_windows is feat_q1_14's capacity in windows.
 * LRV_ERR_ARG on a NULL pointer (params and n_windows included);
 * LRV_ERR_SIZE on dims, the stride or max_windows below the count;
 * LRV_ERR_RANGE on ctx->path, x_step < 1 or y0 outside 0..dims.h - 10;
 * LRV_ERR_STATE on a model not built.  Outputs untouched on error. */
lrv_status_t k_rbf_row_u8(const k_ctx_t *ctx, const k_rbf_model_t *m, const k_rbf_row_params_t *params,
                          k_dims_t dims, const k_rbf_planes_t *img, int32_t max_windows, int16_t *feat_q1_14,
                          int32_t *n_windows);

/* Float twin of k_rbf_u8: exp(-beta[j] * ||X - K^j||^2) in double (exp by
 * lrv_exp_det, no libm), straight from the unpadded centres.  dims, img and
 * win as k_rbf_u8.  LRV_ERR_ARG on a NULL pointer, LRV_ERR_SIZE on dims or
 * the stride, LRV_ERR_RANGE on the window; feat untouched on error. */
lrv_status_t k_rbf_u8_ref(const k_rbf_model_ref_t *m, k_dims_t dims, const k_rbf_planes_t *img,
                          k_rbf_window_t win, double feat[K_RBF_CENTRES]);

#endif
