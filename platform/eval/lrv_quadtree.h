/* lrv_quadtree.h - a point quad-tree over world x, y (host only: heap).
 *
 * For finding co-located windows offline (seed section 4.5.1): every window
 * is entered with its 2-D world coordinates and an id; a radius query returns
 * the ids of every point within r (distance <= r, Euclidean) of a position.
 *
 * The tree covers a fixed axis-aligned box [x0, x1] x [y0, y1] given at
 * creation; a point outside it (or NaN / infinite) is refused with
 * LRV_ERR_RANGE.  A leaf holds up to leaf_cap points before it splits into
 * four equal quadrants; a leaf at max_depth (1..LRV_QT_MAX_DEPTH) never
 * splits, so duplicate points cannot make the tree deeper than max_depth
 * (they just make that leaf long).  Points on a split line go to the
 * quadrant with the larger coordinate (x >= mid: east half; y >= mid: north).
 *
 * Query results are in no particular order (callers sort if they need to);
 * *n_found is always the total number of matches even when it exceeds cap,
 * in which case only the first cap ids are stored and the call returns
 * LRV_ERR_SIZE (grow the buffer to *n_found and ask again). */
#ifndef LRV_QUADTREE_H
#define LRV_QUADTREE_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"

#define LRV_QT_MAX_DEPTH 30

typedef struct lrv_qt lrv_qt_t;   /* opaque */

/* Creates an empty tree over [x0, x1] x [y0, y1] (x0 <= x1, y0 <= y1, all
 * finite; a zero-size box is allowed), 1 <= max_depth <= LRV_QT_MAX_DEPTH,
 * leaf_cap >= 1.  LRV_ERR_ARG on bad arguments, LRV_ERR_SIZE out of memory. */
lrv_status_t lrv_qt_create(double x0, double y0, double x1, double y1, int max_depth, int leaf_cap,
                           lrv_qt_t **out);

/* Frees the tree (NULL is fine). */
void lrv_qt_destroy(lrv_qt_t *qt);

/* Adds point (x, y) with an id (any value, duplicates allowed).
 * LRV_ERR_ARG: qt NULL; LRV_ERR_RANGE: outside the box or not finite;
 * LRV_ERR_SIZE: out of memory. */
lrv_status_t lrv_qt_insert(lrv_qt_t *qt, double x, double y, int32_t id);

/* The ids of all points with (px - x)^2 + (py - y)^2 <= r^2; r >= 0 finite,
 * (x, y) finite (it may lie outside the box).  ids may be NULL when cap is 0.
 * LRV_OK, or LRV_ERR_SIZE when more than cap matched (see above); LRV_ERR_ARG
 * on bad arguments. */
lrv_status_t lrv_qt_query(const lrv_qt_t *qt, double x, double y, double r, int32_t *ids, size_t cap,
                          size_t *n_found);

/* Number of points, of nodes, and the depth of the deepest node (root 0). */
size_t lrv_qt_count(const lrv_qt_t *qt);
size_t lrv_qt_nodes(const lrv_qt_t *qt);
int lrv_qt_depth(const lrv_qt_t *qt);

#endif
