/* test_sim_run.c - the running simulator: scripted driving of every course,
 * the step API, byte-identical logs, and the lighting presets on a real
 * world (same geometry, the preset's light, its exposure gain, frames that
 * follow the image model). */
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
#include "sim/sim_light.h"
#include "sim/sim_render_internal.h"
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
    char *a = NULL, *b = NULL, *c = NULL;
    size_t na = 0, nb = 0, nc = 0;
    const sim_run_cfg_t def = SIM_RUN_CFG_DEFAULT;
    sim_run_cfg_t cfg = def;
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
    free(b);
    /* the light: noon named is the default; dusk is as repeatable, and another log */
    cfg = def;
    cfg.light = SIM_LIGHT_NOON;
    short_log(&b, &nb, &cfg);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    free(b);
    cfg.light = SIM_LIGHT_DUSK;
    short_log(&b, &nb, &cfg);
    short_log(&c, &nc, &cfg);
    assert_int_equal(nb, nc);
    assert_memory_equal(b, c, nb);
    assert_true(na != nb || memcmp(a, b, na) != 0);
    free(a);
    free(b);
    free(c);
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

/* ---- lighting presets ---------------------------------------------------------------------- */

#define NP (512 * 384)
static uint8_t p_rgb[SIM_LIGHT_COUNT][NP * 3], p_right[NP * 3], p_mat[SIM_LIGHT_COUNT][NP], p_cls[SIM_LIGHT_COUNT][NP];
static float p_depth[SIM_LIGHT_COUNT][NP];
static uint16_t p_oid[SIM_LIGHT_COUNT][NP];

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The q-quantile of v[0..n) (sorts v). */
static double quantile(double *v, size_t n, double q)
{
    qsort(v, n, sizeof *v, cmp_double);
    return v[(size_t)(q * (double)(n - 1) + 0.5)];
}

/* Unknown presets are refused; noon is the world's own light and
 * description; dusk and overcast light the same world (identical ground
 * truth) with sim_light_apply of its light and that preset's exposure gain.
 * The frames against the image model (sim_render.h), forest 9002 at 33 m,
 * noise, blur and exposure walk off: with the exposure gain and the haze
 * taken out, overcast is albedo x a flat ambient, so per pixel and channel
 * the ratio of a preset's surface radiance to overcast's is
 * (ambient + sun x) / overcast's ambient, x = n.s sh the sun's share.  From
 * green x follows, and from x red and blue must follow (median error under
 * 4%: the colours are the preset's light).  In shadow (x = 0) the ratio is
 * the known constant ambient / overcast's ambient: the ratio's peak must be
 * there (within 1%) for noon and for dusk; were overcast not flat, its
 * shadows or shading would spread that peak.  Dusk's ground is redder. */
