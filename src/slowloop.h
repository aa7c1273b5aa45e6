/* slowloop.h - the long-range slow loop of one eye (seed 4.6, SPEC 4): the
 * stereo supervisor labels the near windows, five logistic regressions learn
 * from them online, and every window of the pyramid out to the horizon is
 * classified and mapped to body-frame ground coordinates.
 *
 * Per frame (sl_step), one eye's rectified stereo pair with its capture time
 * and the measured pose it was taken at (sl_in_t):
 *  1. sup_step on the pair.  The frame is "supervised" when the supervisor
 *     says so (enough points and a valid plane 0).  Then sup_stereo_points
 *     (sup.h) with cfg.stereo_pts gives out->stereo: the supervisor's ground
 *     and obstacle points 4..12 m, one per 20 cm vehicle-frame cell, for
 *     the short-range maps (srmap.h, docs/nav.md).
 *  2. The ground plane for the pyramid: plane 0 of a supervised frame; on a
 *     frame that is not supervised the last supervised plane 0 while the
 *     frame is at most cfg.plane_hold_ns after the frame it came from, then
 *     cfg.default_plane (the rig's nominal ground, z = 0 in the body frame
 *     by default).
 *  3. pyr_step on the left image: 7 rows of Q5.10 YUV and the window table.
 *     A plane the pyramid refuses (LRV_ERR_RANGE) gives an empty output
 *     (out->pyr_status says so); the frame still counts and nothing trains.
 *  4. Features of every window (sl_features):
 *     SL_FEATURES_CONV  k_convfeat_s16 over each row; window j of row k is
 *                       feature vector j (pyramid.h and k_convfeat_s16.h
 *                       agree on the columns 4j .. 4j + 24).
 *     SL_FEATURES_RBF   k_rbf_u8 on the window's central 10x10 of u8 Y, U, V
 *                       planes made from the row's Q5.10 planes (pyramid.c
 *                       keeps only Q5.10), columns 4j + 7 .. 4j + 16, rows
 *                       1 .. 10.  Mapping: pyramid.h's
 *                       pyr_u8_of_y_q5_10, Y u8 = clamp(round(Y' * 128),
 *                       0, 255) with Y' the contrast-normalised Q5.10 value,
 *                       and pyr_u8_of_uv_q5_10, U, V u8 = clamp(q / 4 + 128,
 *                       0, 255), the inverse of the pyramid's (u - 128) * 4
 *                       (lrv-dataset's rbf_u8.npy uses the same functions).
 *  5. If supervised and the pyramid succeeded: sup_label_windows on every
 *     window's image rectangle (rect, with w and h capped at
 *     K_GAUSS_MAX_TAPS around the same centre, the supervisor's limit).
 *     Windows flagged PYR_WIN_OFF_IMAGE never give samples (their pixels
 *     are mostly replicated border), nor do windows whose centre ground
 *     point is beyond cfg.label_max_range_m (15 m by default) or off the
 *     plane.  Every other window with a label (cls != LRV_CLASS_NONE) enters
 *     the ring buffer of its class with its feature vector, label, p vector
 *     (UQ1.15) and capture time.  out->n_labelled counts every labelled
 *     window.
 *  6. Expiry and capacity, by time: a sample added from the frame captured
 *     at t is live in every frame captured before t + cfg.expire_ns and is
 *     removed at the start of the first frame captured at or after it,
 *     supervised or not (the seed's "20 frames" at 2 Hz is the default
 *     10 s).  Frames are numbered by the sl_step calls that pass the
 *     argument checks (0, 1, ...), for the output only.  A full buffer
 *     (ring_cap samples, <= SL_RING_CAP = 1000) drops its oldest sample for
 *     each new one.
 *  7. Training (sl_train), supervised frames only and not with fixed_w0:
 *     one epoch of k_logreg_sgd_s16 over every live sample of every buffer,
 *     target and mask from k_logreg_target(label, t): t is the rule
 *     output Y of seed table 4.2 for the label (sup.h), i.e. 1.0 for
 *     super-ground, footline and super-obstacle, the window's G for ground
 *     and its O for obstacle (Q15 * 2; k_logreg_s16.h's intent), not the
 *     normalised p vector, whose share of a super-ground label is only
 *     1 / (1 + G) ~ 0.5 because rule 2 holds too; the mask is the modified
 *     one-against-the-rest rule.  Order: within a buffer
 *     oldest to newest; the five buffers are merged by relative position,
 *     sample i of a buffer of n taking the key (2i + 1) / (2n) (compared
 *     exactly as (2i + 1) n' < (2i' + 1) n in int64, ties to the lower
 *     class), so every class is spread evenly over the epoch and each
 *     class's newest samples come near its end.  Deterministic.
 *  8. Classification (sl_classify): k_logreg_forward_s16 of every window
 *     with the current weights, supervised or not; cls = argmax (ties to the
 *     lower class; classes lrv_class.h).
 *
 * Output point of a window (body frame = vehicle frame, metres): pyramid's
 * `ground` (the footline point, bottom edge at the centre column) when the
 * classified class is lethal (footline, obstacle, super-obstacle: an
 * obstacle stands where its window's bottom meets the ground, and the ray
 * through the window centre passes over it to ground behind it), else
 * `centre` (the ground patch the window shows).  Both lie on the pyramid's
 * plane; far/no-ground windows carry the pyramid's flags.
 *
 * Learning confidence (out->conf_uq0_16, Q0.16, 0..65535): the share of the
 * last epoch's samples whose forward pass (taken by k_logreg_sgd_s16 just
 * before its update) has its argmax on the sample's label, 65535 for all;
 * seed 4.6's loss needs a log, which flight code must not take.  With
 * fixed_w0 the same share is measured with W0 on the live samples (a
 * forward-only epoch).  It is carried over unchanged from the last epoch
 * on frames that run none (out->conf_samples = 0 then, conf_frame and
 * conf_t_ns the frame it is from; -1 before any epoch).
 *
 * Formats: features int16 Q1.14; weights Q8.23 (k_logreg_s16.h, every
 * update clamped to +-K_LOGREG_W_MAX); likelihoods uint16 Q0.16; supervisor
 * p Q15.  Floats only for the per-frame geometry copied from the pyramid.
 *
 * Interfaces (ready for a transport): sl_out_t is fixed size with explicit
 * padding and no pointers (sizes checked below); it carries the input's
 * stamp and pose, so a consumer in another process places the points in
 * the world at the pose they were computed at, not its own later one.  The
 * only pointers in sl_in_t are the two camera images, read during the step
 * only.  Accessors copy out (sl_weights_copy, sl_ring_sample_copy,
 * sl_telemetry); nothing returns a pointer into the state.
 *
 * Telemetry: each sl_step is counted and timed by cfg.clock against
 * cfg.period_ns (SPEC 3: 500 ms), overruns and failed LRV_ASSERTs counted;
 * the supervisor, its plane fit and the pyramid keep their own (sl_init
 * gives them sl's clock); sl_telemetry copies all four out.
 *
 * Bad input: NULL or a size other than cfg.sup.cam's is a negative status
 * and changes nothing (the frame is not counted); so is a capture time not
 * after the previous frame's (LRV_ERR_RANGE: time runs forward, or expiry
 * would be meaningless).  Frame numbers end at INT32_MAX - 1 (3.4 years at
 * 20 Hz); sl_step then returns LRV_ERR_RANGE (re-init).  Noise or saturated
 * images are either not supervised (no training) or give labels the loop
 * learns from within the clamps; outputs are integers, never NaN.
 *
 * Memory: sl_state_t is caller-owned, static (about 8.8 MiB: the
 * supervisor's maps, five 1000-sample buffers, the pyramid; `make ram`
 * measures it; the bound is checked below); sl_out_t is caller-owned.
 * Nothing allocates; every loop is bounded by compile-time sizes.  cfg's
 * weight pointers must stay valid and unchanged while the state is used;
 * W0 is copied into the state.  Timing: platform/timing/lrv_timing_slowloop.c. */
