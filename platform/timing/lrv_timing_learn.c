/* lrv_timing_learn.c - the RBF extractor and the online logistic
 * regressions at their per-frame sizes; see lrv_timing_learn.h. */
#include "timing/lrv_timing_learn.h"
#include "timing/lrv_timing_fixture.h"

#include "k_logreg_s16.h"
#include "k_rbf_u8.h"

#include <stdlib.h>
#include <string.h>

#define RBF_H 40

typedef struct {
    k_rbf_model_t model;
    uint8_t centres[K_RBF_CENTRES][K_RBF_DIM];
    uint32_t beta[K_RBF_CENTRES];
    uint8_t plane[3][RBF_H * LRV_TM_RBF_WIDTH];
    int wx[LRV_TM_RBF_WINDOWS], wy[LRV_TM_RBF_WINDOWS];
    int16_t feat[LRV_TM_RBF_WIDTH * K_RBF_CENTRES];   /* results, kept so they are not dead */
    int32_t n;
    k_ctx_t kctx;                                     /* no scratch; the path, made at setup */
} rbf_ctx_t;

lrv_status_t lrv_tm_rbf_setup(void **ctx)
{
    rbf_ctx_t *c;
    uint32_t i, j;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = malloc(sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    for (j = 0; j < 3; j++)
        for (i = 0; i < RBF_H * LRV_TM_RBF_WIDTH; i++) {
            uint32_t x = i % LRV_TM_RBF_WIDTH, y = i / LRV_TM_RBF_WIDTH;
            uint32_t coarse = lrv_fixture_hash32(j * 7919u + (y / 8u) * 131u + x / 8u) & 0xffu;
            uint32_t fine = lrv_fixture_hash32(0x5151u ^ (j << 20) ^ i) % 41u;
            int32_t v = (int32_t)coarse + (int32_t)fine - 20;
            c->plane[j][i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
    for (j = 0; j < K_RBF_CENTRES; j++) {
        uint32_t x0 = lrv_fixture_hash32(0xc000u + j) % (LRV_TM_RBF_WIDTH - K_RBF_WIN + 1);
        uint32_t y0 = lrv_fixture_hash32(0xd000u + j) % (RBF_H - K_RBF_WIN + 1);
        for (i = 0; i < K_RBF_DIM; i++) {
            uint32_t p = i / 100u, r = (i % 100u) / 10u, k = i % 10u;
            int32_t v = (int32_t)c->plane[p][(y0 + r) * LRV_TM_RBF_WIDTH + x0 + k] +
                        (int32_t)(lrv_fixture_hash32(0xe0000u + j * 300u + i) % 21u) - 10;
            c->centres[j][i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
        c->beta[j] = 1000u + lrv_fixture_hash32(0xf000u + j) % 20000u;
    }
    for (j = 0; j < LRV_TM_RBF_WINDOWS; j++) {
        c->wx[j] = (int)(lrv_fixture_hash32(0xa000u + j) % (LRV_TM_RBF_WIDTH - K_RBF_WIN + 1));
        c->wy[j] = (int)(lrv_fixture_hash32(0xb000u + j) % (RBF_H - K_RBF_WIN + 1));
    }
    st = k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])c->centres, c->beta, &c->model);
    if (st == LRV_OK)
        st = k_ctx_init(&c->kctx, NULL, 0);
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    c->n = 0;
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_rbf_window_step(void *ctx)
{
    rbf_ctx_t *c = ctx;
    const k_dims_t dims = { LRV_TM_RBF_WIDTH, RBF_H };
    const k_rbf_planes_t img = { c->plane[0], c->plane[1], c->plane[2], LRV_TM_RBF_WIDTH };
    int k;
    for (k = 0; k < LRV_TM_RBF_WINDOWS; k++) {
        const k_rbf_window_t win = { c->wx[k], c->wy[k] };
        lrv_status_t st = k_rbf_u8(&c->kctx, &c->model, dims, &img, win, c->feat + (size_t)k * K_RBF_CENTRES);
        if (st != LRV_OK)
            return st;
    }
    return LRV_OK;
}

lrv_status_t lrv_tm_rbf_row_step(void *ctx)
{
    rbf_ctx_t *c = ctx;
    const k_dims_t dims = { LRV_TM_RBF_WIDTH, RBF_H };
    const k_rbf_planes_t img = { c->plane[0], c->plane[1], c->plane[2], LRV_TM_RBF_WIDTH };
    const k_rbf_row_params_t rp = { 15, LRV_TM_RBF_STEP };
    return k_rbf_row_u8(&c->kctx, &c->model, &rp, dims, &img, LRV_TM_RBF_WIDTH, c->feat, &c->n);
}

void lrv_tm_rbf_teardown(void *ctx)
{
    free(ctx);
}

/* ---- logistic regressions --------------------------------------------------- */

typedef struct {
    k_logreg_weights_t w, w0;
    k_logreg_sgd_params_t cfg;
    k_ctx_t kctx;                                          /* no scratch; the path, made at setup */
    int16_t x[LRV_TM_FWD_WINDOWS][K_LOGREG_FEATURES];      /* windows to classify */
    int16_t xs[LRV_TM_SGD_SAMPLES][K_LOGREG_FEATURES];
    uint32_t t[LRV_TM_SGD_SAMPLES][K_LOGREG_CLASSES];
    uint8_t mask[LRV_TM_SGD_SAMPLES];
    uint16_t p[LRV_TM_FWD_WINDOWS][K_LOGREG_CLASSES];      /* results */
} logreg_ctx_t;

lrv_status_t lrv_tm_logreg_setup(void **ctx)
{
    logreg_ctx_t *c;
    uint32_t i, j;
    if (!ctx)
        return LRV_ERR_ARG;
    c = malloc(sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    for (i = 0; i < K_LOGREG_CLASSES; i++) {
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            c->w0.w[i][j] = (int32_t)(lrv_fixture_hash32(0x10000u + i * 100u + j) % (1u << 23)) - (1 << 22);
        c->w0.b[i] = 0;
    }
    c->w = c->w0;
    if (k_ctx_init(&c->kctx, NULL, 0) != LRV_OK) {
        free(c);
        return LRV_ERR_STATE;
    }
    c->cfg.lr_q0_31 = 1 << 21;                        /* ~1e-3 */
    c->cfg.decay_q0_31 = 1 << 14;                     /* ~7.6e-6 */
    for (i = 0; i < LRV_TM_SGD_SAMPLES; i++) {
        lrv_status_t st;
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            c->xs[i][j] = (int16_t)(lrv_fixture_hash32(0x200000u + i * 100u + j) % 16385u);
        st = k_logreg_target((int)(i % K_LOGREG_CLASSES), K_LOGREG_ONE_UQ1_16, c->t[i], &c->mask[i]);
        if (st != LRV_OK) {
            free(c);
            return st;
        }
    }
    for (i = 0; i < LRV_TM_FWD_WINDOWS; i++)
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            c->x[i][j] = (int16_t)(lrv_fixture_hash32(0x900000u + i * 100u + j) % 16385u);
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_logreg_sgd_step(void *ctx)
{
    logreg_ctx_t *c = ctx;
    int i;
    for (i = 0; i < LRV_TM_SGD_SAMPLES; i++) {
        lrv_status_t st = k_logreg_sgd_s16(&c->kctx, &c->cfg, &c->w0, c->xs[i], c->t[i], c->mask[i],
                                           c->p[i % LRV_TM_FWD_WINDOWS], &c->w);
        if (st != LRV_OK)
            return st;
    }
    return LRV_OK;
}

lrv_status_t lrv_tm_logreg_forward_step(void *ctx)
{
    logreg_ctx_t *c = ctx;
    return k_logreg_forward_s16(&c->kctx, &c->w, LRV_TM_FWD_WINDOWS, &c->x[0][0], &c->p[0][0]);
}

void lrv_tm_logreg_teardown(void *ctx)
{
    free(ctx);
}
