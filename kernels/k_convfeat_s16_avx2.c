/* k_convfeat_s16_avx2.c - the AVX2 path of k_convfeat_s16 (see
 * k_convfeat_s16_internal.h): 16 columns per 256-bit register, pairs of
 * taps by vpmaddwd; the body is k_convfeat_s16_x86.h.  Rows with fewer than
 * 16 feature columns run layer 2 on the SSE2 path.  Built for x86 only
 * (Makefile, FLIGHT_SRC), with per-function target("avx2"); run only when
 * ctx->path is LRV_PATH_AVX2, which k_ctx_init sets only on a CPU with
 * AVX2. */
#include "k_convfeat_s16_internal.h"

#include <string.h>

#include "lrv_simd.h"
#if !LRV_BUILD_X86
#error "k_convfeat_s16_avx2.c is built for x86 with SSE2 only (Makefile: FLIGHT_SRC)"
#endif
#include <immintrin.h>

/* The 4 pooled values of a block of 16 columns: int16 lanes 0, 1 (pools 0
 * and 1) and 8, 9 (pools 2 and 3). */
static inline __attribute__((always_inline, target("avx2"))) void cf_avx2_store_pool(int16_t *dst, __m256i v)
{
    const int32_t a = _mm256_extract_epi32(v, 0), b = _mm256_extract_epi32(v, 4);
    memcpy(dst, &a, sizeof a);
    memcpy(dst + 2, &b, sizeof b);
}

#define CF_V              __m256i
#define CF_N              16
#define CF_TGT            __attribute__((target("avx2")))
#define CF_SUFFIX(name)   name##_avx2
#define CF_LOADU(p)       _mm256_loadu_si256((const __m256i *)(const void *)(p))
#define CF_STOREU(p, v)   _mm256_storeu_si256((__m256i *)(void *)(p), (v))
#define CF_ADD32          _mm256_add_epi32
#define CF_SUB32          _mm256_sub_epi32
#define CF_XOR            _mm256_xor_si256
#define CF_SRAI32         _mm256_srai_epi32
#define CF_SRL32          _mm256_srl_epi32
#define CF_MADD           _mm256_madd_epi16
#define CF_UNPACKLO16     _mm256_unpacklo_epi16
#define CF_UNPACKHI16     _mm256_unpackhi_epi16
#define CF_UNPACKLO32     _mm256_unpacklo_epi32
#define CF_SHUF32         _mm256_shuffle_epi32
#define CF_MAX32          _mm256_max_epi32
#define CF_PACKS32        _mm256_packs_epi32
#define CF_MIN16          _mm256_min_epi16
#define CF_MAX16          _mm256_max_epi16
#define CF_SET1_32        _mm256_set1_epi32
#define CF_SET1_16(v)     _mm256_set1_epi16((short)(v))
#define CF_STORE_POOL     cf_avx2_store_pool
#define CF_NARROW_LAYER2  k_convfeat_layer2_sse2   /* SSE2 is part of AVX2 */

#include "k_convfeat_s16_x86.h"

