/* test_sup.c - the stereo supervisor end to end on ray-cast synthetic stereo
 * pairs of known geometry (flat textured ground, a box standing on it, a wall
 * filling the view) and on frames that must not be supervised. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "lrv_heap_guard.h"
#include "sup.h"
#include "lrv_test_scene.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define W 512
#define H 384
#define PITCH_DEG 12.0

static sup_state_t g_s;
static uint8_t g_l[W * H * 3], g_r[W * H * 3];
static sup_window_t g_win[SUP_MAX_WINDOWS];
static sup_rect_t g_rect[SUP_MAX_WINDOWS];
static sup_label_t g_lab[SUP_MAX_WINDOWS];

/* The rig of SPEC 2 without the eye's yaw: 1 m up, pitched 12 deg down. */
static void test_cam(sup_cam_t *c) { lrv_test_rig_cam(c); }

/* ---- a tiny ray caster ------------------------------------------------------ */



typedef struct {
    int box;                 /* a box face x = box_x, |y| <= box_half_w, 0 <= z <= box_h */
    double box_x, box_half_w, box_h;
    int wall;                /* a vertical wall at x = wall_x filling the view */
    double wall_x;
    int rise;                /* beyond x = rise_x the ground rises: z = (x - rise_x) * rise_slope */
    double rise_x, rise_slope;
} scene_t;

/* Grey level seen along a ray from c in direction d (body frame). */
static uint8_t cast(const scene_t *sc, const double c[3], const double d[3])
{
    double best = 1e30;
    int what = 0;   /* 0 sky, 1 ground, 2 box, 3 wall */
    if (d[2] < -1e-9) {
        best = -c[2] / d[2];
        what = 1;
    }
    if (sc->rise && c[0] + best * d[0] > sc->rise_x) {
        /* past the crease the flat ground is hidden by the rise, or the ray
         * meets the rise first (it meets one of the two) */
        const double den = d[2] - sc->rise_slope * d[0];
        const double s = (sc->rise_slope * (c[0] - sc->rise_x) - c[2]) / den;
        if (s > 0 && c[0] + s * d[0] >= sc->rise_x) {
            best = s;
            what = 1;
        } else if (!(d[2] < -1e-9)) {
            what = 0;
        }
    } else if (sc->rise && !(d[2] < -1e-9) && d[0] > 1e-9) {
        /* looking above the horizon: the rise may still be hit */
        const double den = d[2] - sc->rise_slope * d[0];
        if (den < -1e-12) {
            const double s = (sc->rise_slope * (c[0] - sc->rise_x) - c[2]) / den;
            if (s > 0 && c[0] + s * d[0] >= sc->rise_x) {
                best = s;
                what = 1;
            }
        }
    }
    if (sc->box && d[0] > 1e-9) {
        const double s = (sc->box_x - c[0]) / d[0];
        const double y = c[1] + s * d[1], z = c[2] + s * d[2];
        if (s > 0 && s < best && fabs(y) <= sc->box_half_w && z >= 0 && z <= sc->box_h) {
            best = s;
            what = 2;
        }
    }
    if (sc->wall && d[0] > 1e-9) {
        const double s = (sc->wall_x - c[0]) / d[0];
        if (s > 0 && s < best) {
            best = s;
            what = 3;
        }
    }
    const double x = c[0] + best * d[0], y = c[1] + best * d[1], z = c[2] + best * d[2];
    double v;
    switch (what) {
    case 1: v = 0.7 * lrv_test_vnoise(y, x, 0.04, 0.40, 1) + 0.3 * lrv_test_vnoise(y, x, 0.16, 1.6, 2); break;
    case 2: v = 0.7 * lrv_test_vnoise(y, z, 0.04, 0.10, 3) + 0.3 * lrv_test_vnoise(y, z, 0.16, 0.4, 4); break;
    case 3: v = 0.7 * lrv_test_vnoise(y, z, 0.04, 0.10, 5) + 0.3 * lrv_test_vnoise(y, z, 0.16, 0.4, 6); break;
    default: return 200;
    }
    return (uint8_t)lround(30.0 + 190.0 * v);
}

