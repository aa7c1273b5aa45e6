/* k_warp_affine_u8.c - affine warp, bilinear, RGB u8; see k_warp_affine_u8.h
 * for the coordinate convention, formats and rounding. */
#include "k_warp_affine_u8.h"

#include <math.h>
#include <stddef.h>

#define ONE_Q32        4294967296.0                       /* 2^32 */
#define GAIN_MAX_Q32   ((int64_t)K_WARP_AFFINE_MAX_GAIN << K_WARP_AFFINE_FRAC_BITS)
#define OFFSET_MAX_Q32 ((int64_t)K_WARP_AFFINE_MAX_OFFSET << K_WARP_AFFINE_FRAC_BITS)
#define SHIFT_Q10      (K_WARP_AFFINE_FRAC_BITS - 10)            /* Q32 -> Q10 */
/* Bias that makes every Q10 coordinate non-negative before the floors: a
 * multiple of 1024 above any |coordinate| * 1024 (< 2^30). */
#define BIAS_Q10       ((uint32_t)1 << 30)
#define BIAS_PX        ((int32_t)1 << 20)                 /* BIAS_Q10 / 1024 */

/* round(v / 2^22), to nearest with ties away from zero (lrv_rshift_round_s64
 * for |v| < 2^62, without its general cases): the magnitude is shifted. */
static inline int32_t q31_32_to_q21_10(int64_t v)
{
    uint64_t mag = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    int32_t r = (int32_t)((mag + ((uint64_t)1 << (SHIFT_Q10 - 1))) >> SHIFT_Q10);
    return v < 0 ? -r : r;
}

static int coeffs_ok(const k_warp_affine_params_t *p)
{
    static const int gain_idx[4] = { 0, 1, 3, 4 };
    int i;
    for (i = 0; i < 4; i++) {
        int64_t m = p->m[gain_idx[i]];
        if (m > GAIN_MAX_Q32 || m < -GAIN_MAX_Q32)
            return 0;
    }
    for (i = 2; i <= 5; i += 3)
        if (p->m[i] > OFFSET_MAX_Q32 || p->m[i] < -OFFSET_MAX_Q32)
            return 0;
    return 1;
}

static lrv_status_t check_args(const k_warp_affine_params_t *p, int src_w, int src_h, const uint8_t *src,
                               int dst_w, int dst_h, const uint8_t *dst)
{
    if (!p || !src || !dst)
        return LRV_ERR_ARG;
    if (p->border != K_WARP_AFFINE_BORDER_ZERO && p->border != K_WARP_AFFINE_BORDER_REPLICATE)
        return LRV_ERR_ARG;
    if (src_w < 1 || src_h < 1 || dst_w < 1 || dst_h < 1 || src_w > K_WARP_AFFINE_MAX_DIM || src_h > K_WARP_AFFINE_MAX_DIM
        || dst_w > K_WARP_AFFINE_MAX_DIM || dst_h > K_WARP_AFFINE_MAX_DIM)
        return LRV_ERR_SIZE;
    if (!coeffs_ok(p))
        return LRV_ERR_RANGE;
    return LRV_OK;
}

/* round(x * 2^32) ties away from zero; |x| * 2^32 < 2^52 here, so x * 2^32
 * and x * 2^32 + 0.5 are exact and the truncation rounds. */
static int64_t q32_from_double(double x)
{
    double v = x * ONE_Q32;
    return v < 0.0 ? -(int64_t)(-v + 0.5) : (int64_t)(v + 0.5);
}

