/* lrv_fixed.h - fixed-point formats and the helpers every kernel uses.
 *
 * Formats.  A value's C type gives its storage; its name gives its format,
 * Qm.n with n fractional bits: disp_q11_4 is an int16_t holding disparity * 16,
 * w_q1_14 an int16_t holding a weight * 16384.  The typedefs below name the
 * common pure-fraction formats.
 *
 * Rounding.  Every helper that drops bits rounds to nearest with ties away
 * from zero (2.5 -> 3, -2.5 -> -3), so rounding commutes with negation and a
 * symmetric signal stays symmetric.  This is the only rounding rule in lrv.
 *
 * Saturation.  Every helper that narrows clamps to the target type's range
 * (so -1.0 * -1.0 in Q15 gives 0x7fff).  Overflow of additions is detected in
 * unsigned arithmetic, never by relying on signed wrap-around (undefined in C).
 * Right shifts are only ever applied to non-negative values, so the result
 * does not depend on the compiler's choice for negative shifts: results are
 * bit-identical on every target.
 *
 * All helpers are static inline, pure and branch-light; none touches memory
 * other than its arguments.
 */
#ifndef LRV_FIXED_H
#define LRV_FIXED_H

#include <math.h>
#include <stdint.h>

typedef int8_t  lrv_q0_7_t;    /* Q0.7,  [-1, 1 - 2^-7]  */
typedef int16_t lrv_q0_15_t;   /* Q0.15, [-1, 1 - 2^-15] */
typedef int32_t lrv_q0_31_t;   /* Q0.31, [-1, 1 - 2^-31] */

/* ---- saturating narrowing ------------------------------------------------ */

static inline int32_t lrv_sat_s64_to_s32(int64_t x)
{
    return x > INT32_MAX ? INT32_MAX : x < INT32_MIN ? INT32_MIN : (int32_t)x;
}

static inline int16_t lrv_sat_s32_to_s16(int32_t x)
{
    return x > INT16_MAX ? INT16_MAX : x < INT16_MIN ? INT16_MIN : (int16_t)x;
}

static inline int8_t lrv_sat_s32_to_s8(int32_t x)
{
    return x > INT8_MAX ? INT8_MAX : x < INT8_MIN ? INT8_MIN : (int8_t)x;
}

static inline uint8_t lrv_sat_s32_to_u8(int32_t x)
{
    return x > UINT8_MAX ? UINT8_MAX : x < 0 ? 0u : (uint8_t)x;
}

static inline uint16_t lrv_sat_s32_to_u16(int32_t x)
{
    return x > UINT16_MAX ? UINT16_MAX : x < 0 ? 0u : (uint16_t)x;
}

/* ---- saturating add, subtract, negate, abs ------------------------------- */

/* a + b clamped to [INT32_MIN, INT32_MAX].  The sum is formed in uint32_t
 * (defined wrap-around); it overflowed iff both operands have the same sign
 * and the sum's sign differs, and then the result is the bound on the
 * operands' side. */
static inline int32_t lrv_sat_add_s32(int32_t a, int32_t b)
{
    uint32_t ua = (uint32_t)a, ub = (uint32_t)b, r = ua + ub;
    if (((ua ^ r) & (ub ^ r)) >> 31)
        return (ua >> 31) ? INT32_MIN : INT32_MAX;
    return (int32_t)r;
}

/* a - b clamped; overflow iff operands differ in sign and the result's sign
 * differs from a's. */
static inline int32_t lrv_sat_sub_s32(int32_t a, int32_t b)
{
    uint32_t ua = (uint32_t)a, ub = (uint32_t)b, r = ua - ub;
    if (((ua ^ ub) & (ua ^ r)) >> 31)
        return (ua >> 31) ? INT32_MIN : INT32_MAX;
    return (int32_t)r;
}

static inline int16_t lrv_sat_add_s16(int16_t a, int16_t b)
{
    return lrv_sat_s32_to_s16((int32_t)a + (int32_t)b);
}

static inline int16_t lrv_sat_sub_s16(int16_t a, int16_t b)
{
    return lrv_sat_s32_to_s16((int32_t)a - (int32_t)b);
}

static inline int8_t lrv_sat_add_s8(int8_t a, int8_t b)
{
    return lrv_sat_s32_to_s8((int32_t)a + (int32_t)b);
}

static inline int8_t lrv_sat_sub_s8(int8_t a, int8_t b)
{
    return lrv_sat_s32_to_s8((int32_t)a - (int32_t)b);
}

static inline uint8_t lrv_sat_add_u8(uint8_t a, uint8_t b)
{
    return lrv_sat_s32_to_u8((int32_t)a + (int32_t)b);
}

static inline uint8_t lrv_sat_sub_u8(uint8_t a, uint8_t b)
{
    return lrv_sat_s32_to_u8((int32_t)a - (int32_t)b);
}

