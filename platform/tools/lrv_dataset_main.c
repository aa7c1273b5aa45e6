/* lrv_dataset_main.c - lrv-dataset: training windows from lrv logs, exactly
 * as the robot sees them online, and the robot's features of training
 * inputs.  This file is the command line: usage, argument parsing and
 * dispatch to the three jobs (lrv_dataset.h):
 *   LOG... -o DIR     windows, labels and frames (lrv_dataset_windows.c),
 *                     with --pairs the co-located pairs (lrv_dataset_pairs.c);
 *   --features-rbf    the 100 RBF features of every 10x10 patch of a patch
 *                     file, by k_rbf_u8 itself (scripts/train_weights.py);
 *   --features-conv   the same for the convolutional extractor,
 *                     k_convfeat_s16 on every 3x12x25 window with quantised
 *                     weights from a binary file (scripts/train_conv.py)
 *                     (both lrv_dataset_features.c). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eval/lrv_sup_set.h"
#include "lrv_dataset.h"

#define PROG DS_PROG

static void usage_runs(FILE *f)
{
    fprintf(f,
            "usage: lrv-dataset LOG... -o DIR [options]\n"
            "       lrv-dataset --features-rbf CENTRES.npy BETA.npy PATCHES.npy -o FEAT.npy\n"
            "       lrv-dataset --features-conv WEIGHTS.bin WINDOWS.npy -o FEAT.npy\n"
            "\n"
            "Builds a training set from lrv logs by running lrv's own stereo supervisor and\n"
            "long-range pyramid on every 512x384 stereo pair: for each supervised frame, every\n"
            "pyramid window (3 x 12 x 25, Q5.10 YUV) is labelled by sup_label_windows; the\n"
            "labelled ones and a deterministic subsample of the unlabelled ones are written.\n"
            "Labels come from stereo only (ground truth is never read); poses are the log's\n"
            "measured ones.  Windows whose image support is below the pyramid's min_support\n"
            "(PYR_WIN_OFF_IMAGE) are left out.\n"
            "\n"
            "  -o DIR                 output directory (created; files are overwritten)\n"
            "  --eye E                left, right or both (default both)\n"
            "  --every N              use every Nth 512x384 frame of each eye (default 1)\n"
            "  --max-windows N        stop after writing N windows in all (default %ld)\n"
            "  --unlabelled-every N   keep 1 in N unlabelled windows, by hash (default %d;\n"
            "                         0 keeps none)\n"
            "  --pairs N              also write co-located pairs: at most N pairs of windows\n"
            "                         showing the same world spot and as many that do not\n"
            "                         (pairs.npy, pairs_similar.npy; default 0: off)\n"
            "  --pair-radius M        co-located: world points at most M m apart (default %g)\n"
            "  --pair-far M           non-co-located: more than M m apart (default %g)\n"
            "  --pair-min-dt S        both kinds: frames at least S s apart (default %g)\n"
            "  --set K=V              a supervisor parameter (sup.h), integer; repeatable (at\n"
            "                         most 16); make weights pins foot_rows=0, the labels the\n"
            "                         shipped weights were trained on; names: %s\n"
            "  --quiet                no per-log progress lines\n"
            "  -h, --help             this text\n"
            "\n",
            DS_DEFAULT_MAX_WINDOWS, DS_DEFAULT_UNLABELLED_EVERY, DS_DEFAULT_PAIR_RADIUS_M, DS_DEFAULT_PAIR_FAR_M,
            DS_DEFAULT_PAIR_MIN_DT_S, lrv_sup_cfg_set_names());
}

static void usage_files(FILE *f)
{
    fprintf(f,
            "Files in DIR (N windows, F frame-eyes processed; all little-endian, C order):\n"
            "  yuv_q10.npy      int16 (N,3,12,25)  the window: pyr_row_yuv planes Y (contrast-\n"
            "                   normalised), U, V, Q5.10, columns 4j..4j+24 of its row\n"
            "  rbf_u8.npy       uint8 (N,3,10,10)  the RBF extractor's input: the window's rows\n"
            "                   1..10, columns 7..16 as u8: Y = clamp(round(q / 8), 0, 255)\n"
            "                   (round(Y' * 128), ties away from zero), U, V = clamp(q / 4 + 128)\n"
            "  label.npy        uint8 (N,)         0 none, 1 super-ground, 2 ground, 3 footline,\n"
            "                   4 obstacle, 5 super-obstacle (lrv_class_t + 1)\n"
            "  p_q15.npy        uint16 (N,5)       the label's probability vector, Q15, the five\n"
            "                   classes in order (all 0 for none)\n"
            "  gfoc_q15.npy     uint16 (N,4)       the window's G, F, O and stereo cover, Q15\n"
            "  rowcol.npy       int16 (N,2)        pyramid row (= band, 0 near .. 6 far), window j\n"
            "  win_flags.npy    uint8 (N,)         PYR_WIN_* flags\n"
            "  ground_m.npy     float32 (N,3)      footline ground point, body frame, m\n"
            "  centre_m.npy     float32 (N,3)      window-centre ground point, body frame, m\n"
            "  quad_px.npy      float32 (N,4,2)    the window's image quadrilateral in its eye's\n"
            "                   left image: TL, TR, BR, BL corners (x, y), pixel-edge coordinates\n"
            "  frame_index.npy  int32 (N,)         the window's frame-eye (row of the frame_*)\n"
            "  frame_id.npy     int32 (F,5)        log index (meta.json \"logs\"), frame, eye,\n"
            "                   supervised, windows written\n"
            "  frame_t_ns.npy   int64 (F,2)        stereo record time, time of the pose used\n"
            "                   (-1: no pose yet)\n"
            "  frame_pose.npy   float64 (F,12)     measured pose nearest the frame: world\n"
            "                   pos (m), att roll/pitch/yaw (rad), vel (m/s), body rates (rad/s);\n"
            "                   NaN when the log had no pose yet\n"
            "  frame_plane.npy  float32 (F,4)      fitted plane 0 (body frame n, d); 0 if none\n"
            "  pairs.npy        int32 (M,2)        with --pairs: two rows i < j of the window arrays;\n"
            "                   the co-located pairs first, then the others, each by (i, j)\n"
            "  pairs_similar.npy uint8 (M,)        1 co-located, 0 not\n"
            "  meta.json        logs, options, counts, the same descriptions (and pair_rule)\n"
            "\n");
}

static void usage_pairs(FILE *f)
{
    fprintf(f,
            "Pairs (--pairs): a window's world point is its centre_m (body frame) under its\n"
            "frame's measured pose, w = pos + Rz(yaw) Ry(pitch) Rx(roll) c (world x east, y\n"
            "north; never ground truth).  Every posed window enters a quad-tree over world\n"
            "(x, y); each one's radius query finds its co-located candidates: 2-D distance\n"
            "<= --pair-radius, the same log (a log is one world: two logs' coordinates are\n"
            "unrelated), a different frame-eye, stereo times >= --pair-min-dt apart (the\n"
            "two eyes of one instant never pair).  Of all candidates the N with the smallest\n"
            "hash of the two windows' names (log, frame, eye, row, col) are kept.  Then as\n"
            "many non-co-located pairs, drawn by a hash of the draw number: the same log and\n"
            "frame rules, world points more than --pair-far apart, repeats dropped (at most 200\n"
            "draws per pair).  Pairs use only the windows written, so --unlabelled-every 1\n"
            "gives denser pairs.\n"
            "\n");
}

static void usage_features(FILE *f)
{
    fprintf(f,
            "--features-rbf: CENTRES.npy uint8 (100,300) or (100,3,10,10), BETA.npy uint32\n"
            "(100,) Q0.32, PATCHES.npy uint8 (N,3,10,10) or (N,300) -> FEAT.npy int16 (N,100)\n"
            "Q1.14, computed by k_rbf_u8 (kernels/k_rbf_u8.h) on each patch.\n"
            "\n"
            "--features-conv: WINDOWS.npy int16 (N,3,12,25) Q5.10 (yuv_q10.npy) -> FEAT.npy int16\n"
            "(N,100) Q1.14, computed by k_convfeat_s16 (kernels/k_convfeat_s16.h) with row_w = 25\n"
            "on each window.  WEIGHTS.bin is k_convfeat_weights_t in exactly %d bytes, all\n"
            "little-endian, no padding, in this order:\n"
            "  char[8]   magic \"" DS_CONV_MAGIC "\"\n"
            "  int32     w1_frac (4..15)\n"
            "  int32     w2_frac (0..15)\n"
            "  int8      w1[20][7][6]      layer-1 kernels, map-major, real * 2^w1_frac\n"
            "  int32     b1[20]            real * 2^(10 + w1_frac)\n"
            "  int8      w2[369][6][5]     layer-2 kernels in k_convfeat_table order, real * 2^w2_frac\n"
            "  int32     b2[100]           real * 2^(14 + w2_frac)\n",
            DS_CONV_BIN_BYTES);
}

static void usage(FILE *f)
{
    usage_runs(f);
    usage_files(f);
    usage_pairs(f);
    usage_features(f);
}

/* ---- options ------------------------------------------------------------------- */

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || *end || end == s || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

