/* nav.h - the message pieces the navigation modules share (docs/nav.md):
 * drive and wheel commands, vehicle-frame points, and the robot-centred,
 * world-aligned Cartesian grid of the short-range maps.  Fixed size, no
 * pointers, explicit padding (sizes checked below), like lrv_msg.h. */
#ifndef LRV_NAV_H
#define LRV_NAV_H

#include <stdint.h>

#include "lrv_msg.h"

/* A drive command: forward speed and yaw rate (geometry_msgs/Twist's
 * linear.x and angular.z), valid from its stamp. */
enum {
    NAV_DRIVE = 0,              /* follow v, w */
    NAV_STOP = 1,               /* stop: v = w = 0 (no plan, goal reached, bad input) */
    NAV_RECOVER = 2             /* a recovery manoeuvre (turn in place, back off): v, w as given */
};

typedef struct {
    lrv_stamp_t stamp;          /* when it was computed, and from which pose count */
    float v_mps;                /* forward speed, + forward */
    float w_radps;              /* yaw rate, + counter-clockwise (left) */
    uint32_t mode;              /* NAV_DRIVE, NAV_STOP, NAV_RECOVER */
    uint32_t reserved;          /* 0 */
} nav_drive_cmd_t;

/* Wheel speed command to the motor board. */
enum {
    NAV_WHEELS_RUN = 0,         /* following the drive command */
    NAV_WHEELS_STOP_CMD = 1,    /* watchdog: the drive command is older than the limit, or absent */
    NAV_WHEELS_STOP_POSE = 2,   /* watchdog: the pose is older than the limit, absent or invalid */
    NAV_WHEELS_STOP_BAD = 3,    /* the drive command is not finite */
    NAV_WHEELS_STOP_ASKED = 4   /* the drive command says NAV_STOP */
};

typedef struct {
    lrv_stamp_t stamp;          /* the controller's time of the command */
    float left_mps, right_mps;  /* wheel surface speeds */
    uint32_t state;             /* NAV_WHEELS_* */
    uint32_t reserved;          /* 0 */
} nav_wheel_cmd_t;

/* A point of the vehicle frame (x forward, y left), stamped by the message
 * that carries it: its height above the ground plane and what it is. */
enum { NAV_PT_GROUND = 0, NAV_PT_OBSTACLE = 1 };

typedef struct {
    int16_t x_mm, y_mm;         /* vehicle frame */
    int16_t h_mm;               /* height above the ground plane (negative: below it) */
    uint8_t kind;               /* NAV_PT_GROUND or NAV_PT_OBSTACLE */
    uint8_t reserved;           /* 0 */
} nav_point_t;

/* A robot-centred, world-aligned square grid (the short-range maps): cell
 * (i, j), i east and j north, 0 <= i, j < n, covers world x in
 * [x0 + i c, x0 + (i + 1) c) and y in [y0 + j c, y0 + (j + 1) c) with
 * c = cell_mm; state[j * NAV_GRID_MAX_N + i] is NAV_CELL_*.  x0, y0 are
 * multiples of c, chosen so the robot's cell is (n / 2, n / 2): the grid
 * scrolls by whole cells as the robot moves and never rotates. */
#define NAV_GRID_MAX_N 128
enum { NAV_CELL_UNKNOWN = 0, NAV_CELL_FREE = 1, NAV_CELL_OBSTACLE = 2 };

typedef struct {
    int64_t x0_mm, y0_mm;       /* world position of cell (0, 0)'s south-west corner */
    int32_t cell_mm;            /* cell side */
    int32_t n;                  /* cells per side, <= NAV_GRID_MAX_N */
    uint8_t state[NAV_GRID_MAX_N * NAV_GRID_MAX_N];
} nav_grid_t;

/* The two grids of seed table 4.1. */
#define NAV_NEAR_CELL_MM 100        /* 10 cm */
#define NAV_NEAR_N 100              /* -5..5 m: the fast loop's 0..5 m */
#define NAV_FAR_CELL_MM 200         /* 20 cm */
#define NAV_FAR_N 120               /* -12..12 m: the slow loop's stereo 4..12 m */

_Static_assert(sizeof(nav_drive_cmd_t) == 32, "nav_drive_cmd_t is 32 bytes");
_Static_assert(sizeof(nav_wheel_cmd_t) == 32, "nav_wheel_cmd_t is 32 bytes");
_Static_assert(sizeof(nav_point_t) == 8, "nav_point_t is 8 bytes");
_Static_assert(sizeof(nav_grid_t) == 24 + NAV_GRID_MAX_N * NAV_GRID_MAX_N, "nav_grid_t has no hidden padding");
_Static_assert(NAV_NEAR_N <= NAV_GRID_MAX_N && NAV_FAR_N <= NAV_GRID_MAX_N, "grids fit");

#endif
