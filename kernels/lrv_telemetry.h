/* lrv_telemetry.h - what every module reports about itself (F Prime's rate
 * groups, SPEC section 3): steps run, the last and worst compute time of a
 * step, the steps that overran their period, and failed LRV_ASSERTs.
 *
 * Ownership.  Each module keeps one lrv_telemetry_t in its state, written
 * only by its own init and step; a tool or a process reads it through the
 * module's x_telemetry() copy-out function and publishes or prints it.
 * There is no global counter.
 *
 * Time.  Flight code never reads an OS clock itself: a module's cfg carries
 * an lrv_clock_t (a monotonic ns function the platform provides, e.g.
 * lrv_clock_monotonic() in platform/timing/lrv_timing.h, or a test's fake).
 * With no clock (now_ns NULL) steps are still counted but not timed (last
 * and worst stay 0, nothing overruns).  A step's compute time is measured
 * from its entry to its return, its own work and its sub-modules'; it is
 * telemetry only and never changes an output, so runs stay bit-identical.
 *
 * Transport.  Fixed size (64 bytes, checked below), no pointers, explicit
 * padding: the file of the last failed assertion is its base name copied
 * into a NUL-padded array (truncated to 23 characters).
 */
#ifndef LRV_TELEMETRY_H
#define LRV_TELEMETRY_H

#include <stdint.h>

typedef struct {
    int64_t (*now_ns)(void *user);   /* monotonic time in ns; NULL: steps are not timed */
    void *user;                      /* passed to now_ns */
} lrv_clock_t;

#define LRV_CLOCK_NONE { 0, 0 }

typedef struct {
    uint32_t steps;                  /* steps run (saturating) */
    uint32_t overruns;               /* steps whose compute time exceeded period_ns (saturating) */
    uint32_t assert_failures;        /* failed LRV_ASSERTs (saturating) */
    uint32_t last_assert_line;       /* line of the most recent failure, 0 if none */
    int64_t period_ns;               /* a step's budget, its loop's period; 0: never an overrun */
    int64_t last_ns;                 /* compute time of the last timed step */
    int64_t worst_ns;                /* longest compute time of any step */
    char last_assert_file[24];       /* base name of that failure's file, "" if none */
} lrv_telemetry_t;

_Static_assert(sizeof(lrv_telemetry_t) == 64, "lrv_telemetry_t is a 64-byte message");

#define LRV_TELEMETRY_INIT { 0u, 0u, 0u, 0u, 0, 0, 0, { 0 } }

static inline void lrv_telemetry_init(lrv_telemetry_t *t, int64_t period_ns)
{
    const lrv_telemetry_t z = LRV_TELEMETRY_INIT;
    *t = z;
    t->period_ns = period_ns > 0 ? period_ns : 0;
}

/* The time a step starts, or 0 without a clock. */
static inline int64_t lrv_telemetry_start(const lrv_clock_t *c)
{
    return (c && c->now_ns) ? c->now_ns(c->user) : 0;
}

/* Counts one step begun at t0 (lrv_telemetry_start) and, with a clock,
 * records its compute time; a clock that runs backwards counts 0. */
static inline void lrv_telemetry_stop(lrv_telemetry_t *t, const lrv_clock_t *c, int64_t t0)
{
    if (t->steps != UINT32_MAX)
        t->steps++;
    if (c && c->now_ns) {
        int64_t dt = c->now_ns(c->user) - t0;
        if (dt < 0)
            dt = 0;
        t->last_ns = dt;
        if (dt > t->worst_ns)
            t->worst_ns = dt;
        if (t->period_ns > 0 && dt > t->period_ns && t->overruns != UINT32_MAX)
            t->overruns++;
    }
}

/* Records a failed assertion at file:line (lrv_assert.h calls it). */
static inline int lrv_telemetry_assert(lrv_telemetry_t *t, const char *file, uint32_t line)
{
    const char *b = file;
    unsigned i;
    if (!t)
        return 0;
    if (t->assert_failures != UINT32_MAX)
        t->assert_failures++;
    t->last_assert_line = line;
    for (const char *p = file; p && *p; p++)
        if (*p == '/')
            b = p + 1;
    for (i = 0; i + 1u < sizeof t->last_assert_file && b && b[i]; i++)
        t->last_assert_file[i] = b[i];
    for (; i < sizeof t->last_assert_file; i++)
        t->last_assert_file[i] = '\0';
    return 0;
}

#endif
