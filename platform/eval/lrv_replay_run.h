/* lrv_replay_run.h - the replay driver of lrv-replay (host only): the slow
 * loop (src/slowloop.h) over one or more logs in order, one loop per eye,
 * its state carried from each log into the next (the robot driving from one
 * world into another), with the per-pixel evaluation of lrv_replay_eval.h
 * per frame, per log and over the whole run.
 *
 * Records.  A 512x384 (LRV_RES_HIGH) stereo pair of an eye is run when the
 * next record of that eye's stream shows whether it has ground truth: an
 * LRV_REC_GT of the same eye and frame number following it pairs with it
 * (as in lrv-supervise); a pair without one is still run (it trains the
 * loop) but not evaluated.  Other resolutions and record types are passed
 * over.  A record the reader reports bad (CRC, truncation, unknown type:
 * lrv_log_next), a stereo or ground-truth record whose payload does not
 * decode, and a long-range stereo record of another size are each counted
 * as one bad record, reported on stderr unless cfg.quiet_records, and
 * skipped; every intact record is still used.
 *
 * State across logs.  The first log's calibration initialises each eye's
 * loop; every later log must carry the same calibration (lrv_rig_cam of its
 * header equal field for field) or it is refused (LRV_ERR_ARG, nothing
 * run): the loop's rig cannot change under it.  The loop's clock runs on
 * across logs: a log's capture times (its stereo records' t_ns) are shifted
 * so that its first long-range frame comes LRV_RP_LOG_GAP_NS after the last
 * frame of the log before (samples expire and planes are held by time,
 * slowloop.h), and the log's own frame numbers are kept for the report.
 * Each frame's pose is the log's last measured pose record before it
 * (LRV_REC_POSE .measured, never the truth; invalid until one is seen).
 *
 * Per-frame series (lrv_rp_frame_stat_t): one entry per log and frame
 * number, the eyes of that frame pooled (pixel counts added), in the order
 * frames were first seen.  Its error is the classifier's over the covered
 * GT pixels of the frame's evaluated eyes; entries with no covered pixel
 * (no ground truth, or no pyramid) have no error and are left out of the
 * adaptation figures (lrv_rp_run_adapt).
 *
 * Time per frame: sl_step alone (stereo included), wall clock, one thread.
 * Memory: lrv_rp_run_t is about 25 MB, caller-owned (static). */
#ifndef LRV_REPLAY_RUN_H
#define LRV_REPLAY_RUN_H

#include <stdint.h>

#include "eval/lrv_replay_eval.h"
#include "log/lrv_log.h"
#include "slowloop.h"

#define LRV_RP_W 512
#define LRV_RP_H 384
#define LRV_RP_MAX_LOGS 64
#define LRV_RP_MAX_SUP_SET 16            /* --set overrides of the supervisor, most */
#define LRV_RP_MAX_SERIES 20000          /* frames over all logs (each eye's pooled) */
#define LRV_RP_MAX_TIMES 200000          /* frame-eyes timed for the median */
#define LRV_RP_ADAPT_FACTOR 1.2          /* "back within 1.2x" */
#define LRV_RP_ADAPT_LEVEL 5             /* level = median of the last 5 frames */
#define LRV_RP_ADAPT_SUSTAIN 3           /* sustained: 3 consecutive frames within */
#define LRV_RP_LOG_GAP_NS INT64_C(500000000)  /* from one log's last frame to the next's first: 2 Hz */

typedef struct {
    int features;                        /* sl_features_t */
    int fixed_w0;                        /* 1: weights stay W0, no online learning */
    int eye_mask;                        /* 1 left, 2 right, 3 both */
    int max_frames;                      /* per eye and log; <= 0: all */
    const k_convfeat_weights_t *conv;    /* for SL_FEATURES_CONV */
    const k_rbf_model_t *rbf;            /* for SL_FEATURES_RBF (built) */
    const k_logreg_weights_t *w0;        /* default weights */
    int quiet_records;                   /* 1: count bad records without a line each */
    int32_t lr_q0_31, decay_q0_31;           /* SGD learning rate and decay toward W0, Q0.31; <= 0: sl_cfg_default's */
    float label_max_m;                   /* > 0: sl_cfg_t.label_max_range_m; 0: sl_cfg_default's */
    int teacher;                         /* lrv_rp_teacher_t: whose labels the loop learns from */
    int n_sup_set;                       /* supervisor overrides (lrv_sup_set.h), applied in order */
    const char *sup_set_key[LRV_RP_MAX_SUP_SET];   /* "name=..." (the part before '=' names it) */
    long sup_set_val[LRV_RP_MAX_SUP_SET];
} lrv_rp_run_cfg_t;

