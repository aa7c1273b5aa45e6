/* lrv-stereo - k_sad_stereo_u8 on one rectified pair of image files: writes
 * the left view's disparity map as a 16-bit PNG of disparity x16 with 0 for
 * invalid (OpenCV's StereoBM convention), and says on stderr what it did. */
#include "cv/lrv_image_io.h"
#include "k_gray_u8.h"
#include "k_sad_stereo_u8.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "timing/lrv_timing.h"

#define CAP_PIXELS ((size_t)K_SAD_STEREO_MAX_DIM * (size_t)K_SAD_STEREO_MAX_DIM)

static void usage(FILE *f)
{
    fprintf(f,
        "usage: lrv-stereo LEFT.png RIGHT.png -o DISP.png [--max-disp N] [--block N] [--speckle N] [--ref]\n"
        "\n"
        "Block-matching stereo (lrv's k_sad_stereo_u8: x-Sobel prefilter, SAD, texture\n"
        "and uniqueness tests, left-right check, sub-pixel parabola) on a rectified\n"
        "pair of images of the same size (any format OpenCV reads; colour is turned\n"
        "to grey as OpenCV's RGB2GRAY does).  Writes DISP.png: 16-bit grey, disparity\n"
        "of the left view x16, 0 where there is none (invalid, or a disparity of 0).\n"
        "\n"
        "  -o FILE        the disparity PNG to write (required)\n"
        "  --max-disp N   disparities searched, 0..N-1; 16..128, a multiple of 16\n"
        "                 (default 64)\n"
        "  --block N      SAD window side, odd, 5..21 (default 9)\n"
        "  --speckle N    remove blobs of at most N pixels whose neighbours differ by\n"
        "                 at most 1 px (cv::filterSpeckles); 0 off, 0..4095 (default\n"
        "                 200 for max-disp >= 64, else 20)\n"
        "  --ref          use the float reference twin (same output, far slower)\n"
        "  --help         this text\n"
        "\n"
        "Columns left of max-disp - 1 + block/2 and a block/2 border all round get\n"
        "no disparity.  The image must be wider than max-disp + block.\n"
        "Exit status: 0 ok, 1 a file could not be read or written or the images do\n"
        "not fit, 2 usage.\n");
}

/* CLOCK_MONOTONIC, ms */
static double now_ms(void) { return (double)lrv_timing_now_ns() * 1e-6; }

/* An integer option value in [lo, hi]; 0 on a bad one. */
static int int_arg(const char *opt, const char *s, int lo, int hi, int *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi) {
        fprintf(stderr, "lrv-stereo: %s wants an integer in %d..%d, not '%s'\n", opt, lo, hi, s);
        return 0;
    }
    *out = (int)v;
    return 1;
}

