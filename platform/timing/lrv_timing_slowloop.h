/* lrv_timing_slowloop.h - timing entries of the whole long-range slow loop
 * (src/slowloop.h) in its steady state at full ring buffers, and of each of
 * its stages on the same state, on one simulated 512x384 left-eye frame
 * (lrv_fixture_sim_frame: forest, world seed 3, start of the default
 * course), rendered once in setup (OSMesa), outside the timed steps.
 *
 * Weights: lrv_fixture_conv_weights (the trained weights/conv_sup.h and
 * weights/w0_conv.h when the build has them, else fixed hashed conv weights
 * and W0 = 0); the RBF state uses weights/rbf_centres.h and
 * weights/w0_rbf.h.  No stage's cost depends on weight values except
 * through clamps.
 *
 * Steady state, the worst case of SPEC 4: every one of the five ring
 * buffers full, 1000 live samples each, so each frame's SGD epoch runs over
 * 5000 samples.  Setup runs 1 frame of sl_step, then tops every buffer up
 * to 1000 with copies of its own live samples (a class the frame never
 * labels gets window features of the frame with that label); cfg.
 * expire_frames is SL_MAX_EXPIRE (1000) so nothing expires during the
 * warm-up and timed steps (fewer than 1000), and each frame's new samples
 * push out as many old ones.  Every sl_step step checks that it ran a
 * supervised frame, trained, and trained over 5000 samples (LRV_ERR_STATE
 * otherwise), so a figure is never of a lighter frame.
 *
 * Entries (the registry, lrv_timing_registry.c, names these functions):
 *  - slowloop (conv) and slowloop (rbf): one whole sl_step;
 *  - stages on the conv state, which add up to the whole:
 *      stereo        k_gray_u8 of both views + k_sad_stereo_u8 (speckle
 *                    filter included), as sup_step runs them
 *      sup           sup_step, the whole supervisor; the supervisor's rest
 *                    (points, planes, split, moments, faces, footlines) is
 *                    sup - stereo
 *      pyramid       pyr_step on the frame's plane 0
 *      features      sl_features: conv (conv state) and rbf (rbf state)
 *      labels        sup_label_windows of every pyramid window (add_samples'
 *                    supervisor call; its ring pushes are copies)
 *      train         sl_train at full buffers: one epoch of 5000 samples
 *      classify      sl_classify, every window
 *    sl_step = sup + pyramid + features + labels + train + classify + a
 *    remainder (expiry, ring pushes, bookkeeping) of well under 1%. */
#ifndef LRV_TIMING_SLOWLOOP_H
#define LRV_TIMING_SLOWLOOP_H

#include "lrv_status.h"
#include "lrv_telemetry.h"

#define LRV_TM_SL_SAMPLES 5000        /* samples of each frame's epoch at full buffers */

lrv_status_t lrv_tm_slowloop_setup(void **ctx);       /* conv features */
lrv_status_t lrv_tm_slowloop_rbf_setup(void **ctx);   /* RBF features */
lrv_status_t lrv_tm_slowloop_step(void *ctx);
lrv_status_t lrv_tm_slowloop_stereo_step(void *ctx);
lrv_status_t lrv_tm_slowloop_sup_step(void *ctx);
lrv_status_t lrv_tm_slowloop_pyr_step(void *ctx);
lrv_status_t lrv_tm_slowloop_features_step(void *ctx);
lrv_status_t lrv_tm_slowloop_labels_step(void *ctx);
lrv_status_t lrv_tm_slowloop_train_step(void *ctx);
lrv_status_t lrv_tm_slowloop_classify_step(void *ctx);
void lrv_tm_slowloop_teardown(void *ctx);
/* The slow loop's own telemetry (sl_telemetry's sl record). */
lrv_status_t lrv_tm_slowloop_telemetry(void *ctx, lrv_telemetry_t *out);

#endif
