/* lrv_timing_planes.h - timing entries of the ground-plane estimation
 * (lrv_timing_planes.c): setup, step and teardown of each, for the registry
 * table (lrv_timing_registry.c).
 *
 * The fixture (lrv_tm_planes_scene) is one eye's 512x384 long-range cloud of
 * a three-facet terrain, cast from the rig of SPEC 2: the left eye, 1.0 m up,
 * pitched 12 degrees down and yawed 22 degrees left, focal length 390 px.
 * Terrain z = max(0, 0.2 (x - 7), 0.15 (y - 3)) metres (flat ground, a rise
 * of 11 degrees beyond 7 m ahead, a bank of 8.5 degrees beyond 3 m to the
 * left); hits within 15 m of the eye on a hashed 80% of the pixels (stereo
 * holes), vertical noise of 2 cm (sum of four hashed uniforms), and 8% of the
 * points replaced by clutter up to 1.5 m above the terrain.  About 100k
 * points; integer-hash inputs, the same on every run.
 */
#ifndef LRV_TIMING_PLANES_H
#define LRV_TIMING_PLANES_H

#include <stdint.h>

#include "lrv_status.h"
#include "lrv_telemetry.h"

/* Fills xyz_mm (room for max_points interleaved points) with the fixture
 * cloud; returns the number of points (at most max_points). */
int lrv_tm_planes_scene(int16_t *xyz_mm, int max_points);

/* gp_fit with GP_CFG_DEFAULT on the fixture cloud: three planes. */
lrv_status_t lrv_tm_gp_fit_setup(void **ctx);
lrv_status_t lrv_tm_gp_fit_step(void *ctx);
void lrv_tm_gp_fit_teardown(void *ctx);
lrv_status_t lrv_tm_gp_fit_telemetry(void *ctx, lrv_telemetry_t *out);

/* k_hough_vote_s16 of 1024 fixture points into a cleared tensor (the clear
 * is part of the step, as in gp_fit). */
lrv_status_t lrv_tm_hough_vote_setup(void **ctx);
lrv_status_t lrv_tm_hough_vote_step(void *ctx);
void lrv_tm_hough_vote_teardown(void *ctx);

/* k_plane_dist_s16 of the fixture cloud to its three fitted planes (what
 * the supervisor runs on every point). */
lrv_status_t lrv_tm_plane_dist_setup(void **ctx);
lrv_status_t lrv_tm_plane_dist_step(void *ctx);
void lrv_tm_plane_dist_teardown(void *ctx);

#endif
