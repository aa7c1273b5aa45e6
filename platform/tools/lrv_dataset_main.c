/* lrv_dataset_main.c - lrv-dataset: training windows from lrv logs, exactly
 * as the robot sees them online.
 *
 * For every 512x384 stereo pair of each log (per eye, every Nth frame): the
 * stereo supervisor (sup_step); if the frame is supervised, the long-range
 * pyramid of the eye's left image on the fitted plane 0 (pyr_step); then
 * sup_label_windows on every pyramid window's image rectangle.  Written:
 * every window with a label, and a deterministic subsample of the windows
 * without one (a hash of log name, frame, eye, row and column, so the choice
 * does not depend on the order or the set of logs).  Labels come from the
 * supervisor only: ground-truth records are never decoded.  Poses are the
 * log's measured poses (LRV_REC_POSE .measured), never the truth.
 *
 * Output: NumPy .npy files (format 1.0, little-endian, C order; the header
 * is always 128 bytes, so it can be rewritten in place with the final row
 * count) and DIR/meta.json describing them.  See usage() for the files.
 *
 * Second mode, --features-rbf: the 100 RBF features of every 10x10 patch of
 * a patch file, by k_rbf_u8 itself, so the features that train W0 are the
 * robot's own (scripts/train_weights.py calls it).  Third mode,
 * --features-conv: the same for the convolutional extractor, k_convfeat_s16
 * on every 3x12x25 window with quantised weights from a binary file
 * (scripts/train_conv.py calls it). */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "k_convfeat_s16.h"
#include "k_rbf_u8.h"
#include "log/lrv_log.h"
#include "pyramid.h"
#include "sup.h"
#include "eval/lrv_quadtree.h"
#include "eval/lrv_rig.h"
#include "timing/lrv_timing.h"

#define W 512
#define H 384
#define PROG "lrv-dataset"
#define MAX_LOGS 4096
#define NPY_HEADER_BYTES 128
#define RBF_ROW0 1          /* central 10x10 patch of the 12x25 window: rows 1..10, */
#define RBF_COL0 7          /* columns 7..16 (window-relative) */
#define DEFAULT_UNLABELLED_EVERY 8
#define DEFAULT_MAX_WINDOWS 1000000L
#define DEFAULT_PAIR_RADIUS_M 0.5
#define DEFAULT_PAIR_FAR_M 5.0
#define DEFAULT_PAIR_MIN_DT_S 1.0
#define QT_DEPTH 24            /* quad-tree depth limit and leaf size for --pairs */
#define QT_LEAF 16
#define PAIR_RULE \
    "world point of a window = measured pose (LRV_REC_POSE .measured, the pose of its frame) applied to " \
    "centre_m: w = pos + Rz(yaw) Ry(pitch) Rx(roll) c, x east, y north; ground truth never read. Windows " \
    "of frames without a pose take no part. All windows enter a quad-tree over world (x, y). Co-located " \
    "(similar 1): world points at most pair_radius_m apart (2-D), the same log (each log is its own " \
    "world), different frame-eyes whose stereo times are at least pair_min_dt_s apart (so the left and " \
    "right views of one instant never pair); of all such i < j, the pairs (option) with the smallest " \
    "splitmix64(min(key) << 32 | max(key)), key = FNV-1a of log name, frame, eye, row, col, so the choice " \
    "does not depend on the order or set of the logs. Non-co-located (similar 0): as many, drawn by " \
    "splitmix64 of the draw number (first window uniform over all rows, second uniform over its log's " \
    "rows), same log and frame rules, world points more than pair_far_m apart, repeats dropped, at most " \
    "200 draws per pair wanted."
#define CONV_MAGIC "LRVCONV1"
#define CONV_BIN_BYTES (8 + 4 + 4 + K_CONVFEAT_MAPS1 * K_CONVFEAT_K1_H * K_CONVFEAT_K1_W + 4 * K_CONVFEAT_MAPS1 \
                        + K_CONVFEAT_KERNELS2 * K_CONVFEAT_K2_H * K_CONVFEAT_K2_W + 4 * K_CONVFEAT_FEATURES)

static void usage(FILE *f)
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
            "  --quiet                no per-log progress lines\n"
            "  -h, --help             this text\n"
            "\n"
            "Files in DIR (N windows, F frame-eyes processed; all little-endian, C order):\n"
            "  yuv_q10.npy      int16 (N,3,12,25)  the window: pyr_row_yuv planes Y (contrast-\n"
            "                   normalised), U, V, Q5.10, columns 4j..4j+24 of its row\n"
            "  rbf_u8.npy       uint8 (N,3,10,10)  the RBF extractor's input: the window's rows\n"
            "                   1..10, columns 7..16 as u8: Y = clamp(round(q / 8), 0, 255)\n"
            "                   (round(Y' * 128), ties away from zero), U, V = clamp(q / 4 + 128)\n"
            "  label.npy        uint8 (N,)         0 none, 1 super-ground, 2 ground, 3 footline,\n"
            "                   4 obstacle, 5 super-obstacle (sup_class_t)\n"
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
            "\n"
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
            "\n"
            "--features-rbf: CENTRES.npy uint8 (100,300) or (100,3,10,10), BETA.npy uint32\n"
            "(100,) Q0.32, PATCHES.npy uint8 (N,3,10,10) or (N,300) -> FEAT.npy int16 (N,100)\n"
            "Q1.14, computed by k_rbf_u8 (kernels/k_rbf_u8.h) on each patch.\n"
            "\n"
            "--features-conv: WINDOWS.npy int16 (N,3,12,25) Q5.10 (yuv_q10.npy) -> FEAT.npy int16\n"
            "(N,100) Q1.14, computed by k_convfeat_s16 (kernels/k_convfeat_s16.h) with row_w = 25\n"
            "on each window.  WEIGHTS.bin is k_convfeat_weights_t in exactly %d bytes, all\n"
            "little-endian, no padding, in this order:\n"
            "  char[8]   magic \"" CONV_MAGIC "\"\n"
            "  int32     w1_frac (4..15)\n"
            "  int32     w2_frac (0..15)\n"
            "  int8      w1[20][7][6]      layer-1 kernels, map-major, real * 2^w1_frac\n"
            "  int32     b1[20]            real * 2^(10 + w1_frac)\n"
            "  int8      w2[369][6][5]     layer-2 kernels in k_convfeat_table order, real * 2^w2_frac\n"
            "  int32     b2[100]           real * 2^(14 + w2_frac)\n",
            DEFAULT_MAX_WINDOWS, DEFAULT_UNLABELLED_EVERY, DEFAULT_PAIR_RADIUS_M, DEFAULT_PAIR_FAR_M,
            DEFAULT_PAIR_MIN_DT_S, CONV_BIN_BYTES);
}

/* ---- .npy writer ---------------------------------------------------------- */

typedef struct {
    FILE *f;
    char path[4096];
    const char *descr;          /* '<i2', '|u1', ... */
    int ndim_tail;              /* shape = (n, tail...) */
    int tail[3];
    size_t item_bytes;          /* bytes of one row */
    long n;
} npy_t;

static int npy_header(npy_t *a, char hdr[NPY_HEADER_BYTES])
{
    char dict[NPY_HEADER_BYTES];
    char shape[96];
    int k = snprintf(shape, sizeof shape, "(%ld,", a->n);
    for (int i = 0; i < a->ndim_tail; i++)
        k += snprintf(shape + k, sizeof shape - (size_t)k, "%s%d", i ? ", " : " ", a->tail[i]);
    if (a->ndim_tail > 0) shape[k++] = ')', shape[k] = 0;
    else snprintf(shape + k, sizeof shape - (size_t)k, ")");
    const int len = snprintf(dict, sizeof dict, "{'descr': '%s', 'fortran_order': False, 'shape': %s, }",
                             a->descr, shape);
    const int body = NPY_HEADER_BYTES - 10;   /* magic 6, version 2, header length 2 */
    if (len < 0 || len + 1 > body) return -1;
    memcpy(hdr, "\x93NUMPY\x01\x00", 8);
    hdr[8] = (char)(body & 0xff);
    hdr[9] = (char)(body >> 8);
    memset(hdr + 10, ' ', (size_t)body);
    memcpy(hdr + 10, dict, (size_t)len);
    hdr[NPY_HEADER_BYTES - 1] = '\n';
    return 0;
}

