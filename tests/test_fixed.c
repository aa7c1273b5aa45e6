/* test_fixed.c - every helper in kernels/lrv_fixed.h.
 *
 * Three kinds of test per helper:
 *   golden   hand-computed tables, input -> expected, at and around every
 *            bound, every rounding tie and every degenerate shift count;
 *   random   a seeded xorshift64 sweep (edge-biased operands) compared with
 *            an independent reference written here: integer floor division
 *            for the 64-bit paths, exact double arithmetic for the narrow
 *            ones, exhaustive loops for the 8-bit operands;
 *   bit-identity  a fixed sweep through all helpers folded into a CRC-32
 *            and compared with a constant computed on x86-64, so the same
 *            binary built for aarch64 and i686 proves the helpers give the
 *            same bits on every target (SPEC section 5).
 * No __int128 anywhere: this must build and agree on i686.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#include "k_crc32_u8.h"
#include "lrv_fixed.h"

#define ROWS(t) (sizeof(t) / sizeof((t)[0]))

/* Compares two integers of any width as int64_t and names the table row. */
#define EXPECT_ROW(got, want, row) do { \
    int64_t g_ = (int64_t)(got), w_ = (int64_t)(want); \
    if (g_ != w_) \
        fail_msg("row %u: %s = %" PRId64 ", want %" PRId64, \
                 (unsigned)(row), #got, g_, w_); \
} while (0)

/* ---- portable helpers ----------------------------------------------------- */

/* Two's-complement reinterpretation without implementation-defined casts. */
static int32_t s32_of(uint32_t u)
{
    return u <= (uint32_t)INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;
}

static int64_t s64_of(uint64_t u)
{
    return u <= (uint64_t)INT64_MAX ? (int64_t)u : -(int64_t)(~u) - 1;
}

