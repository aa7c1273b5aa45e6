/* lrv_conv_weights_suite.h - the CMocka suite of one baked convolutional
 * extractor (weights/conv_<m>.c) and its default regression weights
 * (weights/w0_conv<_m>.c) against the golden vectors scripts/train_conv.py
 * wrote from the same training run (tests/golden_conv_<m>.h).  Included
 * once by each tests/test_conv_weights_<m>.c, which first includes that
 * method's three headers and defines CW_NAME, CW_CONV, CW_CONV_SIZE,
 * CW_CONV_SHA256, CW_W0, CW_W0_SIZE and CW_W0_SHA256.
 *
 * - the weights through k_convfeat_s16 on the golden validation windows
 *   give exactly the features the script computed (its integer model of
 *   the kernel, which it checked against lrv-dataset --features-conv on
 *   every labelled window), alone (row_w 25) and inside a wider row;
 * - k_convfeat_s16_ref with the trained float weights gives the script's float
 *   model features (to float rounding), and the fixed-point features are
 *   within GOLDEN_CONV_REF_MAX_ERR of them (the largest error the script
 *   measured over the whole validation split, rounded up), that bound
 *   within CW_MAX_ERR_BOUND, their mean error within CW_MEAN_ERR_BOUND, and
 *   W0's decision changes on at most CW_CHANGED_BOUND of the windows;
 * - k_convfeat_s16_ref with the stored weights as reals (int / 2^frac) is
 *   within the kernel's own rounding bound, derived from the weights;
 * - the weights are sane: scales in range and used (the largest tap fills
 *   int8), biases within K_CONVFEAT_BIAS_MAX, every kernel alive, and the
 *   integers are exactly the rounded float weights;
 * - W0 on those features gives the script's logits, finite, bounded
 *   probabilities that agree with the float twin, and the script's arg-max.
 * All from one run: the SHA-256 of the files and of the golden header agree.
 */
#ifndef LRV_CONV_WEIGHTS_SUITE_H
#define LRV_CONV_WEIGHTS_SUITE_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "k_convfeat_s16.h"
#include "k_logreg_s16.h"
#include "lrv_heap_guard.h"

#if !defined(CW_CONV) || !defined(CW_CONV_SIZE) || !defined(CW_CONV_SHA256) || !defined(CW_W0) || \
    !defined(CW_W0_SIZE) || !defined(CW_W0_SHA256) || !defined(CW_NAME)
#error "define CW_NAME, CW_CONV, CW_CONV_SIZE, CW_CONV_SHA256, CW_W0, CW_W0_SIZE, CW_W0_SHA256 first"
#endif

/* Bounds every baked extractor must meet on the golden validation windows
 * (design bounds, the same for every method; the script's measured figures
 * over the whole validation split are in each weights file's banner):
 *  - the largest fixed-vs-float error the script measured over the whole
 *    validation split (GOLDEN_CONV_REF_MAX_ERR, which bounds every golden
 *    feature) is at most CW_MAX_ERR_BOUND of the [-1, 1] feature range;
 *  - the mean absolute error over the golden windows' features is at most
 *    CW_MEAN_ERR_BOUND;
 *  - W0's decision (arg-max of the five regressions) on the float model's
 *    features differs from its decision on the fixed-point features for at
 *    most CW_CHANGED_BOUND of the golden windows (measured over the whole
 *    validation split: 1.6-6.5% by method, so on 32 golden windows about
 *    two; 20% allows six). */
#define CW_MAX_ERR_BOUND 0.25
#define CW_MEAN_ERR_BOUND 0.02
#define CW_CHANGED_BOUND 0.20

#define NF K_CONVFEAT_FEATURES
#define WIN_LEN (K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * K_CONVFEAT_WIN_W)

