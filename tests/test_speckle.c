/* test_speckle.c - k_speckle_s16 (speckle filter), portable: also
 * cross-built and run under qemu.
 *
 * Golden maps are drawn by hand (each blob's size known), the kernel is
 * compared exactly with its simple twin (a full labelling with no early
 * stop) on random maps, and a fixed random map's output hash is the same on
 * every target.  Exact equality with cv::filterSpeckles is in
 * tests/test_host_speckle.c, on the same random maps.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "k_speckle_s16.h"
#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"

#define MAX_W 320
#define MAX_H 240
#define MAX_N (MAX_W * MAX_H)

static int16_t m[MAX_N], m2[MAX_N], orig[MAX_N];
static uint8_t scratch[K_SPECKLE_S16_BUFFER_SIZE(MAX_W, MAX_H) + 8];
static uint8_t ref_scratch[K_SPECKLE_S16_REF_BUFFER_SIZE(MAX_W, MAX_H)];
static k_ctx_t ctx, ref_ctx;               /* over scratch and ref_scratch, made by setup() */

#define I K_DISP_INVALID

static k_dims_t dims(int w, int h)
{
    k_dims_t d;
    d.w = w;
    d.h = h;
    return d;
}

/* ctx with buf and size replaced */
static k_ctx_t with(const k_ctx_t *c, void *buf, size_t size)
{
    k_ctx_t r = *c;
    r.buf = buf;
    r.size = size;
    return r;
}

static void run(int max_size, int max_diff, int w, int h, int16_t *map)
{
    k_speckle_params_t p;
    p.max_size = max_size;
    p.max_diff_q11_4 = max_diff;
    assert_int_equal(k_speckle_s16(&ctx, &p, dims(w, h), map), LRV_OK);
}

static void run_ref(int max_size, int max_diff, int w, int h, int16_t *map)
{
    k_speckle_params_t p;
    p.max_size = max_size;
    p.max_diff_q11_4 = max_diff;
    assert_int_equal(k_speckle_s16_ref(&ref_ctx, &p, dims(w, h), map), LRV_OK);
}

/* Runs kernel and twin on a copy of in[] and compares both with want[]. */
static void check_case(int max_size, int max_diff, int w, int h, const int16_t *in, const int16_t *want)
{
    int n = w * h;
    memcpy(m, in, (size_t)n * sizeof m[0]);
    run(max_size, max_diff, w, h, m);
    assert_memory_equal(m, want, (size_t)n * sizeof m[0]);
    memcpy(m, in, (size_t)n * sizeof m[0]);
    run_ref(max_size, max_diff, w, h, m);
    assert_memory_equal(m, want, (size_t)n * sizeof m[0]);
}

#define SPECKLE_GOLDEN_REMOVED 7189
#define SPECKLE_GOLDEN_HASH 0x802f7a1du

/* ---- golden cases ------------------------------------------------------------- */

static void test_speckle_single_pixel(void **state)
{
    /* 6x4 background of 160 (23 px, kept) with one outlier of 400 */
    static const int16_t in[24] = {
        160, 160, 160, 160, 160, 160,
        160, 160, 400, 160, 160, 160,
        160, 160, 160, 160, 160, 160,
        160, 160, 160, 160, 160, 160,
    };
    static const int16_t want[24] = {
        160, 160, 160, 160, 160, 160,
        160, 160, I,   160, 160, 160,
        160, 160, 160, 160, 160, 160,
        160, 160, 160, 160, 160, 160,
    };
    (void)state;
    check_case(10, 16, 6, 4, in, want);
    check_case(1, 16, 6, 4, in, want);
    check_case(0, 16, 6, 4, in, in);            /* max_size 0: nothing is a speckle */
    check_case(22, 16, 6, 4, in, want);         /* the background has 23 px */
    {
        static const int16_t all[24] = { I, I, I, I, I, I, I, I, I, I, I, I,
                                         I, I, I, I, I, I, I, I, I, I, I, I };
        check_case(23, 16, 6, 4, in, all);      /* 23 <= 23: both blobs go */
    }
    check_case(10, 240, 6, 4, in, in);          /* |400 - 160| = 240: one blob of 24 */
}

