/* lrv_timing_fixture.h - deterministic inputs shared by the timing harness
 * and the benchmarks: hashed tables, a textured stereo pair, a small log.
 *
 * Everything here is a pure function of its arguments (integer arithmetic
 * only, no clock, no global state), so a fixture is bit-identical on every
 * run and target, and a timing or instruction count can be compared across
 * commits.
 */
#ifndef LRV_TIMING_FIXTURE_H
#define LRV_TIMING_FIXTURE_H

#include <stdint.h>
#include <stdio.h>

#include "k_convfeat_s16.h"
#include "k_logreg_s16.h"
#include "log/lrv_log.h"
#include "lrv_status.h"

#define LRV_FIXTURE_W 512u            /* long-range image, SPEC section 2 */
#define LRV_FIXTURE_H 384u
#define LRV_FIXTURE_RGB_BYTES (LRV_FIXTURE_W * LRV_FIXTURE_H * 3u)

/* A 32-bit integer hash with full avalanche (lowbias32); hash(i ^ seed)
 * fills a table with well-spread fixed values. */
uint32_t lrv_fixture_hash32(uint32_t x);

/* A rectified 512x384 RGB stereo pair of a textured ground plane: four
 * octaves of value noise (cells of 64 down to 4 px) tinted by a coarser
 * layer, the right view shifted by a disparity that grows linearly below a
 * horizon at row 134 from 1 to 48 px, and +-2 LSB of independent sensor
 * noise per channel and view.  left and right hold LRV_FIXTURE_RGB_BYTES.
 * The sensor noise is what decides compressibility, as on a real camera:
 * zstd -3 stores this pair in about 93% of its raw size, 28% without it. */
void lrv_fixture_stereo_pair(uint8_t *left, uint8_t *right, uint32_t seed);

/* A plausible pose (robot 3 m along a 20 degree heading, small tilts), truth
 * and measured slightly apart. */
void lrv_fixture_pose(lrv_pose_t *p);

/* Writes a log into a new anonymous temporary file (tmpfile(): it disappears
 * when closed): lrv_log_default_rig header, `frames` LRV_REC_STEREO records
 * of the given pair (left eye, high resolution, frame counters 0..), then
 * one pose record.  On LRV_OK *out is the open stream (the caller fcloses
 * it) and *stored_bytes, if not NULL, the stored size of the first stereo
 * record including its framing.  On error nothing is left open. */
lrv_status_t lrv_fixture_log_tmp(FILE **out, const uint8_t *left, const uint8_t *right,
                                 uint32_t frames, uint64_t *stored_bytes);

/* The left eye's 512x384 pair at the start of the forest world 3's default
 * course, rendered by the simulator (OSMesa), and its calibration: the
 * realistic frame of the supervisor and slow-loop entries.  left and right
 * hold 512*384*3 bytes each. */
lrv_status_t lrv_fixture_sim_frame(uint8_t *left, uint8_t *right, lrv_cam_calib_t *calib);

/* The conv extractor's weights and their W0 for the slow-loop entries and
 * benchmarks: the trained weights/conv_sup.h (lrv_conv_sup) and
 * weights/w0_conv.h (lrv_w0_conv) when the build has them (returns 1),
 * else fixed hashed weights (w1 in +-63, w2 in +-32, both fractions 7, b1
 * 0, b2 within +-2^19; |features| spread well inside +-1) and W0 = 0
 * (returns 0).  lrv_timing_convweights.c. */
int lrv_fixture_conv_weights(k_convfeat_weights_t *w, k_logreg_weights_t *w0);

/* The float twin of quantised conv weights: every tap and bias divided by
 * its power of two (exact for taps, and for biases of at most 24
 * significant bits; float rounding beyond). */
void lrv_fixture_conv_weights_ref(const k_convfeat_weights_t *q, k_convfeat_weights_ref_t *f);

#endif
