/* lrv_timing_nav.c - the fast loop and the short-range maps on rendered
 * frames (forest, world seed 3, at the start of the default course: the
 * supervisor entries' world); see lrv_timing_nav.h.  Frames are rendered
 * (OSMesa) and the inputs built in setup, outside the timed step. */
#include "timing/lrv_timing_nav.h"
#include "timing/lrv_timing.h"

#include <stdlib.h>
#include <string.h>

#include "eval/lrv_rig.h"
#include "fastloop.h"
#include "sim/sim_run.h"
#include "slowloop.h"
#include "srmap.h"
#include "sup.h"

#define NAV_TM_FRAME_NS INT64_C(100000000)

/* Renders eye at res into left/right; *calib its calibration, *pose the
 * measured pose.  sim is opened once by the caller. */
static lrv_status_t render(sim_run_t *sim, int eye, int res, uint8_t *left, uint8_t *right, sup_cam_t *cam)
{
    sim_eye_frame_t f;
    memset(&f, 0, sizeof f);
    f.eye = (uint8_t)eye;
    f.res = (uint8_t)res;
    f.left = left;
    f.right = right;
    const lrv_status_t st = sim_run_render(sim, &f);
    lrv_rig_cam(&sim->rig.cam[eye][res], cam);
    return st;
}

static lrv_vehicle_pose_t measured_pose(const sim_run_t *sim, int64_t t_ns)
{
    lrv_vehicle_pose_t p;
    memset(&p, 0, sizeof p);
    p.t_ns = t_ns;
    for (int k = 0; k < 3; k++) {
        p.pos_m[k] = sim->pose.measured.pos[k];
        p.att_rad[k] = (float)sim->pose.measured.att[k];
    }
    p.valid = 1;
    return p;
}

/* ---- fast loop ------------------------------------------------------------ */

typedef struct {
    uint8_t left[FL_MAX_PIX * 3], right[FL_MAX_PIX * 3];
    fl_state_t s;
    fl_in_t in;
    fl_out_t out;
} fl_tm_ctx_t;

static lrv_status_t fastloop_init(fl_state_t *s, const sup_cam_t *cam)
{
    fl_cfg_t cfg;
    fl_cfg_default(&cfg);
    cfg.cam = *cam;
    cfg.clock = lrv_clock_monotonic();   /* the module times its own steps too */
    return fl_init(s, &cfg);
}

lrv_status_t lrv_tm_fastloop_setup(void **ctx)
{
    if (!ctx) return LRV_ERR_ARG;
    fl_tm_ctx_t *c = calloc(1, sizeof *c);
    sim_run_t *sim = calloc(1, sizeof *sim);
    if (!c || !sim) {
        free(c);
        free(sim);
        return LRV_ERR_SIZE;
    }
    sup_cam_t cam;
    lrv_status_t st = sim_run_open(sim, SIM_BIOME_FOREST, 3, "default", NULL);
    if (st == LRV_OK) {
        st = render(sim, 0, LRV_RES_LOW, c->left, c->right, &cam);
        c->in.pose = measured_pose(sim, 0);
        sim_run_close(sim);
    }
    free(sim);
    if (st == LRV_OK) st = fastloop_init(&c->s, &cam);
    c->in.width = cam.width;
    c->in.height = cam.height;
    c->in.left_rgb = c->left;
    c->in.right_rgb = c->right;
    c->in.plane.n[2] = 1.0f;          /* a held plane: the rig's ground */
    c->in.plane_valid = 1;
    if (st == LRV_OK) st = lrv_tm_fastloop_step(c);
    if (st == LRV_OK && (c->out.n_points < 1000 || c->out.plane_source != FL_PLANE_HELD)) st = LRV_ERR_STATE;
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_fastloop_step(void *ctx)
{
    fl_tm_ctx_t *c = ctx;
    c->in.stamp.t_ns += NAV_TM_FRAME_NS;
    c->in.plane_t_ns = c->in.stamp.t_ns;
    return fl_step(&c->s, &c->in, &c->out);
}

void lrv_tm_fastloop_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_fastloop_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const fl_tm_ctx_t *c = ctx;
    if (!c) return LRV_ERR_ARG;
    return fl_telemetry(&c->s, out);
}

/* ---- short-range maps ---------------------------------------------------- */

typedef struct {
    sm_state_t s;
    sm_in_t in;
    sm_out_t out;
    fl_out_t fast[SM_EYES];
    sl_out_t slow[SM_EYES];
    int step;
} sm_tm_ctx_t;

