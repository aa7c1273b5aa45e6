/* test_sim_map.c - top-down pictures (sim_map.h): a known polyline's pixels
 * (horizontal: exactly its rows; diagonal: every pixel near it, none far),
 * markers, filled boxes and polygons with blending, the lab world's map (its
 * rocks, start and goal where they are; texture colours from the world equal
 * the scene's), a golden CRC of lrv-simmap's drawing, the PNG round trip,
 * bad input and the time of a picture. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cv/lrv_image_io.h"
#include "k_crc32_u8.h"
#include "sim/sim_course.h"
#include "sim/sim_map.h"
#include "sim/sim_world.h"

static const float k_white[3] = { 1.0f, 1.0f, 1.0f }, k_red[3] = { 1.0f, 0.0f, 0.0f }, k_blue[3] = { 0.0f, 0.0f, 1.0f };

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const uint8_t *px_at(const sim_map_image_t *im, int i, int j) { return &im->rgb[3 * ((size_t)j * im->w + i)]; }
static int is_red(const sim_map_image_t *im, int i, int j)
{
    const uint8_t *p = px_at(im, i, j);
    return p[0] == 255 && p[1] == 0 && p[2] == 0;
}

static double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay, t = ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy);
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    return hypot(ax + t * dx - px, ay + t * dy - py);
}

static void test_image_geometry(void **state)
{
    sim_map_image_t im;
    float px, py;
    (void)state;
    assert_int_equal(sim_map_image_init_box(&im, -10.0f, -5.0f, 10.0f, 5.0f, 10.0f), LRV_OK);
    assert_int_equal(im.w, 200);
    assert_int_equal(im.h, 100);
    sim_map_world_to_px(&im, -10.0f, 5.0f, &px, &py);
    assert_true(px == 0.0f && py == 0.0f);
    sim_map_world_to_px(&im, 0.0f, 0.0f, &px, &py);
    assert_true(px == 100.0f && py == 50.0f);
    sim_map_image_free(&im);
    assert_int_equal(sim_map_image_init(&im, 3.0f, -2.0f, 20.0f, 2.0f), LRV_OK);
    assert_int_equal(im.w, 80);
    assert_int_equal(im.h, 80);
    assert_true(im.x0 == -17.0f && im.y0 == 18.0f);
    sim_map_image_free(&im);
    sim_map_image_free(&im);
    sim_map_image_free(NULL);
}

/* A horizontal segment 1 px wide: exactly rows 49..51 round py = 50 from
 * px 50 to 150 (the brush of radius 1 is a plus of 5 pixels); nothing else. */
static void test_polyline_horizontal(void **state)
{
    sim_map_image_t im;
    double xy[4] = { -5.0, 0.0, 5.0, 0.0 };
    int i, j, red = 0;
    (void)state;
    assert_int_equal(sim_map_image_init_box(&im, -10.0f, -5.0f, 10.0f, 5.0f, 10.0f), LRV_OK);
    sim_map_clear(&im, k_white);
    sim_map_polyline(&im, xy, 2, 1.0f, k_red);
    for (i = 50; i <= 150; i++) assert_true(is_red(&im, i, 50));
    for (i = 51; i <= 149; i++) assert_true(is_red(&im, i, 49) && is_red(&im, i, 51));
    for (j = 0; j < im.h; j++)
        for (i = 0; i < im.w; i++) {
            if (!is_red(&im, i, j)) {
                const uint8_t *p = px_at(&im, i, j);
                assert_true(p[0] == 255 && p[1] == 255 && p[2] == 255);
                continue;
            }
            red++;
            assert_true(j >= 49 && j <= 51 && i >= 49 && i <= 151);
        }
    assert_true(red >= 3 * 99 && red <= 3 * 103);
    sim_map_image_free(&im);
}

/* A zig-zag of three segments, 2 px wide: every red pixel within the brush
 * of the polyline, every point of the polyline on red. */
