/* lrv_supervise_main.c - lrv-supervise: the stereo supervisor over a log.
 *
 * Reads the 512x384 stereo pairs of a log, runs the supervisor on each eye,
 * prints per frame the ground planes and the label counts, writes pictures
 * (input, disparity, plane inliers and points, five-class labels: the seed's
 * figures 4.7-4.9) and, when the log has ground truth, evaluates against it
 * (lrv_sup_eval.h). */
#include <errno.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "cv/lrv_cv_ref.h"
#include "cv/lrv_image_io.h"
#include "eval/lrv_sup_eval.h"
#include "eval/lrv_sup_set.h"
#include "log/lrv_log.h"
#include "sup.h"
#include "eval/lrv_rig.h"
#include "timing/lrv_timing.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define W 512
#define H 384

static void usage(FILE *f)
{
    fprintf(f,
            "usage: lrv-supervise LOG [options]\n"
            "\n"
            "Runs the stereo supervisor on every 512x384 stereo pair of LOG: SAD stereo,\n"
            "up to three ground planes, the moments filter, footlines and the five-class\n"
            "window labels.  Prints per frame each plane's pitch, roll and height at the\n"
            "robot and the label counts; with ground truth in the log, also the plane\n"
            "error, false-obstacle rate and label error within --range.\n"
            "\n"
            "  --png DIR      per frame and eye, DIR/<eye>-<frame>.png: input | disparity\n"
            "                 over points by plane | labels (five classes)\n"
            "  --eye E        left, right or both (default both)\n"
            "  --frames N     stop after N frames per eye (default: all)\n"
            "  --planes N     ground planes to fit, 1..3 (default 3)\n"
            "  --no-moments   turn the moments filter of false obstacles off\n"
            "  --compare      also run one plane without the moments filter and report\n"
            "                 both configurations' false-obstacle rates\n"
            "  --range M      evaluation range, metres (default 12)\n"
            "  --json FILE    write the summary as one JSON object\n"
            "  --set K=V      override a supervisor parameter (sup.h sup_cfg_t): ground_thresh_mm,\n"
            "                 low_mean_mm, high_mean_mm, low_var_mm2, high_var_mm2,\n"
            "                 region_min_points, foot_min_per_px, min_cover_uq1_15, min_plane0_pct,\n"
            "                 min_facet_permille, facet_join_mm, facet_join_pct, facet_margin_mm,\n"
            "                 facet_near_pct, face_rise_mm\n"
            "  --quiet        no per-frame lines\n"
            "  -h, --help     this text\n");
}

#define MAX_SETS 16
typedef struct {
    const char *log, *png, *json;
    const char *set_key[MAX_SETS];
    long set_val[MAX_SETS];
    int n_set;
    int eye_mask, max_frames, planes, moments, compare, quiet;
    double range;
} opts_t;

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || *end || end == s || v < lo || v > hi) return -1;
    *out = (int)v;
    return 0;
}

