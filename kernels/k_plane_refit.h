/* k_plane_refit.h - principal-component refit of a plane (thesis 4.4.2),
 * float helpers run once per plane: the inliers' exact integer moments
 * (k_moments3_t, gathered by k_plane_inliers_s16) give a covariance, whose
 * eigenvector of the smallest eigenvalue is the normal; the plane passes
 * through the inliers' mean.
 *
 * k_plane_refit (per plane, double).  mean = s / n; covariance
 * C = (S2 - s mean^T) / n in mm^2 (the int64 sums converted to double; IEEE
 * + - * / only, so bit-identical on every target); k_sym3_eigen; normal =
 * eigenvector of the smallest eigenvalue, sign chosen so n_z > 0 (for a
 * vertical plane, n_z == 0, so that the first non-zero of n_x, n_y is > 0);
 * d = -(n . mean) / 1000 in metres.  Output floats are the doubles rounded
 * once.  Measured accuracy of k_sym3_eigen: docs/tuning/plane_refit.md.
 */
#ifndef K_PLANE_REFIT_H
#define K_PLANE_REFIT_H

#include <stdint.h>

#include "k_plane.h"
#include "lrv_status.h"

/* Cyclic Jacobi sweeps are stopped after this many (LRV_ERR_RANGE then). */
#define K_SYM3_MAX_SWEEPS 32

/* A refit whose middle eigenvalue is below this (mm^2) has inliers on a line
 * (or a point), not a plane: its normal is undefined. */
#define K_PLANE_REFIT_MIN_EVAL1_MM2 1.0

/* Eigen-decomposition of the symmetric 3x3 matrix a (row-major; only the
 * upper triangle a[0], a[1], a[2], a[4], a[5], a[8] is read): evals ascending,
 * evecs row-major with column c the unit eigenvector of evals[c], the columns
 * a right-handed orthonormal basis (det +1).  Cyclic Jacobi (rotations
 * t = sgn(theta) / (|theta| + sqrt(theta^2 + 1)), theta = (a_qq - a_pp) /
 * (2 a_pq)), at most K_SYM3_MAX_SWEEPS sweeps, stopping when a sweep leaves
 * every off-diagonal element negligible beside its diagonal pair; sqrt and
 * + - * / only, so the result is bit-identical on every IEEE target
 * (tests/test_host_plane_eigen.c bounds its accuracy against Eigen).
 * LRV_ERR_ARG on NULL; LRV_ERR_RANGE on a non-finite or huge
 * (|a_ij| > 1e150) element, or if it has not converged (never seen).  Outputs are written
 * only on success. */
lrv_status_t k_sym3_eigen(const double a[9], double evals[3], double evecs[9]);

/* The refit of acc's points as defined above; evals (may be NULL) gets the
 * covariance's eigenvalues, ascending, in mm^2 (evals[0] is the variance of
 * the inliers' distances to the fitted plane).  LRV_ERR_ARG on NULL out or
 * acc; LRV_ERR_RANGE with fewer than 3 points or a degenerate set (middle
 * eigenvalue below K_PLANE_REFIT_MIN_EVAL1_MM2); out is untouched then
 * (evals is filled when the eigen-decomposition was reached).  No
 * allocation. */
lrv_status_t k_plane_refit(const k_moments3_t *acc, k_plane_t *out, double evals[3]);

#endif
