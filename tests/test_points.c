/* test_points.c - k_disp_to_points_s16: hand-computed points, rounding ties
 * and saturation, an exact integer model and the float twin over a full
 * 512x384 map, flat ground seen by the rig's 12-degree-down camera at 1 m,
 * skipped disparities, bad input and a golden hash for bit identity.
 *
 * The integer model here rotates the unrounded camera point
 * (Z kx, Z ky, Z 2^16) in Q16 by R in Q14 and divides by 2^30 with a
 * division-based rounding: the kernel factors the same integer sum
 * differently (Z times the per-pixel direction) and rounds by shifting.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "k_disp_to_points_s16.h"
#include "lrv_heap_guard.h"

#define W K_DISP_TO_POINTS_MAX_W
#define H K_DISP_TO_POINTS_MAX_H
#define NPIX (W * H)

static k_disp_to_points_params_t prm;
static int16_t disp[NPIX];
static int16_t xyz[3 * NPIX];
static float xyzf[3 * NPIX];
static int32_t idx[NPIX], idxf[NPIX];

/* The lagr-sim rig's left camera of the left eye (platform/log: yaw 22 deg,
 * pitch 12 deg down, 1 m up), as float literals so the golden hash does not
 * depend on any libm. */
static const float rig_R[9] = {
    3.746065934e-01f, -1.927723629e-01f, 9.069226628e-01f,
    -9.271838546e-01f, -7.788509023e-02f, 3.664205406e-01f,
    0.000000000e+00f, -9.781476007e-01f, -2.079116908e-01f,
};
static const float rig_t[3] = { 3.275236044e-01f, 1.356310313e-01f, 1.000000000e+00f };

/* camera -> body with no tilt: body x = cam z, body y = -cam x, body z = -cam y */
static const float level_R[9] = { 0, 0, 1, -1, 0, 0, 0, -1, 0 };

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

static int64_t div_round(int64_t num, int64_t den)
{
    int64_t q = num < 0 ? -num : num;
    q = (q + den / 2) / den;
    return num < 0 ? -q : q;
}

static int16_t sat16(int64_t v)
{
    return (int16_t)(v > 32767 ? 32767 : v < -32768 ? -32768 : v);
}

/* Integer model of one point. */
static void model_point(const k_disp_to_points_params_t *p, int u, int v, int d, int16_t out[3])
{
    int64_t z = p->z_lut_mm[d];
    int64_t c[3] = { z * p->kx_q15_16[u], z * p->ky_q15_16[v], z * 65536 };
    int k;
    for (k = 0; k < 3; k++) {
        int64_t a = (int64_t)p->R_q1_14[3 * k] * c[0] + (int64_t)p->R_q1_14[3 * k + 1] * c[1]
                    + (int64_t)p->R_q1_14[3 * k + 2] * c[2];
        out[k] = sat16(div_round(a, (int64_t)1 << 30) + p->t_mm[k]);
    }
}

/* k_disp_to_points_params_init from the calibration as separate values;
 * NULL R or t stand for a NULL rig. */
static lrv_status_t params_init(k_disp_to_points_params_t *p, int w, int h, float fx, float fy, float cx, float cy,
                                float baseline_m, const float *R, const float *t, float max_range_m)
{
    k_disp_to_points_rig_t rig;
    const k_dims_t dims = { w, h };
    if (!R || !t)
        return k_disp_to_points_params_init(p, dims, NULL, max_range_m);
    rig.fx = fx; rig.fy = fy; rig.cx = cx; rig.cy = cy; rig.baseline_m = baseline_m;
    memcpy(rig.R_body_cam, R, sizeof rig.R_body_cam);
    memcpy(rig.t_body_cam, t, sizeof rig.t_body_cam);
    return k_disp_to_points_params_init(p, dims, &rig, max_range_m);
}

