/* k_speckle_s16.c - speckle filter (cv::filterSpeckles' definition) and its
 * simple twin; see k_speckle_s16.h. */
#include "k_speckle_s16.h"

#include <string.h>

enum { ST_FREE = 0, ST_OPEN = 1, ST_LARGE = 2 };

static int params_ok(const k_speckle_params_t *p)
{
    return p->max_size >= 0 && p->max_size <= K_SPECKLE_MAX_SIZE && p->max_diff_q11_4 >= 0 &&
           p->max_diff_q11_4 <= 65535;
}

/* 1 if the na bytes at a and the nb bytes at b share a byte (na, nb > 0). */
static int overlaps(const void *a, size_t na, const void *b, size_t nb)
{
    const uintptr_t ua = (uintptr_t)a, ub = (uintptr_t)b;
    return ua >= ub ? ua - ub < nb : ub - ua < na;
}

/* The checks of k_speckle_s16.h in their order; twin: the scratch of
 * k_speckle_s16_ref. */
static lrv_status_t check(const k_ctx_t *ctx, const k_speckle_params_t *p, k_dims_t dims,
                          const int16_t *disp, int twin)
{
    size_t n, need;
    lrv_status_t st;
    if (!ctx || !p || !disp || !ctx->buf)
        return LRV_ERR_ARG;
    if (!k_dims_ok(dims, K_SPECKLE_MAX_DIM))
        return LRV_ERR_SIZE;
    n = (size_t)dims.w * (size_t)dims.h;
    if (ctx->size > 0u && overlaps(ctx->buf, ctx->size, disp, n * sizeof disp[0]))
        return LRV_ERR_ARG;
    need = twin ? K_SPECKLE_S16_REF_BUFFER_SIZE(dims.w, dims.h) : K_SPECKLE_S16_BUFFER_SIZE(dims.w, dims.h);
    st = k_ctx_check(ctx, need, 1u);
    if (st != LRV_OK)
        return st;
    return params_ok(p) ? LRV_OK : LRV_ERR_RANGE;
}

size_t k_speckle_s16_get_buffer_size(const k_speckle_params_t *p, k_dims_t dims)
{
    if (!p || !params_ok(p) || !k_dims_ok(dims, K_SPECKLE_MAX_DIM))
        return 0;
    return K_SPECKLE_S16_BUFFER_SIZE(dims.w, dims.h);
}

static uint32_t *align4(void *scratch)
{
    uint8_t *at = (uint8_t *)scratch;
    at += (4u - ((uintptr_t)at & 3u)) & 3u;
    return (uint32_t *)(void *)at;
}

/* 1 if value b joins value a (both already known valid) */
static int joins(int a, int b, int max_diff)
{
    int dd = a - b;
    return (dd < 0 ? -dd : dd) <= max_diff;
}

/* One call's map, state bytes, queue and settings. */
typedef struct {
    int16_t *d;
    uint8_t *st;
    uint32_t *q;
    int w, h, maxd;
    size_t max_size;
} spk_t;

/* Neighbour ni (packed position pk) of a pixel of value v: joins the fill
 * if it is a free pixel of the blob.  1 if the blob is now known large (the
 * neighbour is in a large blob, or the queue has max_size + 1 pixels). */
static int visit(spk_t *s, int v, size_t ni, uint32_t pk, size_t *len)
{
    if (s->d[ni] < 0 || !joins(v, s->d[ni], s->maxd))
        return 0;
    if (s->st[ni] == ST_LARGE)
        return 1;
    if (s->st[ni] != ST_FREE)
        return 0;
    s->st[ni] = ST_OPEN;
    s->q[(*len)++] = pk;                 /* len <= max_size + 1 <= the queue's length */
    return *len > s->max_size;
}

/* Breadth-first fill from the free valid pixel (x, y), stopped as soon as
 * the blob is known large; its *len visited pixels are left in the queue.
 * 1 if the blob is large. */
static int fill(spk_t *s, int x, int y, size_t *len)
{
    size_t head = 0;
    int large;
    *len = 0;
    s->q[(*len)++] = ((uint32_t)y << 16) | (uint32_t)x;
    s->st[(size_t)y * (size_t)s->w + (size_t)x] = ST_OPEN;
    large = *len > s->max_size;
    while (!large && head < *len) {
        const uint32_t c = s->q[head++];
        const int cx = (int)(c & 0xffffu), cy = (int)(c >> 16);
        const size_t ci = (size_t)cy * (size_t)s->w + (size_t)cx;
        const int v = s->d[ci];
        /* the order does not matter; OpenCV's: down, up, right, left */
        large = cy + 1 < s->h && visit(s, v, ci + (size_t)s->w, c + 0x10000u, len);
        large = large || (cy > 0 && visit(s, v, ci - (size_t)s->w, c - 0x10000u, len));
        large = large || (cx + 1 < s->w && visit(s, v, ci + 1u, c + 1u, len));
        large = large || (cx > 0 && visit(s, v, ci - 1u, c - 1u, len));
    }
    return large;
}

