/* sim_world_place.c - obstacles: the world's growable arrays, the parameters
 * of each kind, placement with keep-outs, the courses' structures (hedges,
 * the cul-de-sac wood, the tall-grass barrier), tall-grass patches, random
 * scatter, and settling everything onto the final terrain. */
#include "sim/sim_world_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- growable arrays --------------------------------------------------------- */

lrv_status_t gen_add_path(sim_gen_t *g, float *xy, uint32_t n, float half_width, uint8_t material, uint8_t on_course)
{
    sim_world_t *w = g->w;
    if (w->n_paths == g->cap_paths) {
        uint32_t nc = g->cap_paths ? g->cap_paths * 2u : 16u;
        sim_path_t *np = realloc(w->paths, nc * sizeof *np);
        if (!np) { free(xy); return LRV_ERR_SIZE; }
        w->paths = np;
        g->cap_paths = nc;
    }
    memset(&w->paths[w->n_paths], 0, sizeof w->paths[w->n_paths]);
    w->paths[w->n_paths].xy = xy;
    w->paths[w->n_paths].n = n;
    w->paths[w->n_paths].half_width = half_width;
    w->paths[w->n_paths].material = material;
    w->paths[w->n_paths].on_course = on_course;
    /* Course paths lie on top where paths cross. */
    w->paths[w->n_paths].lift_m = on_course ? 0.035f : 0.02f + 0.003f * (float)(w->n_paths % 4u);
    w->n_paths++;
    return LRV_OK;
}

sim_obstacle_t *gen_add_obstacle(sim_gen_t *g, uint8_t kind, uint8_t material, float x, float y, float yaw)
{
    sim_world_t *w = g->w;
    sim_obstacle_t *o;
    if (w->n_obstacles >= 65535u) return NULL;
    if (w->n_obstacles == g->cap_obstacles) {
        uint32_t nc = g->cap_obstacles ? g->cap_obstacles * 2u : 1024u;
        sim_obstacle_t *no = realloc(w->obstacles, nc * sizeof *no);
        if (!no) return NULL;
        w->obstacles = no;
        g->cap_obstacles = nc;
    }
    o = &w->obstacles[w->n_obstacles];
    memset(o, 0, sizeof *o);
    o->id = (uint16_t)(w->n_obstacles + 1u);
    o->kind = kind;
    o->material = material;
    o->cls = SIM_CLASS_LETHAL;
    o->x = x;
    o->y = y;
    o->yaw = yaw;
    o->first_shape = w->n_shapes;
    o->seed = sim_hash64(w->seed ^ 0x0b57ac1e5ull, o->id);
    w->n_obstacles++;
    return o;
}

lrv_status_t gen_add_shape(sim_gen_t *g, uint8_t kind, float cx, float cy, float hx, float hy, float yaw)
{
    sim_world_t *w = g->w;
    sim_obstacle_t *o;
    sim_shape_t *s;
    if (w->n_obstacles == 0) return LRV_ERR_STATE;
    if (w->n_shapes == g->cap_shapes) {
        uint32_t nc = g->cap_shapes ? g->cap_shapes * 2u : 2048u;
        sim_shape_t *ns = realloc(w->shapes, nc * sizeof *ns);
        if (!ns) return LRV_ERR_SIZE;
        w->shapes = ns;
        g->cap_shapes = nc;
    }
    o = &w->obstacles[w->n_obstacles - 1];
    s = &w->shapes[w->n_shapes];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->c[0] = cx;
    s->c[1] = cy;
    s->half[0] = hx;
    s->half[1] = kind == SIM_SHAPE_CYLINDER ? hx : hy;
    s->yaw = kind == SIM_SHAPE_CYLINDER ? 0.0f : yaw;
    s->object_id = o->id;
    w->n_shapes++;
    o->n_shapes++;
    return LRV_OK;
}

lrv_status_t gen_add_feat(sim_gen_t *g, uint8_t type, const float *xy, uint32_t n, float side, float depth, float offset)
{
    feat_t *f;
    if (g->n_feats >= GEN_MAX_FEATS) return LRV_ERR_SIZE;
    f = &g->feats[g->n_feats];
    f->xy = malloc(2u * n * sizeof *f->xy);
    if (!f->xy) return LRV_ERR_SIZE;
    memcpy(f->xy, xy, 2u * n * sizeof *f->xy);
    f->n = n;
    f->type = type;
    f->side = side;
    f->depth = depth;
    f->offset = offset;
    g->n_feats++;
    return LRV_OK;
}

