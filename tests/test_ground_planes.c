/* test_ground_planes.c - the ground-plane kernels (Hough vote and peak, 3x3
 * symmetric eigen-decomposition, inlier moments and PCA refit, plane
 * distance) and the multi-plane module, against hand-computed and
 * independently modelled golden values and analytic scenes.
 *
 * Golden Hough values were computed with Python 3 (floats are IEEE doubles,
 * as here) from the spec in k_hough_vote_s16.h, independently of the C code:
 *
 *   def rnd(x): r = int(x); f = x - r; return r + (f >= .5) - (f <= -.5)
 *   def nq(s, i, j):
 *       a = s*(2*i+1-64)/64.0; b = s*(2*j+1-64)/64.0
 *       k = 1.0/math.sqrt(1.0+a*a+b*b)
 *       return [rnd(c*16384.0) for c in (-a*k, -b*k, k)]
 *   def r14(v): q, r = divmod(abs(v), 16384); q += r >= 8192
 *               return q if v >= 0 else -q
 *   vote: for every (i, j), point p: off = r14(-(nq . p)); u = off - omin;
 *         if 0 <= u < omax - omin: cell (i, j, (64 * u) // (omax - omin)) += 1
 *
 * Scenes are made from an xorshift32 stream with + - * / only (Gaussian
 * noise as a sum of 12 uniforms), so the golden bit-pattern scene is the
 * same on every target; the accuracy scenes use tan() for their angles,
 * which only sets the truth they are compared with.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ground_planes.h"
#include "k_hough_peak_u16.h"
#include "k_hough_table.h"
#include "k_hough_vote_s16.h"
#include "k_plane.h"
#include "k_plane_dist_s16.h"
#include "k_plane_inliers_s16.h"
#include "k_plane_refit.h"
#include "lrv_fixed.h"
#include "lrv_heap_guard.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define TAN20 0.36397023f

/* ---- shared fixtures ------------------------------------------------------ */

static k_hough_table_t g_table;
static k_ctx_t g_ctx;                  /* the vote scratch, the best path (made in main) */
static _Alignas(K_HOUGH_VOTE_S16_BUFFER_ALIGN) uint8_t g_scratch[K_HOUGH_VOTE_S16_BUFFER_SIZE];
static k_hough_votes_t g_votes, g_votes2;
static uint32_t g_model[K_HOUGH_CELLS];
static gp_state_t g_gp;
static int16_t g_pts[GP_MAX_POINTS * 3];
static int g_n;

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
/* Irwin-Hall: 12 uniforms - 6, unit variance, within +-6. */
static double grand(void)
{
    double s = 0.0;
    int i;
    for (i = 0; i < 12; i++)
        s += urand();
    return s - 6.0;
}

static int16_t mm(double metres)
{
    double v = metres * 1000.0;
    if (v > 32767.0) v = 32767.0;
    if (v < -32768.0) v = -32768.0;
    return (int16_t)lrv_round_f64_s32(v);
}

static void add_pt(double x, double y, double z)
{
    if (g_n >= GP_MAX_POINTS)
        fail_msg("scene too large");
    g_pts[3 * g_n] = mm(x);
    g_pts[3 * g_n + 1] = mm(y);
    g_pts[3 * g_n + 2] = mm(z);
    g_n++;
}

/* z = a x + b y + c, metres */
typedef struct { double a, b, c; } tplane_t;

static double tz(tplane_t t, double x, double y) { return t.a * x + t.b * y + t.c; }

static k_plane_t tplane(tplane_t t)
{
    k_plane_t p;
    double s = sqrt(1.0 + t.a * t.a + t.b * t.b);
    p.n[0] = (float)(-t.a / s);
    p.n[1] = (float)(-t.b / s);
    p.n[2] = (float)(1.0 / s);
    p.d = (float)(-t.c / s);
    return p;
}

static tplane_t tplane_deg(double pitch_deg, double roll_deg, double c)
{
    tplane_t t;
    t.a = tan(pitch_deg * DEG);
    t.b = tan(roll_deg * DEG);
    t.c = c;
    return t;
}

/* angle between two planes' normals, degrees */
static double angle_deg(const k_plane_t *p, const k_plane_t *q)
{
    double cx = (double)p->n[1] * q->n[2] - (double)p->n[2] * q->n[1];
    double cy = (double)p->n[2] * q->n[0] - (double)p->n[0] * q->n[2];
    double cz = (double)p->n[0] * q->n[1] - (double)p->n[1] * q->n[0];
    double dot = (double)p->n[0] * q->n[0] + (double)p->n[1] * q->n[1] + (double)p->n[2] * q->n[2];
    return atan2(sqrt(cx * cx + cy * cy + cz * cz), dot) / DEG;
}

static int plane_finite(const k_plane_t *p)
{
    return isfinite(p->n[0]) && isfinite(p->n[1]) && isfinite(p->n[2]) && isfinite(p->d);
}

static int init_table(float slope, int32_t lo, int32_t hi)
{
    return k_hough_table_init(&g_table, slope, lo, hi) == LRV_OK;
}

/* The kernels' Q14-to-mm rounding (k_plane.h). */
static int32_t round_q14(int32_t v)
{
    return lrv_rshift_round_s32_bounded(v, 14);
}

static lrv_status_t inliers(const k_plane_t *pl, int32_t thresh_mm, const int16_t *xyz, int n,
                            k_moments3_t *acc)
{
    k_plane_inliers_params_t ip;
    if (!pl)
        return k_plane_inliers_s16(NULL, xyz, n, acc);
    ip.plane = *pl;
    ip.thresh_mm = thresh_mm;
    return k_plane_inliers_s16(&ip, xyz, n, acc);
}

static lrv_status_t plane_dist(const k_plane_t *pl, int n_planes, const int16_t *xyz, int n, int16_t *dist,
                               uint8_t *idx)
{
    const k_plane_dist_params_t dp = { pl, n_planes };
    return k_plane_dist_s16(&dp, xyz, n, dist, idx);
}

static lrv_status_t plane_dist_ref(const k_plane_t *pl, int n_planes, const int16_t *xyz, int n,
                                   int16_t *dist, uint8_t *idx)
{
    const k_plane_dist_params_t dp = { pl, n_planes };
    return k_plane_dist_s16_ref(&dp, xyz, n, dist, idx);
}

/* ---- the rounding the plane kernels use (lrv_fixed.h, k_plane.h) ------------- */

static int64_t model_round14(int64_t v);

static void test_plane_rounding_helpers(void **state)
{
    static const int32_t vs[] = {
        0, 1, -1, 8191, 8192, 8193, -8191, -8192, -8193, 16384, -16384, 24575, 24576, -24576,
        -24577, 2000000000, -2000000000, 2147467264, -2147467264, 1073741824 + 8192,
    };
    static const double ds[][2] = {
        { 0.5, 1 }, { -0.5, -1 }, { 1.5, 2 }, { -1.5, -2 }, { 2.4999999, 2 }, { -2.4999999, -2 },
        { 2.5, 3 }, { 0.49999999999999994, 0 }, { 1073741823.5, 1073741824 }, { -7.0, -7 },
        { 9830.4, 9830 }, { 13107.2, 13107 },
    };
    size_t i;
    int32_t v;
    (void)state;
    for (i = 0; i < sizeof vs / sizeof vs[0]; i++)
        if (round_q14(vs[i]) != model_round14(vs[i]))
            fail_msg("round_q14(%d) = %d, want %lld", vs[i], round_q14(vs[i]),
                     (long long)model_round14(vs[i]));
    g_rng = 17u;
    for (i = 0; i < 100000; i++) {
        v = (int32_t)rng_u32();
        if (v > 2147467264 || v < -2147467264)
            continue;                                     /* outside the documented domain */
        if (round_q14(v) != model_round14(v))
            fail_msg("round_q14(%d) = %d", v, round_q14(v));
    }
    for (i = 0; i < sizeof ds / sizeof ds[0]; i++)
        assert_int_equal(lrv_round_f64_s32(ds[i][0]), (int32_t)ds[i][1]);
    /* the same bits as the plane kernels' former own helpers on their
     * domains: the biased-shift Q14 rounding (|v| <= 2^31 - 2^14) and the
     * truncate-and-compare double rounding (|x| < 2^30) */
    g_rng = 23u;
    for (i = 0; i < 200000; i++) {
        uint32_t r = rng_u32();
        double x;
        v = (int32_t)r;
        if (v <= 2147467264 && v >= -2147467264) {
            uint32_t t = (uint32_t)v + 0x80000000u + 8191u + (uint32_t)(v >= 0);
            assert_int_equal(round_q14(v), (int32_t)(t >> 14) - 131072);
        }
        x = ((double)(int32_t)rng_u32() + urand()) * (i % 2 ? 0.5 : 1.0 / 65536.0);
        if (i % 7 == 0)
            x = (double)(v / 4) + 0.5;                     /* exact ties */
        {
            int32_t rt = (int32_t)x;
            double fr = x - (double)rt;
            rt += fr >= 0.5 ? 1 : fr <= -0.5 ? -1 : 0;
            assert_int_equal(lrv_round_f64_s32(x), rt);
        }
    }
}

/* ---- Hough table ------------------------------------------------------------ */

static void test_hough_table_golden(void **state)
{
    static const struct { int i, j; int16_t n025[3], n20[3]; } g[] = {
        { 0, 0,   { 3808, 3808, 15474 },   { 5236, 5236, 14615 } },
        { 0, 63,  { 3808, -3808, 15474 },  { 5236, -5236, 14615 } },
        { 63, 0,  { -3808, 3808, 15474 },  { -5236, 5236, 14615 } },
        { 63, 63, { -3808, -3808, 15474 }, { -5236, -5236, 14615 } },
        { 31, 31, { 64, 64, 16384 },       { 93, 93, 16383 } },
        { 32, 32, { -64, -64, 16384 },     { -93, -93, 16383 } },
        { 31, 32, { 64, -64, 16384 },      { 93, -93, 16383 } },
        { 10, 50, { 2687, -2312, 15996 },  { 3813, -3281, 15593 } },
        { 40, 7,  { -1066, 3074, 16058 },  { -1519, 4379, 15715 } },
    };
    size_t e;
    int c;
    (void)state;
    assert_true(init_table(0.25f, -2000, 2000));
    for (e = 0; e < sizeof g / sizeof g[0]; e++)
        for (c = 0; c < 3; c++)
            assert_int_equal(g_table.n_q1_14[g[e].i * 64 + g[e].j][c], g[e].n025[c]);
    assert_int_equal(g_table.off_range_mm, 4000);
    assert_int_equal(g_table.off_bin[0], 0);
    assert_int_equal(g_table.off_bin[62], 0);
    assert_int_equal(g_table.off_bin[63], 1);            /* 64 * 63 / 4000 = 1.008 */
    assert_int_equal(g_table.off_bin[2000], 32);
    assert_int_equal(g_table.off_bin[1999], 31);
    assert_int_equal(g_table.off_bin[3999], 63);
    assert_int_equal(g_table.off_bin[4000], 64);         /* no vote */
    assert_int_equal(g_table.off_bin[K_HOUGH_OFF_RANGE_MAX_MM], 64);
    assert_true(init_table(TAN20, -2000, 2000));
    for (e = 0; e < sizeof g / sizeof g[0]; e++)
        for (c = 0; c < 3; c++)
            assert_int_equal(g_table.n_q1_14[g[e].i * 64 + g[e].j][c], g[e].n20[c]);
}

