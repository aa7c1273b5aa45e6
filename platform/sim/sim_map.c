/* sim_map.c - top-down pictures of a world; see sim_map.h.  The ground,
 * obstacle and course drawing is lrv-simmap's, moved here unchanged. */
#include "sim/sim_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cv/lrv_image_io.h"
#include "sim/sim_texture.h"

#define MAP_MAX_SIDE 16384

/* ---- images ------------------------------------------------------------------ */

static lrv_status_t image_alloc(sim_map_image_t *im, double w, double h)
{
    if (!(w >= 1.0) || !(h >= 1.0)) return LRV_ERR_RANGE;
    if (w > MAP_MAX_SIDE || h > MAP_MAX_SIDE) return LRV_ERR_SIZE;
    im->w = (int)w;
    im->h = (int)h;
    im->rgb = malloc((size_t)im->w * (size_t)im->h * 3u);
    if (!im->rgb) {
        memset(im, 0, sizeof *im);
        return LRV_ERR_SIZE;
    }
    return LRV_OK;
}

lrv_status_t sim_map_image_init(sim_map_image_t *im, float cx, float cy, float half_m, float scale)
{
    lrv_status_t st;
    if (!im) return LRV_ERR_ARG;
    memset(im, 0, sizeof *im);
    if (!isfinite(cx) || !isfinite(cy) || !isfinite(half_m) || !isfinite(scale) || !(half_m > 0.0f) || !(scale > 0.0f))
        return LRV_ERR_RANGE;
    im->scale = scale;
    im->x0 = cx - half_m;
    im->y0 = cy + half_m;
    st = image_alloc(im, (double)(int)fminf(2.0f * half_m * scale, 1e9f), (double)(int)fminf(2.0f * half_m * scale, 1e9f));
    if (st != LRV_OK) memset(im, 0, sizeof *im);
    return st;
}

lrv_status_t sim_map_image_init_box(sim_map_image_t *im, float x_min, float y_min, float x_max, float y_max, float scale)
{
    lrv_status_t st;
    if (!im) return LRV_ERR_ARG;
    memset(im, 0, sizeof *im);
    if (!isfinite(x_min) || !isfinite(y_min) || !isfinite(x_max) || !isfinite(y_max) || !isfinite(scale) || !(scale > 0.0f) ||
        !(x_max > x_min) || !(y_max > y_min))
        return LRV_ERR_RANGE;
    im->scale = scale;
    im->x0 = x_min;
    im->y0 = y_max;
    st = image_alloc(im, (double)(int)fminf((x_max - x_min) * scale, 1e9f), (double)(int)fminf((y_max - y_min) * scale, 1e9f));
    if (st != LRV_OK) memset(im, 0, sizeof *im);
    return st;
}

void sim_map_image_free(sim_map_image_t *im)
{
    if (!im) return;
    free(im->rgb);
    memset(im, 0, sizeof *im);
}

void sim_map_clear(sim_map_image_t *im, const float rgb[3])
{
    size_t k, n;
    uint8_t c[3];
    int q;
    if (!im || !im->rgb || !rgb) return;
    for (q = 0; q < 3; q++) c[q] = (uint8_t)(fminf(fmaxf(rgb[q], 0.0f), 1.0f) * 255.0f + 0.5f);
    n = (size_t)im->w * (size_t)im->h;
    for (k = 0; k < n; k++) memcpy(&im->rgb[3 * k], c, 3);
}

void sim_map_world_to_px(const sim_map_image_t *im, float x, float y, float *px, float *py)
{
    *px = (x - im->x0) * im->scale;
    *py = (im->y0 - y) * im->scale;
}

lrv_status_t sim_map_write_png(const sim_map_image_t *im, const char *path)
{
    if (!im || !im->rgb || !path) return LRV_ERR_ARG;
    return lrv_png_write_rgb8(path, im->w, im->h, im->rgb);
}

/* ---- primitives (lrv-simmap's) ------------------------------------------------ */

static void blend(sim_map_image_t *im, int px, int py, const float c[3], float a)
{
    uint8_t *p;
    int k;
    if (px < 0 || py < 0 || px >= im->w || py >= im->h) return;
    p = &im->rgb[3 * ((size_t)py * (size_t)im->w + (size_t)px)];
    for (k = 0; k < 3; k++) p[k] = (uint8_t)(p[k] + (c[k] * 255.0f - p[k]) * a);
}

