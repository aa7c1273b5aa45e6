/* sim_texture.c - the texture canvas, drawing primitives, the per-world look,
 * the contrast measures and the material dispatch; see sim_texture.h.  The
 * generators of the ground materials are in sim_texture_ground.c, those of
 * the obstacle surfaces in sim_texture_object.c. */
#include "sim/sim_texture.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_noise.h"
#include "sim/sim_texture_internal.h"

/* ---- canvas ------------------------------------------------------------------- */

lrv_status_t canvas_init(canvas_t *c, int n, int wrap_y)
{
    size_t np = (size_t)n * (size_t)n;
    c->n = n;
    c->wrap_y = wrap_y;
    c->rgb = calloc(np * 3u, sizeof *c->rgb);
    c->a = calloc(np, sizeof *c->a);
    if (!c->rgb || !c->a) { canvas_free(c); return LRV_ERR_SIZE; }
    return LRV_OK;
}

void canvas_free(canvas_t *c)
{
    free(c->rgb);
    free(c->a);
    c->rgb = NULL;
    c->a = NULL;
}

void canvas_fill(canvas_t *c, const float rgb[3], float alpha)
{
    size_t k, np = (size_t)c->n * (size_t)c->n;
    for (k = 0; k < np; k++) {
        c->rgb[3 * k] = rgb[0];
        c->rgb[3 * k + 1] = rgb[1];
        c->rgb[3 * k + 2] = rgb[2];
        c->a[k] = alpha;
    }
}

/* Blends rgb into pixel (x, y) with weight k (wraps x; wraps or clips y). */
void canvas_put(canvas_t *c, int x, int y, const float rgb[3], float k)
{
    size_t p;
    int n = c->n;
    if (k <= 0.0f) return;
    if (k > 1.0f) k = 1.0f;
    x = ((x % n) + n) % n;
    if (c->wrap_y) y = ((y % n) + n) % n;
    else if (y < 0 || y >= n) return;
    p = (size_t)y * (size_t)n + (size_t)x;
    c->rgb[3 * p] += (rgb[0] - c->rgb[3 * p]) * k;
    c->rgb[3 * p + 1] += (rgb[1] - c->rgb[3 * p + 1]) * k;
    c->rgb[3 * p + 2] += (rgb[2] - c->rgb[3 * p + 2]) * k;
    c->a[p] = 1.0f - (1.0f - c->a[p]) * (1.0f - k);
}

/* Antialiased tapered line, colour graded from rgb0 at (x0, y0) to rgb1. */
void canvas_line(canvas_t *c, float x0, float y0, float x1, float y1, float w0, float w1, const float rgb0[3],
                 const float rgb1[3], float opacity)
{
    float pad = 0.5f * fmaxf(w0, w1) + 1.0f;
    int xa = (int)floorf(fminf(x0, x1) - pad), xb = (int)ceilf(fmaxf(x0, x1) + pad);
    int ya = (int)floorf(fminf(y0, y1) - pad), yb = (int)ceilf(fmaxf(y0, y1) + pad);
    float dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
    int x, y;
    for (y = ya; y <= yb; y++)
        for (x = xa; x <= xb; x++) {
            float px = (float)x + 0.5f, py = (float)y + 0.5f, t = 0.0f, qx, qy, d, hw, cov, col[3];
            if (l2 > 1e-9f) t = clampf(((px - x0) * dx + (py - y0) * dy) / l2, 0.0f, 1.0f);
            qx = x0 + t * dx - px;
            qy = y0 + t * dy - py;
            d = sqrtf(qx * qx + qy * qy);
            hw = 0.5f * (w0 + (w1 - w0) * t);
            cov = clampf(hw + 0.5f - d, 0.0f, 1.0f);
            if (cov <= 0.0f) continue;
            col[0] = rgb0[0] + (rgb1[0] - rgb0[0]) * t;
            col[1] = rgb0[1] + (rgb1[1] - rgb0[1]) * t;
            col[2] = rgb0[2] + (rgb1[2] - rgb0[2]) * t;
            canvas_put(c, x, y, col, cov * opacity);
        }
}

