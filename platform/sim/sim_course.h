/* sim_course.h - the named courses of a world (host only).
 *
 * Every world has the same three courses, laid out side by side in three
 * lanes about 90 m wide (the lane order, the layout's heading and mirror, the
 * curves and the structures vary with the seed):
 *   "default"    the biome's trail or road, a meander from start to goal: a
 *                dirt two-track with grass between the ruts (meadow), a narrow
 *                dirt two-track with leaf litter between, lined with dry scrub
 *                (forest, after figure 6.11), a sandy track through the scrub
 *                (scrub), a paved road (park), a gravel two-track with dirt
 *                between over the crests (hills);
 *   "cul-de-sac" after the seed's figure 6.12: a wide path leads from the start
 *                straight towards the goal into a dead-end clearing closed by
 *                hedges of scrub and bushes inside a dense wood; the real road
 *                forks off before the wood and goes round it; the reference
 *                route follows the road;
 *   "barrier"    after figure 6.14: a long tall-grass barrier (about 60 m long,
 *                5-7 m deep) crosses the straight line from start to goal; the
 *                reference route goes round its short end (a short gravel or
 *                paved path helps there, as in the thesis).
 * Goals are about 160 m from the starts in a straight line (routes 160-185 m,
 * always under 200 m).  Routes are polylines of waypoints about
 * 1 m apart from the start to the goal; along them a SIM_ROBOT_LENGTH_M x
 * SIM_ROBOT_WIDTH_M robot keeps SIM_COURSE_CLEARANCE_M from every collision
 * shape and no terrain triangle under it is steeper than
 * SIM_COURSE_MAX_SLOPE.  Nothing is ever placed in a route's corridor.
 *
 * The lab world (SIM_BIOME_LAB, sim_biome.h; `--biome lab` in the tools) is
 * the exception: it has one course only, "wall", the short closed-loop test
 * of `make test`:
 *   "wall"       start and goal 28 m apart in a straight line through the
 *                world's origin (the heading and the side of the detour drawn
 *                from the seed); halfway, a straight wall of six touching
 *                rocks (radius 0.72-0.78 m, 1.15-1.30 m high, collision
 *                cylinders of 1.2 x the radius) lies across the line, its
 *                footprint about 6.8 m wide and 1.8 m deep, reaching about
 *                2.7 m to the route's side of the line and 4.1 m to the
 *                other; the route leaves straight from the start for 3 m
 *                (start_yaw is the goal's bearing), bends out 5 m to the
 *                short side, passes the wall's end (the robot's footprint
 *                about 1.9 m from the nearest rock), comes back to the line
 *                and runs straight into the goal (30.6 m).  Its clearance and
 *                slope rules are the other courses'.  barrier / n_barrier /
 *                barrier_depth hold the wall (sim_world.h); nothing else
 *                stands in that world.
 */
#ifndef SIM_COURSE_H
#define SIM_COURSE_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_world.h"

#define SIM_COURSE_DEFAULT    "default"
#define SIM_COURSE_CUL_DE_SAC "cul-de-sac"
#define SIM_COURSE_BARRIER    "barrier"
#define SIM_COURSE_WALL       "wall"       /* the lab world's only course */

/* Number of courses of w (0 for NULL). */
uint32_t sim_world_course_count(const sim_world_t *w);
/* Course i of w, or NULL when w is NULL or i is out of range. */
const sim_course_t *sim_world_course(const sim_world_t *w, uint32_t i);
/* Looks a course up by name.  LRV_ERR_ARG on NULL, LRV_ERR_NOT_FOUND when w
 * has no such course (*out untouched). */
lrv_status_t sim_world_find_course(const sim_world_t *w, const char *name, const sim_course_t **out);
/* Names of the courses every world of the counted biomes has (not the lab
 * world's), for lists: count and name i (NULL out of range). */
uint32_t sim_course_name_count(void);
const char *sim_course_name(uint32_t i);

#endif
