/* k_hpolar_accum_s32.h - long-range evidence into the h-polar histograms
 * (seed 5.2: "the vector is merged with the existing histogram of this cell
 * through a simple addition").
 *
 * A point is one classified window already placed in the map by the caller
 * (src/hpolar.c does the geometry): its cell, its position (mm from the map
 * centre, world axes), its five likelihoods p_uq0_16 (uint16 Q0.16, the
 * slow loop's) and its weight w_uq0_16 (uint16 Q0.16: the learning
 * confidence times the distance decay, formed by the caller).  Points are
 * added in array order; for each:
 *   add_k = round(p_k * w / 2^16)          Q15.16, 0..65534 (the product of
 *                                          two uint16 is < 2^32, exact in
 *                                          int64; lrv_rshift_round_s64)
 *   A = sum add_k, S = the cell's bin sum before the point
 *   if A > 0: centroid = round((S c + A x) / (S + A)) per axis
 *             (k_hpolar_wavg: exact in int64, ties away from zero; the
 *             point's own position when the cell was empty)
 *   bin_k = lrv_sat_add_s32(bin_k, add_k)   saturates at INT32_MAX.
 * A point with A = 0 changes nothing (an empty cell stays empty).
 *
 * Status, checked over every point before any cell is written: LRV_ERR_ARG
 * for NULL cells, or NULL pts with n_pts > 0; LRV_ERR_SIZE for dims out of
 * k_hpolar_dims_ok or n_pts outside 0..K_HPOLAR_ACCUM_MAX_POINTS;
 * LRV_ERR_RANGE for a point whose cell is outside 0..w*h-1 or whose |x|,
 * |y| exceed K_HPOLAR_MAX_REL_MM.  Cells untouched on error.  No
 * allocation; two passes over the points. */
#ifndef K_HPOLAR_ACCUM_S32_H
#define K_HPOLAR_ACCUM_S32_H

#include <stdint.h>

#include "k_hpolar.h"

#define K_HPOLAR_ACCUM_MAX_POINTS 65536

typedef struct {
    int32_t cell;                           /* index into the map, row * w + sector */
    int32_t x_mm, y_mm;                     /* position, mm from the map centre, world axes */
    uint16_t p_uq0_16[K_HPOLAR_BINS];       /* likelihood per class */
    uint16_t w_uq0_16;                      /* weight: confidence x distance decay */
} k_hpolar_point_t;

_Static_assert(sizeof(k_hpolar_point_t) == 24, "k_hpolar_point_t has no hidden padding");

lrv_status_t k_hpolar_accum_s32(k_dims_t dims, const k_hpolar_point_t *pts, int32_t n_pts,
                                k_hpolar_cell_t *cells);

/* Float twin: add_k = p_k w / 2^32 in double, the centroid the exact
 * weighted mean.  Same arguments and errors. */
lrv_status_t k_hpolar_accum_s32_ref(k_dims_t dims, const k_hpolar_point_t *pts, int32_t n_pts,
                                    k_hpolar_cell_ref_t *cells);

#endif