static int16_t scratch[K_CONVFEAT_S16_BUFFER_SIZE(K_CONVFEAT_WIN_W) / sizeof(int16_t)];
static double ref_scratch[K_CONVFEAT_S16_REF_BUFFER_SIZE / sizeof(double)];
static k_ctx_t g_ctx, g_rctx;         /* over scratch and ref_scratch, made in main */
#define CW_WIN_DIMS ((k_dims_t){ K_CONVFEAT_WIN_W, K_CONVFEAT_IN_H })

/* round(x), ties away from zero, exact for |x| < 2^52 */
static double round_away(double x)
{
    return x < 0 ? -floor(-x + 0.5) : floor(x + 0.5);
}

static void test_conv_weights_one_run(void **state)
{
    (void)state;
    assert_string_equal(CW_CONV_SHA256, GOLDEN_CONV_SHA256);
    assert_string_equal(CW_W0_SHA256, GOLDEN_CONV_SHA256);
    assert_int_equal(strlen(CW_CONV_SHA256), 64);
    assert_int_equal(CW_CONV_SIZE, sizeof(k_convfeat_weights_t));
    assert_int_equal(CW_W0_SIZE, sizeof(k_logreg_weights_t));
}

static void test_conv_weights_sane(void **state)
{
    const k_convfeat_weights_t *w = &CW_CONV;
    const k_convfeat_weights_ref_t *r = &golden_conv_ref_weights;
    const double s1 = ldexp(1.0, w->w1_frac), s2 = ldexp(1.0, w->w2_frac);
    int m, t, o, i, j, max1 = 0, max2 = 0;
    (void)state;
    assert_in_range(w->w1_frac, 4, 15);
    assert_in_range(w->w2_frac, 0, 15);
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        int nz = 0;
        assert_true(w->b1[m] >= -K_CONVFEAT_BIAS_MAX && w->b1[m] <= K_CONVFEAT_BIAS_MAX);
        assert_true((double)w->b1[m] == round_away((double)r->b1[m] * s1 * 1024.0));
        for (i = 0; i < K_CONVFEAT_K1_H; i++)
            for (j = 0; j < K_CONVFEAT_K1_W; j++) {
                const int v = w->w1[m][i][j];
                nz += v != 0;
                max1 = v > max1 ? v : -v > max1 ? -v : max1;
                if ((double)v != round_away((double)r->w1[m][i][j] * s1))
                    fail_msg("w1[%d][%d][%d] = %d, float %.9g * 2^%d", m, i, j, v, (double)r->w1[m][i][j], w->w1_frac);
            }
        assert_true(nz > K_CONVFEAT_K1_H * K_CONVFEAT_K1_W / 2);   /* a live kernel, not a few taps */
    }
    for (t = 0; t < K_CONVFEAT_KERNELS2; t++) {
        int nz = 0;
        for (i = 0; i < K_CONVFEAT_K2_H; i++)
            for (j = 0; j < K_CONVFEAT_K2_W; j++) {
                const int v = w->w2[t][i][j];
                nz += v != 0;
                max2 = v > max2 ? v : -v > max2 ? -v : max2;
                if ((double)v != round_away((double)r->w2[t][i][j] * s2))
                    fail_msg("w2[%d][%d][%d] = %d, float %.9g * 2^%d", t, i, j, v, (double)r->w2[t][i][j], w->w2_frac);
            }
        assert_true(nz > 0);
    }
    for (o = 0; o < NF; o++) {
        assert_true(w->b2[o] >= -K_CONVFEAT_BIAS_MAX && w->b2[o] <= K_CONVFEAT_BIAS_MAX);
        assert_true((double)w->b2[o] == round_away((double)r->b2[o] * s2 * 16384.0));
    }
    /* The scale uses int8: the largest tap needs its top bit (a frac one
     * lower would waste a bit of every tap), unless the frac is already at
     * its top. */
    print_message("w1_frac %d, largest |w1| %d; w2_frac %d, largest |w2| %d\n", w->w1_frac, max1, w->w2_frac, max2);
    assert_true(w->w1_frac == 15 || (max1 >= 64 && max1 <= 128));
    assert_true(w->w2_frac == 15 || (max2 >= 64 && max2 <= 128));
}

