/* test_sim_run.c - the running simulator: scripted driving of every course,
 * the step API, and byte-identical logs. */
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
#include "sim/sim_run.h"

static double height_cb(const void *ctx, double x, double y)
{
    return sim_world_height((const sim_world_t *)ctx, (float)x, (float)y);
}

/* The reference route of every course of every biome is driven by the
 * scripted follower to its goal without a single collision. */
static void test_sim_run_every_course_drivable(void **state)
{
    static sim_world_t w;
    static double route[4096][2];
    int b;
    uint32_t c, i;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        assert_int_equal(sim_world_generate(&w, (sim_biome_t)b, 7), LRV_OK);
        for (c = 0; c < sim_world_course_count(&w); c++) {
            const sim_course_t *co = sim_world_course(&w, c);
            sim_terrain_t t = { height_cb, &w, w.shapes, w.n_shapes };
            sim_vehicle_t v;
            sim_follow_t f;
            int steps = 0;
            assert_true(co->n_route <= 4096);
            for (i = 0; i < co->n_route; i++) {
                route[i][0] = co->route[2 * i];
                route[i][1] = co->route[2 * i + 1];
            }
            assert_int_equal(sim_vehicle_init(&v, &t, co->start_x, co->start_y, co->start_yaw), LRV_OK);
            assert_int_equal(sim_follow_init(&f, (const double (*)[2])route, co->n_route, 1.2), LRV_OK);
            while (!f.done && steps++ < 6000) {
                double l, r;
                sim_follow_step(&f, &v, &l, &r);
                assert_int_equal(sim_vehicle_step(&v, &t, 0.1, l, r), LRV_OK);
            }
            print_message("# %s %s: %.0f m route, %.1f m driven in %.1f s, %u collisions\n",
                          sim_biome_name((sim_biome_t)b), co->name, (double)co->length_m, v.odometer_m,
                          steps * 0.1, (unsigned)v.collisions);
            assert_true(f.done);
            assert_int_equal(v.collisions, 0);
            assert_true(hypot(v.x - co->goal_x, v.y - co->goal_y) < 1.0);
        }
        sim_world_free(&w);
    }
}

#define LW 160
#define LH 120
static uint8_t la[LW * LH * 3], ra[LW * LH * 3];
static uint8_t hl[512 * 384 * 3], hr[512 * 384 * 3], hc[512 * 384];
static float hd[512 * 384];
static sim_run_t run;

/* Records a short log (3 high-resolution frames, 15 low-resolution pairs
 * per eye) into memory. */
static void short_log(char **buf, size_t *size, const sim_run_cfg_t *cfg)
{
    lrv_log_writer_t w;
    FILE *f = open_memstream(buf, size);
    int step, e;
    assert_non_null(f);
    assert_int_equal(sim_run_open(&run, SIM_BIOME_FOREST, 5, "cul-de-sac", cfg), LRV_OK);
    assert_int_equal(lrv_log_writer_open_stream(&w, f, &run.rig, NULL), LRV_OK);
    for (step = 0; step < 15; step++) {
        double l, r;
        uint64_t t = (uint64_t)step * 100000000ull;
        for (e = 0; e < LRV_EYE_COUNT; e++) {
            sim_eye_frame_t fr;
            lrv_stereo_frame_t sf;
            memset(&fr, 0, sizeof fr);
            fr.eye = (uint8_t)e;
            fr.res = step % 5 == 0 ? LRV_RES_HIGH : LRV_RES_LOW;
            fr.left = fr.res == LRV_RES_HIGH ? hl : la;
            fr.right = fr.res == LRV_RES_HIGH ? hr : ra;
            assert_int_equal(sim_run_render(&run, &fr), LRV_OK);
            sf.eye = fr.eye; sf.res = fr.res; sf.width = fr.width; sf.height = fr.height;
            sf.frame = fr.frame; sf.exposure = fr.exposure; sf.left = fr.left; sf.right = fr.right;
            assert_int_equal(lrv_log_write_stereo(&w, t, &sf), LRV_OK);
        }
        assert_int_equal(lrv_log_write_pose(&w, t, &run.pose), LRV_OK);
        sim_run_route_command(&run, &l, &r);
        assert_int_equal(sim_run_step(&run, 0.1, l, r), LRV_OK);
    }
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    fclose(f);
    sim_run_close(&run);
}

