/* k_sad_stereo_u8.c - SAD block-matching stereo: the driver, the portable C
 * path, and the float twin; see k_sad_stereo_u8.h.  The SIMD paths of the
 * two inner loops (cost sweep, choice) are in k_sad_stereo_u8_{sse2,avx2,
 * neon}.c. */
#include "k_sad_stereo_u8.h"
#include "lrv_simd.h"

#include <string.h>

#define U16_INF 0xffffu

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

/* Scratch the call needs: the matching's, or the larger of it and the
 * speckle filter's (which reuses the same bytes afterwards). */
static size_t need_bytes(const k_sad_stereo_params_t *p, int width, int height)
{
    size_t m = K_SAD_STEREO__MATCH_BYTES(width, p->num_disp, p->block);
    size_t s = p->speckle_size > 0 ? K_SPECKLE_S16_BUFFER_SIZE(width, height) : 0u;
    return m > s ? m : s;
}

static int ok_size(const k_sad_stereo_params_t *p, int width, int height)
{
    return width > p->num_disp + p->block && height > p->block &&
           width <= K_SAD_STEREO_MAX_DIM && height <= K_SAD_STEREO_MAX_DIM;
}

size_t k_sad_stereo_u8_get_buffer_size(const k_sad_stereo_params_t *p, int width, int height)
{
    if (!p || !ok_params(p) || !ok_size(p, width, height))
        return 0;
    return need_bytes(p, width, height);
}

/* ---- scratch layout ------------------------------------------------------ */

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

/* ---- prefilter ----------------------------------------------------------- */

void k_sad_stereo_prefilter_portable(const k_sad_stereo_prefilter_t *a)
{
    const uint8_t *u = a->above, *m = a->row, *v = a->below;
    int x, w = a->w, cap = a->cap;
    a->out[0] = a->out[w - 1] = (uint8_t)cap;
    for (x = 1; x < w - 1; x++) {
        int s = (u[x + 1] - u[x - 1]) + 2 * (m[x + 1] - m[x - 1]) + (v[x + 1] - v[x - 1]);
        s = s < -cap ? -cap : s > cap ? cap : s;
        a->out[a->reversed ? w - 1 - x : x] = (uint8_t)(s + cap);
    }
}

/* ---- portable inner loops ------------------------------------------------ */

static void col_update(const k_sad_stereo_sweep_t *a, int x, uint16_t *c)
{
    int d, nd = a->nd, cap = a->cap;
    int li = a->l_in[x], lo = a->l_out[x];
    const uint8_t *ri = a->r_in + (a->w - 1 - x), *ro = a->r_out + (a->w - 1 - x);
    int ti = li > cap ? li - cap : cap - li, to = lo > cap ? lo - cap : cap - lo;
    for (d = 0; d < nd; d++) {
        int di = li - ri[d], dout = lo - ro[d];
        di = di < 0 ? -di : di;
        dout = dout < 0 ? -dout : dout;
        c[d] = (uint16_t)(c[d] + di - dout);
    }
    a->texcol[x] = (uint16_t)(a->texcol[x] + ti - to);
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
        rm[d] = U16_INF;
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
        rm[0] = U16_INF;
        for (d = 0; d < nd; d++)
            rm[d] = s[d] < rm[d] ? s[d] : rm[d];
    }
    for (d = 0; d < nd; d++)
        a->rmin[a->x1 - d] = rm[d];
}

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
            thr = best * (uint32_t)(100 + a->uniq_pct) / 100u;
            for (d = 0; d < nd; d++)
                if ((d < bd - 1 || d > bd + 1) && s[d] <= thr)
                    ok = 0;
        }
        a->dsel[x] = (int16_t)(ok ? bd : -1);
    }
}

/* ---- paths ----------------------------------------------------------------- */

typedef struct {
    void (*sweep)(const k_sad_stereo_sweep_t *);
    void (*select)(const k_sad_stereo_select_t *);
    void (*prefilter)(const k_sad_stereo_prefilter_t *);
} path_fns_t;


int k_sad_stereo_path_available(k_sad_stereo_path_t path)
{
    switch (path) {
    case K_SAD_STEREO_PATH_AUTO:
    case K_SAD_STEREO_PATH_PORTABLE:
        return 1;
    case K_SAD_STEREO_PATH_SSE2:
        return lrv_path_offered(LRV_PATH_SSE2);
    case K_SAD_STEREO_PATH_AVX2:
        return lrv_path_offered(LRV_PATH_AVX2);
    case K_SAD_STEREO_PATH_NEON:
        return lrv_path_offered(LRV_PATH_NEON);
    default:
        return 0;
    }
}

