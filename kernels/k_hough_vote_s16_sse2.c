/* k_hough_vote_s16_sse2.c - the SSE2 path of k_hough_vote_s16's block step
 * (see k_hough_vote_s16_internal.h): the x86-64 baseline, and i686 built
 * with -msse2.  Eight points per step: pmaddwd forms x nx + y ny and z nz in
 * int32 lanes (exact, as the portable C), the same biased logical shift
 * gives u, and a signed pack (u < 2^18 saturates at 32767 > range) then
 * pminsw clamp it to range: the same integers as the portable path. */
#include "k_hough_vote_s16_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_X86
#error "k_hough_vote_s16_sse2.c is built for x86 with SSE2 only (Makefile: FLIGHT_SRC)"
#endif
#include <emmintrin.h>

static void block_offsets(k_hough_vote_block_t *b, int n8, int32_t nx, int32_t ny, int32_t nz,
                          uint32_t bias, uint32_t range)
{
    const __m128i nxy = _mm_set1_epi32((int32_t)(((uint32_t)(uint16_t)ny << 16) | (uint16_t)nx));
    const __m128i nz0 = _mm_set1_epi32((int32_t)(uint16_t)nz);
    const __m128i cb = _mm_set1_epi32((int32_t)bias);
    const __m128i m1 = _mm_set1_epi32(-1);
    const __m128i lim = _mm_set1_epi16((int16_t)range);
    int p;
    for (p = 0; p < n8; p += 8) {
        __m128i v0 = _mm_add_epi32(_mm_madd_epi16(_mm_load_si128((const __m128i *)&b->xy[2 * p]), nxy),
                                   _mm_madd_epi16(_mm_load_si128((const __m128i *)&b->z0[2 * p]), nz0));
        __m128i v1 = _mm_add_epi32(_mm_madd_epi16(_mm_load_si128((const __m128i *)&b->xy[2 * p + 8]), nxy),
                                   _mm_madd_epi16(_mm_load_si128((const __m128i *)&b->z0[2 * p + 8]), nz0));
        /* (v + bias + [v >= 0]) >> 14 logical; [v >= 0] = -(v > -1) */
        __m128i u0 = _mm_srli_epi32(_mm_sub_epi32(_mm_add_epi32(v0, cb), _mm_cmpgt_epi32(v0, m1)), 14);
        __m128i u1 = _mm_srli_epi32(_mm_sub_epi32(_mm_add_epi32(v1, cb), _mm_cmpgt_epi32(v1, m1)), 14);
        /* u < 2^18: the signed pack saturates at 32767 > range, then min */
        _mm_store_si128((__m128i *)&b->u[p], _mm_min_epi16(_mm_packs_epi32(u0, u1), lim));
    }
}

void k_hough_vote_block_sse2(const k_hough_table_t *t, k_hough_vote_block_t *b, int nb,
                             k_hough_votes_t *votes)
{
    int c, n8 = (nb + 7) & ~7;
    for (c = 0; c < K_HOUGH_NORMALS; c++) {
        block_offsets(b, n8, -t->n_q1_14[c][0], -t->n_q1_14[c][1], -t->n_q1_14[c][2], t->off_bias,
                      t->off_range_mm);
        k_hough_vote_tally(t->off_bin, b->u, nb, votes->v + (size_t)c * K_HOUGH_BINS);
    }
}
