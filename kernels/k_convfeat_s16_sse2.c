/* k_convfeat_s16_sse2.c - the SSE2 path of k_convfeat_s16 (see
 * k_convfeat_s16_internal.h): 8 columns per 128-bit register, pairs of taps
 * by pmaddwd; the x86-64 baseline, and i686 built with -msse2.  The body is
 * k_convfeat_s16_x86.h.  SSE2 has no 32-bit max: cmpgt and a select.  Rows
 * with fewer than 8 feature columns run layer 2 in the portable C.  Built
 * for x86 only (Makefile, FLIGHT_SRC). */
#include "k_convfeat_s16_internal.h"

#include <string.h>

#include "lrv_simd.h"
#if !LRV_BUILD_X86
#error "k_convfeat_s16_sse2.c is built for x86 with SSE2 only (Makefile: FLIGHT_SRC)"
#endif
#include <emmintrin.h>

static inline __m128i cf_sse2_max32(__m128i a, __m128i b)
{
    const __m128i gt = _mm_cmpgt_epi32(a, b);
    return _mm_or_si128(_mm_and_si128(gt, a), _mm_andnot_si128(gt, b));
}

/* The 2 pooled values of a block of 8 columns: int16 lanes 0 and 1. */
static inline void cf_sse2_store_pool(int16_t *dst, __m128i v)
{
    const int32_t two = _mm_cvtsi128_si32(v);
    memcpy(dst, &two, sizeof two);
}

#define CF_V              __m128i
#define CF_N              8
#define CF_TGT
#define CF_SUFFIX(name)   name##_sse2
#define CF_LOADU(p)       _mm_loadu_si128((const __m128i *)(const void *)(p))
#define CF_STOREU(p, v)   _mm_storeu_si128((__m128i *)(void *)(p), (v))
#define CF_ADD32          _mm_add_epi32
#define CF_SUB32          _mm_sub_epi32
#define CF_XOR            _mm_xor_si128
#define CF_SRAI32         _mm_srai_epi32
#define CF_SRL32          _mm_srl_epi32
#define CF_MADD           _mm_madd_epi16
#define CF_UNPACKLO16     _mm_unpacklo_epi16
#define CF_UNPACKHI16     _mm_unpackhi_epi16
#define CF_UNPACKLO32     _mm_unpacklo_epi32
#define CF_SHUF32         _mm_shuffle_epi32
#define CF_MAX32          cf_sse2_max32
#define CF_PACKS32        _mm_packs_epi32
#define CF_MIN16          _mm_min_epi16
#define CF_MAX16          _mm_max_epi16
#define CF_SET1_32        _mm_set1_epi32
#define CF_SET1_16(v)     _mm_set1_epi16((short)(v))
#define CF_STORE_POOL     cf_sse2_store_pool
#define CF_NARROW_LAYER2  k_convfeat_layer2_portable

#include "k_convfeat_s16_x86.h"

