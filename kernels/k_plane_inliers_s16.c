/* k_plane_inliers_s16.c - inlier moments of a plane; see
 * k_plane_inliers_s16.h. */
#include "k_plane_inliers_s16.h"

#include <stddef.h>

#define INLIER_BLOCK 512      /* points per selection block: uint16_t indices */

/* Adds the points of b[idx[0..k-1]] to m. */
static void add_moments(k_moments3_t *m, const int16_t *b, const uint16_t *idx, int k)
{
    int p;
    for (p = 0; p < k; p++) {
        int32_t x = b[3 * idx[p]], y = b[3 * idx[p] + 1], z = b[3 * idx[p] + 2];
        m->sx += x; m->sy += y; m->sz += z;
        m->sxx += (int64_t)(x * x); m->sxy += (int64_t)(x * y); m->sxz += (int64_t)(x * z);
        m->syy += (int64_t)(y * y); m->syz += (int64_t)(y * z); m->szz += (int64_t)(z * z);
    }
    m->n += k;
}

lrv_status_t k_plane_inliers_s16(const k_plane_inliers_params_t *p, const int16_t *xyz_mm, int32_t n_points,
                                 k_moments3_t *acc)
{
    k_moments3_t m;
    int16_t nq[3];
    uint16_t idx[INLIER_BLOCK];
    int32_t d_mm, dq, nx, ny, nz, start;
    uint32_t thr;
    lrv_status_t st;
    if (!p || !acc || (n_points > 0 && !xyz_mm))
        return LRV_ERR_ARG;
    if (n_points < 0)
        return LRV_ERR_SIZE;
    if (p->thresh_mm < 0 || p->thresh_mm > K_PLANE_D_MM_MAX)
        return LRV_ERR_RANGE;
    st = k_plane_to_fixed(&p->plane, nq, &d_mm);
    if (st != LRV_OK)
        return st;
    nx = nq[0]; ny = nq[1]; nz = nq[2];
    dq = d_mm * 16384;                      /* |dq| <= 2^30 */
    thr = (uint32_t)p->thresh_mm * 16384u;  /* <= 2^30 */
    m = *acc;
    for (start = 0; start < n_points; start += INLIER_BLOCK) {
        const int16_t *b = xyz_mm + 3 * (size_t)start;
        int nb = n_points - start < INLIER_BLOCK ? (int)(n_points - start) : INLIER_BLOCK;
        int q, k = 0;
        /* branch-free selection: |dist| <= thr  <=>  dist + thr in [0, 2 thr],
         * tested in uint32_t (dist in Q14 mm, |dist| < 2.01e9: a dist below
         * -thr wraps above 2 thr, one above thr stays below 2^32) */
        for (q = 0; q < nb; q++) {
            int32_t dist = nx * b[3 * q] + ny * b[3 * q + 1] + nz * b[3 * q + 2] + dq;
            idx[k] = (uint16_t)q;
            k += (uint32_t)dist + thr <= 2u * thr;
        }
        add_moments(&m, b, idx, k);
    }
    *acc = m;
    return LRV_OK;
}
