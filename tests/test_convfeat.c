/* test_convfeat.c - k_convfeat_s16 against an independent integer model, its
 * float twin, hand-computed cases, the connection table's invariants and a
 * cross-target golden hash.
 *
 * The model (model_window) runs the network the obvious way on one 3x12x25
 * window: 64-bit sums, its own rounding (ties away from zero by unsigned
 * division), hardtanh clamp on every layer-1 value, then max pooling, then
 * layer 2 by scanning the whole table for each output.  The kernel computes
 * whole rows, in int32, pooling before requantising, in 16-column blocks:
 * they must agree exactly for every window on a 4-column step.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "k_convfeat_s16.h"
#include "lrv_fixed.h"
#include "lrv_heap_guard.h"

#define NF K_CONVFEAT_FEATURES
#define NK K_CONVFEAT_KERNELS2
#define MAXW 512
#define PLANE_LEN(w) ((size_t)K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * (size_t)(w))
#define MAX_NOUT K_CONVFEAT_N_OUT(MAXW)

/* Golden FNV-1a of the features of golden_setup() at widths 512 and 133,
 * features as little-endian int16 (Q1.14).  Computed by this kernel on x86-64 and
 * checked to be identical on aarch64 and i686 (qemu). */
#define GOLDEN_HASH_512 0x1b64c143u
#define GOLDEN_HASH_133 0x657d4df6u

/* Big buffers are static: CMocka's default stack is the process stack, but
 * qemu-i386 stacks are small enough to keep these off it. */
static k_convfeat_weights_t qw;
static k_convfeat_weights_ref_t fw;
static int16_t yuv[PLANE_LEN(MAXW)];
static int16_t win[PLANE_LEN(K_CONVFEAT_WIN_W)];
static float yuv_f[PLANE_LEN(MAXW)];
static int16_t feat[MAX_NOUT * NF];
static int16_t feat1[NF];
static float feat_f[MAX_NOUT * NF];
static int16_t scratch[K_CONVFEAT_S16_BUFFER_SIZE(MAXW) / 2 + 8];
static double rscratch[K_CONVFEAT_S16_REF_BUFFER_SIZE / sizeof(double)];
static k_ctx_t g_ctx, g_rctx;         /* over scratch and rscratch, made in main */

#define DIMS(w) ((k_dims_t){ (w), K_CONVFEAT_IN_H })

/* ---- random numbers (xorshift32) -------------------------------------------- */

static uint32_t rng;

static uint32_t rnd32(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
}

/* Uniform integer in [lo, hi]. */
static int32_t rnd_int(int32_t lo, int32_t hi)
{
    uint32_t range = (uint32_t)((int64_t)hi - (int64_t)lo + 1);
    return (int32_t)((int64_t)lo + (int64_t)(rnd32() % range));
}

/* Uniform in [-a, a]. */
static double rnd_sym(double a)
{
    return a * (2.0 * (double)(rnd32() >> 8) / 16777215.0 - 1.0);
}

static uint32_t fnv1a(uint32_t h, const int16_t *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        uint16_t u = (uint16_t)v[i];
        h = (h ^ (u & 0xffu)) * 16777619u;
        h = (h ^ (u >> 8)) * 16777619u;
    }
    return h;
}

/* ---- the independent model ------------------------------------------------- */

/* a / 2^s rounded to nearest, ties away from zero, s in 0..30. */
static int64_t model_round(int64_t a, int s)
{
    uint64_t mag = a < 0 ? (uint64_t)(-a) : (uint64_t)a, d = (uint64_t)1 << s;
    mag = (mag + d / 2u) / d;
    if (s == 0)
        return a;
    return a < 0 ? -(int64_t)mag : (int64_t)mag;
}

/* Q1.14 with hardtanh: clamp to [-1, 1] = [-16384, 16384]. */
static int64_t model_q1_14(int64_t a, int s)
{
    int64_t v = model_round(a, s);
    return v > 16384 ? 16384 : v < -16384 ? -16384 : v;
}

static int model_channel(int m)
{
    return m < 8 ? 0 : m < 14 ? 1 : 2;
}

