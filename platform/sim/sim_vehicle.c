/* sim_vehicle.c - differential drive on terrain with libccd collisions. */
#include "sim/sim_vehicle.h"

#include <math.h>
#include <string.h>

#define SUBSTEP_S 0.02

static double clampd(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

static double wrap_pi(double a)
{
    return atan2(sin(a), cos(a));
}

/* z, roll and pitch from the terrain under the four wheel contact points. */
static void settle(sim_vehicle_t *v, const sim_terrain_t *t)
{
    double c = cos(v->yaw), s = sin(v->yaw), hl = 0.4, hw = SIM_VEHICLE_TRACK_M / 2;
    double zf = t->height(t->ctx, v->x + c * hl, v->y + s * hl);
    double zb = t->height(t->ctx, v->x - c * hl, v->y - s * hl);
    double zl = t->height(t->ctx, v->x - s * hw, v->y + c * hw);
    double zr = t->height(t->ctx, v->x + s * hw, v->y - c * hw);
    v->z = 0.25 * (zf + zb + zl + zr);
    v->pitch = atan2(zb - zf, 2 * hl);
    v->roll = atan2(zl - zr, 2 * hw);
}

void sim_vehicle_shape(const sim_vehicle_t *v, sim_shape_t *out)
{
    memset(out, 0, sizeof *out);
    out->kind = SIM_SHAPE_BOX;
    out->c[0] = (float)v->x;
    out->c[1] = (float)v->y;
    out->c[2] = (float)(v->z + 0.1 + SIM_VEHICLE_HEIGHT_M / 2);
    out->half[0] = (float)(SIM_VEHICLE_LENGTH_M / 2);
    out->half[1] = (float)(SIM_VEHICLE_WIDTH_M / 2);
    out->half[2] = (float)(SIM_VEHICLE_HEIGHT_M / 2);
    out->yaw = (float)v->yaw;
}

static int hits(const sim_vehicle_t *v, const sim_terrain_t *t)
{
    sim_shape_t body;
    uint32_t i;
    sim_vehicle_shape(v, &body);
    for (i = 0; i < t->n_obstacles; i++)
        if (sim_shapes_intersect(&body, &t->obstacles[i]))
            return 1;
    return 0;
}

lrv_status_t sim_vehicle_init(sim_vehicle_t *v, const sim_terrain_t *t, double x, double y, double yaw)
{
    if (!v || !t || !t->height || (t->n_obstacles && !t->obstacles))
        return LRV_ERR_ARG;
    memset(v, 0, sizeof *v);
    v->x = x;
    v->y = y;
    v->yaw = wrap_pi(yaw);
    settle(v, t);
    return hits(v, t) ? LRV_ERR_STATE : LRV_OK;
}

lrv_status_t sim_vehicle_step(sim_vehicle_t *v, const sim_terrain_t *t, double dt, double cmd_l, double cmd_r)
{
    double left = dt;
    int i, n;
    if (!v || !t || !t->height || !(dt > 0.0 && dt <= 1.0) || cmd_l != cmd_l || cmd_r != cmd_r)
        return LRV_ERR_ARG;
    cmd_l = clampd(cmd_l, -SIM_VEHICLE_MAX_SPEED, SIM_VEHICLE_MAX_SPEED);
    cmd_r = clampd(cmd_r, -SIM_VEHICLE_MAX_SPEED, SIM_VEHICLE_MAX_SPEED);
    v->collided = 0;
    n = (int)ceil(dt / SUBSTEP_S - 1e-9);
    for (i = 0; i < n; i++) {
        double h = left < SUBSTEP_S ? left : SUBSTEP_S, dv = SIM_VEHICLE_MAX_ACCEL * h;
        sim_vehicle_t next = *v;
        left -= h;
        next.wl += clampd(cmd_l - v->wl, -dv, dv);
        next.wr += clampd(cmd_r - v->wr, -dv, dv);
        next.v = 0.5 * (next.wl + next.wr);
        next.w = (next.wr - next.wl) / SIM_VEHICLE_TRACK_M;
        /* midpoint integration of the unicycle model */
        next.x += next.v * h * cos(v->yaw + 0.5 * next.w * h);
        next.y += next.v * h * sin(v->yaw + 0.5 * next.w * h);
        next.yaw = wrap_pi(v->yaw + next.w * h);
        settle(&next, t);
        if (hits(&next, t)) {
            v->wl = v->wr = v->v = v->w = 0.0;
            v->vel[0] = v->vel[1] = v->vel[2] = 0.0;
            v->collided = 1;
            v->collisions++;
            return LRV_OK;
        }
        next.vel[0] = (next.x - v->x) / h;
        next.vel[1] = (next.y - v->y) / h;
        next.vel[2] = (next.z - v->z) / h;
        next.odometer_m += fabs(next.v) * h;
        *v = next;
    }
    return LRV_OK;
}

void sim_rot_from_rpy(double roll, double pitch, double yaw, double R[9])
{
    double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), cy = cos(yaw), sy = sin(yaw);
    R[0] = cy * cp; R[1] = cy * sp * sr - sy * cr; R[2] = cy * sp * cr + sy * sr;
    R[3] = sy * cp; R[4] = sy * sp * sr + cy * cr; R[5] = sy * sp * cr - cy * sr;
    R[6] = -sp;     R[7] = cp * sr;                R[8] = cp * cr;
}