/* Drops obstacles (and their shapes) back to the first n. */
static void rollback(sim_gen_t *g, uint32_t n_obstacles, uint32_t n_shapes)
{
    g->w->n_obstacles = n_obstacles;
    g->w->n_shapes = n_shapes;
}

/* ---- capsule tests ------------------------------------------------------------- */

static float segseg_dist(float ax, float ay, float bx, float by, float cx, float cy, float dx, float dy)
{
    /* Proper intersection gives 0; otherwise the best endpoint distance. */
    float d1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    float d2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax);
    float d3 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx);
    float d4 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx);
    float m;
    if (((d1 > 0.0f && d2 < 0.0f) || (d1 < 0.0f && d2 > 0.0f)) && ((d3 > 0.0f && d4 < 0.0f) || (d3 < 0.0f && d4 > 0.0f)))
        return 0.0f;
    m = seg_dist(ax, ay, cx, cy, dx, dy);
    m = fminf(m, seg_dist(bx, by, cx, cy, dx, dy));
    m = fminf(m, seg_dist(cx, cy, ax, ay, bx, by));
    return fminf(m, seg_dist(dx, dy, ax, ay, bx, by));
}

/* 1 when capsule (a-b, r) keeps gap from every capsule of s (r + gap <= 8). */
static int capsule_clear(const capset_t *s, float ax, float ay, float bx, float by, float r, float gap)
{
    float L = hypotf(bx - ax, by - ay);
    int ns = 1 + (int)(L / 6.0f), q;
    for (q = 0; q <= ns; q++) {
        float t = (float)q / (float)ns, px = ax + t * (bx - ax), py = ay + t * (by - ay);
        int bxi = (int)floorf((px - CAPS_ORIGIN_M) / CAPS_BUCKET_M), byi = (int)floorf((py - CAPS_ORIGIN_M) / CAPS_BUCKET_M);
        int32_t k;
        if (bxi < 0) bxi = 0;
        if (byi < 0) byi = 0;
        if (bxi >= CAPS_NB) bxi = CAPS_NB - 1;
        if (byi >= CAPS_NB) byi = CAPS_NB - 1;
        for (k = s->head[byi * CAPS_NB + bxi]; k >= 0; k = s->link_next[k]) {
            const caps_t *c = &s->c[s->link_item[k]];
            if (segseg_dist(ax, ay, bx, by, c->x0, c->y0, c->x1, c->y1) < c->r + r + gap) return 0;
        }
    }
    return 1;
}

/* ---- kinds ---------------------------------------------------------------------------- */

typedef struct {
    float size[4];
    float yaw;
    uint8_t variant, material;
    float r_shape;          /* collision footprint: capsule radius round the axis */
    float r_space;          /* spacing footprint */
    float axis_half;        /* half length of the axis (along yaw), 0 for discs */
} proto_t;

static void make_proto(const sim_gen_t *g, sim_rng_t *r, uint8_t kind, float size, proto_t *p)
{
    memset(p, 0, sizeof *p);
    p->yaw = (float)sim_rng_range(r, -SIM_PI, SIM_PI);
    switch (kind) {
    case SIM_OBJ_TREE: {
        float H = size;
        p->variant = sim_rng_unit(r) < g->bp->conifer_share ? 1 : 0;
        p->material = SIM_MAT_BARK;
        p->size[0] = H;
        if (p->variant) {
            p->size[1] = H * (float)sim_rng_range(r, 0.15, 0.22);
            p->size[2] = 0.07f + 0.010f * H;
            p->size[3] = (float)sim_rng_range(r, 0.4, 1.2);
            p->r_shape = 0.55f * p->size[1];
            p->r_space = 0.75f * p->size[1];
        } else {
            p->size[1] = H * (float)sim_rng_range(r, 0.22, 0.32);
            p->size[2] = 0.08f + 0.012f * H;
            p->size[3] = fmaxf(2.3f, H * (float)sim_rng_range(r, 0.32, 0.45));
            p->r_shape = p->size[2];
            p->r_space = fmaxf(p->size[2] + 0.6f, 0.45f * p->size[1]);
        }
        break;
    }
    case SIM_OBJ_BUSH:
        p->material = SIM_MAT_FOLIAGE;
        p->size[0] = size;
        p->size[1] = size * (float)sim_rng_range(r, 0.9, 1.3);
        p->r_shape = size;
        p->r_space = size;
        break;
    case SIM_OBJ_SCRUB:
        p->material = SIM_MAT_SCRUB;
        p->size[0] = size;
        p->size[1] = clampf((float)sim_rng_range(r, 0.8, 1.3) * (0.6f + 0.7f * size), 0.8f, 1.8f);
        p->r_shape = 0.85f * size;
        p->r_space = 0.8f * size;
        break;
    case SIM_OBJ_ROCK:
        p->material = SIM_MAT_ROCK;
        p->size[0] = size;
        p->size[1] = size * (float)sim_rng_range(r, 0.5, 0.9);
        p->r_shape = 1.2f * size;
        p->r_space = 1.2f * size;
        break;
    case SIM_OBJ_LOG:
        p->material = SIM_MAT_LOG_WOOD;
        p->size[0] = size;
        p->size[1] = (float)sim_rng_range(r, 0.12, 0.3);
        p->r_shape = p->size[1];
        p->r_space = p->size[1] + 0.3f;
        p->axis_half = 0.5f * size;
        break;
    default:
        p->r_shape = size;
        p->r_space = size;
        break;
    }
}

