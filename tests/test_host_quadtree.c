/* test_host_quadtree.c - the world-coordinate quad-tree (platform/eval/
 * lrv_quadtree.h) with known answers: a unit grid where the points within a
 * radius can be counted by hand, random points against a brute-force scan
 * (the same id sets, for many centres, radii, depths and leaf sizes),
 * duplicates at the depth limit, points on split lines and the box edge,
 * the truncated-buffer protocol, and refusal of bad arguments. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eval/lrv_quadtree.h"

static int cmp_i32(const void *a, const void *b)
{
    const int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
    return (x > y) - (x < y);
}

/* xorshift32: the test's own reproducible generator */
static uint32_t rng = 2463534242u;
static uint32_t next_u32(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
}
static double uniform(double lo, double hi) { return lo + (hi - lo) * (next_u32() / 4294967296.0); }

/* 21 x 21 grid of integer points (0..20, 0..20), id = 100 * x + y. */
static lrv_qt_t *grid_tree(int depth, int leaf)
{
    lrv_qt_t *t = NULL;
    assert_int_equal(lrv_qt_create(0.0, 0.0, 20.0, 20.0, depth, leaf, &t), LRV_OK);
    for (int x = 0; x <= 20; x++)
        for (int y = 0; y <= 20; y++) assert_int_equal(lrv_qt_insert(t, x, y, 100 * x + y), LRV_OK);
    assert_int_equal(lrv_qt_count(t), 441);
    return t;
}

static void test_host_quadtree_grid_known_counts(void **state)
{
    (void)state;
    lrv_qt_t *t = grid_tree(8, 4);
    int32_t ids[512];
    size_t n = 0;
    /* centre (10, 10): r = 0 -> itself; r = 1 -> the cross (5); r = 1.5 -> 3x3 (9);
     * r = 2 -> 13 (3x3 + 4 at distance 2); r = sqrt(5) -> 21 (5x5 minus corners) */
    static const struct { double r; size_t n; } k[] = { { 0.0, 1 }, { 0.99, 1 }, { 1.0, 5 }, { 1.5, 9 },
                                                        { 2.0, 13 }, { 2.2360679775, 21 }, { 2.8284271248, 25 } };
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        assert_int_equal(lrv_qt_query(t, 10.0, 10.0, k[i].r, ids, 512, &n), LRV_OK);
        assert_int_equal(n, k[i].n);
    }
    /* the cross, exactly */
    assert_int_equal(lrv_qt_query(t, 10.0, 10.0, 1.0, ids, 512, &n), LRV_OK);
    qsort(ids, n, sizeof ids[0], cmp_i32);
    static const int32_t cross[5] = { 910, 1009, 1010, 1011, 1110 };
    assert_memory_equal(ids, cross, sizeof cross);
    /* corner (0, 0), r = 1: itself, (1,0), (0,1) */
    assert_int_equal(lrv_qt_query(t, 0.0, 0.0, 1.0, ids, 512, &n), LRV_OK);
    assert_int_equal(n, 3);
    /* a centre outside the box: (-1, 10), r = 1 reaches only (0, 10) */
    assert_int_equal(lrv_qt_query(t, -1.0, 10.0, 1.0, ids, 512, &n), LRV_OK);
    assert_int_equal(n, 1);
    assert_int_equal(ids[0], 10);
    /* far away: nothing */
    assert_int_equal(lrv_qt_query(t, 100.0, 100.0, 5.0, ids, 512, &n), LRV_OK);
    assert_int_equal(n, 0);
    /* a huge radius: all 441 */
    assert_int_equal(lrv_qt_query(t, 10.0, 10.0, 1e6, ids, 512, &n), LRV_OK);
    assert_int_equal(n, 441);
    /* 441 points, leaf 4: it must have split, and not beyond depth 8 */
    assert_true(lrv_qt_nodes(t) > 1);
    assert_true(lrv_qt_depth(t) >= 1 && lrv_qt_depth(t) <= 8);
    lrv_qt_destroy(t);
}

