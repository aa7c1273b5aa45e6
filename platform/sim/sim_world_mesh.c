/* sim_world_mesh.c - meshes of the obstacles: primitives (frustum, blob,
 * box, card, cone, quad) and one function per kind.  Every obstacle part is
 * its own batch (object id, material, lethal class). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_world_internal.h"
#include "sim/sim_world_mesh.h"

/* ---- small vector helpers ------------------------------------------------------- */

static void norm3(float v[3])
{
    float L = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (L > 1e-12f) { v[0] /= L; v[1] /= L; v[2] /= L; }
}

static void cross3(const float a[3], const float b[3], float o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Local (u along yaw, v across, z) to world. */
static void local_pt(float x, float y, float cz, float yaw, float u, float v, float z, float p[3])
{
    float c = cosf(yaw), s = sinf(yaw);
    p[0] = x + c * u - s * v;
    p[1] = y + s * u + c * v;
    p[2] = cz + z;
}

static float hash01(uint32_t a, uint32_t b, uint32_t salt) { return (float)(sim_hash2i((int32_t)a, (int32_t)b, salt) >> 8) / 16777216.0f; }

/* ---- primitives -------------------------------------------------------------------- */

/* Frustum from a (radius r0) to b (radius r1).  tex_m: metres per repeat;
 * fixed_v >= 0 puts every vertex at v = fixed_v (a band of a layout). */
static void prim_frustum(mb_t *m, const float a[3], const float b[3], float r0, float r1, int sides, float tex_m, float fixed_v,
                         int cap0, int cap1, float u_off)
{
    float e[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] }, L, p[3], q[3], helper[3] = { 0.0f, 0.0f, 1.0f };
    uint32_t base = m->nv, k;
    L = sqrtf(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    if (L < 1e-6f || sides < 3) return;
    e[0] /= L; e[1] /= L; e[2] /= L;
    if (fabsf(e[2]) > 0.9f) { helper[0] = 1.0f; helper[2] = 0.0f; }
    cross3(helper, e, p);
    norm3(p);
    cross3(e, p, q);
    for (k = 0; k <= (uint32_t)sides; k++) {
        float th = 2.0f * (float)SIM_PI * (float)k / (float)sides, d[3], n[3], pb[3], pt[3], u;
        int c;
        for (c = 0; c < 3; c++) d[c] = cosf(th) * p[c] + sinf(th) * q[c];
        for (c = 0; c < 3; c++) n[c] = d[c] * L + e[c] * (r0 - r1);
        norm3(n);
        for (c = 0; c < 3; c++) { pb[c] = a[c] + d[c] * r0; pt[c] = b[c] + d[c] * r1; }
        u = u_off + th * 0.5f * (r0 + r1) / tex_m;
        mb_vert(m, pb, n, u, fixed_v >= 0.0f ? fixed_v : 0.0f);
        mb_vert(m, pt, n, u, fixed_v >= 0.0f ? fixed_v : L / tex_m);
    }
    for (k = 0; k < (uint32_t)sides; k++) {
        uint32_t b0 = base + 2u * k, t0 = b0 + 1u, b1 = b0 + 2u, t1 = b0 + 3u;
        mb_tri(m, b0, b1, t1);
        mb_tri(m, b0, t1, t0);
    }
    if (cap0 || cap1) {
        int end;
        for (end = 0; end < 2; end++) {
            const float *ctr = end == 0 ? a : b;
            float r = end == 0 ? r0 : r1, n[3];
            uint32_t cv, first;
            int c;
            if ((end == 0 && !cap0) || (end == 1 && !cap1)) continue;
            for (c = 0; c < 3; c++) n[c] = end == 0 ? -e[c] : e[c];
            cv = mb_vert(m, ctr, n, u_off, fixed_v >= 0.0f ? fixed_v : 0.0f);
            first = m->nv;
            for (k = 0; k < (uint32_t)sides; k++) {
                float th = 2.0f * (float)SIM_PI * (float)k / (float)sides, pp[3];
                for (c = 0; c < 3; c++) pp[c] = ctr[c] + r * (cosf(th) * p[c] + sinf(th) * q[c]);
                mb_vert(m, pp, n, u_off + r * cosf(th) / tex_m, fixed_v >= 0.0f ? fixed_v : r * sinf(th) / tex_m);
            }
            for (k = 0; k < (uint32_t)sides; k++) {
                uint32_t v0 = first + k, v1 = first + (k + 1u) % (uint32_t)sides;
                if (end == 0) mb_tri(m, cv, v1, v0);
                else mb_tri(m, cv, v0, v1);
            }
        }
    }
}

/* Perturbation of a unit direction: three crossed 2-D noises. */
static float dir_noise(const float d[3], float f, uint32_t salt)
{
    return (float)((sim_noise_grad2(d[0] * f + 3.1, d[1] * f - 1.7, salt) + sim_noise_grad2(d[1] * f + 7.3, d[2] * f + 2.9, salt + 1u) +
                    sim_noise_grad2(d[2] * f - 5.5, d[0] * f + 4.4, salt + 2u)) * 0.577);
}

/* Lumpy ellipsoid: an icosphere scaled by r, yawed, pushed in and out by
 * noise of relative amplitude perturb. */
static void prim_blob(mb_t *m, const ico_t *ico, const float c[3], const float r[3], float yaw, float perturb, uint32_t salt,
                      float tex_m)
{
    float pos[162][3], nrm[162][3];
    float cy = cosf(yaw), sy = sinf(yaw), req = 0.5f * (r[0] + r[1]);
    uint32_t k, f;
    if (ico->nv > 162) return;
    for (k = 0; k < ico->nv; k++) {
        const float *d = ico->v[k];
        float s = 1.0f + perturb * (0.75f * dir_noise(d, 1.3f, salt) + 0.35f * dir_noise(d, 3.1f, salt + 9u));
        float lx = d[0] * r[0] * s, ly = d[1] * r[1] * s, lz = d[2] * r[2] * s;
        pos[k][0] = c[0] + cy * lx - sy * ly;
        pos[k][1] = c[1] + sy * lx + cy * ly;
        pos[k][2] = c[2] + lz;
        nrm[k][0] = nrm[k][1] = nrm[k][2] = 0.0f;
    }
    for (f = 0; f < ico->nf; f++) {
        const uint32_t *t = ico->f[f];
        float e1[3], e2[3], n[3];
        int q;
        for (q = 0; q < 3; q++) { e1[q] = pos[t[1]][q] - pos[t[0]][q]; e2[q] = pos[t[2]][q] - pos[t[0]][q]; }
        cross3(e1, e2, n);
        for (q = 0; q < 3; q++) { nrm[t[0]][q] += n[q]; nrm[t[1]][q] += n[q]; nrm[t[2]][q] += n[q]; }
    }
    for (k = 0; k < ico->nv; k++) norm3(nrm[k]);
    for (f = 0; f < ico->nf; f++) {
        const uint32_t *t = ico->f[f];
        float th[3], mx = -1e9f, mn = 1e9f;
        uint32_t vi[3];
        int q;
        for (q = 0; q < 3; q++) {
            th[q] = atan2f(pos[t[q]][1] - c[1], pos[t[q]][0] - c[0]);
            mx = fmaxf(mx, th[q]);
            mn = fminf(mn, th[q]);
        }
        /* Unwrap across the seam so no triangle spans the whole texture. */
        if (mx - mn > (float)SIM_PI)
            for (q = 0; q < 3; q++) if (th[q] < 0.0f) th[q] += 2.0f * (float)SIM_PI;
        for (q = 0; q < 3; q++)
            vi[q] = mb_vert(m, pos[t[q]], nrm[t[q]], th[q] * req / tex_m, (pos[t[q]][2] - c[2]) / tex_m);
        mb_tri(m, vi[0], vi[1], vi[2]);
    }
}

/* Unit face normal of the triangle p0 p1 p2 (counter-clockwise from the front). */
static void face_normal(const float p0[3], const float p1[3], const float p2[3], float n[3])
{
    float e1[3], e2[3];
    int q;
    for (q = 0; q < 3; q++) { e1[q] = p1[q] - p0[q]; e2[q] = p2[q] - p0[q]; }
    cross3(e1, e2, n);
    norm3(n);
}

/* Flat triangle p0 p1 p2 (counter-clockwise seen from the front), uv corners. */
static void prim_tri(mb_t *m, const float p0[3], const float p1[3], const float p2[3], const float uv[6])
{
    float n[3];
    uint32_t a, b, c;
    face_normal(p0, p1, p2, n);
    a = mb_vert(m, p0, n, uv[0], uv[1]);
    b = mb_vert(m, p1, n, uv[2], uv[3]);
    c = mb_vert(m, p2, n, uv[4], uv[5]);
    mb_tri(m, a, b, c);
}

/* Quad p0 p1 p2 p3 (counter-clockwise seen from the front) with uv corners. */
static void prim_quad(mb_t *m, const float p0[3], const float p1[3], const float p2[3], const float p3[3], const float uv[8])
{
    float n[3];
    uint32_t a, b, c, d;
    face_normal(p0, p1, p2, n);
    a = mb_vert(m, p0, n, uv[0], uv[1]);
    b = mb_vert(m, p1, n, uv[2], uv[3]);
    c = mb_vert(m, p2, n, uv[4], uv[5]);
    d = mb_vert(m, p3, n, uv[6], uv[7]);
    mb_tri(m, a, b, c);
    mb_tri(m, a, c, d);
}

enum { BOX_WORLD = 0, BOX_LIVERY = 1, BOX_ONCE = 2 };
enum { FACE_XN = 1, FACE_XP = 2, FACE_YN = 4, FACE_YP = 8, FACE_TOP = 16, FACE_BOT = 32, FACE_SIDES = 15 };

/* Box centred at local (cu, cv) of a frame at (x, y, z0), yawed; bottom at
 * z0 + zb, height hz.  BOX_WORLD: uv in metres / tex_m; BOX_LIVERY: u in
 * metres / tex_m, v from v0 to v1 over the height, top at v1; BOX_ONCE: each
 * side face maps the whole texture once. */
static void prim_box(mb_t *m, float x, float y, float z0, float yaw, float cu, float cv, float hu, float hv, float zb, float hz,
                     int faces, int mode, float tex_m, float v0, float v1)
{
    float P[8][3];
    int k;
    static const int side[4][4] = { { 3, 0, 4, 7 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 2, 3, 7, 6 } };   /* -u +u -v +v */
    float len[4] = { 2.0f * hv, 2.0f * hv, 2.0f * hu, 2.0f * hu };
    for (k = 0; k < 8; k++) {
        float u = cu + ((k & 3) == 1 || (k & 3) == 2 ? hu : -hu);
        float v = cv + ((k & 3) >= 2 ? hv : -hv);
        local_pt(x, y, z0, yaw, u, v, zb + (k >= 4 ? hz : 0.0f), P[k]);
    }
    /* Corners 0..3: bottom (-u-v, +u-v, +u+v, -u+v); 4..7 the same on top. */
    for (k = 0; k < 4; k++) {
        float uv[8];
        const int *s = side[k];
        if (!(faces & (1 << k))) continue;
        if (mode == BOX_ONCE) {
            uv[0] = 0.0f; uv[1] = 0.0f; uv[2] = 1.0f; uv[3] = 0.0f; uv[4] = 1.0f; uv[5] = 1.0f; uv[6] = 0.0f; uv[7] = 1.0f;
        } else {
            float a = (k & 1 ? 0.37f : 0.0f) + (k >= 2 ? 0.61f : 0.0f), u1 = a + len[k] / tex_m;
            float vb = mode == BOX_LIVERY ? v0 : (z0 + zb) / tex_m, vt = mode == BOX_LIVERY ? v1 : (z0 + zb + hz) / tex_m;
            uv[0] = a; uv[1] = vb; uv[2] = u1; uv[3] = vb; uv[4] = u1; uv[5] = vt; uv[6] = a; uv[7] = vt;
        }
        prim_quad(m, P[s[0]], P[s[1]], P[s[2]], P[s[3]], uv);
    }
    if (faces & FACE_TOP) {
        float uv[8];
        if (mode == BOX_LIVERY) {
            for (k = 0; k < 4; k++) { uv[2 * k] = (float)(k == 1 || k == 2) * 2.0f * hu / tex_m; uv[2 * k + 1] = v1; }
        } else if (mode == BOX_ONCE) {
            uv[0] = 0.0f; uv[1] = 0.0f; uv[2] = 1.0f; uv[3] = 0.0f; uv[4] = 1.0f; uv[5] = 1.0f; uv[6] = 0.0f; uv[7] = 1.0f;
        } else {
            for (k = 0; k < 4; k++) { uv[2 * k] = P[4 + k][0] / tex_m; uv[2 * k + 1] = P[4 + k][1] / tex_m; }
        }
        prim_quad(m, P[4], P[5], P[6], P[7], uv);
    }
    if (faces & FACE_BOT) {
        float uv[8];
        for (k = 0; k < 4; k++) { uv[2 * k] = P[3 - k][0] / tex_m; uv[2 * k + 1] = P[3 - k][1] / tex_m; }
        if (mode == BOX_LIVERY) for (k = 0; k < 4; k++) uv[2 * k + 1] = v0;
        prim_quad(m, P[3], P[2], P[1], P[0], uv);
    }
}

/* Vertical card, both faces, 2 mm apart so that from either side the face
 * towards the viewer wins the depth test; normals tilted up so a card is
 * lit like the top of a tuft, not like a wall (a renderer that flips
 * normals towards the camera leaves these alone).  v = 0 at the foot, 1 at
 * the top. */
static void prim_card(mb_t *m, float cx, float cy, float z0, float yaw, float width, float height, float tex_m, float u_off)
{
    float c = cosf(yaw), s = sinf(yaw), hw = 0.5f * width;
    float u1 = u_off + width / tex_m;
    int side;
    for (side = 0; side < 2; side++) {
        float sg = side ? 1.0f : -1.0f, n[3] = { -s * sg, c * sg, 0.6f }, ox = -s * sg * 0.001f, oy = c * sg * 0.001f;
        float bl[3] = { cx - c * hw + ox, cy - s * hw + oy, z0 }, br[3] = { cx + c * hw + ox, cy + s * hw + oy, z0 };
        float tl[3] = { bl[0], bl[1], z0 + height }, tr[3] = { br[0], br[1], z0 + height };
        uint32_t a, b, t1, t0;
        norm3(n);
        a = mb_vert(m, bl, n, u_off, 0.0f);
        b = mb_vert(m, br, n, u1, 0.0f);
        t1 = mb_vert(m, tr, n, u1, 1.0f);
        t0 = mb_vert(m, tl, n, u_off, 1.0f);
        if (side == 0) { mb_tri(m, a, b, t1); mb_tri(m, a, t1, t0); }
        else { mb_tri(m, a, t1, b); mb_tri(m, a, t0, t1); }
    }
}

/* prim_card leaning over: the foot line moved by -lean/2 and the top edge
 * by +lean/2 (metres, horizontal), so the card's middle stays on its line. */
static void prim_card_lean(mb_t *m, float cx, float cy, float z0, float yaw, float width, float height, float tex_m, float u_off,
                           float lean_x, float lean_y)
{
    float c = cosf(yaw), s = sinf(yaw), hw = 0.5f * width;
    float u1 = u_off + width / tex_m;
    int side;
    for (side = 0; side < 2; side++) {
        float sg = side ? 1.0f : -1.0f, n[3], ox = -s * sg * 0.001f, oy = c * sg * 0.001f, e1[3], e2[3];
        float bl[3] = { cx - c * hw + ox - 0.5f * lean_x, cy - s * hw + oy - 0.5f * lean_y, z0 };
        float br[3] = { cx + c * hw + ox - 0.5f * lean_x, cy + s * hw + oy - 0.5f * lean_y, z0 };
        float tl[3] = { bl[0] + lean_x, bl[1] + lean_y, z0 + height }, tr[3] = { br[0] + lean_x, br[1] + lean_y, z0 + height };
        uint32_t a, b, t1, t0;
        int q;
        for (q = 0; q < 3; q++) { e1[q] = br[q] - bl[q]; e2[q] = tl[q] - bl[q]; }
        cross3(e1, e2, n);
        norm3(n);
        if (side) { n[0] = -n[0]; n[1] = -n[1]; n[2] = -n[2]; }
        /* Tilted up like prim_card's, towards the side it faces. */
        n[2] = fabsf(n[2]) + 0.6f;
        norm3(n);
        a = mb_vert(m, bl, n, u_off, 0.0f);
        b = mb_vert(m, br, n, u1, 0.0f);
        t1 = mb_vert(m, tr, n, u1, 1.0f);
        t0 = mb_vert(m, tl, n, u_off, 1.0f);
        if (side == 0) { mb_tri(m, a, b, t1); mb_tri(m, a, t1, t0); }
        else { mb_tri(m, a, t1, b); mb_tri(m, a, t0, t1); }
    }
}

/* Cone with a jagged, drooping rim (a conifer's tier). */
static void prim_cone(mb_t *m, const float base[3], float r, float h, int sides, float jag, uint32_t salt, float tex_m)
{
    float rim[24][3], nr[24][3];
    uint32_t k;
    int c;
    if (sides > 23) sides = 23;
    for (k = 0; k <= (uint32_t)sides; k++) {
        uint32_t kk = k % (uint32_t)sides;
        float th = 2.0f * (float)SIM_PI * (float)kk / (float)sides;
        float rr = r * (1.0f + jag * (2.0f * hash01(kk, 1, salt) - 1.0f));
        rim[k][0] = base[0] + rr * cosf(th);
        rim[k][1] = base[1] + rr * sinf(th);
        rim[k][2] = base[2] - 0.15f * r * hash01(kk, 2, salt);
        nr[k][0] = cosf(th) * h; nr[k][1] = sinf(th) * h; nr[k][2] = r;
        norm3(nr[k]);
    }
    for (k = 0; k < (uint32_t)sides; k++) {
        float apex[3] = { base[0], base[1], base[2] + h }, na[3], th0 = 2.0f * (float)SIM_PI * (float)k / (float)sides;
        float th1 = 2.0f * (float)SIM_PI * (float)(k + 1) / (float)sides, slant = sqrtf(r * r + h * h) / tex_m;
        uint32_t a, b, t;
        for (c = 0; c < 3; c++) na[c] = nr[k][c] + nr[k + 1][c];
        norm3(na);
        a = mb_vert(m, rim[k], nr[k], th0 * r / tex_m, 0.0f);
        b = mb_vert(m, rim[k + 1], nr[k + 1], th1 * r / tex_m, 0.0f);
        t = mb_vert(m, apex, na, 0.5f * (th0 + th1) * r / tex_m, slant);
        mb_tri(m, a, b, t);
    }
    {
        float down[3] = { 0.0f, 0.0f, -1.0f };
        uint32_t cv = mb_vert(m, base, down, 0.0f, 0.0f), first = m->nv;
        for (k = 0; k < (uint32_t)sides; k++) mb_vert(m, rim[k], down, rim[k][0] / tex_m, rim[k][1] / tex_m);
        for (k = 0; k < (uint32_t)sides; k++) mb_tri(m, cv, first + (k + 1u) % (uint32_t)sides, first + k);
    }
}

/* ---- obstacles ------------------------------------------------------------------------ */

static void mesh_tree(mb_t *m, const mesh_ctx_t *mc, const sim_obstacle_t *o)
{
    float H = o->size[0], Rc = o->size[1], rt = o->size[2], hb = o->size[3];
    float a[3] = { o->x, o->y, o->z }, b[3] = { o->x, o->y, 0.0f };
    uint32_t salt = (uint32_t)o->seed;
    mb_begin(m, o->id, SIM_MAT_BARK, SIM_CLASS_LETHAL, 1, 0);
    if (o->variant) {
        b[2] = o->z + 0.92f * H;
        prim_frustum(m, a, b, rt * 1.2f, rt * 0.3f, 7, sim_texture_metres(SIM_MAT_BARK), -1.0f, 0, 0, hash01(1, 0, salt));
        mb_end(m);
        mb_begin(m, o->id, SIM_MAT_FOLIAGE, SIM_CLASS_LETHAL, 1, 0);
        {
            int tiers = 4 + (H > 14.0f), i;
            for (i = 0; i < tiers; i++) {
                float f = (float)i / (float)tiers, base[3], r, h;
                base[0] = o->x; base[1] = o->y;
                base[2] = o->z + hb + (H - hb) * f * 0.8f;
                r = Rc * (1.0f - 0.75f * f) * (0.9f + 0.15f * hash01((uint32_t)i, 3, salt));
                h = fminf((H - hb) / (float)tiers * 2.2f, o->z + H - base[2]);
                prim_cone(m, base, r, h, 12, 0.18f, salt + (uint32_t)i, sim_texture_metres(SIM_MAT_FOLIAGE));
            }
        }
        mb_end(m);
    } else {
        tree_blobs_t tb;
        int k;
        tree_canopy(o, &tb);
        b[2] = o->z + fminf(hb + 0.45f * (H - hb), 0.8f * H);
        prim_frustum(m, a, b, rt * 1.25f, rt * 0.6f, 9, sim_texture_metres(SIM_MAT_BARK), -1.0f, 0, 0, hash01(1, 0, salt));
        for (k = 1; k < tb.n; k++) {
            /* A limb from the trunk towards each outer blob. */
            float s0[3] = { o->x, o->y, o->z + hb * 0.9f + 0.3f * (float)k };
            float s1[3] = { o->x + 0.7f * tb.c[k][0], o->y + 0.7f * tb.c[k][1], o->z + tb.c[k][2] };
            prim_frustum(m, s0, s1, rt * 0.45f, rt * 0.2f, 5, sim_texture_metres(SIM_MAT_BARK), -1.0f, 0, 0, 0.0f);
        }
        mb_end(m);
        mb_begin(m, o->id, SIM_MAT_FOLIAGE, SIM_CLASS_LETHAL, 1, 0);
        for (k = 0; k < tb.n; k++) {
            float c[3] = { o->x + tb.c[k][0], o->y + tb.c[k][1], o->z + tb.c[k][2] };
            prim_blob(m, mc->ico1, c, tb.r[k], hash01((uint32_t)k, 5, salt) * 6.28f, 0.26f, salt + 31u * (uint32_t)k,
                      sim_texture_metres(SIM_MAT_FOLIAGE));
        }
        mb_end(m);
    }
}

static void mesh_bush(mb_t *m, const mesh_ctx_t *mc, const sim_obstacle_t *o)
{
    float R = o->size[0], h = o->size[1];
    uint32_t salt = (uint32_t)o->seed;
    int n = 2 + (int)(salt % 3u), k;
    mb_begin(m, o->id, SIM_MAT_FOLIAGE, SIM_CLASS_LETHAL, 1, 0);
    for (k = 0; k < n; k++) {
        float a = hash01((uint32_t)k, 1, salt) * 6.28f, d = k == 0 ? 0.0f : 0.4f * R;
        float c[3] = { o->x + d * cosf(a), o->y + d * sinf(a), o->z + (k == 0 ? 0.45f : 0.35f) * h };
        float r[3] = { (k == 0 ? 0.82f : 0.58f) * R, (k == 0 ? 0.78f : 0.55f) * R, (k == 0 ? 0.56f : 0.42f) * h };
        prim_blob(m, mc->ico1, c, r, a, 0.16f, salt + 17u * (uint32_t)k, sim_texture_metres(SIM_MAT_FOLIAGE));
    }
    mb_end(m);
}

static void mesh_scrub(mb_t *m, const sim_obstacle_t *o)
{
    float R = o->size[0], h = o->size[1], yaw0;
    uint32_t salt = (uint32_t)o->seed;
    int n = 3 + (int)(salt & 1u), k;
    yaw0 = hash01(0, 7, salt) * 3.14f;
    mb_begin(m, o->id, SIM_MAT_SCRUB, SIM_CLASS_LETHAL, 1, 1);
    for (k = 0; k < n; k++) {
        float yaw = yaw0 + (float)SIM_PI * (float)k / (float)n + 0.2f * (hash01((uint32_t)k, 8, salt) - 0.5f);
        float ox = 0.15f * R * (2.0f * hash01((uint32_t)k, 9, salt) - 1.0f), oy = 0.15f * R * (2.0f * hash01((uint32_t)k, 10, salt) - 1.0f);
        float wdt = 2.0f * R * (0.85f + 0.15f * hash01((uint32_t)k, 11, salt)), ht = h * (0.85f + 0.2f * hash01((uint32_t)k, 12, salt));
        /* The scrub texture is one shrub: mapped once across the card. */
        prim_card(m, o->x + ox, o->y + oy, o->z, yaw, wdt, ht, wdt, 0.0f);
    }
    mb_end(m);
}

/* A clump of tall grass: TG_CARDS alpha-tested cards of blades at several
 * depths inside the clump's cylinder (radius r): random yaws, centres up to
 * 0.55 r off the axis, each card cut to stay within 1.1 r of it and leaning
 * outwards by 6-14 degrees (the tuft fans out), so that a ray into the
 * clump passes the gaps of one or two cards before it meets a blade and a
 * matcher's window sees blades of several depths. */
#define TG_CARDS 6
static void mesh_tall_grass(mb_t *m, const sim_world_t *w, const sim_obstacle_t *o)
{
    uint32_t k, salt = (uint32_t)o->seed;
    mb_begin(m, o->id, SIM_MAT_TALL_GRASS, SIM_CLASS_LETHAL, 1, 1);
    for (k = o->first_shape; k < o->first_shape + o->n_shapes; k++) {
        const sim_shape_t *s = &w->shapes[k];
        float yaw0 = hash01(k, 1, salt) * 3.14159f, h = 2.0f * s->half[2], z0 = s->c[2] - s->half[2], r = s->half[0];
        uint32_t q;
        for (q = 0; q < TG_CARDS; q++) {
            float a = hash01(k, 10u + q, salt) * 6.2832f, d = 0.55f * r * sqrtf(hash01(k, 20u + q, salt));
            float yaw = yaw0 + 3.14159f * (float)q / (float)TG_CARDS + 0.35f * (hash01(k, 30u + q, salt) - 0.5f);
            float cx = s->c[0] + d * cosf(a), cy = s->c[1] + d * sinf(a);
            /* Distance from the axis to the card's line, and the half chord
             * of the 1.1 r circle along it. */
            float perp = d * sinf(a - yaw), chord = sqrtf(fmaxf(0.0f, 1.21f * r * r - perp * perp));
            float along = d * cosf(a - yaw), hw = fminf(chord - fabsf(along), r * (0.75f + 0.3f * hash01(k, 40u + q, salt)));
            float hq = h * (0.85f + 0.2f * hash01(k, 50u + q, salt));
            /* Lean away from the axis (either way for a card through it). */
            float sg = fabsf(perp) > 0.05f * r ? (perp > 0.0f ? 1.0f : -1.0f) : (hash01(k, 70u + q, salt) < 0.5f ? -1.0f : 1.0f);
            float lean = sg * hq * (0.1f + 0.15f * hash01(k, 80u + q, salt));
            if (hw < 0.25f * r) hw = 0.25f * r;
            prim_card_lean(m, cx, cy, z0, yaw, 2.0f * hw, hq, sim_texture_metres(SIM_MAT_TALL_GRASS), hash01(k, 60u + q, salt),
                           -sinf(yaw) * lean, cosf(yaw) * lean);
        }
    }
    mb_end(m);
}

static void mesh_rock(mb_t *m, const mesh_ctx_t *mc, const sim_obstacle_t *o)
{
    float r = o->size[0], hz = 0.5f * (o->size[1] + 0.4f * r) * 1.05f;
    uint32_t salt = (uint32_t)o->seed;
    float c[3] = { o->x, o->y, o->z + 0.95f * hz }, rr[3] = { r, r * (0.7f + 0.3f * hash01(0, 1, salt)), hz };
    mb_begin(m, o->id, SIM_MAT_ROCK, SIM_CLASS_LETHAL, 1, 0);
    prim_blob(m, r > 0.5f ? mc->ico2 : mc->ico1, c, rr, o->yaw, 0.16f, salt, sim_texture_metres(SIM_MAT_ROCK));
    mb_end(m);
}

static void mesh_log(mb_t *m, const sim_world_t *w, const sim_obstacle_t *o)
{
    float L = o->size[0], r = o->size[1], c = cosf(o->yaw), s = sinf(o->yaw);
    float a[3] = { o->x - 0.5f * L * c, o->y - 0.5f * L * s, 0.0f }, b[3] = { o->x + 0.5f * L * c, o->y + 0.5f * L * s, 0.0f };
    a[2] = sim_world_height(w, a[0], a[1]) + 0.75f * r;
    b[2] = sim_world_height(w, b[0], b[1]) + 0.75f * r;
    mb_begin(m, o->id, SIM_MAT_LOG_WOOD, SIM_CLASS_LETHAL, 1, 0);
    prim_frustum(m, a, b, r, 0.9f * r, 10, sim_texture_metres(SIM_MAT_LOG_WOOD), -1.0f, 1, 1, 0.0f);
    mb_end(m);
}

static void mesh_building(mb_t *m, const sim_obstacle_t *o)
{
    float L = o->size[0], W = o->size[1], H = o->size[2], roof = o->size[3], hu = 0.5f * L, hv = 0.5f * W;
    float zf = 0.3f, ze = zf + H, ov = 0.3f;    /* floor above the base, eave, overhang */
    uint32_t salt = (uint32_t)o->seed;
    int nwin = (int)((L - 2.0f) / 3.0f), rows = H > 5.2f ? 2 : 1, door = nwin > 0 ? (int)(salt % (uint32_t)nwin) : -1;
    int k, side, row;
    mb_begin(m, o->id, SIM_MAT_BRICK, SIM_CLASS_LETHAL, 1, 0);
    prim_box(m, o->x, o->y, o->z, o->yaw, 0.0f, 0.0f, hu, hv, 0.0f, ze, FACE_SIDES, BOX_WORLD, sim_texture_metres(SIM_MAT_BRICK), 0, 0);
    if (roof > 0.0f) {
        float p0[3], p1[3], p2[3], uv[8] = { 0.0f, 0.0f, W / 1.0f, 0.0f, 0.5f * W, roof, 0.0f, 0.0f };
        for (side = 0; side < 2; side++) {
            float u = side ? hu : -hu, sg = side ? 1.0f : -1.0f;
            local_pt(o->x, o->y, o->z, o->yaw, u, -hv * sg, ze, p0);
            local_pt(o->x, o->y, o->z, o->yaw, u, hv * sg, ze, p1);
            local_pt(o->x, o->y, o->z, o->yaw, u, 0.0f, ze + roof, p2);
            prim_tri(m, p0, p1, p2, uv);
        }
    }
    mb_end(m);
    mb_begin(m, o->id, SIM_MAT_FENCE_WOOD, SIM_CLASS_LETHAL, 1, 0);
    if (roof > 0.0f) {
        for (side = 0; side < 2; side++) {
            float sg = side ? 1.0f : -1.0f, p[4][3], slope = sqrtf(roof * roof + hv * hv) + ov;
            float uv[8] = { 0.0f, 0.0f, (L + 2.0f * ov), 0.0f, (L + 2.0f * ov), slope, 0.0f, slope };
            local_pt(o->x, o->y, o->z, o->yaw, -sg * (hu + ov), -sg * (hv + ov), ze - ov * roof / hv, p[0]);
            local_pt(o->x, o->y, o->z, o->yaw, sg * (hu + ov), -sg * (hv + ov), ze - ov * roof / hv, p[1]);
            local_pt(o->x, o->y, o->z, o->yaw, sg * (hu + ov), 0.0f, ze + roof, p[2]);
            local_pt(o->x, o->y, o->z, o->yaw, -sg * (hu + ov), 0.0f, ze + roof, p[3]);
            prim_quad(m, p[0], p[1], p[2], p[3], uv);
        }
    } else {
        prim_box(m, o->x, o->y, o->z, o->yaw, 0.0f, 0.0f, hu + 0.05f, hv + 0.05f, ze, 0.25f, FACE_SIDES | FACE_TOP, BOX_WORLD,
                 sim_texture_metres(SIM_MAT_FENCE_WOOD), 0, 0);
    }
    if (door >= 0) {
        float uc = -hu + 1.0f + 3.0f * ((float)door + 0.5f) + 0.5f * ((L - 2.0f) - 3.0f * (float)nwin), p[4][3];
        float uv[8] = { 0.0f, 0.0f, 1.0f, 0.0f, 1.0f, 2.1f, 0.0f, 2.1f };
        local_pt(o->x, o->y, o->z, o->yaw, uc - 0.5f, -hv - 0.03f, zf, p[0]);
        local_pt(o->x, o->y, o->z, o->yaw, uc + 0.5f, -hv - 0.03f, zf, p[1]);
        local_pt(o->x, o->y, o->z, o->yaw, uc + 0.5f, -hv - 0.03f, zf + 2.1f, p[2]);
        local_pt(o->x, o->y, o->z, o->yaw, uc - 0.5f, -hv - 0.03f, zf + 2.1f, p[3]);
        prim_quad(m, p[0], p[1], p[2], p[3], uv);
    }
    mb_end(m);
    mb_begin(m, o->id, SIM_MAT_GLASS, SIM_CLASS_LETHAL, 1, 0);
    for (side = 0; side < 2; side++)
        for (row = 0; row < rows; row++)
            for (k = 0; k < nwin; k++) {
                float sg = side ? 1.0f : -1.0f, uc, z0 = zf + 1.0f + 3.0f * (float)row, p[4][3];
                float uv[8] = { 0.0f, 0.0f, 1.0f, 0.0f, 1.0f, 1.0f, 0.0f, 1.0f };
                if (side == 0 && row == 0 && k == door) continue;
                uc = -hu + 1.0f + 3.0f * ((float)k + 0.5f) + 0.5f * ((L - 2.0f) - 3.0f * (float)nwin);
                /* Counter-clockwise seen from outside the wall at v = sg * hv. */
                local_pt(o->x, o->y, o->z, o->yaw, uc + 0.6f * sg, sg * (hv + 0.03f), z0, p[0]);
                local_pt(o->x, o->y, o->z, o->yaw, uc - 0.6f * sg, sg * (hv + 0.03f), z0, p[1]);
                local_pt(o->x, o->y, o->z, o->yaw, uc - 0.6f * sg, sg * (hv + 0.03f), z0 + 1.3f, p[2]);
                local_pt(o->x, o->y, o->z, o->yaw, uc + 0.6f * sg, sg * (hv + 0.03f), z0 + 1.3f, p[3]);
                prim_quad(m, p[0], p[1], p[2], p[3], uv);
            }
    mb_end(m);
}

static void mesh_vehicle(mb_t *m, const sim_obstacle_t *o)
{
    float L = o->size[0], W = o->size[1], H = o->size[2], hu = 0.5f * L, hv = 0.5f * W;
    int van = o->variant != 0, k;
    float rw = van ? 0.38f : 0.32f, zb = 0.22f, body = van ? 0.62f * H : 0.5f * H;
    float cab_u = van ? 0.05f * L : -0.08f * L, cab_l = van ? 0.46f * L : 0.27f * L, cab_w = hv - 0.08f;
    float tex = sim_texture_metres(SIM_MAT_CAR_PAINT);
    mb_begin(m, o->id, SIM_MAT_CAR_PAINT, SIM_CLASS_LETHAL, 1, 0);
    prim_box(m, o->x, o->y, o->z, o->yaw, 0.0f, 0.0f, hu, hv, zb, body, FACE_SIDES | FACE_TOP | FACE_BOT, BOX_LIVERY, tex, 0.19f, 1.0f);
    /* Cabin roof (the glass sides are the next batch). */
    prim_box(m, o->x, o->y, o->z, o->yaw, cab_u, 0.0f, cab_l, cab_w, H - 0.04f, 0.04f, FACE_TOP | FACE_SIDES, BOX_LIVERY, tex, 0.9f, 0.95f);
    for (k = 0; k < 4; k++) {
        float su = k & 1 ? 1.0f : -1.0f, sv = k & 2 ? 1.0f : -1.0f, a[3], b[3];
        local_pt(o->x, o->y, o->z, o->yaw, su * (hu - 0.85f), sv * (hv - 0.24f), rw, a);
        local_pt(o->x, o->y, o->z, o->yaw, su * (hu - 0.85f), sv * (hv - 0.01f), rw, b);
        prim_frustum(m, a, b, rw, rw, 10, tex, 0.07f, 0, 1, 0.0f);
    }
    mb_end(m);
    mb_begin(m, o->id, SIM_MAT_GLASS, SIM_CLASS_LETHAL, 1, 0);
    prim_box(m, o->x, o->y, o->z, o->yaw, cab_u, 0.0f, cab_l, cab_w, zb + body, H - 0.04f - zb - body, FACE_SIDES, BOX_ONCE, 1.0f, 0, 0);
    mb_end(m);
}

static void mesh_fence(mb_t *m, const sim_world_t *w, const sim_obstacle_t *o)
{
    float ph = o->size[0];
    uint32_t k;
    mb_begin(m, o->id, SIM_MAT_FENCE_WOOD, SIM_CLASS_LETHAL, 1, 0);
    for (k = o->first_shape; k < o->first_shape + o->n_shapes; k++) {
        const sim_shape_t *s = &w->shapes[k];
        float c = cosf(s->yaw), sn = sinf(s->yaw), hl = s->half[0] - 0.06f;
        float p[2][3], g[2];
        int e, last = 1;
        if (k + 1 < o->first_shape + o->n_shapes) {
            const sim_shape_t *nx = &w->shapes[k + 1];
            float ex = s->c[0] + c * hl, ey = s->c[1] + sn * hl;
            float sx = nx->c[0] - cosf(nx->yaw) * (nx->half[0] - 0.06f), sy = nx->c[1] - sinf(nx->yaw) * (nx->half[0] - 0.06f);
            last = hypotf(ex - sx, ey - sy) > 0.05f;
        }
        for (e = 0; e < 2; e++) {
            float sg = e ? 1.0f : -1.0f;
            p[e][0] = s->c[0] + sg * c * hl;
            p[e][1] = s->c[1] + sg * sn * hl;
            g[e] = sim_world_height(w, p[e][0], p[e][1]);
            if (e == 0 || last)
                prim_box(m, p[e][0], p[e][1], g[e], s->yaw, 0.0f, 0.0f, 0.05f, 0.05f, -0.15f, ph + 0.15f, FACE_SIDES | FACE_TOP, BOX_WORLD,
                         sim_texture_metres(SIM_MAT_FENCE_WOOD), 0, 0);
        }
        for (e = 0; e < 2; e++) {
            float f = e ? 0.85f : 0.45f;
            float a[3] = { p[0][0], p[0][1], g[0] + f * ph }, b[3] = { p[1][0], p[1][1], g[1] + f * ph };
            prim_frustum(m, a, b, 0.045f, 0.045f, 4, sim_texture_metres(SIM_MAT_FENCE_WOOD), -1.0f, 0, 0, 0.0f);
        }
    }
    mb_end(m);
}

void mesh_obstacle(mb_t *m, const mesh_ctx_t *mc, const sim_world_t *w, const sim_obstacle_t *o)
{
    switch (o->kind) {
    case SIM_OBJ_TREE: mesh_tree(m, mc, o); break;
    case SIM_OBJ_BUSH: mesh_bush(m, mc, o); break;
    case SIM_OBJ_SCRUB: mesh_scrub(m, o); break;
    case SIM_OBJ_TALL_GRASS: mesh_tall_grass(m, w, o); break;
    case SIM_OBJ_ROCK: mesh_rock(m, mc, o); break;
    case SIM_OBJ_LOG: mesh_log(m, w, o); break;
    case SIM_OBJ_BUILDING: mesh_building(m, o); break;
    case SIM_OBJ_VEHICLE: mesh_vehicle(m, o); break;
    case SIM_OBJ_FENCE: mesh_fence(m, w, o); break;
    default: break;
    }
}
