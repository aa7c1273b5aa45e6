/* test_sim_vehicle.c - differential drive kinematics, terrain following,
 * libccd collisions, camera poses, pose noise and the route follower. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "sim/sim_vehicle.h"

static const double PI = 3.14159265358979323846;

static double flat(const void *ctx, double x, double y) { (void)ctx; (void)x; (void)y; return 2.0; }
/* a ramp rising 10 degrees towards +x */
static double ramp(const void *ctx, double x, double y) { (void)ctx; (void)y; return tan(10.0 * PI / 180.0) * x; }

static void run(sim_vehicle_t *v, const sim_terrain_t *t, double secs, double l, double r)
{
    int i, n = (int)lround(secs / 0.1);
    for (i = 0; i < n; i++)
        assert_int_equal(sim_vehicle_step(v, t, 0.1, l, r), LRV_OK);
}

static void test_vehicle_straight_line_and_speed_limit(void **state)
{
    sim_terrain_t t = { flat, NULL, NULL, 0 };
    sim_vehicle_t v;
    (void)state;
    assert_int_equal(sim_vehicle_init(&v, &t, 0, 0, 0), LRV_OK);
    assert_true(v.z == 2.0);
    run(&v, &t, 11.2, 5.0, 5.0);   /* asks for 5 m/s: clamped to 1.2 */
    /* 1.2 s to reach 1.2 m/s covers 0.72 m, then 10 s at 1.2 m/s */
    assert_true(fabs(v.x - 12.72) < 0.02);
    assert_true(fabs(v.y) < 1e-9);
    assert_true(fabs(v.v - 1.2) < 1e-9);
    assert_true(fabs(v.odometer_m - 12.72) < 0.02);
    assert_true(fabs(v.vel[0] - 1.2) < 1e-6);
}

/* Constant wheel speeds drive a circle of radius track/2 * (r+l)/(r-l). */
static void test_vehicle_turning_circle(void **state)
{
    sim_terrain_t t = { flat, NULL, NULL, 0 };
    sim_vehicle_t v;
    double l = 0.6, r = 1.0, R = SIM_VEHICLE_TRACK_M / 2 * (r + l) / (r - l), maxdev = 0;
    int i;
    (void)state;
    assert_int_equal(sim_vehicle_init(&v, &t, 0, 0, 0), LRV_OK);
    run(&v, &t, 3.0, l, r);         /* reach the steady state */
    for (i = 0; i < 200; i++) {
        /* centre of the circle: R to the left of the vehicle */
        static double cx, cy;
        assert_int_equal(sim_vehicle_step(&v, &t, 0.1, l, r), LRV_OK);
        if (i == 0) { cx = v.x - R * sin(v.yaw); cy = v.y + R * cos(v.yaw); }
        maxdev = fmax(maxdev, fabs(hypot(v.x - cx, v.y - cy) - R));
    }
    assert_true(maxdev < 1e-3);
    assert_true(fabs(v.w - (r - l) / SIM_VEHICLE_TRACK_M) < 1e-9);
}

static void test_vehicle_follows_ramp(void **state)
{
    sim_terrain_t t = { ramp, NULL, NULL, 0 };
    sim_vehicle_t v;
    (void)state;
    assert_int_equal(sim_vehicle_init(&v, &t, 0, 0, 0), LRV_OK);
    /* nose up the ramp: negative pitch (positive is nose down) */
    assert_true(fabs(v.pitch + 10.0 * PI / 180.0) < 1e-9);
    assert_true(fabs(v.roll) < 1e-12);
    assert_int_equal(sim_vehicle_init(&v, &t, 0, 0, PI / 2), LRV_OK);
    /* heading north, the ramp rises to the right: left side down, roll < 0 */
    assert_true(fabs(v.roll + 10.0 * PI / 180.0) < 1e-9);
    run(&v, &t, 2.0, 1.0, 1.0);
    assert_true(fabs(v.z - ramp(NULL, v.x, v.y)) < 1e-9);
}