lrv_status_t k_warp_affine_params_from_corners(k_warp_affine_params_t *p, const float src_corners[3][2], int dst_w,
                                        int dst_h)
{
    double ax, ay, m[6];
    k_warp_affine_params_t q;
    int i;
    if (!p || !src_corners)
        return LRV_ERR_ARG;
    for (i = 0; i < 3; i++)
        if (!isfinite(src_corners[i][0]) || !isfinite(src_corners[i][1]))
            return LRV_ERR_ARG;
    if (dst_w < 1 || dst_h < 1 || dst_w > K_WARP_AFFINE_MAX_DIM || dst_h > K_WARP_AFFINE_MAX_DIM)
        return LRV_ERR_SIZE;
    ax = (double)src_corners[0][0];
    ay = (double)src_corners[0][1];
    m[0] = ((double)src_corners[1][0] - ax) / (double)dst_w;
    m[1] = ((double)src_corners[2][0] - ax) / (double)dst_h;
    m[3] = ((double)src_corners[1][1] - ay) / (double)dst_w;
    m[4] = ((double)src_corners[2][1] - ay) / (double)dst_h;
    m[2] = ax - 0.5 + 0.5 * (m[0] + m[1]);
    m[5] = ay - 0.5 + 0.5 * (m[3] + m[4]);
    for (i = 0; i < 6; i++) {
        double lim = (i == 2 || i == 5) ? (double)K_WARP_AFFINE_MAX_OFFSET : (double)K_WARP_AFFINE_MAX_GAIN;
        if (!(fabs(m[i]) <= lim - 1e-6))
            return LRV_ERR_RANGE;
        q.m[i] = q32_from_double(m[i]);
    }
    /* parity that rules out rounding ties (header): odd column gains and
     * offsets, even row gains; each change is 1 LSB (2^-32 px) at most and
     * keeps the value within its bound (checked with a margin above) */
    q.m[0] |= 1;
    q.m[3] |= 1;
    q.m[2] |= 1;
    q.m[5] |= 1;
    q.m[1] &= ~(int64_t)1;
    q.m[4] &= ~(int64_t)1;
    q.border = K_WARP_AFFINE_BORDER_ZERO;
    *p = q;
    return LRV_OK;
}

/* Reads channel c of the sample (x, y) for a border pixel. */
static inline uint32_t sample_border(const uint8_t *src, int w, int h, int x, int y, int c,
                                     k_warp_affine_border_t border)
{
    if (border == K_WARP_AFFINE_BORDER_REPLICATE) {
        x = x < 0 ? 0 : x >= w ? w - 1 : x;
        y = y < 0 ? 0 : y >= h ? h - 1 : y;
    } else if (x < 0 || y < 0 || x >= w || y >= h) {
        return 0u;
    }
    return src[((size_t)y * (size_t)w + (size_t)x) * 3u + (size_t)c];
}