#ifndef LRV_SLOWLOOP_H
#define LRV_SLOWLOOP_H

#include <stddef.h>
#include <stdint.h>

#include "k_convfeat_s16.h"
#include "k_logreg_s16.h"
#include "k_rbf_u8.h"
#include "lrv_class.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "pyramid.h"
#include "sup.h"

#define SL_RING_CAP        1000               /* samples per class buffer, most */
#define SL_PERIOD_NS       INT64_C(500000000) /* the slow loop's period, 2 Hz (SPEC 3) */
#define SL_EXPIRE_NS       INT64_C(10000000000)  /* default sample lifetime: 20 frames at 2 Hz */
#define SL_PLANE_HOLD_NS   INT64_C(5000000000)   /* default plane hold: 10 frames at 2 Hz */
#define SL_MAX_EXPIRE_NS   INT64_C(3600000000000) /* bound on expire_ns and plane_hold_ns: 1 h */
#define SL_MAX_POINTS      PYR_MAX_WINDOWS    /* 854 */
#define SL_MAX_STEREO      11264              /* stereo points (the default band's bound is 10364) */
#define SL_FEATURES        K_LOGREG_FEATURES  /* 100 */
#define SL_CONV_SCRATCH    K_CONVFEAT_S16_BUFFER_SIZE(PYR_MAX_W)

