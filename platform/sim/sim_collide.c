/* sim_collide.c - support functions of the upright shapes for libccd. */
#include "sim/sim_collide.h"

#include <ccd/ccd.h>
#include <ccd/vec3.h>
#include <math.h>

static void support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const sim_shape_t *s = obj;
    double dx = ccdVec3X(dir), dy = ccdVec3Y(dir), dz = ccdVec3Z(dir);
    double px, py, pz = dz >= 0 ? s->half[2] : -s->half[2];
    if (s->kind == SIM_SHAPE_CYLINDER) {
        double n = sqrt(dx * dx + dy * dy);
        px = n > 1e-12 ? s->half[0] * dx / n : 0.0;
        py = n > 1e-12 ? s->half[0] * dy / n : 0.0;
    } else {
        double c = cos(s->yaw), sn = sin(s->yaw);
        double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;   /* into the box frame */
        double bx = lx >= 0 ? s->half[0] : -s->half[0], by = ly >= 0 ? s->half[1] : -s->half[1];
        px = c * bx - sn * by;
        py = sn * bx + c * by;
    }
    ccdVec3Set(out, s->c[0] + px, s->c[1] + py, s->c[2] + pz);
}

static void center(const void *obj, ccd_vec3_t *out)
{
    const sim_shape_t *s = obj;
    ccdVec3Set(out, s->c[0], s->c[1], s->c[2]);
}

int sim_shapes_intersect(const sim_shape_t *a, const sim_shape_t *b)
{
    ccd_t ccd;
    double dx = (double)a->c[0] - b->c[0], dy = (double)a->c[1] - b->c[1];
    double r = sim_shape_bound_radius(a) + sim_shape_bound_radius(b);
    if (dx * dx + dy * dy > r * r || fabs((double)a->c[2] - b->c[2]) > (double)a->half[2] + b->half[2])
        return 0;
    CCD_INIT(&ccd);
    ccd.support1 = support;
    ccd.support2 = support;
    ccd.center1 = center;
    ccd.center2 = center;
    ccd.max_iterations = 100;
    return ccdGJKIntersect(a, b, &ccd) ? 1 : 0;
}

double sim_shape_bound_radius(const sim_shape_t *s)
{
    if (s->kind == SIM_SHAPE_CYLINDER)
        return s->half[0];
    return sqrt((double)s->half[0] * s->half[0] + (double)s->half[1] * s->half[1]);
}