static void test_speckle_size_boundary(void **state)
{
    /* an L of 5 px (value 50) and a bar of 6 px (value 300, then 301, ...
     * within max_diff), apart */
    static const int16_t in[5 * 7] = {
        50, I,  I,  I,  I,  I,  I,
        50, I,  300, 301, 302, 303, I,
        50, I,  I,  I,  I,  304, I,
        50, 50, I,  I,  I,  305, I,
        I,  I,  I,  I,  I,  I,  I,
    };
    static const int16_t keep6[5 * 7] = {
        I,  I,  I,  I,  I,  I,  I,
        I,  I,  300, 301, 302, 303, I,
        I,  I,  I,  I,  I,  304, I,
        I,  I,  I,  I,  I,  305, I,
        I,  I,  I,  I,  I,  I,  I,
    };
    static const int16_t none[5 * 7] = {
        I, I, I, I, I, I, I, I, I, I, I, I, I, I, I, I, I, I,
        I, I, I, I, I, I, I, I, I, I, I, I, I, I, I, I, I,
    };
    (void)state;
    check_case(5, 1, 7, 5, in, keep6);   /* 5 px removed, 6 px = max_size + 1 kept */
    check_case(6, 1, 7, 5, in, none);    /* both at most 6 */
    check_case(4, 1, 7, 5, in, in);      /* both above 4 */
    check_case(5, 0, 7, 5, in, none);    /* diff 0: the bar falls apart into 1-px blobs */
}

static void test_speckle_diagonal_not_connected(void **state)
{
    static const int16_t in[9] = {
        64, I,  I,
        I,  64, I,
        I,  I,  64,
    };
    static const int16_t want[9] = { I, I, I, I, I, I, I, I, I };
    static const int16_t row[9] = {
        64, 64, 64,
        I,  I,  I,
        I,  I,  I,
    };
    (void)state;
    check_case(1, 100, 3, 3, in, want);   /* three blobs of 1 (diagonals would make one of 3) */
    check_case(2, 100, 3, 3, row, row);   /* an edge-connected row of 3 stays */
}

static void test_speckle_invalid_separates(void **state)
{
    /* 7 px in a row split by an invalid pixel into 3 + 3; other negative
     * values (-1, -32768) are invalid too and are never rewritten */
    static const int16_t in[7] = { 80, 80, 80, -1, 80, 80, 80 };
    static const int16_t want[7] = { I, I, I, -1, I, I, I };
    static const int16_t in2[7] = { 80, 80, 80, -32768, 80, 80, 80 };
    static const int16_t want2[7] = { I, I, I, -32768, I, I, I };
    static const int16_t joined[7] = { 80, 80, 80, 80, 80, 80, 80 };
    (void)state;
    check_case(3, 16, 7, 1, in, want);
    check_case(3, 16, 7, 1, in2, want2);
    check_case(3, 16, 7, 1, joined, joined);
    check_case(3, 16, 1, 7, in, want);     /* the same in a column */
}

static void test_speckle_max_diff_boundary(void **state)
{
    static const int16_t pair[2] = { 100, 132 };     /* differ by exactly 32 */
    static const int16_t gone[2] = { I, I };
    static const int16_t chain[4] = { 0, 16, 32, 48 };   /* ends differ by 48 */
    static const int16_t chain_gone[4] = { I, I, I, I };
    (void)state;
    check_case(1, 32, 2, 1, pair, pair);   /* one blob of 2 > 1 */
    check_case(1, 31, 2, 1, pair, gone);   /* two blobs of 1 */
    check_case(1, 32, 1, 2, pair, pair);
    check_case(1, 31, 1, 2, pair, gone);
    check_case(3, 16, 4, 1, chain, chain); /* blobs are connected components: 4 px */
    check_case(3, 15, 4, 1, chain, chain_gone);
    check_case(1, 65535, 2, 1, (const int16_t[2]){ 0, 32767 }, (const int16_t[2]){ 0, 32767 });
}

