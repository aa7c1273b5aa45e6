/* sim_render_gl.c - the renderer's GL side: error translation, the four GLSL
 * 330 programs, the render targets and the material textures.
 *
 * Programs (gt and shadow in two variants, ALPHA_TEST 0 and 1: an untaken
 * uniform branch still costs llvmpipe the texture fetch):
 *   gt      scene VS + FS writing camera Z (R32F), object id (R16UI),
 *           material (R8UI) and class (R8UI); also the depth pre-pass
 *   colour  scene VS + lit, shadowed, hazed, exposed and sRGB-encoded FS,
 *           drawn with depth test EQUAL against the pre-pass, so it shades
 *           each pixel once and needs no alpha test (no discard: llvmpipe
 *           then tests depth before shading)
 *   shadow  sun ortho VS + an FS that only alpha-tests (empty without)
 *   sky     full-screen triangle at the far plane, sky from the pixel's ray
 * colour and gt link the same vertex shader object with an invariant
 * gl_Position, so both rasterise every triangle to identical depths.
 */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include "sim/sim_render_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SR_STR2(x) #x
#define SR_STR(x) SR_STR2(x)

static const char k_version[] = "#version 330 core\n";

static const char k_vs_scene[] =
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec2 a_uv;\n"
    "uniform mat4 u_view;\n"
    "uniform mat4 u_proj;\n"
    "out vec3 v_world;\n"
    "out vec3 v_nrm;\n"
    "out vec2 v_uv;\n"
    "out float v_zcam;\n"
    "invariant gl_Position;\n"
    "void main() {\n"
    "    vec4 pc = u_view * vec4(a_pos, 1.0);\n"
    "    gl_Position = u_proj * pc;\n"
    "    v_world = a_pos;\n"
    "    v_nrm = a_nrm;\n"
    "    v_uv = a_uv;\n"
    "    v_zcam = pc.z;\n"
    "}\n";

/* Shared by the colour and sky programs: sky model and output encoding. */
static const char k_fs_common[] =
    "uniform vec3 u_sun_dir;\n"
    "uniform vec3 u_zenith;\n"
    "uniform vec3 u_horizon;\n"
    "uniform float u_exposure;\n"
    "vec3 sky(vec3 d) {\n"
    "    vec3 c = mix(u_horizon, u_zenith, sqrt(clamp(d.z, 0.0, 1.0)));\n"
    "    return c * (1.0 + " SR_STR(SR_GLOW) " * pow(max(dot(d, u_sun_dir), 0.0), 8.0));\n"
    "}\n"
    "vec3 encode(vec3 c) {\n"
    "    c = clamp(c * u_exposure, 0.0, 1.0);\n"
    "    vec3 lo = 12.92 * c;\n"
    "    vec3 hi = 1.055 * pow(max(c, vec3(0.0031308)), vec3(1.0 / 2.4)) - 0.055;\n"
    "    return mix(lo, hi, step(vec3(0.0031308), c));\n"
    "}\n";

