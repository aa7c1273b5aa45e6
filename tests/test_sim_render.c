/* test_sim_render.c - the OSMesa renderer against known answers: plane depth
 * at both rig resolutions, a box's footprint in the ground truth, stereo
 * consistency, shadows and their absence (no acne), alpha-tested cards in
 * every layer and at every distance (coverage-preserving mipmaps), determinism, bad input, the lighting
 * presets (sim_light.h: noon, dusk, overcast) on a box and its shadow, and the time of a 200k-triangle
 * frame. */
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

#include "lrv_heap_guard.h"
#include "sim/sim_light.h"
#include "sim/sim_render.h"
#include "sim/sim_render_internal.h"
#include "sim/sim_scene.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define W_HI 512
#define H_HI 384
#define NPIX (W_HI * H_HI)

/* Layers of one view, static: the largest view is 2.6 MB of them. */
static uint8_t g_rgb[NPIX * 3], g_rgb2[NPIX * 3], g_mat[NPIX], g_cls[NPIX], g_mat2[NPIX], g_cls2[NPIX];
static float g_depth[NPIX], g_depth2[NPIX];
static uint16_t g_id[NPIX], g_id2[NPIX];

static sim_renderer_t g_r;                 /* one context for the suite (group setup) */

/* ---- deterministic content ------------------------------------------------ */

static uint32_t rng_next(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13; x ^= x >> 17; x ^= x << 5;
    return *s = x;
}

static void tex_const(sim_scene_t *s, int m, uint8_t r, uint8_t g, uint8_t b)
{
    sim_texture_t *t = &s->textures[m];
    int i;
    t->width = t->height = 4;
    t->rgba = (uint8_t *)malloc(4 * 4 * 4);
    assert_non_null(t->rgba);
    for (i = 0; i < 16; i++) {
        t->rgba[i * 4 + 0] = r; t->rgba[i * 4 + 1] = g; t->rgba[i * 4 + 2] = b; t->rgba[i * 4 + 3] = 255;
    }
}

/* Strong texture: every texel an independent random colour. */
static void tex_noise(sim_scene_t *s, int m, int side, uint32_t seed)
{
    sim_texture_t *t = &s->textures[m];
    int i;
    t->width = t->height = (uint16_t)side;
    t->rgba = (uint8_t *)malloc((size_t)side * side * 4);
    assert_non_null(t->rgba);
    for (i = 0; i < side * side; i++) {
        uint32_t v = rng_next(&seed);
        t->rgba[i * 4 + 0] = (uint8_t)(40 + (v & 0xff) * 180 / 255);
        t->rgba[i * 4 + 1] = (uint8_t)(40 + ((v >> 8) & 0xff) * 180 / 255);
        t->rgba[i * 4 + 2] = (uint8_t)(40 + ((v >> 16) & 0xff) * 180 / 255);
        t->rgba[i * 4 + 3] = 255;
    }
}

/* Left half (u < 0.5) transparent red, right half opaque blue. */
static void tex_half_alpha(sim_scene_t *s, int m)
{
    sim_texture_t *t = &s->textures[m];
    int x, y;
    t->width = t->height = 64;
    t->rgba = (uint8_t *)malloc(64 * 64 * 4);
    assert_non_null(t->rgba);
    for (y = 0; y < 64; y++)
        for (x = 0; x < 64; x++) {
            uint8_t *p = &t->rgba[(y * 64 + x) * 4];
            int left = x < 32;
            p[0] = left ? 230 : 30; p[1] = 30; p[2] = left ? 30 : 220; p[3] = left ? 0 : 255;
        }
}

/* ---- scene builder ---------------------------------------------------------- */

typedef struct {
    sim_scene_t s;
    uint32_t cap_v, cap_i, cap_b;
    uint32_t batch_first;
} scene_b_t;

static void sb_init(scene_b_t *b, uint32_t cap_v, uint32_t cap_i, uint32_t cap_b)
{
    memset(b, 0, sizeof *b);
    b->s.vertices = (sim_vertex_t *)calloc(cap_v, sizeof(sim_vertex_t));
    b->s.indices = (uint32_t *)calloc(cap_i, sizeof(uint32_t));
    b->s.batches = (sim_batch_t *)calloc(cap_b, sizeof(sim_batch_t));
    assert_non_null(b->s.vertices);
    assert_non_null(b->s.indices);
    assert_non_null(b->s.batches);
    b->cap_v = cap_v; b->cap_i = cap_i; b->cap_b = cap_b;
}

static uint32_t sb_vertex(scene_b_t *b, const double p[3], const double n[3], double u, double v)
{
    sim_vertex_t *x;
    assert_true(b->s.n_vertices < b->cap_v);
    x = &b->s.vertices[b->s.n_vertices];
    x->pos[0] = (float)p[0]; x->pos[1] = (float)p[1]; x->pos[2] = (float)p[2];
    x->nrm[0] = (float)n[0]; x->nrm[1] = (float)n[1]; x->nrm[2] = (float)n[2];
    x->uv[0] = (float)u; x->uv[1] = (float)v;
    return b->s.n_vertices++;
}

static void sb_tri(scene_b_t *b, uint32_t i0, uint32_t i1, uint32_t i2)
{
    assert_true(b->s.n_indices + 3 <= b->cap_i);
    b->s.indices[b->s.n_indices++] = i0;
    b->s.indices[b->s.n_indices++] = i1;
    b->s.indices[b->s.n_indices++] = i2;
}

/* Closes the batch of every triangle added since the previous one. */
static void sb_batch(scene_b_t *b, uint16_t id, uint8_t mat, uint8_t cls, uint8_t shadow, uint8_t alpha)
{
    sim_batch_t *x;
    assert_true(b->s.n_batches < b->cap_b);
    x = &b->s.batches[b->s.n_batches++];
    x->first = b->batch_first;
    x->count = b->s.n_indices - b->batch_first;
    x->object_id = id; x->material = mat; x->cls = cls; x->casts_shadow = shadow; x->alpha_test = alpha;
    b->batch_first = b->s.n_indices;
}

/* Quad p0 p1 p2 p3 (in order around it), texture (0,0) (1,0) (1,1) (0,1) scaled. */
static void sb_quad(scene_b_t *b, const double p[4][3], const double n[3], double us, double vs)
{
    uint32_t a = sb_vertex(b, p[0], n, 0.0, 0.0), c1 = sb_vertex(b, p[1], n, us, 0.0);
    uint32_t c2 = sb_vertex(b, p[2], n, us, vs), c3 = sb_vertex(b, p[3], n, 0.0, vs);
    sb_tri(b, a, c1, c2);
    sb_tri(b, a, c2, c3);
}

/* Ground z = 0 over [-half, half]^2 in cells x cells quads, uv = position / tile_m. */
static void sb_grid(scene_b_t *b, double half, int cells, double tile_m)
{
    static const double up[3] = { 0.0, 0.0, 1.0 };
    uint32_t base = b->s.n_vertices;
    int i, j;
    for (j = 0; j <= cells; j++)
        for (i = 0; i <= cells; i++) {
            double p[3];
            p[0] = -half + 2.0 * half * i / cells;
            p[1] = -half + 2.0 * half * j / cells;
            p[2] = 0.0;
            sb_vertex(b, p, up, p[0] / tile_m, p[1] / tile_m);
        }
    for (j = 0; j < cells; j++)
        for (i = 0; i < cells; i++) {
            uint32_t k = base + (uint32_t)(j * (cells + 1) + i);
            sb_tri(b, k, k + 1, k + (uint32_t)cells + 2);
            sb_tri(b, k, k + (uint32_t)cells + 2, k + (uint32_t)cells + 1);
        }
}

