/* sim_collide.h - convex shapes and their intersection through libccd (GJK).
 *
 * Shapes are upright: boxes turn about the vertical axis only, cylinders
 * stand on it.  That covers the robot's footprint and every obstacle's
 * collision volume.  World frame: x east, y north, z up, metres. */
#ifndef SIM_COLLIDE_H
#define SIM_COLLIDE_H

#include <stdint.h>

typedef enum { SIM_SHAPE_BOX = 0, SIM_SHAPE_CYLINDER = 1 } sim_shape_kind_t;

typedef struct {
    uint8_t kind;          /* sim_shape_kind_t */
    double c[3];           /* centre of the volume */
    double half[3];        /* box: half extents along its own x, y, z */
    double radius;         /* cylinder radius; half[2] is its half height */
    double yaw;            /* box: rotation about z, rad */
} sim_shape_t;

/* 1 if a and b overlap, 0 if not (libccd GJK, at most 100 iterations). */
int sim_shapes_intersect(const sim_shape_t *a, const sim_shape_t *b);

/* Conservative horizontal radius of the shape around its centre, for broad
 * phase culling. */
double sim_shape_bound_radius(const sim_shape_t *s);

#endif
