/* test_hpolar_kernels.c - the h-polar map's per-cell kernels
 * (k_hpolar_decay_s32, k_hpolar_accum_s32, k_hpolar_shift_s32,
 * k_hpolar_cost_s32): hand-computed cells, rounding ties and saturation,
 * the cost transform at the breakpoints of seed figure 5.2 and c's effect,
 * every error status with outputs untouched, the float twins on random
 * maps, the heap guard, and a golden hash of a chain of all four. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <math.h>

#include "k_hpolar.h"
#include "k_hpolar_accum_s32.h"
#include "k_hpolar_cost_s32.h"
#include "k_hpolar_decay_s32.h"
#include "k_hpolar_shift_s32.h"
#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"
#include "lrv_test_paths.h"

#define W 36
#define H 15
#define N (W * H)
#define ONE 65536

static const k_dims_t dims = { W, H };
static k_hpolar_cell_t g_a[N], g_b[N], g_c[N];
static k_hpolar_cell_ref_t g_ra[N], g_rb[N];
static int32_t g_dest[N];
static k_hpolar_point_t g_pts[4096];
static uint8_t g_cost[N], g_cost_ref[N];

static void clear(k_hpolar_cell_t *c, int n)
{
    memset(c, 0, (size_t)n * sizeof *c);
}

static void to_ref(const k_hpolar_cell_t *c, k_hpolar_cell_ref_t *r, int n)
{
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < K_HPOLAR_BINS; k++) r[i].bin[k] = c[i].bin_q15_16[k] / 65536.0;
        r[i].x_mm = c[i].x_mm;
        r[i].y_mm = c[i].y_mm;
    }
}

/* a random map: half the cells empty, bins up to 64.0, centroids within 1 km */
static void random_map(k_hpolar_cell_t *c, int n, uint32_t seed)
{
    uint32_t s = seed;
    for (int i = 0; i < n; i++) {
        memset(&c[i], 0, sizeof c[i]);
        if (lrv_test_xorshift32(&s) & 1u) continue;
        for (int k = 0; k < K_HPOLAR_BINS; k++) c[i].bin_q15_16[k] = (int32_t)(lrv_test_xorshift32(&s) % (64u * ONE));
        c[i].x_mm = (int32_t)(lrv_test_xorshift32(&s) % 2000001u) - 1000000;
        c[i].y_mm = (int32_t)(lrv_test_xorshift32(&s) % 2000001u) - 1000000;
        if (k_hpolar_sum(&c[i]) == 0) c[i].x_mm = c[i].y_mm = 0;
    }
}

static uint32_t hash_cells(uint32_t h, const k_hpolar_cell_t *c, int n)
{
    for (int i = 0; i < n; i++) {
        const int32_t *v = &c[i].bin_q15_16[0];
        for (int k = 0; k < 7; k++) {
            const uint32_t u = (uint32_t)(k < 5 ? v[k] : k == 5 ? c[i].x_mm : c[i].y_mm);
            const uint8_t b[4] = { (uint8_t)u, (uint8_t)(u >> 8), (uint8_t)(u >> 16), (uint8_t)(u >> 24) };
            h = lrv_test_fnv1a(h, b, 4);
        }
    }
    return h;
}

/* ---- decay --------------------------------------------------------------- */

