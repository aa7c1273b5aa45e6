/* k_disp_to_points_s16.h - a disparity map to a body-frame point cloud in
 * millimetres (the stereo supervisor's point cloud, seed 4.4.2).
 *
 * Frames.  Camera: x right, y down, z along the optical axis, origin at the
 * left optical centre.  Body: x forward, y left, z up, origin on the ground
 * under the vehicle.  p_body = R_body_cam * p_cam + t_body_cam.
 *
 * Input: disp_q11_4 (int16_t, disparity x 16, the stereo kernel's format).
 * A pixel makes a point iff min_disp_q11_4 <= d < K_DISP_TO_POINTS_MAX_DISP_Q11_4 and
 * z_lut_mm[d] <= max_range_mm; anything else, every d <= 0 included (zero is
 * infinitely far, negative is the stereo kernel's invalid value), is
 * skipped.  k_disp_to_points_params_init sets min_disp_q11_4 to the smallest d whose
 * depth is within max_range, so the range test never drops more.
 *
 * Tables, built once in k_disp_to_points_params_init (float allowed there):
 *   z_lut_mm[d] = round(16000 fx B / d)  int32, mm, camera depth at d / 16 px
 *                                        (saturated; z_lut_mm[0] = 0, unused)
 *   kx_q15_16[u]   = round((u - cx) / fx * 2^16)   Q15.16
 *   ky_q15_16[v]   = round((v - cy) / fy * 2^16)   Q15.16
 *   R_q1_14[k]    = round(R_body_cam[k] * 2^14)   Q1.14, |R_q1_14| <= 16384
 *   t_mm[k]     = round(t_body_cam[k] * 1000)   mm
 * (round: to nearest, ties away from zero.)
 *
 * Per point, exact int64 integer arithmetic and one rounding:
 *   c_k  = R_q1_14[3k] kx_q15_16[u] + R_q1_14[3k+1] ky_q15_16[v] + R_q1_14[3k+2] 2^16   Q30
 *   a_k  = Z_mm c_k + t_mm[k] 2^30                                     mm, Q30
 *   xyz_mm[k] = sat_s16(round(a_k / 2^30))   (rounded to nearest, ties away
 *               from zero, then saturated to +-32767 mm / -32768)
 * i.e. round(R (Z kx, Z ky, Z) + t) with the camera point never rounded on
 * its own.  Bounds: Z <= max_range_mm <= 32000 < 2^15, |kx|, |ky| < 2^31,
 * |R_q1_14| <= 2^14, so |c_k| < 3 * 2^45, |Z c_k| < 3 * 2^60 and |t| <= 2^20
 * keeps |a_k| < 2^63; the kernel checks R, t and max_range at entry.
 * Error against exact geometry from the tables' quantization: Z to 0.5 mm,
 * kx, ky to 2^-17 (0.25 mm at 32 m), R to 2^-15 per entry (about 1 mm per
 * 32 m of the camera coordinate it multiplies), plus 0.5 mm of output
 * rounding (tests/test_points.c checks it against the float twin; notes:
 * docs/tuning/disp_to_points.md).
 *
 * Output: points in raster order; xyz_mm interleaved x, y, z per point,
 * pixel_idx[i] = v * dims.w + u.  If more than max_points pixels qualify,
 * LRV_ERR_SIZE and nothing is written.  Pure, no allocation, one pass over
 * the map (two when max_points < dims.w * dims.h: the first counts).
 */
#ifndef K_DISP_TO_POINTS_S16_H
#define K_DISP_TO_POINTS_S16_H

#include <stdint.h>

#include "lrv_kernel.h"

#define K_DISP_TO_POINTS_MAX_W 512
#define K_DISP_TO_POINTS_MAX_H 384
#define K_DISP_TO_POINTS_MAX_DISP_Q11_4 (128 * 16)     /* disparities at or beyond 128 px are skipped */
#define K_DISP_TO_POINTS_MAX_RANGE_MM 32000         /* bound on max_range_mm (int16 output) */
#define K_DISP_TO_POINTS_MAX_T_MM (1 << 20)         /* bound on |t_mm| (accumulator headroom) */
#define K_DISP_TO_POINTS_MAX_POINTS (K_DISP_TO_POINTS_MAX_W * K_DISP_TO_POINTS_MAX_H)

