/* lrv_sup_eval.h - the stereo supervisor against simulator ground truth, and
 * its pictures (host only; nothing here feeds back into the supervisor).
 *
 * Measured per frame and accumulated over frames, within range_m (12 m):
 *  - plane error: mean |distance| from the true ground surface (ground-truth
 *    depth of traversable pixels, lifted to the body frame through the
 *    calibration) to the nearest fitted plane; and plane 0's height at the
 *    body origin (the true ground under the robot is z = 0 there) and tilt;
 *  - point split: stereo points on truly traversable ground that were called
 *    obstacle (the false-obstacle rate), and truly lethal points called ground;
 *  - labels: every pixel of the central tile of each labelled window whose
 *    centre lies within range_m, binarised (footline, obstacle,
 *    super-obstacle = lethal) against the ground-truth class of the pixel;
 *    and per window, against the majority class of its tile. */
#ifndef LRV_SUP_EVAL_H
#define LRV_SUP_EVAL_H

#include <stdint.h>

#include "log/lrv_log.h"
#include "sup.h"

typedef struct {
    int64_t frames, frames_supervised;
    double plane_abs_sum_m;  int64_t plane_n;      /* true ground points to nearest plane */
    double origin_abs_sum_m, tilt_sum_deg;  int64_t origin_n;
    int64_t pts_trav, pts_trav_obst;               /* false obstacles */
    int64_t pts_lethal, pts_lethal_ground;         /* missed obstacles */
    int64_t missed_plane0, missed_facet, missed_filtered;   /* ... ground by plane 0, a further plane, the filter */
    int64_t label_px, label_px_wrong;              /* labelled tile pixels */
    int64_t windows, windows_labelled, windows_wrong;
    int64_t class_windows[LRV_CLASSES];
    int64_t class_px[LRV_CLASSES], class_px_wrong[LRV_CLASSES];   /* labelled tile pixels by class 0..4 */
    int64_t gt_px;                                 /* GT traversable+lethal pixels within range */
} lrv_sup_eval_t;

/* Adds one frame.  gt must be the left view of the same eye and frame;
 * labels[i] belongs to win[i]. */
void lrv_sup_eval_frame(const sup_state_t *s, const sup_out_t *out, const sup_window_t *win,
                        const sup_label_t *labels, int n, const lrv_gt_frame_t *gt, double range_m,
                        lrv_sup_eval_t *acc);

double lrv_sup_eval_ratio(int64_t num, int64_t den);   /* num/den, 0 when den is 0 */

/* Paints each window's central tile with its class (LRV_CLASS_NONE elsewhere),
 * bottom rows first so nearer windows win overlaps. */
void lrv_sup_paint_labels(const sup_window_t *win, const sup_label_t *labels, int n, int width, int height,
                          uint8_t *cls_img);

/* Colours: the five classes over a dimmed image (seed figure 4.9 style:
 * greens traversable, pink footline, reds obstacle); base may be NULL. */
void lrv_sup_vis_classes(const uint8_t *cls_img, const uint8_t *base_rgb, int n_pixels, uint8_t *rgb);
/* Point maps: ground points coloured by their plane (blue, cyan, yellow),
 * points the moments filter moved in white, obstacle points red, footline
 * cells magenta, no point: the dimmed image. */
void lrv_sup_vis_points(const uint8_t *flags, const uint8_t *plane_px, const uint8_t *base_rgb, int n_pixels,
                        uint8_t *rgb);
/* Disparity (Q12.4) on the turbo ramp over 0..max_disp, invalid black. */
void lrv_sup_vis_disparity(const int16_t *disp_q11_4, int n_pixels, int max_disp, uint8_t *rgb);

#endif