static int parse_double(const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || *end || end == s || !(v >= lo && v <= hi)) return -1;
    *out = v;
    return 0;
}

/* --pairs, --pair-radius, --pair-far, --pair-min-dt with value v. */
static int parse_pair_opt(const char *a, const char *v, ds_opts_t *o)
{
    long n;
    double d;
    if (!strcmp(a, "--pairs")) {
        if (parse_long(v, 0, 100000000, &n)) {
            fprintf(stderr, PROG ": --pairs needs an integer in 0..100000000, not '%s'\n", v);
            return -1;
        }
        o->pairs = n;
        return 0;
    }
    const int dt = !strcmp(a, "--pair-min-dt");
    if (parse_double(v, 0.0, 1e6, &d) || (!dt && !(d > 0.0))) {
        fprintf(stderr, PROG ": %s needs a %s number, not '%s'\n", a, dt ? "non-negative" : "positive", v);
        return -1;
    }
    if (!strcmp(a, "--pair-radius")) o->pair_r = d;
    else if (!strcmp(a, "--pair-far")) o->pair_far = d;
    else o->pair_dt = d;
    return 0;
}

/* -o, --eye, --every, --max-windows, --unlabelled-every with value v. */
static int parse_run_opt(const char *a, const char *v, ds_opts_t *o)
{
    long n;
    if (!strcmp(a, "-o")) {
        o->out = v;
    } else if (!strcmp(a, "--eye")) {
        if (!strcmp(v, "left")) o->eye_mask = 1;
        else if (!strcmp(v, "right")) o->eye_mask = 2;
        else if (!strcmp(v, "both")) o->eye_mask = 3;
        else { fprintf(stderr, PROG ": --eye must be left, right or both, not '%s'\n", v); return -1; }
    } else if (!strcmp(a, "--every")) {
        if (parse_long(v, 1, 1000000, &n)) {
            fprintf(stderr, PROG ": --every needs a positive integer, not '%s'\n", v);
            return -1;
        }
        o->every = (int)n;
    } else if (!strcmp(a, "--max-windows")) {
        if (parse_long(v, 1, 100000000, &n)) {
            fprintf(stderr, PROG ": --max-windows needs an integer in 1..100000000, not '%s'\n", v);
            return -1;
        }
        o->max_windows = n;
    } else {
        if (parse_long(v, 0, 1000000, &n)) {
            fprintf(stderr, PROG ": --unlabelled-every needs an integer >= 0, not '%s'\n", v);
            return -1;
        }
        o->unl_every = (int)n;
    }
    return 0;
}

