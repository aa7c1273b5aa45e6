/* hpolar.h - the h-polar map (seed 5.2, 5.3, SPEC 4, docs/nav.md): the
 * long-range evidence of both eyes aggregated in per-cell class histograms
 * over the robot-centred, world-aligned hyperbolic-polar grid of
 * hpolar_geom.h, turned into a planning cost per cell, with the short-range
 * grids fused in.  Runs in the planner's long loop (500 ms).
 *
 * State.  Per cell of the HP_ROWS x HP_SECTORS grid, a k_hpolar_cell_t
 * (kernels/k_hpolar.h): five bins, int32 Q15.16 (65536 = one window seen
 * with likelihood 1 and weight 1), one per class of lrv_class.h, and the
 * evidence-weighted centroid of what the bins hold (int32 mm from the map's
 * centre, world axes).  The map's centre is the robot's measured position of
 * the last step, rounded to whole mm (int64 mm, world).
 *
 * Per step (hp_step), in this order:
 *  1. Re-centre on in->pose (x, y rounded to mm).  The map is world aligned,
 *     so only the translation t = new centre - old centre moves anything (a
 *     turn in place moves nothing; t = 0 skips this step).  Each non-empty
 *     cell's histogram goes to the cell of the new map holding its centroid
 *     (the centroid moved by -t; cell by hp_cell_of_world of the centroid in
 *     metres), merged there by addition with an evidence-weighted centroid
 *     (k_hpolar_shift_s32).  Why the centroid and not the cell centre: the
 *     robot moves 0.1-0.6 m a step and a far row is up to 25 m deep, so a
 *     histogram re-filed by its cell centre would land in its own cell again
 *     step after step and far evidence would travel with the robot; the
 *     centroid keeps where it was seen, to the mm, however small the steps.
 *     What is lost: histograms that meet in one cell are merged for good (one
 *     histogram, one centroid), so evidence keeps the resolution of the cell
 *     it was filed in - a 1 degree x 10 m cell seen at 120 m is one blob when
 *     the robot reaches it, until nearer sightings add detail; and a centroid
 *     more than K_HPOLAR_MAX_REL_MM (1 km) from the centre on either axis is
 *     dropped.  Row 150 (200 m to infinity) keeps everything beyond 200 m at
 *     its bearing: nothing leaves the map outward before 1 km, and a far
 *     histogram comes down into the finite rows as the robot approaches.
 *  2. Decay (k_hpolar_decay_s32): every bin times cfg.decay; a cell whose bin
 *     sum falls below cfg.min_sum is emptied.  Label errors fade, repeated
 *     sightings dominate.
 *  3. Long-range evidence, only with in->long_range = 1.  Each of the
 *     HP_MAX_LR slots (one per eye) may point to that eye's latest slow-loop
 *     output (sl_out_t, read during the step).  A message is added once: it
 *     must be newer than the last one added from its slot, not after
 *     in->stamp, and at most cfg.lr_max_age_ns older than it (out->lr_status
 *     says why one was not).  Its points are placed with ITS pose (the pose
 *     its frame was captured at, not the robot's present one): world = pos +
 *     R(roll, pitch, yaw) xyz, then mm from the map's centre.  A point is
 *     skipped when its window is PYR_WIN_OFF_IMAGE (replicated border) or
 *     the point it carries has no ground (PYR_WIN_NO_GROUND when it is the
 *     footline point, PYR_WIN_CENTRE_NO_GROUND when the centre: a ray above
 *     the horizon says nothing about where on the ground), when xyz is not
 *     finite, or when it lands beyond K_HPOLAR_MAX_REL_MM.  Points capped at
 *     the pyramid's far_m (PYR_WIN_FAR) are kept: they land in rows 149-150,
 *     the map's horizon.  Weight of a point:
 *       w = conf_uq0_16 x dd(r)     (Q0.16, rounded; lrv_rshift_round_s64)
 *     with conf the message's learning confidence and dd the distance decay
 *     of incoming evidence, exp(-r_c / cfg.dist_decay_m) in Q16 (a table per
 *     row, lrv_exp_det at init) at r_c, the centre range of the row that
 *     holds the point's VIEWING range r = |(x, y)| in the vehicle frame:
 *     label uncertainty grows with the distance it was seen from, not with
 *     the distance from where the robot now is.  Each bin k then gains
 *     p_uq0_16[k] x w (k_hpolar_accum_s32).
 *  4. Cost of every cell (k_hpolar_cost_s32, seed 5.2.1, figure 5.2):
 *       S = gamma sum_k w_k bin_k / (sum_k bin_k + c)
 *     cost piecewise linear between cost_min (S <= -1), cost_unexplored
 *     (S = 0) and cost_lethal (S >= 1; below S = 1 at most cost_lethal - 1).
 *     With in->long_range = 0 histograms are not read: every cell costs
 *     cost_unexplored (the seed's short-range baseline: the map holds only
 *     the short-range grids).
 *  5. Short-range grids fused in (in->sr_near, in->sr_far: the two nav_grid_t
 *     of the short-range maps' sm_out_t, read during the step; either may be
 *     NULL).  An h-polar cell is covered by a grid's cells whose centre lies
 *     in it and by the grid cell under its own centre (so cells smaller
 *     than the grid's and larger ones are both covered).  Per grid:
 *       any covering cell NAV_CELL_OBSTACLE               -> lethal
 *       else the h-polar centre inside the grid and every
 *       covering cell NAV_CELL_FREE                         -> free
 *       else (unknown cells, or only partly covered)        -> no verdict
 *     States other than free and obstacle count as unknown.  Over the two
 *     grids lethal wins over free, free over no verdict.  A lethal cell gets
 *     cost_lethal, a free one cost_min, a cell without a verdict keeps the
 *     histogram's cost.  The histograms themselves are never changed by the
 *     grids.
 * out->source tells where each cost came from (HP_SRC_*).
 *
 * Interfaces.  hp_in_t points to other modules' outputs (the slow loop's
 * sl_out_t, the short-range maps' nav_grid_t), read during the step only;
 * everything else in it is fixed size.  hp_out_t is fixed size, no pointers,
 * explicit padding (sizes checked below), stamped with the input's stamp and
 * pose.  hp_cell_copy and hp_telemetry copy out.
 *
 * Bad input: NULL is LRV_ERR_ARG; before hp_init LRV_ERR_STATE; a stamp not
 * after the last step's, or a pose that is not valid (valid != 1) or not
 * finite (|x|, |y| <= 1e9 m), is LRV_ERR_RANGE.  On these nothing changes
 * and out is not written.  A bad long-range message (n_points outside
 * 0..SL_MAX_POINTS, its pose invalid or not finite) or a bad grid
 * (hp_grid_check) is not used and the step goes on (out->lr_status,
 * out->sr_status).  Outputs are integers; nothing is NaN.
 *
 * Determinism: bins, weights and costs in the fixed-point kernels; geometry
 * (poses, the cell of a point, a centroid or a grid cell) in double with
 * + - * / sqrt, lrv_sincos_det and lrv_atan2_det only; the same outputs on
 * x86-64, aarch64 and i686 (tests/test_hpolar.c holds a golden hash).
 *
 * Memory: hp_state_t (two maps of HP_CELLS cells for the re-centring, about
 * 3.3 MiB with the scratch) and hp_out_t (about 107 KiB) are caller-owned,
 * static; nothing allocates; every loop is bounded by compile-time sizes.
 * Telemetry: steps counted and timed by cfg.clock against cfg.period_ns.
 * How the defaults were chosen: docs/tuning/hpolar.md.  Timing:
 * platform/timing/lrv_timing_hpolar.c ("hpolar_step"). */
