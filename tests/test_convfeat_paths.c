/* test_convfeat_paths.c - every SIMD path of k_convfeat_s16
 * (k_convfeat_s16_internal.h) gives exactly the portable C's features, and
 * the kernel has every path it is expected to have here (SSE2 and AVX2 on
 * x86, NEON on aarch64: the test fails when the build and CPU offer one of
 * them and K_CONVFEAT_S16_PATHS lacks it).  Random
 * weights over the whole int8 range, both fraction extremes (shift 0 and
 * the largest), biases up to +-2^30, inputs over the whole int16 range and
 * in the pyramid's range, every width class (rows narrower than one SIMD
 * block, exact multiples of 8 and 16, one past, the widest pyramid row),
 * plus a hand-computed case that pins the portable path so the comparison
 * cannot pass with every path equally wrong.  The portable path is checked
 * against an independent model and golden hashes in test_convfeat.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "k_convfeat_s16.h"
#include "lrv_kernel.h"
#include "lrv_test_paths.h"

#define NF K_CONVFEAT_FEATURES
#define NK K_CONVFEAT_KERNELS2
#define MAXW 600
#define PLANE_LEN(w) ((size_t)K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * (size_t)(w))
#define MAX_NOUT K_CONVFEAT_N_OUT(MAXW)

/* static: qemu-i386 stacks are small */
static k_convfeat_weights_t qw;
static int16_t yuv[PLANE_LEN(MAXW)];
static int16_t feat0[MAX_NOUT * NF], feat1[MAX_NOUT * NF];
static int16_t scratch[K_CONVFEAT_S16_BUFFER_SIZE(MAXW) / 2];
static k_ctx_t g_ctx;                     /* over scratch, made in main */
static lrv_path_t g_paths[LRV_PATH_COUNT]; /* the paths compared, portable first */
static int g_npaths;

#define DIMS(w) ((k_dims_t){ (w), K_CONVFEAT_IN_H })

static uint32_t rng;
static uint32_t rnd32(void)
{
    return lrv_test_xorshift32(&rng);
}

static int32_t rnd_int(int32_t lo, int32_t hi)
{
    const uint32_t span = (uint32_t)((int64_t)hi - (int64_t)lo + 1);
    return (int32_t)((int64_t)lo + (int64_t)(rnd32() % span));
}

static void random_weights(k_convfeat_weights_t *w, int lo, int hi, int32_t bias_mag, int f1, int f2)
{
    for (int m = 0; m < K_CONVFEAT_MAPS1; m++) {
        for (int i = 0; i < K_CONVFEAT_K1_H; i++)
            for (int j = 0; j < K_CONVFEAT_K1_W; j++) w->w1[m][i][j] = (int8_t)rnd_int(lo, hi);
        w->b1[m] = rnd_int(-bias_mag, bias_mag);
    }
    for (int t = 0; t < NK; t++)
        for (int i = 0; i < K_CONVFEAT_K2_H; i++)
            for (int j = 0; j < K_CONVFEAT_K2_W; j++) w->w2[t][i][j] = (int8_t)rnd_int(lo, hi);
    for (int o = 0; o < NF; o++) w->b2[o] = rnd_int(-bias_mag, bias_mag);
    w->w1_frac = f1;
    w->w2_frac = f2;
}

/* The paths this kernel must have on this architecture. */
static int expected(lrv_path_t p)
{
    return lrv_test_path_expected(LRV_PATH_BIT(LRV_PATH_SSE2) | LRV_PATH_BIT(LRV_PATH_AVX2),
                                  LRV_PATH_BIT(LRV_PATH_NEON), p);
}

/* ctx on path p (offered here). */
static k_ctx_t ctx_on(lrv_path_t p)
{
    k_ctx_t c;
    assert_true(lrv_test_ctx_on(&g_ctx, p, &c));
    return c;
}

