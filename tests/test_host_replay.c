/* test_host_replay.c - the lrv-replay evaluation (platform/eval/lrv_replay_eval.h)
 * and its replay driver (platform/eval/lrv_replay_run.h), on synthetic cases
 * whose answers are counted by hand:
 *  - bands: the edges of 0-12, 12-30, 30-60, 60-100, 100+ m;
 *  - classifier painting: axis-aligned unit-scale window quads, every pixel
 *    a row's windows reach painted by the window of nearest centre column
 *    (ties to the lower), the row of nearest anchor line owning overlaps
 *    (the farthest row's anchor: its bottom edge),
 *    an owner without a class painting nothing; a rotated window;
 *  - stereo-label tiles: the central w/2 x h/2 tile of the capped label
 *    rectangle, overlaps to the nearest tile centre, each pixel once; a
 *    known label error, coverage and classifier-on-label-pixels figure;
 *  - GT range: a level rig 1.5 m up, pixels at known depth and bearing;
 *  - error: a GT class image vs painted images with a known number of
 *    disagreeing pixels in each band and class;
 *  - balanced error, lethal recall and precision of a hand-built
 *    confusion, overall, by band, pooled and in the degenerate cases;
 *  - adaptation: levels and frames-to-recover of known per-frame series;
 *  - the driver on logs written here (a ray-cast box scene of the slow
 *    loop's suite with analytic ground truth): state carried from one log
 *    into the next, the per-frame series, a corrupt record (CRC) and an
 *    undecodable one reported and skipped, a log of another rig refused,
 *    the label rectangles the same as the ones the loop labelled. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "eval/lrv_replay_eval.h"
#include "eval/lrv_replay_run.h"
#include "lrv_test_scene.h"
#include "rbf_centres.h"
#include "w0_rbf.h"

#define TW 64
#define TH 128

static void test_bands(void **state)
{
    (void)state;
    assert_int_equal(lrv_rp_band(0.0), 0);
    assert_int_equal(lrv_rp_band(11.999), 0);
    assert_int_equal(lrv_rp_band(12.0), 1);
    assert_int_equal(lrv_rp_band(29.99), 1);
    assert_int_equal(lrv_rp_band(30.0), 2);
    assert_int_equal(lrv_rp_band(60.0), 3);
    assert_int_equal(lrv_rp_band(99.9), 3);
    assert_int_equal(lrv_rp_band(100.0), 4);
    assert_int_equal(lrv_rp_band(1e6), 4);
    assert_int_equal(lrv_rp_band(-1.0), -1);
    assert_int_equal(lrv_rp_band(NAN), -1);
    assert_string_equal(lrv_rp_band_name(0), "0-12");
    assert_string_equal(lrv_rp_band_name(4), "100+");
    assert_string_equal(lrv_rp_band_name(5), "?");
}

/* Window of row `row`, column j: pyramid (x, y) -> image (x0 + 4j + x, y0 + y). */
static void axis_window(pyr_window_t *w, int row, int j, float x0, float y0)
{
    memset(w, 0, sizeof *w);
    w->row = (int8_t)row;
    w->col = (int16_t)j;
    const float l = x0 + 4.0f * j, r = l + 25.0f;
    w->quad[0][0] = l; w->quad[0][1] = y0;
    w->quad[1][0] = r; w->quad[1][1] = y0;
    w->quad[2][0] = r; w->quad[2][1] = y0 + 12.0f;
    w->quad[3][0] = l; w->quad[3][1] = y0 + 12.0f;
}

static uint8_t img[TW * TH];

/* Row 0: windows j = 0, 1, 2 at (0, 100) (image columns 0..32, rows
 * 100..111); row 1: window 0 at (0, 94) (columns 0..24, rows 94..105).
 * Owning window in a row: centre columns 12.5, 16.5, 20.5 -> pixel centre
 * u + 0.5 <= 14.5 (tie) -> j 0: u 0..14; u 15..18 -> j 1 (18.5 ties to 1);
 * u 19..32 -> j 2 (the last window owns the row's end).  Owning row: row 0's
 * centre line is image v 106, row 1's v 100, both 6 pixels half height, so
 * v + 0.5 - 100 vs 106: rows 94..102 to row 1 where it reaches (u <= 24),
 * 103..111 to row 0; rows 100..102 of u 25..32 only row 0 reaches.
 * A row-2 window of class LRV_CLASS_NONE owns pixels and paints none. */
static void test_paint_owner(void **state)
{
    (void)state;
    pyr_window_t win[5];
    uint8_t cls[5] = { LRV_CLASS_GROUND, LRV_CLASS_OBSTACLE, LRV_CLASS_SUPER_GROUND, LRV_CLASS_FOOTLINE, LRV_CLASS_NONE };
    for (int j = 0; j < 3; j++) axis_window(&win[j], 0, j, 0.0f, 100.0f);
    axis_window(&win[3], 1, 0, 0.0f, 94.0f);
    axis_window(&win[4], 2, 0, 30.0f, 10.0f);
    lrv_rp_paint(win, cls, 5, TW, TH, img);
    int64_t painted = 0;
    for (int v = 0; v < TH; v++)
        for (int u = 0; u < TW; u++) {
            const uint8_t c = img[v * TW + u];
            uint8_t want = LRV_CLASS_NONE;
            const uint8_t row0 = u <= 14 ? LRV_CLASS_GROUND : u <= 18 ? LRV_CLASS_OBSTACLE : LRV_CLASS_SUPER_GROUND;
            if (v >= 94 && v <= 102 && u <= 24) want = LRV_CLASS_FOOTLINE;
            else if (v >= 100 && v <= 111 && u <= 32) want = row0;
            if (c != want) fail_msg("pixel (%d, %d) is %d, not %d", u, v, c, want);
            painted += c != LRV_CLASS_NONE;
        }
    assert_int_equal(painted, 9 * 25 + 3 * 8 + 9 * 33);
    /* an owner without a class leaves its pixels unpainted: no fall-back to a neighbour */
    cls[1] = LRV_CLASS_NONE;
    lrv_rp_paint(win, cls, 4, TW, TH, img);
    for (int u = 0; u < TW; u++) assert_int_equal(img[108 * TW + u], u <= 14 ? LRV_CLASS_GROUND : u <= 18 ? LRV_CLASS_NONE : u <= 32 ? LRV_CLASS_SUPER_GROUND : LRV_CLASS_NONE);
    /* the table order does not matter: the row of lowest col gives the map */
    pyr_window_t rev[3] = { win[2], win[1], win[0] };
    const uint8_t rc[3] = { LRV_CLASS_SUPER_GROUND, LRV_CLASS_OBSTACLE, LRV_CLASS_GROUND };
    lrv_rp_paint(rev, rc, 3, TW, TH, img);
    for (int u = 0; u < TW; u++) assert_int_equal(img[104 * TW + u], u <= 14 ? LRV_CLASS_GROUND : u <= 18 ? LRV_CLASS_OBSTACLE : u <= 32 ? LRV_CLASS_SUPER_GROUND : LRV_CLASS_NONE);
    /* the farthest row's anchor is its bottom edge (the 112 m line): row 6 at
     * (0, 80) (rows 80..91, line at v 92, extent 12 above it), row 5 at
     * (0, 88) (rows 88..99, centre line v 94, half height 6).  Over the
     * overlap 88..91, (92 - (v + 0.5)) / 12 < (94 - (v + 0.5)) / 6: row 6
     * owns all it reaches (a symmetric rule about y = 6 would give 90, 91
     * to row 5). */
    pyr_window_t far[2];
    axis_window(&far[0], 6, 0, 0.0f, 80.0f);
    axis_window(&far[1], 5, 0, 0.0f, 88.0f);
    const uint8_t fc[2] = { LRV_CLASS_SUPER_OBSTACLE, LRV_CLASS_GROUND };
    lrv_rp_paint(far, fc, 2, TW, TH, img);
    for (int v = 70; v < 110; v++)
        assert_int_equal(img[v * TW + 3], v < 80 ? LRV_CLASS_NONE : v <= 91 ? LRV_CLASS_SUPER_OBSTACLE : v <= 99 ? LRV_CLASS_GROUND : LRV_CLASS_NONE);
    /* NULL and empty inputs: all unclassified */
    memset(img, 7, sizeof img);
    lrv_rp_paint(NULL, cls, 3, TW, TH, img);
    for (int i = 0; i < TW * TH; i++) assert_int_equal(img[i], LRV_CLASS_NONE);
    memset(img, 7, sizeof img);
    lrv_rp_paint(win, cls, 0, TW, TH, img);
    for (int i = 0; i < TW * TH; i++) assert_int_equal(img[i], LRV_CLASS_NONE);
}

