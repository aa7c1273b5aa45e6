/* sup.h - the stereo supervisor: the "near" of near-to-far (seed 4.4, SPEC 4).
 *
 * One eye's rectified stereo pair in, training labels out:
 *   grey -> SAD stereo (k_sad_stereo_u8) -> body-frame points through the rig
 *   (k_disp_to_points_s16) -> up to three ground planes (ground_planes.h) ->
 *   signed plane distance of every point (k_plane_dist_s16) -> ground/obstacle
 *   split at +-ground_thresh -> moments filter of false obstacles over 10x10
 *   regions (k_region_moments_s16) -> footlines: obstacle points dropped onto
 *   their nearest plane and counted per footline cell -> G, F, O point maps.
 * Labels are then asked for windows given as image rectangles
 * (sup_label_windows): a separable Gaussian the size of the window
 * (k_gauss_window3_u8) weighs the G and O maps, the footline cells are read
 * across the window's central band, and the five rules of seed table 4.2 give
 * the label and its probability vector.  sup_window_grid makes the default
 * window set (the pyramid's window sizes at each ground distance) that the
 * dense label picture and the evaluation use.
 *
 * Definitions where the seed is silent (README "Stereo supervisor"):
 *  - G and O are fractions of the window's point weight (sum over pixels with
 *    a stereo point), so sparse stereo does not turn ground into "nothing";
 *    cover is the share of the window's weight that has points, and a window
 *    with cover < min_cover_uq1_15 gets no label.
 *  - F is the Gaussian-weighted share of the window's columns that have a
 *    footline cell within the central half of its height ("footline points
 *    centred in the window").
 *  - The Gaussian's sigma is a quarter of the window side on each axis.
 *  - The label is the arg-max of the rule outputs Y (Y1 = 1, Y2 = G, Y3 = 1,
 *    Y4 = O, Y5 = 1 when their rule holds); ties go to the more specific class
 *    (footline, super-obstacle, super-ground, obstacle, ground).  The
 *    probability vector is Y normalised to sum to one (Q15).
 *  - A frame is "not supervised" (no labels at all) when there are fewer than
 *    min_points stereo points or no valid ground plane: a wrong plane would
 *    give wrong labels, and no labels cost nothing.
 *
 * Memory: sup_state_t is about 4.7 MiB, caller-owned (one static instance per
 * eye process); sup_init validates and builds tables; nothing allocates. */
#ifndef LRV_SUP_H
#define LRV_SUP_H

#include <stdint.h>

#include "ground_planes.h"
#include "k_gauss_taps_u16.h"
#include "k_gauss_window3_u8.h"
#include "k_disp_to_points_s16.h"
#include "k_region_moments_s16.h"
#include "k_sad_stereo_u8.h"
#include "lrv_class.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "nav.h"

#define SUP_MAX_W 512
#define SUP_MAX_H 384
#define SUP_MAX_PIX (SUP_MAX_W * SUP_MAX_H)
#define SUP_MAX_DISP 64
#define SUP_MAX_BLOCK 15
#define SUP_REGION_MAX 16
#define SUP_FOOT_CELL_MAX 8
#define SUP_MAX_WINDOWS 2048
#define SUP_BANDS 7
#define SUP_FACE_HIST 512   /* obstacle-face deque per image column, >= SUP_MAX_H */
#define SUP_STEREO_GRID_MAX 152   /* cells per side of sup_stereo_points' grid, most */

/* Classes: lrv_class.h (0..4, LRV_CLASS_NONE = no label). */

enum { SUP_FOOT_ROWS_CENTRE = 0, SUP_FOOT_ROWS_LOWER = 1 };

/* Per-pixel flags of the point maps. */
enum {
    SUP_PIX_GROUND = 0x01,   /* a ground point (G) */
    SUP_PIX_FOOT = 0x02,     /* inside a footline cell (F) */
    SUP_PIX_OBST = 0x04,     /* an obstacle point (O) */
    SUP_PIX_FILTERED = 0x08, /* an obstacle point the moments filter moved to ground */
    SUP_PIX_POINT = 0x10     /* has a stereo point within range */
};

