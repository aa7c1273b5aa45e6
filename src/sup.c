/* sup.c - the stereo supervisor's per-frame pipeline; see sup.h. */
#include "sup.h"

#include <math.h>
#include <string.h>

#include "k_gray_u8.h"
#include "k_plane_dist_s16.h"
#include "lrv_assert.h"
#include "lrv_fixed.h"

_Static_assert(SUP_PIX_GROUND == K_GAUSS_FLAG_GROUND && SUP_PIX_FOOT == K_GAUSS_FLAG_FOOTLINE &&
                   SUP_PIX_OBST == K_GAUSS_FLAG_OBSTACLE,
               "the point-map flags are the ones k_gauss_window3_u8 weighs");

void sup_cfg_default(sup_cfg_t *cfg)
{
    static const k_sad_stereo_params_t stereo = K_SAD_STEREO_PARAMS_DEFAULT(64, 9);
    static const gp_cfg_t planes = GP_CFG_DEFAULT;
    memset(cfg, 0, sizeof *cfg);
    cfg->stereo = stereo;
    cfg->planes = planes;
    cfg->max_range_m = 15.0f;
    cfg->min_points = 2000;
    cfg->ground_thresh_mm = 150;
    cfg->min_plane0_pct = 25;
    /* 2%: a facet's share of the points understates the ground it covers by the
     * fall of point density with range; on training logs (seeds 4-6, every
     * biome) the further planes holding 2-8% of the points lay at 8-13 m mean
     * range, those above 8% at 5-8 m, and refusing the far ones left the
     * terrain past ~8 m to plane 0 (false obstacles on gentle rises).  Below
     * 2% gave the same labels; the other facet tests still guard. */
    cfg->min_facet_permille = 20;
    cfg->facet_join_mm = 300;
    cfg->facet_join_pct = 5;
    cfg->facet_min_cos = 0.96592583f;   /* cos(15 deg) */
    cfg->facet_margin_mm = 500;
    /* 90%: with far facets admitted (2% above), a facet extrapolated toward the
     * robot ran through low scrub beside plane 0 and made it ground (missed
     * obstacles within 8 m on scrub-5/7 rose 40%); plane 0 is fitted to the
     * near ground and holds 90% of its points within 5-8 m (training logs) */
    cfg->facet_near_pct = 90;
    cfg->face_rise_mm = 250;
    cfg->face_rows = 64;
    cfg->moments_filter = 1;
    cfg->region = 10;
    cfg->low_mean_mm = 100;
    cfg->high_mean_mm = 250;
    cfg->low_var_mm2 = 30 * 30;
    cfg->high_var_mm2 = 150 * 150;
    cfg->region_min_points = 25;
    cfg->foot_cell = 4;
    cfg->foot_min_per_px = 2 * 16;     /* 2 projected points per pixel of the cell */
    cfg->min_cover_uq1_15 = 13107;        /* 0.4 */
    cfg->foot_rows = SUP_FOOT_ROWS_LOWER;   /* issue 15: docs/tuning/supervisor-labels.md */
    cfg->period_ns = INT64_C(500000000);
}

const char *sup_cfg_check(const sup_cfg_t *c)
{
    if (!c) return "cfg is NULL";
    if (c->cam.width < 32 || c->cam.width > SUP_MAX_W || c->cam.height < 32 || c->cam.height > SUP_MAX_H)
        return "cam.width/height outside 32..512 x 32..384";
    if (!(c->cam.fx > 1.0f && c->cam.fy > 1.0f && c->cam.baseline_m > 0.0f && c->cam.baseline_m < 10.0f))
        return "cam.fx/fy/baseline_m not positive and finite";
    if (!(fabsf(c->cam.cx) < 4096.0f && fabsf(c->cam.cy) < 4096.0f)) return "cam.cx/cy not finite";
    for (int i = 0; i < 9; i++)
        if (!(fabsf(c->cam.R_body_cam[i]) <= 1.0001f)) return "cam.R_body_cam is not a rotation";
    for (int i = 0; i < 3; i++)
        if (!(fabsf(c->cam.t_body_cam[i]) < 30.0f)) return "cam.t_body_cam outside +-30 m";
    if (c->stereo.num_disp > SUP_MAX_DISP || c->stereo.block > SUP_MAX_BLOCK)
        return "stereo.num_disp or stereo.block above the supervisor's static sizes (64, 15)";
    if (!(c->max_range_m >= 2.0f && c->max_range_m <= 30.0f)) return "max_range_m outside 2..30";
    if (c->min_points < 10) return "min_points below 10";
    if (c->ground_thresh_mm < 10 || c->ground_thresh_mm > 2000) return "ground_thresh_mm outside 10..2000";
    if (c->min_plane0_pct < 0 || c->min_plane0_pct > 100) return "min_plane0_pct outside 0..100";
    if (c->min_facet_permille < 0 || c->min_facet_permille > 1000) return "min_facet_permille outside 0..1000";
    if (c->facet_join_mm < 0 || c->facet_join_pct < 0 || c->facet_join_pct > 100)
        return "facet_join_mm below 0 or facet_join_pct outside 0..100";
    if (c->facet_margin_mm < 0) return "facet_margin_mm below 0";
    if (c->facet_near_pct < 0 || c->facet_near_pct > 100) return "facet_near_pct outside 0..100";
    if (c->face_rise_mm < 0 || c->face_rows < 0 || c->face_rows > 64) return "face_rise_mm below 0 or face_rows outside 0..64";
    if (!(c->facet_min_cos >= 0.0f && c->facet_min_cos <= 1.0f))
        return "facet_min_cos outside 0..1";
    if (c->region < 4 || c->region > SUP_REGION_MAX) return "region outside 4..16";
    if (c->low_mean_mm > c->high_mean_mm || c->low_var_mm2 > c->high_var_mm2 || c->low_var_mm2 < 0)
        return "moments thresholds: need low_mean <= high_mean and 0 <= low_var <= high_var";
    if (c->foot_cell < 2 || c->foot_cell > SUP_FOOT_CELL_MAX) return "foot_cell outside 2..8";
    if (c->foot_min_per_px < 1) return "foot_min_per_px below 1";
    if (c->foot_rows != SUP_FOOT_ROWS_CENTRE && c->foot_rows != SUP_FOOT_ROWS_LOWER) return "foot_rows not 0 or 1";
    if (c->min_cover_uq1_15 < 0 || c->min_cover_uq1_15 > 32768) return "min_cover_uq1_15 outside 0..32768";
    return NULL;
}

