/* test_srplan.c - the short-range planner (src/srplan.h): the libccd arc
 * checker against cells of known position (analytic sweeps, a brute-force
 * separating-axis reference on random maps), clearance levels, the stop
 * distance, mediation with the long-range plan and without it, the goal
 * stop, the recovery state machine (boxed in: it turns toward the goal,
 * backs off, and ends), bad and stale input, the heap guard and a golden
 * hash. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "lrv_heap_guard.h"
#include "lrv_math.h"
#include "lrv_test_maps.h"
#include "srplan.h"

#define T0 INT64_C(1000000000)
#define DT SP_PERIOD_NS
#define STRAIGHT 10                /* default curvature index of 0 */
#define ARC(k, i) ((k) * 21 + (i))

static sp_state_t g_s;
static sp_out_t g_out;
static nav_grid_t g_near, g_far;
static lp_out_t g_plan;

/* ---- maps and inputs --------------------------------------------------- */

static int64_t floor_div(int64_t a, int64_t b)
{
    const int64_t q = a / b;
    return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

/* An all-free grid centred on the robot at (px, py) as nav.h says. */
static void grid_init(nav_grid_t *g, int32_t cell_mm, int32_t n, double px, double py)
{
    memset(g, 0, sizeof *g);
    g->cell_mm = cell_mm;
    g->n = n;
    g->x0_mm = (floor_div((int64_t)floor(px * 1000.0), cell_mm) - n / 2) * cell_mm;
    g->y0_mm = (floor_div((int64_t)floor(py * 1000.0), cell_mm) - n / 2) * cell_mm;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) g->state[j * NAV_GRID_MAX_N + i] = NAV_CELL_FREE;
}

static void maps_init(double px, double py)
{
    grid_init(&g_near, NAV_NEAR_CELL_MM, NAV_NEAR_N, px, py);
    grid_init(&g_far, NAV_FAR_CELL_MM, NAV_FAR_N, px, py);
}

/* Marks the cell holding the world point (wx, wy); 0 if outside. */
static int grid_mark(nav_grid_t *g, double wx, double wy, uint8_t st)
{
    const int64_t i = floor_div((int64_t)floor(wx * 1000.0) - g->x0_mm, g->cell_mm);
    const int64_t j = floor_div((int64_t)floor(wy * 1000.0) - g->y0_mm, g->cell_mm);
    if (i < 0 || j < 0 || i >= g->n || j >= g->n) return 0;
    g->state[j * NAV_GRID_MAX_N + i] = st;
    return 1;
}

static sp_in_t make_in(int64_t t, double px, double py, double yaw, double gx, double gy)
{
    sp_in_t in;
    memset(&in, 0, sizeof in);
    in.stamp.t_ns = t;
    in.pose.t_ns = t;
    in.pose.pos_m[0] = px;
    in.pose.pos_m[1] = py;
    in.pose.att_rad[2] = (float)yaw;
    in.pose.valid = 1;
    in.goal_x_m = gx;
    in.goal_y_m = gy;
    in.map_t_ns = t;
    in.near = &g_near;
    in.far = &g_far;
    return in;
}

static void init_default(void)
{
    sp_cfg_t c;
    sp_cfg_default(&c);
    assert_int_equal(sp_init(&g_s, &c), LRV_OK);
}

/* A plan centred at (cx, cy) toward (gx, gy) whose cost (mm) is the
 * distance to the goal through the via point (vx, vy). */
static void plan_fill(lp_out_t *p, double cx, double cy, double gx, double gy, double vx, double vy, int64_t t)
{
    memset(p, 0, sizeof *p);
    p->stamp.t_ns = t;
    p->centre_x_m = cx;
    p->centre_y_m = cy;
    p->goal_x_m = gx;
    p->goal_y_m = gy;
    p->reachable = 1;
    const double vg = sqrt((gx - vx) * (gx - vx) + (gy - vy) * (gy - vy));
    for (int32_t c = 0; c < HP_CELLS; c++) {
        double wx, wy;
        assert_int_equal(hp_cell_centre_world(cx, cy, c, &wx, &wy), 0);
        const double d = sqrt((wx - vx) * (wx - vx) + (wy - vy) * (wy - vy)) + vg;
        p->cost_to_goal[c] = (uint32_t)(d * 1000.0);
    }
}

/* ---- a brute-force reference: separating axes ----------------------------- */

/* Largest gap on the four axes between the footprint (centre, heading
 * (c, s), half hx, hy) and an axis-aligned square (centre q, half h): > 0
 * separate, <= 0 overlapping or touching. */
static double sat_gap(double cx, double cy, double c, double s, double hx, double hy,
                      double qx, double qy, double h)
{
    const double dx = qx - cx, dy = qy - cy;
    const double ax[4][2] = { { 1, 0 }, { 0, 1 }, { c, s }, { -s, c } };
    double g = -1e30;
    for (int k = 0; k < 4; k++) {
        const double nx = ax[k][0], ny = ax[k][1];
        const double pr = hx * fabs(c * nx + s * ny) + hy * fabs(-s * nx + c * ny);
        const double pq = h * (fabs(nx) + fabs(ny));
        const double gk = fabs(dx * nx + dy * ny) - pr - pq;
        if (gk > g) g = gk;
    }
    return g;
}

typedef struct {
    double qx, qy, h;              /* relative to the robot */
} ref_cell_t;

static ref_cell_t g_cells[2 * NAV_GRID_MAX_N * NAV_GRID_MAX_N];

static int collect_cells(double px, double py)
{
    int n = 0;
    const nav_grid_t *gs[2] = { &g_near, &g_far };
    for (int k = 0; k < 2; k++) {
        const nav_grid_t *g = gs[k];
        const double cm = g->cell_mm / 1000.0;
        for (int j = 0; j < g->n; j++)
            for (int i = 0; i < g->n; i++)
                if (g->state[j * NAV_GRID_MAX_N + i] == NAV_CELL_OBSTACLE) {
                    g_cells[n].qx = g->x0_mm / 1000.0 + (i + 0.5) * cm - px;
                    g_cells[n].qy = g->y0_mm / 1000.0 + (j + 0.5) * cm - py;
                    g_cells[n].h = 0.5 * cm;
                    /* arcs and footprints stay within 6.5 m */
                    if (fabs(g_cells[n].qx) < 6.5 && fabs(g_cells[n].qy) < 6.5) n++;
                }
    }
    return n;
}

