/* test_hpolar.c - the h-polar map module (src/hpolar.h): a point at a known
 * range and bearing lands in its cell with the documented weight; a turn
 * in place moves nothing; a translation moves a histogram to the cell at the
 * same world position, and a hundred small moves do not drag far evidence
 * along; merging; decay; long range off; the slots' time rules; fusion of
 * hand-made short-range grids and the grid adapter; bad input changing
 * nothing; the heap guard; a golden hash. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <math.h>

#include "hpolar.h"
#include "lrv_heap_guard.h"
#include "lrv_math.h"
#include "lrv_test_maps.h"
#include "lrv_test_paths.h"
#include "pyramid.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MS INT64_C(1000000)

static hp_state_t g_s;
static hp_out_t g_out, g_out2;
static sl_out_t g_sl[2];
static nav_grid_t g_near, g_far;
static k_hpolar_cell_t g_cells[HP_CELLS];

static void init_cfg(const hp_cfg_t *cfg)
{
    assert_null(hp_cfg_check(cfg));
    assert_int_equal(hp_init(&g_s, cfg), LRV_OK);
}

static void init_default(void)
{
    hp_cfg_t cfg;
    hp_cfg_default(&cfg);
    init_cfg(&cfg);
}

static lrv_vehicle_pose_t pose_at(double x, double y, double yaw)
{
    lrv_vehicle_pose_t p;
    memset(&p, 0, sizeof p);
    p.pos_m[0] = x;
    p.pos_m[1] = y;
    p.att_rad[2] = (float)yaw;
    p.valid = 1;
    return p;
}

static hp_in_t in_at(int64_t t_ns, lrv_vehicle_pose_t pose, uint32_t lr)
{
    hp_in_t in;
    memset(&in, 0, sizeof in);
    in.stamp.t_ns = t_ns;
    in.pose = pose;
    in.long_range = lr;
    return in;
}

/* An empty slow-loop message captured at t with pose p, confidence conf. */
static void sl_empty(sl_out_t *m, int64_t t_ns, lrv_vehicle_pose_t p, uint16_t conf)
{
    memset(m, 0, sizeof *m);
    m->stamp.t_ns = t_ns;
    m->pose = p;
    m->conf_uq0_16 = conf;
}

/* Appends a point at vehicle (x, y) with likelihoods p, as a centre point. */
static void sl_add(sl_out_t *m, double x, double y, const uint16_t p[5])
{
    sl_point_t *q = &m->pts[m->n_points++];
    q->xyz[0] = (float)x;
    q->xyz[1] = (float)y;
    q->xyz[2] = 0.0f;
    memcpy(q->p_uq0_16, p, sizeof q->p_uq0_16);
    q->label = LRV_CLASS_NONE;
}

static const uint16_t P_OBST[5] = { 2000, 3000, 50000, 60000, 40000 };
static const uint16_t P_GROUND[5] = { 60000, 50000, 1000, 2000, 500 };
static const uint16_t P_MIX[5] = { 30000, 30000, 30000, 30000, 30000 };

/* (r cos b, r sin b) with the deterministic sincos: the same inputs on every target */
static void polar(double r, double b, double *x, double *y)
{
    double sn, cs;
    lrv_sincos_det(b, &sn, &cs);
    *x = r * cs;
    *y = r * sn;
}

static void copy_cells(void)
{
    for (int32_t i = 0; i < HP_CELLS; i++) assert_int_equal(hp_cell_copy(&g_s, i, &g_cells[i]), LRV_OK);
}

static int32_t n_nonempty(void)
{
    int32_t n = 0;
    for (int32_t i = 0; i < HP_CELLS; i++) {
        k_hpolar_cell_t c;
        assert_int_equal(hp_cell_copy(&g_s, i, &c), LRV_OK);
        n += k_hpolar_sum(&c) > 0;
    }
    return n;
}

static k_hpolar_cell_t cell_at(int32_t i)
{
    k_hpolar_cell_t c;
    assert_int_equal(hp_cell_copy(&g_s, i, &c), LRV_OK);
    return c;
}

static int64_t sum_at(int32_t i)
{
    const k_hpolar_cell_t c = cell_at(i);
    return k_hpolar_sum(&c);
}

/* the weight the header documents for confidence conf seen from range r */
static uint16_t weight_of(const hp_cfg_t *cfg, uint16_t conf, double r)
{
    double rc = 0.0;
    assert_int_equal(hp_cell_centre(hp_row_of_range(r), 0, &rc, NULL), 0);
    const int64_t dd = lrv_round_f64_s32(lrv_exp_det(-rc / (double)cfg->dist_decay_m) * 65536.0);
    return (uint16_t)(((int64_t)conf * dd + 32768) >> 16);
}

/* ---- cfg and init ------------------------------------------------------------ */

