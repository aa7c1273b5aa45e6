/* test_sad_stereo.c - k_sad_stereo_u8 (SAD block-matching stereo) and
 * k_gray_u8 (RGB to grey), portable: also cross-built and run under qemu.
 * Every case runs the best path this build and CPU offer (one context made
 * at setup); tests/test_sad_stereo_paths.c compares the paths.
 *
 * Scenes are synthesised with integer arithmetic only (a lowbias32 hash), so
 * every target sees the same bytes:
 *   - "walk" texture: each row is the same grey profile whose central
 *     difference g(x) = I(x+1) - I(x-1) is a +-1 random walk in [-6, 6], so
 *     the prefiltered image is P = 4 g + cap (never clipped) and
 *     |P(x+1) - P(x)| = 4 everywhere: for an exact integer shift the costs
 *     one disparity either side of the true one are equal and the parabola's
 *     vertex is exactly on it.  Golden value: exactly 16 d.
 *   - "noise" texture: independent hashed grey levels per pixel.
 *   - "smooth" texture: Catmull-Rom interpolation of hashed knots every
 *     4 px, sampled at sub-pixel offsets for the sub-pixel test.
 * Two-band scene: a background band (disparity 6) on the left half, a nearer
 * band (disparity 17) on the right half that occludes part of the background
 * in the right view, which the left-right check must remove.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "k_gray_u8.h"
#include "k_sad_stereo_u8.h"
#include "lrv_heap_guard.h"
#include "lrv_test_stereo.h"

#define MAX_W 320
#define MAX_H 128
#define MAX_N (MAX_W * MAX_H)

static uint8_t L[MAX_N], R[MAX_N];
static int16_t out[MAX_N], out2[MAX_N];
static uint8_t scratch[K_SAD_STEREO_U8_BUFFER_SIZE(MAX_W, MAX_H, 128, 21)];
static k_ctx_t ctx;                        /* over scratch, made by setup() */

static k_dims_t dims(int w, int h)
{
    k_dims_t d;
    d.w = w;
    d.h = h;
    return d;
}

/* ---- scenes ------------------------------------------------------------------ */

/* One walk profile f[0..n-1] (see the top of the file); seed picks it. */
static void walk_profile(uint8_t *f, int n, uint32_t seed)
{
    int x, g = 0, e = 128, o = 128;   /* g = f(x+1) - f(x-1); even/odd running levels */
    f[0] = 128;
    f[1] = 128;
    for (x = 1; x + 1 < n; x++) {
        uint32_t hsh = lrv_test_hash32(seed * 2654435761u + (uint32_t)x);
        int prev = (x + 1) % 2 ? o : e;              /* f(x-1), same parity as x+1 */
        int up = (hsh & 1u) != 0;
        if (prev > 170) up = 0;                      /* steer the level back */
        if (prev < 86) up = 1;
        if (g >= 6) up = 0;
        if (g <= -6) up = 1;
        g += up ? 1 : -1;
        f[x + 1] = (uint8_t)(prev + g);
        if ((x + 1) % 2) o = f[x + 1];
        else e = f[x + 1];
    }
}

/* Grey level of world column u (any int) of texture t at row y. */
static uint8_t walk_at(const uint8_t *prof, int u)
{
    return prof[u];
}

/* Two bands: background x < w/2 at disparity DA, foreground x >= w/2 at DB.
 * kind 0: walk textures, 1: noise textures. */
#define DA 6
#define DB 17
static uint8_t prof_a[MAX_W + 64], prof_b[MAX_W + 64];

static void two_band_scene(int w, int h, int kind)
{
    int x, y, half = w / 2;
    walk_profile(prof_a, w + 64, 11);
    walk_profile(prof_b, w + 64, 29);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int xb = x + DB, xa = x + DA;
            L[y * w + x] = x < half ? (kind ? lrv_test_stereo_noise(1, x, y) : walk_at(prof_a, x))
                                    : (kind ? lrv_test_stereo_noise(2, x, y) : walk_at(prof_b, x));
            R[y * w + x] = xb >= half ? (kind ? lrv_test_stereo_noise(2, xb, y) : walk_at(prof_b, xb))
                                      : (kind ? lrv_test_stereo_noise(1, xa, y) : walk_at(prof_a, xa));
        }
}