static int parse_args(int argc, char **argv, opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->eye_mask = 3;
    o->max_frames = -1;
    o->planes = 3;
    o->moments = 1;
    o->range = 12.0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); exit(0); }
        else if (!strcmp(a, "--no-moments")) o->moments = 0;
        else if (!strcmp(a, "--compare")) o->compare = 1;
        else if (!strcmp(a, "--quiet")) o->quiet = 1;
        else if (!strcmp(a, "--set")) {
            if (!v || !strchr(v, '=') || o->n_set >= MAX_SETS) {
                fprintf(stderr, "lrv-supervise: --set needs KEY=VALUE (at most %d)\n", MAX_SETS);
                return -1;
            }
            char *end;
            o->set_val[o->n_set] = strtol(strchr(v, '=') + 1, &end, 10);
            if (*end) {
                fprintf(stderr, "lrv-supervise: --set %s: the value must be an integer\n", v);
                return -1;
            }
            o->set_key[o->n_set++] = v;
            i++;
        } else if (!strcmp(a, "--png") || !strcmp(a, "--json") || !strcmp(a, "--eye") || !strcmp(a, "--frames") ||
                 !strcmp(a, "--planes") || !strcmp(a, "--range")) {
            if (!v) { fprintf(stderr, "lrv-supervise: %s needs a value\n", a); return -1; }
            i++;
            if (!strcmp(a, "--png")) o->png = v;
            else if (!strcmp(a, "--json")) o->json = v;
            else if (!strcmp(a, "--eye")) {
                if (!strcmp(v, "left")) o->eye_mask = 1;
                else if (!strcmp(v, "right")) o->eye_mask = 2;
                else if (!strcmp(v, "both")) o->eye_mask = 3;
                else { fprintf(stderr, "lrv-supervise: --eye must be left, right or both, not '%s'\n", v); return -1; }
            } else if (!strcmp(a, "--frames")) {
                if (parse_int(v, 1, 1000000, &o->max_frames)) {
                    fprintf(stderr, "lrv-supervise: --frames needs a positive integer, not '%s'\n", v);
                    return -1;
                }
            } else if (!strcmp(a, "--planes")) {
                if (parse_int(v, 1, 3, &o->planes)) {
                    fprintf(stderr, "lrv-supervise: --planes must be 1, 2 or 3, not '%s'\n", v);
                    return -1;
                }
            } else {
                char *end;
                o->range = strtod(v, &end);
                if (*end || !(o->range > 0.5 && o->range < 100.0)) {
                    fprintf(stderr, "lrv-supervise: --range must be metres in 0.5..100, not '%s'\n", v);
                    return -1;
                }
            }
        } else if (a[0] == '-') {
            fprintf(stderr, "lrv-supervise: unknown option '%s' (see --help)\n", a);
            return -1;
        } else if (!o->log) o->log = a;
        else { fprintf(stderr, "lrv-supervise: one LOG only ('%s' is extra)\n", a); return -1; }
    }
    if (!o->log) { fprintf(stderr, "lrv-supervise: no LOG given (see --help)\n"); return -1; }
    return 0;
}

/* Two eyes x two configurations (the one asked for, and the --compare
 * baseline of one plane without the moments filter). */
static sup_state_t g_sup[2][2];
static sup_window_t g_win[SUP_MAX_WINDOWS];
static sup_label_t g_lab[SUP_MAX_WINDOWS];
static sup_rect_t g_rect[SUP_MAX_WINDOWS];
static uint8_t g_left[2][W * H * 3], g_right[2][W * H * 3];
static uint8_t g_cls[W * H], g_canvas[4 * W * H * 3], g_tile[W * H * 3];

typedef struct {
    int pending;
    uint32_t frame;
    int done;
} eye_state_t;

static int apply_set(sup_cfg_t *c, const char *kv, long v)
{
    return lrv_sup_cfg_set(c, kv, v, stderr, "lrv-supervise");
}


static void put_tile(const uint8_t *rgb, int tx, int ty, const char *caption)
{
    for (int y = 0; y < H; y++)
        memcpy(&g_canvas[((size_t)(ty * H + y) * 2 * W + tx * W) * 3], &rgb[(size_t)y * W * 3], (size_t)W * 3);
    lrv_cv_put_text(g_canvas, 2 * W, 2 * H, tx * W + 6, ty * H + 18, 0.5, caption);
}

/* CLOCK_MONOTONIC, ms */
static double now_ms(void) { return (double)lrv_timing_now_ns() * 1e-6; }

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#define MAX_TIMES 100000
static double g_times[MAX_TIMES];
static int g_ntimes;

/* One eye's frame through one configuration; labels into g_lab/g_win. */
static int run_one(sup_state_t *s, int eye, sup_out_t *out, int *n_win)
{
    static uint32_t seq[2];
    const sup_in_t in = { .stamp = { 0, seq[eye]++, 0 }, .width = W, .height = H,
                          .left_rgb = g_left[eye], .right_rgb = g_right[eye] };
    lrv_status_t st = sup_step(s, &in, out);
    *n_win = 0;
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-supervise: supervisor failed: %s\n", lrv_status_str(st));
        return -1;
    }
    if (!out->supervised) return 0;
    st = sup_window_grid(s, g_win, SUP_MAX_WINDOWS, n_win);
    if (st != LRV_OK && st != LRV_ERR_SIZE) return -1;
    for (int i = 0; i < *n_win; i++) g_rect[i] = g_win[i].rect;
    st = sup_label_windows(s, g_rect, *n_win, g_lab);
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-supervise: labelling failed: %s\n", lrv_status_str(st));
        return -1;
    }
    return 0;
}

