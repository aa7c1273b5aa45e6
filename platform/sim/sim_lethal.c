/* sim_lethal.c - the lethal raster and its area queries; see sim_lethal.h. */
#include "sim/sim_lethal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hpolar_geom.h"

#define PI_D 3.14159265358979323846
#define SECTOR_STEP_RAD (PI_D / 180.0)      /* chords of at most one degree */
#define SECTOR_PIECE_CHORDS 30              /* 62 vertices a piece, under SIM_LETHAL_POLY_MAX */

/* ---- building ------------------------------------------------------------- */

/* Centre of cell k along an axis (origin o): the one formula every test
 * against a region uses. */
static double centre_of(double o, double cell, int64_t k) { return o + ((double)k + 0.5) * cell; }

/* First cell index (0..n) whose centre is >= v, exactly by centre_of. */
static int64_t first_at_or_above(double o, double cell, uint32_t n, double v)
{
    double f = ceil((v - o) / cell - 0.5);
    int64_t k;
    if (!(f > 0.0)) f = 0.0;
    if (f > (double)n) f = (double)n;
    k = (int64_t)f;
    while (k > 0 && centre_of(o, cell, k - 1) >= v) k--;
    while (k < (int64_t)n && centre_of(o, cell, k) < v) k++;
    return k;
}

/* Index range [*a, *b) of the cells whose centres c satisfy lo <= c < hi
 * along one axis (origin o, n cells). */
static void centre_range(double o, double cell, uint32_t n, double lo, double hi, int64_t *a, int64_t *b)
{
    *a = first_at_or_above(o, cell, n, lo);
    *b = first_at_or_above(o, cell, n, hi);
    if (*b < *a) *b = *a;
}

/* Marks the cells whose centres lie in shape s's footprint. */
static void raster_shape(sim_lethal_map_t *m, const sim_shape_t *s)
{
    double cx = s->c[0], cy = s->c[1], hx = s->half[0], hy = s->half[1];
    double c = s->kind == SIM_SHAPE_CYLINDER ? 1.0 : cos((double)s->yaw), sn = s->kind == SIM_SHAPE_CYLINDER ? 0.0 : sin((double)s->yaw);
    double ex = s->kind == SIM_SHAPE_CYLINDER ? hx : fabs(c) * hx + fabs(sn) * hy;
    double ey = s->kind == SIM_SHAPE_CYLINDER ? hx : fabs(sn) * hx + fabs(c) * hy;
    int64_t i0, i1, j0, j1, i, j;
    /* The bounding box grown by a cell (the test below decides). */
    centre_range(m->x0, m->cell_m, m->nx, cx - ex - m->cell_m, cx + ex + m->cell_m, &i0, &i1);
    centre_range(m->y0, m->cell_m, m->ny, cy - ey - m->cell_m, cy + ey + m->cell_m, &j0, &j1);
    for (j = j0; j < j1; j++)
        for (i = i0; i < i1; i++) {
            double dx = centre_of(m->x0, m->cell_m, i) - cx, dy = centre_of(m->y0, m->cell_m, j) - cy;
            int in = s->kind == SIM_SHAPE_CYLINDER ? dx * dx + dy * dy <= hx * hx
                                                   : fabs(c * dx + sn * dy) <= hx && fabs(-sn * dx + c * dy) <= hy;
            if (in) m->cell[(size_t)j * m->nx + (size_t)i] |= SIM_LETHAL_OBSTACLE;
        }
}

/* 1 when terrain triangle t of cell (ci, cj) is steeper than the lethal slope
 * (sim_world_scene.c's rule). */
static int tri_steep(const sim_world_t *w, int ci, int cj, int t)
{
    const int V = SIM_WORLD_VERTS;
    float h00 = w->height[cj * V + ci], h10 = w->height[cj * V + ci + 1];
    float h01 = w->height[(cj + 1) * V + ci], h11 = w->height[(cj + 1) * V + ci + 1], s;
    if (w->diag[cj * SIM_WORLD_CELLS + ci] == 0) s = t == 0 ? hypotf(h10 - h00, h11 - h10) : hypotf(h11 - h01, h01 - h00);
    else s = t == 0 ? hypotf(h10 - h00, h01 - h00) : hypotf(h11 - h01, h11 - h10);
    return s / SIM_WORLD_CELL_M > SIM_TERRAIN_LETHAL_SLOPE;
}