/* Both eyes' fast-loop outputs and slow-loop stereo points at the start
 * pose (the supervisor alone gives the stereo points: no weights needed). */
static lrv_status_t srmap_inputs(sm_tm_ctx_t *c, sim_run_t *sim)
{
    static uint8_t left[SUP_MAX_PIX * 3], right[SUP_MAX_PIX * 3];
    sup_state_t *sup = calloc(1, sizeof *sup);
    fl_state_t *fl = calloc(1, sizeof *fl);
    lrv_status_t st = sup && fl ? LRV_OK : LRV_ERR_SIZE;
    const lrv_vehicle_pose_t pose = measured_pose(sim, 0);
    for (int eye = 0; st == LRV_OK && eye < SM_EYES; eye++) {
        sup_cam_t cam;
        st = render(sim, eye, LRV_RES_LOW, left, right, &cam);
        if (st == LRV_OK) st = fastloop_init(fl, &cam);
        fl_in_t fi = { .pose = pose, .width = cam.width, .height = cam.height, .left_rgb = left, .right_rgb = right };
        if (st == LRV_OK) st = fl_step(fl, &fi, &c->fast[eye]);
        if (st == LRV_OK) st = render(sim, eye, LRV_RES_HIGH, left, right, &cam);
        sup_cfg_t sc;
        sup_cfg_default(&sc);
        sc.cam = cam;
        if (st == LRV_OK) st = sup_init(sup, &sc);
        const sup_in_t si = { .width = cam.width, .height = cam.height, .left_rgb = left, .right_rgb = right };
        sup_out_t so;
        if (st == LRV_OK) st = sup_step(sup, &si, &so);
        sup_stereo_params_t sp;
        sup_stereo_params_default(&sp);
        if (st == LRV_OK) st = sup_stereo_points(sup, &sp, c->slow[eye].stereo, SL_MAX_STEREO, &c->slow[eye].n_stereo);
        c->slow[eye].pose = pose;
    }
    free(sup);
    free(fl);
    return st;
}

lrv_status_t lrv_tm_srmap_setup(void **ctx)
{
    if (!ctx) return LRV_ERR_ARG;
    sm_tm_ctx_t *c = calloc(1, sizeof *c);
    sim_run_t *sim = calloc(1, sizeof *sim);
    lrv_status_t st = c && sim ? sim_run_open(sim, SIM_BIOME_FOREST, 3, "default", NULL) : LRV_ERR_SIZE;
    if (st == LRV_OK) {
        st = srmap_inputs(c, sim);
        c->in.pose = measured_pose(sim, 0);
        sim_run_close(sim);
    }
    free(sim);
    sm_cfg_t cfg;
    sm_cfg_default(&cfg);
    cfg.clock = lrv_clock_monotonic();
    if (st == LRV_OK) st = sm_init(&c->s, &cfg);
    for (int eye = 0; eye < SM_EYES && c; eye++) {
        c->in.fast[eye] = &c->fast[eye];
        c->in.slow[eye] = &c->slow[eye];
    }
    if (st == LRV_OK) st = lrv_tm_srmap_step(c);
    if (st == LRV_OK && (c->out.n_used != 4 || c->fast[0].n_points < 1000 || c->slow[0].n_stereo < 100))
        st = LRV_ERR_STATE;
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

/* One planner step: 100 ms later, the robot 0.12 m further along its
 * heading (1.2 m/s, so the near grid scrolls), both eyes' fast messages new,
 * the slow ones new every fifth step (2 Hz) and repeated in between.  The
 * messages keep their points and move with the robot. */
lrv_status_t lrv_tm_srmap_step(void *ctx)
{
    sm_tm_ctx_t *c = ctx;
    const int64_t t = (int64_t)(c->step + 1) * NAV_TM_FRAME_NS;
    c->in.stamp.t_ns = t;
    c->in.pose.t_ns = t;
    c->in.pose.pos_m[0] += 0.12;
    for (int eye = 0; eye < SM_EYES; eye++) {
        c->fast[eye].stamp.t_ns = t;
        c->fast[eye].pose = c->in.pose;
        if (c->step % 5 == 0) {
            c->slow[eye].stamp.t_ns = t;
            c->slow[eye].pose = c->in.pose;
        }
    }
    c->step++;
    return sm_step(&c->s, &c->in, &c->out);
}

void lrv_tm_srmap_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_srmap_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const sm_tm_ctx_t *c = ctx;
    if (!c) return LRV_ERR_ARG;
    return sm_telemetry(&c->s, out);
}