static int npy_open(npy_t *a, const char *dir, const char *name, const char *descr, size_t elem, int nt, int t0,
                    int t1, int t2)
{
    memset(a, 0, sizeof *a);
    snprintf(a->path, sizeof a->path, "%s/%s", dir, name);
    a->descr = descr;
    a->ndim_tail = nt;
    a->tail[0] = t0; a->tail[1] = t1; a->tail[2] = t2;
    a->item_bytes = elem;
    for (int i = 0; i < nt; i++) a->item_bytes *= (size_t)a->tail[i];
    a->f = fopen(a->path, "wb");
    if (!a->f) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", a->path, strerror(errno));
        return -1;
    }
    char hdr[NPY_HEADER_BYTES];
    if (npy_header(a, hdr) || fwrite(hdr, 1, sizeof hdr, a->f) != sizeof hdr) {
        fprintf(stderr, PROG ": cannot write %s\n", a->path);
        return -1;
    }
    return 0;
}

static int npy_row(npy_t *a, const void *row)
{
    if (fwrite(row, 1, a->item_bytes, a->f) != a->item_bytes) {
        fprintf(stderr, PROG ": cannot write %s: %s\n", a->path, strerror(errno));
        return -1;
    }
    a->n++;
    return 0;
}

/* Rewrites the header with the final row count and closes. */
static int npy_close(npy_t *a)
{
    char hdr[NPY_HEADER_BYTES];
    int bad = !a->f;
    if (!bad) {
        bad = npy_header(a, hdr) || fseek(a->f, 0, SEEK_SET) || fwrite(hdr, 1, sizeof hdr, a->f) != sizeof hdr;
        bad |= fclose(a->f) != 0;
        a->f = NULL;
    }
    if (bad) fprintf(stderr, PROG ": cannot finish %s\n", a->path);
    return bad ? -1 : 0;
}

/* Little-endian encoders (the files are '<' whatever the host). */
static void put_u16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)v; p[1] = (uint8_t)(v >> 8); }
static void put_u32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (uint8_t)(v >> (8 * i));
}
static void put_u64(uint8_t *p, uint64_t v)
{
    for (int i = 0; i < 8; i++) p[i] = (uint8_t)(v >> (8 * i));
}
static void put_f32(uint8_t *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_u32(p, u);
}
static void put_f64(uint8_t *p, double d)
{
    uint64_t u;
    memcpy(&u, &d, 8);
    put_u64(p, u);
}

/* ---- .npy reader (what this program and numpy.save write) ----------------- */

typedef struct {
    char descr[16];
    int ndim;
    long shape[4];
    long count;                 /* product of shape */
    uint8_t *data;              /* malloc'd */
} npy_in_t;

static int npy_read(const char *path, npy_in_t *a)
{
    memset(a, 0, sizeof *a);
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, PROG ": cannot open %s: %s\n", path, strerror(errno));
        return -1;
    }
    uint8_t pre[12];
    char *hdr = NULL;
    int rc = -1;
    size_t hlen;
    if (fread(pre, 1, 10, f) != 10 || memcmp(pre, "\x93NUMPY", 6)) {
        fprintf(stderr, PROG ": %s: not a .npy file\n", path);
        goto out;
    }
    if (pre[6] == 1) hlen = (size_t)pre[8] | ((size_t)pre[9] << 8);
    else if (pre[6] == 2 || pre[6] == 3) {
        if (fread(pre + 10, 1, 2, f) != 2) goto trunc;
        hlen = (size_t)pre[8] | ((size_t)pre[9] << 8) | ((size_t)pre[10] << 16) | ((size_t)pre[11] << 24);
        if (hlen > 1u << 20) goto bad;
    } else {
        fprintf(stderr, PROG ": %s: .npy version %d.%d is not supported\n", path, pre[6], pre[7]);
        goto out;
    }
    hdr = malloc(hlen + 1);
    if (!hdr) goto nomem;
    if (fread(hdr, 1, hlen, f) != hlen) goto trunc;
    hdr[hlen] = 0;
    const char *d = strstr(hdr, "'descr':");
    const char *fo = strstr(hdr, "'fortran_order':");
    const char *sh = strstr(hdr, "'shape':");
    if (!d || !fo || !sh) goto bad;
    d = strchr(d + 8, '\'');
    if (!d) goto bad;
    const char *e = strchr(d + 1, '\'');
    if (!e || e - d - 1 >= (long)sizeof a->descr) goto bad;
    memcpy(a->descr, d + 1, (size_t)(e - d - 1));
    fo += 16;
    while (*fo == ' ') fo++;
    if (strncmp(fo, "False", 5)) {
        fprintf(stderr, PROG ": %s: Fortran order is not supported\n", path);
        goto out;
    }
    sh = strchr(sh, '(');
    if (!sh) goto bad;
    sh++;
    a->count = 1;
    for (;;) {
        while (*sh == ' ' || *sh == ',') sh++;
        if (*sh == ')') break;
        char *end;
        long v = strtol(sh, &end, 10);
        if (end == sh || v < 0 || a->ndim >= 4) goto bad;
        a->shape[a->ndim++] = v;
        if (v > 0 && a->count > (1L << 40) / v) goto bad;
        a->count *= v;
        sh = end;
    }
    size_t elem;
    if (!strcmp(a->descr, "|u1") || !strcmp(a->descr, "<u1") || !strcmp(a->descr, "u1")) elem = 1;
    else if (!strcmp(a->descr, "<u4")) elem = 4;
    else if (!strcmp(a->descr, "<i2")) elem = 2;
    else {
        fprintf(stderr, PROG ": %s: dtype '%s' is not supported here (uint8, little-endian int16 or uint32)\n", path,
                a->descr);
        goto out;
    }
    a->data = malloc((size_t)a->count * elem + 1);
    if (!a->data) goto nomem;
    if (fread(a->data, elem, (size_t)a->count, f) != (size_t)a->count) goto trunc;
    rc = 0;
    goto out;
trunc:
    fprintf(stderr, PROG ": %s: truncated\n", path);
    goto out;
bad:
    fprintf(stderr, PROG ": %s: malformed .npy header\n", path);
    goto out;
nomem:
    fprintf(stderr, PROG ": %s: out of memory\n", path);
out:
    free(hdr);
    fclose(f);
    if (rc) {
        free(a->data);
        a->data = NULL;
    }
    return rc;
}

static int features_rbf(const char *cpath, const char *bpath, const char *ppath, const char *opath)
{
    static k_rbf_model_t model;
    static uint8_t centres[K_RBF_CENTRES][K_RBF_DIM];
    k_ctx_t kctx;
    uint32_t beta[K_RBF_CENTRES];
    npy_in_t c, b, p;
    int rc = 1;
    if (npy_read(cpath, &c)) return 1;
    if (npy_read(bpath, &b)) { free(c.data); return 1; }
    if (npy_read(ppath, &p)) { free(c.data); free(b.data); return 1; }
    if (c.descr[1] != 'u' || c.descr[2] != '1' || c.shape[0] != K_RBF_CENTRES || c.count != K_RBF_CENTRES * K_RBF_DIM) {
        fprintf(stderr, PROG ": %s: centres must be uint8 (100, 300) or (100, 3, 10, 10)\n", cpath);
        goto out;
    }
    if (strcmp(b.descr, "<u4") || b.ndim != 1 || b.shape[0] != K_RBF_CENTRES) {
        fprintf(stderr, PROG ": %s: beta must be uint32 (100,) Q0.32\n", bpath);
        goto out;
    }
    if (p.descr[1] != 'u' || p.descr[2] != '1' || p.ndim < 1 || (p.shape[0] && p.count / p.shape[0] != K_RBF_DIM)) {
        fprintf(stderr, PROG ": %s: patches must be uint8 (N, 3, 10, 10) or (N, 300)\n", ppath);
        goto out;
    }
    memcpy(centres, c.data, sizeof centres);
    for (int j = 0; j < K_RBF_CENTRES; j++) {
        const uint8_t *q = b.data + 4 * j;
        beta[j] = (uint32_t)q[0] | (uint32_t)q[1] << 8 | (uint32_t)q[2] << 16 | (uint32_t)q[3] << 24;
    }
    if (k_rbf_model_init((const uint8_t(*)[K_RBF_DIM])centres, beta, &model) != LRV_OK) {
        fprintf(stderr, PROG ": k_rbf_model_init failed\n");
        goto out;
    }
    if (k_ctx_init(&kctx, NULL, 0) != LRV_OK) goto out;
    npy_t o;
    char dir[4096];   /* npy_open wants a directory and a name */
    const char *slash = strrchr(opath, '/');
    if (slash) snprintf(dir, sizeof dir, "%.*s", (int)(slash - opath), opath);
    else snprintf(dir, sizeof dir, ".");
    if (npy_open(&o, dir, slash ? slash + 1 : opath, "<i2", 2, 1, K_RBF_CENTRES, 0, 0)) goto out;
    for (long i = 0; i < p.shape[0]; i++) {
        const uint8_t *x = p.data + (size_t)i * K_RBF_DIM;
        int16_t feat[K_RBF_CENTRES];
        uint8_t row[2 * K_RBF_CENTRES];
        /* One patch is a 10x10 image of three planes, stride 10. */
        const k_rbf_planes_t img = { x, x + 100, x + 200, K_RBF_WIN };
        lrv_status_t st = k_rbf_u8(&kctx, &model, (k_dims_t){ K_RBF_WIN, K_RBF_WIN }, &img, (k_rbf_window_t){ 0, 0 },
                                   feat);
        if (st != LRV_OK) {
            fprintf(stderr, PROG ": k_rbf_u8 failed on patch %ld: %s\n", i, lrv_status_str(st));
            npy_close(&o);
            goto out;
        }
        for (int j = 0; j < K_RBF_CENTRES; j++) put_u16(row + 2 * j, (uint16_t)feat[j]);
        if (npy_row(&o, row)) { npy_close(&o); goto out; }
    }
    if (npy_close(&o)) goto out;
    rc = 0;
out:
    free(c.data);
    free(b.data);
    free(p.data);
    return rc;
}

