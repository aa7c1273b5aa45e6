/* test_logreg.c - k_logreg_s16: the five online logistic regressions of
 * seed 4.6, forward pass, SGD with decay toward W0, the modified
 * one-against-the-rest targets.
 *
 * Golden probabilities at table nodes z = i / 128 were computed
 * independently with Python: round(65536 / (1 + exp(-z))) for
 * i = 0, 1, 64, 128, 256, 512, 1024, 1419 is 32768, 32896, 40793, 47911,
 * 57724, 64357, 65514, 65535 (65536 sigmoid(1) = 47910.66), and for -z
 * 32768, 32640, 24743, 17625, 7812, 1179, 22, 1.  The hand-worked SGD
 * step is derived in its test.  Random cases are compared exactly against
 * an integer model written here from the header's formulas (division
 * instead of shifts, its own sigmoid table), and within a stated bound
 * against the float twin.  The golden FNV-1a hash is the x86-64 result;
 * aarch64 and i686 builds must reproduce it (SPEC section 5).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lrv_math.h"
#include "k_logreg_s16.h"
#include "lrv_heap_guard.h"

#define NC K_LOGREG_CLASSES
#define NF K_LOGREG_FEATURES
#define WMAX K_LOGREG_W_MAX
#define GOLDEN_HASH 0x51a0b0ddu

static k_logreg_weights_t wa, wb, w0a;
static k_ctx_t g_ctx;                               /* no scratch; made in main */

/* ---- helpers -------------------------------------------------------------- */

static uint32_t fnv1a_u32(uint32_t h, uint32_t v)
{
    int k;
    for (k = 0; k < 4; k++) {                       /* little-endian bytes */
        h ^= (v >> (8 * k)) & 0xffu;
        h *= 16777619u;
    }
    return h;
}

static uint32_t rng_state;

static uint32_t rnd(void)                            /* xorshift32 */
{
    uint32_t s = rng_state;
    s ^= s << 13; s ^= s >> 17; s ^= s << 5;
    return rng_state = s;
}

/* uniform in [lo, hi] (hi - lo < 2^32) */
static int64_t rnd_range(int64_t lo, int64_t hi)
{
    uint64_t span = (uint64_t)(hi - lo) + 1u;
    uint64_t top = rnd(), r = (top << 32) | rnd();   /* top drawn first: a fixed order */
    return lo + (int64_t)(r % span);
}

static void rand_weights(k_logreg_weights_t *w, int32_t lim)
{
    int c, j;
    for (c = 0; c < NC; c++) {
        for (j = 0; j < NF; j++)
            w->w[c][j] = (int32_t)rnd_range(-lim, lim);
        w->b[c] = (int32_t)rnd_range(-lim, lim);
    }
}

static void rand_x(int16_t *x, int extreme)
{
    int j;
    for (j = 0; j < NF; j++) {
        if (extreme) {
            uint32_t r = rnd() % 4u;
            x[j] = r == 0 ? INT16_MIN : r == 1 ? INT16_MAX : (int16_t)(int32_t)rnd_range(-32768, 32767);
        } else {
            x[j] = (int16_t)rnd_range(0, 16384);     /* an RBF-like feature in [0, 1] */
        }
    }
}

/* ---- the integer model ------------------------------------------------------ */

static uint32_t model_sig_table(int i)
{
    return (uint32_t)floor(1073741824.0 / (1.0 + lrv_exp_det(-(double)i / 128.0)) + 0.5);
}

/* x / 2^n to nearest, ties away from zero, by division of the magnitude. */
static int64_t model_round(int64_t x, int n)
{
    uint64_t d = (uint64_t)1 << n;
    uint64_t m = x < 0 ? (uint64_t)0 - (uint64_t)x : (uint64_t)x;
    uint64_t q = m / d + ((m % d) * 2u >= d ? 1u : 0u);
    return x < 0 ? -(int64_t)q : (int64_t)q;
}

static uint16_t model_sigmoid(int64_t acc)
{
    uint64_t m = acc < 0 ? (uint64_t)0 - (uint64_t)acc : (uint64_t)acc;
    uint64_t i = m / ((uint64_t)1 << 30), f, v, q;
    if (i >= 2048) {
        v = (uint64_t)1 << 30;
    } else {
        uint64_t lo = model_sig_table((int)i), hi = model_sig_table((int)i + 1);
        f = (m % ((uint64_t)1 << 30)) / 16384u;
        v = lo + ((hi - lo) * f + 32768u) / 65536u;
    }
    q = (v + 8192u) / 16384u;
    if (acc >= 0)
        return (uint16_t)(q > 65535u ? 65535u : q);
    return (uint16_t)(65536u - q);
}

static void model_forward(const k_logreg_weights_t *w, const int16_t *x, uint16_t p[NC])
{
    int c, j;
    for (c = 0; c < NC; c++) {
        int64_t acc = (int64_t)w->b[c] * 16384;
        for (j = 0; j < NF; j++)
            acc += (int64_t)w->w[c][j] * x[j];
        p[c] = model_sigmoid(acc);
    }
}

static int64_t model_clamp(int64_t v)
{
    return v > WMAX ? WMAX : v < -WMAX ? -WMAX : v;
}

static void model_sgd(int32_t lr, int32_t decay, const k_logreg_weights_t *w0, const int16_t *x,
                      const uint32_t *t, unsigned mask, k_logreg_weights_t *w, uint16_t p[NC])
{
    int c, j;
    model_forward(w, x, p);
    for (c = 0; c < NC; c++) {
        int64_t g;
        if (!(mask & (1u << c)))
            continue;
        g = (int64_t)lr * ((int64_t)t[c] - (int64_t)p[c]);
        for (j = 0; j <= NF; j++) {
            int32_t *wp = j < NF ? &w->w[c][j] : &w->b[c];
            int64_t W = *wp, W0 = j < NF ? w0->w[c][j] : w0->b[c];
            int64_t xin = j < NF ? x[j] : 16384;
            *wp = (int32_t)model_clamp(W + model_round(g * xin, 38) - model_round((int64_t)decay * (W - W0), 31));
        }
    }
}

