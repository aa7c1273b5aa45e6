/* test_bands.c - the distance band table (src/bands.h) and its two readers:
 * the table's values, the pyramid's band accessors and rows, and the
 * supervisor's sup_band_of_range / sup_band_window, which must all cut the
 * same bands (train/serve: the windows the supervisor labels are the
 * pyramid's windows). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bands.h"
#include "pyramid.h"
#include "sup.h"
#include "lrv_test_scene.h"

/* SPEC 4's edges and the exact 6.7^((6-k)/6) (no libm: bit-identical everywhere) */
static const float edges[BAND_COUNT + 1] = { 4.0f, 11.0f, 17.5f, 27.8f, 44.2f, 70.4f, 112.0f, 1e30f };
static const double sub_exact[BAND_COUNT] = { 6.7, 4.879728608619393, 3.55399273041471, 2.588435821108957,
                                              1.885203631020986, 1.3730271778158603, 1.0 };
/* sup_band_window of each band, by hand: floor(25 s + 0.5) x floor(12 s + 0.5) */
static const int win_w[BAND_COUNT] = { 168, 122, 89, 65, 47, 34, 25 };
static const int win_h[BAND_COUNT] = { 80, 59, 43, 31, 23, 16, 12 };

static void test_bands_table(void **state)
{
    (void)state;
    assert_int_equal(BAND_COUNT, PYR_ROWS);
    assert_int_equal(BAND_COUNT, SUP_BANDS);
    for (int k = 0; k < BAND_COUNT; k++) {
        assert_true(band_table[k].near_m == edges[k]);
        assert_true(band_table[k].far_m == edges[k + 1]);
        assert_true(band_table[k].sub == (float)sub_exact[k]);   /* the nearest float */
    }
    assert_true(band_table[0].sub == 6.7f && band_table[BAND_COUNT - 1].sub == 1.0f);
}

/* The pyramid's accessors are the table; out of range 0. */
static void test_bands_pyramid(void **state)
{
    (void)state;
    for (int k = 0; k < PYR_ROWS; k++) {
        assert_true(pyr_band_scale(k) == band_table[k].sub);
        assert_true(pyr_band_near_m(k) == band_table[k].near_m);
        assert_true(pyr_band_far_m(k) == band_table[k].far_m);
    }
    assert_true(pyr_band_scale(-1) == 0.0f && pyr_band_scale(PYR_ROWS) == 0.0f);
    assert_true(pyr_band_near_m(PYR_ROWS) == 0.0f && pyr_band_far_m(-1) == 0.0f);
}

/* The supervisor's band of a range is the table's band holding it, and its
 * window is the pyramid's 12x25 window at the band's subsampling. */
static void test_bands_sup_agrees(void **state)
{
    (void)state;
    for (int k = 0; k < SUP_BANDS; k++) {
        const float lo = pyr_band_near_m(k), hi = pyr_band_far_m(k);
        if (k > 0) assert_int_equal(sup_band_of_range(lo), k);
        assert_int_equal(sup_band_of_range(nextafterf(hi, 0.0f)), k);
        assert_int_equal(sup_band_of_range(sqrtf(lo * (k < SUP_BANDS - 1 ? hi : lo))), k);
        if (k < SUP_BANDS - 1) assert_int_equal(sup_band_of_range(hi), k + 1);
        int w = 0, h = 0;
        sup_band_window(k, &w, &h);
        assert_int_equal(w, (int)floorf(25.0f * pyr_band_scale(k) + 0.5f));
        assert_int_equal(h, (int)floorf(12.0f * pyr_band_scale(k) + 0.5f));
        assert_int_equal(w, win_w[k]);
        assert_int_equal(h, win_h[k]);
    }
    assert_int_equal(sup_band_of_range(0.0f), 0);
    assert_int_equal(sup_band_of_range(1e6f), SUP_BANDS - 1);
    int w = 0, h = 0;
    sup_band_window(-3, &w, &h);   /* clamped */
    assert_int_equal(w, win_w[0]);
    sup_band_window(SUP_BANDS, &w, &h);
    assert_int_equal(h, win_h[SUP_BANDS - 1]);
}

/* A real pyramid on flat ground: row k's scale is band k's sub and its
 * anchor depth lies in the supervisor's band k. */
static void test_bands_pyramid_rows(void **state)
{
    (void)state;
    static pyr_state_t s;
    static uint8_t img[512 * 384 * 3];
    pyr_cfg_t cfg;
    static pyr_out_t out;
    const k_plane_t flat = { { 0.0f, 0.0f, 1.0f }, 0.0f };
    pyr_cfg_default(&cfg);
    lrv_test_rig_cam(&cfg.cam);
    assert_int_equal(pyr_init(&s, &cfg), LRV_OK);
    const pyr_in_t in = { { 0, 0, 0 }, 512, 384, img, flat };
    assert_int_equal(pyr_step(&s, &in, &out), LRV_OK);
    for (int k = 0; k < PYR_ROWS; k++) {
        const pyr_row_t *r = &out.rows[k];
        assert_true(r->scale == band_table[k].sub);
        assert_int_equal(sup_band_of_range(r->anchor_depth_m), k);
    }
    assert_true(out.rows[PYR_ROWS - 1].anchor_depth_m == band_table[PYR_ROWS - 1].near_m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bands_table),
        cmocka_unit_test(test_bands_pyramid),
        cmocka_unit_test(test_bands_sup_agrees),
        cmocka_unit_test(test_bands_pyramid_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