static int32_t get_s32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24);
}

/* Reads WEIGHTS.bin (layout in usage()) into w; 0 on success. */
static int conv_weights_read(const char *path, k_convfeat_weights_t *w)
{
    static uint8_t buf[CONV_BIN_BYTES + 1];
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, PROG ": cannot open %s: %s\n", path, strerror(errno));
        return -1;
    }
    const size_t got = fread(buf, 1, sizeof buf, f);
    fclose(f);
    if (got != CONV_BIN_BYTES || memcmp(buf, CONV_MAGIC, 8)) {
        fprintf(stderr, PROG ": %s: not a conv weights file (%zu bytes, want %d starting \"" CONV_MAGIC "\")\n",
                path, got, CONV_BIN_BYTES);
        return -1;
    }
    const uint8_t *p = buf + 8;
    memset(w, 0, sizeof *w);
    w->w1_frac = (int)get_s32(p);
    w->w2_frac = (int)get_s32(p + 4);
    p += 8;
    memcpy(w->w1, p, sizeof w->w1);   /* int8: no byte order */
    p += sizeof w->w1;
    for (int m = 0; m < K_CONVFEAT_MAPS1; m++, p += 4) w->b1[m] = get_s32(p);
    memcpy(w->w2, p, sizeof w->w2);
    p += sizeof w->w2;
    for (int o = 0; o < K_CONVFEAT_FEATURES; o++, p += 4) w->b2[o] = get_s32(p);
    return 0;
}

static int features_conv(const char *wpath, const char *xpath, const char *opath)
{
    static k_convfeat_weights_t wt;
    static int16_t win[K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * K_CONVFEAT_WIN_W];
    static int16_t scratch[K_CONVFEAT_S16_BUFFER_SIZE(K_CONVFEAT_WIN_W) / sizeof(int16_t)];
    const long per = K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * K_CONVFEAT_WIN_W;
    k_ctx_t kctx;
    npy_in_t x;
    int rc = 1;
    if (conv_weights_read(wpath, &wt)) return 1;
    if (k_ctx_init(&kctx, scratch, sizeof scratch) != LRV_OK) return 1;
    if (npy_read(xpath, &x)) return 1;
    if (strcmp(x.descr, "<i2") || x.ndim != 4 || x.shape[1] != K_CONVFEAT_IN_C || x.shape[2] != K_CONVFEAT_IN_H ||
        x.shape[3] != K_CONVFEAT_WIN_W) {
        fprintf(stderr, PROG ": %s: windows must be int16 (N, 3, 12, 25) Q5.10\n", xpath);
        goto out;
    }
    npy_t o;
    char dir[4096];   /* npy_open wants a directory and a name */
    const char *slash = strrchr(opath, '/');
    if (slash) snprintf(dir, sizeof dir, "%.*s", (int)(slash - opath), opath);
    else snprintf(dir, sizeof dir, ".");
    if (npy_open(&o, dir, slash ? slash + 1 : opath, "<i2", 2, 1, K_CONVFEAT_FEATURES, 0, 0)) goto out;
    for (long i = 0; i < x.shape[0]; i++) {
        const uint8_t *q = x.data + (size_t)i * (size_t)per * 2;
        int16_t feat[K_CONVFEAT_FEATURES];
        uint8_t row[2 * K_CONVFEAT_FEATURES];
        int32_t n_out = 0;
        for (long k = 0; k < per; k++) win[k] = (int16_t)(uint16_t)((unsigned)q[2 * k] | (unsigned)q[2 * k + 1] << 8);
        /* One window is a pyramid row of width 25: one feature vector. */
        lrv_status_t st = k_convfeat_s16(&kctx, &wt, (k_dims_t){ K_CONVFEAT_WIN_W, K_CONVFEAT_IN_H }, win, feat, &n_out);
        if (st != LRV_OK || n_out != 1) {
            fprintf(stderr, PROG ": k_convfeat_s16 failed on window %ld: %s\n", i, lrv_status_str(st));
            npy_close(&o);
            goto out;
        }
        for (int j = 0; j < K_CONVFEAT_FEATURES; j++) put_u16(row + 2 * j, (uint16_t)feat[j]);
        if (npy_row(&o, row)) { npy_close(&o); goto out; }
    }
    if (npy_close(&o)) goto out;
    rc = 0;
out:
    free(x.data);
    return rc;
}

/* ---- options -------------------------------------------------------------- */

typedef struct {
    const char *logs[MAX_LOGS];
    int n_logs;
    const char *out;
    int eye_mask, every, unl_every, quiet;
    long max_windows;
    long pairs;                 /* --pairs N: at most N co-located and N non-co-located pairs; 0 off */
    double pair_r, pair_far, pair_dt;
    const char *feat_rbf[3];    /* --features-rbf C B P */
    const char *feat_conv[2];   /* --features-conv W X */
} opts_t;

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

static int parse_args(int argc, char **argv, opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->eye_mask = 3;
    o->every = 1;
    o->unl_every = DEFAULT_UNLABELLED_EVERY;
    o->max_windows = DEFAULT_MAX_WINDOWS;
    o->pair_r = DEFAULT_PAIR_RADIUS_M;
    o->pair_far = DEFAULT_PAIR_FAR_M;
    o->pair_dt = DEFAULT_PAIR_MIN_DT_S;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        long n;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); exit(0); }
        else if (!strcmp(a, "--quiet")) o->quiet = 1;
        else if (!strcmp(a, "--features-rbf")) {
            if (i + 3 >= argc) {
                fprintf(stderr, PROG ": --features-rbf needs CENTRES.npy BETA.npy PATCHES.npy\n");
                return -1;
            }
            for (int k = 0; k < 3; k++) o->feat_rbf[k] = argv[++i];
        } else if (!strcmp(a, "--features-conv")) {
            if (i + 2 >= argc) {
                fprintf(stderr, PROG ": --features-conv needs WEIGHTS.bin WINDOWS.npy\n");
                return -1;
            }
            for (int k = 0; k < 2; k++) o->feat_conv[k] = argv[++i];
        } else if (!strcmp(a, "--pairs") || !strcmp(a, "--pair-radius") || !strcmp(a, "--pair-far") ||
                   !strcmp(a, "--pair-min-dt")) {
            if (!v) { fprintf(stderr, PROG ": %s needs a value\n", a); return -1; }
            i++;
            double d;
            if (!strcmp(a, "--pairs")) {
                if (parse_long(v, 0, 100000000, &n)) {
                    fprintf(stderr, PROG ": --pairs needs an integer in 0..100000000, not '%s'\n", v);
                    return -1;
                }
                o->pairs = n;
            } else if (parse_double(v, 0.0, 1e6, &d) || (strcmp(a, "--pair-min-dt") && !(d > 0.0))) {
                fprintf(stderr, PROG ": %s needs a %s number, not '%s'\n", a,
                        strcmp(a, "--pair-min-dt") ? "positive" : "non-negative", v);
                return -1;
            } else if (!strcmp(a, "--pair-radius")) o->pair_r = d;
            else if (!strcmp(a, "--pair-far")) o->pair_far = d;
            else o->pair_dt = d;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--eye") || !strcmp(a, "--every") || !strcmp(a, "--max-windows") ||
                   !strcmp(a, "--unlabelled-every")) {
            if (!v) { fprintf(stderr, PROG ": %s needs a value\n", a); return -1; }
            i++;
            if (!strcmp(a, "-o")) o->out = v;
            else if (!strcmp(a, "--eye")) {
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
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, PROG ": unknown option '%s' (see --help)\n", a);
            return -1;
        } else if (o->n_logs < MAX_LOGS) o->logs[o->n_logs++] = a;
        else { fprintf(stderr, PROG ": at most %d logs\n", MAX_LOGS); return -1; }
    }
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

