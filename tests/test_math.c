/* test_math.c - lrv_math.h's deterministic sin, cos and atan2 against libm
 * over their whole domains (random and special arguments), the identities
 * they must keep, and a golden hash of their bits (the same on every
 * target: x86-64, aarch64, i686). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "lrv_math.h"
#include "lrv_test_maps.h"
#include "lrv_test_paths.h"

#define M_PI 3.14159265358979323846

static double uniform(uint32_t *s, double lo, double hi)
{
    const uint64_t a = lrv_test_xorshift32(s), b = lrv_test_xorshift32(s);
    const double u = (double)((a << 21) ^ b) / 9007199254740992.0;   /* [0, 1), 53 bits */
    return lo + (hi - lo) * u;
}

static void test_math_sincos_vs_libm(void **state)
{
    uint32_t s = 0x1234567u;
    double worst = 0.0;
    (void)state;
    static const double special[] = { 0.0, -0.0, 1e-300, M_PI / 4, M_PI / 2, M_PI, -M_PI, 3 * M_PI / 2, 2 * M_PI,
                                      100.0, -1000.5, 12345.678, 800000.0 };
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
        double sn, cs;
        lrv_sincos_det(special[i], &sn, &cs);
        worst = fmax(worst, fmax(fabs(sn - sin(special[i])), fabs(cs - cos(special[i]))));
    }
    for (int i = 0; i < 200000; i++) {
        const double x = i < 100000 ? uniform(&s, -10.0, 10.0) : uniform(&s, -800000.0, 800000.0);
        double sn, cs;
        lrv_sincos_det(x, &sn, &cs);
        const double e = fmax(fabs(sn - sin(x)), fabs(cs - cos(x)));
        if (e > worst) worst = e;
        assert_true(fabs(sn * sn + cs * cs - 1.0) < 1e-15);
    }
    print_message("sincos: worst |error| against libm %.3g\n", worst);
    assert_true(worst < 2e-16 * 8.0);   /* within a few ulps of 1 wherever libm is */
    {
        double sn, cs;
        lrv_sincos_det(NAN, &sn, &cs);
        assert_true(isnan(sn) && isnan(cs));
        lrv_sincos_det(1e300, &sn, &cs);
        assert_true(sn == 0.0 && cs == 1.0);
    }
}

static void test_math_atan2_vs_libm(void **state)
{
    uint32_t s = 0x2468ace1u;
    double worst = 0.0;
    (void)state;
    static const double special[][2] = { { 0, 1 }, { 1, 0 }, { 0, -1 }, { -1, 0 }, { 1, 1 }, { -1, -1 }, { 1, -1 },
                                         { 1e-300, 1 }, { 1, 1e-300 }, { 3, 4 }, { -5, 12 }, { 0.2679, 1 } };
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
        const double e = fabs(lrv_atan2_det(special[i][0], special[i][1]) - atan2(special[i][0], special[i][1]));
        if (e > worst) worst = e;
    }
    for (int i = 0; i < 200000; i++) {
        const double y = uniform(&s, -1000.0, 1000.0), x = uniform(&s, -1000.0, 1000.0);
        const double a = lrv_atan2_det(y, x);
        const double e = fabs(a - atan2(y, x));
        if (e > worst) worst = e;
        assert_true(a > -M_PI - 1e-15 && a <= M_PI + 1e-15);
    }
    print_message("atan2: worst |error| against libm %.3g\n", worst);
    assert_true(worst < 1e-15);
    assert_true(lrv_atan2_det(0.0, 0.0) == 0.0);
    assert_true(fabs(lrv_atan2_det(0.0, -1.0) - M_PI) < 1e-15);
    assert_true(isnan(lrv_atan2_det(NAN, 1.0)) && isnan(lrv_atan2_det(1.0, NAN)));
    /* the angle of a direction sincos made comes back */
    for (int i = 0; i < 10000; i++) {
        const double t = uniform(&s, -3.14159, 3.14159);
        double sn, cs;
        lrv_sincos_det(t, &sn, &cs);
        assert_true(fabs(lrv_atan2_det(sn, cs) - t) < 1e-14);
    }
}

/* The bits themselves: a hash of 4096 results of each, the same on every
 * target (the golden value was taken on x86-64 and holds on aarch64 and
 * i686 with SSE2 arithmetic). */
static void test_math_golden(void **state)
{
    uint32_t s = 0x5eed5eedu, h = LRV_TEST_FNV_INIT;
    (void)state;
    for (int i = 0; i < 4096; i++) {
        const double x = uniform(&s, -20.0, 20.0), y = uniform(&s, -20.0, 20.0);
        double sn, cs, a = lrv_atan2_det(y, x);
        lrv_sincos_det(x, &sn, &cs);
        h = lrv_test_fnv1a(h, &sn, sizeof sn);
        h = lrv_test_fnv1a(h, &cs, sizeof cs);
        h = lrv_test_fnv1a(h, &a, sizeof a);
    }
    print_message("math golden hash 0x%08x\n", h);
    assert_int_equal(h, 0x3c328597u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_math_sincos_vs_libm),
        cmocka_unit_test(test_math_atan2_vs_libm),
        cmocka_unit_test(test_math_golden),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
