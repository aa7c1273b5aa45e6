/* k_hough_plane_s16.h - Hough voting for ground planes over pitch, roll and
 * offset, 64 bins each (thesis 4.4.2), on int16_t millimetre points.
 *
 * Parameter space.  A candidate plane is z = a x + b y + c in the body frame
 * (x forward, y left, z up; see k_plane.h), a the pitch slope and b the roll
 * slope, each in [-slope_max, slope_max] cut into K_HOUGH_BINS uniform bins;
 * bin i has the centre slope  a_i = -slope_max + (i + 1/2) * 2 slope_max / 64.
 * Its unit normal is  n_ij = (-a_i, -b_j, 1) / sqrt(1 + a_i^2 + b_j^2)  (n_z > 0).
 * The offset axis is the plane's d (n . p + d = 0) in millimetres: a point p
 * votes, for every normal, for  d = -(n . p),  binned uniformly over
 * [off_min_mm, off_max_mm).  votes->v[(i * 64 + j) * 64 + k] is the tally of
 * pitch bin i, roll bin j, offset bin k.
 *
 * Fixed point of k_hough_vote_s16 (the integer model the tests replay):
 *   n_q1_14      = round(n_ij * 2^14), Q1.14 int16_t, made once by
 *                k_hough_table_init in double with sqrt only, rounded to
 *                nearest, ties away from zero.
 *   dot        = n_q1_14 . p_mm in int32_t, exact (|dot| < 16385 * 56756 < 2^30;
 *                no guard bits needed, 1 bit of headroom left).
 *   offset_mm  = round(-dot / 2^14), to nearest, ties away from zero, int32_t.
 *   u          = offset_mm - off_min_mm; no vote unless 0 <= u < range, with
 *                range = off_max_mm - off_min_mm.
 *   k          = floor(64 u / range), exactly: a table of range entries made
 *                at init (t->off_bin).
 *   v[i,j,k]  += 1 for every point, saturating at UINT16_MAX.
 * Points outside the offset range, and normals for which they are, cast no
 * vote.  The result does not depend on the order of the points.  In the
 * inner loop offset_mm - off_min_mm is formed in one step, without a
 * negative right shift, as  u = (v + 8191 + [v >= 0] - off_min_mm * 2^14) >> 14
 * in uint32_t with v = -dot: the true value is below 2^31 in magnitude, and
 * a negative one wraps to at least 2^31, i.e. u >= 2^17 > range, no vote.
 *
 * Cost: n_points * 4096 votes.  Points are taken in blocks of K_HOUGH_BLOCK,
 * rearranged into about 10 KiB of stack; for each normal the block's offsets
 * u are computed in a branch-free loop (SSE2 pmaddwd where the target has
 * SSE2, x86-64 and lrv's i686; plain C that the compiler vectorises
 * elsewhere; the two give the same integers), then tallied through the bin
 * table into four small local histograms (so consecutive votes for the same
 * bin do not wait on each other), which are added into the normal's 64 bins
 * of votes.  No other scratch.
 */
#ifndef K_HOUGH_PLANE_S16_H
#define K_HOUGH_PLANE_S16_H

#include <stdint.h>

#include "k_plane.h"
#include "lrv_status.h"

#define K_HOUGH_BINS   64
#define K_HOUGH_NORMALS (K_HOUGH_BINS * K_HOUGH_BINS)
#define K_HOUGH_CELLS  (K_HOUGH_BINS * K_HOUGH_BINS * K_HOUGH_BINS)
#define K_HOUGH_BLOCK  1024           /* points per block of the voting loop */

#define K_HOUGH_SLOPE_MAX_LIMIT 1.0f  /* slope_max in (0, 1]: at most 45 degrees */
#define K_HOUGH_OFF_LIMIT_MM    65535 /* |off_min_mm|, |off_max_mm| <= 65.535 m */
#define K_HOUGH_OFF_RANGE_MIN_MM 64   /* offset bins at least 1 mm wide */
#define K_HOUGH_OFF_RANGE_MAX_MM 16384 /* offset bins at most 256 mm wide */

