/* test_rbf.c - k_rbf_u8: the RBF feature extractor of seed 4.5.2.
 *
 * Golden features at the table nodes were computed independently with
 * Python's math.exp: round(16384 * exp(-i / 128)) for
 * i = 0, 1, 64, 89, 128, 256, 640, 1024, 1536 is
 * 16384, 16256, 9937, 8174, 6027, 2217, 110, 5, 0 (16384 e^-1 = 6027.34,
 * 16384 e^-8 = 5.496).  Random windows are compared exactly against an
 * integer model written here from the header's formulas (naive distance
 * straight from the planes, index and fraction by division), and within
 * 0.63 LSB against the float twin.  The golden FNV-1a hash is the x86-64
 * result; aarch64 and i686 builds must reproduce it (SPEC section 5).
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
#include "k_rbf_u8.h"
#include "lrv_heap_guard.h"

#define IMG_W 512
#define IMG_H 40
#define IMG_STRIDE 520          /* > width: the stride is honoured */
#define GOLDEN_ROW_HASH 0xcbfea6c5u

static k_rbf_model_t model;
static uint8_t centres[K_RBF_CENTRES][K_RBF_DIM];
static uint32_t betas[K_RBF_CENTRES];
static uint8_t plane_y[IMG_H * IMG_STRIDE], plane_u[IMG_H * IMG_STRIDE], plane_v[IMG_H * IMG_STRIDE];
static int16_t row_feat[IMG_W * K_RBF_CENTRES];
static int cen_x[K_RBF_CENTRES], cen_y[K_RBF_CENTRES];   /* where centre j was copied from */

/* ---- helpers -------------------------------------------------------------- */

static uint32_t fnv1a(uint32_t h, const void *data, size_t n)
{
    const uint8_t *p = data;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 16777619u;
    }
    return h;
}

static uint32_t hash32(uint32_t x)                  /* lowbias32 */
{
    x ^= x >> 16; x *= 0x7feb352du;
    x ^= x >> 15; x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* Smooth-ish planes: a coarse hashed value plus fine noise, so windows
 * resemble their neighbours and centres copied from the image matter. */
static void fill_planes(uint32_t seed)
{
    int x, yy, c;
    uint8_t *pl[3];
    pl[0] = plane_y; pl[1] = plane_u; pl[2] = plane_v;
    for (c = 0; c < 3; c++)
        for (yy = 0; yy < IMG_H; yy++)
            for (x = 0; x < IMG_STRIDE; x++) {
                uint32_t coarse = hash32(seed ^ (uint32_t)(c * 7919 + (yy / 8) * 131 + x / 8)) & 0xffu;
                uint32_t fine = hash32(seed * 3u + (uint32_t)(c * 1000003 + yy * IMG_STRIDE + x)) % 41u;
                int32_t val = (int32_t)coarse + (int32_t)fine - 20;
                pl[c][yy * IMG_STRIDE + x] = (uint8_t)(val < 0 ? 0 : val > 255 ? 255 : val);
            }
}

/* Centre j: copied from the image window at a hashed position with hashed
 * perturbation of up to +-amp (amp 255 makes it noise). */
static void fill_centres(uint32_t seed)
{
    int j, i;
    for (j = 0; j < K_RBF_CENTRES; j++) {
        int x0 = (int)(hash32(seed + (uint32_t)j * 2u) % (IMG_W - K_RBF_WIN + 1));
        int y0 = (int)(hash32(seed + (uint32_t)j * 2u + 1u) % (IMG_H - K_RBF_WIN + 1));
        int amp = (j % 5 == 4) ? 255 : 2 + j % 30;
        cen_x[j] = x0;
        cen_y[j] = y0;
        for (i = 0; i < K_RBF_DIM; i++) {
            int c = i / 100, r = (i % 100) / 10, k = i % 10;
            const uint8_t *pl = c == 0 ? plane_y : c == 1 ? plane_u : plane_v;
            int32_t noise = (int32_t)(hash32(seed ^ (uint32_t)(j * 1000 + i + 77)) % (uint32_t)(2 * amp + 1)) - amp;
            int32_t val = (int32_t)pl[(y0 + r) * IMG_STRIDE + x0 + k] + noise;
            centres[j][i] = (uint8_t)(val < 0 ? 0 : val > 255 ? 255 : val);
        }
        /* widths spread so that z = beta d2 covers about [0, 24] both for
         * unrelated windows (d2 ~ 3e6) and for windows near the centre's
         * origin (d2 ~ 1e3..1e5) */
        betas[j] = hash32(seed ^ (uint32_t)(0xbe7a0000u + (uint32_t)j)) % (j % 2 ? 40000u : 400000u);
    }
    betas[0] = 0;                                   /* a flat RBF */
    betas[1] = 0xffffffffu;                         /* the sharpest one */
}

static void build(uint32_t seed)
{
    fill_planes(seed);
    fill_centres(seed);
    assert_int_equal(k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])centres, betas, &model), LRV_OK);
}