static double sigmoid_libm(double z)
{
    return 1.0 / (1.0 + exp(-z));
}

/* ---- sigmoid ------------------------------------------------------------------ */

static void set_bias_z(k_logreg_weights_t *w, int32_t b)
{
    memset(w, 0, sizeof *w);
    w->b[0] = b;
    w->b[1] = -b;
}

static void test_logreg_sigmoid_nodes_golden(void **state)
{
    static const int node[] = { 0, 1, 64, 128, 256, 512, 1024, 1419, 1420, 2047, 2048, 3000, 16383 };
    static const uint16_t pos[] = { 32768, 32896, 40793, 47911, 57724, 64357, 65514, 65535, 65535,
                                    65535, 65535, 65535, 65535 };
    static const uint16_t neg[] = { 32768, 32640, 24743, 17625, 7812, 1179, 22, 1, 1, 0, 0, 0, 0 };
    int16_t x[NF];
    uint16_t p[NC];
    size_t n;
    (void)state;
    memset(x, 0, sizeof x);
    for (n = 0; n < sizeof node / sizeof node[0]; n++) {
        set_bias_z(&wa, node[n] * 65536);           /* b / 2^23 = i / 128 */
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, x, p), LRV_OK);
        if (p[0] != pos[n] || p[1] != neg[n])
            fail_msg("z = %d/128: %u %u, want %u %u", node[n], p[0], p[1], pos[n], neg[n]);
        assert_int_equal(p[2], 32768);
    }
}

/* Every table entry, through the forward pass at the nodes, against the
 * model's regenerated table; then a dense sweep against libm. */
static void test_logreg_sigmoid_table_and_error(void **state)
{
    int16_t x[NF];
    uint16_t p[NC], prev = 0;
    double worst = 0.0, worst_unclamped = 0.0;
    int i;
    int64_t b;
    (void)state;
    memset(x, 0, sizeof x);
    for (i = 0; i <= 2048; i++) {
        uint32_t q = (model_sig_table(i) + 8192u) >> 14;
        set_bias_z(&wa, i * 65536);
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, x, p), LRV_OK);
        assert_int_equal(p[0], q > 65535u ? 65535u : q);
        assert_int_equal(p[1], 65536u - q);
        /* the table itself against libm: within 2^-31 plus double noise */
        if (fabs((double)model_sig_table(i) - 1073741824.0 * sigmoid_libm(i / 128.0)) > 0.5 + 1e-6)
            fail_msg("sigmoid table %d off", i);
    }
    /* z from -20 to 20 in steps of about 1/1000 with hashed low bits */
    rng_state = 0x5eed1u;
    for (b = -20LL * 8388608; b <= 20LL * 8388608; b += 8388 + (int64_t)(rnd() % 7u)) {
        double z = (double)b / 8388608.0, want = 65536.0 * sigmoid_libm(z), e;
        set_bias_z(&wa, (int32_t)b);
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, x, p), LRV_OK);
        if (p[0] < prev)
            fail_msg("not monotonic at z = %f", z);
        prev = p[0];
        e = fabs((double)p[0] - want);
        if (e > worst)
            worst = e;
        if (want <= 65535.0 && e > worst_unclamped)
            worst_unclamped = e;
        e = fabs((double)p[1] - 65536.0 * sigmoid_libm(-z));
        if (e > worst)
            worst = e;
        if (65536.0 * sigmoid_libm(-z) <= 65535.0 && e > worst_unclamped)
            worst_unclamped = e;
    }
    print_message("sigmoid vs libm over z in [-20, 20]: max %.4f LSB of Q0.16, %.4f below the clamp\n",
                  worst, worst_unclamped);
    assert_true(worst <= 1.0);
    assert_true(worst_unclamped <= 0.56);
    assert_true(worst_unclamped >= 0.45);            /* rounding is visible: the sweep is real */
}

/* ---- forward ------------------------------------------------------------------ */

static void test_logreg_forward_vs_model(void **state)
{
    int16_t x[4 * NF];
    uint16_t p[NC], pm[NC], pb[4 * NC];
    int it, k;
    (void)state;
    rng_state = 0x1234567u;
    for (it = 0; it < 3000; it++) {
        int extreme = it % 3 == 0;
        rand_weights(&wa, it % 4 == 0 ? WMAX : it % 4 == 1 ? INT32_MAX : (int32_t)1 << (14 + it % 12));
        if (it % 4 == 1)                            /* any int32 is safe in forward */
            wa.w[0][0] = INT32_MIN;
        rand_x(x, extreme);
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, x, p), LRV_OK);
        model_forward(&wa, x, pm);
        assert_memory_equal(p, pm, sizeof p);
    }
    /* the batch is the single call n times */
    for (k = 0; k < 4; k++)
        rand_x(x + k * NF, k & 1);
    rand_weights(&wa, 1 << 23);
    assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 4, x, pb), LRV_OK);
    for (k = 0; k < 4; k++) {
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, x + k * NF, p), LRV_OK);
        assert_memory_equal(p, pb + k * NC, sizeof p);
    }
    assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 0, x, pb), LRV_OK);
}

static void ref_from_fixed(const k_logreg_weights_t *w, k_logreg_weights_ref_t *r)
{
    int c, j;
    for (c = 0; c < NC; c++) {
        for (j = 0; j < NF; j++)
            r->w[c][j] = w->w[c][j] / 8388608.0;
        r->b[c] = w->b[c] / 8388608.0;
    }
}

static k_logreg_weights_ref_t ra, r0;

