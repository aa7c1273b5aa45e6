/* sim_render.c - the renderer's public calls: context life, scene upload and
 * the per-view passes (shadow map, colour + sky, ground truth), each read
 * back straight into the caller's layers.  See sim_render.h for the model. */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include "sim/sim_render_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SR_MAX_SIDE   8192          /* largest view or shadow map side accepted */
#define SR_R_TOL      1e-5          /* |R^T R - I| accepted per element */
#define SR_CULL_MARGIN_M 0.05       /* a chunk is culled only this far outside */
#define SR_CHUNK_TRIS 4096u         /* triangles per culling chunk, at most */
#define SR_CHUNK_SPAN_M 24.0f       /* and its bounds' width and depth, at most */

/* ---- context ------------------------------------------------------------------ */

static lrv_status_t make_current(sim_renderer_t *r)
{
    OSMesaContext c = (OSMesaContext)r->ctx;
    if (OSMesaGetCurrentContext() == c)
        return LRV_OK;
    if (!OSMesaMakeCurrent(c, r->ctx_buf, GL_UNSIGNED_BYTE, 4, 4))
        return sr_fail(r, LRV_ERR_IO, "OSMesaMakeCurrent", "refused");
    return LRV_OK;
}

static lrv_status_t check_cfg(const sim_render_cfg_t *c)
{
    if (c->max_width < 1 || c->max_height < 1 || c->max_width > SR_MAX_SIDE || c->max_height > SR_MAX_SIDE)
        return LRV_ERR_SIZE;
    if (c->shadow_size < 256 || c->shadow_size > SR_MAX_SIDE)
        return LRV_ERR_SIZE;
    if (!isfinite(c->shadow_half_m) || c->shadow_half_m <= 0.0f || !isfinite(c->shadow_snap_m) ||
        c->shadow_snap_m < 0.0f || c->max_anisotropy < 1 || c->max_anisotropy > SR_MAX_ANISO)
        return LRV_ERR_ARG;
    return LRV_OK;
}

/* Context, version and size limits, fixed state. */
static lrv_status_t open_context(sim_renderer_t *r)
{
    static const int attribs[] = {
        OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
        OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0
    };
    GLint major = 0, minor = 0, max_rb = 0, max_tex = 0;
    lrv_status_t st;

    r->ctx_buf = (uint8_t *)calloc(4 * 4 * 4, 1);
    if (!r->ctx_buf)
        return sr_fail(r, LRV_ERR_SIZE, "init", "out of memory");
    r->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!r->ctx)
        return sr_fail(r, LRV_ERR_IO, "OSMesaCreateContextAttribs", "no GL 3.3 core context");
    st = make_current(r);
    if (st != LRV_OK)
        return st;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_tex);
    st = sr_gl_check(r, "context query");
    if (st != LRV_OK)
        return st;
    if (major * 10 + minor < 33)
        return sr_fail(r, LRV_ERR_IO, "init", "GL older than 3.3");
    if (r->cfg.max_width > max_rb || r->cfg.max_height > max_rb || r->cfg.shadow_size > max_tex)
        return sr_fail(r, LRV_ERR_SIZE, "init", "view or shadow map larger than GL allows");
    glDisable(GL_DITHER);
    glDisable(GL_CULL_FACE);                     /* cards are two-sided */
    return sr_gl_check(r, "context state");
}

lrv_status_t sim_render_init_cfg(sim_renderer_t *r, const sim_render_cfg_t *cfg)
{
    static const uint8_t grey[4] = { 188, 188, 188, 255 };   /* sRGB 188 = linear 0.50 */
    lrv_status_t st;
    if (!r || !cfg)
        return LRV_ERR_ARG;
    memset(r, 0, sizeof *r);
    st = check_cfg(cfg);
    if (st != LRV_OK)
        return sr_fail(r, st, "init", "bad configuration");
    r->cfg = *cfg;
    st = open_context(r);
    if (st == LRV_OK) st = sr_build_programs(r);
    if (st == LRV_OK) st = sr_make_targets(r);
    if (st == LRV_OK) {
        glGenVertexArrays(1, &r->vao);
        glGenVertexArrays(1, &r->vao_empty);
        st = sr_gl_check(r, "vertex arrays");
    }
    if (st == LRV_OK) st = sr_make_texture(r, grey, 1, 1, &r->tex_grey);
    if (st != LRV_OK) {
        char msg[sizeof r->msg];
        memcpy(msg, r->msg, sizeof msg);
        r->magic = SIM_RENDER_MAGIC;             /* let shutdown release what exists */
        sim_render_shutdown(r);
        memcpy(r->msg, msg, sizeof msg);
        return st;
    }
    r->magic = SIM_RENDER_MAGIC;
    return LRV_OK;
}