/* Every normal: unit to Q14 rounding, antisymmetric in each slope, and equal
 * to an independent evaluation n = (-tan_a, -tan_b, 1) / |.| in long double. */
static void test_hough_table_all_normals(void **state)
{
    int i, j, c;
    (void)state;
    assert_true(init_table(TAN20, -1500, 2500));
    for (i = 0; i < 64; i++)
        for (j = 0; j < 64; j++) {
            const int16_t *n = g_table.n_q1_14[i * 64 + j];
            const int16_t *mi = g_table.n_q1_14[(63 - i) * 64 + j];
            const int16_t *mj = g_table.n_q1_14[i * 64 + (63 - j)];
            long double a = (long double)TAN20 * (2 * i - 63) / 64.0L;
            long double b = (long double)TAN20 * (2 * j - 63) / 64.0L;
            long double s = sqrtl(1.0L + a * a + b * b);
            long double want[3];
            int64_t norm2 = (int64_t)n[0] * n[0] + (int64_t)n[1] * n[1] + (int64_t)n[2] * n[2];
            want[0] = -a / s * 16384.0L;
            want[1] = -b / s * 16384.0L;
            want[2] = 16384.0L / s;
            for (c = 0; c < 3; c++)
                if (fabsl((long double)n[c] - want[c]) > 0.5L + 1e-9L)
                    fail_msg("bin (%d,%d) comp %d: %d, want %.6Lf", i, j, c, n[c], want[c]);
            /* |n_q1_14| = 16384 within the rounding of three components */
            assert_true(llabs(norm2 - 16384LL * 16384LL) <= 3 * 16384 + 3);
            assert_int_equal(mi[0], -n[0]);
            assert_int_equal(mi[1], n[1]);
            assert_int_equal(mj[1], -n[1]);
            assert_int_equal(mj[0], n[0]);
            assert_true(n[2] > 0);
        }
}

static uint32_t votes_total(const k_hough_votes_t *v);

static void test_hough_table_errors(void **state)
{
    k_hough_peak_t pk;
    k_plane_t cell;
    (void)state;
    assert_int_equal(k_hough_table_init(NULL, 0.3f, -1000, 1000), LRV_ERR_ARG);
    assert_int_equal(k_hough_table_init(&g_table, 0.0f, -1000, 1000), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, -0.1f, -1000, 1000), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, 1.5f, -1000, 1000), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, NAN, -1000, 1000), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, 0.3f, 1000, -1000), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, 0.3f, 0, 63), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, 0.3f, -70000, 0), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, 0.3f, 0, 70000), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, 0.3f, INT32_MAX, INT32_MIN), LRV_ERR_RANGE);
    assert_int_equal(k_hough_table_init(&g_table, 0.3f, 1, INT32_MIN), LRV_ERR_RANGE);
    /* a failed init leaves the table unusable: not built */
    memset(&g_votes, 0, sizeof g_votes);
    g_votes.v[5] = 9;
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, 0, &g_votes), LRV_ERR_STATE);
    assert_int_equal(k_hough_vote_s16_ref(&g_table, g_pts, 0, &g_votes), LRV_ERR_STATE);
    assert_int_equal(k_hough_peak_u16(&g_table, &g_votes, &pk), LRV_ERR_STATE);
    assert_int_equal(k_hough_cell_plane(&g_table, 0, 0, 0, &cell), LRV_ERR_STATE);
    assert_int_equal(k_hough_table_init(&g_table, 0.3f, -8193, 8192), LRV_ERR_RANGE);  /* 16385 */
    assert_true(init_table(0.3f, 0, 64));                     /* the smallest range */
    assert_true(init_table(1.0f, -8192, 8192));               /* the largest */
    assert_true(init_table(1.0f, -65535, -49151));            /* the extreme offsets */
    assert_true(init_table(1.0f, 49151, 65535));
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, 0, &g_votes), LRV_OK);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, NULL, 0, &g_votes), LRV_OK);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, NULL, 1, &g_votes), LRV_ERR_ARG);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, -1, &g_votes), LRV_ERR_SIZE);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, 1, NULL), LRV_ERR_ARG);
    assert_int_equal(k_hough_vote_s16(&g_ctx, NULL, g_pts, 1, &g_votes), LRV_ERR_ARG);
    assert_int_equal(k_hough_vote_s16(NULL, &g_table, g_pts, 1, &g_votes), LRV_ERR_ARG);
    assert_int_equal(k_hough_vote_s16_ref(&g_table, NULL, 1, &g_votes), LRV_ERR_ARG);
    assert_int_equal(k_hough_vote_s16_ref(&g_table, g_pts, -1, &g_votes), LRV_ERR_SIZE);
    assert_int_equal(k_hough_peak_u16(&g_table, NULL, NULL), LRV_ERR_ARG);
    /* the scratch: too small, misaligned, absent; a path outside the enum */
    {
        k_ctx_t c = g_ctx;
        assert_int_equal(k_hough_vote_s16_get_buffer_size(), K_HOUGH_VOTE_S16_BUFFER_SIZE);
        c.size = K_HOUGH_VOTE_S16_BUFFER_SIZE - 1;
        assert_int_equal(k_hough_vote_s16(&c, &g_table, g_pts, 1, &g_votes), LRV_ERR_SIZE);
        c = g_ctx;
        c.buf = g_scratch + 8;
        c.size = K_HOUGH_VOTE_S16_BUFFER_SIZE;
        assert_int_equal(k_hough_vote_s16(&c, &g_table, g_pts, 1, &g_votes), LRV_ERR_ARG);
        c = g_ctx;
        c.buf = NULL;
        assert_int_equal(k_hough_vote_s16(&c, &g_table, g_pts, 1, &g_votes), LRV_ERR_ARG);
        c = g_ctx;
        c.path = LRV_PATH_COUNT;
        assert_int_equal(k_hough_vote_s16(&c, &g_table, g_pts, 1, &g_votes), LRV_ERR_RANGE);
    }
    /* errors leave the votes alone */
    assert_int_equal(g_votes.v[5], 9);
    assert_int_equal(votes_total(&g_votes), 9);
    assert_int_equal(k_hough_cell_plane(&g_table, 64, 0, 0, &cell), LRV_ERR_RANGE);
    assert_int_equal(k_hough_cell_plane(NULL, 0, 0, 0, &cell), LRV_ERR_ARG);
}

/* ---- Hough vote: golden and integer model ------------------------------------ */

static uint32_t votes_total(const k_hough_votes_t *v)
{
    uint32_t s = 0, i;
    for (i = 0; i < K_HOUGH_CELLS; i++)
        s += v->v[i];
    return s;
}

/* the offset bins with votes in row (i, j), ascending */
static int row_bins(const k_hough_votes_t *v, int i, int j, int *bins, int *counts)
{
    int k, n = 0;
    for (k = 0; k < 64; k++)
        if (v->v[(i * 64 + j) * 64 + k]) {
            bins[n] = k;
            counts[n] = v->v[(i * 64 + j) * 64 + k];
            n++;
        }
    return n;
}

/* One point at the origin lies on every plane through it: offset 0.  With
 * the range [-2080, 2016) (64 mm bins) that is u = 2080 -> bin 32 in every
 * row, the centre of the bin.  (1000, 0, 0) by hand: bin (31, 31) of the
 * slope-0.25 table is n_q1_14 = (64, 64, 16384): -64000 / 16384 = -3.906 ->
 * -4 mm -> u = 2076 -> 64 * 2076 / 4096 = 32.4 -> 32; bin (0, 0) is (3808,
 * 3808, 15474): -3808000 / 16384 = -232.4 -> -232 -> u = 1848 -> 28.9 -> 28;
 * bin (63, 63): +232 -> u = 2312 -> 36.1 -> 36.  With [-2000, 2000) the
 * origin's u = 2000 is exactly on the lower edge of bin 32 (64 * 2000 / 4000
 * = 32.0): bin 32, and (1000, 0, 0) in row (0, 0) gives u = 1768 -> 28.3. */
static void test_hough_vote_hand(void **state)
{
    static const int16_t origin[3] = { 0, 0, 0 }, px[3] = { 1000, 0, 0 };
    int bins[64], counts[64], i, j;
    (void)state;
    assert_true(init_table(0.25f, -2080, 2016));
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, origin, 1, &g_votes), LRV_OK);
    assert_int_equal(votes_total(&g_votes), 4096);
    for (i = 0; i < 64; i++)
        for (j = 0; j < 64; j++) {
            assert_int_equal(row_bins(&g_votes, i, j, bins, counts), 1);
            assert_int_equal(bins[0], 32);
            assert_int_equal(counts[0], 1);
        }
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, px, 1, &g_votes), LRV_OK);
    assert_int_equal(votes_total(&g_votes), 4096);
    assert_int_equal(row_bins(&g_votes, 31, 31, bins, counts), 1);
    assert_int_equal(bins[0], 32);
    assert_int_equal(row_bins(&g_votes, 0, 0, bins, counts), 1);
    assert_int_equal(bins[0], 28);
    assert_int_equal(row_bins(&g_votes, 63, 63, bins, counts), 1);
    assert_int_equal(bins[0], 36);
    assert_int_equal(row_bins(&g_votes, 0, 63, bins, counts), 1);
    assert_int_equal(bins[0], 28);
    assert_int_equal(row_bins(&g_votes, 63, 0, bins, counts), 1);
    assert_int_equal(bins[0], 36);
    assert_true(init_table(0.25f, -2000, 2000));
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, origin, 1, &g_votes), LRV_OK);
    assert_int_equal(row_bins(&g_votes, 17, 45, bins, counts), 1);
    assert_int_equal(bins[0], 32);
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, px, 1, &g_votes), LRV_OK);
    assert_int_equal(row_bins(&g_votes, 0, 0, bins, counts), 1);
    assert_int_equal(bins[0], 28);
}

/* Six points including the int16 extremes (most normals put those outside
 * the offset range), against the Python model's totals, cell count, a
 * checksum over all cells and four full rows. */