typedef enum { SL_FEATURES_CONV = 0, SL_FEATURES_RBF = 1 } sl_features_t;

typedef struct {
    sup_cfg_t sup;                   /* supervisor; sup.cam is the rig of both stages */
    pyr_cfg_t pyr;                   /* pyramid; its cam is replaced by sup.cam */
    int features;                    /* sl_features_t */
    const k_convfeat_weights_t *conv;   /* required for SL_FEATURES_CONV */
    const k_rbf_model_t *rbf;           /* required for SL_FEATURES_RBF (built by k_rbf_model_init) */
    const k_logreg_weights_t *w0;       /* default weights, required; copied */
    k_logreg_sgd_params_t sgd;       /* learning rate and decay toward W0 per sample */
    int fixed_w0;                    /* 1: weights stay W0, no training */
    int ring_cap;                    /* 1..SL_RING_CAP (default 1000) */
    int64_t expire_ns;               /* sample lifetime, 1 ns..SL_MAX_EXPIRE_NS (default SL_EXPIRE_NS) */
    int64_t plane_hold_ns;           /* a supervised plane 0 is reused this long, 0..SL_MAX_EXPIRE_NS
                                        (default SL_PLANE_HOLD_NS) */
    float label_max_range_m;         /* > 0: only windows whose centre ground point is within this
                                        horizontal range give samples; 0 none (0..1000; default 15) */
    k_plane_t default_plane;         /* when no supervised plane is held (default z = 0) */
    lrv_clock_t clock;               /* times every step for the telemetry (default none) */
    int64_t period_ns;               /* a step's budget for the telemetry (default SL_PERIOD_NS) */
    sup_stereo_params_t stereo_pts;  /* the stereo points of out->stereo (sup_stereo_params_default:
                                        4..12 m, one per 20 cm cell); sup_stereo_max_points of them
                                        must be at most SL_MAX_STEREO */
} sl_cfg_t;

/* Defaults: sup_cfg_default, pyr_cfg_default, conv features, lr 2^-4
 * (Q0.31 2^27) and decay 2^-10 per sample (2^21), label_max_range_m 15 m
 * (the supervisor's max_range_m), ring_cap 1000, expire 10 s, hold 5 s,
 * default plane n = (0, 0, 1), d = 0, no clock, period 500 ms; weight
 * pointers NULL and sup.cam
 * zeroed: the caller fills them in.  How lr, decay and label_max_range_m
 * were chosen (training worlds only): docs/tuning/slowloop.md. */
void sl_cfg_default(sl_cfg_t *cfg);
/* Which field of cfg is invalid (sl's own fields; sup_cfg_check and
 * pyr_cfg_check for the rest), or NULL. */
const char *sl_cfg_check(const sl_cfg_t *cfg);

typedef struct {
    int16_t x[SL_FEATURES];          /* features, Q1.14 */
    uint16_t p_uq1_15[LRV_CLASSES];  /* supervisor's p vector */
    uint16_t reserved;               /* 0 */
    uint32_t t_uq1_16;               /* positive target: the rule output of the label */
    int64_t t_ns;                    /* capture time of the frame it was added from */
    uint8_t label;                   /* lrv_class_t 0..4 */
    uint8_t reserved2[7];            /* 0 */
} sl_sample_t;

typedef struct {
    int32_t head;                    /* index of the oldest sample */
    int32_t count;                   /* live samples, 0..ring_cap */
    sl_sample_t s[SL_RING_CAP];
} sl_ring_t;

typedef struct {
    float xyz[3];                    /* body m: ground or centre, see above */
    uint16_t p_uq0_16[LRV_CLASSES];  /* likelihoods */
    uint8_t cls;                     /* classified, lrv_class_t 0..4 */
    uint8_t label;                   /* supervisor's label this frame, LRV_CLASS_NONE if none */
    uint8_t used_ground;             /* 1: xyz is the footline point, 0: the centre point */
    uint8_t pyr_flags;               /* PYR_WIN_* */
    int8_t row;                      /* pyramid row 0..6 */
    uint8_t reserved;                /* 0 */
    int16_t col;                     /* window index in the row */
    uint16_t reserved2;              /* 0 */
} sl_point_t;