static void test_cfg(void **state)
{
    (void)state;
    hp_cfg_t c, b;
    hp_cfg_default(&c);
    assert_null(hp_cfg_check(&c));
    assert_true(c.cost_min < c.cost_unexplored && c.cost_unexplored < c.cost_lethal);
#define BAD(stmt, name)                              \
    do {                                             \
        b = c;                                       \
        stmt;                                        \
        assert_string_equal(hp_cfg_check(&b), name); \
        assert_int_equal(hp_init(&g_s, &b), LRV_ERR_RANGE); \
        assert_int_equal(g_s.ready, 0);              \
    } while (0)
    BAD(b.gamma = -0.1f, "gamma");
    BAD(b.gamma = NAN, "gamma");
    BAD(b.w[3] = 17.0f, "w");
    BAD(b.c = -1.0f, "c");
    BAD(b.cost_min = 0, "cost_min");
    BAD(b.cost_unexplored = 10, "cost_unexplored");
    BAD(b.cost_lethal = 50, "cost_lethal");
    BAD(b.decay = 1.01f, "decay");
    BAD(b.min_sum = -0.5f, "min_sum");
    BAD(b.dist_decay_m = 0.5f, "dist_decay_m");
    BAD(b.lr_max_age_ns = 0, "lr_max_age_ns");
    BAD(b.period_ns = -1, "period_ns");
#undef BAD
    assert_string_equal(hp_cfg_check(NULL), "cfg");
    assert_int_equal(hp_init(NULL, &c), LRV_ERR_ARG);
    assert_int_equal(hp_init(&g_s, NULL), LRV_ERR_ARG);
    hp_in_t in = in_at(1, pose_at(0, 0, 0), 1);
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_ERR_STATE);
    k_hpolar_cell_t cell;
    assert_int_equal(hp_cell_copy(&g_s, 0, &cell), LRV_ERR_STATE);
    init_default();
    assert_int_equal(hp_cell_copy(&g_s, HP_CELLS, &cell), LRV_ERR_RANGE);
    assert_int_equal(hp_cell_copy(&g_s, -1, &cell), LRV_ERR_RANGE);
    assert_int_equal(hp_cell_copy(NULL, 0, &cell), LRV_ERR_ARG);
}

/* ---- placement ------------------------------------------------------------- */

static void test_point_lands_in_its_cell(void **state)
{
    (void)state;
    hp_cfg_t cfg;
    hp_cfg_default(&cfg);
    init_cfg(&cfg);
    const double yaw = 0.3, beta = 40.0 * DEG, r = 37.3;   /* world bearing 57.19 degrees */
    const lrv_vehicle_pose_t p = pose_at(1000.0, -2000.0, yaw);
    sl_empty(&g_sl[0], 100 * MS, p, 50000);
    sl_add(&g_sl[0], r * cos(beta), r * sin(beta), P_OBST);
    sl_add(&g_sl[0], 250.0, 0.0, P_GROUND);                 /* beyond 200 m: row 150, bearing 17.19 degrees */
    hp_in_t in = in_at(200 * MS, p, 1);
    in.lr[0] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_ADDED);
    assert_int_equal(g_out.lr_status[1], HP_LR_NONE);
    assert_int_equal(g_out.n_points_added, 2);
    assert_int_equal(g_out.n_cells_evidence, 2);
    const int32_t c1 = hp_row_of_range(r) * HP_SECTORS + 57, c2 = 150 * HP_SECTORS + 17;
    assert_true(hp_row_of_range(r) > 75 && hp_row_of_range(r) < 149);
    const k_hpolar_cell_t a = cell_at(c1), b = cell_at(c2);
    const uint16_t w1 = weight_of(&cfg, 50000, r), w2 = weight_of(&cfg, 50000, 250.0);
    for (int k = 0; k < 5; k++) {
        assert_int_equal(a.bin_q15_16[k], ((int64_t)P_OBST[k] * w1 + 32768) >> 16);
        assert_int_equal(b.bin_q15_16[k], ((int64_t)P_GROUND[k] * w2 + 32768) >> 16);
    }
    /* seen from 37 m it weighs exp(-37.3 / 60) = 0.54 (row centre), from 250 m exp(-250 / 60) = 0.016 */
    assert_true(fabs(w1 / 50000.0 - exp(-37.3 / 60.0)) < 0.01 && fabs(w2 / 50000.0 - exp(-250.0 / 60.0)) < 0.001);
    /* the centroid is the point, mm from the centre */
    assert_true(fabs(a.x_mm - 1000.0 * r * cos(yaw + beta)) <= 1.0 && fabs(a.y_mm - 1000.0 * r * sin(yaw + beta)) <= 1.0);
    assert_int_equal(g_out.source[c1], HP_SRC_HIST);
    assert_int_equal(g_out.source[c1 + 1], HP_SRC_UNEXPLORED);
    assert_int_equal(g_out.cost[c1 + 1], cfg.cost_unexplored);
    assert_true(g_out.cost[c1] > cfg.cost_unexplored && g_out.cost[c2] < cfg.cost_unexplored);
    assert_true(g_out.centre_x_m == 1000.0 && g_out.centre_y_m == -2000.0);
    assert_true(g_out.centre_x_mm == 1000000 && g_out.centre_y_mm == -2000000);
    assert_int_equal(g_out.stamp.t_ns, 200 * MS);
}

/* Points are placed with the message's pose, not the robot's present one,
 * with the full attitude. */
