/* lrv_timing_hpolar.h - timing entry of the h-polar map (src/hpolar.h):
 * hp_step in the planner's long loop on a populated map (40 warm-up steps),
 * the robot driving east at 1 m/s: re-centring every non-empty cell, the
 * decay, both eyes' full slow-loop outputs (2 x 854 points, 4..200 m within
 * +-60 degrees of the heading), the cost of every cell, and both short-range
 * grids fused.  The registry (lrv_timing_registry.c) names these. */
#ifndef LRV_TIMING_HPOLAR_H
#define LRV_TIMING_HPOLAR_H

#include "lrv_status.h"
#include "lrv_telemetry.h"

lrv_status_t lrv_tm_hpolar_setup(void **ctx);
lrv_status_t lrv_tm_hpolar_step(void *ctx);
void lrv_tm_hpolar_teardown(void *ctx);
/* hp_telemetry of the timed state. */
lrv_status_t lrv_tm_hpolar_telemetry(void *ctx, lrv_telemetry_t *out);

#endif