/* Collision shapes of a single-body kind, local heights above its base. */
static lrv_status_t add_body_shapes(sim_gen_t *g, uint8_t kind, const proto_t *p, float x, float y)
{
    lrv_status_t st = LRV_OK;
    sim_shape_t *s;
    float hz = 0.0f, cz = 0.0f;
    switch (kind) {
    case SIM_OBJ_TREE:
        st = gen_add_shape(g, SIM_SHAPE_CYLINDER, x, y, p->size[2], 0.0f, 0.0f);
        hz = 0.4f * p->size[0]; cz = hz;
        if (st == LRV_OK) {
            s = &g->w->shapes[g->w->n_shapes - 1];
            s->c[2] = cz; s->half[2] = hz;
        }
        if (st == LRV_OK && p->variant) {
            /* The conifer's lowest tiers reach the ground. */
            st = gen_add_shape(g, SIM_SHAPE_CYLINDER, x, y, 0.55f * p->size[1], 0.0f, 0.0f);
            if (st == LRV_OK) {
                s = &g->w->shapes[g->w->n_shapes - 1];
                s->c[2] = 1.1f; s->half[2] = 1.1f;
            }
        }
        return st;
    case SIM_OBJ_BUSH:
        st = gen_add_shape(g, SIM_SHAPE_CYLINDER, x, y, p->size[0], 0.0f, 0.0f);
        hz = 0.5f * p->size[1] + 0.05f;
        break;
    case SIM_OBJ_SCRUB:
        st = gen_add_shape(g, SIM_SHAPE_CYLINDER, x, y, 0.85f * p->size[0], 0.0f, 0.0f);
        hz = 0.5f * p->size[1] + 0.05f;
        break;
    case SIM_OBJ_ROCK:
        st = gen_add_shape(g, SIM_SHAPE_CYLINDER, x, y, 1.2f * p->size[0], 0.0f, 0.0f);
        hz = 0.5f * (p->size[1] + 0.4f * p->size[0]);
        break;
    case SIM_OBJ_LOG:
        st = gen_add_shape(g, SIM_SHAPE_BOX, x, y, 0.5f * p->size[0], p->size[1], p->yaw);
        hz = p->size[1] + 0.05f;
        break;
    default:
        return LRV_ERR_ARG;
    }
    if (st == LRV_OK) {
        s = &g->w->shapes[g->w->n_shapes - 1];
        s->c[2] = hz;
        s->half[2] = hz;
    }
    return st;
}

static int in_world(float x, float y, float r)
{
    float lim = SIM_WORLD_HALF_M - 2.0f - r;
    return fabsf(x) <= lim && fabsf(y) <= lim;
}

/* Places a proto at (x, y) after the keep-out tests. */
static int place_proto(sim_gen_t *g, uint8_t kind, const proto_t *p, float x, float y, float open_gap, float placed_gap)
{
    float c = cosf(p->yaw), s = sinf(p->yaw);
    float ax = x - c * p->axis_half, ay = y - s * p->axis_half, bx = x + c * p->axis_half, by = y + s * p->axis_half;
    sim_obstacle_t *o;
    if (!in_world(x, y, p->axis_half + p->r_space)) return 0;
    if (!capsule_clear(&g->corridor, ax, ay, bx, by, p->r_shape, 0.0f)) return 0;
    if (!capsule_clear(&g->open, ax, ay, bx, by, p->r_shape, open_gap)) return 0;
    if (!capsule_clear(&g->placed, ax, ay, bx, by, p->r_space, placed_gap)) return 0;
    o = gen_add_obstacle(g, kind, p->material, x, y, p->yaw);
    if (!o) return 0;
    memcpy(o->size, p->size, sizeof o->size);
    o->variant = p->variant;
    if (add_body_shapes(g, kind, p, x, y) != LRV_OK) {
        g->w->n_obstacles--;
        return 0;
    }
    if (capset_add(&g->placed, ax, ay, bx, by, p->r_space) != LRV_OK) return 0;
    return 1;
}