/* Marks the cells whose centres lie over a steep triangle (the world's own
 * sim_world_tri_index decides which): only the neighbourhood of terrain
 * cells with a steep triangle is visited. */
static void raster_slopes(sim_lethal_map_t *m, const sim_world_t *w)
{
    int ci, cj;
    for (cj = 0; cj < SIM_WORLD_CELLS; cj++)
        for (ci = 0; ci < SIM_WORLD_CELLS; ci++) {
            double tx0 = -SIM_WORLD_HALF_M + ci * (double)SIM_WORLD_CELL_M, ty0 = -SIM_WORLD_HALF_M + cj * (double)SIM_WORLD_CELL_M;
            int64_t i0, i1, j0, j1, i, j;
            if (!tri_steep(w, ci, cj, 0) && !tri_steep(w, ci, cj, 1)) continue;
            centre_range(m->x0, m->cell_m, m->nx, tx0 - m->cell_m, tx0 + SIM_WORLD_CELL_M + m->cell_m, &i0, &i1);
            centre_range(m->y0, m->cell_m, m->ny, ty0 - m->cell_m, ty0 + SIM_WORLD_CELL_M + m->cell_m, &j0, &j1);
            for (j = j0; j < j1; j++)
                for (i = i0; i < i1; i++) {
                    uint32_t t = sim_world_tri_index(w, (float)centre_of(m->x0, m->cell_m, i), (float)centre_of(m->y0, m->cell_m, j));
                    uint32_t c = t / 2u;
                    if (tri_steep(w, (int)(c % SIM_WORLD_CELLS), (int)(c / SIM_WORLD_CELLS), (int)(t & 1u)))
                        m->cell[(size_t)j * m->nx + (size_t)i] |= SIM_LETHAL_SLOPE;
                }
        }
}

static void build_table(sim_lethal_map_t *m)
{
    const size_t W = (size_t)m->nx + 1u;
    uint32_t i, j;
    m->n_obstacle = m->n_slope = m->n_lethal = 0;
    memset(m->sat, 0, W * sizeof *m->sat);
    for (j = 0; j < m->ny; j++) {
        uint32_t row = 0;
        m->sat[(size_t)(j + 1) * W] = 0;
        for (i = 0; i < m->nx; i++) {
            uint8_t v = m->cell[(size_t)j * m->nx + i];
            row += v ? 1u : 0u;
            m->n_obstacle += (v & SIM_LETHAL_OBSTACLE) ? 1u : 0u;
            m->n_slope += (v & SIM_LETHAL_SLOPE) ? 1u : 0u;
            m->sat[(size_t)(j + 1) * W + i + 1] = m->sat[(size_t)j * W + i + 1] + row;
        }
        m->n_lethal += row;
    }
}

static lrv_status_t build_check(const sim_world_t *w, double x0, double y0, double x1, double y1, double cell_m)
{
    double lim = SIM_WORLD_HALF_M, nx, ny;
    if (!w->height || !w->diag) return LRV_ERR_STATE;
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1) || !isfinite(cell_m)) return LRV_ERR_RANGE;
    if (!(x1 > x0) || !(y1 > y0) || !(cell_m >= SIM_LETHAL_MIN_CELL_M)) return LRV_ERR_RANGE;
    if (x0 < -lim || y0 < -lim || x1 > lim || y1 > lim) return LRV_ERR_RANGE;
    nx = ceil((x1 - x0) / cell_m);
    ny = ceil((y1 - y0) / cell_m);
    return nx * ny > (double)SIM_LETHAL_MAX_CELLS ? LRV_ERR_SIZE : LRV_OK;
}

