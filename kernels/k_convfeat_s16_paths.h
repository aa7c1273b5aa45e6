/* k_convfeat_s16_paths.h - internal: the SIMD paths of k_convfeat_s16.c
 * (for k_convfeat_s16*.c and the tests, not for callers).
 *
 * k_convfeat_s16 runs the fastest path available (K_CONVFEAT_PATH_AUTO):
 * AVX2 on x86 CPUs that have it (chosen at run time,
 * __builtin_cpu_supports), else SSE2 (the x86-64 baseline, i686 built with
 * -msse2), NEON on aarch64, else the portable C.  Every path computes the
 * same int32 sums (integer addition in another order: exact, and the header's
 * bound |acc| < 2^31 holds for every partial sum, since each is a sum of a
 * subset of the same products and the bias), the same max over each pool of
 * 4 and the same rounding and clamp, so all are bit-identical
 * (tests/test_convfeat_paths.c compares them).
 *
 * The x86 paths multiply pairs of adjacent kernel taps with pmaddwd:
 * int16 input x int16 (the int8 tap widened) products, summed in pairs in
 * int32 (|pair| <= 2 * 2^15 * 2^7 = 2^23, exact).  Requantisation: the
 * magnitude + 2^(shift-1) >> shift with the sign put back (ties away from
 * zero, as lrv_rshift_round_s32), then the saturating pack to int16 and
 * the clamp to +-16384 in int16 (saturation keeps the order, so the clamp
 * gives what the int32 clamp gives).  NEON uses widening multiply-adds of
 * a tap by 8 columns.
 */
#ifndef K_CONVFEAT_S16_PATHS_H
#define K_CONVFEAT_S16_PATHS_H

#include <stdint.h>

#include "k_convfeat_s16.h"

typedef enum {
    K_CONVFEAT_PATH_AUTO = 0,         /* the fastest available (what k_convfeat_s16 uses) */
    K_CONVFEAT_PATH_PORTABLE,
    K_CONVFEAT_PATH_SSE2,
    K_CONVFEAT_PATH_AVX2,
    K_CONVFEAT_PATH_NEON,
    K_CONVFEAT_PATH_COUNT
} k_convfeat_path_t;

/* 1 if this build and CPU can run the path. */
int k_convfeat_path_available(k_convfeat_path_t path);
/* Which path AUTO resolves to here. */
k_convfeat_path_t k_convfeat_path_auto(void);

/* k_convfeat_s16 on a chosen path: LRV_ERR_STATE if it is not available,
 * else exactly as k_convfeat_s16. */
lrv_status_t k_convfeat_s16_path(k_convfeat_path_t path, const k_convfeat_weights_t *w, int row_w,
                                 const int16_t *yuv, void *scratch, size_t scratch_bytes, int16_t *features,
                                 int *n_out);

/* ---- the path functions (arguments checked by k_convfeat_s16_path) ------- */

/* Layer 1 + pooling of the whole row into pooled[20][6][pw]. */
void k_convfeat_layer1_portable(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);
void k_convfeat_layer1_sse2(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);
void k_convfeat_layer1_avx2(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);
void k_convfeat_layer1_neon(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);

/* Layer 2 of every output and column, n = pw - 4 >= 1 columns. */
void k_convfeat_layer2_portable(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                                int16_t *features);
void k_convfeat_layer2_sse2(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                            int16_t *features);
void k_convfeat_layer2_avx2(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                            int16_t *features);
void k_convfeat_layer2_neon(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                            int16_t *features);

/* The first kernel of each output's run in k_convfeat_table, and the end
 * (k_convfeat_out_first[100] = 369); built from the table once per call by
 * the paths that need it. */
void k_convfeat_out_runs(int first[K_CONVFEAT_FEATURES + 1]);

#endif
