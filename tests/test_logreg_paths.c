/* test_logreg_paths.c - every SIMD path of k_logreg_s16 (k_logreg_s16_paths.h)
 * gives exactly the portable C's output: forward probabilities, the SGD
 * step's p and every updated weight and bias, over long random training
 * runs, full-range int32 weights and int16 features, the extreme targets,
 * learning rates and decays, the clamp, w0 aliasing w, and the lanes whose
 * w - w0 overflows int32 (the fallback).  The portable path itself is
 * checked against golden values and an independent model in test_logreg.c;
 * here a hand-worked step pins it too, so the comparison cannot pass with
 * every path equally wrong. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "k_logreg_s16.h"
#include "k_logreg_s16_paths.h"

#define NC K_LOGREG_CLASSES
#define NF K_LOGREG_FEATURES
#define WMAX K_LOGREG_W_MAX

static uint32_t g_rng;
static uint32_t rnd(void)
{
    uint32_t x = g_rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return g_rng = x;
}

static int32_t rnd_s32(void)
{
    return (int32_t)(rnd() ^ (rnd() << 16));
}

/* A value of a few kinds: small, near the clamp, the int32 extremes, any. */
static int32_t rnd_weight(void)
{
    switch (rnd() % 8u) {
    case 0: return WMAX;
    case 1: return -WMAX;
    case 2: return WMAX - (int32_t)(rnd() % 1000u);
    case 3: return (int32_t)(rnd() % 2000001u) - 1000000;
    case 4: return rnd() % 2u ? INT32_MAX : INT32_MIN;
    case 5: return rnd_s32();
    default: return (int32_t)(rnd() % (2u * (uint32_t)WMAX + 1u)) - WMAX;
    }
}

static int16_t rnd_x(void)
{
    switch (rnd() % 6u) {
    case 0: return rnd() % 2u ? INT16_MAX : INT16_MIN;
    case 1: return (int16_t)(rnd() % 16385u);
    case 2: return 0;
    default: return (int16_t)rnd();
    }
}

static uint32_t rnd_t(void)
{
    switch (rnd() % 4u) {
    case 0: return 0;
    case 1: return K_LOGREG_ONE_UQ1_16;
    default: return rnd() % (K_LOGREG_ONE_UQ1_16 + 1u);
    }
}

static int32_t rnd_rate(void)
{
    switch (rnd() % 5u) {
    case 0: return 0;
    case 1: return INT32_MAX;
    case 2: return (int32_t)(rnd() >> 1);
    default: return (int32_t)(1u << (rnd() % 31u)) + (int32_t)(rnd() % 7u);
    }
}

static void rnd_weights(k_logreg_weights_t *w, int full_range)
{
    for (int c = 0; c < NC; c++) {
        for (int j = 0; j < NF; j++)
            w->w[c][j] = full_range ? rnd_weight() : (int32_t)(rnd() % (1u << 24)) - (1 << 23);
        w->b[c] = full_range ? rnd_weight() : (int32_t)(rnd() % (1u << 24)) - (1 << 23);
    }
}

static int n_simd_paths(void)
{
    int n = 0;
    for (int pa = K_LOGREG_PATH_PORTABLE + 1; pa < K_LOGREG_PATH_COUNT; pa++)
        n += k_logreg_path_available((k_logreg_path_t)pa);
    return n;
}

/* One hand-worked step on every path: w = 0, w0 = 0, x = 0.5 (8192) in
 * every feature, target 1 for class 0 only, lr 2^-6 (2^25), no decay.
 * Forward: acc = 0, p = 32768 for every class.  Class 0: e = 32768,
 * g = 2^25 * 2^15 = 2^40, g x / 2^38 = 2^40 * 2^13 / 2^38 = 2^15 exactly,
 * so every weight becomes 32768 and the bias round(2^40 / 2^24) = 65536.
 * Classes 1..4 (t = 0): e = -32768, weights -32768, bias -65536. */