static int read_image(const char *what, const char *path, uint8_t *rgb, int *w, int *h)
{
    FILE *f = fopen(path, "rb");
    lrv_status_t st;
    if (!f) {
        fprintf(stderr, "lrv-stereo: cannot open the %s image %s: %s\n", what, path, strerror(errno));
        return 0;
    }
    fclose(f);
    st = lrv_image_read_rgb8(path, rgb, CAP_PIXELS * 3u, w, h);
    if (st == LRV_ERR_SIZE) {
        fprintf(stderr, "lrv-stereo: the %s image %s is larger than %dx%d pixels\n", what, path,
                K_SAD_STEREO_MAX_DIM, K_SAD_STEREO_MAX_DIM);
        return 0;
    }
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-stereo: %s (the %s image) is not an image OpenCV can read\n", path, what);
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    const char *lpath = NULL, *rpath = NULL, *opath = NULL;
    int nd = 64, blk = 9, spk = -1, use_ref = 0, i, w = 0, h = 0, w2 = 0, h2 = 0, rc = 1;
    uint8_t *lrgb = NULL, *rrgb = NULL, *lg = NULL, *rg = NULL;
    int16_t *disp = NULL;
    uint16_t *png = NULL;
    void *scratch = NULL;
    k_sad_stereo_params_t p;
    k_ctx_t kctx;
    k_dims_t dims;
    size_t need, n, valid = 0, k;
    double t0, ms;
    lrv_status_t st;

    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--max-disp") == 0 || strcmp(a, "--block") == 0 ||
                   strcmp(a, "--speckle") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "lrv-stereo: %s needs a value\n\n", a);
                usage(stderr);
                return 2;
            }
            if (strcmp(a, "-o") == 0) opath = argv[++i];
            else if (strcmp(a, "--max-disp") == 0 && !int_arg(a, argv[++i], 16, 128, &nd)) return 2;
            else if (strcmp(a, "--block") == 0 && !int_arg(a, argv[i + 1], 5, 21, &blk)) return 2;
            else if (strcmp(a, "--block") == 0) i++;
            else if (strcmp(a, "--speckle") == 0 && !int_arg(a, argv[++i], 0, K_SPECKLE_MAX_SIZE, &spk)) return 2;
        } else if (strcmp(a, "--ref") == 0) {
            use_ref = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "lrv-stereo: unknown option '%s'\n\n", a);
            usage(stderr);
            return 2;
        } else if (!lpath) {
            lpath = a;
        } else if (!rpath) {
            rpath = a;
        } else {
            fprintf(stderr, "lrv-stereo: one pair at a time: unexpected '%s'\n\n", a);
            usage(stderr);
            return 2;
        }
    }
    if (!lpath || !rpath || !opath) {
        fprintf(stderr, "lrv-stereo: %s\n\n", !lpath ? "no images given" : !rpath ? "no right image given"
                                                                                 : "no output given (-o DISP.png)");
        usage(stderr);
        return 2;
    }
    if (nd % 16 != 0) {
        fprintf(stderr, "lrv-stereo: --max-disp must be a multiple of 16, not %d\n", nd);
        return 2;
    }
    if (blk % 2 == 0) {
        fprintf(stderr, "lrv-stereo: --block must be odd, not %d\n", blk);
        return 2;
    }

    {
        /* fail before the work, with the reason; leave no file behind */
        int existed = access(opath, F_OK) == 0;
        FILE *f = fopen(opath, "ab");
        if (!f) {
            fprintf(stderr, "lrv-stereo: cannot write %s: %s\n", opath, strerror(errno));
            return 1;
        }
        fclose(f);
        if (!existed)
            remove(opath);
    }
    lrgb = malloc(CAP_PIXELS * 3u);
    rrgb = malloc(CAP_PIXELS * 3u);
    if (!lrgb || !rrgb) {
        fprintf(stderr, "lrv-stereo: out of memory\n");
        goto done;
    }
    if (!read_image("left", lpath, lrgb, &w, &h) || !read_image("right", rpath, rrgb, &w2, &h2))
        goto done;
    if (w != w2 || h != h2) {
        fprintf(stderr, "lrv-stereo: the images differ in size: %s is %dx%d, %s is %dx%d\n", lpath, w, h,
                rpath, w2, h2);
        goto done;
    }
    {
        k_sad_stereo_params_t d = K_SAD_STEREO_PARAMS_DEFAULT(nd, blk);
        p = d;
        if (spk >= 0) p.speckle_size = spk;
    }
    dims.w = w;
    dims.h = h;
    need = k_sad_stereo_u8_get_buffer_size(&p, dims);
    if (need == 0) {
        fprintf(stderr, "lrv-stereo: %dx%d is too small for %d disparities and block %d: the image must be "
                "wider than %d and taller than %d pixels\n", w, h, nd, blk, nd + blk, blk);
        goto done;
    }
    n = (size_t)w * (size_t)h;
    lg = malloc(n);
    rg = malloc(n);
    disp = malloc(n * sizeof disp[0]);
    png = malloc(n * sizeof png[0]);
    scratch = malloc(need);
    if (!lg || !rg || !disp || !png || !scratch || k_ctx_init(&kctx, scratch, need) != LRV_OK) {
        fprintf(stderr, "lrv-stereo: out of memory\n");
        goto done;
    }
    if (k_gray_u8((k_dims_t){ w, h }, lrgb, lg) != LRV_OK || k_gray_u8((k_dims_t){ w, h }, rrgb, rg) != LRV_OK) {
        fprintf(stderr, "lrv-stereo: grey conversion failed\n");
        goto done;
    }
    fprintf(stderr, "lrv-stereo: %s + %s, %dx%d, %d disparities, block %d%s ...\n", lpath, rpath, w, h, nd, blk,
            use_ref ? ", float reference" : "");
    t0 = now_ms();
    st = use_ref ? k_sad_stereo_u8_ref(&kctx, &p, dims, lg, rg, disp)
                 : k_sad_stereo_u8(&kctx, &p, dims, lg, rg, disp);
    ms = now_ms() - t0;
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-stereo: the matcher failed: %s\n", lrv_status_str(st));
        goto done;
    }
    for (k = 0; k < n; k++) {
        png[k] = disp[k] > 0 ? (uint16_t)disp[k] : 0;
        valid += disp[k] >= 0;
    }
    st = lrv_png_write_gray16(opath, w, h, png);
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-stereo: cannot write %s: %s\n", opath, lrv_status_str(st));
        goto done;
    }
    fprintf(stderr, "lrv-stereo: density %.1f%% (%zu of %zu pixels have a disparity), %.2f ms%s; wrote %s\n",
            100.0 * (double)valid / (double)n, valid, n, ms, use_ref ? " (reference)" : "", opath);
    rc = 0;
done:
    free(lrgb);
    free(rrgb);
    free(lg);
    free(rg);
    free(disp);
    free(png);
    free(scratch);
    return rc;
}
