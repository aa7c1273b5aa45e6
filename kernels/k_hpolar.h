/* k_hpolar.h - the per-cell record of the h-polar map (seed 5.2, 5.3) that
 * the k_hpolar_* kernels share: five histogram bins and the centroid of the
 * evidence they hold.
 *
 * Layout.  A map of dims.h rows by dims.w sectors is dims.w * dims.h cells,
 * cell index = row * dims.w + sector (src/hpolar_geom.h: 151 x 360); the
 * kernels never look at the geometry, only at indices.
 *
 * Bins.  bin_q15_16[k] is the evidence for class k (lrv_class.h): a sum of
 * likelihood x weight, int32 Q15.16 (65536 = one window seen with
 * likelihood 1 and weight 1), never negative, saturating at INT32_MAX
 * (32768.0) by lrv_sat_add_s32.
 *
 * Centroid.  x_mm, y_mm: the evidence-weighted mean position of everything
 * added to the cell, in mm relative to the map's centre along the world
 * axes (x east, y north), |x|, |y| <= K_HPOLAR_MAX_REL_MM.  It is what moves
 * a histogram when the map is re-centred (k_hpolar_shift_s32): the cell is
 * only where the evidence is filed, the centroid is where it was seen, so
 * many small moves never drag far evidence along with the robot.  A cell
 * whose bins are all 0 is empty and has x_mm = y_mm = 0 (every kernel keeps
 * this).
 *
 * Weighted means (k_hpolar_wavg): (wa a + wb b) / (wa + wb) in int64, the
 * magnitude divided by lrv_udiv_round_u64 (to nearest, ties away from
 * zero) and the sign put back: |a|, |b| <= 2^20 and wa, wb <= 5 * 2^31
 * < 2^34 bound each product by 2^54 and the sum by 2^55. */
#ifndef K_HPOLAR_H
#define K_HPOLAR_H

#include <stdint.h>

#include "lrv_fixed.h"
#include "lrv_kernel.h"

#define K_HPOLAR_BINS        5              /* one per class of lrv_class.h */
#define K_HPOLAR_ONE_Q16     65536          /* 1.0 in the bins' and factors' Q16 */
#define K_HPOLAR_MAX_REL_MM  1000000        /* centroid bound: 1 km from the centre */
#define K_HPOLAR_MAX_DIM     4096           /* bound on dims.w and dims.h */
#define K_HPOLAR_MAX_CELLS   (1 << 20)      /* bound on dims.w * dims.h */

typedef struct {
    int32_t bin_q15_16[K_HPOLAR_BINS];      /* evidence per class, Q15.16, >= 0 */
    int32_t x_mm, y_mm;                     /* evidence centroid, mm from the map centre (0, 0 when empty) */
} k_hpolar_cell_t;

_Static_assert(sizeof(k_hpolar_cell_t) == 28, "k_hpolar_cell_t is 7 int32");

/* The same record in double, for the float twins. */
typedef struct {
    double bin[K_HPOLAR_BINS];              /* evidence per class, units of 1.0 */
    double x_mm, y_mm;
} k_hpolar_cell_ref_t;

/* 1 when the map's dims are within bounds. */
static inline int k_hpolar_dims_ok(k_dims_t d)
{
    return k_dims_ok(d, K_HPOLAR_MAX_DIM) && (int64_t)d.w * (int64_t)d.h <= K_HPOLAR_MAX_CELLS;
}

/* Sum of a cell's bins (< 5 * 2^31, exact). */
static inline int64_t k_hpolar_sum(const k_hpolar_cell_t *c)
{
    int64_t s = 0;
    for (int k = 0; k < K_HPOLAR_BINS; k++)
        s += c->bin_q15_16[k];
    return s;
}

/* round((wa a + wb b) / (wa + wb)) ties away from zero, for wa, wb >= 0,
 * wa + wb > 0, |a|, |b| <= 2^20, wa, wb < 2^34 (see above). */
static inline int32_t k_hpolar_wavg(int64_t wa, int32_t a, int64_t wb, int32_t b)
{
    const int64_t num = wa * (int64_t)a + wb * (int64_t)b;
    const uint64_t mag = num < 0 ? (uint64_t)0 - (uint64_t)num : (uint64_t)num;
    const int64_t q = (int64_t)lrv_udiv_round_u64(mag, (uint64_t)(wa + wb));
    return (int32_t)(num < 0 ? -q : q);
}

#endif
