/* k_yuv_u8.c - RGB to YUV planes; see k_yuv_u8.h. */
#include "k_yuv_u8.h"

#include <stddef.h>

#define HALF_Q14   (1 << 13)
#define OFFSET_Q14 (128 << 14)
#define BIAS_Q14   (256 << 14)    /* > 255 * 14369 - OFFSET_Q14: keeps the sums positive */

static lrv_status_t check_args(int width, int height, const uint8_t *rgb, const uint8_t *y, const uint8_t *u,
                               const uint8_t *v)
{
    if (!rgb || !y || !u || !v)
        return LRV_ERR_ARG;
    if (width < 1 || height < 1 || width > K_YUV_MAX_DIM || height > K_YUV_MAX_DIM)
        return LRV_ERR_SIZE;
    return LRV_OK;
}

static inline uint8_t chroma(int32_t diff, int32_t coef)
{
    /* diff * coef in [-255 * 14369, 255 * 14369]: the biased sum is in (0, 2^24) */
    int32_t s = diff * coef + OFFSET_Q14 + HALF_Q14 + BIAS_Q14;
    int32_t q = (int32_t)((uint32_t)s >> 14) - 256;
    return (uint8_t)(q < 0 ? 0 : q > 255 ? 255 : q);
}

lrv_status_t k_yuv_u8(int width, int height, const uint8_t *rgb, uint8_t *y, uint8_t *u, uint8_t *v)
{
    size_t i, n;
    lrv_status_t st = check_args(width, height, rgb, y, u, v);
    if (st != LRV_OK)
        return st;
    n = (size_t)width * (size_t)height;
    for (i = 0; i < n; i++) {
        const uint8_t *p = rgb + 3u * i;
        int32_t r = p[0], g = p[1], b = p[2];
        int32_t yy = (r * K_YUV_R2Y_Q1_14 + g * K_YUV_G2Y_Q1_14 + b * K_YUV_B2Y_Q1_14 + HALF_Q14) >> 14;   /* >= 0 */
        y[i] = (uint8_t)yy;
        u[i] = chroma(b - yy, K_YUV_B2U_Q1_14);
        v[i] = chroma(r - yy, K_YUV_R2V_Q1_14);
    }
    return LRV_OK;
}

static inline uint8_t round_clamp(double x)
{
    if (x <= 0.0)
        return 0;
    if (x >= 255.0)
        return 255;
    return (uint8_t)(x + 0.5);
}

lrv_status_t k_yuv_u8_ref(int width, int height, const uint8_t *rgb, uint8_t *y, uint8_t *u, uint8_t *v)
{
    size_t i, n;
    lrv_status_t st = check_args(width, height, rgb, y, u, v);
    if (st != LRV_OK)
        return st;
    n = (size_t)width * (size_t)height;
    for (i = 0; i < n; i++) {
        const uint8_t *p = rgb + 3u * i;
        double r = p[0], g = p[1], b = p[2];
        double yy = 0.299 * r + 0.587 * g + 0.114 * b;
        y[i] = round_clamp(yy);
        u[i] = round_clamp(0.492111 * (b - yy) + 128.0);
        v[i] = round_clamp(0.877283 * (r - yy) + 128.0);
    }
    return LRV_OK;
}
