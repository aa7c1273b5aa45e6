/* test_gauss_window3.c - k_gauss_window3_u8 and its float twin, portable
 * (also cross-built and run under qemu): exact halves and wholes, hand
 * cases for the rounding, windows partly and wholly outside the map, random
 * windows exactly against an integer model written here (the 2-D sum of
 * products) and within the final rounding of the float twin, every error
 * status, no heap use, and a golden FNV-1a hash (the x86-64 result) that
 * aarch64 and i686 must reproduce.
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

#include "k_gauss_taps_u16.h"
#include "k_gauss_window3_u8.h"
#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"
#include "lrv_test_paths.h"

/* FNV-1a (lrv_test_maps.h) */
#define fnv1a lrv_test_fnv1a
#define FNV_INIT LRV_TEST_FNV_INIT

/* Little-endian bytes of a uint32, so the hash does not depend on the host. */
static uint32_t fnv1a_u32(uint32_t h, uint32_t v)
{
    uint8_t b[4] = { (uint8_t)v, (uint8_t)(v >> 8), (uint8_t)(v >> 16), (uint8_t)(v >> 24) };
    return fnv1a(h, b, 4);
}

static uint32_t xs_state;
static uint32_t xs(void)
{
    return lrv_test_xorshift32(&xs_state);
}

/* Integer model of k_gauss_window3_u8: the 2-D sum of products. */
static void model_window3(const uint16_t *tx, int nx, const uint16_t *ty, int ny, int w, int h,
                          const uint8_t *f, int x0, int y0, int32_t out[3])
{
    uint64_t a[3] = { 0, 0, 0 };
    int i, j, c;
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            int x = x0 + i, y = y0 + j;
            if (x < 0 || y < 0 || x >= w || y >= h)
                continue;
            for (c = 0; c < 3; c++)
                if (f[(size_t)y * (size_t)w + (size_t)x] & (1u << c))
                    a[c] += (uint64_t)tx[i] * ty[j];
        }
    for (c = 0; c < 3; c++)
        out[c] = (int32_t)((a[c] + 16384u) / 32768u);
}

/* k_gauss_window3_u8 with the pre-struct argument list, for the cases below. */
static lrv_status_t win(const uint16_t *tx, int nx, const uint16_t *ty, int ny, int w, int h, const uint8_t *f,
                        int x0, int y0, uint16_t out[3])
{
    const k_gauss_window_params_t p = { tx, nx, ty, ny };
    const k_gauss_window_origin_t o = { x0, y0 };
    return k_gauss_window3_u8(&p, (k_dims_t){ w, h }, f, o, out);
}

static lrv_status_t win_ref(const uint16_t *tx, int nx, const uint16_t *ty, int ny, int w, int h,
                            const uint8_t *f, int x0, int y0, double out[3])
{
    const k_gauss_window_params_t p = { tx, nx, ty, ny };
    const k_gauss_window_origin_t o = { x0, y0 };
    return k_gauss_window3_u8_ref(&p, (k_dims_t){ w, h }, f, o, out);
}

static uint8_t map[64 * 48];

static void test_gauss_window_full_and_half(void **state)
{
    uint16_t tx[25], ty[12];
    uint16_t o[3];
    int i, x, y;
    uint32_t left = 0;
    (void)state;
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, tx), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(12, 0.0f, ty), LRV_OK);
    /* all ground: exactly one */
    memset(map, K_GAUSS_FLAG_GROUND, sizeof map);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, 10, 20, o), LRV_OK);
    assert_int_equal(o[0], 32768);
    assert_int_equal(o[1], 0);
    assert_int_equal(o[2], 0);
    /* all three flags everywhere */
    memset(map, 7, sizeof map);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 32768);
    assert_int_equal(o[1], 32768);
    assert_int_equal(o[2], 32768);
    /* top 6 of 12 rows ground, bottom 6 obstacle: exactly one half each (even
     * symmetric taps) */
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++)
            map[y * 64 + x] = (uint8_t)(y < 26 ? K_GAUSS_FLAG_GROUND : K_GAUSS_FLAG_OBSTACLE);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, 5, 20, o), LRV_OK);
    assert_int_equal(o[0], 16384);
    assert_int_equal(o[1], 0);
    assert_int_equal(o[2], 16384);
    /* left 12 of 25 columns footline: the sum of those 12 taps, exactly */
    for (i = 0; i < 12; i++)
        left += tx[i];
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++)
            map[y * 64 + x] = (uint8_t)(x < 30 ? K_GAUSS_FLAG_FOOTLINE : 0);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, 18, 3, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(o[1], (int32_t)left);
    assert_int_equal(o[2], 0);
    assert_int_equal(left, 14786u);   /* (32768 - centre 3196) / 2: n = 25, sigma 4.1 */
}

