/* srmap.c - the short-range maps; see srmap.h. */
#include "srmap.h"

#include <math.h>
#include <string.h>

#include "lrv_assert.h"
#include "lrv_fixed.h"
#include "lrv_math.h"

static void grid_cfg_default(sm_grid_cfg_t *g, uint32_t sources, uint32_t marking)
{
    g->e_max = 96;
    g->hit = 48;
    g->miss = 16;
    g->obstacle_at = 32;
    g->free_at = 16;
    g->sources = sources;
    g->marking = marking;
    g->decay_ns = INT64_C(150000000);
}

void sm_cfg_default(sm_cfg_t *cfg)
{
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    grid_cfg_default(&cfg->near, SM_SRC_FAST, SM_SRC_FAST);
    grid_cfg_default(&cfg->far, SM_SRC_FAST | SM_SRC_SLOW, SM_SRC_SLOW);
    cfg->fast_min_obstacle_points = 2;
    cfg->slow_min_obstacle_points = 1;
    cfg->footprint_length_m = 1.0f;
    cfg->footprint_width_m = 0.7f;
    cfg->fast_max_age_ns = INT64_C(500000000);
    cfg->slow_max_age_ns = INT64_C(1500000000);
    cfg->period_ns = SM_PERIOD_NS;
}

/* The first bad field of a grid's cfg (its name after the grid's prefix). */
static const char *grid_cfg_check(const sm_grid_cfg_t *g, int far)
{
    if (g->e_max < 1 || g->e_max > 32767) return far ? "far.e_max" : "near.e_max";
    if (g->hit < 1 || g->hit > g->e_max) return far ? "far.hit" : "near.hit";
    if (g->miss < 1 || g->miss > g->e_max) return far ? "far.miss" : "near.miss";
    if (g->obstacle_at < 1 || g->obstacle_at > g->e_max) return far ? "far.obstacle_at" : "near.obstacle_at";
    if (g->free_at < 1 || g->free_at > g->e_max) return far ? "far.free_at" : "near.free_at";
    if (g->sources > (SM_SRC_FAST | SM_SRC_SLOW)) return far ? "far.sources" : "near.sources";
    if ((g->marking & ~g->sources) != 0) return far ? "far.marking" : "near.marking";
    if (g->decay_ns < INT64_C(1000000) || g->decay_ns > SM_MAX_DECAY_NS) return far ? "far.decay_ns" : "near.decay_ns";
    return NULL;
}

const char *sm_cfg_check(const sm_cfg_t *c)
{
    if (!c) return "cfg";
    const char *why = grid_cfg_check(&c->near, 0);
    if (!why) why = grid_cfg_check(&c->far, 1);
    if (why) return why;
    if (c->fast_min_obstacle_points < 1 || c->fast_min_obstacle_points > 1000) return "fast_min_obstacle_points";
    if (c->slow_min_obstacle_points < 1 || c->slow_min_obstacle_points > 1000) return "slow_min_obstacle_points";
    if (c->free_max_obstacle_points < 0 || c->free_max_obstacle_points > 1000) return "free_max_obstacle_points";
    if (!(c->footprint_length_m >= 0.0f && c->footprint_length_m <= 5.0f)) return "footprint_length_m";
    if (!(c->footprint_width_m >= 0.0f && c->footprint_width_m <= 5.0f)) return "footprint_width_m";
    if (c->fast_max_age_ns < 0 || c->fast_max_age_ns > SM_MAX_AGE_NS) return "fast_max_age_ns";
    if (c->slow_max_age_ns < 0 || c->slow_max_age_ns > SM_MAX_AGE_NS) return "slow_max_age_ns";
    if (c->period_ns < 0) return "period_ns";
    return NULL;
}

/* The robot's world cell (ci, cj) and the grid's south-west corner. */
static void grid_centre(sm_grid_t *g, int64_t ci, int64_t cj)
{
    g->ci = ci;
    g->cj = cj;
    g->x0_mm = (ci - g->n / 2) * g->cell_mm;
    g->y0_mm = (cj - g->n / 2) * g->cell_mm;
}

static void grid_reset(sm_grid_t *g, int32_t n, int32_t cell_mm)
{
    g->n = n;
    g->cell_mm = cell_mm;
    grid_centre(g, 0, 0);
    memset(g->e, 0, sizeof g->e);
    memset(g->n_obst, 0, sizeof g->n_obst);
    memset(g->n_gnd, 0, sizeof g->n_gnd);
}

