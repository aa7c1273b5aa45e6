/* test_fastloop.c - the fast loop (src/fastloop.h) on ray-cast 160x120
 * stereo pairs of known geometry: flat textured ground, a box face standing
 * on it inside 5 m, seen by a forward eye and by an eye yawed 22 degrees as
 * on the robot; the plane hold by time and its fallback; bad input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fastloop.h"
#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"
#include "lrv_test_scene.h"
#include "slowloop.h"

#define W 160
#define H 120
#define T0_NS INT64_C(1000000000)
#define FRAME_NS INT64_C(100000000)

/* sin and cos of 22 degrees as constants (libm's may differ between targets) */
#define SIN22 0.37460659341591204
#define COS22 0.92718385456678742

static fl_state_t g_s;
static fl_out_t g_out, g_out2;
static uint8_t g_l[W * H * 3], g_r[W * H * 3];

/* The 160x120 eye of SPEC 2 (f 122, 1 m up, pitched 12 degrees down), yawed
 * by (sy, cy) and placed at (tx, ty, 1): lrv_log_default_rig's axes. */
static void rig(sup_cam_t *c, double sy, double cy, double tx, double ty)
{
    const double sp = LRV_TEST_SIN12, cp = LRV_TEST_COS12;
    memset(c, 0, sizeof *c);
    c->width = W;
    c->height = H;
    c->fx = c->fy = 122.0f;
    c->cx = 79.5f;
    c->cy = 59.5f;
    c->baseline_m = 0.12f;
    const double z[3] = { cp * cy, cp * sy, -sp }, x[3] = { sy, -cy, 0.0 };
    const double y[3] = { z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0] };
    for (int i = 0; i < 3; i++) {
        c->R_body_cam[3 * i] = (float)x[i];
        c->R_body_cam[3 * i + 1] = (float)y[i];
        c->R_body_cam[3 * i + 2] = (float)z[i];
    }
    c->t_body_cam[0] = (float)tx;
    c->t_body_cam[1] = (float)ty;
    c->t_body_cam[2] = 1.0f;
}

/* The scene: ground z = 0 and, with box, a face x = BOX_X, |y - BOX_Y| <=
 * BOX_HW, 0 <= z <= BOX_H (body frame), value-noise textured. */
#define BOX_X 3.0
#define BOX_Y 0.3
#define BOX_HW 0.5
#define BOX_H 0.6

static uint8_t cast(int box, const double c[3], const double d[3])
{
    double best = 1e30;
    int what = 0;
    if (d[2] < -1e-9) {
        best = -c[2] / d[2];
        what = 1;
    }
    if (box && d[0] > 1e-9) {
        const double s = (BOX_X - c[0]) / d[0];
        const double y = c[1] + s * d[1], z = c[2] + s * d[2];
        if (s > 0 && s < best && fabs(y - BOX_Y) <= BOX_HW && z >= 0 && z <= BOX_H) {
            best = s;
            what = 2;
        }
    }
    const double x = c[0] + best * d[0], y = c[1] + best * d[1], z = c[2] + best * d[2];
    double v;
    switch (what) {
    case 1: v = 0.7 * lrv_test_vnoise(y, x, 0.04, 0.40, 1) + 0.3 * lrv_test_vnoise(y, x, 0.16, 1.6, 2); break;
    case 2: v = 0.7 * lrv_test_vnoise(y, z, 0.04, 0.10, 3) + 0.3 * lrv_test_vnoise(y, z, 0.16, 0.4, 4); break;
    default: return 200;
    }
    return (uint8_t)lround(30.0 + 190.0 * v);
}

/* Both views, 3x3 supersampled (lrv_test_scene.h's eye centres). */
static void render(const sup_cam_t *cam, int box)
{
    for (int eye = 0; eye < 2; eye++) {
        uint8_t *img = eye ? g_r : g_l;
        double c[3];
        lrv_test_eye_centre(cam, eye, c);
        for (int v = 0; v < H; v++)
            for (int u = 0; u < W; u++) {
                int acc = 0;
                for (int sy = 0; sy < 3; sy++)
                    for (int sx = 0; sx < 3; sx++) {
                        double d[3];
                        lrv_test_ray(cam, u + (sx - 1) / 3.0, v + (sy - 1) / 3.0, d);
                        acc += cast(box, c, d);
                    }
                uint8_t *o = &img[3 * (v * W + u)];
                o[0] = o[1] = o[2] = (uint8_t)((acc + 4) / 9);
            }
    }
}

