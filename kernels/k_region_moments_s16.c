/* k_region_moments_s16.c - per-region count, mean and variance; see
 * k_region_moments_s16.h. */
#include "k_region_moments_s16.h"

#include "lrv_fixed.h"

#include <stddef.h>

static lrv_status_t check_args(const k_region_moments_params_t *p, k_dims_t dims,
                               const int16_t *dist_mm, const uint8_t *valid, const void *out)
{
    if (!p || !dist_mm || !valid || !out)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_REGION_MOMENTS_MAX_DIM))
        return LRV_ERR_SIZE;
    if (p->region_w < 1 || p->region_h < 1 || p->region_w > K_REGION_MOMENTS_MAX_AREA
        || p->region_h > K_REGION_MOMENTS_MAX_AREA
        || (int64_t)p->region_w * (int64_t)p->region_h > K_REGION_MOMENTS_MAX_AREA)
        return LRV_ERR_SIZE;
    return LRV_OK;
}

/* A region's pixels: columns x0..x1-1 of rows y0..y1-1. */
typedef struct {
    int x0, x1, y0, y1;
} region_t;

/* The statistics of region r of a width-wide image (see the header). */
static k_region_stat_t region_stat(const int16_t *dist_mm, const uint8_t *valid, int width, region_t r)
{
    k_region_stat_t o = { 0, 0, 0 };
    int64_t sx = 0, sxx = 0;
    uint32_t n = 0;
    int x, y;
    for (y = r.y0; y < r.y1; y++) {
        const int16_t *d = dist_mm + (size_t)y * (size_t)width;
        const uint8_t *v = valid + (size_t)y * (size_t)width;
        /* per row: |sum| <= 65535 * 32768 and sum of squares <= 65535 * 2^30 */
        int32_t rs = 0;
        int64_t rss = 0;
        uint32_t rn = 0;
        for (x = r.x0; x < r.x1; x++) {
            int32_t m = v[x] != 0;
            int32_t dx = (int32_t)d[x] * m;
            rn += (uint32_t)m;
            rs += dx;
            rss += dx * dx;             /* <= 2^30: exact in int32 */
        }
        n += rn;
        sx += rs;
        sxx += rss;
    }
    if (n > 0) {
        uint64_t un = n, mag = sx < 0 ? (uint64_t)(-sx) : (uint64_t)sx;
        int64_t mean = (int64_t)lrv_udiv_round_u64(mag, un);
        /* n * sxx - sx^2 >= 0 exactly: both terms < 2^63 */
        uint64_t num = (uint64_t)((int64_t)n * sxx - sx * sx);
        uint64_t var = lrv_udiv_round_u64(num, un * un);
        if (sx < 0)
            mean = -mean;
        o.count = (uint16_t)n;
        o.mean_mm = lrv_sat_s32_to_s16((int32_t)mean);
        o.var_mm2 = var > (uint64_t)INT32_MAX ? INT32_MAX : (int32_t)var;
    }
    return o;
}

/* Region (rx, ry) of the grid, cut short by the image edge. */
static region_t region_at(const k_region_moments_params_t *p, k_dims_t dims, int rx, int ry)
{
    region_t r;
    r.x0 = rx * p->region_w;
    r.x1 = r.x0 + p->region_w < dims.w ? r.x0 + p->region_w : dims.w;
    r.y0 = ry * p->region_h;
    r.y1 = r.y0 + p->region_h < dims.h ? r.y0 + p->region_h : dims.h;
    return r;
}

lrv_status_t k_region_moments_s16(const k_region_moments_params_t *p, k_dims_t dims,
                                  const int16_t *dist_mm, const uint8_t *valid, k_region_stat_t *out)
{
    int rx, ry, nrx, nry;
    lrv_status_t st = check_args(p, dims, dist_mm, valid, out);
    if (st != LRV_OK)
        return st;
    nrx = (dims.w + p->region_w - 1) / p->region_w;
    nry = (dims.h + p->region_h - 1) / p->region_h;
    for (ry = 0; ry < nry; ry++)
        for (rx = 0; rx < nrx; rx++)
            out[(size_t)ry * (size_t)nrx + (size_t)rx] =
                region_stat(dist_mm, valid, dims.w, region_at(p, dims, rx, ry));
    return LRV_OK;
}

/* The float twin of region_stat. */
static k_region_stat_ref_t region_stat_ref(const int16_t *dist_mm, const uint8_t *valid, int width, region_t r)
{
    k_region_stat_ref_t o;
    double s = 0.0, ss = 0.0, mean;
    int n = 0, x, y;
    for (y = r.y0; y < r.y1; y++)
        for (x = r.x0; x < r.x1; x++)
            if (valid[(size_t)y * (size_t)width + (size_t)x]) {
                s += (double)dist_mm[(size_t)y * (size_t)width + (size_t)x];
                n++;
            }
    mean = n > 0 ? s / (double)n : 0.0;
    for (y = r.y0; y < r.y1; y++)
        for (x = r.x0; x < r.x1; x++)
            if (valid[(size_t)y * (size_t)width + (size_t)x]) {
                double dv = (double)dist_mm[(size_t)y * (size_t)width + (size_t)x] - mean;
                ss += dv * dv;
            }
    o.count = n;
    o.mean_mm = mean;
    o.var_mm2 = n > 0 ? ss / (double)n : 0.0;
    return o;
}

lrv_status_t k_region_moments_s16_ref(const k_region_moments_params_t *p, k_dims_t dims,
                                      const int16_t *dist_mm, const uint8_t *valid, k_region_stat_ref_t *out)
{
    int rx, ry, nrx, nry;
    lrv_status_t st = check_args(p, dims, dist_mm, valid, out);
    if (st != LRV_OK)
        return st;
    nrx = (dims.w + p->region_w - 1) / p->region_w;
    nry = (dims.h + p->region_h - 1) / p->region_h;
    for (ry = 0; ry < nry; ry++)
        for (rx = 0; rx < nrx; rx++)
            out[(size_t)ry * (size_t)nrx + (size_t)rx] =
                region_stat_ref(dist_mm, valid, dims.w, region_at(p, dims, rx, ry));
    return LRV_OK;
}
