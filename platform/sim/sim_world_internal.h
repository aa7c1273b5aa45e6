/* sim_world_internal.h - what the world generator's files share (host only,
 * private to platform/sim/sim_world*.c and sim_course*.c).
 *
 * Generation runs in stages over one sim_gen_t: terrain, course layout,
 * paths, grading, structures, scatter, pads, materials, settling.  Keep-outs
 * are capsule sets (segments with a radius; a circle is a zero-length
 * segment) bucketed on an 8 m grid for fast clearance tests.
 */
#ifndef SIM_WORLD_INTERNAL_H
#define SIM_WORLD_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_noise.h"
#include "sim/sim_world.h"

#define SIM_PI 3.14159265358979323846

/* Route corridor: no collision shape comes closer than this to a route
 * polyline (robot half diagonal 0.61 m + clearance 1.0 m + margin). */
#define SIM_ROUTE_CORRIDOR_M 2.0f

/* Capsule-set bucket grid: covers the world plus a margin. */
#define CAPS_BUCKET_M 8.0f
#define CAPS_PAD_M    12.0f     /* largest query radius a set answers exactly */
#define CAPS_NB       44        /* buckets per side: (320 + 2 * 16) / 8 */
#define CAPS_ORIGIN_M (-176.0f)

typedef struct {
    float x0, y0, x1, y1, r;
    uint32_t tag;           /* caller's label (path index) */
} caps_t;

typedef struct {
    caps_t *c;
    uint32_t n, cap;
    int32_t head[CAPS_NB * CAPS_NB];
    uint32_t *link_item;
    int32_t *link_next;
    uint32_t n_link, cap_link;
    uint32_t tag;
} capset_t;

void capset_init(capset_t *s);
void capset_free(capset_t *s);
lrv_status_t capset_add(capset_t *s, float x0, float y0, float x1, float y1, float r);
lrv_status_t capset_add_polyline(capset_t *s, const float *xy, uint32_t n, float r);
/* Smallest (distance to segment - segment radius) over the set near (x, y),
 * capped at CAPS_PAD_M; CAPS_PAD_M when nothing is near. */
float capset_gap(const capset_t *s, float x, float y);
/* Like capset_gap, and the tag of the capsule that gives it (UINT32_MAX none). */
float capset_nearest(const capset_t *s, float x, float y, uint32_t *tag);
/* Sets the tag of capsules added from now on. */
void capset_set_tag(capset_t *s, uint32_t tag);
/* 1 when a disc (x, y, r) keeps at least gap from every capsule. */
int capset_clear(const capset_t *s, float x, float y, float r, float gap);

/* Distance from (px, py) to segment (ax, ay)-(bx, by). */
float seg_dist(float px, float py, float ax, float ay, float bx, float by);

/* ---- polylines ---------------------------------------------------------- */

/* Catmull-Rom through n control points (x, y pairs), resampled every step
 * metres along its length; the first and last points are the first and last
 * control points exactly.  *out is allocated. */
lrv_status_t poly_spline(const float *ctrl, uint32_t n, float step, float **out, uint32_t *n_out);
float poly_length(const float *xy, uint32_t n);
/* Smallest distance from (x, y) to the polyline. */
float poly_dist(const float *xy, uint32_t n, float x, float y);
/* Point at arc length s (clamped) and the unit tangent there. */
void poly_at(const float *xy, uint32_t n, float s, float p[2], float t[2]);

/* ---- lane frame: course-local (u along the course, v across) to world ---- */
typedef struct {
    float c, s;             /* rotation of the layout */
    float mirror;           /* +1 or -1 applied to v */
    float v0;               /* lane centre offset across the layout */
} lane_t;

void lane_to_world(const lane_t *l, float u, float v, float *x, float *y);
/* Converts n (u, v) pairs in place to world (x, y). */
void lane_poly_to_world(const lane_t *l, float *uv, uint32_t n);

/* ---- structures laid out by the courses, placed by sim_world_place.c ---- */
typedef enum { FEAT_HEDGE = 1, FEAT_ZONE, FEAT_BARRIER, FEAT_LINING } feat_type_t;

typedef struct {
    uint8_t type;           /* feat_type_t */
    float *xy;              /* polyline (hedge, barrier, lining) or polygon (zone), world */
    uint32_t n;
    float side;             /* hedge/lining: +1 obstacles grow to the left of the polyline, -1 right */
    float depth;            /* barrier: band depth, m; zone: density multiplier; lining: fill share */
    float offset;           /* lining: distance of the obstacle edge from the polyline, m */
} feat_t;

