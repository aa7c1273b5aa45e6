/* sim_course.c - course layout (routes, paths, corridors and the structures
 * of the cul-de-sac and barrier courses) and the course API; see sim_course.h.
 *
 * Layout: three lanes side by side across a layout frame rotated by a
 * multiple of 90 degrees plus up to +-5.7 degrees and optionally mirrored.
 * In a lane u runs from start to goal (-80 .. +80 m) and v across (+-44 m).
 */
#include "sim/sim_course.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_world_internal.h"

static const char *const k_course_names[3] = { SIM_COURSE_DEFAULT, SIM_COURSE_CUL_DE_SAC, SIM_COURSE_BARRIER };

uint32_t sim_course_name_count(void) { return 3u; }

const char *sim_course_name(uint32_t i) { return i < 3u ? k_course_names[i] : NULL; }

uint32_t sim_world_course_count(const sim_world_t *w) { return w ? w->n_courses : 0u; }

const sim_course_t *sim_world_course(const sim_world_t *w, uint32_t i)
{
    if (!w || i >= w->n_courses) return NULL;
    return &w->courses[i];
}

lrv_status_t sim_world_find_course(const sim_world_t *w, const char *name, const sim_course_t **out)
{
    uint32_t i;
    if (!w || !name || !out) return LRV_ERR_ARG;
    for (i = 0; i < w->n_courses; i++) {
        if (strcmp(w->courses[i].name, name) == 0) {
            *out = &w->courses[i];
            return LRV_OK;
        }
    }
    return LRV_ERR_NOT_FOUND;
}

/* ---- layout helpers ------------------------------------------------------- */

/* Spline through lane-frame control points, resampled at 1 m, in world. */
static lrv_status_t lane_spline(const lane_t *l, const float *ctrl_uv, uint32_t n, float **out, uint32_t *n_out)
{
    float ctrl[32];
    uint32_t i;
    if (n > 16) return LRV_ERR_SIZE;
    for (i = 0; i < n; i++) lane_to_world(l, ctrl_uv[2 * i], ctrl_uv[2 * i + 1], &ctrl[2 * i], &ctrl[2 * i + 1]);
    return poly_spline(ctrl, n, 1.0f, out, n_out);
}

/* Makes course slot c from a route polyline (ownership of route passes to w). */
static lrv_status_t set_course(sim_gen_t *g, const char *name, float *route, uint32_t n)
{
    sim_world_t *w = g->w;
    sim_course_t *c;
    lrv_status_t st;
    if (w->n_courses >= SIM_COURSE_MAX) { free(route); return LRV_ERR_SIZE; }
    c = &w->courses[w->n_courses++];
    memset(c, 0, sizeof *c);
    strncpy(c->name, name, SIM_COURSE_NAME_MAX - 1);
    c->route = route;
    c->n_route = n;
    c->start_x = route[0];
    c->start_y = route[1];
    c->start_yaw = atan2f(route[3] - route[1], route[2] - route[0]);
    c->goal_x = route[2 * (n - 1)];
    c->goal_y = route[2 * (n - 1) + 1];
    c->length_m = poly_length(route, n);
    st = capset_add_polyline(&g->corridor, route, n, SIM_ROUTE_CORRIDOR_M);
    return st;
}

/* Copies a polyline. */
static float *poly_dup(const float *xy, uint32_t n)
{
    float *p = malloc(2u * n * sizeof *p);
    if (p) memcpy(p, xy, 2u * n * sizeof *p);
    return p;
}

/* Sub-polyline between arc lengths s0 and s1, about 1 m apart. */
static float *poly_sub(const float *xy, uint32_t n, float s0, float s1, uint32_t *n_out)
{
    uint32_t k, m = (uint32_t)ceilf(s1 - s0) + 1u;
    float *p;
    if (m < 2) m = 2;
    p = malloc(2u * m * sizeof *p);
    if (!p) return NULL;
    for (k = 0; k < m; k++) {
        float t[2];
        poly_at(xy, n, s0 + (s1 - s0) * (float)k / (float)(m - 1), &p[2 * k], t);
    }
    *n_out = m;
    return p;
}

/* Adds a painted path (copy of xy) and its open keep-out. */
static lrv_status_t add_path_copy(sim_gen_t *g, const float *xy, uint32_t n, float hw, uint8_t mat, uint8_t on_course)
{
    float *p = poly_dup(xy, n);
    lrv_status_t st;
    if (!p) return LRV_ERR_SIZE;
    st = gen_add_path(g, p, n, hw, mat, on_course);
    if (st != LRV_OK) return st;
    return capset_add_polyline(&g->open, xy, n, hw + 0.3f);
}

