/* k_convfeat_s16_internal.h - internal to k_convfeat_s16 (k_convfeat_s16*.c
 * and tests/test_convfeat_paths.c), not for callers: the two stepped
 * functions of every path and the code the paths share.
 *
 * k_convfeat_s16.c checks the arguments and runs, by ctx->path, layer 1 then
 * layer 2 of one path: k_convfeat_s16_portable.c (the plain C),
 * k_convfeat_s16_sse2.c and k_convfeat_s16_avx2.c (x86; both bodies are the
 * template k_convfeat_s16_x86.h, kept a separate include because it is
 * expanded once per vector width), k_convfeat_s16_neon.c (aarch64).  Every
 * path computes the same int32 sums (integer addition in another order:
 * exact, and the header's bound |acc| < 2^31 holds for every partial sum,
 * since each is a sum of a subset of the same products and the bias), the
 * same max over each pool of 4 and the same rounding and clamp, so all are
 * bit-identical (tests/test_convfeat_paths.c compares them).
 *
 * The x86 paths multiply pairs of adjacent kernel taps with pmaddwd:
 * int16 input x int16 (the int8 tap widened) products, summed in pairs in
 * int32 (|pair| <= 2 * 2^15 * 2^7 = 2^23, exact).  Requantisation: the
 * magnitude + 2^(shift-1) >> shift with the sign put back (ties away from
 * zero, the value lrv_rshift_round_s32 gives for |acc| < 2^31), then the
 * saturating pack to int16 and the clamp to +-16384 in int16 (saturation
 * keeps the order, so the clamp gives what the int32 clamp gives).  NEON
 * uses widening multiply-adds of a tap by 8 columns and the same
 * requantisation.
 *
 * Arguments of the stepped functions are checked by k_convfeat_s16:
 * 25 <= row_w <= K_CONVFEAT_MAX_W, pw = K_CONVFEAT_POOLED_W(row_w),
 * n = K_CONVFEAT_N_OUT(row_w) >= 1, fractions and biases in range.
 */
#ifndef K_CONVFEAT_S16_INTERNAL_H
#define K_CONVFEAT_S16_INTERNAL_H

#include <stdint.h>

#include "k_convfeat_s16.h"

/* Layer 1 + pooling of the whole row into pooled[20][6][pw]. */
void k_convfeat_layer1_portable(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);
/* Layer 2 of every output and column, n columns, into features[n][100]. */
void k_convfeat_layer2_portable(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                                int16_t *features);
#if LRV_BUILD_X86
void k_convfeat_layer1_sse2(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);
void k_convfeat_layer2_sse2(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                            int16_t *features);
void k_convfeat_layer1_avx2(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);
void k_convfeat_layer2_avx2(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                            int16_t *features);
#endif
#if LRV_BUILD_NEON
void k_convfeat_layer1_neon(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled);
void k_convfeat_layer2_neon(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                            int16_t *features);
#endif

/* The first kernel of each output's run in k_convfeat_table, and the end
 * (first[100] = 369): the table is sorted by output. */
static inline void k_convfeat_out_runs(int first[K_CONVFEAT_FEATURES + 1])
{
    int o, t = 0;
    for (o = 0; o < K_CONVFEAT_FEATURES; o++) {
        first[o] = t;
        while (t < K_CONVFEAT_KERNELS2 && k_convfeat_table[t][1] == o)
            t++;
    }
    first[K_CONVFEAT_FEATURES] = t;
}

#endif
