/* sim_world.c - world generation (the order of the stages), ownership,
 * terrain queries, the shape index and clearance, and lighting; see
 * sim_world.h. */
#include "sim/sim_world.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_world_internal.h"

/* ---- shape index ---------------------------------------------------------- */

#define IDX_CELL_M 4.0f
#define IDX_N      80        /* 320 m / 4 m */

struct sim_world_index {
    uint32_t start[IDX_N * IDX_N + 1];
    uint32_t *items;                    /* shape indices */
    uint32_t pstart[IDX_N * IDX_N + 1];
    uint32_t *pitems;                   /* path << 16 | segment */
};

float path_edge(const sim_world_t *w, uint32_t k, float x, float y, float side)
{
    uint32_t salt = (uint32_t)sim_hash64(w->seed, 0xed9e0000ull + k) + (side > 0.0f ? 1u : 0u);
    return w->paths[k].half_width + 0.1f + 0.1f * (float)sim_noise_grad2(x / 1.1, y / 1.1, salt);
}

/* Horizontal bounding radius of a shape's footprint. */
static float shape_radius(const sim_shape_t *s)
{
    return s->kind == SIM_SHAPE_CYLINDER ? s->half[0] : hypotf(s->half[0], s->half[1]);
}

static void idx_range(float c, float r, int *a, int *b)
{
    *a = (int)floorf((c - r + SIM_WORLD_HALF_M) / IDX_CELL_M);
    *b = (int)floorf((c + r + SIM_WORLD_HALF_M) / IDX_CELL_M);
    if (*a < 0) *a = 0;
    if (*b >= IDX_N) *b = IDX_N - 1;
}

lrv_status_t world_index_build(sim_world_t *w)
{
    sim_world_index_t *ix = calloc(1, sizeof *ix);
    uint32_t k, total = 0, *fill;
    int i, j, i0, i1, j0, j1;
    if (!ix) return LRV_ERR_SIZE;
    /* Two passes: count per cell, then fill (a compressed row layout). */
    for (k = 0; k < w->n_shapes; k++) {
        const sim_shape_t *s = &w->shapes[k];
        float r = shape_radius(s);
        idx_range(s->c[0], r, &i0, &i1);
        idx_range(s->c[1], r, &j0, &j1);
        for (j = j0; j <= j1; j++)
            for (i = i0; i <= i1; i++) { ix->start[j * IDX_N + i + 1]++; total++; }
    }
    for (i = 0; i < IDX_N * IDX_N; i++) ix->start[i + 1] += ix->start[i];
    ix->items = malloc((total ? total : 1u) * sizeof *ix->items);
    fill = calloc(IDX_N * IDX_N, sizeof *fill);
    if (!ix->items || !fill) { free(ix->items); free(ix); free(fill); return LRV_ERR_SIZE; }
    for (k = 0; k < w->n_shapes; k++) {
        const sim_shape_t *s = &w->shapes[k];
        float r = shape_radius(s);
        idx_range(s->c[0], r, &i0, &i1);
        idx_range(s->c[1], r, &j0, &j1);
        for (j = j0; j <= j1; j++)
            for (i = i0; i <= i1; i++) {
                uint32_t c = (uint32_t)(j * IDX_N + i);
                ix->items[ix->start[c] + fill[c]++] = k;
            }
    }
    free(fill);
    /* Path segments, for sim_world_material_at. */
    {
        uint32_t p, q, ptotal = 0;
        int pass;
        uint32_t *pfill = NULL;
        for (pass = 0; pass < 2; pass++) {
            if (pass == 1) {
                for (i = 0; i < IDX_N * IDX_N; i++) ix->pstart[i + 1] += ix->pstart[i];
                ix->pitems = malloc((ptotal ? ptotal : 1u) * sizeof *ix->pitems);
                pfill = calloc(IDX_N * IDX_N, sizeof *pfill);
                if (!ix->pitems || !pfill) { free(pfill); free(ix->pitems); free(ix->items); free(ix); return LRV_ERR_SIZE; }
            }
            for (p = 0; p < w->n_paths; p++) {
                const sim_path_t *pa = &w->paths[p];
                float r = pa->half_width + 0.3f;
                for (q = 0; q + 1 < pa->n || (pa->n == 1 && q == 0); q++) {
                    uint32_t q1 = pa->n == 1 ? q : q + 1u;
                    float xa = fminf(pa->xy[2 * q], pa->xy[2 * q1]), xb = fmaxf(pa->xy[2 * q], pa->xy[2 * q1]);
                    float ya = fminf(pa->xy[2 * q + 1], pa->xy[2 * q1 + 1]), yb = fmaxf(pa->xy[2 * q + 1], pa->xy[2 * q1 + 1]);
                    idx_range(0.5f * (xa + xb), 0.5f * (xb - xa) + r, &i0, &i1);
                    idx_range(0.5f * (ya + yb), 0.5f * (yb - ya) + r, &j0, &j1);
                    for (j = j0; j <= j1; j++)
                        for (i = i0; i <= i1; i++) {
                            uint32_t c = (uint32_t)(j * IDX_N + i);
                            if (pass == 0) { ix->pstart[c + 1]++; ptotal++; }
                            else ix->pitems[ix->pstart[c] + pfill[c]++] = p << 16 | q;
                        }
                    if (pa->n == 1) break;
                }
            }
        }
        free(pfill);
    }
    w->index = ix;
    return LRV_OK;
}