static void test_decay_hand(void **state)
{
    (void)state;
    clear(g_a, N);
    g_a[0].bin_q15_16[0] = ONE;          /* 1.0 * 0.5 = 0.5 */
    g_a[0].bin_q15_16[1] = 3;            /* 1.5 ulp -> 2 (ties away from zero) */
    g_a[0].bin_q15_16[4] = INT32_MAX;    /* no saturation: the product never grows */
    g_a[0].x_mm = -1234;
    g_a[0].y_mm = 987;
    g_a[1].bin_q15_16[2] = 300;          /* 150 after the decay: below min_sum 200, emptied */
    g_a[1].x_mm = 55;
    g_a[2].bin_q15_16[3] = 1;            /* 0.5 ulp -> 1: rounding alone never empties it ... */
    const k_hpolar_decay_params_t p = { ONE / 2, 200 };
    lrv_heap_guard_arm();
    assert_int_equal(k_hpolar_decay_s32(&p, dims, g_a), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_int_equal(g_a[0].bin_q15_16[0], ONE / 2);
    assert_int_equal(g_a[0].bin_q15_16[1], 2);
    assert_int_equal(g_a[0].bin_q15_16[4], 1073741824);   /* (2^31 - 1) / 2 rounded */
    assert_int_equal(g_a[0].x_mm, -1234);                 /* a uniform scale moves no centroid */
    assert_int_equal(g_a[0].y_mm, 987);
    for (int k = 0; k < K_HPOLAR_BINS; k++) assert_int_equal(g_a[1].bin_q15_16[k], 0);
    assert_int_equal(g_a[1].x_mm, 0);
    assert_int_equal(g_a[2].bin_q15_16[3], 0);             /* ... min_sum does (1 < 200) */
    /* no decay and no threshold: nothing changes */
    random_map(g_b, N, 7u);
    memcpy(g_c, g_b, sizeof g_b);
    const k_hpolar_decay_params_t one = { ONE, 0 };
    assert_int_equal(k_hpolar_decay_s32(&one, dims, g_b), LRV_OK);
    assert_memory_equal(g_b, g_c, sizeof g_b);
    /* 0.98 a step for 34 steps halves a bin (0.98^34 = 0.5031) */
    clear(g_a, N);
    g_a[5].bin_q15_16[0] = 1000 * ONE;
    const k_hpolar_decay_params_t d98 = { 64225, 256 };   /* round(0.98 * 65536) */
    for (int i = 0; i < 34; i++) assert_int_equal(k_hpolar_decay_s32(&d98, dims, g_a), LRV_OK);
    assert_true(fabs(g_a[5].bin_q15_16[0] / (1000.0 * ONE) - pow(64225.0 / 65536.0, 34)) < 1e-6);
}

static void test_decay_ref_and_errors(void **state)
{
    (void)state;
    random_map(g_a, N, 11u);
    to_ref(g_a, g_ra, N);
    const k_hpolar_decay_params_t p = { 51234, 3000 };
    for (int it = 0; it < 5; it++) {
        assert_int_equal(k_hpolar_decay_s32(&p, dims, g_a), LRV_OK);
        assert_int_equal(k_hpolar_decay_s32_ref(&p, dims, g_ra), LRV_OK);
    }
    for (int i = 0; i < N; i++)
        for (int k = 0; k < K_HPOLAR_BINS; k++)   /* half an ulp per step */
            assert_true(fabs(g_a[i].bin_q15_16[k] - g_ra[i].bin[k] * 65536.0) <= 2.5 || (g_ra[i].bin[k] == 0.0));
    memcpy(g_b, g_a, sizeof g_a);
    const k_hpolar_decay_params_t bad1 = { -1, 0 }, bad2 = { ONE + 1, 0 }, bad3 = { ONE, -1 };
    assert_int_equal(k_hpolar_decay_s32(NULL, dims, g_a), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_decay_s32(&p, dims, NULL), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_decay_s32(&p, (k_dims_t){ 0, 5 }, g_a), LRV_ERR_SIZE);
    assert_int_equal(k_hpolar_decay_s32(&p, (k_dims_t){ 4096, 4096 }, g_a), LRV_ERR_SIZE);
    assert_int_equal(k_hpolar_decay_s32(&bad1, dims, g_a), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_decay_s32(&bad2, dims, g_a), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_decay_s32(&bad3, dims, g_a), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_decay_s32_ref(&bad2, dims, g_ra), LRV_ERR_RANGE);
    assert_memory_equal(g_a, g_b, sizeof g_a);
}

/* ---- accumulation -------------------------------------------------------- */

static k_hpolar_point_t pt(int32_t cell, int32_t x, int32_t y, uint16_t p0, uint16_t p4, uint16_t w)
{
    k_hpolar_point_t q = { cell, x, y, { p0, 0, 0, 0, p4 }, w };
    return q;
}

static void test_accum_hand(void **state)
{
    (void)state;
    clear(g_a, N);
    g_pts[0] = pt(3, 1, -1, 65535, 32768, 65535);   /* add0 = round(65535^2 / 2^16) = 65534, add4 = 32767.5 -> 32768 */
    g_pts[1] = pt(3, 2, -2, 65535, 32768, 65535);   /* the same weight at (2, -2): centroid 1.5 -> 2, -1.5 -> -2 */
    g_pts[2] = pt(7, 500, 500, 0, 0, 65535);        /* adds nothing: cell 7 stays empty */
    g_pts[3] = pt(9, 1000, 0, 65535, 0, 16384);     /* a quarter of the weight ... */
    g_pts[4] = pt(9, 0, 1000, 65535, 0, 49152);     /* ... and three quarters: centroid (250, 750) */
    lrv_heap_guard_arm();
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 5, g_a), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_int_equal(g_a[3].bin_q15_16[0], 2 * 65534);
    assert_int_equal(g_a[3].bin_q15_16[4], 2 * 32768);
    assert_int_equal(g_a[3].bin_q15_16[1], 0);
    assert_int_equal(g_a[3].x_mm, 2);
    assert_int_equal(g_a[3].y_mm, -2);
    assert_int_equal(k_hpolar_sum(&g_a[7]), 0);
    assert_int_equal(g_a[7].x_mm, 0);
    assert_int_equal(g_a[9].bin_q15_16[0], 16384 + 49151);   /* 65535 * 49152 / 65536 = 49151.25 */
    assert_int_equal(g_a[9].x_mm, 250);
    assert_int_equal(g_a[9].y_mm, 750);
    /* saturation at INT32_MAX */
    g_a[10].bin_q15_16[2] = INT32_MAX - 10;
    g_pts[0] = pt(10, 0, 0, 0, 0, 0);
    g_pts[0].p_uq0_16[2] = 65535;
    g_pts[0].w_uq0_16 = 65535;
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 1, g_a), LRV_OK);
    assert_int_equal(g_a[10].bin_q15_16[2], INT32_MAX);
    assert_int_equal(k_hpolar_accum_s32(dims, NULL, 0, g_a), LRV_OK);   /* nothing to add */
}