/* The painting's floor and the all-traversable reference on a hand-counted
 * case: two row-0 windows; window 0 owns columns 0..14 of rows 100..111,
 * window 1 columns 15..28.  GT lethal on columns 0..4 (window 0: 5 of 15,
 * majority traversable: 5 x 12 wrong) and 18..28 (window 1: 11 of 14,
 * majority lethal: its 3 traversable columns x 12 wrong); lethal pixels
 * outside every window are not counted. */
static void test_eval_floor(void **state)
{
    (void)state;
    static uint8_t gt[TW * TH];
    static float range[TW * TH];
    static int16_t owner[TW * TH];
    int32_t scratch[4];
    pyr_window_t win[2];
    for (int j = 0; j < 2; j++) axis_window(&win[j], 0, j, 0.0f, 100.0f);
    for (int i = 0; i < TW * TH; i++) {
        const int u = i % TW;
        gt[i] = (u <= 4 || u >= 18) ? LRV_GT_LETHAL : LRV_GT_TRAVERSABLE;
        range[i] = 5.0f;
    }
    lrv_rp_paint_owner(win, 2, TW, TH, owner);
    int64_t owned[2] = { 0, 0 };
    for (int i = 0; i < TW * TH; i++)
        if (owner[i] >= 0) owned[owner[i]]++;
    assert_int_equal(owned[0], 15 * 12);
    assert_int_equal(owned[1], 14 * 12);
    lrv_rp_eval_t e;
    memset(&e, 0, sizeof e);
    lrv_rp_eval_floor(gt, range, owner, 2, TW * TH, scratch, &e);
    assert_int_equal(e.floor.px, 29 * 12);
    assert_int_equal(e.floor.wrong, (5 + 3) * 12);
    assert_int_equal(e.floor.band_wrong[0], (5 + 3) * 12);
    assert_int_equal(e.trav.px, 29 * 12);
    assert_int_equal(e.trav.wrong, (5 + 11) * 12);
    /* a tie goes to traversable: window 1 with 7 lethal of 14 columns */
    for (int i = 0; i < TW * TH; i++) {
        const int u = i % TW;
        gt[i] = (u >= 22) ? LRV_GT_LETHAL : LRV_GT_TRAVERSABLE;
    }
    memset(&e, 0, sizeof e);
    lrv_rp_eval_floor(gt, range, owner, 2, TW * TH, scratch, &e);
    assert_int_equal(e.floor.wrong, 7 * 12);
    /* uncounted ranges drop out; NULL inputs add nothing */
    for (int i = 0; i < TW * TH; i++) range[i] = -1.0f;
    memset(&e, 0, sizeof e);
    lrv_rp_eval_floor(gt, range, owner, 2, TW * TH, scratch, &e);
    assert_int_equal(e.floor.px, 0);
    lrv_rp_eval_floor(NULL, range, owner, 2, TW * TH, scratch, &e);
    lrv_rp_eval_floor(gt, range, owner, 2, TW * TH, NULL, &e);
    assert_int_equal(e.floor.px + e.trav.px, 0);
}

/* A window rotated by 90 degrees: pyramid x runs down the image, y runs
 * left.  TL (40, 0), TR (40, 25), BR (28, 25), BL (28, 0): x in [0, 25) is
 * image v in [0, 25) -> rows 0..24, and y in [0, 12) is image u in (28, 40]
 * -> pixel centres 28.5 .. 39.5 -> columns 28..39: 300 pixels. */
static void test_paint_rotated(void **state)
{
    (void)state;
    pyr_window_t w;
    memset(&w, 0, sizeof w);
    const float q[4][2] = { { 40, 0 }, { 40, 25 }, { 28, 25 }, { 28, 0 } };
    memcpy(w.quad, q, sizeof q);
    const uint8_t c = LRV_CLASS_SUPER_OBSTACLE;
    lrv_rp_paint(&w, &c, 1, TW, TH, img);
    int n = 0;
    for (int v = 0; v < TH; v++)
        for (int u = 0; u < TW; u++) {
            const int in = v <= 24 && u >= 28 && u <= 39;
            assert_int_equal(img[v * TW + u], in ? LRV_CLASS_SUPER_OBSTACLE : LRV_CLASS_NONE);
            n += in;
        }
    assert_int_equal(n, 300);
    /* a degenerate quad paints nothing */
    memset(w.quad, 0, sizeof w.quad);
    lrv_rp_paint(&w, &c, 1, TW, TH, img);
    for (int i = 0; i < TW * TH; i++) assert_int_equal(img[i], LRV_CLASS_NONE);
}

static void rect_window(pyr_window_t *w, int row, int j, int x, int y, int rw, int rh)
{
    memset(w, 0, sizeof *w);
    w->row = (int8_t)row;
    w->col = (int16_t)j;
    w->rect.x = (int16_t)x;
    w->rect.y = (int16_t)y;
    w->rect.w = (int16_t)rw;
    w->rect.h = (int16_t)rh;
}

/* The label rectangle: capped at 255 around the same centre (slowloop.c's
 * cap_rect), at least 1. */