static void test_point_uses_message_pose(void **state)
{
    (void)state;
    init_default();
    lrv_vehicle_pose_t then = pose_at(0.0, 0.0, PI / 2.0);   /* facing north when the frame was taken */
    then.att_rad[1] = (float)(10.0 * DEG);                  /* pitched nose down 10 degrees */
    sl_empty(&g_sl[0], 100 * MS, then, 65535);
    g_sl[0].n_points = 1;
    g_sl[0].pts[0].xyz[0] = 20.0f;                          /* 20 m ahead, 0 m up in the body frame */
    memcpy(g_sl[0].pts[0].p_uq0_16, P_OBST, sizeof P_OBST);
    hp_in_t in = in_at(400 * MS, pose_at(3.0, 4.0, 0.0), 1);   /* the robot has moved on since */
    in.lr[1] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[1], HP_LR_ADDED);
    /* world (0, 20 cos 10 deg): R = Rz(90) Ry(10) takes x forward to (0, cos 10, -sin 10) */
    const double wy = 20.0 * cos(10.0 * DEG);
    const int32_t c = hp_cell_of_world(3.0, 4.0, 0.0, wy);
    const k_hpolar_cell_t a = cell_at(c);
    assert_true(k_hpolar_sum(&a) > 0);
    assert_true(abs(a.x_mm - (-3000)) <= 1 && fabs(a.y_mm - (1000.0 * wy - 4000.0)) <= 1.0);
    assert_int_equal(n_nonempty(), 1);
}

static void test_points_skipped(void **state)
{
    (void)state;
    init_default();
    const lrv_vehicle_pose_t p = pose_at(0, 0, 0);
    sl_empty(&g_sl[0], 100 * MS, p, 65535);
    sl_add(&g_sl[0], 30.0, 0.0, P_OBST);
    g_sl[0].pts[0].pyr_flags = PYR_WIN_OFF_IMAGE;                     /* replicated border */
    sl_add(&g_sl[0], 30.0, 2.0, P_OBST);
    g_sl[0].pts[1].pyr_flags = PYR_WIN_CENTRE_NO_GROUND;              /* centre above the horizon */
    sl_add(&g_sl[0], 30.0, 4.0, P_OBST);
    g_sl[0].pts[2].pyr_flags = PYR_WIN_CENTRE_NO_GROUND;              /* ... but it carries its foot: kept */
    g_sl[0].pts[2].used_ground = 1;
    sl_add(&g_sl[0], 30.0, 6.0, P_OBST);
    g_sl[0].pts[3].pyr_flags = PYR_WIN_NO_GROUND;                     /* the foot above the horizon */
    g_sl[0].pts[3].used_ground = 1;
    sl_add(&g_sl[0], NAN, 6.0, P_OBST);                                /* not finite */
    sl_add(&g_sl[0], 2000.0, 0.0, P_OBST);                             /* beyond 1 km */
    sl_add(&g_sl[0], 199.0, 0.0, P_OBST);
    g_sl[0].pts[6].pyr_flags = PYR_WIN_CENTRE_FAR;                    /* capped at far_m: kept */
    hp_in_t in = in_at(200 * MS, p, 1);
    in.lr[0] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_points_added, 2);
    assert_int_equal(g_out.n_points_skipped, 5);
    assert_true(sum_at(hp_cell_of_world(0, 0, 30.0, 4.0)) > 0);
    assert_true(sum_at(hp_cell_of_world(0, 0, 199.0, 0.0)) > 0);
    assert_int_equal(n_nonempty(), 2);
}

/* ---- re-centring ----------------------------------------------------------- */

static void no_decay(void)
{
    hp_cfg_t cfg;
    hp_cfg_default(&cfg);
    cfg.decay = 1.0f;
    cfg.min_sum = 0.0f;
    init_cfg(&cfg);
}

/* a ring of evidence all around, 2..180 m */
static void seed_evidence(double x, double y, int64_t t_ns)
{
    sl_empty(&g_sl[0], t_ns, pose_at(x, y, 0.0), 60000);
    for (int k = 0; k < 200; k++) {
        double px, py;
        polar(2.0 + 0.9 * k, 7.3 * k * DEG, &px, &py);
        sl_add(&g_sl[0], px, py, k % 3 ? P_GROUND : P_OBST);
    }
    hp_in_t in = in_at(t_ns, pose_at(x, y, 0.0), 1);
    in.lr[0] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_points_added, 200);
}

static void test_turn_in_place(void **state)
{
    (void)state;
    no_decay();
    seed_evidence(12.5, -7.25, 100 * MS);
    copy_cells();
    memcpy(&g_out2, &g_out, sizeof g_out);
    for (int k = 1; k <= 37; k++) {   /* a full turn and a bit, in 10 degree steps */
        hp_in_t in = in_at((100 + 500 * k) * MS, pose_at(12.5, -7.25, 10.0 * k * DEG), 1);
        assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(g_out.n_cells_moved, 0);
    }
    for (int32_t i = 0; i < HP_CELLS; i++) {
        const k_hpolar_cell_t c = cell_at(i);
        assert_memory_equal(&c, &g_cells[i], sizeof c);
    }
    assert_memory_equal(g_out.cost, g_out2.cost, sizeof g_out.cost);
    assert_memory_equal(g_out.source, g_out2.source, sizeof g_out.source);
}