/* The raster scan's step at (x, y). */
static void scan_pixel(spk_t *s, int x, int y)
{
    const size_t seed = (size_t)y * (size_t)s->w + (size_t)x, w = (size_t)s->w;
    const int v0 = s->d[seed];
    size_t len, i;
    int large;
    if (v0 < 0 || s->st[seed] != ST_FREE)
        return;
    /* joined to a blob already found large on the left or above, so in it
     * (most pixels of a large blob end here) */
    if ((x > 0 && s->st[seed - 1u] == ST_LARGE && s->d[seed - 1u] >= 0 &&
         joins(v0, s->d[seed - 1u], s->maxd)) ||
        (y > 0 && s->st[seed - w] == ST_LARGE && s->d[seed - w] >= 0 && joins(v0, s->d[seed - w], s->maxd))) {
        s->st[seed] = ST_LARGE;
        return;
    }
    large = fill(s, x, y, &len);
    for (i = 0; i < len; i++) {
        const size_t pi = (size_t)(s->q[i] >> 16) * w + (size_t)(s->q[i] & 0xffffu);
        if (large)
            s->st[pi] = ST_LARGE;
        else
            s->d[pi] = K_DISP_INVALID;
    }
}

lrv_status_t k_speckle_s16(const k_ctx_t *ctx, const k_speckle_params_t *p, k_dims_t dims,
                           int16_t *disp_q11_4)
{
    spk_t s;
    int x, y;
    lrv_status_t st = check(ctx, p, dims, disp_q11_4, 0);
    if (st != LRV_OK)
        return st;
    if (p->max_size == 0)
        return LRV_OK;
    s.d = disp_q11_4;
    s.w = dims.w;
    s.h = dims.h;
    s.maxd = p->max_diff_q11_4;
    s.max_size = (size_t)p->max_size;
    s.q = align4(ctx->buf);
    s.st = (uint8_t *)(s.q + K_SPECKLE__QLEN(dims.w, dims.h));
    memset(s.st, ST_FREE, (size_t)dims.w * (size_t)dims.h);
    for (y = 0; y < s.h; y++)
        for (x = 0; x < s.w; x++)
            scan_pixel(&s, x, y);
    return LRV_OK;
}

/* ---- the simple twin ------------------------------------------------------- */

lrv_status_t k_speckle_s16_ref(const k_ctx_t *ctx, const k_speckle_params_t *p, k_dims_t dims,
                               int16_t *disp_q11_4)
{
    const int w = dims.w, h = dims.h;
    uint32_t *q;
    uint8_t *done;
    size_t n, i, seed;
    lrv_status_t s = check(ctx, p, dims, disp_q11_4, 1);
    if (s != LRV_OK)
        return s;
    n = (size_t)w * (size_t)h;
    q = align4(ctx->buf);
    done = (uint8_t *)(q + n);
    memset(done, 0, n);
    for (seed = 0; seed < n; seed++) {
        size_t head = 0, len = 0;
        if (disp_q11_4[seed] < 0 || done[seed])
            continue;
        /* the whole blob: queue of pixel indices */
        q[len++] = (uint32_t)seed;
        done[seed] = 1;
        while (head < len) {
            const size_t c = q[head++];
            const int cx = (int)(c % (size_t)w), cy = (int)(c / (size_t)w);
            const int nbx[4] = { cx - 1, cx + 1, cx, cx };
            const int nby[4] = { cy, cy, cy - 1, cy + 1 };
            int k;
            for (k = 0; k < 4; k++) {
                size_t ni;
                int dd;
                if (nbx[k] < 0 || nbx[k] >= w || nby[k] < 0 || nby[k] >= h)
                    continue;
                ni = (size_t)nby[k] * (size_t)w + (size_t)nbx[k];
                dd = (int)disp_q11_4[ni] - (int)disp_q11_4[c];
                if (done[ni] || disp_q11_4[ni] < 0 || dd > p->max_diff_q11_4 || -dd > p->max_diff_q11_4)
                    continue;
                done[ni] = 1;
                q[len++] = (uint32_t)ni;
            }
        }
        /* invalidating now is safe: an invalidated pixel's whole blob is done */
        if (len <= (size_t)p->max_size)
            for (i = 0; i < len; i++)
                disp_q11_4[q[i]] = K_DISP_INVALID;
    }
    return LRV_OK;
}
