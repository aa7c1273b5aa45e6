/* pyramid.c - the long-range pyramid; see pyramid.h. */
#include "pyramid.h"

#include <math.h>
#include <string.h>

#include "bands.h"
#include "lrv_assert.h"
#include "k_warp_affine_u8.h"
#include "k_yuv_u8.h"

/* Row k is band k of bands.h (camera depth, m; subsampling s_k). */
_Static_assert(PYR_ROWS == BAND_COUNT, "one pyramid row per band");

float pyr_band_scale(int k)
{
    return (k >= 0 && k < PYR_ROWS) ? band_table[k].sub : 0.0f;
}

float pyr_band_near_m(int k)
{
    return (k >= 0 && k < PYR_ROWS) ? band_table[k].near_m : 0.0f;
}

float pyr_band_far_m(int k)
{
    return (k >= 0 && k < PYR_ROWS) ? band_table[k].far_m : 0.0f;
}

static int finite_d(double x)
{
    return isfinite(x);
}

static double abs_d(double x)
{
    return x < 0.0 ? -x : x;
}

/* floor and ceil with comparisons and casts only, saturated to +-2^30 (a
 * NaN gives -2^30) before the cast, which C leaves undefined out of range */
#define PYR_INT_LIM 1073741824.0
static int32_t floor_i(double x)
{
    if (!(x > -PYR_INT_LIM)) return -(int32_t)PYR_INT_LIM;
    if (!(x < PYR_INT_LIM)) return (int32_t)PYR_INT_LIM;
    int32_t r = (int32_t)x;
    if ((double)r > x) r--;
    return r;
}

static int32_t ceil_i(double x)
{
    if (!(x > -PYR_INT_LIM)) return -(int32_t)PYR_INT_LIM;
    if (!(x < PYR_INT_LIM)) return (int32_t)PYR_INT_LIM;
    int32_t r = (int32_t)x;
    if ((double)r < x) r++;
    return r;
}

void pyr_cfg_default(pyr_cfg_t *cfg)
{
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    cfg->cam.width = 512;
    cfg->cam.height = 384;
    cfg->far_m = 200.0f;
    cfg->min_support = 0.5f;
    cfg->cnorm_sigma = K_CONTRAST_NORM_SIGMA;
    cfg->period_ns = INT64_C(500000000);
}

const char *pyr_cfg_check(const pyr_cfg_t *c)
{
    int i, j;
    if (!c) return "cfg is NULL";
    if (c->cam.width < PYR_MIN_IMG_W || c->cam.width > PYR_MAX_IMG_W || c->cam.height < PYR_MIN_IMG_H ||
        c->cam.height > PYR_MAX_IMG_H)
        return "cam.width/height outside 128..2048 x 96..2048";
    if (!(c->cam.fx > 1.0f && c->cam.fx < 1e5f && c->cam.fy > 1.0f && c->cam.fy < 1e5f))
        return "cam.fx/fy outside (1, 1e5)";
    if (!(c->cam.cx > -1e5f && c->cam.cx < 1e5f && c->cam.cy > -1e5f && c->cam.cy < 1e5f))
        return "cam.cx/cy not finite";
    for (i = 0; i < 3; i++)
        if (!(c->cam.t_body_cam[i] > -30.0f && c->cam.t_body_cam[i] < 30.0f))
            return "cam.t_body_cam outside +-30 m";
    /* R^T R = I within 1e-3 and det > 0 */
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            const float *R = c->cam.R_body_cam;
            double dot = (double)R[i] * R[j] + (double)R[3 + i] * R[3 + j] + (double)R[6 + i] * R[6 + j];
            double want = i == j ? 1.0 : 0.0;
            if (!(abs_d(dot - want) <= 1e-3)) return "cam.R_body_cam is not a rotation";
        }
    }
    {
        const float *R = c->cam.R_body_cam;
        double det = (double)R[0] * ((double)R[4] * R[8] - (double)R[5] * R[7]) -
                     (double)R[1] * ((double)R[3] * R[8] - (double)R[5] * R[6]) +
                     (double)R[2] * ((double)R[3] * R[7] - (double)R[4] * R[6]);
        if (!(det > 0.0)) return "cam.R_body_cam is a reflection";
    }
    if (!(c->far_m >= 10.0f && c->far_m <= 10000.0f)) return "far_m outside 10..10000";
    if (!(c->min_support >= 0.0f && c->min_support <= 1.0f)) return "min_support outside 0..1";
    if (!(c->cnorm_sigma >= 0.25f && c->cnorm_sigma <= 64.0f)) return "cnorm_sigma outside 0.25..64";
    if (c->period_ns < 0) return "period_ns negative";
    return NULL;
}

