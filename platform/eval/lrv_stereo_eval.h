/* lrv_stereo_eval.h - disparity maps against ground truth (host only).
 *
 * Metrics over the evaluated pixels (ground truth known and mask set):
 *   density = share of evaluated pixels that received a disparity;
 *   bad-k   = share of those that received one whose error exceeds k px.
 * Bad-k is taken over the pixels with a disparity, so density and accuracy
 * are reported separately; a matcher cannot look accurate by saying nothing
 * without its density showing it. */
#ifndef LRV_STEREO_EVAL_H
#define LRV_STEREO_EVAL_H

#include <stdint.h>

typedef struct {
    uint64_t evaluated;    /* pixels with ground truth inside the mask */
    uint64_t valid;        /* of those, pixels with a disparity */
    uint64_t bad1, bad2;   /* of those, error > 1 px and > 2 px */
} lrv_stereo_score_t;

/* Accumulates one disparity map: disp16 is disparity x16 with 0 = invalid;
 * gt_disp in pixels with gt_disp <= 0 = unknown; mask may be NULL (all). */
void lrv_stereo_score_add(lrv_stereo_score_t *s, const uint16_t *disp16, const float *gt_disp,
                          const uint8_t *mask, int width, int height);

static inline double lrv_stereo_density(const lrv_stereo_score_t *s)
{
    return s->evaluated ? (double)s->valid / (double)s->evaluated : 0.0;
}
static inline double lrv_stereo_bad1(const lrv_stereo_score_t *s)
{
    return s->valid ? (double)s->bad1 / (double)s->valid : 0.0;
}
static inline double lrv_stereo_bad2(const lrv_stereo_score_t *s)
{
    return s->valid ? (double)s->bad2 / (double)s->valid : 0.0;
}

#endif
