/* ground_planes.c - multi-plane ground estimation; see ground_planes.h. */
#include "ground_planes.h"

#include <math.h>
#include <string.h>

#include "k_hough_peak_u16.h"
#include "k_plane_dist_s16.h"
#include "k_plane_inliers_s16.h"
#include "k_plane_refit.h"
#include "lrv_assert.h"

#define GP_SEED_ZERO_SUBST 0x9e3779b9u
#define GP_REMOVE_CHUNK 1024        /* points per k_plane_dist_s16 call in the removal */

_Static_assert(sizeof(gp_state_t) <= 1887436, "gp_state_t: at most the 1.8 MiB ground_planes.h quotes");

static uint32_t xorshift32(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

static int cfg_ok(const gp_cfg_t *c)
{
    return c->max_planes >= 1 && c->max_planes <= GP_MAX_PLANES &&
           c->subset >= 16 && c->subset <= GP_MAX_SUBSET &&
           c->slope_max > 0.0f && c->slope_max <= K_HOUGH_SLOPE_MAX_LIMIT &&
           c->refit_thresh_mm >= 1 && c->refit_thresh_mm <= K_PLANE_D_MM_MAX &&
           c->refine_thresh_mm >= 1 && c->refine_thresh_mm <= K_PLANE_D_MM_MAX &&
           c->refine_passes >= 0 && c->refine_passes <= GP_MAX_REFINE_PASSES &&
           c->remove_thresh_mm >= 0 && c->remove_thresh_mm <= K_PLANE_D_MM_MAX &&
           c->min_points >= 3 && c->min_inliers >= 3 && c->min_votes >= 1;
}

lrv_status_t gp_init(gp_state_t *s, const gp_cfg_t *cfg)
{
    lrv_status_t st;
    if (!s)
        return LRV_ERR_ARG;
    s->ready = 0;
    if (!cfg)
        return LRV_ERR_ARG;
    if (!cfg_ok(cfg) || cfg->period_ns < 0)
        return LRV_ERR_RANGE;
    s->cfg = *cfg;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    st = k_hough_table_init(&s->table, cfg->slope_max, cfg->off_min_mm, cfg->off_max_mm);
    if (st == LRV_OK)
        st = k_ctx_init(&s->vote_ctx, s->vote_scratch, sizeof s->vote_scratch);
    if (st != LRV_OK)
        return st;
    s->ready = 1;
    return LRV_OK;
}

/* Stratified random subset of the m points src: ns = min(subset, m) points,
 * the j-th drawn uniformly from ranks [j m / ns, (j + 1) m / ns). */
static int pick_subset(gp_state_t *s, const int16_t *src, int m, uint32_t *rng)
{
    int ns = m < s->cfg.subset ? m : s->cfg.subset, j;
    for (j = 0; j < ns; j++) {
        uint32_t lo = (uint32_t)(((uint64_t)j * (uint32_t)m) / (uint32_t)ns);
        uint32_t hi = (uint32_t)(((uint64_t)(j + 1) * (uint32_t)m) / (uint32_t)ns);
        uint32_t r = lo + (uint32_t)(((uint64_t)xorshift32(rng) * (hi - lo)) >> 32);
        memcpy(&s->subset_xyz[3 * j], &src[3 * (size_t)r], 3 * sizeof(int16_t));
    }
    return ns;
}

/* Refit 1 around pl with refit_thresh_mm, then refine_passes refits each
 * around the previous one with refine_thresh_mm.  LRV_OK with the last
 * refit and its inlier count, or the first error. */
static lrv_status_t refit_plane(const gp_state_t *s, const int16_t *src, int m,
                                const k_plane_t *pl, k_plane_t *out, int64_t *inliers)
{
    k_plane_t p = *pl;
    int pass;
    for (pass = 0; pass <= s->cfg.refine_passes; pass++) {
        k_moments3_t acc = K_MOMENTS3_INIT;
        k_plane_inliers_params_t ip;
        lrv_status_t st;
        ip.plane = p;
        ip.thresh_mm = pass == 0 ? s->cfg.refit_thresh_mm : s->cfg.refine_thresh_mm;
        st = k_plane_inliers_s16(&ip, src, m, &acc);
        if (st != LRV_OK)
            return st;
        st = k_plane_refit(&acc, &p, NULL);
        if (st != LRV_OK)
            return st;
        *inliers = acc.n;
    }
    *out = p;
    return LRV_OK;
}

static int plane_valid(const gp_cfg_t *c, const k_plane_t *pl, int64_t inliers)
{
    double lim = (double)c->slope_max * (1.0 + 2.0 / K_HOUGH_BINS);
    double nz = pl->n[2];
    if (inliers < c->min_inliers)
        return 0;
    return nz > 0.0 && fabs((double)pl->n[0]) <= lim * nz && fabs((double)pl->n[1]) <= lim * nz;
}

/* Moves the points of src farther than remove_thresh_mm from pl to the front
 * of s->work_xyz (src may be work_xyz itself: the write index never passes
 * the read index).  Returns the count kept, or a negative status. */
static int remove_near(gp_state_t *s, const int16_t *src, int m, const k_plane_t *pl)
{
    int16_t dist[GP_REMOVE_CHUNK];
    uint8_t idx[GP_REMOVE_CHUNK];
    const k_plane_dist_params_t dp = { pl, 1 };
    int kept = 0, start;
    for (start = 0; start < m; start += GP_REMOVE_CHUNK) {
        int nb = m - start < GP_REMOVE_CHUNK ? m - start : GP_REMOVE_CHUNK, p;
        lrv_status_t st = k_plane_dist_s16(&dp, src + 3 * (size_t)start, nb, dist, idx);
        if (st != LRV_OK)
            return (int)st;
        for (p = 0; p < nb; p++) {
            int32_t dd = dist[p] < 0 ? -(int32_t)dist[p] : dist[p];
            if (dd > s->cfg.remove_thresh_mm) {
                const int16_t *q = &src[3 * (size_t)(start + p)];
                int16_t *w = &s->work_xyz[3 * (size_t)kept];
                w[0] = q[0]; w[1] = q[1]; w[2] = q[2];   /* w <= q: safe in place */
                kept++;
            }
        }
    }
    return kept;
}

/* An error after planes were found: none are reported. */
static lrv_status_t fail(gp_result_t *out, lrv_status_t st)
{
    out->n_planes = 0;
    return st;
}

/* The fit on checked arguments. */
static lrv_status_t fit(gp_state_t *s, const int16_t *xyz_mm, int n_points, gp_result_t *out)
{
    const int16_t *src = xyz_mm;
    uint32_t rng = s->cfg.seed ? s->cfg.seed : GP_SEED_ZERO_SUBST;
    int m = n_points, i;

    for (i = 0; i < s->cfg.max_planes; i++) {
        k_hough_peak_t peak;
        k_plane_t pl;
        int64_t inliers = 0;
        int ns, kept;
        lrv_status_t st;
        if (m < s->cfg.min_points)
            break;
        ns = pick_subset(s, src, m, &rng);
        memset(&s->votes, 0, sizeof s->votes);
        st = k_hough_vote_s16(&s->vote_ctx, &s->table, s->subset_xyz, ns, &s->votes);
        if (st != LRV_OK)
            return fail(out, st);
        st = k_hough_peak_u16(&s->table, &s->votes, &peak);
        if (st != LRV_OK)
            return fail(out, st);
        if (peak.votes < (uint32_t)s->cfg.min_votes)
            break;
        st = refit_plane(s, src, m, &peak.plane, &pl, &inliers);
        if (st == LRV_ERR_RANGE)
            break;                                  /* degenerate inliers */
        if (st != LRV_OK)
            return fail(out, st);
        if (!plane_valid(&s->cfg, &pl, inliers))
            break;
        out->planes[out->n_planes].plane = pl;
        out->planes[out->n_planes].inliers = (int32_t)inliers;
        out->planes[out->n_planes].votes = peak.votes;
        out->n_planes++;
        if (!LRV_ASSERT(&s->tel, out->n_planes <= GP_MAX_PLANES))
            return fail(out, LRV_ERR_STATE);
        if (i + 1 == s->cfg.max_planes)
            break;
        kept = remove_near(s, src, m, &pl);
        if (kept < 0)
            return fail(out, (lrv_status_t)kept);
        src = s->work_xyz;
        m = kept;
    }
    return out->n_planes > 0 ? LRV_OK : LRV_ERR_NOT_FOUND;
}

lrv_status_t gp_fit(gp_state_t *s, const int16_t *xyz_mm, int n_points, gp_result_t *out)
{
    if (out)
        out->n_planes = 0;
    if (!s || !out || n_points < 0 || (n_points > 0 && !xyz_mm))
        return LRV_ERR_ARG;
    if (!s->ready)
        return LRV_ERR_STATE;
    if (n_points > GP_MAX_POINTS)
        return LRV_ERR_SIZE;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    const lrv_status_t st = fit(s, xyz_mm, n_points, out);
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return st;
}