static void test_label_rect(void **state)
{
    (void)state;
    const sup_rect_t a = lrv_rp_label_rect((sup_rect_t){ -30, 5, 300, 40 });
    assert_int_equal(a.x, -30 + 22);
    assert_int_equal(a.w, 255);
    assert_int_equal(a.y, 5);
    assert_int_equal(a.h, 40);
    const sup_rect_t b = lrv_rp_label_rect((sup_rect_t){ 0, 10, 8, 260 });
    assert_int_equal(b.y, 12);
    assert_int_equal(b.h, 255);
    assert_int_equal(b.w, 8);
    const sup_rect_t c = lrv_rp_label_rect((sup_rect_t){ 3, 4, 0, -2 });
    assert_int_equal(c.w, 1);
    assert_int_equal(c.h, 1);
}

static uint8_t lab_tile[TW * TH];
static float tile_dist[TW * TH];

/* Window A rect (0, 40, 32, 16): tile columns 8..23, rows 44..51, centre
 * (16, 48); window B rect (12, 40, 32, 16): tile 20..35, rows 44..51, centre
 * (28, 48).  Same sizes, so the overlap 20..23 splits at the midpoint 22:
 * u + 0.5 < 22 -> A (u 20, 21), > 22 -> B (u 22, 23).  Window C of another
 * row, rect (40, 0, 300, 30): capped to x 62, w 255 -> tile 125.. : off this
 * 64-wide image; rows 7..21 hold nothing either.  Window D: LRV_CLASS_NONE, no
 * tile.  Window E rect (-20, 100, 40, 20): tile -10..9 clipped to 0..9,
 * rows 105..114. */
static void test_paint_label_tiles(void **state)
{
    (void)state;
    pyr_window_t win[5];
    rect_window(&win[0], 0, 0, 0, 40, 32, 16);
    rect_window(&win[1], 0, 1, 12, 40, 32, 16);
    rect_window(&win[2], 1, 0, 40, 0, 300, 30);
    rect_window(&win[3], 1, 1, 0, 60, 32, 16);
    rect_window(&win[4], 2, 0, -20, 100, 40, 20);
    const uint8_t cls[5] = { LRV_CLASS_OBSTACLE, LRV_CLASS_GROUND, LRV_CLASS_FOOTLINE, LRV_CLASS_NONE, LRV_CLASS_SUPER_GROUND };
    lrv_rp_paint_tiles(win, cls, 5, TW, TH, lab_tile, tile_dist);
    int n = 0;
    for (int v = 0; v < TH; v++)
        for (int u = 0; u < TW; u++) {
            uint8_t want = LRV_CLASS_NONE;
            if (v >= 44 && v <= 51 && u >= 8 && u <= 21) want = LRV_CLASS_OBSTACLE;
            else if (v >= 44 && v <= 51 && u >= 22 && u <= 35) want = LRV_CLASS_GROUND;
            else if (v >= 105 && v <= 114 && u <= 9) want = LRV_CLASS_SUPER_GROUND;
            if (lab_tile[v * TW + u] != want) fail_msg("pixel (%d, %d) is %d, not %d", u, v, lab_tile[v * TW + u], want);
            n += want != LRV_CLASS_NONE;
        }
    assert_int_equal(n, 8 * 28 + 10 * 10);
    /* an exact tie (tile centres 16 and 19, pixel 17 at 17.5): the earlier window */
    rect_window(&win[1], 0, 1, 3, 40, 32, 16);
    lrv_rp_paint_tiles(win, cls, 2, TW, TH, lab_tile, tile_dist);
    for (int u = 0; u < TW; u++)
        assert_int_equal(lab_tile[48 * TW + u], u >= 8 && u <= 17 ? LRV_CLASS_OBSTACLE : u >= 18 && u <= 26 ? LRV_CLASS_GROUND : LRV_CLASS_NONE);
    /* NULL scratch: nothing */
    lrv_rp_paint_tiles(win, cls, 5, TW, TH, lab_tile, NULL);
    for (int i = 0; i < TW * TH; i++) assert_int_equal(lab_tile[i], LRV_CLASS_NONE);
}

/* Level rig: camera 1.5 m above the body origin looking along body x;
 * camera (x right, y down, z forward) -> body (z, -x, -y) + (0, 0, 1.5). */
static void level_cam(sup_cam_t *c)
{
    memset(c, 0, sizeof *c);
    c->width = TW;
    c->height = TH;
    c->fx = c->fy = 100.0f;
    c->cx = 32.0f;
    c->cy = 64.0f;
    const float R[9] = { 0, 0, 1, -1, 0, 0, 0, -1, 0 };
    memcpy(c->R_body_cam, R, sizeof R);
    c->t_body_cam[2] = 1.5f;
}

static float depth[TW * TH], range_img[TW * TH];
static uint16_t obj[TW * TH];
static uint8_t mat[TW * TH], gtc[TW * TH];

static void test_gt_range(void **state)
{
    (void)state;
    sup_cam_t cam;
    level_cam(&cam);
    for (int i = 0; i < TW * TH; i++) { depth[i] = 0.0f; gtc[i] = LRV_GT_SKY; }
    /* (32, 70): on the axis column, depth 20 -> range 20 */
    depth[70 * TW + 32] = 20.0f; gtc[70 * TW + 32] = LRV_GT_TRAVERSABLE;
    /* (7, 70): x_c = 20 (7 - 32) / 100 = -5 -> body y = 5, x = 20 -> range sqrt(425) */
    depth[70 * TW + 7] = 20.0f; gtc[70 * TW + 7] = LRV_GT_LETHAL;
    /* lethal but no depth, sky with depth, unknown: not counted */
    gtc[71 * TW + 7] = LRV_GT_LETHAL;
    depth[72 * TW + 7] = 50.0f;
    depth[73 * TW + 7] = 50.0f; gtc[73 * TW + 7] = LRV_GT_UNKNOWN;
    const lrv_gt_frame_t gt = { 0, LRV_RES_HIGH, TW, TH, 0, depth, obj, mat, gtc };
    assert_int_equal(lrv_rp_gt_range(&cam, &gt, range_img), 2);
    assert_float_equal(range_img[70 * TW + 32], 20.0f, 1e-4);
    assert_float_equal(range_img[70 * TW + 7], sqrtf(425.0f), 1e-4);
    assert_float_equal(range_img[71 * TW + 7], -1.0f, 0.0f);
    assert_float_equal(range_img[72 * TW + 7], -1.0f, 0.0f);
    assert_float_equal(range_img[73 * TW + 7], -1.0f, 0.0f);
    const lrv_gt_frame_t bad = { 0, LRV_RES_HIGH, TW, TH - 1, 0, depth, obj, mat, gtc };
    assert_int_equal(lrv_rp_gt_range(&cam, &bad, range_img), -1);
}

static uint8_t cls_img[TW * TH], lab_img[TW * TH];

/* 5 image rows, one per band (ranges 5, 20, 45, 80, 150 m), 64 pixels each,
 * all GT pixels; row b: the first 10 + b pixels lethal, the rest
 * traversable.  Classifier: row b covers its first 40 pixels, all called
 * ground (super-ground in odd columns): wrong exactly on the 10 + b lethal
 * ones.  Labels: row b covers its first 10 + b pixels, called footline
 * (lethal): never wrong, except band 4 where they are called ground: 14
 * wrong.  Two more rows: sky (never counted), and a GT row without range. */
