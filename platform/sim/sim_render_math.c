/* sim_render_math.c - camera and sun matrices for the renderer.  Everything
 * is computed in double and rounded to float once, when stored. */
#include "sim/sim_render_internal.h"

#include <math.h>
#include <string.h>

/* Row-major 4x4 double -> column-major float (GL's layout). */
static void to_gl(const double m[4][4], float out[16])
{
    int row, col;
    for (col = 0; col < 4; col++)
        for (row = 0; row < 4; row++)
            out[col * 4 + row] = (float)m[row][col];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static void normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (n > 0.0) {
        v[0] /= n; v[1] /= n; v[2] /= n;
    }
}

void sr_proj_matrix(const lrv_cam_calib_t *c, double near_m, double far_m, float out[16])
{
    double m[4][4];
    double w = (double)c->width, h = (double)c->height;
    memset(m, 0, sizeof m);
    m[0][0] = 2.0 * (double)c->fx / w;
    m[0][2] = (2.0 * (double)c->cx + 1.0) / w - 1.0;
    m[1][1] = 2.0 * (double)c->fy / h;
    m[1][2] = (2.0 * (double)c->cy + 1.0) / h - 1.0;
    m[2][2] = (far_m + near_m) / (far_m - near_m);
    m[2][3] = -2.0 * far_m * near_m / (far_m - near_m);
    m[3][2] = 1.0;
    to_gl(m, out);
}

void sr_view_matrix(const double R[9], const double t[3], float out[16])
{
    double m[4][4];
    int i, j;
    memset(m, 0, sizeof m);
    for (i = 0; i < 3; i++) {
        double tr = 0.0;
        for (j = 0; j < 3; j++) {
            m[i][j] = R[j * 3 + i];               /* R^T */
            tr += R[j * 3 + i] * t[j];
        }
        m[i][3] = -tr;
    }
    m[3][3] = 1.0;
    to_gl(m, out);
}

void sr_sun_frame(const float sun[3], double right[3], double up[3], double fwd[3])
{
    double hint[3] = { 0.0, 0.0, 1.0 };
    fwd[0] = -(double)sun[0];
    fwd[1] = -(double)sun[1];
    fwd[2] = -(double)sun[2];
    normalize3(fwd);
    if (fabs(fwd[2]) > 0.99) {                     /* sun near the zenith */
        hint[1] = 1.0;
        hint[2] = 0.0;
    }
    cross3(fwd, hint, right);
    normalize3(right);
    cross3(right, fwd, up);
}

void sr_light_box(const float sun[3], const double cam_pos[3], double half_m, double snap_m, int size,
                  const double bb_min[3], const double bb_max[3], sr_light_t *out)
{
    double right[3], up[3], fwd[3], m[4][4], t[4][4];
    double texel = 2.0 * half_m / (double)size;
    double cell = (double)(llround(snap_m / texel) > 1 ? llround(snap_m / texel) : 1);   /* texels */
    double cxl, cyl, dmin = HUGE_VAL, dmax = -HUGE_VAL, depth;
    int i, k;

    sr_sun_frame(sun, right, up, fwd);
    out->ix = (int64_t)llround(dot3(cam_pos, right) / (texel * cell)) * (int64_t)cell;
    out->iy = (int64_t)llround(dot3(cam_pos, up) / (texel * cell)) * (int64_t)cell;
    cxl = (double)out->ix * texel;
    cyl = (double)out->iy * texel;

    for (i = 0; i < 8; i++) {                      /* scene box corners along the sun */
        double p[3], d;
        p[0] = (i & 1) ? bb_max[0] : bb_min[0];
        p[1] = (i & 2) ? bb_max[1] : bb_min[1];
        p[2] = (i & 4) ? bb_max[2] : bb_min[2];
        d = dot3(p, fwd);
        if (d < dmin) dmin = d;
        if (d > dmax) dmax = d;
    }
    dmin -= 1.0;
    dmax += 1.0;
    depth = dmax - dmin;

    memset(m, 0, sizeof m);
    for (k = 0; k < 3; k++) {
        m[0][k] = right[k] / half_m;
        m[1][k] = up[k] / half_m;
        m[2][k] = 2.0 * fwd[k] / depth;
    }
    m[0][3] = -cxl / half_m;
    m[1][3] = -cyl / half_m;
    m[2][3] = -2.0 * dmin / depth - 1.0;
    m[3][3] = 1.0;
    to_gl(m, out->ndc);

    for (i = 0; i < 4; i++)                        /* [-1,1] -> [0,1] on x, y, z */
        for (k = 0; k < 4; k++)
            t[i][k] = i < 3 ? 0.5 * m[i][k] + 0.5 * m[3][k] : m[i][k];
    to_gl(t, out->tex);

    out->texel_m = texel;
    out->depth_per_m = 1.0 / depth;
    memcpy(out->right, right, sizeof right);
    memcpy(out->up, up, sizeof up);
    out->cr = cxl;
    out->cu = cyl;
    out->half_m = half_m;
}

