/* sim_biome.h - the simulator's biomes: named kinds of world, each with its
 * own terrain relief, ground materials, colours, obstacles and light (host
 * only).
 *
 * A biome is a const parameter table; the world generator (sim_world.h)
 * draws one world from a biome and a seed.  The tables differ on purpose in
 * material shares, palettes and obstacle mixes, so that a classifier trained
 * on one biome does not trivially work on another.
 */
#ifndef SIM_BIOME_H
#define SIM_BIOME_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_scene.h"

/* The biomes 0 .. SIM_BIOME_COUNT - 1 are the worlds every loop "over every
 * biome" runs on (tests, scripts, make eval, replaycheck, supcheck, simcheck,
 * lrv-sim list).  SIM_BIOME_LAB lies outside that range on purpose: it is a
 * valid biome (sim_biome_params, sim_biome_name, sim_biome_from_name("lab"),
 * sim_world_generate and the tools' --biome lab all take it), but it is not
 * counted by sim_biome_count(), so no such loop ever meets it.
 *   lab   the closed-loop test world: flat meadow grass in good light, no
 *         obstacles but a wall of rocks, and one course, "wall" (sim_course.h). */
typedef enum {
    SIM_BIOME_MEADOW = 0,
    SIM_BIOME_FOREST,
    SIM_BIOME_SCRUB,
    SIM_BIOME_PARK,
    SIM_BIOME_HILLS,
    SIM_BIOME_COUNT,
    SIM_BIOME_LAB = 16
} sim_biome_t;

/* Obstacle kinds.  sim_obstacle_t.size[] means, per kind:
 *   TREE        height, canopy radius, trunk radius, canopy base height
 *   BUSH        radius, height
 *   SCRUB       radius, height
 *   TALL_GRASS  (a patch of clumps, one shape per clump) mean height
 *   ROCK        radius, height above ground
 *   LOG         length, radius
 *   BUILDING    length (along yaw), width, wall height, roof height
 *   VEHICLE     length, width, height
 *   FENCE       (sections are its shapes) post height, post spacing
 */
typedef enum {
    SIM_OBJ_TREE = 1,
    SIM_OBJ_BUSH,
    SIM_OBJ_SCRUB,
    SIM_OBJ_TALL_GRASS,
    SIM_OBJ_ROCK,
    SIM_OBJ_LOG,
    SIM_OBJ_BUILDING,
    SIM_OBJ_VEHICLE,
    SIM_OBJ_FENCE,
    SIM_OBJ_KIND_COUNT
} sim_obj_kind_t;

/* A ground material laid in noise-shaped patches over the base material. */
typedef struct {
    uint8_t material;      /* sim_material_t */
    float coverage;        /* share of the world's ground, 0..1 */
    float scale_m;         /* typical patch size, m */
    float low_bias;        /* > 0 prefers hollows (mud), < 0 rises */
    float slope_bias;      /* > 0 prefers steep ground (gravel on hillsides) */
    float tree_bias;       /* > 0 prefers ground under trees (leaf litter) */
} sim_patch_layer_t;

/* Random scatter of one obstacle kind over the free ground. */
typedef struct {
    uint8_t kind;          /* sim_obj_kind_t */
    float per_ha;          /* mean count per hectare before rejection */
    float size_min, size_max;   /* main size (radius, or height for trees), m */
    float cluster_m;       /* wavelength of the clumping mask, m; 0 = uniform */
    float cluster_sharp;   /* 0 = uniform .. 3 = tight groves */
} sim_scatter_layer_t;

#define SIM_BIOME_MAX_PATCHES 6
#define SIM_BIOME_MAX_SCATTER 10

typedef struct {
    const char *name;
    const char *description;           /* one sentence, for lists and the README */

    /* Terrain: base tilt, hinge creases, then three fBm bands (metres). */
    float base_slope;                  /* max tilt of the whole world, rise/run */
    int hinges;                        /* creases where the slope changes */
    float hinge_slope;                 /* max slope change per crease */
    float relief_m, relief_wl_m;       /* broad hills: amplitude, wavelength */
    float ridged;                      /* 0..1 share of ridged noise in the broad band */
    float undul_m, undul_wl_m;         /* undulations within stereo range */
    float bump_m, bump_wl_m;           /* small bumps, down to the mesh spacing */

    /* Ground. */
    uint8_t base_material;
    int n_patches;
    sim_patch_layer_t patches[SIM_BIOME_MAX_PATCHES];
    uint8_t trail_material, trail_alt_material;   /* default course path; alt != material: two-track centre strip */
    float trail_half_width;
    uint8_t road_material;             /* wide path of the cul-de-sac course */
    float road_half_width;
    int extra_paths;                   /* trails or roads not on a course */
    uint8_t extra_path_material;
    float extra_path_half_width;
    float edge_lining;                 /* 0..1 how densely scrub lines the default trail */

    /* Obstacles. */
    int n_scatter;
    sim_scatter_layer_t scatter[SIM_BIOME_MAX_SCATTER];
    float conifer_share;               /* share of trees that are conifers */
    int fences;                        /* fence lines */
    int buildings;                     /* buildings beside the roads */
    int vehicles;                      /* parked vehicles */
    int grass_patches;                 /* tall-grass patches off the barrier */

    /* Colours, sRGB 0..1: [material][0] main tone, [1] second tone. */
    float rgb[SIM_MAT_COUNT][2][3];

    /* Light. */
    float haze_min_m, haze_max_m;
    float overcast_max;                /* 0..1, how grey the sky may get */
} sim_biome_params_t;

/* Number of biomes (SIM_BIOME_COUNT); biomes are 0 .. count-1, and
 * SIM_BIOME_LAB besides (not counted). */
uint32_t sim_biome_count(void);
/* Command-line name ("meadow", "lab"); NULL when b is not a biome. */
const char *sim_biome_name(sim_biome_t b);
/* One-sentence description; NULL when b is not a biome. */
const char *sim_biome_description(sim_biome_t b);
/* Looks a biome up by its command-line name.  LRV_ERR_ARG on NULL,
 * LRV_ERR_NOT_FOUND on an unknown name (*out untouched). */
lrv_status_t sim_biome_from_name(const char *name, sim_biome_t *out);
/* The biome's parameter table; NULL when b is not a biome. */
const sim_biome_params_t *sim_biome_params(sim_biome_t b);

#endif
