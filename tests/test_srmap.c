/* test_srmap.c - the short-range maps (src/srmap.h): analytic placement of
 * points by their messages' poses, scrolling, decay and clear-on-free
 * timing, a full turn in place, message bookkeeping, bad input. */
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
#include "srmap.h"

#define T0_NS INT64_C(5000000000)
#define MS INT64_C(1000000)

static sm_state_t g_s, g_s2;
static sm_out_t g_out, g_out2;
static fl_out_t g_f[2];
static sl_out_t g_sl[2];
static int16_t g_e[NAV_GRID_MAX_N * NAV_GRID_MAX_N], g_e2[NAV_GRID_MAX_N * NAV_GRID_MAX_N];

static uint32_t g_rng = 1;
static uint32_t rnd(void)
{
    uint32_t x = g_rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return g_rng = x;
}
static double urand(double lo, double hi) { return lo + (hi - lo) * (rnd() / 4294967296.0); }

static lrv_vehicle_pose_t pose_at(int64_t t, double x, double y, double yaw)
{
    lrv_vehicle_pose_t p;
    memset(&p, 0, sizeof p);
    p.t_ns = t;
    p.pos_m[0] = x;
    p.pos_m[1] = y;
    p.att_rad[2] = (float)yaw;
    p.valid = 1;
    return p;
}

/* Vehicle-frame mm point of world (wx, wy) m seen from pose p (yaw only). */
static nav_point_t point_of_world(const lrv_vehicle_pose_t *p, double wx, double wy, int kind)
{
    double s, c;
    lrv_sincos_det(p->att_rad[2], &s, &c);
    const double dx = wx - p->pos_m[0], dy = wy - p->pos_m[1];
    nav_point_t o;
    o.x_mm = (int16_t)lround((c * dx + s * dy) * 1000.0);
    o.y_mm = (int16_t)lround((-s * dx + c * dy) * 1000.0);
    o.h_mm = kind == NAV_PT_OBSTACLE ? 400 : 0;
    o.kind = (uint8_t)kind;
    o.reserved = 0;
    return o;
}

static void fast_msg(int k, const lrv_vehicle_pose_t *p, const nav_point_t *pts, int n)
{
    memset(&g_f[k], 0, offsetof(fl_out_t, pts));
    g_f[k].stamp.t_ns = p->t_ns;
    g_f[k].pose = *p;
    g_f[k].n_points = n;
    memcpy(g_f[k].pts, pts, (size_t)n * sizeof pts[0]);
}

static void slow_msg(int k, const lrv_vehicle_pose_t *p, const nav_point_t *pts, int n)
{
    g_sl[k].stamp.t_ns = p->t_ns;
    g_sl[k].pose = *p;
    g_sl[k].n_stereo = n;
    memcpy(g_sl[k].stereo, pts, (size_t)n * sizeof pts[0]);
}

static sm_in_t input(int64_t t, double x, double y, double yaw)
{
    sm_in_t in;
    memset(&in, 0, sizeof in);
    in.stamp.t_ns = t;
    in.pose = pose_at(t, x, y, yaw);
    return in;
}

/* The defaults without footprint clearing: these tests place points where
 * the robot stands (test_sm_footprint_clearing tests it). */
static void init_default(sm_state_t *s)
{
    sm_cfg_t cfg;
    sm_cfg_default(&cfg);
    cfg.footprint_length_m = cfg.footprint_width_m = 0.0f;
    assert_int_equal(sm_init(s, &cfg), LRV_OK);
}

static void init_no_decay(sm_state_t *s)
{
    sm_cfg_t cfg;
    sm_cfg_default(&cfg);
    cfg.footprint_length_m = cfg.footprint_width_m = 0.0f;
    cfg.near.decay_ns = cfg.far.decay_ns = SM_MAX_DECAY_NS;
    assert_int_equal(sm_init(s, &cfg), LRV_OK);
}

/* The cell of world (wx, wy) m in an output grid, -1 outside; *margin the
 * distance (m) to the cell's nearest edge. */
static int cell_of(const nav_grid_t *g, double wx, double wy, double *margin)
{
    const double c = g->cell_mm / 1000.0;
    const double fi = (wx - g->x0_mm / 1000.0) / c, fj = (wy - g->y0_mm / 1000.0) / c;
    const double i = floor(fi), j = floor(fj);
    if (margin) *margin = c * fmin(fmin(fi - i, 1.0 - (fi - i)), fmin(fj - j, 1.0 - (fj - j)));
    if (i < 0 || j < 0 || i >= g->n || j >= g->n) return -1;
    return (int)j * NAV_GRID_MAX_N + (int)i;
}

static int count_state(const nav_grid_t *g, int st)
{
    int n = 0;
    for (int j = 0; j < g->n; j++)
        for (int i = 0; i < g->n; i++) n += g->state[j * NAV_GRID_MAX_N + i] == st;
    return n;
}

static void check_grid_frame(const nav_grid_t *g, int cell_mm, int n, double x, double y)
{
    assert_int_equal(g->cell_mm, cell_mm);
    assert_int_equal(g->n, n);
    assert_int_equal(g->x0_mm % cell_mm, 0);
    assert_int_equal(g->y0_mm % cell_mm, 0);
    /* the robot is in cell (n / 2, n / 2) */
    const double xm = floor(x * 1000.0 + 0.5), ym = floor(y * 1000.0 + 0.5);
    assert_true(xm >= g->x0_mm + (n / 2) * cell_mm && xm < g->x0_mm + (n / 2 + 1) * cell_mm);
    assert_true(ym >= g->y0_mm + (n / 2) * cell_mm && ym < g->y0_mm + (n / 2 + 1) * cell_mm);
}

/* A point at a known world position and pose lands in the expected cell of
 * each grid: random poses (negative coordinates included) and points, two
 * obstacle points per cell (the fast loop's minimum), one message each. */