static void test_logreg_forward_vs_ref(void **state)
{
    int16_t x[NF];
    double xd[NF], pr[NC], worst = 0.0;
    uint16_t p[NC];
    int it, c, j;
    (void)state;
    rng_state = 0xabcdefu;
    for (it = 0; it < 3000; it++) {
        rand_weights(&wa, 1 << 22);                 /* |w| <= 0.5: z spans about +-12 */
        rand_x(x, 0);
        for (j = 0; j < NF; j++)
            xd[j] = x[j] / 16384.0;
        ref_from_fixed(&wa, &ra);
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, x, p), LRV_OK);
        assert_int_equal(k_logreg_forward_s16_ref(&ra, 1, xd, pr), LRV_OK);
        for (c = 0; c < NC; c++) {
            double e = fabs(p[c] - 65536.0 * pr[c]);
            if (e > worst)
                worst = e;
        }
    }
    print_message("forward vs float ref: max %.4f LSB of Q0.16 (bound 1.0)\n", worst);
    assert_true(worst <= 1.0);
}

static void test_logreg_x_from_q0_7(void **state)
{
    int v;
    (void)state;
    for (v = -128; v <= 127; v++)
        assert_int_equal(k_logreg_x_from_q0_7((int8_t)v), v * 128);
    assert_int_equal(k_logreg_x_from_q0_7(-128), -16384);     /* -1.0 in Q1.14 */
}

/* ---- SGD ---------------------------------------------------------------------- */

/* w = w0 = 0, x = (1, 0.5, -1, 0...), lr = 1/16, decay 0: p = 0.5 everywhere.
 * Class 0 (t = 1): e = 0.5, w_j += lr e x_j = 1/32 x_j: 2^18, 2^17, -2^18
 * LSB of Q8.23 and the bias 2^18.  Class 2 (t = 0): the opposite.  Then a
 * decay step: w = 1.0, w0 = 0, decay 1/2, lr 0: w = 0.5 = 2^22. */
static void test_logreg_sgd_hand_step(void **state)
{
    k_logreg_sgd_params_t cfg = { 1 << 27, 0 };
    int16_t x[NF];
    uint32_t t[NC] = { 65536u, 0u, 0u, 0u, 0u };
    uint16_t p[NC];
    int c;
    (void)state;
    memset(&wa, 0, sizeof wa);
    memset(&w0a, 0, sizeof w0a);
    memset(x, 0, sizeof x);
    x[0] = 16384; x[1] = 8192; x[2] = -16384;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 0x05u, p, &wa), LRV_OK);
    for (c = 0; c < NC; c++)
        assert_int_equal(p[c], 32768);
    assert_int_equal(wa.w[0][0], 1 << 18);
    assert_int_equal(wa.w[0][1], 1 << 17);
    assert_int_equal(wa.w[0][2], -(1 << 18));
    assert_int_equal(wa.w[0][3], 0);
    assert_int_equal(wa.b[0], 1 << 18);
    assert_int_equal(wa.w[2][0], -(1 << 18));
    assert_int_equal(wa.w[2][1], -(1 << 17));
    assert_int_equal(wa.w[2][2], 1 << 18);
    assert_int_equal(wa.b[2], -(1 << 18));
    for (c = 0; c < NF; c++)                        /* mask 0x05: classes 1, 3, 4 untouched */
        assert_true(wa.w[1][c] == 0 && wa.w[3][c] == 0 && wa.w[4][c] == 0);
    assert_true(wa.b[1] == 0 && wa.b[3] == 0 && wa.b[4] == 0);

    memset(&wa, 0, sizeof wa);
    wa.w[3][7] = 1 << 23;
    wa.b[3] = -(3 << 23);
    cfg.lr_q0_31 = 0;
    cfg.decay_q0_31 = 1 << 30;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, LRV_CLASS_ALL_MASK, NULL, &wa), LRV_OK);
    assert_int_equal(wa.w[3][7], 1 << 22);
    assert_int_equal(wa.b[3], -(3 << 22));
}

/* Exact ties round away from zero, in both terms.  Gradient: lr = 2^-10
 * (2^21), w = 0 so p = 0.5 and e = -0.5 for t = 0: g = -2^36 and
 * g x / 2^38 = -x / 4: x = 2 -> -0.5 -> -1, x = 6 -> -1.5 -> -2, x = -2 ->
 * +1, x = -6 -> +2, x = 1 -> -0.25 -> 0, x = 3 -> -0.75 -> -1.  Decay 1/2,
 * lr 0, w0 = 0: w = 1 -> 1 - round(0.5) = 0, -1 -> 0, 3 -> 3 - 2 = 1,
 * -3 -> -1, 2 -> 1. */
static void test_logreg_sgd_ties(void **state)
{
    static const int16_t xs[6] = { 2, 6, -2, -6, 1, 3 };
    static const int32_t want_g[6] = { -1, -2, 1, 2, 0, -1 };
    static const int32_t w_in[5] = { 1, -1, 3, -3, 2 };
    static const int32_t want_d[5] = { 0, 0, 1, -1, 1 };
    k_logreg_sgd_params_t cfg = { 1 << 21, 0 };
    int16_t x[NF];
    uint32_t t[NC] = { 0u, 0u, 0u, 0u, 0u };
    int j;
    (void)state;
    memset(&wa, 0, sizeof wa);
    memset(&w0a, 0, sizeof w0a);
    memset(x, 0, sizeof x);
    for (j = 0; j < 6; j++)
        x[j] = xs[j];
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 0x01u, NULL, &wa), LRV_OK);
    for (j = 0; j < 6; j++)
        if (wa.w[0][j] != want_g[j])
            fail_msg("x = %d: w = %d, want %d", xs[j], wa.w[0][j], want_g[j]);
    assert_int_equal(wa.b[0], -(1 << 12));          /* g / 2^24 = -2^12 exactly */
    memset(&wa, 0, sizeof wa);
    for (j = 0; j < 5; j++)
        wa.w[2][j] = w_in[j];
    cfg.lr_q0_31 = 0;
    cfg.decay_q0_31 = 1 << 30;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 0x04u, NULL, &wa), LRV_OK);
    for (j = 0; j < 5; j++)
        if (wa.w[2][j] != want_d[j])
            fail_msg("decay of %d: %d, want %d", w_in[j], wa.w[2][j], want_d[j]);
}