/* ---- extraction ----------------------------------------------------------- */

enum { F_YUV, F_RBF, F_LABEL, F_P, F_GFOC, F_ROWCOL, F_FLAGS, F_GROUND, F_CENTRE, F_QUAD, F_FINDEX,
       F_FID, F_FT, F_FPOSE, F_FPLANE, F_COUNT };

typedef struct {
    const char *name, *descr, *what;
    size_t elem;
    int nt, t0, t1, t2;
} file_spec_t;

static const file_spec_t g_spec[F_COUNT] = {
    { "yuv_q10.npy", "<i2", "window, Y U V Q5.10 (pyr_row_yuv, columns 4j..4j+24)", 2, 3, 3, 12, 25 },
    { "rbf_u8.npy", "|u1", "RBF input: rows 1..10, cols 7..16; Y=clamp(round(q/8)), U,V=clamp(q/4+128)", 1, 3, 3, 10, 10 },
    { "label.npy", "|u1", "0 none, 1 super-ground, 2 ground, 3 footline, 4 obstacle, 5 super-obstacle", 1, 0, 0, 0, 0 },
    { "p_q15.npy", "<u2", "label probability vector, Q15, classes 1..5", 2, 1, 5, 0, 0 },
    { "gfoc_q15.npy", "<u2", "G, F, O, stereo cover of the window, Q15", 2, 1, 4, 0, 0 },
    { "rowcol.npy", "<i2", "pyramid row (band 0 near..6 far), window index j", 2, 1, 2, 0, 0 },
    { "win_flags.npy", "|u1", "PYR_WIN_* flags", 1, 0, 0, 0, 0 },
    { "ground_m.npy", "<f4", "footline ground point, body frame, m", 4, 1, 3, 0, 0 },
    { "centre_m.npy", "<f4", "window-centre ground point, body frame, m", 4, 1, 3, 0, 0 },
    { "quad_px.npy", "<f4", "image quadrilateral TL, TR, BR, BL (x, y; pixel-edge) in its eye's left image", 4, 2, 4, 2, 0 },
    { "frame_index.npy", "<i4", "row of the frame_* arrays", 4, 0, 0, 0, 0 },
    { "frame_id.npy", "<i4", "log index, frame, eye (0 left 1 right), supervised, windows written", 4, 1, 5, 0, 0 },
    { "frame_t_ns.npy", "<i8", "stereo record t_ns, t_ns of the measured pose used (-1 none)", 8, 1, 2, 0, 0 },
    { "frame_pose.npy", "<f8", "measured pose: pos[3] m, att[3] rad, vel[3] m/s, rate[3] rad/s (NaN: none)", 8, 1, 12, 0, 0 },
    { "frame_plane.npy", "<f4", "fitted plane 0, body frame: n[3], d (m); zeros if not supervised", 4, 1, 4, 0, 0 },
};

static npy_t g_out[F_COUNT];
static sup_state_t g_sup[2];
static pyr_state_t g_pyr;
static sup_rect_t g_rect[PYR_MAX_WINDOWS];
static sup_label_t g_lab[PYR_MAX_WINDOWS];

typedef struct {
    long frames_seen, frame_eyes, supervised, pyr_failed, windows, labelled, unlabelled_kept, unlabelled_total,
        off_image, bad_records;
    long cls[SUP_CLASSES + 1];
    long band_cls[PYR_ROWS][SUP_CLASSES + 1];
} counts_t;

typedef struct {
    int have;
    uint64_t t_ns;
    lrv_pose_state_t m;
} pose_cache_t;

static uint32_t fnv1a(uint32_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 16777619u;
    }
    return h;
}

/* Keep 1 in `every` unlabelled windows; the hash sees only what names the
 * window, so the same window is kept whatever else is in the run. */
static int keep_unlabelled(int every, uint32_t name_hash, uint32_t frame, int eye, int row, int col)
{
    if (every <= 0) return 0;
    uint8_t k[9];
    put_u32(k, frame);
    k[4] = (uint8_t)eye;
    k[5] = (uint8_t)row;
    put_u16(k + 6, (uint16_t)col);
    k[8] = 0x5a;
    uint32_t h = fnv1a(name_hash, k, sizeof k);
    h ^= h >> 16;            /* FNV's low bits are weak: fold */
    h *= 0x7feb352du;
    h ^= h >> 15;
    return h % (uint32_t)every == 0;
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}


static uint8_t u8_of_y_q5_10(int16_t q)
{
    /* round(q / 8), ties away from zero; q <= 0 rounds to <= 0 and clamps to 0 */
    if (q <= 0) return 0;
    int v = (q + 4) >> 3;
    return (uint8_t)(v > 255 ? 255 : v);
}

static uint8_t u8_of_uv_q5_10(int16_t q)
{
    int v = q / 4 + 128;     /* q = (u - 128) * 4 exactly, so the division is exact */
    return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
}

static int write_window(const pyr_window_t *w, const int16_t *row_yuv, int row_w, const sup_label_t *lb,
                        int32_t frame_index)
{
    uint8_t buf[3 * 12 * 25 * 2];
    uint8_t rbf[K_RBF_DIM];
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < PYR_ROW_H; r++) {
            const int16_t *src = &row_yuv[(size_t)(c * PYR_ROW_H + r) * (size_t)row_w + (size_t)(PYR_WIN_STEP * w->col)];
            for (int x = 0; x < PYR_WIN_W; x++) put_u16(&buf[2 * ((c * PYR_ROW_H + r) * PYR_WIN_W + x)], (uint16_t)src[x]);
            if (r >= RBF_ROW0 && r < RBF_ROW0 + K_RBF_WIN)
                for (int x = 0; x < K_RBF_WIN; x++)
                    rbf[c * 100 + (r - RBF_ROW0) * 10 + x] = c ? u8_of_uv_q5_10(src[RBF_COL0 + x]) : u8_of_y_q5_10(src[RBF_COL0 + x]);
        }
    if (npy_row(&g_out[F_YUV], buf) || npy_row(&g_out[F_RBF], rbf)) return -1;
    uint8_t b[32];
    b[0] = lb->cls;
    if (npy_row(&g_out[F_LABEL], b)) return -1;
    for (int c = 0; c < SUP_CLASSES; c++) put_u16(b + 2 * c, lb->cls != SUP_NONE ? lb->p_uq1_15[c] : 0);
    if (npy_row(&g_out[F_P], b)) return -1;
    put_u16(b, lb->g_uq1_15); put_u16(b + 2, lb->f_uq1_15); put_u16(b + 4, lb->o_uq1_15); put_u16(b + 6, lb->cover_uq1_15);
    if (npy_row(&g_out[F_GFOC], b)) return -1;
    put_u16(b, (uint16_t)w->row); put_u16(b + 2, (uint16_t)w->col);
    if (npy_row(&g_out[F_ROWCOL], b)) return -1;
    b[0] = w->flags;
    if (npy_row(&g_out[F_FLAGS], b)) return -1;
    for (int k = 0; k < 3; k++) put_f32(b + 4 * k, w->ground[k]);
    if (npy_row(&g_out[F_GROUND], b)) return -1;
    for (int k = 0; k < 3; k++) put_f32(b + 4 * k, w->centre[k]);
    if (npy_row(&g_out[F_CENTRE], b)) return -1;
    for (int k = 0; k < 8; k++) put_f32(b + 4 * k, w->quad[k / 2][k % 2]);
    if (npy_row(&g_out[F_QUAD], b)) return -1;
    put_u32(b, (uint32_t)frame_index);
    return npy_row(&g_out[F_FINDEX], b);
}

