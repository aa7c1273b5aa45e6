/* srplan.h - the short-range planner and its mediation with the long-range
 * plan (SPEC 3 "planner short", SPEC 4 "Planning", seed 5.3, docs/nav.md):
 * candidate arcs checked against the short-range maps with libccd, scored
 * by clearance, turning and the long-range cost-to-goal at their ends; the
 * best free arc is the drive command; a recovery behaviour when every arc is
 * blocked; a stop at the goal and on bad input.
 *
 * Frames and units.  World x east, y north (docs/nav.md); the vehicle frame
 * x forward, y left, origin under the vehicle centre, which is also the
 * centre of the footprint and of rotation of the differential drive (the
 * simulator's body).  The grids are robot centred and world aligned
 * (nav.h); arcs are laid in the world from the input's pose (position
 * pos_m[0..1], heading att_rad[2]).  Metres, radians, ns of the input's
 * stamps.
 *
 * Candidate arcs (cfg).  n_curv curvatures kappa (1/m, + turns left) times
 * n_speeds forward speeds v; arc a = k * n_curv + i has curvature
 * curv_inv_m[i], speed speed_mps[k], length L = arc_time_s * v (the
 * distance driven in arc_time_s) and commands v and w = kappa * v.
 * Defaults: 21 curvatures -1.0, -0.9, .., 1.0, speeds 0.4, 0.8, 1.2 m/s,
 * arc_time_s 3 s: arcs of 1.2, 2.4 and 3.6 m.
 *
 * Swept footprint.  The footprint (SPEC 2: length_m 1.0 x width_m 0.7)
 * is placed at samples s_j = j * sample_m (j = 1, 2, ..; default 0.1 m, the
 * near grid's cell) along the arc, heading kappa * s_j from the pose's.
 * Clearance levels: the footprint inflated on every side by margin_m[l],
 * l = 0 .. n_levels - 1, increasing (defaults 0.10, 0.25, 0.45 m); level
 * 0's margin is the safety margin.  A sample's level count is the number of
 * inflated footprints (from the smallest) that touch no obstacle cell.
 * Obstacle cells (NAV_CELL_OBSTACLE; unknown and free cells are not
 * obstacles) of both grids are upright boxes of their cell's side.  A
 * footprint and a cell are tested with libccd's ccdGJKIntersect (3-D boxes
 * of different heights standing on the same ground, so the test is the 2-D
 * overlap of the rectangles) after two exact prefilters: a summed-area
 * table of each grid's obstacle cells skips samples whose inflated
 * footprint's bounding box holds none, and a cell whose projection on one
 * of the footprint's axes lies outside the footprint's is separate without
 * a call.  Cells that touch are intersecting (closed boxes).
 *
 * Blocked, clearance.  For each curvature the samples are checked in order
 * until the first one whose level-0 footprint touches an obstacle (j_b).
 * The robot needs d_stop = v_now * latency_s + v_now^2 / (2 decel_mps2) to
 * stop from its current speed |in->v_mps|; arc a needs the samples up to
 * J_a = max(ceil(L / sample_m), ceil(d_stop / sample_m)) (at most those of
 * SP_MAX_ARC_M), and is blocked when j_b <= J_a.  Its clear_level is the
 * smallest level count of samples 1..J_a (0 when blocked), its clearance
 * the margin of that level, its free_m the length of the curvature's arc
 * before j_b (the longest evaluated when none).
 *
 * Mediation (score, lower is better), every arc:
 *   score = w_goal * goal_m + w_clear * (n_levels - clear_level)
 *         + w_turn * |kappa| * L + w_switch * |kappa - kappa_prev|
 * goal_m is the cost to the goal at the arc's end: with a usable plan
 * lp_cost_at(plan, end) / plan_cost_per_m (metres of cost_min terrain),
 * unreachable_m when lp_cost_at gives LP_UNREACHABLE; without one the
 * straight-line distance from the end to the goal (out->goal_mode).  A plan
 * is usable when it is not NULL, reachable, its stamp at most
 * plan_max_age_ns before the input's (and not after it) and its goal within
 * plan_goal_tol_m of the input's.  kappa_prev is the curvature of the last
 * step's driven arc (0 weight when the last step did not drive one).  The
 * chosen arc is the unblocked arc of least score, ties to the lower index;
 * it gives NAV_DRIVE v, w.
 *
 * Goal.  When the pose is within goal_stop_m (2 m) of the goal: NAV_STOP,
 * reason SP_REASON_GOAL (arcs are still evaluated and reported).
 *
 * Recovery (state machine, out->rec_state; time from the inputs' stamps):
 *   NONE   driving.  Every arc blocked -> TURN.
 *   TURN   turn in place toward the target bearing (v = 0,
 *          w = +-turn_rate_radps, NAV_RECOVER): the bearing from the pose
 *          of the least plan cost among SP_DIRS points on a circle of
 *          dir_radius_m (usable plan), else the bearing to the goal; the
 *          side is chosen on entry (the shorter way) and kept.  Each step
 *          the footprint (level 0) at headings up to turn_check_rad ahead
 *          on that side must be free, else the other side is tried.  Any
 *          unblocked arc -> NONE (it is driven at once).  Turned more than
 *          turn_max_rad since entry, in TURN longer than turn_timeout_ns,
 *          or both sides blocked -> BACK.
 *   BACK   back off straight (v = -back_speed_mps, w = 0, NAV_RECOVER) while
 *          the footprint (level 0) behind, up to back_dist_m, is free.  Ends
 *          when back_dist_m are backed (by the pose) or back_timeout_ns has
 *          passed or the way back is blocked; then attempts + 1 and ->
 *          NONE if an arc is free, -> STUCK after max_attempts, else ->
 *          TURN.  Entered with the way back blocked: -> STUCK at once.
 *   STUCK  NAV_STOP, reason SP_REASON_STUCK, until an arc is free -> NONE,
 *          or for stuck_retry_ns (5 s) -> TURN with no attempts (the maps
 *          have changed meanwhile: decay, new points).
 * Every stop that is not the recovery's own (goal, bad or stale input)
 * resets the machine to NONE with no attempts.
 *
 * Inputs (sp_in_t): the step's stamp (strictly increasing), the measured
 * pose, the goal, the current speed, the short-range maps' capture time and
 * two pointers to their grids (sm_out_t's `near` and `far`, src/srmap.h),
 * and the long-range plan (lp_out_t of lrplan.h, NULL for none).  The
 * pointers are another module's outputs, read during the step only; the
 * planner keeps no pointer.
 *
 * Bad input.  The step returns a negative status, the state does not
 * change (the step is not counted) and, when out is not NULL, out is a
 * stop (NAV_STOP, reason SP_REASON_BAD_INPUT, no arcs, the input's stamp
 * and pose when there is an input): LRV_ERR_ARG for NULL s, in, out or
 * grid; LRV_ERR_STATE before sp_init; LRV_ERR_SIZE for a grid whose n is
 * not 1..NAV_GRID_MAX_N or whose cell_mm is not 1..SP_MAX_CELL_MM;
 * LRV_ERR_RANGE for a stamp not after the last step's, a non-finite goal or
 * speed, a pose marked valid that is not finite or whose |yaw| exceeds
 * SP_MAX_YAW_RAD.  Stale input is not an error: LRV_OK, a stop, the
 * machine reset, with reason SP_REASON_NO_POSE (pose.valid == 0),
 * SP_REASON_STALE_POSE (pose time more than pose_max_age_ns before the
 * stamp, or after it) or SP_REASON_STALE_MAP (map_t_ns likewise with
 * map_max_age_ns).
 *
 * Determinism.  Geometry in double with + - * / sqrt floor ceil and
 * lrv_math.h; the sample tables are built at init.  libccd is Debian's
 * build (x87 on i386, fused multiply-adds on arm64), so its intersection
 * answer for a box pair within about 1e-8 m of touching may differ between
 * targets; any other pair gets the same answer everywhere.
 *
 * libccd and memory.  ccdGJKIntersect runs GJK on a simplex on its stack
 * and calls only the support and first-direction functions given here (no
 * EPA, which allocates: libccd's ccdGJKPenetration/Separate are not used);
 * nothing allocates.  sp_state_t is caller-owned (about 240 KiB: the sample
 * tables and the summed-area tables), usually static.  Every loop is
 * bounded by the compile-time sizes below.  Telemetry: each counted step is
 * timed by cfg.clock against cfg.period_ns (100 ms), failed LRV_ASSERTs
 * counted; sp_telemetry copies it out.  Timing entry "srplan_step"
 * (platform/timing/lrv_timing_srplan.c); tuning in docs/tuning/srplan.md. */