static void render(const scene_t *sc, const sup_cam_t *cam)
{
    for (int eye = 0; eye < 2; eye++) {
        uint8_t *img = eye ? g_r : g_l;
        double c[3];
        for (int k = 0; k < 3; k++)   /* right camera: baseline along camera x */
            c[k] = cam->t_body_cam[k] + (eye ? cam->baseline_m * cam->R_body_cam[k * 3] : 0.0);
        for (int v = 0; v < H; v++) {
            for (int u = 0; u < W; u++) {
                /* 3x3 samples per pixel: the pixel integrates the scene, so
                 * far texture averages out instead of aliasing */
                int acc = 0;
                for (int sy = 0; sy < 3; sy++) {
                    for (int sx = 0; sx < 3; sx++) {
                        const double dc[3] = { (u + (sx - 1) / 3.0 - cam->cx) / cam->fx,
                                               (v + (sy - 1) / 3.0 - cam->cy) / cam->fy, 1.0 };
                        double d[3];
                        for (int k = 0; k < 3; k++)
                            d[k] = cam->R_body_cam[k * 3] * dc[0] + cam->R_body_cam[k * 3 + 1] * dc[1] +
                                   cam->R_body_cam[k * 3 + 2] * dc[2];
                        acc += cast(sc, c, d);
                    }
                }
                uint8_t *o = &img[3 * (v * W + u)];
                o[0] = o[1] = o[2] = (uint8_t)((acc + 4) / 9);
            }
        }
    }
}

static void init_default(void)
{
    sup_cfg_t cfg;
    sup_cfg_default(&cfg);
    test_cam(&cfg.cam);
    assert_int_equal(sup_init(&g_s, &cfg), LRV_OK);
}

static int run(sup_out_t *out, int *n)
{
    const sup_in_t in = { .width = W, .height = H, .left_rgb = g_l, .right_rgb = g_r };
    assert_int_equal(sup_step(&g_s, &in, out), LRV_OK);
    *n = 0;
    if (!out->supervised) return 0;
    assert_int_equal(sup_window_grid(&g_s, g_win, SUP_MAX_WINDOWS, n), LRV_OK);
    assert_true(*n > 10);
    for (int i = 0; i < *n; i++) g_rect[i] = g_win[i].rect;
    assert_int_equal(sup_label_windows(&g_s, g_rect, *n, g_lab), LRV_OK);
    return 1;
}

/* Copies of the supervisor's last maps (the accessors copy out). */
static const uint8_t *flags_now(void)
{
    static uint8_t f[W * H];
    assert_int_equal(sup_flags_copy(&g_s, f, sizeof f), LRV_OK);
    return f;
}

static const uint8_t *plane_px_now(void)
{
    static uint8_t p[W * H];
    assert_int_equal(sup_plane_of_pixel_copy(&g_s, p, sizeof p), LRV_OK);
    return p;
}

static void check_label_sane(const sup_label_t *lb)
{
    if (lb->cls == LRV_CLASS_NONE) return;
    uint32_t sum = 0;
    for (int k = 0; k < LRV_CLASSES; k++) sum += lb->p_uq1_15[k];
    assert_int_equal(sum, 32768);
    assert_true(lrv_class_valid(lb->cls));
    assert_true(lb->p_uq1_15[lb->cls] > 0);
}

/* ---- tests ------------------------------------------------------------------ */

static void test_sup_flat_ground(void **state)
{
    (void)state;
    static const scene_t sc = { 0 };
    sup_cam_t cam;
    test_cam(&cam);
    render(&sc, &cam);
    init_default();
    sup_out_t out;
    int n;
    lrv_heap_guard_arm();
    assert_true(run(&out, &n));
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_true(out.n_points > 30000);
    const k_plane_t *p = &out.planes.planes[0].plane;
    const double tilt = acos(p->n[2]) * 180.0 / M_PI;
    const double height = p->d / p->n[2];
    print_message("flat ground: %d points, plane 0 tilt %.3f deg height %+.4f m, %d ground %d obstacle\n",
                  (int)out.n_points, tilt, height, (int)out.n_ground, (int)out.n_obstacle);
    assert_true(tilt < 0.5);
    assert_true(fabs(height) < 0.02);
    /* false obstacles on a flat floor within 12 m: under 0.5% of the points
     * (without the stereo's speckle filter, mismatches at the horizon and on the
     * far texture made 1.3%) */
    int near = 0, near_obst = 0;
    for (int32_t i = 0; i < g_s.n_points; i++) {
        const double x = g_s.xyz[3 * i], y = g_s.xyz[3 * i + 1];
        if (x * x + y * y > 12000.0 * 12000.0) continue;
        near++;
        near_obst += (flags_now()[g_s.pix_of[i]] & SUP_PIX_OBST) != 0;
    }
    print_message("flat ground: %d of %d points within 12 m are obstacles\n", near_obst, near);
    assert_true(near > 50000);
    assert_true(near_obst * 200 < near);
    int lethal = 0, ground = 0;
    for (int i = 0; i < n; i++) {
        check_label_sane(&g_lab[i]);
        if (g_win[i].range_m > 12.0f) continue;
        lethal += lrv_class_lethal(g_lab[i].cls) == 1;
        ground += lrv_class_lethal(g_lab[i].cls) == 0;
    }
    print_message("flat ground: windows within 12 m: %d ground, %d lethal\n", ground, lethal);
    assert_true(ground >= 20);
    assert_int_equal(lethal, 0);
}