lrv_status_t pyr_init(pyr_state_t *s, const pyr_cfg_t *cfg)
{
    lrv_status_t st;
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (pyr_cfg_check(cfg)) return LRV_ERR_RANGE;
    st = k_contrast_norm_params_init(&s->cn, cfg->cnorm_sigma);
    if (st != LRV_OK) return st;
    st = k_ctx_init(&s->cn_ctx, s->cn_scratch, sizeof s->cn_scratch);
    if (st != LRV_OK) return st;
    s->cfg = *cfg;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    s->ready = 1;
    return LRV_OK;
}

/* ---- per-frame geometry ------------------------------------------------------ */

typedef struct {
    double R[9], t[3];          /* camera -> body */
    double n[3], d;             /* unit body plane */
    double m[3], e;             /* camera-frame plane: m . q + e = 0 */
    double fx, fy, cx, cy;
    double W, H;                /* image size */
    double cos_t, sin_t;        /* direction of constant-depth lines */
    double foot[3];             /* the camera's foot on the plane (body) */
    double far_m;
} geom_t;

/* v (pixel-edge) of the depth line 1/Z = inv_z at pixel-edge u */
static double line_v(const geom_t *g, double inv_z, double u)
{
    return g->cy + 0.5 + g->fy * (-g->e * inv_z - g->m[2] - g->m[0] * (u - 0.5 - g->cx) / g->fx) / g->m[1];
}

static lrv_status_t geom_setup(geom_t *g, const pyr_cfg_t *cfg, const k_plane_t *pl)
{
    double nn, inv, a, b, len;
    int i;
    for (i = 0; i < 9; i++) g->R[i] = cfg->cam.R_body_cam[i];
    for (i = 0; i < 3; i++) g->t[i] = cfg->cam.t_body_cam[i];
    g->fx = cfg->cam.fx;
    g->fy = cfg->cam.fy;
    g->cx = cfg->cam.cx;
    g->cy = cfg->cam.cy;
    g->W = cfg->cam.width;
    g->H = cfg->cam.height;
    g->far_m = cfg->far_m;
    for (i = 0; i < 3; i++) {
        if (!finite_d(pl->n[i])) return LRV_ERR_RANGE;
        g->n[i] = pl->n[i];
    }
    if (!finite_d(pl->d) || abs_d(pl->d) > 100.0) return LRV_ERR_RANGE;
    nn = g->n[0] * g->n[0] + g->n[1] * g->n[1] + g->n[2] * g->n[2];
    if (!(nn >= 0.998 && nn <= 1.002)) return LRV_ERR_RANGE;   /* |n| = 1 within 1e-3 */
    len = sqrt(nn);
    inv = 1.0 / len;
    for (i = 0; i < 3; i++) g->n[i] *= inv;
    g->d = pl->d * inv;
    if (!(g->n[2] >= PYR_MIN_NZ)) return LRV_ERR_RANGE;
    /* camera frame: m = R^T n, e = n . t + d */
    for (i = 0; i < 3; i++) g->m[i] = g->R[i] * g->n[0] + g->R[3 + i] * g->n[1] + g->R[6 + i] * g->n[2];
    g->e = g->n[0] * g->t[0] + g->n[1] * g->t[1] + g->n[2] * g->t[2] + g->d;
    if (!(g->e > PYR_MIN_HEIGHT_M)) return LRV_ERR_RANGE;
    a = g->m[0] / g->fx;
    b = g->m[1] / g->fy;
    if (!(b < 0.0) || abs_d(a) > abs_d(b)) return LRV_ERR_RANGE;
    len = sqrt(a * a + b * b);
    g->cos_t = -b / len;
    g->sin_t = a / len;
    {
        const double vh = line_v(g, 0.0, 0.5 * g->W);
        if (!(vh >= -PYR_HORIZON_MAX_OFF * g->H && vh <= (1.0 + PYR_HORIZON_MAX_OFF) * g->H))
            return LRV_ERR_RANGE;
    }
    for (i = 0; i < 3; i++) g->foot[i] = g->t[i] - g->e * g->n[i];
    return LRV_OK;
}