/* Axis-aligned box [x0,x1] x [y0,y1] x [z0,z1], outward normals. */
static void sb_box(scene_b_t *b, double x0, double y0, double z0, double x1, double y1, double z1)
{
    const double f[6][4][3] = {
        { { x0, y0, z0 }, { x1, y0, z0 }, { x1, y0, z1 }, { x0, y0, z1 } },   /* -y */
        { { x1, y1, z0 }, { x0, y1, z0 }, { x0, y1, z1 }, { x1, y1, z1 } },   /* +y */
        { { x0, y1, z0 }, { x0, y0, z0 }, { x0, y0, z1 }, { x0, y1, z1 } },   /* -x */
        { { x1, y0, z0 }, { x1, y1, z0 }, { x1, y1, z1 }, { x1, y0, z1 } },   /* +x */
        { { x0, y0, z1 }, { x1, y0, z1 }, { x1, y1, z1 }, { x0, y1, z1 } },   /* +z */
        { { x0, y1, z0 }, { x1, y1, z0 }, { x1, y0, z0 }, { x0, y0, z0 } },   /* -z */
    };
    const double n[6][3] = { { 0, -1, 0 }, { 0, 1, 0 }, { -1, 0, 0 }, { 1, 0, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
    int k;
    for (k = 0; k < 6; k++)
        sb_quad(b, f[k], n[k], 1.0, 1.0);
}

static void set_light(sim_scene_t *s, double sx, double sy, double sz, float haze_m)
{
    double n = sqrt(sx * sx + sy * sy + sz * sz);
    sim_lighting_t *l = &s->light;
    l->sun_dir[0] = (float)(sx / n); l->sun_dir[1] = (float)(sy / n); l->sun_dir[2] = (float)(sz / n);
    l->sun_rgb[0] = 1.6f; l->sun_rgb[1] = 1.5f; l->sun_rgb[2] = 1.4f;
    l->ambient_rgb[0] = 0.30f; l->ambient_rgb[1] = 0.32f; l->ambient_rgb[2] = 0.36f;
    l->sky_zenith_rgb[0] = 0.30f; l->sky_zenith_rgb[1] = 0.45f; l->sky_zenith_rgb[2] = 0.80f;
    l->sky_horizon_rgb[0] = 0.75f; l->sky_horizon_rgb[1] = 0.82f; l->sky_horizon_rgb[2] = 0.90f;
    l->haze_m = haze_m;
}

/* ---- cameras ------------------------------------------------------------------ */

static lrv_cam_calib_t calib(int w, int h, float f, float cx, float cy)
{
    lrv_cam_calib_t c;
    memset(&c, 0, sizeof c);
    c.width = (uint16_t)w; c.height = (uint16_t)h;
    c.fx = c.fy = f; c.cx = cx; c.cy = cy;
    c.baseline_m = 0.12f;
    return c;
}

/* Camera at pos, heading yaw (counter-clockwise from east), pitched down by
 * pitch, rolled by roll about its optical axis. */
static sim_view_t view_at(lrv_cam_calib_t c, double x, double y, double z, double yaw, double pitch, double roll)
{
    sim_view_t v;
    double f[3] = { cos(yaw), sin(yaw), 0.0 }, r[3] = { sin(yaw), -cos(yaw), 0.0 }, d[3] = { 0.0, 0.0, -1.0 };
    double f2[3], d2[3], r3[3], d3[3];
    int k;
    memset(&v, 0, sizeof v);
    for (k = 0; k < 3; k++) {
        f2[k] = cos(pitch) * f[k] + sin(pitch) * d[k];
        d2[k] = -sin(pitch) * f[k] + cos(pitch) * d[k];
    }
    for (k = 0; k < 3; k++) {
        r3[k] = cos(roll) * r[k] + sin(roll) * d2[k];
        d3[k] = -sin(roll) * r[k] + cos(roll) * d2[k];
    }
    for (k = 0; k < 3; k++) {                       /* columns: right, down, forward */
        v.R_world_cam[k * 3 + 0] = r3[k];
        v.R_world_cam[k * 3 + 1] = d3[k];
        v.R_world_cam[k * 3 + 2] = f2[k];
    }
    v.t_world_cam[0] = x; v.t_world_cam[1] = y; v.t_world_cam[2] = z;
    v.cal = c;
    v.exposure = 1.0f;
    v.near_m = 0.05f;
    v.far_m = 5000.0f;
    return v;
}

/* World direction of the ray through pixel (u, v) with camera-frame z = 1. */
static void pixel_ray(const sim_view_t *v, double u, double w, double d[3])
{
    double x = (u - v->cal.cx) / v->cal.fx, y = (w - v->cal.cy) / v->cal.fy;
    int k;
    for (k = 0; k < 3; k++)
        d[k] = v->R_world_cam[k * 3 + 0] * x + v->R_world_cam[k * 3 + 1] * y + v->R_world_cam[k * 3 + 2];
}

/* Camera-frame Z where pixel (u, v)'s ray meets the plane n.p = off (<= 0: misses). */
static double plane_z(const sim_view_t *v, int u, int w, const double n[3], double off)
{
    double d[3], den, num;
    pixel_ray(v, u, w, d);
    den = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    num = off - (n[0] * v->t_world_cam[0] + n[1] * v->t_world_cam[1] + n[2] * v->t_world_cam[2]);
    if (fabs(den) < 1e-12)
        return -1.0;
    return num / den;
}

/* Pixel of a world point by the pinhole formula, rounded; 0 if off-image or behind. */
static int project(const sim_view_t *v, double px, double py, double pz, int *iu, int *iv, double *zc)
{
    double q[3] = { px - v->t_world_cam[0], py - v->t_world_cam[1], pz - v->t_world_cam[2] }, c[3];
    int k;
    for (k = 0; k < 3; k++)
        c[k] = v->R_world_cam[0 * 3 + k] * q[0] + v->R_world_cam[1 * 3 + k] * q[1] + v->R_world_cam[2 * 3 + k] * q[2];
    if (c[2] <= 0.0)
        return 0;
    *iu = (int)lround(v->cal.fx * c[0] / c[2] + v->cal.cx);
    *iv = (int)lround(v->cal.fy * c[1] / c[2] + v->cal.cy);
    if (zc) *zc = c[2];
    return *iu >= 0 && *iv >= 0 && *iu < v->cal.width && *iv < v->cal.height;
}

static sim_frame_t frame_all(void)
{
    sim_frame_t f;
    f.rgb = g_rgb; f.depth_m = g_depth; f.object_id = g_id; f.material = g_mat; f.cls = g_cls;
    return f;
}

/* Expected 8-bit output of a surface of sRGB albedo a8 under linear irradiance e. */
static int expect_u8(int a8, double e, double exposure)
{
    double c = sr_srgb_to_linear(a8 / 255.0) * e * exposure;
    c = c < 0.0 ? 0.0 : c > 1.0 ? 1.0 : c;
    c = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return (int)lround(c * 255.0);
}

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

/* ---- setup ------------------------------------------------------------------------ */

static int group_setup(void **state)
{
    (void)state;
    return sim_render_init(&g_r, W_HI, H_HI) == LRV_OK ? 0 : -1;
}

static int group_teardown(void **state)
{
    (void)state;
    sim_render_shutdown(&g_r);
    return 0;
}

static void upload_and_free(scene_b_t *b)
{
    lrv_status_t st = sim_render_upload(&g_r, &b->s);
    sim_scene_free(&b->s);
    assert_int_equal(st, LRV_OK);
}

/* ---- 0. the projection matrix ------------------------------------------------------ */

/* The clip-space matrix puts a camera-frame point at the window position of
 * its pixel centre: window x = u + 0.5, y = v + 0.5 (row v from the top). */
static void test_sim_render_projection_matrix(void **state)
{
    static const struct { int w, h; float f, cx, cy; } cams[3] = {
        { 512, 384, 390.0f, 255.5f, 191.5f }, { 160, 120, 122.0f, 79.5f, 59.5f }, { 512, 384, 390.0f, 250.3f, 197.9f },
    };
    static const double pts[4][3] = { { 0.0, 0.0, 1.0 }, { -1.3, 0.7, 4.0 }, { 20.0, -3.0, 60.0 }, { 0.01, 0.02, 900.0 } };
    double worst = 0.0;
    int c, i, k;
    (void)state;
    for (c = 0; c < 3; c++) {
        lrv_cam_calib_t cal = calib(cams[c].w, cams[c].h, cams[c].f, cams[c].cx, cams[c].cy);
        float m[16];
        sr_proj_matrix(&cal, 0.05, 5000.0, m);
        for (i = 0; i < 4; i++) {
            double clip[4], u = cal.fx * pts[i][0] / pts[i][2] + cal.cx, v = cal.fy * pts[i][1] / pts[i][2] + cal.cy;
            double xw, yw, zn;
            for (k = 0; k < 4; k++)
                clip[k] = m[0 * 4 + k] * pts[i][0] + m[1 * 4 + k] * pts[i][1] + m[2 * 4 + k] * pts[i][2] + m[3 * 4 + k];
            xw = (clip[0] / clip[3] + 1.0) * 0.5 * cal.width;
            yw = (clip[1] / clip[3] + 1.0) * 0.5 * cal.height;
            zn = clip[2] / clip[3];
            assert_true(fabs(clip[3] - pts[i][2]) < 1e-9 * pts[i][2]);
            if (fabs(xw - (u + 0.5)) > worst) worst = fabs(xw - (u + 0.5));
            if (fabs(yw - (v + 0.5)) > worst) worst = fabs(yw - (v + 0.5));
            assert_true(zn > -1.0 && zn < 1.0);
        }
    }
    print_message("projection: worst window position error %.2e px\n", worst);
    assert_true(worst < 1e-3);
}

/* ---- 1. plane depth ------------------------------------------------------------ */

/* A 6 km textured plane; checks every pixel of one view. */
static void check_plane(const sim_view_t *v, double *max_err, int *n_ground, int *n_sky)
{
    static const double up[3] = { 0.0, 0.0, 1.0 };
    sim_frame_t f = frame_all();
    int u, w;
    assert_int_equal(sim_render_view(&g_r, v, &f), LRV_OK);
    *max_err = 0.0;
    *n_ground = *n_sky = 0;
    for (w = 0; w < v->cal.height; w++)
        for (u = 0; u < v->cal.width; u++) {
            int i = w * v->cal.width + u;
            double d[3], z;
            pixel_ray(v, u, w, d);
            z = plane_z(v, u, w, up, 0.0);
            if (d[2] > 1e-4 * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])) {
                assert_int_equal(g_cls[i], SIM_CLASS_SKY);
                assert_int_equal(g_id[i], 0);
                assert_int_equal(g_mat[i], SIM_MAT_NONE);
                assert_true(g_depth[i] == 0.0f);
                (*n_sky)++;
            } else if (z > 0.0 && z < 1000.0) {
                double e = fabs(g_depth[i] - z) / z;
                if (e > *max_err) *max_err = e;
                assert_int_equal(g_cls[i], SIM_CLASS_TRAVERSABLE);
                assert_int_equal(g_mat[i], SIM_MAT_GRASS);
                (*n_ground)++;
            }
        }
}

static void test_sim_render_plane_depth(void **state)
{
    static const struct { int w, h; float f, cx, cy; } cams[4] = {
        { 512, 384, 390.0f, 255.5f, 191.5f }, { 160, 120, 122.0f, 79.5f, 59.5f },
        { 512, 384, 390.0f, 251.25f, 196.75f }, { 160, 120, 122.0f, 81.75f, 57.25f },
    };
    scene_b_t b;
    int k;
    (void)state;
    sb_init(&b, 70 * 70, 6 * 69 * 69, 1);
    sb_grid(&b, 3000.0, 60, 2.0);
    sb_batch(&b, 0, SIM_MAT_GRASS, SIM_CLASS_TRAVERSABLE, 1, 0);
    tex_noise(&b.s, SIM_MAT_GRASS, 64, 11u);
    set_light(&b.s, -0.3, 0.5, 0.8, 300.0f);
    upload_and_free(&b);

    for (k = 0; k < 4; k++) {
        sim_view_t v = view_at(calib(cams[k].w, cams[k].h, cams[k].f, cams[k].cx, cams[k].cy),
                               3.0, -2.0, 1.0, 60.0 * DEG, 12.0 * DEG, 3.0 * DEG);
        double err;
        int ng, ns;
        check_plane(&v, &err, &ng, &ns);
        print_message("plane %dx%d f %.0f c (%.2f, %.2f): %d ground px, max |dZ|/Z %.5f%%, %d sky px\n",
                      cams[k].w, cams[k].h, (double)cams[k].f, (double)cams[k].cx, (double)cams[k].cy, ng,
                      err * 100.0, ns);
        assert_true(ng > cams[k].w * cams[k].h / 2);
        assert_true(ns > cams[k].w * cams[k].h / 8);
        assert_true(err < 0.01);
    }
}

/* ---- 2. a box in the ground truth ---------------------------------------------------- */