/* Adds the half-space n_cam.p_cam >= d_cam given in the camera frame. */
static void add_cam_plane(const sim_view_t *v, double nx, double ny, double nz, double d_cam, sr_planes_t *out)
{
    double n[3], len, t_dot;
    int k;
    for (k = 0; k < 3; k++)                      /* n_world = R n_cam */
        n[k] = v->R_world_cam[k * 3 + 0] * nx + v->R_world_cam[k * 3 + 1] * ny + v->R_world_cam[k * 3 + 2] * nz;
    len = sqrt(dot3(n, n));
    for (k = 0; k < 3; k++)
        n[k] /= len;
    t_dot = dot3(n, v->t_world_cam);
    memcpy(out->n[out->count], n, sizeof n);
    out->d[out->count] = t_dot + d_cam / len;
    out->count++;
}

void sr_view_planes(const sim_view_t *v, sr_planes_t *out)
{
    const lrv_cam_calib_t *c = &v->cal;
    double fx = c->fx, fy = c->fy, cx = c->cx, cy = c->cy;
    out->count = 0;
    add_cam_plane(v, fx, 0.0, cx + 0.5, 0.0, out);                          /* u >= -0.5 */
    add_cam_plane(v, -fx, 0.0, (double)c->width - 0.5 - cx, 0.0, out);      /* u <= W - 0.5 */
    add_cam_plane(v, 0.0, fy, cy + 0.5, 0.0, out);                          /* v >= -0.5 */
    add_cam_plane(v, 0.0, -fy, (double)c->height - 0.5 - cy, 0.0, out);     /* v <= H - 0.5 */
    add_cam_plane(v, 0.0, 0.0, 1.0, (double)v->near_m, out);                /* Z >= near */
    add_cam_plane(v, 0.0, 0.0, -1.0, -(double)v->far_m, out);               /* Z <= far */
}

void sr_light_planes(const sr_light_t *lb, sr_planes_t *out)
{
    int k;
    for (k = 0; k < 3; k++) {
        out->n[0][k] = lb->right[k];
        out->n[1][k] = -lb->right[k];
        out->n[2][k] = lb->up[k];
        out->n[3][k] = -lb->up[k];
    }
    out->d[0] = lb->cr - lb->half_m;
    out->d[1] = -(lb->cr + lb->half_m);
    out->d[2] = lb->cu - lb->half_m;
    out->d[3] = -(lb->cu + lb->half_m);
    out->count = 4;
}

int sr_box_outside(const sr_planes_t *pl, const float lo[3], const float hi[3], double margin_m)
{
    int i, k;
    for (i = 0; i < pl->count; i++) {
        double best = 0.0;                       /* n.p at the corner furthest along n */
        for (k = 0; k < 3; k++)
            best += pl->n[i][k] * (pl->n[i][k] >= 0.0 ? (double)hi[k] : (double)lo[k]);
        if (best < pl->d[i] - margin_m)
            return 1;
    }
    return 0;
}

double sr_srgb_to_linear(double c)
{
    if (c <= 0.04045)
        return c / 12.92;
    return pow((c + 0.055) / 1.055, 2.4);
}
