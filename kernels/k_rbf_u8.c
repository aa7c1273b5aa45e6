/* k_rbf_u8.c - RBF features of 10x10 YUV windows; see k_rbf_u8.h.  The
 * portable C path, the run-time choice of a SIMD path for the distances
 * (k_rbf_u8_{avx2,neon}.c, k_rbf_u8_paths.h), the exp table step they
 * share, and the float twin. */
#include "k_rbf_u8.h"
#include "lrv_math.h"
#include "k_rbf_u8_paths.h"

#include <string.h>

#include "lrv_simd.h"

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

static lrv_status_t check_image(const k_rbf_model_t *model, int width, int height, int stride,
                                const uint8_t *y, const uint8_t *u, const uint8_t *v, const void *out)
{
    if (!model || !y || !u || !v || !out)
        return LRV_ERR_ARG;
    if (model->magic != K_RBF_MODEL_MAGIC)
        return LRV_ERR_STATE;
    if (width < K_RBF_WIN || width > K_RBF_MAX_DIM || height < K_RBF_WIN || height > K_RBF_MAX_DIM ||
        stride < width || stride > K_RBF_MAX_DIM)
        return LRV_ERR_SIZE;
    return LRV_OK;
}

/* X of the window at (x0, y0), zero padded to K_RBF_DIM_PAD. */
static void gather(int stride, const uint8_t *y, const uint8_t *u, const uint8_t *v, int x0, int y0,
                   uint8_t win[K_RBF_DIM_PAD])
{
    const uint8_t *pl[K_RBF_PLANES];
    int c, r;
    pl[0] = y; pl[1] = u; pl[2] = v;
    for (c = 0; c < K_RBF_PLANES; c++)
        for (r = 0; r < K_RBF_WIN; r++)
            memcpy(win + c * K_RBF_WIN * K_RBF_WIN + r * K_RBF_WIN,
                   pl[c] + (size_t)(y0 + r) * (size_t)stride + (size_t)x0, K_RBF_WIN);
    memset(win + K_RBF_DIM, 0, K_RBF_DIM_PAD - K_RBF_DIM);
}

/* exp(-z) in Q1.14 for z in Q32 (see the header). */
static int16_t exp_q1_14(const uint32_t *e, uint64_t z)
{
    uint64_t i = z >> (32 - K_RBF_EXP_STEP_LOG2);
    uint32_t f, lo, hi, val;
    if (i >= K_RBF_EXP_N)
        return 0;
    f = (uint32_t)(z >> (16 - K_RBF_EXP_STEP_LOG2)) & 0xffffu;
    lo = e[i];
    hi = e[i + 1];
    val = lo - (uint32_t)(((uint64_t)(lo - hi) * f + 0x8000u) >> 16);
    return (int16_t)((val + 0x8000u) >> 16);
}

/* Squared distances of one window to four consecutive centres.  Each term
 * is at most 255^2 and there are 300 non-zero ones: exact in uint32. */
static void dist4(const uint8_t *win, const uint8_t (*k)[K_RBF_DIM_PAD], uint32_t d2[4])
{
    uint32_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    const uint8_t *k0 = k[0], *k1 = k[1], *k2 = k[2], *k3 = k[3];
    int i;
    for (i = 0; i < K_RBF_DIM_PAD; i++) {
        int32_t x = win[i];
        int32_t a = x - k0[i], b = x - k1[i], c = x - k2[i], d = x - k3[i];
        s0 += (uint32_t)(a * a);
        s1 += (uint32_t)(b * b);
        s2 += (uint32_t)(c * c);
        s3 += (uint32_t)(d * d);
    }
    d2[0] = s0; d2[1] = s1; d2[2] = s2; d2[3] = s3;
}

void k_rbf_dist_portable(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES])
{
    int j;
    for (j = 0; j < K_RBF_CENTRES; j += 4)
        dist4(win, (const uint8_t (*)[K_RBF_DIM_PAD])m->centre[j], d2 + j);
}

/* ---- paths ------------------------------------------------------------------ */


int k_rbf_path_available(k_rbf_path_t path)
{
    switch (path) {
    case K_RBF_PATH_AUTO:
    case K_RBF_PATH_PORTABLE:
        return 1;
    case K_RBF_PATH_AVX2:
        return lrv_path_offered(LRV_PATH_AVX2);
    case K_RBF_PATH_NEON:
        return lrv_path_offered(LRV_PATH_NEON);
    default:
        return 0;
    }
}

k_rbf_path_t k_rbf_path_auto(void)
{
    if (k_rbf_path_available(K_RBF_PATH_AVX2)) return K_RBF_PATH_AVX2;
    if (k_rbf_path_available(K_RBF_PATH_NEON)) return K_RBF_PATH_NEON;
    return K_RBF_PATH_PORTABLE;
}

static int path_ok(k_rbf_path_t path)
{
    return path >= K_RBF_PATH_AUTO && path < K_RBF_PATH_COUNT && k_rbf_path_available(path);
}

