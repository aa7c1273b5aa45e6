/* k_hpolar_shift_s32.c - re-centring the h-polar map; see
 * k_hpolar_shift_s32.h. */
#include "k_hpolar_shift_s32.h"

#include <stddef.h>

static int overlap(const void *a, const void *b, size_t bytes)
{
    const uintptr_t x = (uintptr_t)a, y = (uintptr_t)b;
    return x < y + bytes && y < x + bytes;
}

static int out_of_map(int64_t v)
{
    return v < -K_HPOLAR_MAX_REL_MM || v > K_HPOLAR_MAX_REL_MM;
}

static lrv_status_t check_common(const k_hpolar_shift_params_t *p, k_dims_t dims, const void *src,
                                 const int32_t *dest, const void *dst, size_t cell_bytes)
{
    if (!p || !src || !dest || !dst) return LRV_ERR_ARG;
    if (!k_hpolar_dims_ok(dims)) return LRV_ERR_SIZE;
    if (overlap(src, dst, (size_t)dims.w * (size_t)dims.h * cell_bytes)) return LRV_ERR_ARG;
    if (p->tx_mm < -2 * K_HPOLAR_MAX_REL_MM || p->tx_mm > 2 * K_HPOLAR_MAX_REL_MM ||
        p->ty_mm < -2 * K_HPOLAR_MAX_REL_MM || p->ty_mm > 2 * K_HPOLAR_MAX_REL_MM)
        return LRV_ERR_RANGE;
    const int32_t n = dims.w * dims.h;
    for (int32_t i = 0; i < n; i++)
        if (dest[i] < -1 || dest[i] >= n) return LRV_ERR_RANGE;
    return LRV_OK;
}

static lrv_status_t check(const k_hpolar_shift_params_t *p, k_dims_t dims, const k_hpolar_cell_t *src,
                          const int32_t *dest, const k_hpolar_cell_t *dst)
{
    const lrv_status_t st = check_common(p, dims, src, dest, dst, sizeof *src);
    if (st != LRV_OK) return st;
    const int32_t n = dims.w * dims.h;
    for (int32_t i = 0; i < n; i++) {
        if (dest[i] < 0 || k_hpolar_sum(&src[i]) == 0) continue;
        if (out_of_map((int64_t)src[i].x_mm - p->tx_mm) || out_of_map((int64_t)src[i].y_mm - p->ty_mm))
            return LRV_ERR_RANGE;
    }
    return LRV_OK;
}

lrv_status_t k_hpolar_shift_s32(const k_hpolar_shift_params_t *p, k_dims_t dims, const k_hpolar_cell_t *src,
                                const int32_t *dest, k_hpolar_cell_t *dst)
{
    const lrv_status_t st = check(p, dims, src, dest, dst);
    if (st != LRV_OK) return st;
    const int32_t n = dims.w * dims.h;
    const k_hpolar_cell_t empty = { { 0, 0, 0, 0, 0 }, 0, 0 };
    for (int32_t i = 0; i < n; i++) dst[i] = empty;
    for (int32_t i = 0; i < n; i++) {
        const k_hpolar_cell_t *s = &src[i];
        const int64_t ss = k_hpolar_sum(s);
        if (dest[i] < 0 || ss == 0) continue;
        k_hpolar_cell_t *d = &dst[dest[i]];
        const int64_t sd = k_hpolar_sum(d);
        const int32_t x = s->x_mm - p->tx_mm, y = s->y_mm - p->ty_mm;   /* in range: checked */
        d->x_mm = sd == 0 ? x : k_hpolar_wavg(sd, d->x_mm, ss, x);
        d->y_mm = sd == 0 ? y : k_hpolar_wavg(sd, d->y_mm, ss, y);
        for (int k = 0; k < K_HPOLAR_BINS; k++) d->bin_q15_16[k] = lrv_sat_add_s32(d->bin_q15_16[k], s->bin_q15_16[k]);
    }
    return LRV_OK;
}

static double sum_ref(const k_hpolar_cell_ref_t *c)
{
    double s = 0.0;
    for (int k = 0; k < K_HPOLAR_BINS; k++) s += c->bin[k];
    return s;
}

lrv_status_t k_hpolar_shift_s32_ref(const k_hpolar_shift_params_t *p, k_dims_t dims,
                                    const k_hpolar_cell_ref_t *src, const int32_t *dest,
                                    k_hpolar_cell_ref_t *dst)
{
    lrv_status_t st = check_common(p, dims, src, dest, dst, sizeof *src);
    if (st != LRV_OK) return st;
    const int32_t n = dims.w * dims.h;
    for (int32_t i = 0; i < n; i++) {
        if (dest[i] < 0 || sum_ref(&src[i]) == 0.0) continue;
        const double x = src[i].x_mm - p->tx_mm, y = src[i].y_mm - p->ty_mm;
        if (!(x >= -K_HPOLAR_MAX_REL_MM && x <= K_HPOLAR_MAX_REL_MM && y >= -K_HPOLAR_MAX_REL_MM &&
              y <= K_HPOLAR_MAX_REL_MM))
            return LRV_ERR_RANGE;
    }
    const k_hpolar_cell_ref_t empty = { { 0, 0, 0, 0, 0 }, 0, 0 };
    for (int32_t i = 0; i < n; i++) dst[i] = empty;
    for (int32_t i = 0; i < n; i++) {
        const k_hpolar_cell_ref_t *s = &src[i];
        const double ss = sum_ref(s);
        if (dest[i] < 0 || ss == 0.0) continue;
        k_hpolar_cell_ref_t *d = &dst[dest[i]];
        const double sd = sum_ref(d), x = s->x_mm - p->tx_mm, y = s->y_mm - p->ty_mm;
        d->x_mm = (sd * d->x_mm + ss * x) / (sd + ss);
        d->y_mm = (sd * d->y_mm + ss * y) / (sd + ss);
        for (int k = 0; k < K_HPOLAR_BINS; k++) d->bin[k] += s->bin[k];
    }
    return LRV_OK;
}
