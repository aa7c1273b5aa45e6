/* lrv_bench_convfeat.c - conv and RBF features of one pyramid row against
 * their float twins; see lrv_bench_convfeat.h. */
#include "bench/lrv_bench_convfeat.h"
#include "timing/lrv_timing_fixture.h"

#include "eval/lrv_rig.h"
#include "k_convfeat_s16.h"
#include "k_rbf_u8.h"
#include "pyramid.h"
#include "rbf_centres.h"
#include "sup.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FW 512
#define FH 384
#define NF K_CONVFEAT_FEATURES
#define MAXN K_CONVFEAT_N_OUT(PYR_MAX_W)

typedef struct {
    int row, w, n;                           /* the row, its width and windows */
    int trained;
    k_convfeat_weights_t q;
    k_convfeat_weights_ref_t f;
    k_logreg_weights_t w0;                   /* unused here; lrv_fixture_conv_weights fills it */
    int16_t yuv[PYR_ROW_YUV_MAX];
    float yuv_f[PYR_ROW_YUV_MAX];
    uint32_t scratch[(K_CONVFEAT_S16_BUFFER_SIZE(PYR_MAX_W) + 3) / 4];
    double ref_scratch[K_CONVFEAT_S16_REF_BUFFER_SIZE / sizeof(double)];
    k_ctx_t kctx, ref_ctx;                   /* over scratch and ref_scratch, made at setup */
    int16_t feat[MAXN * NF];
    float feat_f[MAXN * NF];
    /* RBF */
    k_rbf_model_t rbf;
    k_rbf_model_ref_t rbf_ref;
    uint8_t y8[PYR_ROW_H * PYR_MAX_W], u8[PYR_ROW_H * PYR_MAX_W], v8[PYR_ROW_H * PYR_MAX_W];
    int16_t rfeat[MAXN * K_RBF_CENTRES];
    double rfeat_d[MAXN * K_RBF_CENTRES];
} cf_ctx_t;

/* The frame, its plane 0 and pyramid: keeps the row with the most windows. */
static lrv_status_t make_row(cf_ctx_t *c)
{
    static uint8_t left[FW * FH * 3], right[FW * FH * 3];   /* setup only */
    static sup_state_t sup;
    static sup_out_t so;
    static pyr_state_t pyr;
    static pyr_out_t po;
    lrv_cam_calib_t calib;
    sup_cfg_t scfg;
    pyr_cfg_t pcfg;
    int k, best = -1;
    lrv_status_t st = lrv_fixture_sim_frame(left, right, &calib);
    if (st != LRV_OK) return st;
    sup_cfg_default(&scfg);
    lrv_rig_cam(&calib, &scfg.cam);
    pyr_cfg_default(&pcfg);
    pcfg.cam = scfg.cam;
    if ((st = sup_init(&sup, &scfg)) != LRV_OK) return st;
    {
        const sup_in_t in = { .width = FW, .height = FH, .left_rgb = left, .right_rgb = right };
        if ((st = sup_step(&sup, &in, &so)) != LRV_OK) return st;
    }
    if (!so.supervised || so.planes.n_planes < 1) return LRV_ERR_STATE;
    if ((st = pyr_init(&pyr, &pcfg)) != LRV_OK) return st;
    const pyr_in_t pin = { .width = FW, .height = FH, .rgb = left, .plane = so.planes.planes[0].plane };
    if ((st = pyr_step(&pyr, &pin, &po)) != LRV_OK) return st;
    for (k = 0; k < PYR_ROWS; k++)
        if (best < 0 || po.rows[k].n_windows > po.rows[best].n_windows) best = k;
    {
        const int16_t *yuv = po.yuv[best];
        size_t i, len;
        c->w = po.rows[best].width;
        if (c->w < K_CONVFEAT_WIN_W || c->w > PYR_MAX_W) return LRV_ERR_STATE;
        len = (size_t)3 * PYR_ROW_H * (size_t)c->w;
        memcpy(c->yuv, yuv, len * sizeof c->yuv[0]);
        for (i = 0; i < len; i++) c->yuv_f[i] = (float)ldexp(c->yuv[i], -K_CONVFEAT_IN_FRAC);   /* exact */
    }
    c->row = best;
    c->n = K_CONVFEAT_N_OUT(c->w);
    return c->n == po.rows[best].n_windows ? LRV_OK : LRV_ERR_STATE;
}