static int model_takes(const k_disp_to_points_params_t *p, int d)
{
    return d >= 1 && d >= p->min_disp_q11_4 && d < K_DISP_TO_POINTS_MAX_DISP_Q11_4 && p->z_lut_mm[d] <= p->max_range_mm;
}

static void expect_point(int i, int x, int y, int z)
{
    if (xyz[3 * i] != x || xyz[3 * i + 1] != y || xyz[3 * i + 2] != z)
        fail_msg("point %d: (%d, %d, %d), want (%d, %d, %d)", i, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2],
                 x, y, z);
}

/* ---- hand-computed -------------------------------------------------------- */

static void test_points_golden(void **state)
{
    static const float t[3] = { 0.5f, 0.25f, 1.0f };
    int32_t n = -1;
    (void)state;
    /* fx = fy = 100, c = (4, 3), B = 0.1 m: Z = 160000 / d mm; 32 m -> d >= 5 */
    assert_int_equal(params_init(&prm, 8, 6, 100.0f, 100.0f, 4.0f, 3.0f, 0.1f, level_R, t, 32.0f),
                     LRV_OK);
    assert_int_equal(prm.z_lut_mm[160], 1000);
    assert_int_equal(prm.z_lut_mm[2000], 80);
    assert_int_equal(prm.z_lut_mm[3], 53333);
    assert_int_equal(prm.kx_q15_16[6], 1311);                  /* 0.02 * 65536 = 1310.72 */
    assert_int_equal(prm.kx_q15_16[0], -2621);                 /* -0.04 * 65536 = -2621.44 */
    assert_int_equal(prm.ky_q15_16[1], -1311);
    assert_int_equal(prm.R_q1_14[2], 16384);
    assert_int_equal(prm.R_q1_14[3], -16384);
    assert_int_equal(prm.t_mm[1], 250);
    assert_int_equal(prm.max_range_mm, 32000);
    assert_int_equal(prm.min_disp_q11_4, 5);                   /* Z(5) = 32000 is within range */
    memset(disp, 0, sizeof disp);
    disp[1 * 8 + 6] = 160;     /* Z 1000, X 20.004, Y -20.004 -> (1500, 250 - 20, 1000 + 20) */
    disp[5 * 8 + 0] = 2000;    /* Z 80, X -3.1995, Y 1.6004 -> (580, 250 + 3, 1000 - 2) */
    disp[3 * 8 + 4] = 5;       /* Z 32000 on the axis -> (32500, 250, 1000) */
    disp[3 * 8 + 7] = 5;       /* X = 32000 * 1966 / 65536 = 959.96 -> (32500, -710, 1000) */
    disp[2 * 8 + 2] = 4;       /* Z 40000: beyond range, skipped */
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(n, 4);
    expect_point(0, 1500, 230, 1020);
    assert_int_equal(idx[0], 14);
    expect_point(1, 32500, 250, 1000);
    assert_int_equal(idx[1], 28);
    expect_point(2, 32500, -710, 1000);
    assert_int_equal(idx[2], 31);
    expect_point(3, 580, 253, 998);
    assert_int_equal(idx[3], 40);
}