lrv_status_t sm_init(sm_state_t *s, const sm_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (sm_cfg_check(cfg)) return LRV_ERR_RANGE;
    s->cfg = *cfg;
    s->started = 0;
    s->t_first_ns = s->last_t_ns = 0;
    for (int k = 0; k < SM_SLOTS; k++) {
        s->last_msg_ns[k] = INT64_MIN;
        s->have_msg[k] = 0;
    }
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    grid_reset(&s->near, NAV_NEAR_N, NAV_NEAR_CELL_MM);
    grid_reset(&s->far, NAV_FAR_N, NAV_FAR_CELL_MM);
    s->ready = 1;
    return LRV_OK;
}

/* ---- geometry ------------------------------------------------------------ */

static int64_t floor_div_s64(int64_t a, int64_t c)
{
    const int64_t q = a / c;
    return (a % c != 0 && a < 0) ? q - 1 : q;
}

/* 1 when the pose can centre a map or place points: valid, finite, within
 * SM_MAX_POS_M and SM_MAX_ANGLE_RAD. */
static int pose_ok(const lrv_vehicle_pose_t *p)
{
    if (p->valid != 1) return 0;
    for (int k = 0; k < 3; k++) {
        if (!(fabs(p->pos_m[k]) <= SM_MAX_POS_M)) return 0;
        if (!(fabsf(p->att_rad[k]) <= (float)SM_MAX_ANGLE_RAD)) return 0;
    }
    return 1;
}

/* A position in whole mm, rounded to nearest (|v| <= SM_MAX_POS_M: exact). */
static int64_t mm_of_m(double v)
{
    return (int64_t)floor(v * 1000.0 + 0.5);
}

static int64_t q30_of(double v)
{
    return (int64_t)floor(v * 1073741824.0 + 0.5);
}

/* A message's placement: its origin in world mm and the first two rows of
 * its body -> world rotation in Q30. */
typedef struct {
    int64_t ox, oy;
    int64_t r[2][3];
} placement_t;

static void placement_of(const lrv_vehicle_pose_t *p, placement_t *pl)
{
    double sr, cr, sp, cp, sy, cy;
    lrv_sincos_det(p->att_rad[0], &sr, &cr);
    lrv_sincos_det(p->att_rad[1], &sp, &cp);
    lrv_sincos_det(p->att_rad[2], &sy, &cy);
    pl->ox = mm_of_m(p->pos_m[0]);
    pl->oy = mm_of_m(p->pos_m[1]);
    pl->r[0][0] = q30_of(cy * cp);
    pl->r[0][1] = q30_of(cy * sp * sr - sy * cr);
    pl->r[0][2] = q30_of(cy * sp * cr + sy * sr);
    pl->r[1][0] = q30_of(sy * cp);
    pl->r[1][1] = q30_of(sy * sp * sr + cy * cr);
    pl->r[1][2] = q30_of(sy * sp * cr - cy * sr);
}

/* ---- evidence ------------------------------------------------------------ */

/* Every cell toward 0 by k units. */
static void grid_decay(sm_grid_t *g, int64_t k)
{
    if (k <= 0) return;
    const int32_t d = k > 32767 ? 32767 : (int32_t)k;
    const int32_t nn = g->n * g->n;
    for (int32_t c = 0; c < nn; c++) {
        const int32_t e = g->e[c];
        g->e[c] = (int16_t)(e > d ? e - d : e < -d ? e + d : 0);
    }
}

/* Moves the evidence so that the robot's world cell is (ci, cj): cells that
 * leave the square are lost, cells that enter it are 0. */
static void grid_scroll(sm_grid_t *g, int64_t ci, int64_t cj)
{
    const int32_t n = g->n;
    const int64_t dx = ci - g->ci, dy = cj - g->cj;
    grid_centre(g, ci, cj);
    if (dx == 0 && dy == 0) return;
    if (dx >= n || dx <= -n || dy >= n || dy <= -n) {
        memset(g->e, 0, (size_t)n * n * sizeof g->e[0]);
        return;
    }
    const int32_t sx = (int32_t)dx, sy = (int32_t)dy;
    const size_t row = (size_t)n * sizeof g->e[0];
    if (sy > 0) {   /* new row j = old row j + sy */
        memmove(g->e, &g->e[sy * n], (size_t)(n - sy) * row);
        memset(&g->e[(n - sy) * n], 0, (size_t)sy * row);
    } else if (sy < 0) {
        memmove(&g->e[-sy * n], g->e, (size_t)(n + sy) * row);
        memset(g->e, 0, (size_t)(-sy) * row);
    }
    if (sx == 0) return;
    for (int32_t j = 0; j < n; j++) {   /* new column i = old column i + sx */
        int16_t *r = &g->e[j * n];
        if (sx > 0) {
            memmove(r, &r[sx], (size_t)(n - sx) * sizeof r[0]);
            memset(&r[n - sx], 0, (size_t)sx * sizeof r[0]);
        } else {
            memmove(&r[-sx], r, (size_t)(n + sx) * sizeof r[0]);
            memset(r, 0, (size_t)(-sx) * sizeof r[0]);
        }
    }
}

