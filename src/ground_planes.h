/* ground_planes.h - multi-plane ground estimation (thesis 4.4.2, SPEC 4
 * "Ground planes"): up to GP_MAX_PLANES planes fitted one after another to a
 * stereo point cloud, each by Hough voting of a random subset of the points
 * still in play (k_hough_vote_s16) and a PCA refit of the Hough plane's
 * inliers (k_plane_refit); the points near each plane are removed before the
 * next is sought.
 *
 * Points: int16_t millimetres, interleaved x, y, z, in the body frame (x
 * forward, y left, z up, origin on the ground under the vehicle; the caller
 * drops points beyond 32.767 m per coordinate).  Planes: k_plane_t
 * (n . p + d = 0, unit n with n_z > 0, d in metres).
 *
 * One plane, in order (all counts over the points not yet removed, "left"):
 *  1. fewer than min_points left: stop.
 *  2. subset: min(subset, left) points by stratified sampling of the left
 *     points in input order (the j-th of `subset` equal strata of ranks gives
 *     one point at a uniformly drawn rank), drawn from an xorshift32 PRNG
 *     seeded from cfg.seed at the start of every gp_fit call.
 *  3. Hough vote of the subset, peak (k_hough_peak_u16).  Fewer than min_votes in
 *     the peak cell: stop (peak too weak; see the defaults for the scale).
 *  4. refit 1: PCA of the left points within refit_thresh_mm of the Hough
 *     plane (wide: the Hough plane is quantised, half a slope bin is about
 *     0.3 degrees, 7 cm at 12 m); then refine_passes refits, each of the left
 *     points within refine_thresh_mm of the previous refit (tight: the band
 *     is centred on the data now, and a narrow band takes in less of a
 *     neighbouring facet where two facets meet, whose pull on the fit grows
 *     with the band's width squared; each pass shrinks what is left of that
 *     pull).  A failed refit (fewer than 3 or collinear inliers): stop.
 *  5. validity of the last refit: at least min_inliers inliers, and per-axis
 *     slopes |n_x| / n_z and |n_y| / n_z at most slope_max plus one slope bin
 *     (2 slope_max / 64), which also rejects vertical planes (a wall).  An
 *     invalid plane: stop.
 *  6. the plane is kept; the left points within remove_thresh_mm of it
 *     (|k_plane_dist_s16| <= remove_thresh_mm) are removed.
 * The first plane failing means no supervision: LRV_ERR_NOT_FOUND.
 *
 * What it does not judge: whether a plane's inliers form a surface or a
 * slice through a volume.  Clutter that is dense and thin enough to give a
 * Hough peak of min_votes (uniform clutter less than about 1 m deep over the
 * whole view, at the defaults) can yield a plane through it; the
 * supervisor's moments filter and labels handle what planes cannot (thesis
 * 4.4.2).
 *
 * Determinism: integer kernels, and IEEE double/float with + - * / sqrt only
 * in the refit and checks, so the same input gives the same result bit for
 * bit on x86-64, aarch64 and i686 (SSE2).
 *
 * Cost: per plane one Hough vote of the subset (subset * 4096 votes) and
 * 1 + refine_passes + 1 linear passes over the points left (the last is the
 * removal, skipped after the last plane).  Memory: gp_state_t is about
 * 1.8 MiB, caller-owned (static).  Timing: platform/timing/lrv_timing_planes.c.
 */
#ifndef GROUND_PLANES_H
#define GROUND_PLANES_H

#include <stdint.h>

#include "k_hough_table.h"
#include "k_hough_vote_s16.h"
#include "k_plane.h"
#include "lrv_kernel.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"

#define GP_MAX_PLANES 3
#define GP_MAX_POINTS (512 * 384)
#define GP_MAX_SUBSET 4096

typedef struct {
    int max_planes;          /* 1..GP_MAX_PLANES */
    int subset;              /* points that vote per plane, 16..GP_MAX_SUBSET */
    uint32_t seed;           /* xorshift32 seed (0 is replaced by 0x9e3779b9) */
    float slope_max;         /* Hough |pitch|, |roll| slope bound, (0, 1] */
    int32_t off_min_mm, off_max_mm;  /* Hough offset (d) range, mm */
    int32_t refit_thresh_mm; /* Hough-plane inliers used for the first PCA refit */
    int32_t refine_thresh_mm;/* previous-refit inliers used by each refine pass */
    int refine_passes;       /* 0..GP_MAX_REFINE_PASSES tight refits after the first */
    int32_t remove_thresh_mm;/* points this close to a found plane are removed before the next */
    int min_points;          /* stop when fewer points remain (>= 3) */
    int min_inliers;         /* a plane with fewer (last) refit inliers is not valid (>= 3) */
    int min_votes;           /* a Hough peak with fewer votes is too weak (>= 1) */
    lrv_clock_t clock;       /* times every gp_fit for the telemetry (default none) */
    int64_t period_ns;       /* a fit's budget for the telemetry (default 500 ms, the slow loop's) */
} gp_cfg_t;

