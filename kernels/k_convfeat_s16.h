/* k_convfeat_s16.h - the convolutional feature extractor of seed 4.5.3 (SPEC
 * 4 "Features"), run convolutionally over one pyramid row: every 3x12x25 YUV
 * window on a 4-pixel column step gives 100 features.
 *
 * Network (channels x rows x columns):
 *   input     3 x 12 x W            Y, U, V planes, W = dims.w >= 25
 *   layer 1   20 maps, 7x6 kernels (rows x cols), each map sees one channel:
 *             maps 0-7 Y, 8-13 U, 14-19 V (K_CONVFEAT_MAP_CHANNEL); + bias,
 *             hardtanh                               -> 20 x 6 x (W - 5)
 *   pooling   max over 1x4, column stride 4          -> 20 x 6 x P,
 *             P = floor((W - 5) / 4) (columns 4P .. W - 6 of layer 1 dropped)
 *   layer 2   6x5 kernels on the 369 {input map, output map} pairs of
 *             k_convfeat_table; + bias, hardtanh     -> 100 x 1 x N,
 *             N = P - 4 = K_CONVFEAT_N_OUT(W)
 * Y, U and V stay separate: outputs 0-49 are fed only by Y maps (4 of the 8
 * each, 200 kernels), 50-74 only by U maps (50-65 take 3, 66-74 take 4 of
 * the 6: 84 kernels), 75-99 only by V maps (75-89 take 3, 90-99 take 4: 85
 * kernels).  No two outputs share an input set; within Y and U every input
 * map feeds exactly 25 and 14 outputs, within V one map 15 and five 14 (85
 * is not divisible by 6); every pair of input maps shares 10-11 (Y), 6-7
 * (U), 6-8 (V) outputs.  The table is sorted by output, then input map, and
 * w2 holds the kernels in that order.
 *
 * Which columns.  Feature vector k (0 <= k < N) is exactly the network on the
 * window of input columns 4k .. 4k + 24 (all 12 rows): layer-2 column k reads
 * pooled columns k .. k + 4, pooled column p the layer-1 columns
 * 4p .. 4p + 3, layer-1 column x the input columns x .. x + 5.  The last
 * (W - 5) mod 4 input columns (0..3) feed no output.  A 12x25 window alone
 * (W = 25) gives 6x20 after layer 1, 6x5 after pooling, N = 1.
 *
 * PyTorch form of the float twin (what a trainer must build): input
 * x[1, 3, 12, W]; layer 1 = three Conv2d(1, n, (7, 6)) with n = 8, 6, 6 on
 * the Y, U, V slices, outputs concatenated in that order; Hardtanh(-1, 1);
 * MaxPool2d((1, 4)) (stride = kernel, floor); layer 2 = Conv2d(20, 100,
 * (6, 5)) whose weight is multiplied by the fixed 0/1 mask of
 * k_convfeat_table (weight[o, m] = w2[t] for table entry t = {m, o}, zero
 * elsewhere); Hardtanh(-1, 1).  Output feature k = y2[0, :, 0, k].
 *
 * Fixed point.
 *   input    yuv_q5_10: int16 Q5.10, [-32, 32) in steps of 2^-10 (the format
 *            k_contrast_norm_u8 writes Y in; U and V centred at 0 from u8
 *            are exact in it as (u - 128) * 4).
 *   weights  int8; w1 = real * 2^w1_frac (w1_frac in 4..15), w2 = real *
 *            2^w2_frac (w2_frac in 0..15): a per-layer power-of-two scale,
 *            chosen by the weight generator so the largest kernel tap fits.
 *   biases   int32 in the accumulator's format: b1 = real * 2^(10 + w1_frac),
 *            b2 = real * 2^(14 + w2_frac); |b| <= K_CONVFEAT_BIAS_MAX.
 *   maps     layer-1/pooled maps and the features feat_q1_14: int16 Q1.14
 *            in [-16384, 16384], i.e. [-1, 1] with both ends exact; the
 *            online classifier (k_logreg_s16.h) takes them as they are.
 * Accumulation is exact in int32: a layer-1 sum has 42 products of at most
 * 2^15 * 2^7 (< 2^27.5 together), a layer-2 sum at most 4 kernels x 30
 * products of at most 2^14 * 2^7 (< 2^28), plus |bias| <= 2^30, so
 * |acc| < 2^31 and nothing wraps (every partial sum is a sum of a subset of
 * the same terms, so any summation order is exact too).  Requantisation,
 * once per stored value: out = clamp(round(acc / 2^shift), -16384, 16384)
 * with shift1 = 10 + w1_frac - 14 = w1_frac - 4, shift2 = w2_frac,
 * rounding to nearest with ties away from zero (lrv_rshift_round_s32); the
 * rounding error is <= 2^-15.  Activation: hardtanh, which is that clamp
 * (lrv_clamp_s32; no saturation elsewhere).  Max pooling is applied to the
 * layer-1 accumulators before requantisation: rounding and clamping are
 * monotone non-decreasing, so max(q(a_i)) == q(max(a_i)) exactly.  Why
 * these formats and this activation: docs/tuning/convfeat.md.
 *
 * Cost per feature vector (window step 4): layer 1 4 columns x 20 maps x 6
 * rows x 42 taps = 20160 MACs, layer 2 369 x 30 = 11070 MACs.  SIMD paths:
 * K_CONVFEAT_S16_PATHS below (SSE2 and AVX2 on x86, NEON on aarch64), each
 * bit-identical to the portable C (tests/test_convfeat_paths.c).
 *
 * Pure; no allocation, no globals but the const table; loops bounded by
 * dims.w <= K_CONVFEAT_MAX_W.
 */
