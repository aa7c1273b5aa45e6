/* k_sad_stereo_u8_ref.c - the float twin of k_sad_stereo_u8 (see
 * k_sad_stereo_u8.h): the same definition with every window summed
 * directly in float; no running sums, no SIMD.  Slow; for tests. */
#include "k_sad_stereo_u8_internal.h"

#include "lrv_fixed.h"

/* The pair and the settings every window sum needs. */
typedef struct {
    const uint8_t *l, *r;
    int w, h, rad, cap;
} ref_pair_t;

/* Prefiltered pixel (x, y) of img, as a float (exact: an integer). */
static float ref_pre(const uint8_t *img, int w, int h, int x, int y, int cap)
{
    int ya = y > 0 ? y - 1 : y + 1, yc = y < h - 1 ? y + 1 : y - 1;
    float s, fc = (float)cap;
    if (x <= 0 || x >= w - 1)
        return fc;
    s = ((float)img[ya * w + x + 1] - (float)img[ya * w + x - 1]) +
        2.0f * ((float)img[y * w + x + 1] - (float)img[y * w + x - 1]) +
        ((float)img[yc * w + x + 1] - (float)img[yc * w + x - 1]);
    s = s < -fc ? -fc : s > fc ? fc : s;
    return s + fc;
}

/* SAD of left pixel (x, y) at disparity d, summed directly. */
static float ref_sad(const ref_pair_t *P, int x, int y, int d)
{
    float s = 0.0f;
    int i, j;
    for (j = -P->rad; j <= P->rad; j++)
        for (i = -P->rad; i <= P->rad; i++) {
            float a = ref_pre(P->l, P->w, P->h, x + i, y + j, P->cap) -
                      ref_pre(P->r, P->w, P->h, x + i - d, y + j, P->cap);
            s += a < 0.0f ? -a : a;
        }
    return s;
}

/* Steps 3-5 at (x, y): the best disparity, or -1 when the texture or the
 * uniqueness test fails; cost[0..num_disp-1] gets the costs. */
static int ref_best(const k_sad_stereo_params_t *p, const ref_pair_t *P, int x, int y, float *cost)
{
    const int nd = p->num_disp;
    float tex = 0.0f, best;
    int bd = 0, d, i, j;
    for (j = -P->rad; j <= P->rad; j++)
        for (i = -P->rad; i <= P->rad; i++) {
            float v = ref_pre(P->l, P->w, P->h, x + i, y + j, P->cap) - (float)P->cap;
            tex += v < 0.0f ? -v : v;
        }
    if (tex < (float)p->texture_threshold)
        return -1;
    for (d = 0; d < nd; d++)
        cost[d] = ref_sad(P, x, y, d);
    best = cost[0];
    for (d = 1; d < nd; d++)
        if (cost[d] < best) {
            best = cost[d];
            bd = d;
        }
    if (p->uniqueness_pct >= 0)
        for (d = 0; d < nd; d++)
            if ((d < bd - 1 || d > bd + 1) && !(best * (float)(100 + p->uniqueness_pct) < cost[d] * 100.0f))
                return -1;
    return bd;
}

/* Step 6 at (x, y) with best disparity bd: 1 if it passes.  The right
 * view's costs of xr = x - bd over the left pixels x0..x1 that have one. */
static int ref_lr_ok(const k_sad_stereo_params_t *p, const ref_pair_t *P, int x0, int x1, int x, int y, int bd)
{
    const int xr = x - bd;
    float rbest = -1.0f, near = -1.0f;
    int d;
    for (d = 0; d < p->num_disp; d++) {
        float c;
        if (xr + d < x0 || xr + d > x1)
            continue;
        c = ref_sad(P, xr + d, y, d);
        if (rbest < 0.0f || c < rbest)
            rbest = c;
        if (d >= bd - p->lr_max_diff && d <= bd + p->lr_max_diff && (near < 0.0f || c < near))
            near = c;
    }
    return !(near > rbest);
}

/* Step 7: 16 bd + the vertex offset in 1/16 px, rounded ties away from zero
 * (the double quotient of two integers; its ties are exact). */
static int16_t ref_subpixel(const float *cost, int nd, int bd)
{
    double q = 0.0;
    if (bd > 0 && bd < nd - 1) {
        double c0 = cost[bd - 1], c1 = cost[bd], c2 = cost[bd + 1];
        double den = 2.0 * (c0 + c2 - 2.0 * c1);
        if (den > 0.0)
            q = 16.0 * (c0 - c2) / den;
    }
    return (int16_t)(16 * bd + lrv_round_f64_s32(q));
}

lrv_status_t k_sad_stereo_u8_ref(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                                 const uint8_t *left, const uint8_t *right, int16_t *disp_q11_4)
{
    const int w = dims.w, h = dims.h;
    float cost[128];
    ref_pair_t P;
    int x0, x1, x, y, bd, i;
    lrv_status_t st = k_sad_stereo_args_check(ctx, p, dims, left, right, disp_q11_4);
    if (st != LRV_OK)
        return st;
    P.l = left;
    P.r = right;
    P.w = w;
    P.h = h;
    P.rad = p->block / 2;
    P.cap = p->prefilter_cap;
    x0 = p->num_disp - 1 + P.rad;
    x1 = w - 1 - P.rad;
    for (i = 0; i < w * h; i++)
        disp_q11_4[i] = K_DISP_INVALID;
    for (y = P.rad; y < h - P.rad; y++)
        for (x = x0; x <= x1; x++) {
            bd = ref_best(p, &P, x, y, cost);
            if (bd < 0 || (p->lr_max_diff >= 0 && !ref_lr_ok(p, &P, x0, x1, x, y, bd)))
                continue;
            disp_q11_4[y * w + x] = ref_subpixel(cost, p->num_disp, bd);
        }
    return k_sad_stereo_speckle_apply(ctx, p, dims, disp_q11_4);
}