lrv_status_t sim_render_init(sim_renderer_t *r, int max_width, int max_height)
{
    sim_render_cfg_t cfg = SIM_RENDER_CFG_DEFAULT;
    cfg.max_width = max_width;
    cfg.max_height = max_height;
    return sim_render_init_cfg(r, &cfg);
}

static void drop_scene(sim_renderer_t *r)
{
    sr_delete_scene_gl(r);
    free(r->batches);
    free(r->items);
    r->batches = NULL;
    r->items = NULL;
    r->n_batches = r->n_items = 0;
    r->have_scene = 0;
    r->shadow_valid = 0;
}

void sim_render_shutdown(sim_renderer_t *r)
{
    if (!r || r->magic != SIM_RENDER_MAGIC)
        return;
    if (r->ctx && make_current(r) == LRV_OK) {
        drop_scene(r);
        sr_delete_gl(r);
        (void)glGetError();
    } else {
        free(r->batches);
        free(r->items);
    }
    if (r->ctx) {
        OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
        OSMesaDestroyContext((OSMesaContext)r->ctx);
    }
    free(r->ctx_buf);
    memset(r, 0, sizeof *r);
}

const char *sim_render_last_error(const sim_renderer_t *r)
{
    return r ? r->msg : "no renderer";
}

/* ---- upload -------------------------------------------------------------------- */

static int pow2(unsigned v)
{
    return v != 0u && (v & (v - 1u)) == 0u;
}

