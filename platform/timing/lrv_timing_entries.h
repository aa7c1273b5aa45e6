/* lrv_timing_entries.h - setup, step and teardown functions of the timing
 * entries, one group per source file; the registry table
 * (lrv_timing_registry.c) names them.  A new kernel adds its three
 * prototypes here and one line to the table. */
#ifndef LRV_TIMING_ENTRIES_H
#define LRV_TIMING_ENTRIES_H

#include "lrv_status.h"

/* lrv_timing_fixed.c: lrv_fixed.h helpers over 64K fixed elements. */
#define LRV_TM_FIXED_N 65536u
lrv_status_t lrv_tm_fixed_setup(void **ctx);
void lrv_tm_fixed_teardown(void *ctx);
lrv_status_t lrv_tm_fixed_sat_add_s32_step(void *ctx);
lrv_status_t lrv_tm_fixed_rshift_round_s32_step(void *ctx);
lrv_status_t lrv_tm_fixed_qmul_q15_mac_step(void *ctx);
lrv_status_t lrv_tm_fixed_sat_s32_to_u8_step(void *ctx);

/* lrv_timing_crc.c: k_crc32_u8 over 1 MiB of fixed bytes. */
lrv_status_t lrv_tm_crc32_setup(void **ctx);
lrv_status_t lrv_tm_crc32_step(void *ctx);
void lrv_tm_crc32_teardown(void *ctx);

/* lrv_timing_log.c: read and decompress one 512x384 stereo record. */
lrv_status_t lrv_tm_log_read_setup(void **ctx);
lrv_status_t lrv_tm_log_read_step(void *ctx);
void lrv_tm_log_read_teardown(void *ctx);

#endif