lrv_status_t lrv_bench_convfeat_setup(void **ctx)
{
    cf_ctx_t *c;
    lrv_status_t st;
    int j, i;
    if (!ctx) return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    st = make_row(c);
    if (st == LRV_OK) {
        c->trained = lrv_fixture_conv_weights(&c->q, &c->w0);
        lrv_fixture_conv_weights_ref(&c->q, &c->f);
        st = k_rbf_model_init(lrv_rbf_centres, lrv_rbf_beta_uq0_32, &c->rbf);
    }
    if (st == LRV_OK) st = k_ctx_init(&c->kctx, c->scratch, sizeof c->scratch);
    if (st == LRV_OK) st = k_ctx_init(&c->ref_ctx, c->ref_scratch, sizeof c->ref_scratch);
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    memcpy(c->rbf_ref.centre, lrv_rbf_centres, sizeof c->rbf_ref.centre);
    for (j = 0; j < K_RBF_CENTRES; j++) c->rbf_ref.beta[j] = ldexp((double)lrv_rbf_beta_uq0_32[j], -32);
    for (i = 0; i < PYR_ROW_H * c->w; i++) {
        const int n = PYR_ROW_H * c->w;
        c->y8[i] = pyr_u8_of_y_q5_10(c->yuv[i]);   /* the slow loop's RBF input mapping */
        c->u8[i] = pyr_u8_of_uv_q5_10(c->yuv[n + i]);
        c->v8[i] = pyr_u8_of_uv_q5_10(c->yuv[2 * n + i]);
    }
    *ctx = c;
    return LRV_OK;
}

void lrv_bench_convfeat_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_bench_convfeat_lrv(void *ctx)
{
    cf_ctx_t *c = ctx;
    const k_dims_t dims = { c->w, PYR_ROW_H };
    int32_t n = 0;
    lrv_status_t st = k_convfeat_s16(&c->kctx, &c->q, dims, c->yuv, c->feat, &n);
    return st == LRV_OK && n != c->n ? LRV_ERR_STATE : st;
}

lrv_status_t lrv_bench_convfeat_ref(void *ctx)
{
    cf_ctx_t *c = ctx;
    const k_dims_t dims = { c->w, PYR_ROW_H };
    int32_t n = 0;
    lrv_status_t st = k_convfeat_s16_ref(&c->ref_ctx, &c->f, dims, c->yuv_f, c->feat_f, &n);
    return st == LRV_OK && n != c->n ? LRV_ERR_STATE : st;
}