static void test_conv_weights_golden_exact(void **state)
{
    int k, o, n, sat = 0, zero = 0;
    (void)state;
    for (k = 0; k < GOLDEN_CONV_N; k++) {
        int16_t f[NF];
        memset(f, 0x55, sizeof f);
        assert_int_equal(k_convfeat_s16(&g_ctx, &CW_CONV, CW_WIN_DIMS, golden_conv_windows[k], f, &n), LRV_OK);
        assert_int_equal(n, 1);
        for (o = 0; o < NF; o++) {
            if (f[o] != golden_conv_features[k][o])
                fail_msg("window %d (label %d) feature %d: %d, golden %d", k, golden_conv_label[k], o, f[o],
                         golden_conv_features[k][o]);
            sat += f[o] == K_CONVFEAT_ONE || f[o] == -K_CONVFEAT_ONE;
            zero += f[o] == 0;
        }
    }
    /* features that are all saturated or all zero would make the match prove
     * little; a quarter in the linear range still checks thousands of sums
     * (the fine-tuned DrLIM features are 40-60% saturated: DrLIM leaves some
     * of its features dead and fine-tuning keeps them so) */
    print_message("golden: %d windows, %d of %d features saturated, %d zero\n", GOLDEN_CONV_N, sat, GOLDEN_CONV_N * NF,
                  zero);
    assert_true(sat < GOLDEN_CONV_N * NF * 3 / 4);
    assert_true(zero < GOLDEN_CONV_N * NF / 10);
}

/* The same windows as one pyramid row: windows side by side on the 4-column
 * step cannot be laid out (they overlap), so each is embedded alone in a
 * wider row at column 4k and must give the same vector there. */
static void test_conv_weights_in_row(void **state)
{
    enum { RW = 57 };   /* N_OUT = 9 */
    static int16_t row[K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * RW];
    static int16_t rscratch[K_CONVFEAT_S16_BUFFER_SIZE(RW) / sizeof(int16_t)];
    static int16_t f[K_CONVFEAT_N_OUT(RW) * NF];
    int k, c, r, x, n;
    k_ctx_t rc;
    (void)state;
    assert_int_equal(k_ctx_init(&rc, rscratch, sizeof rscratch), LRV_OK);
    for (k = 0; k < GOLDEN_CONV_N; k++) {
        const int col = 4 * (k % K_CONVFEAT_N_OUT(RW));
        for (c = 0; c < K_CONVFEAT_IN_C; c++)
            for (r = 0; r < K_CONVFEAT_IN_H; r++)
                for (x = 0; x < RW; x++) {
                    const int wx = x - col;
                    row[(c * K_CONVFEAT_IN_H + r) * RW + x] =
                        wx >= 0 && wx < K_CONVFEAT_WIN_W
                            ? golden_conv_windows[k][(c * K_CONVFEAT_IN_H + r) * K_CONVFEAT_WIN_W + wx]
                            : (int16_t)(c == 0 ? 1024 : 0);
                }
        assert_int_equal(k_convfeat_s16(&rc, &CW_CONV, ((k_dims_t){ RW, K_CONVFEAT_IN_H }), row, f, &n), LRV_OK);
        assert_int_equal(n, K_CONVFEAT_N_OUT(RW));
        assert_memory_equal(f + (size_t)(col / 4) * NF, golden_conv_features[k], sizeof golden_conv_features[k]);
    }
}

