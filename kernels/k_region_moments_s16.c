/* k_region_moments_s16.c - per-region count, mean and variance; see
 * k_region_moments_s16.h. */
#include "k_region_moments_s16.h"

#include "lrv_fixed.h"

#include <stddef.h>

static lrv_status_t check_args(const k_region_moments_params_t *p, int width, int height,
                               const int16_t *dist_mm, const uint8_t *valid, const void *out)
{
    if (!p || !dist_mm || !valid || !out)
        return LRV_ERR_ARG;
    if (width < 1 || height < 1 || width > K_MOMENTS_MAX_DIM || height > K_MOMENTS_MAX_DIM)
        return LRV_ERR_SIZE;
    if (p->region_w < 1 || p->region_h < 1 || p->region_w > K_MOMENTS_MAX_AREA
        || p->region_h > K_MOMENTS_MAX_AREA
        || (int64_t)p->region_w * (int64_t)p->region_h > K_MOMENTS_MAX_AREA)
        return LRV_ERR_SIZE;
    return LRV_OK;
}

/* num / den rounded to nearest, ties away from zero, for num >= 0, den > 0
 * (num <= 2^62 so the addend cannot wrap). */
static uint64_t udiv_round(uint64_t num, uint64_t den)
{
    return (num + den / 2u) / den;
}

lrv_status_t k_region_moments_s16(const k_region_moments_params_t *p, int width, int height,
                                  const int16_t *dist_mm, const uint8_t *valid, k_region_stat_t *out)
{
    int rx, ry, nrx, nry;
    lrv_status_t st = check_args(p, width, height, dist_mm, valid, out);
    if (st != LRV_OK)
        return st;
    nrx = (width + p->region_w - 1) / p->region_w;
    nry = (height + p->region_h - 1) / p->region_h;
    for (ry = 0; ry < nry; ry++) {
        int y0 = ry * p->region_h;
        int y1 = y0 + p->region_h < height ? y0 + p->region_h : height;
        for (rx = 0; rx < nrx; rx++) {
            int x0 = rx * p->region_w;
            int x1 = x0 + p->region_w < width ? x0 + p->region_w : width;
            k_region_stat_t *o = &out[(size_t)ry * (size_t)nrx + (size_t)rx];
            int64_t sx = 0, sxx = 0;
            uint32_t n = 0;
            int x, y;
            for (y = y0; y < y1; y++) {
                const int16_t *d = dist_mm + (size_t)y * (size_t)width;
                const uint8_t *v = valid + (size_t)y * (size_t)width;
                /* per row: |sum| <= 65535 * 32768 and sum of squares <= 65535 * 2^30 */
                int32_t rs = 0;
                int64_t rss = 0;
                uint32_t rn = 0;
                for (x = x0; x < x1; x++) {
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
            if (n == 0) {
                o->count = 0;
                o->mean_mm = 0;
                o->var_mm2 = 0;
                continue;
            }
            {
                uint64_t un = n, mag = sx < 0 ? (uint64_t)(-sx) : (uint64_t)sx;
                int64_t mean = (int64_t)udiv_round(mag, un);
                /* n * sxx - sx^2 >= 0 exactly: both terms < 2^63 */
                uint64_t num = (uint64_t)((int64_t)n * sxx - sx * sx);
                uint64_t var = udiv_round(num, un * un);
                if (sx < 0)
                    mean = -mean;
                o->count = (uint16_t)n;
                o->mean_mm = lrv_sat_s32_to_s16((int32_t)mean);
                o->var_mm2 = var > (uint64_t)INT32_MAX ? INT32_MAX : (int32_t)var;
            }
        }
    }
    return LRV_OK;
}

lrv_status_t k_region_moments_s16_ref(const k_region_moments_params_t *p, int width, int height,
                                  const int16_t *dist_mm, const uint8_t *valid, k_region_stat_ref_t *out)
{
    int rx, ry, nrx, nry;
    lrv_status_t st = check_args(p, width, height, dist_mm, valid, out);
    if (st != LRV_OK)
        return st;
    nrx = (width + p->region_w - 1) / p->region_w;
    nry = (height + p->region_h - 1) / p->region_h;
    for (ry = 0; ry < nry; ry++) {
        int y0 = ry * p->region_h;
        int y1 = y0 + p->region_h < height ? y0 + p->region_h : height;
        for (rx = 0; rx < nrx; rx++) {
            int x0 = rx * p->region_w;
            int x1 = x0 + p->region_w < width ? x0 + p->region_w : width;
            k_region_stat_ref_t *o = &out[(size_t)ry * (size_t)nrx + (size_t)rx];
            double s = 0.0, ss = 0.0, mean;
            int n = 0, x, y;
            for (y = y0; y < y1; y++)
                for (x = x0; x < x1; x++)
                    if (valid[(size_t)y * (size_t)width + (size_t)x]) {
                        s += (double)dist_mm[(size_t)y * (size_t)width + (size_t)x];
                        n++;
                    }
            mean = n > 0 ? s / (double)n : 0.0;
            for (y = y0; y < y1; y++)
                for (x = x0; x < x1; x++)
                    if (valid[(size_t)y * (size_t)width + (size_t)x]) {
                        double dv = (double)dist_mm[(size_t)y * (size_t)width + (size_t)x] - mean;
                        ss += dv * dv;
                    }
            o->count = n;
            o->mean_mm = mean;
            o->var_mm2 = n > 0 ? ss / (double)n : 0.0;
        }
    }
    return LRV_OK;
}
