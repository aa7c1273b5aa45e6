/* lrv_replay_eval.h - the slow loop's classifier and the stereo labels it
 * learns from, against simulator ground truth, per pixel (host only; nothing
 * here feeds back into the loop).  Used by lrv-replay (seed figures 6.3, 6.4).
 *
 * Coordinates: window quads are pixel-edge (pyramid.h); pixel (u, v) is
 * taken at its centre, the pixel-edge point (u + 0.5, v + 0.5).
 *
 * Classifier image (lrv_rp_paint): every pixel that some pyramid window
 * covers is painted with the class of the window that owns it, so the
 * classifier is scored on every ground-truth pixel the pyramid reaches.
 * Row k's windows share one affine map (window j is window 0 moved 4j
 * pyramid columns), taken from the row's window of lowest col: pyramid
 * origin quad[0] (TL), x axis (quad[1] - quad[0]) / 25, y axis
 * (quad[3] - quad[0]) / 12 per pyramid pixel, x counted from column 0 of
 * the row (x_row = x + 4 col).  Row k reaches the pixel when
 * 4 col_min <= x_row < 4 col_max + 25 and 0 <= y < 12 (the union of its
 * windows).  The owning row is the reaching row whose anchor line
 * (pyramid.h: y = a = 6, the row's depth-c_k centre line; for the farthest
 * row, 6, y = a = 12, its bottom edge on the 112 m line) is nearest in units
 * of the row's extent on that side of the line: (a - y) / a above it,
 * (y - a) / (12 - a) below, ties to the nearer (lower) row; in it the
 * owning window is
 * the one whose centre column 4j + 12.5 is nearest x_row, ties to the lower
 * j, clamped to the row's first and last window (so a row's end pixels
 * belong to its end windows).  The owner's class is painted; an owner with
 * LRV_CLASS_NONE (or a missing col) leaves the pixel LRV_CLASS_NONE.  The pyramid's
 * nearest row is one 12-pixel window (80 image pixels) high around its
 * 6.6 m line: under the simulator's rig (f 390, 1 m up, 12 degrees down)
 * its bottom edge is at 4.0 m camera depth, so the image below it, the
 * ground closer than that (most of the 0-12 m band's pixels), is reached by
 * no window and never painted.  Under that rig the rows' ownership
 * boundaries fall at 9.5, 17.7, 28.1, 44.7, 71.1 and 112 m camera depth
 * (pyramid bands: 11, 17.5, 27.8, 44.2, 70.4, 112 m): row 0 gives up its
 * upper part to row 1 before its band edge, being 80 pixels high.
 *
 * Stereo-label image (lrv_rp_paint_tiles): what the supervisor's label of a
 * window says is taken to hold for the central tile of the rectangle it was
 * computed on, the same tile lrv-supervise scores (lrv_sup_eval.h):
 * sup_label_windows weighs the rectangle with a Gaussian of sigma a quarter
 * of its side, so the tile is the +-1 sigma core.  The rectangle is the
 * window's rect with w and h capped at K_GAUSS_MAX_TAPS around the same
 * centre (as sl_step labels it, slowloop.h step 5); its tile is columns
 * x + w/4 .. x + w/4 + w/2 - 1 and rows y + h/4 .. y + h/4 + h/2 - 1
 * (integer division).  Tiles of neighbouring windows overlap (a row's
 * windows step 4 of their 25 columns), so each pixel is given to the tile
 * whose centre is nearest in units of its half size: the least
 * ((u + 0.5 - cx) / (tw / 2))^2 + ((v + 0.5 - cy) / (th / 2))^2 (cx, cy the
 * tile's centre, pixel-edge), ties to the window earlier in the table (the
 * nearer row); every covered pixel is counted once.
 * Windows with class LRV_CLASS_NONE have no tile.
 *
 * Ground truth (lrv_rp_gt_range).  A pixel counts when its GT class is
 * traversable or lethal (not sky, not unknown) and its depth is finite and
 * > 0; its range is the horizontal body-frame distance hypot(x, y) of its GT
 * point: pixel centre (u, v) (lrv's pixel-centre convention, as cx, cy) at
 * optical depth z -> camera ((u - cx) z / fx, (v - cy) z / fy, z) ->
 * R_body_cam, t_body_cam.  Other pixels get range -1 and are not counted.
 *
 * Bands of that range: [0, 12), [12, 30), [30, 60), [60, 100), [100, inf) m.
 *
 * Error (lrv_rp_eval_frame): binarised, footline, obstacle, super-obstacle
 * = lethal, ground, super-ground = traversable (lrv_class_lethal), against
 * the GT class, over the counted GT pixels that the image covers (class
 * 0..4); coverage = covered / counted GT pixels of the frames.  Three
 * figures: the classifier image (cls), the stereo-label image (lab), and the
 * classifier on exactly the pixels the stereo labels cover (cls_on_lab: the
 * same pixels, so the two compare like for like).  Accumulated over frames
 * as pixel counts, so the overall error weighs every pixel equally; also by
 * the painted class (a footline window's tile holds the obstacle's foot and
 * the ground before it: about half its pixels are truly traversable).
 *
 * Adaptation (lrv_rp_adapt): see below. */
