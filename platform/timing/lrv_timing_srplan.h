/* lrv_timing_srplan.h - timing entries of the short-range planner
 * (src/srplan.h) and the controller (src/controller.h), fast loop.
 *
 * srplan_step: one sp_step on a realistic map: the forest world of training
 * seed 3, its default course, the robot on the route at waypoint
 * LRV_TM_SP_WAYPOINT heading to the next one, its near (10 cm, 10 m) and
 * far (20 cm, 24 m) grids rasterised from the world's collision shapes (a
 * cell is an obstacle when its square overlaps a shape low enough to hit
 * the body, sim_world_clearance; every other cell free: more obstacles than
 * stereo would see, never fewer), the course's goal, and a long-range plan
 * whose cost is the distance to the goal along the route (straight to the
 * route point 20 m ahead, then the route).  Built once in setup; each step
 * advances the stamps by 100 ms on the same pose and maps at 0.8 m/s, so
 * every step does the same work.
 *
 * srplan_step_dense: the same on a synthetic worst case, 10% of the cells
 * of both grids obstacles (hashed) outside the robot's own 1.5 m, so most
 * arcs run into something a few samples out.
 *
 * controller_step: one ctl_step following a fresh command. */
#ifndef LRV_TIMING_SRPLAN_H
#define LRV_TIMING_SRPLAN_H

#include "lrv_status.h"
#include "lrv_telemetry.h"

#define LRV_TM_SP_WAYPOINT 40

lrv_status_t lrv_tm_srplan_setup(void **ctx);
lrv_status_t lrv_tm_srplan_dense_setup(void **ctx);
lrv_status_t lrv_tm_srplan_step(void *ctx);
void lrv_tm_srplan_teardown(void *ctx);
lrv_status_t lrv_tm_srplan_telemetry(void *ctx, lrv_telemetry_t *out);

lrv_status_t lrv_tm_controller_setup(void **ctx);
lrv_status_t lrv_tm_controller_step(void *ctx);
void lrv_tm_controller_teardown(void *ctx);
lrv_status_t lrv_tm_controller_telemetry(void *ctx, lrv_telemetry_t *out);

#endif
