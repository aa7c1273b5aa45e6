/* test_rbf_paths.c - every SIMD path of k_rbf_u8 and k_rbf_row_u8
 * (k_rbf_u8_internal.h) gives exactly the portable C's features and
 * distances, and the kernels have every path they are expected to have here
 * (AVX2 on x86, NEON on aarch64: the test fails when the build and CPU offer
 * one and K_RBF_U8_PATHS lacks it).  Random planes and
 * centres over the whole byte range, the largest distances (0 against 255
 * in all 300 bytes), equal windows and centres (distance 0, feature 1.0),
 * widths in beta, single windows and rows at several steps.  A hand case
 * pins the distances themselves (so the comparison cannot pass with every
 * path equally wrong); the portable path is checked against an integer
 * model, the float twin and a golden hash in test_rbf.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "k_rbf_u8.h"
#include "k_rbf_u8_internal.h"
#include "lrv_kernel.h"
#include "lrv_test_paths.h"

#define W 300
#define H 16

static k_rbf_model_t model;
static uint8_t centres[K_RBF_CENTRES][K_RBF_DIM];
static uint32_t betas[K_RBF_CENTRES];
static uint8_t py[H * W], pu[H * W], pv[H * W];
static int16_t f0[W * K_RBF_CENTRES], f1[W * K_RBF_CENTRES];
static k_ctx_t g_ctx;                         /* no scratch; made in main */
static lrv_path_t g_paths[LRV_PATH_COUNT];    /* the paths compared, portable first */
static int g_npaths;
static const k_dims_t dims = { W, H };
static const k_rbf_planes_t img = { py, pu, pv, W };

/* The paths these kernels must have on this architecture. */
static int expected(lrv_path_t p)
{
    return lrv_test_path_expected(LRV_PATH_BIT(LRV_PATH_AVX2), LRV_PATH_BIT(LRV_PATH_NEON), p);
}

/* ctx on path p (offered here). */
static k_ctx_t ctx_on(lrv_path_t p)
{
    k_ctx_t c;
    assert_true(lrv_test_ctx_on(&g_ctx, p, &c));
    return c;
}

static uint32_t rng;
static uint32_t rnd32(void)
{
    return lrv_test_xorshift32(&rng);
}

/* Window (x0, y0) of the planes in centre order, as k_rbf_u8.h defines it. */
static void window_vec(int x0, int y0, uint8_t out[K_RBF_DIM])
{
    const uint8_t *pl[3] = { py, pu, pv };
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < K_RBF_WIN; r++)
            for (int k = 0; k < K_RBF_WIN; k++) out[c * 100 + r * 10 + k] = pl[c][(y0 + r) * W + x0 + k];
}

/* Distances by hand: centre j = 255 - window in j bytes (all 255 apart, the
 * rest equal), d2 = 65025 j; portable and every path. */
static void test_rbf_paths_hand_distances(void **state)
{
    uint8_t win[K_RBF_DIM_PAD];
    (void)state;
    rng = 0x77u;
    for (int i = 0; i < H * W; i++) {
        py[i] = (uint8_t)(rnd32() % 2u ? 255 : 0);
        pu[i] = (uint8_t)(rnd32() % 2u ? 255 : 0);
        pv[i] = (uint8_t)(rnd32() % 2u ? 255 : 0);
    }
    window_vec(3, 2, centres[0]);
    for (int j = 0; j < K_RBF_CENTRES; j++) {
        memcpy(centres[j], centres[0], K_RBF_DIM);
        for (int i = 0; i < 3 * j && i < K_RBF_DIM; i++) centres[j][i] = (uint8_t)(255 - centres[j][i]);
        betas[j] = 0;
    }
    assert_int_equal(k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])centres, betas, &model), LRV_OK);
    memset(win, 0, sizeof win);
    memcpy(win, centres[0], K_RBF_DIM);
    for (int q = 0; q < g_npaths; q++) {
        uint32_t d2[K_RBF_CENTRES];
        memset(d2, 0xff, sizeof d2);
        switch (g_paths[q]) {
#if LRV_BUILD_X86
        case LRV_PATH_AVX2: k_rbf_dist_avx2(&model, win, d2); break;
#endif
#if LRV_BUILD_NEON
        case LRV_PATH_NEON: k_rbf_dist_neon(&model, win, d2); break;
#endif
        default: k_rbf_dist_portable(&model, win, d2); break;
        }
        for (int j = 0; j < K_RBF_CENTRES; j++) {
            const int n = 3 * j < K_RBF_DIM ? 3 * j : K_RBF_DIM;
            assert_int_equal(d2[j], 65025u * (uint32_t)n);
        }
    }
}

static void random_model(int mode)
{
    for (int j = 0; j < K_RBF_CENTRES; j++) {
        if (mode == 1 && j % 3 == 0) {             /* copies of windows: distance 0 there */
            window_vec((int)(rnd32() % (W - 9u)), (int)(rnd32() % (H - 9u)), centres[j]);
        } else {
            for (int i = 0; i < K_RBF_DIM; i++)
                centres[j][i] = (uint8_t)(mode == 2 ? (rnd32() % 2u ? 255 : 0) : rnd32());
        }
        switch (rnd32() % 4u) {
        case 0: betas[j] = 0; break;
        case 1: betas[j] = UINT32_MAX; break;
        default: betas[j] = rnd32() % 200000u; break;
        }
    }
    assert_int_equal(k_rbf_model_init((const uint8_t (*)[K_RBF_DIM])centres, betas, &model), LRV_OK);
}

