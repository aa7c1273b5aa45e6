/* test_hough_vote_paths.c - every SIMD path of k_hough_vote_s16 gives
 * exactly the portable path's votes: random points over the whole int16
 * cube and ground-like clouds, the cube's corners, counts around the block
 * size and the 8-lane groups, several tables (tight and wide offset ranges,
 * the extreme offsets, both slope limits) and cells at the saturation
 * limit.  Hand cases pin the votes themselves on every path (so the
 * comparison cannot pass with every path equally wrong); the portable path
 * is checked against an integer model and the float twin in
 * test_ground_planes.c.
 *
 * Expected paths: SSE2 on x86 (x86-64, and i686 built with -msse2);
 * portable only on aarch64 and elsewhere.  A path this build and CPU offer
 * that the kernel is expected to have but lacks fails the test.  A ctx->path
 * above the kernel's best (AVX2 on x86, which the kernel runs as SSE2) is
 * compared too.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "k_hough_table.h"
#include "k_hough_vote_s16.h"
#include "lrv_heap_guard.h"
#include "lrv_kernel.h"
#include "lrv_test_paths.h"
#include "lrv_simd.h"

#define NPTS 2600

static k_hough_table_t table;
static k_hough_votes_t v_port, v_path;
static int16_t pts[3 * NPTS];
static _Alignas(K_HOUGH_VOTE_S16_BUFFER_ALIGN) uint8_t scratch[K_HOUGH_VOTE_S16_BUFFER_SIZE];

static uint32_t rng;
static uint32_t rnd32(void)
{
    return lrv_test_xorshift32(&rng);
}

/* 1 if the kernel is expected to have path p in this build. */
static int expected(lrv_path_t p)
{
    switch (p) {
    case LRV_PATH_PORTABLE: return 1;
    case LRV_PATH_SSE2:     return LRV_BUILD_X86;
    default:                return 0;
    }
}

/* Votes of pts[0..n-1] on path p into v, from a tensor of all `fill`. */
static void vote_on(lrv_path_t p, int n, uint16_t fill, k_hough_votes_t *v)
{
    k_ctx_t ctx;
    uint32_t i;
    assert_int_equal(k_ctx_init(&ctx, scratch, sizeof scratch), LRV_OK);
    assert_int_equal(k_ctx_set_path(&ctx, p), LRV_OK);
    for (i = 0; i < K_HOUGH_CELLS; i++)
        v->v[i] = fill;
    memset(scratch, 0xa5, sizeof scratch);      /* stale scratch must not matter */
    assert_int_equal(k_hough_vote_s16(&ctx, &table, pts, n, v), LRV_OK);
}

/* Every offered path against the portable one on pts[0..n-1]; returns the
 * number of paths compared besides portable. */
static int compare_paths(int n, uint16_t fill, const char *what)
{
    int p, compared = 0;
    vote_on(LRV_PATH_PORTABLE, n, fill, &v_port);
    for (p = LRV_PATH_PORTABLE + 1; p < LRV_PATH_COUNT; p++) {
        if (!lrv_path_offered((lrv_path_t)p))
            continue;
        if (expected((lrv_path_t)p) && !(K_HOUGH_VOTE_S16_PATHS & LRV_PATH_BIT(p)))
            fail_msg("k_hough_vote_s16 lacks the %s path this build and CPU offer", lrv_path_name((lrv_path_t)p));
        vote_on((lrv_path_t)p, n, fill, &v_path);
        if (memcmp(v_port.v, v_path.v, sizeof v_port.v) != 0) {
            uint32_t i;
            for (i = 0; i < K_HOUGH_CELLS && v_port.v[i] == v_path.v[i]; i++)
                ;
            fail_msg("%s, %d points: path %s differs from portable at cell %u (%u vs %u)", what, n,
                     lrv_path_name((lrv_path_t)p), (unsigned)i, v_path.v[i], v_port.v[i]);
        }
        compared++;
    }
    return compared;
}

static void report(const char *what, int compared)
{
    int p;
    print_message("%s: portable", what);
    for (p = LRV_PATH_PORTABLE + 1; p < LRV_PATH_COUNT; p++)
        if (lrv_path_offered((lrv_path_t)p))
            print_message(" = %s%s", lrv_path_name((lrv_path_t)p),
                          (K_HOUGH_VOTE_S16_PATHS & LRV_PATH_BIT(p)) ? "" : " (runs its best path below)");
    print_message("%s\n", compared ? "" : " (only the portable path is offered here)");
}

