/* fastloop.h - the fast loop of one eye (SPEC 3, seed table 4.1,
 * docs/nav.md): the 160x120 stereo pair in, at 10 Hz, the ground and
 * obstacle points 0..5 m of the vehicle frame out, for the short-range maps
 * (srmap.h).
 *
 * Per frame (fl_step):
 *  1. The ground plane.  The slow loop's latest fitted plane 0 (in->plane,
 *     with the capture time of the frame it was fitted on, in->plane_t_ns)
 *     is used while |in->stamp.t_ns - in->plane_t_ns| <= cfg.plane_hold_ns
 *     (FL_PLANE_HELD); otherwise, or when in->plane_valid is 0, or when the
 *     plane is unusable (below), cfg.default_plane, the rig's nominal ground
 *     z = 0 (FL_PLANE_DEFAULT).  A plane flagged valid is unusable when a
 *     component is not finite, |n|^2 is outside [0.98, 1.02], n_z < 0.7 (a
 *     plane tilted more than 45 degrees is no ground the robot drives on) or
 *     k_plane.h has no fixed-point form of it; the frame then runs on the
 *     default plane and out->plane_rejected is 1.  The fast loop is the
 *     robot's obstacle detector: a bad plane from the slow loop must not
 *     blind it, so this is not an error.
 *  2. k_gray_u8 of both images, k_sad_stereo_u8 (cfg.stereo; the ctx made
 *     once in fl_init over the state's scratch, the SIMD path chosen there),
 *     k_disp_to_points_s16 through the rig (cfg.cam) to vehicle-frame int16
 *     mm points, cut at camera depth z_cut = min(32, max_range_m +
 *     |t_body_cam| + max_obstacle_mm / 1000 + 1) m: by the triangle
 *     inequality no point within max_range_m of ground range and at most
 *     max_obstacle_mm + 1 m above or below the vehicle's ground is dropped.
 *  3. k_plane_dist_s16 with the one plane: h, the signed height in mm of
 *     every point above the plane (Q14 normal, whole mm offset; k_plane.h).
 *  4. Points whose ground range sqrt(x^2 + y^2) exceeds max_range_m
 *     (compared exactly, x^2 + y^2 > R^2 in int64 mm^2) are dropped
 *     (n_far), then by h, with g = ground_thresh_mm, m = max_obstacle_mm,
 *     q = neg_obstacle_mm:
 *        -g <= h <= g    NAV_PT_GROUND
 *        g < h <= m      NAV_PT_OBSTACLE (something the robot would hit)
 *        h > m           dropped (n_overhang: a canopy or branch the robot
 *                        passes under; m = 1.5 m is the simulated robot's
 *                        1.3 m with its camera mast, SIM_ROBOT_HEIGHT_M,
 *                        and 0.2 m of margin)
 *        -q <= h < -g    dropped (n_dip: a shallow dip, neither evidence of
 *                        free ground nor an obstacle)
 *        h < -q          NAV_PT_OBSTACLE with its negative h (n_negative: a
 *                        hole or ditch the robot would fall into; q = 0
 *                        turns this off: such points are dips)
 *     Every kept point goes out, in raster order of its pixel: x, y in mm
 *     (vehicle frame), h_mm, kind.  No decimation: the short-range maps
 *     bin the points into world-aligned cells themselves, and binning here
 *     in vehicle-frame cells first would quantise twice (a 10 cm vehicle
 *     cell rotated into the world grid misplaces its points by up to 7 cm).
 *     FL_MAX_POINTS is therefore the pixel count: it can never overflow.
 *  How the thresholds were chosen (training worlds only):
 *  docs/tuning/fastloop.md.
 *
 * Interfaces.  fl_out_t is fixed size with explicit padding and no
 * pointers (sizes checked below); it carries the input's stamp and pose so
 * that the maps place its points by the pose they were seen from.  The only
 * pointers of fl_in_t are the two images, read during the step.  fl_out_t is
 * 150 KiB (19200 points); a transport sends the first n_points.
 *
 * Bad input changes nothing (the frame is not counted): LRV_ERR_ARG for
 * NULL (state, input, output, image), LRV_ERR_STATE before fl_init,
 * LRV_ERR_SIZE for a width or height other than cfg.cam's, LRV_ERR_RANGE
 * for a capture time not after the previous frame's.  Any image content
 * gives LRV_OK (a black or noise frame just has few or no points).
 *
 * Telemetry: each fl_step is counted and timed by cfg.clock against
 * cfg.period_ns (100 ms), overruns and failed LRV_ASSERTs counted;
 * fl_telemetry copies it out.
 *
 * Memory: fl_state_t is caller-owned (about 0.5 MiB: the grey pair,
 * disparity, points and the stereo scratch; one static instance per eye);
 * nothing allocates, every loop is bounded by the image size.  Timing:
 * platform/timing/lrv_timing_nav.c, entry "fastloop_160x120". */