static void init_cam(const sup_cam_t *cam)
{
    fl_cfg_t cfg;
    fl_cfg_default(&cfg);
    cfg.cam = *cam;
    assert_int_equal(fl_init(&g_s, &cfg), LRV_OK);
}

static fl_in_t input(int64_t t_ns)
{
    fl_in_t in;
    memset(&in, 0, sizeof in);
    in.stamp.t_ns = t_ns;
    in.pose.t_ns = t_ns;
    in.pose.valid = 1;
    in.width = W;
    in.height = H;
    in.left_rgb = g_l;
    in.right_rgb = g_r;
    return in;
}

static void check_out_invariants(const fl_out_t *o)
{
    assert_int_equal(o->n_points, o->n_ground + o->n_obstacle);
    assert_true(o->n_negative <= o->n_obstacle);
    assert_int_equal(o->n_stereo, o->n_far + o->n_points + o->n_overhang + o->n_dip);
    int ng = 0;
    for (int i = 0; i < o->n_points; i++) {
        const nav_point_t *p = &o->pts[i];
        const double r = sqrt((double)p->x_mm * p->x_mm + (double)p->y_mm * p->y_mm);
        assert_true(r <= 5000.0);
        assert_int_equal(p->reserved, 0);
        if (p->kind == NAV_PT_GROUND) {
            ng++;
            assert_true(p->h_mm >= -150 && p->h_mm <= 150);
        } else {
            assert_int_equal(p->kind, NAV_PT_OBSTACLE);
            assert_true((p->h_mm > 150 && p->h_mm <= 1500) || p->h_mm < -300);
        }
    }
    assert_int_equal(ng, o->n_ground);
}

/* Flat ground seen by the forward eye: the points are ground, out to 5 m. */
static void test_fl_flat_ground(void **state)
{
    (void)state;
    sup_cam_t cam;
    rig(&cam, 0.0, 1.0, 0.35, 0.0);
    render(&cam, 0);
    init_cam(&cam);
    fl_in_t in = input(T0_NS);
    lrv_heap_guard_arm();
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    check_out_invariants(&g_out);
    double rmax = 0;
    for (int i = 0; i < g_out.n_points; i++) {
        const nav_point_t *p = &g_out.pts[i];
        const double r = sqrt((double)p->x_mm * p->x_mm + (double)p->y_mm * p->y_mm);
        if (r > rmax) rmax = r;
    }
    print_message("flat: %d valid, %d stereo, %d ground, %d obstacle (%d negative), %d far, %d dip, %d overhang; "
                  "farthest %.0f mm\n", g_out.n_valid_disp, g_out.n_stereo, g_out.n_ground, g_out.n_obstacle,
                  g_out.n_negative, g_out.n_far, g_out.n_dip, g_out.n_overhang, rmax);
    assert_int_equal(g_out.plane_source, FL_PLANE_DEFAULT);
    assert_int_equal(g_out.plane_rejected, 0);
    assert_true(g_out.n_ground > 4000);
    assert_true(g_out.n_obstacle * 200 < g_out.n_ground);   /* under 0.5% false obstacles */
    assert_true(rmax > 4800.0);
    assert_true(g_out.n_far > 0);
}

/* The box face at x = 3 m, |y - 0.3| <= 0.5 m, 0.6 m high: its points are
 * obstacles where it stands (x within 0.15 m, y within the face), ground
 * before it stays ground.  eye: 0 the forward eye, 1 the robot's left eye
 * yawed 22 degrees, 0.35 m ahead and 0.14 m left of the centre. */
