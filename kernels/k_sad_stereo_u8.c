/* k_sad_stereo_u8.c - SAD block-matching stereo: the argument checks, the
 * dispatch on ctx->path and the path-independent row driver (ring of
 * prefiltered rows, left-right check, sub-pixel, speckle step); see
 * k_sad_stereo_u8.h.  The steps with SIMD twins are in
 * k_sad_stereo_u8_portable.c and k_sad_stereo_u8_{sse2,avx2,neon}.c, the
 * float twin in k_sad_stereo_u8_ref.c. */
#include "k_sad_stereo_u8_internal.h"

#include <string.h>

#include "lrv_fixed.h"

/* The scratch figures k_sad_stereo_u8.h quotes. */
_Static_assert(K_SAD_STEREO__MATCH_BYTES(512, 64, 9) == 139584u, "matching scratch, 512x384x64, block 9");
_Static_assert(K_SAD_STEREO__MATCH_BYTES(160, 32, 9) == 25408u, "matching scratch, 160x120x32, block 9");
_Static_assert(K_SPECKLE_S16_BUFFER_SIZE(512, 384) == 212996u, "speckle scratch, 512x384");
_Static_assert(K_SPECKLE_S16_BUFFER_SIZE(160, 120) == 35588u, "speckle scratch, 160x120");
_Static_assert(K_SAD_STEREO_U8_BUFFER_SIZE(512, 384, 64, 9) == 212996u, "scratch, 512x384x64, block 9");
_Static_assert(K_SAD_STEREO_U8_BUFFER_SIZE(160, 120, 32, 9) == 35588u, "scratch, 160x120x32, block 9");
/* Step 2's bound: the largest SAD, block^2 * 2 cap, fits the u16 sums. */
_Static_assert(21 * 21 * 2 * 63 <= 0xffff, "SAD accumulator");

/* ---- checks ---------------------------------------------------------------- */

static int ok_params(const k_sad_stereo_params_t *p)
{
    return p->num_disp >= 16 && p->num_disp <= 128 && p->num_disp % 16 == 0 &&
           p->block >= 5 && p->block <= 21 && p->block % 2 == 1 &&
           p->prefilter_cap >= 1 && p->prefilter_cap <= 63 &&
           p->texture_threshold >= 0 && p->texture_threshold <= 65535 &&
           p->uniqueness_pct <= 1000 && p->lr_max_diff < p->num_disp &&
           p->speckle_size >= 0 && p->speckle_size <= K_SPECKLE_MAX_SIZE &&
           p->speckle_diff_q11_4 >= 0 && p->speckle_diff_q11_4 <= 65535;
}

/* dims against valid parameters (dims already within K_SAD_STEREO_MAX_DIM). */
static int ok_size(const k_sad_stereo_params_t *p, k_dims_t dims)
{
    return dims.w > p->num_disp + p->block && dims.h > p->block;
}

/* Scratch the call needs: the matching's, or the larger of it and the
 * speckle filter's (which reuses the same bytes afterwards). */
static size_t need_bytes(const k_sad_stereo_params_t *p, k_dims_t dims)
{
    size_t m = K_SAD_STEREO__MATCH_BYTES(dims.w, p->num_disp, p->block);
    size_t s = p->speckle_size > 0 ? K_SPECKLE_S16_BUFFER_SIZE(dims.w, dims.h) : 0u;
    return m > s ? m : s;
}

/* 1 if the na bytes at a and the nb bytes at b share a byte (na, nb > 0). */
static int overlaps(const void *a, size_t na, const void *b, size_t nb)
{
    const uintptr_t ua = (uintptr_t)a, ub = (uintptr_t)b;
    return ua >= ub ? ua - ub < nb : ub - ua < na;
}

size_t k_sad_stereo_u8_get_buffer_size(const k_sad_stereo_params_t *p, k_dims_t dims)
{
    if (!p || !ok_params(p) || !k_dims_ok(dims, K_SAD_STEREO_MAX_DIM) || !ok_size(p, dims))
        return 0;
    return need_bytes(p, dims);
}

