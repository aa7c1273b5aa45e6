/* fastloop.c - the fast loop of one eye; see fastloop.h. */
#include "fastloop.h"

#include <math.h>
#include <string.h>

#include "k_gray_u8.h"
#include "k_plane_dist_s16.h"
#include "lrv_assert.h"
#include "slowloop.h"

_Static_assert((int)FL_PLANE_HELD == (int)SL_PLANE_HELD && (int)FL_PLANE_DEFAULT == (int)SL_PLANE_DEFAULT,
               "the fast loop numbers plane sources as the slow loop does");

void fl_cfg_default(fl_cfg_t *cfg)
{
    static const k_sad_stereo_params_t stereo = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    cfg->stereo = stereo;
    cfg->stereo.texture_threshold = FL_TEXTURE_THRESHOLD;   /* docs/tuning/fastloop.md */
    cfg->max_range_m = 5.0f;
    cfg->ground_thresh_mm = 150;        /* docs/tuning/fastloop.md */
    cfg->max_obstacle_mm = 1500;
    cfg->neg_obstacle_mm = 300;
    cfg->plane_hold_ns = SL_PLANE_HOLD_NS;
    cfg->default_plane.n[2] = 1.0f;
    cfg->default_plane.d = 0.0f;
    cfg->period_ns = FL_PERIOD_NS;
}

static const char *cam_check(const sup_cam_t *c)
{
    if (c->width < 32 || c->width > FL_MAX_W || c->height < 32 || c->height > FL_MAX_H) return "cam";
    if (!(c->fx > 1.0f && c->fy > 1.0f && c->baseline_m > 0.0f && c->baseline_m < 10.0f)) return "cam";
    if (!(fabsf(c->cx) < 4096.0f && fabsf(c->cy) < 4096.0f)) return "cam";
    for (int i = 0; i < 9; i++)
        if (!(fabsf(c->R_body_cam[i]) <= 1.0001f)) return "cam";
    for (int i = 0; i < 3; i++)
        if (!(fabsf(c->t_body_cam[i]) < 30.0f)) return "cam";
    return NULL;
}

static int plane_finite(const k_plane_t *p)
{
    return isfinite(p->n[0]) && isfinite(p->n[1]) && isfinite(p->n[2]) && isfinite(p->d);
}

/* Step 1's test of a plane: finite, unit within 1%, n_z >= 0.7, a
 * fixed-point form. */
static int plane_usable(const k_plane_t *p)
{
    if (!plane_finite(p)) return 0;
    const double n2 = (double)p->n[0] * p->n[0] + (double)p->n[1] * p->n[1] + (double)p->n[2] * p->n[2];
    if (!(n2 >= 0.98 && n2 <= 1.02) || !(p->n[2] >= 0.7f)) return 0;
    int16_t nq[3];
    int32_t dq;
    return k_plane_to_fixed(p, nq, &dq) == LRV_OK;
}

const char *fl_cfg_check(const fl_cfg_t *c)
{
    if (!c) return "cfg";
    const char *why = cam_check(&c->cam);
    if (why) return why;
    if (c->stereo.num_disp > FL_MAX_DISP || c->stereo.block > FL_MAX_BLOCK) return "stereo";
    const k_dims_t dims = { c->cam.width, c->cam.height };
    if (k_sad_stereo_u8_get_buffer_size(&c->stereo, dims) == 0) return "stereo";
    if (!(c->max_range_m >= 0.5f && c->max_range_m <= 15.0f)) return "max_range_m";
    if (c->ground_thresh_mm < 10 || c->ground_thresh_mm > 1000) return "ground_thresh_mm";
    if (c->max_obstacle_mm <= c->ground_thresh_mm || c->max_obstacle_mm > 5000) return "max_obstacle_mm";
    if (c->neg_obstacle_mm != 0 && (c->neg_obstacle_mm < c->ground_thresh_mm || c->neg_obstacle_mm > 5000))
        return "neg_obstacle_mm";
    if (c->plane_hold_ns < 0 || c->plane_hold_ns > FL_MAX_HOLD_NS) return "plane_hold_ns";
    if (!plane_usable(&c->default_plane)) return "default_plane";
    if (c->period_ns < 0) return "period_ns";
    return NULL;
}

/* Camera depth beyond which no point can be within max_range_m (fastloop.h
 * step 2). */
