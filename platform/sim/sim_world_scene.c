/* sim_world_scene.c - sim_world_build_scene: the mesh builder, the terrain
 * mesh and its skirt, the obstacles (sim_world_mesh.c), the textures and the
 * lighting. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_world_internal.h"
#include "sim/sim_world_mesh.h"

/* ---- builder ---------------------------------------------------------------- */

void mb_init(mb_t *m) { memset(m, 0, sizeof *m); }

void mb_release(mb_t *m)
{
    free(m->v);
    free(m->idx);
    free(m->b);
    mb_init(m);
}

static int grow(void **p, uint32_t *cap, uint32_t need, size_t elem)
{
    uint32_t nc;
    void *np;
    if (need <= *cap) return 1;
    nc = *cap ? *cap : 4096u;
    while (nc < need) nc *= 2u;
    np = realloc(*p, (size_t)nc * elem);
    if (!np) return 0;
    *p = np;
    *cap = nc;
    return 1;
}

uint32_t mb_vert(mb_t *m, const float p[3], const float n[3], float u, float v)
{
    sim_vertex_t *x;
    if (m->err != LRV_OK) return 0;
    if (!grow((void **)&m->v, &m->cap_v, m->nv + 1u, sizeof *m->v)) { m->err = LRV_ERR_SIZE; return 0; }
    x = &m->v[m->nv];
    memcpy(x->pos, p, sizeof x->pos);
    memcpy(x->nrm, n, sizeof x->nrm);
    x->uv[0] = u;
    x->uv[1] = v;
    return m->nv++;
}

void mb_tri(mb_t *m, uint32_t a, uint32_t b, uint32_t c)
{
    if (m->err != LRV_OK) return;
    if (!grow((void **)&m->idx, &m->cap_i, m->ni + 3u, sizeof *m->idx)) { m->err = LRV_ERR_SIZE; return; }
    m->idx[m->ni++] = a;
    m->idx[m->ni++] = b;
    m->idx[m->ni++] = c;
}

void mb_begin(mb_t *m, uint16_t object_id, uint8_t material, uint8_t cls, uint8_t shadow, uint8_t alpha)
{
    sim_batch_t *b;
    if (m->err != LRV_OK) return;
    if (!grow((void **)&m->b, &m->cap_b, m->nb + 1u, sizeof *m->b)) { m->err = LRV_ERR_SIZE; return; }
    b = &m->b[m->nb];
    memset(b, 0, sizeof *b);
    b->first = m->ni;
    b->object_id = object_id;
    b->material = material;
    b->cls = cls;
    b->casts_shadow = shadow;
    b->alpha_test = alpha;
    m->open = 1;
}

void mb_end(mb_t *m)
{
    sim_batch_t *b;
    if (m->err != LRV_OK || !m->open) return;
    m->open = 0;
    b = &m->b[m->nb];
    b->count = m->ni - b->first;
    if (b->count > 0) m->nb++;    /* empty batches are dropped */
}

/* ---- icospheres ----------------------------------------------------------------- */

void ico_free(ico_t *s)
{
    free(s->v);
    free(s->f);
    memset(s, 0, sizeof *s);
}

