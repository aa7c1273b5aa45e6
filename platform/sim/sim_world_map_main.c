/* sim_world_map_main.c - lrv-simmap: a top-down PNG of a world (ground
 * materials in their mean texture colours with hill shading, obstacle
 * footprints, canopies, paths, the courses' routes, starts and goals), and
 * optionally every texture as a PNG and a summary on stdout.  Host tool for
 * looking at worlds without the renderer.
 *
 *   lrv-simmap --biome forest --seed 7 -o map.png [--scale 2] [--textures DIR]
 *                 [--crop X Y HALF] [--stats]
 *
 * Build: compile this file, the simulator's world sources (sim_world, sim_noise,
 * sim_texture, sim_biome, sim_course, sim_scene) and kernels/ with gcc, then
 * link with g++, platform/cv/lrv_image_io.cpp and pkg-config opencv4, -lm.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cv/lrv_image_io.h"
#include "sim/sim_course.h"
#include "sim/sim_world.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
    uint8_t *rgb;
    int w, h;
    float x0, y0, scale;     /* world of pixel (0, 0) top-left corner; px per metre */
} img_t;

static void to_px(const img_t *im, float x, float y, float *px, float *py)
{
    *px = (x - im->x0) * im->scale;
    *py = (im->y0 - y) * im->scale;
}

static void blend(img_t *im, int px, int py, const float c[3], float a)
{
    uint8_t *p;
    int k;
    if (px < 0 || py < 0 || px >= im->w || py >= im->h) return;
    p = &im->rgb[3 * ((size_t)py * (size_t)im->w + (size_t)px)];
    for (k = 0; k < 3; k++) p[k] = (uint8_t)(p[k] + (c[k] * 255.0f - p[k]) * a);
}

static void disc(img_t *im, float x, float y, float r, const float c[3], float a)
{
    float cx, cy, R = r * im->scale;
    int i, j;
    to_px(im, x, y, &cx, &cy);
    if (R < 0.7f) R = 0.7f;
    for (j = (int)floorf(cy - R); j <= (int)ceilf(cy + R); j++)
        for (i = (int)floorf(cx - R); i <= (int)ceilf(cx + R); i++)
            if (hypotf((float)i + 0.5f - cx, (float)j + 0.5f - cy) <= R) blend(im, i, j, c, a);
}

static void box(img_t *im, const sim_shape_t *s, const float c[3], float a)
{
    float cx, cy, R = hypotf(s->half[0], s->half[1]) * im->scale, cs = cosf(s->yaw), sn = sinf(s->yaw);
    int i, j;
    to_px(im, s->c[0], s->c[1], &cx, &cy);
    for (j = (int)floorf(cy - R); j <= (int)ceilf(cy + R); j++)
        for (i = (int)floorf(cx - R); i <= (int)ceilf(cx + R); i++) {
            float dx = ((float)i + 0.5f - cx) / im->scale, dy = -((float)j + 0.5f - cy) / im->scale;
            if (fabsf(cs * dx + sn * dy) <= s->half[0] + 0.5f / im->scale && fabsf(-sn * dx + cs * dy) <= s->half[1] + 0.5f / im->scale)
                blend(im, i, j, c, a);
        }
}

static void line(img_t *im, float xa, float ya, float xb, float yb, float wpx, const float c[3])
{
    float pa[2], pb[2], L;
    int k, n;
    to_px(im, xa, ya, &pa[0], &pa[1]);
    to_px(im, xb, yb, &pb[0], &pb[1]);
    L = hypotf(pb[0] - pa[0], pb[1] - pa[1]);
    n = 1 + (int)(L * 2.0f);
    for (k = 0; k <= n; k++) {
        float t = (float)k / (float)n, px = pa[0] + t * (pb[0] - pa[0]), py = pa[1] + t * (pb[1] - pa[1]);
        int i, j, r = (int)ceilf(wpx);
        for (j = -r; j <= r; j++)
            for (i = -r; i <= r; i++)
                if ((float)(i * i + j * j) <= wpx * wpx) blend(im, (int)px + i, (int)py + j, c, 1.0f);
    }
}