static const char k_fs_color[] =
    "in vec3 v_world;\n"
    "in vec3 v_nrm;\n"
    "in vec2 v_uv;\n"
    "uniform sampler2D u_tex;\n"
    "uniform sampler2DShadow u_shadow;\n"
    "uniform mat4 u_light;\n"
    "uniform int u_shadow_on;\n"
    "uniform vec3 u_cam;\n"
    "uniform vec3 u_sun_rgb;\n"
    "uniform vec3 u_ambient;\n"
    "uniform float u_inv_haze;\n"
    "uniform float u_texel_m;\n"
    "uniform float u_depth_per_m;\n"
    "uniform float u_texel_uv;\n"
    "layout(location = 0) out vec4 o_rgb;\n"
    /* 3x3 bilinear PCF taps.  The lookup point is pushed one texel along
     * the normal and the reference depth lowered by a slope-scaled bias
     * (grazing sun: a texel spans more depth), which keeps lit open ground
     * free of acne. */
    "float shadow_at(vec3 p, vec3 n, float ndl) {\n"
    "    vec4 l = u_light * vec4(p + n * u_texel_m, 1.0);\n"
    "    if (l.x <= 0.0 || l.y <= 0.0 || l.x >= 1.0 || l.y >= 1.0) return 1.0;\n"
    "    float tan_t = min(sqrt(max(1.0 - ndl * ndl, 0.0)) / max(ndl, 0.05), 8.0);\n"
    "    float ref = l.z - u_depth_per_m * u_texel_m * (0.5 + 2.0 * tan_t);\n"
    "    float s = 0.0;\n"
    "    for (int j = -1; j <= 1; j++)\n"
    "        for (int i = -1; i <= 1; i++)\n"
    "            s += texture(u_shadow, vec3(l.xy + vec2(float(i), float(j)) * u_texel_uv, ref));\n"
    "    return s * (1.0 / 9.0);\n"
    "}\n"
    /* Anisotropic filtering in the shader: ANISO_PROBES trilinear probes
     * (a constant count, so the loop unrolls) spread along the major axis of
     * the pixel's footprint over the part of it not covered by one probe,
     * each biased down to the LOD of footprint length / min(ratio, probes).
     * An isotropic footprint puts every probe on uv with bias 0: plain
     * trilinear.  llvmpipe's own GL_ARB_texture_filter_anisotropic costs
     * about 1000x a trilinear lookup, a data-dependent loop or textureGrad
     * about 3x; this costs the probes. */
    "vec3 albedo_at(vec2 uv, vec2 dx, vec2 dy) {\n"
    "#if ANISO_PROBES <= 1\n"
    "    return texture(u_tex, uv).rgb;\n"
    "#else\n"
    "    vec2 ts = vec2(textureSize(u_tex, 0));\n"
    "    vec2 ax = dx * ts, ay = dy * ts;\n"
    "    float lx = dot(ax, ax), ly = dot(ay, ay);\n"
    "    vec2 maj = lx >= ly ? dx : dy;\n"
    "    float ne = clamp(sqrt(max(lx, ly) / max(min(lx, ly), 1e-20)), 1.0, float(ANISO_PROBES));\n"
    "    float bias = -log2(ne);\n"
    "    vec2 stride = maj * ((1.0 - 1.0 / ne) / (1.0 - 1.0 / float(ANISO_PROBES)));\n"
    "    vec3 s = vec3(0.0);\n"
    "    for (int i = 0; i < ANISO_PROBES; i++)\n"
    "        s += texture(u_tex, uv + stride * ((float(i) + 0.5) / float(ANISO_PROBES) - 0.5), bias).rgb;\n"
    "    return s * (1.0 / float(ANISO_PROBES));\n"
    "#endif\n"
    "}\n"
    "void main() {\n"
    "    vec2 dx = dFdx(v_uv), dy = dFdy(v_uv);\n"
    "    vec3 albedo = albedo_at(v_uv, dx, dy);\n"
    "    vec3 to_cam = u_cam - v_world;\n"
    "    float dist = length(to_cam);\n"
    "    vec3 n = v_nrm;\n"
    "    float nl = length(n);\n"
    "    n = nl > 0.0 ? n / nl : vec3(0.0, 0.0, 1.0);\n"
    "    if (dot(n, to_cam) < 0.0) n = -n;\n"
    "    float ndl = dot(n, u_sun_dir);\n"
    "    float sh = 0.0;\n"
    "    if (ndl > 0.0) sh = u_shadow_on != 0 ? shadow_at(v_world, n, ndl) : 1.0;\n"
    "    vec3 L = albedo * (u_ambient + u_sun_rgb * (max(ndl, 0.0) * sh));\n"
    "    vec2 h = -to_cam.xy;\n"
    "    float hl = length(h);\n"
    "    vec3 hz = hl > 1e-6 * dist ? sky(vec3(h / hl, 0.0)) : u_horizon;\n"
    "    L = mix(L, hz, 1.0 - exp(-dist * u_inv_haze));\n"
    "    o_rgb = vec4(encode(L), 1.0);\n"
    "}\n";

static const char k_fs_gt[] =
    "in vec2 v_uv;\n"
    "in float v_zcam;\n"
    "uniform sampler2D u_tex;\n"
    "uniform uint u_id;\n"
    "uniform uint u_mat;\n"
    "uniform uint u_cls;\n"
    "layout(location = 0) out float o_depth;\n"
    "layout(location = 1) out uint o_id;\n"
    "layout(location = 2) out uint o_mat;\n"
    "layout(location = 3) out uint o_cls;\n"
    "void main() {\n"
    "#if ALPHA_TEST\n"
    "    if (texture(u_tex, v_uv).a < 0.5) discard;\n"
    "#endif\n"
    "    o_depth = v_zcam;\n"
    "    o_id = u_id;\n"
    "    o_mat = u_mat;\n"
    "    o_cls = u_cls;\n"
    "}\n";

static const char k_vs_shadow[] =
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 2) in vec2 a_uv;\n"
    "uniform mat4 u_light;\n"
    "out vec2 v_uv;\n"
    "void main() {\n"
    "    gl_Position = u_light * vec4(a_pos, 1.0);\n"
    "    v_uv = a_uv;\n"
    "}\n";