/* Reference level count of a footprint pose; *tight the least |gap| seen.
 * Contact cells (srplan.h): a cell within the safety margin of the
 * footprint at the pose (heading yaw0, at the origin) counts at level 0 only
 * when it touches the bare footprint. */
static int ref_levels(const sp_cfg_t *cf, int ncell, double yaw0, double cx, double cy, double c, double s,
                      double *tight)
{
    const double hl = 0.5 * cf->length_m, hw = 0.5 * cf->width_m, m0 = cf->margin_m[0];
    int lim = cf->n_levels;
    for (int q = 0; q < ncell; q++) {
        const double g0 = sat_gap(0.0, 0.0, cos(yaw0), sin(yaw0), hl + m0, hw + m0, g_cells[q].qx, g_cells[q].qy,
                                  g_cells[q].h);
        const double gb = sat_gap(cx, cy, c, s, hl, hw, g_cells[q].qx, g_cells[q].qy, g_cells[q].h);
        if (fabs(g0) < *tight) *tight = fabs(g0);
        if (fabs(gb) < *tight) *tight = fabs(gb);
        for (int l = lim - 1; l >= 0; l--) {
            const double m = cf->margin_m[l];
            const double g = sat_gap(cx, cy, c, s, hl + m, hw + m, g_cells[q].qx, g_cells[q].qy, g_cells[q].h);
            if (fabs(g) < *tight) *tight = fabs(g);
            if (g > 0.0) break;
            if (l == 0 && g0 <= 0.0 && gb > 0.0) break;   /* a contact cell the bare footprint misses */
            lim = l;
        }
    }
    return lim;
}

/* The reference evaluation of arc (k, i) from heading yaw at current speed
 * v: blocked and clear level, by srplan.h's definitions. */
static void ref_arc(const sp_cfg_t *cf, int ncell, double yaw, double v, int k, int i,
                    int *blocked, int *level, double *tight)
{
    const double ds = cf->sample_m, kap = cf->curv_inv_m[i];
    const double len = (double)cf->arc_time_s * cf->speed_mps[k];
    const double dstop = fabs(v) * cf->latency_s + v * v / (2.0 * cf->decel_mps2);
    int jn = (int)ceil(len / ds - 1e-6);
    const int js = (int)ceil(dstop / ds - 1e-6);
    if (js > jn) jn = js;
    int lim = cf->n_levels;
    *blocked = 0;
    for (int j = 1; j <= jn; j++) {
        const double sj = j * ds, ph = kap * sj;
        const double u = kap == 0.0 ? sj : sin(ph) / kap, w = kap == 0.0 ? 0.0 : (1.0 - cos(ph)) / kap;
        const double cx = cos(yaw) * u - sin(yaw) * w, cy = sin(yaw) * u + cos(yaw) * w;
        const int l = ref_levels(cf, ncell, yaw, cx, cy, cos(yaw + ph), sin(yaw + ph), tight);
        if (l == 0) {
            *blocked = 1;
            break;
        }
        if (l < lim) lim = l;
    }
    *level = *blocked ? 0 : lim;
}

/* Every arc of g_out against the reference; returns the tightest gap seen
 * (a map with a pair within 1e-6 m of touching is not a fair comparison:
 * then mismatches are not failures, and the caller redraws). */
static double check_against_ref(double px, double py, double yaw, double v)
{
    const sp_cfg_t *cf = &g_s.cfg;
    const int nc = collect_cells(px, py);
    double tight = 1e30;
    int bad = -1, rb = 0, rl = 0;
    for (int k = 0; k < cf->n_speeds; k++)
        for (int i = 0; i < cf->n_curv; i++) {
            int b, l;
            ref_arc(cf, nc, yaw, v, k, i, &b, &l, &tight);
            const sp_arc_t *a = &g_out.arcs[k * cf->n_curv + i];
            if (bad < 0 && (a->blocked != b || a->clear_level != l)) {
                bad = k * cf->n_curv + i;
                rb = b;
                rl = l;
            }
        }
    if (bad >= 0 && tight > 1e-6)
        fail_msg("arc %d: blocked %d level %d, reference %d %d (tightest gap %g)",
                 bad, g_out.arcs[bad].blocked, g_out.arcs[bad].clear_level, rb, rl, tight);
    return tight;
}

/* ---- the arc checker ------------------------------------------------------ */

/* One obstacle cell straight ahead, world [2.0, 2.1] x [0, 0.1], its near
 * edge 1.97 m in front of the centre: the straight arcs reach L + 0.5 + 0.1
 * m (half length + safety margin), so the 1.2 m arc clears it and the 2.4
 * and 3.6 m arcs do not; curved arcs whose annulus (inner R - 0.45, outer
 * hypot(R + 0.45, 0.6) around the turn centre) misses the cell can never
 * touch it, whatever their length.  Heading 0: every face is parallel to a
 * cell's, GJK's degenerate case. */
static void test_cell_ahead(void **state)
{
    (void)state;
    init_default();
    const double px = 0.03, py = 0.05;
    maps_init(px, py);
    assert_true(grid_mark(&g_near, 2.05, 0.05, NAV_CELL_OBSTACLE));
    sp_in_t in = make_in(T0, px, py, 0.0, 30.0, py);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_arcs, 63);
    assert_false(g_out.arcs[ARC(0, STRAIGHT)].blocked);
    assert_true(g_out.arcs[ARC(1, STRAIGHT)].blocked);
    assert_true(g_out.arcs[ARC(2, STRAIGHT)].blocked);
    /* the straight curvature is free up to 1.3 m: at 1.4 m the front (+0.6) is at 2.0 > 1.97 */
    assert_true(fabs(g_out.arcs[ARC(2, STRAIGHT)].free_m - 1.3f) < 1e-4f);
    int analytic = 0;
    for (int i = 0; i < 21; i++) {
        const double kap = g_s.cfg.curv_inv_m[i];
        if (kap == 0.0) continue;
        const double r = 1.0 / fabs(kap), cy = py + 1.0 / kap;
        const double r_in = r - 0.45, r_out = sqrt((r + 0.45) * (r + 0.45) + 0.36);
        /* nearest and farthest points of the cell [2.0, 2.1] x [0.0, 0.1] from the turn centre (px, cy) */
        const double ny = cy < 0.0 ? 0.0 : (cy > 0.1 ? 0.1 : cy), fy = cy > 0.05 ? 0.0 : 0.1;
        const double x0 = 2.0 - px, x1 = 2.1 - px;
        const double dmin = sqrt(x0 * x0 + (ny - cy) * (ny - cy)), dmax = sqrt(x1 * x1 + (fy - cy) * (fy - cy));
        if (dmin > r_out || dmax < r_in) {
            analytic++;
            for (int k = 0; k < 3; k++) assert_false(g_out.arcs[ARC(k, i)].blocked);
        }
    }
    assert_true(analytic >= 10);      /* |kappa| >= 0.3 clears it whatever the length */
    assert_true(check_against_ref(px, py, 0.0, 0.0) > 1e-6);
    assert_int_equal(g_out.cmd.mode, NAV_DRIVE);
    assert_false(g_out.arcs[g_out.chosen].blocked);
}