void sim_map_disc(sim_map_image_t *im, float x, float y, float r, const float c[3], float a)
{
    float cx, cy, R = r * im->scale;
    int i, j;
    sim_map_world_to_px(im, x, y, &cx, &cy);
    if (!(fabsf(cx) < 1e7f && fabsf(cy) < 1e7f && R < 1e5f)) return;    /* far off the image, or not finite */
    if (R < 0.7f) R = 0.7f;
    for (j = (int)floorf(cy - R); j <= (int)ceilf(cy + R); j++)
        for (i = (int)floorf(cx - R); i <= (int)ceilf(cx + R); i++)
            if (hypotf((float)i + 0.5f - cx, (float)j + 0.5f - cy) <= R) blend(im, i, j, c, a);
}

static void draw_box(sim_map_image_t *im, const sim_shape_t *s, const float c[3], float a)
{
    float cx, cy, R = hypotf(s->half[0], s->half[1]) * im->scale, cs = cosf(s->yaw), sn = sinf(s->yaw);
    int i, j;
    sim_map_world_to_px(im, s->c[0], s->c[1], &cx, &cy);
    for (j = (int)floorf(cy - R); j <= (int)ceilf(cy + R); j++)
        for (i = (int)floorf(cx - R); i <= (int)ceilf(cx + R); i++) {
            float dx = ((float)i + 0.5f - cx) / im->scale, dy = -((float)j + 0.5f - cy) / im->scale;
            if (fabsf(cs * dx + sn * dy) <= s->half[0] + 0.5f / im->scale && fabsf(-sn * dx + cs * dy) <= s->half[1] + 0.5f / im->scale)
                blend(im, i, j, c, a);
        }
}

void sim_map_line(sim_map_image_t *im, float xa, float ya, float xb, float yb, float wpx, const float c[3])
{
    float pa[2], pb[2], L;
    int k, n;
    sim_map_world_to_px(im, xa, ya, &pa[0], &pa[1]);
    sim_map_world_to_px(im, xb, yb, &pb[0], &pb[1]);
    L = hypotf(pb[0] - pa[0], pb[1] - pa[1]);
    if (!(L < 1e6f && fabsf(pa[0]) < 1e7f && fabsf(pa[1]) < 1e7f)) return;   /* non-finite, absurdly long or far off: nothing */
    n = 1 + (int)(L * 2.0f);
    for (k = 0; k <= n; k++) {
        float t = (float)k / (float)n, px = pa[0] + t * (pb[0] - pa[0]), py = pa[1] + t * (pb[1] - pa[1]);
        int i, j, r = (int)ceilf(wpx);
        for (j = -r; j <= r; j++)
            for (i = -r; i <= r; i++)
                if ((float)(i * i + j * j) <= wpx * wpx) blend(im, (int)px + i, (int)py + j, c, 1.0f);
    }
}

/* ---- the world ---------------------------------------------------------------- */

void sim_map_colours_from_scene(const sim_scene_t *sc, float matc[SIM_MAT_COUNT][3])
{
    int k;
    for (k = 0; k < SIM_MAT_COUNT; k++) {
        matc[k][0] = matc[k][1] = matc[k][2] = 0.5f;
        if (sc && sc->textures[k].rgba) sim_texture_mean_rgb(&sc->textures[k], matc[k]);
    }
}

lrv_status_t sim_map_colours_from_world(const sim_world_t *w, float matc[SIM_MAT_COUNT][3])
{
    int k;
    if (!w || !matc) return LRV_ERR_ARG;
    for (k = 0; k < SIM_MAT_COUNT; k++) matc[k][0] = matc[k][1] = matc[k][2] = 0.5f;
    for (k = SIM_MAT_GRASS; k <= SIM_MAT_MUD; k++) {
        sim_texture_t t;
        lrv_status_t st;
        memset(&t, 0, sizeof t);
        if ((st = sim_texture_generate(&t, (sim_material_t)k, w->biome, &w->look)) != LRV_OK) return st;
        sim_texture_mean_rgb(&t, matc[k]);
        free(t.rgba);
    }
    return LRV_OK;
}