static void test_logreg_sgd_vs_model(void **state)
{
    int16_t x[NF];
    uint32_t t[NC];
    uint16_t p[NC], pm[NC];
    int it, c;
    (void)state;
    rng_state = 0x77777u;
    rand_weights(&wa, 1 << 24);
    rand_weights(&w0a, 1 << 24);
    wb = wa;
    for (it = 0; it < 20000; it++) {
        k_logreg_sgd_params_t cfg;
        unsigned mask = rnd() & LRV_CLASS_ALL_MASK;
        int extreme = it % 7 == 0;
        if (it % 5000 == 4999) {                    /* any int32 weights: exact, clamped on output */
            rand_weights(&wa, INT32_MAX);
            rand_weights(&w0a, INT32_MAX);
            wb = wa;
        }
        cfg.lr_q0_31 = extreme ? INT32_MAX : (int32_t)(rnd() % (1u << 26));  /* up to 1/32 */
        cfg.decay_q0_31 = it % 3 == 0 ? 0 : extreme ? INT32_MAX : (int32_t)(rnd() % (1u << 20));
        rand_x(x, extreme);
        for (c = 0; c < NC; c++)
            t[c] = rnd() % 3u == 0 ? 65536u : (uint32_t)rnd_range(0, 65536);
        assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, (uint8_t)mask, p, &wa), LRV_OK);
        model_sgd(cfg.lr_q0_31, cfg.decay_q0_31, &w0a, x, t, mask, &wb, pm);
        assert_memory_equal(p, pm, sizeof p);
        if (memcmp(&wa, &wb, sizeof wa) != 0)
            fail_msg("step %d: weights differ from the model", it);
    }
}

/* Float twin agreement over a short training run from the same start. */
static void test_logreg_sgd_vs_ref(void **state)
{
    k_logreg_sgd_params_t cfg = { 1 << 24, 1 << 14 };       /* lr 2^-7, decay 2^-17 */
    const k_logreg_sgd_params_ref_t rp = { 1.0 / 128.0, 1.0 / 131072.0 };
    int16_t x[NF];
    double xd[NF], td[NC], pr[NC], worst_w = 0.0, worst_p = 0.0;
    uint32_t t[NC];
    uint16_t p[NC];
    uint8_t mask;
    int it, c, j;
    (void)state;
    rng_state = 0x31337u;
    rand_weights(&w0a, 1 << 21);
    wa = w0a;
    ref_from_fixed(&wa, &ra);
    ref_from_fixed(&w0a, &r0);
    for (it = 0; it < 500; it++) {
        rand_x(x, 0);
        for (j = 0; j < NF; j++)
            xd[j] = x[j] / 16384.0;
        assert_int_equal(k_logreg_target((int)(rnd() % 5u), 65536u, t, &mask), LRV_OK);
        for (c = 0; c < NC; c++)
            td[c] = t[c] / 65536.0;
        assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, mask, p, &wa), LRV_OK);
        assert_int_equal(k_logreg_sgd_s16_ref(&rp, &r0, xd, td, mask, pr, &ra), LRV_OK);
        for (c = 0; c < NC; c++)
            if (fabs(p[c] / 65536.0 - pr[c]) > worst_p)
                worst_p = fabs(p[c] / 65536.0 - pr[c]);
    }
    for (c = 0; c < NC; c++)
        for (j = 0; j < NF; j++)
            if (fabs(wa.w[c][j] / 8388608.0 - ra.w[c][j]) > worst_w)
                worst_w = fabs(wa.w[c][j] / 8388608.0 - ra.w[c][j]);
    print_message("500 SGD steps vs float ref: max |dw| %.3g, max |dp| %.3g\n", worst_w, worst_p);
    assert_true(worst_w < 1e-4);
    assert_true(worst_p < 1e-3);
}

/* lr = 0: d = W - W0 follows d <- d - round(d / 64) for decay 2^-6 exactly,
 * shrinks geometrically and stops for good at |d| <= 31 (< 2^30 / 2^25). */
static void test_logreg_decay_to_w0(void **state)
{
    k_logreg_sgd_params_t cfg = { 0, 1 << 25 };
    int16_t x[NF];
    uint32_t t[NC] = { 0u, 65536u, 0u, 65536u, 0u };
    int64_t d0[NC][NF + 1];
    int k, c, j;
    (void)state;
    rng_state = 0xdecau;
    rand_weights(&wa, WMAX);
    rand_weights(&w0a, WMAX);
    wa.w[0][0] = WMAX;                              /* the largest offset, 2^31 */
    w0a.w[0][0] = -WMAX;
    rand_x(x, 1);
    for (c = 0; c < NC; c++)
        for (j = 0; j <= NF; j++)
            d0[c][j] = j < NF ? (int64_t)wa.w[c][j] - w0a.w[c][j] : (int64_t)wa.b[c] - w0a.b[c];
    for (k = 1; k <= 1500; k++) {
        wb = wa;
        assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, LRV_CLASS_ALL_MASK, NULL, &wa), LRV_OK);
        for (c = 0; c < NC; c++)
            for (j = 0; j <= NF; j++) {
                int64_t before = j < NF ? (int64_t)wb.w[c][j] - w0a.w[c][j] : (int64_t)wb.b[c] - w0a.b[c];
                int64_t after = j < NF ? (int64_t)wa.w[c][j] - w0a.w[c][j] : (int64_t)wa.b[c] - w0a.b[c];
                double bound = fabs((double)d0[c][j]) * pow(63.0 / 64.0, k) + 32.0;
                if (after != before - model_round(before, 6))
                    fail_msg("step %d, (%d, %d): d %lld -> %lld", k, c, j, (long long)before,
                             (long long)after);
                if (fabs((double)after) > bound)
                    fail_msg("step %d: |d| = %lld above the geometric bound %.1f", k, (long long)after, bound);
            }
    }
    for (c = 0; c < NC; c++)
        for (j = 0; j < NF; j++) {
            int64_t d = (int64_t)wa.w[c][j] - w0a.w[c][j];
            assert_true(d >= -31 && d <= 31);
        }
    wb = wa;                                        /* stationary */
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, LRV_CLASS_ALL_MASK, NULL, &wa), LRV_OK);
    assert_memory_equal(&wa, &wb, sizeof wa);

    /* decay 1 - 2^-31: onto W0 in one step for |d| < 2^30, two at most */
    cfg.decay_q0_31 = INT32_MAX;
    rand_weights(&wa, WMAX);
    wa.w[0][0] = WMAX;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, LRV_CLASS_ALL_MASK, NULL, &wa), LRV_OK);
    assert_true(wa.w[0][0] - w0a.w[0][0] <= 1);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, LRV_CLASS_ALL_MASK, NULL, &wa), LRV_OK);
    assert_memory_equal(&wa, &w0a, sizeof wa);

    /* an empty mask touches nothing, decay included */
    rand_weights(&wa, WMAX);
    wb = wa;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 0u, NULL, &wa), LRV_OK);
    assert_memory_equal(&wa, &wb, sizeof wa);
}