/* A wall of cells [-1, 4.5] x [wall_y0, wall_y0 + 0.1] beside the path of
 * a robot at (0, py): the gap between the footprint's side (py + 0.35) and
 * the wall against the levels' margins 0.10, 0.25, 0.45. */
static void wall_case(double py, double wall_y0, int expect_blocked, int expect_level)
{
    init_default();
    const double px = 0.03;           /* no footprint edge on a cell boundary */
    maps_init(px, py);
    for (double x = -1.0; x < 4.5; x += 0.1) assert_true(grid_mark(&g_near, x + 0.05, wall_y0 + 0.05, NAV_CELL_OBSTACLE));
    sp_in_t in = make_in(T0, px, py, 0.0, 30.0, py);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    for (int k = 0; k < 3; k++) {
        const sp_arc_t *a = &g_out.arcs[ARC(k, STRAIGHT)];
        assert_int_equal(a->blocked, expect_blocked);
        assert_int_equal(a->clear_level, expect_level);
        const uint16_t mm[4] = { 0, 100, 250, 450 };
        assert_int_equal(a->clearance_mm, mm[expect_level]);
    }
    assert_true(check_against_ref(px, py, 0.0, 0.0) > 1e-6);
}

static void test_clearance_levels(void **state)
{
    (void)state;
    wall_case(0.07, 0.5, 1, 0);       /* gap 0.5 - 0.07 - 0.35 = 0.08 < 0.10: blocked */
    wall_case(0.02, 0.5, 0, 1);       /* gap 0.13: just outside the safety margin's sweep */
    wall_case(0.07, 0.6, 0, 1);       /* gap 0.18 < 0.25 */
    wall_case(0.07, 0.7, 0, 2);       /* gap 0.28 < 0.45 */
    wall_case(0.02, 0.9, 0, 3);       /* gap 0.53: every level clear */
}

/* An obstacle only in the 20 cm far grid, [3.2, 3.4] ahead: the 3.6 m arc
 * (reach 4.2) is blocked, the 2.4 m arc (reach 3.0) is not. */
static void test_far_grid(void **state)
{
    (void)state;
    init_default();
    const double px = 0.03, py = 0.05;
    maps_init(px, py);
    assert_true(grid_mark(&g_far, 3.3, 0.1, NAV_CELL_OBSTACLE));
    sp_in_t in = make_in(T0, px, py, 0.0, 30.0, py);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_false(g_out.arcs[ARC(0, STRAIGHT)].blocked);
    assert_false(g_out.arcs[ARC(1, STRAIGHT)].blocked);
    assert_true(g_out.arcs[ARC(2, STRAIGHT)].blocked);
    assert_true(g_out.chosen >= 0 && !g_out.arcs[g_out.chosen].blocked);
    assert_true(check_against_ref(px, py, 0.0, 0.0) > 1e-6);
}

/* Random maps at random headings: every arc's blocked flag and level as
 * the brute-force reference gives them (maps with a pair within 1e-6 m of
 * touching are redrawn). */
static void test_random_maps_vs_reference(void **state)
{
    (void)state;
    init_default();
    uint32_t seed = 12345u;
    int done = 0;
    for (int trial = 0; trial < 12 && done < 4; trial++) {
        const double px = 3.0 + (lrv_test_hash32(seed++) % 1000) / 1000.0;
        const double py = -2.0 + (lrv_test_hash32(seed++) % 1000) / 1000.0;
        const double yaw = -3.1 + (lrv_test_hash32(seed++) % 6200) / 1000.0;
        maps_init(px, py);
        for (int j = 0; j < NAV_NEAR_N; j++)
            for (int i = 0; i < NAV_NEAR_N; i++)
                if (lrv_test_hash32(seed++) % 1000 < 5) g_near.state[j * NAV_GRID_MAX_N + i] = NAV_CELL_OBSTACLE;
        for (int j = 0; j < NAV_FAR_N; j++)
            for (int i = 0; i < NAV_FAR_N; i++)
                if (lrv_test_hash32(seed++) % 1000 < 4) g_far.state[j * NAV_GRID_MAX_N + i] = NAV_CELL_OBSTACLE;
        for (double dy = -1.0; dy <= 1.0; dy += 0.05)        /* the robot's own place is free */
            for (double dx = -1.0; dx <= 1.0; dx += 0.05) {
                grid_mark(&g_near, px + dx, py + dy, NAV_CELL_FREE);
                grid_mark(&g_far, px + dx, py + dy, NAV_CELL_FREE);
            }
        sp_in_t in = make_in(T0 + trial * DT, px, py, yaw, px + 20.0, py);
        in.v_mps = 0.5f;
        assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
        int nb = 0;
        for (int a = 0; a < 63; a++) nb += g_out.arcs[a].blocked;
        if (check_against_ref(px, py, (double)in.pose.att_rad[2], 0.5) < 1e-6) continue;
        print_message("trial %d: %d of 63 arcs blocked\n", trial, nb);
        assert_true(nb > 0 && nb < 63);          /* a map that tells arcs apart */
        done++;
    }
    assert_int_equal(done, 4);
}