#define GP_MAX_REFINE_PASSES 8

/* Defaults, for the 512x384 long-range cloud (SPEC 2: cameras 1 m up, 12
 * degrees down, stereo out to about 12 m): max_planes 3 (thesis), subset
 * 512, slope_max tan(20 deg), offsets -2.080..2.016 m (bins of exactly
 * 64 mm: a power-of-two range makes the offset binning exact, and d = 0,
 * the ground under the vehicle, sits at the centre of bin 32), refit 150 mm,
 * refine 60 mm x 3 passes, remove 100 mm, min_points and min_inliers 300,
 * min_votes 48 (9.4% of the subset).  The reasoning and the measurements
 * behind each: docs/tuning/ground_planes.md. */
#define GP_CFG_DEFAULT {                                                          \
    .max_planes = 3, .subset = 512, .seed = 0x2545f491u,                          \
    .slope_max = 0.36397023f, .off_min_mm = -2080, .off_max_mm = 2016,            \
    .refit_thresh_mm = 150, .refine_thresh_mm = 60, .refine_passes = 3,           \
    .remove_thresh_mm = 100, .min_points = 300, .min_inliers = 300,               \
    .min_votes = 48, .clock = LRV_CLOCK_NONE, .period_ns = INT64_C(500000000) }

typedef struct {
    k_plane_t plane;         /* the last refit */
    int32_t inliers;         /* its inliers (within refine_thresh_mm of the previous refit) */
    uint32_t votes;          /* the Hough peak's votes */
} gp_plane_t;

typedef struct {
    int n_planes;            /* 0..GP_MAX_PLANES, in the order found */
    gp_plane_t planes[GP_MAX_PLANES];
} gp_result_t;

/* Caller-owned, static (about 1.8 MiB).  Written by gp_init and gp_fit only. */
typedef struct {
    gp_cfg_t cfg;
    int ready;                                /* gp_init succeeded */
    lrv_telemetry_t tel;                      /* gp_fit's steps, times, overruns, assertions */
    k_hough_table_t table;
    k_hough_votes_t votes;
    k_ctx_t vote_ctx;                         /* vote_scratch and the SIMD path, made in gp_init
                                               * (points into this state: init a state in place) */
    _Alignas(K_HOUGH_VOTE_S16_BUFFER_ALIGN) uint8_t vote_scratch[K_HOUGH_VOTE_S16_BUFFER_SIZE];
    int16_t work_xyz[GP_MAX_POINTS * 3];      /* the points left after a removal, compacted */
    int16_t subset_xyz[GP_MAX_SUBSET * 3];    /* the voting subset */
} gp_state_t;

/* Validates cfg (LRV_ERR_ARG for NULL, LRV_ERR_RANGE for a field outside
 * its domain above) and builds the Hough table.  On error s is left not
 * ready. */
lrv_status_t gp_init(gp_state_t *s, const gp_cfg_t *cfg);

/* Fits up to cfg.max_planes planes to the n_points points xyz_mm (read only;
 * NULL allowed when n_points is 0).  LRV_OK with out->n_planes >= 1;
 * LRV_ERR_NOT_FOUND with out->n_planes == 0 when the first plane fails (too
 * few points, peak too weak, refit degenerate, too few inliers, steeper than
 * slope_max allows).  LRV_ERR_ARG on NULL or n_points < 0,
 * LRV_ERR_SIZE above GP_MAX_POINTS, LRV_ERR_STATE before a successful gp_init
 * (out->n_planes = 0 on every error when out is not NULL).  Never allocates;
 * bounded by GP_MAX_PLANES * (vote + (2 + refine_passes) passes over
 * n_points). */
lrv_status_t gp_fit(gp_state_t *s, const int16_t *xyz_mm, int n_points, gp_result_t *out);

#endif
