/* slowloop.c - the long-range slow loop; see slowloop.h. */
#include "slowloop.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "k_gauss.h"
#include "lrv_assert.h"

void sl_cfg_default(sl_cfg_t *cfg)
{
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    sup_cfg_default(&cfg->sup);
    pyr_cfg_default(&cfg->pyr);
    cfg->features = SL_FEATURES_CONV;
    cfg->sgd.lr_q0_31 = INT32_C(1) << 27;       /* 2^-4 (tuned on training worlds, slowloop.h) */
    cfg->sgd.decay_q0_31 = INT32_C(1) << 21;    /* 2^-10 (issue 15, training worlds: docs/tuning/slowloop.md) */
    cfg->fixed_w0 = 0;
    cfg->ring_cap = SL_RING_CAP;
    cfg->expire_ns = SL_EXPIRE_NS;
    cfg->plane_hold_ns = SL_PLANE_HOLD_NS;
    cfg->period_ns = SL_PERIOD_NS;
    cfg->label_max_range_m = 15.0f;            /* slowloop.h */
    cfg->default_plane.n[2] = 1.0f;
    cfg->default_plane.d = 0.0f;
    sup_stereo_params_default(&cfg->stereo_pts);
}

const char *sl_cfg_check(const sl_cfg_t *cfg)
{
    if (!cfg) return "cfg";
    if (cfg->features != SL_FEATURES_CONV && cfg->features != SL_FEATURES_RBF) return "features";
    if (cfg->features == SL_FEATURES_CONV && !cfg->conv) return "conv";
    if (cfg->features == SL_FEATURES_RBF && !cfg->rbf) return "rbf";
    if (!cfg->w0) return "w0";
    if (cfg->sgd.lr_q0_31 < 0) return "sgd.lr_q0_31";
    if (cfg->sgd.decay_q0_31 < 0) return "sgd.decay_q0_31";
    if (cfg->fixed_w0 != 0 && cfg->fixed_w0 != 1) return "fixed_w0";
    if (cfg->ring_cap < 1 || cfg->ring_cap > SL_RING_CAP) return "ring_cap";
    if (cfg->expire_ns < 1 || cfg->expire_ns > SL_MAX_EXPIRE_NS) return "expire_ns";
    if (cfg->plane_hold_ns < 0 || cfg->plane_hold_ns > SL_MAX_EXPIRE_NS) return "plane_hold_ns";
    if (cfg->period_ns < 0) return "period_ns";
    if (!(cfg->label_max_range_m >= 0.0f && cfg->label_max_range_m <= 1000.0f)) return "label_max_range_m";
    for (int i = 0; i < 3; i++)
        if (!isfinite(cfg->default_plane.n[i])) return "default_plane";
    if (!isfinite(cfg->default_plane.d)) return "default_plane";
    if (sup_stereo_params_check(&cfg->stereo_pts) || sup_stereo_max_points(&cfg->stereo_pts) > SL_MAX_STEREO)
        return "stereo_pts";
    return NULL;
}

lrv_status_t sl_init(sl_state_t *s, const sl_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (!cfg->w0 || (cfg->features == SL_FEATURES_CONV && !cfg->conv) ||
        (cfg->features == SL_FEATURES_RBF && !cfg->rbf))
        return LRV_ERR_ARG;
    if (sl_cfg_check(cfg)) return LRV_ERR_RANGE;
    if (cfg->features == SL_FEATURES_RBF && cfg->rbf->magic != K_RBF_MODEL_MAGIC) return LRV_ERR_STATE;
    s->cfg = *cfg;
    s->cfg.pyr.cam = cfg->sup.cam;
    s->cfg.sup.clock = cfg->clock;
    s->cfg.sup.planes.clock = cfg->clock;
    s->cfg.pyr.clock = cfg->clock;
    lrv_status_t st = sup_init(&s->sup, &s->cfg.sup);
    if (st != LRV_OK) return st;
    st = pyr_init(&s->pyr, &s->cfg.pyr);
    if (st != LRV_OK) return st;
    st = k_ctx_init(&s->ctx, s->conv_scratch, sizeof s->conv_scratch);
    if (st != LRV_OK) return st;
    s->w0 = *cfg->w0;
    s->w = *cfg->w0;
    s->frame = 0;
    s->last_t_ns = INT64_MIN;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    s->pyr_valid = 0;
    s->have_plane = 0;
    s->plane_t_ns = 0;
    memset(&s->plane, 0, sizeof s->plane);
    s->n_win = 0;
    for (int c = 0; c < LRV_CLASSES; c++) {
        s->ring[c].head = 0;
        s->ring[c].count = 0;
    }
    s->conf_uq0_16 = 0;
    s->conf_frame = -1;
    s->conf_t_ns = -1;
    s->conf_samples = 0;
    s->ready = 1;
    return LRV_OK;
}

