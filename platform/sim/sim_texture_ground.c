/* sim_texture_ground.c - the ground textures: grass, dirt, gravel, pavement,
 * leaf litter, mud.  512 px covering SIM_GROUND_TEX_M (6.25 mm per pixel).
 *
 * Each is built the way the surface looks from a metre or two: a base tone
 * with fBm patchiness at 0.3-1.6 m, structure at its own scale (blades of
 * 4-17 cm, pebbles of 1-5 cm, leaves of 3-8 cm, aggregate of 2 cm, cracks),
 * relief shading and a fine grain. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_texture_internal.h"

static float urand(tex_ctx_t *x, float lo, float hi) { return (float)sim_rng_range(&x->r, lo, hi); }

/* Periodic fBm at pixel (px, py) of an n-pixel texture, period cells. */
static float pfbm(int n, float px, float py, int period, int oct, uint32_t salt)
{
    return (float)sim_noise_fbm2p((double)px / n * period, (double)py / n * period, period, oct, 0.5, salt);
}

static void set_px(canvas_t *c, int x, int y, const float rgb[3])
{
    size_t p = (size_t)y * (size_t)c->n + (size_t)x;
    c->rgb[3 * p] = rgb[0];
    c->rgb[3 * p + 1] = rgb[1];
    c->rgb[3 * p + 2] = rgb[2];
    c->a[p] = 1.0f;
}

static void mul_px(canvas_t *c, int x, int y, float f)
{
    size_t p = (size_t)y * (size_t)c->n + (size_t)x;
    c->rgb[3 * p] *= f;
    c->rgb[3 * p + 1] *= f;
    c->rgb[3 * p + 2] *= f;
}

/* Two-tone fBm base. */
static void base_two_tone(canvas_t *c, const float a[3], const float b[3], int period, float contrast, uint32_t salt)
{
    int n = c->n, px, py;
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            float t = clampf(0.5f + contrast * pfbm(n, (float)px, (float)py, period, 5, salt), 0.0f, 1.0f), col[3];
            mix3(a, b, t, col);
            set_px(c, px, py, col);
        }
}

void tex_grass(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, pass, k, count;
    float lmin = 10.0f, lmax = 26.0f, wmin = 1.2f, wmax = 2.2f, cover = 2.4f, dead = 0.12f;
    float soil[3], dry[3] = { 0.60f, 0.54f, 0.37f };
    switch (x->biome) {
    case SIM_BIOME_FOREST: lmin = 4.0f; lmax = 11.0f; wmin = 1.0f; wmax = 1.8f; cover = 3.0f; dead = 0.08f; break;
    case SIM_BIOME_SCRUB: lmin = 12.0f; lmax = 28.0f; wmin = 1.0f; wmax = 1.7f; cover = 1.7f; dead = 0.55f; break;
    case SIM_BIOME_PARK: lmin = 6.0f; lmax = 13.0f; wmin = 1.2f; wmax = 2.0f; cover = 3.2f; dead = 0.05f; break;
    case SIM_BIOME_HILLS: lmin = 10.0f; lmax = 24.0f; wmin = 1.1f; wmax = 2.0f; cover = 2.6f; dead = 0.3f; break;
    default: break;
    }
    mix3(x->bp->rgb[SIM_MAT_DIRT][1], x->c0, 0.35f, soil);
    scale3(soil, 0.55f, soil);
    base_two_tone(c, soil, x->bp->rgb[SIM_MAT_DIRT][1], 4, 0.5f, x->salt);
    count = (int)(cover * (float)(n * n) / (0.5f * (lmin + lmax) * 0.5f * (wmin + wmax)));
    /* Shaded blades underneath, sunlit blades on top. */
    for (pass = 0; pass < 2; pass++) {
        int m = pass == 0 ? count : count / 2;
        for (k = 0; k < m; k++) {
            float px = urand(x, 0.0f, (float)n), py = urand(x, 0.0f, (float)n);
            float dir = (float)(2.0 * 3.14159265) * pfbm(n, px, py, 2, 2, x->salt + 9u) + urand(x, -1.2f, 1.2f);
            float len = urand(x, lmin, lmax), w = urand(x, wmin, wmax);
            float patch = clampf(0.5f + 1.2f * pfbm(n, px, py, 4, 3, x->salt + 5u), 0.0f, 1.0f);
            float t = clampf(patch + urand(x, -0.3f, 0.3f), 0.0f, 1.0f), b, tip[3], root[3];
            mix3(x->c0, x->c1, t, tip);
            if (urand(x, 0.0f, 1.0f) < dead) mix3(tip, dry, urand(x, 0.5f, 1.0f), tip);
            b = pass == 0 ? urand(x, 0.55f, 0.9f) : urand(x, 0.9f, 1.25f);
            scale3(tip, b, tip);
            scale3(tip, 0.6f, root);
            canvas_line(c, px, py, px + len * cosf(dir), py + len * sinf(dir), w, 0.45f * w, root, tip, 1.0f);
        }
    }
    canvas_tone(c, 2, 3, 0.10f, x->salt + 21u);
    canvas_grain(c, 0.04f, x->salt + 22u);
}

