/* test_assert.c - LRV_ASSERT in both of its modes.
 *
 * The suite is built with -DLRV_FLIGHT like all of lrv, so the first part
 * tests the counting flight mode.  lrv_assert.h re-chooses its mode at every
 * inclusion (like <assert.h> with NDEBUG), so the debug mode is tested in the
 * same file: LRV_FLIGHT is undefined, the header included again, a checker
 * function defined, and flight mode restored.  The debug checker aborts, so
 * it runs in a fork()ed child whose death by SIGABRT the parent checks with
 * waitpid, together with the message the child printed on stderr.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef LRV_FLIGHT
#error "lrv tests are built with -DLRV_FLIGHT"
#endif
#include "lrv_assert.h"

/* ---- flight mode ----------------------------------------------------------- */

static void test_assert_telemetry_init(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    (void)state;
    assert_int_equal(tel.assert_failures, 0);
    assert_int_equal(tel.last_assert_line, 0);
    assert_string_equal(tel.last_assert_file, "");
}

static void test_assert_flight_pass(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    int x = 3;
    (void)state;
    assert_int_equal(LRV_ASSERT(&tel, x == 3), 1);
    assert_int_equal(LRV_ASSERT(&tel, x), 1);         /* any non-zero holds */
    assert_int_equal(tel.assert_failures, 0);
    assert_int_equal(tel.last_assert_line, 0);
    assert_string_equal(tel.last_assert_file, "");
}

static void test_assert_flight_fail_counts(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    int x = 3, r;
    uint32_t line1, line2;
    (void)state;
    line1 = __LINE__ + 1;
    r = LRV_ASSERT(&tel, x == 4);
    assert_int_equal(r, 0);
    assert_int_equal(tel.assert_failures, 1);
    assert_int_equal(tel.last_assert_line, line1);
    assert_string_equal(tel.last_assert_file, "test_assert.c");

    line2 = __LINE__ + 1;
    r = LRV_ASSERT(&tel, x > 10);
    assert_int_equal(r, 0);
    assert_int_equal(tel.assert_failures, 2);
    assert_int_equal(tel.last_assert_line, line2);
    assert_true(line2 != line1);

    /* a passing assertion leaves the record of the last failure alone */
    assert_int_equal(LRV_ASSERT(&tel, x == 3), 1);
    assert_int_equal(tel.assert_failures, 2);
    assert_int_equal(tel.last_assert_line, line2);
    assert_string_equal(tel.last_assert_file, "test_assert.c");
}

static void test_assert_flight_saturates(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    uint32_t line = 0;
    int i, zero = 0;
    (void)state;
    tel.assert_failures = UINT32_MAX - 2u;
    assert_int_equal(LRV_ASSERT(&tel, zero), 0);
    assert_int_equal(tel.assert_failures, UINT32_MAX - 1u);
    assert_int_equal(LRV_ASSERT(&tel, zero), 0);
    assert_int_equal(tel.assert_failures, UINT32_MAX);
    for (i = 0; i < 3; i++) {
        line = __LINE__ + 1;
        assert_int_equal(LRV_ASSERT(&tel, zero), 0);
        assert_int_equal(tel.assert_failures, UINT32_MAX);   /* no wrap to 0 */
    }
    assert_int_equal(tel.last_assert_line, line);                   /* still recorded */
}

static void test_assert_flight_null_telemetry(void **state)
{
    int zero = 0, one = 1;
    (void)state;
    assert_int_equal(LRV_ASSERT((lrv_telemetry_t *)NULL, zero), 0);
    assert_int_equal(LRV_ASSERT((lrv_telemetry_t *)NULL, one), 1);
    assert_int_equal(LRV_ASSERT(NULL, zero), 0);
    assert_int_equal(lrv_assert_count(NULL, __FILE__, 7u), 0);
}

static void test_assert_flight_cond_once(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    int n = 0;
    (void)state;
    assert_int_equal(LRV_ASSERT(&tel, ++n > 5), 0);
    assert_int_equal(n, 1);
    assert_int_equal(LRV_ASSERT(&tel, ++n > 0), 1);
    assert_int_equal(n, 2);
    assert_int_equal(tel.assert_failures, 1);
}

