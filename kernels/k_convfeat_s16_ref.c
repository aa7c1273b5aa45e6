/* k_convfeat_s16_ref.c - the float twin of k_convfeat_s16 (k_convfeat_s16.h):
 * the network window by window in double, one window's pooled maps in the
 * caller's scratch. */
#include "k_convfeat_s16.h"

#define REF_PW K_CONVFEAT_POOLED_W(K_CONVFEAT_WIN_W)   /* pooled columns of one window: 5 */

typedef double ref_pooled_t[K_CONVFEAT_L1_H][REF_PW];

static double hardtanh(double a)
{
    return a > 1.0 ? 1.0 : a < -1.0 ? -1.0 : a;
}

/* Layer 1, hardtanh and max pooling of map m over the window at input
 * column x0 of a row of width row_w. */
static void ref_layer1(const k_convfeat_weights_ref_t *w, int m, const float *yuv, int row_w, int x0,
                       ref_pooled_t pooled)
{
    const float *plane = yuv + (size_t)K_CONVFEAT_MAP_CHANNEL(m) * K_CONVFEAT_IN_H * (size_t)row_w;
    int r, p, q, i, j;
    for (r = 0; r < K_CONVFEAT_L1_H; r++)
        for (p = 0; p < REF_PW; p++) {
            double mx = -2.0;
            for (q = 0; q < K_CONVFEAT_POOL; q++) {
                int x = x0 + K_CONVFEAT_POOL * p + q;
                double a = w->b1[m];
                for (i = 0; i < K_CONVFEAT_K1_H; i++)
                    for (j = 0; j < K_CONVFEAT_K1_W; j++)
                        a += (double)w->w1[m][i][j] * plane[(size_t)(r + i) * (size_t)row_w + (size_t)(x + j)];
                a = hardtanh(a);
                mx = a > mx ? a : mx;
            }
            pooled[r][p] = mx;
        }
}

/* Layer 2 and hardtanh of one window's pooled maps into feat[100]. */
static void ref_layer2(const k_convfeat_weights_ref_t *w, ref_pooled_t *pooled, float *feat)
{
    int o, t, i, j;
    for (o = 0, t = 0; o < K_CONVFEAT_FEATURES; o++) {
        double a = w->b2[o];
        for (; t < K_CONVFEAT_KERNELS2 && k_convfeat_table[t][1] == o; t++)
            for (i = 0; i < K_CONVFEAT_K2_H; i++)
                for (j = 0; j < K_CONVFEAT_K2_W; j++)
                    a += (double)w->w2[t][i][j] * pooled[k_convfeat_table[t][0]][i][j];
        feat[o] = (float)hardtanh(a);
    }
}

size_t k_convfeat_s16_ref_get_buffer_size(k_dims_t dims)
{
    return k_convfeat_s16_get_buffer_size(dims) ? K_CONVFEAT_S16_REF_BUFFER_SIZE : 0u;
}

lrv_status_t k_convfeat_s16_ref(const k_ctx_t *ctx, const k_convfeat_weights_ref_t *w, k_dims_t dims,
                                const float *yuv, float *feat, int32_t *n_out)
{
    ref_pooled_t *pooled;
    lrv_status_t st;
    int n, k, m;
    if (!ctx || !w || !yuv || !feat || !n_out)
        return LRV_ERR_ARG;
    if (k_convfeat_s16_get_buffer_size(dims) == 0)
        return LRV_ERR_SIZE;
    st = k_ctx_check(ctx, K_CONVFEAT_S16_REF_BUFFER_SIZE, _Alignof(double));
    if (st != LRV_OK)
        return st;
    pooled = (ref_pooled_t *)ctx->buf;
    n = K_CONVFEAT_N_OUT(dims.w);
    for (k = 0; k < n; k++) {
        for (m = 0; m < K_CONVFEAT_MAPS1; m++)
            ref_layer1(w, m, yuv, dims.w, K_CONVFEAT_STEP * k, pooled[m]);
        ref_layer2(w, pooled, feat + (size_t)k * K_CONVFEAT_FEATURES);
    }
    *n_out = n;
    return LRV_OK;
}
