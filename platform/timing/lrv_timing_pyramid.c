/* lrv_timing_pyramid.c - warp, YUV and contrast normalisation of the
 * long-range pyramid on fixed inputs; see lrv_timing_pyramid.h. */
#include "timing/lrv_timing_pyramid.h"
#include "timing/lrv_timing_fixture.h"

#include "k_contrast_norm_u8.h"
#include "k_warp_affine_u8.h"
#include "k_yuv_u8.h"

#include <stdlib.h>

#define TW 512
#define TH 384
#define TPIX (TW * TH)
#define NROWS 7
#define CN_W 512
#define CN_H 80

/* subsampling 6.7^(k/6), k = 6 .. 0, nearest row first */
static const double sub[NROWS] = { 6.7, 4.8309, 3.4835, 2.5119, 1.8113, 1.3061, 1.0 };
static const int band_h[NROWS] = { 160, 80, 48, 32, 24, 20, 20 };

typedef struct {
    uint8_t left[LRV_FIXTURE_RGB_BYTES], right[LRV_FIXTURE_RGB_BYTES];
    uint8_t rows[TPIX * 3];                   /* the warped rows, back to back */
    uint8_t y[TPIX], u[TPIX], v[TPIX];
    int16_t cn[CN_W * CN_H];
    k_warp_affine_params_t wp[NROWS];
    int dw[NROWS], dh[NROWS];
    k_contrast_norm_params_t cp;
    uint32_t scratch[(K_CONTRAST_NORM_U8_BUFFER_SIZE(CN_W, CN_H) + 3) / 4];
    k_ctx_t kc;                               /* over scratch */
} pyr_ctx_t;

lrv_status_t lrv_tm_pyramid_setup(void **ctx)
{
    /* cos, sin of 3 degrees */
    const double cs = 0.99862953475457387, sn = 0.052335956242943835;
    pyr_ctx_t *c;
    int r, top = TH;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    lrv_fixture_stereo_pair(c->left, c->right, 1u);
    for (r = 0; r < NROWS; r++) {
        /* band of rows [top - band_h, top) of the full width, turned about its centre */
        double hw = TW * 0.5, hh = band_h[r] * 0.5, cx = TW * 0.5, cy = top - hh;
        static const double ux[3] = { -1.0, 1.0, -1.0 }, uy[3] = { -1.0, -1.0, 1.0 };
        float corner[3][2];
        int i;
        for (i = 0; i < 3; i++) {
            corner[i][0] = (float)(cx + cs * ux[i] * hw - sn * uy[i] * hh);
            corner[i][1] = (float)(cy + sn * ux[i] * hw + cs * uy[i] * hh);
        }
        c->dw[r] = (int)(TW / sub[r] + 0.5);
        c->dh[r] = (int)(band_h[r] / sub[r] + 0.5);
        st = k_warp_affine_params_from_corners(&c->wp[r], corner, (k_dims_t){ c->dw[r], c->dh[r] });
        if (st != LRV_OK) {
            free(c);
            return st;
        }
        c->wp[r].border = K_WARP_AFFINE_BORDER_REPLICATE;
        top -= band_h[r];
    }
    st = k_contrast_norm_params_init(&c->cp, K_CONTRAST_NORM_SIGMA);
    if (st == LRV_OK)
        st = k_ctx_init(&c->kc, c->scratch, sizeof c->scratch);
    if (st == LRV_OK)
        st = k_yuv_u8((k_dims_t){ TW, TH }, c->left, c->y, c->u, c->v);   /* the Y the cnorm step reads */
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_pyramid_warp_step(void *ctx)
{
    pyr_ctx_t *c = ctx;
    size_t off = 0;
    int r;
    for (r = 0; r < NROWS; r++) {
        lrv_status_t st = k_warp_affine_u8(&c->wp[r], (k_dims_t){ TW, TH }, c->left, (k_dims_t){ c->dw[r], c->dh[r] },
                                           c->rows + off);
        if (st != LRV_OK)
            return st;
        off += (size_t)c->dw[r] * (size_t)c->dh[r] * 3u;
    }
    return LRV_OK;
}

lrv_status_t lrv_tm_pyramid_yuv_step(void *ctx)
{
    pyr_ctx_t *c = ctx;
    return k_yuv_u8((k_dims_t){ TW, TH }, c->left, c->y, c->u, c->v);
}

lrv_status_t lrv_tm_pyramid_cnorm_step(void *ctx)
{
    pyr_ctx_t *c = ctx;
    /* rows 200..279 of the frame's Y */
    return k_contrast_norm_u8(&c->kc, &c->cp, (k_dims_t){ CN_W, CN_H }, c->y + 200 * TW, c->cn);
}

void lrv_tm_pyramid_teardown(void *ctx)
{
    free(ctx);
}
