/* sim_world_builtup.c - paths off the courses, buildings, parking lots,
 * parked vehicles and fences. */
#include "sim/sim_world_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* 1 when a polyline keeps clear of the courses' structures (the cul-de-sac
 * wood, the barriers): an extra path must not open a way through them. */
static int clear_of_structures(const sim_gen_t *g, const float *xy, uint32_t n)
{
    uint32_t k, i;
    for (k = 0; k < g->n_feats; k++) {
        const feat_t *f = &g->feats[k];
        if (f->type == FEAT_BARRIER) {
            for (i = 0; i < n; i++)
                if (poly_dist(f->xy, f->n, xy[2 * i], xy[2 * i + 1]) < 0.5f * f->depth + 10.0f) return 0;
        } else if (f->type == FEAT_ZONE) {
            /* Zones are quadrilaterals: test against the polygon grown by 8 m. */
            for (i = 0; i < n; i++) {
                float x = xy[2 * i], y = xy[2 * i + 1];
                uint32_t a, b;
                int in = 0;
                for (a = 0, b = f->n - 1; a < f->n; b = a++) {
                    float xa = f->xy[2 * a], ya = f->xy[2 * a + 1], xb = f->xy[2 * b], yb = f->xy[2 * b + 1];
                    if (((ya > y) != (yb > y)) && (x < (xb - xa) * (y - ya) / (yb - ya) + xa)) in = !in;
                }
                if (in || poly_dist(f->xy, f->n, x, y) < 8.0f) return 0;
                /* Closing edge of the polygon. */
                if (seg_dist(x, y, f->xy[0], f->xy[1], f->xy[2 * (f->n - 1)], f->xy[2 * (f->n - 1) + 1]) < 8.0f) return 0;
            }
        }
    }
    return 1;
}

static void edge_point(sim_rng_t *r, int edge, float p[2])
{
    float t = (float)sim_rng_range(r, -130.0, 130.0), e = SIM_WORLD_HALF_M - 1.0f;
    switch (edge & 3) {
    case 0: p[0] = t; p[1] = -e; break;
    case 1: p[0] = e; p[1] = t; break;
    case 2: p[0] = t; p[1] = e; break;
    default: p[0] = -e; p[1] = t; break;
    }
}

lrv_status_t gen_extra_paths(sim_gen_t *g)
{
    const sim_biome_params_t *bp = g->bp;
    sim_rng_t r;
    int k, attempt;
    sim_rng_seed(&r, g->w->seed, 0xe7a9a75ull + (uint64_t)g->w->biome);
    for (k = 0; k < bp->extra_paths; k++) {
        for (attempt = 0; attempt < 30; attempt++) {
            float ctrl[10], a[2], b[2], *xy;
            int e0 = (int)sim_rng_below(&r, 4), e1 = (e0 + 1 + (int)sim_rng_below(&r, 3)) & 3, q;
            uint32_t n;
            lrv_status_t st;
            edge_point(&r, e0, a);
            edge_point(&r, e1, b);
            if (hypotf(b[0] - a[0], b[1] - a[1]) < 120.0f) continue;
            for (q = 0; q < 5; q++) {
                float t = (float)q / 4.0f, nx = -(b[1] - a[1]), ny = b[0] - a[0], L = hypotf(nx, ny);
                float j = (q == 0 || q == 4) ? 0.0f : (float)sim_rng_range(&r, -25.0, 25.0);
                ctrl[2 * q] = a[0] + t * (b[0] - a[0]) + j * nx / L;
                ctrl[2 * q + 1] = a[1] + t * (b[1] - a[1]) + j * ny / L;
            }
            st = poly_spline(ctrl, 5, 1.0f, &xy, &n);
            if (st != LRV_OK) return st;
            if (!clear_of_structures(g, xy, n)) { free(xy); continue; }
            st = gen_add_path(g, xy, n, bp->extra_path_half_width, bp->extra_path_material, 0);
            if (st != LRV_OK) return st;
            st = capset_add_polyline(&g->open, xy, n, bp->extra_path_half_width + 0.3f);
            if (st != LRV_OK) return st;
            break;
        }
    }
    return LRV_OK;
}

/* ---- capsule tests for boxes ---------------------------------------------------- */

/* 1 when a yawed rectangle (half sizes hl along yaw, hw across) keeps gap
 * from every capsule of s.  The rectangle is covered by discs of radius
 * sqrt(2) * min(hl, hw) spaced at most 2 * min(hl, hw) along its long axis. */