static const char k_fs_shadow[] =
    "in vec2 v_uv;\n"
    "uniform sampler2D u_tex;\n"
    "void main() {\n"
    "#if ALPHA_TEST\n"
    "    if (texture(u_tex, v_uv).a < 0.5) discard;\n"
    "#endif\n"
    "}\n";

static const char k_vs_sky[] =
    "void main() {\n"
    "    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
    "    gl_Position = vec4(p, 1.0, 1.0);\n"
    "}\n";

/* Window row j is image row j (see sr_proj_matrix), so the pixel centre
 * gl_FragCoord - 0.5 is (u, v) directly. */
static const char k_fs_sky[] =
    "uniform mat3 u_R;\n"
    "uniform vec4 u_intr;\n"
    "layout(location = 0) out vec4 o_rgb;\n"
    "void main() {\n"
    "    vec2 uv = gl_FragCoord.xy - 0.5;\n"
    "    vec3 d = u_R * vec3((uv.x - u_intr.z) / u_intr.x, (uv.y - u_intr.w) / u_intr.y, 1.0);\n"
    "    d = normalize(vec3(d.xy, max(d.z, 0.0)));\n"
    "    o_rgb = vec4(encode(sky(d)), 1.0);\n"
    "}\n";

lrv_status_t sr_fail(sim_renderer_t *r, lrv_status_t st, const char *what, const char *detail)
{
    char line[sizeof r->msg];
    snprintf(line, sizeof line, "%s%s%s", what, detail && detail[0] ? ": " : "", detail ? detail : "");
    fprintf(stderr, "sim_render: %s (%s)\n", line, lrv_status_str(st));
    memcpy(r->msg, line, sizeof r->msg);
    return st;
}

lrv_status_t sr_gl_check(sim_renderer_t *r, const char *what)
{
    GLenum e = glGetError(), first = e;
    char detail[32];
    int guard = 0;
    if (e == GL_NO_ERROR)
        return LRV_OK;
    while (e != GL_NO_ERROR && guard++ < 16)       /* drain: GL may queue several */
        e = glGetError();
    snprintf(detail, sizeof detail, "GL error 0x%04x", (unsigned)first);
    return sr_fail(r, first == GL_OUT_OF_MEMORY ? LRV_ERR_SIZE : LRV_ERR_STATE, what, detail);
}

/* ---- programs -------------------------------------------------------------- */

static lrv_status_t compile(sim_renderer_t *r, GLenum type, int alpha_test, const char *common,
                            const char *body, const char *what, GLuint *out)
{
    const GLchar *src[4];
    GLint ok = 0;
    GLuint s = glCreateShader(type);
    char log[160], defs[64];
    src[0] = k_version;
    snprintf(defs, sizeof defs, "#define ALPHA_TEST %d\n#define ANISO_PROBES %d\n", alpha_test != 0,
             r->cfg.max_anisotropy);
    src[1] = defs;
    src[2] = common ? common : "";
    src[3] = body;
    if (!s) {
        (void)sr_gl_check(r, what);                /* drain; the failure is reported below */
        return sr_fail(r, LRV_ERR_IO, what, "glCreateShader failed");
    }
    glShaderSource(s, 4, src, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        log[0] = '\0';
        glGetShaderInfoLog(s, (GLsizei)sizeof log, NULL, log);
        glDeleteShader(s);
        return sr_fail(r, LRV_ERR_IO, what, log);
    }
    *out = s;
    return LRV_OK;
}

static lrv_status_t link(sim_renderer_t *r, GLuint vs, GLuint fs, const char *what, GLuint *out)
{
    GLint ok = 0;
    GLuint p = glCreateProgram();
    char log[160];
    if (!p)
        return sr_fail(r, LRV_ERR_IO, what, "glCreateProgram");
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    glDetachShader(p, vs);
    glDetachShader(p, fs);
    if (!ok) {
        log[0] = '\0';
        glGetProgramInfoLog(p, (GLsizei)sizeof log, NULL, log);
        glDeleteProgram(p);
        return sr_fail(r, LRV_ERR_IO, what, log);
    }
    *out = p;
    return LRV_OK;
}

