/* k_warp_affine_u8.h - affine warp of an RGB u8 image with bilinear
 * interpolation: one horizon-levelled pyramid row (seed 4.3) cut out of the
 * camera image.  Bit-identical to OpenCV 4's cv::warpAffine(src, dst, M,
 * size, INTER_LINEAR | WARP_INVERSE_MAP, BORDER_CONSTANT (0) or
 * BORDER_REPLICATE) for the M of k_warp_affine_params_from_corners()
 * (tests/test_host_warp.c checks it on Middlebury images).
 *
 * Coordinates.  Pixel centres are at integer coordinates, as in OpenCV:
 * destination pixel (dx, dy) samples the source at
 *     sx = m0 * dx + m1 * dy + m2,   sy = m3 * dx + m4 * dy + m5
 * where source pixel (i, j) has its centre at (i, j) (so the image covers
 * [-0.5, w - 0.5] x [-0.5, h - 0.5]).  The map is the inverse one, dst ->
 * src (OpenCV's WARP_INVERSE_MAP).  m_i are int64_t in Q31.32 (value *
 * 2^32), bounded: |m0|, |m1|, |m3|, |m4| <= K_WARP_AFFINE_MAX_GAIN (source pixels
 * per destination pixel) and |m2|, |m5| <= K_WARP_AFFINE_MAX_OFFSET pixels, so every
 * sample position has |sx|, |sy| < 2^20 and every product below is exact in
 * int64 and in double (below 2^53).
 *
 * Fixed point, OpenCV's pipeline (AB_BITS 10, INTER_BITS 5):
 *   row term    X0(dy) = round((m1 * dy + m2) / 2^22) + 16      Q10, int32
 *   column term A(dx)  = round((m0 * dx) / 2^22)                Q10, int32
 *   X = floor((X0 + A) / 32)  Q5: sx_i = floor(X / 32), fx = X mod 32,
 * and the same for Y with m3, m4, m5.  The +16 turns the floor into a
 * rounding of the Q10 coordinate to the nearest 1/32 pixel.  The two
 * roundings are lrv's (to nearest, ties away from zero); OpenCV rounds the
 * same exact values (double, exact here) with cvRound, ties to even.  The
 * two agree because k_warp_affine_params_from_corners() makes ties impossible:
 * m0 and m3 odd (an odd m0 times dx < 2^13 has at most 12 trailing zero bits,
 * a tie needs exactly 21), m1 and m4 even and m2 and m5 odd (m1 * dy + m2 is
 * odd).  (Params built otherwise still work; they may then differ from
 * OpenCV by 1/1024 px at exact ties.)  The roundings are
 * lrv_rshift_round_s64_bounded (|m * d + m2| < 2^52).  The floors are not
 * roundings (OpenCV's split of a coordinate into pixel and fraction; no
 * lrv_fixed.h helper floors): they shift the Q10 value biased by 2^30 in
 * uint32_t, never a negative number.
 * Weights: bilinear in Q10, w00 = (32 - fx)(32 - fy), w01 = fx (32 - fy),
 * w10 = (32 - fx) fy, w11 = fx fy, summing to exactly 1024 (OpenCV's Q15
 * table is these times 32, except its (0, 0) entry, 32767/0/0/1, which
 * gives the same result: the top-left sample).
 *   out = (w00 p00 + w01 p01 + w10 p10 + w11 p11) / 2^10
 * accumulated in uint32_t (<= 1024 * 255 < 2^18), rounded to nearest, ties
 * away from zero (lrv_rshift_round_u32_bounded; the sum is non-negative, so
 * that is OpenCV's half up); the result is <= 255, no saturation needed.
 *
 * Border.  K_WARP_AFFINE_BORDER_ZERO: a sample outside the source reads 0 (so a
 * destination pixel whose 2x2 support straddles the edge fades to black
 * there; cv::BORDER_CONSTANT with 0).  K_WARP_AFFINE_BORDER_REPLICATE: each sample
 * coordinate is clamped to the image (cv::BORDER_REPLICATE).  Which to use
 * for pyramid rows, and why zero is the default of
 * k_warp_affine_params_from_corners: docs/tuning/warp_affine.md.
 *
 * No scratch, no SIMD paths (so no ctx).  Pure, no allocation, loops
 * bounded by the dimensions.
 */