lrv_status_t sim_lethal_build(sim_lethal_map_t *m, const sim_world_t *w, double x0, double y0, double x1, double y1,
                              double cell_m)
{
    lrv_status_t st;
    uint32_t k;
    if (!m) return LRV_ERR_ARG;
    memset(m, 0, sizeof *m);
    if (!w) return LRV_ERR_ARG;
    if ((st = build_check(w, x0, y0, x1, y1, cell_m)) != LRV_OK) return st;
    m->x0 = x0;
    m->y0 = y0;
    m->cell_m = cell_m;
    m->nx = (uint32_t)ceil((x1 - x0) / cell_m);
    m->ny = (uint32_t)ceil((y1 - y0) / cell_m);
    m->cell = calloc((size_t)m->nx * m->ny, 1);
    m->sat = malloc(((size_t)m->nx + 1u) * ((size_t)m->ny + 1u) * sizeof *m->sat);
    if (!m->cell || !m->sat) {
        sim_lethal_free(m);
        return LRV_ERR_SIZE;
    }
    for (k = 0; k < w->n_shapes; k++) {
        const sim_shape_t *s = &w->shapes[k];
        if (s->c[2] - s->half[2] > sim_world_height(w, s->c[0], s->c[1]) + SIM_ROBOT_HEIGHT_M) continue;
        raster_shape(m, s);
    }
    raster_slopes(m, w);
    build_table(m);
    return LRV_OK;
}

void sim_lethal_free(sim_lethal_map_t *m)
{
    if (!m) return;
    free(m->cell);
    free(m->sat);
    memset(m, 0, sizeof *m);
}

/* ---- queries -------------------------------------------------------------- */

/* Cell index under (x, y), or -1 off the raster. */
static int64_t cell_under(const sim_lethal_map_t *m, double x, double y)
{
    double fi = floor((x - m->x0) / m->cell_m), fj = floor((y - m->y0) / m->cell_m);
    if (!(fi >= 0.0 && fj >= 0.0 && fi < (double)m->nx && fj < (double)m->ny)) return -1;
    return (int64_t)fj * m->nx + (int64_t)fi;
}

uint8_t sim_lethal_at(const sim_lethal_map_t *m, double x, double y)
{
    int64_t k;
    if (!m || !m->cell) return 0;
    k = cell_under(m, x, y);
    return k < 0 ? 0 : m->cell[k];
}

/* Lethal cells of row j, columns [i0, i1). */
static uint32_t strip(const sim_lethal_map_t *m, int64_t j, int64_t i0, int64_t i1)
{
    const size_t W = (size_t)m->nx + 1u;
    const uint32_t *lo = &m->sat[(size_t)j * W], *hi = &m->sat[(size_t)(j + 1) * W];
    return (hi[i1] - hi[i0]) - (lo[i1] - lo[i0]);
}

/* The representative point's cell when nothing was counted. */
static void finish(const sim_lethal_map_t *m, double px, double py, uint32_t lethal, uint32_t cells, sim_lethal_count_t *out)
{
    memset(out, 0, sizeof *out);
    out->lethal = lethal;
    out->cells = cells;
    if (cells == 0) {
        int64_t k = cell_under(m, px, py);
        if (k >= 0) {
            out->cells = 1;
            out->lethal = m->cell[k] ? 1u : 0u;
            out->flags = SIM_LETHAL_Q_POINT;
        }
    }
}

static lrv_status_t query_check(const sim_lethal_map_t *m, const void *out)
{
    if (!m || !out) return LRV_ERR_ARG;
    return m->cell && m->sat ? LRV_OK : LRV_ERR_STATE;
}

lrv_status_t sim_lethal_box(const sim_lethal_map_t *m, double x0, double y0, double x1, double y1, sim_lethal_count_t *out)
{
    int64_t i0, i1, j0, j1;
    uint32_t lethal = 0, cells = 0;
    const size_t W = m ? (size_t)m->nx + 1u : 0u;
    lrv_status_t st = query_check(m, out);
    if (st != LRV_OK) return st;
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1)) return LRV_ERR_RANGE;
    centre_range(m->x0, m->cell_m, m->nx, x0, x1, &i0, &i1);
    centre_range(m->y0, m->cell_m, m->ny, y0, y1, &j0, &j1);
    if (i1 > i0 && j1 > j0) {
        lethal = (m->sat[(size_t)j1 * W + (size_t)i1] - m->sat[(size_t)j0 * W + (size_t)i1]) -
                 (m->sat[(size_t)j1 * W + (size_t)i0] - m->sat[(size_t)j0 * W + (size_t)i0]);
        cells = (uint32_t)((i1 - i0) * (j1 - j0));
    }
    if (x1 > x0 && y1 > y0) finish(m, 0.5 * (x0 + x1), 0.5 * (y0 + y1), lethal, cells, out);
    else finish(m, INFINITY, INFINITY, 0, 0, out);
    return LRV_OK;
}

