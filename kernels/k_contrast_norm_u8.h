/* k_contrast_norm_u8.h - the seed's Y contrast normalisation (4.3): every
 * luminance pixel divided by a smooth 16x16 weighted mean of its
 * neighbourhood plus one,
 *     out(x, y) = Y(x, y) / (sum_{i,j} K_i K_j Y(x + i - 8, y + j - 8) + 1),
 * i, j in 0..15, K the 16 UQ1.15 taps of k_gauss_taps_u16(16, sigma) (sum
 * exactly 32768, symmetric; default sigma K_CONTRAST_NORM_SIGMA).  Anchor:
 * tap 8 (OpenCV's default for an even kernel, ksize / 2), so the window of
 * pixel x is x - 8 .. x + 7 and its centre sits half a pixel before x, in
 * both directions.  Borders replicated (indices clamped,
 * cv::BORDER_REPLICATE).  Y is in DN (0..255), so a flat area of level c
 * gives c / (c + 1): about 1 for any but the darkest levels, and a shadow
 * that divides a textured area's brightness by 3 leaves its normalised
 * values nearly unchanged (tests/test_contrast_norm.c bounds by how much).
 *
 * Fixed point (every rounding to nearest, ties away from zero, of a
 * non-negative value, with the lrv_fixed.h helper named):
 *   h(x, y) = sum_i K_i Y(clamp(x + i - 8), y) / 2^7
 *             u8 x UQ1.15 in uint32 (<= 255 * 2^15 < 2^23), kept as UQ8.8
 *             in uint16_t (<= 65280); lrv_rshift_round_u32_bounded.
 *             Symmetric taps multiply the sum of the two mirrored samples
 *             (the same integer sum).
 *   s(x, y) = sum_j K_j h(x, clamp(y + j - 8))
 *             UQ8.8 x UQ1.15 in uint32 (<= 65280 * 2^15 < 2^31): UQ8.23.
 *   D(x, y) = s / 2^11 + 4096       UQ8.12 in uint32, 4096..2^20: the
 *             weighted mean plus one; lrv_rshift_round_u32_bounded.
 *   out     = Y * 2^22 / D          Q5.10 in int16_t (value * 1024):
 *             Y * 2^22 < 2^30, an unsigned division, lrv_udiv_round_u32;
 *             saturated to 32767 by lrv_sat_s32_to_s16.
 * Saturation only for out >= 32 (a pixel more than 32 times brighter than
 * its neighbourhood's weighted mean plus one: only an isolated bright point
 * on black can reach it; the largest possible value is about 48).
 * Accumulated error against the exact formula (the same taps as fractions):
 * |D error| <= 2^-9 + 2^-13 and the output rounding (2^-11);
 * tests/test_contrast_norm.c asserts the bound derived from it.
 *
 * Scratch (ctx->buf, 4-byte aligned): the UQ8.8 horizontal pass (h rows of
 * a stride of w rounded up to 16 uint16_t), one uint32_t row of vertical
 * sums and one padded input row: K_CONTRAST_NORM_U8_BUFFER_SIZE(w, h)
 * bytes (a compile-time constant for static buffers).  No SIMD paths
 * (ctx->path is not used).  Pure otherwise, no allocation, loops bounded by
 * the dimensions.  How the default sigma was chosen:
 * docs/tuning/contrast_norm.md.
 */
#ifndef K_CONTRAST_NORM_U8_H
#define K_CONTRAST_NORM_U8_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_kernel.h"

#define K_CONTRAST_NORM_TAPS     16
#define K_CONTRAST_NORM_ANCHOR   8                     /* tap at offset 0 */
#define K_CONTRAST_NORM_SIGMA    3.0f                  /* default sigma in px */
#define K_CONTRAST_NORM_MAX_DIM  4096
#define K_CONTRAST_NORM_ONE_Q5_10  1024                /* 1.0 in the output's Q5.10 */

#define K_CONTRAST_NORM_STRIDE(w) (((size_t)(w) + 15u) & ~(size_t)15u)
#define K_CONTRAST_NORM_U8_BUFFER_SIZE(w, h) \
    (K_CONTRAST_NORM_STRIDE(w) * (size_t)(h) * 2u + K_CONTRAST_NORM_STRIDE(w) * 4u + K_CONTRAST_NORM_STRIDE(w) + 16u)

typedef struct {
    uint16_t taps[K_CONTRAST_NORM_TAPS];               /* UQ1.15, symmetric, sum 32768 */
} k_contrast_norm_params_t;

/* taps = k_gauss_taps_u16(16, sigma).  LRV_ERR_ARG on NULL, LRV_ERR_RANGE
 * for sigma not finite and > 0 (p unchanged then).  Init-time: the taps use
 * double arithmetic. */
lrv_status_t k_contrast_norm_params_init(k_contrast_norm_params_t *p, float sigma);

/* Scratch bytes for dims (K_CONTRAST_NORM_U8_BUFFER_SIZE), 0 for dims
 * outside 1..K_CONTRAST_NORM_MAX_DIM. */
size_t k_contrast_norm_u8_get_buffer_size(k_dims_t dims);

/* y: dims.w x dims.h luminance bytes, row-major; out_q5_10: as many Q5.10
 * values.  LRV_ERR_ARG on NULL (ctx, p, y, out, scratch) or scratch not
 * 4-byte aligned, LRV_ERR_SIZE on dims outside 1..K_CONTRAST_NORM_MAX_DIM
 * or scratch smaller than the buffer size, LRV_ERR_RANGE on taps not
 * symmetric or not summing to 32768, or a ctx->path outside lrv_path_t.
 * out is not written on error. */
lrv_status_t k_contrast_norm_u8(const k_ctx_t *ctx, const k_contrast_norm_params_t *p, k_dims_t dims,
                                const uint8_t *y, int16_t *out_q5_10);

/* Float twin: the same taps as exact fractions (K_i / 32768), the same
 * window, anchor and borders, out = Y / (weighted sum + 1) in double with no
 * intermediate rounding.  No scratch; same errors (without the ctx ones). */
lrv_status_t k_contrast_norm_u8_ref(const k_contrast_norm_params_t *p, k_dims_t dims, const uint8_t *y,
                                    double *out);

#endif
