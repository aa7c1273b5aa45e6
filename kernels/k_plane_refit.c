/* k_plane_refit.c - symmetric 3x3 eigen-decomposition and the PCA plane
 * refit; see k_plane_refit.h. */
#include "k_plane_refit.h"

#include <math.h>
#include <stddef.h>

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

/* Cyclic Jacobi sweeps on m (symmetric), rotations accumulated in v; 1 when
 * every off-diagonal element is zero within K_SYM3_MAX_SWEEPS sweeps. */
static int jacobi_sweeps(double m[3][3], double v[3][3])
{
    static const int pq[3][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 2, 0 } };  /* p, q, r */
    int sweep, e;
    for (sweep = 0; sweep < K_SYM3_MAX_SWEEPS; sweep++) {
        if (m[0][1] == 0.0 && m[0][2] == 0.0 && m[1][2] == 0.0)
            return 1;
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
    return m[0][1] == 0.0 && m[0][2] == 0.0 && m[1][2] == 0.0;
}

/* The diagonal of m ascending into evals, v's columns in the same order into
 * evecs (row-major), the last column flipped if the basis is left-handed. */
static void sort_store(const double m[3][3], const double v[3][3], double evals[3], double evecs[9])
{
    double w[3], det;
    int idx[3], i, j;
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
    det = evecs[0] * (evecs[4] * evecs[8] - evecs[7] * evecs[5]) -
          evecs[3] * (evecs[1] * evecs[8] - evecs[7] * evecs[2]) +
          evecs[6] * (evecs[1] * evecs[5] - evecs[4] * evecs[2]);
    if (det < 0.0)
        for (i = 0; i < 3; i++)
            evecs[3 * i + 2] = -evecs[3 * i + 2];
}

lrv_status_t k_sym3_eigen(const double a[9], double evals[3], double evecs[9])
{
    double m[3][3], v[3][3];
    int i, j;
    if (!a || !evals || !evecs)
        return LRV_ERR_ARG;
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++) {
            double x = a[3 * i + j];
            if (!(fabs(x) <= 1e150))                   /* NaN and inf too */
                return LRV_ERR_RANGE;
            m[i][j] = m[j][i] = x;
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            v[i][j] = i == j ? 1.0 : 0.0;
    if (!jacobi_sweeps(m, v))
        return LRV_ERR_RANGE;
    sort_store((const double (*)[3])m, (const double (*)[3])v, evals, evecs);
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
    st = k_sym3_eigen(c, ev, vec);              /* LRV_ERR_RANGE: not finite, huge or no convergence */
    if (st != LRV_OK)
        return st;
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
