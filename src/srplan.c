/* srplan.c - the short-range planner, its libccd footprint checks, the
 * mediation with the long-range plan and the recovery; see srplan.h. */
#include "srplan.h"

#include <ccd/ccd.h>
#include <ccd/vec3.h>
#include <math.h>
#include <string.h>

#include "lrv_assert.h"
#include "lrv_math.h"

#define PI 3.14159265358979323846
#define TWO_PI 6.28318530717958647692
#define FOOT_HZ 0.5              /* half heights of the 3-D boxes given to libccd: */
#define CELL_HZ 1.0              /* different, so no two faces are coplanar */
#define GJK_MAX_ITER 100ul
#define TURN_STEP_RAD 0.1        /* heading step of the turn-in-place check */
#define ROUND_EPS 1e-6           /* slack of the sample counts (float lengths) */
#define SAT_W (NAV_GRID_MAX_N + 1)

/* An upright box for libccd: centre, heading cos/sin, half extents. */
typedef struct {
    double cx, cy, c, s, hx, hy, hz;
} box_t;

/* A grid as one step sees it: positions relative to the robot. */
typedef struct {
    const uint8_t *state;
    const int32_t *sat;
    int n;
    double ox, oy;               /* south-west corner of cell (0, 0) */
    double cm, half;             /* cell side and half side, m */
} grid_view_t;

typedef struct {
    grid_view_t g[2];
    double px, py, yaw, c0, s0;  /* the pose */
    double hl, hw;               /* footprint half length and width */
    box_t start;                 /* the footprint at the pose (relative, so at 0, 0) */
    ccd_t ccd;
} step_t;

/* ---- cfg -------------------------------------------------------------- */

void sp_cfg_default(sp_cfg_t *cfg)
{
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    cfg->n_curv = 21;
    for (int i = 0; i < 21; i++) cfg->curv_inv_m[i] = (float)(i - 10) / 10.0f;
    cfg->n_speeds = 3;
    cfg->speed_mps[0] = 0.4f;
    cfg->speed_mps[1] = 0.8f;
    cfg->speed_mps[2] = 1.2f;
    cfg->arc_time_s = 3.0f;
    cfg->sample_m = 0.1f;
    cfg->length_m = 1.0f;
    cfg->width_m = 0.7f;
    cfg->n_levels = 3;
    cfg->margin_m[0] = 0.10f;
    cfg->margin_m[1] = 0.25f;
    cfg->margin_m[2] = 0.45f;
    cfg->w_goal = 1.0f;
    cfg->w_clear = 0.5f;
    cfg->w_turn = 0.3f;
    cfg->w_switch = 0.2f;
    cfg->plan_cost_per_m = 1000.0f;
    cfg->unreachable_m = 1000.0f;
    cfg->plan_goal_tol_m = 1.0f;
    cfg->goal_stop_m = 2.0f;
    cfg->latency_s = 0.3f;
    cfg->decel_mps2 = 1.0f;
    cfg->dir_radius_m = 3.0f;
    cfg->turn_rate_radps = 0.6f;
    cfg->turn_check_rad = 0.5f;
    cfg->turn_max_rad = (float)PI;
    cfg->back_speed_mps = 0.3f;
    cfg->back_dist_m = 0.5f;
    cfg->max_attempts = 3;
    cfg->turn_timeout_ns = INT64_C(8000000000);
    cfg->back_timeout_ns = INT64_C(4000000000);
    cfg->stuck_retry_ns = INT64_C(5000000000);
    cfg->pose_max_age_ns = 3 * SP_PERIOD_NS;
    cfg->map_max_age_ns = 3 * SP_PERIOD_NS;
    cfg->plan_max_age_ns = INT64_C(2000000000);
    cfg->period_ns = SP_PERIOD_NS;
}

static int in_range(float x, double lo, double hi)
{
    return x >= lo && x <= hi;          /* false for NaN */
}

