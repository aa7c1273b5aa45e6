/* test_contrast_norm.c - k_contrast_norm_u8, portable (also cross-built and
 * run under qemu): flat images give exactly round(1024 c / (c + 1)), an
 * independent integer model (2-D loops with clamped indices, the same
 * roundings) matches exactly on small and odd-sized images, the float twin
 * within the bound the header derives, a shadow (half the image at a third
 * of the brightness) normalised to nearly the same values on both sides, a
 * golden FNV-1a hash that must be the same on every target, no heap use,
 * and bad input.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "k_contrast_norm_u8.h"
#include "lrv_heap_guard.h"

#define MW 160
#define MH 96
#define MPX (MW * MH)

static uint8_t img[MPX];
static int16_t out[MPX], want[MPX];
static double ref[MPX];
static uint32_t scratch[(K_CONTRAST_NORM_U8_BUFFER_SIZE(MW, MH) + 3) / 4];

static uint32_t hash32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* Hashed 4x4 blocks (0..127) plus per-pixel noise (0..63) on a level. */
static void make_image(uint8_t *y, int w, int h, uint32_t seed, int level)
{
    int x, r;
    for (r = 0; r < h; r++)
        for (x = 0; x < w; x++) {
            int v = level + (int)(hash32(seed ^ (uint32_t)((r / 4) * 1000 + x / 4)) & 127u)
                    + (int)(hash32(~seed ^ (uint32_t)(r * w + x)) & 63u) - 96;
            y[r * w + x] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
}

static int clampi(int v, int n)
{
    return v < 0 ? 0 : v >= n ? n - 1 : v;
}

/* The integer model: the header's formulas, pixel by pixel. */
static void model(const k_contrast_norm_params_t *p, int w, int h, const uint8_t *y, int16_t *o)
{
    static uint16_t hb[MPX];
    int x, r, i;
    for (r = 0; r < h; r++)
        for (x = 0; x < w; x++) {
            uint32_t s = 0;
            for (i = 0; i < 16; i++)
                s += (uint32_t)p->taps[i] * y[r * w + clampi(x + i - 8, w)];
            hb[r * w + x] = (uint16_t)((s + 64u) / 128u);
        }
    for (r = 0; r < h; r++)
        for (x = 0; x < w; x++) {
            uint32_t s = 0, d, q;
            for (i = 0; i < 16; i++)
                s += (uint32_t)p->taps[i] * hb[clampi(r + i - 8, h) * w + x];
            d = (s + 1024u) / 2048u + 4096u;
            q = ((uint32_t)y[r * w + x] * 4194304u + d / 2u) / d;
            o[r * w + x] = (int16_t)(q > 32767u ? 32767u : q);
        }
}

static lrv_status_t run(const k_contrast_norm_params_t *p, int w, int h, const uint8_t *y, int16_t *o)
{
    lrv_status_t st;
    k_ctx_t kc;
    assert_int_equal(k_ctx_init(&kc, scratch, sizeof scratch), LRV_OK);
    lrv_heap_guard_arm();
    st = k_contrast_norm_u8(&kc, p, (k_dims_t){ w, h }, y, o);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    return st;
}

static void test_cnorm_taps(void **state)
{
    k_contrast_norm_params_t p, keep;
    uint32_t sum = 0;
    int i;
    (void)state;
    assert_int_equal(k_contrast_norm_params_init(&p, K_CONTRAST_NORM_SIGMA), LRV_OK);
    for (i = 0; i < 16; i++) {
        sum += p.taps[i];
        assert_int_equal(p.taps[i], p.taps[15 - i]);
        if (i > 0 && i < 8)
            assert_true(p.taps[i] >= p.taps[i - 1]);
    }
    assert_int_equal(sum, 32768u);
    /* sigma 3: outermost / centre = exp(-(7.5^2 - 0.5^2) / 18) = 0.0439 */
    assert_true(fabs((double)p.taps[0] / p.taps[7] - 0.0439) < 0.002);
    keep = p;
    assert_int_equal(k_contrast_norm_params_init(&p, 0.0f), LRV_ERR_RANGE);
    assert_int_equal(k_contrast_norm_params_init(&p, -1.0f), LRV_ERR_RANGE);
    assert_int_equal(k_contrast_norm_params_init(&p, NAN), LRV_ERR_RANGE);
    assert_int_equal(k_contrast_norm_params_init(&p, INFINITY), LRV_ERR_RANGE);
    assert_int_equal(k_contrast_norm_params_init(NULL, 3.0f), LRV_ERR_ARG);
    assert_int_equal(k_contrast_norm_params_init(NULL, NAN), LRV_ERR_ARG);
    assert_memory_equal(&p, &keep, sizeof p);           /* unchanged by the failures */
}

static void test_cnorm_flat(void **state)
{
    /* c -> round(1024 c / (c + 1)): 0, 512, 930.9, 1013.9, 1018.9, 1020 */
    static const int level[] = { 0, 1, 10, 100, 200, 255 };
    static const int16_t expect[] = { 0, 512, 931, 1014, 1019, 1020 };
    k_contrast_norm_params_t p;
    size_t k;
    int i;
    (void)state;
    assert_int_equal(k_contrast_norm_params_init(&p, K_CONTRAST_NORM_SIGMA), LRV_OK);
    for (k = 0; k < sizeof level / sizeof level[0]; k++) {
        memset(img, level[k], MPX);
        assert_int_equal(run(&p, 37, 21, img, out), LRV_OK);
        for (i = 0; i < 37 * 21; i++)
            if (out[i] != expect[k])
                fail_msg("level %d pixel %d: %d, want %d", level[k], i, out[i], expect[k]);
    }
}

static void test_cnorm_vs_model(void **state)
{
    static const int dims[][2] = { { 1, 1 }, { 3, 2 }, { 1, 40 }, { 40, 1 }, { 17, 9 }, { 16, 16 }, { 40, 33 },
                                   { MW, MH } };
    k_contrast_norm_params_t p;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof dims / sizeof dims[0]; k++) {
        int w = dims[k][0], h = dims[k][1];
        float sigma = k & 1 ? 2.0f : K_CONTRAST_NORM_SIGMA;
        assert_int_equal(k_contrast_norm_params_init(&p, sigma), LRV_OK);
        make_image(img, w, h, (uint32_t)k + 11u, 40 + 25 * (int)k);
        assert_int_equal(run(&p, w, h, img, out), LRV_OK);
        model(&p, w, h, img, want);
        if (memcmp(out, want, (size_t)w * (size_t)h * 2u) != 0)
            fail_msg("%dx%d sigma %.1f: differs from the integer model", w, h, (double)sigma);
    }
    /* an isolated bright point on black saturates (255 / (K7^2 255 + 1) > 32) */
    memset(img, 0, MPX);
    img[20 * 40 + 20] = 255;
    assert_int_equal(run(&p, 40, 40, img, out), LRV_OK);
    model(&p, 40, 40, img, want);
    assert_memory_equal(out, want, 40 * 40 * 2);
}

