/* nav_drive.c - the closed loop (nav_drive.h): set-up, the tick, the
 * operator. */
#include "nav/nav_drive.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eval/lrv_extractors.h"
#include "eval/lrv_rig.h"
#include "nav/nav_drive_internal.h"
#include "sim/sim_operator.h"
#include "timing/lrv_timing.h"

const double nd_band_lo_m[ND_BANDS + 1] = { 0.0, 5.0, 12.0, 30.0, 60.0, 100.0, 200.0 };

static const char *const k_loop_name[ND_LOOPS] = { "fast", "slow", "planner_short", "planner_long", "controller" };
static const int64_t k_loop_period_ns[ND_LOOPS] = { ND_TICK_NS, ND_SLOW_EVERY * ND_TICK_NS, ND_TICK_NS,
                                                    ND_SLOW_EVERY * ND_TICK_NS, ND_TICK_NS };

const char *nd_loop_name(int loop) { return loop >= 0 && loop < ND_LOOPS ? k_loop_name[loop] : "?"; }

void nd_cfg_default(nd_cfg_t *cfg)
{
    const sim_run_cfg_t run = SIM_RUN_CFG_DEFAULT;
    memset(cfg, 0, sizeof *cfg);
    cfg->biome = SIM_BIOME_LAB;
    cfg->seed = 1;
    cfg->long_range = 1;
    cfg->extractor = LRV_EXTRACTOR_DEFAULT;
    cfg->time_limit_s = 900.0;
    cfg->goal_tol_m = 2.0;
    cfg->stuck_window_s = 30.0;
    cfg->stuck_min_m = 1.0;
    cfg->map_accuracy = 1;
    cfg->png_every = 10;
    cfg->run = run;
}

/* ---- set-up ---------------------------------------------------------------- */

static lrv_status_t fail(nd_result_t *res, lrv_status_t st, const char *what)
{
    snprintf(res->err, sizeof res->err, "%s (%s)", what, lrv_status_str(st));
    return st;
}

static lrv_status_t init_eye(nd_t *d, int eye, nd_result_t *res)
{
    const lrv_clock_t clk = lrv_clock_monotonic();
    fl_cfg_t fc;
    fl_cfg_default(&fc);
    lrv_rig_cam(&d->sim.rig.cam[eye][LRV_RES_LOW], &fc.cam);
    fc.clock = clk;
    lrv_status_t st = fl_init(&d->fl[eye], &fc);
    if (st != LRV_OK) return fail(res, st, "the fast loop rejects the rig's 160x120 calibration");
    sl_cfg_t sc;
    sl_cfg_default(&sc);
    lrv_rig_cam(&d->sim.rig.cam[eye][LRV_RES_HIGH], &sc.sup.cam);
    sc.pyr.cam = sc.sup.cam;
    sc.clock = clk;
    st = lrv_extractor_setup(lrv_extractor_at(d->cfg.extractor), &d->rbf, &sc);
    if (st != LRV_OK) return fail(res, st, "the extractor's weights do not build");
    st = sl_init(&d->sl[eye], &sc);
    if (st != LRV_OK) return fail(res, st, "the slow loop rejects the rig's 512x384 calibration");
    return LRV_OK;
}

static lrv_status_t init_planner(nd_t *d, nd_result_t *res)
{
    const lrv_clock_t clk = lrv_clock_monotonic();
    sm_cfg_t mc;
    sm_cfg_default(&mc);
    mc.clock = clk;
    lrv_status_t st = sm_init(&d->sm, &mc);
    if (st != LRV_OK) return fail(res, st, "sm_init");
    hp_cfg_t hc;
    hp_cfg_default(&hc);
    hc.clock = clk;
    if ((st = hp_init(&d->hp, &hc)) != LRV_OK) return fail(res, st, "hp_init");
    lp_cfg_t lc;
    lp_cfg_default(&lc);
    lc.clock = clk;
    if ((st = lp_init(&d->lp, &lc)) != LRV_OK) return fail(res, st, "lp_init");
    sp_cfg_t pc;
    sp_cfg_default(&pc);
    pc.clock = clk;
    if ((st = sp_init(&d->sp, &pc)) != LRV_OK) return fail(res, st, "sp_init");
    ctl_cfg_t cc;
    ctl_cfg_default(&cc);
    cc.clock = clk;
    if ((st = ctl_init(&d->ctl, &cc)) != LRV_OK) return fail(res, st, "ctl_init");
    return LRV_OK;
}

