/* sim_render_internal.h - pieces shared by sim_render*.c (not public).
 *
 * sim_render_math.c  camera and sun matrices (computed in double, handed to
 *                    GL as column-major float[16]) and the culling planes.
 * sim_render_gl.c    GL error translation, the GLSL programs, render targets
 *                    and textures.
 */
#ifndef SIM_RENDER_INTERNAL_H
#define SIM_RENDER_INTERNAL_H

#include <stdint.h>

#include "sim/sim_render.h"

#define SIM_RENDER_MAGIC 0x52454e44u   /* "REND" */
#define SR_GLOW          0.3           /* sky brightening towards the sun, S(d) in sim_render.h */
#define SR_MAX_ANISO     16            /* most anisotropic probes per pixel */

/* ---- math (sim_render_math.c) ------------------------------------------------ */

/* Clip-space projection of the pinhole model with pixel (0,0) the centre of
 * the top-left pixel.  Rendering is "upside down": GL window row j is image
 * row v = j, so glReadPixels returns the top row first.  For a camera-frame
 * point (X, Y, Z), Z > 0:  x_ndc = (2 (fx X/Z + cx) + 1) / W - 1,
 * y_ndc = (2 (fy Y/Z + cy) + 1) / H - 1, z_ndc from near..far as usual. */
void sr_proj_matrix(const lrv_cam_calib_t *c, double near_m, double far_m, float out[16]);

/* World -> camera: [R^T | -R^T t]. */
void sr_view_matrix(const double R[9], const double t[3], float out[16]);

/* Orthonormal sun frame: fwd = -sun (the light's viewing direction), right
 * and up across it.  sun need not be unit length; it must be non-zero. */
void sr_sun_frame(const float sun[3], double right[3], double up[3], double fwd[3]);

typedef struct {
    float ndc[16];            /* world -> shadow pass clip space */
    float tex[16];            /* world -> shadow map [0,1]^3 */
    int64_t ix, iy;           /* snapped centre in texels: the cache key */
    double right[3], up[3];   /* the sun frame across the sun */
    double cr, cu, half_m;    /* map centre along right and up, half side, m */
    double texel_m;           /* shadow map texel, m */
    double depth_per_m;       /* shadow map depth units per metre along the sun */
} sr_light_t;

/* The shadow map's light box for a camera at cam_pos: a square of side
 * 2 half_m across the sun, centred on the camera position snapped to a grid
 * of snap_m (a whole number of texels) in the sun's frame, so that the map
 * is a function of the world and that grid cell only: every view from the
 * same cell (both cameras of a pair, both eyes, both resolutions) shares
 * it, and the camera is never more than 0.71 snap_m off its centre.  Depth
 * spans the scene's bounding box along the sun. */
void sr_light_box(const float sun[3], const double cam_pos[3], double half_m, double snap_m, int size,
                  const double bb_min[3], const double bb_max[3], sr_light_t *out);

/* Half-spaces n.p >= d (n unit, world frame) that bound what a pass draws. */
typedef struct {
    double n[6][3], d[6];
    int count;
} sr_planes_t;

/* The view frustum: the image's outer pixel edges, near and far. */
void sr_view_planes(const sim_view_t *v, sr_planes_t *out);
/* The shadow map's square across the sun (its depth is clamped, not cut). */
void sr_light_planes(const sr_light_t *lb, sr_planes_t *out);
/* 1 if the box [lo, hi] lies entirely outside one of the half-spaces by
 * more than margin_m, so that nothing in it can be drawn. */
int sr_box_outside(const sr_planes_t *pl, const float lo[3], const float hi[3], double margin_m);

/* sRGB 0..1 -> linear. */
double sr_srgb_to_linear(double c);

/* ---- GL (sim_render_gl.c) ---------------------------------------------------- */

/* Records and prints a failure; returns st. */
lrv_status_t sr_fail(sim_renderer_t *r, lrv_status_t st, const char *what, const char *detail);
/* LRV_OK if GL has no pending error, else the translated status (pending
 * errors drained). */
lrv_status_t sr_gl_check(sim_renderer_t *r, const char *what);
/* Compiles and links the programs and looks up their uniforms. */
lrv_status_t sr_build_programs(sim_renderer_t *r);
/* Colour, ground-truth and shadow framebuffers for the configured sizes. */
lrv_status_t sr_make_targets(sim_renderer_t *r);
/* Mipmapped sRGB texture from RGBA8 (w, h powers of two); *name set on success. */
lrv_status_t sr_make_texture(sim_renderer_t *r, const uint8_t *rgba, int w, int h, unsigned *name);
/* Deletes every GL object the renderer holds (context current). */
void sr_delete_gl(sim_renderer_t *r);
/* Deletes the scene's buffers and textures (context current). */
void sr_delete_scene_gl(sim_renderer_t *r);

#endif