static int rect_clear(const capset_t *s, float x, float y, float yaw, float hl, float hw, float gap)
{
    float c = cosf(yaw), sn = sinf(yaw), a, rr, ux, uy;
    int n, q;
    if (hl >= hw) { a = hl - hw; rr = hw; ux = c; uy = sn; }
    else { a = hw - hl; rr = hl; ux = -sn; uy = c; }
    n = 1 + (int)ceilf(a / fmaxf(rr, 0.01f));
    for (q = 0; q <= n; q++) {
        float t = -a + 2.0f * a * (float)q / (float)n;
        if (!capset_clear(s, x + ux * t, y + uy * t, rr * 1.4143f, gap)) return 0;
    }
    return 1;
}

static int in_world_rect(float x, float y, float hl, float hw)
{
    float r = hypotf(hl, hw), lim = SIM_WORLD_HALF_M - 3.0f;
    return fabsf(x) + r <= lim && fabsf(y) + r <= lim;
}

static lrv_status_t add_placed_rect(sim_gen_t *g, float x, float y, float yaw, float hl, float hw)
{
    float c = cosf(yaw), s = sinf(yaw);
    if (hl >= hw) return capset_add(&g->placed, x - c * (hl - hw), y - s * (hl - hw), x + c * (hl - hw), y + s * (hl - hw), hw * 1.4143f);
    return capset_add(&g->placed, x + s * (hw - hl), y - c * (hw - hl), x - s * (hw - hl), y + c * (hw - hl), hl * 1.4143f);
}

/* A paved path chosen at random (roads), or -1. */
static int pick_road(const sim_gen_t *g, sim_rng_t *r)
{
    uint32_t k, n = 0, pick;
    for (k = 0; k < g->w->n_paths; k++) if (g->w->paths[k].material == SIM_MAT_PAVEMENT && g->w->paths[k].n > 20) n++;
    if (n == 0) return -1;
    pick = sim_rng_below(r, n);
    for (k = 0; k < g->w->n_paths; k++)
        if (g->w->paths[k].material == SIM_MAT_PAVEMENT && g->w->paths[k].n > 20 && pick-- == 0) return (int)k;
    return -1;
}

static int place_vehicle(sim_gen_t *g, sim_rng_t *r, float x, float y, float yaw, float placed_gap)
{
    float L = (float)sim_rng_range(r, 4.0, 4.9), W = (float)sim_rng_range(r, 1.7, 1.95), H = (float)sim_rng_range(r, 1.4, 1.75);
    sim_obstacle_t *o;
    sim_shape_t *s;
    if (sim_rng_unit(r) < 0.15) { L = (float)sim_rng_range(r, 5.0, 5.6); W = 2.0f; H = (float)sim_rng_range(r, 2.0, 2.4); }
    if (!in_world_rect(x, y, 0.5f * L, 0.5f * W)) return 0;
    if (!rect_clear(&g->corridor, x, y, yaw, 0.5f * L, 0.5f * W, 0.1f)) return 0;
    if (!rect_clear(&g->placed, x, y, yaw, 0.5f * L, 0.5f * W, placed_gap)) return 0;
    o = gen_add_obstacle(g, SIM_OBJ_VEHICLE, SIM_MAT_CAR_PAINT, x, y, yaw);
    if (!o) return 0;
    o->size[0] = L; o->size[1] = W; o->size[2] = H;
    o->variant = H > 1.9f ? 1 : 0;
    if (gen_add_shape(g, SIM_SHAPE_BOX, x, y, 0.5f * L, 0.5f * W, yaw) != LRV_OK) return 0;
    s = &g->w->shapes[g->w->n_shapes - 1];
    s->c[2] = 0.5f * (H + 0.03f);
    s->half[2] = 0.5f * (H + 0.03f);
    return add_placed_rect(g, x, y, yaw, 0.5f * L, 0.5f * W) == LRV_OK;
}