/* The stop distance: with a 0.2 m/s^2 deceleration a robot at 1.2 m/s
 * needs 0.36 + 3.6 = 3.96 m, so a cell 3.5 m ahead blocks even the 1.2 m
 * arc; at rest it does not. */
static void test_stop_distance(void **state)
{
    (void)state;
    sp_cfg_t c;
    sp_cfg_default(&c);
    c.decel_mps2 = 0.2f;
    assert_int_equal(sp_init(&g_s, &c), LRV_OK);
    const double px = 0.03, py = 0.05;
    maps_init(px, py);
    assert_true(grid_mark(&g_near, 3.55, 0.05, NAV_CELL_OBSTACLE));
    sp_in_t in = make_in(T0, px, py, 0.0, 30.0, py);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_false(g_out.arcs[ARC(0, STRAIGHT)].blocked);
    assert_true(g_out.stop_dist_m == 0.0f);
    in = make_in(T0 + DT, px, py, 0.0, 30.0, py);
    in.v_mps = 1.2f;
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_true(fabs(g_out.stop_dist_m - 3.96f) < 1e-4f);
    for (int k = 0; k < 3; k++) assert_true(g_out.arcs[ARC(k, STRAIGHT)].blocked);
    assert_true(check_against_ref(px, py, 0.0, 1.2) > 1e-6);
}

/* ---- mediation ------------------------------------------------------------ */

/* With only the goal term, the chosen arc is the free arc whose end has the
 * least plan cost; with a plan that routes to the right of a straight-ahead
 * goal, the robot turns right, and without the plan it goes straight. */
static void test_mediation_plan(void **state)
{
    (void)state;
    sp_cfg_t c;
    sp_cfg_default(&c);
    c.w_clear = c.w_turn = c.w_switch = 0.0f;
    assert_int_equal(sp_init(&g_s, &c), LRV_OK);
    const double px = 10.0, py = 5.0, gx = 50.0, gy = 5.0;
    maps_init(px, py);
    plan_fill(&g_plan, px, py, gx, gy, 20.0, -5.0, T0);       /* via a point to the right */
    sp_in_t in = make_in(T0, px, py, 0.0, gx, gy);
    in.plan = &g_plan;
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.goal_mode, SP_GOAL_PLAN);
    uint32_t least = LP_UNREACHABLE;
    for (int a = 0; a < 63; a++) {
        const sp_arc_t *r = &g_out.arcs[a];
        const double k = r->curv_inv_m, L = r->length_m;
        const double ex = px + (k == 0.0 ? L : sin(k * L) / k), ey = py + (k == 0.0 ? 0.0 : (1.0 - cos(k * L)) / k);
        assert_int_equal(r->plan_cost, lp_cost_at(&g_plan, ex, ey));
        assert_true(fabs(r->goal_m - r->plan_cost / 1000.0) < 1e-3);
        if (!r->blocked && r->plan_cost < least) least = r->plan_cost;
    }
    assert_true(g_out.chosen >= 0);
    assert_int_equal(g_out.arcs[g_out.chosen].plan_cost, least);
    assert_true(g_out.arcs[g_out.chosen].curv_inv_m < 0.0f);
    assert_true(g_out.cmd.w_radps < 0.0f && g_out.cmd.mode == NAV_DRIVE);

    /* default weights: still to the right with the plan */
    init_default();
    in.stamp.t_ns = in.pose.t_ns = in.map_t_ns = T0 + DT;
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_true(g_out.arcs[g_out.chosen].curv_inv_m < 0.0f);
    /* no plan: straight at the goal, the fastest arc */
    in.plan = NULL;
    in.stamp.t_ns = in.pose.t_ns = in.map_t_ns = T0 + 2 * DT;
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.goal_mode, SP_GOAL_LINE);
    assert_int_equal(g_out.chosen, ARC(2, STRAIGHT));
    assert_true(g_out.cmd.v_mps == 1.2f && g_out.cmd.w_radps == 0.0f);
}

/* Without a usable plan (none, stale, for another goal, unreachable) the
 * goal term is the straight-line distance from each arc's end. */
static void test_no_plan_straight_line(void **state)
{
    (void)state;
    init_default();
    const double px = -3.0, py = 2.0, gx = -3.0 + 14.0, gy = 2.0 + 14.0;   /* 45 degrees left */
    maps_init(px, py);
    plan_fill(&g_plan, px, py, gx, gy, gx, gy, T0);
    for (int v = 0; v < 4; v++) {
        const int64_t t = T0 + INT64_C(3000000000) + v * DT;
        sp_in_t in = make_in(t, px, py, 0.0, gx, gy);
        g_plan.stamp.t_ns = t - INT64_C(1000000000);
        g_plan.goal_x_m = gx;
        g_plan.reachable = 1;
        in.plan = &g_plan;
        if (v == 0) in.plan = NULL;                                   /* none */
        if (v == 1) g_plan.stamp.t_ns = t - INT64_C(2000000001);      /* older than 2 s */
        if (v == 2) g_plan.goal_x_m = gx + 1.5;                       /* for another goal */
        if (v == 3) g_plan.reachable = 0;                             /* the goal cannot be reached */
        assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(g_out.goal_mode, SP_GOAL_LINE);
        for (int a = 0; a < 63; a++) {
            const sp_arc_t *r = &g_out.arcs[a];
            const double k = r->curv_inv_m, L = r->length_m;
            const double ex = px + (k == 0.0 ? L : sin(k * L) / k), ey = py + (k == 0.0 ? 0.0 : (1.0 - cos(k * L)) / k);
            assert_true(fabs(r->goal_m - sqrt((gx - ex) * (gx - ex) + (gy - ey) * (gy - ey))) < 1e-4);
            assert_int_equal(r->plan_cost, LP_UNREACHABLE);
        }
        assert_true(g_out.arcs[g_out.chosen].curv_inv_m > 0.0f);      /* toward the goal, left */
    }
    /* and a fresh one is used */
    g_plan.goal_x_m = gx;
    g_plan.reachable = 1;
    g_plan.stamp.t_ns = T0 + INT64_C(4000000000);
    sp_in_t in = make_in(T0 + INT64_C(4000000000), px, py, 0.0, gx, gy);
    in.plan = &g_plan;
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.goal_mode, SP_GOAL_PLAN);
}