#ifndef LRV_HPOLAR_H
#define LRV_HPOLAR_H

#include <stddef.h>
#include <stdint.h>

#include "hpolar_geom.h"
#include "k_hpolar.h"
#include "k_hpolar_accum_s32.h"
#include "k_hpolar_cost_s32.h"
#include "k_hpolar_decay_s32.h"
#include "lrv_class.h"
#include "lrv_msg.h"
#include "lrv_status.h"
#include "lrv_telemetry.h"
#include "nav.h"
#include "slowloop.h"

#define HP_MAX_LR       2                       /* long-range slots: one per eye */
#define HP_PERIOD_NS    INT64_C(500000000)      /* the planner's long loop, 2 Hz */
#define HP_MAX_POS_M    1e9                     /* bound on |pose x|, |pose y| */
#define HP_MAX_POINTS   (HP_MAX_LR * SL_MAX_POINTS)

_Static_assert(LRV_CLASSES == K_HPOLAR_BINS, "one bin per class");

typedef struct {
    float gamma;                  /* gain of S, 0..64 (default 2) */
    float w[LRV_CLASSES];         /* weight of each class's bin in S, -16..16, |gamma w| <= 1024
                                     (default -1, -1, 1, 1, 1: the two traversable classes against
                                     the three lethal ones) */
    float c;                      /* the normaliser's constant, bin units (one = a window seen with
                                     likelihood 1 and weight 1), 0..16384 (default 2) */
    uint8_t cost_min;             /* S <= -1, and a free short-range cell: 1..cost_unexplored (default 20) */
    uint8_t cost_unexplored;      /* S = 0, no evidence: cost_min..cost_lethal - 1 (default 50) */
    uint8_t cost_lethal;          /* S >= 1, a short-range obstacle; never entered (default 255) */
    uint8_t reserved;             /* 0 */
    float decay;                  /* every bin is multiplied by this each step, 0..1 (default 0.98:
                                     half-life 34 steps, 17 s at 2 Hz) */
    float min_sum;                /* a cell whose bins sum below this after the decay is emptied, bin
                                     units, 0..1 (default 1/256) */
    float dist_decay_m;           /* distance decay of incoming evidence: a window seen from r metres
                                     weighs exp(-r / dist_decay_m), 1..1e6 (default 60) */
    int64_t lr_max_age_ns;        /* a long-range message older than this at the step is not added,
                                     1 ns..1 h (default 2 s: four slow-loop periods) */
    lrv_clock_t clock;            /* times every hp_step for the telemetry (default none) */
    int64_t period_ns;            /* a step's budget for the telemetry (default HP_PERIOD_NS) */
} hp_cfg_t;

