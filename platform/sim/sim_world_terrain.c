/* sim_world_terrain.c - the height field (facets, creases, fBm), grading of
 * routes and roads, pads under buildings, and the ground materials. */
#include "sim/sim_world_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- analytic terrain ---------------------------------------------------- */

#define MAX_HINGES 8

typedef struct {
    double nx, ny, b, a, w;     /* crease line n.p = b, slope change a, width w */
} hinge_t;

typedef struct {
    double gx, gy;
    int n;
    hinge_t h[MAX_HINGES];
    uint32_t salt;
} terrain_def_t;

static void terrain_def(const sim_world_t *w, terrain_def_t *d)
{
    const sim_biome_params_t *bp = sim_biome_params(w->biome);
    sim_rng_t r;
    double a, m;
    int k;
    sim_rng_seed(&r, w->seed, 0x7e77a1full + (uint64_t)w->biome);
    a = sim_rng_range(&r, 0.0, 2.0 * SIM_PI);
    m = bp->base_slope * sim_rng_range(&r, 0.3, 1.0);
    d->gx = m * cos(a);
    d->gy = m * sin(a);
    d->n = bp->hinges < MAX_HINGES ? bp->hinges : MAX_HINGES;
    for (k = 0; k < d->n; k++) {
        hinge_t *h = &d->h[k];
        double th = sim_rng_range(&r, 0.0, 2.0 * SIM_PI);
        h->nx = cos(th);
        h->ny = sin(th);
        h->b = sim_rng_range(&r, -130.0, 130.0);
        h->a = bp->hinge_slope * sim_rng_range(&r, 0.4, 1.0) * (sim_rng_unit(&r) < 0.5 ? -1.0 : 1.0);
        h->w = sim_rng_range(&r, 4.0, 14.0);
    }
    d->salt = (uint32_t)sim_rng_u64(&r);
}

static double softplus(double t, double w)
{
    double u = t / w;
    if (u > 30.0) return t;
    if (u < -30.0) return 0.0;
    return w * log1p(exp(u));
}

static double terrain_eval(const sim_world_t *w, const terrain_def_t *d, double x, double y)
{
    const sim_biome_params_t *bp = sim_biome_params(w->biome);
    /* Facets and creases use coordinates clamped near the world so the skirt
     * does not climb without bound; the noise runs on. */
    double cx = clampd(x, -175.0, 175.0), cy = clampd(y, -175.0, 175.0);
    double h = d->gx * cx + d->gy * cy, broad;
    double far = sqrt(x * x + y * y) - 180.0;
    int k;
    for (k = 0; k < d->n; k++) {
        const hinge_t *hg = &d->h[k];
        h += hg->a * softplus(hg->nx * cx + hg->ny * cy - hg->b, hg->w);
    }
    broad = sim_noise_fbm2(x / bp->relief_wl_m, y / bp->relief_wl_m, 4, 2.0, 0.5, d->salt);
    if (bp->ridged > 0.0f)
        broad = (1.0 - bp->ridged) * broad +
                bp->ridged * (2.0 * sim_noise_ridged2(x / bp->relief_wl_m, y / bp->relief_wl_m, 3, 0.5, d->salt + 7u) - 1.0);
    h += bp->relief_m * 1.6 * broad;
    h += bp->undul_m * 1.6 * sim_noise_fbm2(x / bp->undul_wl_m, y / bp->undul_wl_m, 3, 2.0, 0.5, d->salt + 101u);
    h += bp->bump_m * 1.6 * sim_noise_fbm2(x / bp->bump_wl_m, y / bp->bump_wl_m, 2, 2.0, 0.5, d->salt + 202u);
    if (far > 0.0) {
        /* Distant hills on the skirt, rising with distance to make a horizon. */
        double t = far / 600.0, amp = 12.0 + 25.0 * (t > 1.0 ? 1.0 : t);
        double hills = sim_noise_fbm2(x / 500.0, y / 500.0, 3, 2.0, 0.5, d->salt + 303u);
        double wt = t > 1.0 ? 1.0 : t * t * (3.0 - 2.0 * t);
        h += wt * amp * (hills + 0.4);
    }
    return h;
}

double terrain_base_height(const sim_world_t *w, double x, double y)
{
    terrain_def_t d;
    terrain_def(w, &d);
    return terrain_eval(w, &d, x, y);
}