/* Features of the window at columns x0 .. x0 + 24 of a row of width row_w. */
static void model_window(const k_convfeat_weights_t *w, const int16_t *in, int row_w, int x0, int16_t out[NF])
{
    int64_t l1[6][20];
    int64_t pooled[20][6][5];
    int m, r, x, i, j, p, o, t;
    for (m = 0; m < 20; m++) {
        const int16_t *plane = in + (size_t)model_channel(m) * 12 * (size_t)row_w;
        for (r = 0; r < 6; r++)
            for (x = 0; x < 20; x++) {
                int64_t a = w->b1[m];
                for (i = 0; i < 7; i++)
                    for (j = 0; j < 6; j++)
                        a += (int64_t)w->w1[m][i][j] * plane[(r + i) * row_w + x0 + x + j];
                l1[r][x] = model_q1_14(a, w->w1_frac - 4);
            }
        for (r = 0; r < 6; r++)
            for (p = 0; p < 5; p++) {
                int64_t mx = l1[r][4 * p];
                for (i = 1; i < 4; i++)
                    if (l1[r][4 * p + i] > mx)
                        mx = l1[r][4 * p + i];
                pooled[m][r][p] = mx;
            }
    }
    for (o = 0; o < NF; o++) {
        int64_t a = w->b2[o];
        for (t = 0; t < NK; t++) {
            if (k_convfeat_table[t][1] != o)
                continue;
            for (i = 0; i < 6; i++)
                for (j = 0; j < 5; j++)
                    a += (int64_t)w->w2[t][i][j] * pooled[k_convfeat_table[t][0]][i][j];
        }
        out[o] = (int16_t)model_q1_14(a, w->w2_frac);
    }
}

/* ---- fixtures ------------------------------------------------------------------- */

static void random_weights(k_convfeat_weights_t *w, int lo, int hi, int32_t bias_mag, int f1, int f2)
{
    int m, i, j, t;
    for (m = 0; m < 20; m++) {
        for (i = 0; i < 7; i++)
            for (j = 0; j < 6; j++)
                w->w1[m][i][j] = (int8_t)rnd_int(lo, hi);
        w->b1[m] = rnd_int(-bias_mag, bias_mag);
    }
    for (t = 0; t < NK; t++)
        for (i = 0; i < 6; i++)
            for (j = 0; j < 5; j++)
                w->w2[t][i][j] = (int8_t)rnd_int(lo, hi);
    for (m = 0; m < NF; m++)
        w->b2[m] = rnd_int(-bias_mag, bias_mag);
    w->w1_frac = f1;
    w->w2_frac = f2;
}

static void random_input(int16_t *in, int row_w, int32_t lo, int32_t hi)
{
    size_t i;
    for (i = 0; i < PLANE_LEN(row_w); i++)
        in[i] = (int16_t)rnd_int(lo, hi);
}

/* Runs the kernel on in and checks every window against the model. */
static void check_row_vs_model(const k_convfeat_weights_t *w, const int16_t *in, int row_w)
{
    int n = -1, k, o;
    int16_t want[NF];
    assert_int_equal(k_convfeat_s16(&g_ctx, w, DIMS(row_w), in, feat, &n), LRV_OK);
    assert_int_equal(n, (row_w - 5) / 4 - 4);
    for (k = 0; k < n; k++) {
        model_window(w, in, row_w, 4 * k, want);
        for (o = 0; o < NF; o++)
            if (feat[k * NF + o] != want[o])
                fail_msg("width %d, window %d, feature %d: %d, model %d", row_w, k, o,
                         feat[k * NF + o], want[o]);
    }
}

/* Widths covering every layer-1 tail (4P mod 16 = 0, 4, 8, 12) and many
 * layer-2 tails (N mod 16). */
static const int widths[] = { 25, 26, 28, 29, 32, 33, 37, 41, 45, 64, 69, 85, 89, 100, 133, 256, 301, 512 };
#define N_WIDTHS ((int)(sizeof widths / sizeof widths[0]))

/* ---- the table ------------------------------------------------------------------ */

