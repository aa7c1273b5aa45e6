/* test_gauss_taps.c - k_gauss_taps_u16 and the deterministic exp it uses
 * (lrv_exp_det), portable (also cross-built and run under qemu).
 *
 * Golden taps were computed independently with Python's math.exp and the
 * algorithm written out in the header (cumulative rounding of one half,
 * sort, centre fix), sigmas chosen exactly representable in float, and the
 * n = 5, sigma = 1 row by hand: exp(-2) = 0.135335, exp(-0.5) = 0.606531,
 * W = 2.483733, 32768 * 0.135335 / W = 1785.48 -> 1785,
 * 32768 * 0.741866 / W = 9787.4 -> 9787 - 1785 = 8002, centre
 * 32768 - 2 * 9787 = 13194.  The golden FNV-1a hash is the x86-64 result;
 * the same binary cross-built for aarch64 and i686 must reproduce it (SPEC
 * section 5).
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
#include "lrv_math.h"
#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"

#define ROWS(t) (sizeof(t) / sizeof((t)[0]))

/* FNV-1a (lrv_test_maps.h) */
#define fnv1a lrv_test_fnv1a
#define FNV_INIT LRV_TEST_FNV_INIT

/* ---- exp ------------------------------------------------------------------ */

static void test_gauss_exp_det_vs_libm(void **state)
{
    double x, worst = 0.0;
    int i;
    (void)state;
    assert_true(lrv_exp_det(0.0) == 1.0);
    assert_true(lrv_exp_det(1.5) == 1.0);             /* x > 0 clamps to 0 */
    assert_true(lrv_exp_det(-746.0) == 0.0);
    assert_true(lrv_exp_det(-1e300) == 0.0);
    assert_true(lrv_exp_det(-700.0) > 0.0);
    /* exp(-0.5) to within 1e-16 */
    assert_true(lrv_exp_det(-0.5) > 0.6065306597126334 - 1e-16
                && lrv_exp_det(-0.5) < 0.6065306597126334 + 1e-16);
    for (i = 0; i <= 200000; i++) {
        double e, g, r;
        x = -(double)i * 0.0035;                          /* 0 .. -700 */
        e = exp(x);
        g = lrv_exp_det(x);
        r = fabs(g - e) / e;
        if (r > worst)
            worst = r;
    }
    if (worst > 1e-15)
        fail_msg("worst relative error %.3g vs libm exp", worst);
    print_message("exp: worst relative error %.3g vs libm over [-700, 0]\n", worst);
    /* monotone on a fine grid around a reduction boundary (k changes at ln2/2) */
    for (x = -0.3, i = 0; i < 1000; i++, x -= 1e-4)
        assert_true(lrv_exp_det(x - 1e-4) < lrv_exp_det(x));
}

/* ---- taps ----------------------------------------------------------------- */

static void test_gauss_taps_golden(void **state)
{
    static const struct { int n; float sigma; uint16_t t[25]; } g[] = {
        { 1, 1.0f, { 32768 } },
        { 2, 1.0f, { 16384, 16384 } },
        { 3, 0.01f, { 0, 32768, 0 } },
        { 5, 1.0f, { 1785, 8002, 13194, 8002, 1785 } },
        { 7, 0.0f, { 950, 3402, 7313, 9438, 7313, 3402, 950 } },          /* OpenCV default sigma 1.4 */
        { 6, 0.75f, { 67, 2359, 13958, 13958, 2359, 67 } },
        { 9, 100.0f, { 3639, 3641, 3641, 3642, 3642, 3642, 3641, 3641, 3639 } },
        { 12, 2.0f, { 149, 522, 1417, 2999, 4946, 6351, 6351, 4946, 2999, 1417, 522, 149 } },
        { 25, 4.0f, { 36, 75, 144, 260, 443, 708, 1063, 1499, 1986, 2471, 2889, 3173, 3274,
                      3173, 2889, 2471, 1986, 1499, 1063, 708, 443, 260, 144, 75, 36 } },
    };
    uint16_t t[K_GAUSS_MAX_TAPS];
    size_t r;
    int i;
    (void)state;
    for (r = 0; r < ROWS(g); r++) {
        assert_int_equal(k_gauss_taps_u16(g[r].n, g[r].sigma, t), LRV_OK);
        for (i = 0; i < g[r].n; i++)
            if (t[i] != g[r].t[i])
                fail_msg("n %d sigma %g tap %d: %u, want %u", g[r].n, (double)g[r].sigma, i,
                         (unsigned)t[i], (unsigned)g[r].t[i]);
    }
    /* n = 255 ends: the flattest kernel puts the 2-LSB centre fix to work */
    assert_int_equal(k_gauss_taps_u16(255, 1e6f, t), LRV_OK);
    assert_int_equal(t[0], 128);
    assert_int_equal(t[126], 129);
    assert_int_equal(t[127], 130);
    assert_int_equal(k_gauss_taps_u16(255, 0.0f, t), LRV_OK);
    assert_int_equal(t[0], 1);
    assert_int_equal(t[127], 340);
}

/* Every n in 1..255 over a range of sigmas: sum exactly 32768, symmetric,
 * non-increasing from the centre, within 1 LSB of the ideal (centre 2). */