static void run_ok(const k_sad_stereo_params_t *p, int w, int h)
{
    lrv_heap_guard_arm();
    assert_int_equal(k_sad_stereo_u8(&ctx, p, dims(w, h), L, R, out), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

/* ---- golden: exact integer disparities ------------------------------------------- */

/* Walk texture, exact shifts: every pixel whose window (and the windows one
 * disparity either side) lies in one band's clean part gets exactly 16 d.
 * Clean part, for w = 160, block 9 (r = 4), 32 disparities: the background
 * x in 35 (= first full-range column) .. 62 (its right windows at d+-1 stay
 * left of right-view column 62, whose prefilter sees the foreground), the
 * foreground x in 86 .. 154 (its right windows stay right of column 63; its
 * own window stays off the image's last column, whose prefilter is 0). */
static void test_sad_stereo_golden_exact(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = 160, h = 40;
    int x, y, checked = 0;
    (void)state;
    two_band_scene(w, h, 0);
    run_ok(&p, w, h);
    for (y = 4; y < h - 4; y++) {
        for (x = 35; x <= 62; x++, checked++)
            if (out[y * w + x] != 16 * DA)
                fail_msg("background (%d,%d): %d, want %d", x, y, out[y * w + x], 16 * DA);
        for (x = 86; x <= 154; x++, checked++)
            if (out[y * w + x] != 16 * DB)
                fail_msg("foreground (%d,%d): %d, want %d", x, y, out[y * w + x], 16 * DB);
    }
    assert_int_equal(checked, 32 * (28 + 69));
}

/* Borders: rows above/below the window, columns without the full range and
 * right of the last window are invalid, whatever the image. */
static void test_sad_stereo_borders_invalid(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = 160, h = 40;
    int x, y, valid_inside = 0;
    (void)state;
    two_band_scene(w, h, 1);
    run_ok(&p, w, h);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int inside = y >= 4 && y < h - 4 && x >= 31 + 4 && x < w - 4;
            if (!inside && out[y * w + x] != K_DISP_INVALID)
                fail_msg("border (%d,%d) is %d", x, y, out[y * w + x]);
            valid_inside += inside && out[y * w + x] >= 0;
        }
    assert_true(valid_inside > (h - 8) * (w - 39) * 8 / 10);
}

/* x's 9-wide window lies inside one band of the left view */
static int pure(int x, int w)
{
    return x + 4 < w / 2 || x - 4 >= w / 2;
}

/* Noise texture, exact shifts, both bands: the integer part is exact away
 * from the band edge, and with the left-right check no valid pixel whose
 * window lies in one band is off by more than 1 px, the background pixels
 * hidden behind the foreground in the right view included; without the
 * check many of those get a wrong disparity. */
static void test_sad_stereo_noise_and_lr(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = 160, h = 40;
    int x, y, gross_on = 0, gross_off = 0, gross_spk = 0, occl_valid = 0, occl = 0;
    (void)state;
    p.speckle_size = 0;   /* the left-right check alone; the speckle filter last */
    two_band_scene(w, h, 1);
    run_ok(&p, w, h);
    for (y = 4; y < h - 4; y++)
        for (x = 35; x < w - 4; x++) {
            int16_t v = out[y * w + x];
            int truth = x < w / 2 ? DA : DB;
            int clean = (x <= 62) || (x >= 86 && x <= 154);
            /* background pixels whose match is hidden behind the foreground */
            int hidden = x >= w / 2 - (DB - DA) && x < w / 2;
            if (clean && (v < 0 || (v + 8) / 16 != truth))
                fail_msg("(%d,%d): %d, want about %d", x, y, v, 16 * truth);
            /* (pixels whose window straddles the band edge are left out: they
             * may take the nearer band's disparity, in both views alike) */
            if (v >= 0 && pure(x, w) && (v > 16 * truth + 16 || v < 16 * truth - 16))
                gross_on++;
            occl += hidden;
            occl_valid += hidden && v >= 0;
        }
    assert_int_equal(gross_on, 0);
    assert_true(occl_valid * 4 < occl);            /* most hidden pixels removed */
    /* the same without the left-right check keeps wrong matches there */
    p.lr_max_diff = -1;
    run_ok(&p, w, h);
    for (y = 4; y < h - 4; y++)
        for (x = 35; x < w - 4; x++) {
            int16_t v = out[y * w + x];
            int truth = x < w / 2 ? DA : DB;
            if (v >= 0 && pure(x, w) && (v > 16 * truth + 16 || v < 16 * truth - 16))
                gross_off++;
        }
    /* without the check, the default speckle filter removes most of those */
    p.speckle_size = K_SAD_STEREO_SPECKLE_SIZE_DEFAULT(32);
    run_ok(&p, w, h);
    for (y = 4; y < h - 4; y++)
        for (x = 35; x < w - 4; x++) {
            int16_t v = out[y * w + x];
            int truth = x < w / 2 ? DA : DB;
            if (v >= 0 && pure(x, w) && (v > 16 * truth + 16 || v < 16 * truth - 16))
                gross_spk++;
        }
    print_message("# gross errors: %d with the left-right check, %d without, %d without but with the speckle "
                  "filter; %d of %d hidden pixels valid\n", gross_on, gross_off, gross_spk, occl_valid, occl);
    assert_true(gross_off >= 20);
    assert_true(gross_spk * 4 < gross_off);
}

/* A flat patch in the middle of a textured image is invalid by the texture
 * threshold; with the threshold at 0 the uniqueness test still rejects it
 * (every disparity costs the same). */
static void test_sad_stereo_textureless_patch(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = 160, h = 40;
    int x, y;
    (void)state;
    two_band_scene(w, h, 1);
    for (y = 10; y < 30; y++)
        for (x = 0; x < w; x++)
            if (x >= 40 && x < 120) {
                L[y * w + x] = 90;
                R[y * w + x] = 90;
            }
    run_ok(&p, w, h);
    /* the prefilter is 0 on rows 11..28, columns 41..118: pixels whose
     * window is inside that in the left view */
    for (y = 15; y <= 24; y++)
        for (x = 45; x <= 114; x++)
            if (out[y * w + x] != K_DISP_INVALID)
                fail_msg("flat (%d,%d): %d", x, y, out[y * w + x]);
    p.texture_threshold = 0;
    run_ok(&p, w, h);
    /* ... and in the right view at every disparity (x - 31 - 4 >= 41) */
    for (y = 15; y <= 24; y++)
        for (x = 76; x <= 114; x++)
            if (out[y * w + x] != K_DISP_INVALID)
                fail_msg("flat, no texture test (%d,%d): %d", x, y, out[y * w + x]);
}

/* A texture with period 8 px is ambiguous (costs repeat every 8 disparities):
 * the uniqueness test rejects it; switched off, pixels get a disparity. */
static void test_sad_stereo_uniqueness(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = 160, h = 40;
    int x, y, valid = 0;
    (void)state;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            L[y * w + x] = lrv_test_stereo_noise(7, x % 8, y);
            R[y * w + x] = lrv_test_stereo_noise(7, (x + 5) % 8, y);
        }
    run_ok(&p, w, h);
    for (x = 0; x < w * h; x++)
        valid += out[x] >= 0;
    assert_int_equal(valid, 0);
    p.uniqueness_pct = -1;
    p.lr_max_diff = -1;
    run_ok(&p, w, h);
    for (y = 4, valid = 0; y < h - 4; y++)
        for (x = 35; x < w - 4; x++)
            valid += out[y * w + x] >= 0 && (out[y * w + x] + 8) / 16 == 5;
    /* every pixel picks the first of the equal minima (5, 13, 21, 29): 5 */
    assert_int_equal(valid, (h - 8) * (w - 39));
}

