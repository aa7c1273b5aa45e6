/* srmap.h - the planner's short-range maps (seed table 4.1, docs/nav.md):
 * the 10 cm grid 0..5 m of the fast loop and the 20 cm grid 4..12 m of the
 * slow loop's stereo, robot centred and world aligned (nav.h's nav_grid_t),
 * every cell free, obstacle or unknown.  10 Hz, in the planner's process.
 *
 * Input (sm_in_t): the step's time and the robot's latest measured pose,
 * which centres both grids, and each eye's latest fast-loop output
 * (fast[k], fastloop.h) and slow-loop output (slow[k], slowloop.h: its
 * stereo points, sl_out_t.stereo), NULL when there is none.  These are
 * pointers to other modules' out-types, read during the step only.  The
 * planner passes the latest outputs every step; each message is integrated
 * once: a message whose capture time is not after the last one integrated
 * from the same slot is skipped (SM_MSG_REPEAT), which is no error.
 *
 * Grids.  Cell (i, j) of a grid of n cells of c mm covers world x in
 * [x0 + i c, x0 + (i + 1) c), y in [y0 + j c, y0 + (j + 1) c) with x0 =
 * (floor(X / c) - n / 2) c, y0 likewise, (X, Y) the robot's position in mm
 * (rounded to nearest): the robot's cell is (n / 2, n / 2).  near: c = 100,
 * n = 100 (-5..5 m); far: c = 200, n = 120 (-12..12 m).  When the robot's
 * cell changes the evidence scrolls by whole cells with it: cells leaving
 * the square are lost (a cell 5 m behind the robot in the near grid is
 * forgotten, even if the robot comes back), cells entering it start unknown.
 * A turn in place moves nothing.
 *
 * Placement.  A message's points are placed by the message's own pose
 * (the pose they were seen from), not the step's: R = Rz(yaw) Ry(pitch)
 * Rx(roll) (lrv_msg.h) in Q30 (lrv_sincos_det, per message), world mm =
 * round(pos * 1000) + round(R (x, y, h) / 2^30)'s x and y, taking the point's
 * height above its plane as its vehicle-frame z (the plane is the ground
 * under the vehicle to within its tilt); integer per point.
 *
 * Evidence (per cell, int16 e in [-e_max, e_max], 0 unknown).  For each
 * integrated message and each cell of a grid it feeds, the message's points
 * in the cell make one observation: an obstacle observation when at least
 * min_obstacle_points of them (the source's: fast 2, a lone mismatched
 * pixel is not an obstacle; slow 1, its points are already one per 20 cm
 * cell) are NAV_PT_OBSTACLE, e = min(e + hit, e_max); else a free
 * observation when one of them is NAV_PT_GROUND and at most
 * free_max_obstacle_points (0) are obstacle points, e = max(e - miss, -e_max)
 * (clear-on-free: ground seen where an obstacle was clears it); else none
 * (a cell with ground and a lone obstacle point is not evidence either way).
 * Messages are integrated in capture order (ties in slot order fast[0],
 * fast[1], slow[0], slow[1]).  Decay: at each step, before the
 * observations, every cell's e moves toward 0 by the whole decay_ns ticks
 * of the step clock that have passed since the previous step (ticks counted
 * from the first step's time: floor((t - t_first) / decay_ns)), so what no
 * camera sees any more (a cell behind the robot, beside it after a turn)
 * fades to unknown.  Footprint clearing: after the observations, every cell
 * of both grids whose centre lies under the robot's body (footprint_length_m
 * x footprint_width_m, centred on the step's pose, along its yaw) gets e =
 * min(e, -free_at): the robot stands there without colliding, so nothing
 * lethal is there.  It removes what no camera can see any more: a spurious
 * obstacle seen from a distance (a mismatched stereo pixel) that the robot
 * then drove onto, which would otherwise block every arc and the way back
 * (the cameras see the ground only from about 1.6 m ahead of the body's
 * centre).  State: e >= obstacle_at NAV_CELL_OBSTACLE, e <=
 * -free_at NAV_CELL_FREE, else NAV_CELL_UNKNOWN.
 * Defaults (both grids): e_max 96, hit 48, miss 16, obstacle_at 32, free_at
 * 16, decay 150 ms: one obstacle observation marks a cell at once (a new
 * obstacle shows in the next map), five free ones clear a saturated obstacle
 * (0.5 s of one eye's fast loop), three obstacle ones override saturated
 * free ground; an obstacle no camera sees any more is remembered 2.55 s
 * after one observation and 9.75 s saturated, free ground 12.15 s: longer than
 * the robot takes to pass it at 1.2 m/s or to turn around, short enough for
 * the pose's drift.  Which grid a source feeds: near the fast loop (0..5 m,
 * its 10 cm cells); far the slow stereo and the fast loop too (cfg
 * *.sources), so the far grid is complete from the robot out to 12 m and not
 * unknown inside the slow stereo's 4 m.  Which sources mark obstacles in a
 * grid (cfg *.marking): near the fast loop, far the slow stereo only; the
 * fast loop's obstacle points in the far grid only stop a cell being cleared.
 * (Marking the far grid's 20 cm cells with two fast-loop points, four times
 * the area of a near cell for the same count, put spurious obstacles there
 * that the near grid did not have, and they stayed when the robot reached
 * them, in the cameras' blind zone: every arc and the way back blocked.)
 *
 * Messages a slot offers are skipped (out->msg_status says why) when not
 * newer than the last integrated (SM_MSG_REPEAT), captured after the step's
 * time (SM_MSG_FUTURE), older than the source's max age (SM_MSG_STALE: its
 * producer has stalled), with an invalid, non-finite or out-of-bounds pose
 * (SM_MSG_BAD_POSE) or a point count out of its range (SM_MSG_BAD_SIZE).
 * Points of a kind other than NAV_PT_GROUND / _OBSTACLE are ignored
 * (counted).
 *
 * Bad input changes nothing: LRV_ERR_ARG for NULL, LRV_ERR_STATE before
 * sm_init, LRV_ERR_RANGE for a step time not after the previous step's or
 * a pose that is invalid, not finite, or farther than SM_MAX_POS_M from the
 * world origin (the maps cannot be centred: the planner must stop).
 *
 * Memory: sm_state_t about 200 KiB, caller-owned; nothing allocates; loops
 * bounded by the grid and message sizes.  Telemetry: sm_step counted and
 * timed by cfg.clock against cfg.period_ns (100 ms).  Timing:
 * platform/timing/lrv_timing_nav.c, entry "srmap_step". */