static void test_translation_keeps_world_position(void **state)
{
    (void)state;
    no_decay();
    const double wx = 40.0, wy = 25.0;   /* one histogram at a known world position */
    sl_empty(&g_sl[0], 100 * MS, pose_at(0, 0, 0), 65535);
    sl_add(&g_sl[0], wx, wy, P_OBST);
    hp_in_t in = in_at(100 * MS, pose_at(0, 0, 0), 1);
    in.lr[0] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    const k_hpolar_cell_t before = cell_at(hp_cell_of_world(0, 0, wx, wy));
    assert_true(k_hpolar_sum(&before) > 0);
    /* one move of (-7.3, 11.1) m */
    in = in_at(600 * MS, pose_at(-7.3, 11.1, 1.0), 1);
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_cells_moved, 1);
    const int32_t c = hp_cell_of_world(-7.3, 11.1, wx, wy);
    const k_hpolar_cell_t after = cell_at(c);
    assert_memory_equal(after.bin_q15_16, before.bin_q15_16, sizeof before.bin_q15_16);
    assert_int_equal(after.x_mm, 47300);
    assert_int_equal(after.y_mm, 13900);
    assert_int_equal(n_nonempty(), 1);
    assert_int_equal(g_out.source[c], HP_SRC_HIST);
}

/* 100 steps of 0.3 m toward a histogram 100 m away (rows there are ~8 m
 * deep): re-filing by cell centre would leave it where it was; the centroid
 * brings it to 70 m, exactly. */
static void test_small_moves_do_not_drag(void **state)
{
    (void)state;
    no_decay();
    sl_empty(&g_sl[0], 100 * MS, pose_at(0, 0, 0), 65535);
    sl_add(&g_sl[0], 100.0, 3.0, P_OBST);
    sl_add(&g_sl[0], 60.0, -40.0, P_GROUND);
    hp_in_t in = in_at(100 * MS, pose_at(0, 0, 0), 1);
    in.lr[0] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    const k_hpolar_cell_t b0 = cell_at(hp_cell_of_world(0, 0, 100.0, 3.0));
    for (int k = 1; k <= 100; k++) {
        in = in_at((100 + 500 * k) * MS, pose_at(0.3 * k, 0.0, 0.0), 1);
        assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    }
    const k_hpolar_cell_t a = cell_at(hp_cell_of_world(30.0, 0.0, 100.0, 3.0));
    assert_memory_equal(a.bin_q15_16, b0.bin_q15_16, sizeof a.bin_q15_16);
    assert_int_equal(a.x_mm, 70000);
    assert_int_equal(a.y_mm, 3000);
    const k_hpolar_cell_t g = cell_at(hp_cell_of_world(30.0, 0.0, 60.0, -40.0));
    assert_int_equal(g.x_mm, 30000);
    assert_int_equal(g.y_mm, -40000);
    assert_int_equal(n_nonempty(), 2);
}

static void test_merge_and_drop(void **state)
{
    (void)state;
    no_decay();
    /* two histograms 0.2 m apart: different sectors from here, one cell from 150 m away */
    sl_empty(&g_sl[0], 100 * MS, pose_at(0, 0, 0), 65535);
    sl_add(&g_sl[0], 2.0, 0.5, P_OBST);
    sl_add(&g_sl[0], 2.0, 0.3, P_GROUND);
    hp_in_t in = in_at(100 * MS, pose_at(0, 0, 0), 1);
    in.lr[0] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(n_nonempty(), 2);
    const k_hpolar_cell_t o = cell_at(hp_cell_of_world(0, 0, 2.0, 0.5)), gr = cell_at(hp_cell_of_world(0, 0, 2.0, 0.3));
    in = in_at(600 * MS, pose_at(-150.0, 0.0, 0), 1);
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(n_nonempty(), 1);
    const k_hpolar_cell_t m = cell_at(hp_cell_of_world(-150.0, 0.0, 2.0, 0.4));
    for (int k = 0; k < 5; k++) assert_int_equal(m.bin_q15_16[k], o.bin_q15_16[k] + gr.bin_q15_16[k]);
    const int64_t so = k_hpolar_sum(&o), sg = k_hpolar_sum(&gr);
    assert_int_equal(m.x_mm, 152000);
    assert_true(fabs(m.y_mm - (so * 500.0 + sg * 300.0) / (double)(so + sg)) <= 0.5);
    /* moving 1.2 km away drops it (beyond 1 km on x) */
    in = in_at(1100 * MS, pose_at(-1200.0, 0.0, 0), 1);
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_cells_dropped, 1);
    assert_int_equal(n_nonempty(), 0);
    /* and a jump of 3 km clears the map at once */
    seed_evidence(-1200.0, 0.0, 1600 * MS);
    in = in_at(2100 * MS, pose_at(1800.0, 0.0, 0), 1);
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_true(g_out.n_cells_dropped > 100);
    assert_int_equal(n_nonempty(), 0);
}