static const char *check_arcs(const sp_cfg_t *c)
{
    if (c->n_curv < 1 || c->n_curv > SP_MAX_CURV) return "n_curv";
    for (int i = 0; i < c->n_curv; i++)
        if (!in_range(c->curv_inv_m[i], -SP_MAX_CURV_INV_M, SP_MAX_CURV_INV_M)) return "curv_inv_m";
    if (c->n_speeds < 1 || c->n_speeds > SP_MAX_SPEEDS) return "n_speeds";
    for (int k = 0; k < c->n_speeds; k++)
        if (!in_range(c->speed_mps[k], 1e-3, 2.0)) return "speed_mps";
    if (!in_range(c->arc_time_s, 1e-3, 100.0)) return "arc_time_s";
    for (int k = 0; k < c->n_speeds; k++)
        if ((double)c->arc_time_s * c->speed_mps[k] > SP_MAX_ARC_M) return "arc_time_s";
    if (!in_range(c->sample_m, SP_MIN_SAMPLE_M, SP_MAX_SAMPLE_M)) return "sample_m";
    if (!in_range(c->length_m, 0.1, 5.0)) return "length_m";
    if (!in_range(c->width_m, 0.1, 5.0)) return "width_m";
    if (c->n_levels < 1 || c->n_levels > SP_MAX_LEVELS) return "n_levels";
    for (int l = 0; l < c->n_levels; l++) {
        if (!in_range(c->margin_m[l], 0.0, 2.0)) return "margin_m";
        if (l > 0 && !(c->margin_m[l] > c->margin_m[l - 1])) return "margin_m";
    }
    return NULL;
}

static const char *check_weights(const sp_cfg_t *c)
{
    if (!in_range(c->w_goal, 0.0, 1e6)) return "w_goal";
    if (!in_range(c->w_clear, 0.0, 1e6)) return "w_clear";
    if (!in_range(c->w_turn, 0.0, 1e6)) return "w_turn";
    if (!in_range(c->w_switch, 0.0, 1e6)) return "w_switch";
    if (!in_range(c->plan_cost_per_m, 1e-6, 1e9)) return "plan_cost_per_m";
    if (!in_range(c->unreachable_m, 0.0, 1e9)) return "unreachable_m";
    if (!in_range(c->plan_goal_tol_m, 0.0, 1e6)) return "plan_goal_tol_m";
    if (!in_range(c->goal_stop_m, 0.0, 1e6)) return "goal_stop_m";
    if (!in_range(c->latency_s, 0.0, 10.0)) return "latency_s";
    if (!in_range(c->decel_mps2, 1e-3, 100.0)) return "decel_mps2";
    return NULL;
}

static const char *check_recovery(const sp_cfg_t *c)
{
    if (!in_range(c->dir_radius_m, 0.5, 50.0)) return "dir_radius_m";
    if (!in_range(c->turn_rate_radps, 1e-3, 3.0)) return "turn_rate_radps";
    if (!in_range(c->turn_check_rad, 0.05, PI)) return "turn_check_rad";
    if (!in_range(c->turn_max_rad, 0.1, TWO_PI)) return "turn_max_rad";
    if (!in_range(c->back_speed_mps, 1e-3, 1.0)) return "back_speed_mps";
    if (!in_range(c->back_dist_m, 0.05, SP_MAX_ARC_M)) return "back_dist_m";
    if (c->max_attempts < 1 || c->max_attempts > 100) return "max_attempts";
    if (c->turn_timeout_ns <= 0) return "turn_timeout_ns";
    if (c->back_timeout_ns <= 0) return "back_timeout_ns";
    if (c->stuck_retry_ns <= 0) return "stuck_retry_ns";
    if (c->pose_max_age_ns < 0) return "pose_max_age_ns";
    if (c->map_max_age_ns < 0) return "map_max_age_ns";
    if (c->plan_max_age_ns < 0) return "plan_max_age_ns";
    if (c->period_ns < 0) return "period_ns";
    return NULL;
}

const char *sp_cfg_check(const sp_cfg_t *cfg)
{
    if (!cfg) return "cfg";
    const char *bad = check_arcs(cfg);
    if (!bad) bad = check_weights(cfg);
    if (!bad) bad = check_recovery(cfg);
    return bad;
}

/* ---- init: the sample tables ------------------------------------------ */

/* Pose after driving s metres on curvature k from the origin, heading 0. */
static sp_pose_t arc_pose(double k, double s)
{
    sp_pose_t p = { s, 0.0, 1.0, 0.0 };
    if (k == 0.0) return p;
    double sh, ch;
    lrv_sincos_det(0.5 * k * s, &sh, &ch);
    p.u = 2.0 * sh * ch / k;             /* sin(ks) / k */
    p.v = 2.0 * sh * sh / k;             /* (1 - cos(ks)) / k, without the cancellation */
    p.c = ch * ch - sh * sh;
    p.s = 2.0 * sh * ch;
    return p;
}