/* An external teacher (evaluation tools only; NULL on the robot): called in
 * step 5 right after sup_label_windows with the n label rectangles and
 * their supervisor labels, it may rewrite any label (cls, p_uq1_15, g, o;
 * LRV_CLASS_NONE: no label) before the samples are taken; the range and
 * off-image rules still apply.  Nonzero return: the frame fails
 * (LRV_ERR_STATE).  lrv-replay --teacher uses it to train on ground-truth
 * labels and so separate the labels' share of the error from the rest. */
typedef int (*sl_teacher_fn)(void *ctx, const sup_rect_t *rects, int n, sup_label_t *labels);

typedef struct {
    lrv_stamp_t stamp;               /* capture time (strictly increasing) and the eye's frame count */
    lrv_vehicle_pose_t pose;         /* measured pose at capture; copied to the output */
    int32_t width, height;           /* must be cfg.sup.cam's */
    const uint8_t *left_rgb, *right_rgb;   /* rectified, width * height * 3, read during the step */
    sl_teacher_fn teacher;           /* NULL: the supervisor's labels (the robot) */
    void *teacher_ctx;
} sl_in_t;

enum { SL_PLANE_FITTED = 0, SL_PLANE_HELD = 1, SL_PLANE_DEFAULT = 2 };

typedef struct {
    lrv_stamp_t stamp;               /* the input's */
    lrv_vehicle_pose_t pose;         /* the pose the points were computed at (the input's) */
    int32_t frame;                   /* this frame's number */
    uint8_t supervised;              /* 1: the supervisor labelled this frame */
    uint8_t sup_reason;              /* sup_reason_t: why not (SUP_REASON_OK when supervised) */
    uint8_t plane_source;            /* SL_PLANE_FITTED (this frame's plane 0), _HELD, _DEFAULT */
    uint8_t trained;                 /* 1: an SGD epoch ran this frame */
    k_plane_t plane;                 /* the plane the pyramid used */
    int32_t pyr_status;              /* pyr_step's lrv_status_t (LRV_ERR_RANGE: degenerate plane) */
    int32_t n_labelled;              /* windows labelled this frame */
    int32_t n_added[LRV_CLASSES];    /* samples added this frame per class */
    int32_t n_expired;               /* samples expired at the start of this frame */
    int32_t n_live[LRV_CLASSES];     /* live samples per class after adding */
    int32_t conf_samples;            /* samples of this frame's epoch (0: none ran) */
    int64_t conf_t_ns;               /* capture time of the frame the confidence is from, -1 none */
    int32_t conf_frame;              /* number of that frame, -1 none yet */
    uint16_t conf_uq0_16;            /* learning confidence */
    uint16_t reserved;               /* 0 */
    int32_t n_points;                /* = the pyramid's window count */
    int32_t reserved2;               /* 0 */
    sl_point_t pts[SL_MAX_POINTS];
    /* The supervisor's stereo ground and obstacle points (docs/nav.md), vehicle frame, at the
     * input's pose: sup_stereo_points with cfg.stereo_pts on this frame (step 1), 0 when the
     * frame was not supervised or sup_step failed.  Added after pts: every field above is as
     * it was without them. */
    int32_t n_stereo;                /* points in stereo, 0..SL_MAX_STEREO */
    int32_t reserved3;               /* 0 */
    nav_point_t stereo[SL_MAX_STEREO];
} sl_out_t;

_Static_assert(sizeof(sl_sample_t) == 232, "sl_sample_t layout");
_Static_assert(sizeof(sl_point_t) == 32, "sl_point_t is a 32-byte record");
_Static_assert(offsetof(sl_out_t, conf_t_ns) % 8 == 0 && offsetof(sl_out_t, pts) == 168,
               "sl_out_t header layout: the same on every target");
_Static_assert(offsetof(sl_out_t, n_stereo) == 168 + SL_MAX_POINTS * sizeof(sl_point_t) &&
                   offsetof(sl_out_t, stereo) % 8 == 0,
               "sl_out_t stereo points after the windows' points");
_Static_assert(sizeof(sl_out_t) == 168 + SL_MAX_POINTS * sizeof(sl_point_t) + 8 + SL_MAX_STEREO * sizeof(nav_point_t),
               "sl_out_t has no hidden padding");

/* What sl_telemetry gives: the slow loop's own and its stages'. */
typedef struct {
    lrv_telemetry_t sl, sup, gp, pyr;
} sl_telemetry_t;