int gen_try_place(sim_gen_t *g, sim_rng_t *r, uint8_t kind, float x, float y, float size, float open_gap, float placed_gap)
{
    proto_t p;
    make_proto(g, r, kind, size, &p);
    return place_proto(g, kind, &p, x, y, open_gap, placed_gap);
}

int gen_place_rock(sim_gen_t *g, float x, float y, float yaw, float radius, float height)
{
    proto_t p;
    memset(&p, 0, sizeof p);
    p.yaw = yaw;
    p.material = SIM_MAT_ROCK;
    p.size[0] = radius;
    p.size[1] = height;
    p.r_shape = 1.2f * radius;     /* as make_proto's rocks */
    p.r_space = 1.2f * radius;
    return place_proto(g, SIM_OBJ_ROCK, &p, x, y, 0.0f, -100.0f);
}

/* ---- structures ----------------------------------------------------------------------- */

/* Obstacles along one side of a polyline, their edge at offset from it.
 * share >= 2: a closed hedge of two staggered rows; otherwise the share of
 * the edge that is lined. */
static void place_lining(sim_gen_t *g, const feat_t *f, sim_rng_t *r)
{
    float L = poly_length(f->xy, f->n), s;
    int dense = f->depth >= 2.0f, row;
    for (row = 0; row < (dense ? 2 : 1); row++) {
        s = row ? 0.7f : 0.0f;
        while (s < L) {
            float p[2], t[2], nx, ny, R, rs, off, x, y;
            uint8_t kind;
            proto_t pr;
            poly_at(f->xy, f->n, s, p, t);
            nx = -t[1] * f->side;
            ny = t[0] * f->side;
            if (!dense && sim_rng_unit(r) > f->depth) { s += (float)sim_rng_range(r, 1.0, 3.0); continue; }
            kind = (dense ? sim_rng_unit(r) < 0.55 : sim_rng_unit(r) < 0.8) ? SIM_OBJ_SCRUB : SIM_OBJ_BUSH;
            R = (float)sim_rng_range(r, 0.6, 1.15);
            make_proto(g, r, kind, R, &pr);
            rs = pr.r_shape;
            off = f->offset + rs + (row ? 1.5f : 0.0f) + (dense ? 0.0f : (float)sim_rng_range(r, 0.0, 0.6));
            x = p[0] + nx * off;
            y = p[1] + ny * off;
            /* A hedge's own members overlap on purpose: no spacing test. */
            place_proto(g, kind, &pr, x, y, -0.02f, dense ? -100.0f : 0.1f);
            s += dense ? 1.45f * rs : 2.0f * rs + (float)sim_rng_range(r, 0.3, 2.5);
        }
    }
}

static int point_in_poly(const float *xy, uint32_t n, float x, float y)
{
    uint32_t i, j;
    int in = 0;
    for (i = 0, j = n - 1; i < n; j = i++) {
        float xi = xy[2 * i], yi = xy[2 * i + 1], xj = xy[2 * j], yj = xy[2 * j + 1];
        if (((yi > y) != (yj > y)) && (x < (xj - xi) * (y - yi) / (yj - yi) + xi)) in = !in;
    }
    return in;
}

/* The dense wood round the cul-de-sac. */
static void place_zone(sim_gen_t *g, const feat_t *f, sim_rng_t *r)
{
    float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f, area = 0.0f;
    uint32_t i, j;
    static const struct { uint8_t kind; float per_ha, lo, hi; } mix[3] = {
        { SIM_OBJ_TREE, 110.0f, 7.0f, 18.0f },
        { SIM_OBJ_SCRUB, 220.0f, 0.6f, 1.4f },
        { SIM_OBJ_BUSH, 90.0f, 0.7f, 1.5f },
    };
    for (i = 0, j = f->n - 1; i < f->n; j = i++) {
        x0 = fminf(x0, f->xy[2 * i]); x1 = fmaxf(x1, f->xy[2 * i]);
        y0 = fminf(y0, f->xy[2 * i + 1]); y1 = fmaxf(y1, f->xy[2 * i + 1]);
        area += f->xy[2 * j] * f->xy[2 * i + 1] - f->xy[2 * i] * f->xy[2 * j + 1];
    }
    area = 0.5f * fabsf(area);
    for (i = 0; i < 3; i++) {
        uint32_t want = (uint32_t)(mix[i].per_ha * f->depth * area / 10000.0f), got = 0, tries = 0;
        while (got < want && tries < want * 6u) {
            float x = (float)sim_rng_range(r, x0, x1), y = (float)sim_rng_range(r, y0, y1);
            tries++;
            if (!point_in_poly(f->xy, f->n, x, y)) continue;
            got += (uint32_t)gen_try_place(g, r, mix[i].kind, x, y, (float)sim_rng_range(r, mix[i].lo, mix[i].hi), 0.0f, 0.05f);
        }
    }
}

