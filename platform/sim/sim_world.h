/* sim_world.h - procedural off-road worlds for the simulator (host only).
 *
 * A world is drawn from a biome (sim_biome.h: the five counted biomes, or
 * the lab world, SIM_BIOME_LAB) and a 64-bit seed and nothing else: the same
 * (biome, seed) gives the same world, byte for byte, on every run (own PRNG,
 * no rand(), no clocks).  It holds
 *   - a height field over SIM_WORLD_SIZE_M x SIM_WORLD_SIZE_M centred on the
 *     origin, SIM_WORLD_CELL_M spacing, each cell split in two triangles
 *     along a per-cell diagonal; the surface is the triangle mesh, so
 *     sim_world_height() is exact on the rendered terrain everywhere;
 *   - a ground material per triangle (patches of the biome's materials)
 *     and paths, roads and parking lots drawn as ribbons over it;
 *   - obstacles (trees, bushes, scrub, tall grass, rocks, logs, buildings,
 *     vehicles, fences), every one lethal, with distinct object ids and
 *     convex collision shapes (boxes and vertical cylinders) for the vehicle;
 *   - the lighting;
 *   - named courses with start pose, goal and a collision-free reference
 *     route (sim_course.h).
 * sim_world_build_scene() turns it into meshes and textures (sim_scene.h).
 *
 * Frames: world x east, y north, z up, metres; yaw counter-clockwise from
 * east, radians (as in platform/log/lrv_log.h).
 *
 * Ownership: sim_world_generate() allocates everything it holds;
 * sim_world_free() releases it and zeroes the struct.  Queries never
 * allocate.  A world is read-only after generation and may be shared by
 * threads that only query it.
 */
#ifndef SIM_WORLD_H
#define SIM_WORLD_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_biome.h"
#include "sim/sim_scene.h"
#include "sim/sim_texture.h"

#define SIM_WORLD_SIZE_M   320.0f
#define SIM_WORLD_HALF_M   160.0f
#define SIM_WORLD_CELLS    320                      /* cells per side */
#define SIM_WORLD_CELL_M   1.0f
#define SIM_WORLD_VERTS    (SIM_WORLD_CELLS + 1)    /* height samples per side */

/* The robot of SPEC section 2, as the world generator plans for it. */
#define SIM_ROBOT_LENGTH_M 1.0f
#define SIM_ROBOT_WIDTH_M  0.7f
#define SIM_ROBOT_HEIGHT_M 1.3f      /* body and camera mast; shapes above it do not collide */

/* Routes keep at least this clearance from every shape (robot footprint
 * edge to shape), and every terrain triangle under the footprint is at most
 * this steep (rise over run, about 16.7 degrees). */
#define SIM_COURSE_CLEARANCE_M 1.0f
#define SIM_COURSE_MAX_SLOPE   0.30f
/* Terrain triangles steeper than this (rise over run, about 35 degrees) are
 * drawn with the lethal class. */
#define SIM_TERRAIN_LETHAL_SLOPE 0.70f

#define SIM_COURSE_MAX       4
#define SIM_COURSE_NAME_MAX  16

typedef enum { SIM_SHAPE_BOX = 0, SIM_SHAPE_CYLINDER = 1 } sim_shape_kind_t;

/* A convex collision solid, world frame.  Box: centre c, half extents
 * half[0], half[1] along its own x and y axes (x rotated by yaw from east)
 * and half[2] along z.  Cylinder: vertical axis through c, radius half[0]
 * (half[1] == half[0]), half height half[2], yaw 0.  Feed to libccd as a
 * box or cylinder support function. */
typedef struct {
    float c[3];
    float half[3];
    float yaw;
    uint16_t object_id;     /* owner, as in the scene batches */
    uint8_t kind;           /* sim_shape_kind_t */
    uint8_t reserved;
} sim_shape_t;

/* One obstacle: an object id, what it is and where.  Its collision shapes are
 * shapes[first_shape .. first_shape + n_shapes) of the world. */
typedef struct {
    uint16_t id;            /* 1..65535, distinct within a world */
    uint8_t kind;           /* sim_obj_kind_t */
    uint8_t material;       /* main surface (sim_material_t) */
    uint8_t cls;            /* SIM_CLASS_LETHAL */
    uint8_t variant;        /* tree: 1 = conifer; building: 1 = flat roof */
    uint16_t reserved;
    float x, y, z;          /* base centre; z is the lowest point of its base */
    float yaw;              /* rad */
    float size[4];          /* per kind, see sim_obj_kind_t in sim_biome.h */
    uint32_t first_shape, n_shapes;
    uint64_t seed;          /* drives the details of its mesh */
} sim_obstacle_t;

/* A path, road or parking lot (polyline about 1 m apart).  The scene draws
 * it as a ribbon lift_m above the terrain with smooth, ragged edges (half
 * width half_width plus up to 0.2 m of noise); a two-track trail has a
 * strip of centre_material between its ruts. */
