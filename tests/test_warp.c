/* test_warp.c - k_warp_affine_u8 and k_warp_affine_params_from_corners, portable
 * (also cross-built and run under qemu): analytic cases (identity, integer
 * and half-pixel shifts, a 2x reduction to 2x2 means), exact equality with
 * an independent integer model written the way OpenCV's warpAffine and
 * remapBilinear compute (Q10 row and column terms rounded with
 * lrv_rshift_round_s64, floors by division, OpenCV's Q15 weight table with
 * its 32767/0/0/1 entry for a zero fraction), the float twin within the
 * bound the 1/32-px coordinates give, a golden FNV-1a hash that must be the
 * same on every target, no heap use, and bad input.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "k_warp_affine_u8.h"
#include "lrv_fixed.h"
#include "lrv_heap_guard.h"

#define SW 97
#define SH 61
#define DMAX 256

static uint8_t src[SW * SH * 3], dst[DMAX * DMAX * 3], want[DMAX * DMAX * 3];

static uint32_t hash32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* Triangle waves of different slopes per channel plus 0..15 of hashed
 * noise: texture everywhere, neighbours within about 25 DN. */
static void make_image(uint8_t *rgb, int w, int h, uint32_t seed)
{
    int x, y, c;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (c = 0; c < 3; c++) {
                int t = (x * (3 + c) + y * (5 - c) + c * 80 + (int)(seed & 255u)) % 510;
                int v = (t < 256 ? t : 509 - t) / 2 + 60
                        + (int)(hash32(seed ^ (uint32_t)((y * w + x) * 3 + c)) & 15u);
                rgb[(y * w + x) * 3 + c] = (uint8_t)(v > 255 ? 255 : v);
            }
}

static uint32_t fnv1a(const uint8_t *p, size_t n)
{
    uint32_t h = 2166136261u;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 16777619u;
    }
    return h;
}

/* ---- the integer model ------------------------------------------------------ */