static lrv_status_t open_log(nd_t *d, nd_result_t *res)
{
    if (!d->cfg.log_path) return LRV_OK;
    lrv_status_t st = lrv_log_writer_open(&d->log, d->cfg.log_path, &d->sim.rig, NULL);
    if (st != LRV_OK) {
        snprintf(res->err, sizeof res->err, "cannot write %s (%s)", d->cfg.log_path, lrv_status_str(st));
        return st;
    }
    d->log_open = 1;
    char text[256];
    snprintf(text, sizeof text, "biome %s seed %llu course %s route %.1f m goal (%.1f, %.1f) lrv-drive long range %s",
             sim_biome_name(d->cfg.biome), (unsigned long long)d->cfg.seed, d->sim.course->name,
             (double)d->sim.course->length_m, d->goal_x, d->goal_y, d->cfg.long_range ? "on" : "off");
    const lrv_annotation_t a = { "world", 5, text, (uint32_t)strlen(text) };
    return lrv_log_write_annotation(&d->log, 0, &a);
}

static lrv_status_t nd_open(nd_t *d, nd_result_t *res)
{
    lrv_status_t st = sim_run_open(&d->sim, d->cfg.biome, d->cfg.seed, d->cfg.course, &d->cfg.run);
    if (st != LRV_OK) {
        snprintf(res->err, sizeof res->err, "cannot start the %s world of seed %llu%s%s (%s)",
                 sim_biome_name(d->cfg.biome), (unsigned long long)d->cfg.seed, d->cfg.course ? " on course " : "",
                 d->cfg.course ? d->cfg.course : "", st == LRV_ERR_NOT_FOUND ? "no such course" : lrv_status_str(st));
        return st;
    }
    d->sim_open = 1;
    const sim_course_t *c = d->sim.course;
    snprintf(res->course, sizeof res->course, "%s", c->name);
    d->goal_x = c->goal_x;
    d->goal_y = c->goal_y;
    res->straight_m = hypot(d->goal_x - c->start_x, d->goal_y - c->start_y);
    res->route_m = c->length_m;
    for (int eye = 0; eye < ND_EYES; eye++)
        if ((st = init_eye(d, eye, res)) != LRV_OK) return st;
    if ((st = init_planner(d, res)) != LRV_OK) return st;
    if (d->cfg.map_accuracy) {
        const double h = SIM_WORLD_HALF_M - 0.5;
        st = sim_lethal_build(&d->truth, &d->sim.world, -h, -h, h, h, 0.1);
        if (st != LRV_OK) return fail(res, st, "cannot build the world's lethal raster");
        d->have_truth = 1;
    }
    for (int l = 0; l < ND_LOOPS; l++) res->loops[l].period_ns = k_loop_period_ns[l];
    return open_log(d, res);
}

static void nd_close(nd_t *d)
{
    if (d->log_open) lrv_log_writer_close(&d->log);
    if (d->have_truth) sim_lethal_free(&d->truth);
    if (d->sim_open) sim_run_close(&d->sim);
}

/* ---- the tick ----------------------------------------------------------------- */

static void loop_add(nd_result_t *res, int loop, int64_t t0)
{
    const int64_t dt = (int64_t)lrv_timing_now_ns() - t0;
    nd_loop_stats_t *l = &res->loops[loop];
    l->steps++;
    l->total_ns += (double)dt;
    if (dt > l->worst_ns) l->worst_ns = dt;
    if (dt > l->period_ns) l->overruns++;
}

static lrv_vehicle_pose_t measured_pose(const nd_t *d)
{
    lrv_vehicle_pose_t p;
    memset(&p, 0, sizeof p);
    p.t_ns = d->t_ns;
    for (int k = 0; k < 3; k++) {
        p.pos_m[k] = d->sim.pose.measured.pos[k];
        p.att_rad[k] = (float)d->sim.pose.measured.att[k];
    }
    p.valid = 1;
    return p;
}

/* Renders eye's pair at res now; the high-resolution one with its ground
 * truth when logging.  Writes the stereo (and ground-truth) records. */
