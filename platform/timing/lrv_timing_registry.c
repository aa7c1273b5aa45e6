/* lrv_timing_registry.c - every timed unit of work and the loop it runs in.
 *
 * One line per entry: name, loop, timed runs, what one step is, setup, step,
 * teardown.  The fixed-point helpers are charged to the fast loop, the
 * tighter budget they must fit; CRC and the log reader to the slow loop,
 * where 512x384 frames are recorded and replayed.  Runs are sized so that
 * the whole wall-clock pass takes a few seconds. */
#include "timing/lrv_timing.h"
#include "timing/lrv_timing_entries.h"
#include "timing/lrv_timing_convfeat.h"
#include "timing/lrv_timing_hpolar.h"
#include "timing/lrv_timing_learn.h"
#include "timing/lrv_timing_lrplan.h"
#include "timing/lrv_timing_nav.h"
#include "timing/lrv_timing_planes.h"
#include "timing/lrv_timing_pyramid.h"
#include "timing/lrv_timing_pyramid_module.h"
#include "timing/lrv_timing_slowloop.h"
#include "timing/lrv_timing_srplan.h"
#include "timing/lrv_timing_stereo.h"
#include "timing/lrv_timing_sup.h"
#include "timing/lrv_timing_sup_kernels.h"

const lrv_timing_entry_t lrv_timing_registry[] = {
    { "fixed_sat_add_s32_64k",      LRV_LOOP_FAST, 200, "64K lrv_sat_add_s32",
      lrv_tm_fixed_setup, lrv_tm_fixed_sat_add_s32_step, lrv_tm_fixed_teardown, NULL },
    { "fixed_rshift_round_s32_64k", LRV_LOOP_FAST, 200, "64K lrv_rshift_round_s32, shifts 0..23",
      lrv_tm_fixed_setup, lrv_tm_fixed_rshift_round_s32_step, lrv_tm_fixed_teardown, NULL },
    { "fixed_qmul_q15_mac_64k",     LRV_LOOP_FAST, 200, "64K lrv_qmul_q0_15 MACs, 256 dots of 256",
      lrv_tm_fixed_setup, lrv_tm_fixed_qmul_q15_mac_step, lrv_tm_fixed_teardown, NULL },
    { "fixed_sat_s32_to_u8_64k",    LRV_LOOP_FAST, 200, "64K lrv_sat_s32_to_u8",
      lrv_tm_fixed_setup, lrv_tm_fixed_sat_s32_to_u8_step, lrv_tm_fixed_teardown, NULL },
    { "k_crc32_u8_1mib",            LRV_LOOP_SLOW, 100, "CRC-32 of 1 MiB",
      lrv_tm_crc32_setup, lrv_tm_crc32_step, lrv_tm_crc32_teardown, NULL },
    { "log_read_stereo_512x384",    LRV_LOOP_SLOW,  60, "lrv_log_next + decode of one stereo record",
      lrv_tm_log_read_setup, lrv_tm_log_read_step, lrv_tm_log_read_teardown, NULL },
    { "k_sad_stereo_u8_512x384x64", LRV_LOOP_SLOW,  60, "one 512x384 grey pair, 64 disparities, block 9",
      lrv_tm_stereo_512_setup, lrv_tm_stereo_step, lrv_tm_stereo_teardown, NULL },
    { "k_sad_stereo_u8_160x120x32", LRV_LOOP_FAST, 200, "one 160x120 grey pair, 32 disparities, block 9",
      lrv_tm_stereo_160_setup, lrv_tm_stereo_step, lrv_tm_stereo_teardown, NULL },
    { "gp_fit_3planes_100k",     LRV_LOOP_SLOW,  60, "gp_fit: 3 ground planes of one eye's ~100k-point cloud",
      lrv_tm_gp_fit_setup, lrv_tm_gp_fit_step, lrv_tm_gp_fit_teardown, lrv_tm_gp_fit_telemetry },
    { "k_hough_vote_s16_1024",   LRV_LOOP_SLOW, 100, "Hough vote of 1024 points x 4096 normals, tensor cleared",
      lrv_tm_hough_vote_setup, lrv_tm_hough_vote_step, lrv_tm_hough_vote_teardown, NULL },
    { "k_plane_dist_s16_100k_3", LRV_LOOP_SLOW, 100, "nearest of 3 planes for ~100k points",
      lrv_tm_plane_dist_setup, lrv_tm_plane_dist_step, lrv_tm_plane_dist_teardown, NULL },
    { "k_disp_to_points_s16_512x384", LRV_LOOP_SLOW, 100, "flat-ground disparity map to body points",
      lrv_tm_points_setup, lrv_tm_points_step, lrv_tm_points_teardown, NULL },
    { "k_region_moments_s16_512x384", LRV_LOOP_SLOW, 100, "count/mean/var of 52x39 10x10 regions",
      lrv_tm_moments_setup, lrv_tm_moments_step, lrv_tm_moments_teardown, NULL },
    { "k_gauss_window3_u8_12x25_grid4", LRV_LOOP_SLOW, 100, "12288 G/F/O windows of 12x25 on a 4-px grid",
      lrv_tm_gauss_setup, lrv_tm_gauss_window3_step, lrv_tm_gauss_teardown, NULL },
    { "k_gauss_sep_u8_512x384_n25", LRV_LOOP_SLOW, 100, "dense 25-tap separable blur of a grey image",
      lrv_tm_gauss_setup, lrv_tm_gauss_sep25_step, lrv_tm_gauss_teardown, NULL },
    { "k_gauss_sep_u8_512x384_n7", LRV_LOOP_SLOW, 100, "dense 7-tap separable blur of a grey image",
      lrv_tm_gauss_setup, lrv_tm_gauss_sep7_step, lrv_tm_gauss_teardown, NULL },
    { "sup_step_512x384",             LRV_LOOP_SLOW, 40, "supervisor: stereo, points, planes, moments, footlines",
      lrv_tm_sup_setup, lrv_tm_sup_step, lrv_tm_sup_teardown, lrv_tm_sup_telemetry },
    { "sup_labels_512x384",           LRV_LOOP_SLOW, 40, "supervisor: default window grid and its labels",
      lrv_tm_sup_setup, lrv_tm_sup_labels_step, lrv_tm_sup_teardown, NULL },
    { "k_warp_affine_u8_pyramid_7rows", LRV_LOOP_SLOW, 100, "7 pyramid rows of a 512x384 frame, sub 6.7..1, 3 deg",
      lrv_tm_pyramid_setup, lrv_tm_pyramid_warp_step, lrv_tm_pyramid_teardown, NULL },
    { "k_yuv_u8_512x384",               LRV_LOOP_SLOW, 100, "RGB to Y, U, V planes of one 512x384 frame",
      lrv_tm_pyramid_setup, lrv_tm_pyramid_yuv_step, lrv_tm_pyramid_teardown, NULL },
    { "k_contrast_norm_u8_512x80",      LRV_LOOP_SLOW, 100, "Y / (16x16 smooth mean + 1) of a 512x80 row",
      lrv_tm_pyramid_setup, lrv_tm_pyramid_cnorm_step, lrv_tm_pyramid_teardown, NULL },
    { "pyr_step_512x384",               LRV_LOOP_SLOW, 100, "pyramid module: 7 rows (warp, YUV, contrast norm, Q5.10) + 380 windows, 3 deg roll",
      lrv_tm_pyr_module_setup, lrv_tm_pyr_module_step, lrv_tm_pyr_module_teardown, NULL },
    { "k_convfeat_s16_512",        LRV_LOOP_SLOW, 100, "conv features of one 3x12x512 pyramid row (122 windows)",
      lrv_tm_convfeat_setup, lrv_tm_convfeat_row512_step, lrv_tm_convfeat_teardown, NULL },
    { "k_convfeat_s16_7x500",      LRV_LOOP_SLOW,  60, "conv features of a frame's 7 rows of 3x12x500 (7x120 windows)",
      lrv_tm_convfeat_setup, lrv_tm_convfeat_frame_step, lrv_tm_convfeat_teardown, NULL },
    { "k_rbf_u8_100_windows",      LRV_LOOP_SLOW, 200, "k_rbf_u8: 100 scattered 10x10 YUV windows x 100 centres",
      lrv_tm_rbf_setup, lrv_tm_rbf_window_step, lrv_tm_rbf_teardown, NULL },
    { "k_rbf_row_u8_512_step4",    LRV_LOOP_SLOW, 200, "k_rbf_row_u8: one 512-wide 10-row strip at step 4, 126 windows",
      lrv_tm_rbf_setup, lrv_tm_rbf_row_step, lrv_tm_rbf_teardown, NULL },
    { "k_logreg_sgd_s16_5000",     LRV_LOOP_SLOW, 100, "one epoch: k_logreg_sgd_s16 over 5 x 1000 ring-buffer samples",
      lrv_tm_logreg_setup, lrv_tm_logreg_sgd_step, lrv_tm_logreg_teardown, NULL },
    { "k_logreg_forward_s16_4096", LRV_LOOP_SLOW, 100, "k_logreg_forward_s16: 5 regressions on 4096 windows",
      lrv_tm_logreg_setup, lrv_tm_logreg_forward_step, lrv_tm_logreg_teardown, NULL },
    { "slowloop_512x384_conv",      LRV_LOOP_SLOW, 20, "slow loop sl_step at full buffers (5 x 1000), conv features: all of the stages below",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_step, lrv_tm_slowloop_teardown, lrv_tm_slowloop_telemetry },
    { "slowloop_512x384_rbf",       LRV_LOOP_SLOW, 20, "slow loop sl_step at full buffers (5 x 1000), RBF features",
      lrv_tm_slowloop_rbf_setup, lrv_tm_slowloop_step, lrv_tm_slowloop_teardown, lrv_tm_slowloop_telemetry },
    { "slowloop_stage_stereo",      LRV_LOOP_SLOW, 20, "slow loop stage: grey + k_sad_stereo_u8 of the pair (part of sup_step)",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_stereo_step, lrv_tm_slowloop_teardown, NULL },
    { "slowloop_stage_sup",         LRV_LOOP_SLOW, 20, "slow loop stage: sup_step (stereo + the supervisor's rest)",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_sup_step, lrv_tm_slowloop_teardown, NULL },
    { "slowloop_stage_pyramid",     LRV_LOOP_SLOW, 40, "slow loop stage: pyr_step on plane 0",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_pyr_step, lrv_tm_slowloop_teardown, NULL },
    { "slowloop_stage_features_conv", LRV_LOOP_SLOW, 40, "slow loop stage: sl_features, conv, every window",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_features_step, lrv_tm_slowloop_teardown, NULL },
    { "slowloop_stage_features_rbf", LRV_LOOP_SLOW, 40, "slow loop stage: sl_features, RBF, every window",
      lrv_tm_slowloop_rbf_setup, lrv_tm_slowloop_features_step, lrv_tm_slowloop_teardown, NULL },
    { "slowloop_stage_labels",      LRV_LOOP_SLOW, 40, "slow loop stage: sup_label_windows of every pyramid window",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_labels_step, lrv_tm_slowloop_teardown, NULL },
    { "slowloop_stage_train_5000",  LRV_LOOP_SLOW, 40, "slow loop stage: sl_train, one SGD epoch over 5 x 1000 live samples",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_train_step, lrv_tm_slowloop_teardown, NULL },
    { "slowloop_stage_classify",    LRV_LOOP_SLOW, 40, "slow loop stage: sl_classify, every window",
      lrv_tm_slowloop_setup, lrv_tm_slowloop_classify_step, lrv_tm_slowloop_teardown, NULL },
    { "hpolar_step",                LRV_LOOP_SLOW, 60, "h-polar map hp_step: re-centre a populated map, decay, 2 x 854 points, costs, both grids fused",
      lrv_tm_hpolar_setup, lrv_tm_hpolar_step, lrv_tm_hpolar_teardown, lrv_tm_hpolar_telemetry },
    { "lrplan_step",                LRV_LOOP_SLOW, 60, "long-range planner lp_step: Dijkstra over the whole h-polar map, costs out, the route",
      lrv_tm_lrplan_setup, lrv_tm_lrplan_step, lrv_tm_lrplan_teardown, lrv_tm_lrplan_telemetry },
    { "fastloop_160x120",           LRV_LOOP_FAST, 200, "fast loop fl_step of one eye: grey, 160x120x32 stereo, points, plane heights, classes",
      lrv_tm_fastloop_setup, lrv_tm_fastloop_step, lrv_tm_fastloop_teardown, lrv_tm_fastloop_telemetry },
    { "srmap_step",                 LRV_LOOP_FAST, 200, "short-range maps sm_step: 2 fast-loop messages, 2 slow stereo sets every 5th step, scrolling at 1.2 m/s",
      lrv_tm_srmap_setup, lrv_tm_srmap_step, lrv_tm_srmap_teardown, lrv_tm_srmap_telemetry },
    { "srplan_step",                LRV_LOOP_FAST, 200, "short-range planner sp_step: 63 arcs, libccd checks on forest-3's grids, plan mediation",
      lrv_tm_srplan_setup, lrv_tm_srplan_step, lrv_tm_srplan_teardown, lrv_tm_srplan_telemetry },
    { "srplan_step_dense",          LRV_LOOP_FAST, 200, "sp_step on hashed grids, 10% obstacles outside 1.5 m (worst case)",
      lrv_tm_srplan_dense_setup, lrv_tm_srplan_step, lrv_tm_srplan_teardown, lrv_tm_srplan_telemetry },
    { "controller_step",            LRV_LOOP_FAST, 1000, "controller ctl_step: watchdog, ramps, wheel speeds",
      lrv_tm_controller_setup, lrv_tm_controller_step, lrv_tm_controller_teardown, lrv_tm_controller_telemetry },
};

const size_t lrv_timing_registry_count = sizeof lrv_timing_registry / sizeof lrv_timing_registry[0];
