/* test_pyramid.c - the long-range pyramid (src/pyramid.h) against analytic
 * geometry under the default rig (1 m up, pitched 12 deg down, f = 390):
 * row lines where the depth-Z image rows are, the roll of a rolled plane,
 * ray-cast stripes at a row's depth appearing level and centred in it,
 * window ground points, rectangles, exact Q5.10 planes of a constant image,
 * degenerate planes, the heap guard and a golden hash. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "lrv_heap_guard.h"
#include "pyramid.h"
#include "lrv_test_scene.h"

#define W 512
#define H 384

/* sin and cos of 12 and 3 degrees as constants: libm's may differ in the
 * last bit between targets, and the golden hash must not */
#define SP LRV_TEST_SIN12
#define CP LRV_TEST_COS12
#define S3 0.052335956242943835
#define C3 0.99862953475457387
#define DEG 57.295779513082321

static pyr_state_t g_s;
static uint8_t g_img[W * H * 3];
static pyr_out_t g_out;

/* pyr_step on an image and a plane (the tests' old call shape); a NULL
 * plane stands for a NULL input. */
static lrv_status_t pstep(pyr_state_t *s, const uint8_t *rgb, const k_plane_t *pl, pyr_out_t *out)
{
    pyr_in_t in = { { 0, 0, 0 }, 512, 384, rgb, { { 0, 0, 1 }, 0 } };
    if (s && s->ready) {
        in.width = s->cfg.cam.width;
        in.height = s->cfg.cam.height;
    }
    if (!pl) return pyr_step(s, NULL, out);
    in.plane = *pl;
    return pyr_step(s, &in, out);
}

/* Row k's planes and width from an output, NULL (0) without rows. */
static const int16_t *out_row_yuv(const pyr_out_t *o, int k, int *w)
{
    *w = 0;
    if (o->n_rows != PYR_ROWS || k < 0 || k >= PYR_ROWS) return NULL;
    *w = o->rows[k].width;
    return o->yuv[k];
}

static const pyr_window_t *out_windows(const pyr_out_t *o, int *n)
{
    *n = o->n_windows;
    return o->n_rows == PYR_ROWS ? o->win : NULL;
}

static void test_cam(sup_cam_t *c) { lrv_test_rig_cam(c); }

static void init_default(void)
{
    pyr_cfg_t cfg;
    pyr_cfg_default(&cfg);
    test_cam(&cfg.cam);
    assert_null(pyr_cfg_check(&cfg));
    assert_int_equal(pyr_init(&g_s, &cfg), LRV_OK);
}

/* exact 6.7^((6-k)/6) and the row depths sqrt(r_k r_k+1) */
static const double sub_exact[PYR_ROWS] = { 6.7, 4.879728608619393, 3.55399273041471, 2.588435821108957,
                                            1.885203631020986, 1.3730271778158603, 1.0 };
static const double edges[8] = { 4.0, 11.0, 17.5, 27.8, 44.2, 70.4, 112.0, 1e30 };

static double row_depth(int k)
{
    return sqrt(edges[k] * edges[k + 1]);
}

/* The camera-frame plane m . q + e = 0 of a body plane, with the test's rig
 * (R as in test_cam, t = (0, 0, 1)). */
static void cam_plane(const k_plane_t *pl, double m[3], double *e)
{
    sup_cam_t c;
    test_cam(&c);
    for (int i = 0; i < 3; i++)
        m[i] = c.R_body_cam[i] * (double)pl->n[0] + c.R_body_cam[3 + i] * (double)pl->n[1] +
               c.R_body_cam[6 + i] * (double)pl->n[2];
    *e = (double)pl->n[2] * 1.0 + (double)pl->d;
}

/* The body plane whose camera-frame normal is the flat ground's rotated by
 * +3 degrees about the optical axis, 1 m from the camera. */
static k_plane_t rolled_plane(void)
{
    sup_cam_t c;
    test_cam(&c);
    const double m[3] = { S3 * CP, -C3 * CP, -SP };
    k_plane_t pl;
    for (int i = 0; i < 3; i++)
        pl.n[i] = (float)(c.R_body_cam[3 * i] * m[0] + c.R_body_cam[3 * i + 1] * m[1] + c.R_body_cam[3 * i + 2] * m[2]);
    pl.d = (float)(1.0 - pl.n[2]);   /* n . t + d = 1 */
    return pl;
}

static const k_plane_t flat = { { 0.0f, 0.0f, 1.0f }, 0.0f };

/* Camera-frame point of a body point. */
static void to_cam(const double p[3], double q[3])
{
    sup_cam_t c;
    test_cam(&c);
    const double d[3] = { p[0] - c.t_body_cam[0], p[1] - c.t_body_cam[1], p[2] - c.t_body_cam[2] };
    for (int i = 0; i < 3; i++)
        q[i] = c.R_body_cam[i] * d[0] + c.R_body_cam[3 + i] * d[1] + c.R_body_cam[6 + i] * d[2];
}

/* ---- flat ground ------------------------------------------------------------ */

