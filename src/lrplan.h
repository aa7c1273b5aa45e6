/* lrplan.h - the long-range planner's output (docs/nav.md): the cost to the
 * goal of every cell of the h-polar map and the route, as the short-range
 * planner and the tools read it.  The planner itself (Dijkstra over the
 * h-polar costs: lp_cfg_t, lp_state_t, lp_init, lp_step) is declared below
 * the output type. */
#ifndef LRV_LRPLAN_H
#define LRV_LRPLAN_H

#include <stddef.h>
#include <stdint.h>

#include "hpolar.h"
#include "hpolar_geom.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"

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

/* ---- the planner (lp_init, lp_step): Dijkstra to the goal ---------------------
 *
 * Per step (lp_step, the planner's long loop, 500 ms), on the h-polar map's
 * latest output (hp_out_t, read during the step) and the goal in the world:
 *
 * Graph.  One node per cell (i, s) of the map and one more, LP_HUB, the
 * robot itself: the map's centre, where all of row 0's cells meet.  A cell's
 * neighbours are its 8-neighbourhood on the polar grid: (i, s +- 1) (sectors
 * wrap: 359 and 0 are neighbours), (i +- 1, s) and (i +- 1, s +- 1) where
 * those rows exist; every row-0 cell is also a neighbour of LP_HUB.  Edge
 * lengths are the distances between the cells' centres (hp_cell_centre:
 * mid range, mid bearing; row 150 at its nominal 250 m) in whole mm,
 * rounded, at least 1, made once at init in double (lrv_sincos_det):
 *   lateral  (i, s)-(i, s+1):       2 r_i sin(0.5 deg)
 *   radial   (i, s)-(i+1, s):       r_{i+1} - r_i
 *   diagonal (i, s)-(i+1, s+-1):    sqrt(r_i^2 + r_{i+1}^2 - 2 r_i r_{i+1} cos 1 deg)
 *   hub      LP_HUB-(0, s):         r_0 = 100 mm (LP_HUB_MM)
 * with r_i the centre range of row i (lp_edge_len_mm gives them).
 *
 * Edge cost and its integer format.  Crossing the edge a-b costs
 * (cost_a + cost_b) * len_mm: twice the integral of the cost along the
 * straight line between the centres, each half at its own cell's cost (the
 * hub takes the cost of the row-0 cell at the other end).  cost_to_goal is
 * the sum along the cheapest path, in units of cost x mm x 2 (cost x metre
 * x 2000).  Internally it is uint64: an edge is at most 2 * 255 * 63355 mm
 * (row 149 to row 150's nominal centre) < 2^25, a shortest path is simple
 * (at most LP_NODES edges), so every sum is < 2^41 and cannot overflow.
 * Written out as uint32 saturated at LP_UNREACHABLE - 1: a path would need
 * 8.4 km at cost 255 (43 km at the default cost_unexplored 50) to reach it,
 * against the map's 400 m across; it saturates rather than wraps.
 *
 * Lethal cells (cost >= the map's cost_lethal) are never entered: they keep
 * LP_UNREACHABLE, as does every cell the search cannot reach.  LP_HUB is
 * never lethal, so the robot leaves through any non-lethal row-0 cell.
 *
 * Goal.  goal_cell = hp_cell_of_world(map centre, goal): a goal beyond 200 m
 * lies in row 150 at its bearing.  If that cell is lethal, goal_blocked = 1
 * and the search starts instead from the nearest non-lethal cell: the one
 * whose centre is nearest the goal in the world (squared distance in double,
 * ties to the lower index); if there is none, nothing is reachable.  The
 * cell the search starts from (the "target") has cost_to_goal 0.
 *
 * Search.  Dijkstra from the target over the graph with an indexed binary
 * heap (decrease-key) keyed by (cost, node index), so ties pop in a fixed
 * order: the same result on every target.  Static memory in lp_state_t.
 *
 * Route.  route[0] is the row-0 cell the robot leaves by: the one with the
 * least edge(LP_HUB, x) + cost_to_goal(x), ties to the sector nearest the
 * map pose's heading (yaw, a bearing), then the lower index.  From each cell
 * the route steps to the neighbour (never LP_HUB) with the least
 * edge + cost_to_goal among those with a lower cost_to_goal, ties to the
 * lower cost_to_goal, then the lower index: the steepest descent of
 * cost_to_goal, and each step an edge of a shortest path, so the route is a
 * cheapest path and its cost falls strictly to 0 at the target, where it
 * ends.  It is cut after LP_MAX_ROUTE cells (route[n_route - 1] is then not
 * the target); entries from n_route on are -1.  reachable = 1 when LP_HUB
 * has a finite cost; otherwise n_route = 0.  Near the robot a lateral step
 * is a few mm and a diagonal rounds to the radial step's length, so on
 * even ground several row-0 cells tie (within +-4 sectors of the goal's
 * bearing): the heading picks among them, so the robot is not asked to
 * turn for nothing.
 *
 * Output: lp_out_t above; stamp, pose and centre are the map's.
 *
 * Bad input (nothing changes, out not written): NULL (s, in, out, in->map)
 * LRV_ERR_ARG; before lp_init LRV_ERR_STATE; LRV_ERR_RANGE for a stamp not
 * after the last step's, a goal that is not finite (or beyond 1e9 m), a map
 * stamped after in->stamp or more than cfg.max_map_age_ns before it, a map
 * centre that is not finite, or a map with cost_lethal 0.
 *
 * Memory: lp_state_t (about 0.9 MiB: costs, heap and positions of
 * LP_NODES nodes) and lp_out_t (about 0.22 MiB) are caller-owned, static;
 * nothing allocates; every loop is bounded (each node leaves the heap once).
 * Telemetry: steps counted and timed by cfg.clock against cfg.period_ns.
 * Notes: docs/tuning/lrplan.md.  Timing: platform/timing/lrv_timing_lrplan.c
 * ("lrplan_step"). */