/* ---- the integer model ------------------------------------------------------ */

static uint32_t model_table(int i)
{
    return (uint32_t)(lrv_exp_det(-(double)i / 128.0) * 1073741824.0 + 0.5);
}

static int16_t model_feature(const uint8_t *cen, uint32_t beta, int stride, const uint8_t *py,
                             const uint8_t *pu, const uint8_t *pv, int x0, int y0)
{
    uint64_t d2 = 0, z, i, f, lo, hi, v;
    int c, r, k;
    for (c = 0; c < 3; c++)
        for (r = 0; r < 10; r++)
            for (k = 0; k < 10; k++) {
                const uint8_t *pl = c == 0 ? py : c == 1 ? pu : pv;
                int64_t d = (int64_t)pl[(y0 + r) * stride + x0 + k] - (int64_t)cen[c * 100 + r * 10 + k];
                d2 += (uint64_t)(d * d);
            }
    z = (uint64_t)beta * d2;                        /* Q32 */
    i = z / ((uint64_t)1 << 25);
    if (i >= 2048)
        return 0;
    f = (z % ((uint64_t)1 << 25)) / 512u;           /* 16 bits of the step */
    lo = model_table((int)i);
    hi = model_table((int)i + 1);
    v = lo - ((lo - hi) * f + 32768u) / 65536u;
    return (int16_t)((v + 32768u) / 65536u);
}

/* ---- tests -------------------------------------------------------------------- */

static void test_rbf_exp_table(void **state)
{
    int i;
    (void)state;
    build(1u);
    assert_int_equal(model.exp_uq2_30[0], 1u << 30);
    for (i = 0; i <= K_RBF_EXP_N; i++) {
        double want = 1073741824.0 * exp(-(double)i / 128.0);        /* libm */
        if (model.exp_uq2_30[i] != model_table(i))
            fail_msg("E[%d] = %u, want %u", i, model.exp_uq2_30[i], model_table(i));
        if (fabs((double)model.exp_uq2_30[i] - want) > 0.5 + 1e-6)
            fail_msg("E[%d] = %u, libm %.3f", i, model.exp_uq2_30[i], want);
        if (i > 0 && model.exp_uq2_30[i] >= model.exp_uq2_30[i - 1])
            fail_msg("E not decreasing at %d", i);
    }
    for (i = 0; i < K_RBF_CENTRES; i++) {
        assert_int_equal(model.beta_uq0_32[i], betas[i]);
        assert_memory_equal(model.centre[i], centres[i], K_RBF_DIM);
        for (int k = K_RBF_DIM; k < K_RBF_DIM_PAD; k++)
            assert_int_equal(model.centre[i][k], 0);
    }
    assert_int_equal(model.magic, K_RBF_MODEL_MAGIC);
}

/* A window equal to its centre, or beta = 0, is exactly 1.0. */
static void test_rbf_identity_is_one(void **state)
{
    int16_t f[K_RBF_CENTRES];
    int j, i;
    (void)state;
    build(2u);
    /* every centre a copy of the window at (37, 5), all sharp but one */
    for (j = 0; j < K_RBF_CENTRES; j++) {
        for (i = 0; i < K_RBF_DIM; i++) {
            int c = i / 100, r = (i % 100) / 10, k = i % 10;
            const uint8_t *pl = c == 0 ? plane_y : c == 1 ? plane_u : plane_v;
            centres[j][i] = pl[(5 + r) * IMG_STRIDE + 37 + k];
        }
        betas[j] = j == 0 ? 0u : 0xffffffffu - (uint32_t)j;
    }
    centres[99][299] ^= 1u;                         /* d2 = 1 with the sharpest beta */
    assert_int_equal(k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])centres, betas, &model), LRV_OK);
    assert_int_equal(k_rbf_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 37, 5, f),
                     LRV_OK);
    for (j = 0; j < 99; j++)
        assert_int_equal(f[j], K_RBF_ONE_Q1_14);
    /* z = (2^32 - 100) / 2^32 ~ 1: exp(-1) = 6027.3 LSB */
    assert_int_equal(f[99], 6027);
    /* beta 0: one anywhere */
    assert_int_equal(k_rbf_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 300, 30, f),
                     LRV_OK);
    assert_int_equal(f[0], K_RBF_ONE_Q1_14);
}