#define GEN_MAX_FEATS 64

/* Generation context. */
typedef struct {
    sim_world_t *w;
    const sim_biome_params_t *bp;
    capset_t corridor;      /* routes: inviolable */
    capset_t open;          /* paths, roads, clearings: nothing grows on them */
    capset_t placed;        /* footprints placed so far (bounding circles/capsules) */
    feat_t feats[GEN_MAX_FEATS];
    uint32_t n_feats;
    uint32_t cap_obstacles, cap_shapes, cap_paths;
    float *tree_near;       /* SIM_WORLD_CELLS^2, 0..1 canopy proximity (materials) */
} sim_gen_t;

/* Stages. */
lrv_status_t gen_terrain_heights(sim_gen_t *g);
lrv_status_t gen_courses(sim_gen_t *g);
lrv_status_t gen_extra_paths(sim_gen_t *g);
void gen_terrain_grade(sim_gen_t *g);
lrv_status_t gen_place_structures(sim_gen_t *g);
lrv_status_t gen_place_builtup(sim_gen_t *g);
lrv_status_t gen_place_scatter(sim_gen_t *g);
void gen_terrain_pads(sim_gen_t *g);
lrv_status_t gen_terrain_materials(sim_gen_t *g);
void gen_settle(sim_gen_t *g);
void gen_tree_near(sim_gen_t *g);
void gen_lighting(sim_gen_t *g);

/* Analytic terrain (before grading): used for the height field and, far
 * from the world, for the scene's skirt. */
double terrain_base_height(const sim_world_t *w, double x, double y);

/* Growable arrays of the world. */
lrv_status_t gen_add_path(sim_gen_t *g, float *xy, uint32_t n, float half_width, uint8_t material,
                          uint8_t on_course);
/* Appends an obstacle (id assigned) and returns it, or NULL when full. */
sim_obstacle_t *gen_add_obstacle(sim_gen_t *g, uint8_t kind, uint8_t material, float x, float y, float yaw);
/* Appends a shape to the last obstacle. */
lrv_status_t gen_add_shape(sim_gen_t *g, uint8_t kind, float cx, float cy, float hx, float hy, float yaw);
lrv_status_t gen_add_feat(sim_gen_t *g, uint8_t type, const float *xy, uint32_t n, float side, float depth,
                          float offset);

/* Places one obstacle of kind with main size (radius; tree height) at (x, y)
 * if its footprint is clear of the corridor, of open ground (gap open_gap)
 * and of obstacles placed so far (gap placed_gap).  Returns 1 when placed. */
int gen_try_place(sim_gen_t *g, sim_rng_t *r, uint8_t kind, float x, float y, float size, float open_gap,
                  float placed_gap);
/* Places one rock of the given radius and height above the ground at (x, y),
 * yaw (its long axis), when clear of the corridor (members of one structure
 * may overlap: no spacing test).  Returns 1 when placed. */
int gen_place_rock(sim_gen_t *g, float x, float y, float yaw, float radius, float height);

/* Tree geometry shared by placement and meshing: canopy blobs of a tree. */
#define TREE_MAX_BLOBS 6
typedef struct {
    int n;
    float c[TREE_MAX_BLOBS][3];     /* blob centres relative to the base, m */
    float r[TREE_MAX_BLOBS][3];     /* semi-axes, m */
} tree_blobs_t;
void tree_canopy(const sim_obstacle_t *o, tree_blobs_t *b);

/* Shape-lookup index (sim_world.c). */
lrv_status_t world_index_build(sim_world_t *w);
void world_index_free(sim_world_t *w);

/* Geometry of the clearance query (sim_world_geom.c): distance between an
 * oriented rectangle and a shape's footprint, 0 on overlap. */
float rect_shape_dist(float x, float y, float yaw, float hl, float hw, const sim_shape_t *s);

/* Ribbon edge of path k at (x, y): distance from the centreline to the
 * edge on side (+1 left, -1 right), half width plus up to 0.2 m of noise. */
float path_edge(const sim_world_t *w, uint32_t k, float x, float y, float side);

/* Grid helpers. */
static inline uint32_t vidx(int i, int j) { return (uint32_t)j * SIM_WORLD_VERTS + (uint32_t)i; }
static inline uint32_t cidx(int i, int j) { return (uint32_t)j * SIM_WORLD_CELLS + (uint32_t)i; }
static inline float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
static inline double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }
static inline float smoothstepf(float a, float b, float x)
{
    float t = clampf((x - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

#endif
