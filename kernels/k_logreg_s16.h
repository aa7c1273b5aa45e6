/* k_logreg_s16.h - the online classifier of seed 4.6: five logistic
 * regressions over the 100 features of one window, their forward pass
 * (k_logreg_forward_s16, k_logreg_forward_s16.c) and one stochastic-gradient
 * step with weight decay toward the default weights W0 (k_logreg_sgd_s16,
 * k_logreg_sgd_s16.c), in fixed point; the targets of a label
 * (k_logreg_target, k_logreg_s16.c) and the float twins.
 *
 * Classes: lrv_class.h's numbering, in every array and mask bit here
 * (weights, targets, outputs): 0 super-ground, 1 ground, 2 footline,
 * 3 obstacle, 4 super-obstacle.
 *
 * Formats.
 *   x_q1_14   int16_t Q1.14 feature, [-2, 2 - 2^-14].  The RBF extractor
 *           (k_rbf_u8.h) writes Q1.14 directly (0..16384); a conv feature in
 *           int8 Q0.7 converts exactly with k_logreg_x_from_q0_7() (x * 128).
 *   w, b    int32_t Q8.23 (weight * 2^23), held within +-K_LOGREG_W_MAX
 *           (+-128.0) by every step (why 32 bits: docs/tuning/logreg.md).
 *   p_uq0_16   uint16_t Q0.16 probability, 0..65535 (1.0 itself is not
 *           representable; see the sigmoid).
 *   t_uq1_16   uint32_t Q1.16 target, 0..65536 (65536 = 1.0 exactly, so a hard
 *           label is exact; the supervisor's Q15 label fractions convert by
 *           << 1).  Larger values are LRV_ERR_RANGE.
 *   lr_q0_31, decay_q0_31   int32_t Q0.31 in [0, 1 - 2^-31]; negative is
 *           LRV_ERR_RANGE.  lr is per sample; decay is the fraction of
 *           (w - w0) removed per sample that trains the class.
 *
 * Forward, per class c:
 *   acc = sum_j w[c][j] * x[j] + b[c] * 2^14     int64, Q37; |acc| < 2^53 for
 *                                               any int32 weights, no overflow
 *   p   = sigmoid(acc / 2^37) as below.
 * Sigmoid by table: S[i] = round(2^30 / (1 + exp(-i/128))), i = 0..2048
 * (z in [0, 16] at steps of 1/128; exp is lrv_exp_det, so the table is
 * the same on every target; tests/test_logreg.c regenerates every entry).
 * For m = |acc|: i = m >> 30, f = (m >> 14) & 0xffff (16 fraction bits of
 * the step); i >= 2048 gives v = 2^30, else
 *   v = S[i] + round((S[i+1] - S[i]) * f / 2^16)     (uint64, Q2.30)
 *   q = round(v / 2^14)                              (Q0.16, 0..65536)
 * both non-negative and rounded half up, i.e. ties away from zero
 * (lrv_udiv_round_u64), and p = min(q, 65535) for acc >= 0, p = 65536 - q
 * for acc < 0, so p(z) + p(-z) = 65536 except where p(z) clamps.  Error
 * against the exact sigmoid: table rounding 2^-31, linear interpolation <=
 * (1/128)^2 / 8 * max|sigmoid''| (0.0962) = 7.3e-7 = 0.05 LSB, truncation of
 * z to 2^-23 <= 0.002 LSB, the tail beyond |z| = 16 <= 0.008 LSB, final
 * rounding 0.5 LSB: <= 0.56 LSB of Q0.16 where p is not clamped; where
 * 65536 * sigmoid(z) exceeds 65535 (z > 11.09) the clamp adds up to 1 LSB
 * (tests/test_logreg.c checks both bounds; measured figures in
 * docs/tuning/logreg.md).
 *
 * SGD step (k_logreg_sgd_s16), one sample: p = forward(w, x) for all five
 * classes first (written to p_uq0_16_out if not NULL); then for every class
 * c whose bit is set in active_mask, with e = t[c] - p[c] (Q0.16, int32) and
 * g = lr * e (int64, Q47, |g| < 2^47), clamp to +-K_LOGREG_W_MAX:
 *   w[c][j] = clamp(w + round(g * x[j] / 2^38) - round(decay * (w - w0) / 2^31))
 *   b[c]    = clamp(b + round(g / 2^24)        - round(decay * (b - b0) / 2^31))
 * (the bias is a weight on a constant input of 1.0 = 2^14 in Q1.14, and
 * round(g * 2^14 / 2^38) = round(g / 2^24)).  Everything is exact in int64
 * for any int32 w and w0 (|g * x| < 2^62, |w - w0| < 2^32 so
 * |decay * (w - w0)| < 2^63); round is lrv's rule, to nearest with ties
 * away from zero: lrv_rshift_round_s64_bounded for the gradient term
 * (|g x| < 2^62), lrv_rshift_round_s64 for the decay term; the clamp is
 * lrv_clamp_s64.  This is
 * w += lr * (t - p) * x - decay * (w - w0): the gradient of the binomial
 * cross-entropy -t log p - (1 - t) log(1 - p) is -(t - p) x.  Classes whose
 * bit is clear are left untouched, decay included: the sample is not in
 * their training set.
 *
 * Decay toward W0.  With zero gradient (lr = 0) each active step maps the
 * offset d = w - w0 to d - round(decay * d / 2^31): geometric with factor
 * (1 - decay) while |decay * d| >= 2^30, and the step is zero, so d stops,
 * once |d| * decay < 2^30, i.e. within 2^30 / decay_q0_31 LSB of W0 (32 LSB
 * = 3.8e-6 for decay 2^-6); decay_q0_31 = 2^31 - 1 moves any |d| < 2^30
 * exactly onto W0 in one step.
 *
 * Saturation.  Every weight and bias a step writes is clamped to
 * [-K_LOGREG_W_MAX, K_LOGREG_W_MAX], whatever lr, decay, x, t, w and w0
 * are (w0 outside the bound pulls weights onto the bound, not past it): a
 * step cannot overflow (the worst gradient term is lr * 65536 * 32768 /
 * 2^38 < 2^24 LSB = 2.0 per step).
 *
 * Modified one-against-the-rest (seed 4.6): a sample labelled L is a
 * positive of regression L and a negative of every other one, except that
 * super-ground and ground are never each other's negatives, nor
 * super-obstacle and obstacle: those classes' mask bits are clear.
 * k_logreg_target() builds (t, mask) from a label and its probability.
 *
 * Cost per vector: forward 500 int64 multiply-adds; SGD step 500 more and
 * up to 1000 rounded shifts (timings: docs/tuning/logreg.md).  SIMD paths:
 * K_LOGREG_S16_PATHS (AVX2 on x86, NEON on aarch64; both kernels),
 * bit-identical to the portable C (tests/test_logreg_paths.c).
 * All functions are pure: no state, no allocation, loops bounded by the
 * compile-time sizes (and n for the forward pass).
 */
