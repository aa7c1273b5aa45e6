/* k_plane_refit.c - inlier moments, symmetric 3x3 eigen-decomposition and
 * the PCA plane refit; see k_plane_refit.h. */
#include "k_plane_refit.h"

#include <math.h>
#include <stddef.h>

#define INLIER_BLOCK 512

lrv_status_t k_plane_inliers_s16(const k_plane_t *pl, int32_t thresh_mm, const int16_t *xyz_mm,
                                 int n_points, k_moments3_t *acc)
{
    k_moments3_t m;
    int16_t nq[3];
    uint16_t idx[INLIER_BLOCK];
    int32_t d_mm, dq, nx, ny, nz;
    uint32_t thr;
    lrv_status_t st;
    int start;
    if (!pl || !acc || n_points < 0 || (n_points > 0 && !xyz_mm) || thresh_mm < 0 ||
        thresh_mm > K_PLANE_D_MM_MAX)
        return LRV_ERR_ARG;
    st = k_plane_to_fixed(pl, nq, &d_mm);
    if (st != LRV_OK)
        return st;
    nx = nq[0]; ny = nq[1]; nz = nq[2];
    dq = d_mm * 16384;                      /* |dq| <= 2^30 */
    thr = (uint32_t)thresh_mm * 16384u;     /* <= 2^30 */
    m = *acc;
    for (start = 0; start < n_points; start += INLIER_BLOCK) {
        const int16_t *b = xyz_mm + 3 * (size_t)start;
        int nb = n_points - start < INLIER_BLOCK ? n_points - start : INLIER_BLOCK, p, k = 0;
        /* branch-free selection: |dist| <= thr  <=>  dist + thr in [0, 2 thr],
         * tested in uint32_t (dist in Q14 mm, |dist| < 2.01e9: a dist below
         * -thr wraps above 2 thr, one above thr stays below 2^32) */
        for (p = 0; p < nb; p++) {
            int32_t dist = nx * b[3 * p] + ny * b[3 * p + 1] + nz * b[3 * p + 2] + dq;
            idx[k] = (uint16_t)p;
            k += (uint32_t)dist + thr <= 2u * thr;
        }
        for (p = 0; p < k; p++) {
            int32_t x = b[3 * idx[p]], y = b[3 * idx[p] + 1], z = b[3 * idx[p] + 2];
            m.sx += x; m.sy += y; m.sz += z;
            m.sxx += (int64_t)(x * x); m.sxy += (int64_t)(x * y); m.sxz += (int64_t)(x * z);
            m.syy += (int64_t)(y * y); m.syz += (int64_t)(y * z); m.szz += (int64_t)(z * z);
        }
        m.n += k;
    }
    *acc = m;
    return LRV_OK;
}

/* One Jacobi rotation zeroing m[p][q] (p < q, r the third index); v gets the
 * same rotation on its columns.  Numerical Recipes' update with tau =
 * s / (1 + c), which keeps the rotation accurate for small angles. */
static void jacobi_rotate(double m[3][3], double v[3][3], int p, int q, int r)
{
    double apq = m[p][q], h = m[q][q] - m[p][p], g = 100.0 * fabs(apq);
    double t, c, s, tau, mrp, mrq;
    int i;
    if (fabs(h) + g == fabs(h)) {
        t = apq / h;                                   /* theta^2 would overflow */
    } else {
        double theta = 0.5 * h / apq;
        t = 1.0 / (fabs(theta) + sqrt(theta * theta + 1.0));
        if (theta < 0.0)
            t = -t;
    }
    c = 1.0 / sqrt(t * t + 1.0);
    s = t * c;
    tau = s / (1.0 + c);
    m[p][p] -= t * apq;
    m[q][q] += t * apq;
    m[p][q] = m[q][p] = 0.0;
    mrp = m[r][p];
    mrq = m[r][q];
    m[r][p] = m[p][r] = mrp - s * (mrq + mrp * tau);
    m[r][q] = m[q][r] = mrq + s * (mrp - mrq * tau);
    for (i = 0; i < 3; i++) {
        double vp = v[i][p], vq = v[i][q];
        v[i][p] = vp - s * (vq + vp * tau);
        v[i][q] = vq + s * (vp - vq * tau);
    }
}

