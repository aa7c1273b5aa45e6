/* lrv_replay_main.c - lrv-replay: the long-range slow loop over one or more
 * logs.
 *
 * Runs sl_step (src/slowloop.h: supervisor, pyramid, features, online
 * training, classification) on every 512x384 stereo pair of each log, one
 * loop per eye, the loops' state carried from one log into the next
 * (platform/eval/lrv_replay_run.h), prints per frame the supervision, live
 * samples, learning confidence and (with ground truth) the binarised error,
 * writes per-frame triptychs (input | stereo labels | classifier output: the
 * seed's figure 6.4) and the evaluation of platform/eval/lrv_replay_eval.h
 * (the seed's figure 6.3): the classifier's error over every ground-truth
 * pixel the pyramid reaches, overall and by distance band, beside the error
 * of the stereo labels on the pixels their windows' central tiles cover and
 * the classifier's on those same pixels.  With several logs: the per-frame
 * series and, at every change of log, the frames until the error is back
 * within 1.2x of its level before the change and of the new world's own. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cv/lrv_cv_ref.h"
#include "cv/lrv_image_io.h"
#include "eval/lrv_extractors.h"
#include "eval/lrv_replay_eval.h"
#include "eval/lrv_replay_run.h"
#include "eval/lrv_sup_eval.h"
#include "eval/lrv_sup_set.h"
#include "slowloop.h"

#define PROG "lrv-replay"
#define W LRV_RP_W
#define H LRV_RP_H
#define CAP_H 22   /* caption line under the triptych */

static const char *k_def_error =
    "binarised (footline, obstacle, super-obstacle = lethal; ground, super-ground = traversable) against the "
    "ground-truth class, over the ground-truth pixels (traversable or lethal, with a depth) that the classifier "
    "image covers; the classifier image paints every pixel some pyramid window reaches with the class of its "
    "owning window (the reaching row whose anchor line - its depth line, for the farthest row its 112 m bottom "
    "edge - is nearest in units of the row's extent on that side, in it the window whose centre column is nearest); bands by the ground-truth point's horizontal range from the body origin";
static const char *k_def_coverage = "covered ground-truth pixels / all counted ground-truth pixels of the evaluated "
                                    "frames (pixels below the pyramid's nearest row, closer than about 4 m, are "
                                    "reached by no window)";
static const char *k_def_label =
    "each labelled window's stereo label (windows flagged off-image excluded: they never train) binarised as "
    "above, over the ground-truth pixels of the central tile (w/2 x h/2, lrv-supervise's tile) of the rectangle "
    "the supervisor labelled (the window's rect capped at 255 px); overlapping tiles give a pixel to the tile "
    "whose centre is nearest in half-sizes, so every pixel counts once; coverage = those pixels / all counted "
    "ground-truth pixels; frames not supervised cover nothing";

static void usage(FILE *f)
{
    fprintf(f,
            "usage: " PROG " LOG [LOG...] [options]\n"
            "\n"
            "Runs the long-range slow loop (stereo supervisor, pyramid, features, five online\n"
            "logistic regressions, every window classified) on every 512x384 stereo pair of each\n"
            "LOG in order, one loop per eye; with several logs the loops' state (weights, sample\n"
            "buffers, frame count, held plane) carries over from one log into the next, as if the\n"
            "robot drove from one world into the other (the logs must share a calibration).\n"
            "Prints per frame whether it was supervised, the live training samples, the learning\n"
            "confidence and, with ground truth in the log, the binarised error; at the end the\n"
            "error by distance band (0-12, 12-30, 30-60, 60-100, 100+ m) beside the error of the\n"
            "stereo labels, and with several logs the adaptation at each change of log.\n"
            "\n"
            "  --features F   the feature extractor, each with its own W0 (default %s):\n",
            lrv_extractor_at(LRV_EXTRACTOR_DEFAULT)->name);
    lrv_extractors_help(f, "                   ");
    fprintf(f,
            "                 (conv is accepted for cnn)\n"
            "  --fixed-w0     keep the default weights W0: no online learning\n"
            "  --lr K         SGD learning rate 2^-K per sample (K 1..30; default the slow loop's)\n"
            "  --decay K      weight decay toward W0 2^-K per trained sample (K 1..30; default the\n"
            "                 slow loop's)\n"
            "  --label-max M  only windows whose centre ground point is within M metres train\n"
            "                 (default the slow loop's)\n"
            "  --teacher T    whose labels the loop learns from (diagnosis; default stereo):\n"
            "                 stereo (the supervisor), oracle (the ground-truth majority of each\n"
            "                 label tile, on the windows the supervisor labelled), oracle-all (on\n"
            "                 every window of a supervised frame; with --label-max 1000 out to the\n"
            "                 horizon).  With an oracle the 'stereo labels' figures are the\n"
            "                 oracle's (their error: the tiles' own floor)\n"
            "  --set K=V      override a supervisor parameter (sup.h sup_cfg_t; repeatable): %s\n"
            "  --eye E        left, right or both (default both)\n"
            "  --frames N     at most N frames per eye of each log (default: all)\n"
            "  --png DIR      per frame DIR/<eye>-<frame>.png (several logs: DIR/<log#>-<eye>-<frame>.png):\n"
            "                 input | stereo labels | classifier\n"
            "                 (green traversable, pink footline, red obstacle; darker: super-)\n"
            "  --png-every N  only frames whose number is a multiple of N (default 1)\n"
            "  --json FILE    write the summary, the per-frame series and the adaptation as one JSON\n"
            "                 object (errors as fractions)\n"
            "  --quiet        no per-frame lines (progress still on stderr)\n"
            "  -h, --help     this text\n"
            "\n"
            "Definitions (platform/eval/lrv_replay_eval.h):\n"
            "  error: binarised, footline, obstacle, super-obstacle = lethal, against the ground-truth\n"
            "    class of every ground-truth pixel (traversable or lethal, with a depth) that some\n"
            "    pyramid window reaches; each such pixel takes the class of its owning window (the\n"
            "    row whose anchor line is nearest, in it the window whose centre column is nearest).\n"
            "    Pixels below the pyramid's nearest row (closer than about 4 m) are reached by no\n"
            "    window; coverage says how many pixels were scored.\n"
            "  stereo labels: each labelled window's label over the central w/2 x h/2 tile of the\n"
            "    rectangle the supervisor labelled (its Gaussian's +-1 sigma core, the tile\n"
            "    lrv-supervise scores), each pixel once (nearest tile centre); coverage = those\n"
            "    pixels / all ground-truth pixels.  The classifier on the same pixels is shown beside.\n"
            "  adaptation: pre-change level = median error of the last 5 evaluated frames before the\n"
            "    change, own level = median of the new log's last 5; frames until back = frames after\n"
            "    the change before the first one within 1.2x of the level (0: at once), 'never' when\n"
            "    none is; 'sustained' = the first of 3 consecutive frames within.\n"
            "  references: the painting's floor (each window its pixels' ground-truth majority) and\n"
            "    the error of calling every covered pixel traversable, on the classifier's pixels.\n",
            lrv_sup_cfg_set_names());
}

