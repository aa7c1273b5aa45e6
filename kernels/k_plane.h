/* k_plane.h - the plane type shared by the ground-plane kernels, and its
 * conversion to the fixed-point form the per-point kernels use.
 *
 * Frame and units.  Body frame: x forward, y left, z up, origin on the ground
 * under the vehicle.  A plane is n . p + d = 0 with n a unit normal (n_z > 0
 * for a ground plane), p and d in metres; the signed distance of p is
 * n . p + d, positive above the plane.  Points reach the kernels as int16_t
 * millimetres (|coordinate| <= 32767 mm).
 *
 * Fixed-point form (k_plane_to_fixed).  The normal goes to Q1.14 (n * 16384,
 * int16_t) and the offset to whole millimetres (int32_t), both rounded to
 * nearest with ties away from zero.  A point's distance in Q14 millimetres is
 * then  n_q1_14 . p_mm + d_mm * 2^14,  exact in int32_t:
 *   |n_q1_14 . p_mm| <= |n_q1_14| |p_mm| <= K_PLANE_NQ14_NORM_MAX * 32767 * sqrt(3)
 *                   = 16400 * 56755 < 9.31e8 < 2^30,
 *   |d_mm * 2^14|  <= K_PLANE_D_MM_MAX * 2^14 = 2^30,
 * so |sum| < 2.01e9 stays below 2^31 - 2^13: within the domain of
 * lrv_rshift_round_s32_bounded(e, 14), which the kernels use to round such a
 * distance to whole millimetres (ties away from zero).  The conversion refuses (LRV_ERR_RANGE) a
 * plane whose components are not finite, whose |n_i| exceeds 1.001, whose
 * Q14 normal is longer than K_PLANE_NQ14_NORM_MAX, or whose |d| exceeds
 * 65.535 m.  It does not renormalise: a normal that is not unit scales every
 * distance by its length.
 *
 * Moments (k_moments3_t).  The exact integer sums over a set of int16_t mm
 * points that k_plane_inliers_s16 accumulates and k_plane_refit reads.
 */
#ifndef K_PLANE_H
#define K_PLANE_H

#include <stdint.h>

#include "lrv_fixed.h"
#include "lrv_status.h"

typedef struct {
    float n[3];   /* unit normal, body frame */
    float d;      /* offset, metres: n . p + d = 0 on the plane */
} k_plane_t;

/* Exact integer sums over points: count, coordinates (mm) and their
 * products (mm^2).  Each product is at most 2^30 in magnitude, so no sum can
 * overflow before 2^33 points. */
typedef struct {
    int64_t n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz;
} k_moments3_t;

#define K_MOMENTS3_INIT { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 }

#define K_PLANE_D_MM_MAX       65535       /* |d| <= 65.535 m in the fixed-point form */
#define K_PLANE_NQ14_NORM_MAX  16400       /* |n_q1_14| (Euclidean) <= 16400 (1.00098) */

/* The fixed-point form of pl: n_q1_14[i] = round(n[i] * 16384), d_mm =
 * round(d * 1000), ties away from zero.  LRV_ERR_ARG on NULL, LRV_ERR_RANGE
 * for a plane outside the domain above (nothing written then). */
static inline lrv_status_t k_plane_to_fixed(const k_plane_t *pl, int16_t n_q1_14[3], int32_t *d_mm)
{
    int32_t q[3], dm;
    int64_t norm2;
    int i;
    double d;
    if (!pl || !n_q1_14 || !d_mm)
        return LRV_ERR_ARG;
    for (i = 0; i < 3; i++) {
        double c = (double)pl->n[i];
        if (!(c >= -1.001 && c <= 1.001))          /* also false for NaN */
            return LRV_ERR_RANGE;
        q[i] = lrv_round_f64_s32(c * 16384.0);
    }
    norm2 = (int64_t)q[0] * q[0] + (int64_t)q[1] * q[1] + (int64_t)q[2] * q[2];
    if (norm2 > (int64_t)K_PLANE_NQ14_NORM_MAX * K_PLANE_NQ14_NORM_MAX)
        return LRV_ERR_RANGE;
    d = (double)pl->d * 1000.0;
    if (!(d >= -(double)K_PLANE_D_MM_MAX - 0.5 && d < (double)K_PLANE_D_MM_MAX + 0.5))
        return LRV_ERR_RANGE;
    dm = lrv_round_f64_s32(d);
    if (dm > K_PLANE_D_MM_MAX || dm < -K_PLANE_D_MM_MAX)
        return LRV_ERR_RANGE;
    for (i = 0; i < 3; i++)
        n_q1_14[i] = (int16_t)q[i];
    *d_mm = dm;
    return LRV_OK;
}

#endif