static void test_hough_vote_golden6(void **state)
{
    static const int16_t pts[6 * 3] = {
        1000, 0, 0,   -3000, 2000, 500,   12000, -5000, -1500,
        32767, 32767, 32767,   -32768, -32768, -32768,   0, 0, 2500,
    };
    uint32_t cs = 0, cells = 0, i;
    int bins[64], counts[64];
    (void)state;
    assert_true(init_table(0.25f, -2000, 2000));
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, pts, 6, &g_votes), LRV_OK);
    for (i = 0; i < K_HOUGH_CELLS; i++)
        if (g_votes.v[i]) {
            cells++;
            cs += (i + 1u) * (uint32_t)g_votes.v[i] * 2654435761u;
        }
    assert_int_equal(votes_total(&g_votes), 10537);
    assert_int_equal(cells, 10340);
    assert_int_equal(cs, 0xb7254ef9u);
    assert_int_equal(row_bins(&g_votes, 31, 31, bins, counts), 3);
    assert_int_equal(bins[0], 24); assert_int_equal(bins[1], 31); assert_int_equal(bins[2], 55);
    assert_int_equal(row_bins(&g_votes, 0, 0, bins, counts), 1);
    assert_int_equal(bins[0], 28); assert_int_equal(counts[0], 3);
    assert_int_equal(row_bins(&g_votes, 63, 63, bins, counts), 2);
    assert_int_equal(bins[0], 20); assert_int_equal(bins[1], 35);
    assert_int_equal(row_bins(&g_votes, 20, 40, bins, counts), 2);
    assert_int_equal(bins[0], 30); assert_int_equal(counts[0], 2);
    assert_int_equal(bins[1], 33); assert_int_equal(counts[1], 1);
}

/* Integer model, written from the header's spec with int64 and division. */
static int64_t model_round14(int64_t v)
{
    int64_t m = v < 0 ? -v : v, q = m / 16384, r = m % 16384;
    if (r >= 8192)
        q++;
    return v < 0 ? -q : q;
}

static void model_vote(const k_hough_table_t *t, const int16_t *p, int n, uint32_t *cells)
{
    int64_t range = (int64_t)t->off_max_mm - t->off_min_mm;
    int c, q;
    for (c = 0; c < K_HOUGH_NORMALS; c++)
        for (q = 0; q < n; q++) {
            int64_t dot = (int64_t)t->n_q1_14[c][0] * p[3 * q] + (int64_t)t->n_q1_14[c][1] * p[3 * q + 1] +
                          (int64_t)t->n_q1_14[c][2] * p[3 * q + 2];
            int64_t u = model_round14(-dot) - t->off_min_mm;
            if (u < 0 || u >= range)
                continue;
            cells[c * 64 + 64 * u / range]++;
        }
}

/* Random points, points at rounding ties and bin edges, several offset
 * ranges: the kernel's tensor equals the model's cell for cell. */
static void test_hough_vote_integer_model(void **state)
{
    static const int32_t ranges[][2] = { { -2000, 2000 }, { -2080, 2016 }, { -65535, -49151 },
                                         { 49151, 65535 }, { -8192, 8192 }, { -1500, 2500 },
                                         { 100, 164 }, { -777, 1234 } };
    size_t r;
    int q;
    (void)state;
    for (r = 0; r < sizeof ranges / sizeof ranges[0]; r++) {
        uint32_t i;
        int n = 1500;
        assert_true(init_table(r == 4 ? 1.0f : TAN20, ranges[r][0], ranges[r][1]));
        g_rng = 0x1234567u + (uint32_t)r;
        for (q = 0; q < n; q++) {
            int16_t *p = &g_pts[3 * q];
            switch (q % 4) {
            case 0:       /* anywhere in the int16 cube */
                p[0] = (int16_t)(rng_u32() >> 16); p[1] = (int16_t)(rng_u32() >> 16);
                p[2] = (int16_t)(rng_u32() >> 16);
                break;
            case 1:       /* a ground-like cloud */
                p[0] = (int16_t)(1000 + rng_u32() % 12000); p[1] = (int16_t)((int)(rng_u32() % 12000) - 6000);
                p[2] = (int16_t)((int)(rng_u32() % 3000) - 1500);
                break;
            case 2:       /* on the z axis */
                p[0] = 0; p[1] = 0; p[2] = (int16_t)((int)(rng_u32() % 4000) - 2000);
                break;
            default:      /* small coordinates: many exact offsets near bin edges */
                p[0] = (int16_t)((int)(rng_u32() % 64) - 32); p[1] = (int16_t)((int)(rng_u32() % 64) - 32);
                p[2] = (int16_t)((int)(rng_u32() % 8000) - 4000);
                break;
            }
        }
        memset(&g_votes, 0, sizeof g_votes);
        memset(g_model, 0, sizeof g_model);
        assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, n, &g_votes), LRV_OK);
        model_vote(&g_table, g_pts, n, g_model);
        for (i = 0; i < K_HOUGH_CELLS; i++)
            if (g_votes.v[i] != g_model[i])
                fail_msg("range %zu cell %u: %u, model %u", r, (unsigned)i, g_votes.v[i],
                         (unsigned)g_model[i]);
    }
}

/* Exact ties of the offset rounding: with normal row (31, 31) of the 0.25
 * table, n_q1_14 = (64, 64, 16384), the point (128, 0, 0) has n . p = 8192,
 * offset -0.5 mm -> -1 (away from zero); (-128, 0, 0) gives +1; the bins
 * of a range [-1, 63) put them in bins 0 and 2 (u = 0, 2: 64 u / 64 = u). */
static void test_hough_vote_ties(void **state)
{
    static const int16_t neg[3] = { 128, 0, 0 }, pos[3] = { -128, 0, 0 }, just[3] = { 127, 0, 0 };
    int bins[64], counts[64];
    (void)state;
    assert_true(init_table(0.25f, -1, 63));
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, neg, 1, &g_votes), LRV_OK);
    assert_int_equal(row_bins(&g_votes, 31, 31, bins, counts), 1);
    assert_int_equal(bins[0], 0);
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, pos, 1, &g_votes), LRV_OK);
    assert_int_equal(row_bins(&g_votes, 31, 31, bins, counts), 1);
    assert_int_equal(bins[0], 2);
    memset(&g_votes, 0, sizeof g_votes);   /* 8128 / 16384 = 0.496 -> 0 */
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, just, 1, &g_votes), LRV_OK);
    assert_int_equal(row_bins(&g_votes, 31, 31, bins, counts), 1);
    assert_int_equal(bins[0], 1);
}

/* Blocks and order: the tensor does not depend on how the points are split
 * between calls or on their order. */
static void test_hough_vote_blocks_and_order(void **state)
{
    static const int cuts[] = { 0, 1, 3, 1023, 1024, 1025, 2047, 2048, 2500, 3000 };
    int16_t rev[3 * 64];
    size_t c;
    int q;
    (void)state;
    assert_true(init_table(TAN20, -2000, 2000));
    g_rng = 99u;
    for (q = 0; q < 3000; q++) {
        g_pts[3 * q] = (int16_t)(500 + rng_u32() % 11000);
        g_pts[3 * q + 1] = (int16_t)((int)(rng_u32() % 10000) - 5000);
        g_pts[3 * q + 2] = (int16_t)((int)(rng_u32() % 1000) - 500);
    }
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, 3000, &g_votes), LRV_OK);
    assert_int_equal(votes_total(&g_votes) > 3000u * 3000u, 1);
    for (c = 0; c < sizeof cuts / sizeof cuts[0]; c++) {
        memset(&g_votes2, 0, sizeof g_votes2);
        assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, cuts[c], &g_votes2), LRV_OK);
        assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts + 3 * cuts[c], 3000 - cuts[c], &g_votes2),
                         LRV_OK);
        assert_memory_equal(g_votes.v, g_votes2.v, sizeof g_votes.v);
    }
    /* the first 64 points reversed, against the same points in order */
    for (q = 0; q < 64; q++)
        memcpy(&rev[3 * q], &g_pts[3 * (63 - q)], 3 * sizeof(int16_t));
    memset(&g_votes, 0, sizeof g_votes);
    memset(&g_votes2, 0, sizeof g_votes2);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, 64, &g_votes), LRV_OK);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, rev, 64, &g_votes2), LRV_OK);
    assert_memory_equal(g_votes.v, g_votes2.v, sizeof g_votes.v);
}

static void test_hough_vote_saturation(void **state)
{
    static int16_t origins[3 * 10];
    uint32_t i;
    (void)state;
    assert_true(init_table(TAN20, -2080, 2016));
    memset(origins, 0, sizeof origins);
    for (i = 0; i < K_HOUGH_CELLS; i++)
        g_votes.v[i] = 65530u;
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, origins, 10, &g_votes), LRV_OK);
    for (i = 0; i < K_HOUGH_CELLS; i++)
        assert_int_equal(g_votes.v[i], (i % 64) == 32 ? 65535u : 65530u);
    assert_int_equal(k_hough_vote_s16_ref(&g_table, origins, 10, &g_votes), LRV_OK);
    for (i = 0; i < K_HOUGH_CELLS; i++)
        assert_int_equal(g_votes.v[i], (i % 64) == 32 ? 65535u : 65530u);
}

/* Kernel against the float reference, one point at a time (one bin per row):
 * bins equal but for points at a bin edge, and then one apart. */
static void test_hough_vote_vs_ref(void **state)
{
    int q, rows = 0, differ = 0, only_one = 0;
    (void)state;
    assert_true(init_table(TAN20, -2000, 2000));
    g_rng = 4242u;
    for (q = 0; q < 60; q++) {
        int16_t p[3];
        int i, j;
        p[0] = (int16_t)(rng_u32() % 16000);
        p[1] = (int16_t)((int)(rng_u32() % 16000) - 8000);
        p[2] = (int16_t)((int)(rng_u32() % 4000) - 2000);
        memset(&g_votes, 0, sizeof g_votes);
        memset(&g_votes2, 0, sizeof g_votes2);
        assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, p, 1, &g_votes), LRV_OK);
        assert_int_equal(k_hough_vote_s16_ref(&g_table, p, 1, &g_votes2), LRV_OK);
        for (i = 0; i < 64; i++)
            for (j = 0; j < 64; j++) {
                int ba[64], ca[64], bb[64], cb[64];
                int na = row_bins(&g_votes, i, j, ba, ca), nb = row_bins(&g_votes2, i, j, bb, cb);
                if (na > 1 || nb > 1)
                    fail_msg("a single point voted twice in row (%d,%d)", i, j);
                if (na != nb) {
                    only_one++;            /* the point at the very edge of the range */
                    continue;
                }
                if (!na)
                    continue;
                rows++;
                if (ba[0] != bb[0]) {
                    differ++;
                    if (abs(ba[0] - bb[0]) != 1)
                        fail_msg("row (%d,%d): bin %d vs ref %d", i, j, ba[0], bb[0]);
                }
            }
    }
    print_message("hough vs ref: %d of %d votes one bin apart, %d in range for one only\n",
                  differ, rows, only_one);
    assert_true(rows > 60 * 1000);
    assert_true(differ * 100 <= rows);         /* under 1% */
    assert_true(only_one * 1000 <= rows);
}