static void locate(sim_render_prog_t *p)
{
    GLuint g = p->prog;
    p->view = glGetUniformLocation(g, "u_view");
    p->proj = glGetUniformLocation(g, "u_proj");
    p->light = glGetUniformLocation(g, "u_light");
    p->tex = glGetUniformLocation(g, "u_tex");
    p->shadow = glGetUniformLocation(g, "u_shadow");
    p->shadow_on = glGetUniformLocation(g, "u_shadow_on");
    p->cam = glGetUniformLocation(g, "u_cam");
    p->sun_dir = glGetUniformLocation(g, "u_sun_dir");
    p->sun_rgb = glGetUniformLocation(g, "u_sun_rgb");
    p->ambient = glGetUniformLocation(g, "u_ambient");
    p->zenith = glGetUniformLocation(g, "u_zenith");
    p->horizon = glGetUniformLocation(g, "u_horizon");
    p->inv_haze = glGetUniformLocation(g, "u_inv_haze");
    p->exposure = glGetUniformLocation(g, "u_exposure");
    p->texel_m = glGetUniformLocation(g, "u_texel_m");
    p->depth_per_m = glGetUniformLocation(g, "u_depth_per_m");
    p->texel_uv = glGetUniformLocation(g, "u_texel_uv");
    p->id = glGetUniformLocation(g, "u_id");
    p->mat = glGetUniformLocation(g, "u_mat");
    p->cls = glGetUniformLocation(g, "u_cls");
    p->R = glGetUniformLocation(g, "u_R");
    p->intr = glGetUniformLocation(g, "u_intr");
    glUseProgram(g);                               /* fixed texture units */
    if (p->tex >= 0) glUniform1i(p->tex, 0);
    if (p->shadow >= 0) glUniform1i(p->shadow, 1);
    glUseProgram(0);
}

/* Builds one program from a vertex shader object and a fragment source. */
static lrv_status_t program(sim_renderer_t *r, GLuint vs, int alpha_test, const char *fs_common,
                            const char *fs_body, const char *what, sim_render_prog_t *p)
{
    GLuint fs = 0;
    lrv_status_t st = compile(r, GL_FRAGMENT_SHADER, alpha_test, fs_common, fs_body, what, &fs);
    if (st != LRV_OK)
        return st;
    st = link(r, vs, fs, what, &p->prog);
    glDeleteShader(fs);
    if (st != LRV_OK)
        return st;
    locate(p);
    return sr_gl_check(r, what);
}

lrv_status_t sr_build_programs(sim_renderer_t *r)
{
    GLuint vs_shadow = 0, vs_sky = 0;
    int a;
    lrv_status_t st = compile(r, GL_VERTEX_SHADER, 0, NULL, k_vs_scene, "scene vertex shader", &r->vs_scene);
    if (st == LRV_OK)
        st = compile(r, GL_VERTEX_SHADER, 0, NULL, k_vs_shadow, "shadow vertex shader", &vs_shadow);
    for (a = 0; a < 2 && st == LRV_OK; a++) {      /* a: alpha-tested variant */
        st = program(r, r->vs_scene, a, NULL, k_fs_gt, "ground-truth program", &r->p_gt[a]);
        if (st == LRV_OK) st = program(r, vs_shadow, a, NULL, k_fs_shadow, "shadow program", &r->p_shadow[a]);
    }
    if (st == LRV_OK) st = program(r, r->vs_scene, 0, k_fs_common, k_fs_color, "colour program", &r->p_color);
    if (st == LRV_OK) st = compile(r, GL_VERTEX_SHADER, 0, NULL, k_vs_sky, "sky vertex shader", &vs_sky);
    if (st == LRV_OK) st = program(r, vs_sky, 0, k_fs_common, k_fs_sky, "sky program", &r->p_sky);
    if (vs_shadow) glDeleteShader(vs_shadow);
    if (vs_sky) glDeleteShader(vs_sky);
    return st;
}

/* ---- render targets ---------------------------------------------------------- */

static GLuint renderbuffer(GLenum format, int w, int h)
{
    GLuint rb = 0;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    return rb;
}

static lrv_status_t complete(sim_renderer_t *r, const char *what)
{
    GLenum s = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    lrv_status_t st = sr_gl_check(r, what);
    char detail[48];
    if (st != LRV_OK)
        return st;
    if (s != GL_FRAMEBUFFER_COMPLETE) {
        snprintf(detail, sizeof detail, "framebuffer incomplete 0x%04x", (unsigned)s);
        return sr_fail(r, LRV_ERR_IO, what, detail);
    }
    return LRV_OK;
}