#define LP_HUB        HP_CELLS                  /* the robot's node */
#define LP_NODES      (HP_CELLS + 1)
#define LP_HUB_MM     100u                      /* LP_HUB to a row-0 cell */
#define LP_PERIOD_NS  INT64_C(500000000)        /* the planner's long loop, 2 Hz */
#define LP_MAX_GOAL_M 1e9

typedef struct {
    int64_t max_map_age_ns;       /* a map older than this at the step is refused, 0..1 h (default 2 s) */
    lrv_clock_t clock;            /* times every lp_step for the telemetry (default none) */
    int64_t period_ns;            /* a step's budget for the telemetry (default LP_PERIOD_NS) */
} lp_cfg_t;

/* Defaults: max_map_age_ns 2 s, no clock, period 500 ms. */
void lp_cfg_default(lp_cfg_t *cfg);
/* Which field of cfg is invalid ("max_map_age_ns", "period_ns"), or NULL. */
const char *lp_cfg_check(const lp_cfg_t *cfg);

typedef struct {
    lrv_stamp_t stamp;            /* the step's time, strictly increasing */
    double goal_x_m, goal_y_m;    /* the goal, world */
    const hp_out_t *map;          /* the h-polar map's output, read during the step */
} lp_in_t;

_Static_assert(offsetof(lp_in_t, map) == 32, "lp_in_t's fixed part is the same on every target");

typedef struct {
    lp_cfg_t cfg;
    int ready;
    int32_t n_heap;
    lrv_telemetry_t tel;
    int64_t last_t_ns;            /* the last step's stamp, INT64_MIN before any */
    uint32_t lat_mm[HP_ROWS];     /* edge lengths: lateral in row i */
    uint32_t rad_mm[HP_ROWS];     /* radial row i to i + 1 (i < HP_ROWS - 1) */
    uint32_t diag_mm[HP_ROWS];    /* diagonal row i to i + 1 */
    double row_centre_m[HP_ROWS];
    double sec_cos[HP_SECTORS], sec_sin[HP_SECTORS];
    uint64_t dist[LP_NODES];      /* cost to the target, UINT64_MAX unreached */
    int32_t heap[LP_NODES];       /* node indices, a binary min-heap on (dist, index) */
    int32_t pos[LP_NODES];        /* a node's place in heap, -1 never queued, -2 settled */
} lp_state_t;

/* Validates cfg and builds the edge lengths.  LRV_ERR_ARG on NULL,
 * LRV_ERR_RANGE for a bad field (lp_cfg_check).  s is not ready on error. */
lrv_status_t lp_init(lp_state_t *s, const lp_cfg_t *cfg);

/* One plan as above.  LRV_OK with out filled; errors as in "Bad input".
 * Never allocates. */
lrv_status_t lp_step(lp_state_t *s, const lp_in_t *in, lp_out_t *out);

/* A copy of the module's telemetry; LRV_ERR_ARG on NULL. */
lrv_status_t lp_telemetry(const lp_state_t *s, lrv_telemetry_t *out);

/* The length in mm of the edge between nodes a and b (cells or LP_HUB), 0
 * when they are not neighbours, equal, out of range, or s is not ready. */
uint32_t lp_edge_len_mm(const lp_state_t *s, int32_t a, int32_t b);

#endif
