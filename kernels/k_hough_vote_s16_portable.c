/* k_hough_vote_s16_portable.c - the portable path of k_hough_vote_s16's
 * block step (see k_hough_vote_s16_internal.h): plain C, branch-free, that
 * the compiler may vectorise.  The reference for the SIMD paths. */
#include "k_hough_vote_s16_internal.h"

/* b->u[p] = min(offset_mm - off_min_mm, range) for the first n8 lanes, for
 * the negated normal (nx, ny, nz), so v = -dot is a plain dot product
 * (k_hough_vote_s16.h gives the rounding). */
static void block_offsets(k_hough_vote_block_t *b, int n8, int32_t nx, int32_t ny, int32_t nz,
                          uint32_t bias, uint32_t range)
{
    int p;
    for (p = 0; p < n8; p++) {
        int32_t v = nx * b->xy[2 * p] + ny * b->xy[2 * p + 1] + nz * b->z0[2 * p];
        uint32_t u = ((uint32_t)v + bias + (uint32_t)(v >= 0)) >> 14;
        b->u[p] = (uint16_t)(u < range ? u : range);
    }
}

void k_hough_vote_block_portable(const k_hough_table_t *t, k_hough_vote_block_t *b, int nb,
                                 k_hough_votes_t *votes)
{
    int c, n8 = (nb + 7) & ~7;
    for (c = 0; c < K_HOUGH_NORMALS; c++) {
        block_offsets(b, n8, -t->n_q1_14[c][0], -t->n_q1_14[c][1], -t->n_q1_14[c][2], t->off_bias,
                      t->off_range_mm);
        k_hough_vote_tally(t->off_bin, b->u, nb, votes->v + (size_t)c * K_HOUGH_BINS);
    }
}
