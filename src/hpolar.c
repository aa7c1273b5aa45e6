/* hpolar.c - the h-polar map; see hpolar.h. */
#include "hpolar.h"

#include <math.h>
#include <string.h>

#include "k_hpolar_shift_s32.h"
#include "lrv_assert.h"
#include "lrv_math.h"
#include "pyramid.h"

static const k_dims_t hp_dims = { HP_SECTORS, HP_ROWS };

/* fusion flags of an h-polar cell: the states of the grid cells covering it */
enum { HP_F_UNKNOWN = 1, HP_F_FREE = 2, HP_F_OBST = 4, HP_F_CENTRE_IN = 8 };
/* verdicts, ordered: lethal wins over free, free over none */
enum { HP_V_NONE = 0, HP_V_FREE = 1, HP_V_LETHAL = 2 };

void hp_cfg_default(hp_cfg_t *cfg)
{
    static const float w[LRV_CLASSES] = { -1.0f, -1.0f, 1.0f, 1.0f, 1.0f };
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    cfg->gamma = 2.0f;
    memcpy(cfg->w, w, sizeof w);
    cfg->c = 2.0f;
    cfg->cost_min = 20;
    cfg->cost_unexplored = 50;
    cfg->cost_lethal = 255;
    cfg->decay = 0.98f;
    cfg->min_sum = 1.0f / 256.0f;
    cfg->dist_decay_m = 60.0f;
    cfg->lr_max_age_ns = INT64_C(2000000000);
    cfg->period_ns = HP_PERIOD_NS;
}

const char *hp_cfg_check(const hp_cfg_t *c)
{
    if (!c) return "cfg";
    if (!(c->gamma >= 0.0f && c->gamma <= 64.0f)) return "gamma";
    for (int k = 0; k < LRV_CLASSES; k++)
        if (!(c->w[k] >= -16.0f && c->w[k] <= 16.0f)) return "w";
    if (!(c->c >= 0.0f && c->c <= 16384.0f)) return "c";
    if (c->cost_min < 1) return "cost_min";
    if (c->cost_unexplored < c->cost_min) return "cost_unexplored";
    if (c->cost_lethal <= c->cost_unexplored) return "cost_lethal";
    if (!(c->decay >= 0.0f && c->decay <= 1.0f)) return "decay";
    if (!(c->min_sum >= 0.0f && c->min_sum <= 1.0f)) return "min_sum";
    if (!(c->dist_decay_m >= 1.0f && c->dist_decay_m <= 1e6f)) return "dist_decay_m";
    if (c->lr_max_age_ns < 1 || c->lr_max_age_ns > INT64_C(3600000000000)) return "lr_max_age_ns";
    if (c->period_ns < 0) return "period_ns";
    return NULL;
}

/* the row and sector tables, the distance decay per row */
static void build_tables(hp_state_t *s)
{
    for (int i = 0; i < HP_ROWS; i++) {
        double r = 0.0;
        (void)hp_cell_centre(i, 0, &r, NULL);
        s->row_centre_m[i] = r;
        s->dd_q16[i] = lrv_round_f64_s32(lrv_exp_det(-r / (double)s->cfg.dist_decay_m) * 65536.0);
    }
    for (int k = 0; k < HP_SECTORS; k++) {
        double b = 0.0;
        (void)hp_cell_centre(0, k, NULL, &b);
        lrv_sincos_det(b, &s->sec_sin[k], &s->sec_cos[k]);
    }
}

lrv_status_t hp_init(hp_state_t *s, const hp_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (hp_cfg_check(cfg)) return LRV_ERR_RANGE;
    double w[LRV_CLASSES];
    for (int k = 0; k < LRV_CLASSES; k++) w[k] = cfg->w[k];
    lrv_status_t st = k_hpolar_cost_params_init(&s->cost_p, cfg->gamma, w, cfg->c, cfg->cost_min,
                                                cfg->cost_unexplored, cfg->cost_lethal);
    if (st != LRV_OK) return st;
    s->cfg = *cfg;
    s->decay_p.decay_q16 = lrv_round_f64_s32((double)cfg->decay * 65536.0);
    s->decay_p.min_sum_q16 = lrv_round_f64_s32((double)cfg->min_sum * 65536.0);
    build_tables(s);
    memset(s->cells, 0, sizeof s->cells);
    memset(s->dest, 0, sizeof s->dest);
    s->cur = 0;
    s->have_centre = 0;
    s->centre_mm[0] = s->centre_mm[1] = 0;
    s->last_t_ns = INT64_MIN;
    for (int i = 0; i < HP_MAX_LR; i++) s->lr_last_t_ns[i] = INT64_MIN;
    s->n_pts = 0;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    s->ready = 1;
    return LRV_OK;
}

