/* test_yuv.c - k_yuv_u8, portable (also cross-built and run under qemu):
 * hand-computed colours, every one of the 2^24 colours against an integer
 * model (floors by division, not shifts) and against the float twin (within
 * 1 DN), a golden FNV-1a hash of all 2^24 outputs that must be the same on
 * every target, no heap use, and bad input.  (Equality with OpenCV's
 * cvtColor is checked in tests/test_host_warp.c.)
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "k_yuv_u8.h"
#include "lrv_heap_guard.h"

#define CW 512
#define CH 512
#define CHUNK (CW * CH)

static uint8_t in[CHUNK * 3], y[CHUNK], u[CHUNK], v[CHUNK], ry[CHUNK], ru[CHUNK], rv[CHUNK];

static int floordiv(int a, int b)
{
    int q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

static int sat(int x)
{
    return x < 0 ? 0 : x > 255 ? 255 : x;
}

static void model(int r, int g, int b, int out[3])
{
    int yy = floordiv(r * 4899 + g * 9617 + b * 1868 + 8192, 16384);
    out[0] = yy;
    out[1] = sat(floordiv((b - yy) * 8061 + 128 * 16384 + 8192, 16384));
    out[2] = sat(floordiv((r - yy) * 14369 + 128 * 16384 + 8192, 16384));
}

static void fill_chunk(uint32_t base)
{
    uint32_t i;
    for (i = 0; i < CHUNK; i++) {
        uint32_t c = base + i;
        in[3 * i] = (uint8_t)(c >> 16);
        in[3 * i + 1] = (uint8_t)(c >> 8);
        in[3 * i + 2] = (uint8_t)c;
    }
}

static void test_yuv_hand_values(void **state)
{
    /* R, G, B -> Y, U, V worked by hand from the Q14 formula */
    static const uint8_t c[][6] = {
        { 0, 0, 0, 0, 128, 128 },         { 255, 255, 255, 255, 128, 128 },
        { 255, 0, 0, 76, 91, 255 },       /* V = 285.5 saturates */
        { 0, 255, 0, 150, 54, 0 },        /* V = floor(-50006 / 16384) = -4 saturates */
        { 0, 0, 255, 29, 239, 103 },      { 128, 128, 128, 128, 128, 128 },
        { 10, 200, 77, 129, 102, 24 },    /* Y = 2124418 >> 14 = 129; U 1686172, V 395433 >> 14 */
    };
    int i, m[3];
    uint8_t px[3], oy, ou, ov;
    (void)state;
    for (i = 0; i < (int)(sizeof c / sizeof c[0]); i++) {
        memcpy(px, c[i], 3);
        assert_int_equal(k_yuv_u8((k_dims_t){ 1, 1 }, px, &oy, &ou, &ov), LRV_OK);
        model(c[i][0], c[i][1], c[i][2], m);
        if (oy != c[i][3] || ou != c[i][4] || ov != c[i][5] || m[0] != oy || m[1] != ou || m[2] != ov)
            fail_msg("(%d,%d,%d): %d %d %d, want %d %d %d (model %d %d %d)", c[i][0], c[i][1], c[i][2], oy, ou, ov,
                     c[i][3], c[i][4], c[i][5], m[0], m[1], m[2]);
    }
}

#define GOLDEN_YUV_FNV 0x46d1c03du
static void test_yuv_all_colours(void **state)
{
    uint32_t base, i, h = 2166136261u;
    int worst = 0;
    (void)state;
    for (base = 0; base < (1u << 24); base += CHUNK) {
        fill_chunk(base);
        lrv_heap_guard_arm();
        assert_int_equal(k_yuv_u8((k_dims_t){ CW, CH }, in, y, u, v), LRV_OK);
        assert_int_equal(lrv_heap_guard_disarm(), 0);
        assert_int_equal(k_yuv_u8_ref((k_dims_t){ CW, CH }, in, ry, ru, rv), LRV_OK);
        for (i = 0; i < CHUNK; i++) {
            int m[3], d;
            model(in[3 * i], in[3 * i + 1], in[3 * i + 2], m);
            if (m[0] != y[i] || m[1] != u[i] || m[2] != v[i])
                fail_msg("colour 0x%06x: %d %d %d, model %d %d %d", (unsigned)(base + i), y[i], u[i], v[i], m[0],
                         m[1], m[2]);
            d = abs((int)y[i] - ry[i]);
            d = abs((int)u[i] - ru[i]) > d ? abs((int)u[i] - ru[i]) : d;
            d = abs((int)v[i] - rv[i]) > d ? abs((int)v[i] - rv[i]) : d;
            worst = d > worst ? d : worst;
            h = (h ^ y[i]) * 16777619u;
            h = (h ^ u[i]) * 16777619u;
            h = (h ^ v[i]) * 16777619u;
        }
    }
    print_message("yuv vs float twin over 2^24 colours: max %d DN\n", worst);
    assert_true(worst <= 1);
    if (h != GOLDEN_YUV_FNV)
        fail_msg("fnv1a 0x%08x, want 0x%08x", (unsigned)h, GOLDEN_YUV_FNV);
}

static void test_yuv_bad_input(void **state)
{
    uint8_t px[3] = { 1, 2, 3 }, a = 7, b = 7, c = 7;
    (void)state;
    assert_int_equal(k_yuv_u8((k_dims_t){ 1, 1 }, NULL, &a, &b, &c), LRV_ERR_ARG);
    assert_int_equal(k_yuv_u8((k_dims_t){ 1, 1 }, px, NULL, &b, &c), LRV_ERR_ARG);
    assert_int_equal(k_yuv_u8((k_dims_t){ 1, 1 }, px, &a, NULL, &c), LRV_ERR_ARG);
    assert_int_equal(k_yuv_u8((k_dims_t){ 1, 1 }, px, &a, &b, NULL), LRV_ERR_ARG);
    assert_int_equal(k_yuv_u8((k_dims_t){ 0, 1 }, px, &a, &b, &c), LRV_ERR_SIZE);
    assert_int_equal(k_yuv_u8((k_dims_t){ 1, -3 }, px, &a, &b, &c), LRV_ERR_SIZE);
    assert_int_equal(k_yuv_u8((k_dims_t){ K_YUV_MAX_DIM + 1, 1 }, px, &a, &b, &c), LRV_ERR_SIZE);
    assert_int_equal(k_yuv_u8_ref((k_dims_t){ 1, 0 }, px, &a, &b, &c), LRV_ERR_SIZE);
    assert_int_equal(k_yuv_u8_ref((k_dims_t){ 1, 1 }, px, &a, &b, NULL), LRV_ERR_ARG);
    assert_true(a == 7 && b == 7 && c == 7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_yuv_hand_values),
        cmocka_unit_test(test_yuv_all_colours),
        cmocka_unit_test(test_yuv_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
