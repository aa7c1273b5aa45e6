/* lrv_dataset_windows.c - lrv-dataset's main job: training windows from lrv
 * logs, exactly as the robot sees them online; see lrv_dataset.h.
 *
 * For every 512x384 stereo pair of each log (per eye, every Nth frame): the
 * stereo supervisor (sup_step); if the frame is supervised, the long-range
 * pyramid of the eye's left image on the fitted plane 0 (pyr_step); then
 * sup_label_windows on every pyramid window's label rectangle, the slow
 * loop's sl_label_rect of its image rectangle (so a window's label is the
 * one the robot trains on).  Written: every window with a label, and a
 * deterministic subsample of the windows without one (a hash of log name,
 * frame, eye, row and column, so the choice does not depend on the order or
 * the set of logs).  Labels come from the supervisor only: ground-truth
 * records are never decoded.  Poses are the log's measured poses
 * (LRV_REC_POSE .measured), never the truth.  The RBF input (rbf_u8.npy) is
 * pyramid.h's pyr_u8_of_*_q5_10 of the window, the slow loop's own mapping.
 *
 * Output: the .npy files of g_spec (lrv_npy.h) and DIR/meta.json describing
 * them; usage() in lrv_dataset_main.c lists them. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "eval/lrv_rig.h"
#include "eval/lrv_sup_set.h"
#include "k_rbf_u8.h"
#include "log/lrv_log.h"
#include "lrv_dataset.h"
#include "lrv_npy.h"
#include "pyramid.h"
#include "slowloop.h"
#include "sup.h"
#include "timing/lrv_timing.h"

#define PROG DS_PROG
#define W DS_W
#define H DS_H
/* The RBF patch: the central 10x10 of the 12x25 window, as the slow loop
 * takes it (sl_features: columns 4j + 7 .., rows 1 ..). */
#define RBF_ROW0 ((PYR_ROW_H - K_RBF_WIN) / 2)
#define RBF_COL0 ((PYR_WIN_W - K_RBF_WIN) / 2)
_Static_assert(RBF_ROW0 == 1 && RBF_COL0 == 7, "rbf_u8.npy is rows 1..10, columns 7..16 of the window");

enum { F_YUV, F_RBF, F_LABEL, F_P, F_GFOC, F_ROWCOL, F_FLAGS, F_GROUND, F_CENTRE, F_QUAD, F_FINDEX,
       F_FID, F_FT, F_FPOSE, F_FPLANE, F_COUNT };

typedef struct {
    const char *name, *what;
    lrv_npy_type_t type;
} file_spec_t;

static const file_spec_t g_spec[F_COUNT] = {
    { "yuv_q10.npy", "window, Y U V Q5.10 (pyr_row_yuv, columns 4j..4j+24)", { "<i2", 2, 3, { 3, 12, 25 } } },
    { "rbf_u8.npy", "RBF input: rows 1..10, cols 7..16; Y=clamp(round(q/8)), U,V=clamp(q/4+128)",
      { "|u1", 1, 3, { 3, 10, 10 } } },
    { "label.npy", "0 none, 1 super-ground, 2 ground, 3 footline, 4 obstacle, 5 super-obstacle",
      { "|u1", 1, 0, { 0, 0, 0 } } },
    { "p_q15.npy", "label probability vector, Q15, classes 1..5", { "<u2", 2, 1, { 5, 0, 0 } } },
    { "gfoc_q15.npy", "G, F, O, stereo cover of the window, Q15", { "<u2", 2, 1, { 4, 0, 0 } } },
    { "rowcol.npy", "pyramid row (band 0 near..6 far), window index j", { "<i2", 2, 1, { 2, 0, 0 } } },
    { "win_flags.npy", "PYR_WIN_* flags", { "|u1", 1, 0, { 0, 0, 0 } } },
    { "ground_m.npy", "footline ground point, body frame, m", { "<f4", 4, 1, { 3, 0, 0 } } },
    { "centre_m.npy", "window-centre ground point, body frame, m", { "<f4", 4, 1, { 3, 0, 0 } } },
    { "quad_px.npy", "image quadrilateral TL, TR, BR, BL (x, y; pixel-edge) in its eye's left image",
      { "<f4", 4, 2, { 4, 2, 0 } } },
    { "frame_index.npy", "row of the frame_* arrays", { "<i4", 4, 0, { 0, 0, 0 } } },
    { "frame_id.npy", "log index, frame, eye (0 left 1 right), supervised, windows written",
      { "<i4", 4, 1, { 5, 0, 0 } } },
    { "frame_t_ns.npy", "stereo record t_ns, t_ns of the measured pose used (-1 none)", { "<i8", 8, 1, { 2, 0, 0 } } },
    { "frame_pose.npy", "measured pose: pos[3] m, att[3] rad, vel[3] m/s, rate[3] rad/s (NaN: none)",
      { "<f8", 8, 1, { 12, 0, 0 } } },
    { "frame_plane.npy", "fitted plane 0, body frame: n[3], d (m); zeros if not supervised",
      { "<f4", 4, 1, { 4, 0, 0 } } },
};