static void print_planes(const sup_out_t *out)
{
    for (int k = 0; k < out->planes.n_planes; k++) {
        const gp_plane_t *p = &out->planes.planes[k];
        const double nz = p->plane.n[2];
        printf("  plane %d: pitch %+6.2f deg roll %+6.2f deg height %+6.3f m  inliers %d\n", k,
               atan(-p->plane.n[0] / nz) * 180.0 / M_PI, atan(-p->plane.n[1] / nz) * 180.0 / M_PI,
               -p->plane.d / nz, (int)p->inliers);
    }
}

static int process(const opts_t *o, int eye, uint32_t frame, const lrv_gt_frame_t *gt, lrv_sup_eval_t ev[2])
{
    static const char *eye_name[2] = { "left", "right" };
    sup_out_t out;
    int n_win = 0;
    double t0 = now_ms();
    if (run_one(&g_sup[eye][0], eye, &out, &n_win)) return -1;
    const double ms = now_ms() - t0;
    if (g_ntimes < MAX_TIMES) g_times[g_ntimes++] = ms;
    int counts[LRV_CLASSES] = { 0 }, none = 0;
    for (int i = 0; i < n_win; i++) {
        if (lrv_class_valid(g_lab[i].cls)) counts[g_lab[i].cls]++;
        else none++;
    }
    lrv_sup_eval_t one;
    memset(&one, 0, sizeof one);
    if (gt) {
        lrv_sup_eval_frame(&g_sup[eye][0], &out, g_win, g_lab, n_win, gt, o->range, &one);
        lrv_sup_eval_frame(&g_sup[eye][0], &out, g_win, g_lab, n_win, gt, o->range, &ev[0]);
    } else {
        ev[0].frames++;
        ev[0].frames_supervised += out.supervised;
    }
    if (!o->quiet) {
        printf("%-5s frame %4u  %s%s  points %d  ground %d  obstacle %d  filtered %d  unfaced %d  foot cells %d  %.1f ms\n",
               eye_name[eye], frame, out.supervised ? "supervised" : "NOT SUPERVISED: ", sup_reason_name(out.reason),
               (int)out.n_points, (int)out.n_ground, (int)out.n_obstacle, (int)out.n_filtered, (int)out.n_unfaced,
               (int)out.n_foot_cells, ms);
        print_planes(&out);
        if (out.supervised)
            printf("  windows %d: super-ground %d ground %d footline %d obstacle %d super-obstacle %d none %d\n",
                   n_win, counts[0], counts[1], counts[2], counts[3], counts[4], none);
        if (gt && out.supervised)
            printf("  vs ground truth (%.0f m): plane error %.3f m, false obstacles %.2f%%, missed obstacles %.2f%% "
                   "of %lld, label error %.2f%% of %lld px\n",
                   o->range, one.plane_n ? one.plane_abs_sum_m / one.plane_n : 0.0,
                   100.0 * lrv_sup_eval_ratio(one.pts_trav_obst, one.pts_trav),
                   100.0 * lrv_sup_eval_ratio(one.pts_lethal_ground, one.pts_lethal), (long long)one.pts_lethal,
                   100.0 * lrv_sup_eval_ratio(one.label_px_wrong, one.label_px), (long long)one.label_px);
    }
    if (o->png) {
        char cap[128], path[4096];
        put_tile(g_left[eye], 0, 0, "input");
        static int16_t disp[W * H];
        static uint8_t flags[W * H], plane_px[W * H];
        if (sup_disparity_copy(&g_sup[eye][0], disp, W * H) != LRV_OK ||
            sup_flags_copy(&g_sup[eye][0], flags, W * H) != LRV_OK ||
            sup_plane_of_pixel_copy(&g_sup[eye][0], plane_px, W * H) != LRV_OK)
            return -1;
        lrv_sup_vis_disparity(disp, W * H, g_sup[eye][0].cfg.stereo.num_disp, g_tile);
        put_tile(g_tile, 1, 0, "disparity (SAD, LR-checked)");
        lrv_sup_vis_points(flags, plane_px, g_left[eye], W * H, g_tile);
        snprintf(cap, sizeof cap, "%d planes (blue, cyan, yellow), obstacles red, filtered white, footlines magenta",
                 out.planes.n_planes);
        put_tile(g_tile, 0, 1, out.supervised ? cap : "not supervised");
        lrv_sup_paint_labels(g_win, g_lab, n_win, W, H, g_cls);
        lrv_sup_vis_classes(g_cls, g_left[eye], W * H, g_tile);
        put_tile(g_tile, 1, 1, "labels: super-ground, ground, footline, obstacle, super-obstacle");
        snprintf(path, sizeof path, "%s/%s-%04u.png", o->png, eye_name[eye], frame);
        if (lrv_png_write_rgb8(path, 2 * W, 2 * H, g_canvas) != LRV_OK) {
            fprintf(stderr, "lrv-supervise: cannot write %s\n", path);
            return -1;
        }
    }
    if (o->compare) {
        sup_out_t out1;
        int n1 = 0;
        if (run_one(&g_sup[eye][1], eye, &out1, &n1)) return -1;
        if (gt) lrv_sup_eval_frame(&g_sup[eye][1], &out1, g_win, g_lab, n1, gt, o->range, &ev[1]);
        else ev[1].frames++;
        if (!o->quiet && gt && out1.supervised) {
            lrv_sup_eval_t b;
            memset(&b, 0, sizeof b);
            lrv_sup_eval_frame(&g_sup[eye][1], &out1, g_win, g_lab, n1, gt, o->range, &b);
            printf("  baseline (1 plane, no moments filter): false obstacles %.2f%%\n",
                   100.0 * lrv_sup_eval_ratio(b.pts_trav_obst, b.pts_trav));
        }
    }
    fflush(stdout);
    return 0;
}

