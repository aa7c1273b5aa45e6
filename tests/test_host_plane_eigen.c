/* test_host_plane_eigen.c - k_sym3_eigen and k_plane_refit against Eigen's
 * SelfAdjointEigenSolver (platform/eigen/lrv_eigen_ref.cpp), host only.
 *
 * Bounds (eps = 2^-52, |A| = the largest |eigenvalue|):
 *   eigenvalues      |l_lrv - l_eigen| <= 16 eps |A|, and each of lrv's within
 *                    6 eps |A| of the Rayleigh quotient v^T A v of its own
 *                    vector in long double (a second-order estimate of the
 *                    true eigenvalue; Eigen's own are printed beside)
 *   eigenvectors     for an eigenvalue whose gap g to the others is at least
 *                    1e-6 |A|: |sin(angle)| <= 16 eps |A| / g (both solvers
 *                    are backward stable, so each vector is within about
 *                    eps |A| / g of the truth); below that gap the pair's
 *                    subspace: the third vector agrees to the same bound
 *                    with its own (large) gap, and the residual
 *                    |A v - l v| <= 8 eps |A| holds for every column
 *   plane normals    the angle between k_plane_refit's normal (float) and
 *                    the eigenvector of Eigen's smallest eigenvalue of the
 *                    same covariance is below 2e-7 rad (float rounding of
 *                    the output), d within 1e-6 m + 2e-7 |mean|.
 * Each test prints the worst figure it saw.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include "eigen/lrv_eigen_ref.h"
#include "k_plane.h"
#include "k_plane_refit.h"
#include "lrv_fixed.h"

#define EPS DBL_EPSILON

static uint32_t g_rng;
static uint32_t rng_u32(void)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 17;
    g_rng ^= g_rng << 5;
    return g_rng;
}
static double urand(void) { return (double)(rng_u32() >> 8) * (1.0 / 16777216.0); }
static double urange(double lo, double hi) { return lo + (hi - lo) * urand(); }
static double grand(void)
{
    double s = 0.0;
    int i;
    for (i = 0; i < 12; i++)
        s += urand();
    return s - 6.0;
}

/* a random rotation from a random unit quaternion */
static void rand_rot(double r[9])
{
    double q[4], n = 0.0;
    int i;
    do {
        n = 0.0;
        for (i = 0; i < 4; i++) {
            q[i] = urange(-1.0, 1.0);
            n += q[i] * q[i];
        }
    } while (n < 1e-3 || n > 1.0);
    n = sqrt(n);
    for (i = 0; i < 4; i++)
        q[i] /= n;
    r[0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]); r[1] = 2 * (q[1] * q[2] - q[0] * q[3]);
    r[2] = 2 * (q[1] * q[3] + q[0] * q[2]);     r[3] = 2 * (q[1] * q[2] + q[0] * q[3]);
    r[4] = 1 - 2 * (q[1] * q[1] + q[3] * q[3]); r[5] = 2 * (q[2] * q[3] - q[0] * q[1]);
    r[6] = 2 * (q[1] * q[3] - q[0] * q[2]);     r[7] = 2 * (q[2] * q[3] + q[0] * q[1]);
    r[8] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
}

static void mat_from_eig(double a[9], const double r[9], const double l[3])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += r[3 * i + k] * l[k] * r[3 * j + k];
            a[3 * i + j] = a[3 * j + i] = s;
        }
}

typedef struct {
    double val;          /* worst |dl| / (eps |A|) */
    double vec;          /* worst |sin| * gap / (eps |A|) */
    double res;          /* worst residual / (eps |A|) */
    double ray_k, ray_e; /* worst |l - v^T A v| / (eps |A|), lrv and Eigen, v^T A v in long double */
    int compared, subspace;
} worst_t;

/* |v_c - sgn * w_c| for columns c of two row-major bases: |sin(angle)| to first order */
static double col_dist(const double *v, const double *w, int c)
{
    double dot = 0.0, e2 = 0.0, sg;
    int i;
    for (i = 0; i < 3; i++)
        dot += v[3 * i + c] * w[3 * i + c];
    sg = dot < 0.0 ? -1.0 : 1.0;
    for (i = 0; i < 3; i++)
        e2 += (v[3 * i + c] - sg * w[3 * i + c]) * (v[3 * i + c] - sg * w[3 * i + c]);
    return sqrt(e2);
}

