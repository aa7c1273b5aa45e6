/* k_region_moments_s16.h - count, mean and variance of plane distances per
 * image region: the statistics of the moments filter (seed 4.4.2, SPEC 4).
 *
 * The image is cut into non-overlapping region_w x region_h regions (10 x 10
 * in the seed), ceil(width / region_w) across and ceil(height / region_h)
 * down, row-major; the regions of the last column and row are cut short by
 * the image edge and hold only the pixels inside it.  A pixel counts when its
 * valid byte is non-zero; dist_mm of other pixels is never read for the sum.
 *
 * Arithmetic, exact: n = number of valid pixels, sx = sum x and sxx = sum x^2
 * in int64 (|sx| <= 65535 * 32768 < 2^31, sxx <= 65535 * 2^30 < 2^46), so
 *   mean = sx / n                     rounded to nearest, ties away from zero
 *   var  = (n * sxx - sx^2) / n^2     rounded to nearest, ties away from zero
 * (the population variance E[x^2] - E[x]^2 as an exact fraction; the
 * numerator is in [0, 2^62] by Cauchy-Schwarz, the quotient is formed in
 * uint64 and at most 32767.5^2 < 2^31; both divisions by
 * lrv_udiv_round_u64 on the magnitudes, whose num + den / 2 cannot wrap).  mean is saturated to int16 (only
 * -32768 itself reaches the bound), var to int32 (never reached).  An empty
 * region gets count 0, mean 0, var 0.  region_w * region_h <= 65535 so the
 * count fits uint16.  Pure, no allocation, loops bounded by the image.
 * Notes: docs/tuning/region_moments.md.
 */
#ifndef K_REGION_MOMENTS_S16_H
#define K_REGION_MOMENTS_S16_H

#include <stdint.h>

#include "lrv_kernel.h"

#define K_REGION_MOMENTS_MAX_DIM      8192    /* bound on width and height */
#define K_REGION_MOMENTS_MAX_AREA     65535   /* bound on region_w * region_h (uint16 count) */
#define K_REGION_MOMENTS_DEFAULT_SIZE 10      /* the seed's 10 x 10 pixel regions */

/* Regions of a w x h image: ceil(w / rw) * ceil(h / rh) (for sizing outputs). */
#define K_REGION_MOMENTS_COUNT(w, h, rw, rh) \
    ((((w) + (rw) - 1) / (rw)) * (((h) + (rh) - 1) / (rh)))

typedef struct {
    int region_w, region_h;           /* pixels, >= 1, product <= K_REGION_MOMENTS_MAX_AREA */
} k_region_moments_params_t;

#define K_REGION_MOMENTS_PARAMS_DEFAULT { K_REGION_MOMENTS_DEFAULT_SIZE, K_REGION_MOMENTS_DEFAULT_SIZE }

typedef struct {
    uint16_t count;                   /* valid pixels in the region */
    int16_t mean_mm;                  /* rounded mean distance, mm */
    int32_t var_mm2;                  /* rounded population variance, mm^2 */
} k_region_stat_t;

/* Float twin's result: the same statistics in double. */
typedef struct {
    int count;
    double mean_mm, var_mm2;
} k_region_stat_ref_t;

/* out gets K_REGION_MOMENTS_COUNT(dims.w, dims.h, region_w, region_h)
 * entries, row-major; dist_mm and valid are dims.w x dims.h, packed.
 * LRV_ERR_ARG on NULL, LRV_ERR_SIZE on dims outside
 * 1..K_REGION_MOMENTS_MAX_DIM or region sizes outside their bounds; out is
 * untouched on error.  No allocation. */
lrv_status_t k_region_moments_s16(const k_region_moments_params_t *p, k_dims_t dims,
                                  const int16_t *dist_mm, const uint8_t *valid, k_region_stat_t *out);

/* Float twin: two passes in double (mean, then the mean squared deviation).
 * Same arguments and errors. */
lrv_status_t k_region_moments_s16_ref(const k_region_moments_params_t *p, k_dims_t dims,
                                      const int16_t *dist_mm, const uint8_t *valid, k_region_stat_ref_t *out);

#endif