/* Rig model of the eye: rectified pinhole of the left camera, camera -> body. */
typedef struct {
    int width, height;
    float fx, fy, cx, cy;
    float baseline_m;
    float R_body_cam[9];
    float t_body_cam[3];
} sup_cam_t;

typedef struct {
    sup_cam_t cam;
    k_sad_stereo_params_t stereo;
    gp_cfg_t planes;
    float max_range_m;          /* points farther (camera Z) are not used */
    int32_t min_points;         /* fewer stereo points: not supervised */
    int32_t ground_thresh_mm;   /* |plane distance| <= this: ground point (seed's alpha) */
    int32_t min_plane0_pct;     /* plane 0 must hold this share of the points (%), or the fit
                                 * is a chance alignment of noise: not supervised */
    int32_t min_facet_permille; /* a further plane must hold this share of the points (per mille) */
    int32_t facet_join_mm;      /* ... and be a facet of the ground: at least facet_join_pct of */
    int32_t facet_join_pct;     /* its points within facet_join_mm of a plane already kept, */
    float facet_min_cos;
    int32_t face_rise_mm;       /* obstacle faces: two points of one image column, at most
                                 * face_rows apart, rising this much above plane 0 over less
                                 * ground range than they rise; above such a face a point is */
    int face_rows;              /* ground only if it is within ground_thresh of plane 0 */
    int32_t facet_margin_mm;    /* a further plane applies only to points whose ground range is
                                 * within its own points' 5th..95th percentile range -+ this *//* ... and its normal within this cosine of plane 0's (cos 15 deg) */
    int32_t facet_near_pct;     /* ... and never nearer than the ground range holding this share (%)
                                 * of plane 0's points: there plane 0 is the ground */
    int moments_filter;         /* 1: run the moments filter of false obstacles */
    int region;                 /* moments region side, px (seed: 10) */
    int32_t low_mean_mm, high_mean_mm;   /* (mean < low_mean and var < high_var) or */
    int32_t low_var_mm2, high_var_mm2;   /* (mean < high_mean and var < low_var): ground */
    int32_t region_min_points;  /* a region with fewer points is left alone */
    int foot_cell;              /* footline cell side, px */
    int32_t foot_min_per_px;    /* projected obstacle points per cell pixel to be a footline cell, Q4 */
    int32_t min_cover_uq1_15;      /* a window needs this share of its weight with points */
    int32_t foot_rows;          /* the rows of a window whose footline cells make its F:
                                 * SUP_FOOT_ROWS_CENTRE its central half (h/4 .. 3h/4, the
                                 * label tile), SUP_FOOT_ROWS_LOWER the lower half of that
                                 * (h/2 .. 3h/4, the default: a foot there has the tile mostly
                                 * above it, the obstacle, so a footline tile is mostly lethal;
                                 * a foot in the tile's upper half leaves it mostly ground) */
    lrv_clock_t clock;          /* times every sup_step for the telemetry (default none) */
    int64_t period_ns;          /* a step's budget for the telemetry (default 500 ms, the slow loop's) */
} sup_cfg_t;

/* Defaults for the 512x384 long-range eye (no clock, period 500 ms); cam
 * must be filled in. */
void sup_cfg_default(sup_cfg_t *cfg);

typedef struct {
    int16_t x, y, w, h;         /* image rectangle, may extend past the image */
} sup_rect_t;

typedef struct {
    sup_rect_t rect;
    uint8_t cls;                /* lrv_class_t 0..4, LRV_CLASS_NONE: no label */
    uint16_t p_uq1_15[LRV_CLASSES]; /* probability vector by class, sums to 32768 when labelled */
    uint16_t g_uq1_15, f_uq1_15, o_uq1_15;   /* the window's G, F, O (Q15 fractions) */
    uint16_t cover_uq1_15;         /* share of the window's weight that has stereo points */
} sup_label_t;

/* A window of the default grid: its rectangle, the pyramid band whose size it
 * has, and the ground range (m, body frame) of its centre through plane 0. */
