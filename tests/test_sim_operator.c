/* test_sim_operator.c - the operator's tools (sim_operator.h): the nearest
 * point of a route (hand cases on an L-shaped route, brute force on the lab
 * world's), the point at a progress, placing the vehicle (on the terrain,
 * refused inside a rock or outside the world, counters kept, the pose
 * noise's stream untouched), collisions with the lab world's wall, the
 * put-back intervention and the scripted follower going on from there, the
 * true pose, and bad input. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_course.h"
#include "sim/sim_operator.h"
#include "sim/sim_run.h"
#include "sim/sim_texture.h"

static sim_run_t run;

static int open_lab(void **state)
{
    (void)state;
    return sim_run_open(&run, SIM_BIOME_LAB, 1, NULL, NULL) == LRV_OK ? 0 : -1;
}

static int close_lab(void **state)
{
    (void)state;
    sim_run_close(&run);
    return 0;
}

/* (0,0) -> (10,0) -> (10,10), one segment per metre (21 waypoints). */
static float l_route[2 * 21];
static sim_course_t l_course;

static const sim_course_t *l_shape(void)
{
    int k;
    for (k = 0; k <= 20; k++) {
        l_route[2 * k] = (float)(k <= 10 ? k : 10);
        l_route[2 * k + 1] = (float)(k <= 10 ? 0 : k - 10);
    }
    memset(&l_course, 0, sizeof l_course);
    l_course.route = l_route;
    l_course.n_route = 21;
    l_course.length_m = 20.0f;
    return &l_course;
}

static void near(const sim_course_t *c, double x, double y, double ex, double ey, double eh, double es, double ed)
{
    sim_route_point_t p;
    assert_int_equal(sim_route_nearest(c, x, y, &p), LRV_OK);
    assert_float_equal(p.x, ex, 1e-9);
    assert_float_equal(p.y, ey, 1e-9);
    assert_float_equal(p.heading_rad, eh, 1e-12);
    assert_float_equal(p.progress_m, es, 1e-9);
    assert_float_equal(p.distance_m, ed, 1e-9);
    assert_true(p.segment + 1 < c->n_route);
}

static void test_route_nearest_hand_cases(void **state)
{
    const sim_course_t *c = l_shape();
    const double h = 1.5707963267948966;
    (void)state;
    near(c, 5.0, 3.0, 5.0, 0.0, 0.0, 5.0, 3.0);           /* beside the first leg */
    near(c, 5.5, -2.0, 5.5, 0.0, 0.0, 5.5, 2.0);          /* the other side, mid segment */
    near(c, 12.0, 4.0, 10.0, 4.0, h, 14.0, 2.0);          /* beside the second leg */
    near(c, -3.0, 1.0, 0.0, 0.0, 0.0, 0.0, sqrt(10.0));   /* before the start */
    near(c, 10.0, 15.0, 10.0, 10.0, h, 20.0, 5.0);        /* past the goal */
    near(c, 11.0, -1.0, 10.0, 0.0, 0.0, 10.0, sqrt(2.0)); /* outside the corner: the corner, first leg's end */
    near(c, 8.0, 2.0, 8.0, 0.0, 0.0, 8.0, 2.0);           /* equally near both legs: the least progress */
    near(c, 10.0, 6.0, 10.0, 6.0, h, 16.0, 0.0);          /* on the route */
}

static void test_route_at(void **state)
{
    const sim_course_t *c = l_shape();
    sim_route_point_t p;
    (void)state;
    assert_int_equal(sim_route_at(c, 0.0, &p), LRV_OK);
    assert_true(p.x == 0.0 && p.y == 0.0 && p.progress_m == 0.0 && p.segment == 0);
    assert_int_equal(sim_route_at(c, -5.0, &p), LRV_OK);
    assert_true(p.x == 0.0 && p.progress_m == 0.0);
    assert_int_equal(sim_route_at(c, 3.25, &p), LRV_OK);
    assert_float_equal(p.x, 3.25, 1e-12);
    assert_float_equal(p.y, 0.0, 1e-12);
    assert_int_equal(p.segment, 3);
    assert_int_equal(sim_route_at(c, 17.5, &p), LRV_OK);
    assert_float_equal(p.x, 10.0, 1e-12);
    assert_float_equal(p.y, 7.5, 1e-12);
    assert_float_equal(p.heading_rad, 1.5707963267948966, 1e-12);
    assert_float_equal(p.progress_m, 17.5, 1e-12);
    assert_int_equal(sim_route_at(c, 99.0, &p), LRV_OK);
    assert_true(p.x == 10.0 && p.y == 10.0);
    assert_float_equal(p.progress_m, 20.0, 1e-12);
    assert_int_equal(p.segment, 19);
    /* Round trip: the nearest point of a point on the route is itself. */
    {
        sim_route_point_t q;
        assert_int_equal(sim_route_at(c, 12.3, &p), LRV_OK);
        assert_int_equal(sim_route_nearest(c, p.x, p.y, &q), LRV_OK);
        assert_float_equal(q.progress_m, 12.3, 1e-9);
        assert_float_equal(q.distance_m, 0.0, 1e-9);
    }
}

