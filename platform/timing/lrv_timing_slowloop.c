/* lrv_timing_slowloop.c - the slow loop at full ring buffers on one
 * simulated frame, whole and stage by stage; see lrv_timing_slowloop.h. */
#include "timing/lrv_timing_slowloop.h"
#include "timing/lrv_timing_fixture.h"
#include "timing/lrv_timing.h"

#include <stdlib.h>
#include <string.h>

#include "k_gray_u8.h"
#include "k_sad_stereo_u8.h"
#include "slowloop.h"
#include "eval/lrv_rig.h"
#include "rbf_centres.h"
#include "w0_rbf.h"

#define SL_TM_W 512
#define SL_TM_H 384
#define SL_TM_WARMUP 1                /* frames before the buffers are topped up */

typedef struct {
    uint8_t left[SL_TM_W * SL_TM_H * 3], right[SL_TM_W * SL_TM_H * 3];
    uint8_t gray_l[SL_TM_W * SL_TM_H], gray_r[SL_TM_W * SL_TM_H];
    int16_t disp[SL_TM_W * SL_TM_H];
    k_convfeat_weights_t conv;
    k_logreg_weights_t w0;
    k_rbf_model_t rbf;
    sl_state_t s;
    sl_out_t out;
    pyr_out_t pyr_out;
    k_plane_t plane;
    int64_t t_ns;                     /* capture time of the next frame: 2 Hz */
} sl_tm_ctx_t;

/* The fixture's frame as the next input: the same pair, 500 ms later. */
static sl_in_t next_in(sl_tm_ctx_t *c)
{
    sl_in_t in = { .width = SL_TM_W, .height = SL_TM_H, .left_rgb = c->left, .right_rgb = c->right };
    c->t_ns += INT64_C(500000000);
    in.stamp.t_ns = c->t_ns;
    return in;
}

/* Tops every ring up to cfg.ring_cap live samples: copies of the ring's own
 * samples, oldest first, or for an empty ring the frame's window features
 * with that label (a hard target).  Stamped with the last frame's capture
 * time, so the ring stays in capture order. */
static lrv_status_t fill_rings(sl_state_t *s)
{
    const int cap = s->cfg.ring_cap;
    const int64_t stamp = s->last_t_ns;
    if (s->n_win < 1) return LRV_ERR_STATE;
    for (int c = 0; c < LRV_CLASSES; c++) {
        sl_ring_t *r = &s->ring[c];
        const int32_t have = r->count;
        for (int32_t i = 0; r->count < cap && i < SL_RING_CAP; i++) {
            sl_sample_t *d = &r->s[(r->head + r->count) % cap];
            if (have > 0) {
                *d = r->s[(r->head + i % have) % cap];
            } else {
                memset(d, 0, sizeof *d);
                memcpy(d->x, s->feat[i % s->n_win], sizeof d->x);
                d->p_uq1_15[c] = 32768;
                d->t_uq1_16 = K_LOGREG_ONE_UQ1_16;
                d->label = (uint8_t)c;
            }
            d->t_ns = stamp;
            r->count++;
        }
        if (r->count != cap) return LRV_ERR_STATE;
    }
    return LRV_OK;
}

