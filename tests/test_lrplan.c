/* test_lrplan.c - the long-range planner (src/lrplan.h): edge lengths
 * against the distance between cell centres; Dijkstra against a
 * Bellman-Ford reference on maps where all but a region is lethal; the
 * route (neighbours, strictly falling cost, its cost the start's); a wall
 * the route goes round; a goal beyond 200 m; a blocked goal; an unreachable
 * goal; the default costs' preference for known free ground and its limit;
 * bad input; lp_cost_at; the heap guard; a golden hash. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <math.h>

#include "hpolar.h"
#include "lrplan.h"
#include "lrv_heap_guard.h"
#include "lrv_math.h"
#include "lrv_test_maps.h"
#include "lrv_test_paths.h"

#define MS INT64_C(1000000)
#define CELL(i, s) ((int32_t)(i) * HP_SECTORS + (int32_t)(s))

static lp_state_t g_lp;
static hp_out_t g_map;
static lp_out_t g_plan, g_plan2;
static uint64_t g_bf[LP_NODES];
static int64_t g_t = 0;

static void lp_default(void)
{
    lp_cfg_t cfg;
    lp_cfg_default(&cfg);
    assert_null(lp_cfg_check(&cfg));
    assert_int_equal(lp_init(&g_lp, &cfg), LRV_OK);
}

/* a map centred on (cx, cy), heading yaw, every cell `fill` */
static void map_fill(double cx, double cy, double yaw, uint8_t fill)
{
    memset(&g_map, 0, sizeof g_map);
    g_t += 500 * MS;
    g_map.stamp.t_ns = g_t;
    g_map.pose.pos_m[0] = cx;
    g_map.pose.pos_m[1] = cy;
    g_map.pose.att_rad[2] = (float)yaw;
    g_map.pose.valid = 1;
    g_map.centre_x_m = cx;
    g_map.centre_y_m = cy;
    g_map.centre_x_mm = (int64_t)(cx * 1000.0);
    g_map.centre_y_mm = (int64_t)(cy * 1000.0);
    g_map.cost_min = 20;
    g_map.cost_unexplored = 50;
    g_map.cost_lethal = 255;
    g_map.long_range = 1;
    memset(g_map.cost, fill, sizeof g_map.cost);
}

static lrv_status_t plan_to(double gx, double gy, lp_out_t *out)
{
    const lp_in_t in = { { g_t + 10 * MS, 0, 0 }, gx, gy, &g_map };
    return lp_step(&g_lp, &in, out);
}

static uint64_t edge(int32_t a, int32_t b)
{
    const int32_t ia = a == LP_HUB ? b : a, ib = b == LP_HUB ? a : b;
    if (ia < 0 || ia >= HP_CELLS || ib < 0 || ib >= HP_CELLS) return 0;
    return (uint64_t)(g_map.cost[ia] + g_map.cost[ib]) * lp_edge_len_mm(&g_lp, a, b);
}

/* every node's neighbours, enumerated here independently of lrplan.c */
static int nbrs(int32_t u, int32_t nb[HP_SECTORS])
{
    int n = 0;
    if (u == LP_HUB) {
        for (int k = 0; k < HP_SECTORS; k++) nb[n++] = k;
        return n;
    }
    const int i = u / HP_SECTORS, s = u % HP_SECTORS;
    for (int di = -1; di <= 1; di++)
        for (int ds = -1; ds <= 1; ds++) {
            if ((di == 0 && ds == 0) || i + di < 0 || i + di >= HP_ROWS) continue;
            nb[n++] = CELL(i + di, (s + ds + HP_SECTORS) % HP_SECTORS);
        }
    if (i == 0) nb[n++] = LP_HUB;
    return n;
}

static int lethal(int32_t v)
{
    return v != LP_HUB && g_map.cost[v] >= g_map.cost_lethal;
}