static int32_t round_q(double v, double scale)
{
    double x = v * scale;
    return (int32_t)(x >= 0.0 ? floor(x + 0.5) : -floor(-x + 0.5));
}

lrv_status_t sup_init(sup_state_t *s, const sup_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    if (sup_cfg_check(cfg)) return LRV_ERR_RANGE;
    s->ready = 0;
    s->cfg = *cfg;
    const k_dims_t stereo_dims = { cfg->cam.width, cfg->cam.height };
    if (k_sad_stereo_u8_get_buffer_size(&cfg->stereo, stereo_dims) > sizeof s->stereo_scratch)
        return LRV_ERR_SIZE;
    if (k_ctx_init(&s->stereo_ctx, s->stereo_scratch, sizeof s->stereo_scratch) != LRV_OK)
        return LRV_ERR_ARG;
    const sup_cam_t *c = &cfg->cam;
    k_disp_to_points_rig_t rig = { c->fx, c->fy, c->cx, c->cy, c->baseline_m, { 0 }, { 0 } };
    memcpy(rig.R_body_cam, c->R_body_cam, sizeof rig.R_body_cam);
    memcpy(rig.t_body_cam, c->t_body_cam, sizeof rig.t_body_cam);
    lrv_status_t st = k_disp_to_points_params_init(&s->pts_params, (k_dims_t){ c->width, c->height }, &rig,
                                                   cfg->max_range_m);
    if (st != LRV_OK) return st;
    gp_cfg_t gpc = cfg->planes;
    gpc.clock = cfg->clock;               /* the plane fit is timed by the supervisor's clock */
    st = gp_init(&s->gp, &gpc);
    if (st != LRV_OK) return st;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    /* body -> camera for the footline projection: transpose of R, Q14 */
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++)
            s->Rt_q1_14[r * 3 + k] = (int16_t)round_q(c->R_body_cam[k * 3 + r], 16384.0);
    for (int k = 0; k < 3; k++) s->t_mm[k] = round_q(c->t_body_cam[k], 1000.0);
    s->fx_q15_8 = round_q(c->fx, 256.0);
    s->fy_q15_8 = round_q(c->fy, 256.0);
    s->cx_q15_8 = round_q(c->cx, 256.0);
    s->cy_q15_8 = round_q(c->cy, 256.0);
    s->foot_cw = (c->width + cfg->foot_cell - 1) / cfg->foot_cell;
    s->foot_ch = (c->height + cfg->foot_cell - 1) / cfg->foot_cell;
    s->taps.n = 0;
    s->supervised = 0;
    s->ready = 1;
    return LRV_OK;
}

/* Plane 0..n-1 in fixed point for the per-point steps. */
static void planes_to_fixed(sup_state_t *s)
{
    for (int k = 0; k < s->planes.n_planes; k++) {
        const k_plane_t *p = &s->planes.planes[k].plane;
        for (int i = 0; i < 3; i++) s->plane_n_q1_14[k][i] = round_q(p->n[i], 16384.0);
        s->plane_d_mm[k] = round_q(p->d, 1000.0);
    }
}