static void test_sup_box_obstacle(void **state)
{
    (void)state;
    const scene_t sc = { 1, 7.0, 1.0, 1.5, 0, 0, 0, 0, 0 };
    sup_cam_t cam;
    test_cam(&cam);
    render(&sc, &cam);
    init_default();
    sup_out_t out;
    int n;
    assert_true(run(&out, &n));
    const k_plane_t *p = &out.planes.planes[0].plane;
    assert_true(acos(p->n[2]) * 180.0 / M_PI < 0.5);
    assert_true(fabs(p->d / p->n[2]) < 0.02);
    /* The box face at 7 m spans columns 255.5 -+ 390/7 and, from the foot
     * (z = 0) to 1.5 m, the rows of its two edges. */
    const double pr = PITCH_DEG * M_PI / 180.0;
    const double foot_row = 191.5 + 390.0 * tan(atan(1.0 / 7.0) - pr);
    const double top_row = 191.5 + 390.0 * tan(atan(-0.5 / 7.0) - pr);
    const uint8_t *f = flags_now();
    int obst_on_box = 0, pts_on_box = 0, foot_near = 0, foot_far = 0;
    for (int v = (int)top_row + 3; v < (int)foot_row - 3; v++)
        for (int u = 200; u < 310; u++) {
            pts_on_box += (f[v * W + u] & SUP_PIX_POINT) != 0;
            obst_on_box += (f[v * W + u] & SUP_PIX_OBST) != 0;
        }
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++)
            if (f[v * W + u] & SUP_PIX_FOOT) {
                if (fabs(v - foot_row) <= 8 && u > 190 && u < 322) foot_near++;
                else foot_far++;
            }
    print_message("box: planes %d, filtered %d, ground %d, obstacle %d\n", out.planes.n_planes, (int)out.n_filtered, (int)out.n_ground, (int)out.n_obstacle);
    for (int k = 0; k < out.planes.n_planes; k++) print_message("  plane %d n %.3f %.3f %.3f d %.3f inl %d\n", k, out.planes.planes[k].plane.n[0], out.planes.planes[k].plane.n[1], out.planes.planes[k].plane.n[2], out.planes.planes[k].plane.d, (int)out.planes.planes[k].inliers);
    print_message("box: foot row %.1f top row %.1f: %d of %d box points are obstacles; footline px %d near the "
                  "foot, %d elsewhere; %d foot cells\n",
                  foot_row, top_row, obst_on_box, pts_on_box, foot_near, foot_far, (int)out.n_foot_cells);
    assert_true(pts_on_box > 2000);
    assert_true(obst_on_box * 10 > pts_on_box * 9);
    assert_true(foot_near > 200);
    assert_true(foot_far < foot_near / 4);
    /* windows centred on the box face are lethal; windows on open ground near
     * the robot are traversable */
    int box_lethal = 0, box_windows = 0, near_ground = 0, near_windows = 0;
    for (int i = 0; i < n; i++) {
        check_label_sane(&g_lab[i]);
        const sup_rect_t *r = &g_win[i].rect;
        const double cu = r->x + r->w / 2.0, cv = r->y + r->h / 2.0;
        if (cu > 225 && cu < 285 && cv > top_row + 15 && cv < foot_row - 15) {
            box_windows++;
            box_lethal += lrv_class_lethal(g_lab[i].cls) == 1;
        }
        if (cv > foot_row + 45 && g_lab[i].cls != LRV_CLASS_NONE) {
            near_windows++;
            near_ground += lrv_class_lethal(g_lab[i].cls) == 0;
        }
    }
    print_message("box: %d of %d windows on the face lethal; %d of %d labelled near windows traversable\n",
                  box_lethal, box_windows, near_ground, near_windows);
    assert_true(box_windows >= 1);
    assert_int_equal(box_lethal, box_windows);
    assert_true(near_windows >= 5);
    assert_int_equal(near_ground, near_windows);
}