/* Bellman-Ford from target over the non-lethal nodes listed in `nodes`. */
static void bellman_ford(int32_t target, const int32_t *nodes, int n_nodes)
{
    static int32_t nb[HP_SECTORS];
    for (int32_t v = 0; v < LP_NODES; v++) g_bf[v] = UINT64_MAX;
    g_bf[target] = 0;
    for (int pass = 0; pass < n_nodes + 1; pass++) {
        int changed = 0;
        for (int j = 0; j < n_nodes; j++) {
            const int32_t u = nodes[j];
            if (g_bf[u] == UINT64_MAX) continue;
            const int n = nbrs(u, nb);
            for (int k = 0; k < n; k++) {
                const int32_t v = nb[k];
                if (lethal(v)) continue;
                const uint64_t d = g_bf[u] + edge(u, v);
                if (d < g_bf[v]) {
                    g_bf[v] = d;
                    changed = 1;
                }
            }
        }
        if (!changed) return;
    }
    fail_msg("Bellman-Ford did not converge");
}

/* The route's invariants: neighbours, never lethal, cost falling to 0 at
 * its end, and each step an edge of a cheapest path. */
static void check_route(const lp_out_t *p)
{
    assert_true(p->n_route > 0 && p->n_route <= LP_MAX_ROUTE);
    const int32_t r0 = p->route[0];
    assert_true(r0 >= 0 && r0 < HP_SECTORS);
    uint64_t total = 0;
    for (int32_t k = 0; k < p->n_route; k++) {
        const int32_t c = p->route[k];
        assert_true(c >= 0 && c < HP_CELLS);
        assert_false(lethal(c));
        if (k > 0) {
            const int32_t b = p->route[k - 1];
            assert_true(lp_edge_len_mm(&g_lp, b, c) > 0);
            assert_true(p->cost_to_goal[c] < p->cost_to_goal[b]);
            assert_int_equal(p->cost_to_goal[b], p->cost_to_goal[c] + edge(b, c));
            total += edge(b, c);
        }
    }
    assert_int_equal(p->cost_to_goal[p->route[p->n_route - 1]], 0);
    assert_int_equal(total, p->cost_to_goal[r0]);
    for (int32_t k = p->n_route; k < LP_MAX_ROUTE; k++) assert_int_equal(p->route[k], -1);
}

/* ---- cfg, init, edges -------------------------------------------------------- */

static void test_cfg(void **state)
{
    (void)state;
    lp_cfg_t c, b;
    lp_cfg_default(&c);
    assert_null(lp_cfg_check(&c));
    assert_true(c.max_map_age_ns == INT64_C(2000000000) && c.period_ns == LP_PERIOD_NS);
    b = c;
    b.max_map_age_ns = -1;
    assert_string_equal(lp_cfg_check(&b), "max_map_age_ns");
    assert_int_equal(lp_init(&g_lp, &b), LRV_ERR_RANGE);
    b = c;
    b.period_ns = -5;
    assert_string_equal(lp_cfg_check(&b), "period_ns");
    assert_int_equal(lp_init(&g_lp, &b), LRV_ERR_RANGE);
    assert_int_equal(g_lp.ready, 0);
    map_fill(0, 0, 0, 50);
    assert_int_equal(plan_to(10, 0, &g_plan), LRV_ERR_STATE);
    assert_int_equal(lp_edge_len_mm(&g_lp, 0, 1), 0);
    assert_string_equal(lp_cfg_check(NULL), "cfg");
    assert_int_equal(lp_init(NULL, &c), LRV_ERR_ARG);
    assert_int_equal(lp_init(&g_lp, NULL), LRV_ERR_ARG);
}

