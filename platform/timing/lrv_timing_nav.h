/* lrv_timing_nav.h - timing entries of the navigation modules: the fast
 * loop of one eye on a rendered 160x120 frame, and the short-range maps
 * fed by both eyes' fast loops and slow-loop stereo points. */
#ifndef LRV_TIMING_NAV_H
#define LRV_TIMING_NAV_H

#include "lrv_status.h"
#include "lrv_telemetry.h"

lrv_status_t lrv_tm_fastloop_setup(void **ctx);
lrv_status_t lrv_tm_fastloop_step(void *ctx);
void lrv_tm_fastloop_teardown(void *ctx);
lrv_status_t lrv_tm_fastloop_telemetry(void *ctx, lrv_telemetry_t *out);

lrv_status_t lrv_tm_srmap_setup(void **ctx);
lrv_status_t lrv_tm_srmap_step(void *ctx);
void lrv_tm_srmap_teardown(void *ctx);
lrv_status_t lrv_tm_srmap_telemetry(void *ctx, lrv_telemetry_t *out);

#endif
