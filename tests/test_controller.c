/* test_controller.c - the motor controller (src/controller.h): ramps at the
 * acceleration and yaw-acceleration limits, wheel saturation keeping the
 * curvature, the watchdog's stop time on a fake clock (at most the timeout
 * plus one period after the last command), stale, absent, invalid and
 * non-finite poses and commands, NAV_STOP, resuming, bad input, the heap
 * guard and a golden hash. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "controller.h"
#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"

#define T0 INT64_C(5000000000)
#define P CTL_PERIOD_NS

static ctl_state_t g_s;
static ctl_out_t g_out;

static void init_default(void)
{
    ctl_cfg_t c;
    ctl_cfg_default(&c);
    assert_int_equal(ctl_init(&g_s, &c), LRV_OK);
}

/* A fresh command (v, w, mode) and pose, both stamped now. */
static ctl_in_t make_in(int64_t now, double v, double w, uint32_t mode)
{
    ctl_in_t in;
    memset(&in, 0, sizeof in);
    in.now_ns = now;
    in.has_cmd = 1;
    in.has_pose = 1;
    in.cmd.stamp.t_ns = now;
    in.cmd.v_mps = (float)v;
    in.cmd.w_radps = (float)w;
    in.cmd.mode = mode;
    in.pose.t_ns = now;
    in.pose.pos_m[0] = 12.0;
    in.pose.pos_m[1] = -3.0;
    in.pose.att_rad[2] = 0.4f;
    in.pose.valid = 1;
    return in;
}

static void step_ok(const ctl_in_t *in)
{
    assert_int_equal(ctl_step(&g_s, in, &g_out), LRV_OK);
}

static void expect_wheels(double l, double r)
{
    if (fabs(g_out.wheels.left_mps - l) > 1e-6 || fabs(g_out.wheels.right_mps - r) > 1e-6)
        fail_msg("wheels %.7f %.7f, expected %.7f %.7f", g_out.wheels.left_mps, g_out.wheels.right_mps, l, r);
}

/* ---- ramps ------------------------------------------------------------- */

/* A step to 1.2 m/s from rest ramps at 1 m/s^2: 0.1 m/s a 100 ms step,
 * flagged, until it gets there; back to 0 the same way; reverse too. */
static void test_speed_ramp(void **state)
{
    (void)state;
    init_default();
    int64_t t = T0;
    for (int k = 1; k <= 15; k++, t += P) {
        ctl_in_t in = make_in(t, 1.2, 0.0, NAV_DRIVE);
        step_ok(&in);
        const double v = k < 12 ? 0.1 * k : 1.2;
        assert_int_equal(g_out.wheels.state, NAV_WHEELS_RUN);
        expect_wheels(v, v);
        assert_true(fabs(g_out.v_mps - v) < 1e-6 && g_out.w_radps == 0.0f);
        assert_int_equal(g_out.limited, k <= 12 ? CTL_LIMIT_ACCEL : 0);   /* 12: the last 0.1 to 1.2f, a hair above 1.2 */
        assert_true(g_out.wheels.stamp.t_ns == t);
        assert_int_equal(g_out.wheels.stamp.seq, k - 1);
    }
    for (int k = 1; k <= 12; k++, t += P) {
        ctl_in_t in = make_in(t, 0.0, 0.0, NAV_DRIVE);
        step_ok(&in);
        expect_wheels(1.2 - 0.1 * k, 1.2 - 0.1 * k);
    }
    for (int k = 1; k <= 5; k++, t += P) {
        ctl_in_t in = make_in(t, -0.3, 0.0, NAV_RECOVER);    /* a back-off is followed too */
        step_ok(&in);
        const double v = k < 3 ? -0.1 * k : -0.3;
        expect_wheels(v, v);
    }
    /* a shorter period ramps by less: 20 ms steps give 0.02 m/s each */
    init_default();
    for (int k = 1; k <= 5; k++) {
        ctl_in_t in = make_in(T0 + k * INT64_C(20000000), 1.0, 0.0, NAV_DRIVE);
        step_ok(&in);
        const double v = k == 1 ? 0.1 : 0.1 + 0.02 * (k - 1);   /* the first step uses the period */
        expect_wheels(v, v);
    }
    /* a late step (1 s gap) still moves by one period's worth only */
    ctl_in_t in = make_in(T0 + INT64_C(1100000000), 1.0, 0.0, NAV_DRIVE);
    step_ok(&in);
    expect_wheels(0.28, 0.28);
}