/* Within 2 m of the goal: NAV_STOP; just outside: drive. */
static void test_goal_stop(void **state)
{
    (void)state;
    init_default();
    maps_init(0.0, 0.0);
    sp_in_t in = make_in(T0, 0.0, 0.0, 0.5, 1.9 * 0.6, 1.9 * 0.8);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.cmd.mode, NAV_STOP);
    assert_int_equal(g_out.reason, SP_REASON_GOAL);
    assert_true(g_out.cmd.v_mps == 0.0f && g_out.cmd.w_radps == 0.0f);
    assert_int_equal(g_out.chosen, -1);
    assert_true(fabs(g_out.goal_dist_m - 1.9f) < 1e-5f);
    assert_int_equal(g_out.n_arcs, 63);                  /* still evaluated */
    in = make_in(T0 + DT, 0.0, 0.0, 0.5, 2.1 * 0.6, 2.1 * 0.8);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.cmd.mode, NAV_DRIVE);
    assert_int_equal(g_out.reason, SP_REASON_DRIVE);
}

/* ---- recovery ------------------------------------------------------------- */

/* A ring of obstacle cells at 1.6..1.75 m around (cx, cy). */
static void ring(double cx, double cy, double r0, double r1)
{
    for (int j = 0; j < NAV_NEAR_N; j++)
        for (int i = 0; i < NAV_NEAR_N; i++) {
            const double x = (g_near.x0_mm + (i + 0.5) * g_near.cell_mm) / 1000.0 - cx;
            const double y = (g_near.y0_mm + (j + 0.5) * g_near.cell_mm) / 1000.0 - cy;
            const double d = sqrt(x * x + y * y);
            if (d >= r0 && d <= r1) g_near.state[j * NAV_GRID_MAX_N + i] = NAV_CELL_OBSTACLE;
        }
}

/* Boxed in with wheels that move: it turns toward the goal (left), after
 * half a turn backs off 0.5 m, and the recovery ends by driving out. */
static void test_boxed_in_moving(void **state)
{
    (void)state;
    init_default();
    const double cx = 0.02, cy = 0.03;
    maps_init(cx, cy);
    ring(cx, cy, 1.6, 1.75);
    double x = cx, y = cy, yaw = 0.0;
    int seen_turn = 0, seen_back = 0, ended = 0;
    int64_t t = T0;
    for (int n = 0; n < 400 && !ended; n++, t += DT) {
        sp_in_t in = make_in(t, x, y, yaw, cx, cy + 30.0);     /* goal to the north: turn left */
        assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
        if (g_out.rec_state == SP_REC_TURN) {
            assert_int_equal(g_out.cmd.mode, NAV_RECOVER);
            assert_true(g_out.cmd.v_mps == 0.0f);
            if (!seen_back) assert_true(g_out.cmd.w_radps == 0.6f);
            assert_true(fabs(g_out.target_bearing_rad - 1.5707963f) < 1e-3f);
            seen_turn++;
        } else if (g_out.rec_state == SP_REC_BACK) {
            assert_int_equal(g_out.cmd.mode, NAV_RECOVER);
            assert_true(g_out.cmd.v_mps == -0.3f && g_out.cmd.w_radps == 0.0f);
            assert_true(seen_turn >= 52);          /* pi at 0.06 rad a step */
            seen_back++;
        } else if (g_out.cmd.mode == NAV_DRIVE) {
            ended = 1;
            assert_true(seen_back >= 1);
            assert_false(g_out.arcs[g_out.chosen].blocked);
        } else {
            assert_int_equal(g_out.rec_state, SP_REC_NONE);
            fail_msg("unexpected stop, reason %u", g_out.reason);
        }
        /* the wheels follow the command */
        yaw += g_out.cmd.w_radps * 0.1;
        x += g_out.cmd.v_mps * 0.1 * cos(yaw);
        y += g_out.cmd.v_mps * 0.1 * sin(yaw);
    }
    assert_true(ended);
    assert_true(seen_back >= 10 && seen_back <= 18);   /* 0.5 m at 0.03 m a step */
}

/* Boxed in with wheels that slip (the pose never changes): the turn times
 * out after 8 s, the back-off after 4 s, three times, then STUCK stops for
 * 5 s (stuck_retry_ns) and the machine starts again with a turn and no
 * attempts; it drives as soon as the way is clear. */
static void test_boxed_in_stuck(void **state)
{
    (void)state;
    init_default();
    const double cx = 5.0, cy = 5.0;
    maps_init(cx, cy);
    ring(cx, cy, 1.6, 1.75);
    int64_t t = T0, turn_t0 = -1, stuck_t0 = -1, retry_t = -1;
    uint32_t last = SP_REC_NONE;
    int turns = 0, backs = 0, stuck_steps = 0;
    for (int n = 0; n < 450; n++, t += DT) {     /* 45 s: ends in the fourth turn */
        sp_in_t in = make_in(t, cx, cy, 0.3, cx - 30.0, cy);
        assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
        if (g_out.rec_state != last) {
            if (g_out.rec_state == SP_REC_TURN) {
                turns++;
                turn_t0 = t;
                assert_true(g_out.rec_since_ns == t);
                if (last == SP_REC_STUCK) {          /* the retry */
                    assert_int_equal(turns, 4);
                    assert_int_equal(g_out.rec_attempts, 0);
                    retry_t = t;
                }
            } else if (g_out.rec_state == SP_REC_BACK) {
                backs++;
                assert_true(t - turn_t0 > INT64_C(8000000000) && t - turn_t0 <= INT64_C(8000000000) + DT);
            } else if (g_out.rec_state == SP_REC_STUCK) {
                assert_int_equal(turns, 3);
                assert_int_equal(backs, 3);
                stuck_t0 = t;
            }
            last = g_out.rec_state;
        }
        if (g_out.rec_state == SP_REC_STUCK) {
            assert_int_equal(g_out.cmd.mode, NAV_STOP);
            assert_int_equal(g_out.reason, SP_REASON_STUCK);
            assert_int_equal(g_out.rec_attempts, 3);
            stuck_steps++;
        }
    }
    assert_true(stuck_t0 > 0 && retry_t > 0);
    assert_true(retry_t - stuck_t0 > INT64_C(5000000000) && retry_t - stuck_t0 <= INT64_C(5000000000) + DT);
    assert_int_equal(stuck_steps, 51);
    assert_int_equal(turns, 4);
    /* the ring goes away: it drives again */
    maps_init(cx, cy);
    sp_in_t in = make_in(t, cx, cy, 0.3, cx - 30.0, cy);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.cmd.mode, NAV_DRIVE);
    assert_int_equal(g_out.rec_state, SP_REC_NONE);
    assert_int_equal(g_out.rec_attempts, 0);
}

