/* k_hpolar_accum_s32.c - evidence into the h-polar histograms; see
 * k_hpolar_accum_s32.h. */
#include "k_hpolar_accum_s32.h"

#include <stddef.h>

static lrv_status_t check(k_dims_t dims, const k_hpolar_point_t *pts, int32_t n_pts, const void *cells)
{
    if (!cells || (!pts && n_pts > 0)) return LRV_ERR_ARG;
    if (!k_hpolar_dims_ok(dims) || n_pts < 0 || n_pts > K_HPOLAR_ACCUM_MAX_POINTS) return LRV_ERR_SIZE;
    const int32_t n = dims.w * dims.h;
    for (int32_t i = 0; i < n_pts; i++) {
        const k_hpolar_point_t *q = &pts[i];
        if (q->cell < 0 || q->cell >= n) return LRV_ERR_RANGE;
        if (q->x_mm < -K_HPOLAR_MAX_REL_MM || q->x_mm > K_HPOLAR_MAX_REL_MM || q->y_mm < -K_HPOLAR_MAX_REL_MM ||
            q->y_mm > K_HPOLAR_MAX_REL_MM)
            return LRV_ERR_RANGE;
    }
    return LRV_OK;
}

lrv_status_t k_hpolar_accum_s32(k_dims_t dims, const k_hpolar_point_t *pts, int32_t n_pts,
                                k_hpolar_cell_t *cells)
{
    const lrv_status_t st = check(dims, pts, n_pts, cells);
    if (st != LRV_OK) return st;
    for (int32_t i = 0; i < n_pts; i++) {
        const k_hpolar_point_t *q = &pts[i];
        k_hpolar_cell_t *c = &cells[q->cell];
        int32_t add[K_HPOLAR_BINS];
        int64_t a = 0;
        for (int k = 0; k < K_HPOLAR_BINS; k++) {
            add[k] = (int32_t)lrv_rshift_round_s64((int64_t)q->p_uq0_16[k] * (int64_t)q->w_uq0_16, 16);
            a += add[k];
        }
        if (a == 0) continue;
        const int64_t s = k_hpolar_sum(c);
        c->x_mm = k_hpolar_wavg(s, c->x_mm, a, q->x_mm);
        c->y_mm = k_hpolar_wavg(s, c->y_mm, a, q->y_mm);
        for (int k = 0; k < K_HPOLAR_BINS; k++) c->bin_q15_16[k] = lrv_sat_add_s32(c->bin_q15_16[k], add[k]);
    }
    return LRV_OK;
}

lrv_status_t k_hpolar_accum_s32_ref(k_dims_t dims, const k_hpolar_point_t *pts, int32_t n_pts,
                                    k_hpolar_cell_ref_t *cells)
{
    const lrv_status_t st = check(dims, pts, n_pts, cells);
    if (st != LRV_OK) return st;
    for (int32_t i = 0; i < n_pts; i++) {
        const k_hpolar_point_t *q = &pts[i];
        k_hpolar_cell_ref_t *c = &cells[q->cell];
        double add[K_HPOLAR_BINS], a = 0.0, s = 0.0;
        for (int k = 0; k < K_HPOLAR_BINS; k++) {
            add[k] = (double)q->p_uq0_16[k] * (double)q->w_uq0_16 / 4294967296.0;
            a += add[k];
            s += c->bin[k];
        }
        if (a == 0.0) continue;
        c->x_mm = (s * c->x_mm + a * q->x_mm) / (s + a);
        c->y_mm = (s * c->y_mm + a * q->y_mm) / (s + a);
        for (int k = 0; k < K_HPOLAR_BINS; k++) c->bin[k] += add[k];
    }
    return LRV_OK;
}