static void test_pyr_flat_rows(void **state)
{
    (void)state;
    memset(g_img, 128, sizeof g_img);
    init_default();
    lrv_heap_guard_arm();
    assert_int_equal(pstep(&g_s, g_img, &flat, &g_out), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_int_equal(g_out.n_rows, PYR_ROWS);
    assert_true(fabs(g_out.height_m - 1.0) < 1e-6);
    /* horizon of flat ground: v = cy + 0.5 - fy tan(12 deg) */
    const double vh = 192.0 - 390.0 * SP / CP;
    print_message("flat: horizon v %.4f (analytic %.4f)\n", g_out.horizon_v, vh);
    assert_true(fabs(g_out.horizon_v - vh) < 1e-3);
    double worst = 0.0;
    int total = 0;
    for (int k = 0; k < PYR_ROWS; k++) {
        const pyr_row_t *r = &g_out.rows[k];
        const double s = sub_exact[k];
        /* the anchor line's analytic image row (pixel-edge):
         * 1/Z = sin p + cos p (v - cy) / fy  ->  v = cy + fy (1/Z - sin p) / cos p */
        const double z = k < 6 ? row_depth(k) : 112.0;
        const double v_anchor = 191.5 + 0.5 + 390.0 * (1.0 / z - SP) / CP;
        const double v_centre = k < 6 ? v_anchor : v_anchor - 6.0 * s;
        const int w_exp = (int)floor(512.0 / s + 0.5);
        print_message("row %d: s %.4f depth %.3f width %d (exp %d) centre v %.4f (analytic %.4f) support %.4f "
                      "windows %d flags %x\n",
                      k, r->scale, r->anchor_depth_m, r->width, w_exp, 0.5 * (r->E[1] + r->F[1]), v_centre,
                      r->support, r->n_windows, r->flags);
        assert_true(fabs(r->E[1] - v_centre) < 1e-3);
        assert_true(fabs(r->F[1] - v_centre) < 1e-3);
        worst = fmax(worst, fabs(r->E[1] - v_centre));
        assert_true(r->E[0] == 0.0f && r->F[0] == 512.0f);
        assert_true(r->sin_t == 0.0f && r->cos_t == 1.0f);   /* theta = 0 exactly */
        assert_int_equal(r->width, w_exp > 512 ? 512 : w_exp);
        assert_int_equal(r->n_windows, (r->width - 5) / 4 - 4);
        assert_int_equal(r->first_window, total);
        total += r->n_windows;
        assert_true(fabs(r->scale - s) < 1e-6);
        /* A above E by 6 s, D below */
        assert_true(fabs(r->corner[0][1] - (v_centre - 6.0 * s)) < 1e-3);
        assert_true(fabs(r->corner[3][1] - (v_centre + 6.0 * s)) < 1e-3);
        assert_true(r->corner[0][0] == 0.0f && r->corner[1][0] == 512.0f);
        assert_true(r->support > 0.999999f);   /* every flat-ground row is inside the image */
        assert_int_equal(r->flags, 0);
        int wd = 0;
        assert_non_null(out_row_yuv(&g_out, k, &wd));
        assert_int_equal(wd, r->width);
    }
    /* widths 76, 105, 144, 198, 272, 373, 512 */
    static const int widths[PYR_ROWS] = { 76, 105, 144, 198, 272, 373, 512 };
    for (int k = 0; k < PYR_ROWS; k++) assert_int_equal(g_out.rows[k].width, widths[k]);
    assert_int_equal(g_out.n_windows, total);
    print_message("flat: worst centre-line error %.2e px, %d windows\n", worst, total);
    /* the 112 m line is the last row's bottom edge */
    assert_true(fabs(g_out.rows[6].corner[3][1] - (192.0 + 390.0 * (1.0 / 112.0 - SP) / CP)) < 1e-3);
}

static void test_pyr_flat_windows(void **state)
{
    (void)state;
    memset(g_img, 128, sizeof g_img);
    init_default();
    assert_int_equal(pstep(&g_s, g_img, &flat, &g_out), LRV_OK);
    int n = 0;
    const pyr_window_t *win = out_windows(&g_out, &n);
    assert_non_null(win);
    assert_int_equal(n, g_out.n_windows);
    double worst_foot = 0.0, worst_centre = 0.0, worst_proj = 0.0;
    int n_far = 0, n_miss = 0;
    for (int i = 0; i < n; i++) {
        const pyr_window_t *w = &win[i];
        const int k = w->row;
        const pyr_row_t *r = &g_out.rows[k];
        const double s = sub_exact[k];
        assert_true(i >= r->first_window && i < r->first_window + r->n_windows);
        assert_int_equal(w->col, i - r->first_window);
        /* quad: pyramid columns 4j .. 4j + 25 scaled by 512 / W_k, rows the row's edges */
        const double sx = 512.0 / r->width;
        const double u0 = 4.0 * w->col * sx, u1 = (4.0 * w->col + 25.0) * sx;
        const double vc = 0.5 * (r->E[1] + r->F[1]);
        assert_true(fabs(w->quad[0][0] - u0) < 1e-3 && fabs(w->quad[1][0] - u1) < 1e-3);
        assert_true(fabs(w->quad[2][0] - u1) < 1e-3 && fabs(w->quad[3][0] - u0) < 1e-3);
        assert_true(fabs(w->quad[0][1] - (vc - 6 * s)) < 1e-3 && fabs(w->quad[2][1] - (vc + 6 * s)) < 1e-3);
        /* rect holds the quad, tight to a pixel */
        for (int c = 0; c < 4; c++) {
            assert_true(w->rect.x <= w->quad[c][0] && w->rect.x + w->rect.w >= w->quad[c][0]);
            assert_true(w->rect.y <= w->quad[c][1] && w->rect.y + w->rect.h >= w->quad[c][1]);
        }
        assert_true(w->rect.x > w->quad[0][0] - 1.0f && w->rect.x + w->rect.w < w->quad[1][0] + 1.0f);
        assert_true(w->rect.y > w->quad[0][1] - 1.0f && w->rect.y + w->rect.h < w->quad[2][1] + 1.0f);
        /* footline: camera depth 1 / (1/Z_anchor + (12 - anchor_y) s cos p / fy), on the ground,
         * projecting to the bottom edge's midpoint */
        const double za = k < 6 ? row_depth(k) : 112.0;
        const double z_foot = 1.0 / (1.0 / za + (12.0 - r->anchor_y) * s * CP / 390.0);
        const double z_cent = 1.0 / (1.0 / za + (6.0 - r->anchor_y) * s * CP / 390.0);
        const double u_mid = (4.0 * w->col + 12.5) * sx;
        const double pf[3] = { w->ground[0], w->ground[1], w->ground[2] };
        const double pc[3] = { w->centre[0], w->centre[1], w->centre[2] };
        double qf[3], qc[3];
        to_cam(pf, qf);
        to_cam(pc, qc);
        assert_true(fabs(pf[2]) < 1e-5 && fabs(pc[2]) < 1e-5 * fmax(1.0, fabs(pc[0])));
        if (w->flags & PYR_WIN_NO_GROUND) n_miss++;
        if (w->flags & (PYR_WIN_FAR | PYR_WIN_CENTRE_FAR | PYR_WIN_CENTRE_NO_GROUND)) n_far++;
        assert_false(w->flags & (PYR_WIN_NO_GROUND | PYR_WIN_FAR | PYR_WIN_OFF_IMAGE));   /* the footline is at <= 112 m */
        const double ef = fabs(qf[2] - z_foot) / z_foot;
        worst_foot = fmax(worst_foot, ef);
        assert_true(ef < 1e-5);
        const double pu = 255.5 + 390.0 * qf[0] / qf[2] + 0.5;
        const double pv = 191.5 + 390.0 * qf[1] / qf[2] + 0.5;
        worst_proj = fmax(worst_proj, fmax(fabs(pu - u_mid), fabs(pv - (vc + 6 * s))));
        assert_true(fabs(pu - u_mid) < 1e-3 && fabs(pv - (vc + 6 * s)) < 1e-3);
        if (!(w->flags & (PYR_WIN_CENTRE_FAR | PYR_WIN_CENTRE_NO_GROUND))) {
            const double ec = fabs(qc[2] - z_cent) / z_cent;
            worst_centre = fmax(worst_centre, ec);
            assert_true(ec < 1e-5);
        } else {
            /* row 6 centres: 6 px above 112 m, past the horizon (3.4 px above 112 m) */
            assert_int_equal(k, 6);
            const double range = hypot(pc[0], pc[1]);
            assert_true(fabs(range - 200.0) < 1e-3);
            /* in the ray's azimuth: body direction of the ray (x = cos p - sin p y', y = -x') */
            const double r0 = (u_mid - 0.5 - 255.5) / 390.0, r1 = (vc - 0.5 - 191.5) / 390.0;
            assert_true(fabs(pc[1] / pc[0] - (-r0) / (CP - SP * r1)) < 1e-5);
        }
    }
    /* the last row's centres are at or above the horizon: all flagged */
    assert_int_equal(n_miss, 0);
    assert_int_equal(n_far, g_out.rows[6].n_windows);
    print_message("flat windows: footline depth rel err %.2e, centre depth rel err %.2e, reprojection %.2e px, "
                  "%d far centres\n",
                  worst_foot, worst_centre, worst_proj, n_far);
}

/* ---- rolled plane: theta and a ray-cast stripe ------------------------------- */

/* Renders the plane (camera frame m, e) in grey (90) with a red stripe where
 * |1/Z - 1/zs| < delta, 4x4 samples per pixel. */
static void render_stripe(const double m[3], double e, double zs, double delta)
{
    for (int v = 0; v < H; v++) {
        for (int u = 0; u < W; u++) {
            int hits = 0;
            for (int sy = 0; sy < 4; sy++) {
                for (int sx = 0; sx < 4; sx++) {
                    const double r[3] = { (u + (sx - 1.5) / 4.0 - 255.5) / 390.0,
                                          (v + (sy - 1.5) / 4.0 - 191.5) / 390.0, 1.0 };
                    const double gr = m[0] * r[0] + m[1] * r[1] + m[2] * r[2];
                    if (gr < 0.0 && fabs(-gr / e - 1.0 / zs) < delta) hits++;
                }
            }
            uint8_t *o = &g_img[3 * (v * W + u)];
            o[0] = (uint8_t)((90 * (16 - hits) + 220 * hits + 8) / 16);
            o[1] = (uint8_t)((90 * (16 - hits) + 40 * hits + 8) / 16);
            o[2] = (uint8_t)((90 * (16 - hits) + 40 * hits + 8) / 16);
        }
    }
}

static void test_pyr_rolled(void **state)
{
    (void)state;
    const k_plane_t pl = rolled_plane();
    double m[3], e;
    cam_plane(&pl, m, &e);
    init_default();
    memset(g_img, 90, sizeof g_img);
    assert_int_equal(pstep(&g_s, g_img, &pl, &g_out), LRV_OK);
    double worst_theta = 0.0;
    for (int k = 0; k < PYR_ROWS; k++) {
        const pyr_row_t *r = &g_out.rows[k];
        const double th = atan2(r->sin_t, r->cos_t) * DEG;
        worst_theta = fmax(worst_theta, fabs(th - 3.0));
        assert_true(fabs(th - 3.0) < 1e-4);
        /* the centre line of rows 0..5 is at depth c_k, at both ends */
        if (k < 6) {
            for (int end = 0; end < 2; end++) {
                const float *p = end ? r->F : r->E;
                const double rr[3] = { (p[0] - 0.5 - 255.5) / 390.0, (p[1] - 0.5 - 191.5) / 390.0, 1.0 };
                const double z = -e / (m[0] * rr[0] + m[1] * rr[1] + m[2] * rr[2]);
                assert_true(fabs(z - row_depth(k)) / row_depth(k) < 1e-5);
            }
            assert_true(r->E[0] == 0.0f && r->F[0] == 512.0f);
            assert_int_equal(r->flags & PYR_ROW_CROPPED, 0);
        }
        /* width round(|EF| / s) = round(512 / cos 3 / s) */
        const int w_exp = (int)floor(512.0 / C3 / sub_exact[k] + 0.5);
        assert_int_equal(r->width, w_exp > 512 ? 512 : w_exp);
    }
    assert_true(g_out.rows[6].flags & PYR_ROW_CROPPED);   /* 512.7 px wide at s = 1 */
    print_message("rolled 3 deg: worst theta error %.2e deg\n", worst_theta);

    /* a red stripe 4 pyramid px high on the depth-c_k line: level and centred */
    const double grad = sqrt((m[0] / 390.0) * (m[0] / 390.0) + (m[1] / 390.0) * (m[1] / 390.0)) / e;
    for (int k = 0; k < 6; k++) {
        const double s = sub_exact[k];
        render_stripe(m, e, row_depth(k), 2.0 * s * grad);
        assert_int_equal(pstep(&g_s, g_img, &pl, &g_out), LRV_OK);
        int w = 0;
        const int16_t *yuv = out_row_yuv(&g_out, k, &w);
        assert_non_null(yuv);
        const int16_t *V = yuv + 2 * 12 * w;
        double cmin = 1e9, cmax = -1e9, mass_min = 1e9, mass_max = 0.0, peak = 0.0, csum = 0.0;
        for (int x = 2; x < w - 2; x++) {
            double m0 = 0.0, m1 = 0.0;
            for (int r = 0; r < 12; r++) {
                const double val = V[r * w + x];
                m0 += val;
                m1 += val * r;
                peak = fmax(peak, val);
            }
            assert_true(m0 > 0.0);
            cmin = fmin(cmin, m1 / m0);
            csum += m1 / m0;
            cmax = fmax(cmax, m1 / m0);
            mass_min = fmin(mass_min, m0);
            mass_max = fmax(mass_max, m0);
        }
        const double cmean = csum / (w - 4);
        print_message("row %d stripe: centroid mean %.4f, %.4f .. %.4f (centre 5.5), height %.3f .. %.3f rows\n", k,
                      cmean, cmin, cmax, mass_min / peak, mass_max / peak);
        /* centred on average; level to 0.15 image px in every column (what is
         * left is the bilinear sampling of a sharp edge at a 1/32 px phase
         * that changes along the tilted stripe: it grows as s falls to 1) */
        assert_true(fabs(cmean - 5.5) < 0.01);
        assert_true(cmin > 5.5 - 0.15 / s && cmax < 5.5 + 0.15 / s);
        assert_true(mass_min / peak > 4.0 - 0.4 / s && mass_max / peak < 4.0 + 0.4 / s);   /* 4 rows high */
    }
}

static void test_pyr_rolled_windows(void **state)
{
    (void)state;
    const k_plane_t pl = rolled_plane();
    double m[3], e;
    cam_plane(&pl, m, &e);
    init_default();
    memset(g_img, 90, sizeof g_img);
    assert_int_equal(pstep(&g_s, g_img, &pl, &g_out), LRV_OK);
    int n = 0;
    const pyr_window_t *win = out_windows(&g_out, &n);
    int n_exp = 0;
    for (int k = 0; k < PYR_ROWS; k++) n_exp += (g_out.rows[k].width - 5) / 4 - 4;
    assert_int_equal(n, n_exp);
    assert_true(n > 350);
    double worst_c = 0.0, worst_proj = 0.0, worst_plane = 0.0;
    for (int i = 0; i < n; i++) {
        const pyr_window_t *w = &win[i];
        for (int c = 0; c < 4; c++) {
            assert_true(w->rect.x <= w->quad[c][0] && w->rect.x + w->rect.w >= w->quad[c][0]);
            assert_true(w->rect.y <= w->quad[c][1] && w->rect.y + w->rect.h >= w->quad[c][1]);
        }
        /* parallelogram: TL + BR = TR + BL */
        assert_true(fabs(w->quad[0][0] + w->quad[2][0] - w->quad[1][0] - w->quad[3][0]) < 1e-3);
        assert_true(fabs(w->quad[0][1] + w->quad[2][1] - w->quad[1][1] - w->quad[3][1]) < 1e-3);
        const double pf[3] = { w->ground[0], w->ground[1], w->ground[2] };
        const double pc[3] = { w->centre[0], w->centre[1], w->centre[2] };
        const double dist = pl.n[0] * pf[0] + pl.n[1] * pf[1] + pl.n[2] * pf[2] + pl.d;
        worst_plane = fmax(worst_plane, fabs(dist));
        assert_true(fabs(dist) < 1e-4);
        if (w->flags & PYR_WIN_NO_GROUND) continue;
        double qf[3], qc[3];
        to_cam(pf, qf);
        to_cam(pc, qc);
        /* the footline projects to the midpoint of the quad's bottom edge */
        const double mu = 0.5 * (w->quad[2][0] + w->quad[3][0]), mv = 0.5 * (w->quad[2][1] + w->quad[3][1]);
        const double pu = 256.0 + 390.0 * qf[0] / qf[2], pv = 192.0 + 390.0 * qf[1] / qf[2];
        worst_proj = fmax(worst_proj, fmax(fabs(pu - mu), fabs(pv - mv)));
        assert_true(fabs(pu - mu) < 2e-3 && fabs(pv - mv) < 2e-3);
        /* centres of rows 0..5 are at depth c_k */
        if (w->row < 6) {
            const double ec = fabs(qc[2] - row_depth(w->row)) / row_depth(w->row);
            worst_c = fmax(worst_c, ec);
            assert_true(ec < 1e-5);
        }
    }
    print_message("rolled windows: centre depth rel err %.2e, footline reprojection %.2e px, plane dist %.2e m\n",
                  worst_c, worst_proj, worst_plane);
}

/* ---- pixels ----------------------------------------------------------------- */

static void test_pyr_constant_colour(void **state)
{
    (void)state;
    for (int i = 0; i < W * H; i++) {
        g_img[3 * i] = 100;
        g_img[3 * i + 1] = 150;
        g_img[3 * i + 2] = 200;
    }
    /* the integer model: k_yuv_u8's formulas, then a flat Y's contrast norm
     * D = (Y + 1) 4096 exactly, out = (Y 2^22 + D/2) / D */
    const int Y = (100 * 4899 + 150 * 9617 + 200 * 1868 + 8192) >> 14;
    const int U = ((200 - Y) * 8061 + 128 * 16384 + 8192) / 16384;
    const int V = ((100 - Y) * 14369 + 128 * 16384 + 8192) / 16384;
    const int D = (Y + 1) * 4096;
    const int yq = (int)(((int64_t)Y * 4194304 + D / 2) / D);
    assert_int_equal(Y, 141);
    assert_int_equal(U, 157);
    assert_int_equal(V, 92);
    assert_int_equal(yq, 1017);
    init_default();
    const k_plane_t pl = rolled_plane();
    assert_int_equal(pstep(&g_s, g_img, &pl, &g_out), LRV_OK);
    for (int k = 0; k < PYR_ROWS; k++) {
        int w = 0;
        const int16_t *yuv = out_row_yuv(&g_out, k, &w);
        assert_non_null(yuv);
        int bad = 0;
        for (int i = 0; i < 12 * w; i++) {
            bad += yuv[i] != yq;
            bad += yuv[12 * w + i] != (U - 128) * 4;
            bad += yuv[24 * w + i] != (V - 128) * 4;
        }
        assert_int_equal(bad, 0);
    }
}

/* ---- off-image rows, bad input ------------------------------------------------ */

static void test_pyr_off_image(void **state)
{
    (void)state;
    memset(g_img, 77, sizeof g_img);
    init_default();
    /* camera 5 m above the plane: the nearest row's centre line (6.6 m) is below the image */
    const k_plane_t high = { { 0.0f, 0.0f, 1.0f }, 4.0f };
    assert_int_equal(pstep(&g_s, g_img, &high, &g_out), LRV_OK);
    assert_true(fabs(g_out.height_m - 5.0) < 1e-6);
    const pyr_row_t *r0 = &g_out.rows[0];
    /* row 0 spans 192 + 390 (5/6.633 - sin)/cos -+ 40.2: 369.4 .. 449.8; support counts
     * its 12 scan lines through pyramid pixel centres, v = 369.4 + 6.7 (y + 0.5):
     * 2 of them inside (v <= 384) */
    const double vc = 192.0 + 390.0 * (5.0 / row_depth(0) - SP) / CP;
    int lines_in = 0;
    for (int y = 0; y < 12; y++) lines_in += vc - 40.2 + 6.7 * (y + 0.5) <= 384.0;
    assert_int_equal(lines_in, 2);
    const double sup_exp = lines_in / 12.0;
    print_message("camera 5 m up: row 0 support %.4f (analytic %.4f), flags %x, off-image rows %d\n", r0->support,
                  sup_exp, r0->flags, g_out.n_off_image_rows);
    assert_true(fabs(r0->support - sup_exp) < 1e-4);
    assert_true(r0->flags & PYR_ROW_OFF_IMAGE);
    assert_true(g_out.n_off_image_rows >= 1);
    int w = 0;
    const int16_t *yuv = out_row_yuv(&g_out, 0, &w);
    assert_non_null(yuv);   /* still produced, from replicated borders */
    assert_int_equal(w, 76);
    int n = 0;
    const pyr_window_t *win = out_windows(&g_out, &n);
    assert_true(win[0].flags & PYR_WIN_OFF_IMAGE);
    assert_false(g_out.rows[3].flags & PYR_ROW_OFF_IMAGE);
    /* a 20 deg downhill: its horizon drops to 8 deg below the optical axis,
     * v = 192 + 390 tan 8 deg, and every row crowds above it, inside the image */
    const k_plane_t down = { { 0.34202014f, 0.0f, 0.93969262f }, 0.0f };
    assert_int_equal(pstep(&g_s, g_img, &down, &g_out), LRV_OK);
    print_message("downhill 20 deg: horizon v %.3f (analytic %.3f)\n", g_out.horizon_v, 192.0 + 390.0 * 0.14054083);
    assert_true(fabs(g_out.horizon_v - (192.0 + 390.0 * 0.14054083)) < 1e-2);
    for (int k = 0; k < PYR_ROWS; k++) {
        print_message("downhill 20 deg: row %d centre v %.1f support %.3f flags %x\n", k,
                      0.5 * (g_out.rows[k].E[1] + g_out.rows[k].F[1]), g_out.rows[k].support, g_out.rows[k].flags);
        assert_false(g_out.rows[k].flags & PYR_ROW_OFF_IMAGE);
    }
    /* a 20 deg uphill: its horizon rises to 32 deg above the axis, v = 192 - 390 tan 32 deg
     * = -51.7, and the far rows leave the top of the image */
    const k_plane_t up = { { -0.34202014f, 0.0f, 0.93969262f }, 0.0f };
    assert_int_equal(pstep(&g_s, g_img, &up, &g_out), LRV_OK);
    print_message("uphill 20 deg: horizon v %.3f (analytic %.3f)\n", g_out.horizon_v, 192.0 - 390.0 * 0.62486935);
    assert_true(fabs(g_out.horizon_v - (192.0 - 390.0 * 0.62486935)) < 1e-2);
    for (int k = 0; k < PYR_ROWS; k++)
        print_message("uphill 20 deg: row %d centre v %.1f support %.3f flags %x\n", k,
                      0.5 * (g_out.rows[k].E[1] + g_out.rows[k].F[1]), g_out.rows[k].support, g_out.rows[k].flags);
    assert_false(g_out.rows[0].flags & PYR_ROW_OFF_IMAGE);
    assert_true(g_out.rows[6].flags & PYR_ROW_OFF_IMAGE);
    assert_true(g_out.rows[6].support == 0.0f);
    assert_non_null(out_row_yuv(&g_out, 6, &w));
    win = out_windows(&g_out, &n);
    for (int i = g_out.rows[6].first_window; i < n; i++) assert_true(win[i].flags & PYR_WIN_OFF_IMAGE);
}

static void test_pyr_bad_input(void **state)
{
    (void)state;
    pyr_cfg_t cfg;
    pyr_cfg_default(&cfg);
    test_cam(&cfg.cam);
    static pyr_state_t s2;
    memset(&s2, 0, sizeof s2);
    memset(g_img, 90, sizeof g_img);
    assert_int_equal(pstep(&s2, g_img, &flat, &g_out), LRV_ERR_STATE);
    assert_int_equal(pyr_init(NULL, &cfg), LRV_ERR_ARG);
    assert_int_equal(pyr_init(&s2, NULL), LRV_ERR_ARG);
    {
        pyr_cfg_t c = cfg;
        c.cam.width = 100;
        assert_non_null(pyr_cfg_check(&c));
        assert_int_equal(pyr_init(&s2, &c), LRV_ERR_RANGE);
        c = cfg;
        c.cam.R_body_cam[0] = 0.5f;   /* not a rotation */
        assert_int_equal(pyr_init(&s2, &c), LRV_ERR_RANGE);
        c = cfg;
        for (int i = 0; i < 3; i++) c.cam.R_body_cam[3 + i] = -c.cam.R_body_cam[3 + i];   /* a reflection */
        assert_non_null(pyr_cfg_check(&c));
        c = cfg;
        c.far_m = 0.0f;
        assert_int_equal(pyr_init(&s2, &c), LRV_ERR_RANGE);
        c = cfg;
        c.cam.fx = NAN;
        assert_int_equal(pyr_init(&s2, &c), LRV_ERR_RANGE);
    }
    assert_int_equal(pyr_init(&s2, &cfg), LRV_OK);
    assert_int_equal(pstep(NULL, g_img, &flat, &g_out), LRV_ERR_ARG);
    assert_int_equal(pstep(&s2, NULL, &flat, &g_out), LRV_ERR_ARG);
    assert_int_equal(pstep(&s2, g_img, NULL, &g_out), LRV_ERR_ARG);
    assert_int_equal(pstep(&s2, g_img, &flat, NULL), LRV_ERR_ARG);
    const k_plane_t bad[] = {
        { { 0.0f, 0.0f, -1.0f }, 0.0f },            /* n_z < 0 */
        { { 1.0f, 0.0f, 0.0f }, -5.0f },            /* a vertical plane (a wall 5 m ahead) */
        { { 0.0f, 1.0f, 0.0f }, 0.0f },             /* vertical, edge-on */
        { { 0.8660254f, 0.0f, 0.5f - 1e-3f }, 0.0f }, /* steeper than 60 deg */
        { { 0.0f, 0.0f, 2.0f }, 0.0f },             /* not unit */
        { { NAN, 0.0f, 1.0f }, 0.0f },
        { { 0.0f, 0.0f, 1.0f }, INFINITY },
        { { 0.0f, 0.0f, 1.0f }, -1.0f },            /* the camera on the plane */
        { { 0.0f, 0.0f, 1.0f }, -3.0f },            /* the camera below it */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        /* a good frame first: a failed step must invalidate it */
        assert_int_equal(pstep(&s2, g_img, &flat, &g_out), LRV_OK);
        assert_int_equal(pstep(&s2, g_img, &bad[i], &g_out), LRV_ERR_RANGE);
        assert_int_equal(g_out.n_rows, 0);
        assert_int_equal(g_out.n_windows, 0);
        int w = 1, n = 1;
        assert_null(out_row_yuv(&g_out, 0, &w));
        assert_int_equal(w, 0);
        assert_null(out_windows(&g_out, &n));
        assert_int_equal(n, 0);
    }
    assert_int_equal(pstep(&s2, g_img, &flat, &g_out), LRV_OK);
    {
        int w7 = 1;
        assert_null(out_row_yuv(&g_out, 7, &w7));
    }
    assert_true(pyr_band_scale(0) == 6.7f && pyr_band_scale(6) == 1.0f && pyr_band_scale(7) == 0.0f);
    assert_true(pyr_band_near_m(3) == 27.8f && pyr_band_far_m(3) == 44.2f);
}

/* ---- determinism and golden hash --------------------------------------------- */



/* Textured ground (body x, y value noise, tinted) under the flat-ground rig,
 * sky above: + - * / floor only, the same image on every target. */
static void render_textured(void)
{
    sup_cam_t c;
    test_cam(&c);
    for (int v = 0; v < H; v++) {
        for (int u = 0; u < W; u++) {
            const double dc[3] = { (u - 255.5) / 390.0, (v - 191.5) / 390.0, 1.0 };
            double d[3];
            for (int k = 0; k < 3; k++)
                d[k] = c.R_body_cam[k * 3] * dc[0] + c.R_body_cam[k * 3 + 1] * dc[1] + c.R_body_cam[k * 3 + 2] * dc[2];
            uint8_t *o = &g_img[3 * (v * W + u)];
            if (d[2] < -1e-9) {
                const double t = -1.0 / d[2], x = t * d[0], y = t * d[1];
                const double g = 0.7 * lrv_test_vnoise(y, x, 0.1, 0.3, 1) + 0.3 * lrv_test_vnoise(y, x, 0.8, 2.0, 2);
                const double tint = lrv_test_vnoise(y, x, 3.0, 6.0, 3);
                o[0] = (uint8_t)(30.0 + 180.0 * g * (0.7 + 0.3 * tint));
                o[1] = (uint8_t)(40.0 + 170.0 * g);
                o[2] = (uint8_t)(20.0 + 120.0 * g * (1.0 - 0.3 * tint));
            } else {
                o[0] = 150;
                o[1] = (uint8_t)(170 + v / 8);
                o[2] = 230;
            }
        }
    }
}

static uint32_t fnv(uint32_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 16777619u;
    }
    return h;
}

