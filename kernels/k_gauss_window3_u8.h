/* k_gauss_window3_u8.h - the Gaussian-weighted ground, footline and
 * obstacle fractions of one classifier window (seed 4.4.3) over a map of
 * flag bytes (k_gauss.h: the flag bits, the UQ1.15 taps and the bounds).
 *
 * For each flag bit c (bit0 ground, bit1 footline, bit2 obstacle; the other
 * bits are ignored), row sums r_c(y) = sum_i taps_x[i] * bit_c(x0 + i, y)
 * (<= 32768; the three are formed together in 21-bit lanes of one uint64,
 * which cannot carry), then a_c = sum_j taps_y[j] * r_c(y0 + j) (<= 2^30 in
 * uint32: two guard bits left) and out_c = a_c / 2^15 rounded to nearest,
 * ties away from zero (lrv_rshift_round_u32_bounded: a_c is never negative).
 * No saturation is needed: out_c <= 32768.  A window full of one flag gives
 * exactly 32768 for taps that sum to 32768.  Pixels outside the image weigh
 * 0 (no renormalization).
 *
 * Pure, no scratch, no allocation; loops bounded by nx * ny.
 */
#ifndef K_GAUSS_WINDOW3_U8_H
#define K_GAUSS_WINDOW3_U8_H

#include <stdint.h>

#include "k_gauss.h"
#include "lrv_kernel.h"

/* The window's taps across and down (from k_gauss_taps_u16 or any UQ1.15
 * taps): nx and ny in 1..K_GAUSS_MAX_TAPS are the window's width and
 * height, each set summing to at most 32768.  The caller owns the arrays. */
typedef struct {
    const uint16_t *taps_x;   /* nx taps, UQ1.15 */
    int32_t nx;
    const uint16_t *taps_y;   /* ny taps, UQ1.15 */
    int32_t ny;
} k_gauss_window_params_t;

/* The window's top-left pixel in the map; any int32 values (the window may
 * lie partly or wholly outside the image). */
typedef struct {
    int32_t x, y;
} k_gauss_window_origin_t;

/* flags: dims.w x dims.h bytes, row-major, dims in 1..K_GAUSS_MAX_DIM.
 * out_uq1_15[c] gets fraction c (0 ground, 1 footline, 2 obstacle) in
 * 0..32768.  LRV_ERR_ARG on NULL (p, its taps, flags, out), LRV_ERR_SIZE on
 * nx, ny or dims out of range, LRV_ERR_RANGE on taps summing above 32768;
 * out is not written on error. */
lrv_status_t k_gauss_window3_u8(const k_gauss_window_params_t *p, k_dims_t dims, const uint8_t *flags,
                                k_gauss_window_origin_t origin, uint16_t out_uq1_15[3]);

/* Float twin: the same sums in double, the taps as exact fractions, out[c]
 * in 0..1 with no rounding (so within 2^-16 of out_uq1_15[c] / 32768).
 * Same checks and errors. */
lrv_status_t k_gauss_window3_u8_ref(const k_gauss_window_params_t *p, k_dims_t dims, const uint8_t *flags,
                                    k_gauss_window_origin_t origin, double out[3]);

#endif
