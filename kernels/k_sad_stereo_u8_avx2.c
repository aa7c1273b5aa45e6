/* k_sad_stereo_u8_avx2.c - the AVX2 path of k_sad_stereo_u8's prefilter,
 * cost sweep and choice (k_sad_stereo_u8_internal.h): 16 disparities per
 * 256-bit register, u16 lanes, the same modulo-2^16 sums as the portable
 * C, so bit-identical.  The sweep and the choice are compiled once per
 * register count nd / 16 (1..8), so the window sums and the right view's
 * minima of a column stay in registers.  Built for x86 only, each function
 * with target("avx2"); the dispatcher runs it for ctx->path ==
 * LRV_PATH_AVX2, which k_ctx_init / k_ctx_set_path give only on a CPU with
 * AVX2. */
#include "k_sad_stereo_u8_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_X86
#error "k_sad_stereo_u8_avx2.c is built for x86 with SSE2 only (Makefile: FLIGHT_SRC)"
#endif
#include <immintrin.h>

#define TGT __attribute__((target("avx2")))
#define INL static inline __attribute__((always_inline)) TGT
#define LD(p) _mm256_load_si256((const __m256i *)(const void *)(p))
#define ST(p, v) _mm256_store_si256((__m256i *)(void *)(p), (v))

/* |l - r[0..15]| as 16 u16 lanes */
INL __m256i absdiff16(__m256i lv, const uint8_t *r)
{
    __m256i rv = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)(const void *)r));
    return _mm256_abs_epi16(_mm256_sub_epi16(lv, rv));
}

/* lanes moved up by one: [below[15], v[0..14]] */
INL __m256i shift_up1(__m256i v, __m256i below)
{
    return _mm256_alignr_epi8(v, _mm256_permute2x128_si256(v, below, 0x03), 14);
}

/* ---- prefilter ----------------------------------------------------------- */