static uint32_t fnv_f(uint32_t h, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    const uint8_t b[4] = { (uint8_t)u, (uint8_t)(u >> 8), (uint8_t)(u >> 16), (uint8_t)(u >> 24) };
    return fnv(h, b, 4);
}

static uint32_t fnv_i(uint32_t h, int32_t v)
{
    const uint32_t u = (uint32_t)v;
    const uint8_t b[4] = { (uint8_t)u, (uint8_t)(u >> 8), (uint8_t)(u >> 16), (uint8_t)(u >> 24) };
    return fnv(h, b, 4);
}

static uint32_t pyr_hash(const pyr_state_t *s, const pyr_out_t *out)
{
    uint32_t h = 2166136261u;
    for (int k = 0; k < PYR_ROWS; k++) {
        const pyr_row_t *r = &out->rows[k];
        const int w = r->width;
        const int16_t *yuv = out->yuv[k];
        for (int i = 0; i < 36 * w; i++) h = fnv_i(h, yuv[i]);
        for (int i = 0; i < 2; i++) h = fnv_f(fnv_f(h, r->E[i]), r->F[i]);
        for (int i = 0; i < 8; i++) h = fnv_f(h, r->corner[i / 2][i % 2]);
        h = fnv_f(fnv_f(fnv_f(h, r->cos_t), r->sin_t), r->support);
        h = fnv_i(fnv_i(fnv_i(h, r->width), r->n_windows), r->flags);
    }
    (void)s;
    const int n = out->n_windows;
    const pyr_window_t *win = out->win;
    for (int i = 0; i < n; i++) {
        const pyr_window_t *w = &win[i];
        h = fnv_i(fnv_i(fnv_i(h, w->row), w->col), w->flags);
        h = fnv_i(fnv_i(fnv_i(fnv_i(h, w->rect.x), w->rect.y), w->rect.w), w->rect.h);
        for (int c = 0; c < 8; c++) h = fnv_f(h, w->quad[c / 2][c % 2]);
        for (int c = 0; c < 3; c++) h = fnv_f(fnv_f(h, w->ground[c]), w->centre[c]);
    }
    return h;
}

