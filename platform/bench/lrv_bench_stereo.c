/* lrv_bench_stereo.c - k_sad_stereo_u8 against cv::StereoBM on one grey
 * simulator frame; see lrv_bench_stereo.h. */
#include "bench/lrv_bench_stereo.h"
#include "cv/lrv_cv_stereo_ref.h"
#include "eval/lrv_stereo_eval.h"
#include "sim/sim_run.h"

#include "k_gray_u8.h"
#include "k_sad_stereo_u8.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXW 512
#define MAXH 384
#define MAXN (MAXW * MAXH)

typedef struct {
    int w, h, nd;
    k_sad_stereo_params_t p;
    lrv_cv_stereobm_t *bm;
    uint8_t gl[MAXN], gr[MAXN];
    float gt[MAXN];                     /* ground-truth disparity, 0 unknown */
    int16_t lrv[MAXN], ref[MAXN];
    uint16_t d16[MAXN];
    k_ctx_t kctx;                       /* over scratch, the best path here */
    uint8_t scratch[K_SAD_STEREO_U8_BUFFER_SIZE(MAXW, MAXH, 64, 9)];
} stereo_ctx_t;

/* Renders the frame, keeps its grey pair and ground truth. */
static lrv_status_t render(stereo_ctx_t *c, int res)
{
    static sim_run_t sim;                       /* large; setup only */
    static uint8_t left[MAXN * 3], right[MAXN * 3];
    static float depth[MAXN];
    sim_eye_frame_t f;
    float fb;
    lrv_status_t st;
    int i;
    if ((st = sim_run_open(&sim, SIM_BIOME_MEADOW, 3, "default", NULL)) != LRV_OK)
        return st;
    memset(&f, 0, sizeof f);
    f.eye = 0;
    f.res = (uint8_t)res;
    f.left = left;
    f.right = right;
    f.depth_m = depth;
    st = sim_run_render(&sim, &f);
    fb = sim.rig.cam[0][res].fx * sim.rig.cam[0][res].baseline_m;
    sim_run_close(&sim);
    if (st != LRV_OK)
        return st;
    c->w = f.width;
    c->h = f.height;
    if (c->w * c->h > MAXN)
        return LRV_ERR_SIZE;
    for (i = 0; i < c->w * c->h; i++) {
        float d = depth[i] > 0.0f ? fb / depth[i] : 0.0f;
        c->gt[i] = d > 0.0f && d < (float)c->nd ? d : 0.0f;
    }
    if ((st = k_gray_u8((k_dims_t){ c->w, c->h }, left, c->gl)) != LRV_OK)
        return st;
    return k_gray_u8((k_dims_t){ c->w, c->h }, right, c->gr);
}

static lrv_status_t setup(void **ctx, int res, int nd)
{
    stereo_ctx_t *c;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    c->nd = nd;
    {
        k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(nd, 9);
        c->p = p;
    }
    if ((st = render(c, res)) != LRV_OK) {
        free(c);
        return st;
    }
    {
        const k_dims_t dims = { c->w, c->h };
        const size_t need = k_sad_stereo_u8_get_buffer_size(&c->p, dims);
        st = need == 0 || need > sizeof c->scratch ? LRV_ERR_SIZE : k_ctx_init(&c->kctx, c->scratch, need);
    }
    c->bm = lrv_cv_stereobm_create(nd, 9);
    if (st != LRV_OK || !c->bm) {
        lrv_cv_stereobm_destroy(c->bm);
        free(c);
        return LRV_ERR_SIZE;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_bench_stereo_512_setup(void **ctx)
{
    return setup(ctx, LRV_RES_HIGH, 64);
}

lrv_status_t lrv_bench_stereo_160_setup(void **ctx)
{
    return setup(ctx, LRV_RES_LOW, 32);
}

void lrv_bench_stereo_teardown(void *ctx)
{
    stereo_ctx_t *c = ctx;
    if (!c)
        return;
    lrv_cv_stereobm_destroy(c->bm);
    free(c);
}

lrv_status_t lrv_bench_stereo_lrv(void *ctx)
{
    stereo_ctx_t *c = ctx;
    const k_dims_t dims = { c->w, c->h };
    return k_sad_stereo_u8(&c->kctx, &c->p, dims, c->gl, c->gr, c->lrv);
}

lrv_status_t lrv_bench_stereo_bm(void *ctx)
{
    stereo_ctx_t *c = ctx;
    return lrv_cv_stereobm_gray(c->bm, c->gl, c->gr, c->w, c->h, c->ref);
}

static void score(stereo_ctx_t *c, const int16_t *d, lrv_stereo_score_t *s)
{
    int i, n = c->w * c->h;
    for (i = 0; i < n; i++)
        c->d16[i] = d[i] > 0 ? (uint16_t)d[i] : 0;
    memset(s, 0, sizeof *s);
    lrv_stereo_score_add(s, c->d16, c->gt, NULL, c->w, c->h);
}

lrv_status_t lrv_bench_stereo_check(void *ctx, char *note, size_t note_len)
{
    stereo_ctx_t *c = ctx;
    lrv_stereo_score_t sl, sb;
    score(c, c->lrv, &sl);
    score(c, c->ref, &sb);
    snprintf(note, note_len,
             "%s path; vs ground truth (%llu px): lrv density %.1f%% bad-2 %.2f%%, StereoBM %.1f%% / %.2f%%",
             lrv_path_name(c->kctx.path), (unsigned long long)sl.evaluated, 100.0 * lrv_stereo_density(&sl),
             100.0 * lrv_stereo_bad2(&sl), 100.0 * lrv_stereo_density(&sb), 100.0 * lrv_stereo_bad2(&sb));
    return sl.valid > 0 ? LRV_OK : LRV_ERR_STATE;
}