k_sad_stereo_path_t k_sad_stereo_path_auto(void)
{
    if (k_sad_stereo_path_available(K_SAD_STEREO_PATH_AVX2)) return K_SAD_STEREO_PATH_AVX2;
    if (k_sad_stereo_path_available(K_SAD_STEREO_PATH_SSE2)) return K_SAD_STEREO_PATH_SSE2;
    if (k_sad_stereo_path_available(K_SAD_STEREO_PATH_NEON)) return K_SAD_STEREO_PATH_NEON;
    return K_SAD_STEREO_PATH_PORTABLE;
}

static void pick(k_sad_stereo_path_t path, path_fns_t *f)
{
    f->sweep = k_sad_stereo_sweep_portable;
    f->select = k_sad_stereo_select_portable;
    f->prefilter = k_sad_stereo_prefilter_portable;
    switch (path) {
#if LRV_BUILD_X86
    case K_SAD_STEREO_PATH_SSE2:
        f->sweep = k_sad_stereo_sweep_sse2;
        f->select = k_sad_stereo_select_sse2;
        f->prefilter = k_sad_stereo_prefilter_sse2;
        break;
    case K_SAD_STEREO_PATH_AVX2:
        f->sweep = k_sad_stereo_sweep_avx2;
        f->select = k_sad_stereo_select_avx2;
        f->prefilter = k_sad_stereo_prefilter_avx2;
        break;
#endif
#if LRV_BUILD_NEON
    case K_SAD_STEREO_PATH_NEON:
        f->sweep = k_sad_stereo_sweep_neon;
        f->select = k_sad_stereo_select_neon;
        f->prefilter = k_sad_stereo_prefilter_neon;
        break;
#endif
    default:
        break;
    }
}

/* ---- the common per-row finish: left-right check, sub-pixel ------------- */

/* round(8 a / b) for 0 <= a <= b, b > 0, ties up: the largest q in 0..8
 * with 16 a >= (2 q - 1) b, by a branch-free binary search (no division). */
static int32_t round_8a_over_b(int32_t a, int32_t b)
{
    int32_t u = 16 * a, q;
    q = u >= 7 * b ? 4 : 0;
    q += u >= (2 * q + 3) * b ? 2 : 0;
    q += u >= (2 * q + 1) * b ? 1 : 0;
    q += u >= (2 * q + 1) * b ? 1 : 0;
    return q;
}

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
            q = round_8a_over_b(c0 > c2 ? c0 - c2 : c2 - c0, b);
            q = c0 < c2 ? -q : q;
        }
    }
    return (int16_t)(16 * d + q);
}

/* ---- the driver ------------------------------------------------------------ */

static lrv_status_t check_args(const k_sad_stereo_params_t *p, int width, int height, const uint8_t *left,
                               const uint8_t *right, const void *scratch, size_t scratch_bytes,
                               const int16_t *disp)
{
    if (!p || !left || !right || !scratch || !disp)
        return LRV_ERR_ARG;
    if (!ok_params(p))
        return LRV_ERR_RANGE;
    if (!ok_size(p, width, height))
        return LRV_ERR_SIZE;
    if (scratch_bytes < need_bytes(p, width, height))
        return LRV_ERR_SIZE;
    return LRV_OK;
}

/* Step 8, after the whole map is made (by any path or the twin). */
static lrv_status_t speckle(const k_sad_stereo_params_t *p, int w, int h, int16_t *disp, void *scratch,
                            size_t scratch_bytes)
{
    k_speckle_params_t sp;
    if (p->speckle_size <= 0)
        return LRV_OK;
    sp.max_size = p->speckle_size;
    sp.max_diff_q11_4 = p->speckle_diff_q11_4;
    return k_speckle_s16(&sp, w, h, disp, scratch, scratch_bytes);
}

static void fill_invalid(int16_t *row, int n)
{
    int i;
    for (i = 0; i < n; i++)
        row[i] = K_DISP_INVALID;
}

/* Prefilters grey row y of img (w x h) into out. */
static void prefilter(const path_fns_t *f, const uint8_t *img, int w, int h, int y, int cap, int reversed,
                      uint8_t *out)
{
    k_sad_stereo_prefilter_t a;
    a.w = w;
    a.cap = cap;
    a.reversed = reversed;
    a.above = img + (size_t)(y > 0 ? y - 1 : y + 1) * (size_t)w;   /* reflected: h > 1 */
    a.row = img + (size_t)y * (size_t)w;
    a.below = img + (size_t)(y < h - 1 ? y + 1 : y - 1) * (size_t)w;
    a.out = out;
    f->prefilter(&a);
}