static void test_sm_placement(void **state)
{
    (void)state;
    g_rng = 0x5eedu;
    int checked = 0;
    for (int trial = 0; trial < 40; trial++) {
        init_default(&g_s);
        const double px = urand(-300.0, 300.0), py = urand(-300.0, 300.0), yaw = urand(-7.0, 7.0);
        const int64_t t = T0_NS + trial * MS;
        const lrv_vehicle_pose_t p = pose_at(t, px, py, yaw);
        /* a world point 0.5..4.5 m from the robot, away from cell edges in both grids */
        double wx, wy, m1, m2;
        static nav_grid_t probe;   /* the near grid's frame, from its definition */
        probe.cell_mm = 100;
        probe.n = 100;
        probe.x0_mm = (int64_t)(floor(floor(px * 1000.0 + 0.5) / 100.0) - 50) * 100;
        probe.y0_mm = (int64_t)(floor(floor(py * 1000.0 + 0.5) / 100.0) - 50) * 100;
        do {
            const double r = urand(0.5, 4.5), b = urand(-3.2, 3.2);
            double sb, cb;
            lrv_sincos_det(b, &sb, &cb);
            wx = px + r * cb;
            wy = py + r * sb;
            (void)cell_of(&probe, wx, wy, &m1);
        } while (m1 < 0.004);
        const nav_point_t pt = point_of_world(&p, wx, wy, NAV_PT_OBSTACLE);
        const nav_point_t two[2] = { pt, pt };
        fast_msg(0, &p, two, 2);
        sm_in_t in = input(t, px, py, yaw);
        in.fast[0] = &g_f[0];
        lrv_heap_guard_arm();
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(lrv_heap_guard_disarm(), 0);
        assert_int_equal(g_out.msg_status[0], SM_MSG_USED);
        assert_int_equal(g_out.n_used, 1);
        check_grid_frame(&g_out.near, 100, 100, px, py);
        check_grid_frame(&g_out.far, 200, 120, px, py);
        const int cn = cell_of(&g_out.near, wx, wy, &m1), cf = cell_of(&g_out.far, wx, wy, &m2);
        assert_true(cn >= 0 && cf >= 0);
        assert_int_equal(g_out.n_near, 2);
        assert_int_equal(g_out.n_far, 2);
        assert_int_equal(g_out.near.state[cn], NAV_CELL_OBSTACLE);
        assert_int_equal(count_state(&g_out.near, NAV_CELL_OBSTACLE), 1);
        assert_int_equal(count_state(&g_out.near, NAV_CELL_FREE), 0);
        /* the fast loop's obstacles do not mark the far grid (cfg far.marking) */
        assert_int_equal(count_state(&g_out.far, NAV_CELL_OBSTACLE), 0);
        /* the same point from the slow loop's stereo does, in its 20 cm cell */
        slow_msg(0, &p, &pt, 1);
        in.fast[0] = NULL;
        in.slow[0] = &g_sl[0];
        in.stamp.t_ns = t + 1;
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(g_out.msg_status[2], SM_MSG_USED);
        if (m2 > 0.004) {
            assert_int_equal(g_out.far.state[cf], NAV_CELL_OBSTACLE);
            checked++;
        }
        assert_int_equal(count_state(&g_out.far, NAV_CELL_OBSTACLE), 1);
        /* beyond the map's side nothing is set */
        for (int c = g_out.near.n; c < NAV_GRID_MAX_N; c++) assert_int_equal(g_out.near.state[c], NAV_CELL_UNKNOWN);
    }
    assert_true(checked > 30);

    /* pitch and roll: (x, 0, h) seen pitched by p lands at x cos p + h sin p ahead (yaw 0) */
    init_default(&g_s);
    lrv_vehicle_pose_t p = pose_at(T0_NS, 10.02, -3.03, 0.0);
    p.att_rad[1] = 0.3f;   /* nose down, as R = Rz Ry Rx says for a positive pitch */
    const nav_point_t tilt[2] = { { 3000, 0, 1000, NAV_PT_OBSTACLE, 0 }, { 3000, 0, 1000, NAV_PT_OBSTACLE, 0 } };
    fast_msg(0, &p, tilt, 2);
    sm_in_t in = input(T0_NS, 10.02, -3.03, 0.0);
    in.fast[0] = &g_f[0];
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    double sp, cp;
    lrv_sincos_det((double)0.3f, &sp, &cp);
    const int c = cell_of(&g_out.near, 10.02 + 3.0 * cp + 1.0 * sp, -3.03, NULL);
    assert_true(c >= 0);
    assert_int_equal(g_out.near.state[c], NAV_CELL_OBSTACLE);
    assert_int_equal(count_state(&g_out.near, NAV_CELL_OBSTACLE), 1);

    /* the slow loop's points feed the far grid only, one obstacle point suffices */
    init_default(&g_s);
    p = pose_at(T0_NS, 0.0, 0.0, 0.0);
    const nav_point_t one[1] = { { 7050, -2050, 500, NAV_PT_OBSTACLE, 0 } };
    slow_msg(1, &p, one, 1);
    in = input(T0_NS, 0.0, 0.0, 0.0);
    in.slow[1] = &g_sl[1];
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.msg_status[3], SM_MSG_USED);
    assert_int_equal(g_out.n_near, 0);
    assert_int_equal(g_out.n_far, 1);
    assert_int_equal(count_state(&g_out.near, NAV_CELL_UNKNOWN), 100 * 100);
    const int cs = cell_of(&g_out.far, 7.05, -2.05, NULL);
    assert_int_equal(g_out.far.state[cs], NAV_CELL_OBSTACLE);
    assert_int_equal(g_out.far.state[cs], NAV_CELL_OBSTACLE);
    assert_int_equal(cs, (60 + 35) + (60 - 11) * NAV_GRID_MAX_N);   /* x0 = -12 m: 7.05 m is column 95 */
}

