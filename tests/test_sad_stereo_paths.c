/* test_sad_stereo_paths.c - every SIMD path of k_sad_stereo_u8 gives exactly
 * the portable C's map: random scenes, sizes and parameters (every
 * num_disp, blocks 5..21, caps 1..63, the checks on and off, the speckle
 * filter on and off), extreme inputs (maximum-contrast stripes and binary
 * noise at cap 63, block 21, 128 disparities: the largest sums; flat and
 * saturated images; the smallest legal sizes and widths off the vector
 * width), and the speckle step after each path.  The golden hashes of
 * test_sad_stereo.c are checked on every path too, so the comparison cannot
 * pass with every path equally wrong.
 *
 * Expected paths (hard-coded here, not taken from the kernel): SSE2 and
 * AVX2 on x86, NEON on aarch64.  A path the build and CPU offer (
 * lrv_path_offered) that the kernel is expected to have must be in
 * K_SAD_STEREO_U8_PATHS, else the test fails.  Each case prints the paths
 * it compared, so a run where only the portable C was there says so. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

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

/* The paths k_sad_stereo_u8 must have on this architecture. */
static unsigned expected_paths(void)
{
    unsigned m = LRV_PATH_BIT(LRV_PATH_PORTABLE);
#if LRV_BUILD_X86
    m |= LRV_PATH_BIT(LRV_PATH_SSE2) | LRV_PATH_BIT(LRV_PATH_AVX2);
#endif
#if LRV_BUILD_NEON
    m |= LRV_PATH_BIT(LRV_PATH_NEON);
#endif
    return m;
}

/* The non-portable paths to compare here: expected and offered by this
 * build and CPU; fails if the kernel lacks one of them. */
static unsigned paths_to_compare(void)
{
    unsigned m = 0;
    int pa;
    for (pa = LRV_PATH_PORTABLE + 1; pa < LRV_PATH_COUNT; pa++) {
        if (!(expected_paths() & LRV_PATH_BIT(pa)) || !lrv_path_offered((lrv_path_t)pa))
            continue;
        if (!(K_SAD_STEREO_U8_PATHS & LRV_PATH_BIT(pa)))
            fail_msg("k_sad_stereo_u8 has no %s path, which this build and CPU offer", lrv_path_name((lrv_path_t)pa));
        m |= LRV_PATH_BIT(pa);
    }
    return m;
}

static void print_compared(const char *what, unsigned m)
{
    char names[64] = "";
    int pa;
    for (pa = LRV_PATH_PORTABLE + 1; pa < LRV_PATH_COUNT; pa++)
        if (m & LRV_PATH_BIT(pa)) {
            strcat(names, " ");
            strcat(names, lrv_path_name((lrv_path_t)pa));
        }
    print_message("# %s: compared with portable:%s\n", what, m ? names : " none (only the portable C here)");
}

static k_dims_t dims(int w, int h)
{
    k_dims_t d;
    d.w = w;
    d.h = h;
    return d;
}