static void test_edge_lengths(void **state)
{
    (void)state;
    lp_default();
    double worst = 0.0;
    for (int32_t a = 0; a < HP_CELLS; a++) {
        int32_t nb[HP_SECTORS];
        const int n = nbrs(a, nb);
        double ax, ay;
        assert_int_equal(hp_cell_centre_world(0, 0, a, &ax, &ay), 0);
        for (int k = 0; k < n; k++) {
            const uint32_t l = lp_edge_len_mm(&g_lp, a, nb[k]);
            assert_int_equal(l, lp_edge_len_mm(&g_lp, nb[k], a));
            if (nb[k] == LP_HUB) {
                assert_int_equal(l, 100);
                assert_true(fabs(hypot(ax, ay) - 0.1) < 1e-12);
                continue;
            }
            double bx, by;
            assert_int_equal(hp_cell_centre_world(0, 0, nb[k], &bx, &by), 0);
            const double d = 1000.0 * hypot(ax - bx, ay - by), e = fabs(l - (d < 1.0 ? 1.0 : d));
            worst = e > worst ? e : worst;
            assert_true(e <= 0.5 + 1e-6);
        }
    }
    print_message("edge lengths within %.4f mm of the centres' distances\n", worst);
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(0, 359), CELL(0, 0)), lp_edge_len_mm(&g_lp, CELL(0, 3), CELL(0, 4)));
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(5, 359), CELL(6, 0)), lp_edge_len_mm(&g_lp, CELL(5, 3), CELL(6, 4)));
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(5, 3), CELL(5, 5)), 0);     /* two sectors apart */
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(5, 3), CELL(7, 3)), 0);     /* two rows apart */
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(5, 3), CELL(5, 3)), 0);
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(1, 3), LP_HUB), 0);         /* only row 0 meets the hub */
    assert_int_equal(lp_edge_len_mm(&g_lp, -1, 0), 0);
    assert_int_equal(lp_edge_len_mm(&g_lp, LP_NODES, 0), 0);
    assert_int_equal(lp_edge_len_mm(NULL, 0, 1), 0);
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(10, 0), CELL(11, 0)), 200);  /* 0.2 m rows */
    const double r149 = 0.5 * (hp_row_radius_m(149) + hp_row_radius_m(150));   /* to row 150's nominal 250 m */
    assert_int_equal(lp_edge_len_mm(&g_lp, CELL(149, 0), CELL(150, 0)), lrv_round_f64_s32((250.0 - r149) * 1000.0));
    print_message("row 149 to 150: %u mm\n", lp_edge_len_mm(&g_lp, CELL(149, 0), CELL(150, 0)));
}

/* ---- Dijkstra against Bellman-Ford ----------------------------------------- */

static int32_t g_nodes[LP_NODES];

/* costs 1..254 and ~20% lethal on the region, lethal elsewhere; row 0 open */
static int random_region(uint32_t seed, int rows, int s_lo, int n_sec)
{
    uint32_t s = seed;
    int n = 0;
    map_fill(3.0, -4.0, 0.7, 255);
    for (int i = 0; i < rows; i++)
        for (int k = 0; k < n_sec; k++) {
            const int32_t c = CELL(i, (s_lo + k) % HP_SECTORS);
            const uint32_t r = lrv_test_xorshift32(&s);
            g_map.cost[c] = (uint8_t)(i > 0 && r % 5u == 0 ? 255 : 1u + (r >> 8) % 254u);
            g_nodes[n++] = c;
        }
    for (int k = 0; k < HP_SECTORS; k++) {
        if (g_map.cost[k] == 255) g_map.cost[k] = (uint8_t)(1u + lrv_test_xorshift32(&s) % 254u);
        if (s_lo != 0 || n_sec != HP_SECTORS) {
            int in = 0;
            for (int j = 0; j < n; j++) in |= g_nodes[j] == k;
            if (!in) g_nodes[n++] = k;
        }
    }
    g_nodes[n++] = LP_HUB;
    return n;
}

static void compare_bf(int n_nodes, double gx, double gy)
{
    assert_int_equal(plan_to(gx, gy, &g_plan), LRV_OK);
    assert_int_equal(g_plan.goal_blocked, 0);
    const int32_t target = g_plan.goal_cell;
    assert_true(g_map.cost[target] < 255);
    bellman_ford(target, g_nodes, n_nodes);
    int32_t finite = 0;
    for (int32_t c = 0; c < HP_CELLS; c++) {
        const uint32_t want = g_bf[c] == UINT64_MAX ? LP_UNREACHABLE : (uint32_t)g_bf[c];
        assert_int_equal(g_plan.cost_to_goal[c], want);
        finite += want != LP_UNREACHABLE;
    }
    assert_int_equal(g_plan.reachable, g_bf[LP_HUB] != UINT64_MAX);
    print_message("Bellman-Ford: %d of %d region cells reachable, route %d cells\n", finite, n_nodes - 1,
                  g_plan.n_route);
    if (g_plan.reachable) {
        check_route(&g_plan);
        /* the route leaves by the row-0 cell through which the hub is cheapest */
        assert_int_equal(g_bf[LP_HUB], g_bf[g_plan.route[0]] + edge(LP_HUB, g_plan.route[0]));
    }
}