#ifndef LRV_SRPLAN_H
#define LRV_SRPLAN_H

#include <stddef.h>
#include <stdint.h>

#include "lrplan.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "nav.h"

#define SP_MAX_CURV     31
#define SP_MAX_SPEEDS   4
#define SP_MAX_ARCS     (SP_MAX_CURV * SP_MAX_SPEEDS)
#define SP_MAX_LEVELS   4
#define SP_MAX_ARC_M    5.0                    /* longest arc and stop distance checked */
#define SP_MIN_SAMPLE_M 0.05                   /* sample_m bounds */
#define SP_MAX_SAMPLE_M 0.5
#define SP_MAX_SAMPLES  100                    /* SP_MAX_ARC_M / SP_MIN_SAMPLE_M */
#define SP_MAX_CURV_INV_M 2.0                  /* |curvature| bound */
#define SP_MAX_CELL_MM  10000
#define SP_MAX_YAW_RAD  1000.0
#define SP_DIRS         36                     /* recovery's probe bearings, 10 degrees apart */
#define SP_PERIOD_NS    INT64_C(100000000)     /* 10 Hz (SPEC 3) */

typedef struct {
    int32_t n_curv;                        /* 1..SP_MAX_CURV */
    float curv_inv_m[SP_MAX_CURV];         /* |kappa| <= SP_MAX_CURV_INV_M */
    int32_t n_speeds;                      /* 1..SP_MAX_SPEEDS */
    float speed_mps[SP_MAX_SPEEDS];        /* 0 < v <= 2 */
    float arc_time_s;                      /* arc length = arc_time_s * v <= SP_MAX_ARC_M */
    float sample_m;                        /* SP_MIN_SAMPLE_M..SP_MAX_SAMPLE_M */
    float length_m, width_m;               /* footprint, 0.1..5 m */
    int32_t n_levels;                      /* 1..SP_MAX_LEVELS */
    float margin_m[SP_MAX_LEVELS];         /* 0 <= m_0 < m_1 < .. <= 2 */
    float w_goal, w_clear, w_turn, w_switch;   /* score weights, >= 0 */
    float plan_cost_per_m;                 /* plan cost units per metre, > 0 */
    float unreachable_m;                   /* goal_m of an end the plan cannot reach, >= 0 */
    float plan_goal_tol_m;                 /* plan's goal vs the input's, >= 0 */
    float goal_stop_m;                     /* NAV_STOP within this of the goal, >= 0 */
    float latency_s, decel_mps2;           /* stop distance: >= 0, > 0 */
    float dir_radius_m;                    /* recovery's plan probe, 0.5..50 */
    float turn_rate_radps;                 /* 0 < w <= 3 */
    float turn_check_rad;                  /* heading checked ahead, 0.05..pi */
    float turn_max_rad;                    /* 0.1..2 pi */
    float back_speed_mps;                  /* 0 < v <= 1 */
    float back_dist_m;                     /* 0.05..SP_MAX_ARC_M */
    int32_t max_attempts;                  /* back-offs before STUCK, 1..100 */
    int64_t turn_timeout_ns, back_timeout_ns;   /* > 0 */
    int64_t stuck_retry_ns;                /* STUCK this long -> TURN again, attempts reset; > 0 */
    int64_t pose_max_age_ns, map_max_age_ns, plan_max_age_ns;   /* >= 0 */
    lrv_clock_t clock;                     /* times the steps (default none) */
    int64_t period_ns;                     /* a step's budget (default SP_PERIOD_NS), >= 0 */
} sp_cfg_t;