/* Ground/obstacle split of every point at +-ground_thresh. */
static void split_points(sup_state_t *s, sup_out_t *out)
{
    const int npix = s->cfg.cam.width * s->cfg.cam.height;
    memset(s->flags, 0, (size_t)npix);
    memset(s->plane_px, 255, (size_t)npix);
    memset(s->dist_px, 0, (size_t)npix * sizeof s->dist_px[0]);
    memset(s->pt_of_px, 0xff, (size_t)npix * sizeof s->pt_of_px[0]);
    const int32_t th = s->cfg.ground_thresh_mm;
    int32_t ng = 0, no = 0, n0 = 0;
    for (int32_t i = 0; i < s->n_points; i++) {
        const int32_t px = s->pix_of[i];
        const int32_t d = s->dist_pt[i];
        s->dist_px[px] = (int16_t)d;
        s->pt_of_px[px] = i;
        if (d <= th && d >= -th) {
            s->flags[px] = SUP_PIX_POINT | SUP_PIX_GROUND;
            s->plane_px[px] = s->plane_pt[i];
            ng++;
            n0 += s->plane_pt[i] == 0;
        } else {
            s->flags[px] = SUP_PIX_POINT | SUP_PIX_OBST;
            no++;
        }
    }
    out->n_ground = ng;
    out->n_obstacle = no;
    out->n_plane0 = n0;
}

/* Moments filter (seed 4.4.2): a region of low mean and not-high variance
 * (grass tufts), or not-high mean and very low variance (a hillside the
 * planes do not follow), is ground: its obstacle points move to G. */
static lrv_status_t moments_filter(sup_state_t *s, sup_out_t *out)
{
    const int w = s->cfg.cam.width, h = s->cfg.cam.height, r = s->cfg.region;
    const k_region_moments_params_t mp = { r, r };
    /* validity mask: flags are nonzero exactly where a pixel has a point */
    lrv_status_t st = k_region_moments_s16(&mp, (k_dims_t){ w, h }, s->dist_px, s->flags, s->regions);
    if (st != LRV_OK) return st;
    const int rw = (w + r - 1) / r, rh = (h + r - 1) / r;
    const sup_cfg_t *c = &s->cfg;
    int32_t moved = 0;
    for (int ry = 0; ry < rh; ry++) {
        for (int rx = 0; rx < rw; rx++) {
            const k_region_stat_t *q = &s->regions[ry * rw + rx];
            if (q->count < c->region_min_points) continue;
            const int32_t m = q->mean_mm, v = q->var_mm2;
            const int ground = (m < c->low_mean_mm && v < c->high_var_mm2) ||
                               (m < c->high_mean_mm && v < c->low_var_mm2);
            if (!ground) continue;
            const int y1 = (ry + 1) * r < h ? (ry + 1) * r : h;
            const int x1 = (rx + 1) * r < w ? (rx + 1) * r : w;
            for (int y = ry * r; y < y1; y++) {
                uint8_t *f = &s->flags[y * w];
                for (int x = rx * r; x < x1; x++) {
                    if (f[x] & SUP_PIX_OBST) {
                        f[x] = SUP_PIX_POINT | SUP_PIX_GROUND | SUP_PIX_FILTERED;
                        moved++;
                    }
                }
            }
        }
    }
    out->n_filtered = moved;
    out->n_ground += moved;
    out->n_obstacle -= moved;
    return LRV_OK;
}

/* Footlines (seed 4.4.3): every obstacle point is dropped onto its nearest
 * plane and the foot projected into the image; cells where feet concentrate
 * (foot_min_per_px per pixel of the cell) are footline cells.  Integer
 * throughout: feet in mm, the rotation in Q14, pixels in Q8. */
static void footlines(sup_state_t *s, sup_out_t *out)
{
    const int w = s->cfg.cam.width, h = s->cfg.cam.height, cell = s->cfg.foot_cell;
    const int cw = s->foot_cw, ch = s->foot_ch;
    memset(s->foot_count, 0, (size_t)cw * ch * sizeof s->foot_count[0]);
    for (int32_t i = 0; i < s->n_points; i++) {
        const int32_t px = s->pix_of[i];
        if (!(s->flags[px] & SUP_PIX_OBST)) continue;
        const int k = s->plane_pt[i];
        if (k >= s->planes.n_planes) continue;
        const int32_t d = s->dist_pt[i];
        int32_t foot[3];
        for (int a = 0; a < 3; a++) {
            const int32_t p = s->xyz[3 * i + a];
            foot[a] = p - (int32_t)lrv_rshift_round_s64((int64_t)d * s->plane_n_q1_14[k][a], 14) - s->t_mm[a];
        }
        int64_t cam[3];
        for (int r = 0; r < 3; r++) {
            int64_t acc = 0;
            for (int a = 0; a < 3; a++) acc += (int64_t)s->Rt_q1_14[r * 3 + a] * foot[a];
            cam[r] = lrv_rshift_round_s64(acc, 14);
        }
        if (cam[2] < 300) continue;            /* foot behind or at the camera */
        const int64_t u_q15_8 = s->cx_q15_8 + (s->fx_q15_8 * cam[0]) / cam[2];
        const int64_t v_q15_8 = s->cy_q15_8 + (s->fy_q15_8 * cam[1]) / cam[2];
        if (u_q15_8 < 0 || v_q15_8 < 0) continue;
        const int64_t u = u_q15_8 >> 8, v = v_q15_8 >> 8;
        if (u >= w || v >= h) continue;
        uint16_t *cnt = &s->foot_count[(v / cell) * cw + u / cell];
        if (*cnt < UINT16_MAX) (*cnt)++;
    }
    const int32_t need = (s->cfg.foot_min_per_px * cell * cell + 8) >> 4;
    int32_t cells = 0;
    for (int cy = 0; cy < ch; cy++) {
        for (int cx = 0; cx < cw; cx++) {
            const int on = s->foot_count[cy * cw + cx] >= need;
            s->foot_cell[cy * cw + cx] = (uint8_t)on;
            if (!on) continue;
            cells++;
            const int y1 = (cy + 1) * cell < h ? (cy + 1) * cell : h;
            const int x1 = (cx + 1) * cell < w ? (cx + 1) * cell : w;
            for (int y = cy * cell; y < y1; y++)
                for (int x = cx * cell; x < x1; x++) s->flags[y * w + x] |= SUP_PIX_FOOT;
        }
    }
    out->n_foot_cells = cells;
}

