/* test_gauss_sep.c - k_gauss_sep_u8 and its float twin, portable (also
 * cross-built and run under qemu).  Dense results are compared exactly
 * against an integer model written here (per-pixel clamped indices, no
 * scratch) and within 1 DN against the float twin; asymmetric taps, a
 * constant image and an impulse by hand; every error status; no heap use;
 * and a golden FNV-1a hash (the x86-64 result) that aarch64 and i686 must
 * reproduce (SPEC section 5).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "k_gauss_sep_u8.h"
#include "k_gauss_taps_u16.h"
#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"
#include "lrv_test_paths.h"

#define ROWS(t) (sizeof(t) / sizeof((t)[0]))

/* FNV-1a (lrv_test_maps.h) */
#define fnv1a lrv_test_fnv1a
#define FNV_INIT LRV_TEST_FNV_INIT

static uint32_t xs_state;
static uint32_t xs(void)
{
    return lrv_test_xorshift32(&xs_state);
}

static int clampi(int v, int lo, int hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Integer model of k_gauss_sep_u8: both passes per pixel, clamped indices. */
static uint8_t model_sep_pixel(const uint16_t *t, int n, int w, int h, const uint8_t *in, int x, int y)
{
    int a = n / 2, i, j;
    uint64_t acc = 0;
    for (j = 0; j < n; j++) {
        int yy = clampi(y + j - a, 0, h - 1);
        uint64_t s = 0, hq;
        for (i = 0; i < n; i++)
            s += (uint64_t)t[i] * in[(size_t)yy * (size_t)w + (size_t)clampi(x + i - a, 0, w - 1)];
        hq = (s + 64u) / 128u;                 /* Q8.8, round half up */
        acc += (uint64_t)t[j] * hq;
    }
    acc = (acc + (1u << 22)) / (1u << 23);
    return (uint8_t)(acc > 255u ? 255u : acc);
}

/* The kernel with the pre-struct argument list, for the cases below. */
static lrv_status_t sep(const uint16_t *t, int n, int w, int h, const uint8_t *in, void *scratch, size_t bytes,
                        uint8_t *out)
{
    const k_gauss_sep_params_t p = { t, n };
    k_ctx_t kc;
    lrv_status_t st = k_ctx_init(&kc, scratch, bytes);
    return st != LRV_OK ? st : k_gauss_sep_u8(&kc, &p, (k_dims_t){ w, h }, in, out);
}

static lrv_status_t sep_ref(const uint16_t *t, int n, int w, int h, const uint8_t *in, uint8_t *out)
{
    const k_gauss_sep_params_t p = { t, n };
    return k_gauss_sep_u8_ref(&p, (k_dims_t){ w, h }, in, out);
}

static size_t sep_size(const uint16_t *t, int n, int w, int h)
{
    const k_gauss_sep_params_t p = { t, n };
    return k_gauss_sep_u8_get_buffer_size(&p, (k_dims_t){ w, h });
}

#define DW 131
#define DH 67
static uint8_t img[DW * DH], outk[DW * DH], outr[DW * DH];
static uint32_t scratch_words[(K_GAUSS_SEP_U8_BUFFER_SIZE(512, 384, 255) + 3) / 4];

static void fill_img(int w, int h)
{
    int i;
    for (i = 0; i < w * h; i++) {
        uint32_t r = xs();
        img[i] = (uint8_t)((r & 0x100u) ? (r >> 24) : (uint8_t)((i % w) * 2 + (i / w)));  /* noise + ramp */
    }
}

static void test_gauss_sep_vs_model_and_ref(void **state)
{
    static const struct { int w, h, n; float sigma; } c[] = {
        { DW, DH, 7, 1.5f }, { DW, DH, 25, 0.0f }, { DW, DH, 12, 2.0f }, { DW, DH, 2, 0.5f },
        { DW, DH, 1, 1.0f }, { 1, 1, 9, 2.0f }, { 1, DH, 5, 1.0f }, { DW, 1, 5, 1.0f },
        { 10, 7, 31, 6.0f }, { 3, 2, 255, 0.0f }, { 64, 40, 101, 20.0f },
    };
    uint16_t t[K_GAUSS_MAX_TAPS];
    size_t k;
    int i, diff_px = 0, total_px = 0, x, y;
    (void)state;
    xs_state = 0x9e3779b9u;
    for (k = 0; k < ROWS(c); k++) {
        int w = c[k].w, h = c[k].h, n = c[k].n;
        size_t need = sep_size(t, n, w, h);
        assert_true(need > 0 && need <= sizeof scratch_words);
        fill_img(w, h);
        assert_int_equal(k_gauss_taps_u16(n, c[k].sigma, t), LRV_OK);
        assert_int_equal(sep(t, n, w, h, img, scratch_words, need, outk), LRV_OK);
        assert_int_equal(sep_ref(t, n, w, h, img, outr), LRV_OK);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                uint8_t m = model_sep_pixel(t, n, w, h, img, x, y);
                int d = abs((int)outk[y * w + x] - (int)outr[y * w + x]);
                if (outk[y * w + x] != m)
                    fail_msg("case %zu (%dx%d n %d) at (%d,%d): %u, model %u", k, w, h, n, x, y,
                             (unsigned)outk[y * w + x], (unsigned)m);
                if (d > 1)
                    fail_msg("case %zu at (%d,%d): %u vs float %u", k, x, y, (unsigned)outk[y * w + x],
                             (unsigned)outr[y * w + x]);
                diff_px += d;
                total_px++;
            }
    }
    /* the Q8.8 intermediate moves the result by < 1/512 DN: a 1-DN
     * difference needs a value within that of a rounding tie */
    if (diff_px * 100 > total_px)
        fail_msg("%d of %d pixels differ from the float twin", diff_px, total_px);
    print_message("dense blur: %d of %d pixels 1 DN from the float twin\n", diff_px, total_px);
    (void)i;
}

