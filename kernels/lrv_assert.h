/* lrv_assert.h - assertions that count instead of abort in flight builds.
 *
 * LRV_ASSERT(tel, cond) evaluates to 1 when cond holds and to 0 when it does
 * not, so it can guard a recovery path:
 *
 *     if (!LRV_ASSERT(&s->tel, n <= LRV_MAX_POINTS)) return LRV_ERR_SIZE;
 *
 * In a flight build (LRV_FLIGHT defined, the default of every lrv build) a
 * failure increments tel->assert_failures (saturating at UINT32_MAX) and
 * records the base name of the file and the line of the most recent failure
 * (lrv_telemetry.h); the robot keeps running and the counter goes out with
 * the module's telemetry.  In a debug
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

#include "lrv_telemetry.h"

static inline int lrv_assert_count(lrv_telemetry_t *tel, const char *file, uint32_t line)
{
    return lrv_telemetry_assert(tel, file, line);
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
