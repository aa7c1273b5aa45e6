/* k_hpolar_decay_s32.h - the per-frame decay of the h-polar map's
 * histograms (seed 5.2, src/hpolar.h): every bin of every cell times a
 * factor, and cells left with almost nothing emptied.
 *
 * Per cell: bin_k = round(bin_k * decay_q16 / 2^16) for k = 0..4
 * (lrv_qmul_s32: the product of an int32 bin <= 2^31 and a factor <= 2^16
 * is exact in int64, rounded to nearest, ties away from zero; it never
 * exceeds the bin, so nothing saturates).  Then a cell whose bin sum is
 * below min_sum_q16 is emptied: bins and centroid set to 0.  Rounding to
 * nearest alone would leave a floor (a bin b with b (1 - decay) < 1/2 ulp
 * rounds back to b for ever); min_sum_q16 is where evidence is forgotten
 * instead.  Centroids of the other cells are not touched (a uniform scale
 * moves no mean).  Cells are k_hpolar.h's, dims.w * dims.h of them.
 *
 * Status: LRV_ERR_ARG for NULL, LRV_ERR_SIZE for dims out of
 * k_hpolar_dims_ok, LRV_ERR_RANGE for decay_q16 outside 0..65536 or
 * min_sum_q16 negative; cells untouched on error.  No allocation; one pass. */
#ifndef K_HPOLAR_DECAY_S32_H
#define K_HPOLAR_DECAY_S32_H

#include <stdint.h>

#include "k_hpolar.h"

typedef struct {
    int32_t decay_q16;        /* factor per call, Q16, 0..65536 (65536: no decay) */
    int32_t min_sum_q16;      /* a cell summing less is emptied, Q15.16, >= 0 (0: never) */
} k_hpolar_decay_params_t;

lrv_status_t k_hpolar_decay_s32(const k_hpolar_decay_params_t *p, k_dims_t dims, k_hpolar_cell_t *cells);

/* Float twin: bins times decay in double, cells below min_sum (in units of
 * 1.0: min_sum_q16 / 65536) emptied.  Same arguments and errors. */
lrv_status_t k_hpolar_decay_s32_ref(const k_hpolar_decay_params_t *p, k_dims_t dims, k_hpolar_cell_ref_t *cells);

#endif