/* |out / 1024 - ref| <= 2^-11 + Y * e / (D (D - e)), e = 2^-9 + 2^-13 the
 * bound on the denominator's error, D the exact denominator. */
static void test_cnorm_vs_ref(void **state)
{
    k_contrast_norm_params_t p;
    int i, s;
    double worst = 0.0, worst_share = 0.0;
    (void)state;
    assert_int_equal(k_contrast_norm_params_init(&p, K_CONTRAST_NORM_SIGMA), LRV_OK);
    for (s = 0; s < 4; s++) {
        make_image(img, MW, MH, 100u + (uint32_t)s, 20 + 60 * s);
        assert_int_equal(run(&p, MW, MH, img, out), LRV_OK);
        assert_int_equal(k_contrast_norm_u8_ref(&p, (k_dims_t){ MW, MH }, img, ref), LRV_OK);
        for (i = 0; i < MPX; i++) {
            const double e = 1.0 / 512 + 1.0 / 8192;
            double d = fabs(out[i] / 1024.0 - ref[i]);
            double den = img[i] > 0 ? img[i] / ref[i] : 1.0;
            double bound = 1.0 / 2048 + img[i] * e / (den * (den - e)) + 1e-12;
            if (d > bound)
                fail_msg("image %d pixel %d: %.6f vs ref %.6f, bound %.6f", s, i, out[i] / 1024.0, ref[i], bound);
            worst = d > worst ? d : worst;
            worst_share = d / bound > worst_share ? d / bound : worst_share;
        }
    }
    print_message("contrast norm vs float twin: max %.3f LSB (Q5.10), worst share of bound %.2f\n", worst * 1024.0,
                  worst_share);
}