/* Flat ground, then from 11 m a gentle rise (0.12, 6.8 deg: well within the
 * drivable slopes) that lifts the ground 0.24 m above plane 0 by 13 m.
 * Plane 0 is fitted to the dense near ground; the rise holds only a few
 * per cent of the points (point density falls with range), so it is ground
 * only if that further plane is kept as a facet.  And a further plane never
 * applies where plane 0 holds 90% of its points (sup.h facet_near_pct). */
static void rise_counts(int min_facet_permille, int *far_pts, int *far_obst, int *near_other, int *near_ground,
                        int *n_planes)
{
    sup_cfg_t cfg;
    sup_cfg_default(&cfg);
    test_cam(&cfg.cam);
    if (min_facet_permille >= 0) cfg.min_facet_permille = min_facet_permille;
    assert_int_equal(sup_init(&g_s, &cfg), LRV_OK);
    sup_out_t out;
    int n;
    assert_true(run(&out, &n));
    *n_planes = out.planes.n_planes;
    *far_pts = *far_obst = *near_other = *near_ground = 0;
    const uint8_t *f = flags_now(), *pl = plane_px_now();
    for (int32_t i = 0; i < g_s.n_points; i++) {
        const double x = g_s.xyz[3 * i] / 1000.0;
        const int32_t px = g_s.pix_of[i];
        if (x > 13.0) {   /* 0.24 m and more above plane 0 */
            (*far_pts)++;
            *far_obst += (f[px] & SUP_PIX_OBST) != 0;
        }
        if (x < 4.0 && (f[px] & SUP_PIX_GROUND)) {
            (*near_ground)++;
            *near_other += pl[px] != 0;
        }
    }
    for (int k = 0; k < out.planes.n_planes; k++)
        print_message("  plane %d n %.3f %.3f %.3f d %.3f inliers %d\n", k, out.planes.planes[k].plane.n[0],
                      out.planes.planes[k].plane.n[1], out.planes.planes[k].plane.n[2], out.planes.planes[k].plane.d,
                      (int)out.planes.planes[k].inliers);
}

static void test_sup_far_rise(void **state)
{
    (void)state;
    scene_t sc;
    memset(&sc, 0, sizeof sc);
    sc.rise = 1;
    sc.rise_x = 11.0;
    sc.rise_slope = 0.12;
    sup_cam_t cam;
    test_cam(&cam);
    render(&sc, &cam);
    int fp, fo, no, ng, np;
    rise_counts(-1, &fp, &fo, &no, &ng, &np);
    print_message("rise from 11 m, defaults: %d planes (%d points); beyond 13 m %d of %d points obstacles; within 4 m %d of %d "
                  "ground points not on plane 0\n", np, (int)g_s.n_points, fo, fp, no, ng);
    assert_true(fp > 2000);
    assert_true(np >= 2);
    assert_true(fo * 10 < fp);        /* the rise is ground */
    assert_true(ng > 50000);
    assert_int_equal(no, 0);          /* near the robot plane 0 is the ground */
    int fp8, fo8, no8, ng8, np8;
    rise_counts(80, &fp8, &fo8, &no8, &ng8, &np8);   /* the earlier 8% share: the rise's facet refused */
    print_message("rise from 11 m, facets need 8%% of the points: %d planes; beyond 13 m %d of %d points obstacles\n",
                  np8, fo8, fp8);
    assert_true(fo8 * 2 > fp8);
}