typedef struct {
    const char *logs[LRV_RP_MAX_LOGS];
    int n_logs;
    const char *png, *json;
    int extractor, fixed_w0, eye_mask, max_frames, quiet, png_every;   /* extractor: lrv_extractor_at() */
    int lr_log2, decay_log2;          /* 0: default */
    int label_max_m;                  /* 0: default */
    int teacher;                      /* lrv_rp_teacher_t */
    int n_set;
    const char *set_key[LRV_RP_MAX_SUP_SET];
    long set_val[LRV_RP_MAX_SUP_SET];
} opts_t;

static int parse_args(int argc, char **argv, opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->extractor = LRV_EXTRACTOR_DEFAULT;
    o->eye_mask = 3;
    o->max_frames = -1;
    o->png_every = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); exit(0); }
        else if (!strcmp(a, "--fixed-w0")) o->fixed_w0 = 1;
        else if (!strcmp(a, "--quiet")) o->quiet = 1;
        else if (!strcmp(a, "--set")) {
            long n;
            if (o->n_set >= LRV_RP_MAX_SUP_SET) {
                fprintf(stderr, PROG ": --set: at most %d\n", LRV_RP_MAX_SUP_SET);
                return -1;
            }
            if (lrv_sup_cfg_set_parse(v, &n, stderr, PROG)) return -1;
            o->set_key[o->n_set] = v;
            o->set_val[o->n_set++] = n;
            i++;
        }
        else if (!strcmp(a, "--png") || !strcmp(a, "--json") || !strcmp(a, "--eye") || !strcmp(a, "--frames") ||
                 !strcmp(a, "--features") || !strcmp(a, "--png-every") || !strcmp(a, "--lr") ||
                 !strcmp(a, "--decay") || !strcmp(a, "--label-max") || !strcmp(a, "--teacher")) {
            if (!v) { fprintf(stderr, PROG ": %s needs a value\n", a); return -1; }
            i++;
            if (!strcmp(a, "--png")) o->png = v;
            else if (!strcmp(a, "--json")) o->json = v;
            else if (!strcmp(a, "--teacher")) {
                if (!strcmp(v, "stereo")) o->teacher = LRV_RP_TEACHER_STEREO;
                else if (!strcmp(v, "oracle")) o->teacher = LRV_RP_TEACHER_ORACLE;
                else if (!strcmp(v, "oracle-all")) o->teacher = LRV_RP_TEACHER_ORACLE_ALL;
                else { fprintf(stderr, PROG ": --teacher must be stereo, oracle or oracle-all, not '%s'\n", v); return -1; }
            } else if (!strcmp(a, "--eye")) {
                if (!strcmp(v, "left")) o->eye_mask = 1;
                else if (!strcmp(v, "right")) o->eye_mask = 2;
                else if (!strcmp(v, "both")) o->eye_mask = 3;
                else { fprintf(stderr, PROG ": --eye must be left, right or both, not '%s'\n", v); return -1; }
            } else if (!strcmp(a, "--features")) {
                o->extractor = lrv_extractor_find(v);
                if (o->extractor < 0) {
                    fprintf(stderr, PROG ": --features must be one of ");
                    lrv_extractors_names(stderr);
                    fprintf(stderr, ", not '%s'\n", v);
                    return -1;
                }
            } else {
                char *end;
                errno = 0;
                const long n = strtol(v, &end, 10);
                if (errno || *end || end == v || n < 1 || n > 10000000) {
                    fprintf(stderr, PROG ": %s needs a positive integer, not '%s'\n", a, v);
                    return -1;
                }
                if ((!strcmp(a, "--lr") || !strcmp(a, "--decay")) && n > 30) {
                    fprintf(stderr, PROG ": %s takes K of 2^-K, 1..30, not '%s'\n", a, v);
                    return -1;
                }
                if (!strcmp(a, "--frames")) o->max_frames = (int)n;
                else if (!strcmp(a, "--lr")) o->lr_log2 = (int)n;
                else if (!strcmp(a, "--decay")) o->decay_log2 = (int)n;
                else if (!strcmp(a, "--label-max")) {
                    if (n > 1000) { fprintf(stderr, PROG ": --label-max takes metres, 1..1000, not '%s'\n", v); return -1; }
                    o->label_max_m = (int)n;
                }
                else o->png_every = (int)n;
            }
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, PROG ": unknown option '%s' (see --help)\n", a);
            return -1;
        } else if (o->n_logs >= LRV_RP_MAX_LOGS) {
            fprintf(stderr, PROG ": at most %d logs\n", LRV_RP_MAX_LOGS);
            return -1;
        } else {
            o->logs[o->n_logs++] = a;
        }
    }
    if (!o->n_logs) { fprintf(stderr, PROG ": no LOG given (see --help)\n"); return -1; }
    return 0;
}