static void test_conv_weights_vs_ref(void **state)
{
    static float xf[WIN_LEN];
    double worst = 0.0, worst_model = 0.0;
    int k, i, n;
    (void)state;
    for (k = 0; k < GOLDEN_CONV_N; k++) {
        float f[NF];
        for (i = 0; i < WIN_LEN; i++)
            xf[i] = (float)golden_conv_windows[k][i] / 1024.0f;   /* Q5.10, exact */
        assert_int_equal(k_convfeat_s16_ref(&g_rctx, &golden_conv_ref_weights, CW_WIN_DIMS, xf, f, &n), LRV_OK);
        assert_int_equal(n, 1);
        for (i = 0; i < NF; i++) {
            const double dm = fabs((double)f[i] - (double)golden_conv_ref_features[k][i]);
            const double dq = fabs((double)golden_conv_features[k][i] / 16384.0 - (double)f[i]);
            assert_true(isfinite(f[i]) && f[i] >= -1.0f && f[i] <= 1.0f);
            /* the script's float64 PyTorch model and the C twin: the same sums in another order */
            if (dm > 1e-6)
                fail_msg("window %d feature %d: k_convfeat_s16_ref %.9g, script %.9g", k, i, (double)f[i],
                         (double)golden_conv_ref_features[k][i]);
            if (dq > GOLDEN_CONV_REF_MAX_ERR)
                fail_msg("window %d feature %d: fixed %.6f, float %.6f, error %.6f > %.6f", k, i,
                         golden_conv_features[k][i] / 16384.0, (double)f[i], dq, GOLDEN_CONV_REF_MAX_ERR);
            worst = dq > worst ? dq : worst;
            worst_model = dm > worst_model ? dm : worst_model;
        }
    }
    print_message("fixed vs float: max %.6f (bound %.6f); k_convfeat_s16_ref vs the script's model: max %.3g\n", worst,
                  GOLDEN_CONV_REF_MAX_ERR, worst_model);
    assert_true(worst > 0.0);   /* the quantised weights are not the float ones: a zero would mean no test */
}

/* k_convfeat_s16_ref with the stored weights themselves as reals (int / 2^frac,
 * exact in float: the script checks the biases fit 24 bits): the kernel then
 * differs only by its own rounding.  Each pooled value is rounded once
 * (<= 2^-15; hardtanh and max are 1-Lipschitz), and that error reaches
 * output o through its layer-2 taps, so
 *   |fixed - ref| <= 2^-15 * (1 + sum over o's taps of |w2| / 2^w2_frac)
 * plus float rounding of the ref's result (2^-25). */
static void test_conv_weights_vs_ref_stored(void **state)
{
    static k_convfeat_weights_ref_t dq;
    static float xf[WIN_LEN];
    const k_convfeat_weights_t *w = &CW_CONV;
    double bound[NF], worst = 0.0, worst_ratio = 0.0;
    int m, t, o, i, j, k, n;
    (void)state;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        assert_true(w->b1[m] > -(1 << 24) && w->b1[m] < (1 << 24));
        dq.b1[m] = (float)ldexp((double)w->b1[m], -(10 + w->w1_frac));
        for (i = 0; i < K_CONVFEAT_K1_H; i++)
            for (j = 0; j < K_CONVFEAT_K1_W; j++)
                dq.w1[m][i][j] = (float)ldexp((double)w->w1[m][i][j], -w->w1_frac);
    }
    for (o = 0; o < NF; o++) {
        assert_true(w->b2[o] > -(1 << 24) && w->b2[o] < (1 << 24));
        dq.b2[o] = (float)ldexp((double)w->b2[o], -(14 + w->w2_frac));
        bound[o] = 1.0;
    }
    for (t = 0; t < K_CONVFEAT_KERNELS2; t++)
        for (i = 0; i < K_CONVFEAT_K2_H; i++)
            for (j = 0; j < K_CONVFEAT_K2_W; j++) {
                dq.w2[t][i][j] = (float)ldexp((double)w->w2[t][i][j], -w->w2_frac);
                bound[k_convfeat_table[t][1]] += fabs((double)dq.w2[t][i][j]);
            }
    for (o = 0; o < NF; o++)
        bound[o] = bound[o] / 32768.0 + 1.0 / 33554432.0;
    for (k = 0; k < GOLDEN_CONV_N; k++) {
        float f[NF];
        for (i = 0; i < WIN_LEN; i++)
            xf[i] = (float)golden_conv_windows[k][i] / 1024.0f;
        assert_int_equal(k_convfeat_s16_ref(&g_rctx, &dq, CW_WIN_DIMS, xf, f, &n), LRV_OK);
        for (o = 0; o < NF; o++) {
            const double d = fabs((double)golden_conv_features[k][o] / 16384.0 - (double)f[o]);
            if (d > bound[o])
                fail_msg("window %d feature %d: fixed %.6f, float twin of the stored weights %.6f, error %.3g > %.3g", k,
                         o, golden_conv_features[k][o] / 16384.0, (double)f[o], d, bound[o]);
            worst = d > worst ? d : worst;
            worst_ratio = d / bound[o] > worst_ratio ? d / bound[o] : worst_ratio;
        }
    }
    print_message("fixed vs the float twin of the stored weights: max %.3g (%.2f LSB), at most %.0f%% of its bound\n",
                  worst, worst * 16384.0, 100.0 * worst_ratio);
}

