/* k_warp_affine_u8.c - affine warp, bilinear, RGB u8; see k_warp_affine_u8.h
 * for the coordinate convention, formats and rounding. */
#include "k_warp_affine_u8.h"

#include <math.h>
#include <stddef.h>

#include "lrv_fixed.h"

#define ONE_Q32        4294967296.0                       /* 2^32 */
#define GAIN_MAX_Q32   ((int64_t)K_WARP_AFFINE_MAX_GAIN << K_WARP_AFFINE_FRAC_BITS)
#define OFFSET_MAX_Q32 ((int64_t)K_WARP_AFFINE_MAX_OFFSET << K_WARP_AFFINE_FRAC_BITS)
#define SHIFT_Q10      (K_WARP_AFFINE_FRAC_BITS - 10)            /* Q31.32 -> Q21.10 */
/* The floors of a Q10 coordinate (header: a split into pixel and fraction,
 * not a rounding, so no lrv_fixed.h helper): the coordinate plus BIAS_Q10,
 * a multiple of 1024 above any |coordinate| * 1024 (< 2^30), is never
 * negative, so its unsigned right shift is the floor; BIAS_PX takes the
 * bias off again in pixels. */
#define BIAS_Q10       ((uint32_t)1 << 30)
#define BIAS_PX        ((int32_t)1 << 20)                 /* BIAS_Q10 / 1024 */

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

static lrv_status_t check_args(const k_warp_affine_params_t *p, k_dims_t src_dims, const uint8_t *src,
                               k_dims_t dst_dims, const uint8_t *dst)
{
    if (!p || !src || !dst)
        return LRV_ERR_ARG;
    if (!k_dims_ok(src_dims, K_WARP_AFFINE_MAX_DIM) || !k_dims_ok(dst_dims, K_WARP_AFFINE_MAX_DIM))
        return LRV_ERR_SIZE;
    if ((p->border != K_WARP_AFFINE_BORDER_ZERO && p->border != K_WARP_AFFINE_BORDER_REPLICATE) || !coeffs_ok(p))
        return LRV_ERR_RANGE;
    return LRV_OK;
}

/* round(x * 2^32) ties away from zero, to int64_t (lrv_fixed.h's double
 * roundings give int32_t only); |x| * 2^32 < 2^52 here, so x * 2^32 and
 * x * 2^32 + 0.5 are exact and the truncation rounds. */
static int64_t q32_from_double(double x)
{
    double v = x * ONE_Q32;
    return v < 0.0 ? -(int64_t)(-v + 0.5) : (int64_t)(v + 0.5);
}

lrv_status_t k_warp_affine_params_from_corners(k_warp_affine_params_t *p, const float src_corners[3][2],
                                               k_dims_t dst)
{
    double ax, ay, m[6];
    k_warp_affine_params_t q;
    int i;
    if (!p || !src_corners)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dst, K_WARP_AFFINE_MAX_DIM))
        return LRV_ERR_SIZE;
    for (i = 0; i < 3; i++)
        if (!isfinite(src_corners[i][0]) || !isfinite(src_corners[i][1]))
            return LRV_ERR_RANGE;
    ax = (double)src_corners[0][0];
    ay = (double)src_corners[0][1];
    m[0] = ((double)src_corners[1][0] - ax) / (double)dst.w;
    m[1] = ((double)src_corners[2][0] - ax) / (double)dst.h;
    m[3] = ((double)src_corners[1][1] - ay) / (double)dst.w;
    m[4] = ((double)src_corners[2][1] - ay) / (double)dst.h;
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
static inline uint32_t sample_border(const uint8_t *src, k_dims_t d, int32_t x, int32_t y, int c,
                                     k_warp_affine_border_t border)
{
    if (border == K_WARP_AFFINE_BORDER_REPLICATE) {
        x = x < 0 ? 0 : x >= d.w ? d.w - 1 : x;
        y = y < 0 ? 0 : y >= d.h ? d.h - 1 : y;
    } else if (x < 0 || y < 0 || x >= d.w || y >= d.h) {
        return 0u;
    }
    return src[((size_t)y * (size_t)d.w + (size_t)x) * 3u + (size_t)c];
}

/* A destination pixel whose 2x2 support at (sx, sy) is not wholly inside
 * the source: weights w[0..3] for (sx, sy), (sx + 1, sy), (sx, sy + 1),
 * (sx + 1, sy + 1). */
static void warp_border_px(const uint8_t *src, k_dims_t d, int32_t sx, int32_t sy, const uint32_t w[4],
                           k_warp_affine_border_t border, uint8_t *out)
{
    int c;
    if (border == K_WARP_AFFINE_BORDER_ZERO && (sx >= d.w || sx + 1 < 0 || sy >= d.h || sy + 1 < 0)) {
        out[0] = out[1] = out[2] = 0;          /* the whole support is outside */
        return;
    }
    for (c = 0; c < 3; c++) {
        uint32_t v = w[0] * sample_border(src, d, sx, sy, c, border)
                     + w[1] * sample_border(src, d, sx + 1, sy, c, border)
                     + w[2] * sample_border(src, d, sx, sy + 1, c, border)
                     + w[3] * sample_border(src, d, sx + 1, sy + 1, c, border);
        out[c] = (uint8_t)lrv_rshift_round_u32_bounded(v, 10);   /* v <= 1024 * 255 */
    }
}

