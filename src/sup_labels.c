/* sup_labels.c - the five rules of seed table 4.2 over Gaussian-weighted
 * windows, and the default window grid; see sup.h. */
#include "sup.h"

#include <math.h>
#include <string.h>

#include "bands.h"

_Static_assert(SUP_BANDS == BAND_COUNT, "the supervisor's bands are bands.h's");

int sup_band_of_range(float range_m)
{
    for (int k = 0; k < SUP_BANDS - 1; k++)
        if (range_m < band_table[k].far_m) return k;
    return SUP_BANDS - 1;
}

void sup_band_window(int band, int *w, int *h)
{
    if (band < 0) band = 0;
    if (band >= SUP_BANDS) band = SUP_BANDS - 1;
    *w = (int)floorf(25.0f * band_table[band].sub + 0.5f);
    *h = (int)floorf(12.0f * band_table[band].sub + 0.5f);
}

/* Taps of a window side (sigma = side / 4), computed once per side length
 * and cached; with the cache full, computed into scratch row `spare`. */
static const uint16_t *taps_for(sup_state_t *s, int len, int spare)
{
    sup_taps_cache_t *c = &s->taps;
    for (int i = 0; i < c->n; i++)
        if (c->len[i] == len) return c->taps[i];
    uint16_t *t = c->n < SUP_TAPS_CACHE ? c->taps[c->n] : c->spare[spare];
    if (k_gauss_taps_u16(len, (float)len * 0.25f, t) != LRV_OK) return NULL;
    if (c->n < SUP_TAPS_CACHE) c->len[c->n++] = (int16_t)len;
    return t;
}

/* x_uq1_15 > num/den, exactly */
static int gt(int32_t x_uq1_15, int num, int den) { return (int64_t)x_uq1_15 * den > (int64_t)num * 32768; }
static int lt(int32_t x_uq1_15, int num, int den) { return (int64_t)x_uq1_15 * den < (int64_t)num * 32768; }

/* F of a window: Gaussian weight of its columns that have a footline cell in
 * the central half of its rows (cfg.foot_rows: or the lower half of that). */
static int32_t footline_share(const sup_state_t *s, const sup_rect_t *r, const uint16_t *tx)
{
    const int cell = s->cfg.foot_cell, W = s->cfg.cam.width, H = s->cfg.cam.height;
    int yb0 = r->y + (s->cfg.foot_rows == SUP_FOOT_ROWS_LOWER ? r->h / 2 : r->h / 4);
    int yb1 = r->y + (3 * r->h) / 4;   /* [yb0, yb1) */
    if (yb0 < 0) yb0 = 0;
    if (yb1 > H) yb1 = H;
    if (yb1 <= yb0) return 0;
    const int cy0 = yb0 / cell, cy1 = (yb1 - 1) / cell;
    int x0 = r->x < 0 ? 0 : r->x;
    int x1 = r->x + r->w > W ? W : r->x + r->w;
    int64_t acc = 0;
    for (int x = x0; x < x1;) {
        const int cx = x / cell;
        int on = 0;
        for (int cy = cy0; cy <= cy1 && !on; cy++) on = s->foot_cell[cy * s->foot_cw + cx];
        const int xe = (cx + 1) * cell < x1 ? (cx + 1) * cell : x1;
        if (on)
            for (int xx = x; xx < xe; xx++) acc += tx[xx - r->x];
        x = xe;
    }
    return (int32_t)acc;   /* taps sum to 32768, so acc <= 32768 */
}

static void apply_rules(const sup_cfg_t *cfg, int32_t g_raw, int32_t f, int32_t o_raw, sup_label_t *lb)
{
    memset(lb->p_uq1_15, 0, sizeof lb->p_uq1_15);
    lb->cls = LRV_CLASS_NONE;
    const int32_t cover = g_raw + o_raw;
    lb->cover_uq1_15 = (uint16_t)(cover > 32768 ? 32768 : cover);
    lb->f_uq1_15 = (uint16_t)f;
    if (cover <= 0 || cover < cfg->min_cover_uq1_15) {
        lb->g_uq1_15 = lb->o_uq1_15 = 0;
        return;
    }
    /* G and O as shares of the window's point weight, rounded */
    const int32_t g = (int32_t)(((int64_t)g_raw * 32768 + cover / 2) / cover);
    const int32_t o = 32768 - g;
    lb->g_uq1_15 = (uint16_t)g;
    lb->o_uq1_15 = (uint16_t)o;
    int32_t y[LRV_CLASSES] = { 0 };
    if (gt(g, 8, 10) && lt(o, 1, 10) && lt(f, 1, 100)) y[LRV_CLASS_SUPER_GROUND] = 32768;
    if (gt(g, 4, 10) && lt(f, 1, 10)) y[LRV_CLASS_GROUND] = g;
    if (gt(f, 6, 10) && gt(g, 1, 10)) y[LRV_CLASS_FOOTLINE] = 32768;
    if (gt(o, 4, 10) && lt(f, 1, 10)) y[LRV_CLASS_OBSTACLE] = o;
    if (gt(o, 8, 10) && lt(g, 1, 10) && lt(f, 1, 100)) y[LRV_CLASS_SUPER_OBSTACLE] = 32768;
    /* arg-max, ties to the more specific class */
    static const uint8_t order[LRV_CLASSES] = { LRV_CLASS_FOOTLINE, LRV_CLASS_SUPER_OBSTACLE,
                                                LRV_CLASS_SUPER_GROUND, LRV_CLASS_OBSTACLE, LRV_CLASS_GROUND };
    int best = -1;
    int64_t sum = 0;
    for (int i = 0; i < LRV_CLASSES; i++) {
        const int c = order[i];
        sum += y[c];
        if (y[c] > 0 && (best < 0 || y[c] > y[best])) best = c;
    }
    if (best < 0) return;
    lb->cls = (uint8_t)best;
    int32_t total = 0;
    for (int c = 0; c < LRV_CLASSES; c++) {
        lb->p_uq1_15[c] = (uint16_t)(((int64_t)y[c] * 32768 + sum / 2) / sum);
        total += lb->p_uq1_15[c];
    }
    lb->p_uq1_15[best] = (uint16_t)(lb->p_uq1_15[best] + (32768 - total));   /* exact sum */
}