/* ---- geometry ------------------------------------------------------------ */

static int pose_ok(const lrv_vehicle_pose_t *p)
{
    if (p->valid != 1) return 0;
    for (int k = 0; k < 3; k++) {
        if (!(p->pos_m[k] >= -HP_MAX_POS_M && p->pos_m[k] <= HP_MAX_POS_M)) return 0;
        if (!(p->att_rad[k] > -(float)LRV_MATH_ANGLE_MAX && p->att_rad[k] < (float)LRV_MATH_ANGLE_MAX)) return 0;
    }
    return 1;
}

/* x rounded to whole units, ties away from zero; |x| <= 1e12 (exact cast) */
static int64_t round_s64(double x)
{
    return (int64_t)(x < 0.0 ? x - 0.5 : x + 0.5);
}

/* The map cell of a point given in mm from the map's centre (world axes). */
static int32_t cell_of_rel_mm(double x_mm, double y_mm)
{
    return hp_cell_of_world(0.0, 0.0, x_mm / 1000.0, y_mm / 1000.0);
}

static int rel_in_map(double x_mm, double y_mm)
{
    return x_mm >= -K_HPOLAR_MAX_REL_MM && x_mm <= K_HPOLAR_MAX_REL_MM && y_mm >= -K_HPOLAR_MAX_REL_MM &&
           y_mm <= K_HPOLAR_MAX_REL_MM;
}

/* The first two rows of R = Rz(yaw) Ry(pitch) Rx(roll) (lrv_msg.h). */
static void rot_rows(const lrv_vehicle_pose_t *p, double r[6])
{
    double sr, cr, sp, cp, sy, cy;
    lrv_sincos_det(p->att_rad[0], &sr, &cr);
    lrv_sincos_det(p->att_rad[1], &sp, &cp);
    lrv_sincos_det(p->att_rad[2], &sy, &cy);
    r[0] = cy * cp;
    r[1] = cy * sp * sr - sy * cr;
    r[2] = cy * sp * cr + sy * sr;
    r[3] = sy * cp;
    r[4] = sy * sp * sr + cy * cr;
    r[5] = sy * sp * cr - cy * sr;
}

/* ---- 1. re-centring -------------------------------------------------------- */

/* dest[] for a translation t (|t| <= 2 K_HPOLAR_MAX_REL_MM on each axis) */
static void plan_moves(hp_state_t *s, const k_hpolar_cell_t *src, int64_t tx, int64_t ty, hp_out_t *out)
{
    int32_t moved = 0, dropped = 0;
    for (int32_t i = 0; i < HP_CELLS; i++) {
        s->dest[i] = -1;
        if (k_hpolar_sum(&src[i]) == 0) continue;
        const double x = (double)((int64_t)src[i].x_mm - tx), y = (double)((int64_t)src[i].y_mm - ty);
        const int32_t d = rel_in_map(x, y) ? cell_of_rel_mm(x, y) : -1;
        s->dest[i] = d;
        if (d < 0) dropped++;
        else if (d != i) moved++;
    }
    out->n_cells_moved = moved;
    out->n_cells_dropped = dropped;
}

static lrv_status_t recentre(hp_state_t *s, const int64_t c[2], hp_out_t *out)
{
    if (!s->have_centre) {
        s->centre_mm[0] = c[0];
        s->centre_mm[1] = c[1];
        s->have_centre = 1;
        return LRV_OK;
    }
    const int64_t tx = c[0] - s->centre_mm[0], ty = c[1] - s->centre_mm[1];
    const int64_t lim = 2 * (int64_t)K_HPOLAR_MAX_REL_MM;
    k_hpolar_cell_t *src = s->cells[s->cur];
    s->centre_mm[0] = c[0];
    s->centre_mm[1] = c[1];
    if (tx == 0 && ty == 0) return LRV_OK;
    if (tx < -lim || tx > lim || ty < -lim || ty > lim) {   /* every centroid would leave the map */
        for (int32_t i = 0; i < HP_CELLS; i++) out->n_cells_dropped += k_hpolar_sum(&src[i]) > 0;
        memset(src, 0, sizeof s->cells[0]);
        return LRV_OK;
    }
    plan_moves(s, src, tx, ty, out);
    const k_hpolar_shift_params_t p = { (int32_t)tx, (int32_t)ty };
    const lrv_status_t st = k_hpolar_shift_s32(&p, hp_dims, src, s->dest, s->cells[1 - s->cur]);
    if (st == LRV_OK) s->cur = 1 - s->cur;
    return st;
}