static void test_polyline_diagonal(void **state)
{
    sim_map_image_t im;
    double xy[8] = { -8.0, -3.0, -2.0, 4.0, 3.0, -4.0, 9.5, 1.5 };
    const float wpx = 2.0f;
    int i, j, k, red = 0;
    (void)state;
    assert_int_equal(sim_map_image_init_box(&im, -10.0f, -5.0f, 10.0f, 5.0f, 10.0f), LRV_OK);
    sim_map_clear(&im, k_white);
    sim_map_polyline(&im, xy, 4, wpx, k_red);
    for (j = 0; j < im.h; j++)
        for (i = 0; i < im.w; i++) {
            double best = 1e30;
            if (!is_red(&im, i, j)) continue;
            red++;
            for (k = 0; k < 3; k++) {
                float ax, ay, bx, by;
                sim_map_world_to_px(&im, (float)xy[2 * k], (float)xy[2 * k + 1], &ax, &ay);
                sim_map_world_to_px(&im, (float)xy[2 * k + 2], (float)xy[2 * k + 3], &bx, &by);
                best = fmin(best, seg_dist(i + 0.5, j + 0.5, ax, ay, bx, by));
            }
            assert_true(best <= wpx + 1.5);
        }
    for (k = 0; k < 3; k++) {
        double t;
        for (t = 0.0; t <= 1.0; t += 0.002) {
            float x = (float)(xy[2 * k] + t * (xy[2 * k + 2] - xy[2 * k])), y = (float)(xy[2 * k + 1] + t * (xy[2 * k + 3] - xy[2 * k + 1])), px, py;
            sim_map_world_to_px(&im, x, y, &px, &py);
            assert_true(is_red(&im, (int)px, (int)py));
        }
    }
    print_message("  zig-zag of %.0f px: %d red pixels, all within %.1f px of it\n", 10.0 * (hypot(6, 7) + hypot(5, 8) + hypot(6.5, 5.5)), red,
                  wpx + 1.5);
    assert_true(red > 950);     /* at least 3.5 px wide along its 272 px */
    /* The float twin draws the same. */
    {
        sim_map_image_t im2;
        float xf[8];
        for (k = 0; k < 8; k++) xf[k] = (float)xy[k];
        assert_int_equal(sim_map_image_init_box(&im2, -10.0f, -5.0f, 10.0f, 5.0f, 10.0f), LRV_OK);
        sim_map_clear(&im2, k_white);
        sim_map_polyline_f(&im2, xf, 4, wpx, k_red);
        assert_memory_equal(im.rgb, im2.rgb, (size_t)im.w * im.h * 3);
        sim_map_image_free(&im2);
    }
    /* Off the image: clipped, no crash; a non-finite point draws nothing. */
    {
        double far[4] = { -500.0, 2.0, 500.0, 2.5 }, bad[4] = { 0.0, 0.0, NAN, 1.0 }, away[4] = { 1e9, 1e9, 1e9 + 1.0, 1e9 };
        double huge[6] = { -1e30, -1e30, 1e30, -1e30, 0.0, 1e30 };
        uint8_t *copy = malloc((size_t)im.w * im.h * 3);
        assert_non_null(copy);
        sim_map_polyline(&im, far, 2, 1.0f, k_blue);
        memcpy(copy, im.rgb, (size_t)im.w * im.h * 3);
        sim_map_polyline(&im, bad, 2, 1.0f, k_blue);
        sim_map_polyline(&im, away, 2, 1.0f, k_blue);
        sim_map_polyline(&im, NULL, 2, 1.0f, k_blue);
        sim_map_marker(&im, 1e9f, -1e9f, SIM_MAP_MARK_RING, 5.0f, k_blue);
        sim_map_disc(&im, -1e9f, 0.0f, 3.0f, k_blue, 1.0f);
        sim_map_fill_box(&im, 1e9f, 1e9f, 2e9f, 2e9f, k_blue, 1.0f);
        assert_memory_equal(copy, im.rgb, (size_t)im.w * im.h * 3);
        /* A huge triangle over the whole image fills it all. */
        sim_map_fill_polygon(&im, huge, 3, k_blue, 1.0f);
        assert_true(px_at(&im, 0, 0)[2] == 255 && px_at(&im, im.w - 1, im.h - 1)[0] == 0);
        free(copy);
    }
    sim_map_image_free(&im);
}