static void test_gauss_window_golden(void **state)
{
    static const uint16_t t3[3] = { 8192, 16384, 8192 };
    static const uint16_t th[2] = { 16384, 16384 }, tv[2] = { 1, 32767 };
    static const uint16_t tq[2] = { 3, 32765 };
    uint8_t m[9] = { 0 };
    uint16_t o[3];
    (void)state;
    m[4] = K_GAUSS_FLAG_GROUND;                           /* centre: 16384 * 16384 / 32768 */
    assert_int_equal(win(t3, 3, t3, 3, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 8192);
    m[4] = 0;
    m[0] = K_GAUSS_FLAG_OBSTACLE;                         /* corner: 8192 * 8192 / 32768 */
    m[5] = K_GAUSS_FLAG_FOOTLINE;                         /* edge: 16384 * 8192 / 32768 */
    assert_int_equal(win(t3, 3, t3, 3, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(o[1], 4096);
    assert_int_equal(o[2], 2048);
    /* rounding: 16384 * 1 / 32768 = 0.5 -> 1 (ties away); 3 * 16384 / 32768 = 1.5 -> 2;
     * one below a tie rounds down: flags on both top pixels under tq x tv */
    memset(m, 0, sizeof m);
    m[0] = K_GAUSS_FLAG_GROUND;
    assert_int_equal(win(th, 2, tv, 2, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 1);
    assert_int_equal(win(th, 2, tq, 2, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 2);
    assert_int_equal(win(tq, 2, tv, 2, 3, 3, m, 0, 0, o), LRV_OK);   /* 3 / 32768 */
    assert_int_equal(o[0], 0);
    m[1] = K_GAUSS_FLAG_GROUND;                           /* (3 + 32765) * 1 / 32768 = 1 */
    assert_int_equal(win(tq, 2, tv, 2, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 1);
}

static void test_gauss_window_outside(void **state)
{
    uint16_t tx[25], ty[12];
    uint16_t o[3];
    int32_t want[3];
    uint32_t sx = 0, sy = 0;
    int i;
    (void)state;
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, tx), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(12, 0.0f, ty), LRV_OK);
    memset(map, K_GAUSS_FLAG_GROUND, sizeof map);
    /* 5 columns hang off the left edge: G = sum of the 20 taps inside */
    for (i = 5; i < 25; i++)
        sx += tx[i];
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, -5, 10, o), LRV_OK);
    assert_int_equal(o[0], (int32_t)sx);
    /* and 3 rows off the bottom: G = round(sx * sy / 32768) */
    for (i = 0; i < 9; i++)
        sy += ty[i];
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, -5, 39, o), LRV_OK);
    assert_int_equal(o[0], (int32_t)(((uint64_t)sx * sy + 16384u) / 32768u));
    /* right edge */
    model_window3(tx, 25, ty, 12, 64, 48, map, 50, 0, want);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, 50, 0, o), LRV_OK);
    assert_int_equal(o[0], want[0]);
    assert_true(o[0] < 32768 && o[0] > 16384);
    /* wholly outside, including far-away origins: zeros */
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, -25, 0, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, 64, 0, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, 0, 48, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, INT32_MIN, INT32_MAX, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, INT32_MAX, INT32_MIN, o), LRV_OK);
    assert_int_equal(o[0], 0);
    /* a window larger than the image: every pixel inside */
    {
        uint16_t big[255];
        uint8_t one = K_GAUSS_FLAG_OBSTACLE;
        assert_int_equal(k_gauss_taps_u16(255, 0.0f, big), LRV_OK);
        assert_int_equal(win(big, 255, big, 255, 1, 1, &one, -127, -127, o), LRV_OK);
        assert_int_equal(o[2], (int32_t)(((uint64_t)big[127] * big[127] + 16384u) / 32768u));
    }
}

static void test_gauss_window_random_vs_model_and_ref(void **state)
{
    uint16_t tx[25], ty[12];
    uint16_t o[3];
    int32_t want[3];
    double r[3], worst = 0.0;
    int k, c, i;
    (void)state;
    xs_state = 0x2545f491u;
    for (k = 0; k < 300; k++) {
        int nx = 1 + (int)(xs() % 25u), ny = 1 + (int)(xs() % 12u);
        int x0 = (int)(xs() % 90u) - 20, y0 = (int)(xs() % 70u) - 15;
        float sg = (float)(xs() % 100u) * 0.1f;
        for (i = 0; i < 64 * 48; i++)
            map[i] = (uint8_t)(xs() >> 24);               /* upper bits set too: ignored */
        assert_int_equal(k_gauss_taps_u16(nx, sg, tx), LRV_OK);
        assert_int_equal(k_gauss_taps_u16(ny, sg, ty), LRV_OK);
        assert_int_equal(win(tx, nx, ty, ny, 64, 48, map, x0, y0, o), LRV_OK);
        assert_int_equal(win_ref(tx, nx, ty, ny, 64, 48, map, x0, y0, r), LRV_OK);
        model_window3(tx, nx, ty, ny, 64, 48, map, x0, y0, want);
        for (c = 0; c < 3; c++) {
            double e = fabs((double)o[c] / 32768.0 - r[c]);
            if (o[c] != want[c])
                fail_msg("window %d flag %d: %d, model %d", k, c, o[c], want[c]);
            if (e > worst)
                worst = e;
        }
    }
    /* the only difference from the float twin is the final rounding */
    if (worst > 0.5 / 32768.0 + 1e-12)
        fail_msg("window vs float twin: %.3g", worst);
}