lrv_status_t k_warp_affine_u8(const k_warp_affine_params_t *p, int src_w, int src_h, const uint8_t *src_rgb,
                              int dst_w, int dst_h, uint8_t *dst_rgb)
{
    const int64_t *m;
    size_t stride;
    int dx, dy;
    lrv_status_t st = check_args(p, src_w, src_h, src_rgb, dst_w, dst_h, dst_rgb);
    if (st != LRV_OK)
        return st;
    m = p->m;
    stride = (size_t)src_w * 3u;
    for (dy = 0; dy < dst_h; dy++) {
        int32_t x0 = q31_32_to_q21_10(m[1] * dy + m[2]) + 16;
        int32_t y0 = q31_32_to_q21_10(m[4] * dy + m[5]) + 16;
        int64_t ax = 0, ay = 0;                    /* m0 * dx, m3 * dx in Q32 */
        uint8_t *out = dst_rgb + (size_t)dy * (size_t)dst_w * 3u;
        for (dx = 0; dx < dst_w; dx++, ax += m[0], ay += m[3], out += 3) {
            /* |coordinate| < 2^20 px: the biased Q10 sums are in [0, 2^31) */
            uint32_t ux = (uint32_t)x0 + (uint32_t)q31_32_to_q21_10(ax) + BIAS_Q10;
            uint32_t uy = (uint32_t)y0 + (uint32_t)q31_32_to_q21_10(ay) + BIAS_Q10;
            int32_t sx = (int32_t)(ux >> 10) - BIAS_PX, sy = (int32_t)(uy >> 10) - BIAS_PX;
            uint32_t fx = (ux >> 5) & 31u, fy = (uy >> 5) & 31u;
            uint32_t w00 = (32u - fx) * (32u - fy), w01 = fx * (32u - fy);
            uint32_t w10 = (32u - fx) * fy, w11 = fx * fy;
            int c;
            if ((uint32_t)sx < (uint32_t)(src_w - 1) && (uint32_t)sy < (uint32_t)(src_h - 1)) {
                const uint8_t *s0 = src_rgb + (size_t)sy * stride + (size_t)sx * 3u;
                const uint8_t *s1 = s0 + stride;
                for (c = 0; c < 3; c++)
                    out[c] = (uint8_t)((w00 * s0[c] + w01 * s0[c + 3] + w10 * s1[c] + w11 * s1[c + 3] + 512u)
                                       >> 10);
            } else if (p->border == K_WARP_AFFINE_BORDER_ZERO
                       && (sx >= src_w || sx + 1 < 0 || sy >= src_h || sy + 1 < 0)) {
                out[0] = out[1] = out[2] = 0;      /* the whole support is outside */
            } else {
                for (c = 0; c < 3; c++) {
                    uint32_t v = w00 * sample_border(src_rgb, src_w, src_h, sx, sy, c, p->border)
                                 + w01 * sample_border(src_rgb, src_w, src_h, sx + 1, sy, c, p->border)
                                 + w10 * sample_border(src_rgb, src_w, src_h, sx, sy + 1, c, p->border)
                                 + w11 * sample_border(src_rgb, src_w, src_h, sx + 1, sy + 1, c, p->border);
                    out[c] = (uint8_t)((v + 512u) >> 10);
                }
            }
        }
    }
    return LRV_OK;
}

static inline double sample_ref(const uint8_t *src, int w, int h, int x, int y, int c, k_warp_affine_border_t border)
{
    return (double)sample_border(src, w, h, x, y, c, border);
}

lrv_status_t k_warp_affine_u8_ref(const k_warp_affine_params_t *p, int src_w, int src_h, const uint8_t *src_rgb,
                               int dst_w, int dst_h, uint8_t *dst_rgb)
{
    double m[6];
    int dx, dy, i;
    lrv_status_t st = check_args(p, src_w, src_h, src_rgb, dst_w, dst_h, dst_rgb);
    if (st != LRV_OK)
        return st;
    for (i = 0; i < 6; i++)
        m[i] = (double)p->m[i] / ONE_Q32;          /* exact: |m| < 2^51 */
    for (dy = 0; dy < dst_h; dy++)
        for (dx = 0; dx < dst_w; dx++) {
            double sx = m[0] * dx + m[1] * dy + m[2], sy = m[3] * dx + m[4] * dy + m[5];
            double fxd = floor(sx), fyd = floor(sy), fx = sx - fxd, fy = sy - fyd;
            int x = (int)fxd, y = (int)fyd, c;
            uint8_t *out = dst_rgb + ((size_t)dy * (size_t)dst_w + (size_t)dx) * 3u;
            for (c = 0; c < 3; c++) {
                double v = (1.0 - fx) * (1.0 - fy) * sample_ref(src_rgb, src_w, src_h, x, y, c, p->border)
                           + fx * (1.0 - fy) * sample_ref(src_rgb, src_w, src_h, x + 1, y, c, p->border)
                           + (1.0 - fx) * fy * sample_ref(src_rgb, src_w, src_h, x, y + 1, c, p->border)
                           + fx * fy * sample_ref(src_rgb, src_w, src_h, x + 1, y + 1, c, p->border);
                int r = (int)(v + 0.5);
                out[c] = (uint8_t)(r < 0 ? 0 : r > 255 ? 255 : r);
            }
        }
    return LRV_OK;
}