static void test_route_bad_input(void **state)
{
    const sim_course_t *c = l_shape();
    sim_course_t short_c = *c;
    sim_route_point_t p, keep;
    (void)state;
    memset(&p, 0x5a, sizeof p);
    keep = p;
    assert_int_equal(sim_route_nearest(NULL, 0.0, 0.0, &p), LRV_ERR_ARG);
    assert_int_equal(sim_route_nearest(c, 0.0, 0.0, NULL), LRV_ERR_ARG);
    assert_int_equal(sim_route_nearest(c, NAN, 0.0, &p), LRV_ERR_RANGE);
    assert_int_equal(sim_route_nearest(c, 0.0, INFINITY, &p), LRV_ERR_RANGE);
    short_c.n_route = 1;
    assert_int_equal(sim_route_nearest(&short_c, 0.0, 0.0, &p), LRV_ERR_SIZE);
    assert_int_equal(sim_route_at(&short_c, 0.0, &p), LRV_ERR_SIZE);
    short_c.route = NULL;
    assert_int_equal(sim_route_nearest(&short_c, 0.0, 0.0, &p), LRV_ERR_ARG);
    assert_int_equal(sim_route_at(NULL, 0.0, &p), LRV_ERR_ARG);
    assert_int_equal(sim_route_at(c, 0.0, NULL), LRV_ERR_ARG);
    assert_int_equal(sim_route_at(c, NAN, &p), LRV_ERR_RANGE);
    assert_memory_equal(&p, &keep, sizeof p);
}

/* On the lab world's route, against a dense resampling (every 5 mm). */
static void test_route_nearest_brute_force(void **state)
{
    const sim_course_t *c = run.course;
    uint32_t q, k;
    uint64_t rng = 12345;
    double worst_d = 0.0, worst_s = 0.0;
    (void)state;
    for (q = 0; q < 200; q++) {
        double x, y, best = 1e30, best_s = 0.0, s0 = 0.0;
        sim_route_point_t p;
        rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
        x = c->start_x + ((double)(rng % 10000) / 10000.0 - 0.5) * 50.0;
        rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
        y = c->start_y + ((double)(rng % 10000) / 10000.0 - 0.5) * 50.0;
        for (k = 0; k + 1 < c->n_route; k++) {
            double ax = c->route[2 * k], ay = c->route[2 * k + 1], bx = c->route[2 * k + 2], by = c->route[2 * k + 3];
            double L = hypot(bx - ax, by - ay), t;
            for (t = 0.0; t <= L; t += 0.005) {
                double d = hypot(ax + (bx - ax) * t / L - x, ay + (by - ay) * t / L - y);
                if (d < best) { best = d; best_s = s0 + t; }
            }
            s0 += L;
        }
        assert_int_equal(sim_route_nearest(c, x, y, &p), LRV_OK);
        assert_true(p.distance_m <= best + 1e-9);
        assert_true(best - p.distance_m < 0.005);
        assert_float_equal(hypot(p.x - x, p.y - y), p.distance_m, 1e-9);
        if (best - p.distance_m > worst_d) worst_d = best - p.distance_m;
        /* Progress: the same point unless two parts of the route are about as near. */
        if (fabs(best_s - p.progress_m) > worst_s) worst_s = fabs(best_s - p.progress_m);
    }
    print_message("  lab route (%u waypoints, %.1f m): nearest within %.4f m of brute force, progress within %.3f m\n", c->n_route,
                  (double)c->length_m, worst_d, worst_s);
    assert_true(worst_s < 0.05);
}

/* Placing: on the terrain, counters kept, noise stream untouched; refused
 * inside a rock and outside the world, with nothing changed. */