static lrv_rp_run_t g_run;
static k_rbf_model_t g_rbf;
static uint8_t g_canvas[3 * W * (H + CAP_H) * 3], g_tile[W * H * 3];

typedef struct {
    const opts_t *o;
    int64_t shown;
} ctx_t;

static const char *eye_name(int eye) { return eye ? "right" : "left"; }

static void put_tile(const uint8_t *rgb, int tx, const char *caption)
{
    for (int y = 0; y < H; y++)
        memcpy(&g_canvas[((size_t)y * 3 * W + (size_t)tx * W) * 3], &rgb[(size_t)y * W * 3], (size_t)W * 3);
    lrv_cv_put_text(g_canvas, 3 * W, H + CAP_H, tx * W + 6, 18, 0.5, caption);
}

static void pct(char *buf, size_t n, const lrv_rp_err_t *e, int lo, int hi)
{
    if (lrv_rp_pixels(e, lo, hi) > 0) snprintf(buf, n, "%.2f%%", 100.0 * lrv_rp_error(e, lo, hi));
    else snprintf(buf, n, "-");
}

static int on_frame(void *vctx, const lrv_rp_frame_t *f)
{
    ctx_t *c = vctx;
    const opts_t *o = c->o;
    c->shown++;
    if (f->status != LRV_OK) return 0;   /* reported by the driver */
    const sl_out_t *out = f->out;
    char e_all[16] = "-", e_near[16] = "-", e_far[16] = "-", e_lab[16] = "-", e_cl[16] = "-";
    if (f->gt) {
        pct(e_all, sizeof e_all, &f->eval->cls, 0, LRV_RP_BANDS - 1);
        pct(e_near, sizeof e_near, &f->eval->cls, 0, LRV_RP_NEAR_BANDS - 1);
        pct(e_far, sizeof e_far, &f->eval->cls, LRV_RP_NEAR_BANDS, LRV_RP_BANDS - 1);
        pct(e_lab, sizeof e_lab, &f->eval->lab, 0, LRV_RP_BANDS - 1);
        pct(e_cl, sizeof e_cl, &f->eval->cls_on_lab, 0, LRV_RP_BANDS - 1);
    }
    const double conf = out->conf_frame >= 0 ? 100.0 * out->conf_uq0_16 / 65535.0 : 0.0;
    char logtag[32] = "";
    if (o->n_logs > 1) snprintf(logtag, sizeof logtag, "log %d ", f->log + 1);
    if (!o->quiet) {
        printf("%s%-5s frame %5u  %-14s  samples %4d  conf %5.1f%%  error %7s  near %7s  far %7s  "
               "(stereo labels %7s, classifier there %7s)  %.1f ms\n",
               logtag, eye_name(f->eye), f->frame, out->supervised ? "supervised" : "not supervised", f->live, conf,
               e_all, e_near, e_far, e_lab, e_cl, f->ms);
        if (!out->supervised && out->sup_reason != SUP_REASON_OK) printf("  (%s)\n", sup_reason_name(out->sup_reason));
        fflush(stdout);
    }
    if (o->png && f->frame % (uint32_t)o->png_every == 0) {
        char cap[320], path[4096];
        memset(g_canvas, 0, sizeof g_canvas);
        put_tile(f->left_rgb, 0, "input");
        lrv_sup_vis_classes(f->lab_img, f->left_rgb, W * H, g_tile);
        put_tile(g_tile, 1, out->supervised ? "stereo labels (window tiles)" : "stereo labels (not supervised)");
        lrv_sup_vis_classes(f->cls_img, f->left_rgb, W * H, g_tile);
        put_tile(g_tile, 2, o->fixed_w0 ? "classifier (fixed W0)" : "classifier (online)");
        snprintf(cap, sizeof cap,
                 "%s%s frame %u  %s  samples %d  conf %.1f%%  error %s (near %s, far %s)  stereo labels %s  "
                 "[super-ground, ground: greens; footline: pink; obstacle, super-obstacle: reds]",
                 logtag, eye_name(f->eye), f->frame, out->supervised ? "supervised" : "not supervised", f->live, conf,
                 e_all, e_near, e_far, e_lab);
        lrv_cv_put_text(g_canvas, 3 * W, H + CAP_H, 6, H + 16, 0.45, cap);
        if (o->n_logs > 1) snprintf(path, sizeof path, "%s/%d-%s-%05u.png", o->png, f->log + 1, eye_name(f->eye), f->frame);
        else snprintf(path, sizeof path, "%s/%s-%05u.png", o->png, eye_name(f->eye), f->frame);
        if (lrv_png_write_rgb8(path, 3 * W, H + CAP_H, g_canvas) != LRV_OK) {
            fprintf(stderr, PROG ": cannot write %s\n", path);
            return -1;
        }
    }
    if (c->shown % 50 == 0)
        fprintf(stderr, PROG ": %lld frame-eyes done (%s frame %u), error so far %.2f%%\n", (long long)c->shown,
                eye_name(f->eye), f->frame, 100.0 * lrv_rp_error(&g_run.total.ev.cls, 0, LRV_RP_BANDS - 1));
    return 0;
}

