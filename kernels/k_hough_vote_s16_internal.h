/* k_hough_vote_s16_internal.h - internal to k_hough_vote_s16*.c (not for
 * callers): the scratch layout, the step every path implements and the
 * tally the paths share.
 *
 * The step, k_hough_vote_block_<path>, votes one block of points (already
 * rearranged in the scratch by k_hough_vote_s16.c) for all 4096 normals:
 * per normal the block's offsets u (the path's own loop, the same integers
 * on every path), then k_hough_vote_tally below.
 */
#ifndef K_HOUGH_VOTE_S16_INTERNAL_H
#define K_HOUGH_VOTE_S16_INTERNAL_H

#include <stdint.h>
#include <string.h>

#include "k_hough_vote_s16.h"
#include "lrv_fixed.h"

/* One block of points in the scratch: x, y pairs and z, 0 pairs (pmaddwd's
 * layout; the portable loop reads the same arrays), and the offsets u of the
 * normal being voted.  Lanes from the block's count up to the next multiple
 * of 8 hold the origin: computed, never tallied. */
typedef struct {
    _Alignas(16) int16_t xy[2 * K_HOUGH_VOTE_BLOCK];
    _Alignas(16) int16_t z0[2 * K_HOUGH_VOTE_BLOCK];
    _Alignas(16) uint16_t u[K_HOUGH_VOTE_BLOCK];
} k_hough_vote_block_t;

_Static_assert(sizeof(k_hough_vote_block_t) <= K_HOUGH_VOTE_S16_BUFFER_SIZE,
               "K_HOUGH_VOTE_S16_BUFFER_SIZE holds one block");
_Static_assert(_Alignof(k_hough_vote_block_t) <= K_HOUGH_VOTE_S16_BUFFER_ALIGN,
               "K_HOUGH_VOTE_S16_BUFFER_ALIGN is the block's alignment");

/* Votes the first nb points of b (1 <= nb <= K_HOUGH_VOTE_BLOCK) into
 * votes for every normal of t.  b->u is overwritten. */
void k_hough_vote_block_portable(const k_hough_table_t *t, k_hough_vote_block_t *b, int nb,
                                 k_hough_votes_t *votes);
void k_hough_vote_block_sse2(const k_hough_table_t *t, k_hough_vote_block_t *b, int nb,
                             k_hough_votes_t *votes);

/* Tallies the nb offsets u (each <= range; bin[range] = 64 collects the
 * points that cast no vote) into the normal's 64 cells of row, saturating.
 * Four histograms in turn, so a run of equal bins does not stall on its own
 * store; each count <= K_HOUGH_VOTE_BLOCK, so the sum plus the cell fits
 * int32_t and lrv_sat_s32_to_u16 clamps it at UINT16_MAX. */
static inline void k_hough_vote_tally(const uint8_t *bin, const uint16_t *u, int nb, uint16_t *row)
{
    uint16_t h[4][K_HOUGH_BINS + 1];
    int p, k, nb4 = nb & ~3;
    memset(h, 0, sizeof h);
    for (p = 0; p < nb4; p += 4) {
        h[0][bin[u[p]]]++;
        h[1][bin[u[p + 1]]]++;
        h[2][bin[u[p + 2]]]++;
        h[3][bin[u[p + 3]]]++;
    }
    for (; p < nb; p++)
        h[0][bin[u[p]]]++;
    for (k = 0; k < K_HOUGH_BINS; k++)
        row[k] = lrv_sat_s32_to_u16((int32_t)row[k] + h[0][k] + h[1][k] + h[2][k] + h[3][k]);
}

#endif
