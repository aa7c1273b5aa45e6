/* k_logreg_s16_avx2.c - the AVX2 path of the forward sums and the weight
 * update of k_logreg_forward_s16 and k_logreg_sgd_s16 (see
 * k_logreg_s16_internal.h for why it is bit-identical to the portable C):
 * 8 features per 256-bit register, 32 x 32 -> 64 products on the even and
 * odd lanes.  The last 4 of the 100 features use the 128-bit forms of the
 * same instructions.  Built for x86 only (Makefile, FLIGHT_SRC), with
 * per-function target("avx2"); run only when ctx->path is LRV_PATH_AVX2,
 * which k_ctx_init sets only on a CPU with AVX2. */
#include "k_logreg_s16_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_X86
#error "k_logreg_s16_avx2.c is built for x86 with SSE2 only (Makefile: FLIGHT_SRC)"
#endif
#include <immintrin.h>

#define TGT __attribute__((target("avx2")))
#define INL static inline __attribute__((always_inline)) TGT

#define NBLK (K_LOGREG_FEATURES / 8)          /* 12 blocks of 8 ... */
#define TAIL (K_LOGREG_FEATURES - 8 * NBLK)   /* ... and one of 4 */
#if TAIL != 4
#error "k_logreg_s16_avx2.c assumes 100 features"
#endif

INL __m256i ld8(const int32_t *p)
{
    return _mm256_loadu_si256((const __m256i *)(const void *)p);
}

INL __m256i ldx8(const int16_t *p)
{
    return _mm256_cvtepi16_epi32(_mm_loadu_si128((const __m128i *)(const void *)p));
}

INL __m128i ld4(const int32_t *p)
{
    return _mm_loadu_si128((const __m128i *)(const void *)p);
}

INL __m128i ldx4(const int16_t *p)
{
    return _mm_cvtepi16_epi32(_mm_loadl_epi64((const __m128i *)(const void *)p));
}

TGT void k_logreg_acc_avx2(const k_logreg_weights_t *w, const int16_t *x, int64_t acc[K_LOGREG_CLASSES])
{
    __m256i a[K_LOGREG_CLASSES];
    __m128i t[K_LOGREG_CLASSES];
    int c, j;
    for (c = 0; c < K_LOGREG_CLASSES; c++)
        a[c] = _mm256_setzero_si256();
    for (j = 0; j < 8 * NBLK; j += 8) {
        const __m256i xv = ldx8(x + j), xo = _mm256_srli_epi64(xv, 32);
        for (c = 0; c < K_LOGREG_CLASSES; c++) {
            const __m256i wv = ld8(w->w[c] + j);
            a[c] = _mm256_add_epi64(a[c], _mm256_mul_epi32(wv, xv));
            a[c] = _mm256_add_epi64(a[c], _mm256_mul_epi32(_mm256_srli_epi64(wv, 32), xo));
        }
    }
    {
        const __m128i xv = ldx4(x + 8 * NBLK), xo = _mm_srli_epi64(xv, 32);
        for (c = 0; c < K_LOGREG_CLASSES; c++) {
            const __m128i wv = ld4(w->w[c] + 8 * NBLK);
            t[c] = _mm_add_epi64(_mm256_castsi256_si128(a[c]), _mm256_extracti128_si256(a[c], 1));
            t[c] = _mm_add_epi64(t[c], _mm_mul_epi32(wv, xv));
            t[c] = _mm_add_epi64(t[c], _mm_mul_epi32(_mm_srli_epi64(wv, 32), xo));
        }
    }
    for (c = 0; c < K_LOGREG_CLASSES; c++) {
        int64_t v[2];
        _mm_storeu_si128((__m128i *)(void *)v, t[c]);
        acc[c] = v[0] + v[1] + (int64_t)w->b[c] * K_LOGREG_ONE_Q1_14;
    }
}

/* Lane-wise sign(s) * ((|m| * k + r) >> n) for |m| <= 2^31 (abs of int32
 * as uint32) and 0 <= k < 2^31, the result fitting in 31 bits: the rounded
 * shift of the signed product, ties away from zero.  n is 31 or 38. */
#define MAG_ROUND_SHIFT(W, abs_, sign_, mulu, add64, srli64, slli64, blend, m, k, r, n, out) \
    do {                                                                                      \
        const W am_ = abs_(m);                                                                \
        const W pe_ = add64(mulu(am_, k), r);                                                 \
        const W po_ = add64(mulu(srli64(am_, 32), k), r);                                     \
        W q_;                                                                                 \
        if ((n) >= 32)                                                                        \
            q_ = blend(srli64(pe_, (n)), srli64(po_, (n) - 32));                              \
        else                                                                                  \
            q_ = blend(srli64(pe_, (n)), slli64(po_, 32 - (n)));                              \
        out = sign_(q_, m);                                                                   \
    } while (0)

#define BLEND8(a, b) _mm256_blend_epi32((a), (b), 0xaa)
#define BLEND4(a, b) _mm_blend_epi32((a), (b), 0xa)