/* Features of every path against the portable ones at width row_w. */
static void compare_paths(int row_w, int it)
{
    int32_t n0 = 0, n1 = 0;
    const size_t bytes = (size_t)K_CONVFEAT_N_OUT(row_w) * NF * sizeof feat0[0];
    const k_ctx_t c0 = ctx_on(LRV_PATH_PORTABLE);
    assert_int_equal(k_convfeat_s16(&c0, &qw, DIMS(row_w), yuv, feat0, &n0), LRV_OK);
    assert_int_equal(n0, K_CONVFEAT_N_OUT(row_w));
    for (int k = 1; k < g_npaths; k++) {
        const k_ctx_t c = ctx_on(g_paths[k]);
        memset(feat1, 0x5a, sizeof feat1);
        memset(scratch, 0xa5, sizeof scratch);
        assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(row_w), yuv, feat1, &n1), LRV_OK);
        assert_int_equal(n1, n0);
        if (memcmp(feat0, feat1, bytes) != 0) {
            for (size_t i = 0; i < bytes / sizeof feat0[0]; i++)
                if (feat0[i] != feat1[i])
                    fail_msg("path %s, width %d (case %d): window %d feature %d = %d, portable %d",
                             lrv_path_name(g_paths[k]), row_w, it, (int)(i / NF), (int)(i % NF), feat1[i],
                             feat0[i]);
        }
        /* nothing written past the last window */
        for (size_t i = bytes / sizeof feat0[0]; i < MAX_NOUT * NF; i++)
            if (feat1[i] != 0x5a5a) fail_msg("path %s, width %d: wrote past the end", lrv_path_name(g_paths[k]), row_w);
    }
}

/* Constant Y = 1.0, U = V = 0; Y maps' taps all +1 (U, V maps' all 0),
 * w1_frac 4 (shift 0), no biases: each Y map's layer-1 sum is 42 * 1024 =
 * 43008 -> clamped to 16384, U and V maps 0.  Layer 2 taps +1 (outputs
 * 0..49, Y), -1 (50..74, U), +1 (75..99, V), w2_frac 0, b2 = 7 for V
 * outputs: Y outputs 4 kernels x 30 x 16384 -> 16384, U outputs 0, V
 * outputs 7.  Every window, every path. */
static void test_convfeat_paths_hand(void **state)
{
    static const int ws[] = { 25, 45, 89, 512 };
    (void)state;
    memset(&qw, 0, sizeof qw);
    qw.w1_frac = 4;
    qw.w2_frac = 0;
    for (int m = 0; m < 8; m++)
        for (int i = 0; i < K_CONVFEAT_K1_H; i++)
            for (int j = 0; j < K_CONVFEAT_K1_W; j++) qw.w1[m][i][j] = 1;
    for (int t = 0; t < NK; t++) {
        const int o = k_convfeat_table[t][1];
        for (int i = 0; i < K_CONVFEAT_K2_H; i++)
            for (int j = 0; j < K_CONVFEAT_K2_W; j++) qw.w2[t][i][j] = (int8_t)(o >= 50 && o < 75 ? -1 : 1);
    }
    for (int o = 75; o < NF; o++) qw.b2[o] = 7;
    for (size_t s = 0; s < sizeof ws / sizeof ws[0]; s++) {
        const int row_w = ws[s];
        for (size_t i = 0; i < PLANE_LEN(row_w); i++) yuv[i] = (int16_t)(i < (size_t)12 * (size_t)row_w ? 1024 : 0);
        for (int q = 0; q < g_npaths; q++) {
            int32_t n = 0;
            const k_ctx_t c = ctx_on(g_paths[q]);
            assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(row_w), yuv, feat1, &n), LRV_OK);
            assert_int_equal(n, K_CONVFEAT_N_OUT(row_w));
            for (int k = 0; k < n; k++)
                for (int o = 0; o < NF; o++)
                    assert_int_equal(feat1[k * NF + o], o < 50 ? 16384 : o < 75 ? 0 : 7);
        }
    }
}

static void test_convfeat_paths_random(void **state)
{
    /* n = 1, 3, 7, 8, 9, 15, 16, 17, ...; nl1 = 20, 24, 32, 48, 64, ... */
    static const int ws[] = { 25, 26, 29, 33, 41, 45, 49, 53, 64, 69, 81, 85, 89, 93, 100, 133, 137,
                              200, 256, 301, 389, 480, 500, 511, 512, 600 };
    (void)state;
    rng = 0x2468aceu;
    for (int it = 0; it < 120; it++) {
        const int row_w = ws[it % (int)(sizeof ws / sizeof ws[0])];
        switch (it % 4) {
        case 0: random_weights(&qw, -128, 127, INT32_C(1) << 30, 4, 0); break;      /* shifts 0 */
        case 1: random_weights(&qw, -128, 127, INT32_C(1) << 30, 15, 15); break;    /* shifts 11, 15 */
        case 2: random_weights(&qw, -60, 60, INT32_C(1) << 22, 9, 10); break;
        default: random_weights(&qw, -8, 8, 1 << 12, rnd_int(4, 15), rnd_int(0, 15)); break;
        }
        for (size_t i = 0; i < PLANE_LEN(row_w); i++)
            yuv[i] = (int16_t)(it % 3 == 0 ? rnd_int(-32768, 32767) : rnd_int(-2000, 3000));
        compare_paths(row_w, it);
    }
}

