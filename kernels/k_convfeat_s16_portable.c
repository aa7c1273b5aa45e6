/* k_convfeat_s16_portable.c - the portable C path of k_convfeat_s16 (see
 * k_convfeat_s16_internal.h): layer 1 with pooling, and layer 2, in blocks
 * of 16 output columns that gcc vectorises, with scalar tails.  The formats,
 * bounds and rounding are k_convfeat_s16.h's. */
#include "k_convfeat_s16_internal.h"

#include "lrv_fixed.h"

#define BLK 16                        /* output columns per vectorised block */

typedef int8_t k1_t[K_CONVFEAT_K1_H][K_CONVFEAT_K1_W];
typedef int8_t k2_t[K_CONVFEAT_K2_H][K_CONVFEAT_K2_W];

/* Q1.14 from an accumulator: rounded ties away from zero
 * (lrv_rshift_round_s32; shift 0..15, |acc| < 2^31), then hardtanh, the
 * activation's clamp to [-1, 1] (lrv_clamp_s32). */
static int16_t requant(int32_t acc, int shift)
{
    return (int16_t)lrv_clamp_s32(lrv_rshift_round_s32(acc, shift), -K_CONVFEAT_ONE, K_CONVFEAT_ONE);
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