static void test_dijkstra_vs_bellman_ford(void **state)
{
    (void)state;
    lp_default();
    for (uint32_t seed = 1; seed <= 4; seed++) {
        /* rows 0..7, all sectors: the goal in row 7 */
        const int n = random_region(seed, 8, 0, HP_SECTORS);
        double gx, gy;
        int32_t gc = CELL(7, 37 * seed);
        g_map.cost[gc] = 9;
        assert_int_equal(hp_cell_centre_world(g_map.centre_x_m, g_map.centre_y_m, gc, &gx, &gy), 0);
        compare_bf(n, gx, gy);
        assert_true(g_plan.reachable);
        /* rows 0..40 of a 31-sector window across sector 0 (the wrap) */
        const int m = random_region(seed + 100u, 41, 345, 31);
        gc = CELL(40, 5);
        g_map.cost[gc] = 9;
        assert_int_equal(hp_cell_centre_world(g_map.centre_x_m, g_map.centre_y_m, gc, &gx, &gy), 0);
        compare_bf(m, gx, gy);
    }
}

/* ---- geometry cases -------------------------------------------------------- */

static void test_wall(void **state)
{
    (void)state;
    lp_default();
    map_fill(10.0, 20.0, 0.0, 50);   /* all unexplored */
    assert_int_equal(plan_to(10.0 - 50.0, 20.3, &g_plan2), LRV_OK);
    g_t += 500 * MS;
    g_map.stamp.t_ns = g_t;
    for (int i = 60; i <= 62; i++)   /* a wall 12..12.6 m out, 165..195 degrees: 6.6 m wide */
        for (int k = 165; k <= 195; k++) g_map.cost[CELL(i, k)] = 255;
    assert_int_equal(plan_to(10.0 - 50.0, 20.3, &g_plan), LRV_OK);   /* 50 m west, behind it */
    assert_int_equal(g_plan.goal_cell, hp_cell_of_world(10.0, 20.0, -40.0, 20.3));
    assert_true(g_plan.reachable);
    check_route(&g_plan);
    int crossed = 0;
    for (int32_t k = 0; k < g_plan.n_route; k++) {
        const int i = g_plan.route[k] / HP_SECTORS, s = g_plan.route[k] % HP_SECTORS;
        if (i >= 60 && i <= 62) {
            assert_true(s < 165 || s > 195);
            crossed = 1;
        }
    }
    assert_true(crossed);
    assert_int_equal(g_plan.route[g_plan.n_route - 1], g_plan.goal_cell);
    /* dearer than without the wall, the cell behind the wall reachable round it */
    assert_true(g_plan.cost_to_goal[g_plan.route[0]] > g_plan2.cost_to_goal[g_plan2.route[0]]);
    print_message("wall: %u against %u without it\n", g_plan.cost_to_goal[g_plan.route[0]],
                  g_plan2.cost_to_goal[g_plan2.route[0]]);
    assert_true(g_plan.cost_to_goal[CELL(63, 180)] != LP_UNREACHABLE);
    assert_int_equal(g_plan.cost_to_goal[CELL(61, 180)], LP_UNREACHABLE);
    /* the header: the map's stamp, pose, centre; the goal */
    assert_int_equal(g_plan.stamp.t_ns, g_map.stamp.t_ns);
    assert_true(g_plan.centre_x_m == 10.0 && g_plan.centre_y_m == 20.0);
    assert_true(g_plan.goal_x_m == -40.0 && g_plan.goal_y_m == 20.3);
    assert_true(g_plan.pose.pos_m[0] == 10.0);
    /* lp_cost_at reads the same cells */
    assert_int_equal(lp_cost_at(&g_plan, 30.0, 25.0), g_plan.cost_to_goal[hp_cell_of_world(10.0, 20.0, 30.0, 25.0)]);
    assert_int_equal(lp_cost_at(&g_plan, -40.0, 20.3), 0);
}