/* Teachers (diagnosis only, lrv-replay --teacher; the robot has only the
 * supervisor).  The oracles label a window by the ground-truth majority of
 * the counted pixels of its label tile (the central w/2 x h/2 of its label
 * rectangle, the tile the stereo labels are scored on): lethal > traversable
 * super-obstacle, else super-ground (p one-hot, G or O 1); no counted pixel,
 * or a frame without ground truth: no label.
 *  LRV_RP_TEACHER_STEREO      the supervisor's labels (the default);
 *  LRV_RP_TEACHER_ORACLE      the oracle on exactly the windows the
 *                             supervisor labelled (same coverage, no label
 *                             noise beyond the tile's resolution);
 *  LRV_RP_TEACHER_ORACLE_ALL  the oracle on every window of a supervised
 *                             frame (with label_max_m 1000: out to the
 *                             horizon, what the features and classifier can
 *                             do with perfect, complete labels).
 * With an oracle the "stereo labels" of the report are the oracle's, so their
 * error is the tiles' own floor. */
typedef enum { LRV_RP_TEACHER_STEREO = 0, LRV_RP_TEACHER_ORACLE = 1, LRV_RP_TEACHER_ORACLE_ALL = 2 } lrv_rp_teacher_t;

/* Counters of a log or of the whole run. */
typedef struct {
    int64_t frames;                      /* frame-eyes run (sl_step called) */
    int64_t frames_supervised, frames_trained, frames_gt, frames_failed, frames_no_pyramid;
    int64_t bad_records;
    lrv_rp_eval_t ev;
} lrv_rp_totals_t;

/* One frame-eye as it was run, for the caller's per-frame report. */
typedef struct {
    int log, eye;
    uint32_t frame;                      /* the log's frame number */
    lrv_status_t status;                 /* sl_step's */
    double ms;
    const sl_out_t *out;                 /* valid when status is LRV_OK */
    int n_win;                           /* windows of out's points (0 without a pyramid) */
    const pyr_window_t *win;
    int live;                            /* live samples after the frame, all classes */
    const uint8_t *left_rgb;             /* W x H x 3 */
    const uint8_t *cls_img, *lab_img;    /* W x H, lrv_rp_paint / lrv_rp_paint_tiles */
    const lrv_gt_frame_t *gt;            /* NULL: not evaluated */
    const lrv_rp_eval_t *eval;           /* this frame-eye's figures (zero without gt) */
} lrv_rp_frame_t;

/* Nonzero return stops the run (lrv_rp_run_log returns LRV_ERR_STATE). */
typedef int (*lrv_rp_frame_fn)(void *ctx, const lrv_rp_frame_t *f);

typedef struct {
    int log;                             /* index of the log in the run */
    uint32_t frame;                      /* the log's frame number */
    int eyes, eyes_gt, eyes_supervised, eyes_trained;
    int32_t live;                        /* live samples after the frame, summed over eyes */
    double conf_sum;                     /* learning confidence (0..1) summed over the eyes that have one */
    int n_conf;
    int64_t gt_px;                       /* counted GT pixels */
    int64_t px, wrong;                   /* classifier, covered pixels */
    int64_t near_px, near_wrong;         /* ... band 0 */
    int64_t lab_px, lab_wrong;           /* stereo labels */
    int64_t onlab_px, onlab_wrong;       /* the classifier on the labels' pixels */
} lrv_rp_frame_stat_t;