/* Signed distance (mm) of point i to fixed-point plane k. */
static int32_t dist_to(const sup_state_t *s, int32_t i, int k)
{
    int64_t acc = 0;
    for (int a = 0; a < 3; a++) acc += (int64_t)s->plane_n_q1_14[k][a] * s->xyz[3 * i + a];
    return (int32_t)lrv_rshift_round_s64(acc, 14) + s->plane_d_mm[k];
}

/* Keeps plane 0 and, in order, each further plane that is a facet of the
 * ground rather than a slice through vegetation or a canopy: it holds at
 * least min_facet_permille of the points (as their nearest plane, within
 * ground_thresh), facet_join_pct of those lie within facet_join_mm of a
 * plane already kept, where the two facets meet, and it is tilted by at most
 * acos(facet_min_cos) from plane 0.  Returns the planes dropped. */
static int keep_facets(sup_state_t *s)
{
    const sup_cfg_t *c = &s->cfg;
    int32_t own[GP_MAX_PLANES] = { 0 }, joined[GP_MAX_PLANES] = { 0 };
    int kept[GP_MAX_PLANES] = { 1, 0, 0 };
    const float *n0 = s->planes.planes[0].plane.n;
    for (int k = 1; k < s->planes.n_planes; k++) {
        const float *nk = s->planes.planes[k].plane.n;
        if (n0[0] * nk[0] + n0[1] * nk[1] + n0[2] * nk[2] < c->facet_min_cos) continue;
        for (int32_t i = 0; i < s->n_points; i++) {
            const int32_t d = s->dist_pt[i];
            if (s->plane_pt[i] != k || d > c->ground_thresh_mm || d < -c->ground_thresh_mm) continue;
            own[k]++;
            for (int j = 0; j < k; j++) {
                if (!kept[j]) continue;
                const int32_t dj = dist_to(s, i, j);
                if (dj <= c->facet_join_mm && dj >= -c->facet_join_mm) {
                    joined[k]++;
                    break;
                }
            }
        }
        kept[k] = (int64_t)own[k] * 1000 >= (int64_t)c->min_facet_permille * s->n_points &&
                  (int64_t)joined[k] * 100 >= (int64_t)c->facet_join_pct * own[k] && own[k] > 0;
    }
    int n = 0;
    for (int k = 0; k < s->planes.n_planes; k++) {
        if (!kept[k]) continue;
        s->planes.planes[n] = s->planes.planes[k];
        for (int a = 0; a < 3; a++) s->plane_n_q1_14[n][a] = s->plane_n_q1_14[k][a];
        s->plane_d_mm[n] = s->plane_d_mm[k];
        n++;
    }
    const int dropped = s->planes.n_planes - n;
    s->planes.n_planes = n;
    return dropped;
}

#define RANGE_BIN_MM 250
#define RANGE_BINS 128   /* 0..32 m */

/* Ground range of point i, mm: sqrt is IEEE correctly rounded, so this is
 * the same on every target; the square is exact in a double. */
static int32_t point_range_mm(const sup_state_t *s, int32_t i)
{
    const int64_t x = s->xyz[3 * i], y = s->xyz[3 * i + 1];
    return (int32_t)sqrt((double)(x * x + y * y));
}

/* The points of a further plane outside its range of ground distances go to
 * the nearest plane whose range holds them. */
static void reassign_outside_domains(sup_state_t *s)
{
    for (int32_t i = 0; i < s->n_points; i++) {
        const int k = s->plane_pt[i];
        if (k == 0) continue;
        const int32_t r = point_range_mm(s, i);
        if (r >= s->plane_rmin_mm[k] && r <= s->plane_rmax_mm[k]) continue;
        int best = 0;
        int32_t bd = dist_to(s, i, 0);
        for (int j = 1; j < s->planes.n_planes; j++) {
            if (j == k || r < s->plane_rmin_mm[j] || r > s->plane_rmax_mm[j]) continue;
            const int32_t dj = dist_to(s, i, j);
            if ((dj < 0 ? -dj : dj) < (bd < 0 ? -bd : bd)) {
                bd = dj;
                best = j;
            }
        }
        s->plane_pt[i] = (uint8_t)best;
        s->dist_pt[i] = (int16_t)(bd > INT16_MAX ? INT16_MAX : bd < -INT16_MAX ? -INT16_MAX : bd);
    }
}

/* Histograms by ground range of the points within ground_thresh of plane 0
 * (hist[0], n0 of them) and of each further plane they are assigned to
 * (hist[k], own[k]). */