static void test_place(void **state)
{
    const sim_course_t *c = run.course;
    sim_vehicle_t before;
    lrv_pose_t pose_before;
    lrv_pose_state_t truth;
    sim_pose_noise_t noise_before;
    double x = c->start_x + 3.0, y = c->start_y - 2.0, odo, ok_x, ok_y, ok_yaw;
    uint32_t coll;
    int i;
    (void)state;
    odo = run.veh.odometer_m;
    coll = run.veh.collisions;
    noise_before = run.pnoise;
    assert_int_equal(sim_run_place(&run, x, y, 2.5), LRV_OK);
    assert_int_equal(sim_run_truth(&run, &truth), LRV_OK);
    assert_float_equal(truth.pos[0], x, 1e-12);
    assert_float_equal(truth.pos[1], y, 1e-12);
    assert_float_equal(truth.att[2], 2.5, 1e-12);
    assert_float_equal(truth.pos[2], sim_world_height(&run.world, (float)x, (float)y), 0.05);
    for (i = 0; i < 3; i++) assert_true(truth.vel[i] == 0.0);
    assert_memory_equal(&truth, &run.pose.truth, sizeof truth);
    for (i = 0; i < 2; i++) assert_float_equal(run.pose.measured.pos[i], truth.pos[i] + run.pnoise.bias[i], 1e-12);
    assert_float_equal(run.pose.measured.att[2], truth.att[2] + run.pnoise.bias[5], 1e-12);
    assert_memory_equal(&run.pnoise, &noise_before, sizeof noise_before);
    assert_true(run.veh.odometer_m == odo);
    assert_int_equal(run.veh.collisions, coll);
    assert_int_equal(sim_run_collided(&run), 0);
    /* A yaw out of (-pi, pi] is wrapped. */
    assert_int_equal(sim_run_place(&run, x, y, 2.5 + 2.0 * 3.141592653589793), LRV_OK);
    assert_float_equal(run.pose.truth.att[2], 2.5, 1e-9);
    /* Inside a rock of the wall: refused, nothing changes. */
    before = run.veh;
    pose_before = run.pose;
    assert_int_equal(sim_run_place(&run, run.world.shapes[2].c[0], run.world.shapes[2].c[1], 0.0), LRV_ERR_STATE);
    /* Beside the end rock, outwards along the wall, the body's long axis
     * that way: overlapping it by 5 cm is refused too, 25 cm clear is not. */
    {
        const sim_shape_t *r0 = &run.world.shapes[0], *r1 = &run.world.shapes[1];
        double dx = r0->c[0] - r1->c[0], dy = r0->c[1] - r1->c[1], L = hypot(dx, dy), out = r0->half[0] + 0.5;
        dx /= L;
        dy /= L;
        assert_int_equal(sim_run_place(&run, r0->c[0] + dx * (out - 0.05), r0->c[1] + dy * (out - 0.05), atan2(dy, dx)), LRV_ERR_STATE);
        ok_x = r0->c[0] + dx * (out + 0.25);
        ok_y = r0->c[1] + dy * (out + 0.25);
        ok_yaw = atan2(dy, dx);
    }
    assert_int_equal(sim_run_place(&run, 159.9, 0.0, 0.0), LRV_ERR_RANGE);
    assert_int_equal(sim_run_place(&run, 0.0, -170.0, 0.0), LRV_ERR_RANGE);
    assert_int_equal(sim_run_place(&run, NAN, 0.0, 0.0), LRV_ERR_RANGE);
    assert_int_equal(sim_run_place(&run, 0.0, 0.0, INFINITY), LRV_ERR_RANGE);
    assert_int_equal(sim_run_place(NULL, 0.0, 0.0, 0.0), LRV_ERR_ARG);
    assert_memory_equal(&run.veh, &before, sizeof before);
    assert_memory_equal(&run.pose, &pose_before, sizeof pose_before);
    assert_int_equal(sim_run_place(&run, ok_x, ok_y, ok_yaw), LRV_OK);
    assert_int_equal(sim_run_place(&run, c->start_x, c->start_y, c->start_yaw), LRV_OK);
}

/* Driving straight at the wall collides; the put-back puts the robot on
 * the route's nearest point, facing along it; the scripted follower then
 * reaches the goal from there without a collision. */
