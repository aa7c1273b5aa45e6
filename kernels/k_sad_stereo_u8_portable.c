/* k_sad_stereo_u8_portable.c - the portable C of k_sad_stereo_u8's steps
 * that have SIMD twins: prefilter, cost sweep, choice (see
 * k_sad_stereo_u8_internal.h).  The reference every path matches bit for
 * bit; built for every target. */
#include "k_sad_stereo_u8_internal.h"

#include <string.h>

/* ---- prefilter ----------------------------------------------------------- */

void k_sad_stereo_prefilter_portable(const k_sad_stereo_prefilter_t *a)
{
    a->out[0] = a->out[a->w - 1] = (uint8_t)a->cap;
    k_sad_stereo_prefilter_tail(a, 1);
}

/* ---- cost sweep ------------------------------------------------------------ */

static void col_update(const k_sad_stereo_sweep_t *a, int x, uint16_t *c)
{
    int d, nd = a->nd, cap = a->cap;
    int li = a->l_in[x], lo = a->l_out[x];
    const uint8_t *ri = a->r_in + (a->w - 1 - x), *ro = a->r_out + (a->w - 1 - x);
    for (d = 0; d < nd; d++) {
        int di = li - ri[d], dout = lo - ro[d];
        di = di < 0 ? -di : di;
        dout = dout < 0 ? -dout : dout;
        c[d] = (uint16_t)(c[d] + di - dout);
    }
    a->texcol[x] = (uint16_t)(a->texcol[x] + k_sad_stereo_tex_of(li, cap) - k_sad_stereo_tex_of(lo, cap));
}

void k_sad_stereo_sweep_portable(const k_sad_stereo_sweep_t *a)
{
    int nd = a->nd, r = a->r, x, d;
    uint16_t *col0 = a->col - (size_t)(nd - 2) * (size_t)nd;   /* col0 + x * nd: column x */
    uint16_t *acc = a->sad, *rm = a->rm + 16;
    uint32_t t = 0;
    if (!a->sad) {
        for (x = nd - 1; x < a->w; x++)
            col_update(a, x, col0 + (size_t)x * (size_t)nd);
        return;
    }
    /* Columns left of x0's window end: update them and sum them into the
     * first row of sad (its window less its last column). */
    memset(acc, 0, (size_t)nd * sizeof acc[0]);
    for (x = nd - 1; x < a->x0 + r; x++) {
        uint16_t *c = col0 + (size_t)x * (size_t)nd;
        col_update(a, x, c);
        for (d = 0; d < nd; d++)
            acc[d] = (uint16_t)(acc[d] + c[d]);
        t += a->texcol[x];
    }
    for (d = 0; d < nd; d++)
        rm[d] = K_SAD_STEREO__U16_INF;
    for (x = a->x0; x <= a->x1; x++) {
        uint16_t *cin = col0 + (size_t)(x + r) * (size_t)nd;
        const uint16_t *cout = col0 + (size_t)(x - r - 1) * (size_t)nd;
        uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        const uint16_t *prev = x == a->x0 ? s : s - nd;
        col_update(a, x + r, cin);
        for (d = 0; d < nd; d++)
            s[d] = (uint16_t)(prev[d] + cin[d] - cout[d]);
        t += a->texcol[x + r];
        a->tex[x] = (uint16_t)t;
        t -= a->texcol[x - r];
        /* right view: lane d holds xr = x - d; shift one lane, lane nd-1 leaves */
        a->rmin[x - nd] = rm[nd - 1];
        for (d = nd - 1; d > 0; d--)
            rm[d] = rm[d - 1];
        rm[0] = K_SAD_STEREO__U16_INF;
        for (d = 0; d < nd; d++)
            rm[d] = s[d] < rm[d] ? s[d] : rm[d];
    }
    for (d = 0; d < nd; d++)
        a->rmin[a->x1 - d] = rm[d];
}

/* ---- choice ---------------------------------------------------------------- */

void k_sad_stereo_select_portable(const k_sad_stereo_select_t *a)
{
    int nd = a->nd, x, d;
    for (x = a->x0; x <= a->x1; x++) {
        const uint16_t *s = a->sad + (size_t)(x - a->x0) * (size_t)nd;
        uint32_t best, thr;
        int bd = 0, ok = 1;
        if (a->tex[x] < a->tex_thr) {
            a->dsel[x] = -1;
            continue;
        }
        best = s[0];
        for (d = 1; d < nd; d++)
            if (s[d] < best) {
                best = s[d];
                bd = d;
            }
        if (a->uniq_pct >= 0) {
            /* SAD(d) * 100 > best * (100 + pct) iff SAD(d) > floor(best * (100 + pct) / 100) */
            thr = best * (uint32_t)(100 + a->uniq_pct) / 100u;
            for (d = 0; d < nd; d++)
                if ((d < bd - 1 || d > bd + 1) && s[d] <= thr)
                    ok = 0;
        }
        a->dsel[x] = (int16_t)(ok ? bd : -1);
    }
}
