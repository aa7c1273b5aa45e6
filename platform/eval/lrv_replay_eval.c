/* lrv_replay_eval.c - see lrv_replay_eval.h. */
#include "eval/lrv_replay_eval.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "k_gauss.h"
#include "slowloop.h"

static const double k_band_lo[LRV_RP_BANDS] = { 0.0, 12.0, 30.0, 60.0, 100.0 };

int lrv_rp_band(double range_m)
{
    if (!(range_m >= 0.0)) return -1;
    int b = 0;
    while (b + 1 < LRV_RP_BANDS && range_m >= k_band_lo[b + 1]) b++;
    return b;
}

const char *lrv_rp_band_name(int band)
{
    static const char *names[LRV_RP_BANDS] = { "0-12", "12-30", "30-60", "60-100", "100+" };
    return band >= 0 && band < LRV_RP_BANDS ? names[band] : "?";
}

/* ---- classifier image: owning row, owning window ------------------------ */

typedef struct {
    int present;
    int col_min, col_max;
    int idx[PYR_MAX_ROW_WINDOWS];   /* window index of each col, -1 none */
    double ox, oy;                  /* image point of row pyramid (0, 0) */
    double inv[2][2];               /* image offset -> row pyramid (x, y) */
} row_map_t;

/* Inverse of the affine map of window w (pyramid x, y -> image); -1 if singular. */
static int win_inverse(const pyr_window_t *w, double inv[2][2], double *ax_out, double *ay_out)
{
    const double ax = (w->quad[1][0] - w->quad[0][0]) / PYR_WIN_W, ay = (w->quad[1][1] - w->quad[0][1]) / PYR_WIN_W;
    const double bx = (w->quad[3][0] - w->quad[0][0]) / PYR_ROW_H, by = (w->quad[3][1] - w->quad[0][1]) / PYR_ROW_H;
    const double det = ax * by - ay * bx;
    if (!isfinite(det) || !(fabs(det) > 1e-12)) return -1;
    inv[0][0] = by / det;  inv[0][1] = -bx / det;
    inv[1][0] = -ay / det; inv[1][1] = ax / det;
    if (ax_out) *ax_out = ax;
    if (ay_out) *ay_out = ay;
    return 0;
}

static void build_rows(const pyr_window_t *win, int n, row_map_t rows[PYR_ROWS])
{
    for (int k = 0; k < PYR_ROWS; k++) {
        rows[k].present = 0;
        rows[k].col_min = PYR_MAX_ROW_WINDOWS;
        rows[k].col_max = -1;
        for (int j = 0; j < PYR_MAX_ROW_WINDOWS; j++) rows[k].idx[j] = -1;
    }
    for (int i = 0; i < n; i++) {
        const int k = win[i].row, j = win[i].col;
        if (k < 0 || k >= PYR_ROWS || j < 0 || j >= PYR_MAX_ROW_WINDOWS) continue;
        if (rows[k].idx[j] < 0) rows[k].idx[j] = i;
        if (j < rows[k].col_min) rows[k].col_min = j;
        if (j > rows[k].col_max) rows[k].col_max = j;
    }
    for (int k = 0; k < PYR_ROWS; k++) {
        row_map_t *r = &rows[k];
        if (r->col_max < 0) continue;
        const pyr_window_t *w = &win[r->idx[r->col_min]];
        double ax, ay;
        if (win_inverse(w, r->inv, &ax, &ay)) continue;
        r->ox = w->quad[0][0] - (double)PYR_WIN_STEP * r->col_min * ax;
        r->oy = w->quad[0][1] - (double)PYR_WIN_STEP * r->col_min * ay;
        r->present = 1;
    }
}

static void add_px(lrv_rp_err_t *e, int band, int cls, int gt_lethal);

/* The window owning pixel (u, v), -1 for none (see lrv_replay_eval.h). */
static int owner_at(const row_map_t rows[PYR_ROWS], int u, int v)
{
    int best_k = -1;
    double best_rd = 0.0, best_x = 0.0;
    for (int k = 0; k < PYR_ROWS; k++) {
        const row_map_t *r = &rows[k];
        if (!r->present) continue;
        const double dx = u + 0.5 - r->ox, dy = v + 0.5 - r->oy;
        const double x = r->inv[0][0] * dx + r->inv[0][1] * dy, y = r->inv[1][0] * dx + r->inv[1][1] * dy;
        if (!(y >= 0.0 && y < PYR_ROW_H)) continue;
        if (!(x >= (double)PYR_WIN_STEP * r->col_min && x < (double)PYR_WIN_STEP * r->col_max + PYR_WIN_W))
            continue;
        /* distance from the row's anchor line in units of the row's extent on that side */
        const double a = k == PYR_ROWS - 1 ? (double)PYR_ROW_H : 0.5 * PYR_ROW_H;
        const double rd = y < a ? (a - y) / a : (y - a) / (PYR_ROW_H - a);
        if (best_k < 0 || rd < best_rd) {
            best_k = k;
            best_rd = rd;
            best_x = x;
        }
    }
    if (best_k < 0) return -1;
    const row_map_t *r = &rows[best_k];
    /* nearest centre column 4j + 12.5, ties to the lower j */
    int j = (int)ceil((best_x - 0.5 * PYR_WIN_W) / PYR_WIN_STEP - 0.5);
    if (j < r->col_min) j = r->col_min;
    if (j > r->col_max) j = r->col_max;
    return r->idx[j];
}