/* ---- the three courses ---------------------------------------------------- */

static lrv_status_t course_default(sim_gen_t *g, const lane_t *l, sim_rng_t *r)
{
    const sim_biome_params_t *bp = g->bp;
    float ctrl[12];
    float *route;
    uint32_t n, k;
    lrv_status_t st;
    for (k = 0; k < 6; k++) {
        float u = -80.0f + 32.0f * (float)k;
        float v = (float)sim_rng_range(r, -16.0, 16.0);
        if (k == 0 || k == 5) v = (float)sim_rng_range(r, -8.0, 8.0);
        else u += (float)sim_rng_range(r, -4.0, 4.0);
        ctrl[2 * k] = u;
        ctrl[2 * k + 1] = v;
    }
    st = lane_spline(l, ctrl, 6, &route, &n);
    if (st != LRV_OK) return st;
    st = add_path_copy(g, route, n, bp->trail_half_width, bp->trail_material, 1);
    if (st == LRV_OK && bp->trail_alt_material != bp->trail_material) {
        /* A two-track: ruts either side of a strip of the second material. */
        sim_path_t *p = &g->w->paths[g->w->n_paths - 1];
        p->centre_material = bp->trail_alt_material;
        p->centre_half_width = 0.25f * bp->trail_half_width;
    }
    if (st == LRV_OK && bp->edge_lining > 0.0f) {
        /* Scrub along both edges of the trail, just outside the corridor. */
        st = gen_add_feat(g, FEAT_LINING, route, n, 1.0f, bp->edge_lining, SIM_ROUTE_CORRIDOR_M + 0.05f);
        if (st == LRV_OK)
            st = gen_add_feat(g, FEAT_LINING, route, n, -1.0f, bp->edge_lining, SIM_ROUTE_CORRIDOR_M + 0.05f);
    }
    if (st != LRV_OK) { free(route); return st; }
    return set_course(g, SIM_COURSE_DEFAULT, route, n);
}

/* Cul-de-sac (figure 6.12): the wide path runs straight at the goal into a
 * closed clearing; the road forks off before the wood and goes round. */