static float depth_cut_m(const fl_cfg_t *c)
{
    const float *t = c->cam.t_body_cam;
    const float tn = sqrtf(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    const float z = c->max_range_m + tn + (float)c->max_obstacle_mm / 1000.0f + 1.0f;
    return z < 32.0f ? z : 32.0f;
}

lrv_status_t fl_init(fl_state_t *s, const fl_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (fl_cfg_check(cfg)) return LRV_ERR_RANGE;
    s->cfg = *cfg;
    const k_dims_t dims = { cfg->cam.width, cfg->cam.height };
    const size_t need = k_sad_stereo_u8_get_buffer_size(&cfg->stereo, dims);
    if (need == 0 || need > sizeof s->stereo_scratch) return LRV_ERR_SIZE;
    lrv_status_t st = k_ctx_init(&s->stereo_ctx, s->stereo_scratch, sizeof s->stereo_scratch);
    if (st != LRV_OK) return st;
    const sup_cam_t *c = &cfg->cam;
    k_disp_to_points_rig_t rig = { c->fx, c->fy, c->cx, c->cy, c->baseline_m, { 0 }, { 0 } };
    memcpy(rig.R_body_cam, c->R_body_cam, sizeof rig.R_body_cam);
    memcpy(rig.t_body_cam, c->t_body_cam, sizeof rig.t_body_cam);
    st = k_disp_to_points_params_init(&s->pts_params, dims, &rig, depth_cut_m(cfg));
    if (st != LRV_OK) return st;
    const int64_t r_mm = (int64_t)floor((double)cfg->max_range_m * 1000.0 + 0.5);
    s->range2_mm2 = r_mm * r_mm;
    s->last_t_ns = INT64_MIN;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    s->ready = 1;
    return LRV_OK;
}

/* |a - b| <= hold, exact for any two int64 (the difference is taken in
 * uint64, where it cannot overflow). */
static int within_ns(int64_t a, int64_t b, int64_t hold)
{
    const uint64_t d = a >= b ? (uint64_t)a - (uint64_t)b : (uint64_t)b - (uint64_t)a;
    return d <= (uint64_t)hold;
}

/* Step 1: the plane of this frame into out. */
static void choose_plane(const fl_state_t *s, const fl_in_t *in, fl_out_t *out)
{
    out->plane_source = FL_PLANE_DEFAULT;
    out->plane = s->cfg.default_plane;
    out->plane_rejected = 0;
    if (!in->plane_valid) return;
    if (!plane_usable(&in->plane)) {
        out->plane_rejected = 1;
        return;
    }
    if (!within_ns(in->stamp.t_ns, in->plane_t_ns, s->cfg.plane_hold_ns)) return;
    out->plane_source = FL_PLANE_HELD;
    out->plane = in->plane;
}

/* Step 2: grey, stereo and the points; *n the point count. */
static lrv_status_t stereo_points(fl_state_t *s, const fl_in_t *in, fl_out_t *out, int32_t *n)
{
    const k_dims_t dims = { s->cfg.cam.width, s->cfg.cam.height };
    lrv_status_t st = k_gray_u8(dims, in->left_rgb, s->gray_l);
    if (st == LRV_OK) st = k_gray_u8(dims, in->right_rgb, s->gray_r);
    if (st == LRV_OK) st = k_sad_stereo_u8(&s->stereo_ctx, &s->cfg.stereo, dims, s->gray_l, s->gray_r, s->disp);
    if (st != LRV_OK) return st;
    int32_t nvalid = 0;
    for (int32_t i = 0; i < dims.w * dims.h; i++) nvalid += s->disp[i] >= 0;
    out->n_valid_disp = nvalid;
    st = k_disp_to_points_s16(&s->pts_params, s->disp, s->xyz, s->pix, FL_MAX_PIX, n);
    if (st != LRV_OK) return st;
    out->n_stereo = *n;
    return LRV_OK;
}

/* Step 4: the kind of a point of height h, or -1 when it is dropped (the
 * counter it goes to in *drop). */
static int kind_of(const fl_cfg_t *c, int32_t h, int32_t **drop, fl_out_t *out)
{
    if (h >= -c->ground_thresh_mm && h <= c->ground_thresh_mm) return NAV_PT_GROUND;
    if (h > c->max_obstacle_mm) {
        *drop = &out->n_overhang;
        return -1;
    }
    if (h > 0) return NAV_PT_OBSTACLE;
    if (c->neg_obstacle_mm > 0 && h < -c->neg_obstacle_mm) {
        out->n_negative++;
        return NAV_PT_OBSTACLE;
    }
    *drop = &out->n_dip;
    return -1;
}

/* Steps 3-4: heights above the plane and the classified points. */
static lrv_status_t classify(fl_state_t *s, int32_t n, fl_out_t *out)
{
    const k_plane_dist_params_t dp = { &out->plane, 1 };
    const lrv_status_t st = k_plane_dist_s16(&dp, s->xyz, n, s->h, s->plane_idx);
    if (st != LRV_OK) return st;
    int32_t k = 0;
    for (int32_t i = 0; i < n; i++) {
        const int16_t *p = &s->xyz[3 * i];
        const int64_t r2 = (int64_t)p[0] * p[0] + (int64_t)p[1] * p[1];
        if (r2 > s->range2_mm2) {
            out->n_far++;
            continue;
        }
        int32_t *drop = NULL;
        const int kind = kind_of(&s->cfg, s->h[i], &drop, out);
        if (kind < 0) {
            (*drop)++;
            continue;
        }
        nav_point_t *o = &out->pts[k++];
        o->x_mm = p[0];
        o->y_mm = p[1];
        o->h_mm = s->h[i];
        o->kind = (uint8_t)kind;
        o->reserved = 0;
        if (kind == NAV_PT_GROUND) out->n_ground++;
        else out->n_obstacle++;
    }
    out->n_points = k;
    return LRV_OK;
}

lrv_status_t fl_step(fl_state_t *s, const fl_in_t *in, fl_out_t *out)
{
    if (!s || !in || !out || !in->left_rgb || !in->right_rgb) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (in->width != s->cfg.cam.width || in->height != s->cfg.cam.height) return LRV_ERR_SIZE;
    if (in->stamp.t_ns <= s->last_t_ns) return LRV_ERR_RANGE;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    s->last_t_ns = in->stamp.t_ns;
    memset(out, 0, offsetof(fl_out_t, pts));
    out->stamp = in->stamp;
    out->pose = in->pose;
    choose_plane(s, in, out);
    int32_t n = 0;
    lrv_status_t st = stereo_points(s, in, out, &n);
    if (st == LRV_OK && LRV_ASSERT(&s->tel, n >= 0 && n <= FL_MAX_PIX)) st = classify(s, n, out);
    if (st != LRV_OK) {
        out->n_points = out->n_ground = out->n_obstacle = 0;
    }
    (void)LRV_ASSERT(&s->tel, out->n_points == out->n_ground + out->n_obstacle && out->n_points <= FL_MAX_POINTS);
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return st;
}

lrv_status_t fl_telemetry(const fl_state_t *s, lrv_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    *out = s->tel;
    return LRV_OK;
}