static void test_convfeat_table(void **state)
{
    int t, o, m, a, b;
    int count[NF] = { 0 }, use[20] = { 0 };
    uint32_t set[NF] = { 0 };
    (void)state;
    assert_int_equal(sizeof k_convfeat_table / sizeof k_convfeat_table[0], 369);
    for (t = 0; t < NK; t++) {
        int in = k_convfeat_table[t][0], out = k_convfeat_table[t][1];
        assert_true(in < 20 && out < NF);
        /* Y, U, V separation */
        if (out < 50) assert_int_equal(model_channel(in), 0);
        else if (out < 75) assert_int_equal(model_channel(in), 1);
        else assert_int_equal(model_channel(in), 2);
        /* sorted by output, then input: each pair once */
        if (t > 0) {
            int pin = k_convfeat_table[t - 1][0], pout = k_convfeat_table[t - 1][1];
            assert_true(out > pout || (out == pout && in > pin));
        }
        count[out]++;
        use[in]++;
        set[out] |= 1u << in;
    }
    for (o = 0; o < NF; o++) {
        int want = o < 50 ? 4 : o < 66 ? 3 : o < 75 ? 4 : o < 90 ? 3 : 4;
        if (count[o] != want)
            fail_msg("output %d has %d inputs, want %d", o, count[o], want);
        assert_true(count[o] <= K_CONVFEAT_MAX_IN2);
        for (a = 0; a < o; a++)
            if (set[a] == set[o])
                fail_msg("outputs %d and %d share an input set", a, o);
    }
    for (m = 0; m < 8; m++) assert_int_equal(use[m], 25);
    for (m = 8; m < 14; m++) assert_int_equal(use[m], 14);
    {
        int n15 = 0;
        for (m = 14; m < 20; m++) {
            assert_true(use[m] == 14 || use[m] == 15);
            n15 += use[m] == 15;
        }
        assert_int_equal(n15, 1);
    }
    /* outputs shared by each pair of maps of one channel: 10-11 Y, 6-7 U, 6-8 V */
    for (a = 0; a < 20; a++)
        for (b = a + 1; b < 20; b++) {
            int c = model_channel(a), shared = 0, lo = c == 0 ? 10 : 6, hi = c == 0 ? 11 : c == 1 ? 7 : 8;
            if (model_channel(b) != c)
                continue;
            for (o = 0; o < NF; o++)
                shared += (set[o] >> a & 1u) && (set[o] >> b & 1u);
            if (shared < lo || shared > hi)
                fail_msg("maps %d and %d share %d outputs, want %d..%d", a, b, shared, lo, hi);
        }
    /* the totals of the seed: 200 + 84 + 85 */
    for (o = 0, t = 0; o < 50; o++) t += count[o];
    assert_int_equal(t, 200);
    for (t = 0; o < 75; o++) t += count[o];
    assert_int_equal(t, 84);
    for (t = 0; o < 100; o++) t += count[o];
    assert_int_equal(t, 85);
    assert_int_equal(K_CONVFEAT_MAP_CHANNEL(7), 0);
    assert_int_equal(K_CONVFEAT_MAP_CHANNEL(8), 1);
    assert_int_equal(K_CONVFEAT_MAP_CHANNEL(13), 1);
    assert_int_equal(K_CONVFEAT_MAP_CHANNEL(14), 2);
}

/* ---- sizes ------------------------------------------------------------------------ */

static void test_convfeat_sizes(void **state)
{
    (void)state;
    assert_int_equal(K_CONVFEAT_N_OUT(25), 1);
    assert_int_equal(K_CONVFEAT_N_OUT(28), 1);
    assert_int_equal(K_CONVFEAT_N_OUT(29), 2);
    assert_int_equal(K_CONVFEAT_N_OUT(512), 122);
    assert_int_equal(K_CONVFEAT_POOLED_W(512), 126);
    assert_int_equal(k_convfeat_s16_get_buffer_size(DIMS(25)), 20u * 6u * 5u * 2u);
    assert_int_equal(k_convfeat_s16_get_buffer_size(DIMS(512)), 20u * 6u * 126u * 2u);
    assert_int_equal(k_convfeat_s16_get_buffer_size(DIMS(512)), K_CONVFEAT_S16_BUFFER_SIZE(512));
    assert_int_equal(k_convfeat_s16_get_buffer_size(DIMS(24)), 0u);
    assert_int_equal(k_convfeat_s16_get_buffer_size(DIMS(0)), 0u);
    assert_int_equal(k_convfeat_s16_get_buffer_size(DIMS(-5)), 0u);
    assert_int_equal(k_convfeat_s16_get_buffer_size(DIMS(K_CONVFEAT_MAX_W + 1)), 0u);
    assert_true(k_convfeat_s16_get_buffer_size(DIMS(K_CONVFEAT_MAX_W)) > 0u);
    assert_int_equal(k_convfeat_s16_get_buffer_size(((k_dims_t){ 512, 11 })), 0u);
    assert_int_equal(k_convfeat_s16_get_buffer_size(((k_dims_t){ 512, 0 })), 0u);
}

/* ---- a hand-computed case ------------------------------------------------------ */

