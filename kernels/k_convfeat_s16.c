/* k_convfeat_s16.c - convolutional feature extractor over a pyramid row;
 * see k_convfeat_s16.h for the network, formats and rounding.  The
 * argument checks, the portable C path and the run-time choice of a SIMD
 * path (k_convfeat_s16_{sse2,avx2,neon}.c, k_convfeat_s16_paths.h), and the
 * float twin. */
#include "k_convfeat_s16.h"
#include "k_convfeat_s16_paths.h"

#include "lrv_fixed.h"
#include "lrv_simd.h"

/* Built by a deterministic search: per group (Y maps 0-7 / 50 outputs of 4;
 * U maps 8-13 / 16 of 3 then 9 of 4; V maps 14-19 / 15 of 3 then 10 of 4)
 * distinct input sets, equal use of every map (within one for V), then as
 * even a count of outputs per pair of maps as found; sets sorted by size,
 * then lexicographically.  tests/test_convfeat.c checks every property the
 * header states. */
const uint16_t k_convfeat_table[K_CONVFEAT_KERNELS2][2] = {
    { 0,  0}, { 1,  0}, { 2,  0}, { 3,  0},
    { 0,  1}, { 1,  1}, { 2,  1}, { 4,  1},
    { 0,  2}, { 1,  2}, { 2,  2}, { 5,  2},
    { 0,  3}, { 1,  3}, { 2,  3}, { 6,  3},
    { 0,  4}, { 1,  4}, { 3,  4}, { 4,  4},
    { 0,  5}, { 1,  5}, { 3,  5}, { 5,  5},
    { 0,  6}, { 1,  6}, { 3,  6}, { 7,  6},
    { 0,  7}, { 1,  7}, { 4,  7}, { 5,  7},
    { 0,  8}, { 1,  8}, { 4,  8}, { 6,  8},
    { 0,  9}, { 1,  9}, { 5,  9}, { 7,  9},
    { 0, 10}, { 1, 10}, { 6, 10}, { 7, 10},
    { 0, 11}, { 2, 11}, { 3, 11}, { 6, 11},
    { 0, 12}, { 2, 12}, { 3, 12}, { 7, 12},
    { 0, 13}, { 2, 13}, { 4, 13}, { 5, 13},
    { 0, 14}, { 2, 14}, { 4, 14}, { 7, 14},
    { 0, 15}, { 2, 15}, { 5, 15}, { 6, 15},
    { 0, 16}, { 2, 16}, { 6, 16}, { 7, 16},
    { 0, 17}, { 3, 17}, { 4, 17}, { 5, 17},
    { 0, 18}, { 3, 18}, { 4, 18}, { 6, 18},
    { 0, 19}, { 3, 19}, { 4, 19}, { 7, 19},
    { 0, 20}, { 3, 20}, { 5, 20}, { 6, 20},
    { 0, 21}, { 3, 21}, { 6, 21}, { 7, 21},
    { 0, 22}, { 4, 22}, { 5, 22}, { 6, 22},
    { 0, 23}, { 4, 23}, { 5, 23}, { 7, 23},
    { 0, 24}, { 5, 24}, { 6, 24}, { 7, 24},
    { 1, 25}, { 2, 25}, { 3, 25}, { 4, 25},
    { 1, 26}, { 2, 26}, { 3, 26}, { 5, 26},
    { 1, 27}, { 2, 27}, { 3, 27}, { 7, 27},
    { 1, 28}, { 2, 28}, { 4, 28}, { 5, 28},
    { 1, 29}, { 2, 29}, { 4, 29}, { 6, 29},
    { 1, 30}, { 2, 30}, { 5, 30}, { 7, 30},
    { 1, 31}, { 2, 31}, { 6, 31}, { 7, 31},
    { 1, 32}, { 3, 32}, { 4, 32}, { 6, 32},
    { 1, 33}, { 3, 33}, { 4, 33}, { 7, 33},
    { 1, 34}, { 3, 34}, { 5, 34}, { 6, 34},
    { 1, 35}, { 3, 35}, { 6, 35}, { 7, 35},
    { 1, 36}, { 4, 36}, { 5, 36}, { 7, 36},
    { 1, 37}, { 4, 37}, { 6, 37}, { 7, 37},
    { 1, 38}, { 5, 38}, { 6, 38}, { 7, 38},
    { 2, 39}, { 3, 39}, { 4, 39}, { 6, 39},
    { 2, 40}, { 3, 40}, { 4, 40}, { 7, 40},
    { 2, 41}, { 3, 41}, { 5, 41}, { 6, 41},
    { 2, 42}, { 3, 42}, { 5, 42}, { 7, 42},
    { 2, 43}, { 4, 43}, { 5, 43}, { 6, 43},
    { 2, 44}, { 4, 44}, { 5, 44}, { 7, 44},
    { 2, 45}, { 4, 45}, { 6, 45}, { 7, 45},
    { 2, 46}, { 5, 46}, { 6, 46}, { 7, 46},
    { 3, 47}, { 4, 47}, { 5, 47}, { 6, 47},
    { 3, 48}, { 4, 48}, { 5, 48}, { 7, 48},
    { 3, 49}, { 5, 49}, { 6, 49}, { 7, 49},
    { 8, 50}, { 9, 50}, {10, 50},
    { 8, 51}, { 9, 51}, {11, 51},
    { 8, 52}, { 9, 52}, {12, 52},
    { 8, 53}, {10, 53}, {11, 53},
    { 8, 54}, {10, 54}, {12, 54},
    { 8, 55}, {10, 55}, {13, 55},
    { 8, 56}, {11, 56}, {12, 56},
    { 8, 57}, {12, 57}, {13, 57},
    { 9, 58}, {10, 58}, {12, 58},
    { 9, 59}, {10, 59}, {13, 59},
    { 9, 60}, {11, 60}, {12, 60},
    { 9, 61}, {11, 61}, {13, 61},
    { 9, 62}, {12, 62}, {13, 62},
    {10, 63}, {11, 63}, {12, 63},
    {10, 64}, {11, 64}, {13, 64},
    {11, 65}, {12, 65}, {13, 65},
    { 8, 66}, { 9, 66}, {10, 66}, {11, 66},
    { 8, 67}, { 9, 67}, {10, 67}, {13, 67},
    { 8, 68}, { 9, 68}, {11, 68}, {13, 68},
    { 8, 69}, { 9, 69}, {12, 69}, {13, 69},
    { 8, 70}, {10, 70}, {12, 70}, {13, 70},
    { 8, 71}, {11, 71}, {12, 71}, {13, 71},
    { 9, 72}, {10, 72}, {11, 72}, {12, 72},
    { 9, 73}, {10, 73}, {11, 73}, {13, 73},
    {10, 74}, {11, 74}, {12, 74}, {13, 74},
    {14, 75}, {15, 75}, {16, 75},
    {14, 76}, {15, 76}, {17, 76},
    {14, 77}, {15, 77}, {18, 77},
    {14, 78}, {15, 78}, {19, 78},
    {14, 79}, {16, 79}, {17, 79},
    {14, 80}, {16, 80}, {19, 80},
    {14, 81}, {17, 81}, {18, 81},
    {14, 82}, {17, 82}, {19, 82},
    {14, 83}, {18, 83}, {19, 83},
    {15, 84}, {16, 84}, {17, 84},
    {15, 85}, {16, 85}, {18, 85},
    {15, 86}, {17, 86}, {19, 86},
    {15, 87}, {18, 87}, {19, 87},
    {16, 88}, {17, 88}, {18, 88},
    {16, 89}, {18, 89}, {19, 89},
    {14, 90}, {15, 90}, {16, 90}, {18, 90},
    {14, 91}, {15, 91}, {16, 91}, {19, 91},
    {14, 92}, {15, 92}, {17, 92}, {18, 92},
    {14, 93}, {16, 93}, {17, 93}, {19, 93},
    {14, 94}, {16, 94}, {18, 94}, {19, 94},
    {14, 95}, {17, 95}, {18, 95}, {19, 95},
    {15, 96}, {16, 96}, {17, 96}, {18, 96},
    {15, 97}, {16, 97}, {17, 97}, {19, 97},
    {15, 98}, {17, 98}, {18, 98}, {19, 98},
    {16, 99}, {17, 99}, {18, 99}, {19, 99},
};

