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

static lrv_status_t check_rig(k_dims_t dims, const k_disp_to_points_rig_t *rig, float max_range_m)
{
    int32_t i;
    if (dims.w < 1 || dims.w > K_DISP_TO_POINTS_MAX_W || dims.h < 1 || dims.h > K_DISP_TO_POINTS_MAX_H)
        return LRV_ERR_SIZE;
    if (!finite_in(rig->fx, 1e-3, 1e7) || !finite_in(rig->fy, 1e-3, 1e7) || !finite_in(rig->baseline_m, 1e-6, 1e3)
        || !finite_in(rig->cx, -1e7, 1e7) || !finite_in(rig->cy, -1e7, 1e7)
        || !finite_in(max_range_m, 1e-3, K_DISP_TO_POINTS_MAX_RANGE_MM / 1000.0))
        return LRV_ERR_RANGE;
    for (i = 0; i < 9; i++)
        if (!finite_in(rig->R_body_cam[i], -1.0, 1.0))
            return LRV_ERR_RANGE;
    for (i = 0; i < 3; i++)
        if (!finite_in(rig->t_body_cam[i], -1000.0, 1000.0))
            return LRV_ERR_RANGE;
    return LRV_OK;
}

/* z_lut_mm, max_range_mm and min_disp_q11_4 from the rig's fx B. */
static void depth_tables(k_disp_to_points_params_t *p, float max_range_m)
{
    /* Z(d) = fx B / (d / 16) m = 16000 fx B / d mm */
    double fb16 = 16000.0 * (double)p->rig.fx * (double)p->rig.baseline_m;
    int32_t i;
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
}

lrv_status_t k_disp_to_points_params_init(k_disp_to_points_params_t *p, k_dims_t dims,
                                          const k_disp_to_points_rig_t *rig, float max_range_m)
{
    const k_disp_to_points_rig_t *r;
    int32_t i;
    lrv_status_t st;
    if (!p || !rig)
        return LRV_ERR_ARG;
    st = check_rig(dims, rig, max_range_m);
    if (st != LRV_OK)
        return st;
    p->dims = dims;
    p->rig = *rig;
    r = &p->rig;
    for (i = 0; i < 9; i++)
        p->R_q1_14[i] = lrv_q_from_double((double)r->R_body_cam[i], 14);
    for (i = 0; i < 3; i++)
        p->t_mm[i] = lrv_q_from_double((double)r->t_body_cam[i] * 1000.0, 0);
    for (i = 0; i < K_DISP_TO_POINTS_MAX_W; i++)
        p->kx_q15_16[i] = i < dims.w ? lrv_q_from_double(((double)i - (double)r->cx) / (double)r->fx, 16) : 0;
    for (i = 0; i < K_DISP_TO_POINTS_MAX_H; i++)
        p->ky_q15_16[i] = i < dims.h ? lrv_q_from_double(((double)i - (double)r->cy) / (double)r->fy, 16) : 0;
    depth_tables(p, max_range_m);
    return LRV_OK;
}

/* The checks of the kernel and its twin, in the order ARG, SIZE, RANGE;
 * the bounds the int64 accumulators rely on (see the header). */