static void test_goal_beyond_200m(void **state)
{
    (void)state;
    lp_default();
    map_fill(0.0, 0.0, 0.0, 50);
    double gx, gy;
    lrv_sincos_det(30.5 * 3.14159265358979323846 / 180.0, &gy, &gx);
    assert_int_equal(plan_to(500.0 * gx, 500.0 * gy, &g_plan), LRV_OK);
    assert_int_equal(g_plan.goal_cell, CELL(150, 30));
    assert_true(g_plan.reachable);
    check_route(&g_plan);
    assert_int_equal(g_plan.route[g_plan.n_route - 1], CELL(150, 30));
    /* on a uniform map the route runs straight out along sector 30 */
    /* on a uniform map the route runs straight out along sector 30, except near the robot:
     * there a diagonal is as long as a radial step (200 mm, rounded), so the row-0 cells of
     * sectors 26..34 tie and the one nearest the heading (east, 0 deg) is taken */
    for (int32_t k = 0; k < g_plan.n_route; k++) {
        const int32_t i = g_plan.route[k] / HP_SECTORS, sec = g_plan.route[k] % HP_SECTORS;
        assert_int_equal(i, k);
        assert_true(i >= 5 ? sec == 30 : abs(sec - 30) <= 4 - i);
    }
    assert_true(g_plan.route[0] < 30);
    const uint32_t c0 = g_plan.cost_to_goal[g_plan.route[0]];
    map_fill(0.0, 0.0, 30.5 * 3.14159265358979323846 / 180.0, 50);   /* heading at the goal */
    assert_int_equal(plan_to(500.0 * gx, 500.0 * gy, &g_plan), LRV_OK);
    assert_int_equal(g_plan.route[0], 30);
    assert_int_equal(g_plan.cost_to_goal[30], c0);
    map_fill(0.0, 0.0, 1.2, 50);                                   /* heading 69 degrees */
    assert_int_equal(plan_to(500.0 * gx, 500.0 * gy, &g_plan), LRV_OK);
    assert_true(g_plan.route[0] > 30 && g_plan.route[0] <= 34);
    check_route(&g_plan);
    assert_int_equal(g_plan.n_route, HP_ROWS);
}

static void test_goal_blocked(void **state)
{
    (void)state;
    lp_default();
    map_fill(-5.0, 7.0, 1.0, 50);
    for (int i = 100; i <= 105; i++)
        for (int k = 40; k <= 50; k++) g_map.cost[CELL(i, k)] = 255;
    double gx, gy;
    assert_int_equal(hp_cell_centre_world(-5.0, 7.0, CELL(103, 44), &gx, &gy), 0);
    gx += 0.3;
    assert_int_equal(plan_to(gx, gy, &g_plan), LRV_OK);
    assert_int_equal(g_plan.goal_cell, hp_cell_of_world(-5.0, 7.0, gx, gy));
    assert_int_equal(g_plan.goal_blocked, 1);
    assert_true(g_plan.reachable);
    check_route(&g_plan);
    /* the nearest non-lethal centre, by brute force */
    int32_t best = -1;
    double bd = 1e300;
    for (int32_t c = 0; c < HP_CELLS; c++) {
        double x, y;
        if (g_map.cost[c] == 255) continue;
        assert_int_equal(hp_cell_centre_world(-5.0, 7.0, c, &x, &y), 0);
        const double d = (x - gx) * (x - gx) + (y - gy) * (y - gy);
        if (d < bd) {
            bd = d;
            best = c;
        }
    }
    assert_int_equal(g_plan.route[g_plan.n_route - 1], best);
    assert_int_equal(g_plan.cost_to_goal[best], 0);
    print_message("blocked goal: planned to cell (%d, %d), %.2f m from the goal\n", best / HP_SECTORS,
                  best % HP_SECTORS, sqrt(bd));
}