static void test_sim_render_box_footprint(void **state)
{
    static const double front_n[3] = { 0.0, -1.0, 0.0 }, top_n[3] = { 0.0, 0.0, 1.0 };
    static const double ground[6][2] = { { 0.3, 4.0 }, { -3.0, 6.0 }, { 3.5, 6.0 }, { -2.0, 12.0 }, { 1.0, 2.5 }, { 0.3, 20.0 } };
    const double x0 = -0.2, x1 = 0.8, y0 = 5.6, y1 = 6.4, z1 = 0.5;
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 90.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all();
    scene_b_t b;
    double max_err = 0.0;
    int i, j, n = 0, u, w;
    (void)state;
    sb_init(&b, 64 * 64 + 24, 6 * 63 * 63 + 36, 2);
    sb_grid(&b, 500.0, 40, 1.0);
    sb_batch(&b, 0, SIM_MAT_GRASS, SIM_CLASS_TRAVERSABLE, 1, 0);
    sb_box(&b, x0, y0, 0.0, x1, y1, z1);
    sb_batch(&b, 7, SIM_MAT_ROCK, SIM_CLASS_LETHAL, 1, 0);
    tex_noise(&b.s, SIM_MAT_GRASS, 64, 3u);
    tex_noise(&b.s, SIM_MAT_ROCK, 32, 5u);
    set_light(&b.s, -0.5, 0.6, 0.7, 300.0f);
    upload_and_free(&b);
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);

    /* Inner 80% of the front face (y = y0); the middle of the top (z = z1),
     * which the camera 0.5 m above it sees only about 4 px tall. */
    for (j = 0; j <= 8; j++)
        for (i = 0; i <= 8; i++) {
            double s = 0.1 + 0.1 * i, t = 0.1 + 0.1 * j, zc;
            double pf[3] = { x0 + s * (x1 - x0), y0, t * z1 }, pt[3] = { x0 + s * (x1 - x0), y0 + t * (y1 - y0), z1 };
            const double *pts[2] = { pf, pt };
            const double *nrm[2] = { front_n, top_n };
            const double off[2] = { -y0, z1 };
            int k;
            for (k = 0; k < 2; k++) {
                double za;
                int px;
                if (k == 1 && (t < 0.25 || t > 0.75))
                    continue;
                assert_true(project(&v, pts[k][0], pts[k][1], pts[k][2], &u, &w, &zc));
                px = w * W_HI + u;
                assert_int_equal(g_cls[px], SIM_CLASS_LETHAL);
                assert_int_equal(g_id[px], 7);
                assert_int_equal(g_mat[px], SIM_MAT_ROCK);
                za = plane_z(&v, u, w, nrm[k], off[k]);
                if (fabs(g_depth[px] - za) / za > max_err) max_err = fabs(g_depth[px] - za) / za;
                n++;
            }
        }
    for (i = 0; i < 6; i++) {                       /* ground well away from the box, or seen over it */
        double zc;
        int px;
        assert_true(project(&v, ground[i][0], ground[i][1], 0.0, &u, &w, &zc));
        px = w * W_HI + u;
        assert_int_equal(g_cls[px], SIM_CLASS_TRAVERSABLE);
        assert_int_equal(g_id[px], 0);
        assert_int_equal(g_mat[px], SIM_MAT_GRASS);
    }
    print_message("box: %d face points LETHAL id 7, depth max |dZ|/Z %.5f%%\n", n, max_err * 100.0);
    assert_true(max_err < 0.01);
}

/* ---- 3. stereo consistency ---------------------------------------------------------- */

/* Bilinear sample of channel c of an RGB image at (x, y). */
static double sample_rgb(const uint8_t *img, int w, double x, double y, int c)
{
    int x0 = (int)floor(x), y0 = (int)floor(y);
    double fx = x - x0, fy = y - y0;
    double a = img[(y0 * w + x0) * 3 + c], b = img[(y0 * w + x0 + 1) * 3 + c];
    double d = img[((y0 + 1) * w + x0) * 3 + c], e = img[((y0 + 1) * w + x0 + 1) * 3 + c];
    return (a * (1 - fx) + b * fx) * (1 - fy) + (d * (1 - fx) + e * fx) * fy;
}

/* Mean absolute colour difference of left ground pixels (Z 2..20 m) against
 * the right image at u - (fx B / Z + extra). */
static double stereo_mad(const sim_view_t *l, double extra, int *count)
{
    double sum = 0.0;
    int u, w, n = 0, c;
    for (w = 0; w < H_HI - 1; w++)
        for (u = 0; u < W_HI; u++) {
            float z = g_depth[w * W_HI + u];
            double d, x;
            if (z < 2.0f || z > 20.0f)
                continue;
            d = l->cal.fx * 0.12 / z + extra;
            x = u - d;
            if (x < 0.0 || x >= W_HI - 1)
                continue;
            for (c = 0; c < 3; c++)
                sum += fabs(g_rgb[(w * W_HI + u) * 3 + c] - sample_rgb(g_rgb2, W_HI, x, w, c));
            n++;
        }
    *count = n;
    return sum / (3.0 * n);
}

static void test_sim_render_stereo_consistency(void **state)
{
    sim_view_t l = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 1.0, 2.0, 1.0, 30.0 * DEG, 12.0 * DEG, 0.0);
    sim_view_t r = l;
    sim_frame_t fl = frame_all(), fr;
    scene_b_t b;
    double good, bad2, bad05;
    int k, n;
    (void)state;
    for (k = 0; k < 3; k++)                        /* right = left + B along camera x */
        r.t_world_cam[k] += 0.12 * l.R_world_cam[k * 3 + 0];
    sb_init(&b, 64 * 64, 6 * 63 * 63, 1);
    sb_grid(&b, 400.0, 40, 10.24);                 /* 256 texels per 10.24 m: 4 cm texels */
    sb_batch(&b, 0, SIM_MAT_GRAVEL, SIM_CLASS_TRAVERSABLE, 1, 0);
    tex_noise(&b.s, SIM_MAT_GRAVEL, 256, 77u);
    set_light(&b.s, 0.4, -0.3, 0.8, 300.0f);
    upload_and_free(&b);
    assert_int_equal(sim_render_view(&g_r, &l, &fl), LRV_OK);
    memset(&fr, 0, sizeof fr);
    fr.rgb = g_rgb2;
    assert_int_equal(sim_render_view(&g_r, &r, &fr), LRV_OK);
    good = stereo_mad(&l, 0.0, &n);
    bad05 = stereo_mad(&l, 0.5, &k);
    bad2 = stereo_mad(&l, 2.0, &k);
    print_message("stereo: %d ground px (Z 2..20 m), mean |dRGB| at d = fB/Z: %.2f, at d + 0.5: %.2f, at d + 2: %.2f\n",
                  n, good, bad05, bad2);
    assert_true(n > 20000);
    assert_true(good < 4.0);
    assert_true(bad2 > 4.0 * good);
    assert_true(bad05 > good);
}

/* ---- 4. shadows -------------------------------------------------------------------- */

static void test_sim_render_shadow_and_no_acne(void **state)
{
    const int a8 = 150;
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 90.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all();
    const double sun[3] = { -0.5, 0.6, 0.7 };
    scene_b_t b;
    double sn = sqrt(sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]), ndl = sun[2] / sn;
    int lit[3], dark[3], c, u, w, n_ok = 0, n_ground = 0, worst = 0, px;
    (void)state;

    /* Open ground under a low sun (elevation 15 deg), casting onto itself: every pixel lit. */
    sb_init(&b, 64 * 64, 6 * 63 * 63, 1);
    sb_grid(&b, 500.0, 40, 1.0);
    sb_batch(&b, 0, SIM_MAT_DIRT, SIM_CLASS_TRAVERSABLE, 1, 0);
    tex_const(&b.s, SIM_MAT_DIRT, a8, a8, a8);
    set_light(&b.s, cos(15 * DEG) * cos(200 * DEG), cos(15 * DEG) * sin(200 * DEG), sin(15 * DEG), 0.0f);
    for (c = 0; c < 3; c++)
        lit[c] = expect_u8(a8, b.s.light.ambient_rgb[c] + b.s.light.sun_rgb[c] * b.s.light.sun_dir[2], 1.0);
    upload_and_free(&b);
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    for (px = 0; px < NPIX; px++) {
        int bad = 0;
        if (g_cls[px] != SIM_CLASS_TRAVERSABLE)
            continue;
        n_ground++;
        for (c = 0; c < 3; c++) {
            int e = abs(g_rgb[px * 3 + c] - lit[c]);
            if (e > worst) worst = e;
            bad |= e > 1;
        }
        n_ok += !bad;
    }
    print_message("no acne (sun 15 deg): %d of %d ground px within 1 of the lit value (%d %d %d), worst %d\n",
                  n_ok, n_ground, lit[0], lit[1], lit[2], worst);
    assert_int_equal(n_ok, n_ground);

    /* A 1 m cube at (0, 6): the shadow of its top centre is in full shadow, ground beside it lit. */
    sb_init(&b, 64 * 64 + 24, 6 * 63 * 63 + 36, 2);
    sb_grid(&b, 500.0, 40, 1.0);
    sb_batch(&b, 0, SIM_MAT_DIRT, SIM_CLASS_TRAVERSABLE, 1, 0);
    sb_box(&b, -0.5, 5.5, 0.0, 0.5, 6.5, 1.0);
    sb_batch(&b, 3, SIM_MAT_ROCK, SIM_CLASS_LETHAL, 1, 0);
    tex_const(&b.s, SIM_MAT_DIRT, a8, a8, a8);
    set_light(&b.s, sun[0], sun[1], sun[2], 0.0f);
    for (c = 0; c < 3; c++) {
        lit[c] = expect_u8(a8, b.s.light.ambient_rgb[c] + b.s.light.sun_rgb[c] * ndl, 1.0);
        dark[c] = expect_u8(a8, b.s.light.ambient_rgb[c], 1.0);
    }
    upload_and_free(&b);
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    assert_true(project(&v, 0.0 - sun[0] / sun[2], 6.0 - sun[1] / sun[2], 0.0, &u, &w, NULL));
    px = w * W_HI + u;
    print_message("shadow: at the top's shadow %d %d %d (expect %d %d %d)", g_rgb[px * 3], g_rgb[px * 3 + 1],
                  g_rgb[px * 3 + 2], dark[0], dark[1], dark[2]);
    assert_int_equal(g_id[px], 0);
    for (c = 0; c < 3; c++)
        assert_true(abs(g_rgb[px * 3 + c] - dark[c]) <= 1);
    assert_true(project(&v, -1.5, 5.0, 0.0, &u, &w, NULL));
    px = w * W_HI + u;
    print_message(", beside it %d %d %d (expect %d %d %d)\n", g_rgb[px * 3], g_rgb[px * 3 + 1], g_rgb[px * 3 + 2],
                  lit[0], lit[1], lit[2]);
    for (c = 0; c < 3; c++)
        assert_true(abs(g_rgb[px * 3 + c] - lit[c]) <= 1);
}

/* ---- 5. alpha-tested card ------------------------------------------------------------ */

