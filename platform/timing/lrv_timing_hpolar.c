/* lrv_timing_hpolar.c - hp_step on a populated map; see
 * lrv_timing_hpolar.h. */
#include "timing/lrv_timing_hpolar.h"
#include "timing/lrv_timing.h"
#include "timing/lrv_timing_fixture.h"

#include <stdlib.h>
#include <string.h>

#include "hpolar.h"
#include "lrv_math.h"

#define HP_TM_WARMUP 40
#define HP_TM_PERIOD_NS INT64_C(500000000)

typedef struct {
    hp_state_t s;
    hp_out_t out;
    sl_out_t sl[HP_MAX_LR];
    nav_grid_t near, far;
    int64_t t_ns;
    double x_m;                       /* the robot drives east along y = 0 */
} hp_tm_ctx_t;

static lrv_vehicle_pose_t pose_at(double x, double yaw)
{
    lrv_vehicle_pose_t p;
    memset(&p, 0, sizeof p);
    p.pos_m[0] = x;
    p.att_rad[2] = (float)yaw;
    p.valid = 1;
    return p;
}

/* 854 hashed windows of one eye, 4..200 m, +-60 degrees about its axis */
static void fill_eye(sl_out_t *m, uint32_t seed)
{
    memset(m, 0, sizeof *m);
    m->n_points = SL_MAX_POINTS;
    m->conf_uq0_16 = 52000;
    for (int k = 0; k < SL_MAX_POINTS; k++) {
        const uint32_t h = lrv_fixture_hash32(seed * 7919u + (uint32_t)k);
        const double r = 4.0 + (double)(h % 1960u) / 10.0, b = ((double)((h >> 11) % 1200u) / 10.0 - 60.0) * 0.017453292519943295;
        double sn, cs;
        lrv_sincos_det(b, &sn, &cs);
        m->pts[k].xyz[0] = (float)(r * cs);
        m->pts[k].xyz[1] = (float)(r * sn);
        for (int c = 0; c < LRV_CLASSES; c++) m->pts[k].p_uq0_16[c] = (uint16_t)lrv_fixture_hash32(h + (uint32_t)c);
        m->pts[k].label = LRV_CLASS_NONE;
    }
}

/* a grid of n cells of c mm around x (east), y = 0, hashed states */
static void fill_grid(nav_grid_t *g, int32_t n, int32_t c, double x, uint32_t seed, int free_share)
{
    g->n = n;
    g->cell_mm = c;
    g->x0_mm = ((int64_t)(x * 1000.0) / c - n / 2) * c;
    g->y0_mm = -(int64_t)(n / 2) * c;
    for (int32_t j = 0; j < n; j++)
        for (int32_t i = 0; i < n; i++) {
            const uint32_t h = lrv_fixture_hash32(seed ^ (uint32_t)(j * NAV_GRID_MAX_N + i));
            g->state[j * NAV_GRID_MAX_N + i] =
                (uint8_t)(h % 100u < 3u ? NAV_CELL_OBSTACLE : (int)(h % 100u) < free_share ? NAV_CELL_FREE : NAV_CELL_UNKNOWN);
        }
}

lrv_status_t lrv_tm_hpolar_step(void *ctx)
{
    hp_tm_ctx_t *c = ctx;
    c->t_ns += HP_TM_PERIOD_NS;
    c->x_m += 0.5;
    for (int e = 0; e < HP_MAX_LR; e++) {
        c->sl[e].stamp.t_ns = c->t_ns - INT64_C(100000000);
        c->sl[e].pose = pose_at(c->x_m - 0.1, e == 0 ? 0.384 : -0.384);   /* the eyes yawed 22 degrees out */
    }
    c->near.x0_mm = ((int64_t)(c->x_m * 1000.0) / c->near.cell_mm - c->near.n / 2) * c->near.cell_mm;
    c->far.x0_mm = ((int64_t)(c->x_m * 1000.0) / c->far.cell_mm - c->far.n / 2) * c->far.cell_mm;
    hp_in_t in;
    memset(&in, 0, sizeof in);
    in.stamp.t_ns = c->t_ns;
    in.pose = pose_at(c->x_m, 0.0);
    in.long_range = 1;
    in.lr[0] = &c->sl[0];
    in.lr[1] = &c->sl[1];
    in.sr_near = &c->near;
    in.sr_far = &c->far;
    return hp_step(&c->s, &in, &c->out);
}

lrv_status_t lrv_tm_hpolar_setup(void **ctx)
{
    if (!ctx) return LRV_ERR_ARG;
    hp_tm_ctx_t *c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    hp_cfg_t cfg;
    hp_cfg_default(&cfg);
    cfg.clock = lrv_clock_monotonic();      /* the module's own telemetry times its steps too */
    lrv_status_t st = hp_init(&c->s, &cfg);
    fill_eye(&c->sl[0], 1u);
    fill_eye(&c->sl[1], 2u);
    fill_grid(&c->near, NAV_NEAR_N, NAV_NEAR_CELL_MM, 0.0, 11u, 90);
    fill_grid(&c->far, NAV_FAR_N, NAV_FAR_CELL_MM, 0.0, 12u, 60);
    c->t_ns = HP_TM_PERIOD_NS;
    for (int i = 0; st == LRV_OK && i < HP_TM_WARMUP; i++) st = lrv_tm_hpolar_step(c);
    if (st == LRV_OK && (c->out.n_points_added < 1600 || c->out.n_cells_evidence < 5000)) st = LRV_ERR_STATE;
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

void lrv_tm_hpolar_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_hpolar_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const hp_tm_ctx_t *c = ctx;
    if (!c || !out) return LRV_ERR_ARG;
    return hp_telemetry(&c->s, out);
}