typedef struct {
    long frames_seen, frame_eyes, supervised, pyr_failed, windows, labelled, unlabelled_kept, unlabelled_total,
        off_image, bad_records;
    long cls[LRV_CLASSES + 1];                 /* by dataset label: 0 none, 1..5 = class + 1 */
    long band_cls[PYR_ROWS][LRV_CLASSES + 1];
} counts_t;

typedef struct {
    long frame_eyes, supervised, windows, labelled;
    char desc[64];
} log_summary_t;

/* A frame of one eye waiting for the first pose at or after it. */
typedef struct {
    int pending;
    lrv_stereo_frame_t sf;      /* left, right point into g_pend_left/right */
    uint64_t t_ns;
    ds_pose_t before;           /* the last pose when the frame arrived */
} pend_t;

/* One run over the logs. */
typedef struct {
    const ds_opts_t *o;
    counts_t ct;
    int full;                   /* --max-windows reached */
    double t_start, t_last;     /* for the progress lines */
    /* the current log */
    int li;
    uint32_t name_hash;
    int pyr_eye;                /* eye pyr_init was last run for (-1 none) */
    ds_pose_t pose;             /* the last measured pose */
    long seen[2];               /* 512x384 frames of each eye so far */
} run_t;

static lrv_npy_t g_out[F_COUNT];
static sup_state_t g_sup[2];
static pyr_state_t g_pyr;
static pyr_out_t g_po;                    /* the last frame's pyramid: rows, windows, planes */
static sup_rect_t g_rect[PYR_MAX_WINDOWS];
static sup_label_t g_lab[PYR_MAX_WINDOWS];
static log_summary_t g_logsum[DS_MAX_LOGS];
static pend_t g_pend[2];
static uint8_t g_pend_left[2][W * H * 3], g_pend_right[2][W * H * 3];

double ds_now_s(void) { return (double)lrv_timing_now_ns() * 1e-9; }

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* Keep 1 in `every` unlabelled windows; the hash sees only what names the
 * window, so the same window is kept whatever else is in the run. */
static int keep_unlabelled(int every, uint32_t name_hash, uint32_t frame, int eye, int row, int col)
{
    if (every <= 0) return 0;
    uint8_t k[9];
    lrv_le_put_u32(k, frame);
    k[4] = (uint8_t)eye;
    k[5] = (uint8_t)row;
    lrv_le_put_u16(k + 6, (uint16_t)col);
    k[8] = 0x5a;
    uint32_t h = ds_fnv1a(name_hash, k, sizeof k);
    h ^= h >> 16;            /* FNV's low bits are weak: fold */
    h *= 0x7feb352du;
    h ^= h >> 15;
    return h % (uint32_t)every == 0;
}

