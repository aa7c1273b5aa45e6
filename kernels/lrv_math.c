/* lrv_math.c - deterministic elementary functions; see lrv_math.h. */
#include "lrv_math.h"

#include <stdint.h>
#include <string.h>

/* ln 2 split so that k * LN2_HI is exact for |k| < 2^11 (fdlibm's split). */
#define LN2_HI   6.93147180369123816490e-01
#define LN2_LO   1.90821492927058770002e-10
#define INV_LN2  1.44269504088896338700e+00

/* 2^-k for 0 <= k <= 1022, built from its bit pattern (exact). */
static double pow2_neg(int k)
{
    uint64_t bits = (uint64_t)(1023 - k) << 52;
    double d;
    memcpy(&d, &bits, sizeof d);
    return d;
}

double lrv_exp_det(double x)
{
    double a, r, y, p;
    int k;
    if (!(x < 0.0))
        return 1.0;                   /* x >= 0 or NaN */
    a = -x;
    if (a > 745.2)
        return 0.0;                   /* below the smallest subnormal */
    /* a = k ln2 + r, |r| <= ln2 / 2 (plus rounding); exp(-a) = 2^-k exp(-r) */
    k = (int)(a * INV_LN2 + 0.5);
    r = (a - (double)k * LN2_HI) - (double)k * LN2_LO;
    y = -r;
    /* Taylor series of exp(y) to y^13 / 13!, Horner; |y| <= 0.3466 leaves a
     * truncation error below 5e-18. */
    p = 1.0 / 6227020800.0;
    p = p * y + 1.0 / 479001600.0;
    p = p * y + 1.0 / 39916800.0;
    p = p * y + 1.0 / 3628800.0;
    p = p * y + 1.0 / 362880.0;
    p = p * y + 1.0 / 40320.0;
    p = p * y + 1.0 / 5040.0;
    p = p * y + 1.0 / 720.0;
    p = p * y + 1.0 / 120.0;
    p = p * y + 1.0 / 24.0;
    p = p * y + 1.0 / 6.0;
    p = p * y + 0.5;
    p = p * y + 1.0;
    p = p * y + 1.0;
    if (k <= 1022)
        return p * pow2_neg(k);
    return (p * pow2_neg(1022)) * pow2_neg(k - 1022);   /* subnormal result */
}

/* ---- sin and cos ---------------------------------------------------------- */

/* pi/2 split so that k * PIO2_HI is exact for |k| < 2^20 (fdlibm's split). */
#define PIO2_HI  1.57079632673412561417e+00
#define PIO2_LO  6.07710050650619224932e-11
#define TWO_OPI  6.36619772367581382433e-01

/* sin and cos of |r| <= pi/4 (plus rounding) by their Taylor series to r^17
 * and r^18, Horner: truncation below 1e-19. */
static void sincos_reduced(double r, double *s, double *c)
{
    const double z = r * r;
    double ps = 1.0 / 355687428096000.0;                 /* 1/17! */
    ps = ps * -z + 1.0 / 1307674368000.0;                /* 1/15! */
    ps = ps * -z + 1.0 / 6227020800.0;
    ps = ps * -z + 1.0 / 39916800.0;
    ps = ps * -z + 1.0 / 362880.0;
    ps = ps * -z + 1.0 / 5040.0;
    ps = ps * -z + 1.0 / 120.0;
    ps = ps * -z + 1.0 / 6.0;
    ps = ps * -z + 1.0;
    double pc = 1.0 / 6402373705728000.0;                /* 1/18! */
    pc = pc * -z + 1.0 / 20922789888000.0;               /* 1/16! */
    pc = pc * -z + 1.0 / 87178291200.0;
    pc = pc * -z + 1.0 / 479001600.0;
    pc = pc * -z + 1.0 / 3628800.0;
    pc = pc * -z + 1.0 / 40320.0;
    pc = pc * -z + 1.0 / 720.0;
    pc = pc * -z + 1.0 / 24.0;
    pc = pc * -z + 0.5;
    pc = pc * -z + 1.0;
    *s = r * ps;
    *c = pc;
}

void lrv_sincos_det(double x, double *s, double *c)
{
    double r, sr, cr, kd;
    long k;
    if (!(x > -LRV_MATH_ANGLE_MAX && x < LRV_MATH_ANGLE_MAX)) {
        *s = 0.0 * x;                                   /* NaN stays NaN; huge gives 0 */
        *c = 1.0;
        if (x != x) *c = x;
        return;
    }
    kd = x * TWO_OPI;
    k = (long)(kd < 0.0 ? kd - 0.5 : kd + 0.5);        /* nearest: |kd| < 2^20, exact cast */
    r = (x - (double)k * PIO2_HI) - (double)k * PIO2_LO;
    sincos_reduced(r, &sr, &cr);
    switch ((unsigned long)k & 3u) {
    case 0: *s = sr;  *c = cr;  break;
    case 1: *s = cr;  *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}

/* ---- atan2 ---------------------------------------------------------------- */

#define PI_D      3.14159265358979311600e+00
#define PI_6      5.23598775598298815658e-01
#define TAN_PI_12 2.67949192431122695e-01
#define INV_SQRT3 5.77350269189625731059e-01

/* atan(t) for 0 <= t <= 1: one step of atan(t) = pi/6 + atan((t - 1/sqrt3) /
 * (1 + t/sqrt3)) above tan(pi/12), then the Taylor series to t^31 of
 * |u| <= 0.268: truncation below 1e-18. */
static double atan_unit(double t)
{
    double base = 0.0, u = t;
    if (t > TAN_PI_12) {
        u = (t - INV_SQRT3) / (1.0 + t * INV_SQRT3);
        base = PI_6;
    }
    const double z = u * u;
    double p = 1.0 / 31.0;
    for (int n = 29; n >= 1; n -= 2)
        p = p * -z + 1.0 / (double)n;
    return base + u * p;
}

double lrv_atan2_det(double y, double x)
{
    const double ay = y < 0.0 ? -y : y, ax = x < 0.0 ? -x : x;
    double a;
    if (y != y || x != x)
        return y + x;                                   /* NaN */
    if (ay == 0.0 && ax == 0.0)
        a = 0.0;
    else if (ax >= ay)
        a = atan_unit(ay / ax);
    else
        a = 0.5 * PI_D - atan_unit(ax / ay);
    if (x < 0.0)
        a = PI_D - a;
    return y < 0.0 ? -a : a;
}
