/* k_rbf_row_u8.c - RBF features of every window of a 10-row strip
 * (k_rbf_u8.h): the argument checks and the dispatch on ctx->path of the
 * distance step (k_rbf_u8_internal.h), window by window exactly as
 * k_rbf_u8. */
#include "k_rbf_u8.h"

#include "k_rbf_u8_internal.h"

lrv_status_t k_rbf_row_u8(const k_ctx_t *ctx, const k_rbf_model_t *m, const k_rbf_row_params_t *params,
                          k_dims_t dims, const k_rbf_planes_t *img, int32_t max_windows, int16_t *feat_q1_14,
                          int32_t *n_windows)
{
    uint8_t x[K_RBF_DIM_PAD];
    int32_t n, k;
    lrv_status_t st;
    if (!params || !n_windows)
        return LRV_ERR_ARG;
    st = k_rbf_check_image(ctx, m, dims, img, feat_q1_14);
    if (st != LRV_OK)
        return st;
    n = K_RBF_ROW_WINDOWS(dims.w, params->x_step);
    if (max_windows < n)
        return LRV_ERR_SIZE;
    st = k_ctx_check(ctx, 0, 1);
    if (st != LRV_OK)
        return st;
    if (params->x_step < 1 || params->y0 < 0 || params->y0 > dims.h - K_RBF_WIN)
        return LRV_ERR_RANGE;
    if (m->magic != K_RBF_MODEL_MAGIC)
        return LRV_ERR_STATE;
    for (k = 0; k < n; k++) {
        k_rbf_gather(img, k * params->x_step, params->y0, x);
        k_rbf_features(ctx->path, m, x, feat_q1_14 + (size_t)k * K_RBF_CENTRES);
    }
    *n_windows = n;
    return LRV_OK;
}