/* The window's Q5.10 planes and its RBF patch as u8. */
static int write_pixels(const pyr_window_t *w, const int16_t *row_yuv, int row_w)
{
    uint8_t buf[3 * PYR_ROW_H * PYR_WIN_W * 2];
    uint8_t rbf[K_RBF_DIM];
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < PYR_ROW_H; r++) {
            const int16_t *src = &row_yuv[(size_t)(c * PYR_ROW_H + r) * (size_t)row_w + (size_t)(PYR_WIN_STEP * w->col)];
            for (int x = 0; x < PYR_WIN_W; x++)
                lrv_le_put_u16(&buf[2 * ((c * PYR_ROW_H + r) * PYR_WIN_W + x)], (uint16_t)src[x]);
            if (r < RBF_ROW0 || r >= RBF_ROW0 + K_RBF_WIN) continue;
            for (int x = 0; x < K_RBF_WIN; x++)
                rbf[(c * K_RBF_WIN + r - RBF_ROW0) * K_RBF_WIN + x] =
                    c ? pyr_u8_of_uv_q5_10(src[RBF_COL0 + x]) : pyr_u8_of_y_q5_10(src[RBF_COL0 + x]);
        }
    return lrv_npy_row(&g_out[F_YUV], buf) || lrv_npy_row(&g_out[F_RBF], rbf) ? -1 : 0;
}

static int write_window(const pyr_window_t *w, const int16_t *row_yuv, int row_w, const sup_label_t *lb,
                        int32_t frame_index)
{
    uint8_t b[32];
    if (write_pixels(w, row_yuv, row_w)) return -1;
    b[0] = lrv_class_to_dataset_label(lb->cls);   /* the file format's numbering (lrv_class.h) */
    if (lrv_npy_row(&g_out[F_LABEL], b)) return -1;
    for (int c = 0; c < LRV_CLASSES; c++)
        lrv_le_put_u16(b + 2 * c, lrv_class_valid(lb->cls) ? lb->p_uq1_15[c] : 0);
    if (lrv_npy_row(&g_out[F_P], b)) return -1;
    lrv_le_put_u16(b, lb->g_uq1_15);
    lrv_le_put_u16(b + 2, lb->f_uq1_15);
    lrv_le_put_u16(b + 4, lb->o_uq1_15);
    lrv_le_put_u16(b + 6, lb->cover_uq1_15);
    if (lrv_npy_row(&g_out[F_GFOC], b)) return -1;
    lrv_le_put_u16(b, (uint16_t)w->row);
    lrv_le_put_u16(b + 2, (uint16_t)w->col);
    if (lrv_npy_row(&g_out[F_ROWCOL], b)) return -1;
    b[0] = w->flags;
    if (lrv_npy_row(&g_out[F_FLAGS], b)) return -1;
    for (int k = 0; k < 3; k++) lrv_le_put_f32(b + 4 * k, w->ground[k]);
    if (lrv_npy_row(&g_out[F_GROUND], b)) return -1;
    for (int k = 0; k < 3; k++) lrv_le_put_f32(b + 4 * k, w->centre[k]);
    if (lrv_npy_row(&g_out[F_CENTRE], b)) return -1;
    for (int k = 0; k < 8; k++) lrv_le_put_f32(b + 4 * k, w->quad[k / 2][k % 2]);
    if (lrv_npy_row(&g_out[F_QUAD], b)) return -1;
    lrv_le_put_u32(b, (uint32_t)frame_index);
    return lrv_npy_row(&g_out[F_FINDEX], b);
}

static int write_frame(int log_index, uint32_t frame, int eye, int supervised, int n_written, uint64_t t_ns,
                       const ds_pose_t *pc, const k_plane_t *pl)
{
    uint8_t b[96];
    lrv_le_put_u32(b, (uint32_t)log_index);
    lrv_le_put_u32(b + 4, frame);
    lrv_le_put_u32(b + 8, (uint32_t)eye);
    lrv_le_put_u32(b + 12, (uint32_t)supervised);
    lrv_le_put_u32(b + 16, (uint32_t)n_written);
    if (lrv_npy_row(&g_out[F_FID], b)) return -1;
    lrv_le_put_u64(b, t_ns);
    lrv_le_put_u64(b + 8, pc->have ? pc->t_ns : (uint64_t)INT64_C(-1));
    if (lrv_npy_row(&g_out[F_FT], b)) return -1;
    const double *s[4] = { pc->m.pos, pc->m.att, pc->m.vel, pc->m.rate };
    for (int k = 0; k < 12; k++) lrv_le_put_f64(b + 8 * k, pc->have ? s[k / 3][k % 3] : (double)NAN);
    if (lrv_npy_row(&g_out[F_FPOSE], b)) return -1;
    for (int k = 0; k < 3; k++) lrv_le_put_f32(b + 4 * k, pl ? pl->n[k] : 0.0f);
    lrv_le_put_f32(b + 12, pl ? pl->d : 0.0f);
    return lrv_npy_row(&g_out[F_FPLANE], b);
}