static int write_frame(int log_index, uint32_t frame, int eye, int supervised, int n_written, uint64_t t_ns,
                       const pose_cache_t *pc, const k_plane_t *pl)
{
    uint8_t b[96];
    put_u32(b, (uint32_t)log_index); put_u32(b + 4, frame); put_u32(b + 8, (uint32_t)eye);
    put_u32(b + 12, (uint32_t)supervised); put_u32(b + 16, (uint32_t)n_written);
    if (npy_row(&g_out[F_FID], b)) return -1;
    put_u64(b, t_ns);
    put_u64(b + 8, pc->have ? pc->t_ns : (uint64_t)INT64_C(-1));
    if (npy_row(&g_out[F_FT], b)) return -1;
    const double *s[4] = { pc->m.pos, pc->m.att, pc->m.vel, pc->m.rate };
    for (int k = 0; k < 12; k++) put_f64(b + 8 * k, pc->have ? s[k / 3][k % 3] : (double)NAN);
    if (npy_row(&g_out[F_FPOSE], b)) return -1;
    for (int k = 0; k < 3; k++) put_f32(b + 4 * k, pl ? pl->n[k] : 0.0f);
    put_f32(b + 12, pl ? pl->d : 0.0f);
    return npy_row(&g_out[F_FPLANE], b);
}

/* ---- co-located pairs (--pairs) ------------------------------------------ */

/* One written window, for pairing: row i of the window arrays is g_pw[i]. */
typedef struct {
    double x, y;                /* world x east, y north (m) of centre_m under the measured pose */
    int64_t t_ns;               /* the frame's stereo record time */
    int32_t fidx;               /* frame-eye row */
    int32_t log;                /* log index: a log is one world, whose frame is its own */
    uint32_t key;               /* hash of log name, frame, eye, row, col: names the window */
    int valid;                  /* the frame had a measured pose */
} pair_win_t;

static pair_win_t *g_pw;
static size_t g_n_pw, g_cap_pw;

typedef struct {
    long valid, candidates, similar, dissimilar, dissimilar_tries;
} pair_counts_t;

static pair_counts_t g_pairct;
static long g_log_lo[MAX_LOGS], g_log_hi[MAX_LOGS];   /* log li's windows are rows [lo, hi) */

/* Body point b (x forward, y left, z up) to world (x east, y north) under
 * pose pos, att = roll, pitch, yaw (Z-Y-X, yaw counter-clockwise from east):
 * w = pos + Rz(yaw) Ry(pitch) Rx(roll) b. */
static void body_to_world(const lrv_pose_state_t *m, const float b[3], double *wx, double *wy)
{
    const double cr = cos(m->att[0]), sr = sin(m->att[0]), cp = cos(m->att[1]), sp = sin(m->att[1]);
    const double cy = cos(m->att[2]), sy = sin(m->att[2]);
    const double bx = b[0], by = b[1], bz = b[2];
    *wx = m->pos[0] + cy * cp * bx + (cy * sp * sr - sy * cr) * by + (cy * sp * cr + sy * sr) * bz;
    *wy = m->pos[1] + sy * cp * bx + (sy * sp * sr + cy * cr) * by + (sy * sp * cr - cy * sr) * bz;
}

static uint32_t window_key(uint32_t name_hash, uint32_t frame, int eye, int row, int col)
{
    uint8_t k[9];
    put_u32(k, frame);
    k[4] = (uint8_t)eye;
    k[5] = (uint8_t)row;
    put_u16(k + 6, (uint16_t)col);
    k[8] = 0xc3;
    return fnv1a(name_hash, k, sizeof k);
}

static int pair_add_window(const pyr_window_t *w, const pose_cache_t *pc, uint64_t t_ns, int32_t fidx, int li,
                           uint32_t name_hash, uint32_t frame, int eye)
{
    if (g_n_pw == g_cap_pw) {
        const size_t c = g_cap_pw ? 2 * g_cap_pw : 65536;
        pair_win_t *q = realloc(g_pw, c * sizeof *q);
        if (!q) { fprintf(stderr, PROG ": out of memory (--pairs)\n"); return -1; }
        g_pw = q;
        g_cap_pw = c;
    }
    pair_win_t *p = &g_pw[g_n_pw++];
    memset(p, 0, sizeof *p);
    p->t_ns = (int64_t)t_ns;
    p->fidx = fidx;
    p->log = li;
    p->key = window_key(name_hash, frame, eye, w->row, w->col);
    p->valid = pc->have && isfinite(w->centre[0]) && isfinite(w->centre[1]) && isfinite(w->centre[2]);
    if (p->valid) {
        body_to_world(&pc->m, w->centre, &p->x, &p->y);
        p->valid = isfinite(p->x) && isfinite(p->y);
    }
    return 0;
}

/* splitmix64 finaliser */
static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

typedef struct {
    uint64_t score;
    int32_t i, j;
} pair_t;

static int pair_less(const pair_t *a, const pair_t *b)
{
    if (a->score != b->score) return a->score < b->score;
    if (a->i != b->i) return a->i < b->i;
    return a->j < b->j;
}

static int cmp_pair_ij(const void *pa, const void *pb)
{
    const pair_t *a = pa, *b = pb;
    if (a->i != b->i) return a->i < b->i ? -1 : 1;
    return (a->j > b->j) - (a->j < b->j);
}

/* Max-heap of the n smallest pairs seen (by pair_less). */
static void heap_offer(pair_t *h, long *n, long cap, const pair_t *c)
{
    long k;
    if (*n < cap) {
        k = (*n)++;
        while (k > 0 && pair_less(&h[(k - 1) / 2], c)) { h[k] = h[(k - 1) / 2]; k = (k - 1) / 2; }
        h[k] = *c;
        return;
    }
    if (!pair_less(c, &h[0])) return;
    k = 0;
    for (;;) {
        long m = 2 * k + 1;
        if (m >= *n) break;
        if (m + 1 < *n && pair_less(&h[m], &h[m + 1])) m++;
        if (!pair_less(c, &h[m])) break;
        h[k] = h[m];
        k = m;
    }
    h[k] = *c;
}

/* Windows a, b may pair: both posed, the same log (world coordinates of two
 * logs are of two worlds), different frame-eyes, >= min_dt apart. */
static int pair_ok(const opts_t *o, const pair_win_t *a, const pair_win_t *b)
{
    if (!a->valid || !b->valid || a->log != b->log || a->fidx == b->fidx) return 0;
    const int64_t dt = a->t_ns > b->t_ns ? a->t_ns - b->t_ns : b->t_ns - a->t_ns;
    return (double)dt >= o->pair_dt * 1e9;
}

/* Finds the pairs (rule in usage()) and writes DIR/pairs.npy and
 * DIR/pairs_similar.npy; 0 on success. */
