/* k_hough_vote_s16.c - Hough voting: checks, the block rearrangement and
 * the dispatch to the block step of ctx->path; the float twin.  See
 * k_hough_vote_s16.h. */
#include "k_hough_vote_s16.h"

#include "k_hough_vote_s16_internal.h"
#include "lrv_fixed.h"

typedef void (*vote_block_fn)(const k_hough_table_t *t, k_hough_vote_block_t *b, int nb,
                              k_hough_votes_t *votes);

size_t k_hough_vote_s16_get_buffer_size(void)
{
    return K_HOUGH_VOTE_S16_BUFFER_SIZE;
}

/* The best path not above path: SSE2 for SSE2 and AVX2 on x86, else the
 * portable C. */
static vote_block_fn pick_block(lrv_path_t path)
{
    switch ((int)path) {
#if LRV_BUILD_X86
    case LRV_PATH_SSE2:
    case LRV_PATH_AVX2:
        return k_hough_vote_block_sse2;
#endif
    default:
        return k_hough_vote_block_portable;
    }
}

/* Points start .. start + nb - 1 into b, the lanes up to the next multiple
 * of 8 at the origin. */
static void load_block(k_hough_vote_block_t *b, const int16_t *xyz_mm, int32_t start, int nb)
{
    int p, n8 = (nb + 7) & ~7;
    for (p = 0; p < n8; p++) {
        const int16_t *q = xyz_mm + 3 * ((size_t)start + (size_t)(p < nb ? p : 0));
        int on = p < nb;
        b->xy[2 * p] = on ? q[0] : 0;
        b->xy[2 * p + 1] = on ? q[1] : 0;
        b->z0[2 * p] = on ? q[2] : 0;
        b->z0[2 * p + 1] = 0;
    }
}

lrv_status_t k_hough_vote_s16(const k_ctx_t *ctx, const k_hough_table_t *t, const int16_t *xyz_mm,
                              int32_t n_points, k_hough_votes_t *votes)
{
    k_hough_vote_block_t *b;
    vote_block_fn block;
    lrv_status_t st;
    int32_t start;
    if (!ctx || !t || !votes || (n_points > 0 && !xyz_mm))
        return LRV_ERR_ARG;
    st = k_ctx_check(ctx, K_HOUGH_VOTE_S16_BUFFER_SIZE, K_HOUGH_VOTE_S16_BUFFER_ALIGN);
    if (st != LRV_OK)
        return st;
    if (n_points < 0)
        return LRV_ERR_SIZE;
    if (!k_hough_table_ready(t))
        return LRV_ERR_STATE;
    b = (k_hough_vote_block_t *)ctx->buf;
    block = pick_block(ctx->path);
    for (start = 0; start < n_points; start += K_HOUGH_VOTE_BLOCK) {
        int nb = n_points - start < K_HOUGH_VOTE_BLOCK ? (int)(n_points - start) : K_HOUGH_VOTE_BLOCK;
        load_block(b, xyz_mm, start, nb);
        block(t, b, nb, votes);
    }
    return LRV_OK;
}

lrv_status_t k_hough_vote_s16_ref(const k_hough_table_t *t, const int16_t *xyz_mm, int32_t n_points,
                                  k_hough_votes_t *votes)
{
    double range, nrm[3];
    int32_t p;
    int i, j;
    if (!t || !votes || (n_points > 0 && !xyz_mm))
        return LRV_ERR_ARG;
    if (n_points < 0)
        return LRV_ERR_SIZE;
    if (!k_hough_table_ready(t))
        return LRV_ERR_STATE;
    range = (double)t->off_max_mm - (double)t->off_min_mm;
    for (i = 0; i < K_HOUGH_BINS; i++)
        for (j = 0; j < K_HOUGH_BINS; j++) {
            uint16_t *row = votes->v + (size_t)(i * K_HOUGH_BINS + j) * K_HOUGH_BINS;
            k_hough_normal_get(t->slope_max, i, j, nrm);
            for (p = 0; p < n_points; p++) {
                const int16_t *q = xyz_mm + 3 * (size_t)p;
                double d = -(nrm[0] * q[0] + nrm[1] * q[1] + nrm[2] * q[2]);
                double f = (d - (double)t->off_min_mm) * (double)K_HOUGH_BINS / range;
                int k;
                if (!(f >= 0.0 && f < (double)K_HOUGH_BINS))
                    continue;
                k = (int)f;
                row[k] = lrv_sat_s32_to_u16((int32_t)row[k] + 1);
            }
        }
    return LRV_OK;
}
