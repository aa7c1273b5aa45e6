/* test_region_moments.c - k_region_moments_s16: hand-computed regions,
 * rounding ties, edge regions, empty regions, extreme values, an exact
 * integer model, the float twin, and a golden hash for bit identity.
 *
 * The integer model here is independent of the kernel's formula: it takes
 * the deviations d_i = n x_i - sum x exactly and var = round(sum d_i^2 / n^3)
 * (sum d_i^2 = n (n sxx - sx^2)), valid for regions of up to 100 pixels.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "k_region_moments_s16.h"
#include "lrv_heap_guard.h"

#define W 512
#define H 384
#define NR K_REGION_MOMENTS_COUNT(W, H, 10, 10)

static int16_t dist[W * H];
static uint8_t valid[W * H];
static k_region_stat_t st[65536];
static k_region_stat_ref_t rf[NR];

static uint32_t xs_state;
static uint32_t xs(void)
{
    xs_state ^= xs_state << 13;
    xs_state ^= xs_state >> 17;
    xs_state ^= xs_state << 5;
    return xs_state;
}

static uint32_t fnv1a(uint32_t h, const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 16777619u;
    }
    return h;
}

/* round(num / den) ties away from zero, den > 0, any sign of num */
static int64_t div_round(int64_t num, int64_t den)
{
    int64_t q = (num < 0 ? -num : num);
    q = (q + den / 2) / den;
    return num < 0 ? -q : q;
}

static void model_region(int w, int x0, int y0, int rw, int rh, int wimg, int himg, k_region_stat_t *o)
{
    int64_t sx = 0, n = 0, sdd = 0;
    int x, y;
    (void)w;
    for (y = y0; y < y0 + rh && y < himg; y++)
        for (x = x0; x < x0 + rw && x < wimg; x++)
            if (valid[y * wimg + x]) {
                sx += dist[y * wimg + x];
                n++;
            }
    if (n == 0) {
        o->count = 0; o->mean_mm = 0; o->var_mm2 = 0;
        return;
    }
    for (y = y0; y < y0 + rh && y < himg; y++)
        for (x = x0; x < x0 + rw && x < wimg; x++)
            if (valid[y * wimg + x]) {
                int64_t d = n * dist[y * wimg + x] - sx;
                sdd += d * d;
            }
    o->count = (uint16_t)n;
    o->mean_mm = (int16_t)div_round(sx, n);
    o->var_mm2 = (int32_t)div_round(sdd, n * n * n);
}

static void set_px(int wimg, int x, int y, int16_t v)
{
    dist[y * wimg + x] = v;
    valid[y * wimg + x] = 1;
}

static void clear_maps(void)
{
    int i;
    for (i = 0; i < W * H; i++) {
        dist[i] = (int16_t)(12345 - i);     /* garbage where invalid: must be ignored */
        valid[i] = 0;
    }
}

static void expect_stat(int r, const k_region_stat_t *s, unsigned count, int mean, long var)
{
    if (s->count != count || s->mean_mm != mean || s->var_mm2 != var)
        fail_msg("region %d: count %u mean %d var %ld, want %u %d %ld", r, (unsigned)s->count,
                 (int)s->mean_mm, (long)s->var_mm2, count, mean, var);
}