/* ---- text summary ------------------------------------------------------- */

static void print_eval(const char *title, const lrv_rp_totals_t *t)
{
    const lrv_rp_eval_t *e = &t->ev;
    printf("%s: %lld frame-eyes, %lld supervised, %lld trained, %lld with ground truth, %lld failed, "
           "%lld without a pyramid; %lld bad records skipped\n",
           title, (long long)t->frames, (long long)t->frames_supervised, (long long)t->frames_trained,
           (long long)t->frames_gt, (long long)t->frames_failed, (long long)t->frames_no_pyramid,
           (long long)t->bad_records);
    if (e->gt_px <= 0) {
        printf("  no ground truth: nothing evaluated\n");
        return;
    }
    printf("  classifier: error %.2f%% of %lld covered ground-truth pixels (coverage %.1f%% of %lld)\n",
           100.0 * lrv_rp_error(&e->cls, 0, LRV_RP_BANDS - 1), (long long)e->cls.px,
           100.0 * lrv_sup_eval_ratio(e->cls.px, e->gt_px), (long long)e->gt_px);
    printf("  stereo labels: error %.2f%% of %lld covered pixels (coverage %.1f%%); the classifier on those "
           "pixels %.2f%%\n",
           100.0 * lrv_rp_error(&e->lab, 0, LRV_RP_BANDS - 1), (long long)e->lab.px,
           100.0 * lrv_sup_eval_ratio(e->lab.px, e->gt_px), 100.0 * lrv_rp_error(&e->cls_on_lab, 0, LRV_RP_BANDS - 1));
    {
        const lrv_rp_confusion_t cc = lrv_rp_confusion(&e->cls, 0, LRV_RP_BANDS - 1);
        const lrv_rp_confusion_t cl = lrv_rp_confusion(&e->lab, 0, LRV_RP_BANDS - 1);
        printf("  balanced error (mean of the lethal and traversable error rates): classifier %.2f%% (lethal recall "
               "%.2f%%, precision %.2f%%), stereo labels %.2f%% (recall %.2f%%, precision %.2f%%)\n",
               100.0 * lrv_rp_balanced_error(&cc), 100.0 * lrv_rp_lethal_recall(&cc),
               100.0 * lrv_rp_lethal_precision(&cc), 100.0 * lrv_rp_balanced_error(&cl),
               100.0 * lrv_rp_lethal_recall(&cl), 100.0 * lrv_rp_lethal_precision(&cl));
    }
    printf("  references on the classifier's pixels: one GT-majority class per window (the painting's floor) "
           "%.2f%%, everything traversable %.2f%%\n",
           100.0 * lrv_rp_error(&e->floor, 0, LRV_RP_BANDS - 1), 100.0 * lrv_rp_error(&e->trav, 0, LRV_RP_BANDS - 1));
    printf("  %-8s %11s %9s %11s %9s %9s %11s %9s %10s\n", "band m", "GT pixels", "error", "covered", "coverage",
           "labels", "lab pixels", "lab cov", "cls there");
    for (int b = 0; b < LRV_RP_BANDS; b++) {
        char ec[16], el[16], eq[16];
        pct(ec, sizeof ec, &e->cls, b, b);
        pct(el, sizeof el, &e->lab, b, b);
        pct(eq, sizeof eq, &e->cls_on_lab, b, b);
        printf("  %-8s %11lld %9s %11lld %8.1f%% %9s %11lld %8.1f%% %10s\n", lrv_rp_band_name(b),
               (long long)e->gt_band_px[b], ec, (long long)e->cls.band_px[b],
               100.0 * lrv_sup_eval_ratio(e->cls.band_px[b], e->gt_band_px[b]), el, (long long)e->lab.band_px[b],
               100.0 * lrv_sup_eval_ratio(e->lab.band_px[b], e->gt_band_px[b]), eq);
    }
    printf("  by painted class (super-ground, ground, footline, obstacle, super-obstacle):\n    classifier   ");
    for (int c = 0; c < LRV_CLASSES; c++)
        printf(" %6.2f%% of %-9lld", 100.0 * lrv_rp_class_error(&e->cls, c), (long long)e->cls.class_px[c]);
    printf("\n    stereo labels");
    for (int c = 0; c < LRV_CLASSES; c++)
        printf(" %6.2f%% of %-9lld", 100.0 * lrv_rp_class_error(&e->lab, c), (long long)e->lab.class_px[c]);
    printf("\n");
}

static void never_or(char *buf, size_t n, int k)
{
    if (k < 0) snprintf(buf, n, "never");
    else snprintf(buf, n, "%d", k);
}

/* ---- module telemetry ----------------------------------------------------- */

static const char *const k_tel_name[4] = { "sl", "sup", "gp", "pyr" };

/* Eye e's four telemetry records (slow loop, supervisor, plane fit,
 * pyramid); 0, or -1 when the eye did not run. */
static int eye_telemetry(int e, lrv_telemetry_t t[4])
{
    sl_telemetry_t st;
    if (!g_run.eye_ready[e] || sl_telemetry(&g_run.sl[e], &st) != LRV_OK) return -1;
    t[0] = st.sl;
    t[1] = st.sup;
    t[2] = st.gp;
    t[3] = st.pyr;
    return 0;
}