static void test_error_counts(void **state)
{
    (void)state;
    static const float rb[5] = { 5.0f, 20.0f, 45.0f, 80.0f, 150.0f };
    const int n = 7 * TW;
    for (int b = 0; b < 5; b++)
        for (int u = 0; u < TW; u++) {
            const int i = b * TW + u;
            gtc[i] = u < 10 + b ? LRV_GT_LETHAL : LRV_GT_TRAVERSABLE;
            range_img[i] = rb[b];
            cls_img[i] = u < 40 ? (u & 1 ? LRV_CLASS_SUPER_GROUND : LRV_CLASS_GROUND) : LRV_CLASS_NONE;
            lab_img[i] = u < 10 + b ? (b == 4 ? LRV_CLASS_GROUND : LRV_CLASS_FOOTLINE) : LRV_CLASS_NONE;
        }
    for (int u = 0; u < TW; u++) {
        gtc[5 * TW + u] = LRV_GT_SKY; range_img[5 * TW + u] = 30.0f;
        cls_img[5 * TW + u] = LRV_CLASS_OBSTACLE; lab_img[5 * TW + u] = LRV_CLASS_OBSTACLE;
        gtc[6 * TW + u] = LRV_GT_LETHAL; range_img[6 * TW + u] = -1.0f;
        cls_img[6 * TW + u] = LRV_CLASS_GROUND; lab_img[6 * TW + u] = LRV_CLASS_GROUND;
    }
    lrv_rp_eval_t acc;
    memset(&acc, 0, sizeof acc);
    lrv_rp_eval_frame(gtc, range_img, cls_img, lab_img, n, &acc);
    lrv_rp_eval_frame(gtc, range_img, cls_img, lab_img, n, &acc);   /* twice: counts double */
    assert_int_equal(acc.frames, 2);
    assert_int_equal(acc.gt_px, 2 * 5 * TW);
    for (int b = 0; b < 5; b++) {
        assert_int_equal(acc.gt_band_px[b], 2 * TW);
        assert_int_equal(acc.cls.band_px[b], 2 * 40);
        assert_int_equal(acc.cls.band_wrong[b], 2 * (10 + b));
        assert_int_equal(acc.lab.band_px[b], 2 * (10 + b));
        assert_int_equal(acc.lab.band_wrong[b], b == 4 ? 2 * 14 : 0);
        assert_float_equal(lrv_rp_error(&acc.cls, b, b), (10.0 + b) / 40.0, 1e-12);
    }
    assert_int_equal(acc.cls.px, 2 * 200);
    assert_int_equal(acc.cls.wrong, 2 * 60);
    assert_float_equal(lrv_rp_error(&acc.cls, 0, 4), 60.0 / 200.0, 1e-12);
    assert_float_equal(lrv_rp_error(&acc.cls, 1, 4), 50.0 / 160.0, 1e-12);   /* far */
    assert_int_equal(lrv_rp_pixels(&acc.cls, 1, 4), 2 * 160);
    assert_int_equal(acc.lab.px, 2 * 60);
    assert_float_equal(lrv_rp_error(&acc.lab, 0, 4), 14.0 / 60.0, 1e-12);
    assert_float_equal(lrv_rp_error(&acc.lab, -3, 99), 14.0 / 60.0, 1e-12);   /* clamped */
    /* by painted class: ground in even columns, super-ground in odd ones, wrong
     * on the lethal columns 0 .. 9 + b: 31 even and 29 odd of them over b */
    assert_int_equal(acc.cls.class_px[LRV_CLASS_GROUND], 2 * 5 * 20);
    assert_int_equal(acc.cls.class_wrong[LRV_CLASS_GROUND], 2 * 31);
    assert_int_equal(acc.cls.class_px[LRV_CLASS_SUPER_GROUND], 2 * 5 * 20);
    assert_int_equal(acc.cls.class_wrong[LRV_CLASS_SUPER_GROUND], 2 * 29);
    assert_float_equal(lrv_rp_class_error(&acc.cls, LRV_CLASS_GROUND), 31.0 / 100.0, 1e-12);
    assert_float_equal(lrv_rp_class_error(&acc.cls, LRV_CLASS_OBSTACLE), 0.0, 0.0);
    assert_float_equal(lrv_rp_class_error(&acc.cls, 9), 0.0, 0.0);
    assert_int_equal(acc.lab.class_px[LRV_CLASS_FOOTLINE], 2 * 46);
    assert_int_equal(acc.lab.class_wrong[LRV_CLASS_FOOTLINE], 0);
    assert_int_equal(acc.lab.class_wrong[LRV_CLASS_GROUND], 2 * 14);
    /* the classifier on the label pixels: ground on lethal pixels, all wrong */
    assert_int_equal(acc.cls_on_lab.px, 2 * 60);
    assert_int_equal(acc.cls_on_lab.wrong, 2 * 60);
    /* adding evaluations adds counts */
    lrv_rp_eval_t sum;
    memset(&sum, 0, sizeof sum);
    lrv_rp_eval_add(&sum, &acc);
    lrv_rp_eval_add(&sum, &acc);
    assert_int_equal(sum.frames, 4);
    assert_int_equal(sum.gt_px, 4 * 5 * TW);
    assert_int_equal(sum.cls.band_wrong[3], 4 * 13);
    assert_int_equal(sum.lab.class_px[LRV_CLASS_GROUND], 4 * 14);
    assert_int_equal(sum.cls_on_lab.wrong, 4 * 60);
    /* nothing covered: error 0, not NaN */
    lrv_rp_eval_t none;
    memset(&none, 0, sizeof none);
    lrv_rp_eval_frame(gtc, range_img, NULL, NULL, n, &none);
    assert_int_equal(none.gt_px, 5 * TW);
    assert_int_equal(none.cls.px, 0);
    assert_float_equal(lrv_rp_error(&none.cls, 0, 4), 0.0, 0.0);
}

/* The stereo-label figure on a known case: window A (rect (0, 40, 32, 16),
 * tile columns 8..23, rows 44..51: 128 pixels) labelled obstacle over GT
 * lethal in columns 8..15 and traversable in 16..23; window B (rect
 * (32, 40, 32, 16), tile 40..55) labelled ground over traversable except
 * lethal columns 52..55.  Wrong: A's 64 traversable pixels, B's 32 lethal
 * ones: 96 of 256.  Every pixel is GT at 5 m, so coverage is 256 / (64 128).
 * The classifier says obstacle everywhere: on the label pixels it is wrong
 * on the 64 + 96 traversable ones; over the image on every traversable
 * pixel (all but the 64 + 32 lethal). */
/* Balanced error, lethal recall and precision from a hand-built confusion:
 * one row of 100 pixels per band b (range 5, 20, 45, 80, 150 m); band 0:
 * 20 lethal GT pixels, 15 called lethal (tp 15, fn 5), 80 traversable, 8
 * called lethal (fp 8, tn 72); band 1: the same; bands 2..3: all
 * traversable GT, called traversable (tn 100 each); band 4: 50 lethal all
 * called traversable (fn 50), 50 traversable all called lethal (fp 50). */