/* One tap on Y row 0, shift 1: layer-1 columns 0..3 see -3, 3, 1, -5 -> -1.5,
 * 1.5, 0.5, -2.5 -> rounded -2, 2, 1, -3, pooled max 2.  One layer-2 tap
 * (kernel 0: map 0 -> output 0) at shift 0 adds it to b2[0] = 5 -> 7; the
 * other maps and outputs see only their biases. */
static void test_convfeat_hand(void **state)
{
    int n, o;
    (void)state;
    memset(&qw, 0, sizeof qw);
    memset(yuv, 0, sizeof yuv);
    qw.w1_frac = 5;                   /* shift1 = 1 */
    qw.w2_frac = 0;
    qw.w1[0][0][0] = 1;
    qw.w2[0][0][0] = 1;
    for (o = 0; o < NF; o++)
        qw.b2[o] = o - 40;
    qw.b2[0] = 5;
    qw.b1[3] = 3;                     /* map 3: 1.5 -> 2 everywhere; no tap reads it */
    yuv[0] = -3; yuv[1] = 3; yuv[2] = 1; yuv[3] = -5;
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(25), yuv, feat, &n), LRV_OK);
    assert_int_equal(n, 1);
    assert_int_equal(feat[0], 7);
    for (o = 1; o < NF; o++)
        assert_int_equal(feat[o], o - 40);
    /* the negative tie: -1 * 3 -> -1.5 -> -2 everywhere; max -2 */
    qw.w1[0][0][0] = -1;
    yuv[0] = 3; yuv[1] = 3; yuv[2] = 3; yuv[3] = 3;
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(25), yuv, feat, &n), LRV_OK);
    assert_int_equal(feat[0], 3);
    /* shift2 = 2: (5 - 2) / 4 = 0.75 -> 1; b2[1] = -39 / 4 = -9.75 -> -10; -38/4 = -9.5 -> -10 */
    qw.w2_frac = 2;
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(25), yuv, feat, &n), LRV_OK);
    assert_int_equal(feat[0], 1);
    assert_int_equal(feat[1], -10);
    assert_int_equal(feat[2], -10);
    assert_int_equal(feat[3], -9);    /* -37 / 4 = -9.25 */
}

/* ---- golden vectors from the model ----------------------------------------------- */

static void test_convfeat_vs_model(void **state)
{
    int wi;
    (void)state;
    rng = 0x2545f491u;
    for (wi = 0; wi < N_WIDTHS; wi++) {
        /* full-range int8 weights, Q5.10 inputs in [-8, 8), biases up to 2^22 */
        int f1 = 4 + wi % 12, f2 = wi % 16;
        random_weights(&qw, -128, 127, 1 << 22, f1, f2);
        random_input(yuv, widths[wi], -8192, 8191);
        check_row_vs_model(&qw, yuv, widths[wi]);
    }
    /* trained-like scales: small weights, shifts that keep most values
     * inside hardtanh (both saturated and linear regions) */
    for (wi = 0; wi < N_WIDTHS; wi += 3) {
        random_weights(&qw, -40, 40, 1 << 16, 9, 10);
        random_input(yuv, widths[wi], -6000, 6000);
        check_row_vs_model(&qw, yuv, widths[wi]);
    }
}

/* The row kernel at window k equals the kernel on that window alone. */
static void test_convfeat_row_vs_windows(void **state)
{
    static const int ws[] = { 25, 29, 77, 200, 512 };
    size_t s;
    (void)state;
    rng = 0x9e3779b9u;
    for (s = 0; s < sizeof ws / sizeof ws[0]; s++) {
        int row_w = ws[s], n, n1, k, c, r;
        random_weights(&qw, -100, 100, 1 << 20, 8, 9);
        random_input(yuv, row_w, -12000, 12000);
        assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(row_w), yuv, feat, &n), LRV_OK);
        assert_int_equal(n, (row_w - 5) / 4 - 4);
        for (k = 0; k < n; k++) {
            for (c = 0; c < 3; c++)
                for (r = 0; r < 12; r++)
                    memcpy(win + (c * 12 + r) * 25, yuv + (size_t)(c * 12 + r) * (size_t)row_w + 4 * k,
                           25 * sizeof win[0]);
            assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(25), win, feat1, &n1), LRV_OK);
            assert_int_equal(n1, 1);
            if (memcmp(feat1, feat + k * NF, sizeof feat1) != 0)
                fail_msg("width %d: window %d differs from the row", row_w, k);
        }
    }
}

/* ---- float twin -------------------------------------------------------------------- */