#ifndef K_LOGREG_S16_H
#define K_LOGREG_S16_H

#include <stdint.h>

#include "lrv_class.h"
#include "lrv_kernel.h"

#define K_LOGREG_CLASSES  LRV_CLASSES              /* one regression per class of lrv_class.h */
#define K_LOGREG_FEATURES 100

#define K_LOGREG_X_FRAC   14                       /* features Q1.14 */
#define K_LOGREG_W_FRAC   23                       /* weights, biases Q8.23 */
#define K_LOGREG_P_FRAC   16                       /* p, t Q0.16 */
#define K_LOGREG_ONE_Q1_14  16384
#define K_LOGREG_ONE_UQ1_16  65536u
#define K_LOGREG_W_MAX    ((int32_t)1 << 30)       /* |w|, |b| <= 128.0 */

/* Sigmoid table: z in [0, 16] at 2^-K_LOGREG_SIG_STEP_LOG2 steps. */
#define K_LOGREG_SIG_STEP_LOG2 7
#define K_LOGREG_SIG_N         2048

#define K_LOGREG_MAX_BATCH 65536                   /* bound on n of the forward pass */

/* The SIMD paths k_logreg_forward_s16 and k_logreg_sgd_s16 have in this
 * build (LRV_PATH_BIT mask). */
#define K_LOGREG_S16_PATHS                                  \
    (LRV_PATH_BIT(LRV_PATH_PORTABLE)                        \
     | (LRV_BUILD_X86 ? LRV_PATH_BIT(LRV_PATH_AVX2) : 0u)   \
     | (LRV_BUILD_NEON ? LRV_PATH_BIT(LRV_PATH_NEON) : 0u))

typedef struct {
    int32_t w[K_LOGREG_CLASSES][K_LOGREG_FEATURES];   /* Q8.23 */
    int32_t b[K_LOGREG_CLASSES];                      /* Q8.23 */
} k_logreg_weights_t;