static void test_sim_run_light_presets(void **state)
{
    sim_run_cfg_t cfg = SIM_RUN_CFG_DEFAULT;
    sim_lighting_t noon_light, want, lp[SIM_LIGHT_COUNT];
    float gain[SIM_LIGHT_COUNT], g;
    static double q[SIM_LIGHT_COUNT][3][NP];
    size_t nq = 0, i, n_shadow[SIM_LIGHT_COUNT] = { 0 };
    double rb[SIM_LIGHT_COUNT] = { 0 }, q0[SIM_LIGHT_COUNT][3], peak_q[SIM_LIGHT_COUNT];
    double R[9], t[3];
    lrv_cam_calib_t cal;
    int p, k, c;
    (void)state;
    cfg.light = SIM_LIGHT_COUNT;
    assert_int_equal(sim_run_open(&run, SIM_BIOME_FOREST, 9002, NULL, &cfg), LRV_ERR_RANGE);
    assert_int_equal(sim_run_step(&run, 0.1, 0, 0), LRV_ERR_STATE);
    cfg.light = (sim_light_preset_t)-1;
    assert_int_equal(sim_run_open(&run, SIM_BIOME_FOREST, 9002, NULL, &cfg), LRV_ERR_RANGE);
    cfg.noise_dn = 0.0f;
    cfg.blur_px = 0.0f;
    cfg.vary_exposure = 0;
    for (p = 0; p < SIM_LIGHT_COUNT; p++) {
        sim_eye_frame_t fr;
        char want_desc[64];
        cfg.light = (sim_light_preset_t)p;
        assert_int_equal(sim_run_open(&run, SIM_BIOME_FOREST, 9002, NULL, &cfg), LRV_OK);
        if (p == SIM_LIGHT_NOON) {
            noon_light = run.world.light;
            assert_string_equal(run.rig.description, "lrv-sim forest seed 9002 course default");
        } else {
            snprintf(want_desc, sizeof want_desc, "lrv-sim forest seed 9002 course default light %s",
                     sim_light_name((sim_light_preset_t)p));
            assert_string_equal(run.rig.description, want_desc);
        }
        assert_int_equal(sim_light_apply((sim_light_preset_t)p, &noon_light, &want, &g), LRV_OK);
        assert_memory_equal(&run.world.light, &want, sizeof want);
        assert_true(run.exposure_gain == g);
        gain[p] = g;
        for (k = 0; k < 340; k++) {         /* 33 m along the route: ground near the robot part in shadow */
            double l, r;
            sim_run_route_command(&run, &l, &r);
            assert_int_equal(sim_run_step(&run, 0.1, l, r), LRV_OK);
        }
        memset(&fr, 0, sizeof fr);
        fr.eye = LRV_EYE_LEFT;
        fr.res = LRV_RES_HIGH;
        fr.left = p_rgb[p]; fr.right = p_right;
        fr.depth_m = p_depth[p]; fr.object_id = p_oid[p]; fr.material = p_mat[p]; fr.cls = p_cls[p];
        assert_int_equal(sim_run_render(&run, &fr), LRV_OK);
        assert_true(fr.exposure == g);      /* the fixed exposure 1 times the light's gain */
        lp[p] = run.world.light;
        cal = run.rig.cam[LRV_EYE_LEFT][LRV_RES_HIGH];
        sim_camera_pose(&run.pose.truth, &cal, 0, R, t);
        sim_run_close(&run);
        if (p > 0) {                        /* the same world: every ground-truth layer identical */
            assert_memory_equal(p_depth[p], p_depth[0], sizeof p_depth[0]);
            assert_memory_equal(p_oid[p], p_oid[0], sizeof p_oid[0]);
            assert_memory_equal(p_mat[p], p_mat[0], sizeof p_mat[0]);
            assert_memory_equal(p_cls[p], p_cls[0], sizeof p_cls[0]);
        }
    }
    assert_true(gain[SIM_LIGHT_NOON] == 1.0f && gain[SIM_LIGHT_DUSK] > 1.0f && gain[SIM_LIGHT_OVERCAST] > 1.0f);
    /* Ground within 8 m, every channel between 28 and 250 under every light
     * (8-bit steps up to 4% in linear light).  Per pixel and light the surface's own linear
     * radiance: L = decode(rgb) / gain, less the haze of sim_render.h,
     * L = (1 - f) L_s + f H, f = 1 - exp(-dist / haze_m), H the sky on the
     * horizon under the pixel (horizon x the glow towards the sun). */
    for (i = 0; i < NP; i++) {
        double rc[3], dw[3], dist, hlen;
        int ok = p_cls[0][i] == SIM_CLASS_TRAVERSABLE && p_depth[0][i] > 0.0f && p_depth[0][i] < 8.0f;
        double ls[SIM_LIGHT_COUNT][3];
        for (p = 0; ok && p < SIM_LIGHT_COUNT; p++)
            for (c = 0; c < 3; c++)
                ok &= p_rgb[p][i * 3 + c] >= 28 && p_rgb[p][i * 3 + c] <= 250;
        if (!ok)
            continue;
        rc[0] = ((double)(i % 512) - cal.cx) / cal.fx;
        rc[1] = ((double)(i / 512) - cal.cy) / cal.fy;
        rc[2] = 1.0;
        for (k = 0; k < 3; k++)
            dw[k] = R[k * 3 + 0] * rc[0] + R[k * 3 + 1] * rc[1] + R[k * 3 + 2] * rc[2];
        dist = p_depth[0][i] * sqrt(rc[0] * rc[0] + rc[1] * rc[1] + 1.0);
        hlen = sqrt(dw[0] * dw[0] + dw[1] * dw[1]);
        for (p = 0; p < SIM_LIGHT_COUNT; p++) {
            const sim_lighting_t *l = &lp[p];
            double f = l->haze_m > 0.0f ? 1.0 - exp(-dist / l->haze_m) : 0.0;
            double hs = (dw[0] * l->sun_dir[0] + dw[1] * l->sun_dir[1]) / hlen;
            double glow = 1.0 + SR_GLOW * pow(hs > 0.0 ? hs : 0.0, 8.0);
            for (c = 0; c < 3; c++) {
                double lin = sr_srgb_to_linear(p_rgb[p][i * 3 + c] / 255.0) / gain[p];
                ls[p][c] = (lin - f * sr_srgb_to_linear(l->sky_horizon_rgb[c]) * glow) / (1.0 - f);
            }
        }
        for (p = 0; p < SIM_LIGHT_COUNT; p++) {
            for (c = 0; c < 3; c++)
                q[p][c][nq] = ls[p][c] / ls[SIM_LIGHT_OVERCAST][c];
            rb[p] += (double)p_rgb[p][i * 3] / p_rgb[p][i * 3 + 2];
        }
        nq++;
    }
    assert_true(nq > 20000);
    for (p = 0; p < SIM_LIGHT_COUNT; p++)
        for (c = 0; c < 3; c++)
            q0[p][c] = (double)lp[p].ambient_rgb[c] / lp[SIM_LIGHT_OVERCAST].ambient_rgb[c];
    for (p = 0; p < SIM_LIGHT_COUNT; p++) {
        /* the sun's share x = n.s sh from green, then red and blue predicted from x */
        static double err[NP];
        int hist[80], peak = 0;
        double med, p90;
        memset(hist, 0, sizeof hist);
        for (i = 0; i < nq; i++) {
            double x = 0.0, e = 0.0, r = q[p][1][i] / q0[p][1];
            if (lp[p].sun_rgb[1] > 0.0f)
                x = (r - 1.0) * lp[p].ambient_rgb[1] / lp[p].sun_rgb[1];
            x = x > 0.0 ? x : 0.0;
            for (c = 0; c < 3; c += 2) {
                double pr = q0[p][c] * (1.0 + x * lp[p].sun_rgb[c] / lp[p].ambient_rgb[c]);
                double d = fabs(q[p][c][i] / pr - 1.0);
                e = d > e ? d : e;
            }
            err[i] = e;
            n_shadow[p] += fabs(r - 1.0) < 0.04;
            if (r >= 0.8 && r < 1.2)
                hist[(int)((r - 0.8) / 0.005)]++;
        }
        for (k = 1; k < 80; k++)
            if (hist[k] > hist[peak]) peak = k;
        peak_q[p] = 0.8 + 0.005 * (peak + 0.5);
        med = quantile(err, nq, 0.5);
        p90 = quantile(err, nq, 0.9);
        print_message("# %-8s gain %.3f: %zu ground px < 8 m, mean R/B %.3f; G / overcast's G peaks at %.4f x the "
                      "ambient-only (shadow) value (%.3f), %.1f%% of px within 4%% of it; R and B predicted from G: "
                      "error median %.2f%%, 90%% %.2f%%\n",
                      sim_light_name((sim_light_preset_t)p), (double)gain[p], nq, rb[p] / nq, peak_q[p], q0[p][1],
                      100.0 * n_shadow[p] / nq, 100.0 * med, 100.0 * p90);
        /* every light's colours follow its lighting, pixel by pixel, within
         * the 8-bit steps of two frames (up to 4% each at 28 DN) */
        assert_true(med < 0.04);
        assert_true(p90 < 0.08);
    }
    /* overcast is flat: the ground noon has in shadow (a third of it here,
     * nearly all at dusk) is as bright against overcast as the constant of
     * ambient alone predicts: the peak of the ratio there within 1% */
    assert_true(n_shadow[SIM_LIGHT_NOON] > nq / 5);
    assert_true(n_shadow[SIM_LIGHT_DUSK] > nq / 2);
    assert_true(fabs(peak_q[SIM_LIGHT_NOON] - 1.0) < 0.01);
    assert_true(fabs(peak_q[SIM_LIGHT_DUSK] - 1.0) < 0.01);
    assert_int_equal(n_shadow[SIM_LIGHT_OVERCAST], nq);
    /* dusk: the ground is redder */
    assert_true(rb[SIM_LIGHT_DUSK] > 1.15 * rb[SIM_LIGHT_NOON]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sim_run_every_course_drivable),
        cmocka_unit_test(test_sim_run_log_byte_identical),
        cmocka_unit_test(test_sim_run_step_api),
        cmocka_unit_test(test_sim_run_light_presets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