static void test_balanced_metrics(void **state)
{
    (void)state;
    enum { N = 5 * 100 };
    static uint8_t bgt[N], bcls[N];
    static float brange[N];
    static const float r_of[5] = { 5.0f, 20.0f, 45.0f, 80.0f, 150.0f };
    for (int b = 0; b < 5; b++)
        for (int u = 0; u < 100; u++) {
            const int i = b * 100 + u;
            brange[i] = r_of[b];
            int gl = 0, cl = 0;
            if (b <= 1) {
                gl = u < 20;
                cl = u < 15 || (u >= 20 && u < 28);
            } else if (b == 4) {
                gl = u < 50;
                cl = !gl;
            }
            bgt[i] = gl ? LRV_GT_LETHAL : LRV_GT_TRAVERSABLE;
            bcls[i] = cl ? (u & 1 ? LRV_CLASS_OBSTACLE : LRV_CLASS_FOOTLINE)
                            : (u & 1 ? LRV_CLASS_GROUND : LRV_CLASS_SUPER_GROUND);
        }
    lrv_rp_eval_t acc;
    memset(&acc, 0, sizeof acc);
    lrv_rp_eval_frame(bgt, brange, bcls, NULL, N, &acc);
    assert_int_equal(acc.cls.gt_lethal, 20 + 20 + 50);
    assert_int_equal(acc.cls.missed, 5 + 5 + 50);
    lrv_rp_confusion_t c = lrv_rp_confusion(&acc.cls, 0, 0);
    assert_int_equal(c.tp, 15);
    assert_int_equal(c.fn, 5);
    assert_int_equal(c.fp, 8);
    assert_int_equal(c.tn, 72);
    /* band 0: (5/20 + 8/80) / 2 = 0.175; recall 15/20; precision 15/23 */
    assert_float_equal(lrv_rp_balanced_error(&c), 0.175, 1e-12);
    assert_float_equal(lrv_rp_lethal_recall(&c), 0.75, 1e-12);
    assert_float_equal(lrv_rp_lethal_precision(&c), 15.0 / 23.0, 1e-12);
    /* bands 2..3: no lethal GT, nothing called lethal: the traversable rate alone */
    c = lrv_rp_confusion(&acc.cls, 2, 3);
    assert_int_equal(c.tn, 200);
    assert_int_equal(c.tp + c.fn + c.fp, 0);
    assert_float_equal(lrv_rp_balanced_error(&c), 0.0, 0.0);
    assert_float_equal(lrv_rp_lethal_recall(&c), 0.0, 0.0);
    assert_float_equal(lrv_rp_lethal_precision(&c), 0.0, 0.0);
    /* band 4: everything wrong */
    c = lrv_rp_confusion(&acc.cls, 4, 4);
    assert_float_equal(lrv_rp_balanced_error(&c), 1.0, 1e-12);
    assert_float_equal(lrv_rp_lethal_recall(&c), 0.0, 0.0);
    assert_float_equal(lrv_rp_lethal_precision(&c), 0.0, 0.0);
    /* overall: tp 30, fn 60, fp 66, tn 344: (60/90 + 66/410) / 2 */
    c = lrv_rp_confusion(&acc.cls, 0, 4);
    assert_int_equal(c.tp, 30);
    assert_int_equal(c.fn, 60);
    assert_int_equal(c.fp, 66);
    assert_int_equal(c.tn, 344);
    assert_int_equal(c.tp + c.fn + c.fp + c.tn, acc.cls.px);
    assert_float_equal(lrv_rp_balanced_error(&c), 0.5 * (60.0 / 90.0 + 66.0 / 410.0), 1e-12);
    assert_float_equal(lrv_rp_lethal_recall(&c), 30.0 / 90.0, 1e-12);
    assert_float_equal(lrv_rp_lethal_precision(&c), 30.0 / 96.0, 1e-12);
    assert_float_equal(lrv_rp_error(&acc.cls, 0, 4), 126.0 / 500.0, 1e-12);
    /* clamped bands as lrv_rp_error; pooled sums add */
    lrv_rp_confusion_t cc = lrv_rp_confusion(&acc.cls, -2, 99);
    assert_int_equal(cc.fp, c.fp);
    lrv_rp_eval_t sum;
    memset(&sum, 0, sizeof sum);
    lrv_rp_eval_add(&sum, &acc);
    lrv_rp_eval_add(&sum, &acc);
    cc = lrv_rp_confusion(&sum.cls, 0, 4);
    assert_int_equal(cc.tp, 60);
    assert_int_equal(cc.tn, 688);
    assert_float_equal(lrv_rp_balanced_error(&cc), lrv_rp_balanced_error(&c), 1e-12);
    /* all traversable: balanced error 0.5 however rare lethal is */
    const lrv_rp_confusion_t trav = { 0, 1, 0, 999 };
    assert_float_equal(lrv_rp_balanced_error(&trav), 0.5, 1e-12);
    /* only lethal GT: the lethal rate alone; nothing at all: 0 */
    const lrv_rp_confusion_t leth = { 3, 1, 0, 0 }, none = { 0, 0, 0, 0 };
    assert_float_equal(lrv_rp_balanced_error(&leth), 0.25, 1e-12);
    assert_float_equal(lrv_rp_balanced_error(&none), 0.0, 0.0);
    /* the floor and all-traversable references keep the same counts */
    static int16_t owner[N];
    static int32_t scratch[2 * 5];
    for (int i = 0; i < N; i++) owner[i] = (int16_t)(i / 100);
    lrv_rp_eval_floor(bgt, brange, owner, 5, N, scratch, &acc);
    c = lrv_rp_confusion(&acc.trav, 0, 4);
    assert_int_equal(c.fn, 90);
    assert_int_equal(c.tp + c.fp, 0);
    assert_float_equal(lrv_rp_balanced_error(&c), 0.5, 1e-12);
    c = lrv_rp_confusion(&acc.floor, 0, 4);   /* each row's majority: traversable, band 4 a tie */
    assert_int_equal(c.fn, 90);
}