static void test_hough_peak_tiebreak(void **state)
{
    k_hough_peak_t pk;
    k_plane_t cell;
    double a, b, s;
    (void)state;
    assert_true(init_table(TAN20, -2000, 2000));
    memset(&g_votes, 0, sizeof g_votes);
    assert_int_equal(k_hough_peak_u16(&g_table, &g_votes, &pk), LRV_OK);
    assert_int_equal(pk.votes, 0);
    assert_int_equal(pk.i_pitch, 0); assert_int_equal(pk.j_roll, 0); assert_int_equal(pk.k_off, 0);
    g_votes.v[200000] = 7;
    g_votes.v[12345] = 7;
    g_votes.v[262143] = 6;
    assert_int_equal(k_hough_peak_u16(&g_table, &g_votes, &pk), LRV_OK);
    assert_int_equal(pk.votes, 7);
    /* 12345 = (3 * 64 + 0) * 64 + 57 */
    assert_int_equal(pk.i_pitch, 3); assert_int_equal(pk.j_roll, 0); assert_int_equal(pk.k_off, 57);
    g_votes.v[262143] = 8;
    assert_int_equal(k_hough_peak_u16(&g_table, &g_votes, &pk), LRV_OK);
    assert_int_equal(pk.votes, 8);
    assert_int_equal(pk.i_pitch, 63); assert_int_equal(pk.j_roll, 63); assert_int_equal(pk.k_off, 63);
    g_votes.v[0] = 65535;
    g_votes.v[1] = 65535;
    assert_int_equal(k_hough_peak_u16(&g_table, &g_votes, &pk), LRV_OK);
    assert_int_equal(pk.votes, 65535);
    assert_int_equal(pk.k_off, 0);
    /* the peak's plane: bin (3, 0, 57): slopes from the centres, d the bin centre */
    assert_int_equal(k_hough_cell_plane(&g_table, 3, 0, 57, &cell), LRV_OK);
    a = (double)TAN20 * (2 * 3 + 1 - 64) / 64.0;
    b = (double)TAN20 * (1 - 64) / 64.0;
    s = sqrt(1.0 + a * a + b * b);
    assert_true(fabs(cell.n[0] - (-a / s)) < 1e-7);
    assert_true(fabs(cell.n[1] - (-b / s)) < 1e-7);
    assert_true(fabs(cell.n[2] - (1.0 / s)) < 1e-7);
    assert_true(fabs(cell.d - (-2.0 + 57.5 * 4.0 / 64.0)) < 1e-6);   /* 1.59375 m */
    assert_int_equal(k_hough_cell_plane(&g_table, 64, 0, 0, &cell), LRV_ERR_RANGE);
    assert_int_equal(k_hough_cell_plane(&g_table, 0, -1, 0, &cell), LRV_ERR_RANGE);
}

/* A clean plane: the peak is the cell of its slopes and offset. */
static void test_hough_peak_plane(void **state)
{
    k_hough_peak_t pk, pr;
    tplane_t t;
    int q;
    (void)state;
    assert_true(init_table(TAN20, -2000, 2000));
    /* slopes at bin centres 40 and 20 exactly: a_i = s (2i - 63) / 64 */
    t.a = (double)TAN20 * 17.0 / 64.0;
    t.b = (double)TAN20 * -23.0 / 64.0;
    t.c = -0.3;
    g_rng = 7u;
    g_n = 0;
    for (q = 0; q < 1000; q++) {
        double x = urange(1.0, 12.0), y = urange(-5.0, 5.0);
        add_pt(x, y, tz(t, x, y));
    }
    memset(&g_votes, 0, sizeof g_votes);
    memset(&g_votes2, 0, sizeof g_votes2);
    assert_int_equal(k_hough_vote_s16(&g_ctx, &g_table, g_pts, g_n, &g_votes), LRV_OK);
    assert_int_equal(k_hough_vote_s16_ref(&g_table, g_pts, g_n, &g_votes2), LRV_OK);
    assert_int_equal(k_hough_peak_u16(&g_table, &g_votes, &pk), LRV_OK);
    assert_int_equal(k_hough_peak_u16(&g_table, &g_votes2, &pr), LRV_OK);
    assert_int_equal(pk.i_pitch, 40);
    assert_int_equal(pk.j_roll, 20);
    /* d = -c / s = 0.2975 m -> bin (297.5 + 2000) * 64 / 4000 = 36.8 -> 36 */
    assert_int_equal(pk.k_off, 36);
    assert_true(pk.votes >= 990u);
    assert_int_equal(pr.i_pitch, pk.i_pitch);
    assert_int_equal(pr.j_roll, pk.j_roll);
    assert_int_equal(pr.k_off, pk.k_off);
    assert_true(abs((int)pr.votes - (int)pk.votes) <= 10);
}

/* ---- symmetric 3x3 eigen -------------------------------------------------------- */

static void mat_rot(double r[9], double ax, double ay, double az)
{
    /* R = Rz Ry Rx from (cos, sin) pairs given as angles */
    double cx = cos(ax), sx = sin(ax), cy = cos(ay), sy = sin(ay), cz = cos(az), sz = sin(az);
    r[0] = cz * cy; r[1] = cz * sy * sx - sz * cx; r[2] = cz * sy * cx + sz * sx;
    r[3] = sz * cy; r[4] = sz * sy * sx + cz * cx; r[5] = sz * sy * cx - cz * sx;
    r[6] = -sy;     r[7] = cy * sx;                r[8] = cy * cx;
}

/* A = R diag(l) R^T */
static void mat_from_eig(double a[9], const double r[9], const double l[3])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += r[3 * i + k] * l[k] * r[3 * j + k];
            a[3 * i + j] = s;
        }
    a[3] = a[1]; a[6] = a[2]; a[7] = a[5];     /* exactly symmetric */
}

/* residual |A v - l v|, orthonormality, det, order; returns max residual / scale */
static double check_eigen(const double a[9], const double ev[3], const double v[9])
{
    double worst = 0.0, scale = 0.0, det;
    int i, j, c;
    for (i = 0; i < 9; i++)
        scale = fmax(scale, fabs(a[i]));
    if (scale == 0.0)
        scale = 1.0;
    assert_true(ev[0] <= ev[1] && ev[1] <= ev[2]);
    for (c = 0; c < 3; c++)
        for (i = 0; i < 3; i++) {
            double s = 0.0;
            for (j = 0; j < 3; j++)
                s += a[3 * i + j] * v[3 * j + c];
            worst = fmax(worst, fabs(s - ev[c] * v[3 * i + c]) / scale);
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (c = 0; c < 3; c++)
                s += v[3 * c + i] * v[3 * c + j];
            if (fabs(s - (i == j ? 1.0 : 0.0)) > 1e-14)
                fail_msg("columns %d,%d: dot %.3g", i, j, s);
        }
    det = v[0] * (v[4] * v[8] - v[7] * v[5]) - v[3] * (v[1] * v[8] - v[7] * v[2]) +
          v[6] * (v[1] * v[5] - v[4] * v[2]);
    assert_true(fabs(det - 1.0) < 1e-14);
    return worst;
}

static void test_sym3_eigen_diagonal(void **state)
{
    static const double a[9] = { 3, 0, 0, 0, 1, 0, 0, 0, 2 };
    static const double z[9] = { 0 };
    double ev[3], v[9];
    (void)state;
    assert_int_equal(k_sym3_eigen(a, ev, v), LRV_OK);
    assert_true(ev[0] == 1.0 && ev[1] == 2.0 && ev[2] == 3.0);
    /* columns: e1, e2, +-e0 (flipped to make the basis right-handed) */
    assert_true(v[3] == 1.0 && v[0] == 0.0 && v[6] == 0.0);
    assert_true(v[7] == 1.0 && v[1] == 0.0 && v[4] == 0.0);
    assert_true(fabs(v[2]) == 1.0 && v[5] == 0.0 && v[8] == 0.0);
    check_eigen(a, ev, v);
    assert_int_equal(k_sym3_eigen(z, ev, v), LRV_OK);
    assert_true(ev[0] == 0.0 && ev[1] == 0.0 && ev[2] == 0.0);
    assert_true(v[0] == 1.0 && v[4] == 1.0 && v[8] == 1.0);
}

static void test_sym3_eigen_rotations(void **state)
{
    static const double lams[][3] = {
        { 1.0, 2.0, 3.0 }, { -5.0, 0.5, 7.0 }, { 1e-6, 1.0, 1e6 }, { 0.0, 0.0, 1.0 },
        { 400.0, 1.2e6, 3.5e7 },         /* a ground patch: 2 cm noise, metres of spread */
        { -3.0, -2.0, -1.0 }, { 1e-200, 2e-200, 3e-200 }, { 1e140, 2e140, 4e140 },
    };
    static const double angs[][3] = {
        { 0.3, -0.7, 1.9 }, { 1e-9, 2e-9, 0.0 }, { 0.7853981633974483, 0.0, 0.0 },
        { 3.0, 1.0, -2.0 }, { 0.1, 0.05, 0.02 },
    };
    size_t l, g;
    double worst = 0.0, worst_vec = 0.0;
    (void)state;
    for (l = 0; l < sizeof lams / sizeof lams[0]; l++)
        for (g = 0; g < sizeof angs / sizeof angs[0]; g++) {
            double r[9], a[9], ev[3], v[9], scale = fmax(fabs(lams[l][0]), fabs(lams[l][2]));
            int c, i;
            mat_rot(r, angs[g][0], angs[g][1], angs[g][2]);
            mat_from_eig(a, r, lams[l]);
            assert_int_equal(k_sym3_eigen(a, ev, v), LRV_OK);
            worst = fmax(worst, check_eigen(a, ev, v));
            for (c = 0; c < 3; c++) {
                double gap = 1e300, dot = 0.0;
                if (fabs(ev[c] - lams[l][c]) > 1e-14 * scale)
                    fail_msg("lams %zu angs %zu: eval %d %.17g, want %.17g", l, g, c, ev[c],
                             lams[l][c]);
                for (i = 0; i < 3; i++)
                    if (i != c)
                        gap = fmin(gap, fabs(lams[l][i] - lams[l][c]));
                if (gap < 1e-3 * scale)
                    continue;              /* repeated: checked by the subspace test */
                for (i = 0; i < 3; i++)
                    dot += v[3 * i + c] * r[3 * i + c];
                /* sin(angle) = |v - sgn(dot) r| to first order; bound 1e-14 * scale / gap */
                {
                    double e2 = 0.0, sg = dot < 0.0 ? -1.0 : 1.0, sn;
                    for (i = 0; i < 3; i++)
                        e2 += (v[3 * i + c] - sg * r[3 * i + c]) * (v[3 * i + c] - sg * r[3 * i + c]);
                    sn = sqrt(e2);
                    worst_vec = fmax(worst_vec, sn * gap / scale);
                    if (sn > 1e-14 * scale / gap + 1e-15)
                        fail_msg("lams %zu angs %zu: vector %d off by %.3g", l, g, c, sn);
                }
            }
        }
    print_message("sym3 analytic: residual %.3g |A|, vector error %.3g |A|/gap\n", worst, worst_vec);
    assert_true(worst < 1e-14);
}