/* Ground point of the pixel-edge image point (u, v): 0 hit within far_m,
 * 1 hit beyond far_m, 2 miss (out = the far_m point in the ray's plane
 * direction in both latter cases). */
static int ground_point(const geom_t *g, double u, double v, float out[3])
{
    const double rc[3] = { (u - 0.5 - g->cx) / g->fx, (v - 0.5 - g->cy) / g->fy, 1.0 };
    double rb[3], p[3], q[3], den, dist2, hn, len2;
    int i, res = 2;
    for (i = 0; i < 3; i++) rb[i] = g->R[3 * i] * rc[0] + g->R[3 * i + 1] * rc[1] + g->R[3 * i + 2] * rc[2];
    den = g->n[0] * rb[0] + g->n[1] * rb[1] + g->n[2] * rb[2];   /* = m . rc */
    if (den < 0.0) {
        const double z = -g->e / den;
        for (i = 0; i < 3; i++) p[i] = g->t[i] + z * rb[i];
        dist2 = 0.0;
        for (i = 0; i < 3; i++) dist2 += (p[i] - g->foot[i]) * (p[i] - g->foot[i]);
        if (dist2 <= g->far_m * g->far_m) {
            for (i = 0; i < 3; i++) out[i] = (float)p[i];
            return 0;
        }
        res = 1;
    }
    /* the ray's direction projected onto the plane */
    for (i = 0; i < 3; i++) q[i] = rb[i] - den * g->n[i];
    len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    if (!(len2 > 1e-20)) {   /* straight along the normal: cannot happen for a miss; forward */
        q[0] = 1.0 - g->n[0] * g->n[0];
        q[1] = -g->n[0] * g->n[1];
        q[2] = -g->n[0] * g->n[2];
        len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    }
    hn = g->far_m / sqrt(len2);
    for (i = 0; i < 3; i++) out[i] = (float)(g->foot[i] + hn * q[i]);
    return res;
}

/* Length of [x0, x1] for which P0 + x dP lies in [0, W] x [0, H]. */
static double clip_len(double p0u, double p0v, double du, double dv, double x0, double x1, double W, double H)
{
    const double p0[2] = { p0u, p0v }, dp[2] = { du, dv }, hi[2] = { W, H };
    int i;
    for (i = 0; i < 2; i++) {
        if (dp[i] == 0.0) {
            if (p0[i] < 0.0 || p0[i] > hi[i]) return 0.0;
        } else {
            double ta = (0.0 - p0[i]) / dp[i], tb = (hi[i] - p0[i]) / dp[i];
            if (ta > tb) {
                const double tmp = ta;
                ta = tb;
                tb = tmp;
            }
            if (ta > x0) x0 = ta;
            if (tb < x1) x1 = tb;
        }
    }
    return x1 > x0 ? x1 - x0 : 0.0;
}

/* The row's affine map: pyramid (x, y) -> image, A + x/W (B - A) + y/12 (D - A). */
typedef struct {
    double A[2], ex[2], ey[2];   /* per pyramid px along x and along y */
} rowmap_t;

static void map_pt(const rowmap_t *r, double x, double y, double out[2])
{
    out[0] = r->A[0] + x * r->ex[0] + y * r->ey[0];
    out[1] = r->A[1] + x * r->ex[1] + y * r->ey[1];
}

/* Support of pyramid columns [x0, x1] x rows 0..11 (scan lines at y + 0.5). */
static double support(const rowmap_t *r, double x0, double x1, double W, double H)
{
    double sum = 0.0;
    int y;
    for (y = 0; y < PYR_ROW_H; y++) {
        double p[2];
        map_pt(r, 0.0, y + 0.5, p);
        sum += clip_len(p[0], p[1], r->ex[0], r->ex[1], x0, x1, W, H);
    }
    return sum / ((x1 - x0) * PYR_ROW_H);
}

static int16_t clamp_s16(int32_t x)
{
    return (int16_t)(x < -32768 ? -32768 : x > 32767 ? 32767 : x);
}