static void test_gauss_taps_properties(void **state)
{
    static const float sigmas[] = { 0.0f, -1.0f, 0.001f, 0.1f, 0.3f, 0.5f, 0.8f, 1.0f, 1.7f, 2.5f,
                                    4.0f, 7.3f, 12.0f, 30.0f, 64.0f, 150.0f, 1000.0f, 1e6f, 1e30f };
    uint16_t t[K_GAUSS_MAX_TAPS];
    double w[K_GAUSS_MAX_TAPS], worst_side = 0.0, worst_centre = 0.0;
    size_t s;
    int n, i;
    (void)state;
    for (n = 1; n <= K_GAUSS_MAX_TAPS; n++)
        for (s = 0; s < ROWS(sigmas); s++) {
            uint32_t sum = 0;
            int c = (n - 1) / 2;
            assert_int_equal(k_gauss_taps_u16(n, sigmas[s], t), LRV_OK);
            assert_int_equal(k_gauss_taps_u16_ref(n, sigmas[s], w), LRV_OK);
            for (i = 0; i < n; i++) {
                double e = fabs((double)t[i] - 32768.0 * w[i]);
                int centre = (n & 1) && i == c;
                sum += t[i];
                if (t[i] != t[n - 1 - i])
                    fail_msg("n %d sigma %g: tap %d != tap %d", n, (double)sigmas[s], i, n - 1 - i);
                if (i < c && t[i] > t[i + 1])
                    fail_msg("n %d sigma %g: not monotone at %d (%u > %u)", n, (double)sigmas[s], i,
                             (unsigned)t[i], (unsigned)t[i + 1]);
                if (centre) { if (e > worst_centre) worst_centre = e; }
                else if (e > worst_side) worst_side = e;
            }
            if (sum != 32768u)
                fail_msg("n %d sigma %g: taps sum to %u", n, (double)sigmas[s], (unsigned)sum);
        }
    if (worst_side > 1.0 + 1e-9 || worst_centre > 2.0 + 1e-9)
        fail_msg("tap error %.4f LSB (centre %.4f)", worst_side, worst_centre);
    print_message("taps: worst error %.4f LSB, centre %.4f LSB\n", worst_side, worst_centre);
}

static void test_gauss_taps_bad_input(void **state)
{
    uint16_t t[K_GAUSS_MAX_TAPS + 1];
    double w[K_GAUSS_MAX_TAPS + 1];
    int i;
    (void)state;
    for (i = 0; i < K_GAUSS_MAX_TAPS + 1; i++)
        t[i] = 0xa5a5u;
    assert_int_equal(k_gauss_taps_u16(5, 1.0f, NULL), LRV_ERR_ARG);
    assert_int_equal(k_gauss_taps_u16(0, 1.0f, t), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16(-3, 1.0f, t), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16(256, 1.0f, t), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16(256, NAN, t), LRV_ERR_SIZE);          /* SIZE before RANGE */
    assert_int_equal(k_gauss_taps_u16(5, NAN, t), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_taps_u16(5, INFINITY, t), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_taps_u16(5, -INFINITY, NULL), LRV_ERR_ARG);    /* ARG first */
    for (i = 0; i < K_GAUSS_MAX_TAPS + 1; i++)
        assert_int_equal(t[i], 0xa5a5u);                                    /* not written */
    assert_int_equal(k_gauss_taps_u16_ref(256, 1.0f, w), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16_ref(5, NAN, w), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_taps_u16_ref(5, 1.0f, NULL), LRV_ERR_ARG);
}

static void test_gauss_taps_no_heap(void **state)
{
    uint16_t t[K_GAUSS_MAX_TAPS];
    double w[K_GAUSS_MAX_TAPS];
    (void)state;
    lrv_heap_guard_arm();
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, t), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(255, 3.0f, t), LRV_OK);
    assert_int_equal(k_gauss_taps_u16_ref(255, 3.0f, w), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

/* Golden FNV-1a hash from x86-64; aarch64 and i686 must give the same. */
#define GOLD_TAPS 0x0b952898u

static void test_gauss_taps_golden_hash(void **state)
{
    static const float sg[7] = { 0.0f, 0.37f, 1.1f, 2.9f, 6.6f, 17.0f, 333.0f };
    uint16_t t[K_GAUSS_MAX_TAPS];
    uint32_t ht = FNV_INIT;
    int n, s, i;
    (void)state;
    /* every n at seven sigmas, little-endian */
    for (n = 1; n <= K_GAUSS_MAX_TAPS; n++)
        for (s = 0; s < 7; s++) {
            assert_int_equal(k_gauss_taps_u16(n, sg[s], t), LRV_OK);
            for (i = 0; i < n; i++) {
                uint8_t b[2] = { (uint8_t)t[i], (uint8_t)(t[i] >> 8) };
                ht = fnv1a(ht, b, 2);
            }
        }
    print_message("taps hash 0x%08x\n", (unsigned)ht);
    assert_int_equal(ht, GOLD_TAPS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gauss_exp_det_vs_libm),
        cmocka_unit_test(test_gauss_taps_golden),
        cmocka_unit_test(test_gauss_taps_properties),
        cmocka_unit_test(test_gauss_taps_bad_input),
        cmocka_unit_test(test_gauss_taps_no_heap),
        cmocka_unit_test(test_gauss_taps_golden_hash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