static void test_moments_golden(void **state)
{
    k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    (void)state;
    clear_maps();
    /* a 30 x 20 image: 3 x 2 regions */
    /* region 0: 1, 2, 3, 4 -> mean 2.5 -> 3 (tie away), var (4*30 - 100)/16 = 1.25 -> 1 */
    set_px(30, 0, 0, 1); set_px(30, 9, 0, 2); set_px(30, 0, 9, 3); set_px(30, 9, 9, 4);
    /* region 1: -1, -2, -3, -4 -> mean -2.5 -> -3, var 1 */
    set_px(30, 10, 0, -1); set_px(30, 11, 0, -2); set_px(30, 12, 3, -3); set_px(30, 19, 9, -4);
    /* region 2: -3, -3, -2, 0 -> mean -2, var (4*22 - 64)/16 = 1.5 -> 2 (tie away) */
    set_px(30, 20, 0, -3); set_px(30, 21, 1, -3); set_px(30, 22, 2, -2); set_px(30, 29, 9, 0);
    /* region 3: -1, -2 -> mean -1.5 -> -2, var 0.25 -> 0 */
    set_px(30, 0, 10, -1); set_px(30, 5, 15, -2);
    /* region 4: one point 1000 -> 1000, 0 */
    set_px(30, 15, 15, 1000);
    /* region 5: 100 x {0 .. 99}: mean 49.5 -> 50, var (100^2 - 1)/12 = 833.25 -> 833 */
    {
        int x, y;
        for (y = 10; y < 20; y++)
            for (x = 20; x < 30; x++)
                set_px(30, x, y, (int16_t)((y - 10) * 10 + (x - 20)));
    }
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 30, 20 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 4, 3, 1);
    expect_stat(1, &st[1], 4, -3, 1);
    expect_stat(2, &st[2], 4, -2, 2);
    expect_stat(3, &st[3], 2, -2, 0);
    expect_stat(4, &st[4], 1, 1000, 0);
    expect_stat(5, &st[5], 100, 50, 833);
}

static void test_moments_edges_and_empty(void **state)
{
    k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    int i, x, y;
    (void)state;
    /* 25 x 13 all valid at 7: 3 x 2 regions, the last column 5 wide, the last row 3 high */
    clear_maps();
    for (i = 0; i < 25 * 13; i++) { dist[i] = 7; valid[i] = 1; }
    assert_int_equal(K_REGION_MOMENTS_COUNT(25, 13, 10, 10), 6);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 25, 13 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 100, 7, 0);
    expect_stat(1, &st[1], 100, 7, 0);
    expect_stat(2, &st[2], 50, 7, 0);
    expect_stat(3, &st[3], 30, 7, 0);
    expect_stat(4, &st[4], 30, 7, 0);
    expect_stat(5, &st[5], 15, 7, 0);
    /* the partial corner region holds only its own pixels: x in 20..24, y in 10..12 */
    for (y = 10; y < 13; y++)
        for (x = 20; x < 25; x++)
            dist[y * 25 + x] = (int16_t)(x + 100 * y);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 25, 13 }, dist, valid, st), LRV_OK);
    /* x mean 22, y mean 11: mean 1122; var = var_x + 10^4 var_y = 2 + 10^4 * 2/3 = 6668.67 -> 6669 */
    expect_stat(5, &st[5], 15, 1122, 6669);
    expect_stat(4, &st[4], 30, 7, 0);
    /* empty regions: nothing valid (dist is garbage) */
    clear_maps();
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 25, 13 }, dist, valid, st), LRV_OK);
    for (i = 0; i < 6; i++)
        expect_stat(i, &st[i], 0, 0, 0);
    /* a 1 x 1 image, regions larger than the image, non-square regions */
    dist[0] = -5; valid[0] = 9;                     /* any non-zero byte is valid */
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 1, 1 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 1, -5, 0);
    p.region_w = 3; p.region_h = 1;
    clear_maps();
    for (i = 0; i < 7; i++) set_px(7, i, 0, (int16_t)(i * i));
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 7, 1 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 3, 2, 3);                /* 0 1 4: mean 5/3 -> 2, var (3*17 - 25)/9 = 2.89 -> 3 */
    expect_stat(1, &st[1], 3, 17, 43);              /* 9 16 25: mean 16.67 -> 17, var 42.89 -> 43 */
    expect_stat(2, &st[2], 1, 36, 0);               /* the 1-px edge region */
}