void sim_map_draw_ground(sim_map_image_t *im, const sim_world_t *w, const float matc[SIM_MAT_COUNT][3])
{
    int i, j;
    float L[3] = { -0.5f, 0.5f, 0.707f }, scale;
    if (!im || !im->rgb || !w || !matc) return;
    scale = im->scale;
    for (j = 0; j < im->h; j++)
        for (i = 0; i < im->w; i++) {
            float x = im->x0 + ((float)i + 0.5f) / scale, y = im->y0 - ((float)j + 0.5f) / scale, n[3], sh;
            sim_material_t m = sim_world_material_at(w, x, y);
            uint8_t *p = &im->rgb[3 * ((size_t)j * (size_t)im->w + (size_t)i)];
            int q;
            sim_world_normal(w, x, y, n);
            sh = 0.55f + 0.6f * (n[0] * L[0] + n[1] * L[1] + n[2] * L[2]);
            for (q = 0; q < 3; q++) p[q] = (uint8_t)fminf(255.0f, 255.0f * matc[m][q] * sh);
            if (!sim_world_contains(w, x, y)) p[0] = p[1] = p[2] = 0;
        }
}

void sim_map_draw_obstacles(sim_map_image_t *im, const sim_world_t *w)
{
    uint32_t o, s;
    static const float kc[SIM_OBJ_KIND_COUNT][3] = {
        { 1, 0, 1 }, { 0.35f, 0.2f, 0.1f }, { 0.1f, 0.45f, 0.1f }, { 0.65f, 0.5f, 0.3f }, { 0.85f, 0.85f, 0.2f },
        { 0.55f, 0.55f, 0.6f }, { 0.45f, 0.3f, 0.15f }, { 0.75f, 0.3f, 0.25f }, { 0.2f, 0.35f, 0.9f }, { 0.95f, 0.95f, 0.95f },
    };
    if (!im || !im->rgb || !w) return;
    for (o = 0; o < w->n_obstacles; o++) {
        const sim_obstacle_t *ob = &w->obstacles[o];
        if (ob->kind == SIM_OBJ_TREE) {
            float cc[3] = { 0.05f, 0.3f, 0.05f };
            sim_map_disc(im, ob->x, ob->y, ob->size[1], cc, 0.35f);
        }
    }
    for (s = 0; s < w->n_shapes; s++) {
        const sim_shape_t *sh = &w->shapes[s];
        const sim_obstacle_t *ob = sim_world_obstacle(w, sh->object_id);
        const float *c = kc[ob && ob->kind < SIM_OBJ_KIND_COUNT ? ob->kind : 0];
        if (sh->kind == SIM_SHAPE_CYLINDER) sim_map_disc(im, sh->c[0], sh->c[1], sh->half[0], c, 0.9f);
        else draw_box(im, sh, c, 0.9f);
    }
}

void sim_map_draw_courses(sim_map_image_t *im, const sim_world_t *w)
{
    static const float rc[3][3] = { { 1.0f, 0.1f, 0.1f }, { 1.0f, 0.5f, 0.0f }, { 0.9f, 0.1f, 0.9f } };
    static const float gs[3] = { 0.1f, 0.9f, 0.1f }, gg[3] = { 0.1f, 0.3f, 1.0f };
    uint32_t c, i;
    if (!im || !im->rgb || !w) return;
    for (c = 0; c < w->n_courses; c++) {
        const sim_course_t *cs = &w->courses[c];
        for (i = 0; i + 1 < cs->n_route; i++)
            sim_map_line(im, cs->route[2 * i], cs->route[2 * i + 1], cs->route[2 * i + 2], cs->route[2 * i + 3], 1.0f, rc[c % 3]);
        sim_map_disc(im, cs->start_x, cs->start_y, 3.0f, gs, 1.0f);
        sim_map_disc(im, cs->goal_x, cs->goal_y, 3.0f, gg, 1.0f);
    }
}

void sim_map_draw_world(sim_map_image_t *im, const sim_world_t *w, const float matc[SIM_MAT_COUNT][3])
{
    sim_map_draw_ground(im, w, matc);
    sim_map_draw_obstacles(im, w);
    sim_map_draw_courses(im, w);
}

/* ---- overlays ----------------------------------------------------------------- */

void sim_map_polyline(sim_map_image_t *im, const double *xy, uint32_t n, float wpx, const float rgb[3])
{
    uint32_t k;
    if (!im || !im->rgb || !xy || !rgb || n == 0) return;
    if (n == 1) sim_map_line(im, (float)xy[0], (float)xy[1], (float)xy[0], (float)xy[1], wpx, rgb);
    for (k = 0; k + 1 < n; k++)
        sim_map_line(im, (float)xy[2 * k], (float)xy[2 * k + 1], (float)xy[2 * k + 2], (float)xy[2 * k + 3], wpx, rgb);
}