/* A random pattern of evidence, then moves of whole and fractional cells:
 * world-fixed content stays in place, what leaves the square is lost, what
 * enters is unknown.  Decay is off (one tick per hour). */
static void fill_random(sm_state_t *s, int64_t t, double x, double y)
{
    static nav_point_t pts[6000];
    const lrv_vehicle_pose_t p = pose_at(t, x, y, 0.3);
    int n = 0;
    for (int k = 0; k < 3000; k++) {
        const double wx = x + urand(-4.9, 4.9), wy = y + urand(-4.9, 4.9);
        const int kind = rnd() & 1 ? NAV_PT_OBSTACLE : NAV_PT_GROUND;
        pts[n] = point_of_world(&p, wx, wy, kind);
        pts[n + 1] = pts[n];
        n += 2;
    }
    fast_msg(0, &p, pts, n);
    sm_in_t in = input(t, x, y, 0.3);
    in.fast[0] = &g_f[0];
    assert_int_equal(sm_step(s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.msg_status[0], SM_MSG_USED);
}

static void test_sm_scroll(void **state)
{
    (void)state;
    g_rng = 0xabcdu;
    init_no_decay(&g_s);
    double x = 20.04, y = -7.33;
    int64_t t = T0_NS;
    fill_random(&g_s, t, x, y);
    static const double moves[][2] = { { 0.26, 0.0 }, { 0.0, -0.91 }, { -1.37, 0.55 }, { 0.04, 0.03 }, { 3.3, 2.2 },
                                       { -4.8, -4.9 }, { 6.0, 0.0 }, { -13.0, 0.5 } };
    for (size_t k = 0; k < sizeof moves / sizeof moves[0]; k++) {
        assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_NEAR, g_e, sizeof g_e / sizeof g_e[0]), LRV_OK);
        assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_FAR, g_e2, sizeof g_e2 / sizeof g_e2[0]), LRV_OK);
        static nav_grid_t before_near, before_far;
        before_near = g_out.near;
        before_far = g_out.far;
        x += moves[k][0];
        y += moves[k][1];
        t += MS;
        sm_in_t in = input(t, x, y, -1.0 + 0.5 * (double)k);   /* the heading does not matter */
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        for (int grid = 0; grid < 2; grid++) {
            const nav_grid_t *a = grid ? &before_far : &before_near, *b = grid ? &g_out.far : &g_out.near;
            const int16_t *ea = grid ? g_e2 : g_e;
            static int16_t eb[NAV_GRID_MAX_N * NAV_GRID_MAX_N];
            assert_int_equal(sm_evidence_copy(&g_s, grid, eb, sizeof eb / sizeof eb[0]), LRV_OK);
            const int n = b->n, c = b->cell_mm;
            check_grid_frame(b, c, n, x, y);
            const int64_t sx = (b->x0_mm - a->x0_mm) / c, sy = (b->y0_mm - a->y0_mm) / c;
            int kept = 0, lost = 0;
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++) {
                    const int64_t oi = i + sx, oj = j + sy;   /* the same world cell before */
                    const int inside = oi >= 0 && oj >= 0 && oi < n && oj < n;
                    const int16_t want = inside ? ea[oj * n + oi] : 0;
                    assert_int_equal(eb[j * n + i], want);
                    assert_int_equal(b->state[j * NAV_GRID_MAX_N + i],
                                     inside ? a->state[oj * NAV_GRID_MAX_N + oi] : NAV_CELL_UNKNOWN);
                    kept += inside && want != 0;
                }
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++) {
                    const int64_t ni = i - sx, nj = j - sy;
                    lost += ea[j * n + i] != 0 && !(ni >= 0 && nj >= 0 && ni < n && nj < n);
                }
            if (k == 0 && grid == 0) assert_true(kept > 1000);
            if (k == 6 && grid == 0) assert_true(lost > 0);
        }
    }
    /* after the last moves (6 m east, then 13 m west) the near grid lost everything it had */
    assert_int_equal(count_state(&g_out.near, NAV_CELL_UNKNOWN), 100 * 100);
    assert_int_equal(count_state(&g_out.far, NAV_CELL_UNKNOWN) < 120 * 120, 1);
    /* and coming back does not bring it back */
    x += 13.0;
    t += MS;
    sm_in_t in = input(t, x, y, 0.0);
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(count_state(&g_out.near, NAV_CELL_UNKNOWN), 100 * 100);
}

/* Decay: evidence moves one unit toward 0 per 150 ms tick of the step clock
 * counted from the first step, whatever the step pattern. */
static void observe_once(sm_state_t *s, int64_t t, int kind, int times)
{
    for (int k = 0; k < times; k++) {
        const lrv_vehicle_pose_t p = pose_at(t + k * MS, 0.0, 0.0, 0.0);
        const nav_point_t pts[2] = { { 2050, 1050, 0, (uint8_t)kind, 0 }, { 2050, 1050, 0, (uint8_t)kind, 0 } };
        fast_msg(0, &p, pts, 2);
        sm_in_t in = input(t + k * MS, 0.0, 0.0, 0.0);
        in.fast[0] = &g_f[0];
        assert_int_equal(sm_step(s, &in, &g_out), LRV_OK);
        assert_int_equal(g_out.msg_status[0], SM_MSG_USED);
    }
}

static int16_t evidence_at(const sm_state_t *s, int *st)
{
    assert_int_equal(sm_evidence_copy(s, SM_GRID_NEAR, g_e, sizeof g_e / sizeof g_e[0]), LRV_OK);
    const int c = (50 + 10) * 100 + 50 + 20;   /* (2.05, 1.05) m from a robot at the origin */
    *st = g_out.near.state[(50 + 10) * NAV_GRID_MAX_N + 50 + 20];
    return g_e[c];
}

