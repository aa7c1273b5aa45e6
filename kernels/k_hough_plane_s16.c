/* k_hough_plane_s16.c - Hough voting over pitch, roll and offset; see
 * k_hough_plane_s16.h for the parameter space and the fixed-point rules. */
#include "k_hough_plane_s16.h"

#include <math.h>
#include <string.h>

#if defined(__SSE2__) && !defined(K_HOUGH_NO_SIMD)   /* -DK_HOUGH_NO_SIMD: the plain-C path */
#include <emmintrin.h>
#define K_HOUGH_SSE2 1
#else
#define K_HOUGH_SSE2 0
#endif

/* Slope of bin i: -slope_max + (i + 1/2) * (2 slope_max / 64), in double.
 * Written as slope_max * (2 i + 1 - 64) / 64 so it is exactly antisymmetric
 * (a_{63-i} = -a_i). */
static double bin_slope(float slope_max, int i)
{
    return (double)slope_max * (double)(2 * i + 1 - K_HOUGH_BINS) / (double)K_HOUGH_BINS;
}

/* Unit normal of bin (i, j) in double. */
static void bin_normal(float slope_max, int i, int j, double n[3])
{
    double a = bin_slope(slope_max, i), b = bin_slope(slope_max, j);
    double inv = 1.0 / sqrt(1.0 + a * a + b * b);
    n[0] = -a * inv;
    n[1] = -b * inv;
    n[2] = inv;
}

static int table_ok(const k_hough_table_t *t)
{
    return t && t->off_range_mm >= (uint32_t)K_HOUGH_OFF_RANGE_MIN_MM &&
           t->off_range_mm <= (uint32_t)K_HOUGH_OFF_RANGE_MAX_MM;
}

lrv_status_t k_hough_table_init(k_hough_table_t *t, float slope_max,
                                int32_t off_min_mm, int32_t off_max_mm)
{
    int i, j, c;
    uint32_t u, range;
    if (!t)
        return LRV_ERR_ARG;
    t->off_range_mm = 0u;
    if (!(slope_max > 0.0f && slope_max <= K_HOUGH_SLOPE_MAX_LIMIT))   /* NaN too */
        return LRV_ERR_ARG;
    if (off_min_mm < -K_HOUGH_OFF_LIMIT_MM || off_max_mm > K_HOUGH_OFF_LIMIT_MM ||
        off_max_mm - off_min_mm < K_HOUGH_OFF_RANGE_MIN_MM ||
        off_max_mm - off_min_mm > K_HOUGH_OFF_RANGE_MAX_MM)
        return LRV_ERR_ARG;
    t->slope_max = slope_max;
    t->off_min_mm = off_min_mm;
    t->off_max_mm = off_max_mm;
    for (i = 0; i < K_HOUGH_BINS; i++)
        for (j = 0; j < K_HOUGH_BINS; j++) {
            double n[3];
            bin_normal(slope_max, i, j, n);
            for (c = 0; c < 3; c++)
                t->n_q1_14[i * K_HOUGH_BINS + j][c] = (int16_t)k_plane_round_d(n[c] * 16384.0);
        }
    range = (uint32_t)(off_max_mm - off_min_mm);
    for (u = 0; u < range; u++)
        t->off_bin[u] = (uint8_t)((u * (uint32_t)K_HOUGH_BINS) / range);   /* < 2^21: exact */
    for (; u <= (uint32_t)K_HOUGH_OFF_RANGE_MAX_MM; u++)
        t->off_bin[u] = (uint8_t)K_HOUGH_BINS;
    /* 8191 - off_min_mm * 2^14, |off_min_mm| <= 65535: formed in uint32_t */
    t->off_bias = 8191u - (uint32_t)off_min_mm * 16384u;
    t->off_range_mm = range;                /* last: marks the table usable */
    return LRV_OK;
}