static void summary(FILE *f, const char *name, const lrv_sup_eval_t *e, int json, int last)
{
    const double plane = e->plane_n ? e->plane_abs_sum_m / e->plane_n : 0.0;
    const double origin = e->origin_n ? e->origin_abs_sum_m / e->origin_n : 0.0;
    const double tilt = e->origin_n ? e->tilt_sum_deg / e->origin_n : 0.0;
    if (json) {
        fprintf(f,
                "  \"%s\": {\"frames\": %lld, \"frames_supervised\": %lld, \"plane_error_m\": %.5f, "
                "\"plane_points\": %lld, \"origin_height_error_m\": %.5f, \"tilt_deg\": %.4f, "
                "\"false_obstacle_rate\": %.6f, \"stereo_points_traversable\": %lld, "
                "\"missed_obstacle_rate\": %.6f, \"stereo_points_lethal\": %lld, "
                "\"label_error\": %.6f, \"label_pixels\": %lld, \"window_error\": %.6f, "
                "\"windows\": %lld, \"windows_labelled\": %lld, \"gt_pixels\": %lld, "
                "\"label_coverage\": %.6f, \"classes\": [%lld, %lld, %lld, %lld, %lld], "
                "\"class_pixel_error\": [%.6f, %.6f, %.6f, %.6f, %.6f]}%s\n",
                name, (long long)e->frames, (long long)e->frames_supervised, plane, (long long)e->plane_n, origin,
                tilt, lrv_sup_eval_ratio(e->pts_trav_obst, e->pts_trav), (long long)e->pts_trav,
                lrv_sup_eval_ratio(e->pts_lethal_ground, e->pts_lethal), (long long)e->pts_lethal,
                lrv_sup_eval_ratio(e->label_px_wrong, e->label_px), (long long)e->label_px,
                lrv_sup_eval_ratio(e->windows_wrong, e->windows_labelled), (long long)e->windows,
                (long long)e->windows_labelled, (long long)e->gt_px, lrv_sup_eval_ratio(e->label_px, e->gt_px),
                (long long)e->class_windows[0], (long long)e->class_windows[1], (long long)e->class_windows[2],
                (long long)e->class_windows[3], (long long)e->class_windows[4],
                lrv_sup_eval_ratio(e->class_px_wrong[0], e->class_px[0]),
                lrv_sup_eval_ratio(e->class_px_wrong[1], e->class_px[1]),
                lrv_sup_eval_ratio(e->class_px_wrong[2], e->class_px[2]),
                lrv_sup_eval_ratio(e->class_px_wrong[3], e->class_px[3]),
                lrv_sup_eval_ratio(e->class_px_wrong[4], e->class_px[4]), last ? "" : ",");
        return;
    }
    fprintf(f, "%s: %lld frames, %lld supervised\n", name, (long long)e->frames, (long long)e->frames_supervised);
    if (e->gt_px == 0) return;
    fprintf(f, "  plane error %.3f m over %lld true ground points; plane 0 at the robot: |height| %.3f m, "
               "tilt %.2f deg\n", plane, (long long)e->plane_n, origin, tilt);
    fprintf(f, "  false obstacles %.2f%% of %lld stereo points on traversable ground; missed obstacles %.2f%% of "
               "%lld on lethal\n",
            100.0 * lrv_sup_eval_ratio(e->pts_trav_obst, e->pts_trav), (long long)e->pts_trav,
            100.0 * lrv_sup_eval_ratio(e->pts_lethal_ground, e->pts_lethal), (long long)e->pts_lethal);
    fprintf(f, "  missed obstacle points made ground by plane 0 %lld, by a further plane %lld, by the moments "
               "filter %lld\n", (long long)e->missed_plane0, (long long)e->missed_facet, (long long)e->missed_filtered);
    fprintf(f, "  label error %.2f%% of %lld labelled pixels (%.1f%% of the ground-truth pixels); windows %.2f%% of "
               "%lld labelled (of %lld)\n",
            100.0 * lrv_sup_eval_ratio(e->label_px_wrong, e->label_px), (long long)e->label_px,
            100.0 * lrv_sup_eval_ratio(e->label_px, e->gt_px),
            100.0 * lrv_sup_eval_ratio(e->windows_wrong, e->windows_labelled), (long long)e->windows_labelled,
            (long long)e->windows);
    fprintf(f, "  pixel error by class: super-ground %.2f%%, ground %.2f%%, footline %.2f%%, obstacle %.2f%%, "
               "super-obstacle %.2f%%\n",
            100.0 * lrv_sup_eval_ratio(e->class_px_wrong[0], e->class_px[0]),
            100.0 * lrv_sup_eval_ratio(e->class_px_wrong[1], e->class_px[1]),
            100.0 * lrv_sup_eval_ratio(e->class_px_wrong[2], e->class_px[2]),
            100.0 * lrv_sup_eval_ratio(e->class_px_wrong[3], e->class_px[3]),
            100.0 * lrv_sup_eval_ratio(e->class_px_wrong[4], e->class_px[4]));
}

