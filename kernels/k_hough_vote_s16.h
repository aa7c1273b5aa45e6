/* k_hough_vote_s16.h - Hough votes of int16_t millimetre points over pitch,
 * roll and offset (thesis 4.4.2); the parameter space, its table and its
 * vote tensor are k_hough_table.h's.
 *
 * Fixed point (the integer model the tests replay):
 *   n_q1_14    = the table's Q1.14 unit normal of bin (i, j).
 *   dot        = n_q1_14 . p_mm in int32_t, exact (|dot| < 16385 * 56756 < 2^30;
 *                no guard bits needed, 1 bit of headroom left).
 *   offset_mm  = round(-dot / 2^14), to nearest, ties away from zero, int32_t.
 *   u          = offset_mm - off_min_mm; no vote unless 0 <= u < range, with
 *                range = off_max_mm - off_min_mm.
 *   k          = floor(64 u / range), exactly: the table's off_bin[u].
 *   v[i,j,k]  += 1 for every point, saturating at UINT16_MAX (lrv_sat_s32_to_u16
 *                of the cell plus the block's count for it, at most 65535 + 1024).
 * Points outside the offset range, for the normals for which they are, cast
 * no vote.  The result does not depend on the order of the points or on how
 * they are split between calls.  In the inner loop offset_mm - off_min_mm is
 * formed in one step, without a negative right shift, as
 *   u = (v + 8191 + [v >= 0] - off_min_mm * 2^14) >> 14
 * in uint32_t with v = -dot (the table's off_bias): the true value is below
 * 2^31 in magnitude, and a negative one wraps to at least 2^31, i.e.
 * u >= 2^17 > range, no vote.  That is the rounding of
 * lrv_rshift_round_s32_bounded(v, 14) with the offset folded into its bias.
 *
 * Method: the points are taken in blocks of K_HOUGH_VOTE_BLOCK, rearranged
 * into the scratch (x, y pairs and z, 0 pairs); for each of the 4096 normals
 * the block's clamped offsets u are computed in one branch-free loop (the
 * step that has SIMD paths), then tallied through off_bin into small local
 * histograms and added into the normal's 64 cells.  Cost: n_points * 4096
 * votes.  Design notes: docs/tuning/hough_vote.md.
 *
 * Paths (lrv_simd.h; K_HOUGH_VOTE_S16_PATHS): portable C (which the compiler
 * may vectorise), SSE2 on x86 (pmaddwd; chosen for ctx->path SSE2 or AVX2).
 * Every path gives the same votes bit for bit.
 */
#ifndef K_HOUGH_VOTE_S16_H
#define K_HOUGH_VOTE_S16_H

#include <stddef.h>
#include <stdint.h>

#include "k_hough_table.h"
#include "lrv_kernel.h"

#define K_HOUGH_VOTE_BLOCK 1024        /* points per block of the voting loop */

/* Scratch bytes of k_hough_vote_s16 (a constant expression, for static
 * buffers): one block of K_HOUGH_VOTE_BLOCK points as x, y and z, 0 int16_t
 * pairs and their uint16_t offsets.  The scratch must be 16-byte aligned. */
#define K_HOUGH_VOTE_S16_BUFFER_SIZE ((size_t)10 * (size_t)K_HOUGH_VOTE_BLOCK)
#define K_HOUGH_VOTE_S16_BUFFER_ALIGN 16

/* The paths k_hough_vote_s16 has in this build (mask of LRV_PATH_BIT). */
#define K_HOUGH_VOTE_S16_PATHS \
    (LRV_PATH_BIT(LRV_PATH_PORTABLE) | (LRV_BUILD_X86 ? LRV_PATH_BIT(LRV_PATH_SSE2) : 0u))

/* K_HOUGH_VOTE_S16_BUFFER_SIZE. */
size_t k_hough_vote_s16_get_buffer_size(void);

/* Adds the votes of n_points points (xyz_mm interleaved x, y, z, int16_t mm)
 * to votes, as documented above; up to n_points * 4096 votes, each cell
 * saturating at UINT16_MAX.  ctx: at least K_HOUGH_VOTE_S16_BUFFER_SIZE bytes
 * of 16-byte aligned scratch (its contents are then unspecified) and the
 * path; t: a built table (read only).  n_points == 0 is a no-op (xyz_mm may
 * then be NULL).  LRV_ERR_ARG on a NULL pointer or NULL / misaligned scratch,
 * LRV_ERR_SIZE on scratch too small or n_points < 0, LRV_ERR_RANGE on a
 * ctx->path outside lrv_path_t, LRV_ERR_STATE on a table not built; votes is
 * untouched on error.  No allocation; on the stack only the tally's small
 * histograms. */
lrv_status_t k_hough_vote_s16(const k_ctx_t *ctx, const k_hough_table_t *t, const int16_t *xyz_mm,
                              int32_t n_points, k_hough_votes_t *votes);

/* Float reference of k_hough_vote_s16 for tests: the exact unit normals (in
 * double, k_hough_normal_get), d = -(n . p) in double and the bin
 * floor(64 (d - off_min_mm) / range) for d in [off_min_mm, off_max_mm).
 * It differs from the kernel only for points within a few millimetres of an
 * offset-bin boundary (Q14 normal rounding, up to |p| * 5.3e-5 mm, and the
 * offset rounding, 0.5 mm), and then by one bin.  The same errors, without
 * the scratch's. */
lrv_status_t k_hough_vote_s16_ref(const k_hough_table_t *t, const int16_t *xyz_mm, int32_t n_points,
                                  k_hough_votes_t *votes);

#endif