/* The map of p on path pa into dst. */
static void run_path(lrv_path_t pa, const k_sad_stereo_params_t *p, int w, int h, int16_t *dst)
{
    k_ctx_t c = ctx;
    assert_int_equal(k_ctx_set_path(&c, pa), LRV_OK);
    memset(dst, 0x55, (size_t)w * (size_t)h * sizeof dst[0]);
    lrv_heap_guard_arm();
    assert_int_equal(k_sad_stereo_u8(&c, p, dims(w, h), L, R, dst), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

/* Every path to compare against the portable C on the pair in L, R. */
static void compare_paths(const k_sad_stereo_params_t *p, int w, int h, const char *what)
{
    const unsigned m = paths_to_compare();
    int pa;
    run_path(LRV_PATH_PORTABLE, p, w, h, out);
    for (pa = LRV_PATH_PORTABLE + 1; pa < LRV_PATH_COUNT; pa++) {
        if (!(m & LRV_PATH_BIT(pa)))
            continue;
        run_path((lrv_path_t)pa, p, w, h, out2);
        if (memcmp(out, out2, (size_t)w * (size_t)h * sizeof out[0]) != 0)
            fail_msg("%s: path %s differs: %dx%d nd %d block %d cap %d tex %d uniq %d lr %d speckle %d/%d", what,
                     lrv_path_name((lrv_path_t)pa), w, h, p->num_disp, p->block, p->prefilter_cap,
                     p->texture_threshold, p->uniqueness_pct, p->lr_max_diff, p->speckle_size,
                     p->speckle_diff_q11_4);
    }
}

/* The expected paths are there; the mask has nothing else. */
static void test_sad_stereo_paths_expected(void **state)
{
    (void)state;
    assert_true((K_SAD_STEREO_U8_PATHS & LRV_PATH_BIT(LRV_PATH_PORTABLE)) != 0);
    assert_int_equal(K_SAD_STEREO_U8_PATHS, expected_paths());
    print_compared("offered here", paths_to_compare());
}

/* Random scenes, sizes and parameters; the first with the largest sums. */
static void test_sad_stereo_paths_random(void **state)
{
    uint32_t it;
    (void)state;
    for (it = 0; it < 60; it++) {
        k_sad_stereo_params_t p;
        int w, h;
        lrv_test_stereo_params(&p, it * 7919u);
        if (it == 0) {
            p.num_disp = 128; p.block = 21; p.prefilter_cap = 63;
        }
        w = p.num_disp + p.block + 1 +
            (int)(lrv_test_hash32(it + 99u) % (uint32_t)(MAX_W - p.num_disp - p.block - 1));
        h = p.block + 1 + (int)(lrv_test_hash32(it + 77u) % 40u);
        lrv_test_stereo_scene(L, R, w, h, it, p.num_disp);
        compare_paths(&p, w, h, "random");
    }
    print_compared("random scenes", paths_to_compare());
}

/* Maximum-contrast and degenerate pairs at the largest settings and at
 * the smallest legal sizes, widths off the 16- and 32-byte vector widths. */
static void test_sad_stereo_paths_extreme(void **state)
{
    static const int caps[] = { 63, 1, 31 };
    k_sad_stereo_params_t p = { 128, 21, 63, 0, -1, -1, 0, 0 };
    int kind, k, x, y, w, h;
    (void)state;
    for (kind = 0; kind < 5; kind++)
        for (k = 0; k < 3; k++) {
            p.prefilter_cap = caps[k];
            p.uniqueness_pct = k == 1 ? 0 : -1;
            p.lr_max_diff = k == 2 ? 0 : -1;
            w = k == 1 ? p.num_disp + p.block + 1 : MAX_W - 3 * k;
            h = k == 1 ? p.block + 1 : 40 + k;
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    uint32_t hs = lrv_test_hash32((uint32_t)(y * w + x) * 2654435761u + (uint32_t)kind);
                    uint8_t a = (uint8_t)((x / 2) % 2 ? 255 : 0), b = (uint8_t)(hs & 1u ? 255 : 0);
                    L[y * w + x] = kind == 0 ? a : kind == 1 ? b : kind == 2 ? 255 : kind == 3 ? 0 : (uint8_t)hs;
                    R[y * w + x] = kind == 0 ? (uint8_t)(255 - a) : kind == 1 ? (uint8_t)(hs & 2u ? 255 : 0)
                                 : kind == 2 ? 0 : kind == 3 ? 255 : (uint8_t)(hs >> 8);
                }
            compare_paths(&p, w, h, "extreme");
        }
    /* every num_disp at block 5 and cap 63 on binary noise, odd widths */
    for (k = 1; k <= 8; k++) {
        k_sad_stereo_params_t q = { 16 * k, 5, 63, 0, 10, 1, 0, 0 };
        w = 16 * k + 5 + 1 + 2 * k + 1;
        h = 12;
        for (x = 0; x < w * h; x++) {
            L[x] = (uint8_t)(lrv_test_hash32((uint32_t)x + 5u) & 1u ? 255 : 0);
            R[x] = (uint8_t)(lrv_test_hash32((uint32_t)x + 9u) & 1u ? 255 : 0);
        }
        compare_paths(&q, w, h, "binary noise");
    }
    print_compared("extreme inputs", paths_to_compare());
}

/* test_sad_stereo.c's golden scene: its two hashes on every path. */
static void test_sad_stereo_paths_golden(void **state)
{
    k_sad_stereo_params_t p = { 64, 9, 31, 10, 10, 1, 0, 0 };
    const unsigned m = paths_to_compare() | LRV_PATH_BIT(LRV_PATH_PORTABLE);
    const int w = 320, h = 120;
    int pa;
    (void)state;
    lrv_test_stereo_scene(L, R, w, h, 2024u, 48);
    for (pa = LRV_PATH_PORTABLE; pa < LRV_PATH_COUNT; pa++) {
        if (!(m & LRV_PATH_BIT(pa)))
            continue;
        p.speckle_size = 0;
        p.speckle_diff_q11_4 = 0;
        run_path((lrv_path_t)pa, &p, w, h, out);
        assert_int_equal(lrv_test_stereo_hash(out, w, h), 0x165600abu);
        p.speckle_size = 50;
        p.speckle_diff_q11_4 = 16;
        run_path((lrv_path_t)pa, &p, w, h, out);
        assert_int_equal(lrv_test_stereo_hash(out, w, h), 0x7a2036c0u);
    }
    print_compared("golden hashes", paths_to_compare());
}

/* Step 8 after every path: the map with the filter on is the map with it
 * off followed by k_speckle_s16. */
static void test_sad_stereo_paths_speckle_step(void **state)
{
    static uint8_t sp_scratch[K_SPECKLE_S16_BUFFER_SIZE(MAX_W, MAX_H)];
    static int16_t want[MAX_N];
    k_sad_stereo_params_t p = { 64, 9, 31, 10, 5, 1, 0, 0 }, q;
    k_speckle_params_t sp = { 40, 16 };
    const unsigned m = paths_to_compare() | LRV_PATH_BIT(LRV_PATH_PORTABLE);
    const int w = 320, h = 120;
    k_ctx_t sc;
    int pa;
    (void)state;
    assert_int_equal(k_ctx_init(&sc, sp_scratch, sizeof sp_scratch), LRV_OK);
    lrv_test_stereo_scene(L, R, w, h, 2024u, 48);
    run_path(LRV_PATH_PORTABLE, &p, w, h, want);
    assert_int_equal(k_speckle_s16(&sc, &sp, dims(w, h), want), LRV_OK);
    q = p;
    q.speckle_size = sp.max_size;
    q.speckle_diff_q11_4 = sp.max_diff_q11_4;
    for (pa = LRV_PATH_PORTABLE; pa < LRV_PATH_COUNT; pa++) {
        if (!(m & LRV_PATH_BIT(pa)))
            continue;
        run_path((lrv_path_t)pa, &q, w, h, out2);
        assert_memory_equal(want, out2, (size_t)w * (size_t)h * sizeof out2[0]);
    }
    print_compared("speckle step", paths_to_compare());
}

/* One context for the whole suite, over scratch; cases lower its path. */
static int setup(void **state)
{
    (void)state;
    return k_ctx_init(&ctx, scratch, sizeof scratch) == LRV_OK ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sad_stereo_paths_expected),
        cmocka_unit_test(test_sad_stereo_paths_random),
        cmocka_unit_test(test_sad_stereo_paths_extreme),
        cmocka_unit_test(test_sad_stereo_paths_golden),
        cmocka_unit_test(test_sad_stereo_paths_speckle_step),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