#define BLK 16                        /* output columns per vectorised block */

typedef int8_t k1_t[K_CONVFEAT_K1_H][K_CONVFEAT_K1_W];
typedef int8_t k2_t[K_CONVFEAT_K2_H][K_CONVFEAT_K2_W];

/* Q1.14 from an accumulator: round ties away from zero, then hardtanh, the
 * clamp to [-1, 1]. */
static int16_t requant(int32_t acc, int shift)
{
    int32_t v = lrv_rshift_round_s32(acc, shift);
    return (int16_t)(v > K_CONVFEAT_ONE ? K_CONVFEAT_ONE : v < -K_CONVFEAT_ONE ? -K_CONVFEAT_ONE : v);
}

static int32_t max4(const int32_t *a)
{
    int32_t m01 = a[0] > a[1] ? a[0] : a[1], m23 = a[2] > a[3] ? a[2] : a[3];
    return m01 > m23 ? m01 : m23;
}

/* Layer 1 of one map and output row over layer-1 columns x0 .. x0 + 15,
 * pooled to 4 columns.  src: the map's input plane at row r, column x0. */
static void l1_block(const k1_t k, int32_t bias, int shift, const int16_t *restrict src, int row_w,
                     int16_t *restrict pooled)
{
    int32_t a[BLK];
    int i, l;
    for (l = 0; l < BLK; l++)
        a[l] = bias;
    for (i = 0; i < K_CONVFEAT_K1_H; i++) {
        const int16_t *restrict s = src + (size_t)i * (size_t)row_w;
        const int16_t k0 = k[i][0], k1 = k[i][1], k2 = k[i][2], k3 = k[i][3], k4 = k[i][4], k5 = k[i][5];
        for (l = 0; l < BLK; l++)
            a[l] += k0 * s[l] + k1 * s[l + 1] + k2 * s[l + 2] + k3 * s[l + 3] + k4 * s[l + 4]
                  + k5 * s[l + 5];
    }
    for (l = 0; l < BLK / K_CONVFEAT_POOL; l++)
        pooled[l] = requant(max4(a + K_CONVFEAT_POOL * l), shift);
}

