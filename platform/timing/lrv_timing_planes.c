/* lrv_timing_planes.c - ground-plane estimation on one eye's 512x384 cloud
 * of a three-facet terrain; see lrv_timing_planes.h for the fixture. */
#include "timing/lrv_timing_planes.h"
#include "timing/lrv_timing_fixture.h"
#include "timing/lrv_timing.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ground_planes.h"
#include "k_hough_table.h"
#include "k_hough_vote_s16.h"
#include "k_plane_dist_s16.h"

#define SCENE_W 512
#define SCENE_H 384
#define SCENE_F 390.0
#define SCENE_MAX_RANGE_M 15.0
#define SCENE_VALID_PER_1024 820u      /* stereo fills about 80% of the pixels */
#define SCENE_CLUTTER_PER_1024 82u     /* 8% of the points are clutter */

static const double facets[3][3] = {   /* z = a x + b y + c, metres */
    { 0.0, 0.0, 0.0 }, { 0.2, 0.0, -1.4 }, { 0.0, 0.15, -0.45 },
};

static double hash_unit(uint32_t x)    /* [0, 1) */
{
    return (double)(lrv_fixture_hash32(x) >> 8) * (1.0 / 16777216.0);
}

static int16_t to_mm(double m)
{
    double v = m * 1000.0;
    if (v > 32767.0) v = 32767.0;
    if (v < -32768.0) v = -32768.0;
    return (int16_t)lround(v);
}

int lrv_tm_planes_scene(int16_t *xyz_mm, int max_points)
{
    const double pitch = 12.0 * 3.14159265358979323846 / 180.0;
    const double yaw = 22.0 * 3.14159265358979323846 / 180.0;
    const double o[3] = { 0.3, 0.06, 1.0 };       /* left eye's optical centre */
    double cp = cos(pitch), sp = sin(pitch), cy = cos(yaw), sy = sin(yaw);
    int n = 0, u, v;
    for (v = 0; v < SCENE_H && n < max_points; v++)
        for (u = 0; u < SCENE_W && n < max_points; u++) {
            uint32_t pix = (uint32_t)(v * SCENE_W + u);
            double xc = (u + 0.5 - SCENE_W / 2.0) / SCENE_F, yc = (v + 0.5 - SCENE_H / 2.0) / SCENE_F;
            double b0[3], b1[3], d[3], t = 1e30, p[3], z_t = -1e30, noise;
            int i;
            if ((lrv_fixture_hash32(pix ^ 0x51ed27u) & 1023u) >= SCENE_VALID_PER_1024)
                continue;
            /* camera (x right, y down, z forward) -> body (x fwd, y left, z up) */
            b0[0] = 1.0; b0[1] = -xc; b0[2] = -yc;
            /* pitch down about y, then yaw left about z */
            b1[0] = b0[0] * cp + b0[2] * sp;
            b1[1] = b0[1];
            b1[2] = -b0[0] * sp + b0[2] * cp;
            d[0] = b1[0] * cy - b1[1] * sy;
            d[1] = b1[0] * sy + b1[1] * cy;
            d[2] = b1[2];
            for (i = 0; i < 3; i++) {             /* first crossing of z = max(facets) */
                double den = d[2] - facets[i][0] * d[0] - facets[i][1] * d[1];
                double num = facets[i][0] * o[0] + facets[i][1] * o[1] + facets[i][2] - o[2];
                if (den < 0.0 && num / den > 0.0 && num / den < t)
                    t = num / den;
            }
            if (t >= 1e30)
                continue;
            for (i = 0; i < 3; i++)
                p[i] = o[i] + t * d[i];
            if ((p[0] - o[0]) * (p[0] - o[0]) + (p[1] - o[1]) * (p[1] - o[1]) >
                SCENE_MAX_RANGE_M * SCENE_MAX_RANGE_M)
                continue;
            for (i = 0; i < 3; i++) {
                double zi = facets[i][0] * p[0] + facets[i][1] * p[1] + facets[i][2];
                z_t = zi > z_t ? zi : z_t;
            }
            noise = (hash_unit(pix * 4u) + hash_unit(pix * 4u + 1u) + hash_unit(pix * 4u + 2u) +
                     hash_unit(pix * 4u + 3u) - 2.0) * 0.0346;    /* sigma 2 cm */
            if ((lrv_fixture_hash32(pix ^ 0xc177u) & 1023u) < SCENE_CLUTTER_PER_1024)
                p[2] = z_t + 1.5 * hash_unit(pix ^ 0xabcdefu);
            else
                p[2] = z_t + noise;
            xyz_mm[3 * n] = to_mm(p[0]);
            xyz_mm[3 * n + 1] = to_mm(p[1]);
            xyz_mm[3 * n + 2] = to_mm(p[2]);
            n++;
        }
    return n;
}