lrv_status_t k_sym3_eigen(const double a[9], double evals[3], double evecs[9])
{
    static const int pq[3][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 2, 0 } };  /* p, q, r */
    double m[3][3], v[3][3], w[3];
    int idx[3], i, j, sweep, converged = 0;
    if (!a || !evals || !evecs)
        return LRV_ERR_ARG;
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++) {
            double x = a[3 * i + j];
            if (!(fabs(x) <= 1e150))                   /* NaN and inf too */
                return LRV_ERR_ARG;
            m[i][j] = m[j][i] = x;
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            v[i][j] = i == j ? 1.0 : 0.0;

    for (sweep = 0; sweep < K_SYM3_MAX_SWEEPS; sweep++) {
        int e;
        if (m[0][1] == 0.0 && m[0][2] == 0.0 && m[1][2] == 0.0) {
            converged = 1;
            break;
        }
        for (e = 0; e < 3; e++) {
            int p = pq[e][0], q = pq[e][1], r = pq[e][2];
            double g = 100.0 * fabs(m[p][q]);
            if (m[p][q] == 0.0)
                continue;
            /* negligible beside both diagonal entries: below their last bit */
            if (fabs(m[p][p]) + g == fabs(m[p][p]) && fabs(m[q][q]) + g == fabs(m[q][q])) {
                m[p][q] = m[q][p] = 0.0;
                continue;
            }
            jacobi_rotate(m, v, p, q, r);
        }
    }
    if (!converged && m[0][1] == 0.0 && m[0][2] == 0.0 && m[1][2] == 0.0)
        converged = 1;
    if (!converged)
        return LRV_ERR_RANGE;

    /* ascending order; stable insertion sort on three, ties keep Jacobi order */
    for (i = 0; i < 3; i++) {
        w[i] = m[i][i];
        idx[i] = i;
    }
    for (i = 1; i < 3; i++)
        for (j = i; j > 0 && w[idx[j]] < w[idx[j - 1]]; j--) {
            int tmp = idx[j];
            idx[j] = idx[j - 1];
            idx[j - 1] = tmp;
        }
    for (j = 0; j < 3; j++) {
        evals[j] = w[idx[j]];
        for (i = 0; i < 3; i++)
            evecs[3 * i + j] = v[i][idx[j]];
    }
    /* right-handed: det = c0 . (c1 x c2); flip the last column if negative */
    {
        double det = evecs[0] * (evecs[4] * evecs[8] - evecs[7] * evecs[5]) -
                     evecs[3] * (evecs[1] * evecs[8] - evecs[7] * evecs[2]) +
                     evecs[6] * (evecs[1] * evecs[5] - evecs[4] * evecs[2]);
        if (det < 0.0)
            for (i = 0; i < 3; i++)
                evecs[3 * i + 2] = -evecs[3 * i + 2];
    }
    return LRV_OK;
}

lrv_status_t k_plane_refit(const k_moments3_t *acc, k_plane_t *out, double evals[3])
{
    double dn, mx, my, mz, c[9], ev[3], vec[9], nx, ny, nz, d;
    lrv_status_t st;
    int i;
    if (!acc || !out)
        return LRV_ERR_ARG;
    if (acc->n < 3)
        return LRV_ERR_RANGE;
    dn = (double)acc->n;
    mx = (double)acc->sx / dn;
    my = (double)acc->sy / dn;
    mz = (double)acc->sz / dn;
    /* central second moments in mm^2: (S2 - s s^T / n) / n */
    c[0] = ((double)acc->sxx - (double)acc->sx * mx) / dn;
    c[1] = ((double)acc->sxy - (double)acc->sx * my) / dn;
    c[2] = ((double)acc->sxz - (double)acc->sx * mz) / dn;
    c[4] = ((double)acc->syy - (double)acc->sy * my) / dn;
    c[5] = ((double)acc->syz - (double)acc->sy * mz) / dn;
    c[8] = ((double)acc->szz - (double)acc->sz * mz) / dn;
    c[3] = c[1];
    c[6] = c[2];
    c[7] = c[5];
    st = k_sym3_eigen(c, ev, vec);
    if (st != LRV_OK)
        return st == LRV_ERR_ARG ? LRV_ERR_RANGE : st;
    if (evals)
        for (i = 0; i < 3; i++)
            evals[i] = ev[i];
    if (!(ev[1] >= K_PLANE_REFIT_MIN_EVAL1_MM2))
        return LRV_ERR_RANGE;
    nx = vec[0];
    ny = vec[3];
    nz = vec[6];
    if (nz < 0.0 || (nz == 0.0 && (nx < 0.0 || (nx == 0.0 && ny < 0.0)))) {
        nx = -nx;
        ny = -ny;
        nz = -nz;
    }
    d = -(nx * mx + ny * my + nz * mz) / 1000.0;
    out->n[0] = (float)nx;
    out->n[1] = (float)ny;
    out->n[2] = (float)nz;
    out->d = (float)d;
    return LRV_OK;
}