static void test_vehicle_collision_stops(void **state)
{
    sim_shape_t wall = { { 5.0f, 0.0f, 2.5f }, { 0.2f, 3.0f, 0.5f }, 0.0f, 1, SIM_SHAPE_BOX, 0 };
    sim_shape_t tree = { { 0.0f, 0.0f, 3.0f }, { 0.3f, 0.3f, 1.0f }, 0.0f, 2, SIM_SHAPE_CYLINDER, 0 };
    sim_terrain_t t = { flat, NULL, &wall, 1 }, t2 = { flat, NULL, &tree, 1 };
    sim_vehicle_t v;
    (void)state;
    assert_int_equal(sim_vehicle_init(&v, &t, 0, 0, 0), LRV_OK);
    run(&v, &t, 10.0, 1.0, 1.0);
    /* stops with its nose (x + 0.5) at the wall face (4.8), within one substep */
    assert_true(v.collided);
    assert_true(v.collisions > 0);
    assert_true(v.x + 0.5 <= 4.8 + 1e-9);
    assert_true(v.x + 0.5 > 4.8 - 0.03);
    assert_true(v.v == 0.0);
    /* backing away is allowed */
    run(&v, &t, 1.0, -0.5, -0.5);
    assert_false(v.collided);
    /* starting inside an obstacle is refused */
    assert_int_equal(sim_vehicle_init(&v, &t2, 0.2, 0, 0), LRV_ERR_STATE);
    assert_int_equal(sim_vehicle_step(&v, &t, 0.0, 1, 1), LRV_ERR_ARG);
    assert_int_equal(sim_vehicle_step(&v, &t, 0.1, NAN, 1), LRV_ERR_ARG);
}

static void test_collide_shapes_analytic(void **state)
{
    sim_shape_t a = { { 0, 0, 0 }, { 1, 0.5f, 0.5f }, 0, 1, SIM_SHAPE_BOX, 0 };
    sim_shape_t b = { { 2.05f, 0, 0 }, { 1, 0.5f, 0.5f }, 0, 2, SIM_SHAPE_BOX, 0 };
    sim_shape_t c = { { 0, 1.2f, 0 }, { 0.65f, 0.65f, 0.5f }, 0, 3, SIM_SHAPE_CYLINDER, 0 };
    (void)state;
    assert_false(sim_shapes_intersect(&a, &b));   /* 0.05 m gap */
    b.c[0] = 1.95f;
    assert_true(sim_shapes_intersect(&a, &b));
    b.yaw = (float)(PI / 4);   /* rotated 45 deg: reaches 1.5 / sqrt(2) = 1.0607 towards -x */
    b.c[0] = 1.0f + 1.0607f - 0.02f;
    assert_true(sim_shapes_intersect(&a, &b));
    b.c[0] = 1.0f + 1.0607f + 0.02f;
    assert_false(sim_shapes_intersect(&a, &b));
    c.half[0] = c.half[1] = 0.75f;   /* reaches y = 0.45 < 0.5: overlap */
    assert_true(sim_shapes_intersect(&a, &c));
    c.half[0] = c.half[1] = 0.65f;
    assert_false(sim_shapes_intersect(&a, &c));
}

/* The left camera of the left eye, for a vehicle at rest on flat ground
 * facing east: 1 m up, optical axis yawed +22 deg and pitched 12 deg down. */
static void test_camera_pose_from_rig(void **state)
{
    lrv_log_header_t h;
    lrv_pose_state_t body;
    double R[9], t[3], Rr[9], tr[3];
    (void)state;
    lrv_log_default_rig(&h);
    memset(&body, 0, sizeof body);
    body.pos[0] = 10; body.pos[1] = 20; body.pos[2] = 3;
    sim_camera_pose(&body, &h.cam[LRV_EYE_LEFT][LRV_RES_HIGH], 0, R, t);
    assert_true(fabs(t[2] - 4.0) < 1e-6);
    assert_true(fabs(atan2(R[5], R[2]) - 22.0 * PI / 180.0) < 1e-6);
    assert_true(fabs(asin(-R[8]) - 12.0 * PI / 180.0) < 1e-6);
    sim_camera_pose(&body, &h.cam[LRV_EYE_LEFT][LRV_RES_HIGH], 1, Rr, tr);
    assert_true(fabs(hypot(hypot(tr[0] - t[0], tr[1] - t[1]), tr[2] - t[2]) - 0.12) < 1e-6);
    /* the right camera sits along +x of the camera (to the right) */
    assert_true(fabs((tr[0] - t[0]) * R[0] + (tr[1] - t[1]) * R[3] + (tr[2] - t[2]) * R[6] - 0.12) < 1e-6);
    assert_memory_equal(R, Rr, sizeof R);
    /* yawing the body by 90 deg yaws the camera too */
    body.att[2] = PI / 2;
    sim_camera_pose(&body, &h.cam[LRV_EYE_LEFT][LRV_RES_HIGH], 0, R, t);
    assert_true(fabs(atan2(R[5], R[2]) - (90.0 + 22.0) * PI / 180.0) < 1e-6);
}