static void test_sim_render_alpha_card(void **state)
{
    static const double card[4][3] = { { -1.0, 5.0, 0.1 }, { 1.0, 5.0, 0.1 }, { 1.0, 5.0, 0.9 }, { -1.0, 5.0, 0.9 } };
    static const double card_n[3] = { 0.0, -1.0, 0.0 }, up[3] = { 0.0, 0.0, 1.0 };
    const double sun[3] = { 0.4, 1.0, 1.0 };
    const int g8[3] = { 120, 140, 90 };
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 90.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all();
    scene_b_t b;
    double sn = sqrt(sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]), max_err = 0.0;
    int lit[3], dark[3], c, i, j, u, w, px, n_hole = 0, n_card = 0;
    (void)state;
    sb_init(&b, 64 * 64 + 4, 6 * 63 * 63 + 6, 2);
    sb_grid(&b, 500.0, 40, 1.0);
    sb_batch(&b, 0, SIM_MAT_GRASS, SIM_CLASS_TRAVERSABLE, 1, 0);
    sb_quad(&b, card, card_n, 1.0, 1.0);
    sb_batch(&b, 9, SIM_MAT_FOLIAGE, SIM_CLASS_LETHAL, 1, 1);
    tex_const(&b.s, SIM_MAT_GRASS, (uint8_t)g8[0], (uint8_t)g8[1], (uint8_t)g8[2]);
    tex_half_alpha(&b.s, SIM_MAT_FOLIAGE);
    set_light(&b.s, sun[0], sun[1], sun[2], 0.0f);
    for (c = 0; c < 3; c++) {
        lit[c] = expect_u8(g8[c], b.s.light.ambient_rgb[c] + b.s.light.sun_rgb[c] * sun[2] / sn, 1.0);
        dark[c] = expect_u8(g8[c], b.s.light.ambient_rgb[c], 1.0);
    }
    upload_and_free(&b);
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);

    for (j = 0; j <= 6; j++)
        for (i = 0; i <= 6; i++) {
            double x = 0.1 + 0.8 * i / 6.0, z = 0.2 + 0.6 * j / 6.0, zg;
            /* transparent half: the ground behind it, in every layer */
            assert_true(project(&v, -x, 5.0, z, &u, &w, NULL));
            px = w * W_HI + u;
            assert_int_equal(g_cls[px], SIM_CLASS_TRAVERSABLE);
            assert_int_equal(g_id[px], 0);
            assert_int_equal(g_mat[px], SIM_MAT_GRASS);
            zg = plane_z(&v, u, w, up, 0.0);
            if (fabs(g_depth[px] - zg) / zg > max_err) max_err = fabs(g_depth[px] - zg) / zg;
            assert_true(g_rgb[px * 3 + 1] >= g_rgb[px * 3 + 0]);   /* greenish ground, not red card */
            n_hole++;
            /* opaque half: the card */
            assert_true(project(&v, x, 5.0, z, &u, &w, NULL));
            px = w * W_HI + u;
            assert_int_equal(g_cls[px], SIM_CLASS_LETHAL);
            assert_int_equal(g_id[px], 9);
            assert_int_equal(g_mat[px], SIM_MAT_FOLIAGE);
            assert_true(g_rgb[px * 3 + 2] > g_rgb[px * 3 + 0]);    /* blue */
            n_card++;
        }
    /* Shadow pass: the opaque half shadows the ground, the hole does not
     * (shadows of the halves' centres, (+-0.5, 5, 0.5)). */
    assert_true(project(&v, 0.5 - 0.5 * sun[0] / sun[2], 5.0 - 0.5 * sun[1] / sun[2], 0.0, &u, &w, NULL));
    px = w * W_HI + u;
    for (c = 0; c < 3; c++)
        assert_true(abs(g_rgb[px * 3 + c] - dark[c]) <= 1);
    assert_true(project(&v, -0.5 - 0.5 * sun[0] / sun[2], 5.0 - 0.5 * sun[1] / sun[2], 0.0, &u, &w, NULL));
    px = w * W_HI + u;
    for (c = 0; c < 3; c++)
        assert_true(abs(g_rgb[px * 3 + c] - lit[c]) <= 1);
    print_message("alpha card: %d hole px show ground (depth max |dZ|/Z %.5f%%), %d card px, "
                  "shadow only under the opaque half\n", n_hole, max_err * 100.0, n_card);
    assert_true(max_err < 0.01);
}

/* ---- 5b. alpha-tested cards keep their coverage with distance ------------------------ */

/* Random thin blades: columns of 1-2 texels opaque over random runs of rows,
 * about a quarter of the texels opaque. */
static void tex_blades(sim_scene_t *s, int m, uint32_t seed)
{
    sim_texture_t *t = &s->textures[m];
    int x, y, k;
    t->width = t->height = 64;
    t->rgba = (uint8_t *)calloc(64 * 64 * 4, 1);
    assert_non_null(t->rgba);
    for (k = 0; k < 64 * 64; k++) {
        t->rgba[k * 4 + 0] = 200; t->rgba[k * 4 + 1] = 60; t->rgba[k * 4 + 2] = 40;
    }
    for (x = 0; x < 64; x += 4) {
        int w = 1 + (int)(rng_next(&seed) % 2u), x0 = x + (int)(rng_next(&seed) % 2u);
        int y0 = (int)(rng_next(&seed) % 16u), y1 = 40 + (int)(rng_next(&seed) % 24u), i;
        for (y = y0; y < y1; y++)
            for (i = 0; i < w; i++) t->rgba[(y * 64 + (x0 + i) % 64) * 4 + 3] = 255;
    }
}

/* Share of the pixels of a card d metres ahead that the alpha test keeps:
 * the card spans whole repeats of the texture, about 60% of the view, and
 * only pixels whose centre ray meets it at least a pixel inside its edge
 * count. */
static double card_coverage(double d, double *lod)
{
    const double tex_m = 0.64;
    const int ku = (int)floor(1.2 * d * (256.0 / 390.0) / tex_m) < 1 ? 1 : (int)floor(1.2 * d * (256.0 / 390.0) / tex_m);
    const int kv = (int)floor(1.2 * d * (192.0 / 390.0) / tex_m) < 1 ? 1 : (int)floor(1.2 * d * (192.0 / 390.0) / tex_m);
    const double half_w = 0.5 * ku * tex_m, z0 = 1.0 - 0.5 * kv * tex_m, z1 = 1.0 + 0.5 * kv * tex_m, edge = 1.5 * d / 390.0;
    const double card[4][3] = { { -half_w, d, z0 }, { half_w, d, z0 }, { half_w, d, z1 }, { -half_w, d, z1 } };
    static const double n[3] = { 0.0, -1.0, 0.0 };
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 90.0 * DEG, 0.0, 0.0);
    sim_frame_t f = frame_all();
    scene_b_t b;
    int u, w, hit = 0, all = 0;
    sb_init(&b, 4, 6, 1);
    sb_quad(&b, card, n, (double)ku, (double)kv);
    sb_batch(&b, 7, SIM_MAT_TALL_GRASS, SIM_CLASS_LETHAL, 0, 1);
    tex_blades(&b.s, SIM_MAT_TALL_GRASS, 99u);
    set_light(&b.s, 0.3, -1.0, 1.0, 0.0f);
    upload_and_free(&b);
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    for (w = 0; w < H_HI; w++)
        for (u = 0; u < W_HI; u++) {
            double r[3], t, x, z;
            pixel_ray(&v, u, w, r);
            if (r[1] <= 0.0) continue;
            t = d / r[1];
            x = t * r[0];
            z = 1.0 + t * r[2];
            if (x < -half_w + edge || x > half_w - edge || z < z0 + edge || z > z1 - edge) continue;
            all++;
            hit += g_id[w * W_HI + u] == 7;
        }
    assert_true(all > 1000);
    *lod = log2(d / 390.0 / (tex_m / 64.0));      /* texels per pixel */
    return (double)hit / all;
}

static void test_sim_render_alpha_coverage_far(void **state)
{
    static const double dist[12] = { 2.0, 4.0, 6.1, 8.0, 10.0, 12.2, 16.0, 20.0, 24.4, 32.0, 40.0, 120.0 };
    double c[12], lod, texel0 = 0.0;
    int k, opaque = 0;
    (void)state;
    {
        scene_b_t b;
        memset(&b, 0, sizeof b);
        tex_blades(&b.s, SIM_MAT_TALL_GRASS, 99u);
        for (k = 0; k < 64 * 64; k++) opaque += b.s.textures[SIM_MAT_TALL_GRASS].rgba[k * 4 + 3] == 255;
        texel0 = opaque / 4096.0;
        sim_scene_free(&b.s);
    }
    for (k = 0; k < 12; k++) {
        c[k] = card_coverage(dist[k], &lod);
        print_message("alpha coverage at %5.0f m (LOD %4.1f): %.3f of the card (level 0: %.3f of the texels)\n", dist[k], lod, c[k],
                      texel0);
    }
    /* Plain mipmaps would leave nothing of these 1-2 texel blades beyond
     * LOD 2 (their box-filtered alpha is below 0.5 everywhere);
     * coverage-preserving ones keep the share within 35%. */
    for (k = 0; k < 12; k++) {
        assert_true(c[k] > texel0 / 1.35);
        assert_true(c[k] < texel0 * 1.35);
    }
}

/* ---- 6. determinism -------------------------------------------------------------------- */

static void box_scene(scene_b_t *b)
{
    int k;
    sb_init(b, 101 * 101 + 24 * 20, 6 * 100 * 100 + 36 * 20, 21);
    sb_grid(b, 300.0, 100, 1.7);
    sb_batch(b, 0, SIM_MAT_GRASS, SIM_CLASS_TRAVERSABLE, 1, 0);
    for (k = 0; k < 20; k++) {
        double x = -20.0 + 2.1 * k, y = 4.0 + 1.3 * (k % 7);
        sb_box(b, x, y, 0.0, x + 0.6, y + 0.5, 0.3 + 0.1 * (k % 9));
        sb_batch(b, (uint16_t)(k + 1), SIM_MAT_ROCK, SIM_CLASS_LETHAL, 1, 0);
    }
    tex_noise(&b->s, SIM_MAT_GRASS, 128, 1234u);
    tex_noise(&b->s, SIM_MAT_ROCK, 64, 99u);
    set_light(&b->s, -0.3, 0.4, 0.6, 250.0f);
}

