/* k_hpolar_cost_s32.c - histogram to planning cost; see k_hpolar_cost_s32.h. */
#include "k_hpolar_cost_s32.h"

#include <stddef.h>

static int params_ok(const k_hpolar_cost_params_t *p)
{
    for (int k = 0; k < K_HPOLAR_BINS; k++)
        if (p->gw_q16[k] < -K_HPOLAR_COST_MAX_GW_Q16 || p->gw_q16[k] > K_HPOLAR_COST_MAX_GW_Q16) return 0;
    if (p->c_q16 < 0 || p->c_q16 > K_HPOLAR_COST_MAX_C_Q16) return 0;
    return p->cost_min > 0 && p->cost_min <= p->cost_unexplored && p->cost_unexplored < p->cost_lethal;
}

lrv_status_t k_hpolar_cost_params_init(k_hpolar_cost_params_t *p, double gamma, const double w[K_HPOLAR_BINS],
                                       double c, uint8_t cost_min, uint8_t cost_unexplored, uint8_t cost_lethal)
{
    k_hpolar_cost_params_t q = { { 0, 0, 0, 0, 0 }, 0, cost_min, cost_unexplored, cost_lethal, 0 };
    if (!p || !w) return LRV_ERR_ARG;
    if (!(gamma >= -1e6 && gamma <= 1e6) || !(c >= 0.0 && c <= 16384.0)) return LRV_ERR_RANGE;
    for (int k = 0; k < K_HPOLAR_BINS; k++) {
        const double gw = gamma * w[k];
        if (!(gw >= -1024.0 && gw <= 1024.0)) return LRV_ERR_RANGE;
        q.gw_q16[k] = lrv_round_f64_s32(gw * 65536.0);
    }
    q.c_q16 = lrv_round_f64_s32(c * 65536.0);
    if (!params_ok(&q)) return LRV_ERR_RANGE;
    *p = q;
    return LRV_OK;
}

static lrv_status_t check(const k_hpolar_cost_params_t *p, k_dims_t dims, const void *cells, const uint8_t *cost)
{
    if (!p || !cells || !cost) return LRV_ERR_ARG;
    if (!k_hpolar_dims_ok(dims)) return LRV_ERR_SIZE;
    if (!params_ok(p)) return LRV_ERR_RANGE;
    return LRV_OK;
}

/* S in Q16 of one cell, clamped to [-1, 1] (see the header) */
static int32_t score_q16(const k_hpolar_cost_params_t *p, const k_hpolar_cell_t *c)
{
    int64_t num = 0, den = p->c_q16;
    for (int k = 0; k < K_HPOLAR_BINS; k++) {
        num += (int64_t)p->gw_q16[k] * (int64_t)c->bin_q15_16[k];
        den += c->bin_q15_16[k];
    }
    if (den == 0) return 0;
    const uint64_t mag = num < 0 ? (uint64_t)0 - (uint64_t)num : (uint64_t)num;
    const int64_t q = (int64_t)lrv_udiv_round_u64(mag, (uint64_t)den);
    return (int32_t)lrv_clamp_s64(num < 0 ? -q : q, -K_HPOLAR_ONE_Q16, K_HPOLAR_ONE_Q16);
}

static uint8_t cost_of_score(const k_hpolar_cost_params_t *p, int32_t s)
{
    const int64_t cu = p->cost_unexplored;
    if (s >= K_HPOLAR_ONE_Q16) return p->cost_lethal;
    if (s <= 0) {
        const int64_t v = lrv_rshift_round_s64(cu * K_HPOLAR_ONE_Q16 + (int64_t)s * (cu - p->cost_min), 16);
        return (uint8_t)(v < p->cost_min ? p->cost_min : v);
    }
    const int64_t v = lrv_rshift_round_s64(cu * K_HPOLAR_ONE_Q16 + (int64_t)s * (p->cost_lethal - cu), 16);
    return (uint8_t)(v > p->cost_lethal - 1 ? p->cost_lethal - 1 : v);
}

lrv_status_t k_hpolar_cost_s32(const k_hpolar_cost_params_t *p, k_dims_t dims, const k_hpolar_cell_t *cells,
                               uint8_t *cost)
{
    const lrv_status_t st = check(p, dims, cells, cost);
    if (st != LRV_OK) return st;
    const int32_t n = dims.w * dims.h;
    for (int32_t i = 0; i < n; i++) cost[i] = cost_of_score(p, score_q16(p, &cells[i]));
    return LRV_OK;
}

static uint8_t cost_ref(const k_hpolar_cost_params_t *p, const k_hpolar_cell_ref_t *c)
{
    double num = 0.0, den = (double)p->c_q16 / 65536.0, s, v;
    const double cmin = p->cost_min, cu = p->cost_unexplored, cl = p->cost_lethal;
    for (int k = 0; k < K_HPOLAR_BINS; k++) {
        num += (double)p->gw_q16[k] / 65536.0 * c->bin[k];
        den += c->bin[k];
    }
    s = den == 0.0 ? 0.0 : num / den;
    if (s >= 1.0) return p->cost_lethal;
    if (s <= 0.0) {
        v = cu + (s < -1.0 ? -1.0 : s) * (cu - cmin);
        v = v < cmin ? cmin : v;
    } else {
        v = cu + s * (cl - cu);
    }
    const int32_t r = lrv_round_f64_s32(v);
    return (uint8_t)(r > p->cost_lethal - 1 ? p->cost_lethal - 1 : r);
}

lrv_status_t k_hpolar_cost_s32_ref(const k_hpolar_cost_params_t *p, k_dims_t dims,
                                   const k_hpolar_cell_ref_t *cells, uint8_t *cost)
{
    const lrv_status_t st = check(p, dims, cells, cost);
    if (st != LRV_OK) return st;
    const int32_t n = dims.w * dims.h;
    for (int32_t i = 0; i < n; i++) cost[i] = cost_ref(p, &cells[i]);
    return LRV_OK;
}