static void test_gauss_window_bad_input(void **state)
{
    static const uint16_t t[3] = { 8192, 16384, 8192 }, heavy[2] = { 16384, 16385 };
    const k_gauss_window_params_t ok = { t, 3, t, 3 };
    const k_gauss_window_origin_t o0 = { 0, 0 };
    const k_dims_t d = { 3, 3 };
    k_gauss_window_params_t p;
    uint8_t m[9] = { 0 };
    uint16_t o[3] = { 0xa5a5u, 0xa5a5u, 0xa5a5u };
    double r[3];
    (void)state;
    assert_int_equal(k_gauss_window3_u8(NULL, d, m, o0, o), LRV_ERR_ARG);
    p = ok; p.taps_x = NULL;
    assert_int_equal(k_gauss_window3_u8(&p, d, m, o0, o), LRV_ERR_ARG);
    p = ok; p.taps_y = NULL;
    assert_int_equal(k_gauss_window3_u8(&p, d, m, o0, o), LRV_ERR_ARG);
    assert_int_equal(k_gauss_window3_u8(&ok, d, NULL, o0, o), LRV_ERR_ARG);
    assert_int_equal(k_gauss_window3_u8(&ok, d, m, o0, NULL), LRV_ERR_ARG);
    p = ok; p.nx = 0;
    assert_int_equal(k_gauss_window3_u8(&p, d, m, o0, o), LRV_ERR_SIZE);
    p = ok; p.ny = 256;
    assert_int_equal(k_gauss_window3_u8(&p, d, m, o0, o), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_window3_u8(&ok, (k_dims_t){ 0, 3 }, m, o0, o), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_window3_u8(&ok, (k_dims_t){ 3, -1 }, m, o0, o), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_window3_u8(&ok, (k_dims_t){ K_GAUSS_MAX_DIM + 1, 3 }, m, o0, o), LRV_ERR_SIZE);
    p = ok; p.taps_x = heavy; p.nx = 2;
    assert_int_equal(k_gauss_window3_u8(&p, d, m, o0, o), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_window3_u8_ref(&p, d, m, o0, r), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_window3_u8(&p, (k_dims_t){ 0, 3 }, m, o0, o), LRV_ERR_SIZE);   /* SIZE before RANGE */
    assert_int_equal(k_gauss_window3_u8(&p, d, NULL, o0, o), LRV_ERR_ARG);                  /* ARG first */
    p = ok; p.taps_y = heavy; p.ny = 2;
    assert_int_equal(k_gauss_window3_u8(&p, d, m, o0, o), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_window3_u8_ref(&ok, d, m, o0, NULL), LRV_ERR_ARG);
    assert_int_equal(k_gauss_window3_u8_ref(NULL, d, m, o0, r), LRV_ERR_ARG);
    assert_true(o[0] == 0xa5a5u && o[1] == 0xa5a5u && o[2] == 0xa5a5u);               /* not written */
}

static void test_gauss_window_no_heap(void **state)
{
    uint16_t t[25], o[3];
    (void)state;
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, t), LRV_OK);
    lrv_heap_guard_arm();
    assert_int_equal(win(t, 25, t, 25, 64, 48, map, 3, 3, o), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

/* Golden FNV-1a hash from x86-64; aarch64 and i686 must give the same. */
#define GOLD_WINDOW 0x68462218u

static void test_gauss_window_golden_hash(void **state)
{
    uint16_t tx[25], ty[12];
    uint32_t hw = FNV_INIT;
    int i, x, y;
    (void)state;
    /* window fractions over a hashed 64 x 48 map, every window on a 3-px grid */
    xs_state = 0x1234567u;
    for (i = 0; i < 64 * 48; i++)
        map[i] = (uint8_t)(xs() >> 29);
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, tx), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(12, 0.0f, ty), LRV_OK);
    for (y = -6; y < 48; y += 3)
        for (x = -12; x < 64; x += 3) {
            uint16_t o[3];
            assert_int_equal(win(tx, 25, ty, 12, 64, 48, map, x, y, o), LRV_OK);
            for (i = 0; i < 3; i++)
                hw = fnv1a_u32(hw, (uint32_t)o[i]);
        }
    print_message("window hash 0x%08x\n", (unsigned)hw);
    assert_int_equal(hw, GOLD_WINDOW);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gauss_window_full_and_half),
        cmocka_unit_test(test_gauss_window_golden),
        cmocka_unit_test(test_gauss_window_outside),
        cmocka_unit_test(test_gauss_window_random_vs_model_and_ref),
        cmocka_unit_test(test_gauss_window_bad_input),
        cmocka_unit_test(test_gauss_window_no_heap),
        cmocka_unit_test(test_gauss_window_golden_hash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
