/* k_hough_table.h - the parameter space of the ground-plane Hough transform
 * over pitch, roll and offset, 64 bins each (thesis 4.4.2): its table, its
 * vote tensor and the plane of a cell.  The kernels that use them are
 * k_hough_vote_s16 (points to votes) and k_hough_peak_u16 (votes to the
 * strongest cell).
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
 * The table (k_hough_table_init, once, in double with sqrt only):
 *   n_q1_14[i * 64 + j] = round(n_ij * 2^14), Q1.14 int16_t, rounded to
 *                         nearest, ties away from zero (lrv_round_f64_s32);
 *   off_bin[u]          = floor(64 u / range) for 0 <= u < range, and 64 (no
 *                         vote) from range up to K_HOUGH_OFF_RANGE_MAX_MM,
 *                         with range = off_max_mm - off_min_mm;
 *   off_bias            = 8191 - off_min_mm * 2^14 (mod 2^32), the rounding
 *                         and offset bias of k_hough_vote_s16's inner loop.
 */
#ifndef K_HOUGH_TABLE_H
#define K_HOUGH_TABLE_H

#include <math.h>
#include <stdint.h>

#include "k_plane.h"
#include "lrv_status.h"

#define K_HOUGH_BINS   64
#define K_HOUGH_NORMALS (K_HOUGH_BINS * K_HOUGH_BINS)
#define K_HOUGH_CELLS  (K_HOUGH_BINS * K_HOUGH_BINS * K_HOUGH_BINS)

#define K_HOUGH_SLOPE_MAX_LIMIT 1.0f  /* slope_max in (0, 1]: at most 45 degrees */
#define K_HOUGH_OFF_LIMIT_MM    65535 /* |off_min_mm|, |off_max_mm| <= 65.535 m */
#define K_HOUGH_OFF_RANGE_MIN_MM 64   /* offset bins at least 1 mm wide */
#define K_HOUGH_OFF_RANGE_MAX_MM 16384 /* offset bins at most 256 mm wide */

/* Built once by k_hough_table_init; read-only afterwards.  Caller-owned, at
 * most 41000 bytes (asserted below), no alignment needed. */
typedef struct {
    float slope_max;        /* |a|, |b| <= slope_max; bins uniform in slope */
    int32_t off_min_mm, off_max_mm;   /* offset range of the 64 offset bins */
    int16_t n_q1_14[K_HOUGH_NORMALS][3];/* unit normals in Q1.14, index i_pitch * 64 + j_roll */
    uint32_t off_range_mm;  /* off_max_mm - off_min_mm, 0 before a successful init */
    uint32_t off_bias;      /* 8191 - off_min_mm * 2^14 (mod 2^32): u = (v + off_bias + [v >= 0]) >> 14 */
    uint8_t off_bin[K_HOUGH_OFF_RANGE_MAX_MM + 1];   /* floor(64 u / range); [range] = 64, no vote */
} k_hough_table_t;

_Static_assert(sizeof(k_hough_table_t) <= 41000, "k_hough_table_t: the size its comment quotes");

/* The vote tensor, [pitch][roll][offset], uint16_t tallies: 512 KiB
 * (asserted below); caller-owned, usually static.  The caller clears it
 * (memset 0) before a fresh vote. */
typedef struct {
    uint16_t v[K_HOUGH_CELLS];
} k_hough_votes_t;

_Static_assert(sizeof(k_hough_votes_t) == 512u * 1024u, "k_hough_votes_t: the size its comment quotes");

/* 1 if t is a successfully built table (t may be NULL: 0). */
static inline int k_hough_table_ready(const k_hough_table_t *t)
{
    return t && t->off_range_mm >= (uint32_t)K_HOUGH_OFF_RANGE_MIN_MM &&
           t->off_range_mm <= (uint32_t)K_HOUGH_OFF_RANGE_MAX_MM;
}

/* The exact unit normal n_ij of bin (i, j) in double (the value the table
 * rounds, and the float twin's normal): the slope of bin i is written
 * slope_max * (2 i + 1 - 64) / 64, so a_{63-i} = -a_i exactly.  sqrt and
 * + - * / only: the same bits on every IEEE target.  i, j in 0..63. */
static inline void k_hough_normal_get(float slope_max, int i, int j, double n[3])
{
    double a = (double)slope_max * (double)(2 * i + 1 - K_HOUGH_BINS) / (double)K_HOUGH_BINS;
    double b = (double)slope_max * (double)(2 * j + 1 - K_HOUGH_BINS) / (double)K_HOUGH_BINS;
    double inv = 1.0 / sqrt(1.0 + a * a + b * b);
    n[0] = -a * inv;
    n[1] = -b * inv;
    n[2] = inv;
}

/* Fills t for slope_max in (0, K_HOUGH_SLOPE_MAX_LIMIT] and an offset range
 * with off_min_mm < off_max_mm, both within +-K_HOUGH_OFF_LIMIT_MM, between
 * K_HOUGH_OFF_RANGE_MIN_MM and K_HOUGH_OFF_RANGE_MAX_MM apart.  LRV_ERR_ARG on
 * NULL t, LRV_ERR_RANGE for a parameter outside that domain (NaN included);
 * on error t is left unusable (its off_range_mm is 0: the kernels then return
 * LRV_ERR_STATE).  Init-time (double arithmetic), no allocation. */
lrv_status_t k_hough_table_init(k_hough_table_t *t, float slope_max,
                                int32_t off_min_mm, int32_t off_max_mm);

/* The plane of cell (i_pitch, j_roll, k_off): the unit normal n_ij in float
 * (from the exact slopes, k_hough_normal_get, not the Q14 table) and d = the
 * offset bin's centre, off_min_mm + (k_off + 1/2) * range / 64, in metres.
 * LRV_ERR_ARG on NULL, LRV_ERR_RANGE for an index outside 0..63,
 * LRV_ERR_STATE for a table not built; *plane is written only on success. */
lrv_status_t k_hough_cell_plane(const k_hough_table_t *t, int i_pitch, int j_roll, int k_off,
                                k_plane_t *plane);

#endif