static lrv_status_t render(nd_t *d, int eye, int res)
{
    nd_pair_t *pr = res == LRV_RES_LOW ? &d->lo[eye] : &d->hi[eye];
    const int gt = d->log_open && res == LRV_RES_HIGH;
    sim_eye_frame_t f;
    memset(&f, 0, sizeof f);
    f.eye = (uint8_t)eye;
    f.res = (uint8_t)res;
    f.left = pr->left;
    f.right = pr->right;
    if (gt) {
        f.depth_m = d->gt_depth;
        f.object_id = d->gt_oid;
        f.material = d->gt_mat;
        f.cls = d->gt_cls;
    }
    int64_t t0 = (int64_t)lrv_timing_now_ns();
    lrv_status_t st = sim_run_render(&d->sim, &f);
    d->res->render_s += 1e-9 * (double)((int64_t)lrv_timing_now_ns() - t0);
    if (st != LRV_OK || !d->log_open) return st;
    t0 = (int64_t)lrv_timing_now_ns();
    const lrv_stereo_frame_t sf = { f.eye, f.res, f.width, f.height, f.frame, f.exposure, f.left, f.right };
    if ((st = lrv_log_write_stereo(&d->log, (uint64_t)d->t_ns, &sf)) != LRV_OK || !gt) return st;
    lrv_gt_frame_t g;
    memset(&g, 0, sizeof g);
    g.eye = f.eye; g.res = f.res; g.width = f.width; g.height = f.height; g.frame = f.frame;
    g.depth_m = f.depth_m; g.object_id = f.object_id; g.material = f.material; g.cls = f.cls;
    st = lrv_log_write_gt(&d->log, (uint64_t)d->t_ns, &g);
    d->res->log_s += 1e-9 * (double)((int64_t)lrv_timing_now_ns() - t0);
    return st;
}

static lrv_status_t fast_loops(nd_t *d, const lrv_vehicle_pose_t *pose, nd_result_t *res)
{
    for (int eye = 0; eye < ND_EYES; eye++) {
        lrv_status_t st = render(d, eye, LRV_RES_LOW);
        if (st != LRV_OK) return fail(res, st, "rendering a 160x120 pair");
        fl_in_t in;
        memset(&in, 0, sizeof in);
        in.stamp.t_ns = d->t_ns;
        in.stamp.seq = d->tick;
        in.pose = *pose;
        in.width = ND_LO_W;
        in.height = ND_LO_H;
        in.left_rgb = d->lo[eye].left;
        in.right_rgb = d->lo[eye].right;
        if (d->have_plane[eye]) {
            in.plane = d->plane[eye];
            in.plane_t_ns = d->plane_t_ns[eye];
            in.plane_valid = 1;
        }
        const int64_t t0 = (int64_t)lrv_timing_now_ns();
        st = fl_step(&d->fl[eye], &in, &d->fl_out[eye]);
        loop_add(res, ND_LOOP_FAST, t0);
        if (st == LRV_OK) d->have_fl[eye] = 1;
        else res->step_errors[ND_LOOP_FAST]++;
    }
    return LRV_OK;
}

static lrv_status_t slow_loops(nd_t *d, const lrv_vehicle_pose_t *pose, nd_result_t *res)
{
    for (int eye = 0; eye < ND_EYES; eye++) {
        lrv_status_t st = render(d, eye, LRV_RES_HIGH);
        if (st != LRV_OK) return fail(res, st, "rendering a 512x384 pair");
        sl_in_t in;
        memset(&in, 0, sizeof in);
        in.stamp.t_ns = d->t_ns;
        in.stamp.seq = d->tick / ND_SLOW_EVERY;
        in.pose = *pose;
        in.width = ND_HI_W;
        in.height = ND_HI_H;
        in.left_rgb = d->hi[eye].left;
        in.right_rgb = d->hi[eye].right;
        const int64_t t0 = (int64_t)lrv_timing_now_ns();
        st = sl_step(&d->sl[eye], &in, &d->sl_out[eye]);
        loop_add(res, ND_LOOP_SLOW, t0);
        if (st != LRV_OK) {
            res->step_errors[ND_LOOP_SLOW]++;
            continue;
        }
        d->have_sl[eye] = 1;
        if (d->sl_out[eye].plane_source == SL_PLANE_FITTED) {
            d->plane[eye] = d->sl_out[eye].plane;
            d->plane_t_ns[eye] = d->t_ns;
            d->have_plane[eye] = 1;
        }
    }
    res->slow_frames++;
    return LRV_OK;
}

