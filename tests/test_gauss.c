/* test_gauss.c - k_gauss_q15: the deterministic exp, the quantized taps, the
 * window fractions and the dense separable blur.
 *
 * Golden taps were computed independently with Python's math.exp and the
 * algorithm written out in the header (cumulative rounding of one half,
 * sort, centre fix), sigmas chosen exactly representable in float, and the
 * n = 5, sigma = 1 row by hand: exp(-2) = 0.135335, exp(-0.5) = 0.606531,
 * W = 2.483733, 32768 * 0.135335 / W = 1785.48 -> 1785,
 * 32768 * 0.741866 / W = 9787.4 -> 9787 - 1785 = 8002, centre
 * 32768 - 2 * 9787 = 13194.  Dense results are compared exactly against an
 * integer model written here (per-pixel clamped indices, no scratch) and
 * within 1 DN against the float twin.  The golden FNV-1a hashes are the
 * x86-64 results; the same binary cross-built for aarch64 and i686 must
 * reproduce them (SPEC section 5).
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

#include "k_gauss_q15.h"
#include "lrv_math.h"
#include "lrv_heap_guard.h"

#define ROWS(t) (sizeof(t) / sizeof((t)[0]))

/* ---- helpers -------------------------------------------------------------- */

static uint32_t fnv1a(uint32_t h, const void *data, size_t n)
{
    const uint8_t *p = data;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 16777619u;
    }
    return h;
}
#define FNV_INIT 2166136261u

/* Little-endian bytes of a uint32, so the hash does not depend on the host. */
static uint32_t fnv1a_u32(uint32_t h, uint32_t v)
{
    uint8_t b[4] = { (uint8_t)v, (uint8_t)(v >> 8), (uint8_t)(v >> 16), (uint8_t)(v >> 24) };
    return fnv1a(h, b, 4);
}

static uint32_t xs_state;
static uint32_t xs(void)
{
    xs_state ^= xs_state << 13;
    xs_state ^= xs_state >> 17;
    xs_state ^= xs_state << 5;
    return xs_state;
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
    (void)state;
    assert_int_equal(k_gauss_taps_u16(5, 1.0f, NULL), LRV_ERR_ARG);
    assert_int_equal(k_gauss_taps_u16(5, NAN, t), LRV_ERR_ARG);
    assert_int_equal(k_gauss_taps_u16(5, INFINITY, t), LRV_ERR_ARG);
    assert_int_equal(k_gauss_taps_u16(0, 1.0f, t), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16(-3, 1.0f, t), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16(256, 1.0f, t), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16_ref(256, 1.0f, w), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_taps_u16_ref(5, 1.0f, NULL), LRV_ERR_ARG);
}

/* ---- window fractions ----------------------------------------------------- */

static uint8_t map[64 * 48];

