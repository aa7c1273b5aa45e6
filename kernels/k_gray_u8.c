/* k_gray_u8.c - RGB to grey; see k_gray_u8.h. */
#include "k_gray_u8.h"

#include <stddef.h>

lrv_status_t k_gray_u8(int width, int height, const uint8_t *rgb, uint8_t *gray)
{
    size_t i, n;
    if (!rgb || !gray)
        return LRV_ERR_ARG;
    if (width < 1 || height < 1 || width > K_GRAY_MAX_DIM || height > K_GRAY_MAX_DIM)
        return LRV_ERR_SIZE;
    n = (size_t)width * (size_t)height;
    for (i = 0; i < n; i++) {
        const uint8_t *p = rgb + 3u * i;
        uint32_t v = (uint32_t)p[0] * K_GRAY_R_UQ0_15 + (uint32_t)p[1] * K_GRAY_G_UQ0_15 +
                     (uint32_t)p[2] * K_GRAY_B_UQ0_15 + (1u << 14);
        gray[i] = (uint8_t)(v >> 15);
    }
    return LRV_OK;
}