lrv_status_t sup_label_windows(sup_state_t *s, const sup_rect_t *rects, int n, sup_label_t *labels)
{
    if (!s || (n > 0 && (!rects || !labels)) || n < 0) return LRV_ERR_ARG;
    for (int i = 0; i < n; i++) {
        memset(&labels[i], 0, sizeof labels[i]);
        labels[i].rect = rects[i];
        labels[i].cls = LRV_CLASS_NONE;
    }
    if (!s->supervised) return LRV_ERR_STATE;
    const int W = s->cfg.cam.width, H = s->cfg.cam.height;
    for (int i = 0; i < n; i++) {
        const sup_rect_t *r = &rects[i];
        if (r->w < 1 || r->h < 1 || r->w > K_GAUSS_MAX_TAPS || r->h > K_GAUSS_MAX_TAPS) return LRV_ERR_RANGE;
        const uint16_t *tx = taps_for(s, r->w, 0);
        const uint16_t *ty = taps_for(s, r->h, 1);
        if (!tx || !ty) return LRV_ERR_RANGE;
        const k_gauss_window_params_t wp = { tx, r->w, ty, r->h };
        const k_gauss_window_origin_t wo = { r->x, r->y };
        uint16_t gfo[3];
        lrv_status_t st = k_gauss_window3_u8(&wp, (k_dims_t){ W, H }, s->flags, wo, gfo);
        if (st != LRV_OK) return st;
        const int32_t f = footline_share(s, r, tx);
        apply_rules(&s->cfg, gfo[0], f, gfo[2], &labels[i]);
    }
    return LRV_OK;
}

/* Ground range (m, body frame) of pixel (u, v) through plane 0; < 0 when the
 * ray does not meet the plane in front of the camera. */
static float pixel_range(const sup_state_t *s, float u, float v)
{
    const sup_cam_t *c = &s->cfg.cam;
    const float dc[3] = { (u - c->cx) / c->fx, (v - c->cy) / c->fy, 1.0f };
    float d[3];
    for (int r = 0; r < 3; r++)
        d[r] = c->R_body_cam[r * 3] * dc[0] + c->R_body_cam[r * 3 + 1] * dc[1] + c->R_body_cam[r * 3 + 2] * dc[2];
    const k_plane_t *p = &s->planes.planes[0].plane;
    const float nd = p->n[0] * d[0] + p->n[1] * d[1] + p->n[2] * d[2];
    const float nt = p->n[0] * c->t_body_cam[0] + p->n[1] * c->t_body_cam[1] + p->n[2] * c->t_body_cam[2] + p->d;
    if (!(nd < -1e-6f)) return -1.0f;
    const float t = -nt / nd;
    if (!(t > 0.0f)) return -1.0f;
    const float x = c->t_body_cam[0] + t * d[0], y = c->t_body_cam[1] + t * d[1];
    return sqrtf(x * x + y * y);
}

lrv_status_t sup_window_grid(const sup_state_t *s, sup_window_t *win, int max_windows, int *n_windows)
{
    if (!s || !n_windows || (max_windows > 0 && !win) || max_windows < 0) return LRV_ERR_ARG;
    *n_windows = 0;
    if (!s->supervised) return LRV_ERR_STATE;
    const int W = s->cfg.cam.width, H = s->cfg.cam.height;
    int n = 0;
    int yb = H;                            /* bottom edge of the next tile row */
    for (int row = 0; row < H && yb > 0; row++) {
        const float r_edge = pixel_range(s, 0.5f * (float)W, (float)yb - 0.5f);
        if (r_edge < 0.0f) break;          /* reached the horizon */
        const int band = sup_band_of_range(r_edge);
        int ww, wh;
        sup_band_window(band, &ww, &wh);
        const int tw = ww / 2, th = wh / 2;
        const int vc = yb - th / 2 - (th & 1);
        for (int uc = tw / 2; uc - tw / 2 < W; uc += tw) {
            if (n >= max_windows) {
                *n_windows = n;
                return LRV_ERR_SIZE;
            }
            sup_window_t *o = &win[n++];
            o->rect.x = (int16_t)(uc - ww / 2);
            o->rect.y = (int16_t)(vc - wh / 2);
            o->rect.w = (int16_t)ww;
            o->rect.h = (int16_t)wh;
            o->band = (int8_t)band;
            o->range_m = pixel_range(s, (float)uc + 0.5f, (float)vc + 0.5f);
        }
        yb -= th;
    }
    *n_windows = n;
    return LRV_OK;
}