/* One message's counts into observations, and the counts cleared. */
static void grid_observe(sm_grid_t *g, const sm_grid_cfg_t *gc, uint32_t src, int32_t min_obst, int32_t free_max)
{
    const int32_t nn = g->n * g->n;
    const int marks = (gc->marking & src) != 0;
    for (int32_t c = 0; c < nn; c++) {
        const int32_t e = g->e[c];
        if (g->n_obst[c] >= min_obst) {
            if (marks) g->e[c] = (int16_t)(e + gc->hit > gc->e_max ? gc->e_max : e + gc->hit);
        } else if (g->n_gnd[c] > 0 && g->n_obst[c] <= free_max)
            g->e[c] = (int16_t)(e - gc->miss < -gc->e_max ? -gc->e_max : e - gc->miss);
    }
    memset(g->n_obst, 0, (size_t)nn * sizeof g->n_obst[0]);
    memset(g->n_gnd, 0, (size_t)nn * sizeof g->n_gnd[0]);
}

/* Counts the point at world (wx, wy) mm into its cell; 1 if inside.  The
 * offsets from the grid's corner are tested against its side first, so the
 * division is of non-negative int32 values (the same as floor). */
static int grid_count(sm_grid_t *g, int64_t wx, int64_t wy, int obstacle)
{
    const int64_t dx = wx - g->x0_mm, dy = wy - g->y0_mm, side = (int64_t)g->n * g->cell_mm;
    if (dx < 0 || dy < 0 || dx >= side || dy >= side) return 0;
    const int32_t i = (int32_t)dx / g->cell_mm, j = (int32_t)dy / g->cell_mm;
    uint16_t *cnt = obstacle ? &g->n_obst[j * g->n + i] : &g->n_gnd[j * g->n + i];
    if (*cnt < UINT16_MAX) (*cnt)++;
    return 1;
}

/* ---- messages ------------------------------------------------------------ */

typedef struct {
    int slot;                   /* 0, 1 fast; 2, 3 slow */
    int64_t t_ns;
    const lrv_vehicle_pose_t *pose;
    const nav_point_t *pts;
    int32_t n;
} msg_t;

/* The slot's message and its status (SM_MSG_USED when it is to be
 * integrated). */
static int msg_check(const sm_state_t *s, const sm_in_t *in, int slot, msg_t *m)
{
    const int fast = slot < SM_EYES;
    const fl_out_t *f = fast ? in->fast[slot] : NULL;
    const sl_out_t *l = fast ? NULL : in->slow[slot - SM_EYES];
    if (!f && !l) return SM_MSG_NONE;
    m->slot = slot;
    m->t_ns = f ? f->stamp.t_ns : l->stamp.t_ns;
    m->pose = f ? &f->pose : &l->pose;
    m->pts = f ? f->pts : l->stereo;
    m->n = f ? f->n_points : l->n_stereo;
    if (s->have_msg[slot] && m->t_ns <= s->last_msg_ns[slot]) return SM_MSG_REPEAT;
    if (m->t_ns > in->stamp.t_ns) return SM_MSG_FUTURE;
    const uint64_t age = (uint64_t)in->stamp.t_ns - (uint64_t)m->t_ns;
    if (age > (uint64_t)(fast ? s->cfg.fast_max_age_ns : s->cfg.slow_max_age_ns)) return SM_MSG_STALE;
    if (!pose_ok(m->pose)) return SM_MSG_BAD_POSE;
    if (m->n < 0 || m->n > (fast ? FL_MAX_POINTS : SL_MAX_STEREO)) return SM_MSG_BAD_SIZE;
    return SM_MSG_USED;
}