static void test_logreg_paths_hand_step(void **state)
{
    static k_logreg_weights_t w, w0;
    int16_t x[NF];
    const uint32_t t[NC] = { K_LOGREG_ONE_UQ1_16, 0, 0, 0, 0 };
    const k_logreg_sgd_t cfg = { INT32_C(1) << 25, 0 };
    (void)state;
    for (int j = 0; j < NF; j++) x[j] = 8192;
    for (int pa = K_LOGREG_PATH_AUTO; pa < K_LOGREG_PATH_COUNT; pa++) {
        uint16_t p[NC];
        if (!k_logreg_path_available((k_logreg_path_t)pa)) continue;
        memset(&w, 0, sizeof w);
        memset(&w0, 0, sizeof w0);
        assert_int_equal(k_logreg_sgd_s16_path((k_logreg_path_t)pa, &cfg, &w0, x, t, K_LOGREG_ALL_MASK, &w, p),
                         LRV_OK);
        for (int c = 0; c < NC; c++) {
            assert_int_equal(p[c], 32768);
            for (int j = 0; j < NF; j++) assert_int_equal(w.w[c][j], c == 0 ? 32768 : -32768);
            assert_int_equal(w.b[c], c == 0 ? 65536 : -65536);
        }
    }
}

/* Forward of random batches, in range and full-range weights. */
static void test_logreg_paths_forward(void **state)
{
    static k_logreg_weights_t w;
    static int16_t x[64][NF];
    static uint16_t p0[64][NC], p1[64][NC];
    (void)state;
    g_rng = 0x1234567u;
    for (int it = 0; it < 400; it++) {
        rnd_weights(&w, it % 2);
        for (int k = 0; k < 64; k++)
            for (int j = 0; j < NF; j++) x[k][j] = rnd_x();
        assert_int_equal(k_logreg_forward_batch_s16_path(K_LOGREG_PATH_PORTABLE, &w, 64, &x[0][0], &p0[0][0]),
                         LRV_OK);
        for (int pa = K_LOGREG_PATH_AUTO; pa < K_LOGREG_PATH_COUNT; pa++) {
            if (!k_logreg_path_available((k_logreg_path_t)pa)) continue;
            memset(p1, 0x5a, sizeof p1);
            assert_int_equal(k_logreg_forward_batch_s16_path((k_logreg_path_t)pa, &w, 64, &x[0][0], &p1[0][0]),
                             LRV_OK);
            if (memcmp(p0, p1, sizeof p0) != 0) fail_msg("forward: path %d differs (iteration %d)", pa, it);
        }
        /* the single-vector kernel is the AUTO path */
        for (int k = 0; k < 64; k++) {
            uint16_t q[NC];
            assert_int_equal(k_logreg_forward_s16(&w, x[k], q), LRV_OK);
            assert_memory_equal(q, p0[k], sizeof q);
        }
    }
    print_message("# %d SIMD path(s) here (auto: %d)\n", n_simd_paths(), (int)k_logreg_path_auto());
}

/* One random SGD step on every path against the portable one. */
static void one_step_all_paths(const k_logreg_sgd_t *cfg, const k_logreg_weights_t *w0_in,
                               const k_logreg_weights_t *w_in, const int16_t *x, const uint32_t *t,
                               uint8_t mask, int alias, int it)
{
    static k_logreg_weights_t w_ref, w0_ref, w_p, w0_p;
    uint16_t p_ref[NC], p_p[NC];
    w_ref = *w_in;
    w0_ref = *w0_in;
    assert_int_equal(k_logreg_sgd_s16_path(K_LOGREG_PATH_PORTABLE, cfg, alias ? &w_ref : &w0_ref, x, t, mask,
                                           &w_ref, p_ref), LRV_OK);
    for (int pa = K_LOGREG_PATH_AUTO; pa < K_LOGREG_PATH_COUNT; pa++) {
        if (!k_logreg_path_available((k_logreg_path_t)pa)) continue;
        w_p = *w_in;
        w0_p = *w0_in;
        memset(p_p, 0x5a, sizeof p_p);
        assert_int_equal(k_logreg_sgd_s16_path((k_logreg_path_t)pa, cfg, alias ? &w_p : &w0_p, x, t, mask,
                                               &w_p, p_p), LRV_OK);
        if (memcmp(p_ref, p_p, sizeof p_ref) != 0) fail_msg("sgd p: path %d differs (iteration %d)", pa, it);
        if (memcmp(&w_ref, &w_p, sizeof w_ref) != 0) {
            for (int c = 0; c < NC; c++)
                for (int j = 0; j < NF; j++)
                    if (w_ref.w[c][j] != w_p.w[c][j])
                        fail_msg("sgd: path %d, iteration %d, w[%d][%d] = %ld, portable %ld (w %ld w0 %ld x %d "
                                 "t %lu p %u lr %ld decay %ld)", pa, it, c, j, (long)w_p.w[c][j],
                                 (long)w_ref.w[c][j], (long)w_in->w[c][j], (long)w0_in->w[c][j], x[j],
                                 (unsigned long)t[c], p_ref[c], (long)cfg->lr_q0_31, (long)cfg->decay_q0_31);
            fail_msg("sgd: path %d differs in a bias (iteration %d)", pa, it);
        }
    }
}