static void compare(const double a[9], worst_t *w, const char *what, int it)
{
    double lk[3], vk[9], le[3], ve[9], scale;
    int c, i, j;
    assert_int_equal(k_sym3_eigen(a, lk, vk), LRV_OK);
    assert_int_equal(lrv_eigen_sym3(a, le, ve), 0);
    scale = fmax(fabs(le[0]), fabs(le[2]));
    if (scale == 0.0)
        scale = DBL_MIN;
    for (c = 0; c < 3; c++) {
        double dl = fabs(lk[c] - le[c]) / (EPS * scale), gap = INFINITY, r2 = 0.0;
        w->val = fmax(w->val, dl);
        {   /* accuracy of each against the long double Rayleigh quotient of its own vector */
            long double rk = 0.0L, re = 0.0L;
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++) {
                    rk += (long double)vk[3 * i + c] * a[3 * i + j] * vk[3 * j + c];
                    re += (long double)ve[3 * i + c] * a[3 * i + j] * ve[3 * j + c];
                }
            w->ray_k = fmax(w->ray_k, (double)fabsl(rk - lk[c]) / (EPS * scale));
            w->ray_e = fmax(w->ray_e, (double)fabsl(re - le[c]) / (EPS * scale));
            if ((double)fabsl(rk - lk[c]) > 6.0 * EPS * scale)
                fail_msg("%s %d: eigenvalue %d is %.2f eps |A| from its Rayleigh quotient", what, it,
                         c, (double)fabsl(rk - lk[c]) / (EPS * scale));
        }
        if (dl > 16.0)
            fail_msg("%s %d: eigenvalue %d: %.17g vs Eigen %.17g (%.1f eps |A|)", what, it, c,
                     lk[c], le[c], dl);
        for (i = 0; i < 3; i++) {
            double s = 0.0;
            for (j = 0; j < 3; j++)
                s += a[3 * i + j] * vk[3 * j + c];
            s -= lk[c] * vk[3 * i + c];
            r2 += s * s;
        }
        w->res = fmax(w->res, sqrt(r2) / (EPS * scale));
        if (sqrt(r2) > 8.0 * EPS * scale)
            fail_msg("%s %d: residual of column %d: %.3g eps |A|", what, it, c, sqrt(r2) / (EPS * scale));
        for (i = 0; i < 3; i++)
            if (i != c)
                gap = fmin(gap, fabs(le[i] - le[c]));
        if (gap >= 1e-6 * scale) {
            double sn = col_dist(vk, ve, c), rel = sn * gap / (EPS * scale);
            w->vec = fmax(w->vec, rel);
            w->compared++;
            if (rel > 16.0)
                fail_msg("%s %d: eigenvector %d off by %.3g (gap %.3g |A|: %.1f eps |A| / gap)", what,
                         it, c, sn, gap / scale, rel);
        } else {
            w->subspace++;
        }
    }
}

static void report(const char *what, const worst_t *w, int n)
{
    print_message("%s: %d matrices; eigenvalues within %.2f eps |A| of Eigen's, residual %.2f eps |A|, "
                  "%d vectors within %.2f eps |A| / gap, %d in a near-repeated pair; "
                  "|l - v'Av| lrv %.2f, Eigen %.2f eps |A|\n",
                  what, n, w->val, w->res, w->compared, w->vec, w->subspace, w->ray_k, w->ray_e);
}

static void test_eigen_random_entries(void **state)
{
    worst_t w = { 0 };
    int it;
    (void)state;
    g_rng = 1u;
    for (it = 0; it < 4000; it++) {
        double a[9], s = (it % 4 == 0) ? 1e-9 : (it % 4 == 1) ? 1e9 : 1.0;
        int i, j;
        for (i = 0; i < 3; i++)
            for (j = i; j < 3; j++)
                a[3 * i + j] = a[3 * j + i] = s * urange(-1.0, 1.0);
        compare(a, &w, "random", it);
    }
    report("random entries", &w, 4000);
}

/* R diag(l) R^T with prescribed spectra: separated, near-degenerate (gaps
 * 1e-3 .. 1e-12), exactly repeated, rank-deficient, indefinite, huge spread */
static void test_eigen_prescribed_spectra(void **state)
{
    static const double spectra[][3] = {
        { 1.0, 2.0, 3.0 }, { -1.0, 0.5, 4.0 }, { 1.0, 1.001, 2.0 }, { 1.0, 1.0 + 1e-6, 2.0 },
        { 1.0, 1.0 + 1e-9, 2.0 }, { 1.0, 1.0 + 1e-12, 2.0 }, { 2.0, 2.0, 5.0 }, { -3.0, 1.0, 1.0 },
        { 0.0, 0.0, 1.0 }, { 0.0, 1.0, 2.0 }, { 1e-8, 1.0, 1e8 }, { 7.0, 7.0, 7.0 },
        { -2.0, -1.0, -1.0 + 1e-10 },
    };
    worst_t w = { 0 };
    int it, n = 0;
    size_t s;
    (void)state;
    g_rng = 2u;
    for (s = 0; s < sizeof spectra / sizeof spectra[0]; s++)
        for (it = 0; it < 300; it++) {
            double r[9], a[9];
            rand_rot(r);
            mat_from_eig(a, r, spectra[s]);
            compare(a, &w, "spectrum", (int)s * 1000 + it);
            n++;
        }
    report("prescribed spectra", &w, n);
}

