/* lrv_timing.c - the harness's measuring core; see lrv_timing.h. */
#include "timing/lrv_timing.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#if defined(__GNUC__)
#define LRV_NOINLINE __attribute__((noinline))
#else
#define LRV_NOINLINE
#endif

/* One entry is measured at a time; its samples live here, not on the heap. */
static uint64_t samples[LRV_TIMING_MAX_RUNS];

const lrv_timing_entry_t *lrv_timing_find(const char *name)
{
    size_t i;
    if (!name)
        return NULL;
    for (i = 0; i < lrv_timing_registry_count; i++)
        if (strcmp(lrv_timing_registry[i].name, name) == 0)
            return &lrv_timing_registry[i];
    for (i = 0; i < sizeof lrv_timing_selftest / sizeof lrv_timing_selftest[0]; i++)
        if (strcmp(lrv_timing_selftest[i].name, name) == 0)
            return &lrv_timing_selftest[i];
    return NULL;
}

double lrv_timing_budget_ms(lrv_loop_t loop)
{
    return loop == LRV_LOOP_FAST ? LRV_LOOP_FAST_BUDGET_MS : LRV_LOOP_SLOW_BUDGET_MS;
}

const char *lrv_timing_loop_name(lrv_loop_t loop)
{
    return loop == LRV_LOOP_FAST ? "fast" : "slow";
}

uint64_t lrv_timing_now_ns(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0;   /* CLOCK_MONOTONIC is mandatory on every POSIX host lrv runs on */
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static int64_t clock_monotonic_ns(void *user)
{
    (void)user;
    return (int64_t)lrv_timing_now_ns();
}

lrv_clock_t lrv_clock_monotonic(void)
{
    lrv_clock_t c = { clock_monotonic_ns, 0 };
    return c;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

void lrv_timing_stats(uint64_t *s, uint32_t n, lrv_timing_stats_t *out)
{
    uint32_t rank;
    memset(out, 0, sizeof *out);
    if (!s || n == 0)
        return;
    qsort(s, n, sizeof s[0], cmp_u64);
    out->runs = n;
    out->median_ms = (n & 1u) ? (double)s[n / 2] * 1e-6
                              : ((double)s[n / 2 - 1] + (double)s[n / 2]) * 0.5e-6;
    rank = (uint32_t)(((uint64_t)n * 99u + 99u) / 100u);   /* ceil(0.99 n), >= 1 */
    out->p99_ms = (double)s[rank - 1] * 1e-6;
    out->max_ms = (double)s[n - 1] * 1e-6;
}

LRV_NOINLINE lrv_status_t lrv_timing_step_once(const lrv_timing_entry_t *e, void *ctx)
{
    lrv_status_t st = e->step(ctx);
    /* An empty asm keeps the call a real call frame that callgrind can see,
     * even if a future compiler could turn e->step into a tail jump. */
#if defined(__GNUC__)
    __asm__ __volatile__("" ::: "memory");
#endif
    return st;
}

lrv_status_t lrv_timing_measure(const lrv_timing_entry_t *e, lrv_timing_stats_t *out,
                                const char **failed_in)
{
    void *ctx = NULL;
    lrv_status_t st;
    uint32_t i, warm;
    if (failed_in) *failed_in = "entry check";
    if (!e || !out || !e->setup || !e->step || !e->teardown
        || e->runs == 0 || e->runs > LRV_TIMING_MAX_RUNS)
        return LRV_ERR_ARG;
    if (failed_in) *failed_in = "setup";
    memset(out, 0, sizeof *out);
    st = e->setup(&ctx);
    if (st != LRV_OK)
        return st;
    if (failed_in) *failed_in = "step";
    warm = LRV_TIMING_WARMUP(e->runs);
    for (i = 0; i < warm && st == LRV_OK; i++)
        st = e->step(ctx);
    for (i = 0; i < e->runs && st == LRV_OK; i++) {
        uint64_t t0 = lrv_timing_now_ns();
        st = e->step(ctx);
        samples[i] = lrv_timing_now_ns() - t0;
    }
    lrv_telemetry_t tel;
    const int has_tel = st == LRV_OK && e->telemetry && e->telemetry(ctx, &tel) == LRV_OK;
    e->teardown(ctx);
    if (st != LRV_OK)
        return st;
    if (failed_in) *failed_in = NULL;
    lrv_timing_stats(samples, e->runs, out);
    if (has_tel) {
        out->has_telemetry = 1;
        out->telemetry = tel;
    }
    return LRV_OK;
}

lrv_status_t lrv_timing_once(const lrv_timing_entry_t *e)
{
    void *ctx = NULL;
    lrv_status_t st;
    if (!e || !e->setup || !e->step || !e->teardown)
        return LRV_ERR_ARG;
    st = e->setup(&ctx);
    if (st != LRV_OK)
        return st;
    st = lrv_timing_step_once(e, ctx);
    e->teardown(ctx);
    return st;
}
