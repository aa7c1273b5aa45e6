/* sim_operator.c - see sim_operator.h. */
#include "sim/sim_operator.h"

#include <math.h>
#include <string.h>

static lrv_status_t route_check(const sim_course_t *c)
{
    if (!c || !c->route) return LRV_ERR_ARG;
    return c->n_route < 2 ? LRV_ERR_SIZE : LRV_OK;
}

/* Fills *out with the point at fraction t of segment k, whose start lies at
 * progress s0. */
static void route_point(const sim_course_t *c, uint32_t k, double t, double s0, sim_route_point_t *out)
{
    double ax = c->route[2 * k], ay = c->route[2 * k + 1];
    double dx = (double)c->route[2 * k + 2] - ax, dy = (double)c->route[2 * k + 3] - ay;
    memset(out, 0, sizeof *out);
    out->x = ax + t * dx;
    out->y = ay + t * dy;
    out->heading_rad = atan2(dy, dx);
    out->progress_m = s0 + t * sqrt(dx * dx + dy * dy);
    out->segment = k;
}

lrv_status_t sim_route_nearest(const sim_course_t *c, double x, double y, sim_route_point_t *out)
{
    double best = INFINITY, best_t = 0.0, best_s0 = 0.0, s0 = 0.0;
    uint32_t k, best_k = 0;
    lrv_status_t st = route_check(c);
    if (st == LRV_OK && !out) st = LRV_ERR_ARG;
    if (st != LRV_OK) return st;
    if (!isfinite(x) || !isfinite(y)) return LRV_ERR_RANGE;
    for (k = 0; k + 1 < c->n_route; k++) {
        double ax = c->route[2 * k], ay = c->route[2 * k + 1];
        double dx = (double)c->route[2 * k + 2] - ax, dy = (double)c->route[2 * k + 3] - ay;
        double l2 = dx * dx + dy * dy, t = 0.0, qx, qy, d2;
        if (l2 > 0.0) t = ((x - ax) * dx + (y - ay) * dy) / l2;
        t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
        qx = ax + t * dx - x;
        qy = ay + t * dy - y;
        d2 = qx * qx + qy * qy;
        if (d2 < best) {
            best = d2;
            best_k = k;
            best_t = t;
            best_s0 = s0;
        }
        s0 += sqrt(l2);
    }
    route_point(c, best_k, best_t, best_s0, out);
    out->distance_m = sqrt(best);
    return LRV_OK;
}

lrv_status_t sim_route_at(const sim_course_t *c, double progress_m, sim_route_point_t *out)
{
    double s0 = 0.0;
    uint32_t k;
    lrv_status_t st = route_check(c);
    if (st == LRV_OK && !out) st = LRV_ERR_ARG;
    if (st != LRV_OK) return st;
    if (progress_m != progress_m) return LRV_ERR_RANGE;
    if (progress_m < 0.0) progress_m = 0.0;
    for (k = 0; k + 1 < c->n_route; k++) {
        double dx = (double)c->route[2 * k + 2] - c->route[2 * k], dy = (double)c->route[2 * k + 3] - c->route[2 * k + 1];
        double L = sqrt(dx * dx + dy * dy);
        if (s0 + L >= progress_m || k + 2 == c->n_route) {
            double t = L > 0.0 ? (progress_m - s0) / L : 0.0;
            route_point(c, k, t > 1.0 ? 1.0 : t, s0, out);
            return LRV_OK;
        }
        s0 += L;
    }
    return LRV_ERR_SIZE;    /* not reached: n_route >= 2 */
}

/* 1 when the whole footprint (its bounding circle) lies inside the world. */
static int footprint_inside(double x, double y)
{
    double r = 0.5 * sqrt(SIM_VEHICLE_LENGTH_M * SIM_VEHICLE_LENGTH_M + SIM_VEHICLE_WIDTH_M * SIM_VEHICLE_WIDTH_M);
    return fabs(x) + r <= SIM_WORLD_HALF_M && fabs(y) + r <= SIM_WORLD_HALF_M;
}

lrv_status_t sim_run_place(sim_run_t *s, double x, double y, double yaw)
{
    sim_vehicle_t v;
    sim_route_point_t rp;
    lrv_status_t st;
    int i;
    if (!s) return LRV_ERR_ARG;
    if (!s->open) return LRV_ERR_STATE;
    if (!isfinite(x) || !isfinite(y) || !isfinite(yaw) || !footprint_inside(x, y)) return LRV_ERR_RANGE;
    if ((st = sim_vehicle_init(&v, &s->terrain, x, y, yaw)) != LRV_OK) return st;
    v.odometer_m = s->veh.odometer_m;
    v.collisions = s->veh.collisions;
    s->veh = v;
    sim_vehicle_pose(&s->veh, &s->pose.truth);
    s->pose.measured = s->pose.truth;
    for (i = 0; i < 3; i++) s->pose.measured.pos[i] += s->pnoise.bias[i];
    for (i = 0; i < 3; i++) s->pose.measured.att[i] += s->pnoise.bias[3 + i];
    s->pose.measured.att[2] = atan2(sin(s->pose.measured.att[2]), cos(s->pose.measured.att[2]));
    s->pose.flags = LRV_POSE_F_TRUTH;
    if (sim_route_nearest(s->course, x, y, &rp) == LRV_OK) {
        s->follow.seg = rp.segment;
        s->follow.done = 0;
    }
    return LRV_OK;
}

lrv_status_t sim_run_put_back(sim_run_t *s, sim_route_point_t *where)
{
    sim_route_point_t rp;
    lrv_status_t st;
    if (!s) return LRV_ERR_ARG;
    if (!s->open) return LRV_ERR_STATE;
    if ((st = sim_route_nearest(s->course, s->veh.x, s->veh.y, &rp)) != LRV_OK) return st;
    if (where) *where = rp;
    return sim_run_place(s, rp.x, rp.y, rp.heading_rad);
}

lrv_status_t sim_run_progress(const sim_run_t *s, sim_route_point_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    if (!s->open) return LRV_ERR_STATE;
    return sim_route_nearest(s->course, s->veh.x, s->veh.y, out);
}

int sim_run_collided(const sim_run_t *s)
{
    return s && s->open && s->veh.collided ? 1 : 0;
}

uint32_t sim_run_collisions(const sim_run_t *s)
{
    return s ? s->veh.collisions : 0u;
}

lrv_status_t sim_run_truth(const sim_run_t *s, lrv_pose_state_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    if (!s->open) return LRV_ERR_STATE;
    *out = s->pose.truth;
    return LRV_OK;
}