void tex_dirt(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, k, px, py;
    float peb[3];
    base_two_tone(c, x->c0, x->c1, 3, 1.1f, x->salt);
    /* Clods and crumbs: relief at 10-40 cm and 1-3 cm. */
    canvas_emboss(c, 8, 4, 1.1f, x->salt + 1u);
    canvas_emboss(c, 48, 2, 0.9f, x->salt + 8u);
    canvas_tone(c, 16, 2, 0.08f, x->salt + 2u);
    if (x->biome == SIM_BIOME_SCRUB || x->biome == SIM_BIOME_HILLS) {
        /* Dry ground: a network of fine cracks. */
        for (py = 0; py < n; py++)
            for (px = 0; px < n; px++) {
                sim_worley_t wv;
                float e, mask;
                sim_noise_worley2p((double)px / n * 7.0, (double)py / n * 7.0, 7, 0.9, x->salt + 3u, &wv);
                e = (float)(wv.f2 - wv.f1);
                mask = clampf(0.5f + 1.5f * pfbm(n, (float)px, (float)py, 2, 2, x->salt + 4u), 0.0f, 1.0f);
                if (e < 0.05f) mul_px(c, px, py, 1.0f - 0.35f * mask * (1.0f - e / 0.05f));
            }
    }
    /* Pebbles with a shadow. */
    mix3(x->bp->rgb[SIM_MAT_GRAVEL][0], x->c1, 0.3f, peb);
    for (k = 0; k < 700; k++) {
        float px2 = urand(x, 0.0f, (float)n), py2 = urand(x, 0.0f, (float)n), r = urand(x, 1.2f, 4.0f), col[3], sh[3];
        scale3(peb, urand(x, 0.75f, 1.25f), col);
        scale3(x->c1, 0.55f, sh);
        canvas_ellipse(c, px2 + 0.8f, py2 + 0.8f, r * 1.1f, r * 0.9f, 0.0f, sh, 0.5f, 0.0f, 0.0f);
        canvas_ellipse(c, px2, py2, r, r * urand(x, 0.6f, 1.0f), urand(x, 0.0f, 3.14f), col, 1.0f, 0.35f, 0.0f);
    }
    if (x->biome == SIM_BIOME_FOREST || x->biome == SIM_BIOME_MEADOW) {
        /* Bits of leaf and twig. */
        for (k = 0; k < 160; k++) {
            float px2 = urand(x, 0.0f, (float)n), py2 = urand(x, 0.0f, (float)n), a = urand(x, 0.0f, 6.28f), col[3];
            mix3(x->bp->rgb[SIM_MAT_LEAF_LITTER][0], x->bp->rgb[SIM_MAT_LEAF_LITTER][1], urand(x, 0.0f, 1.0f), col);
            scale3(col, urand(x, 0.6f, 1.0f), col);
            if (k % 3 == 0) {
                float l = urand(x, 8.0f, 30.0f);
                canvas_line(c, px2, py2, px2 + l * cosf(a), py2 + l * sinf(a), 1.4f, 1.0f, col, col, 0.9f);
            } else {
                canvas_ellipse(c, px2, py2, urand(x, 3.0f, 6.0f), urand(x, 1.5f, 3.0f), a, col, 0.85f, 0.2f, 0.0f);
            }
        }
    }
    canvas_grain(c, 0.05f, x->salt + 6u);
}

