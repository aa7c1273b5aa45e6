/* sim_render.h - the simulator's renderer: a scene seen by a pinhole camera,
 * drawn off-screen with OSMesa (llvmpipe, GL 3.3 core profile), read back as
 * the camera image and its ground-truth layers (host only).
 *
 * Passes of one view.
 *   1. Shadow map (rgb wanted, some batch casts_shadow, map stale): depth
 *      of the casters seen orthographically from the sun.
 *   2. Visibility: depth and the four ground-truth layers.  Always runs; if
 *      no ground truth is asked for it is just the colour pass's depth
 *      pre-pass and nothing of it is read back.
 *   3. Colour (rgb wanted): depth test EQUAL against pass 2, so every pixel
 *      is shaded once and shows exactly the surface of the ground truth;
 *      then the sky wherever nothing was drawn.
 * Batches are drawn opaque ones first, then alpha-tested ones, each in scene
 * order; of two surfaces at exactly the same depth the later one wins.  An
 * alpha-tested batch has holes where its texture alpha (trilinear lookup)
 * is < 0.5, in the shadow map and in pass 2, and so in every layer.
 * Chunks of up to 4096 triangles whose bounds lie outside a pass (frustum,
 * shadow square) are skipped; that changes no pixel.
 *
 * Image model.  rgb = encode(exposure * L), encode the sRGB curve after a
 * clamp to [0,1], rounded to 8 bits.  A surface with texture albedo A, unit
 * normal n turned towards the camera, sun direction s at distance dist:
 *     L = mix(A * (ambient + sun * max(n.s, 0) * shadow), H, 1 - exp(-dist / haze_m))
 * (haze_m <= 0: no haze).  Textures are sRGB-encoded, decoded by the sampler,
 * trilinear mipmapped and anisotropically filtered in the shader
 * (max_anisotropy trilinear probes along the pixel footprint's major axis:
 * llvmpipe's own anisotropic filter costs about 1000x a trilinear lookup).
 * A texture with holes (any alpha < 255: the alpha-tested cards) gets
 * coverage-preserving mipmaps instead of box-filtered ones: each level's
 * alpha is scaled, row by row, so that the share of the card the 0.5 test
 * keeps stays that of level 0, and its colour is the alpha-weighted mean,
 * so thin blades and twigs do not fade out with distance.
 * An untextured material (textures[m].rgba NULL) has albedo 0.5 grey.
 * shadow in [0,1]: 3x3 bilinear PCF taps of a map covering a square of side
 * 2 shadow_half_m across the sun, centred on the camera position snapped to
 * a shadow_snap_m grid; it reaches at least shadow_half_m - 0.71
 * shadow_snap_m (94 m by default) around the camera, surfaces beyond are
 * lit.  The map depends only on the scene and the grid cell, so all views
 * of a time step (both cameras, both eyes, both resolutions) share one and
 * it is redrawn only when the camera enters another cell.  H is the sky on
 * the horizon under the pixel's direction.  Where no surface is seen, the
 * sky in direction d:
 *     S(d) = mix(horizon, zenith, sqrt(max(d.z, 0))) * (1 + 0.3 * max(d.s, 0)^8)
 * (horizon and zenith decoded from sRGB; below the horizon d.z is taken as
 * 0, so the sky there equals the haze colour and the horizon is seamless).
 * Texture coordinates: uv (0,0) is the first texel of rgba; u runs along a
 * row, v down the rows; both repeat.
 *
 * Ground truth: depth_m = camera-frame Z of the visible surface
 * (interpolated into a float attachment, not read from the depth buffer),
 * object_id, material and cls of its batch; a pixel that sees no surface
 * within [near_m, far_m] is sky: depth 0, object_id 0, SIM_MAT_NONE,
 * SIM_CLASS_SKY.
 *
 * Camera.  lrv_cam_calib_t intrinsics only (width, height, fx, fy, cx, cy;
 * baseline and body mounting are the caller's business: a stereo pair is
 * two views).  Pixel (0,0) is the centre of the top-left pixel:
 * u = fx * X / Z + cx, v = fy * Y / Z + cy in the camera frame (x right,
 * y down, z forward).  The pose is camera to world, row-major:
 * p_world = R_world_cam * p_cam + t_world_cam.  All layers are row-major, top
 * row first, width * height elements (rgb: 3 bytes per pixel, R G B).
 *
 * Ownership.  sim_renderer_t is caller-owned and opaque: only these functions
 * touch its fields.  sim_render_init creates the OSMesa context, compiles the
 * shaders and allocates the render targets for the largest view (Mesa's
 * heap, plus a 64-byte buffer of ours); sim_render_upload copies a scene's
 * vertices, indices and textures to GL and keeps its own batch table and
 * chunk list (malloc), so the scene may be freed at once; a second upload
 * replaces the first.  sim_render_view allocates nothing of its own (Mesa
 * may, internally) and writes only the layers asked for, into the caller's
 * buffers.  sim_render_shutdown releases everything and may be called after
 * a failed init or twice.  Every call makes the renderer's context current
 * on the calling thread; use one renderer from one thread at a time.
 *
 * Errors.  LRV_ERR_ARG for NULL or invalid arguments, LRV_ERR_SIZE for a view
 * outside 1..max or an allocation refused, LRV_ERR_RANGE for a scene whose
 * indices or batches are out of range, LRV_ERR_STATE for a call out of order
 * (no init, no scene) or an unexpected GL error, LRV_ERR_IO when the GL
 * platform refuses (no context, shader compile or link failure, incomplete
 * framebuffer).  Each failure also prints one line on stderr and leaves the
 * same text in sim_render_last_error().
 *
 * Determinism.  Nothing depends on time, threads or the order of earlier
 * views: the same scene and view give byte-identical layers on every run
 * with the same Mesa build and CPU (llvmpipe's generated code depends on the
 * host's SIMD width, so another CPU may differ in the last bit).
 */
