/* k_gauss_q15.c - quantized Gaussian taps, window fractions and a dense
 * separable blur; see k_gauss_q15.h for formats, rounding and bounds. */
#include "k_gauss_q15.h"
#include "lrv_math.h"

#include <math.h>
#include <string.h>

#define HALF_MAX ((K_GAUSS_MAX_TAPS + 1) / 2)

/* ---- taps ----------------------------------------------------------------- */

static double default_sigma(int n)
{
    return 0.3 * ((double)(n - 1) * 0.5 - 1.0) + 0.8;
}

/* Relative weights of the half, outermost first: w[k] = exp(-(x_k^2 - x_c^2)
 * / (2 sigma^2)) with x_c the offset of the central tap(s), so the central
 * weight is exactly 1 and no weight underflows all at once. */
static void half_weights(int n, double sigma, double *w, int *m_out)
{
    int m = n / 2, k;
    double c = (double)(n - 1) * 0.5;
    double xc = (n & 1) ? 0.0 : 0.5;
    double s2 = 2.0 * sigma * sigma;
    for (k = 0; k < m; k++) {
        double xk = c - (double)k;    /* distance of tap k from the centre */
        double e = -(xk * xk - xc * xc) / s2;
        w[k] = lrv_exp_det(e);
    }
    *m_out = m;
}

static lrv_status_t check_taps_args(int n, float sigma, const void *out)
{
    if (!out || !isfinite(sigma))
        return LRV_ERR_ARG;
    if (n < 1 || n > K_GAUSS_MAX_TAPS)
        return LRV_ERR_SIZE;
    return LRV_OK;
}

/* Moves h[i] down while it is smaller than its outer neighbour (keeps
 * h[0..m-1] non-decreasing after h[i] was lowered or inserted). */
static void sift_down(uint16_t *h, int i)
{
    while (i > 0 && h[i] < h[i - 1]) {
        uint16_t t = h[i];
        h[i] = h[i - 1];
        h[i - 1] = t;
        i--;
    }
}

lrv_status_t k_gauss_taps_u16(int n_taps, float sigma, uint16_t *taps)
{
    double w[HALF_MAX], s = 0.0, total;
    uint16_t h[HALF_MAX];
    int32_t prev = 0, centre = 0, sum_half = 0;
    int m, k, odd, guard;
    double sg;
    lrv_status_t st = check_taps_args(n_taps, sigma, taps);
    if (st != LRV_OK)
        return st;
    sg = sigma > 0.0f ? (double)sigma : default_sigma(n_taps);
    odd = n_taps & 1;
    half_weights(n_taps, sg, w, &m);
    for (k = 0; k < m; k++)
        s += w[k];
    total = odd ? 1.0 + 2.0 * s : 2.0 * s;
    /* error diffusion over the half: cumulative roundings */
    s = 0.0;
    for (k = 0; k < m; k++) {
        double v;
        int32_t q;
        s += w[k];
        v = 32768.0 * s / total;
        q = (int32_t)(v + 0.5);       /* v >= 0: round half up = ties away */
        if (k == m - 1 && !odd)
            q = 16384;                /* exact already (s / 2s = 0.5); made explicit */
        h[k] = (uint16_t)(q - prev);
        prev = q;
    }
    /* sort the half toward the centre (insertion sort, m <= 127) */
    for (k = 1; k < m; k++)
        sift_down(h, k);
    for (k = 0; k < m; k++)
        sum_half += h[k];
    if (odd) {
        centre = 32768 - 2 * sum_half;
        /* a centre below its neighbours takes 1 LSB from each of the largest
         * pair; centre grows by 2 per round, so this ends within 16384 rounds
         * (in practice at most one) */
        for (guard = 0; m > 0 && centre < (int32_t)h[m - 1] && guard < 16384; guard++) {
            h[m - 1]--;
            centre += 2;
            sift_down(h, m - 1);
        }
        taps[m] = (uint16_t)centre;
    }
    for (k = 0; k < m; k++) {
        taps[k] = h[k];
        taps[n_taps - 1 - k] = h[k];
    }
    return LRV_OK;
}

