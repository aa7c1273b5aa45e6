/* sim_lethal.h - ground truth for scoring maps: a lethal raster of a world
 * and area queries over it (host only).
 *
 * The raster covers an axis-aligned region of the world in square cells of
 * cell_m (0.1 m for scoring the short-range grids and the h-polar map);
 * cell (i, j) covers [x0 + i c, x0 + (i + 1) c) x [y0 + j c, y0 + (j + 1) c)
 * (world x east, y north, metres) and is decided at its centre:
 *   SIM_LETHAL_OBSTACLE  the centre lies in the footprint of a collision
 *                        shape (sim_world.h; boundary included) whose bottom
 *                        is at most SIM_ROBOT_HEIGHT_M above the ground at
 *                        its centre (the shapes sim_world_clearance counts:
 *                        what the robot's body would hit);
 *   SIM_LETHAL_SLOPE     the terrain triangle under the centre is steeper
 *                        than SIM_TERRAIN_LETHAL_SLOPE (rise over run of its
 *                        edges, the rule the scene's lethal class uses).
 * A cell with either bit is lethal.  Sampling at the centre puts a
 * footprint's edge within half a cell diagonal (0.07 m at 0.1 m cells) of
 * the true one; tree canopies above the robot's height are not lethal here
 * (their trunks are).
 *
 * Queries count the raster cells whose centres lie in a region: exact on
 * the raster (no sampling error beyond the raster's own), in
 * O(rows of the region) time through a summed-area table (a box in O(1)).
 * Regions are half-open like the cells: a box takes centres with
 * x0 <= x < x1 and y0 <= y < y1; a polygon, by the even-odd rule, centres
 * on scan lines through the rows' centres from its left edges (included) to
 * its right edges (excluded); a disc, centres at most r from its centre.  So
 * a partition of the plane into boxes or polygons counts every raster cell
 * once.  A region that holds no cell centre but whose representative point
 * (box or disc centre, polygon vertex mean, sector mid point) lies on the
 * raster is represented by the cell under that point: cells = 1,
 * SIM_LETHAL_Q_POINT set.  Centres off the raster are not counted (a region
 * wholly off it gives cells = 0).
 *
 * An h-polar cell (hpolar_geom.h) is an annular sector; sim_lethal_sector
 * traces its arcs as chords of at most one degree, which cut off at most
 * r (1 - cos 0.5 deg) = 3.8e-5 r (7.6 mm at 200 m, under a 0.1 m raster's
 * half cell); the row to infinity is cut at the raster's far corner.
 *
 * Ownership: sim_lethal_build allocates the raster and the table (5 bytes
 * per cell plus a row and a column: 51 MB for the whole world at 0.1 m,
 * 0.4 MB for 30 m x 30 m); sim_lethal_free releases them.  Queries never
 * allocate and may run from several threads.  Deterministic: the same world
 * and region give the same raster, byte for byte.
 */
#ifndef SIM_LETHAL_H
#define SIM_LETHAL_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_world.h"

#define SIM_LETHAL_OBSTACLE 0x1u
#define SIM_LETHAL_SLOPE    0x2u

#define SIM_LETHAL_MIN_CELL_M 0.01
#define SIM_LETHAL_MAX_CELLS  (1u << 26)    /* 64 Mi cells (0.04 m over the whole world) */
#define SIM_LETHAL_POLY_MAX   64            /* vertices of a polygon query */

typedef struct {
    double x0, y0;          /* south-west corner of cell (0, 0), world m */
    double cell_m;
    uint32_t nx, ny;        /* cells east and north */
    uint8_t *cell;          /* nx * ny, cell[j * nx + i]: 0 free, else SIM_LETHAL_* bits */
    uint32_t *sat;          /* (nx + 1) * (ny + 1): sat[j * (nx + 1) + i] = lethal cells with i' < i, j' < j */
    uint32_t n_obstacle, n_slope, n_lethal;   /* cells with each bit, cells with any */
} sim_lethal_map_t;

#define SIM_LETHAL_Q_POINT 0x1u      /* no centre inside: the cell under the representative point */

typedef struct {
    uint32_t lethal;        /* lethal cells among them */
    uint32_t cells;         /* raster cells counted */
    uint32_t flags;         /* SIM_LETHAL_Q_* */
    uint32_t reserved;
} sim_lethal_count_t;

/* Rasterises w over [x0, x1) x [y0, y1) (inside the world,
 * |coordinate| <= SIM_WORLD_HALF_M) in cells of cell_m: nx = ceil((x1 - x0)
 * / cell_m), so the raster may reach up to a cell past x1 and y1.  Any
 * previous content of *m is ignored, not freed.  Errors (*m zeroed):
 * LRV_ERR_ARG on NULL, LRV_ERR_STATE for a world without terrain,
 * LRV_ERR_RANGE for a non-finite, empty or out-of-world region or cell_m
 * below SIM_LETHAL_MIN_CELL_M, LRV_ERR_SIZE beyond SIM_LETHAL_MAX_CELLS or
 * when memory runs out. */
lrv_status_t sim_lethal_build(sim_lethal_map_t *m, const sim_world_t *w, double x0, double y0, double x1, double y1,
                              double cell_m);
/* Frees and zeroes; NULL and a zeroed map are fine. */
void sim_lethal_free(sim_lethal_map_t *m);

/* Bits of the cell under (x, y); 0 off the raster (or NULL). */
uint8_t sim_lethal_at(const sim_lethal_map_t *m, double x, double y);

/* Area queries (see above).  LRV_ERR_ARG on NULL (map, vertices, out),
 * LRV_ERR_STATE for a map not built, LRV_ERR_SIZE for a polygon of fewer
 * than 3 or more than SIM_LETHAL_POLY_MAX vertices, LRV_ERR_RANGE for a
 * non-finite coordinate, a negative radius, r1 < r0 or b1 < b0; *out
 * untouched on error.  An empty box (x1 <= x0) holds nothing. */
lrv_status_t sim_lethal_box(const sim_lethal_map_t *m, double x0, double y0, double x1, double y1, sim_lethal_count_t *out);
lrv_status_t sim_lethal_disc(const sim_lethal_map_t *m, double x, double y, double r, sim_lethal_count_t *out);
/* Polygon of n (x, y) vertex pairs, either orientation, simple or not (even-odd). */
lrv_status_t sim_lethal_polygon(const sim_lethal_map_t *m, const double *xy, uint32_t n, sim_lethal_count_t *out);
/* Annular sector round (cx, cy): ranges [r0, r1) (r1 may be huge: cut at the
 * raster), bearings [b0, b1) radians, atan2(north, east), b1 - b0 at most
 * 2 pi (a full turn is traced as two halves). */
lrv_status_t sim_lethal_sector(const sim_lethal_map_t *m, double cx, double cy, double r0, double r1, double b0, double b1,
                               sim_lethal_count_t *out);
/* The h-polar cell with index cell (hpolar_geom.h: row * HP_SECTORS +
 * sector) of a map centred on (cx, cy).  LRV_ERR_RANGE for a cell outside
 * 0 .. HP_CELLS - 1, else as sim_lethal_sector. */
lrv_status_t sim_lethal_hpolar_cell(const sim_lethal_map_t *m, double cx, double cy, int32_t cell, sim_lethal_count_t *out);

#endif
