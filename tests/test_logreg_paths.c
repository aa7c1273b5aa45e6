/* test_logreg_paths.c - every SIMD path of k_logreg_forward_s16 and
 * k_logreg_sgd_s16 (k_logreg_s16_internal.h) gives exactly the portable C's
 * output, and the kernels have every path they are expected to have here
 * (AVX2 on x86, NEON on aarch64: the test fails when the build and CPU offer
 * one and K_LOGREG_S16_PATHS lacks it): forward probabilities, the SGD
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
#include "lrv_kernel.h"
#include "lrv_test_paths.h"

#define NC K_LOGREG_CLASSES
#define NF K_LOGREG_FEATURES
#define WMAX K_LOGREG_W_MAX

static k_ctx_t g_ctx;                         /* no scratch; made in main */
static lrv_path_t g_paths[LRV_PATH_COUNT];    /* the paths compared, portable first */
static int g_npaths;

/* The paths these kernels must have on this architecture. */
static int expected(lrv_path_t p)
{
    return lrv_test_path_expected(LRV_PATH_BIT(LRV_PATH_AVX2), LRV_PATH_BIT(LRV_PATH_NEON), p);
}

/* ctx on path p (offered here). */
static k_ctx_t ctx_on(lrv_path_t p)
{
    k_ctx_t c;
    assert_true(lrv_test_ctx_on(&g_ctx, p, &c));
    return c;
}

static uint32_t g_rng;
static uint32_t rnd(void)
{
    return lrv_test_xorshift32(&g_rng);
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
    const k_logreg_sgd_params_t cfg = { INT32_C(1) << 25, 0 };
    (void)state;
    for (int j = 0; j < NF; j++) x[j] = 8192;
    for (int q = 0; q < g_npaths; q++) {
        uint16_t p[NC];
        const k_ctx_t cq = ctx_on(g_paths[q]);
        memset(&w, 0, sizeof w);
        memset(&w0, 0, sizeof w0);
        assert_int_equal(k_logreg_sgd_s16(&cq, &cfg, &w0, x, t, LRV_CLASS_ALL_MASK, p, &w), LRV_OK);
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
        const k_ctx_t c0 = ctx_on(LRV_PATH_PORTABLE);
        assert_int_equal(k_logreg_forward_s16(&c0, &w, 64, &x[0][0], &p0[0][0]), LRV_OK);
        for (int q = 1; q < g_npaths; q++) {
            const k_ctx_t c = ctx_on(g_paths[q]);
            memset(p1, 0x5a, sizeof p1);
            assert_int_equal(k_logreg_forward_s16(&c, &w, 64, &x[0][0], &p1[0][0]), LRV_OK);
            if (memcmp(p0, p1, sizeof p0) != 0)
                fail_msg("forward: path %s differs (iteration %d)", lrv_path_name(g_paths[q]), it);
        }
        /* n = 1 is the same as one row of the batch, on the best path */
        for (int k = 0; k < 64; k++) {
            uint16_t q[NC];
            assert_int_equal(k_logreg_forward_s16(&g_ctx, &w, 1, x[k], q), LRV_OK);
            assert_memory_equal(q, p0[k], sizeof q);
        }
    }
}