void sim_vehicle_pose(const sim_vehicle_t *v, lrv_pose_state_t *out)
{
    memset(out, 0, sizeof *out);
    out->pos[0] = v->x;
    out->pos[1] = v->y;
    out->pos[2] = v->z;
    out->att[0] = v->roll;
    out->att[1] = v->pitch;
    out->att[2] = v->yaw;
    memcpy(out->vel, v->vel, sizeof out->vel);
    out->rate[2] = v->w;
}

void sim_camera_pose(const lrv_pose_state_t *body, const lrv_cam_calib_t *cal, int right,
                     double R_world_cam[9], double t_world_cam[3])
{
    double Rb[9], t[3];
    int i, j, k;
    sim_rot_from_rpy(body->att[0], body->att[1], body->att[2], Rb);
    for (i = 0; i < 3; i++) {
        /* camera origin in the body frame; the right camera sits a baseline
         * further along the camera x axis (column 0 of R_body_cam) */
        t[i] = cal->t_body_cam[i] + (right ? cal->baseline_m * cal->R_body_cam[3 * i] : 0.0);
    }
    for (i = 0; i < 3; i++) {
        t_world_cam[i] = body->pos[i];
        for (k = 0; k < 3; k++)
            t_world_cam[i] += Rb[3 * i + k] * t[k];
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 3; k++)
                s += Rb[3 * i + k] * cal->R_body_cam[3 * k + j];
            R_world_cam[3 * i + j] = s;
        }
    }
}

/* ---- noise -------------------------------------------------------------- */

uint64_t sim_rand_u64(uint64_t *s)
{
    /* xorshift64* */
    uint64_t x = *s ? *s : 0x9e3779b97f4a7c15ull;
    x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
    *s = x;
    return x * 0x2545f4914f6cdd1dull;
}