lrv_status_t k_sad_stereo_args_check(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                                     const uint8_t *left, const uint8_t *right, const int16_t *disp)
{
    size_t n, nd;
    int pok;
    lrv_status_t st;
    if (!ctx || !p || !left || !right || !disp || !ctx->buf)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_SAD_STEREO_MAX_DIM))
        return LRV_ERR_SIZE;
    n = (size_t)dims.w * (size_t)dims.h;
    nd = n * sizeof disp[0];
    if (overlaps(disp, nd, left, n) || overlaps(disp, nd, right, n) ||
        (ctx->size > 0u && (overlaps(ctx->buf, ctx->size, left, n) || overlaps(ctx->buf, ctx->size, right, n) ||
                            overlaps(ctx->buf, ctx->size, disp, nd))))
        return LRV_ERR_ARG;
    /* the size checks that depend on the parameters need valid ones */
    pok = ok_params(p);
    if (pok && !ok_size(p, dims))
        return LRV_ERR_SIZE;
    st = k_ctx_check(ctx, pok ? need_bytes(p, dims) : 0u, 1u);
    if (st != LRV_OK)
        return st;
    return pok ? LRV_OK : LRV_ERR_RANGE;
}

lrv_status_t k_sad_stereo_speckle_apply(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                                        int16_t *disp)
{
    k_speckle_params_t sp;
    if (p->speckle_size <= 0)
        return LRV_OK;
    sp.max_size = p->speckle_size;
    sp.max_diff_q11_4 = p->speckle_diff_q11_4;
    return k_speckle_s16(ctx, &sp, dims, disp);
}

/* ---- dispatch -------------------------------------------------------------- */

typedef struct {
    void (*sweep)(const k_sad_stereo_sweep_t *);
    void (*select)(const k_sad_stereo_select_t *);
    void (*prefilter)(const k_sad_stereo_prefilter_t *);
} path_fns_t;

/* The best path not above path that this build has (K_SAD_STEREO_U8_PATHS);
 * a path of another architecture gets the portable C. */
static void pick(lrv_path_t path, path_fns_t *f)
{
    f->sweep = k_sad_stereo_sweep_portable;
    f->select = k_sad_stereo_select_portable;
    f->prefilter = k_sad_stereo_prefilter_portable;
    switch ((int)path) {
#if LRV_BUILD_X86
    case LRV_PATH_AVX2:
        f->sweep = k_sad_stereo_sweep_avx2;
        f->select = k_sad_stereo_select_avx2;
        f->prefilter = k_sad_stereo_prefilter_avx2;
        break;
    case LRV_PATH_SSE2:
        f->sweep = k_sad_stereo_sweep_sse2;
        f->select = k_sad_stereo_select_sse2;
        f->prefilter = k_sad_stereo_prefilter_sse2;
        break;
#endif
#if LRV_BUILD_NEON
    case LRV_PATH_NEON:
        f->sweep = k_sad_stereo_sweep_neon;
        f->select = k_sad_stereo_select_neon;
        f->prefilter = k_sad_stereo_prefilter_neon;
        break;
#endif
    default:
        break;
    }
}

/* ---- scratch layout -------------------------------------------------------- */

typedef struct {
    uint8_t *ring_l, *ring_r;   /* (block + 1) rows each, pitch */
    uint8_t *flat;              /* one row of cap */
    uint16_t *col, *sad, *rm, *rmin, *texcol, *tex;
    int16_t *dsel;
    size_t pitch;
} layout_t;

static uint8_t *take(uint8_t **at, size_t bytes)
{
    uint8_t *p = *at;
    *at += K_SAD_STEREO__AL(bytes);
    return p;
}

/* Carves K_SAD_STEREO__MATCH_BYTES out of scratch, every part 64-byte aligned. */
static void plan(const k_sad_stereo_params_t *p, int w, void *scratch, layout_t *L)
{
    size_t nd = (size_t)p->num_disp, uw = (size_t)w, rows = (size_t)p->block + 1u;
    uint8_t *at = (uint8_t *)scratch;
    at += (64u - ((uintptr_t)at & 63u)) & 63u;
    L->pitch = K_SAD_STEREO__AL(uw + 64u);
    L->ring_l = take(&at, L->pitch * rows);
    L->ring_r = take(&at, L->pitch * rows);
    L->flat = take(&at, uw + 64u);
    L->col = (uint16_t *)(void *)take(&at, (uw - nd + 2u) * nd * 2u);
    L->sad = (uint16_t *)(void *)take(&at, uw * nd * 2u);
    L->rm = (uint16_t *)(void *)take(&at, (nd + 16u) * 2u);
    L->rmin = (uint16_t *)(void *)take(&at, uw * 2u);
    L->texcol = (uint16_t *)(void *)take(&at, uw * 2u);
    L->tex = (uint16_t *)(void *)take(&at, uw * 2u);
    L->dsel = (int16_t *)(void *)take(&at, uw * 2u);
}

