/* k_hpolar_decay_s32.c - decay of the h-polar histograms; see
 * k_hpolar_decay_s32.h. */
#include "k_hpolar_decay_s32.h"

#include <stddef.h>

static lrv_status_t check(const k_hpolar_decay_params_t *p, k_dims_t dims, const void *cells)
{
    if (!p || !cells) return LRV_ERR_ARG;
    if (!k_hpolar_dims_ok(dims)) return LRV_ERR_SIZE;
    if (p->decay_q16 < 0 || p->decay_q16 > K_HPOLAR_ONE_Q16 || p->min_sum_q16 < 0) return LRV_ERR_RANGE;
    return LRV_OK;
}

lrv_status_t k_hpolar_decay_s32(const k_hpolar_decay_params_t *p, k_dims_t dims, k_hpolar_cell_t *cells)
{
    const lrv_status_t st = check(p, dims, cells);
    if (st != LRV_OK) return st;
    const int32_t n = dims.w * dims.h, d = p->decay_q16;
    for (int32_t i = 0; i < n; i++) {
        k_hpolar_cell_t *c = &cells[i];
        int64_t sum = 0;
        for (int k = 0; k < K_HPOLAR_BINS; k++) {
            c->bin_q15_16[k] = lrv_qmul_s32(c->bin_q15_16[k], d, 16);
            sum += c->bin_q15_16[k];
        }
        if (sum < p->min_sum_q16 || sum == 0) {
            for (int k = 0; k < K_HPOLAR_BINS; k++) c->bin_q15_16[k] = 0;
            c->x_mm = 0;
            c->y_mm = 0;
        }
    }
    return LRV_OK;
}

lrv_status_t k_hpolar_decay_s32_ref(const k_hpolar_decay_params_t *p, k_dims_t dims, k_hpolar_cell_ref_t *cells)
{
    const lrv_status_t st = check(p, dims, cells);
    if (st != LRV_OK) return st;
    const int32_t n = dims.w * dims.h;
    const double d = (double)p->decay_q16 / 65536.0, lim = (double)p->min_sum_q16 / 65536.0;
    for (int32_t i = 0; i < n; i++) {
        k_hpolar_cell_ref_t *c = &cells[i];
        double sum = 0.0;
        for (int k = 0; k < K_HPOLAR_BINS; k++) {
            c->bin[k] *= d;
            sum += c->bin[k];
        }
        if (sum < lim || sum == 0.0) {
            for (int k = 0; k < K_HPOLAR_BINS; k++) c->bin[k] = 0.0;
            c->x_mm = 0.0;
            c->y_mm = 0.0;
        }
    }
    return LRV_OK;
}