/* Covariances (mm^2) of noisy planar patches as the refit sees them. */
static void cov_of_patch(double c[9], k_moments3_t *acc, double nx, double ny, double sig_mm,
                         double cx, double len, int n)
{
    int q;
    memset(acc, 0, sizeof *acc);
    for (q = 0; q < n; q++) {
        double x = cx + urange(-len, len), y = urange(-len, len);
        double z = 1000.0 * (nx * x + ny * y) + sig_mm * grand();
        int32_t xi = lrv_round_f64_s32(1000.0 * x), yi = lrv_round_f64_s32(1000.0 * y);
        int32_t zi = lrv_round_f64_s32(z);
        acc->n++;
        acc->sx += xi; acc->sy += yi; acc->sz += zi;
        acc->sxx += (int64_t)xi * xi; acc->sxy += (int64_t)xi * yi; acc->sxz += (int64_t)xi * zi;
        acc->syy += (int64_t)yi * yi; acc->syz += (int64_t)yi * zi; acc->szz += (int64_t)zi * zi;
    }
    {
        double dn = (double)acc->n, mx = acc->sx / dn, my = acc->sy / dn, mz = acc->sz / dn;
        c[0] = (acc->sxx - acc->sx * mx) / dn;
        c[1] = c[3] = (acc->sxy - acc->sx * my) / dn;
        c[2] = c[6] = (acc->sxz - acc->sx * mz) / dn;
        c[4] = (acc->syy - acc->sy * my) / dn;
        c[5] = c[7] = (acc->syz - acc->sy * mz) / dn;
        c[8] = (acc->szz - acc->sz * mz) / dn;
    }
}

static void test_eigen_plane_covariances(void **state)
{
    worst_t w = { 0 };
    double worst_ang = 0.0, worst_d = 0.0;
    int it;
    (void)state;
    g_rng = 3u;
    for (it = 0; it < 2000; it++) {
        k_moments3_t acc;
        k_plane_t pl;
        double c[9], le[3], ve[9], n[3], ang, dot, cx, cy, cz, d_e;
        double slope_x = urange(-0.35, 0.35), slope_y = urange(-0.35, 0.35);
        double sig = (it % 5 == 0) ? 0.0 : urange(1.0, 60.0);
        double len = (it % 7 == 0) ? urange(0.05, 0.3) : urange(1.0, 6.0);
        int npts = 50 + (int)(rng_u32() % 3000);
        cov_of_patch(c, &acc, slope_x, slope_y, sig, urange(2.0, 10.0), len, npts);
        compare(c, &w, "patch", it);
        /* k_plane_refit's normal against Eigen's smallest eigenvector */
        assert_int_equal(k_plane_refit(&acc, &pl, NULL), LRV_OK);
        assert_int_equal(lrv_eigen_sym3(c, le, ve), 0);
        n[0] = ve[0]; n[1] = ve[3]; n[2] = ve[6];
        if (n[2] < 0.0) {
            n[0] = -n[0]; n[1] = -n[1]; n[2] = -n[2];
        }
        dot = n[0] * pl.n[0] + n[1] * pl.n[1] + n[2] * pl.n[2];
        cx = (n[1] * pl.n[2] - n[2] * pl.n[1]);
        cy = (n[2] * pl.n[0] - n[0] * pl.n[2]);
        cz = (n[0] * pl.n[1] - n[1] * pl.n[0]);
        ang = atan2(sqrt(cx * cx + cy * cy + cz * cz), dot);
        worst_ang = fmax(worst_ang, ang);
        if (ang > 2e-7)
            fail_msg("patch %d: refit normal %.3g rad from Eigen's", it, ang);
        {
            double dn = (double)acc.n, mx = acc.sx / dn, my = acc.sy / dn, mz = acc.sz / dn;
            double mean = sqrt(mx * mx + my * my + mz * mz) / 1000.0;
            d_e = -(n[0] * mx + n[1] * my + n[2] * mz) / 1000.0;
            worst_d = fmax(worst_d, fabs(pl.d - d_e));
            if (fabs(pl.d - d_e) > 1e-6 + 2e-7 * mean)
                fail_msg("patch %d: refit d %.9g, Eigen's %.9g", it, pl.d, d_e);
        }
    }
    report("plane covariances", &w, 2000);
    print_message("refit vs Eigen: normals within %.3g rad, d within %.3g m\n", worst_ang, worst_d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eigen_random_entries),
        cmocka_unit_test(test_eigen_prescribed_spectra),
        cmocka_unit_test(test_eigen_plane_covariances),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