/* Antialiased filled ellipse; shade > 0 lights the side towards (-1, -1)
 * and darkens the far side (a rounded object under a high light); rib > 0
 * draws a darker midrib along the long axis. */
void canvas_ellipse(canvas_t *c, float cx, float cy, float rx, float ry, float ang, const float rgb[3], float opacity,
                    float shade, float rib)
{
    float ca = cosf(ang), sa = sinf(ang), R = fmaxf(rx, ry) + 1.0f;
    int xa = (int)floorf(cx - R), xb = (int)ceilf(cx + R), ya = (int)floorf(cy - R), yb = (int)ceilf(cy + R);
    int x, y;
    for (y = ya; y <= yb; y++)
        for (x = xa; x <= xb; x++) {
            float px = (float)x + 0.5f - cx, py = (float)y + 0.5f - cy;
            float u = (ca * px + sa * py) / rx, v = (-sa * px + ca * py) / ry;
            float r = sqrtf(u * u + v * v), edge = (1.0f - r) * fminf(rx, ry), cov, col[3], f;
            cov = clampf(edge + 0.5f, 0.0f, 1.0f);
            if (cov <= 0.0f) continue;
            f = 1.0f - shade * 0.7071f * (px + py) / R;
            if (rib > 0.0f && fabsf(v * ry) < 0.6f && fabsf(u) < 0.9f) f *= 1.0f - rib;
            col[0] = rgb[0] * f;
            col[1] = rgb[1] * f;
            col[2] = rgb[2] * f;
            canvas_put(c, x, y, col, cov * opacity);
        }
}

void mix3(const float a[3], const float b[3], float t, float out[3])
{
    out[0] = a[0] + (b[0] - a[0]) * t;
    out[1] = a[1] + (b[1] - a[1]) * t;
    out[2] = a[2] + (b[2] - a[2]) * t;
}

void scale3(const float a[3], float s, float out[3])
{
    out[0] = a[0] * s;
    out[1] = a[1] * s;
    out[2] = a[2] * s;
}

/* Multiplies every pixel by 1 + amp * (periodic fBm at period cells). */
void canvas_tone(canvas_t *c, int period, int octaves, float amp, uint32_t salt)
{
    int n = c->n, x, y;
    for (y = 0; y < n; y++)
        for (x = 0; x < n; x++) {
            double u = (double)x / n * period, v = (double)y / n * period;
            float f = 1.0f + amp * (float)sim_noise_fbm2p(u, v, period, octaves, 0.5, salt);
            size_t p = (size_t)y * (size_t)n + (size_t)x;
            c->rgb[3 * p] *= f;
            c->rgb[3 * p + 1] *= f;
            c->rgb[3 * p + 2] *= f;
        }
}

/* Relief shading of a periodic fBm height: light from (-1, -1, 1.2). */
void canvas_emboss(canvas_t *c, int period, int octaves, float amp, uint32_t salt)
{
    int n = c->n, x, y;
    float *h = malloc(sizeof(float) * (size_t)n * (size_t)n);
    if (!h) return;
    for (y = 0; y < n; y++)
        for (x = 0; x < n; x++)
            h[(size_t)y * (size_t)n + (size_t)x] =
                (float)sim_noise_fbm2p(((double)x + 0.5) / n * period, ((double)y + 0.5) / n * period, period, octaves, 0.5, salt);
    for (y = 0; y < n; y++)
        for (x = 0; x < n; x++) {
            size_t p = (size_t)y * (size_t)n + (size_t)x;
            float hx = 0.5f * (h[(size_t)y * n + (size_t)((x + 1) % n)] - h[(size_t)y * n + (size_t)((x + n - 1) % n)]);
            float hy = 0.5f * (h[(size_t)((y + 1) % n) * n + (size_t)x] - h[(size_t)((y + n - 1) % n) * n + (size_t)x]);
            float f = clampf(1.0f - amp * (hx + hy), 0.5f, 1.5f);
            c->rgb[3 * p] *= f;
            c->rgb[3 * p + 1] *= f;
            c->rgb[3 * p + 2] *= f;
        }
    free(h);
}