/* A large blob reached in several partial fills: a comb whose teeth hang
 * from the bottom row, each tooth taller than max_size but the raster scan
 * meets every tooth's top first; and a U whose arms meet below. */
static void test_speckle_partial_fills(void **state)
{
    int x, y, w = 11, h = 9, n = w * h;
    int16_t in[99], want[99];
    (void)state;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            in[y * w + x] = (int16_t)((y == h - 1 || x % 2 == 0) ? 500 + 4 * y : I);
    check_case(4, 4, w, h, in, in);                  /* one blob of 6*9 + 5 = 59 px */
    check_case(58, 4, w, h, in, in);
    for (x = 0; x < n; x++)
        want[x] = I;
    check_case(59, 4, w, h, in, want);
    /* 3 px step at the bottom row cuts every tooth off: teeth of 8 px */
    for (x = 0; x < w; x++)
        in[(h - 1) * w + x] = (int16_t)(1000 + 16 * x);
    memcpy(want, in, sizeof want);
    for (y = 0; y < h - 1; y++)
        for (x = 0; x < w; x += 2)
            want[y * w + x] = I;
    for (x = 0; x < w; x++)
        want[(h - 1) * w + x] = I;                   /* the bottom row: 11 blobs of 1 */
    check_case(8, 4, w, h, in, want);
    for (y = 0; y < h - 1; y++)
        for (x = 0; x < w; x += 2)
            want[y * w + x] = in[y * w + x];
    check_case(7, 4, w, h, in, want);                /* teeth of 8 > 7 stay */
}

/* ---- against the twin ------------------------------------------------------------ */

static void test_speckle_matches_ref_random(void **state)
{
    static const int sizes[] = { 0, 1, 2, 5, 20, 100, 400, K_SPECKLE_MAX_SIZE };
    static const int diffs[] = { 0, 1, 8, 16, 32, 200 };
    uint32_t seed;
    size_t a, b;
    int removed_total = 0;
    (void)state;
    for (seed = 1; seed <= 6; seed++) {
        int w = seed % 2 ? 320 : 97, h = seed % 3 ? 240 : 61, n = w * h;
        lrv_test_speckle_map(orig, w, h, seed);
        for (a = 0; a < sizeof sizes / sizeof sizes[0]; a++)
            for (b = 0; b < sizeof diffs / sizeof diffs[0]; b++) {
                int i, removed = 0;
                memcpy(m, orig, (size_t)n * sizeof m[0]);
                memcpy(m2, orig, (size_t)n * sizeof m[0]);
                run(sizes[a], diffs[b], w, h, m);
                run_ref(sizes[a], diffs[b], w, h, m2);
                assert_memory_equal(m, m2, (size_t)n * sizeof m[0]);
                for (i = 0; i < n; i++) {
                    assert_true(m[i] == orig[i] || (orig[i] >= 0 && m[i] == K_DISP_INVALID));
                    removed += m[i] != orig[i];
                }
                removed_total += removed;
                if (sizes[a] == 0)
                    assert_int_equal(removed, 0);
            }
    }
    assert_true(removed_total > 0);
}

/* ---- golden hash ------------------------------------------------------------------ */

/* lrv_test_speckle_map(320x240, seed 2026), max_size 50, max_diff 16: the output's
 * FNV-1a hash and the number of pixels it
 * invalidates are the same on x86-64, aarch64 and i686, and equal
 * cv::filterSpeckles' (tests/test_host_speckle.c checks the same values). */
static void test_speckle_golden_hash(void **state)
{
    const int w = 320, h = 240, n = w * h;
    int i, removed = 0;
    uint32_t hsh;
    (void)state;
    lrv_test_speckle_map(orig, w, h, 2026u);
    memcpy(m, orig, sizeof m[0] * (size_t)n);
    run(50, 16, w, h, m);
    for (i = 0; i < n; i++)
        removed += m[i] != orig[i];
    hsh = lrv_test_fnv1a_s16(m, (size_t)n);
    print_message("# golden map: %d pixels invalidated, hash 0x%08x\n", removed, hsh);
    assert_int_equal(removed, SPECKLE_GOLDEN_REMOVED);
    assert_int_equal(hsh, SPECKLE_GOLDEN_HASH);
}

