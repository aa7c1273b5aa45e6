/* pyramid.h - the long-range pyramid (seed 4.3, SPEC 4 "Pyramid"): the stage
 * of the slow loop between the stereo supervisor and the features.  One RGB
 * camera image and the fitted ground plane in; seven horizon-levelled rows of
 * 3 x 12 x W_k Q5.10 YUV (the k_convfeat_s16 input layout) and the table of
 * every 12x25 classifier window out, each with its image quadrilateral, the
 * image rectangle that sup_label_windows labels, and its ground point.
 *
 * Coordinates.  Image points here are in pixel-edge coordinates (the image
 * covers [0, width] x [0, height]; pixel (i, j) covers [i, i+1] x [j, j+1]),
 * the convention of k_warp_affine_params_from_corners; the rig's cx, cy are in
 * pixel-centre coordinates (pixel (i, j) centred on (i, j)), as everywhere in
 * lrv, so a pixel-edge point (u, v) is the ray ((u - 0.5 - cx) / fx,
 * (v - 0.5 - cy) / fy, 1) in the camera frame (x right, y down, z forward).
 * Pyramid points are pixel-edge coordinates of a row: x in [0, W_k],
 * y in [0, 12].  Ground points are body-frame metres (x forward, y left,
 * z up; k_plane.h).
 *
 * Distances are camera depths Z (along the optical axis).  The body plane
 * n . p + d = 0 is m . q + e = 0 in the camera frame with m = R^T n,
 * e = n . t + d (R = R_body_cam, t = t_body_cam; e is the camera's height
 * above the plane).  A ray q = Z r with r = (x', y', 1) meets it at
 * 1/Z = -(m . r) / e: affine in (u, v), so a line of constant Z is a straight
 * image line (the seed's constant-disparity line: disparity f B / Z), and
 * Z = infinity is the plane's horizon, m . r = 0.  With a = m_x / fx and
 * b = m_y / fy the line of depth c is
 *     v(u) = cy + 0.5 + fy (-e/c - m_z - m_x (u - 0.5 - cx) / fx) / m_y,
 * its direction (cos theta, sin theta) = (-b, a) / sqrt(a^2 + b^2) (image v
 * down, so theta > 0 descends to the right).  No sin, cos or atan anywhere:
 * theta only ever enters through that normalised direction.
 *
 * Rows (k = 0 nearest .. 6 farthest).  Bands of camera depth (SPEC 4's ground
 * ranges used as depths) 4-11, 11-17.5, 17.5-27.8, 27.8-44.2, 44.2-70.4,
 * 70.4-112, 112-inf m; subsampling s_k = 6.7^((6-k)/6) = 6.7, 4.8797,
 * 3.5540, 2.5884, 1.8852, 1.3730, 1.0 (pyr_band_scale; bands.h's table, which
 * the supervisor's window sizes read too).  Row k is one window high: 12
 * pyramid pixels = 12 s_k image pixels
 *  - k < 6: centred on the line of depth c_k = sqrt(r_k r_{k+1}) (6.633,
 *    13.874, 22.057, 35.053, 55.782, 88.795 m): that line is the row's
 *    pyramid line y = 6 (its "anchor", anchor_y = 6);
 *  - k = 6: its bottom edge on the 112 m line (anchor_y = 12), so it reaches
 *    12 image pixels up from 112 m, across the horizon (about 3 px above
 *    112 m on flat ground under the default rig) and into the sky.
 * E, F: the row's centre line (pyramid y = 6) at u = 0 and u = width; for
 * k = 6 that is the 112 m line moved 6 s_6 px perpendicular, upward.
 * A, B, C, D = E, F, F, E -+ 6 s_k (sin theta, -cos theta) as in the seed
 * (A top left, B top right, C bottom right, D bottom left).  Width
 * W_k = round(|EF| / s_k); above PYR_MAX_W it is PYR_MAX_W and E, F move
 * symmetrically toward their midpoint to |EF| = PYR_MAX_W s_k, so the row
 * stays isotropic and loses a sliver at both image edges (PYR_ROW_CROPPED;
 * happens for the unsubsampled row 6 once the horizon is tilted at all).
 * A row whose line lies outside the image (the near bands on a steep downhill
 * plane, or a camera far above it) is still produced, from replicated
 * borders; its support, the share of its area (12 scan lines through pyramid
 * pixel centres, each clipped exactly to the image) that lands inside the
 * image, is reported, and below cfg.min_support the row is flagged
 * PYR_ROW_OFF_IMAGE.  Windows get the same flag from their own support.
 *
 * Per row, pixels: k_warp_affine_u8 (bilinear, K_WARP_AFFINE_BORDER_REPLICATE) of
 * the row plus a margin of PYR_CN_MARGIN = 8 pyramid rows above and below
 * (28 x W_k, the same map extended), k_yuv_u8, k_contrast_norm_u8 of the
 * 28-row Y (so the 16x16 neighbourhood of the row's edge pixels is real
 * image at the row's scale, not 8 replicated rows), then the middle 12 rows
 * are kept: plane 0 the contrast-normalised Y (Q5.10), planes 1 and 2
 * (u - 128) * 4 and (v - 128) * 4 (exact Q5.10), sample (c, r, x) at
 * yuv[(c * 12 + r) * W_k + x], ready for k_convfeat_s16 (out->yuv[k]).
 *
 * Windows: row k has n_k = max(0, (W_k - 5) / 4 - 4) windows (K_CONVFEAT_N_OUT
 * for W_k >= 25), window j covering pyramid columns 4j .. 4j + 24 (edge
 * x in [4j, 4j + 25]) and all 12 rows: exactly the k_convfeat_s16 feature
 * vector j of the row.  The table lists rows 0..6, windows left to right
 * (pyr_row_t.first_window, n_windows).  Per window:
 *  - quad: the images of pyramid (4j, 0), (4j + 25, 0), (4j + 25, 12),
 *    (4j, 12) through the row's affine map (top left, top right, bottom
 *    right, bottom left), image pixel-edge coordinates;
 *  - rect: the smallest integer rectangle holding quad (x = floor(min u),
 *    w = ceil(max u) - x, same for y), for sup_label_windows;
 *  - ground: the footline point: pyramid (4j + 12.5, 12), the window's
 *    bottom edge at its centre column, mapped to the image and its ray
 *    intersected with the plane (body frame, m);
 *  - centre: the same for the window centre (4j + 12.5, 6), which for k < 6
 *    lies on the depth-c_k line.
 * A ray that misses the plane (at or above the horizon), or meets it farther
 * than cfg.far_m (default 200 m, the h-polar map's last finite row) from the
 * camera's foot on the plane, gives instead the point of the plane far_m
 * from that foot in the ray's direction projected onto the plane, flagged
 * PYR_WIN_*_NO_GROUND or PYR_WIN_*_FAR.
 *
 * Degenerate planes: LRV_ERR_RANGE (nothing valid) when the plane is not
 * finite, |n| is not 1 within 1e-3, n_z < PYR_MIN_NZ (steeper than 60
 * degrees: a vertical plane is not ground), |d| > 100 m, the camera is not
 * above it (e <= PYR_MIN_HEIGHT_M), its horizon is not a usable image line
 * (ground above the horizon in the image, m_y >= 0, or the horizon steeper
 * than 45 degrees, |a| > |b|), its horizon at the image's centre column is
 * more than PYR_HORIZON_MAX_OFF image heights outside the image, or a row
 * corner lands farther than PYR_COORD_MAX px from the image (no plane the
 * robot drives comes near these bounds).
 *
 * Determinism and cost: geometry once per frame in double, + - * / sqrt
 * only (stored as float); pixels in the fixed-point kernels.  Bit-identical
 * on x86-64, aarch64 and i686 (tests/test_pyramid.c holds a golden hash).
 * Interfaces.  pyr_step(s, in, out) writes everything it makes into the
 * caller's out (fixed size, no pointers, explicit padding: the rows'
 * geometry, the window table, the rows' Q5.10 planes; sizes checked below),
 * so nothing a consumer reads is overwritten by the next step behind its
 * back.  Telemetry: each step counted and timed by cfg.clock against
 * cfg.period_ns (pyr_telemetry).
 *
 * Static memory only: pyr_state_t (one row of warp/YUV/contrast scratch,
 * about 143 KiB) and pyr_out_t (the seven rows' planes and the 854-entry
 * window table, about 316 KiB) are caller-owned; nothing allocates; every
 * loop is bounded by the compile-time sizes.  Timing:
 * platform/timing/lrv_timing_pyramid_module.c (`make timing`). */
