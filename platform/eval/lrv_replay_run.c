/* lrv_replay_run.c - see lrv_replay_run.h. */
#include "eval/lrv_replay_run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eval/lrv_rig.h"
#include "eval/lrv_sup_set.h"
#include "timing/lrv_timing.h"

#define W LRV_RP_W
#define H LRV_RP_H

static const char *k_eye_name[2] = { "left", "right" };

lrv_status_t lrv_rp_run_init(lrv_rp_run_t *r, const lrv_rp_run_cfg_t *cfg)
{
    if (!r || !cfg) return LRV_ERR_ARG;
    if (cfg->eye_mask < 1 || cfg->eye_mask > 3 || !cfg->w0) return LRV_ERR_ARG;
    if (cfg->teacher < LRV_RP_TEACHER_STEREO || cfg->teacher > LRV_RP_TEACHER_ORACLE_ALL) return LRV_ERR_ARG;
    if (cfg->n_sup_set < 0 || cfg->n_sup_set > LRV_RP_MAX_SUP_SET) return LRV_ERR_ARG;
    if (cfg->features == SL_FEATURES_RBF ? !cfg->rbf : cfg->features == SL_FEATURES_CONV ? !cfg->conv : 1)
        return LRV_ERR_ARG;
    memset(r, 0, sizeof *r);
    r->cfg = *cfg;
    r->t_last_ns = INT64_MIN;
    return LRV_OK;
}

static lrv_status_t init_eye(lrv_rp_run_t *r, int eye, const sup_cam_t *cam)
{
    sl_cfg_t cfg;
    sl_cfg_default(&cfg);
    cfg.sup.cam = *cam;
    cfg.pyr.cam = *cam;
    cfg.features = r->cfg.features;
    cfg.fixed_w0 = r->cfg.fixed_w0;
    cfg.rbf = r->cfg.rbf;
    cfg.conv = r->cfg.conv;
    cfg.w0 = r->cfg.w0;
    cfg.clock = lrv_clock_monotonic();        /* the loops' telemetry times their steps */
    if (r->cfg.lr_q0_31 > 0) cfg.sgd.lr_q0_31 = r->cfg.lr_q0_31;
    if (r->cfg.decay_q0_31 > 0) cfg.sgd.decay_q0_31 = r->cfg.decay_q0_31;
    if (r->cfg.label_max_m > 0.0f) cfg.label_max_range_m = r->cfg.label_max_m;
    for (int k = 0; k < r->cfg.n_sup_set; k++)
        if (lrv_sup_cfg_set(&cfg.sup, r->cfg.sup_set_key[k], r->cfg.sup_set_val[k], NULL, NULL)) {
            snprintf(r->err, sizeof r->err, "unknown supervisor parameter in '%s'", r->cfg.sup_set_key[k]);
            return LRV_ERR_ARG;
        }
    const char *bad = sl_cfg_check(&cfg);
    if (!bad) bad = sup_cfg_check(&cfg.sup);
    if (!bad) bad = pyr_cfg_check(&cfg.pyr);
    const lrv_status_t st = sl_init(&r->sl[eye], &cfg);
    if (st != LRV_OK) {
        snprintf(r->err, sizeof r->err, "the slow loop rejected the %s eye's calibration: %s (%s)", k_eye_name[eye],
                 bad ? bad : "?", lrv_status_str(st));
        return st;
    }
    r->cam[eye] = *cam;
    r->eye_ready[eye] = 1;
    return LRV_OK;
}

static int cam_equal(const sup_cam_t *a, const sup_cam_t *b)
{
    if (a->width != b->width || a->height != b->height || a->fx != b->fx || a->fy != b->fy || a->cx != b->cx ||
        a->cy != b->cy || a->baseline_m != b->baseline_m)
        return 0;
    for (int i = 0; i < 9; i++)
        if (a->R_body_cam[i] != b->R_body_cam[i]) return 0;
    for (int i = 0; i < 3; i++)
        if (a->t_body_cam[i] != b->t_body_cam[i]) return 0;
    return 1;
}

static lrv_rp_frame_stat_t *series_entry(lrv_rp_run_t *r, int log, uint32_t frame)
{
    for (int k = r->n_series - 1; k >= 0 && k >= r->n_series - 8; k--)
        if (r->series[k].log == log && r->series[k].frame == frame) return &r->series[k];
    if (r->n_series >= LRV_RP_MAX_SERIES) {
        r->series_dropped++;
        return NULL;
    }
    lrv_rp_frame_stat_t *f = &r->series[r->n_series++];
    memset(f, 0, sizeof *f);
    f->log = log;
    f->frame = frame;
    return f;
}