#ifndef LRV_SRMAP_H
#define LRV_SRMAP_H

#include <stddef.h>
#include <stdint.h>

#include "fastloop.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "nav.h"
#include "slowloop.h"

#define SM_EYES 2
#define SM_SLOTS (2 * SM_EYES)                  /* fast[0], fast[1], slow[0], slow[1] */
#define SM_PERIOD_NS INT64_C(100000000)         /* 10 Hz (SPEC 3) */
#define SM_MAX_POS_M 1.0e6                      /* |position| bound, m */
#define SM_MAX_ANGLE_RAD 1000.0                 /* |roll|, |pitch|, |yaw| bound of a pose */
#define SM_MAX_AGE_NS INT64_C(60000000000)      /* bound on the max ages: 1 min */
#define SM_MAX_DECAY_NS INT64_C(3600000000000)  /* bound on decay_ns: 1 h */

enum { SM_SRC_FAST = 1, SM_SRC_SLOW = 2 };      /* sources, a grid's mask */
enum { SM_GRID_NEAR = 0, SM_GRID_FAR = 1 };

/* Why a slot's message was or was not integrated. */
enum {
    SM_MSG_NONE = 0,            /* NULL: no message */
    SM_MSG_USED = 1,            /* integrated this step */
    SM_MSG_REPEAT = 2,          /* not newer than the last integrated from this slot */
    SM_MSG_FUTURE = 3,          /* captured after the step's time */
    SM_MSG_STALE = 4,           /* older than the source's max age */
    SM_MSG_BAD_POSE = 5,        /* pose invalid, not finite or out of bounds */
    SM_MSG_BAD_SIZE = 6         /* point count out of range */
};

typedef struct {
    int32_t e_max;              /* |evidence| saturates here, 1..32767 (96) */
    int32_t hit;                /* added by an obstacle observation, 1..e_max (48) */
    int32_t miss;               /* subtracted by a free observation, 1..e_max (16) */
    int32_t obstacle_at;        /* e >= this: obstacle, 1..e_max (32) */
    int32_t free_at;            /* e <= -this: free, 1..e_max (16) */
    uint32_t sources;           /* SM_SRC_* feeding this grid (near FAST, far FAST | SLOW) */
    uint32_t marking;           /* of those, the ones whose obstacle observations mark it: the
                                   others only clear (near FAST, far SLOW); within sources */
    int64_t decay_ns;           /* e moves one unit toward 0 per this, 1 ms..SM_MAX_DECAY_NS (150 ms) */
} sm_grid_cfg_t;