static lrv_status_t course_cul_de_sac(sim_gen_t *g, const lane_t *l, sim_rng_t *r)
{
    const sim_biome_params_t *bp = g->bp;
    float side = sim_rng_unit(r) < 0.5 ? -1.0f : 1.0f;
    float cu = (float)sim_rng_range(r, 2.0, 10.0), R = (float)sim_rng_range(r, 11.0, 14.0);
    float uf = (float)sim_rng_range(r, -60.0, -53.0), gv = (float)sim_rng_range(r, -4.0, 4.0);
    float hw = bp->road_half_width, edge = hw + 0.3f;
    float uz0 = uf + 14.0f, uz1 = cu + R + 14.0f;
    float road[16], acc[8], zone[8];
    float *route = NULL, *access = NULL, *ring;
    uint32_t n_route, n_access, k, n_ring = 48;
    float alpha, ui;
    lrv_status_t st;
    /* Road: start, fork, round the wood on one side, back to the goal. */
    road[0] = -80.0f; road[1] = 0.0f;
    road[2] = uf; road[3] = 0.0f;
    road[4] = uf + 13.0f; road[5] = side * 11.0f;
    road[6] = -20.0f; road[7] = side * 27.0f;
    road[8] = cu + 8.0f; road[9] = side * 29.0f;
    road[10] = cu + 36.0f; road[11] = side * 25.0f;
    road[12] = 64.0f; road[13] = side * 9.0f;
    road[14] = 78.0f; road[15] = gv;
    st = lane_spline(l, road, 8, &route, &n_route);
    if (st != LRV_OK) return st;
    /* Access path: straight on from the fork to the clearing's centre. */
    acc[0] = uf - 2.0f; acc[1] = 0.0f;
    acc[2] = uf + 20.0f; acc[3] = 0.0f;
    acc[4] = cu - R * 0.5f; acc[5] = 0.0f;
    acc[6] = cu; acc[7] = 0.0f;
    st = lane_spline(l, acc, 4, &access, &n_access);
    if (st == LRV_OK) st = add_path_copy(g, route, n_route, hw, bp->road_material, 1);
    if (st == LRV_OK) st = add_path_copy(g, access, n_access, hw, bp->road_material, 0);
    if (st != LRV_OK) goto fail;
    /* The clearing is open ground. */
    {
        float x, y;
        lane_to_world(l, cu, 0.0f, &x, &y);
        st = capset_add(&g->open, x, y, x, y, R);
        if (st != LRV_OK) goto fail;
    }
    /* Hedges: along the access path inside the wood, then round the clearing
     * leaving only the mouth. */
    ui = cu - sqrtf(R * R - edge * edge);
    {
        float seg[4] = { uz0, 0.0f, ui + 0.5f, 0.0f };
        float *hedge;
        uint32_t nh;
        st = lane_spline(l, seg, 2, &hedge, &nh);
        if (st != LRV_OK) goto fail;
        st = gen_add_feat(g, FEAT_LINING, hedge, nh, 1.0f * l->mirror, 2.0f, edge);
        if (st == LRV_OK) st = gen_add_feat(g, FEAT_LINING, hedge, nh, -1.0f * l->mirror, 2.0f, edge);
        free(hedge);
        if (st != LRV_OK) goto fail;
    }
    alpha = asinf(clampf(edge / R, 0.0f, 0.95f));
    ring = malloc(2u * n_ring * sizeof *ring);
    if (!ring) { st = LRV_ERR_SIZE; goto fail; }
    for (k = 0; k < n_ring; k++) {
        /* Counter-clockwise from just past the mouth (which faces -u) round to
         * just before it: the outside of the circle is to the right. */
        float th = (float)(-SIM_PI) + alpha + (2.0f * (float)SIM_PI - 2.0f * alpha) * (float)k / (float)(n_ring - 1);
        ring[2 * k] = cu + R * cosf(th);
        ring[2 * k + 1] = R * sinf(th);
    }
    lane_poly_to_world(l, ring, n_ring);
    st = gen_add_feat(g, FEAT_LINING, ring, n_ring, -1.0f * l->mirror, 2.0f, 0.05f);
    free(ring);
    if (st != LRV_OK) goto fail;
    /* The wood round the trap, the whole width of the lane. */
    zone[0] = uz0; zone[1] = -44.0f;
    zone[2] = uz1; zone[3] = -44.0f;
    zone[4] = uz1; zone[5] = 44.0f;
    zone[6] = uz0; zone[7] = 44.0f;
    lane_poly_to_world(l, zone, 4);
    st = gen_add_feat(g, FEAT_ZONE, zone, 4, 0.0f, 1.0f, 0.0f);
    if (st != LRV_OK) goto fail;
    free(access);
    st = set_course(g, SIM_COURSE_CUL_DE_SAC, route, n_route);
    if (st == LRV_OK) {
        sim_course_t *c = &g->w->courses[g->w->n_courses - 1];
        lane_to_world(l, cu, 0.0f, &c->trap_x, &c->trap_y);
        c->trap_r = R;
        lane_to_world(l, uz0 + 1.0f, -(edge + 2.5f), &c->gate[0], &c->gate[1]);
        lane_to_world(l, uz0 + 1.0f, edge + 2.5f, &c->gate[2], &c->gate[3]);
        c->trap_path_half_width = hw;
    }
    return st;
fail:
    free(route);
    free(access);
    return st;
}

/* Barrier (figure 6.14): a long tall-grass band across the straight line,
 * bowed towards the start; the route goes round its short end. */