static void test_moments_extremes(void **state)
{
    k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    int i, x, y;
    (void)state;
    clear_maps();
    for (i = 0; i < 40 * 20; i++) { dist[i] = 32767; valid[i] = 1; }
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 40, 20 }, dist, valid, st), LRV_OK);
    for (i = 0; i < 8; i++)
        expect_stat(i, &st[i], 100, 32767, 0);
    for (i = 0; i < 40 * 20; i++) dist[i] = -32767;
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 40, 20 }, dist, valid, st), LRV_OK);
    for (i = 0; i < 8; i++)
        expect_stat(i, &st[i], 100, -32767, 0);
    for (i = 0; i < 40 * 20; i++) dist[i] = INT16_MIN;
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 40, 20 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 100, -32768, 0);
    /* checkerboard of +32767 / -32767: mean 0, var 32767^2 = 1073676289 */
    for (y = 0; y < 20; y++)
        for (x = 0; x < 40; x++)
            dist[y * 40 + x] = (int16_t)(((x + y) & 1) ? 32767 : -32767);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 40, 20 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 100, 0, 1073676289L);
    /* +32767 / -32768: mean -0.5 -> -1 (tie away), var 32767.5^2 = 1073709056.25 -> ...56 */
    for (y = 0; y < 20; y++)
        for (x = 0; x < 40; x++)
            dist[y * 40 + x] = (int16_t)(((x + y) & 1) ? 32767 : -32768);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 40, 20 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 100, -1, 1073709056L);   /* 32767.5^2 = 1073709056.25 */
    /* the largest region, 255 x 257 = 65535 pixels alternating -32768, +32767 */
    p.region_w = 255; p.region_h = 257;
    for (i = 0; i < 255 * 257; i++) {
        dist[i] = (int16_t)((i & 1) ? 32767 : -32768);
        valid[i] = 1;
    }
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 255, 257 }, dist, valid, st), LRV_OK);
    {
        /* n = 65535, 32768 at -32768 and 32767 at +32767:
         * sx = -32768^2 + 32767^2 = -65535 -> mean -1 exactly;
         * sxx = 32768^3 + 32767^3; var = sxx / n - 1 */
        int64_t n = 65535, sxx = (int64_t)32768 * 32768 * 32768 + (int64_t)32767 * 32767 * 32767;
        int64_t var = div_round(sxx - n, n);    /* (n sxx - sx^2) / n^2 = sxx / n - 1 */
        expect_stat(0, &st[0], 65535, -1, (long)var);
        assert_int_equal(var, 1073709056L);
    }
    /* everything at -32768 in the largest region: sx = -2^31 + 32768, mean -32768 */
    for (i = 0; i < 255 * 257; i++) dist[i] = INT16_MIN;
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 255, 257 }, dist, valid, st), LRV_OK);
    expect_stat(0, &st[0], 65535, -32768, 0);
}

static void fill_random(uint32_t seed)
{
    int i;
    xs_state = seed;
    for (i = 0; i < W * H; i++) {
        uint32_t r = xs();
        /* plane distances: mostly small, some huge, about 70% valid */
        int32_t v = (r & 0x10u) ? (int32_t)(r >> 16) - 32768 : (int32_t)((r >> 20) & 0x3ffu) - 512;
        dist[i] = (int16_t)v;
        valid[i] = (uint8_t)((r >> 5) % 10u < 7u ? (r >> 8) | 1u : 0u);
    }
    /* a few empty regions */
    for (i = 0; i < 100; i++) {
        int y = 20 + i / 10, x = 40 + i % 10;
        valid[y * W + x] = 0;
    }
}

static void test_moments_random_vs_model_and_ref(void **state)
{
    k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    double wm = 0.0, wv = 0.0;
    int r, empty = 0;
    (void)state;
    fill_random(0xc0ffee11u);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ W, H }, dist, valid, st), LRV_OK);
    assert_int_equal(k_region_moments_s16_ref(&p, (k_dims_t){ W, H }, dist, valid, rf), LRV_OK);
    for (r = 0; r < NR; r++) {
        int rx = r % 52, ry = r / 52;
        k_region_stat_t m;
        double em, ev;
        model_region(W, rx * 10, ry * 10, 10, 10, W, H, &m);
        if (memcmp(&m, &st[r], sizeof m) != 0)
            expect_stat(r, &st[r], m.count, m.mean_mm, m.var_mm2);
        assert_int_equal(rf[r].count, st[r].count);
        em = fabs((double)st[r].mean_mm - rf[r].mean_mm);
        ev = fabs((double)st[r].var_mm2 - rf[r].var_mm2);
        if (em > wm) wm = em;
        if (ev > wv) wv = ev;
        empty += st[r].count == 0;
    }
    assert_int_equal(NR, 52 * 39);           /* 512 / 10 -> 52 columns, the last 2 px wide */
    assert_true(empty >= 1);
    /* rounding only: 0.5, plus double error of the twin (var < 2^31, ~1e-6) */
    if (wm > 0.5 + 1e-9 || wv > 0.5 + 1e-5)
        fail_msg("vs float twin: mean %.6f var %.6f", wm, wv);
    print_message("vs float twin: worst mean %.4f mm, var %.4f mm^2\n", wm, wv);
}