TGT void k_sad_stereo_prefilter_avx2(const k_sad_stereo_prefilter_t *a)
{
    const uint8_t *u = a->above, *m = a->row, *v = a->below;
    const int w = a->w, cap = a->cap;
    const __m256i hi = _mm256_set1_epi16((short)cap), lo = _mm256_set1_epi16((short)-cap);
    const __m128i rev = _mm_setr_epi8(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
    int x;
    a->out[0] = a->out[w - 1] = (uint8_t)cap;
    for (x = 1; x + 16 <= w - 1; x += 16) {
#define LX(p) _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)(const void *)(p)))
        __m256i du = _mm256_sub_epi16(LX(u + x + 1), LX(u + x - 1));
        __m256i dm = _mm256_sub_epi16(LX(m + x + 1), LX(m + x - 1));
        __m256i dv = _mm256_sub_epi16(LX(v + x + 1), LX(v + x - 1));
#undef LX
        __m256i s = _mm256_add_epi16(_mm256_add_epi16(du, dv), _mm256_add_epi16(dm, dm));
        __m128i b;
        s = _mm256_add_epi16(_mm256_max_epi16(_mm256_min_epi16(s, hi), lo), hi);
        b = _mm_packus_epi16(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
        if (a->reversed)
            _mm_storeu_si128((__m128i *)(void *)(a->out + (w - 1 - x - 15)), _mm_shuffle_epi8(b, rev));
        else
            _mm_storeu_si128((__m128i *)(void *)(a->out + x), b);
    }
    k_sad_stereo_prefilter_tail(a, x);
}

/* ---- sweep ----------------------------------------------------------------- */

INL void col_update(const k_sad_stereo_sweep_t *a, int x, uint16_t *c)
{
    const int li8 = a->l_in[x], lo8 = a->l_out[x];
    const __m256i li = _mm256_set1_epi16((short)li8), lo = _mm256_set1_epi16((short)lo8);
    const uint8_t *ri = a->r_in + (a->w - 1 - x), *ro = a->r_out + (a->w - 1 - x);
    int j;
    for (j = 0; j < a->nd; j += 16)
        ST(c + j, _mm256_sub_epi16(_mm256_add_epi16(LD(c + j), absdiff16(li, ri + j)), absdiff16(lo, ro + j)));
    a->texcol[x] = (uint16_t)(a->texcol[x] + k_sad_stereo_tex_of(li8, a->cap) -
                              k_sad_stereo_tex_of(lo8, a->cap));
}

INL void sweep_nb(const k_sad_stereo_sweep_t *a, const int nb)
{
    const int nd = 16 * nb, r = a->r, cap = a->cap, w = a->w;
    uint16_t *col0 = a->col - (size_t)(nd - 2) * (size_t)nd;
    const __m256i ones = _mm256_set1_epi16(-1);
    __m256i S[8], RM[8];
    uint32_t t = 0;
    int x, j;
#pragma GCC unroll 8
    for (j = 0; j < nb; j++) {
        S[j] = _mm256_setzero_si256();
        RM[j] = ones;
    }
    for (x = nd - 1; x < a->x0 + r; x++) {
        uint16_t *c = col0 + (size_t)x * (size_t)nd;
        col_update(a, x, c);
#pragma GCC unroll 8
        for (j = 0; j < nb; j++)
            S[j] = _mm256_add_epi16(S[j], LD(c + 16 * j));
        t += a->texcol[x];
    }
    for (x = a->x0; x <= a->x1; x++) {
        const int xc = x + r, li8 = a->l_in[xc], lo8 = a->l_out[xc];
        uint16_t *cin = col0 + (size_t)xc * (size_t)nd;
        const uint16_t *cout = col0 + (size_t)(x - r - 1) * (size_t)nd;
        uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        const __m256i li = _mm256_set1_epi16((short)li8), lo = _mm256_set1_epi16((short)lo8);
        const uint8_t *ri = a->r_in + (w - 1 - xc), *ro = a->r_out + (w - 1 - xc);
        uint16_t tc;
#pragma GCC unroll 8
        for (j = 0; j < nb; j++) {
            __m256i c = _mm256_sub_epi16(_mm256_add_epi16(LD(cin + 16 * j), absdiff16(li, ri + 16 * j)),
                                         absdiff16(lo, ro + 16 * j));
            ST(cin + 16 * j, c);
            S[j] = _mm256_sub_epi16(_mm256_add_epi16(S[j], c), LD(cout + 16 * j));
            ST(s + 16 * j, S[j]);
        }
        tc = (uint16_t)(a->texcol[xc] + k_sad_stereo_tex_of(li8, cap) - k_sad_stereo_tex_of(lo8, cap));
        a->texcol[xc] = tc;
        t += tc;
        a->tex[x] = (uint16_t)t;
        t -= a->texcol[x - r];
        /* right view: lane d of RM holds xr = x - d; lane nd-1 leaves */
        a->rmin[x - nd] = (uint16_t)_mm256_extract_epi16(RM[nb - 1], 15);
#pragma GCC unroll 8
        for (j = nb - 1; j > 0; j--)
            RM[j] = _mm256_min_epu16(shift_up1(RM[j], RM[j - 1]), S[j]);
        RM[0] = _mm256_min_epu16(shift_up1(RM[0], ones), S[0]);
    }
#pragma GCC unroll 8
    for (j = 0; j < nb; j++)
        _mm256_storeu_si256((__m256i *)(void *)(a->rm + 16 + 16 * j), RM[j]);
    for (j = 0; j < nd; j++)
        a->rmin[a->x1 - j] = a->rm[16 + j];
}

TGT void k_sad_stereo_sweep_avx2(const k_sad_stereo_sweep_t *a)
{
    int x;
    if (!a->sad) {
        uint16_t *col0 = a->col - (size_t)(a->nd - 2) * (size_t)a->nd;
        for (x = a->nd - 1; x < a->w; x++)
            col_update(a, x, col0 + (size_t)x * (size_t)a->nd);
        return;
    }
    switch (a->nd / 16) {
    case 1: sweep_nb(a, 1); break;
    case 2: sweep_nb(a, 2); break;
    case 3: sweep_nb(a, 3); break;
    case 4: sweep_nb(a, 4); break;
    case 5: sweep_nb(a, 5); break;
    case 6: sweep_nb(a, 6); break;
    case 7: sweep_nb(a, 7); break;
    default: sweep_nb(a, 8); break;
    }
}

/* ---- choice ---------------------------------------------------------------- */

INL void select_nb(const k_sad_stereo_select_t *a, const int nb)
{
    const int nd = 16 * nb;
    const __m256i lane = _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const __m256i zero = _mm256_setzero_si256();
    int x, j;
    for (x = a->x0; x <= a->x1; x++) {
        const uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        __m256i m, bv;
        __m128i h;
        uint64_t w0 = 0, w1 = 0;
        uint32_t best;
        int bd;
        if (a->tex[x] < a->tex_thr) {
            a->dsel[x] = -1;
            continue;
        }
        m = LD(s);
#pragma GCC unroll 8
        for (j = 1; j < nb; j++)
            m = _mm256_min_epu16(m, LD(s + 16 * j));
        h = _mm_min_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
        best = (uint32_t)_mm_cvtsi128_si32(_mm_minpos_epu16(h)) & 0xffffu;
        bv = _mm256_set1_epi16((short)best);
        /* first lane equal to the minimum: one bit per lane, in order */
#pragma GCC unroll 4
        for (j = 0; j < nb; j += 2) {
            __m256i e0 = _mm256_cmpeq_epi16(LD(s + 16 * j), bv);
            __m256i e1 = j + 1 < nb ? _mm256_cmpeq_epi16(LD(s + 16 * j + 16), bv) : zero;
            uint64_t mm = (uint32_t)_mm256_movemask_epi8(
                _mm256_permute4x64_epi64(_mm256_packs_epi16(e0, e1), 0xd8));
            if (j < 4) w0 |= mm << (16 * j);
            else w1 |= mm << (16 * (j - 4));
        }
        bd = w0 ? __builtin_ctzll(w0) : 64 + __builtin_ctzll(w1);
        if (a->uniq_pct >= 0) {
            uint32_t thr = best * (uint32_t)(100 + a->uniq_pct) / 100u;
            const __m256i tv = _mm256_set1_epi16((short)(thr > 0xffffu ? 0xffffu : thr));
            const __m256i dlo = _mm256_set1_epi16((short)(bd - 1)), dhi = _mm256_set1_epi16((short)(bd + 1));
            __m256i bad = zero;
#pragma GCC unroll 8
            for (j = 0; j < nb; j++) {
                __m256i d = _mm256_add_epi16(lane, _mm256_set1_epi16((short)(16 * j)));
                __m256i le = _mm256_cmpeq_epi16(_mm256_subs_epu16(LD(s + 16 * j), tv), zero);
                __m256i far = _mm256_or_si256(_mm256_cmpgt_epi16(dlo, d), _mm256_cmpgt_epi16(d, dhi));
                bad = _mm256_or_si256(bad, _mm256_and_si256(le, far));
            }
            bd = _mm256_testz_si256(bad, bad) ? bd : -1;
        }
        a->dsel[x] = (int16_t)bd;
    }
}

TGT void k_sad_stereo_select_avx2(const k_sad_stereo_select_t *a)
{
    switch (a->nd / 16) {
    case 1: select_nb(a, 1); break;
    case 2: select_nb(a, 2); break;
    case 3: select_nb(a, 3); break;
    case 4: select_nb(a, 4); break;
    case 5: select_nb(a, 5); break;
    case 6: select_nb(a, 6); break;
    case 7: select_nb(a, 7); break;
    default: select_nb(a, 8); break;
    }
}