#ifndef LRV_REPLAY_EVAL_H
#define LRV_REPLAY_EVAL_H

#include <stdint.h>

#include "log/lrv_log.h"
#include "pyramid.h"
#include "sup.h"

#define LRV_RP_BANDS 5
#define LRV_RP_NEAR_BANDS 1           /* "near" = band 0 (0-12 m, the stereo's range); "far" = the rest */

typedef struct {
    int64_t px, wrong;                /* covered GT pixels, of them binarised wrong */
    int64_t band_px[LRV_RP_BANDS], band_wrong[LRV_RP_BANDS];
    int64_t class_px[LRV_CLASSES], class_wrong[LRV_CLASSES];   /* by painted class 0..4 */
    /* by ground truth: lethal GT pixels (of px) and of them called traversable (missed);
     * traversable GT pixels are px - gt_lethal, of them called lethal wrong - missed */
    int64_t gt_lethal, missed;
    int64_t band_gt_lethal[LRV_RP_BANDS], band_missed[LRV_RP_BANDS];
} lrv_rp_err_t;

typedef struct {
    int64_t frames;                   /* frames added */
    int64_t gt_px;                    /* counted GT pixels (traversable or lethal, with a range) */
    int64_t gt_band_px[LRV_RP_BANDS];
    lrv_rp_err_t cls;                 /* the classifier's painted output */
    lrv_rp_err_t lab;                 /* the stereo labels' tiles */
    lrv_rp_err_t cls_on_lab;          /* the classifier on the pixels the labels cover */
    lrv_rp_err_t floor;               /* every window its GT majority (lrv_rp_eval_floor) */
    lrv_rp_err_t trav;                /* everything the classifier covers called traversable */
} lrv_rp_eval_t;

/* Band 0..4 of a range in metres, -1 for a negative or NaN range. */
int lrv_rp_band(double range_m);
/* "0-12", "12-30", "30-60", "60-100", "100+"; "?" out of range. */
const char *lrv_rp_band_name(int band);

/* Classifier image: paints width x height cls_img (LRV_CLASS_NONE first) from n
 * windows and their classes cls[i] (win[i] and cls[i] belong together) by
 * ownership as above.  n <= 0 or NULL win/cls leaves it all LRV_CLASS_NONE. */
void lrv_rp_paint(const pyr_window_t *win, const uint8_t *cls, int n, int width, int height, uint8_t *cls_img);

/* The owning window of every pixel (index into win, -1 none): the same
 * ownership lrv_rp_paint paints by. */
void lrv_rp_paint_owner(const pyr_window_t *win, int n, int width, int height, int16_t *owner);

/* Two reference figures on the pixels the classifier's windows own (owner
 * from lrv_rp_paint_owner, n_win windows):
 *  floor  each window painted with the binarised ground-truth majority of
 *         the counted pixels it owns (ties traversable): the lowest error
 *         any one-class-per-window output can have under this painting,
 *         i.e. the share of error that is the windows' resolution and not
 *         the classifier;
 *  trav   every owned pixel called traversable: the error of a classifier
 *         that never says lethal (the lethal share of the covered pixels).
 * scratch: 2 * n_win int32.  Adds into acc->floor and acc->trav. */
void lrv_rp_eval_floor(const uint8_t *gt_cls, const float *range_m, const int16_t *owner, int n_win,
                       int n_pixels, int32_t *scratch, lrv_rp_eval_t *acc);

/* The rectangle sl_step labels for a window: rect with w, h capped at
 * K_GAUSS_MAX_TAPS around the same centre (and at least 1). */
sup_rect_t lrv_rp_label_rect(sup_rect_t r);

/* Stereo-label image: the central tiles of the labelled windows' label
 * rectangles as above.  dist is width * height floats of scratch.  n <= 0
 * or NULL win/cls/dist leaves it all LRV_CLASS_NONE. */
