/* test_host_warp.c - k_warp_affine_u8 against cv::warpAffine(INTER_LINEAR |
 * WARP_INVERSE_MAP, BORDER_CONSTANT 0 / BORDER_REPLICATE) on the real
 * Middlebury left images, and k_yuv_u8 against cv::cvtColor(COLOR_RGB2YUV)
 * on all 2^24 colours and on the images (host only: OpenCV 4).
 *
 * The warps are pyramid-like: rectangles turned by -5 .. +5 degrees, scaled
 * by 1/6.7 .. 1 (subsampling 6.7 .. 1), some reaching past the image, both
 * borders.  OpenCV gets the kernel's own Q31.32 matrix as exact doubles.
 * Both must agree byte for byte (the header explains why they can); the
 * maximum difference and the share of differing pixels are printed anyway.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cv/lrv_cv_warp_ref.h"
#include "cv/lrv_image_io.h"
#include "eval/lrv_middlebury.h"
#include "k_warp_affine_u8.h"
#include "k_yuv_u8.h"

#define MAXPX (LRV_MB_MAX_W * LRV_MB_MAX_H)

static uint8_t rgb[MAXPX * 3], out_lrv[MAXPX * 3], out_cv[MAXPX * 3], out_ref[MAXPX * 3];
static uint8_t py[MAXPX], pu[MAXPX], pv[MAXPX];

static const double ROT[5][2] = {
    { 0.99619469809174553, -0.087155742747658166 }, { 0.99904822158185776, -0.043619387365336000 },
    { 1.0, 0.0 }, { 0.99904822158185776, 0.043619387365336000 }, { 0.99619469809174553, 0.087155742747658166 },
};

static void load(const char *name, int *w, int *h)
{
    char path[1200];
    const char *dir = lrv_mb_dir();
    lrv_status_t st;
    if (!dir) {
        print_message("# no Middlebury data (set LRV_DATA or run from the repo root)\n");
        skip();
    }
    snprintf(path, sizeof path, "%s/%s_left.png", dir, name);
    st = lrv_image_read_rgb8(path, rgb, sizeof rgb, w, h);
    if (st != LRV_OK)
        fail_msg("cannot read %s: %s", path, lrv_status_str(st));
}

static void test_host_warp_vs_opencv(void **state)
{
    static const char *names[] = { "cones", "Adirondack" };
    static const double sub[7] = { 6.7, 4.83, 3.58, 2.59, 1.88, 1.37, 1.0 };
    static const float reach[2] = { 0.45f, 0.62f };    /* half-size / image size: inside, past the edges */
    long total_px = 0, total_diff = 0;
    int f, max_all = 0, cases = 0;
    double worst_ref = 0.0;
    (void)state;
    for (f = 0; f < 2; f++) {
        int w, h, r, s, e, b;
        load(names[f], &w, &h);
        for (r = 0; r < 5; r++)
            for (s = 0; s < 7; s++)
                for (e = 0; e < 2; e++)
                    for (b = 0; b < 2; b++) {
                        float c[3][2], hw = reach[e] * (float)w, hh = reach[e] * (float)h * 0.5f;
                        static const double ux[3] = { -1.0, 1.0, -1.0 }, uy[3] = { -1.0, -1.0, 1.0 };
                        double m[6];
                        k_warp_affine_params_t p;
                        int dw = (int)(2.0 * hw / sub[s]), dh = (int)(2.0 * hh / sub[s]), i, maxd = 0;
                        long diff = 0, sum_ref = 0;
                        for (i = 0; i < 3; i++) {
                            double x = ux[i] * hw, y = uy[i] * hh;
                            c[i][0] = (float)(0.5 * w + ROT[r][0] * x - ROT[r][1] * y);
                            c[i][1] = (float)(0.55 * h + ROT[r][1] * x + ROT[r][0] * y);
                        }
                        assert_int_equal(k_warp_affine_params_from_corners(&p, c, (k_dims_t){ dw, dh }), LRV_OK);
                        p.border = b ? K_WARP_AFFINE_BORDER_REPLICATE : K_WARP_AFFINE_BORDER_ZERO;
                        for (i = 0; i < 6; i++)
                            m[i] = (double)p.m[i] / 4294967296.0;
                        assert_int_equal(k_warp_affine_u8(&p, (k_dims_t){ w, h }, rgb, (k_dims_t){ dw, dh },
                                                          out_lrv), LRV_OK);
                        assert_int_equal(lrv_cv_warp_affine_rgb8(rgb, w, h, m, b, dw, dh, out_cv), LRV_OK);
                        assert_int_equal(k_warp_affine_u8_ref(&p, (k_dims_t){ w, h }, rgb, (k_dims_t){ dw, dh },
                                                              out_ref), LRV_OK);
                        for (i = 0; i < dw * dh * 3; i++) {
                            int d = abs((int)out_lrv[i] - (int)out_cv[i]);
                            diff += d != 0;
                            maxd = d > maxd ? d : maxd;
                            sum_ref += abs((int)out_lrv[i] - (int)out_ref[i]);
                        }
                        total_px += dw * dh * 3;
                        total_diff += diff;
                        max_all = maxd > max_all ? maxd : max_all;
                        if ((double)sum_ref / (dw * dh * 3) > worst_ref)
                            worst_ref = (double)sum_ref / (dw * dh * 3);
                        if (maxd != 0)
                            fail_msg("%s rot %d sub %.2f reach %d border %d (%dx%d): lrv-cv max %d, %ld of %d "
                                     "values differ", names[f], r, sub[s], e, b, dw, dh, maxd, diff, dw * dh * 3);
                        cases++;
                    }
    }
    print_message("warp vs cv::warpAffine: %d cases, %ld values, max diff %d DN, %ld differ (%.4f%%); "
                  "vs float twin: worst mean |diff| %.3f DN\n", cases, total_px, max_all, total_diff,
                  100.0 * (double)total_diff / (double)total_px, worst_ref);
}

