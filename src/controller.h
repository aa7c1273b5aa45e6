/* controller.h - the motor controller (SPEC 3 "controller", docs/nav.md):
 * the planner's drive command to wheel speeds of the differential drive,
 * with acceleration and yaw-rate limits, and a watchdog that stops the
 * robot when the command or the pose goes stale.
 *
 * Per step (ctl_step), at the controller's time now_ns (strictly
 * increasing), with the latest drive command and the latest pose it has
 * received, each with its own stamp:
 *  1. Watchdog, in this order; the first that holds commands a stop:
 *       NAV_WHEELS_STOP_CMD    no command (has_cmd 0), or its stamp is more
 *                              than cmd_timeout_ns before now, or after now;
 *       NAV_WHEELS_STOP_BAD    v or w not finite, or a mode that is not
 *                              NAV_DRIVE, NAV_STOP or NAV_RECOVER;
 *       NAV_WHEELS_STOP_POSE   no pose (has_pose 0 or pose.valid != 1), a
 *                              pose that is not finite, or its time more
 *                              than pose_timeout_ns before now, or after it;
 *       NAV_WHEELS_STOP_ASKED  the command's mode is NAV_STOP.
 *     A command exactly cmd_timeout_ns old is still fresh: the first step
 *     after the limit stops, so with steps every period_ns the robot is
 *     told to stop at most cmd_timeout_ns + period_ns after the last
 *     command's stamp (tests/test_controller.c measures it).  A stop is
 *     both wheels 0 at once (the motor board brakes at its own limit) and
 *     resets the ramps to rest; the stop lasts while its cause does, and
 *     the next step with a fresh, valid command and pose runs again
 *     (NAV_WHEELS_RUN), ramping from rest.
 *  2. Limits (NAV_DRIVE and NAV_RECOVER): the command's v is clamped to
 *     +-max_wheel_mps and w to +-max_yaw_rate_radps; when a wheel of that
 *     target, v -+ w * track_m / 2, would exceed max_wheel_mps, v and w are
 *     scaled down by the same factor (the robot keeps the commanded
 *     curvature, slower).  Then v moves toward the target by at most
 *     accel_mps2 * dt and w by at most yaw_accel_radps2 * dt, dt = now -
 *     the previous step's now (the first step and any gap longer than
 *     period_ns use period_ns, so a late step never allows a jump); v and
 *     w ramp at their own rates, so a ramped pair that would put a wheel
 *     above max_wheel_mps is scaled down the same way.
 *  3. Differential drive: left = v - w * track_m / 2, right = v + w *
 *     track_m / 2.
 * out->limited says which limits acted (CTL_LIMIT_*).
 *
 * Defaults and why: track 0.6 m (the LAGR body, SIM_VEHICLE_TRACK_M),
 * wheels 1.2 m/s (SPEC 2's top speed), acceleration 1.0 m/s^2 (the
 * simulator's wheel limit, SIM_VEHICLE_MAX_ACCEL: a ramp the wheels can
 * follow), yaw rate 2.0 rad/s and yaw acceleration 2.0 rad/s^2 (with the
 * 0.6 m track, +-0.6 m/s and +-0.6 m/s^2 on each wheel: a turn alone uses
 * half of a wheel's speed and 60% of its acceleration; the planner's
 * sharpest arc, 1/m at 1.2 m/s, asks 1.2 rad/s), command
 * timeout 300 ms (three missed 100 ms planner periods: one late cycle is
 * jitter, three mean the planner is gone; at 1.2 m/s the robot then
 * drives at most 0.48 m blind before the stop), pose timeout 300 ms (three
 * missed 10 Hz pose updates: the commands were planned on a pose the
 * robot no longer knows), period 100 ms.  docs/tuning/controller.md.
 *
 * Interfaces.  ctl_in_t and ctl_out_t are fixed size, no pointers,
 * explicit padding (sizes checked below).  out->wheels.stamp is now_ns and
 * the controller's step count.  Bad input (NULL, before ctl_init, a time
 * not after the last step's) returns a negative status, changes nothing
 * (the step is not counted) and, when out is not NULL, writes a stop
 * (NAV_WHEELS_STOP_CMD, wheels 0) so a caller that sends out regardless
 * sends a stop.  Never allocates; ctl_state_t is caller-owned and small.
 * Telemetry: each counted step is timed by cfg.clock against cfg.period_ns;
 * ctl_telemetry copies it out.  Timing entry "controller_step"
 * (platform/timing/lrv_timing_controller.c). */
