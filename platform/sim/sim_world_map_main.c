/* sim_world_map_main.c - lrv-simmap: a top-down PNG of a world (ground
 * materials in their mean texture colours with hill shading, obstacle
 * footprints, canopies, paths, the courses' routes, starts and goals), and
 * optionally every texture as a PNG and a summary on stdout.  Host tool for
 * looking at worlds without the renderer; the drawing is sim_map.h's.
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
#include "sim/sim_map.h"
#include "sim/sim_world.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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
    sim_map_image_t im;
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
            fprintf(o, " (and %s, the closed-loop test world)\n", sim_biome_name(SIM_BIOME_LAB));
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
    sim_map_colours_from_scene(&sc, matc);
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
    if (sim_map_image_init(&im, crop_x, crop_y, crop_h, scale) != LRV_OK) return 1;
    sim_map_draw_world(&im, &w, (const float (*)[3])matc);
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
    sim_map_image_free(&im);
    sim_scene_free(&sc);
    sim_world_free(&w);
    return st == LRV_OK ? 0 : 1;
}
