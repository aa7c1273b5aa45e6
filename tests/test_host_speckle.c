/* test_host_speckle.c - k_speckle_s16 against cv::filterSpeckles (host only:
 * OpenCV).  The maps are test_speckle.c's random maps (the generator is
 * repeated here): blobs of every size, only -16 as the invalid value, so
 * OpenCV's "pixels != newVal" and lrv's "pixels >= 0" are the same set and
 * the outputs must be equal, byte for byte.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "cv/lrv_cv_speckle_ref.h"
#include "k_speckle_s16.h"
#include "lrv_test_maps.h"

#define MAX_W 640
#define MAX_H 480
#define MAX_N (MAX_W * MAX_H)

static int16_t orig[MAX_N], m[MAX_N], cvm[MAX_N];
static uint8_t scratch[K_SPECKLE_S16_BUFFER_SIZE(MAX_W, MAX_H)];
static k_ctx_t ctx;                        /* over scratch, made by setup() */

#define SPECKLE_GOLDEN_REMOVED 7189
#define SPECKLE_GOLDEN_HASH 0x802f7a1du

/* test_speckle.c's golden values */
#define SPECKLE_GOLDEN_REMOVED 7189
#define SPECKLE_GOLDEN_HASH 0x802f7a1du

static int compare(int w, int h, int max_size, int max_diff)
{
    k_speckle_params_t p;
    const k_dims_t d = { w, h };
    int i, n = w * h, removed = 0;
    p.max_size = max_size;
    p.max_diff_q11_4 = max_diff;
    memcpy(m, orig, sizeof m[0] * (size_t)n);
    memcpy(cvm, orig, sizeof m[0] * (size_t)n);
    assert_int_equal(k_speckle_s16(&ctx, &p, d, m), LRV_OK);
    assert_int_equal(lrv_cv_filter_speckles_s16(cvm, w, h, K_DISP_INVALID, max_size, max_diff), LRV_OK);
    assert_memory_equal(m, cvm, sizeof m[0] * (size_t)n);
    for (i = 0; i < n; i++)
        removed += m[i] != orig[i];
    return removed;
}

static void test_host_speckle_equals_opencv(void **state)
{
    static const int sizes[] = { 1, 2, 5, 20, 50, 100, 200, 1000, K_SPECKLE_MAX_SIZE };
    static const int diffs[] = { 0, 1, 8, 16, 32, 200 };
    static const int dims[][2] = { { 640, 480 }, { 512, 384 }, { 160, 120 }, { 37, 301 }, { 1, 50 }, { 50, 1 } };
    uint32_t seed;
    size_t a, b, k;
    long total = 0, cases = 0;
    (void)state;
    for (k = 0; k < sizeof dims / sizeof dims[0]; k++)
        for (seed = 1; seed <= 3; seed++) {
            lrv_test_speckle_map(orig, dims[k][0], dims[k][1], seed + 100u * (uint32_t)k);
            for (a = 0; a < sizeof sizes / sizeof sizes[0]; a++)
                for (b = 0; b < sizeof diffs / sizeof diffs[0]; b++) {
                    total += compare(dims[k][0], dims[k][1], sizes[a], diffs[b]);
                    cases++;
                }
        }
    print_message("# %ld maps equal to cv::filterSpeckles, %ld pixels invalidated in all\n", cases, total);
    assert_true(total > 0);
}

/* test_speckle.c's golden map: OpenCV gives the same hash. */
static void test_host_speckle_golden_is_opencv(void **state)
{
    const int w = 320, h = 240, n = w * h;
    int i, removed = 0;
    (void)state;
    lrv_test_speckle_map(orig, w, h, 2026u);
    memcpy(cvm, orig, sizeof cvm[0] * (size_t)n);
    assert_int_equal(lrv_cv_filter_speckles_s16(cvm, w, h, K_DISP_INVALID, 50, 16), LRV_OK);
    for (i = 0; i < n; i++)
        removed += cvm[i] != orig[i];
    assert_int_equal(removed, SPECKLE_GOLDEN_REMOVED);
    assert_int_equal(lrv_test_fnv1a_s16(cvm, (size_t)n), SPECKLE_GOLDEN_HASH);
    assert_int_equal(compare(w, h, 50, 16), SPECKLE_GOLDEN_REMOVED);
}

/* A whole map of one value is one blob; a map of all-distinct values is all speckles. */
static void test_host_speckle_extremes(void **state)
{
    int i, n = 512 * 384;
    (void)state;
    for (i = 0; i < n; i++)
        orig[i] = 321;
    assert_int_equal(compare(512, 384, K_SPECKLE_MAX_SIZE, 0), 0);
    for (i = 0; i < n; i++)
        orig[i] = (int16_t)((i % 2) * 100 + (i / 512 % 2) * 300);   /* 4 values, neighbours differ >= 100 */
    assert_int_equal(compare(512, 384, 1, 99), n);
    assert_int_equal(compare(512, 384, 1, 100), 0);
}

static void test_host_speckle_shim_args(void **state)
{
    (void)state;
    assert_int_equal(lrv_cv_filter_speckles_s16(NULL, 4, 4, -16, 10, 16), LRV_ERR_ARG);
    assert_int_equal(lrv_cv_filter_speckles_s16(m, 0, 4, -16, 10, 16), LRV_ERR_ARG);
}

static int setup(void **state)
{
    (void)state;
    return k_ctx_init(&ctx, scratch, sizeof scratch) == LRV_OK ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_host_speckle_equals_opencv),
        cmocka_unit_test(test_host_speckle_golden_is_opencv),
        cmocka_unit_test(test_host_speckle_extremes),
        cmocka_unit_test(test_host_speckle_shim_args),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
