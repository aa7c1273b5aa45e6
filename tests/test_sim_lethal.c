/* test_sim_lethal.c - the lethal raster (sim_lethal.h): a hand-made world
 * (flat ground, a cylinder, two boxes, a shape above the robot's height and
 * a steep ramp) against brute force per cell; box, disc, polygon, sector and
 * h-polar queries against brute force over the raster; partitions count
 * every cell once (a box tiling, triangles, the 54360 h-polar cells); the
 * lab world's wall and route; a real world's steep terrain; determinism;
 * bad input; and the timings of a whole-world build and h-polar sweeps. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hpolar_geom.h"
#include "sim/sim_course.h"
#include "sim/sim_lethal.h"
#include "sim/sim_world.h"

#define PI_D 3.14159265358979323846

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t g_rng = 0x1234567u;
static double urand(double lo, double hi)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 7;
    g_rng ^= g_rng << 17;
    return lo + (hi - lo) * (double)(g_rng >> 11) / 9007199254740992.0;
}

/* ---- the hand-made world ----------------------------------------------------- */

static sim_world_t g_hand;
static sim_lethal_map_t g_map;      /* g_hand over [-30, 30)^2 at 0.1 m */

static void add_shape(sim_world_t *w, uint8_t kind, float x, float y, float hx, float hy, float yaw, float z0, float z1)
{
    sim_shape_t *s = &w->shapes[w->n_shapes++];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->c[0] = x;
    s->c[1] = y;
    s->half[0] = hx;
    s->half[1] = kind == SIM_SHAPE_CYLINDER ? hx : hy;
    s->yaw = kind == SIM_SHAPE_CYLINDER ? 0.0f : yaw;
    s->c[2] = 0.5f * (z0 + z1);
    s->half[2] = 0.5f * (z1 - z0);
    s->object_id = (uint16_t)w->n_shapes;
}

/* Flat ground at 0 but a ramp rising 1 m per metre east over x = 10..15
 * (vertices), y = -20..-10, then a 5 m plateau edge: steep triangles on the
 * ramp and round the plateau. */