#ifndef SIM_RENDER_H
#define SIM_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"
#include "log/lrv_log.h"
#include "sim/sim_scene.h"

/* Renderer configuration; SIM_RENDER_CFG_DEFAULT suits the LAGR rig. */
typedef struct {
    int max_width, max_height;  /* largest view, pixels */
    int shadow_size;            /* shadow map texels per side, 256..8192 */
    float shadow_half_m;        /* half side of the square the shadow map covers, m */
    float shadow_snap_m;        /* its centre: the camera position snapped to this grid, m */
    int max_anisotropy;         /* anisotropic texture probes per pixel, 1 (off)..16; each
                                   costs ~5 ms CPU per 512x384 frame with llvmpipe */
} sim_render_cfg_t;

#define SIM_RENDER_CFG_DEFAULT { 512, 384, 2048, 100.0f, 8.0f, 4 }

/* One camera view.  R row-major, p_world = R p_cam + t.  exposure multiplies
 * linear radiance; near_m/far_m bound what is drawn (beyond far is sky). */
typedef struct {
    lrv_cam_calib_t cal;
    double R_world_cam[9];
    double t_world_cam[3];
    float exposure;
    float near_m, far_m;
} sim_view_t;

/* Caller-owned output layers, each cal.width * cal.height elements (rgb 3
 * bytes each).  NULL skips a layer: with rgb NULL the shadow and colour
 * passes do not run, with the four ground-truth pointers NULL nothing of the
 * visibility pass is read back, with all five NULL nothing is done. */
typedef struct {
    uint8_t *rgb;
    float *depth_m;
    uint16_t *object_id;
    uint8_t *material;
    uint8_t *cls;
} sim_frame_t;

/* Uniform locations of one GL program (-1: not used by it). */
typedef struct {
    unsigned prog;
    int view, proj, light, tex, shadow, shadow_on, cam;
    int sun_dir, sun_rgb, ambient, zenith, horizon, inv_haze, exposure;
    int texel_m, depth_per_m, texel_uv, id, mat, cls, R, intr;
} sim_render_prog_t;

/* A run of at most 4096 triangles of one batch, at most 24 m across, with
 * its bounds: the unit of culling (private). */
typedef struct {
    uint32_t batch, first, count;       /* batch index; indices [first, first + count) */
    float lo[3], hi[3];                 /* bounds of its vertices, world */
} sim_render_item_t;

/* Contents are private to sim_render*.c. */
typedef struct {
    uint32_t magic;                     /* SIM_RENDER_MAGIC once initialised */
    void *ctx;                          /* OSMesaContext */
    uint8_t *ctx_buf;                   /* the context's (unused) 4x4 default framebuffer */
    sim_render_cfg_t cfg;
    sim_render_prog_t p_gt[2], p_shadow[2], p_color, p_sky;   /* [alpha_test] */
    unsigned vs_scene;                  /* shared by colour and GT: same rasterisation */
    unsigned vao, vao_empty, vbo, ibo;
    unsigned tex[SIM_MAT_COUNT];        /* 0: untextured, tex_grey is bound */
    unsigned tex_grey;
    unsigned fbo_color, rb_color, rb_depth;
    unsigned fbo_gt, rb_gt_depth, rb_gt_id, rb_gt_mat, rb_gt_cls;
    unsigned fbo_shadow, tex_shadow;
    /* the scene */
    int have_scene;
    uint32_t scene_serial;              /* bumped by every upload */
    sim_batch_t *batches;               /* copy of the scene's batch table */
    uint32_t n_batches;
    sim_render_item_t *items;           /* the batches cut into chunks, in batch order */
    uint32_t n_items;
    int any_caster;
    double bb_min[3], bb_max[3];        /* vertex bounds, world */
    sim_lighting_t light;
    /* shadow map cache: the map is redrawn only when these change */
    int shadow_valid;
    uint32_t shadow_serial;
    int64_t shadow_ix, shadow_iy;
    char msg[192];                      /* last error, "" if none */
} sim_renderer_t;

/* Creates the context, programs and render targets for views up to
 * max_width x max_height (1..8192), the rest of SIM_RENDER_CFG_DEFAULT. */
lrv_status_t sim_render_init(sim_renderer_t *r, int max_width, int max_height);
lrv_status_t sim_render_init_cfg(sim_renderer_t *r, const sim_render_cfg_t *cfg);

/* Validates the scene (indices < n_vertices; batches inside the index array,
 * first and count multiples of 3; materials < SIM_MAT_COUNT; power-of-two
 * textures; finite vertices and lighting, a non-zero sun direction) and
 * copies it to GL.  On any error the renderer is left with no scene. */
lrv_status_t sim_render_upload(sim_renderer_t *r, const sim_scene_t *scene);

/* Renders view v of the uploaded scene into the layers of *out. */
lrv_status_t sim_render_view(sim_renderer_t *r, const sim_view_t *v, sim_frame_t *out);

void sim_render_shutdown(sim_renderer_t *r);

/* Text of the most recent failure of this renderer, "" if none.  Never NULL. */
const char *sim_render_last_error(const sim_renderer_t *r);

#endif