/* Errors have the configured spread, wander slowly, and repeat per seed. */
static void test_pose_noise_statistics(void **state)
{
    sim_pose_noise_t n, n2;
    lrv_pose_state_t truth, m, m2;
    double sum = 0, sum2 = 0, jump = 0, prev = 0;
    int i, N = 20000;
    (void)state;
    memset(&truth, 0, sizeof truth);
    sim_pose_noise_init(&n, NULL, 7);
    sim_pose_noise_init(&n2, NULL, 7);
    for (i = 0; i < N; i++) {
        double e;
        sim_pose_noise_apply(&n, 0.1, &truth, &m);
        sim_pose_noise_apply(&n2, 0.1, &truth, &m2);
        assert_memory_equal(&m, &m2, sizeof m);
        e = m.pos[0];
        sum += e; sum2 += e * e;
        if (i) jump += fabs(e - prev);
        prev = e;
    }
    {
        double mean = sum / N, sd = sqrt(sum2 / N - mean * mean);
        /* bias 0.5 and white 0.1: total 0.51; 2000 s is ~33 bias times, so
         * the sample spread is itself uncertain by ~15% */
        assert_true(sd > 0.3 && sd < 0.75);
        /* consecutive samples differ by the white part, not the bias */
        assert_true(jump / (N - 1) < 0.2);
    }
    sim_pose_noise_init(&n2, NULL, 8);
    sim_pose_noise_apply(&n2, 0.1, &truth, &m2);
    assert_true(m2.pos[0] != m.pos[0]);
}

/* The follower drives an L-shaped route to its goal without leaving it. */
static void test_follow_l_route(void **state)
{
    static const double route[][2] = { { 0, 0 }, { 10, 0 }, { 10, 8 }, { 4, 14 } };
    sim_terrain_t t = { flat, NULL, NULL, 0 };
    sim_vehicle_t v;
    sim_follow_t f;
    double worst = 0;
    int i;
    (void)state;
    assert_int_equal(sim_follow_init(&f, route, 4, 1.0), LRV_OK);
    assert_int_equal(sim_vehicle_init(&v, &t, 0, 0, 0.3), LRV_OK);
    for (i = 0; i < 600 && !f.done; i++) {
        double l, r, d = 1e9;
        int s;
        sim_follow_step(&f, &v, &l, &r);
        assert_int_equal(sim_vehicle_step(&v, &t, 0.1, l, r), LRV_OK);
        for (s = 0; s < 3; s++) {   /* distance to the polyline */
            double ax = route[s][0], ay = route[s][1], bx = route[s + 1][0], by = route[s + 1][1];
            double u = ((v.x - ax) * (bx - ax) + (v.y - ay) * (by - ay)) / ((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
            u = u < 0 ? 0 : u > 1 ? 1 : u;
            d = fmin(d, hypot(v.x - ax - u * (bx - ax), v.y - ay - u * (by - ay)));
        }
        worst = fmax(worst, d);
    }
    print_message("# follower: %d steps, at (%.2f, %.2f), worst deviation %.2f m\n", i, v.x, v.y, worst);
    assert_true(f.done);
    assert_true(hypot(v.x - 4, v.y - 14) < 1.0);
    assert_true(worst < 0.8);
    assert_int_equal(sim_follow_init(&f, route, 1, 1.0), LRV_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vehicle_straight_line_and_speed_limit),
        cmocka_unit_test(test_vehicle_turning_circle),
        cmocka_unit_test(test_vehicle_follows_ramp),
        cmocka_unit_test(test_vehicle_collision_stops),
        cmocka_unit_test(test_collide_shapes_analytic),
        cmocka_unit_test(test_camera_pose_from_rig),
        cmocka_unit_test(test_pose_noise_statistics),
        cmocka_unit_test(test_follow_l_route),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