static void domain_histograms(const sup_state_t *s, uint32_t hist[GP_MAX_PLANES][RANGE_BINS],
                              int32_t own[GP_MAX_PLANES], int32_t *n0)
{
    const int32_t th = s->cfg.ground_thresh_mm;
    memset(hist, 0, sizeof(uint32_t) * GP_MAX_PLANES * RANGE_BINS);
    for (int k = 0; k < GP_MAX_PLANES; k++) own[k] = 0;
    *n0 = 0;
    for (int32_t i = 0; i < s->n_points; i++) {
        const int k = s->plane_pt[i];
        const int32_t d = s->dist_pt[i];
        const int32_t d0 = k == 0 ? d : dist_to(s, i, 0);
        const int in0 = d0 <= th && d0 >= -th;
        const int ink = k > 0 && k < s->planes.n_planes && d <= th && d >= -th;
        if (!in0 && !ink) continue;
        int32_t b = point_range_mm(s, i) / RANGE_BIN_MM;
        if (b >= RANGE_BINS) b = RANGE_BINS - 1;
        if (in0) {
            hist[0][b]++;
            (*n0)++;
        }
        if (ink) {
            hist[k][b]++;
            own[k]++;
        }
    }
}

/* Where each further plane applies: the 5th..95th percentile of the ground
 * range of its own points, widened by facet_margin_mm, but never nearer than
 * the range within which plane 0 holds facet_near_pct of its own points
 * (within ground_thresh of it); plane 0 applies everywhere.  Points whose
 * nearest plane does not apply at their range take the nearest plane that
 * does. */
static void plane_domains(sup_state_t *s)
{
    static const int32_t everywhere = INT32_MAX;
    uint32_t hist[GP_MAX_PLANES][RANGE_BINS];
    int32_t own[GP_MAX_PLANES], n0 = 0, near_mm = 0;
    domain_histograms(s, hist, own, &n0);
    {
        const int64_t q = (int64_t)n0 * s->cfg.facet_near_pct / 100;
        int64_t acc = 0;
        for (int b = 0; b < RANGE_BINS; b++) {
            if (acc <= q && acc + hist[0][b] > q) near_mm = b * RANGE_BIN_MM;
            acc += hist[0][b];
        }
    }
    s->plane_rmin_mm[0] = 0;
    s->plane_rmax_mm[0] = everywhere;
    for (int k = 1; k < s->planes.n_planes; k++) {
        int32_t lo = 0, hi = RANGE_BINS - 1, acc = 0;
        const int64_t p5 = (int64_t)own[k] * 5 / 100, p95 = (int64_t)own[k] * 95 / 100;
        for (int b = 0; b < RANGE_BINS; b++) {
            if (acc <= p5 && acc + (int32_t)hist[k][b] > p5) lo = b;
            if (acc <= p95 && acc + (int32_t)hist[k][b] > p95) hi = b;
            acc += (int32_t)hist[k][b];
        }
        s->plane_rmin_mm[k] = lo * RANGE_BIN_MM - s->cfg.facet_margin_mm;
        if (s->plane_rmin_mm[k] < near_mm) s->plane_rmin_mm[k] = near_mm;
        s->plane_rmax_mm[k] = (hi + 1) * RANGE_BIN_MM + s->cfg.facet_margin_mm;
    }
    reassign_outside_domains(s);
}

/* Obstacle faces (after the moments filter): scanning each image column up
 * from the bottom, a point rising face_rise_mm above plane 0 over less ground
 * range than it rises, against a point at most face_rows below it, marks a
 * steep face (a bush, a trunk, a wall).  Above a face, a point that a further
 * plane or the moments filter made ground, but that is not within
 * ground_thresh of plane 0, goes back to obstacle: what rises behind a face
 * is the obstacle's top, not a facet of the ground. */
