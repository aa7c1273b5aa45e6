/* lrv_timing_sup_kernels.c - the stereo supervisor's point, moments and
 * Gaussian kernels on fixed 512x384 inputs; see lrv_timing_sup_kernels.h. */
#include "timing/lrv_timing_sup_kernels.h"
#include "timing/lrv_timing_fixture.h"

#include "k_disp_to_points_s16.h"
#include "k_gauss_sep_u8.h"
#include "k_gauss_taps_u16.h"
#include "k_gauss_window3_u8.h"
#include "k_region_moments_s16.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TW 512
#define TH 384
#define TPIX (TW * TH)

/* ---- points --------------------------------------------------------------- */

typedef struct {
    k_disp_to_points_params_t p;
    int16_t disp[TPIX];
    int16_t xyz[3 * TPIX];
    int32_t idx[TPIX];
    int32_t n;
} points_ctx_t;

/* The lagr-sim rig's left camera of the left eye (platform/log). */
static const float rig_R[9] = {
    3.746065934e-01f, -1.927723629e-01f, 9.069226628e-01f,
    -9.271838546e-01f, -7.788509023e-02f, 3.664205406e-01f,
    0.000000000e+00f, -9.781476007e-01f, -2.079116908e-01f,
};
static const float rig_t[3] = { 3.275236044e-01f, 1.356310313e-01f, 1.000000000e+00f };

lrv_status_t lrv_tm_points_setup(void **ctx)
{
    points_ctx_t *c;
    int u, v;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    {
        k_disp_to_points_rig_t rig = { 390.0f, 390.0f, 255.5f, 191.5f, 0.12f, { 0 }, { 0 } };
        const k_dims_t dims = { TW, TH };
        memcpy(rig.R_body_cam, rig_R, sizeof rig.R_body_cam);
        memcpy(rig.t_body_cam, rig_t, sizeof rig.t_body_cam);
        st = k_disp_to_points_params_init(&c->p, dims, &rig, 32.0f);
    }
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    for (v = 0; v < TH; v++)
        for (u = 0; u < TW; u++) {
            double kx = ((double)u - 255.5) / 390.0, ky = ((double)v - 191.5) / 390.0;
            double dz = rig_R[6] * kx + rig_R[7] * ky + rig_R[8];   /* body z of the ray */
            double z = dz < -1e-6 ? 1.0 / -dz : 0.0;               /* camera depth of the ground */
            c->disp[v * TW + u] = z > 0.0 ? (int16_t)floor(16.0 * 390.0 * 0.12 / z + 0.5) : (int16_t)-16;
        }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_points_step(void *ctx)
{
    points_ctx_t *c = ctx;
    return k_disp_to_points_s16(&c->p, c->disp, c->xyz, c->idx, TPIX, &c->n);
}

void lrv_tm_points_teardown(void *ctx)
{
    free(ctx);
}

/* ---- moments -------------------------------------------------------------- */

typedef struct {
    int16_t dist[TPIX];
    uint8_t valid[TPIX];
    k_region_stat_t out[K_REGION_MOMENTS_COUNT(TW, TH, 10, 10)];
} moments_ctx_t;

lrv_status_t lrv_tm_moments_setup(void **ctx)
{
    moments_ctx_t *c;
    uint32_t i;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    for (i = 0; i < TPIX; i++) {
        uint32_t h = lrv_fixture_hash32(i ^ 0x6d6f6d31u);
        c->dist[i] = (int16_t)((int32_t)(h & 0x7ffu) - 1024);   /* +-1 m of plane distance */
        c->valid[i] = (uint8_t)((h >> 16) % 10u < 7u);
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_moments_step(void *ctx)
{
    moments_ctx_t *c = ctx;
    const k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    const k_dims_t dims = { TW, TH };
    return k_region_moments_s16(&p, dims, c->dist, c->valid, c->out);
}

void lrv_tm_moments_teardown(void *ctx)
{
    free(ctx);
}

/* ---- Gaussian ------------------------------------------------------------- */

typedef struct {
    uint16_t tx[25], ty[12], t25[25], t7[7];
    uint8_t flags[TPIX];
    uint8_t grey[TPIX], out[TPIX];
    uint8_t rgb_l[LRV_FIXTURE_RGB_BYTES], rgb_r[LRV_FIXTURE_RGB_BYTES];
    uint16_t frac[LRV_TM_WINDOW3_COUNT][3];
    uint32_t scratch[(K_GAUSS_SEP_U8_BUFFER_SIZE(TW, TH, 25) + 3) / 4];
    k_ctx_t kc;                               /* over scratch */
} gauss_ctx_t;

lrv_status_t lrv_tm_gauss_setup(void **ctx)
{
    gauss_ctx_t *c;
    uint32_t i;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    if ((st = k_gauss_taps_u16(25, 0.0f, c->tx)) != LRV_OK || (st = k_gauss_taps_u16(12, 0.0f, c->ty)) != LRV_OK
        || (st = k_gauss_taps_u16(25, 4.1f, c->t25)) != LRV_OK || (st = k_gauss_taps_u16(7, 1.5f, c->t7)) != LRV_OK) {
        free(c);
        return st;
    }
    if ((st = k_ctx_init(&c->kc, c->scratch, sizeof c->scratch)) != LRV_OK) {
        free(c);
        return st;
    }
    for (i = 0; i < TPIX; i++) {
        uint32_t h = lrv_fixture_hash32(i ^ 0x67617573u) % 10u;
        /* mostly ground, some obstacle, a few footline points, some empty */
        c->flags[i] = (uint8_t)(h < 5u ? K_GAUSS_FLAG_GROUND : h < 7u ? K_GAUSS_FLAG_OBSTACLE
                                : h < 8u ? K_GAUSS_FLAG_FOOTLINE : 0u);
    }
    lrv_fixture_stereo_pair(c->rgb_l, c->rgb_r, 1u);
    for (i = 0; i < TPIX; i++)
        c->grey[i] = (uint8_t)((77u * c->rgb_l[3 * i] + 150u * c->rgb_l[3 * i + 1] + 29u * c->rgb_l[3 * i + 2]
                                + 128u) >> 8);
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_gauss_window3_step(void *ctx)
{
    gauss_ctx_t *c = ctx;
    const k_gauss_window_params_t wp = { c->tx, 25, c->ty, 12 };
    int x, y, k = 0;
    for (y = 0; y < TH; y += LRV_TM_WINDOW3_GRID)
        for (x = 0; x < TW; x += LRV_TM_WINDOW3_GRID) {
            /* window centred on (x, y) */
            const k_gauss_window_origin_t o = { x - 12, y - 6 };
            lrv_status_t st = k_gauss_window3_u8(&wp, (k_dims_t){ TW, TH }, c->flags, o, c->frac[k++]);
            if (st != LRV_OK)
                return st;
        }
    return LRV_OK;
}

lrv_status_t lrv_tm_gauss_sep25_step(void *ctx)
{
    gauss_ctx_t *c = ctx;
    const k_gauss_sep_params_t p = { c->t25, 25 };
    return k_gauss_sep_u8(&c->kc, &p, (k_dims_t){ TW, TH }, c->grey, c->out);
}

lrv_status_t lrv_tm_gauss_sep7_step(void *ctx)
{
    gauss_ctx_t *c = ctx;
    const k_gauss_sep_params_t p = { c->t7, 7 };
    return k_gauss_sep_u8(&c->kc, &p, (k_dims_t){ TW, TH }, c->grey, c->out);
}

void lrv_tm_gauss_teardown(void *ctx)
{
    free(ctx);
}