static int write_pairs(const opts_t *o, npy_t *fp, npy_t *fs)
{
    const long n = (long)g_n_pw;
    long cap_sim = o->pairs < 65536 ? o->pairs : 65536;   /* grows up to o->pairs */
    pair_t *sim = malloc((size_t)cap_sim * sizeof *sim);
    pair_t *dis = NULL;
    size_t cap_ids = 4096;
    int32_t *ids = malloc(cap_ids * sizeof *ids);
    lrv_qt_t *qt = NULL;
    int rc = -1;
    long n_sim = 0, n_dis = 0;
    if (!sim || !ids) { fprintf(stderr, PROG ": out of memory (--pairs)\n"); goto out; }
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    long nv = 0;
    for (long i = 0; i < n; i++) {
        const pair_win_t *p = &g_pw[i];
        if (!p->valid) continue;
        if (!nv || p->x < x0) x0 = p->x;
        if (!nv || p->x > x1) x1 = p->x;
        if (!nv || p->y < y0) y0 = p->y;
        if (!nv || p->y > y1) y1 = p->y;
        nv++;
    }
    g_pairct.valid = nv;
    for (long i = n - 1; i >= 0; i--) g_log_lo[g_pw[i].log] = i;   /* logs are written one after another */
    for (long i = 0; i < n; i++) g_log_hi[g_pw[i].log] = i + 1;
    if (nv) {
        lrv_status_t st = lrv_qt_create(x0, y0, x1, y1, QT_DEPTH, QT_LEAF, &qt);
        for (long i = 0; i < n && st == LRV_OK; i++)
            if (g_pw[i].valid) st = lrv_qt_insert(qt, g_pw[i].x, g_pw[i].y, (int32_t)i);
        if (st != LRV_OK) {
            fprintf(stderr, PROG ": quad-tree: %s\n", lrv_status_str(st));
            goto out;
        }
    }
    /* co-located: every i < j within the radius, the pairs_similar rule; keep
     * the o->pairs smallest by a hash of the two windows' keys */
    for (long i = 0; i < n && qt; i++) {
        const pair_win_t *a = &g_pw[i];
        if (!a->valid) continue;
        size_t nf = 0;
        lrv_status_t st = lrv_qt_query(qt, a->x, a->y, o->pair_r, ids, cap_ids, &nf);
        if (st == LRV_ERR_SIZE) {
            int32_t *q = realloc(ids, nf * sizeof *ids);
            if (!q) { fprintf(stderr, PROG ": out of memory (--pairs)\n"); goto out; }
            ids = q;
            cap_ids = nf;
            st = lrv_qt_query(qt, a->x, a->y, o->pair_r, ids, cap_ids, &nf);
        }
        if (st != LRV_OK) { fprintf(stderr, PROG ": quad-tree query: %s\n", lrv_status_str(st)); goto out; }
        for (size_t k = 0; k < nf; k++) {
            const long j = ids[k];
            if (j <= i || !pair_ok(o, a, &g_pw[j])) continue;
            const uint32_t ka = a->key < g_pw[j].key ? a->key : g_pw[j].key;
            const uint32_t kb = a->key < g_pw[j].key ? g_pw[j].key : a->key;
            const pair_t c = { mix64((uint64_t)ka << 32 | kb), (int32_t)i, (int32_t)j };
            g_pairct.candidates++;
            if (n_sim == cap_sim && cap_sim < o->pairs) {
                const long c2 = 2 * cap_sim < o->pairs ? 2 * cap_sim : o->pairs;
                pair_t *q = realloc(sim, (size_t)c2 * sizeof *q);
                if (!q) { fprintf(stderr, PROG ": out of memory (--pairs)\n"); goto out; }
                sim = q;
                cap_sim = c2;
            }
            heap_offer(sim, &n_sim, o->pairs, &c);
        }
    }
    /* non-co-located: as many, drawn by a hash of the attempt number, world
     * points more than pair_far apart, same frame rule; at most 200 tries per
     * pair wanted (dense-tree logs may give fewer) */
    const long want = n_sim, tries = 200 * want + 1000;
    long t = 0;
    dis = malloc((size_t)(want + 1) * sizeof *dis);
    if (!dis) { fprintf(stderr, PROG ": out of memory (--pairs)\n"); goto out; }
    while (n_dis < want && t < tries && n > 1) {
        while (n_dis < want && t < tries) {
            const uint64_t h = mix64(0x6c72765061697273ull ^ (uint64_t)t++);
            long i = (long)((h >> 32) % (uint64_t)n);
            const long lo = g_log_lo[g_pw[i].log], span = g_log_hi[g_pw[i].log] - lo;
            long j = lo + (long)((h & 0xffffffffu) % (uint64_t)span);
            if (i == j || !pair_ok(o, &g_pw[i], &g_pw[j])) continue;
            const double dx = g_pw[i].x - g_pw[j].x, dy = g_pw[i].y - g_pw[j].y;
            if (!(dx * dx + dy * dy > o->pair_far * o->pair_far)) continue;
            if (i > j) { long s = i; i = j; j = s; }
            dis[n_dis++] = (pair_t){ 0, (int32_t)i, (int32_t)j };
        }
        qsort(dis, (size_t)n_dis, sizeof *dis, cmp_pair_ij);   /* drop repeats, then draw more */
        long u = 0;
        for (long k = 0; k < n_dis; k++)
            if (!u || cmp_pair_ij(&dis[u - 1], &dis[k])) dis[u++] = dis[k];
        n_dis = u;
    }
    g_pairct.dissimilar_tries = t;
    qsort(sim, (size_t)n_sim, sizeof *sim, cmp_pair_ij);
    g_pairct.similar = n_sim;
    g_pairct.dissimilar = n_dis;
    for (int pass = 0; pass < 2; pass++) {
        const pair_t *v = pass ? dis : sim;
        const long m = pass ? n_dis : n_sim;
        for (long k = 0; k < m; k++) {
            uint8_t b[8];
            put_u32(b, (uint32_t)v[k].i);
            put_u32(b + 4, (uint32_t)v[k].j);
            if (npy_row(fp, b)) goto out;
            b[0] = pass ? 0 : 1;
            if (npy_row(fs, b)) goto out;
        }
    }
    rc = 0;
out:
    lrv_qt_destroy(qt);
    free(sim);
    free(dis);
    free(ids);
    return rc;
}

/* CLOCK_MONOTONIC, s */
static double now_s(void) { return (double)lrv_timing_now_ns() * 1e-9; }

typedef struct {
    long frame_eyes, supervised, windows, labelled;
    char desc[64];
} log_summary_t;

static log_summary_t g_logsum[MAX_LOGS];

/* One stereo pair of one eye: returns -1 on a write error. */
static int process_frame(const opts_t *o, counts_t *ct, int li, uint32_t name_hash, const lrv_stereo_frame_t *sf,
                         uint64_t t_ns, const pose_cache_t *pc, int *full)
{
    const int eye = sf->eye;
    const sup_in_t in = { sf->left, sf->right, W, H };
    sup_out_t so;
    lrv_status_t st = sup_step(&g_sup[eye], &in, &so);
    const int32_t fidx = (int32_t)g_out[F_FID].n;
    ct->frame_eyes++;
    g_logsum[li].frame_eyes++;
    if (st != LRV_OK) {
        fprintf(stderr, PROG ": %s frame %u eye %d: supervisor failed: %s\n", o->logs[li], sf->frame, eye,
                lrv_status_str(st));
        return write_frame(li, sf->frame, eye, 0, 0, t_ns, pc, NULL);
    }
    if (!so.supervised) return write_frame(li, sf->frame, eye, 0, 0, t_ns, pc, NULL);
    ct->supervised++;
    g_logsum[li].supervised++;
    const k_plane_t *pl = &so.planes.planes[0].plane;
    pyr_out_t po;
    st = pyr_step(&g_pyr, sf->left, pl, &po);
    if (st != LRV_OK) {
        ct->pyr_failed++;
        if (!o->quiet)
            fprintf(stderr, PROG ": %s frame %u eye %d: no pyramid on this plane (%s)\n", base_name(o->logs[li]),
                    sf->frame, eye, lrv_status_str(st));
        return write_frame(li, sf->frame, eye, 1, 0, t_ns, pc, pl);
    }
    int nw = 0;
    const pyr_window_t *win = pyr_windows(&g_pyr, &nw);
    for (int i = 0; i < nw; i++) g_rect[i] = win[i].rect;
    st = sup_label_windows(&g_sup[eye], g_rect, nw, g_lab);
    if (st != LRV_OK) {
        fprintf(stderr, PROG ": %s frame %u eye %d: labelling failed: %s\n", o->logs[li], sf->frame, eye,
                lrv_status_str(st));
        return -1;
    }
    int written = 0;
    for (int i = 0; i < nw && !*full; i++) {
        const pyr_window_t *w = &win[i];
        const sup_label_t *lb = &g_lab[i];
        if (w->flags & PYR_WIN_OFF_IMAGE) { ct->off_image++; continue; }
        if (lb->cls == SUP_NONE) {
            ct->unlabelled_total++;
            if (!keep_unlabelled(o->unl_every, name_hash, sf->frame, eye, w->row, w->col)) continue;
            ct->unlabelled_kept++;
        } else {
            ct->labelled++;
            g_logsum[li].labelled++;
        }
        int rw = 0;
        const int16_t *yuv = pyr_row_yuv(&g_pyr, w->row, &rw);
        if (!yuv) { fprintf(stderr, PROG ": internal: no row %d\n", w->row); return -1; }
        if (write_window(w, yuv, rw, lb, fidx)) return -1;
        if (o->pairs && pair_add_window(w, pc, t_ns, fidx, li, name_hash, sf->frame, eye)) return -1;
        ct->cls[lb->cls]++;
        ct->band_cls[w->row][lb->cls]++;
        ct->windows++;
        g_logsum[li].windows++;
        written++;
        if (ct->windows >= o->max_windows) *full = 1;
    }
    return write_frame(li, sf->frame, eye, 1, written, t_ns, pc, pl);
}

