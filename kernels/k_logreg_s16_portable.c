/* k_logreg_s16_portable.c - the portable C path of k_logreg_forward_s16 and
 * k_logreg_sgd_s16 (k_logreg_s16_internal.h): the forward sums in int64 per
 * term, and one class's weight update. */
#include "k_logreg_s16_internal.h"

void k_logreg_acc_portable(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES])
{
    int c, j;
    for (c = 0; c < K_LOGREG_CLASSES; c++) {
        const int32_t *wc = w->w[c];
        int64_t a = (int64_t)w->b[c] * K_LOGREG_ONE_Q1_14;
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            a += (int64_t)wc[j] * (int64_t)x[j];
        acc[c] = a;
    }
}

void k_logreg_update_portable(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                              int32_t decay)
{
    const int64_t g = (int64_t)lr * (int64_t)e;
    int j;
    for (j = 0; j < K_LOGREG_FEATURES; j++)
        w[j] = k_logreg_step_one(w[j], w0[j], g, x[j], decay);
}