static void test_gauss_window_full_and_half(void **state)
{
    uint16_t tx[25], ty[12];
    int32_t o[3];
    int i, x, y;
    uint32_t left = 0;
    (void)state;
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, tx), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(12, 0.0f, ty), LRV_OK);
    /* all ground: exactly one */
    memset(map, K_GAUSS_FLAG_GROUND, sizeof map);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, 10, 20, o), LRV_OK);
    assert_int_equal(o[0], 32768);
    assert_int_equal(o[1], 0);
    assert_int_equal(o[2], 0);
    /* all three flags everywhere */
    memset(map, 7, sizeof map);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 32768);
    assert_int_equal(o[1], 32768);
    assert_int_equal(o[2], 32768);
    /* top 6 of 12 rows ground, bottom 6 obstacle: exactly one half each (even
     * symmetric taps) */
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++)
            map[y * 64 + x] = (uint8_t)(y < 26 ? K_GAUSS_FLAG_GROUND : K_GAUSS_FLAG_OBSTACLE);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, 5, 20, o), LRV_OK);
    assert_int_equal(o[0], 16384);
    assert_int_equal(o[1], 0);
    assert_int_equal(o[2], 16384);
    /* left 12 of 25 columns footline: the sum of those 12 taps, exactly */
    for (i = 0; i < 12; i++)
        left += tx[i];
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++)
            map[y * 64 + x] = (uint8_t)(x < 30 ? K_GAUSS_FLAG_FOOTLINE : 0);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, 18, 3, o), LRV_OK);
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
    int32_t o[3];
    (void)state;
    m[4] = K_GAUSS_FLAG_GROUND;                           /* centre: 16384 * 16384 / 32768 */
    assert_int_equal(k_gauss_window3_u8(t3, 3, t3, 3, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 8192);
    m[4] = 0;
    m[0] = K_GAUSS_FLAG_OBSTACLE;                         /* corner: 8192 * 8192 / 32768 */
    m[5] = K_GAUSS_FLAG_FOOTLINE;                         /* edge: 16384 * 8192 / 32768 */
    assert_int_equal(k_gauss_window3_u8(t3, 3, t3, 3, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(o[1], 4096);
    assert_int_equal(o[2], 2048);
    /* rounding: 16384 * 1 / 32768 = 0.5 -> 1 (ties away); 3 * 16384 / 32768 = 1.5 -> 2;
     * one below a tie rounds down: flags on both top pixels under tq x tv */
    memset(m, 0, sizeof m);
    m[0] = K_GAUSS_FLAG_GROUND;
    assert_int_equal(k_gauss_window3_u8(th, 2, tv, 2, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 1);
    assert_int_equal(k_gauss_window3_u8(th, 2, tq, 2, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 2);
    assert_int_equal(k_gauss_window3_u8(tq, 2, tv, 2, 3, 3, m, 0, 0, o), LRV_OK);   /* 3 / 32768 */
    assert_int_equal(o[0], 0);
    m[1] = K_GAUSS_FLAG_GROUND;                           /* (3 + 32765) * 1 / 32768 = 1 */
    assert_int_equal(k_gauss_window3_u8(tq, 2, tv, 2, 3, 3, m, 0, 0, o), LRV_OK);
    assert_int_equal(o[0], 1);
}

static void test_gauss_window_outside(void **state)
{
    uint16_t tx[25], ty[12];
    int32_t o[3], want[3];
    uint32_t sx = 0, sy = 0;
    int i;
    (void)state;
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, tx), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(12, 0.0f, ty), LRV_OK);
    memset(map, K_GAUSS_FLAG_GROUND, sizeof map);
    /* 5 columns hang off the left edge: G = sum of the 20 taps inside */
    for (i = 5; i < 25; i++)
        sx += tx[i];
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, -5, 10, o), LRV_OK);
    assert_int_equal(o[0], (int32_t)sx);
    /* and 3 rows off the bottom: G = round(sx * sy / 32768) */
    for (i = 0; i < 9; i++)
        sy += ty[i];
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, -5, 39, o), LRV_OK);
    assert_int_equal(o[0], (int32_t)(((uint64_t)sx * sy + 16384u) / 32768u));
    /* right edge */
    model_window3(tx, 25, ty, 12, 64, 48, map, 50, 0, want);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, 50, 0, o), LRV_OK);
    assert_int_equal(o[0], want[0]);
    assert_true(o[0] < 32768 && o[0] > 16384);
    /* wholly outside, including far-away origins: zeros */
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, -25, 0, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, 64, 0, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, 0, 48, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, INT32_MIN, INT32_MAX, o), LRV_OK);
    assert_int_equal(o[0], 0);
    assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, INT32_MAX, INT32_MIN, o), LRV_OK);
    assert_int_equal(o[0], 0);
    /* a window larger than the image: every pixel inside */
    {
        uint16_t big[255];
        uint8_t one = K_GAUSS_FLAG_OBSTACLE;
        assert_int_equal(k_gauss_taps_u16(255, 0.0f, big), LRV_OK);
        assert_int_equal(k_gauss_window3_u8(big, 255, big, 255, 1, 1, &one, -127, -127, o), LRV_OK);
        assert_int_equal(o[2], (int32_t)(((uint64_t)big[127] * big[127] + 16384u) / 32768u));
    }
}

static void test_gauss_window_random_vs_model_and_ref(void **state)
{
    uint16_t tx[25], ty[12];
    int32_t o[3], want[3];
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
        assert_int_equal(k_gauss_window3_u8(tx, nx, ty, ny, 64, 48, map, x0, y0, o), LRV_OK);
        assert_int_equal(k_gauss_window3_u8_ref(tx, nx, ty, ny, 64, 48, map, x0, y0, r), LRV_OK);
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
    uint16_t t[3] = { 8192, 16384, 8192 }, heavy[2] = { 16384, 16385 };
    uint8_t m[9] = { 0 };
    int32_t o[3];
    double r[3];
    (void)state;
    assert_int_equal(k_gauss_window3_u8(NULL, 3, t, 3, 3, 3, m, 0, 0, o), LRV_ERR_ARG);
    assert_int_equal(k_gauss_window3_u8(t, 3, NULL, 3, 3, 3, m, 0, 0, o), LRV_ERR_ARG);
    assert_int_equal(k_gauss_window3_u8(t, 3, t, 3, 3, 3, NULL, 0, 0, o), LRV_ERR_ARG);
    assert_int_equal(k_gauss_window3_u8(t, 3, t, 3, 3, 3, m, 0, 0, NULL), LRV_ERR_ARG);
    assert_int_equal(k_gauss_window3_u8(t, 0, t, 3, 3, 3, m, 0, 0, o), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_window3_u8(t, 3, t, 256, 3, 3, m, 0, 0, o), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_window3_u8(t, 3, t, 3, 0, 3, m, 0, 0, o), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_window3_u8(t, 3, t, 3, 3, -1, m, 0, 0, o), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_window3_u8(heavy, 2, t, 3, 3, 3, m, 0, 0, o), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_window3_u8(t, 3, heavy, 2, 3, 3, m, 0, 0, o), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_window3_u8_ref(heavy, 2, t, 3, 3, 3, m, 0, 0, r), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_window3_u8_ref(t, 3, t, 3, 3, 3, m, 0, 0, NULL), LRV_ERR_ARG);
}

