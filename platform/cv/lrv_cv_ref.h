/* lrv_cv_ref.h - OpenCV reference implementations behind a C interface (host
 * only): what lrv's kernels are compared and benchmarked against. */
#ifndef LRV_CV_REF_H
#define LRV_CV_REF_H

#include <stdint.h>

#include "lrv_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* cv::StereoBM on a rectified RGB pair (converted to grey with cv::cvtColor):
 * num_disp a multiple of 16, block odd in 5..255.  disp16 gets OpenCV's
 * fixed-point disparity x16, and 0 wherever StereoBM returns an invalid
 * (negative) value, width*height entries.  Runs single-threaded. */
lrv_status_t lrv_cv_stereobm(const uint8_t *left_rgb, const uint8_t *right_rgb, int width, int height,
                             int num_disp, int block, uint16_t *disp16);

/* Draws text (OpenCV Hershey simplex, white on a dark box) into an RGB image. */
void lrv_cv_put_text(uint8_t *rgb, int width, int height, int x, int y, double scale, const char *text);

#ifdef __cplusplus
}
#endif

#endif