static int finite3(const float v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static lrv_status_t check_scene(sim_renderer_t *r, const sim_scene_t *s)
{
    const sim_lighting_t *l = &s->light;
    uint32_t i;
    int m;
    if (!s->vertices || !s->indices || !s->batches || !s->n_vertices || !s->n_indices || !s->n_batches)
        return sr_fail(r, LRV_ERR_ARG, "upload", "empty scene");
    if (s->n_indices % 3u || (uint64_t)s->n_vertices * sizeof(sim_vertex_t) > (uint64_t)PTRDIFF_MAX ||
        (uint64_t)s->n_indices * sizeof(uint32_t) > (uint64_t)PTRDIFF_MAX)
        return sr_fail(r, LRV_ERR_SIZE, "upload", "index count not a multiple of 3 or scene too large");
    for (i = 0; i < s->n_indices; i++)
        if (s->indices[i] >= s->n_vertices)
            return sr_fail(r, LRV_ERR_RANGE, "upload", "index beyond the vertex array");
    for (i = 0; i < s->n_vertices; i++)
        if (!finite3(s->vertices[i].pos) || !finite3(s->vertices[i].nrm) ||
            !isfinite(s->vertices[i].uv[0]) || !isfinite(s->vertices[i].uv[1]))
            return sr_fail(r, LRV_ERR_RANGE, "upload", "vertex not finite");
    for (i = 0; i < s->n_batches; i++) {
        const sim_batch_t *b = &s->batches[i];
        if ((uint64_t)b->first + b->count > s->n_indices || b->count % 3u || b->first % 3u)
            return sr_fail(r, LRV_ERR_RANGE, "upload", "batch outside the index array or not whole triangles");
        if (b->material >= SIM_MAT_COUNT)
            return sr_fail(r, LRV_ERR_RANGE, "upload", "batch material out of range");
    }
    for (m = 0; m < SIM_MAT_COUNT; m++) {
        const sim_texture_t *t = &s->textures[m];
        if (t->rgba && (!pow2(t->width) || !pow2(t->height)))
            return sr_fail(r, LRV_ERR_SIZE, "upload", "texture side not a power of two");
    }
    if (!finite3(l->sun_dir) || !finite3(l->sun_rgb) || !finite3(l->ambient_rgb) ||
        !finite3(l->sky_zenith_rgb) || !finite3(l->sky_horizon_rgb) || !isfinite(l->haze_m) ||
        (double)l->sun_dir[0] * l->sun_dir[0] + (double)l->sun_dir[1] * l->sun_dir[1] +
        (double)l->sun_dir[2] * l->sun_dir[2] < 1e-12)
        return sr_fail(r, LRV_ERR_ARG, "upload", "lighting not finite or no sun direction");
    return LRV_OK;
}

static void scene_bounds(sim_renderer_t *r, const sim_scene_t *s)
{
    uint32_t i;
    int k;
    for (k = 0; k < 3; k++) {
        r->bb_min[k] = HUGE_VAL;
        r->bb_max[k] = -HUGE_VAL;
    }
    for (i = 0; i < s->n_vertices; i++)
        for (k = 0; k < 3; k++) {
            double p = (double)s->vertices[i].pos[k];
            if (p < r->bb_min[k]) r->bb_min[k] = p;
            if (p > r->bb_max[k]) r->bb_max[k] = p;
        }
}

static float span_xy(const float lo[3], const float hi[3])
{
    return fmaxf(hi[0] - lo[0], hi[1] - lo[1]);
}

/* Cuts the batches into items with their bounds, or only counts them when
 * items is NULL: a batch is cut in scene order into runs of at most
 * SR_CHUNK_TRIS triangles, and a run is closed before a triangle would make
 * its bounds wider or deeper than SR_CHUNK_SPAN_M (a run of larger triangles,
 * the skirt, is not cut by size), so that culling drops what is out of view.
 * The terrain is emitted tile by tile (sim_world_scene.c), so its items are
 * its tiles.  Cutting changes neither the triangles nor their order. */
static uint64_t cut_items(const sim_scene_t *s, sim_render_item_t *items)
{
    uint64_t n = 0;
    uint32_t i, t;
    int k, q;
    for (i = 0; i < s->n_batches; i++) {
        const sim_batch_t *b = &s->batches[i];
        sim_render_item_t cur;
        cur.count = 0;
        for (t = 0; 3u * t < b->count; t++) {
            const uint32_t first = b->first + 3u * t;
            float lo[3] = { HUGE_VALF, HUGE_VALF, HUGE_VALF }, hi[3] = { -HUGE_VALF, -HUGE_VALF, -HUGE_VALF };
            float ulo[3], uhi[3];
            for (q = 0; q < 3; q++) {
                const float *p = s->vertices[s->indices[first + (uint32_t)q]].pos;
                for (k = 0; k < 3; k++) {
                    lo[k] = fminf(lo[k], p[k]);
                    hi[k] = fmaxf(hi[k], p[k]);
                }
            }
            if (cur.count) {
                for (k = 0; k < 3; k++) {
                    ulo[k] = fminf(cur.lo[k], lo[k]);
                    uhi[k] = fmaxf(cur.hi[k], hi[k]);
                }
                if (cur.count >= 3u * SR_CHUNK_TRIS ||
                    (span_xy(ulo, uhi) > SR_CHUNK_SPAN_M && span_xy(cur.lo, cur.hi) <= SR_CHUNK_SPAN_M)) {
                    if (items) items[n] = cur;
                    n++;
                    cur.count = 0;
                } else {
                    memcpy(lo, ulo, sizeof lo);
                    memcpy(hi, uhi, sizeof hi);
                }
            }
            if (!cur.count) {
                cur.batch = i;
                cur.first = first;
            }
            cur.count += 3u;
            memcpy(cur.lo, lo, sizeof lo);
            memcpy(cur.hi, hi, sizeof hi);
        }
        if (cur.count) {
            if (items) items[n] = cur;
            n++;
        }
    }
    return n;
}

static lrv_status_t upload_buffers(sim_renderer_t *r, const sim_scene_t *s)
{
    glBindVertexArray(r->vao);
    glGenBuffers(1, &r->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, r->vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)s->n_vertices * sizeof(sim_vertex_t)), s->vertices,
                 GL_STATIC_DRAW);
    glGenBuffers(1, &r->ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->ibo);   /* recorded in the VAO */
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)((size_t)s->n_indices * sizeof(uint32_t)), s->indices,
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, (GLsizei)sizeof(sim_vertex_t),
                          (const void *)offsetof(sim_vertex_t, pos));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, (GLsizei)sizeof(sim_vertex_t),
                          (const void *)offsetof(sim_vertex_t, nrm));
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, (GLsizei)sizeof(sim_vertex_t),
                          (const void *)offsetof(sim_vertex_t, uv));
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    return sr_gl_check(r, "vertex and index buffers");
}

