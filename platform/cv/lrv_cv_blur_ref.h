/* lrv_cv_blur_ref.h - cv::GaussianBlur and cv::getGaussianKernel behind a C
 * interface (host only): the references the Gaussian family (k_gauss.h:
 * k_gauss_taps_u16, k_gauss_sep_u8) is tested and benchmarked against.
 * Every call runs OpenCV single-threaded (cv::setNumThreads(1), as
 * lrv_cv_stereobm does). */
#ifndef LRV_CV_BLUR_REF_H
#define LRV_CV_BLUR_REF_H

#include <stdint.h>

#include "lrv_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    LRV_CV_BORDER_REPLICATE = 0,      /* cv::BORDER_REPLICATE: aaaa|abcd|dddd (k_gauss_sep_u8's) */
    LRV_CV_BORDER_REFLECT_101 = 1     /* cv::BORDER_REFLECT_101, OpenCV's default: dcb|abcd|cba */
} lrv_cv_border_t;

/* cv::GaussianBlur of a grey u8 image (width x height, row-major, no
 * padding) with a ksize x ksize kernel (odd, 1..255) of the given sigma in
 * both directions (sigma <= 0: OpenCV's default for ksize).  OpenCV 4 takes
 * its bit-exact 8-bit path here: taps quantized to Q8 by error diffusion,
 * Q8.8 intermediate.  out gets width * height bytes; in and out may not
 * overlap.  LRV_ERR_ARG on NULL, bad sizes or OpenCV errors. */
lrv_status_t lrv_cv_gaussian_blur_u8(const uint8_t *in, int width, int height, int ksize, double sigma,
                                     lrv_cv_border_t border, uint8_t *out);

/* The same blur computed in double (the input converted to CV_64F, OpenCV's
 * double kernel): the unquantized truth both 8-bit paths approximate. */
lrv_status_t lrv_cv_gaussian_blur_f64(const uint8_t *in, int width, int height, int ksize, double sigma,
                                      lrv_cv_border_t border, double *out);

/* cv::getGaussianKernel(ksize, sigma, CV_64F): ksize weights summing to 1.
 * Note OpenCV substitutes fixed tables for small ksize (up to 9 in 4.6)
 * when sigma <= 0; pass sigma > 0 to compare Gaussians. */
lrv_status_t lrv_cv_gaussian_kernel(int ksize, double sigma, double *w);

#ifdef __cplusplus
}
#endif

#endif
