/* sim_texture_object.c - textures of obstacle surfaces: bark and log wood,
 * foliage, dry scrub and tall grass (alpha-tested cards), rock, brick, car
 * paint, fence wood and glass.  256 px; repeat sizes in sim_texture_metres(). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_texture_internal.h"

static float urand(tex_ctx_t *x, float lo, float hi) { return (float)sim_rng_range(&x->r, lo, hi); }

static size_t pix(const canvas_t *c, int x, int y) { return (size_t)y * (size_t)c->n + (size_t)x; }

static void set_px(canvas_t *c, int x, int y, const float rgb[3])
{
    size_t p = pix(c, x, y);
    c->rgb[3 * p] = rgb[0];
    c->rgb[3 * p + 1] = rgb[1];
    c->rgb[3 * p + 2] = rgb[2];
    c->a[p] = 1.0f;
}

static float pfbm(int n, float px, float py, int period, int oct, uint32_t salt)
{
    return (float)sim_noise_fbm2p((double)px / n * period, (double)py / n * period, period, oct, 0.5, salt);
}

/* Bark: fissures along v (up the trunk; along the axis of a log, whose
 * frustum maps v the same way); log wood is greyer and mossy. */
void tex_bark(canvas_t *c, tex_ctx_t *x, int log)
{
    int n = c->n, px, py;
    float dark[3], lichen[3] = { 0.52f, 0.56f, 0.44f }, moss[3] = { 0.30f, 0.40f, 0.18f };
    scale3(x->c1, 0.55f, dark);
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            float a = (float)px / n, b = (float)py / n, f, groove, tone, col[3], li;
            f = (float)sim_noise_fbm2pxy(a * (log ? 10.0 : 12.0), b * 2.0, log ? 10 : 12, 2, 4, 0.5, x->salt);
            groove = smoothf(0.0f, 0.14f, fabsf(f));
            tone = clampf(0.5f + 0.9f * pfbm(n, (float)px, (float)py, 4, 4, x->salt + 1u), 0.0f, 1.0f);
            mix3(x->c0, x->c1, tone, col);
            mix3(dark, col, groove, col);
            scale3(col, 0.85f + 0.3f * groove * groove, col);
            li = pfbm(n, (float)px, (float)py, 5, 3, x->salt + 2u);
            if (log) mix3(col, moss, 0.7f * smoothf(0.1f, 0.35f, li), col);
            else if (x->biome != SIM_BIOME_SCRUB) mix3(col, lichen, 0.5f * smoothf(0.35f, 0.55f, li), col);
            set_px(c, px, py, col);
        }
    canvas_grain(c, 0.05f, x->salt + 3u);
}

void tex_foliage(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, k, count;
    float shade[3];
    scale3(x->c0, 0.32f, shade);
    canvas_fill(c, shade, 1.0f);
    canvas_tone(c, 4, 3, 0.3f, x->salt);
    count = (int)(3.0f * (float)(n * n) / (3.14159f * 5.5f * 2.6f));
    for (k = 0; k < count; k++) {
        float px = urand(x, 0.0f, (float)n), py = urand(x, 0.0f, (float)n), rx = urand(x, 3.5f, 7.5f), col[3];
        /* Sunlit clusters and shaded hollows at the scale of a branch. */
        float cl = clampf(0.55f + 1.1f * pfbm(n, px, py, 4, 3, x->salt + 1u), 0.15f, 1.0f);
        mix3(x->c0, x->c1, urand(x, 0.0f, 1.0f), col);
        scale3(col, cl * urand(x, 0.7f, 1.3f), col);
        canvas_ellipse(c, px, py, rx, rx * urand(x, 0.4f, 0.6f), urand(x, 0.0f, 6.28f), col, 1.0f, 0.3f, 0.15f);
    }
    canvas_grain(c, 0.04f, x->salt + 2u);
}