static void test_sim_run_log_byte_identical(void **state)
{
    char *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    sim_run_cfg_t cfg = SIM_RUN_CFG_DEFAULT;
    (void)state;
    short_log(&a, &na, &cfg);
    short_log(&b, &nb, &cfg);
    assert_true(na > 1000000);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    free(b);
    /* without noise and exposure changes the images differ: the options act */
    cfg.noise_dn = 0.0f;
    cfg.vary_exposure = 0;
    short_log(&b, &nb, &cfg);
    assert_true(na != nb || memcmp(a, b, na) != 0);
    free(a);
    free(b);
}

/* The step API: wheel commands move the robot, the pose comes true and
 * measured, the camera frames come with their ground truth. */
static void test_sim_run_step_api(void **state)
{
    sim_run_cfg_t cfg = SIM_RUN_CFG_DEFAULT;
    sim_eye_frame_t fr;
    double x0, y0;
    size_t i, sky = 0, lethal = 0, n = 512 * 384;
    int k;
    (void)state;
    assert_int_equal(sim_run_open(&run, SIM_BIOME_MEADOW, 2, "nowhere", &cfg), LRV_ERR_NOT_FOUND);
    assert_int_equal(sim_run_open(&run, SIM_BIOME_MEADOW, 2, NULL, &cfg), LRV_OK);
    x0 = run.pose.truth.pos[0];
    y0 = run.pose.truth.pos[1];
    for (k = 0; k < 20; k++)
        assert_int_equal(sim_run_step(&run, 0.1, 1.0, 1.0), LRV_OK);
    /* 2 s of 1 m/s from rest with 1 m/s^2: 1.5 m along the start heading */
    assert_true(fabs(hypot(run.pose.truth.pos[0] - x0, run.pose.truth.pos[1] - y0) - 1.5) < 0.05);
    assert_true(run.pose.flags & LRV_POSE_F_TRUTH);
    assert_true(run.pose.measured.pos[0] != run.pose.truth.pos[0]);
    assert_true(fabs(run.pose.measured.pos[0] - run.pose.truth.pos[0]) < 3.0);
    memset(&fr, 0, sizeof fr);
    fr.eye = LRV_EYE_RIGHT;
    fr.res = LRV_RES_HIGH;
    fr.left = hl; fr.right = hr; fr.depth_m = hd; fr.cls = hc;
    assert_int_equal(sim_run_render(&run, &fr), LRV_OK);
    assert_int_equal(fr.width, 512);
    assert_int_equal(fr.height, 384);
    assert_true(fr.exposure > 0.75f && fr.exposure < 1.3f);
    for (i = 0; i < n; i++) {
        sky += hc[i] == SIM_CLASS_SKY;
        lethal += hc[i] == SIM_CLASS_LETHAL;
        if (hc[i] == SIM_CLASS_SKY) assert_true(hd[i] == 0.0f);
        else assert_true(hd[i] > 0.1f && hd[i] < 2100.0f);
    }
    /* the camera looks 12 deg down: ground fills most of the view, sky some */
    assert_true(sky > n / 50 && sky < n / 2);
    print_message("# right eye at 2 s: %.1f%% sky, %.1f%% lethal\n", 100.0 * sky / n, 100.0 * lethal / n);
    fr.eye = 3;
    assert_int_equal(sim_run_render(&run, &fr), LRV_ERR_RANGE);
    sim_run_close(&run);
    assert_int_equal(sim_run_step(&run, 0.1, 0, 0), LRV_ERR_STATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sim_run_every_course_drivable),
        cmocka_unit_test(test_sim_run_log_byte_identical),
        cmocka_unit_test(test_sim_run_step_api),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