/* Adds one tall-grass clump (a cylinder shape) to the current patch. */
static int add_clump(sim_gen_t *g, float x, float y, float rc, float h)
{
    sim_shape_t *s;
    if (!in_world(x, y, rc)) return 0;
    if (!capset_clear(&g->corridor, x, y, rc, 0.0f)) return 0;
    if (!capset_clear(&g->open, x, y, rc, 0.0f)) return 0;
    if (gen_add_shape(g, SIM_SHAPE_CYLINDER, x, y, rc, 0.0f, 0.0f) != LRV_OK) return 0;
    s = &g->w->shapes[g->w->n_shapes - 1];
    s->c[2] = 0.5f * h;
    s->half[2] = 0.5f * h;
    return 1;
}

/* The barrier: clumps on a jittered lattice across the band, one obstacle per
 * 12 m of band. */
static lrv_status_t place_barrier(sim_gen_t *g, const feat_t *f, sim_rng_t *r)
{
    float L = poly_length(f->xy, f->n), s, seg_start = 0.0f;
    const float step = 0.85f;
    sim_obstacle_t *o = NULL;
    uint32_t i;
    float hmean = (float)sim_rng_range(r, 1.4, 1.9);
    for (s = 0.0f; s <= L; s += step) {
        float p[2], t[2], q;
        if (!o || s - seg_start >= 12.0f) {
            if (o && o->n_shapes == 0) g->w->n_obstacles--;
            o = gen_add_obstacle(g, SIM_OBJ_TALL_GRASS, SIM_MAT_TALL_GRASS, 0.0f, 0.0f, 0.0f);
            if (!o) return LRV_ERR_SIZE;
            o->size[0] = hmean;
            seg_start = s;
        }
        poly_at(f->xy, f->n, s, p, t);
        for (q = -0.5f * f->depth; q <= 0.5f * f->depth + 1e-3f; q += step) {
            float jx = (float)sim_rng_range(r, -0.22, 0.22), jy = (float)sim_rng_range(r, -0.22, 0.22);
            float x = p[0] - t[1] * q + jx, y = p[1] + t[0] * q + jy;
            float h = hmean * (float)sim_rng_range(r, 0.8, 1.15);
            add_clump(g, x, y, (float)sim_rng_range(r, 0.55, 0.68), h);
        }
    }
    if (o && o->n_shapes == 0) g->w->n_obstacles--;
    /* Keep scatter off the band. */
    for (i = 0; i + 1 < f->n; i++) {
        lrv_status_t st = capset_add(&g->placed, f->xy[2 * i], f->xy[2 * i + 1], f->xy[2 * i + 2], f->xy[2 * i + 3],
                                     0.5f * f->depth + 0.7f);
        if (st != LRV_OK) return st;
    }
    return LRV_OK;
}

lrv_status_t gen_place_structures(sim_gen_t *g)
{
    sim_rng_t r;
    uint32_t k;
    int pass;
    lrv_status_t st = LRV_OK;
    sim_rng_seed(&r, g->w->seed, 0x57a0c7ull);
    /* Barriers first, then hedges and linings, then the woods round them. */
    for (pass = 0; pass < 3 && st == LRV_OK; pass++)
        for (k = 0; k < g->n_feats && st == LRV_OK; k++) {
            const feat_t *f = &g->feats[k];
            if (pass == 0 && f->type == FEAT_BARRIER) st = place_barrier(g, f, &r);
            if (pass == 1 && f->type == FEAT_LINING) place_lining(g, f, &r);
            if (pass == 2 && f->type == FEAT_ZONE) place_zone(g, f, &r);
        }
    return st;
}

/* ---- tall-grass patches and scatter ------------------------------------------------------- */