static void print_telemetry(void)
{
    for (int e = 0; e < 2; e++) {
        lrv_telemetry_t t[4];
        if (eye_telemetry(e, t)) continue;
        printf("telemetry, %s eye (steps, worst ms, overruns of the period, failed assertions):", eye_name(e));
        for (int k = 0; k < 4; k++)
            printf("%s %s %u, %.1f ms, %u over %.0f ms, %u", k ? ";" : "", k_tel_name[k], t[k].steps,
                   (double)t[k].worst_ns * 1e-6, t[k].overruns, (double)t[k].period_ns * 1e-6, t[k].assert_failures);
        printf("\n");
        for (int k = 0; k < 4; k++)
            if (t[k].assert_failures)
                printf("  %s: last failed assertion at %s:%u\n", k_tel_name[k], t[k].last_assert_file,
                       t[k].last_assert_line);
    }
}

static void json_telemetry(FILE *f)
{
    fprintf(f, "  \"telemetry\": {");
    int first = 1;
    for (int e = 0; e < 2; e++) {
        lrv_telemetry_t t[4];
        if (eye_telemetry(e, t)) continue;
        fprintf(f, "%s\"%s\": {", first ? "" : ", ", eye_name(e));
        first = 0;
        for (int k = 0; k < 4; k++)
            fprintf(f, "%s\"%s\": {\"steps\": %u, \"worst_ms\": %.3f, \"last_ms\": %.3f, \"period_ms\": %.1f, "
                       "\"overruns\": %u, \"assert_failures\": %u}",
                    k ? ", " : "", k_tel_name[k], t[k].steps, (double)t[k].worst_ns * 1e-6, (double)t[k].last_ns * 1e-6,
                    (double)t[k].period_ns * 1e-6, t[k].overruns, t[k].assert_failures);
        fprintf(f, "}");
    }
    fprintf(f, "},\n");
}

static void print_summary(const opts_t *o, double median)
{
    char title[4200];
    printf("\n");
    if (o->n_logs > 1) {
        for (int l = 0; l < g_run.n_logs; l++) {
            snprintf(title, sizeof title, "log %d %s", l + 1, g_run.logs[l]);
            print_eval(title, &g_run.per_log[l]);
        }
    }
    snprintf(title, sizeof title, "%s%s: features %s, %s", o->n_logs > 1 ? "all logs, " : "",
             o->n_logs > 1 ? "state carried over" : o->logs[0], lrv_extractor_at(o->extractor)->name,
             o->fixed_w0 ? "fixed W0" : "online learning");
    print_eval(title, &g_run.total);
    for (int c = 1; c < g_run.n_logs; c++) {
        lrv_rp_adapt_t a;
        if (lrv_rp_run_adapt(&g_run, c, &a)) {
            printf("adaptation, log %d -> log %d: not enough evaluated frames\n", c, c + 1);
            continue;
        }
        char tp[16], tps[16], to[16], tos[16];
        never_or(tp, sizeof tp, a.to_pre);
        never_or(tps, sizeof tps, a.to_pre_sustained);
        never_or(to, sizeof to, a.to_own);
        never_or(tos, sizeof tos, a.to_own_sustained);
        printf("adaptation, log %d -> log %d: level before %.2f%% (median of last %d of %d frames), first frame "
               "after %.2f%%, peak %.2f%%, new world's own level %.2f%%; frames until within %.1fx of the level "
               "before: %s (sustained %d: %s), of its own level: %s (sustained: %s) of %d frames\n",
               c, c + 1, 100.0 * a.pre_level, a.n_before < LRV_RP_ADAPT_LEVEL ? a.n_before : LRV_RP_ADAPT_LEVEL,
               a.n_before, 100.0 * a.first_error, 100.0 * a.peak_error, 100.0 * a.own_level, LRV_RP_ADAPT_FACTOR, tp,
               LRV_RP_ADAPT_SUSTAIN, tps, to, tos, a.n_after);
    }
    printf("slow loop: median %.1f ms per frame over %d frame-eyes (one thread, stereo included)\n", median,
           g_run.n_times);
    print_telemetry();
    if (g_run.series_dropped) printf("(per-frame series full: %d frames left out of it)\n", g_run.series_dropped);
    if (o->png) printf("pictures: %s/\n", o->png);
}

/* ---- JSON ----------------------------------------------------------------- */

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (const char *p = s; *p; p++) {
        if (*p == '"' || *p == '\\') fputc('\\', f);
        if ((unsigned char)*p >= 0x20) fputc(*p, f);
    }
    fputc('"', f);
}

/* kind 0 error, 1 pixels, 2 coverage (against gt_band) */
static void band_obj(FILE *f, const char *ind, const char *key, const lrv_rp_err_t *e, const int64_t *gt_band, int kind)
{
    fprintf(f, "%s\"%s\": {", ind, key);
    for (int b = 0; b < LRV_RP_BANDS; b++) {
        fprintf(f, "\"%s\": ", lrv_rp_band_name(b));
        if (kind == 0) fprintf(f, "%.6f", lrv_rp_error(e, b, b));
        else if (kind == 1) fprintf(f, "%lld", (long long)(e ? e->band_px[b] : gt_band[b]));
        else fprintf(f, "%.6f", lrv_sup_eval_ratio(e->band_px[b], gt_band[b]));
        fprintf(f, "%s", b + 1 < LRV_RP_BANDS ? ", " : "");
    }
    fprintf(f, "},\n");
}

