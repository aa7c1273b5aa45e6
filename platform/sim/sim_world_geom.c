/* sim_world_geom.c - 2-D geometry of the world generator: capsule sets,
 * polylines, lane frames and footprint distances. */
#include "sim/sim_world_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- capsule sets ------------------------------------------------------- */

void capset_init(capset_t *s)
{
    int i;
    memset(s, 0, sizeof *s);
    for (i = 0; i < CAPS_NB * CAPS_NB; i++) s->head[i] = -1;
}

void capset_free(capset_t *s)
{
    free(s->c);
    free(s->link_item);
    free(s->link_next);
    capset_init(s);
}

static int bucket_of(float v)
{
    int b = (int)floorf((v - CAPS_ORIGIN_M) / CAPS_BUCKET_M);
    return b < 0 ? 0 : (b >= CAPS_NB ? CAPS_NB - 1 : b);
}

static lrv_status_t link_push(capset_t *s, int bucket, uint32_t item)
{
    if (s->n_link == s->cap_link) {
        uint32_t nc = s->cap_link ? s->cap_link * 2u : 1024u;
        uint32_t *ni = realloc(s->link_item, nc * sizeof *ni);
        int32_t *nn;
        if (!ni) return LRV_ERR_SIZE;
        s->link_item = ni;
        nn = realloc(s->link_next, nc * sizeof *nn);
        if (!nn) return LRV_ERR_SIZE;
        s->link_next = nn;
        s->cap_link = nc;
    }
    s->link_item[s->n_link] = item;
    s->link_next[s->n_link] = s->head[bucket];
    s->head[bucket] = (int32_t)s->n_link;
    s->n_link++;
    return LRV_OK;
}

lrv_status_t capset_add(capset_t *s, float x0, float y0, float x1, float y1, float r)
{
    float pad = r + CAPS_PAD_M;
    int bx0, bx1, by0, by1, bx, by;
    if (s->n == s->cap) {
        uint32_t nc = s->cap ? s->cap * 2u : 256u;
        caps_t *nc_ = realloc(s->c, nc * sizeof *nc_);
        if (!nc_) return LRV_ERR_SIZE;
        s->c = nc_;
        s->cap = nc;
    }
    s->c[s->n] = (caps_t){ x0, y0, x1, y1, r, s->tag };
    bx0 = bucket_of(fminf(x0, x1) - pad); bx1 = bucket_of(fmaxf(x0, x1) + pad);
    by0 = bucket_of(fminf(y0, y1) - pad); by1 = bucket_of(fmaxf(y0, y1) + pad);
    for (by = by0; by <= by1; by++)
        for (bx = bx0; bx <= bx1; bx++) {
            lrv_status_t st = link_push(s, by * CAPS_NB + bx, s->n);
            if (st != LRV_OK) return st;
        }
    s->n++;
    return LRV_OK;
}

lrv_status_t capset_add_polyline(capset_t *s, const float *xy, uint32_t n, float r)
{
    uint32_t i;
    if (n == 1) return capset_add(s, xy[0], xy[1], xy[0], xy[1], r);
    for (i = 0; i + 1 < n; i++) {
        lrv_status_t st = capset_add(s, xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3], r);
        if (st != LRV_OK) return st;
    }
    return LRV_OK;
}

float seg_dist(float px, float py, float ax, float ay, float bx, float by)
{
    float dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy, t = 0.0f, qx, qy;
    if (l2 > 1e-12f) t = clampf(((px - ax) * dx + (py - ay) * dy) / l2, 0.0f, 1.0f);
    qx = ax + t * dx - px;
    qy = ay + t * dy - py;
    return sqrtf(qx * qx + qy * qy);
}

float capset_gap(const capset_t *s, float x, float y)
{
    float best = CAPS_PAD_M;
    int32_t k;
    for (k = s->head[bucket_of(y) * CAPS_NB + bucket_of(x)]; k >= 0; k = s->link_next[k]) {
        const caps_t *c = &s->c[s->link_item[k]];
        float d = seg_dist(x, y, c->x0, c->y0, c->x1, c->y1) - c->r;
        if (d < best) best = d;
    }
    return best;
}

void capset_set_tag(capset_t *s, uint32_t tag) { s->tag = tag; }

float capset_nearest(const capset_t *s, float x, float y, uint32_t *tag)
{
    float best = CAPS_PAD_M;
    int32_t k;
    *tag = UINT32_MAX;
    for (k = s->head[bucket_of(y) * CAPS_NB + bucket_of(x)]; k >= 0; k = s->link_next[k]) {
        const caps_t *c = &s->c[s->link_item[k]];
        float d = seg_dist(x, y, c->x0, c->y0, c->x1, c->y1) - c->r;
        if (d < best) { best = d; *tag = c->tag; }
    }
    return best;
}