/* d2 = 256 exactly (256 ones against a zero centre); beta_uq0_32 = i 2^17
 * puts z on table node i: golden values from Python's math.exp. */
static void test_rbf_table_nodes_golden(void **state)
{
    static const int node[] = { 0, 1, 64, 89, 128, 256, 640, 1024, 1536 };
    static const int16_t want[] = { 16384, 16256, 9937, 8174, 6027, 2217, 110, 5, 0 };
    static uint8_t py[10 * 10], pu[10 * 10], pv[10 * 10];
    int16_t f[K_RBF_CENTRES];
    size_t n;
    int j;
    (void)state;
    memset(centres, 0, sizeof centres);
    memset(py, 1, sizeof py);
    memset(pu, 1, sizeof pu);
    memset(pv, 0, sizeof pv);
    memset(pv, 1, 56);                              /* 100 + 100 + 56 ones */
    for (j = 0; j < K_RBF_CENTRES; j++)
        betas[j] = 0;
    for (n = 0; n < sizeof node / sizeof node[0]; n++)
        betas[n] = (uint32_t)node[n] << 17;
    /* z = 16 - 2^-32 * 256 (just inside the table) and z = 16, 2^32 - 1 */
    betas[20] = ((uint32_t)1 << 28) - 1u;           /* z = 256 (2^28 - 1) / 2^32 = 16 - 2^-24 */
    betas[21] = (uint32_t)1 << 28;                  /* z = 16: beyond the table */
    betas[22] = 0xffffffffu;
    assert_int_equal(k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])centres, betas, &model), LRV_OK);
    assert_int_equal(k_rbf_u8(&model, 10, 10, 10, py, pu, pv, 0, 0, f), LRV_OK);
    for (n = 0; n < sizeof node / sizeof node[0]; n++) {
        if (f[n] != want[n])
            fail_msg("node %d: %d, want %d", node[n], f[n], want[n]);
        assert_int_equal(f[n], (int16_t)((model_table(node[n]) + 32768u) >> 16));
    }
    assert_int_equal(f[20], 0);                     /* 16384 e^-16 = 0.0018 */
    assert_int_equal(f[21], 0);
    assert_int_equal(f[22], 0);
    assert_int_equal(f[30], K_RBF_ONE_Q1_14);         /* beta 0 */
}

/* The largest distance, 300 * 255^2 = 19507500, with beta_uq0_32 = 220:
 * z = 220 * 19507500 / 2^32 = 0.999227, 16384 exp(-z) = 6031.99 (Python). */
static void test_rbf_max_distance(void **state)
{
    static uint8_t py[12 * 11], pu[12 * 11], pv[12 * 11];
    int16_t f[K_RBF_CENTRES];
    int j;
    (void)state;
    memset(centres, 0, sizeof centres);
    memset(py, 255, sizeof py);
    memset(pu, 255, sizeof pu);
    memset(pv, 255, sizeof pv);
    for (j = 0; j < K_RBF_CENTRES; j++)
        betas[j] = 220u + (uint32_t)j;
    memset(centres[50], 255, K_RBF_DIM);
    assert_int_equal(k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])centres, betas, &model), LRV_OK);
    assert_int_equal(k_rbf_u8(&model, 11, 11, 12, py, pu, pv, 1, 1, f), LRV_OK);
    assert_int_equal(f[0], 6032);
    assert_int_equal(f[50], K_RBF_ONE_Q1_14);
    for (j = 0; j < K_RBF_CENTRES; j++)
        assert_int_equal(f[j], model_feature(centres[j], betas[j], 12, py, pu, pv, 1, 1));
}

static void test_rbf_vs_integer_model(void **state)
{
    int16_t f[K_RBF_CENTRES];
    uint32_t seed;
    int w, j, nonzero = 0, partial = 0;
    (void)state;
    for (seed = 10; seed < 13; seed++) {
        build(seed);
        for (w = 0; w < 60; w++) {
            int x0 = (int)(hash32(seed * 1000u + (uint32_t)w) % (IMG_W - 9));
            int y0 = (int)(hash32(seed * 1000u + (uint32_t)w + 500u) % (IMG_H - 9));
            if (w % 2 == 0) {                       /* near a centre's origin */
                x0 = cen_x[w % K_RBF_CENTRES];
                y0 = cen_y[w % K_RBF_CENTRES];
            }
            assert_int_equal(k_rbf_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v,
                                      x0, y0, f), LRV_OK);
            for (j = 0; j < K_RBF_CENTRES; j++) {
                int16_t m = model_feature(centres[j], betas[j], IMG_STRIDE, plane_y, plane_u, plane_v,
                                          x0, y0);
                if (f[j] != m)
                    fail_msg("seed %u window (%d, %d) centre %d: %d, model %d", seed, x0, y0, j, f[j], m);
                nonzero += f[j] != 0;
                partial += f[j] > 0 && f[j] < K_RBF_ONE_Q1_14;
            }
        }
    }
    /* the data exercise the whole range, not just 0 and 1 */
    print_message("features strictly inside (0, 1): %d of %d, zero: %d\n", partial, 3 * 60 * 100,
                  3 * 60 * 100 - nonzero);
    assert_true(partial > 1800);                    /* 2371 with these seeds */
    assert_true(nonzero > 1800);
}