lrv_status_t sim_render_upload(sim_renderer_t *r, const sim_scene_t *scene)
{
    lrv_status_t st;
    uint32_t i;
    int m;
    double n;
    if (!r || !scene)
        return LRV_ERR_ARG;
    if (r->magic != SIM_RENDER_MAGIC)
        return LRV_ERR_STATE;
    st = make_current(r);
    if (st != LRV_OK)
        return st;
    drop_scene(r);
    st = check_scene(r, scene);
    if (st != LRV_OK)
        return st;
    r->batches = (sim_batch_t *)malloc((size_t)scene->n_batches * sizeof(sim_batch_t));
    r->items = (sim_render_item_t *)malloc((size_t)(cut_items(scene, NULL) + 1u) * sizeof(sim_render_item_t));
    if (!r->batches || !r->items) {
        drop_scene(r);
        return sr_fail(r, LRV_ERR_SIZE, "upload", "out of memory for the batch table");
    }
    memcpy(r->batches, scene->batches, (size_t)scene->n_batches * sizeof(sim_batch_t));
    r->n_batches = scene->n_batches;
    r->n_items = (uint32_t)cut_items(scene, r->items);
    r->any_caster = 0;
    for (i = 0; i < r->n_batches; i++)
        r->any_caster |= r->batches[i].casts_shadow != 0;
    scene_bounds(r, scene);
    st = upload_buffers(r, scene);
    for (m = 0; m < SIM_MAT_COUNT && st == LRV_OK; m++) {
        const sim_texture_t *t = &scene->textures[m];
        if (t->rgba)
            st = sr_make_texture(r, t->rgba, t->width, t->height, &r->tex[m]);
    }
    if (st != LRV_OK) {
        drop_scene(r);
        return st;
    }
    r->light = scene->light;
    n = sqrt((double)r->light.sun_dir[0] * r->light.sun_dir[0] + (double)r->light.sun_dir[1] * r->light.sun_dir[1] +
             (double)r->light.sun_dir[2] * r->light.sun_dir[2]);
    for (m = 0; m < 3; m++)
        r->light.sun_dir[m] = (float)((double)r->light.sun_dir[m] / n);
    r->scene_serial++;
    r->have_scene = 1;
    r->msg[0] = '\0';
    return LRV_OK;
}

/* ---- one view ----------------------------------------------------------------- */

static lrv_status_t check_view(const sim_renderer_t *r, const sim_view_t *v)
{
    const lrv_cam_calib_t *c = &v->cal;
    int i, j, k;
    if (c->width < 1 || c->height < 1 || c->width > r->cfg.max_width || c->height > r->cfg.max_height)
        return LRV_ERR_SIZE;
    if (!isfinite(c->fx) || !isfinite(c->fy) || !isfinite(c->cx) || !isfinite(c->cy) || c->fx <= 0.0f ||
        c->fy <= 0.0f)
        return LRV_ERR_ARG;
    if (!isfinite(v->exposure) || v->exposure <= 0.0f || !isfinite(v->near_m) || !isfinite(v->far_m) ||
        v->near_m <= 0.0f || v->far_m <= v->near_m)
        return LRV_ERR_ARG;
    for (i = 0; i < 3; i++) {
        if (!isfinite(v->t_world_cam[i]))
            return LRV_ERR_ARG;
        for (j = 0; j < 3; j++) {                  /* columns orthonormal */
            double d = 0.0;
            for (k = 0; k < 3; k++)
                d += v->R_world_cam[k * 3 + i] * v->R_world_cam[k * 3 + j];
            if (!(fabs(d - (i == j ? 1.0 : 0.0)) <= SR_R_TOL))   /* also rejects NaN */
                return LRV_ERR_ARG;
        }
    }
    return LRV_OK;
}