static void test_points_rounding_and_saturation(void **state)
{
    static const float t0[3] = { 0.0f, 0.0f, 0.0f }, t1[3] = { 1.0f, 0.0f, -0.5f };
    int32_t n;
    (void)state;
    assert_int_equal(params_init(&prm, 8, 6, 100.0f, 100.0f, 4.0f, 3.0f, 0.1f, level_R, t0, 32.0f),
                     LRV_OK);
    /* hand-set tables: Z 16384, kx 2 -> cam X 0.5 -> body y -0.5 -> -1 (ties away);
     * ky -6 -> cam Y -1.5 -> body z 1.5 -> 2; kx 6 -> X 1.5 -> y -2; kx 1 -> 0.25 -> 0 */
    prm.z_lut_mm[100] = 16384;
    prm.kx_q15_16[1] = 2; prm.kx_q15_16[2] = 6; prm.kx_q15_16[3] = 1;
    prm.ky_q15_16[0] = -6;
    memset(disp, 0, sizeof disp);
    disp[1] = 100; disp[2] = 100; disp[3] = 100;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(n, 3);
    expect_point(0, 16384, -1, 2);
    expect_point(1, 16384, -2, 2);
    expect_point(2, 16384, 0, 2);
    /* saturation: Z 32000 + t 1 m forward = 33000 -> 32767; far off-axis to the left */
    assert_int_equal(params_init(&prm, 8, 6, 1.0f, 100.0f, 4.0f, 3.0f, 3.2f, level_R, t1, 32.0f),
                     LRV_OK);
    /* fx 1, B 3.2: Z(d) = 51200 / d: d = 2 -> 25600, d = 1 -> 51200 (out of range) */
    assert_int_equal(prm.min_disp_q11_4, 2);
    memset(disp, 0, sizeof disp);
    disp[3 * 8 + 4] = 2;          /* on axis: (25600 + 1000, 0, -500) */
    disp[3 * 8 + 0] = 2;          /* kx = -4: cam X = -102400 -> body y = +102400 -> 32767 */
    disp[3 * 8 + 7] = 2;          /* kx = 3: cam X = 76800 -> body y -76800 -> -32768 */
    disp[3 * 8 + 5] = 1;          /* out of range */
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(n, 3);
    expect_point(0, 26600, 32767, -500);
    expect_point(1, 26600, 0, -500);
    expect_point(2, 26600, -32768, -500);
    prm.t_mm[0] = 7200;           /* 25600 + 7200 = 32800 -> 32767 */
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    expect_point(1, 32767, 0, -500);
}

/* ---- full map: model and float twin --------------------------------------- */

static void random_map(uint32_t seed)
{
    int i;
    xs_state = seed;
    for (i = 0; i < NPIX; i++) {
        uint32_t r = xs();
        /* mostly valid disparities over the whole LUT, some invalid codes */
        switch (r & 15u) {
        case 0: disp[i] = -16; break;
        case 1: disp[i] = 0; break;
        case 2: disp[i] = (int16_t)(2048 + (r >> 20)); break;
        case 3: disp[i] = (int16_t)(1 + (r >> 28)); break;          /* 1..16: mostly too far */
        default: disp[i] = (int16_t)(1 + (r >> 21) % 2047u); break;
        }
    }
}

static void test_points_full_map_vs_model_and_ref(void **state)
{
    int32_t n = 0, nf = 0, i, expect = 0;
    double worst = 0.0;
    int saturated = 0;
    (void)state;
    assert_int_equal(params_init(&prm, W, H, 390.0f, 390.0f, 255.5f, 191.5f, 0.12f, rig_R, rig_t,
                                          30.0f), LRV_OK);
    /* Z(d) = 748800 / d mm, 30 m -> d >= 25 (748800 / 25 = 29952) */
    assert_int_equal(prm.min_disp_q11_4, 25);
    random_map(0x7ab1e5u);
    for (i = 0; i < NPIX; i++)
        expect += model_takes(&prm, disp[i]);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(k_disp_to_points_s16_ref(&prm, disp, xyzf, idxf, NPIX, &nf), LRV_OK);
    assert_int_equal(n, expect);
    assert_int_equal(nf, n);
    assert_true(n > NPIX / 2);
    for (i = 0; i < n; i++) {
        int16_t m[3];
        int k, u = idx[i] % W, v = idx[i] / W;
        int d = disp[idx[i]];
        assert_int_equal(idx[i], idxf[i]);
        model_point(&prm, u, v, d, m);
        for (k = 0; k < 3; k++) {
            double e;
            if (xyz[3 * i + k] != m[k])
                fail_msg("point %d (u %d v %d d %d) axis %d: %d, model %d", i, u, v, d, k, xyz[3 * i + k], m[k]);
            if (fabs(xyzf[3 * i + k] * 1000.0) >= 32767.0) {
                saturated++;
                continue;
            }
            e = fabs((double)xyz[3 * i + k] - (double)xyzf[3 * i + k] * 1000.0);
            if (e > worst)
                worst = e;
        }
    }
    /* quantization of Z (0.5 mm), kx/ky (2^-17), R (2^-15 per entry) and the
     * output (0.5 mm) add to at most about 3.5 mm at 30 m; measured 1.8 mm */
    if (worst > 2.5)
        fail_msg("worst difference to the float twin %.3f mm", worst);
    print_message("full map: %d points, worst |int - float| %.3f mm, %d saturated coordinates\n", (int)n,
                  worst, saturated);
}