static void place_building(sim_gen_t *g, sim_rng_t *r, int *cars_left)
{
    int attempt;
    for (attempt = 0; attempt < 40; attempt++) {
        int road = pick_road(g, r);
        const sim_path_t *p;
        float s, pt[2], t[2], side, L, W, H, roof, setback, x, y, yaw, nx, ny;
        sim_obstacle_t *o;
        sim_shape_t *sh;
        if (road < 0) return;
        p = &g->w->paths[road];
        s = (float)sim_rng_range(r, 10.0, poly_length(p->xy, p->n) - 10.0);
        poly_at(p->xy, p->n, s, pt, t);
        side = sim_rng_unit(r) < 0.5 ? -1.0f : 1.0f;
        L = (float)sim_rng_range(r, 8.0, 16.0);
        W = (float)sim_rng_range(r, 6.0, 11.0);
        H = (float)sim_rng_range(r, 3.0, 6.5);
        roof = sim_rng_unit(r) < 0.3 ? 0.0f : (float)sim_rng_range(r, 1.5, 3.0);
        setback = p->half_width + (float)sim_rng_range(r, 4.0, 9.0) + 0.5f * W;
        nx = -t[1] * side;
        ny = t[0] * side;
        x = pt[0] + nx * setback;
        y = pt[1] + ny * setback;
        yaw = atan2f(t[1], t[0]);
        if (!in_world_rect(x, y, 0.5f * L, 0.5f * W)) continue;
        if (!rect_clear(&g->corridor, x, y, yaw, 0.5f * L, 0.5f * W, 0.5f)) continue;
        if (!rect_clear(&g->open, x, y, yaw, 0.5f * L, 0.5f * W, 1.0f)) continue;
        if (!rect_clear(&g->placed, x, y, yaw, 0.5f * L, 0.5f * W, 1.5f)) continue;
        o = gen_add_obstacle(g, SIM_OBJ_BUILDING, SIM_MAT_BRICK, x, y, yaw);
        if (!o) return;
        o->size[0] = L; o->size[1] = W; o->size[2] = H; o->size[3] = roof;
        o->variant = roof == 0.0f ? 1 : 0;
        if (gen_add_shape(g, SIM_SHAPE_BOX, x, y, 0.5f * L, 0.5f * W, yaw) != LRV_OK) return;
        sh = &g->w->shapes[g->w->n_shapes - 1];
        sh->c[2] = 0.5f * (H + roof + 0.3f);
        sh->half[2] = 0.5f * (H + roof + 0.3f);
        if (add_placed_rect(g, x, y, yaw, 0.5f * L, 0.5f * W) != LRV_OK) return;
        /* A parking lot beside half of the buildings, with a row of cars. */
        if (sim_rng_unit(r) < 0.5 && *cars_left > 0) {
            float dir = sim_rng_unit(r) < 0.5 ? -1.0f : 1.0f, lot_l = 16.0f, lot_d = 11.0f;
            float lx = x + t[0] * dir * (0.5f * L + 0.5f * lot_l + 2.0f) - nx * (0.5f * W - 0.5f * lot_d);
            float ly = y + t[1] * dir * (0.5f * L + 0.5f * lot_l + 2.0f) - ny * (0.5f * W - 0.5f * lot_d);
            if (in_world_rect(lx, ly, 0.5f * lot_l, 0.5f * lot_d) &&
                rect_clear(&g->corridor, lx, ly, yaw, 0.5f * lot_l, 0.5f * lot_d, 0.3f) &&
                rect_clear(&g->placed, lx, ly, yaw, 0.5f * lot_l, 0.5f * lot_d, 0.5f)) {
                float *xy = malloc(4u * sizeof *xy);
                int c;
                if (!xy) return;
                xy[0] = lx - t[0] * 0.5f * (lot_l - lot_d); xy[1] = ly - t[1] * 0.5f * (lot_l - lot_d);
                xy[2] = lx + t[0] * 0.5f * (lot_l - lot_d); xy[3] = ly + t[1] * 0.5f * (lot_l - lot_d);
                if (gen_add_path(g, xy, 2, 0.5f * lot_d, SIM_MAT_PAVEMENT, 0) != LRV_OK) return;
                for (c = 0; c < 5 && *cars_left > 0; c++) {
                    float a = -0.5f * lot_l + 1.8f + 3.0f * (float)c;
                    if (sim_rng_unit(r) < 0.25) continue;
                    *cars_left -= place_vehicle(g, r, lx + t[0] * a + nx * 1.5f, ly + t[1] * a + ny * 1.5f,
                                                yaw + (float)(SIM_PI / 2.0) + (sim_rng_unit(r) < 0.5 ? 0.0f : (float)SIM_PI), 0.25f);
                }
                if (capset_add(&g->open, xy[0], xy[1], xy[2], xy[3], 0.5f * lot_d) != LRV_OK) return;
            }
        }
        return;
    }
}

