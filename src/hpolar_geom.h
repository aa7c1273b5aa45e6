/* hpolar_geom.h - the geometry of the hyperbolic-polar map (SPEC 4, seed
 * 5.3, docs/nav.md): rows, sectors, the cell of a point and the centre of a
 * cell.  Shared by the h-polar map (hpolar.h), the planners and the tools.
 *
 * Rows.  Row i covers ranges [r_i, r_{i+1}) from the map's centre:
 *   r_i = 0.2 i                      i = 0..75 (0..15 m, 0.2 m deep)
 *   r_{75+j} = C + A / (B - j)       j = 0..75 (15..200 m, hyperbolic)
 * with B = 69300 / 850, A = 0.2 B (B - 1), C = 15 - A / B, the exact solution
 * of r_75 = 15, r_76 - r_75 = 0.2, r_150 = 200 (SPEC's B = 81.53, A = 1313.1,
 * C = -1.1 rounded); row HP_ROWS - 1 = 150 runs from 200 m to infinity.
 * Row depths grow from 0.2 m to about 25 m (row 149).
 *
 * Sectors.  HP_SECTORS = 360 of one degree, world-aligned: sector s covers
 * bearings [s, s + 1) degrees, bearing = atan2(north, east) in [0, 2 pi).
 * One degree is 0.26 m of arc at 15 m (cells there about square with the
 * 0.2 m rows), 0.09 m at 5 m and 3.5 m at 200 m; a pyramid window at 100 m
 * spans about 3 degrees, so its evidence lands in a few cells, not hundreds.
 * World alignment means a turn in place moves no histogram (the map only
 * shifts when the robot moves; hpolar.h says how).
 *
 * Cell (i, s) has index i * HP_SECTORS + s.  Its centre is at the mid range
 * (r_i + r_{i+1}) / 2 (row 150: HP_LAST_ROW_CENTRE_M) and the mid bearing
 * s + 1/2 degrees.  Geometry in double, + - * / sqrt and lrv_math.h only:
 * the same cells on every target.  Pure; the radius table is a const. */
#ifndef LRV_HPOLAR_GEOM_H
#define LRV_HPOLAR_GEOM_H

#include <stdint.h>

#define HP_ROWS              151             /* 150 finite rows + the row to infinity */
#define HP_SECTORS           360
#define HP_CELLS             (HP_ROWS * HP_SECTORS)
#define HP_NEAR_ROWS         75              /* constant 0.2 m rows, 0..15 m */
#define HP_NEAR_DEPTH_M      0.2
#define HP_NEAR_RANGE_M      15.0
#define HP_FAR_RANGE_M       200.0           /* r_150 */
#define HP_LAST_ROW_CENTRE_M 250.0           /* the infinite row's nominal centre */

/* r_i in metres for i = 0..HP_ROWS - 1 (r_150 = 200); HP_ROWS gives
 * +infinity (returned as 1e30); outside, -1. */
double hp_row_radius_m(int i);

/* The row holding range r (>= 0); r < 0 or NaN gives -1; r >= 200 gives 150. */
int hp_row_of_range(double r);

/* The sector of a bearing in radians (any value; wrapped to [0, 2 pi)); NaN
 * gives -1. */
int hp_sector_of_bearing(double bearing_rad);

/* Cell index of the world point (wx, wy) in a map centred on (cx, cy), or
 * -1 when the point is not finite.  The centre itself is in row 0, sector 0. */
int32_t hp_cell_of_world(double cx, double cy, double wx, double wy);

/* Centre of cell (row i, sector s) in range and bearing, and in the world for
 * a map centred on (cx, cy).  0, or -1 for a cell out of range. */
int hp_cell_centre(int i, int s, double *range_m, double *bearing_rad);
int hp_cell_centre_world(double cx, double cy, int32_t cell, double *wx, double *wy);

#endif
