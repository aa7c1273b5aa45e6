/* k_gauss_q15.h - quantized Gaussian taps that sum exactly to one, the
 * weighted G/F/O fractions of one classifier window (seed 4.4.3) and a dense
 * separable blur of a u8 image.
 *
 * Taps.  Format u1_15: uint16_t holding weight * 32768, so one is 32768.
 * (Unsigned because a one-tap kernel, or a narrow sigma, puts the whole
 * 32768 in the centre tap, which int16_t cannot hold.)  Tap i of n sits at
 * offset x_i = i - (n - 1) / 2 (half-integer offsets for even n), ideal
 * weight w_i = exp(-x_i^2 / (2 sigma^2)) / sum_j exp(-x_j^2 / (2 sigma^2)).
 * The exponential is lrv_exp_det(): range reduction by ln 2 (Cody-Waite,
 * two constants) and a degree-13 Taylor polynomial, in double with + - * /
 * only, so the taps are bit-identical on every IEEE target (x86-64, aarch64,
 * i686 with SSE2) whatever its libm.  Quantization, symmetric by
 * construction: the taps of one half (outermost first) are cumulative
 * roundings, q_k = round(32768 * S_k / W) - round(32768 * S_{k-1} / W) with
 * S_k the double partial sums of the ideal weights; this is error diffusion
 * with the error carried exactly.  The half is mirrored; for odd n the
 * centre takes 32768 - 2 * sum(half), so the taps sum to exactly 32768.
 * Then the half is sorted to be non-decreasing toward the centre (sorting
 * keeps the sum, the symmetry and the 1-LSB error bound), and should an odd
 * kernel's centre come out below its neighbours (only for kernels flatter
 * than about 2 LSB between neighbours) the largest pair gives 1 LSB per side
 * to the centre until it is not.  Result: symmetric, non-increasing from the
 * centre out, summing to 32768, each tap within 1 LSB of 32768 * w_i and the
 * centre within 2 LSB (tests/test_gauss.c measures both).  sigma <= 0 picks
 * OpenCV's default for the size, sigma = 0.3 * ((n - 1) / 2 - 1) + 0.8
 * (OpenCV itself uses fixed tables instead for n <= 9; lrv never does).
 *
 * Window fractions.  k_gauss_window3_u8: for each flag bit c (bit0 ground,
 * bit1 footline, bit2 obstacle), row sums r_c(y) = sum_i tx[i] * bit_c
 * (<= 32768; the three are formed together in 21-bit lanes of one uint64,
 * which cannot carry), then a_c = sum_j ty[j] * r_c(y0 + j) (<= 2^30,
 * uint32; two guard bits left) and out = (a_c + 2^14) >> 15, i.e. round to nearest
 * with ties away from zero (all terms are non-negative).  A window full of
 * one flag gives exactly 32768 for taps that sum to 32768.  Pixels outside
 * the image weigh 0 (no renormalization).
 *
 * Dense blur.  k_gauss_sep_u8, borders replicated (cv::BORDER_REPLICATE:
 * indices clamped to the image, valid for any size and any kernel length),
 * anchor at tap n / 2 (integer division, OpenCV's default anchor):
 *   h(x, y) = (sum_i t[i] * in(clamp(x + i - n/2), y) + 2^6) >> 7
 *             u8 x u1_15 summed in uint32 (<= 255 * 2^15 < 2^23), stored in
 *             uint16_t as Q8.8 (<= 65280), rounded half up (= ties away);
 *   out(x, y) = (sum_j t[j] * h(x, clamp(y + j - n/2)) + 2^22) >> 23
 *             Q8.8 x u1_15 summed in uint32 (<= 65280 * 2^15 < 2^31), rounded
 *             half up to u8.  Neither sum can exceed 255.5 * 2^23, so the
 *             result needs no saturation (it is clamped to 255 anyway).
 * Taps must be non-negative (they are unsigned) with sum <= 32768; that is
 * what bounds every accumulator above, and it is checked (LRV_ERR_RANGE).
 * In the horizontal pass, symmetric taps (checked once per call) multiply
 * the sum of the two mirrored samples (u8 + u8 <= 510): the same integer
 * sum with half the multiplies, so the result is identical either way.  Both
 * passes run over blocks of 16 pixels (rows padded to a multiple of 16 in
 * scratch) with u16 x u16 -> u32 products, which gcc -O2 vectorizes.
 *
 * All kernels are pure; no allocation; loops bounded by the dimensions.
 */