static void test_decay(void **state)
{
    (void)state;
    init_default();   /* decay 0.98, min_sum 1/256 */
    sl_empty(&g_sl[0], 100 * MS, pose_at(0, 0, 0), 65535);
    sl_add(&g_sl[0], 10.0, 0.0, P_OBST);
    hp_in_t in = in_at(100 * MS, pose_at(0, 0, 0), 1);
    in.lr[0] = &g_sl[0];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    const int32_t c = hp_cell_of_world(0, 0, 10.0, 0.0);
    const double s0 = (double)sum_at(c);
    int k = 1;
    for (; k <= 34; k++) {
        in = in_at((100 + 500 * k) * MS, pose_at(0, 0, 0), 1);
        assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    }
    const double s34 = (double)sum_at(c);
    assert_true(fabs(s34 / s0 - 0.503) < 0.002);   /* 0.98^34: half-life 17 s at 2 Hz */
    for (; k <= 400 && n_nonempty() > 0; k++) {
        in = in_at((100 + 500 * k) * MS, pose_at(0, 0, 0), 1);
        assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    }
    /* about 2.1 units decay below 1/256 after ln(2.1 * 256) / -ln 0.98 = 310 steps */
    print_message("emptied after %d steps\n", k - 1);
    assert_true(k - 1 > 250 && k - 1 < 350);
    assert_int_equal(g_out.source[c], HP_SRC_UNEXPLORED);
}

/* ---- long range off, slot rules --------------------------------------------- */

static void test_long_range_off(void **state)
{
    (void)state;
    init_default();
    seed_evidence(0, 0, 100 * MS);
    assert_true(g_out.n_cells_evidence > 100);
    sl_empty(&g_sl[1], 500 * MS, pose_at(0, 0, 0), 65535);
    sl_add(&g_sl[1], 20.0, 0.0, P_OBST);
    hp_in_t in = in_at(600 * MS, pose_at(0, 0, 0), 0);
    in.lr[1] = &g_sl[1];
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[1], HP_LR_OFF);
    assert_int_equal(g_out.n_points_added, 0);
    assert_int_equal(g_out.long_range, 0);
    for (int32_t i = 0; i < HP_CELLS; i++) {   /* the seed's short-range baseline: all unexplored */
        assert_int_equal(g_out.cost[i], 50);
        assert_int_equal(g_out.source[i], HP_SRC_UNEXPLORED);
    }
    /* back on: the message (not added while off) is added now, the old evidence is there */
    in.long_range = 1;
    in.stamp.t_ns = 1100 * MS;
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[1], HP_LR_ADDED);
    assert_true(g_out.n_cells_evidence > 100);
}

static void test_slot_rules(void **state)
{
    (void)state;
    hp_cfg_t cfg;
    hp_cfg_default(&cfg);
    init_cfg(&cfg);
    sl_empty(&g_sl[0], 1000 * MS, pose_at(0, 0, 0), 65535);
    sl_add(&g_sl[0], 20.0, 0.0, P_OBST);
    hp_in_t in = in_at(1200 * MS, pose_at(0, 0, 0), 1);
    in.lr[0] = &g_sl[0];
    in.lr[1] = &g_sl[0];   /* the same message in both slots counts twice: one slot per eye */
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_ADDED);
    assert_int_equal(g_out.lr_status[1], HP_LR_ADDED);
    assert_int_equal(g_out.n_points_added, 2);
    in.lr[1] = NULL;
    in.stamp.t_ns = 1700 * MS;   /* the same message again: not added twice */
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_REPEAT);
    assert_int_equal(g_out.n_points_added, 0);
    g_sl[0].stamp.t_ns = 1800 * MS;   /* from the future */
    assert_int_equal(hp_step(&g_s, &in, &g_out2), LRV_ERR_RANGE);   /* (stamp not after the last) */
    in.stamp.t_ns = 1750 * MS;
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_FUTURE);
    in.stamp.t_ns = 1800 * MS + cfg.lr_max_age_ns + 1;   /* too old */
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_STALE);
    in.stamp.t_ns += 1;
    g_sl[0].stamp.t_ns = in.stamp.t_ns - cfg.lr_max_age_ns;   /* just young enough */
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_ADDED);
    /* bad messages */
    in.stamp.t_ns += 1;
    g_sl[0].stamp.t_ns = in.stamp.t_ns;
    g_sl[0].n_points = SL_MAX_POINTS + 1;
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_BAD);
    g_sl[0].n_points = 1;
    g_sl[0].pose.valid = 0;
    in.stamp.t_ns += 1;
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_BAD);
    g_sl[0].pose = pose_at(0, NAN, 0);
    g_sl[0].pose.valid = 1;
    in.stamp.t_ns += 1;
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.lr_status[0], HP_LR_BAD);
    assert_int_equal(g_out.n_points_added, 0);
}

/* ---- short-range fusion ------------------------------------------------------- */

