/* test_host_gauss.c - the Gaussian family against OpenCV (host only): the
 * k_gauss_taps_u16_ref weights against cv::getGaussianKernel, and
 * k_gauss_sep_u8 against cv::GaussianBlur (8-bit, BORDER_REPLICATE, same
 * size and sigma) on the real Middlebury left images converted to grey, both
 * measured against the double-precision blur as truth.
 *
 * OpenCV's 8-bit path quantizes its taps to Q8 (1/256) and keeps a Q8.8
 * intermediate; lrv's taps are UQ1.15.  So lrv should sit within 1 DN of the
 * truth everywhere and OpenCV within about 1-2 DN, and the two within 2 DN
 * of each other.  The figures are printed; the bounds below are asserted.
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

#include "cv/lrv_cv_blur_ref.h"
#include "cv/lrv_image_io.h"
#include "eval/lrv_middlebury.h"
#include "k_gauss_sep_u8.h"
#include "k_gauss_taps_u16.h"

#define MAXPX (LRV_MB_MAX_W * LRV_MB_MAX_H)

static uint8_t rgb[MAXPX * 3], grey[MAXPX], out_lrv[MAXPX], out_cv[MAXPX];
static double out_f[MAXPX];
static uint32_t scratch[(K_GAUSS_SEP_U8_BUFFER_SIZE(LRV_MB_MAX_W, LRV_MB_MAX_H, 255) + 3) / 4];

/* k_gauss_sep_u8 over the static scratch */
static lrv_status_t sep(const uint16_t *t, int n, int w, int h, const uint8_t *in, uint8_t *out)
{
    const k_gauss_sep_params_t p = { t, n };
    k_ctx_t kc;
    lrv_status_t st = k_ctx_init(&kc, scratch, sizeof scratch);
    return st != LRV_OK ? st : k_gauss_sep_u8(&kc, &p, (k_dims_t){ w, h }, in, out);
}

static void test_host_gauss_weights_vs_opencv(void **state)
{
    static const struct { int n; double sigma; } c[] = {
        { 3, 0.8 }, { 5, 1.0 }, { 7, 1.4 }, { 11, 0.0 }, { 13, 2.0 }, { 25, 4.1 }, { 25, 0.0 },
        { 31, 5.0 }, { 101, 20.0 }, { 255, 0.0 }, { 255, 40.0 },
    };
    double w[K_GAUSS_MAX_TAPS], wc[K_GAUSS_MAX_TAPS], worst = 0.0;
    size_t k;
    int i;
    (void)state;
    for (k = 0; k < sizeof c / sizeof c[0]; k++) {
        assert_int_equal(k_gauss_taps_u16_ref(c[k].n, (float)c[k].sigma, w), LRV_OK);
        assert_int_equal(lrv_cv_gaussian_kernel(c[k].n, c[k].sigma, wc), LRV_OK);
        for (i = 0; i < c[k].n; i++) {
            double e = fabs(w[i] - wc[i]);
            if (e > worst)
                worst = e;
        }
    }
    /* the only difference: sigma passes through float here (4.1f != 4.1).
     * (sigma <= 0 is compared only for n > 9: below that OpenCV 4.6
     * substitutes fixed tables, e.g. 0.234375 for the centre of n = 9.) */
    if (worst > 1e-7)
        fail_msg("weights differ from cv::getGaussianKernel by %.3g", worst);
    print_message("weights vs cv::getGaussianKernel: worst %.3g\n", worst);
}

static lrv_status_t load_grey(const char *name, int *w, int *h)
{
    char path[1200];
    const char *dir = lrv_mb_dir();
    lrv_status_t st;
    int i;
    if (!dir)
        return LRV_ERR_NOT_FOUND;
    snprintf(path, sizeof path, "%s/%s_left.png", dir, name);
    st = lrv_image_read_rgb8(path, rgb, sizeof rgb, w, h);
    if (st != LRV_OK)
        return st;
    /* BT.601 luma in Q8, rounded */
    for (i = 0; i < *w * *h; i++)
        grey[i] = (uint8_t)((77u * rgb[3 * i] + 150u * rgb[3 * i + 1] + 29u * rgb[3 * i + 2] + 128u) >> 8);
    return LRV_OK;
}