#ifndef LRV_PYRAMID_H
#define LRV_PYRAMID_H

#include <stddef.h>
#include <stdint.h>

#include "k_contrast_norm_u8.h"
#include "k_plane.h"
#include "lrv_fixed.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "sup.h"

#define PYR_ROWS            7
#define PYR_ROW_H           12                     /* pyramid pixels per row (one window) */
#define PYR_WIN_W           25
#define PYR_WIN_STEP        4
#define PYR_MAX_W           512                    /* widest row */
#define PYR_CN_MARGIN       8                      /* extra rows warped above and below for the contrast norm */
#define PYR_WARP_H          (PYR_ROW_H + 2 * PYR_CN_MARGIN)
#define PYR_MAX_ROW_WINDOWS (((PYR_MAX_W - 5) / 4) - 4)   /* 122 */
#define PYR_MAX_WINDOWS     (PYR_ROWS * PYR_MAX_ROW_WINDOWS)
#define PYR_ROW_YUV_MAX     (3 * PYR_ROW_H * PYR_MAX_W)
#define PYR_MAX_IMG_W       2048
#define PYR_MAX_IMG_H       2048
#define PYR_MIN_IMG_W       128
#define PYR_MIN_IMG_H       96
#define PYR_MIN_NZ          0.5                    /* ground no steeper than 60 degrees */
#define PYR_MIN_HEIGHT_M    0.01                   /* camera at least 1 cm above the plane */
#define PYR_HORIZON_MAX_OFF 3.0                    /* horizon within 3 image heights of the image */
#define PYR_COORD_MAX       8192.0                 /* row corners within 8192 px of the image */