double sim_gauss(uint64_t *s)
{
    /* Box-Muller on two uniforms in (0, 1] */
    double u1 = ((double)(sim_rand_u64(s) >> 11) + 1.0) * (1.0 / 9007199254740992.0);
    double u2 = (double)(sim_rand_u64(s) >> 11) * (1.0 / 9007199254740992.0);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

void sim_pose_noise_init(sim_pose_noise_t *n, const sim_pose_noise_cfg_t *cfg, uint64_t seed)
{
    static const sim_pose_noise_cfg_t def = SIM_POSE_NOISE_DEFAULT;
    double sig[6];
    int i;
    memset(n, 0, sizeof *n);
    n->cfg = cfg ? *cfg : def;
    n->rng = seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull;
    sig[0] = sig[1] = n->cfg.pos_bias_sigma_m;
    sig[2] = 1.5 * n->cfg.pos_bias_sigma_m;
    sig[3] = sig[4] = n->cfg.att_bias_sigma_rad;
    sig[5] = n->cfg.yaw_bias_sigma_rad;
    for (i = 0; i < 6; i++)   /* start in the stationary distribution */
        n->bias[i] = sig[i] * sim_gauss(&n->rng);
}

void sim_pose_noise_apply(sim_pose_noise_t *n, double dt, const lrv_pose_state_t *truth, lrv_pose_state_t *m)
{
    const sim_pose_noise_cfg_t *c = &n->cfg;
    double sig[6], tau[6], white[6];
    int i;
    sig[0] = sig[1] = c->pos_bias_sigma_m; sig[2] = 1.5 * c->pos_bias_sigma_m;
    sig[3] = sig[4] = c->att_bias_sigma_rad; sig[5] = c->yaw_bias_sigma_rad;
    tau[0] = tau[1] = tau[2] = c->pos_tau_s; tau[3] = tau[4] = c->att_tau_s; tau[5] = c->yaw_tau_s;
    white[0] = white[1] = c->pos_white_m; white[2] = 1.5 * c->pos_white_m;
    white[3] = white[4] = c->att_white_rad; white[5] = c->yaw_white_rad;
    *m = *truth;
    for (i = 0; i < 6; i++) {
        /* first-order Gauss-Markov: exact discretization keeps the variance sig^2 */
        double a = exp(-dt / tau[i]);
        n->bias[i] = a * n->bias[i] + sig[i] * sqrt(1.0 - a * a) * sim_gauss(&n->rng);
        if (i < 3) m->pos[i] += n->bias[i] + white[i] * sim_gauss(&n->rng);
        else m->att[i - 3] += n->bias[i] + white[i] * sim_gauss(&n->rng);
    }
    m->att[2] = wrap_pi(m->att[2]);
    for (i = 0; i < 3; i++) {
        m->vel[i] += c->vel_white_mps * sim_gauss(&n->rng);
        m->rate[i] += c->rate_white_radps * sim_gauss(&n->rng);
    }
}

/* ---- route following ------------------------------------------------------- */

lrv_status_t sim_follow_init(sim_follow_t *f, const double (*pts)[2], uint32_t n, double speed_mps)
{
    if (!f || !pts || n < 2 || !(speed_mps > 0.0))
        return LRV_ERR_ARG;
    memset(f, 0, sizeof *f);
    f->pts = pts;
    f->n = n;
    f->lookahead_m = 1.6;
    f->speed_mps = speed_mps > SIM_VEHICLE_MAX_SPEED ? SIM_VEHICLE_MAX_SPEED : speed_mps;
    f->goal_tol_m = 0.8;
    return LRV_OK;
}

void sim_follow_step(sim_follow_t *f, const sim_vehicle_t *v, double *cmd_l, double *cmd_r)
{
    double tx, ty, dx, dy, ex, ey, alpha, curv, speed;
    double gx = f->pts[f->n - 1][0], gy = f->pts[f->n - 1][1];
    uint32_t s;
    if (f->done || hypot(gx - v->x, gy - v->y) < f->goal_tol_m) {
        f->done = 1;
        *cmd_l = *cmd_r = 0.0;
        return;
    }
    /* advance the segment while the vehicle is past its end */
    while (f->seg + 2 < f->n) {
        double ax = f->pts[f->seg][0], ay = f->pts[f->seg][1];
        double bx = f->pts[f->seg + 1][0], by = f->pts[f->seg + 1][1];
        double len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
        double u = len2 > 0 ? ((v->x - ax) * (bx - ax) + (v->y - ay) * (by - ay)) / len2 : 1.0;
        if (u < 1.0 && hypot(bx - v->x, by - v->y) > f->lookahead_m)
            break;
        f->seg++;
    }
    /* lookahead point: first point on the remaining route at least
     * lookahead metres away, else the goal */
    tx = gx; ty = gy;
    for (s = f->seg + 1; s < f->n; s++)
        if (hypot(f->pts[s][0] - v->x, f->pts[s][1] - v->y) >= f->lookahead_m) {
            double ax = f->pts[s - 1][0], ay = f->pts[s - 1][1], bx = f->pts[s][0], by = f->pts[s][1];
            double len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
            double lo = 0.0, hi = 1.0;
            int it;
            if (s == f->seg + 1 && len2 > 0) {
                /* start from the vehicle's foot point on its own segment */
                lo = ((v->x - ax) * (bx - ax) + (v->y - ay) * (by - ay)) / len2;
                lo = lo < 0 ? 0 : lo > 1 ? 1 : lo;
                if (hypot(ax + lo * (bx - ax) - v->x, ay + lo * (by - ay) - v->y) >= f->lookahead_m)
                    hi = lo;   /* off the route by more than the lookahead: head for it */
            }
            for (it = 0; it < 30; it++) {   /* bisection for the lookahead circle crossing */
                double mid = 0.5 * (lo + hi);
                if (hypot(ax + mid * (bx - ax) - v->x, ay + mid * (by - ay) - v->y) < f->lookahead_m) lo = mid;
                else hi = mid;
            }
            tx = ax + hi * (bx - ax);
            ty = ay + hi * (by - ay);
            break;
        }
    dx = tx - v->x;
    dy = ty - v->y;
    ex = cos(v->yaw) * dx + sin(v->yaw) * dy;     /* target in the body frame */
    ey = -sin(v->yaw) * dx + cos(v->yaw) * dy;
    alpha = atan2(ey, ex);
    curv = 2.0 * sin(alpha) / hypot(ex, ey);
    speed = f->speed_mps / (1.0 + 1.5 * fabs(curv));
    if (fabs(alpha) > 1.2) speed = 0.0;           /* turn in place towards the route */
    {
        double w = fabs(alpha) > 1.2 ? (alpha > 0 ? 1.0 : -1.0) : speed * curv;
        *cmd_l = speed - w * SIM_VEHICLE_TRACK_M / 2;
        *cmd_r = speed + w * SIM_VEHICLE_TRACK_M / 2;
    }
}
