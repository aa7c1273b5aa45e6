/* k_plane_dist_s16.c - signed distance to the nearest plane; see
 * k_plane_dist_s16.h. */
#include "k_plane_dist_s16.h"

#include <stddef.h>
#include <string.h>

#include "lrv_fixed.h"

#define DIST_CHUNK 128         /* points per chunk of the loops */

/* The checks of the kernel and its twin (ARG, SIZE, then RANGE from the
 * planes' fixed-point forms): n[i] and dq[i] = d_mm * 2^14 of each plane. */
static lrv_status_t check_args(const k_plane_dist_params_t *p, const int16_t *xyz_mm, int32_t n_points,
                               const int16_t *dist_mm, const uint8_t *plane_idx,
                               int32_t n[K_PLANE_DIST_MAX_PLANES][3], int32_t dq[K_PLANE_DIST_MAX_PLANES])
{
    int32_t i;
    if (!p || !p->planes || (n_points != 0 && (!xyz_mm || !dist_mm || !plane_idx)))
        return LRV_ERR_ARG;
    if (n_points < 0 || p->n_planes < 1 || p->n_planes > K_PLANE_DIST_MAX_PLANES)
        return LRV_ERR_SIZE;
    for (i = 0; i < p->n_planes; i++) {
        int16_t nq[3];
        int32_t d_mm;
        lrv_status_t st = k_plane_to_fixed(&p->planes[i], nq, &d_mm);
        if (st != LRV_OK)
            return st;
        n[i][0] = nq[0]; n[i][1] = nq[1]; n[i][2] = nq[2];
        dq[i] = d_mm * 16384;                     /* |.| <= 2^30 */
    }
    return LRV_OK;
}

/* One chunk's buffers: coordinates widened to int32, the nearest plane's
 * Q14 distance, its magnitude and its index. */
typedef struct {
    int32_t x[DIST_CHUNK], y[DIST_CHUNK], z[DIST_CHUNK];
    int32_t e[DIST_CHUNK];
    uint32_t mag[DIST_CHUNK];
    int16_t d[DIST_CHUNK];
    uint8_t idx[DIST_CHUNK];
} dist_chunk_t;

/* on the kernel's stack with the planes' fixed-point forms: under 4 KiB */
_Static_assert(sizeof(dist_chunk_t) <= 3072, "k_plane_dist_s16's chunk buffers stay under 3 KiB");

/* The nearest plane of the chunk's nb points (lanes nb.. hold the origin:
 * computed, not stored), planes outer and points inner. */
static void chunk_nearest(dist_chunk_t *b, const int32_t (*n)[3], const int32_t *dq, int32_t n_planes)
{
    int p;
    int32_t i;
    for (p = 0; p < DIST_CHUNK; p++) {
        int32_t e = n[0][0] * b->x[p] + n[0][1] * b->y[p] + n[0][2] * b->z[p] + dq[0];
        b->e[p] = e;
        b->mag[p] = e < 0 ? (uint32_t)0 - (uint32_t)e : (uint32_t)e;
        b->idx[p] = 0;
    }
    for (i = 1; i < n_planes; i++) {
        int32_t nx = n[i][0], ny = n[i][1], nz = n[i][2], d = dq[i];
        for (p = 0; p < DIST_CHUNK; p++) {
            int32_t e = nx * b->x[p] + ny * b->y[p] + nz * b->z[p] + d;
            uint32_t mag = e < 0 ? (uint32_t)0 - (uint32_t)e : (uint32_t)e;
            int take = mag < b->mag[p];          /* strict: ties keep the lower index */
            b->e[p] = take ? e : b->e[p];
            b->mag[p] = take ? mag : b->mag[p];
            b->idx[p] = take ? (uint8_t)i : b->idx[p];
        }
    }
    for (p = 0; p < DIST_CHUNK; p++)     /* |e| < 2.01e9: the bounded domain */
        b->d[p] = lrv_sat_s32_to_s16(lrv_rshift_round_s32_bounded(b->e[p], 14));
}

lrv_status_t k_plane_dist_s16(const k_plane_dist_params_t *p, const int16_t *xyz_mm, int32_t n_points,
                              int16_t *dist_mm, uint8_t *plane_idx)
{
    int32_t n[K_PLANE_DIST_MAX_PLANES][3], dq[K_PLANE_DIST_MAX_PLANES];
    dist_chunk_t b;
    int32_t start;
    lrv_status_t st = check_args(p, xyz_mm, n_points, dist_mm, plane_idx, n, dq);
    if (st != LRV_OK)
        return st;
    for (start = 0; start < n_points; start += DIST_CHUNK) {
        const int16_t *q = xyz_mm + 3 * (size_t)start;
        int nb = n_points - start < DIST_CHUNK ? (int)(n_points - start) : DIST_CHUNK, k;
        for (k = 0; k < nb; k++) {
            b.x[k] = q[3 * k];
            b.y[k] = q[3 * k + 1];
            b.z[k] = q[3 * k + 2];
        }
        for (; k < DIST_CHUNK; k++)
            b.x[k] = b.y[k] = b.z[k] = 0;
        chunk_nearest(&b, (const int32_t (*)[3])n, dq, p->n_planes);
        memcpy(dist_mm + start, b.d, (size_t)nb * sizeof b.d[0]);
        memcpy(plane_idx + start, b.idx, (size_t)nb);
    }
    return LRV_OK;
}

lrv_status_t k_plane_dist_s16_ref(const k_plane_dist_params_t *p, const int16_t *xyz_mm, int32_t n_points,
                                  int16_t *dist_mm, uint8_t *plane_idx)
{
    int32_t n[K_PLANE_DIST_MAX_PLANES][3], dq[K_PLANE_DIST_MAX_PLANES], i, q;
    lrv_status_t st = check_args(p, xyz_mm, n_points, dist_mm, plane_idx, n, dq);   /* same domain */
    if (st != LRV_OK)
        return st;
    for (q = 0; q < n_points; q++) {
        const int16_t *pt = xyz_mm + 3 * (size_t)q;
        double best_e = 0.0, best_mag = 0.0, r;
        int32_t best = 0;
        for (i = 0; i < p->n_planes; i++) {
            const k_plane_t *pl = &p->planes[i];
            double e = (double)pl->n[0] * pt[0] + (double)pl->n[1] * pt[1] + (double)pl->n[2] * pt[2] +
                       (double)pl->d * 1000.0;
            double mag = e < 0.0 ? -e : e;
            if (i == 0 || mag < best_mag) {
                best_mag = mag;
                best_e = e;
                best = i;
            }
        }
        r = best_e > 40000.0 ? 40000.0 : best_e < -40000.0 ? -40000.0 : best_e;
        dist_mm[q] = lrv_sat_s32_to_s16(lrv_round_f64_s32(r));
        plane_idx[q] = (uint8_t)best;
    }
    return LRV_OK;
}