static void build_tables(sp_state_t *s)
{
    const sp_cfg_t *c = &s->cfg;
    const double ds = c->sample_m;
    s->n_tab = (int)floor(SP_MAX_ARC_M / ds + ROUND_EPS);
    for (int k = 0; k < c->n_speeds; k++) {
        const double len = (double)c->arc_time_s * c->speed_mps[k];
        s->arc_j[k] = (int)ceil(len / ds - ROUND_EPS);
        if (s->arc_j[k] < 1) s->arc_j[k] = 1;
        for (int i = 0; i < c->n_curv; i++)
            s->end[k * c->n_curv + i] = arc_pose(c->curv_inv_m[i], len);
    }
    for (int i = 0; i < c->n_curv; i++) {
        s->samp[i][0] = arc_pose(0.0, 0.0);
        for (int j = 1; j <= s->n_tab; j++) s->samp[i][j] = arc_pose(c->curv_inv_m[i], j * ds);
    }
    for (int d = 0; d < SP_DIRS; d++) lrv_sincos_det(TWO_PI * d / SP_DIRS, &s->dir_s[d], &s->dir_c[d]);
}

static void reset_recovery(sp_state_t *s)
{
    s->rec_state = SP_REC_NONE;
    s->rec_attempts = 0;
    s->rec_dir = 1;
    s->rec_t0 = -1;
    s->rec_x0 = s->rec_y0 = s->rec_turned = s->rec_last_yaw = s->rec_target = 0.0;
}

lrv_status_t sp_init(sp_state_t *s, const sp_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (sp_cfg_check(cfg)) return LRV_ERR_RANGE;
    s->cfg = *cfg;
    build_tables(s);
    for (int k = 0; k < cfg->n_speeds; k++)
        if (s->arc_j[k] > s->n_tab || s->n_tab > SP_MAX_SAMPLES) return LRV_ERR_RANGE;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    s->last_t_ns = INT64_MIN;
    reset_recovery(s);
    s->have_prev = 0;
    s->prev_curv = 0.0;
    s->j_eval = 0;
    s->ready = 1;
    return LRV_OK;
}

lrv_status_t sp_telemetry(const sp_state_t *s, lrv_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    *out = s->tel;
    return LRV_OK;
}

/* ---- libccd: support functions of the boxes ---------------------------- */

static void box_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const box_t *b = obj;
    const double dx = ccdVec3X(dir), dy = ccdVec3Y(dir), dz = ccdVec3Z(dir);
    const double lx = dx * b->c + dy * b->s, ly = dy * b->c - dx * b->s;
    const double px = lx >= 0.0 ? b->hx : -b->hx, py = ly >= 0.0 ? b->hy : -b->hy;
    ccdVec3Set(out, b->cx + px * b->c - py * b->s, b->cy + px * b->s + py * b->c, dz >= 0.0 ? b->hz : -b->hz);
}

/* GJK's first direction: from the first box's centre to the second's. */
static void box_first_dir(const void *o1, const void *o2, ccd_vec3_t *dir)
{
    const box_t *a = o1, *b = o2;
    const double dx = b->cx - a->cx, dy = b->cy - a->cy;
    if (dx == 0.0 && dy == 0.0) ccdVec3Set(dir, 1.0, 0.0, 0.0);
    else ccdVec3Set(dir, dx, dy, 0.0);
}

/* ---- the grids -------------------------------------------------------- */

static void build_sat(int32_t *sat, const nav_grid_t *g)
{
    const int n = g->n;
    for (int i = 0; i <= n; i++) sat[i] = 0;
    for (int j = 0; j < n; j++) {
        int32_t row = 0;
        sat[(j + 1) * SAT_W] = 0;
        for (int i = 0; i < n; i++) {
            row += g->state[j * NAV_GRID_MAX_N + i] == NAV_CELL_OBSTACLE;
            sat[(j + 1) * SAT_W + i + 1] = sat[j * SAT_W + i + 1] + row;
        }
    }
}

static void make_view(grid_view_t *v, const nav_grid_t *g, const int32_t *sat, double px, double py)
{
    v->state = g->state;
    v->sat = sat;
    v->n = g->n;
    v->cm = g->cell_mm / 1000.0;
    v->half = 0.5 * v->cm;
    v->ox = (double)g->x0_mm / 1000.0 - px;
    v->oy = (double)g->y0_mm / 1000.0 - py;
}

/* Cells r = [i0, i1] x [j0, j1] of g overlapping [x0, x1] x [y0, y1]; 0 if none. */
static int cell_range(const grid_view_t *g, double x0, double x1, double y0, double y1, int r[4])
{
    const double a0 = floor((x0 - g->ox) / g->cm), a1 = floor((x1 - g->ox) / g->cm);
    const double b0 = floor((y0 - g->oy) / g->cm), b1 = floor((y1 - g->oy) / g->cm);
    if (!(a1 >= 0.0 && b1 >= 0.0 && a0 < g->n && b0 < g->n)) return 0;
    r[0] = a0 < 0.0 ? 0 : (int)a0;
    r[1] = a1 >= g->n ? g->n - 1 : (int)a1;
    r[2] = b0 < 0.0 ? 0 : (int)b0;
    r[3] = b1 >= g->n ? g->n - 1 : (int)b1;
    return 1;
}