/* ---- the common per-row finish: left-right check, sub-pixel ------------- */

/* Left-right check and sub-pixel refinement of left pixel x whose best
 * disparity is d. */
static int16_t finish_pixel(const k_sad_stereo_params_t *p, int x0, int x1, const uint16_t *sad,
                            const uint16_t *rmin, int x, int d)
{
    const int nd = p->num_disp;
    const uint16_t *s = sad + (size_t)(x - x0) * (size_t)nd;
    int32_t c1 = s[d], q = 0;
    if (p->lr_max_diff >= 0) {
        /* the least right-view cost of xr within the tolerance of d */
        int xr = x - d, lo = d - p->lr_max_diff, hi = d + p->lr_max_diff, dd;
        int32_t m = c1;
        const ptrdiff_t base = (ptrdiff_t)(xr - x0) * nd;   /* cost (xr + dd, dd) at base + dd (nd + 1) */
        lo = lo < 0 ? 0 : lo;
        lo = lo < x0 - xr ? x0 - xr : lo;
        hi = hi > nd - 1 ? nd - 1 : hi;
        hi = hi > x1 - xr ? x1 - xr : hi;
        for (dd = lo; dd <= hi; dd++) {
            int32_t v = sad[base + (ptrdiff_t)dd * (nd + 1)];
            m = v < m ? v : m;
        }
        if (m > (int32_t)rmin[xr])
            return K_DISP_INVALID;
    }
    if (d > 0 && d < nd - 1) {
        int32_t c0 = s[d - 1], c2 = s[d + 1], b = c0 + c2 - 2 * c1;
        if (b > 0) {
            /* |c0 - c2| <= b (c1 is the least), so q is in 0..8 */
            q = (int32_t)lrv_udiv_round_u64(8u * (uint64_t)(c0 > c2 ? c0 - c2 : c2 - c0), (uint64_t)b);
            q = c0 < c2 ? -q : q;
        }
    }
    return (int16_t)(16 * d + q);
}

/* ---- the row driver -------------------------------------------------------- */

/* One call: its steps, scratch layout, step arguments, images and map. */
typedef struct {
    path_fns_t f;
    layout_t L;
    k_sad_stereo_sweep_t sw;
    k_sad_stereo_select_t se;
    const k_sad_stereo_params_t *p;
    const uint8_t *left, *right;
    int16_t *disp;
    int w, h, r, ring;            /* ring = block + 1 rows */
} run_t;

static void run_init(run_t *R, const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims)
{
    const int nd = p->num_disp, cap = p->prefilter_cap, w = dims.w;
    int j;
    pick(ctx->path, &R->f);
    R->p = p;
    R->w = w;
    R->h = dims.h;
    R->r = p->block / 2;
    R->ring = p->block + 1;
    plan(p, w, ctx->buf, &R->L);
    /* The row that "leaves" before the first output row: all cap, so both
     * its cost |cap - cap| and its texture |cap - cap| are 0. */
    memset(R->L.flat, cap, (size_t)w + 64u);
    memset(R->L.col, 0, (size_t)(w - nd + 2) * (size_t)nd * sizeof R->L.col[0]);
    memset(R->L.texcol, 0, (size_t)w * sizeof R->L.texcol[0]);
    for (j = 0; j < 16; j++)
        R->L.rm[j] = K_SAD_STEREO__U16_INF;
    R->sw.nd = nd; R->sw.r = R->r; R->sw.w = w; R->sw.x0 = nd - 1 + R->r; R->sw.x1 = w - 1 - R->r;
    R->sw.cap = cap;
    R->sw.col = R->L.col; R->sw.rm = R->L.rm; R->sw.rmin = R->L.rmin;
    R->sw.texcol = R->L.texcol; R->sw.tex = R->L.tex;
    R->se.nd = nd; R->se.x0 = R->sw.x0; R->se.x1 = R->sw.x1;
    R->se.tex_thr = p->texture_threshold; R->se.uniq_pct = p->uniqueness_pct;
    R->se.sad = R->L.sad; R->se.tex = R->L.tex; R->se.dsel = R->L.dsel;
}