/* ---- flat ground ---------------------------------------------------------- */

/* The rig's camera without yaw: pitch 12 deg down, optical centre 1 m above
 * flat ground.  Each image row sees the ground at one camera depth
 * Z_v = h / (cos(p) ky + sin(p)) (no roll, no yaw). */
static double flat_setup(float R[9], float t[3])
{
    const double p = 12.0 * 3.14159265358979323846 / 180.0;
    const float Rl[9] = { 0.0f, (float)-sin(p), (float)cos(p), -1.0f, 0.0f, 0.0f, 0.0f, (float)-cos(p),
                          (float)-sin(p) };
    memcpy(R, Rl, sizeof Rl);
    t[0] = 0.35f; t[1] = 0.14f; t[2] = 1.0f;
    return p;
}

/* Camera depth (m) of the ground in row v, or 0 above the horizon. */
static double ground_depth(const float R[9], double ky)
{
    double dz = (double)R[7] * ky + (double)R[8];   /* body z of the ray (kx, ky, 1) */
    return dz < -1e-9 ? 1.0 / -dz : 0.0;
}

/* (a) The exact ground depth of each row in the table (one disparity code
 * per row): every point within a few mm of z = 0, and where the ray meets the
 * ground. */
static void test_points_flat_ground_exact_depth(void **state)
{
    float R[9], t[3];
    int32_t n, i;
    int u, v, rows = 0;
    double worst_z = 0.0, worst_xy = 0.0;
    (void)state;
    (void)flat_setup(R, t);
    assert_int_equal(params_init(&prm, W, H, 390.0f, 390.0f, 255.5f, 191.5f, 0.12f, R, t, 32.0f),
                     LRV_OK);
    for (v = 0; v < H; v++) {
        double ky = ((double)v - 191.5) / 390.0, z = ground_depth(R, ky);
        int code = 200 + v;
        if (z <= 0.0 || z * 1000.0 > 32000.0) {
            for (u = 0; u < W; u++) disp[v * W + u] = -16;
            continue;
        }
        prm.z_lut_mm[code] = (int32_t)floor(z * 1000.0 + 0.5);
        for (u = 0; u < W; u++) disp[v * W + u] = (int16_t)code;
        rows++;
    }
    assert_true(rows > 150);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(n, rows * W);
    for (i = 0; i < n; i++) {
        int uu = idx[i] % W, vv = idx[i] / W;
        double kx = ((double)uu - 255.5) / 390.0, ky = ((double)vv - 191.5) / 390.0;
        double zc = ground_depth(R, ky), gx, gy, e;
        gx = (R[0] * kx + R[1] * ky + R[2]) * zc + t[0];
        gy = (R[3] * kx + R[4] * ky + R[5]) * zc + t[1];
        if (fabs(gx * 1000.0) > 32767.0)
            continue;                                 /* saturated forward: checked elsewhere */
        e = fabs((double)xyz[3 * i + 2]);
        if (e > worst_z) worst_z = e;
        e = fabs((double)xyz[3 * i] - gx * 1000.0);
        if (e > worst_xy) worst_xy = e;
        e = fabs((double)xyz[3 * i + 1] - gy * 1000.0);
        if (e > worst_xy) worst_xy = e;
    }
    if (worst_z > 3.0 || worst_xy > 3.0)
        fail_msg("flat ground: |z| up to %.1f mm, x/y off by %.1f mm", worst_z, worst_xy);
    print_message("flat ground, exact depths to 32 m: |z| <= %.0f mm, x/y within %.2f mm\n", worst_z,
                  worst_xy);
}

