/* lrv_middlebury.h - the real stereo pairs of ../shared/data/middlebury
 * (host only; test data, never for training or tuning). */
#ifndef LRV_MIDDLEBURY_H
#define LRV_MIDDLEBURY_H

#include <stdint.h>

#include "lrv_status.h"

#define LRV_MB_MAX_W 720
#define LRV_MB_MAX_H 500

typedef struct {
    int width, height;
    uint8_t left[LRV_MB_MAX_W * LRV_MB_MAX_H * 3];
    uint8_t right[LRV_MB_MAX_W * LRV_MB_MAX_H * 3];
    float gt_disp[LRV_MB_MAX_W * LRV_MB_MAX_H];   /* px, 0 = unknown */
    uint8_t mask[LRV_MB_MAX_W * LRV_MB_MAX_H];    /* 1 = evaluate */
} lrv_mb_pair_t;

/* Loads DIR/NAME_{left,right,gt,mask}.png (NAME "cones" or "Adirondack"). */
lrv_status_t lrv_mb_load(const char *dir, const char *name, lrv_mb_pair_t *p);

/* The data folder: $LRV_DATA/middlebury if set, else ../shared/data/middlebury
 * relative to the working directory.  Returns NULL if it does not exist. */
const char *lrv_mb_dir(void);

#endif