static void expect_unsupervised(const char *what, const char *reason_part)
{
    init_default();
    sup_out_t out;
    int n;
    assert_false(run(&out, &n));
    print_message("%s: not supervised (%s), %d valid disparities, %d points\n", what, sup_reason_name(out.reason),
                  (int)out.n_valid_disp, (int)out.n_points);
    assert_non_null(strstr(sup_reason_name(out.reason), reason_part));
    assert_int_equal(out.planes.n_planes, 0);
    for (int i = 0; i < 4; i++) g_rect[i] = (sup_rect_t){ (int16_t)(i * 100), 200, 80, 40 };
    assert_int_equal(sup_label_windows(&g_s, g_rect, 4, g_lab), LRV_ERR_STATE);
    for (int i = 0; i < 4; i++) assert_int_equal(g_lab[i].cls, LRV_CLASS_NONE);
    assert_int_equal(sup_window_grid(&g_s, g_win, SUP_MAX_WINDOWS, &n), LRV_ERR_STATE);
    assert_int_equal(n, 0);
    const uint8_t *f = flags_now();
    for (int i = 0; i < W * H; i++) assert_int_equal(f[i], 0);
}

static void test_sup_bad_frames(void **state)
{
    (void)state;
    memset(g_l, 0, sizeof g_l);
    memset(g_r, 0, sizeof g_r);
    expect_unsupervised("black", "too few");
    memset(g_l, 255, sizeof g_l);
    memset(g_r, 255, sizeof g_r);
    expect_unsupervised("saturated", "too few");
    memset(g_l, 128, sizeof g_l);
    memset(g_r, 128, sizeof g_r);
    expect_unsupervised("textureless", "too few");
    /* uncorrelated noise: no consistent disparity */
    for (int i = 0; i < W * H; i++) {
        g_l[3 * i] = g_l[3 * i + 1] = g_l[3 * i + 2] = (uint8_t)(lrv_test_hash2(i, 0, 7) >> 24);
        g_r[3 * i] = g_r[3 * i + 1] = g_r[3 * i + 2] = (uint8_t)(lrv_test_hash2(i, 0, 8) >> 24);
    }
    init_default();
    sup_out_t out;
    int n;
    const int sup = run(&out, &n);
    print_message("uncorrelated noise: %d valid disparities, %d points, %d on plane 0, supervised %d (%s)\n",
                  (int)out.n_valid_disp, (int)out.n_points, (int)out.n_plane0, sup, sup_reason_name(out.reason));
    for (int k = 0; k < out.planes.n_planes; k++)
        print_message("  plane %d n %.3f %.3f %.3f d %.3f inliers %d votes %u\n", k, out.planes.planes[k].plane.n[0],
                      out.planes.planes[k].plane.n[1], out.planes.planes[k].plane.n[2], out.planes.planes[k].plane.d,
                      (int)out.planes.planes[k].inliers, out.planes.planes[k].votes);
    assert_false(sup);
}

static void test_sup_wall(void **state)
{
    (void)state;
    const scene_t sc = { 0, 0, 0, 0, 1, 1.2, 0, 0, 0 };
    sup_cam_t cam;
    test_cam(&cam);
    render(&sc, &cam);
    expect_unsupervised("vertical wall at 1.2 m", "ground plane");
}

static void test_sup_deterministic(void **state)
{
    (void)state;
    const scene_t sc = { 1, 8.0, 1.5, 1.0, 0, 0, 0, 0, 0 };
    sup_cam_t cam;
    test_cam(&cam);
    render(&sc, &cam);
    uint64_t h[2];
    for (int rep = 0; rep < 2; rep++) {
        init_default();
        sup_out_t out;
        int n;
        assert_true(run(&out, &n));
        uint64_t x = 1469598103934665603ull;
        const uint8_t *f = flags_now();
        for (int i = 0; i < W * H; i++) x = (x ^ f[i]) * 1099511628211ull;
        for (int i = 0; i < n; i++) {
            /* the class in the numbering the hash was taken in (1..5, 0 none) */
            x = (x ^ lrv_class_to_dataset_label(g_lab[i].cls)) * 1099511628211ull;
            for (int k = 0; k < LRV_CLASSES; k++) x = (x ^ g_lab[i].p_uq1_15[k]) * 1099511628211ull;
        }
        for (int k = 0; k < out.planes.n_planes; k++) {
            uint32_t b[4];
            memcpy(b, &out.planes.planes[k].plane, sizeof b);
            for (int j = 0; j < 4; j++) x = (x ^ b[j]) * 1099511628211ull;
        }
        h[rep] = x;
    }
    print_message("supervisor hash 0x%016llx\n", (unsigned long long)h[0]);
    assert_true(h[0] == h[1]);
    /* the same on x86-64, aarch64 and i686 (SPEC 5); changes with any
     * parameter or kernel change, on purpose */
    assert_true(h[0] == 0x458ecb3306e2a7acull);   /* issue 15: foot_rows SUP_FOOT_ROWS_LOWER (was 0x5a30fef5628c6fb2) */
}

