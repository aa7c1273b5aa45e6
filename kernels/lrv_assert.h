/* lrv_assert.h - assertions that count instead of abort in flight builds.
 *
 * LRV_ASSERT(tel, cond) evaluates to 1 when cond holds and to 0 when it does
 * not, so it can guard a recovery path:
 *
 *     if (!LRV_ASSERT(&s->tel, n <= LRV_MAX_POINTS)) return LRV_ERR_SIZE;
 *
 * In a flight build (LRV_FLIGHT defined, the default of every lrv build) a
 * failure increments tel->assert_failures (saturating at UINT32_MAX) and
 * records the file and line of the most recent failure; the robot keeps
 * running and the counter goes out with the process's telemetry.  In a debug
 * build (LRV_FLIGHT undefined) a failure prints the expression and aborts, so
 * a developer sees it at once.  Telemetry is a per-module struct owned by the
 * caller: there is no global counter.  cond is evaluated exactly once; tel is
 * evaluated only when cond fails (flight) or always (debug), so it must have
 * no side effects.
 *
 * Like <assert.h> with NDEBUG, the mode is chosen again at every inclusion:
 * the types and helpers below are guarded, the LRV_ASSERT definition at the
 * end is not.  A translation unit that needs both modes (tests/test_assert.c)
 * undefines or defines LRV_FLIGHT and includes this header again.
 */
#ifndef LRV_ASSERT_H
#define LRV_ASSERT_H

#include <stdint.h>

typedef struct {
    uint32_t assert_failures;   /* saturating count of failed LRV_ASSERTs */
    uint32_t last_line;         /* line of the most recent failure, 0 if none */
    const char *last_file;      /* file of the most recent failure, NULL if none */
} lrv_telemetry_t;

#define LRV_TELEMETRY_INIT { 0u, 0u, 0 }

static inline int lrv_assert_count(lrv_telemetry_t *tel, const char *file, uint32_t line)
{
    if (tel) {
        if (tel->assert_failures != UINT32_MAX) tel->assert_failures++;
        tel->last_line = line;
        tel->last_file = file;
    }
    return 0;
}

#endif /* LRV_ASSERT_H */

/* ---- mode-dependent part, re-evaluated at every inclusion ---------------- */
#undef LRV_ASSERT

#ifdef LRV_FLIGHT
#define LRV_ASSERT(tel, cond) \
    ((cond) ? 1 : lrv_assert_count((tel), __FILE__, (uint32_t)__LINE__))
#else
#ifndef LRV_ASSERT_ABORT_DEFINED
#define LRV_ASSERT_ABORT_DEFINED
#include <stdio.h>
#include <stdlib.h>
static inline int lrv_assert_abort(const char *expr, const char *file, int line)
{
    fprintf(stderr, "%s:%d: LRV_ASSERT(%s) failed\n", file, line, expr);
    abort();
}
#endif
#define LRV_ASSERT(tel, cond) \
    ((void)(tel), (cond) ? 1 : lrv_assert_abort(#cond, __FILE__, __LINE__))
#endif