lrv_status_t sr_make_targets(sim_renderer_t *r)
{
    static const GLenum gt_bufs[4] = { GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                       GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3 };
    int w = r->cfg.max_width, h = r->cfg.max_height, n = r->cfg.shadow_size;
    lrv_status_t st;

    r->rb_depth = renderbuffer(GL_DEPTH_COMPONENT32F, w, h);
    r->rb_color = renderbuffer(GL_RGBA8, w, h);
    r->rb_gt_depth = renderbuffer(GL_R32F, w, h);
    r->rb_gt_id = renderbuffer(GL_R16UI, w, h);
    r->rb_gt_mat = renderbuffer(GL_R8UI, w, h);
    r->rb_gt_cls = renderbuffer(GL_R8UI, w, h);
    st = sr_gl_check(r, "render buffers");
    if (st != LRV_OK)
        return st;

    glGenFramebuffers(1, &r->fbo_color);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r->rb_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, r->rb_depth);
    st = complete(r, "colour framebuffer");
    if (st != LRV_OK)
        return st;

    glGenFramebuffers(1, &r->fbo_gt);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_gt);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r->rb_gt_depth);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, r->rb_gt_id);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_RENDERBUFFER, r->rb_gt_mat);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT3, GL_RENDERBUFFER, r->rb_gt_cls);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, r->rb_depth);
    glDrawBuffers(4, gt_bufs);
    st = complete(r, "ground-truth framebuffer");
    if (st != LRV_OK)
        return st;

    glGenTextures(1, &r->tex_shadow);
    glBindTexture(GL_TEXTURE_2D, r->tex_shadow);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, n, n, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, NULL);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glBindTexture(GL_TEXTURE_2D, 0);
    st = sr_gl_check(r, "shadow map");
    if (st != LRV_OK)
        return st;
    glGenFramebuffers(1, &r->fbo_shadow);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_shadow);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, r->tex_shadow, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    st = complete(r, "shadow framebuffer");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return st;
}

/* ---- coverage-preserving mipmaps of alpha-tested textures ---------------------
 *
 * Box-filtered alpha falls below the 0.5 test wherever thin opaque structure
 * (blades, twigs) covers less than half of a texel's footprint, so plain
 * mipmaps make alpha-tested cards fade out with distance.  A texture with
 * any alpha below 255 gets its mip chain built here instead: each level is
 * the 2x2 box filter of the one above, its colour alpha-weighted in linear
 * light (what shows through the alpha test is blade, not hole), its alpha
 * the box-filtered coverage of level 0 scaled by the factor that keeps the
 * share passing the 0.5 test that of level 0 (Castano's coverage-preserving
 * mipmaps).  Two refinements: the share is of area under bilinear filtering,
 * as the sampler sees it, not of texels (a first guess from the texel count,
 * then bisection on the scale); and it is kept row by row, each row of a
 * level keeping the share of the level-0 rows it covers, since the cards'
 * coverage changes with height (dense thatch at the foot, sparse tips at
 * the top) and one scale per level would give the foot all of it.  Levels
 * narrower than SR_COV_ROW texels take one scale.  About 40 ms for a 256 px
 * card texture.  Opaque textures keep glGenerateMipmap. */
#define SR_COV_ROW    4
#define SR_COV_SWEEPS 3     /* Gauss-Seidel sweeps over the rows of a level */

typedef struct {
    float lin[256];          /* sRGB byte -> linear */
    float mid[255];          /* linear midpoints between consecutive bytes */
} srgb_lut_t;

static void lut_init(srgb_lut_t *l)
{
    int i;
    for (i = 0; i < 256; i++) l->lin[i] = (float)sr_srgb_to_linear(i / 255.0);
    for (i = 0; i < 255; i++) l->mid[i] = 0.5f * (l->lin[i] + l->lin[i + 1]);
}

/* Nearest sRGB byte of a linear value (binary search: no pow, bit-exact). */
static uint8_t lut_encode(const srgb_lut_t *l, float v)
{
    int lo = 0, hi = 255;
    while (lo < hi) {
        int m = (lo + hi) / 2;
        if (v > l->mid[m]) lo = m + 1;
        else hi = m;
    }
    return (uint8_t)lo;
}

static int cmp_desc(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? 1 : (x > y ? -1 : 0);
}

/* Scale for alphas a[0..n) so that as close to round(c0 * n) of them as
 * ties allow reach 0.5 (tmp: n floats of scratch).  The threshold falls
 * half-way between two neighbouring distinct values, so that 8-bit
 * rounding of the scaled alphas keeps the same texels on either side. */
static float coverage_scale(const float *a, size_t n, double c0, float *tmp)
{
    size_t m = (size_t)(c0 * (double)n + 0.5), i0, i1;
    float upper, lower, t;
    memcpy(tmp, a, n * sizeof *tmp);
    qsort(tmp, n, sizeof *tmp, cmp_desc);
    if (m > n) m = n;
    if (m == 0) return tmp[0] > 0.0f ? 0.49f / tmp[0] : 1.0f;
    /* The run of values equal to the m-th largest: [i0, i1]. */
    i0 = m - 1;
    i1 = m - 1;
    while (i0 > 0 && tmp[i0 - 1] == tmp[m - 1]) i0--;
    while (i1 + 1 < n && tmp[i1 + 1] == tmp[m - 1]) i1++;
    if (i1 + 1 - m <= m - i0) {
        /* The whole run passes (i1 + 1 texels). */
        upper = tmp[i1];
        lower = i1 + 1 < n ? tmp[i1 + 1] : 0.0f;
    } else {
        /* None of the run passes (i0 texels). */
        if (i0 == 0) return tmp[0] > 0.0f ? 0.49f / tmp[0] : 1.0f;
        upper = tmp[i0 - 1];
        lower = tmp[i0];
    }
    if (!(upper > 0.0f)) return 1.0f;       /* nothing has any coverage */
    t = 0.5f * (upper + lower);
    return 0.5f / t;
}

