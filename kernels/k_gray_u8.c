/* k_gray_u8.c - RGB to grey; see k_gray_u8.h. */
#include "k_gray_u8.h"

#include <stddef.h>

#include "lrv_fixed.h"

lrv_status_t k_gray_u8(k_dims_t dims, const uint8_t *rgb, uint8_t *gray)
{
    size_t i, n;
    if (!rgb || !gray)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_GRAY_MAX_DIM))
        return LRV_ERR_SIZE;
    n = (size_t)dims.w * (size_t)dims.h;
    for (i = 0; i < n; i++) {
        const uint8_t *p = rgb + 3u * i;
        uint32_t v = (uint32_t)p[0] * K_GRAY_R_UQ0_15 + (uint32_t)p[1] * K_GRAY_G_UQ0_15 +
                     (uint32_t)p[2] * K_GRAY_B_UQ0_15;
        gray[i] = (uint8_t)lrv_rshift_round_u32_bounded(v, 15);   /* v < 2^24 */
    }
    return LRV_OK;
}