/* One layer of stones from Worley cells; fills pixels not yet stone. */
static void stone_layer(canvas_t *c, tex_ctx_t *x, int period, float radius, uint8_t *is_stone, uint32_t salt)
{
    int n = c->n, px, py;
    const float *g0 = x->bp->rgb[SIM_MAT_GRAVEL][0], *g1 = x->bp->rgb[SIM_MAT_GRAVEL][1];
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            sim_worley_t wv;
            float rr, col[3], lit, rim, t, b;
            size_t p = (size_t)py * (size_t)n + (size_t)px;
            if (is_stone[p]) continue;
            sim_noise_worley2p(((double)px + 0.5) / n * period, ((double)py + 0.5) / n * period, period, 0.8, salt, &wv);
            rr = radius * (0.75f + 0.5f * (float)((wv.id >> 4) & 255u) / 255.0f);
            if (wv.f1 > rr) continue;
            t = (float)(wv.id & 255u) / 255.0f;
            b = 0.72f + 0.56f * (float)((wv.id >> 12) & 255u) / 255.0f;
            mix3(g0, g1, t, col);
            if (((wv.id >> 20) & 7u) == 0) mix3(col, x->bp->rgb[SIM_MAT_DIRT][0], 0.6f, col);   /* brown stones */
            if (((wv.id >> 20) & 7u) == 1) scale3(col, 1.25f, col);                              /* pale quartz */
            lit = (float)(-(wv.dx + wv.dy) * 0.7071 / rr);
            rim = (float)(wv.f1 / rr);
            scale3(col, b * (1.0f + 0.28f * lit) * (1.0f - 0.35f * rim * rim * rim * rim), col);
            set_px(c, px, py, col);
            is_stone[p] = 1;
        }
}

void tex_gravel(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n;
    float fines[3];
    uint8_t *is_stone = calloc((size_t)n * (size_t)n, 1);
    scale3(x->bp->rgb[SIM_MAT_GRAVEL][1], 0.5f, fines);
    base_two_tone(c, fines, x->bp->rgb[SIM_MAT_DIRT][1], 8, 0.5f, x->salt);
    if (is_stone) {
        stone_layer(c, x, 52, 0.42f, is_stone, x->salt + 1u);
        stone_layer(c, x, 100, 0.40f, is_stone, x->salt + 2u);
        stone_layer(c, x, 170, 0.38f, is_stone, x->salt + 3u);
        free(is_stone);
    }
    canvas_tone(c, 4, 3, 0.06f, x->salt + 4u);
    canvas_grain(c, 0.04f, x->salt + 5u);
}

void tex_pavement(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, px, py;
    base_two_tone(c, x->c0, x->c1, 2, 0.35f, x->salt);
    canvas_tone(c, 8, 3, 0.04f, x->salt + 1u);
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            sim_worley_t wv;
            float f, crack, mask, stain;
            /* Aggregate: 2-3 px chips of lighter and darker stone. */
            sim_noise_worley2p(((double)px + 0.5) / n * 180.0, ((double)py + 0.5) / n * 180.0, 180, 0.9, x->salt + 2u, &wv);
            f = 1.0f;
            if (wv.f1 < 0.38) f = 0.84f + 0.34f * (float)(wv.id & 255u) / 255.0f;
            /* Hairline cracks in some places, tar stains in others. */
            sim_noise_worley2p((double)px / n * 3.0, (double)py / n * 3.0, 3, 1.0, x->salt + 3u, &wv);
            crack = (float)(wv.f2 - wv.f1);
            mask = pfbm(n, (float)px, (float)py, 2, 3, x->salt + 4u);
            if (mask > 0.15f && crack < 0.012f) f *= 0.55f + 0.45f * crack / 0.012f;
            stain = pfbm(n, (float)px, (float)py, 3, 4, x->salt + 5u);
            if (stain > 0.3f) f *= 1.0f - 0.14f * smoothf(0.3f, 0.5f, stain);
            mul_px(c, px, py, f);
        }
    canvas_grain(c, 0.05f, x->salt + 6u);
}