/* ---- rings -------------------------------------------------------------- */

static sl_sample_t *ring_at(sl_ring_t *r, int cap, int i)
{
    int32_t k = r->head + i;
    if (k >= cap) k -= cap;
    return &r->s[k];
}

/* Removes the samples of every buffer that are at least expire_ns older
 * than the frame captured at now_ns. */
static int32_t ring_expire(sl_state_t *s, int64_t now_ns)
{
    const int cap = s->cfg.ring_cap;
    int32_t n = 0;
    for (int c = 0; c < LRV_CLASSES; c++) {
        sl_ring_t *r = &s->ring[c];
        /* oldest first: the ring is in capture order */
        for (int i = 0; i < SL_RING_CAP && r->count > 0; i++) {
            const sl_sample_t *o = &r->s[r->head];
            if (now_ns - o->t_ns < s->cfg.expire_ns) break;
            r->head = r->head + 1 >= cap ? 0 : r->head + 1;
            r->count--;
            n++;
        }
    }
    return n;
}

static void ring_push(sl_state_t *s, int cls, int64_t t_ns, const int16_t *x, const sup_label_t *lb)
{
    const int cap = s->cfg.ring_cap;
    sl_ring_t *r = &s->ring[cls];
    sl_sample_t *d;
    if (r->count >= cap) {   /* full: the oldest goes */
        d = &r->s[r->head];
        r->head = r->head + 1 >= cap ? 0 : r->head + 1;
    } else {
        d = ring_at(r, cap, r->count);
        r->count++;
    }
    memset(d, 0, sizeof *d);
    memcpy(d->x, x, sizeof d->x);
    memcpy(d->p_uq1_15, lb->p_uq1_15, sizeof d->p_uq1_15);
    d->t_uq1_16 = cls == LRV_CLASS_GROUND     ? 2u * lb->g_uq1_15
                : cls == LRV_CLASS_OBSTACLE   ? 2u * lb->o_uq1_15
                                              : K_LOGREG_ONE_UQ1_16;
    d->t_ns = t_ns;
    d->label = (uint8_t)cls;
}

int sl_ring_count(const sl_state_t *s, int cls)
{
    if (!s || !s->ready || !lrv_class_valid(cls)) return -1;
    return s->ring[cls].count;
}

lrv_status_t sl_ring_sample_copy(const sl_state_t *s, int cls, int i, sl_sample_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (!lrv_class_valid(cls)) return LRV_ERR_RANGE;
    const sl_ring_t *r = &s->ring[cls];
    if (i < 0 || i >= r->count) return LRV_ERR_RANGE;
    int32_t k = r->head + i;
    if (k >= s->cfg.ring_cap) k -= s->cfg.ring_cap;
    *out = r->s[k];
    return LRV_OK;
}

lrv_status_t sl_weights_copy(const sl_state_t *s, k_logreg_weights_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    *out = s->w;
    return LRV_OK;
}

lrv_status_t sl_telemetry(const sl_state_t *s, sl_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    out->sl = s->tel;
    out->sup = s->sup.tel;
    out->gp = s->sup.gp.tel;
    out->pyr = s->pyr.tel;
    return LRV_OK;
}

/* ---- features ----------------------------------------------------------- */