#ifndef LRV_CONTROLLER_H
#define LRV_CONTROLLER_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "nav.h"

#define CTL_PERIOD_NS INT64_C(100000000)   /* 10 Hz (SPEC 3) */

typedef struct {
    float track_m;                 /* wheel contact lines' distance, 0.1..5 */
    float max_wheel_mps;           /* each wheel, 0 < x <= 10 */
    float accel_mps2;              /* |dv/dt| of the forward speed, 0 < x <= 100 */
    float max_yaw_rate_radps;      /* 0 < x <= 20 */
    float yaw_accel_radps2;        /* |dw/dt|, 0 < x <= 100 */
    int64_t cmd_timeout_ns;        /* drive command's age limit, >= 0 */
    int64_t pose_timeout_ns;       /* pose's age limit, >= 0 */
    lrv_clock_t clock;             /* times the steps (default none) */
    int64_t period_ns;             /* the controller's period, 1 ms..1 s (default 100 ms) */
} ctl_cfg_t;

/* The defaults above. */
void ctl_cfg_default(ctl_cfg_t *cfg);
/* The name of the first invalid field ("cfg" for NULL), or NULL. */
const char *ctl_cfg_check(const ctl_cfg_t *cfg);

typedef struct {
    int64_t now_ns;                /* the controller's time (strictly increasing) */
    uint8_t has_cmd;               /* 1: cmd holds the latest drive command */
    uint8_t has_pose;              /* 1: pose holds the latest pose */
    uint16_t reserved;             /* 0 */
    uint32_t reserved2;            /* 0 */
    nav_drive_cmd_t cmd;           /* its stamp.t_ns is when it was computed */
    lrv_vehicle_pose_t pose;       /* its t_ns is its time */
} ctl_in_t;

enum {
    CTL_LIMIT_ACCEL = 1,           /* v was ramped */
    CTL_LIMIT_YAW_ACCEL = 2,       /* w was ramped */
    CTL_LIMIT_SPEED = 4,           /* the command's v or w was clamped */
    CTL_LIMIT_WHEEL = 8            /* the wheels were scaled to max_wheel_mps */
};

typedef struct {
    nav_wheel_cmd_t wheels;        /* to the motor board; state NAV_WHEELS_* */
    float v_mps, w_radps;          /* the twist the wheels give */
    uint32_t limited;              /* CTL_LIMIT_* this step */
    uint32_t trips;                /* watchdog stops begun (RUN or ASKED -> STOP_CMD/BAD/POSE) */
    uint32_t n_stop[5];            /* steps in each NAV_WHEELS_* state, [0] = running */
    uint32_t reserved;             /* 0 */
    int64_t cmd_age_ns;            /* now - the command's stamp (< 0: from the future), INT64_MIN without one */
    int64_t pose_age_ns;           /* now - the pose's time, likewise */
    int64_t stop_since_ns;         /* when the current stop began, -1 while running */
} ctl_out_t;

_Static_assert(sizeof(ctl_in_t) == 96, "ctl_in_t is 96 bytes");
_Static_assert(offsetof(ctl_out_t, cmd_age_ns) == 72 && sizeof(ctl_out_t) == 96, "ctl_out_t is 96 bytes");

typedef struct {
    ctl_cfg_t cfg;
    int ready;
    int64_t last_now_ns;           /* INT64_MIN before any step */
    uint32_t seq;                  /* steps counted */
    uint32_t state;                /* NAV_WHEELS_* of the last step */
    double v, w;                   /* the ramps */
    uint32_t trips;
    uint32_t n_stop[5];
    int64_t stop_since_ns;
    lrv_telemetry_t tel;
} ctl_state_t;

/* Validates cfg; the robot starts at rest, stopped (no command yet).
 * LRV_ERR_ARG on NULL, LRV_ERR_RANGE on a bad field; s not ready on error. */
lrv_status_t ctl_init(ctl_state_t *s, const ctl_cfg_t *cfg);
/* One controller cycle, as above.  LRV_OK with out filled; errors as in
 * "Interfaces".  Never allocates. */
lrv_status_t ctl_step(ctl_state_t *s, const ctl_in_t *in, ctl_out_t *out);
/* A copy of the controller's telemetry; LRV_ERR_ARG on NULL. */
lrv_status_t ctl_telemetry(const ctl_state_t *s, lrv_telemetry_t *out);

#endif
