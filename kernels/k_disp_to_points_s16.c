/* k_disp_to_points_s16.c - disparity to body-frame points; see
 * k_disp_to_points_s16.h. */
#include "k_disp_to_points_s16.h"

#include "lrv_fixed.h"

#include <math.h>
#include <stddef.h>

static int finite_in(double v, double lo, double hi)
{
    return isfinite(v) && v >= lo && v <= hi;
}

lrv_status_t k_disp_to_points_params_init(k_disp_to_points_params_t *p, int width, int height, float fx, float fy, float cx,
                                  float cy, float baseline_m, const float R_body_cam[9],
                                  const float t_body_cam[3], float max_range_m)
{
    double fb16;
    int32_t i;
    if (!p || !R_body_cam || !t_body_cam)
        return LRV_ERR_ARG;
    if (width < 1 || width > K_DISP_TO_POINTS_MAX_W || height < 1 || height > K_DISP_TO_POINTS_MAX_H)
        return LRV_ERR_SIZE;
    if (!finite_in(fx, 1e-3, 1e7) || !finite_in(fy, 1e-3, 1e7) || !finite_in(baseline_m, 1e-6, 1e3)
        || !finite_in(cx, -1e7, 1e7) || !finite_in(cy, -1e7, 1e7)
        || !finite_in(max_range_m, 1e-3, K_DISP_TO_POINTS_MAX_RANGE_MM / 1000.0))
        return LRV_ERR_RANGE;
    for (i = 0; i < 9; i++)
        if (!finite_in(R_body_cam[i], -1.0, 1.0))
            return LRV_ERR_RANGE;
    for (i = 0; i < 3; i++)
        if (!finite_in(t_body_cam[i], -1000.0, 1000.0))
            return LRV_ERR_RANGE;

    p->width = width;
    p->height = height;
    p->fx = fx; p->fy = fy; p->cx = cx; p->cy = cy; p->baseline_m = baseline_m;
    for (i = 0; i < 9; i++) {
        p->R_body_cam[i] = R_body_cam[i];
        p->R_q1_14[i] = lrv_q_from_double((double)R_body_cam[i], 14);
    }
    for (i = 0; i < 3; i++) {
        p->t_body_cam[i] = t_body_cam[i];
        p->t_mm[i] = lrv_q_from_double((double)t_body_cam[i] * 1000.0, 0);
    }
    for (i = 0; i < K_DISP_TO_POINTS_MAX_W; i++)
        p->kx_q15_16[i] = i < width ? lrv_q_from_double(((double)i - (double)cx) / (double)fx, 16) : 0;
    for (i = 0; i < K_DISP_TO_POINTS_MAX_H; i++)
        p->ky_q15_16[i] = i < height ? lrv_q_from_double(((double)i - (double)cy) / (double)fy, 16) : 0;
    /* Z(d) = fx B / (d / 16) m = 16000 fx B / d mm */
    fb16 = 16000.0 * (double)fx * (double)baseline_m;
    p->z_lut_mm[0] = 0;
    for (i = 1; i < K_DISP_TO_POINTS_MAX_DISP_Q11_4; i++)
        p->z_lut_mm[i] = lrv_q_from_double(fb16 / (double)i, 0);
    p->max_range_mm = lrv_q_from_double((double)max_range_m * 1000.0, 0);
    if (p->max_range_mm < 1)
        p->max_range_mm = 1;
    if (p->max_range_mm > K_DISP_TO_POINTS_MAX_RANGE_MM)
        p->max_range_mm = K_DISP_TO_POINTS_MAX_RANGE_MM;
    /* z_lut_mm is non-increasing in d, so the range test is a disparity bound */
    p->min_disp_q11_4 = K_DISP_TO_POINTS_MAX_DISP_Q11_4;
    for (i = 1; i < K_DISP_TO_POINTS_MAX_DISP_Q11_4; i++)
        if (p->z_lut_mm[i] <= p->max_range_mm) {
            p->min_disp_q11_4 = i;
            break;
        }
    return LRV_OK;
}

/* Bounds the int64 accumulators rely on (see the header). */
static lrv_status_t check_params(const k_disp_to_points_params_t *p)
{
    int i;
    if (p->width < 1 || p->width > K_DISP_TO_POINTS_MAX_W || p->height < 1 || p->height > K_DISP_TO_POINTS_MAX_H)
        return LRV_ERR_SIZE;
    if (p->max_range_mm < 1 || p->max_range_mm > K_DISP_TO_POINTS_MAX_RANGE_MM || p->min_disp_q11_4 < 1)
        return LRV_ERR_RANGE;
    for (i = 0; i < 9; i++)
        if (p->R_q1_14[i] < -16384 || p->R_q1_14[i] > 16384)
            return LRV_ERR_RANGE;
    for (i = 0; i < 3; i++)
        if (p->t_mm[i] < -K_DISP_TO_POINTS_MAX_T_MM || p->t_mm[i] > K_DISP_TO_POINTS_MAX_T_MM)
            return LRV_ERR_RANGE;
    return LRV_OK;
}