static void quiet_step(sm_state_t *s, int64_t t)
{
    sm_in_t in = input(t, 0.0, 0.0, 0.0);
    assert_int_equal(sm_step(s, &in, &g_out), LRV_OK);
}

static void test_sm_decay(void **state)
{
    (void)state;
    const int64_t tick = 150 * MS;
    int st;
    /* one obstacle observation: 48, an obstacle until it falls below 32 after 17 ticks (2.55 s) */
    init_default(&g_s);
    observe_once(&g_s, T0_NS, NAV_PT_OBSTACLE, 1);
    assert_int_equal(evidence_at(&g_s, &st), 48);
    assert_int_equal(st, NAV_CELL_OBSTACLE);
    quiet_step(&g_s, T0_NS + 16 * tick + tick - 1);
    assert_int_equal(evidence_at(&g_s, &st), 32);
    assert_int_equal(st, NAV_CELL_OBSTACLE);
    quiet_step(&g_s, T0_NS + 17 * tick);
    assert_int_equal(evidence_at(&g_s, &st), 31);
    assert_int_equal(st, NAV_CELL_UNKNOWN);
    quiet_step(&g_s, T0_NS + 60 * tick);
    assert_int_equal(evidence_at(&g_s, &st), 0);
    /* the same evidence with 10 ms steps: ticks are of the clock, not of steps */
    init_default(&g_s2);
    observe_once(&g_s2, T0_NS, NAV_PT_OBSTACLE, 1);
    for (int64_t t = T0_NS + 10 * MS; t <= T0_NS + 17 * tick; t += 10 * MS) quiet_step(&g_s2, t);
    assert_int_equal(evidence_at(&g_s2, &st), 31);
    /* saturated (three observations 1 ms apart): an obstacle for 64 ticks, 9.6 s; unknown at 65 (9.75 s) */
    init_default(&g_s);
    observe_once(&g_s, T0_NS, NAV_PT_OBSTACLE, 3);
    assert_int_equal(evidence_at(&g_s, &st), 96);
    quiet_step(&g_s, T0_NS + 65 * tick - 1);
    assert_int_equal(evidence_at(&g_s, &st), 32);
    assert_int_equal(st, NAV_CELL_OBSTACLE);
    quiet_step(&g_s, T0_NS + 65 * tick);
    assert_int_equal(evidence_at(&g_s, &st), 31);
    assert_int_equal(st, NAV_CELL_UNKNOWN);
    /* free ground saturated (six free observations): free for 80 ticks, unknown at 81 (12.15 s) */
    init_default(&g_s);
    observe_once(&g_s, T0_NS, NAV_PT_GROUND, 6);
    assert_int_equal(evidence_at(&g_s, &st), -96);
    assert_int_equal(st, NAV_CELL_FREE);
    quiet_step(&g_s, T0_NS + 81 * tick - 1);
    assert_int_equal(evidence_at(&g_s, &st), -16);
    assert_int_equal(st, NAV_CELL_FREE);
    quiet_step(&g_s, T0_NS + 81 * tick);
    assert_int_equal(evidence_at(&g_s, &st), -15);
    assert_int_equal(st, NAV_CELL_UNKNOWN);
    /* a gap of an hour: everything gone, no overflow */
    quiet_step(&g_s, T0_NS + INT64_C(3600000000000));
    assert_int_equal(evidence_at(&g_s, &st), 0);
}

/* Clear-on-free: a saturated obstacle seen free again is an obstacle for 4
 * free observations, unknown after the 5th and 6th, free after the 7th;
 * saturated free ground needs 3 obstacle observations.  One obstacle point
 * among ground points is not an obstacle observation of the fast loop (2
 * needed), nor a free one unless free_max_obstacle_points allows it. */
static void test_sm_clear_on_free(void **state)
{
    (void)state;
    int st;
    init_no_decay(&g_s);
    observe_once(&g_s, T0_NS, NAV_PT_OBSTACLE, 3);
    assert_int_equal(evidence_at(&g_s, &st), 96);
    static const int want_e[7] = { 80, 64, 48, 32, 16, 0, -16 };
    static const int want_st[7] = { NAV_CELL_OBSTACLE, NAV_CELL_OBSTACLE, NAV_CELL_OBSTACLE, NAV_CELL_OBSTACLE,
                                    NAV_CELL_UNKNOWN, NAV_CELL_UNKNOWN, NAV_CELL_FREE };
    for (int k = 0; k < 7; k++) {
        observe_once(&g_s, T0_NS + (10 + k) * 100 * MS, NAV_PT_GROUND, 1);
        assert_int_equal(evidence_at(&g_s, &st), want_e[k]);
        assert_int_equal(st, want_st[k]);
    }
    observe_once(&g_s, T0_NS + 20 * 100 * MS, NAV_PT_GROUND, 10);
    assert_int_equal(evidence_at(&g_s, &st), -96);
    observe_once(&g_s, T0_NS + 30 * 100 * MS, NAV_PT_OBSTACLE, 2);
    assert_int_equal(evidence_at(&g_s, &st), 0);
    assert_int_equal(st, NAV_CELL_UNKNOWN);
    observe_once(&g_s, T0_NS + 31 * 100 * MS, NAV_PT_OBSTACLE, 1);
    assert_int_equal(evidence_at(&g_s, &st), 48);
    assert_int_equal(st, NAV_CELL_OBSTACLE);
    /* one obstacle point and two ground points in a fresh cell: no observation by default, a free one
     * with free_max_obstacle_points 1 */
    for (int free_max = 0; free_max <= 1; free_max++) {
        sm_cfg_t cfg;
        sm_cfg_default(&cfg);
        cfg.free_max_obstacle_points = free_max;
        assert_int_equal(sm_init(&g_s, &cfg), LRV_OK);
        const lrv_vehicle_pose_t p = pose_at(T0_NS, 0.0, 0.0, 0.0);
        const nav_point_t pts[4] = { { 2050, 1050, 400, NAV_PT_OBSTACLE, 0 }, { 2060, 1060, 0, NAV_PT_GROUND, 0 },
                                     { 2070, 1070, 0, NAV_PT_GROUND, 0 }, { 2080, 1080, 0, 7, 0 } };
        fast_msg(0, &p, pts, 4);
        sm_in_t in = input(T0_NS, 0.0, 0.0, 0.0);
        in.fast[0] = &g_f[0];
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(evidence_at(&g_s, &st), free_max ? -16 : 0);
        assert_int_equal(st, free_max ? NAV_CELL_FREE : NAV_CELL_UNKNOWN);
        assert_int_equal(g_out.n_ignored, 1);   /* the point of kind 7 */
        assert_int_equal(g_out.n_near, 3);
    }
}

