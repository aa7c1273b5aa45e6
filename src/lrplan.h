/* lrplan.h - the long-range planner's output (docs/nav.md): the cost to the
 * goal of every cell of the h-polar map and the route, as the short-range
 * planner and the tools read it.  The planner itself (Dijkstra over the
 * h-polar costs: lp_cfg_t, lp_state_t, lp_init, lp_step) is declared below
 * the output type. */
#ifndef LRV_LRPLAN_H
#define LRV_LRPLAN_H

#include <stdint.h>

#include "hpolar_geom.h"
#include "lrv_msg.h"
#include "lrv_status.h"

#define LP_MAX_ROUTE 1024                  /* cells of the route, robot to goal */
#define LP_UNREACHABLE UINT32_MAX          /* cost to goal of a cell the goal cannot be reached from */

typedef struct {
    lrv_stamp_t stamp;                     /* the map's */
    lrv_vehicle_pose_t pose;               /* the pose the map was centred at */
    double centre_x_m, centre_y_m;         /* world position of the h-polar map's centre */
    double goal_x_m, goal_y_m;             /* the goal, world */
    int32_t goal_cell;                     /* the cell holding the goal (row 150 beyond 200 m) */
    uint8_t reachable;                     /* 1: the robot's cell has a finite cost to the goal */
    uint8_t goal_blocked;                  /* 1: the goal's cell is lethal (the plan goes to the
                                              nearest reachable cell; lrplan.c says which) */
    uint16_t reserved;                     /* 0 */
    int32_t n_route;                       /* cells of route, 0 when not reachable */
    int32_t route[LP_MAX_ROUTE];           /* cell indices from the robot's cell to the goal's */
    uint32_t cost_to_goal[HP_CELLS];       /* LP_UNREACHABLE where the goal cannot be reached */
} lp_out_t;

/* Cost to the goal of the cell that holds the world point (wx, wy);
 * LP_UNREACHABLE for NULL, a non-finite point, or a cell the goal cannot be
 * reached from. */
uint32_t lp_cost_at(const lp_out_t *plan, double wx, double wy);

#endif