/* ---- 3. long-range evidence ---------------------------------------------- */

static uint8_t lr_verdict(const hp_state_t *s, const hp_in_t *in, int i)
{
    const sl_out_t *m = in->lr[i];
    if (!m) return HP_LR_NONE;
    if (!in->long_range) return HP_LR_OFF;
    if (m->n_points < 0 || m->n_points > SL_MAX_POINTS || !pose_ok(&m->pose)) return HP_LR_BAD;
    if (m->stamp.t_ns > in->stamp.t_ns) return HP_LR_FUTURE;
    if ((uint64_t)in->stamp.t_ns - (uint64_t)m->stamp.t_ns > (uint64_t)s->cfg.lr_max_age_ns) return HP_LR_STALE;
    if (m->stamp.t_ns <= s->lr_last_t_ns[i]) return HP_LR_REPEAT;
    return HP_LR_ADDED;
}

static int point_usable(const sl_point_t *p)
{
    const int no_ground = p->used_ground ? (p->pyr_flags & PYR_WIN_NO_GROUND) : (p->pyr_flags & PYR_WIN_CENTRE_NO_GROUND);
    return !(p->pyr_flags & PYR_WIN_OFF_IMAGE) && !no_ground;
}

/* One window's point into q: position, cell, weight; -1 to skip it.  o: the
 * message's position in mm from the map's centre. */
static int place_one(const hp_state_t *s, const double r[6], const double o[2], uint16_t conf,
                     const sl_point_t *p, k_hpolar_point_t *q)
{
    const double x = p->xyz[0], y = p->xyz[1], z = p->xyz[2];
    if (!(isfinite(x) && isfinite(y) && isfinite(z))) return -1;
    const double wx = o[0] + 1000.0 * (r[0] * x + r[1] * y + r[2] * z);
    const double wy = o[1] + 1000.0 * (r[3] * x + r[4] * y + r[5] * z);
    if (!rel_in_map(wx, wy)) return -1;
    q->x_mm = lrv_round_f64_s32(wx);
    q->y_mm = lrv_round_f64_s32(wy);
    q->cell = cell_of_rel_mm((double)q->x_mm, (double)q->y_mm);
    const int row = hp_row_of_range(sqrt(x * x + y * y));      /* the viewing range */
    if (q->cell < 0 || row < 0) return -1;
    q->w_uq0_16 = (uint16_t)lrv_rshift_round_s64((int64_t)conf * (int64_t)s->dd_q16[row], 16);
    for (int k = 0; k < K_HPOLAR_BINS; k++) q->p_uq0_16[k] = p->p_uq0_16[k];
    return 0;
}

static void place_points(hp_state_t *s, const sl_out_t *m, hp_out_t *out)
{
    double r[6];
    rot_rows(&m->pose, r);
    const double o[2] = { m->pose.pos_m[0] * 1000.0 - (double)s->centre_mm[0],
                          m->pose.pos_m[1] * 1000.0 - (double)s->centre_mm[1] };
    for (int32_t j = 0; j < m->n_points; j++) {
        const sl_point_t *p = &m->pts[j];
        if (!LRV_ASSERT(&s->tel, s->n_pts < HP_MAX_POINTS)) return;
        if (!point_usable(p) || place_one(s, r, o, m->conf_uq0_16, p, &s->pts[s->n_pts]) != 0) {
            out->n_points_skipped++;
            continue;
        }
        s->n_pts++;
    }
}

static lrv_status_t add_long_range(hp_state_t *s, const hp_in_t *in, hp_out_t *out)
{
    s->n_pts = 0;
    for (int i = 0; i < HP_MAX_LR; i++) {
        const uint8_t why = lr_verdict(s, in, i);
        out->lr_status[i] = why;
        if (why != HP_LR_ADDED) continue;
        place_points(s, in->lr[i], out);
        s->lr_last_t_ns[i] = in->lr[i]->stamp.t_ns;
    }
    out->n_points_added = s->n_pts;
    return k_hpolar_accum_s32(hp_dims, s->pts, s->n_pts, s->cells[s->cur]);
}

