/* k_contrast_norm_u8.c - Y / (smooth 16x16 weighted mean + 1); see
 * k_contrast_norm_u8.h for formats, rounding and bounds. */
#include "k_contrast_norm_u8.h"

#include <math.h>
#include <string.h>

#include "k_gauss_taps_u16.h"
#include "lrv_fixed.h"

#define N  K_CONTRAST_NORM_TAPS
#define A  K_CONTRAST_NORM_ANCHOR
#define HALF (N / 2)

lrv_status_t k_contrast_norm_params_init(k_contrast_norm_params_t *p, float sigma)
{
    if (!p)
        return LRV_ERR_ARG;
    if (!isfinite(sigma) || !(sigma > 0.0f))
        return LRV_ERR_RANGE;
    return k_gauss_taps_u16(N, sigma, p->taps);
}

size_t k_contrast_norm_u8_get_buffer_size(k_dims_t dims)
{
    if (!k_dims_ok(dims, K_CONTRAST_NORM_MAX_DIM))
        return 0;
    return K_CONTRAST_NORM_U8_BUFFER_SIZE(dims.w, dims.h);
}

static lrv_status_t check_taps(const k_contrast_norm_params_t *p)
{
    uint32_t sum = 0;
    int i;
    for (i = 0; i < N; i++) {
        if (p->taps[i] != p->taps[N - 1 - i])
            return LRV_ERR_RANGE;
        sum += p->taps[i];
    }
    return sum == 32768u ? LRV_OK : LRV_ERR_RANGE;
}

static inline int32_t clampi(int32_t v, int32_t n)
{
    return v < 0 ? 0 : v >= n ? n - 1 : v;
}

/* Horizontal pass: each row padded by replication into row (A before,
 * N - 1 - A after), then UQ8.8 sums into hp (stride entries per row). */
static void cn_hpass(const k_contrast_norm_params_t *p, k_dims_t d, const uint8_t *y, uint8_t *row,
                     uint16_t *hp, size_t stride)
{
    uint32_t t[HALF];
    int32_t x, yy, i;
    for (i = 0; i < HALF; i++)
        t[i] = p->taps[i];
    for (yy = 0; yy < d.h; yy++) {
        const uint8_t *in = y + (size_t)yy * (size_t)d.w;
        uint16_t *h = hp + (size_t)yy * stride;
        for (x = 0; x < A; x++)
            row[x] = in[0];
        memcpy(row + A, in, (size_t)d.w);
        for (x = 0; x < N - 1 - A; x++)
            row[A + d.w + x] = in[d.w - 1];
        for (x = 0; x < d.w; x++) {
            const uint8_t *r = row + x;     /* r[i] = in(clamp(x + i - A)) */
            uint32_t s = 0;
            for (i = 0; i < HALF; i++)
                s += t[i] * ((uint32_t)r[i] + (uint32_t)r[N - 1 - i]);
            /* s <= 255 * 2^15 < 2^23: the bounded rounding's domain */
            h[x] = (uint16_t)lrv_rshift_round_u32_bounded(s, 7);
        }
    }
}

/* Vertical pass into acc (one row), then the division. */
static void cn_vpass(const k_contrast_norm_params_t *p, k_dims_t d, const uint8_t *y, const uint16_t *hp,
                     size_t stride, uint32_t *acc, int16_t *out_q5_10)
{
    int32_t x, yy, j;
    for (yy = 0; yy < d.h; yy++) {
        const uint8_t *in = y + (size_t)yy * (size_t)d.w;
        int16_t *out = out_q5_10 + (size_t)yy * (size_t)d.w;
        for (x = 0; x < d.w; x++)
            acc[x] = 0;
        for (j = 0; j < N; j++) {
            const uint16_t *h = hp + (size_t)clampi(yy + j - A, d.h) * stride;
            uint32_t tj = p->taps[j];
            for (x = 0; x < d.w; x++)
                acc[x] += tj * h[x];
        }
        for (x = 0; x < d.w; x++) {
            /* acc <= 65280 * 2^15 < 2^31 and Y * 2^22 < 2^30: within both
             * helpers' domains; the quotient < 2^18 fits int32_t */
            uint32_t den = lrv_rshift_round_u32_bounded(acc[x], 11) + 4096u;
            uint32_t q = lrv_udiv_round_u32((uint32_t)in[x] << 22, den);
            out[x] = lrv_sat_s32_to_s16((int32_t)q);
        }
    }
}

lrv_status_t k_contrast_norm_u8(const k_ctx_t *ctx, const k_contrast_norm_params_t *p, k_dims_t dims,
                                const uint8_t *y, int16_t *out_q5_10)
{
    size_t stride;
    uint16_t *hp;
    uint32_t *acc;
    lrv_status_t st;
    if (!ctx || !p || !y || !out_q5_10)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_CONTRAST_NORM_MAX_DIM))
        return LRV_ERR_SIZE;
    st = k_ctx_check(ctx, K_CONTRAST_NORM_U8_BUFFER_SIZE(dims.w, dims.h), 4u);
    if (st != LRV_OK)
        return st;
    st = check_taps(p);
    if (st != LRV_OK)
        return st;
    stride = K_CONTRAST_NORM_STRIDE(dims.w);
    hp = (uint16_t *)ctx->buf;
    acc = (uint32_t *)(void *)(hp + stride * (size_t)dims.h);
    cn_hpass(p, dims, y, (uint8_t *)(acc + stride), hp, stride);
    cn_vpass(p, dims, y, hp, stride, acc, out_q5_10);
    return LRV_OK;
}

/* The float twin's value at (x, yy). */
static double ref_pixel(const double *w, k_dims_t d, const uint8_t *y, int32_t x, int32_t yy)
{
    double s = 0.0;
    int32_t i, j;
    for (j = 0; j < N; j++) {
        const uint8_t *r = y + (size_t)clampi(yy + j - A, d.h) * (size_t)d.w;
        double hs = 0.0;
        for (i = 0; i < N; i++)
            hs += w[i] * (double)r[clampi(x + i - A, d.w)];
        s += w[j] * hs;
    }
    return (double)y[(size_t)yy * (size_t)d.w + (size_t)x] / (s + 1.0);
}

lrv_status_t k_contrast_norm_u8_ref(const k_contrast_norm_params_t *p, k_dims_t dims, const uint8_t *y,
                                    double *out)
{
    double w[N];
    int32_t x, yy, i;
    lrv_status_t st;
    if (!p || !y || !out)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_CONTRAST_NORM_MAX_DIM))
        return LRV_ERR_SIZE;
    st = check_taps(p);
    if (st != LRV_OK)
        return st;
    for (i = 0; i < N; i++)
        w[i] = (double)p->taps[i] / 32768.0;
    for (yy = 0; yy < dims.h; yy++)
        for (x = 0; x < dims.w; x++)
            out[(size_t)yy * (size_t)dims.w + (size_t)x] = ref_pixel(w, dims, y, x, yy);
    return LRV_OK;
}