typedef struct {
    sup_rect_t rect;
    int8_t band;
    float range_m;
} sup_window_t;

typedef struct {
    lrv_stamp_t stamp;          /* capture time and frame count, copied to the output */
    int32_t width, height;      /* must be cfg.cam's */
    const uint8_t *left_rgb, *right_rgb;   /* rectified, width*height*3, row-major, read during the step */
} sup_in_t;

/* Why a frame was not supervised. */
typedef enum {
    SUP_REASON_OK = 0,          /* supervised */
    SUP_REASON_FEW_POINTS,      /* fewer than min_points stereo points */
    SUP_REASON_NO_PLANE,        /* no valid ground plane */
    SUP_REASON_PLANE_NOT_FINITE,/* a fitted plane is not finite */
    SUP_REASON_PLANE0_WEAK,     /* plane 0 holds under min_plane0_pct of the points */
    SUP_REASONS
} sup_reason_t;

/* "too few stereo points", ...; "" for SUP_REASON_OK, "?" outside the enum. */
const char *sup_reason_name(int reason);

/* Fixed size, no pointers, explicit padding (checked below). */
typedef struct {
    lrv_stamp_t stamp;          /* the input's */
    uint8_t supervised;         /* 1: labels this frame; 0: reason says why not */
    uint8_t reason;             /* sup_reason_t */
    uint16_t reserved;          /* 0 */
    int32_t n_valid_disp;       /* pixels with a valid disparity */
    int32_t n_points;           /* of them, points within max_range */
    int32_t n_ground, n_obstacle;   /* after the moments filter */
    int32_t n_filtered;         /* obstacle points the moments filter moved to ground */
    int32_t n_unfaced;          /* ground points above an obstacle face put back to obstacle */
    int32_t n_foot_cells;
    int32_t n_plane0;           /* points within ground_thresh of plane 0 */
    gp_result_t planes;
} sup_out_t;

_Static_assert(sizeof(sup_out_t) == 20 + 8 * 4 + sizeof(gp_result_t) && sizeof(gp_result_t) == 76,
               "sup_out_t has no hidden padding");

#define SUP_TAPS_CACHE 32
typedef struct {
    int n;                      /* cached window sides */
    int16_t len[SUP_TAPS_CACHE];
    uint16_t taps[SUP_TAPS_CACHE][K_GAUSS_MAX_TAPS];
    uint16_t spare[2][K_GAUSS_MAX_TAPS];   /* x and y taps when the cache is full */
} sup_taps_cache_t;