#ifndef K_WARP_AFFINE_U8_H
#define K_WARP_AFFINE_U8_H

#include <stdint.h>

#include "lrv_kernel.h"

#define K_WARP_AFFINE_FRAC_BITS   32                 /* m_i are Q31.32 */
#define K_WARP_AFFINE_MAX_DIM     4096               /* bound on every width and height */
#define K_WARP_AFFINE_MAX_GAIN    64                 /* |m0|, |m1|, |m3|, |m4| in px/px */
#define K_WARP_AFFINE_MAX_OFFSET  262144             /* |m2|, |m5| in px (2^18) */
#define K_WARP_AFFINE_COORD_BITS  5                  /* bilinear fractions in 1/32 px */

typedef enum {
    K_WARP_AFFINE_BORDER_ZERO = 0,                   /* outside samples read 0 */
    K_WARP_AFFINE_BORDER_REPLICATE = 1               /* sample coordinates clamped to the image */
} k_warp_affine_border_t;

typedef struct {
    int64_t m[6];                             /* inverse map dst -> src, Q31.32 (see above) */
    k_warp_affine_border_t border;
} k_warp_affine_params_t;

/* The map that sends the destination rectangle's corners, in pixel-edge
 * coordinates (the image covers [0, dst.w] x [0, dst.h]), to three source
 * points in the source's pixel-edge coordinates (source pixel (i, j) covers
 * [i, i+1] x [j, j+1]):
 *     dst (0, 0) -> src_corners[0]   (A: top left)
 *     dst (dst.w, 0) -> src_corners[1]   (B: top right)
 *     dst (0, dst.h) -> src_corners[2]   (D: bottom left)
 * (the fourth corner, C, follows: an affine map keeps parallelograms).  In
 * centre coordinates (dx = ex - 0.5, sx = u - 0.5) that is
 *     m0 = (Bx - Ax) / dst.w,  m1 = (Dx - Ax) / dst.h,
 *     m2 = Ax - 0.5 + 0.5 (m0 + m1),   and the same for y,
 * computed in double (+ - * / only) and rounded to Q31.32, then the parity
 * fix above (m0, m2, m3, m5 odd, m1, m4 even: a change of at most 2^-32).
 * border is set to K_WARP_AFFINE_BORDER_ZERO.  Init-time (per row, no
 * per-pixel work).  LRV_ERR_ARG on NULL, LRV_ERR_SIZE on dst dimensions
 * outside 1..K_WARP_AFFINE_MAX_DIM, LRV_ERR_RANGE on a non-finite corner or
 * a coefficient beyond its bound; p is unchanged on error. */
lrv_status_t k_warp_affine_params_from_corners(k_warp_affine_params_t *p, const float src_corners[3][2],
                                               k_dims_t dst);

/* Warps: src_rgb is src_dims.w x src_dims.h pixels of R, G, B bytes,
 * row-major, no padding; dst_rgb gets dst_dims.w x dst_dims.h such pixels.
 * Every destination pixel is written.  src and dst may not overlap.
 * LRV_ERR_ARG on NULL pointers, LRV_ERR_SIZE on dimensions outside
 * 1..K_WARP_AFFINE_MAX_DIM, LRV_ERR_RANGE on an unknown border or
 * coefficients outside their bounds; dst is not written on error. */
lrv_status_t k_warp_affine_u8(const k_warp_affine_params_t *p, k_dims_t src_dims, const uint8_t *src_rgb,
                              k_dims_t dst_dims, uint8_t *dst_rgb);

/* Float twin: the same map with m_i / 2^32 as exact doubles, no coordinate
 * quantization (sx = exact value, weights from sx - floor(sx)), the same
 * borders, the bilinear value in double rounded to nearest (ties away from
 * zero) u8.  Same checks and errors. */
lrv_status_t k_warp_affine_u8_ref(const k_warp_affine_params_t *p, k_dims_t src_dims, const uint8_t *src_rgb,
                                  k_dims_t dst_dims, uint8_t *dst_rgb);

#endif