static lrv_status_t course_barrier(sim_gen_t *g, const lane_t *l, sim_rng_t *r)
{
    const sim_biome_params_t *bp = g->bp;
    float side = sim_rng_unit(r) < 0.5 ? -1.0f : 1.0f;
    float bu = (float)sim_rng_range(r, -8.0, 8.0), Ls = (float)sim_rng_range(r, 18.0, 24.0), Ll = 40.0f;
    float depth = (float)sim_rng_range(r, 5.0, 7.0);
    float sv = (float)sim_rng_range(r, -5.0, 5.0), gv = (float)sim_rng_range(r, -5.0, 5.0);
    float ctrl[12], line[2 * 40];
    float *route, s_a, s_b, acc;
    uint32_t n, k, n_line = 0, m;
    uint32_t salt = (uint32_t)sim_rng_u64(r);
    lrv_status_t st;
    float pass_v = side * (Ls + depth * 0.5f + 6.0f);
    ctrl[0] = -80.0f; ctrl[1] = sv;
    ctrl[2] = bu - 32.0f; ctrl[3] = 0.55f * pass_v;
    ctrl[4] = bu - 9.0f; ctrl[5] = pass_v;
    ctrl[6] = bu + 9.0f; ctrl[7] = pass_v;
    ctrl[8] = bu + 32.0f; ctrl[9] = 0.55f * pass_v;
    ctrl[10] = 80.0f; ctrl[11] = gv;
    st = lane_spline(l, ctrl, 6, &route, &n);
    if (st != LRV_OK) return st;
    /* Barrier centreline from the long end to the short end. */
    for (k = 0; k < 40; k++) {
        float t = (float)k / 39.0f, v = -side * Ll + t * (side * Ls + side * Ll);
        float mid = 0.5f * (side * Ls - side * Ll), half = 0.5f * (Ls + Ll), q = (v - mid) / half;
        float u = bu + 2.5f * (float)sim_noise_grad2(v / 12.0, 0.5, salt) - 5.0f * q * q + 2.5f;
        line[2 * n_line] = u;
        line[2 * n_line + 1] = v;
        n_line++;
    }
    lane_poly_to_world(l, line, n_line);
    st = gen_add_feat(g, FEAT_BARRIER, line, n_line, 0.0f, depth, 0.0f);
    if (st != LRV_OK) { free(route); return st; }
    /* The short path round the end of the barrier (gravel, or pavement in the
     * park), on the route between the two control points that pass the end. */
    acc = 0.0f; s_a = 0.0f; s_b = 0.0f;
    {
        float xa, ya, xb, yb, da = 1e30f, db = 1e30f;
        lane_to_world(l, ctrl[2], ctrl[3], &xa, &ya);
        lane_to_world(l, ctrl[8], ctrl[9], &xb, &yb);
        for (k = 0; k < n; k++) {
            float d1 = hypotf(route[2 * k] - xa, route[2 * k + 1] - ya), d2 = hypotf(route[2 * k] - xb, route[2 * k + 1] - yb);
            if (k > 0) acc += hypotf(route[2 * k] - route[2 * k - 2], route[2 * k + 1] - route[2 * k - 1]);
            if (d1 < da) { da = d1; s_a = acc; }
            if (d2 < db) { db = d2; s_b = acc; }
        }
    }
    if (s_b > s_a + 4.0f) {
        float *sub = poly_sub(route, n, s_a, s_b, &m);
        if (!sub) { free(route); return LRV_ERR_SIZE; }
        st = gen_add_path(g, sub, m, 1.2f, bp->road_material == SIM_MAT_PAVEMENT ? SIM_MAT_PAVEMENT : SIM_MAT_GRAVEL, 1);
        if (st == LRV_OK) st = capset_add_polyline(&g->open, g->w->paths[g->w->n_paths - 1].xy, m, 1.5f);
        if (st != LRV_OK) { free(route); return st; }
    }
    st = set_course(g, SIM_COURSE_BARRIER, route, n);
    if (st == LRV_OK) {
        sim_course_t *c = &g->w->courses[g->w->n_courses - 1];
        c->barrier = poly_dup(line, n_line);
        if (!c->barrier) return LRV_ERR_SIZE;
        c->n_barrier = n_line;
        c->barrier_depth = depth;
    }
    return st;
}

/* The lab world's course (sim_course.h): start and goal 28 m apart on a
 * line through the origin, heading drawn from the seed; a straight wall of
 * WALL_ROCKS touching rocks across the line halfway, its centre shifted
 * towards the far side so that the route's side is the short way round.
 * Lane frame: u from start to goal (-14 .. 14 m), v across, the route's side
 * positive (the mirror draws the side).  The route runs straight for 3 m,
 * bends out as v = WALL_DETOUR_M sin^2(pi (u + 11) / 22) (heading at most
 * 36 degrees off the line, radius of curvature at least 4.9 m), passes the
 * wall's end 4.9 m off the line (its corridor 2.2 m from the nearest rock,
 * SIM_ROUTE_CORRIDOR_M being 2) and runs straight again for the last 3 m. */
#define WALL_ROCKS     6
#define WALL_SPACING_M 1.0f
#define WALL_NEAR_V_M  1.8f     /* centre of the rock at the route's end of the wall */
#define WALL_DETOUR_M  5.0f
#define WALL_ROUTE_PTS 57       /* every 0.5 m of u */