lrv_status_t sl_features(sl_state_t *s)
{
    if (!s) return LRV_ERR_ARG;
    if (!s->ready || !s->pyr_valid) return LRV_ERR_STATE;
    const pyr_out_t *po = &s->pyr_out;
    const int n_tab = po->n_windows;
    if (po->n_rows != PYR_ROWS || n_tab != s->n_win || n_tab > SL_MAX_POINTS) return LRV_ERR_STATE;
    for (int k = 0; k < PYR_ROWS; k++) {
        const pyr_row_t *row = &po->rows[k];
        const int w = row->width;
        const int16_t *yuv = po->yuv[k];
        if (row->n_windows == 0) continue;
        if (w < PYR_WIN_W || w > PYR_MAX_W || row->first_window < 0 ||
            row->first_window + row->n_windows > n_tab)
            return LRV_ERR_STATE;
        if (s->cfg.features == SL_FEATURES_CONV) {
            int32_t n_out = 0;
            const k_dims_t dims = { w, PYR_ROW_H };
            const size_t need = k_convfeat_s16_get_buffer_size(dims);
            if (need == 0 || need > sizeof s->conv_scratch) return LRV_ERR_SIZE;
            const lrv_status_t st = k_convfeat_s16(&s->ctx, s->cfg.conv, dims, yuv,
                                                   &s->feat[row->first_window][0], &n_out);
            if (st != LRV_OK) return st;
            if (n_out != row->n_windows) return LRV_ERR_STATE;
        } else {
            const int n = PYR_ROW_H * w;
            for (int i = 0; i < n; i++) {
                s->y8[i] = pyr_u8_of_y_q5_10(yuv[i]);
                s->u8[i] = pyr_u8_of_uv_q5_10(yuv[n + i]);
                s->v8[i] = pyr_u8_of_uv_q5_10(yuv[2 * n + i]);
            }
            const k_dims_t dims = { w, PYR_ROW_H };
            const k_rbf_planes_t img = { s->y8, s->u8, s->v8, w };
            for (int j = 0; j < row->n_windows; j++) {
                const k_rbf_window_t rw = { 4 * j + (PYR_WIN_W - K_RBF_WIN) / 2,   /* 4j + 7 */
                                            (PYR_ROW_H - K_RBF_WIN) / 2 };
                const lrv_status_t st = k_rbf_u8(&s->ctx, s->cfg.rbf, dims, &img, rw,
                                                 &s->feat[row->first_window + j][0]);
                if (st != LRV_OK) return st;
            }
        }
    }
    return LRV_OK;
}

/* ---- training ----------------------------------------------------------- */

static int argmax5(const uint16_t *p)
{
    int b = 0;
    for (int c = 1; c < K_LOGREG_CLASSES; c++)
        if (p[c] > p[b]) b = c;
    return b;
}

lrv_status_t sl_train(sl_state_t *s, int32_t *n_samples)
{
    if (!s) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    int32_t pos[LRV_CLASSES] = { 0 }, total = 0, correct = 0;
    for (int c = 0; c < LRV_CLASSES; c++) total += s->ring[c].count;
    for (int32_t it = 0; it < total && it < LRV_CLASSES * SL_RING_CAP; it++) {
        /* buffer whose next sample has the smallest key (2 pos + 1) / (2 n) */
        int best = -1;
        for (int c = 0; c < LRV_CLASSES; c++) {
            const int32_t n = s->ring[c].count;
            if (pos[c] >= n) continue;
            if (best < 0 || (int64_t)(2 * pos[c] + 1) * s->ring[best].count <
                                (int64_t)(2 * pos[best] + 1) * n)
                best = c;
        }
        if (best < 0) break;
        const sl_sample_t *sm = ring_at(&s->ring[best], s->cfg.ring_cap, pos[best]);
        pos[best]++;
        const int lab = sm->label;
        uint16_t p[K_LOGREG_CLASSES];
        lrv_status_t st;
        if (s->cfg.fixed_w0) {
            st = k_logreg_forward_s16(&s->ctx, &s->w, 1, sm->x, p);
        } else {
            uint32_t t[K_LOGREG_CLASSES];
            uint8_t mask = 0;
            st = k_logreg_target(lab, sm->t_uq1_16, t, &mask);
            if (st == LRV_OK) st = k_logreg_sgd_s16(&s->ctx, &s->cfg.sgd, &s->w0, sm->x, t, mask, p, &s->w);
        }
        if (st != LRV_OK) return st;
        correct += argmax5(p) == lab;
    }
    if (total > 0) {
        s->conf_uq0_16 = (uint16_t)(((int64_t)correct * 65535 + total / 2) / total);
        s->conf_frame = s->frame;
        s->conf_t_ns = s->last_t_ns;
    }
    s->conf_samples = total;
    if (n_samples) *n_samples = total;
    return LRV_OK;
}