/* Dry scrub card, mapped once across the card (u 0..1, v 0 at the foot): a
 * tangle of twigs fanning out of the root crown, cut to a ragged dome so the
 * card has the outline of a shrub.  Growth uses an explicit, bounded stack. */
void tex_scrub(canvas_t *c, tex_ctx_t *x)
{
    typedef struct { float x, y, a, w; int gen; } twig_t;
    enum { MAX_TWIGS = 1600 };
    twig_t *stack = malloc(MAX_TWIGS * sizeof *stack);
    int n = c->n, top = 0, k, drawn = 0, px, py;
    float col0[3];
    canvas_fill(c, x->c0, 0.0f);
    if (!stack) return;
    for (k = 0; k < 40; k++) {
        twig_t t = { (float)n * urand(x, 0.38f, 0.62f), urand(x, 0.0f, 0.04f * n),
                     (float)(3.14159 / 2.0) + urand(x, -1.0f, 1.0f), urand(x, 2.5f, 4.0f), 0 };
        stack[top++] = t;
    }
    while (top > 0 && drawn < MAX_TWIGS * 2) {
        twig_t t = stack[--top];
        float len = urand(x, 14.0f, 30.0f) * (t.gen == 0 ? 2.4f : (t.gen == 1 ? 1.4f : 1.0f)), nx, ny, col1[3];
        float shade = 0.62f + 0.1f * (float)t.gen + urand(x, -0.08f, 0.08f);
        nx = t.x + len * cosf(t.a);
        ny = t.y + len * sinf(t.a);
        mix3(x->c0, x->c1, urand(x, 0.0f, 1.0f), col0);
        scale3(col0, shade, col0);
        scale3(col0, 1.08f, col1);
        canvas_line(c, t.x, t.y, nx, ny, t.w, t.w * 0.7f, col0, col1, 1.0f);
        drawn++;
        if (t.gen < 6 && ny < 0.93f * n) {
            int kids = t.gen < 2 ? 2 : 1 + (urand(x, 0.0f, 1.0f) < 0.6f);
            for (k = 0; k < kids && top < MAX_TWIGS; k++) {
                twig_t ch = { nx, ny, t.a + urand(x, 0.25f, 0.75f) * (k == 0 ? 1.0f : -1.0f) + urand(x, -0.15f, 0.15f),
                              fmaxf(0.9f, t.w * 0.72f), t.gen + 1 };
                /* Twigs curve back up: real scrub grows towards the light. */
                ch.a += 0.2f * ((float)(3.14159 / 2.0) - ch.a);
                stack[top++] = ch;
            }
        } else if (urand(x, 0.0f, 1.0f) < 0.7f) {
            /* A cluster of dry leaves at the tip. */
            int q;
            for (q = 0; q < 3; q++) {
                float lc[3];
                mix3(x->c1, x->bp->rgb[SIM_MAT_LEAF_LITTER][0], 0.5f, lc);
                scale3(lc, urand(x, 0.7f, 1.05f), lc);
                canvas_ellipse(c, nx + urand(x, -4.0f, 4.0f), ny + urand(x, -4.0f, 4.0f), urand(x, 1.8f, 3.5f), urand(x, 1.0f, 1.8f),
                               urand(x, 0.0f, 6.28f), lc, 1.0f, 0.2f, 0.0f);
            }
        }
    }
    free(stack);
    /* The ragged dome. */
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            float u = ((float)px + 0.5f) / (float)n - 0.5f, v = ((float)py + 0.5f) / (float)n;
            float a = atan2f(v, u), r = sqrtf((u / 0.48f) * (u / 0.48f) + (v / 0.96f) * (v / 0.96f));
            float edge = 0.88f + 0.12f * (float)sim_noise_grad2(cosf(a) * 3.0 + 5.0, sinf(a) * 3.0, x->salt + 5u);
            if (r > edge) c->a[(size_t)py * (size_t)n + (size_t)px] = 0.0f;
        }
}