/* ---- gp_fit --------------------------------------------------------------- */

typedef struct {
    gp_state_t gp;
    int16_t xyz[GP_MAX_POINTS * 3];
    int n;
    gp_result_t res;                  /* the step's output */
} gp_ctx_t;

lrv_status_t lrv_tm_gp_fit_setup(void **ctx)
{
    gp_cfg_t cfg = GP_CFG_DEFAULT;
    cfg.clock = lrv_clock_monotonic();        /* the module times its own steps too */
    gp_ctx_t *c;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = malloc(sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    c->n = lrv_tm_planes_scene(c->xyz, GP_MAX_POINTS);
    st = gp_init(&c->gp, &cfg);
    if (st == LRV_OK)
        st = gp_fit(&c->gp, c->xyz, c->n, &c->res);   /* must find the three facets */
    if (st == LRV_OK && c->res.n_planes != 3)
        st = LRV_ERR_NOT_FOUND;
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_gp_fit_step(void *ctx)
{
    gp_ctx_t *c = ctx;
    return gp_fit(&c->gp, c->xyz, c->n, &c->res);
}

void lrv_tm_gp_fit_teardown(void *ctx)
{
    free(ctx);
}

/* ---- k_hough_vote_s16 -------------------------------------------------------- */

#define VOTE_POINTS 1024

typedef struct {
    k_hough_table_t table;
    k_hough_votes_t votes;
    int16_t xyz[VOTE_POINTS * 3];
    k_ctx_t kctx;                     /* scratch below, the best path */
    _Alignas(K_HOUGH_VOTE_S16_BUFFER_ALIGN) uint8_t scratch[K_HOUGH_VOTE_S16_BUFFER_SIZE];
} vote_ctx_t;

lrv_status_t lrv_tm_hough_vote_setup(void **ctx)
{
    gp_cfg_t cfg = GP_CFG_DEFAULT;
    vote_ctx_t *c;
    int16_t *all;
    int n, i;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = malloc(sizeof *c);
    all = malloc(GP_MAX_POINTS * 3 * sizeof *all);
    if (!c || !all) {
        free(c);
        free(all);
        return LRV_ERR_SIZE;
    }
    n = lrv_tm_planes_scene(all, GP_MAX_POINTS);
    for (i = 0; i < VOTE_POINTS; i++)                    /* an even spread */
        memcpy(&c->xyz[3 * i], &all[3 * (size_t)((int64_t)i * n / VOTE_POINTS)], 3 * sizeof(int16_t));
    free(all);
    st = k_hough_table_init(&c->table, cfg.slope_max, cfg.off_min_mm, cfg.off_max_mm);
    if (st == LRV_OK)
        st = k_ctx_init(&c->kctx, c->scratch, sizeof c->scratch);
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_hough_vote_step(void *ctx)
{
    vote_ctx_t *c = ctx;
    memset(&c->votes, 0, sizeof c->votes);
    return k_hough_vote_s16(&c->kctx, &c->table, c->xyz, VOTE_POINTS, &c->votes);
}

void lrv_tm_hough_vote_teardown(void *ctx)
{
    free(ctx);
}

/* ---- k_plane_dist_s16 ------------------------------------------------------- */

typedef struct {
    int16_t xyz[GP_MAX_POINTS * 3];
    int n;
    k_plane_t planes[GP_MAX_PLANES];
    int n_planes;
    int16_t dist[GP_MAX_POINTS];
    uint8_t idx[GP_MAX_POINTS];
} dist_ctx_t;

lrv_status_t lrv_tm_plane_dist_setup(void **ctx)
{
    dist_ctx_t *c;
    gp_ctx_t *g;
    lrv_status_t st;
    int i;
    if (!ctx)
        return LRV_ERR_ARG;
    st = lrv_tm_gp_fit_setup((void **)&g);
    if (st != LRV_OK)
        return st;
    c = malloc(sizeof *c);
    if (!c) {
        free(g);
        return LRV_ERR_SIZE;
    }
    memcpy(c->xyz, g->xyz, sizeof c->xyz);
    c->n = g->n;
    c->n_planes = g->res.n_planes;
    for (i = 0; i < c->n_planes; i++)
        c->planes[i] = g->res.planes[i].plane;
    free(g);
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_plane_dist_step(void *ctx)
{
    dist_ctx_t *c = ctx;
    const k_plane_dist_params_t p = { c->planes, c->n_planes };
    return k_plane_dist_s16(&p, c->xyz, c->n, c->dist, c->idx);
}

void lrv_tm_plane_dist_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_gp_fit_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const gp_ctx_t *c = ctx;
    if (!c || !out) return LRV_ERR_ARG;
    *out = c->gp.tel;
    return LRV_OK;
}