/* ---- dense blur ----------------------------------------------------------- */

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
        size_t need = k_gauss_sep_u8_get_buffer_size(w, h, n);
        assert_true(need > 0 && need <= sizeof scratch_words);
        fill_img(w, h);
        assert_int_equal(k_gauss_taps_u16(n, c[k].sigma, t), LRV_OK);
        assert_int_equal(k_gauss_sep_u8(t, n, w, h, img, scratch_words, need, outk), LRV_OK);
        assert_int_equal(k_gauss_sep_u8_ref(t, n, w, h, img, outr), LRV_OK);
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
        assert_int_equal(k_gauss_sep_u8(c[k].t, c[k].n, DW, DH, img, scratch_words, sizeof scratch_words, outk),
                         LRV_OK);
        assert_int_equal(k_gauss_sep_u8_ref(c[k].t, c[k].n, DW, DH, img, outr), LRV_OK);
        for (y = 0; y < DH; y++)
            for (x = 0; x < DW; x++) {
                uint8_t m = model_sep_pixel(c[k].t, c[k].n, DW, DH, img, x, y);
                if (outk[y * DW + x] != m || abs((int)m - (int)outr[y * DW + x]) > 1)
                    fail_msg("taps %zu at (%d,%d): %u, model %u, float %u", k, x, y, (unsigned)outk[y * DW + x],
                             (unsigned)m, (unsigned)outr[y * DW + x]);
            }
    }
    /* one tap of 20000: out = round(round(in * 20000 / 128) * 20000 / 2^23) */
    assert_int_equal(k_gauss_sep_u8(a1, 1, DW, DH, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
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
        assert_int_equal(k_gauss_sep_u8(t, 7, 20, 10, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
        for (x = 0; x < 200; x++)
            if (outk[x] != i)
                fail_msg("constant %d became %u at %d", i, (unsigned)outk[x], x);
    }
    /* an impulse of 255 at (10, 5) in 21 x 11: the separable product of the taps */
    memset(img, 0, 21 * 11);
    img[5 * 21 + 10] = 255;
    assert_int_equal(k_gauss_sep_u8(t, 7, 21, 11, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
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
    uint16_t t[5], heavy[2] = { 20000, 20000 };
    size_t need;
    (void)state;
    assert_int_equal(k_gauss_taps_u16(5, 1.0f, t), LRV_OK);
    need = k_gauss_sep_u8_get_buffer_size(20, 10, 5);
    assert_int_equal(need, 32u * 10u * 2u + 36u);      /* rows padded to 32, pad row 32 + 4 */
    assert_int_equal(need, K_GAUSS_SEP_U8_BUFFER_SIZE(20, 10, 5));
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(0, 10, 5), 0u);
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(20, 10, 0), 0u);
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(20, 10, 256), 0u);
    assert_int_equal(k_gauss_sep_u8_get_buffer_size(K_GAUSS_MAX_DIM + 1, 1, 5), 0u);
    assert_int_equal(k_gauss_sep_u8(NULL, 5, 20, 10, img, scratch_words, need, outk), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(t, 5, 20, 10, NULL, scratch_words, need, outk), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(t, 5, 20, 10, img, NULL, need, outk), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(t, 5, 20, 10, img, scratch_words, need, NULL), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(t, 5, 20, 10, img, (uint8_t *)scratch_words + 2, need, outk), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(t, 5, 20, 10, img, scratch_words, need - 1, outk), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_sep_u8(t, 5, 0, 10, img, scratch_words, need, outk), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_sep_u8(t, 0, 20, 10, img, scratch_words, need, outk), LRV_ERR_SIZE);
    assert_int_equal(k_gauss_sep_u8(heavy, 2, 20, 10, img, scratch_words, need, outk), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_sep_u8_ref(heavy, 2, 20, 10, img, outr), LRV_ERR_RANGE);
    assert_int_equal(k_gauss_sep_u8_ref(t, 5, 20, 10, NULL, outr), LRV_ERR_ARG);
    assert_int_equal(k_gauss_sep_u8(t, 5, 20, 10, img, scratch_words, need, outk), LRV_OK);
}

static void test_gauss_no_heap(void **state)
{
    uint16_t t[25];
    int32_t o[3];
    (void)state;
    lrv_heap_guard_arm();
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, t), LRV_OK);
    assert_int_equal(k_gauss_window3_u8(t, 25, t, 25, 64, 48, map, 3, 3, o), LRV_OK);
    assert_int_equal(k_gauss_sep_u8(t, 25, DW, DH, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

/* ---- bit identity across targets ------------------------------------------ */

/* Golden FNV-1a hashes from x86-64; aarch64 and i686 must give the same. */
#define GOLD_TAPS    0x0b952898u
#define GOLD_WINDOW  0x68462218u
#define GOLD_DENSE   0xc2424827u

static void test_gauss_golden_hashes(void **state)
{
    uint16_t t[K_GAUSS_MAX_TAPS], tx[25], ty[12];
    uint32_t ht = FNV_INIT, hw = FNV_INIT, hd = FNV_INIT;
    int n, s, i, x, y;
    (void)state;
    /* taps: every n at seven sigmas, little-endian */
    for (n = 1; n <= K_GAUSS_MAX_TAPS; n++)
        for (s = 0; s < 7; s++) {
            static const float sg[7] = { 0.0f, 0.37f, 1.1f, 2.9f, 6.6f, 17.0f, 333.0f };
            assert_int_equal(k_gauss_taps_u16(n, sg[s], t), LRV_OK);
            for (i = 0; i < n; i++) {
                uint8_t b[2] = { (uint8_t)t[i], (uint8_t)(t[i] >> 8) };
                ht = fnv1a(ht, b, 2);
            }
        }
    /* window fractions over a hashed 64 x 48 map, every window on a 3-px grid */
    xs_state = 0x1234567u;
    for (i = 0; i < 64 * 48; i++)
        map[i] = (uint8_t)(xs() >> 29);
    assert_int_equal(k_gauss_taps_u16(25, 0.0f, tx), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(12, 0.0f, ty), LRV_OK);
    for (y = -6; y < 48; y += 3)
        for (x = -12; x < 64; x += 3) {
            int32_t o[3];
            assert_int_equal(k_gauss_window3_u8(tx, 25, ty, 12, 64, 48, map, x, y, o), LRV_OK);
            for (i = 0; i < 3; i++)
                hw = fnv1a_u32(hw, (uint32_t)o[i]);
        }
    /* dense blur of a hashed 131 x 67 image, n = 7 and n = 25 */
    xs_state = 0xdeadbeefu;
    fill_img(DW, DH);
    for (s = 0; s < 2; s++) {
        int nn = s ? 25 : 7;
        assert_int_equal(k_gauss_taps_u16(nn, s ? 4.0f : 1.3f, t), LRV_OK);
        assert_int_equal(k_gauss_sep_u8(t, nn, DW, DH, img, scratch_words, sizeof scratch_words, outk), LRV_OK);
        hd = fnv1a(hd, outk, DW * DH);
    }
    print_message("hashes: taps 0x%08x window 0x%08x dense 0x%08x\n", (unsigned)ht, (unsigned)hw,
                  (unsigned)hd);
    assert_int_equal(ht, GOLD_TAPS);
    assert_int_equal(hw, GOLD_WINDOW);
    assert_int_equal(hd, GOLD_DENSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gauss_exp_det_vs_libm),
        cmocka_unit_test(test_gauss_taps_golden),
        cmocka_unit_test(test_gauss_taps_properties),
        cmocka_unit_test(test_gauss_taps_bad_input),
        cmocka_unit_test(test_gauss_window_full_and_half),
        cmocka_unit_test(test_gauss_window_golden),
        cmocka_unit_test(test_gauss_window_outside),
        cmocka_unit_test(test_gauss_window_random_vs_model_and_ref),
        cmocka_unit_test(test_gauss_window_bad_input),
        cmocka_unit_test(test_gauss_sep_vs_model_and_ref),
        cmocka_unit_test(test_gauss_sep_asymmetric_taps),
        cmocka_unit_test(test_gauss_sep_constant_and_impulse),
        cmocka_unit_test(test_gauss_sep_bad_input),
        cmocka_unit_test(test_gauss_no_heap),
        cmocka_unit_test(test_gauss_golden_hashes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