static void test_sim_render_deterministic(void **state)
{
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 80.0 * DEG, 12.0 * DEG, 0.0);
    sim_view_t other = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 40.0, -30.0, 1.0, 10.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all(), f2;
    sim_renderer_t r2;
    scene_b_t b;
    int run;
    (void)state;
    f2.rgb = g_rgb2; f2.depth_m = g_depth2; f2.object_id = g_id2; f2.material = g_mat2; f2.cls = g_cls2;
    box_scene(&b);
    assert_int_equal(sim_render_upload(&g_r, &b.s), LRV_OK);
    assert_int_equal(sim_render_init(&r2, W_HI, H_HI), LRV_OK);
    assert_int_equal(sim_render_upload(&r2, &b.s), LRV_OK);
    sim_scene_free(&b.s);
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    /* the same renderer again (shadow map cached), after another view (map redrawn), and a second context */
    for (run = 0; run < 3; run++) {
        sim_renderer_t *rr = run == 2 ? &r2 : &g_r;
        if (run == 1)
            assert_int_equal(sim_render_view(&g_r, &other, &f2), LRV_OK);
        memset(g_rgb2, 0, sizeof g_rgb2);
        assert_int_equal(sim_render_view(rr, &v, &f2), LRV_OK);
        assert_memory_equal(g_rgb, g_rgb2, sizeof g_rgb);
        assert_memory_equal(g_depth, g_depth2, sizeof g_depth);
        assert_memory_equal(g_id, g_id2, sizeof g_id);
        assert_memory_equal(g_mat, g_mat2, sizeof g_mat);
        assert_memory_equal(g_cls, g_cls2, sizeof g_cls);
    }
    sim_render_shutdown(&r2);
    print_message("determinism: 4 renders (cached map, redrawn map, second context) byte-identical\n");
}

/* Culling whole chunks changes nothing: boxes in their own batches (culled
 * one by one, drawn one call each with ground truth asked for) render the same
 * rgb as the same boxes in one batch rendered without ground truth (visible
 * neighbouring chunks drawn by one call). */
static void test_sim_render_culling_invisible(void **state)
{
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 100.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all(), f2;
    scene_b_t b;
    uint32_t k, n_apart;
    (void)state;
    memset(&f2, 0, sizeof f2);
    f2.rgb = g_rgb2;
    box_scene(&b);
    assert_int_equal(sim_render_upload(&g_r, &b.s), LRV_OK);
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    n_apart = g_r.n_items;
    for (k = 0; k < g_r.n_items; k++) {             /* runs of small triangles are at most 24 m across */
        const sim_render_item_t *it = &g_r.items[k];
        assert_true(it->hi[0] - it->lo[0] <= 24.0f && it->hi[1] - it->lo[1] <= 24.0f);
        assert_true(it->count <= 3u * 4096u);
    }
    assert_true(n_apart > 300u * 300u / (24u * 24u));   /* the 300 m ground is cut into pieces */
    for (k = 2; k < b.s.n_batches; k++)             /* merge the boxes into batch 1 */
        b.s.batches[1].count += b.s.batches[k].count;
    b.s.n_batches = 2;
    assert_int_equal(sim_render_upload(&g_r, &b.s), LRV_OK);
    assert_true(g_r.n_items <= n_apart - 20u + 2u);   /* 20 boxes over 40 m: two runs */
    assert_int_equal(sim_render_view(&g_r, &v, &f2), LRV_OK);   /* rgb only: joined draws */
    sim_scene_free(&b.s);
    assert_memory_equal(g_rgb, g_rgb2, sizeof g_rgb);
}

/* The frustum test is conservative: a box it calls outside has every corner
 * beyond the same image edge (or near/far), and a box around a visible
 * point is never outside. */
static void test_sim_render_cull_conservative(void **state)
{
    sim_view_t v = view_at(calib(160, 120, 122.0f, 79.5f, 59.5f), 2.0, -1.0, 1.0, 33.0 * DEG, 12.0 * DEG, 2.0 * DEG);
    sr_planes_t pl;
    uint32_t seed = 17u;
    int i, n_out = 0, n_in = 0;
    (void)state;
    v.far_m = 60.0f;
    sr_view_planes(&v, &pl);
    assert_int_equal(pl.count, 6);
    for (i = 0; i < 20000; i++) {
        float lo[3], hi[3];
        int k, c, outside;
        for (k = 0; k < 3; k++) {
            double a = v.t_world_cam[k] + ((int)(rng_next(&seed) % 6001) - 3000) / 100.0;
            double e = (rng_next(&seed) % 400) / 100.0;
            lo[k] = (float)a;
            hi[k] = (float)(a + e);
        }
        outside = sr_box_outside(&pl, lo, hi, 0.0);
        if (outside) {
            int side_all = 0x3f;                    /* edges every corner is beyond */
            for (c = 0; c < 8; c++) {
                double p[3] = { (c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2] };
                double q[3], x, y, z;
                int side = 0;
                for (k = 0; k < 3; k++) q[k] = p[k] - v.t_world_cam[k];
                x = v.R_world_cam[0] * q[0] + v.R_world_cam[3] * q[1] + v.R_world_cam[6] * q[2];
                y = v.R_world_cam[1] * q[0] + v.R_world_cam[4] * q[1] + v.R_world_cam[7] * q[2];
                z = v.R_world_cam[2] * q[0] + v.R_world_cam[5] * q[1] + v.R_world_cam[8] * q[2];
                if (v.cal.fx * x + (v.cal.cx + 0.5) * z < 0.0) side |= 1;
                if (-v.cal.fx * x + (v.cal.width - 0.5 - v.cal.cx) * z < 0.0) side |= 2;
                if (v.cal.fy * y + (v.cal.cy + 0.5) * z < 0.0) side |= 4;
                if (-v.cal.fy * y + (v.cal.height - 0.5 - v.cal.cy) * z < 0.0) side |= 8;
                if (z < v.near_m) side |= 16;
                if (z > v.far_m) side |= 32;
                side_all &= side;
            }
            assert_true(side_all != 0);
            n_out++;
        } else {
            n_in++;
        }
    }
    for (i = 0; i < 2000; i++) {                    /* boxes around points seen by some pixel */
        double d[3], t = 0.2 + (rng_next(&seed) % 5900) / 100.0;
        float lo[3], hi[3];
        int k;
        pixel_ray(&v, (rng_next(&seed) % 1600) / 10.0 - 0.5, (rng_next(&seed) % 1200) / 10.0 - 0.5, d);
        for (k = 0; k < 3; k++) {
            lo[k] = hi[k] = (float)(v.t_world_cam[k] + t * d[k]);
            lo[k] -= 0.01f;
            hi[k] += 0.01f;
        }
        if (t >= v.near_m && t <= v.far_m)
            assert_false(sr_box_outside(&pl, lo, hi, 0.0));
    }
    print_message("culling: %d random boxes outside (each verified), %d kept\n", n_out, n_in);
    assert_true(n_out > 1000 && n_in > 100);
}

/* Layers can be skipped independently; what is asked for does not change;
 * a view allocates nothing (of lrv's: Mesa's heap is not wrapped). */
static void test_sim_render_partial_layers(void **state)
{
    sim_view_t v = view_at(calib(160, 120, 122.0f, 79.5f, 59.5f), 0.0, 0.0, 1.0, 80.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all(), f2;
    scene_b_t b;
    (void)state;
    box_scene(&b);
    upload_and_free(&b);
    lrv_heap_guard_arm();                           /* the renderer's own code never allocates here */
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    memset(&f2, 0, sizeof f2);
    assert_int_equal(sim_render_view(&g_r, &v, &f2), LRV_OK);   /* nothing asked: nothing done */
    f2.rgb = g_rgb2;
    assert_int_equal(sim_render_view(&g_r, &v, &f2), LRV_OK);
    assert_memory_equal(g_rgb, g_rgb2, 160 * 120 * 3);
    f2.rgb = NULL;
    f2.cls = g_cls2;
    f2.depth_m = g_depth2;
    assert_int_equal(sim_render_view(&g_r, &v, &f2), LRV_OK);
    assert_memory_equal(g_cls, g_cls2, 160 * 120);
    assert_memory_equal(g_depth, g_depth2, 160 * 120 * sizeof(float));
}

/* Sky: brighter towards the sun; exposure scales radiance. */
static void test_sim_render_sky_and_exposure(void **state)
{
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 0.0, -10.0 * DEG, 0.0);
    sim_frame_t f = frame_all();
    scene_b_t b;
    int sun_px, away_px, c, u, w, sum_sun = 0, sum_away = 0, sum1 = 0, sum2 = 0, px;
    (void)state;
    sb_init(&b, 64 * 64, 6 * 63 * 63, 1);
    sb_grid(&b, 500.0, 40, 1.0);
    sb_batch(&b, 0, SIM_MAT_DIRT, SIM_CLASS_TRAVERSABLE, 0, 0);
    tex_const(&b.s, SIM_MAT_DIRT, 100, 100, 100);
    set_light(&b.s, cos(20 * DEG) * cos(30 * DEG), cos(20 * DEG) * sin(30 * DEG), sin(20 * DEG), 0.0f);
    upload_and_free(&b);
    v.exposure = 1.0f;
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);   /* looking east, 10 deg up */
    assert_true(project(&v, 1000.0 * cos(30 * DEG), 1000.0 * sin(30 * DEG), 1000.0 * tan(10 * DEG), &u, &w, NULL));
    sun_px = w * W_HI + u;
    assert_true(project(&v, 1000.0 * cos(-30 * DEG), 1000.0 * sin(-30 * DEG), 1000.0 * tan(10 * DEG), &u, &w, NULL));
    away_px = w * W_HI + u;
    assert_int_equal(g_cls[sun_px], SIM_CLASS_SKY);
    assert_int_equal(g_cls[away_px], SIM_CLASS_SKY);
    for (c = 0; c < 3; c++) {
        sum_sun += g_rgb[sun_px * 3 + c];
        sum_away += g_rgb[away_px * 3 + c];
    }
    assert_true(sum_sun > sum_away);
    assert_true(project(&v, 5.0, 0.0, 0.0, &u, &w, NULL));   /* ground, unsaturated */
    px = w * W_HI + u;
    for (c = 0; c < 3; c++) sum1 += g_rgb[px * 3 + c];
    v.exposure = 0.5f;
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    for (c = 0; c < 3; c++) sum2 += g_rgb[px * 3 + c];
    print_message("sky: towards the sun %d, away %d (sum RGB); ground at exposure 1: %d, at 0.5: %d\n", sum_sun,
                  sum_away, sum1, sum2);
    assert_true(sum2 < sum1);
}

/* ---- 8. lighting presets ------------------------------------------------------------------ */

/* The shadow map's lookup (sim_render_gl.c, shadow_at): the receiver point
 * is lifted one texel along its normal and its depth lowered by a
 * slope-scaled bias of texel * (0.5 + 2 tan(theta)), theta the sun's angle
 * off the normal (tan at most 8); texel = 2 shadow_half_m / shadow_size of
 * SIM_RENDER_CFG_DEFAULT. */