static void test_markers_and_fills(void **state)
{
    sim_map_image_t im;
    float cx, cy;
    int i, j, n = 0;
    const uint8_t *p;
    (void)state;
    assert_int_equal(sim_map_image_init_box(&im, -10.0f, -5.0f, 10.0f, 5.0f, 10.0f), LRV_OK);
    sim_map_clear(&im, k_white);
    sim_map_marker(&im, 2.0f, 1.0f, SIM_MAP_MARK_DISC, 4.0f, k_red);
    sim_map_world_to_px(&im, 2.0f, 1.0f, &cx, &cy);
    assert_true(is_red(&im, (int)cx, (int)cy));
    assert_true(is_red(&im, (int)cx + 3, (int)cy));
    assert_false(is_red(&im, (int)cx + 6, (int)cy));
    assert_false(is_red(&im, (int)cx + 4, (int)cy + 4));
    sim_map_marker(&im, -2.0f, 1.0f, SIM_MAP_MARK_RING, 6.0f, k_red);
    sim_map_world_to_px(&im, -2.0f, 1.0f, &cx, &cy);
    assert_false(is_red(&im, (int)cx, (int)cy));
    assert_true(is_red(&im, (int)cx + 5, (int)cy));
    assert_false(is_red(&im, (int)cx + 8, (int)cy));
    sim_map_marker(&im, -6.0f, -2.0f, SIM_MAP_MARK_CROSS, 5.0f, k_red);
    sim_map_world_to_px(&im, -6.0f, -2.0f, &cx, &cy);
    assert_true(is_red(&im, (int)cx, (int)cy));
    assert_true(is_red(&im, (int)cx + 4, (int)cy + 4));
    assert_false(is_red(&im, (int)cx + 4, (int)cy));
    sim_map_marker(&im, 6.0f, -2.0f, SIM_MAP_MARK_SQUARE, 3.0f, k_red);
    sim_map_world_to_px(&im, 6.0f, -2.0f, &cx, &cy);
    assert_true(is_red(&im, (int)cx + 2, (int)cy + 2));
    assert_false(is_red(&im, (int)cx + 5, (int)cy));
    /* A 1 m box at 10 px/m: exactly the 100 pixels whose centres it holds. */
    sim_map_clear(&im, k_white);
    sim_map_fill_box(&im, 0.0f, 0.0f, 1.0f, 1.0f, k_red, 1.0f);
    for (j = 0; j < im.h; j++)
        for (i = 0; i < im.w; i++)
            if (is_red(&im, i, j)) {
                n++;
                assert_true(i >= 100 && i < 110 && j >= 40 && j < 50);
            }
    assert_int_equal(n, 100);
    /* Half blended over white: (255, 128, 128) give or take the rounding. */
    sim_map_fill_box(&im, -3.0f, -3.0f, -2.0f, -2.0f, k_red, 0.5f);
    sim_map_world_to_px(&im, -2.5f, -2.5f, &cx, &cy);
    p = px_at(&im, (int)cx, (int)cy);
    assert_int_equal(p[0], 255);
    assert_true(p[1] >= 127 && p[1] <= 128 && p[2] == p[1]);
    /* A triangle: its centroid's pixel filled, a point outside not. */
    {
        double tri[6] = { -8.0, -4.0, -4.0, -4.0, -8.0, 0.0 };
        sim_map_fill_polygon(&im, tri, 3, k_blue, 1.0f);
        sim_map_world_to_px(&im, -6.67f, -2.67f, &cx, &cy);
        p = px_at(&im, (int)cx, (int)cy);
        assert_true(p[0] == 0 && p[1] == 0 && p[2] == 255);
        sim_map_world_to_px(&im, -4.5f, -0.5f, &cx, &cy);
        p = px_at(&im, (int)cx, (int)cy);
        assert_true(p[2] == 255 && p[0] == 255);
        sim_map_fill_polygon(&im, tri, 2, k_blue, 1.0f);
        sim_map_fill_polygon(&im, NULL, 3, k_blue, 1.0f);
    }
    sim_map_image_free(&im);
}

