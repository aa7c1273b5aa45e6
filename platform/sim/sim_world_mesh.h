/* sim_world_mesh.h - the mesh builder behind sim_world_build_scene and the
 * obstacle meshes (private to platform/sim/sim_world*.c).
 *
 * Triangles are counter-clockwise seen from outside (GL's default front
 * face); alpha-tested cards are emitted twice, once per side, so nothing
 * depends on the renderer's culling.  Texture coordinates are world-scaled
 * (metres / sim_texture_metres()) except where a texture is a layout mapped
 * once (car paint over a body's height, glass per pane, card heights).
 */
#ifndef SIM_WORLD_MESH_H
#define SIM_WORLD_MESH_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_scene.h"
#include "sim/sim_world.h"

typedef struct {
    sim_vertex_t *v;
    uint32_t nv, cap_v;
    uint32_t *idx;
    uint32_t ni, cap_i;
    sim_batch_t *b;
    uint32_t nb, cap_b;
    int open;               /* a batch is being filled */
    lrv_status_t err;       /* first allocation failure */
} mb_t;

/* Unit icosphere of subdivision level 1 or 2 (shared vertices). */
typedef struct {
    float (*v)[3];
    uint32_t nv;
    uint32_t (*f)[3];
    uint32_t nf;
} ico_t;

lrv_status_t ico_build(ico_t *s, int level);
void ico_free(ico_t *s);

void mb_init(mb_t *m);
void mb_release(mb_t *m);
uint32_t mb_vert(mb_t *m, const float p[3], const float n[3], float u, float v);
void mb_tri(mb_t *m, uint32_t a, uint32_t b, uint32_t c);
void mb_begin(mb_t *m, uint16_t object_id, uint8_t material, uint8_t cls, uint8_t shadow, uint8_t alpha);
void mb_end(mb_t *m);

/* Meshes of one obstacle (sim_world_mesh.c). */
typedef struct {
    const ico_t *ico1, *ico2;
} mesh_ctx_t;

void mesh_obstacle(mb_t *m, const mesh_ctx_t *mc, const sim_world_t *w, const sim_obstacle_t *o);

#endif