lrv_status_t ico_build(ico_t *s, int level)
{
    static const float t = 1.6180339887f;
    static const float base_v[12][3] = {
        { -1, t, 0 }, { 1, t, 0 }, { -1, -t, 0 }, { 1, -t, 0 }, { 0, -1, t }, { 0, 1, t },
        { 0, -1, -t }, { 0, 1, -t }, { t, 0, -1 }, { t, 0, 1 }, { -t, 0, -1 }, { -t, 0, 1 },
    };
    static const uint32_t base_f[20][3] = {
        { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 }, { 0, 10, 11 }, { 1, 5, 9 }, { 5, 11, 4 },
        { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 }, { 3, 4, 2 }, { 3, 2, 6 }, { 3, 6, 8 },
        { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 }, { 8, 6, 7 }, { 9, 8, 1 },
    };
    uint32_t nf = 20, nv = 12, l, k, cap_v = 12u * 16u + 2u, cap_f = 20u * 16u;
    memset(s, 0, sizeof *s);
    s->v = malloc(cap_v * sizeof *s->v);
    s->f = malloc(cap_f * sizeof *s->f);
    if (!s->v || !s->f) { ico_free(s); return LRV_ERR_SIZE; }
    memcpy(s->v, base_v, sizeof base_v);
    memcpy(s->f, base_f, sizeof base_f);
    for (l = 0; l < (uint32_t)level && l < 2; l++) {
        uint32_t (*nfaces)[3] = malloc((size_t)nf * 4u * sizeof *nfaces), q = 0;
        /* Edge midpoints, found by linear search (at most 120 edges). */
        uint32_t (*edges)[3] = malloc((size_t)nf * 3u * sizeof *edges), ne = 0;
        if (!nfaces || !edges) { free(nfaces); free(edges); ico_free(s); return LRV_ERR_SIZE; }
        for (k = 0; k < nf; k++) {
            uint32_t mid[3], e;
            for (e = 0; e < 3; e++) {
                uint32_t a = s->f[k][e], b = s->f[k][(e + 1) % 3], lo = a < b ? a : b, hi = a < b ? b : a, j;
                for (j = 0; j < ne; j++) if (edges[j][0] == lo && edges[j][1] == hi) break;
                if (j == ne) {
                    int c;
                    for (c = 0; c < 3; c++) s->v[nv][c] = 0.5f * (s->v[a][c] + s->v[b][c]);
                    edges[ne][0] = lo; edges[ne][1] = hi; edges[ne][2] = nv;
                    ne++;
                    nv++;
                }
                mid[e] = edges[j][2];
            }
            nfaces[q][0] = s->f[k][0]; nfaces[q][1] = mid[0]; nfaces[q][2] = mid[2]; q++;
            nfaces[q][0] = s->f[k][1]; nfaces[q][1] = mid[1]; nfaces[q][2] = mid[0]; q++;
            nfaces[q][0] = s->f[k][2]; nfaces[q][1] = mid[2]; nfaces[q][2] = mid[1]; q++;
            nfaces[q][0] = mid[0]; nfaces[q][1] = mid[1]; nfaces[q][2] = mid[2]; q++;
        }
        memcpy(s->f, nfaces, (size_t)q * sizeof *nfaces);
        nf = q;
        free(nfaces);
        free(edges);
    }
    for (k = 0; k < nv; k++) {
        float L = sqrtf(s->v[k][0] * s->v[k][0] + s->v[k][1] * s->v[k][1] + s->v[k][2] * s->v[k][2]);
        s->v[k][0] /= L; s->v[k][1] /= L; s->v[k][2] /= L;
    }
    s->nv = nv;
    s->nf = nf;
    return LRV_OK;
}

/* ---- terrain ---------------------------------------------------------------------- */

/* World-scaled ground texture coordinates, gently warped so the 3.2 m repeat
 * does not line up into a visible grid at a distance. */
static void ground_uv(uint32_t salt, float x, float y, float *u, float *v)
{
    float wx = 0.5f * (float)sim_noise_grad2(x / 23.0, y / 23.0, salt);
    float wy = 0.5f * (float)sim_noise_grad2(x / 23.0 + 51.3, y / 23.0 - 17.9, salt);
    *u = (x + wx) / SIM_GROUND_TEX_M;
    *v = (y + wy) / SIM_GROUND_TEX_M;
}

/* The terrain's triangles are emitted tile by tile, row-major within a tile,
 * so that the renderer's culling runs (sim_render.c) are compact tiles. */
#define TERRAIN_TILE  16
#define TERRAIN_TILES (SIM_WORLD_CELLS / TERRAIN_TILE)
_Static_assert(SIM_WORLD_CELLS % TERRAIN_TILE == 0, "terrain tiles must divide the grid");