static void totals_add_frame(lrv_rp_totals_t *t, const sl_out_t *o, lrv_status_t st, int gt, const lrv_rp_eval_t *one)
{
    t->frames++;
    if (st != LRV_OK) {
        t->frames_failed++;
        return;
    }
    t->frames_supervised += o->supervised != 0;
    t->frames_trained += o->trained != 0;
    t->frames_no_pyramid += o->pyr_status != LRV_OK;
    if (gt) {
        t->frames_gt++;
        lrv_rp_eval_add(&t->ev, one);
    }
}

/* sl_teacher_fn of the oracles (lrv_replay_run.h). */
static int oracle_teacher(void *ctx, const sup_rect_t *rects, int n, sup_label_t *labels)
{
    lrv_rp_run_t *r = ctx;
    const lrv_gt_frame_t *gt = r->range_ok ? r->teach_gt : NULL;
    for (int i = 0; i < n; i++) {
        sup_label_t *lb = &labels[i];
        const int had = lrv_class_valid(lb->cls);
        memset(lb->p_uq1_15, 0, sizeof lb->p_uq1_15);
        lb->cls = LRV_CLASS_NONE;
        if (!gt || (r->cfg.teacher == LRV_RP_TEACHER_ORACLE && !had)) continue;
        const sup_rect_t q = rects[i];
        const int tx = q.x + q.w / 4, ty = q.y + q.h / 4, tw = q.w / 2, th = q.h / 2;
        const int u0 = tx < 0 ? 0 : tx, v0 = ty < 0 ? 0 : ty;
        const int u1 = tx + tw > W ? W : tx + tw, v1 = ty + th > H ? H : ty + th;
        int64_t nt = 0, nl = 0;
        for (int v = v0; v < v1; v++)
            for (int u = u0; u < u1; u++) {
                const int p = v * W + u;
                if (r->range[p] < 0.0f) continue;
                nl += gt->cls[p] == LRV_GT_LETHAL;
                nt += gt->cls[p] == LRV_GT_TRAVERSABLE;
            }
        if (nt + nl == 0) continue;
        const int lethal = nl > nt;
        lb->cls = lethal ? LRV_CLASS_SUPER_OBSTACLE : LRV_CLASS_SUPER_GROUND;
        lb->p_uq1_15[lb->cls] = 32768;
        lb->g_uq1_15 = lethal ? 0 : 32768;
        lb->o_uq1_15 = lethal ? 32768 : 0;
        lb->f_uq1_15 = 0;
    }
    return 0;
}