void world_index_free(sim_world_t *w)
{
    if (w->index) {
        free(w->index->items);
        free(w->index->pitems);
        free(w->index);
        w->index = NULL;
    }
}

/* ---- ownership -------------------------------------------------------------- */

void sim_world_free(sim_world_t *w)
{
    uint32_t k;
    if (!w) return;
    free(w->height);
    free(w->diag);
    free(w->tri_mat);
    free(w->obstacles);
    free(w->shapes);
    for (k = 0; k < w->n_paths; k++) free(w->paths[k].xy);
    free(w->paths);
    for (k = 0; k < w->n_courses && k < SIM_COURSE_MAX; k++) {
        free(w->courses[k].route);
        free(w->courses[k].barrier);
    }
    world_index_free(w);
    memset(w, 0, sizeof *w);
}

/* ---- lighting --------------------------------------------------------------- */

void gen_lighting(sim_gen_t *g)
{
    sim_world_t *w = g->w;
    sim_lighting_t *L = &w->light;
    sim_rng_t r;
    double el, az, oc, t, inten;
    int k;
    sim_rng_seed(&r, w->seed, 0x119470ull + (uint64_t)w->biome);
    /* The lab world has good light: the sun at least 45 degrees up. */
    el = sim_rng_range(&r, w->biome == SIM_BIOME_LAB ? 45.0 : 20.0, 65.0) * SIM_PI / 180.0;
    az = sim_rng_range(&r, 0.0, 2.0 * SIM_PI);
    oc = sim_rng_range(&r, 0.0, g->bp->overcast_max);
    t = (el * 180.0 / SIM_PI - 20.0) / 45.0;
    L->sun_dir[0] = (float)(cos(el) * cos(az));
    L->sun_dir[1] = (float)(cos(el) * sin(az));
    L->sun_dir[2] = (float)sin(el);
    inten = (1.0 - 0.6 * oc) * (0.85 + 0.2 * sin(el));
    /* Low sun is warmer. */
    L->sun_rgb[0] = (float)(inten * 1.0);
    L->sun_rgb[1] = (float)(inten * (0.90 + 0.07 * t));
    L->sun_rgb[2] = (float)(inten * (0.78 + 0.15 * t));
    for (k = 0; k < 3; k++) {
        static const double amb[3] = { 0.30, 0.34, 0.42 }, zen[3] = { 0.22, 0.42, 0.78 }, zoc[3] = { 0.62, 0.65, 0.70 };
        static const double hor[3] = { 0.72, 0.80, 0.90 }, hoc[3] = { 0.80, 0.81, 0.83 };
        double j = sim_rng_range(&r, -0.03, 0.03);
        L->ambient_rgb[k] = (float)(amb[k] * (0.85 + 0.6 * oc) + 0.5 * j);
        L->sky_zenith_rgb[k] = (float)clampd(zen[k] * (1.0 - oc) + zoc[k] * oc + j, 0.0, 1.0);
        L->sky_horizon_rgb[k] = (float)clampd(hor[k] * (1.0 - oc) + hoc[k] * oc + j, 0.0, 1.0);
    }
    L->haze_m = (float)(sim_rng_range(&r, g->bp->haze_min_m, g->bp->haze_max_m) * (1.0 - 0.4 * oc));
}

/* ---- generation -------------------------------------------------------------- */