typedef struct {
    sup_cfg_t cfg;
    int ready;
    lrv_telemetry_t tel;
    k_disp_to_points_params_t pts_params;
    gp_state_t gp;
    /* per-frame results, valid until the next sup_step */
    int supervised;
    gp_result_t planes;
    int32_t plane_n_q1_14[GP_MAX_PLANES][3];
    int32_t plane_d_mm[GP_MAX_PLANES];
    int32_t plane_rmin_mm[GP_MAX_PLANES], plane_rmax_mm[GP_MAX_PLANES];   /* where each plane applies */
    int32_t n_points;
    uint8_t gray_l[SUP_MAX_PIX], gray_r[SUP_MAX_PIX];
    int16_t disp[SUP_MAX_PIX];              /* disp_q11_4 */
    int16_t xyz[SUP_MAX_PIX * 3];           /* body mm */
    int32_t pix_of[SUP_MAX_PIX];            /* point -> pixel */
    int32_t pt_of_px[SUP_MAX_PIX];          /* pixel -> point, -1 none */
    int16_t dist_pt[SUP_MAX_PIX];           /* point -> signed plane distance, mm */
    uint8_t plane_pt[SUP_MAX_PIX];          /* point -> nearest plane */
    int16_t dist_px[SUP_MAX_PIX];           /* pixel -> signed plane distance, mm */
    uint8_t flags[SUP_MAX_PIX];             /* pixel -> SUP_PIX_* */
    uint8_t plane_px[SUP_MAX_PIX];          /* pixel -> plane of its ground point, 255 none */
    k_region_stat_t regions[(SUP_MAX_W / 4 + 1) * (SUP_MAX_H / 4 + 1)];
    uint16_t foot_count[(SUP_MAX_W / 2) * (SUP_MAX_H / 2)];
    uint8_t foot_cell[(SUP_MAX_W / 2) * (SUP_MAX_H / 2)];
    int foot_cw, foot_ch;                   /* footline cell grid size */
    int16_t Rt_q1_14[9];                      /* body -> camera */
    int32_t t_mm[3];
    int64_t fx_q15_8, fy_q15_8, cx_q15_8, cy_q15_8;
    sup_taps_cache_t taps;
    int32_t face_qz[SUP_FACE_HIST], face_qr[SUP_FACE_HIST], face_qv[SUP_FACE_HIST];   /* obstacle_faces scratch */
    uint8_t stereo_scratch[K_SAD_STEREO_U8_BUFFER_SIZE(SUP_MAX_W, SUP_MAX_H, SUP_MAX_DISP, SUP_MAX_BLOCK)];
    k_ctx_t stereo_ctx;                     /* over stereo_scratch, path chosen in sup_init */
    /* sup_stereo_points' vehicle-frame grid (scratch, valid during the call only) */
    int32_t sp_obst[SUP_STEREO_GRID_MAX * SUP_STEREO_GRID_MAX];   /* cell -> its highest obstacle point, -1 */
    int32_t sp_gnd[SUP_STEREO_GRID_MAX * SUP_STEREO_GRID_MAX];    /* cell -> its first ground point, -1 */
    uint16_t sp_nobst[SUP_STEREO_GRID_MAX * SUP_STEREO_GRID_MAX]; /* cell -> obstacle points (saturating) */
} sup_state_t;

/* Validates cfg (LRV_ERR_ARG / LRV_ERR_RANGE naming nothing but the status;
 * sup_cfg_check says which field) and builds the tables. */
lrv_status_t sup_init(sup_state_t *s, const sup_cfg_t *cfg);
/* Which field of cfg is invalid, or NULL if it is valid. */
const char *sup_cfg_check(const sup_cfg_t *cfg);

/* Runs the supervisor on one stereo pair.  Returns LRV_OK whether or not the
 * frame could be supervised (out->supervised says), or a negative status for
 * bad arguments (NULL, a size other than cfg.cam's).  Never allocates. */
lrv_status_t sup_step(sup_state_t *s, const sup_in_t *in, sup_out_t *out);

/* Labels n windows of the last supervised frame.  LRV_ERR_STATE if the last
 * frame was not supervised (every label is then LRV_CLASS_NONE). */
lrv_status_t sup_label_windows(sup_state_t *s, const sup_rect_t *rects, int n, sup_label_t *labels);

/* The default window grid of the last supervised frame: rows of windows from
 * the bottom of the image up to the horizon of plane 0, each the size of the
 * pyramid's 12x25 window at its ground range (SPEC 4 bands and subsampling),
 * half-overlapping, so their central w/2 x h/2 tiles cover the image. */
lrv_status_t sup_window_grid(const sup_state_t *s, sup_window_t *win, int max_windows, int *n_windows);

/* Copies of the last frame's maps, width*height elements each into dst,
 * which holds n: the disparity (disp_q11_4), the SUP_PIX_* flags, the plane
 * of each pixel's ground point (255 none).  LRV_ERR_ARG on NULL,
 * LRV_ERR_STATE before sup_init, LRV_ERR_SIZE when n is too small. */
lrv_status_t sup_disparity_copy(const sup_state_t *s, int16_t *dst, size_t n);
lrv_status_t sup_flags_copy(const sup_state_t *s, uint8_t *dst, size_t n);
lrv_status_t sup_plane_of_pixel_copy(const sup_state_t *s, uint8_t *dst, size_t n);
/* A copy of the supervisor's telemetry (sup_step) and its plane fit's. */
lrv_status_t sup_telemetry(const sup_state_t *s, lrv_telemetry_t *sup, lrv_telemetry_t *gp);

