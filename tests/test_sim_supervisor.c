/* test_sim_supervisor.c - the stereo supervisor on rendered simulator frames,
 * against their ground truth (training seeds; the held-out figures come from
 * scripts/supcheck.sh).  Meadow and hills, both eyes, two frames each. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "eval/lrv_sup_eval.h"
#include "sim/sim_run.h"
#include "sup.h"
#include "eval/lrv_rig.h"

#define W 512
#define H 384

static sim_run_t g_sim;
static sup_state_t g_sup[2];   /* 3 planes + moments filter, and 1 plane without it */
static uint8_t g_l[W * H * 3], g_r[W * H * 3], g_mat[W * H], g_cls[W * H];
static float g_depth[W * H];
static uint16_t g_oid[W * H];
static sup_window_t g_win[SUP_MAX_WINDOWS];
static sup_rect_t g_rect[SUP_MAX_WINDOWS];
static sup_label_t g_lab[SUP_MAX_WINDOWS];


static void run_biome(sim_biome_t biome, uint64_t seed, lrv_sup_eval_t ev[2])
{
    memset(ev, 0, 2 * sizeof ev[0]);
    assert_int_equal(sim_run_open(&g_sim, biome, seed, "default", NULL), LRV_OK);
    for (int frame = 0; frame < 2; frame++) {
        for (int eye = 0; eye < 2; eye++) {
            sim_eye_frame_t f;
            memset(&f, 0, sizeof f);
            f.eye = (uint8_t)eye;
            f.res = LRV_RES_HIGH;
            f.left = g_l;
            f.right = g_r;
            f.depth_m = g_depth;
            f.object_id = g_oid;
            f.material = g_mat;
            f.cls = g_cls;
            assert_int_equal(sim_run_render(&g_sim, &f), LRV_OK);
            const lrv_gt_frame_t gt = { (uint8_t)eye, LRV_RES_HIGH, W, H, 0, g_depth, g_oid, g_mat, g_cls };
            for (int k = 0; k < 2; k++) {
                sup_cfg_t cfg;
                sup_cfg_default(&cfg);
                lrv_rig_cam(&g_sim.rig.cam[eye][LRV_RES_HIGH], &cfg.cam);
                if (k) {
                    cfg.planes.max_planes = 1;
                    cfg.moments_filter = 0;
                }
                assert_int_equal(sup_init(&g_sup[k], &cfg), LRV_OK);
                const sup_in_t in = { .width = W, .height = H, .left_rgb = g_l, .right_rgb = g_r };
                sup_out_t out;
                assert_int_equal(sup_step(&g_sup[k], &in, &out), LRV_OK);
                assert_true(out.supervised);
                int n = 0;
                assert_int_equal(sup_window_grid(&g_sup[k], g_win, SUP_MAX_WINDOWS, &n), LRV_OK);
                for (int i = 0; i < n; i++) g_rect[i] = g_win[i].rect;
                assert_int_equal(sup_label_windows(&g_sup[k], g_rect, n, g_lab), LRV_OK);
                lrv_sup_eval_frame(&g_sup[k], &out, g_win, g_lab, n, &gt, 12.0, &ev[k]);
            }
        }
        for (int s = 0; s < 10; s++) {   /* drive 1 s along the route */
            double l, r;
            sim_run_route_command(&g_sim, &l, &r);
            assert_int_equal(sim_run_step(&g_sim, 0.1, l, r), LRV_OK);
        }
    }
    sim_run_close(&g_sim);
    for (int k = 0; k < 2; k++) {
        const lrv_sup_eval_t *e = &ev[k];
        print_message("%s seed %llu, %s: plane error %.3f m, false obstacles %.2f%% of %lld, missed obstacles "
                      "%.2f%% of %lld, label error %.2f%% of %lld px, %lld labelled windows\n",
                      sim_biome_name(biome), (unsigned long long)seed,
                      k ? "1 plane, no filter" : "3 planes + filter", e->plane_abs_sum_m / (double)e->plane_n,
                      100.0 * lrv_sup_eval_ratio(e->pts_trav_obst, e->pts_trav), (long long)e->pts_trav,
                      100.0 * lrv_sup_eval_ratio(e->pts_lethal_ground, e->pts_lethal), (long long)e->pts_lethal,
                      100.0 * lrv_sup_eval_ratio(e->label_px_wrong, e->label_px), (long long)e->label_px,
                      (long long)e->windows_labelled);
    }
}

static void check(const lrv_sup_eval_t ev[2])
{
    const lrv_sup_eval_t *m = &ev[0], *b = &ev[1];
    assert_int_equal(m->frames_supervised, 4);
    assert_true(m->plane_n > 100000);
    assert_true(m->plane_abs_sum_m / (double)m->plane_n < 0.05);           /* true ground within 5 cm */
    assert_true(m->origin_abs_sum_m / (double)m->origin_n < 0.15);         /* ground under the robot */
    assert_true(lrv_sup_eval_ratio(m->pts_trav_obst, m->pts_trav) < 0.03);
    /* the seed's figure 4.7 argument: more planes and the filter, fewer false obstacles */
    assert_true(m->pts_trav_obst <= b->pts_trav_obst);
    assert_true(m->windows_labelled >= 40);
    assert_true(lrv_sup_eval_ratio(m->label_px_wrong, m->label_px) < 0.08);
}

static void test_sim_supervisor_meadow(void **state)
{
    (void)state;
    lrv_sup_eval_t ev[2];
    run_biome(SIM_BIOME_MEADOW, 3, ev);
    check(ev);
}

static void test_sim_supervisor_hills(void **state)
{
    (void)state;
    lrv_sup_eval_t ev[2];
    run_biome(SIM_BIOME_HILLS, 3, ev);
    check(ev);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sim_supervisor_meadow),
        cmocka_unit_test(test_sim_supervisor_hills),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