static const char *kind_name(int k)
{
    static const char *const n[] = { "?", "tree", "bush", "scrub", "tall grass", "rock", "log", "building", "vehicle", "fence" };
    return k > 0 && k < SIM_OBJ_KIND_COUNT ? n[k] : "?";
}

int main(int argc, char **argv)
{
    const char *biome_name = "meadow", *out = "map.png", *texdir = NULL;
    uint64_t seed = 1;
    float scale = 2.0f, crop_x = 0.0f, crop_y = 0.0f, crop_h = SIM_WORLD_HALF_M;
    int stats = 0, a, k;
    sim_biome_t biome;
    sim_world_t w;
    sim_scene_t sc;
    img_t im;
    float matc[SIM_MAT_COUNT][3];
    double t0, t1, t2;
    lrv_status_t st;
    for (a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--biome") && a + 1 < argc) biome_name = argv[++a];
        else if (!strcmp(argv[a], "--seed") && a + 1 < argc) seed = strtoull(argv[++a], NULL, 0);
        else if (!strcmp(argv[a], "-o") && a + 1 < argc) out = argv[++a];
        else if (!strcmp(argv[a], "--scale") && a + 1 < argc) scale = (float)atof(argv[++a]);
        else if (!strcmp(argv[a], "--textures") && a + 1 < argc) texdir = argv[++a];
        else if (!strcmp(argv[a], "--crop") && a + 3 < argc) {
            crop_x = (float)atof(argv[++a]); crop_y = (float)atof(argv[++a]); crop_h = (float)atof(argv[++a]);
        } else if (!strcmp(argv[a], "--stats")) stats = 1;
        else {
            int help = !strcmp(argv[a], "--help") || !strcmp(argv[a], "-h");
            FILE *o = help ? stdout : stderr;
            if (!help) fprintf(stderr, "lrv-simmap: unknown option %s\n", argv[a]);
            fprintf(o, "usage: lrv-simmap --biome B --seed N -o map.png [--scale PX_PER_M] [--textures DIR] [--crop X Y HALF] [--stats]\n");
            fprintf(o, "  a top-down map of a world: ground materials, obstacles, courses and routes\n");
            fprintf(o, "biomes:");
            for (k = 0; k < (int)sim_biome_count(); k++) fprintf(o, " %s", sim_biome_name((sim_biome_t)k));
            fprintf(o, "\n");
            return help ? 0 : 2;
        }
    }
    if (sim_biome_from_name(biome_name, &biome) != LRV_OK) {
        fprintf(stderr, "unknown biome '%s'\n", biome_name);
        return 2;
    }
    t0 = now_s();
    st = sim_world_generate(&w, biome, seed);
    t1 = now_s();
    if (st != LRV_OK) { fprintf(stderr, "generate: %s\n", lrv_status_str(st)); return 1; }
    st = sim_world_build_scene(&w, &sc);
    t2 = now_s();
    if (st != LRV_OK) { fprintf(stderr, "scene: %s\n", lrv_status_str(st)); sim_world_free(&w); return 1; }
    for (k = 0; k < SIM_MAT_COUNT; k++) {
        matc[k][0] = matc[k][1] = matc[k][2] = 0.5f;
        if (sc.textures[k].rgba) sim_texture_mean_rgb(&sc.textures[k], matc[k]);
    }
    if (texdir) {
        for (k = 1; k < SIM_MAT_COUNT; k++) {
            const sim_texture_t *t = &sc.textures[k];
            char path[512];
            uint8_t *rgb;
            size_t p, np;
            if (!t->rgba) continue;
            np = (size_t)t->width * t->height;
            rgb = malloc(np * 3u);
            if (!rgb) continue;
            /* Flip so the PNG shows v = 1 at the top; holes in magenta. */
            for (p = 0; p < np; p++) {
                size_t y = p / t->width, x = p % t->width, q = (t->height - 1u - y) * t->width + x;
                const uint8_t *s = &t->rgba[4 * q];
                if (s[3] < 128) { rgb[3 * p] = 200; rgb[3 * p + 1] = 0; rgb[3 * p + 2] = 200; }
                else memcpy(&rgb[3 * p], s, 3);
            }
            snprintf(path, sizeof path, "%s/%s_%02d.png", texdir, biome_name, k);
            if (lrv_png_write_rgb8(path, t->width, t->height, rgb) != LRV_OK) fprintf(stderr, "cannot write %s\n", path);
            free(rgb);
        }
    }
    if (texdir) {
        /* Contact sheet: 4 x 4 tiles of 256 px at native resolution (the
         * ground textures' first quarter), v = 1 up, holes magenta. */
        const int T = 256;
        uint8_t *sheet = calloc((size_t)4 * T * 4 * T * 3u, 1);
        char path[512];
        if (sheet) {
            for (k = 1; k < SIM_MAT_COUNT; k++) {
                const sim_texture_t *t = &sc.textures[k];
                int tx = ((k - 1) % 4) * T, ty = ((k - 1) / 4) * T, x, y;
                if (!t->rgba) continue;
                for (y = 0; y < T; y++)
                    for (x = 0; x < T; x++) {
                        const uint8_t *p = &t->rgba[4 * ((size_t)(T - 1 - y) * t->width + (size_t)x)];
                        uint8_t *q = &sheet[3 * ((size_t)(ty + y) * 4u * T + (size_t)(tx + x))];
                        if (p[3] < 128) { q[0] = 200; q[1] = 0; q[2] = 200; }
                        else memcpy(q, p, 3);
                    }
            }
            snprintf(path, sizeof path, "%s/%s_sheet.png", texdir, biome_name);
            if (lrv_png_write_rgb8(path, 4 * T, 4 * T, sheet) != LRV_OK) fprintf(stderr, "cannot write %s\n", path);
            free(sheet);
        }
    }
    im.scale = scale;
    im.w = im.h = (int)(2.0f * crop_h * scale);
    im.x0 = crop_x - crop_h;
    im.y0 = crop_y + crop_h;
    im.rgb = malloc((size_t)im.w * (size_t)im.h * 3u);
    if (!im.rgb) return 1;
    {
        int i, j;
        float L[3] = { -0.5f, 0.5f, 0.707f };
        for (j = 0; j < im.h; j++)
            for (i = 0; i < im.w; i++) {
                float x = im.x0 + ((float)i + 0.5f) / scale, y = im.y0 - ((float)j + 0.5f) / scale, n[3], sh;
                sim_material_t m = sim_world_material_at(&w, x, y);
                uint8_t *p = &im.rgb[3 * ((size_t)j * (size_t)im.w + (size_t)i)];
                int q;
                sim_world_normal(&w, x, y, n);
                sh = 0.55f + 0.6f * (n[0] * L[0] + n[1] * L[1] + n[2] * L[2]);
                for (q = 0; q < 3; q++) p[q] = (uint8_t)fminf(255.0f, 255.0f * matc[m][q] * sh);
                if (!sim_world_contains(&w, x, y)) p[0] = p[1] = p[2] = 0;
            }
    }
    {
        uint32_t o, s;
        static const float kc[SIM_OBJ_KIND_COUNT][3] = {
            { 1, 0, 1 }, { 0.35f, 0.2f, 0.1f }, { 0.1f, 0.45f, 0.1f }, { 0.65f, 0.5f, 0.3f }, { 0.85f, 0.85f, 0.2f },
            { 0.55f, 0.55f, 0.6f }, { 0.45f, 0.3f, 0.15f }, { 0.75f, 0.3f, 0.25f }, { 0.2f, 0.35f, 0.9f }, { 0.95f, 0.95f, 0.95f },
        };
        for (o = 0; o < w.n_obstacles; o++) {
            const sim_obstacle_t *ob = &w.obstacles[o];
            if (ob->kind == SIM_OBJ_TREE) {
                float cc[3] = { 0.05f, 0.3f, 0.05f };
                disc(&im, ob->x, ob->y, ob->size[1], cc, 0.35f);
            }
        }
        for (s = 0; s < w.n_shapes; s++) {
            const sim_shape_t *sh = &w.shapes[s];
            const sim_obstacle_t *ob = sim_world_obstacle(&w, sh->object_id);
            const float *c = kc[ob ? ob->kind : 0];
            if (sh->kind == SIM_SHAPE_CYLINDER) disc(&im, sh->c[0], sh->c[1], sh->half[0], c, 0.9f);
            else box(&im, sh, c, 0.9f);
        }
    }
    {
        static const float rc[3][3] = { { 1.0f, 0.1f, 0.1f }, { 1.0f, 0.5f, 0.0f }, { 0.9f, 0.1f, 0.9f } };
        static const float gs[3] = { 0.1f, 0.9f, 0.1f }, gg[3] = { 0.1f, 0.3f, 1.0f };
        uint32_t c, i;
        for (c = 0; c < w.n_courses; c++) {
            const sim_course_t *cs = &w.courses[c];
            for (i = 0; i + 1 < cs->n_route; i++)
                line(&im, cs->route[2 * i], cs->route[2 * i + 1], cs->route[2 * i + 2], cs->route[2 * i + 3], 1.0f, rc[c % 3]);
            disc(&im, cs->start_x, cs->start_y, 3.0f, gs, 1.0f);
            disc(&im, cs->goal_x, cs->goal_y, 3.0f, gg, 1.0f);
        }
    }
    st = lrv_png_write_rgb8(out, im.w, im.h, im.rgb);
    if (st != LRV_OK) fprintf(stderr, "cannot write %s\n", out);
    if (stats) {
        uint32_t count[SIM_OBJ_KIND_COUNT] = { 0 }, o, tris_terrain = 0, b, c;
        double mat_area[SIM_MAT_COUNT] = { 0 };
        for (o = 0; o < w.n_obstacles; o++) count[w.obstacles[o].kind]++;
        for (b = 0; b < sc.n_batches; b++) if (sc.batches[b].object_id == 0) tris_terrain += sc.batches[b].count / 3u;
        for (o = 0; o < (uint32_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS * 2u; o++) mat_area[w.tri_mat[o]] += 1.0;
        printf("%s seed %llu: generate %.3f s, scene %.3f s\n", biome_name, (unsigned long long)seed, t1 - t0, t2 - t1);
        printf("  triangles %u (terrain %u), vertices %u, batches %u\n", sc.n_indices / 3u, tris_terrain, sc.n_vertices, sc.n_batches);
        printf("  obstacles %u, shapes %u:", w.n_obstacles, w.n_shapes);
        for (k = 1; k < SIM_OBJ_KIND_COUNT; k++) if (count[k]) printf(" %s %u", kind_name(k), count[k]);
        printf("\n  ground:");
        for (k = 1; k <= SIM_MAT_MUD; k++) printf(" %d:%.1f%%", k, 100.0 * mat_area[k] / (SIM_WORLD_CELLS * SIM_WORLD_CELLS * 2.0));
        printf("\n");
        for (c = 0; c < w.n_courses; c++) {
            const sim_course_t *cs = &w.courses[c];
            printf("  course %-10s start (%.1f, %.1f) yaw %.2f goal (%.1f, %.1f) dist %.1f m route %.1f m\n", cs->name, cs->start_x,
                   cs->start_y, cs->start_yaw, cs->goal_x, cs->goal_y, hypot(cs->goal_x - cs->start_x, cs->goal_y - cs->start_y),
                   cs->length_m);
        }
        printf("  sun (%.2f %.2f %.2f) rgb (%.2f %.2f %.2f) ambient (%.2f %.2f %.2f) haze %.0f m\n", w.light.sun_dir[0], w.light.sun_dir[1],
               w.light.sun_dir[2], w.light.sun_rgb[0], w.light.sun_rgb[1], w.light.sun_rgb[2], w.light.ambient_rgb[0],
               w.light.ambient_rgb[1], w.light.ambient_rgb[2], w.light.haze_m);
        for (k = 1; k < SIM_MAT_COUNT; k++) {
            float sd8, sd32, lum, op;
            if (!sc.textures[k].rgba) continue;
            sim_texture_contrast(&sc.textures[k], 8, &sd8, &lum, &op);
            sim_texture_contrast(&sc.textures[k], 32, &sd32, NULL, NULL);
            printf("  texture %2d: %3dpx std8 %5.1f std32 %5.1f luma %5.1f opaque %.2f\n", k, sc.textures[k].width, sd8, sd32, lum, op);
        }
    }
    free(im.rgb);
    sim_scene_free(&sc);
    sim_world_free(&w);
    return st == LRV_OK ? 0 : 1;
}
