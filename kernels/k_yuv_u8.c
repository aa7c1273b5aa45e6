/* k_yuv_u8.c - RGB to YUV planes; see k_yuv_u8.h. */
#include "k_yuv_u8.h"

#include <stddef.h>

#include "lrv_fixed.h"

#define OFFSET_Q14 (128 << 14)
#define BIAS_Q14   (256 << 14)    /* > 255 * 14369 - OFFSET_Q14: keeps the sums non-negative */

static lrv_status_t check_args(k_dims_t dims, const uint8_t *rgb, const uint8_t *y, const uint8_t *u,
                               const uint8_t *v)
{
    if (!rgb || !y || !u || !v)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_YUV_MAX_DIM))
        return LRV_ERR_SIZE;
    return LRV_OK;
}

static inline uint8_t chroma(int32_t diff, int32_t coef)
{
    /* diff * coef in [-255 * 14369, 255 * 14369]: the biased sum is in
     * (0, 2^24), within the bounded rounding's domain */
    uint32_t s = (uint32_t)(diff * coef + OFFSET_Q14 + BIAS_Q14);
    return lrv_sat_s32_to_u8((int32_t)lrv_rshift_round_u32_bounded(s, 14) - 256);
}

lrv_status_t k_yuv_u8(k_dims_t dims, const uint8_t *rgb, uint8_t *y, uint8_t *u, uint8_t *v)
{
    size_t i, n;
    lrv_status_t st = check_args(dims, rgb, y, u, v);
    if (st != LRV_OK)
        return st;
    n = (size_t)dims.w * (size_t)dims.h;
    for (i = 0; i < n; i++) {
        const uint8_t *p = rgb + 3u * i;
        int32_t r = p[0], g = p[1], b = p[2];
        /* the sum is in 0..255 * 2^14 */
        int32_t yy = (int32_t)lrv_rshift_round_u32_bounded(
            (uint32_t)(r * K_YUV_R2Y_Q1_14 + g * K_YUV_G2Y_Q1_14 + b * K_YUV_B2Y_Q1_14), 14);
        y[i] = (uint8_t)yy;
        u[i] = chroma(b - yy, K_YUV_B2U_Q1_14);
        v[i] = chroma(r - yy, K_YUV_R2V_Q1_14);
    }
    return LRV_OK;
}

static inline uint8_t round_clamp(double x)
{
    return lrv_sat_s32_to_u8(lrv_round_f64_s32(x));
}

lrv_status_t k_yuv_u8_ref(k_dims_t dims, const uint8_t *rgb, uint8_t *y, uint8_t *u, uint8_t *v)
{
    size_t i, n;
    lrv_status_t st = check_args(dims, rgb, y, u, v);
    if (st != LRV_OK)
        return st;
    n = (size_t)dims.w * (size_t)dims.h;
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