static void test_rbf_vs_ref(void **state)
{
    int16_t f[K_RBF_CENTRES];
    double r[K_RBF_CENTRES], beta_d[K_RBF_CENTRES], worst = 0.0;
    uint32_t seed;
    int w, j;
    (void)state;
    for (seed = 20; seed < 23; seed++) {
        build(seed);
        for (j = 0; j < K_RBF_CENTRES; j++)
            beta_d[j] = (double)betas[j] / 4294967296.0;
        for (w = 0; w < 40; w++) {
            int x0 = (int)(hash32(seed * 77u + (uint32_t)w) % (IMG_W - 9));
            int y0 = (int)(hash32(seed * 77u + (uint32_t)w + 9u) % (IMG_H - 9));
            assert_int_equal(k_rbf_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v,
                                      x0, y0, f), LRV_OK);
            assert_int_equal(k_rbf_u8_ref((const uint8_t (*)[K_RBF_DIM])centres, beta_d, IMG_W, IMG_H,
                                       IMG_STRIDE, plane_y, plane_u, plane_v, x0, y0, r), LRV_OK);
            for (j = 0; j < K_RBF_CENTRES; j++) {
                double e = fabs((double)f[j] - 16384.0 * r[j]);
                if (r[j] < 0.0 || r[j] > 1.0)
                    fail_msg("ref out of [0, 1]: %g", r[j]);
                if (e > worst)
                    worst = e;
            }
        }
    }
    print_message("k_rbf_u8 vs float ref: max |error| %.4f LSB of Q1.14 (bound 0.63)\n", worst);
    assert_true(worst <= 0.63);
    assert_true(worst > 0.3);                       /* the bound is not vacuous */
}

static void test_rbf_row_matches_windows(void **state)
{
    static const int widths[] = { 10, 11, 37, 512 };
    static const int steps[] = { 1, 4, 7, 10, 13 };
    int16_t f[K_RBF_CENTRES];
    size_t a, b;
    int n, k;
    (void)state;
    build(30u);
    for (a = 0; a < sizeof widths / sizeof widths[0]; a++)
        for (b = 0; b < sizeof steps / sizeof steps[0]; b++) {
            int wd = widths[a], st = steps[b], y0 = (int)(a * 7u + b) % (IMG_H - 9);
            if (wd == IMG_W && st == 1)
                continue;                           /* 503 windows: covered by the step-4 case */
            assert_int_equal(k_rbf_row_u8(&model, wd, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v,
                                          y0, st, IMG_W, row_feat, &n), LRV_OK);
            assert_int_equal(n, (wd - 10) / st + 1);
            assert_int_equal(n, K_RBF_ROW_WINDOWS(wd, st));
            for (k = 0; k < n; k++) {
                assert_int_equal(k_rbf_u8(&model, wd, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v,
                                          k * st, y0, f), LRV_OK);
                assert_memory_equal(f, row_feat + (size_t)k * K_RBF_CENTRES, sizeof f);
            }
        }
    /* the last strip of the image */
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v,
                                  IMG_H - 10, 4, IMG_W, row_feat, &n), LRV_OK);
    assert_int_equal(n, 126);
    assert_int_equal(k_rbf_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 500,
                              IMG_H - 10, f), LRV_OK);
    assert_memory_equal(f, row_feat + 125u * K_RBF_CENTRES, sizeof f);
}

static void test_rbf_golden_hash(void **state)
{
    uint32_t h = 2166136261u;
    uint8_t le[2];
    int n, k;
    (void)state;
    build(40u);
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 13, 4,
                                  IMG_W, row_feat, &n), LRV_OK);
    assert_int_equal(n, 126);
    for (k = 0; k < n * K_RBF_CENTRES; k++) {
        le[0] = (uint8_t)((uint16_t)row_feat[k] & 0xffu);
        le[1] = (uint8_t)((uint16_t)row_feat[k] >> 8);
        h = fnv1a(h, le, 2);
    }
    print_message("k_rbf_row_u8 golden hash 0x%08x\n", (unsigned)h);
    assert_int_equal(h, GOLDEN_ROW_HASH);
}