lrv_status_t k_gauss_taps_u16_ref(int n_taps, float sigma, double *wout)
{
    double w[HALF_MAX], s = 0.0, total;
    int m, k, odd;
    double sg;
    lrv_status_t st = check_taps_args(n_taps, sigma, wout);
    if (st != LRV_OK)
        return st;
    sg = sigma > 0.0f ? (double)sigma : default_sigma(n_taps);
    odd = n_taps & 1;
    half_weights(n_taps, sg, w, &m);
    for (k = 0; k < m; k++)
        s += w[k];
    total = odd ? 1.0 + 2.0 * s : 2.0 * s;
    for (k = 0; k < m; k++) {
        wout[k] = w[k] / total;
        wout[n_taps - 1 - k] = w[k] / total;
    }
    if (odd)
        wout[m] = 1.0 / total;
    return LRV_OK;
}

/* Sum of n taps (n <= 255, so no overflow); used to bound the accumulators. */
static uint32_t taps_sum(const uint16_t *t, int n)
{
    uint32_t s = 0;
    int i;
    for (i = 0; i < n; i++)
        s += t[i];
    return s;
}

/* ---- window fractions ----------------------------------------------------- */

/* Clipped index range [lo, hi) of taps 0..n-1 at image positions o + i in
 * 0..size-1; 64-bit so any int origin is safe. */
static void clip_range(int o, int n, int size, int *lo, int *hi)
{
    int64_t l = (int64_t)o < 0 ? -(int64_t)o : 0;
    int64_t h = (int64_t)size - (int64_t)o;
    if (h > n) h = n;
    if (l > n) l = n;
    if (h < l) h = l;
    *lo = (int)l;
    *hi = (int)h;
}

static lrv_status_t check_window_args(const uint16_t *tx, int nx, const uint16_t *ty, int ny, int width,
                                      int height, const uint8_t *flags, const void *out)
{
    if (!tx || !ty || !flags || !out)
        return LRV_ERR_ARG;
    if (nx < 1 || nx > K_GAUSS_MAX_TAPS || ny < 1 || ny > K_GAUSS_MAX_TAPS || width < 1 || height < 1
        || width > K_GAUSS_MAX_DIM || height > K_GAUSS_MAX_DIM)
        return LRV_ERR_SIZE;
    if (taps_sum(tx, nx) > K_GAUSS_ONE_UQ1_15 || taps_sum(ty, ny) > K_GAUSS_ONE_UQ1_15)
        return LRV_ERR_RANGE;
    return LRV_OK;
}

/* Flag bits 0..2 spread to the 21-bit lanes 0, 21 and 42. */
#define LANE_MASK 0x1fffffu
static const uint64_t lane_of_flags[8] = {
    0u, 1u, (uint64_t)1 << 21, ((uint64_t)1 << 21) | 1u, (uint64_t)1 << 42, ((uint64_t)1 << 42) | 1u,
    ((uint64_t)1 << 42) | ((uint64_t)1 << 21), ((uint64_t)1 << 42) | ((uint64_t)1 << 21) | 1u,
};

lrv_status_t k_gauss_window3_u8(const uint16_t *taps_x, int nx, const uint16_t *taps_y, int ny,
                                int width, int height, const uint8_t *flags, int x0, int y0,
                                int32_t out_uq1_15[3])
{
    uint32_t a0 = 0, a1 = 0, a2 = 0;
    int ilo, ihi, jlo, jhi, i, j;
    lrv_status_t st = check_window_args(taps_x, nx, taps_y, ny, width, height, flags, out_uq1_15);
    if (st != LRV_OK)
        return st;
    clip_range(x0, nx, width, &ilo, &ihi);
    clip_range(y0, ny, height, &jlo, &jhi);
    for (j = jlo; j < jhi; j++) {
        const uint8_t *row = flags + (size_t)(y0 + j) * (size_t)width + (x0 + ilo);
        const uint16_t *tx = taps_x + ilo;
        uint64_t r = 0;
        uint32_t tyj = taps_y[j];
        int len = ihi - ilo;
        /* the three row sums in 21-bit lanes of one uint64: each lane stays
         * <= 32768 < 2^21, so lanes never carry into each other */
        for (i = 0; i < len; i++)
            r += (uint64_t)tx[i] * lane_of_flags[row[i] & 7u];
        /* r_c <= 32768 and sum ty <= 32768: every a <= 2^30 */
        a0 += tyj * (uint32_t)(r & LANE_MASK);
        a1 += tyj * (uint32_t)((r >> 21) & LANE_MASK);
        a2 += tyj * (uint32_t)((r >> 42) & LANE_MASK);
    }
    out_uq1_15[0] = (int32_t)((a0 + (1u << 14)) >> 15);
    out_uq1_15[1] = (int32_t)((a1 + (1u << 14)) >> 15);
    out_uq1_15[2] = (int32_t)((a2 + (1u << 14)) >> 15);
    return LRV_OK;
}