/* Geometry of row k: corners, width, support; fills rm. */
/* Corners A, B, C, D = E, F, F, E -+ half (sin, -cos) of a row of width
 * pyramid pixels into row->corner and its affine map rm; LRV_ERR_RANGE for
 * a corner farther than PYR_COORD_MAX from the image. */
static lrv_status_t row_corners(const geom_t *g, const double E[2], const double F[2], double half, int width,
                                pyr_row_t *row, rowmap_t *rm)
{
    const double ox = half * g->sin_t, oy = -half * g->cos_t;
    const double c4[4][2] = { { E[0] + ox, E[1] + oy }, { F[0] + ox, F[1] + oy },
                              { F[0] - ox, F[1] - oy }, { E[0] - ox, E[1] - oy } };
    for (int i = 0; i < 4; i++) {
        if (!(c4[i][0] >= -PYR_COORD_MAX && c4[i][0] <= g->W + PYR_COORD_MAX &&
              c4[i][1] >= -PYR_COORD_MAX && c4[i][1] <= g->H + PYR_COORD_MAX))
            return LRV_ERR_RANGE;
        row->corner[i][0] = (float)c4[i][0];
        row->corner[i][1] = (float)c4[i][1];
    }
    rm->A[0] = c4[0][0];
    rm->A[1] = c4[0][1];
    rm->ex[0] = (c4[1][0] - c4[0][0]) / width;
    rm->ex[1] = (c4[1][1] - c4[0][1]) / width;
    rm->ey[0] = (c4[3][0] - c4[0][0]) / PYR_ROW_H;
    rm->ey[1] = (c4[3][1] - c4[0][1]) / PYR_ROW_H;
    return LRV_OK;
}

static lrv_status_t row_geometry(const geom_t *g, int k, pyr_row_t *row, rowmap_t *rm)
{
    const double s = band_table[k].sub;
    const double half = 0.5 * PYR_ROW_H * s;
    double E[2], F[2], len, wk;
    int width;
    double inv_z;
    memset(row, 0, sizeof *row);
    if (k < PYR_ROWS - 1) {
        const double c = sqrt((double)band_table[k].near_m * (double)band_table[k].far_m);
        inv_z = 1.0 / c;
        row->anchor_depth_m = (float)c;
        row->anchor_y = 0.5f * PYR_ROW_H;
        E[0] = 0.0;
        E[1] = line_v(g, inv_z, 0.0);
        F[0] = g->W;
        F[1] = line_v(g, inv_z, g->W);
    } else {
        /* bottom edge on the 112 m line: centre line half a row above it */
        const double dv = half / g->cos_t;
        inv_z = 1.0 / (double)band_table[k].near_m;
        row->anchor_depth_m = band_table[k].near_m;
        row->anchor_y = (float)PYR_ROW_H;
        E[0] = 0.0;
        E[1] = line_v(g, inv_z, 0.0) - dv;
        F[0] = g->W;
        F[1] = line_v(g, inv_z, g->W) - dv;
    }
    len = sqrt((F[0] - E[0]) * (F[0] - E[0]) + (F[1] - E[1]) * (F[1] - E[1]));
    wk = len / s;
    /* round(wk), the range checked before the cast: wider than PYR_MAX_W (or
     * not a number) is cropped below */
    width = (wk >= 0.0 && wk < (double)PYR_MAX_W + 0.5) ? (int)(wk + 0.5) : PYR_MAX_W + 1;
    if (width > PYR_MAX_W) {
        const double Mx = 0.5 * (E[0] + F[0]), My = 0.5 * (E[1] + F[1]), h = 0.5 * PYR_MAX_W * s;
        width = PYR_MAX_W;
        E[0] = Mx - h * g->cos_t;
        E[1] = My - h * g->sin_t;
        F[0] = Mx + h * g->cos_t;
        F[1] = My + h * g->sin_t;
        row->flags |= PYR_ROW_CROPPED;
    }
    if (width < 1) width = 1;
    const lrv_status_t st = row_corners(g, E, F, half, width, row, rm);
    if (st != LRV_OK) return st;
    row->E[0] = (float)E[0];
    row->E[1] = (float)E[1];
    row->F[0] = (float)F[0];
    row->F[1] = (float)F[1];
    row->cos_t = (float)g->cos_t;
    row->sin_t = (float)g->sin_t;
    row->scale = (float)s;
    row->width = (int16_t)width;
    row->support = (float)support(rm, 0.0, (double)width, g->W, g->H);
    return LRV_OK;
}