/* A full turn in place changes nothing: the map is world aligned.  The
 * same world points seen at any heading land in the same cells, and turning
 * without new messages leaves every cell as it was. */
static void test_sm_turn_in_place(void **state)
{
    (void)state;
    g_rng = 0x7777u;
    static nav_point_t pts[2][800];
    double wxy[400][2];
    for (int k = 0; k < 400; k++) {   /* world points at least 2 cm from any 10 cm cell edge */
        wxy[k][0] = 0.1 * (double)(int)urand(-44.0, 49.0) + 0.05 + urand(-0.03, 0.03);
        wxy[k][1] = 0.1 * (double)(int)urand(-49.0, 44.0) + 0.05 + urand(-0.03, 0.03);
    }
    init_default(&g_s);
    init_default(&g_s2);
    for (int step = 0; step <= 36; step++) {
        const int64_t t = T0_NS + step * 100 * MS;
        const double yaw = step * (2.0 * 3.14159265358979323846 / 36.0);
        const lrv_vehicle_pose_t pa = pose_at(t, 0.31, -0.12, 0.0), pb = pose_at(t, 0.31, -0.12, yaw);
        for (int k = 0; k < 400; k++) {
            const int kind = k % 3 == 0 ? NAV_PT_OBSTACLE : NAV_PT_GROUND;
            pts[0][2 * k] = pts[0][2 * k + 1] = point_of_world(&pa, wxy[k][0], wxy[k][1], kind);
            pts[1][2 * k] = pts[1][2 * k + 1] = point_of_world(&pb, wxy[k][0], wxy[k][1], kind);
        }
        sm_in_t ia = input(t, 0.31, -0.12, 0.0), ib = input(t, 0.31, -0.12, yaw);
        if (step < 3) {   /* three frames of messages, then a turn without any */
            fast_msg(0, &pa, pts[0], 800);
            ia.fast[0] = &g_f[0];
            assert_int_equal(sm_step(&g_s, &ia, &g_out), LRV_OK);
            fast_msg(0, &pb, pts[1], 800);
            ib.fast[0] = &g_f[0];
            assert_int_equal(sm_step(&g_s2, &ib, &g_out2), LRV_OK);
        } else {
            assert_int_equal(sm_step(&g_s, &ia, &g_out), LRV_OK);
            assert_int_equal(sm_step(&g_s2, &ib, &g_out2), LRV_OK);
        }
        assert_memory_equal(&g_out.near, &g_out2.near, sizeof g_out.near);
        assert_memory_equal(&g_out.far, &g_out2.far, sizeof g_out.far);
    }
    assert_true(count_state(&g_out.near, NAV_CELL_OBSTACLE) > 50);
    assert_true(count_state(&g_out.near, NAV_CELL_FREE) > 100);
}

