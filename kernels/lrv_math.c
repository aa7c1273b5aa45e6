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