/* Pixels of row k into out->yuv[k]. */
static lrv_status_t row_pixels(pyr_state_t *s, int k, const rowmap_t *rm, const uint8_t *rgb, pyr_out_t *o)
{
    const int w = o->rows[k].width;
    const int W = s->cfg.cam.width, H = s->cfg.cam.height;
    float corners[3][2];
    double p[2];
    k_warp_affine_params_t wp;
    lrv_status_t st;
    int16_t *out = o->yuv[k];
    int r, x;
    map_pt(rm, 0.0, -PYR_CN_MARGIN, p);
    corners[0][0] = (float)p[0];
    corners[0][1] = (float)p[1];
    map_pt(rm, (double)w, -PYR_CN_MARGIN, p);
    corners[1][0] = (float)p[0];
    corners[1][1] = (float)p[1];
    map_pt(rm, 0.0, PYR_ROW_H + PYR_CN_MARGIN, p);
    corners[2][0] = (float)p[0];
    corners[2][1] = (float)p[1];
    st = k_warp_affine_params_from_corners(&wp, (const float(*)[2])corners, (k_dims_t){ w, PYR_WARP_H });
    if (st != LRV_OK) return st;
    wp.border = K_WARP_AFFINE_BORDER_REPLICATE;
    st = k_warp_affine_u8(&wp, (k_dims_t){ W, H }, rgb, (k_dims_t){ w, PYR_WARP_H }, s->rgb);
    if (st != LRV_OK) return st;
    st = k_yuv_u8((k_dims_t){ w, PYR_WARP_H }, s->rgb, s->y, s->u, s->v);
    if (st != LRV_OK) return st;
    st = k_contrast_norm_u8(&s->cn_ctx, &s->cn, (k_dims_t){ w, PYR_WARP_H }, s->y, s->cn_out);
    if (st != LRV_OK) return st;
    for (r = 0; r < PYR_ROW_H; r++) {
        const size_t src = (size_t)(r + PYR_CN_MARGIN) * (size_t)w;
        int16_t *oy = out + (size_t)r * w;
        int16_t *ou = out + (size_t)(PYR_ROW_H + r) * w;
        int16_t *ov = out + (size_t)(2 * PYR_ROW_H + r) * w;
        memcpy(oy, s->cn_out + src, (size_t)w * sizeof *oy);
        for (x = 0; x < w; x++) {
            ou[x] = (int16_t)(((int)s->u[src + x] - 128) * 4);
            ov[x] = (int16_t)(((int)s->v[src + x] - 128) * 4);
        }
    }
    return LRV_OK;
}