/* ---- sub-pixel ------------------------------------------------------------------- */

/* Catmull-Rom interpolation of hashed knots every 4 px, at u / 16 px. */
static double smooth_at(int u16, int y)
{
    int k = (u16 >= 0 ? u16 : u16 - 63) / 64;     /* knot index (floor) */
    double t = (double)(u16 - 64 * k) / 64.0, v[4];
    int i;
    for (i = 0; i < 4; i++)
        v[i] = (double)lrv_test_stereo_noise(9, k - 1 + i, y);
    return 0.5 * (2.0 * v[1] + (-v[0] + v[2]) * t + (2.0 * v[0] - 5.0 * v[1] + 4.0 * v[2] - v[3]) * t * t +
                  (-v[0] + 3.0 * v[1] - 3.0 * v[2] + v[3]) * t * t * t);
}

static uint8_t u8_round(double v)
{
    return v <= 0.0 ? 0 : v >= 255.0 ? 255 : (uint8_t)(v + 0.5);
}

/* A smooth texture shifted by 10 + f px, f in sixteenths: the mean estimate
 * is within 0.1 px of the truth and 95% of the pixels within 0.25 px. */
static void test_sad_stereo_subpixel(void **state)
{
    static const int fr[] = { 0, 4, 8, 12, 2, 14 };
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = 160, h = 40;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof fr / sizeof fr[0]; k++) {
        const int want = 16 * 10 + fr[k];
        int x, y, n = 0, within = 0;
        long sum = 0;
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                L[y * w + x] = u8_round(smooth_at(16 * x, y));
                R[y * w + x] = u8_round(smooth_at(16 * x + want, y));
            }
        run_ok(&p, w, h);
        for (y = 4; y < h - 4; y++)
            for (x = 35; x < w - 4; x++) {
                int v = out[y * w + x];
                if (v < 0)
                    continue;
                n++;
                sum += v - want;
                within += v - want <= 4 && v - want >= -4;
            }
        print_message("# shift %d/16: %d valid, mean error %+.3f px, %.1f%% within 0.25 px\n", want, n,
                      (double)sum / (16.0 * n), 100.0 * within / n);
        assert_true(n > (h - 8) * (w - 39) * 9 / 10);
        assert_true(labs(sum) * 10 <= 16L * n);
        assert_true(within * 100 >= 95 * n);
    }
}

