/* lrv_timing_srplan.c - the short-range planner and controller entries;
 * see lrv_timing_srplan.h. */
#include "timing/lrv_timing_srplan.h"
#include "timing/lrv_timing.h"
#include "timing/lrv_timing_fixture.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "controller.h"
#include "sim/sim_course.h"
#include "sim/sim_world.h"
#include "srplan.h"

typedef struct {
    sp_state_t sp;
    sp_in_t in;
    sp_out_t out;
    nav_grid_t near, far;
    lp_out_t plan;
    int64_t t;
    int n_obstacles[2];
} sp_ctx_t;

static int64_t floor_div(int64_t a, int64_t b)
{
    const int64_t q = a / b;
    return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

/* A grid centred on (px, py) as nav.h says; is_obstacle decides each cell. */
static int fill_grid(nav_grid_t *g, int32_t cell_mm, int32_t n, double px, double py,
                     int (*is_obstacle)(const void *u, double x, double y, double side), const void *u)
{
    memset(g, 0, sizeof *g);
    g->cell_mm = cell_mm;
    g->n = n;
    g->x0_mm = (floor_div((int64_t)floor(px * 1000.0), cell_mm) - n / 2) * cell_mm;
    g->y0_mm = (floor_div((int64_t)floor(py * 1000.0), cell_mm) - n / 2) * cell_mm;
    int count = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            const double x = (g->x0_mm + (i + 0.5) * cell_mm) / 1000.0, y = (g->y0_mm + (j + 0.5) * cell_mm) / 1000.0;
            const int ob = is_obstacle(u, x, y, cell_mm / 1000.0);
            g->state[j * NAV_GRID_MAX_N + i] = ob ? NAV_CELL_OBSTACLE : NAV_CELL_FREE;
            count += ob;
        }
    return count;
}

static int world_obstacle(const void *u, double x, double y, double side)
{
    const float c = sim_world_clearance(u, (float)x, (float)y, 0.0f, (float)side, (float)side, (float)side, NULL);
    return c <= 0.0f;
}

/* Route length from waypoint k to the goal. */
static double route_left(const sim_course_t *c, uint32_t k)
{
    double d = 0.0;
    for (uint32_t i = k; i + 1 < c->n_route; i++)
        d += hypot(c->route[2 * i + 2] - c->route[2 * i], c->route[2 * i + 3] - c->route[2 * i + 1]);
    return d;
}

static lrv_status_t sp_ctx_init(sp_ctx_t *c, double px, double py, double yaw, double gx, double gy)
{
    sp_cfg_t cfg;
    sp_cfg_default(&cfg);
    cfg.clock = lrv_clock_monotonic();
    lrv_status_t st = sp_init(&c->sp, &cfg);
    if (st != LRV_OK) return st;
    memset(&c->in, 0, sizeof c->in);
    c->t = INT64_C(1000000000);
    c->in.pose.pos_m[0] = px;
    c->in.pose.pos_m[1] = py;
    c->in.pose.att_rad[2] = (float)yaw;
    c->in.pose.valid = 1;
    c->in.goal_x_m = gx;
    c->in.goal_y_m = gy;
    c->in.v_mps = 0.8f;
    c->in.near = &c->near;
    c->in.far = &c->far;
    c->plan.stamp.t_ns = c->t;
    c->plan.centre_x_m = px;
    c->plan.centre_y_m = py;
    c->plan.goal_x_m = gx;
    c->plan.goal_y_m = gy;
    c->plan.reachable = 1;
    c->in.plan = &c->plan;
    return LRV_OK;
}