#define GOLDEN_FLAT   0x922ef086u   /* x86-64, aarch64 and i686 (qemu) alike */
#define GOLDEN_ROLLED 0x79bb954bu

static void test_pyr_golden(void **state)
{
    (void)state;
    render_textured();
    init_default();
    const k_plane_t rolled = rolled_plane();
    assert_int_equal(pstep(&g_s, g_img, &flat, &g_out), LRV_OK);
    const uint32_t h1 = pyr_hash(&g_s, &g_out);
    assert_int_equal(pstep(&g_s, g_img, &rolled, &g_out), LRV_OK);
    const uint32_t h2 = pyr_hash(&g_s, &g_out);
    assert_int_equal(pstep(&g_s, g_img, &flat, &g_out), LRV_OK);
    assert_int_equal(pyr_hash(&g_s, &g_out), h1);   /* deterministic, no state carried over */
    /* the image itself, to tell an input difference from a pyramid one */
    const uint32_t hi = fnv(2166136261u, g_img, sizeof g_img);
    print_message("golden: image %08x, flat %08x, rolled %08x\n", hi, h1, h2);
    assert_int_equal(h1, GOLDEN_FLAT);
    assert_int_equal(h2, GOLDEN_ROLLED);
}

/* ---- Q5.10 -> u8 (the RBF input mapping shared with lrv-dataset) ----------- */

