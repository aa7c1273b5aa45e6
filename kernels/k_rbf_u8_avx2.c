/* k_rbf_u8_avx2.c - the AVX2 path of the distances of k_rbf_u8 and
 * k_rbf_row_u8 (see k_rbf_u8_internal.h): the window widened to int16 once,
 * four centres per pass sharing its loads, 16 byte differences per register
 * squared and summed in pairs by vpmaddwd, int32 lanes (each <= 20 * 2 *
 * 255^2).  Built for x86 only (Makefile, FLIGHT_SRC), with per-function
 * target("avx2"); run only when ctx->path is LRV_PATH_AVX2, which
 * k_ctx_init sets only on a CPU with AVX2. */
#include "k_rbf_u8_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_X86
#error "k_rbf_u8_avx2.c is built for x86 with SSE2 only (Makefile: FLIGHT_SRC)"
#endif
#include <immintrin.h>

#define TGT __attribute__((target("avx2")))
#define NCH (K_RBF_DIM_PAD / 16)          /* 20 chunks of 16 bytes */

#if K_RBF_DIM_PAD % 16 != 0 || K_RBF_CENTRES % 4 != 0
#error "k_rbf_u8_avx2.c assumes 16-byte chunks and centres in fours"
#endif

static inline __attribute__((always_inline)) TGT __m256i ldc(const uint8_t *p)
{
    return _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)(const void *)p));
}

static inline __attribute__((always_inline)) TGT uint32_t hsum(__m256i v)
{
    __m128i s = _mm_add_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4e));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0xb1));
    return (uint32_t)_mm_cvtsi128_si32(s);
}

TGT void k_rbf_dist_avx2(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES])
{
    __m256i w[NCH];
    int j, k;
    for (k = 0; k < NCH; k++)
        w[k] = ldc(win + 16 * k);
    for (j = 0; j < K_RBF_CENTRES; j += 4) {
        const uint8_t *c0 = m->centre[j], *c1 = m->centre[j + 1], *c2 = m->centre[j + 2], *c3 = m->centre[j + 3];
        __m256i a0 = _mm256_setzero_si256(), a1 = a0, a2 = a0, a3 = a0;
        for (k = 0; k < NCH; k++) {
            const __m256i d0 = _mm256_sub_epi16(w[k], ldc(c0 + 16 * k));
            const __m256i d1 = _mm256_sub_epi16(w[k], ldc(c1 + 16 * k));
            const __m256i d2v = _mm256_sub_epi16(w[k], ldc(c2 + 16 * k));
            const __m256i d3 = _mm256_sub_epi16(w[k], ldc(c3 + 16 * k));
            a0 = _mm256_add_epi32(a0, _mm256_madd_epi16(d0, d0));
            a1 = _mm256_add_epi32(a1, _mm256_madd_epi16(d1, d1));
            a2 = _mm256_add_epi32(a2, _mm256_madd_epi16(d2v, d2v));
            a3 = _mm256_add_epi32(a3, _mm256_madd_epi16(d3, d3));
        }
        d2[j] = hsum(a0);
        d2[j + 1] = hsum(a1);
        d2[j + 2] = hsum(a2);
        d2[j + 3] = hsum(a3);
    }
}

