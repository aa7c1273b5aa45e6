/* sim_run.h - a running simulation: one world, its renderer, the robot on a
 * course (host only).
 *
 * This is the step API later issues close the loop with: wheel commands in
 * (sim_run_step), pose and camera frames out (sim_run_pose, sim_run_render).
 * Flight code never sees this; it sees what a robot would: images, the
 * calibration and the measured pose, through logs or DDS.
 *
 * Camera model.  Each view is rendered with the calibration of the rig
 * (lrv_log_default_rig: SPEC section 2) from the vehicle's true pose.  The
 * exposure of each eye wanders slowly between frames (auto-exposure chasing
 * the scene, +-25%), around the gain the auto-exposure settles to under the
 * light (1 for the world's own; see sim_light.h for the presets).  The
 * optics blur the image a little (a Gaussian point spread of blur_px
 * pixels: GL renders are sharper than any real lens and Bayer camera), and
 * optional sensor noise adds Gaussian read noise of
 * noise_dn digital numbers per channel, independent per pixel and camera.
 * Ground-truth depth is rounded to 1/1024 m.  All of it is deterministic
 * from the seed and the step count.
 *
 * Ownership.  sim_run_open generates the world, uploads its scene (keeping
 * only its materials' mean colours, map_rgb, for top-down pictures) and
 * allocates the route copy; sim_run_close frees all of it.  Frame buffers are
 * the caller's (sim_eye_frame_t), so a step allocates nothing.
 */
#ifndef SIM_RUN_H
#define SIM_RUN_H

#include <stdint.h>

#include "log/lrv_log.h"
#include "lrv_status.h"
#include "sim/sim_light.h"
#include "sim/sim_render.h"
#include "sim/sim_vehicle.h"
#include "sim/sim_world.h"

typedef struct {
    float blur_px;             /* optics: Gaussian blur sigma at 512x384 (x160/512 at 160x120); 0 = off */
    float noise_dn;            /* sensor read noise sigma, 8-bit DN; 0 = off */
    int vary_exposure;         /* 1: exposure wanders between frames */
    double speed_mps;          /* scripted driving speed along the route */
    sim_light_preset_t light;  /* lighting preset applied to the world's own light (sim_light.h) */
} sim_run_cfg_t;

#define SIM_RUN_CFG_DEFAULT { 1.0f, 0.5f, 1, 1.0, SIM_LIGHT_NOON }

/* One eye's rectified pair at one resolution, and the ground truth of its
 * left view.  Caller-owned buffers of width*height pixels (rgb 3 bytes); any
 * ground-truth pointer may be NULL to skip it. */
typedef struct {
    uint8_t eye, res;
    uint16_t width, height;
    uint32_t frame;
    float exposure;
    uint8_t *left, *right;
    float *depth_m;
    uint16_t *object_id;
    uint8_t *material, *cls;
} sim_eye_frame_t;

typedef struct {
    sim_run_cfg_t cfg;
    sim_world_t world;
    sim_renderer_t ren;
    lrv_log_header_t rig;
    const sim_course_t *course;
    double (*route)[2];
    sim_terrain_t terrain;
    sim_vehicle_t veh;
    sim_follow_t follow;
    sim_pose_noise_t pnoise;
    lrv_pose_t pose;           /* true and measured, after the last step */
    uint64_t seed;
    uint64_t step;             /* steps taken */
    double t;                  /* simulated time, s */
    float exposure[LRV_EYE_COUNT];   /* the wandering part, around 1 */
    float exposure_gain;       /* auto-exposure gain of the light preset (1 at noon) */
    uint64_t exp_rng;
    uint32_t frames[LRV_EYE_COUNT][LRV_RES_COUNT];
    float *blur_tmp;           /* 512*384*3 floats for the separable blur */
    float map_rgb[SIM_MAT_COUNT][3];   /* each material's mean texture colour, for sim_map.h's pictures */
    int open;
} sim_run_t;

/* Generates the world of (biome, seed), applies cfg->light to its lighting
 * (s->world.light is the result), renders it with a fresh renderer, and puts
 * the robot at the start of the named course (if NULL: "default", or the
 * world's first course when it has no "default": the lab world's "wall").  The rig's
 * description names biome, seed, course and, unless noon, the light
 * ("lrv-sim forest seed 9002 course default light dusk").
 * Errors: LRV_ERR_NOT_FOUND for an unknown course, LRV_ERR_RANGE for a light
 * that is not a preset, the world's and the renderer's statuses otherwise
 * (the renderer's message on stderr). */
lrv_status_t sim_run_open(sim_run_t *s, sim_biome_t biome, uint64_t seed, const char *course,
                          const sim_run_cfg_t *cfg);
/* Advances dt seconds with wheel speed commands (m/s); updates s->pose. */
lrv_status_t sim_run_step(sim_run_t *s, double dt, double cmd_l, double cmd_r);
/* Scripted driving: the reference route's wheel commands for now. */
void sim_run_route_command(sim_run_t *s, double *cmd_l, double *cmd_r);
/* 1 once the scripted driver has reached the goal. */
int sim_run_route_done(const sim_run_t *s);
/* Renders eye/res at the current pose into *out (eye, res and the buffers set
 * by the caller; width, height, frame and exposure filled in: exposure is
 * the eye's wandering exposure times the light's gain). */
lrv_status_t sim_run_render(sim_run_t *s, sim_eye_frame_t *out);
void sim_run_close(sim_run_t *s);

#endif