/* Prefilters grey row y of img into out. */
static void prefilter_row(const run_t *R, const uint8_t *img, int y, int reversed, uint8_t *out)
{
    k_sad_stereo_prefilter_t a;
    a.w = R->w;
    a.cap = R->p->prefilter_cap;
    a.reversed = reversed;
    a.above = img + (size_t)(y > 0 ? y - 1 : y + 1) * (size_t)R->w;   /* reflected: h > 1 */
    a.row = img + (size_t)y * (size_t)R->w;
    a.below = img + (size_t)(y < R->h - 1 ? y + 1 : y - 1) * (size_t)R->w;
    a.out = out;
    R->f.prefilter(&a);
}

/* Row y of both images into its ring slots, as the sweep's entering rows. */
static void enter_row(run_t *R, int y)
{
    uint8_t *pl = R->L.ring_l + (size_t)(y % R->ring) * R->L.pitch;
    uint8_t *pr = R->L.ring_r + (size_t)(y % R->ring) * R->L.pitch;
    prefilter_row(R, R->left, y, 0, pl);
    prefilter_row(R, R->right, y, 1, pr);
    R->sw.l_in = pl;
    R->sw.r_in = pr;
}

static void fill_invalid(int16_t *row, int n)
{
    int i;
    for (i = 0; i < n; i++)
        row[i] = K_DISP_INVALID;
}

/* Output row y, r <= y < h - r: row y + r enters the column sums and row
 * y - r - 1 leaves them (the flat row while that is above the image). */
static void run_row(run_t *R, int y)
{
    const int yout = y - R->r - 1, x0 = R->sw.x0, x1 = R->sw.x1;
    int16_t *out = R->disp + (size_t)y * (size_t)R->w;
    int x;
    enter_row(R, y + R->r);
    R->sw.sad = R->L.sad;
    R->sw.l_out = yout >= 0 ? R->L.ring_l + (size_t)(yout % R->ring) * R->L.pitch : R->L.flat;
    R->sw.r_out = yout >= 0 ? R->L.ring_r + (size_t)(yout % R->ring) * R->L.pitch : R->L.flat;
    R->f.sweep(&R->sw);
    R->f.select(&R->se);
    fill_invalid(out, x0);
    for (x = x0; x <= x1; x++)
        out[x] = R->L.dsel[x] < 0 ? K_DISP_INVALID
                                  : finish_pixel(R->p, x0, x1, R->L.sad, R->L.rmin, x, R->L.dsel[x]);
    fill_invalid(out + x1 + 1, R->w - 1 - x1);
}

lrv_status_t k_sad_stereo_u8(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                             const uint8_t *left, const uint8_t *right, int16_t *disp_q11_4)
{
    run_t R;
    int y, j;
    lrv_status_t st = k_sad_stereo_args_check(ctx, p, dims, left, right, disp_q11_4);
    if (st != LRV_OK)
        return st;
    run_init(&R, ctx, p, dims);
    R.left = left;
    R.right = right;
    R.disp = disp_q11_4;
    for (y = 0; y < R.r; y++)
        fill_invalid(disp_q11_4 + (size_t)y * (size_t)R.w, R.w);
    /* rows 0 .. 2r-1 into the column sums; row 2r enters with the first output row */
    for (j = 0; j < p->block - 1; j++) {
        enter_row(&R, j);
        R.sw.l_out = R.L.flat;
        R.sw.r_out = R.L.flat;
        R.sw.sad = NULL;
        R.f.sweep(&R.sw);
    }
    for (y = R.r; y < R.h - R.r; y++)
        run_row(&R, y);
    for (y = R.h - R.r; y < R.h; y++)
        fill_invalid(disp_q11_4 + (size_t)y * (size_t)R.w, R.w);
    return k_sad_stereo_speckle_apply(ctx, p, dims, disp_q11_4);
}