/* Standing beside an obstacle: cells 0.03 m from the footprint's left side
 * (inside the 0.10 m safety margin at the pose: contact cells) leave the
 * straight arcs free at the least clearance, since the bare footprint never
 * touches them; a cell further ahead at the same gap is no contact cell and
 * blocks every straight arc that reaches it; cells that the bare footprint
 * touches at the pose block all the straight arcs at their first sample. */
static void test_contact_escape(void **state)
{
    (void)state;
    init_default();
    const double px = 0.03, py = 0.02;     /* left side at y 0.37, the cells from 0.40 */
    maps_init(px, py);
    for (double x = -0.25; x < 0.3; x += 0.1) {
        assert_true(grid_mark(&g_near, x, 0.45, NAV_CELL_OBSTACLE));
        assert_true(grid_mark(&g_near, x, 0.55, NAV_CELL_OBSTACLE));
    }
    sp_in_t in = make_in(T0, px, py, 0.0, 30.0, py);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    for (int k = 0; k < 3; k++) {
        assert_false(g_out.arcs[ARC(k, STRAIGHT)].blocked);
        assert_int_equal(g_out.arcs[ARC(k, STRAIGHT)].clear_level, 1);
    }
    assert_true(check_against_ref(px, py, 0.0, 0.0) > 1e-6);
    assert_int_equal(g_out.cmd.mode, NAV_DRIVE);
    /* a cell 1.5 m ahead, 0.03 m beside the path: not a contact cell */
    assert_true(grid_mark(&g_near, 1.55, 0.45, NAV_CELL_OBSTACLE));
    in = make_in(T0 + DT, px, py, 0.0, 30.0, py);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    for (int k = 0; k < 3; k++) assert_true(g_out.arcs[ARC(k, STRAIGHT)].blocked);
    assert_true(check_against_ref(px, py, 0.0, 0.0) > 1e-6);
    /* cells under the bare footprint's side */
    maps_init(px, py);
    for (double x = -0.25; x < 0.3; x += 0.1) assert_true(grid_mark(&g_near, x, 0.35, NAV_CELL_OBSTACLE));
    in = make_in(T0 + 2 * DT, px, py, 0.0, 30.0, py);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    for (int k = 0; k < 3; k++) {
        assert_true(g_out.arcs[ARC(k, STRAIGHT)].blocked);
        assert_true(fabs(g_out.arcs[ARC(k, STRAIGHT)].free_m) < 1e-6f);
    }
    assert_true(check_against_ref(px, py, 0.0, 0.0) > 1e-6);
}

/* Boxed in so tightly that neither turning nor backing is free: STUCK at
 * once; a stale input resets the machine. */
static void test_boxed_tight(void **state)
{
    (void)state;
    init_default();
    const double cx = 0.04, cy = 0.04;
    maps_init(cx, cy);
    ring(cx, cy, 0.72, 0.9);
    sp_in_t in = make_in(T0, cx, cy, 0.0, 10.0, 0.0);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.rec_state, SP_REC_STUCK);
    assert_int_equal(g_out.cmd.mode, NAV_STOP);
    assert_int_equal(g_out.reason, SP_REASON_STUCK);
    in = make_in(T0 + DT, cx, cy, 0.0, 10.0, 0.0);
    in.map_t_ns = T0 - INT64_C(300000000);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.reason, SP_REASON_STALE_MAP);
    assert_int_equal(g_out.rec_state, SP_REC_NONE);
}

/* ---- bad and stale input -------------------------------------------------- */

static void expect_bad(const sp_in_t *in, lrv_status_t want)
{
    lrv_telemetry_t t0, t1;
    assert_int_equal(sp_telemetry(&g_s, &t0), LRV_OK);
    memset(&g_out, 0x5a, sizeof g_out);
    assert_int_equal(sp_step(&g_s, in, &g_out), want);
    assert_int_equal(g_out.cmd.mode, NAV_STOP);
    assert_int_equal(g_out.reason, SP_REASON_BAD_INPUT);
    assert_int_equal(g_out.n_arcs, 0);
    assert_int_equal(g_out.chosen, -1);
    assert_true(g_out.cmd.v_mps == 0.0f && g_out.cmd.w_radps == 0.0f);
    assert_int_equal(sp_telemetry(&g_s, &t1), LRV_OK);
    assert_int_equal(t0.steps, t1.steps);
}

static void test_bad_input(void **state)
{
    (void)state;
    memset(&g_s, 0, sizeof g_s);
    maps_init(0.0, 0.0);
    sp_in_t in = make_in(T0, 0.0, 0.0, 0.0, 10.0, 0.0);
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_ERR_STATE);
    assert_int_equal(g_out.cmd.mode, NAV_STOP);
    init_default();
    assert_int_equal(sp_step(NULL, &in, &g_out), LRV_ERR_ARG);
    assert_int_equal(sp_step(&g_s, &in, NULL), LRV_ERR_ARG);
    expect_bad(NULL, LRV_ERR_ARG);
    sp_in_t b = in;
    b.near = NULL;
    expect_bad(&b, LRV_ERR_ARG);
    b = in;
    b.far = NULL;
    expect_bad(&b, LRV_ERR_ARG);
    g_near.n = 0;
    expect_bad(&in, LRV_ERR_SIZE);
    g_near.n = NAV_GRID_MAX_N + 1;
    expect_bad(&in, LRV_ERR_SIZE);
    g_near.n = NAV_NEAR_N;
    g_far.cell_mm = 0;
    expect_bad(&in, LRV_ERR_SIZE);
    g_far.cell_mm = NAV_FAR_CELL_MM;
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    for (int k = 0; k < 3; k++) {
        b = in;
        b.pose.pos_m[k % 2] = bad[k];
        expect_bad(&b, LRV_ERR_RANGE);
        b = in;
        b.pose.att_rad[2] = (float)bad[k];
        expect_bad(&b, LRV_ERR_RANGE);
        b = in;
        b.pose.att_rad[0] = (float)bad[k];
        expect_bad(&b, LRV_ERR_RANGE);
        b = in;
        b.goal_y_m = bad[k];
        expect_bad(&b, LRV_ERR_RANGE);
        b = in;
        b.v_mps = (float)bad[k];
        expect_bad(&b, LRV_ERR_RANGE);
    }
    b = in;
    b.pose.att_rad[2] = 1001.0f;
    expect_bad(&b, LRV_ERR_RANGE);
    /* a good step, then the same and an earlier stamp */
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.cmd.mode, NAV_DRIVE);
    expect_bad(&in, LRV_ERR_RANGE);
    b = in;
    b.stamp.t_ns -= 1;
    expect_bad(&b, LRV_ERR_RANGE);
    assert_true(g_out.stamp.t_ns == b.stamp.t_ns);      /* the stop carries the input's stamp */
    /* nothing changed: the next stamp works */
    in.stamp.t_ns = in.pose.t_ns = in.map_t_ns = T0 + 1;
    assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.cmd.mode, NAV_DRIVE);
}