/* sup_stereo_points' bound and its errors (its points are checked against
 * the supervisor's own maps in test_slowloop.c). */
static void test_sup_stereo_points_args(void **state)
{
    (void)state;
    sup_stereo_params_t p;
    sup_stereo_params_default(&p);
    assert_null(sup_stereo_params_check(&p));
    assert_true(p.min_range_mm == 4000 && p.max_range_mm == 12000 && p.cell_mm == 200);
    /* 1 m cells, a disc of 1 m: the 4 cells at the origin and the 8 whose
     * nearest edge point is at 1 m exactly (closed squares, closed disc) */
    const sup_stereo_params_t disc = { 0, 1000, 1000, 1500, 300, 1 };
    assert_int_equal(sup_stereo_max_points(&disc), 12);
    /* a brute-force count for the default band: cells whose closed square
     * meets the closed annulus, by the nearest and farthest corner in double */
    int n = 0;
    for (int b = -61; b < 61; b++)
        for (int a = -61; a < 61; a++) {
            const double x0 = a * 0.2, x1 = x0 + 0.2, y0 = b * 0.2, y1 = y0 + 0.2;
            const double nx = x0 > 0 ? x0 : x1 < 0 ? -x1 : 0, ny = y0 > 0 ? y0 : y1 < 0 ? -y1 : 0;
            const double fx = fmax(fabs(x0), fabs(x1)), fy = fmax(fabs(y0), fabs(y1));
            n += nx * nx + ny * ny <= 144.0 + 1e-9 && fx * fx + fy * fy >= 16.0 - 1e-9;
        }
    assert_int_equal(sup_stereo_max_points(&p), n);
    static const struct { int which; const char *field; } bad[] = {
        { 0, "min_range_mm" }, { 1, "min_range_mm" }, { 2, "max_range_mm" }, { 3, "cell_mm" }, { 4, "cell_mm" },
        { 5, "max_height_mm" }, { 6, "neg_obstacle_mm" }, { 7, "min_obstacle_points" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        sup_stereo_params_default(&p);
        switch (bad[k].which) {
        case 0: p.min_range_mm = -1; break;
        case 1: p.min_range_mm = p.max_range_mm; break;
        case 2: p.max_range_mm = 15001; break;
        case 3: p.cell_mm = 99; break;
        case 4: p.cell_mm = 100; break;   /* 12 m in 10 cm cells: the grid would exceed SUP_STEREO_GRID_MAX */
        case 5: p.max_height_mm = 0; break;
        case 6: p.neg_obstacle_mm = -1; break;
        default: p.min_obstacle_points = 0; break;
        }
        assert_string_equal(sup_stereo_params_check(&p), bad[k].field);
        assert_int_equal(sup_stereo_max_points(&p), -1);
    }
    assert_string_equal(sup_stereo_params_check(NULL), "params");
    static nav_point_t pts[12000];
    int32_t np = -1;
    sup_stereo_params_default(&p);
    const int32_t cap = sup_stereo_max_points(&p);
    static sup_state_t fresh;   /* zeroed: not initialised */
    assert_int_equal(sup_stereo_points(&fresh, &p, pts, cap, &np), LRV_ERR_STATE);
    init_default();
    assert_int_equal(sup_stereo_points(NULL, &p, pts, cap, &np), LRV_ERR_ARG);
    assert_int_equal(sup_stereo_points(&g_s, NULL, pts, cap, &np), LRV_ERR_ARG);
    assert_int_equal(sup_stereo_points(&g_s, &p, NULL, cap, &np), LRV_ERR_ARG);
    assert_int_equal(sup_stereo_points(&g_s, &p, pts, cap, NULL), LRV_ERR_ARG);
    assert_int_equal(sup_stereo_points(&g_s, &p, pts, cap - 1, &np), LRV_ERR_SIZE);
    p.cell_mm = 0;
    assert_int_equal(sup_stereo_points(&g_s, &p, pts, cap, &np), LRV_ERR_RANGE);
    assert_int_equal(np, -1);   /* nothing written on error */
    /* no frame yet, or a frame that is not supervised: no points */
    sup_stereo_params_default(&p);
    assert_int_equal(sup_stereo_points(&g_s, &p, pts, cap, &np), LRV_OK);
    assert_int_equal(np, 0);
    memset(g_l, 0, sizeof g_l);
    memset(g_r, 0, sizeof g_r);
    sup_out_t out;
    const sup_in_t in = { .width = W, .height = H, .left_rgb = g_l, .right_rgb = g_r };
    assert_int_equal(sup_step(&g_s, &in, &out), LRV_OK);
    assert_false(out.supervised);
    assert_int_equal(sup_stereo_points(&g_s, &p, pts, cap, &np), LRV_OK);
    assert_int_equal(np, 0);
}

static void test_sup_bad_args(void **state)
{
    (void)state;
    sup_cfg_t cfg;
    sup_cfg_default(&cfg);
    test_cam(&cfg.cam);
    assert_null(sup_cfg_check(&cfg));
    assert_int_equal(sup_init(NULL, &cfg), LRV_ERR_ARG);
    assert_int_equal(sup_init(&g_s, NULL), LRV_ERR_ARG);
    sup_cfg_t bad = cfg;
    bad.cam.width = 1000;
    assert_non_null(strstr(sup_cfg_check(&bad), "width"));
    assert_int_equal(sup_init(&g_s, &bad), LRV_ERR_RANGE);
    bad = cfg;
    bad.cam.fx = NAN;
    assert_non_null(strstr(sup_cfg_check(&bad), "fx"));
    bad = cfg;
    bad.region = 2;
    assert_non_null(strstr(sup_cfg_check(&bad), "region"));
    bad = cfg;
    bad.low_var_mm2 = bad.high_var_mm2 + 1;
    assert_non_null(strstr(sup_cfg_check(&bad), "moments"));
    bad = cfg;
    bad.facet_near_pct = 101;
    assert_non_null(strstr(sup_cfg_check(&bad), "facet_near_pct"));
    bad.facet_near_pct = -1;
    assert_non_null(strstr(sup_cfg_check(&bad), "facet_near_pct"));
    assert_int_equal(sup_init(&g_s, &cfg), LRV_OK);
    sup_out_t out;
    sup_in_t in = { .width = W, .height = H, .left_rgb = g_l, .right_rgb = g_r };
    assert_int_equal(sup_step(&g_s, NULL, &out), LRV_ERR_ARG);
    in.width = 320;
    assert_int_equal(sup_step(&g_s, &in, &out), LRV_ERR_SIZE);
    in.width = W;
    in.left_rgb = NULL;
    assert_int_equal(sup_step(&g_s, &in, &out), LRV_ERR_ARG);
    assert_int_equal(lrv_class_lethal(LRV_CLASS_FOOTLINE), 1);
    assert_int_equal(lrv_class_lethal(LRV_CLASS_SUPER_GROUND), 0);
    assert_int_equal(lrv_class_lethal(LRV_CLASS_NONE), -1);
    assert_int_equal(sup_band_of_range(3.0f), 0);
    assert_int_equal(sup_band_of_range(11.0f), 1);
    assert_int_equal(sup_band_of_range(500.0f), 6);
    int w, h;
    sup_band_window(0, &w, &h);
    assert_int_equal(w, 168);
    assert_int_equal(h, 80);
    sup_band_window(6, &w, &h);
    assert_int_equal(w, 25);
    assert_int_equal(h, 12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sup_bad_args),
        cmocka_unit_test(test_sup_flat_ground),
        cmocka_unit_test(test_sup_box_obstacle),
        cmocka_unit_test(test_sup_far_rise),
        cmocka_unit_test(test_sup_bad_frames),
        cmocka_unit_test(test_sup_wall),
        cmocka_unit_test(test_sup_deterministic),
        cmocka_unit_test(test_sup_stereo_points_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