/* Row flags. */
enum {
    PYR_ROW_OFF_IMAGE = 0x01,   /* support < cfg.min_support */
    PYR_ROW_CROPPED   = 0x02    /* W_k capped at PYR_MAX_W, E and F moved inward */
};

/* Window flags. */
enum {
    PYR_WIN_OFF_IMAGE        = 0x01,   /* the window's support < cfg.min_support */
    PYR_WIN_NO_GROUND        = 0x02,   /* footline ray misses the plane: ground is the far_m point */
    PYR_WIN_FAR              = 0x04,   /* footline ray meets the plane beyond far_m: far_m point */
    PYR_WIN_CENTRE_NO_GROUND = 0x08,   /* the same for the centre point */
    PYR_WIN_CENTRE_FAR       = 0x10
};

typedef struct {
    sup_cam_t cam;        /* the rig (baseline unused); width x height is the image size */
    float far_m;          /* range cap of ground points, 10..10000 (default 200) */
    float min_support;    /* rows and windows with less image support are flagged, 0..1 (default 0.5) */
    float cnorm_sigma;    /* contrast-normalisation kernel sigma, px (default K_CONTRAST_NORM_SIGMA) */
    lrv_clock_t clock;    /* times every pyr_step for the telemetry (default none) */
    int64_t period_ns;    /* a step's budget for the telemetry (default 500 ms, the slow loop's) */
} pyr_cfg_t;

/* Defaults: 512x384, far_m 200, min_support 0.5, cnorm_sigma 3, no clock,
 * period 500 ms; cam's intrinsics and pose zeroed (the caller fills them
 * in). */
void pyr_cfg_default(pyr_cfg_t *cfg);
/* Which field of cfg is invalid, or NULL if it is valid. */
const char *pyr_cfg_check(const pyr_cfg_t *cfg);

typedef struct {
    float E[2], F[2];           /* centre line at the image's left and right edges (or cropped) */
    float corner[4][2];         /* A, B, C, D (top left, top right, bottom right, bottom left) */
    float cos_t, sin_t;         /* direction of the row's lines */
    float scale;                /* s_k, image px per pyramid px (vertical; horizontal |EF| / W_k) */
    float anchor_depth_m;       /* c_k for k < 6, 112 for k = 6 */
    float anchor_y;             /* pyramid y of the anchor line: 6 for k < 6, 12 for k = 6 */
    float support;              /* share of the row's area inside the image, 0..1 */
    int16_t width;              /* W_k */
    int16_t n_windows, first_window;
    uint8_t flags;              /* PYR_ROW_* */
    uint8_t reserved;           /* 0 */
} pyr_row_t;

typedef struct {
    sup_rect_t rect;            /* image rectangle holding quad */
    float quad[4][2];           /* image quadrilateral: TL, TR, BR, BL (pixel-edge) */
    float ground[3];            /* footline ground point, body m */
    float centre[3];            /* window-centre ground point, body m */
    int16_t col;                /* window index j in the row: columns 4j .. 4j + 24, feature vector j */
    int8_t row;                 /* pyramid row = band, 0..6 */
    uint8_t flags;              /* PYR_WIN_* */
} pyr_window_t;

typedef struct {
    lrv_stamp_t stamp;          /* copied to the output */
    int32_t width, height;      /* must be cfg.cam's */
    const uint8_t *rgb;         /* R, G, B bytes, row-major, read during the step */
    k_plane_t plane;            /* the ground plane to level the rows on, body frame */
} pyr_in_t;

typedef struct {
    lrv_stamp_t stamp;          /* the input's */
    int32_t n_rows;             /* PYR_ROWS on success, 0 on error */
    int32_t n_windows;          /* entries of win, 0 on error */
    int32_t n_off_image_rows;
    float horizon_v;            /* the plane's horizon at the image's centre column (pixel-edge v) */
    float height_m;             /* e: camera height above the plane */
    int32_t reserved;           /* 0 */
    pyr_row_t rows[PYR_ROWS];
    pyr_window_t win[PYR_MAX_WINDOWS];      /* rows 0..6, windows left to right */
    int16_t yuv[PYR_ROWS][PYR_ROW_YUV_MAX]; /* row k's Q5.10 planes, 3 x 12 x rows[k].width */
} pyr_out_t;