static lrv_status_t check_args(const k_disp_to_points_params_t *p, const int16_t *disp, const void *xyz,
                               const int32_t *idx, int32_t max_points, const int32_t *n_points)
{
    int i;
    if (!p || !disp || !xyz || !idx || !n_points)
        return LRV_ERR_ARG;
    if (p->dims.w < 1 || p->dims.w > K_DISP_TO_POINTS_MAX_W || p->dims.h < 1 ||
        p->dims.h > K_DISP_TO_POINTS_MAX_H || max_points < 0)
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

/* The point selection rule shared by the kernel and its twin. */
static int takes_point(const k_disp_to_points_params_t *p, int32_t d)
{
    return d >= p->min_disp_q11_4 && d < K_DISP_TO_POINTS_MAX_DISP_Q11_4 && p->z_lut_mm[d] <= p->max_range_mm;
}

/* LRV_OK if at most max_points pixels qualify (always so when the map has no
 * more pixels than that), else LRV_ERR_SIZE: checked before any output is
 * written. */
static lrv_status_t check_capacity(const k_disp_to_points_params_t *p, const int16_t *disp, int32_t max_points)
{
    int32_t i, n = 0, npix = p->dims.w * p->dims.h;
    if (max_points >= npix)
        return LRV_OK;
    for (i = 0; i < npix; i++)
        n += takes_point(p, disp[i]);
    return n > max_points ? LRV_ERR_SIZE : LRV_OK;
}

/* The points of row v, appended at xyz_mm / pixel_idx[n]; returns the new n. */
static int32_t row_points(const k_disp_to_points_params_t *p, const int16_t *row, int32_t v, const int64_t t30[3],
                          int16_t *xyz_mm, int32_t *pixel_idx, int32_t n)
{
    int64_t cy[3];
    int32_t u;
    int k;
    /* per row: the y and z parts of c_k, Q30 */
    for (k = 0; k < 3; k++)
        cy[k] = (int64_t)p->R_q1_14[3 * k + 1] * p->ky_q15_16[v] + (int64_t)p->R_q1_14[3 * k + 2] * 65536;
    for (u = 0; u < p->dims.w; u++) {
        int32_t d = row[u];
        int64_t z, kx;
        if (!takes_point(p, d))
            continue;
        z = p->z_lut_mm[d];
        kx = p->kx_q15_16[u];
        for (k = 0; k < 3; k++) {
            int64_t a = z * ((int64_t)p->R_q1_14[3 * k] * kx + cy[k]) + t30[k];
            xyz_mm[3 * (size_t)n + (size_t)k] =
                lrv_sat_s32_to_s16(lrv_sat_s64_to_s32(lrv_rshift_round_s64(a, 30)));
        }
        pixel_idx[n] = v * p->dims.w + u;
        n++;
    }
    return n;
}

lrv_status_t k_disp_to_points_s16(const k_disp_to_points_params_t *p, const int16_t *disp_q11_4,
                                  int16_t *xyz_mm, int32_t *pixel_idx, int32_t max_points,
                                  int32_t *n_points)
{
    int32_t n = 0, v;
    int k;
    int64_t t30[3];
    lrv_status_t st = check_args(p, disp_q11_4, xyz_mm, pixel_idx, max_points, n_points);
    if (st == LRV_OK)
        st = check_capacity(p, disp_q11_4, max_points);
    if (st != LRV_OK)
        return st;
    for (k = 0; k < 3; k++)
        t30[k] = (int64_t)p->t_mm[k] * ((int64_t)1 << 30);
    for (v = 0; v < p->dims.h; v++)
        n = row_points(p, disp_q11_4 + (size_t)v * (size_t)p->dims.w, v, t30, xyz_mm, pixel_idx, n);
    *n_points = n;
    return LRV_OK;
}

lrv_status_t k_disp_to_points_s16_ref(const k_disp_to_points_params_t *p, const int16_t *disp_q11_4,
                                      float *xyz_m, int32_t *pixel_idx, int32_t max_points,
                                      int32_t *n_points)
{
    const k_disp_to_points_rig_t *r;
    int32_t n = 0, u, v;
    int k;
    lrv_status_t st = check_args(p, disp_q11_4, xyz_m, pixel_idx, max_points, n_points);
    if (st == LRV_OK)
        st = check_capacity(p, disp_q11_4, max_points);
    if (st != LRV_OK)
        return st;
    r = &p->rig;
    for (v = 0; v < p->dims.h; v++) {
        for (u = 0; u < p->dims.w; u++) {
            int32_t d = disp_q11_4[(size_t)v * (size_t)p->dims.w + (size_t)u];
            float z, c[3];
            if (!takes_point(p, d))
                continue;
            z = r->fx * r->baseline_m / ((float)d / 16.0f);
            c[0] = ((float)u - r->cx) * z / r->fx;
            c[1] = ((float)v - r->cy) * z / r->fy;
            c[2] = z;
            for (k = 0; k < 3; k++)
                xyz_m[3 * (size_t)n + (size_t)k] = r->R_body_cam[3 * k] * c[0] + r->R_body_cam[3 * k + 1] * c[1]
                                                   + r->R_body_cam[3 * k + 2] * c[2] + r->t_body_cam[k];
            pixel_idx[n] = v * p->dims.w + u;
            n++;
        }
    }
    *n_points = n;
    return LRV_OK;
}