/* Built once by k_hough_table_init (float/double there, sqrt only); read-only
 * afterwards.  Caller-owned (about 41 KiB). */
typedef struct {
    float slope_max;        /* |a|, |b| <= slope_max; bins uniform in slope */
    int32_t off_min_mm, off_max_mm;   /* offset range of the 64 offset bins */
    int16_t n_q1_14[K_HOUGH_NORMALS][3];/* unit normals in Q1.14, index i_pitch * 64 + j_roll */
    uint32_t off_range_mm;  /* off_max_mm - off_min_mm, 0 before a successful init */
    uint32_t off_bias;      /* 8191 - off_min_mm * 2^14 (mod 2^32): u = (v + off_bias + [v >= 0]) >> 14 */
    uint8_t off_bin[K_HOUGH_OFF_RANGE_MAX_MM + 1];   /* floor(64 u / range); [range] = 64, no vote */
} k_hough_table_t;

/* The vote tensor, [pitch][roll][offset].  512 KiB; caller-owned, usually
 * static.  The caller clears it (memset 0) before a fresh vote. */
typedef struct {
    uint16_t v[K_HOUGH_CELLS];
} k_hough_votes_t;

typedef struct {
    int i_pitch, j_roll, k_off;  /* bin indices of the peak */
    uint32_t votes;              /* its tally */
    k_plane_t plane;             /* the bin centre: unit normal n_ij (float, from
                                    the exact slopes, not the Q14 table) and
                                    d = the offset bin's centre in metres */
} k_hough_peak_t;

/* Fills t for slope_max in (0, K_HOUGH_SLOPE_MAX_LIMIT] and an offset range
 * with off_min_mm < off_max_mm, both within +-K_HOUGH_OFF_LIMIT_MM, between
 * K_HOUGH_OFF_RANGE_MIN_MM and K_HOUGH_OFF_RANGE_MAX_MM apart.  LRV_ERR_ARG on
 * NULL or a parameter outside that domain (t is then left unusable: its
 * off_range_mm is 0). */
lrv_status_t k_hough_table_init(k_hough_table_t *t, float slope_max,
                                int32_t off_min_mm, int32_t off_max_mm);

/* Adds the votes of n_points points (xyz_mm interleaved x, y, z, int16_t mm)
 * to votes, as documented above; up to n_points * 4096 votes, each cell
 * saturating at UINT16_MAX.  n_points == 0 is a no-op (xyz_mm may then be
 * NULL).  LRV_ERR_ARG on NULL, n_points < 0 or an uninitialised table. */
lrv_status_t k_hough_vote_s16(const k_hough_table_t *t, const int16_t *xyz_mm, int n_points,
                              k_hough_votes_t *votes);

/* Float reference of k_hough_vote_s16 for tests: the exact unit normals (in
 * double, from the table's slope_max), d = -(n . p) in double and the bin
 * floor(64 (d - off_min_mm) / range) for d in [off_min_mm, off_max_mm).
 * It differs from the kernel only for points within a few millimetres of an
 * offset-bin boundary (Q14 normal rounding, up to |p| * 5.3e-5 mm, and the
 * offset rounding, 0.5 mm), and then by one bin.  Same arguments and
 * errors. */
lrv_status_t k_hough_vote_s16_ref(const k_hough_table_t *t, const int16_t *xyz_mm, int n_points,
                                  k_hough_votes_t *votes);

/* The cell with the most votes; ties go to the lowest flat index
 * (i * 64 + j) * 64 + k.  An all-zero tensor gives cell 0 with 0 votes (the
 * caller decides what is too weak).  LRV_ERR_ARG on NULL or an
 * uninitialised table. */
lrv_status_t k_hough_peak(const k_hough_table_t *t, const k_hough_votes_t *votes,
                          k_hough_peak_t *peak);

/* The plane of cell (i, j, k): as in k_hough_peak_t.plane.  LRV_ERR_ARG on
 * NULL, an uninitialised table or an index outside 0..63. */
lrv_status_t k_hough_cell_plane(const k_hough_table_t *t, int i_pitch, int j_roll, int k_off,
                                k_plane_t *plane);

#endif