#ifndef K_GAUSS_Q15_H
#define K_GAUSS_Q15_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"

#define K_GAUSS_MAX_TAPS 255
#define K_GAUSS_ONE_UQ1_15  32768        /* one in u1_15 */
#define K_GAUSS_MAX_DIM  8192         /* bound on width and height of the images */

#define K_GAUSS_FLAG_GROUND   0x01u
#define K_GAUSS_FLAG_FOOTLINE 0x02u
#define K_GAUSS_FLAG_OBSTACLE 0x04u

/* n_taps in 1..255, sigma finite (<= 0: OpenCV's default for n).  taps gets
 * n_taps u1_15 taps summing to exactly 32768, symmetric, non-increasing from
 * the centre out.  LRV_ERR_ARG on NULL or a non-finite sigma, LRV_ERR_SIZE on
 * n_taps out of range. */
lrv_status_t k_gauss_taps_u16(int n_taps, float sigma, uint16_t *taps);

/* Float twin: the ideal normalized weights w_i (sum 1) in double, before
 * quantization.  (It uses lrv_exp_det too, so no flight object links
 * libm's exp; tests/test_gauss.c checks that against libm and
 * tests/test_host_gauss.c these weights against cv::getGaussianKernel.) */
lrv_status_t k_gauss_taps_u16_ref(int n_taps, float sigma, double *w);

/* Weighted G, F, O fractions of the window (x0, y0, nx, ny) of a width x
 * height map of flag bytes: out_uq1_15[c] in 0..32768.  nx, ny in 1..255, taps
 * with sums <= 32768 each (LRV_ERR_RANGE otherwise).  x0, y0 may put the
 * window partly or wholly outside the image (|x0|, |y0| <= K_GAUSS_MAX_DIM). */
lrv_status_t k_gauss_window3_u8(const uint16_t *taps_x, int nx, const uint16_t *taps_y, int ny,
                                int width, int height, const uint8_t *flags, int x0, int y0,
                                int32_t out_uq1_15[3]);

/* Float twin: the same sums in double, fractions in 0..1. */
lrv_status_t k_gauss_window3_u8_ref(const uint16_t *taps_x, int nx, const uint16_t *taps_y, int ny,
                                 int width, int height, const uint8_t *flags, int x0, int y0,
                                 double out[3]);

/* Scratch bytes k_gauss_sep_u8 needs: the Q8.8 horizontal pass (height rows
 * of width rounded up to 16 uint16_t) and one padded input row (that many
 * bytes + n_taps - 1, rounded up to 4).  0 for invalid arguments.
 * Compile-time twin for static buffers: K_GAUSS_SEP_U8_BUFFER_SIZE. */
#define K_GAUSS_SEP_U8_STRIDE(w) (((size_t)(w) + 15u) & ~(size_t)15u)
#define K_GAUSS_SEP_U8_BUFFER_SIZE(w, h, n) \
    (K_GAUSS_SEP_U8_STRIDE(w) * (size_t)(h) * 2u + ((K_GAUSS_SEP_U8_STRIDE(w) + (size_t)(n) - 1u + 3u) & ~(size_t)3u))
size_t k_gauss_sep_u8_get_buffer_size(int width, int height, int n_taps);

/* Dense separable blur, the same taps across and down: width, height in
 * 1..K_GAUSS_MAX_DIM, n_taps in 1..255, scratch of at least
 * k_gauss_sep_u8_get_buffer_size() bytes, 4-byte aligned.  in and out must
 * not overlap.  LRV_ERR_ARG on NULL or misaligned scratch, LRV_ERR_SIZE on
 * dimensions or scratch, LRV_ERR_RANGE on taps summing above 32768. */
lrv_status_t k_gauss_sep_u8(const uint16_t *taps, int n_taps, int width, int height, const uint8_t *in,
                            void *scratch, size_t scratch_bytes, uint8_t *out);

/* Float twin: the same taps as exact fractions, the same borders and anchor,
 * both passes in double with no intermediate rounding, the result rounded to
 * nearest and clamped to 0..255. */
lrv_status_t k_gauss_sep_u8_ref(const uint16_t *taps, int n_taps, int width, int height, const uint8_t *in,
                             uint8_t *out);

#endif
