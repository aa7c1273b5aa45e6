/* k_logreg_forward_s16_ref.c - the float twin of k_logreg_forward_s16
 * (k_logreg_s16.h): the five regressions in double with the exact sigmoid. */
#include "k_logreg_s16.h"

#include "k_logreg_s16_internal.h"

lrv_status_t k_logreg_forward_s16_ref(const k_logreg_weights_ref_t *w, int32_t n, const double *x, double *p)
{
    int32_t k;
    if (!w || !x || !p)
        return LRV_ERR_ARG;
    if (n < 0 || n > K_LOGREG_MAX_BATCH)
        return LRV_ERR_SIZE;
    for (k = 0; k < n; k++)
        k_logreg_probs_ref(w, x + (size_t)k * K_LOGREG_FEATURES, p + (size_t)k * K_LOGREG_CLASSES);
    return LRV_OK;
}
