/* test_convfeat_paths.c - every SIMD path of k_convfeat_s16
 * (k_convfeat_s16_paths.h) gives exactly the portable C's features: random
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
#include "k_convfeat_s16_paths.h"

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

static uint32_t rng;
static uint32_t rnd32(void)
{
    uint32_t x = rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return rng = x;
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

static int n_simd_paths(void)
{
    int n = 0;
    for (int pa = K_CONVFEAT_PATH_PORTABLE + 1; pa < K_CONVFEAT_PATH_COUNT; pa++)
        n += k_convfeat_path_available((k_convfeat_path_t)pa);
    return n;
}

/* Features of every path against the portable ones at width row_w. */
static void compare_paths(int row_w, int it)
{
    int n0 = 0, n1 = 0;
    const size_t bytes = (size_t)K_CONVFEAT_N_OUT(row_w) * NF * sizeof feat0[0];
    assert_int_equal(k_convfeat_s16_path(K_CONVFEAT_PATH_PORTABLE, &qw, row_w, yuv, scratch, sizeof scratch,
                                         feat0, &n0), LRV_OK);
    assert_int_equal(n0, K_CONVFEAT_N_OUT(row_w));
    for (int pa = K_CONVFEAT_PATH_AUTO; pa < K_CONVFEAT_PATH_COUNT; pa++) {
        if (!k_convfeat_path_available((k_convfeat_path_t)pa)) continue;
        memset(feat1, 0x5a, sizeof feat1);
        memset(scratch, 0xa5, sizeof scratch);
        assert_int_equal(k_convfeat_s16_path((k_convfeat_path_t)pa, &qw, row_w, yuv, scratch, sizeof scratch,
                                             feat1, &n1), LRV_OK);
        assert_int_equal(n1, n0);
        if (memcmp(feat0, feat1, bytes) != 0) {
            for (size_t i = 0; i < bytes / sizeof feat0[0]; i++)
                if (feat0[i] != feat1[i])
                    fail_msg("path %d, width %d (case %d): window %d feature %d = %d, portable %d", pa, row_w, it,
                             (int)(i / NF), (int)(i % NF), feat1[i], feat0[i]);
        }
        /* nothing written past the last window */
        for (size_t i = bytes / sizeof feat0[0]; i < MAX_NOUT * NF; i++)
            if (feat1[i] != 0x5a5a) fail_msg("path %d, width %d: wrote past the end", pa, row_w);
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
        for (int pa = K_CONVFEAT_PATH_AUTO; pa < K_CONVFEAT_PATH_COUNT; pa++) {
            int n = 0;
            if (!k_convfeat_path_available((k_convfeat_path_t)pa)) continue;
            assert_int_equal(k_convfeat_s16_path((k_convfeat_path_t)pa, &qw, row_w, yuv, scratch, sizeof scratch,
                                                 feat1, &n), LRV_OK);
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
    print_message("# %d SIMD path(s) here (auto: %d)\n", n_simd_paths(), (int)k_convfeat_path_auto());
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

static void test_convfeat_paths_bad_path(void **state)
{
    int n = 7;
    (void)state;
    memset(&qw, 0, sizeof qw);
    qw.w1_frac = 8;
    assert_int_equal(k_convfeat_path_available(K_CONVFEAT_PATH_PORTABLE), 1);
    assert_int_equal(k_convfeat_path_available(K_CONVFEAT_PATH_COUNT), 0);
#if defined(__x86_64__)
    assert_int_equal(k_convfeat_path_available(K_CONVFEAT_PATH_SSE2), 1);
#endif
#if defined(__aarch64__)
    assert_int_equal(k_convfeat_path_available(K_CONVFEAT_PATH_NEON), 1);
#else
    assert_int_equal(k_convfeat_path_available(K_CONVFEAT_PATH_NEON), 0);
#endif
    assert_int_equal(k_convfeat_s16_path(K_CONVFEAT_PATH_COUNT, &qw, 100, yuv, scratch, sizeof scratch, feat1, &n),
                     LRV_ERR_STATE);
    assert_int_equal(n, 0);
    for (int pa = K_CONVFEAT_PATH_AUTO; pa < K_CONVFEAT_PATH_COUNT; pa++)
        if (!k_convfeat_path_available((k_convfeat_path_t)pa))
            assert_int_equal(k_convfeat_s16_path((k_convfeat_path_t)pa, &qw, 100, yuv, scratch, sizeof scratch,
                                                 feat1, &n), LRV_ERR_STATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_convfeat_paths_hand),
        cmocka_unit_test(test_convfeat_paths_random),
        cmocka_unit_test(test_convfeat_paths_saturation_and_ties),
        cmocka_unit_test(test_convfeat_paths_bad_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