/* ---- errors, scratch, heap ------------------------------------------------------ */

/* LRV_ERR_ARG, then LRV_ERR_SIZE; the map untouched by every failed call. */
static void test_speckle_bad_args(void **state)
{
    k_speckle_params_t p = { 10, 16 };
    int16_t one[4] = { 5, 5, 5, 5 };
    const k_dims_t d = dims(2, 2);
    k_ctx_t c;
    (void)state;
    assert_int_equal(k_speckle_s16_get_buffer_size(&p, dims(512, 384)), 212996u);
    assert_int_equal(k_speckle_s16_get_buffer_size(&p, dims(160, 120)), 35588u);
    assert_int_equal(k_speckle_s16_get_buffer_size(&p, dims(3, 3)), 9u + 4u + 36u);
    assert_int_equal(K_SPECKLE_S16_BUFFER_SIZE(512, 384), 212996u);
    assert_int_equal(k_speckle_s16_get_buffer_size(NULL, dims(8, 8)), 0u);
    assert_int_equal(k_speckle_s16_get_buffer_size(&p, dims(0, 8)), 0u);
    assert_int_equal(k_speckle_s16_get_buffer_size(&p, dims(8, K_SPECKLE_MAX_DIM + 1)), 0u);
    /* ARG: NULL pointers, a scratch over the map */
    assert_int_equal(k_speckle_s16(NULL, &p, d, one), LRV_ERR_ARG);
    assert_int_equal(k_speckle_s16(&ctx, NULL, d, one), LRV_ERR_ARG);
    assert_int_equal(k_speckle_s16(&ctx, &p, d, NULL), LRV_ERR_ARG);
    c = with(&ctx, NULL, sizeof scratch);
    assert_int_equal(k_speckle_s16(&c, &p, d, one), LRV_ERR_ARG);
    assert_int_equal(k_speckle_s16_ref(&c, &p, d, one), LRV_ERR_ARG);
    c = with(&ctx, m, sizeof m);
    assert_int_equal(k_speckle_s16(&c, &p, dims(320, 240), m + 1000), LRV_ERR_ARG);
    assert_int_equal(k_speckle_s16_ref(&c, &p, dims(2, 2), m + 1000), LRV_ERR_ARG);
    /* SIZE: dimensions, then the scratch */
    assert_int_equal(k_speckle_s16(&ctx, &p, dims(0, 2), one), LRV_ERR_SIZE);
    assert_int_equal(k_speckle_s16(&ctx, &p, dims(2, -1), one), LRV_ERR_SIZE);
    assert_int_equal(k_speckle_s16(&ctx, &p, dims(K_SPECKLE_MAX_DIM + 1, 1), one), LRV_ERR_SIZE);
    c = with(&ctx, scratch, K_SPECKLE_S16_BUFFER_SIZE(2, 2) - 1);
    assert_int_equal(k_speckle_s16(&c, &p, d, one), LRV_ERR_SIZE);
    c = with(&ref_ctx, ref_scratch, K_SPECKLE_S16_REF_BUFFER_SIZE(2, 2) - 1);
    assert_int_equal(k_speckle_s16_ref(&c, &p, d, one), LRV_ERR_SIZE);
    /* untouched by every failed call: a 4 px blob at max_size 10 would go */
    assert_int_equal(one[0], 5);
    assert_int_equal(one[3], 5);
    c = with(&ctx, scratch, K_SPECKLE_S16_BUFFER_SIZE(2, 2));
    assert_int_equal(k_speckle_s16(&c, &p, d, one), LRV_OK);
    assert_int_equal(one[0], K_DISP_INVALID);
    assert_int_equal(one[3], K_DISP_INVALID);
}

