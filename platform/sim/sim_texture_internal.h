/* sim_texture_internal.h - canvas and drawing primitives shared by the
 * texture generators (private to platform/sim/sim_texture*.c).
 *
 * A canvas is float sRGB plus coverage alpha, n x n, pixel (x, y) at row y.
 * Primitives wrap in x always and in y when wrap_y is set, so every texture
 * drawn with them repeats seamlessly.  Pixel units throughout.
 */
#ifndef SIM_TEXTURE_INTERNAL_H
#define SIM_TEXTURE_INTERNAL_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_biome.h"
#include "sim/sim_noise.h"
#include "sim/sim_texture.h"

typedef struct {
    int n;
    int wrap_y;
    float *rgb;
    float *a;
} canvas_t;

typedef struct {
    const sim_biome_params_t *bp;
    sim_biome_t biome;
    const sim_look_t *look;
    sim_material_t m;
    float c0[3], c1[3];     /* the biome's two tones of this material */
    sim_rng_t r;
    uint32_t salt;
} tex_ctx_t;

lrv_status_t canvas_init(canvas_t *c, int n, int wrap_y);
void canvas_free(canvas_t *c);
void canvas_fill(canvas_t *c, const float rgb[3], float alpha);
void canvas_put(canvas_t *c, int x, int y, const float rgb[3], float k);
void canvas_line(canvas_t *c, float x0, float y0, float x1, float y1, float w0, float w1, const float rgb0[3],
                 const float rgb1[3], float opacity);
void canvas_ellipse(canvas_t *c, float cx, float cy, float rx, float ry, float ang, const float rgb[3], float opacity,
                    float shade, float rib);
void canvas_tone(canvas_t *c, int period, int octaves, float amp, uint32_t salt);
void canvas_emboss(canvas_t *c, int period, int octaves, float amp, uint32_t salt);
void canvas_grain(canvas_t *c, float amp, uint32_t salt);
void mix3(const float a[3], const float b[3], float t, float out[3]);
void scale3(const float a[3], float s, float out[3]);

static inline float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
static inline float smoothf(float a, float b, float v)
{
    float t = clampf((v - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

/* Generators (sim_texture_ground.c, sim_texture_object.c). */
void tex_grass(canvas_t *c, tex_ctx_t *x);
void tex_dirt(canvas_t *c, tex_ctx_t *x);
void tex_gravel(canvas_t *c, tex_ctx_t *x);
void tex_pavement(canvas_t *c, tex_ctx_t *x);
void tex_leaf_litter(canvas_t *c, tex_ctx_t *x);
void tex_mud(canvas_t *c, tex_ctx_t *x);
void tex_bark(canvas_t *c, tex_ctx_t *x, int log);
void tex_foliage(canvas_t *c, tex_ctx_t *x);
void tex_scrub(canvas_t *c, tex_ctx_t *x);
void tex_tall_grass(canvas_t *c, tex_ctx_t *x);
void tex_rock(canvas_t *c, tex_ctx_t *x);
void tex_brick(canvas_t *c, tex_ctx_t *x);
void tex_car_paint(canvas_t *c, tex_ctx_t *x);
void tex_fence_wood(canvas_t *c, tex_ctx_t *x);
void tex_glass(canvas_t *c, tex_ctx_t *x);

#endif