/* ---- classification ----------------------------------------------------- */

lrv_status_t sl_classify(sl_state_t *s, sl_out_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    if (!s->ready || !s->pyr_valid) return LRV_ERR_STATE;
    const pyr_window_t *win = s->pyr_out.win;
    const int n = s->pyr_out.n_windows;
    if (n != s->n_win || n > SL_MAX_POINTS) return LRV_ERR_STATE;
    for (int i = 0; i < n; i++) {
        const lrv_status_t st = k_logreg_forward_s16(&s->ctx, &s->w, 1, s->feat[i], s->p[i]);
        if (st != LRV_OK) return st;
        sl_point_t *o = &out->pts[i];
        const int cls = argmax5(s->p[i]);
        const int lethal = lrv_class_lethal(cls) == 1;
        const float *g = lethal ? win[i].ground : win[i].centre;
        o->xyz[0] = g[0];
        o->xyz[1] = g[1];
        o->xyz[2] = g[2];
        memcpy(o->p_uq0_16, s->p[i], sizeof o->p_uq0_16);
        o->cls = (uint8_t)cls;
        o->label = s->lab[i].cls;
        o->used_ground = (uint8_t)lethal;
        o->pyr_flags = win[i].flags;
        o->row = win[i].row;
        o->reserved = 0;
        o->col = win[i].col;
        o->reserved2 = 0;
    }
    out->n_points = n;
    return LRV_OK;
}

/* ---- the frame ---------------------------------------------------------- */

sup_rect_t sl_label_rect(sup_rect_t r)
{
    if (r.w > K_GAUSS_MAX_TAPS) {
        r.x = (int16_t)(r.x + (r.w - K_GAUSS_MAX_TAPS) / 2);
        r.w = K_GAUSS_MAX_TAPS;
    }
    if (r.h > K_GAUSS_MAX_TAPS) {
        r.y = (int16_t)(r.y + (r.h - K_GAUSS_MAX_TAPS) / 2);
        r.h = K_GAUSS_MAX_TAPS;
    }
    if (r.w < 1) r.w = 1;
    if (r.h < 1) r.h = 1;
    return r;
}

static lrv_status_t add_samples(sl_state_t *s, const sl_in_t *in, sl_out_t *out)
{
    const int64_t t_ns = in->stamp.t_ns;
    const pyr_window_t *win = s->pyr_out.win;
    for (int i = 0; i < s->n_win; i++) s->rect[i] = sl_label_rect(win[i].rect);
    const lrv_status_t st = sup_label_windows(&s->sup, s->rect, s->n_win, s->lab);
    if (st != LRV_OK) return st;
    if (in->teacher && in->teacher(in->teacher_ctx, s->rect, s->n_win, s->lab)) return LRV_ERR_STATE;
    for (int i = 0; i < s->n_win; i++) {
        const int cls = s->lab[i].cls;
        if (!lrv_class_valid(cls)) continue;
        out->n_labelled++;
        if (win[i].flags & PYR_WIN_OFF_IMAGE) continue;
        if (s->cfg.label_max_range_m > 0.0f) {
            /* only windows whose centre ground point is within stereo's reliable range train */
            if (win[i].flags & (PYR_WIN_CENTRE_NO_GROUND | PYR_WIN_CENTRE_FAR)) continue;
            const float x = win[i].centre[0], y = win[i].centre[1];
            if (!(x * x + y * y <= s->cfg.label_max_range_m * s->cfg.label_max_range_m)) continue;
        }
        ring_push(s, cls, t_ns, s->feat[i], &s->lab[i]);
        out->n_added[cls]++;
    }
    return LRV_OK;
}

/* out's header for a frame about to run; the state's per-frame results
 * cleared. */
static void begin_frame(sl_state_t *s, const sl_in_t *in, sl_out_t *out)
{
    memset(out, 0, offsetof(sl_out_t, pts));
    out->stamp = in->stamp;
    out->pose = in->pose;
    out->frame = s->frame;
    out->sup_reason = SUP_REASON_OK;
    out->plane_source = SL_PLANE_DEFAULT;
    out->pyr_status = LRV_OK;
    s->pyr_valid = 0;
    s->n_win = 0;
    s->conf_samples = 0;
    for (int i = 0; i < SL_MAX_POINTS; i++) s->lab[i].cls = LRV_CLASS_NONE;
}