/* Repeated eigenvalues: the distinct one's vector is exact, the repeated
 * pair spans the orthogonal complement; identity and scalar matrices. */
static void test_sym3_eigen_repeated(void **state)
{
    static const double eye[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    double r[9], a[9], ev[3], v[9];
    double l1[3] = { 2.0, 2.0, 5.0 }, l2[3] = { -1.0, 4.0, 4.0 };
    int i;
    (void)state;
    mat_rot(r, 0.4, -1.1, 2.2);
    mat_from_eig(a, r, l1);
    assert_int_equal(k_sym3_eigen(a, ev, v), LRV_OK);
    check_eigen(a, ev, v);
    assert_true(fabs(ev[0] - 2.0) < 1e-14 && fabs(ev[1] - 2.0) < 1e-14 && fabs(ev[2] - 5.0) < 1e-14);
    for (i = 0; i < 2; i++) {       /* columns 0, 1 orthogonal to the 5-vector r[:,2] */
        double dot = v[i] * r[2] + v[3 + i] * r[5] + v[6 + i] * r[8];
        assert_true(fabs(dot) < 1e-14);
    }
    mat_from_eig(a, r, l2);
    assert_int_equal(k_sym3_eigen(a, ev, v), LRV_OK);
    check_eigen(a, ev, v);
    assert_true(fabs(fabs(v[0] * r[0] + v[3] * r[3] + v[6] * r[6]) - 1.0) < 1e-14);
    assert_int_equal(k_sym3_eigen(eye, ev, v), LRV_OK);
    assert_true(ev[0] == 1.0 && ev[1] == 1.0 && ev[2] == 1.0);
    check_eigen(eye, ev, v);
}

/* Random symmetric matrices: residual and orthonormality; lower triangle
 * ignored; the same input gives the same bits. */
static void test_sym3_eigen_random(void **state)
{
    int it;
    double worst = 0.0;
    (void)state;
    g_rng = 2024u;
    for (it = 0; it < 2000; it++) {
        double a[9], b[9], ev[3], v[9], ev2[3], v2[9];
        int i, j;
        for (i = 0; i < 3; i++)
            for (j = i; j < 3; j++)
                a[3 * i + j] = a[3 * j + i] = urange(-10.0, 10.0) * ((it % 3) ? 1.0 : 1e-3);
        if (it % 7 == 0)
            a[0] = a[4];                     /* near-degenerate diagonals */
        assert_int_equal(k_sym3_eigen(a, ev, v), LRV_OK);
        worst = fmax(worst, check_eigen(a, ev, v));
        memcpy(b, a, sizeof b);
        b[3] = 1e9; b[6] = -7.0; b[7] = NAN;  /* the lower triangle is not read */
        assert_int_equal(k_sym3_eigen(b, ev2, v2), LRV_OK);
        assert_memory_equal(ev, ev2, sizeof ev);
        assert_memory_equal(v, v2, sizeof v);
    }
    print_message("sym3 random: residual %.3g |A|\n", worst);
    assert_true(worst < 1e-14);
}

static void test_sym3_eigen_errors(void **state)
{
    double a[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, ev[3] = { 7, 7, 7 }, v[9];
    (void)state;
    assert_int_equal(k_sym3_eigen(NULL, ev, v), LRV_ERR_ARG);
    assert_int_equal(k_sym3_eigen(a, NULL, v), LRV_ERR_ARG);
    assert_int_equal(k_sym3_eigen(a, ev, NULL), LRV_ERR_ARG);
    a[4] = NAN;
    assert_int_equal(k_sym3_eigen(a, ev, v), LRV_ERR_RANGE);
    a[4] = INFINITY;
    assert_int_equal(k_sym3_eigen(a, ev, v), LRV_ERR_RANGE);
    a[4] = 1.0; a[2] = 1e151;
    assert_int_equal(k_sym3_eigen(a, ev, v), LRV_ERR_RANGE);
    assert_true(ev[0] == 7.0);               /* untouched */
}

/* ---- inlier moments and refit ------------------------------------------------ */

static void test_plane_inliers_exact(void **state)
{
    static const int16_t pts[] = {
        0, 0, 10,   1000, -2000, -10,   5, 5, 11,   -7, 3, -11,   100, 200, 0,
    };
    k_plane_t pl = { { 0.0f, 0.0f, 1.0f }, 0.0f };
    k_moments3_t acc = K_MOMENTS3_INIT;
    (void)state;
    assert_int_equal(inliers(&pl, 10, pts, 5, &acc), LRV_OK);
    assert_int_equal(acc.n, 3);
    assert_int_equal(acc.sx, 1100); assert_int_equal(acc.sy, -1800); assert_int_equal(acc.sz, 0);
    assert_int_equal(acc.sxx, 1000000 + 10000); assert_int_equal(acc.syy, 4000000 + 40000);
    assert_int_equal(acc.szz, 200); assert_int_equal(acc.sxy, -2000000 + 20000);
    assert_int_equal(acc.sxz, -10000); assert_int_equal(acc.syz, 20000);
    /* accumulates; plane z = 0.011 m moves the band: 0..22 mm */
    pl.d = -0.011f;
    assert_int_equal(inliers(&pl, 11, pts, 5, &acc), LRV_OK);
    assert_int_equal(acc.n, 3 + 3);          /* z = 10, 11, 0 */
    /* errors leave acc alone */
    pl.n[2] = NAN;
    assert_int_equal(inliers(&pl, 10, pts, 5, &acc), LRV_ERR_RANGE);
    pl.n[2] = 1.0f; pl.d = 70.0f;
    assert_int_equal(inliers(&pl, 10, pts, 5, &acc), LRV_ERR_RANGE);
    pl.d = 0.0f;
    assert_int_equal(inliers(&pl, -1, pts, 5, &acc), LRV_ERR_RANGE);
    assert_int_equal(inliers(&pl, K_PLANE_D_MM_MAX + 1, pts, 5, &acc), LRV_ERR_RANGE);
    assert_int_equal(inliers(&pl, 10, NULL, 5, &acc), LRV_ERR_ARG);
    assert_int_equal(inliers(NULL, 10, pts, 5, &acc), LRV_ERR_ARG);
    assert_int_equal(inliers(&pl, 10, pts, 5, NULL), LRV_ERR_ARG);
    assert_int_equal(inliers(&pl, 10, pts, -1, &acc), LRV_ERR_SIZE);
    assert_int_equal(inliers(&pl, 10, NULL, 0, &acc), LRV_OK);
    assert_int_equal(acc.n, 6);
}

/* Inlier selection against an int64 model on a tilted plane with points on
 * both sides of the band edges. */
static void test_plane_inliers_model(void **state)
{
    k_plane_t pl = { { 0.6f, 0.0f, 0.8f }, -0.25f };
    k_moments3_t acc = K_MOMENTS3_INIT;
    int64_t n = 0, sx = 0, szz = 0;
    int q;
    (void)state;
    /* Q14 form by hand: 0.6 * 16384 = 9830.4 -> 9830; 0.8 -> 13107.2 -> 13107 */
    {
        int16_t nq[3];
        int32_t dm;
        assert_int_equal(k_plane_to_fixed(&pl, nq, &dm), LRV_OK);
        assert_int_equal(nq[0], 9830); assert_int_equal(nq[1], 0); assert_int_equal(nq[2], 13107);
        assert_int_equal(dm, -250);
    }
    g_rng = 5u;
    for (q = 0; q < 20000; q++) {
        int16_t *p = &g_pts[3 * q];
        int64_t e;
        p[0] = (int16_t)((int)(rng_u32() % 20000) - 10000);
        p[1] = (int16_t)((int)(rng_u32() % 20000) - 10000);
        p[2] = (int16_t)((250 * 16384 - 9830 * p[0]) / 13107 + (int)(rng_u32() % 200) - 100);
        e = 9830LL * p[0] + 13107LL * p[2] - 250LL * 16384;
        if (e >= -50LL * 16384 && e <= 50LL * 16384) {
            n++;
            sx += p[0];
            szz += (int64_t)p[2] * p[2];
        }
    }
    assert_int_equal(inliers(&pl, 50, g_pts, 20000, &acc), LRV_OK);
    assert_int_equal(acc.n, n);
    assert_int_equal(acc.sx, sx);
    assert_int_equal(acc.szz, szz);
    print_message("inliers model: %lld of 20000\n", (long long)n);
    assert_true(n > 8000 && n < 16000);
}

static void test_plane_refit_exact(void **state)
{
    k_moments3_t acc = K_MOMENTS3_INIT;
    k_plane_t pl = { { 0.0f, 0.0f, 1.0f }, 0.0f }, out;
    double ev[3];
    int i, j, q = 0;
    (void)state;
    /* z = (x + 2 y) / 4 + 300 mm on a 400 mm grid: exact integers */
    for (i = -10; i <= 10; i++)
        for (j = -10; j <= 10; j++) {
            g_pts[3 * q] = (int16_t)(400 * i + 6000);
            g_pts[3 * q + 1] = (int16_t)(400 * j);
            g_pts[3 * q + 2] = (int16_t)((400 * i + 6000 + 800 * j) / 4 + 300);
            q++;
        }
    pl.d = 0.0f;
    assert_int_equal(inliers(&pl, 30000, g_pts, q, &acc), LRV_OK);
    assert_int_equal(acc.n, 441);
    assert_int_equal(k_plane_refit(&acc, &out, ev), LRV_OK);
    {
        double s = sqrt(21.0);
        assert_true(fabs(out.n[0] - (-1.0 / s)) < 1e-7);
        assert_true(fabs(out.n[1] - (-2.0 / s)) < 1e-7);
        assert_true(fabs(out.n[2] - (4.0 / s)) < 1e-7);
        assert_true(fabs(out.d - (-0.3 * 4.0 / s)) < 1e-7);
        assert_true(ev[0] < 1e-6);               /* exactly planar */
        assert_true(ev[1] > 1e5);
    }
}

static void test_plane_refit_degenerate(void **state)
{
    k_moments3_t acc = K_MOMENTS3_INIT;
    k_plane_t pl = { { 0.0f, 0.0f, 1.0f }, 0.0f }, out = { { 9, 9, 9 }, 9 };
    double ev[3];
    int q;
    (void)state;
    assert_int_equal(k_plane_refit(NULL, &out, ev), LRV_ERR_ARG);
    assert_int_equal(k_plane_refit(&acc, NULL, ev), LRV_ERR_ARG);
    assert_int_equal(k_plane_refit(&acc, &out, ev), LRV_ERR_RANGE);        /* no points */
    for (q = 0; q < 2; q++) {
        g_pts[3 * q] = (int16_t)(1000 * q); g_pts[3 * q + 1] = 0; g_pts[3 * q + 2] = 0;
    }
    assert_int_equal(inliers(&pl, 100, g_pts, 2, &acc), LRV_OK);
    assert_int_equal(k_plane_refit(&acc, &out, ev), LRV_ERR_RANGE);        /* two */
    /* a line (x = 2y, z = 0) and a single repeated point */
    memset(&acc, 0, sizeof acc);
    for (q = 0; q < 50; q++) {
        g_pts[3 * q] = (int16_t)(40 * q); g_pts[3 * q + 1] = (int16_t)(20 * q); g_pts[3 * q + 2] = 0;
    }
    assert_int_equal(inliers(&pl, 100, g_pts, 50, &acc), LRV_OK);
    assert_int_equal(k_plane_refit(&acc, &out, ev), LRV_ERR_RANGE);
    assert_true(ev[1] < 1.0 && ev[2] > 1e5);
    memset(&acc, 0, sizeof acc);
    for (q = 0; q < 50; q++) {
        g_pts[3 * q] = 1234; g_pts[3 * q + 1] = -55; g_pts[3 * q + 2] = 7;
    }
    assert_int_equal(inliers(&pl, 100, g_pts, 50, &acc), LRV_OK);
    assert_int_equal(k_plane_refit(&acc, &out, NULL), LRV_ERR_RANGE);
    assert_true(out.n[0] == 9.0f && out.d == 9.0f);                         /* untouched */
    /* a vertical plane x = 5 m is a fine refit (the module rejects it): normal +x */
    memset(&acc, 0, sizeof acc);
    for (q = 0; q < 100; q++) {
        g_pts[3 * q] = 5000; g_pts[3 * q + 1] = (int16_t)(100 * (q % 10)); g_pts[3 * q + 2] = (int16_t)(50 * (q / 10));
    }
    pl.n[0] = 1.0f; pl.n[2] = 0.0f; pl.d = -5.0f;
    assert_int_equal(inliers(&pl, 100, g_pts, 100, &acc), LRV_OK);
    assert_int_equal(k_plane_refit(&acc, &out, ev), LRV_OK);
    assert_true(out.n[0] == 1.0f && out.n[1] == 0.0f && out.n[2] == 0.0f);
    assert_true(out.d == -5.0f);
}

/* ---- plane distance -------------------------------------------------------- */

static void test_plane_dist_exact(void **state)
{
    static const int16_t pts[] = {
        0, 0, 0,   0, 0, 123,   0, 0, -32768,   0, 0, 32767,   1000, 0, 0,   0, 0, 600,
        128, 0, 0,  5, 0, 0,
    };
    /* plane 0: z = 0; plane 1: 0.6 x + 0.8 z - 0.25 = 0 (Q14: 9830, 0, 13107, -250 mm) */
    k_plane_t pl[2] = { { { 0.0f, 0.0f, 1.0f }, 0.0f }, { { 0.6f, 0.0f, 0.8f }, -0.25f } };
    int16_t dist[8];
    uint8_t idx[8];
    (void)state;
    assert_int_equal(plane_dist(pl, 1, pts, 8, dist, idx), LRV_OK);
    assert_int_equal(dist[0], 0); assert_int_equal(dist[1], 123);
    assert_int_equal(dist[2], -32768); assert_int_equal(dist[3], 32767);
    assert_int_equal(dist[4], 0); assert_int_equal(dist[5], 600);
    assert_int_equal(idx[3], 0);
    assert_int_equal(plane_dist(pl, 2, pts, 8, dist, idx), LRV_OK);
    /* origin: 0 vs -250: plane 0 */
    assert_int_equal(dist[0], 0); assert_int_equal(idx[0], 0);
    /* (0,0,123): 123 vs (13107*123 - 250*16384)/16384 = -151.6 -> -152: plane 0 */
    assert_int_equal(dist[1], 123); assert_int_equal(idx[1], 0);
    /* (1000,0,0): 0 vs (9830000 - 4096000)/16384 = 349.98 -> 350: plane 0 */
    assert_int_equal(idx[4], 0);
    /* (0,0,600): 600 vs (7864200 - 4096000) / 16384 = 229.99 -> 230: plane 1 */
    assert_int_equal(dist[5], 230); assert_int_equal(idx[5], 1);
    /* (0,0,32767): 32767 vs (429477069 - 4096000) / 16384 = 25963.2 -> 25963 */
    assert_int_equal(dist[3], 25963); assert_int_equal(idx[3], 1);
    /* (0,0,-32768): -32768 vs -433586176 / 16384 = -26464 exactly: plane 1 */
    assert_int_equal(dist[2], -26464); assert_int_equal(idx[2], 1);
    /* equal |distance| to two planes: the lower index */
    pl[1] = pl[0];
    assert_int_equal(plane_dist(pl, 2, pts, 8, dist, idx), LRV_OK);
    assert_int_equal(idx[1], 0);
    assert_int_equal(idx[5], 0);
    /* rounding ties: n = (0.5, 0, 0.8660254) is (8192, 0, 14189) in Q14; x = +-1
     * gives +-8192 / 16384 = +-0.5 -> +-1 (away from zero), x = +-3 gives
     * +-1.5 -> +-2; with d = 0.5 mm -> 1 mm (0.5 rounds away), x = -1 gives
     * -8192 + 16384 = 8192 -> 1 and x = -3 gives -8192 -> -1 */
    {
        static const int16_t half[] = { 1, 0, 0, -1, 0, 0, 3, 0, 0, -3, 0, 0 };
        k_plane_t h = { { 0.5f, 0.0f, 0.8660254f }, 0.0f };
        assert_int_equal(plane_dist(&h, 1, half, 4, dist, idx), LRV_OK);
        assert_int_equal(dist[0], 1); assert_int_equal(dist[1], -1);
        assert_int_equal(dist[2], 2); assert_int_equal(dist[3], -2);
        h.d = 0.0005f;
        assert_int_equal(plane_dist(&h, 1, half, 4, dist, idx), LRV_OK);
        assert_int_equal(dist[0], 2); assert_int_equal(dist[1], 1);
        assert_int_equal(dist[2], 3); assert_int_equal(dist[3], -1);
    }
}

/* Random points and planes against an int64 model, and against the float
 * reference within the documented bound. */
static void test_plane_dist_model_and_ref(void **state)
{
    static int16_t dist[4000], dref[4000];
    static uint8_t idx[4000], iref[4000];
    k_plane_t pl[3];
    int q, i, worst = 0, idx_diff = 0;
    (void)state;
    g_rng = 31u;
    pl[0] = tplane((tplane_t){ 0.05, -0.02, 0.1 });
    pl[1] = tplane((tplane_t){ 0.2, 0.0, -1.2 });
    pl[2] = tplane((tplane_t){ -0.1, 0.15, 0.4 });
    for (q = 0; q < 4000; q++) {
        g_pts[3 * q] = (int16_t)(rng_u32() % 15000);
        g_pts[3 * q + 1] = (int16_t)((int)(rng_u32() % 15000) - 7500);
        g_pts[3 * q + 2] = (int16_t)((int)(rng_u32() % 6000) - 3000);
    }
    assert_int_equal(plane_dist(pl, 3, g_pts, 4000, dist, idx), LRV_OK);
    assert_int_equal(plane_dist_ref(pl, 3, g_pts, 4000, dref, iref), LRV_OK);
    for (q = 0; q < 4000; q++) {
        int64_t best = 0, bmag = -1;
        int bi = 0;
        for (i = 0; i < 3; i++) {
            int16_t nq[3] = { 0, 0, 0 };
            int32_t dm = 0;
            int64_t e;
            assert_int_equal(k_plane_to_fixed(&pl[i], nq, &dm), LRV_OK);
            e = (int64_t)nq[0] * g_pts[3 * q] + (int64_t)nq[1] * g_pts[3 * q + 1] +
                (int64_t)nq[2] * g_pts[3 * q + 2] + (int64_t)dm * 16384;
            if (bmag < 0 || (e < 0 ? -e : e) < bmag) {
                bmag = e < 0 ? -e : e;
                best = e;
                bi = i;
            }
        }
        best = model_round14(best);
        if (best > 32767) best = 32767;
        if (best < -32768) best = -32768;
        if (dist[q] != best || idx[q] != bi)
            fail_msg("point %d: %d/%d, model %lld/%d", q, dist[q], idx[q], (long long)best, bi);
        if (idx[q] != iref[q])
            idx_diff++;
        else
            worst = abs(dist[q] - dref[q]) > worst ? abs(dist[q] - dref[q]) : worst;
    }
    print_message("plane dist vs ref: max %d mm, %d of 4000 nearest planes differ\n", worst,
                  idx_diff);
    assert_true(worst <= 2);
    assert_true(idx_diff <= 4);
}

static void test_plane_dist_errors(void **state)
{
    k_plane_t pl[9];
    int16_t d[1];
    uint8_t ix[1];
    static const int16_t p[3] = { 0, 0, 0 };
    int i;
    (void)state;
    for (i = 0; i < 9; i++)
        pl[i] = (k_plane_t){ { 0.0f, 0.0f, 1.0f }, 0.0f };
    assert_int_equal(plane_dist(pl, 0, p, 1, d, ix), LRV_ERR_SIZE);
    assert_int_equal(plane_dist(pl, 9, p, 1, d, ix), LRV_ERR_SIZE);
    assert_int_equal(plane_dist(pl, 8, p, 1, d, ix), LRV_OK);
    assert_int_equal(plane_dist(NULL, 1, p, 1, d, ix), LRV_ERR_ARG);
    assert_int_equal(plane_dist(pl, 1, p, 1, NULL, ix), LRV_ERR_ARG);
    assert_int_equal(plane_dist(pl, 1, p, -1, d, ix), LRV_ERR_SIZE);
    assert_int_equal(plane_dist_ref(pl, 9, p, 1, d, ix), LRV_ERR_SIZE);
    assert_int_equal(k_plane_dist_s16(NULL, p, 1, d, ix), LRV_ERR_ARG);
    assert_int_equal(k_plane_dist_s16_ref(NULL, p, 1, d, ix), LRV_ERR_ARG);
    assert_int_equal(plane_dist(pl, 1, NULL, 0, NULL, NULL), LRV_OK);
    d[0] = 77;
    pl[1].n[2] = 2.0f;                                  /* not unit */
    assert_int_equal(plane_dist(pl, 2, p, 1, d, ix), LRV_ERR_RANGE);
    pl[1].n[2] = 1.0f; pl[1].n[0] = 0.2f;               /* |n| = 1.02 > 1.001 */
    assert_int_equal(plane_dist(pl, 2, p, 1, d, ix), LRV_ERR_RANGE);
    pl[1].n[0] = 0.0f; pl[1].d = -65.6f;
    assert_int_equal(plane_dist(pl, 2, p, 1, d, ix), LRV_ERR_RANGE);
    pl[1].d = INFINITY;
    assert_int_equal(plane_dist_ref(pl, 2, p, 1, d, ix), LRV_ERR_RANGE);
    assert_int_equal(d[0], 77);
    pl[1].d = -65.5f;                                   /* the largest offset */
    assert_int_equal(plane_dist(pl, 2, p, 1, d, ix), LRV_OK);
}

/* ---- the multi-plane module: scenes --------------------------------------- */

/* plane points (noise sigma_m vertical) in x [1, 12] m, y [-5, 5] m, with a
 * share of outliers uniform in the 2 m slab above the plane */
static void scene_plane(tplane_t t, int n, double sigma, double outlier_share)
{
    int q;
    for (q = 0; q < n; q++) {
        double x = urange(1.0, 12.0), y = urange(-5.0, 5.0), z = tz(t, x, y);
        if (urand() < outlier_share)
            add_pt(x, y, z + urange(0.0, 2.0));
        else
            add_pt(x, y, z + sigma * grand());
    }
}

static void fit_default(gp_result_t *res, lrv_status_t want)
{
    gp_cfg_t cfg = GP_CFG_DEFAULT;
    lrv_status_t st;
    int i;
    assert_int_equal(gp_init(&g_gp, &cfg), LRV_OK);
    st = gp_fit(&g_gp, g_pts, g_n, res);
    if (st != want)
        fail_msg("gp_fit: %s, want %s", lrv_status_str(st), lrv_status_str(want));
    for (i = 0; i < res->n_planes; i++)
        assert_true(plane_finite(&res->planes[i].plane));
}

/* the found plane closest (angle + offset) to truth; its errors */
static int match_plane(const gp_result_t *res, const k_plane_t *truth, double *ang, double *off)
{
    int i, best = -1;
    double bscore = 1e300;
    for (i = 0; i < res->n_planes; i++) {
        double a = angle_deg(&res->planes[i].plane, truth);
        double o = fabs((double)res->planes[i].plane.d - truth->d);
        if (a + 20.0 * o < bscore) {
            bscore = a + 20.0 * o;
            best = i;
            *ang = a;
            *off = o;
        }
    }
    return best;
}

static void test_gp_single_planes(void **state)
{
    static const double cases[][3] = {   /* pitch deg, roll deg, height at origin m */
        { 0.0, 0.0, 0.0 }, { 5.0, 0.0, 0.3 }, { -8.0, 3.0, -0.3 }, { 3.0, -6.0, 0.15 },
        { 12.0, 8.0, -0.2 }, { -15.0, -10.0, 0.3 }, { 17.0, -17.0, 0.1 }, { 0.7, 0.3, -0.05 },
    };
    size_t c;
    double worst_a = 0.0, worst_o = 0.0;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        gp_result_t res;
        tplane_t t = tplane_deg(cases[c][0], cases[c][1], cases[c][2]);
        k_plane_t truth = tplane(t);
        double a = 1e9, o = 1e9;
        g_rng = 1000u + (uint32_t)c;
        g_n = 0;
        scene_plane(t, 20000, 0.02, 0.30);
        fit_default(&res, LRV_OK);
        if (match_plane(&res, &truth, &a, &o) != 0)
            fail_msg("case %zu: the first plane is not the ground", c);
        print_message("single plane pitch %5.1f roll %5.1f c %+.2f: %d planes, first %.3f deg %.1f mm, "
                      "%d inliers %u votes\n", cases[c][0], cases[c][1], cases[c][2], res.n_planes,
                      a, o * 1000.0, (int)res.planes[0].inliers, (unsigned)res.planes[0].votes);
        worst_a = fmax(worst_a, a);
        worst_o = fmax(worst_o, o);
        assert_true(a < 0.5);
        assert_true(o < 0.02);
    }
    print_message("single planes: worst %.3f deg, %.1f mm\n", worst_a, worst_o * 1000.0);
}

/* distance of the true plane's point above (x, y) to the fitted plane, m */
static double height_err(const k_plane_t *fit, tplane_t t, double x, double y)
{
    double z = tz(t, x, y);
    return fabs((double)fit->n[0] * x + (double)fit->n[1] * y + (double)fit->n[2] * z + fit->d);
}

/* Two facets: flat near, a slope beyond a crease (pitch), or flat on one
 * side and a bank on the other (roll).  The offset error is measured at the
 * centre of each facet (for the far slope, d at the origin would extrapolate
 * its angle error over 9 m); the d error at the origin is printed too. */
static void test_gp_two_facets(void **state)
{
    static const double cases[][2] = {   /* kind (0 pitch, 1 roll), slope deg */
        { 0, 12.0 }, { 0, 15.0 }, { 0, 10.0 }, { 1, 12.0 }, { 1, -15.0 },
    };
    size_t c;
    double worst_a = 0.0, worst_o = 0.0;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        gp_result_t res;
        tplane_t flat = { 0.0, 0.0, 0.0 }, slope;
        k_plane_t tf, ts;
        double a1 = 1e9, o1 = 1e9, a2 = 1e9, o2 = 1e9, d1 = 1e9, d2 = 1e9, crease = 6.0;
        int q, m1, m2;
        if (cases[c][0] == 0) {
            slope = tplane_deg(cases[c][1], 0.0, 0.0);
            slope.c = -slope.a * crease;                  /* meets z = 0 at x = 6 m */
        } else {
            slope = tplane_deg(0.0, cases[c][1], 0.0);    /* meets z = 0 at y = 0 */
        }
        tf = tplane(flat);
        ts = tplane(slope);
        g_rng = 2000u + (uint32_t)c;
        g_n = 0;
        for (q = 0; q < 20000; q++) {
            double x = urange(1.0, 12.0), y = urange(-5.0, 5.0);
            int on_slope = cases[c][0] == 0 ? x >= crease : (cases[c][1] > 0 ? y >= 0.0 : y < 0.0);
            double z = on_slope ? tz(slope, x, y) : 0.0;
            if (urand() < 0.1)
                add_pt(x, y, z + urange(0.0, 2.0));
            else
                add_pt(x, y, z + 0.02 * grand());
        }
        fit_default(&res, LRV_OK);
        m1 = match_plane(&res, &tf, &a1, &d1);
        m2 = match_plane(&res, &ts, &a2, &d2);
        assert_true(res.n_planes >= 2);
        assert_true(m1 >= 0 && m2 >= 0 && m1 != m2);
        {
            int pitch = cases[c][0] == 0;
            double sy = cases[c][1] > 0 ? 2.5 : -2.5;
            o1 = height_err(&res.planes[m1].plane, flat, pitch ? 3.5 : 6.5, pitch ? 0.0 : -sy);
            o2 = height_err(&res.planes[m2].plane, slope, pitch ? 9.0 : 6.5, pitch ? 0.0 : sy);
        }
        print_message("two facets %s %5.1f deg: %d planes; flat #%d %.3f deg %.1f mm (d %.1f), slope #%d "
                      "%.3f deg %.1f mm (d %.1f)\n", cases[c][0] == 0 ? "pitch" : "roll ", cases[c][1],
                      res.n_planes, m1, a1, o1 * 1000.0, d1 * 1000.0, m2, a2, o2 * 1000.0, d2 * 1000.0);
        assert_true(a1 < 0.5 && o1 < 0.02);
        assert_true(a2 < 0.5 && o2 < 0.02);
        worst_a = fmax(worst_a, fmax(a1, a2));
        worst_o = fmax(worst_o, fmax(o1, o2));
    }
    print_message("two facets: worst %.3f deg, %.1f mm\n", worst_a, worst_o * 1000.0);
}