static void test_w0_conv_on_golden(void **state)
{
    static k_logreg_weights_ref_t rw;
    int k, c, j;
    (void)state;
    for (c = 0; c < K_LOGREG_CLASSES; c++) {
        for (j = 0; j < K_LOGREG_FEATURES; j++) {
            assert_true(CW_W0.w[c][j] >= -K_LOGREG_W_MAX && CW_W0.w[c][j] <= K_LOGREG_W_MAX);
            rw.w[c][j] = ldexp((double)CW_W0.w[c][j], -K_LOGREG_W_FRAC);
        }
        assert_true(CW_W0.b[c] >= -K_LOGREG_W_MAX && CW_W0.b[c] <= K_LOGREG_W_MAX);
        rw.b[c] = ldexp((double)CW_W0.b[c], -K_LOGREG_W_FRAC);
    }
    for (k = 0; k < GOLDEN_CONV_N; k++) {
        uint16_t p[K_LOGREG_CLASSES];
        double x[K_LOGREG_FEATURES], pr[K_LOGREG_CLASSES];
        double z[K_LOGREG_CLASSES];
        int best = 0;
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            x[j] = golden_conv_features[k][j] / 16384.0;
        for (c = 0; c < K_LOGREG_CLASSES; c++) {
            z[c] = rw.b[c];
            for (j = 0; j < K_LOGREG_FEATURES; j++)
                z[c] += rw.w[c][j] * x[j];
            assert_true(isfinite(z[c]));
            if (fabs(z[c] - golden_w0_logits[k][c]) > 1e-9)
                fail_msg("window %d class %d: logit %.17g, script %.17g", k, c, z[c], golden_w0_logits[k][c]);
            best = z[c] > z[best] ? c : best;
        }
        /* the script kept windows whose two best logits are >= 1e-3 apart,
         * so summation order cannot swap them */
        assert_int_equal(best, golden_w0_argmax[k]);
        assert_int_equal(k_logreg_forward_s16(&g_ctx, &CW_W0, 1, golden_conv_features[k], p), LRV_OK);
        assert_int_equal(k_logreg_forward_s16_ref(&rw, 1, x, pr), LRV_OK);
        for (c = 0; c < K_LOGREG_CLASSES; c++) {
            assert_true(isfinite(pr[c]) && pr[c] > 0.0 && pr[c] < 1.0);
            /* k_logreg_s16.h: <= 0.56 LSB where not clamped, +1 LSB at the clamp */
            assert_true(fabs((double)p[c] - pr[c] * 65536.0) <= 1.6);
            /* the fixed sigmoid is monotone in the exact logit: the arg-max holds */
            assert_true(p[best] >= p[c]);
        }
    }
}

