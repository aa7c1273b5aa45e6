/* test_sim_drive.c - the closed loop (platform/nav/nav_drive.h) on the lab
 * world's wall course: a row of rocks across the straight line from start
 * to goal that the robot must go round.  Every module runs for real (both
 * eyes' fast and slow loops on OSMesa frames, the short-range maps, the
 * h-polar map, Dijkstra, the libccd arc checks, the controller); the
 * operator and the scoring use ground truth.  Also: the same configuration
 * gives the same trajectory, bad configurations are refused by name, and
 * the path plot is written. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "nav/nav_drive.h"
#include "sim/sim_course.h"
#include "sim/sim_world.h"

static nd_cfg_t lab_cfg(double limit_s)
{
    nd_cfg_t c;
    nd_cfg_default(&c);
    c.biome = SIM_BIOME_LAB;
    c.seed = 1;
    c.course = "wall";
    c.long_range = 1;
    c.time_limit_s = limit_s;
    c.progress = 0;
    return c;
}

/* Where the driven path crosses the wall's centre line (gate: its two ends'
 * x, y), as a fraction of the wall from its first end (0) to its second (1);
 * NAN if it never does. */
static double wall_crossing(const nd_result_t *r, const float *gate)
{
    const double ax = gate[0], ay = gate[1], dx = gate[2] - gate[0], dy = gate[3] - gate[1];
    const double len2 = dx * dx + dy * dy;
    for (uint32_t k = 1; k < r->n_path; k++) {
        const double x0 = r->path_xy[2 * k - 2] - ax, y0 = r->path_xy[2 * k - 1] - ay;
        const double x1 = r->path_xy[2 * k] - ax, y1 = r->path_xy[2 * k + 1] - ay;
        const double s0 = dx * y0 - dy * x0, s1 = dx * y1 - dy * x1;   /* sides of the line */
        if ((s0 < 0.0) == (s1 < 0.0)) continue;
        const double f = s0 / (s0 - s1);
        const double px = x0 + f * (x1 - x0), py = y0 + f * (y1 - y0);
        return (px * dx + py * dy) / len2;
    }
    return NAN;
}

static void test_wall_course(void **state)
{
    (void)state;
    const nd_cfg_t cfg = lab_cfg(120.0);
    nd_result_t r;
    assert_int_equal(nd_run(&cfg, &r), LRV_OK);
    printf("  wall course: %s in %.1f s, %.1f m driven, %u interventions, %u collisions\n",
           r.reached_goal ? "goal" : "no goal", r.time_s, r.distance_m, r.interventions, r.collisions);
    assert_true(r.reached_goal);
    assert_true(r.goal_dist_m <= 2.0);
    assert_int_equal(r.collisions, 0);
    assert_int_equal(r.interventions, 0);
    assert_true(r.time_s < 90.0);                       /* 28 m straight; the route is 30.6 m */
    assert_true(r.distance_m > r.straight_m - 2.5);     /* it drove there, no jumps */
    /* It went round an end of the wall, not through it. */
    sim_world_t w;
    const sim_course_t *c;
    assert_int_equal(sim_world_generate(&w, SIM_BIOME_LAB, 1), LRV_OK);
    assert_int_equal(sim_world_find_course(&w, "wall", &c), LRV_OK);
    assert_int_equal(c->n_barrier, 2);                  /* the wall's centre line, end to end */
    const double f = wall_crossing(&r, c->barrier);
    printf("  crossed the wall's line at %.2f of its length from one end\n", f);
    assert_false(isnan(f));
    assert_true(f < 0.0 || f > 1.0);
    sim_world_free(&w);
    /* Every loop ran at its rate, with no module error. */
    assert_int_equal(r.loops[ND_LOOP_FAST].steps, 2 * r.ticks);
    assert_int_equal(r.loops[ND_LOOP_SLOW].steps, 2 * r.slow_frames);
    assert_int_equal(r.slow_frames, (r.ticks + ND_SLOW_EVERY - 1) / ND_SLOW_EVERY);
    assert_int_equal(r.loops[ND_LOOP_PLAN_SHORT].steps, r.ticks);
    assert_int_equal(r.loops[ND_LOOP_PLAN_LONG].steps, r.slow_frames);
    for (int l = 0; l < ND_LOOPS; l++) assert_int_equal(r.step_errors[l], 0);
    /* The map knows the ground it drove over: the 0-5 m band. */
    const nd_acc_t *a = &r.acc[0];
    assert_true(r.acc_evals == r.slow_frames);
    assert_true(a->known > a->cells / 2);
    assert_true((double)a->correct >= 0.85 * (double)a->known);
    nd_result_free(&r);
}

static void test_deterministic(void **state)
{
    (void)state;
    nd_cfg_t cfg = lab_cfg(6.0);
    cfg.map_accuracy = 0;
    nd_result_t a, b;
    assert_int_equal(nd_run(&cfg, &a), LRV_OK);
    assert_int_equal(nd_run(&cfg, &b), LRV_OK);
    assert_int_equal(a.ticks, 60);
    assert_int_equal(a.n_path, b.n_path);
    assert_memory_equal(a.path_xy, b.path_xy, (size_t)a.n_path * 2 * sizeof(float));
    assert_memory_equal(a.sp_reason, b.sp_reason, sizeof a.sp_reason);
    assert_true(a.distance_m == b.distance_m);
    assert_true(a.distance_m > 2.0);                   /* it moved */
    nd_result_free(&a);
    nd_result_free(&b);
}

static void test_bad_config(void **state)
{
    (void)state;
    nd_cfg_t cfg = lab_cfg(0.0);
    nd_result_t r;
    assert_int_equal(nd_run(&cfg, &r), LRV_ERR_ARG);
    assert_non_null(strstr(r.err, "time_limit_s"));
    cfg = lab_cfg(10.0);
    cfg.extractor = 99;
    assert_int_equal(nd_run(&cfg, &r), LRV_ERR_ARG);
    assert_non_null(strstr(r.err, "extractor"));
    cfg = lab_cfg(10.0);
    cfg.course = "no-such-course";
    assert_int_equal(nd_run(&cfg, &r), LRV_ERR_NOT_FOUND);
    assert_non_null(strstr(r.err, "no such course"));
    nd_result_free(&r);
    assert_int_equal(nd_run(NULL, &r), LRV_ERR_ARG);
}

static void test_plot(void **state)
{
    (void)state;
    const float xy[6] = { 0.0f, 0.0f, 5.0f, 1.0f, 10.0f, -1.0f };
    const nd_mark_t mark = { 5.0, 1.0, 3.0, 1 };
    const nd_path_t p = { "a path", xy, 3, &mark, 1, 1 };
    char path[64], err[128];
    snprintf(path, sizeof path, "/tmp/lrv_test_drive_%d.png", (int)getpid());
    assert_int_equal(nd_plot_paths(SIM_BIOME_LAB, 1, "wall", &p, 1, path, err, sizeof err), LRV_OK);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(st.st_size > 1000);
    unlink(path);
    assert_int_not_equal(nd_plot_paths(SIM_BIOME_LAB, 1, "nowhere", &p, 1, path, err, sizeof err), LRV_OK);
    assert_non_null(strstr(err, "nowhere"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_config),
        cmocka_unit_test(test_plot),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_wall_course),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