/* share of points within thresh_mm of the nearest of the first n planes */
static double coverage(const gp_result_t *res, int n, int thresh_mm)
{
    static int16_t dist[GP_MAX_POINTS];
    static uint8_t idx[GP_MAX_POINTS];
    k_plane_t pl[GP_MAX_PLANES];
    int i, q, in = 0;
    for (i = 0; i < n; i++)
        pl[i] = res->planes[i].plane;
    assert_int_equal(plane_dist(pl, n, g_pts, g_n, dist, idx), LRV_OK);
    for (q = 0; q < g_n; q++)
        in += abs(dist[q]) <= thresh_mm;
    return (double)in / g_n;
}

/* A hill on flat ground: z = h (1 - r^2 / s^2)^2 inside r < s. */
static void test_gp_hill(void **state)
{
    static const double hills[][4] = {   /* centre x, centre y, h, s (m) */
        { 8.0, 0.0, 1.2, 4.0 }, { 9.0, 3.0, 1.5, 5.0 }, { 6.0, -2.0, 0.8, 3.0 },
    };
    size_t c;
    (void)state;
    for (c = 0; c < sizeof hills / sizeof hills[0]; c++) {
        gp_result_t res;
        double c1, call;
        int q, i;
        g_rng = 3000u + (uint32_t)c;
        g_n = 0;
        for (q = 0; q < 30000; q++) {
            double x = urange(1.0, 12.0), y = urange(-5.0, 5.0);
            double dx = x - hills[c][0], dy = y - hills[c][1];
            double r2 = (dx * dx + dy * dy) / (hills[c][3] * hills[c][3]);
            double z = r2 < 1.0 ? hills[c][2] * (1.0 - r2) * (1.0 - r2) : 0.0;
            add_pt(x, y, z + 0.02 * grand());
        }
        fit_default(&res, LRV_OK);
        c1 = coverage(&res, 1, 100);
        call = coverage(&res, res.n_planes, 100);
        print_message("hill %zu: %d planes, points within 10 cm: %.1f%% of one plane, %.1f%% of all\n",
                      c, res.n_planes, 100.0 * c1, 100.0 * call);
        for (i = 0; i < res.n_planes; i++)
            print_message("   plane %d: n (%.3f %.3f %.3f) d %.3f, %d inliers\n", i,
                          res.planes[i].plane.n[0], res.planes[i].plane.n[1],
                          res.planes[i].plane.n[2], res.planes[i].plane.d,
                          (int)res.planes[i].inliers);
        assert_true(res.n_planes >= 2);
        /* the first plane is the flat ground around the hill */
        {
            k_plane_t flat = { { 0.0f, 0.0f, 1.0f }, 0.0f };
            assert_true(angle_deg(&res.planes[0].plane, &flat) < 0.5);
            assert_true(fabs(res.planes[0].plane.d) < 0.02);
        }
        assert_true(call > c1 + 0.05);      /* the extra planes take in the hill's flanks */
    }
}