static void test_label_error_known(void **state)
{
    (void)state;
    pyr_window_t win[2];
    rect_window(&win[0], 0, 0, 0, 40, 32, 16);
    rect_window(&win[1], 0, 1, 32, 40, 32, 16);
    const uint8_t cls[2] = { LRV_CLASS_OBSTACLE, LRV_CLASS_GROUND };
    lrv_rp_paint_tiles(win, cls, 2, TW, TH, lab_tile, tile_dist);
    for (int v = 0; v < TH; v++)
        for (int u = 0; u < TW; u++) {
            const int lethal = v >= 44 && v <= 51 && ((u >= 8 && u <= 15) || (u >= 52 && u <= 55));
            gtc[v * TW + u] = lethal ? LRV_GT_LETHAL : LRV_GT_TRAVERSABLE;
            range_img[v * TW + u] = 5.0f;
            cls_img[v * TW + u] = LRV_CLASS_OBSTACLE;
        }
    lrv_rp_eval_t acc;
    memset(&acc, 0, sizeof acc);
    lrv_rp_eval_frame(gtc, range_img, cls_img, lab_tile, TW * TH, &acc);
    assert_int_equal(acc.lab.px, 256);
    assert_int_equal(acc.lab.wrong, 96);
    assert_float_equal(lrv_rp_error(&acc.lab, 0, 4), 96.0 / 256.0, 1e-12);
    assert_int_equal(acc.lab.band_px[0], 256);
    assert_int_equal(acc.lab.class_px[LRV_CLASS_OBSTACLE], 128);
    assert_int_equal(acc.lab.class_wrong[LRV_CLASS_OBSTACLE], 64);
    assert_int_equal(acc.lab.class_wrong[LRV_CLASS_GROUND], 32);
    assert_int_equal(acc.gt_px, TW * TH);
    assert_int_equal(acc.cls_on_lab.px, 256);
    assert_int_equal(acc.cls_on_lab.wrong, 160);
    assert_int_equal(acc.cls.px, TW * TH);
    assert_int_equal(acc.cls.wrong, TW * TH - 96);
}

static void test_median(void **state)
{
    (void)state;
    const double a[5] = { 0.3, 0.1, 0.5, 0.2, 0.4 };
    assert_float_equal(lrv_rp_median(a, 5), 0.3, 0.0);
    assert_float_equal(lrv_rp_median(a, 4), 0.25, 1e-15);   /* 0.1 0.2 0.3 0.5 */
    assert_float_equal(lrv_rp_median(a, 1), 0.3, 0.0);
    assert_float_equal(a[0], 0.3, 0.0);                      /* not changed */
    assert_float_equal(lrv_rp_median(a, 0), 0.0, 0.0);
    assert_float_equal(lrv_rp_median(NULL, 3), 0.0, 0.0);
}

/* Before: last five 0.2 0.25 0.2 0.22 0.18 -> median 0.2, threshold 0.24.
 * After: 0.6 0.5 0.23 0.3 0.22 0.21 0.239 0.35 0.3 0.32 0.31 0.3: first
 * within 0.24 at index 2 (two frames outside before it), three in a row
 * from index 4.  Own level: median of 0.35 0.3 0.32 0.31 0.3 = 0.31, within
 * 0.372 first at index 2, and three in a row (0.23 0.3 0.22) from 2. */
static void test_adapt_known(void **state)
{
    (void)state;
    const double before[7] = { 0.5, 0.3, 0.2, 0.25, 0.2, 0.22, 0.18 };
    const double after[12] = { 0.6, 0.5, 0.23, 0.3, 0.22, 0.21, 0.239, 0.35, 0.3, 0.32, 0.31, 0.3 };
    lrv_rp_adapt_t a;
    assert_int_equal(lrv_rp_adapt(before, 7, after, 12, 1.2, 5, 3, &a), 0);
    assert_int_equal(a.n_before, 7);
    assert_int_equal(a.n_after, 12);
    assert_float_equal(a.pre_level, 0.2, 0.0);
    assert_float_equal(a.own_level, 0.31, 0.0);
    assert_float_equal(a.first_error, 0.6, 0.0);
    assert_float_equal(a.peak_error, 0.6, 0.0);
    assert_int_equal(a.to_pre, 2);
    assert_int_equal(a.to_pre_sustained, 4);
    assert_int_equal(a.to_own, 2);
    assert_int_equal(a.to_own_sustained, 2);
    /* never: the new world stays above 1.2x the old level; its own level is
     * reached at once */
    const double hard[4] = { 0.5, 0.45, 0.5, 0.48 };
    assert_int_equal(lrv_rp_adapt(before, 7, hard, 4, 1.2, 5, 3, &a), 0);
    assert_int_equal(a.to_pre, -1);
    assert_int_equal(a.to_pre_sustained, -1);
    assert_float_equal(a.own_level, 0.49, 1e-15);            /* 4 frames: mean of 0.48, 0.5 */
    assert_int_equal(a.to_own, 0);
    assert_int_equal(a.to_own_sustained, 0);
    assert_float_equal(a.peak_error, 0.5, 0.0);
    /* fewer than 5 frames before: the median of what there is; fewer than
     * `sustain` frames after: never sustained */
    const double two[2] = { 0.1, 0.3 };
    const double one[1] = { 0.2 };
    assert_int_equal(lrv_rp_adapt(two, 2, one, 1, 1.2, 5, 3, &a), 0);
    assert_float_equal(a.pre_level, 0.2, 1e-15);
    assert_int_equal(a.to_pre, 0);
    assert_int_equal(a.to_pre_sustained, -1);
    /* bad arguments */
    assert_int_equal(lrv_rp_adapt(before, 0, after, 12, 1.2, 5, 3, &a), -1);
    assert_int_equal(a.to_pre, -1);
    assert_float_equal(a.pre_level, 0.0, 0.0);
    assert_int_equal(lrv_rp_adapt(before, 7, NULL, 12, 1.2, 5, 3, &a), -1);
    assert_int_equal(lrv_rp_adapt(before, 7, after, 12, 0.9, 5, 3, &a), -1);
    assert_int_equal(lrv_rp_adapt(before, 7, after, 12, 1.2, 0, 3, &a), -1);
    assert_int_equal(lrv_rp_adapt(before, 7, after, 12, 1.2, 5, 0, &a), -1);
    assert_int_equal(lrv_rp_adapt(before, 7, after, 12, 1.2, 5, 3, NULL), -1);
}

/* ---- the driver on logs written here ------------------------------------ */

#define LW 512
#define LH 384
static uint8_t g_l[LW * LH * 3], g_r[LW * LH * 3];
static float g_depth[LW * LH];
static uint16_t g_obj[LW * LH];
static uint8_t g_mat[LW * LH], g_gcls[LW * LH];
static int g_rendered;

/* Both views (3x3 supersampled) and the left view's ground truth: depth
 * along the optical axis = the ray parameter (the camera ray has z = 1). */
static void render_scene(void)
{
    if (g_rendered) return;
    sup_cam_t cam;
    lrv_test_rig_cam(&cam);
    for (int eye = 0; eye < 2; eye++) {
        uint8_t *im = eye ? g_r : g_l;
        double c[3];
        lrv_test_eye_centre(&cam, eye, c);
        for (int v = 0; v < LH; v++)
            for (int u = 0; u < LW; u++) {
                lrv_test_box_pixel(&cam, c, u, v, &im[3 * (v * LW + u)]);
                if (eye) continue;
                double d[3], s;
                lrv_test_ray(&cam, u, v, d);
                const int what = lrv_test_box_hit(c, d, &s);
                const int i = v * LW + u;
                g_depth[i] = what && s < 1000.0 ? (float)s : 0.0f;
                g_obj[i] = what == 2;
                g_mat[i] = (uint8_t)what;
                g_gcls[i] = what == 0 || s >= 1000.0 ? LRV_GT_SKY : what == 2 ? LRV_GT_LETHAL : LRV_GT_TRAVERSABLE;
            }
    }
    g_rendered = 1;
}