/* ---- the float twin ---------------------------------------------------------------- */

static void random_scene(int w, int h, uint32_t seed, int maxd)
{
    lrv_test_stereo_scene(L, R, w, h, seed, maxd);
}

/* The float twin sums every window directly; its output equals the
 * kernel's exactly (bound 0: see k_sad_stereo_u8.h). */
static void test_sad_stereo_ref_agrees(void **state)
{
    uint32_t it;
    (void)state;
    for (it = 0; it < 6; it++) {
        k_sad_stereo_params_t p;
        int w, h, i, valid = 0;
        lrv_test_stereo_params(&p, 1000u + it);
        p.num_disp = 16 * (1 + (int)(it % 2u));
        w = p.num_disp + p.block + 20 + (int)(it * 7u);
        h = p.block + 6;
        random_scene(w, h, 500u + it, p.num_disp);
        assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(w, h), L, R, out), LRV_OK);
        assert_int_equal(k_sad_stereo_u8_ref(&ctx, &p, dims(w, h), L, R, out2), LRV_OK);
        for (i = 0; i < w * h; i++) {
            valid += out[i] >= 0;
            if (out[i] != out2[i])
                fail_msg("it %u pixel (%d,%d): kernel %d, ref %d", it, i % w, i / w, out[i], out2[i]);
        }
        assert_true(valid > 0);
    }
}

/* ---- bad input --------------------------------------------------------------------- */

/* One status per kind of fault, in the order ARG, SIZE, RANGE (these three
 * cases); the map is never written by a failing call. */
#define BAD_W 160
#define BAD_H 40

/* The map was not written. */
static void assert_out_untouched(void)
{
    assert_int_equal((uint16_t)out[0], 0x5a5a);
    assert_int_equal((uint16_t)out[BAD_W * BAD_H - 1], 0x5a5a);
}

/* LRV_ERR_ARG: NULL pointers, then overlapping buffers; left and right may
 * be one image. */
