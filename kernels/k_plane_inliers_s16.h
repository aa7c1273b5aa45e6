/* k_plane_inliers_s16.h - the exact integer moments of the points near a
 * plane (thesis 4.4.2), which k_plane_refit turns into a refitted plane.
 *
 * The plane goes to its fixed-point form (k_plane_to_fixed: Q1.14 normal,
 * whole-mm offset, rounded to nearest, ties away from zero).  A point is an
 * inlier when
 *     |n_q1_14 . p_mm + d_mm * 2^14| <= thresh_mm * 2^14,
 * compared exactly in int32_t (both sides < 2^31, see k_plane.h), i.e. its
 * distance to the quantised plane is at most thresh_mm with no rounding of
 * the distance itself.  The inliers' count, coordinate sums and product sums
 * are added to a k_moments3_t in int64_t, exactly (k_plane.h: no overflow
 * before 2^33 points, far beyond any int32_t n_points).  No rounding, no
 * saturation.  Method: blocks of points, a branch-free selection pass into
 * an index list on the stack, then the sums over the selected.
 */
#ifndef K_PLANE_INLIERS_S16_H
#define K_PLANE_INLIERS_S16_H

#include <stdint.h>

#include "k_plane.h"
#include "lrv_status.h"

typedef struct {
    k_plane_t plane;                   /* the plane (must have a fixed-point form) */
    int32_t thresh_mm;                 /* band half-width, 0..K_PLANE_D_MM_MAX */
} k_plane_inliers_params_t;

/* Adds to acc the points of xyz_mm (n_points interleaved int16_t mm) within
 * p->thresh_mm of p->plane, as defined above; acc is not cleared (several
 * calls accumulate).  n_points == 0 is a no-op (xyz_mm may be NULL).
 * LRV_ERR_ARG on NULL, LRV_ERR_SIZE on n_points < 0, LRV_ERR_RANGE on
 * thresh_mm outside 0..K_PLANE_D_MM_MAX or a plane with no fixed-point form
 * (k_plane.h).  acc is untouched on error.  No allocation. */
lrv_status_t k_plane_inliers_s16(const k_plane_inliers_params_t *p, const int16_t *xyz_mm, int32_t n_points,
                                 k_moments3_t *acc);

#endif