void lrv_rp_paint(const pyr_window_t *win, const uint8_t *cls, int n, int width, int height, uint8_t *cls_img)
{
    if (!cls_img || width <= 0 || height <= 0) return;
    memset(cls_img, LRV_CLASS_NONE, (size_t)width * height);
    if (!win || !cls || n <= 0) return;
    row_map_t rows[PYR_ROWS];
    build_rows(win, n, rows);
    for (int v = 0; v < height; v++)
        for (int u = 0; u < width; u++) {
            const int i = owner_at(rows, u, v);
            if (i >= 0 && lrv_class_valid(cls[i])) cls_img[(size_t)v * width + u] = cls[i];
        }
}

void lrv_rp_paint_owner(const pyr_window_t *win, int n, int width, int height, int16_t *owner)
{
    if (!owner || width <= 0 || height <= 0) return;
    for (size_t i = 0; i < (size_t)width * height; i++) owner[i] = -1;
    if (!win || n <= 0) return;
    row_map_t rows[PYR_ROWS];
    build_rows(win, n, rows);
    for (int v = 0; v < height; v++)
        for (int u = 0; u < width; u++) owner[(size_t)v * width + u] = (int16_t)owner_at(rows, u, v);
}

void lrv_rp_eval_floor(const uint8_t *gt_cls, const float *range_m, const int16_t *owner, int n_win,
                       int n_pixels, int32_t *scratch, lrv_rp_eval_t *acc)
{
    if (!gt_cls || !range_m || !owner || !scratch || n_win <= 0) return;
    /* scratch[2i] traversable, scratch[2i + 1] lethal GT pixels window i owns */
    memset(scratch, 0, sizeof(int32_t) * 2 * (size_t)n_win);
    for (int i = 0; i < n_pixels; i++) {
        const uint8_t g = gt_cls[i];
        const int w = owner[i];
        if (w < 0 || w >= n_win || (g != LRV_GT_TRAVERSABLE && g != LRV_GT_LETHAL) || lrv_rp_band(range_m[i]) < 0)
            continue;
        scratch[2 * w + (g == LRV_GT_LETHAL)]++;
    }
    for (int i = 0; i < n_pixels; i++) {
        const uint8_t g = gt_cls[i];
        const int w = owner[i];
        const int b = lrv_rp_band(range_m[i]);
        if (w < 0 || w >= n_win || (g != LRV_GT_TRAVERSABLE && g != LRV_GT_LETHAL) || b < 0) continue;
        const int gl = g == LRV_GT_LETHAL;
        /* the best single class of the window: its GT majority, ties traversable */
        const int best = scratch[2 * w + 1] > scratch[2 * w] ? LRV_CLASS_OBSTACLE : LRV_CLASS_GROUND;
        add_px(&acc->floor, b, (uint8_t)best, gl);
        add_px(&acc->trav, b, LRV_CLASS_GROUND, gl);
    }
}

/* ---- stereo-label image: central tiles ---------------------------------- */

sup_rect_t lrv_rp_label_rect(sup_rect_t r)
{
    return sl_label_rect(r);
}

void lrv_rp_paint_tiles(const pyr_window_t *win, const uint8_t *cls, int n, int width, int height, uint8_t *lab_img,
                        float *dist)
{
    if (!lab_img || width <= 0 || height <= 0) return;
    memset(lab_img, LRV_CLASS_NONE, (size_t)width * height);
    if (!win || !cls || !dist || n <= 0) return;
    for (size_t i = 0; i < (size_t)width * height; i++) dist[i] = INFINITY;
    for (int i = 0; i < n; i++) {
        if (!lrv_class_valid(cls[i])) continue;
        const sup_rect_t r = lrv_rp_label_rect(win[i].rect);
        const int tx = r.x + r.w / 4, ty = r.y + r.h / 4, tw = r.w / 2, th = r.h / 2;
        if (tw < 1 || th < 1) continue;
        const double cx = tx + 0.5 * tw, cy = ty + 0.5 * th;
        const int u0 = tx < 0 ? 0 : tx, v0 = ty < 0 ? 0 : ty;
        const int u1 = tx + tw > width ? width : tx + tw, v1 = ty + th > height ? height : ty + th;
        for (int v = v0; v < v1; v++) {
            const double dv = (v + 0.5 - cy) / (0.5 * th);
            for (int u = u0; u < u1; u++) {
                const double du = (u + 0.5 - cx) / (0.5 * tw);
                const float d = (float)(du * du + dv * dv);
                const size_t p = (size_t)v * width + u;
                if (d < dist[p]) {
                    dist[p] = d;
                    lab_img[p] = cls[i];
                }
            }
        }
    }
}

