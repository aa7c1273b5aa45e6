/* k_gray_u8.h - RGB to grey, 8-bit, OpenCV's fixed-point COLOR_RGB2GRAY.
 *
 * gray = (R * 9798 + G * 19235 + B * 3735 + 2^14) >> 15, the BT.601 luma
 * weights 0.299, 0.587, 0.114 in Q15 (they sum to exactly 2^15, so white
 * stays 255), rounded to nearest with ties up (the sum is never negative,
 * so that is lrv_fixed.h's ties-away-from-zero rule).  Accumulator u32, at
 * most 255 * 32768 + 16384 < 2^24; the result is at most 255: no saturation.
 * Bit-identical to cv::cvtColor(..., COLOR_RGB2GRAY) on CV_8UC3 in OpenCV 4
 * (checked on all 2^24 colours against OpenCV 4.6).  The Q14 weights
 * 4899, 9617, 1868 with +2^13 >> 14 differ from OpenCV 4's result by 1 on
 * 0.26% of the colours.
 *
 * rgb: width*height pixels, 3 bytes each in R, G, B order, row-major, no
 * padding; gray: width*height bytes.  gray may not overlap rgb.
 * Errors: LRV_ERR_ARG for a NULL pointer, LRV_ERR_SIZE for width or height
 * outside 1..K_GRAY_MAX_DIM (gray is then not written). */
#ifndef K_GRAY_U8_H
#define K_GRAY_U8_H

#include <stdint.h>

#include "lrv_status.h"

#define K_GRAY_R_UQ0_15 9798u
#define K_GRAY_G_UQ0_15 19235u
#define K_GRAY_B_UQ0_15 3735u
#define K_GRAY_MAX_DIM 16384

lrv_status_t k_gray_u8(int width, int height, const uint8_t *rgb, uint8_t *gray);

#endif