static void test_host_yuv_all_colours(void **state)
{
    enum { CHUNK = 1 << 18 };
    static uint8_t in[CHUNK * 3], cvo[CHUNK * 3], y[CHUNK], u[CHUNK], v[CHUNK];
    long bad = 0;
    uint32_t base, i;
    (void)state;
    for (base = 0; base < (1u << 24); base += CHUNK) {
        for (i = 0; i < CHUNK; i++) {
            uint32_t c = base + i;
            in[3 * i] = (uint8_t)(c >> 16);
            in[3 * i + 1] = (uint8_t)(c >> 8);
            in[3 * i + 2] = (uint8_t)c;
        }
        assert_int_equal(k_yuv_u8((k_dims_t){ 512, CHUNK / 512 }, in, y, u, v), LRV_OK);
        assert_int_equal(lrv_cv_rgb2yuv8(in, CHUNK, cvo), LRV_OK);
        for (i = 0; i < CHUNK; i++)
            bad += (y[i] != cvo[3 * i]) + (u[i] != cvo[3 * i + 1]) + (v[i] != cvo[3 * i + 2]);
    }
    print_message("yuv vs cv::cvtColor(COLOR_RGB2YUV): %ld of 3 * 2^24 values differ\n", bad);
    assert_int_equal(bad, 0);
}

static void test_host_yuv_images(void **state)
{
    static const char *names[] = { "cones", "Adirondack" };
    int f;
    (void)state;
    for (f = 0; f < 2; f++) {
        int w, h, i;
        load(names[f], &w, &h);
        assert_int_equal(k_yuv_u8((k_dims_t){ w, h }, rgb, py, pu, pv), LRV_OK);
        assert_int_equal(lrv_cv_rgb2yuv8(rgb, (long)w * h, out_cv), LRV_OK);
        for (i = 0; i < w * h; i++)
            if (py[i] != out_cv[3 * i] || pu[i] != out_cv[3 * i + 1] || pv[i] != out_cv[3 * i + 2])
                fail_msg("%s pixel %d: %d %d %d, OpenCV %d %d %d", names[f], i, py[i], pu[i], pv[i], out_cv[3 * i],
                         out_cv[3 * i + 1], out_cv[3 * i + 2]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_host_warp_vs_opencv),
        cmocka_unit_test(test_host_yuv_all_colours),
        cmocka_unit_test(test_host_yuv_images),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