/* Trained-like real weights (PyTorch init scale about 1/sqrt(fan-in), a
 * little wider), quantised at w1_frac 9 and w2_frac 10; the twin gets the
 * dequantised values, which are exact in float. */
static void trained_like(void)
{
    int m, i, j, t;
    qw.w1_frac = 9;
    qw.w2_frac = 10;
    for (m = 0; m < 20; m++) {
        for (i = 0; i < 7; i++)
            for (j = 0; j < 6; j++) {
                qw.w1[m][i][j] = (int8_t)lrv_q_from_double(rnd_sym(0.24), 9);
                fw.w1[m][i][j] = (float)ldexp(qw.w1[m][i][j], -9);
            }
        qw.b1[m] = lrv_q_from_double(rnd_sym(0.2), 19);
        fw.b1[m] = (float)ldexp(qw.b1[m], -19);
    }
    for (t = 0; t < NK; t++)
        for (i = 0; i < 6; i++)
            for (j = 0; j < 5; j++) {
                qw.w2[t][i][j] = (int8_t)lrv_q_from_double(rnd_sym(0.12), 10);
                fw.w2[t][i][j] = (float)ldexp(qw.w2[t][i][j], -10);
            }
    for (m = 0; m < NF; m++) {
        qw.b2[m] = lrv_q_from_double(rnd_sym(0.1), 24);
        fw.b2[m] = (float)ldexp(qw.b2[m], -24);
    }
}

/* Bound of |fixed - ref| per output (see k_convfeat_s16.h): input error
 * ein per sample gives layer-1 error e1[m] = ein * sum|w1[m]| + 2^-15 (half
 * an LSB of Q1.14; hardtanh's clamp is exact at +-1 and 1-Lipschitz);
 * pooling keeps it; layer 2 adds sum_t e1[m_t] * sum|w2[t]| + 2^-15, and
 * the float result half an ulp (< 2^-24), with 1e-9 for double sums. */
static void ref_bounds(double ein, double bound[NF])
{
    double e1[20];
    int m, i, j, t, o;
    for (m = 0; m < 20; m++) {
        double s = 0.0;
        for (i = 0; i < 7; i++)
            for (j = 0; j < 6; j++)
                s += fabs((double)fw.w1[m][i][j]);
        e1[m] = ein * s + ldexp(1.0, -15);
    }
    for (o = 0; o < NF; o++)
        bound[o] = ldexp(1.0, -15) + ldexp(1.0, -24) + 1e-9;
    for (t = 0; t < NK; t++) {
        double s = 0.0;
        for (i = 0; i < 6; i++)
            for (j = 0; j < 5; j++)
                s += fabs((double)fw.w2[t][i][j]);
        bound[k_convfeat_table[t][1]] += s * e1[k_convfeat_table[t][0]];
    }
}

static void check_vs_ref(int row_w, double ein, double global_bound, const char *what)
{
    double bound[NF], worst = 0.0, worst_bound = 0.0;
    int n, nr, k, o, sat = 0, lin = 0;
    ref_bounds(ein, bound);
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(row_w), yuv, feat, &n), LRV_OK);
    assert_int_equal(k_convfeat_s16_ref(&g_rctx, &fw, DIMS(row_w), yuv_f, feat_f, &nr), LRV_OK);
    assert_int_equal(n, nr);
    for (o = 0; o < NF; o++)
        if (bound[o] > worst_bound)
            worst_bound = bound[o];
    assert_true(worst_bound <= global_bound);
    for (k = 0; k < n; k++)
        for (o = 0; o < NF; o++) {
            double f = ldexp(feat[k * NF + o], -14), r = feat_f[k * NF + o], e = fabs(f - r);
            if (e > bound[o])
                fail_msg("%s: window %d feature %d: fixed %.6f ref %.6f, error %.3g > bound %.3g",
                         what, k, o, f, r, e, bound[o]);
            if (e > worst)
                worst = e;
            if (fabs(r) >= 1.0) sat++;
            else if (fabs(r) > 0.05) lin++;
        }
    /* the fixture exercises both regions of hardtanh */
    assert_true(sat > n && lin > n * 20);
    print_message("ref (%s): worst error %.3g, largest bound %.3g, %d saturated, %d linear of %d\n",
                  what, worst, worst_bound, sat, lin, n * NF);
}

/* Inputs the twin sees exactly (dequantised Q5.10): only the kernel's own
 * rounding differs; bound <= 2^-15 * (1 + max sum|w2|) < 0.0004. */