/* The lab world's map: rocks, start and goal where the world has them; the
 * world's texture colours equal the scene's; the picture's timing. */
static void test_lab_map(void **state)
{
    sim_world_t w;
    sim_scene_t sc;
    sim_map_image_t im;
    float a[SIM_MAT_COUNT][3], b[SIM_MAT_COUNT][3], px, py;
    const sim_course_t *c;
    const uint8_t *p, *g;
    double t0, t1, t2;
    uint32_t k;
    int m;
    (void)state;
    assert_int_equal(sim_world_generate(&w, SIM_BIOME_LAB, 1), LRV_OK);
    assert_int_equal(sim_world_build_scene(&w, &sc), LRV_OK);
    sim_map_colours_from_scene(&sc, a);
    t0 = now_s();
    assert_int_equal(sim_map_colours_from_world(&w, b), LRV_OK);
    t1 = now_s();
    for (m = SIM_MAT_GRASS; m <= SIM_MAT_MUD; m++) assert_memory_equal(a[m], b[m], sizeof a[m]);
    c = &w.courses[0];
    assert_int_equal(sim_map_image_init(&im, 0.0f, 0.0f, 20.0f, 10.0f), LRV_OK);
    sim_map_draw_world(&im, &w, (const float (*)[3])b);
    t2 = now_s();
    /* Ground away from everything: grass, shaded. */
    sim_map_world_to_px(&im, c->start_x + 8.0f * cosf(c->start_yaw + 1.57f), c->start_y + 8.0f * sinf(c->start_yaw + 1.57f), &px, &py);
    g = px_at(&im, (int)px, (int)py);
    assert_true(g[1] > g[0] && g[1] > g[2]);
    /* Rocks: the rock colour (0.55, 0.55, 0.6) over the ground at 0.9. */
    for (k = 0; k < w.n_shapes; k++) {
        sim_map_world_to_px(&im, w.shapes[k].c[0], w.shapes[k].c[1], &px, &py);
        p = px_at(&im, (int)px, (int)py);
        assert_true(abs((int)p[0] - (int)(0.9f * 0.55f * 255.0f + 0.1f * g[0])) <= 12);
        assert_true(p[2] > p[1] && abs((int)p[0] - (int)p[1]) <= 12);
    }
    sim_map_world_to_px(&im, c->start_x, c->start_y, &px, &py);
    p = px_at(&im, (int)px, (int)py);
    assert_true(p[1] > 200 && p[0] < 50);
    sim_map_world_to_px(&im, c->goal_x, c->goal_y, &px, &py);
    p = px_at(&im, (int)px, (int)py);
    assert_true(p[2] > 200 && p[0] < 50);
    print_message("  lab map %dx%d (10 px/m): ground colours from the world %.0f ms, the picture %.0f ms\n", im.w, im.h, 1e3 * (t1 - t0),
                  1e3 * (t2 - t1));
    /* PNG round trip. */
    {
        const char *dir = getenv("LRV_TEST_TMP");
        char path[512];
        static uint8_t back[400 * 400 * 3];
        int bw = 0, bh = 0;
        snprintf(path, sizeof path, "%s/lab-map.png", dir ? dir : "/tmp");
        assert_int_equal(sim_map_write_png(&im, path), LRV_OK);
        assert_int_equal(lrv_image_read_rgb8(path, back, sizeof back, &bw, &bh), LRV_OK);
        assert_int_equal(bw, im.w);
        assert_int_equal(bh, im.h);
        assert_memory_equal(back, im.rgb, (size_t)im.w * im.h * 3);
        remove(path);
        assert_int_equal(sim_map_write_png(NULL, path), LRV_ERR_ARG);
        assert_int_equal(sim_map_write_png(&im, NULL), LRV_ERR_ARG);
    }
    sim_map_image_free(&im);
    sim_scene_free(&sc);
    sim_world_free(&w);
}