static int is_one_of(const char *a, const char *const *names)
{
    for (; *names; names++)
        if (!strcmp(a, *names)) return 1;
    return 0;
}

/* Argument i (and the values it takes, advancing *i); -1 on an error. */
static int parse_arg(int argc, char **argv, int *i, ds_opts_t *o)
{
    static const char *const pair_opts[] = { "--pairs", "--pair-radius", "--pair-far", "--pair-min-dt", NULL };
    static const char *const run_opts[] = { "-o", "--eye", "--every", "--max-windows", "--unlabelled-every", NULL };
    const char *a = argv[*i];
    const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); exit(0); }
    if (!strcmp(a, "--quiet")) { o->quiet = 1; return 0; }
    if (!strcmp(a, "--features-rbf")) {
        if (*i + 3 >= argc) {
            fprintf(stderr, PROG ": --features-rbf needs CENTRES.npy BETA.npy PATCHES.npy\n");
            return -1;
        }
        for (int k = 0; k < 3; k++) o->feat_rbf[k] = argv[++*i];
        return 0;
    }
    if (!strcmp(a, "--features-conv")) {
        if (*i + 2 >= argc) {
            fprintf(stderr, PROG ": --features-conv needs WEIGHTS.bin WINDOWS.npy\n");
            return -1;
        }
        for (int k = 0; k < 2; k++) o->feat_conv[k] = argv[++*i];
        return 0;
    }
    if (!strcmp(a, "--set")) {
        long n;
        if (o->n_sup_set >= DS_MAX_SUP_SET) {
            fprintf(stderr, PROG ": --set: at most %d\n", DS_MAX_SUP_SET);
            return -1;
        }
        if (lrv_sup_cfg_set_parse(v, &n, stderr, PROG)) return -1;
        o->sup_set[o->n_sup_set] = v;
        o->sup_val[o->n_sup_set++] = n;
        ++*i;
        return 0;
    }
    const int pair = is_one_of(a, pair_opts);
    if (pair || is_one_of(a, run_opts)) {
        if (!v) { fprintf(stderr, PROG ": %s needs a value\n", a); return -1; }
        ++*i;
        return pair ? parse_pair_opt(a, v, o) : parse_run_opt(a, v, o);
    }
    if (a[0] == '-' && a[1]) {
        fprintf(stderr, PROG ": unknown option '%s' (see --help)\n", a);
        return -1;
    }
    if (o->n_logs >= DS_MAX_LOGS) { fprintf(stderr, PROG ": at most %d logs\n", DS_MAX_LOGS); return -1; }
    o->logs[o->n_logs++] = a;
    return 0;
}