static uint64_t bits_of_double(double d)
{
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

/* xorshift64 (Marsaglia 2003, shifts 13, 7, 17); the state must be non-zero. */
static uint64_t rng_next(uint64_t *s)
{
    uint64_t x = *s;
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    *s = x;
    return x;
}

/* Uniform in [lo, hi] for a small span (the modulo bias is irrelevant here). */
static int rng_int(uint64_t *s, int lo, int hi)
{
    return lo + (int)(rng_next(s) % (uint64_t)(hi - lo + 1));
}

/* Edge-biased int32: small values, values around the 8- and 16-bit bounds,
 * around INT32_MAX and INT32_MIN, powers of two +-1, and uniform bits. */
static int32_t rand_s32(uint64_t *s)
{
    uint64_t r = rng_next(s);
    int32_t k = (int32_t)((r >> 32) & 0x3ffu) - 512;   /* [-512, 511] */
    int sh = (int)((r >> 42) & 31u);
    int neg = (int)((r >> 47) & 1u);
    int32_t v;
    switch ((unsigned)(r >> 60)) {                     /* 16 categories */
    case 0:  return k;
    case 1:  return (neg ? -32768 : 32768) + k / 4;
    case 2:  return (neg ? -65536 : 65536) + k / 4;
    case 3:  return INT32_MAX - (k < 0 ? -k : k);
    case 4:  return INT32_MIN + (k < 0 ? -k : k);
    case 5:
        v = sh == 31 ? INT32_MAX : (int32_t)((uint32_t)1 << sh) + (k % 2);
        return neg ? -v : v;
    default: return s32_of((uint32_t)r);
    }
}

static int16_t rand_s16(uint64_t *s)
{
    uint64_t r = rng_next(s);
    int32_t k = (int32_t)((r >> 32) & 0xffu);          /* [0, 255] */
    switch ((unsigned)(r >> 61)) {                     /* 8 categories */
    case 0:  return (int16_t)(k - 128);
    case 1:  return (int16_t)(INT16_MAX - k);
    case 2:  return (int16_t)(INT16_MIN + k);
    case 3:  return (int16_t)(((r >> 48) & 1u) ? 16384 - 128 + k : -16384 - 128 + k);
    default: return (int16_t)((int32_t)(r & 0xffffu) - 32768);
    }
}

static int64_t rand_s64(uint64_t *s)
{
    uint64_t r = rng_next(s);
    int64_t k = (int64_t)((r >> 32) & 0x3ffu) - 512;
    int sh = (int)((r >> 42) & 63u);
    int neg = (int)((r >> 48) & 1u);
    int64_t v;
    switch ((unsigned)(r >> 61)) {
    case 0:  return k;
    case 1:  return INT64_MAX - (k < 0 ? -k : k);
    case 2:  return INT64_MIN + (k < 0 ? -k : k);
    case 3:
        v = sh == 63 ? INT64_MAX : (int64_t)((uint64_t)1 << sh) + (k % 2);
        return neg ? -v : v;
    case 4:                            /* a Q product; calls sequenced */
        v = rand_s32(s);
        return v * rand_s32(s);
    default: return s64_of(rng_next(s));
    }
}

/* ---- independent references ---------------------------------------------- */

static int64_t ref_clamp(int64_t x, int64_t lo, int64_t hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* round(x / 2^n) ties away from zero for n > 0, saturating x * 2^-n for
 * n < 0, by floor division and explicit limits, not by add-and-shift. */
static int64_t ref_rshift_s64(int64_t x, int n)
{
    if (n == 0)
        return x;
    if (n > 0) {
        int64_t d, q, r;
        if (n > 64)
            return 0;                       /* |x / 2^n| < 0.5 */
        if (n == 64)
            return x == INT64_MIN ? -1 : 0; /* only INT64_MIN reaches -0.5 */
        if (n == 63) {                      /* x / 2^63 in [-1, 1) */
            if (x == INT64_MIN) return -1;
            if (x >= ((int64_t)1 << 62)) return 1;
            if (x <= -((int64_t)1 << 62)) return -1;
            return 0;
        }
        d = (int64_t)1 << n;
        q = x / d;                          /* truncates toward zero */
        r = x % d;
        if (r < 0) {                        /* -> floor(x / d), r in [0, d) */
            q -= 1;
            r += d;
        }
        /* x / d = q + r / d; round up past half, and at exactly half only
         * for positive x (floor already moved negative x away from zero). */
        if (r > d - r || (r == d - r && x > 0))
            q += 1;
        return q;
    }
    if (n <= -64)
        return x == 0 ? 0 : x < 0 ? INT64_MIN : INT64_MAX;
    if (n == -63)
        return x == 0 ? 0 : x == -1 ? INT64_MIN : x < 0 ? INT64_MIN : INT64_MAX;
    {
        int64_t d = (int64_t)1 << -n;
        if (x > INT64_MAX / d) return INT64_MAX;
        if (x < INT64_MIN / d) return INT64_MIN;
        return x * d;
    }
}

/* The int32 rule in exact double arithmetic (|x| < 2^31 and |n| <= 100, so
 * ldexp is exact and round() rounds ties away from zero). */
static int64_t ref_rshift_s32(int32_t x, int n)
{
    double v = round(ldexp((double)x, -n));
    if (v > 2147483647.0) return INT32_MAX;
    if (v < -2147483648.0) return INT32_MIN;
    return (int64_t)v;
}

/* Q15/Q7 product in exact double arithmetic (|a*b| <= 2^30). */
static int64_t ref_qmul_small(int32_t a, int32_t b, int frac, int64_t lo, int64_t hi)
{
    double v = round(ldexp((double)a * (double)b, -frac));
    if (v > (double)hi) return hi;
    if (v < (double)lo) return lo;
    return (int64_t)v;
}

static int64_t ref_qmul_s32(int32_t a, int32_t b, int frac)
{
    return ref_clamp(ref_rshift_s64((int64_t)a * (int64_t)b, frac), INT32_MIN, INT32_MAX);
}

/* ---- golden tables -------------------------------------------------------- */

typedef struct { int64_t x, want; } row1_t;
typedef struct { int64_t a, b, want; } row2_t;
typedef struct { int64_t x; int n; int64_t want; } rowsh_t;
typedef struct { int32_t a, b; int frac; int32_t want; } rowqm_t;

static void test_fixed_narrow_s64_to_s32(void **state)
{
    static const row1_t t[] = {
        { INT64_MIN, INT32_MIN },
        { -((int64_t)1 << 32), INT32_MIN },
        { (int64_t)INT32_MIN - 1, INT32_MIN },
        { INT32_MIN, INT32_MIN },
        { (int64_t)INT32_MIN + 1, (int64_t)INT32_MIN + 1 },
        { -1, -1 }, { 0, 0 }, { 1, 1 },
        { INT32_MAX - 1, INT32_MAX - 1 },
        { INT32_MAX, INT32_MAX },
        { (int64_t)INT32_MAX + 1, INT32_MAX },
        { 0xffffffffLL, INT32_MAX },          /* a truncating cast gives -1 */
        { (int64_t)1 << 32, INT32_MAX },      /* a truncating cast gives 0 */
        { INT64_MAX, INT32_MAX },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_sat_s64_to_s32(t[i].x), t[i].want, i);
}

static void test_fixed_narrow_s32_to_s16(void **state)
{
    static const row1_t t[] = {
        { INT32_MIN, INT16_MIN }, { -65536, INT16_MIN }, { -32769, INT16_MIN },
        { -32768, -32768 }, { -32767, -32767 }, { -1, -1 }, { 0, 0 }, { 1, 1 },
        { 32766, 32766 }, { 32767, 32767 }, { 32768, INT16_MAX },
        { 65535, INT16_MAX },                 /* a truncating cast gives -1 */
        { 65536, INT16_MAX }, { 0x18000, INT16_MAX }, { INT32_MAX, INT16_MAX },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_sat_s32_to_s16((int32_t)t[i].x), t[i].want, i);
}

static void test_fixed_narrow_s32_to_s8(void **state)
{
    static const row1_t t[] = {
        { INT32_MIN, -128 }, { -256, -128 }, { -129, -128 }, { -128, -128 },
        { -127, -127 }, { -1, -1 }, { 0, 0 }, { 1, 1 }, { 126, 126 },
        { 127, 127 }, { 128, 127 }, { 255, 127 }, { 256, 127 }, { INT32_MAX, 127 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_sat_s32_to_s8((int32_t)t[i].x), t[i].want, i);
}

static void test_fixed_narrow_s32_to_u8(void **state)
{
    static const row1_t t[] = {
        { INT32_MIN, 0 }, { -256, 0 }, { -1, 0 }, { 0, 0 }, { 1, 1 },
        { 254, 254 }, { 255, 255 }, { 256, 255 }, { 511, 255 }, { INT32_MAX, 255 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_sat_s32_to_u8((int32_t)t[i].x), t[i].want, i);
}

static void test_fixed_narrow_s32_to_u16(void **state)
{
    static const row1_t t[] = {
        { INT32_MIN, 0 }, { -65536, 0 }, { -1, 0 }, { 0, 0 }, { 1, 1 },
        { 65534, 65534 }, { 65535, 65535 }, { 65536, 65535 }, { 0x1ffff, 65535 },
        { INT32_MAX, 65535 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_sat_s32_to_u16((int32_t)t[i].x), t[i].want, i);
}

static void test_fixed_add_sub_s32_golden(void **state)
{
    static const row2_t add[] = {
        { INT32_MAX, 0, INT32_MAX },
        { INT32_MAX, 1, INT32_MAX },
        { INT32_MAX - 1, 1, INT32_MAX },          /* exact fit */
        { INT32_MAX, INT32_MAX, INT32_MAX },
        { 0x40000000, 0x40000000, INT32_MAX },    /* 2^31 */
        { 0x40000000, 0x3fffffff, INT32_MAX },    /* exact fit */
        { INT32_MIN, 0, INT32_MIN },
        { INT32_MIN, -1, INT32_MIN },
        { (int64_t)INT32_MIN + 1, -1, INT32_MIN },/* exact fit */
        { INT32_MIN, INT32_MIN, INT32_MIN },
        { -0x40000000, -0x40000000, INT32_MIN },  /* exact fit */
        { -0x40000000, -0x40000001, INT32_MIN },
        { INT32_MIN, INT32_MAX, -1 },
        { INT32_MAX, INT32_MIN, -1 },
        { INT32_MIN, 1, (int64_t)INT32_MIN + 1 },
        { 1, -1, 0 }, { -5, 3, -2 }, { 0, 0, 0 },
    };
    static const row2_t sub[] = {
        { INT32_MIN, 1, INT32_MIN },
        { (int64_t)INT32_MIN + 1, 1, INT32_MIN },  /* exact fit */
        { INT32_MAX, -1, INT32_MAX },
        { 0, INT32_MIN, INT32_MAX },               /* 2^31 */
        { -1, INT32_MIN, INT32_MAX },              /* exact fit */
        { -2, INT32_MIN, INT32_MAX - 1 },
        { 1, INT32_MIN, INT32_MAX },
        { INT32_MIN, INT32_MIN, 0 },
        { INT32_MAX, INT32_MAX, 0 },
        { INT32_MIN, INT32_MAX, INT32_MIN },
        { INT32_MAX, INT32_MIN, INT32_MAX },
        { 0, INT32_MAX, (int64_t)INT32_MIN + 1 },
        { -1, INT32_MAX, INT32_MIN },              /* exact fit */
        { -2, INT32_MAX, INT32_MIN },
        { 5, 7, -2 }, { 0, 0, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(add); i++)
        EXPECT_ROW(lrv_sat_add_s32((int32_t)add[i].a, (int32_t)add[i].b), add[i].want, i);
    for (i = 0; i < ROWS(sub); i++)
        EXPECT_ROW(lrv_sat_sub_s32((int32_t)sub[i].a, (int32_t)sub[i].b), sub[i].want, i);
}

static void test_fixed_add_sub_s16_golden(void **state)
{
    static const row2_t add[] = {
        { 32767, 1, 32767 }, { 32766, 1, 32767 }, { 32767, 32767, 32767 },
        { 16384, 16384, 32767 }, { 16384, 16383, 32767 },
        { -32768, -1, -32768 }, { -32767, -1, -32768 }, { -32768, -32768, -32768 },
        { -16384, -16384, -32768 }, { -16384, -16385, -32768 },
        { -32768, 32767, -1 }, { 100, -200, -100 }, { 0, 0, 0 },
    };
    static const row2_t sub[] = {
        { -32768, 1, -32768 }, { -32767, 1, -32768 }, { 32767, -1, 32767 },
        { 0, -32768, 32767 }, { -1, -32768, 32767 }, { -2, -32768, 32766 },
        { -32768, -32768, 0 }, { 32767, -32768, 32767 }, { -32768, 32767, -32768 },
        { 0, 32767, -32767 }, { -1, 32767, -32768 }, { -2, 32767, -32768 },
        { 5, 7, -2 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(add); i++)
        EXPECT_ROW(lrv_sat_add_s16((int16_t)add[i].a, (int16_t)add[i].b), add[i].want, i);
    for (i = 0; i < ROWS(sub); i++)
        EXPECT_ROW(lrv_sat_sub_s16((int16_t)sub[i].a, (int16_t)sub[i].b), sub[i].want, i);
}

static void test_fixed_add_sub_s8_golden(void **state)
{
    static const row2_t add[] = {
        { 127, 1, 127 }, { 126, 1, 127 }, { 127, 127, 127 }, { 64, 64, 127 },
        { 64, 63, 127 }, { -128, -1, -128 }, { -127, -1, -128 },
        { -128, -128, -128 }, { -64, -64, -128 }, { -64, -65, -128 },
        { -128, 127, -1 }, { 3, -5, -2 }, { 0, 0, 0 },
    };
    static const row2_t sub[] = {
        { -128, 1, -128 }, { -127, 1, -128 }, { 127, -1, 127 }, { 0, -128, 127 },
        { -1, -128, 127 }, { -2, -128, 126 }, { -128, -128, 0 }, { 127, -128, 127 },
        { -128, 127, -128 }, { 0, 127, -127 }, { -1, 127, -128 }, { -2, 127, -128 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(add); i++)
        EXPECT_ROW(lrv_sat_add_s8((int8_t)add[i].a, (int8_t)add[i].b), add[i].want, i);
    for (i = 0; i < ROWS(sub); i++)
        EXPECT_ROW(lrv_sat_sub_s8((int8_t)sub[i].a, (int8_t)sub[i].b), sub[i].want, i);
}

static void test_fixed_add_sub_u8_golden(void **state)
{
    static const row2_t add[] = {
        { 255, 1, 255 }, { 254, 1, 255 }, { 255, 255, 255 }, { 128, 128, 255 },
        { 128, 127, 255 }, { 127, 127, 254 }, { 0, 255, 255 }, { 200, 100, 255 },
        { 100, 50, 150 }, { 0, 0, 0 },
    };
    static const row2_t sub[] = {
        { 0, 1, 0 }, { 1, 1, 0 }, { 1, 2, 0 }, { 0, 255, 0 }, { 255, 255, 0 },
        { 255, 0, 255 }, { 255, 1, 254 }, { 100, 200, 0 }, { 200, 100, 100 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(add); i++)
        EXPECT_ROW(lrv_sat_add_u8((uint8_t)add[i].a, (uint8_t)add[i].b), add[i].want, i);
    for (i = 0; i < ROWS(sub); i++)
        EXPECT_ROW(lrv_sat_sub_u8((uint8_t)sub[i].a, (uint8_t)sub[i].b), sub[i].want, i);
}

static void test_fixed_neg_abs_golden(void **state)
{
    static const row2_t t[] = {                /* x, -x, |x| */
        { INT32_MIN, INT32_MAX, INT32_MAX },
        { (int64_t)INT32_MIN + 1, INT32_MAX, INT32_MAX },
        { INT32_MAX, (int64_t)INT32_MIN + 1, INT32_MAX },
        { -1, 1, 1 }, { 0, 0, 0 }, { 1, -1, 1 }, { -12345, 12345, 12345 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++) {
        EXPECT_ROW(lrv_sat_neg_s32((int32_t)t[i].a), t[i].b, i);
        EXPECT_ROW(lrv_sat_abs_s32((int32_t)t[i].a), t[i].want, i);
    }
}

static void test_fixed_rshift_s32_golden(void **state)
{
    static const rowsh_t t[] = {
        /* ties go away from zero, non-ties to nearest */
        { 5, 1, 3 }, { -5, 1, -3 }, { 3, 1, 2 }, { -3, 1, -2 },
        { 1, 1, 1 }, { -1, 1, -1 }, { 2, 1, 1 }, { -2, 1, -1 },
        { 6, 2, 2 }, { -6, 2, -2 }, { 7, 2, 2 }, { -7, 2, -2 },
        { 5, 2, 1 }, { -5, 2, -1 },
        { 0x18000, 16, 2 }, { -0x18000, 16, -2 },
        { 0x17fff, 16, 1 }, { -0x17fff, 16, -1 }, { 0x10000, 16, 1 },
        { INT32_MAX, 16, 32768 }, { INT32_MAX, 1, 0x40000000 },
        { INT32_MIN, 1, -0x40000000 }, { (int64_t)INT32_MIN + 1, 1, -0x40000000 },
        /* n = 0 is the identity */
        { INT32_MIN, 0, INT32_MIN }, { INT32_MAX, 0, INT32_MAX }, { -7, 0, -7 },
        /* shifts at the width */
        { INT32_MAX, 30, 2 }, { INT32_MIN, 30, -2 },
        { 0x7fffffff, 31, 1 }, { INT32_MIN, 31, -1 },
        { 0x40000000, 31, 1 }, { -0x40000000, 31, -1 },      /* exactly 0.5 */
        { 0x3fffffff, 31, 0 }, { -0x3fffffff, 31, 0 },
        { 0x7fffffff, 32, 0 }, { INT32_MIN, 32, -1 },        /* -0.5 -> -1 */
        { (int64_t)INT32_MIN + 1, 32, 0 },
        { INT32_MAX, 33, 0 }, { INT32_MIN, 33, 0 },
        { INT32_MIN, 63, 0 }, { -1, 63, 0 }, { INT32_MIN, 64, 0 }, { 1, 64, 0 },
        { INT32_MIN, 65, 0 }, { INT32_MIN, 1000, 0 },
        { INT32_MAX, INT_MAX, 0 }, { INT32_MIN, INT_MAX, 0 },
        { 0, 5, 0 }, { 0, 100, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_rshift_round_s32((int32_t)t[i].x, t[i].n), t[i].want, i);
}

static void test_fixed_lshift_s32_golden(void **state)
{
    static const rowsh_t t[] = {
        { 1, -1, 2 }, { -1, -1, -2 }, { 7, -4, 112 }, { -7, -4, -112 },
        { 0x3fffffff, -1, 0x7ffffffe }, { 0x40000000, -1, INT32_MAX },
        { -0x40000000, -1, INT32_MIN },                  /* exact fit */
        { -0x40000001, -1, INT32_MIN },
        { INT32_MAX, -1, INT32_MAX }, { INT32_MIN, -1, INT32_MIN },
        { 0xffff, -15, 0x7fff8000 }, { 0x10000, -15, INT32_MAX },
        { -0x10000, -15, INT32_MIN },                    /* exact fit */
        { -0x10001, -15, INT32_MIN },
        { 3, -29, 0x60000000 }, { -3, -29, -0x60000000 },
        { 4, -29, INT32_MAX }, { -4, -29, INT32_MIN },   /* -4 fits exactly */
        { 1, -30, 0x40000000 }, { -1, -30, -0x40000000 },
        { 1, -31, INT32_MAX }, { -1, -31, INT32_MIN },   /* -1 fits exactly */
        { -2, -31, INT32_MIN },
        { 1, -32, INT32_MAX }, { -1, -32, INT32_MIN }, { 0, -32, 0 },
        { 1, -33, INT32_MAX }, { -1, -33, INT32_MIN },
        { 1, -40, INT32_MAX }, { -1, -40, INT32_MIN }, { 0, -40, 0 },
        { 1, -63, INT32_MAX }, { -1, -63, INT32_MIN },
        { 1, -64, INT32_MAX }, { -1, -64, INT32_MIN }, { 0, -64, 0 },
        { 5, -1000, INT32_MAX }, { -5, -1000, INT32_MIN }, { 0, -1000, 0 },
        { 1, INT_MIN, INT32_MAX }, { -1, INT_MIN, INT32_MIN }, { 0, INT_MIN, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_rshift_round_s32((int32_t)t[i].x, t[i].n), t[i].want, i);
}

static void test_fixed_rshift_s64_golden(void **state)
{
    static const rowsh_t t[] = {
        { 5, 1, 3 }, { -5, 1, -3 }, { 3, 1, 2 }, { -3, 1, -2 },
        { INT64_MAX, 1, 0x4000000000000000LL },
        { INT64_MIN, 1, -0x4000000000000000LL },
        { INT64_MIN + 1, 1, -0x4000000000000000LL },
        { 0x100000000LL, 32, 1 }, { 0x180000000LL, 32, 2 },
        { -0x180000000LL, 32, -2 }, { 0x17fffffffLL, 32, 1 },
        { INT64_MAX, 62, 2 }, { INT64_MIN, 62, -2 },
        { INT64_MAX, 63, 1 }, { INT64_MIN, 63, -1 },
        { 0x4000000000000000LL, 63, 1 }, { -0x4000000000000000LL, 63, -1 },
        { 0x3fffffffffffffffLL, 63, 0 }, { -0x3fffffffffffffffLL, 63, 0 },
        { INT64_MIN, 64, -1 },                        /* -0.5 -> -1 */
        { INT64_MIN + 1, 64, 0 }, { INT64_MAX, 64, 0 }, { -1, 64, 0 },
        { INT64_MIN, 65, 0 }, { INT64_MIN, 1000, 0 }, { INT64_MAX, INT_MAX, 0 },
        { INT64_MIN, 0, INT64_MIN }, { INT64_MAX, 0, INT64_MAX },
        /* left */
        { 7, -4, 112 }, { -7, -4, -112 },
        { 0x3fffffffffffffffLL, -1, 0x7ffffffffffffffeLL },
        { 0x4000000000000000LL, -1, INT64_MAX },
        { -0x4000000000000000LL, -1, INT64_MIN },    /* exact fit */
        { -0x4000000000000001LL, -1, INT64_MIN },
        { 1, -62, 0x4000000000000000LL }, { -1, -62, -0x4000000000000000LL },
        { 2, -62, INT64_MAX }, { -2, -62, INT64_MIN },  /* -2 fits exactly */
        { -3, -62, INT64_MIN },
        { 1, -63, INT64_MAX }, { -1, -63, INT64_MIN },  /* -1 fits exactly */
        { 0, -63, 0 }, { 1, -64, INT64_MAX }, { 0, -64, 0 },
        { -1, -1000, INT64_MIN }, { 0, -1000, 0 },
        { 1, INT_MIN, INT64_MAX }, { -1, INT_MIN, INT64_MIN }, { 0, INT_MIN, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_rshift_round_s64(t[i].x, t[i].n), t[i].want, i);
}

static void test_fixed_qmul_q15_golden(void **state)
{
    static const row2_t t[] = {
        { -32768, -32768, 32767 },   /* -1 * -1 = +1 saturates */
        { -32768, -32767, 32767 },   /* exact 32767 */
        { -32768, -1, 1 }, { -32768, 1, -1 },
        { 16384, 16384, 8192 },      /* 0.5 * 0.5 = 0.25 */
        { -32768, 16384, -16384 }, { -32768, 32767, -32767 },
        { 32767, 32767, 32766 },     /* 32766.00003 */
        { 23170, 23170, 16383 },     /* 16383.33 */
        { 1, 16384, 1 }, { -1, 16384, -1 },      /* exactly 0.5 lsb */
        { 3, 16384, 2 }, { -3, 16384, -2 },      /* 1.5 lsb */
        { 1, 16383, 0 }, { -1, 16383, 0 },       /* just under 0.5 lsb */
        { 1, 1, 0 }, { 32767, 1, 1 }, { -32767, 1, -1 },
        { 0, -32768, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_qmul_q0_15((lrv_q0_15_t)t[i].a, (lrv_q0_15_t)t[i].b), t[i].want, i);
}

static void test_fixed_qmul_q7_golden(void **state)
{
    static const row2_t t[] = {
        { -128, -128, 127 }, { -128, -127, 127 }, { -128, -1, 1 }, { -128, 1, -1 },
        { 64, 64, 32 }, { -128, 64, -64 }, { -128, 127, -127 }, { 127, 127, 126 },
        { 1, 64, 1 }, { -1, 64, -1 }, { 3, 64, 2 }, { -3, 64, -2 },
        { 1, 63, 0 }, { -1, 63, 0 }, { 127, 1, 1 }, { 0, -128, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_qmul_q0_7((lrv_q0_7_t)t[i].a, (lrv_q0_7_t)t[i].b), t[i].want, i);
}

static void test_fixed_qmul_q31_golden(void **state)
{
    static const row2_t t[] = {
        { INT32_MIN, INT32_MIN, INT32_MAX },
        { INT32_MIN, INT32_MAX, -INT32_MAX },
        { INT32_MAX, INT32_MAX, 0x7ffffffe },
        { 0x40000000, 0x40000000, 0x20000000 },
        { INT32_MIN, 0x40000000, -0x40000000 },
        { 1, 0x40000000, 1 }, { -1, 0x40000000, -1 },
        { 3, 0x40000000, 2 }, { -3, 0x40000000, -2 },
        { 1, 0x3fffffff, 0 }, { -1, 0x3fffffff, 0 },
        { INT32_MIN, 1, -1 }, { INT32_MIN, -1, 1 }, { INT32_MAX, 1, 1 },
        { 0, INT32_MIN, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_qmul_q0_31((lrv_q0_31_t)t[i].a, (lrv_q0_31_t)t[i].b), t[i].want, i);
}

static void test_fixed_qmul_s32_golden(void **state)
{
    static const rowqm_t t[] = {
        { INT32_MAX, INT32_MAX, 0, INT32_MAX }, { INT32_MIN, INT32_MAX, 0, INT32_MIN },
        { -65536, 32768, 0, INT32_MIN },        /* exact fit */
        { 65536, 32768, 0, INT32_MAX },         /* 2^31 */
        { 46340, 46340, 0, 2147395600 }, { 46341, 46341, 0, INT32_MAX },
        { 3, 5, 0, 15 }, { -3, 5, 0, -15 },
        { 5, 1, 1, 3 }, { -5, 1, 1, -3 }, { INT32_MIN, INT32_MIN, 1, INT32_MAX },
        { INT32_MIN, 1, 1, -0x40000000 }, { INT32_MAX, 1, 1, 0x40000000 },
        /* Q16.16 */
        { 0x18000, 0x20000, 16, 0x30000 }, { -0x18000, 0x20000, 16, -0x30000 },
        { 0x10000, 1, 16, 1 }, { 1, 0x8000, 16, 1 }, { -1, 0x8000, 16, -1 },
        { 1, 0x7fff, 16, 0 }, { 0x7fff0000, 0x20000, 16, INT32_MAX },
        { -0x7fff0000, 0x20000, 16, INT32_MIN },
        /* Q1.30 */
        { 0x40000000, 0x40000000, 30, 0x40000000 },
        { INT32_MIN, INT32_MIN, 30, INT32_MAX }, { INT32_MIN, 0x40000000, 30, INT32_MIN },
        { INT32_MIN, -0x40000000, 30, INT32_MAX },
        { INT32_MIN, INT32_MIN, 32, 0x40000000 }, { 1, 1, 32, 0 },
        { 65536, 32768, 32, 1 }, { -65536, 32768, 32, -1 }, { 65535, 32768, 32, 0 },
        { INT32_MIN, INT32_MIN, 62, 1 }, { INT32_MIN, INT32_MAX, 62, -1 },
        { 0x40000000, 0x40000000, 62, 0 }, { INT32_MIN, 0x40000000, 62, -1 },
        { INT32_MAX, 0x40000000, 62, 0 },
        { INT32_MIN, INT32_MIN, 63, 1 }, { INT32_MIN, INT32_MAX, 63, 0 },
        { INT32_MAX, INT32_MAX, 63, 0 }, { 1, 1, 63, 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_qmul_s32(t[i].a, t[i].b, t[i].frac), t[i].want, i);
}

static void test_fixed_q_from_double_golden(void **state)
{
    static const struct { double x; int frac; int32_t want; } t[] = {
        { 0.0, 0, 0 }, { -0.0, 15, 0 },
        { 0.5, 0, 1 }, { -0.5, 0, -1 }, { 1.5, 0, 2 }, { -1.5, 0, -2 },
        { 2.5, 0, 3 }, { -2.5, 0, -3 },
        { 0.49999999999999994, 0, 0 }, { -0.49999999999999994, 0, 0 },
        { 2.4999999999999996, 0, 2 }, { -2.4999999999999996, 0, -2 },
        { 0.5, 15, 16384 }, { -1.0, 15, -32768 }, { 1.0, 15, 32768 },
        { 0.999969482421875, 15, 32767 },
        { 0x1p-16, 15, 1 }, { -0x1p-16, 15, -1 },       /* 0.5 lsb */
        { 0x3p-17, 15, 1 }, { 0x1p-17, 15, 0 }, { -0x1p-17, 15, 0 },
        { -3.75, 4, -60 }, { 3.14159265358979, 12, 12868 },
        { 1.0, 31, INT32_MAX }, { -1.0, 31, INT32_MIN },
        { 2147483646.0, 0, 2147483646 }, { 2147483646.4, 0, 2147483646 },
        { 2147483646.5, 0, INT32_MAX }, { 2147483647.0, 0, INT32_MAX },
        { 2147483647.4, 0, INT32_MAX }, { 2147483648.0, 0, INT32_MAX },
        { -2147483647.0, 0, -2147483647 }, { -2147483647.4, 0, -2147483647 },
        { -2147483647.5, 0, INT32_MIN }, { -2147483648.0, 0, INT32_MIN },
        { -2147483648.4, 0, INT32_MIN }, { -2147483649.0, 0, INT32_MIN },
        { 1e300, 0, INT32_MAX }, { -1e300, 0, INT32_MIN },
        { 1.0, 1000, INT32_MAX }, { -1.0, 1000, INT32_MIN },   /* ldexp -> inf */
        { 1.0, -2000, 0 }, { 1e-300, 0, 0 },
        { 0x1p-1074, 1074, 1 },                                /* subnormal */
        { 1000.0, -3, 125 }, { 12.0, -3, 2 }, { -12.0, -3, -2 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++)
        EXPECT_ROW(lrv_q_from_double(t[i].x, t[i].frac), t[i].want, i);
    {
        /* volatile: with constants the compiler may fold the NaN path away
         * (a NaN-to-int cast is undefined and folds to anything) */
        volatile double inf = INFINITY, nan = NAN;
        assert_int_equal(lrv_q_from_double(inf, 0), INT32_MAX);
        assert_int_equal(lrv_q_from_double(-inf, 0), INT32_MIN);
        assert_int_equal(lrv_q_from_double(inf, -1000), INT32_MAX);
        assert_int_equal(lrv_q_from_double(nan, 0), 0);
        assert_int_equal(lrv_q_from_double(-nan, 0), 0);
        assert_int_equal(lrv_q_from_double(nan, 31), 0);
        assert_int_equal(lrv_q_from_double(nan, -31), 0);
    }
}

static void test_fixed_q_to_double_golden(void **state)
{
    static const struct { int32_t q; int frac; double want; } t[] = {
        { 0, 0, 0.0 }, { 0, 31, 0.0 },
        { 16384, 15, 0.5 }, { -32768, 15, -1.0 }, { 32767, 15, 0.999969482421875 },
        { -1, 15, -0x1p-15 }, { 3, 2, 0.75 }, { -3, 1, -1.5 }, { 5, 0, 5.0 },
        { INT32_MIN, 31, -1.0 }, { INT32_MAX, 31, 0x1.fffffffcp-1 },
        { 1, 31, 0x1p-31 }, { INT32_MIN, 0, -2147483648.0 },
        { INT32_MAX, 0, 2147483647.0 }, { 1, -4, 16.0 },
        { -7, -28, -1879048192.0 }, { 1, 1074, 0x1p-1074 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < ROWS(t); i++) {
        double got = lrv_q_to_double(t[i].q, t[i].frac);
        if (bits_of_double(got) != bits_of_double(t[i].want))
            fail_msg("row %u: lrv_q_to_double(%" PRId32 ", %d) = %a, want %a",
                     (unsigned)i, t[i].q, t[i].frac, got, t[i].want);
    }
}

/* ---- randomized and exhaustive comparisons -------------------------------- */

/* Every pair of 8-bit operands: 65536 cases for s8 and u8 add/sub and Q7. */
static void test_fixed_8bit_exhaustive(void **state)
{
    int a, b;
    (void)state;
    for (a = -128; a <= 127; a++) {
        for (b = -128; b <= 127; b++) {
            int ua = a + 128, ub = b + 128;
            int64_t w;
            w = ref_clamp(a + b, -128, 127);
            if (lrv_sat_add_s8((int8_t)a, (int8_t)b) != w)
                fail_msg("lrv_sat_add_s8(%d, %d) != %" PRId64, a, b, w);
            w = ref_clamp(a - b, -128, 127);
            if (lrv_sat_sub_s8((int8_t)a, (int8_t)b) != w)
                fail_msg("lrv_sat_sub_s8(%d, %d) != %" PRId64, a, b, w);
            w = ref_clamp(ua + ub, 0, 255);
            if (lrv_sat_add_u8((uint8_t)ua, (uint8_t)ub) != w)
                fail_msg("lrv_sat_add_u8(%d, %d) != %" PRId64, ua, ub, w);
            w = ref_clamp(ua - ub, 0, 255);
            if (lrv_sat_sub_u8((uint8_t)ua, (uint8_t)ub) != w)
                fail_msg("lrv_sat_sub_u8(%d, %d) != %" PRId64, ua, ub, w);
            w = ref_qmul_small(a, b, 7, -128, 127);
            if (lrv_qmul_q0_7((lrv_q0_7_t)a, (lrv_q0_7_t)b) != w)
                fail_msg("lrv_qmul_q0_7(%d, %d) != %" PRId64, a, b, w);
        }
    }
}

static void test_fixed_narrow_random(void **state)
{
    uint64_t s = 0x9e3779b97f4a7c15u;
    int i;
    (void)state;
    for (i = 0; i < 20000; i++) {
        int64_t x64 = rand_s64(&s);
        int32_t x = rand_s32(&s);
        if (lrv_sat_s64_to_s32(x64) != ref_clamp(x64, INT32_MIN, INT32_MAX))
            fail_msg("lrv_sat_s64_to_s32(%" PRId64 ")", x64);
        if (lrv_sat_s32_to_s16(x) != ref_clamp(x, INT16_MIN, INT16_MAX))
            fail_msg("lrv_sat_s32_to_s16(%" PRId32 ")", x);
        if (lrv_sat_s32_to_s8(x) != ref_clamp(x, INT8_MIN, INT8_MAX))
            fail_msg("lrv_sat_s32_to_s8(%" PRId32 ")", x);
        if (lrv_sat_s32_to_u8(x) != ref_clamp(x, 0, UINT8_MAX))
            fail_msg("lrv_sat_s32_to_u8(%" PRId32 ")", x);
        if (lrv_sat_s32_to_u16(x) != ref_clamp(x, 0, UINT16_MAX))
            fail_msg("lrv_sat_s32_to_u16(%" PRId32 ")", x);
    }
}

static void test_fixed_add_sub_random(void **state)
{
    uint64_t s = 0x0123456789abcdefu;
    int i;
    (void)state;
    for (i = 0; i < 30000; i++) {
        int32_t a = rand_s32(&s), b = rand_s32(&s);
        int16_t c = rand_s16(&s), d = rand_s16(&s);
        int64_t w;
        w = ref_clamp((int64_t)a + b, INT32_MIN, INT32_MAX);
        if (lrv_sat_add_s32(a, b) != w)
            fail_msg("lrv_sat_add_s32(%" PRId32 ", %" PRId32 ") != %" PRId64, a, b, w);
        w = ref_clamp((int64_t)a - b, INT32_MIN, INT32_MAX);
        if (lrv_sat_sub_s32(a, b) != w)
            fail_msg("lrv_sat_sub_s32(%" PRId32 ", %" PRId32 ") != %" PRId64, a, b, w);
        w = ref_clamp((int64_t)c + d, INT16_MIN, INT16_MAX);
        if (lrv_sat_add_s16(c, d) != w)
            fail_msg("lrv_sat_add_s16(%d, %d) != %" PRId64, c, d, w);
        w = ref_clamp((int64_t)c - d, INT16_MIN, INT16_MAX);
        if (lrv_sat_sub_s16(c, d) != w)
            fail_msg("lrv_sat_sub_s16(%d, %d) != %" PRId64, c, d, w);
        w = ref_clamp(-(int64_t)a, INT32_MIN, INT32_MAX);
        if (lrv_sat_neg_s32(a) != w)
            fail_msg("lrv_sat_neg_s32(%" PRId32 ") != %" PRId64, a, w);
        w = ref_clamp(a < 0 ? -(int64_t)a : a, INT32_MIN, INT32_MAX);
        if (lrv_sat_abs_s32(a) != w)
            fail_msg("lrv_sat_abs_s32(%" PRId32 ") != %" PRId64, a, w);
    }
}

/* Forces the dropped bits of x to exactly one half (a rounding tie) for
 * 0 < n <= 31, so ties are hit often rather than with probability 2^-n. */
static int32_t make_tie_s32(int32_t x, int n)
{
    uint32_t u = (uint32_t)x, mask = ((uint32_t)1 << (n - 1) << 1) - 1u;
    return s32_of((u & ~mask) | ((uint32_t)1 << (n - 1)));
}

static void test_fixed_rshift_s32_random(void **state)
{
    uint64_t s = 0x5851f42d4c957f2du;
    int i;
    (void)state;
    for (i = 0; i < 40000; i++) {
        int32_t x = rand_s32(&s);
        int n = rng_int(&s, -40, 70);
        int64_t w;
        if (n > 0 && n <= 31 && (i & 3) == 0)
            x = make_tie_s32(x, n);
        w = ref_rshift_s32(x, n);
        if (lrv_rshift_round_s32(x, n) != w)
            fail_msg("lrv_rshift_round_s32(%" PRId32 ", %d) = %" PRId32 ", want %" PRId64,
                     x, n, lrv_rshift_round_s32(x, n), w);
    }
}

static void test_fixed_rshift_s64_random(void **state)
{
    uint64_t s = 0x2545f4914f6cdd1du;
    int i;
    (void)state;
    for (i = 0; i < 40000; i++) {
        int64_t x = rand_s64(&s);
        int n = rng_int(&s, -70, 70);
        int64_t w;
        if (n > 0 && n <= 63 && (i & 3) == 0) {     /* force a tie */
            uint64_t half = (uint64_t)1 << (n - 1);
            uint64_t mask = (half << 1) - 1u;
            x = s64_of(((uint64_t)x & ~mask) | half);
        }
        w = ref_rshift_s64(x, n);
        if (lrv_rshift_round_s64(x, n) != w)
            fail_msg("lrv_rshift_round_s64(%" PRId64 ", %d) = %" PRId64 ", want %" PRId64,
                     x, n, lrv_rshift_round_s64(x, n), w);
    }
}

static void test_fixed_qmul_q15_random(void **state)
{
    uint64_t s = 0xd1b54a32d192ed03u;
    int i;
    (void)state;
    for (i = 0; i < 40000; i++) {
        int16_t a = rand_s16(&s), b = rand_s16(&s);
        int64_t w = ref_qmul_small(a, b, 15, INT16_MIN, INT16_MAX);
        if (lrv_qmul_q0_15(a, b) != w)
            fail_msg("lrv_qmul_q0_15(%d, %d) = %d, want %" PRId64, a, b, lrv_qmul_q0_15(a, b), w);
    }
}

static void test_fixed_qmul_s32_random(void **state)
{
    uint64_t s = 0xbf58476d1ce4e5b9u;
    int i;
    (void)state;
    for (i = 0; i < 40000; i++) {
        int32_t a = rand_s32(&s), b = rand_s32(&s);
        int frac = rng_int(&s, 0, 63);
        int64_t w = ref_qmul_s32(a, b, frac);
        if (lrv_qmul_s32(a, b, frac) != w)
            fail_msg("lrv_qmul_s32(%" PRId32 ", %" PRId32 ", %d) = %" PRId32 ", want %" PRId64,
                     a, b, frac, lrv_qmul_s32(a, b, frac), w);
        w = ref_qmul_s32(a, b, 31);
        if (lrv_qmul_q0_31(a, b) != w)
            fail_msg("lrv_qmul_q0_31(%" PRId32 ", %" PRId32 ") = %" PRId32 ", want %" PRId64,
                     a, b, lrv_qmul_q0_31(a, b), w);
    }
}

/* q -> double is exact; q + 1/4, q + 1/2 and q + 3/4 lsb come back as q,
 * the tie rule, and q + 1 (saturated). */
static void test_fixed_q_double_random(void **state)
{
    uint64_t s = 0x94d049bb133111ebu;
    int i;
    (void)state;
    for (i = 0; i < 20000; i++) {
        int32_t q = rand_s32(&s);
        int frac = rng_int(&s, -20, 60);
        int32_t up = q == INT32_MAX ? INT32_MAX : q + 1;
        double x = lrv_q_to_double(q, frac);
        int32_t got;
        if (bits_of_double(x) != bits_of_double(ldexp((double)q, -frac)))
            fail_msg("lrv_q_to_double(%" PRId32 ", %d) = %a", q, frac, x);
        if ((got = lrv_q_from_double(x, frac)) != q)
            fail_msg("round trip %" PRId32 " frac %d gave %" PRId32, q, frac, got);
        if ((got = lrv_q_from_double(ldexp(4.0 * q + 1.0, -frac - 2), frac)) != q)
            fail_msg("%" PRId32 " + 1/4 frac %d gave %" PRId32, q, frac, got);
        if ((got = lrv_q_from_double(ldexp(4.0 * q + 2.0, -frac - 2), frac)) != (q >= 0 ? up : q))
            fail_msg("%" PRId32 " + 1/2 frac %d gave %" PRId32, q, frac, got);
        if ((got = lrv_q_from_double(ldexp(4.0 * q + 3.0, -frac - 2), frac)) != up)
            fail_msg("%" PRId32 " + 3/4 frac %d gave %" PRId32, q, frac, got);
    }
}

/* ---- cross-target bit identity --------------------------------------------- */

typedef struct {
    uint8_t b[160];
    size_t n;
} ser_t;

static void ser_u64(ser_t *w, uint64_t v, size_t bytes)
{
    size_t i;
    for (i = 0; i < bytes; i++)
        w->b[w->n++] = (uint8_t)(v >> (8u * i));
}

#define SER(w, v, bytes) ser_u64((w), (uint64_t)(int64_t)(v), (bytes))

/* CRC-32 over every helper's output for a fixed edge-biased sweep,
 * serialized little-endian.  The constant was computed on x86-64; the same
 * value on aarch64 and i686 shows the helpers are bit-identical there. */
#define FIXED_SWEEP_N        4096
#define FIXED_SWEEP_CRC      0x8a5e108eu

static uint32_t fixed_sweep_crc(void)
{
    uint64_t s = 0x6a09e667f3bcc909u;
    uint32_t crc = 0;
    int i;
    for (i = 0; i < FIXED_SWEEP_N; i++) {
        ser_t w;
        int64_t a64 = rand_s64(&s);
        int32_t a = rand_s32(&s), b = rand_s32(&s);
        int16_t c = rand_s16(&s), d = rand_s16(&s);
        uint64_t r = rng_next(&s);
        int8_t e = (int8_t)((int32_t)(r & 0xffu) - 128);
        int8_t f = (int8_t)((int32_t)((r >> 8) & 0xffu) - 128);
        uint8_t ue = (uint8_t)(r >> 16), uf = (uint8_t)(r >> 24);
        int n32 = rng_int(&s, -70, 70), n64 = rng_int(&s, -70, 70);
        int frac = rng_int(&s, 0, 63), qf = rng_int(&s, -20, 60);
        /* an exact double: 53 random bits scaled by a random power of two
         * (two statements: argument evaluation order is unspecified) */
        int64_t mant = s64_of(rng_next(&s)) / 2048;
        double x = ldexp((double)mant, rng_int(&s, -80, 0));
        switch ((unsigned)(r >> 32) & 63u) {   /* values a target may cast its own way */
        case 0: x = NAN; break;
        case 1: x = INFINITY; break;
        case 2: x = -INFINITY; break;
        case 3: x = (r >> 40) & 1u ? 2147483647.5 : -2147483648.5; break;
        default: break;
        }
        w.n = 0;
        SER(&w, lrv_sat_s64_to_s32(a64), 4);
        SER(&w, lrv_sat_s32_to_s16(a), 2);
        SER(&w, lrv_sat_s32_to_s8(a), 1);
        SER(&w, lrv_sat_s32_to_u8(a), 1);
        SER(&w, lrv_sat_s32_to_u16(a), 2);
        SER(&w, lrv_sat_add_s32(a, b), 4);
        SER(&w, lrv_sat_sub_s32(a, b), 4);
        SER(&w, lrv_sat_add_s16(c, d), 2);
        SER(&w, lrv_sat_sub_s16(c, d), 2);
        SER(&w, lrv_sat_add_s8(e, f), 1);
        SER(&w, lrv_sat_sub_s8(e, f), 1);
        SER(&w, lrv_sat_add_u8(ue, uf), 1);
        SER(&w, lrv_sat_sub_u8(ue, uf), 1);
        SER(&w, lrv_sat_neg_s32(a), 4);
        SER(&w, lrv_sat_abs_s32(b), 4);
        SER(&w, lrv_rshift_round_s64(a64, n64), 8);
        SER(&w, lrv_rshift_round_s32(a, n32), 4);
        SER(&w, lrv_qmul_s32(a, b, frac), 4);
        SER(&w, lrv_qmul_q0_15(c, d), 2);
        SER(&w, lrv_qmul_q0_7(e, f), 1);
        SER(&w, lrv_qmul_q0_31(a, b), 4);
        SER(&w, lrv_q_from_double(x, qf), 4);
        ser_u64(&w, bits_of_double(lrv_q_to_double(a, qf)), 8);
        crc = k_crc32_u8(crc, w.b, w.n);
    }
    return crc;
}

static void test_fixed_bit_identity_crc(void **state)
{
    uint32_t crc = fixed_sweep_crc();
    (void)state;
    if (crc != FIXED_SWEEP_CRC)
        fail_msg("helper sweep CRC-32 = 0x%08" PRIx32 ", golden 0x%08" PRIx32,
                 crc, (uint32_t)FIXED_SWEEP_CRC);
}

/* The branch-free bounded shifts equal the general ones on their whole
 * stated domain (every shift, random values and both ends), and the
 * saturating double rounding matches round() with its own saturation. */
static void test_fixed_bounded_and_double_round(void **state)
{
    uint64_t s = 0x9e3779b97f4a7c15ull;
    (void)state;
    for (int n = 1; n <= 30; n++) {
        const int32_t hi = INT32_MAX - (int32_t)(1u << (n - 1));
        const int32_t ends[] = { INT32_MIN, INT32_MIN + 1, -1, 0, 1, hi, hi - 1,
                                 -(int32_t)(3u << (n - 1)), (int32_t)(3u << (n - 1)) };
        for (size_t k = 0; k < sizeof ends / sizeof ends[0]; k++)
            if (ends[k] <= hi)
                assert_int_equal(lrv_rshift_round_s32_bounded(ends[k], n), lrv_rshift_round_s32(ends[k], n));
        for (int k = 0; k < 20000; k++) {
            int32_t v = (int32_t)(uint32_t)rng_next(&s);
            if (v > hi) v = hi;
            assert_int_equal(lrv_rshift_round_s32_bounded(v, n), lrv_rshift_round_s32(v, n));
        }
    }
    for (int n = 1; n <= 61; n++) {
        const int64_t lim = ((int64_t)1 << 62) - 1;
        const int64_t ends[] = { -lim, lim, -1, 0, 1, -((int64_t)3 << (n - 1)), (int64_t)3 << (n - 1) };
        for (size_t k = 0; k < sizeof ends / sizeof ends[0]; k++)
            assert_true(lrv_rshift_round_s64_bounded(ends[k], n) == lrv_rshift_round_s64(ends[k], n));
        for (int k = 0; k < 20000; k++) {
            int64_t v = (int64_t)(rng_next(&s) >> 2) - ((int64_t)1 << 61);
            v = (int64_t)((uint64_t)v << (k & 1));          /* both halves of the domain */
            if (v > lim) v = lim;
            if (v < -lim) v = -lim;
            assert_true(lrv_rshift_round_s64_bounded(v, n) == lrv_rshift_round_s64(v, n));
        }
    }
    assert_true(lrv_udiv_round_u64(5, 2) == 3 && lrv_udiv_round_u64(4, 2) == 2 && lrv_udiv_round_u64(7, 3) == 2);
    assert_true(lrv_udiv_round_u64(0, 9) == 0 && lrv_udiv_round_u64(25, 10) == 3 && lrv_udiv_round_u64(24, 10) == 2);
    assert_true(lrv_udiv_round_u64(UINT64_MAX - 5, 10) == (UINT64_MAX - 5) / 10);
    {
        static const double xs[] = { 0.0, 0.49999999999999994, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 1e300, -1e300,
                                     2147483646.5, 2147483647.0, -2147483648.0, -2147483647.5, 123456.75 };
        static const int32_t want[] = { 0, 0, 1, -1, 2, -2, 3, -3, INT32_MAX, INT32_MIN,
                                        INT32_MAX, INT32_MAX, INT32_MIN, INT32_MIN, 123457 };
        for (size_t k = 0; k < sizeof xs / sizeof xs[0]; k++)
            assert_int_equal(lrv_round_f64_s32(xs[k]), want[k]);
        assert_int_equal(lrv_round_f64_s32(NAN), 0);
        for (int k = 0; k < 100000; k++) {
            double x = ((double)(int64_t)rng_next(&s)) / 4294967296.0;   /* |x| < 2^31 */
            assert_int_equal(lrv_round_f64_s32(x), (int32_t)round(x));
        }
    }
}

/* ---- k_convfeat_s16, k_logreg_s16: clamping -------------------------------- */

static void test_fixed_clamp_golden(void **state)
{
    static const struct { int32_t x, lo, hi, want; } t32[] = {
        { 0, -16384, 16384, 0 },           { 16384, -16384, 16384, 16384 },
        { 16385, -16384, 16384, 16384 },   { -16385, -16384, 16384, -16384 },
        { INT32_MAX, -16384, 16384, 16384 }, { INT32_MIN, -16384, 16384, -16384 },
        { -7, -7, -7, -7 },                { 5, -7, -7, -7 },
        { INT32_MIN, INT32_MIN, INT32_MAX, INT32_MIN },
    };
    static const struct { int64_t x, lo, hi, want; } t64[] = {
        { 0, -(INT64_C(1) << 30), INT64_C(1) << 30, 0 },
        { (INT64_C(1) << 30) + 1, -(INT64_C(1) << 30), INT64_C(1) << 30, INT64_C(1) << 30 },
        { -(INT64_C(1) << 30) - 1, -(INT64_C(1) << 30), INT64_C(1) << 30, -(INT64_C(1) << 30) },
        { INT64_MAX, -(INT64_C(1) << 30), INT64_C(1) << 30, INT64_C(1) << 30 },
        { INT64_MIN, -(INT64_C(1) << 30), INT64_C(1) << 30, -(INT64_C(1) << 30) },
        { -12345, -(INT64_C(1) << 30), INT64_C(1) << 30, -12345 },
    };
    (void)state;
    for (size_t i = 0; i < ROWS(t32); i++)
        EXPECT_ROW(lrv_clamp_s32(t32[i].x, t32[i].lo, t32[i].hi), t32[i].want, i);
    for (size_t i = 0; i < ROWS(t64); i++)
        EXPECT_ROW(lrv_clamp_s64(t64[i].x, t64[i].lo, t64[i].hi), t64[i].want, i);
}

/* The unsigned twins (k_gauss_sep_u8's section of lrv_fixed.h) equal the
 * general signed shift and the 64-bit division on their whole stated
 * domain: every shift, both ends, ties, random values. */
static void test_fixed_unsigned_rounding(void **state)
{
    uint64_t s = 0x2545f4914f6cdd1dull;
    (void)state;
    for (int n = 1; n <= 31; n++) {
        const uint32_t half = (uint32_t)1 << (n - 1), hi = UINT32_MAX - half;
        const uint32_t ends[] = { 0u, 1u, half - 1u, half, half + 1u, 3u * half, hi, hi - 1u,
                                  (uint32_t)INT32_MAX, (uint32_t)INT32_MAX - half };
        for (size_t k = 0; k < sizeof ends / sizeof ends[0]; k++) {
            uint32_t x = ends[k], want = (uint32_t)(((uint64_t)x + half) >> n);
            if (x > hi) continue;
            assert_true(lrv_rshift_round_u32_bounded(x, n) == want);
            if (x <= (uint32_t)INT32_MAX)
                assert_true(lrv_rshift_round_u32_bounded(x, n) == (uint32_t)lrv_rshift_round_s32((int32_t)x, n));
        }
        for (int k = 0; k < 20000; k++) {
            uint32_t x = (uint32_t)rng_next(&s);
            if (x > hi) x = hi;
            assert_true(lrv_rshift_round_u32_bounded(x, n) == (uint32_t)(((uint64_t)x + half) >> n));
            x >>= 1;                                        /* <= INT32_MAX */
            assert_true(lrv_rshift_round_u32_bounded(x, n) == (uint32_t)lrv_rshift_round_s32((int32_t)x, n));
        }
    }
    assert_true(lrv_udiv_round_u32(5, 2) == 3 && lrv_udiv_round_u32(4, 2) == 2 && lrv_udiv_round_u32(7, 3) == 2);
    assert_true(lrv_udiv_round_u32(0, 9) == 0 && lrv_udiv_round_u32(25, 10) == 3 && lrv_udiv_round_u32(24, 10) == 2);
    assert_true(lrv_udiv_round_u32(UINT32_MAX - 5, 10) == (UINT32_MAX - 5) / 10);
    /* the domain's end for the largest den: 2^31 / (2^32 - 1) is just above one half */
    assert_true(lrv_udiv_round_u32(2147483648u, UINT32_MAX) == 1 && lrv_udiv_round_u32(2147483647u, UINT32_MAX) == 0);
    for (int k = 0; k < 100000; k++) {
        uint32_t den = (uint32_t)rng_next(&s) >> (k & 31);
        uint32_t num = (uint32_t)rng_next(&s);
        if (den == 0) den = 1;
        if (num > UINT32_MAX - den / 2u) num = UINT32_MAX - den / 2u;
        assert_true(lrv_udiv_round_u32(num, den) == (uint32_t)lrv_udiv_round_u64(num, den));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed_narrow_s64_to_s32),
        cmocka_unit_test(test_fixed_narrow_s32_to_s16),
        cmocka_unit_test(test_fixed_narrow_s32_to_s8),
        cmocka_unit_test(test_fixed_narrow_s32_to_u8),
        cmocka_unit_test(test_fixed_narrow_s32_to_u16),
        cmocka_unit_test(test_fixed_add_sub_s32_golden),
        cmocka_unit_test(test_fixed_add_sub_s16_golden),
        cmocka_unit_test(test_fixed_add_sub_s8_golden),
        cmocka_unit_test(test_fixed_add_sub_u8_golden),
        cmocka_unit_test(test_fixed_neg_abs_golden),
        cmocka_unit_test(test_fixed_rshift_s32_golden),
        cmocka_unit_test(test_fixed_lshift_s32_golden),
        cmocka_unit_test(test_fixed_rshift_s64_golden),
        cmocka_unit_test(test_fixed_qmul_q15_golden),
        cmocka_unit_test(test_fixed_qmul_q7_golden),
        cmocka_unit_test(test_fixed_qmul_q31_golden),
        cmocka_unit_test(test_fixed_qmul_s32_golden),
        cmocka_unit_test(test_fixed_q_from_double_golden),
        cmocka_unit_test(test_fixed_q_to_double_golden),
        cmocka_unit_test(test_fixed_8bit_exhaustive),
        cmocka_unit_test(test_fixed_narrow_random),
        cmocka_unit_test(test_fixed_add_sub_random),
        cmocka_unit_test(test_fixed_rshift_s32_random),
        cmocka_unit_test(test_fixed_rshift_s64_random),
        cmocka_unit_test(test_fixed_qmul_q15_random),
        cmocka_unit_test(test_fixed_qmul_s32_random),
        cmocka_unit_test(test_fixed_q_double_random),
        cmocka_unit_test(test_fixed_bit_identity_crc),
        cmocka_unit_test(test_fixed_bounded_and_double_round),
        cmocka_unit_test(test_fixed_clamp_golden),
        cmocka_unit_test(test_fixed_unsigned_rounding),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