/* ---- 4. costs ------------------------------------------------------------ */

static lrv_status_t costs(hp_state_t *s, const hp_in_t *in, hp_out_t *out)
{
    const k_hpolar_cell_t *c = s->cells[s->cur];
    int32_t n_ev = 0;
    for (int32_t i = 0; i < HP_CELLS; i++) {
        const int ev = k_hpolar_sum(&c[i]) > 0;
        n_ev += ev;
        out->source[i] = (in->long_range && ev) ? HP_SRC_HIST : HP_SRC_UNEXPLORED;
    }
    out->n_cells_evidence = n_ev;
    if (!in->long_range) {
        memset(out->cost, s->cfg.cost_unexplored, sizeof out->cost);
        return LRV_OK;
    }
    return k_hpolar_cost_s32(&s->cost_p, hp_dims, c, out->cost);
}

/* ---- 5. short-range grids ------------------------------------------------- */

const char *hp_grid_check(const nav_grid_t *g)
{
    if (!g) return "grid";
    if (g->n < 1 || g->n > NAV_GRID_MAX_N) return "n";
    if (g->cell_mm < 1 || g->cell_mm > 10000) return "cell_mm";
    if (g->x0_mm < -INT64_C(1000000000000) || g->x0_mm > INT64_C(1000000000000) ||
        g->y0_mm < -INT64_C(1000000000000) || g->y0_mm > INT64_C(1000000000000))
        return "x0/y0";
    return NULL;
}

int hp_grid_state_at(const nav_grid_t *g, int64_t wx_mm, int64_t wy_mm)
{
    const int64_t lim = INT64_MAX / 2;
    if (hp_grid_check(g) || wx_mm < g->x0_mm || wy_mm < g->y0_mm || wx_mm > lim || wy_mm > lim) return -1;
    const int64_t i = (wx_mm - g->x0_mm) / g->cell_mm, j = (wy_mm - g->y0_mm) / g->cell_mm;
    if (i >= g->n || j >= g->n) return -1;
    return g->state[j * NAV_GRID_MAX_N + i];
}

static uint8_t state_flag(int st)
{
    return st == NAV_CELL_FREE ? HP_F_FREE : st == NAV_CELL_OBSTACLE ? HP_F_OBST : HP_F_UNKNOWN;
}

/* Every grid cell's centre into the h-polar cell holding it. */
static void cover_by_grid_centres(hp_state_t *s, const nav_grid_t *g)
{
    const double ox = (double)(g->x0_mm - s->centre_mm[0]), oy = (double)(g->y0_mm - s->centre_mm[1]);
    const double cm = (double)g->cell_mm;
    for (int32_t j = 0; j < g->n; j++)
        for (int32_t i = 0; i < g->n; i++) {
            const int32_t c = cell_of_rel_mm(ox + ((double)i + 0.5) * cm, oy + ((double)j + 0.5) * cm);
            if (c >= 0) s->sr_flags[c] |= state_flag(g->state[j * NAV_GRID_MAX_N + i]);
        }
}

/* Every h-polar cell whose centre is inside the grid gets that grid cell. */
static void cover_by_hp_centres(hp_state_t *s, const nav_grid_t *g)
{
    const double ox = (double)(g->x0_mm - s->centre_mm[0]), oy = (double)(g->y0_mm - s->centre_mm[1]);
    const double side = (double)g->cell_mm * (double)g->n;
    double rmax2 = 0.0;
    for (int k = 0; k < 4; k++) {
        const double x = ox + (k & 1 ? side : 0.0), y = oy + (k & 2 ? side : 0.0);
        rmax2 = x * x + y * y > rmax2 ? x * x + y * y : rmax2;
    }
    const double rmax_m = sqrt(rmax2) / 1000.0;
    for (int i = 0; i < HP_ROWS && hp_row_radius_m(i) <= rmax_m; i++)
        for (int k = 0; k < HP_SECTORS; k++) {
            const double rx = 1000.0 * s->row_centre_m[i] * s->sec_cos[k], ry = 1000.0 * s->row_centre_m[i] * s->sec_sin[k];
            const int st = hp_grid_state_at(g, s->centre_mm[0] + round_s64(rx), s->centre_mm[1] + round_s64(ry));
            if (st >= 0) s->sr_flags[i * HP_SECTORS + k] |= (uint8_t)(state_flag(st) | HP_F_CENTRE_IN);
        }
}