void sim_map_polyline_f(sim_map_image_t *im, const float *xy, uint32_t n, float wpx, const float rgb[3])
{
    uint32_t k;
    if (!im || !im->rgb || !xy || !rgb || n == 0) return;
    if (n == 1) sim_map_line(im, xy[0], xy[1], xy[0], xy[1], wpx, rgb);
    for (k = 0; k + 1 < n; k++) sim_map_line(im, xy[2 * k], xy[2 * k + 1], xy[2 * k + 2], xy[2 * k + 3], wpx, rgb);
}

void sim_map_marker(sim_map_image_t *im, float x, float y, sim_map_mark_t kind, float size_px, const float rgb[3])
{
    float cx, cy, R;
    int i, j;
    if (!im || !im->rgb || !rgb || !(size_px > 0.0f && size_px < 4096.0f)) return;
    sim_map_world_to_px(im, x, y, &cx, &cy);
    if (!(fabsf(cx) < 1e7f && fabsf(cy) < 1e7f)) return;
    R = size_px;
    for (j = (int)floorf(cy - R - 1.0f); j <= (int)ceilf(cy + R + 1.0f); j++)
        for (i = (int)floorf(cx - R - 1.0f); i <= (int)ceilf(cx + R + 1.0f); i++) {
            float dx = (float)i + 0.5f - cx, dy = (float)j + 0.5f - cy, d = hypotf(dx, dy);
            int on;
            switch (kind) {
            case SIM_MAP_MARK_RING: on = d <= R && d >= R - 2.0f; break;
            case SIM_MAP_MARK_CROSS: on = fabsf(dx) <= R && fabsf(dy) <= R && fabsf(fabsf(dx) - fabsf(dy)) <= 1.42f; break;
            case SIM_MAP_MARK_SQUARE: on = fabsf(dx) <= R && fabsf(dy) <= R; break;
            default: on = d <= R; break;
            }
            if (on) blend(im, i, j, rgb, 1.0f);
        }
}

void sim_map_fill_polygon(sim_map_image_t *im, const double *xy, uint32_t n, const float rgb[3], float alpha)
{
    double px[64], py[64], ymin = INFINITY, ymax = -INFINITY, xs[64];
    uint32_t k;
    int j, j0, j1;
    if (!im || !im->rgb || !xy || !rgb || n < 3 || n > 64) return;
    for (k = 0; k < n; k++) {
        px[k] = (xy[2 * k] - im->x0) * im->scale;
        py[k] = (im->y0 - xy[2 * k + 1]) * im->scale;
        if (!isfinite(px[k]) || !isfinite(py[k])) return;
        ymin = fmin(ymin, py[k]);
        ymax = fmax(ymax, py[k]);
    }
    j0 = (int)fmin((double)im->h, fmax(0.0, floor(ymin)));
    j1 = (int)fmax(-1.0, fmin((double)im->h - 1.0, ceil(ymax)));
    for (j = j0; j <= j1; j++) {
        double yc = j + 0.5;
        uint32_t nc = 0, a, b;
        for (a = 0, b = n - 1; a < n; b = a++) {
            uint32_t lo = py[a] < py[b] ? a : b, hi = py[a] < py[b] ? b : a;
            if ((py[a] <= yc) == (py[b] <= yc)) continue;
            xs[nc++] = px[lo] + (yc - py[lo]) * (px[hi] - px[lo]) / (py[hi] - py[lo]);
        }
        for (a = 1; a < nc; a++)
            for (b = a; b > 0 && xs[b - 1] > xs[b]; b--) {
                double t = xs[b];
                xs[b] = xs[b - 1];
                xs[b - 1] = t;
            }
        for (a = 0; a + 1 < nc; a += 2) {
            /* Pixels whose centres i + 0.5 lie in [xs[a], xs[a + 1]). */
            int i, i0 = (int)fmin((double)im->w, fmax(0.0, ceil(xs[a] - 0.5)));
            int i1 = (int)fmax(0.0, fmin((double)im->w, ceil(xs[a + 1] - 0.5)));
            for (i = i0; i < i1; i++) blend(im, i, j, rgb, alpha);
        }
    }
}

void sim_map_fill_box(sim_map_image_t *im, float x_min, float y_min, float x_max, float y_max, const float rgb[3], float alpha)
{
    double xy[8];
    xy[0] = x_min; xy[1] = y_min;
    xy[2] = x_max; xy[3] = y_min;
    xy[4] = x_max; xy[5] = y_max;
    xy[6] = x_min; xy[7] = y_max;
    sim_map_fill_polygon(im, xy, 4, rgb, alpha);
}