/* The rig's calibration (init-time input of k_disp_to_points_params_init):
 * pinhole intrinsics of the left rectified camera in pixels, the stereo
 * baseline and the camera -> body transform. */
typedef struct {
    float fx, fy, cx, cy;             /* px; fx, fy > 0 */
    float baseline_m;                 /* > 0 */
    float R_body_cam[9];              /* row-major, p_body = R p_cam + t; |R_ij| <= 1 */
    float t_body_cam[3];              /* metres, |t_k| <= 1000 */
} k_disp_to_points_rig_t;

/* Tables built by k_disp_to_points_params_init; the image size is fixed
 * with them (dims: the kernel takes no dims argument). */
typedef struct {
    k_dims_t dims;                                        /* disparity map size, <= MAX_W x MAX_H */
    int32_t z_lut_mm[K_DISP_TO_POINTS_MAX_DISP_Q11_4];   /* camera Z (mm) for each disparity value d_q11_4 >= 1, rounded */
    int32_t kx_q15_16[K_DISP_TO_POINTS_MAX_W];           /* (u - cx) / fx in Q16 */
    int32_t ky_q15_16[K_DISP_TO_POINTS_MAX_H];           /* (v - cy) / fy in Q16 */
    int32_t R_q1_14[9];                      /* camera -> body rotation in Q14, row-major */
    int32_t t_mm[3];
    int32_t max_range_mm;                  /* points with camera Z beyond this are dropped (<= 32000) */
    int32_t min_disp_q11_4;                   /* disparities below this are dropped (>= 1) */
    k_disp_to_points_rig_t rig;            /* the calibration the tables came from, for the float twin only */
} k_disp_to_points_params_t;

/* Builds the tables for a dims-sized disparity map from the rig calibration.
 * dims.w in 1..K_DISP_TO_POINTS_MAX_W, dims.h in 1..K_DISP_TO_POINTS_MAX_H
 * (LRV_ERR_SIZE); fx, fy, baseline_m > 0, max_range_m in (0, 32] and every
 * |R| <= 1, |t| <= 1000 m, all finite (LRV_ERR_RANGE); NULL pointers
 * LRV_ERR_ARG; p is untouched on error.  Sets min_disp_q11_4 from
 * max_range_m; a caller may raise it afterwards to drop far points.
 * Init-time (double arithmetic), no allocation. */
lrv_status_t k_disp_to_points_params_init(k_disp_to_points_params_t *p, k_dims_t dims,
                                          const k_disp_to_points_rig_t *rig, float max_range_m);

/* The kernel; see the header comment.  xyz_mm gets 3 int16_t per point
 * (interleaved x, y, z, body frame, mm) and pixel_idx one int32_t per point
 * (v * dims.w + u), both with room for max_points points; *n_points the
 * count.  LRV_ERR_ARG on NULL; LRV_ERR_SIZE on bad dimensions in p, a
 * negative max_points or more qualifying pixels than max_points;
 * LRV_ERR_RANGE on parameters outside the bounds above.  Nothing is written
 * on error (with max_points below dims.w * dims.h the pixels are counted
 * first).  No allocation. */
lrv_status_t k_disp_to_points_s16(const k_disp_to_points_params_t *p, const int16_t *disp_q11_4,
                                  int16_t *xyz_mm, int32_t *pixel_idx, int32_t max_points,
                                  int32_t *n_points);

/* Float twin: the same points (selected by the same integer rule on d) in
 * metres, from the float calibration p->rig: Z = fx B / (d / 16),
 * p_cam = ((u - cx) Z / fx, (v - cy) Z / fy, Z), p_body = R p_cam + t.
 * Same arguments (xyz_m in metres) and errors. */
lrv_status_t k_disp_to_points_s16_ref(const k_disp_to_points_params_t *p, const int16_t *disp_q11_4,
                                      float *xyz_m, int32_t *pixel_idx, int32_t max_points,
                                      int32_t *n_points);

#endif