lrv_status_t gen_terrain_heights(sim_gen_t *g)
{
    sim_world_t *w = g->w;
    terrain_def_t d;
    int i, j;
    w->height = malloc(sizeof(float) * SIM_WORLD_VERTS * SIM_WORLD_VERTS);
    w->diag = calloc((size_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS, 1);
    w->tri_mat = calloc((size_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS * 2u, 1);
    if (!w->height || !w->diag || !w->tri_mat) return LRV_ERR_SIZE;
    terrain_def(w, &d);
    for (j = 0; j < SIM_WORLD_VERTS; j++)
        for (i = 0; i < SIM_WORLD_VERTS; i++)
            w->height[vidx(i, j)] =
                (float)terrain_eval(w, &d, -SIM_WORLD_HALF_M + (double)i * SIM_WORLD_CELL_M,
                                    -SIM_WORLD_HALF_M + (double)j * SIM_WORLD_CELL_M);
    return LRV_OK;
}

/* Bilinear height of the vertex grid (used while the diagonals are not yet
 * chosen). */
static float grid_bilinear(const sim_world_t *w, float x, float y)
{
    float fx = clampf((x + SIM_WORLD_HALF_M) / SIM_WORLD_CELL_M, 0.0f, (float)SIM_WORLD_CELLS - 1e-3f);
    float fy = clampf((y + SIM_WORLD_HALF_M) / SIM_WORLD_CELL_M, 0.0f, (float)SIM_WORLD_CELLS - 1e-3f);
    int i = (int)fx, j = (int)fy;
    float tx = fx - (float)i, ty = fy - (float)j;
    float a = w->height[vidx(i, j)] * (1.0f - tx) + w->height[vidx(i + 1, j)] * tx;
    float b = w->height[vidx(i, j + 1)] * (1.0f - tx) + w->height[vidx(i + 1, j + 1)] * tx;
    return a * (1.0f - ty) + b * ty;
}

/* ---- grading ------------------------------------------------------------- */

/* Levels a band along a polyline: across the band the ground is level, along
 * it the profile is the smoothed terrain, cut where needed so that it never
 * climbs faster than max_slope. */
static void grade_polyline(sim_world_t *w, const float *xy, uint32_t n, float flat_r, float blend_r,
                           float window_m, float max_slope, float *best_d, float *best_s)
{
    float *prof, *tmp;
    uint32_t i, k;
    int iv, jv;
    float reach = flat_r + blend_r;
    if (n < 2) return;
    prof = malloc(sizeof(float) * n);
    tmp = malloc(sizeof(float) * n);
    if (!prof || !tmp) { free(prof); free(tmp); return; }
    for (i = 0; i < n; i++) {
        /* Mean across the band at this point. */
        float tx, ty, nx, ny, s = 0.0f;
        uint32_t a = i > 0 ? i - 1 : 0, b = i + 1 < n ? i + 1 : n - 1;
        int q;
        tx = xy[2 * b] - xy[2 * a]; ty = xy[2 * b + 1] - xy[2 * a + 1];
        {
            float L = hypotf(tx, ty);
            if (L < 1e-6f) L = 1.0f;
            nx = -ty / L; ny = tx / L;
        }
        for (q = -2; q <= 2; q++)
            s += grid_bilinear(w, xy[2 * i] + nx * flat_r * 0.5f * (float)q, xy[2 * i + 1] + ny * flat_r * 0.5f * (float)q);
        prof[i] = s / 5.0f;
    }
    /* Moving average (spacing is about 1 m, so points ~ metres). */
    {
        int half = (int)(window_m + 0.5f);
        for (i = 0; i < n; i++) {
            float s = 0.0f;
            int c = 0, d;
            for (d = -half; d <= half; d++) {
                int q = (int)i + d;
                if (q < 0 || q >= (int)n) continue;
                s += prof[q];
                c++;
            }
            tmp[i] = s / (float)c;
        }
    }
    /* Lipschitz cut: the largest profile below tmp that climbs at most max_slope. */
    for (i = 1; i < n; i++) {
        float ds = hypotf(xy[2 * i] - xy[2 * i - 2], xy[2 * i + 1] - xy[2 * i - 1]);
        if (tmp[i] > tmp[i - 1] + max_slope * ds) tmp[i] = tmp[i - 1] + max_slope * ds;
    }
    for (i = n - 1; i-- > 0;) {
        float ds = hypotf(xy[2 * i + 2] - xy[2 * i], xy[2 * i + 3] - xy[2 * i + 1]);
        if (tmp[i] > tmp[i + 1] + max_slope * ds) tmp[i] = tmp[i + 1] + max_slope * ds;
    }
    /* Nearest polyline position of every vertex in reach. */
    for (k = 0; k < (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS); k++) best_d[k] = 1e30f;
    for (i = 0; i + 1 < n; i++) {
        float ax = xy[2 * i], ay = xy[2 * i + 1], bx = xy[2 * i + 2], by = xy[2 * i + 3];
        int i0 = (int)floorf(fminf(ax, bx) - reach + SIM_WORLD_HALF_M), i1 = (int)ceilf(fmaxf(ax, bx) + reach + SIM_WORLD_HALF_M);
        int j0 = (int)floorf(fminf(ay, by) - reach + SIM_WORLD_HALF_M), j1 = (int)ceilf(fmaxf(ay, by) + reach + SIM_WORLD_HALF_M);
        float dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
        if (i0 < 0) i0 = 0;
        if (j0 < 0) j0 = 0;
        if (i1 > SIM_WORLD_CELLS) i1 = SIM_WORLD_CELLS;
        if (j1 > SIM_WORLD_CELLS) j1 = SIM_WORLD_CELLS;
        for (jv = j0; jv <= j1; jv++)
            for (iv = i0; iv <= i1; iv++) {
                float px = -SIM_WORLD_HALF_M + (float)iv, py = -SIM_WORLD_HALF_M + (float)jv;
                float t = l2 > 1e-9f ? clampf(((px - ax) * dx + (py - ay) * dy) / l2, 0.0f, 1.0f) : 0.0f;
                float qx = ax + t * dx - px, qy = ay + t * dy - py, d = sqrtf(qx * qx + qy * qy);
                uint32_t v = vidx(iv, jv);
                if (d < best_d[v]) { best_d[v] = d; best_s[v] = (float)i + t; }
            }
    }
    for (k = 0; k < (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS); k++) {
        float d = best_d[k], wt, target, f;
        uint32_t a;
        if (d >= reach) continue;
        a = (uint32_t)best_s[k];
        if (a >= n - 1) a = n - 2;
        f = best_s[k] - (float)a;
        target = tmp[a] * (1.0f - f) + tmp[a + 1] * f;
        wt = d <= flat_r ? 1.0f : 1.0f - smoothstepf(flat_r, reach, d);
        w->height[k] = w->height[k] * (1.0f - wt) + target * wt;
    }
    free(prof);
    free(tmp);
}

/* Largest triangle slope within r of (x, y). */
static float max_slope_near(const sim_world_t *w, float x, float y, float r)
{
    int i0 = (int)floorf(x - r + SIM_WORLD_HALF_M), i1 = (int)floorf(x + r + SIM_WORLD_HALF_M);
    int j0 = (int)floorf(y - r + SIM_WORLD_HALF_M), j1 = (int)floorf(y + r + SIM_WORLD_HALF_M);
    int i, j;
    float m = 0.0f;
    for (j = j0; j <= j1; j++)
        for (i = i0; i <= i1; i++) {
            float h00, h10, h01, h11, s;
            if (i < 0 || j < 0 || i >= SIM_WORLD_CELLS || j >= SIM_WORLD_CELLS) continue;
            h00 = w->height[vidx(i, j)]; h10 = w->height[vidx(i + 1, j)];
            h01 = w->height[vidx(i, j + 1)]; h11 = w->height[vidx(i + 1, j + 1)];
            /* Both splits' triangles bound the slope whatever the diagonal. */
            s = fmaxf(hypotf(h10 - h00, h11 - h10), hypotf(h11 - h01, h01 - h00));
            s = fmaxf(s, fmaxf(hypotf(h10 - h00, h01 - h00), hypotf(h11 - h01, h11 - h10)));
            if (s > m) m = s;
        }
    return m / SIM_WORLD_CELL_M;
}

void gen_terrain_grade(sim_gen_t *g)
{
    sim_world_t *w = g->w;
    float *bd = malloc(sizeof(float) * SIM_WORLD_VERTS * SIM_WORLD_VERTS);
    float *bs = malloc(sizeof(float) * SIM_WORLD_VERTS * SIM_WORLD_VERTS);
    uint32_t p, c, i;
    if (!bd || !bs) { free(bd); free(bs); return; }
    /* Roads and trails are graded: level across, smooth along. */
    for (p = 0; p < w->n_paths; p++) {
        const sim_path_t *pa = &w->paths[p];
        float hw = pa->half_width;
        int paved = pa->material == SIM_MAT_PAVEMENT;
        grade_polyline(w, pa->xy, pa->n, fmaxf(hw + 0.8f, 2.6f), paved ? 5.0f : 6.0f, paved ? 12.0f : 6.0f,
                       0.7f * SIM_COURSE_MAX_SLOPE, bd, bs);
    }
    /* Routes off the paths: graded only where the ground is too steep. */
    for (c = 0; c < w->n_courses; c++) {
        const sim_course_t *cs = &w->courses[c];
        int steep = 0;
        for (i = 0; i < cs->n_route && !steep; i++)
            if (max_slope_near(w, cs->route[2 * i], cs->route[2 * i + 1], 2.2f) > 0.85f * SIM_COURSE_MAX_SLOPE) steep = 1;
        if (steep)
            grade_polyline(w, cs->route, cs->n_route, 2.6f, 6.0f, 8.0f, 0.7f * SIM_COURSE_MAX_SLOPE, bd, bs);
    }
    free(bd);
    free(bs);
}

void gen_terrain_pads(sim_gen_t *g)
{
    sim_world_t *w = g->w;
    uint32_t o;
    for (o = 0; o < w->n_obstacles; o++) {
        const sim_obstacle_t *ob = &w->obstacles[o];
        float hl, hw, c, s, mean = 0.0f, blend = 4.0f;
        int i, j, i0, i1, j0, j1, cnt = 0;
        if (ob->kind != SIM_OBJ_BUILDING && ob->kind != SIM_OBJ_VEHICLE) continue;
        hl = 0.5f * ob->size[0] + 0.8f;
        hw = 0.5f * ob->size[1] + 0.8f;
        c = cosf(ob->yaw); s = sinf(ob->yaw);
        i0 = (int)floorf(ob->x - hl - hw - blend + SIM_WORLD_HALF_M); i1 = (int)ceilf(ob->x + hl + hw + blend + SIM_WORLD_HALF_M);
        j0 = (int)floorf(ob->y - hl - hw - blend + SIM_WORLD_HALF_M); j1 = (int)ceilf(ob->y + hl + hw + blend + SIM_WORLD_HALF_M);
        if (i0 < 0) i0 = 0;
        if (j0 < 0) j0 = 0;
        if (i1 > SIM_WORLD_CELLS) i1 = SIM_WORLD_CELLS;
        if (j1 > SIM_WORLD_CELLS) j1 = SIM_WORLD_CELLS;
        for (j = j0; j <= j1; j++)
            for (i = i0; i <= i1; i++) {
                float dx = -SIM_WORLD_HALF_M + (float)i - ob->x, dy = -SIM_WORLD_HALF_M + (float)j - ob->y;
                float lx = fabsf(c * dx + s * dy), ly = fabsf(-s * dx + c * dy);
                if (lx <= hl && ly <= hw) { mean += w->height[vidx(i, j)]; cnt++; }
            }
        if (cnt == 0) continue;
        mean /= (float)cnt;
        for (j = j0; j <= j1; j++)
            for (i = i0; i <= i1; i++) {
                float dx = -SIM_WORLD_HALF_M + (float)i - ob->x, dy = -SIM_WORLD_HALF_M + (float)j - ob->y;
                float lx = fabsf(c * dx + s * dy) - hl, ly = fabsf(-s * dx + c * dy) - hw;
                float qx = lx > 0.0f ? lx : 0.0f, qy = ly > 0.0f ? ly : 0.0f, d = sqrtf(qx * qx + qy * qy);
                float wt = 1.0f - smoothstepf(0.0f, blend, d);
                uint32_t v = vidx(i, j);
                w->height[v] = w->height[v] * (1.0f - wt) + mean * wt;
            }
    }
}

/* ---- materials ------------------------------------------------------------ */

/* Box blur of the vertex grid, radius r vertices, twice (a tent-like kernel). */
static void blur_grid(const float *in, float *out, float *tmp, int r)
{
    int pass, i, j, N = SIM_WORLD_VERTS;
    const float *src = in;
    for (pass = 0; pass < 2; pass++) {
        for (j = 0; j < N; j++) {
            double s = 0.0;
            int c = 0;
            for (i = -r; i <= r; i++) if (i >= 0 && i < N) { s += src[j * N + i]; c++; }
            for (i = 0; i < N; i++) {
                tmp[j * N + i] = (float)(s / c);
                if (i - r >= 0) { s -= src[j * N + i - r]; c--; }
                if (i + r + 1 < N) { s += src[j * N + i + r + 1]; c++; }
            }
        }
        for (i = 0; i < N; i++) {
            double s = 0.0;
            int c = 0;
            for (j = -r; j <= r; j++) if (j >= 0 && j < N) { s += tmp[j * N + i]; c++; }
            for (j = 0; j < N; j++) {
                out[j * N + i] = (float)(s / c);
                if (j - r >= 0) { s -= tmp[(j - r) * N + i]; c--; }
                if (j + r + 1 < N) { s += tmp[(j + r + 1) * N + i]; c++; }
            }
        }
        src = out;
    }
}

typedef struct {
    const sim_world_t *w;
    const sim_biome_params_t *bp;
    const float *low;           /* blurred height minus height, vertex grid */
    const float *tree_near;     /* cell grid */
    float thr[SIM_BIOME_MAX_PATCHES];
    uint32_t salt;
    const capset_t *paths;
} matctx_t;

static float vgrid_sample(const float *grid, float x, float y)
{
    float fx = clampf((x + SIM_WORLD_HALF_M) / SIM_WORLD_CELL_M, 0.0f, (float)SIM_WORLD_CELLS - 1e-3f);
    float fy = clampf((y + SIM_WORLD_HALF_M) / SIM_WORLD_CELL_M, 0.0f, (float)SIM_WORLD_CELLS - 1e-3f);
    int i = (int)fx, j = (int)fy;
    float tx = fx - (float)i, ty = fy - (float)j;
    float a = grid[vidx(i, j)] * (1.0f - tx) + grid[vidx(i + 1, j)] * tx;
    float b = grid[vidx(i, j + 1)] * (1.0f - tx) + grid[vidx(i + 1, j + 1)] * tx;
    return a * (1.0f - ty) + b * ty;
}

static float cell_sample(const float *grid, float x, float y)
{
    int i = (int)floorf(x + SIM_WORLD_HALF_M), j = (int)floorf(y + SIM_WORLD_HALF_M);
    if (i < 0) i = 0;
    if (j < 0) j = 0;
    if (i >= SIM_WORLD_CELLS) i = SIM_WORLD_CELLS - 1;
    if (j >= SIM_WORLD_CELLS) j = SIM_WORLD_CELLS - 1;
    return grid[cidx(i, j)];
}

/* Patch field of layer k at (x, y): noise plus the layer's preferences. */
static float patch_field(const matctx_t *m, int k, float x, float y)
{
    const sim_patch_layer_t *pl = &m->bp->patches[k];
    double f = sim_noise_fbm2(x / pl->scale_m, y / pl->scale_m, 4, 2.0, 0.55, m->salt + 1000u * (uint32_t)k);
    /* Ragged edges at the scale of a metre. */
    f += 0.12 * sim_noise_grad2(x / 1.3, y / 1.3, m->salt + 1000u * (uint32_t)k + 17u);
    if (pl->low_bias != 0.0f) f += pl->low_bias * clampf(vgrid_sample(m->low, x, y) / 0.6f, -1.5f, 1.5f) * 0.35f;
    if (pl->slope_bias != 0.0f) {
        float h0 = vgrid_sample(m->w->height, x - 1.0f, y), h1 = vgrid_sample(m->w->height, x + 1.0f, y);
        float h2 = vgrid_sample(m->w->height, x, y - 1.0f), h3 = vgrid_sample(m->w->height, x, y + 1.0f);
        float sl = 0.5f * hypotf(h1 - h0, h3 - h2);
        f += pl->slope_bias * clampf(sl / 0.3f, 0.0f, 1.5f) * 0.35f;
    }
    if (pl->tree_bias != 0.0f) f += pl->tree_bias * cell_sample(m->tree_near, x, y) * 0.35f;
    return (float)f;
}

/* Ground material of the terrain at a point.  Paths are drawn as ribbons
 * over the terrain (sim_world_scene.c), so the terrain takes a path's
 * material only where the whole triangle is hidden under it. */
static uint8_t material_at(const matctx_t *m, float x, float y)
{
    uint32_t tag;
    float d = capset_nearest(m->paths, x, y, &tag);
    int k;
    uint8_t mat = m->bp->base_material;
    if (tag != UINT32_MAX && d < -0.8f) return m->w->paths[tag].material;
    for (k = 0; k < m->bp->n_patches; k++)
        if (patch_field(m, k, x, y) > m->thr[k]) mat = m->bp->patches[k].material;
    return mat;
}

/* Triangle (cell c, t) and its three edge neighbours (-1 off the world). */
static void tri_neighbours(const sim_world_t *w, int i, int j, int t, int32_t nb[3])
{
    const int C = SIM_WORLD_CELLS;
    int dg = w->diag[cidx(i, j)], k = 0;
    int has_s, has_n, has_e, has_w;
    if (dg == 0) { has_s = t == 0; has_e = t == 0; has_n = t == 1; has_w = t == 1; }
    else { has_s = t == 0; has_w = t == 0; has_e = t == 1; has_n = t == 1; }
    nb[k++] = (int32_t)(2u * cidx(i, j) + (uint32_t)(1 - t));     /* across the diagonal */
    if (has_s) nb[k++] = j > 0 ? (int32_t)(2u * cidx(i, j - 1) + 1u) : -1;
    if (has_n) nb[k++] = j < C - 1 ? (int32_t)(2u * cidx(i, j + 1) + 0u) : -1;
    if (has_e) nb[k++] = i < C - 1 ? (int32_t)(2u * cidx(i + 1, j) + (w->diag[cidx(i + 1, j)] == 0 ? 1u : 0u)) : -1;
    if (has_w) nb[k++] = i > 0 ? (int32_t)(2u * cidx(i - 1, j) + (w->diag[cidx(i - 1, j)] == 0 ? 0u : 1u)) : -1;
}

/* Islands of fewer than min_size triangles of one material become the most
 * common material round them: a lone triangle of gravel in the grass is an
 * artefact of the mesh, not a patch. */
static lrv_status_t despeckle(sim_world_t *w, uint32_t min_size)
{
    const uint32_t NT = (uint32_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS * 2u;
    int32_t *label = malloc(sizeof(int32_t) * NT);
    uint32_t *queue = malloc(sizeof(uint32_t) * NT), t;
    if (!label || !queue) { free(label); free(queue); return LRV_ERR_SIZE; }
    for (t = 0; t < NT; t++) label[t] = -1;
    for (t = 0; t < NT; t++) {
        uint32_t head = 0, tail = 0, q, count[SIM_MAT_COUNT] = { 0 }, best = 0;
        uint8_t mat = w->tri_mat[t];
        int m;
        if (label[t] >= 0) continue;
        label[t] = (int32_t)t;
        queue[tail++] = t;
        while (head < tail) {
            uint32_t cur = queue[head++], c = cur / 2u;
            int32_t nb[3];
            int k;
            tri_neighbours(w, (int)(c % SIM_WORLD_CELLS), (int)(c / SIM_WORLD_CELLS), (int)(cur & 1u), nb);
            for (k = 0; k < 3; k++) {
                if (nb[k] < 0) continue;
                if (w->tri_mat[nb[k]] != mat) { count[w->tri_mat[nb[k]]]++; continue; }
                if (label[nb[k]] >= 0) continue;
                label[nb[k]] = (int32_t)t;
                queue[tail++] = (uint32_t)nb[k];
            }
        }
        if (tail >= min_size) continue;
        for (m = 1; m < SIM_MAT_COUNT; m++) if (count[m] > count[best]) best = (uint32_t)m;
        if (best == 0) continue;
        for (q = 0; q < tail; q++) w->tri_mat[queue[q]] = (uint8_t)best;
    }
    free(label);
    free(queue);
    return LRV_OK;
}

/* Threshold of layer k that covers the layer's share of sample points. */
static float layer_threshold(const matctx_t *m, int k, float *buf, uint32_t nbuf)
{
    uint32_t i, n = 0;
    int b, hist[512];
    float lo = 1e30f, hi = -1e30f, target;
    for (i = 0; i < nbuf; i++) {
        float x = -SIM_WORLD_HALF_M + 2.0f * (float)(i % 160u) + 1.0f;
        float y = -SIM_WORLD_HALF_M + 2.0f * (float)(i / 160u) + 1.0f;
        buf[n] = patch_field(m, k, x, y);
        lo = fminf(lo, buf[n]); hi = fmaxf(hi, buf[n]);
        n++;
    }
    memset(hist, 0, sizeof hist);
    for (i = 0; i < n; i++) {
        b = (int)((buf[i] - lo) / (hi - lo + 1e-9f) * 511.0f);
        hist[b]++;
    }
    target = (1.0f - m->bp->patches[k].coverage) * (float)n;
    {
        float acc = 0.0f;
        for (b = 0; b < 512; b++) {
            acc += (float)hist[b];
            if (acc >= target) break;
        }
        return lo + (hi - lo) * ((float)b + 1.0f) / 511.0f;
    }
}

lrv_status_t gen_terrain_materials(sim_gen_t *g)
{
    sim_world_t *w = g->w;
    const uint32_t NV = SIM_WORLD_VERTS * SIM_WORLD_VERTS;
    float *blur = malloc(sizeof(float) * NV), *tmp = malloc(sizeof(float) * NV);
    uint8_t *vmat = malloc(NV);
    float *buf = malloc(sizeof(float) * 160u * 160u);
    capset_t paths;
    matctx_t m;
    uint32_t p, k;
    int i, j;
    lrv_status_t st = LRV_OK;
    capset_init(&paths);
    if (!blur || !tmp || !vmat || !buf) { st = LRV_ERR_SIZE; goto done; }
    blur_grid(w->height, blur, tmp, 10);
    for (k = 0; k < NV; k++) blur[k] -= w->height[k];   /* > 0 in hollows */
    for (p = 0; p < w->n_paths && st == LRV_OK; p++) {
        capset_set_tag(&paths, p);
        st = capset_add_polyline(&paths, w->paths[p].xy, w->paths[p].n, w->paths[p].half_width);
    }
    if (st != LRV_OK) goto done;
    m.w = w;
    m.bp = g->bp;
    m.low = blur;
    m.tree_near = g->tree_near;
    m.salt = (uint32_t)sim_hash64(w->seed, 0x3a7e21a15ull);
    m.paths = &paths;
    for (i = 0; i < g->bp->n_patches; i++) m.thr[i] = layer_threshold(&m, i, buf, 160u * 160u);
    for (j = 0; j < SIM_WORLD_VERTS; j++)
        for (i = 0; i < SIM_WORLD_VERTS; i++)
            vmat[vidx(i, j)] = material_at(&m, -SIM_WORLD_HALF_M + (float)i, -SIM_WORLD_HALF_M + (float)j);
    for (j = 0; j < SIM_WORLD_CELLS; j++)
        for (i = 0; i < SIM_WORLD_CELLS; i++) {
            uint8_t sw = vmat[vidx(i, j)], se = vmat[vidx(i + 1, j)];
            uint8_t nw = vmat[vidx(i, j + 1)], ne = vmat[vidx(i + 1, j + 1)];
            float x0 = -SIM_WORLD_HALF_M + (float)i, y0 = -SIM_WORLD_HALF_M + (float)j;
            uint8_t dg;
            uint32_t c = cidx(i, j);
            /* The diagonal follows a material edge that cuts one corner off;
             * otherwise it alternates by a hash, so the mesh has no grain. */
            if (se != sw && se != ne && sw == ne) dg = 0;
            else if (nw != sw && nw != ne && sw == ne) dg = 0;
            else if (sw != se && sw != nw && se == nw) dg = 1;
            else if (ne != se && ne != nw && se == nw) dg = 1;
            else if (sw == ne && se != nw) dg = 0;
            else if (se == nw && sw != ne) dg = 1;
            else dg = (uint8_t)(sim_hash2i(i, j, m.salt) & 1u);
            w->diag[c] = dg;
            if (dg == 0) {
                w->tri_mat[2 * c] = material_at(&m, x0 + 2.0f / 3.0f, y0 + 1.0f / 3.0f);      /* SW SE NE */
                w->tri_mat[2 * c + 1] = material_at(&m, x0 + 1.0f / 3.0f, y0 + 2.0f / 3.0f);  /* SW NE NW */
            } else {
                w->tri_mat[2 * c] = material_at(&m, x0 + 1.0f / 3.0f, y0 + 1.0f / 3.0f);      /* SW SE NW */
                w->tri_mat[2 * c + 1] = material_at(&m, x0 + 2.0f / 3.0f, y0 + 2.0f / 3.0f);  /* SE NE NW */
            }
        }
    st = despeckle(w, 10u);
done:
    capset_free(&paths);
    free(blur);
    free(tmp);
    free(vmat);
    free(buf);
    return st;
}