/* The same arithmetic for n (a multiple of 4, < 16) columns. */
static void l1_tail(const k1_t k, int32_t bias, int shift, const int16_t *src, int row_w, int n,
                    int16_t *pooled)
{
    int32_t a[BLK];
    int i, j, l;
    for (l = 0; l < n; l++) {
        int32_t acc = bias;
        for (i = 0; i < K_CONVFEAT_K1_H; i++)
            for (j = 0; j < K_CONVFEAT_K1_W; j++)
                acc += k[i][j] * src[(size_t)i * (size_t)row_w + (size_t)(l + j)];
        a[l] = acc;
    }
    for (l = 0; l < n / K_CONVFEAT_POOL; l++)
        pooled[l] = requant(max4(a + K_CONVFEAT_POOL * l), shift);
}

/* Layer 2 of output o (kernels t0 .. t1 - 1) over feature columns
 * c0 .. c0 + 15. */
static void l2_block(const k_convfeat_weights_t *w, int o, int t0, int t1, const int16_t *pooled,
                     int pw, int c0, int16_t *restrict features)
{
    int32_t a[BLK];
    int t, i, l;
    for (l = 0; l < BLK; l++)
        a[l] = w->b2[o];
    for (t = t0; t < t1; t++) {
        const int16_t *plane = pooled + (size_t)k_convfeat_table[t][0] * K_CONVFEAT_L1_H * (size_t)pw;
        for (i = 0; i < K_CONVFEAT_K2_H; i++) {
            const int16_t *restrict s = plane + (size_t)i * (size_t)pw + (size_t)c0;
            const int8_t *kr = w->w2[t][i];
            const int16_t k0 = kr[0], k1 = kr[1], k2 = kr[2], k3 = kr[3], k4 = kr[4];
            for (l = 0; l < BLK; l++)
                a[l] += k0 * s[l] + k1 * s[l + 1] + k2 * s[l + 2] + k3 * s[l + 3] + k4 * s[l + 4];
        }
    }
    for (l = 0; l < BLK; l++)
        features[(size_t)(c0 + l) * K_CONVFEAT_FEATURES + (size_t)o] = requant(a[l], w->w2_frac);
}