static int make_hand_world(sim_world_t *w)
{
    const size_t NV = (size_t)SIM_WORLD_VERTS * SIM_WORLD_VERTS, NC = (size_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS;
    int i, j;
    memset(w, 0, sizeof *w);
    w->height = calloc(NV, sizeof *w->height);
    w->diag = calloc(NC, 1);
    w->tri_mat = calloc(2u * NC, 1);
    w->shapes = calloc(8, sizeof *w->shapes);
    if (!w->height || !w->diag || !w->tri_mat || !w->shapes) return -1;
    for (j = 0; j < SIM_WORLD_CELLS; j++)
        for (i = 0; i < SIM_WORLD_CELLS; i++) w->diag[(size_t)j * SIM_WORLD_CELLS + i] = (uint8_t)((i * 7 + j * 3) % 2);
    for (j = 140; j <= 150; j++)
        for (i = 170; i <= 175; i++) w->height[(size_t)j * SIM_WORLD_VERTS + i] = (float)(i - 170);
    add_shape(w, SIM_SHAPE_CYLINDER, 10.03f, 5.02f, 1.013f, 0.0f, 0.0f, -0.1f, 1.5f);
    add_shape(w, SIM_SHAPE_BOX, -20.01f, 13.04f, 2.017f, 0.513f, 0.5f, -0.1f, 1.2f);
    add_shape(w, SIM_SHAPE_BOX, 0.02f, -25.03f, 1.007f, 1.009f, 0.0f, -0.1f, 0.8f);
    add_shape(w, SIM_SHAPE_CYLINDER, 20.04f, 20.01f, 1.5f, 0.0f, 0.0f, 3.0f, 6.0f);   /* a canopy: above the robot */
    add_shape(w, SIM_SHAPE_CYLINDER, 20.04f, 20.01f, 0.21f, 0.0f, 0.0f, -0.1f, 3.0f);  /* its trunk */
    return 0;
}

static int setup(void **state)
{
    (void)state;
    if (make_hand_world(&g_hand) != 0) return -1;
    return sim_lethal_build(&g_map, &g_hand, -30.0, -30.0, 30.0, 30.0, 0.1) == LRV_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    sim_lethal_free(&g_map);
    sim_world_free(&g_hand);
    return 0;
}

/* Independent references: the footprint by corners and cross products, the
 * slope by the triangle's normal. */
static int ref_in_shape(const sim_shape_t *s, double x, double y)
{
    if (s->kind == SIM_SHAPE_CYLINDER) return hypot(x - s->c[0], y - s->c[1]) <= s->half[0];
    {
        double c = cos(s->yaw), sn = sin(s->yaw), px[4], py[4];
        static const double sx[4] = { 1, -1, -1, 1 }, sy[4] = { 1, 1, -1, -1 };
        int k, inside = 1;
        for (k = 0; k < 4; k++) {
            px[k] = s->c[0] + c * sx[k] * s->half[0] - sn * sy[k] * s->half[1];
            py[k] = s->c[1] + sn * sx[k] * s->half[0] + c * sy[k] * s->half[1];
        }
        for (k = 0; k < 4; k++) {
            int k2 = (k + 1) & 3;
            if ((px[k2] - px[k]) * (y - py[k]) - (py[k2] - py[k]) * (x - px[k]) < 0.0) inside = 0;
        }
        return inside;
    }
}

static uint8_t ref_cell(const sim_world_t *w, double x, double y)
{
    uint8_t v = 0;
    uint32_t k;
    float n[3];
    for (k = 0; k < w->n_shapes; k++) {
        const sim_shape_t *s = &w->shapes[k];
        if (s->c[2] - s->half[2] > sim_world_height(w, s->c[0], s->c[1]) + SIM_ROBOT_HEIGHT_M) continue;
        if (ref_in_shape(s, x, y)) v |= SIM_LETHAL_OBSTACLE;
    }
    sim_world_normal(w, (float)x, (float)y, n);
    if (sqrtf(1.0f - n[2] * n[2]) / n[2] > SIM_TERRAIN_LETHAL_SLOPE) v |= SIM_LETHAL_SLOPE;
    return v;
}

static void test_raster_hand_world(void **state)
{
    uint32_t i, j, bad = 0, obst = 0, steep = 0;
    (void)state;
    assert_int_equal(g_map.nx, 600);
    assert_int_equal(g_map.ny, 600);
    for (j = 0; j < g_map.ny; j++)
        for (i = 0; i < g_map.nx; i++) {
            double x = g_map.x0 + (i + 0.5) * 0.1, y = g_map.y0 + (j + 0.5) * 0.1;
            uint8_t want = ref_cell(&g_hand, x, y), got = g_map.cell[j * g_map.nx + i];
            if (want != got) bad++;
            obst += (want & SIM_LETHAL_OBSTACLE) ? 1u : 0u;
            steep += (want & SIM_LETHAL_SLOPE) ? 1u : 0u;
            assert_int_equal(sim_lethal_at(&g_map, x, y), got);
        }
    print_message("  hand world: %u obstacle cells, %u steep cells, %u lethal; %u differ from brute force\n", g_map.n_obstacle,
                  g_map.n_slope, g_map.n_lethal, bad);
    assert_int_equal(bad, 0);
    assert_int_equal(g_map.n_obstacle, obst);
    assert_int_equal(g_map.n_slope, steep);
    /* Areas: the cylinder pi r^2, the boxes 4 hx hy, the trunk only (the
     * canopy is above the robot), within a perimeter's worth of cells. */
    {
        sim_lethal_count_t q;
        assert_int_equal(sim_lethal_disc(&g_map, 10.03, 5.02, 1.2, &q), LRV_OK);
        assert_true(fabs(q.lethal - PI_D * 1.013 * 1.013 / 0.01) < 2.0 * PI_D * 1.013 / 0.1);
        assert_int_equal(sim_lethal_box(&g_map, -24.0, 9.0, -16.0, 17.0, &q), LRV_OK);
        assert_true(fabs(q.lethal - 4.0 * 2.017 * 0.513 / 0.01) < 2.0 * (4.034 + 1.026) / 0.1);
        assert_int_equal(sim_lethal_disc(&g_map, 20.04, 20.01, 2.0, &q), LRV_OK);
        assert_true(q.lethal > 0 && q.lethal < 20);
        assert_int_equal(sim_lethal_at(&g_map, 20.04 + 1.0, 20.01), 0);
        /* The ramp: x 10..15, y -20..-10 (and the plateau's edges). */
        assert_int_equal(sim_lethal_at(&g_map, 12.5, -15.0), SIM_LETHAL_SLOPE);
        assert_int_equal(sim_lethal_at(&g_map, 7.0, -15.0), 0);
        assert_int_equal(sim_lethal_at(&g_map, 0.02, -25.03), SIM_LETHAL_OBSTACLE);
        assert_int_equal(sim_lethal_at(&g_map, 0.02 + 1.2, -25.03), 0);
        assert_int_equal(sim_lethal_at(&g_map, 31.0, 0.0), 0);    /* off the raster */
    }
}

/* ---- queries against brute force ---------------------------------------------- */

typedef struct {
    int kind;               /* 0 box, 1 disc, 2 polygon, 3 sector */
    double a[6];
    double xy[2 * 12];
    uint32_t n;
} region_t;

static int point_in_poly(const double *xy, uint32_t n, double x, double y)
{
    uint32_t a, b;
    int in = 0;
    for (a = 0, b = n - 1; a < n; b = a++) {
        double xa = xy[2 * a], ya = xy[2 * a + 1], xb = xy[2 * b], yb = xy[2 * b + 1];
        if (((ya > y) != (yb > y)) && (x < (xb - xa) * (y - ya) / (yb - ya) + xa)) in = !in;
    }
    return in;
}

static int in_region(const region_t *r, double x, double y)
{
    switch (r->kind) {
    case 0: return x >= r->a[0] && x < r->a[2] && y >= r->a[1] && y < r->a[3];
    case 1: return hypot(x - r->a[0], y - r->a[1]) <= r->a[2];
    case 2: return point_in_poly(r->xy, r->n, x, y);
    default: {
        double d = hypot(x - r->a[0], y - r->a[1]), b = atan2(y - r->a[1], x - r->a[0]);
        while (b < r->a[4]) b += 2.0 * PI_D;
        while (b >= r->a[4] + 2.0 * PI_D) b -= 2.0 * PI_D;
        return d >= r->a[2] && d < r->a[3] && b < r->a[5];
    }
    }
}

static void brute(const region_t *r, uint32_t *lethal, uint32_t *cells)
{
    uint32_t i, j;
    *lethal = *cells = 0;
    for (j = 0; j < g_map.ny; j++)
        for (i = 0; i < g_map.nx; i++) {
            double x = g_map.x0 + (i + 0.5) * g_map.cell_m, y = g_map.y0 + (j + 0.5) * g_map.cell_m;
            if (!in_region(r, x, y)) continue;
            (*cells)++;
            *lethal += g_map.cell[j * g_map.nx + i] ? 1u : 0u;
        }
}

static void query(const region_t *r, sim_lethal_count_t *q)
{
    switch (r->kind) {
    case 0: assert_int_equal(sim_lethal_box(&g_map, r->a[0], r->a[1], r->a[2], r->a[3], q), LRV_OK); break;
    case 1: assert_int_equal(sim_lethal_disc(&g_map, r->a[0], r->a[1], r->a[2], q), LRV_OK); break;
    case 2: assert_int_equal(sim_lethal_polygon(&g_map, r->xy, r->n, q), LRV_OK); break;
    default: assert_int_equal(sim_lethal_sector(&g_map, r->a[0], r->a[1], r->a[2], r->a[3], r->a[4], r->a[5], q), LRV_OK); break;
    }
}

/* Random regions near the hand world's obstacles, partly off the raster. */
static void random_region(region_t *r, int kind)
{
    static const double cx[4] = { 10.0, -20.0, 0.0, 12.0 }, cy[4] = { 5.0, 13.0, -25.0, -15.0 };
    int o = (int)urand(0.0, 4.0);
    double x = cx[o] + urand(-3.0, 3.0), y = cy[o] + urand(-3.0, 3.0);
    uint32_t k;
    memset(r, 0, sizeof *r);
    r->kind = kind;
    if (kind == 0) {
        r->a[0] = x; r->a[1] = y; r->a[2] = x + urand(0.0, 4.0); r->a[3] = y + urand(0.0, 4.0);
    } else if (kind == 1) {
        r->a[0] = x; r->a[1] = y; r->a[2] = urand(0.0, 3.0);
    } else if (kind == 2) {
        /* A star-shaped polygon (concave) of 3..12 vertices. */
        r->n = 3 + (uint32_t)urand(0.0, 10.0);
        for (k = 0; k < r->n; k++) {
            double a = 2.0 * PI_D * (k + urand(0.0, 0.8)) / r->n, rad = urand(0.3, 3.0);
            r->xy[2 * k] = x + rad * cos(a);
            r->xy[2 * k + 1] = y + rad * sin(a);
        }
    } else {
        r->a[0] = x; r->a[1] = y; r->a[2] = urand(0.0, 2.0); r->a[3] = r->a[2] + urand(0.0, 4.0);
        r->a[4] = urand(-PI_D, PI_D); r->a[5] = r->a[4] + urand(0.0, kind == 3 ? 1.0 : 2.0 * PI_D);
    }
}

static void test_queries_brute_force(void **state)
{
    int kind, t, worst[4] = { 0, 0, 0, 0 }, fallback = 0;
    (void)state;
    for (kind = 0; kind < 4; kind++)
        for (t = 0; t < 60; t++) {
            region_t r;
            sim_lethal_count_t q;
            uint32_t bl, bc;
            random_region(&r, kind == 3 && t % 3 == 0 ? 4 : kind);
            if (r.kind == 4) r.kind = 3;
            brute(&r, &bl, &bc);
            query(&r, &q);
            if (bc == 0) {
                /* Nothing inside: the cell under the representative point. */
                if (q.cells) { assert_int_equal(q.cells, 1); assert_int_equal(q.flags, SIM_LETHAL_Q_POINT); fallback++; }
                continue;
            }
            assert_int_equal(q.flags, 0);
            if (kind < 3) {
                assert_int_equal(q.cells, bc);
                assert_int_equal(q.lethal, bl);
            } else {
                /* The chords of one degree against the true arcs: a handful
                 * of cells within 3.8e-5 r of an arc may differ. */
                int d = abs((int)q.cells - (int)bc) + abs((int)q.lethal - (int)bl);
                if (d > worst[kind]) worst[kind] = d;
                assert_true(abs((int)q.cells - (int)bc) <= 2);
                assert_true(abs((int)q.lethal - (int)bl) <= 2);
            }
        }
    print_message("  240 random boxes, discs, polygons, sectors: exact but sectors off by at most %d cells; %d fell back to a point\n",
                  worst[3], fallback);
}

/* A polygon tracing a box counts as the box; a sector equals the polygon of
 * its own chords. */
static void test_queries_agree(void **state)
{
    int t;
    (void)state;
    for (t = 0; t < 50; t++) {
        double x0 = urand(-28.0, 20.0), y0 = urand(-28.0, 20.0), x1 = x0 + urand(0.05, 8.0), y1 = y0 + urand(0.05, 8.0);
        double xy[8] = { x0, y0, x1, y0, x1, y1, x0, y1 }, rev[8] = { x0, y1, x1, y1, x1, y0, x0, y0 };
        sim_lethal_count_t a, b, c;
        assert_int_equal(sim_lethal_box(&g_map, x0, y0, x1, y1, &a), LRV_OK);
        assert_int_equal(sim_lethal_polygon(&g_map, xy, 4, &b), LRV_OK);
        assert_int_equal(sim_lethal_polygon(&g_map, rev, 4, &c), LRV_OK);
        assert_memory_equal(&a, &b, sizeof a);
        assert_memory_equal(&a, &c, sizeof a);
    }
    for (t = 0; t < 30; t++) {
        double cx = urand(-10.0, 10.0), cy = urand(-10.0, 10.0), r0 = urand(0.0, 5.0), r1 = r0 + urand(0.1, 10.0);
        double b0 = urand(-3.0, 3.0), b1 = b0 + urand(0.001, 0.5), xy[2 * SIM_LETHAL_POLY_MAX];
        int k, nch = (int)ceil((b1 - b0) / (PI_D / 180.0) - 1e-9), q = 0;
        sim_lethal_count_t a, b;
        if (nch < 1) nch = 1;
        for (k = 0; k <= nch; k++, q++) {
            double an = k == nch ? b1 : b0 + (b1 - b0) * k / nch;
            xy[2 * q] = cx + r1 * cos(an);
            xy[2 * q + 1] = cy + r1 * sin(an);
        }
        for (k = nch; k >= 0; k--, q++) {
            double an = k == nch ? b1 : b0 + (b1 - b0) * k / nch;
            xy[2 * q] = cx + r0 * cos(an);
            xy[2 * q + 1] = cy + r0 * sin(an);
        }
        assert_int_equal(sim_lethal_sector(&g_map, cx, cy, r0, r1, b0, b1, &a), LRV_OK);
        assert_int_equal(sim_lethal_polygon(&g_map, xy, (uint32_t)q, &b), LRV_OK);
        assert_int_equal(a.cells, b.cells);
        assert_int_equal(a.lethal, b.lethal);
    }
}

/* Partitions count every raster cell once: a tiling by boxes, the same by
 * triangles, a full turn of sectors, and the whole h-polar map. */
static void test_partitions(void **state)
{
    uint32_t cells = 0, lethal = 0, tcells = 0, tlethal = 0, i, j;
    int32_t c;
    double step = 0.37;
    (void)state;
    for (j = 0; j < 170; j++)
        for (i = 0; i < 170; i++) {
            /* Shared edges computed alike on both sides. */
            double x0 = -31.0 + step * i, y0 = -31.0 + step * j, x1 = -31.0 + step * (i + 1), y1 = -31.0 + step * (j + 1);
            double t1[6] = { x0, y0, x1, y0, x1, y1 }, t2[6] = { x0, y0, x1, y1, x0, y1 };
            sim_lethal_count_t q;
            assert_int_equal(sim_lethal_box(&g_map, x0, y0, x1, y1, &q), LRV_OK);
            if (!(q.flags & SIM_LETHAL_Q_POINT)) { cells += q.cells; lethal += q.lethal; }
            assert_int_equal(sim_lethal_polygon(&g_map, t1, 3, &q), LRV_OK);
            if (!(q.flags & SIM_LETHAL_Q_POINT)) { tcells += q.cells; tlethal += q.lethal; }
            assert_int_equal(sim_lethal_polygon(&g_map, t2, 3, &q), LRV_OK);
            if (!(q.flags & SIM_LETHAL_Q_POINT)) { tcells += q.cells; tlethal += q.lethal; }
        }
    assert_int_equal(cells, g_map.nx * g_map.ny);
    assert_int_equal(lethal, g_map.n_lethal);
    assert_int_equal(tcells, g_map.nx * g_map.ny);
    assert_int_equal(tlethal, g_map.n_lethal);
    /* Sectors: a full turn in one call, and in 7 uneven pieces. */
    {
        sim_lethal_count_t q;
        uint32_t sc = 0, sl = 0;
        double cuts[8] = { -1.0, -0.3, 0.2, 1.0, 2.5, 3.0, 4.7, -1.0 + 2.0 * PI_D };
        assert_int_equal(sim_lethal_sector(&g_map, 3.3, -2.1, 0.0, 1e30, -1.0, -1.0 + 2.0 * PI_D, &q), LRV_OK);
        assert_int_equal(q.cells, g_map.nx * g_map.ny);
        assert_int_equal(q.lethal, g_map.n_lethal);
        for (i = 0; i < 7; i++) {
            assert_int_equal(sim_lethal_sector(&g_map, 3.3, -2.1, 0.0, 1e30, cuts[i], cuts[i + 1], &q), LRV_OK);
            sc += q.cells;
            sl += q.lethal;
        }
        assert_int_equal(sc, g_map.nx * g_map.ny);
        assert_int_equal(sl, g_map.n_lethal);
    }
    /* The h-polar map centred off-centre: every raster cell in exactly one cell. */
    cells = lethal = 0;
    for (c = 0; c < HP_CELLS; c++) {
        sim_lethal_count_t q;
        assert_int_equal(sim_lethal_hpolar_cell(&g_map, 4.37, -7.91, c, &q), LRV_OK);
        if (!(q.flags & SIM_LETHAL_Q_POINT)) { cells += q.cells; lethal += q.lethal; }
    }
    print_message("  partitions: 28900 boxes, 57800 triangles, sectors and the %d h-polar cells each count the %u cells (%u lethal) once\n",
                  HP_CELLS, g_map.nx * g_map.ny, g_map.n_lethal);
    assert_int_equal(cells, g_map.nx * g_map.ny);
    assert_int_equal(lethal, g_map.n_lethal);
}

/* An h-polar cell is the sector of its row's ranges and sector's bearings,
 * and a cell holding the cylinder is lethal. */
static void test_hpolar_cells(void **state)
{
    sim_lethal_count_t a, b;
    double r, bear;
    int32_t cell;
    (void)state;
    cell = hp_cell_of_world(0.0, 0.0, 10.03, 5.02);
    assert_true(cell >= 0);
    assert_int_equal(sim_lethal_hpolar_cell(&g_map, 0.0, 0.0, cell, &a), LRV_OK);
    assert_true(a.lethal > 0 && a.lethal == a.cells);
    assert_int_equal(hp_cell_centre(cell / HP_SECTORS, cell % HP_SECTORS, &r, &bear), 0);
    assert_int_equal(sim_lethal_sector(&g_map, 0.0, 0.0, hp_row_radius_m(cell / HP_SECTORS), hp_row_radius_m(cell / HP_SECTORS + 1),
                                       (cell % HP_SECTORS) * PI_D / 180.0, (cell % HP_SECTORS + 1) * PI_D / 180.0, &b),
                     LRV_OK);
    assert_memory_equal(&a, &b, sizeof a);
    /* Row 0 sector 0: a sliver holding no centre: the cell under its mid point. */
    assert_int_equal(sim_lethal_hpolar_cell(&g_map, 0.0, 0.0, 0, &a), LRV_OK);
    assert_int_equal(a.cells, 1);
    assert_int_equal(a.flags, SIM_LETHAL_Q_POINT);
    /* The cell opposite the cylinder is free. */
    cell = hp_cell_of_world(0.0, 0.0, -10.03, -5.02);
    assert_int_equal(sim_lethal_hpolar_cell(&g_map, 0.0, 0.0, cell, &a), LRV_OK);
    assert_int_equal(a.lethal, 0);
    assert_true(a.cells > 0);
    assert_int_equal(sim_lethal_hpolar_cell(&g_map, 0.0, 0.0, -1, &a), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_hpolar_cell(&g_map, 0.0, 0.0, HP_CELLS, &a), LRV_ERR_RANGE);
}

static void test_small_and_off_raster(void **state)
{
    sim_lethal_count_t q;
    (void)state;
    /* A tiny box in the cylinder: one cell, lethal, by its point. */
    assert_int_equal(sim_lethal_box(&g_map, 10.031, 5.021, 10.032, 5.022, &q), LRV_OK);
    assert_int_equal(q.cells, 1);
    assert_int_equal(q.lethal, 1);
    assert_int_equal(q.flags, SIM_LETHAL_Q_POINT);
    assert_int_equal(sim_lethal_disc(&g_map, 0.0, 0.0, 0.0, &q), LRV_OK);
    assert_int_equal(q.cells, 1);
    assert_int_equal(q.lethal, 0);
    /* Wholly off the raster: nothing. */
    assert_int_equal(sim_lethal_box(&g_map, 40.0, 40.0, 45.0, 45.0, &q), LRV_OK);
    assert_int_equal(q.cells, 0);
    assert_int_equal(q.flags, 0);
    assert_int_equal(sim_lethal_disc(&g_map, -40.0, 0.0, 5.0, &q), LRV_OK);
    assert_int_equal(q.cells, 0);
    /* Partly off: only the centres on it. */
    assert_int_equal(sim_lethal_box(&g_map, 29.0, 0.0, 35.0, 1.0, &q), LRV_OK);
    assert_int_equal(q.cells, 100);
    /* Empty box. */
    assert_int_equal(sim_lethal_box(&g_map, 1.0, 1.0, 1.0, 2.0, &q), LRV_OK);
    assert_int_equal(q.cells, 0);
}

static void test_bad_input(void **state)
{
    sim_lethal_map_t m, zero;
    sim_lethal_count_t q, keep;
    double tri[6] = { 0, 0, 1, 0, 0, 1 }, bad_tri[6] = { 0, 0, NAN, 0, 0, 1 };
    sim_world_t empty;
    (void)state;
    memset(&empty, 0, sizeof empty);
    memset(&zero, 0, sizeof zero);
    assert_int_equal(sim_lethal_build(NULL, &g_hand, 0, 0, 1, 1, 0.1), LRV_ERR_ARG);
    assert_int_equal(sim_lethal_build(&m, NULL, 0, 0, 1, 1, 0.1), LRV_ERR_ARG);
    assert_memory_equal(&m, &zero, sizeof m);
    assert_int_equal(sim_lethal_build(&m, &empty, 0, 0, 1, 1, 0.1), LRV_ERR_STATE);
    assert_int_equal(sim_lethal_build(&m, &g_hand, 0, 0, 0, 1, 0.1), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_build(&m, &g_hand, 0, 0, 1, 1, 0.001), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_build(&m, &g_hand, 0, 0, 1, 1, NAN), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_build(&m, &g_hand, -170, 0, 1, 1, 0.1), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_build(&m, &g_hand, 0, 0, 1, INFINITY, 0.1), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_build(&m, &g_hand, -160, -160, 160, 160, 0.01), LRV_ERR_SIZE);
    assert_memory_equal(&m, &zero, sizeof m);
    memset(&q, 0x33, sizeof q);
    keep = q;
    assert_int_equal(sim_lethal_box(NULL, 0, 0, 1, 1, &q), LRV_ERR_ARG);
    assert_int_equal(sim_lethal_box(&g_map, 0, 0, 1, 1, NULL), LRV_ERR_ARG);
    assert_int_equal(sim_lethal_box(&zero, 0, 0, 1, 1, &q), LRV_ERR_STATE);
    assert_int_equal(sim_lethal_box(&g_map, 0, 0, NAN, 1, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_disc(&g_map, 0, 0, -1.0, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_disc(&g_map, INFINITY, 0, 1.0, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_disc(&zero, 0, 0, 1.0, &q), LRV_ERR_STATE);
    assert_int_equal(sim_lethal_polygon(&g_map, NULL, 3, &q), LRV_ERR_ARG);
    assert_int_equal(sim_lethal_polygon(&g_map, tri, 2, &q), LRV_ERR_SIZE);
    assert_int_equal(sim_lethal_polygon(&g_map, tri, SIM_LETHAL_POLY_MAX + 1, &q), LRV_ERR_SIZE);
    assert_int_equal(sim_lethal_polygon(&g_map, bad_tri, 3, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_sector(&g_map, 0, 0, 2.0, 1.0, 0, 1, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_sector(&g_map, 0, 0, -1.0, 1.0, 0, 1, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_sector(&g_map, 0, 0, 0.0, 1.0, 1, 0, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_sector(&g_map, 0, 0, 0.0, 1.0, 0, 7.0, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_sector(&g_map, 0, 0, 0.0, NAN, 0, 1, &q), LRV_ERR_RANGE);
    assert_int_equal(sim_lethal_hpolar_cell(NULL, 0, 0, 0, &q), LRV_ERR_ARG);
    assert_memory_equal(&q, &keep, sizeof q);
    assert_int_equal(sim_lethal_at(NULL, 0, 0), 0);
    assert_int_equal(sim_lethal_at(&zero, 0, 0), 0);
    sim_lethal_free(NULL);
    sim_lethal_free(&zero);
}

/* ---- real worlds ----------------------------------------------------------------- */

/* The lab world: the wall's rocks are lethal, the route's corridor is not,
 * the straight line's swept footprint is; the ground is flat. */
static void test_lab_world(void **state)
{
    sim_world_t w;
    sim_lethal_map_t m, m2;
    const sim_course_t *c;
    sim_lethal_count_t q;
    uint32_t k;
    double t0, t1;
    (void)state;
    assert_int_equal(sim_world_generate(&w, SIM_BIOME_LAB, 1), LRV_OK);
    c = &w.courses[0];
    t0 = now_s();
    assert_int_equal(sim_lethal_build(&m, &w, -20.0, -20.0, 20.0, 20.0, 0.1), LRV_OK);
    t1 = now_s();
    assert_int_equal(m.n_slope, 0);
    /* Six discs of about 0.9 m, 1 m apart: a union of about 11 m^2. */
    assert_true(m.n_obstacle > 1000 && m.n_obstacle < 1250);
    for (k = 0; k < w.n_shapes; k++) assert_int_equal(sim_lethal_at(&m, w.shapes[k].c[0], w.shapes[k].c[1]), SIM_LETHAL_OBSTACLE);
    /* The route: a disc of the robot's half width plus the clearance round every waypoint is free. */
    for (k = 0; k < c->n_route; k++) {
        assert_int_equal(sim_lethal_disc(&m, c->route[2 * k], c->route[2 * k + 1], 0.5 * SIM_ROBOT_WIDTH_M + SIM_COURSE_CLEARANCE_M, &q),
                         LRV_OK);
        assert_int_equal(q.lethal, 0);
        assert_true(q.cells > 500);
    }
    /* The straight line's footprint, start to goal, holds the wall. */
    {
        double ux = c->goal_x - c->start_x, uy = c->goal_y - c->start_y, L = hypot(ux, uy), nx, ny, hw = 0.5 * SIM_ROBOT_WIDTH_M, xy[8];
        ux /= L; uy /= L; nx = -uy; ny = ux;
        xy[0] = c->start_x + nx * hw; xy[1] = c->start_y + ny * hw;
        xy[2] = c->goal_x + nx * hw; xy[3] = c->goal_y + ny * hw;
        xy[4] = c->goal_x - nx * hw; xy[5] = c->goal_y - ny * hw;
        xy[6] = c->start_x - nx * hw; xy[7] = c->start_y - ny * hw;
        assert_int_equal(sim_lethal_polygon(&m, xy, 4, &q), LRV_OK);
        print_message("  lab: %u x %u raster in %.1f ms, %u lethal cells; straight-line footprint %u of %u cells lethal\n", m.nx, m.ny,
                      1e3 * (t1 - t0), m.n_lethal, q.lethal, q.cells);
        assert_true(q.lethal > 100);
        assert_true(fabs(q.cells - L * 0.7 / 0.01) < 2.0 * (L + 0.7) / 0.1);
    }
    /* Deterministic. */
    assert_int_equal(sim_lethal_build(&m2, &w, -20.0, -20.0, 20.0, 20.0, 0.1), LRV_OK);
    assert_memory_equal(m.cell, m2.cell, (size_t)m.nx * m.ny);
    assert_memory_equal(m.sat, m2.sat, ((size_t)m.nx + 1) * (m.ny + 1) * sizeof *m.sat);
    sim_lethal_free(&m2);
    sim_lethal_free(&m);
    sim_world_free(&w);
}

/* A real world of steep hills, whole, at 0.1 m: slope cells where the
 * terrain is steeper than the lethal slope (brute force on a patch), every
 * shape's centre lethal; the timings of the build and of h-polar sweeps. */
static void test_hills_world_and_timing(void **state)
{
    sim_world_t w;
    sim_lethal_map_t m;
    uint32_t k, bad = 0, checked = 0, i, j;
    double t0, t1, t2, best_sweep = 1e30;
    int rep;
    (void)state;
    assert_int_equal(sim_world_generate(&w, SIM_BIOME_HILLS, 1), LRV_OK);
    t0 = now_s();
    assert_int_equal(sim_lethal_build(&m, &w, -SIM_WORLD_HALF_M, -SIM_WORLD_HALF_M, SIM_WORLD_HALF_M, SIM_WORLD_HALF_M, 0.1), LRV_OK);
    t1 = now_s();
    assert_int_equal(m.nx, 3200);
    assert_true(m.n_slope > 0);
    for (k = 0; k < w.n_shapes; k++) {
        const sim_shape_t *s = &w.shapes[k];
        if (s->c[2] - s->half[2] > sim_world_height(&w, s->c[0], s->c[1]) + SIM_ROBOT_HEIGHT_M) continue;
        assert_true(sim_lethal_at(&m, s->c[0], s->c[1]) & SIM_LETHAL_OBSTACLE);
    }
    /* Slope bits against the normal, on every cell of the world's steep
     * terrain cells and a 40 m patch. */
    for (j = 1200; j < 1600; j++)
        for (i = 1200; i < 1600; i++) {
            double x = m.x0 + (i + 0.5) * 0.1, y = m.y0 + (j + 0.5) * 0.1;
            float n[3];
            int want;
            sim_world_normal(&w, (float)x, (float)y, n);
            want = sqrtf(1.0f - n[2] * n[2]) / n[2] > SIM_TERRAIN_LETHAL_SLOPE;
            bad += want != ((m.cell[j * m.nx + i] & SIM_LETHAL_SLOPE) != 0);
            checked++;
        }
    assert_true(bad <= checked / 10000u);
    /* Sweeps of the whole h-polar map from a few places. */
    for (rep = 0; rep < 3; rep++) {
        uint32_t lethal = 0;
        int32_t c;
        double s0 = now_s(), s1;
        for (c = 0; c < HP_CELLS; c++) {
            sim_lethal_count_t q;
            assert_int_equal(sim_lethal_hpolar_cell(&m, -40.0 + 40.0 * rep, 10.0, c, &q), LRV_OK);
            lethal += q.lethal ? 1u : 0u;
        }
        s1 = now_s();
        if (s1 - s0 < best_sweep) best_sweep = s1 - s0;
        assert_true(lethal > 0);
    }
    t2 = now_s();
    print_message("  hills/1 whole world %u x %u at 0.1 m: build %.0f ms (%u obstacle, %u steep cells); h-polar sweep of %d cells %.1f ms "
                  "(best of 3); %u of %u slope cells differ from the normal\n",
                  m.nx, m.ny, 1e3 * (t1 - t0), m.n_obstacle, m.n_slope, HP_CELLS, 1e3 * best_sweep, bad, checked);
    (void)t2;
    sim_lethal_free(&m);
    sim_world_free(&w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_raster_hand_world),
        cmocka_unit_test(test_queries_brute_force),
        cmocka_unit_test(test_queries_agree),
        cmocka_unit_test(test_partitions),
        cmocka_unit_test(test_hpolar_cells),
        cmocka_unit_test(test_small_and_off_raster),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_lab_world),
        cmocka_unit_test(test_hills_world_and_timing),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