/* Integrates one checked message into the grids its source feeds. */
static void msg_integrate(sm_state_t *s, const msg_t *m, sm_out_t *out)
{
    const uint32_t src = m->slot < SM_EYES ? SM_SRC_FAST : SM_SRC_SLOW;
    const int to_near = (s->cfg.near.sources & src) != 0, to_far = (s->cfg.far.sources & src) != 0;
    if (!to_near && !to_far) return;
    placement_t pl;
    placement_of(m->pose, &pl);
    for (int32_t k = 0; k < m->n; k++) {
        const nav_point_t *p = &m->pts[k];
        if (p->kind != NAV_PT_GROUND && p->kind != NAV_PT_OBSTACLE) {
            out->n_ignored++;
            continue;
        }
        const int64_t x = p->x_mm, y = p->y_mm, h = p->h_mm;
        const int64_t wx = pl.ox + lrv_rshift_round_s64(pl.r[0][0] * x + pl.r[0][1] * y + pl.r[0][2] * h, 30);
        const int64_t wy = pl.oy + lrv_rshift_round_s64(pl.r[1][0] * x + pl.r[1][1] * y + pl.r[1][2] * h, 30);
        const int obst = p->kind == NAV_PT_OBSTACLE;
        if (to_near) out->n_near += grid_count(&s->near, wx, wy, obst);
        if (to_far) out->n_far += grid_count(&s->far, wx, wy, obst);
    }
    const int32_t min_obst = src == SM_SRC_FAST ? s->cfg.fast_min_obstacle_points : s->cfg.slow_min_obstacle_points;
    if (to_near) grid_observe(&s->near, &s->cfg.near, src, min_obst, s->cfg.free_max_obstacle_points);
    if (to_far) grid_observe(&s->far, &s->cfg.far, src, min_obst, s->cfg.free_max_obstacle_points);
}

/* Checks every slot and integrates the usable messages in capture order. */
static void integrate_all(sm_state_t *s, const sm_in_t *in, sm_out_t *out)
{
    msg_t m[SM_SLOTS];
    int n = 0;
    for (int slot = 0; slot < SM_SLOTS; slot++) {
        msg_t cur;
        const int st = msg_check(s, in, slot, &cur);
        out->msg_status[slot] = (uint8_t)st;
        if (st != SM_MSG_USED) continue;
        int k = n++;   /* insertion by capture time; equal times keep slot order */
        for (; k > 0 && m[k - 1].t_ns > cur.t_ns; k--) m[k] = m[k - 1];
        m[k] = cur;
    }
    for (int k = 0; k < n; k++) {
        msg_integrate(s, &m[k], out);
        s->last_msg_ns[m[k].slot] = m[k].t_ns;
        s->have_msg[m[k].slot] = 1;
    }
    out->n_used = n;
}

/* ---- the step ------------------------------------------------------------ */

/* Decay ticks between the previous step and t (ticks from t_first). */
static int64_t decay_ticks(const sm_state_t *s, int64_t t, int64_t decay_ns)
{
    const uint64_t a = (uint64_t)t - (uint64_t)s->t_first_ns, b = (uint64_t)s->last_t_ns - (uint64_t)s->t_first_ns;
    const uint64_t k = a / (uint64_t)decay_ns - b / (uint64_t)decay_ns;
    return k > (uint64_t)INT32_MAX ? INT32_MAX : (int64_t)k;
}

static void grid_out(const sm_grid_t *g, const sm_grid_cfg_t *gc, nav_grid_t *o)
{
    o->x0_mm = g->x0_mm;
    o->y0_mm = g->y0_mm;
    o->cell_mm = g->cell_mm;
    o->n = g->n;
    memset(o->state, NAV_CELL_UNKNOWN, sizeof o->state);
    for (int32_t j = 0; j < g->n; j++)
        for (int32_t i = 0; i < g->n; i++) {
            const int32_t e = g->e[j * g->n + i];
            o->state[j * NAV_GRID_MAX_N + i] = (uint8_t)(e >= gc->obstacle_at ? NAV_CELL_OBSTACLE
                                                         : e <= -gc->free_at ? NAV_CELL_FREE
                                                                             : NAV_CELL_UNKNOWN);
        }
}

/* Footprint clearing: every cell of g whose centre lies under the body
 * (half-length hl, half-width hw, metres) at the pose is made free (its
 * evidence at most -free_at).  The cells tested are those of the body's
 * bounding square, at most (2 * 2.5 m / cell + 2)^2. */