/* The documented idiom: the assertion guards a recovery path. */
static int guarded_size(lrv_telemetry_t *tel, int n)
{
    if (!LRV_ASSERT(tel, n <= 4))
        return -2;
    return n;
}

static void test_assert_flight_guard_idiom(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    (void)state;
    assert_int_equal(guarded_size(&tel, 4), 4);
    assert_int_equal(tel.assert_failures, 0);
    assert_int_equal(guarded_size(&tel, 5), -2);
    assert_int_equal(tel.assert_failures, 1);
    assert_true(tel.last_assert_line != 0);
    assert_string_equal(tel.last_assert_file, "test_assert.c");
}

static void test_assert_count_direct(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    static const char file[] = "some/file.c";
    (void)state;
    assert_int_equal(lrv_assert_count(&tel, file, 123u), 0);
    assert_int_equal(tel.assert_failures, 1);
    assert_int_equal(tel.last_assert_line, 123);
    assert_string_equal(tel.last_assert_file, "file.c");
}

/* ---- debug mode: the same header, LRV_FLIGHT undefined ----------------------- */

#undef LRV_FLIGHT
#include "lrv_assert.h"

/* LRV_ASSERT expands here in debug (aborting) mode. */
static int debug_check(lrv_telemetry_t *tel, int v)
{
    return LRV_ASSERT(tel, v == 42);
}

#define LRV_FLIGHT 1
#include "lrv_assert.h"

/* LRV_ASSERT expands here in flight mode again. */
static int flight_check(lrv_telemetry_t *tel, int v)
{
    return LRV_ASSERT(tel, v == 42);
}

/* Runs debug_check(tel, v) in a child with stderr on a pipe.  Returns the
 * child's wait status; msg receives what the child wrote (NUL-terminated). */
static int run_debug_child(lrv_telemetry_t *tel, int v, char *msg, size_t cap)
{
    int fd[2], status = 0;
    size_t len = 0;
    pid_t pid;

    assert_int_equal(pipe(fd), 0);
    fflush(stdout);
    fflush(stderr);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        struct rlimit no_core = { 0, 0 };
        (void)setrlimit(RLIMIT_CORE, &no_core);     /* an expected abort: no core file */
        close(fd[0]);
        if (dup2(fd[1], STDERR_FILENO) < 0)
            _exit(3);
        (void)debug_check(tel, v);
        _exit(0);                                   /* reached only if it did not abort */
    }
    close(fd[1]);
    while (len + 1 < cap) {                         /* bounded by cap; EOF at child exit */
        ssize_t n = read(fd[0], msg + len, cap - 1 - len);
        if (n <= 0)
            break;
        len += (size_t)n;
    }
    msg[len] = '\0';
    close(fd[0]);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    return status;
}

static void test_assert_debug_pass(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    (void)state;
    /* in-process: a holding assertion neither aborts nor touches tel */
    assert_int_equal(debug_check(&tel, 42), 1);
    assert_int_equal(debug_check(NULL, 42), 1);
    assert_int_equal(tel.assert_failures, 0);
}

static void test_assert_debug_pass_child_exits(void **state)
{
    char msg[512];
    int st;
    (void)state;
    st = run_debug_child(NULL, 42, msg, sizeof msg);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
    assert_string_equal(msg, "");
}

static void test_assert_debug_fail_aborts(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    char msg[512];
    int st;
    (void)state;
    st = run_debug_child(&tel, 7, msg, sizeof msg);
    if (!WIFSIGNALED(st))
        fail_msg("child was not killed by a signal (status 0x%x)", (unsigned)st);
    assert_int_equal(WTERMSIG(st), SIGABRT);
    assert_non_null(strstr(msg, "LRV_ASSERT(v == 42) failed"));
    assert_non_null(strstr(msg, __FILE__ ":"));
    assert_int_equal(tel.assert_failures, 0);       /* the parent's copy is untouched */
}