/* Message bookkeeping: each message once, capture order, the skip reasons. */
static void test_sm_messages(void **state)
{
    (void)state;
    int st;
    init_no_decay(&g_s);
    const int64_t t = T0_NS;
    const lrv_vehicle_pose_t p = pose_at(t, 0.0, 0.0, 0.0);
    const nav_point_t ob[2] = { { 2050, 1050, 400, NAV_PT_OBSTACLE, 0 }, { 2050, 1050, 400, NAV_PT_OBSTACLE, 0 } };
    fast_msg(0, &p, ob, 2);
    sm_in_t in = input(t, 0.0, 0.0, 0.0);
    in.fast[0] = &g_f[0];
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(evidence_at(&g_s, &st), 48);
    /* the same message again, ten times: integrated once */
    for (int k = 1; k <= 10; k++) {
        in.stamp.t_ns = t + k * 10 * MS;
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(g_out.msg_status[0], SM_MSG_REPEAT);
        assert_int_equal(g_out.n_used, 0);
    }
    assert_int_equal(evidence_at(&g_s, &st), 48);
    /* capture order: from saturated obstacle, fast[1] (obstacle, older) then fast[0] (free, newer) gives 80;
     * slot order would give 96 */
    observe_once(&g_s, t + 200 * MS, NAV_PT_OBSTACLE, 2);
    assert_int_equal(evidence_at(&g_s, &st), 96);
    const nav_point_t gr[2] = { { 2050, 1050, 0, NAV_PT_GROUND, 0 }, { 2050, 1050, 0, NAV_PT_GROUND, 0 } };
    const lrv_vehicle_pose_t p_new = pose_at(t + 300 * MS, 0.0, 0.0, 0.0), p_old = pose_at(t + 290 * MS, 0, 0, 0);
    fast_msg(0, &p_new, gr, 2);
    fast_msg(1, &p_old, ob, 2);
    in = input(t + 310 * MS, 0.0, 0.0, 0.0);
    in.fast[0] = &g_f[0];
    in.fast[1] = &g_f[1];
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_used, 2);
    assert_int_equal(evidence_at(&g_s, &st), 80);
    /* skip reasons, one per slot; none changes the map */
    const lrv_vehicle_pose_t p_future = pose_at(t + 500 * MS, 0, 0, 0), p_stale = pose_at(t + 400 * MS - 1500 * MS - 1, 0, 0, 0);
    lrv_vehicle_pose_t p_bad = pose_at(t + 390 * MS, 0, 0, 0);
    p_bad.pos_m[1] = NAN;
    fast_msg(0, &p_future, ob, 2);
    fast_msg(1, &p_bad, ob, 2);
    slow_msg(0, &p_stale, ob, 2);
    slow_msg(1, &p_old, ob, 2);
    g_sl[1].stamp.t_ns = t + 395 * MS;
    g_sl[1].n_stereo = SL_MAX_STEREO + 1;
    in = input(t + 400 * MS, 0.0, 0.0, 0.0);
    in.fast[0] = &g_f[0];
    in.fast[1] = &g_f[1];
    in.slow[0] = &g_sl[0];
    in.slow[1] = &g_sl[1];
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.msg_status[0], SM_MSG_FUTURE);
    assert_int_equal(g_out.msg_status[1], SM_MSG_BAD_POSE);
    assert_int_equal(g_out.msg_status[2], SM_MSG_STALE);
    assert_int_equal(g_out.msg_status[3], SM_MSG_BAD_SIZE);
    assert_int_equal(g_out.n_used, 0);
    assert_int_equal(evidence_at(&g_s, &st), 80);
    /* a stale fast message: older than 500 ms; exactly 500 ms is still used */
    const lrv_vehicle_pose_t p_late = pose_at(t + 900 * MS - 500 * MS - 1, 0, 0, 0);
    fast_msg(0, &p_late, ob, 2);
    in = input(t + 900 * MS, 0.0, 0.0, 0.0);
    in.fast[0] = &g_f[0];
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.msg_status[0], SM_MSG_STALE);
    g_f[0].stamp.t_ns = t + 1000 * MS - 500 * MS;
    g_f[0].pose.valid = 0;
    in.stamp.t_ns = t + 1000 * MS;
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.msg_status[0], SM_MSG_BAD_POSE);
    g_f[0].pose.valid = 1;
    g_f[0].n_points = -1;
    in.stamp.t_ns = t + 1001 * MS;
    g_f[0].stamp.t_ns = t + 1001 * MS - 500 * MS;
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.msg_status[0], SM_MSG_BAD_SIZE);
    g_f[0].n_points = 2;
    in.stamp.t_ns = t + 1002 * MS;
    g_f[0].stamp.t_ns = t + 1002 * MS - 500 * MS;
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.msg_status[0], SM_MSG_USED);
    assert_int_equal(evidence_at(&g_s, &st), 96);
    assert_int_equal(g_out.msg_status[1], SM_MSG_NONE);
}

static void test_sm_bad_input(void **state)
{
    (void)state;
    sm_cfg_t cfg;
    sm_cfg_default(&cfg);
    assert_null(sm_cfg_check(&cfg));
    assert_string_equal(sm_cfg_check(NULL), "cfg");
    assert_int_equal(sm_init(NULL, &cfg), LRV_ERR_ARG);
    assert_int_equal(sm_init(&g_s, NULL), LRV_ERR_ARG);
    static const char *const fields[] = { "near.e_max", "near.hit", "near.miss", "near.obstacle_at", "near.free_at",
                                          "near.sources", "near.decay_ns", "far.marking", "far.e_max", "far.hit", "far.decay_ns",
                                          "fast_min_obstacle_points", "slow_min_obstacle_points", "fast_max_age_ns",
                                          "slow_max_age_ns", "period_ns", "free_max_obstacle_points",
                                          "free_max_obstacle_points", "footprint_length_m", "footprint_width_m",
                                          "footprint_length_m" };
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
        sm_cfg_default(&cfg);
        switch (k) {
        case 0: cfg.near.e_max = 40000; break;
        case 1: cfg.near.hit = cfg.near.e_max + 1; break;
        case 2: cfg.near.miss = 0; break;
        case 3: cfg.near.obstacle_at = 0; break;
        case 4: cfg.near.free_at = 97; break;
        case 5: cfg.near.sources = 4; break;
        case 6: cfg.near.decay_ns = 999999; break;
        case 7: cfg.far.sources = SM_SRC_FAST; break;   /* marks from a source it is not fed */
        case 8: cfg.far.e_max = 0; break;
        case 9: cfg.far.hit = 0; break;
        case 10: cfg.far.decay_ns = SM_MAX_DECAY_NS + 1; break;
        case 11: cfg.fast_min_obstacle_points = 0; break;
        case 12: cfg.slow_min_obstacle_points = 1001; break;
        case 13: cfg.fast_max_age_ns = -1; break;
        case 14: cfg.slow_max_age_ns = SM_MAX_AGE_NS + 1; break;
        case 15: cfg.period_ns = -1; break;
        case 16: cfg.free_max_obstacle_points = -1; break;
        case 17: cfg.free_max_obstacle_points = 1001; break;
        case 18: cfg.footprint_length_m = -0.1f; break;
        case 19: cfg.footprint_width_m = 5.5f; break;
        default: cfg.footprint_length_m = NAN; break;
        }
        assert_string_equal(sm_cfg_check(&cfg), fields[k]);
        assert_int_equal(sm_init(&g_s, &cfg), LRV_ERR_RANGE);
        assert_int_equal(g_s.ready, 0);
    }
    sm_in_t in = input(T0_NS, 1.0, 2.0, 0.5);
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_ERR_STATE);
    assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_NEAR, g_e, sizeof g_e / sizeof g_e[0]), LRV_ERR_STATE);
    init_default(&g_s);
    assert_int_equal(sm_step(NULL, &in, &g_out), LRV_ERR_ARG);
    assert_int_equal(sm_step(&g_s, NULL, &g_out), LRV_ERR_ARG);
    assert_int_equal(sm_step(&g_s, &in, NULL), LRV_ERR_ARG);
    /* poses that cannot centre the maps */
    static const int bad_pose[] = { 0, 1, 2, 3, 4 };
    for (size_t k = 0; k < sizeof bad_pose / sizeof bad_pose[0]; k++) {
        in = input(T0_NS, 1.0, 2.0, 0.5);
        switch (k) {
        case 0: in.pose.valid = 0; break;
        case 1: in.pose.pos_m[0] = NAN; break;
        case 2: in.pose.pos_m[1] = 2.0e6; break;
        case 3: in.pose.att_rad[2] = INFINITY; break;
        default: in.pose.att_rad[0] = 2000.0f; break;
        }
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    }
    lrv_telemetry_t tel;
    assert_int_equal(sm_telemetry(&g_s, &tel), LRV_OK);
    assert_int_equal(tel.steps, 0);
    /* time runs forward */
    in = input(T0_NS, 1.0, 2.0, 0.5);
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    g_out.n_used = -5;
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    in.stamp.t_ns = INT64_MIN;
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    assert_int_equal(g_out.n_used, -5);   /* out untouched */
    assert_int_equal(sm_telemetry(&g_s, &tel), LRV_OK);
    assert_int_equal(tel.steps, 1);
    assert_int_equal(tel.assert_failures, 0);
    assert_int_equal(sm_telemetry(NULL, &tel), LRV_ERR_ARG);
    assert_int_equal(sm_telemetry(&g_s, NULL), LRV_ERR_ARG);
    assert_int_equal(sm_evidence_copy(NULL, SM_GRID_NEAR, g_e, 10000), LRV_ERR_ARG);
    assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_NEAR, NULL, 10000), LRV_ERR_ARG);
    assert_int_equal(sm_evidence_copy(&g_s, 2, g_e, 10000), LRV_ERR_RANGE);
    assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_NEAR, g_e, 9999), LRV_ERR_SIZE);
    assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_NEAR, g_e, 10000), LRV_OK);
    assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_FAR, g_e, 14399), LRV_ERR_SIZE);
    /* extreme but valid: far from the origin, times near the int64 ends */
    init_default(&g_s);
    in = input(INT64_MIN + 1, -999999.99, 999999.99, -900.0);
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    check_grid_frame(&g_out.near, 100, 100, -999999.99, 999999.99);
    in.stamp.t_ns = INT64_MAX;
    assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(count_state(&g_out.far, NAV_CELL_UNKNOWN), 120 * 120);
}