static void test_gp_bad_input(void **state)
{
    gp_result_t res;
    gp_cfg_t cfg = GP_CFG_DEFAULT;
    int q;
    (void)state;
    assert_int_equal(gp_init(&g_gp, &cfg), LRV_OK);
    /* zero points */
    res.n_planes = 5;
    assert_int_equal(gp_fit(&g_gp, g_pts, 0, &res), LRV_ERR_NOT_FOUND);
    assert_int_equal(res.n_planes, 0);
    assert_int_equal(gp_fit(&g_gp, NULL, 0, &res), LRV_ERR_NOT_FOUND);
    /* a vertical wall at x = 5 m */
    g_rng = 77u;
    g_n = 0;
    for (q = 0; q < 20000; q++)
        add_pt(5.0 + 0.02 * grand(), urange(-4.0, 4.0), urange(0.0, 2.5));
    res.n_planes = 5;
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_ERR_NOT_FOUND);
    assert_int_equal(res.n_planes, 0);
    /* a wall slanted 30 degrees from vertical (60 degree slope): still not ground */
    g_n = 0;
    for (q = 0; q < 20000; q++) {
        double z = urange(0.0, 2.5), y = urange(-4.0, 4.0);
        add_pt(5.0 + z * 0.57735 + 0.02 * grand(), y, z);
    }
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_ERR_NOT_FOUND);
    /* a few points on a good plane */
    g_n = 0;
    scene_plane((tplane_t){ 0.0, 0.0, 0.0 }, 50, 0.02, 0.0);
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_ERR_NOT_FOUND);
    assert_int_equal(res.n_planes, 0);
    /* points on a line, and one point repeated */
    g_n = 0;
    for (q = 0; q < 5000; q++)
        add_pt(1.0 + q * 0.002, 0.5, 0.0);
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_ERR_NOT_FOUND);
    g_n = 0;
    for (q = 0; q < 5000; q++)
        add_pt(3.0, 0.5, 0.1);
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_ERR_NOT_FOUND);
    /* uniform clutter in a box: no plane */
    g_n = 0;
    for (q = 0; q < 20000; q++)
        add_pt(urange(1.0, 12.0), urange(-5.0, 5.0), urange(0.0, 2.0));
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_ERR_NOT_FOUND);
    assert_int_equal(res.n_planes, 0);
    /* int16 extremes only: every point at a corner of the cube */
    g_n = 0;
    for (q = 0; q < 4000; q++) {
        g_pts[3 * q] = (q & 1) ? 32767 : -32768;
        g_pts[3 * q + 1] = (q & 2) ? 32767 : -32768;
        g_pts[3 * q + 2] = (q & 4) ? 32767 : -32768;
    }
    g_n = 4000;
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_ERR_NOT_FOUND);
    /* argument errors */
    assert_int_equal(gp_fit(&g_gp, g_pts, GP_MAX_POINTS + 1, &res), LRV_ERR_SIZE);
    assert_int_equal(gp_fit(&g_gp, g_pts, -1, &res), LRV_ERR_ARG);
    assert_int_equal(gp_fit(&g_gp, NULL, 10, &res), LRV_ERR_ARG);
    assert_int_equal(gp_fit(NULL, g_pts, 10, &res), LRV_ERR_ARG);
    assert_int_equal(gp_fit(&g_gp, g_pts, 10, NULL), LRV_ERR_ARG);
}