lrv_status_t k_sad_stereo_u8_path(k_sad_stereo_path_t path, const k_sad_stereo_params_t *p,
                                  int width, int height, const uint8_t *left, const uint8_t *right,
                                  void *scratch, size_t scratch_bytes, int16_t *disp_q11_4)
{
    const int w = width, h = height;
    layout_t L;
    path_fns_t f;
    k_sad_stereo_sweep_t sw;
    k_sad_stereo_select_t se;
    int nd, r, blk, cap, x0, x1, y, x, j;
    lrv_status_t st = check_args(p, width, height, left, right, scratch, scratch_bytes, disp_q11_4);
    if (st != LRV_OK)
        return st;
    if (path == K_SAD_STEREO_PATH_AUTO)
        path = k_sad_stereo_path_auto();
    if (path <= K_SAD_STEREO_PATH_AUTO || path >= K_SAD_STEREO_PATH_COUNT || !k_sad_stereo_path_available(path))
        return LRV_ERR_STATE;
    pick(path, &f);
    nd = p->num_disp;
    blk = p->block;
    r = blk / 2;
    cap = p->prefilter_cap;
    x0 = nd - 1 + r;
    x1 = w - 1 - r;
    plan(p, w, scratch, &L);
    /* The row that "leaves" before the first output row: all cap, so both
     * its cost |cap - cap| and its texture |cap - cap| are 0. */
    memset(L.flat, cap, (size_t)w + 64u);
    memset(L.col, 0, (size_t)(w - nd + 2) * (size_t)nd * sizeof L.col[0]);
    memset(L.texcol, 0, (size_t)w * sizeof L.texcol[0]);

    sw.nd = nd; sw.r = r; sw.w = w; sw.x0 = x0; sw.x1 = x1; sw.cap = cap;
    sw.col = L.col; sw.rm = L.rm; sw.rmin = L.rmin; sw.texcol = L.texcol; sw.tex = L.tex;
    for (j = 0; j < 16; j++)
        L.rm[j] = U16_INF;
    se.nd = nd; se.x0 = x0; se.x1 = x1; se.tex_thr = p->texture_threshold; se.uniq_pct = p->uniqueness_pct;
    se.sad = L.sad; se.tex = L.tex; se.dsel = L.dsel;

    for (y = 0; y < r; y++)
        fill_invalid(disp_q11_4 + (size_t)y * (size_t)w, w);
    /* rows 0 .. 2r-1 into the column sums; row 2r enters with the first output row */
    for (j = 0; j < blk - 1; j++) {
        uint8_t *pl = L.ring_l + (size_t)(j % (blk + 1)) * L.pitch;
        uint8_t *pr = L.ring_r + (size_t)(j % (blk + 1)) * L.pitch;
        prefilter(&f, left, w, h, j, cap, 0, pl);
        prefilter(&f, right, w, h, j, cap, 1, pr);
        sw.l_in = pl; sw.r_in = pr; sw.l_out = L.flat; sw.r_out = L.flat; sw.sad = NULL;
        f.sweep(&sw);
    }
    for (y = r; y < h - r; y++) {
        int yin = y + r, yout = y - r - 1;
        uint8_t *pl = L.ring_l + (size_t)(yin % (blk + 1)) * L.pitch;
        uint8_t *pr = L.ring_r + (size_t)(yin % (blk + 1)) * L.pitch;
        int16_t *out = disp_q11_4 + (size_t)y * (size_t)w;
        prefilter(&f, left, w, h, yin, cap, 0, pl);
        prefilter(&f, right, w, h, yin, cap, 1, pr);
        sw.l_in = pl; sw.r_in = pr; sw.sad = L.sad;
        sw.l_out = yout >= 0 ? L.ring_l + (size_t)(yout % (blk + 1)) * L.pitch : L.flat;
        sw.r_out = yout >= 0 ? L.ring_r + (size_t)(yout % (blk + 1)) * L.pitch : L.flat;
        f.sweep(&sw);
        f.select(&se);
        for (x = 0; x < x0; x++)
            out[x] = K_DISP_INVALID;
        for (x = x0; x <= x1; x++)
            out[x] = L.dsel[x] < 0 ? K_DISP_INVALID : finish_pixel(p, x0, x1, L.sad, L.rmin, x, L.dsel[x]);
        for (x = x1 + 1; x < w; x++)
            out[x] = K_DISP_INVALID;
    }
    for (y = h - r; y < h; y++)
        fill_invalid(disp_q11_4 + (size_t)y * (size_t)w, w);
    return speckle(p, w, h, disp_q11_4, scratch, scratch_bytes);
}