static void test_logreg_target_and_mask(void **state)
{
    static const uint8_t want_mask[NC] = { 0x1du, 0x1eu, 0x1fu, 0x0fu, 0x17u };
    k_logreg_sgd_params_t cfg = { 1 << 26, 0 };
    int16_t x[NF];
    uint32_t t[NC];
    uint16_t p[NC];
    uint8_t mask = 0;
    int label, c, j;
    (void)state;
    for (label = 0; label < NC; label++) {
        assert_int_equal(k_logreg_target(label, 40000u, t, &mask), LRV_OK);
        assert_int_equal(mask, want_mask[label]);
        for (c = 0; c < NC; c++)
            assert_int_equal(t[c], c == label ? 40000u : 0u);
    }
    /* the pairs are never each other's negatives */
    assert_int_equal(k_logreg_target(LRV_CLASS_SUPER_GROUND, 65536u, t, &mask), LRV_OK);
    assert_false(mask & (1u << LRV_CLASS_GROUND));
    assert_int_equal(k_logreg_target(LRV_CLASS_GROUND, 65536u, t, &mask), LRV_OK);
    assert_false(mask & (1u << LRV_CLASS_SUPER_GROUND));
    assert_int_equal(k_logreg_target(LRV_CLASS_OBSTACLE, 65536u, t, &mask), LRV_OK);
    assert_false(mask & (1u << LRV_CLASS_SUPER_OBSTACLE));
    assert_int_equal(k_logreg_target(LRV_CLASS_SUPER_OBSTACLE, 65536u, t, &mask), LRV_OK);
    assert_false(mask & (1u << LRV_CLASS_OBSTACLE));

    /* a super-ground sample: super-ground moves toward it, footline,
     * obstacle and super-obstacle away, ground not at all */
    for (j = 0; j < NF; j++)
        x[j] = (int16_t)(4000 + 100 * j);
    memset(&wa, 0, sizeof wa);
    memset(&w0a, 0, sizeof w0a);
    assert_int_equal(k_logreg_target(LRV_CLASS_SUPER_GROUND, 65536u, t, &mask), LRV_OK);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, mask, p, &wa), LRV_OK);
    for (j = 0; j < NF; j++) {
        assert_true(wa.w[0][j] > 0);
        assert_int_equal(wa.w[1][j], 0);
        assert_true(wa.w[2][j] < 0 && wa.w[3][j] < 0 && wa.w[4][j] < 0);
    }
    assert_int_equal(wa.b[1], 0);
    /* an obstacle sample afterwards: super-obstacle untouched, ground now a negative */
    wb = wa;
    assert_int_equal(k_logreg_target(LRV_CLASS_OBSTACLE, 65536u, t, &mask), LRV_OK);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, mask, p, &wa), LRV_OK);
    assert_memory_equal(wa.w[4], wb.w[4], sizeof wa.w[4]);
    assert_int_equal(wa.b[4], wb.b[4]);
    for (j = 0; j < NF; j++) {
        assert_true(wa.w[3][j] > wb.w[3][j]);
        assert_true(wa.w[1][j] < 0);
    }
    /* p is reported for all five, the untouched ones included */
    assert_int_equal(p[1], 32768);
    assert_true(p[4] < 32768);
}

/* A million steps of the worst inputs, lr ~ 1, from weights all on the
 * bound (+-128.0): 300k steps of the far target every step (|e| ~ 1, so
 * each step moves a weight by up to 2.0, and about half are pushed through
 * the bound on the first step), 400k steady pushes of extreme fixed-sign features toward
 * fixed targets, then 300k with decay ~ 1 toward an out-of-bound W0. */