/* One blade from its root (bx, 0): four tapering segments that lean and
 * bend, graded from the shaded root colour to col, with a narrower lit
 * stripe down one side (a rounded, keeled blade under a high sun).  Returns
 * the point at height share t_at in *ax, *ay and the tip in *tx, *ty. */
static void grass_blade(canvas_t *c, float bx, float h, float w, float lean, float bend, const float col[3], float lit,
                        float t_at, float *ax, float *ay, float *tx, float *ty)
{
    float root[3], hi[3], x0 = bx, y0 = 0.0f;
    int s;
    scale3(col, 0.45f, root);
    scale3(col, lit, hi);
    *ax = bx + h * (lean * t_at + bend * t_at * t_at);
    *ay = h * t_at;
    for (s = 0; s < 4; s++) {
        float t0 = (float)s / 4.0f, t1 = (float)(s + 1) / 4.0f, y1 = h * t1, x1 = bx + h * (lean * t1 + bend * t1 * t1);
        /* Narrow at the sheath, widest at a third of its length, pointed. */
        float w0 = w * (0.55f + 1.3f * t0 - 1.75f * t0 * t0), w1 = w * (0.55f + 1.3f * t1 - 1.75f * t1 * t1), c0[3], c1[3], h0[3], h1[3];
        mix3(root, col, fminf(1.0f, 2.5f * t0), c0);
        mix3(root, col, fminf(1.0f, 2.5f * t1), c1);
        canvas_line(c, x0, y0, x1, y1, w0, w1, c0, c1, 1.0f);
        if (lit > 0.0f) {
            mix3(root, hi, fminf(1.0f, 2.5f * t0), h0);
            mix3(root, hi, fminf(1.0f, 2.5f * t1), h1);
            canvas_line(c, x0 + 0.22f * w0, y0, x1 + 0.22f * w1, y1, 0.35f * w0, 0.35f * w1, h0, h1, 1.0f);
        }
        x0 = x1;
        y0 = y1;
    }
    *tx = x0;
    *ty = y0;
}

/* A leaf arching out of a stem at (x0, y0): up and out to one side, then
 * drooping, a quadratic curve in six segments tapering to a point. */
static void grass_leaf(canvas_t *c, float x0, float y0, float side, float len, float w, const float col[3])
{
    float px = x0, py = y0, c1x = x0 + side * 0.3f * len, c1y = y0 + 0.8f * len, ex = x0 + side * len, ey = y0 + 0.45f * len;
    float dim[3];
    int s;
    scale3(col, 0.8f, dim);
    for (s = 1; s <= 6; s++) {
        float t = (float)s / 6.0f, u = 1.0f - t, tp = (float)(s - 1) / 6.0f;
        float qx = u * u * x0 + 2.0f * u * t * c1x + t * t * ex, qy = u * u * y0 + 2.0f * u * t * c1y + t * t * ey;
        canvas_line(c, px, py, qx, qy, w * (1.0f - 0.8f * tp), w * (1.0f - 0.8f * t), col, dim, 1.0f);
        px = qx;
        py = qy;
    }
}

/* Tall grass card, v = 0 at the foot: a ragged thatch of dead leaves, an
 * under-storey of short dark blades and a middle layer of shaded ones, then
 * TG_BLADES tall, nearly upright blades per metre on a near-regular 6.25 cm
 * spacing, alternately sunlit straw-green and shaded dark green, some with a
 * leaf arching off, open gaps between them and seed heads on most tips.  At
 * 5-15 m a blade is 2-0.7 px wide and the spacing 5-1.6 px: a strongly
 * periodic, high-contrast, self-similar pattern, and a clump's cards repeat
 * it at several depths (sim_world_mesh.c), so that a block matcher finds
 * many equally good, wrong blades, as it does in a real stand. */