static int32_t sat_count(const int32_t *sat, const int r[4])
{
    return sat[(r[3] + 1) * SAT_W + r[1] + 1] - sat[r[2] * SAT_W + r[1] + 1]
         - sat[(r[3] + 1) * SAT_W + r[0]] + sat[r[2] * SAT_W + r[0]];
}

/* ---- footprint against cells ----------------------------------------- */

/* 1 if the footprint foot0 inflated by m on every side touches the cell
 * centred at (qx, qy) with half side h. */
static int cell_hits_m(const step_t *x, const box_t *foot0, double m, double qx, double qy, double h)
{
    const double hx = x->hl + m, hy = x->hw + m;
    const double dx = qx - foot0->cx, dy = qy - foot0->cy;
    const double u = dx * foot0->c + dy * foot0->s, v = dy * foot0->c - dx * foot0->s;
    const double r = h * (fabs(foot0->c) + fabs(foot0->s));   /* the cell's half extent on both axes */
    if (fabs(u) > hx + r || fabs(v) > hy + r) return 0;
    const box_t foot = { foot0->cx, foot0->cy, foot0->c, foot0->s, hx, hy, FOOT_HZ };
    const box_t cell = { qx, qy, 1.0, 0.0, h, h, CELL_HZ };
    return ccdGJKIntersect(&foot, &cell, &x->ccd) ? 1 : 0;
}

static int cell_hits(const sp_state_t *s, const step_t *x, const box_t *foot0, int level,
                     double qx, double qy, double h)
{
    return cell_hits_m(x, foot0, s->cfg.margin_m[level], qx, qy, h);
}

/* A cell already within the safety margin of the footprint at the pose (a
 * contact cell) blocks a sample only when it touches the bare footprint:
 * the robot may move away from what it stands beside without touching it,
 * rather than count every move, the way back included, as blocked. */
static int blocks(const sp_state_t *s, const step_t *x, const box_t *foot0, double qx, double qy, double h)
{
    if (!cell_hits_m(x, &x->start, s->cfg.margin_m[0], qx, qy, h)) return 1;
    return cell_hits_m(x, foot0, 0.0, qx, qy, h);
}

/* The level count (<= lim) of the footprint foot0 against one grid. */
static int grid_levels(const sp_state_t *s, const step_t *x, const grid_view_t *g, const box_t *foot0, int lim)
{
    const double m = s->cfg.margin_m[lim - 1];
    const double hx = x->hl + m, hy = x->hw + m;
    const double ac = fabs(foot0->c), as = fabs(foot0->s);
    const double ex = ac * hx + as * hy, ey = as * hx + ac * hy;
    int r[4];
    if (!cell_range(g, foot0->cx - ex, foot0->cx + ex, foot0->cy - ey, foot0->cy + ey, r)) return lim;
    if (sat_count(g->sat, r) == 0) return lim;
    for (int j = r[2]; j <= r[3]; j++) {
        const uint8_t *row = g->state + (size_t)j * NAV_GRID_MAX_N;
        const double qy = g->oy + (j + 0.5) * g->cm;
        for (int i = r[0]; i <= r[1]; i++) {
            if (row[i] != NAV_CELL_OBSTACLE) continue;
            const double qx = g->ox + (i + 0.5) * g->cm;
            while (lim > 0 && cell_hits(s, x, foot0, lim - 1, qx, qy, g->half)) {
                if (lim == 1 && !blocks(s, x, foot0, qx, qy, g->half)) break;
                lim--;
            }
            if (lim == 0) return 0;
        }
    }
    return lim;
}

/* Levels (0..lim) of the footprint at (cx, cy) with heading (c, sn) that
 * touch no obstacle cell of either grid. */
static int box_levels(const sp_state_t *s, const step_t *x, double cx, double cy, double c, double sn, int lim)
{
    const box_t foot0 = { cx, cy, c, sn, x->hl, x->hw, FOOT_HZ };
    for (int g = 0; g < 2 && lim > 0; g++) lim = grid_levels(s, x, &x->g[g], &foot0, lim);
    return lim;
}

/* Samples 1..j_eval of curvature i: jb[i] and the prefix levels. */
static void eval_curvature(sp_state_t *s, const step_t *x, int i)
{
    int lim = s->cfg.n_levels;
    s->lvl[i][0] = (uint8_t)lim;
    s->jb[i] = s->j_eval + 1;
    for (int j = 1; j <= s->j_eval; j++) {
        const sp_pose_t *p = &s->samp[i][j];
        const double cx = x->c0 * p->u - x->s0 * p->v, cy = x->s0 * p->u + x->c0 * p->v;
        const double c = x->c0 * p->c - x->s0 * p->s, sn = x->s0 * p->c + x->c0 * p->s;
        lim = box_levels(s, x, cx, cy, c, sn, lim);
        if (lim == 0) {
            s->jb[i] = j;
            return;
        }
        s->lvl[i][j] = (uint8_t)lim;
    }
}