static void l2_tail(const k_convfeat_weights_t *w, int o, int t0, int t1, const int16_t *pooled,
                    int pw, int c0, int n, int16_t *features)
{
    int t, i, j, l;
    for (l = 0; l < n; l++) {
        int32_t acc = w->b2[o];
        for (t = t0; t < t1; t++) {
            const int16_t *plane = pooled + (size_t)k_convfeat_table[t][0] * K_CONVFEAT_L1_H * (size_t)pw;
            for (i = 0; i < K_CONVFEAT_K2_H; i++)
                for (j = 0; j < K_CONVFEAT_K2_W; j++)
                    acc += w->w2[t][i][j] * plane[(size_t)i * (size_t)pw + (size_t)(c0 + l + j)];
        }
        features[(size_t)(c0 + l) * K_CONVFEAT_FEATURES + (size_t)o] = requant(acc, w->w2_frac);
    }
}

size_t k_convfeat_s16_get_buffer_size(int row_w)
{
    if (row_w < K_CONVFEAT_WIN_W || row_w > K_CONVFEAT_MAX_W)
        return 0;
    return K_CONVFEAT_S16_BUFFER_SIZE(row_w);
}

static int bias_ok(int32_t b)
{
    return b >= -K_CONVFEAT_BIAS_MAX && b <= K_CONVFEAT_BIAS_MAX;
}

void k_convfeat_out_runs(int first[K_CONVFEAT_FEATURES + 1])
{
    int o, t = 0;
    for (o = 0; o < K_CONVFEAT_FEATURES; o++) {
        first[o] = t;
        while (t < K_CONVFEAT_KERNELS2 && k_convfeat_table[t][1] == o)
            t++;
    }
    first[K_CONVFEAT_FEATURES] = t;
}

void k_convfeat_layer1_portable(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv, int16_t *pooled)
{
    const int pw = K_CONVFEAT_POOLED_W(row_w);
    const int nl1 = K_CONVFEAT_POOL * pw;       /* layer-1 columns that reach a pool */
    const int nblk1 = nl1 - nl1 % BLK;
    int m, r, x;
    /* pooled[m][r][p] */
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        const int16_t *plane = yuv + (size_t)K_CONVFEAT_MAP_CHANNEL(m) * K_CONVFEAT_IN_H * (size_t)row_w;
        for (r = 0; r < K_CONVFEAT_L1_H; r++) {
            const int16_t *src = plane + (size_t)r * (size_t)row_w;
            int16_t *dst = pooled + ((size_t)m * K_CONVFEAT_L1_H + (size_t)r) * (size_t)pw;
            for (x = 0; x < nblk1; x += BLK)
                l1_block(w->w1[m], w->b1[m], w->w1_frac - 4, src + x, row_w, dst + x / K_CONVFEAT_POOL);
            if (nblk1 < nl1)
                l1_tail(w->w1[m], w->b1[m], w->w1_frac - 4, src + nblk1, row_w, nl1 - nblk1,
                        dst + nblk1 / K_CONVFEAT_POOL);
        }
    }
}