/* One random SGD step on every path against the portable one. */
static void one_step_all_paths(const k_logreg_sgd_params_t *cfg, const k_logreg_weights_t *w0_in,
                               const k_logreg_weights_t *w_in, const int16_t *x, const uint32_t *t,
                               uint8_t mask, int alias, int it)
{
    static k_logreg_weights_t w_ref, w0_ref, w_p, w0_p;
    uint16_t p_ref[NC], p_p[NC];
    w_ref = *w_in;
    w0_ref = *w0_in;
    const k_ctx_t c0 = ctx_on(LRV_PATH_PORTABLE);
    assert_int_equal(k_logreg_sgd_s16(&c0, cfg, alias ? &w_ref : &w0_ref, x, t, mask, p_ref, &w_ref), LRV_OK);
    for (int q = 1; q < g_npaths; q++) {
        const k_ctx_t cq = ctx_on(g_paths[q]);
        const char *pa = lrv_path_name(g_paths[q]);
        w_p = *w_in;
        w0_p = *w0_in;
        memset(p_p, 0x5a, sizeof p_p);
        assert_int_equal(k_logreg_sgd_s16(&cq, cfg, alias ? &w_p : &w0_p, x, t, mask, p_p, &w_p), LRV_OK);
        if (memcmp(p_ref, p_p, sizeof p_ref) != 0) fail_msg("sgd p: path %s differs (iteration %d)", pa, it);
        if (memcmp(&w_ref, &w_p, sizeof w_ref) != 0) {
            for (int c = 0; c < NC; c++)
                for (int j = 0; j < NF; j++)
                    if (w_ref.w[c][j] != w_p.w[c][j])
                        fail_msg("sgd: path %s, iteration %d, w[%d][%d] = %ld, portable %ld (w %ld w0 %ld x %d "
                                 "t %lu p %u lr %ld decay %ld)", pa, it, c, j, (long)w_p.w[c][j],
                                 (long)w_ref.w[c][j], (long)w_in->w[c][j], (long)w0_in->w[c][j], x[j],
                                 (unsigned long)t[c], p_ref[c], (long)cfg->lr_q0_31, (long)cfg->decay_q0_31);
            fail_msg("sgd: path %s differs in a bias (iteration %d)", pa, it);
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
        k_logreg_sgd_params_t cfg;
        const int full = it % 3 == 0;
        rnd_weights(&w, full);
        rnd_weights(&w0, full || it % 3 == 1);
        for (int j = 0; j < NF; j++) x[j] = rnd_x();
        for (int c = 0; c < NC; c++) t[c] = rnd_t();
        cfg.lr_q0_31 = rnd_rate();
        cfg.decay_q0_31 = rnd_rate();
        one_step_all_paths(&cfg, &w0, &w, x, t, (uint8_t)(rnd() & LRV_CLASS_ALL_MASK), it % 7 == 0, it);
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
        k_logreg_sgd_params_t cfg = { rnd_rate(), rnd_rate() };
        rnd_weights(&w, 0);
        rnd_weights(&w0, 0);
        for (int c = 0; c < NC; c++) {
            w.w[c][j] = c % 2 ? INT32_MAX : INT32_MIN;
            w0.w[c][j] = c % 2 ? -WMAX - 1 - (int32_t)(rnd() % 100u) : WMAX + 1 + (int32_t)(rnd() % 100u);
            t[c] = rnd_t();
        }
        for (int k = 0; k < NF; k++) x[k] = rnd_x();
        one_step_all_paths(&cfg, &w0, &w, x, t, LRV_CLASS_ALL_MASK, 0, j);
    }
    /* the edges of no overflow: w = +-2^30, w0 = -+2^30 (|w - w0| = 2^31) */
    for (int j = 0; j < NF; j++) {
        k_logreg_sgd_params_t cfg = { INT32_MAX, INT32_MAX - (int32_t)(rnd() % 3u) };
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
        one_step_all_paths(&cfg, &w0, &w, x, t, LRV_CLASS_ALL_MASK, 0, 1000 + j);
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
    const k_logreg_sgd_params_t cfg = { INT32_C(1) << 26, INT32_C(1) << 16 };
    (void)state;
    g_rng = 0x5eed5u;
    rnd_weights(&w0, 0);
    for (int k = 0; k < 300; k++) {
        for (int j = 0; j < NF; j++) xs[k][j] = (int16_t)((int32_t)(rnd() % 32769u) - 16384);
        assert_int_equal(k_logreg_target((int)(rnd() % NC), rnd_t(), ts[k], &ms[k]), LRV_OK);
    }
    for (int q = 0; q < g_npaths; q++) {
        const k_ctx_t c0 = ctx_on(LRV_PATH_PORTABLE), c = ctx_on(g_paths[q]);
        w_ref = w0;
        w_p = w0;
        for (int s = 0; s < 3000; s++) {
            uint16_t p0[NC], p1[NC];
            const int k = s % 300;
            assert_int_equal(k_logreg_sgd_s16(&c0, &cfg, &w0, xs[k], ts[k], ms[k], p0, &w_ref), LRV_OK);
            assert_int_equal(k_logreg_sgd_s16(&c, &cfg, &w0, xs[k], ts[k], ms[k], p1, &w_p), LRV_OK);
            assert_memory_equal(p0, p1, sizeof p0);
        }
        assert_memory_equal(&w_ref, &w_p, sizeof w_ref);
        assert_memory_not_equal(&w_ref, &w0, sizeof w0);   /* it learned something */
    }
}

/* K_LOGREG_S16_PATHS is what this architecture's build must have, every
 * path offered here that the kernels are expected to have is in it, and a
 * path outside lrv_path_t is a RANGE error with nothing written. */
static void test_logreg_paths_offered(void **state)
{
    static k_logreg_weights_t w, w0, wb;
    char names[64] = "";
    int16_t x[NF] = { 0 };
    const uint32_t t[NC] = { 0 };
    uint16_t p[NC] = { 7u, 7u, 7u, 7u, 7u };
    const k_logreg_sgd_params_t cfg = { 1, 1 };
    k_ctx_t c = g_ctx;
    (void)state;
    assert_true((K_LOGREG_S16_PATHS & LRV_PATH_BIT(LRV_PATH_PORTABLE)) != 0);
    for (int pa = 0; pa < LRV_PATH_COUNT; pa++) {
        const int in_mask = (K_LOGREG_S16_PATHS & LRV_PATH_BIT(pa)) != 0;
        if (pa != LRV_PATH_PORTABLE && in_mask != expected((lrv_path_t)pa))
            fail_msg("K_LOGREG_S16_PATHS: %s %s", lrv_path_name((lrv_path_t)pa), in_mask ? "unexpected" : "missing");
        if (lrv_path_offered((lrv_path_t)pa) && expected((lrv_path_t)pa))
            assert_true(in_mask);
    }
    for (int k = 0; k < g_npaths; k++) {
        strcat(names, k ? ", " : "");
        strcat(names, lrv_path_name(g_paths[k]));
    }
    print_message("# k_logreg_forward_s16 / k_logreg_sgd_s16 paths compared here: %s%s\n", names,
                  g_npaths == 1 ? " (only the portable C is offered: no SIMD path compared)" : "");
    rnd_weights(&w, 0);
    wb = w;
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_logreg_sgd_s16(&c, &cfg, &w0, x, t, 1, p, &w), LRV_ERR_RANGE);
    assert_int_equal(k_logreg_forward_s16(&c, &w, 1, x, p), LRV_ERR_RANGE);
    assert_memory_equal(&w, &wb, sizeof w);
    assert_int_equal(p[0], 7u);
}

int main(void)
{
    if (k_ctx_init(&g_ctx, NULL, 0) != LRV_OK)
        return 1;
    for (int p = 0; p < LRV_PATH_COUNT; p++)
        if (lrv_path_offered((lrv_path_t)p) && (K_LOGREG_S16_PATHS & LRV_PATH_BIT(p)) != 0)
            g_paths[g_npaths++] = (lrv_path_t)p;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_logreg_paths_offered),
        cmocka_unit_test(test_logreg_paths_hand_step),
        cmocka_unit_test(test_logreg_paths_forward),
        cmocka_unit_test(test_logreg_paths_sgd_random),
        cmocka_unit_test(test_logreg_paths_sgd_overflow_lanes),
        cmocka_unit_test(test_logreg_paths_sgd_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