/* The defaults above and: w_goal 1, w_clear 0.5, w_turn 0.3, w_switch 0.2,
 * plan_cost_per_m 1000, unreachable_m 1000, plan_goal_tol_m 1, goal_stop_m
 * 2, latency 0.3 s, decel 1 m/s^2, dir_radius 3 m, turn 0.6 rad/s, check
 * 0.5 rad, max pi, back 0.3 m/s for 0.5 m, 3 attempts, timeouts turn 8 s,
 * back 4 s, pose and map 300 ms (3 periods), plan 2 s (4 long-range
 * periods), no clock, period 100 ms.  Why: docs/tuning/srplan.md. */
void sp_cfg_default(sp_cfg_t *cfg);
/* The name of the first invalid field of cfg ("cfg" for NULL), or NULL. */
const char *sp_cfg_check(const sp_cfg_t *cfg);

typedef struct {
    lrv_stamp_t stamp;                     /* this step's time (strictly increasing) */
    lrv_vehicle_pose_t pose;               /* measured pose */
    double goal_x_m, goal_y_m;             /* the goal, world */
    int64_t map_t_ns;                      /* capture time of the maps (sm_out_t's stamp) */
    float v_mps;                           /* current commanded or measured forward speed */
    uint32_t reserved;                     /* 0 */
    /* Another module's output, read during the step only: */
    const nav_grid_t *near;                /* sm_out_t.near (10 cm), required */
    const nav_grid_t *far;                 /* sm_out_t.far (20 cm), required */
    const lp_out_t *plan;                  /* the long-range plan, NULL: none yet */
} sp_in_t;

