/* k_logreg_sgd_s16_ref.c - the float twin of k_logreg_sgd_s16
 * (k_logreg_s16.h): w += lr (t - p) x - decay (w - w0) in double on the
 * active classes, weights clamped to +-128.0. */
#include "k_logreg_s16.h"

#include "k_logreg_s16_internal.h"

static double clamp_ref(double v)
{
    const double lim = (double)K_LOGREG_W_MAX / (double)(1 << K_LOGREG_W_FRAC);
    return v > lim ? lim : v < -lim ? -lim : v;
}

lrv_status_t k_logreg_sgd_s16_ref(const k_logreg_sgd_params_ref_t *p, const k_logreg_weights_ref_t *w0,
                                  const double *x, const double t[K_LOGREG_CLASSES], uint8_t active_mask,
                                  double p_out[K_LOGREG_CLASSES], k_logreg_weights_ref_t *w)
{
    double pr[K_LOGREG_CLASSES];
    int c, j;
    if (!p || !w0 || !x || !t || !w)
        return LRV_ERR_ARG;
    if ((active_mask & ~LRV_CLASS_ALL_MASK) || !(p->lr >= 0.0) || !(p->decay >= 0.0))
        return LRV_ERR_RANGE;
    k_logreg_probs_ref(w, x, pr);
    for (c = 0; c < K_LOGREG_CLASSES; c++) {
        double e;
        if (!((active_mask >> c) & 1u))
            continue;
        e = p->lr * (t[c] - pr[c]);
        for (j = 0; j < K_LOGREG_FEATURES; j++)
            w->w[c][j] = clamp_ref(w->w[c][j] + e * x[j] - p->decay * (w->w[c][j] - w0->w[c][j]));
        w->b[c] = clamp_ref(w->b[c] + e - p->decay * (w->b[c] - w0->b[c]));
    }
    if (p_out)
        for (c = 0; c < K_LOGREG_CLASSES; c++)
            p_out[c] = pr[c];
    return LRV_OK;
}
