/* controller.c - drive command to wheel speeds, rate limits, watchdog; see
 * controller.h. */
#include "controller.h"

#include <math.h>
#include <string.h>

#include "lrv_assert.h"

void ctl_cfg_default(ctl_cfg_t *cfg)
{
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    cfg->track_m = 0.6f;
    cfg->max_wheel_mps = 1.2f;
    cfg->accel_mps2 = 1.0f;
    cfg->max_yaw_rate_radps = 2.0f;
    cfg->yaw_accel_radps2 = 2.0f;
    cfg->cmd_timeout_ns = 3 * CTL_PERIOD_NS;
    cfg->pose_timeout_ns = 3 * CTL_PERIOD_NS;
    cfg->period_ns = CTL_PERIOD_NS;
}

static int in_range(float x, double lo, double hi)
{
    return x >= lo && x <= hi;          /* false for NaN */
}

const char *ctl_cfg_check(const ctl_cfg_t *cfg)
{
    if (!cfg) return "cfg";
    if (!in_range(cfg->track_m, 0.1, 5.0)) return "track_m";
    if (!in_range(cfg->max_wheel_mps, 1e-3, 10.0)) return "max_wheel_mps";
    if (!in_range(cfg->accel_mps2, 1e-3, 100.0)) return "accel_mps2";
    if (!in_range(cfg->max_yaw_rate_radps, 1e-3, 20.0)) return "max_yaw_rate_radps";
    if (!in_range(cfg->yaw_accel_radps2, 1e-3, 100.0)) return "yaw_accel_radps2";
    if (cfg->cmd_timeout_ns < 0) return "cmd_timeout_ns";
    if (cfg->pose_timeout_ns < 0) return "pose_timeout_ns";
    if (cfg->period_ns < INT64_C(1000000) || cfg->period_ns > INT64_C(1000000000)) return "period_ns";
    return NULL;
}

lrv_status_t ctl_init(ctl_state_t *s, const ctl_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (ctl_cfg_check(cfg)) return LRV_ERR_RANGE;
    memset(s, 0, sizeof *s);
    s->cfg = *cfg;
    s->last_now_ns = INT64_MIN;
    s->state = NAV_WHEELS_STOP_CMD;
    s->stop_since_ns = -1;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    s->ready = 1;
    return LRV_OK;
}

lrv_status_t ctl_telemetry(const ctl_state_t *s, lrv_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    *out = s->tel;
    return LRV_OK;
}

/* a - b, saturating. */
static int64_t diff_sat(int64_t a, int64_t b)
{
    if (b > 0 && a < INT64_MIN + b) return INT64_MIN;
    if (b < 0 && a > INT64_MAX + b) return INT64_MAX;
    return a - b;
}

static int pose_ok(const lrv_vehicle_pose_t *p)
{
    if (p->valid != 1) return 0;
    for (int i = 0; i < 3; i++)
        if (!isfinite(p->pos_m[i]) || !isfinite(p->att_rad[i])) return 0;
    return 1;
}

/* The watchdog's verdict: NAV_WHEELS_RUN or the stop's reason. */
static uint32_t watchdog(const ctl_state_t *s, const ctl_in_t *in, const ctl_out_t *out)
{
    const nav_drive_cmd_t *c = &in->cmd;
    if (!in->has_cmd || out->cmd_age_ns < 0 || out->cmd_age_ns > s->cfg.cmd_timeout_ns) return NAV_WHEELS_STOP_CMD;
    if (!isfinite(c->v_mps) || !isfinite(c->w_radps) || c->mode > NAV_RECOVER) return NAV_WHEELS_STOP_BAD;
    if (!in->has_pose || !pose_ok(&in->pose) || out->pose_age_ns < 0 || out->pose_age_ns > s->cfg.pose_timeout_ns)
        return NAV_WHEELS_STOP_POSE;
    if (c->mode == NAV_STOP) return NAV_WHEELS_STOP_ASKED;
    return NAV_WHEELS_RUN;
}

static double clampd(double x, double lim, uint32_t *flag, uint32_t bit)
{
    if (x > lim) {
        *flag |= bit;
        return lim;
    }
    if (x < -lim) {
        *flag |= bit;
        return -lim;
    }
    return x;
}

/* (v, w) scaled down together until both wheels are within max_wheel_mps. */
static int fit_wheels(const ctl_cfg_t *k, double *v, double *w)
{
    const double half = 0.5 * k->track_m;
    const double l = fabs(*v - *w * half), r = fabs(*v + *w * half), m = l > r ? l : r;
    if (!(m > k->max_wheel_mps)) return 0;
    const double f = k->max_wheel_mps / m;
    *v *= f;
    *w *= f;
    return 1;
}