/* Horizontal sample positions of a level lw texels wide: sub per texel (4,
 * or 2 on levels at least 64 wide), each the pair of texels it interpolates
 * (wrapping) and its weight. */
#define SR_COV_SUB 4
typedef struct {
    int *xa, *xb;            /* SR_COV_SUB * (level-0 width) each */
    float *tx;
    int n, sub;
} cov_cols_t;

static void cov_cols(cov_cols_t *c, int lw)
{
    int x, i;
    c->n = 0;
    c->sub = lw >= 64 ? 2 : SR_COV_SUB;
    for (x = 0; x < lw; x++)
        for (i = 0; i < c->sub; i++) {
            float fx = (float)x + (0.5f + (float)i) / (float)c->sub - 0.5f;   /* texel-centre coordinates */
            int xa = (int)floorf(fx);
            c->tx[c->n] = fx - (float)xa;
            c->xb[c->n] = (xa + 1) % lw;
            c->xa[c->n] = (xa % lw + lw) % lw;
            c->n++;
        }
}

/* Share of the area of rows [y0, y1) of an lw x lh level whose bilinear
 * alpha (wrapping both ways, as GL_REPEAT samples it) reaches 0.5, with
 * rows y0..y1-1 scaled by s and every other row y by sc[y] (sc NULL: by s
 * too); sub^2 samples per texel.  Bilinear filtering spreads a high
 * texel over its neighbours and shrinks a lone one, so the share of texels
 * passing is not the share of the card that passes. */
static double area_coverage(const float *al, int lw, int lh, const cov_cols_t *cc, const float *sc, int y0, int y1, float s)
{
    long hit = 0, all = 0;
    int y, j, k;
    for (y = y0; y < y1; y++)
        for (j = 0; j < cc->sub; j++) {
            float fy = (float)y + (0.5f + (float)j) / (float)cc->sub - 0.5f, ty, sa, sb;
            int ya = (int)floorf(fy), yb;
            const float *ra, *rb;
            ty = fy - (float)ya;
            yb = (ya + 1) % lh;
            ya = (ya % lh + lh) % lh;
            sa = !sc || (ya >= y0 && ya < y1) ? s : sc[ya];
            sb = !sc || (yb >= y0 && yb < y1) ? s : sc[yb];
            ra = al + (size_t)ya * (size_t)lw;
            rb = al + (size_t)yb * (size_t)lw;
            for (k = 0; k < cc->n; k++) {
                float tx = cc->tx[k];
                float va = (1.0f - tx) * fminf(1.0f, ra[cc->xa[k]] * sa) + tx * fminf(1.0f, ra[cc->xb[k]] * sa);
                float vb = (1.0f - tx) * fminf(1.0f, rb[cc->xa[k]] * sb) + tx * fminf(1.0f, rb[cc->xb[k]] * sb);
                hit += (1.0f - ty) * va + ty * vb >= 0.5f;
            }
            all += cc->n;
        }
    return all ? (double)hit / (double)all : 0.0;
}

/* Refines the scale of rows [y0, y1) so that their area coverage comes
 * closest to target, the other rows scaled by sc (NULL: alike): iters
 * bisection steps on log s within a factor exp(span) of s0. */
static float refine_scale(const float *al, int lw, int lh, const cov_cols_t *cc, const float *sc, int y0, int y1, float s0,
                          double target, double span, int iters)
{
    double lo = log((double)s0) - span, hi = log((double)s0) + span, best = log((double)s0), best_err = 2.0;
    int it;
    for (it = 0; it < iters; it++) {
        double mid = 0.5 * (lo + hi), c = area_coverage(al, lw, lh, cc, sc, y0, y1, (float)exp(mid)), e = fabs(c - target);
        if (e < best_err) { best_err = e; best = mid; }
        if (c < target) lo = mid;
        else hi = mid;
    }
    return (float)exp(best);
}