/* a grid of n cells of c mm centred (to the cell) on (x, y) m, all `st` */
static void grid_make(nav_grid_t *g, int32_t n, int32_t c, double x, double y, uint8_t st)
{
    memset(g, 0, sizeof *g);
    g->n = n;
    g->cell_mm = c;
    g->x0_mm = (int64_t)floor(x * 1000.0 / c) * c - (int64_t)(n / 2) * c;
    g->y0_mm = (int64_t)floor(y * 1000.0 / c) * c - (int64_t)(n / 2) * c;
    for (int32_t j = 0; j < n; j++)
        for (int32_t i = 0; i < n; i++) g->state[j * NAV_GRID_MAX_N + i] = st;
}

static void grid_set(nav_grid_t *g, double x, double y, uint8_t st)
{
    const int64_t i = ((int64_t)floor(x * 1000.0) - g->x0_mm) / g->cell_mm, j = ((int64_t)floor(y * 1000.0) - g->y0_mm) / g->cell_mm;
    assert_true(i >= 0 && i < g->n && j >= 0 && j < g->n);
    g->state[j * NAV_GRID_MAX_N + i] = st;
}

static void test_grid_adapter(void **state)
{
    (void)state;
    grid_make(&g_near, NAV_NEAR_N, NAV_NEAR_CELL_MM, -3.05, 2.0, NAV_CELL_FREE);
    assert_null(hp_grid_check(&g_near));
    assert_true(g_near.x0_mm == -3100 - 5000 && g_near.y0_mm == 2000 - 5000);
    g_near.state[7 * NAV_GRID_MAX_N + 3] = NAV_CELL_OBSTACLE;   /* cell (3, 7): x -7800..-7700, y -2300..-2200 */
    assert_int_equal(hp_grid_state_at(&g_near, -7800, -2300), NAV_CELL_OBSTACLE);
    assert_int_equal(hp_grid_state_at(&g_near, -7701, -2201), NAV_CELL_OBSTACLE);
    assert_int_equal(hp_grid_state_at(&g_near, -7700, -2201), NAV_CELL_FREE);
    assert_int_equal(hp_grid_state_at(&g_near, -8100, -3000), NAV_CELL_FREE);          /* (0, 0) */
    assert_int_equal(hp_grid_state_at(&g_near, -8101, -3000), -1);                     /* west of it */
    assert_int_equal(hp_grid_state_at(&g_near, -8100 + 9999, -3000 + 9999), NAV_CELL_FREE);
    assert_int_equal(hp_grid_state_at(&g_near, -8100 + 10000, 0), -1);                 /* east edge, exclusive */
    assert_int_equal(hp_grid_state_at(NULL, 0, 0), -1);
    nav_grid_t b = g_near;
    b.n = 0;
    assert_string_equal(hp_grid_check(&b), "n");
    assert_int_equal(hp_grid_state_at(&b, -8000, -3000), -1);
    b.n = NAV_GRID_MAX_N + 1;
    assert_string_equal(hp_grid_check(&b), "n");
    b = g_near;
    b.cell_mm = 0;
    assert_string_equal(hp_grid_check(&b), "cell_mm");
    b = g_near;
    b.x0_mm = INT64_C(2000000000000);
    assert_string_equal(hp_grid_check(&b), "x0/y0");
    assert_string_equal(hp_grid_check(NULL), "grid");
}