/* The labelled windows of a supervised frame and a subsample of the others
 * (all but the off-image ones), then its frame row. */
static int write_windows(run_t *r, const ds_frame_id_t *id, const ds_pose_t *pc, const k_plane_t *pl,
                         const pyr_window_t *win, int nw)
{
    counts_t *ct = &r->ct;
    int written = 0;
    for (int i = 0; i < nw && !r->full; i++) {
        const pyr_window_t *w = &win[i];
        const sup_label_t *lb = &g_lab[i];
        if (w->flags & PYR_WIN_OFF_IMAGE) { ct->off_image++; continue; }
        if (!lrv_class_valid(lb->cls)) {
            ct->unlabelled_total++;
            if (!keep_unlabelled(r->o->unl_every, id->name_hash, id->frame, id->eye, w->row, w->col)) continue;
            ct->unlabelled_kept++;
        } else {
            ct->labelled++;
            g_logsum[r->li].labelled++;
        }
        if (w->row < 0 || w->row >= g_po.n_rows) { fprintf(stderr, PROG ": internal: no row %d\n", w->row); return -1; }
        const int rw = g_po.rows[w->row].width;
        const int16_t *yuv = g_po.yuv[w->row];
        if (write_window(w, yuv, rw, lb, id->fidx)) return -1;
        if (r->o->pairs && ds_pairs_add(id, w, pc)) return -1;
        ct->cls[lrv_class_to_dataset_label(lb->cls)]++;
        ct->band_cls[w->row][lrv_class_to_dataset_label(lb->cls)]++;
        ct->windows++;
        g_logsum[r->li].windows++;
        written++;
        if (ct->windows >= r->o->max_windows) r->full = 1;
    }
    return write_frame(r->li, id->frame, id->eye, 1, written, id->t_ns, pc, pl);
}

/* One stereo pair of one eye: returns -1 on a write error. */
static int process_frame(run_t *r, const lrv_stereo_frame_t *sf, uint64_t t_ns, const ds_pose_t *pc)
{
    const char *log = r->o->logs[r->li];
    const int eye = sf->eye;
    const sup_in_t in = { .stamp = { (int64_t)t_ns, sf->frame, 0 }, .width = W, .height = H,
                          .left_rgb = sf->left, .right_rgb = sf->right };
    const ds_frame_id_t id = { r->name_hash, sf->frame, eye, r->li, (int32_t)g_out[F_FID].n, t_ns };
    sup_out_t so;
    lrv_status_t st = sup_step(&g_sup[eye], &in, &so);
    r->ct.frame_eyes++;
    g_logsum[r->li].frame_eyes++;
    if (st != LRV_OK)
        fprintf(stderr, PROG ": %s frame %u eye %d: supervisor failed: %s\n", log, sf->frame, eye, lrv_status_str(st));
    if (st != LRV_OK || !so.supervised) return write_frame(r->li, sf->frame, eye, 0, 0, t_ns, pc, NULL);
    r->ct.supervised++;
    g_logsum[r->li].supervised++;
    const k_plane_t *pl = &so.planes.planes[0].plane;
    const pyr_in_t pin = { in.stamp, W, H, sf->left, *pl };
    st = pyr_step(&g_pyr, &pin, &g_po);
    if (st != LRV_OK) {
        r->ct.pyr_failed++;
        if (!r->o->quiet)
            fprintf(stderr, PROG ": %s frame %u eye %d: no pyramid on this plane (%s)\n", base_name(log), sf->frame,
                    eye, lrv_status_str(st));
        return write_frame(r->li, sf->frame, eye, 1, 0, t_ns, pc, pl);
    }
    const int nw = g_po.n_windows;
    const pyr_window_t *win = g_po.win;
    for (int i = 0; i < nw; i++) g_rect[i] = sl_label_rect(win[i].rect);   /* the slow loop's label rectangle */
    st = sup_label_windows(&g_sup[eye], g_rect, nw, g_lab);
    if (st != LRV_OK) {
        fprintf(stderr, PROG ": %s frame %u eye %d: labelling failed: %s\n", log, sf->frame, eye,
                lrv_status_str(st));
        return -1;
    }
    return write_windows(r, &id, pc, pl, win, nw);
}