/* ---- inputs ----------------------------------------------------------- */

static int grid_ok(const nav_grid_t *g)
{
    return g->n >= 1 && g->n <= NAV_GRID_MAX_N && g->cell_mm >= 1 && g->cell_mm <= SP_MAX_CELL_MM;
}

static lrv_status_t check_input(const sp_state_t *s, const sp_in_t *in, const sp_out_t *out)
{
    if (!s || !in || !out || !in->near || !in->far) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (!grid_ok(in->near) || !grid_ok(in->far)) return LRV_ERR_SIZE;
    if (in->stamp.t_ns <= s->last_t_ns) return LRV_ERR_RANGE;
    if (!isfinite(in->goal_x_m) || !isfinite(in->goal_y_m) || !isfinite(in->v_mps)) return LRV_ERR_RANGE;
    if (in->pose.valid == 1) {
        const lrv_vehicle_pose_t *p = &in->pose;
        if (!isfinite(p->pos_m[0]) || !isfinite(p->pos_m[1]) || !isfinite(p->pos_m[2])) return LRV_ERR_RANGE;
        if (!isfinite(p->att_rad[0]) || !isfinite(p->att_rad[1])) return LRV_ERR_RANGE;
        if (!(fabs((double)p->att_rad[2]) <= SP_MAX_YAW_RAD)) return LRV_ERR_RANGE;
    }
    return LRV_OK;
}

/* t is at most max_age before now, and not after it. */
static int fresh(int64_t now, int64_t t, int64_t max_age)
{
    if (t > now) return 0;
    return (uint64_t)now - (uint64_t)t <= (uint64_t)max_age;
}

static uint32_t stale_reason(const sp_state_t *s, const sp_in_t *in)
{
    if (in->pose.valid != 1) return SP_REASON_NO_POSE;
    if (!fresh(in->stamp.t_ns, in->pose.t_ns, s->cfg.pose_max_age_ns)) return SP_REASON_STALE_POSE;
    if (!fresh(in->stamp.t_ns, in->map_t_ns, s->cfg.map_max_age_ns)) return SP_REASON_STALE_MAP;
    return 0;
}

static int plan_usable(const sp_state_t *s, const sp_in_t *in)
{
    const lp_out_t *p = in->plan;
    if (!p || !p->reachable) return 0;
    if (!fresh(in->stamp.t_ns, p->stamp.t_ns, s->cfg.plan_max_age_ns)) return 0;
    const double dx = p->goal_x_m - in->goal_x_m, dy = p->goal_y_m - in->goal_y_m;
    return dx * dx + dy * dy <= (double)s->cfg.plan_goal_tol_m * s->cfg.plan_goal_tol_m;
}

/* ---- outputs ---------------------------------------------------------- */

static void set_cmd(sp_out_t *out, uint32_t mode, double v, double w, uint32_t reason)
{
    out->cmd.v_mps = (float)v;
    out->cmd.w_radps = (float)w;
    out->cmd.mode = mode;
    out->reason = reason;
}

/* out as a stop with no arcs (s may be NULL or not ready, in NULL). */
static void stop_out(const sp_state_t *s, const sp_in_t *in, sp_out_t *out, uint32_t reason)
{
    memset(out, 0, sizeof *out);
    if (in) {
        out->stamp = in->stamp;
        out->pose = in->pose;
        out->cmd.stamp = in->stamp;
    }
    set_cmd(out, NAV_STOP, 0.0, 0.0, reason);
    out->chosen = -1;
    out->rec_since_ns = -1;
    if (s && s->ready) {
        out->rec_state = s->rec_state;
        out->rec_attempts = s->rec_attempts;
    }
}

/* The recovery fields of out from the state after the step. */
static void finish_out(const sp_state_t *s, sp_out_t *out)
{
    out->rec_state = s->rec_state;
    out->rec_attempts = s->rec_attempts;
    out->rec_since_ns = s->rec_state == SP_REC_NONE ? -1 : s->rec_t0;
    out->target_bearing_rad = s->rec_state == SP_REC_NONE ? 0.0f : (float)s->rec_target;
}

/* ---- arcs and mediation ----------------------------------------------- */