/* Saturation: every layer-1 and layer-2 sum far past +-1, both signs, and
 * exact ties of the rounding (inputs and weights that make acc an odd
 * multiple of 2^(shift - 1)). */
static void test_convfeat_paths_saturation_and_ties(void **state)
{
    (void)state;
    rng = 0x13579bdu;
    for (int it = 0; it < 24; it++) {
        const int row_w = 25 + 23 * it;
        random_weights(&qw, it % 2 ? 100 : -128, it % 2 ? 127 : -100, INT32_C(1) << 30, 4 + it % 12, it % 16);
        for (size_t i = 0; i < PLANE_LEN(row_w); i++)
            yuv[i] = (int16_t)(it % 3 == 2 ? (rnd_int(0, 1) ? 32767 : -32768) : rnd_int(-64, 64) * 16);
        if (it % 3 == 1)   /* small values: many ties at the rounding */
            for (int m = 0; m < K_CONVFEAT_MAPS1; m++) qw.b1[m] = rnd_int(-3, 3) * (INT32_C(1) << (qw.w1_frac - 4));
        compare_paths(row_w, it);
    }
}

/* K_CONVFEAT_S16_PATHS is what this architecture's build must have, every
 * path offered here that the kernel is expected to have is in it, and a
 * path outside lrv_path_t is a RANGE error with the outputs untouched. */
static void test_convfeat_paths_offered(void **state)
{
    char names[64] = "";
    int32_t n = 7;
    k_ctx_t c = g_ctx;
    (void)state;
    assert_true((K_CONVFEAT_S16_PATHS & LRV_PATH_BIT(LRV_PATH_PORTABLE)) != 0);
    for (int p = 0; p < LRV_PATH_COUNT; p++) {
        const int in_mask = (K_CONVFEAT_S16_PATHS & LRV_PATH_BIT(p)) != 0;
        if (p != LRV_PATH_PORTABLE && in_mask != expected((lrv_path_t)p))
            fail_msg("K_CONVFEAT_S16_PATHS: %s %s", lrv_path_name((lrv_path_t)p), in_mask ? "unexpected" : "missing");
        if (lrv_path_offered((lrv_path_t)p) && expected((lrv_path_t)p))
            assert_true(in_mask);
    }
    for (int k = 0; k < g_npaths; k++) {
        strcat(names, k ? ", " : "");
        strcat(names, lrv_path_name(g_paths[k]));
    }
    print_message("# k_convfeat_s16 paths compared here: %s%s\n", names,
                  g_npaths == 1 ? " (only the portable C is offered: no SIMD path compared)" : "");
    memset(&qw, 0, sizeof qw);
    qw.w1_frac = 8;
    memset(feat1, 0x5a, sizeof feat1);
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(100), yuv, feat1, &n), LRV_ERR_RANGE);
    assert_int_equal(n, 7);
    assert_int_equal((uint16_t)feat1[0], 0x5a5au);
}

int main(void)
{
    if (k_ctx_init(&g_ctx, scratch, sizeof scratch) != LRV_OK)
        return 1;
    for (int p = 0; p < LRV_PATH_COUNT; p++)
        if (lrv_path_offered((lrv_path_t)p) && (K_CONVFEAT_S16_PATHS & LRV_PATH_BIT(p)) != 0)
            g_paths[g_npaths++] = (lrv_path_t)p;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_convfeat_paths_offered),
        cmocka_unit_test(test_convfeat_paths_hand),
        cmocka_unit_test(test_convfeat_paths_random),
        cmocka_unit_test(test_convfeat_paths_saturation_and_ties),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