lrv_status_t k_sad_stereo_u8(const k_sad_stereo_params_t *p, int width, int height,
                             const uint8_t *left, const uint8_t *right,
                             void *scratch, size_t scratch_bytes, int16_t *disp_q11_4)
{
    return k_sad_stereo_u8_path(K_SAD_STEREO_PATH_AUTO, p, width, height, left, right, scratch,
                                scratch_bytes, disp_q11_4);
}

/* ---- the float twin ---------------------------------------------------------- */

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
static float ref_sad(const uint8_t *l, const uint8_t *rt, int w, int h, int r, int cap, int x, int y, int d)
{
    float s = 0.0f;
    int i, j;
    for (j = -r; j <= r; j++)
        for (i = -r; i <= r; i++) {
            float a = ref_pre(l, w, h, x + i, y + j, cap) - ref_pre(rt, w, h, x + i - d, y + j, cap);
            s += a < 0.0f ? -a : a;
        }
    return s;
}

lrv_status_t k_sad_stereo_u8_ref(const k_sad_stereo_params_t *p, int width, int height,
                                 const uint8_t *left, const uint8_t *right,
                                 void *scratch, size_t scratch_bytes, int16_t *disp_q11_4)
{
    const int w = width, h = height;
    int nd, r, cap, x0, x1, x, y, d, i, j;
    float cost[128];
    lrv_status_t st = check_args(p, width, height, left, right, scratch, scratch_bytes, disp_q11_4);
    if (st != LRV_OK)
        return st;
    nd = p->num_disp;
    r = p->block / 2;
    cap = p->prefilter_cap;
    x0 = nd - 1 + r;
    x1 = w - 1 - r;
    for (i = 0; i < w * h; i++)
        disp_q11_4[i] = K_DISP_INVALID;
    for (y = r; y < h - r; y++)
        for (x = x0; x <= x1; x++) {
            float tex = 0.0f, best;
            int bd = 0, ok = 1;
            for (j = -r; j <= r; j++)
                for (i = -r; i <= r; i++) {
                    float v = ref_pre(left, w, h, x + i, y + j, cap) - (float)cap;
                    tex += v < 0.0f ? -v : v;
                }
            if (tex < (float)p->texture_threshold)
                continue;
            for (d = 0; d < nd; d++)
                cost[d] = ref_sad(left, right, w, h, r, cap, x, y, d);
            best = cost[0];
            for (d = 1; d < nd; d++)
                if (cost[d] < best) {
                    best = cost[d];
                    bd = d;
                }
            if (p->uniqueness_pct >= 0)
                for (d = 0; d < nd; d++)
                    if ((d < bd - 1 || d > bd + 1) &&
                        !(best * (float)(100 + p->uniqueness_pct) < cost[d] * 100.0f))
                        ok = 0;
            if (!ok)
                continue;
            if (p->lr_max_diff >= 0) {
                /* the right view's costs of xr over the left pixels that have one */
                int xr = x - bd;
                float rbest = -1.0f, near = -1.0f;
                for (d = 0; d < nd; d++) {
                    float c;
                    if (xr + d < x0 || xr + d > x1)
                        continue;
                    c = ref_sad(left, right, w, h, r, cap, xr + d, y, d);
                    if (rbest < 0.0f || c < rbest) rbest = c;
                    if (d >= bd - p->lr_max_diff && d <= bd + p->lr_max_diff && (near < 0.0f || c < near))
                        near = c;
                }
                if (near > rbest)
                    continue;
            }
            {
                double q = 0.0;
                if (bd > 0 && bd < nd - 1) {
                    double c0 = cost[bd - 1], c1 = cost[bd], c2 = cost[bd + 1];
                    double den = 2.0 * (c0 + c2 - 2.0 * c1);
                    if (den > 0.0) {
                        q = 16.0 * (c0 - c2) / den;
                        q = q < 0.0 ? -(double)(int)(-q + 0.5) : (double)(int)(q + 0.5);
                    }
                }
                disp_q11_4[y * w + x] = (int16_t)(16 * bd + (int)q);
            }
        }
    return speckle(p, w, h, disp_q11_4, scratch, scratch_bytes);
}