/* Stale or missing pose, stale maps: LRV_OK and a stop. */
static void test_stale_input(void **state)
{
    (void)state;
    init_default();
    maps_init(0.0, 0.0);
    int64_t t = T0;
    const struct { int64_t pose_dt, map_dt; uint32_t valid, reason; } c[] = {
        { 0, 0, 1, SP_REASON_DRIVE },
        { -300000000, -300000000, 1, SP_REASON_DRIVE },            /* exactly the limit: fresh */
        { -300000001, 0, 1, SP_REASON_STALE_POSE },
        { 1, 0, 1, SP_REASON_STALE_POSE },                           /* from the future */
        { 0, -300000001, 1, SP_REASON_STALE_MAP },
        { 0, 1, 1, SP_REASON_STALE_MAP },
        { 0, 0, 0, SP_REASON_NO_POSE },
        { 0, 0, 2, SP_REASON_NO_POSE },
    };
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++, t += DT) {
        sp_in_t in = make_in(t, 0.0, 0.0, 0.0, 10.0, 0.0);
        in.pose.t_ns = t + c[k].pose_dt;
        in.map_t_ns = t + c[k].map_dt;
        in.pose.valid = c[k].valid;
        assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(g_out.reason, c[k].reason);
        assert_int_equal(g_out.cmd.mode, c[k].reason == SP_REASON_DRIVE ? NAV_DRIVE : NAV_STOP);
        assert_true(g_out.cmd.stamp.t_ns == t);
    }
}

/* ---- cfg, init, telemetry ------------------------------------------------- */