lrv_status_t sim_lethal_disc(const sim_lethal_map_t *m, double x, double y, double r, sim_lethal_count_t *out)
{
    int64_t j0, j1, j;
    uint32_t lethal = 0, cells = 0;
    lrv_status_t st = query_check(m, out);
    if (st != LRV_OK) return st;
    if (!isfinite(x) || !isfinite(y) || !isfinite(r) || r < 0.0) return LRV_ERR_RANGE;
    centre_range(m->y0, m->cell_m, m->ny, y - r, nextafter(y + r, INFINITY), &j0, &j1);
    for (j = j0; j < j1; j++) {
        double dy = centre_of(m->y0, m->cell_m, j) - y, h2 = r * r - dy * dy, h;
        int64_t i0, i1;
        if (h2 < 0.0) continue;
        h = sqrt(h2);
        centre_range(m->x0, m->cell_m, m->nx, x - h, nextafter(x + h, INFINITY), &i0, &i1);
        if (i1 <= i0) continue;
        lethal += strip(m, j, i0, i1);
        cells += (uint32_t)(i1 - i0);
    }
    finish(m, x, y, lethal, cells, out);
    return LRV_OK;
}

/* Counts over one polygon (no fallback): scan lines through the row centres,
 * crossings sorted, cells between pairs. */
static void poly_count(const sim_lethal_map_t *m, const double *xy, uint32_t n, uint32_t *lethal, uint32_t *cells)
{
    double ymin = INFINITY, ymax = -INFINITY, xs[SIM_LETHAL_POLY_MAX];
    int64_t j0, j1, j;
    uint32_t k;
    for (k = 0; k < n; k++) {
        ymin = fmin(ymin, xy[2 * k + 1]);
        ymax = fmax(ymax, xy[2 * k + 1]);
    }
    centre_range(m->y0, m->cell_m, m->ny, ymin, ymax, &j0, &j1);
    for (j = j0; j < j1; j++) {
        double yc = centre_of(m->y0, m->cell_m, j);
        uint32_t nc = 0, a, b;
        for (a = 0, b = n - 1; a < n; b = a++) {
            double ya = xy[2 * a + 1], yb = xy[2 * b + 1];
            uint32_t lo, hi;
            if ((ya <= yc) == (yb <= yc)) continue;
            /* From the lower end whichever way the edge runs, so that two
             * polygons sharing an edge cut it at the same x, bit for bit. */
            lo = ya < yb ? a : b;
            hi = ya < yb ? b : a;
            xs[nc++] = xy[2 * lo] + (yc - xy[2 * lo + 1]) * (xy[2 * hi] - xy[2 * lo]) / (xy[2 * hi + 1] - xy[2 * lo + 1]);
        }
        for (a = 1; a < nc; a++)
            for (b = a; b > 0 && xs[b - 1] > xs[b]; b--) {
                double t = xs[b];
                xs[b] = xs[b - 1];
                xs[b - 1] = t;
            }
        for (a = 0; a + 1 < nc; a += 2) {
            int64_t i0, i1;
            centre_range(m->x0, m->cell_m, m->nx, xs[a], xs[a + 1], &i0, &i1);
            if (i1 <= i0) continue;
            *lethal += strip(m, j, i0, i1);
            *cells += (uint32_t)(i1 - i0);
        }
    }
}

lrv_status_t sim_lethal_polygon(const sim_lethal_map_t *m, const double *xy, uint32_t n, sim_lethal_count_t *out)
{
    uint32_t lethal = 0, cells = 0, k;
    double mx = 0.0, my = 0.0;
    lrv_status_t st = query_check(m, out);
    if (st == LRV_OK && !xy) st = LRV_ERR_ARG;
    if (st != LRV_OK) return st;
    if (n < 3 || n > SIM_LETHAL_POLY_MAX) return LRV_ERR_SIZE;
    for (k = 0; k < 2 * n; k++)
        if (!isfinite(xy[k])) return LRV_ERR_RANGE;
    for (k = 0; k < n; k++) {
        mx += xy[2 * k];
        my += xy[2 * k + 1];
    }
    poly_count(m, xy, n, &lethal, &cells);
    finish(m, mx / n, my / n, lethal, cells, out);
    return LRV_OK;
}

