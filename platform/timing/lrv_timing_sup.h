/* lrv_timing_sup.h - timing entries of the whole stereo supervisor. */
#ifndef LRV_TIMING_SUP_H
#define LRV_TIMING_SUP_H

#include "lrv_status.h"
#include "lrv_telemetry.h"

lrv_status_t lrv_tm_sup_setup(void **ctx);
lrv_status_t lrv_tm_sup_step(void *ctx);
lrv_status_t lrv_tm_sup_labels_step(void *ctx);
void lrv_tm_sup_teardown(void *ctx);
lrv_status_t lrv_tm_sup_telemetry(void *ctx, lrv_telemetry_t *out);

#endif