/* Window j of row k: its quad, rectangle, flags and ground points. */
static void make_window(const pyr_state_t *s, const geom_t *g, const rowmap_t *rm, int k, int j, pyr_window_t *wi)
{
    static const double qx[4] = { 0.0, PYR_WIN_W, PYR_WIN_W, 0.0 };
    static const double qy[4] = { 0.0, 0.0, PYR_ROW_H, PYR_ROW_H };
    const double x0 = (double)(PYR_WIN_STEP * j), xc = x0 + 0.5 * PYR_WIN_W;
    double mn[2] = { 1e30, 1e30 }, mx[2] = { -1e30, -1e30 }, p[2];
    int i, res;
    memset(wi, 0, sizeof *wi);
    wi->row = (int8_t)k;
    wi->col = (int16_t)j;
    for (i = 0; i < 4; i++) {
        map_pt(rm, x0 + qx[i], qy[i], p);
        wi->quad[i][0] = (float)p[0];
        wi->quad[i][1] = (float)p[1];
        if (p[0] < mn[0]) mn[0] = p[0];
        if (p[0] > mx[0]) mx[0] = p[0];
        if (p[1] < mn[1]) mn[1] = p[1];
        if (p[1] > mx[1]) mx[1] = p[1];
    }
    /* from the stored floats, so the rectangle holds the quad as stored */
    for (i = 0; i < 4; i++) {
        if (wi->quad[i][0] < mn[0]) mn[0] = wi->quad[i][0];
        if (wi->quad[i][0] > mx[0]) mx[0] = wi->quad[i][0];
        if (wi->quad[i][1] < mn[1]) mn[1] = wi->quad[i][1];
        if (wi->quad[i][1] > mx[1]) mx[1] = wi->quad[i][1];
    }
    {
        const int32_t rx = floor_i(mn[0]), ry = floor_i(mn[1]);
        wi->rect.x = clamp_s16(rx);
        wi->rect.y = clamp_s16(ry);
        wi->rect.w = clamp_s16(ceil_i(mx[0]) - rx);
        wi->rect.h = clamp_s16(ceil_i(mx[1]) - ry);
    }
    if (support(rm, x0, x0 + PYR_WIN_W, g->W, g->H) < s->cfg.min_support) wi->flags |= PYR_WIN_OFF_IMAGE;
    map_pt(rm, xc, PYR_ROW_H, p);
    res = ground_point(g, p[0], p[1], wi->ground);
    if (res == 1) wi->flags |= PYR_WIN_FAR;
    if (res == 2) wi->flags |= PYR_WIN_NO_GROUND;
    map_pt(rm, xc, 0.5 * PYR_ROW_H, p);
    res = ground_point(g, p[0], p[1], wi->centre);
    if (res == 1) wi->flags |= PYR_WIN_CENTRE_FAR;
    if (res == 2) wi->flags |= PYR_WIN_CENTRE_NO_GROUND;
}

/* The rows' geometry, pixels and windows into out, on a checked input. */
static lrv_status_t build(pyr_state_t *s, const pyr_in_t *in, pyr_out_t *out)
{
    geom_t g;
    rowmap_t rm[PYR_ROWS];
    int k, j, nw = 0;
    lrv_status_t st = geom_setup(&g, &s->cfg, &in->plane);
    if (st != LRV_OK) return st;
    out->height_m = (float)g.e;
    out->horizon_v = (float)line_v(&g, 0.0, 0.5 * g.W);
    for (k = 0; k < PYR_ROWS; k++) {
        memset(&out->rows[k], 0, sizeof out->rows[k]);
        st = row_geometry(&g, k, &out->rows[k], &rm[k]);
        if (st != LRV_OK) return st;
    }
    for (k = 0; k < PYR_ROWS; k++) {
        pyr_row_t *row = &out->rows[k];
        const int w = row->width;
        int n = w >= 25 ? (w - 5) / 4 - 4 : 0;
        if (n > PYR_MAX_ROW_WINDOWS) n = PYR_MAX_ROW_WINDOWS;   /* w <= PYR_MAX_W: never */
        if (row->support < s->cfg.min_support) {
            row->flags |= PYR_ROW_OFF_IMAGE;
            out->n_off_image_rows++;
        }
        st = row_pixels(s, k, &rm[k], in->rgb, out);
        if (st != LRV_OK) return st;
        row->first_window = (int16_t)nw;
        row->n_windows = (int16_t)n;
        if (!LRV_ASSERT(&s->tel, nw + n <= PYR_MAX_WINDOWS)) return LRV_ERR_STATE;
        for (j = 0; j < n; j++) make_window(s, &g, &rm[k], k, j, &out->win[nw++]);
    }
    out->n_rows = PYR_ROWS;
    out->n_windows = nw;
    return LRV_OK;
}

lrv_status_t pyr_step(pyr_state_t *s, const pyr_in_t *in, pyr_out_t *out)
{
    if (!out) return LRV_ERR_ARG;
    memset(out, 0, offsetof(pyr_out_t, rows));   /* the header: no rows, no windows */
    if (!s || !in || !in->rgb) return LRV_ERR_ARG;
    out->stamp = in->stamp;
    if (!s->ready) return LRV_ERR_STATE;
    if (in->width != s->cfg.cam.width || in->height != s->cfg.cam.height) return LRV_ERR_SIZE;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    const lrv_status_t st = build(s, in, out);
    if (st != LRV_OK) {
        out->n_rows = 0;
        out->n_windows = 0;
        out->n_off_image_rows = 0;
    }
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return st;
}

lrv_status_t pyr_telemetry(const pyr_state_t *s, lrv_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    *out = s->tel;
    return LRV_OK;
}
