/* lrv_timing_lrplan.h - timing entry of the long-range planner
 * (src/lrplan.h): lp_step on a whole h-polar map of cost blobs (20..199)
 * with one cell in seven lethal in 6-row x 5-sector patches, the goal 160 m
 * away: Dijkstra over every reachable cell, the costs written out, the
 * route.  The registry (lrv_timing_registry.c) names these. */
#ifndef LRV_TIMING_LRPLAN_H
#define LRV_TIMING_LRPLAN_H

#include "lrv_status.h"
#include "lrv_telemetry.h"

lrv_status_t lrv_tm_lrplan_setup(void **ctx);
lrv_status_t lrv_tm_lrplan_step(void *ctx);
void lrv_tm_lrplan_teardown(void *ctx);
/* lp_telemetry of the timed state. */
lrv_status_t lrv_tm_lrplan_telemetry(void *ctx, lrv_telemetry_t *out);

#endif
