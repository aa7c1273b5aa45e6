/* lrv_timing.h - the timing-budget harness: a const registry of kernels and
 * platform steps, each measured against the budget of the loop it runs in.
 *
 * An entry is one unit of flight work with fixed inputs:
 *   setup     prepares deterministic inputs (fixed tables, hashed noise, never
 *             the clock) into a context it allocates; may allocate and do I/O.
 *   step      one unit of work (one frame's worth, or one microbenchmark
 *             batch).  Must not allocate, block or print; it is what the wall
 *             clock and callgrind measure.  Its results must be stored where
 *             the compiler cannot prove them dead (the context).
 *   teardown  frees what setup made; called exactly once after a setup that
 *             returned LRV_OK.
 * Entries live in the table of lrv_timing_registry.c, one line per entry.
 *
 * Wall time: LRV_TIMING_WARMUP(runs) untimed steps, then `runs` steps each
 * timed with CLOCK_MONOTONIC.  Statistics: median (mean of the two middle
 * samples for an even count), p99 by nearest rank (the ceil(0.99 n)-th
 * smallest sample), max.
 *
 * Instruction count: lrv-timing --once NAME runs setup, exactly one call of
 * lrv_timing_step_once() and teardown; callgrind's --toggle-collect on that
 * function counts the step alone (lrv_timing_main.c verifies this with the
 * N / 2N self-check).  Host-only code: it links libc and valgrind's output
 * format, never flight code's constraints.
 */
#ifndef LRV_TIMING_H
#define LRV_TIMING_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_telemetry.h"

#include "lrv_status.h"

/* The two rate groups of SPEC section 3 and their periods. */
typedef enum {
    LRV_LOOP_FAST = 0,                /* 10 Hz: 160x120 stereo, short-range planner */
    LRV_LOOP_SLOW = 1                 /* 2 Hz: 512x384 long-range vision, logging */
} lrv_loop_t;

#define LRV_LOOP_FAST_BUDGET_MS 100.0
#define LRV_LOOP_SLOW_BUDGET_MS 500.0

#define LRV_TIMING_MAX_RUNS 4096u     /* bound on runs per entry (static sample store) */
/* Untimed warm-up steps before the timed ones: a tenth of the runs, at least 2. */
#define LRV_TIMING_WARMUP(runs) ((runs) / 10u < 2u ? 2u : (runs) / 10u)

/* The symbol callgrind's --toggle-collect names. */
#define LRV_TIMING_STEP_SYMBOL "lrv_timing_step_once"

typedef struct {
    const char *name;                 /* unique, [a-z0-9_], used on the command line */
    lrv_loop_t loop;
    uint32_t runs;                    /* timed wall-clock runs, 1..LRV_TIMING_MAX_RUNS */
    const char *unit;                 /* what one step does, for the report */
    lrv_status_t (*setup)(void **ctx);
    lrv_status_t (*step)(void *ctx);
    void (*teardown)(void *ctx);
    /* Module entries: the module's own telemetry after the timed steps (its
     * x_telemetry copy), for the report; NULL for a kernel. */
    lrv_status_t (*telemetry)(void *ctx, lrv_telemetry_t *out);
} lrv_timing_entry_t;

/* The registry (lrv_timing_registry.c) and its length. */
extern const lrv_timing_entry_t lrv_timing_registry[];
extern const size_t lrv_timing_registry_count;

/* Harness self-check entries: a step of N and one of 2N CRC bytes behind a
 * setup and a teardown that each do far more work than either step.  Not in
 * the report's table; --once and --selftest find them by name. */
extern const lrv_timing_entry_t lrv_timing_selftest[2];

typedef struct {
    uint32_t runs;
    double median_ms, p99_ms, max_ms;
    int has_telemetry;                /* the entry's module reported its telemetry */
    lrv_telemetry_t telemetry;        /* ... over warm-up and timed steps */
} lrv_timing_stats_t;

/* Entry called name in the registry or the self-check table, or NULL. */
const lrv_timing_entry_t *lrv_timing_find(const char *name);

double lrv_timing_budget_ms(lrv_loop_t loop);
const char *lrv_timing_loop_name(lrv_loop_t loop);   /* "fast" or "slow" */

/* CLOCK_MONOTONIC in nanoseconds. */
uint64_t lrv_timing_now_ns(void);
/* The same clock as a module's lrv_clock_t (lrv_telemetry.h), for the cfg of
 * any module a tool runs, so its telemetry records real compute times. */
lrv_clock_t lrv_clock_monotonic(void);

/* Median, p99 and max of n >= 1 nanosecond samples, which are sorted in place. */
void lrv_timing_stats(uint64_t *samples_ns, uint32_t n, lrv_timing_stats_t *out);

/* "x86_64, nproc 2, 2025-01-31 12:00:00 UTC (Linux 6.1.0, <CPU model>)":
 * uname -m, online CPUs, the date, kernel and CPU (lrv_timing_machine.c). */
void lrv_timing_machine(char *buf, size_t n);

/* Calls e->step(ctx) once.  Never inlined: it is the function callgrind
 * toggles collection on, so its cost is the step's cost plus a call. */
lrv_status_t lrv_timing_step_once(const lrv_timing_entry_t *e, void *ctx);

/* Setup, warm-up, e->runs timed steps, teardown.  On a setup or step error
 * returns it, with *failed_in set to "setup" or "step" (may be NULL). */
lrv_status_t lrv_timing_measure(const lrv_timing_entry_t *e, lrv_timing_stats_t *out,
                                const char **failed_in);

/* Setup, exactly one lrv_timing_step_once(), teardown. */
lrv_status_t lrv_timing_once(const lrv_timing_entry_t *e);

#endif
