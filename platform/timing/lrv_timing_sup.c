/* lrv_timing_sup.c - the stereo supervisor on one simulated 512x384 frame of
 * the left eye (forest, world seed 3, at the start of the default course):
 *  - sup_step: grey conversion, SAD stereo, points, ground planes, split,
 *    moments filter, footlines;
 *  - labels: the default window grid and the labels of all its windows.
 * The frame is rendered once in setup (OSMesa), outside the timed step. */
#include "timing/lrv_timing_sup.h"
#include "timing/lrv_timing.h"
#include "timing/lrv_timing_fixture.h"

#include <stdlib.h>
#include <string.h>

#include "sup.h"
#include "eval/lrv_rig.h"

typedef struct {
    uint8_t left[512 * 384 * 3], right[512 * 384 * 3];
    sup_state_t sup;
    sup_out_t out;
    sup_window_t win[SUP_MAX_WINDOWS];
    sup_rect_t rect[SUP_MAX_WINDOWS];
    sup_label_t lab[SUP_MAX_WINDOWS];
} sup_ctx_t;

lrv_status_t lrv_tm_sup_setup(void **ctx)
{
    sup_ctx_t *c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    lrv_cam_calib_t calib;
    lrv_status_t st = lrv_fixture_sim_frame(c->left, c->right, &calib);
    sup_cfg_t cfg;
    sup_cfg_default(&cfg);
    cfg.clock = lrv_clock_monotonic();        /* the module times its own steps too */
    lrv_rig_cam(&calib, &cfg.cam);
    if (st == LRV_OK) st = sup_init(&c->sup, &cfg);
    if (st == LRV_OK) st = lrv_tm_sup_step(c);
    if (st == LRV_OK && !c->out.supervised) st = LRV_ERR_STATE;   /* the scene must be supervised */
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_sup_step(void *ctx)
{
    sup_ctx_t *c = ctx;
    const sup_in_t in = { .width = 512, .height = 384, .left_rgb = c->left, .right_rgb = c->right };
    return sup_step(&c->sup, &in, &c->out);
}

lrv_status_t lrv_tm_sup_labels_step(void *ctx)
{
    sup_ctx_t *c = ctx;
    int n = 0;
    lrv_status_t st = sup_window_grid(&c->sup, c->win, SUP_MAX_WINDOWS, &n);
    if (st != LRV_OK) return st;
    for (int i = 0; i < n; i++) c->rect[i] = c->win[i].rect;
    return sup_label_windows(&c->sup, c->rect, n, c->lab);
}

void lrv_tm_sup_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_sup_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const sup_ctx_t *c = ctx;
    lrv_telemetry_t gp;
    if (!c || !out) return LRV_ERR_ARG;
    return sup_telemetry(&c->sup, out, &gp);
}