#define TG_BLADES 16
void tex_tall_grass(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, k, q, px, py;
    float sp = (float)n / (float)TG_BLADES;
    float thatch[3], straw[3] = { 0.80f, 0.72f, 0.50f };
    canvas_fill(c, x->c1, 0.0f);
    scale3(x->c1, 0.42f, thatch);
    /* The thatch: dense dead leaves at the foot with a ragged top. */
    for (px = 0; px < n; px++) {
        float top = (float)n * (0.075f + 0.035f * pfbm(n, (float)px, 0.0f, 16, 2, x->salt + 7u));
        for (py = 0; py < n && (float)py < top; py++) {
            float col[3];
            scale3(thatch, 0.75f + 0.5f * (0.5f + pfbm(n, (float)px, (float)py, 32, 2, x->salt)), col);
            set_px(c, px, py, col);
        }
    }
    /* Under-storey: short, thin, dark blades between the tall ones. */
    for (k = 0; k < TG_BLADES; k++) {
        float bx = ((float)k + 0.5f + urand(x, -0.08f, 0.08f)) * sp, col[3], ax, ay, tx, ty;
        scale3(x->c1, urand(x, 0.34f, 0.46f), col);
        grass_blade(c, bx, (float)n * urand(x, 0.3f, 0.62f), urand(x, 2.2f, 3.2f), urand(x, -0.05f, 0.05f), urand(x, -0.06f, 0.06f), col,
                    0.0f, 0.5f, &ax, &ay, &tx, &ty);
    }
    /* A middle layer half a spacing over: thinner blades in the shade of
     * the stand, the dark between the tall ones. */
    for (k = 0; k < TG_BLADES; k++) {
        float bx = ((float)k + 0.5f + urand(x, -0.08f, 0.08f)) * sp, col[3], ax, ay, tx, ty;
        scale3(x->c1, urand(x, 0.36f, 0.48f), col);
        grass_blade(c, bx, (float)n * urand(x, 0.45f, 0.8f), urand(x, 3.0f, 4.0f), urand(x, -0.015f, 0.015f), urand(x, -0.03f, 0.03f), col,
                    0.0f, 0.5f, &ax, &ay, &tx, &ty);
    }
    /* The tall blades, alternately lit and shaded, on a near-regular spacing. */
    for (k = 0; k < TG_BLADES; k++) {
        float bx = ((float)k + urand(x, -0.08f, 0.08f)) * sp, h = (float)n * urand(x, 0.66f, 0.95f);
        float lean = urand(x, -0.015f, 0.015f), bend = urand(x, -0.03f, 0.03f), w = urand(x, 5.4f, 7.0f), col[3], ax, ay, tx, ty;
        int lit = !(k & 1);
        if (lit) {
            mix3(x->c0, straw, 0.3f, col);
            scale3(col, urand(x, 1.0f, 1.12f), col);
        } else {
            scale3(x->c1, urand(x, 0.5f, 0.62f), col);
        }
        grass_blade(c, bx, h, w, lean, bend, col, lit ? 1.22f : 1.1f, urand(x, 0.3f, 0.55f), &ax, &ay, &tx, &ty);
        if (urand(x, 0.0f, 1.0f) < 0.4f)
            grass_leaf(c, ax, ay, urand(x, 0.0f, 1.0f) < 0.5f ? -1.0f : 1.0f, urand(x, 0.1f, 0.16f) * (float)n, 0.5f * w, col);
        if (urand(x, 0.0f, 1.0f) < 0.75f) {
            /* A seed head: a narrow panicle along the tip, with spikelets. */
            float sc[3], ang = 1.5708f - atanf(lean + 2.0f * bend), L = urand(x, 12.0f, 20.0f);
            float dx = cosf(ang), dy = sinf(ang);
            scale3(straw, urand(x, 0.85f, 1.1f), sc);
            canvas_ellipse(c, tx + dx * 0.4f * L, ty + dy * 0.4f * L, L * 0.5f, 2.4f, ang, sc, 1.0f, 0.25f, 0.0f);
            for (q = 0; q < 5; q++) {
                float f = urand(x, 0.1f, 0.85f), side = (q & 1) ? 1.0f : -1.0f;
                canvas_ellipse(c, tx + dx * f * L + side * dy * 2.5f, ty + dy * f * L - side * dx * 2.5f, 2.2f, 1.2f, ang + side * 0.6f, sc,
                               1.0f, 0.2f, 0.0f);
            }
        }
    }
}