static void test_gp_init_errors(void **state)
{
    gp_cfg_t good = GP_CFG_DEFAULT, c;
    gp_result_t res;
    (void)state;
    assert_int_equal(gp_init(NULL, &good), LRV_ERR_ARG);
    assert_int_equal(gp_init(&g_gp, NULL), LRV_ERR_ARG);
    assert_int_equal(gp_fit(&g_gp, g_pts, 10, &res), LRV_ERR_STATE);   /* not ready */
#define BAD(field, value) do { c = good; c.field = value; \
        assert_int_equal(gp_init(&g_gp, &c), LRV_ERR_RANGE); } while (0)
    BAD(max_planes, 0); BAD(max_planes, 4); BAD(subset, 15); BAD(subset, GP_MAX_SUBSET + 1);
    BAD(slope_max, 0.0f); BAD(slope_max, 1.01f); BAD(slope_max, NAN);
    BAD(off_min_mm, 3000); BAD(off_max_mm, 70000);
    BAD(refit_thresh_mm, 0); BAD(refine_thresh_mm, 0); BAD(remove_thresh_mm, -1);
    BAD(min_points, 2); BAD(min_inliers, 2); BAD(min_votes, 0);
    BAD(refine_passes, -1); BAD(refine_passes, GP_MAX_REFINE_PASSES + 1); BAD(period_ns, -1);
#undef BAD
    assert_int_equal(gp_fit(&g_gp, g_pts, 10, &res), LRV_ERR_STATE);
    c = good;
    c.max_planes = 1;
    assert_int_equal(gp_init(&g_gp, &c), LRV_OK);
    /* one plane at most, even on a two-facet scene */
    g_rng = 11u;
    g_n = 0;
    scene_plane((tplane_t){ 0.0, 0.0, 0.0 }, 5000, 0.02, 0.0);
    scene_plane((tplane_t){ 0.2, 0.0, -1.0 }, 5000, 0.02, 0.0);
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &res), LRV_OK);
    assert_int_equal(res.n_planes, 1);
}

/* The golden scene: two facets and clutter from + - * / only. */
static void scene_golden(void)
{
    int q;
    g_rng = 0xc0ffeeu;
    g_n = 0;
    for (q = 0; q < 30000; q++) {
        double x = urange(0.8, 12.0), y = urange(-6.0, 6.0);
        double z = x < 7.0 ? 0.03 * x - 0.01 * y + 0.05 : 0.21 - 0.01 * y + 0.18 * (x - 7.0) - 0.04;
        double u = urand();
        if (u < 0.15)
            add_pt(x, y, z + urange(0.0, 2.0));
        else
            add_pt(x, y, z + 0.025 * grand());
    }
}

static uint32_t fbits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* Same input, same output bit for bit; golden bit patterns identical on
 * x86-64, aarch64 and i686. */
static void test_gp_determinism_golden(void **state)
{
    /* n[0], n[1], n[2], d of each plane as float bit patterns, printed by this
     * test on x86-64 and checked identical on aarch64 and i686 */
    static const uint32_t golden[2][4] = {
        { 0xbcfe9337u, 0x3c246da7u, 0x3f7fdd0cu, 0xbd3eb9ecu },
        { 0xbe354090u, 0x3c1f18b2u, 0x3f7bf20eu, 0x3f891a55u },
    };
    static const int32_t golden_inliers[2] = { 15823, 8391 };
    static const uint32_t golden_votes[2] = { 200, 245 };
    gp_result_t r1, r2;
    gp_cfg_t cfg = GP_CFG_DEFAULT;
    int i;
    (void)state;
    scene_golden();
    assert_int_equal(gp_init(&g_gp, &cfg), LRV_OK);
    memset(&r1, 0, sizeof r1);
    memset(&r2, 0, sizeof r2);
    lrv_heap_guard_arm();
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &r1), LRV_OK);
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &r2), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_memory_equal(&r1, &r2, sizeof r1);
    for (i = 0; i < r1.n_planes; i++)
        print_message("golden plane %d: { 0x%08xu, 0x%08xu, 0x%08xu, 0x%08xu } inliers %d votes %u\n",
                      i, (unsigned)fbits(r1.planes[i].plane.n[0]),
                      (unsigned)fbits(r1.planes[i].plane.n[1]),
                      (unsigned)fbits(r1.planes[i].plane.n[2]), (unsigned)fbits(r1.planes[i].plane.d),
                      (int)r1.planes[i].inliers, (unsigned)r1.planes[i].votes);
    assert_int_equal(r1.n_planes, 2);
    for (i = 0; i < 2; i++) {
        int c;
        for (c = 0; c < 3; c++)
            assert_int_equal(fbits(r1.planes[i].plane.n[c]), golden[i][c]);
        assert_int_equal(fbits(r1.planes[i].plane.d), golden[i][3]);
        assert_int_equal(r1.planes[i].inliers, golden_inliers[i]);
        assert_int_equal(r1.planes[i].votes, golden_votes[i]);
    }
    /* and the truth: 0.03 x - 0.01 y + 0.05 near, 0.18 x - 0.01 y - 1.09 beyond 7 m */
    {
        k_plane_t near = tplane((tplane_t){ 0.03, -0.01, 0.05 });
        k_plane_t far = tplane((tplane_t){ 0.18, -0.01, 0.21 - 0.04 - 0.18 * 7.0 });
        double a0 = 1e9, o0 = 1e9, a1 = 1e9, o1 = 1e9;
        assert_int_equal(match_plane(&r1, &near, &a0, &o0), 0);
        assert_int_equal(match_plane(&r1, &far, &a1, &o1), 1);
        print_message("golden scene: near %.3f deg %.1f mm, far %.3f deg %.1f mm (d at the origin)\n",
                      a0, o0 * 1000.0, a1, o1 * 1000.0);
        assert_true(a0 < 0.5 && a1 < 0.5 && o0 < 0.02);
    }
    /* a different seed: another subset, the same planes within bounds */
    cfg.seed = 12345u;
    assert_int_equal(gp_init(&g_gp, &cfg), LRV_OK);
    assert_int_equal(gp_fit(&g_gp, g_pts, g_n, &r2), LRV_OK);
    assert_int_equal(r2.n_planes, r1.n_planes);
    for (i = 0; i < r1.n_planes; i++) {
        assert_true(angle_deg(&r1.planes[i].plane, &r2.planes[i].plane) < 0.2);
        assert_true(fabs(r1.planes[i].plane.d - r2.planes[i].plane.d) < 0.01);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plane_rounding_helpers),
        cmocka_unit_test(test_hough_table_golden),
        cmocka_unit_test(test_hough_table_all_normals),
        cmocka_unit_test(test_hough_table_errors),
        cmocka_unit_test(test_hough_vote_hand),
        cmocka_unit_test(test_hough_vote_golden6),
        cmocka_unit_test(test_hough_vote_integer_model),
        cmocka_unit_test(test_hough_vote_ties),
        cmocka_unit_test(test_hough_vote_blocks_and_order),
        cmocka_unit_test(test_hough_vote_saturation),
        cmocka_unit_test(test_hough_vote_vs_ref),
        cmocka_unit_test(test_hough_peak_tiebreak),
        cmocka_unit_test(test_hough_peak_plane),
        cmocka_unit_test(test_sym3_eigen_diagonal),
        cmocka_unit_test(test_sym3_eigen_rotations),
        cmocka_unit_test(test_sym3_eigen_repeated),
        cmocka_unit_test(test_sym3_eigen_random),
        cmocka_unit_test(test_sym3_eigen_errors),
        cmocka_unit_test(test_plane_inliers_exact),
        cmocka_unit_test(test_plane_inliers_model),
        cmocka_unit_test(test_plane_refit_exact),
        cmocka_unit_test(test_plane_refit_degenerate),
        cmocka_unit_test(test_plane_dist_exact),
        cmocka_unit_test(test_plane_dist_model_and_ref),
        cmocka_unit_test(test_plane_dist_errors),
        cmocka_unit_test(test_gp_init_errors),
        cmocka_unit_test(test_gp_single_planes),
        cmocka_unit_test(test_gp_two_facets),
        cmocka_unit_test(test_gp_hill),
        cmocka_unit_test(test_gp_bad_input),
        cmocka_unit_test(test_gp_determinism_golden),
    };
    if (k_ctx_init(&g_ctx, g_scratch, sizeof g_scratch) != LRV_OK)
        return 1;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
