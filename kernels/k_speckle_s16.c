/* k_speckle_s16.c - speckle filter (cv::filterSpeckles' definition) and its
 * simple twin; see k_speckle_s16.h. */
#include "k_speckle_s16.h"

#include <string.h>

enum { ST_FREE = 0, ST_OPEN = 1, ST_LARGE = 2 };

static lrv_status_t check(const k_speckle_params_t *p, int width, int height, const int16_t *disp,
                          const void *scratch, size_t scratch_bytes, size_t need_if_ok)
{
    if (!p || !disp || !scratch)
        return LRV_ERR_ARG;
    if (p->max_size < 0 || p->max_size > K_SPECKLE_MAX_SIZE || p->max_diff_q11_4 < 0 || p->max_diff_q11_4 > 65535)
        return LRV_ERR_RANGE;
    if (width < 1 || height < 1 || width > K_SPECKLE_MAX_DIM || height > K_SPECKLE_MAX_DIM)
        return LRV_ERR_SIZE;
    if (scratch_bytes < need_if_ok)
        return LRV_ERR_SIZE;
    return LRV_OK;
}

static int dims_ok(int width, int height)
{
    return width >= 1 && height >= 1 && width <= K_SPECKLE_MAX_DIM && height <= K_SPECKLE_MAX_DIM;
}

size_t k_speckle_s16_get_buffer_size(const k_speckle_params_t *p, int width, int height)
{
    if (!p || p->max_size < 0 || p->max_size > K_SPECKLE_MAX_SIZE || p->max_diff_q11_4 < 0 ||
        p->max_diff_q11_4 > 65535 || !dims_ok(width, height))
        return 0;
    return K_SPECKLE_S16_BUFFER_SIZE(width, height);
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

lrv_status_t k_speckle_s16(const k_speckle_params_t *p, int width, int height, int16_t *disp_q11_4,
                           void *scratch, size_t scratch_bytes)
{
    const int w = width, h = height;
    uint32_t *q;
    uint8_t *st;
    size_t n, i;
    int x, y, maxd;
    lrv_status_t s = check(p, width, height, disp_q11_4, scratch, scratch_bytes,
                           dims_ok(width, height) ? K_SPECKLE_S16_BUFFER_SIZE(width, height) : 0);
    if (s != LRV_OK)
        return s;
    if (p->max_size == 0)
        return LRV_OK;
    n = (size_t)w * (size_t)h;
    maxd = p->max_diff_q11_4;
    q = align4(scratch);
    st = (uint8_t *)(q + K_SPECKLE__QLEN(w, h));
    memset(st, ST_FREE, n);
    for (y = 0; y < h; y++) {
        const int16_t *row = disp_q11_4 + (size_t)y * (size_t)w;
        for (x = 0; x < w; x++) {
            const size_t seed = (size_t)y * (size_t)w + (size_t)x;
            const int v0 = row[x];
            size_t head = 0, len = 0;
            int large = 0;
            if (v0 < 0 || st[seed] != ST_FREE)
                continue;
            /* fast path: joined to a blob already found large on the left or
             * above, so in it (most pixels of a large blob end here) */
            if ((x > 0 && st[seed - 1] == ST_LARGE && row[x - 1] >= 0 && joins(v0, row[x - 1], maxd)) ||
                (y > 0 && st[seed - (size_t)w] == ST_LARGE && row[x - w] >= 0 && joins(v0, row[x - w], maxd))) {
                st[seed] = ST_LARGE;
                continue;
            }
            /* breadth-first fill; len <= max_size + 1 <= the queue's length */
            q[len++] = ((uint32_t)y << 16) | (uint32_t)x;
            st[seed] = ST_OPEN;
            large = len > (size_t)p->max_size;
            while (!large && head < len) {
                const uint32_t c = q[head++];
                const int cx = (int)(c & 0xffffu), cy = (int)(c >> 16);
                const size_t ci = (size_t)cy * (size_t)w + (size_t)cx;
                const int v = disp_q11_4[ci];
                /* the order does not matter; OpenCV's: down, up, right, left */
#define K_SPECKLE__VISIT(cond, ni, packed)                                              \
                if (!large && (cond) && disp_q11_4[ni] >= 0 && joins(v, disp_q11_4[ni], maxd)) { \
                    if (st[ni] == ST_LARGE) {                                           \
                        large = 1;                                                      \
                    } else if (st[ni] == ST_FREE) {                                     \
                        st[ni] = ST_OPEN;                                               \
                        q[len++] = (packed);                                            \
                        large = len > (size_t)p->max_size;                              \
                    }                                                                   \
                }
                K_SPECKLE__VISIT(cy + 1 < h, ci + (size_t)w, c + 0x10000u)
                K_SPECKLE__VISIT(cy > 0, ci - (size_t)w, c - 0x10000u)
                K_SPECKLE__VISIT(cx + 1 < w, ci + 1u, c + 1u)
                K_SPECKLE__VISIT(cx > 0, ci - 1u, c - 1u)
#undef K_SPECKLE__VISIT
            }
            for (i = 0; i < len; i++) {
                const size_t pi = (size_t)(q[i] >> 16) * (size_t)w + (size_t)(q[i] & 0xffffu);
                if (large)
                    st[pi] = ST_LARGE;
                else
                    disp_q11_4[pi] = K_DISP_INVALID;
            }
        }
    }
    return LRV_OK;
}

/* ---- the simple twin ------------------------------------------------------- */

lrv_status_t k_speckle_s16_ref(const k_speckle_params_t *p, int width, int height, int16_t *disp_q11_4,
                               void *scratch, size_t scratch_bytes)
{
    const int w = width, h = height;
    uint32_t *q;
    uint8_t *done;
    size_t n, i, seed;
    lrv_status_t s = check(p, width, height, disp_q11_4, scratch, scratch_bytes,
                           dims_ok(width, height) ? K_SPECKLE_S16_REF_BUFFER_SIZE(width, height) : 0);
    if (s != LRV_OK)
        return s;
    n = (size_t)w * (size_t)h;
    q = align4(scratch);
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