static void test_convfeat_vs_ref_exact_input(void **state)
{
    size_t i;
    (void)state;
    rng = 0x1234abcdu;
    trained_like();
    for (i = 0; i < PLANE_LEN(301); i++) {
        int c = (int)(i / (12u * 301u));
        double v = c == 0 ? rnd_sym(3.0) : rnd_sym(0.5);
        yuv[i] = (int16_t)lrv_q_from_double(v, 10);
        yuv_f[i] = (float)ldexp(yuv[i], -10);
    }
    check_vs_ref(301, 0.0, 0.0004, "exact input");
}

/* Raw float inputs, quantised to Q5.10 for the kernel (error <= 2^-11 a
 * sample), Y with occasional spikes to +-10: bound < 0.03 for these weights. */
static void test_convfeat_vs_ref_raw_input(void **state)
{
    size_t i;
    (void)state;
    rng = 0x0badf00du;
    trained_like();
    for (i = 0; i < PLANE_LEN(512); i++) {
        int c = (int)(i / (12u * 512u));
        double v = c == 0 ? rnd_sym(3.0) : rnd_sym(0.5);
        if (c == 0 && rnd32() % 64u == 0)
            v = rnd_sym(10.0);
        yuv_f[i] = (float)v;
        yuv[i] = (int16_t)lrv_q_from_double((double)yuv_f[i], 10);
    }
    check_vs_ref(512, ldexp(1.0, -11), 0.03, "raw input");
}

/* ---- saturation ----------------------------------------------------------------------- */

static void fill_weights(int8_t v1, int32_t bias1, int8_t v2, int32_t bias2)
{
    int m, t;
    memset(qw.w1, v1, sizeof qw.w1);
    memset(qw.w2, v2, sizeof qw.w2);
    for (m = 0; m < 20; m++) qw.b1[m] = bias1;
    for (t = 0; t < NF; t++) qw.b2[t] = bias2;
}

static void fill_input(int16_t v, int row_w)
{
    size_t i;
    for (i = 0; i < PLANE_LEN(row_w); i++)
        yuv[i] = v;
}

static void expect_all(int16_t v, int row_w)
{
    int n, i;
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(row_w), yuv, feat, &n), LRV_OK);
    for (i = 0; i < n * NF; i++)
        if (feat[i] != v)
            fail_msg("width %d feature %d: %d, want %d", row_w, i, feat[i], v);
    check_row_vs_model(&qw, yuv, row_w);
}

static void test_convfeat_saturation(void **state)
{
    int r;
    (void)state;
    qw.w1_frac = 4;                   /* shift1 = 0: largest layer-1 sums */
    qw.w2_frac = 0;
    /* every sum at its positive extreme: 2^30 + 42 * 127 * 32767, then
     * 2^30 + 120 * 127 * 16384 (< 2^31) -> 1.0 = 16384 */
    fill_weights(127, K_CONVFEAT_BIAS_MAX, 127, K_CONVFEAT_BIAS_MAX);
    fill_input(32767, 53);
    expect_all(16384, 53);
    /* the negative extreme: -128 * 32767 and -2^30 -> pooled -1.0; then
     * 127 * -16384 * 120 - 2^30 (> -2^31) -> -1.0 */
    fill_weights(-128, -K_CONVFEAT_BIAS_MAX, 127, -K_CONVFEAT_BIAS_MAX);
    expect_all(-16384, 53);
    /* -128 * -32768 = 2^22, the largest single product */
    fill_weights(-128, K_CONVFEAT_BIAS_MAX, -128, -K_CONVFEAT_BIAS_MAX);
    fill_input(-32768, 53);
    expect_all(-16384, 53);
    /* a zero pre-activation stays exactly 0 at every shift */
    fill_weights(0, 0, 127, 0);
    fill_input(-32768, 53);
    expect_all(0, 53);
    /* random extremes: weights and inputs at the ends of their ranges,
     * biases at +-2^30, every shift: nothing may wrap */
    rng = 0xdeadbeefu;
    for (r = 0; r < 12; r++) {
        size_t i;
        int m;
        random_weights(&qw, -128, 127, K_CONVFEAT_BIAS_MAX, 4 + r, r);
        for (m = 0; m < 20; m++) {
            int i1, j1;
            for (i1 = 0; i1 < 7; i1++)
                for (j1 = 0; j1 < 6; j1++)
                    qw.w1[m][i1][j1] = (rnd32() & 1u) ? 127 : -128;
            qw.b1[m] = (rnd32() & 1u) ? K_CONVFEAT_BIAS_MAX : -K_CONVFEAT_BIAS_MAX;
        }
        for (i = 0; i < PLANE_LEN(45); i++)
            yuv[i] = (rnd32() & 1u) ? 32767 : -32768;
        check_row_vs_model(&qw, yuv, 45);
    }
}