static void test_fusion(void **state)
{
    (void)state;
    init_default();
    const double rx = 100.0, ry = 50.0;   /* the robot */
    /* long-range evidence: an obstacle 3 m ahead (inside the near grid), ground at 8 m and at 30 m */
    sl_empty(&g_sl[0], 100 * MS, pose_at(rx, ry, 0), 65535);
    for (int k = 0; k < 20; k++) sl_add(&g_sl[0], 3.0, -3.0, P_MIX);
    for (int k = 0; k < 20; k++) sl_add(&g_sl[0], 8.0, 1.0, P_GROUND);
    for (int k = 0; k < 20; k++) sl_add(&g_sl[0], 30.0, 0.0, P_GROUND);
    grid_make(&g_near, NAV_NEAR_N, NAV_NEAR_CELL_MM, rx, ry, NAV_CELL_FREE);
    grid_make(&g_far, NAV_FAR_N, NAV_FAR_CELL_MM, rx, ry, NAV_CELL_UNKNOWN);
    grid_set(&g_near, rx + 2.05, ry + 0.05, NAV_CELL_OBSTACLE);        /* an obstacle 2 m ahead */
    for (double y = -4.9; y < -1.0; y += 0.1) grid_set(&g_near, rx + 3.0, ry + y, NAV_CELL_UNKNOWN);
    grid_set(&g_far, rx + 8.0, ry + 1.0, NAV_CELL_OBSTACLE);           /* the far grid sees a rock at 8 m */
    grid_set(&g_far, rx - 1.0, ry + 1.0, NAV_CELL_OBSTACLE);           /* and one where the near grid says free */
    hp_in_t in = in_at(100 * MS, pose_at(rx, ry, 0), 1);
    in.lr[0] = &g_sl[0];
    in.sr_near = &g_near;
    in.sr_far = &g_far;
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.sr_status[0], HP_SR_FUSED);
    assert_int_equal(g_out.sr_status[1], HP_SR_FUSED);
    const int32_t obst = hp_cell_of_world(rx, ry, rx + 2.05, ry + 0.05);
    assert_int_equal(g_out.cost[obst], 255);
    assert_int_equal(g_out.source[obst], HP_SRC_SR_LETHAL);
    /* free ground of the near grid: cost_min, whatever the cell is (big or small) */
    const double fx[4] = { 0.05, 1.0, -4.0, 4.3 }, fy[4] = { 0.02, 1.0, 3.5, -0.3 };
    for (int k = 0; k < 4; k++) {
        const int32_t c = hp_cell_of_world(rx, ry, rx + fx[k], ry + fy[k]);
        assert_int_equal(g_out.cost[c], 20);
        assert_int_equal(g_out.source[c], HP_SRC_SR_FREE);
    }
    /* every row-0 cell: the near grid's cells around the robot are free */
    for (int k = 0; k < HP_SECTORS; k++) assert_int_equal(g_out.source[k], HP_SRC_SR_FREE);
    /* an unknown patch of the near grid keeps the histogram's cost (here an uncertain one) */
    const int32_t lr = hp_cell_of_world(rx, ry, rx + 3.0, ry - 3.0);
    assert_int_equal(g_out.source[lr], HP_SRC_HIST);
    assert_true(g_out.cost[lr] > 50 && g_out.cost[lr] < 255);
    /* the far grid's rock at 8 m overrides the histogram's ground */
    const int32_t rock = hp_cell_of_world(rx, ry, rx + 8.0, ry + 1.0);
    assert_int_equal(g_out.cost[rock], 255);
    /* obstacle in one grid, free in the other: lethal wins */
    assert_int_equal(g_out.source[hp_cell_of_world(rx, ry, rx - 0.9, ry + 1.1)], HP_SRC_SR_LETHAL);
    /* beyond the grids: the histogram, or unexplored */
    const int32_t g30 = hp_cell_of_world(rx, ry, rx + 30.0, ry);
    assert_int_equal(g_out.source[g30], HP_SRC_HIST);
    assert_true(g_out.cost[g30] < 50);
    assert_int_equal(g_out.cost[hp_cell_of_world(rx, ry, rx - 30.0, ry)], 50);
    /* the far grid's unknown cells beyond the near grid give no verdict */
    assert_int_equal(g_out.source[hp_cell_of_world(rx, ry, rx - 9.0, ry + 2.0)], HP_SRC_UNEXPLORED);
    print_message("fusion: %d lethal, %d free cells\n", g_out.n_sr_lethal, g_out.n_sr_free);
    assert_true(g_out.n_sr_free > 5000 && g_out.n_sr_lethal >= 3);
    /* the histograms are not changed by the grids */
    const k_hpolar_cell_t c = cell_at(rock);
    assert_true(c.bin_q15_16[0] > c.bin_q15_16[3]);
    /* a bad grid is not used; long range off: the grids alone */
    g_near.n = 0;
    in = in_at(600 * MS, pose_at(rx, ry, 0), 0);
    in.sr_near = &g_near;
    in.sr_far = &g_far;
    assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.sr_status[0], HP_SR_BAD);
    assert_int_equal(g_out.source[obst], HP_SRC_UNEXPLORED);
    assert_int_equal(g_out.cost[rock], 255);
    assert_int_equal(g_out.cost[lr], 50);
}

/* ---- bad input ------------------------------------------------------------- */

static uint32_t state_hash(void)
{
    uint32_t h = LRV_TEST_FNV_INIT;
    for (int32_t i = 0; i < HP_CELLS; i++) {
        const k_hpolar_cell_t c = cell_at(i);
        h = lrv_test_fnv1a(h, &c, sizeof c);
    }
    return h;
}

static void test_bad_input(void **state)
{
    (void)state;
    init_default();
    seed_evidence(5.0, 5.0, 100 * MS);
    const uint32_t h0 = state_hash();
    memset(&g_out2, 0x5a, sizeof g_out2);
    hp_in_t in = in_at(600 * MS, pose_at(9.0, 5.0, 0), 1);
    assert_int_equal(hp_step(NULL, &in, &g_out2), LRV_ERR_ARG);
    assert_int_equal(hp_step(&g_s, NULL, &g_out2), LRV_ERR_ARG);
    assert_int_equal(hp_step(&g_s, &in, NULL), LRV_ERR_ARG);
    in.stamp.t_ns = 100 * MS;   /* not after the last step */
    assert_int_equal(hp_step(&g_s, &in, &g_out2), LRV_ERR_RANGE);
    in.stamp.t_ns = 600 * MS;
    in.pose.valid = 0;
    assert_int_equal(hp_step(&g_s, &in, &g_out2), LRV_ERR_RANGE);
    in.pose = pose_at(NAN, 5.0, 0);
    assert_int_equal(hp_step(&g_s, &in, &g_out2), LRV_ERR_RANGE);
    in.pose = pose_at(9.0, 2e9, 0);
    assert_int_equal(hp_step(&g_s, &in, &g_out2), LRV_ERR_RANGE);
    in.pose = pose_at(9.0, 5.0, INFINITY);
    assert_int_equal(hp_step(&g_s, &in, &g_out2), LRV_ERR_RANGE);
    assert_int_equal(state_hash(), h0);
    for (size_t i = 0; i < sizeof g_out2; i++) assert_int_equal(((const uint8_t *)&g_out2)[i], 0x5a);
    lrv_telemetry_t t;
    assert_int_equal(hp_telemetry(&g_s, &t), LRV_OK);
    assert_int_equal(t.steps, 1);
    assert_int_equal(t.assert_failures, 0);
    assert_int_equal(hp_telemetry(NULL, &t), LRV_ERR_ARG);
    /* the step after all that is as if they never happened */
    in.pose = pose_at(9.0, 5.0, 0);
    assert_int_equal(hp_step(&g_s, &in, &g_out2), LRV_OK);
    assert_int_equal(g_out2.n_cells_dropped, 0);
    assert_true(g_out2.n_cells_moved > 50);
}

