/* k_gauss_window3_u8.c - the weighted G/F/O fractions of one window; see
 * k_gauss_window3_u8.h for the formats, bounds and rounding. */
#include "k_gauss_window3_u8.h"

#include <stddef.h>

#include "lrv_fixed.h"

/* Clipped index range [lo, hi) of taps 0..n-1 at image positions o + i in
 * 0..size-1; 64-bit so any int32 origin is safe. */
static void clip_range(int32_t o, int32_t n, int32_t size, int32_t *lo, int32_t *hi)
{
    int64_t l = (int64_t)o < 0 ? -(int64_t)o : 0;
    int64_t h = (int64_t)size - (int64_t)o;
    if (h > n) h = n;
    if (l > n) l = n;
    if (h < l) h = l;
    *lo = (int32_t)l;
    *hi = (int32_t)h;
}

static lrv_status_t check_args(const k_gauss_window_params_t *p, k_dims_t dims, const uint8_t *flags,
                               const void *out)
{
    if (!p || !p->taps_x || !p->taps_y || !flags || !out)
        return LRV_ERR_ARG;
    if (p->nx < 1 || p->nx > K_GAUSS_MAX_TAPS || p->ny < 1 || p->ny > K_GAUSS_MAX_TAPS
        || !k_dims_ok(dims, K_GAUSS_MAX_DIM))
        return LRV_ERR_SIZE;
    if (k_gauss_taps_sum(p->taps_x, p->nx) > K_GAUSS_ONE_UQ1_15
        || k_gauss_taps_sum(p->taps_y, p->ny) > K_GAUSS_ONE_UQ1_15)
        return LRV_ERR_RANGE;
    return LRV_OK;
}

/* Flag bits 0..2 spread to the 21-bit lanes 0, 21 and 42. */
#define LANE_MASK 0x1fffffu
static const uint64_t lane_of_flags[8] = {
    0u, 1u, (uint64_t)1 << 21, ((uint64_t)1 << 21) | 1u, (uint64_t)1 << 42, ((uint64_t)1 << 42) | 1u,
    ((uint64_t)1 << 42) | ((uint64_t)1 << 21), ((uint64_t)1 << 42) | ((uint64_t)1 << 21) | 1u,
};

lrv_status_t k_gauss_window3_u8(const k_gauss_window_params_t *p, k_dims_t dims, const uint8_t *flags,
                                k_gauss_window_origin_t origin, uint16_t out_uq1_15[3])
{
    uint32_t a0 = 0, a1 = 0, a2 = 0;
    int32_t ilo, ihi, jlo, jhi, i, j;
    lrv_status_t st = check_args(p, dims, flags, out_uq1_15);
    if (st != LRV_OK)
        return st;
    clip_range(origin.x, p->nx, dims.w, &ilo, &ihi);
    clip_range(origin.y, p->ny, dims.h, &jlo, &jhi);
    if (ihi == ilo)
        jhi = jlo;                /* no column inside: nothing to add (and no row pointer formed) */
    for (j = jlo; j < jhi; j++) {
        const uint8_t *row = flags + (size_t)(origin.y + j) * (size_t)dims.w + (origin.x + ilo);
        const uint16_t *tx = p->taps_x + ilo;
        uint64_t r = 0;
        uint32_t tyj = p->taps_y[j];
        int32_t len = ihi - ilo;
        /* the three row sums in 21-bit lanes of one uint64: each lane stays
         * <= 32768 < 2^21, so lanes never carry into each other */
        for (i = 0; i < len; i++)
            r += (uint64_t)tx[i] * lane_of_flags[row[i] & 7u];
        /* r_c <= 32768 and sum ty <= 32768: every a <= 2^30 */
        a0 += tyj * (uint32_t)(r & LANE_MASK);
        a1 += tyj * (uint32_t)((r >> 21) & LANE_MASK);
        a2 += tyj * (uint32_t)((r >> 42) & LANE_MASK);
    }
    /* a <= 2^30: within the bounded rounding's domain; the result <= 32768 */
    out_uq1_15[0] = (uint16_t)lrv_rshift_round_u32_bounded(a0, 15);
    out_uq1_15[1] = (uint16_t)lrv_rshift_round_u32_bounded(a1, 15);
    out_uq1_15[2] = (uint16_t)lrv_rshift_round_u32_bounded(a2, 15);
    return LRV_OK;
}

/* a[c] += wgt for each of the three flag bits set in f. */
static void add_flags(double a[3], uint8_t f, double wgt)
{
    int c;
    for (c = 0; c < 3; c++)
        if (f & (1u << c))
            a[c] += wgt;
}

lrv_status_t k_gauss_window3_u8_ref(const k_gauss_window_params_t *p, k_dims_t dims, const uint8_t *flags,
                                    k_gauss_window_origin_t origin, double out[3])
{
    double a[3] = { 0.0, 0.0, 0.0 };
    int32_t i, j, c;
    lrv_status_t st = check_args(p, dims, flags, out);
    if (st != LRV_OK)
        return st;
    for (j = 0; j < p->ny; j++) {
        int64_t y = (int64_t)origin.y + j;
        if (y < 0 || y >= dims.h)
            continue;
        for (i = 0; i < p->nx; i++) {
            int64_t x = (int64_t)origin.x + i;
            if (x < 0 || x >= dims.w)
                continue;
            add_flags(a, flags[(size_t)y * (size_t)dims.w + (size_t)x],
                      ((double)p->taps_x[i] / 32768.0) * ((double)p->taps_y[j] / 32768.0));
        }
    }
    for (c = 0; c < 3; c++)
        out[c] = a[c];
    return LRV_OK;
}
