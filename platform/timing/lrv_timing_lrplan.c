/* lrv_timing_lrplan.c - lp_step on a fixed map; see lrv_timing_lrplan.h. */
#include "timing/lrv_timing_lrplan.h"
#include "timing/lrv_timing.h"
#include "timing/lrv_timing_fixture.h"

#include <stdlib.h>
#include <string.h>

#include "lrplan.h"

#define LP_TM_PERIOD_NS INT64_C(500000000)

typedef struct {
    lp_state_t s;
    hp_out_t map;
    lp_out_t out;
    int64_t t_ns;
} lp_tm_ctx_t;

lrv_status_t lrv_tm_lrplan_step(void *ctx)
{
    lp_tm_ctx_t *c = ctx;
    c->t_ns += LP_TM_PERIOD_NS;
    c->map.stamp.t_ns = c->t_ns - INT64_C(50000000);
    const lp_in_t in = { { c->t_ns, 0, 0 }, 120.0, 106.0, &c->map };   /* 160 m north-east */
    return lp_step(&c->s, &in, &c->out);
}

lrv_status_t lrv_tm_lrplan_setup(void **ctx)
{
    if (!ctx) return LRV_ERR_ARG;
    lp_tm_ctx_t *c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    lp_cfg_t cfg;
    lp_cfg_default(&cfg);
    cfg.clock = lrv_clock_monotonic();
    lrv_status_t st = lp_init(&c->s, &cfg);
    c->map.pose.valid = 1;
    c->map.cost_min = 20;
    c->map.cost_unexplored = 50;
    c->map.cost_lethal = 255;
    for (int32_t k = 0; k < HP_CELLS; k++) {
        const uint32_t q = lrv_fixture_hash32((uint32_t)(k / HP_SECTORS / 6) * 977u + (uint32_t)(k % HP_SECTORS / 5));
        c->map.cost[k] = (uint8_t)(q % 7u == 0 ? 255 : 20u + q % 180u);
    }
    for (int s = 0; s < HP_SECTORS; s++) c->map.cost[s] = 30;   /* the robot's own cells open */
    if (st == LRV_OK) st = lrv_tm_lrplan_step(c);
    if (st == LRV_OK && !c->out.reachable) st = LRV_ERR_STATE;
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

void lrv_tm_lrplan_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_lrplan_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const lp_tm_ctx_t *c = ctx;
    if (!c || !out) return LRV_ERR_ARG;
    return lp_telemetry(&c->s, out);
}
