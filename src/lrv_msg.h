/* lrv_msg.h - the fixed-size pieces every module's in/out types are made
 * of, so that a module's output can be written to a transport (Cyclone DDS
 * between the four processes, a log) as it is: no pointers, fixed-width
 * integers, explicit padding, sizes checked by _Static_assert.
 *
 * Time is int64 ns on the robot's monotonic clock (the stereo record's
 * t_ns in a log).  Poses are the vehicle's measured pose (GPS + IMU +
 * odometry; never ground truth): world frame x east, y north, z up in
 * metres, attitude roll, pitch, yaw in radians (R = Rz(yaw) Ry(pitch)
 * Rx(roll) takes body to world), the body frame of k_plane.h.
 */
#ifndef LRV_MSG_H
#define LRV_MSG_H

#include <stdint.h>

/* When and from which input a message was made. */
typedef struct {
    int64_t t_ns;                    /* capture time of the input it was computed from */
    uint32_t seq;                    /* the producer's count of such inputs, from 0 */
    uint32_t reserved;               /* 0 */
} lrv_stamp_t;

typedef struct {
    int64_t t_ns;                    /* time of the estimate */
    double pos_m[3];                 /* world x, y, z */
    float att_rad[3];                /* roll, pitch, yaw */
    uint32_t valid;                  /* 1: the estimate is valid; 0: no pose (then all zero) */
} lrv_vehicle_pose_t;

_Static_assert(sizeof(lrv_stamp_t) == 16, "lrv_stamp_t is 16 bytes");
_Static_assert(sizeof(lrv_vehicle_pose_t) == 48, "lrv_vehicle_pose_t is 48 bytes");

#endif