void tex_leaf_litter(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, k, count;
    float soil[3];
    static const float extra[3][3] = { { 0.62f, 0.48f, 0.22f }, { 0.30f, 0.22f, 0.15f }, { 0.55f, 0.30f, 0.16f } };
    scale3(x->c1, 0.42f, soil);
    base_two_tone(c, soil, x->bp->rgb[SIM_MAT_DIRT][1], 4, 0.5f, x->salt);
    count = (int)(2.6f * (float)(n * n) / (3.14159f * 8.5f * 4.0f));
    for (k = 0; k < count; k++) {
        float px = urand(x, 0.0f, (float)n), py = urand(x, 0.0f, (float)n), rx = urand(x, 5.0f, 12.0f), col[3];
        float q = urand(x, 0.0f, 1.0f);
        if (q < 0.4f) mix3(x->c0, x->c1, urand(x, 0.0f, 1.0f), col);
        else if (q < 0.6f) memcpy(col, x->c0, sizeof col);
        else if (q < 0.75f) memcpy(col, extra[0], sizeof col);
        else if (q < 0.9f) memcpy(col, extra[1], sizeof col);
        else memcpy(col, extra[2], sizeof col);
        mix3(col, x->c0, 0.35f, col);
        scale3(col, urand(x, 0.65f, 1.15f), col);
        canvas_ellipse(c, px, py, rx, rx * urand(x, 0.35f, 0.6f), urand(x, 0.0f, 6.28f), col, 1.0f, 0.25f, 0.22f);
    }
    for (k = 0; k < 70; k++) {
        float px = urand(x, 0.0f, (float)n), py = urand(x, 0.0f, (float)n), a = urand(x, 0.0f, 6.28f), l = urand(x, 15.0f, 60.0f);
        float col[3] = { 0.26f, 0.20f, 0.14f };
        canvas_line(c, px, py, px + l * cosf(a), py + l * sinf(a), urand(x, 1.0f, 2.6f), 1.0f, col, col, 1.0f);
    }
    canvas_tone(c, 2, 3, 0.10f, x->salt + 1u);
    canvas_grain(c, 0.04f, x->salt + 2u);
}

void tex_mud(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, k, px, py;
    float straw[3] = { 0.50f, 0.45f, 0.30f };
    base_two_tone(c, x->c0, x->c1, 3, 1.0f, x->salt);
    /* Trodden lumps at two scales. */
    canvas_emboss(c, 6, 3, 0.9f, x->salt + 1u);
    canvas_emboss(c, 24, 2, 0.7f, x->salt + 7u);
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            float wet = pfbm(n, (float)px, (float)py, 4, 3, x->salt + 2u), pud = pfbm(n, (float)px, (float)py, 2, 3, x->salt + 3u);
            size_t p = (size_t)py * (size_t)n + (size_t)px;
            float s = smoothf(0.15f, 0.45f, wet), d = smoothf(0.35f, 0.5f, pud), y;
            int q;
            /* Wet sheen: lighter and greyer; standing water: dark and smooth. */
            y = 0.299f * c->rgb[3 * p] + 0.587f * c->rgb[3 * p + 1] + 0.114f * c->rgb[3 * p + 2];
            for (q = 0; q < 3; q++) {
                float v = c->rgb[3 * p + q];
                v = v + s * (1.15f * (0.6f * v + 0.4f * y) - v);
                v = v * (1.0f - 0.25f * d);
                c->rgb[3 * p + q] = v;
            }
        }
    for (k = 0; k < 450; k++) {
        float px2 = urand(x, 0.0f, (float)n), py2 = urand(x, 0.0f, (float)n), col[3];
        scale3(x->c0, urand(x, 0.7f, 1.3f), col);
        canvas_ellipse(c, px2, py2, urand(x, 1.5f, 4.0f), urand(x, 1.0f, 2.5f), urand(x, 0.0f, 3.14f), col, 0.9f, 0.4f, 0.0f);
    }
    for (k = 0; k < 90; k++) {
        float px2 = urand(x, 0.0f, (float)n), py2 = urand(x, 0.0f, (float)n), a = urand(x, 0.0f, 6.28f), l = urand(x, 6.0f, 20.0f), col[3];
        scale3(straw, urand(x, 0.6f, 1.0f), col);
        canvas_line(c, px2, py2, px2 + l * cosf(a), py2 + l * sinf(a), 1.2f, 0.8f, col, col, 0.8f);
    }
    canvas_grain(c, 0.04f, x->salt + 4u);
}