typedef struct {
    sm_grid_cfg_t near, far;
    int32_t fast_min_obstacle_points;   /* 1..1000 (2) */
    int32_t slow_min_obstacle_points;   /* 1..1000 (1) */
    int32_t free_max_obstacle_points;   /* a free observation has at most this many obstacle points
                                           (and fewer than the source's minimum), 0..1000 (0) */
    float footprint_length_m;   /* footprint clearing: cells whose centre lies under the robot's
                                   body at the step's pose are free (the robot stands there
                                   without colliding); 0..5 m, 0 off (1.0: SPEC 2) */
    float footprint_width_m;    /* 0..5 m (0.7) */
    int64_t fast_max_age_ns;    /* 0..SM_MAX_AGE_NS (500 ms: five fast periods) */
    int64_t slow_max_age_ns;    /* 0..SM_MAX_AGE_NS (1.5 s: three slow periods) */
    lrv_clock_t clock;          /* times every step for the telemetry (default none) */
    int64_t period_ns;          /* a step's budget for the telemetry (default SM_PERIOD_NS) */
} sm_cfg_t;

/* Defaults as above. */
void sm_cfg_default(sm_cfg_t *cfg);
/* The first invalid field ("near.hit", "fast_max_age_ns", ...), or NULL. */
const char *sm_cfg_check(const sm_cfg_t *cfg);

typedef struct {
    lrv_stamp_t stamp;                  /* the step's time (strictly increasing) and count */
    lrv_vehicle_pose_t pose;            /* the robot's latest measured pose: the grids' centre */
    const fl_out_t *fast[SM_EYES];      /* eye k's latest fast-loop output or NULL; read during the step */
    const sl_out_t *slow[SM_EYES];      /* eye k's latest slow-loop output or NULL; read during the step */
} sm_in_t;

typedef struct {
    lrv_stamp_t stamp;                  /* the input's */
    lrv_vehicle_pose_t pose;            /* the pose the grids are centred on (the input's) */
    uint8_t msg_status[SM_SLOTS];       /* SM_MSG_* of fast[0], fast[1], slow[0], slow[1] */
    int32_t n_used;                     /* messages integrated this step */
    int32_t n_near, n_far;              /* points placed inside each grid this step */
    int32_t n_ignored;                  /* points of an unknown kind */
    int32_t reserved;                   /* 0 */
    nav_grid_t near;                    /* NAV_NEAR_CELL_MM, NAV_NEAR_N */
    nav_grid_t far;                     /* NAV_FAR_CELL_MM, NAV_FAR_N */
} sm_out_t;

_Static_assert(offsetof(sm_out_t, near) == 88 && offsetof(sm_out_t, far) == 88 + sizeof(nav_grid_t),
               "sm_out_t layout: the same on every target");
_Static_assert(sizeof(sm_out_t) == 88 + 2 * sizeof(nav_grid_t), "sm_out_t has no hidden padding");
_Static_assert(offsetof(sm_in_t, fast) == 64, "sm_in_t layout");

typedef struct {
    int32_t n, cell_mm;
    int64_t ci, cj;                     /* world cell of the robot: the grid's cell (n / 2, n / 2) */
    int64_t x0_mm, y0_mm;               /* world position of cell (0, 0)'s south-west corner */
    int16_t e[NAV_GRID_MAX_N * NAV_GRID_MAX_N];      /* evidence, e[j * n + i] */
    uint16_t n_obst[NAV_GRID_MAX_N * NAV_GRID_MAX_N];  /* one message's points per cell (scratch) */
    uint16_t n_gnd[NAV_GRID_MAX_N * NAV_GRID_MAX_N];
} sm_grid_t;

typedef struct {
    sm_cfg_t cfg;
    int ready;
    int started;                        /* a step has run: the grids are centred */
    int64_t t_first_ns, last_t_ns;      /* first and last step times */
    int64_t last_msg_ns[SM_SLOTS];      /* capture time of the last message integrated per slot */
    int have_msg[SM_SLOTS];
    lrv_telemetry_t tel;
    sm_grid_t near, far;
} sm_state_t;

/* Validates cfg (LRV_ERR_ARG on NULL, LRV_ERR_RANGE for a bad field,
 * sm_cfg_check names it); every cell unknown.  s is not ready on error. */
lrv_status_t sm_init(sm_state_t *s, const sm_cfg_t *cfg);

/* One step as above: LRV_OK with out filled, or the bad-input statuses
 * (nothing changes, out untouched).  Never allocates. */
lrv_status_t sm_step(sm_state_t *s, const sm_in_t *in, sm_out_t *out);

/* A copy of a grid's evidence (SM_GRID_NEAR or SM_GRID_FAR), n x n values
 * e[j * n + i] as of the last step, into dst of capacity cap.  LRV_ERR_ARG
 * on NULL, LRV_ERR_STATE before sm_init, LRV_ERR_RANGE for another grid,
 * LRV_ERR_SIZE when cap < n * n. */
lrv_status_t sm_evidence_copy(const sm_state_t *s, int grid, int16_t *dst, size_t cap);

/* A copy of the module's telemetry.  LRV_ERR_ARG on NULL. */
lrv_status_t sm_telemetry(const sm_state_t *s, lrv_telemetry_t *out);

#endif