static void make_step(sp_state_t *s, const sp_in_t *in, step_t *x)
{
    x->px = in->pose.pos_m[0];
    x->py = in->pose.pos_m[1];
    x->yaw = in->pose.att_rad[2];
    lrv_sincos_det(x->yaw, &x->s0, &x->c0);
    x->hl = 0.5 * s->cfg.length_m;
    x->hw = 0.5 * s->cfg.width_m;
    x->start = (box_t){ 0.0, 0.0, x->c0, x->s0, x->hl, x->hw, FOOT_HZ };
    build_sat(s->sat[0], in->near);
    build_sat(s->sat[1], in->far);
    make_view(&x->g[0], in->near, s->sat[0], x->px, x->py);
    make_view(&x->g[1], in->far, s->sat[1], x->px, x->py);
    CCD_INIT(&x->ccd);
    x->ccd.first_dir = box_first_dir;
    x->ccd.support1 = box_support;
    x->ccd.support2 = box_support;
    x->ccd.max_iterations = GJK_MAX_ITER;
}

static double stop_dist(const sp_cfg_t *c, double v)
{
    v = fabs(v);
    return v * c->latency_s + v * v / (2.0 * c->decel_mps2);
}

/* Samples that cover len metres, at most the table's. */
static int samples_for(const sp_state_t *s, double len)
{
    const double n = ceil(len / s->cfg.sample_m - ROUND_EPS);
    if (!(n < s->n_tab)) return s->n_tab;
    return n < 0.0 ? 0 : (int)n;
}

/* Cost to the goal at (ex, ey), metres; *raw the plan's cost. */
static double goal_cost(const sp_cfg_t *c, const sp_in_t *in, int use_plan, double ex, double ey, uint32_t *raw)
{
    *raw = LP_UNREACHABLE;
    if (use_plan) {
        *raw = lp_cost_at(in->plan, ex, ey);
        return *raw == LP_UNREACHABLE ? (double)c->unreachable_m : (double)*raw / c->plan_cost_per_m;
    }
    const double dx = in->goal_x_m - ex, dy = in->goal_y_m - ey;
    return sqrt(dx * dx + dy * dy);
}

static void eval_arc(const sp_state_t *s, const step_t *x, const sp_in_t *in, int a_idx, int j_stop,
                     int use_plan, sp_arc_t *a)
{
    const sp_cfg_t *c = &s->cfg;
    const int k = a_idx / c->n_curv, i = a_idx % c->n_curv;
    const double kap = c->curv_inv_m[i], len = (double)c->arc_time_s * c->speed_mps[k];
    const int jn = s->arc_j[k] > j_stop ? s->arc_j[k] : j_stop;
    const sp_pose_t *e = &s->end[a_idx];
    const double ex = x->px + x->c0 * e->u - x->s0 * e->v, ey = x->py + x->s0 * e->u + x->c0 * e->v;
    a->curv_inv_m = c->curv_inv_m[i];
    a->v_mps = c->speed_mps[k];
    a->length_m = (float)len;
    a->blocked = s->jb[i] <= jn;
    a->clear_level = a->blocked ? 0 : s->lvl[i][jn];
    a->clearance_mm = a->clear_level ? (uint16_t)(c->margin_m[a->clear_level - 1] * 1000.0 + 0.5) : 0;
    a->free_m = (float)((s->jb[i] - 1) * (double)c->sample_m);
    const double goal = goal_cost(c, in, use_plan, ex, ey, &a->plan_cost);
    a->goal_m = (float)goal;
    double score = c->w_goal * goal + c->w_clear * (double)(c->n_levels - a->clear_level)
                 + c->w_turn * fabs(kap) * len;
    if (s->have_prev) score += c->w_switch * fabs(kap - s->prev_curv);
    a->score = (float)score;
}

static void eval_all(sp_state_t *s, const step_t *x, const sp_in_t *in, double d_stop, sp_out_t *out)
{
    const sp_cfg_t *c = &s->cfg;
    const int j_stop = samples_for(s, d_stop);
    int j_max = j_stop;
    for (int k = 0; k < c->n_speeds; k++)
        if (s->arc_j[k] > j_max) j_max = s->arc_j[k];
    s->j_eval = j_max;
    (void)LRV_ASSERT(&s->tel, j_max >= 1 && j_max <= s->n_tab);
    for (int i = 0; i < c->n_curv; i++) eval_curvature(s, x, i);
    const int use_plan = plan_usable(s, in);
    out->goal_mode = use_plan ? SP_GOAL_PLAN : SP_GOAL_LINE;
    out->n_arcs = (uint32_t)(c->n_speeds * c->n_curv);
    for (int a = 0; a < c->n_speeds * c->n_curv; a++) eval_arc(s, x, in, a, j_stop, use_plan, &out->arcs[a]);
}