/* Taps that are not symmetric, or sum below one, take the kernel's generic
 * path: still exact against the model. */
static void test_gauss_sep_asymmetric_taps(void **state)
{
    static const uint16_t a4[4] = { 1000, 20000, 5000, 6768 }, a3[3] = { 3000, 0, 29768 };
    static const uint16_t a1[1] = { 20000 }, s5[5] = { 100, 200, 300, 200, 100 };
    static const struct { const uint16_t *t; int n; } c[] = { { a4, 4 }, { a3, 3 }, { a1, 1 }, { s5, 5 } };
    size_t k;
    int x, y;
    (void)state;
    xs_state = 0x51ed270bu;
    fill_img(DW, DH);
    for (k = 0; k < ROWS(c); k++) {
        assert_int_equal(sep(c[k].t, c[k].n, DW, DH, img, scratch_words, sizeof scratch_words, outk),
                         LRV_OK);
        assert_int_equal(sep_ref(c[k].t, c[k].n, DW, DH, img, outr), LRV_OK);
        for (y = 0; y < DH; y++)
            for (x = 0; x < DW; x++) {
                uint8_t m = model_sep_pixel(c[k].t, c[k].n, DW, DH, img, x, y);
                if (outk[y * DW + x] != m || abs((int)m - (int)outr[y * DW + x]) > 1)
                    fail_msg("taps %zu at (%d,%d): %u, model %u, float %u", k, x, y, (unsigned)outk[y * DW + x],
                             (unsigned)m, (unsigned)outr[y * DW + x]);
            }
    }
    /* one tap of 20000: out = round(round(in * 20000 / 128) * 20000 / 2^23) */
    assert_int_equal(sep(a1, 1, DW, DH, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
    assert_int_equal(outk[0], (uint8_t)((20000u * ((img[0] * 20000u + 64u) >> 7) + (1u << 22)) >> 23));
}

static void test_gauss_sep_constant_and_impulse(void **state)
{
    uint16_t t[7];
    int i, x, y;
    (void)state;
    assert_int_equal(k_gauss_taps_u16(7, 1.0f, t), LRV_OK);
    /* a constant image is unchanged: taps sum to one exactly */
    for (i = 0; i < 256; i++) {
        memset(img, i, 20 * 10);
        assert_int_equal(sep(t, 7, 20, 10, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
        for (x = 0; x < 200; x++)
            if (outk[x] != i)
                fail_msg("constant %d became %u at %d", i, (unsigned)outk[x], x);
    }
    /* an impulse of 255 at (10, 5) in 21 x 11: the separable product of the taps */
    memset(img, 0, 21 * 11);
    img[5 * 21 + 10] = 255;
    assert_int_equal(sep(t, 7, 21, 11, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
    for (y = 0; y < 11; y++)
        for (x = 0; x < 21; x++) {
            int dx = x - 10, dy = y - 5;
            uint32_t want = 0;
            if (dx >= -3 && dx <= 3 && dy >= -3 && dy <= 3) {
                uint32_t hq = (255u * t[3 - dx] + 64u) >> 7;   /* kernel is symmetric */
                want = (t[3 - dy] * hq + (1u << 22)) >> 23;
            }
            if (outk[y * 21 + x] != want)
                fail_msg("impulse at (%d,%d): %u, want %u", x, y, (unsigned)outk[y * 21 + x], (unsigned)want);
        }
    /* n 7, sigma 1 (Python): 145, 1770, 7931, 13076, ...; centre 255 * (13076 / 32768)^2 = 40.6:
     * h = (255 * 13076 + 64) >> 7 = 26050, (13076 * 26050 + 2^22) >> 23 = 41 (40.6 + rounding) */
    assert_int_equal(t[0], 145);
    assert_int_equal(t[3], 13076);
    assert_int_equal(outk[5 * 21 + 10], 41);
}

static void test_gauss_sep_bad_input(void **state)
{
    static const uint16_t heavy[2] = { 20000, 20000 };
    uint16_t t[5];
    k_gauss_sep_params_t p, q;
    const k_dims_t d = { 20, 10 };
    k_ctx_t kc, bad;
    size_t need;
    int i;
    (void)state;
    assert_int_equal(k_gauss_taps_u16(5, 1.0f, t), LRV_OK);
    p.taps = t;
    p.n_taps = 5;
    need = k_gauss_sep_u8_get_buffer_size(&p, d);
    assert_int_equal(need, 32u * 10u * 2u + 36u);      /* rows padded to 32, pad row 32 + 4 */
    assert_int_equal(need, K_GAUSS_SEP_U8_BUFFER_SIZE(20, 10, 5));
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(NULL, d), 0u);
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(&p, (k_dims_t){ 0, 10 }), 0u);
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(&p, (k_dims_t){ K_GAUSS_MAX_DIM + 1, 1 }), 0u);
    q = p; q.n_taps = 0;
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(&q, d), 0u);
    q = p; q.n_taps = 256;
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(&q, d), 0u);
    assert_int_equal(k_ctx_init(&kc, scratch_words, need), LRV_OK);
    memset(outk, 0x5a, 200);
    /* ARG: NULL ctx, params, taps, in, out, scratch; misaligned scratch */
    assert_int_equal(k_gauss_sep_u8(NULL, &p, d, img, outk), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(&kc, NULL, d, img, outk), LRV_ERR_ARG);
    q = p; q.taps = NULL;
    assert_int_equal(k_gauss_sep_u8(&kc, &q, d, img, outk), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(&kc, &p, d, NULL, outk), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(&kc, &p, d, img, NULL), LRV_ERR_ARG);
    bad = kc; bad.buf = NULL; bad.size = 0;
    assert_int_equal(k_gauss_sep_u8(&bad, &p, d, img, outk), LRV_ERR_ARG);
    bad = kc; bad.buf = (uint8_t *)scratch_words + 2;
    assert_int_equal(k_gauss_sep_u8(&bad, &p, d, img, outk), LRV_ERR_ARG);
    /* SIZE: scratch, dims, n_taps */
    bad = kc; bad.size = need - 1;
    assert_int_equal(k_gauss_sep_u8(&bad, &p, d, img, outk), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_sep_u8(&kc, &p, (k_dims_t){ 0, 10 }, img, outk), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_sep_u8(&kc, &p, (k_dims_t){ 20, K_GAUSS_MAX_DIM + 1 }, img, outk), LRV_ERR_SIZE);
    q = p; q.n_taps = 0;
    assert_int_equal(k_gauss_sep_u8(&kc, &q, d, img, outk), LRV_ERR_SIZE);
    /* RANGE: taps above one, a path outside the enum */
    q.taps = heavy; q.n_taps = 2;
    assert_int_equal(k_gauss_sep_u8(&kc, &q, d, img, outk), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_sep_u8(&kc, &q, (k_dims_t){ 0, 10 }, img, outk), LRV_ERR_SIZE);   /* SIZE first */
    assert_int_equal(k_gauss_sep_u8(&kc, &q, d, NULL, outk), LRV_ERR_ARG);                    /* ARG first */
    bad = kc; bad.path = LRV_PATH_COUNT;
    assert_int_equal(k_gauss_sep_u8(&bad, &p, d, img, outk), LRV_ERR_RANGE);
    for (i = 0; i < 200; i++)
        assert_int_equal(outk[i], 0x5a);                 /* not written on error */
    assert_int_equal(k_gauss_sep_u8_ref(&q, d, img, outr), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_sep_u8_ref(&p, d, NULL, outr), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8_ref(NULL, d, img, outr), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8_ref(&p, (k_dims_t){ 20, 0 }, img, outr), LRV_ERR_SIZE);
    /* exactly the buffer size is enough */
    assert_int_equal(k_gauss_sep_u8(&kc, &p, d, img, outk), LRV_OK);
}

static void test_gauss_sep_no_heap(void **state)
{
    uint16_t t[25];
    (void)state;
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, t), LRV_OK);
    lrv_heap_guard_arm();
    assert_int_equal(sep(t, 25, DW, DH, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

/* Golden FNV-1a hash from x86-64; aarch64 and i686 must give the same. */
#define GOLD_DENSE 0xc2424827u

static void test_gauss_sep_golden_hash(void **state)
{
    uint16_t t[K_GAUSS_MAX_TAPS];
    uint32_t hd = FNV_INIT;
    int s;
    (void)state;
    /* dense blur of a hashed 131 x 67 image, n = 7 and n = 25 */
    xs_state = 0xdeadbeefu;
    fill_img(DW, DH);
    for (s = 0; s < 2; s++) {
        int nn = s ? 25 : 7;
        assert_int_equal(k_gauss_taps_u16(nn, s ? 4.0f : 1.3f, t), LRV_OK);
        assert_int_equal(sep(t, nn, DW, DH, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
        hd = fnv1a(hd, outk, DW * DH);
    }
    print_message("dense hash 0x%08x\n", (unsigned)hd);
    assert_int_equal(hd, GOLD_DENSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gauss_sep_vs_model_and_ref),
        cmocka_unit_test(test_gauss_sep_asymmetric_taps),
        cmocka_unit_test(test_gauss_sep_constant_and_impulse),
        cmocka_unit_test(test_gauss_sep_bad_input),
        cmocka_unit_test(test_gauss_sep_no_heap),
        cmocka_unit_test(test_gauss_sep_golden_hash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
