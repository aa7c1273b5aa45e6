/* lrv_ram_rig.h - the nominal rig of the static-RAM images (the simulator's,
 * documented in lrv-sim's calibration): 390 px focal length at 512 px wide,
 * scaled with the width, the principal point at the image centre, 0.12 m
 * baseline, 1.0 m high, pitched 12 degrees down. */
#ifndef LRV_RAM_RIG_H
#define LRV_RAM_RIG_H

#include <string.h>

#include "sup.h"

static inline void lrv_ram_rig(sup_cam_t *c, int w, int h)
{
    const float sp = 0.20791169f, cp = 0.97814760f;   /* sin, cos 12 degrees */
    memset(c, 0, sizeof *c);
    c->width = w;
    c->height = h;
    c->fx = c->fy = 390.0f * (float)w / 512.0f;
    c->cx = 0.5f * (float)(w - 1);
    c->cy = 0.5f * (float)(h - 1);
    c->baseline_m = 0.12f;
    const float R[9] = { 0.0f, -sp, cp, -1.0f, 0.0f, 0.0f, 0.0f, -cp, -sp };
    memcpy(c->R_body_cam, R, sizeof R);
    c->t_body_cam[2] = 1.0f;
}

#endif
