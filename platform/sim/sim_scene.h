/* sim_scene.h - the renderable form of a simulated world (host only).
 *
 * The world generator (sim_world.c) turns a biome and a seed into a scene:
 * triangle meshes in world coordinates (x east, y north, z up, metres) grouped
 * in batches that share one material and one object, plus the procedural
 * textures of the materials and the lighting.  The renderer (sim_render.c)
 * draws a scene from any camera with OSMesa and reads back colour and the
 * ground-truth layers.  Neither side knows how the other works.
 *
 * Ownership: a scene owns its arrays (allocated by whoever builds it, freed
 * with sim_scene_free).  The renderer copies what it needs to GL at upload.
 */
#ifndef SIM_SCENE_H
#define SIM_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"

/* Ground-truth classes, as in the log (LRV_GT_*). */
enum { SIM_CLASS_TRAVERSABLE = 0, SIM_CLASS_LETHAL = 1, SIM_CLASS_SKY = 2 };

/* Materials: ground materials first, then obstacle surfaces. */
typedef enum {
    SIM_MAT_NONE = 0,
    SIM_MAT_GRASS, SIM_MAT_DIRT, SIM_MAT_GRAVEL, SIM_MAT_PAVEMENT, SIM_MAT_LEAF_LITTER, SIM_MAT_MUD,
    SIM_MAT_BARK, SIM_MAT_FOLIAGE, SIM_MAT_SCRUB, SIM_MAT_TALL_GRASS, SIM_MAT_ROCK, SIM_MAT_LOG_WOOD,
    SIM_MAT_BRICK, SIM_MAT_CAR_PAINT, SIM_MAT_FENCE_WOOD, SIM_MAT_GLASS,
    SIM_MAT_COUNT
} sim_material_t;

typedef struct {
    float pos[3];       /* world, m */
    float nrm[3];       /* unit normal */
    float uv[2];        /* texture coordinates; textures repeat */
} sim_vertex_t;

/* A run of triangles (indices [first, first + count)) with one material,
 * object id and class.  object_id 0 is the terrain. */
typedef struct {
    uint32_t first, count;
    uint16_t object_id;
    uint8_t material;   /* sim_material_t */
    uint8_t cls;        /* SIM_CLASS_* of every pixel it covers */
    uint8_t casts_shadow;
    uint8_t alpha_test; /* texture alpha < 0.5 is a hole (tall grass, foliage cards) */
} sim_batch_t;

/* RGBA8 texture, row-major, repeating; width and height powers of two. */
typedef struct {
    uint16_t width, height;
    uint8_t *rgba;
} sim_texture_t;

typedef struct {
    float sun_dir[3];   /* unit vector towards the sun, world frame */
    float sun_rgb[3];   /* linear sun colour x intensity */
    float ambient_rgb[3];
    float sky_zenith_rgb[3], sky_horizon_rgb[3];   /* sRGB 0..1 */
    float haze_m;       /* distance at which haze reaches 63% */
} sim_lighting_t;

typedef struct {
    sim_vertex_t *vertices;
    uint32_t n_vertices;
    uint32_t *indices;
    uint32_t n_indices;
    sim_batch_t *batches;
    uint32_t n_batches;
    sim_texture_t textures[SIM_MAT_COUNT];   /* textures[m].rgba NULL: untextured */
    sim_lighting_t light;
} sim_scene_t;

void sim_scene_free(sim_scene_t *s);

#endif