/* The mask says what the build has, and the expected paths are in it. */
static void test_hough_vote_paths_mask(void **state)
{
    int p;
    (void)state;
    assert_true((K_HOUGH_VOTE_S16_PATHS & LRV_PATH_BIT(LRV_PATH_PORTABLE)) != 0);
    for (p = 0; p < LRV_PATH_COUNT; p++)
        if (expected((lrv_path_t)p))
            assert_true((K_HOUGH_VOTE_S16_PATHS & LRV_PATH_BIT(p)) != 0);
        else
            assert_true((K_HOUGH_VOTE_S16_PATHS & LRV_PATH_BIT(p)) == 0);
}

/* Hand cases on every offered path: the origin lies on every plane through
 * it (range [-2080, 2016), 64 mm bins: bin 32 of every row); (1000, 0, 0)
 * in row (0, 0) of the slope-0.25 table, n_q1_14 = (3808, 3808, 15474):
 * -3808000 / 16384 = -232.4 -> -232 mm -> u = 1848 -> bin 28; the rounding
 * tie (128, 0, 0) in row (31, 31), n_q1_14 = (64, 64, 16384), of a range
 * [-1, 63): offset -0.5 -> -1 (away from zero), u = 0, bin 0. */
static void test_hough_vote_paths_hand(void **state)
{
    int p, i, j;
    (void)state;
    for (p = 0; p < LRV_PATH_COUNT; p++) {
        if (!lrv_path_offered((lrv_path_t)p))
            continue;
        assert_int_equal(k_hough_table_init(&table, 0.25f, -2080, 2016), LRV_OK);
        memset(pts, 0, 3 * sizeof pts[0]);
        vote_on((lrv_path_t)p, 1, 0, &v_path);
        for (i = 0; i < 64; i++)
            for (j = 0; j < 64; j++)
                assert_int_equal(v_path.v[(i * 64 + j) * 64 + 32], 1);
        pts[0] = 1000;
        vote_on((lrv_path_t)p, 1, 0, &v_path);
        assert_int_equal(v_path.v[28], 1);
        assert_int_equal(v_path.v[(31 * 64 + 31) * 64 + 32], 1);
        assert_int_equal(k_hough_table_init(&table, 0.25f, -1, 63), LRV_OK);
        pts[0] = 128;
        vote_on((lrv_path_t)p, 1, 0, &v_path);
        assert_int_equal(v_path.v[(31 * 64 + 31) * 64 + 0], 1);
        pts[0] = -128;                                  /* +0.5 -> +1: bin 2 */
        vote_on((lrv_path_t)p, 1, 0, &v_path);
        assert_int_equal(v_path.v[(31 * 64 + 31) * 64 + 2], 1);
    }
}

/* Golden on every path: test_ground_planes.c's six points with the int16
 * extremes, against the Python model's totals and checksum. */
static void test_hough_vote_paths_golden6(void **state)
{
    static const int16_t six[6 * 3] = {
        1000, 0, 0,   -3000, 2000, 500,   12000, -5000, -1500,
        32767, 32767, 32767,   -32768, -32768, -32768,   0, 0, 2500,
    };
    int p;
    (void)state;
    assert_int_equal(k_hough_table_init(&table, 0.25f, -2000, 2000), LRV_OK);
    memcpy(pts, six, sizeof six);
    for (p = 0; p < LRV_PATH_COUNT; p++) {
        uint32_t cs = 0, cells = 0, total = 0, i;
        if (!lrv_path_offered((lrv_path_t)p))
            continue;
        vote_on((lrv_path_t)p, 6, 0, &v_path);
        for (i = 0; i < K_HOUGH_CELLS; i++)
            if (v_path.v[i]) {
                cells++;
                total += v_path.v[i];
                cs += (i + 1u) * (uint32_t)v_path.v[i] * 2654435761u;
            }
        assert_int_equal(total, 10537);
        assert_int_equal(cells, 10340);
        assert_int_equal(cs, 0xb7254ef9u);
    }
}