static void drive_wall_and_put_back(lrv_pose_state_t *end, uint32_t *steps_out)
{
    const sim_course_t *c = run.course;
    sim_route_point_t where, prog;
    uint32_t coll0, steps = 0;
    int hit = 0;
    assert_int_equal(sim_run_place(&run, c->start_x, c->start_y,
                                   atan2((double)c->goal_y - c->start_y, (double)c->goal_x - c->start_x)), LRV_OK);
    coll0 = sim_run_collisions(&run);
    assert_int_equal(sim_run_progress(&run, &prog), LRV_OK);
    assert_float_equal(prog.progress_m, 0.0, 1e-6);
    while (!hit && steps++ < 400) {
        assert_int_equal(sim_run_step(&run, 0.1, 1.0, 1.0), LRV_OK);
        hit = sim_run_collided(&run);
    }
    assert_true(hit);
    assert_int_equal(sim_run_collisions(&run), coll0 + 1u);
    /* Stopped in front of the wall, about halfway. */
    {
        lrv_pose_state_t t;
        double along;
        assert_int_equal(sim_run_truth(&run, &t), LRV_OK);
        along = hypot(t.pos[0] - c->start_x, t.pos[1] - c->start_y);
        assert_true(along > 11.0 && along < 14.0);
        assert_true(sim_world_clearance(&run.world, (float)t.pos[0], (float)t.pos[1], (float)t.att[2], 1.0f, 0.7f, 1.0f, NULL) < 0.1f);
    }
    /* Still blocked: the next step is refused too and counted. */
    assert_int_equal(sim_run_step(&run, 0.1, 1.0, 1.0), LRV_OK);
    assert_int_equal(sim_run_collided(&run), 1);
    assert_int_equal(sim_run_collisions(&run), coll0 + 2u);
    /* A step that backs away is not. */
    assert_int_equal(sim_run_step(&run, 0.1, -0.5, -0.5), LRV_OK);
    assert_int_equal(sim_run_collided(&run), 0);
    /* Put back on the route's nearest point, facing along it. */
    assert_int_equal(sim_run_put_back(&run, &where), LRV_OK);
    assert_float_equal(run.veh.x, where.x, 1e-12);
    assert_float_equal(run.veh.y, where.y, 1e-12);
    assert_float_equal(run.veh.yaw, where.heading_rad, 1e-12);
    assert_true(where.distance_m > 2.0 && where.distance_m < 5.0);
    assert_true(where.progress_m > 5.0 && where.progress_m < 15.0);
    assert_int_equal(sim_run_collided(&run), 0);
    assert_int_equal(sim_run_collisions(&run), coll0 + 2u);
    assert_int_equal(sim_run_progress(&run, &prog), LRV_OK);
    assert_float_equal(prog.progress_m, where.progress_m, 1e-6);
    assert_true(prog.distance_m < 1e-6);
    /* The follower goes on from there. */
    while (!sim_run_route_done(&run) && steps++ < 2000) {
        double l, r;
        sim_run_route_command(&run, &l, &r);
        assert_int_equal(sim_run_step(&run, 0.1, l, r), LRV_OK);
        assert_int_equal(sim_run_collided(&run), 0);
    }
    assert_true(sim_run_route_done(&run));
    assert_int_equal(sim_run_collisions(&run), coll0 + 2u);
    assert_int_equal(sim_run_progress(&run, &prog), LRV_OK);
    assert_true(prog.progress_m > c->length_m - 1.0);
    assert_int_equal(sim_run_truth(&run, end), LRV_OK);
    *steps_out = steps;
}

static void test_collide_and_put_back(void **state)
{
    lrv_pose_state_t a, b;
    uint32_t na, nb;
    (void)state;
    drive_wall_and_put_back(&a, &na);
    print_message("  lab wall: collided, put back, goal after %u steps of 0.1 s at (%.2f, %.2f)\n", na, a.pos[0], a.pos[1]);
    /* Deterministic: the same sequence again gives the same end pose. */
    drive_wall_and_put_back(&b, &nb);
    assert_int_equal(na, nb);
    assert_memory_equal(&a, &b, sizeof a);
}

/* The put-back is refused where the route itself is blocked (a rock moved
 * onto it), and nothing changes. */
static void test_put_back_refused(void **state)
{
    sim_route_point_t where;
    sim_vehicle_t before;
    sim_shape_t saved = run.world.shapes[0];
    const sim_course_t *c = run.course;
    (void)state;
    assert_int_equal(sim_run_place(&run, c->start_x, c->start_y, c->start_yaw), LRV_OK);
    assert_int_equal(sim_run_step(&run, 0.1, 0.5, 0.5), LRV_OK);
    assert_int_equal(sim_run_progress(&run, &where), LRV_OK);
    before = run.veh;
    run.world.shapes[0].c[0] = (float)where.x;
    run.world.shapes[0].c[1] = (float)where.y;
    assert_int_equal(sim_run_put_back(&run, &where), LRV_ERR_STATE);
    assert_memory_equal(&run.veh, &before, sizeof before);
    run.world.shapes[0] = saved;
    assert_int_equal(sim_run_put_back(&run, &where), LRV_OK);
}