void k_convfeat_layer2_portable(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                                int16_t *features)
{
    int o, t0;
    /* The table is sorted by output, so each output's kernels are the run
     * t0 .. t1 - 1. */
    for (o = 0, t0 = 0; o < K_CONVFEAT_FEATURES; o++) {
        int t1 = t0, c;
        while (t1 < K_CONVFEAT_KERNELS2 && k_convfeat_table[t1][1] == o)
            t1++;
        for (c = 0; c + BLK <= n; c += BLK)
            l2_block(w, o, t0, t1, pooled, pw, c, features);
        if (c < n)
            l2_tail(w, o, t0, t1, pooled, pw, c, n - c, features);
        t0 = t1;
    }
}

/* ---- paths ------------------------------------------------------------------ */


int k_convfeat_path_available(k_convfeat_path_t path)
{
    switch (path) {
    case K_CONVFEAT_PATH_AUTO:
    case K_CONVFEAT_PATH_PORTABLE:
        return 1;
    case K_CONVFEAT_PATH_SSE2:
        return lrv_path_offered(LRV_PATH_SSE2);
    case K_CONVFEAT_PATH_AVX2:
        return lrv_path_offered(LRV_PATH_AVX2);
    case K_CONVFEAT_PATH_NEON:
        return lrv_path_offered(LRV_PATH_NEON);
    default:
        return 0;
    }
}

k_convfeat_path_t k_convfeat_path_auto(void)
{
    if (k_convfeat_path_available(K_CONVFEAT_PATH_AVX2)) return K_CONVFEAT_PATH_AVX2;
    if (k_convfeat_path_available(K_CONVFEAT_PATH_SSE2)) return K_CONVFEAT_PATH_SSE2;
    if (k_convfeat_path_available(K_CONVFEAT_PATH_NEON)) return K_CONVFEAT_PATH_NEON;
    return K_CONVFEAT_PATH_PORTABLE;
}

lrv_status_t k_convfeat_s16_path(k_convfeat_path_t path, const k_convfeat_weights_t *w, int row_w,
                                 const int16_t *yuv, void *scratch, size_t scratch_bytes, int16_t *features,
                                 int *n_out)
{
    int16_t *pooled = scratch;
    int pw, n, m, o;
    if (n_out)
        *n_out = 0;
    if (path < K_CONVFEAT_PATH_AUTO || path >= K_CONVFEAT_PATH_COUNT || !k_convfeat_path_available(path))
        return LRV_ERR_STATE;
    if (!w || !yuv || !scratch || !features || !n_out || ((uintptr_t)scratch & 1u))
        return LRV_ERR_ARG;
    if (row_w < K_CONVFEAT_WIN_W || row_w > K_CONVFEAT_MAX_W
        || scratch_bytes < k_convfeat_s16_get_buffer_size(row_w))
        return LRV_ERR_SIZE;
    if (w->w1_frac < 4 || w->w1_frac > 15 || w->w2_frac < 0 || w->w2_frac > 15)
        return LRV_ERR_RANGE;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++)
        if (!bias_ok(w->b1[m]))
            return LRV_ERR_RANGE;
    for (o = 0; o < K_CONVFEAT_FEATURES; o++)
        if (!bias_ok(w->b2[o]))
            return LRV_ERR_RANGE;
    if (path == K_CONVFEAT_PATH_AUTO)
        path = k_convfeat_path_auto();

    pw = K_CONVFEAT_POOLED_W(row_w);
    n = K_CONVFEAT_N_OUT(row_w);
    switch (path) {
#if LRV_BUILD_X86
    case K_CONVFEAT_PATH_SSE2:
        k_convfeat_layer1_sse2(w, row_w, yuv, pooled);
        k_convfeat_layer2_sse2(w, pw, n, pooled, features);
        break;
    case K_CONVFEAT_PATH_AVX2:
        k_convfeat_layer1_avx2(w, row_w, yuv, pooled);
        k_convfeat_layer2_avx2(w, pw, n, pooled, features);
        break;
#endif
#if LRV_BUILD_NEON
    case K_CONVFEAT_PATH_NEON:
        k_convfeat_layer1_neon(w, row_w, yuv, pooled);
        k_convfeat_layer2_neon(w, pw, n, pooled, features);
        break;
#endif
    default:
        k_convfeat_layer1_portable(w, row_w, yuv, pooled);
        k_convfeat_layer2_portable(w, pw, n, pooled, features);
        break;
    }
    *n_out = n;
    return LRV_OK;
}

