/* k_yuv_u8.h - RGB to YUV, 8-bit, OpenCV's fixed-point COLOR_RGB2YUV
 * (BT.601 luma, analogue U and V scaled by 0.492 and 0.877, offset 128),
 * written as three planes (the pyramid's Y is contrast-normalised on its
 * own, seed 4.3).
 *
 * Q1.14 coefficients, every sum in int32 (|.| < 2^23), rounded to nearest:
 *   Y = (R * 4899 + G * 9617 + B * 1868) / 2^14                 (>= 0, <= 255)
 *   U = sat_u8(((B - Y) * 8061  + 128 * 2^14) / 2^14)
 *   V = sat_u8(((R - Y) * 14369 + 128 * 2^14) / 2^14)
 * with the rounded Y inside U and V, as OpenCV does; sat_u8 is
 * lrv_sat_s32_to_u8.  The roundings are lrv_rshift_round_u32_bounded (half
 * up); U's and V's signed sums get it after a bias of 256 * 2^14 that makes
 * them non-negative (taken off again before the saturation).  Half up is
 * OpenCV's rule and lrv's ties away from zero for every non-negative sum; the
 * two differ only on negative ties, which saturate to 0 either way.  Y needs
 * no saturation (<= 255: the weights sum to 16384).  Bit-identical to
 * cv::cvtColor(..., COLOR_RGB2YUV) on CV_8UC3 in OpenCV 4.6, checked on all
 * 2^24 colours (tests/test_host_warp.c).
 *
 * rgb: dims.w * dims.h pixels of R, G, B bytes, row-major, no padding; y,
 * u, v: dims.w * dims.h bytes each, none overlapping rgb.  LRV_ERR_ARG for a
 * NULL pointer, LRV_ERR_SIZE for dims outside 1..K_YUV_MAX_DIM (nothing
 * written then).  No scratch, no SIMD paths (no ctx); pure, no allocation. */
#ifndef K_YUV_U8_H
#define K_YUV_U8_H

#include <stdint.h>

#include "lrv_kernel.h"

#define K_YUV_R2Y_Q1_14 4899
#define K_YUV_G2Y_Q1_14 9617
#define K_YUV_B2Y_Q1_14 1868
#define K_YUV_B2U_Q1_14 8061     /* 0.492 */
#define K_YUV_R2V_Q1_14 14369    /* 0.877 */
#define K_YUV_MAX_DIM 16384

lrv_status_t k_yuv_u8(k_dims_t dims, const uint8_t *rgb, uint8_t *y, uint8_t *u, uint8_t *v);

/* Float twin: Y = 0.299 R + 0.587 G + 0.114 B, U = 0.492111 (B - Y) + 128,
 * V = 0.877283 (R - Y) + 128 in double with the unrounded Y, each rounded
 * to nearest and clamped to 0..255.  Within 1 DN of k_yuv_u8 (all 2^24
 * colours, tests/test_yuv.c).  Same errors. */
lrv_status_t k_yuv_u8_ref(k_dims_t dims, const uint8_t *rgb, uint8_t *y, uint8_t *u, uint8_t *v);

#endif