/* pyr_init for eye e's left camera (each eye has its own extrinsics). */
static int pyramid_for_eye(run_t *r, int e)
{
    if (r->pyr_eye == e) return 0;
    pyr_cfg_t pcfg;
    pyr_cfg_default(&pcfg);
    pcfg.cam = g_sup[e].cfg.cam;
    lrv_status_t ps = pyr_init(&g_pyr, &pcfg);
    if (ps != LRV_OK) {
        const char *bad = pyr_cfg_check(&pcfg);
        fprintf(stderr, PROG ": %s: calibration rejected by the pyramid: %s (%s)\n", r->o->logs[r->li],
                bad ? bad : "", lrv_status_str(ps));
        return -1;
    }
    r->pyr_eye = e;
    return 0;
}

/* Processes eye e's pending frame with the measured pose nearest in time:
 * `after` (the first pose at or after the frame, or NULL) or the last one
 * before it; ties go to the earlier. */
static int flush(run_t *r, int e, const ds_pose_t *after)
{
    pend_t *pd = &g_pend[e];
    const ds_pose_t *pc = &pd->before;
    pd->pending = 0;
    if (after && after->have && after->t_ns >= pd->t_ns &&
        (!pc->have || after->t_ns - pd->t_ns < pd->t_ns - pc->t_ns))
        pc = after;
    if (pyramid_for_eye(r, e)) return -1;
    return process_frame(r, &pd->sf, pd->t_ns, pc);
}

/* A measured pose: frames waiting for it are processed (the simulator
 * writes a frame's pose after its images). */
static int on_pose(run_t *r, const lrv_log_record_t *rec)
{
    lrv_pose_t p;
    if (lrv_log_decode_pose(rec, &p) != LRV_OK) { r->ct.bad_records++; return 0; }
    ds_pose_t np;
    np.have = 1;
    np.t_ns = rec->t_ns;
    np.m = p.measured;   /* never p.truth */
    for (int e = 0; e < 2 && !r->full; e++)
        if (g_pend[e].pending && g_pend[e].t_ns <= rec->t_ns && flush(r, e, &np)) return -1;
    r->pose = np;
    return 0;
}

/* A stereo record: a 512x384 frame of a chosen eye (every Nth) waits for
 * its pose; the eye's previous waiting frame is processed first. */
static int on_stereo(run_t *r, const lrv_log_record_t *rec)
{
    const ds_opts_t *o = r->o;
    lrv_stereo_frame_t sf;
    if (lrv_log_decode_stereo(rec, &sf) != LRV_OK) { r->ct.bad_records++; return 0; }
    if (sf.res != LRV_RES_HIGH || sf.eye > 1 || !(o->eye_mask & (1 << sf.eye))) return 0;
    if (sf.width != W || sf.height != H) { r->ct.bad_records++; return 0; }
    r->ct.frames_seen++;
    if (r->seen[sf.eye]++ % o->every) return 0;
    if (g_pend[sf.eye].pending && flush(r, sf.eye, NULL)) return -1;
    if (r->full) return 0;
    pend_t *pd = &g_pend[sf.eye];
    memcpy(g_pend_left[sf.eye], sf.left, sizeof g_pend_left[0]);
    memcpy(g_pend_right[sf.eye], sf.right, sizeof g_pend_right[0]);
    pd->sf = sf;
    pd->sf.left = g_pend_left[sf.eye];
    pd->sf.right = g_pend_right[sf.eye];
    pd->t_ns = rec->t_ns;
    pd->before = r->pose;
    pd->pending = 1;
    const double t = ds_now_s();
    if (!o->quiet && t - r->t_last >= 2.0) {
        fprintf(stderr, PROG ": %s: %ld frame-eyes, %ld windows (%ld labelled), %.0f s\n", base_name(o->logs[r->li]),
                r->ct.frame_eyes, r->ct.windows, r->ct.labelled, t - r->t_start);
        r->t_last = t;
    }
    return 0;
}