/* Largest distance from (cx, cy) to the raster's corners, plus a cell. */
static double raster_reach(const sim_lethal_map_t *m, double cx, double cy)
{
    double xs[2] = { m->x0, m->x0 + m->nx * m->cell_m }, ys[2] = { m->y0, m->y0 + m->ny * m->cell_m }, r = 0.0;
    int a, b;
    for (a = 0; a < 2; a++)
        for (b = 0; b < 2; b++) r = fmax(r, hypot(xs[a] - cx, ys[b] - cy));
    return r + m->cell_m;
}

lrv_status_t sim_lethal_sector(const sim_lethal_map_t *m, double cx, double cy, double r0, double r1, double b0, double b1,
                               sim_lethal_count_t *out)
{
    double xy[2 * SIM_LETHAL_POLY_MAX], span, rmid;
    uint32_t lethal = 0, cells = 0;
    int pieces, p;
    lrv_status_t st = query_check(m, out);
    if (st != LRV_OK) return st;
    if (!isfinite(cx) || !isfinite(cy) || !isfinite(r0) || r1 != r1 || !isfinite(b0) || !isfinite(b1)) return LRV_ERR_RANGE;
    if (r0 < 0.0 || r1 < r0 || b1 < b0 || b1 - b0 > 2.0 * PI_D + 1e-9) return LRV_ERR_RANGE;
    r1 = fmin(r1, raster_reach(m, cx, cy));
    r0 = fmin(r0, r1);
    span = b1 - b0;
    pieces = (int)ceil(span / (SECTOR_PIECE_CHORDS * SECTOR_STEP_RAD) - 1e-9);
    if (pieces < 1) pieces = 1;
    for (p = 0; p < pieces && r1 > r0; p++) {
        double a0 = b0 + span * p / pieces, a1 = p + 1 == pieces ? b1 : b0 + span * (p + 1) / pieces;
        int k, nch = (int)ceil((a1 - a0) / SECTOR_STEP_RAD - 1e-9), q = 0;
        if (nch < 1) nch = 1;
        /* Outer arc a0 to a1, inner arc back; the end angles exactly a0 and
         * a1, so that neighbouring sectors share their edges bit for bit. */
        for (k = 0; k <= nch; k++, q++) {
            double a = k == nch ? a1 : a0 + (a1 - a0) * k / nch;
            xy[2 * q] = cx + r1 * cos(a);
            xy[2 * q + 1] = cy + r1 * sin(a);
        }
        for (k = nch; k >= 0; k--, q++) {
            double a = k == nch ? a1 : a0 + (a1 - a0) * k / nch;
            xy[2 * q] = cx + r0 * cos(a);
            xy[2 * q + 1] = cy + r0 * sin(a);
        }
        poly_count(m, xy, (uint32_t)q, &lethal, &cells);
    }
    rmid = 0.5 * (r0 + r1);
    finish(m, cx + rmid * cos(0.5 * (b0 + b1)), cy + rmid * sin(0.5 * (b0 + b1)), lethal, cells, out);
    return LRV_OK;
}

lrv_status_t sim_lethal_hpolar_cell(const sim_lethal_map_t *m, double cx, double cy, int32_t cell, sim_lethal_count_t *out)
{
    int row, sec;
    lrv_status_t st = query_check(m, out);
    if (st != LRV_OK) return st;
    if (cell < 0 || cell >= HP_CELLS) return LRV_ERR_RANGE;
    row = cell / HP_SECTORS;
    sec = cell % HP_SECTORS;
    return sim_lethal_sector(m, cx, cy, hp_row_radius_m(row), hp_row_radius_m(row + 1), sec * SECTOR_STEP_RAD,
                             (sec + 1) * SECTOR_STEP_RAD, out);
}