/* A turn-in-place command ramps its yaw rate at 2 rad/s^2 (0.2 rad/s a
 * step): wheels -+ 0.3 w; w is clamped at 2 rad/s. */
static void test_yaw_ramp(void **state)
{
    (void)state;
    init_default();
    int64_t t = T0;
    for (int k = 1; k <= 6; k++, t += P) {
        ctl_in_t in = make_in(t, 0.0, 0.6, NAV_RECOVER);
        step_ok(&in);
        const double w = k < 3 ? 0.2 * k : 0.6;
        expect_wheels(-0.3 * w, 0.3 * w);
        assert_int_equal(g_out.limited, k <= 3 ? CTL_LIMIT_YAW_ACCEL : 0);   /* 0.6f is a hair above 0.6 */
    }
    for (int k = 1; k <= 14; k++, t += P) {
        ctl_in_t in = make_in(t, 0.0, -5.0, NAV_DRIVE);
        step_ok(&in);
        const double w = k < 14 ? 0.6 - 0.2 * k : -2.0;
        expect_wheels(-0.3 * w, 0.3 * w);
        assert_true(g_out.limited & CTL_LIMIT_SPEED);
    }
}

/* v 1.2 with w 1.0 would put the right wheel at 1.5 m/s: the target is
 * scaled by 0.8 to v 0.96, w 0.8 (the same curvature), wheels 0.72, 1.2,
 * reached by the ramps and held; no wheel ever exceeds 1.2 m/s. */
static void test_wheel_limit(void **state)
{
    (void)state;
    init_default();
    int64_t t = T0;
    for (int k = 1; k <= 20; k++, t += P) {
        ctl_in_t in = make_in(t, 1.2, 1.0, NAV_DRIVE);
        step_ok(&in);
        assert_true(fabs(g_out.wheels.left_mps) <= 1.2f + 1e-6f && fabs(g_out.wheels.right_mps) <= 1.2f + 1e-6f);
        assert_true(g_out.limited & CTL_LIMIT_WHEEL);
    }
    expect_wheels(0.72, 1.2);
    assert_true(fabs(g_out.w_radps / g_out.v_mps - 1.0 / 1.2) < 1e-6);
    /* ramps at different rates: from straight 1.2 m/s to a hard left, no
     * intermediate step may exceed the wheel limit either */
    for (int k = 1; k <= 12; k++, t += P) {
        ctl_in_t in = make_in(t, 1.2, 0.0, NAV_DRIVE);
        step_ok(&in);
    }
    for (int k = 1; k <= 12; k++, t += P) {
        ctl_in_t in = make_in(t, 0.2, 2.0, NAV_DRIVE);
        step_ok(&in);
        assert_true(fabs(g_out.wheels.left_mps) <= 1.2f + 1e-6f && fabs(g_out.wheels.right_mps) <= 1.2f + 1e-6f);
    }
}

/* ---- the watchdog ---------------------------------------------------------- */

/* The last command arrives at t_c; the controller steps every `period`
 * ns with fresh poses.  The first stop comes after the timeout and at most
 * one period later; it lasts; and the stop is NAV_WHEELS_STOP_CMD with the
 * wheels at 0. */