lrv_status_t k_gauss_window3_u8_ref(const uint16_t *taps_x, int nx, const uint16_t *taps_y, int ny,
                                 int width, int height, const uint8_t *flags, int x0, int y0,
                                 double out[3])
{
    double a[3] = { 0.0, 0.0, 0.0 };
    int i, j, c;
    lrv_status_t st = check_window_args(taps_x, nx, taps_y, ny, width, height, flags, out);
    if (st != LRV_OK)
        return st;
    for (j = 0; j < ny; j++) {
        int64_t y = (int64_t)y0 + j;
        if (y < 0 || y >= height)
            continue;
        for (i = 0; i < nx; i++) {
            int64_t x = (int64_t)x0 + i;
            double wgt;
            uint8_t f;
            if (x < 0 || x >= width)
                continue;
            f = flags[(size_t)y * (size_t)width + (size_t)x];
            wgt = ((double)taps_x[i] / 32768.0) * ((double)taps_y[j] / 32768.0);
            for (c = 0; c < 3; c++)
                if (f & (1u << c))
                    a[c] += wgt;
        }
    }
    for (c = 0; c < 3; c++)
        out[c] = a[c];
    return LRV_OK;
}

/* ---- dense separable blur ------------------------------------------------- */

/* Pixels per block: inner loops run over exactly SEP_BLOCK pixels so that
 * the compiler's cheapest vectorizer (gcc -O2) takes them whole. */
#define SEP_BLOCK 16

static int dims_ok(int width, int height, int n_taps)
{
    return width >= 1 && height >= 1 && width <= K_GAUSS_MAX_DIM && height <= K_GAUSS_MAX_DIM
           && n_taps >= 1 && n_taps <= K_GAUSS_MAX_TAPS;
}

size_t k_gauss_sep_u8_get_buffer_size(int width, int height, int n_taps)
{
    if (!dims_ok(width, height, n_taps))
        return 0;
    return K_GAUSS_SEP_U8_BUFFER_SIZE(width, height, n_taps);
}