_Static_assert(SUP_FACE_HIST >= SUP_MAX_H, "the face deque holds a whole image column");
static void obstacle_faces(sup_state_t *s, sup_out_t *out)
{
    const int w = s->cfg.cam.width, h = s->cfg.cam.height, rows = s->cfg.face_rows;
    const int32_t rise = s->cfg.face_rise_mm, th = s->cfg.ground_thresh_mm;
    int32_t moved = 0;
    for (int x = 0; x < w; x++) {
        /* deque of the points of the last `rows` rows with increasing height
         * (each the lowest since it was seen): the candidate bases of a face */
        int32_t *qz = s->face_qz, *qr = s->face_qr, *qv = s->face_qv;   /* scratch of the state */
        int q0 = 0, q1 = 0, blocked = 0, face_v = -1;
        for (int v = h - 1; v >= 0 && !blocked; v--) {
            const int32_t i = s->pt_of_px[v * w + x];
            if (i < 0) continue;
            const int32_t z0 = dist_to(s, i, 0), r = point_range_mm(s, i);
            while (q0 < q1 && qv[q0] - v > rows) q0++;
            for (int k = q0; k < q1 && qz[k] < z0 - rise; k++) {   /* heights increase along the deque */
                const int32_t dz = z0 - qz[k], dr = r - qr[k];
                if ((dr < 0 ? -dr : dr) < 2 * dz) {   /* steeper than 26.6 deg */
                    blocked = 1;
                    face_v = v;
                    break;
                }
            }
            if (blocked) break;
            while (q1 > q0 && qz[q1 - 1] >= z0) q1--;
            qz[q1] = z0;
            qr[q1] = r;
            qv[q1] = v;
            q1++;
        }
        if (!blocked) continue;
        /* from the face up, undo further-plane and moments-filter ground */
        for (int v = face_v; v >= 0; v--) {
            const int px = v * w + x;
            const int32_t i = s->pt_of_px[px];
            if (i < 0) continue;
            uint8_t *f = &s->flags[px];
            if (!(*f & SUP_PIX_GROUND)) continue;
            if (!(*f & SUP_PIX_FILTERED) && s->plane_pt[i] == 0) continue;
            const int32_t z0 = dist_to(s, i, 0);
            if (z0 <= th && z0 >= -th) continue;
            *f = SUP_PIX_POINT | SUP_PIX_OBST;
            s->plane_px[px] = 255;
            s->dist_pt[i] = (int16_t)(z0 > INT16_MAX ? INT16_MAX : z0 < -INT16_MAX ? -INT16_MAX : z0);
            s->plane_pt[i] = 0;
            moved++;
        }
    }
    out->n_unfaced = moved;
    out->n_ground -= moved;
    out->n_obstacle += moved;
}

const char *sup_reason_name(int reason)
{
    switch (reason) {
    case SUP_REASON_OK:               return "";
    case SUP_REASON_FEW_POINTS:       return "too few stereo points";
    case SUP_REASON_NO_PLANE:         return "no valid ground plane";
    case SUP_REASON_PLANE_NOT_FINITE: return "ground plane not finite";
    case SUP_REASON_PLANE0_WEAK:      return "ground plane holds too few of the points";
    default:                          return "?";
    }
}

static void not_supervised(sup_state_t *s, sup_out_t *out, sup_reason_t why)
{
    s->supervised = 0;
    s->planes.n_planes = 0;
    out->supervised = 0;
    out->reason = (uint8_t)why;
    out->planes.n_planes = 0;
    out->n_ground = out->n_obstacle = out->n_filtered = out->n_foot_cells = 0;
    const int npix = s->cfg.cam.width * s->cfg.cam.height;
    memset(s->flags, 0, (size_t)npix);
    memset(s->plane_px, 255, (size_t)npix);
}

/* Grey, stereo and the point cloud of the pair. */
static lrv_status_t points(sup_state_t *s, const sup_in_t *in, sup_out_t *out)
{
    const int w = s->cfg.cam.width, h = s->cfg.cam.height;
    const k_dims_t dims = { w, h };
    lrv_status_t st = k_gray_u8(dims, in->left_rgb, s->gray_l);
    if (st == LRV_OK) st = k_gray_u8(dims, in->right_rgb, s->gray_r);
    if (st != LRV_OK) return st;
    st = k_sad_stereo_u8(&s->stereo_ctx, &s->cfg.stereo, dims, s->gray_l, s->gray_r, s->disp);
    if (st != LRV_OK) return st;
    int32_t nvalid = 0;
    for (int i = 0; i < w * h; i++) nvalid += s->disp[i] >= 0;
    out->n_valid_disp = nvalid;
    st = k_disp_to_points_s16(&s->pts_params, s->disp, s->xyz, s->pix_of, SUP_MAX_PIX, &s->n_points);
    if (st != LRV_OK) return st;
    out->n_points = s->n_points;
    return LRV_OK;
}

/* The ground planes and every point's distance to its nearest one; *why
 * gets a reason when the frame cannot be supervised. */
static lrv_status_t planes(sup_state_t *s, sup_reason_t *why)
{
    lrv_status_t st = gp_fit(&s->gp, s->xyz, s->n_points, &s->planes);
    if (st == LRV_ERR_NOT_FOUND || (st == LRV_OK && s->planes.n_planes < 1)) {
        *why = SUP_REASON_NO_PLANE;
        return LRV_OK;
    }
    if (st != LRV_OK) return st;
    for (int k = 0; k < s->planes.n_planes; k++) {
        const k_plane_t *p = &s->planes.planes[k].plane;
        if (!isfinite(p->n[0]) || !isfinite(p->n[1]) || !isfinite(p->n[2]) || !isfinite(p->d)) {
            *why = SUP_REASON_PLANE_NOT_FINITE;
            return LRV_OK;
        }
    }
    planes_to_fixed(s);
    k_plane_t pl[GP_MAX_PLANES];
    const k_plane_dist_params_t dp = { pl, s->planes.n_planes };
    for (int k = 0; k < s->planes.n_planes; k++) pl[k] = s->planes.planes[k].plane;
    st = k_plane_dist_s16(&dp, s->xyz, s->n_points, s->dist_pt, s->plane_pt);
    if (st != LRV_OK) return st;
    if (s->planes.n_planes > 1 && keep_facets(s) > 0) {
        const k_plane_dist_params_t dp2 = { pl, s->planes.n_planes };
        for (int k = 0; k < s->planes.n_planes; k++) pl[k] = s->planes.planes[k].plane;
        st = k_plane_dist_s16(&dp2, s->xyz, s->n_points, s->dist_pt, s->plane_pt);
        if (st != LRV_OK) return st;
    }
    if (s->planes.n_planes > 1) plane_domains(s);
    return LRV_OK;
}