/* Saturating uint16 tally add. */
static uint16_t add_sat_u16(uint16_t a, uint32_t b)
{
    uint32_t s = (uint32_t)a + b;
    return s > UINT16_MAX ? (uint16_t)UINT16_MAX : (uint16_t)s;
}

/* One block of points, rearranged for the offset loop: x, y pairs and z, 0
 * pairs (pmaddwd's layout; the plain-C loop reads the same arrays). */
typedef struct {
    _Alignas(16) int16_t xy[2 * K_HOUGH_BLOCK];
    _Alignas(16) int16_t z0[2 * K_HOUGH_BLOCK];
    _Alignas(16) uint16_t u[K_HOUGH_BLOCK];
} hough_block_t;

/* u[p] = min(offset_mm - off_min_mm, range) for the first n8 lanes of the
 * block, n8 a multiple of 8 (lanes past the real count hold the origin:
 * computed, never tallied), for the negated normal (nx, ny, nz), so v = -dot
 * is a plain dot product. */
static void block_offsets(hough_block_t *b, int n8, int32_t nx, int32_t ny, int32_t nz,
                          uint32_t bias, uint32_t range)
{
    int p;
#if K_HOUGH_SSE2
    const __m128i nxy = _mm_set1_epi32((int32_t)(((uint32_t)(uint16_t)ny << 16) | (uint16_t)nx));
    const __m128i nz0 = _mm_set1_epi32((int32_t)(uint16_t)nz);
    const __m128i cb = _mm_set1_epi32((int32_t)bias);
    const __m128i m1 = _mm_set1_epi32(-1);
    const __m128i lim = _mm_set1_epi16((int16_t)range);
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
#else
    for (p = 0; p < n8; p++) {
        int32_t v = nx * b->xy[2 * p] + ny * b->xy[2 * p + 1] + nz * b->z0[2 * p];
        uint32_t u = ((uint32_t)v + bias + (uint32_t)(v >= 0)) >> 14;
        b->u[p] = (uint16_t)(u < range ? u : range);
    }
#endif
}

lrv_status_t k_hough_vote_s16(const k_hough_table_t *t, const int16_t *xyz_mm, int n_points,
                              k_hough_votes_t *votes)
{
    hough_block_t b;
    uint16_t h[4][K_HOUGH_BINS + 1];
    int start;
    if (!table_ok(t) || !votes || n_points < 0 || (n_points > 0 && !xyz_mm))
        return LRV_ERR_ARG;
    for (start = 0; start < n_points; start += K_HOUGH_BLOCK) {
        int nb = n_points - start < K_HOUGH_BLOCK ? n_points - start : K_HOUGH_BLOCK;
        int nb4 = nb & ~3, n8 = (nb + 7) & ~7;
        int p, c, k;
        for (p = 0; p < n8; p++) {
            const int16_t *q = xyz_mm + 3 * (start + (p < nb ? p : 0));
            int on = p < nb;
            b.xy[2 * p] = on ? q[0] : 0;
            b.xy[2 * p + 1] = on ? q[1] : 0;
            b.z0[2 * p] = on ? q[2] : 0;
            b.z0[2 * p + 1] = 0;
        }
        for (c = 0; c < K_HOUGH_NORMALS; c++) {
            uint16_t *row = votes->v + (size_t)c * K_HOUGH_BINS;
            const uint8_t *bin = t->off_bin;
            memset(h, 0, sizeof h);
            block_offsets(&b, n8, -t->n_q1_14[c][0], -t->n_q1_14[c][1], -t->n_q1_14[c][2], t->off_bias,
                          t->off_range_mm);
            /* four histograms in turn: a run of equal bins does not stall on
             * its own store; slot 64 collects the points that cast no vote */
            for (p = 0; p < nb4; p += 4) {
                h[0][bin[b.u[p]]]++;
                h[1][bin[b.u[p + 1]]]++;
                h[2][bin[b.u[p + 2]]]++;
                h[3][bin[b.u[p + 3]]]++;
            }
            for (; p < nb; p++)
                h[0][bin[b.u[p]]]++;
            for (k = 0; k < K_HOUGH_BINS; k++)       /* branch-free: vectorises */
                row[k] = add_sat_u16(row[k], (uint32_t)h[0][k] + h[1][k] + h[2][k] + h[3][k]);
        }
    }
    return LRV_OK;
}