static int clampi(int v, int lo, int hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static int taps_symmetric(const uint16_t *t, int n)
{
    int i;
    for (i = 0; i < n / 2; i++)
        if (t[i] != t[n - 1 - i])
            return 0;
    return 1;
}

/* One row of the horizontal pass over nb blocks: p is the row padded by
 * replication (nb * SEP_BLOCK + n - 1 bytes), dst gets Q8.8.  With symmetric
 * taps the mirrored pixels are added first (u8 + u8 <= 510) and multiplied
 * once: the same integer sum, half the multiplies. */
static void sep_hrow(const uint16_t *restrict t, int n, int sym, const uint8_t *restrict p,
                     uint16_t *restrict dst, int nb)
{
    int b, i, k;
    const int m = n / 2;
    for (b = 0; b < nb; b++) {
        const uint8_t *restrict q = p + (size_t)b * SEP_BLOCK;
        uint32_t a[SEP_BLOCK];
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
        for (k = 0; k < SEP_BLOCK; k++)
            dst[(size_t)b * SEP_BLOCK + k] = (uint16_t)((a[k] + (1u << 6)) >> 7);
    }
}

/* One output row of the vertical pass: rows[j] is the Q8.8 row tap j reads
 * (borders already replicated); the last block may be cut short by width. */
static void sep_vrow(const uint16_t *restrict t, int n, const uint16_t *const *rows,
                     uint8_t *restrict dst, int width)
{
    int b, i, k;
    const int nb = (width + SEP_BLOCK - 1) / SEP_BLOCK;
    for (b = 0; b < nb; b++) {
        const size_t o = (size_t)b * SEP_BLOCK;
        uint32_t a[SEP_BLOCK];
        uint8_t v[SEP_BLOCK];
        int cnt = width - b * SEP_BLOCK;
        for (k = 0; k < SEP_BLOCK; k++)
            a[k] = 0;
        for (i = 0; i < n; i++) {
            const uint16_t ti = t[i];
            const uint16_t *restrict si = rows[i] + o;
            if (ti == 0)
                continue;              /* exact: a zero tap adds nothing */
            /* u16 x u16 -> u32 products; the sum stays < 2^31 */
            for (k = 0; k < SEP_BLOCK; k++)
                a[k] += (uint32_t)ti * si[k];
        }
        for (k = 0; k < SEP_BLOCK; k++) {
            uint32_t r = (a[k] + (1u << 22)) >> 23;
            v[k] = (uint8_t)(r > 255u ? 255u : r);
        }
        if (cnt > SEP_BLOCK)
            cnt = SEP_BLOCK;
        for (k = 0; k < cnt; k++)
            dst[o + (size_t)k] = v[k];
    }
}

lrv_status_t k_gauss_sep_u8(const uint16_t *taps, int n_taps, int width, int height, const uint8_t *in,
                            void *scratch, size_t scratch_bytes, uint8_t *out)
{
    const uint16_t *rows[K_GAUSS_MAX_TAPS];
    uint16_t *hbuf;
    uint8_t *pad;
    int y, j, anchor, sym, nb, wp, plen;
    if (!taps || !in || !scratch || !out || ((uintptr_t)scratch & 3u) != 0)
        return LRV_ERR_ARG;
    if (!dims_ok(width, height, n_taps) || scratch_bytes < K_GAUSS_SEP_U8_BUFFER_SIZE(width, height, n_taps))
        return LRV_ERR_SIZE;
    if (taps_sum(taps, n_taps) > K_GAUSS_ONE_UQ1_15)
        return LRV_ERR_RANGE;
    nb = (width + SEP_BLOCK - 1) / SEP_BLOCK;
    wp = nb * SEP_BLOCK;                     /* row stride of hbuf */
    plen = wp + n_taps - 1;
    hbuf = (uint16_t *)scratch;
    pad = (uint8_t *)scratch + (size_t)wp * (size_t)height * 2u;
    anchor = n_taps / 2;
    sym = taps_symmetric(taps, n_taps);

    /* horizontal: u8 x u1_15 -> Q8.8; the columns past width are computed
     * from replicated pixels and never read by an output pixel */
    for (y = 0; y < height; y++) {
        const uint8_t *src = in + (size_t)y * (size_t)width;
        /* pad[x] = src[clamp(x - anchor)]: left run, the row, right run */
        memset(pad, src[0], (size_t)anchor);
        memcpy(pad + anchor, src, (size_t)width);
        memset(pad + anchor + width, src[width - 1], (size_t)(plen - anchor - width));
        sep_hrow(taps, n_taps, sym, pad, hbuf + (size_t)y * (size_t)wp, nb);
    }
    /* vertical: Q8.8 x u1_15 -> u8 */
    for (y = 0; y < height; y++) {
        for (j = 0; j < n_taps; j++)
            rows[j] = hbuf + (size_t)clampi(y + j - anchor, 0, height - 1) * (size_t)wp;
        sep_vrow(taps, n_taps, rows, out + (size_t)y * (size_t)width, width);
    }
    return LRV_OK;
}

lrv_status_t k_gauss_sep_u8_ref(const uint16_t *taps, int n_taps, int width, int height, const uint8_t *in,
                             uint8_t *out)
{
    int x, y, i, j, anchor;
    if (!taps || !in || !out)
        return LRV_ERR_ARG;
    if (!dims_ok(width, height, n_taps))
        return LRV_ERR_SIZE;
    if (taps_sum(taps, n_taps) > K_GAUSS_ONE_UQ1_15)
        return LRV_ERR_RANGE;
    anchor = n_taps / 2;
    /* direct 2-D sum per pixel: independent of the separable structure */
    for (y = 0; y < height; y++) {
        for (x = 0; x < width; x++) {
            double s = 0.0, v;
            for (j = 0; j < n_taps; j++) {
                const uint8_t *row = in + (size_t)clampi(y + j - anchor, 0, height - 1) * (size_t)width;
                double r = 0.0;
                if (taps[j] == 0)
                    continue;
                for (i = 0; i < n_taps; i++)
                    r += (double)taps[i] * (double)row[clampi(x + i - anchor, 0, width - 1)];
                s += (double)taps[j] * r;
            }
            v = floor(s / (32768.0 * 32768.0) + 0.5);
            out[(size_t)y * (size_t)width + (size_t)x] = (uint8_t)(v < 0.0 ? 0.0 : v > 255.0 ? 255.0 : v);
        }
    }
    return LRV_OK;
}