/* The combination of options: one job, its inputs, the pair distances. */
static int check_opts(const ds_opts_t *o)
{
    if (!o->out) { fprintf(stderr, PROG ": no output given (-o, see --help)\n"); return -1; }
    if (o->feat_rbf[0] && o->feat_conv[0]) {
        fprintf(stderr, PROG ": --features-rbf and --features-conv are separate runs\n");
        return -1;
    }
    if (o->feat_rbf[0] || o->feat_conv[0]) {
        if (o->n_logs) {
            fprintf(stderr, PROG ": %s takes no LOG\n", o->feat_rbf[0] ? "--features-rbf" : "--features-conv");
            return -1;
        }
        return 0;
    }
    if (!o->n_logs) { fprintf(stderr, PROG ": no LOG given (see --help)\n"); return -1; }
    if (o->pairs && !(o->pair_far > o->pair_r)) {
        fprintf(stderr, PROG ": --pair-far (%g m) must exceed --pair-radius (%g m)\n", o->pair_far, o->pair_r);
        return -1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, ds_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->eye_mask = 3;
    o->every = 1;
    o->unl_every = DS_DEFAULT_UNLABELLED_EVERY;
    o->max_windows = DS_DEFAULT_MAX_WINDOWS;
    o->pair_r = DS_DEFAULT_PAIR_RADIUS_M;
    o->pair_far = DS_DEFAULT_PAIR_FAR_M;
    o->pair_dt = DS_DEFAULT_PAIR_MIN_DT_S;
    for (int i = 1; i < argc; i++)
        if (parse_arg(argc, argv, &i, o)) return -1;
    return check_opts(o);
}

int main(int argc, char **argv)
{
    static ds_opts_t o;
    if (parse_args(argc, argv, &o)) return 2;
    if (o.feat_rbf[0]) return ds_features_rbf(o.feat_rbf[0], o.feat_rbf[1], o.feat_rbf[2], o.out);
    if (o.feat_conv[0]) return ds_features_conv(o.feat_conv[0], o.feat_conv[1], o.out);
    return ds_windows_run(&o);
}