/* The unblocked arc of least score (ties to the lower index), -1 if none. */
static int best_arc(const sp_out_t *out)
{
    int best = -1;
    for (int a = 0; a < (int)out->n_arcs; a++)
        if (!out->arcs[a].blocked && (best < 0 || out->arcs[a].score < out->arcs[best].score)) best = a;
    return best;
}

/* ---- recovery --------------------------------------------------------- */

static double wrap_pi(double a)
{
    return a - TWO_PI * floor((a + PI) / TWO_PI);
}

/* ns from t0 to now (now >= t0 for the state's times), saturating. */
static int64_t since(int64_t now, int64_t t0)
{
    if (now < t0) return 0;
    const uint64_t d = (uint64_t)now - (uint64_t)t0;
    return d > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)d;
}

static double target_bearing(const sp_state_t *s, const step_t *x, const sp_in_t *in)
{
    if (plan_usable(s, in)) {
        int best = -1;
        uint32_t bc = LP_UNREACHABLE;
        const double r = s->cfg.dir_radius_m;
        for (int d = 0; d < SP_DIRS; d++) {
            const uint32_t c = lp_cost_at(in->plan, x->px + r * s->dir_c[d], x->py + r * s->dir_s[d]);
            if (c < bc) {
                bc = c;
                best = d;
            }
        }
        if (best >= 0) return TWO_PI * best / SP_DIRS;
    }
    return lrv_atan2_det(in->goal_y_m - x->py, in->goal_x_m - x->px);
}

/* The footprint turning in place by up to turn_check_rad on side dir is free. */
static int turn_clear(const sp_state_t *s, const step_t *x, int dir)
{
    const double amax = s->cfg.turn_check_rad;
    const int n = (int)ceil(amax / TURN_STEP_RAD - ROUND_EPS);
    for (int k = 1; k <= n; k++) {
        const double a = k * TURN_STEP_RAD < amax ? k * TURN_STEP_RAD : amax;
        double sn, c;
        lrv_sincos_det(x->yaw + dir * a, &sn, &c);
        if (box_levels(s, x, 0.0, 0.0, c, sn, 1) == 0) return 0;
    }
    return 1;
}

/* The footprint backing straight by up to dist metres is free. */
static int back_clear(const sp_state_t *s, const step_t *x, double dist)
{
    const double ds = s->cfg.sample_m;
    const int n = samples_for(s, dist);
    for (int j = 1; j <= n; j++) {
        const double b = j * ds < dist ? j * ds : dist;
        if (box_levels(s, x, -b * x->c0, -b * x->s0, x->c0, x->s0, 1) == 0) return 0;
    }
    return 1;
}

static void enter_turn(sp_state_t *s, const step_t *x, const sp_in_t *in)
{
    s->rec_state = SP_REC_TURN;
    s->rec_t0 = in->stamp.t_ns;
    s->rec_turned = 0.0;
    s->rec_last_yaw = x->yaw;
    s->rec_target = target_bearing(s, x, in);
    s->rec_dir = wrap_pi(s->rec_target - x->yaw) >= 0.0 ? 1 : -1;
}

static void enter_back(sp_state_t *s, const step_t *x, const sp_in_t *in)
{
    s->rec_state = back_clear(s, x, s->cfg.back_dist_m) ? SP_REC_BACK : SP_REC_STUCK;
    s->rec_t0 = in->stamp.t_ns;
    s->rec_x0 = x->px;
    s->rec_y0 = x->py;
}

/* Each returns 1 when it set out's command, 0 when it changed the state. */
static int turn_step(sp_state_t *s, const step_t *x, const sp_in_t *in, sp_out_t *out, int best)
{
    if (best >= 0) {
        s->rec_state = SP_REC_NONE;
        return 0;
    }
    s->rec_turned += wrap_pi(x->yaw - s->rec_last_yaw);
    s->rec_last_yaw = x->yaw;
    if (fabs(s->rec_turned) >= s->cfg.turn_max_rad || since(in->stamp.t_ns, s->rec_t0) > s->cfg.turn_timeout_ns) {
        enter_back(s, x, in);
        return 0;
    }
    if (!turn_clear(s, x, s->rec_dir)) {
        if (!turn_clear(s, x, -s->rec_dir)) {
            enter_back(s, x, in);
            return 0;
        }
        s->rec_dir = -s->rec_dir;
    }
    set_cmd(out, NAV_RECOVER, 0.0, s->rec_dir * (double)s->cfg.turn_rate_radps, SP_REASON_RECOVER);
    out->rec_progress = (float)fabs(s->rec_turned);
    return 1;
}