/* lrv-simmap's drawing, locked: the whole meadow/1 world at 2 px/m (what
 * `lrv-simmap --biome meadow --seed 1` writes) by CRC, and its time. */
static void test_simmap_golden(void **state)
{
    sim_world_t w;
    sim_scene_t sc;
    sim_map_image_t im;
    float matc[SIM_MAT_COUNT][3];
    uint32_t crc;
    double t0, t1;
    (void)state;
    assert_int_equal(sim_world_generate(&w, SIM_BIOME_MEADOW, 1), LRV_OK);
    assert_int_equal(sim_world_build_scene(&w, &sc), LRV_OK);
    sim_map_colours_from_scene(&sc, matc);
    assert_int_equal(sim_map_image_init(&im, 0.0f, 0.0f, SIM_WORLD_HALF_M, 2.0f), LRV_OK);
    t0 = now_s();
    sim_map_draw_world(&im, &w, (const float (*)[3])matc);
    t1 = now_s();
    crc = k_crc32_u8(0, im.rgb, (size_t)im.w * im.h * 3);
    print_message("  meadow/1 map %dx%d: %.0f ms, crc %08x\n", im.w, im.h, 1e3 * (t1 - t0), crc);
    assert_int_equal(crc, 0x215337ceu);   /* the pixels of lrv-simmap's PNG before the drawing moved here */
    sim_map_image_free(&im);
    sim_scene_free(&sc);
    sim_world_free(&w);
}

static void test_bad_input(void **state)
{
    sim_map_image_t im, zero;
    float m[SIM_MAT_COUNT][3];
    (void)state;
    memset(&zero, 0, sizeof zero);
    assert_int_equal(sim_map_image_init(NULL, 0, 0, 1, 1), LRV_ERR_ARG);
    assert_int_equal(sim_map_image_init(&im, 0, 0, 0.0f, 1), LRV_ERR_RANGE);
    assert_memory_equal(&im, &zero, sizeof im);
    assert_int_equal(sim_map_image_init(&im, 0, 0, 1, -1.0f), LRV_ERR_RANGE);
    assert_int_equal(sim_map_image_init(&im, NAN, 0, 1, 1), LRV_ERR_RANGE);
    assert_int_equal(sim_map_image_init(&im, 0, 0, 0.1f, 1), LRV_ERR_RANGE);   /* under a pixel */
    assert_int_equal(sim_map_image_init(&im, 0, 0, 1000.0f, 10.0f), LRV_ERR_SIZE);
    assert_memory_equal(&im, &zero, sizeof im);
    assert_int_equal(sim_map_image_init_box(NULL, 0, 0, 1, 1, 1), LRV_ERR_ARG);
    assert_int_equal(sim_map_image_init_box(&im, 1, 0, 0, 1, 1), LRV_ERR_RANGE);
    assert_int_equal(sim_map_image_init_box(&im, 0, 0, 1, INFINITY, 1), LRV_ERR_RANGE);
    assert_int_equal(sim_map_colours_from_world(NULL, m), LRV_ERR_ARG);
    /* Drawing on a zeroed image or with NULLs does nothing. */
    sim_map_draw_world(&zero, NULL, NULL);
    sim_map_marker(&zero, 0, 0, SIM_MAP_MARK_DISC, 3.0f, k_red);
    sim_map_fill_box(&zero, 0, 0, 1, 1, k_red, 1.0f);
    sim_map_clear(&zero, k_red);
    assert_int_equal(sim_map_write_png(&zero, "/nonexistent/x.png"), LRV_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_image_geometry),
        cmocka_unit_test(test_polyline_horizontal),
        cmocka_unit_test(test_polyline_diagonal),
        cmocka_unit_test(test_markers_and_fills),
        cmocka_unit_test(test_lab_map),
        cmocka_unit_test(test_simmap_golden),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