/* Settings of k_logreg_sgd_s16. */
typedef struct {
    int32_t lr_q0_31;                   /* learning rate per sample, Q0.31, >= 0 */
    int32_t decay_q0_31;                /* decay toward W0 per trained sample, Q0.31, >= 0 */
} k_logreg_sgd_params_t;

/* Float twin of the weights (the references below). */
typedef struct {
    double w[K_LOGREG_CLASSES][K_LOGREG_FEATURES];
    double b[K_LOGREG_CLASSES];
} k_logreg_weights_ref_t;

/* Float twin of the settings: rates as reals, >= 0. */
typedef struct {
    double lr;
    double decay;
} k_logreg_sgd_params_ref_t;

/* An int8 Q0.7 conv feature as Q1.14 (exact). */
static inline int16_t k_logreg_x_from_q0_7(int8_t v)
{
    return (int16_t)((int32_t)v * 128);
}

/* The five probabilities of each of n feature vectors: x_q1_14[n][100] ->
 * p_uq0_16[n][5].  ctx->path is the highest SIMD path to use (no scratch:
 * buf may be NULL); n in 0..K_LOGREG_MAX_BATCH.  LRV_ERR_ARG on a NULL
 * pointer, LRV_ERR_SIZE on n, LRV_ERR_RANGE on ctx->path outside
 * lrv_path_t; p_uq0_16 untouched on error. */
lrv_status_t k_logreg_forward_s16(const k_ctx_t *ctx, const k_logreg_weights_t *w, int32_t n,
                                  const int16_t *x_q1_14, uint16_t *p_uq0_16);

/* One SGD step on one sample (see above).  ctx as k_logreg_forward_s16;
 * p_uq0_16_out (may be NULL) gets the forward pass before the update; w is
 * updated in place.  w0 may alias w (each element is read before it is
 * written; the decay then does nothing).  x, t and p_uq0_16_out must not
 * overlap w.  LRV_ERR_ARG on a NULL ctx, p, w0, x, t or w; LRV_ERR_RANGE on
 * ctx->path, a mask with bits above LRV_CLASS_ALL_MASK, a negative lr or
 * decay or a target above 65536.  On an error nothing is written. */
lrv_status_t k_logreg_sgd_s16(const k_ctx_t *ctx, const k_logreg_sgd_params_t *p, const k_logreg_weights_t *w0,
                              const int16_t *x_q1_14, const uint32_t t_uq1_16[K_LOGREG_CLASSES],
                              uint8_t active_mask, uint16_t p_uq0_16_out[K_LOGREG_CLASSES],
                              k_logreg_weights_t *w);

/* Target and mask of a sample labelled `label` (0..4) with probability
 * p_uq1_16 (0..65536; 65536 for a hard label, the supervisor's p = G or O
 * for ground and obstacle): t[label] = p_uq1_16, the rest 0; mask = all
 * five classes, minus ground for a super-ground sample and super-ground for
 * a ground one, minus super-obstacle for an obstacle sample and obstacle
 * for a super-obstacle one.  LRV_ERR_ARG on NULL, LRV_ERR_RANGE on a label
 * out of range or p_uq1_16 > 65536; outputs untouched on error. */
lrv_status_t k_logreg_target(int label, uint32_t p_uq1_16, uint32_t t_uq1_16[K_LOGREG_CLASSES],
                             uint8_t *active_mask);

/* Float twins, in double with the exact sigmoid (through lrv_exp_det, no
 * libm), arguments in the kernels' order without ctx: the forward pass of
 * n vectors (x[n][100] -> p[n][5]; LRV_ERR_ARG on NULL, LRV_ERR_SIZE on n),
 * and the same SGD step w += lr (t - p) x - decay (w - w0) on active
 * classes, weights clamped to +-128.0 (LRV_ERR_ARG on NULL, LRV_ERR_RANGE on
 * the mask or a negative or NaN lr or decay).  Outputs untouched on error. */
lrv_status_t k_logreg_forward_s16_ref(const k_logreg_weights_ref_t *w, int32_t n, const double *x, double *p);
lrv_status_t k_logreg_sgd_s16_ref(const k_logreg_sgd_params_ref_t *p, const k_logreg_weights_ref_t *w0,
                                  const double *x, const double t[K_LOGREG_CLASSES], uint8_t active_mask,
                                  double p_out[K_LOGREG_CLASSES], k_logreg_weights_ref_t *w);

#endif