static void test_cfg(void **state)
{
    (void)state;
    sp_cfg_t c;
    sp_cfg_default(&c);
    assert_null(sp_cfg_check(&c));
    assert_string_equal(sp_cfg_check(NULL), "cfg");
    assert_int_equal(sp_init(NULL, &c), LRV_ERR_ARG);
    assert_int_equal(sp_init(&g_s, NULL), LRV_ERR_ARG);
    const struct { size_t off; int is_int; double v; const char *name; } bad[] = {
        { offsetof(sp_cfg_t, n_curv), 1, 0, "n_curv" },
        { offsetof(sp_cfg_t, n_curv), 1, SP_MAX_CURV + 1, "n_curv" },
        { offsetof(sp_cfg_t, curv_inv_m), 0, 2.5, "curv_inv_m" },
        { offsetof(sp_cfg_t, n_speeds), 1, 5, "n_speeds" },
        { offsetof(sp_cfg_t, speed_mps), 0, 0.0, "speed_mps" },
        { offsetof(sp_cfg_t, arc_time_s), 0, 4.5, "arc_time_s" },           /* 5.4 m > SP_MAX_ARC_M */
        { offsetof(sp_cfg_t, sample_m), 0, 0.01, "sample_m" },
        { offsetof(sp_cfg_t, length_m), 0, NAN, "length_m" },
        { offsetof(sp_cfg_t, width_m), 0, 0.0, "width_m" },
        { offsetof(sp_cfg_t, n_levels), 1, 0, "n_levels" },
        { offsetof(sp_cfg_t, margin_m) + sizeof(float), 0, 0.05, "margin_m" },   /* not increasing */
        { offsetof(sp_cfg_t, w_goal), 0, -1.0, "w_goal" },
        { offsetof(sp_cfg_t, w_switch), 0, NAN, "w_switch" },
        { offsetof(sp_cfg_t, plan_cost_per_m), 0, 0.0, "plan_cost_per_m" },
        { offsetof(sp_cfg_t, decel_mps2), 0, 0.0, "decel_mps2" },
        { offsetof(sp_cfg_t, dir_radius_m), 0, 0.1, "dir_radius_m" },
        { offsetof(sp_cfg_t, turn_rate_radps), 0, 0.0, "turn_rate_radps" },
        { offsetof(sp_cfg_t, back_dist_m), 0, 6.0, "back_dist_m" },
        { offsetof(sp_cfg_t, max_attempts), 1, 0, "max_attempts" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        sp_cfg_default(&c);
        if (bad[k].is_int) *(int32_t *)((char *)&c + bad[k].off) = (int32_t)bad[k].v;
        else *(float *)((char *)&c + bad[k].off) = (float)bad[k].v;
        assert_string_equal(sp_cfg_check(&c), bad[k].name);
        g_s.ready = 1;
        assert_int_equal(sp_init(&g_s, &c), LRV_ERR_RANGE);
        assert_int_equal(g_s.ready, 0);
    }
    sp_cfg_default(&c);
    c.turn_timeout_ns = 0;
    assert_string_equal(sp_cfg_check(&c), "turn_timeout_ns");
    sp_cfg_default(&c);
    c.map_max_age_ns = -1;
    assert_string_equal(sp_cfg_check(&c), "map_max_age_ns");
    sp_cfg_default(&c);
    c.period_ns = -1;
    assert_string_equal(sp_cfg_check(&c), "period_ns");
    lrv_telemetry_t t;
    assert_int_equal(sp_telemetry(NULL, &t), LRV_ERR_ARG);
    assert_int_equal(sp_telemetry(&g_s, NULL), LRV_ERR_ARG);
}

/* A fake clock: 5 us per reading, so every step takes 5 us. */
static int64_t g_fake_ns;
static int64_t fake_now(void *user)
{
    (void)user;
    return g_fake_ns += 5000;
}

static void test_telemetry(void **state)
{
    (void)state;
    sp_cfg_t c;
    sp_cfg_default(&c);
    c.clock.now_ns = fake_now;
    c.period_ns = 4000;                  /* every step overruns */
    assert_int_equal(sp_init(&g_s, &c), LRV_OK);
    maps_init(0.0, 0.0);
    for (int k = 0; k < 3; k++) {
        sp_in_t in = make_in(T0 + k * DT, 0.0, 0.0, 0.0, 10.0, 0.0);
        assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    }
    lrv_telemetry_t t;
    assert_int_equal(sp_telemetry(&g_s, &t), LRV_OK);
    assert_int_equal(t.steps, 3);
    assert_int_equal(t.overruns, 3);
    assert_true(t.last_ns == 5000 && t.worst_ns == 5000);
    assert_int_equal(t.assert_failures, 0);
}

/* ---- heap guard and golden hash ------------------------------------------- */

/* A cluttered world seen through grids centred on (px, py) (they scroll
 * with the robot): a world cell is an obstacle by a hash of its world
 * indices (3% of the 10 cm cells, 2% of the 20 cm ones), none within 0.8 m
 * of the x axis but one at (3.05, 0.35). */
static void clutter_grid(nav_grid_t *g, uint32_t salt, uint32_t pct, double keep_m)
{
    for (int j = 0; j < g->n; j++)
        for (int i = 0; i < g->n; i++) {
            const int64_t wi = g->x0_mm / g->cell_mm + i, wj = g->y0_mm / g->cell_mm + j;
            const double y = (wj + 0.5) * g->cell_mm / 1000.0;
            const uint32_t h = lrv_test_hash32((uint32_t)wi * 7919u ^ (uint32_t)wj * 104729u ^ salt);
            if (h % 100 < pct && fabs(y) > keep_m) g->state[j * NAV_GRID_MAX_N + i] = NAV_CELL_OBSTACLE;
        }
}

static void clutter(double px, double py)
{
    maps_init(px, py);
    clutter_grid(&g_near, 0x9e3779b9u, 3, 0.8);
    clutter_grid(&g_far, 0x85ebca6bu, 2, 1.0);
    (void)grid_mark(&g_near, 3.05, 0.35, NAV_CELL_OBSTACLE);      /* one in the way */
}

/* 100 steps driving the robot through the cluttered world with a plan;
 * the pose integrates the commands with lrv_sincos_det (the same on every
 * target).  Returns the FNV-1a of every output. */
static uint32_t drive_run(int guard)
{
    init_default();
    const double gx = 40.0, gy = 3.0;
    plan_fill(&g_plan, 0.0, 0.0, gx, gy, 12.0, -2.0, T0);
    double x = 0.0, y = 0.02, yaw = 0.05, v = 0.0;
    uint32_t h = LRV_TEST_FNV_INIT;
    for (int n = 0; n < 100; n++) {
        const int64_t t = T0 + n * DT;
        clutter(x, y);
        sp_in_t in = make_in(t, x, y, yaw, gx, gy);
        in.v_mps = (float)v;
        in.plan = &g_plan;
        g_plan.stamp.t_ns = t - (n % 5) * DT;
        if (guard) lrv_heap_guard_arm();
        const lrv_status_t st = sp_step(&g_s, &in, &g_out);
        if (guard) assert_int_equal(lrv_heap_guard_disarm(), 0);
        assert_int_equal(st, LRV_OK);
        h = lrv_test_fnv1a(h, &g_out, sizeof g_out);
        double sn, cs;
        yaw += g_out.cmd.w_radps * 0.1;
        lrv_sincos_det(yaw, &sn, &cs);
        v = g_out.cmd.v_mps;
        x += v * 0.1 * cs;
        y += v * 0.1 * sn;
    }
    return h;
}

static void test_heap_guard(void **state)
{
    (void)state;
    (void)drive_run(1);
    init_default();
    const double cx = 0.02, cy = 0.03;
    maps_init(cx, cy);
    ring(cx, cy, 1.6, 1.75);
    lrv_heap_guard_arm();
    for (int n = 0; n < 30; n++) {
        sp_in_t in = make_in(T0 + n * DT, cx, cy, 0.0, 0.0, 30.0);
        assert_int_equal(sp_step(&g_s, &in, &g_out), LRV_OK);
    }
    assert_int_equal(g_out.rec_state, SP_REC_TURN);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

#define SRPLAN_GOLDEN 0x062b4e19u   /* the same on x86-64, aarch64 and i686 */

static void test_golden(void **state)
{
    (void)state;
    const uint32_t h = drive_run(0);
    /* it gets somewhere without touching anything */
    assert_true(g_out.pose.pos_m[0] > 5.0);
    assert_int_equal(g_out.cmd.mode, NAV_DRIVE);
    assert_int_equal(drive_run(0), h);
    if (h != SRPLAN_GOLDEN) fail_msg("golden hash 0x%08xu, expected 0x%08xu", h, SRPLAN_GOLDEN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cell_ahead),
        cmocka_unit_test(test_clearance_levels),
        cmocka_unit_test(test_far_grid),
        cmocka_unit_test(test_random_maps_vs_reference),
        cmocka_unit_test(test_stop_distance),
        cmocka_unit_test(test_mediation_plan),
        cmocka_unit_test(test_no_plan_straight_line),
        cmocka_unit_test(test_goal_stop),
        cmocka_unit_test(test_boxed_in_moving),
        cmocka_unit_test(test_boxed_in_stuck),
        cmocka_unit_test(test_contact_escape),
        cmocka_unit_test(test_boxed_tight),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_stale_input),
        cmocka_unit_test(test_cfg),
        cmocka_unit_test(test_telemetry),
        cmocka_unit_test(test_heap_guard),
        cmocka_unit_test(test_golden),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