static void test_accum_ref_and_errors(void **state)
{
    (void)state;
    uint32_t s = 99u;
    clear(g_a, N);
    to_ref(g_a, g_ra, N);
    for (int i = 0; i < 4096; i++) {
        g_pts[i].cell = (int32_t)(lrv_test_xorshift32(&s) % 40u);   /* ~100 points a cell */
        g_pts[i].x_mm = (int32_t)(lrv_test_xorshift32(&s) % 200001u) - 100000;
        g_pts[i].y_mm = (int32_t)(lrv_test_xorshift32(&s) % 200001u) - 100000;
        for (int k = 0; k < K_HPOLAR_BINS; k++) g_pts[i].p_uq0_16[k] = (uint16_t)lrv_test_xorshift32(&s);
        g_pts[i].w_uq0_16 = (uint16_t)lrv_test_xorshift32(&s);
    }
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 4096, g_a), LRV_OK);
    assert_int_equal(k_hpolar_accum_s32_ref(dims, g_pts, 4096, g_ra), LRV_OK);
    double worst = 0.0;
    for (int i = 0; i < N; i++) {
        for (int k = 0; k < K_HPOLAR_BINS; k++)   /* half an ulp per point */
            assert_true(fabs(g_a[i].bin_q15_16[k] - g_ra[i].bin[k] * 65536.0) <= 0.5 * 200);
        assert_true(fabs(g_a[i].x_mm - g_ra[i].x_mm) <= 10.0 && fabs(g_a[i].y_mm - g_ra[i].y_mm) <= 10.0);
        const double e = fabs(g_a[i].x_mm - g_ra[i].x_mm);
        worst = e > worst ? e : worst;
    }
    print_message("accum: centroids within %.2f mm of the exact means (~100 points a cell)\n", worst);
    memcpy(g_b, g_a, sizeof g_a);
    g_pts[100].cell = N;
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 4096, g_a), LRV_ERR_RANGE);
    g_pts[100].cell = -1;
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 4096, g_a), LRV_ERR_RANGE);
    g_pts[100].cell = 0;
    g_pts[4000].x_mm = K_HPOLAR_MAX_REL_MM + 1;   /* the last points are checked before the first is added */
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 4096, g_a), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_accum_s32_ref(dims, g_pts, 4096, g_ra), LRV_ERR_RANGE);
    g_pts[4000].x_mm = 0;
    assert_int_equal(k_hpolar_accum_s32(dims, NULL, 3, g_a), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 3, NULL), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, -1, g_a), LRV_ERR_SIZE);
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, K_HPOLAR_ACCUM_MAX_POINTS + 1, g_a), LRV_ERR_SIZE);
    assert_int_equal(k_hpolar_accum_s32((k_dims_t){ W, 0 }, g_pts, 3, g_a), LRV_ERR_SIZE);
    assert_memory_equal(g_a, g_b, sizeof g_a);
}