lrv_status_t lrv_bench_convfeat_check(void *ctx, char *note, size_t note_len)
{
    cf_ctx_t *c = ctx;
    double bound[NF], worst = 0.0, worst_lsb_bound = 0.0;
    int o, t, i, j, k, over = 0, sat = 0;
    /* exact input: the kernel's own roundings (tests/test_convfeat.c's
     * bound), plus what a bias of more than 24 significant bits lost on its
     * way into the float twin */
    double e1[K_CONVFEAT_MAPS1];
    for (o = 0; o < K_CONVFEAT_MAPS1; o++)
        e1[o] = ldexp(1.0, -15)
                + fabs((double)c->f.b1[o] - ldexp(c->q.b1[o], -(K_CONVFEAT_IN_FRAC + c->q.w1_frac)));
    for (o = 0; o < NF; o++)
        bound[o] = ldexp(1.0, -15) + ldexp(1.0, -24) + 1e-9
                   + fabs((double)c->f.b2[o] - ldexp(c->q.b2[o], -(K_CONVFEAT_OUT_FRAC + c->q.w2_frac)));
    for (t = 0; t < K_CONVFEAT_KERNELS2; t++) {
        double s = 0.0;
        for (i = 0; i < K_CONVFEAT_K2_H; i++)
            for (j = 0; j < K_CONVFEAT_K2_W; j++) s += fabs((double)c->f.w2[t][i][j]);
        bound[k_convfeat_table[t][1]] += s * e1[k_convfeat_table[t][0]];
    }
    for (k = 0; k < c->n; k++)
        for (o = 0; o < NF; o++) {
            const double fx = ldexp(c->feat[k * NF + o], -K_CONVFEAT_OUT_FRAC), r = c->feat_f[k * NF + o];
            const double e = fabs(fx - r);
            over += e > bound[o];
            sat += fabs(r) >= 1.0;
            if (e > worst) worst = e;
        }
    for (o = 0; o < NF; o++)
        if (bound[o] * 16384.0 > worst_lsb_bound) worst_lsb_bound = bound[o] * 16384.0;
    snprintf(note, note_len,
             "row %d, %d px, %d windows, %s weights, %s path: max |fixed - float| %.3f LSB of Q1.14 "
             "(bound <= %.2f), %d of %d saturated%s",
             c->row, c->w, c->n, c->trained ? "trained" : "hashed", lrv_path_name(c->kctx.path),
             worst * 16384.0, worst_lsb_bound, sat, c->n * NF, over ? " (OVER THE BOUND)" : "");
    return over ? LRV_ERR_RANGE : LRV_OK;
}

/* ---- RBF ------------------------------------------------------------------- */

#define RBF_X0(j) (4 * (j) + (PYR_WIN_W - K_RBF_WIN) / 2)
#define RBF_Y0    ((PYR_ROW_H - K_RBF_WIN) / 2)

lrv_status_t lrv_bench_rbf_lrv(void *ctx)
{
    cf_ctx_t *c = ctx;
    const k_dims_t dims = { c->w, PYR_ROW_H };
    const k_rbf_planes_t img = { c->y8, c->u8, c->v8, c->w };
    int j;
    for (j = 0; j < c->n; j++) {
        const k_rbf_window_t win = { RBF_X0(j), RBF_Y0 };
        lrv_status_t st = k_rbf_u8(&c->kctx, &c->rbf, dims, &img, win, c->rfeat + (size_t)j * K_RBF_CENTRES);
        if (st != LRV_OK) return st;
    }
    return LRV_OK;
}

lrv_status_t lrv_bench_rbf_ref(void *ctx)
{
    cf_ctx_t *c = ctx;
    const k_dims_t dims = { c->w, PYR_ROW_H };
    const k_rbf_planes_t img = { c->y8, c->u8, c->v8, c->w };
    int j;
    for (j = 0; j < c->n; j++) {
        const k_rbf_window_t win = { RBF_X0(j), RBF_Y0 };
        lrv_status_t st = k_rbf_u8_ref(&c->rbf_ref, dims, &img, win, c->rfeat_d + (size_t)j * K_RBF_CENTRES);
        if (st != LRV_OK) return st;
    }
    return LRV_OK;
}

lrv_status_t lrv_bench_rbf_check(void *ctx, char *note, size_t note_len)
{
    cf_ctx_t *c = ctx;
    double worst = 0.0, mean = 0.0;
    int i, n = c->n * K_RBF_CENTRES;
    for (i = 0; i < n; i++) {
        const double e = fabs(c->rfeat[i] - c->rfeat_d[i] * 16384.0);
        mean += c->rfeat_d[i];
        if (e > worst) worst = e;
    }
    snprintf(note, note_len,
             "row %d, %d windows x %d trained centres: max |fixed - float| %.3f LSB of Q1.14 (bound 0.63), "
             "mean feature %.3f%s",
             c->row, c->n, K_RBF_CENTRES, worst, n ? mean / n : 0.0, worst > 0.63 ? " (OVER THE BOUND)" : "");
    return worst > 0.63 ? LRV_ERR_RANGE : LRV_OK;
}