static void stop_time_case(int64_t period, int64_t phase)
{
    ctl_cfg_t c;
    ctl_cfg_default(&c);
    c.period_ns = period;
    assert_int_equal(ctl_init(&g_s, &c), LRV_OK);
    const int64_t t_c = T0;
    ctl_in_t in = make_in(t_c, 0.8, 0.1, NAV_DRIVE);
    int64_t t_stop = -1;
    for (int64_t t = t_c + phase; t < t_c + INT64_C(2000000000); t += period) {
        in.now_ns = t;
        in.pose.t_ns = t;
        step_ok(&in);
        if (g_out.wheels.state != NAV_WHEELS_RUN) {
            if (t_stop < 0) {
                t_stop = t;
                assert_true(g_out.stop_since_ns == t);
                assert_int_equal(g_out.trips, 1);
            }
            assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_CMD);
            assert_true(g_out.wheels.left_mps == 0.0f && g_out.wheels.right_mps == 0.0f);
            assert_true(g_out.stop_since_ns == t_stop);
        } else {
            assert_true(t_stop < 0);            /* once stopped, it stays stopped */
            assert_true(t - t_c <= c.cmd_timeout_ns);
        }
        assert_true(g_out.cmd_age_ns == t - t_c);
    }
    assert_true(t_stop > 0);
    const int64_t dt = t_stop - t_c;
    if (!(dt > c.cmd_timeout_ns && dt <= c.cmd_timeout_ns + period))
        fail_msg("stop %lld ns after the last command (timeout %lld, period %lld)", (long long)dt,
                 (long long)c.cmd_timeout_ns, (long long)period);
}

static void test_watchdog_stop_time(void **state)
{
    (void)state;
    stop_time_case(P, 0);                        /* 10 Hz, in phase: stops at exactly 400 ms */
    stop_time_case(P, INT64_C(37000000));        /* out of phase */
    stop_time_case(INT64_C(20000000), 0);        /* 50 Hz: at most 320 ms */
    stop_time_case(INT64_C(20000000), INT64_C(7000000));
}

/* Resuming: a fresh command after the stop runs again, ramping from rest. */
static void test_resume(void **state)
{
    (void)state;
    init_default();
    int64_t t = T0;
    for (int k = 0; k < 10; k++, t += P) {
        ctl_in_t in = make_in(t, 1.0, 0.0, NAV_DRIVE);
        step_ok(&in);
    }
    expect_wheels(1.0, 1.0);
    ctl_in_t in = make_in(t - P, 1.0, 0.0, NAV_DRIVE);
    for (int k = 0; k < 5; k++, t += P) {            /* the planner goes quiet */
        in.now_ns = in.pose.t_ns = t;
        step_ok(&in);
    }
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_CMD);
    assert_int_equal(g_out.n_stop[NAV_WHEELS_STOP_CMD], 2);       /* 400 and 500 ms old */
    in = make_in(t, 1.0, 0.0, NAV_DRIVE);
    step_ok(&in);
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_RUN);
    expect_wheels(0.1, 0.1);
    assert_true(g_out.stop_since_ns == -1);
    assert_int_equal(g_out.trips, 1);
}

/* Every kind of bad pose stops (NAV_WHEELS_STOP_POSE); each clears when a
 * good pose comes back. */
static void test_pose_watchdog(void **state)
{
    (void)state;
    init_default();
    int64_t t = T0;
    for (int k = 0; k < 8; k++, t += P) {
        ctl_in_t in = make_in(t, 0.5, 0.0, NAV_DRIVE);
        switch (k) {
        case 0: in.pose.pos_m[1] = NAN; break;
        case 1: in.pose.att_rad[2] = INFINITY; break;
        case 2: in.pose.valid = 0; break;
        case 3: in.has_pose = 0; break;
        case 4: in.pose.t_ns = t - INT64_C(300000001); break;
        case 5: in.pose.t_ns = t + 1; break;                 /* from the future */
        case 6: in.pose.att_rad[0] = NAN; break;
        default: in.pose.valid = 2; break;
        }
        step_ok(&in);
        assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_POSE);
        assert_true(g_out.wheels.left_mps == 0.0f && g_out.wheels.right_mps == 0.0f);
        ctl_in_t good = make_in(t + P / 2, 0.5, 0.0, NAV_DRIVE);
        step_ok(&good);
        assert_int_equal(g_out.wheels.state, NAV_WHEELS_RUN);
        expect_wheels(0.05, 0.05);           /* from rest, half a period's ramp */
    }
    /* exactly at the limit is still fresh */
    ctl_in_t in = make_in(t, 0.5, 0.0, NAV_DRIVE);
    in.pose.t_ns = t - INT64_C(300000000);
    step_ok(&in);
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_RUN);
    assert_int_equal(g_out.trips, 7);                       /* the first stop follows the initial one */
    assert_int_equal(g_out.n_stop[NAV_WHEELS_STOP_POSE], 8);
}

