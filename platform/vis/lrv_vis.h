/* lrv_vis.h - false colours for pictures people look at (host only). */
#ifndef LRV_VIS_H
#define LRV_VIS_H

#include <stddef.h>
#include <stdint.h>

/* Turbo-like ramp for t in [0, 1] (clamped). */
void lrv_vis_ramp(double t, uint8_t out[3]);
/* Depth in metres to colour: log scale from 1 to max_m, 0 (no surface) black. */
void lrv_vis_depth(const float *depth_m, size_t n, double max_m, uint8_t *rgb);
/* Ground-truth classes over a dimmed image: traversable green, lethal red,
 * sky blue, anything else the image.  base may be NULL (flat colours). */
void lrv_vis_classes(const uint8_t *cls, const uint8_t *base, size_t n, uint8_t *rgb);

#endif