static lrv_status_t course_wall(sim_gen_t *g)
{
    sim_rng_t r;
    lane_t l;
    sim_course_t *c;
    float uv[2 * WALL_ROUTE_PTS], *route, phi, wall_yaw, r_first = 0.0f, r_last = 0.0f, r_max = 0.0f, wall[4];
    uint32_t n, k;
    lrv_status_t st;
    sim_rng_seed(&r, g->w->seed, 0x1ab3a11ull);
    phi = (float)sim_rng_range(&r, -SIM_PI, SIM_PI);
    l.c = cosf(phi);
    l.s = sinf(phi);
    l.mirror = sim_rng_unit(&r) < 0.5 ? -1.0f : 1.0f;
    l.v0 = 0.0f;
    for (k = 0; k < WALL_ROUTE_PTS; k++) {
        float u = -14.0f + 0.5f * (float)k, b = sinf((float)SIM_PI * (u + 11.0f) / 22.0f);
        uv[2 * k] = u;
        uv[2 * k + 1] = fabsf(u) < 11.0f ? WALL_DETOUR_M * b * b : 0.0f;
    }
    lane_poly_to_world(&l, uv, WALL_ROUTE_PTS);
    st = poly_spline(uv, WALL_ROUTE_PTS, 1.0f, &route, &n);
    if (st != LRV_OK) return st;
    st = set_course(g, SIM_COURSE_WALL, route, n);      /* also lays the route's corridor */
    if (st != LRV_OK) return st;
    wall_yaw = atan2f(l.c * l.mirror, -l.s * l.mirror);   /* direction of +v */
    for (k = 0; k < WALL_ROCKS; k++) {
        float rad = (float)sim_rng_range(&r, 0.72, 0.78), h = (float)sim_rng_range(&r, 1.15, 1.30);
        float yaw = wall_yaw + (float)sim_rng_range(&r, -0.15, 0.15), x, y;
        lane_to_world(&l, 0.0f, WALL_NEAR_V_M - WALL_SPACING_M * (float)k, &x, &y);
        if (!gen_place_rock(g, x, y, yaw, rad, h)) return LRV_ERR_STATE;
        if (k == 0) r_first = rad;
        r_last = rad;
        r_max = fmaxf(r_max, rad);
    }
    /* The wall for evaluation: centreline from end to end of its footprint. */
    c = &g->w->courses[g->w->n_courses - 1];
    lane_to_world(&l, 0.0f, WALL_NEAR_V_M + 1.2f * r_first, &wall[0], &wall[1]);
    lane_to_world(&l, 0.0f, WALL_NEAR_V_M - WALL_SPACING_M * (float)(WALL_ROCKS - 1) - 1.2f * r_last, &wall[2], &wall[3]);
    c->barrier = poly_dup(wall, 2);
    if (!c->barrier) return LRV_ERR_SIZE;
    c->n_barrier = 2;
    c->barrier_depth = 2.0f * 1.2f * r_max;
    return LRV_OK;
}

lrv_status_t gen_courses(sim_gen_t *g)
{
    sim_rng_t r;
    float phi, mirror;
    int order[3] = { 0, 1, 2 }, k;
    static const float lane_v[3] = { -92.0f, 0.0f, 92.0f };
    lrv_status_t st = LRV_OK;
    if (g->w->biome == SIM_BIOME_LAB) return course_wall(g);
    sim_rng_seed(&r, g->w->seed, 0xc0005e5ull + (uint64_t)g->w->biome);
    phi = (float)(sim_rng_below(&r, 4) * (SIM_PI / 2.0) + sim_rng_range(&r, -0.1, 0.1));
    mirror = sim_rng_unit(&r) < 0.5 ? -1.0f : 1.0f;
    for (k = 2; k > 0; k--) {
        int j = (int)sim_rng_below(&r, (uint32_t)k + 1u), t = order[k];
        order[k] = order[j];
        order[j] = t;
    }
    /* Courses are made in name order so their slots do not depend on lanes. */
    for (k = 0; k < 3 && st == LRV_OK; k++) {
        lane_t l;
        int lane;
        sim_rng_t cr;
        for (lane = 0; lane < 3; lane++) if (order[lane] == k) break;
        l.c = cosf(phi);
        l.s = sinf(phi);
        l.mirror = mirror;
        l.v0 = lane_v[lane];
        sim_rng_seed(&cr, g->w->seed, 0xc0de0000ull + (uint64_t)k * 17u + (uint64_t)g->w->biome);
        if (k == 0) st = course_default(g, &l, &cr);
        else if (k == 1) st = course_cul_de_sac(g, &l, &cr);
        else st = course_barrier(g, &l, &cr);
    }
    return st;
}