static void test_logreg_saturation_million(void **state)
{
    k_logreg_sgd_params_t cfg = { INT32_MAX, 0 };
    int16_t x[NF];
    uint32_t t[NC];
    uint16_t p[NC];
    int64_t it;
    long at_bound_a = 0, at_bound_c = 0;
    int c, j;
    (void)state;
    rng_state = 0xbad5eedu;
    for (c = 0; c < NC; c++) {                      /* every weight on the bound */
        for (j = 0; j < NF; j++)
            wa.w[c][j] = (rnd() & 1u) ? WMAX : -WMAX;
        wa.b[c] = (rnd() & 1u) ? WMAX : -WMAX;
    }
    memset(&w0a, 0, sizeof w0a);
    rand_x(x, 1);
    model_forward(&wa, x, p);
    for (it = 0; it < 1000000; it++) {
        if (it == 700000) {
            cfg.decay_q0_31 = INT32_MAX;
            cfg.lr_q0_31 = INT32_MAX / 3;
            for (c = 0; c < NC; c++) {
                for (j = 0; j < NF; j++)
                    w0a.w[c][j] = (j + c) & 1 ? INT32_MAX : INT32_MIN;
                w0a.b[c] = c & 1 ? INT32_MIN : INT32_MAX;
            }
        }
        if (it < 300000 || it >= 700000) {
            if (it % 64 == 0) {
                rand_x(x, 1);
            } else {
                uint32_t at = rnd() % NF;
                x[at] = (rnd() & 1u) ? INT16_MAX : INT16_MIN;
            }
            for (c = 0; c < NC; c++)
                t[c] = p[c] >= 32768u ? 0u : 65536u;     /* the far target */
        } else {
            for (j = 0; j < NF; j++)
                x[j] = j % 3 ? INT16_MAX : INT16_MIN;
            {
                uint32_t at = rnd() % NF;
                x[at] = (int16_t)(int32_t)rnd_range(-32768, 32767);
            }
            for (c = 0; c < NC; c++)
                t[c] = c < 3 ? 65536u : 0u;
        }
        if (k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, LRV_CLASS_ALL_MASK, p, &wa) != LRV_OK)
            fail_msg("step %lld failed", (long long)it);
        for (c = 0; c < NC; c++) {
            for (j = 0; j < NF; j++)
                if (wa.w[c][j] < -WMAX || wa.w[c][j] > WMAX)
                    fail_msg("step %lld: w[%d][%d] = %d out of bound", (long long)it, c, j, wa.w[c][j]);
            if (wa.b[c] < -WMAX || wa.b[c] > WMAX)
                fail_msg("step %lld: b[%d] = %d out of bound", (long long)it, c, wa.b[c]);
        }
        if (it == 0 || it % 1000 == 999)
            for (c = 0; c < NC; c++)
                for (j = 0; j < NF; j++)
                    if (wa.w[c][j] == WMAX || wa.w[c][j] == -WMAX) {
                        if (it < 300000)
                            at_bound_a++;
                        else if (it >= 700000)
                            at_bound_c++;
                    }
    }
    print_message("weights exactly at the bound, summed over checkpoints (step 1, then every "
                  "1000): %ld in the first 300k, %ld in the last 300k\n", at_bound_a, at_bound_c);
    assert_true(at_bound_a >= 100);                  /* pushed through the bound on step 1 */
    assert_true(at_bound_c >= 1000);
    /* with decay 1 - 2^-31 toward W0 = +-2^31 each step lands on W0 plus one
     * gradient term, |lr e x| <= (2^31 / 3) 2^16 2^15 / 2^38 < 2^23, and is
     * clamped: within 2^23 of the bound on W0's side */
    for (c = 0; c < NC; c++) {
        for (j = 0; j < NF; j++) {
            int64_t w0c = w0a.w[c][j] > 0 ? WMAX : -WMAX;
            int64_t d = (int64_t)wa.w[c][j] - w0c;
            if (d < -(1 << 23) || d > (1 << 23))
                fail_msg("w[%d][%d] = %d is %lld from its clamped W0", c, j, wa.w[c][j], (long long)d);
        }
    }
}

/* ---- learning ------------------------------------------------------------------ */

#define LEARN_FRAMES 20
#define LEARN_PER_FRAME 300
#define LEARN_TEST 1000

static double proto[NC][NF];

static void make_sample(int label, int16_t *x)
{
    int j;
    for (j = 0; j < NF; j++) {
        double v = proto[label][j] + ((double)(rnd() % 20001u) / 10000.0 - 1.0) * 0.55;
        v = v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v;
        x[j] = (int16_t)floor(v * 16384.0 + 0.5);
    }
}

typedef struct {
    uint32_t ok, total;
} acc_t;

static void score(const uint16_t *pf, const double *pd, const uint32_t *t, uint8_t mask, acc_t *af,
                  acc_t *ad)
{
    int c;
    for (c = 0; c < NC; c++) {
        if (!(mask & (1u << c)))
            continue;
        af->total++;
        ad->total++;
        af->ok += (pf[c] >= 32768u) == (t[c] >= 32768u);
        ad->ok += (pd[c] >= 0.5) == (t[c] >= 32768u);
    }
}