/* Per-pixel grain: multiplies by 1 + amp * uniform(-1, 1). */
void canvas_grain(canvas_t *c, float amp, uint32_t salt)
{
    int n = c->n, x, y;
    for (y = 0; y < n; y++)
        for (x = 0; x < n; x++) {
            float f = 1.0f + amp * ((float)(sim_hash2i(x, y, salt) >> 8) / 8388608.0f - 1.0f);
            size_t p = (size_t)y * (size_t)n + (size_t)x;
            c->rgb[3 * p] *= f;
            c->rgb[3 * p + 1] *= f;
            c->rgb[3 * p + 2] *= f;
        }
}

/* ---- look ------------------------------------------------------------------------ */

void sim_look_draw(sim_look_t *look, sim_biome_t biome, uint64_t seed)
{
    static const float paints[8][3] = {
        { 0.62f, 0.10f, 0.09f }, { 0.12f, 0.22f, 0.48f }, { 0.86f, 0.86f, 0.84f }, { 0.62f, 0.63f, 0.65f },
        { 0.10f, 0.10f, 0.11f }, { 0.16f, 0.32f, 0.22f }, { 0.72f, 0.62f, 0.40f }, { 0.35f, 0.36f, 0.40f },
    };
    sim_rng_t r;
    float g0, s0, h0;
    int m, k, pick;
    if (!look) return;
    sim_rng_seed(&r, seed, 0x100cull + (uint64_t)biome);
    g0 = (float)sim_rng_range(&r, 0.93, 1.07);
    s0 = (float)sim_rng_range(&r, 0.9, 1.1);
    h0 = (float)sim_rng_range(&r, -0.05, 0.05);
    for (m = 0; m < SIM_MAT_COUNT; m++) {
        look->gain[m] = g0 * (float)sim_rng_range(&r, 0.95, 1.05);
        look->sat[m] = s0 * (float)sim_rng_range(&r, 0.94, 1.06);
        look->hue[m] = h0 + (float)sim_rng_range(&r, -0.04, 0.04);
    }
    pick = (int)sim_rng_below(&r, 8);
    for (k = 0; k < 3; k++) look->car_rgb[k] = clampf(paints[pick][k] * (float)sim_rng_range(&r, 0.92, 1.08), 0.0f, 1.0f);
    look->seed = sim_hash64(seed, 0x7e47u + (uint64_t)biome);
}