static void box_case(int eye)
{
    sup_cam_t cam;
    if (eye) rig(&cam, SIN22, COS22, 0.35, 0.14);
    else rig(&cam, 0.0, 1.0, 0.35, 0.0);
    render(&cam, 1);
    init_cam(&cam);
    fl_in_t in = input(T0_NS);
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
    check_out_invariants(&g_out);
    int on_face = 0, off_face = 0, near_ground = 0, near_obst = 0;
    double hmax = 0, dmax = 0, xmin = 1e9;
    for (int i = 0; i < g_out.n_points; i++) {
        const nav_point_t *p = &g_out.pts[i];
        const double x = p->x_mm / 1000.0, y = p->y_mm / 1000.0;
        if (p->kind == NAV_PT_OBSTACLE) {
            if (fabs(x - BOX_X) <= 0.15 && fabs(y - BOX_Y) <= BOX_HW + 0.05) {
                on_face++;
                if (p->h_mm > hmax) hmax = p->h_mm;
            } else {
                off_face++;
            }
            /* distance in the ground plane from the face's segment */
            const double dx = fabs(x - BOX_X), dy = fmax(0.0, fabs(y - BOX_Y) - BOX_HW);
            const double d = sqrt(dx * dx + dy * dy);
            if (d > dmax) dmax = d;
            if (x < xmin) xmin = x;
        }
        if (x < BOX_X - 0.3) {
            near_ground += p->kind == NAV_PT_GROUND;
            near_obst += p->kind == NAV_PT_OBSTACLE;
        }
    }
    print_message("box (eye %d): %d obstacle points on the face, %d elsewhere, farthest %.3f m from it, nearest "
                  "x %.3f m, highest %.0f mm; before it %d ground, %d obstacle\n", eye, on_face, off_face, dmax, xmin,
                  hmax, near_ground, near_obst);
    /* The face above the ground band, (0.6 - 0.15) m by 1 m, is about 18 x 40 px at 3 m.  85% of the
     * obstacle points are within 0.15 m of it; none is nearer than 0.45 m before it or farther than 1.2 m
     * from it: those are the mixed pixels of its edges (the 9x9 SAD window straddling its top edge against
     * the sky, and its side edges against the ground behind, matched at the face's disparity or between) */
    assert_true(on_face > 300);
    assert_true(off_face * 100 < on_face * 15);
    assert_true(xmin > BOX_X - 0.45);
    assert_true(dmax < 1.2);
    assert_true(hmax > 500 && hmax < 700);
    assert_true(near_ground > 2000);
    assert_true(near_obst * 200 < near_ground);
}

static void test_fl_box_forward(void **state)
{
    (void)state;
    box_case(0);
}

static void test_fl_box_yawed_eye(void **state)
{
    (void)state;
    box_case(1);
}

/* The slow loop's plane is used while it is at most plane_hold_ns from the
 * frame (either way), then the default plane; a plane flagged valid but
 * unusable falls back at once.  A plane 0.5 m above the ground makes the
 * ground 500 mm below it: negative obstacles. */