/* The supervisor's pipeline on a checked input; out is zeroed. */
static lrv_status_t sup_run(sup_state_t *s, const sup_in_t *in, sup_out_t *out)
{
    sup_reason_t why = SUP_REASON_OK;
    lrv_status_t st = points(s, in, out);
    if (st != LRV_OK) return st;
    if (s->n_points < s->cfg.min_points) {
        not_supervised(s, out, SUP_REASON_FEW_POINTS);
        return LRV_OK;
    }
    st = planes(s, &why);
    if (st != LRV_OK) return st;
    if (why != SUP_REASON_OK) {
        not_supervised(s, out, why);
        return LRV_OK;
    }
    out->planes = s->planes;
    split_points(s, out);
    if ((int64_t)out->n_plane0 * 100 < (int64_t)s->cfg.min_plane0_pct * s->n_points) {
        const int32_t np0 = out->n_plane0;
        not_supervised(s, out, SUP_REASON_PLANE0_WEAK);
        out->n_plane0 = np0;
        return LRV_OK;
    }
    if (s->cfg.moments_filter) {
        st = moments_filter(s, out);
        if (st != LRV_OK) return st;
    }
    if (s->cfg.face_rows > 0) obstacle_faces(s, out);
    footlines(s, out);
    s->supervised = 1;
    out->supervised = 1;
    return LRV_OK;
}

lrv_status_t sup_step(sup_state_t *s, const sup_in_t *in, sup_out_t *out)
{
    if (!s || !in || !out || !in->left_rgb || !in->right_rgb) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (in->width != s->cfg.cam.width || in->height != s->cfg.cam.height) return LRV_ERR_SIZE;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    memset(out, 0, sizeof *out);
    out->stamp = in->stamp;
    out->reason = SUP_REASON_OK;
    const lrv_status_t st = sup_run(s, in, out);
    (void)LRV_ASSERT(&s->tel, s->n_points >= 0 && s->n_points <= SUP_MAX_PIX);
    (void)LRV_ASSERT(&s->tel, s->planes.n_planes >= 0 && s->planes.n_planes <= GP_MAX_PLANES);
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return st;
}

static lrv_status_t copy_map(const sup_state_t *s, void *dst, const void *src, size_t elem, size_t n)
{
    if (!s || !dst) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    const size_t npix = (size_t)s->cfg.cam.width * (size_t)s->cfg.cam.height;
    if (n < npix) return LRV_ERR_SIZE;
    memcpy(dst, src, npix * elem);
    return LRV_OK;
}

lrv_status_t sup_disparity_copy(const sup_state_t *s, int16_t *dst, size_t n)
{
    return copy_map(s, dst, s ? (const void *)s->disp : NULL, sizeof(int16_t), n);
}

lrv_status_t sup_flags_copy(const sup_state_t *s, uint8_t *dst, size_t n)
{
    return copy_map(s, dst, s ? (const void *)s->flags : NULL, 1, n);
}

lrv_status_t sup_plane_of_pixel_copy(const sup_state_t *s, uint8_t *dst, size_t n)
{
    return copy_map(s, dst, s ? (const void *)s->plane_px : NULL, 1, n);
}

lrv_status_t sup_telemetry(const sup_state_t *s, lrv_telemetry_t *sup, lrv_telemetry_t *gp)
{
    if (!s || !sup || !gp) return LRV_ERR_ARG;
    *sup = s->tel;
    *gp = s->gp.tel;
    return LRV_OK;
}

/* ---- stereo points for the short-range maps (sup.h) ---------------------- */

void sup_stereo_params_default(sup_stereo_params_t *p)
{
    if (!p) return;
    p->min_range_mm = 4000;
    p->max_range_mm = 12000;
    p->cell_mm = 200;
    p->max_height_mm = 1500;
    p->neg_obstacle_mm = 300;
    p->min_obstacle_points = 1;
}

const char *sup_stereo_params_check(const sup_stereo_params_t *p)
{
    if (!p) return "params";
    if (p->min_range_mm < 0 || p->min_range_mm >= p->max_range_mm) return "min_range_mm";
    if (p->max_range_mm > 15000) return "max_range_mm";
    if (p->cell_mm < 100 || p->cell_mm > 1000) return "cell_mm";
    if (2 * (p->max_range_mm / p->cell_mm + 1) > SUP_STEREO_GRID_MAX) return "cell_mm";
    if (p->max_height_mm < 1 || p->max_height_mm > 5000) return "max_height_mm";
    if (p->neg_obstacle_mm < 0 || p->neg_obstacle_mm > 5000) return "neg_obstacle_mm";
    if (p->min_obstacle_points < 1 || p->min_obstacle_points > 1000) return "min_obstacle_points";
    return NULL;
}

