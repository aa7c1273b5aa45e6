/* k_gauss_taps_u16.c - quantized Gaussian taps; see k_gauss_taps_u16.h. */
#include "k_gauss_taps_u16.h"

#include <math.h>

#include "lrv_fixed.h"
#include "lrv_math.h"

#define HALF_MAX ((K_GAUSS_MAX_TAPS + 1) / 2)

static double default_sigma(int32_t n)
{
    return 0.3 * ((double)(n - 1) * 0.5 - 1.0) + 0.8;
}

/* Relative weights of the half, outermost first: w[k] = exp(-(x_k^2 - x_c^2)
 * / (2 sigma^2)) with x_c the offset of the central tap(s), so the central
 * weight is exactly 1 and no weight underflows all at once.  Gives the
 * half's length n / 2. */
static int32_t half_weights(int32_t n, double sigma, double *w)
{
    int32_t m = n / 2, k;
    double c = (double)(n - 1) * 0.5;
    double xc = (n & 1) ? 0.0 : 0.5;
    double s2 = 2.0 * sigma * sigma;
    for (k = 0; k < m; k++) {
        double xk = c - (double)k;    /* distance of tap k from the centre */
        double e = -(xk * xk - xc * xc) / s2;
        w[k] = lrv_exp_det(e);
    }
    return m;
}

/* The half's weights and W, the total of all n ideal weights. */
static int32_t half_and_total(int32_t n, float sigma, double *w, double *total)
{
    double sg = sigma > 0.0f ? (double)sigma : default_sigma(n), s = 0.0;
    int32_t m = half_weights(n, sg, w), k;
    for (k = 0; k < m; k++)
        s += w[k];
    *total = (n & 1) ? 1.0 + 2.0 * s : 2.0 * s;
    return m;
}

static lrv_status_t check_taps_args(int32_t n, float sigma, const void *out)
{
    if (!out)
        return LRV_ERR_ARG;
    if (n < 1 || n > K_GAUSS_MAX_TAPS)
        return LRV_ERR_SIZE;
    if (!isfinite(sigma))
        return LRV_ERR_RANGE;
    return LRV_OK;
}

/* Moves h[i] down while it is smaller than its outer neighbour (keeps
 * h[0..m-1] non-decreasing after h[i] was lowered or inserted). */
static void sift_down(uint16_t *h, int32_t i)
{
    while (i > 0 && h[i] < h[i - 1]) {
        uint16_t t = h[i];
        h[i] = h[i - 1];
        h[i - 1] = t;
        i--;
    }
}

/* Error diffusion over the half (cumulative roundings), then sorted toward
 * the centre (insertion sort, m <= 127).  Gives the half's sum. */
static int32_t quantize_half(const double *w, int32_t m, int odd, double total, uint16_t *h)
{
    double s = 0.0;
    int32_t prev = 0, sum = 0, k;
    for (k = 0; k < m; k++) {
        int32_t q;
        s += w[k];
        q = lrv_round_f64_s32(32768.0 * s / total);   /* 0..32768 */
        if (k == m - 1 && !odd)
            q = 16384;                /* exact already (s / 2s = 0.5); made explicit */
        h[k] = (uint16_t)(q - prev);
        prev = q;
    }
    for (k = 1; k < m; k++)
        sift_down(h, k);
    for (k = 0; k < m; k++)
        sum += h[k];
    return sum;
}

lrv_status_t k_gauss_taps_u16(int32_t n_taps, float sigma, uint16_t *taps_uq1_15)
{
    double w[HALF_MAX], total;
    uint16_t h[HALF_MAX];
    int32_t m, k, guard, sum_half, centre;
    lrv_status_t st = check_taps_args(n_taps, sigma, taps_uq1_15);
    if (st != LRV_OK)
        return st;
    m = half_and_total(n_taps, sigma, w, &total);
    sum_half = quantize_half(w, m, n_taps & 1, total, h);
    if (n_taps & 1) {
        centre = 32768 - 2 * sum_half;
        /* a centre below its neighbours takes 1 LSB from each of the largest
         * pair; centre grows by 2 per round, so this ends within 16384 rounds
         * (in practice at most one) */
        for (guard = 0; m > 0 && centre < (int32_t)h[m - 1] && guard < 16384; guard++) {
            h[m - 1]--;
            centre += 2;
            sift_down(h, m - 1);
        }
        taps_uq1_15[m] = (uint16_t)centre;
    }
    for (k = 0; k < m; k++) {
        taps_uq1_15[k] = h[k];
        taps_uq1_15[n_taps - 1 - k] = h[k];
    }
    return LRV_OK;
}

lrv_status_t k_gauss_taps_u16_ref(int32_t n_taps, float sigma, double *wout)
{
    double w[HALF_MAX], total;
    int32_t m, k;
    lrv_status_t st = check_taps_args(n_taps, sigma, wout);
    if (st != LRV_OK)
        return st;
    m = half_and_total(n_taps, sigma, w, &total);
    for (k = 0; k < m; k++) {
        wout[k] = w[k] / total;
        wout[n_taps - 1 - k] = w[k] / total;
    }
    if (n_taps & 1)
        wout[m] = 1.0 / total;
    return LRV_OK;
}