enum { PASS_SHADOW, PASS_COLOR, PASS_GT };

static void draw_range(uint32_t first, uint32_t count)
{
    if (count)
        glDrawElements(GL_TRIANGLES, (GLsizei)count, GL_UNSIGNED_INT, (const void *)((uintptr_t)first * sizeof(uint32_t)));
}

/* Draws the chunks of a pass that are not entirely outside cull, the
 * opaque batches first, then the alpha-tested ones, each in scene order (the
 * same order in every pass).  p[0] is the plain program, p[1] (if
 * variants == 2) the alpha-tested one; their uniforms are set, and with ids
 * the per-batch object id, material and class too.  Culling only skips work:
 * a culled chunk has no fragment in the pass.  Chunks that follow each other
 * in the index buffer under the same program and texture (and batch, with
 * ids) are drawn by one call: the same triangles in the same order, so the
 * same pixels, for fewer calls (~6 us each in llvmpipe; glMultiDrawElements
 * is no faster). */
static void draw_batches(const sim_renderer_t *r, const sim_render_prog_t *p, int variants, int pass,
                         const sr_planes_t *cull, int ids)
{
    GLuint bound = (GLuint)-1;
    uint32_t i, last = UINT32_MAX, first = 0, count = 0;
    int cur = -1, sweep;
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(r->vao);
    for (sweep = 0; sweep < 2; sweep++)          /* opaque batches first: they occlude the cards */
        for (i = 0; i < r->n_items; i++) {
            const sim_render_item_t *it = &r->items[i];
            const sim_batch_t *b = &r->batches[it->batch];
            GLuint t = r->tex[b->material] ? r->tex[b->material] : r->tex_grey;
            int a = variants == 2 && b->alpha_test != 0, samples = a || pass == PASS_COLOR;
            if ((b->alpha_test != 0) != sweep || (pass == PASS_SHADOW && !b->casts_shadow) ||
                sr_box_outside(cull, it->lo, it->hi, SR_CULL_MARGIN_M))
                continue;
            /* The next item joins the pending draw when it follows it in the
             * index buffer under the same program, texture and uniforms. */
            if (count && it->first == first + count && a == cur && (!samples || t == bound) &&
                (!ids || it->batch == last)) {
                count += it->count;
                continue;
            }
            draw_range(first, count);
            first = it->first;
            count = it->count;
            if (a != cur) {
                glUseProgram(p[a].prog);
                cur = a;
                last = UINT32_MAX;
            }
            if (t != bound && samples) {
                glBindTexture(GL_TEXTURE_2D, t);
                bound = t;
            }
            if (ids && it->batch != last) {
                glUniform1ui(p[a].id, b->object_id);
                glUniform1ui(p[a].mat, b->material);
                glUniform1ui(p[a].cls, b->cls);
                last = it->batch;
            }
        }
    draw_range(first, count);
    glBindVertexArray(0);
}

/* Redraws the shadow map unless it already holds this light box. */
static lrv_status_t shadow_pass(sim_renderer_t *r, const sim_view_t *v, sr_light_t *lb)
{
    sr_planes_t cull;
    int n = r->cfg.shadow_size, a;
    sr_light_box(r->light.sun_dir, v->t_world_cam, r->cfg.shadow_half_m, r->cfg.shadow_snap_m, n, r->bb_min,
                 r->bb_max, lb);
    if (r->shadow_valid && r->shadow_serial == r->scene_serial && r->shadow_ix == lb->ix && r->shadow_iy == lb->iy)
        return LRV_OK;
    r->shadow_valid = 0;
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_shadow);
    glViewport(0, 0, n, n);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_CLAMP);                    /* casters beyond the box still shadow */
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    for (a = 0; a < 2; a++) {
        glUseProgram(r->p_shadow[a].prog);
        glUniformMatrix4fv(r->p_shadow[a].light, 1, GL_FALSE, lb->ndc);
    }
    sr_light_planes(lb, &cull);
    draw_batches(r, r->p_shadow, 2, PASS_SHADOW, &cull, 0);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_DEPTH_CLAMP);
    if (sr_gl_check(r, "shadow pass") != LRV_OK)
        return LRV_ERR_STATE;
    r->shadow_valid = 1;
    r->shadow_serial = r->scene_serial;
    r->shadow_ix = lb->ix;
    r->shadow_iy = lb->iy;
    return LRV_OK;
}

