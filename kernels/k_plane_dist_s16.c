/* k_plane_dist_s16.c - signed distance to the nearest plane; see
 * k_plane_dist_s16.h. */
#include "k_plane_dist_s16.h"

#include <stddef.h>
#include <string.h>

#include "lrv_fixed.h"

static int args_ok(const k_plane_t *planes, int n_planes, const int16_t *xyz_mm, int n_points,
                   const int16_t *dist_mm, const uint8_t *plane_idx)
{
    if (!planes || n_planes < 1 || n_planes > K_PLANE_DIST_MAX_PLANES || n_points < 0)
        return 0;
    return n_points == 0 || (xyz_mm && dist_mm && plane_idx);
}

#define DIST_CHUNK 256

lrv_status_t k_plane_dist_s16(const k_plane_t *planes, int n_planes, const int16_t *xyz_mm,
                              int n_points, int16_t *dist_mm, uint8_t *plane_idx)
{
    int32_t n[K_PLANE_DIST_MAX_PLANES][3], dq[K_PLANE_DIST_MAX_PLANES];
    int32_t bx[DIST_CHUNK], by[DIST_CHUNK], bz[DIST_CHUNK], be[DIST_CHUNK];
    uint32_t bm[DIST_CHUNK];
    int16_t bd[DIST_CHUNK];
    uint8_t bi[DIST_CHUNK];
    int i, p, start;
    if (!args_ok(planes, n_planes, xyz_mm, n_points, dist_mm, plane_idx))
        return LRV_ERR_ARG;
    for (i = 0; i < n_planes; i++) {
        int16_t nq[3];
        int32_t d_mm;
        lrv_status_t st = k_plane_to_fixed(&planes[i], nq, &d_mm);
        if (st != LRV_OK)
            return st;
        n[i][0] = nq[0]; n[i][1] = nq[1]; n[i][2] = nq[2];
        dq[i] = d_mm * 16384;                     /* |.| <= 2^30 */
    }
    /* chunks of points, planes outer and points inner, branch-free and of a
     * fixed trip count (the tail of the last chunk computes zeros): the
     * compiler vectorises the loops over p */
    for (start = 0; start < n_points; start += DIST_CHUNK) {
        const int16_t *q = xyz_mm + 3 * (size_t)start;
        int nb = n_points - start < DIST_CHUNK ? n_points - start : DIST_CHUNK;
        for (p = 0; p < nb; p++) {
            bx[p] = q[3 * p];
            by[p] = q[3 * p + 1];
            bz[p] = q[3 * p + 2];
        }
        for (; p < DIST_CHUNK; p++)
            bx[p] = by[p] = bz[p] = 0;
        for (p = 0; p < DIST_CHUNK; p++) {
            int32_t e = n[0][0] * bx[p] + n[0][1] * by[p] + n[0][2] * bz[p] + dq[0];
            be[p] = e;
            bm[p] = e < 0 ? (uint32_t)0 - (uint32_t)e : (uint32_t)e;
            bi[p] = 0;
        }
        for (i = 1; i < n_planes; i++) {
            int32_t nx = n[i][0], ny = n[i][1], nz = n[i][2], d = dq[i];
            for (p = 0; p < DIST_CHUNK; p++) {
                int32_t e = nx * bx[p] + ny * by[p] + nz * bz[p] + d;
                uint32_t mag = e < 0 ? (uint32_t)0 - (uint32_t)e : (uint32_t)e;
                int take = mag < bm[p];           /* strict: ties keep the lower index */
                be[p] = take ? e : be[p];
                bm[p] = take ? mag : bm[p];
                bi[p] = take ? (uint8_t)i : bi[p];
            }
        }
        for (p = 0; p < DIST_CHUNK; p++)
            bd[p] = lrv_sat_s32_to_s16(k_plane_round_q14(be[p]));
        memcpy(dist_mm + start, bd, (size_t)nb * sizeof bd[0]);
        memcpy(plane_idx + start, bi, (size_t)nb);
    }
    return LRV_OK;
}

lrv_status_t k_plane_dist_s16_ref(const k_plane_t *planes, int n_planes, const int16_t *xyz_mm,
                                  int n_points, int16_t *dist_mm, uint8_t *plane_idx)
{
    int i, p;
    if (!args_ok(planes, n_planes, xyz_mm, n_points, dist_mm, plane_idx))
        return LRV_ERR_ARG;
    for (i = 0; i < n_planes; i++) {       /* same domain as the kernel */
        int16_t nq[3];
        int32_t d_mm;
        lrv_status_t st = k_plane_to_fixed(&planes[i], nq, &d_mm);
        if (st != LRV_OK)
            return st;
    }
    for (p = 0; p < n_points; p++) {
        double best_e = 0.0, best_mag = 0.0, r;
        int best = 0;
        for (i = 0; i < n_planes; i++) {
            const k_plane_t *pl = &planes[i];
            double e = (double)pl->n[0] * xyz_mm[3 * p] + (double)pl->n[1] * xyz_mm[3 * p + 1] +
                       (double)pl->n[2] * xyz_mm[3 * p + 2] + (double)pl->d * 1000.0;
            double mag = e < 0.0 ? -e : e;
            if (i == 0 || mag < best_mag) {
                best_mag = mag;
                best_e = e;
                best = i;
            }
        }
        r = best_e > 40000.0 ? 40000.0 : best_e < -40000.0 ? -40000.0 : best_e;
        dist_mm[p] = lrv_sat_s32_to_s16(k_plane_round_d(r));
        plane_idx[p] = (uint8_t)best;
    }
    return LRV_OK;
}