/* The defaults above (docs/tuning/hpolar.md: the planner prefers known free
 * ground to unexplored, 2.5 to 1, but crosses unexplored ground to save a
 * longer detour). */
void hp_cfg_default(hp_cfg_t *cfg);
/* Which field of cfg is invalid ("gamma", "w", "c", "cost_min",
 * "cost_unexplored", "cost_lethal", "decay", "min_sum", "dist_decay_m",
 * "lr_max_age_ns", "period_ns"), or NULL. */
const char *hp_cfg_check(const hp_cfg_t *cfg);

/* Why a long-range slot was or was not added (out->lr_status[i]). */
enum {
    HP_LR_NONE = 0,               /* no message (NULL) */
    HP_LR_ADDED = 1,              /* its points were added */
    HP_LR_OFF = 2,                /* in->long_range = 0 */
    HP_LR_REPEAT = 3,             /* not newer than the last message added from this slot */
    HP_LR_STALE = 4,              /* older than cfg.lr_max_age_ns at in->stamp */
    HP_LR_FUTURE = 5,             /* captured after in->stamp */
    HP_LR_BAD = 6                 /* n_points out of range, or its pose invalid or not finite */
};

/* What became of a short-range grid (out->sr_status[0] near, [1] far). */
enum { HP_SR_NONE = 0, HP_SR_FUSED = 1, HP_SR_BAD = 2 };

/* Where a cell's cost came from (out->source). */
enum {
    HP_SRC_UNEXPLORED = 0,        /* no evidence (or long range off): cost_unexplored */
    HP_SRC_HIST = 1,              /* the cell's histogram */
    HP_SRC_SR_FREE = 2,           /* short-range grids: free, cost_min */
    HP_SRC_SR_LETHAL = 3          /* short-range grids: an obstacle, cost_lethal */
};

typedef struct {
    lrv_stamp_t stamp;            /* strictly increasing capture time; copied to the output */
    lrv_vehicle_pose_t pose;      /* the robot's measured pose now: the map is centred on it */
    uint32_t long_range;          /* 1: add and read the long-range evidence; 0: short range only */
    uint32_t reserved;            /* 0 */
    const sl_out_t *lr[HP_MAX_LR];          /* each eye's latest slow-loop output, or NULL */
    const nav_grid_t *sr_near, *sr_far;     /* sm_out_t's near (10 cm) and far (20 cm) grids, or NULL */
} hp_in_t;

_Static_assert(offsetof(hp_in_t, lr) == 72, "hp_in_t's fixed part is the same on every target");

