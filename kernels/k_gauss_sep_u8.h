/* k_gauss_sep_u8.h - dense separable Gaussian blur of a u8 image, the same
 * UQ1.15 taps across and down (k_gauss.h: the format and the bounds).
 *
 * Borders replicated (cv::BORDER_REPLICATE: indices clamped to the image,
 * valid for any size and any kernel length), anchor at tap n / 2 (integer
 * division, OpenCV's default anchor):
 *   h(x, y) = sum_i t[i] * in(clamp(x + i - n/2), y) / 2^7
 *             u8 x UQ1.15 summed in uint32 (<= 255 * 2^15 < 2^23), rounded
 *             to nearest, ties away from zero (lrv_rshift_round_u32_bounded),
 *             kept as UQ8.8 in uint16_t (<= 65280);
 *   out(x, y) = sum_j t[j] * h(x, clamp(y + j - n/2)) / 2^23
 *             UQ8.8 x UQ1.15 summed in uint32 (<= 65280 * 2^15 < 2^31),
 *             rounded the same way to u8.  Neither sum can exceed 255.5 *
 *             2^23, so the result needs no saturation (it goes through
 *             lrv_sat_s32_to_u8 anyway).
 * Taps must sum to at most 32768 (they are unsigned, so non-negative): that
 * is what bounds every accumulator above, and it is checked.  Symmetric
 * taps (checked once per call) let the horizontal pass add the two mirrored
 * samples first: the same integer sum, so the result is identical.
 *
 * Scratch (ctx->buf, 4-byte aligned): the UQ8.8 horizontal pass (h rows of
 * a stride of w rounded up to 16 uint16_t) and one padded input row (that
 * many bytes + n_taps - 1, rounded up to 4): K_GAUSS_SEP_U8_BUFFER_SIZE(w,
 * h, n_taps) bytes.  No SIMD paths (ctx->path is not used).  On the stack:
 * the vertical pass's table of up to K_GAUSS_MAX_TAPS row pointers.  Pure
 * otherwise, no allocation, loops bounded by the dimensions.
 * Implementation notes: docs/tuning/gauss_sep.md.
 */
#ifndef K_GAUSS_SEP_U8_H
#define K_GAUSS_SEP_U8_H

#include <stddef.h>
#include <stdint.h>

#include "k_gauss.h"
#include "lrv_kernel.h"

/* The taps (caller-owned): n_taps in 1..K_GAUSS_MAX_TAPS UQ1.15 values
 * summing to at most 32768, e.g. from k_gauss_taps_u16. */
typedef struct {
    const uint16_t *taps;
    int32_t n_taps;
} k_gauss_sep_params_t;

#define K_GAUSS_SEP_U8_STRIDE(w) (((size_t)(w) + 15u) & ~(size_t)15u)
#define K_GAUSS_SEP_U8_BUFFER_SIZE(w, h, n) \
    (K_GAUSS_SEP_U8_STRIDE(w) * (size_t)(h) * 2u + ((K_GAUSS_SEP_U8_STRIDE(w) + (size_t)(n) - 1u + 3u) & ~(size_t)3u))

/* Scratch bytes k_gauss_sep_u8 needs for p->n_taps and dims (the macro
 * above); 0 for NULL p or n_taps or dims out of range. */
size_t k_gauss_sep_u8_get_buffer_size(const k_gauss_sep_params_t *p, k_dims_t dims);

/* in, out: dims.w x dims.h bytes, row-major, dims in 1..K_GAUSS_MAX_DIM;
 * in and out must not overlap.  LRV_ERR_ARG on NULL (ctx, p, p->taps, in,
 * out, scratch) or scratch not 4-byte aligned, LRV_ERR_SIZE on n_taps or
 * dims out of range or scratch smaller than the buffer size, LRV_ERR_RANGE
 * on taps summing above 32768 or a ctx->path outside lrv_path_t; out is not
 * written on error. */
lrv_status_t k_gauss_sep_u8(const k_ctx_t *ctx, const k_gauss_sep_params_t *p, k_dims_t dims, const uint8_t *in,
                            uint8_t *out);

/* Float twin: the same taps as exact fractions, the same borders and
 * anchor, a direct 2-D sum per pixel in double with no intermediate
 * rounding, rounded to nearest and clamped to 0..255; within 1 DN of
 * k_gauss_sep_u8.  No scratch.  Same errors (without the ctx ones). */
lrv_status_t k_gauss_sep_u8_ref(const k_gauss_sep_params_t *p, k_dims_t dims, const uint8_t *in, uint8_t *out);

#endif
