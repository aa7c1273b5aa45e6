/* k_logreg_sgd_s16.c - one SGD step of the five logistic regressions with
 * decay toward W0 (k_logreg_s16.h): the argument checks and the dispatch on
 * ctx->path of the forward sums and the weight update
 * (k_logreg_s16_internal.h). */
#include "k_logreg_s16.h"

#include "k_logreg_s16_internal.h"

/* ARG, then RANGE checks of everything but the path. */
static lrv_status_t sgd_check(const k_ctx_t *ctx, const k_logreg_sgd_params_t *p, const k_logreg_weights_t *w0,
                              const int16_t *x, const uint32_t *t, uint8_t active_mask,
                              const k_logreg_weights_t *w)
{
    lrv_status_t st;
    int c;
    if (!ctx || !p || !w0 || !x || !t || !w)
        return LRV_ERR_ARG;
    st = k_ctx_check(ctx, 0, 1);
    if (st != LRV_OK)
        return st;
    if ((active_mask & ~LRV_CLASS_ALL_MASK) || p->lr_q0_31 < 0 || p->decay_q0_31 < 0)
        return LRV_ERR_RANGE;
    for (c = 0; c < K_LOGREG_CLASSES; c++)
        if (t[c] > K_LOGREG_ONE_UQ1_16)
            return LRV_ERR_RANGE;
    return LRV_OK;
}

/* The weight update of one class on the best path not above path; the
 * SIMD paths hand a class whose w - w0 overflows int32 to the portable C. */
static void update_class(lrv_path_t path, int32_t *w, const int32_t *w0, const int16_t *x, int32_t e,
                         const k_logreg_sgd_params_t *p)
{
    int done = 0;
    switch (path) {
#if LRV_BUILD_X86
    case LRV_PATH_AVX2: done = k_logreg_update_avx2(w, w0, x, e, p->lr_q0_31, p->decay_q0_31); break;
#endif
#if LRV_BUILD_NEON
    case LRV_PATH_NEON: done = k_logreg_update_neon(w, w0, x, e, p->lr_q0_31, p->decay_q0_31); break;
#endif
    default: break;
    }
    if (!done)
        k_logreg_update_portable(w, w0, x, e, p->lr_q0_31, p->decay_q0_31);
}

lrv_status_t k_logreg_sgd_s16(const k_ctx_t *ctx, const k_logreg_sgd_params_t *p, const k_logreg_weights_t *w0,
                              const int16_t *x_q1_14, const uint32_t t_uq1_16[K_LOGREG_CLASSES],
                              uint8_t active_mask, uint16_t p_uq0_16_out[K_LOGREG_CLASSES],
                              k_logreg_weights_t *w)
{
    uint16_t pr[K_LOGREG_CLASSES];
    int c;
    const lrv_status_t st = sgd_check(ctx, p, w0, x_q1_14, t_uq1_16, active_mask, w);
    if (st != LRV_OK)
        return st;
    k_logreg_probs(ctx->path, w, x_q1_14, pr);
    for (c = 0; c < K_LOGREG_CLASSES; c++) {
        int32_t e;
        if (!((active_mask >> c) & 1u))
            continue;
        e = (int32_t)t_uq1_16[c] - (int32_t)pr[c];   /* -65535 .. 65536 */
        update_class(ctx->path, w->w[c], w0->w[c], x_q1_14, e, p);
        w->b[c] = k_logreg_step_one(w->b[c], w0->b[c], (int64_t)p->lr_q0_31 * (int64_t)e, K_LOGREG_ONE_Q1_14,
                                    p->decay_q0_31);
    }
    if (p_uq0_16_out)
        for (c = 0; c < K_LOGREG_CLASSES; c++)
            p_uq0_16_out[c] = pr[c];
    return LRV_OK;
}