static const char *tmp_path(const char *name)
{
    static char p[4][512];
    static int k;
    const char *d = getenv("LRV_TEST_TMP");
    k = (k + 1) & 3;
    snprintf(p[k], sizeof p[k], "%s/lrv-test-replay-%ld-%s", d ? d : "/tmp", (long)getpid(), name);
    return p[k];
}

/* A log of `frames` left-eye frames (stereo + GT each) of the scene; with
 * corrupt: after frame 0 an undecodable stereo record (intact CRC), and the
 * GT record of frame 1 damaged after writing (a payload byte flipped: its
 * CRC fails).  fx_delta changes the rig. */
static void write_log(const char *path, int frames, int corrupt, float fx_delta)
{
    render_scene();
    sup_cam_t cam;
    lrv_test_rig_cam(&cam);
    lrv_log_header_t hdr;
    lrv_log_default_rig(&hdr);
    for (int eye = 0; eye < 2; eye++) {
        lrv_cam_calib_t *cc = &hdr.cam[eye][LRV_RES_HIGH];
        cc->width = LW;
        cc->height = LH;
        cc->fx = cam.fx + fx_delta;
        cc->fy = cam.fy;
        cc->cx = cam.cx;
        cc->cy = cam.cy;
        cc->baseline_m = cam.baseline_m;
        memcpy(cc->R_body_cam, cam.R_body_cam, sizeof cc->R_body_cam);
        memcpy(cc->t_body_cam, cam.t_body_cam, sizeof cc->t_body_cam);
    }
    static lrv_log_writer_t w;
    const lrv_log_writer_cfg_t wc = LRV_LOG_WRITER_CFG_DEFAULT;
    assert_int_equal(lrv_log_writer_open(&w, path, &hdr, &wc), LRV_OK);
    uint64_t gt1_at = 0;
    for (int k = 0; k < frames; k++) {
        const lrv_stereo_frame_t sf = { LRV_EYE_LEFT, LRV_RES_HIGH, LW, LH, (uint32_t)k, 1.0f, g_l, g_r };
        assert_int_equal(lrv_log_write_stereo(&w, (uint64_t)k * 500000000u, &sf), LRV_OK);
        if (k == 1) gt1_at = w.bytes;
        const lrv_gt_frame_t gt = { LRV_EYE_LEFT, LRV_RES_HIGH, LW, LH, (uint32_t)k, g_depth, g_obj, g_mat, g_gcls };
        assert_int_equal(lrv_log_write_gt(&w, (uint64_t)k * 500000000u + 1u, &gt), LRV_OK);
        if (corrupt && k == 0) {
            static const uint8_t junk[20] = { 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 };
            assert_int_equal(lrv_log_write_record(&w, LRV_REC_STEREO, 1u, junk, sizeof junk, 0), LRV_OK);
        }
    }
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    if (corrupt) {
        FILE *f = fopen(path, "r+b");
        assert_non_null(f);
        assert_int_equal(fseek(f, (long)gt1_at + 100, SEEK_SET), 0);
        const int c = fgetc(f);
        assert_true(c >= 0);
        assert_int_equal(fseek(f, (long)gt1_at + 100, SEEK_SET), 0);
        assert_int_equal(fputc(c ^ 0x5a, f), c ^ 0x5a);
        assert_int_equal(fclose(f), 0);
    }
}

static lrv_rp_run_t g_run;

/* A copy of eye e's current weights (the slow loop copies out). */
static const k_logreg_weights_t *weights_of(int e)
{
    static k_logreg_weights_t w;
    assert_int_equal(sl_weights_copy(&g_run.sl[e], &w), LRV_OK);
    return &w;
}

static k_rbf_model_t g_rbf;

typedef struct {
    int n;
    int log[16];
    uint32_t frame[16];
    int32_t loop_frame[16];
    int live[16], gt[16], supervised[16];
    int rect_mismatch;
    const lrv_rp_run_t *run;
} seen_t;

static int on_frame(void *ctx, const lrv_rp_frame_t *f)
{
    seen_t *s = ctx;
    assert_int_equal(f->status, LRV_OK);
    if (s->n < 16) {
        s->log[s->n] = f->log;
        s->frame[s->n] = f->frame;
        s->loop_frame[s->n] = f->out->frame;
        s->live[s->n] = f->live;
        s->gt[s->n] = f->gt != NULL;
        s->supervised[s->n] = f->out->supervised;
        s->n++;
    }
    /* the tiles are of the rectangles the loop labelled */
    if (f->out->supervised)
        for (int i = 0; i < f->n_win; i++) {
            const sup_rect_t a = lrv_rp_label_rect(f->win[i].rect), b = s->run->sl[f->eye].rect[i];
            s->rect_mismatch += a.x != b.x || a.y != b.y || a.w != b.w || a.h != b.h;
        }
    return 0;
}

static void run_init(int fixed_w0)
{
    assert_int_equal(k_rbf_model_init(lrv_rbf_centres, lrv_rbf_beta_uq0_32, &g_rbf), LRV_OK);
    const lrv_rp_run_cfg_t cfg = { SL_FEATURES_RBF, fixed_w0, 3, -1, NULL, &g_rbf, &lrv_w0_rbf, 1, 0, 0, 0.0f, LRV_RP_TEACHER_STEREO, 0, { NULL }, { 0 } };
    assert_int_equal(lrv_rp_run_init(&g_run, &cfg), LRV_OK);
}

static void test_run_bad_cfg(void **state)
{
    (void)state;
    lrv_rp_run_cfg_t cfg = { SL_FEATURES_RBF, 0, 3, -1, NULL, NULL, &lrv_w0_rbf, 1, 0, 0, 0.0f, LRV_RP_TEACHER_STEREO, 0, { NULL }, { 0 } };
    assert_int_equal(lrv_rp_run_init(&g_run, &cfg), LRV_ERR_ARG);   /* no RBF model */
    cfg.features = SL_FEATURES_CONV;
    assert_int_equal(lrv_rp_run_init(&g_run, &cfg), LRV_ERR_ARG);   /* no conv weights */
    cfg.features = SL_FEATURES_RBF;
    cfg.rbf = &g_rbf;
    cfg.eye_mask = 0;
    assert_int_equal(lrv_rp_run_init(&g_run, &cfg), LRV_ERR_ARG);
    cfg.eye_mask = 3;
    cfg.w0 = NULL;
    assert_int_equal(lrv_rp_run_init(&g_run, &cfg), LRV_ERR_ARG);
    assert_int_equal(lrv_rp_run_init(NULL, &cfg), LRV_ERR_ARG);
}

/* Log A: 3 frames; log B: the same 3 frames with an undecodable record and
 * a damaged GT record.  The scene is static, so every frame labels the same
 * windows and adds the same samples (none expire within 20 frames): after
 * the loop's frame g the live samples are (g + 1) times frame 0's.  Replayed
 * A then B, B's frames are loop frames 3..5 with 4..6 times the samples;
 * B alone starts again at 1 time. */
