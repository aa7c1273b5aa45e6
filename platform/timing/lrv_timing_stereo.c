/* lrv_timing_stereo.c - k_sad_stereo_u8 on fixed grey pairs; see
 * lrv_timing_stereo.h. */
#include "timing/lrv_timing_stereo.h"
#include "timing/lrv_timing_fixture.h"

#include "k_gray_u8.h"
#include "k_sad_stereo_u8.h"

#include <stdlib.h>
#include <string.h>

#define FW ((int)LRV_FIXTURE_W)
#define FH ((int)LRV_FIXTURE_H)

typedef struct {
    int w, h;
    k_sad_stereo_params_t p;
    uint8_t gl[FW * FH], gr[FW * FH];
    int16_t disp[FW * FH];            /* the step's result, kept so it is not dead */
    k_ctx_t kctx;                     /* over scratch, the best path here */
    uint8_t scratch[K_SAD_STEREO_U8_BUFFER_SIZE(FW, FH, 64, 9)];
} stereo_ctx_t;

/* dst (w x h) = 3x3 means of src (FW x FH) around the points of a grid
 * FW / w times coarser. */
static void area_sample(const uint8_t *src, int w, int h, uint8_t *dst)
{
    int x, y, i, j;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int sx = (2 * x + 1) * FW / (2 * w), sy = (2 * y + 1) * FH / (2 * h), s = 0;
            for (j = -1; j <= 1; j++)
                for (i = -1; i <= 1; i++) {
                    int u = sx + i < 0 ? 0 : sx + i >= FW ? FW - 1 : sx + i;
                    int v = sy + j < 0 ? 0 : sy + j >= FH ? FH - 1 : sy + j;
                    s += src[v * FW + u];
                }
            dst[y * w + x] = (uint8_t)((s + 4) / 9);
        }
}

static lrv_status_t setup(void **ctx, int w, int h, int nd)
{
    stereo_ctx_t *c;
    uint8_t *rgb_l, *rgb_r;
    lrv_status_t st = LRV_OK;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    rgb_l = malloc(LRV_FIXTURE_RGB_BYTES);
    rgb_r = malloc(LRV_FIXTURE_RGB_BYTES);
    if (!c || !rgb_l || !rgb_r) {
        free(c);
        free(rgb_l);
        free(rgb_r);
        return LRV_ERR_SIZE;
    }
    lrv_fixture_stereo_pair(rgb_l, rgb_r, 7u);
    if (k_gray_u8((k_dims_t){ FW, FH }, rgb_l, c->gl) != LRV_OK
        || k_gray_u8((k_dims_t){ FW, FH }, rgb_r, c->gr) != LRV_OK)
        st = LRV_ERR_STATE;
    free(rgb_l);
    free(rgb_r);
    if (st == LRV_OK && w != FW) {
        uint8_t *tmp = malloc((size_t)w * (size_t)h);
        if (!tmp) {
            st = LRV_ERR_SIZE;
        } else {
            area_sample(c->gl, w, h, tmp);
            memcpy(c->gl, tmp, (size_t)w * (size_t)h);
            area_sample(c->gr, w, h, tmp);
            memcpy(c->gr, tmp, (size_t)w * (size_t)h);
            free(tmp);
        }
    }
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    c->w = w;
    c->h = h;
    {
        k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(nd, 9);
        c->p = p;
    }
    {
        const k_dims_t dims = { w, h };
        const size_t need = k_sad_stereo_u8_get_buffer_size(&c->p, dims);
        if (need == 0 || need > sizeof c->scratch || k_ctx_init(&c->kctx, c->scratch, need) != LRV_OK) {
            free(c);
            return LRV_ERR_SIZE;
        }
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_stereo_512_setup(void **ctx)
{
    return setup(ctx, FW, FH, 64);
}

lrv_status_t lrv_tm_stereo_160_setup(void **ctx)
{
    return setup(ctx, 160, 120, 32);
}

lrv_status_t lrv_tm_stereo_step(void *ctx)
{
    stereo_ctx_t *c = ctx;
    const k_dims_t dims = { c->w, c->h };
    return k_sad_stereo_u8(&c->kctx, &c->p, dims, c->gl, c->gr, c->disp);
}

void lrv_tm_stereo_teardown(void *ctx)
{
    free(ctx);
}