#ifndef LRV_FASTLOOP_H
#define LRV_FASTLOOP_H

#include <stddef.h>
#include <stdint.h>

#include "k_disp_to_points_s16.h"
#include "k_plane.h"
#include "k_sad_stereo_u8.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "nav.h"
#include "sup.h"

#define FL_MAX_W 160
#define FL_MAX_H 120
#define FL_MAX_PIX (FL_MAX_W * FL_MAX_H)
#define FL_MAX_POINTS FL_MAX_PIX                /* one per pixel at most: never overflows */
#define FL_MAX_DISP 64                          /* stereo.num_disp bound of the static scratch */
#define FL_MAX_BLOCK 15                         /* stereo.block bound */
#define FL_PERIOD_NS INT64_C(100000000)         /* 10 Hz (SPEC 3) */
/* The stereo kernel's texture threshold at 160x120: 150, not the kernel's 100 (chosen at
 * 512x384), which lets the sensor noise of a flat sky match at 160x120
 * (false obstacles within 1 m); docs/tuning/fastloop.md "Texture". */
#define FL_TEXTURE_THRESHOLD 150
#define FL_MAX_HOLD_NS INT64_C(3600000000000)   /* bound on plane_hold_ns: 1 h */

enum { FL_PLANE_HELD = 1, FL_PLANE_DEFAULT = 2 };   /* slowloop.h's SL_PLANE_HELD, _DEFAULT */

typedef struct {
    sup_cam_t cam;                  /* the eye's 160x120 rig (sup.h's model): must be filled in */
    k_sad_stereo_params_t stereo;   /* K_SAD_STEREO_PARAMS_DEFAULT(32, 9), texture FL_TEXTURE_THRESHOLD; num_disp <= 64, block <= 15 */
    float max_range_m;              /* ground range of the points kept, 0.5..15 (default 5) */
    int32_t ground_thresh_mm;       /* |h| <= this: ground, 10..1000 (default 150) */
    int32_t max_obstacle_mm;        /* ground_thresh < h <= this: obstacle; above: overhang
                                       (> ground_thresh_mm, <= 5000; default 1500) */
    int32_t neg_obstacle_mm;        /* h < -this: negative obstacle; 0 off, else
                                       >= ground_thresh_mm, <= 5000 (default 300) */
    int64_t plane_hold_ns;          /* the slow loop's plane is used this long, 0..FL_MAX_HOLD_NS
                                       (default SL_PLANE_HOLD_NS, the slow loop's own hold) */
    k_plane_t default_plane;        /* without a held plane (default n = (0, 0, 1), d = 0) */
    lrv_clock_t clock;              /* times every step for the telemetry (default none) */
    int64_t period_ns;              /* a step's budget for the telemetry (default FL_PERIOD_NS) */
} fl_cfg_t;

/* Defaults as above; cam zeroed (the caller fills it in). */
void fl_cfg_default(fl_cfg_t *cfg);
/* The first invalid field of cfg ("cam", "stereo", "max_range_m", ...), or
 * NULL when it is valid. */
const char *fl_cfg_check(const fl_cfg_t *cfg);