lrv_status_t k_warp_affine_u8(const k_warp_affine_params_t *p, k_dims_t src_dims, const uint8_t *src_rgb,
                              k_dims_t dst_dims, uint8_t *dst_rgb)
{
    const int64_t *m;
    size_t stride;
    int32_t dx, dy;
    lrv_status_t st = check_args(p, src_dims, src_rgb, dst_dims, dst_rgb);
    if (st != LRV_OK)
        return st;
    m = p->m;
    stride = (size_t)src_dims.w * 3u;
    for (dy = 0; dy < dst_dims.h; dy++) {
        /* Q31.32 -> Q21.10 rounded: |m1 * dy + m2| < 2^51, within the
         * bounded helper's 2^62; the Q10 terms have magnitude < 2^30 */
        int32_t x0 = (int32_t)lrv_rshift_round_s64_bounded(m[1] * dy + m[2], SHIFT_Q10) + 16;
        int32_t y0 = (int32_t)lrv_rshift_round_s64_bounded(m[4] * dy + m[5], SHIFT_Q10) + 16;
        int64_t ax = 0, ay = 0;                    /* m0 * dx, m3 * dx in Q31.32 */
        uint8_t *out = dst_rgb + (size_t)dy * (size_t)dst_dims.w * 3u;
        for (dx = 0; dx < dst_dims.w; dx++, ax += m[0], ay += m[3], out += 3) {
            /* |coordinate| < 2^20 px: the biased Q10 sums are in [0, 2^31) */
            uint32_t ux = (uint32_t)x0 + (uint32_t)lrv_rshift_round_s64_bounded(ax, SHIFT_Q10) + BIAS_Q10;
            uint32_t uy = (uint32_t)y0 + (uint32_t)lrv_rshift_round_s64_bounded(ay, SHIFT_Q10) + BIAS_Q10;
            int32_t sx = (int32_t)(ux >> 10) - BIAS_PX, sy = (int32_t)(uy >> 10) - BIAS_PX;
            uint32_t fx = (ux >> 5) & 31u, fy = (uy >> 5) & 31u;
            uint32_t w[4] = { (32u - fx) * (32u - fy), fx * (32u - fy), (32u - fx) * fy, fx * fy };
            int c;
            if ((uint32_t)sx < (uint32_t)(src_dims.w - 1) && (uint32_t)sy < (uint32_t)(src_dims.h - 1)) {
                const uint8_t *s0 = src_rgb + (size_t)sy * stride + (size_t)sx * 3u;
                const uint8_t *s1 = s0 + stride;
                /* the sum <= 1024 * 255: the bounded rounding's domain */
                for (c = 0; c < 3; c++)
                    out[c] = (uint8_t)lrv_rshift_round_u32_bounded(
                        w[0] * s0[c] + w[1] * s0[c + 3] + w[2] * s1[c] + w[3] * s1[c + 3], 10);
            } else {
                warp_border_px(src_rgb, src_dims, sx, sy, w, p->border, out);
            }
        }
    }
    return LRV_OK;
}

/* The float twin's bilinear value of channel c at (sx, sy). */
static double ref_sample(const uint8_t *src, k_dims_t d, double sx, double sy, int c, k_warp_affine_border_t b)
{
    double fxd = floor(sx), fyd = floor(sy), fx = sx - fxd, fy = sy - fyd;
    int32_t x = (int32_t)fxd, y = (int32_t)fyd;
    return (1.0 - fx) * (1.0 - fy) * (double)sample_border(src, d, x, y, c, b)
           + fx * (1.0 - fy) * (double)sample_border(src, d, x + 1, y, c, b)
           + (1.0 - fx) * fy * (double)sample_border(src, d, x, y + 1, c, b)
           + fx * fy * (double)sample_border(src, d, x + 1, y + 1, c, b);
}

lrv_status_t k_warp_affine_u8_ref(const k_warp_affine_params_t *p, k_dims_t src_dims, const uint8_t *src_rgb,
                                  k_dims_t dst_dims, uint8_t *dst_rgb)
{
    double m[6];
    int32_t dx, dy;
    int i, c;
    lrv_status_t st = check_args(p, src_dims, src_rgb, dst_dims, dst_rgb);
    if (st != LRV_OK)
        return st;
    for (i = 0; i < 6; i++)
        m[i] = (double)p->m[i] / ONE_Q32;          /* exact: |m| < 2^51 */
    for (dy = 0; dy < dst_dims.h; dy++)
        for (dx = 0; dx < dst_dims.w; dx++) {
            double sx = m[0] * dx + m[1] * dy + m[2], sy = m[3] * dx + m[4] * dy + m[5];
            uint8_t *out = dst_rgb + ((size_t)dy * (size_t)dst_dims.w + (size_t)dx) * 3u;
            for (c = 0; c < 3; c++)
                out[c] = lrv_sat_s32_to_u8(lrv_round_f64_s32(ref_sample(src_rgb, src_dims, sx, sy, c, p->border)));
        }
    return LRV_OK;
}