int capset_clear(const capset_t *s, float x, float y, float r, float gap)
{
    int32_t k;
    for (k = s->head[bucket_of(y) * CAPS_NB + bucket_of(x)]; k >= 0; k = s->link_next[k]) {
        const caps_t *c = &s->c[s->link_item[k]];
        if (seg_dist(x, y, c->x0, c->y0, c->x1, c->y1) < c->r + r + gap) return 0;
    }
    return 1;
}

/* ---- polylines ---------------------------------------------------------- */

float poly_length(const float *xy, uint32_t n)
{
    float L = 0.0f;
    uint32_t i;
    for (i = 0; i + 1 < n; i++) L += hypotf(xy[2 * i + 2] - xy[2 * i], xy[2 * i + 3] - xy[2 * i + 1]);
    return L;
}

float poly_dist(const float *xy, uint32_t n, float x, float y)
{
    float best = 1e30f;
    uint32_t i;
    if (n == 1) return hypotf(x - xy[0], y - xy[1]);
    for (i = 0; i + 1 < n; i++) {
        float d = seg_dist(x, y, xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3]);
        if (d < best) best = d;
    }
    return best;
}

void poly_at(const float *xy, uint32_t n, float s, float p[2], float t[2])
{
    uint32_t i;
    float acc = 0.0f;
    if (n < 2) { p[0] = xy[0]; p[1] = xy[1]; t[0] = 1.0f; t[1] = 0.0f; return; }
    if (s < 0.0f) s = 0.0f;
    for (i = 0; i + 1 < n; i++) {
        float dx = xy[2 * i + 2] - xy[2 * i], dy = xy[2 * i + 3] - xy[2 * i + 1];
        float L = hypotf(dx, dy);
        if (acc + L >= s || i + 2 == n) {
            float a = L > 1e-9f ? clampf((s - acc) / L, 0.0f, 1.0f) : 0.0f;
            p[0] = xy[2 * i] + a * dx;
            p[1] = xy[2 * i + 1] + a * dy;
            t[0] = L > 1e-9f ? dx / L : 1.0f;
            t[1] = L > 1e-9f ? dy / L : 0.0f;
            return;
        }
        acc += L;
    }
}

/* Dense Catmull-Rom samples, then arc-length resampling. */
lrv_status_t poly_spline(const float *ctrl, uint32_t n, float step, float **out, uint32_t *n_out)
{
    const uint32_t sub = 64;
    uint32_t n_dense, i, k, m, n_res;
    float *dense, *res, L;
    *out = NULL; *n_out = 0;
    if (n < 2 || step <= 0.0f) return LRV_ERR_ARG;
    n_dense = (n - 1) * sub + 1;
    dense = malloc(2u * n_dense * sizeof *dense);
    if (!dense) return LRV_ERR_SIZE;
    for (i = 0; i + 1 < n; i++) {
        const float *p0 = &ctrl[2 * (i > 0 ? i - 1 : 0)], *p1 = &ctrl[2 * i], *p2 = &ctrl[2 * (i + 1)];
        const float *p3 = &ctrl[2 * (i + 2 < n ? i + 2 : n - 1)];
        for (k = 0; k < sub; k++) {
            float t = (float)k / (float)sub, t2 = t * t, t3 = t2 * t;
            for (m = 0; m < 2; m++)
                dense[2 * (i * sub + k) + m] =
                    0.5f * (2.0f * p1[m] + (-p0[m] + p2[m]) * t + (2.0f * p0[m] - 5.0f * p1[m] + 4.0f * p2[m] - p3[m]) * t2 +
                            (-p0[m] + 3.0f * p1[m] - 3.0f * p2[m] + p3[m]) * t3);
        }
    }
    dense[2 * (n_dense - 1)] = ctrl[2 * (n - 1)];
    dense[2 * (n_dense - 1) + 1] = ctrl[2 * (n - 1) + 1];
    L = poly_length(dense, n_dense);
    n_res = (uint32_t)ceilf(L / step) + 1u;
    if (n_res < 2) n_res = 2;
    res = malloc(2u * n_res * sizeof *res);
    if (!res) { free(dense); return LRV_ERR_SIZE; }
    {
        /* Walk the dense polyline once. */
        float ds = L / (float)(n_res - 1), acc = 0.0f, target;
        uint32_t seg = 0;
        res[0] = dense[0]; res[1] = dense[1];
        for (k = 1; k + 1 < n_res; k++) {
            target = ds * (float)k;
            for (;;) {
                float dx = dense[2 * seg + 2] - dense[2 * seg], dy = dense[2 * seg + 3] - dense[2 * seg + 1];
                float sl = hypotf(dx, dy);
                if (acc + sl >= target || seg + 2 >= n_dense) {
                    float a = sl > 1e-9f ? clampf((target - acc) / sl, 0.0f, 1.0f) : 0.0f;
                    res[2 * k] = dense[2 * seg] + a * dx;
                    res[2 * k + 1] = dense[2 * seg + 1] + a * dy;
                    break;
                }
                acc += sl;
                seg++;
            }
        }
        res[2 * (n_res - 1)] = ctrl[2 * (n - 1)];
        res[2 * (n_res - 1) + 1] = ctrl[2 * (n - 1) + 1];
    }
    free(dense);
    *out = res;
    *n_out = n_res;
    return LRV_OK;
}