/* ---- bad input ------------------------------------------------------------------------- */

static void test_convfeat_bad_input(void **state)
{
    int32_t n = 99;
    const size_t need = k_convfeat_s16_get_buffer_size(DIMS(64));
    k_ctx_t c = { scratch, need, g_ctx.path };
    (void)state;
    rng = 77u;
    random_weights(&qw, -10, 10, 100, 8, 8);
    random_input(yuv, 64, -100, 100);
    memset(feat, 0x5a, sizeof feat);
    /* ARG: a NULL pointer or a misaligned scratch */
    assert_int_equal(k_convfeat_s16(NULL, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16(&c, NULL, DIMS(64), yuv, feat, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), NULL, feat, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, NULL, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, NULL), LRV_ERR_ARG);
    c.buf = NULL;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_ARG);
    c.buf = (char *)scratch + 1;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_ARG);
    c.buf = scratch;
    /* SIZE: dims, scratch */
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(24), yuv, feat, &n), LRV_ERR_SIZE);
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(0), yuv, feat, &n), LRV_ERR_SIZE);
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(-25), yuv, feat, &n), LRV_ERR_SIZE);
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(K_CONVFEAT_MAX_W + 1), yuv, feat, &n), LRV_ERR_SIZE);
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, ((k_dims_t){ 64, 11 }), yuv, feat, &n), LRV_ERR_SIZE);
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, ((k_dims_t){ 64, 13 }), yuv, feat, &n), LRV_ERR_SIZE);
    c.size = need - 1;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_SIZE);
    c.size = 0;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_SIZE);
    c.size = need;
    /* SIZE comes before RANGE: a too small scratch with a bad fraction */
    qw.w1_frac = 3;
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(24), yuv, feat, &n), LRV_ERR_SIZE);
    /* RANGE: the path, fractions, biases */
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    qw.w1_frac = 16;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    qw.w1_frac = 8;
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    c.path = g_ctx.path;
    qw.w2_frac = -1;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    qw.w2_frac = 16;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    qw.w2_frac = 8;
    qw.b1[19] = K_CONVFEAT_BIAS_MAX + 1;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    qw.b1[19] = -K_CONVFEAT_BIAS_MAX - 1;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    qw.b1[19] = 0;
    qw.b2[99] = INT32_MIN;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_ERR_RANGE);
    /* outputs untouched by every failed call */
    assert_int_equal(n, 99);
    {
        size_t i;
        for (i = 0; i < sizeof feat; i++)
            assert_int_equal(((unsigned char *)feat)[i], 0x5a);
    }
    qw.b2[99] = -K_CONVFEAT_BIAS_MAX;  /* the bounds themselves are legal */
    qw.b1[0] = K_CONVFEAT_BIAS_MAX;
    assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(64), yuv, feat, &n), LRV_OK);
    assert_int_equal(n, K_CONVFEAT_N_OUT(64));
    /* the twin */
    n = 99;
    c.buf = rscratch;
    c.size = sizeof rscratch;
    assert_int_equal(k_convfeat_s16_ref(NULL, &fw, DIMS(64), yuv_f, feat_f, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16_ref(&c, NULL, DIMS(64), yuv_f, feat_f, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(64), NULL, feat_f, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(64), yuv_f, NULL, &n), LRV_ERR_ARG);
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(64), yuv_f, feat_f, NULL), LRV_ERR_ARG);
    c.buf = (char *)rscratch + 1;
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(64), yuv_f, feat_f, &n), LRV_ERR_ARG);
    c.buf = rscratch;
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(24), yuv_f, feat_f, &n), LRV_ERR_SIZE);
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(K_CONVFEAT_MAX_W + 1), yuv_f, feat_f, &n), LRV_ERR_SIZE);
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, ((k_dims_t){ 64, 1 }), yuv_f, feat_f, &n), LRV_ERR_SIZE);
    c.size = K_CONVFEAT_S16_REF_BUFFER_SIZE - 1;
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(64), yuv_f, feat_f, &n), LRV_ERR_SIZE);
    c.size = sizeof rscratch;
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_convfeat_s16_ref(&c, &fw, DIMS(64), yuv_f, feat_f, &n), LRV_ERR_RANGE);
    assert_int_equal(n, 99);
    assert_int_equal(k_convfeat_s16_ref_get_buffer_size(DIMS(64)), K_CONVFEAT_S16_REF_BUFFER_SIZE);
    assert_int_equal(k_convfeat_s16_ref_get_buffer_size(DIMS(24)), 0u);
}