static void place_fence(sim_gen_t *g, sim_rng_t *r)
{
    float ctrl[6], *xy, L, s, spacing = 2.5f, post_h = (float)sim_rng_range(r, 1.0, 1.3);
    float x0 = (float)sim_rng_range(r, -140.0, 140.0), y0 = (float)sim_rng_range(r, -140.0, 140.0);
    float a = (float)sim_rng_range(r, -SIM_PI, SIM_PI), len = (float)sim_rng_range(r, 25.0, 70.0);
    float bend = (float)sim_rng_range(r, -0.3, 0.3);
    uint32_t n, n0 = g->w->n_obstacles, sh0 = g->w->n_shapes;
    sim_obstacle_t *o;
    ctrl[0] = x0; ctrl[1] = y0;
    ctrl[2] = x0 + 0.5f * len * cosf(a); ctrl[3] = y0 + 0.5f * len * sinf(a);
    ctrl[4] = ctrl[2] + 0.5f * len * cosf(a + bend); ctrl[5] = ctrl[3] + 0.5f * len * sinf(a + bend);
    if (poly_spline(ctrl, 3, 0.5f, &xy, &n) != LRV_OK) return;
    L = poly_length(xy, n);
    o = gen_add_obstacle(g, SIM_OBJ_FENCE, SIM_MAT_FENCE_WOOD, x0, y0, a);
    if (!o) { free(xy); return; }
    o->size[0] = post_h;
    o->size[1] = spacing;
    for (s = 0.0f; s + spacing <= L; s += spacing) {
        float p0[2], p1[2], t[2], cx, cy, yaw;
        sim_shape_t *sh;
        poly_at(xy, n, s, p0, t);
        poly_at(xy, n, s + spacing, p1, t);
        cx = 0.5f * (p0[0] + p1[0]);
        cy = 0.5f * (p0[1] + p1[1]);
        yaw = atan2f(p1[1] - p0[1], p1[0] - p0[0]);
        /* A section that would cross a corridor, a path or an obstacle is left
         * out: the fence has a gate there. */
        if (!in_world_rect(cx, cy, 0.5f * spacing, 0.1f)) continue;
        if (!rect_clear(&g->corridor, cx, cy, yaw, 0.5f * spacing + 0.06f, 0.06f, 0.1f)) continue;
        if (!rect_clear(&g->open, cx, cy, yaw, 0.5f * spacing + 0.06f, 0.06f, 0.3f)) continue;
        if (!rect_clear(&g->placed, cx, cy, yaw, 0.5f * spacing + 0.06f, 0.06f, 0.1f)) continue;
        if (gen_add_shape(g, SIM_SHAPE_BOX, cx, cy, 0.5f * spacing + 0.06f, 0.06f, yaw) != LRV_OK) break;
        sh = &g->w->shapes[g->w->n_shapes - 1];
        sh->c[2] = 0.5f * (post_h + 0.15f);
        sh->half[2] = 0.5f * (post_h + 0.15f);
        if (add_placed_rect(g, cx, cy, yaw, 0.5f * spacing + 0.06f, 0.06f) != LRV_OK) break;
    }
    free(xy);
    if (g->w->obstacles[n0].n_shapes < 3) {
        g->w->n_obstacles = n0;
        g->w->n_shapes = sh0;
    }
}

lrv_status_t gen_place_builtup(sim_gen_t *g)
{
    const sim_biome_params_t *bp = g->bp;
    sim_rng_t r;
    int k, cars = bp->vehicles, attempts = 0;
    sim_rng_seed(&r, g->w->seed, 0xb0117ull + (uint64_t)g->w->biome);
    for (k = 0; k < bp->buildings; k++) place_building(g, &r, &cars);
    /* The rest of the cars parked along the roads: on the verge of a course's
     * road (its lane stays clear), at the kerb of the others. */
    while (cars > 0 && attempts++ < bp->vehicles * 20) {
        int road = pick_road(g, &r);
        const sim_path_t *p;
        float s, pt[2], t[2], side, off, run;
        int c, nrun;
        if (road < 0) break;
        p = &g->w->paths[road];
        s = (float)sim_rng_range(&r, 8.0, poly_length(p->xy, p->n) - 20.0);
        side = sim_rng_unit(&r) < 0.5 ? -1.0f : 1.0f;
        off = p->on_course ? p->half_width + 1.4f : p->half_width - 1.1f;
        nrun = 1 + (int)sim_rng_below(&r, 3);
        for (c = 0, run = 0.0f; c < nrun && cars > 0; c++, run += (float)sim_rng_range(&r, 5.5, 7.5)) {
            poly_at(p->xy, p->n, s + run, pt, t);
            cars -= place_vehicle(g, &r, pt[0] - t[1] * side * off, pt[1] + t[0] * side * off,
                                  atan2f(t[1], t[0]) + (side > 0.0f ? (float)SIM_PI : 0.0f), 0.6f);
        }
    }
    for (k = 0; k < bp->fences; k++) place_fence(g, &r);
    return LRV_OK;
}