/* LRV_ERR_RANGE; several faults give the first kind in the order ARG,
 * SIZE, RANGE. */
static void test_speckle_bad_args_range(void **state)
{
    k_speckle_params_t p = { 10, 16 }, q;
    int16_t one[4] = { 5, 5, 5, 5 };
    const k_dims_t d = dims(2, 2);
    k_ctx_t c = ctx;
    (void)state;
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_speckle_s16(&c, &p, d, one), LRV_ERR_RANGE);
    q = p; q.max_size = -1;
    assert_int_equal(k_speckle_s16(&ctx, &q, d, one), LRV_ERR_RANGE);
    assert_int_equal(k_speckle_s16_get_buffer_size(&q, d), 0u);
    q = p; q.max_size = K_SPECKLE_MAX_SIZE + 1;
    assert_int_equal(k_speckle_s16(&ctx, &q, d, one), LRV_ERR_RANGE);
    assert_int_equal(k_speckle_s16_ref(&ref_ctx, &q, d, one), LRV_ERR_RANGE);
    q = p; q.max_diff_q11_4 = -1;
    assert_int_equal(k_speckle_s16(&ctx, &q, d, one), LRV_ERR_RANGE);
    q = p; q.max_diff_q11_4 = 65536;
    assert_int_equal(k_speckle_s16(&ctx, &q, d, one), LRV_ERR_RANGE);
    /* several faults: ARG before SIZE before RANGE */
    q = p; q.max_size = -1;
    assert_int_equal(k_speckle_s16(&ctx, &q, dims(0, 2), one), LRV_ERR_SIZE);
    c = with(&ctx, scratch, 1);
    assert_int_equal(k_speckle_s16(&c, &q, d, one), LRV_ERR_SIZE);
    assert_int_equal(k_speckle_s16(&ctx, &q, dims(0, 2), NULL), LRV_ERR_ARG);
    assert_int_equal(one[0], 5);
    assert_int_equal(one[3], 5);
}

/* Any scratch alignment; exactly K_SPECKLE_S16_BUFFER_SIZE is enough; no heap. */
static void test_speckle_unaligned_no_heap(void **state)
{
    const int w = 320, h = 240, n = w * h;
    size_t off;
    (void)state;
    lrv_test_speckle_map(orig, w, h, 77u);
    memcpy(m2, orig, sizeof m2[0] * (size_t)n);
    run_ref(30, 16, w, h, m2);
    for (off = 0; off < 4; off++) {
        k_speckle_params_t p = { 30, 16 };
        const k_ctx_t c = with(&ctx, scratch + off, K_SPECKLE_S16_BUFFER_SIZE(w, h));
        memcpy(m, orig, sizeof m[0] * (size_t)n);
        lrv_heap_guard_arm();
        assert_int_equal(k_speckle_s16(&c, &p, dims(w, h), m), LRV_OK);
        assert_int_equal(lrv_heap_guard_disarm(), 0);
        assert_memory_equal(m, m2, (size_t)n * sizeof m[0]);
    }
}

/* The suite's contexts, over scratch and ref_scratch. */
static int setup(void **state)
{
    (void)state;
    return k_ctx_init(&ctx, scratch, sizeof scratch) == LRV_OK &&
           k_ctx_init(&ref_ctx, ref_scratch, sizeof ref_scratch) == LRV_OK ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_speckle_single_pixel),
        cmocka_unit_test(test_speckle_size_boundary),
        cmocka_unit_test(test_speckle_diagonal_not_connected),
        cmocka_unit_test(test_speckle_invalid_separates),
        cmocka_unit_test(test_speckle_max_diff_boundary),
        cmocka_unit_test(test_speckle_partial_fills),
        cmocka_unit_test(test_speckle_matches_ref_random),
        cmocka_unit_test(test_speckle_golden_hash),
        cmocka_unit_test(test_speckle_bad_args),
        cmocka_unit_test(test_speckle_bad_args_range),
        cmocka_unit_test(test_speckle_unaligned_no_heap),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
