/* lrv_bench_convfeat.h - lrv-bench rows: the slow loop's feature extractors
 * against their float twins, side by side, on the same pyramid row.
 *
 * Input: the rendered simulator frame (lrv_fixture_sim_frame), the stereo
 * supervisor's plane 0 of it, and the pyramid (pyr_step) on that plane; the
 * row with the most windows (row 0..6, as the slow loop feeds it).
 *  - conv: k_convfeat_s16 (fixed point, the fastest SIMD path here) against
 *    k_convfeat_s16_ref (double, window by window) on the row's Q5.10 planes
 *    and their exact float values, with lrv_fixture_conv_weights and their
 *    float twin (lrv_fixture_conv_weights_ref: exact but for biases of more
 *    than 24 significant bits).  The check: every feature within the
 *    per-output bound of tests/test_convfeat.c for exact input (2^-15 (1 +
 *    sum|w2|) over the output's kernels, plus the float result's half ulp),
 *    widened by what the float biases lost; the note gives the worst error
 *    in LSB of Q1.14 and the path.
 *  - rbf: k_rbf_u8 on every window of the row as sl_features calls it (the
 *    central 10x10 of u8 planes made from the Q5.10 row by slowloop.h's
 *    mapping) against k_rbf_u8_ref (double, lrv_exp_det) on the same
 *    windows, with the trained centres of weights/rbf_centres.h.  The check:
 *    every feature within 0.63 LSB of Q1.14 (k_rbf_u8.h's bound).
 * The time ratio column is fixed point / float. */
#ifndef LRV_BENCH_CONVFEAT_H
#define LRV_BENCH_CONVFEAT_H

#include <stddef.h>

#include "lrv_status.h"

lrv_status_t lrv_bench_convfeat_setup(void **ctx);
void lrv_bench_convfeat_teardown(void *ctx);
lrv_status_t lrv_bench_convfeat_lrv(void *ctx);
lrv_status_t lrv_bench_convfeat_ref(void *ctx);
lrv_status_t lrv_bench_convfeat_check(void *ctx, char *note, size_t note_len);
lrv_status_t lrv_bench_rbf_lrv(void *ctx);
lrv_status_t lrv_bench_rbf_ref(void *ctx);
lrv_status_t lrv_bench_rbf_check(void *ctx, char *note, size_t note_len);

#endif