/* path resolved (not AUTO) */
static void features(k_rbf_path_t path, const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], int16_t *feat)
{
    uint32_t d2[K_RBF_CENTRES];
    int j;
    switch (path) {
#if LRV_BUILD_X86
    case K_RBF_PATH_AVX2: k_rbf_dist_avx2(m, win, d2); break;
#endif
#if LRV_BUILD_NEON
    case K_RBF_PATH_NEON: k_rbf_dist_neon(m, win, d2); break;
#endif
    default:              k_rbf_dist_portable(m, win, d2); break;
    }
    for (j = 0; j < K_RBF_CENTRES; j++)
        feat[j] = exp_q1_14(m->exp_uq2_30, (uint64_t)m->beta_uq0_32[j] * (uint64_t)d2[j]);
}

lrv_status_t k_rbf_u8_path(k_rbf_path_t path, const k_rbf_model_t *model, int width, int height, int stride,
                           const uint8_t *y, const uint8_t *u, const uint8_t *v, int x0, int y0,
                           int16_t feat_q1_14[K_RBF_CENTRES])
{
    uint8_t win[K_RBF_DIM_PAD];
    lrv_status_t st;
    if (!path_ok(path))
        return LRV_ERR_STATE;
    st = check_image(model, width, height, stride, y, u, v, feat_q1_14);
    if (st != LRV_OK)
        return st;
    if (x0 < 0 || y0 < 0 || x0 > width - K_RBF_WIN || y0 > height - K_RBF_WIN)
        return LRV_ERR_RANGE;
    if (path == K_RBF_PATH_AUTO)
        path = k_rbf_path_auto();
    gather(stride, y, u, v, x0, y0, win);
    features(path, model, win, feat_q1_14);
    return LRV_OK;
}

lrv_status_t k_rbf_u8(const k_rbf_model_t *model, int width, int height, int stride,
                      const uint8_t *y, const uint8_t *u, const uint8_t *v, int x0, int y0,
                      int16_t feat_q1_14[K_RBF_CENTRES])
{
    return k_rbf_u8_path(K_RBF_PATH_AUTO, model, width, height, stride, y, u, v, x0, y0, feat_q1_14);
}

lrv_status_t k_rbf_row_u8_path(k_rbf_path_t path, const k_rbf_model_t *model, int width, int height,
                               int stride, const uint8_t *y, const uint8_t *u, const uint8_t *v, int y0,
                               int x_step, int max_windows, int16_t *feat_q1_14, int *n_windows)
{
    uint8_t win[K_RBF_DIM_PAD];
    int n, k;
    lrv_status_t st;
    if (!path_ok(path))
        return LRV_ERR_STATE;
    st = check_image(model, width, height, stride, y, u, v, feat_q1_14);
    if (st != LRV_OK)
        return st;
    if (!n_windows || x_step < 1)
        return LRV_ERR_ARG;
    if (y0 < 0 || y0 > height - K_RBF_WIN)
        return LRV_ERR_RANGE;
    n = K_RBF_ROW_WINDOWS(width, x_step);
    *n_windows = n;
    if (max_windows < n)
        return LRV_ERR_SIZE;
    if (path == K_RBF_PATH_AUTO)
        path = k_rbf_path_auto();
    for (k = 0; k < n; k++) {
        gather(stride, y, u, v, k * x_step, y0, win);
        features(path, model, win, feat_q1_14 + (size_t)k * K_RBF_CENTRES);
    }
    return LRV_OK;
}

lrv_status_t k_rbf_row_u8(const k_rbf_model_t *model, int width, int height, int stride,
                          const uint8_t *y, const uint8_t *u, const uint8_t *v, int y0, int x_step,
                          int max_windows, int16_t *feat_q1_14, int *n_windows)
{
    return k_rbf_row_u8_path(K_RBF_PATH_AUTO, model, width, height, stride, y, u, v, y0, x_step, max_windows,
                             feat_q1_14, n_windows);
}

lrv_status_t k_rbf_u8_ref(const uint8_t centres[K_RBF_CENTRES][K_RBF_DIM], const double beta[K_RBF_CENTRES],
                       int width, int height, int stride, const uint8_t *y, const uint8_t *u,
                       const uint8_t *v, int x0, int y0, double feat[K_RBF_CENTRES])
{
    const uint8_t *pl[K_RBF_PLANES];
    int j, c, r, k;
    if (!centres || !beta || !y || !u || !v || !feat)
        return LRV_ERR_ARG;
    if (width < K_RBF_WIN || width > K_RBF_MAX_DIM || height < K_RBF_WIN || height > K_RBF_MAX_DIM ||
        stride < width || stride > K_RBF_MAX_DIM)
        return LRV_ERR_SIZE;
    if (x0 < 0 || y0 < 0 || x0 > width - K_RBF_WIN || y0 > height - K_RBF_WIN)
        return LRV_ERR_RANGE;
    pl[0] = y; pl[1] = u; pl[2] = v;
    for (j = 0; j < K_RBF_CENTRES; j++) {
        double d2 = 0.0;
        for (c = 0; c < K_RBF_PLANES; c++)
            for (r = 0; r < K_RBF_WIN; r++)
                for (k = 0; k < K_RBF_WIN; k++) {
                    double d = (double)pl[c][(size_t)(y0 + r) * (size_t)stride + (size_t)(x0 + k)] -
                               (double)centres[j][c * K_RBF_WIN * K_RBF_WIN + r * K_RBF_WIN + k];
                    d2 += d * d;
                }
        feat[j] = lrv_exp_det(-beta[j] * d2);
    }
    return LRV_OK;
}