lrv_status_t k_convfeat_s16(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv,
                            void *scratch, size_t scratch_bytes, int16_t *features, int *n_out)
{
    return k_convfeat_s16_path(K_CONVFEAT_PATH_AUTO, w, row_w, yuv, scratch, scratch_bytes, features, n_out);
}

static double hardtanh(double a)
{
    return a > 1.0 ? 1.0 : a < -1.0 ? -1.0 : a;
}

lrv_status_t k_convfeat_s16_ref(const k_convfeat_weights_ref_t *w, int row_w, const float *yuv,
                            float *features, int *n_out)
{
    double pooled[K_CONVFEAT_MAPS1][K_CONVFEAT_L1_H][K_CONVFEAT_WIN_W / K_CONVFEAT_POOL - 1];
    int n, k;
    if (n_out)
        *n_out = 0;
    if (!w || !yuv || !features || !n_out)
        return LRV_ERR_ARG;
    if (row_w < K_CONVFEAT_WIN_W || row_w > K_CONVFEAT_MAX_W)
        return LRV_ERR_SIZE;
    n = K_CONVFEAT_N_OUT(row_w);
    for (k = 0; k < n; k++) {
        int x0 = K_CONVFEAT_STEP * k, m, r, p, q, i, j, o, t;
        for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
            const float *plane = yuv + (size_t)K_CONVFEAT_MAP_CHANNEL(m) * K_CONVFEAT_IN_H * (size_t)row_w;
            for (r = 0; r < K_CONVFEAT_L1_H; r++)
                for (p = 0; p < K_CONVFEAT_WIN_W / K_CONVFEAT_POOL - 1; p++) {
                    double mx = -2.0;
                    for (q = 0; q < K_CONVFEAT_POOL; q++) {
                        int x = x0 + K_CONVFEAT_POOL * p + q;
                        double a = w->b1[m];
                        for (i = 0; i < K_CONVFEAT_K1_H; i++)
                            for (j = 0; j < K_CONVFEAT_K1_W; j++)
                                a += (double)w->w1[m][i][j]
                                   * plane[(size_t)(r + i) * (size_t)row_w + (size_t)(x + j)];
                        a = hardtanh(a);
                        mx = a > mx ? a : mx;
                    }
                    pooled[m][r][p] = mx;
                }
        }
        for (o = 0, t = 0; o < K_CONVFEAT_FEATURES; o++) {
            double a = w->b2[o];
            for (; t < K_CONVFEAT_KERNELS2 && k_convfeat_table[t][1] == o; t++)
                for (i = 0; i < K_CONVFEAT_K2_H; i++)
                    for (j = 0; j < K_CONVFEAT_K2_W; j++)
                        a += (double)w->w2[t][i][j] * pooled[k_convfeat_table[t][0]][i][j];
            features[(size_t)k * K_CONVFEAT_FEATURES + (size_t)o] = (float)hardtanh(a);
        }
    }
    *n_out = n;
    return LRV_OK;
}