static void place_grass_patch(sim_gen_t *g, sim_rng_t *r)
{
    uint32_t n0 = g->w->n_obstacles, s0 = g->w->n_shapes, k;
    float cx = (float)sim_rng_range(r, -145.0, 145.0), cy = (float)sim_rng_range(r, -145.0, 145.0);
    float R = (float)sim_rng_range(r, 3.0, 8.0), hmean = (float)sim_rng_range(r, 1.2, 1.9), x, y;
    uint32_t salt = (uint32_t)sim_rng_u64(r);
    sim_obstacle_t *o;
    if (!capset_clear(&g->placed, cx, cy, R * 1.4f, 0.5f)) return;
    o = gen_add_obstacle(g, SIM_OBJ_TALL_GRASS, SIM_MAT_TALL_GRASS, cx, cy, 0.0f);
    if (!o) return;
    o->size[0] = hmean;
    for (y = cy - 1.4f * R; y <= cy + 1.4f * R; y += 0.85f)
        for (x = cx - 1.4f * R; x <= cx + 1.4f * R; x += 0.85f) {
            float a = atan2f(y - cy, x - cx), d = hypotf(x - cx, y - cy);
            float edge = R * (1.0f + 0.35f * (float)sim_noise_grad2(cosf(a) * 1.5 + 3.0, sinf(a) * 1.5, salt));
            float jx = (float)sim_rng_range(r, -0.22, 0.22), jy = (float)sim_rng_range(r, -0.22, 0.22);
            float h = hmean * (float)sim_rng_range(r, 0.8, 1.15), rc = (float)sim_rng_range(r, 0.55, 0.68);
            if (d > edge) continue;
            if (!capset_clear(&g->placed, x + jx, y + jy, rc, 0.0f)) continue;
            add_clump(g, x + jx, y + jy, rc, h);
        }
    if (o->n_shapes < 8) { rollback(g, n0, s0); return; }
    for (k = o->first_shape; k < o->first_shape + o->n_shapes; k++) {
        const sim_shape_t *s = &g->w->shapes[k];
        if (capset_add(&g->placed, s->c[0], s->c[1], s->c[0], s->c[1], s->half[0]) != LRV_OK) return;
    }
}

lrv_status_t gen_place_scatter(sim_gen_t *g)
{
    const sim_biome_params_t *bp = g->bp;
    sim_rng_t r;
    int l, k;
    sim_rng_seed(&r, g->w->seed, 0x5ca77e5ull + (uint64_t)g->w->biome);
    for (k = 0; k < bp->grass_patches; k++) place_grass_patch(g, &r);
    for (l = 0; l < bp->n_scatter; l++) {
        const sim_scatter_layer_t *sl = &bp->scatter[l];
        uint32_t want = (uint32_t)(sl->per_ha * SIM_WORLD_SIZE_M * SIM_WORLD_SIZE_M / 10000.0f), got = 0, tries = 0;
        uint32_t salt = (uint32_t)sim_rng_u64(&r);
        while (got < want && tries < want * 8u) {
            float x = (float)sim_rng_range(&r, -157.0, 157.0), y = (float)sim_rng_range(&r, -157.0, 157.0);
            float size = (float)sim_rng_range(&r, sl->size_min, sl->size_max);
            tries++;
            if (sl->cluster_m > 0.0f) {
                double m = 0.5 + 0.9 * sim_noise_fbm2(x / sl->cluster_m, y / sl->cluster_m, 3, 2.0, 0.5, salt);
                m = clampd(m, 0.0, 1.0);
                if (sim_rng_unit(&r) > pow(m, sl->cluster_sharp)) continue;
            }
            got += (uint32_t)gen_try_place(g, &r, sl->kind, x, y, size, 0.3f,
                                           sl->kind == SIM_OBJ_TREE ? 0.3f : 0.15f);
        }
    }
    return LRV_OK;
}

/* ---- tree canopies ------------------------------------------------------------------------------ */

void tree_canopy(const sim_obstacle_t *o, tree_blobs_t *b)
{
    sim_rng_t r;
    float H = o->size[0], Rc = o->size[1], hb = o->size[3];
    float ch = 0.5f * (hb + H), vr = 0.5f * (H - hb);
    int k;
    sim_rng_seed(&r, o->seed, 0xb10b5ull);
    memset(b, 0, sizeof *b);
    b->n = 4 + (int)sim_rng_below(&r, 3);
    for (k = 0; k < b->n; k++) {
        /* A core and lobes round it at irregular angles and heights. */
        float a = (float)sim_rng_range(&r, 0.0, 2.0 * SIM_PI), d = k == 0 ? 0.0f : Rc * (float)sim_rng_range(&r, 0.35, 0.62);
        float sr = k == 0 ? 0.66f : (float)sim_rng_range(&r, 0.38, 0.55);
        b->r[k][0] = Rc * sr;
        b->r[k][1] = Rc * sr * (float)sim_rng_range(&r, 0.85, 1.15);
        b->r[k][2] = fminf(vr * (k == 0 ? 0.9f : 0.7f), b->r[k][0] * 1.1f);
        b->c[k][0] = d * cosf(a);
        b->c[k][1] = d * sinf(a);
        b->c[k][2] = ch + (k == 0 ? 0.0f : (float)sim_rng_range(&r, -0.5, 0.45) * vr);
        /* Never below the canopy base, never above the top. */
        if (b->c[k][2] - b->r[k][2] < hb) b->c[k][2] = hb + b->r[k][2];
        if (b->c[k][2] + b->r[k][2] > H) b->r[k][2] = fmaxf(0.3f, H - b->c[k][2]);
    }
}

