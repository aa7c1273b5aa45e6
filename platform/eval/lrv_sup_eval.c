/* lrv_sup_eval.c - see lrv_sup_eval.h. */
#include "eval/lrv_sup_eval.h"

#include <math.h>
#include <string.h>

#include "vis/lrv_vis.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

double lrv_sup_eval_ratio(int64_t num, int64_t den) { return den > 0 ? (double)num / (double)den : 0.0; }

/* Body-frame point of ground-truth pixel (u, v) at optical depth z. */
static void gt_point(const sup_cam_t *c, int u, int v, double z, double p[3])
{
    const double xc = z * ((double)u - c->cx) / c->fx, yc = z * ((double)v - c->cy) / c->fy;
    for (int r = 0; r < 3; r++)
        p[r] = c->R_body_cam[r * 3] * xc + c->R_body_cam[r * 3 + 1] * yc + c->R_body_cam[r * 3 + 2] * z +
               c->t_body_cam[r];
}

static double nearest_plane_abs(const gp_result_t *pl, const double p[3])
{
    double best = 1e30;
    for (int k = 0; k < pl->n_planes; k++) {
        const k_plane_t *q = &pl->planes[k].plane;
        const double d = fabs(q->n[0] * p[0] + q->n[1] * p[1] + q->n[2] * p[2] + q->d);
        if (d < best) best = d;
    }
    return best;
}

void lrv_sup_eval_frame(const sup_state_t *s, const sup_out_t *out, const sup_window_t *win,
                        const sup_label_t *labels, int n, const lrv_gt_frame_t *gt, double range_m,
                        lrv_sup_eval_t *acc)
{
    const sup_cam_t *c = &s->cfg.cam;
    const int W = c->width, H = c->height;
    acc->frames++;
    if (!gt || gt->width != W || gt->height != H) return;
    static uint8_t flags[SUP_MAX_PIX], plane_px[SUP_MAX_PIX];   /* host tool: one frame at a time */
    if (sup_flags_copy(s, flags, SUP_MAX_PIX) != LRV_OK || sup_plane_of_pixel_copy(s, plane_px, SUP_MAX_PIX) != LRV_OK)
        return;
    /* ground-truth pixels within range, and the point split */
    for (int v = 0; v < H; v++) {
        for (int u = 0; u < W; u++) {
            const int i = v * W + u;
            const uint8_t g = gt->cls[i];
            if (g != LRV_GT_TRAVERSABLE && g != LRV_GT_LETHAL) continue;
            if (!(gt->depth_m[i] > 0.0f)) continue;
            double p[3];
            gt_point(c, u, v, gt->depth_m[i], p);
            if (hypot(p[0], p[1]) > range_m) continue;
            acc->gt_px++;
            if (!out->supervised) continue;
            if (g == LRV_GT_TRAVERSABLE && gt->object_id[i] == 0) {
                acc->plane_abs_sum_m += nearest_plane_abs(&out->planes, p);
                acc->plane_n++;
            }
            if (!(flags[i] & SUP_PIX_POINT)) continue;
            if (g == LRV_GT_TRAVERSABLE) {
                acc->pts_trav++;
                acc->pts_trav_obst += (flags[i] & SUP_PIX_OBST) != 0;
            } else {
                acc->pts_lethal++;
                if (flags[i] & SUP_PIX_GROUND) {
                    acc->pts_lethal_ground++;
                    if (flags[i] & SUP_PIX_FILTERED) acc->missed_filtered++;
                    else if (plane_px[i] == 0) acc->missed_plane0++;
                    else acc->missed_facet++;
                }
            }
        }
    }
    if (!out->supervised) return;
    acc->frames_supervised++;
    const k_plane_t *p0 = &out->planes.planes[0].plane;
    acc->origin_abs_sum_m += fabs(p0->d / p0->n[2]);   /* plane height at x = y = 0 */
    const double nz = p0->n[2] > 1.0f ? 1.0 : p0->n[2];
    acc->tilt_sum_deg += acos(nz) * 180.0 / M_PI;
    acc->origin_n++;
    /* window labels */
    for (int k = 0; k < n; k++) {
        if (!(win[k].range_m >= 0.0f && win[k].range_m <= range_m)) continue;
        acc->windows++;
        const int cls = labels[k].cls;
        const int lethal = lrv_class_lethal(cls);
        if (lethal < 0) continue;
        acc->windows_labelled++;
        acc->class_windows[cls]++;
        const sup_rect_t *r = &win[k].rect;
        int64_t px = 0, px_lethal = 0;
        for (int y = r->y + r->h / 4; y < r->y + r->h / 4 + r->h / 2; y++) {
            if (y < 0 || y >= H) continue;
            for (int x = r->x + r->w / 4; x < r->x + r->w / 4 + r->w / 2; x++) {
                if (x < 0 || x >= W) continue;
                const uint8_t g = gt->cls[y * W + x];
                if (g != LRV_GT_TRAVERSABLE && g != LRV_GT_LETHAL) continue;
                px++;
                px_lethal += g == LRV_GT_LETHAL;
            }
        }
        if (px == 0) continue;
        acc->label_px += px;
        acc->label_px_wrong += lethal ? px - px_lethal : px_lethal;
        acc->class_px[cls] += px;
        acc->class_px_wrong[cls] += lethal ? px - px_lethal : px_lethal;
        acc->windows_wrong += (2 * px_lethal > px) != (lethal != 0);
    }
}