static void test_logreg_paths_sgd_random(void **state)
{
    static k_logreg_weights_t w, w0;
    int16_t x[NF];
    uint32_t t[NC];
    (void)state;
    g_rng = 0xc0ffee1u;
    for (int it = 0; it < 6000; it++) {
        k_logreg_sgd_t cfg;
        const int full = it % 3 == 0;
        rnd_weights(&w, full);
        rnd_weights(&w0, full || it % 3 == 1);
        for (int j = 0; j < NF; j++) x[j] = rnd_x();
        for (int c = 0; c < NC; c++) t[c] = rnd_t();
        cfg.lr_q0_31 = rnd_rate();
        cfg.decay_q0_31 = rnd_rate();
        one_step_all_paths(&cfg, &w0, &w, x, t, (uint8_t)(rnd() & K_LOGREG_ALL_MASK), it % 7 == 0, it);
    }
}

/* Lanes whose w - w0 overflows int32 in a single position of a class (every
 * position: the 8-lane blocks and the 4-lane tail), and w, w0 at the int32
 * extremes, so the portable fallback and the clamps are both exercised. */
static void test_logreg_paths_sgd_overflow_lanes(void **state)
{
    static k_logreg_weights_t w, w0;
    int16_t x[NF];
    uint32_t t[NC];
    (void)state;
    g_rng = 0xbadf00du;
    for (int j = 0; j < NF; j++) {
        k_logreg_sgd_t cfg = { rnd_rate(), rnd_rate() };
        rnd_weights(&w, 0);
        rnd_weights(&w0, 0);
        for (int c = 0; c < NC; c++) {
            w.w[c][j] = c % 2 ? INT32_MAX : INT32_MIN;
            w0.w[c][j] = c % 2 ? -WMAX - 1 - (int32_t)(rnd() % 100u) : WMAX + 1 + (int32_t)(rnd() % 100u);
            t[c] = rnd_t();
        }
        for (int k = 0; k < NF; k++) x[k] = rnd_x();
        one_step_all_paths(&cfg, &w0, &w, x, t, K_LOGREG_ALL_MASK, 0, j);
    }
    /* the edges of no overflow: w = +-2^30, w0 = -+2^30 (|w - w0| = 2^31) */
    for (int j = 0; j < NF; j++) {
        k_logreg_sgd_t cfg = { INT32_MAX, INT32_MAX - (int32_t)(rnd() % 3u) };
        for (int c = 0; c < NC; c++) {
            for (int k = 0; k < NF; k++) {
                w.w[c][k] = (k + c) % 2 ? WMAX : -WMAX;
                w0.w[c][k] = -w.w[c][k] + (k == j ? (int32_t)(rnd() % 3u) - 1 : 0);
            }
            w.b[c] = WMAX;
            w0.b[c] = -WMAX;
            t[c] = c == 2 ? K_LOGREG_ONE_UQ1_16 : 0;
        }
        for (int k = 0; k < NF; k++) x[k] = k % 3 ? INT16_MIN : INT16_MAX;
        one_step_all_paths(&cfg, &w0, &w, x, t, K_LOGREG_ALL_MASK, 0, 1000 + j);
    }
}