/* The classifier's view of the fixed-point error: W0's decision on the
 * float model's features against its decision on the kernel's, and the mean
 * feature error, over the golden windows (CW_*_BOUND above). */
static void test_conv_weights_decisions(void **state)
{
    static k_logreg_weights_ref_t rw;
    double sum = 0.0;
    int k, c, j, changed = 0;
    (void)state;
    assert_true(GOLDEN_CONV_REF_MAX_ERR <= CW_MAX_ERR_BOUND);
    for (c = 0; c < K_LOGREG_CLASSES; c++) {
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            rw.w[c][j] = ldexp((double)CW_W0.w[c][j], -K_LOGREG_W_FRAC);
        rw.b[c] = ldexp((double)CW_W0.b[c], -K_LOGREG_W_FRAC);
    }
    for (k = 0; k < GOLDEN_CONV_N; k++) {
        double xq[K_LOGREG_FEATURES], xf[K_LOGREG_FEATURES], pq[K_LOGREG_CLASSES], pf[K_LOGREG_CLASSES];
        int bq = 0, bf = 0;
        for (j = 0; j < K_LOGREG_FEATURES; j++) {
            xq[j] = golden_conv_features[k][j] / 16384.0;
            xf[j] = (double)golden_conv_ref_features[k][j];
            sum += fabs(xq[j] - xf[j]);
        }
        assert_int_equal(k_logreg_forward_s16_ref(&rw, 1, xq, pq), LRV_OK);
        assert_int_equal(k_logreg_forward_s16_ref(&rw, 1, xf, pf), LRV_OK);
        for (c = 1; c < K_LOGREG_CLASSES; c++) {
            bq = pq[c] > pq[bq] ? c : bq;
            bf = pf[c] > pf[bf] ? c : bf;
        }
        changed += bq != bf;
    }
    const double mean = sum / ((double)GOLDEN_CONV_N * K_LOGREG_FEATURES);
    print_message(CW_NAME ": %d golden windows: mean |fixed - float| %.5f (bound %.3f); W0 decision changed on %d "
                  "(bound %.0f%%); max over the validation split %.5f (bound %.3f)\n",
                  GOLDEN_CONV_N, mean, CW_MEAN_ERR_BOUND, changed, 100.0 * CW_CHANGED_BOUND, GOLDEN_CONV_REF_MAX_ERR,
                  CW_MAX_ERR_BOUND);
    assert_true(mean > 0.0);
    assert_true(mean <= CW_MEAN_ERR_BOUND);
    assert_true((double)changed <= CW_CHANGED_BOUND * GOLDEN_CONV_N);
}

static void test_conv_weights_no_heap(void **state)
{
    int16_t f[NF];
    uint16_t p[K_LOGREG_CLASSES];
    int n;
    (void)state;
    lrv_heap_guard_arm();
    assert_int_equal(k_convfeat_s16(&g_ctx, &CW_CONV, CW_WIN_DIMS, golden_conv_windows[0], f, &n), LRV_OK);
    assert_int_equal(k_logreg_forward_s16(&g_ctx, &CW_W0, 1, f, p), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

int main(void)
{
    print_message("extractor " CW_NAME "\n");
    if (k_ctx_init(&g_ctx, scratch, sizeof scratch) != LRV_OK ||
        k_ctx_init(&g_rctx, ref_scratch, sizeof ref_scratch) != LRV_OK)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conv_weights_one_run),
        cmocka_unit_test(test_conv_weights_sane),
        cmocka_unit_test(test_conv_weights_golden_exact),
        cmocka_unit_test(test_conv_weights_in_row),
        cmocka_unit_test(test_conv_weights_vs_ref),
        cmocka_unit_test(test_conv_weights_vs_ref_stored),
        cmocka_unit_test(test_w0_conv_on_golden),
        cmocka_unit_test(test_conv_weights_decisions),
        cmocka_unit_test(test_conv_weights_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

#endif