/* Non-finite or unknown commands: NAV_WHEELS_STOP_BAD; absent or future:
 * NAV_WHEELS_STOP_CMD; NAV_STOP: NAV_WHEELS_STOP_ASKED (not a trip). */
static void test_cmd_watchdog(void **state)
{
    (void)state;
    init_default();
    int64_t t = T0;
    const struct { int kind; uint32_t want; } c[] = {
        { 0, NAV_WHEELS_STOP_BAD }, { 1, NAV_WHEELS_STOP_BAD }, { 2, NAV_WHEELS_STOP_BAD },
        { 3, NAV_WHEELS_STOP_CMD }, { 4, NAV_WHEELS_STOP_CMD }, { 5, NAV_WHEELS_STOP_ASKED },
    };
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++, t += P) {
        ctl_in_t good = make_in(t, 0.7, 0.2, NAV_DRIVE);
        step_ok(&good);
        assert_int_equal(g_out.wheels.state, NAV_WHEELS_RUN);
        ctl_in_t in = make_in(t + P / 2, 0.7, 0.2, NAV_DRIVE);
        if (c[k].kind == 0) in.cmd.v_mps = NAN;
        if (c[k].kind == 1) in.cmd.w_radps = -INFINITY;
        if (c[k].kind == 2) in.cmd.mode = 3;
        if (c[k].kind == 3) in.has_cmd = 0;
        if (c[k].kind == 4) in.cmd.stamp.t_ns = in.now_ns + 1;
        if (c[k].kind == 5) in.cmd.mode = NAV_STOP;
        step_ok(&in);
        assert_int_equal(g_out.wheels.state, c[k].want);
        assert_true(g_out.wheels.left_mps == 0.0f && g_out.wheels.right_mps == 0.0f);
        assert_true(g_out.v_mps == 0.0f && g_out.w_radps == 0.0f);
    }
    assert_int_equal(g_out.trips, 5);
    assert_int_equal(g_out.n_stop[NAV_WHEELS_STOP_ASKED], 1);
    assert_int_equal(g_out.n_stop[NAV_WHEELS_STOP_BAD], 3);
    /* NAV_STOP then a watchdog stop: that is a trip; ASKED after ASKED is not */
    ctl_in_t in = make_in(t, 0.0, 0.0, NAV_STOP);
    step_ok(&in);
    in.now_ns += INT64_C(400000000);
    in.pose.t_ns = in.now_ns;
    step_ok(&in);
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_CMD);
    assert_int_equal(g_out.trips, 6);
    /* before any command: stopped, no trip */
    init_default();
    in = make_in(T0, 0.0, 0.0, NAV_DRIVE);
    in.has_cmd = 0;
    step_ok(&in);
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_CMD);
    assert_int_equal(g_out.trips, 0);
    assert_true(g_out.cmd_age_ns == INT64_MIN);
}

/* ---- bad input, cfg, telemetry ----------------------------------------------- */