/* A shadow: the right half of a textured image at a third of its
 * brightness.  At least 16 px from the edge (and from the image borders),
 * the mean and the spread of the normalised values on the two sides must be
 * within 3% of each other (the raw means differ by 3x). */
static void test_cnorm_shadow_step(void **state)
{
    k_contrast_norm_params_t p;
    int x, r;
    double sl = 0, sr = 0, ql = 0, qr = 0, rl = 0, rr = 0, n = 0;
    (void)state;
    assert_int_equal(k_contrast_norm_params_init(&p, K_CONTRAST_NORM_SIGMA), LRV_OK);
    make_image(img, MW, MH, 7u, 160);
    for (r = 0; r < MH; r++)
        for (x = MW / 2; x < MW; x++)
            img[r * MW + x] = (uint8_t)((img[r * MW + x] + 1) / 3);
    assert_int_equal(run(&p, MW, MH, img, out), LRV_OK);
    for (r = 16; r < MH - 16; r++)
        for (x = 16; x < MW / 2 - 16; x++) {
            double a = out[r * MW + x] / 1024.0, b = out[r * MW + x + MW / 2] / 1024.0;
            sl += a; ql += a * a; sr += b; qr += b * b;
            rl += img[r * MW + x]; rr += img[r * MW + x + MW / 2];
            n++;
        }
    {
        double ml = sl / n, mr = sr / n;
        double dl = sqrt(ql / n - ml * ml), dr = sqrt(qr / n - mr * mr);
        print_message("shadow step 1/3: raw mean %.1f vs %.1f (x%.2f); normalised mean %.4f vs %.4f (%.2f%%), "
                      "std %.4f vs %.4f (%.2f%%)\n", rl / n, rr / n, rl / rr, ml, mr, 100.0 * (ml / mr - 1.0),
                      dl, dr, 100.0 * (dl / dr - 1.0));
        assert_true(rl / rr > 2.9);
        assert_true(fabs(ml / mr - 1.0) < 0.03);
        assert_true(fabs(dl / dr - 1.0) < 0.03);
    }
}

#define GOLDEN_CNORM_FNV 0x7d4b5728u
static void test_cnorm_golden_hash(void **state)
{
    k_contrast_norm_params_t p;
    uint32_t h = 2166136261u;
    int i;
    (void)state;
    assert_int_equal(k_contrast_norm_params_init(&p, K_CONTRAST_NORM_SIGMA), LRV_OK);
    make_image(img, MW, MH, 2024u, 120);
    assert_int_equal(run(&p, MW, MH, img, out), LRV_OK);
    for (i = 0; i < MPX; i++) {
        uint16_t v = (uint16_t)out[i];
        h = (h ^ (v & 0xffu)) * 16777619u;
        h = (h ^ (uint32_t)(v >> 8)) * 16777619u;
    }
    if (h != GOLDEN_CNORM_FNV)
        fail_msg("fnv1a 0x%08x, want 0x%08x", (unsigned)h, GOLDEN_CNORM_FNV);
}

