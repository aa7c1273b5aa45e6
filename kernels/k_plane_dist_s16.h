/* k_plane_dist_s16.h - signed distance of each point to the nearest of up to
 * K_PLANE_DIST_MAX_PLANES planes (thesis 4.4.2, the "plane distance" pd).
 *
 * Fixed point.  Each plane goes to its fixed-point form once per call
 * (k_plane_to_fixed: normal in Q1.14, offset in whole mm, both rounded to
 * nearest, ties away from zero).  Per point and plane the distance in Q14 mm
 *     e = n_q1_14 . p_mm + d_mm * 2^14
 * is exact in int32_t (|e| < 2.01e9, no guard bits needed; k_plane.h).  The
 * nearest plane is the one of smallest |e| (exact integer comparison; ties go
 * to the lowest plane index).  Its distance is stored as
 *     dist_mm = sat_s16(round(e / 2^14)),
 * rounded to nearest with ties away from zero (lrv_rshift_round_s32_bounded,
 * |e| is within its domain), then saturated to [-32768, 32767] mm
 * (lrv_sat_s32_to_s16).  Positive is above the plane (on the side its normal
 * points to).  Quantisation: against the float planes the result is within
 * 0.5 mm (offset) + |p| * 0.5 * sqrt(3) / 16384 (normal) + 0.5 mm (output
 * rounding): under 4 mm anywhere in the int16 cube, 1.8 mm within 15 m.
 *
 * Method: chunks of points, planes outer and points inner, branch-free
 * loops of a fixed trip count (the compiler may vectorise them); the chunk's
 * buffers are on the stack, within lrv's 4096-byte limit per function
 * (docs/tuning/plane_dist.md).
 */
#ifndef K_PLANE_DIST_S16_H
#define K_PLANE_DIST_S16_H

#include <stdint.h>

#include "k_plane.h"
#include "lrv_status.h"

#define K_PLANE_DIST_MAX_PLANES 8

/* The planes to measure against (caller-owned, read only during the call). */
typedef struct {
    const k_plane_t *planes;           /* n_planes planes */
    int32_t n_planes;                  /* 1..K_PLANE_DIST_MAX_PLANES */
} k_plane_dist_params_t;

/* For each of n_points points (xyz_mm interleaved x, y, z, int16_t mm),
 * dist_mm[i] and plane_idx[i] (0..n_planes - 1) as above.  n_points == 0 is
 * a no-op (the point and output pointers may then be NULL).  LRV_ERR_ARG on
 * NULL; LRV_ERR_SIZE on n_points < 0 or n_planes outside
 * 1..K_PLANE_DIST_MAX_PLANES; LRV_ERR_RANGE if a plane has no fixed-point
 * form (k_plane.h).  Nothing is written on error.  No allocation. */
lrv_status_t k_plane_dist_s16(const k_plane_dist_params_t *p, const int16_t *xyz_mm, int32_t n_points,
                              int16_t *dist_mm, uint8_t *plane_idx);

/* Float reference for tests: the same choice and output from the float
 * planes in double (distance n . p + d, in mm, the plane of smallest |.|,
 * ties to the lowest index), rounded to nearest (ties away from zero) and
 * saturated.  Same arguments and errors. */
lrv_status_t k_plane_dist_s16_ref(const k_plane_dist_params_t *p, const int16_t *xyz_mm, int32_t n_points,
                                  int16_t *dist_mm, uint8_t *plane_idx);

#endif