TGT int k_logreg_update_avx2(int32_t *w, const int32_t *w0, const int16_t *x, int32_t e, int32_t lr,
                             int32_t decay)
{
    const __m256i ev = _mm256_set1_epi32(e), lrv = _mm256_set1_epi32(lr), dcv = _mm256_set1_epi32(decay);
    const __m256i r38 = _mm256_set1_epi64x((int64_t)1 << 37), r31 = _mm256_set1_epi64x((int64_t)1 << 30);
    const __m256i wmax = _mm256_set1_epi32(K_LOGREG_W_MAX), wmin = _mm256_set1_epi32(-K_LOGREG_W_MAX);
    const __m256i smax = _mm256_set1_epi32(K_LOGREG_W_MAX + (1 << 25));
    const __m256i smin = _mm256_set1_epi32(-K_LOGREG_W_MAX - (1 << 25));
    const __m128i ev4 = _mm256_castsi256_si128(ev), lr4 = _mm256_castsi256_si128(lrv);
    const __m128i dc4 = _mm256_castsi256_si128(dcv);
    const __m128i r38_4 = _mm256_castsi256_si128(r38), r31_4 = _mm256_castsi256_si128(r31);
    __m256i ovf = _mm256_setzero_si256();
    __m128i ovf4;
    int j;
    /* w - w0 must not overflow int32 in any lane: the sign of
     * (w ^ w0) & (w ^ (w - w0)) says it did. */
    for (j = 0; j < 8 * NBLK; j += 8) {
        const __m256i wv = ld8(w + j), w0v = ld8(w0 + j), d = _mm256_sub_epi32(wv, w0v);
        ovf = _mm256_or_si256(ovf, _mm256_and_si256(_mm256_xor_si256(wv, w0v), _mm256_xor_si256(wv, d)));
    }
    {
        const __m128i wv = ld4(w + 8 * NBLK), w0v = ld4(w0 + 8 * NBLK), d = _mm_sub_epi32(wv, w0v);
        ovf4 = _mm_or_si128(_mm_or_si128(_mm256_castsi256_si128(ovf), _mm256_extracti128_si256(ovf, 1)),
                            _mm_and_si128(_mm_xor_si128(wv, w0v), _mm_xor_si128(wv, d)));
    }
    if (_mm_movemask_ps(_mm_castsi128_ps(ovf4)) != 0)
        return 0;

    for (j = 0; j < 8 * NBLK; j += 8) {
        const __m256i wv = ld8(w + j), w0v = ld8(w0 + j), xv = ldx8(x + j);
        const __m256i ex = _mm256_mullo_epi32(ev, xv), d = _mm256_sub_epi32(wv, w0v);
        __m256i dg, dd, s;
        MAG_ROUND_SHIFT(__m256i, _mm256_abs_epi32, _mm256_sign_epi32, _mm256_mul_epu32, _mm256_add_epi64,
                        _mm256_srli_epi64, _mm256_slli_epi64, BLEND8, ex, lrv, r38, 38, dg);
        MAG_ROUND_SHIFT(__m256i, _mm256_abs_epi32, _mm256_sign_epi32, _mm256_mul_epu32, _mm256_add_epi64,
                        _mm256_srli_epi64, _mm256_slli_epi64, BLEND8, d, dcv, r31, 31, dd);
        s = _mm256_sub_epi32(wv, dd);
        s = _mm256_max_epi32(_mm256_min_epi32(s, smax), smin);
        s = _mm256_add_epi32(s, dg);
        s = _mm256_max_epi32(_mm256_min_epi32(s, wmax), wmin);
        _mm256_storeu_si256((__m256i *)(void *)(w + j), s);
    }
    {
        const __m128i wv = ld4(w + 8 * NBLK), w0v = ld4(w0 + 8 * NBLK), xv = ldx4(x + 8 * NBLK);
        const __m128i ex = _mm_mullo_epi32(ev4, xv), d = _mm_sub_epi32(wv, w0v);
        __m128i dg, dd, s;
        MAG_ROUND_SHIFT(__m128i, _mm_abs_epi32, _mm_sign_epi32, _mm_mul_epu32, _mm_add_epi64, _mm_srli_epi64,
                        _mm_slli_epi64, BLEND4, ex, lr4, r38_4, 38, dg);
        MAG_ROUND_SHIFT(__m128i, _mm_abs_epi32, _mm_sign_epi32, _mm_mul_epu32, _mm_add_epi64, _mm_srli_epi64,
                        _mm_slli_epi64, BLEND4, d, dc4, r31_4, 31, dd);
        s = _mm_sub_epi32(wv, dd);
        s = _mm_max_epi32(_mm_min_epi32(s, _mm256_castsi256_si128(smax)), _mm256_castsi256_si128(smin));
        s = _mm_add_epi32(s, dg);
        s = _mm_max_epi32(_mm_min_epi32(s, _mm256_castsi256_si128(wmax)), _mm256_castsi256_si128(wmin));
        _mm_storeu_si128((__m128i *)(void *)(w + 8 * NBLK), s);
    }
    return 1;
}