static void test_host_gauss_blur_vs_opencv(void **state)
{
    static const char *names[] = { "cones", "Adirondack" };
    static const struct { int n; float sigma; } c[] = {
        { 3, 0.8f }, { 5, 1.0f }, { 7, 1.5f }, { 13, 2.0f }, { 25, 4.1f }, { 31, 6.0f }, { 61, 12.0f },
    };
    size_t f, k;
    (void)state;
    if (!lrv_mb_dir()) {
        print_message("# no Middlebury data (set LRV_DATA or run from the repo root)\n");
        skip();
    }
    for (f = 0; f < 2; f++) {
        int w, h, i;
        lrv_status_t st = load_grey(names[f], &w, &h);
        if (st != LRV_OK)
            fail_msg("cannot read %s_left.png from %s: %s", names[f], lrv_mb_dir() ? lrv_mb_dir() : "(none)",
                     lrv_status_str(st));
        for (k = 0; k < sizeof c / sizeof c[0]; k++) {
            uint16_t t[K_GAUSS_MAX_TAPS];
            int n = c[k].n, max_lc = 0, max_lt_i = 0, max_ct_i = 0;
            double sum_lc = 0.0, sum_lt = 0.0, sum_ct = 0.0, max_lt = 0.0, max_ct = 0.0;
            long px_diff = 0;
            assert_int_equal(k_gauss_taps_u16(n, c[k].sigma, t), LRV_OK);
            assert_int_equal(sep(t, n, w, h, grey, out_lrv), LRV_OK);
            assert_int_equal(lrv_cv_gaussian_blur_u8(grey, w, h, n, (double)c[k].sigma, LRV_CV_BORDER_REPLICATE,
                                                     out_cv), LRV_OK);
            assert_int_equal(lrv_cv_gaussian_blur_f64(grey, w, h, n, (double)c[k].sigma,
                                                      LRV_CV_BORDER_REPLICATE, out_f), LRV_OK);
            for (i = 0; i < w * h; i++) {
                int dlc = abs((int)out_lrv[i] - (int)out_cv[i]);
                double dlt = fabs((double)out_lrv[i] - out_f[i]), dct = fabs((double)out_cv[i] - out_f[i]);
                sum_lc += dlc; sum_lt += dlt; sum_ct += dct;
                px_diff += dlc != 0;
                if (dlc > max_lc) max_lc = dlc;
                if (dlt > max_lt) { max_lt = dlt; max_lt_i = i; }
                if (dct > max_ct) { max_ct = dct; max_ct_i = i; }
            }
            print_message("%-10s %dx%d n %3d sigma %5.2f: lrv-cv max %d mean %.4f (%.2f%% px differ); "
                          "vs double: lrv max %.3f mean %.4f, cv max %.3f mean %.4f\n",
                          names[f], w, h, n, (double)c[k].sigma, max_lc, sum_lc / (w * h),
                          100.0 * (double)px_diff / (w * h), max_lt, sum_lt / (w * h), max_ct, sum_ct / (w * h));
            (void)max_lt_i; (void)max_ct_i;
            /* lrv rounds the exact-tap result: within 0.5 DN of the double
             * blur plus the Q15 tap error (at most n * 2 LSB of 2^-15) */
            if (max_lt > 0.5 + 0.01)
                fail_msg("%s n %d: lrv %.3f DN from the double blur", names[f], n, max_lt);
            if (max_lc > 2)
                fail_msg("%s n %d: lrv and OpenCV differ by %d DN", names[f], n, max_lc);
            if (sum_lc / (w * h) > 0.25 || sum_lt / (w * h) > 0.26)
                fail_msg("%s n %d: mean differences %.4f / %.4f", names[f], n, sum_lc / (w * h), sum_lt / (w * h));
        }
    }
}

/* k_gauss_sep_u8 with REFLECT_101 is not offered: the borders must differ
 * from OpenCV's default and agree with BORDER_REPLICATE.  This checks that
 * the comparison above really exercised the border: REFLECT_101 differs. */
static void test_host_gauss_border_is_replicate(void **state)
{
    uint16_t t[13];
    int w, h, x, y, diff_refl = 0, diff_repl = 0;
    (void)state;
    if (!lrv_mb_dir()) {
        print_message("# no Middlebury data (set LRV_DATA or run from the repo root)\n");
        skip();
    }
    assert_int_equal(load_grey("cones", &w, &h), LRV_OK);
    assert_int_equal(k_gauss_taps_u16(13, 2.0f, t), LRV_OK);
    assert_int_equal(sep(t, 13, w, h, grey, out_lrv), LRV_OK);
    assert_int_equal(lrv_cv_gaussian_blur_u8(grey, w, h, 13, 2.0, LRV_CV_BORDER_REFLECT_101, out_cv), LRV_OK);
    for (y = 0; y < h; y++)
        for (x = 0; x < 3; x++)
            diff_refl += abs((int)out_lrv[y * w + x] - (int)out_cv[y * w + x]) > 2;
    assert_int_equal(lrv_cv_gaussian_blur_u8(grey, w, h, 13, 2.0, LRV_CV_BORDER_REPLICATE, out_cv), LRV_OK);
    for (y = 0; y < h; y++)
        for (x = 0; x < 3; x++)
            diff_repl += abs((int)out_lrv[y * w + x] - (int)out_cv[y * w + x]) > 2;
    assert_true(diff_refl > 10);
    assert_int_equal(diff_repl, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_host_gauss_weights_vs_opencv),
        cmocka_unit_test(test_host_gauss_blur_vs_opencv),
        cmocka_unit_test(test_host_gauss_border_is_replicate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