/* Every record of an open log, then the frames still waiting; 0 or 1. */
static int read_log(run_t *r, lrv_log_reader_t *rd)
{
    lrv_log_record_t rec;
    while (!r->full) {
        lrv_status_t st = lrv_log_next(rd, &rec);
        if (st == LRV_END) break;
        if (st != LRV_OK) {
            fprintf(stderr, PROG ": %s: skipped a bad record at byte %llu: %s\n", r->o->logs[r->li],
                    (unsigned long long)rd->err.offset, rd->err.reason);
            r->ct.bad_records++;
            continue;
        }
        int bad = 0;
        if (rec.type == LRV_REC_POSE) bad = on_pose(r, &rec);
        else if (rec.type == LRV_REC_STEREO) bad = on_stereo(r, &rec);   /* ground truth is not even decoded */
        if (bad) return 1;
    }
    for (int e = 0; e < 2 && !r->full; e++)
        if (g_pend[e].pending && flush(r, e, NULL)) return 1;
    return 0;
}

/* Both eyes' supervisors from the log's long-range calibration. */
static int init_supervisors(const ds_opts_t *o, int li, const lrv_log_reader_t *rd)
{
    for (int eye = 0; eye < 2; eye++) {
        const lrv_cam_calib_t *cc = &rd->header.cam[eye][LRV_RES_HIGH];
        if (cc->width != W || cc->height != H) {
            fprintf(stderr, PROG ": %s: eye %d's long-range calibration is %ux%u, not %dx%d\n", o->logs[li], eye,
                    cc->width, cc->height, W, H);
            return -1;
        }
        sup_cfg_t cfg;
        sup_cfg_default(&cfg);
        for (int k = 0; k < o->n_sup_set; k++)
            if (lrv_sup_cfg_set(&cfg, o->sup_set[k], o->sup_val[k], stderr, PROG)) return -1;
        lrv_rig_cam(cc, &cfg.cam);
        lrv_status_t st = sup_init(&g_sup[eye], &cfg);
        if (st != LRV_OK) {
            const char *bad = sup_cfg_check(&cfg);
            fprintf(stderr, PROG ": %s: calibration rejected by the supervisor: %s (%s)\n", o->logs[li],
                    bad ? bad : "", lrv_status_str(st));
            return -1;
        }
    }
    return 0;
}

/* Log li, start to end; 0 or 1. */
static int process_log(run_t *r, int li)
{
    static lrv_log_reader_t rd;
    const ds_opts_t *o = r->o;
    const lrv_log_reader_cfg_t rcfg = LRV_LOG_READER_CFG_DEFAULT;
    if (lrv_log_reader_open(&rd, o->logs[li], &rcfg) != LRV_OK) {
        fprintf(stderr, PROG ": %s: %s\n", o->logs[li], rd.err.reason);
        return 1;
    }
    snprintf(g_logsum[li].desc, sizeof g_logsum[li].desc, "%s", rd.header.description);
    if (init_supervisors(o, li, &rd)) { lrv_log_reader_close(&rd); return 1; }
    const char *name = base_name(o->logs[li]);
    r->li = li;
    r->name_hash = ds_fnv1a(2166136261u, name, strlen(name));
    r->pyr_eye = -1;
    memset(&r->pose, 0, sizeof r->pose);
    r->seen[0] = r->seen[1] = 0;
    g_pend[0].pending = g_pend[1].pending = 0;
    const int rc = read_log(r, &rd);
    lrv_log_reader_close(&rd);
    if (!o->quiet && !rc)
        fprintf(stderr, PROG ": %s: %ld frame-eyes (%ld supervised), %ld windows written, %ld labelled\n", name,
                g_logsum[li].frame_eyes, g_logsum[li].supervised, g_logsum[li].windows, g_logsum[li].labelled);
    return rc;
}