/* Steps 1-3: the supervisor, the plane for the pyramid, the pyramid. */
static lrv_status_t see(sl_state_t *s, const sl_in_t *in, sl_out_t *out)
{
    const sup_in_t si = { in->stamp, in->width, in->height, in->left_rgb, in->right_rgb };
    lrv_status_t st = sup_step(&s->sup, &si, &s->sup_out);
    if (st != LRV_OK) return st;
    out->supervised = s->sup_out.supervised && s->sup_out.planes.n_planes > 0;
    out->sup_reason = s->sup_out.reason;
    if (out->supervised) {
        s->plane = s->sup_out.planes.planes[0].plane;
        s->plane_t_ns = in->stamp.t_ns;
        s->have_plane = 1;
        out->plane_source = SL_PLANE_FITTED;
        out->plane = s->plane;
    } else if (s->have_plane && in->stamp.t_ns - s->plane_t_ns <= s->cfg.plane_hold_ns) {
        out->plane_source = SL_PLANE_HELD;
        out->plane = s->plane;
    } else {
        out->plane = s->cfg.default_plane;
    }
    const pyr_in_t pi = { in->stamp, in->width, in->height, in->left_rgb, out->plane };
    const lrv_status_t ps = pyr_step(&s->pyr, &pi, &s->pyr_out);
    out->pyr_status = ps;
    if (ps == LRV_ERR_RANGE) return LRV_OK;   /* a refused plane: nothing to classify */
    if (ps != LRV_OK) return ps;
    if (!LRV_ASSERT(&s->tel, s->pyr_out.n_windows >= 0 && s->pyr_out.n_windows <= SL_MAX_POINTS))
        return LRV_ERR_STATE;
    s->n_win = s->pyr_out.n_windows;
    s->pyr_valid = 1;
    return LRV_OK;
}

/* Steps 4-8 on a frame whose pyramid succeeded. */
static lrv_status_t learn_and_classify(sl_state_t *s, const sl_in_t *in, sl_out_t *out)
{
    lrv_status_t st = sl_features(s);
    if (st == LRV_OK && out->supervised) {
        st = add_samples(s, in, out);
        if (st == LRV_OK) {
            int32_t n = 0;
            st = sl_train(s, &n);
            out->trained = st == LRV_OK && !s->cfg.fixed_w0 && n > 0;
        }
    }
    if (st == LRV_OK) st = sl_classify(s, out);
    return st;
}

static void end_frame(sl_state_t *s, lrv_status_t st, sl_out_t *out)
{
    if (st != LRV_OK) {
        s->pyr_valid = 0;
        out->n_points = 0;
        out->trained = 0;
    }
    for (int c = 0; c < LRV_CLASSES; c++) {
        (void)LRV_ASSERT(&s->tel, s->ring[c].count >= 0 && s->ring[c].count <= s->cfg.ring_cap);
        out->n_live[c] = s->ring[c].count;
    }
    out->conf_samples = s->conf_samples;
    out->conf_uq0_16 = s->conf_uq0_16;
    out->conf_frame = s->conf_frame;
    out->conf_t_ns = s->conf_t_ns;
    s->frame++;
}

lrv_status_t sl_step(sl_state_t *s, const sl_in_t *in, sl_out_t *out)
{
    if (!s || !in || !out || !in->left_rgb || !in->right_rgb) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    if (in->width != s->cfg.sup.cam.width || in->height != s->cfg.sup.cam.height) return LRV_ERR_SIZE;
    if (s->frame >= INT32_MAX - 1 || in->stamp.t_ns <= s->last_t_ns) return LRV_ERR_RANGE;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    s->last_t_ns = in->stamp.t_ns;
    begin_frame(s, in, out);
    out->n_expired = ring_expire(s, in->stamp.t_ns);
    lrv_status_t st = see(s, in, out);
    out->n_stereo = 0;
    out->reserved3 = 0;
    if (st == LRV_OK) st = sup_stereo_points(&s->sup, &s->cfg.stereo_pts, out->stereo, SL_MAX_STEREO, &out->n_stereo);
    if (st == LRV_OK && s->pyr_valid) st = learn_and_classify(s, in, out);
    end_frame(s, st, out);
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return st;
}