static void test_fl_plane_hold(void **state)
{
    (void)state;
    sup_cam_t cam;
    rig(&cam, 0.0, 1.0, 0.35, 0.0);
    render(&cam, 0);
    init_cam(&cam);
    const k_plane_t high = { { 0.0f, 0.0f, 1.0f }, -0.5f };
    int64_t t = T0_NS;
    fl_in_t in = input(t);
    assert_int_equal(fl_step(&g_s, &in, &g_out2), LRV_OK);   /* no plane: default */
    assert_int_equal(g_out2.plane_source, FL_PLANE_DEFAULT);
    const int32_t n_ground_default = g_out2.n_ground;

    static const struct { int64_t age_ns; int held; } cases[] = {
        { 0, 1 }, { SL_PLANE_HOLD_NS, 1 }, { SL_PLANE_HOLD_NS + 1, 0 }, { -SL_PLANE_HOLD_NS, 1 },
        { -SL_PLANE_HOLD_NS - 1, 0 }, { INT64_C(1000000000), 1 },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        t += FRAME_NS;
        in = input(t);
        in.plane = high;
        in.plane_valid = 1;
        in.plane_t_ns = t - cases[k].age_ns;
        assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
        check_out_invariants(&g_out);
        assert_int_equal(g_out.plane_rejected, 0);
        if (cases[k].held) {
            assert_int_equal(g_out.plane_source, FL_PLANE_HELD);
            assert_memory_equal(&g_out.plane, &high, sizeof high);
            /* the ground is now 0.5 m below the plane: negative obstacles */
            assert_true(g_out.n_ground * 100 < n_ground_default);
            assert_true(g_out.n_negative > n_ground_default * 9 / 10);
            for (int i = 0; i < g_out.n_points; i++)
                if (g_out.pts[i].kind == NAV_PT_OBSTACLE) assert_true(g_out.pts[i].h_mm < -300);
        } else {
            assert_int_equal(g_out.plane_source, FL_PLANE_DEFAULT);
            assert_int_equal(g_out.n_ground, n_ground_default);
            /* same images, same plane: the same points as the first frame */
            assert_int_equal(g_out.n_points, g_out2.n_points);
            assert_memory_equal(g_out.pts, g_out2.pts, (size_t)g_out.n_points * sizeof(nav_point_t));
        }
    }
    /* unusable planes flagged valid: the default plane, plane_rejected */
    const k_plane_t bad[] = {
        { { NAN, 0.0f, 1.0f }, 0.0f }, { { 0.0f, 0.0f, 1.0f }, NAN }, { { 0.0f, 0.0f, INFINITY }, 0.0f },
        { { 1.0f, 0.0f, 0.0f }, 0.0f },          /* a wall */
        { { 0.0f, 0.0f, 0.5f }, 0.0f },          /* not unit */
        { { 0.0f, 0.0f, 1.0f }, 70.0f },         /* no fixed-point form (|d| > 65.535 m) */
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        t += FRAME_NS;
        in = input(t);
        in.plane = bad[k];
        in.plane_valid = 1;
        in.plane_t_ns = t;
        assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
        assert_int_equal(g_out.plane_source, FL_PLANE_DEFAULT);
        assert_int_equal(g_out.plane_rejected, 1);
        assert_int_equal(g_out.n_ground, n_ground_default);
    }
    /* a plane not flagged valid is ignored, however good */
    t += FRAME_NS;
    in = input(t);
    in.plane = high;
    in.plane_t_ns = t;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.plane_source, FL_PLANE_DEFAULT);
    assert_int_equal(g_out.plane_rejected, 0);
}