static void shadow_lookup(const float s[3], double *lift_m, double *bias_m)
{
    const sim_render_cfg_t cfg = SIM_RENDER_CFG_DEFAULT;
    double texel = 2.0 * cfg.shadow_half_m / cfg.shadow_size, ndl = s[2];
    double tan_t = sqrt(1.0 - ndl * ndl) / (ndl > 0.05 ? ndl : 0.05);
    *lift_m = texel;
    *bias_m = texel * (0.5 + 2.0 * (tan_t < 8.0 ? tan_t : 8.0));
}

/* 1 when level ground at p (z = 0) is in the shadow of box [lo, hi] under
 * the unit sun direction s, as the shadow map sees it: the ray from the
 * lifted point towards the sun meets the box, and the box's sun-side face
 * is more than the bias from it (nearer: the bias lets the light in). */
static int box_shadows(const double lo[3], const double hi[3], const double p[3], const float s[3])
{
    double t0 = -1e30, t1 = 1e30, lift, bias, q[3];
    int k;
    shadow_lookup(s, &lift, &bias);
    q[0] = p[0]; q[1] = p[1]; q[2] = p[2] + lift;
    for (k = 0; k < 3; k++) {
        double a, b;
        if (fabs((double)s[k]) < 1e-12) {
            if (q[k] < lo[k] || q[k] > hi[k])
                return 0;
            continue;
        }
        a = (lo[k] - q[k]) / s[k];
        b = (hi[k] - q[k]) / s[k];
        if (a > b) { double t = a; a = b; b = t; }
        if (a > t0) t0 = a;
        if (b < t1) t1 = b;
    }
    return t0 <= t1 && t1 > bias;
}

/* -1 surely lit, +1 surely in shadow, 0 near an edge: p and the points of a
 * 5 x 5 grid around it agree, out to 0.4 m across the sun and 0.2 m /
 * sin(elevation) along it (x here: a shadow map texel and the PCF taps
 * stretch along the ground by that). */
static int shadow_state(const double lo[3], const double hi[3], const double p[3], const float s[3])
{
    double along = 0.2 / (s[2] > 0.1f ? s[2] : 0.1f);
    int i, j, n = 0;
    for (j = -2; j <= 2; j++)
        for (i = -2; i <= 2; i++) {
            double q[3] = { p[0] + along * 0.5 * i, p[1] + 0.4 * 0.5 * j, 0.0 };
            n += box_shadows(lo, hi, q, s);
        }
    return n == 0 ? -1 : n == 25 ? 1 : 0;
}

/* What one preset's frame showed of the ground near the box and of the sky. */
typedef struct {
    sim_lighting_t l;
    float gain;
    int lit[3], dark[3];          /* expected 8-bit values of sunlit and shadowed ground */
    int n_lit, n_dark, n_ground;  /* surely lit / surely shadowed (own sun) / all ground px within 40 m */
    int worst;                    /* largest |measured - expected| over the sure pixels */
    int n_dark_px;                /* ground px whose colour is nearer dark than lit */
    int n_shadow_expect;          /* ground px whose point is in the box's shadow (own sun) */
    double mean_lit[3], mean_dark[3];      /* over surely lit / surely shadowed px */
    double rb_sum, rb_expect;     /* sum of R/B over the ground px, and of its expected value */
    double noon_lit_y, noon_dark_y;        /* mean luma over noon's surely lit / shadowed px */
    int n_noon_lit, n_noon_dark;
    int sky[3], sky_expect[3];    /* the sky 8 deg above the northern horizon */
    double shadow_end_x, shadow_end_expect;   /* where the shadow ends along y = 8 m, z = 0 */
} light_probe_t;