static void test_logreg_learning(void **state)
{
    static int16_t xs[LEARN_PER_FRAME][NF], xt[LEARN_TEST][NF];
    static int lt[LEARN_TEST], ls[LEARN_PER_FRAME];
    k_logreg_sgd_params_t cfg = { 1 << 24, 1 << 17 };       /* lr 2^-7, decay 2^-14 */
    const k_logreg_sgd_params_ref_t rp = { 1.0 / 128.0, 1.0 / 16384.0 };
    double xd[NF], td[NC], pd[NC];
    uint32_t t[NC];
    uint16_t pf[NC];
    uint8_t mask;
    acc_t af0 = { 0, 0 }, ad0 = { 0, 0 }, af = { 0, 0 }, ad = { 0, 0 };
    int fr, k, c, j;
    (void)state;
    rng_state = 0x1ea2u;
    for (c = 0; c < NC; c++)
        for (j = 0; j < NF; j++)
            proto[c][j] = 0.3 + 0.4 * (double)(rnd() % 1001u) / 1000.0;
    for (k = 0; k < LEARN_TEST; k++) {
        lt[k] = (int)(rnd() % NC);
        make_sample(lt[k], xt[k]);
    }
    memset(&wa, 0, sizeof wa);
    memset(&w0a, 0, sizeof w0a);
    memset(&ra, 0, sizeof ra);
    memset(&r0, 0, sizeof r0);
    /* before training */
    for (k = 0; k < LEARN_TEST; k++) {
        for (j = 0; j < NF; j++)
            xd[j] = xt[k][j] / 16384.0;
        assert_int_equal(k_logreg_target(lt[k], 65536u, t, &mask), LRV_OK);
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, xt[k], pf), LRV_OK);
        assert_int_equal(k_logreg_forward_s16_ref(&ra, 1, xd, pd), LRV_OK);
        score(pf, pd, t, mask, &af0, &ad0);
    }
    for (fr = 0; fr < LEARN_FRAMES; fr++) {
        for (k = 0; k < LEARN_PER_FRAME; k++) {
            ls[k] = k % NC;
            make_sample(ls[k], xs[k]);
        }
        for (k = 0; k < LEARN_PER_FRAME; k++) {     /* one epoch, shuffled the same for both */
            int s = (int)((uint32_t)(k * 7919 + fr * 31) % LEARN_PER_FRAME);
            for (j = 0; j < NF; j++)
                xd[j] = xs[s][j] / 16384.0;
            assert_int_equal(k_logreg_target(ls[s], 65536u, t, &mask), LRV_OK);
            for (c = 0; c < NC; c++)
                td[c] = t[c] / 65536.0;
            assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, xs[s], t, mask, NULL, &wa), LRV_OK);
            assert_int_equal(k_logreg_sgd_s16_ref(&rp, &r0, xd, td, mask, NULL, &ra), LRV_OK);
        }
    }
    for (k = 0; k < LEARN_TEST; k++) {
        for (j = 0; j < NF; j++)
            xd[j] = xt[k][j] / 16384.0;
        assert_int_equal(k_logreg_target(lt[k], 65536u, t, &mask), LRV_OK);
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, xt[k], pf), LRV_OK);
        assert_int_equal(k_logreg_forward_s16_ref(&ra, 1, xd, pd), LRV_OK);
        score(pf, pd, t, mask, &af, &ad);
    }
    {
        double a0 = (double)af0.ok / af0.total, f = (double)af.ok / af.total, d = (double)ad.ok / ad.total;
        print_message("held-out decisions: untrained %.4f, fixed %.4f, float %.4f (%u decisions)\n",
                      a0, f, d, af.total);
        assert_true(d > 0.85);                       /* the problem is learnable */
        assert_true(d < 0.995);                      /* but not trivially */
        assert_true(a0 < 0.5);
        assert_true(fabs(f - d) <= 0.02);
    }
}

/* ---- golden hash, errors, heap -------------------------------------------------- */

static void test_logreg_golden_hash(void **state)
{
    k_logreg_sgd_params_t cfg = { 1 << 25, 1 << 12 };
    int16_t x[NF];
    uint32_t t[NC], h = 2166136261u;
    uint16_t p[NC];
    uint8_t mask;
    int it, c, j;
    (void)state;
    rng_state = 0x600d5eedu;
    rand_weights(&w0a, 1 << 22);
    wa = w0a;
    for (it = 0; it < 3000; it++) {
        int label;
        uint32_t prob;
        rand_x(x, it % 10 == 0);
        label = (int)(rnd() % 5u);                  /* the draws in a fixed order */
        prob = (uint32_t)rnd_range(30000, 65536);
        assert_int_equal(k_logreg_target(label, prob, t, &mask), LRV_OK);
        assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, mask, p, &wa), LRV_OK);
        for (c = 0; c < NC; c++)
            h = fnv1a_u32(h, p[c]);
    }
    for (c = 0; c < NC; c++) {
        for (j = 0; j < NF; j++)
            h = fnv1a_u32(h, (uint32_t)wa.w[c][j]);
        h = fnv1a_u32(h, (uint32_t)wa.b[c]);
    }
    print_message("k_logreg golden hash 0x%08x\n", (unsigned)h);
    assert_int_equal(h, GOLDEN_HASH);
}