static void test_pyr_u8_of_q5_10(void **state)
{
    (void)state;
    /* Y: round(q / 8), ties away from zero, clamped to 0..255 */
    static const int16_t yq[] = { INT16_MIN, -1024, -5, -4, -3, -1, 0, 3, 4, 11, 12, 1024,
                                  2035, 2036, 2039, 2040, 2043, 2044, 2048, 4096, INT16_MAX };
    static const uint8_t yu[] = { 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 2, 128,
                                  254, 255, 255, 255, 255, 255, 255, 255, 255 };
    for (size_t i = 0; i < sizeof yq / sizeof yq[0]; i++) assert_int_equal(pyr_u8_of_y_q5_10(yq[i]), yu[i]);
    /* U, V: q / 4 (truncated) + 128, clamped: the inverse of (u - 128) * 4 */
    static const int16_t uq[] = { INT16_MIN, -516, -512, -508, -5, -4, -1, 0, 3, 4, 508, 511, 512, INT16_MAX };
    static const uint8_t uu[] = { 0, 0, 0, 1, 127, 127, 128, 128, 128, 129, 255, 255, 255, 255 };
    for (size_t i = 0; i < sizeof uq / sizeof uq[0]; i++) assert_int_equal(pyr_u8_of_uv_q5_10(uq[i]), uu[i]);
    /* every int16: the formulas as documented, and u8 -> Q5.10 -> u8 exact */
    for (int32_t q = INT16_MIN; q <= INT16_MAX; q++) {
        const int32_t y = q <= 0 ? 0 : (q + 4) / 8, uv = q / 4 + 128;
        assert_int_equal(pyr_u8_of_y_q5_10((int16_t)q), y > 255 ? 255 : y);
        assert_int_equal(pyr_u8_of_uv_q5_10((int16_t)q), uv < 0 ? 0 : uv > 255 ? 255 : uv);
    }
    for (int u = 0; u < 256; u++) assert_int_equal(pyr_u8_of_uv_q5_10((int16_t)((u - 128) * 4)), u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pyr_flat_rows),
        cmocka_unit_test(test_pyr_flat_windows),
        cmocka_unit_test(test_pyr_rolled),
        cmocka_unit_test(test_pyr_rolled_windows),
        cmocka_unit_test(test_pyr_constant_colour),
        cmocka_unit_test(test_pyr_off_image),
        cmocka_unit_test(test_pyr_bad_input),
        cmocka_unit_test(test_pyr_golden),
        cmocka_unit_test(test_pyr_u8_of_q5_10),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
