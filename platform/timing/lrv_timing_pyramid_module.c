/* lrv_timing_pyramid_module.c - pyr_step on a fixed frame; see
 * lrv_timing_pyramid_module.h. */
#include "timing/lrv_timing_pyramid_module.h"
#include "timing/lrv_timing_fixture.h"

#include <stdlib.h>
#include <string.h>

#include "pyramid.h"

typedef struct {
    uint8_t left[LRV_FIXTURE_RGB_BYTES], right[LRV_FIXTURE_RGB_BYTES];
    pyr_state_t pyr;
    pyr_out_t out;
    k_plane_t plane;
} pyr_module_ctx_t;

lrv_status_t lrv_tm_pyr_module_setup(void **ctx)
{
    /* sin, cos of 12 and 3 degrees */
    const double sp = 0.20791169081775934, cp = 0.97814760073380569;
    const double s3 = 0.052335956242943835, c3 = 0.99862953475457387;
    pyr_module_ctx_t *c;
    pyr_cfg_t cfg;
    lrv_status_t st;
    int i;
    if (!ctx) return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    lrv_fixture_stereo_pair(c->left, c->right, 1u);
    pyr_cfg_default(&cfg);
    cfg.cam.fx = cfg.cam.fy = 390.0f;
    cfg.cam.cx = 255.5f;
    cfg.cam.cy = 191.5f;
    cfg.cam.baseline_m = 0.12f;
    {
        const float R[9] = { 0.0f, (float)-sp, (float)cp, -1.0f, 0.0f, 0.0f, 0.0f, (float)-cp, (float)-sp };
        memcpy(cfg.cam.R_body_cam, R, sizeof R);
        cfg.cam.t_body_cam[2] = 1.0f;
        /* flat ground's camera-frame normal (0, -cos p, -sin p) turned 3 deg about the axis */
        const double m[3] = { s3 * cp, -c3 * cp, -sp };
        for (i = 0; i < 3; i++)
            c->plane.n[i] = (float)(R[3 * i] * m[0] + R[3 * i + 1] * m[1] + R[3 * i + 2] * m[2]);
        c->plane.d = 1.0f - c->plane.n[2];
    }
    st = pyr_init(&c->pyr, &cfg);
    if (st == LRV_OK) st = lrv_tm_pyr_module_step(c);
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_pyr_module_step(void *ctx)
{
    pyr_module_ctx_t *c = ctx;
    const pyr_in_t in = { .width = c->pyr.cfg.cam.width, .height = c->pyr.cfg.cam.height, .rgb = c->left,
                          .plane = c->plane };
    return pyr_step(&c->pyr, &in, &c->out);
}

void lrv_tm_pyr_module_teardown(void *ctx)
{
    free(ctx);
}