static void test_sad_stereo_bad_args_arg(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = BAD_W, h = BAD_H;
    const k_dims_t d = dims(w, h);
    const size_t need = k_sad_stereo_u8_get_buffer_size(&p, d);
    k_ctx_t c = ctx;
    (void)state;
    assert_int_equal(need, K_SAD_STEREO_U8_BUFFER_SIZE(160, 40, 32, 9));
    assert_true(need > 0 && need <= sizeof scratch);
    memset(out, 0x5a, sizeof out);
    assert_int_equal(k_sad_stereo_u8(NULL, &p, d, L, R, out), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8(&ctx, NULL, d, L, R, out), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, d, NULL, R, out), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, d, L, NULL, out), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, d, L, R, NULL), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8_ref(&ctx, &p, d, L, R, NULL), LRV_ERR_ARG);
    c.buf = NULL;
    assert_int_equal(k_sad_stereo_u8(&c, &p, d, L, R, out), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, d, L, R, (int16_t *)(void *)(R + 8)), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, d, (const uint8_t *)(out + w * h - 1), R, out), LRV_ERR_ARG);
    c = ctx;
    c.buf = out + 16;
    c.size = need;
    assert_int_equal(k_sad_stereo_u8(&c, &p, d, L, R, out), LRV_ERR_ARG);
    c.buf = L + w * h - 1;
    assert_int_equal(k_sad_stereo_u8(&c, &p, d, L, R, out), LRV_ERR_ARG);
    assert_int_equal(k_sad_stereo_u8_ref(&c, &p, d, L, R, out), LRV_ERR_ARG);
    assert_out_untouched();
    two_band_scene(w, h, 1);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, d, L, L, out2), LRV_OK);
}

/* LRV_ERR_SIZE: dimensions, then the scratch; the smallest legal size. */
static void test_sad_stereo_bad_args_size(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9);
    const int w = BAD_W, h = BAD_H;
    const k_dims_t d = dims(w, h);
    const size_t need = k_sad_stereo_u8_get_buffer_size(&p, d);
    k_ctx_t c = ctx;
    (void)state;
    memset(out, 0x5a, sizeof out);
    c.size = need - 1;
    assert_int_equal(k_sad_stereo_u8(&c, &p, d, L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(32 + 9, h), L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(0, h), L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(-5, h), L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(w, 9), L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(w, 0), L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(K_SAD_STEREO_MAX_DIM + 1, h), L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8_ref(&c, &p, d, L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8_get_buffer_size(&p, dims(32 + 9, h)), 0);
    assert_int_equal(k_sad_stereo_u8_get_buffer_size(&p, dims(K_SAD_STEREO_MAX_DIM + 1, h)), 0);
    assert_int_equal(k_sad_stereo_u8_get_buffer_size(NULL, d), 0);
    assert_out_untouched();
    /* the smallest legal width: two output columns, in exactly its scratch */
    two_band_scene(32 + 9 + 1, h, 1);
    c.size = k_sad_stereo_u8_get_buffer_size(&p, dims(32 + 9 + 1, h));
    assert_int_equal(k_sad_stereo_u8(&c, &p, dims(32 + 9 + 1, h), L, R, out2), LRV_OK);
}

/* LRV_ERR_RANGE: the path, then every parameter; several faults give the
 * first kind in the order ARG, SIZE, RANGE. */
static void test_sad_stereo_bad_args_range(void **state)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(32, 9), q;
    const int w = BAD_W, h = BAD_H;
    const k_dims_t d = dims(w, h);
    const size_t need = k_sad_stereo_u8_get_buffer_size(&p, d);
    k_ctx_t c = ctx;
    (void)state;
    memset(out, 0x5a, sizeof out);
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_sad_stereo_u8(&c, &p, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.num_disp = 24;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    assert_int_equal(k_sad_stereo_u8_get_buffer_size(&q, d), 0);
    q = p; q.num_disp = 0;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.num_disp = 144;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.block = 8;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.block = 3;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.block = 23;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.prefilter_cap = 0;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.prefilter_cap = 64;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.texture_threshold = -1;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.uniqueness_pct = 1001;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.lr_max_diff = 32;
    assert_int_equal(k_sad_stereo_u8_ref(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.speckle_size = -1;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    assert_int_equal(k_sad_stereo_u8_get_buffer_size(&q, d), 0);
    q = p; q.speckle_size = K_SPECKLE_MAX_SIZE + 1;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.speckle_size = 10; q.speckle_diff_q11_4 = -1;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    q = p; q.speckle_size = 10; q.speckle_diff_q11_4 = 65536;
    assert_int_equal(k_sad_stereo_u8_ref(&ctx, &q, d, L, R, out), LRV_ERR_RANGE);
    /* several faults: the first kind in the order ARG, SIZE, RANGE wins */
    q = p; q.num_disp = 24;
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, dims(0, h), L, R, out), LRV_ERR_SIZE);
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, dims(0, h), NULL, R, out), LRV_ERR_ARG);
    c = ctx;
    c.size = need - 1;
    assert_int_equal(k_sad_stereo_u8(&c, &p, dims(32 + 9, h), L, R, out), LRV_ERR_SIZE);
    assert_out_untouched();
}