static lrv_status_t upload_alpha_mips(sim_renderer_t *r, const uint8_t *rgba, int w, int h)
{
    srgb_lut_t lut;
    size_t n0 = (size_t)w * (size_t)h, k;
    float *lin = malloc(n0 * 3u * sizeof *lin), *al = malloc(n0 * sizeof *al);
    float *sorted = malloc(n0 * sizeof *sorted), *scale = malloc((size_t)h * sizeof *scale), *rscale = malloc((size_t)h * sizeof *rscale);
    double *share = malloc((size_t)h * sizeof *share), *cov0 = malloc((size_t)h * sizeof *cov0), cov0_all = 0.0;
    uint8_t *out = malloc(n0 * 4u);
    uint32_t *pass_row = calloc((size_t)h, sizeof *pass_row), total = 0;
    cov_cols_t cols, *cc = &cols;
    int lw = w, lh = h, level = 0, y, it;
    cols.xa = malloc((size_t)SR_COV_SUB * (size_t)w * sizeof *cols.xa);
    cols.xb = malloc((size_t)SR_COV_SUB * (size_t)w * sizeof *cols.xb);
    cols.tx = malloc((size_t)SR_COV_SUB * (size_t)w * sizeof *cols.tx);
    if (!lin || !al || !sorted || !scale || !rscale || !share || !cov0 || !out || !pass_row || !cols.xa || !cols.xb || !cols.tx) {
        free(lin); free(al); free(sorted); free(scale); free(rscale); free(share); free(cov0); free(out); free(pass_row);
        free(cols.xa); free(cols.xb); free(cols.tx);
        return sr_fail(r, LRV_ERR_SIZE, "texture upload", "out of memory for mipmaps");
    }
    lut_init(&lut);
    for (k = 0; k < n0; k++) {
        int q;
        for (q = 0; q < 3; q++) lin[3 * k + q] = lut.lin[rgba[4 * k + q]];
        al[k] = rgba[4 * k + 3] / 255.0f;
        pass_row[k / (size_t)w] += rgba[4 * k + 3] >= 128;
    }
    for (y = 0; y < h; y++) total += pass_row[y];
    /* What level 0 shows: the area share of each row the alpha test keeps. */
    cov_cols(cc, w);
    for (y = 0; y < h; y++) scale[y] = 1.0f;
    for (y = 0; y < h; y++) {
        cov0[y] = area_coverage(al, w, h, cc, scale, y, y + 1, 1.0f);
        cov0_all += cov0[y] / h;
    }
    while (lw > 1 || lh > 1) {
        int nw = lw > 1 ? lw / 2 : 1, nh = lh > 1 ? lh / 2 : 1, x, dx = lw > 1 ? 2 : 1, dy = lh > 1 ? 2 : 1;
        size_t nn = (size_t)nw * (size_t)nh;
        /* In place: destination texel k is read from source texels >= k. */
        for (y = 0; y < nh; y++)
            for (x = 0; x < nw; x++) {
                double sa = 0.0, sc[3] = { 0.0, 0.0, 0.0 }, pc[3] = { 0.0, 0.0, 0.0 };
                int i, j, q, cnt = 0;
                for (j = 0; j < dy; j++)
                    for (i = 0; i < dx; i++) {
                        size_t p = (size_t)(dy * y + j) * (size_t)lw + (size_t)(dx * x + i);
                        sa += al[p];
                        for (q = 0; q < 3; q++) { sc[q] += (double)al[p] * lin[3 * p + q]; pc[q] += lin[3 * p + q]; }
                        cnt++;
                    }
                k = (size_t)y * (size_t)nw + (size_t)x;
                for (q = 0; q < 3; q++) lin[3 * k + q] = (float)(sa > 0.0 ? sc[q] / sa : pc[q] / cnt);
                al[k] = (float)(sa / cnt);
            }
        lw = nw;
        lh = nh;
        level++;
        cov_cols(cc, lw);
        /* Texel-count scales first (rows, or the whole level when narrow),
         * then each refined against the area the alpha test keeps. */
        if (lw >= SR_COV_ROW) {
            int span = h / lh;                   /* level-0 rows per row of this level */
            for (y = 0; y < lh; y++) {
                uint32_t pr = 0;
                int j;
                share[y] = 0.0;
                for (j = 0; j < span; j++) {
                    pr += pass_row[y * span + j];
                    share[y] += cov0[y * span + j] / span;
                }
                scale[y] = coverage_scale(al + (size_t)y * (size_t)lw, (size_t)lw, (double)pr / ((double)span * w), sorted);
            }
            /* Each row alone (its neighbours scaled alike), then sweeps
             * against the neighbours' own scales: filtering across rows
             * couples them. */
            for (y = 0; y < lh; y++) rscale[y] = refine_scale(al, lw, lh, cc, NULL, y, y + 1, scale[y], share[y], 3.0, 12);
            for (it = 0; it < SR_COV_SWEEPS; it++)
                for (y = 0; y < lh; y++) rscale[y] = refine_scale(al, lw, lh, cc, rscale, y, y + 1, rscale[y], share[y], 0.5, 8);
        } else {
            float s0 = coverage_scale(al, nn, (double)total / (double)n0, sorted);
            for (y = 0; y < lh; y++) scale[y] = s0;
            s0 = refine_scale(al, lw, lh, cc, NULL, 0, lh, s0, cov0_all, 3.0, 12);
            for (y = 0; y < lh; y++) rscale[y] = s0;
        }
        for (k = 0; k < nn; k++) {
            float a = al[k] * rscale[k / (size_t)lw];
            int q;
            for (q = 0; q < 3; q++) out[4 * k + q] = lut_encode(&lut, lin[3 * k + q]);
            out[4 * k + 3] = (uint8_t)((a >= 1.0f ? 1.0f : a) * 255.0f + 0.5f);
        }
        glTexImage2D(GL_TEXTURE_2D, level, GL_SRGB8_ALPHA8, lw, lh, 0, GL_RGBA, GL_UNSIGNED_BYTE, out);
    }
    free(lin); free(al); free(sorted); free(scale); free(rscale); free(share); free(cov0); free(out); free(pass_row);
    free(cols.xa); free(cols.xb); free(cols.tx);
    return LRV_OK;
}