/* -x; -INT32_MIN saturates to INT32_MAX. */
static inline int32_t lrv_sat_neg_s32(int32_t x)
{
    return x == INT32_MIN ? INT32_MAX : -x;
}

/* |x|; |INT32_MIN| saturates to INT32_MAX. */
static inline int32_t lrv_sat_abs_s32(int32_t x)
{
    return x == INT32_MIN ? INT32_MAX : x < 0 ? -x : x;
}

/* ---- shifts with rounding ------------------------------------------------ */

/* x / 2^n rounded to nearest, ties away from zero, for n >= 0; for n < 0 the
 * saturating left shift x * 2^-n.  Right shifts of 64 or more give 0, except
 * INT64_MIN >> 64, which is -0.5 and rounds away from zero to -1 (as
 * INT32_MIN >> 32 does below); left shifts of 63 or more saturate any non-zero
 * x.  The magnitude is shifted in uint64_t, so INT64_MIN is exact. */
static inline int64_t lrv_rshift_round_s64(int64_t x, int n)
{
    uint64_t mag = x < 0 ? (uint64_t)0 - (uint64_t)x : (uint64_t)x;
    if (n == 0)
        return x;
    if (n > 0) {
        if (n >= 64)
            return (n == 64 && x == INT64_MIN) ? -1 : 0;
        /* mag <= 2^63 and the addend <= 2^62: no wrap-around. */
        mag = (mag + ((uint64_t)1 << (n - 1))) >> n;
        return x < 0 ? -(int64_t)mag : (int64_t)mag;
    }
    if (n <= -63) {
        if (x == 0) return 0;
        return x < 0 ? INT64_MIN : INT64_MAX;
    }
    {
        int s = -n;
        uint64_t lim = x < 0 ? (uint64_t)1 << 63 : ((uint64_t)1 << 63) - 1u;
        if (mag > (lim >> s))
            return x < 0 ? INT64_MIN : INT64_MAX;
        mag <<= s;
        return x < 0 ? (int64_t)((uint64_t)0 - mag) : (int64_t)mag;
    }
}

/* The same rule for int32_t: x / 2^n rounded ties away from zero for n >= 0,
 * saturating x * 2^-n for n < 0.  INT32_MIN >> 31 is -1, and INT32_MIN >> 32
 * rounds -0.5 away from zero to -1 as well; any larger shift gives 0. */
static inline int32_t lrv_rshift_round_s32(int32_t x, int n)
{
    if (n < -32) n = -32;   /* any non-zero value saturates already */
    return lrv_sat_s64_to_s32(lrv_rshift_round_s64((int64_t)x, n));
}

/* Branch-free twins of the two above for the inner loops, with a bounded
 * domain (the caller's accumulator bound guarantees it; state it there):
 *   lrv_rshift_round_s32_bounded(v, n), 1 <= n <= 30, v <= INT32_MAX - 2^(n-1):
 *     offset binary u = v + 2^31 (never negative) in uint32_t, then
 *     floor((v + 2^(n-1) - [v < 0]) / 2^n) = ((u + 2^(n-1) - 1 + [v >= 0]) >> n)
 *     - 2^(31-n): half up, with exact negative ties moved one step down,
 *     i.e. away from zero.  The same value as lrv_rshift_round_s32(v, n).
 *   lrv_rshift_round_s64_bounded(v, n), 1 <= n <= 61, |v| < 2^62: the same in
 *     uint64_t; the same value as lrv_rshift_round_s64(v, n).
 * No intermediate wraps inside those domains; the final unsigned to signed
 * conversion of an in-range value is the modulo one of every lrv target. */
static inline int32_t lrv_rshift_round_s32_bounded(int32_t v, int n)
{
    uint32_t u = (uint32_t)v + 0x80000000u + (((uint32_t)1 << (n - 1)) - 1u) + (uint32_t)(v >= 0);
    return (int32_t)((u >> n) - ((uint32_t)1 << (31 - n)));
}

static inline int64_t lrv_rshift_round_s64_bounded(int64_t v, int n)
{
    uint64_t u = (uint64_t)v + ((uint64_t)1 << 63);
    u = u + ((uint64_t)1 << (n - 1)) - (uint64_t)(v < 0);
    return (int64_t)((u >> n) - ((uint64_t)1 << (63 - n)));
}

/* num / den rounded to nearest, ties away from zero (half up: both are
 * non-negative), for den > 0 and num <= UINT64_MAX - den / 2. */
static inline uint64_t lrv_udiv_round_u64(uint64_t num, uint64_t den)
{
    return (num + den / 2u) / den;
}

/* ---- Q multiply ---------------------------------------------------------- */