static lrv_status_t check_args(const k_disp_to_points_params_t *p, const int16_t *disp, const void *xyz,
                               const int32_t *idx, int32_t max_points, const int32_t *n_points)
{
    if (!p || !disp || !xyz || !idx || !n_points || max_points < 0)
        return LRV_ERR_ARG;
    return check_params(p);
}

/* The point selection rule shared by the kernel and its twin. */
static int takes_point(const k_disp_to_points_params_t *p, int32_t d)
{
    return d >= p->min_disp_q11_4 && d < K_DISP_TO_POINTS_MAX_DISP_Q11_4 && p->z_lut_mm[d] <= p->max_range_mm;
}

lrv_status_t k_disp_to_points_s16(const k_disp_to_points_params_t *p, const int16_t *disp_q11_4, int16_t *xyz_mm,
                                  int32_t *pixel_idx, int32_t max_points, int32_t *n_points)
{
    int32_t n = 0;
    int u, v, k;
    int64_t t30[3];
    lrv_status_t st = check_args(p, disp_q11_4, xyz_mm, pixel_idx, max_points, n_points);
    if (st != LRV_OK)
        return st;
    *n_points = 0;
    for (k = 0; k < 3; k++)
        t30[k] = (int64_t)p->t_mm[k] * ((int64_t)1 << 30);
    for (v = 0; v < p->height; v++) {
        const int16_t *row = disp_q11_4 + (size_t)v * (size_t)p->width;
        /* per row: the y and z parts of c_k, Q30 */
        int64_t cy[3];
        for (k = 0; k < 3; k++)
            cy[k] = (int64_t)p->R_q1_14[3 * k + 1] * p->ky_q15_16[v] + (int64_t)p->R_q1_14[3 * k + 2] * 65536;
        for (u = 0; u < p->width; u++) {
            int32_t d = row[u];
            int64_t z, kx;
            if (!takes_point(p, d))
                continue;
            if (n >= max_points) {
                *n_points = n;
                return LRV_ERR_SIZE;
            }
            z = p->z_lut_mm[d];
            kx = p->kx_q15_16[u];
            for (k = 0; k < 3; k++) {
                int64_t a = z * ((int64_t)p->R_q1_14[3 * k] * kx + cy[k]) + t30[k];
                xyz_mm[3 * (size_t)n + (size_t)k] =
                    lrv_sat_s32_to_s16(lrv_sat_s64_to_s32(lrv_rshift_round_s64(a, 30)));
            }
            pixel_idx[n] = v * p->width + u;
            n++;
        }
    }
    *n_points = n;
    return LRV_OK;
}

lrv_status_t k_disp_to_points_s16_ref(const k_disp_to_points_params_t *p, const int16_t *disp_q11_4, float *xyz_m,
                                  int32_t *pixel_idx, int32_t max_points, int32_t *n_points)
{
    int32_t n = 0;
    int u, v, k;
    lrv_status_t st = check_args(p, disp_q11_4, xyz_m, pixel_idx, max_points, n_points);
    if (st != LRV_OK)
        return st;
    *n_points = 0;
    for (v = 0; v < p->height; v++) {
        for (u = 0; u < p->width; u++) {
            int32_t d = disp_q11_4[(size_t)v * (size_t)p->width + (size_t)u];
            float z, c[3];
            if (!takes_point(p, d))
                continue;
            if (n >= max_points) {
                *n_points = n;
                return LRV_ERR_SIZE;
            }
            z = p->fx * p->baseline_m / ((float)d / 16.0f);
            c[0] = ((float)u - p->cx) * z / p->fx;
            c[1] = ((float)v - p->cy) * z / p->fy;
            c[2] = z;
            for (k = 0; k < 3; k++)
                xyz_m[3 * (size_t)n + (size_t)k] = p->R_body_cam[3 * k] * c[0] + p->R_body_cam[3 * k + 1] * c[1]
                                                   + p->R_body_cam[3 * k + 2] * c[2] + p->t_body_cam[k];
            pixel_idx[n] = v * p->width + u;
            n++;
        }
    }
    *n_points = n;
    return LRV_OK;
}
