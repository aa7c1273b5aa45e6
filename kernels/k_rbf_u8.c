/* k_rbf_u8.c - RBF features of one 10x10 YUV window (k_rbf_u8.h): the model
 * builder, the argument checks and the dispatch on ctx->path of the
 * distance step (k_rbf_u8_internal.h).  The row kernel is k_rbf_row_u8.c,
 * the float twin k_rbf_u8_ref.c. */
#include "k_rbf_u8.h"

#include "k_rbf_u8_internal.h"
#include "lrv_math.h"

lrv_status_t k_rbf_model_init(const uint8_t centres[K_RBF_CENTRES][K_RBF_DIM],
                              const uint32_t beta_uq0_32[K_RBF_CENTRES], k_rbf_model_t *model)
{
    int j;
    if (!centres || !beta_uq0_32 || !model)
        return LRV_ERR_ARG;
    for (j = 0; j < K_RBF_CENTRES; j++) {
        memcpy(model->centre[j], centres[j], K_RBF_DIM);
        memset(model->centre[j] + K_RBF_DIM, 0, K_RBF_DIM_PAD - K_RBF_DIM);
        model->beta_uq0_32[j] = beta_uq0_32[j];
    }
    for (j = 0; j <= K_RBF_EXP_N; j++) {
        double e = lrv_exp_det(-(double)j / (double)(1 << K_RBF_EXP_STEP_LOG2));
        /* e in (0, 1]: e * 2^30 is exact and positive, so truncating
         * e * 2^30 + 0.5 rounds half up (the tests use the same formula). */
        model->exp_uq2_30[j] = (uint32_t)(e * 1073741824.0 + 0.5);
    }
    model->magic = K_RBF_MODEL_MAGIC;
    return LRV_OK;
}

lrv_status_t k_rbf_u8(const k_ctx_t *ctx, const k_rbf_model_t *m, k_dims_t dims, const k_rbf_planes_t *img,
                      k_rbf_window_t win, int16_t feat_q1_14[K_RBF_CENTRES])
{
    uint8_t x[K_RBF_DIM_PAD];
    lrv_status_t st = k_rbf_check_image(ctx, m, dims, img, feat_q1_14);
    if (st != LRV_OK)
        return st;
    st = k_ctx_check(ctx, 0, 1);
    if (st != LRV_OK)
        return st;
    if (win.x0 < 0 || win.y0 < 0 || win.x0 > dims.w - K_RBF_WIN || win.y0 > dims.h - K_RBF_WIN)
        return LRV_ERR_RANGE;
    if (m->magic != K_RBF_MODEL_MAGIC)
        return LRV_ERR_STATE;
    k_rbf_gather(img, win.x0, win.y0, x);
    k_rbf_features(ctx->path, m, x, feat_q1_14);
    return LRV_OK;
}