typedef struct {
    sl_cfg_t cfg;
    int ready;
    int32_t frame;                   /* next frame number */
    int64_t last_t_ns;               /* capture time of the last frame, INT64_MIN before any */
    lrv_telemetry_t tel;
    k_logreg_weights_t w0, w;        /* default and current weights */
    sup_state_t sup;
    pyr_state_t pyr;
    sup_out_t sup_out;
    pyr_out_t pyr_out;
    int pyr_valid;
    int have_plane;
    int64_t plane_t_ns;              /* capture time of the frame the held plane is from */
    k_plane_t plane;                 /* last supervised plane 0 */
    int n_win;                       /* windows of the last pyramid */
    int16_t feat[SL_MAX_POINTS][SL_FEATURES];
    sup_rect_t rect[SL_MAX_POINTS];
    sup_label_t lab[SL_MAX_POINTS];
    uint16_t p[SL_MAX_POINTS][K_LOGREG_CLASSES];
    sl_ring_t ring[LRV_CLASSES];
    uint16_t conf_uq0_16;
    int32_t conf_frame, conf_samples;
    int64_t conf_t_ns;
    uint32_t conv_scratch[(SL_CONV_SCRATCH + 3) / 4];
    k_ctx_t ctx;                     /* over conv_scratch, made in sl_init: every kernel's ctx */
    uint8_t y8[PYR_ROW_H * PYR_MAX_W], u8[PYR_ROW_H * PYR_MAX_W], v8[PYR_ROW_H * PYR_MAX_W];
} sl_state_t;

/* Validates cfg, initialises the supervisor and pyramid, copies W0 into the
 * weights.  LRV_ERR_ARG on NULL (s, cfg, cfg->w0, or the chosen extractor's
 * weights), LRV_ERR_RANGE on a bad field (sl_cfg_check), LRV_ERR_STATE on
 * an RBF model not built; sup_init's and pyr_init's errors as they are.
 * s is not ready on error. */
lrv_status_t sl_init(sl_state_t *s, const sl_cfg_t *cfg);

/* One frame as above.  LRV_OK with out filled (whether or not the frame was
 * supervised or the pyramid had a plane); LRV_ERR_ARG on NULL, LRV_ERR_SIZE
 * on a size other than cfg.sup.cam's, LRV_ERR_STATE before sl_init,
 * LRV_ERR_RANGE for a capture time not after the last frame's or once the
 * frame numbers are used up (nothing changes on these); any other negative
 * status is a stage's failure (the
 * state stays consistent: the frame is counted, nothing trained).  Never
 * allocates. */
lrv_status_t sl_step(sl_state_t *s, const sl_in_t *in, sl_out_t *out);

/* The stages sl_step runs, exposed for the timing entry and tools; each may
 * be called again.  sl_features and sl_classify work on the last pyramid
 * (LRV_ERR_STATE when the last frame had none); sl_train needs only
 * sl_init.  sl_features recomputes every window's features;
 * sl_train runs one epoch over the live samples (forward-only with
 * fixed_w0) and sets the confidence; sl_classify classifies every window
 * and fills out's points (not its other fields). */
lrv_status_t sl_features(sl_state_t *s);
lrv_status_t sl_train(sl_state_t *s, int32_t *n_samples);
lrv_status_t sl_classify(sl_state_t *s, sl_out_t *out);

/* The rectangle step 5 labels for a window's image rectangle r: w and h
 * capped at K_GAUSS_MAX_TAPS around the same centre, and at least 1. */
sup_rect_t sl_label_rect(sup_rect_t r);

/* Live samples of class cls (0..4), -1 for a bad argument. */
int sl_ring_count(const sl_state_t *s, int cls);
/* A copy of sample i (0 = oldest) of class cls's buffer.  LRV_ERR_ARG on
 * NULL, LRV_ERR_STATE before sl_init, LRV_ERR_RANGE for cls or i out of
 * range (out untouched). */
lrv_status_t sl_ring_sample_copy(const sl_state_t *s, int cls, int i, sl_sample_t *out);
/* A copy of the current weights (W0 with fixed_w0); errors as above. */
lrv_status_t sl_weights_copy(const sl_state_t *s, k_logreg_weights_t *out);
/* A copy of the four modules' telemetry; LRV_ERR_ARG on NULL. */
lrv_status_t sl_telemetry(const sl_state_t *s, sl_telemetry_t *out);

_Static_assert(sizeof(sl_state_t) <= ((size_t)10 << 20), "one eye's slow loop fits in 10 MiB of static RAM");

#endif