static void test_cnorm_bad_input(void **state)
{
    const k_dims_t d8 = { 8, 8 };
    k_contrast_norm_params_t p, q;
    k_ctx_t kc, bad;
    int i;
    (void)state;
    assert_int_equal(k_contrast_norm_params_init(&p, K_CONTRAST_NORM_SIGMA), LRV_OK);
    assert_int_equal(k_contrast_norm_u8_get_buffer_size((k_dims_t){ MW, MH }), K_CONTRAST_NORM_U8_BUFFER_SIZE(MW, MH));
    assert_int_equal(k_contrast_norm_u8_get_buffer_size((k_dims_t){ 0, 5 }), 0);
    assert_int_equal(k_contrast_norm_u8_get_buffer_size((k_dims_t){ 5, K_CONTRAST_NORM_MAX_DIM + 1 }), 0);
    assert_int_equal(k_ctx_init(&kc, scratch, sizeof scratch), LRV_OK);
    for (i = 0; i < 64; i++)
        out[i] = 0x5a5a;
    memset(img, 100, 64);
    /* ARG: NULL ctx, params, input, output, scratch; misaligned scratch */
    assert_int_equal(k_contrast_norm_u8(NULL, &p, d8, img, out), LRV_ERR_ARG);
    assert_int_equal(k_contrast_norm_u8(&kc, NULL, d8, img, out), LRV_ERR_ARG);
    assert_int_equal(k_contrast_norm_u8(&kc, &p, d8, NULL, out), LRV_ERR_ARG);
    assert_int_equal(k_contrast_norm_u8(&kc, &p, d8, img, NULL), LRV_ERR_ARG);
    bad = kc; bad.buf = NULL; bad.size = 0;
    assert_int_equal(k_contrast_norm_u8(&bad, &p, d8, img, out), LRV_ERR_ARG);
    bad = kc; bad.buf = (uint8_t *)scratch + 2; bad.size = sizeof scratch - 2;
    assert_int_equal(k_contrast_norm_u8(&bad, &p, d8, img, out), LRV_ERR_ARG);
    /* SIZE: dims, scratch */
    assert_int_equal(k_contrast_norm_u8(&kc, &p, (k_dims_t){ 0, 8 }, img, out), LRV_ERR_SIZE);
    assert_int_equal(k_contrast_norm_u8(&kc, &p, (k_dims_t){ 8, K_CONTRAST_NORM_MAX_DIM + 1 }, img, out),
                     LRV_ERR_SIZE);
    bad = kc; bad.size = K_CONTRAST_NORM_U8_BUFFER_SIZE(8, 8) - 1;
    assert_int_equal(k_contrast_norm_u8(&bad, &p, d8, img, out), LRV_ERR_SIZE);
    /* RANGE: taps, path */
    q = p;
    q.taps[0]++;                                        /* asymmetric, sum 32769 */
    assert_int_equal(k_contrast_norm_u8(&kc, &q, d8, img, out), LRV_ERR_RANGE);
    q.taps[15]++;                                       /* symmetric, sum 32770 */
    assert_int_equal(k_contrast_norm_u8(&kc, &q, d8, img, out), LRV_ERR_RANGE);
    assert_int_equal(k_contrast_norm_u8(&kc, &q, (k_dims_t){ 0, 8 }, img, out), LRV_ERR_SIZE);   /* SIZE first */
    assert_int_equal(k_contrast_norm_u8(&kc, &q, d8, NULL, out), LRV_ERR_ARG);                  /* ARG first */
    bad = kc; bad.path = LRV_PATH_COUNT;
    assert_int_equal(k_contrast_norm_u8(&bad, &p, d8, img, out), LRV_ERR_RANGE);
    assert_int_equal(k_contrast_norm_u8_ref(&q, d8, img, ref), LRV_ERR_RANGE);
    assert_int_equal(k_contrast_norm_u8_ref(&p, d8, img, NULL), LRV_ERR_ARG);
    assert_int_equal(k_contrast_norm_u8_ref(&p, (k_dims_t){ 8, 0 }, img, ref), LRV_ERR_SIZE);
    for (i = 0; i < 64; i++)
        assert_int_equal(out[i], 0x5a5a);
    /* exactly the buffer size is enough */
    bad = kc; bad.size = K_CONTRAST_NORM_U8_BUFFER_SIZE(8, 8);
    assert_int_equal(k_contrast_norm_u8(&bad, &p, d8, img, out), LRV_OK);
    assert_int_equal(out[0], 1014);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cnorm_taps),
        cmocka_unit_test(test_cnorm_flat),
        cmocka_unit_test(test_cnorm_vs_model),
        cmocka_unit_test(test_cnorm_vs_ref),
        cmocka_unit_test(test_cnorm_shadow_step),
        cmocka_unit_test(test_cnorm_golden_hash),
        cmocka_unit_test(test_cnorm_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