static int64_t floordiv(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

static int model_px(const uint8_t *s, int w, int h, int x, int y, int c, k_warp_affine_border_t b)
{
    if (b == K_WARP_AFFINE_BORDER_REPLICATE) {
        x = x < 0 ? 0 : x >= w ? w - 1 : x;
        y = y < 0 ? 0 : y >= h ? h - 1 : y;
    } else if (x < 0 || y < 0 || x >= w || y >= h) {
        return 0;
    }
    return s[(y * w + x) * 3 + c];
}

static void model_warp(const k_warp_affine_params_t *p, int sw, int sh, const uint8_t *s, int dw, int dh, uint8_t *d)
{
    int dx, dy, c;
    for (dy = 0; dy < dh; dy++)
        for (dx = 0; dx < dw; dx++) {
            int64_t x0 = lrv_rshift_round_s64(p->m[1] * dy + p->m[2], 22) + 16;
            int64_t y0 = lrv_rshift_round_s64(p->m[4] * dy + p->m[5], 22) + 16;
            int64_t X = floordiv(x0 + lrv_rshift_round_s64(p->m[0] * dx, 22), 32);
            int64_t Y = floordiv(y0 + lrv_rshift_round_s64(p->m[3] * dx, 22), 32);
            int sx = (int)floordiv(X, 32), sy = (int)floordiv(Y, 32);
            int fx = (int)(X - 32 * (int64_t)sx), fy = (int)(Y - 32 * (int64_t)sy);
            int32_t wt[4];
            if (fx == 0 && fy == 0) {
                wt[0] = 32767; wt[1] = 0; wt[2] = 0; wt[3] = 1;     /* OpenCV's table entry */
            } else {
                wt[0] = (32 - fx) * (32 - fy) * 32; wt[1] = fx * (32 - fy) * 32;
                wt[2] = (32 - fx) * fy * 32;        wt[3] = fx * fy * 32;
            }
            for (c = 0; c < 3; c++) {
                int32_t v = wt[0] * model_px(s, sw, sh, sx, sy, c, p->border)
                            + wt[1] * model_px(s, sw, sh, sx + 1, sy, c, p->border)
                            + wt[2] * model_px(s, sw, sh, sx, sy + 1, c, p->border)
                            + wt[3] * model_px(s, sw, sh, sx + 1, sy + 1, c, p->border);
                d[(dy * dw + dx) * 3 + c] = (uint8_t)((v + 16384) >> 15);
            }
        }
}

/* Source corners A, B, D of a rectangle of half-size (hw, hh) centred on
 * (cx, cy) and turned by deg degrees; the angle's cosine and sine are given
 * as exact decimal constants so no libm result enters a golden value. */
static void rect_corners(float cx, float cy, float hw, float hh, double cs, double sn, float c[3][2])
{
    static const double ux[3] = { -1.0, 1.0, -1.0 }, uy[3] = { -1.0, -1.0, 1.0 };
    int i;
    for (i = 0; i < 3; i++) {
        double x = ux[i] * hw, y = uy[i] * hh;
        c[i][0] = (float)(cx + cs * x - sn * y);
        c[i][1] = (float)(cy + sn * x + cs * y);
    }
}

/* cos and sin of -5, -2.5, 0, 2.5, 5 degrees (to 17 digits) */
static const double ROT[5][2] = {
    { 0.99619469809174553, -0.087155742747658166 }, { 0.99904822158185776, -0.043619387365336000 },
    { 1.0, 0.0 }, { 0.99904822158185776, 0.043619387365336000 }, { 0.99619469809174553, 0.087155742747658166 },
};

static lrv_status_t warp_guarded(const k_warp_affine_params_t *p, int sw, int sh, const uint8_t *s, int dw, int dh,
                                 uint8_t *d)
{
    lrv_status_t st;
    lrv_heap_guard_arm();
    st = k_warp_affine_u8(p, (k_dims_t){ sw, sh }, s, (k_dims_t){ dw, dh }, d);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    return st;
}

/* ---- tests -------------------------------------------------------------------- */

static void test_warp_identity(void **state)
{
    float c[3][2] = { { 0.0f, 0.0f }, { (float)SW, 0.0f }, { 0.0f, (float)SH } };
    k_warp_affine_params_t p;
    (void)state;
    make_image(src, SW, SH, 1);
    assert_int_equal(k_warp_affine_params_from_corners(&p, c, (k_dims_t){ SW, SH }), LRV_OK);
    /* 1 and 0 with the parity fix: 1 + 2^-32, 2^-32 offsets */
    assert_true(p.m[0] == ((int64_t)1 << 32) + 1 && p.m[1] == 0 && p.m[2] == 1);
    assert_true(p.m[3] == 1 && p.m[4] == ((int64_t)1 << 32) && p.m[5] == 1);
    assert_int_equal(p.border, K_WARP_AFFINE_BORDER_ZERO);
    assert_int_equal(warp_guarded(&p, SW, SH, src, SW, SH, dst), LRV_OK);
    assert_memory_equal(dst, src, sizeof src);
    p.border = K_WARP_AFFINE_BORDER_REPLICATE;
    memset(dst, 0, sizeof dst);
    assert_int_equal(warp_guarded(&p, SW, SH, src, SW, SH, dst), LRV_OK);
    assert_memory_equal(dst, src, sizeof src);
}

static void test_warp_integer_shift(void **state)
{
    /* dst (dx, dy) <- src (dx + 3, dy - 2): corners moved by (3, -2) */
    float c[3][2] = { { 3.0f, -2.0f }, { 3.0f + SW, -2.0f }, { 3.0f, SH - 2.0f } };
    k_warp_affine_params_t p;
    int x, y, k, b;
    (void)state;
    make_image(src, SW, SH, 2);
    assert_int_equal(k_warp_affine_params_from_corners(&p, c, (k_dims_t){ SW, SH }), LRV_OK);
    for (b = 0; b < 2; b++) {
        p.border = b ? K_WARP_AFFINE_BORDER_REPLICATE : K_WARP_AFFINE_BORDER_ZERO;
        assert_int_equal(warp_guarded(&p, SW, SH, src, SW, SH, dst), LRV_OK);
        for (y = 0; y < SH; y++)
            for (x = 0; x < SW; x++)
                for (k = 0; k < 3; k++) {
                    int e = model_px(src, SW, SH, x + 3, y - 2, k, p.border);
                    if (dst[(y * SW + x) * 3 + k] != e)
                        fail_msg("border %d (%d,%d,%d): %d, want %d", b, x, y, k, dst[(y * SW + x) * 3 + k], e);
                }
    }
}

static void test_warp_half_pixel_and_reduction(void **state)
{
    float half[3][2] = { { 0.5f, 0.0f }, { 0.5f + SW - 1, 0.0f }, { 0.5f, (float)SH } };
    /* 2x reduction of the window x 10..110, y 20..70 to 50x25: every
     * destination pixel is the rounded mean of a 2x2 block */
    float red[3][2] = { { 10.0f, 20.0f }, { 110.0f, 20.0f }, { 10.0f, 70.0f } };
    static uint8_t big[120 * 80 * 3];
    k_warp_affine_params_t p;
    int x, y, k;
    (void)state;
    make_image(src, SW, SH, 3);
    assert_int_equal(k_warp_affine_params_from_corners(&p, half, (k_dims_t){ SW - 1, SH }), LRV_OK);
    assert_int_equal(warp_guarded(&p, SW, SH, src, SW - 1, SH, dst), LRV_OK);
    for (y = 0; y < SH; y++)
        for (x = 0; x < SW - 1; x++)
            for (k = 0; k < 3; k++) {
                int a = src[(y * SW + x) * 3 + k], b = src[(y * SW + x + 1) * 3 + k];
                assert_int_equal(dst[(y * (SW - 1) + x) * 3 + k], (a + b + 1) >> 1);
            }
    make_image(big, 120, 80, 4);
    assert_int_equal(k_warp_affine_params_from_corners(&p, red, (k_dims_t){ 50, 25 }), LRV_OK);
    /* m0 = m4 = 2, m2 = 10.5, m5 = 20.5 to within the parity LSB */
    assert_true(llabs(p.m[0] - ((int64_t)2 << 32)) <= 1 && llabs(p.m[4] - ((int64_t)2 << 32)) <= 1);
    assert_true(llabs(p.m[2] - (int64_t)(10.5 * 4294967296.0)) <= 1);
    assert_true(llabs(p.m[5] - (int64_t)(20.5 * 4294967296.0)) <= 1);
    assert_true(p.m[1] == 0 && llabs(p.m[3]) <= 1);
    assert_int_equal(warp_guarded(&p, 120, 80, big, 50, 25, dst), LRV_OK);
    for (y = 0; y < 25; y++)
        for (x = 0; x < 50; x++)
            for (k = 0; k < 3; k++) {
                int sx = 10 + 2 * x, sy = 20 + 2 * y;
                int s4 = big[(sy * 120 + sx) * 3 + k] + big[(sy * 120 + sx + 1) * 3 + k]
                         + big[((sy + 1) * 120 + sx) * 3 + k] + big[((sy + 1) * 120 + sx + 1) * 3 + k];
                assert_int_equal(dst[(y * 50 + x) * 3 + k], (s4 + 2) >> 2);
            }
}

/* Rotations of +-5 degrees, scales 1/6.7 .. 1.3, rectangles partly outside
 * the image, both borders: exactly the integer model. */
static void test_warp_vs_model(void **state)
{
    static const double scale[] = { 1.0 / 6.7, 0.2, 0.31, 0.5, 0.77, 1.0, 1.3 };
    int r, s, b, n = 0;
    (void)state;
    make_image(src, SW, SH, 5);
    for (r = 0; r < 5; r++)
        for (s = 0; s < 7; s++)
            for (b = 0; b < 2; b++) {
                float c[3][2];
                k_warp_affine_params_t p;
                uint32_t hs = hash32((uint32_t)(r * 100 + s * 10 + b));
                float cx = 20.0f + (float)(hs % 60u), cy = 10.0f + (float)((hs >> 8) % 40u);
                float hw = 30.0f + (float)((hs >> 16) % 30u), hh = 12.0f + (float)((hs >> 24) % 20u);
                int dw = (int)(2.0 * hw * scale[s]) + 1, dh = (int)(2.0 * hh * scale[s]) + 1;
                rect_corners(cx, cy, hw, hh, ROT[r][0], ROT[r][1], c);
                assert_int_equal(k_warp_affine_params_from_corners(&p, c, (k_dims_t){ dw, dh }), LRV_OK);
                p.border = b ? K_WARP_AFFINE_BORDER_REPLICATE : K_WARP_AFFINE_BORDER_ZERO;
                assert_int_equal(warp_guarded(&p, SW, SH, src, dw, dh, dst), LRV_OK);
                model_warp(&p, SW, SH, src, dw, dh, want);
                if (memcmp(dst, want, (size_t)dw * (size_t)dh * 3u) != 0)
                    fail_msg("rotation %d scale %d border %d: differs from the model", r, s, b);
                n++;
            }
    assert_int_equal(n, 70);
}

/* Random raw coefficients (no parity fix: ties can occur) against the
 * model, which rounds with lrv_rshift_round_s64: the kernel's biased
 * rounding must agree with it on non-negative and negative values alike. */
static void test_warp_vs_model_raw_coeffs(void **state)
{
    uint32_t s = 0x2468aceu;
    int it;
    (void)state;
    make_image(src, SW, SH, 6);
    for (it = 0; it < 200; it++) {
        k_warp_affine_params_t p;
        int i, dw, dh;
        for (i = 0; i < 6; i++) {
            s = hash32(s + (uint32_t)i);
            /* gains in [-2, 2) with 20 random low bits, offsets in [-64, 64);
             * every fourth value a multiple of 2^21 (ties) */
            p.m[i] = ((int64_t)(s & 0xffffu) - 32768) * ((int64_t)1 << ((i == 2 || i == 5) ? 23 : 18));
            p.m[i] += (int64_t)(hash32(s) & 0xfffffu);
            if ((s >> 20) % 4u == 0u)
                p.m[i] &= ~(((int64_t)1 << 21) - 1);
        }
        p.border = (it & 1) ? K_WARP_AFFINE_BORDER_REPLICATE : K_WARP_AFFINE_BORDER_ZERO;
        dw = 1 + (int)(hash32(s ^ 1u) % 80u);
        dh = 1 + (int)(hash32(s ^ 2u) % 50u);
        assert_int_equal(warp_guarded(&p, SW, SH, src, dw, dh, dst), LRV_OK);
        model_warp(&p, SW, SH, src, dw, dh, want);
        if (memcmp(dst, want, (size_t)dw * (size_t)dh * 3u) != 0)
            fail_msg("iteration %d: differs from the model", it);
    }
}

/* The float twin: within 1 + range * 2 * (1/64 + 1/1024) DN, range the
 * spread of the 4x4 samples around the point (the coordinates are 1/32 px,
 * off by at most 1/64 + 1/1024 per axis; each side rounds once). */
static void test_warp_vs_ref(void **state)
{
    static uint8_t ref[DMAX * DMAX * 3];
    int r, b, worst_excess = 0;
    double worst = 0.0;
    (void)state;
    make_image(src, SW, SH, 7);
    for (r = 0; r < 5; r++)
        for (b = 0; b < 2; b++) {
            float c[3][2];
            k_warp_affine_params_t p;
            int dw = 83, dh = 47, dx, dy, k;
            double m[6];
            rect_corners(48.0f, 30.0f, 50.0f, 30.0f, ROT[r][0], ROT[r][1], c);
            assert_int_equal(k_warp_affine_params_from_corners(&p, c, (k_dims_t){ dw, dh }), LRV_OK);
            p.border = b ? K_WARP_AFFINE_BORDER_REPLICATE : K_WARP_AFFINE_BORDER_ZERO;
            assert_int_equal(warp_guarded(&p, SW, SH, src, dw, dh, dst), LRV_OK);
            assert_int_equal(k_warp_affine_u8_ref(&p, (k_dims_t){ SW, SH }, src, (k_dims_t){ dw, dh }, ref), LRV_OK);
            for (k = 0; k < 6; k++)
                m[k] = (double)p.m[k] / 4294967296.0;
            for (dy = 0; dy < dh; dy++)
                for (dx = 0; dx < dw; dx++) {
                    double sx = m[0] * dx + m[1] * dy + m[2], sy = m[3] * dx + m[4] * dy + m[5];
                    int x0 = (int)floor(sx), y0 = (int)floor(sy), i, j;
                    for (k = 0; k < 3; k++) {
                        int lo = 255, hi = 0, d;
                        double bound;
                        for (j = -1; j <= 2; j++)
                            for (i = -1; i <= 2; i++) {
                                int v = model_px(src, SW, SH, x0 + i, y0 + j, k, p.border);
                                lo = v < lo ? v : lo;
                                hi = v > hi ? v : hi;
                            }
                        bound = 1.0 + (hi - lo) * 2.0 * (1.0 / 64 + 1.0 / 1024);
                        d = abs((int)dst[(dy * dw + dx) * 3 + k] - (int)ref[(dy * dw + dx) * 3 + k]);
                        if (d > bound)
                            fail_msg("r %d b %d (%d,%d,%d): %d DN from the ref, bound %.2f", r, b, dx, dy, k, d,
                                     bound);
                        if (d > worst_excess)
                            worst_excess = d;
                        if (d / bound > worst)
                            worst = d / bound;
                    }
                }
        }
    print_message("warp vs float twin: max %d DN, worst share of bound %.2f\n", worst_excess, worst);
}

/* A pyramid-row-like case: 5 degrees, 1/2.4 scale, replicated borders past
 * the image: golden FNV-1a of the output (from the integer model on
 * x86-64; it must be the same on every target). */
#define GOLDEN_WARP_FNV 0xc29f8dd4u
static void test_warp_golden_hash(void **state)
{
    float c[3][2];
    k_warp_affine_params_t p;
    int dw = 50, dh = 20;
    uint32_t h;
    (void)state;
    make_image(src, SW, SH, 8);
    rect_corners(50.0f, 35.0f, 60.0f, 24.0f, ROT[4][0], ROT[4][1], c);
    assert_int_equal(k_warp_affine_params_from_corners(&p, c, (k_dims_t){ dw, dh }), LRV_OK);
    p.border = K_WARP_AFFINE_BORDER_REPLICATE;
    assert_int_equal(warp_guarded(&p, SW, SH, src, dw, dh, dst), LRV_OK);
    model_warp(&p, SW, SH, src, dw, dh, want);
    assert_memory_equal(dst, want, (size_t)dw * (size_t)dh * 3u);
    h = fnv1a(dst, (size_t)dw * (size_t)dh * 3u);
    if (h != GOLDEN_WARP_FNV)
        fail_msg("fnv1a 0x%08x, want 0x%08x", (unsigned)h, GOLDEN_WARP_FNV);
}

static void test_warp_bad_input(void **state)
{
    float c[3][2] = { { 0.0f, 0.0f }, { 10.0f, 0.0f }, { 0.0f, 10.0f } };
    const k_dims_t d10 = { 10, 10 };
    k_warp_affine_params_t p, q;
    (void)state;
    assert_int_equal(k_warp_affine_params_from_corners(&p, c, d10), LRV_OK);
    assert_int_equal(k_warp_affine_params_from_corners(NULL, c, d10), LRV_ERR_ARG);
    assert_int_equal(k_warp_affine_params_from_corners(&q, NULL, d10), LRV_ERR_ARG);
    assert_int_equal(k_warp_affine_params_from_corners(&q, c, (k_dims_t){ 0, 10 }), LRV_ERR_SIZE);
    assert_int_equal(k_warp_affine_params_from_corners(&q, c, (k_dims_t){ 10, K_WARP_AFFINE_MAX_DIM + 1 }),
                     LRV_ERR_SIZE);
    c[1][0] = NAN;                                    /* a non-finite value: RANGE, after ARG and SIZE */
    q = p;
    assert_int_equal(k_warp_affine_params_from_corners(&q, c, d10), LRV_ERR_RANGE);
    assert_memory_equal(&q, &p, sizeof p);            /* unchanged */
    assert_int_equal(k_warp_affine_params_from_corners(&q, c, (k_dims_t){ 0, 10 }), LRV_ERR_SIZE);
    assert_int_equal(k_warp_affine_params_from_corners(NULL, c, (k_dims_t){ 0, 10 }), LRV_ERR_ARG);
    c[1][0] = INFINITY;
    assert_int_equal(k_warp_affine_params_from_corners(&q, c, d10), LRV_ERR_RANGE);
    c[1][0] = 1e7f;                                   /* gain 1e6 px/px */
    q = p;
    assert_int_equal(k_warp_affine_params_from_corners(&q, c, d10), LRV_ERR_RANGE);
    assert_memory_equal(&q, &p, sizeof p);            /* unchanged */
    c[1][0] = 10.0f;
    c[0][0] = 3e5f;                                   /* offset beyond 2^18 */
    c[1][0] = 3e5f + 10.0f;
    c[2][0] = 3e5f;
    assert_int_equal(k_warp_affine_params_from_corners(&q, c, d10), LRV_ERR_RANGE);

    memset(dst, 0xab, 300);
    assert_int_equal(k_warp_affine_u8(NULL, d10, src, d10, dst), LRV_ERR_ARG);
    assert_int_equal(k_warp_affine_u8(&p, d10, NULL, d10, dst), LRV_ERR_ARG);
    assert_int_equal(k_warp_affine_u8(&p, d10, src, d10, NULL), LRV_ERR_ARG);
    assert_int_equal(k_warp_affine_u8(&p, (k_dims_t){ 0, 10 }, src, d10, dst), LRV_ERR_SIZE);
    assert_int_equal(k_warp_affine_u8(&p, d10, src, (k_dims_t){ 10, -1 }, dst), LRV_ERR_SIZE);
    assert_int_equal(k_warp_affine_u8(&p, (k_dims_t){ K_WARP_AFFINE_MAX_DIM + 1, 10 }, src, d10, dst),
                     LRV_ERR_SIZE);
    q = p;
    q.border = (k_warp_affine_border_t)7;             /* a params field outside its domain */
    assert_int_equal(k_warp_affine_u8(&q, d10, src, d10, dst), LRV_ERR_RANGE);
    assert_int_equal(k_warp_affine_u8_ref(&q, d10, src, d10, dst), LRV_ERR_RANGE);
    assert_int_equal(k_warp_affine_u8(&q, (k_dims_t){ 0, 10 }, src, d10, dst), LRV_ERR_SIZE);   /* SIZE first */
    assert_int_equal(k_warp_affine_u8(&q, d10, NULL, d10, dst), LRV_ERR_ARG);                  /* ARG first */
    q = p;
    q.m[0] = ((int64_t)K_WARP_AFFINE_MAX_GAIN << 32) + 1;
    assert_int_equal(k_warp_affine_u8(&q, d10, src, d10, dst), LRV_ERR_RANGE);
    assert_int_equal(k_warp_affine_u8_ref(&q, d10, src, d10, dst), LRV_ERR_RANGE);
    q = p;
    q.m[5] = -((int64_t)K_WARP_AFFINE_MAX_OFFSET << 32) - 1;
    assert_int_equal(k_warp_affine_u8(&q, d10, src, d10, dst), LRV_ERR_RANGE);
    {
        int i;
        for (i = 0; i < 300; i++)
            if (dst[i] != 0xab)
                fail_msg("byte %d written on error", i);
    }
    /* at the bounds: accepted, and a map entirely outside gives zeros */
    q = p;
    q.m[2] = (int64_t)K_WARP_AFFINE_MAX_OFFSET << 32;
    q.m[0] = q.m[4] = (int64_t)K_WARP_AFFINE_MAX_GAIN << 32;
    assert_int_equal(k_warp_affine_u8(&q, d10, src, d10, dst), LRV_OK);
    {
        int i;
        for (i = 0; i < 300; i++)
            assert_int_equal(dst[i], 0);
    }
    /* a 1x1 source: every sample is the border case */
    {
        uint8_t one[3] = { 10, 200, 77 };
        q = p;
        q.border = K_WARP_AFFINE_BORDER_REPLICATE;
        assert_int_equal(k_warp_affine_u8(&q, (k_dims_t){ 1, 1 }, one, d10, dst), LRV_OK);
        assert_int_equal(dst[3 * 55 + 0], 10);
        assert_int_equal(dst[3 * 55 + 1], 200);
        assert_int_equal(dst[3 * 55 + 2], 77);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_warp_identity),
        cmocka_unit_test(test_warp_integer_shift),
        cmocka_unit_test(test_warp_half_pixel_and_reduction),
        cmocka_unit_test(test_warp_vs_model),
        cmocka_unit_test(test_warp_vs_model_raw_coeffs),
        cmocka_unit_test(test_warp_vs_ref),
        cmocka_unit_test(test_warp_golden_hash),
        cmocka_unit_test(test_warp_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