static void test_host_quadtree_random_vs_brute_force(void **state)
{
    (void)state;
    enum { NP = 3000, NQ = 400 };
    static double px[NP], py[NP];
    static int32_t got[NP], want[NP];
    static const struct { int depth, leaf; } cfg[] = { { 1, 1 }, { 4, 8 }, { 12, 2 }, { 30, 1 }, { 20, 64 } };
    for (size_t c = 0; c < sizeof cfg / sizeof cfg[0]; c++) {
        lrv_qt_t *t = NULL;
        assert_int_equal(lrv_qt_create(-50.0, -20.0, 150.0, 80.0, cfg[c].depth, cfg[c].leaf, &t), LRV_OK);
        for (int i = 0; i < NP; i++) {
            /* clusters and uniform points, like windows along a path */
            if (i % 3) {
                px[i] = uniform(-50.0, 150.0);
                py[i] = uniform(-20.0, 80.0);
            } else {
                px[i] = 20.0 + uniform(-0.5, 0.5) * (i % 7);
                py[i] = 30.0 + uniform(-0.5, 0.5) * (i % 5);
            }
            assert_int_equal(lrv_qt_insert(t, px[i], py[i], i), LRV_OK);
        }
        assert_true(lrv_qt_depth(t) <= cfg[c].depth);
        long total = 0;
        for (int q = 0; q < NQ; q++) {
            const double x = q % 4 ? uniform(-60.0, 160.0) : px[next_u32() % NP];
            const double y = q % 4 ? uniform(-30.0, 90.0) : py[next_u32() % NP];
            const double r = q % 5 == 0 ? 0.0 : q % 5 == 1 ? uniform(0.0, 0.5) : uniform(0.0, 20.0);
            size_t nw = 0, n = 0;
            for (int i = 0; i < NP; i++)
                if ((px[i] - x) * (px[i] - x) + (py[i] - y) * (py[i] - y) <= r * r) want[nw++] = i;
            assert_int_equal(lrv_qt_query(t, x, y, r, got, NP, &n), LRV_OK);
            assert_int_equal(n, nw);
            qsort(got, n, sizeof got[0], cmp_i32);
            assert_memory_equal(got, want, n * sizeof got[0]);
            total += (long)n;
        }
        assert_true(total > 1000);   /* the queries did find things */
        lrv_qt_destroy(t);
    }
}

static void test_host_quadtree_duplicates_and_edges(void **state)
{
    (void)state;
    lrv_qt_t *t = NULL;
    int32_t ids[600];
    size_t n = 0;
    /* 500 copies of one point, leaf 2, depth 6: the tree stops at depth 6 */
    assert_int_equal(lrv_qt_create(0.0, 0.0, 64.0, 64.0, 6, 2, &t), LRV_OK);
    for (int i = 0; i < 500; i++) assert_int_equal(lrv_qt_insert(t, 3.25, 3.25, i), LRV_OK);
    assert_int_equal(lrv_qt_depth(t), 6);
    assert_int_equal(lrv_qt_nodes(t), 1 + 4 * 6);
    assert_int_equal(lrv_qt_query(t, 3.25, 3.25, 0.0, ids, 600, &n), LRV_OK);
    assert_int_equal(n, 500);
    /* points on the split lines (32, y), (x, 32) and on the box's edges and corners */
    static const double e[][2] = { { 32, 32 }, { 32, 0 }, { 0, 32 }, { 64, 64 }, { 0, 0 }, { 64, 0 },
                                   { 0, 64 }, { 16, 16 }, { 48, 48 }, { 32, 64 } };
    for (int i = 0; i < 10; i++) assert_int_equal(lrv_qt_insert(t, e[i][0], e[i][1], 1000 + i), LRV_OK);
    for (int i = 0; i < 10; i++) {
        assert_int_equal(lrv_qt_query(t, e[i][0], e[i][1], 0.0, ids, 600, &n), LRV_OK);
        assert_int_equal(n, 1);
        assert_int_equal(ids[0], 1000 + i);
    }
    lrv_qt_destroy(t);
    /* a zero-size box holds only its one point */
    assert_int_equal(lrv_qt_create(5.0, 5.0, 5.0, 5.0, 3, 1, &t), LRV_OK);
    assert_int_equal(lrv_qt_insert(t, 5.0, 5.0, 7), LRV_OK);
    assert_int_equal(lrv_qt_insert(t, 5.0, 5.0, 8), LRV_OK);
    assert_int_equal(lrv_qt_insert(t, 5.0, 5.0 + 1e-9, 9), LRV_ERR_RANGE);
    assert_int_equal(lrv_qt_query(t, 5.0, 5.0, 0.0, ids, 600, &n), LRV_OK);
    assert_int_equal(n, 2);
    lrv_qt_destroy(t);
    /* an empty tree finds nothing */
    assert_int_equal(lrv_qt_create(-1.0, -1.0, 1.0, 1.0, 4, 4, &t), LRV_OK);
    assert_int_equal(lrv_qt_query(t, 0.0, 0.0, 10.0, ids, 600, &n), LRV_OK);
    assert_int_equal(n, 0);
    assert_int_equal(lrv_qt_count(t), 0);
    lrv_qt_destroy(t);
}

