/* k_gauss_sep_u8.c - dense separable blur; see k_gauss_sep_u8.h for the
 * formats, bounds and rounding, docs/tuning/gauss_sep.md for the block
 * layout. */
#include "k_gauss_sep_u8.h"

#include <string.h>

#include "lrv_fixed.h"

/* Pixels per block: inner loops run over exactly SEP_BLOCK pixels so that
 * the compiler's cheapest vectorizer (gcc -O2) takes them whole. */
#define SEP_BLOCK 16
_Static_assert(K_GAUSS_SEP_U8_STRIDE(1) == SEP_BLOCK, "the scratch stride is whole blocks");

static int sizes_ok(const k_gauss_sep_params_t *p, k_dims_t dims)
{
    return p->n_taps >= 1 && p->n_taps <= K_GAUSS_MAX_TAPS && k_dims_ok(dims, K_GAUSS_MAX_DIM);
}

size_t k_gauss_sep_u8_get_buffer_size(const k_gauss_sep_params_t *p, k_dims_t dims)
{
    if (!p || !sizes_ok(p, dims))
        return 0;
    return K_GAUSS_SEP_U8_BUFFER_SIZE(dims.w, dims.h, p->n_taps);
}

static int32_t clampi(int32_t v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static int taps_symmetric(const uint16_t *t, int32_t n)
{
    int32_t i;
    for (i = 0; i < n / 2; i++)
        if (t[i] != t[n - 1 - i])
            return 0;
    return 1;
}

/* a[k] = sum_i t[i] * q[k + i] over one block; with symmetric taps the
 * mirrored pixels are added first (u8 + u8 <= 510) and multiplied once: the
 * same integer sum, half the multiplies. */
static void sep_hblock(const uint16_t *restrict t, int32_t n, int sym, const uint8_t *restrict q,
                       uint32_t *restrict a)
{
    const int32_t m = n / 2;
    int32_t i, k;
    if (sym) {
        const uint16_t tc = (n & 1) ? t[m] : 0u;
        for (k = 0; k < SEP_BLOCK; k++)
            a[k] = (uint32_t)tc * (uint16_t)q[k + m];
        for (i = 0; i < m; i++) {
            const uint16_t ti = t[i];
            const uint8_t *restrict q0 = q + i, *restrict q1 = q + (n - 1 - i);
            if (ti == 0)
                continue;          /* exact: a zero tap adds nothing */
            /* u16 x u16 -> u32 products (widening multiplies) */
            for (k = 0; k < SEP_BLOCK; k++)
                a[k] += (uint32_t)ti * (uint16_t)(q0[k] + q1[k]);
        }
    } else {
        for (k = 0; k < SEP_BLOCK; k++)
            a[k] = 0;
        for (i = 0; i < n; i++) {
            const uint16_t ti = t[i];
            const uint8_t *restrict qi = q + i;
            for (k = 0; k < SEP_BLOCK; k++)
                a[k] += (uint32_t)ti * (uint16_t)qi[k];
        }
    }
}

/* One row of the horizontal pass over nb blocks: p is the row padded by
 * replication (nb * SEP_BLOCK + n - 1 bytes), dst gets UQ8.8. */
static void sep_hrow(const uint16_t *restrict t, int32_t n, int sym, const uint8_t *restrict p,
                     uint16_t *restrict dst, int32_t nb)
{
    int32_t b, k;
    for (b = 0; b < nb; b++) {
        uint32_t a[SEP_BLOCK];
        sep_hblock(t, n, sym, p + (size_t)b * SEP_BLOCK, a);
        /* a <= 255 * 2^15 < 2^23: the bounded rounding's domain */
        for (k = 0; k < SEP_BLOCK; k++)
            dst[(size_t)b * SEP_BLOCK + k] = (uint16_t)lrv_rshift_round_u32_bounded(a[k], 7);
    }
}

/* One output row of the vertical pass: rows[j] is the UQ8.8 row tap j
 * reads (borders already replicated); the last block may be cut short by
 * width. */
static void sep_vrow(const uint16_t *restrict t, int32_t n, const uint16_t *const *rows, uint8_t *restrict dst,
                     int32_t width)
{
    int32_t b, i, k;
    const int32_t nb = (width + SEP_BLOCK - 1) / SEP_BLOCK;
    for (b = 0; b < nb; b++) {
        const size_t o = (size_t)b * SEP_BLOCK;
        uint32_t a[SEP_BLOCK];
        uint8_t v[SEP_BLOCK];
        int32_t cnt = width - b * SEP_BLOCK;
        for (k = 0; k < SEP_BLOCK; k++)
            a[k] = 0;
        for (i = 0; i < n; i++) {
            const uint16_t ti = t[i];
            const uint16_t *restrict si = rows[i] + o;
            if (ti == 0)
                continue;              /* exact: a zero tap adds nothing */
            /* u16 x u16 -> u32 products; the sum stays <= 65280 * 2^15 < 2^31 */
            for (k = 0; k < SEP_BLOCK; k++)
                a[k] += (uint32_t)ti * si[k];
        }
        /* a <= 65280 * 2^15 < 2^31: the bounded rounding's domain, and the
         * result <= 255 fits the saturation's int32_t */
        for (k = 0; k < SEP_BLOCK; k++)
            v[k] = lrv_sat_s32_to_u8((int32_t)lrv_rshift_round_u32_bounded(a[k], 23));
        if (cnt > SEP_BLOCK)
            cnt = SEP_BLOCK;
        for (k = 0; k < cnt; k++)
            dst[o + (size_t)k] = v[k];
    }
}

static lrv_status_t check_args(const k_ctx_t *ctx, const k_gauss_sep_params_t *p, k_dims_t dims,
                               const uint8_t *in, const uint8_t *out)
{
    lrv_status_t st;
    if (!ctx || !p || !p->taps || !in || !out)
        return LRV_ERR_ARG;
    if (!sizes_ok(p, dims))
        return LRV_ERR_SIZE;
    st = k_ctx_check(ctx, K_GAUSS_SEP_U8_BUFFER_SIZE(dims.w, dims.h, p->n_taps), 4u);
    if (st != LRV_OK)
        return st;
    if (k_gauss_taps_sum(p->taps, p->n_taps) > K_GAUSS_ONE_UQ1_15)
        return LRV_ERR_RANGE;
    return LRV_OK;
}

lrv_status_t k_gauss_sep_u8(const k_ctx_t *ctx, const k_gauss_sep_params_t *p, k_dims_t dims, const uint8_t *in,
                            uint8_t *out)
{
    const uint16_t *rows[K_GAUSS_MAX_TAPS];
    uint16_t *hbuf;
    uint8_t *pad;
    int32_t y, j, anchor, sym, nb, wp, plen, n;
    lrv_status_t st = check_args(ctx, p, dims, in, out);
    if (st != LRV_OK)
        return st;
    n = p->n_taps;
    nb = (dims.w + SEP_BLOCK - 1) / SEP_BLOCK;
    wp = nb * SEP_BLOCK;                     /* row stride of hbuf */
    plen = wp + n - 1;
    hbuf = (uint16_t *)ctx->buf;
    pad = (uint8_t *)ctx->buf + (size_t)wp * (size_t)dims.h * 2u;
    anchor = n / 2;
    sym = taps_symmetric(p->taps, n);

    /* horizontal: u8 x UQ1.15 -> UQ8.8; the columns past width are computed
     * from replicated pixels and never read by an output pixel */
    for (y = 0; y < dims.h; y++) {
        const uint8_t *src = in + (size_t)y * (size_t)dims.w;
        /* pad[x] = src[clamp(x - anchor)]: left run, the row, right run */
        memset(pad, src[0], (size_t)anchor);
        memcpy(pad + anchor, src, (size_t)dims.w);
        memset(pad + anchor + dims.w, src[dims.w - 1], (size_t)(plen - anchor - dims.w));
        sep_hrow(p->taps, n, sym, pad, hbuf + (size_t)y * (size_t)wp, nb);
    }
    /* vertical: UQ8.8 x UQ1.15 -> u8 */
    for (y = 0; y < dims.h; y++) {
        for (j = 0; j < n; j++)
            rows[j] = hbuf + (size_t)clampi(y + j - anchor, 0, dims.h - 1) * (size_t)wp;
        sep_vrow(p->taps, n, rows, out + (size_t)y * (size_t)dims.w, dims.w);
    }
    return LRV_OK;
}

/* The float twin's value at (x, y): the direct 2-D sum, independent of the
 * separable structure. */
static uint8_t ref_pixel(const uint16_t *t, int32_t n, k_dims_t d, const uint8_t *in, int32_t x, int32_t y)
{
    const int32_t anchor = n / 2;
    double s = 0.0;
    int32_t i, j;
    for (j = 0; j < n; j++) {
        const uint8_t *row = in + (size_t)clampi(y + j - anchor, 0, d.h - 1) * (size_t)d.w;
        double r = 0.0;
        if (t[j] == 0)
            continue;
        for (i = 0; i < n; i++)
            r += (double)t[i] * (double)row[clampi(x + i - anchor, 0, d.w - 1)];
        s += (double)t[j] * r;
    }
    return lrv_sat_s32_to_u8(lrv_round_f64_s32(s / (32768.0 * 32768.0)));
}

lrv_status_t k_gauss_sep_u8_ref(const k_gauss_sep_params_t *p, k_dims_t dims, const uint8_t *in, uint8_t *out)
{
    int32_t x, y;
    if (!p || !p->taps || !in || !out)
        return LRV_ERR_ARG;
    if (!sizes_ok(p, dims))
        return LRV_ERR_SIZE;
    if (k_gauss_taps_sum(p->taps, p->n_taps) > K_GAUSS_ONE_UQ1_15)
        return LRV_ERR_RANGE;
    for (y = 0; y < dims.h; y++)
        for (x = 0; x < dims.w; x++)
            out[(size_t)y * (size_t)dims.w + (size_t)x] = ref_pixel(p->taps, p->n_taps, dims, in, x, y);
    return LRV_OK;
}