static void class_obj(FILE *f, const char *ind, const char *key, const lrv_rp_err_t *e, int pixels)
{
    fprintf(f, "%s\"%s\": {", ind, key);
    for (int c = 0; c < LRV_CLASSES; c++) {
        fprintf(f, "\"%s\": ", lrv_class_name(c));
        if (pixels) fprintf(f, "%lld", (long long)e->class_px[c]);
        else fprintf(f, "%.6f", lrv_rp_class_error(e, c));
        fprintf(f, "%s", c + 1 < LRV_CLASSES ? ", " : "");
    }
    fprintf(f, "},\n");
}

/* prefix + balanced_error, lethal_recall, lethal_precision (fractions) overall
 * and _by_band, and the confusion counts behind them (tp, fn, fp, tn; GT
 * lethal = positive) overall and by band, so that runs pool exactly. */
static void json_metrics(FILE *f, const char *ind, const char *prefix, const lrv_rp_err_t *e)
{
    static const char *const names[3] = { "balanced_error", "lethal_recall", "lethal_precision" };
    for (int m = 0; m < 3; m++) {
        lrv_rp_confusion_t c = lrv_rp_confusion(e, 0, LRV_RP_BANDS - 1);
        const double v = m == 0 ? lrv_rp_balanced_error(&c) : m == 1 ? lrv_rp_lethal_recall(&c) : lrv_rp_lethal_precision(&c);
        fprintf(f, "%s\"%s%s\": %.6f,\n%s\"%s%s_by_band\": {", ind, prefix, names[m], v, ind, prefix, names[m]);
        for (int b = 0; b < LRV_RP_BANDS; b++) {
            c = lrv_rp_confusion(e, b, b);
            const double vb =
                m == 0 ? lrv_rp_balanced_error(&c) : m == 1 ? lrv_rp_lethal_recall(&c) : lrv_rp_lethal_precision(&c);
            fprintf(f, "\"%s\": %.6f%s", lrv_rp_band_name(b), vb, b + 1 < LRV_RP_BANDS ? ", " : "");
        }
        fprintf(f, "},\n");
    }
    lrv_rp_confusion_t c = lrv_rp_confusion(e, 0, LRV_RP_BANDS - 1);
    fprintf(f, "%s\"%sconfusion\": {\"tp\": %lld, \"fn\": %lld, \"fp\": %lld, \"tn\": %lld},\n%s\"%sconfusion_by_band\": {",
            ind, prefix, (long long)c.tp, (long long)c.fn, (long long)c.fp, (long long)c.tn, ind, prefix);
    for (int b = 0; b < LRV_RP_BANDS; b++) {
        c = lrv_rp_confusion(e, b, b);
        fprintf(f, "\"%s\": {\"tp\": %lld, \"fn\": %lld, \"fp\": %lld, \"tn\": %lld}%s", lrv_rp_band_name(b),
                (long long)c.tp, (long long)c.fn, (long long)c.fp, (long long)c.tn, b + 1 < LRV_RP_BANDS ? ", " : "");
    }
    fprintf(f, "},\n");
}

/* The evaluation keys of a totals object (no braces; ends with a comma line). */
static void json_eval(FILE *f, const char *ind, const lrv_rp_totals_t *t)
{
    const lrv_rp_eval_t *e = &t->ev;
    fprintf(f, "%s\"frames\": %lld,\n%s\"frames_supervised\": %lld,\n%s\"frames_trained\": %lld,\n"
               "%s\"frames_gt\": %lld,\n%s\"frames_failed\": %lld,\n%s\"frames_no_pyramid\": %lld,\n"
               "%s\"bad_records\": %lld,\n",
            ind, (long long)t->frames, ind, (long long)t->frames_supervised, ind, (long long)t->frames_trained, ind,
            (long long)t->frames_gt, ind, (long long)t->frames_failed, ind, (long long)t->frames_no_pyramid, ind,
            (long long)t->bad_records);
    fprintf(f, "%s\"gt_pixels\": %lld,\n%s\"pixels\": %lld,\n%s\"coverage\": %.6f,\n%s\"error_overall\": %.6f,\n"
               "%s\"error_near\": %.6f,\n%s\"error_far\": %.6f,\n",
            ind, (long long)e->gt_px, ind, (long long)e->cls.px, ind, lrv_sup_eval_ratio(e->cls.px, e->gt_px), ind,
            lrv_rp_error(&e->cls, 0, LRV_RP_BANDS - 1), ind, lrv_rp_error(&e->cls, 0, LRV_RP_NEAR_BANDS - 1), ind,
            lrv_rp_error(&e->cls, LRV_RP_NEAR_BANDS, LRV_RP_BANDS - 1));
    band_obj(f, ind, "error_by_band", &e->cls, NULL, 0);
    band_obj(f, ind, "pixels_by_band", &e->cls, NULL, 1);
    band_obj(f, ind, "gt_pixels_by_band", NULL, e->gt_band_px, 1);
    band_obj(f, ind, "coverage_by_band", &e->cls, e->gt_band_px, 2);
    class_obj(f, ind, "error_by_class", &e->cls, 0);
    class_obj(f, ind, "pixels_by_class", &e->cls, 1);
    json_metrics(f, ind, "", &e->cls);
    fprintf(f, "%s\"stereo_label_error\": %.6f,\n%s\"stereo_label_coverage\": %.6f,\n%s\"stereo_label_pixels\": %lld,\n",
            ind, lrv_rp_error(&e->lab, 0, LRV_RP_BANDS - 1), ind, lrv_sup_eval_ratio(e->lab.px, e->gt_px), ind,
            (long long)e->lab.px);
    band_obj(f, ind, "stereo_label_error_by_band", &e->lab, NULL, 0);
    band_obj(f, ind, "stereo_label_pixels_by_band", &e->lab, NULL, 1);
    band_obj(f, ind, "stereo_label_coverage_by_band", &e->lab, e->gt_band_px, 2);
    class_obj(f, ind, "stereo_label_error_by_class", &e->lab, 0);
    class_obj(f, ind, "stereo_label_pixels_by_class", &e->lab, 1);
    json_metrics(f, ind, "stereo_label_", &e->lab);
    fprintf(f, "%s\"classifier_error_on_label_pixels\": %.6f,\n", ind, lrv_rp_error(&e->cls_on_lab, 0, LRV_RP_BANDS - 1));
    band_obj(f, ind, "classifier_error_on_label_pixels_by_band", &e->cls_on_lab, NULL, 0);
    json_metrics(f, ind, "classifier_on_label_pixels_", &e->cls_on_lab);
    fprintf(f, "%s\"error_floor\": %.6f,\n", ind, lrv_rp_error(&e->floor, 0, LRV_RP_BANDS - 1));
    band_obj(f, ind, "error_floor_by_band", &e->floor, NULL, 0);
    json_metrics(f, ind, "floor_", &e->floor);
    fprintf(f, "%s\"error_all_traversable\": %.6f,\n", ind, lrv_rp_error(&e->trav, 0, LRV_RP_BANDS - 1));
    band_obj(f, ind, "error_all_traversable_by_band", &e->trav, NULL, 0);
    json_metrics(f, ind, "all_traversable_", &e->trav);
}

