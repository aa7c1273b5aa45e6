/* lrv_class.h - the one numbering of the five terrain classes (seed 4.4.4,
 * table 4.2), used by the supervisor's labels, the online classifier's
 * regressions, the slow loop's buffers and outputs, the tools and the logs
 * lrv writes.  Classes are indices 0..4 (array order of every per-class
 * table); "no label" is LRV_CLASS_NONE, stored in a uint8_t.
 *
 * Binarised (SPEC 6): footline, obstacle and super-obstacle are lethal;
 * ground and super-ground are traversable.
 *
 * The training datasets' label.npy (platform/tools and the Python trainers) is a file
 * format of its own, kept as it was: 0 none, 1..5 = class + 1; its writer is
 * the one place that adds 1 (lrv_class_to_dataset_label). */
#ifndef LRV_CLASS_H
#define LRV_CLASS_H

#include <stdint.h>

typedef enum {
    LRV_CLASS_SUPER_GROUND = 0,
    LRV_CLASS_GROUND = 1,
    LRV_CLASS_FOOTLINE = 2,
    LRV_CLASS_OBSTACLE = 3,
    LRV_CLASS_SUPER_OBSTACLE = 4
} lrv_class_t;

#define LRV_CLASSES 5
#define LRV_CLASS_NONE 0xffu             /* no label (uint8_t storage) */
#define LRV_CLASS_ALL_MASK 0x1fu         /* one bit per class, bit c = class c */

/* 1 for a valid class index 0..4. */
static inline int lrv_class_valid(int c)
{
    return c >= 0 && c < LRV_CLASSES;
}

/* 1 lethal, 0 traversable, -1 for LRV_CLASS_NONE or anything invalid. */
static inline int lrv_class_lethal(int c)
{
    if (!lrv_class_valid(c))
        return -1;
    return c >= LRV_CLASS_FOOTLINE;
}

/* "super-ground", ..., "super-obstacle"; "none" for anything else. */
static inline const char *lrv_class_name(int c)
{
    static const char *const names[LRV_CLASSES] = {
        "super-ground", "ground", "footline", "obstacle", "super-obstacle"
    };
    return lrv_class_valid(c) ? names[c] : "none";
}

/* The datasets' on-disk label: class + 1, 0 for no label. */
static inline uint8_t lrv_class_to_dataset_label(int c)
{
    return lrv_class_valid(c) ? (uint8_t)(c + 1) : 0u;
}

#endif