/* Steps 2 and 3 of controller.h: clamp, fit, ramp, fit, wheels. */
static void drive(ctl_state_t *s, const nav_drive_cmd_t *c, double dt, ctl_out_t *out)
{
    const ctl_cfg_t *k = &s->cfg;
    uint32_t lim = 0;
    double vt = clampd(c->v_mps, k->max_wheel_mps, &lim, CTL_LIMIT_SPEED);
    double wt = clampd(c->w_radps, k->max_yaw_rate_radps, &lim, CTL_LIMIT_SPEED);
    if (fit_wheels(k, &vt, &wt)) lim |= CTL_LIMIT_WHEEL;
    double v = s->v + clampd(vt - s->v, k->accel_mps2 * dt, &lim, CTL_LIMIT_ACCEL);
    double w = s->w + clampd(wt - s->w, k->yaw_accel_radps2 * dt, &lim, CTL_LIMIT_YAW_ACCEL);
    if (fit_wheels(k, &v, &w)) lim |= CTL_LIMIT_WHEEL;
    const double half = 0.5 * k->track_m;
    s->v = v;
    s->w = w;
    out->wheels.left_mps = (float)(v - w * half);
    out->wheels.right_mps = (float)(v + w * half);
    out->v_mps = (float)v;
    out->w_radps = (float)w;
    out->limited = lim;
}

/* out as a stop of the given kind at now (s may be NULL or not ready). */
static void stop_out(const ctl_state_t *s, int64_t now, uint32_t state, ctl_out_t *out)
{
    memset(out, 0, sizeof *out);
    out->wheels.stamp.t_ns = now;
    out->wheels.state = state;
    out->cmd_age_ns = out->pose_age_ns = INT64_MIN;
    out->stop_since_ns = -1;
    if (s && s->ready) {
        out->wheels.stamp.seq = s->seq;
        out->trips = s->trips;
        memcpy(out->n_stop, s->n_stop, sizeof out->n_stop);
        out->stop_since_ns = s->stop_since_ns;
    }
}

static void account(ctl_state_t *s, uint32_t st, int64_t now)
{
    const int watch = st == NAV_WHEELS_STOP_CMD || st == NAV_WHEELS_STOP_BAD || st == NAV_WHEELS_STOP_POSE;
    if (watch && (s->state == NAV_WHEELS_RUN || s->state == NAV_WHEELS_STOP_ASKED) && s->trips != UINT32_MAX)
        s->trips++;
    if (st == NAV_WHEELS_RUN) s->stop_since_ns = -1;
    else if (s->state == NAV_WHEELS_RUN || s->stop_since_ns < 0) s->stop_since_ns = now;
    if (LRV_ASSERT(&s->tel, st <= NAV_WHEELS_STOP_ASKED) && s->n_stop[st] != UINT32_MAX) s->n_stop[st]++;
    s->state = st;
}

lrv_status_t ctl_step(ctl_state_t *s, const ctl_in_t *in, ctl_out_t *out)
{
    lrv_status_t st = LRV_OK;
    if (!s || !in || !out) st = LRV_ERR_ARG;
    else if (!s->ready) st = LRV_ERR_STATE;
    else if (in->now_ns <= s->last_now_ns) st = LRV_ERR_RANGE;
    if (st != LRV_OK) {
        if (out) stop_out(s, in ? in->now_ns : 0, NAV_WHEELS_STOP_CMD, out);
        return st;
    }
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    const int first = s->last_now_ns == INT64_MIN;
    const int64_t gap = first ? s->cfg.period_ns : diff_sat(in->now_ns, s->last_now_ns);
    const double dt = (double)(gap > s->cfg.period_ns ? s->cfg.period_ns : gap) * 1e-9;
    s->last_now_ns = in->now_ns;
    stop_out(s, in->now_ns, NAV_WHEELS_RUN, out);
    out->cmd_age_ns = in->has_cmd ? diff_sat(in->now_ns, in->cmd.stamp.t_ns) : INT64_MIN;
    out->pose_age_ns = in->has_pose ? diff_sat(in->now_ns, in->pose.t_ns) : INT64_MIN;
    const uint32_t w = watchdog(s, in, out);
    if (w == NAV_WHEELS_RUN) {
        drive(s, &in->cmd, dt, out);
    } else {
        s->v = s->w = 0.0;
    }
    account(s, w, in->now_ns);
    out->wheels.state = w;
    out->trips = s->trips;
    memcpy(out->n_stop, s->n_stop, sizeof out->n_stop);
    out->stop_since_ns = s->stop_since_ns;
    if (s->seq != UINT32_MAX) s->seq++;
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return LRV_OK;
}