static void test_rbf_bad_input(void **state)
{
    static k_rbf_model_t blank;
    int16_t f[K_RBF_CENTRES];
    int n = -7;
    const uint8_t (*cen)[K_RBF_DIM] = (const uint8_t (*)[K_RBF_DIM])centres;
    (void)state;
    build(50u);
    assert_int_equal(k_rbf_model_init(NULL, betas, &blank), LRV_ERR_ARG);
    assert_int_equal(k_rbf_model_init(cen, NULL, &blank), LRV_ERR_ARG);
    assert_int_equal(k_rbf_model_init(cen, betas, NULL), LRV_ERR_ARG);
#define CALL(m, w, h, s, py, pu, pv, x, yy, out) k_rbf_u8(m, w, h, s, py, pu, pv, x, yy, out)
    assert_int_equal(CALL(NULL, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 0, f), LRV_ERR_ARG);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, NULL, plane_u, plane_v, 0, 0, f), LRV_ERR_ARG);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, NULL, plane_v, 0, 0, f), LRV_ERR_ARG);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, NULL, 0, 0, f), LRV_ERR_ARG);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 0, NULL), LRV_ERR_ARG);
    assert_int_equal(CALL(&blank, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 0, f), LRV_ERR_STATE);
    assert_int_equal(CALL(&model, 9, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 0, f), LRV_ERR_SIZE);
    assert_int_equal(CALL(&model, IMG_W, 9, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 0, f), LRV_ERR_SIZE);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_W - 1, plane_y, plane_u, plane_v, 0, 0, f), LRV_ERR_SIZE);
    assert_int_equal(CALL(&model, 8193, IMG_H, 8193, plane_y, plane_u, plane_v, 0, 0, f), LRV_ERR_SIZE);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, -1, 0, f), LRV_ERR_RANGE);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, -1, f), LRV_ERR_RANGE);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, IMG_W - 9, 0, f),
                     LRV_ERR_RANGE);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, IMG_H - 9, f),
                     LRV_ERR_RANGE);
    assert_int_equal(CALL(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, IMG_W - 10,
                          IMG_H - 10, f), LRV_OK);
#undef CALL
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 0,
                                  IMG_W, row_feat, &n), LRV_ERR_ARG);
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 4,
                                  IMG_W, row_feat, NULL), LRV_ERR_ARG);
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 4,
                                  IMG_W, NULL, &n), LRV_ERR_ARG);
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, IMG_H - 9,
                                  4, IMG_W, row_feat, &n), LRV_ERR_RANGE);
    assert_int_equal(k_rbf_row_u8(&blank, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 4,
                                  IMG_W, row_feat, &n), LRV_ERR_STATE);
    /* too small an output: nothing written, the count needed reported */
    memset(row_feat, 0x5a, sizeof row_feat);
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 4,
                                  125, row_feat, &n), LRV_ERR_SIZE);
    assert_int_equal(n, 126);
    assert_int_equal((uint16_t)row_feat[0], 0x5a5au);
    assert_int_equal(K_RBF_ROW_WINDOWS(9, 1), 0);
    assert_int_equal(K_RBF_ROW_WINDOWS(100, 0), 0);
    assert_int_equal(K_RBF_ROW_WINDOWS(10, 100), 1);
}

static void test_rbf_no_heap(void **state)
{
    int16_t f[K_RBF_CENTRES];
    int n;
    (void)state;
    lrv_heap_guard_arm();
    assert_int_equal(k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])centres, betas, &model), LRV_OK);
    assert_int_equal(k_rbf_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 3, 4, f), LRV_OK);
    assert_int_equal(k_rbf_row_u8(&model, IMG_W, IMG_H, IMG_STRIDE, plane_y, plane_u, plane_v, 0, 4,
                                  IMG_W, row_feat, &n), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rbf_exp_table),
        cmocka_unit_test(test_rbf_identity_is_one),
        cmocka_unit_test(test_rbf_table_nodes_golden),
        cmocka_unit_test(test_rbf_max_distance),
        cmocka_unit_test(test_rbf_vs_integer_model),
        cmocka_unit_test(test_rbf_vs_ref),
        cmocka_unit_test(test_rbf_row_matches_windows),
        cmocka_unit_test(test_rbf_golden_hash),
        cmocka_unit_test(test_rbf_bad_input),
        cmocka_unit_test(test_rbf_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