static uint8_t verdict_of(uint8_t f)
{
    if (f & HP_F_OBST) return HP_V_LETHAL;
    if ((f & HP_F_CENTRE_IN) && (f & (HP_F_UNKNOWN | HP_F_FREE | HP_F_OBST)) == HP_F_FREE) return HP_V_FREE;
    return HP_V_NONE;
}

static uint8_t fuse_grid(hp_state_t *s, const nav_grid_t *g)
{
    if (!g) return HP_SR_NONE;
    if (hp_grid_check(g) || !rel_in_map((double)(g->x0_mm - s->centre_mm[0]), (double)(g->y0_mm - s->centre_mm[1])))
        return HP_SR_BAD;
    memset(s->sr_flags, 0, sizeof s->sr_flags);
    cover_by_grid_centres(s, g);
    cover_by_hp_centres(s, g);
    for (int32_t i = 0; i < HP_CELLS; i++) {
        const uint8_t v = verdict_of(s->sr_flags[i]);
        if (v > s->sr_verdict[i]) s->sr_verdict[i] = v;
    }
    return HP_SR_FUSED;
}

static void fuse(hp_state_t *s, const hp_in_t *in, hp_out_t *out)
{
    memset(s->sr_verdict, 0, sizeof s->sr_verdict);
    out->sr_status[0] = fuse_grid(s, in->sr_near);
    out->sr_status[1] = fuse_grid(s, in->sr_far);
    if (out->sr_status[0] != HP_SR_FUSED && out->sr_status[1] != HP_SR_FUSED) return;
    for (int32_t i = 0; i < HP_CELLS; i++) {
        if (s->sr_verdict[i] == HP_V_LETHAL) {
            out->cost[i] = s->cfg.cost_lethal;
            out->source[i] = HP_SRC_SR_LETHAL;
            out->n_sr_lethal++;
        } else if (s->sr_verdict[i] == HP_V_FREE) {
            out->cost[i] = s->cfg.cost_min;
            out->source[i] = HP_SRC_SR_FREE;
            out->n_sr_free++;
        }
    }
}

/* ---- the step -------------------------------------------------------------- */

static void begin_out(const hp_state_t *s, const hp_in_t *in, const int64_t c[2], hp_out_t *out)
{
    memset(out, 0, offsetof(hp_out_t, cost));
    out->stamp = in->stamp;
    out->pose = in->pose;
    out->centre_x_mm = c[0];
    out->centre_y_mm = c[1];
    out->centre_x_m = (double)c[0] / 1000.0;
    out->centre_y_m = (double)c[1] / 1000.0;
    out->cost_min = s->cfg.cost_min;
    out->cost_unexplored = s->cfg.cost_unexplored;
    out->cost_lethal = s->cfg.cost_lethal;
    out->long_range = in->long_range ? 1u : 0u;
}

lrv_status_t hp_step(hp_state_t *s, const hp_in_t *in, hp_out_t *out)
{
    if (!s || !in || !out) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (in->stamp.t_ns <= s->last_t_ns || !pose_ok(&in->pose)) return LRV_ERR_RANGE;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    const int64_t c[2] = { round_s64(in->pose.pos_m[0] * 1000.0), round_s64(in->pose.pos_m[1] * 1000.0) };
    s->last_t_ns = in->stamp.t_ns;
    begin_out(s, in, c, out);
    lrv_status_t st = recentre(s, c, out);
    if (st == LRV_OK) st = k_hpolar_decay_s32(&s->decay_p, hp_dims, s->cells[s->cur]);
    if (st == LRV_OK) st = add_long_range(s, in, out);
    if (st == LRV_OK) st = costs(s, in, out);
    if (st == LRV_OK) fuse(s, in, out);
    (void)LRV_ASSERT(&s->tel, st == LRV_OK);
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return st;
}

lrv_status_t hp_cell_copy(const hp_state_t *s, int32_t cell, k_hpolar_cell_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (cell < 0 || cell >= HP_CELLS) return LRV_ERR_RANGE;
    *out = s->cells[s->cur][cell];
    return LRV_OK;
}

lrv_status_t hp_telemetry(const hp_state_t *s, lrv_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    *out = s->tel;
    return LRV_OK;
}