lrv_status_t lrv_tm_srplan_setup(void **ctx)
{
    sp_ctx_t *c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    sim_world_t w;
    const sim_course_t *course = NULL;
    lrv_status_t st = sim_world_generate(&w, SIM_BIOME_FOREST, 3);
    if (st == LRV_OK) st = sim_world_find_course(&w, SIM_COURSE_DEFAULT, &course);
    if (st == LRV_OK && course->n_route < LRV_TM_SP_WAYPOINT + 30) st = LRV_ERR_STATE;
    if (st == LRV_OK) {
        const uint32_t k = LRV_TM_SP_WAYPOINT, a = k + 20;
        const float *r = course->route;
        const double px = r[2 * k], py = r[2 * k + 1];
        const double yaw = atan2(r[2 * k + 3] - py, r[2 * k + 2] - px);
        st = sp_ctx_init(c, px, py, yaw, course->goal_x, course->goal_y);
        c->n_obstacles[0] = fill_grid(&c->near, NAV_NEAR_CELL_MM, NAV_NEAR_N, px, py, world_obstacle, &w);
        c->n_obstacles[1] = fill_grid(&c->far, NAV_FAR_CELL_MM, NAV_FAR_N, px, py, world_obstacle, &w);
        const double left = route_left(course, a);
        for (int32_t i = 0; i < HP_CELLS; i++) {
            double wx, wy;
            if (hp_cell_centre_world(px, py, i, &wx, &wy) != 0) continue;
            c->plan.cost_to_goal[i] = (uint32_t)(1000.0 * (hypot(wx - r[2 * a], wy - r[2 * a + 1]) + left));
        }
    }
    sim_world_free(&w);
    if (st == LRV_OK) st = lrv_tm_srplan_step(c);
    if (st == LRV_OK && c->out.cmd.mode != NAV_DRIVE) st = LRV_ERR_STATE;   /* a driving cycle */
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

static int hashed_obstacle(const void *u, double x, double y, double side)
{
    const double *centre = u;
    if (hypot(x - centre[0], y - centre[1]) < 1.5) return 0;
    const int64_t i = (int64_t)floor(x / side), j = (int64_t)floor(y / side);
    return lrv_fixture_hash32((uint32_t)i * 7919u ^ (uint32_t)j * 104729u ^ (uint32_t)(side * 1000.0)) % 100u < 10u;
}

lrv_status_t lrv_tm_srplan_dense_setup(void **ctx)
{
    sp_ctx_t *c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    const double centre[2] = { 20.03, -7.02 };
    lrv_status_t st = sp_ctx_init(c, centre[0], centre[1], 0.3, centre[0] + 60.0, centre[1]);
    c->n_obstacles[0] = fill_grid(&c->near, NAV_NEAR_CELL_MM, NAV_NEAR_N, centre[0], centre[1], hashed_obstacle, centre);
    c->n_obstacles[1] = fill_grid(&c->far, NAV_FAR_CELL_MM, NAV_FAR_N, centre[0], centre[1], hashed_obstacle, centre);
    c->in.plan = NULL;
    if (st == LRV_OK) st = lrv_tm_srplan_step(c);
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_srplan_step(void *ctx)
{
    sp_ctx_t *c = ctx;
    c->t += SP_PERIOD_NS;
    c->in.stamp.t_ns = c->in.pose.t_ns = c->in.map_t_ns = c->t;
    c->plan.stamp.t_ns = c->t;
    return sp_step(&c->sp, &c->in, &c->out);
}

void lrv_tm_srplan_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_srplan_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const sp_ctx_t *c = ctx;
    if (!c || !out) return LRV_ERR_ARG;
    return sp_telemetry(&c->sp, out);
}

/* ---- controller ------------------------------------------------------- */

typedef struct {
    ctl_state_t s;
    ctl_in_t in;
    ctl_out_t out;
    int64_t t;
} ctl_ctx_t;

lrv_status_t lrv_tm_controller_setup(void **ctx)
{
    ctl_ctx_t *c = calloc(1, sizeof *c);
    if (!c) return LRV_ERR_SIZE;
    ctl_cfg_t cfg;
    ctl_cfg_default(&cfg);
    cfg.clock = lrv_clock_monotonic();
    const lrv_status_t st = ctl_init(&c->s, &cfg);
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    c->t = INT64_C(1000000000);
    c->in.has_cmd = c->in.has_pose = 1;
    c->in.cmd.v_mps = 1.0f;
    c->in.cmd.w_radps = 0.5f;
    c->in.cmd.mode = NAV_DRIVE;
    c->in.pose.valid = 1;
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_controller_step(void *ctx)
{
    ctl_ctx_t *c = ctx;
    c->t += CTL_PERIOD_NS;
    c->in.now_ns = c->in.cmd.stamp.t_ns = c->in.pose.t_ns = c->t;
    c->in.cmd.w_radps = -c->in.cmd.w_radps;       /* keep the ramps working */
    return ctl_step(&c->s, &c->in, &c->out);
}

void lrv_tm_controller_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_controller_telemetry(void *ctx, lrv_telemetry_t *out)
{
    const ctl_ctx_t *c = ctx;
    if (!c || !out) return LRV_ERR_ARG;
    return ctl_telemetry(&c->s, out);
}