/* Golden FNV-1a over the little-endian outputs; x86-64 value. */
#define GOLD_MOMENTS 0x4fd9ff25u

static void test_moments_golden_hash(void **state)
{
    k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    uint32_t h = 2166136261u;
    int r, pass;
    (void)state;
    fill_random(0x5eed1234u);
    for (pass = 0; pass < 2; pass++) {
        int n;
        p.region_w = pass ? 7 : 10;
        p.region_h = pass ? 13 : 10;
        n = K_REGION_MOMENTS_COUNT(W, H, p.region_w, p.region_h);
        assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ W, H }, dist, valid, st), LRV_OK);
        for (r = 0; r < n; r++) {
            uint8_t b[8];
            uint32_t v = (uint32_t)st[r].var_mm2;
            b[0] = (uint8_t)st[r].count; b[1] = (uint8_t)(st[r].count >> 8);
            b[2] = (uint8_t)(uint16_t)st[r].mean_mm; b[3] = (uint8_t)((uint16_t)st[r].mean_mm >> 8);
            b[4] = (uint8_t)v; b[5] = (uint8_t)(v >> 8); b[6] = (uint8_t)(v >> 16); b[7] = (uint8_t)(v >> 24);
            h = fnv1a(h, b, 8);
        }
    }
    print_message("moments hash 0x%08x\n", (unsigned)h);
    assert_int_equal(h, GOLD_MOMENTS);
}

static void test_moments_bad_input(void **state)
{
    k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    k_region_stat_ref_t r1;
    (void)state;
    assert_int_equal(k_region_moments_s16(NULL, (k_dims_t){ 10, 10 }, dist, valid, st), LRV_ERR_ARG);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, NULL, valid, st), LRV_ERR_ARG);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, dist, NULL, st), LRV_ERR_ARG);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, dist, valid, NULL), LRV_ERR_ARG);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 0, 10 }, dist, valid, st), LRV_ERR_SIZE);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 0 }, dist, valid, st), LRV_ERR_SIZE);
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ K_REGION_MOMENTS_MAX_DIM + 1, 1 }, dist, valid, st),
                     LRV_ERR_SIZE);
    p.region_w = 0;
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, dist, valid, st), LRV_ERR_SIZE);
    p.region_w = 256; p.region_h = 256;                     /* 65536 > 65535 */
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, dist, valid, st), LRV_ERR_SIZE);
    p.region_w = 65536; p.region_h = 1;
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, dist, valid, st), LRV_ERR_SIZE);
    p.region_w = 1 << 16; p.region_h = 1 << 16;             /* product overflows int */
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, dist, valid, st), LRV_ERR_SIZE);
    assert_int_equal(k_region_moments_s16_ref(&p, (k_dims_t){ 10, 10 }, dist, valid, &r1), LRV_ERR_SIZE);
    p.region_w = 65535; p.region_h = 1;
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ 10, 10 }, dist, valid, st), LRV_OK);
    assert_int_equal(k_region_moments_s16_ref(NULL, (k_dims_t){ 10, 10 }, dist, valid, &r1), LRV_ERR_ARG);
}

static void test_moments_no_heap(void **state)
{
    k_region_moments_params_t p = K_REGION_MOMENTS_PARAMS_DEFAULT;
    (void)state;
    lrv_heap_guard_arm();
    assert_int_equal(k_region_moments_s16(&p, (k_dims_t){ W, H }, dist, valid, st), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_moments_golden),
        cmocka_unit_test(test_moments_edges_and_empty),
        cmocka_unit_test(test_moments_extremes),
        cmocka_unit_test(test_moments_random_vs_model_and_ref),
        cmocka_unit_test(test_moments_golden_hash),
        cmocka_unit_test(test_moments_bad_input),
        cmocka_unit_test(test_moments_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