/* ---- ground truth -------------------------------------------------------- */

int64_t lrv_rp_gt_range(const sup_cam_t *c, const lrv_gt_frame_t *gt, float *range_m)
{
    if (!c || !gt || !range_m || gt->width != c->width || gt->height != c->height) return -1;
    const int W = c->width, H = c->height;
    int64_t n = 0;
    for (int v = 0; v < H; v++) {
        for (int u = 0; u < W; u++) {
            const int i = v * W + u;
            const uint8_t g = gt->cls[i];
            const double z = gt->depth_m[i];
            range_m[i] = -1.0f;
            if ((g != LRV_GT_TRAVERSABLE && g != LRV_GT_LETHAL) || !(z > 0.0) || !isfinite(z)) continue;
            const double xc = z * ((double)u - c->cx) / c->fx, yc = z * ((double)v - c->cy) / c->fy;
            double p[2];
            for (int r = 0; r < 2; r++)
                p[r] = c->R_body_cam[r * 3] * xc + c->R_body_cam[r * 3 + 1] * yc + c->R_body_cam[r * 3 + 2] * z +
                       c->t_body_cam[r];
            range_m[i] = (float)hypot(p[0], p[1]);
            n++;
        }
    }
    return n;
}

/* ---- error --------------------------------------------------------------- */

static void add_px(lrv_rp_err_t *e, int band, int cls, int gt_lethal)
{
    const int lethal = lrv_class_lethal(cls);
    if (lethal < 0) return;
    const int wrong = lethal != gt_lethal;
    e->px++;
    e->wrong += wrong;
    e->band_px[band]++;
    e->band_wrong[band] += wrong;
    e->class_px[cls]++;
    e->class_wrong[cls] += wrong;
    if (gt_lethal) {
        e->gt_lethal++;
        e->missed += wrong;
        e->band_gt_lethal[band]++;
        e->band_missed[band] += wrong;
    }
}

void lrv_rp_eval_frame(const uint8_t *gt_cls, const float *range_m, const uint8_t *cls_img,
                       const uint8_t *lab_img, int n_pixels, lrv_rp_eval_t *acc)
{
    acc->frames++;
    if (!gt_cls || !range_m) return;
    for (int i = 0; i < n_pixels; i++) {
        const uint8_t g = gt_cls[i];
        if (g != LRV_GT_TRAVERSABLE && g != LRV_GT_LETHAL) continue;
        const int b = lrv_rp_band(range_m[i]);
        if (b < 0) continue;
        acc->gt_px++;
        acc->gt_band_px[b]++;
        const int gl = g == LRV_GT_LETHAL;
        if (cls_img) add_px(&acc->cls, b, cls_img[i], gl);
        if (lab_img) add_px(&acc->lab, b, lab_img[i], gl);
        if (cls_img && lab_img && lrv_class_lethal(lab_img[i]) >= 0) add_px(&acc->cls_on_lab, b, cls_img[i], gl);
    }
}

static void err_add(lrv_rp_err_t *a, const lrv_rp_err_t *b)
{
    a->px += b->px;
    a->wrong += b->wrong;
    for (int k = 0; k < LRV_RP_BANDS; k++) {
        a->band_px[k] += b->band_px[k];
        a->band_wrong[k] += b->band_wrong[k];
    }
    for (int c = 0; c < LRV_CLASSES; c++) {
        a->class_px[c] += b->class_px[c];
        a->class_wrong[c] += b->class_wrong[c];
    }
    a->gt_lethal += b->gt_lethal;
    a->missed += b->missed;
    for (int k = 0; k < LRV_RP_BANDS; k++) {
        a->band_gt_lethal[k] += b->band_gt_lethal[k];
        a->band_missed[k] += b->band_missed[k];
    }
}

void lrv_rp_eval_add(lrv_rp_eval_t *acc, const lrv_rp_eval_t *one)
{
    acc->frames += one->frames;
    acc->gt_px += one->gt_px;
    for (int k = 0; k < LRV_RP_BANDS; k++) acc->gt_band_px[k] += one->gt_band_px[k];
    err_add(&acc->cls, &one->cls);
    err_add(&acc->lab, &one->lab);
    err_add(&acc->cls_on_lab, &one->cls_on_lab);
    err_add(&acc->floor, &one->floor);
    err_add(&acc->trav, &one->trav);
}