static void test_unreachable(void **state)
{
    (void)state;
    lp_default();
    map_fill(0.0, 0.0, 0.0, 50);
    for (int k = 0; k < HP_SECTORS; k++) g_map.cost[CELL(20, k)] = 255;   /* a ring at 4 m */
    assert_int_equal(plan_to(30.0, 0.0, &g_plan), LRV_OK);
    assert_int_equal(g_plan.reachable, 0);
    assert_int_equal(g_plan.n_route, 0);
    assert_int_equal(g_plan.goal_blocked, 0);
    for (int k = 0; k < HP_SECTORS; k++) {
        assert_int_equal(g_plan.cost_to_goal[CELL(0, k)], LP_UNREACHABLE);
        assert_int_equal(g_plan.cost_to_goal[CELL(19, k)], LP_UNREACHABLE);
        assert_true(g_plan.cost_to_goal[CELL(21, k)] != LP_UNREACHABLE);
    }
    /* everything lethal: nothing reachable, the goal blocked */
    map_fill(0.0, 0.0, 0.0, 255);
    assert_int_equal(plan_to(30.0, 0.0, &g_plan), LRV_OK);
    assert_int_equal(g_plan.reachable, 0);
    assert_int_equal(g_plan.goal_blocked, 1);
    assert_int_equal(g_plan.n_route, 0);
    for (int32_t c = 0; c < HP_CELLS; c++) assert_int_equal(g_plan.cost_to_goal[c], LP_UNREACHABLE);
}

/* The default costs (hp_cfg_default): known free ground (cost_min 20) is
 * preferred to unexplored ground (50) until the detour is about 2.5 times
 * longer.  A free corridor leaves along bearing b out to 40 m, then along
 * the 40 m arc to the goal, 40 m east across unexplored ground. */
static int free_cells_on_route(double bearing_deg)
{
    hp_cfg_t hc;
    hp_cfg_default(&hc);
    map_fill(0.0, 0.0, 0.0, hc.cost_unexplored);
    const int sb = (int)bearing_deg, rc = hp_row_of_range(40.0);
    for (int i = 0; i <= rc; i++)
        for (int k = -1; k <= 1; k++) g_map.cost[CELL(i, sb + k)] = hc.cost_min;
    for (int k = 0; k <= sb + 1; k++) g_map.cost[CELL(rc, k)] = hc.cost_min;
    assert_int_equal(plan_to(40.1, 0.1, &g_plan), LRV_OK);
    check_route(&g_plan);
    int n = 0;
    for (int32_t k = 0; k < g_plan.n_route; k++) n += g_map.cost[g_plan.route[k]] == hc.cost_min;
    print_message("corridor at %.0f deg (detour %.2f x): %d of %d route cells on it\n", bearing_deg,
                  (40.0 + 40.0 * bearing_deg * 3.14159265358979 / 180.0) / 40.0, n, g_plan.n_route);
    return n;
}

static void test_prefers_known_free_ground(void **state)
{
    (void)state;
    lp_default();
    assert_true(free_cells_on_route(30.0) > 120);   /* 1.5 x as long: the corridor */
    assert_true(free_cells_on_route(70.0) > 120);   /* 2.2 x */
    assert_true(free_cells_on_route(110.0) < 5);    /* 2.9 x: straight across the unexplored ground */
}

/* ---- bad input, golden ------------------------------------------------------ */