void lrv_rp_paint_tiles(const pyr_window_t *win, const uint8_t *cls, int n, int width, int height, uint8_t *lab_img,
                        float *dist);

/* Range image of a GT frame (width x height of cam; -1 where not counted).
 * Returns the number of counted pixels, or -1 if gt's size is not cam's. */
int64_t lrv_rp_gt_range(const sup_cam_t *cam, const lrv_gt_frame_t *gt, float *range_m);

/* Adds one frame: gt_cls (LRV_GT_*), range_m (from lrv_rp_gt_range), and
 * the classifier's and labels' images (either may be NULL: covering
 * nothing), n_pixels each. */
void lrv_rp_eval_frame(const uint8_t *gt_cls, const float *range_m, const uint8_t *cls_img,
                       const uint8_t *lab_img, int n_pixels, lrv_rp_eval_t *acc);
/* acc += one (pixel counts; frames too). */
void lrv_rp_eval_add(lrv_rp_eval_t *acc, const lrv_rp_eval_t *one);

/* wrong / px over bands lo..hi (inclusive, clamped to 0..4; 0, 4 is the
 * whole), 0 when nothing is covered there; and that pixel count. */
double lrv_rp_error(const lrv_rp_err_t *e, int lo, int hi);
int64_t lrv_rp_pixels(const lrv_rp_err_t *e, int lo, int hi);
/* Error of the pixels painted class cls (0..4), 0 when none or out of range. */
double lrv_rp_class_error(const lrv_rp_err_t *e, int cls);

/* The binarised confusion over bands lo..hi (clamped as lrv_rp_error), GT
 * lethal = positive: tp lethal called lethal, fn lethal called traversable,
 * fp traversable called lethal, tn traversable called traversable. */
typedef struct {
    int64_t tp, fn, fp, tn;
} lrv_rp_confusion_t;
lrv_rp_confusion_t lrv_rp_confusion(const lrv_rp_err_t *e, int lo, int hi);
/* From a confusion, as fractions:
 *  balanced error   (fn / (tp + fn) + fp / (fp + tn)) / 2, the mean of the
 *                   lethal and traversable error rates; a class with no GT
 *                   pixel is left out (the other's rate alone), 0 with none;
 *  lethal recall    tp / (tp + fn), 0 when there is no lethal GT pixel;
 *  lethal precision tp / (tp + fp), 0 when nothing is called lethal.
 * Calling everything traversable gives balanced error 0.5 whenever both
 * classes are present, however rare lethal is. */
double lrv_rp_balanced_error(const lrv_rp_confusion_t *c);
double lrv_rp_lethal_recall(const lrv_rp_confusion_t *c);
double lrv_rp_lethal_precision(const lrv_rp_confusion_t *c);

/* Median of n values (n <= LRV_RP_MEDIAN_MAX; even n: the mean of the
 * middle two); 0 for n <= 0 or n too large.  x is not changed. */
#define LRV_RP_MEDIAN_MAX 4096
double lrv_rp_median(const double *x, int n);

/* Adaptation after a change of world (lrv-replay LOG1 LOG2 ...): before[0 ..
 * nb - 1] are the per-frame errors of the world driven before the change,
 * after[0 .. na - 1] those after it (frames with ground truth, in order).
 *  pre_level: median of the last min(nb, level_frames) errors before;
 *  own_level: median of the last min(na, level_frames) errors after (the
 *             new world's own steady level: it may be inherently harder);
 *  to_pre:    the number of frames after the change before the first one
 *             whose error is <= factor * pre_level (0: the first frame
 *             after the change already is), -1 never;
 *  to_pre_sustained: the same for the first frame that begins `sustain`
 *             consecutive frames all within (-1 never, also when fewer
 *             frames remain);
 *  to_own, to_own_sustained: the same against factor * own_level;
 *  first_error: after[0]; peak_error: the largest error after.
 * Returns 0, or -1 (out zeroed, levels 0, counts -1) when nb or na is < 1,
 * either pointer is NULL, factor < 1 or level_frames < 1 or sustain < 1. */
typedef struct {
    int n_before, n_after;
    double pre_level, own_level, first_error, peak_error;
    int to_pre, to_pre_sustained, to_own, to_own_sustained;
} lrv_rp_adapt_t;
int lrv_rp_adapt(const double *before, int nb, const double *after, int na, double factor, int level_frames,
                 int sustain, lrv_rp_adapt_t *out);

#endif