int64_t lrv_rp_pixels(const lrv_rp_err_t *e, int lo, int hi)
{
    int64_t n = 0;
    if (lo < 0) lo = 0;
    if (hi >= LRV_RP_BANDS) hi = LRV_RP_BANDS - 1;
    for (int b = lo; b <= hi; b++) n += e->band_px[b];
    return n;
}

double lrv_rp_error(const lrv_rp_err_t *e, int lo, int hi)
{
    int64_t n = 0, w = 0;
    if (lo < 0) lo = 0;
    if (hi >= LRV_RP_BANDS) hi = LRV_RP_BANDS - 1;
    for (int b = lo; b <= hi; b++) {
        n += e->band_px[b];
        w += e->band_wrong[b];
    }
    return n > 0 ? (double)w / (double)n : 0.0;
}

double lrv_rp_class_error(const lrv_rp_err_t *e, int cls)
{
    if (!lrv_class_valid(cls) || e->class_px[cls] <= 0) return 0.0;
    return (double)e->class_wrong[cls] / (double)e->class_px[cls];
}

lrv_rp_confusion_t lrv_rp_confusion(const lrv_rp_err_t *e, int lo, int hi)
{
    lrv_rp_confusion_t c = { 0, 0, 0, 0 };
    if (lo < 0) lo = 0;
    if (hi >= LRV_RP_BANDS) hi = LRV_RP_BANDS - 1;
    for (int b = lo; b <= hi; b++) {
        const int64_t l = e->band_gt_lethal[b], fn = e->band_missed[b];
        const int64_t fp = e->band_wrong[b] - fn;
        c.tp += l - fn;
        c.fn += fn;
        c.fp += fp;
        c.tn += e->band_px[b] - l - fp;
    }
    return c;
}

double lrv_rp_balanced_error(const lrv_rp_confusion_t *c)
{
    const int64_t pos = c->tp + c->fn, neg = c->fp + c->tn;
    if (pos > 0 && neg > 0) return 0.5 * ((double)c->fn / (double)pos + (double)c->fp / (double)neg);
    if (pos > 0) return (double)c->fn / (double)pos;
    if (neg > 0) return (double)c->fp / (double)neg;
    return 0.0;
}

double lrv_rp_lethal_recall(const lrv_rp_confusion_t *c)
{
    const int64_t pos = c->tp + c->fn;
    return pos > 0 ? (double)c->tp / (double)pos : 0.0;
}

double lrv_rp_lethal_precision(const lrv_rp_confusion_t *c)
{
    const int64_t called = c->tp + c->fp;
    return called > 0 ? (double)c->tp / (double)called : 0.0;
}

/* ---- adaptation ---------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double lrv_rp_median(const double *x, int n)
{
    double tmp[LRV_RP_MEDIAN_MAX];
    if (!x || n <= 0 || n > LRV_RP_MEDIAN_MAX) return 0.0;
    memcpy(tmp, x, (size_t)n * sizeof tmp[0]);
    qsort(tmp, (size_t)n, sizeof tmp[0], cmp_double);
    return n & 1 ? tmp[n / 2] : 0.5 * (tmp[n / 2 - 1] + tmp[n / 2]);
}

/* Frames before the first index k with x[k..k+sustain-1] all <= thr; -1 never. */
static int frames_until(const double *x, int n, double thr, int sustain)
{
    for (int k = 0; k + sustain <= n; k++) {
        int ok = 1;
        for (int j = k; j < k + sustain && ok; j++) ok = x[j] <= thr;
        if (ok) return k;
    }
    return -1;
}

int lrv_rp_adapt(const double *before, int nb, const double *after, int na, double factor, int level_frames,
                 int sustain, lrv_rp_adapt_t *out)
{
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    out->to_pre = out->to_pre_sustained = out->to_own = out->to_own_sustained = -1;
    if (!before || !after || nb < 1 || na < 1 || !(factor >= 1.0) || level_frames < 1 || sustain < 1) return -1;
    out->n_before = nb;
    out->n_after = na;
    const int lb = nb < level_frames ? nb : level_frames, la = na < level_frames ? na : level_frames;
    out->pre_level = lrv_rp_median(before + nb - lb, lb);
    out->own_level = lrv_rp_median(after + na - la, la);
    out->first_error = after[0];
    out->peak_error = after[0];
    for (int k = 1; k < na; k++)
        if (after[k] > out->peak_error) out->peak_error = after[k];
    out->to_pre = frames_until(after, na, factor * out->pre_level, 1);
    out->to_pre_sustained = frames_until(after, na, factor * out->pre_level, sustain);
    out->to_own = frames_until(after, na, factor * out->own_level, 1);
    out->to_own_sustained = frames_until(after, na, factor * out->own_level, sustain);
    return 0;
}