/* Brightness, saturation and hue of the look, then 8-bit sRGB. */
static void canvas_finish(const canvas_t *c, const sim_look_t *look, sim_material_t m, sim_texture_t *t)
{
    int n = c->n;
    size_t k, np = (size_t)n * (size_t)n;
    float g = look ? look->gain[m] : 1.0f, s = look ? look->sat[m] : 1.0f, h = look ? look->hue[m] : 0.0f;
    /* Rotation about the grey axis (Rodrigues). */
    float ch = cosf(h), sh = sinf(h), k3 = 0.57735027f, om = 1.0f - ch;
    float R[3][3];
    float fill[3] = { 0.0f, 0.0f, 0.0f }, wsum = 0.0f;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) R[i][j] = (i == j ? ch : 0.0f) + om * k3 * k3;
    R[0][1] -= sh * k3; R[0][2] += sh * k3;
    R[1][0] += sh * k3; R[1][2] -= sh * k3;
    R[2][0] -= sh * k3; R[2][1] += sh * k3;
    /* Transparent pixels take the mean opaque colour, so filtering does not
     * bleed a dark fringe into alpha-tested edges. */
    for (k = 0; k < np; k++)
        if (c->a[k] >= 0.5f) {
            fill[0] += c->rgb[3 * k]; fill[1] += c->rgb[3 * k + 1]; fill[2] += c->rgb[3 * k + 2];
            wsum += 1.0f;
        }
    if (wsum > 0.0f) { fill[0] /= wsum; fill[1] /= wsum; fill[2] /= wsum; }
    for (k = 0; k < np; k++) {
        float in[3], y, out[3];
        int q;
        float a = c->a[k];
        for (q = 0; q < 3; q++) in[q] = a >= 0.5f ? c->rgb[3 * k + q] : fill[q];
        y = 0.299f * in[0] + 0.587f * in[1] + 0.114f * in[2];
        for (q = 0; q < 3; q++) in[q] = y + s * (in[q] - y);
        for (q = 0; q < 3; q++) out[q] = g * (R[q][0] * in[0] + R[q][1] * in[1] + R[q][2] * in[2]);
        for (q = 0; q < 3; q++) t->rgba[4 * k + q] = (uint8_t)(clampf(out[q], 0.0f, 1.0f) * 255.0f + 0.5f);
        t->rgba[4 * k + 3] = (uint8_t)(clampf(a, 0.0f, 1.0f) * 255.0f + 0.5f);
    }
}

/* ---- dispatch --------------------------------------------------------------------------- */

uint16_t sim_texture_size(sim_material_t m)
{
    if ((int)m <= SIM_MAT_NONE || m >= SIM_MAT_COUNT) return 0;
    return m <= SIM_MAT_MUD ? 512u : 256u;
}

float sim_texture_metres(sim_material_t m)
{
    switch (m) {
    case SIM_MAT_GRASS: case SIM_MAT_DIRT: case SIM_MAT_GRAVEL: case SIM_MAT_PAVEMENT:
    case SIM_MAT_LEAF_LITTER: case SIM_MAT_MUD:
        return SIM_GROUND_TEX_M;
    case SIM_MAT_SCRUB: return 1.5f;
    case SIM_MAT_TALL_GRASS: return 1.0f;
    case SIM_MAT_FOLIAGE: return 1.2f;
    case SIM_MAT_ROCK: return 1.5f;
    case SIM_MAT_BARK: case SIM_MAT_LOG_WOOD: case SIM_MAT_BRICK: case SIM_MAT_FENCE_WOOD: return 1.0f;
    case SIM_MAT_CAR_PAINT: return 4.0f;
    case SIM_MAT_GLASS: return 1.0f;
    default: return 0.0f;
    }
}

lrv_status_t sim_texture_generate(sim_texture_t *t, sim_material_t m, sim_biome_t biome, const sim_look_t *look)
{
    const sim_biome_params_t *bp = sim_biome_params(biome);
    tex_ctx_t x;
    canvas_t c;
    int n;
    lrv_status_t st;
    if (!t || !bp || (int)m <= SIM_MAT_NONE || m >= SIM_MAT_COUNT) return LRV_ERR_ARG;
    n = sim_texture_size(m);
    st = canvas_init(&c, n, !(m == SIM_MAT_SCRUB || m == SIM_MAT_TALL_GRASS));
    if (st != LRV_OK) return st;
    x.bp = bp;
    x.biome = biome;
    x.look = look;
    x.m = m;
    memcpy(x.c0, bp->rgb[m][0], sizeof x.c0);
    memcpy(x.c1, bp->rgb[m][1], sizeof x.c1);
    sim_rng_seed(&x.r, look ? look->seed : 0x5eedu, (uint64_t)m * 7919u + 13u);
    x.salt = (uint32_t)sim_rng_u64(&x.r);
    switch (m) {
    case SIM_MAT_GRASS: tex_grass(&c, &x); break;
    case SIM_MAT_DIRT: tex_dirt(&c, &x); break;
    case SIM_MAT_GRAVEL: tex_gravel(&c, &x); break;
    case SIM_MAT_PAVEMENT: tex_pavement(&c, &x); break;
    case SIM_MAT_LEAF_LITTER: tex_leaf_litter(&c, &x); break;
    case SIM_MAT_MUD: tex_mud(&c, &x); break;
    case SIM_MAT_BARK: tex_bark(&c, &x, 0); break;
    case SIM_MAT_LOG_WOOD: tex_bark(&c, &x, 1); break;
    case SIM_MAT_FOLIAGE: tex_foliage(&c, &x); break;
    case SIM_MAT_SCRUB: tex_scrub(&c, &x); break;
    case SIM_MAT_TALL_GRASS: tex_tall_grass(&c, &x); break;
    case SIM_MAT_ROCK: tex_rock(&c, &x); break;
    case SIM_MAT_BRICK: tex_brick(&c, &x); break;
    case SIM_MAT_CAR_PAINT: tex_car_paint(&c, &x); break;
    case SIM_MAT_FENCE_WOOD: tex_fence_wood(&c, &x); break;
    case SIM_MAT_GLASS: tex_glass(&c, &x); break;
    default: break;
    }
    t->rgba = malloc((size_t)n * (size_t)n * 4u);
    if (!t->rgba) { canvas_free(&c); return LRV_ERR_SIZE; }
    t->width = (uint16_t)n;
    t->height = (uint16_t)n;
    canvas_finish(&c, look, m, t);
    canvas_free(&c);
    return LRV_OK;
}