typedef struct {
    lrv_rp_run_cfg_t cfg;
    int n_logs;
    const char *logs[LRV_RP_MAX_LOGS];   /* paths as given (the caller's strings) */
    int eye_ready[2];
    sup_cam_t cam[2];                    /* each eye's rig, from the first log */
    lrv_rp_totals_t total, per_log[LRV_RP_MAX_LOGS];
    int n_series, series_dropped;
    lrv_rp_frame_stat_t series[LRV_RP_MAX_SERIES];
    int n_times;
    double times[LRV_RP_MAX_TIMES];
    char err[256];                       /* why lrv_rp_run_log refused a log */
    /* working state */
    sl_state_t sl[2];
    sl_out_t out;
    uint8_t left[2][LRV_RP_W * LRV_RP_H * 3], right[2][LRV_RP_W * LRV_RP_H * 3];
    int64_t t_offset_ns;                 /* added to this log's record times */
    int64_t t_last_ns;                   /* the loop's latest capture time, INT64_MIN before any */
    int t_log_set;                       /* this log's offset is fixed (its first frame seen) */
    lrv_vehicle_pose_t pose;             /* the log's last measured pose record */
    uint8_t cls_img[LRV_RP_W * LRV_RP_H], lab_img[LRV_RP_W * LRV_RP_H];
    float dist[LRV_RP_W * LRV_RP_H], range[LRV_RP_W * LRV_RP_H];
    uint8_t wcls[SL_MAX_POINTS], wlab[SL_MAX_POINTS];
    int16_t owner[LRV_RP_W * LRV_RP_H];  /* lrv_rp_paint_owner */
    const lrv_gt_frame_t *teach_gt;      /* the frame the teacher labels from (NULL: none) */
    int range_ok;                        /* range holds teach_gt's */
    int32_t floor_scratch[2 * SL_MAX_POINTS];
    lrv_log_reader_t reader;
} lrv_rp_run_t;

/* Starts a run: no log yet.  LRV_ERR_ARG on NULL or a bad cfg (eye_mask
 * not 1..3, the extractor's weights or w0 missing). */
lrv_status_t lrv_rp_run_init(lrv_rp_run_t *r, const lrv_rp_run_cfg_t *cfg);

/* Replays the log at path (the string must outlive r) with the loops'
 * state carried over from the logs before it; fn (may be NULL) sees every
 * frame-eye.  LRV_OK when the log was read to its end (bad records
 * skipped and counted); the reader's status when it does not open
 * (lrv_log_reader_open: LRV_ERR_IO, _FORMAT, ...), LRV_ERR_SIZE when
 * a chosen eye's long-range calibration is not 512x384, LRV_ERR_ARG when its
 * calibration differs from the first log's, LRV_ERR_RANGE past
 * LRV_RP_MAX_LOGS (r->err says why; nothing of that log is counted); the
 * slow loop's init error; LRV_ERR_STATE when fn stopped the run or the loop
 * failed in a way that leaves it unusable (the log's frames up to there are
 * counted). */
lrv_status_t lrv_rp_run_log(lrv_rp_run_t *r, const char *path, lrv_rp_frame_fn fn, void *ctx);

/* Median sl_step time of the run's frame-eyes, ms (0 when none). */
double lrv_rp_run_ms_median(const lrv_rp_run_t *r);

/* Classifier error of a series entry, -1 when it has no covered pixel. */
double lrv_rp_frame_error(const lrv_rp_frame_stat_t *f);
double lrv_rp_frame_label_error(const lrv_rp_frame_stat_t *f);   /* -1 when no label pixel */

/* Adaptation at the change into log `change` (1 .. n_logs - 1): lrv_rp_adapt
 * of the errors of log change - 1's evaluated frames and then log change's,
 * with LRV_RP_ADAPT_FACTOR, _LEVEL and _SUSTAIN.  -1 (out as lrv_rp_adapt
 * leaves it) when change is out of range or a side has no evaluated frame. */
int lrv_rp_run_adapt(const lrv_rp_run_t *r, int change, lrv_rp_adapt_t *out);

#endif