/* ---- shift ----------------------------------------------------------------- */

static void test_shift_hand(void **state)
{
    (void)state;
    clear(g_a, N);
    for (int i = 0; i < N; i++) g_dest[i] = -1;
    g_a[1].bin_q15_16[0] = 3 * ONE;   /* cells 1 and 2 merge into 20 */
    g_a[1].x_mm = 1000;
    g_a[1].y_mm = 0;
    g_a[2].bin_q15_16[4] = ONE;
    g_a[2].x_mm = 2000;
    g_a[2].y_mm = 4000;
    g_a[5].bin_q15_16[1] = ONE;       /* dropped */
    g_a[5].x_mm = 77;
    g_a[6].bin_q15_16[2] = 5;         /* moves alone to 0 */
    g_a[6].x_mm = -10;
    g_a[6].y_mm = 10;
    g_dest[1] = 20;
    g_dest[2] = 20;
    g_dest[6] = 0;
    g_dest[8] = 30;                   /* an empty source: nothing arrives */
    memset(g_b, 0xab, sizeof g_b);    /* dst is written whole */
    const k_hpolar_shift_params_t p = { 100, -200 };
    lrv_heap_guard_arm();
    assert_int_equal(k_hpolar_shift_s32(&p, dims, g_a, g_dest, g_b), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_int_equal(g_b[20].bin_q15_16[0], 3 * ONE);
    assert_int_equal(g_b[20].bin_q15_16[4], ONE);
    /* (3 (900, 200) + 1 (1900, 4200)) / 4 = (1150, 1200) */
    assert_int_equal(g_b[20].x_mm, 1150);
    assert_int_equal(g_b[20].y_mm, 1200);
    assert_int_equal(g_b[0].bin_q15_16[2], 5);
    assert_int_equal(g_b[0].x_mm, -110);
    assert_int_equal(g_b[0].y_mm, 210);
    for (int i = 0; i < N; i++)
        if (i != 0 && i != 20) {
            assert_int_equal(k_hpolar_sum(&g_b[i]), 0);
            assert_int_equal(g_b[i].x_mm | g_b[i].y_mm, 0);
        }
}

static void test_shift_ref_and_errors(void **state)
{
    (void)state;
    uint32_t s = 5u;
    random_map(g_a, N, 3u);
    for (int i = 0; i < N; i++) {
        g_a[i].x_mm /= 2;             /* within 500 m, so a 300 m shift keeps them */
        g_a[i].y_mm /= 2;
        g_dest[i] = (int32_t)(lrv_test_xorshift32(&s) % (N / 8)) - 1;   /* many merges, some drops */
    }
    to_ref(g_a, g_ra, N);
    const k_hpolar_shift_params_t p = { 300000, -123456 };
    assert_int_equal(k_hpolar_shift_s32(&p, dims, g_a, g_dest, g_b), LRV_OK);
    assert_int_equal(k_hpolar_shift_s32_ref(&p, dims, g_ra, g_dest, g_rb), LRV_OK);
    for (int i = 0; i < N; i++) {
        for (int k = 0; k < K_HPOLAR_BINS; k++) assert_true(fabs(g_b[i].bin_q15_16[k] - g_rb[i].bin[k] * 65536.0) < 1e-6);
        assert_true(fabs(g_b[i].x_mm - g_rb[i].x_mm) <= 8.0 && fabs(g_b[i].y_mm - g_rb[i].y_mm) <= 8.0);
    }
    memcpy(g_c, g_b, sizeof g_b);
    const k_hpolar_shift_params_t far = { 2 * K_HPOLAR_MAX_REL_MM + 1, 0 }, out_of_map = { -1000000, 0 };
    assert_int_equal(k_hpolar_shift_s32(NULL, dims, g_a, g_dest, g_b), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_shift_s32(&p, dims, g_a, NULL, g_b), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_shift_s32(&p, dims, g_a, g_dest, g_a), LRV_ERR_ARG);       /* in place */
    assert_int_equal(k_hpolar_shift_s32(&p, dims, g_a, g_dest, g_a + 5), LRV_ERR_ARG);   /* overlapping */
    assert_int_equal(k_hpolar_shift_s32(&p, (k_dims_t){ -1, 1 }, g_a, g_dest, g_b), LRV_ERR_SIZE);
    assert_int_equal(k_hpolar_shift_s32(&far, dims, g_a, g_dest, g_b), LRV_ERR_RANGE);
    /* a centroid at x > 0 moved by +1 km leaves the map: the caller should have dropped it */
    assert_int_equal(k_hpolar_shift_s32(&out_of_map, dims, g_a, g_dest, g_b), LRV_ERR_RANGE);
    g_dest[N - 1] = N;
    assert_int_equal(k_hpolar_shift_s32(&p, dims, g_a, g_dest, g_b), LRV_ERR_RANGE);
    g_dest[N - 1] = -2;
    assert_int_equal(k_hpolar_shift_s32(&p, dims, g_a, g_dest, g_b), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_shift_s32_ref(&p, dims, g_ra, g_dest, g_rb), LRV_ERR_RANGE);
    assert_memory_equal(g_b, g_c, sizeof g_b);
}

/* ---- cost ------------------------------------------------------------------ */

/* gamma, w = (-1, 0, 0, 0, 1), c; costs 20, 50, 255 */
static k_hpolar_cost_params_t cost_params(double gamma, double c)
{
    const double w[5] = { -1.0, 0.0, 0.0, 0.0, 1.0 };
    k_hpolar_cost_params_t p;
    assert_int_equal(k_hpolar_cost_params_init(&p, gamma, w, c, 20, 50, 255), LRV_OK);
    return p;
}

/* the cost of a one-cell map holding b0 of class 0 and b4 of class 4 (Q16) */
static int cost_of(const k_hpolar_cost_params_t *p, int32_t b0, int32_t b4)
{
    k_hpolar_cell_t c = { { b0, 0, 0, 0, b4 }, 0, 0 };
    uint8_t v = 0;
    assert_int_equal(k_hpolar_cost_s32(p, (k_dims_t){ 1, 1 }, &c, &v), LRV_OK);
    return v;
}

static void test_cost_breakpoints(void **state)
{
    (void)state;
    const k_hpolar_cost_params_t p = cost_params(1.0, 0.0), p2 = cost_params(2.0, 0.0);
    assert_int_equal(cost_of(&p, ONE, 0), 20);              /* S = -1: cost_min */
    assert_int_equal(cost_of(&p, ONE, ONE), 50);            /* S = 0: cost_unexplored */
    assert_int_equal(cost_of(&p, 0, 0), 50);                /* no evidence, c = 0: S = 0 */
    assert_int_equal(cost_of(&p, 0, ONE), 255);             /* S = 1: cost_lethal */
    assert_int_equal(cost_of(&p2, 0, ONE), 255);            /* S = 2 */
    assert_int_equal(cost_of(&p2, ONE, 0), 20);             /* S = -2: never below cost_min */
    assert_int_equal(cost_of(&p, ONE, 3 * ONE), 153);       /* S = 0.5: 50 + 102.5, ties away */
    assert_int_equal(cost_of(&p, 3 * ONE, ONE), 35);        /* S = -0.5: 50 - 15 */
    assert_int_equal(cost_of(&p2, 3 * ONE, ONE), 20);       /* S = -1 exactly */
    assert_int_equal(cost_of(&p, 3 * ONE, 5 * ONE), 101);   /* S = 0.25: 50 + 51.25 */
    /* just below S = 1 (999 / 1001) the line gives 254.6, but the histogram is not certain:
     * capped at 254 */
    assert_int_equal(cost_of(&p, ONE, 1000 * ONE), 254);
    assert_int_equal(cost_of(&p, 0, 1), 255);                /* one ulp of pure obstacle is S = 1 */
    /* c: a cell seen once for a tenth of a window stays near cost_unexplored */
    const k_hpolar_cost_params_t pc = cost_params(1.0, 2.0);
    assert_int_equal(cost_of(&pc, 0, 6554), 60);             /* S = 0.1 / 2.1 = 0.0476: 59.76 */
    assert_int_equal(cost_of(&pc, 0, 100 * ONE), 251);       /* S = 100 / 102: 250.98 */
    assert_int_equal(cost_of(&pc, 6554, 0), 49);             /* S = -0.0476: 48.57 */
    assert_int_equal(cost_of(&pc, 100 * ONE, 0), 21);        /* S = -0.98: 20.59 */
    assert_int_equal(cost_of(&pc, 0, 0), 50);
    assert_int_equal(cost_of(&p, 0, 6554), 255);             /* without c the same glimpse is lethal */
}

static void test_cost_params_and_errors(void **state)
{
    (void)state;
    const double w[5] = { -1, -1, 1, 1, 1 }, wbig[5] = { -1, -1, 1, 1, 600 };
    k_hpolar_cost_params_t p, q;
    assert_int_equal(k_hpolar_cost_params_init(&p, 2.0, w, 2.0, 20, 50, 255), LRV_OK);
    assert_int_equal(p.gw_q16[0], -131072);
    assert_int_equal(p.gw_q16[4], 131072);
    assert_int_equal(p.c_q16, 131072);
    q = p;
    assert_int_equal(k_hpolar_cost_params_init(NULL, 2.0, w, 2.0, 20, 50, 255), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_cost_params_init(&q, 2.0, NULL, 2.0, 20, 50, 255), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_cost_params_init(&q, NAN, w, 2.0, 20, 50, 255), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_cost_params_init(&q, 2.0, wbig, 2.0, 20, 50, 255), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_cost_params_init(&q, 2.0, w, -1.0, 20, 50, 255), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_cost_params_init(&q, 2.0, w, 20000.0, 20, 50, 255), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_cost_params_init(&q, 2.0, w, 2.0, 0, 50, 255), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_cost_params_init(&q, 2.0, w, 2.0, 60, 50, 255), LRV_ERR_RANGE);
    assert_int_equal(k_hpolar_cost_params_init(&q, 2.0, w, 2.0, 20, 255, 255), LRV_ERR_RANGE);
    assert_memory_equal(&q, &p, sizeof p);
    random_map(g_a, N, 21u);
    memset(g_cost, 7, sizeof g_cost);
    k_hpolar_cost_params_t bad = p;
    bad.cost_min = 0;
    assert_int_equal(k_hpolar_cost_s32(NULL, dims, g_a, g_cost), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_cost_s32(&p, dims, NULL, g_cost), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_cost_s32(&p, dims, g_a, NULL), LRV_ERR_ARG);
    assert_int_equal(k_hpolar_cost_s32(&p, (k_dims_t){ 1 << 11, 1 << 10 }, g_a, g_cost), LRV_ERR_SIZE);
    assert_int_equal(k_hpolar_cost_s32(&bad, dims, g_a, g_cost), LRV_ERR_RANGE);
    bad = p;
    bad.gw_q16[2] = K_HPOLAR_COST_MAX_GW_Q16 + 1;
    assert_int_equal(k_hpolar_cost_s32(&bad, dims, g_a, g_cost), LRV_ERR_RANGE);
    for (int i = 0; i < N; i++) assert_int_equal(g_cost[i], 7);
}

static void test_cost_ref(void **state)
{
    (void)state;
    const double w[5] = { -1, -0.5, 1, 0.75, 1 };
    k_hpolar_cost_params_t p;
    assert_int_equal(k_hpolar_cost_params_init(&p, 1.7, w, 3.0, 20, 50, 255), LRV_OK);
    int differ = 0;
    for (uint32_t seed = 1; seed <= 20; seed++) {
        random_map(g_a, N, seed);
        for (int i = 0; i < N; i += 3) {   /* and small sums, where c matters */
            for (int k = 0; k < K_HPOLAR_BINS; k++) g_a[i].bin_q15_16[k] >>= 8;
        }
        to_ref(g_a, g_ra, N);
        assert_int_equal(k_hpolar_cost_s32(&p, dims, g_a, g_cost), LRV_OK);
        assert_int_equal(k_hpolar_cost_s32_ref(&p, dims, g_ra, g_cost_ref), LRV_OK);
        for (int i = 0; i < N; i++) {
            assert_true(abs((int)g_cost[i] - (int)g_cost_ref[i]) <= 1);
            differ += g_cost[i] != g_cost_ref[i];
            assert_true(g_cost[i] >= 20);
        }
    }
    print_message("cost: %d of %d cells 1 off the float twin\n", differ, 20 * N);
    assert_true(differ < 20 * N / 100);
}

/* ---- golden ------------------------------------------------------------------ */

#define GOLDEN_CHAIN 0xaa97fdbau   /* x86-64, aarch64 and i686 alike */

static void test_golden_chain(void **state)
{
    (void)state;
    uint32_t s = 12345u;
    clear(g_a, N);
    for (int i = 0; i < 2000; i++) {
        g_pts[i].cell = (int32_t)(lrv_test_xorshift32(&s) % N);
        g_pts[i].x_mm = (int32_t)(lrv_test_xorshift32(&s) % 400001u) - 200000;
        g_pts[i].y_mm = (int32_t)(lrv_test_xorshift32(&s) % 400001u) - 200000;
        for (int k = 0; k < K_HPOLAR_BINS; k++) g_pts[i].p_uq0_16[k] = (uint16_t)lrv_test_xorshift32(&s);
        g_pts[i].w_uq0_16 = (uint16_t)lrv_test_xorshift32(&s);
    }
    for (int i = 0; i < N; i++) g_dest[i] = (int32_t)((i * 7 + 3) % (N / 2));   /* two sources a cell */
    const k_hpolar_decay_params_t d = { 64225, 256 };
    const k_hpolar_shift_params_t sh = { 12345, -6789 };
    const k_hpolar_cost_params_t cp = cost_params(2.0, 2.0);
    lrv_heap_guard_arm();
    assert_int_equal(k_hpolar_accum_s32(dims, g_pts, 2000, g_a), LRV_OK);
    assert_int_equal(k_hpolar_decay_s32(&d, dims, g_a), LRV_OK);
    assert_int_equal(k_hpolar_shift_s32(&sh, dims, g_a, g_dest, g_b), LRV_OK);
    assert_int_equal(k_hpolar_cost_s32(&cp, dims, g_b, g_cost), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    const uint32_t h = lrv_test_fnv1a(hash_cells(LRV_TEST_FNV_INIT, g_b, N), g_cost, N);
    print_message("golden chain %08x\n", h);
    assert_int_equal(h, GOLDEN_CHAIN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decay_hand),
        cmocka_unit_test(test_decay_ref_and_errors),
        cmocka_unit_test(test_accum_hand),
        cmocka_unit_test(test_accum_ref_and_errors),
        cmocka_unit_test(test_shift_hand),
        cmocka_unit_test(test_shift_ref_and_errors),
        cmocka_unit_test(test_cost_breakpoints),
        cmocka_unit_test(test_cost_params_and_errors),
        cmocka_unit_test(test_cost_ref),
        cmocka_unit_test(test_golden_chain),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