/* ---- golden, heap guard -------------------------------------------------------- */

/* a full slow-loop message: 854 points over the view, hashed classes */
static void sl_full(sl_out_t *m, int64_t t_ns, lrv_vehicle_pose_t p, uint32_t seed)
{
    sl_empty(m, t_ns, p, (uint16_t)(40000 + seed % 20000));
    for (int k = 0; k < SL_MAX_POINTS; k++) {
        const uint32_t h = lrv_test_hash32(seed * 7919u + (uint32_t)k);
        const double r = 4.0 + (double)(h % 2000u) / 10.0, b = ((double)((h >> 11) % 1200u) / 10.0 - 60.0) * DEG;
        uint16_t pr[5];
        double px, py;
        for (int c = 0; c < 5; c++) pr[c] = (uint16_t)lrv_test_hash32(h + (uint32_t)c);
        polar(r, b, &px, &py);
        sl_add(m, px, py, pr);
        m->pts[k].pyr_flags = (uint8_t)((h >> 24) == 0 ? PYR_WIN_OFF_IMAGE : 0);
    }
}

#define GOLDEN_HPOLAR 0x767b9a60u   /* x86-64, aarch64 and i686 alike */

static void test_golden_and_heap(void **state)
{
    (void)state;
    init_default();
    grid_make(&g_near, NAV_NEAR_N, NAV_NEAR_CELL_MM, 0, 0, NAV_CELL_FREE);
    grid_make(&g_far, NAV_FAR_N, NAV_FAR_CELL_MM, 0, 0, NAV_CELL_UNKNOWN);
    uint32_t h = LRV_TEST_FNV_INIT;
    lrv_heap_guard_arm();
    for (int k = 0; k < 12; k++) {
        const double x = 0.37 * k, y = 0.11 * k * k, yaw = 0.2 * k;
        const int64_t t = (500 + 500 * k) * MS;
        sl_full(&g_sl[0], t - 120 * MS, pose_at(x - 0.1, y, yaw + 0.38), (uint32_t)k);
        sl_full(&g_sl[1], t - 110 * MS, pose_at(x - 0.1, y, yaw - 0.38), (uint32_t)k + 100u);
        for (int i = 0; i < 30; i++) {
            const uint32_t q = lrv_test_hash32((uint32_t)(k * 100 + i));
            g_near.state[(q % 100u) * NAV_GRID_MAX_N + (q >> 8) % 100u] = (uint8_t)(q >> 16) % 3u;
            g_far.state[(q % 120u) * NAV_GRID_MAX_N + (q >> 8) % 120u] = (uint8_t)(q >> 20) % 3u;
        }
        hp_in_t in = in_at(t, pose_at(x, y, yaw), 1);
        in.lr[0] = &g_sl[0];
        in.lr[1] = &g_sl[1];
        in.sr_near = &g_near;
        in.sr_far = &g_far;
        assert_int_equal(hp_step(&g_s, &in, &g_out), LRV_OK);
        h = lrv_test_fnv1a(h, &g_out, sizeof g_out);
    }
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    h = lrv_test_fnv1a(h, &(uint32_t){ state_hash() }, 4);
    print_message("golden: %08x (%d cells with evidence, %d points added last step)\n", h, g_out.n_cells_evidence,
                  g_out.n_points_added);
    assert_true(g_out.n_points_added > 1600);
    assert_int_equal(h, GOLDEN_HPOLAR);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cfg),
        cmocka_unit_test(test_point_lands_in_its_cell),
        cmocka_unit_test(test_point_uses_message_pose),
        cmocka_unit_test(test_points_skipped),
        cmocka_unit_test(test_turn_in_place),
        cmocka_unit_test(test_translation_keeps_world_position),
        cmocka_unit_test(test_small_moves_do_not_drag),
        cmocka_unit_test(test_merge_and_drop),
        cmocka_unit_test(test_decay),
        cmocka_unit_test(test_long_range_off),
        cmocka_unit_test(test_slot_rules),
        cmocka_unit_test(test_grid_adapter),
        cmocka_unit_test(test_fusion),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_golden_and_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