static void set_sky_uniforms(const sim_renderer_t *r, const sim_render_prog_t *p, const sim_view_t *v)
{
    const sim_lighting_t *l = &r->light;
    float z[3], h[3];
    int k;
    for (k = 0; k < 3; k++) {
        z[k] = (float)sr_srgb_to_linear((double)l->sky_zenith_rgb[k]);
        h[k] = (float)sr_srgb_to_linear((double)l->sky_horizon_rgb[k]);
    }
    glUniform3fv(p->sun_dir, 1, l->sun_dir);
    glUniform3fv(p->zenith, 1, z);
    glUniform3fv(p->horizon, 1, h);
    glUniform1f(p->exposure, v->exposure);
}

/* Uniforms of one colour program (current). */
static void set_color_uniforms(const sim_renderer_t *r, const sim_render_prog_t *p, const sim_view_t *v,
                               const float view[16], const float proj[16], const sr_light_t *lb)
{
    const sim_lighting_t *l = &r->light;
    float cam[3];
    int i;
    for (i = 0; i < 3; i++)
        cam[i] = (float)v->t_world_cam[i];
    glUniformMatrix4fv(p->view, 1, GL_FALSE, view);
    glUniformMatrix4fv(p->proj, 1, GL_FALSE, proj);
    glUniformMatrix4fv(p->light, 1, GL_FALSE, lb->tex);
    glUniform1i(p->shadow_on, r->any_caster);
    glUniform3fv(p->cam, 1, cam);
    glUniform3fv(p->sun_rgb, 1, l->sun_rgb);
    glUniform3fv(p->ambient, 1, l->ambient_rgb);
    glUniform1f(p->inv_haze, l->haze_m > 0.0f ? 1.0f / l->haze_m : 0.0f);
    glUniform1f(p->texel_m, (float)lb->texel_m);
    glUniform1f(p->depth_per_m, (float)lb->depth_per_m);
    glUniform1f(p->texel_uv, 1.0f / (float)r->cfg.shadow_size);
    set_sky_uniforms(r, p, v);
}

/* The sky where nothing was drawn: a full-screen triangle on the far plane. */
static void sky_pass(const sim_renderer_t *r, const sim_view_t *v)
{
    const sim_render_prog_t *s = &r->p_sky;
    float Rm[9], intr[4];
    int i, j;
    for (i = 0; i < 3; i++)                      /* column-major R_world_cam */
        for (j = 0; j < 3; j++)
            Rm[j * 3 + i] = (float)v->R_world_cam[i * 3 + j];
    intr[0] = v->cal.fx; intr[1] = v->cal.fy; intr[2] = v->cal.cx; intr[3] = v->cal.cy;
    glUseProgram(s->prog);
    glUniformMatrix3fv(s->R, 1, GL_FALSE, Rm);
    glUniform4fv(s->intr, 1, intr);
    set_sky_uniforms(r, s, v);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glBindVertexArray(r->vao_empty);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
}

/* Shades what the depth pass left in rb_depth, then the sky; reads rgb. */
static lrv_status_t color_pass(sim_renderer_t *r, const sim_view_t *v, const float view[16],
                               const float proj[16], const sr_light_t *lb, const sr_planes_t *cull, uint8_t *rgb)
{
    int w = v->cal.width, h = v->cal.height;

    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_color);
    glViewport(0, 0, w, h);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_EQUAL);                       /* only the surface the depth pass kept */
    glDepthMask(GL_FALSE);
    glUseProgram(r->p_color.prog);
    set_color_uniforms(r, &r->p_color, v, view, proj, lb);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, r->tex_shadow);
    draw_batches(r, &r->p_color, 1, PASS_COLOR, cull, 0);
    sky_pass(r, v);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, 0);
    glActiveTexture(GL_TEXTURE0);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);

    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb);
    return sr_gl_check(r, "colour pass");
}

