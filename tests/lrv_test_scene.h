/* lrv_test_scene.h - synthetic-scene helpers shared by the suites that need
 * a known rig and ray-cast texture (supervisor, pyramid, slow loop): the
 * SPEC 2 eye without its yaw, and bilinear value noise.  + - * / floor only,
 * so images are the same on every target. */
#ifndef LRV_TEST_SCENE_H
#define LRV_TEST_SCENE_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "sup.h"

/* sin and cos of 12 degrees as constants: libm's may differ in the last bit
 * between targets, and golden hashes must not. */
#define LRV_TEST_SIN12 0.20791169081775934
#define LRV_TEST_COS12 0.97814760073380569

/* 512x384, f 390, 1 m up, pitched 12 degrees down, no yaw. */
static inline void lrv_test_rig_cam(sup_cam_t *c)
{
    const double sp = LRV_TEST_SIN12, cp = LRV_TEST_COS12;
    memset(c, 0, sizeof *c);
    c->width = 512;
    c->height = 384;
    c->fx = c->fy = 390.0f;
    c->cx = 255.5f;
    c->cy = 191.5f;
    c->baseline_m = 0.12f;
    /* columns: camera x (right) = -y body, y (down), z (optical axis) */
    const float R[9] = { 0.0f, (float)-sp, (float)cp, -1.0f, 0.0f, 0.0f, 0.0f, (float)-cp, (float)-sp };
    memcpy(c->R_body_cam, R, sizeof R);
    c->t_body_cam[2] = 1.0f;
}

static inline uint32_t lrv_test_hash2(int32_t a, int32_t b, uint32_t salt)
{
    uint32_t h = (uint32_t)a * 0x9E3779B1u ^ (uint32_t)b * 0x85EBCA77u ^ salt * 0xC2B2AE3Du;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    return h;
}

/* Bilinear value noise on a lattice of (sa, sb) metres, 0..1. */
static inline double lrv_test_vnoise(double a, double b, double sa, double sb, uint32_t salt)
{
    const double fa = a / sa, fb = b / sb;
    const double ia = floor(fa), ib = floor(fb);
    const double ta = fa - ia, tb = fb - ib;
    const int32_t i = (int32_t)ia, j = (int32_t)ib;
    const double v00 = (lrv_test_hash2(i, j, salt) & 0xffff) / 65535.0;
    const double v10 = (lrv_test_hash2(i + 1, j, salt) & 0xffff) / 65535.0;
    const double v01 = (lrv_test_hash2(i, j + 1, salt) & 0xffff) / 65535.0;
    const double v11 = (lrv_test_hash2(i + 1, j + 1, salt) & 0xffff) / 65535.0;
    return (v00 * (1 - ta) + v10 * ta) * (1 - tb) + (v01 * (1 - ta) + v11 * ta) * tb;
}

/* The box scene of the slow-loop suites: a box face x = 7 m, |y| <= 1 m,
 * 0 <= z <= 1.5 m on flat ground z = 0, both value-noise textured. */
#define LRV_TEST_BOX_X  7.0
#define LRV_TEST_BOX_HW 1.0
#define LRV_TEST_BOX_H  1.5

/* Body-frame ray of pixel (u, v) of cam (not normalised: camera z = 1). */
static inline void lrv_test_ray(const sup_cam_t *cam, double u, double v, double d[3])
{
    const double dc[3] = { (u - cam->cx) / cam->fx, (v - cam->cy) / cam->fy, 1.0 };
    for (int k = 0; k < 3; k++)
        d[k] = cam->R_body_cam[k * 3] * dc[0] + cam->R_body_cam[k * 3 + 1] * dc[1] + cam->R_body_cam[k * 3 + 2] * dc[2];
}

/* Ray from c along d: 0 sky, 1 ground, 2 box; *s_out the ray parameter. */
static inline int lrv_test_box_hit(const double c[3], const double d[3], double *s_out)
{
    double best = 1e30;
    int what = 0;
    if (d[2] < -1e-9) {
        best = -c[2] / d[2];
        what = 1;
    }
    if (d[0] > 1e-9) {
        const double s = (LRV_TEST_BOX_X - c[0]) / d[0];
        const double y = c[1] + s * d[1], z = c[2] + s * d[2];
        if (s > 0 && s < best && fabs(y) <= LRV_TEST_BOX_HW && z >= 0 && z <= LRV_TEST_BOX_H) {
            best = s;
            what = 2;
        }
    }
    *s_out = best;
    return what;
}

/* Grey level the box scene shows along the ray (sky 200). */
static inline uint8_t lrv_test_box_grey(const double c[3], const double d[3])
{
    double s;
    const int what = lrv_test_box_hit(c, d, &s);
    const double x = c[0] + s * d[0], y = c[1] + s * d[1], z = c[2] + s * d[2];
    double v;
    switch (what) {
    case 1: v = 0.7 * lrv_test_vnoise(y, x, 0.04, 0.40, 1) + 0.3 * lrv_test_vnoise(y, x, 0.16, 1.6, 2); break;
    case 2: v = 0.7 * lrv_test_vnoise(y, z, 0.04, 0.10, 3) + 0.3 * lrv_test_vnoise(y, z, 0.16, 0.4, 4); break;
    default: return 200;
    }
    return (uint8_t)lround(30.0 + 190.0 * v);
}

/* Pixel (u, v) of one eye (right: baseline along the camera x axis), 3x3
 * supersampled, RGB grey into o[0..2]; c is that eye's centre. */
static inline void lrv_test_box_pixel(const sup_cam_t *cam, const double c[3], int u, int v, uint8_t o[3])
{
    int acc = 0;
    for (int sy = 0; sy < 3; sy++)
        for (int sx = 0; sx < 3; sx++) {
            double d[3];
            lrv_test_ray(cam, u + (sx - 1) / 3.0, v + (sy - 1) / 3.0, d);
            acc += lrv_test_box_grey(c, d);
        }
    o[0] = o[1] = o[2] = (uint8_t)((acc + 4) / 9);
}

/* The centre of eye 0 (left) or 1 (right) of cam. */
static inline void lrv_test_eye_centre(const sup_cam_t *cam, int eye, double c[3])
{
    for (int k = 0; k < 3; k++) c[k] = cam->t_body_cam[k] + (eye ? cam->baseline_m * cam->R_body_cam[k * 3] : 0.0);
}

#endif