static int back_step(sp_state_t *s, const step_t *x, const sp_in_t *in, sp_out_t *out, int best)
{
    const double dx = x->px - s->rec_x0, dy = x->py - s->rec_y0;
    const double backed = sqrt(dx * dx + dy * dy), left = s->cfg.back_dist_m - backed;
    if (left > 0.0 && since(in->stamp.t_ns, s->rec_t0) <= s->cfg.back_timeout_ns && back_clear(s, x, left)) {
        set_cmd(out, NAV_RECOVER, -(double)s->cfg.back_speed_mps, 0.0, SP_REASON_RECOVER);
        out->rec_progress = (float)backed;
        return 1;
    }
    s->rec_attempts++;
    if (best >= 0) {
        s->rec_state = SP_REC_NONE;
    } else if (s->rec_attempts >= (uint32_t)s->cfg.max_attempts) {
        s->rec_state = SP_REC_STUCK;
        s->rec_t0 = in->stamp.t_ns;
    } else {
        enter_turn(s, x, in);
    }
    return 0;
}

static int stuck_step(sp_state_t *s, const step_t *x, const sp_in_t *in, sp_out_t *out, int best)
{
    if (best >= 0) {
        s->rec_state = SP_REC_NONE;
        return 0;
    }
    if (since(in->stamp.t_ns, s->rec_t0) > s->cfg.stuck_retry_ns) {
        s->rec_attempts = 0;
        enter_turn(s, x, in);
        return 0;
    }
    set_cmd(out, NAV_STOP, 0.0, 0.0, SP_REASON_STUCK);
    return 1;
}

static void drive(sp_state_t *s, sp_out_t *out, int best)
{
    const sp_arc_t *a = &out->arcs[best];
    set_cmd(out, NAV_DRIVE, a->v_mps, (double)a->curv_inv_m * a->v_mps, SP_REASON_DRIVE);
    out->chosen = best;
    s->have_prev = 1;
    s->prev_curv = a->curv_inv_m;
    s->rec_attempts = 0;
    s->rec_state = SP_REC_NONE;
}

/* The chosen arc or the recovery's command.  Every pass either sets the
 * command or moves the machine; a handful of passes always ends it. */
static void decide(sp_state_t *s, const step_t *x, const sp_in_t *in, sp_out_t *out)
{
    const int best = best_arc(out);
    int done = 0;
    for (int pass = 0; pass < 8 && !done; pass++) {
        switch (s->rec_state) {
        case SP_REC_NONE:
            if (best >= 0) {
                drive(s, out, best);
                done = 1;
            } else {
                enter_turn(s, x, in);
            }
            break;
        case SP_REC_TURN: done = turn_step(s, x, in, out, best); break;
        case SP_REC_BACK: done = back_step(s, x, in, out, best); break;
        default: done = stuck_step(s, x, in, out, best); break;
        }
    }
    if (!LRV_ASSERT(&s->tel, done)) {
        s->rec_state = SP_REC_STUCK;
        set_cmd(out, NAV_STOP, 0.0, 0.0, SP_REASON_STUCK);
    }
    if (s->rec_state != SP_REC_NONE) s->have_prev = 0;
}

/* ---- the step --------------------------------------------------------- */

static void plan_cycle(sp_state_t *s, const sp_in_t *in, sp_out_t *out)
{
    const uint32_t stale = stale_reason(s, in);
    if (stale) {
        reset_recovery(s);
        s->have_prev = 0;
        stop_out(s, in, out, stale);
        return;
    }
    step_t x;
    make_step(s, in, &x);
    stop_out(s, in, out, SP_REASON_DRIVE);
    const double gx = in->goal_x_m - x.px, gy = in->goal_y_m - x.py, gd = sqrt(gx * gx + gy * gy);
    const double d_stop = stop_dist(&s->cfg, in->v_mps);
    out->goal_dist_m = (float)gd;
    out->stop_dist_m = (float)d_stop;
    eval_all(s, &x, in, d_stop, out);
    if (gd <= s->cfg.goal_stop_m) {
        reset_recovery(s);
        s->have_prev = 0;
        set_cmd(out, NAV_STOP, 0.0, 0.0, SP_REASON_GOAL);
    } else {
        decide(s, &x, in, out);
    }
    finish_out(s, out);
}

lrv_status_t sp_step(sp_state_t *s, const sp_in_t *in, sp_out_t *out)
{
    const lrv_status_t st = check_input(s, in, out);
    if (st != LRV_OK) {
        if (out) stop_out(s, in, out, SP_REASON_BAD_INPUT);
        return st;
    }
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    s->last_t_ns = in->stamp.t_ns;
    plan_cycle(s, in, out);
    (void)LRV_ASSERT(&s->tel, out->chosen < 0 || !out->arcs[out->chosen].blocked);
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return LRV_OK;
}