static int wants_gt(const sim_frame_t *out)
{
    return out->depth_m || out->object_id || out->material || out->cls;
}

/* Visibility of the view with the alpha test: rb_depth and the four
 * ground-truth layers, those asked for read back into *out.  Equal depths:
 * the later batch wins, as in the colour pass.  Without ground truth asked
 * for this is the colour pass's depth pre-pass (writing the layers too costs
 * less in llvmpipe than a depth-only framebuffer). */
static lrv_status_t depth_pass(sim_renderer_t *r, const sim_view_t *v, const float view[16], const float proj[16],
                               const sr_planes_t *cull, sim_frame_t *out)
{
    static const GLfloat zero_f[4] = { 0.0f, 0.0f, 0.0f, 0.0f }, one_f = 1.0f;
    const GLuint none_id[4] = { 0u, 0u, 0u, 0u }, none_mat[4] = { SIM_MAT_NONE, 0u, 0u, 0u },
                 sky_cls[4] = { SIM_CLASS_SKY, 0u, 0u, 0u };
    int w = v->cal.width, h = v->cal.height, a, gt = wants_gt(out);

    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_gt);
    glViewport(0, 0, w, h);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glClearBufferfv(GL_COLOR, 0, zero_f);        /* cleared even when not read: llvmpipe */
    glClearBufferuiv(GL_COLOR, 1, none_id);      /* then need not load the old tiles */
    glClearBufferuiv(GL_COLOR, 2, none_mat);
    glClearBufferuiv(GL_COLOR, 3, sky_cls);
    glClearBufferfv(GL_DEPTH, 0, &one_f);
    for (a = 0; a < 2; a++) {
        glUseProgram(r->p_gt[a].prog);
        glUniformMatrix4fv(r->p_gt[a].view, 1, GL_FALSE, view);
        glUniformMatrix4fv(r->p_gt[a].proj, 1, GL_FALSE, proj);
    }
    draw_batches(r, r->p_gt, 2, PASS_GT, cull, gt);   /* ids are read only with gt */
    glDepthFunc(GL_LESS);
    if (!gt)
        return sr_gl_check(r, "depth pass");

    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (out->depth_m) {
        glReadBuffer(GL_COLOR_ATTACHMENT0);
        glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, out->depth_m);
    }
    if (out->object_id) {
        glReadBuffer(GL_COLOR_ATTACHMENT1);
        glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out->object_id);
    }
    if (out->material) {
        glReadBuffer(GL_COLOR_ATTACHMENT2);
        glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_BYTE, out->material);
    }
    if (out->cls) {
        glReadBuffer(GL_COLOR_ATTACHMENT3);
        glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_BYTE, out->cls);
    }
    return sr_gl_check(r, "ground-truth pass");
}

lrv_status_t sim_render_view(sim_renderer_t *r, const sim_view_t *v, sim_frame_t *out)
{
    float view[16], proj[16];
    sr_light_t lb;
    sr_planes_t cull;
    lrv_status_t st;
    if (!r || !v || !out)
        return LRV_ERR_ARG;
    if (r->magic != SIM_RENDER_MAGIC || !r->have_scene)
        return sr_fail(r, LRV_ERR_STATE, "render", r->magic == SIM_RENDER_MAGIC ? "no scene uploaded" : "not initialised");
    st = check_view(r, v);
    if (st != LRV_OK)
        return sr_fail(r, st, "render", "bad view (size, intrinsics, pose, exposure or near/far)");
    if (!out->rgb && !wants_gt(out))
        return LRV_OK;
    st = make_current(r);
    if (st != LRV_OK)
        return st;
    sr_proj_matrix(&v->cal, v->near_m, v->far_m, proj);
    sr_view_matrix(v->R_world_cam, v->t_world_cam, view);
    sr_view_planes(v, &cull);
    memset(&lb, 0, sizeof lb);
    if (out->rgb && r->any_caster)
        st = shadow_pass(r, v, &lb);
    if (st == LRV_OK)
        st = depth_pass(r, v, view, proj, &cull, out);
    if (st == LRV_OK && out->rgb)
        st = color_pass(r, v, view, proj, &lb, &cull, out->rgb);
    glUseProgram(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return st;
}
