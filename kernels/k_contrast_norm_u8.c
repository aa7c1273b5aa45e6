/* k_contrast_norm_u8.c - Y / (smooth 16x16 weighted mean + 1); see
 * k_contrast_norm_u8.h for formats, rounding and bounds. */
#include "k_contrast_norm_u8.h"

#include <math.h>
#include <string.h>

#include "k_gauss_q15.h"

#define N  K_CONTRAST_NORM_TAPS
#define A  K_CONTRAST_NORM_ANCHOR
#define HALF (N / 2)

lrv_status_t k_contrast_norm_params_init(k_contrast_norm_params_t *p, float sigma)
{
    if (!p || !isfinite(sigma) || !(sigma > 0.0f))
        return LRV_ERR_ARG;
    return k_gauss_taps_u16(N, sigma, p->taps);
}

size_t k_contrast_norm_u8_get_buffer_size(int width, int height)
{
    if (width < 1 || height < 1 || width > K_CONTRAST_NORM_MAX_DIM || height > K_CONTRAST_NORM_MAX_DIM)
        return 0;
    return K_CONTRAST_NORM_U8_BUFFER_SIZE(width, height);
}

static lrv_status_t check_common(const k_contrast_norm_params_t *p, int width, int height, const uint8_t *y,
                                 const void *out)
{
    uint32_t sum = 0;
    int i;
    if (!p || !y || !out)
        return LRV_ERR_ARG;
    if (width < 1 || height < 1 || width > K_CONTRAST_NORM_MAX_DIM || height > K_CONTRAST_NORM_MAX_DIM)
        return LRV_ERR_SIZE;
    for (i = 0; i < N; i++) {
        if (p->taps[i] != p->taps[N - 1 - i])
            return LRV_ERR_RANGE;
        sum += p->taps[i];
    }
    return sum == 32768u ? LRV_OK : LRV_ERR_RANGE;
}

static inline int clampi(int v, int n)
{
    return v < 0 ? 0 : v >= n ? n - 1 : v;
}

lrv_status_t k_contrast_norm_u8(const k_contrast_norm_params_t *p, int width, int height, const uint8_t *y,
                                void *scratch, size_t scratch_bytes, int16_t *out_q5_10)
{
    size_t stride;
    uint16_t *hp;
    uint32_t *acc;
    uint8_t *row;
    uint32_t t[HALF];
    int x, yy, i, j;
    lrv_status_t st = check_common(p, width, height, y, out_q5_10);
    if (st != LRV_OK)
        return st;
    if (!scratch || ((uintptr_t)scratch & 3u) != 0)
        return LRV_ERR_ARG;
    if (scratch_bytes < K_CONTRAST_NORM_U8_BUFFER_SIZE(width, height))
        return LRV_ERR_SIZE;
    stride = K_CONTRAST_NORM_STRIDE(width);
    hp = (uint16_t *)scratch;
    acc = (uint32_t *)(void *)(hp + stride * (size_t)height);
    row = (uint8_t *)(acc + stride);
    for (i = 0; i < HALF; i++)
        t[i] = p->taps[i];

    /* horizontal: row padded by replication, A before and N - 1 - A after */
    for (yy = 0; yy < height; yy++) {
        const uint8_t *in = y + (size_t)yy * (size_t)width;
        uint16_t *h = hp + (size_t)yy * stride;
        for (x = 0; x < A; x++)
            row[x] = in[0];
        memcpy(row + A, in, (size_t)width);
        for (x = 0; x < N - 1 - A; x++)
            row[A + width + x] = in[width - 1];
        for (x = 0; x < width; x++) {
            const uint8_t *r = row + x;     /* r[i] = in(clamp(x + i - A)) */
            uint32_t s = 0;
            for (i = 0; i < HALF; i++)
                s += t[i] * ((uint32_t)r[i] + (uint32_t)r[N - 1 - i]);
            h[x] = (uint16_t)((s + 64u) >> 7);
        }
    }
    /* vertical, then the division */
    for (yy = 0; yy < height; yy++) {
        const uint8_t *in = y + (size_t)yy * (size_t)width;
        int16_t *out = out_q5_10 + (size_t)yy * (size_t)width;
        for (x = 0; x < width; x++)
            acc[x] = 0;
        for (j = 0; j < N; j++) {
            const uint16_t *h = hp + (size_t)clampi(yy + j - A, height) * stride;
            uint32_t tj = p->taps[j];
            for (x = 0; x < width; x++)
                acc[x] += tj * h[x];
        }
        for (x = 0; x < width; x++) {
            uint32_t d = ((acc[x] + 1024u) >> 11) + 4096u;
            uint32_t q = (((uint32_t)in[x] << 22) + (d >> 1)) / d;
            out[x] = (int16_t)(q > 32767u ? 32767u : q);
        }
    }
    return LRV_OK;
}

lrv_status_t k_contrast_norm_u8_ref(const k_contrast_norm_params_t *p, int width, int height, const uint8_t *y,
                                 double *out)
{
    double w[N];
    int x, yy, i, j;
    lrv_status_t st = check_common(p, width, height, y, out);
    if (st != LRV_OK)
        return st;
    for (i = 0; i < N; i++)
        w[i] = (double)p->taps[i] / 32768.0;
    for (yy = 0; yy < height; yy++)
        for (x = 0; x < width; x++) {
            double s = 0.0;
            for (j = 0; j < N; j++) {
                const uint8_t *r = y + (size_t)clampi(yy + j - A, height) * (size_t)width;
                double hs = 0.0;
                for (i = 0; i < N; i++)
                    hs += w[i] * (double)r[clampi(x + i - A, width)];
                s += w[j] * hs;
            }
            out[(size_t)yy * (size_t)width + (size_t)x] = (double)y[(size_t)yy * (size_t)width + (size_t)x] / (s + 1.0);
        }
    return LRV_OK;
}