/* (a * b) / 2^frac with the product exact in 64 bits, rounded ties away from
 * zero, saturated to int32_t.  For a Qm.n times Qp.q product, frac = n + q - r
 * gives the result in r fractional bits.  frac must be in [0, 63]. */
static inline int32_t lrv_qmul_s32(int32_t a, int32_t b, int frac)
{
    return lrv_sat_s64_to_s32(lrv_rshift_round_s64((int64_t)a * (int64_t)b, frac));
}

/* Q15 x Q15 -> Q15, rounded and saturated: -1.0 * -1.0 = 0x7fff. */
static inline lrv_q0_15_t lrv_qmul_q0_15(lrv_q0_15_t a, lrv_q0_15_t b)
{
    return lrv_sat_s32_to_s16(lrv_rshift_round_s32((int32_t)a * (int32_t)b, 15));
}

/* Q7 x Q7 -> Q7, rounded and saturated. */
static inline lrv_q0_7_t lrv_qmul_q0_7(lrv_q0_7_t a, lrv_q0_7_t b)
{
    return lrv_sat_s32_to_s8(lrv_rshift_round_s32((int32_t)a * (int32_t)b, 7));
}

/* Q31 x Q31 -> Q31, rounded and saturated. */
static inline lrv_q0_31_t lrv_qmul_q0_31(lrv_q0_31_t a, lrv_q0_31_t b)
{
    return lrv_qmul_s32(a, b, 31);
}

/* ---- conversions for references, tests and weight generators --------------
 * Float is allowed here because these run on the host or at init, never in a
 * per-pixel loop. */

/* round(x) to nearest, ties away from zero, saturated to int32_t; NaN
 * gives 0.  Comparisons and + - only (no libm, no cast of an out-of-range
 * double, which C leaves undefined): for |x| < 2^31 the truncating cast is
 * exact in its fraction, which then decides the rounding. */
static inline int32_t lrv_round_f64_s32(double x)
{
    int32_t r;
    double frac;
    if (x != x)
        return 0;
    if (x >= 2147483647.0)
        return INT32_MAX;
    if (x <= -2147483648.0)
        return INT32_MIN;
    r = (int32_t)x;                 /* truncation toward zero, in range */
    frac = x - (double)r;           /* exact */
    if (frac >= 0.5)
        r = r == INT32_MAX ? r : r + 1;
    else if (frac <= -0.5)
        r = r == INT32_MIN ? r : r - 1;
    return r;
}

/* round(x * 2^frac) with ties away from zero (C's round()), saturated to
 * int32_t; NaN gives 0.  Needs -lm. */
static inline int32_t lrv_q_from_double(double x, int frac)
{
    double v;
    if (x != x)
        return 0;
    v = round(ldexp(x, frac));
    if (v >= 2147483647.0) return INT32_MAX;
    if (v <= -2147483648.0) return INT32_MIN;
    return (int32_t)v;
}

static inline double lrv_q_to_double(int32_t q, int frac)
{
    return ldexp((double)q, -frac);
}

/* ---- k_convfeat_s16, k_logreg_s16: clamping to a bound -------------------
 * x clamped to [lo, hi] (lo <= hi), for bounds that are not a C type's
 * range: hardtanh's +-1.0 in Q1.14, the +-128.0 bound of a Q8.23 weight. */
static inline int32_t lrv_clamp_s32(int32_t x, int32_t lo, int32_t hi)
{
    return x > hi ? hi : x < lo ? lo : x;
}

static inline int64_t lrv_clamp_s64(int64_t x, int64_t lo, int64_t hi)
{
    return x > hi ? hi : x < lo ? lo : x;
}

/* ---- k_gauss_sep_u8 (and the image kernels beside it: k_gauss_window3_u8,
 * k_contrast_norm_u8, k_warp_affine_u8, k_yuv_u8, k_gray_u8) --------------
 * Unsigned twins for the inner loops of sums that cannot be negative (u8
 * samples times unsigned weights): ties away from zero is then half up, and
 * these are the plain add-and-shift, without the sign handling the signed
 * bounded twins pay for. */

/* x / 2^n rounded to nearest, ties away from zero (half up), for
 * 1 <= n <= 31 and x <= UINT32_MAX - 2^(n-1) (no wrap).  The same value as
 * lrv_rshift_round_s32((int32_t)x, n) wherever x <= INT32_MAX. */
static inline uint32_t lrv_rshift_round_u32_bounded(uint32_t x, int n)
{
    return (x + ((uint32_t)1 << (n - 1))) >> n;
}

/* num / den rounded to nearest, ties away from zero (half up), for den > 0
 * and num <= UINT32_MAX - den / 2; the same value as lrv_udiv_round_u64 on
 * those arguments, with a 32-bit division. */
static inline uint32_t lrv_udiv_round_u32(uint32_t num, uint32_t den)
{
    return (num + den / 2u) / den;
}

#endif