/* ---- meta.json ----------------------------------------------------------------- */

void ds_json_str(FILE *f, const char *s)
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

static void meta_head(FILE *f, const ds_opts_t *o)
{
    fprintf(f, "{\n  \"generator\": \"lrv-dataset (platform/tools/lrv_dataset_main.c)\",\n");
    fprintf(f, "  \"labels_from\": \"stereo supervisor (sup_label_windows); ground truth never read\",\n");
    fprintf(f, "  \"pose_from\": \"LRV_REC_POSE measured (never truth): the pose nearest the frame in time (ties to the earlier)\",\n");
    fprintf(f, "  \"options\": {\"eye\": \"%s\", \"every\": %d, \"max_windows\": %ld, \"unlabelled_every\": %d, "
               "\"skip_off_image\": true, \"pairs\": %ld, \"pair_radius_m\": %g, \"pair_far_m\": %g, "
               "\"pair_min_dt_s\": %g},\n",
            o->eye_mask == 1 ? "left" : o->eye_mask == 2 ? "right" : "both", o->every, o->max_windows, o->unl_every,
            o->pairs, o->pair_r, o->pair_far, o->pair_dt);
    if (o->pairs) ds_pairs_meta_rule(f);
    fprintf(f, "  \"rbf_patch\": {\"rows\": [%d, %d], \"cols\": [%d, %d], \"y_u8\": \"clamp(round(q/8), 0, 255), "
               "ties away from zero (round(Y'*128))\", \"uv_u8\": \"clamp(q/4 + 128, 0, 255)\"},\n",
            RBF_ROW0, RBF_ROW0 + K_RBF_WIN - 1, RBF_COL0, RBF_COL0 + K_RBF_WIN - 1);
    fprintf(f, "  \"classes\": [\"none\", \"super-ground\", \"ground\", \"footline\", \"obstacle\", \"super-obstacle\"],\n");
}

static void meta_logs(FILE *f, const ds_opts_t *o)
{
    fprintf(f, "  \"logs\": [\n");
    for (int i = 0; i < o->n_logs; i++) {
        fprintf(f, "    {\"name\": ");
        ds_json_str(f, base_name(o->logs[i]));
        fprintf(f, ", \"description\": ");
        ds_json_str(f, g_logsum[i].desc);
        fprintf(f, ", \"frame_eyes\": %ld, \"supervised\": %ld, \"windows\": %ld, \"labelled\": %ld}%s\n",
                g_logsum[i].frame_eyes, g_logsum[i].supervised, g_logsum[i].windows, g_logsum[i].labelled,
                i + 1 < o->n_logs ? "," : "");
    }
    fprintf(f, "  ],\n");
}

static void meta_counts(FILE *f, const counts_t *ct)
{
    fprintf(f, "  \"counts\": {\"frame_eyes\": %ld, \"supervised\": %ld, \"pyramid_failed\": %ld, \"windows\": %ld, "
               "\"labelled\": %ld, \"unlabelled_seen\": %ld, \"unlabelled_kept\": %ld, \"off_image_skipped\": %ld, "
               "\"bad_records\": %ld,\n    \"class\": [%ld, %ld, %ld, %ld, %ld, %ld],\n    \"band_class\": [",
            ct->frame_eyes, ct->supervised, ct->pyr_failed, ct->windows, ct->labelled, ct->unlabelled_total,
            ct->unlabelled_kept, ct->off_image, ct->bad_records, ct->cls[0], ct->cls[1], ct->cls[2], ct->cls[3],
            ct->cls[4], ct->cls[5]);
    for (int r = 0; r < PYR_ROWS; r++) {
        fprintf(f, "%s[", r ? ", " : "");
        for (int c = 0; c <= LRV_CLASSES; c++) fprintf(f, "%s%ld", c ? ", " : "", ct->band_cls[r][c]);
        fprintf(f, "]");
    }
    fprintf(f, "]},\n");
}