/* ---- settling ----------------------------------------------------------------------------------- */

/* Lowest ground under a disc or a yawed rectangle: boundary samples every
 * 0.25 m, the centre and every mesh vertex inside. */
static float ground_min_disc(const sim_world_t *w, float x, float y, float r)
{
    float m = sim_world_height(w, x, y);
    int k, n = 8 + (int)(2.0f * (float)SIM_PI * r / 0.1f), i, j;
    for (k = 0; k < n; k++) {
        float a = 2.0f * (float)SIM_PI * (float)k / (float)n;
        m = fminf(m, sim_world_height(w, x + r * cosf(a), y + r * sinf(a)));
    }
    for (j = (int)floorf(y - r); j <= (int)ceilf(y + r); j++)
        for (i = (int)floorf(x - r); i <= (int)ceilf(x + r); i++)
            if (hypotf((float)i - x, (float)j - y) <= r) m = fminf(m, sim_world_height(w, (float)i, (float)j));
    return m;
}

static float ground_min_rect(const sim_world_t *w, float x, float y, float yaw, float hl, float hw)
{
    float c = cosf(yaw), s = sinf(yaw), m = sim_world_height(w, x, y), a, b;
    int i, j;
    for (a = -hl; a <= hl + 1e-4f; a += fminf(0.1f, hl)) {
        m = fminf(m, sim_world_height(w, x + c * a - s * hw, y + s * a + c * hw));
        m = fminf(m, sim_world_height(w, x + c * a + s * hw, y + s * a - c * hw));
    }
    for (b = -hw; b <= hw + 1e-4f; b += fminf(0.1f, hw)) {
        m = fminf(m, sim_world_height(w, x + c * hl - s * b, y + s * hl + c * b));
        m = fminf(m, sim_world_height(w, x - c * hl - s * b, y - s * hl + c * b));
    }
    for (j = (int)floorf(y - hl - hw); j <= (int)ceilf(y + hl + hw); j++)
        for (i = (int)floorf(x - hl - hw); i <= (int)ceilf(x + hl + hw); i++) {
            float dx = (float)i - x, dy = (float)j - y;
            if (fabsf(c * dx + s * dy) <= hl && fabsf(-s * dx + c * dy) <= hw)
                m = fminf(m, sim_world_height(w, (float)i, (float)j));
        }
    return m;
}

static void extend_bottoms(sim_world_t *w);

