/* nav_drive.h - the closed loop in one process (host only): the simulator,
 * both eyes' fast and slow loops, the short-range maps, the h-polar map, the
 * two planners and the controller, lock-stepped on simulated time
 * (docs/nav.md).  lrv-drive is its command line; tests/test_sim_drive.c
 * drives the lab world's wall course with it.
 *
 * One tick is 100 ms of simulated time, at t = k * 100 ms, k = 0, 1, ...:
 *  1. the measured pose now (the simulator's, as the robot's estimator would
 *     give it: truth plus the pose noise);
 *  2. per eye, the 160x120 pair rendered now -> fl_step (with the eye's slow
 *     loop's latest fitted plane);
 *  3. every fifth tick (2 Hz), per eye, the 512x384 pair -> sl_step;
 *  4. sm_step on the latest fast and slow outputs;
 *  5. every fifth tick, hp_step (long range on or off) and lp_step to the
 *     course's goal;
 *  6. sp_step on the short-range maps and the latest plan -> a drive command;
 *  7. ctl_step -> wheel speeds; the simulator steps 100 ms with them.
 * Every output is used in the tick it is computed (no transport latency:
 * the next issue's processes add it).  Ground truth serves the operator and
 * the scoring only:
 *   - goal: the true position within goal_tol_m of the course's goal ends
 *     the run (reached);
 *   - intervention (the seed's "rescue"): a step refused by a collision, or
 *     less than stuck_min_m between the true positions now and
 *     stuck_window_s ago (counted from the start or the last intervention):
 *     the robot is put back on the course's reference route at its point
 *     nearest the true position, facing along it (sim_run_put_back; if that
 *     spot is refused, the first accepted point 0.5 m, 1 m, ... further
 *     along), and goes on with its maps and state;
 *   - the time limit ends the run (not reached).
 * Deterministic: the same configuration gives the same trajectory and every
 * result except the measured compute times.
 *
 * Map accuracy (scoring only): at every long-loop tick, every h-polar cell
 * of rows 0..149 (0..200 m) that lies on the world's lethal raster
 * (sim_lethal.h, 0.1 m) is sorted into a range band by its row's inner
 * radius; it is "lethal" in the map when its cost is cost_lethal or above
 * cost_unexplored, "free" when below cost_unexplored, "unknown" otherwise;
 * truly lethal when any raster cell of its footprint is.  Per band: cells,
 * known cells, correctly known ones, and the truly lethal cells the map
 * calls lethal and the truly free ones it calls free.
 */
#ifndef NAV_DRIVE_H
#define NAV_DRIVE_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_biome.h"
#include "sim/sim_run.h"

#define ND_TICK_NS    INT64_C(100000000)   /* 10 Hz */
#define ND_SLOW_EVERY 5                    /* 2 Hz */
#define ND_MAX_TIME_S 7200.0
#define ND_MAX_MARKS  256                  /* interventions kept for the plot */

/* The loops of docs/nav.md's rates table, as measured here. */
enum {
    ND_LOOP_FAST = 0,       /* fl_step, per eye-frame, 100 ms */
    ND_LOOP_SLOW,           /* sl_step, per eye-frame, 500 ms */
    ND_LOOP_PLAN_SHORT,     /* sm_step + sp_step, 100 ms */
    ND_LOOP_PLAN_LONG,      /* hp_step + lp_step, 500 ms */
    ND_LOOP_CTL,            /* ctl_step, 100 ms */
    ND_LOOPS
};

/* Range bands of the map accuracy: [lo, hi) metres. */
#define ND_BANDS 6
extern const double nd_band_lo_m[ND_BANDS + 1];   /* 0, 5, 12, 30, 60, 100, 200 */

typedef struct {
    int64_t period_ns;
    uint32_t steps, overruns;     /* overrun: compute > period */
    int64_t worst_ns;
    double total_ns;
} nd_loop_stats_t;

typedef struct {
    uint64_t cells;               /* cell evaluations in the band */
    uint64_t known;               /* the map called lethal or free */
    uint64_t correct;             /* of them, rightly */
    uint64_t true_lethal, found_lethal;   /* truly lethal; of them called lethal */
    uint64_t true_free, found_free;       /* truly free; of them called free */
} nd_acc_t;

typedef struct {
    double x, y;                  /* true position where it happened, world m */
    double t_s;
    uint8_t collision;            /* 1: a collision, 0: stuck */
} nd_mark_t;

typedef struct {
    sim_biome_t biome;
    uint64_t seed;
    const char *course;           /* NULL: the world's default */
    int long_range;               /* 1: the long-range classifier feeds the h-polar map */
    int extractor;                /* lrv_extractors.h index */
    double time_limit_s;          /* (0, ND_MAX_TIME_S] */
    double goal_tol_m;            /* 2 */
    double stuck_window_s;        /* 30 */
    double stuck_min_m;           /* 1 */
    int map_accuracy;             /* 1: score the map (builds the world's lethal raster) */
    const char *png_dir;          /* pictures every png_every slow frames, NULL none */
    int png_every;
    const char *log_path;         /* an lrv log of the drive, NULL none */
    int progress;                 /* 1: a progress line on stderr every few seconds */
    sim_run_cfg_t run;
} nd_cfg_t;

typedef struct {
    int reached_goal;
    double time_s;                /* simulated time to the goal (or the limit) */
    double distance_m;            /* odometer, interventions' jumps excluded */
    uint32_t interventions, collisions, stuck;   /* interventions = collisions + stuck events */
    double straight_m;            /* start to goal, straight line */
    double route_m;               /* the reference route's length */
    double goal_dist_m;           /* true distance to the goal at the end */
    uint32_t ticks, slow_frames;
    uint32_t sp_reason[8];        /* short-range planner outputs per SP_REASON_* */
    uint32_t ctl_stop[5];         /* controller steps per NAV_WHEELS_* */
    uint32_t plan_reachable;      /* long-loop ticks whose plan reached the goal */
    nd_loop_stats_t loops[ND_LOOPS];
    uint32_t step_errors[ND_LOOPS];   /* module steps that returned an error, per loop */
    nd_acc_t acc[ND_BANDS];
    uint32_t acc_evals;
    uint32_t n_path;              /* true positions, one per tick */
    float *path_xy;               /* 2 n_path floats (owned: nd_result_free) */
    uint32_t n_marks;
    nd_mark_t marks[ND_MAX_MARKS];
    double wall_s;                /* the run's wall-clock time */
    double render_s, eval_s, picture_s, log_s;   /* of it: rendering, map scoring, figures, the log */
    char course[32];
    char err[160];                /* why nd_run failed */
} nd_result_t;

void nd_cfg_default(nd_cfg_t *cfg);
const char *nd_loop_name(int loop);
/* Runs one drive.  LRV_OK when the run completed (reached or not); else an
 * error with res->err saying what failed. */
lrv_status_t nd_run(const nd_cfg_t *cfg, nd_result_t *res);
void nd_result_free(nd_result_t *res);

/* A top-down plot of one world with the course's route and up to 4 driven
 * paths (labels[i] in the legend, colours fixed: long range blue, short
 * range orange, ...), interventions marked by crosses.  Writes a PNG. */
typedef struct {
    const char *label;
    const float *path_xy;
    uint32_t n_path;
    const nd_mark_t *marks;
    uint32_t n_marks;
    int long_range;
} nd_path_t;
lrv_status_t nd_plot_paths(sim_biome_t biome, uint64_t seed, const char *course, const nd_path_t *paths, int n,
                           const char *png_path, char *err, size_t err_len);

#endif