static void test_logreg_bad_input(void **state)
{
    k_logreg_sgd_params_t cfg = { 1000, 1000 }, bad;
    int16_t x[NF];
    uint32_t t[NC] = { 65536u, 0u, 0u, 0u, 0u }, tt[NC] = { 7u, 7u, 7u, 7u, 7u };
    uint16_t p[NC] = { 7u, 7u, 7u, 7u, 7u };
    uint8_t mask = 0x77u;
    k_ctx_t c = g_ctx;
    (void)state;
    memset(x, 0, sizeof x);
    rand_weights(&wa, 1 << 20);
    memset(&w0a, 0, sizeof w0a);
    /* forward: ARG, SIZE, RANGE (the path) */
    assert_int_equal(k_logreg_forward_s16(NULL, &wa, 1, x, p), LRV_ERR_ARG);
    assert_int_equal(k_logreg_forward_s16(&c, NULL, 1, x, p), LRV_ERR_ARG);
    assert_int_equal(k_logreg_forward_s16(&c, &wa, 1, NULL, p), LRV_ERR_ARG);
    assert_int_equal(k_logreg_forward_s16(&c, &wa, 1, x, NULL), LRV_ERR_ARG);
    assert_int_equal(k_logreg_forward_s16(&c, &wa, -1, x, p), LRV_ERR_SIZE);
    assert_int_equal(k_logreg_forward_s16(&c, &wa, K_LOGREG_MAX_BATCH + 1, x, p), LRV_ERR_SIZE);
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_logreg_forward_s16(&c, &wa, 1, x, p), LRV_ERR_RANGE);
    assert_int_equal(k_logreg_forward_s16(&c, &wa, -1, x, p), LRV_ERR_SIZE);   /* SIZE before RANGE */
    assert_int_equal(p[0], 7u);
    assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 0, x, p), LRV_OK);
    assert_int_equal(p[0], 7u);
    /* sgd: ARG, then RANGE */
    wb = wa;
    assert_int_equal(k_logreg_sgd_s16(NULL, &cfg, &w0a, x, t, 1, p, &wa), LRV_ERR_ARG);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, NULL, &w0a, x, t, 1, p, &wa), LRV_ERR_ARG);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, NULL, x, t, 1, p, &wa), LRV_ERR_ARG);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, NULL, t, 1, p, &wa), LRV_ERR_ARG);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, NULL, 1, p, &wa), LRV_ERR_ARG);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 1, p, NULL), LRV_ERR_ARG);
    assert_int_equal(k_logreg_sgd_s16(&c, &cfg, &w0a, x, t, 1, p, &wa), LRV_ERR_RANGE);   /* the path */
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 0x20u, p, &wa), LRV_ERR_RANGE);   /* the mask */
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, NULL, &w0a, x, t, 0x20u, p, &wa), LRV_ERR_ARG);   /* ARG first */
    bad = cfg; bad.lr_q0_31 = -1;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &bad, &w0a, x, t, 1, p, &wa), LRV_ERR_RANGE);
    bad = cfg; bad.decay_q0_31 = INT32_MIN;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &bad, &w0a, x, t, 1, p, &wa), LRV_ERR_RANGE);
    t[4] = 65537u;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 1, p, &wa), LRV_ERR_RANGE);
    assert_memory_equal(&wa, &wb, sizeof wa);        /* nothing written on an error */
    assert_int_equal(p[0], 7u);
    t[4] = 65536u;
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, 0x1fu, NULL, &wa), LRV_OK);
    /* target: ARG, then RANGE (a label or probability outside its domain) */
    assert_int_equal(k_logreg_target(-1, 0u, tt, &mask), LRV_ERR_RANGE);
    assert_int_equal(k_logreg_target(5, 0u, tt, &mask), LRV_ERR_RANGE);
    assert_int_equal(k_logreg_target(0, 65537u, tt, &mask), LRV_ERR_RANGE);
    assert_int_equal(k_logreg_target(0, 0u, NULL, &mask), LRV_ERR_ARG);
    assert_int_equal(k_logreg_target(0, 0u, tt, NULL), LRV_ERR_ARG);
    assert_int_equal(k_logreg_target(5, 0u, NULL, &mask), LRV_ERR_ARG);   /* ARG first */
    assert_int_equal(tt[0], 7u);
    assert_int_equal(mask, 0x77u);
    {
        double xd[NF] = { 0 }, td[NC] = { 0 }, pd[NC] = { 7.0 };
        k_logreg_sgd_params_ref_t rp = { 0.1, 0.0 };
        assert_int_equal(k_logreg_forward_s16_ref(NULL, 1, xd, pd), LRV_ERR_ARG);
        assert_int_equal(k_logreg_forward_s16_ref(&ra, 1, NULL, pd), LRV_ERR_ARG);
        assert_int_equal(k_logreg_forward_s16_ref(&ra, 1, xd, NULL), LRV_ERR_ARG);
        assert_int_equal(k_logreg_forward_s16_ref(&ra, -1, xd, pd), LRV_ERR_SIZE);
        assert_int_equal(k_logreg_sgd_s16_ref(NULL, &r0, xd, td, 1, pd, &ra), LRV_ERR_ARG);
        assert_int_equal(k_logreg_sgd_s16_ref(&rp, NULL, xd, td, 1, pd, &ra), LRV_ERR_ARG);
        assert_int_equal(k_logreg_sgd_s16_ref(&rp, &r0, xd, td, 1, pd, NULL), LRV_ERR_ARG);
        assert_int_equal(k_logreg_sgd_s16_ref(&rp, &r0, xd, td, 0x40u, pd, &ra), LRV_ERR_RANGE);
        rp.lr = -1.0;
        assert_int_equal(k_logreg_sgd_s16_ref(&rp, &r0, xd, td, 1, pd, &ra), LRV_ERR_RANGE);
        rp.lr = 0.1;
        rp.decay = NAN;
        assert_int_equal(k_logreg_sgd_s16_ref(&rp, &r0, xd, td, 1, pd, &ra), LRV_ERR_RANGE);
        assert_true(pd[0] == 7.0);
    }
}

static void test_logreg_no_heap(void **state)
{
    k_logreg_sgd_params_t cfg = { 1 << 24, 1 << 14 };
    int16_t x[NF];
    uint32_t t[NC];
    uint16_t p[NC];
    uint8_t mask;
    (void)state;
    rng_state = 99u;
    rand_x(x, 0);
    rand_weights(&wa, 1 << 22);
    lrv_heap_guard_arm();
    assert_int_equal(k_logreg_target(LRV_CLASS_FOOTLINE, 65536u, t, &mask), LRV_OK);
    assert_int_equal(k_logreg_sgd_s16(&g_ctx, &cfg, &w0a, x, t, mask, p, &wa), LRV_OK);
    assert_int_equal(k_logreg_forward_s16(&g_ctx, &wa, 1, x, p), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

int main(void)
{
    if (k_ctx_init(&g_ctx, NULL, 0) != LRV_OK)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_logreg_sigmoid_nodes_golden),
        cmocka_unit_test(test_logreg_sigmoid_table_and_error),
        cmocka_unit_test(test_logreg_forward_vs_model),
        cmocka_unit_test(test_logreg_forward_vs_ref),
        cmocka_unit_test(test_logreg_x_from_q0_7),
        cmocka_unit_test(test_logreg_sgd_hand_step),
        cmocka_unit_test(test_logreg_sgd_ties),
        cmocka_unit_test(test_logreg_sgd_vs_model),
        cmocka_unit_test(test_logreg_sgd_vs_ref),
        cmocka_unit_test(test_logreg_decay_to_w0),
        cmocka_unit_test(test_logreg_target_and_mask),
        cmocka_unit_test(test_logreg_saturation_million),
        cmocka_unit_test(test_logreg_learning),
        cmocka_unit_test(test_logreg_golden_hash),
        cmocka_unit_test(test_logreg_bad_input),
        cmocka_unit_test(test_logreg_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
