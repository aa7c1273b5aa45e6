/* k_hpolar_shift_s32.h - re-centring the h-polar map: every histogram moved
 * to the cell the caller chose for it and merged there by addition.
 *
 * The map is world aligned, so re-centring on a new robot position is a
 * translation t = new centre - old centre (mm, world axes; a turn moves
 * nothing).  The caller (src/hpolar.c) computes, for every source cell i,
 * dest[i]: the cell of the new map that holds the source's centroid moved by
 * -t, or -1 to drop it (empty, or moved beyond K_HPOLAR_MAX_REL_MM).  This
 * kernel then builds the new map in dst:
 *   dst = all empty;
 *   for i = 0 .. w*h-1 in order, src[i] not empty and dest[i] >= 0:
 *     c = (src[i].x - tx, src[i].y - ty)
 *     D = dst[dest[i]], S_D its bin sum, S its own
 *     D.centroid = c if D is empty, else round((S_D D + S c) / (S_D + S))
 *                  per axis (k_hpolar_wavg, ties away from zero)
 *     D.bin_k = lrv_sat_add_s32(D.bin_k, src[i].bin_k)
 * so histograms meeting in one cell merge by addition, their centroid the
 * evidence-weighted mean (order fixed: ascending source index).
 *
 * Status, checked before dst is written: LRV_ERR_ARG for NULL, or src and
 * dst overlapping; LRV_ERR_SIZE for dims out of k_hpolar_dims_ok;
 * LRV_ERR_RANGE for |tx| or |ty| above 2 K_HPOLAR_MAX_REL_MM, a dest
 * outside -1..w*h-1, or a non-empty source with dest >= 0 whose moved
 * centroid is beyond K_HPOLAR_MAX_REL_MM.  No allocation; two passes. */
#ifndef K_HPOLAR_SHIFT_S32_H
#define K_HPOLAR_SHIFT_S32_H

#include <stdint.h>

#include "k_hpolar.h"

typedef struct {
    int32_t tx_mm, ty_mm;     /* new centre - old centre, world axes */
} k_hpolar_shift_params_t;

lrv_status_t k_hpolar_shift_s32(const k_hpolar_shift_params_t *p, k_dims_t dims, const k_hpolar_cell_t *src,
                                const int32_t *dest, k_hpolar_cell_t *dst);

/* Float twin: the same moves and merges with double bins and exact means.
 * Same arguments and errors (the range checks on the double centroids). */
lrv_status_t k_hpolar_shift_s32_ref(const k_hpolar_shift_params_t *p, k_dims_t dims,
                                    const k_hpolar_cell_ref_t *src, const int32_t *dest,
                                    k_hpolar_cell_ref_t *dst);

#endif