static void test_bad_input(void **state)
{
    (void)state;
    lp_default();
    map_fill(0.0, 0.0, 0.0, 50);
    assert_int_equal(plan_to(30.0, 0.0, &g_plan), LRV_OK);
    memset(&g_plan2, 0x5a, sizeof g_plan2);
    const int64_t t = g_t + 20 * MS;
    lp_in_t in = { { t, 0, 0 }, 30.0, 0.0, &g_map };
    assert_int_equal(lp_step(NULL, &in, &g_plan2), LRV_ERR_ARG);
    assert_int_equal(lp_step(&g_lp, NULL, &g_plan2), LRV_ERR_ARG);
    assert_int_equal(lp_step(&g_lp, &in, NULL), LRV_ERR_ARG);
    in.map = NULL;
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_ARG);
    in.map = &g_map;
    in.stamp.t_ns = g_t + 10 * MS;   /* not after the last step */
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_RANGE);
    in.stamp.t_ns = t;
    in.goal_x_m = NAN;
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_RANGE);
    in.goal_x_m = 2e9;
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_RANGE);
    in.goal_x_m = 30.0;
    g_map.stamp.t_ns = t + 1;   /* a map from the future */
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_RANGE);
    g_map.stamp.t_ns = t - INT64_C(2000000001);   /* older than 2 s */
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_RANGE);
    g_map.stamp.t_ns = t - INT64_C(2000000000);   /* exactly 2 s: still used, below */
    g_map.centre_x_m = INFINITY;
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_RANGE);
    g_map.centre_x_m = 0.0;
    g_map.cost_lethal = 0;
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_ERR_RANGE);
    for (size_t i = 0; i < sizeof g_plan2; i++) assert_int_equal(((const uint8_t *)&g_plan2)[i], 0x5a);
    g_map.cost_lethal = 255;
    lrv_telemetry_t tel;
    assert_int_equal(lp_telemetry(&g_lp, &tel), LRV_OK);
    assert_int_equal(tel.steps, 1);
    assert_int_equal(lp_telemetry(NULL, &tel), LRV_ERR_ARG);
    assert_int_equal(lp_step(&g_lp, &in, &g_plan2), LRV_OK);
    assert_memory_equal(g_plan2.cost_to_goal, g_plan.cost_to_goal, sizeof g_plan.cost_to_goal);
    assert_int_equal(lp_cost_at(NULL, 0, 0), LP_UNREACHABLE);
    assert_int_equal(lp_cost_at(&g_plan, NAN, 0), LP_UNREACHABLE);
}

#define GOLDEN_LRPLAN 0x838de9dcu   /* x86-64, aarch64 and i686 alike */

static void test_golden_and_heap(void **state)
{
    (void)state;
    lp_default();
    g_t = 0;   /* the hash covers the stamps: the same whatever ran before */
    uint32_t h = LRV_TEST_FNV_INIT;
    lrv_heap_guard_arm();
    for (uint32_t k = 0; k < 4; k++) {
        map_fill(1.5 * k, -2.0 * k, 0.4 * k, 50);
        for (int32_t c = 0; c < HP_CELLS; c++) {   /* blobs of cost, lethal patches */
            const uint32_t q = lrv_test_hash32((uint32_t)(c / HP_SECTORS / 6) * 977u + (uint32_t)(c % HP_SECTORS / 5) + k * 31337u);
            g_map.cost[c] = (uint8_t)(q % 7u == 0 ? 255 : 20u + q % 180u);
        }
        for (int s = 0; s < HP_SECTORS; s++) g_map.cost[s] = 30;
        assert_int_equal(plan_to(60.0 * k - 80.0, 150.0 - 70.0 * k, &g_plan), LRV_OK);
        /* up to the last field: lp_out_t has 4 bytes of tail padding where int64 is 8-aligned
         * (x86-64, aarch64) and none on i686 */
        h = lrv_test_fnv1a(h, &g_plan, offsetof(lp_out_t, cost_to_goal) + sizeof g_plan.cost_to_goal);
    }
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    print_message("golden: %08x (last route %d cells, reachable %d)\n", h, g_plan.n_route, g_plan.reachable);
    assert_true(g_plan.reachable);
    check_route(&g_plan);
    assert_int_equal(h, GOLDEN_LRPLAN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cfg),
        cmocka_unit_test(test_edge_lengths),
        cmocka_unit_test(test_dijkstra_vs_bellman_ford),
        cmocka_unit_test(test_wall),
        cmocka_unit_test(test_goal_beyond_200m),
        cmocka_unit_test(test_goal_blocked),
        cmocka_unit_test(test_unreachable),
        cmocka_unit_test(test_prefers_known_free_ground),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_golden_and_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