static void plan_long(nd_t *d, const lrv_vehicle_pose_t *pose, nd_result_t *res)
{
    hp_in_t hin;
    memset(&hin, 0, sizeof hin);
    hin.stamp.t_ns = d->t_ns;
    hin.stamp.seq = d->tick / ND_SLOW_EVERY;
    hin.pose = *pose;
    hin.long_range = d->cfg.long_range ? 1u : 0u;
    for (int eye = 0; eye < ND_EYES; eye++) hin.lr[eye] = d->have_sl[eye] ? &d->sl_out[eye] : NULL;
    hin.sr_near = &d->sm_out.near;
    hin.sr_far = &d->sm_out.far;
    const int64_t t0 = (int64_t)lrv_timing_now_ns();
    lrv_status_t st = hp_step(&d->hp, &hin, &d->hp_out);
    if (st == LRV_OK) {
        d->have_map = 1;
        lp_in_t lin;
        memset(&lin, 0, sizeof lin);
        lin.stamp = hin.stamp;
        lin.goal_x_m = d->goal_x;
        lin.goal_y_m = d->goal_y;
        lin.map = &d->hp_out;
        st = lp_step(&d->lp, &lin, &d->lp_out);
        if (st == LRV_OK) d->have_plan = 1;
        if (st == LRV_OK && d->lp_out.reachable) res->plan_reachable++;
    }
    loop_add(res, ND_LOOP_PLAN_LONG, t0);
    if (st != LRV_OK) res->step_errors[ND_LOOP_PLAN_LONG]++;
}

static void plan_short_and_control(nd_t *d, const lrv_vehicle_pose_t *pose, nd_result_t *res, int long_tick)
{
    sm_in_t min;
    memset(&min, 0, sizeof min);
    min.stamp.t_ns = d->t_ns;
    min.stamp.seq = d->tick;
    min.pose = *pose;
    for (int eye = 0; eye < ND_EYES; eye++) {
        min.fast[eye] = d->have_fl[eye] ? &d->fl_out[eye] : NULL;
        min.slow[eye] = d->have_sl[eye] ? &d->sl_out[eye] : NULL;
    }
    int64_t t0 = (int64_t)lrv_timing_now_ns();
    lrv_status_t st = sm_step(&d->sm, &min, &d->sm_out);
    if (st != LRV_OK) res->step_errors[ND_LOOP_PLAN_SHORT]++;
    const int64_t sm_ns = (int64_t)lrv_timing_now_ns() - t0;
    if (long_tick) plan_long(d, pose, res);
    t0 = (int64_t)lrv_timing_now_ns() - sm_ns;   /* the short planner's loop: sm_step + sp_step */
    sp_in_t pin;
    memset(&pin, 0, sizeof pin);
    pin.stamp.t_ns = d->t_ns;
    pin.stamp.seq = d->tick;
    pin.pose = *pose;
    pin.goal_x_m = d->goal_x;
    pin.goal_y_m = d->goal_y;
    pin.map_t_ns = d->sm_out.stamp.t_ns;
    pin.v_mps = d->ctl_out.v_mps;
    pin.near = &d->sm_out.near;
    pin.far = &d->sm_out.far;
    pin.plan = d->have_plan ? &d->lp_out : NULL;
    st = sp_step(&d->sp, &pin, &d->sp_out);
    loop_add(res, ND_LOOP_PLAN_SHORT, t0);
    if (st < 0) res->step_errors[ND_LOOP_PLAN_SHORT]++;
    if (d->sp_out.reason < 8) res->sp_reason[d->sp_out.reason]++;
    ctl_in_t cin;
    memset(&cin, 0, sizeof cin);
    cin.now_ns = d->t_ns;
    cin.has_cmd = 1;
    cin.has_pose = 1;
    cin.cmd = d->sp_out.cmd;
    cin.pose = *pose;
    t0 = (int64_t)lrv_timing_now_ns();
    st = ctl_step(&d->ctl, &cin, &d->ctl_out);
    loop_add(res, ND_LOOP_CTL, t0);
    if (st != LRV_OK) res->step_errors[ND_LOOP_CTL]++;
    if (d->ctl_out.wheels.state < 5) res->ctl_stop[d->ctl_out.wheels.state]++;
}