static void grid_clear_footprint(sm_grid_t *g, const sm_grid_cfg_t *gc, const lrv_vehicle_pose_t *p, double hl,
                                 double hw)
{
    if (!(hl > 0.0 && hw > 0.0)) return;
    double sy, cy;
    lrv_sincos_det(p->att_rad[2], &sy, &cy);
    const double r = sqrt(hl * hl + hw * hw), c = 1e-3 * (double)g->cell_mm;
    const double px = p->pos_m[0], py = p->pos_m[1];
    const int64_t i0 = floor_div_s64(mm_of_m(px - r), g->cell_mm) - g->x0_mm / g->cell_mm;
    const int64_t j0 = floor_div_s64(mm_of_m(py - r), g->cell_mm) - g->y0_mm / g->cell_mm;
    const int64_t span = (int64_t)(2.0 * r / c) + 2;
    for (int64_t j = j0 < 0 ? 0 : j0; j <= j0 + span && j < g->n; j++)
        for (int64_t i = i0 < 0 ? 0 : i0; i <= i0 + span && i < g->n; i++) {
            const double dx = 1e-3 * (double)(g->x0_mm + i * g->cell_mm) + 0.5 * c - px;
            const double dy = 1e-3 * (double)(g->y0_mm + j * g->cell_mm) + 0.5 * c - py;
            const double fx = dx * cy + dy * sy, fy = dy * cy - dx * sy;
            if (fx < -hl || fx > hl || fy < -hw || fy > hw) continue;
            int16_t *e = &g->e[j * g->n + i];
            if (*e > -gc->free_at) *e = (int16_t)-gc->free_at;
        }
}

/* Decay and scrolling to the step's time and pose. */
static void advance(sm_state_t *s, const sm_in_t *in)
{
    const int64_t x = mm_of_m(in->pose.pos_m[0]), y = mm_of_m(in->pose.pos_m[1]);
    sm_grid_t *g[2] = { &s->near, &s->far };
    const sm_grid_cfg_t *gc[2] = { &s->cfg.near, &s->cfg.far };
    for (int k = 0; k < 2; k++) {
        const int64_t ci = floor_div_s64(x, g[k]->cell_mm), cj = floor_div_s64(y, g[k]->cell_mm);
        if (!s->started) {
            grid_centre(g[k], ci, cj);
            continue;
        }
        grid_decay(g[k], decay_ticks(s, in->stamp.t_ns, gc[k]->decay_ns));
        grid_scroll(g[k], ci, cj);
    }
    if (!s->started) s->t_first_ns = in->stamp.t_ns;
    s->started = 1;
    s->last_t_ns = in->stamp.t_ns;
}

lrv_status_t sm_step(sm_state_t *s, const sm_in_t *in, sm_out_t *out)
{
    if (!s || !in || !out) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if ((s->started && in->stamp.t_ns <= s->last_t_ns) || !pose_ok(&in->pose)) return LRV_ERR_RANGE;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    memset(out, 0, offsetof(sm_out_t, near));
    out->stamp = in->stamp;
    out->pose = in->pose;
    advance(s, in);
    integrate_all(s, in, out);
    const double hl = 0.5 * (double)s->cfg.footprint_length_m, hw = 0.5 * (double)s->cfg.footprint_width_m;
    grid_clear_footprint(&s->near, &s->cfg.near, &in->pose, hl, hw);
    grid_clear_footprint(&s->far, &s->cfg.far, &in->pose, hl, hw);
    grid_out(&s->near, &s->cfg.near, &out->near);
    grid_out(&s->far, &s->cfg.far, &out->far);
    (void)LRV_ASSERT(&s->tel, out->n_used >= 0 && out->n_used <= SM_SLOTS);
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return LRV_OK;
}

lrv_status_t sm_evidence_copy(const sm_state_t *s, int grid, int16_t *dst, size_t cap)
{
    if (!s || !dst) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (grid != SM_GRID_NEAR && grid != SM_GRID_FAR) return LRV_ERR_RANGE;
    const sm_grid_t *g = grid == SM_GRID_NEAR ? &s->near : &s->far;
    const size_t nn = (size_t)g->n * (size_t)g->n;
    if (cap < nn) return LRV_ERR_SIZE;
    memcpy(dst, g->e, nn * sizeof dst[0]);
    return LRV_OK;
}

lrv_status_t sm_telemetry(const sm_state_t *s, lrv_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    *out = s->tel;
    return LRV_OK;
}