/* Footprint clearing: obstacles seen from 2 m back, then the robot stands on
 * one of them: the cells whose centres lie under its 1.0 x 0.7 m body (yawed
 * 30 degrees) are free in both grids, one 0.30 m ahead of its front is not;
 * with clearing off the cell under it stays an obstacle. */
static void test_sm_footprint_clearing(void **state)
{
    (void)state;
    const double yaw = 0.5235987755982988, x = 3.0, y = -2.0;
    double sy, cy;
    lrv_sincos_det(yaw, &sy, &cy);
    /* body-frame (forward, left) m at the final pose -> world */
#define W_OF(f, l) x + (f) * cy - (l) * sy, y + (f) * sy + (l) * cy
    const double in_w[2] = { W_OF(0.20, 0.10) }, out_w[2] = { W_OF(0.80, 0.0) }, far_w[2] = { W_OF(2.5, -0.5) };
#undef W_OF
    for (int on = 0; on <= 1; on++) {
        sm_cfg_t cfg;
        sm_cfg_default(&cfg);
        assert_true(cfg.footprint_length_m == 1.0f && cfg.footprint_width_m == 0.7f);
        if (!on) cfg.footprint_length_m = cfg.footprint_width_m = 0.0f;
        cfg.near.decay_ns = cfg.far.decay_ns = SM_MAX_DECAY_NS;
        assert_int_equal(sm_init(&g_s, &cfg), LRV_OK);
        /* step 1: seen from 2 m behind the final pose */
        const double bx = x - 2.0 * cy, by = y - 2.0 * sy;
        const lrv_vehicle_pose_t pb = pose_at(T0_NS, bx, by, yaw);
        nav_point_t pts[6];
        pts[0] = pts[1] = point_of_world(&pb, in_w[0], in_w[1], NAV_PT_OBSTACLE);
        pts[2] = pts[3] = point_of_world(&pb, out_w[0], out_w[1], NAV_PT_OBSTACLE);
        pts[4] = pts[5] = point_of_world(&pb, far_w[0], far_w[1], NAV_PT_OBSTACLE);
        fast_msg(0, &pb, pts, 6);
        slow_msg(0, &pb, pts, 6);      /* the far grid's obstacles come from the slow loop */
        sm_in_t in = input(T0_NS, bx, by, yaw);
        in.fast[0] = &g_f[0];
        in.slow[0] = &g_sl[0];
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        for (int g = 0; g < 2; g++) {
            const nav_grid_t *gr = g ? &g_out.far : &g_out.near;
            assert_int_equal(gr->state[cell_of(gr, in_w[0], in_w[1], NULL)], NAV_CELL_OBSTACLE);
            assert_int_equal(gr->state[cell_of(gr, out_w[0], out_w[1], NULL)], NAV_CELL_OBSTACLE);
        }
        /* step 2: the robot at the final pose, no new message */
        in = input(T0_NS + 100 * MS, x, y, yaw);
        lrv_heap_guard_arm();
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(lrv_heap_guard_disarm(), 0);
        for (int g = 0; g < 2; g++) {
            const nav_grid_t *gr = g ? &g_out.far : &g_out.near;
            assert_int_equal(gr->state[cell_of(gr, in_w[0], in_w[1], NULL)], on ? NAV_CELL_FREE : NAV_CELL_OBSTACLE);
            assert_int_equal(gr->state[cell_of(gr, out_w[0], out_w[1], NULL)], NAV_CELL_OBSTACLE);
            assert_int_equal(gr->state[cell_of(gr, far_w[0], far_w[1], NULL)], NAV_CELL_OBSTACLE);
            /* every free cell is under the body now or at step 1; with clearing on, every cell whose
             * centre is under it now is free */
            int under = 0;
            for (int j = 0; j < gr->n; j++)
                for (int i = 0; i < gr->n; i++) {
                    const double c = gr->cell_mm / 1000.0;
                    const double dx = gr->x0_mm / 1000.0 + (i + 0.5) * c - x, dy = gr->y0_mm / 1000.0 + (j + 0.5) * c - y;
                    const double f = dx * cy + dy * sy, l = dy * cy - dx * sy;
                    const double hw = 0.5 * (double)0.7f;   /* the module's half-width */
                    if (fabs(fabs(f) - 0.5) < 1e-6 || fabs(fabs(l) - hw) < 1e-6) continue;   /* on the edge */
                    const int is_under = fabs(f) <= 0.5 && fabs(l) <= hw;
                    const int st = gr->state[j * NAV_GRID_MAX_N + i];
                    under += is_under;
                    const int under_b = fabs(f + 2.0) <= 0.5 + 1e-6 && fabs(l) <= hw + 1e-6;   /* step 1's pose */
                    if (st == NAV_CELL_FREE) assert_true(is_under || (on && under_b));
                    if (on && is_under) assert_int_equal(st, NAV_CELL_FREE);
                }
            assert_true(under >= (g ? 12 : 60));   /* 0.7 m^2: ~70 near cells, ~17 far ones */
            if (!on) assert_int_equal(count_state(gr, NAV_CELL_FREE), 0);
        }
    }
}