/* A training run: every path keeps the same weights through 3000 steps of
 * one shared sequence (errors would accumulate and show). */
static void test_logreg_paths_sgd_run(void **state)
{
    static k_logreg_weights_t w_ref, w_p, w0;
    static int16_t xs[300][NF];
    static uint32_t ts[300][NC];
    static uint8_t ms[300];
    const k_logreg_sgd_t cfg = { INT32_C(1) << 26, INT32_C(1) << 16 };
    (void)state;
    g_rng = 0x5eed5u;
    rnd_weights(&w0, 0);
    for (int k = 0; k < 300; k++) {
        for (int j = 0; j < NF; j++) xs[k][j] = (int16_t)((int32_t)(rnd() % 32769u) - 16384);
        assert_int_equal(k_logreg_target((int)(rnd() % NC), rnd_t(), ts[k], &ms[k]), LRV_OK);
    }
    for (int pa = K_LOGREG_PATH_AUTO; pa < K_LOGREG_PATH_COUNT; pa++) {
        if (!k_logreg_path_available((k_logreg_path_t)pa)) continue;
        w_ref = w0;
        w_p = w0;
        for (int s = 0; s < 3000; s++) {
            uint16_t p0[NC], p1[NC];
            const int k = s % 300;
            assert_int_equal(k_logreg_sgd_s16_path(K_LOGREG_PATH_PORTABLE, &cfg, &w0, xs[k], ts[k], ms[k], &w_ref,
                                                   p0), LRV_OK);
            assert_int_equal(k_logreg_sgd_s16_path((k_logreg_path_t)pa, &cfg, &w0, xs[k], ts[k], ms[k], &w_p, p1),
                             LRV_OK);
            assert_memory_equal(p0, p1, sizeof p0);
        }
        assert_memory_equal(&w_ref, &w_p, sizeof w_ref);
        assert_memory_not_equal(&w_ref, &w0, sizeof w0);   /* it learned something */
    }
}

static void test_logreg_paths_bad_path(void **state)
{
    static k_logreg_weights_t w, w0;
    int16_t x[NF] = { 0 };
    const uint32_t t[NC] = { 0 };
    uint16_t p[NC];
    const k_logreg_sgd_t cfg = { 1, 1 };
    (void)state;
    assert_int_equal(k_logreg_path_available(K_LOGREG_PATH_PORTABLE), 1);
    assert_int_equal(k_logreg_path_available(K_LOGREG_PATH_COUNT), 0);
#if defined(__aarch64__)
    assert_int_equal(k_logreg_path_available(K_LOGREG_PATH_NEON), 1);
#else
    assert_int_equal(k_logreg_path_available(K_LOGREG_PATH_NEON), 0);
#endif
    assert_int_equal(k_logreg_sgd_s16_path(K_LOGREG_PATH_COUNT, &cfg, &w0, x, t, 1, &w, p), LRV_ERR_STATE);
    assert_int_equal(k_logreg_forward_batch_s16_path(K_LOGREG_PATH_COUNT, &w, 1, x, p), LRV_ERR_STATE);
    for (int pa = K_LOGREG_PATH_AUTO; pa < K_LOGREG_PATH_COUNT; pa++) {
        if (k_logreg_path_available((k_logreg_path_t)pa)) continue;
        assert_int_equal(k_logreg_sgd_s16_path((k_logreg_path_t)pa, &cfg, &w0, x, t, 1, &w, p), LRV_ERR_STATE);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_logreg_paths_hand_step),
        cmocka_unit_test(test_logreg_paths_forward),
        cmocka_unit_test(test_logreg_paths_sgd_random),
        cmocka_unit_test(test_logreg_paths_sgd_overflow_lanes),
        cmocka_unit_test(test_logreg_paths_sgd_run),
        cmocka_unit_test(test_logreg_paths_bad_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