lrv_status_t sim_world_generate(sim_world_t *w, sim_biome_t biome, uint64_t seed)
{
    sim_gen_t g;
    lrv_status_t st;
    uint32_t k;
    if (!w) return LRV_ERR_ARG;
    memset(w, 0, sizeof *w);
    if (!sim_biome_params(biome)) return LRV_ERR_ARG;
    w->biome = biome;
    w->seed = seed;
    memset(&g, 0, sizeof g);
    g.w = w;
    g.bp = sim_biome_params(biome);
    capset_init(&g.corridor);
    capset_init(&g.open);
    capset_init(&g.placed);
    g.tree_near = calloc((size_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS, sizeof *g.tree_near);
    st = g.tree_near ? LRV_OK : LRV_ERR_SIZE;
    /* Terrain first; then what the courses need (routes, corridors, paths,
     * structures) before anything random is allowed to grow; the terrain is
     * levelled under buildings and along roads before materials are laid and
     * obstacles settled on the final surface. */
    if (st == LRV_OK) st = gen_terrain_heights(&g);
    if (st == LRV_OK) st = gen_courses(&g);
    if (st == LRV_OK) st = gen_extra_paths(&g);
    if (st == LRV_OK) st = gen_place_structures(&g);
    if (st == LRV_OK) st = gen_place_builtup(&g);
    if (st == LRV_OK) st = gen_place_scatter(&g);
    if (st == LRV_OK) {
        gen_terrain_pads(&g);
        gen_terrain_grade(&g);
        gen_tree_near(&g);
        st = gen_terrain_materials(&g);
    }
    if (st == LRV_OK) {
        gen_settle(&g);
        gen_lighting(&g);
        sim_look_draw(&w->look, biome, seed);
        st = world_index_build(w);
    }
    capset_free(&g.corridor);
    capset_free(&g.open);
    capset_free(&g.placed);
    for (k = 0; k < g.n_feats; k++) free(g.feats[k].xy);
    free(g.tree_near);
    if (st != LRV_OK) sim_world_free(w);
    return st;
}

/* ---- queries ------------------------------------------------------------------- */

typedef struct {
    int i, j;
    float tx, ty;
} cellpos_t;

static void locate(float x, float y, cellpos_t *p)
{
    float fx = clampf((x + SIM_WORLD_HALF_M) / SIM_WORLD_CELL_M, 0.0f, (float)SIM_WORLD_CELLS);
    float fy = clampf((y + SIM_WORLD_HALF_M) / SIM_WORLD_CELL_M, 0.0f, (float)SIM_WORLD_CELLS);
    p->i = (int)fx;
    p->j = (int)fy;
    if (p->i > SIM_WORLD_CELLS - 1) p->i = SIM_WORLD_CELLS - 1;
    if (p->j > SIM_WORLD_CELLS - 1) p->j = SIM_WORLD_CELLS - 1;
    p->tx = fx - (float)p->i;
    p->ty = fy - (float)p->j;
}

/* Height and gradient on the triangle under p; returns 0 or 1 (which one). */
static int tri_eval(const sim_world_t *w, const cellpos_t *p, float *h, float *gx, float *gy)
{
    float h00 = w->height[vidx(p->i, p->j)], h10 = w->height[vidx(p->i + 1, p->j)];
    float h01 = w->height[vidx(p->i, p->j + 1)], h11 = w->height[vidx(p->i + 1, p->j + 1)];
    float tx = p->tx, ty = p->ty, ax, ay;
    int t;
    if (w->diag[cidx(p->i, p->j)] == 0) {
        if (ty <= tx) { t = 0; ax = h10 - h00; ay = h11 - h10; *h = h00 + tx * ax + ty * ay; }
        else { t = 1; ax = h11 - h01; ay = h01 - h00; *h = h00 + tx * ax + ty * ay; }
    } else {
        if (tx + ty <= 1.0f) { t = 0; ax = h10 - h00; ay = h01 - h00; *h = h00 + tx * ax + ty * ay; }
        else { t = 1; ax = h11 - h01; ay = h11 - h10; *h = h11 - (1.0f - tx) * ax - (1.0f - ty) * ay; }
    }
    *gx = ax / SIM_WORLD_CELL_M;
    *gy = ay / SIM_WORLD_CELL_M;
    return t;
}

float sim_world_height(const sim_world_t *w, float x, float y)
{
    cellpos_t p;
    float h, gx, gy;
    if (!w || !w->height) return 0.0f;
    locate(x, y, &p);
    tri_eval(w, &p, &h, &gx, &gy);
    return h;
}

void sim_world_normal(const sim_world_t *w, float x, float y, float n[3])
{
    cellpos_t p;
    float h, gx, gy, L;
    if (!n) return;
    n[0] = 0.0f; n[1] = 0.0f; n[2] = 1.0f;
    if (!w || !w->height) return;
    locate(x, y, &p);
    tri_eval(w, &p, &h, &gx, &gy);
    L = sqrtf(gx * gx + gy * gy + 1.0f);
    n[0] = -gx / L;
    n[1] = -gy / L;
    n[2] = 1.0f / L;
}

uint32_t sim_world_tri_index(const sim_world_t *w, float x, float y)
{
    cellpos_t p;
    float h, gx, gy;
    int t;
    if (!w || !w->height) return 0;
    locate(x, y, &p);
    t = tri_eval(w, &p, &h, &gx, &gy);
    return 2u * cidx(p.i, p.j) + (uint32_t)t;
}

sim_material_t sim_world_material_at(const sim_world_t *w, float x, float y)
{
    sim_material_t m;
    float best_lift = -1.0f, best_d = 1e30f;
    if (!w || !w->tri_mat) return SIM_MAT_NONE;
    m = (sim_material_t)w->tri_mat[sim_world_tri_index(w, x, y)];
    if (w->index && sim_world_contains(w, x, y)) {
        int i = (int)floorf((x + SIM_WORLD_HALF_M) / IDX_CELL_M), j = (int)floorf((y + SIM_WORLD_HALF_M) / IDX_CELL_M);
        uint32_t c, k;
        if (i >= IDX_N) i = IDX_N - 1;
        if (j >= IDX_N) j = IDX_N - 1;
        c = (uint32_t)(j * IDX_N + i);
        for (k = w->index->pstart[c]; k < w->index->pstart[c + 1]; k++) {
            uint32_t p = w->index->pitems[k] >> 16, q = w->index->pitems[k] & 0xffffu, q1;
            const sim_path_t *pa = &w->paths[p];
            float ax, ay, bx, by, d, side;
            if (pa->lift_m < best_lift) continue;
            q1 = pa->n == 1 ? q : q + 1u;
            ax = pa->xy[2 * q]; ay = pa->xy[2 * q + 1]; bx = pa->xy[2 * q1]; by = pa->xy[2 * q1 + 1];
            d = seg_dist(x, y, ax, ay, bx, by);
            /* The nearest segment of the topmost path decides. */
            if (pa->lift_m == best_lift && d >= best_d) continue;
            side = (bx - ax) * (y - ay) - (by - ay) * (x - ax) >= 0.0f ? 1.0f : -1.0f;
            if (d >= path_edge(w, p, x, y, side)) continue;
            best_lift = pa->lift_m;
            best_d = d;
            m = (sim_material_t)(pa->centre_material && d < pa->centre_half_width ? pa->centre_material : pa->material);
        }
    }
    return m;
}

int sim_world_contains(const sim_world_t *w, float x, float y)
{
    (void)w;
    return fabsf(x) <= SIM_WORLD_HALF_M && fabsf(y) <= SIM_WORLD_HALF_M;
}

const sim_obstacle_t *sim_world_obstacle(const sim_world_t *w, uint16_t id)
{
    /* Ids are dense: obstacle k has id k + 1. */
    if (!w || id == 0 || id > w->n_obstacles) return NULL;
    return &w->obstacles[id - 1u];
}

float sim_world_clearance(const sim_world_t *w, float x, float y, float yaw, float length, float width, float search_m,
                          uint16_t *nearest_id)
{
    float best = search_m, reach, ground;
    int i0, i1, j0, j1, i, j;
    if (nearest_id) *nearest_id = 0;
    if (!w || !w->index || search_m <= 0.0f) return search_m > 0.0f ? search_m : 0.0f;
    reach = 0.5f * hypotf(length, width) + search_m;
    ground = sim_world_height(w, x, y);
    idx_range(x, reach, &i0, &i1);
    idx_range(y, reach, &j0, &j1);
    for (j = j0; j <= j1; j++)
        for (i = i0; i <= i1; i++) {
            uint32_t c = (uint32_t)(j * IDX_N + i), k;
            for (k = w->index->start[c]; k < w->index->start[c + 1]; k++) {
                const sim_shape_t *s = &w->shapes[w->index->items[k]];
                float d;
                if (s->c[2] - s->half[2] > ground + SIM_ROBOT_HEIGHT_M) continue;
                d = rect_shape_dist(x, y, yaw, 0.5f * length, 0.5f * width, s);
                if (d < best) {
                    best = d;
                    if (nearest_id) *nearest_id = s->object_id;
                }
            }
        }
    return best;
}