/* Runs one frame-eye from r->left/right[eye]; 0, or -1 to stop the run. */
static int process(lrv_rp_run_t *r, int log, int eye, uint32_t frame, int64_t t_ns, const lrv_gt_frame_t *gt,
                   lrv_rp_frame_fn fn, void *ctx)
{
    sl_state_t *s = &r->sl[eye];
    sl_in_t in = { .stamp = { t_ns, frame, 0 }, .pose = r->pose, .width = W, .height = H,
                   .left_rgb = r->left[eye], .right_rgb = r->right[eye] };
    r->teach_gt = gt;
    r->range_ok = 0;
    if (r->cfg.teacher != LRV_RP_TEACHER_STEREO) {
        in.teacher = oracle_teacher;
        in.teacher_ctx = r;
        r->range_ok = gt && lrv_rp_gt_range(&s->cfg.sup.cam, gt, r->range) >= 0;
    }
    const uint64_t t0 = lrv_timing_now_ns();
    const lrv_status_t st = sl_step(s, &in, &r->out);
    const double ms = (double)(lrv_timing_now_ns() - t0) * 1e-6;
    lrv_rp_eval_t one;
    memset(&one, 0, sizeof one);
    int n_win = 0, live = 0;
    const pyr_window_t *win = NULL;
    if (st == LRV_OK) {
        if (r->n_times < LRV_RP_MAX_TIMES) r->times[r->n_times++] = ms;
        n_win = r->out.pyr_status == LRV_OK ? s->pyr_out.n_windows : 0;
        win = n_win > 0 ? s->pyr_out.win : NULL;
        if (!win || n_win != r->out.n_points) {
            win = NULL;
            n_win = 0;
        }
        for (int i = 0; i < n_win; i++) {
            if (r->out.pts[i].row != win[i].row || r->out.pts[i].col != win[i].col) {
                fprintf(stderr, "lrv-replay: internal: point %d is not window %d\n", i, i);
                return -1;
            }
            r->wcls[i] = r->out.pts[i].cls;
            /* the labels the loop learns from: off-image windows never give samples */
            r->wlab[i] = (win[i].flags & PYR_WIN_OFF_IMAGE) ? LRV_CLASS_NONE : r->out.pts[i].label;
        }
        for (int c = 0; c < LRV_CLASSES; c++) live += r->out.n_live[c];
    }
    lrv_rp_paint(win, r->wcls, n_win, W, H, r->cls_img);
    lrv_rp_paint_tiles(win, r->wlab, n_win, W, H, r->lab_img, r->dist);
    if (gt && lrv_rp_gt_range(&s->cfg.sup.cam, gt, r->range) < 0) {
        fprintf(stderr, "lrv-replay: %s %s frame %u: ground truth is %ux%u, not %dx%d; not evaluated\n",
                r->logs[log], k_eye_name[eye], frame, gt->width, gt->height, W, H);
        gt = NULL;
    }
    if (gt && st == LRV_OK) {
        lrv_rp_eval_frame(gt->cls, r->range, r->cls_img, r->lab_img, W * H, &one);
        lrv_rp_paint_owner(win, n_win, W, H, r->owner);
        lrv_rp_eval_floor(gt->cls, r->range, r->owner, n_win, W * H, r->floor_scratch, &one);
    }
    else if (gt) gt = NULL;   /* a failed frame is counted as failed, not evaluated */
    totals_add_frame(&r->total, &r->out, st, gt != NULL, &one);
    totals_add_frame(&r->per_log[log], &r->out, st, gt != NULL, &one);
    lrv_rp_frame_stat_t *f = series_entry(r, log, frame);
    if (f) {
        f->eyes++;
        if (st == LRV_OK) {
            f->eyes_supervised += r->out.supervised != 0;
            f->eyes_trained += r->out.trained != 0;
            f->live += live;
            if (r->out.conf_frame >= 0) {
                f->conf_sum += r->out.conf_uq0_16 / 65535.0;
                f->n_conf++;
            }
        }
        if (gt) {
            f->eyes_gt++;
            f->gt_px += one.gt_px;
            f->px += one.cls.px;
            f->wrong += one.cls.wrong;
            f->near_px += lrv_rp_pixels(&one.cls, 0, LRV_RP_NEAR_BANDS - 1);
            f->near_wrong += one.cls.band_wrong[0];
            f->lab_px += one.lab.px;
            f->lab_wrong += one.lab.wrong;
            f->onlab_px += one.cls_on_lab.px;
            f->onlab_wrong += one.cls_on_lab.wrong;
        }
    }
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-replay: %s %s frame %u: slow loop failed (%s); frame skipped\n", r->logs[log],
                k_eye_name[eye], frame, lrv_status_str(st));
        if (st == LRV_ERR_STATE || st == LRV_ERR_ARG) return -1;
    }
    if (fn) {
        const lrv_rp_frame_t fr = { log, eye, frame, st, ms, st == LRV_OK ? &r->out : NULL, n_win, win, live,
                                    r->left[eye], r->cls_img, r->lab_img, gt, &one };
        if (fn(ctx, &fr)) return -1;
    }
    return 0;
}

static void bad_record(lrv_rp_run_t *r, int log, const char *what)
{
    r->total.bad_records++;
    r->per_log[log].bad_records++;
    if (!r->cfg.quiet_records) fprintf(stderr, "lrv-replay: %s: skipped %s\n", r->logs[log], what);
}

typedef struct {
    int pending;
    uint32_t frame;
    int64_t t_ns;                        /* on the loop's clock */
    int done;
} eye_q_t;

/* A stereo record's time on the loop's clock (lrv_replay_run.h). */
static int64_t loop_time(lrv_rp_run_t *r, uint64_t rec_t_ns)
{
    if (!r->t_log_set) {
        const int64_t first = r->t_last_ns == INT64_MIN ? 0 : r->t_last_ns + LRV_RP_LOG_GAP_NS;
        r->t_offset_ns = first - (int64_t)rec_t_ns;
        r->t_log_set = 1;
    }
    const int64_t t = (int64_t)rec_t_ns + r->t_offset_ns;
    if (t > r->t_last_ns) r->t_last_ns = t;
    return t;
}

