/* sim_collide.h - convex shapes and their intersection through libccd (GJK).
 *
 * Shapes are upright: boxes turn about the vertical axis only, cylinders
 * stand on it.  That covers the robot's footprint and every obstacle's
 * collision volume.  World frame: x east, y north, z up, metres. */
#ifndef SIM_COLLIDE_H
#define SIM_COLLIDE_H

/* sim_shape_t (boxes and vertical cylinders, world frame) is the world's
 * collision solid, defined in sim_world.h. */
#include "sim/sim_world.h"

/* 1 if a and b overlap, 0 if not (libccd GJK, at most 100 iterations). */
int sim_shapes_intersect(const sim_shape_t *a, const sim_shape_t *b);

/* Conservative horizontal radius of the shape around its centre, for broad
 * phase culling. */
double sim_shape_bound_radius(const sim_shape_t *s);

#endif