static double luma(const uint8_t *p)
{
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

/* Renders the ground + box scene under preset p of the test's light (sun
 * from the west, 40 deg up), at the preset's exposure gain, and measures. */
static void light_probe(sim_light_preset_t p, const sim_lighting_t *noon, light_probe_t *o)
{
    const int a8 = 150;
    const double lo[3] = { -4.0, 6.5, 0.0 }, hi[3] = { -2.0, 9.5, 1.0 }, up[3] = { 0.0, 0.0, 1.0 };
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 90.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all();
    scene_b_t b;
    double d[3], sz, e, lift, bias;
    int c, u, w, px;
    memset(o, 0, sizeof *o);
    assert_int_equal(sim_light_apply(p, noon, &o->l, &o->gain), LRV_OK);
    sb_init(&b, 64 * 64 + 24, 6 * 63 * 63 + 36, 2);
    sb_grid(&b, 500.0, 40, 1.0);
    sb_batch(&b, 0, SIM_MAT_DIRT, SIM_CLASS_TRAVERSABLE, 1, 0);
    sb_box(&b, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    sb_batch(&b, 3, SIM_MAT_ROCK, SIM_CLASS_LETHAL, 1, 0);
    tex_const(&b.s, SIM_MAT_DIRT, a8, a8, a8);
    b.s.light = o->l;
    upload_and_free(&b);
    v.exposure = o->gain;
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    sz = o->l.sun_dir[2] > 0.0f ? o->l.sun_dir[2] : 0.0;
    for (c = 0; c < 3; c++) {
        o->lit[c] = expect_u8(a8, o->l.ambient_rgb[c] + o->l.sun_rgb[c] * sz, o->gain);
        o->dark[c] = expect_u8(a8, o->l.ambient_rgb[c], o->gain);
    }
    for (w = 0; w < H_HI; w++)
        for (u = 0; u < W_HI; u++) {
            double z = plane_z(&v, u, w, up, 0.0), q[3];
            const uint8_t *rgb;
            int st, st_noon, dl = 0, dd = 0, shadowed;
            px = w * W_HI + u;
            if (g_cls[px] != SIM_CLASS_TRAVERSABLE || g_id[px] != 0 || !(z > 0.0 && z < 40.0))
                continue;
            pixel_ray(&v, u, w, d);
            for (c = 0; c < 3; c++)
                q[c] = v.t_world_cam[c] + z * d[c];
            rgb = &g_rgb[px * 3];
            o->n_ground++;
            st = shadow_state(lo, hi, q, o->l.sun_dir);
            st_noon = shadow_state(lo, hi, q, noon->sun_dir);
            shadowed = box_shadows(lo, hi, q, o->l.sun_dir) && o->l.sun_rgb[0] + o->l.sun_rgb[1] + o->l.sun_rgb[2] > 0.0f;
            o->n_shadow_expect += shadowed;
            for (c = 0; c < 3; c++) {
                dl += abs(rgb[c] - o->lit[c]);
                dd += abs(rgb[c] - o->dark[c]);
            }
            o->n_dark_px += dd < dl;
            o->rb_sum += (double)rgb[0] / (rgb[2] > 0 ? rgb[2] : 1);
            o->rb_expect += shadowed ? (double)o->dark[0] / o->dark[2] : (double)o->lit[0] / o->lit[2];
            if (st == -1 || st == 1) {
                const int *ex = st == -1 ? o->lit : o->dark;
                double *m = st == -1 ? o->mean_lit : o->mean_dark;
                for (c = 0; c < 3; c++) {
                    int err = abs(rgb[c] - ex[c]);
                    if (err > o->worst) o->worst = err;
                    m[c] += rgb[c];
                }
                if (st == -1) o->n_lit++; else o->n_dark++;
            }
            if (st_noon == -1) { o->noon_lit_y += luma(rgb); o->n_noon_lit++; }
            if (st_noon == 1) { o->noon_dark_y += luma(rgb); o->n_noon_dark++; }
        }
    for (c = 0; c < 3; c++) {
        o->mean_lit[c] /= o->n_lit > 0 ? o->n_lit : 1;
        o->mean_dark[c] /= o->n_dark > 0 ? o->n_dark : 1;
    }
    o->noon_lit_y /= o->n_noon_lit > 0 ? o->n_noon_lit : 1;
    o->noon_dark_y /= o->n_noon_dark > 0 ? o->n_noon_dark : 1;
    /* the shadow's end along the line y = 8 m (the box's middle): the last
     * point of the first run of pixels nearer dark than lit east of the box
     * (from where the bias lets the light in at its foot); the box's top
     * edge x = -2, z = 1 puts it at -2 + (1 - lift) / tan(elevation) */
    shadow_lookup(o->l.sun_dir, &lift, &bias);
    o->shadow_end_expect = -2.0 + (o->l.sun_dir[2] < 0.99f ? (1.0 - lift) / tan(asin((double)o->l.sun_dir[2])) : 0.0);
    o->shadow_end_x = -2.0;
    for (e = -2.0; e < 5.0; e += 0.01) {
        int dl = 0, dd = 0;
        if (!project(&v, e, 8.0, 0.0, &u, &w, NULL))
            break;
        px = w * W_HI + u;
        for (c = 0; c < 3; c++) {
            dl += abs(g_rgb[px * 3 + c] - o->lit[c]);
            dd += abs(g_rgb[px * 3 + c] - o->dark[c]);
        }
        if (g_id[px] != 0 || dl <= dd) {
            if (o->shadow_end_x > -2.0) break;   /* lit after the shadow */
            continue;                            /* lit before it: the bias at its foot */
        }
        o->shadow_end_x = e;
    }
    /* the sky due north, 8 deg up: S(d) of sim_render.h at the preset's gain */
    assert_true(project(&v, 0.0, 1000.0, 1.0 + 1000.0 * tan(8.0 * DEG), &u, &w, NULL));
    px = w * W_HI + u;
    assert_int_equal(g_cls[px], SIM_CLASS_SKY);
    pixel_ray(&v, u, w, d);
    e = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (c = 0; c < 3; c++) {
        double ds = (d[0] * o->l.sun_dir[0] + d[1] * o->l.sun_dir[1] + d[2] * o->l.sun_dir[2]) / e, t = sqrt(d[2] / e);
        double hz = sr_srgb_to_linear(o->l.sky_horizon_rgb[c]), zn = sr_srgb_to_linear(o->l.sky_zenith_rgb[c]);
        double sky = (hz + (zn - hz) * t) * (1.0 + SR_GLOW * pow(ds > 0.0 ? ds : 0.0, 8.0)) * o->gain;
        sky = sky < 0.0 ? 0.0 : sky > 1.0 ? 1.0 : sky;
        sky = sky <= 0.0031308 ? 12.92 * sky : 1.055 * pow(sky, 1.0 / 2.4) - 0.055;
        o->sky_expect[c] = (int)lround(sky * 255.0);
        o->sky[c] = g_rgb[px * 3 + c];
    }
}

static void print_probe(const char *name, const light_probe_t *o)
{
    print_message("light %-8s gain %.3f sun (%.3f %.3f %.3f) el %.1f deg rgb (%.2f %.2f %.2f) ambient (%.3f %.3f %.3f)\n",
                  name, (double)o->gain, (double)o->l.sun_dir[0], (double)o->l.sun_dir[1], (double)o->l.sun_dir[2],
                  asin((double)o->l.sun_dir[2]) / DEG, (double)o->l.sun_rgb[0], (double)o->l.sun_rgb[1],
                  (double)o->l.sun_rgb[2], (double)o->l.ambient_rgb[0], (double)o->l.ambient_rgb[1],
                  (double)o->l.ambient_rgb[2]);
    print_message("      lit %d px mean (%.1f %.1f %.1f) expect (%d %d %d); shadow %d px mean (%.1f %.1f %.1f) expect "
                  "(%d %d %d); worst %d\n", o->n_lit, o->mean_lit[0], o->mean_lit[1], o->mean_lit[2], o->lit[0],
                  o->lit[1], o->lit[2], o->n_dark, o->mean_dark[0], o->mean_dark[1], o->mean_dark[2], o->dark[0],
                  o->dark[1], o->dark[2], o->worst);
    print_message("      ground %d px: %d dark (box shadow %d expected), mean R/B %.3f (expect %.3f); noon's shadow/lit "
                  "luma %.1f / %.1f = %.3f; sky N 8 deg (%d %d %d) expect (%d %d %d)\n", o->n_ground, o->n_dark_px,
                  o->n_shadow_expect, o->rb_sum / o->n_ground, o->rb_expect / o->n_ground, o->noon_dark_y,
                  o->noon_lit_y, o->noon_dark_y / o->noon_lit_y, o->sky[0], o->sky[1], o->sky[2], o->sky_expect[0],
                  o->sky_expect[1], o->sky_expect[2]);
    print_message("      shadow ends at x %.2f m along y = 8 m (expect %.2f)\n", o->shadow_end_x, o->shadow_end_expect);
}

/* The presets on a grey ground with a 2 x 2 x 1.5 m box, the test's own
 * light (sun from the west, 40 deg up) as the world's: every surely lit and
 * surely shadowed ground pixel has the value the image model gives under
 * the preset's light and exposure gain (known answers, 1 DN), and in the
 * expected direction from noon: overcast has no shadow (noon's shadowed
 * ground as bright as noon's sunlit ground), dusk's shadow is long
 * (1.5 m / tan 9 deg = 9.5 m against 1.8 m) and its ground red. */
static void test_sim_render_light_presets(void **state)
{
    sim_lighting_t base, same;
    light_probe_t pn, pd, po;
    sim_light_preset_t got = SIM_LIGHT_DUSK;
    scene_b_t b;
    float g = 0.0f;
    int c;
    (void)state;
    /* names: unknown ones refused, *out untouched */
    assert_int_equal(sim_light_count(), 3);
    assert_int_equal(sim_light_from_name("dawn", &got), LRV_ERR_NOT_FOUND);
    assert_int_equal(got, SIM_LIGHT_DUSK);
    assert_int_equal(sim_light_from_name("", &got), LRV_ERR_NOT_FOUND);
    assert_int_equal(sim_light_from_name("Dusk", &got), LRV_ERR_NOT_FOUND);
    assert_int_equal(sim_light_from_name(NULL, &got), LRV_ERR_ARG);
    assert_int_equal(sim_light_from_name("overcast", NULL), LRV_ERR_ARG);
    for (c = 0; c < SIM_LIGHT_COUNT; c++) {
        assert_int_equal(sim_light_from_name(sim_light_name((sim_light_preset_t)c), &got), LRV_OK);
        assert_int_equal(got, c);
        assert_non_null(sim_light_description((sim_light_preset_t)c));
    }
    assert_string_equal(sim_light_name(SIM_LIGHT_NOON), "noon");
    assert_null(sim_light_name(SIM_LIGHT_COUNT));
    assert_null(sim_light_description((sim_light_preset_t)-1));

    sb_init(&b, 4, 6, 1);
    set_light(&b.s, -cos(40 * DEG), 0.0, sin(40 * DEG), 700.0f);
    base = b.s.light;
    sim_scene_free(&b.s);
    /* bad presets refused, nothing written */
    memset(&same, 0x5a, sizeof same);
    assert_int_equal(sim_light_apply(SIM_LIGHT_COUNT, &base, &same, &g), LRV_ERR_RANGE);
    assert_int_equal(sim_light_apply((sim_light_preset_t)-1, &base, &same, &g), LRV_ERR_RANGE);
    assert_int_equal(sim_light_apply(SIM_LIGHT_DUSK, NULL, &same, &g), LRV_ERR_ARG);
    assert_int_equal(sim_light_apply(SIM_LIGHT_DUSK, &base, NULL, &g), LRV_ERR_ARG);
    assert_true(g == 0.0f);
    assert_int_equal(((const uint8_t *)&same)[0], 0x5a);
    /* noon is the world's light bit for bit, gain exactly 1 */
    assert_int_equal(sim_light_apply(SIM_LIGHT_NOON, &base, &same, &g), LRV_OK);
    assert_memory_equal(&same, &base, sizeof base);
    assert_true(g == 1.0f);
    /* the transforms' own numbers: dusk keeps the azimuth, 9 deg up, more haze;
     * overcast no sun; gains from the ground irradiance (sim_light.h) */
    assert_int_equal(sim_light_apply(SIM_LIGHT_DUSK, &base, &same, &g), LRV_OK);
    assert_true(fabs(asin((double)same.sun_dir[2]) / DEG - SIM_LIGHT_DUSK_EL_DEG) < 1e-4);
    assert_true(fabs(atan2((double)same.sun_dir[1], (double)same.sun_dir[0]) / DEG - 180.0) < 1e-4 ||
                fabs(atan2((double)same.sun_dir[1], (double)same.sun_dir[0]) / DEG + 180.0) < 1e-4);
    assert_true(fabs(same.haze_m - 700.0f * 0.45f) < 1e-3f);
    assert_true(same.sun_rgb[0] > 3.0f * same.sun_rgb[2]);
    assert_true(fabs(g - SIM_LIGHT_DUSK_AE_TARGET * sim_light_ground_irradiance(&base) /
                         sim_light_ground_irradiance(&same)) < 1e-5);
    assert_int_equal(sim_light_apply(SIM_LIGHT_OVERCAST, &base, &same, &g), LRV_OK);
    assert_true(same.sun_rgb[0] == 0.0f && same.sun_rgb[1] == 0.0f && same.sun_rgb[2] == 0.0f);
    assert_true(fabs(sim_light_ground_irradiance(&same) / sim_light_ground_irradiance(&base) -
                     SIM_LIGHT_OVERCAST_AMBIENT_SHARE) < 1e-5);
    assert_true(fabs(g - SIM_LIGHT_OVERCAST_AE_TARGET / SIM_LIGHT_OVERCAST_AMBIENT_SHARE) < 1e-5);
    /* in place */
    same = base;
    assert_int_equal(sim_light_apply(SIM_LIGHT_DUSK, &same, &same, &g), LRV_OK);
    assert_true(same.sun_dir[2] < base.sun_dir[2]);

    /* the frames; no haze, so the ground's values are exact */
    base.haze_m = 0.0f;
    light_probe(SIM_LIGHT_NOON, &base, &pn);
    light_probe(SIM_LIGHT_DUSK, &base, &pd);
    light_probe(SIM_LIGHT_OVERCAST, &base, &po);
    print_probe("noon", &pn);
    print_probe("dusk", &pd);
    print_probe("overcast", &po);
    /* known answers: each sure pixel within 1 DN of the image model */
    assert_true(pn.n_lit > 20000 && pn.n_dark > 300);
    assert_true(pd.n_lit > 20000 && pd.n_dark > 1500);
    assert_true(po.n_lit > 20000);
    assert_true(pn.worst <= 1);
    assert_true(pd.worst <= 1);
    assert_true(po.worst <= 1);
    for (c = 0; c < 3; c++) {
        assert_true(fabs(pn.mean_lit[c] - pn.lit[c]) < 0.5 && fabs(pn.mean_dark[c] - pn.dark[c]) < 0.5);
        assert_true(fabs(pd.mean_lit[c] - pd.lit[c]) < 0.5 && fabs(pd.mean_dark[c] - pd.dark[c]) < 0.5);
        assert_true(po.lit[c] == po.dark[c]);     /* no sun: one value for all the ground */
    }
    /* overcast: noon's shadowed ground as bright as noon's sunlit ground
     * (ratio 1 within 1%); at noon the same regions differ by far */
    assert_true(pn.noon_dark_y / pn.noon_lit_y < 0.6);
    assert_true(fabs(po.noon_dark_y / po.noon_lit_y - 1.0) < 0.01);
    assert_true(po.n_noon_dark == pn.n_noon_dark && po.n_noon_dark > 300);
    assert_int_equal(po.n_dark_px, 0);
    /* dusk: long shadows.  The box's shadow ends where the shadow map's
     * geometry puts it (within 0.25 m: PCF), 1.1 m past the box at noon and
     * 5.7 m at dusk; the dark ground pixels are the geometric shadow's within
     * 10% (the soft PCF edge), 5x as many at dusk as at noon. */
    assert_true(fabs(pn.shadow_end_x - pn.shadow_end_expect) < 0.25);
    assert_true(fabs(pd.shadow_end_x - pd.shadow_end_expect) < 0.25);
    assert_true(pd.shadow_end_x > pn.shadow_end_x + 4.0);
    assert_true(pd.n_shadow_expect > 4 * pn.n_shadow_expect);
    assert_true(fabs((double)pd.n_dark_px - pd.n_shadow_expect) < 0.10 * pd.n_shadow_expect);
    assert_true(fabs((double)pn.n_dark_px - pn.n_shadow_expect) < 0.10 * pn.n_shadow_expect);
    /* dusk: the ground is red (mean R/B as the model predicts within 1%, at
     * least 1.25x noon's); overcast: grey (R/B no more than noon's) */
    assert_true(fabs(pd.rb_sum / pd.rb_expect - 1.0) < 0.01);
    assert_true(fabs(pn.rb_sum / pn.rb_expect - 1.0) < 0.01);
    assert_true(pd.rb_sum / pd.n_ground > 1.25 * pn.rb_sum / pn.n_ground);
    assert_true(po.rb_sum / po.n_ground < pn.rb_sum / pn.n_ground + 0.01);
    /* the sky: noon blue, dusk orange on the horizon, overcast grey; each as S(d) within 2 DN */
    for (c = 0; c < 3; c++) {
        assert_true(abs(pn.sky[c] - pn.sky_expect[c]) <= 2);
        assert_true(abs(pd.sky[c] - pd.sky_expect[c]) <= 2);
        assert_true(abs(po.sky[c] - po.sky_expect[c]) <= 2);
    }
    assert_true(pn.sky[2] > pn.sky[0] + 20);
    assert_true(pd.sky[0] > pd.sky[2] + 40);
    /* overcast: bright and grey, its saturation (max - min) / max under 0.1 (noon's 0.27) */
    assert_true(po.sky[1] > 150);
    assert_true(po.sky[2] - po.sky[0] < 0.1 * po.sky[2] && po.sky[2] >= po.sky[1] && po.sky[1] >= po.sky[0]);
    assert_true(pn.sky[2] - pn.sky[0] > 0.2 * pn.sky[2]);
}

/* ---- 7. bad input ---------------------------------------------------------------------- */

static void test_sim_render_bad_input(void **state)
{
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 90.0 * DEG, 12.0 * DEG, 0.0);
    sim_view_t bad;
    sim_frame_t f = frame_all();
    sim_renderer_t r;
    sim_render_cfg_t cfg = SIM_RENDER_CFG_DEFAULT;
    scene_b_t b;
    uint8_t *keep;
    (void)state;
    /* init */
    assert_int_equal(sim_render_init(NULL, 64, 64), LRV_ERR_ARG);
    assert_int_equal(sim_render_init(&r, 0, 64), LRV_ERR_SIZE);
    assert_int_equal(sim_render_init(&r, 64, -1), LRV_ERR_SIZE);
    assert_int_equal(sim_render_init(&r, 100000, 64), LRV_ERR_SIZE);
    cfg.shadow_size = 16;
    assert_int_equal(sim_render_init_cfg(&r, &cfg), LRV_ERR_SIZE);
    assert_int_equal(sim_render_init_cfg(&r, NULL), LRV_ERR_ARG);
    sim_render_shutdown(&r);                        /* after a failed init: harmless */
    sim_render_shutdown(NULL);
    /* calls out of order */
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_STATE);
    assert_int_equal(sim_render_init(&r, 64, 48), LRV_OK);
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_STATE);          /* no scene */
    assert_true(strlen(sim_render_last_error(&r)) > 0);
    /* upload */
    assert_int_equal(sim_render_upload(NULL, NULL), LRV_ERR_ARG);
    assert_int_equal(sim_render_upload(&r, NULL), LRV_ERR_ARG);
    sb_init(&b, 24, 36, 2);
    sb_box(&b, 0, 5, 0, 1, 6, 1);
    b.s.n_vertices = 8;                             /* box used 24: indices now out of range */
    sb_batch(&b, 1, SIM_MAT_ROCK, SIM_CLASS_LETHAL, 1, 0);
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_RANGE);
    sim_scene_free(&b.s);
    sb_init(&b, 64, 64, 2);
    sb_box(&b, 0, 5, 0, 1, 6, 1);
    sb_batch(&b, 1, SIM_MAT_ROCK, SIM_CLASS_LETHAL, 1, 0);
    set_light(&b.s, 0, 0, 1, 0.0f);
    b.s.batches[0].count = 39;                      /* beyond the 36 indices */
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_RANGE);
    b.s.batches[0].count = 36;
    b.s.batches[0].material = SIM_MAT_COUNT;
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_RANGE);
    b.s.batches[0].material = SIM_MAT_ROCK;
    tex_const(&b.s, SIM_MAT_ROCK, 1, 2, 3);
    b.s.textures[SIM_MAT_ROCK].width = 3;           /* not a power of two */
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_SIZE);
    b.s.textures[SIM_MAT_ROCK].width = 4;
    b.s.light.sun_dir[2] = 0.0f;
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_ARG);
    b.s.light.sun_dir[2] = 1.0f;
    keep = (uint8_t *)b.s.vertices;
    b.s.vertices[3].pos[1] = NAN;
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_RANGE);
    b.s.vertices[3].pos[1] = 5.0f;
    b.s.vertices = NULL;
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_ARG);
    b.s.vertices = (sim_vertex_t *)keep;
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_OK);
    sim_scene_free(&b.s);
    /* view */
    bad = v;
    bad.cal.width = 64; bad.cal.height = 48; bad.cal.cx = 31.5f; bad.cal.cy = 23.5f; bad.cal.fx = bad.cal.fy = 50.0f;
    assert_int_equal(sim_render_view(&r, &bad, &f), LRV_OK);
    assert_int_equal(sim_render_view(&r, NULL, &f), LRV_ERR_ARG);
    assert_int_equal(sim_render_view(&r, &bad, NULL), LRV_ERR_ARG);
    assert_int_equal(sim_render_view(NULL, &bad, &f), LRV_ERR_ARG);
    v = bad; v.cal.width = 65;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_SIZE);           /* larger than max */
    v = bad; v.cal.height = 0;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_SIZE);
    v = bad; v.cal.fx = 0.0f;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_ARG);
    v = bad; v.cal.cy = NAN;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_ARG);
    v = bad; v.near_m = 0.0f;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_ARG);
    v = bad; v.far_m = v.near_m;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_ARG);
    v = bad; v.exposure = -1.0f;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_ARG);
    v = bad; v.R_world_cam[0] *= 2.0;               /* not a rotation */
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_ARG);
    v = bad; v.t_world_cam[1] = INFINITY;
    assert_int_equal(sim_render_view(&r, &v, &f), LRV_ERR_ARG);
    /* a failed upload leaves no scene */
    sb_init(&b, 4, 3, 1);
    assert_int_equal(sim_render_upload(&r, &b.s), LRV_ERR_ARG);
    sim_scene_free(&b.s);
    assert_int_equal(sim_render_view(&r, &bad, &f), LRV_ERR_STATE);
    sim_render_shutdown(&r);
    sim_render_shutdown(&r);                        /* twice: harmless */
    assert_int_equal(sim_render_view(&r, &bad, &f), LRV_ERR_STATE);
}