lrv_status_t k_hough_vote_s16_ref(const k_hough_table_t *t, const int16_t *xyz_mm, int n_points,
                                  k_hough_votes_t *votes)
{
    double range, nrm[3];
    int p, i, j;
    if (!table_ok(t) || !votes || n_points < 0 || (n_points > 0 && !xyz_mm))
        return LRV_ERR_ARG;
    range = (double)t->off_max_mm - (double)t->off_min_mm;
    for (i = 0; i < K_HOUGH_BINS; i++)
        for (j = 0; j < K_HOUGH_BINS; j++) {
            uint16_t *row = votes->v + (size_t)(i * K_HOUGH_BINS + j) * K_HOUGH_BINS;
            bin_normal(t->slope_max, i, j, nrm);
            for (p = 0; p < n_points; p++) {
                const int16_t *q = xyz_mm + 3 * p;
                double d = -(nrm[0] * q[0] + nrm[1] * q[1] + nrm[2] * q[2]);
                double f = (d - (double)t->off_min_mm) * (double)K_HOUGH_BINS / range;
                int k;
                if (!(f >= 0.0 && f < (double)K_HOUGH_BINS))
                    continue;
                k = (int)f;
                row[k] = add_sat_u16(row[k], 1u);
            }
        }
    return LRV_OK;
}

lrv_status_t k_hough_cell_plane(const k_hough_table_t *t, int i_pitch, int j_roll, int k_off,
                                k_plane_t *plane)
{
    double n[3], centre_mm;
    if (!table_ok(t) || !plane || i_pitch < 0 || i_pitch >= K_HOUGH_BINS || j_roll < 0 ||
        j_roll >= K_HOUGH_BINS || k_off < 0 || k_off >= K_HOUGH_BINS)
        return LRV_ERR_ARG;
    bin_normal(t->slope_max, i_pitch, j_roll, n);
    centre_mm = (double)t->off_min_mm +
                ((double)k_off + 0.5) * (double)t->off_range_mm / (double)K_HOUGH_BINS;
    plane->n[0] = (float)n[0];
    plane->n[1] = (float)n[1];
    plane->n[2] = (float)n[2];
    plane->d = (float)(centre_mm / 1000.0);
    return LRV_OK;
}

lrv_status_t k_hough_peak(const k_hough_table_t *t, const k_hough_votes_t *votes,
                          k_hough_peak_t *peak)
{
    uint32_t best_c = 0u, c, k;
    uint16_t best_v = 0u;
    const uint16_t *row;
    if (!table_ok(t) || !votes || !peak)
        return LRV_ERR_ARG;
    /* the first row whose maximum beats every earlier row's holds the first
     * cell of the global maximum; the row maxima vectorise */
    for (c = 0; c < (uint32_t)K_HOUGH_NORMALS; c++) {
        uint16_t m = 0u;
        row = votes->v + (size_t)c * K_HOUGH_BINS;
        for (k = 0; k < (uint32_t)K_HOUGH_BINS; k++)
            m = row[k] > m ? row[k] : m;
        if (m > best_v) {                        /* strict: the first maximum wins */
            best_v = m;
            best_c = c;
        }
    }
    row = votes->v + (size_t)best_c * K_HOUGH_BINS;
    for (k = 0; k + 1u < (uint32_t)K_HOUGH_BINS && row[k] != best_v; k++)
        ;
    peak->i_pitch = (int)(best_c / K_HOUGH_BINS);
    peak->j_roll = (int)(best_c % K_HOUGH_BINS);
    peak->k_off = (int)k;
    peak->votes = best_v;
    return k_hough_cell_plane(t, peak->i_pitch, peak->j_roll, peak->k_off, &peak->plane);
}
