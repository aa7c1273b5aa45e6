/* k_hough_peak_u16.h - the strongest cell of a Hough vote tensor (uint16_t
 * tallies, k_hough_table.h) and its plane.
 *
 * The scan takes each normal's row of 64 offset cells, its maximum, and the
 * first row whose maximum beats every earlier row's; within that row the
 * first cell of that value.  That is the cell of the highest tally with the
 * lowest flat index (i * 64 + j) * 64 + k.  Integers only; one pass over the
 * 512 KiB tensor.
 */
#ifndef K_HOUGH_PEAK_U16_H
#define K_HOUGH_PEAK_U16_H

#include <stdint.h>

#include "k_hough_table.h"
#include "lrv_status.h"

typedef struct {
    int i_pitch, j_roll, k_off;  /* bin indices of the peak */
    uint32_t votes;              /* its tally */
    k_plane_t plane;             /* the cell's plane (k_hough_cell_plane) */
} k_hough_peak_t;

/* The cell with the most votes; ties go to the lowest flat index.  An
 * all-zero tensor gives cell 0 with 0 votes (the caller decides what is too
 * weak).  t: the table the votes were cast with (for the plane).
 * LRV_ERR_ARG on NULL, LRV_ERR_STATE on a table not built; *peak is written
 * only on success.  No allocation, a few words of stack. */
lrv_status_t k_hough_peak_u16(const k_hough_table_t *t, const k_hough_votes_t *votes,
                              k_hough_peak_t *peak);

#endif
