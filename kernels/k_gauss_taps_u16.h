/* k_gauss_taps_u16.h - quantized Gaussian taps that sum exactly to one
 * (k_gauss.h: the UQ1.15 format and the family's bounds).
 *
 * Tap i of n sits at offset x_i = i - (n - 1) / 2 (half-integer offsets for
 * even n), ideal weight w_i = exp(-x_i^2 / (2 sigma^2)) / sum_j exp(-x_j^2 /
 * (2 sigma^2)).  The exponential is lrv_exp_det() (lrv_math.h): double with
 * + - * / only, so the taps are bit-identical on every IEEE target (x86-64,
 * aarch64, i686 with SSE2) whatever its libm.
 *
 * Quantization, symmetric by construction: the taps of one half (outermost
 * first) are cumulative roundings, q_k = round(32768 * S_k / W) -
 * round(32768 * S_{k-1} / W) with S_k the double partial sums of the ideal
 * weights and W their total, rounded to nearest, ties away from zero
 * (lrv_round_f64_s32); this is error diffusion with the error carried
 * exactly.  The half is mirrored; for odd n the centre takes 32768 - 2 *
 * sum(half), so the taps sum to exactly 32768.  Then the half is sorted to
 * be non-decreasing toward the centre (sorting keeps the sum, the symmetry
 * and the 1-LSB error bound), and should an odd kernel's centre come out
 * below its neighbours (only for kernels flatter than about 2 LSB between
 * neighbours) the largest pair gives 1 LSB per side to the centre until it
 * is not.
 *
 * Guarantees: symmetric, non-increasing from the centre out, summing to
 * exactly 32768, each tap within 1 LSB of 32768 * w_i and the centre within
 * 2 LSB (tests/test_gauss_taps.c checks all n at many sigmas).
 *
 * sigma <= 0 picks OpenCV's default for the size, sigma = 0.3 * ((n - 1) / 2
 * - 1) + 0.8 (OpenCV itself uses fixed tables instead for n <= 9; lrv never
 * does).
 *
 * Init-time or per-window work (double arithmetic, no per-pixel loop); pure,
 * no allocation, loops bounded by n_taps; the half's weights and taps are
 * on the stack (K_GAUSS_MAX_TAPS / 2 + 1 of each).
 */
#ifndef K_GAUSS_TAPS_U16_H
#define K_GAUSS_TAPS_U16_H

#include <stdint.h>

#include "k_gauss.h"
#include "lrv_status.h"

/* n_taps in 1..K_GAUSS_MAX_TAPS, sigma finite (<= 0: OpenCV's default for
 * n_taps).  taps_uq1_15 gets n_taps UQ1.15 taps as above.  LRV_ERR_ARG on
 * NULL, LRV_ERR_SIZE on n_taps out of range, LRV_ERR_RANGE on a non-finite
 * sigma; taps_uq1_15 is not written on error. */
lrv_status_t k_gauss_taps_u16(int32_t n_taps, float sigma, uint16_t *taps_uq1_15);

/* Float twin: the ideal normalized weights w_i (sum 1) in double, before
 * quantization, n_taps of them into w.  (It uses lrv_exp_det too, so no
 * flight object links libm's exp; tests/test_gauss_taps.c checks that
 * against libm and tests/test_host_gauss.c these weights against
 * cv::getGaussianKernel.)  Same checks and errors. */
lrv_status_t k_gauss_taps_u16_ref(int32_t n_taps, float sigma, double *w);

#endif