static void test_fl_bad_input(void **state)
{
    (void)state;
    sup_cam_t cam;
    rig(&cam, 0.0, 1.0, 0.35, 0.0);
    render(&cam, 1);
    fl_cfg_t cfg;
    fl_cfg_default(&cfg);
    assert_string_equal(fl_cfg_check(&cfg), "cam");   /* cam not filled in */
    assert_int_equal(fl_init(&g_s, &cfg), LRV_ERR_RANGE);
    assert_int_equal(g_s.ready, 0);
    assert_int_equal(fl_init(NULL, &cfg), LRV_ERR_ARG);
    assert_int_equal(fl_init(&g_s, NULL), LRV_ERR_ARG);
    assert_string_equal(fl_cfg_check(NULL), "cfg");
    static const struct { const char *field; int which; } bad[] = {
        { "stereo", 0 }, { "stereo", 1 }, { "max_range_m", 2 }, { "max_range_m", 3 }, { "ground_thresh_mm", 4 },
        { "max_obstacle_mm", 5 }, { "neg_obstacle_mm", 6 }, { "plane_hold_ns", 7 }, { "default_plane", 8 },
        { "period_ns", 9 }, { "cam", 10 },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        fl_cfg_default(&cfg);
        cfg.cam = cam;
        switch (bad[k].which) {
        case 0: cfg.stereo.num_disp = 128; break;
        case 1: cfg.stereo.block = 4; break;
        case 2: cfg.max_range_m = NAN; break;
        case 3: cfg.max_range_m = 0.2f; break;
        case 4: cfg.ground_thresh_mm = 5; break;
        case 5: cfg.max_obstacle_mm = cfg.ground_thresh_mm; break;
        case 6: cfg.neg_obstacle_mm = 100; break;
        case 7: cfg.plane_hold_ns = -1; break;
        case 8: cfg.default_plane.n[2] = NAN; break;
        case 9: cfg.period_ns = -1; break;
        default: cfg.cam.width = 161; break;
        }
        assert_string_equal(fl_cfg_check(&cfg), bad[k].field);
        assert_int_equal(fl_init(&g_s, &cfg), LRV_ERR_RANGE);
    }
    fl_cfg_default(&cfg);
    cfg.cam = cam;
    cfg.neg_obstacle_mm = 0;   /* off is valid */
    assert_null(fl_cfg_check(&cfg));
    /* before init */
    fl_in_t in = input(T0_NS);
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_STATE);
    init_cam(&cam);
    assert_int_equal(fl_step(NULL, &in, &g_out), LRV_ERR_ARG);
    assert_int_equal(fl_step(&g_s, NULL, &g_out), LRV_ERR_ARG);
    assert_int_equal(fl_step(&g_s, &in, NULL), LRV_ERR_ARG);
    in.left_rgb = NULL;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_ARG);
    in = input(T0_NS);
    in.right_rgb = NULL;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_ARG);
    in = input(T0_NS);
    in.width = W / 2;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_SIZE);
    in = input(T0_NS);
    in.height = H + 1;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_SIZE);
    lrv_telemetry_t tel;
    assert_int_equal(fl_telemetry(&g_s, &tel), LRV_OK);
    assert_int_equal(tel.steps, 0);   /* refused calls are not steps */
    /* time runs forward: the same or an earlier stamp is refused, out untouched */
    in = input(T0_NS);
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
    memcpy(&g_out2, &g_out, offsetof(fl_out_t, pts));
    g_out.n_points = -7;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    in.stamp.t_ns = T0_NS - 1;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    in.stamp.t_ns = INT64_MIN;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    assert_int_equal(g_out.n_points, -7);
    /* the refused frames changed nothing: the next frame is as the first */
    in.stamp.t_ns = T0_NS + FRAME_NS;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_points, g_out2.n_points);
    assert_int_equal(fl_telemetry(&g_s, &tel), LRV_OK);
    assert_int_equal(tel.steps, 2);
    assert_int_equal(tel.assert_failures, 0);
    assert_int_equal(fl_telemetry(NULL, &tel), LRV_ERR_ARG);
    assert_int_equal(fl_telemetry(&g_s, NULL), LRV_ERR_ARG);
    /* a black frame and a saturated one: no points, no crash */
    memset(g_l, 0, sizeof g_l);
    memset(g_r, 255, sizeof g_r);
    in.stamp.t_ns += FRAME_NS;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.n_points, 0);
}

/* Golden hash of the output on the box scene seen by the yawed eye, with a
 * held tilted plane (the same on x86-64, aarch64 and i686). */
static void test_fl_golden(void **state)
{
    (void)state;
    sup_cam_t cam;
    rig(&cam, SIN22, COS22, 0.35, 0.14);
    render(&cam, 1);
    init_cam(&cam);
    fl_in_t in = input(T0_NS);
    in.plane_valid = 1;
    in.plane_t_ns = T0_NS - FRAME_NS;
    in.plane.n[0] = 0.02f;
    in.plane.n[1] = -0.01f;
    in.plane.n[2] = 0.99975f;
    in.plane.d = 0.03f;
    assert_int_equal(fl_step(&g_s, &in, &g_out), LRV_OK);
    assert_int_equal(g_out.plane_source, FL_PLANE_HELD);
    const uint32_t h = lrv_test_fnv1a(lrv_test_fnv1a(2166136261u, &g_out.n_valid_disp, offsetof(fl_out_t, pts) -
                                   offsetof(fl_out_t, n_valid_disp)),
                             g_out.pts, (size_t)g_out.n_points * sizeof(nav_point_t));
    print_message("golden: %d points (%d ground, %d obstacle), hash 0x%08x\n", g_out.n_points, g_out.n_ground,
                  g_out.n_obstacle, h);
    assert_int_equal(h, 0xdd1603c8u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fl_bad_input),
        cmocka_unit_test(test_fl_flat_ground),
        cmocka_unit_test(test_fl_box_forward),
        cmocka_unit_test(test_fl_box_yawed_eye),
        cmocka_unit_test(test_fl_plane_hold),
        cmocka_unit_test(test_fl_golden),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
