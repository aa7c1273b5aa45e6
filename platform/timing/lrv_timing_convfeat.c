/* lrv_timing_convfeat.c - k_convfeat_s16 over one 512-wide pyramid row and
 * over a frame's 7 rows of 500; see lrv_timing_convfeat.h. */
#include "timing/lrv_timing_convfeat.h"
#include "timing/lrv_timing_fixture.h"

#include "k_convfeat_s16.h"

#include <stdlib.h>

#define ROW512 512
#define PLANE(w) ((size_t)K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * (size_t)(w))

typedef struct {
    k_convfeat_weights_t w;
    int16_t yuv[PLANE(ROW512)];
    int16_t rows[LRV_TM_CONVFEAT_ROWS][PLANE(LRV_TM_CONVFEAT_ROW_W)];
    int16_t scratch[K_CONVFEAT_S16_BUFFER_SIZE(ROW512) / 2];
    k_ctx_t kctx;                     /* over scratch, made once at setup */
    int16_t feat[K_CONVFEAT_N_OUT(ROW512) * K_CONVFEAT_FEATURES];
    int16_t frame_feat[LRV_TM_CONVFEAT_ROWS][K_CONVFEAT_N_OUT(LRV_TM_CONVFEAT_ROW_W) * K_CONVFEAT_FEATURES];
    int32_t n;                        /* the step's result, kept so it is not dead */
} convfeat_ctx_t;

/* Hashed value in [-a, a]. */
static int32_t hsym(uint32_t i, int32_t a)
{
    return (int32_t)(lrv_fixture_hash32(i) % (uint32_t)(2 * a + 1)) - a;
}

/* Q5.10 plane: Y = 1 +- 0.6, U and V within +-0.125. */
static void fill_row(int16_t *p, int row_w, uint32_t seed)
{
    size_t i, plane = (size_t)K_CONVFEAT_IN_H * (size_t)row_w;
    for (i = 0; i < PLANE(row_w); i++)
        p[i] = (int16_t)(i < plane ? 1024 + hsym(seed + (uint32_t)i, 614) : hsym(seed + (uint32_t)i, 128));
}

lrv_status_t lrv_tm_convfeat_setup(void **ctx)
{
    convfeat_ctx_t *c;
    uint32_t k = 0;
    int m, i, j, t, r;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    c->w.w1_frac = 9;
    c->w.w2_frac = 10;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        for (i = 0; i < K_CONVFEAT_K1_H; i++)
            for (j = 0; j < K_CONVFEAT_K1_W; j++)
                c->w.w1[m][i][j] = (int8_t)hsym(k++, 60);
        c->w.b1[m] = hsym(k++, 1 << 18);
    }
    for (t = 0; t < K_CONVFEAT_KERNELS2; t++)
        for (i = 0; i < K_CONVFEAT_K2_H; i++)
            for (j = 0; j < K_CONVFEAT_K2_W; j++)
                c->w.w2[t][i][j] = (int8_t)hsym(k++, 60);
    for (m = 0; m < K_CONVFEAT_FEATURES; m++)
        c->w.b2[m] = hsym(k++, 1 << 22);
    if (k_ctx_init(&c->kctx, c->scratch, sizeof c->scratch) != LRV_OK) {
        free(c);
        return LRV_ERR_STATE;
    }
    fill_row(c->yuv, ROW512, 0x10000000u);
    for (r = 0; r < LRV_TM_CONVFEAT_ROWS; r++)
        fill_row(c->rows[r], LRV_TM_CONVFEAT_ROW_W, 0x20000000u + 0x01000000u * (uint32_t)r);
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_convfeat_row512_step(void *ctx)
{
    convfeat_ctx_t *c = ctx;
    const k_dims_t dims = { ROW512, K_CONVFEAT_IN_H };
    return k_convfeat_s16(&c->kctx, &c->w, dims, c->yuv, c->feat, &c->n);
}

lrv_status_t lrv_tm_convfeat_frame_step(void *ctx)
{
    convfeat_ctx_t *c = ctx;
    const k_dims_t dims = { LRV_TM_CONVFEAT_ROW_W, K_CONVFEAT_IN_H };
    int r;
    for (r = 0; r < LRV_TM_CONVFEAT_ROWS; r++) {
        lrv_status_t st = k_convfeat_s16(&c->kctx, &c->w, dims, c->rows[r], c->frame_feat[r], &c->n);
        if (st != LRV_OK)
            return st;
    }
    return LRV_OK;
}

void lrv_tm_convfeat_teardown(void *ctx)
{
    free(ctx);
}
