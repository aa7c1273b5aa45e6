/* k_gray_u8.h - RGB to grey, 8-bit, OpenCV's fixed-point COLOR_RGB2GRAY.
 *
 * gray = (R * 9798 + G * 19235 + B * 3735) / 2^15, the BT.601 luma weights
 * 0.299, 0.587, 0.114 in UQ0.15 (they sum to exactly 2^15, so white stays
 * 255), rounded to nearest, ties away from zero
 * (lrv_rshift_round_u32_bounded; the sum is never negative, so that is
 * OpenCV's half up).  Accumulator 32 bits, at most 255 * 32768 < 2^24; the
 * result is at most 255: no saturation.
 *
 * No float twin: the reference is OpenCV itself.  Bit-identical to
 * cv::cvtColor(..., COLOR_RGB2GRAY) on CV_8UC3 in OpenCV 4, checked on all
 * 2^24 colours (tests/test_host_stereo.c, against OpenCV 4.6).  Why these
 * Q15 weights and not OpenCV's Q14 YUV ones: docs/tuning/gray.md.
 *
 * rgb: dims.w * dims.h pixels, 3 bytes each in R, G, B order, row-major, no
 * padding; gray: dims.w * dims.h bytes.  gray may not overlap rgb.
 * Errors: LRV_ERR_ARG for a NULL pointer, LRV_ERR_SIZE for dims outside
 * 1..K_GRAY_MAX_DIM (gray is then not written).  No scratch, no SIMD paths
 * (no ctx); pure, no allocation. */
#ifndef K_GRAY_U8_H
#define K_GRAY_U8_H

#include <stdint.h>

#include "lrv_kernel.h"

#define K_GRAY_R_UQ0_15 9798u
#define K_GRAY_G_UQ0_15 19235u
#define K_GRAY_B_UQ0_15 3735u
#define K_GRAY_MAX_DIM 16384

lrv_status_t k_gray_u8(k_dims_t dims, const uint8_t *rgb, uint8_t *gray);

#endif