static void test_bad_input(void **state)
{
    (void)state;
    memset(&g_s, 0, sizeof g_s);
    ctl_in_t in = make_in(T0, 1.0, 0.0, NAV_DRIVE);
    assert_int_equal(ctl_step(&g_s, &in, &g_out), LRV_ERR_STATE);
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_CMD);
    init_default();
    assert_int_equal(ctl_step(NULL, &in, &g_out), LRV_ERR_ARG);
    assert_int_equal(ctl_step(&g_s, &in, NULL), LRV_ERR_ARG);
    memset(&g_out, 0x55, sizeof g_out);
    assert_int_equal(ctl_step(&g_s, NULL, &g_out), LRV_ERR_ARG);
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_CMD);
    assert_true(g_out.wheels.left_mps == 0.0f && g_out.wheels.right_mps == 0.0f);
    for (int k = 0; k < 3; k++) {
        in = make_in(T0 + k * P, 1.0, 0.0, NAV_DRIVE);
        step_ok(&in);
    }
    expect_wheels(0.3, 0.3);
    memset(&g_out, 0x55, sizeof g_out);
    assert_int_equal(ctl_step(&g_s, &in, &g_out), LRV_ERR_RANGE);      /* the same time */
    assert_int_equal(g_out.wheels.state, NAV_WHEELS_STOP_CMD);
    assert_true(g_out.wheels.left_mps == 0.0f && g_out.wheels.right_mps == 0.0f);
    in.now_ns -= 5;
    assert_int_equal(ctl_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    lrv_telemetry_t tel;
    assert_int_equal(ctl_telemetry(&g_s, &tel), LRV_OK);
    assert_int_equal(tel.steps, 3);
    /* nothing changed: the ramp goes on from 0.3 */
    in = make_in(T0 + 3 * P, 1.0, 0.0, NAV_DRIVE);
    step_ok(&in);
    expect_wheels(0.4, 0.4);
    assert_int_equal(g_out.wheels.stamp.seq, 3);
}