static void test_host_quadtree_truncated_buffer(void **state)
{
    (void)state;
    lrv_qt_t *t = grid_tree(8, 4);
    int32_t ids[8];
    size_t n = 0;
    for (int i = 0; i < 8; i++) ids[i] = -1;
    /* 25 matches (r = 2 sqrt 2), room for 4: LRV_ERR_SIZE, the total, 4 ids stored, no more */
    assert_int_equal(lrv_qt_query(t, 10.0, 10.0, 2.8284271248, ids, 4, &n), LRV_ERR_SIZE);
    assert_int_equal(n, 25);
    for (int i = 0; i < 4; i++) {
        const int x = ids[i] / 100, y = ids[i] % 100;
        assert_true(abs(x - 10) <= 2 && abs(y - 10) <= 2);
    }
    for (int i = 4; i < 8; i++) assert_int_equal(ids[i], -1);
    /* cap 0 with NULL: a count only */
    assert_int_equal(lrv_qt_query(t, 10.0, 10.0, 1.0, NULL, 0, &n), LRV_ERR_SIZE);
    assert_int_equal(n, 5);
    assert_int_equal(lrv_qt_query(t, 100.0, 100.0, 1.0, NULL, 0, &n), LRV_OK);
    assert_int_equal(n, 0);
    lrv_qt_destroy(t);
}

static void test_host_quadtree_bad_arguments(void **state)
{
    (void)state;
    lrv_qt_t *t = (lrv_qt_t *)&t;   /* must be reset to NULL on failure */
    int32_t ids[4];
    size_t n = 99;
    assert_int_equal(lrv_qt_create(0, 0, 1, 1, 4, 4, NULL), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_create(1, 0, 0, 1, 4, 4, &t), LRV_ERR_ARG);   /* x1 < x0 */
    assert_null(t);
    assert_int_equal(lrv_qt_create(0, 1, 1, 0, 4, 4, &t), LRV_ERR_ARG);   /* y1 < y0 */
    assert_int_equal(lrv_qt_create(0, 0, NAN, 1, 4, 4, &t), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_create(0, 0, 1, INFINITY, 4, 4, &t), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_create(0, 0, 1, 1, 0, 4, &t), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_create(0, 0, 1, 1, LRV_QT_MAX_DEPTH + 1, 4, &t), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_create(0, 0, 1, 1, 4, 0, &t), LRV_ERR_ARG);
    assert_null(t);
    assert_int_equal(lrv_qt_insert(NULL, 0, 0, 1), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_query(NULL, 0, 0, 1, ids, 4, &n), LRV_ERR_ARG);
    assert_int_equal(n, 0);
    assert_int_equal(lrv_qt_create(0, 0, 1, 1, LRV_QT_MAX_DEPTH, 1, &t), LRV_OK);
    assert_int_equal(lrv_qt_insert(t, 1.5, 0.5, 1), LRV_ERR_RANGE);
    assert_int_equal(lrv_qt_insert(t, 0.5, -0.1, 1), LRV_ERR_RANGE);
    assert_int_equal(lrv_qt_insert(t, NAN, 0.5, 1), LRV_ERR_RANGE);
    assert_int_equal(lrv_qt_insert(t, 0.5, INFINITY, 1), LRV_ERR_RANGE);
    assert_int_equal(lrv_qt_count(t), 0);
    assert_int_equal(lrv_qt_query(t, 0, 0, -1.0, ids, 4, &n), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_query(t, 0, 0, NAN, ids, 4, &n), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_query(t, NAN, 0, 1.0, ids, 4, &n), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_query(t, 0, 0, 1.0, NULL, 4, &n), LRV_ERR_ARG);
    assert_int_equal(lrv_qt_query(t, 0, 0, 1.0, ids, 4, NULL), LRV_ERR_ARG);
    /* depth 30, leaf 1: two points 1e-7 apart still separate, and stay found */
    assert_int_equal(lrv_qt_insert(t, 0.5, 0.5, 1), LRV_OK);
    assert_int_equal(lrv_qt_insert(t, 0.5 + 1e-7, 0.5, 2), LRV_OK);
    assert_true(lrv_qt_depth(t) <= LRV_QT_MAX_DEPTH);
    assert_int_equal(lrv_qt_query(t, 0.5, 0.5, 0.0, ids, 4, &n), LRV_OK);
    assert_int_equal(n, 1);
    assert_int_equal(ids[0], 1);
    assert_int_equal(lrv_qt_query(t, 0.5, 0.5, 2e-7, ids, 4, &n), LRV_OK);
    assert_int_equal(n, 2);
    lrv_qt_destroy(t);
    lrv_qt_destroy(NULL);
    assert_int_equal(lrv_qt_count(NULL), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_host_quadtree_grid_known_counts),
        cmocka_unit_test(test_host_quadtree_random_vs_brute_force),
        cmocka_unit_test(test_host_quadtree_duplicates_and_edges),
        cmocka_unit_test(test_host_quadtree_truncated_buffer),
        cmocka_unit_test(test_host_quadtree_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