static void meta_files(FILE *f, const ds_opts_t *o)
{
    fprintf(f, "  \"files\": {\n");
    for (int k = 0; k < F_COUNT; k++) {
        const lrv_npy_type_t *t = &g_spec[k].type;
        fprintf(f, "    \"%s\": {\"dtype\": \"%s\", \"shape\": [%ld", g_spec[k].name, t->descr, g_out[k].n);
        for (int i = 0; i < t->nt; i++) fprintf(f, ", %d", t->t[i]);
        fprintf(f, "], \"what\": ");
        ds_json_str(f, g_spec[k].what);
        fprintf(f, "}%s\n", k + 1 < F_COUNT || o->pairs ? "," : "");
    }
    if (o->pairs) ds_pairs_meta_files(f);
    fprintf(f, "  }\n}\n");
}

static int write_meta(const ds_opts_t *o, const counts_t *ct)
{
    char path[LRV_NPY_PATH_MAX];
    snprintf(path, sizeof path, "%s/meta.json", o->out);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", path, strerror(errno));
        return -1;
    }
    meta_head(f, o);
    meta_logs(f, o);
    meta_counts(f, ct);
    meta_files(f, o);
    if (fclose(f)) {
        fprintf(stderr, PROG ": cannot write %s\n", path);
        return -1;
    }
    return 0;
}

/* ---- the run ------------------------------------------------------------------- */

/* Refuses a missing log, makes DIR and creates every window file, before
 * any log is read. */
static int prepare(const ds_opts_t *o)
{
    for (int i = 0; i < o->n_logs; i++) {
        FILE *f = fopen(o->logs[i], "rb");
        if (!f) {
            fprintf(stderr, PROG ": cannot open %s: %s\n", o->logs[i], strerror(errno));
            return -1;
        }
        fclose(f);
    }
    if (mkdir(o->out, 0777) && errno != EEXIST) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", o->out, strerror(errno));
        return -1;
    }
    for (int k = 0; k < F_COUNT; k++) {
        char path[LRV_NPY_PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", o->out, g_spec[k].name);
        if (lrv_npy_create(&g_out[k], path, &g_spec[k].type)) return -1;
    }
    return ds_pairs_begin(o);
}

static void summary(const ds_opts_t *o, const counts_t *ct, double t_start)
{
    fprintf(stderr,
            PROG ": %s: %ld frame-eyes, %ld supervised (%ld without a pyramid), %ld windows: none %ld, super-ground "
            "%ld, ground %ld, footline %ld, obstacle %ld, super-obstacle %ld (%ld of %ld unlabelled kept, %ld "
            "off-image skipped), %ld bad records, %.1f s\n",
            o->out, ct->frame_eyes, ct->supervised, ct->pyr_failed, ct->windows, ct->cls[0], ct->cls[1], ct->cls[2],
            ct->cls[3], ct->cls[4], ct->cls[5], ct->unlabelled_kept, ct->unlabelled_total, ct->off_image,
            ct->bad_records, ds_now_s() - t_start);
}

int ds_windows_run(const ds_opts_t *o)
{
    static run_t r;
    if (prepare(o)) return 1;
    memset(&r, 0, sizeof r);
    r.o = o;
    r.t_start = r.t_last = ds_now_s();
    int rc = 0;
    for (int li = 0; li < o->n_logs && !rc && !r.full; li++) rc = process_log(&r, li);
    for (int k = 0; k < F_COUNT; k++)
        if (lrv_npy_close(&g_out[k])) rc = 1;
    rc = ds_pairs_end(o, rc);
    if (!rc && write_meta(o, &r.ct)) rc = 1;
    if (r.full) fprintf(stderr, PROG ": stopped at --max-windows %ld\n", o->max_windows);
    if (rc) {
        fprintf(stderr, PROG ": failed; %s is incomplete\n", o->out);
        return rc;
    }
    summary(o, &r.ct, r.t_start);
    return 0;
}
