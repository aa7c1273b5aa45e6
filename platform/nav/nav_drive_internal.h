/* nav_drive_internal.h - the closed loop's state, shared by nav_drive*.c. */
#ifndef NAV_DRIVE_INTERNAL_H
#define NAV_DRIVE_INTERNAL_H

#include "controller.h"
#include "fastloop.h"
#include "hpolar.h"
#include "log/lrv_log.h"
#include "lrplan.h"
#include "nav/nav_drive.h"
#include "sim/sim_lethal.h"
#include "sim/sim_run.h"
#include "slowloop.h"
#include "srmap.h"
#include "srplan.h"

#define ND_LO_W 160
#define ND_LO_H 120
#define ND_HI_W 512
#define ND_HI_H 384
#define ND_EYES 2

typedef struct {
    uint8_t left[ND_HI_W * ND_HI_H * 3], right[ND_HI_W * ND_HI_H * 3];
} nd_pair_t;

typedef struct {
    nd_cfg_t cfg;
    nd_result_t *res;                 /* the run's results (phase times) */
    sim_run_t sim;
    int sim_open;
    k_rbf_model_t rbf;
    fl_state_t fl[ND_EYES];
    fl_out_t fl_out[ND_EYES];
    int have_fl[ND_EYES];
    sl_state_t sl[ND_EYES];
    sl_out_t sl_out[ND_EYES];
    int have_sl[ND_EYES];
    k_plane_t plane[ND_EYES];         /* each eye's last fitted plane 0 */
    int64_t plane_t_ns[ND_EYES];
    int have_plane[ND_EYES];
    sm_state_t sm;
    sm_out_t sm_out;
    hp_state_t hp;
    hp_out_t hp_out;
    int have_map;
    lp_state_t lp;
    lp_out_t lp_out;
    int have_plan;
    sp_state_t sp;
    sp_out_t sp_out;
    ctl_state_t ctl;
    ctl_out_t ctl_out;
    nd_pair_t lo[ND_EYES], hi[ND_EYES];
    /* ground truth of the high-resolution frames, for --log */
    float gt_depth[ND_HI_W * ND_HI_H];
    uint16_t gt_oid[ND_HI_W * ND_HI_H];
    uint8_t gt_mat[ND_HI_W * ND_HI_H], gt_cls[ND_HI_W * ND_HI_H];
    sim_lethal_map_t truth;
    int have_truth;
    lrv_log_writer_t log;
    int log_open;
    double goal_x, goal_y;
    int64_t t_ns;                     /* now */
    uint32_t tick;
    uint32_t path_cap;
    int64_t stuck_t0_ns;              /* the stuck window starts here */
    uint32_t stuck_tick0;             /* path index of the window's start */
    uint32_t png_frames;
} nd_t;

/* nav_drive_eval.c: map accuracy of the h-polar map now. */
void nd_eval_map(nd_t *d, nd_result_t *res);
/* nav_drive_pics.c: the figure of this slow frame into cfg.png_dir. */
lrv_status_t nd_picture(nd_t *d, nd_result_t *res);

#endif