void lrv_sup_paint_labels(const sup_window_t *win, const sup_label_t *labels, int n, int width, int height,
                          uint8_t *cls_img)
{
    memset(cls_img, LRV_CLASS_NONE, (size_t)width * height);
    for (int k = 0; k < n; k++) {
        const sup_rect_t *r = &win[k].rect;
        for (int y = r->y + r->h / 4; y < r->y + r->h / 4 + r->h / 2; y++) {
            if (y < 0 || y >= height) continue;
            for (int x = r->x + r->w / 4; x < r->x + r->w / 4 + r->w / 2; x++) {
                if (x < 0 || x >= width) continue;
                uint8_t *o = &cls_img[y * width + x];
                if (*o == LRV_CLASS_NONE) *o = labels[k].cls;
            }
        }
    }
}

static void blend(const uint8_t *base, const uint8_t col[3], double a, uint8_t *o)
{
    for (int c = 0; c < 3; c++) {
        const double b = base ? base[c] * 0.45 : 0.0;
        o[c] = (uint8_t)lround(b * (1.0 - a) + col[c] * a);
    }
}

void lrv_sup_vis_classes(const uint8_t *cls_img, const uint8_t *base_rgb, int n_pixels, uint8_t *rgb)
{
    static const uint8_t none[3] = { 0, 0, 0 };
    static const uint8_t col[LRV_CLASSES][3] = {
        { 0, 150, 0 }, { 120, 230, 120 }, { 255, 60, 220 }, { 255, 140, 120 }, { 200, 0, 0 } };
    for (int i = 0; i < n_pixels; i++) {
        const uint8_t *b = base_rgb ? &base_rgb[3 * i] : NULL;
        const int c = cls_img[i];
        blend(b, lrv_class_valid(c) ? col[c] : none, lrv_class_valid(c) ? 0.7 : 0.0, &rgb[3 * i]);
    }
}

void lrv_sup_vis_points(const uint8_t *flags, const uint8_t *plane_px, const uint8_t *base_rgb, int n_pixels,
                        uint8_t *rgb)
{
    static const uint8_t plane_col[3][3] = { { 40, 90, 255 }, { 0, 220, 220 }, { 240, 220, 0 } };
    static const uint8_t white[3] = { 255, 255, 255 }, red[3] = { 230, 20, 20 }, mag[3] = { 255, 0, 255 };
    for (int i = 0; i < n_pixels; i++) {
        const uint8_t *b = base_rgb ? &base_rgb[3 * i] : NULL;
        const uint8_t f = flags[i];
        const uint8_t *c = NULL;
        if (f & SUP_PIX_FOOT) c = mag;
        else if (f & SUP_PIX_FILTERED) c = white;
        else if (f & SUP_PIX_GROUND) c = plane_col[plane_px[i] < 3 ? plane_px[i] : 0];
        else if (f & SUP_PIX_OBST) c = red;
        if (c) blend(b, c, 0.75, &rgb[3 * i]);
        else blend(b, white, 0.0, &rgb[3 * i]);
    }
}

void lrv_sup_vis_disparity(const int16_t *disp_q11_4, int n_pixels, int max_disp, uint8_t *rgb)
{
    for (int i = 0; i < n_pixels; i++) {
        if (disp_q11_4[i] < 0) {
            rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = 0;
            continue;
        }
        lrv_vis_ramp((double)disp_q11_4[i] / (16.0 * max_disp), &rgb[3 * i]);
    }
}
