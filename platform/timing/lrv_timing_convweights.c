/* lrv_timing_convweights.c - the conv weights of the slow-loop timing
 * entries and benchmarks; see lrv_timing_fixture.h. */
#include "timing/lrv_timing_fixture.h"

#include <math.h>
#include <string.h>

#if defined(__has_include)
#if __has_include("conv_sup.h") && __has_include("w0_conv.h")
#include "conv_sup.h"
#include "w0_conv.h"
#define LRV_FIXTURE_TRAINED_CONV 1
#endif
#endif

#ifndef LRV_FIXTURE_TRAINED_CONV
/* Hashed value in [-a, a]. */
static int32_t hsym(uint32_t i, int32_t a)
{
    return (int32_t)(lrv_fixture_hash32(i) % (uint32_t)(2 * a + 1)) - a;
}
#endif

int lrv_fixture_conv_weights(k_convfeat_weights_t *w, k_logreg_weights_t *w0)
{
#ifdef LRV_FIXTURE_TRAINED_CONV
    *w = lrv_conv_sup;
    *w0 = lrv_w0_conv;
    return 1;
#else
    uint32_t k = 0x51000u;
    int m, i, j, t;
    memset(w, 0, sizeof *w);
    memset(w0, 0, sizeof *w0);
    w->w1_frac = 7;
    w->w2_frac = 7;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        for (i = 0; i < K_CONVFEAT_K1_H; i++)
            for (j = 0; j < K_CONVFEAT_K1_W; j++) w->w1[m][i][j] = (int8_t)hsym(k++, 63);
        w->b1[m] = 0;
    }
    for (t = 0; t < K_CONVFEAT_KERNELS2; t++)
        for (i = 0; i < K_CONVFEAT_K2_H; i++)
            for (j = 0; j < K_CONVFEAT_K2_W; j++) w->w2[t][i][j] = (int8_t)hsym(k++, 32);
    for (m = 0; m < K_CONVFEAT_FEATURES; m++) w->b2[m] = hsym(k++, 1 << 19);
    return 0;
#endif
}

void lrv_fixture_conv_weights_ref(const k_convfeat_weights_t *q, k_convfeat_weights_ref_t *f)
{
    int m, i, j, t;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        for (i = 0; i < K_CONVFEAT_K1_H; i++)
            for (j = 0; j < K_CONVFEAT_K1_W; j++) f->w1[m][i][j] = (float)ldexp(q->w1[m][i][j], -q->w1_frac);
        f->b1[m] = (float)ldexp(q->b1[m], -(K_CONVFEAT_IN_FRAC + q->w1_frac));
    }
    for (t = 0; t < K_CONVFEAT_KERNELS2; t++)
        for (i = 0; i < K_CONVFEAT_K2_H; i++)
            for (j = 0; j < K_CONVFEAT_K2_W; j++) f->w2[t][i][j] = (float)ldexp(q->w2[t][i][j], -q->w2_frac);
    for (m = 0; m < K_CONVFEAT_FEATURES; m++)
        f->b2[m] = (float)ldexp(q->b2[m], -(K_CONVFEAT_OUT_FRAC + q->w2_frac));
}