/* ---- lanes -------------------------------------------------------------- */

void lane_to_world(const lane_t *l, float u, float v, float *x, float *y)
{
    float vv = l->mirror * (v + l->v0);
    *x = l->c * u - l->s * vv;
    *y = l->s * u + l->c * vv;
}

void lane_poly_to_world(const lane_t *l, float *uv, uint32_t n)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        float x, y;
        lane_to_world(l, uv[2 * i], uv[2 * i + 1], &x, &y);
        uv[2 * i] = x;
        uv[2 * i + 1] = y;
    }
}

/* ---- footprint distances ------------------------------------------------ */

static void rect_corners(float x, float y, float yaw, float hl, float hw, float p[4][2])
{
    float c = cosf(yaw), s = sinf(yaw);
    static const float sx[4] = { 1.0f, -1.0f, -1.0f, 1.0f }, sy[4] = { 1.0f, 1.0f, -1.0f, -1.0f };
    int k;
    for (k = 0; k < 4; k++) {
        float a = sx[k] * hl, b = sy[k] * hw;
        p[k][0] = x + c * a - s * b;
        p[k][1] = y + s * a + c * b;
    }
}

/* 1 when the projections of a and b on axis (ax, ay) are disjoint. */
static int separated(const float a[4][2], const float b[4][2], float ax, float ay)
{
    float amin = 1e30f, amax = -1e30f, bmin = 1e30f, bmax = -1e30f;
    int k;
    for (k = 0; k < 4; k++) {
        float pa = a[k][0] * ax + a[k][1] * ay, pb = b[k][0] * ax + b[k][1] * ay;
        amin = fminf(amin, pa); amax = fmaxf(amax, pa);
        bmin = fminf(bmin, pb); bmax = fmaxf(bmax, pb);
    }
    return amax < bmin || bmax < amin;
}

float rect_shape_dist(float x, float y, float yaw, float hl, float hw, const sim_shape_t *s)
{
    if (s->kind == SIM_SHAPE_CYLINDER) {
        float c = cosf(yaw), sn = sinf(yaw);
        float dx = s->c[0] - x, dy = s->c[1] - y;
        float lx = fabsf(c * dx + sn * dy) - hl, ly = fabsf(-sn * dx + c * dy) - hw;
        float qx = lx > 0.0f ? lx : 0.0f, qy = ly > 0.0f ? ly : 0.0f;
        float d = sqrtf(qx * qx + qy * qy) - s->half[0];
        return d > 0.0f ? d : 0.0f;
    } else {
        float a[4][2], b[4][2], best = 1e30f;
        int i, j, sep = 0;
        rect_corners(x, y, yaw, hl, hw, a);
        rect_corners(s->c[0], s->c[1], s->yaw, s->half[0], s->half[1], b);
        sep = separated(a, b, cosf(yaw), sinf(yaw)) || separated(a, b, -sinf(yaw), cosf(yaw)) ||
              separated(a, b, cosf(s->yaw), sinf(s->yaw)) || separated(a, b, -sinf(s->yaw), cosf(s->yaw));
        if (!sep) return 0.0f;
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) {
                int j2 = (j + 1) & 3;
                best = fminf(best, seg_dist(a[i][0], a[i][1], b[j][0], b[j][1], b[j2][0], b[j2][1]));
                best = fminf(best, seg_dist(b[i][0], b[i][1], a[j][0], a[j][1], a[j2][0], a[j2][1]));
            }
        return best;
    }
}