static void fill_points(int kind, int n)
{
    int q;
    for (q = 0; q < n; q++) {
        int16_t *p = &pts[3 * q];
        switch ((kind + q) % 4) {
        case 0:       /* anywhere in the int16 cube */
            p[0] = (int16_t)(rnd32() >> 16); p[1] = (int16_t)(rnd32() >> 16); p[2] = (int16_t)(rnd32() >> 16);
            break;
        case 1:       /* a ground-like cloud */
            p[0] = (int16_t)(1000 + rnd32() % 12000); p[1] = (int16_t)((int)(rnd32() % 12000) - 6000);
            p[2] = (int16_t)((int)(rnd32() % 3000) - 1500);
            break;
        case 2:       /* a corner of the cube */
            p[0] = (rnd32() & 1u) ? 32767 : -32768; p[1] = (rnd32() & 1u) ? 32767 : -32768;
            p[2] = (rnd32() & 1u) ? 32767 : -32768;
            break;
        default:      /* small coordinates: many exact offsets near bin edges */
            p[0] = (int16_t)((int)(rnd32() % 64) - 32); p[1] = (int16_t)((int)(rnd32() % 64) - 32);
            p[2] = (int16_t)((int)(rnd32() % 8000) - 4000);
            break;
        }
    }
}

/* Random and extreme points, several tables and counts, all paths equal. */
static void test_hough_vote_paths_random(void **state)
{
    static const struct { float slope; int32_t lo, hi; } tabs[] = {
        { 0.36397023f, -2080, 2016 }, { 0.25f, -2000, 2000 }, { 1.0f, -8192, 8192 },
        { 1.0f, -65535, -49151 }, { 1.0f, 49151, 65535 }, { 0.1f, 100, 164 }, { 0.5f, -777, 1234 },
    };
    static const int counts[] = { 1, 7, 8, 9, 15, 1023, 1024, 1025, 2048 + 13, NPTS };
    size_t t, c;
    int compared = 0;
    (void)state;
    rng = 0x5eed1234u;
    for (t = 0; t < sizeof tabs / sizeof tabs[0]; t++) {
        assert_int_equal(k_hough_table_init(&table, tabs[t].slope, tabs[t].lo, tabs[t].hi), LRV_OK);
        for (c = 0; c < sizeof counts / sizeof counts[0]; c++) {
            if (t > 2 && counts[c] > 1100)
                continue;                        /* the long counts on the first tables only */
            fill_points((int)(t + c), counts[c]);
            compared = compare_paths(counts[c], 0, "random");
        }
    }
    report("hough vote, random and extreme points", compared);
}

/* Saturation: every cell near UINT16_MAX, 1100 points at the origin (one
 * bin per row) and a cloud: the same clamped tallies on every path. */
static void test_hough_vote_paths_saturation(void **state)
{
    int compared;
    (void)state;
    assert_int_equal(k_hough_table_init(&table, 0.36397023f, -2080, 2016), LRV_OK);
    memset(pts, 0, 3 * 1100 * sizeof pts[0]);
    compared = compare_paths(1100, 65000, "saturation, origin");
    assert_int_equal(v_port.v[32], 65535);
    assert_int_equal(v_port.v[33], 65000);
    rng = 77u;
    fill_points(1, 1100);
    compared = compare_paths(1100, 65530, "saturation, cloud");
    report("hough vote, saturating cells", compared);
}

/* No allocation on any path. */
static void test_hough_vote_paths_no_heap(void **state)
{
    int p;
    (void)state;
    assert_int_equal(k_hough_table_init(&table, 0.36397023f, -2080, 2016), LRV_OK);
    rng = 5u;
    fill_points(1, 600);
    for (p = 0; p < LRV_PATH_COUNT; p++) {
        k_ctx_t ctx;
        if (!lrv_path_offered((lrv_path_t)p))
            continue;
        assert_int_equal(k_ctx_init(&ctx, scratch, sizeof scratch), LRV_OK);
        assert_int_equal(k_ctx_set_path(&ctx, (lrv_path_t)p), LRV_OK);
        memset(&v_path, 0, sizeof v_path);
        lrv_heap_guard_arm();
        assert_int_equal(k_hough_vote_s16(&ctx, &table, pts, 600, &v_path), LRV_OK);
        assert_int_equal(lrv_heap_guard_disarm(), 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hough_vote_paths_mask),
        cmocka_unit_test(test_hough_vote_paths_hand),
        cmocka_unit_test(test_hough_vote_paths_golden6),
        cmocka_unit_test(test_hough_vote_paths_random),
        cmocka_unit_test(test_hough_vote_paths_saturation),
        cmocka_unit_test(test_hough_vote_paths_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
