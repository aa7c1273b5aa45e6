/* k_rbf_u8_ref.c - the float twin of k_rbf_u8 (k_rbf_u8.h): distances and
 * exp in double straight from the unpadded centres. */
#include "k_rbf_u8.h"

#include "lrv_math.h"

/* ||X - K^j||^2 of the window at (x0, y0) in double. */
static double ref_dist2(const uint8_t centre[K_RBF_DIM], const k_rbf_planes_t *img, int32_t x0, int32_t y0)
{
    const uint8_t *pl[K_RBF_PLANES];
    double d2 = 0.0;
    int c, r, k;
    pl[0] = img->y; pl[1] = img->u; pl[2] = img->v;
    for (c = 0; c < K_RBF_PLANES; c++)
        for (r = 0; r < K_RBF_WIN; r++)
            for (k = 0; k < K_RBF_WIN; k++) {
                double d = (double)pl[c][(size_t)(y0 + r) * (size_t)img->stride + (size_t)(x0 + k)] -
                           (double)centre[c * K_RBF_WIN * K_RBF_WIN + r * K_RBF_WIN + k];
                d2 += d * d;
            }
    return d2;
}

lrv_status_t k_rbf_u8_ref(const k_rbf_model_ref_t *m, k_dims_t dims, const k_rbf_planes_t *img,
                          k_rbf_window_t win, double feat[K_RBF_CENTRES])
{
    int j;
    if (!m || !img || !img->y || !img->u || !img->v || !feat)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_RBF_MAX_DIM) || dims.w < K_RBF_WIN || dims.h < K_RBF_WIN ||
        img->stride < dims.w || img->stride > K_RBF_MAX_DIM)
        return LRV_ERR_SIZE;
    if (win.x0 < 0 || win.y0 < 0 || win.x0 > dims.w - K_RBF_WIN || win.y0 > dims.h - K_RBF_WIN)
        return LRV_ERR_RANGE;
    for (j = 0; j < K_RBF_CENTRES; j++)
        feat[j] = lrv_exp_det(-m->beta[j] * ref_dist2(m->centre[j], img, win.x0, win.y0));
    return LRV_OK;
}