/* Nearest and farthest |coordinate| over the cell [a c, (a + 1) c). */
static void cell_extent(int32_t a, int32_t c, int64_t *lo, int64_t *hi)
{
    const int64_t x0 = (int64_t)a * c, x1 = x0 + c;
    *lo = x0 >= 0 ? x0 : x1 <= 0 ? -x1 : 0;
    *hi = -x0 > x1 ? -x0 : x1;
}

int32_t sup_stereo_max_points(const sup_stereo_params_t *p)
{
    if (sup_stereo_params_check(p)) return -1;
    const int32_t half = p->max_range_mm / p->cell_mm + 1;
    const int64_t rmin2 = (int64_t)p->min_range_mm * p->min_range_mm;
    const int64_t rmax2 = (int64_t)p->max_range_mm * p->max_range_mm;
    int32_t n = 0;
    for (int32_t b = -half; b < half; b++) {
        int64_t ylo, yhi;
        cell_extent(b, p->cell_mm, &ylo, &yhi);
        for (int32_t a = -half; a < half; a++) {
            int64_t xlo, xhi;
            cell_extent(a, p->cell_mm, &xlo, &xhi);
            n += xlo * xlo + ylo * ylo <= rmax2 && xhi * xhi + yhi * yhi >= rmin2;
        }
    }
    return n;
}

static int32_t floor_div_s32(int32_t a, int32_t c)
{
    const int32_t q = a / c;
    return (a % c != 0 && a < 0) ? q - 1 : q;
}

/* 1 when point i (pixel flags f, height h) is kept as kind *kind. */
static int stereo_kind(const sup_stereo_params_t *p, uint8_t f, int32_t h, int *kind)
{
    if (f & SUP_PIX_GROUND) {
        *kind = NAV_PT_GROUND;
        return 1;
    }
    if (!(f & SUP_PIX_OBST) || h > p->max_height_mm) return 0;
    if (h < 0 && (p->neg_obstacle_mm == 0 || h >= -p->neg_obstacle_mm)) return 0;
    *kind = NAV_PT_OBSTACLE;
    return 1;
}

/* Every classified point in the band into its cell's representatives. */
static void stereo_bin(sup_state_t *s, const sup_stereo_params_t *p, int32_t half, int32_t n)
{
    const int64_t rmin2 = (int64_t)p->min_range_mm * p->min_range_mm;
    const int64_t rmax2 = (int64_t)p->max_range_mm * p->max_range_mm;
    for (int32_t i = 0; i < s->n_points; i++) {
        const int32_t x = s->xyz[3 * i], y = s->xyz[3 * i + 1], h = s->dist_pt[i];
        int kind;
        if (!stereo_kind(p, s->flags[s->pix_of[i]], h, &kind)) continue;
        const int64_t r2 = (int64_t)x * x + (int64_t)y * y;
        if (r2 < rmin2 || r2 > rmax2) continue;
        const int32_t a = floor_div_s32(x, p->cell_mm) + half, b = floor_div_s32(y, p->cell_mm) + half;
        if (!LRV_ASSERT(&s->tel, a >= 0 && a < n && b >= 0 && b < n)) continue;
        const int32_t c = b * n + a;
        if (kind == NAV_PT_GROUND) {
            if (s->sp_gnd[c] < 0) s->sp_gnd[c] = i;
            continue;
        }
        if (s->sp_nobst[c] < UINT16_MAX) s->sp_nobst[c]++;
        if (s->sp_obst[c] < 0 || h > s->dist_pt[s->sp_obst[c]]) s->sp_obst[c] = i;
    }
}

lrv_status_t sup_stereo_points(sup_state_t *s, const sup_stereo_params_t *p, nav_point_t *pts, int32_t max_pts,
                               int32_t *n_pts)
{
    if (!s || !p || !pts || !n_pts) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    const int32_t cap = sup_stereo_max_points(p);
    if (cap < 0) return LRV_ERR_RANGE;
    if (max_pts < cap) return LRV_ERR_SIZE;
    const int32_t half = p->max_range_mm / p->cell_mm + 1, n = 2 * half;
    memset(s->sp_obst, 0xff, (size_t)n * n * sizeof s->sp_obst[0]);
    memset(s->sp_gnd, 0xff, (size_t)n * n * sizeof s->sp_gnd[0]);
    memset(s->sp_nobst, 0, (size_t)n * n * sizeof s->sp_nobst[0]);
    if (s->supervised) stereo_bin(s, p, half, n);
    int32_t k = 0;
    for (int32_t c = 0; c < n * n && k < cap; c++) {
        const int obst = s->sp_nobst[c] >= p->min_obstacle_points;   /* then sp_obst[c] >= 0 */
        const int32_t i = obst ? s->sp_obst[c] : s->sp_gnd[c];
        if (i < 0) continue;
        nav_point_t *o = &pts[k++];
        o->x_mm = s->xyz[3 * i];
        o->y_mm = s->xyz[3 * i + 1];
        o->h_mm = s->dist_pt[i];
        o->kind = (uint8_t)(obst ? NAV_PT_OBSTACLE : NAV_PT_GROUND);
        o->reserved = 0;
    }
    *n_pts = k;
    return LRV_OK;
}
