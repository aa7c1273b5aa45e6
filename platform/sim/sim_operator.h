/* sim_operator.h - the operator's tools for a closed-loop run (host only):
 * where the robot truly is, how far along the course's reference route it
 * has come, whether it just hit something, and the intervention that puts
 * it back on the route.
 *
 * lrv-drive (the in-process closed loop) drives a sim_run_t with its own
 * wheel commands; these functions are what a field operator with a
 * ground-truth survey would have.  Flight code never sees any of it.
 *
 * Frames and units: world x east, y north, metres; headings and yaws
 * counter-clockwise from east, radians, in (-pi, pi] (sim_world.h).  A route
 * is the course's polyline of waypoints (sim_course.h), taken as straight
 * segments between them; progress is arc length along it from the start.
 *
 * Nothing here allocates; every function is deterministic (no clocks, no
 * random draws: a placement leaves the pose noise's stream untouched).
 */
#ifndef SIM_OPERATOR_H
#define SIM_OPERATOR_H

#include <stdint.h>

#include "log/lrv_log.h"
#include "lrv_status.h"
#include "sim/sim_run.h"
#include "sim/sim_world.h"

/* A point of a route and what the route does there. */
typedef struct {
    double x, y;            /* the point, world m */
    double heading_rad;     /* direction of its segment, atan2(north, east) */
    double progress_m;      /* arc length from the route's start to the point */
    double distance_m;      /* from the query position to the point (0 for sim_route_at) */
    uint32_t segment;       /* the point lies on waypoints segment .. segment + 1 */
    uint32_t reserved;
} sim_route_point_t;

/* The point of c's route nearest to (x, y) (exact on the polyline; of equally
 * near points the one with the least progress).  LRV_ERR_ARG on NULL,
 * LRV_ERR_SIZE for a route of fewer than 2 waypoints, LRV_ERR_RANGE for a
 * non-finite position; *out untouched on error. */
lrv_status_t sim_route_nearest(const sim_course_t *c, double x, double y, sim_route_point_t *out);

/* The point of c's route at progress_m (clamped to 0 .. the route's length).
 * Errors as sim_route_nearest (LRV_ERR_RANGE for NaN progress). */
lrv_status_t sim_route_at(const sim_course_t *c, double progress_m, sim_route_point_t *out);

/* Puts the vehicle at rest at (x, y) with heading yaw, settled on the
 * terrain (z, roll, pitch from the ground under its wheels), as
 * sim_vehicle_init does.  Kept across it: the odometer, the collision count
 * and the simulated time; cleared: wheel speeds and the last-step collision
 * flag.  s->pose is updated: truth from the new pose, measured = truth plus
 * the pose noise's current bias (no white noise drawn).  The scripted route
 * follower continues from the route's segment nearest the new position.
 * Errors, on which nothing changes: LRV_ERR_ARG on NULL, LRV_ERR_STATE when
 * the run is not open or when the body would overlap an obstacle there
 * ("refused: inside an obstacle"), LRV_ERR_RANGE for a non-finite value or a
 * footprint not wholly inside the world. */
lrv_status_t sim_run_place(sim_run_t *s, double x, double y, double yaw);

/* The intervention: puts the vehicle back, by ground truth, on its course's
 * reference route at the route's point nearest the true position, facing
 * along the route there (sim_run_place at sim_route_nearest).  *where (may
 * be NULL) gets that route point, also on a refusal.  Errors as
 * sim_run_place. */
lrv_status_t sim_run_put_back(sim_run_t *s, sim_route_point_t *where);

/* Progress of the true position along the course's route: its nearest
 * route point (sim_route_nearest).  LRV_ERR_ARG on NULL, LRV_ERR_STATE when
 * the run is not open. */
lrv_status_t sim_run_progress(const sim_run_t *s, sim_route_point_t *out);

/* 1 when the last sim_run_step's motion was refused because the body would
 * have hit an obstacle (the vehicle stopped where it was), else 0 (also for
 * NULL or a closed run). */
int sim_run_collided(const sim_run_t *s);

/* Steps refused by collisions since sim_run_open (placements keep it); 0 for
 * NULL. */
uint32_t sim_run_collisions(const sim_run_t *s);

/* The true pose now (body origin on the ground under the vehicle centre;
 * attitude roll, pitch, yaw; velocity and rates), as s->pose.truth.
 * LRV_ERR_ARG on NULL, LRV_ERR_STATE when the run is not open. */
lrv_status_t sim_run_truth(const sim_run_t *s, lrv_pose_state_t *out);

#endif