static void test_cfg(void **state)
{
    (void)state;
    ctl_cfg_t c;
    ctl_cfg_default(&c);
    assert_null(ctl_cfg_check(&c));
    assert_string_equal(ctl_cfg_check(NULL), "cfg");
    assert_int_equal(ctl_init(NULL, &c), LRV_ERR_ARG);
    assert_int_equal(ctl_init(&g_s, NULL), LRV_ERR_ARG);
    const struct { size_t off; float v; const char *name; } bad[] = {
        { offsetof(ctl_cfg_t, track_m), 0.0f, "track_m" },
        { offsetof(ctl_cfg_t, max_wheel_mps), NAN, "max_wheel_mps" },
        { offsetof(ctl_cfg_t, accel_mps2), -1.0f, "accel_mps2" },
        { offsetof(ctl_cfg_t, max_yaw_rate_radps), 0.0f, "max_yaw_rate_radps" },
        { offsetof(ctl_cfg_t, yaw_accel_radps2), INFINITY, "yaw_accel_radps2" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        ctl_cfg_default(&c);
        *(float *)((char *)&c + bad[k].off) = bad[k].v;
        assert_string_equal(ctl_cfg_check(&c), bad[k].name);
        g_s.ready = 1;
        assert_int_equal(ctl_init(&g_s, &c), LRV_ERR_RANGE);
        assert_int_equal(g_s.ready, 0);
    }
    ctl_cfg_default(&c);
    c.cmd_timeout_ns = -1;
    assert_string_equal(ctl_cfg_check(&c), "cmd_timeout_ns");
    ctl_cfg_default(&c);
    c.pose_timeout_ns = -1;
    assert_string_equal(ctl_cfg_check(&c), "pose_timeout_ns");
    ctl_cfg_default(&c);
    c.period_ns = 0;
    assert_string_equal(ctl_cfg_check(&c), "period_ns");
    lrv_telemetry_t t;
    assert_int_equal(ctl_telemetry(NULL, &t), LRV_ERR_ARG);
    assert_int_equal(ctl_telemetry(&g_s, NULL), LRV_ERR_ARG);
}

static int64_t g_fake_ns;
static int64_t fake_now(void *user)
{
    (void)user;
    return g_fake_ns += 700;
}

static void test_telemetry(void **state)
{
    (void)state;
    ctl_cfg_t c;
    ctl_cfg_default(&c);
    c.clock.now_ns = fake_now;
    assert_int_equal(ctl_init(&g_s, &c), LRV_OK);
    for (int k = 0; k < 4; k++) {
        ctl_in_t in = make_in(T0 + k * P, 1.0, 0.0, NAV_DRIVE);
        step_ok(&in);
    }
    lrv_telemetry_t t;
    assert_int_equal(ctl_telemetry(&g_s, &t), LRV_OK);
    assert_int_equal(t.steps, 4);
    assert_int_equal(t.overruns, 0);
    assert_true(t.last_ns == 700 && t.worst_ns == 700 && t.period_ns == P);
    assert_int_equal(t.assert_failures, 0);
}

/* ---- heap guard and golden hash ------------------------------------------------ */

/* 200 steps of a scripted drive: commands ramping and turning, a planner
 * dropout, a pose dropout, NaN, NAV_STOP, jittered step times.  The
 * FNV-1a of every output. */
static uint32_t script(int guard)
{
    init_default();
    uint32_t h = LRV_TEST_FNV_INIT;
    int64_t t = T0;
    ctl_in_t in = make_in(t, 0.0, 0.0, NAV_DRIVE);
    for (int k = 0; k < 200; k++) {
        t += P - INT64_C(3000000) + (int64_t)(lrv_test_hash32((uint32_t)k) % 6000000u);
        const int quiet = k >= 60 && k < 66;               /* the planner drops out */
        if (!quiet) {
            const double v = (k % 40) < 20 ? 1.2 : 0.3 - 0.02 * (k % 7);
            const double w = (k % 30) < 10 ? 0.0 : ((k % 30) < 20 ? 0.9 : -1.6);
            in = make_in(t, v, w, k % 50 == 49 ? NAV_STOP : NAV_DRIVE);
        }
        in.now_ns = t;
        in.pose.t_ns = (k >= 120 && k < 125) ? t - INT64_C(400000000) : t;
        if (k == 150) in.cmd.v_mps = NAN;
        if (guard) lrv_heap_guard_arm();
        const lrv_status_t st = ctl_step(&g_s, &in, &g_out);
        if (guard) assert_int_equal(lrv_heap_guard_disarm(), 0);
        assert_int_equal(st, LRV_OK);
        h = lrv_test_fnv1a(h, &g_out, sizeof g_out);
    }
    return h;
}

static void test_heap_guard(void **state)
{
    (void)state;
    (void)script(1);
}

#define CONTROLLER_GOLDEN 0x414d3938u   /* the same on x86-64, aarch64 and i686 */

static void test_golden(void **state)
{
    (void)state;
    const uint32_t h = script(0);
    assert_true(g_out.n_stop[NAV_WHEELS_STOP_CMD] > 0 && g_out.n_stop[NAV_WHEELS_STOP_POSE] > 0);
    assert_true(g_out.n_stop[NAV_WHEELS_STOP_BAD] > 0 && g_out.n_stop[NAV_WHEELS_STOP_ASKED] > 0);
    assert_int_equal(script(0), h);
    if (h != CONTROLLER_GOLDEN) fail_msg("golden hash 0x%08xu, expected 0x%08xu", h, CONTROLLER_GOLDEN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_speed_ramp),
        cmocka_unit_test(test_yaw_ramp),
        cmocka_unit_test(test_wheel_limit),
        cmocka_unit_test(test_watchdog_stop_time),
        cmocka_unit_test(test_resume),
        cmocka_unit_test(test_pose_watchdog),
        cmocka_unit_test(test_cmd_watchdog),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_cfg),
        cmocka_unit_test(test_telemetry),
        cmocka_unit_test(test_heap_guard),
        cmocka_unit_test(test_golden),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
