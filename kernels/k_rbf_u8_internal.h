/* k_rbf_u8_internal.h - internal to k_rbf_u8 and k_rbf_row_u8 (k_rbf_*.c and
 * tests/test_rbf_paths.c), not for callers: the distance step of every path
 * and the code both kernels share.
 *
 * The paths differ only in the squared distances d2 of a window to the 100
 * centres (k_rbf_u8_portable.c, k_rbf_u8_avx2.c on x86, k_rbf_u8_neon.c on
 * aarch64): each is the same sum of 320 squared byte differences, exact in
 * uint32 (<= 300 * 255^2 < 2^25) in any order, so every path is
 * bit-identical (tests/test_rbf_paths.c compares them); gathering the
 * window and the exp table step are the static inline functions below.
 *   AVX2: the window widened to int16 once, 16 differences per register,
 *         squared and summed in pairs by vpmaddwd (|pair| <= 2 * 255^2).
 *   NEON: widening absolute differences (vabdl_u8) squared and accumulated
 *         in uint32 (vmlal_u16).
 */
#ifndef K_RBF_U8_INTERNAL_H
#define K_RBF_U8_INTERNAL_H

#include <stdint.h>
#include <string.h>

#include "k_rbf_u8.h"
#include "lrv_fixed.h"

/* d2[j] = sum_i (win[i] - centre[j][i])^2 over the K_RBF_DIM_PAD bytes. */
void k_rbf_dist_portable(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES]);
#if LRV_BUILD_X86
void k_rbf_dist_avx2(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES]);
#endif
#if LRV_BUILD_NEON
void k_rbf_dist_neon(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES]);
#endif

/* The NULL and SIZE checks both kernels share, in that order. */
static inline lrv_status_t k_rbf_check_image(const k_ctx_t *ctx, const k_rbf_model_t *m, k_dims_t dims,
                                             const k_rbf_planes_t *img, const void *out)
{
    if (!ctx || !m || !img || !img->y || !img->u || !img->v || !out)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_RBF_MAX_DIM) || dims.w < K_RBF_WIN || dims.h < K_RBF_WIN ||
        img->stride < dims.w || img->stride > K_RBF_MAX_DIM)
        return LRV_ERR_SIZE;
    return LRV_OK;
}

/* X of the window at (x0, y0), zero padded to K_RBF_DIM_PAD. */
static inline void k_rbf_gather(const k_rbf_planes_t *img, int32_t x0, int32_t y0, uint8_t win[K_RBF_DIM_PAD])
{
    const uint8_t *pl[K_RBF_PLANES];
    int c, r;
    pl[0] = img->y; pl[1] = img->u; pl[2] = img->v;
    for (c = 0; c < K_RBF_PLANES; c++)
        for (r = 0; r < K_RBF_WIN; r++)
            memcpy(win + c * K_RBF_WIN * K_RBF_WIN + r * K_RBF_WIN,
                   pl[c] + (size_t)(y0 + r) * (size_t)img->stride + (size_t)x0, K_RBF_WIN);
    memset(win + K_RBF_DIM, 0, K_RBF_DIM_PAD - K_RBF_DIM);
}

/* exp(-z) in Q1.14 for z in Q32 (k_rbf_u8.h): both divisions by 2^16 of
 * non-negative values rounded half up, i.e. ties away from zero
 * (lrv_udiv_round_u64). */
static inline int16_t k_rbf_exp_q1_14(const uint32_t *e, uint64_t z)
{
    uint64_t i = z >> (32 - K_RBF_EXP_STEP_LOG2);
    uint32_t f, lo, hi, val;
    if (i >= K_RBF_EXP_N)
        return 0;
    f = (uint32_t)(z >> (16 - K_RBF_EXP_STEP_LOG2)) & 0xffffu;
    lo = e[i];
    hi = e[i + 1];
    val = lo - (uint32_t)lrv_udiv_round_u64((uint64_t)(lo - hi) * f, 65536u);
    return (int16_t)lrv_udiv_round_u64(val, 65536u);
}

/* The 100 features of a gathered window, distances on the best path not
 * above path (AVX2 > portable on x86, NEON > portable on aarch64). */
static inline void k_rbf_features(lrv_path_t path, const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD],
                                  int16_t *feat)
{
    uint32_t d2[K_RBF_CENTRES];
    int j;
    switch (path) {
#if LRV_BUILD_X86
    case LRV_PATH_AVX2: k_rbf_dist_avx2(m, win, d2); break;
#endif
#if LRV_BUILD_NEON
    case LRV_PATH_NEON: k_rbf_dist_neon(m, win, d2); break;
#endif
    default:            k_rbf_dist_portable(m, win, d2); break;
    }
    for (j = 0; j < K_RBF_CENTRES; j++)
        feat[j] = k_rbf_exp_q1_14(m->exp_uq2_30, (uint64_t)m->beta_uq0_32[j] * (uint64_t)d2[j]);
}

#endif
