/* lrv_log_filter.h - reversible transforms applied to image and depth planes
 * before zstd, so that smooth images and depth maps compress (internal to
 * platform/log/).  Records carrying them have LRV_REC_F_FILTER set.
 *
 * RGB images: the PNG Paeth predictor per channel (filter type 4 of the PNG
 * specification), residuals modulo 256, stored as (dR - dG, dG, dB - dG).  Float planes (little-endian
 * binary32): each value's bit pattern minus its left neighbour's (raster
 * order, modulo 2^32), then the four bytes of every residual split into four
 * planes.  Both are exact integer operations: unfiltering restores the bytes. */
#ifndef LRV_LOG_FILTER_H
#define LRV_LOG_FILTER_H

#include <stddef.h>
#include <stdint.h>

void lrv_log_filter_rgb(const uint8_t *in, uint8_t *out, uint32_t width, uint32_t height);
void lrv_log_unfilter_rgb(uint8_t *io, uint32_t width, uint32_t height);   /* in place */
void lrv_log_filter_f32(const uint8_t *in, uint8_t *out, size_t n);
/* planes -> values; in and out must not overlap */
void lrv_log_unfilter_f32(const uint8_t *in, uint8_t *out, size_t n);

#endif