/* (b) Disparities quantized to 1/16 px as the stereo kernel gives them: a
 * disparity error e (<= 0.5 in q4 units) moves a ground point along its ray
 * by the fraction e / d, i.e. its height by h e / d.  Each point must lie
 * within that analytic bound (+2 mm for the kernel's own rounding); near
 * points (d >= 16 px) within 4 mm. */
static void test_points_flat_ground_quantized(void **state)
{
    float R[9], t[3];
    int32_t n, i;
    int u, v, near = 0;
    double worst_near = 0.0, worst_ratio = 0.0;
    (void)state;
    (void)flat_setup(R, t);
    assert_int_equal(params_init(&prm, W, H, 390.0f, 390.0f, 255.5f, 191.5f, 0.12f, R, t, 32.0f),
                     LRV_OK);
    for (v = 0; v < H; v++) {
        double z = ground_depth(R, ((double)v - 191.5) / 390.0);
        int16_t d = z > 0.0 ? (int16_t)floor(16.0 * 390.0 * 0.12 / z + 0.5) : (int16_t)-16;
        for (u = 0; u < W; u++)
            disp[v * W + u] = d;
    }
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_true(n > 150 * W);
    for (i = 0; i < n; i++) {
        int d = disp[idx[i]];
        double z = fabs((double)xyz[3 * i + 2]);
        double bound = 1000.0 * 0.5 / (double)d + 2.0;
        if (xyz[3 * i] == 32767)
            continue;
        if (z > bound)
            fail_msg("point %d (d %d): |z| %.0f mm > %.1f", (int)i, d, z, bound);
        if (z / bound > worst_ratio) worst_ratio = z / bound;
        if (d >= 256) {
            near++;
            if (z > worst_near) worst_near = z;
        }
    }
    assert_true(near > 50 * W);
    if (worst_near > 4.0)
        fail_msg("near ground points up to %.0f mm off the plane", worst_near);
    print_message("flat ground, quantized disparities: near |z| <= %.0f mm, worst %.2f of the bound\n",
                  worst_near, worst_ratio);
}

/* ---- skipped disparities, bad input --------------------------------------- */

static void test_points_invalid_skipped(void **state)
{
    static const int16_t codes[] = { -16, 0, -1, INT16_MIN, 2048, 2049, INT16_MAX, 24, 25, 2047, 1 };
    static const int keep[] = { 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0 };
    int32_t n, j = 0;
    size_t i;
    (void)state;
    assert_int_equal(params_init(&prm, 11, 1, 390.0f, 390.0f, 5.0f, 0.0f, 0.12f, rig_R, rig_t, 30.0f),
                     LRV_OK);
    for (i = 0; i < sizeof codes / sizeof codes[0]; i++)
        disp[i] = codes[i];
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(n, 2);
    for (i = 0; i < sizeof codes / sizeof codes[0]; i++)
        if (keep[i])
            assert_int_equal(idx[j++], (int32_t)i);
    /* raising min_disp_q11_4 drops more */
    prm.min_disp_q11_4 = 26;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(n, 1);
    assert_int_equal(idx[0], 9);
    /* an all-invalid map gives no points and LRV_OK */
    for (i = 0; i < 11; i++) disp[i] = -16;
    n = 77;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(n, 0);
}