typedef struct {
    int pending;
    lrv_stereo_frame_t sf;      /* left, right point into g_pend_left/right */
    uint64_t t_ns;
    pose_cache_t before;        /* the last pose when the frame arrived */
} pend_t;

static pend_t g_pend[2];
static uint8_t g_pend_left[2][W * H * 3], g_pend_right[2][W * H * 3];

typedef struct {
    const opts_t *o;
    counts_t *ct;
    int li;
    uint32_t name_hash;
    int pyr_eye;                /* eye pyr_init was last run for (-1 none) */
    int *full;
} ctx_t;

/* Processes eye e's pending frame with the measured pose nearest in time:
 * `after` (the first pose at or after the frame, or NULL) or the last one
 * before it; ties go to the earlier. */
static int flush(ctx_t *cx, int e, const pose_cache_t *after)
{
    pend_t *pd = &g_pend[e];
    const pose_cache_t *pc = &pd->before;
    pd->pending = 0;
    if (after && after->have && after->t_ns >= pd->t_ns &&
        (!pc->have || after->t_ns - pd->t_ns < pd->t_ns - pc->t_ns))
        pc = after;
    if (cx->pyr_eye != e) {
        /* each eye's left camera has its own extrinsics */
        pyr_cfg_t pcfg;
        pyr_cfg_default(&pcfg);
        pcfg.cam = g_sup[e].cfg.cam;
        lrv_status_t ps = pyr_init(&g_pyr, &pcfg);
        if (ps != LRV_OK) {
            const char *bad = pyr_cfg_check(&pcfg);
            fprintf(stderr, PROG ": %s: calibration rejected by the pyramid: %s (%s)\n", cx->o->logs[cx->li],
                    bad ? bad : "", lrv_status_str(ps));
            return -1;
        }
        cx->pyr_eye = e;
    }
    return process_frame(cx->o, cx->ct, cx->li, cx->name_hash, &pd->sf, pd->t_ns, pc, cx->full);
}

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

