/* k_logreg_forward_s16.c - the forward pass of the five logistic
 * regressions over n feature vectors (k_logreg_s16.h): the argument checks
 * and the dispatch on ctx->path of the sums (k_logreg_s16_internal.h). */
#include "k_logreg_s16.h"

#include "k_logreg_s16_internal.h"

lrv_status_t k_logreg_forward_s16(const k_ctx_t *ctx, const k_logreg_weights_t *w, int32_t n,
                                  const int16_t *x_q1_14, uint16_t *p_uq0_16)
{
    lrv_status_t st;
    int32_t k;
    if (!ctx || !w || !x_q1_14 || !p_uq0_16)
        return LRV_ERR_ARG;
    if (n < 0 || n > K_LOGREG_MAX_BATCH)
        return LRV_ERR_SIZE;
    st = k_ctx_check(ctx, 0, 1);
    if (st != LRV_OK)
        return st;
    for (k = 0; k < n; k++)
        k_logreg_probs(ctx->path, w, x_q1_14 + (size_t)k * K_LOGREG_FEATURES,
                       p_uq0_16 + (size_t)k * K_LOGREG_CLASSES);
    return LRV_OK;
}
