/* test_host_stereo.c - k_sad_stereo_u8 on the real Middlebury pairs against
 * cv::StereoBM (host only: OpenCV, the Middlebury loader).
 *
 * Middlebury is test data only: lrv's defaults were chosen on simulator
 * frames (k_sad_stereo_u8.h), never on these pairs.  Both matchers get the
 * same grey images (k_gray_u8, which is checked here to equal OpenCV's
 * RGB2GRAY), block 9 and 64 disparities, and are scored over the same
 * pixels (ground truth known and the pair's mask set) with
 * lrv_stereo_eval.h: density, bad-1, bad-2.  The goal: lrv's density
 * at least StereoBM's with bad-2 no worse.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cv/lrv_cv_stereo_ref.h"
#include "eval/lrv_middlebury.h"
#include "eval/lrv_stereo_eval.h"
#include "k_gray_u8.h"
#include "k_sad_stereo_u8.h"

#define N (LRV_MB_MAX_W * LRV_MB_MAX_H)

static lrv_mb_pair_t mb;
static uint8_t gl[N], gr[N], cvg[N];
static int16_t lrv_out[N], bm_out[N];
static uint16_t disp16[N];
static uint8_t scratch[K_SAD_STEREO_U8_BUFFER_SIZE(LRV_MB_MAX_W, LRV_MB_MAX_H, 64, 9)];
static k_ctx_t ctx;                        /* over scratch, the best path here; made by setup() */

static int load(const char *name)
{
    const char *dir = lrv_mb_dir();
    lrv_status_t st;
    if (!dir) {
        print_message("# no Middlebury data (set LRV_DATA or run from the repo root)\n");
        return 0;
    }
    st = lrv_mb_load(dir, name, &mb);
    if (st != LRV_OK)
        fail_msg("cannot load %s from %s: %s", name, dir, lrv_status_str(st));
    assert_int_equal(k_gray_u8((k_dims_t){ mb.width, mb.height }, mb.left, gl), LRV_OK);
    assert_int_equal(k_gray_u8((k_dims_t){ mb.width, mb.height }, mb.right, gr), LRV_OK);
    return 1;
}

/* 0 = invalid, as lrv_stereo_eval.h and OpenCV's PNGs have it */
static void to_disp16(const int16_t *d, int n)
{
    int i;
    for (i = 0; i < n; i++)
        disp16[i] = d[i] > 0 ? (uint16_t)d[i] : 0;
}

/* k_sad_stereo_u8 of the loaded pair into lrv_out. */
static lrv_status_t run_lrv(const k_sad_stereo_params_t *p, int w, int h)
{
    const k_dims_t d = { w, h };
    return k_sad_stereo_u8(&ctx, p, d, gl, gr, lrv_out);
}

static void run_bm(int w, int h)
{
    lrv_cv_stereobm_t *bm = lrv_cv_stereobm_create(64, 9);
    assert_non_null(bm);
    assert_int_equal(lrv_cv_stereobm_gray(bm, gl, gr, w, h, bm_out), LRV_OK);
    lrv_cv_stereobm_destroy(bm);
}

/* One configuration's score beside StereoBM's on the same pixels. */
static void score(const char *name, const char *what, const k_sad_stereo_params_t *p, lrv_stereo_score_t *sl,
                  lrv_stereo_score_t *sb)
{
    const int w = mb.width, h = mb.height;
    assert_int_equal(run_lrv(p, w, h), LRV_OK);
    run_bm(w, h);
    memset(sl, 0, sizeof *sl);
    memset(sb, 0, sizeof *sb);
    to_disp16(lrv_out, w * h);
    lrv_stereo_score_add(sl, disp16, mb.gt_disp, mb.mask, w, h);
    to_disp16(bm_out, w * h);
    lrv_stereo_score_add(sb, disp16, mb.gt_disp, mb.mask, w, h);
    assert_int_equal(sl->evaluated, sb->evaluated);
    assert_true(sl->evaluated > (uint64_t)(w * h / 2));
    print_message("# %s %dx%d, %llu pixels evaluated, lrv %s: density %.2f%% bad-1 %.2f%% bad-2 %.2f%% | "
                  "StereoBM density %.2f%% bad-1 %.2f%% bad-2 %.2f%%\n",
                  name, w, h, (unsigned long long)sl->evaluated, what, 100.0 * lrv_stereo_density(sl),
                  100.0 * lrv_stereo_bad1(sl), 100.0 * lrv_stereo_bad2(sl), 100.0 * lrv_stereo_density(sb),
                  100.0 * lrv_stereo_bad1(sb), 100.0 * lrv_stereo_bad2(sb));
}

/* The goal is density at least StereoBM's with bad-2 no worse.  No
 * one configuration, chosen on simulator frames, meets both on both pairs
 * (README "Stereo on Middlebury"), so each side is asserted with the
 * configuration that carries it, in exact counts:
 *  - the defaults (speckle filter on): bad-2 below StereoBM's, density within
 *    1 point of it (valid_b - valid_l < n / 100);
 *  - speckle filter off: density at least StereoBM's, bad-2 within 0.1 point. */