_Static_assert(offsetof(sp_in_t, near) == 96 && sizeof(sp_in_t) == 96 + 3 * sizeof(void *),
               "sp_in_t: fixed header, then the three pointers");

enum {
    SP_REASON_DRIVE = 0,        /* following the chosen arc */
    SP_REASON_GOAL = 1,         /* within goal_stop_m of the goal: stop */
    SP_REASON_RECOVER = 2,      /* a recovery manoeuvre (TURN, BACK) */
    SP_REASON_STUCK = 3,        /* recovery exhausted: stop until an arc is free */
    SP_REASON_NO_POSE = 4,      /* pose.valid == 0: stop */
    SP_REASON_STALE_POSE = 5,   /* stop */
    SP_REASON_STALE_MAP = 6,    /* stop */
    SP_REASON_BAD_INPUT = 7     /* the step failed (negative status): stop */
};
enum { SP_REC_NONE = 0, SP_REC_TURN = 1, SP_REC_BACK = 2, SP_REC_STUCK = 3 };
enum { SP_GOAL_LINE = 0, SP_GOAL_PLAN = 1 };

typedef struct {
    float curv_inv_m;                      /* kappa */
    float v_mps;                           /* forward speed */
    float length_m;                        /* L */
    float free_m;                          /* free length of this curvature (level 0) */
    float goal_m;                          /* cost to the goal at the end, metres */
    float score;
    uint32_t plan_cost;                    /* lp_cost_at at the end; LP_UNREACHABLE without a plan */
    uint8_t blocked;                       /* 1: blocked */
    uint8_t clear_level;                   /* 0..n_levels */
    uint16_t clearance_mm;                 /* margin of clear_level, 0 when blocked */
} sp_arc_t;