/* Golden hash: 30 steps of a robot driving a curve at 1 m/s with two eyes'
 * fast messages every step and slow ones every fifth (the same on x86-64,
 * aarch64 and i686). */
static void test_sm_golden(void **state)
{
    (void)state;
    g_rng = 0x60142u;
    init_default(&g_s);
    static nav_point_t pts[3000];
    uint32_t h = 2166136261u;
    double x = 3.7, y = -1.9, yaw = 0.4;
    for (int step = 0; step < 30; step++) {
        const int64_t t = T0_NS + step * 100 * MS;
        const lrv_vehicle_pose_t p = pose_at(t, x, y, yaw);
        sm_in_t in = input(t, x, y, yaw);
        for (int eye = 0; eye < 2; eye++) {
            for (int k = 0; k < 3000; k++) {
                pts[k].x_mm = (int16_t)(rnd() % 5000);
                pts[k].y_mm = (int16_t)((int)(rnd() % 6000) - 3000);
                pts[k].h_mm = (int16_t)((int)(rnd() % 2000) - 500);
                pts[k].kind = (uint8_t)((pts[k].y_mm > 1000 && pts[k].x_mm > 3000) || rnd() % 50 == 0);
                pts[k].reserved = 0;
            }
            fast_msg(eye, &p, pts, 3000);
            in.fast[eye] = &g_f[eye];
            if (step % 5 == 0) {
                for (int k = 0; k < 2000; k++) {
                    pts[k].x_mm = (int16_t)(4000 + rnd() % 8000);
                    pts[k].y_mm = (int16_t)((int)(rnd() % 8000) - 4000);
                    pts[k].kind = (uint8_t)(rnd() % 4 == 0);
                }
                slow_msg(eye, &p, pts, 2000);
            }
            in.slow[eye] = &g_sl[eye];
        }
        lrv_heap_guard_arm();
        assert_int_equal(sm_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(lrv_heap_guard_disarm(), 0);
        assert_int_equal(g_out.msg_status[0], SM_MSG_USED);
        assert_int_equal(g_out.msg_status[2], step % 5 == 0 ? SM_MSG_USED : SM_MSG_REPEAT);
        h = lrv_test_fnv1a(h, &g_out.near, sizeof g_out.near);
        h = lrv_test_fnv1a(h, &g_out.far, sizeof g_out.far);
        h = lrv_test_fnv1a(h, g_out.msg_status, sizeof g_out.msg_status);
        h = lrv_test_fnv1a(h, &g_out.n_near, 3 * sizeof(int32_t));
        double sy, cy;
        lrv_sincos_det(yaw, &sy, &cy);
        x += 0.1 * cy;
        y += 0.1 * sy;
        yaw += 0.05;
    }
    assert_int_equal(sm_evidence_copy(&g_s, SM_GRID_FAR, g_e, sizeof g_e / sizeof g_e[0]), LRV_OK);
    h = lrv_test_fnv1a(h, g_e, 120 * 120 * sizeof g_e[0]);
    print_message("golden: near %d obstacle %d free, far %d obstacle %d free, hash 0x%08x\n",
                  count_state(&g_out.near, NAV_CELL_OBSTACLE), count_state(&g_out.near, NAV_CELL_FREE),
                  count_state(&g_out.far, NAV_CELL_OBSTACLE), count_state(&g_out.far, NAV_CELL_FREE), h);
    assert_int_equal(h, 0xec800f4du);   /* since far.marking: the fast loop no longer marks the far grid */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sm_bad_input),
        cmocka_unit_test(test_sm_placement),
        cmocka_unit_test(test_sm_scroll),
        cmocka_unit_test(test_sm_decay),
        cmocka_unit_test(test_sm_clear_on_free),
        cmocka_unit_test(test_sm_turn_in_place),
        cmocka_unit_test(test_sm_messages),
        cmocka_unit_test(test_sm_footprint_clearing),
        cmocka_unit_test(test_sm_golden),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