/* ---- the operator ---------------------------------------------------------------- */

static int path_push(nd_t *d, nd_result_t *res, double x, double y)
{
    if (res->n_path == d->path_cap) {
        const uint32_t cap = d->path_cap ? 2 * d->path_cap : 4096;
        float *p = realloc(res->path_xy, (size_t)cap * 2 * sizeof *p);
        if (!p) return -1;
        res->path_xy = p;
        d->path_cap = cap;
    }
    res->path_xy[2 * res->n_path] = (float)x;
    res->path_xy[2 * res->n_path + 1] = (float)y;
    res->n_path++;
    return 0;
}

static lrv_status_t intervene(nd_t *d, nd_result_t *res, int collision)
{
    const double x = d->sim.pose.truth.pos[0], y = d->sim.pose.truth.pos[1];
    if (res->n_marks < ND_MAX_MARKS) {
        nd_mark_t *m = &res->marks[res->n_marks++];
        m->x = x;
        m->y = y;
        m->t_s = (double)d->t_ns * 1e-9;
        m->collision = (uint8_t)collision;
    }
    res->interventions++;
    if (collision) res->collisions++;
    else res->stuck++;
    sim_route_point_t where;
    lrv_status_t st = sim_run_put_back(&d->sim, &where);
    for (int k = 1; st == LRV_ERR_STATE && k <= 40; k++) {   /* refused: further along the route */
        sim_route_point_t p;
        if (sim_route_at(d->sim.course, where.progress_m + 0.5 * k, &p) != LRV_OK) break;
        st = sim_run_place(&d->sim, p.x, p.y, p.heading_rad);
    }
    if (st != LRV_OK) return fail(res, st, "the operator cannot put the robot back on its route");
    d->stuck_t0_ns = d->t_ns;
    d->stuck_tick0 = res->n_path;
    return LRV_OK;
}

/* After the simulator's step: goal, collision, stuck. 1: the run is over. */
static int operator_check(nd_t *d, nd_result_t *res, lrv_status_t *st)
{
    const double x = d->sim.pose.truth.pos[0], y = d->sim.pose.truth.pos[1];
    res->goal_dist_m = hypot(x - d->goal_x, y - d->goal_y);
    if (res->goal_dist_m <= d->cfg.goal_tol_m) {
        res->reached_goal = 1;
        return 1;
    }
    if (sim_run_collided(&d->sim)) {
        *st = intervene(d, res, 1);
        return *st != LRV_OK;
    }
    const int64_t window_ns = (int64_t)llround(d->cfg.stuck_window_s * 1e9);
    if (d->t_ns - d->stuck_t0_ns >= window_ns) {
        const uint32_t back = (uint32_t)(window_ns / ND_TICK_NS);
        const uint32_t i = res->n_path - 1 - back;   /* the position window_ns ago */
        const double moved = hypot(x - res->path_xy[2 * i], y - res->path_xy[2 * i + 1]);
        if (moved < d->cfg.stuck_min_m) {
            *st = intervene(d, res, 0);
            return *st != LRV_OK;
        }
    }
    return 0;
}

/* ---- the run ------------------------------------------------------------------------ */

static void progress_line(const nd_t *d, const nd_result_t *res, double wall0)
{
    fprintf(stderr, "lrv-drive: %s-%llu %s long range %s  t=%.1f s  %.1f m driven  %.1f m to goal  %u interventions  "
            "%.1f s wall\n", sim_biome_name(d->cfg.biome), (unsigned long long)d->cfg.seed, res->course,
            d->cfg.long_range ? "on" : "off", (double)d->t_ns * 1e-9, d->sim.veh.odometer_m, res->goal_dist_m,
            res->interventions, (double)lrv_timing_now_ns() * 1e-9 - wall0);
}

