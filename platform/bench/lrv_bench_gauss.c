/* lrv_bench_gauss.c - the dense separable blur against cv::GaussianBlur; see
 * lrv_bench_gauss.h. */
#include "bench/lrv_bench_gauss.h"
#include "cv/lrv_cv_blur_ref.h"
#include "timing/lrv_timing_fixture.h"

#include "k_gauss_sep_u8.h"
#include "k_gauss_taps_u16.h"

#include <stdio.h>
#include <stdlib.h>

#define BW 512
#define BH 384

typedef struct {
    int n;
    float sigma;
    uint16_t taps[K_GAUSS_MAX_TAPS];
    uint8_t rgb_l[LRV_FIXTURE_RGB_BYTES], rgb_r[LRV_FIXTURE_RGB_BYTES];
    uint8_t grey[BW * BH], out_lrv[BW * BH], out_cv[BW * BH];
    uint32_t scratch[(K_GAUSS_SEP_U8_BUFFER_SIZE(BW, BH, K_GAUSS_MAX_TAPS) + 3) / 4];
    k_ctx_t kc;                               /* over scratch */
} gauss_ctx_t;

static lrv_status_t setup(void **ctx, int n, float sigma)
{
    gauss_ctx_t *c;
    lrv_status_t st;
    int i;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    c->n = n;
    c->sigma = sigma;
    if ((st = k_gauss_taps_u16(n, sigma, c->taps)) != LRV_OK
        || (st = k_ctx_init(&c->kc, c->scratch, sizeof c->scratch)) != LRV_OK) {
        free(c);
        return st;
    }
    lrv_fixture_stereo_pair(c->rgb_l, c->rgb_r, 1u);
    for (i = 0; i < BW * BH; i++)    /* BT.601 luma, Q8 */
        c->grey[i] = (uint8_t)((77u * c->rgb_l[3 * i] + 150u * c->rgb_l[3 * i + 1] + 29u * c->rgb_l[3 * i + 2]
                                + 128u) >> 8);
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_bench_gauss7_setup(void **ctx)
{
    return setup(ctx, 7, 1.5f);
}

lrv_status_t lrv_bench_gauss25_setup(void **ctx)
{
    return setup(ctx, 25, 4.1f);
}

void lrv_bench_gauss_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_bench_gauss_lrv(void *ctx)
{
    gauss_ctx_t *c = ctx;
    const k_gauss_sep_params_t p = { c->taps, c->n };
    return k_gauss_sep_u8(&c->kc, &p, (k_dims_t){ BW, BH }, c->grey, c->out_lrv);
}

lrv_status_t lrv_bench_gauss_cv(void *ctx)
{
    gauss_ctx_t *c = ctx;
    return lrv_cv_gaussian_blur_u8(c->grey, BW, BH, c->n, (double)c->sigma, LRV_CV_BORDER_REPLICATE, c->out_cv);
}

lrv_status_t lrv_bench_gauss_check(void *ctx, char *note, size_t note_len)
{
    gauss_ctx_t *c = ctx;
    int i, mx = 0;
    long sum = 0, ndiff = 0;
    for (i = 0; i < BW * BH; i++) {
        int d = abs((int)c->out_lrv[i] - (int)c->out_cv[i]);
        sum += d;
        ndiff += d != 0;
        if (d > mx)
            mx = d;
    }
    snprintf(note, note_len, "%d taps, sigma %.1f: lrv vs cv max diff %d DN, mean %.4f, %.2f%% of pixels differ%s",
             c->n, (double)c->sigma, mx, (double)sum / (BW * BH), 100.0 * (double)ndiff / (BW * BH),
             mx > 1 ? " (MORE THAN 1 DN)" : "");
    return mx > 1 ? LRV_ERR_RANGE : LRV_OK;
}