#ifndef K_CONVFEAT_S16_H
#define K_CONVFEAT_S16_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_kernel.h"

#define K_CONVFEAT_IN_C      3        /* Y, U, V */
#define K_CONVFEAT_IN_H      12       /* rows of a pyramid row and of a window: dims.h */
#define K_CONVFEAT_WIN_W     25       /* columns of one window: the least dims.w */
#define K_CONVFEAT_STEP      4        /* columns between consecutive windows */
#define K_CONVFEAT_MAPS1     20       /* layer-1 maps */
#define K_CONVFEAT_K1_H      7
#define K_CONVFEAT_K1_W      6
#define K_CONVFEAT_POOL      4        /* 1x4 max pooling, stride 4 */
#define K_CONVFEAT_L1_H      6        /* rows after layer 1 (12 - 7 + 1) */
#define K_CONVFEAT_K2_H      6
#define K_CONVFEAT_K2_W      5
#define K_CONVFEAT_KERNELS2  369      /* layer-2 kernels = entries of k_convfeat_table */
#define K_CONVFEAT_FEATURES  100      /* layer-2 maps = features per window */
#define K_CONVFEAT_MAX_IN2   4        /* most input maps of one layer-2 output */
#define K_CONVFEAT_MAX_W     8192     /* bound on dims.w */
#define K_CONVFEAT_IN_FRAC   10       /* input Q5.10 */
#define K_CONVFEAT_OUT_FRAC  14       /* maps and features Q1.14 */
#define K_CONVFEAT_ONE       16384    /* 1.0 in Q1.14, hardtanh's bound */
#define K_CONVFEAT_BIAS_MAX  (INT32_C(1) << 30)

/* The SIMD paths k_convfeat_s16 has in this build (LRV_PATH_BIT mask). */
#define K_CONVFEAT_S16_PATHS                                          \
    (LRV_PATH_BIT(LRV_PATH_PORTABLE)                                  \
     | (LRV_BUILD_X86 ? LRV_PATH_BIT(LRV_PATH_SSE2) | LRV_PATH_BIT(LRV_PATH_AVX2) : 0u) \
     | (LRV_BUILD_NEON ? LRV_PATH_BIT(LRV_PATH_NEON) : 0u))

/* Channel (0 Y, 1 U, 2 V) of layer-1 map m. */
#define K_CONVFEAT_MAP_CHANNEL(m) ((m) < 8 ? 0 : (m) < 14 ? 1 : 2)

/* Pooled columns P and feature vectors N of a row of width w (w >= 25). */
#define K_CONVFEAT_POOLED_W(w) (((w) - 5) / 4)
#define K_CONVFEAT_N_OUT(w)    (K_CONVFEAT_POOLED_W(w) - 4)
/* Scratch bytes of k_convfeat_s16 for a row of width w (25..K_CONVFEAT_MAX_W):
 * the pooled maps, 20 x 6 x P int16, 2-byte aligned.  For static buffers;
 * k_convfeat_s16_get_buffer_size() is the checked twin. */
#define K_CONVFEAT_S16_BUFFER_SIZE(w) \
    ((size_t)K_CONVFEAT_MAPS1 * K_CONVFEAT_L1_H * (size_t)K_CONVFEAT_POOLED_W(w) * sizeof(int16_t))
/* Scratch bytes of k_convfeat_s16_ref, any width: one window's pooled maps,
 * 20 x 6 x 5 double (4800 bytes), aligned for double. */
#define K_CONVFEAT_S16_REF_BUFFER_SIZE \
    ((size_t)K_CONVFEAT_MAPS1 * K_CONVFEAT_L1_H * (size_t)K_CONVFEAT_POOLED_W(K_CONVFEAT_WIN_W) * sizeof(double))
