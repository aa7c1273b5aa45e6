/* lrv_bench.h - lrv-bench: lrv's implementations against reference ones,
 * side by side, on the same fixed inputs, one thread.
 *
 * An entry is one row of the table: a setup that builds deterministic
 * inputs (platform/timing/lrv_timing_fixture.h), the lrv implementation and
 * optionally a reference (zlib, bare zstd, later OpenCV), each called once
 * per run, and a check that compares their results and writes the row's
 * notes.  The runner calls each implementation once to warm up, then
 * alternates lrv and reference runs so drift on a shared machine hits both
 * alike, and reports the medians.  MB/s counts bytes_per_run payload bytes,
 * MB = 10^6 bytes.  Speed never fails a benchmark; a check that finds the
 * results differ does.  Entries live in lrv_bench_table.c, one line each.
 */
#ifndef LRV_BENCH_H
#define LRV_BENCH_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"

#define LRV_BENCH_MIN_RUNS     7u
#define LRV_BENCH_DEFAULT_RUNS 11u
#define LRV_BENCH_MAX_RUNS     1001u

typedef struct {
    const char *label;                /* what runs, e.g. "zlib crc32()" */
    lrv_status_t (*run)(void *ctx);   /* one timed run; NULL: no such column */
} lrv_bench_impl_t;

typedef struct {
    const char *name;                 /* the row's name */
    const char *unit;                 /* what one run does */
    uint64_t bytes_per_run;           /* payload bytes one run processes, 0: no MB/s */
    lrv_status_t (*setup)(void **ctx);
    void (*teardown)(void *ctx);
    lrv_bench_impl_t lrv, ref;
    /* After the runs: LRV_OK if the results agree; writes the notes column
     * (sizes, ratios, "results equal").  May be NULL. */
    lrv_status_t (*check)(void *ctx, char *note, size_t note_len);
} lrv_bench_entry_t;

extern const lrv_bench_entry_t lrv_bench_table[];
extern const size_t lrv_bench_table_count;

/* lrv_bench_crc.c: CRC-32 of 4 MiB, k_crc32_u8 vs zlib crc32(). */
#define LRV_BENCH_CRC_BYTES (4u * 1024u * 1024u)
lrv_status_t lrv_bench_crc_setup(void **ctx);
void lrv_bench_crc_teardown(void *ctx);
lrv_status_t lrv_bench_crc_lrv(void *ctx);
lrv_status_t lrv_bench_crc_zlib(void *ctx);
lrv_status_t lrv_bench_crc_check(void *ctx, char *note, size_t note_len);

/* lrv_bench_log.c: one 512x384 stereo record written and read, the log vs
 * bare zstd at the writer's level on the same payload. */
lrv_status_t lrv_bench_log_write_setup(void **ctx);
void lrv_bench_log_write_teardown(void *ctx);
lrv_status_t lrv_bench_log_write_lrv(void *ctx);
lrv_status_t lrv_bench_log_write_zstd(void *ctx);
lrv_status_t lrv_bench_log_write_check(void *ctx, char *note, size_t note_len);
lrv_status_t lrv_bench_log_read_setup(void **ctx);
void lrv_bench_log_read_teardown(void *ctx);
lrv_status_t lrv_bench_log_read_lrv(void *ctx);
lrv_status_t lrv_bench_log_read_zstd(void *ctx);
lrv_status_t lrv_bench_log_read_check(void *ctx, char *note, size_t note_len);

/* lrv_bench_sim.c: the simulator, both eyes at 512x384 with ground truth
 * per run; no reference. */
lrv_status_t lrv_bench_sim_setup(void **ctx);
void lrv_bench_sim_teardown(void *ctx);
lrv_status_t lrv_bench_sim_lrv(void *ctx);
lrv_status_t lrv_bench_sim_check(void *ctx, char *note, size_t note_len);

#endif