static void test_points_bad_input(void **state)
{
    static const float badR[9] = { 0, 0, 1.5f, -1, 0, 0, 0, -1, 0 };
    static const float t[3] = { 0, 0, 1 };
    int32_t n;
    int i;
    (void)state;
    assert_int_equal(params_init(NULL, 8, 6, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_ARG);
    assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, 0.1f, NULL, t, 32), LRV_ERR_ARG);
    assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, 0.1f, level_R, NULL, 32), LRV_ERR_ARG);
    assert_int_equal(params_init(&prm, 0, 6, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_SIZE);
    assert_int_equal(params_init(&prm, 8, 0, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_SIZE);
    assert_int_equal(params_init(&prm, 513, 6, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_SIZE);
    assert_int_equal(params_init(&prm, 8, 385, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_SIZE);
    assert_int_equal(params_init(&prm, 8, 6, 0, 100, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_RANGE);
    assert_int_equal(params_init(&prm, 8, 6, 100, NAN, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_RANGE);
    assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, -0.1f, level_R, t, 32), LRV_ERR_RANGE);
    assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, 0.1f, level_R, t, 33), LRV_ERR_RANGE);
    assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, 0.1f, level_R, t, 0), LRV_ERR_RANGE);
    assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, 0.1f, badR, t, 32), LRV_ERR_RANGE);
    {                                                    /* a failed init leaves p as it was */
        static k_disp_to_points_params_t before;
        assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_OK);
        before = prm;
        assert_int_equal(params_init(&prm, 9, 6, 100, 100, 4, 3, 0.1f, badR, t, 32), LRV_ERR_RANGE);
        assert_int_equal(params_init(&prm, 9, 0, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_ERR_SIZE);
        assert_memory_equal(&before, &prm, sizeof prm);
    }

    assert_int_equal(params_init(&prm, 8, 6, 100, 100, 4, 3, 0.1f, level_R, t, 32), LRV_OK);
    for (i = 0; i < 48; i++) disp[i] = 160;              /* 48 valid points */
    assert_int_equal(k_disp_to_points_s16(NULL, disp, xyz, idx, 48, &n), LRV_ERR_ARG);
    assert_int_equal(k_disp_to_points_s16(&prm, NULL, xyz, idx, 48, &n), LRV_ERR_ARG);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, NULL, idx, 48, &n), LRV_ERR_ARG);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, NULL, 48, &n), LRV_ERR_ARG);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 48, NULL), LRV_ERR_ARG);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, -1, &n), LRV_ERR_SIZE);
    assert_int_equal(k_disp_to_points_s16_ref(&prm, disp, xyzf, idxf, -1, &n), LRV_ERR_SIZE);
    /* max_points too small: LRV_ERR_SIZE and nothing written */
    n = -1;
    memset(idx, 0xff, 48 * sizeof idx[0]);
    memset(xyz, 0x55, 3 * 48 * sizeof xyz[0]);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 20, &n), LRV_ERR_SIZE);
    assert_int_equal(n, -1);
    assert_int_equal(idx[0], -1);
    assert_int_equal(xyz[0], 0x5555);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 0, &n), LRV_ERR_SIZE);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 47, &n), LRV_ERR_SIZE);
    assert_int_equal(n, -1);
    assert_int_equal(idx[0], -1);
    /* exactly enough room, below the map's 48 pixels and at it */
    for (i = 40; i < 48; i++) disp[i] = -16;             /* 40 valid points */
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 40, &n), LRV_OK);
    assert_int_equal(n, 40);
    assert_int_equal(idx[39], 39);
    assert_int_equal(idx[40], -1);                       /* nothing written past the points */
    for (i = 40; i < 48; i++) disp[i] = 160;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 48, &n), LRV_OK);
    assert_int_equal(n, 48);
    n = -1;
    assert_int_equal(k_disp_to_points_s16_ref(&prm, disp, xyzf, idxf, 47, &n), LRV_ERR_SIZE);
    assert_int_equal(n, -1);
    /* damaged parameters are refused, not trusted */
    prm.R_q1_14[4] = 16385;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 48, &n), LRV_ERR_RANGE);
    prm.R_q1_14[4] = 0;
    prm.max_range_mm = 32001;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 48, &n), LRV_ERR_RANGE);
    prm.max_range_mm = 32000;
    prm.min_disp_q11_4 = 0;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 48, &n), LRV_ERR_RANGE);
    prm.min_disp_q11_4 = 5;
    prm.t_mm[2] = K_DISP_TO_POINTS_MAX_T_MM + 1;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 48, &n), LRV_ERR_RANGE);
    prm.t_mm[2] = 1000;
    prm.dims.w = 0;
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, 48, &n), LRV_ERR_SIZE);
    prm.dims.w = 8;
    prm.dims.h = K_DISP_TO_POINTS_MAX_H + 1;
    assert_int_equal(k_disp_to_points_s16_ref(&prm, disp, xyzf, idxf, 48, &n), LRV_ERR_SIZE);
    /* ARG before SIZE before RANGE */
    prm.R_q1_14[4] = 16385;
    assert_int_equal(k_disp_to_points_s16(&prm, NULL, xyz, idx, -1, &n), LRV_ERR_ARG);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, -1, &n), LRV_ERR_SIZE);
}