static void test_rbf_paths_random(void **state)
{
    (void)state;
    rng = 0x31415u;
    for (int it = 0; it < 30; it++) {
        for (int i = 0; i < H * W; i++) {
            const uint32_t r = rnd32();
            py[i] = (uint8_t)(it % 3 == 2 ? (r & 1u ? 255 : 0) : r);
            pu[i] = (uint8_t)(r >> 8);
            pv[i] = (uint8_t)(it % 3 == 1 ? 128 + (int)((r >> 16) % 9u) - 4 : (int)(r >> 16));
        }
        random_model(it % 3);
        for (int q = 1; q < g_npaths; q++) {
            const k_ctx_t c0 = ctx_on(LRV_PATH_PORTABLE), c = ctx_on(g_paths[q]);
            const char *name = lrv_path_name(g_paths[q]);
            /* single windows at every corner and scattered */
            for (int k = 0; k < 40; k++) {
                const int x0 = k == 0 ? 0 : k == 1 ? W - 10 : (int)(rnd32() % (W - 9u));
                const int y0 = k == 0 ? 0 : k == 1 ? H - 10 : (int)(rnd32() % (H - 9u));
                const k_rbf_window_t win = { x0, y0 };
                assert_int_equal(k_rbf_u8(&c0, &model, dims, &img, win, f0), LRV_OK);
                memset(f1, 0x5a, K_RBF_CENTRES * sizeof f1[0]);
                assert_int_equal(k_rbf_u8(&c, &model, dims, &img, win, f1), LRV_OK);
                if (memcmp(f0, f1, K_RBF_CENTRES * sizeof f0[0]) != 0)
                    fail_msg("path %s, case %d, window (%d, %d) differs", name, it, x0, y0);
            }
            /* a row */
            {
                const k_rbf_row_params_t rp = { it % (H - 9), 1 + it % 5 };
                int32_t n0 = 0, n1 = 0;
                assert_int_equal(k_rbf_row_u8(&c0, &model, &rp, dims, &img, W, f0, &n0), LRV_OK);
                assert_int_equal(k_rbf_row_u8(&c, &model, &rp, dims, &img, W, f1, &n1), LRV_OK);
                assert_int_equal(n0, n1);
                if (memcmp(f0, f1, (size_t)n0 * K_RBF_CENTRES * sizeof f0[0]) != 0)
                    fail_msg("path %s, case %d: row at step %d differs", name, it, (int)rp.x_step);
            }
        }
    }
}

/* K_RBF_U8_PATHS is what this architecture's build must have, every path
 * offered here that the kernels are expected to have is in it, and a path
 * outside lrv_path_t is a RANGE error with the outputs untouched. */
static void test_rbf_paths_offered(void **state)
{
    char names[64] = "";
    int32_t n = 7;
    k_ctx_t c = g_ctx;
    const k_rbf_row_params_t rp = { 0, 1 };
    (void)state;
    assert_true((K_RBF_U8_PATHS & LRV_PATH_BIT(LRV_PATH_PORTABLE)) != 0);
    for (int p = 0; p < LRV_PATH_COUNT; p++) {
        const int in_mask = (K_RBF_U8_PATHS & LRV_PATH_BIT(p)) != 0;
        if (p != LRV_PATH_PORTABLE && in_mask != expected((lrv_path_t)p))
            fail_msg("K_RBF_U8_PATHS: %s %s", lrv_path_name((lrv_path_t)p), in_mask ? "unexpected" : "missing");
        if (lrv_path_offered((lrv_path_t)p) && expected((lrv_path_t)p))
            assert_true(in_mask);
    }
    for (int k = 0; k < g_npaths; k++) {
        strcat(names, k ? ", " : "");
        strcat(names, lrv_path_name(g_paths[k]));
    }
    print_message("# k_rbf_u8 / k_rbf_row_u8 paths compared here: %s%s\n", names,
                  g_npaths == 1 ? " (only the portable C is offered: no SIMD path compared)" : "");
    random_model(0);
    memset(f1, 0x5a, sizeof f1);
    c.path = LRV_PATH_COUNT;
    assert_int_equal(k_rbf_u8(&c, &model, dims, &img, (k_rbf_window_t){ 0, 0 }, f1), LRV_ERR_RANGE);
    assert_int_equal(k_rbf_row_u8(&c, &model, &rp, dims, &img, W, f1, &n), LRV_ERR_RANGE);
    assert_int_equal(n, 7);
    assert_int_equal((uint16_t)f1[0], 0x5a5au);
}

int main(void)
{
    if (k_ctx_init(&g_ctx, NULL, 0) != LRV_OK)
        return 1;
    for (int p = 0; p < LRV_PATH_COUNT; p++)
        if (lrv_path_offered((lrv_path_t)p) && (K_RBF_U8_PATHS & LRV_PATH_BIT(p)) != 0)
            g_paths[g_npaths++] = (lrv_path_t)p;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rbf_paths_offered),
        cmocka_unit_test(test_rbf_paths_hand_distances),
        cmocka_unit_test(test_rbf_paths_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
