/* k_plane_refit.h - principal-component refit of a plane (thesis 4.4.2): the
 * inliers of a plane are gathered into exact integer moments, whose
 * covariance is eigen-decomposed; the normal is the eigenvector of the
 * smallest eigenvalue and the plane passes through the inliers' mean.
 *
 * k_plane_inliers_s16 (per point, integer only).  The plane goes to its
 * fixed-point form (k_plane_to_fixed: Q1.14 normal, whole-mm offset, rounded to
 * nearest, ties away from zero).  A point is an inlier when
 *     |n_q1_14 . p_mm + d_mm * 2^14| <= thresh_mm * 2^14,
 * compared exactly in int32_t (both sides < 2^31, see k_plane.h), i.e. its
 * distance to the quantised plane is at most thresh_mm with no rounding of
 * the distance itself.  Moments are exact int64_t sums: sums of coordinates
 * (|.| <= 32767 n) and of products (|.| <= 2^30 n) cannot overflow for
 * n < 2^33 points, far beyond any n_points an int can hold.
 *
 * k_plane_refit (per plane, double).  mean = s / n; covariance
 * C = (S2 - s mean^T) / n in mm^2 (the int64 sums converted to double; IEEE
 * + - * / only, so bit-identical on every target); k_sym3_eigen; normal =
 * eigenvector of the smallest eigenvalue, sign chosen so n_z > 0 (for a
 * vertical plane, n_z == 0, so that the first non-zero of n_x, n_y is > 0);
 * d = -(n . mean) / 1000 in metres.  Output floats are the doubles rounded
 * once.
 */
#ifndef K_PLANE_REFIT_H
#define K_PLANE_REFIT_H

#include <stdint.h>

#include "k_plane.h"
#include "lrv_status.h"

/* Exact integer sums over points: count, coordinates (mm) and their
 * products (mm^2). */
typedef struct {
    int64_t n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz;
} k_moments3_t;

#define K_MOMENTS3_INIT { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 }

/* Cyclic Jacobi sweeps are stopped after this many; 3x3 matrices converge to
 * machine precision in 4 to 6. */
#define K_SYM3_MAX_SWEEPS 32

/* A refit whose middle eigenvalue is below this (mm^2) has inliers on a line
 * (or a point), not a plane: its normal is undefined. */
#define K_PLANE_REFIT_MIN_EVAL1_MM2 1.0

/* Adds to acc the points of xyz_mm (n_points interleaved int16_t mm) within
 * thresh_mm of pl, as defined above; acc is not cleared (several calls
 * accumulate).  n_points == 0 is a no-op (xyz_mm may be NULL).  LRV_ERR_ARG on
 * NULL, n_points < 0 or thresh_mm outside 0..K_PLANE_D_MM_MAX; LRV_ERR_RANGE
 * if pl has no fixed-point form (k_plane.h).  acc is untouched on error. */
lrv_status_t k_plane_inliers_s16(const k_plane_t *pl, int32_t thresh_mm, const int16_t *xyz_mm,
                                 int n_points, k_moments3_t *acc);

/* Eigen-decomposition of the symmetric 3x3 matrix a (row-major; only the
 * upper triangle a[0], a[1], a[2], a[4], a[5], a[8] is read): evals ascending,
 * evecs row-major with column c the unit eigenvector of evals[c], the columns
 * a right-handed orthonormal basis (det +1).  Cyclic Jacobi (rotations
 * t = sgn(theta) / (|theta| + sqrt(theta^2 + 1)), theta = (a_qq - a_pp) /
 * (2 a_pq)), at most K_SYM3_MAX_SWEEPS sweeps, stopping when a sweep leaves
 * every off-diagonal element negligible beside its diagonal pair; sqrt and
 * + - * / only, so the result is bit-identical on every IEEE target.
 * Accuracy (tests/test_host_plane_eigen.c, about 10000 random, prescribed-
 * spectrum and plane-covariance matrices; eps = 2^-52, |A| the largest
 * |eigenvalue|): eigenvalues within 3.6 eps |A| of the long-double Rayleigh
 * quotient of their own vector and within 10 eps |A| of Eigen's
 * SelfAdjointEigenSolver; eigenvectors within 6.4 eps |A| / gap of Eigen's;
 * residual |A v - l v| under 3 eps |A|.
 * LRV_ERR_ARG on NULL or a non-finite or huge (|a_ij| > 1e150) element;
 * LRV_ERR_RANGE if it has not converged (never seen).  Outputs are written
 * only on success. */
lrv_status_t k_sym3_eigen(const double a[9], double evals[3], double evecs[9]);

/* The refit of acc's points as defined above; evals (may be NULL) gets the
 * covariance's eigenvalues, ascending, in mm^2 (evals[0] is the variance of
 * the inliers' distances to the fitted plane).  LRV_ERR_ARG on NULL out or
 * acc; LRV_ERR_RANGE with fewer than 3 points or a degenerate set (middle
 * eigenvalue below K_PLANE_REFIT_MIN_EVAL1_MM2); out is untouched then (evals is filled when the
 * eigen-decomposition was reached). */
lrv_status_t k_plane_refit(const k_moments3_t *acc, k_plane_t *out, double evals[3]);

#endif