/* ---- measures ------------------------------------------------------------------------------ */

lrv_status_t sim_texture_contrast(const sim_texture_t *t, int patch, float *mean_std, float *mean_luma, float *opaque_share)
{
    int tx, ty, x, y, tiles = 0;
    double sum_std = 0.0, sum_l = 0.0, n_op = 0.0;
    if (!t || !t->rgba || patch < 2 || t->width < patch || t->height < patch) return LRV_ERR_ARG;
    for (ty = 0; ty + patch <= t->height; ty += patch)
        for (tx = 0; tx + patch <= t->width; tx += patch) {
            double s = 0.0, s2 = 0.0;
            int cnt = 0;
            for (y = ty; y < ty + patch; y++)
                for (x = tx; x < tx + patch; x++) {
                    const uint8_t *p = &t->rgba[4 * ((size_t)y * t->width + (size_t)x)];
                    double l;
                    if (p[3] < 128) continue;
                    l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
                    s += l; s2 += l * l; cnt++;
                }
            n_op += cnt;
            sum_l += s;
            if (2 * cnt < patch * patch) continue;
            sum_std += sqrt(fmax(0.0, s2 / cnt - (s / cnt) * (s / cnt)));
            tiles++;
        }
    if (mean_std) *mean_std = tiles ? (float)(sum_std / tiles) : 0.0f;
    if (mean_luma) *mean_luma = n_op > 0.0 ? (float)(sum_l / n_op) : 0.0f;
    if (opaque_share) *opaque_share = (float)(n_op / ((double)t->width * t->height));
    return LRV_OK;
}

lrv_status_t sim_texture_mean_rgb(const sim_texture_t *t, float rgb[3])
{
    size_t k, np;
    double s[3] = { 0.0, 0.0, 0.0 }, n = 0.0;
    if (!t || !t->rgba || !rgb) return LRV_ERR_ARG;
    np = (size_t)t->width * t->height;
    for (k = 0; k < np; k++) {
        if (t->rgba[4 * k + 3] < 128) continue;
        s[0] += t->rgba[4 * k]; s[1] += t->rgba[4 * k + 1]; s[2] += t->rgba[4 * k + 2];
        n += 1.0;
    }
    if (n == 0.0) { rgb[0] = rgb[1] = rgb[2] = 0.0f; return LRV_OK; }
    rgb[0] = (float)(s[0] / n / 255.0);
    rgb[1] = (float)(s[1] / n / 255.0);
    rgb[2] = (float)(s[2] / n / 255.0);
    return LRV_OK;
}