/* ---- bit identity and heap ------------------------------------------------ */

#define GOLD_POINTS 0xc96a6aa3u

static void test_points_golden_hash(void **state)
{
    uint32_t h = 2166136261u;
    int32_t n = 0, i;
    (void)state;
    assert_int_equal(params_init(&prm, W, H, 390.0f, 390.0f, 255.5f, 191.5f, 0.12f, rig_R, rig_t,
                                          32.0f), LRV_OK);
    random_map(0x600dcafeu);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    for (i = 0; i < n; i++) {
        uint8_t b[10];
        int k;
        for (k = 0; k < 3; k++) {
            b[2 * k] = (uint8_t)(uint16_t)xyz[3 * i + k];
            b[2 * k + 1] = (uint8_t)((uint16_t)xyz[3 * i + k] >> 8);
        }
        b[6] = (uint8_t)idx[i]; b[7] = (uint8_t)(idx[i] >> 8); b[8] = (uint8_t)(idx[i] >> 16); b[9] = 0;
        h = fnv1a(h, b, 10);
    }
    /* and the tables init built from the float calibration */
    for (i = 0; i < K_DISP_TO_POINTS_MAX_DISP_Q11_4; i++) {
        uint32_t z = (uint32_t)prm.z_lut_mm[i];
        uint8_t b[4] = { (uint8_t)z, (uint8_t)(z >> 8), (uint8_t)(z >> 16), (uint8_t)(z >> 24) };
        h = fnv1a(h, b, 4);
    }
    print_message("points: %d, hash 0x%08x\n", (int)n, (unsigned)h);
    assert_int_equal(h, GOLD_POINTS);
}

static void test_points_no_heap(void **state)
{
    int32_t n;
    (void)state;
    assert_int_equal(params_init(&prm, W, H, 390.0f, 390.0f, 255.5f, 191.5f, 0.12f, rig_R, rig_t,
                                          32.0f), LRV_OK);
    random_map(1u);
    lrv_heap_guard_arm();
    assert_int_equal(params_init(&prm, W, H, 390.0f, 390.0f, 255.5f, 191.5f, 0.12f, rig_R, rig_t,
                                          32.0f), LRV_OK);
    assert_int_equal(k_disp_to_points_s16(&prm, disp, xyz, idx, NPIX, &n), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_points_golden),
        cmocka_unit_test(test_points_rounding_and_saturation),
        cmocka_unit_test(test_points_full_map_vs_model_and_ref),
        cmocka_unit_test(test_points_flat_ground_exact_depth),
        cmocka_unit_test(test_points_flat_ground_quantized),
        cmocka_unit_test(test_points_invalid_skipped),
        cmocka_unit_test(test_points_bad_input),
        cmocka_unit_test(test_points_golden_hash),
        cmocka_unit_test(test_points_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