/* The kernel writes exactly n_out x 100 features and nothing past them. */
static void test_convfeat_output_extent(void **state)
{
    int n, i;
    (void)state;
    rng = 4242u;
    random_weights(&qw, -50, 50, 1 << 18, 8, 8);
    random_input(yuv, 93, -4000, 4000);
    for (i = 0; i < MAX_NOUT * NF; i++)
        feat[i] = 0x1234;
    {
        const k_ctx_t c = { scratch, k_convfeat_s16_get_buffer_size(DIMS(93)), g_ctx.path };
        assert_int_equal(k_convfeat_s16(&c, &qw, DIMS(93), yuv, feat, &n), LRV_OK);
    }
    assert_int_equal(n, 18);
    for (i = n * NF; i < MAX_NOUT * NF; i++)
        assert_int_equal(feat[i], 0x1234);
}

/* ---- heap, golden hash ------------------------------------------------------------------ */

static void test_convfeat_no_heap(void **state)
{
    int n;
    (void)state;
    rng = 5u;
    random_weights(&qw, -60, 60, 1 << 18, 9, 10);
    random_input(yuv, MAXW, -8000, 8000);
    trained_like();
    lrv_heap_guard_arm();
    assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(MAXW), yuv, feat, &n), LRV_OK);
    assert_int_equal(k_convfeat_s16_ref(&g_rctx, &fw, DIMS(64), yuv_f, feat_f, &n), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

static void golden_setup(int row_w)
{
    rng = 0x600dcafeu;
    random_weights(&qw, -90, 90, 1 << 19, 9, 9);
    random_input(yuv, row_w, -9000, 9000);
}

static void test_convfeat_golden_hash(void **state)
{
    static const int ws[2] = { 512, 133 };
    static const uint32_t want[2] = { GOLDEN_HASH_512, GOLDEN_HASH_133 };
    int s;
    (void)state;
    for (s = 0; s < 2; s++) {
        int n;
        uint32_t h;
        golden_setup(ws[s]);
        assert_int_equal(k_convfeat_s16(&g_ctx, &qw, DIMS(ws[s]), yuv, feat, &n), LRV_OK);
        h = fnv1a(2166136261u, feat, (size_t)n * NF);
        {   /* a hash of mostly saturated or zero features would prove little */
            int i, sat = 0, zero = 0;
            for (i = 0; i < n * NF; i++) {
                sat += feat[i] == 16384 || feat[i] == -16384;
                zero += feat[i] == 0;
            }
            assert_true(sat < n * NF / 2 && zero < n * NF / 100);
            print_message("golden: %d of %d features saturated\n", sat, n * NF);
        }
        print_message("golden: width %d, %d windows, hash 0x%08x\n", ws[s], n, (unsigned)h);
        if (h != want[s])
            fail_msg("width %d: hash 0x%08x, want 0x%08x", ws[s], (unsigned)h, (unsigned)want[s]);
    }
    /* and the hashed output agrees with the model (so the hash is of right answers) */
    golden_setup(133);
    check_row_vs_model(&qw, yuv, 133);
}

int main(void)
{
    if (k_ctx_init(&g_ctx, scratch, sizeof scratch) != LRV_OK ||
        k_ctx_init(&g_rctx, rscratch, sizeof rscratch) != LRV_OK)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_convfeat_table),
        cmocka_unit_test(test_convfeat_sizes),
        cmocka_unit_test(test_convfeat_hand),
        cmocka_unit_test(test_convfeat_vs_model),
        cmocka_unit_test(test_convfeat_row_vs_windows),
        cmocka_unit_test(test_convfeat_vs_ref_exact_input),
        cmocka_unit_test(test_convfeat_vs_ref_raw_input),
        cmocka_unit_test(test_convfeat_saturation),
        cmocka_unit_test(test_convfeat_bad_input),
        cmocka_unit_test(test_convfeat_output_extent),
        cmocka_unit_test(test_convfeat_no_heap),
        cmocka_unit_test(test_convfeat_golden_hash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