typedef struct {
    lrv_stamp_t stamp;              /* capture time (strictly increasing) and the eye's frame count */
    lrv_vehicle_pose_t pose;        /* measured pose at capture; copied to the output */
    int32_t width, height;          /* must be cfg.cam's */
    const uint8_t *left_rgb, *right_rgb;   /* rectified RGB, width * height * 3, read during the step */
    k_plane_t plane;                /* the slow loop's latest fitted plane 0 (sl_out_t.plane of a
                                       frame with plane_source SL_PLANE_FITTED), body frame */
    int64_t plane_t_ns;             /* capture time of the frame it was fitted on */
    uint32_t plane_valid;           /* 1: plane and plane_t_ns are set; 0: no plane yet */
    uint32_t reserved;              /* 0 */
} fl_in_t;

typedef struct {
    lrv_stamp_t stamp;              /* the input's */
    lrv_vehicle_pose_t pose;        /* the pose the points were seen from (the input's) */
    k_plane_t plane;                /* the plane the heights are measured from */
    uint8_t plane_source;           /* FL_PLANE_HELD or FL_PLANE_DEFAULT */
    uint8_t plane_rejected;         /* 1: in's plane was flagged valid but unusable (step 1) */
    uint16_t reserved;              /* 0 */
    int32_t n_valid_disp;           /* pixels with a valid disparity */
    int32_t n_stereo;               /* of them, points within z_cut */
    int32_t n_far;                  /* points beyond max_range_m (dropped) */
    int32_t n_ground;               /* NAV_PT_GROUND points */
    int32_t n_obstacle;             /* NAV_PT_OBSTACLE points, negative ones included */
    int32_t n_negative;             /* of them, below the plane */
    int32_t n_overhang;             /* points above max_obstacle_mm (dropped) */
    int32_t n_dip;                  /* points between -neg_obstacle_mm and -ground_thresh_mm (dropped) */
    int32_t n_points;               /* = n_ground + n_obstacle, the points in pts */
    nav_point_t pts[FL_MAX_POINTS];
} fl_out_t;

_Static_assert(offsetof(fl_out_t, pts) == 120, "fl_out_t header layout: the same on every target");
_Static_assert(sizeof(fl_out_t) == 120 + FL_MAX_POINTS * sizeof(nav_point_t), "fl_out_t has no hidden padding");
_Static_assert(offsetof(fl_in_t, plane) == 64 + 8 + 2 * sizeof(void *), "fl_in_t layout");

typedef struct {
    fl_cfg_t cfg;
    int ready;
    int64_t last_t_ns;              /* capture time of the last frame, INT64_MIN before any */
    lrv_telemetry_t tel;
    int64_t range2_mm2;             /* max_range_m^2 in mm^2 */
    k_disp_to_points_params_t pts_params;
    uint8_t gray_l[FL_MAX_PIX], gray_r[FL_MAX_PIX];
    int16_t disp[FL_MAX_PIX];       /* disp_q11_4 */
    int16_t xyz[FL_MAX_PIX * 3];    /* vehicle frame mm */
    int32_t pix[FL_MAX_PIX];        /* point -> pixel */
    int16_t h[FL_MAX_PIX];          /* point -> height above the plane, mm */
    uint8_t plane_idx[FL_MAX_PIX];  /* k_plane_dist_s16's (always 0) */
    uint8_t stereo_scratch[K_SAD_STEREO_U8_BUFFER_SIZE(FL_MAX_W, FL_MAX_H, FL_MAX_DISP, FL_MAX_BLOCK)];
    k_ctx_t stereo_ctx;             /* over stereo_scratch, path chosen in fl_init */
} fl_state_t;

/* Validates cfg and builds the tables: LRV_ERR_ARG on NULL, LRV_ERR_RANGE
 * for a bad field (fl_cfg_check names it); k_disp_to_points_params_init's
 * errors as they are.  s is not ready on error. */
lrv_status_t fl_init(fl_state_t *s, const fl_cfg_t *cfg);

/* One frame as above: LRV_OK with out filled, or the bad-input statuses
 * above (nothing changes, out untouched); a kernel's failure is returned as
 * it is (the frame is then counted, out->n_points = 0).  Never allocates. */
lrv_status_t fl_step(fl_state_t *s, const fl_in_t *in, fl_out_t *out);

/* A copy of the fast loop's telemetry.  LRV_ERR_ARG on NULL. */
lrv_status_t fl_telemetry(const fl_state_t *s, lrv_telemetry_t *out);

#endif