static lrv_status_t tick(nd_t *d, nd_result_t *res)
{
    const lrv_vehicle_pose_t pose = measured_pose(d);
    const int slow = d->tick % ND_SLOW_EVERY == 0;
    lrv_status_t st = LRV_OK;
    if (d->log_open) st = lrv_log_write_pose(&d->log, (uint64_t)d->t_ns, &d->sim.pose);
    if (st != LRV_OK) return fail(res, st, "writing the log");
    if ((st = fast_loops(d, &pose, res)) != LRV_OK) return st;
    if (slow && (st = slow_loops(d, &pose, res)) != LRV_OK) return st;
    plan_short_and_control(d, &pose, res, slow);
    int64_t t0 = (int64_t)lrv_timing_now_ns();
    if (slow && d->have_map && d->have_truth) nd_eval_map(d, res);
    res->eval_s += 1e-9 * (double)((int64_t)lrv_timing_now_ns() - t0);
    t0 = (int64_t)lrv_timing_now_ns();
    if (slow && d->cfg.png_dir && d->cfg.png_every > 0 && (res->slow_frames - 1) % (uint32_t)d->cfg.png_every == 0)
        if ((st = nd_picture(d, res)) != LRV_OK) return st;
    res->picture_s += 1e-9 * (double)((int64_t)lrv_timing_now_ns() - t0);
    st = sim_run_step(&d->sim, (double)ND_TICK_NS * 1e-9, d->ctl_out.wheels.left_mps, d->ctl_out.wheels.right_mps);
    if (st != LRV_OK) return fail(res, st, "the simulator's step");
    d->tick++;
    d->t_ns += ND_TICK_NS;
    res->ticks = d->tick;
    return LRV_OK;
}

static const char *cfg_check(const nd_cfg_t *c)
{
    if (!lrv_extractor_at(c->extractor)) return "extractor";
    if (!(c->time_limit_s > 0.0 && c->time_limit_s <= ND_MAX_TIME_S)) return "time_limit_s";
    if (!(c->goal_tol_m > 0.0 && c->goal_tol_m <= 100.0)) return "goal_tol_m";
    if (!(c->stuck_window_s >= 1.0 && c->stuck_window_s <= 600.0)) return "stuck_window_s";
    if (!(c->stuck_min_m >= 0.0 && c->stuck_min_m <= 100.0)) return "stuck_min_m";
    if (c->png_dir && c->png_every < 1) return "png_every";
    return NULL;
}

lrv_status_t nd_run(const nd_cfg_t *cfg, nd_result_t *res)
{
    if (!cfg || !res) return LRV_ERR_ARG;
    memset(res, 0, sizeof *res);
    const char *bad = cfg_check(cfg);
    if (bad) {
        snprintf(res->err, sizeof res->err, "bad configuration: %s", bad);
        return LRV_ERR_ARG;
    }
    const double wall0 = (double)lrv_timing_now_ns() * 1e-9;
    nd_t *d = calloc(1, sizeof *d);
    if (!d) return fail(res, LRV_ERR_SIZE, "out of memory");
    d->cfg = *cfg;
    d->res = res;
    lrv_status_t st = nd_open(d, res);
    double last = wall0;
    const int64_t limit_ns = (int64_t)llround(cfg->time_limit_s * 1e9);
    if (st == LRV_OK && path_push(d, res, d->sim.pose.truth.pos[0], d->sim.pose.truth.pos[1]))
        st = fail(res, LRV_ERR_SIZE, "out of memory");
    while (st == LRV_OK && d->t_ns < limit_ns) {
        if ((st = tick(d, res)) != LRV_OK) break;
        if (path_push(d, res, d->sim.pose.truth.pos[0], d->sim.pose.truth.pos[1])) {
            st = fail(res, LRV_ERR_SIZE, "out of memory");
            break;
        }
        if (operator_check(d, res, &st)) break;
        const double now = (double)lrv_timing_now_ns() * 1e-9;
        if (cfg->progress && now - last >= 5.0) {
            last = now;
            progress_line(d, res, wall0);
        }
    }
    if (d->sim_open) {
        res->time_s = (double)d->t_ns * 1e-9;
        res->distance_m = d->sim.veh.odometer_m;
    }
    if (cfg->progress && st == LRV_OK) progress_line(d, res, wall0);
    nd_close(d);
    free(d);
    res->wall_s = (double)lrv_timing_now_ns() * 1e-9 - wall0;
    return st;
}

void nd_result_free(nd_result_t *res)
{
    if (!res) return;
    free(res->path_xy);
    res->path_xy = NULL;
    res->n_path = 0;
}