static lrv_status_t setup(void **ctx, int features)
{
    if (!ctx) return LRV_ERR_ARG;
    sl_tm_ctx_t *c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    lrv_cam_calib_t calib;
    lrv_status_t st = lrv_fixture_sim_frame(c->left, c->right, &calib);
    sl_cfg_t cfg;
    sl_cfg_default(&cfg);
    lrv_rig_cam(&calib, &cfg.sup.cam);
    cfg.features = features;
    cfg.expire_ns = SL_MAX_EXPIRE_NS;       /* the topped-up samples never expire while timed */
    cfg.clock = lrv_clock_monotonic();      /* the module's own telemetry times its steps too */
    cfg.ring_cap = SL_RING_CAP;
    if (features == SL_FEATURES_RBF) {
        if (st == LRV_OK) st = k_rbf_model_init(lrv_rbf_centres, lrv_rbf_beta_uq0_32, &c->rbf);
        cfg.rbf = &c->rbf;
        cfg.w0 = &lrv_w0_rbf;
    } else {
        (void)lrv_fixture_conv_weights(&c->conv, &c->w0);   /* trained or hashed: see the header */
        cfg.conv = &c->conv;
        cfg.w0 = &c->w0;
    }
    if (st == LRV_OK) st = sl_init(&c->s, &cfg);
    for (int i = 0; st == LRV_OK && i < SL_TM_WARMUP; i++) {
        const sl_in_t in = next_in(c);
        st = sl_step(&c->s, &in, &c->out);
    }
    if (st == LRV_OK && (!c->out.supervised || !c->out.trained || c->out.n_points == 0))
        st = LRV_ERR_STATE;   /* the frame must be supervised and train */
    if (st == LRV_OK) st = fill_rings(&c->s);
    if (st == LRV_OK) st = lrv_tm_slowloop_step(c);   /* full buffers from here on */
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    c->plane = c->out.plane;
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_slowloop_setup(void **ctx)
{
    return setup(ctx, SL_FEATURES_CONV);
}

lrv_status_t lrv_tm_slowloop_rbf_setup(void **ctx)
{
    return setup(ctx, SL_FEATURES_RBF);
}

lrv_status_t lrv_tm_slowloop_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    const sl_in_t in = next_in(c);
    const lrv_status_t st = sl_step(&c->s, &in, &c->out);
    if (st != LRV_OK) return st;
    /* a full frame: supervised, trained over every buffer full */
    return c->out.supervised && c->out.trained && c->out.conf_samples == LRV_TM_SL_SAMPLES
           ? LRV_OK : LRV_ERR_STATE;
}

lrv_status_t lrv_tm_slowloop_stereo_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    sup_state_t *sup = &c->s.sup;
    lrv_status_t st = k_gray_u8((k_dims_t){ SL_TM_W, SL_TM_H }, c->left, c->gray_l);
    if (st == LRV_OK) st = k_gray_u8((k_dims_t){ SL_TM_W, SL_TM_H }, c->right, c->gray_r);
    if (st == LRV_OK) {
        const k_dims_t dims = { SL_TM_W, SL_TM_H };
        st = k_sad_stereo_u8(&sup->stereo_ctx, &sup->cfg.stereo, dims, c->gray_l, c->gray_r, c->disp);
    }
    return st;
}

lrv_status_t lrv_tm_slowloop_sup_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    const sup_in_t in = { .width = SL_TM_W, .height = SL_TM_H, .left_rgb = c->left, .right_rgb = c->right };
    return sup_step(&c->s.sup, &in, &c->s.sup_out);
}

lrv_status_t lrv_tm_slowloop_pyr_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    const pyr_in_t in = { .width = SL_TM_W, .height = SL_TM_H, .rgb = c->left, .plane = c->plane };
    return pyr_step(&c->s.pyr, &in, &c->pyr_out);
}

lrv_status_t lrv_tm_slowloop_features_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    return sl_features(&c->s);
}

lrv_status_t lrv_tm_slowloop_labels_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    return sup_label_windows(&c->s.sup, c->s.rect, c->s.n_win, c->s.lab);
}

lrv_status_t lrv_tm_slowloop_train_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    int32_t n = 0;
    const lrv_status_t st = sl_train(&c->s, &n);
    return st == LRV_OK && n != LRV_TM_SL_SAMPLES ? LRV_ERR_STATE : st;
}

lrv_status_t lrv_tm_slowloop_classify_step(void *ctx)
{
    sl_tm_ctx_t *c = ctx;
    return sl_classify(&c->s, &c->out);
}

void lrv_tm_slowloop_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_slowloop_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const sl_tm_ctx_t *c = ctx;
    sl_telemetry_t t;
    if (!c || !out) return LRV_ERR_ARG;
    const lrv_status_t st = sl_telemetry(&c->s, &t);
    if (st == LRV_OK) *out = t.sl;
    return st;
}