static void json_num_or_null(FILE *f, double x)
{
    if (x < 0.0) fprintf(f, "null");
    else fprintf(f, "%.6f", x);
}

static void json_count(FILE *f, int k)
{
    if (k < 0) fprintf(f, "\"never\"");
    else fprintf(f, "%d", k);
}

static int write_json(const opts_t *o, double median)
{
    FILE *f = fopen(o->json, "w");
    if (!f) {
        fprintf(stderr, PROG ": cannot write %s: %s\n", o->json, strerror(errno));
        return -1;
    }
    fprintf(f, "{\n  \"log\": ");
    json_str(f, o->logs[0]);
    fprintf(f, ",\n  \"logs\": [");
    for (int l = 0; l < g_run.n_logs; l++) {
        json_str(f, g_run.logs[l]);
        fprintf(f, "%s", l + 1 < g_run.n_logs ? ", " : "");
    }
    fprintf(f, "],\n  \"features\": \"%s\",\n  \"fixed_w0\": %s,\n  \"eye\": \"%s\",\n",
            lrv_extractor_at(o->extractor)->name, o->fixed_w0 ? "true" : "false",
            o->eye_mask == 3 ? "both" : o->eye_mask == 1 ? "left" : "right");
    fprintf(f, "  \"teacher\": \"%s\",\n",
            o->teacher == LRV_RP_TEACHER_ORACLE ? "oracle" : o->teacher == LRV_RP_TEACHER_ORACLE_ALL ? "oracle-all" : "stereo");
    {
        sl_cfg_t d;
        sl_cfg_default(&d);
        const double lr = o->lr_log2 ? ldexp(1.0, -o->lr_log2) : d.sgd.lr_q0_31 / 2147483648.0;
        const double dc = o->decay_log2 ? ldexp(1.0, -o->decay_log2) : d.sgd.decay_q0_31 / 2147483648.0;
        fprintf(f, "  \"sgd_lr\": %.9g,\n  \"sgd_decay\": %.9g,\n", lr, dc);
        fprintf(f, "  \"sup_set\": [");
        for (int k = 0; k < o->n_set; k++) {
            json_str(f, o->set_key[k]);
            fprintf(f, "%s", k + 1 < o->n_set ? ", " : "");
        }
        fprintf(f, "],\n");
    }
    fprintf(f, "  \"definitions\": {\"error\": ");
    json_str(f, k_def_error);
    fprintf(f, ", \"coverage\": ");
    json_str(f, k_def_coverage);
    fprintf(f, ", \"stereo_label_error\": ");
    json_str(f, k_def_label);
    fprintf(f, ", \"frames\": \"frame-eyes run (each eye's frame counts once)\"");
    fprintf(f, ", \"adaptation\": \"pre_level: median error of the last %d evaluated frames before the change; "
               "own_level: median of the new log's last %d; frames_to_*: frames after the change before the first "
               "one with error <= %.1f x the level (0: at once), 'never' if none; *_sustained: the first of %d "
               "consecutive frames within\"},\n",
            LRV_RP_ADAPT_LEVEL, LRV_RP_ADAPT_LEVEL, LRV_RP_ADAPT_FACTOR, LRV_RP_ADAPT_SUSTAIN);
    json_eval(f, "  ", &g_run.total);
    fprintf(f, "  \"per_log\": [\n");
    for (int l = 0; l < g_run.n_logs; l++) {
        fprintf(f, "    {\n      \"log\": ");
        json_str(f, g_run.logs[l]);
        fprintf(f, ",\n");
        json_eval(f, "      ", &g_run.per_log[l]);
        fprintf(f, "      \"index\": %d\n    }%s\n", l, l + 1 < g_run.n_logs ? "," : "");
    }
    fprintf(f, "  ],\n  \"per_frame\": [\n");
    for (int k = 0; k < g_run.n_series; k++) {
        const lrv_rp_frame_stat_t *s = &g_run.series[k];
        fprintf(f, "    {\"log\": %d, \"frame\": %u, \"eyes\": %d, \"eyes_gt\": %d, \"supervised\": %d, \"trained\": %d, "
                   "\"samples\": %d, \"conf\": ",
                s->log, s->frame, s->eyes, s->eyes_gt, s->eyes_supervised, s->eyes_trained, s->live);
        json_num_or_null(f, s->n_conf ? s->conf_sum / s->n_conf : -1.0);
        fprintf(f, ", \"gt_pixels\": %lld, \"pixels\": %lld, \"error\": ", (long long)s->gt_px, (long long)s->px);
        json_num_or_null(f, lrv_rp_frame_error(s));
        fprintf(f, ", \"error_near\": ");
        json_num_or_null(f, s->near_px > 0 ? (double)s->near_wrong / (double)s->near_px : -1.0);
        fprintf(f, ", \"stereo_label_pixels\": %lld, \"stereo_label_error\": ", (long long)s->lab_px);
        json_num_or_null(f, lrv_rp_frame_label_error(s));
        fprintf(f, ", \"classifier_error_on_label_pixels\": ");
        json_num_or_null(f, s->onlab_px > 0 ? (double)s->onlab_wrong / (double)s->onlab_px : -1.0);
        fprintf(f, "}%s\n", k + 1 < g_run.n_series ? "," : "");
    }
    fprintf(f, "  ],\n  \"adaptation\": [");
    for (int c = 1; c < g_run.n_logs; c++) {
        lrv_rp_adapt_t a;
        const int ok = lrv_rp_run_adapt(&g_run, c, &a) == 0;
        fprintf(f, "%s\n    {\"from\": %d, \"to\": %d, \"from_log\": ", c > 1 ? "," : "", c - 1, c);
        json_str(f, g_run.logs[c - 1]);
        fprintf(f, ", \"to_log\": ");
        json_str(f, g_run.logs[c]);
        fprintf(f, ", \"valid\": %s, \"frames_before\": %d, \"frames_after\": %d, \"pre_level\": %.6f, "
                   "\"own_level\": %.6f, \"first_error\": %.6f, \"peak_error\": %.6f, \"frames_to_pre_level\": ",
                ok ? "true" : "false", a.n_before, a.n_after, a.pre_level, a.own_level, a.first_error, a.peak_error);
        json_count(f, a.to_pre);
        fprintf(f, ", \"frames_to_pre_level_sustained\": ");
        json_count(f, a.to_pre_sustained);
        fprintf(f, ", \"frames_to_own_level\": ");
        json_count(f, a.to_own);
        fprintf(f, ", \"frames_to_own_level_sustained\": ");
        json_count(f, a.to_own_sustained);
        fprintf(f, "}");
    }
    fprintf(f, "%s],\n", g_run.n_logs > 1 ? "\n  " : "");
    json_telemetry(f);
    fprintf(f, "  \"series_dropped\": %d,\n  \"ms_per_frame_median\": %.3f\n}\n", g_run.series_dropped, median);
    if (fclose(f) != 0) {
        fprintf(stderr, PROG ": cannot write %s\n", o->json);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    opts_t o;
    if (parse_args(argc, argv, &o)) return 2;
    if (o.png && mkdir(o.png, 0777) && errno != EEXIST) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", o.png, strerror(errno));
        return 1;
    }
    lrv_rp_run_cfg_t cfg;
    memset(&cfg, 0, sizeof cfg);
    sl_cfg_t ex_cfg;   /* the extractor's part of a slow loop's configuration */
    sl_cfg_default(&ex_cfg);
    if (lrv_extractor_setup(lrv_extractor_at(o.extractor), &g_rbf, &ex_cfg) != LRV_OK) {
        fprintf(stderr, PROG ": the RBF model in weights/ does not build\n");
        return 1;
    }
    cfg.features = ex_cfg.features;
    cfg.w0 = ex_cfg.w0;
    cfg.rbf = ex_cfg.rbf;
    cfg.conv = ex_cfg.conv;
    cfg.fixed_w0 = o.fixed_w0;
    cfg.eye_mask = o.eye_mask;
    cfg.max_frames = o.max_frames;
    if (o.lr_log2) cfg.lr_q0_31 = (int32_t)(UINT32_C(1) << (31 - o.lr_log2));
    if (o.decay_log2) cfg.decay_q0_31 = (int32_t)(UINT32_C(1) << (31 - o.decay_log2));
    cfg.label_max_m = (float)o.label_max_m;
    cfg.teacher = o.teacher;
    cfg.n_sup_set = o.n_set;
    for (int k = 0; k < o.n_set; k++) {
        cfg.sup_set_key[k] = o.set_key[k];
        cfg.sup_set_val[k] = o.set_val[k];
    }
    if (lrv_rp_run_init(&g_run, &cfg) != LRV_OK) {
        fprintf(stderr, PROG ": bad configuration\n");
        return 1;
    }
    ctx_t ctx = { &o, 0 };
    int rc = 0;
    for (int l = 0; l < o.n_logs; l++) {
        const lrv_status_t st = lrv_rp_run_log(&g_run, o.logs[l], on_frame, &ctx);
        if (st == LRV_ERR_STATE && g_run.n_logs == l + 1) {
            fprintf(stderr, PROG ": %s: stopped (%s)\n", o.logs[l], g_run.err);
            rc = 1;
            break;
        }
        if (st != LRV_OK) {
            fprintf(stderr, PROG ": %s: %s (%s)\n", o.logs[l], g_run.err, lrv_status_str(st));
            return 1;
        }
        if (g_run.per_log[l].frames == 0) {
            fprintf(stderr, PROG ": %s has no 512x384 stereo frames for the chosen eye(s)\n", o.logs[l]);
            rc = 1;
        }
    }
    const double median = lrv_rp_run_ms_median(&g_run);
    print_summary(&o, median);
    if (o.json && write_json(&o, median)) return 1;
    return rc;
}