/* Step 8: the kernel with the speckle filter on is the kernel with it off
 * followed by k_speckle_s16 with the same size and tolerance (on every path:
 * test_sad_stereo_paths.c), and so is the float twin; the scratch it needs
 * is the larger of the matching's and the filter's, and with the filter off
 * only the matching's. */
static void test_sad_stereo_speckle_step(void **state)
{
    static uint8_t sp_scratch[K_SPECKLE_S16_BUFFER_SIZE(MAX_W, MAX_H)];
    k_sad_stereo_params_t p = { 64, 9, 31, 10, 5, 1, 0, 0 }, q;
    k_speckle_params_t sp = { 40, 16 };
    const int w = 320, h = 120, n = w * h;
    int i, removed = 0, kept = 0;
    size_t off, on;
    k_ctx_t sc, c = ctx;
    (void)state;
    assert_int_equal(k_ctx_init(&sc, sp_scratch, sizeof sp_scratch), LRV_OK);
    random_scene(w, h, 2024u, 48);
    run_ok(&p, w, h);
    assert_int_equal(k_speckle_s16(&sc, &sp, dims(w, h), out), LRV_OK);
    q = p;
    q.speckle_size = sp.max_size;
    q.speckle_diff_q11_4 = sp.max_diff_q11_4;
    memset(out2, 0x55, sizeof out2);
    lrv_heap_guard_arm();
    assert_int_equal(k_sad_stereo_u8(&ctx, &q, dims(w, h), L, R, out2), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_memory_equal(out, out2, (size_t)n * sizeof out[0]);
    assert_int_equal(k_sad_stereo_u8_ref(&ctx, &q, dims(w, h), L, R, out2), LRV_OK);
    assert_memory_equal(out, out2, (size_t)n * sizeof out[0]);
    /* the filter did something and kept most */
    assert_int_equal(k_sad_stereo_u8(&ctx, &p, dims(w, h), L, R, out2), LRV_OK);
    for (i = 0; i < n; i++) {
        removed += out2[i] >= 0 && out[i] < 0;
        kept += out[i] >= 0;
        assert_true(out[i] == out2[i] || out[i] == K_DISP_INVALID);
    }
    print_message("# speckle 40/16 px: %d of %d valid pixels removed\n", removed, removed + kept);
    assert_true(removed > 0 && kept > 5 * removed);
    /* scratch */
    off = k_sad_stereo_u8_get_buffer_size(&p, dims(w, h));
    on = k_sad_stereo_u8_get_buffer_size(&q, dims(w, h));
    assert_int_equal(off, K_SAD_STEREO__MATCH_BYTES(w, 64, 9));
    assert_int_equal(on, K_SPECKLE_S16_BUFFER_SIZE(w, h) > off ? K_SPECKLE_S16_BUFFER_SIZE(w, h) : off);
    assert_int_equal(on, K_SAD_STEREO_U8_BUFFER_SIZE(w, h, 64, 9));
    c.size = off;
    assert_int_equal(k_sad_stereo_u8(&c, &p, dims(w, h), L, R, out2), LRV_OK);
    c.size = on;
    assert_int_equal(k_sad_stereo_u8(&c, &q, dims(w, h), L, R, out2), LRV_OK);
    c.size = on - 1;
    assert_int_equal(k_sad_stereo_u8(&c, &q, dims(w, h), L, R, out2), LRV_ERR_SIZE);
    assert_int_equal(K_SAD_STEREO_U8_BUFFER_SIZE(512, 384, 64, 9), 212996u);
    assert_int_equal(K_SAD_STEREO__MATCH_BYTES(512, 64, 9), 139584u);
    assert_int_equal(K_SAD_STEREO_U8_BUFFER_SIZE(160, 120, 32, 9), 35588u);
    assert_int_equal(K_SAD_STEREO__MATCH_BYTES(160, 32, 9), 25408u);
}

/* Black, saturated and flat grey pairs: LRV_OK and nothing valid. */
static void test_sad_stereo_flat_images(void **state)
{
    static const uint8_t levels[] = { 0, 255, 128 };
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(64, 9);
    const int w = 200, h = 30;
    size_t k;
    int i;
    (void)state;
    for (k = 0; k < sizeof levels; k++) {
        memset(L, levels[k], (size_t)w * h);
        memset(R, levels[k], (size_t)w * h);
        run_ok(&p, w, h);
        for (i = 0; i < w * h; i++)
            if (out[i] != K_DISP_INVALID)
                fail_msg("level %u pixel %d: %d", levels[k], i, out[i]);
        /* left flat, right textured: still nothing */
        random_scene(w, h, 3, 64);
        memset(L, levels[k], (size_t)w * h);
        run_ok(&p, w, h);
        for (i = 0; i < w * h; i++)
            assert_int_equal(out[i], K_DISP_INVALID);
    }
}

/* ---- golden hash --------------------------------------------------------------------- */

/* A fixed pseudo-random 320x120 scene (noise texture, blocky disparities up
 * to 47, flat spots), 64 disparities, block 9, cap 31, texture 10,
 * uniqueness 10 %, left-right tolerance 1 (fixed here, not the defaults, so
 * that retuning them does not move the hash): the output's FNV-1a hash is
 * the same on x86-64, aarch64 and i686. */
#define GOLDEN_HASH 0x165600abu
static void test_sad_stereo_golden_hash(void **state)
{
    k_sad_stereo_params_t p = { 64, 9, 31, 10, 10, 1, 0, 0 };
    const int w = 320, h = 120;
    uint32_t hsh;
    int i, valid = 0;
    (void)state;
    random_scene(w, h, 2024u, 48);
    run_ok(&p, w, h);
    hsh = lrv_test_stereo_hash(out, w, h);
    for (i = 0; i < w * h; i++)
        valid += out[i] >= 0;
    print_message("# golden scene: %d valid pixels, hash 0x%08x\n", valid, hsh);
    assert_int_equal(hsh, GOLDEN_HASH);
}

/* The same scene and parameters with the speckle filter on (50 px, 1 px =
 * 16 in Q12.4, fixed here too): a second hash, the same on every target. */
#define GOLDEN_HASH_SPECKLE 0x7a2036c0u
static void test_sad_stereo_golden_hash_speckle(void **state)
{
    k_sad_stereo_params_t p = { 64, 9, 31, 10, 10, 1, 50, 16 };
    const int w = 320, h = 120;
    uint32_t hsh;
    int i, valid = 0;
    (void)state;
    random_scene(w, h, 2024u, 48);
    run_ok(&p, w, h);
    hsh = lrv_test_stereo_hash(out, w, h);
    for (i = 0; i < w * h; i++)
        valid += out[i] >= 0;
    print_message("# golden scene, speckle 50/16: %d valid pixels, hash 0x%08x\n", valid, hsh);
    assert_int_equal(hsh, GOLDEN_HASH_SPECKLE);
}

/* ---- k_gray_u8 ----------------------------------------------------------------------- */

/* Q15 weights 9798, 19235, 3735 (sum 32768) with +16384 >> 15: OpenCV 4's
 * RGB2GRAY.  Known values: R, G, B alone at 255 give 76, 150, 29 (OpenCV's
 * figures); every grey stays itself; the formula on hashed pixels, and
 * within 1 of the float weights. */
static void test_gray_weights(void **state)
{
    uint8_t rgb[3 * 256], g[256];
    int i;
    (void)state;
    assert_int_equal(K_GRAY_R_UQ0_15 + K_GRAY_G_UQ0_15 + K_GRAY_B_UQ0_15, 32768);
    rgb[0] = 255; rgb[1] = 0; rgb[2] = 0;
    rgb[3] = 0; rgb[4] = 255; rgb[5] = 0;
    rgb[6] = 0; rgb[7] = 0; rgb[8] = 255;
    rgb[9] = 255; rgb[10] = 255; rgb[11] = 255;
    rgb[12] = 0; rgb[13] = 0; rgb[14] = 0;
    rgb[15] = 10; rgb[16] = 200; rgb[17] = 30;
    assert_int_equal(k_gray_u8((k_dims_t){ 6, 1 }, rgb, g), LRV_OK);
    assert_int_equal(g[0], 76);
    assert_int_equal(g[1], 150);
    assert_int_equal(g[2], 29);
    assert_int_equal(g[3], 255);
    assert_int_equal(g[4], 0);
    /* (10*9798 + 200*19235 + 30*3735 + 16384) >> 15 = 4073414 >> 15 = 124 */
    assert_int_equal(g[5], 124);
    for (i = 0; i < 256; i++)
        rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = (uint8_t)i;
    assert_int_equal(k_gray_u8((k_dims_t){ 16, 16 }, rgb, g), LRV_OK);
    for (i = 0; i < 256; i++)
        assert_int_equal(g[i], i);
    /* against the formula on hashed pixels, and against the float weights
     * (never more than 1 apart) */
    for (i = 0; i < 256; i++) {
        uint32_t hsh = lrv_test_hash32((uint32_t)i);
        rgb[3 * i] = (uint8_t)hsh;
        rgb[3 * i + 1] = (uint8_t)(hsh >> 8);
        rgb[3 * i + 2] = (uint8_t)(hsh >> 16);
    }
    assert_int_equal(k_gray_u8((k_dims_t){ 256, 1 }, rgb, g), LRV_OK);
    for (i = 0; i < 256; i++) {
        uint32_t want = ((uint32_t)rgb[3 * i] * 9798u + (uint32_t)rgb[3 * i + 1] * 19235u +
                         (uint32_t)rgb[3 * i + 2] * 3735u + 16384u) >> 15;
        double f = 0.299 * rgb[3 * i] + 0.587 * rgb[3 * i + 1] + 0.114 * rgb[3 * i + 2];
        assert_int_equal(g[i], want);
        assert_true(g[i] - f < 1.0 && f - g[i] < 1.0);
    }
}

static void test_gray_bad_args(void **state)
{
    uint8_t rgb[3] = { 1, 2, 3 }, g[1] = { 7 };
    (void)state;
    assert_int_equal(k_gray_u8((k_dims_t){ 1, 1 }, NULL, g), LRV_ERR_ARG);
    assert_int_equal(k_gray_u8((k_dims_t){ 1, 1 }, rgb, NULL), LRV_ERR_ARG);
    assert_int_equal(k_gray_u8((k_dims_t){ 0, 1 }, rgb, g), LRV_ERR_SIZE);
    assert_int_equal(k_gray_u8((k_dims_t){ 1, -1 }, rgb, g), LRV_ERR_SIZE);
    assert_int_equal(k_gray_u8((k_dims_t){ K_GRAY_MAX_DIM + 1, 1 }, rgb, g), LRV_ERR_SIZE);
    assert_int_equal(g[0], 7);
}

/* One context for the whole suite: the best path here, over scratch. */
static int setup(void **state)
{
    (void)state;
    return k_ctx_init(&ctx, scratch, sizeof scratch) == LRV_OK ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sad_stereo_golden_exact),
        cmocka_unit_test(test_sad_stereo_borders_invalid),
        cmocka_unit_test(test_sad_stereo_noise_and_lr),
        cmocka_unit_test(test_sad_stereo_textureless_patch),
        cmocka_unit_test(test_sad_stereo_uniqueness),
        cmocka_unit_test(test_sad_stereo_subpixel),
        cmocka_unit_test(test_sad_stereo_ref_agrees),
        cmocka_unit_test(test_sad_stereo_bad_args_arg),
        cmocka_unit_test(test_sad_stereo_bad_args_size),
        cmocka_unit_test(test_sad_stereo_bad_args_range),
        cmocka_unit_test(test_sad_stereo_flat_images),
        cmocka_unit_test(test_sad_stereo_golden_hash),
        cmocka_unit_test(test_sad_stereo_golden_hash_speckle),
        cmocka_unit_test(test_sad_stereo_speckle_step),
        cmocka_unit_test(test_gray_weights),
        cmocka_unit_test(test_gray_bad_args),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
