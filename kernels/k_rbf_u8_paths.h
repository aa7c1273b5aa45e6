/* k_rbf_u8_paths.h - internal: the SIMD paths of k_rbf_u8.c (for
 * k_rbf_u8*.c and the tests, not for callers).
 *
 * k_rbf_u8 and k_rbf_row_u8 run the fastest path available
 * (K_RBF_PATH_AUTO): AVX2 on x86 CPUs that have it (chosen at run time,
 * __builtin_cpu_supports), NEON on aarch64, else the portable C (which gcc
 * -O2 vectorises with SSE2 on x86).  The paths differ only in the squared
 * distances d2 of a window to the 100 centres: each is the same sum of
 * 320 squared byte differences, exact in uint32 (<= 300 * 255^2 < 2^25)
 * in any order, so every path is bit-identical (tests/test_rbf_paths.c
 * compares them); the exp table step is shared C.
 *   AVX2: the window widened to int16 once, 16 differences per register,
 *         squared and summed in pairs by vpmaddwd (|pair| <= 2 * 255^2).
 *   NEON: widening absolute differences (vabdl_u8) squared and accumulated
 *         in uint32 (vmlal_u16).
 */
#ifndef K_RBF_U8_PATHS_H
#define K_RBF_U8_PATHS_H

#include <stdint.h>

#include "k_rbf_u8.h"

typedef enum {
    K_RBF_PATH_AUTO = 0,              /* the fastest available (what the kernels use) */
    K_RBF_PATH_PORTABLE,
    K_RBF_PATH_AVX2,
    K_RBF_PATH_NEON,
    K_RBF_PATH_COUNT
} k_rbf_path_t;

/* 1 if this build and CPU can run the path. */
int k_rbf_path_available(k_rbf_path_t path);
/* Which path AUTO resolves to here. */
k_rbf_path_t k_rbf_path_auto(void);

/* k_rbf_u8 / k_rbf_row_u8 on a chosen path: LRV_ERR_STATE if it is not
 * available (checked first), else exactly as the public kernels. */
lrv_status_t k_rbf_u8_path(k_rbf_path_t path, const k_rbf_model_t *model, int width, int height, int stride,
                           const uint8_t *y, const uint8_t *u, const uint8_t *v, int x0, int y0,
                           int16_t feat_q1_14[K_RBF_CENTRES]);
lrv_status_t k_rbf_row_u8_path(k_rbf_path_t path, const k_rbf_model_t *model, int width, int height,
                               int stride, const uint8_t *y, const uint8_t *u, const uint8_t *v, int y0,
                               int x_step, int max_windows, int16_t *feat_q1_14, int *n_windows);

/* d2[j] = sum_i (win[i] - centre[j][i])^2 over the K_RBF_DIM_PAD bytes. */
void k_rbf_dist_portable(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES]);
void k_rbf_dist_avx2(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES]);
void k_rbf_dist_neon(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES]);

#endif
