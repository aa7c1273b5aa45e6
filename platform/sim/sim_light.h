/* sim_light.h - lighting presets: the same world under another light (host
 * only).
 *
 * A preset is a transform of a world's own lighting (sim_world_t.light, drawn
 * from its biome and seed by the world generator) applied after generation,
 * so the terrain, materials, obstacles and courses stay exactly the same and
 * only the light changes.  sim_run applies it before the scene is uploaded
 * (sim_run_cfg_t.light); a log recorded under a preset says so in its
 * description and its "world" annotation ("light dusk").
 *
 *   noon      the world's own lighting, unchanged (the default: bit for bit
 *             what a world has with no preset; exposure gain exactly 1).
 *   dusk      low sun: elevation SIM_LIGHT_DUSK_EL_DEG, the world's own sun
 *             azimuth, warm orange (colour SIM_LIGHT_DUSK_SUN_TINT at the
 *             luminance of the world's sun x SIM_LIGHT_DUSK_SUN_SCALE); dimmer,
 *             slightly purple ambient (x SIM_LIGHT_DUSK_AMBIENT_SCALE, tinted);
 *             an orange horizon under a dusky blue zenith; haze at
 *             SIM_LIGHT_DUSK_HAZE_SCALE of the world's distance (more haze).
 *             With a sun this low shadows are 1 / tan(9 deg) = 6.3 times as long
 *             as their casters are high.  The renderer's shadow lookup (its
 *             slope-scaled bias, 0.0977 m x (0.5 + 2 tan 81 deg) = 1.28 m
 *             along the sun at the default shadow map) lets light in where
 *             the caster's sun-side surface is nearer than that: a thin
 *             caster's shadow (a trunk, a post) starts up to about 1 m from
 *             its foot.
 *   overcast  no direct sun (sun colour 0: no shadows, no shading by the sun
 *             direction); a flat, slightly cool ambient carrying
 *             SIM_LIGHT_OVERCAST_AMBIENT_SHARE of the irradiance the world's
 *             light puts on sunlit level ground; a grey sky; haze at
 *             SIM_LIGHT_OVERCAST_HAZE_SCALE of the world's distance.  The sun
 *             direction is set straight up, so the renderer's sky glow
 *             brightens the zenith, not a spot.
 *
 * Exposure.  A camera's auto-exposure follows such a change of light.  The
 * preset gives the gain it settles to (sim_light_apply's *exposure_gain; sim_run
 * multiplies its slowly wandering exposure by it, and the log records the
 * product): the ratio of the irradiance on sunlit level ground,
 *     E = lum(ambient) + lum(sun) * max(sun_z, 0)   (lum: Rec. 709 weights),
 * world over preset, times the level the exposure aims the new light's ground
 * at (SIM_LIGHT_*_AE_TARGET: dusk pictures stay darker), clamped to
 * [SIM_LIGHT_GAIN_MIN, SIM_LIGHT_GAIN_MAX].  The sky colours of a preset are
 * its look after that gain: they are stored divided by it (in linear light),
 * so the sky and the haze show the preset's colours, not a blown-out sky.
 *
 * Everything is double arithmetic and libm on the host; the same input gives
 * the same output on every run.
 */
#ifndef SIM_LIGHT_H
#define SIM_LIGHT_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_scene.h"

typedef enum {
    SIM_LIGHT_NOON = 0,
    SIM_LIGHT_DUSK,
    SIM_LIGHT_OVERCAST,
    SIM_LIGHT_COUNT
} sim_light_preset_t;

/* The presets' parameters (see above). */
#define SIM_LIGHT_DUSK_EL_DEG            9.0
#define SIM_LIGHT_DUSK_SUN_TINT          { 1.00, 0.56, 0.28 }
#define SIM_LIGHT_DUSK_SUN_SCALE         1.0
#define SIM_LIGHT_DUSK_AMBIENT_SCALE     0.40
#define SIM_LIGHT_DUSK_AMBIENT_TINT      { 1.10, 0.95, 0.95 }
#define SIM_LIGHT_DUSK_ZENITH            { 0.30, 0.34, 0.56 }   /* sRGB, as seen */
#define SIM_LIGHT_DUSK_HORIZON           { 1.00, 0.68, 0.42 }
#define SIM_LIGHT_DUSK_SKY_MIX           0.8                    /* share of the preset's sky vs the world's */
#define SIM_LIGHT_DUSK_HAZE_SCALE        0.45
#define SIM_LIGHT_DUSK_AE_TARGET         0.70
#define SIM_LIGHT_OVERCAST_AMBIENT_SHARE 0.55
#define SIM_LIGHT_OVERCAST_AMBIENT_TINT  { 0.96, 1.00, 1.06 }
#define SIM_LIGHT_OVERCAST_ZENITH        { 0.74, 0.76, 0.79 }
#define SIM_LIGHT_OVERCAST_HORIZON       { 0.84, 0.85, 0.87 }
#define SIM_LIGHT_OVERCAST_SKY_MIX       0.85
#define SIM_LIGHT_OVERCAST_HAZE_SCALE    0.6
#define SIM_LIGHT_OVERCAST_AE_TARGET     0.90
#define SIM_LIGHT_GAIN_MIN               0.25
#define SIM_LIGHT_GAIN_MAX               4.0

/* Number of presets (SIM_LIGHT_COUNT); presets are 0 .. count-1. */
uint32_t sim_light_count(void);
/* Command-line name ("dusk"); NULL when p is not a preset. */
const char *sim_light_name(sim_light_preset_t p);
/* One-line description; NULL when p is not a preset. */
const char *sim_light_description(sim_light_preset_t p);
/* Looks a preset up by its command-line name.  LRV_ERR_ARG on NULL,
 * LRV_ERR_NOT_FOUND on an unknown name (*out untouched). */
lrv_status_t sim_light_from_name(const char *name, sim_light_preset_t *out);
/* The irradiance of sunlit level ground under l, luminance:
 * lum(ambient) + lum(sun) * max(sun_dir z, 0) (sun_dir taken as unit). */
double sim_light_ground_irradiance(const sim_lighting_t *l);
/* *out = preset p applied to the world lighting *base (out may be base);
 * *exposure_gain (may be NULL) = the auto-exposure gain it settles to.
 * LRV_ERR_ARG on NULL base/out, LRV_ERR_RANGE when p is not a preset or
 * (not noon) base puts no light on level ground; *out and the gain are
 * untouched on error.  noon copies *base exactly, gain 1. */
lrv_status_t sim_light_apply(sim_light_preset_t p, const sim_lighting_t *base, sim_lighting_t *out,
                             float *exposure_gain);

#endif