int main(int argc, char **argv)
{
    opts_t o;
    if (parse_args(argc, argv, &o)) return 2;
    if (o.png && mkdir(o.png, 0777) && errno != EEXIST) {
        fprintf(stderr, "lrv-supervise: cannot create %s: %s\n", o.png, strerror(errno));
        return 1;
    }
    static lrv_log_reader_t r;
    const lrv_log_reader_cfg_t rcfg = LRV_LOG_READER_CFG_DEFAULT;
    if (lrv_log_reader_open(&r, o.log, &rcfg) != LRV_OK) {
        fprintf(stderr, "lrv-supervise: %s: %s\n", o.log, r.err.reason);
        return 1;
    }
    for (int eye = 0; eye < 2; eye++) {
        const lrv_cam_calib_t *cc = &r.header.cam[eye][LRV_RES_HIGH];
        if (cc->width != W || cc->height != H) {
            fprintf(stderr, "lrv-supervise: %s: eye %d's long-range calibration is %ux%u, not %dx%d\n", o.log, eye,
                    cc->width, cc->height, W, H);
            lrv_log_reader_close(&r);
            return 1;
        }
        for (int k = 0; k < 2; k++) {
            sup_cfg_t cfg;
            sup_cfg_default(&cfg);
            lrv_rig_cam(cc, &cfg.cam);
            cfg.planes.max_planes = k ? 1 : o.planes;
            cfg.moments_filter = k ? 0 : o.moments;
            for (int j = 0; j < o.n_set; j++)
                if (apply_set(&cfg, o.set_key[j], o.set_val[j])) {
                    lrv_log_reader_close(&r);
                    return 2;
                }
            const char *bad = sup_cfg_check(&cfg);
            lrv_status_t st = sup_init(&g_sup[eye][k], &cfg);
            if (st != LRV_OK) {
                fprintf(stderr, "lrv-supervise: %s: calibration rejected: %s (%s)\n", o.log, bad ? bad : "",
                        lrv_status_str(st));
                lrv_log_reader_close(&r);
                return 1;
            }
        }
    }
    lrv_sup_eval_t ev[2];
    memset(ev, 0, sizeof ev);
    eye_state_t es[2] = { { 0, 0, 0 }, { 0, 0, 0 } };
    int bad_records = 0, rc = 0;
    lrv_log_record_t rec;
    for (;;) {
        lrv_status_t st = lrv_log_next(&r, &rec);
        if (st == LRV_END) break;
        if (st != LRV_OK) {
            fprintf(stderr, "lrv-supervise: skipped a bad record at byte %llu: %s\n",
                    (unsigned long long)r.err.offset, r.err.reason);
            bad_records++;
            continue;
        }
        if (rec.type == LRV_REC_STEREO) {
            lrv_stereo_frame_t sf;
            if (lrv_log_decode_stereo(&rec, &sf) != LRV_OK) { bad_records++; continue; }
            if (sf.res != LRV_RES_HIGH || sf.eye > 1 || !(o.eye_mask & (1 << sf.eye))) continue;
            if (sf.width != W || sf.height != H) { bad_records++; continue; }
            eye_state_t *e = &es[sf.eye];
            if (e->pending) {   /* the previous frame had no ground truth */
                if (process(&o, sf.eye, e->frame, NULL, ev)) { rc = 1; break; }
                e->done++;
                e->pending = 0;
            }
            if (o.max_frames > 0 && e->done >= o.max_frames) continue;
            memcpy(g_left[sf.eye], sf.left, sizeof g_left[0]);
            memcpy(g_right[sf.eye], sf.right, sizeof g_right[0]);
            e->pending = 1;
            e->frame = sf.frame;
        } else if (rec.type == LRV_REC_GT) {
            lrv_gt_frame_t gt;
            if (lrv_log_decode_gt(&rec, &gt) != LRV_OK) { bad_records++; continue; }
            if (gt.res != LRV_RES_HIGH || gt.eye > 1) continue;
            eye_state_t *e = &es[gt.eye];
            if (!e->pending || gt.frame != e->frame) continue;
            if (process(&o, gt.eye, e->frame, &gt, ev)) { rc = 1; break; }
            e->done++;
            e->pending = 0;
        }
        if ((o.max_frames > 0 && (!(o.eye_mask & 1) || es[0].done >= o.max_frames) &&
             (!(o.eye_mask & 2) || es[1].done >= o.max_frames)))
            break;
    }
    for (int eye = 0; eye < 2 && !rc; eye++)
        if (es[eye].pending && process(&o, eye, es[eye].frame, NULL, ev)) rc = 1;
    lrv_log_reader_close(&r);
    qsort(g_times, (size_t)g_ntimes, sizeof g_times[0], cmp_double);
    const double median = g_ntimes ? g_times[g_ntimes / 2] : 0.0;
    printf("\n");
    summary(stdout, o.planes == 3 && o.moments ? "3 planes + moments filter" : "configuration", &ev[0], 0, 0);
    if (o.compare) summary(stdout, "1 plane, no moments filter", &ev[1], 0, 1);
    printf("supervisor: %d frame-eyes, median %.1f ms per frame (one thread, with stereo); %d bad records skipped\n",
           g_ntimes, median, bad_records);
    if (o.json) {
        FILE *f = fopen(o.json, "w");
        if (!f) {
            fprintf(stderr, "lrv-supervise: cannot write %s: %s\n", o.json, strerror(errno));
            return 1;
        }
        fprintf(f, "{\n  \"log\": \"%s\",\n  \"range_m\": %.2f,\n  \"ms_per_frame_median\": %.3f,\n", o.log, o.range,
                median);
        fprintf(f, "  \"bad_records\": %d,\n", bad_records);
        summary(f, "main", &ev[0], 1, !o.compare);
        if (o.compare) summary(f, "baseline", &ev[1], 1, 1);
        fprintf(f, "}\n");
        fclose(f);
    }
    if (o.png) printf("pictures: %s/<eye>-<frame>.png\n", o.png);
    return rc;
}