_Static_assert(K_CONVFEAT_S16_REF_BUFFER_SIZE == 4800, "k_convfeat_s16_ref scratch is 4800 bytes");

/* Layer-2 connections {input map, output map}, sorted by output then input. */
extern const uint16_t k_convfeat_table[K_CONVFEAT_KERNELS2][2];

/* Quantised weights (the params of the kernel); formats above. */
typedef struct {
    int8_t  w1[K_CONVFEAT_MAPS1][K_CONVFEAT_K1_H][K_CONVFEAT_K1_W];   /* real * 2^w1_frac */
    int32_t b1[K_CONVFEAT_MAPS1];                                      /* real * 2^(10 + w1_frac) */
    int     w1_frac;                                                   /* 4..15, shift1 = w1_frac - 4 */
    int8_t  w2[K_CONVFEAT_KERNELS2][K_CONVFEAT_K2_H][K_CONVFEAT_K2_W]; /* table order, real * 2^w2_frac */
    int32_t b2[K_CONVFEAT_FEATURES];                                   /* real * 2^(14 + w2_frac) */
    int     w2_frac;                                                   /* 0..15, shift2 = w2_frac */
} k_convfeat_weights_t;

/* Real-valued weights of the float twin (what PyTorch trains). */
typedef struct {
    float w1[K_CONVFEAT_MAPS1][K_CONVFEAT_K1_H][K_CONVFEAT_K1_W];
    float b1[K_CONVFEAT_MAPS1];
    float w2[K_CONVFEAT_KERNELS2][K_CONVFEAT_K2_H][K_CONVFEAT_K2_W];
    float b2[K_CONVFEAT_FEATURES];
} k_convfeat_weights_ref_t;

/* Scratch bytes k_convfeat_s16 needs for dims (K_CONVFEAT_S16_BUFFER_SIZE(dims.w));
 * 0 if dims.w is outside 25..K_CONVFEAT_MAX_W or dims.h is not 12. */
size_t k_convfeat_s16_get_buffer_size(k_dims_t dims);

/* Features of every window of one pyramid row.
 *   ctx         scratch (ctx->buf, ctx->size) of at least
 *               k_convfeat_s16_get_buffer_size(dims) bytes, 2-byte aligned,
 *               contents on return unspecified; ctx->path the highest SIMD
 *               path to use (k_ctx_init)
 *   w           quantised weights (read only)
 *   dims        w: row width 25..K_CONVFEAT_MAX_W; h: K_CONVFEAT_IN_H (12)
 *   yuv_q5_10   Q5.10, three planes of 12 x dims.w, row-major: sample
 *               (c, r, x) at yuv_q5_10[(c * 12 + r) * dims.w + x]
 *   feat_q1_14  Q1.14, K_CONVFEAT_N_OUT(dims.w) x 100: feature o of the
 *               window at columns 4k .. 4k + 24 at feat_q1_14[k * 100 + o]
 *   n_out       gets K_CONVFEAT_N_OUT(dims.w)
 * LRV_ERR_ARG on a NULL pointer (ctx, its buf included) or misaligned
 * scratch; LRV_ERR_SIZE on dims or too small a scratch; LRV_ERR_RANGE on
 * ctx->path outside lrv_path_t, or w1_frac, w2_frac or a bias out of
 * range.  feat_q1_14 and n_out are untouched on error.  yuv_q5_10, the
 * scratch and feat_q1_14 must not overlap. */
lrv_status_t k_convfeat_s16(const k_ctx_t *ctx, const k_convfeat_weights_t *w, k_dims_t dims,
                            const int16_t *yuv_q5_10, int16_t *feat_q1_14, int32_t *n_out);

/* Scratch bytes k_convfeat_s16_ref needs (K_CONVFEAT_S16_REF_BUFFER_SIZE);
 * 0 if dims are outside what k_convfeat_s16 takes. */
size_t k_convfeat_s16_ref_get_buffer_size(k_dims_t dims);

/* Float twin: the PyTorch function above, window by window, in double with
 * a float result (features in [-1, 1]).  Arguments as k_convfeat_s16 but
 * real values: yuv and feat in the same layout; ctx's scratch at least
 * K_CONVFEAT_S16_REF_BUFFER_SIZE bytes aligned for double (ctx->path is
 * checked, not used: the twin has one path).  LRV_ERR_ARG on a NULL pointer
 * or misaligned scratch, LRV_ERR_SIZE on dims or scratch size, LRV_ERR_RANGE
 * on ctx->path; feat and n_out untouched on error. */
lrv_status_t k_convfeat_s16_ref(const k_ctx_t *ctx, const k_convfeat_weights_ref_t *w, k_dims_t dims,
                                const float *yuv, float *feat, int32_t *n_out);

#endif
