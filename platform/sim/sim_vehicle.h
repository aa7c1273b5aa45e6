/* sim_vehicle.h - the simulated robot body: differential drive on terrain,
 * collisions, measured pose with GPS/IMU-like noise, and a route follower.
 *
 * SPEC section 2: body 1.0 m long, 0.7 m wide, top speed 1.2 m/s.  The body
 * frame has its origin on the ground under the vehicle centre, x forward,
 * y left, z up.  Attitude is roll, pitch, yaw (rad), R = Rz(yaw) Ry(pitch)
 * Rx(roll): positive pitch is nose down, positive roll is left side up.
 * The vehicle knows the world only through sim_terrain_t, so it runs on any
 * height function and obstacle list. */
#ifndef SIM_VEHICLE_H
#define SIM_VEHICLE_H

#include <stdint.h>

#include "log/lrv_log.h"
#include "lrv_status.h"
#include "sim/sim_collide.h"

#define SIM_VEHICLE_LENGTH_M   1.0
#define SIM_VEHICLE_WIDTH_M    0.7
#define SIM_VEHICLE_HEIGHT_M   0.6    /* body box above a 0.1 m clearance */
#define SIM_VEHICLE_TRACK_M    0.6    /* distance between the wheel contact lines */
#define SIM_VEHICLE_MAX_SPEED  1.2    /* m/s, each wheel */
#define SIM_VEHICLE_MAX_ACCEL  1.0    /* m/s^2, each wheel */

typedef struct {
    double (*height)(const void *ctx, double x, double y);   /* terrain z at (x, y) */
    const void *ctx;
    const sim_shape_t *obstacles;
    uint32_t n_obstacles;
} sim_terrain_t;

typedef struct {
    double x, y, yaw;          /* planar pose, world frame */
    double z, roll, pitch;     /* from the terrain under the wheels */
    double wl, wr;             /* wheel speeds now, m/s */
    double v, w;               /* forward speed m/s, yaw rate rad/s */
    double vel[3];             /* world-frame velocity, m/s */
    double odometer_m;
    uint32_t collisions;       /* steps refused because the body would hit an obstacle */
    int collided;              /* the last step was refused */
} sim_vehicle_t;

/* Places the vehicle at rest at (x, y, yaw) on the terrain; LRV_ERR_STATE if
 * it would start inside an obstacle. */
lrv_status_t sim_vehicle_init(sim_vehicle_t *v, const sim_terrain_t *t, double x, double y, double yaw);
/* Advances dt seconds (0 < dt <= 1) with wheel speed commands in m/s
 * (clamped to +-1.2, rate-limited by the acceleration limit).  A motion that
 * would make the body overlap an obstacle is refused: the vehicle stops
 * where it is and v->collided is set. */
lrv_status_t sim_vehicle_step(sim_vehicle_t *v, const sim_terrain_t *t, double dt, double cmd_l, double cmd_r);
/* The body's collision volume at the vehicle's pose. */
void sim_vehicle_shape(const sim_vehicle_t *v, sim_shape_t *out);
/* True pose as the log stores it (pos = body origin, att, vel, rate). */
void sim_vehicle_pose(const sim_vehicle_t *v, lrv_pose_state_t *out);

/* Rotation body -> world of an attitude, row-major. */
void sim_rot_from_rpy(double roll, double pitch, double yaw, double R[9]);
/* Left camera of an eye: R_world_cam, t_world_cam from a body pose and the
 * calibration's extrinsics; right = 1 gives the right camera of the pair. */
void sim_camera_pose(const lrv_pose_state_t *body, const lrv_cam_calib_t *cal, int right,
                     double R_world_cam[9], double t_world_cam[3]);

/* ---- measured pose ---------------------------------------------------------
 * GPS + IMU + odometry-like errors: per axis a Gauss-Markov bias (slowly
 * wandering offset) plus white noise; deterministic from the seed. */
typedef struct {
    double pos_bias_sigma_m, pos_white_m, pos_tau_s;     /* horizontal; vertical is 1.5x */
    double att_bias_sigma_rad, att_white_rad, att_tau_s; /* roll, pitch */
    double yaw_bias_sigma_rad, yaw_white_rad, yaw_tau_s;
    double vel_white_mps, rate_white_radps;
} sim_pose_noise_cfg_t;

/* LAGR-like: GPS wander 0.5 m over a minute plus 0.1 m jitter; attitude to
 * 0.3 deg; heading wander 1.5 deg over two minutes. */
#define SIM_POSE_NOISE_DEFAULT { 0.5, 0.1, 60.0,  0.0052, 0.0035, 120.0,  0.026, 0.005, 120.0,  0.03, 0.0087 }

typedef struct {
    sim_pose_noise_cfg_t cfg;
    uint64_t rng;
    double bias[6];            /* x y z roll pitch yaw */
} sim_pose_noise_t;

void sim_pose_noise_init(sim_pose_noise_t *n, const sim_pose_noise_cfg_t *cfg, uint64_t seed);
/* measured = truth + error, the error advanced by dt seconds. */
void sim_pose_noise_apply(sim_pose_noise_t *n, double dt, const lrv_pose_state_t *truth, lrv_pose_state_t *measured);

/* ---- route following ---------------------------------------------------------
 * Pure pursuit on a polyline: steer towards the point lookahead metres ahead
 * on the route, slow down in tight turns. */
typedef struct {
    const double (*pts)[2];
    uint32_t n;
    uint32_t seg;              /* current segment */
    double lookahead_m, speed_mps, goal_tol_m;
    int done;
} sim_follow_t;

lrv_status_t sim_follow_init(sim_follow_t *f, const double (*pts)[2], uint32_t n, double speed_mps);
/* Wheel commands for the vehicle's current pose; sets f->done at the goal. */
void sim_follow_step(sim_follow_t *f, const sim_vehicle_t *v, double *cmd_l, double *cmd_r);

/* Gaussian sample from a 64-bit xorshift state (shared by the simulator's noise). */
double sim_gauss(uint64_t *state);
uint64_t sim_rand_u64(uint64_t *state);

#endif
