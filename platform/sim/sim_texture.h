/* sim_texture.h - procedural RGBA8 textures of the simulator's materials
 * (host only).
 *
 * One texture per material, drawn from the biome's palette and a per-world
 * look (brightness, saturation and hue jitter) so that two worlds of one
 * biome differ a little and two biomes differ a lot.  Every texture is
 * seamless (it repeats), square, a power of two, and multi-scale: fBm tone
 * variation plus structure at the scale of blades, pebbles, cracks, leaves,
 * bricks or bark fissures.  Local contrast is kept near what photographs of
 * each surface show (sim_texture_contrast measures it; tests/test_sim_world.c
 * states the ranges), so stereo finds texture on the ground but not on sky,
 * car paint or the repetitive blades of tall grass.
 *
 * Layout: row-major, row 0 is v = 0 (the first row glTexImage2D uploads),
 * RGBA in that byte order, sRGB.  Alpha is 255 except on the alpha-tested
 * card materials (tall grass, scrub), where alpha < 128 is a hole.  For the
 * cards v = 0 is the foot of the card and v = 1 its top; tall grass repeats
 * in u (every metre), scrub is one shrub mapped once across its card.
 *
 * World scale: ground textures all cover SIM_GROUND_TEX_M metres per repeat
 * (so the terrain mesh shares one set of texture coordinates between
 * materials); other materials' repeat sizes are in sim_texture_metres().
 */
#ifndef SIM_TEXTURE_H
#define SIM_TEXTURE_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_biome.h"
#include "sim/sim_scene.h"

/* Metres of ground one repeat of a ground texture covers (512 px: 6.25 mm/px). */
#define SIM_GROUND_TEX_M 3.2f

/* Per-world colour variation, drawn once per world. */
typedef struct {
    float gain[SIM_MAT_COUNT];   /* brightness factor, about 0.88..1.12 */
    float sat[SIM_MAT_COUNT];    /* saturation factor, about 0.85..1.15 */
    float hue[SIM_MAT_COUNT];    /* hue rotation in the chroma plane, rad */
    float car_rgb[3];            /* this world's car paint, sRGB 0..1 */
    uint64_t seed;               /* texture detail seed */
} sim_look_t;

/* Draws a world's look from its biome and seed (deterministic). */
void sim_look_draw(sim_look_t *look, sim_biome_t biome, uint64_t seed);

/* Texture edge in pixels for material m (512 for ground, 256 otherwise);
 * 0 for SIM_MAT_NONE or out of range. */
uint16_t sim_texture_size(sim_material_t m);
/* Metres one repeat covers (u and v) for material m; tall grass gives the
 * repeat in u only; scrub's is nominal (it is mapped once per card). */
float sim_texture_metres(sim_material_t m);

/* Allocates t->rgba and draws material m.  LRV_ERR_ARG on NULL or a material
 * out of range or SIM_MAT_NONE.  The caller frees t->rgba (sim_scene_free
 * does for scene textures). */
lrv_status_t sim_texture_generate(sim_texture_t *t, sim_material_t m, sim_biome_t biome, const sim_look_t *look);

/* Contrast of a texture: the mean over patch x patch tiles of the standard
 * deviation of luma (Rec.601, 0..255) of the tile's opaque pixels; tiles
 * less than half opaque are skipped.  Also the mean luma of opaque pixels
 * and the opaque share.  LRV_ERR_ARG on NULL, patch < 2 or an empty texture. */
lrv_status_t sim_texture_contrast(const sim_texture_t *t, int patch, float *mean_std, float *mean_luma,
                                  float *opaque_share);
/* Mean sRGB colour (0..1) of the opaque pixels. */
lrv_status_t sim_texture_mean_rgb(const sim_texture_t *t, float rgb[3]);

#endif
