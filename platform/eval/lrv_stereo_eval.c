/* lrv_stereo_eval.c - see lrv_stereo_eval.h. */
#include "eval/lrv_stereo_eval.h"

#include <math.h>
#include <stddef.h>

void lrv_stereo_score_add(lrv_stereo_score_t *s, const uint16_t *disp16, const float *gt_disp,
                          const uint8_t *mask, int width, int height)
{
    size_t i, n = (size_t)width * (size_t)height;
    for (i = 0; i < n; i++) {
        double err;
        if (!(gt_disp[i] > 0.0f) || (mask && !mask[i]))
            continue;
        s->evaluated++;
        if (disp16[i] == 0)
            continue;
        s->valid++;
        err = fabs((double)disp16[i] / 16.0 - (double)gt_disp[i]);
        if (err > 1.0) s->bad1++;
        if (err > 2.0) s->bad2++;
    }
}