lrv_status_t sr_make_texture(sim_renderer_t *r, const uint8_t *rgba, int w, int h, unsigned *name)
{
    GLuint t = 0;
    lrv_status_t st = LRV_OK;
    size_t k, np = (size_t)w * (size_t)h;
    int holes = 0;
    for (k = 0; k < np && !holes; k++) holes = rgba[4 * k + 3] != 255;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    if (holes) st = upload_alpha_mips(r, rgba, w, h);
    else glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glBindTexture(GL_TEXTURE_2D, 0);
    if (st == LRV_OK) st = sr_gl_check(r, "texture upload");
    if (st != LRV_OK) {
        glDeleteTextures(1, &t);
        return st;
    }
    *name = t;
    return LRV_OK;
}

/* ---- teardown ---------------------------------------------------------------- */

static void del_prog(sim_render_prog_t *p)
{
    if (p->prog) glDeleteProgram(p->prog);
    p->prog = 0;
}

void sr_delete_scene_gl(sim_renderer_t *r)
{
    int m;
    for (m = 0; m < SIM_MAT_COUNT; m++)
        if (r->tex[m]) {
            glDeleteTextures(1, &r->tex[m]);
            r->tex[m] = 0;
        }
    if (r->vbo) glDeleteBuffers(1, &r->vbo);
    if (r->ibo) glDeleteBuffers(1, &r->ibo);
    r->vbo = r->ibo = 0;
}

void sr_delete_gl(sim_renderer_t *r)
{
    GLuint rbs[6];
    int i;
    sr_delete_scene_gl(r);
    for (i = 0; i < 2; i++) {
        del_prog(&r->p_gt[i]);
        del_prog(&r->p_shadow[i]);
    }
    del_prog(&r->p_color);
    del_prog(&r->p_sky);
    if (r->vs_scene) glDeleteShader(r->vs_scene);
    if (r->vao) glDeleteVertexArrays(1, &r->vao);
    if (r->vao_empty) glDeleteVertexArrays(1, &r->vao_empty);
    if (r->tex_grey) glDeleteTextures(1, &r->tex_grey);
    if (r->tex_shadow) glDeleteTextures(1, &r->tex_shadow);
    if (r->fbo_color) glDeleteFramebuffers(1, &r->fbo_color);
    if (r->fbo_gt) glDeleteFramebuffers(1, &r->fbo_gt);
    if (r->fbo_shadow) glDeleteFramebuffers(1, &r->fbo_shadow);
    rbs[0] = r->rb_color; rbs[1] = r->rb_depth; rbs[2] = r->rb_gt_depth;
    rbs[3] = r->rb_gt_id; rbs[4] = r->rb_gt_mat; rbs[5] = r->rb_gt_cls;
    for (i = 0; i < 6; i++)
        if (rbs[i]) glDeleteRenderbuffers(1, &rbs[i]);
    r->vs_scene = r->vao = r->vao_empty = r->tex_grey = r->tex_shadow = 0;
    r->fbo_color = r->fbo_gt = r->fbo_shadow = 0;
    r->rb_color = r->rb_depth = r->rb_gt_depth = r->rb_gt_id = r->rb_gt_mat = r->rb_gt_cls = 0;
}