static void build_terrain(mb_t *m, const sim_world_t *w, uint32_t salt)
{
    const int N = SIM_WORLD_VERTS;
    uint8_t *cls = malloc((size_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS * 2u);
    int i, j, mat, c, tile, k;
    if (!cls) { m->err = LRV_ERR_SIZE; return; }
    for (j = 0; j < N; j++)
        for (i = 0; i < N; i++) {
            float p[3], n[3], gx, gy, L, u, v;
            int i0 = i > 0 ? i - 1 : i, i1 = i < N - 1 ? i + 1 : i, j0 = j > 0 ? j - 1 : j, j1 = j < N - 1 ? j + 1 : j;
            p[0] = -SIM_WORLD_HALF_M + (float)i * SIM_WORLD_CELL_M;
            p[1] = -SIM_WORLD_HALF_M + (float)j * SIM_WORLD_CELL_M;
            p[2] = w->height[vidx(i, j)];
            gx = (w->height[vidx(i1, j)] - w->height[vidx(i0, j)]) / ((float)(i1 - i0) * SIM_WORLD_CELL_M);
            gy = (w->height[vidx(i, j1)] - w->height[vidx(i, j0)]) / ((float)(j1 - j0) * SIM_WORLD_CELL_M);
            L = sqrtf(gx * gx + gy * gy + 1.0f);
            n[0] = -gx / L; n[1] = -gy / L; n[2] = 1.0f / L;
            ground_uv(salt, p[0], p[1], &u, &v);
            mb_vert(m, p, n, u, v);
        }
    for (j = 0; j < SIM_WORLD_CELLS; j++)
        for (i = 0; i < SIM_WORLD_CELLS; i++) {
            float h00 = w->height[vidx(i, j)], h10 = w->height[vidx(i + 1, j)];
            float h01 = w->height[vidx(i, j + 1)], h11 = w->height[vidx(i + 1, j + 1)];
            float s0, s1;
            uint32_t cc = cidx(i, j);
            if (w->diag[cc] == 0) { s0 = hypotf(h10 - h00, h11 - h10); s1 = hypotf(h11 - h01, h01 - h00); }
            else { s0 = hypotf(h10 - h00, h01 - h00); s1 = hypotf(h11 - h01, h11 - h10); }
            cls[2 * cc] = s0 / SIM_WORLD_CELL_M > SIM_TERRAIN_LETHAL_SLOPE ? SIM_CLASS_LETHAL : SIM_CLASS_TRAVERSABLE;
            cls[2 * cc + 1] = s1 / SIM_WORLD_CELL_M > SIM_TERRAIN_LETHAL_SLOPE ? SIM_CLASS_LETHAL : SIM_CLASS_TRAVERSABLE;
        }
    for (mat = SIM_MAT_GRASS; mat <= SIM_MAT_MUD; mat++)
        for (c = SIM_CLASS_TRAVERSABLE; c <= SIM_CLASS_LETHAL; c++) {
            mb_begin(m, 0, (uint8_t)mat, (uint8_t)c, 1, 0);
            for (tile = 0; tile < TERRAIN_TILES * TERRAIN_TILES; tile++)
                for (k = 0; k < TERRAIN_TILE * TERRAIN_TILE; k++) {
                    uint32_t cc, sw, se, nw, ne;
                    int t;
                    i = (tile % TERRAIN_TILES) * TERRAIN_TILE + k % TERRAIN_TILE;
                    j = (tile / TERRAIN_TILES) * TERRAIN_TILE + k / TERRAIN_TILE;
                    cc = cidx(i, j); sw = vidx(i, j); se = vidx(i + 1, j); nw = vidx(i, j + 1); ne = vidx(i + 1, j + 1);
                    for (t = 0; t < 2; t++) {
                        if (w->tri_mat[2 * cc + t] != mat || cls[2 * cc + t] != c) continue;
                        if (w->diag[cc] == 0) {
                            if (t == 0) mb_tri(m, sw, se, ne); else mb_tri(m, sw, ne, nw);
                        } else {
                            if (t == 0) mb_tri(m, sw, se, nw); else mb_tri(m, se, ne, nw);
                        }
                    }
                }
            mb_end(m);
        }
    free(cls);
}

/* Skirt: square rings from the world's edge to SIM_SCENE_SKIRT_M, 40 vertices
 * a side, fanned onto the 320 edge vertices a side of the grid. */
#define SKIRT_RINGS 10
#define SKIRT_SIDE  40

static void ring_point(float half, int k, float *x, float *y)
{
    int side = k / SKIRT_SIDE, q = k % SKIRT_SIDE;
    float t = -half + 2.0f * half * (float)q / (float)SKIRT_SIDE;
    switch (side & 3) {
    case 0: *x = t; *y = -half; break;
    case 1: *x = half; *y = t; break;
    case 2: *x = -t; *y = half; break;
    default: *x = -half; *y = -t; break;
    }
}

/* Grid edge vertex k (0 .. 4 * 320 - 1) counter-clockwise from the SW corner. */
static uint32_t edge_vertex(int k)
{
    const int C = SIM_WORLD_CELLS;
    int side = k / C, q = k % C;
    switch (side & 3) {
    case 0: return vidx(q, 0);
    case 1: return vidx(C, q);
    case 2: return vidx(C - q, C);
    default: return vidx(0, C - q);
    }
}

static void build_skirt(mb_t *m, const sim_world_t *w, uint32_t salt)
{
    static const float half[SKIRT_RINGS] = { 168.0f, 182.0f, 205.0f, 245.0f, 310.0f, 420.0f, 600.0f, 900.0f, 1350.0f,
                                             SIM_SCENE_SKIRT_M };
    const int M = 4 * SKIRT_SIDE, E = 4 * SIM_WORLD_CELLS, ratio = SIM_WORLD_CELLS / SKIRT_SIDE;
    uint32_t first[SKIRT_RINGS];
    int r, k, q;
    for (r = 0; r < SKIRT_RINGS; r++) {
        float step = 2.0f * half[r] / (float)SKIRT_SIDE;
        first[r] = m->nv;
        for (k = 0; k < M; k++) {
            float p[3], n[3], hx, hy, L, u, v;
            ring_point(half[r], k, &p[0], &p[1]);
            p[2] = (float)terrain_base_height(w, p[0], p[1]);
            hx = (float)(terrain_base_height(w, p[0] + step, p[1]) - terrain_base_height(w, p[0] - step, p[1])) / (2.0f * step);
            hy = (float)(terrain_base_height(w, p[0], p[1] + step) - terrain_base_height(w, p[0], p[1] - step)) / (2.0f * step);
            L = sqrtf(hx * hx + hy * hy + 1.0f);
            n[0] = -hx / L; n[1] = -hy / L; n[2] = 1.0f / L;
            ground_uv(salt, p[0], p[1], &u, &v);
            mb_vert(m, p, n, u, v);
        }
    }
    if (m->err != LRV_OK) return;
    mb_begin(m, 0, sim_biome_params(w->biome)->base_material, SIM_CLASS_TRAVERSABLE, 1, 0);
    /* Grid edge to the first ring. */
    for (k = 0; k < M; k++) {
        uint32_t o0 = first[0] + (uint32_t)k, o1 = first[0] + (uint32_t)((k + 1) % M);
        for (q = 0; q < ratio; q++) {
            uint32_t a = edge_vertex(k * ratio + q), b = edge_vertex((k * ratio + q + 1) % E);
            mb_tri(m, b, a, q < ratio / 2 ? o0 : o1);
        }
        mb_tri(m, o0, o1, edge_vertex(k * ratio + ratio / 2));
    }
    for (r = 0; r + 1 < SKIRT_RINGS; r++)
        for (k = 0; k < M; k++) {
            uint32_t a = first[r] + (uint32_t)k, b = first[r] + (uint32_t)((k + 1) % M);
            uint32_t c = first[r + 1] + (uint32_t)k, d = first[r + 1] + (uint32_t)((k + 1) % M);
            mb_tri(m, b, a, c);
            mb_tri(m, c, d, b);
        }
    mb_end(m);
}

/* Path ribbons: cross-sections every 0.5 m, four vertices across (the
 * ragged edges and the two sides of the centre strip), each on the terrain
 * plus the path's lift; the terrain is graded level across every path, so
 * the ribbon hugs it. */
static void build_ribbons(mb_t *m, const sim_world_t *w, uint32_t salt)
{
    uint32_t p;
    for (p = 0; p < w->n_paths && m->err == LRV_OK; p++) {
        const sim_path_t *pa = &w->paths[p];
        float L = poly_length(pa->xy, pa->n), step = 0.5f;
        uint32_t ns = (uint32_t)ceilf(L / step) + 1u, k, first = m->nv;
        float cw = pa->centre_material ? pa->centre_half_width : 0.3f * pa->half_width;
        int part;
        if (pa->n < 2 || L < 1.0f) continue;
        for (k = 0; k < ns; k++) {
            float pt[2], t[2], nx, ny, off[4];
            int q;
            poly_at(pa->xy, pa->n, L * (float)k / (float)(ns - 1u), pt, t);
            nx = -t[1];
            ny = t[0];
            off[0] = -path_edge(w, p, pt[0] - nx * pa->half_width, pt[1] - ny * pa->half_width, -1.0f);
            off[1] = -cw;
            off[2] = cw;
            off[3] = path_edge(w, p, pt[0] + nx * pa->half_width, pt[1] + ny * pa->half_width, 1.0f);
            for (q = 0; q < 4; q++) {
                float v[3], n[3], n2[3], u, vv;
                v[0] = pt[0] + nx * off[q];
                v[1] = pt[1] + ny * off[q];
                v[2] = sim_world_height(w, v[0], v[1]) + pa->lift_m;
                /* Smooth normal: the mean of the triangles round the vertex. */
                sim_world_normal(w, v[0] + 0.3f, v[1] + 0.3f, n);
                sim_world_normal(w, v[0] - 0.3f, v[1] - 0.3f, n2);
                n[0] += n2[0]; n[1] += n2[1]; n[2] += n2[2];
                sim_world_normal(w, v[0] + 0.3f, v[1] - 0.3f, n2);
                n[0] += n2[0]; n[1] += n2[1]; n[2] += n2[2];
                sim_world_normal(w, v[0] - 0.3f, v[1] + 0.3f, n2);
                n[0] += n2[0]; n[1] += n2[1]; n[2] += n2[2];
                {
                    float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                    n[0] /= l; n[1] /= l; n[2] /= l;
                }
                ground_uv(salt, v[0], v[1], &u, &vv);
                mb_vert(m, v, n, u, vv);
            }
        }
        /* Outer quads in the path's material, the middle one in the centre
         * strip's (the same material unless a two-track). */
        for (part = 0; part < 2; part++) {
            uint8_t mat = part == 0 ? pa->material : (pa->centre_material ? pa->centre_material : pa->material);
            if (part == 1 && mat == pa->material) continue;
            mb_begin(m, 0, mat, SIM_CLASS_TRAVERSABLE, 0, 0);
            for (k = 0; k + 1 < ns; k++) {
                uint32_t a = first + 4u * k, b = a + 4u;
                int q;
                for (q = 0; q < 3; q++) {
                    int centre = q == 1;
                    if ((part == 0) == (centre && pa->centre_material && pa->centre_material != pa->material)) continue;
                    /* q runs right to left, b is the next section forward:
                     * counter-clockwise from above. */
                    mb_tri(m, a + (uint32_t)q, b + (uint32_t)q, b + (uint32_t)q + 1u);
                    mb_tri(m, a + (uint32_t)q, b + (uint32_t)q + 1u, a + (uint32_t)q + 1u);
                }
            }
            mb_end(m);
        }
    }
}

/* ---- scene --------------------------------------------------------------------------- */

lrv_status_t sim_world_build_scene(const sim_world_t *w, sim_scene_t *s)
{
    mb_t m;
    ico_t ico1, ico2;
    mesh_ctx_t mc;
    uint32_t salt, o;
    int mat;
    lrv_status_t st;
    if (!w || !s) return LRV_ERR_ARG;
    memset(s, 0, sizeof *s);
    if (!w->height || !w->diag || !w->tri_mat) return LRV_ERR_STATE;
    mb_init(&m);
    st = ico_build(&ico1, 1);
    if (st != LRV_OK) return st;
    st = ico_build(&ico2, 2);
    if (st != LRV_OK) { ico_free(&ico1); return st; }
    mc.ico1 = &ico1;
    mc.ico2 = &ico2;
    salt = (uint32_t)sim_hash64(w->seed, 0x9a0d5ull);
    build_terrain(&m, w, salt);
    build_skirt(&m, w, salt);
    build_ribbons(&m, w, salt);
    for (o = 0; o < w->n_obstacles && m.err == LRV_OK; o++) mesh_obstacle(&m, &mc, w, &w->obstacles[o]);
    ico_free(&ico1);
    ico_free(&ico2);
    if (m.err != LRV_OK) { mb_release(&m); return m.err; }
    s->vertices = m.v;
    s->n_vertices = m.nv;
    s->indices = m.idx;
    s->n_indices = m.ni;
    s->batches = m.b;
    s->n_batches = m.nb;
    s->light = w->light;
    for (mat = SIM_MAT_GRASS; mat < SIM_MAT_COUNT; mat++) {
        st = sim_texture_generate(&s->textures[mat], (sim_material_t)mat, w->biome, &w->look);
        if (st != LRV_OK) { sim_scene_free(s); return st; }
    }
    return LRV_OK;
}