void tex_rock(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, px, py;
    float lichen_a[3] = { 0.62f, 0.62f, 0.40f }, lichen_b[3] = { 0.78f, 0.78f, 0.72f };
    int sandstone = x->biome == SIM_BIOME_SCRUB;
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            sim_worley_t wv;
            float t = clampf(0.5f + 0.8f * pfbm(n, (float)px, (float)py, 3, 6, x->salt), 0.0f, 1.0f), col[3], f = 1.0f, li;
            mix3(x->c0, x->c1, t, col);
            if (sandstone) {
                /* Bedding: bands bent by noise, and a sandy grain. */
                float band = sinf((float)py * 0.18f + 6.0f * pfbm(n, (float)px, (float)py, 2, 3, x->salt + 1u));
                f *= 1.0f + 0.1f * band;
                sim_noise_worley2p(((double)px + 0.5) / n * 110.0, ((double)py + 0.5) / n * 110.0, 110, 0.9, x->salt + 2u, &wv);
                if (wv.f1 < 0.45) f *= 0.88f + 0.24f * (float)(wv.id & 255u) / 255.0f;
            } else {
                /* Granite grains. */
                sim_noise_worley2p(((double)px + 0.5) / n * 80.0, ((double)py + 0.5) / n * 80.0, 80, 0.9, x->salt + 2u, &wv);
                if (wv.f1 < 0.42) f *= 0.8f + 0.42f * (float)(wv.id & 255u) / 255.0f;
            }
            /* A few fractures, not a network. */
            sim_noise_worley2p((double)px / n * 3.0, (double)py / n * 3.0, 3, 1.0, x->salt + 3u, &wv);
            if (wv.f2 - wv.f1 < 0.012 && pfbm(n, (float)px, (float)py, 2, 2, x->salt + 7u) > 0.2f) f *= 0.7f;
            li = pfbm(n, (float)px, (float)py, 6, 3, x->salt + 4u);
            if (li > 0.35f) mix3(col, (x->salt & 1u) ? lichen_a : lichen_b, 0.55f * smoothf(0.35f, 0.5f, li), col);
            scale3(col, f, col);
            set_px(c, px, py, col);
        }
    canvas_emboss(c, 4, 4, 0.7f, x->salt + 5u);
    canvas_grain(c, 0.04f, x->salt + 6u);
}

/* Running bond: 4 bricks per metre, 15 courses per metre, 2 px mortar. */
void tex_brick(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, px, py;
    float mortar[3] = { 0.62f, 0.60f, 0.56f };
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            float row_h = (float)n / 15.0f, bw = (float)n / 4.0f, col[3];
            int row = (int)((float)py / row_h), bx;
            float fy = (float)py - (float)row * row_h, sx = (float)px + (row & 1 ? 0.5f * bw : 0.0f), fx;
            uint32_t h;
            bx = (int)(sx / bw);
            fx = sx - (float)bx * bw;
            h = sim_hash2i(bx % 4, row, x->salt);
            if (fy < 2.0f || fx < 2.0f) {
                scale3(mortar, 0.9f + 0.2f * (float)(h & 255u) / 255.0f, col);
            } else {
                mix3(x->c0, x->c1, (float)((h >> 8) & 255u) / 255.0f, col);
                scale3(col, 0.88f + 0.24f * (float)((h >> 16) & 255u) / 255.0f, col);
            }
            set_px(c, px, py, col);
        }
    canvas_tone(c, 4, 3, 0.08f, x->salt + 1u);
    canvas_grain(c, 0.06f, x->salt + 2u);
}