/* ---- 8. speed -------------------------------------------------------------------------- */

static double cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

/* Renders frames views of v (moved by step_y m each, alternating in sign
 * when flip) into f; prints the mean wall and CPU time and returns the wall. */
static double time_views(const char *what, sim_view_t v, sim_frame_t *f, double step_y, int flip)
{
    const int frames = 8;
    double t0 = now_ms(), c0 = cpu_ms(), wall;
    int k;
    for (k = 0; k < frames; k++) {
        v.t_world_cam[1] += flip && (k & 1) ? -step_y : step_y;
        assert_int_equal(sim_render_view(&g_r, &v, f), LRV_OK);
    }
    wall = (now_ms() - t0) / frames;
    print_message("timing %-34s %6.1f ms wall, %6.1f ms CPU per frame\n", what, wall, (cpu_ms() - c0) / frames);
    return wall;
}

static void test_sim_render_timing_200k(void **state)
{
    sim_view_t v = view_at(calib(W_HI, H_HI, 390.0f, 255.5f, 191.5f), 0.0, 0.0, 1.0, 80.0 * DEG, 12.0 * DEG, 0.0);
    sim_view_t lo = view_at(calib(160, 120, 122.0f, 79.5f, 59.5f), 0.0, 0.0, 1.0, 80.0 * DEG, 12.0 * DEG, 0.0);
    sim_frame_t f = frame_all(), frgb, fgt;
    scene_b_t b;
    double t0, both;
    uint32_t seed = 5u, ntri;
    int k;
    (void)state;
    sb_init(&b, 301 * 301 + 24 * 1000, 6 * 300 * 300 + 36 * 1000, 1001);
    sb_grid(&b, 200.0, 300, 2.0);
    sb_batch(&b, 0, SIM_MAT_GRASS, SIM_CLASS_TRAVERSABLE, 1, 0);
    for (k = 0; k < 1000; k++) {                    /* 1000 boxes, one batch each */
        double x = -60.0 + 120.0 * (rng_next(&seed) % 1000) / 1000.0, y = 3.0 + 80.0 * (rng_next(&seed) % 1000) / 1000.0;
        double s = 0.2 + 0.8 * (rng_next(&seed) % 1000) / 1000.0;
        sb_box(&b, x, y, 0.0, x + s, y + s, s);
        sb_batch(&b, (uint16_t)(k + 1), (uint8_t)(k % 2 ? SIM_MAT_ROCK : SIM_MAT_BARK), SIM_CLASS_LETHAL, 1, 0);
    }
    ntri = b.s.n_indices / 3u;
    tex_noise(&b.s, SIM_MAT_GRASS, 256, 8u);
    tex_noise(&b.s, SIM_MAT_ROCK, 128, 9u);
    tex_noise(&b.s, SIM_MAT_BARK, 128, 10u);
    set_light(&b.s, -0.3, 0.4, 0.6, 250.0f);
    t0 = now_ms();
    upload_and_free(&b);
    print_message("timing: %u triangles, 1001 batches, upload %.1f ms\n", ntri, now_ms() - t0);
    t0 = now_ms();
    assert_int_equal(sim_render_view(&g_r, &v, &f), LRV_OK);
    print_message("timing: first frame (shader JIT) %.1f ms\n", now_ms() - t0);
    memset(&frgb, 0, sizeof frgb);
    frgb.rgb = g_rgb;
    fgt = f;
    fgt.rgb = NULL;
    /* creeping 1 cm a frame the camera stays in one shadow cell: the map is reused */
    both = time_views("512x384 rgb + ground truth:", v, &f, 0.01, 0);
    time_views("512x384 rgb:", v, &frgb, 0.01, 0);
    time_views("512x384 ground truth only:", v, &fgt, 0.01, 0);
    time_views("512x384 rgb, shadow map redrawn:", v, &frgb, 9.0, 1);
    time_views("160x120 rgb + ground truth:", lo, &f, 0.01, 0);
    assert_true(both < 2000.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sim_render_projection_matrix),
        cmocka_unit_test(test_sim_render_plane_depth),
        cmocka_unit_test(test_sim_render_box_footprint),
        cmocka_unit_test(test_sim_render_stereo_consistency),
        cmocka_unit_test(test_sim_render_shadow_and_no_acne),
        cmocka_unit_test(test_sim_render_alpha_card),
        cmocka_unit_test(test_sim_render_alpha_coverage_far),
        cmocka_unit_test(test_sim_render_deterministic),
        cmocka_unit_test(test_sim_render_culling_invisible),
        cmocka_unit_test(test_sim_render_cull_conservative),
        cmocka_unit_test(test_sim_render_partial_layers),
        cmocka_unit_test(test_sim_render_sky_and_exposure),
        cmocka_unit_test(test_sim_render_bad_input),
        cmocka_unit_test(test_sim_render_light_presets),
        cmocka_unit_test(test_sim_render_timing_200k),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