static void test_closed_run(void **state)
{
    sim_run_t closed;
    lrv_pose_state_t t;
    sim_route_point_t p;
    (void)state;
    memset(&closed, 0, sizeof closed);
    assert_int_equal(sim_run_place(&closed, 0.0, 0.0, 0.0), LRV_ERR_STATE);
    assert_int_equal(sim_run_put_back(&closed, &p), LRV_ERR_STATE);
    assert_int_equal(sim_run_put_back(NULL, &p), LRV_ERR_ARG);
    assert_int_equal(sim_run_progress(&closed, &p), LRV_ERR_STATE);
    assert_int_equal(sim_run_progress(NULL, &p), LRV_ERR_ARG);
    assert_int_equal(sim_run_progress(&run, NULL), LRV_ERR_ARG);
    assert_int_equal(sim_run_truth(&closed, &t), LRV_ERR_STATE);
    assert_int_equal(sim_run_truth(NULL, &t), LRV_ERR_ARG);
    assert_int_equal(sim_run_truth(&run, NULL), LRV_ERR_ARG);
    assert_int_equal(sim_run_collided(NULL), 0);
    assert_int_equal(sim_run_collided(&closed), 0);
    assert_int_equal(sim_run_collisions(NULL), 0u);
}

/* The lab world opens without naming a course: its one course, "wall"; the
 * run keeps its scene's material colours for pictures (grass: a texture's
 * mean, green). */
static void test_lab_opens_on_wall(void **state)
{
    sim_texture_t t;
    float grass[3];
    (void)state;
    assert_string_equal(run.course->name, SIM_COURSE_WALL);
    assert_ptr_equal(run.course, sim_world_course(&run.world, 0));
    assert_non_null(strstr(run.rig.description, "lab seed 1 course wall"));
    memset(&t, 0, sizeof t);
    assert_int_equal(sim_texture_generate(&t, SIM_MAT_GRASS, run.world.biome, &run.world.look), LRV_OK);
    assert_int_equal(sim_texture_mean_rgb(&t, grass), LRV_OK);
    free(t.rgba);
    assert_memory_equal(run.map_rgb[SIM_MAT_GRASS], grass, sizeof grass);
    assert_true(grass[1] > grass[0] && grass[1] > grass[2]);
}

/* The scripted follower drives the lab course from its start to its goal
 * without a collision, progress rising along the way. */
static void test_lab_route_drivable(void **state)
{
    const sim_course_t *c = run.course;
    sim_route_point_t p;
    double last = -1.0;
    uint32_t coll0, steps = 0;
    (void)state;
    assert_int_equal(sim_run_place(&run, c->start_x, c->start_y, c->start_yaw), LRV_OK);
    coll0 = sim_run_collisions(&run);
    while (!sim_run_route_done(&run) && steps++ < 1000) {
        double l, r;
        sim_run_route_command(&run, &l, &r);
        assert_int_equal(sim_run_step(&run, 0.1, l, r), LRV_OK);
        assert_int_equal(sim_run_progress(&run, &p), LRV_OK);
        assert_true(p.distance_m < 0.3);
        assert_true(p.progress_m >= last - 1e-6);
        last = p.progress_m;
    }
    assert_true(sim_run_route_done(&run));
    assert_int_equal(sim_run_collisions(&run), coll0);
    assert_true(hypot(run.veh.x - c->goal_x, run.veh.y - c->goal_y) < 1.0);
    print_message("  lab wall course driven by the follower in %.1f s, %u collisions\n", 0.1 * steps, sim_run_collisions(&run) - coll0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_route_nearest_hand_cases),
        cmocka_unit_test(test_route_at),
        cmocka_unit_test(test_route_bad_input),
        cmocka_unit_test(test_lab_opens_on_wall),
        cmocka_unit_test(test_route_nearest_brute_force),
        cmocka_unit_test(test_lab_route_drivable),
        cmocka_unit_test(test_place),
        cmocka_unit_test(test_collide_and_put_back),
        cmocka_unit_test(test_put_back_refused),
        cmocka_unit_test(test_closed_run),
    };
    return cmocka_run_group_tests(tests, open_lab, close_lab);
}