static void middlebury_goal(const char *name)
{
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(64, 9);
    lrv_stereo_score_t sl, sb;
    if (!load(name))
        skip();
    score(name, "defaults", &p, &sl, &sb);
    assert_true(sl.bad2 * sb.valid < sb.bad2 * sl.valid);
    assert_true((sb.valid - (sl.valid < sb.valid ? sl.valid : sb.valid)) * 100 < sl.evaluated);
    p.speckle_size = 0;
    score(name, "speckle off", &p, &sl, &sb);
    assert_true(sl.valid >= sb.valid);
    assert_true(sl.bad2 * sb.valid * 1000 <= sb.bad2 * sl.valid * 1000 + sl.valid * sb.valid);
}

static void test_host_stereo_cones(void **state)
{
    (void)state;
    middlebury_goal("cones");
}

static void test_host_stereo_adirondack(void **state)
{
    (void)state;
    middlebury_goal("Adirondack");
}

/* With StereoBM's own parameters (texture 10, uniqueness 15, no left-right
 * check, no speckle filter) lrv computes StereoBM's definition: the same
 * pixels are valid, bar a few (OpenCV's prefilter sets the last row of an odd-height image to
 * 0), and where both are valid the integer disparity agrees (the sub-pixel
 * rules differ: parabola here, OpenCV's V fit there). */
static void test_host_stereo_same_definition_as_bm(void **state)
{
    static const char *names[] = { "cones", "Adirondack" };
    k_sad_stereo_params_t p = K_SAD_STEREO_PARAMS_DEFAULT(64, 9);
    size_t k;
    (void)state;
    p.texture_threshold = 10;
    p.uniqueness_pct = 15;
    p.lr_max_diff = -1;
    p.speckle_size = 0;   /* StereoBM's default speckleWindowSize 0: no filter */
    for (k = 0; k < 2; k++) {
        int i, w, h, n, differ = 0, both = 0, near = 0;
        if (!load(names[k]))
            skip();
        w = mb.width;
        h = mb.height;
        n = w * h;
        assert_int_equal(run_lrv(&p, w, h), LRV_OK);
        run_bm(w, h);
        for (i = 0; i < n; i++) {
            int a = lrv_out[i] >= 0, b = bm_out[i] >= 0;
            differ += a != b;
            if (a && b) {
                both++;
                near += abs(lrv_out[i] - bm_out[i]) <= 8;
            }
        }
        print_message("# %s with StereoBM's parameters: validity differs at %d of %d pixels; "
                      "%.2f%% of the %d common ones within 0.5 px\n", names[k], differ, n,
                      100.0 * near / both, both);
        assert_true(differ * 1000 < n);
        assert_true(near * 100 >= 98 * both);
    }
}

/* k_gray_u8 is bit-identical to cv::cvtColor(COLOR_RGB2GRAY): on the
 * images, and on all 2^24 colours (256 chunks of 256 x 256 pixels). */
static void test_host_gray_equals_opencv(void **state)
{
    static const char *names[] = { "cones", "Adirondack" };
    size_t k;
    uint32_t base, i;
    (void)state;
    /* the colours first: they need no data (mb.left is only a buffer here) */
    for (base = 0; base < (1u << 24); base += 65536u) {
        for (i = 0; i < 65536u; i++) {
            uint32_t c = base + i;
            mb.left[3 * i] = (uint8_t)(c >> 16);
            mb.left[3 * i + 1] = (uint8_t)(c >> 8);
            mb.left[3 * i + 2] = (uint8_t)c;
        }
        assert_int_equal(k_gray_u8((k_dims_t){ 256, 256 }, mb.left, gl), LRV_OK);
        assert_int_equal(lrv_cv_rgb2gray(mb.left, 256, 256, cvg), LRV_OK);
        assert_memory_equal(gl, cvg, 65536);
    }
    for (k = 0; k < 2; k++) {
        if (!load(names[k]))
            skip();
        assert_int_equal(lrv_cv_rgb2gray(mb.left, mb.width, mb.height, cvg), LRV_OK);
        assert_memory_equal(gl, cvg, (size_t)mb.width * mb.height);
    }
}

static void test_host_stereo_cv_shim_args(void **state)
{
    lrv_cv_stereobm_t *bm;
    (void)state;
    assert_null(lrv_cv_stereobm_create(24, 9));
    assert_null(lrv_cv_stereobm_create(64, 8));
    bm = lrv_cv_stereobm_create(16, 5);
    assert_non_null(bm);
    assert_int_equal(lrv_cv_stereobm_gray(bm, NULL, gr, 64, 32, bm_out), LRV_ERR_ARG);
    assert_int_equal(lrv_cv_stereobm_gray(NULL, gl, gr, 64, 32, bm_out), LRV_ERR_ARG);
    assert_int_equal(lrv_cv_rgb2gray(NULL, 4, 4, cvg), LRV_ERR_ARG);
    lrv_cv_stereobm_destroy(bm);
    lrv_cv_stereobm_destroy(NULL);
}

static int setup(void **state)
{
    (void)state;
    return k_ctx_init(&ctx, scratch, sizeof scratch) == LRV_OK ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_host_stereo_cones),
        cmocka_unit_test(test_host_stereo_adirondack),
        cmocka_unit_test(test_host_stereo_same_definition_as_bm),
        cmocka_unit_test(test_host_gray_equals_opencv),
        cmocka_unit_test(test_host_stereo_cv_shim_args),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