typedef struct {
    float *xy;              /* n (x, y) pairs */
    uint32_t n;
    float half_width;       /* m */
    float centre_half_width;  /* two-track: half width of the centre strip, 0 = none */
    float lift_m;
    uint8_t material;
    uint8_t centre_material;
    uint8_t on_course;      /* 1 when a course's route follows it */
    uint8_t reserved;
} sim_path_t;

/* A named course; see sim_course.h for the API and which courses exist. */
typedef struct {
    char name[SIM_COURSE_NAME_MAX];
    float start_x, start_y, start_yaw;
    float goal_x, goal_y;
    float *route;           /* n_route (x, y) waypoints about 1 m apart */
    uint32_t n_route;       /* route[0..1] is the start, the last pair the goal */
    float length_m;         /* along the route */
    /* Structures, for evaluation (did the robot fall for the trap?):
     * cul-de-sac: the dead-end clearing (centre, radius) and the mouth, a
     * segment across the wide path that is the only way out of it;
     * barrier: the tall-grass band's centreline and depth; wall (the lab
     * world's course): the wall's centreline, two points at the ends of its
     * footprint, and the footprint's depth.  Zero / NULL when the course has
     * none. */
    float trap_x, trap_y, trap_r;
    float gate[4];          /* x0, y0, x1, y1 */
    float trap_path_half_width;
    float *barrier;         /* n_barrier (x, y) pairs */
    uint32_t n_barrier;
    float barrier_depth;
} sim_course_t;

typedef struct sim_world_index sim_world_index_t;   /* private shape lookup */

typedef struct {
    sim_biome_t biome;
    uint64_t seed;
    float *height;          /* SIM_WORLD_VERTS^2 samples, row j at y = -HALF + j */
    uint8_t *diag;          /* SIM_WORLD_CELLS^2: 0 splits SW-NE, 1 splits NW-SE */
    uint8_t *tri_mat;       /* 2 per cell (see sim_world_tri_index), sim_material_t, under any ribbon */
    sim_obstacle_t *obstacles;
    uint32_t n_obstacles;
    sim_shape_t *shapes;
    uint32_t n_shapes;
    sim_path_t *paths;
    uint32_t n_paths;
    sim_course_t courses[SIM_COURSE_MAX];
    uint32_t n_courses;
    sim_lighting_t light;
    sim_look_t look;
    sim_world_index_t *index;
} sim_world_t;

/* Generates the world of (biome, seed) into *w (any previous content is
 * ignored, not freed).  LRV_ERR_ARG on NULL or a biome out of range; on any
 * error *w is left freed and zeroed. */
lrv_status_t sim_world_generate(sim_world_t *w, sim_biome_t biome, uint64_t seed);
/* Frees everything w holds and zeroes it; NULL and a zeroed world are fine. */
void sim_world_free(sim_world_t *w);

/* Terrain height (m) at (x, y): linear on the mesh triangle under the point,
 * so exact on the rendered terrain (path ribbons lie lift_m, 2-4 cm, above
 * it).  Points outside the world are clamped to its edge. */
float sim_world_height(const sim_world_t *w, float x, float y);
/* Unit upward normal of the mesh triangle under (x, y) (clamped likewise). */
void sim_world_normal(const sim_world_t *w, float x, float y, float n[3]);
/* Ground material seen at (x, y): the topmost path ribbon covering the
 * point, else the terrain triangle's (tri_mat).  Clamped likewise. */
sim_material_t sim_world_material_at(const sim_world_t *w, float x, float y);
/* 1 when (x, y) lies inside the height field, 0 otherwise. */
int sim_world_contains(const sim_world_t *w, float x, float y);
/* Index into tri_mat of the triangle under (x, y), clamped. */
uint32_t sim_world_tri_index(const sim_world_t *w, float x, float y);

/* Smallest horizontal distance (m) from a length x width rectangle centred
 * at (x, y), heading yaw, to the footprint of any collision shape whose
 * bottom is below the ground there plus SIM_ROBOT_HEIGHT_M; 0 when they
 * overlap; search_m (> 0) caps the search (returns search_m when nothing is
 * closer).  *nearest_id gets the object id of the nearest shape (0 none);
 * nearest_id may be NULL. */
float sim_world_clearance(const sim_world_t *w, float x, float y, float yaw, float length, float width,
                          float search_m, uint16_t *nearest_id);

/* The obstacle with object id id, or NULL. */
const sim_obstacle_t *sim_world_obstacle(const sim_world_t *w, uint16_t id);

/* Builds the renderable scene of w into *s (any previous content ignored):
 * the terrain mesh first (SIM_WORLD_VERTS^2 grid vertices, row-major like
 * height[], then a coarse skirt reaching SIM_SCENE_SKIRT_M so that the
 * horizon is ground, not void), one batch per terrain material and class
 * (its triangles 16x16-cell tile by tile, for the renderer's culling), then
 * one batch per obstacle part; all textures and the lighting.  Batch
 * object_id 0 is the terrain.  LRV_ERR_ARG on NULL; on error *s is freed. */
#define SIM_SCENE_SKIRT_M 2000.0f
lrv_status_t sim_world_build_scene(const sim_world_t *w, sim_scene_t *s);

#endif