typedef struct {
    lrv_stamp_t stamp;            /* the input's */
    lrv_vehicle_pose_t pose;      /* the input's: the map is centred on its position */
    int64_t centre_x_mm, centre_y_mm;     /* the map's centre, world mm (the pose rounded) */
    double centre_x_m, centre_y_m;        /* the same in metres: hp_cell_of_world's cx, cy */
    uint8_t cost_min, cost_unexplored, cost_lethal;   /* the cfg's: lethal means cost == cost_lethal */
    uint8_t long_range;           /* the input's flag */
    uint8_t lr_status[HP_MAX_LR]; /* HP_LR_* per slot */
    uint8_t sr_status[2];         /* HP_SR_* for sr_near, sr_far */
    int32_t n_points_added;       /* long-range points added this step */
    int32_t n_points_skipped;     /* points of added messages that were skipped (see step 3) */
    int32_t n_cells_moved;        /* non-empty cells re-filed into another cell by the re-centring */
    int32_t n_cells_dropped;      /* non-empty cells dropped by it (beyond 1 km) */
    int32_t n_cells_evidence;     /* cells holding evidence after the step */
    int32_t n_sr_lethal;          /* cells the grids made lethal */
    int32_t n_sr_free;            /* cells the grids made free */
    int32_t reserved;             /* 0 */
    uint8_t cost[HP_CELLS];       /* planning cost of cell i * HP_SECTORS + s */
    uint8_t source[HP_CELLS];     /* HP_SRC_* */
} hp_out_t;

_Static_assert(offsetof(hp_out_t, cost) == 136, "hp_out_t header layout: the same on every target");
_Static_assert(sizeof(hp_out_t) == 136 + 2 * HP_CELLS, "hp_out_t has no hidden padding");

typedef struct {
    hp_cfg_t cfg;
    int ready;
    int have_centre;              /* 0 until the first step */
    int cur;                      /* which of cells[] holds the map */
    int reserved;
    lrv_telemetry_t tel;
    int64_t last_t_ns;            /* the last step's stamp, INT64_MIN before any */
    int64_t centre_mm[2];         /* world x, y of the map's centre */
    int64_t lr_last_t_ns[HP_MAX_LR];      /* stamp of the last message added per slot */
    k_hpolar_cost_params_t cost_p;
    k_hpolar_decay_params_t decay_p;
    int32_t dd_q16[HP_ROWS];      /* distance decay per row of viewing range, Q16 */
    double sec_cos[HP_SECTORS], sec_sin[HP_SECTORS];   /* mid-bearing of each sector */
    double row_centre_m[HP_ROWS];
    k_hpolar_cell_t cells[2][HP_CELLS];
    int32_t dest[HP_CELLS];       /* re-centring: where each cell goes */
    int32_t n_pts;
    int32_t reserved2;
    k_hpolar_point_t pts[HP_MAX_POINTS];
    uint8_t sr_flags[HP_CELLS];   /* fusion scratch: covering states of one grid */
    uint8_t sr_verdict[HP_CELLS]; /* fusion scratch: the grids' verdict so far */
} hp_state_t;

/* Validates cfg and builds the tables.  LRV_ERR_ARG on NULL, LRV_ERR_RANGE
 * for a bad field (hp_cfg_check names it).  The map starts empty; its centre
 * is set by the first step.  s is not ready on error. */
lrv_status_t hp_init(hp_state_t *s, const hp_cfg_t *cfg);

/* One step as above.  LRV_OK with out filled; errors as in "Bad input".
 * Never allocates. */
lrv_status_t hp_step(hp_state_t *s, const hp_in_t *in, hp_out_t *out);

/* A copy of cell `cell`'s histogram and centroid.  LRV_ERR_ARG on NULL,
 * LRV_ERR_STATE before hp_init, LRV_ERR_RANGE for cell outside
 * 0..HP_CELLS - 1 (out untouched). */
lrv_status_t hp_cell_copy(const hp_state_t *s, int32_t cell, k_hpolar_cell_t *out);

/* A copy of the module's telemetry; LRV_ERR_ARG on NULL. */
lrv_status_t hp_telemetry(const hp_state_t *s, lrv_telemetry_t *out);

/* The adapter to the short-range grids.  hp_grid_check: why g cannot be
 * used ("n" outside 1..NAV_GRID_MAX_N, "cell_mm" outside 1..10000, "x0/y0"
 * beyond 1e12 mm), or NULL.  hp_grid_state_at: the NAV_CELL_* state of the
 * grid cell holding the world point (wx, wy) mm (cell (i, j) holds
 * x0 + i c <= wx < x0 + (i + 1) c, likewise y), -1 outside the grid or for
 * a grid hp_grid_check refuses. */
const char *hp_grid_check(const nav_grid_t *g);
int hp_grid_state_at(const nav_grid_t *g, int64_t wx_mm, int64_t wy_mm);

#endif