static void test_run_carry_over(void **state)
{
    (void)state;
    char pa[512], pb[512], pc[512];
    snprintf(pa, sizeof pa, "%s", tmp_path("a.lrv"));
    snprintf(pb, sizeof pb, "%s", tmp_path("b.lrv"));
    snprintf(pc, sizeof pc, "%s", tmp_path("c.lrv"));
    write_log(pa, 3, 0, 0.0f);
    write_log(pb, 3, 1, 0.0f);
    write_log(pc, 2, 0, 1.0f);

    /* A then B, state carried */
    run_init(0);
    seen_t s;
    memset(&s, 0, sizeof s);
    s.run = &g_run;
    assert_int_equal(lrv_rp_run_log(&g_run, pa, on_frame, &s), LRV_OK);
    assert_int_equal(lrv_rp_run_log(&g_run, pb, on_frame, &s), LRV_OK);
    assert_int_equal(s.n, 6);
    assert_int_equal(s.rect_mismatch, 0);
    assert_true(s.live[0] > 0);
    for (int k = 0; k < 6; k++) {
        assert_int_equal(s.log[k], k / 3);
        assert_int_equal(s.frame[k], (uint32_t)(k % 3));
        assert_int_equal(s.loop_frame[k], k);
        assert_true(s.supervised[k]);
        assert_int_equal(s.live[k], (k + 1) * s.live[0]);
        assert_int_equal(s.gt[k], k != 4);   /* B's frame 1 lost its GT record */
    }
    assert_int_equal(g_run.n_logs, 2);
    assert_int_equal(g_run.per_log[0].frames, 3);
    assert_int_equal(g_run.per_log[0].frames_gt, 3);
    assert_int_equal(g_run.per_log[0].bad_records, 0);
    assert_int_equal(g_run.per_log[1].frames, 3);
    assert_int_equal(g_run.per_log[1].frames_gt, 2);
    assert_int_equal(g_run.per_log[1].bad_records, 2);   /* undecodable stereo, damaged GT */
    assert_int_equal(g_run.total.frames, 6);
    assert_int_equal(g_run.total.frames_trained, 6);
    assert_int_equal(g_run.total.bad_records, 2);
    assert_int_equal(g_run.total.ev.frames, 5);
    assert_int_equal(g_run.total.ev.gt_px, g_run.per_log[0].ev.gt_px + g_run.per_log[1].ev.gt_px);
    assert_true(g_run.total.ev.cls.px > 0 && g_run.total.ev.lab.px > 0);
    assert_true(g_run.total.ev.lab.px < g_run.total.ev.cls.px);
    assert_int_equal(g_run.n_times, 6);
    print_message("carry-over: %d live samples after frame 0; errors A %.4f %.4f %.4f, B %.4f - %.4f; labels %.4f of %lld px\n",
                  s.live[0], lrv_rp_frame_error(&g_run.series[0]), lrv_rp_frame_error(&g_run.series[1]),
                  lrv_rp_frame_error(&g_run.series[2]), lrv_rp_frame_error(&g_run.series[3]),
                  lrv_rp_frame_error(&g_run.series[5]), lrv_rp_error(&g_run.total.ev.lab, 0, 4),
                  (long long)g_run.total.ev.lab.px);
    assert_true(lrv_rp_run_ms_median(&g_run) > 0.0);
    /* the series: one entry per frame, B's frame 1 without an error */
    assert_int_equal(g_run.n_series, 6);
    for (int k = 0; k < 6; k++) {
        assert_int_equal(g_run.series[k].log, k / 3);
        assert_int_equal(g_run.series[k].frame, (uint32_t)(k % 3));
        assert_int_equal(g_run.series[k].eyes, 1);
        assert_int_equal(g_run.series[k].eyes_gt, k != 4);
        if (k == 4) assert_true(lrv_rp_frame_error(&g_run.series[k]) < 0.0);
        else assert_true(lrv_rp_frame_error(&g_run.series[k]) >= 0.0);
    }
    lrv_rp_adapt_t ad;
    assert_int_equal(lrv_rp_run_adapt(&g_run, 1, &ad), 0);
    assert_int_equal(ad.n_before, 3);
    assert_int_equal(ad.n_after, 2);
    assert_int_equal(lrv_rp_run_adapt(&g_run, 2, &ad), -1);
    assert_int_equal(lrv_rp_run_adapt(&g_run, 0, &ad), -1);
    /* a log of another rig cannot continue this run; nothing of it counts */
    assert_int_equal(lrv_rp_run_log(&g_run, pc, on_frame, &s), LRV_ERR_ARG);
    assert_non_null(strstr(g_run.err, "differs"));
    assert_int_equal(g_run.n_logs, 2);
    assert_int_equal(s.n, 6);
    /* a missing file neither */
    assert_int_equal(lrv_rp_run_log(&g_run, tmp_path("missing.lrv"), on_frame, &s), LRV_ERR_IO);
    assert_int_equal(g_run.n_logs, 2);
    static k_logreg_weights_t w_ab;
    assert_int_equal(sl_weights_copy(&g_run.sl[0], &w_ab), LRV_OK);

    /* B alone: a fresh loop */
    run_init(0);
    memset(&s, 0, sizeof s);
    s.run = &g_run;
    assert_int_equal(lrv_rp_run_log(&g_run, pb, on_frame, &s), LRV_OK);
    assert_int_equal(s.n, 3);
    assert_int_equal(s.loop_frame[0], 0);
    assert_int_equal(s.live[2], 3 * s.live[0]);
    assert_int_equal(g_run.total.bad_records, 2);
    assert_true(memcmp(&w_ab, weights_of(0), sizeof w_ab) != 0);   /* A's training carried */
    assert_int_equal(lrv_rp_run_adapt(&g_run, 1, &ad), -1);                  /* one log: no change */

    /* fixed W0: no training, the weights stay W0 */
    run_init(1);
    memset(&s, 0, sizeof s);
    s.run = &g_run;
    assert_int_equal(lrv_rp_run_log(&g_run, pa, on_frame, &s), LRV_OK);
    assert_int_equal(g_run.total.frames_trained, 0);
    assert_memory_equal(weights_of(0), &lrv_w0_rbf, sizeof lrv_w0_rbf);
    remove(pa);
    remove(pb);
    remove(pc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bands),
        cmocka_unit_test(test_paint_owner),
        cmocka_unit_test(test_paint_rotated),
        cmocka_unit_test(test_eval_floor),
        cmocka_unit_test(test_label_rect),
        cmocka_unit_test(test_paint_label_tiles),
        cmocka_unit_test(test_gt_range),
        cmocka_unit_test(test_error_counts),
        cmocka_unit_test(test_balanced_metrics),
        cmocka_unit_test(test_label_error_known),
        cmocka_unit_test(test_median),
        cmocka_unit_test(test_adapt_known),
        cmocka_unit_test(test_run_bad_cfg),
        cmocka_unit_test(test_run_carry_over),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
