/* lrv_timing_learn.h - timing entries of the long-range learner's kernels
 * (lrv_timing_learn.c): the RBF feature extractor (k_rbf_u8.h) and the five
 * online logistic regressions (k_logreg_s16.h).  The registry
 * (lrv_timing_registry.c) names these functions. */
#ifndef LRV_TIMING_LEARN_H
#define LRV_TIMING_LEARN_H

#include "lrv_status.h"

#define LRV_TM_RBF_WIDTH     512          /* strip width, the 512x384 long-range image */
#define LRV_TM_RBF_STEP      4            /* column step of the strip entry */
#define LRV_TM_RBF_WINDOWS   100          /* windows per k_rbf_u8 step */
#define LRV_TM_SGD_SAMPLES   5000         /* five full ring buffers of 1000 */
#define LRV_TM_FWD_WINDOWS   4096         /* windows classified per forward step */

/* RBF: 100 hashed centres (copies of image windows plus noise, widths set
 * so features spread over (0, 1)) over a hashed 512 x 40 YUV image.
 * window step: k_rbf_u8 on LRV_TM_RBF_WINDOWS scattered windows;
 * row step: k_rbf_row_u8 over one 10-row strip at step 4 (126 windows). */
lrv_status_t lrv_tm_rbf_setup(void **ctx);
lrv_status_t lrv_tm_rbf_window_step(void *ctx);
lrv_status_t lrv_tm_rbf_row_step(void *ctx);
void lrv_tm_rbf_teardown(void *ctx);

/* Logistic regressions over hashed Q1.14 features and labels.
 * sgd step: one epoch, k_logreg_sgd_s16 over LRV_TM_SGD_SAMPLES samples;
 * forward step: k_logreg_forward_s16 over LRV_TM_FWD_WINDOWS vectors. */
lrv_status_t lrv_tm_logreg_setup(void **ctx);
lrv_status_t lrv_tm_logreg_sgd_step(void *ctx);
lrv_status_t lrv_tm_logreg_forward_step(void *ctx);
void lrv_tm_logreg_teardown(void *ctx);

#endif