typedef struct {
    lrv_stamp_t stamp;                     /* the input's */
    lrv_vehicle_pose_t pose;               /* the input's */
    nav_drive_cmd_t cmd;                   /* stamped with the input's stamp */
    uint32_t reason;                       /* SP_REASON_* */
    int32_t chosen;                        /* index of the driven arc, -1 none */
    uint32_t goal_mode;                    /* SP_GOAL_PLAN or SP_GOAL_LINE */
    uint32_t rec_state;                    /* SP_REC_*, after this step */
    uint32_t rec_attempts;                 /* back-offs since the last drive */
    uint32_t n_arcs;                       /* n_curv * n_speeds; 0 on a bad input */
    float goal_dist_m;                     /* pose to goal */
    float target_bearing_rad;              /* the recovery's target bearing (world) */
    float rec_progress;                    /* TURN: rad turned; BACK: m backed; else 0 */
    float stop_dist_m;                     /* d_stop */
    int64_t rec_since_ns;                  /* when the current recovery state began, -1 in NONE */
    sp_arc_t arcs[SP_MAX_ARCS];
} sp_out_t;

_Static_assert(sizeof(sp_arc_t) == 32, "sp_arc_t is 32 bytes");
_Static_assert(offsetof(sp_out_t, rec_since_ns) == 136 && offsetof(sp_out_t, arcs) == 144,
               "sp_out_t header layout, the same on every target");
_Static_assert(sizeof(sp_out_t) == 144 + SP_MAX_ARCS * sizeof(sp_arc_t), "sp_out_t has no hidden padding");

/* One footprint sample of a curvature in the vehicle frame (init tables). */
typedef struct {
    double u, v;                           /* centre, m */
    double c, s;                           /* cos, sin of the heading change */
} sp_pose_t;

typedef struct {
    sp_cfg_t cfg;
    int ready;
    int64_t last_t_ns;                     /* INT64_MIN before any step */
    lrv_telemetry_t tel;
    int n_tab;                             /* samples in the tables: SP_MAX_ARC_M / sample_m */
    int arc_j[SP_MAX_SPEEDS];              /* ceil(L / sample_m) per speed */
    sp_pose_t samp[SP_MAX_CURV][SP_MAX_SAMPLES + 1];   /* index j = 1..n_tab */
    sp_pose_t end[SP_MAX_ARCS];            /* each arc's end */
    double dir_c[SP_DIRS], dir_s[SP_DIRS]; /* probe bearings */
    /* per step */
    int32_t sat[2][(NAV_GRID_MAX_N + 1) * (NAV_GRID_MAX_N + 1)];   /* obstacle counts, near, far */
    int jb[SP_MAX_CURV];                   /* first blocked sample, or past the last evaluated */
    int j_eval;                            /* samples evaluated per curvature this step */
    uint8_t lvl[SP_MAX_CURV][SP_MAX_SAMPLES + 1];   /* prefix minimum of the level counts */
    /* recovery and hysteresis */
    uint32_t rec_state, rec_attempts;
    int rec_dir;                           /* +1 left, -1 right */
    int64_t rec_t0;
    double rec_x0, rec_y0, rec_turned, rec_last_yaw, rec_target;
    int have_prev;
    double prev_curv;
} sp_state_t;

/* Validates cfg and builds the tables.  LRV_ERR_ARG on NULL, LRV_ERR_RANGE
 * on a bad field (sp_cfg_check); s is not ready on error. */
lrv_status_t sp_init(sp_state_t *s, const sp_cfg_t *cfg);
/* One planning cycle, as above.  LRV_OK with out filled (a drive, recovery
 * or stop command); errors as in "Bad input".  Never allocates. */
lrv_status_t sp_step(sp_state_t *s, const sp_in_t *in, sp_out_t *out);
/* A copy of the planner's telemetry; LRV_ERR_ARG on NULL. */
lrv_status_t sp_telemetry(const sp_state_t *s, lrv_telemetry_t *out);

#endif