static int write_meta(const opts_t *o, const counts_t *ct)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/meta.json", o->out);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "{\n  \"generator\": \"lrv-dataset (platform/tools/lrv_dataset_main.c)\",\n");
    fprintf(f, "  \"labels_from\": \"stereo supervisor (sup_label_windows); ground truth never read\",\n");
    fprintf(f, "  \"pose_from\": \"LRV_REC_POSE measured (never truth): the pose nearest the frame in time (ties to the earlier)\",\n");
    fprintf(f, "  \"options\": {\"eye\": \"%s\", \"every\": %d, \"max_windows\": %ld, \"unlabelled_every\": %d, "
               "\"skip_off_image\": true, \"pairs\": %ld, \"pair_radius_m\": %g, \"pair_far_m\": %g, "
               "\"pair_min_dt_s\": %g},\n",
            o->eye_mask == 1 ? "left" : o->eye_mask == 2 ? "right" : "both", o->every, o->max_windows, o->unl_every,
            o->pairs, o->pair_r, o->pair_far, o->pair_dt);
    if (o->pairs) {
        fprintf(f, "  \"pair_rule\": ");
        json_str(f, PAIR_RULE);
        fprintf(f, ",\n  \"pair_counts\": {\"windows\": %ld, \"posed\": %ld, \"co_located_candidates\": %ld, "
                   "\"co_located\": %ld, \"non_co_located\": %ld, \"non_co_located_draws\": %ld, "
                   "\"quadtree\": {\"max_depth\": %d, \"leaf\": %d}},\n",
                (long)g_n_pw, g_pairct.valid, g_pairct.candidates, g_pairct.similar, g_pairct.dissimilar,
                g_pairct.dissimilar_tries, QT_DEPTH, QT_LEAF);
    }
    fprintf(f, "  \"rbf_patch\": {\"rows\": [%d, %d], \"cols\": [%d, %d], \"y_u8\": \"clamp(round(q/8), 0, 255), "
               "ties away from zero (round(Y'*128))\", \"uv_u8\": \"clamp(q/4 + 128, 0, 255)\"},\n",
            RBF_ROW0, RBF_ROW0 + K_RBF_WIN - 1, RBF_COL0, RBF_COL0 + K_RBF_WIN - 1);
    fprintf(f, "  \"classes\": [\"none\", \"super-ground\", \"ground\", \"footline\", \"obstacle\", \"super-obstacle\"],\n");
    fprintf(f, "  \"logs\": [\n");
    for (int i = 0; i < o->n_logs; i++) {
        fprintf(f, "    {\"name\": ");
        json_str(f, base_name(o->logs[i]));
        fprintf(f, ", \"description\": ");
        json_str(f, g_logsum[i].desc);
        fprintf(f, ", \"frame_eyes\": %ld, \"supervised\": %ld, \"windows\": %ld, \"labelled\": %ld}%s\n",
                g_logsum[i].frame_eyes, g_logsum[i].supervised, g_logsum[i].windows, g_logsum[i].labelled,
                i + 1 < o->n_logs ? "," : "");
    }
    fprintf(f, "  ],\n");
    fprintf(f, "  \"counts\": {\"frame_eyes\": %ld, \"supervised\": %ld, \"pyramid_failed\": %ld, \"windows\": %ld, "
               "\"labelled\": %ld, \"unlabelled_seen\": %ld, \"unlabelled_kept\": %ld, \"off_image_skipped\": %ld, "
               "\"bad_records\": %ld,\n    \"class\": [%ld, %ld, %ld, %ld, %ld, %ld],\n    \"band_class\": [",
            ct->frame_eyes, ct->supervised, ct->pyr_failed, ct->windows, ct->labelled, ct->unlabelled_total,
            ct->unlabelled_kept, ct->off_image, ct->bad_records, ct->cls[0], ct->cls[1], ct->cls[2], ct->cls[3],
            ct->cls[4], ct->cls[5]);
    for (int r = 0; r < PYR_ROWS; r++) {
        fprintf(f, "%s[", r ? ", " : "");
        for (int c = 0; c <= SUP_CLASSES; c++) fprintf(f, "%s%ld", c ? ", " : "", ct->band_cls[r][c]);
        fprintf(f, "]");
    }
    fprintf(f, "]},\n  \"files\": {\n");
    for (int k = 0; k < F_COUNT; k++) {
        fprintf(f, "    \"%s\": {\"dtype\": \"%s\", \"shape\": [%ld", g_spec[k].name, g_spec[k].descr, g_out[k].n);
        for (int i = 0; i < g_spec[k].nt; i++) fprintf(f, ", %d", (&g_spec[k].t0)[i]);
        fprintf(f, "], \"what\": ");
        json_str(f, g_spec[k].what);
        fprintf(f, "}%s\n", k + 1 < F_COUNT || o->pairs ? "," : "");
    }
    if (o->pairs) {
        const long m = g_pairct.similar + g_pairct.dissimilar;
        fprintf(f, "    \"pairs.npy\": {\"dtype\": \"<i4\", \"shape\": [%ld, 2], \"what\": \"two row indices "
                   "into the window arrays, i < j; the co-located pairs first, then the non-co-located, each sorted "
                   "by (i, j); see pair_rule\"},\n", m);
        fprintf(f, "    \"pairs_similar.npy\": {\"dtype\": \"|u1\", \"shape\": [%ld], \"what\": \"1 co-located "
                   "(the same world spot), 0 not\"}\n", m);
    }
    fprintf(f, "  }\n}\n");
    if (fclose(f)) {
        fprintf(stderr, PROG ": cannot write %s\n", path);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    opts_t o;
    if (parse_args(argc, argv, &o)) return 2;
    if (o.feat_rbf[0]) return features_rbf(o.feat_rbf[0], o.feat_rbf[1], o.feat_rbf[2], o.out);
    if (o.feat_conv[0]) return features_conv(o.feat_conv[0], o.feat_conv[1], o.out);
    for (int i = 0; i < o.n_logs; i++) {   /* refuse a missing log before writing anything */
        FILE *f = fopen(o.logs[i], "rb");
        if (!f) {
            fprintf(stderr, PROG ": cannot open %s: %s\n", o.logs[i], strerror(errno));
            return 1;
        }
        fclose(f);
    }
    if (mkdir(o.out, 0777) && errno != EEXIST) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", o.out, strerror(errno));
        return 1;
    }
    for (int k = 0; k < F_COUNT; k++)
        if (npy_open(&g_out[k], o.out, g_spec[k].name, g_spec[k].descr, g_spec[k].elem, g_spec[k].nt, g_spec[k].t0,
                     g_spec[k].t1, g_spec[k].t2))
            return 1;
    static npy_t pair_out[2];
    if (o.pairs) {
        if (npy_open(&pair_out[0], o.out, "pairs.npy", "<i4", 4, 1, 2, 0, 0) ||
            npy_open(&pair_out[1], o.out, "pairs_similar.npy", "|u1", 1, 0, 0, 0, 0))
            return 1;
    } else {   /* no stale pairs from an earlier run in DIR */
        char path[4096];
        snprintf(path, sizeof path, "%s/pairs.npy", o.out);
        remove(path);
        snprintf(path, sizeof path, "%s/pairs_similar.npy", o.out);
        remove(path);
    }
    static counts_t ct;
    static lrv_log_reader_t r;
    int rc = 0, full = 0;
    const double t_start = now_s();
    double t_last = t_start;
    for (int li = 0; li < o.n_logs && !rc && !full; li++) {
        const lrv_log_reader_cfg_t rcfg = LRV_LOG_READER_CFG_DEFAULT;
        if (lrv_log_reader_open(&r, o.logs[li], &rcfg) != LRV_OK) {
            fprintf(stderr, PROG ": %s: %s\n", o.logs[li], r.err.reason);
            rc = 1;
            break;
        }
        snprintf(g_logsum[li].desc, sizeof g_logsum[li].desc, "%s", r.header.description);
        for (int eye = 0; eye < 2 && !rc; eye++) {
            const lrv_cam_calib_t *cc = &r.header.cam[eye][LRV_RES_HIGH];
            if (cc->width != W || cc->height != H) {
                fprintf(stderr, PROG ": %s: eye %d's long-range calibration is %ux%u, not %dx%d\n", o.logs[li], eye,
                        cc->width, cc->height, W, H);
                rc = 1;
                break;
            }
            sup_cfg_t cfg;
            sup_cfg_default(&cfg);
            lrv_rig_cam(cc, &cfg.cam);
            lrv_status_t st = sup_init(&g_sup[eye], &cfg);
            if (st != LRV_OK) {
                const char *bad = sup_cfg_check(&cfg);
                fprintf(stderr, PROG ": %s: calibration rejected by the supervisor: %s (%s)\n", o.logs[li],
                        bad ? bad : "", lrv_status_str(st));
                rc = 1;
            }
        }
        if (rc) { lrv_log_reader_close(&r); break; }
        const uint32_t name_hash = fnv1a(2166136261u, base_name(o.logs[li]), strlen(base_name(o.logs[li])));
        ctx_t cx = { &o, &ct, li, name_hash, -1, &full };
        pose_cache_t pc;
        memset(&pc, 0, sizeof pc);
        g_pend[0].pending = g_pend[1].pending = 0;
        long seen[2] = { 0, 0 };
        lrv_log_record_t rec;
        while (!rc && !full) {
            lrv_status_t st = lrv_log_next(&r, &rec);
            if (st == LRV_END) break;
            if (st != LRV_OK) {
                fprintf(stderr, PROG ": %s: skipped a bad record at byte %llu: %s\n", o.logs[li],
                        (unsigned long long)r.err.offset, r.err.reason);
                ct.bad_records++;
                continue;
            }
            if (rec.type == LRV_REC_POSE) {
                lrv_pose_t p;
                if (lrv_log_decode_pose(&rec, &p) != LRV_OK) { ct.bad_records++; continue; }
                pose_cache_t np;
                np.have = 1;
                np.t_ns = rec.t_ns;
                np.m = p.measured;   /* never p.truth */
                /* A frame waits for the first pose at or after it (the
                 * simulator writes a frame's pose after its images). */
                for (int e = 0; e < 2 && !rc && !full; e++)
                    if (g_pend[e].pending && g_pend[e].t_ns <= rec.t_ns && flush(&cx, e, &np)) rc = 1;
                pc = np;
                continue;
            }
            if (rec.type != LRV_REC_STEREO) continue;   /* ground truth is not even decoded */
            lrv_stereo_frame_t sf;
            if (lrv_log_decode_stereo(&rec, &sf) != LRV_OK) { ct.bad_records++; continue; }
            if (sf.res != LRV_RES_HIGH || sf.eye > 1 || !(o.eye_mask & (1 << sf.eye))) continue;
            if (sf.width != W || sf.height != H) { ct.bad_records++; continue; }
            ct.frames_seen++;
            if (seen[sf.eye]++ % o.every) continue;
            if (g_pend[sf.eye].pending && flush(&cx, sf.eye, NULL)) { rc = 1; break; }
            if (full) break;
            pend_t *pd = &g_pend[sf.eye];
            memcpy(g_pend_left[sf.eye], sf.left, sizeof g_pend_left[0]);
            memcpy(g_pend_right[sf.eye], sf.right, sizeof g_pend_right[0]);
            pd->sf = sf;
            pd->sf.left = g_pend_left[sf.eye];
            pd->sf.right = g_pend_right[sf.eye];
            pd->t_ns = rec.t_ns;
            pd->before = pc;
            pd->pending = 1;
            const double t = now_s();
            if (!o.quiet && t - t_last >= 2.0) {
                fprintf(stderr, PROG ": %s: %ld frame-eyes, %ld windows (%ld labelled), %.0f s\n",
                        base_name(o.logs[li]), ct.frame_eyes, ct.windows, ct.labelled, t - t_start);
                t_last = t;
            }
        }
        for (int e = 0; e < 2 && !rc && !full; e++)
            if (g_pend[e].pending && flush(&cx, e, NULL)) rc = 1;
        lrv_log_reader_close(&r);
        if (!o.quiet && !rc)
            fprintf(stderr, PROG ": %s: %ld frame-eyes (%ld supervised), %ld windows written, %ld labelled\n",
                    base_name(o.logs[li]), g_logsum[li].frame_eyes, g_logsum[li].supervised, g_logsum[li].windows,
                    g_logsum[li].labelled);
    }
    for (int k = 0; k < F_COUNT; k++)
        if (npy_close(&g_out[k])) rc = 1;
    if (o.pairs) {
        const double tp = now_s();
        if (!rc && write_pairs(&o, &pair_out[0], &pair_out[1])) rc = 1;
        for (int k = 0; k < 2; k++)
            if (npy_close(&pair_out[k])) rc = 1;
        if (!rc)
            fprintf(stderr,
                    PROG ": pairs: %ld of %ld windows posed; %ld co-located candidates (<= %g m, frames >= %g s "
                    "apart), %ld kept; %ld non-co-located (> %g m) from %ld draws; %.1f s\n",
                    g_pairct.valid, (long)g_n_pw, g_pairct.candidates, o.pair_r, o.pair_dt, g_pairct.similar,
                    g_pairct.dissimilar, o.pair_far, g_pairct.dissimilar_tries, now_s() - tp);
        free(g_pw);
        g_pw = NULL;
    }
    if (!rc && write_meta(&o, &ct)) rc = 1;
    if (full) fprintf(stderr, PROG ": stopped at --max-windows %ld\n", o.max_windows);
    if (rc) {
        fprintf(stderr, PROG ": failed; %s is incomplete\n", o.out);
        return rc;
    }
    fprintf(stderr,
            PROG ": %s: %ld frame-eyes, %ld supervised (%ld without a pyramid), %ld windows: none %ld, super-ground "
            "%ld, ground %ld, footline %ld, obstacle %ld, super-obstacle %ld (%ld of %ld unlabelled kept, %ld "
            "off-image skipped), %ld bad records, %.1f s\n",
            o.out, ct.frame_eyes, ct.supervised, ct.pyr_failed, ct.windows, ct.cls[0], ct.cls[1], ct.cls[2], ct.cls[3],
            ct.cls[4], ct.cls[5], ct.unlabelled_kept, ct.unlabelled_total, ct.off_image, ct.bad_records,
            now_s() - t_start);
    return rc;
}