void gen_settle(sim_gen_t *g)
{
    sim_world_t *w = g->w;
    uint32_t o, k;
    for (o = 0; o < w->n_obstacles; o++) {
        sim_obstacle_t *ob = &w->obstacles[o];
        float z = 0.0f;
        switch (ob->kind) {
        case SIM_OBJ_TREE: z = ground_min_disc(w, ob->x, ob->y, ob->size[2] + 0.05f) - 0.12f; break;
        case SIM_OBJ_BUSH: z = ground_min_disc(w, ob->x, ob->y, 0.7f * ob->size[0]) - 0.12f; break;
        case SIM_OBJ_SCRUB: z = ground_min_disc(w, ob->x, ob->y, 0.6f * ob->size[0]) - 0.1f; break;
        case SIM_OBJ_ROCK: z = ground_min_disc(w, ob->x, ob->y, 0.9f * ob->size[0]) - 0.4f * ob->size[0]; break;
        case SIM_OBJ_LOG: z = ground_min_rect(w, ob->x, ob->y, ob->yaw, 0.5f * ob->size[0], ob->size[1]) - 0.1f; break;
        case SIM_OBJ_BUILDING:
        case SIM_OBJ_VEHICLE:
            z = ground_min_rect(w, ob->x, ob->y, ob->yaw, 0.5f * ob->size[0], 0.5f * ob->size[1]) -
                (ob->kind == SIM_OBJ_BUILDING ? 0.3f : 0.03f);
            break;
        default: break;
        }
        if (ob->kind == SIM_OBJ_TALL_GRASS || ob->kind == SIM_OBJ_FENCE) {
            /* Every clump and fence section stands on its own ground. */
            float zmin = 1e30f;
            for (k = ob->first_shape; k < ob->first_shape + ob->n_shapes; k++) {
                sim_shape_t *s = &w->shapes[k];
                float zs;
                if (s->kind == SIM_SHAPE_CYLINDER) {
                    zs = ground_min_disc(w, s->c[0], s->c[1], s->half[0]) - 0.1f;
                    s->c[2] += zs;
                } else {
                    /* A fence section: from the lowest ground to the top of
                     * its higher post. */
                    float c = cosf(s->yaw), sn = sinf(s->yaw), hl = s->half[0] - 0.06f, top;
                    float g0 = sim_world_height(w, s->c[0] - c * hl, s->c[1] - sn * hl);
                    float g1 = sim_world_height(w, s->c[0] + c * hl, s->c[1] + sn * hl);
                    zs = ground_min_rect(w, s->c[0], s->c[1], s->yaw, s->half[0], s->half[1]) - 0.15f;
                    top = fmaxf(g0, g1) + ob->size[0] + 0.02f;
                    s->c[2] = 0.5f * (zs + top);
                    s->half[2] = 0.5f * (top - zs);
                }
                zmin = fminf(zmin, zs);
            }
            ob->z = ob->n_shapes ? zmin : 0.0f;
            if (ob->n_shapes) {
                /* Reference point: the first element. */
                ob->x = w->shapes[ob->first_shape].c[0];
                ob->y = w->shapes[ob->first_shape].c[1];
            }
            continue;
        }
        ob->z = z;
        if (ob->kind == SIM_OBJ_LOG && ob->n_shapes == 1) {
            /* The log follows the ground from end to end (mesh_log). */
            sim_shape_t *s = &w->shapes[ob->first_shape];
            float c = cosf(ob->yaw), sn = sinf(ob->yaw), hl = 0.5f * ob->size[0];
            float top = fmaxf(sim_world_height(w, ob->x - c * hl, ob->y - sn * hl), sim_world_height(w, ob->x + c * hl, ob->y + sn * hl)) +
                        1.75f * ob->size[1] + 0.05f;
            s->c[2] = 0.5f * (z + top);
            s->half[2] = 0.5f * (top - z);
            continue;
        }
        for (k = ob->first_shape; k < ob->first_shape + ob->n_shapes; k++) w->shapes[k].c[2] += z;
    }
    extend_bottoms(w);
}

/* Every solid reaches down to the lowest ground under its own footprint
 * (a conifer's skirt or a wide bush on a slope), its top unchanged. */
static void extend_bottoms(sim_world_t *w)
{
    uint32_t k;
    for (k = 0; k < w->n_shapes; k++) {
        sim_shape_t *s = &w->shapes[k];
        float g = s->kind == SIM_SHAPE_CYLINDER ? ground_min_disc(w, s->c[0], s->c[1], s->half[0])
                                                : ground_min_rect(w, s->c[0], s->c[1], s->yaw, s->half[0], s->half[1]);
        float top = s->c[2] + s->half[2], bottom = s->c[2] - s->half[2];
        if (bottom > g - 0.05f) bottom = g - 0.05f;
        s->c[2] = 0.5f * (top + bottom);
        s->half[2] = 0.5f * (top - bottom);
    }
}

void gen_tree_near(sim_gen_t *g)
{
    const sim_world_t *w = g->w;
    uint32_t o;
    for (o = 0; o < w->n_obstacles; o++) {
        const sim_obstacle_t *ob = &w->obstacles[o];
        float R;
        int i, j;
        if (ob->kind != SIM_OBJ_TREE && ob->kind != SIM_OBJ_BUSH) continue;
        R = ob->kind == SIM_OBJ_TREE ? 1.4f * ob->size[1] : 1.2f * ob->size[0];
        for (j = (int)floorf(ob->y - R + SIM_WORLD_HALF_M); j <= (int)ceilf(ob->y + R + SIM_WORLD_HALF_M); j++)
            for (i = (int)floorf(ob->x - R + SIM_WORLD_HALF_M); i <= (int)ceilf(ob->x + R + SIM_WORLD_HALF_M); i++) {
                float d, v;
                if (i < 0 || j < 0 || i >= SIM_WORLD_CELLS || j >= SIM_WORLD_CELLS) continue;
                d = hypotf((float)i + 0.5f - SIM_WORLD_HALF_M - ob->x, (float)j + 0.5f - SIM_WORLD_HALF_M - ob->y);
                v = 1.0f - d / R;
                if (v > g->tree_near[cidx(i, j)]) g->tree_near[cidx(i, j)] = v;
            }
    }
}