_Static_assert(sizeof(pyr_row_t) == 80 && sizeof(pyr_window_t) == 68, "pyramid records have no hidden padding");
_Static_assert(sizeof(pyr_out_t) == 40 + PYR_ROWS * 80 + PYR_MAX_WINDOWS * 68 + PYR_ROWS * PYR_ROW_YUV_MAX * 2,
               "pyr_out_t has no hidden padding");

/* Caller-owned, static. */
typedef struct {
    pyr_cfg_t cfg;
    int ready;                  /* pyr_init succeeded */
    lrv_telemetry_t tel;
    k_contrast_norm_params_t cn;
    k_ctx_t cn_ctx;             /* over cn_scratch, made by pyr_init; points into this state */
    /* one row's scratch */
    uint8_t rgb[PYR_WARP_H * PYR_MAX_W * 3];
    uint8_t y[PYR_WARP_H * PYR_MAX_W], u[PYR_WARP_H * PYR_MAX_W], v[PYR_WARP_H * PYR_MAX_W];
    int16_t cn_out[PYR_WARP_H * PYR_MAX_W];
    uint32_t cn_scratch[(K_CONTRAST_NORM_U8_BUFFER_SIZE(PYR_MAX_W, PYR_WARP_H) + 3) / 4];
} pyr_state_t;

/* Validates cfg (LRV_ERR_ARG on NULL, LRV_ERR_RANGE on a bad field:
 * pyr_cfg_check names it: image size outside 128..2048 x 96..2048, fx, fy
 * not in (1, 1e5), cx, cy not finite, R_body_cam not a rotation within 1e-3,
 * |t| >= 30 m, far_m, min_support, cnorm_sigma out of range).  s is not
 * ready on error. */
lrv_status_t pyr_init(pyr_state_t *s, const pyr_cfg_t *cfg);

/* Builds the pyramid of one frame: in->rgb is cam.width x cam.height,
 * in->plane the fitted plane 0 (body frame).  LRV_OK with out filled.
 * LRV_ERR_ARG on NULL, LRV_ERR_STATE before pyr_init, LRV_ERR_SIZE for a
 * size other than cfg.cam's, LRV_ERR_RANGE for a degenerate plane (see
 * above); on error out->n_rows = out->n_windows = 0 (out's stamp is the
 * input's whenever in is not NULL).  Never allocates. */
lrv_status_t pyr_step(pyr_state_t *s, const pyr_in_t *in, pyr_out_t *out);

/* A copy of the pyramid's telemetry; LRV_ERR_ARG on NULL. */
lrv_status_t pyr_telemetry(const pyr_state_t *s, lrv_telemetry_t *out);

/* The u8 image of a row's Q5.10 sample, for the RBF extractor's input
 * (k_rbf_u8 takes u8 planes): the one mapping the slow loop (SL_FEATURES_RBF)
 * and the training tool (lrv-dataset rbf_u8.npy) both use.
 *   Y: u8 = clamp(round(Y' * 128), 0, 255), Y' = q / 1024 the
 *      contrast-normalised value (about 1.0 on average texture -> 128):
 *      q / 8 rounded ties away from zero (lrv_rshift_round_s32_bounded:
 *      an int16 is well inside its domain), then saturated, so q <= 3
 *      (and every q < 0) gives 0, q = 4 gives 1, q >= 2036 gives 255 (2044,
 *      255.5, would round to 256 and clips).
 *   U, V: u8 = clamp(q / 4 + 128, 0, 255), q / 4 truncated toward zero: the
 *      exact inverse of the pyramid's (u - 128) * 4, so -512 -> 0, 0 -> 128,
 *      508 -> 255 (512 and above clip to 255).
 * Pure; every int16 q is valid. */
static inline uint8_t pyr_u8_of_y_q5_10(int16_t q)
{
    return lrv_sat_s32_to_u8(lrv_rshift_round_s32_bounded(q, 3));
}

static inline uint8_t pyr_u8_of_uv_q5_10(int16_t q)
{
    return lrv_sat_s32_to_u8((int32_t)q / 4 + 128);
}

/* Subsampling s_k and band of camera depth [near, far) of row k (far of
 * row 6 is +inf, returned as 1e30); 0 for k out of range. */
float pyr_band_scale(int k);
float pyr_band_near_m(int k);
float pyr_band_far_m(int k);

#endif