static void note_pose(lrv_rp_run_t *r, const lrv_log_record_t *rec)
{
    lrv_pose_t p;
    if (lrv_log_decode_pose(rec, &p) != LRV_OK) return;
    r->pose.t_ns = (int64_t)rec->t_ns + r->t_offset_ns;
    for (int k = 0; k < 3; k++) {
        r->pose.pos_m[k] = p.measured.pos[k];
        r->pose.att_rad[k] = (float)p.measured.att[k];
    }
    r->pose.valid = 1;
}

lrv_status_t lrv_rp_run_log(lrv_rp_run_t *r, const char *path, lrv_rp_frame_fn fn, void *ctx)
{
    if (!r || !path) return LRV_ERR_ARG;
    r->err[0] = 0;
    if (r->n_logs >= LRV_RP_MAX_LOGS) {
        snprintf(r->err, sizeof r->err, "more than %d logs", LRV_RP_MAX_LOGS);
        return LRV_ERR_RANGE;
    }
    lrv_log_reader_t *rd = &r->reader;
    const lrv_log_reader_cfg_t rcfg = LRV_LOG_READER_CFG_DEFAULT;
    lrv_status_t st = lrv_log_reader_open(rd, path, &rcfg);
    if (st != LRV_OK) {
        snprintf(r->err, sizeof r->err, "%s", rd->err.reason);
        return st;
    }
    /* calibration: the first log's initialises the loops, later ones must match */
    for (int eye = 0; eye < 2; eye++) {
        if (!(r->cfg.eye_mask & (1 << eye))) continue;
        const lrv_cam_calib_t *cc = &rd->header.cam[eye][LRV_RES_HIGH];
        if (cc->width != W || cc->height != H) {
            snprintf(r->err, sizeof r->err, "the %s eye's long-range calibration is %ux%u, not %dx%d",
                     k_eye_name[eye], cc->width, cc->height, W, H);
            lrv_log_reader_close(rd);
            return LRV_ERR_SIZE;
        }
        sup_cam_t cam;
        lrv_rig_cam(cc, &cam);
        if (r->eye_ready[eye] && !cam_equal(&cam, &r->cam[eye])) {
            snprintf(r->err, sizeof r->err,
                     "the %s eye's calibration differs from the first log's: the slow loop's state cannot carry "
                     "over to another rig", k_eye_name[eye]);
            lrv_log_reader_close(rd);
            return LRV_ERR_ARG;
        }
    }
    for (int eye = 0; eye < 2; eye++) {
        if (!(r->cfg.eye_mask & (1 << eye)) || r->eye_ready[eye]) continue;
        sup_cam_t cam;
        lrv_rig_cam(&rd->header.cam[eye][LRV_RES_HIGH], &cam);
        st = init_eye(r, eye, &cam);
        if (st != LRV_OK) {
            lrv_log_reader_close(rd);
            return st;
        }
    }
    const int log = r->n_logs++;
    r->logs[log] = path;
    r->t_log_set = 0;
    memset(&r->pose, 0, sizeof r->pose);
    memset(&r->per_log[log], 0, sizeof r->per_log[log]);
    eye_q_t q[2];
    memset(q, 0, sizeof q);
    const int mask = r->cfg.eye_mask, maxf = r->cfg.max_frames;
    int stop = 0;
    lrv_log_record_t rec;
    char what[320];
    while (!stop) {
        st = lrv_log_next(rd, &rec);
        if (st == LRV_END) break;
        if (st != LRV_OK) {
            snprintf(what, sizeof what, "a bad record at byte %llu: %s", (unsigned long long)rd->err.offset,
                     rd->err.reason);
            bad_record(r, log, what);
            continue;
        }
        if (rec.type == LRV_REC_STEREO) {
            lrv_stereo_frame_t sf;
            if (lrv_log_decode_stereo(&rec, &sf) != LRV_OK) {
                snprintf(what, sizeof what, "a stereo record at byte %llu that does not decode",
                         (unsigned long long)rec.offset);
                bad_record(r, log, what);
                continue;
            }
            if (sf.res != LRV_RES_HIGH || sf.eye > 1 || !(mask & (1 << sf.eye))) continue;
            if (sf.width != W || sf.height != H) {
                snprintf(what, sizeof what, "a %ux%u long-range stereo record at byte %llu (not %dx%d)", sf.width,
                         sf.height, (unsigned long long)rec.offset, W, H);
                bad_record(r, log, what);
                continue;
            }
            eye_q_t *e = &q[sf.eye];
            if (e->pending) {   /* the previous frame had no ground truth */
                e->pending = 0;
                e->done++;
                if (process(r, log, sf.eye, e->frame, e->t_ns, NULL, fn, ctx)) { stop = 1; break; }
            }
            if (maxf > 0 && e->done >= maxf) continue;
            memcpy(r->left[sf.eye], sf.left, sizeof r->left[0]);
            memcpy(r->right[sf.eye], sf.right, sizeof r->right[0]);
            e->pending = 1;
            e->frame = sf.frame;
            e->t_ns = loop_time(r, rec.t_ns);
        } else if (rec.type == LRV_REC_GT) {
            lrv_gt_frame_t gt;
            if (lrv_log_decode_gt(&rec, &gt) != LRV_OK) {
                snprintf(what, sizeof what, "a ground-truth record at byte %llu that does not decode",
                         (unsigned long long)rec.offset);
                bad_record(r, log, what);
                continue;
            }
            if (gt.res != LRV_RES_HIGH || gt.eye > 1) continue;
            eye_q_t *e = &q[gt.eye];
            if (!e->pending || gt.frame != e->frame) continue;
            e->pending = 0;
            e->done++;
            if (process(r, log, gt.eye, e->frame, e->t_ns, &gt, fn, ctx)) { stop = 1; break; }
        } else if (rec.type == LRV_REC_POSE && r->t_log_set) {
            note_pose(r, &rec);
        }
        if (maxf > 0 && (!(mask & 1) || q[0].done >= maxf) && (!(mask & 2) || q[1].done >= maxf)) break;
    }
    for (int eye = 0; eye < 2 && !stop; eye++)
        if (q[eye].pending) {
            q[eye].pending = 0;
            if (process(r, log, eye, q[eye].frame, q[eye].t_ns, NULL, fn, ctx)) stop = 1;
        }
    lrv_log_reader_close(rd);
    if (stop) {
        snprintf(r->err, sizeof r->err, "stopped");
        return LRV_ERR_STATE;
    }
    return LRV_OK;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double lrv_rp_run_ms_median(const lrv_rp_run_t *r)
{
    if (!r || r->n_times <= 0) return 0.0;
    static double tmp[LRV_RP_MAX_TIMES];
    memcpy(tmp, r->times, (size_t)r->n_times * sizeof tmp[0]);
    qsort(tmp, (size_t)r->n_times, sizeof tmp[0], cmp_double);
    return tmp[r->n_times / 2];
}

double lrv_rp_frame_error(const lrv_rp_frame_stat_t *f)
{
    return f && f->px > 0 ? (double)f->wrong / (double)f->px : -1.0;
}

double lrv_rp_frame_label_error(const lrv_rp_frame_stat_t *f)
{
    return f && f->lab_px > 0 ? (double)f->lab_wrong / (double)f->lab_px : -1.0;
}

/* Errors of log `log`'s evaluated frames into x (at most cap); their count. */
static int log_errors(const lrv_rp_run_t *r, int log, double *x, int cap)
{
    int n = 0;
    for (int k = 0; k < r->n_series && n < cap; k++) {
        if (r->series[k].log != log) continue;
        const double e = lrv_rp_frame_error(&r->series[k]);
        if (e >= 0.0) x[n++] = e;
    }
    return n;
}

int lrv_rp_run_adapt(const lrv_rp_run_t *r, int change, lrv_rp_adapt_t *out)
{
    static double before[LRV_RP_MAX_SERIES], after[LRV_RP_MAX_SERIES];
    if (!r || change < 1 || change >= r->n_logs) return lrv_rp_adapt(NULL, 0, NULL, 0, 0.0, 0, 0, out);
    const int nb = log_errors(r, change - 1, before, LRV_RP_MAX_SERIES);
    const int na = log_errors(r, change, after, LRV_RP_MAX_SERIES);
    return lrv_rp_adapt(before, nb, after, na, LRV_RP_ADAPT_FACTOR, LRV_RP_ADAPT_LEVEL, LRV_RP_ADAPT_SUSTAIN, out);
}