static void test_assert_debug_fail_null_telemetry(void **state)
{
    char msg[512];
    int st;
    (void)state;
    st = run_debug_child(NULL, 0, msg, sizeof msg);
    if (!WIFSIGNALED(st))
        fail_msg("child was not killed by a signal (status 0x%x)", (unsigned)st);
    assert_int_equal(WTERMSIG(st), SIGABRT);        /* not SIGSEGV */
    assert_non_null(strstr(msg, "LRV_ASSERT(v == 42) failed"));
}

static void test_assert_mode_restored(void **state)
{
    lrv_telemetry_t tel = LRV_TELEMETRY_INIT;
    (void)state;
    assert_int_equal(flight_check(&tel, 42), 1);
    assert_int_equal(flight_check(&tel, 7), 0);      /* counts, does not abort */
    assert_int_equal(tel.assert_failures, 1);
    assert_string_equal(tel.last_assert_file, "test_assert.c");
}

/* ---- step telemetry (lrv_telemetry.h) ------------------------------------- */

static int64_t fake_now(void *user)
{
    int64_t *t = user;
    return *t;
}

/* Steps are counted, timed by the module's clock, the worst kept, and a
 * step longer than the period is an overrun; without a clock nothing is
 * timed; a long file name is truncated to the array, NUL-terminated. */
static void test_telemetry_steps(void **state)
{
    lrv_telemetry_t tel;
    int64_t now = 1000;
    const lrv_clock_t clk = { fake_now, &now }, none = LRV_CLOCK_NONE;
    static const int64_t dur[] = { 10, 250, 40, 100, 101 };
    (void)state;
    lrv_telemetry_init(&tel, 100);
    for (size_t i = 0; i < sizeof dur / sizeof dur[0]; i++) {
        int64_t t0 = lrv_telemetry_start(&clk);
        now += dur[i];
        lrv_telemetry_stop(&tel, &clk, t0);
        assert_int_equal(tel.last_ns, dur[i]);
    }
    assert_int_equal(tel.steps, 5);
    assert_int_equal(tel.worst_ns, 250);
    assert_int_equal(tel.overruns, 2);               /* 250 and 101; 100 is on budget */
    {
        int64_t t0 = lrv_telemetry_start(&none);
        assert_int_equal(t0, 0);
        lrv_telemetry_stop(&tel, &none, t0);
    }
    assert_int_equal(tel.steps, 6);
    assert_int_equal(tel.last_ns, 101);              /* untimed step: unchanged */
    {                                                /* a clock running backwards counts 0 */
        int64_t t0 = lrv_telemetry_start(&clk);
        now -= 5;
        lrv_telemetry_stop(&tel, &clk, t0);
        assert_int_equal(tel.last_ns, 0);
    }
    lrv_telemetry_init(&tel, -3);                    /* no period: never an overrun */
    assert_int_equal(tel.period_ns, 0);
    assert_int_equal(lrv_assert_count(&tel, "a/b/a_very_long_module_file_name.c", 7u), 0);
    assert_int_equal(tel.last_assert_file[sizeof tel.last_assert_file - 1], 0);
    assert_int_equal((int)strlen(tel.last_assert_file), (int)sizeof tel.last_assert_file - 1);
    assert_memory_equal(tel.last_assert_file, "a_very_long_module_file", 23);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_assert_telemetry_init),
        cmocka_unit_test(test_assert_flight_pass),
        cmocka_unit_test(test_assert_flight_fail_counts),
        cmocka_unit_test(test_assert_flight_saturates),
        cmocka_unit_test(test_assert_flight_null_telemetry),
        cmocka_unit_test(test_assert_flight_cond_once),
        cmocka_unit_test(test_assert_flight_guard_idiom),
        cmocka_unit_test(test_assert_count_direct),
        cmocka_unit_test(test_telemetry_steps),
        cmocka_unit_test(test_assert_debug_pass),
        cmocka_unit_test(test_assert_debug_pass_child_exits),
        cmocka_unit_test(test_assert_debug_fail_aborts),
        cmocka_unit_test(test_assert_debug_fail_null_telemetry),
        cmocka_unit_test(test_assert_mode_restored),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
