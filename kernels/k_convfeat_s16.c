/* k_convfeat_s16.c - the convolutional feature extractor over a pyramid
 * row (k_convfeat_s16.h): the connection table, the argument checks and the
 * dispatch on ctx->path to the stepped functions of one path
 * (k_convfeat_s16_internal.h).  The float twin is k_convfeat_s16_ref.c. */
#include "k_convfeat_s16.h"

#include "k_convfeat_s16_internal.h"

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

size_t k_convfeat_s16_get_buffer_size(k_dims_t dims)
{
    if (dims.w < K_CONVFEAT_WIN_W || dims.w > K_CONVFEAT_MAX_W || dims.h != K_CONVFEAT_IN_H)
        return 0;
    return K_CONVFEAT_S16_BUFFER_SIZE(dims.w);
}

static int bias_ok(int32_t b)
{
    return b >= -K_CONVFEAT_BIAS_MAX && b <= K_CONVFEAT_BIAS_MAX;
}

/* The weights' RANGE checks: fractions and biases. */
static lrv_status_t check_weights(const k_convfeat_weights_t *w)
{
    int m, o;
    if (w->w1_frac < 4 || w->w1_frac > 15 || w->w2_frac < 0 || w->w2_frac > 15)
        return LRV_ERR_RANGE;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++)
        if (!bias_ok(w->b1[m]))
            return LRV_ERR_RANGE;
    for (o = 0; o < K_CONVFEAT_FEATURES; o++)
        if (!bias_ok(w->b2[o]))
            return LRV_ERR_RANGE;
    return LRV_OK;
}

/* Layers 1 and 2 on the best path not above path: AVX2 > SSE2 > portable on
 * x86, NEON > portable on aarch64. */
static void run_path(lrv_path_t path, const k_convfeat_weights_t *w, int row_w, const int16_t *yuv,
                     int16_t *pooled, int16_t *feat)
{
    const int pw = K_CONVFEAT_POOLED_W(row_w), n = K_CONVFEAT_N_OUT(row_w);
    switch (path) {
#if LRV_BUILD_X86
    case LRV_PATH_AVX2:
        k_convfeat_layer1_avx2(w, row_w, yuv, pooled);
        k_convfeat_layer2_avx2(w, pw, n, pooled, feat);
        break;
    case LRV_PATH_SSE2:
        k_convfeat_layer1_sse2(w, row_w, yuv, pooled);
        k_convfeat_layer2_sse2(w, pw, n, pooled, feat);
        break;
#endif
#if LRV_BUILD_NEON
    case LRV_PATH_NEON:
        k_convfeat_layer1_neon(w, row_w, yuv, pooled);
        k_convfeat_layer2_neon(w, pw, n, pooled, feat);
        break;
#endif
    default:
        k_convfeat_layer1_portable(w, row_w, yuv, pooled);
        k_convfeat_layer2_portable(w, pw, n, pooled, feat);
        break;
    }
}

lrv_status_t k_convfeat_s16(const k_ctx_t *ctx, const k_convfeat_weights_t *w, k_dims_t dims,
                            const int16_t *yuv_q5_10, int16_t *feat_q1_14, int32_t *n_out)
{
    lrv_status_t st;
    if (!ctx || !w || !yuv_q5_10 || !feat_q1_14 || !n_out)
        return LRV_ERR_ARG;
    if (k_convfeat_s16_get_buffer_size(dims) == 0)
        return LRV_ERR_SIZE;
    st = k_ctx_check(ctx, k_convfeat_s16_get_buffer_size(dims), sizeof(int16_t));
    if (st != LRV_OK)
        return st;
    st = check_weights(w);
    if (st != LRV_OK)
        return st;
    run_path(ctx->path, w, dims.w, yuv_q5_10, (int16_t *)ctx->buf, feat_q1_14);
    *n_out = K_CONVFEAT_N_OUT(dims.w);
    return LRV_OK;
}