/* Car paint is mapped once over the body's height (v = 0 at the sills):
 * dark rubber and trim at the bottom, then paint with a soft sky
 * reflection towards the top, and door gaps. */
void tex_car_paint(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, px, py;
    const float *paint = x->look ? x->look->car_rgb : x->c0;
    float rubber[3] = { 0.10f, 0.10f, 0.11f }, trim[3] = { 0.05f, 0.05f, 0.06f }, sky[3] = { 0.75f, 0.80f, 0.88f };
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            float v = ((float)py + 0.5f) / (float)n, u = ((float)px + 0.5f) / (float)n, col[3];
            if (v < 0.14f) memcpy(col, rubber, sizeof col);
            else if (v < 0.19f) memcpy(col, trim, sizeof col);
            else {
                mix3(paint, sky, 0.22f * smoothf(0.4f, 1.0f, v), col);
                if (fabsf(v - 0.56f) < 0.012f) scale3(col, 0.7f, col);
                if (fabsf(v - 0.72f) < 0.03f) mix3(col, sky, 0.25f, col);
                if (fabsf(u - 0.36f) < 0.004f || fabsf(u - 0.66f) < 0.004f) scale3(col, 0.45f, col);
            }
            set_px(c, px, py, col);
        }
    canvas_grain(c, 0.015f, x->salt);
}

/* Weathered planks along u, 4 per metre; also the roofs' shingles. */
void tex_fence_wood(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, px, py, k;
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            int plank = py / (n / 4);
            float a = (float)px / n, b = (float)py / n, col[3];
            float grain = (float)sim_noise_fbm2pxy(a * 2.0, b * 40.0, 2, 40, 4, 0.5, x->salt + (uint32_t)plank);
            uint32_t h = sim_hash2i(plank, 0, x->salt);
            mix3(x->c0, x->c1, 0.5f + 0.8f * grain, col);
            scale3(col, 0.9f + 0.2f * (float)(h & 255u) / 255.0f, col);
            if (py % (n / 4) < 2) scale3(col, 0.45f, col);
            set_px(c, px, py, col);
        }
    for (k = 0; k < 10; k++) {
        float col[3];
        scale3(x->c1, 0.5f, col);
        canvas_ellipse(c, urand(x, 0.0f, (float)n), urand(x, 0.0f, (float)n), urand(x, 3.0f, 6.0f), urand(x, 1.5f, 3.0f), 0.0f, col, 1.0f,
                       0.1f, 0.0f);
    }
    canvas_tone(c, 4, 3, 0.08f, x->salt + 99u);
    canvas_grain(c, 0.04f, x->salt + 100u);
}

/* A window, mapped once per pane: frame, then dark glass with a soft
 * reflection of the sky and a diagonal glint. */
void tex_glass(canvas_t *c, tex_ctx_t *x)
{
    int n = c->n, px, py;
    float frame[3] = { 0.80f, 0.80f, 0.78f }, sky[3] = { 0.55f, 0.62f, 0.72f };
    for (py = 0; py < n; py++)
        for (px = 0; px < n; px++) {
            float u = ((float)px + 0.5f) / (float)n, v = ((float)py + 0.5f) / (float)n, col[3];
            if (u < 0.06f || u > 0.94f || v < 0.06f || v > 0.94f || fabsf(u - 0.5f) < 0.02f) {
                memcpy(col, frame, sizeof col);
            } else {
                mix3(x->c0, sky, 0.35f * v, col);
                if (fabsf((u - v) - 0.1f) < 0.05f) mix3(col, sky, 0.3f, col);
            }
            set_px(c, px, py, col);
        }
    canvas_grain(c, 0.01f, x->salt);
}