/* Band (0..6) of a ground range: the k whose bands.h [near_m, far_m) holds
 * it (below 4 m band 0, NaN band 6), and band k's window size in image
 * pixels, w = floor(25 sub + 0.5), h = floor(12 sub + 0.5) with bands.h's
 * sub (band clamped to 0..6): the pyramid's 12x25 window at that band. */
int sup_band_of_range(float range_m);
void sup_band_window(int band, int *w, int *h);

/* ---- stereo points for the short-range maps (docs/nav.md) ----------------
 *
 * sup_stereo_points: the last frame's classified stereo points within a
 * ground-range band, decimated to one per cell of a vehicle-frame grid, as
 * nav_point_t (x, y in mm, h the signed distance in mm to the point's plane,
 * the one sup_step measured it from).  A point's kind is its SUP_PIX_* flag
 * after the moments filter and the obstacle faces: SUP_PIX_GROUND ground
 * (moments-filtered points included), SUP_PIX_OBST obstacle; as in the fast
 * loop (fastloop.h), an obstacle point more than max_height_mm above its
 * plane is an overhang the robot passes under and is dropped, and one below
 * its plane counts only when it is more than neg_obstacle_mm below (0: never;
 * the shallower ones are dips, neither ground nor obstacle).  A point is in
 * the band when min_range_mm^2 <= x^2 + y^2 <= max_range_mm^2 (int64, exact).
 * Cell (floor(x / cell_mm), floor(y / cell_mm)); per cell, the obstacle
 * wins: a cell with at least min_obstacle_points obstacle points gives its
 * highest obstacle point (the first of equal ones, in the supervisor's
 * raster point order), else a cell with ground points its first ground
 * point, else nothing.  Points go out in cell order (y cell, then x cell,
 * both increasing).  A frame that was not supervised has no classified
 * points: 0 points, LRV_OK.
 *
 * Bounds: the grid has n = 2 (max_range_mm / cell_mm + 1) <=
 * SUP_STEREO_GRID_MAX cells per side; sup_stereo_max_points is the number of
 * its cells that meet the band (closed squares against the closed annulus),
 * the most points a call can give, so a caller with that capacity never
 * loses one.  Integer throughout: the same points on every target. */
typedef struct {
    int32_t min_range_mm, max_range_mm;   /* ground-range band, 0 <= min < max <= 15000 (4000, 12000) */
    int32_t cell_mm;                      /* grid cell side, 100..1000 (200) */
    int32_t max_height_mm;                /* obstacle points higher are overhangs, 1..5000 (1500) */
    int32_t neg_obstacle_mm;              /* obstacle points deeper count, 0 none, else 1..5000 (300) */
    int32_t min_obstacle_points;          /* obstacle points that make a cell an obstacle, 1..1000 (1) */
} sup_stereo_params_t;

/* The defaults above (the slow loop's stereo obstacles 4..12 m, one per 20 cm
 * cell: docs/nav.md; the heights as fastloop.h's). */
void sup_stereo_params_default(sup_stereo_params_t *p);
/* The first invalid field of p (also when the grid would exceed
 * SUP_STEREO_GRID_MAX), or NULL. */
const char *sup_stereo_params_check(const sup_stereo_params_t *p);
/* The most points sup_stereo_points can give with p; -1 for invalid p. */
int32_t sup_stereo_max_points(const sup_stereo_params_t *p);
/* Writes the points into pts (capacity max_pts) and their count into
 * *n_pts.  LRV_ERR_ARG on NULL, LRV_ERR_STATE before sup_init, LRV_ERR_RANGE
 * for invalid p, LRV_ERR_SIZE when max_pts < sup_stereo_max_points(p);
 * nothing is written on error.  Uses the state's grid scratch (sp_*), so it
 * takes the state non-const; no other state changes.  Never allocates. */
lrv_status_t sup_stereo_points(sup_state_t *s, const sup_stereo_params_t *p, nav_point_t *pts, int32_t max_pts,
                               int32_t *n_pts);


#endif
