/* test_sim_world.c - the simulator's world generator: biomes, determinism,
 * the height field against the mesh, routes (clearance, slope, ends), the
 * cul-de-sac and barrier structures, obstacles on the ground, object ids,
 * scene buffers, texture contrast, the structure of tall grass (periodic
 * blades, clumps several cards deep inside their collision shapes), biome
 * statistics and bad input; the lab world (a biome by name, outside the
 * counted ones): deterministic, its route round the wall with the course
 * clearance, the straight line into the wall.
 *
 * Worlds are generated once per biome (seeds 1 and 2) in the group setup and
 * shared by the tests; scenes are built for seed 1.
 *
 * Texture contrast ranges (mean over 8x8 tiles of the standard deviation of
 * luma, 0..255, opaque pixels only), chosen from what photographs of each
 * surface at 4-6 mm per pixel show: grass 10-28, dirt 4-18 (bright dry sand the most), gravel 15-38,
 * pavement 4-12, leaf litter 10-30, mud 1.5-9; bark 8-26, foliage 7-26,
 * rock 6-22, log wood 8-26, brick 8-24, fence wood 5-18, nearly featureless
 * car paint (0.5-7) and glass panes, whose frame is most of their contrast
 * (2-12).  The alpha-tested cards (scrub,
 * tall grass) are 8-28 on their opaque pixels.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "k_crc32_u8.h"
#include "sim/sim_biome.h"
#include "sim/sim_course.h"
#include "sim/sim_scene.h"
#include "sim/sim_texture.h"
#include "sim/sim_world.h"

/* Seeds per biome; build with -DSIM_TEST_SEEDS=N for a longer soak. */
#ifndef SIM_TEST_SEEDS
#define SIM_TEST_SEEDS 2
#endif
#define N_SEEDS SIM_TEST_SEEDS

static sim_world_t g_world[SIM_BIOME_COUNT][N_SEEDS];
static sim_scene_t g_scene[SIM_BIOME_COUNT];
static double g_gen_s[SIM_BIOME_COUNT], g_scene_s[SIM_BIOME_COUNT];

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int setup_worlds(void **state)
{
    int b, s;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++)
        for (s = 0; s < N_SEEDS; s++) {
            double t0 = now_s();
            if (sim_world_generate(&g_world[b][s], (sim_biome_t)b, (uint64_t)(s + 1)) != LRV_OK) return -1;
            if (s == 0) {
                double t1 = now_s();
                g_gen_s[b] = t1 - t0;
                if (sim_world_build_scene(&g_world[b][s], &g_scene[b]) != LRV_OK) return -1;
                g_scene_s[b] = now_s() - t1;
            }
        }
    return 0;
}

static int teardown_worlds(void **state)
{
    int b, s;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        for (s = 0; s < N_SEEDS; s++) sim_world_free(&g_world[b][s]);
        sim_scene_free(&g_scene[b]);
    }
    return 0;
}

/* ---- independent geometry (brute force, not the world's own functions) ---- */

/* Distance from point (px, py) to a shape's footprint. */
static float point_shape_dist(float px, float py, const sim_shape_t *s)
{
    if (s->kind == SIM_SHAPE_CYLINDER) return fmaxf(0.0f, hypotf(px - s->c[0], py - s->c[1]) - s->half[0]);
    {
        float c = cosf(s->yaw), sn = sinf(s->yaw), dx = px - s->c[0], dy = py - s->c[1];
        float lx = fabsf(c * dx + sn * dy) - s->half[0], ly = fabsf(-sn * dx + c * dy) - s->half[1];
        return hypotf(fmaxf(lx, 0.0f), fmaxf(ly, 0.0f));
    }
}

static int point_in_shape(float px, float py, const sim_shape_t *s) { return point_shape_dist(px, py, s) <= 0.0f; }

/* Footprint rectangle to shape, by sampling the rectangle's outline every
 * 1 cm (exact to about 1 cm) and testing the shape's centre inside it. */
static float brute_rect_dist(float x, float y, float yaw, float L, float W, const sim_shape_t *s)
{
    float c = cosf(yaw), sn = sinf(yaw), best = 1e30f, a;
    int side;
    {
        float dx = s->c[0] - x, dy = s->c[1] - y;
        if (fabsf(c * dx + sn * dy) <= 0.5f * L && fabsf(-sn * dx + c * dy) <= 0.5f * W) return 0.0f;
    }
    for (side = 0; side < 4; side++) {
        float len = side < 2 ? L : W;
        for (a = -0.5f * len; a <= 0.5f * len + 1e-4f; a += 0.01f) {
            float lu, lv, px, py, d;
            if (side < 2) { lu = a; lv = side ? 0.5f * W : -0.5f * W; }
            else { lu = side == 3 ? 0.5f * L : -0.5f * L; lv = a; }
            px = x + c * lu - sn * lv;
            py = y + sn * lu + c * lv;
            d = point_shape_dist(px, py, s);
            if (d < best) best = d;
        }
    }
    return best;
}

static float brute_clearance(const sim_world_t *w, float x, float y, float yaw, float L, float W)
{
    float best = 1e30f, ground = sim_world_height(w, x, y);
    uint32_t k;
    for (k = 0; k < w->n_shapes; k++) {
        const sim_shape_t *s = &w->shapes[k];
        float d;
        if (s->c[2] - s->half[2] > ground + SIM_ROBOT_HEIGHT_M) continue;
        if (hypotf(s->c[0] - x, s->c[1] - y) > 20.0f) continue;
        d = brute_rect_dist(x, y, yaw, L, W, s);
        if (d < best) best = d;
    }
    return best;
}

static float lowest_ground(const sim_world_t *w, const sim_shape_t *s)
{
    float m = sim_world_height(w, s->c[0], s->c[1]);
    int i, j;
    for (j = -6; j <= 6; j++)
        for (i = -6; i <= 6; i++) {
            float px, py;
            if (s->kind == SIM_SHAPE_CYLINDER) {
                px = s->c[0] + s->half[0] * (float)i / 6.0f;
                py = s->c[1] + s->half[0] * (float)j / 6.0f;
                if (hypotf(px - s->c[0], py - s->c[1]) > s->half[0]) continue;
            } else {
                float u = s->half[0] * (float)i / 6.0f, v = s->half[1] * (float)j / 6.0f;
                px = s->c[0] + cosf(s->yaw) * u - sinf(s->yaw) * v;
                py = s->c[1] + sinf(s->yaw) * u + cosf(s->yaw) * v;
            }
            m = fminf(m, sim_world_height(w, px, py));
        }
    return m;
}

/* ---- CRCs ------------------------------------------------------------------- */

static uint32_t crc_world(const sim_world_t *w)
{
    uint32_t c = 0, k;
    c = k_crc32_u8(c, (const uint8_t *)w->height, sizeof(float) * SIM_WORLD_VERTS * SIM_WORLD_VERTS);
    c = k_crc32_u8(c, w->diag, (size_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS);
    c = k_crc32_u8(c, w->tri_mat, (size_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS * 2u);
    c = k_crc32_u8(c, (const uint8_t *)w->obstacles, w->n_obstacles * sizeof *w->obstacles);
    c = k_crc32_u8(c, (const uint8_t *)w->shapes, w->n_shapes * sizeof *w->shapes);
    for (k = 0; k < w->n_courses; k++) {
        c = k_crc32_u8(c, (const uint8_t *)w->courses[k].route, 2u * w->courses[k].n_route * sizeof(float));
        c = k_crc32_u8(c, (const uint8_t *)&w->courses[k].start_x, 5u * sizeof(float));
    }
    c = k_crc32_u8(c, (const uint8_t *)&w->light, sizeof w->light);
    return c;
}

static uint32_t crc_scene(const sim_scene_t *s)
{
    uint32_t c = 0;
    int m;
    c = k_crc32_u8(c, (const uint8_t *)s->vertices, s->n_vertices * sizeof *s->vertices);
    c = k_crc32_u8(c, (const uint8_t *)s->indices, s->n_indices * sizeof *s->indices);
    c = k_crc32_u8(c, (const uint8_t *)s->batches, s->n_batches * sizeof *s->batches);
    for (m = 0; m < SIM_MAT_COUNT; m++)
        if (s->textures[m].rgba)
            c = k_crc32_u8(c, s->textures[m].rgba, (size_t)s->textures[m].width * s->textures[m].height * 4u);
    return c;
}

/* ---- biomes and bad input -------------------------------------------------- */

static void test_biome_names(void **state)
{
    uint32_t b;
    sim_biome_t out = SIM_BIOME_COUNT;
    static const char *const want[] = { "meadow", "forest", "scrub", "park", "hills" };
    (void)state;
    assert_true(sim_biome_count() >= 5u);
    for (b = 0; b < 5; b++) {
        assert_int_equal(sim_biome_from_name(want[b], &out), LRV_OK);
        assert_string_equal(sim_biome_name(out), want[b]);
        assert_non_null(sim_biome_description(out));
    }
    for (b = 0; b < sim_biome_count(); b++) {
        assert_int_equal(sim_biome_from_name(sim_biome_name((sim_biome_t)b), &out), LRV_OK);
        assert_int_equal(out, b);
    }
    out = SIM_BIOME_PARK;
    assert_int_equal(sim_biome_from_name("desert", &out), LRV_ERR_NOT_FOUND);
    assert_int_equal(out, SIM_BIOME_PARK);
    assert_int_equal(sim_biome_from_name("", &out), LRV_ERR_NOT_FOUND);
    assert_int_equal(sim_biome_from_name(NULL, &out), LRV_ERR_ARG);
    assert_int_equal(sim_biome_from_name("meadow", NULL), LRV_ERR_ARG);
    assert_null(sim_biome_name(SIM_BIOME_COUNT));
    assert_null(sim_biome_name((sim_biome_t)-1));
    assert_null(sim_biome_params(SIM_BIOME_COUNT));
}

static void test_world_bad_input(void **state)
{
    sim_world_t w;
    sim_scene_t s;
    const sim_course_t *c = NULL;
    float n[3];
    (void)state;
    assert_int_equal(sim_world_generate(NULL, SIM_BIOME_MEADOW, 1), LRV_ERR_ARG);
    assert_int_equal(sim_world_generate(&w, SIM_BIOME_COUNT, 1), LRV_ERR_ARG);
    assert_null(w.height);
    assert_int_equal(sim_world_generate(&w, (sim_biome_t)-3, 1), LRV_ERR_ARG);
    assert_int_equal(sim_world_build_scene(NULL, &s), LRV_ERR_ARG);
    assert_int_equal(sim_world_build_scene(&g_world[0][0], NULL), LRV_ERR_ARG);
    memset(&w, 0, sizeof w);
    assert_int_equal(sim_world_build_scene(&w, &s), LRV_ERR_STATE);
    assert_int_equal(sim_world_find_course(NULL, "default", &c), LRV_ERR_ARG);
    assert_int_equal(sim_world_find_course(&g_world[0][0], NULL, &c), LRV_ERR_ARG);
    assert_int_equal(sim_world_find_course(&g_world[0][0], "default", NULL), LRV_ERR_ARG);
    assert_int_equal(sim_world_find_course(&g_world[0][0], "nowhere", &c), LRV_ERR_NOT_FOUND);
    assert_null(c);
    assert_null(sim_world_course(NULL, 0));
    assert_null(sim_world_course(&g_world[0][0], 99));
    assert_int_equal(sim_world_course_count(NULL), 0);
    assert_null(sim_world_obstacle(&g_world[0][0], 0));
    assert_null(sim_world_obstacle(NULL, 1));
    assert_int_equal(sim_world_material_at(NULL, 0.0f, 0.0f), SIM_MAT_NONE);
    assert_true(sim_world_height(NULL, 0.0f, 0.0f) == 0.0f);
    sim_world_normal(NULL, 0.0f, 0.0f, n);
    assert_true(n[2] == 1.0f);
    sim_world_normal(&g_world[0][0], 0.0f, 0.0f, NULL);
    assert_int_equal(sim_texture_generate(NULL, SIM_MAT_GRASS, SIM_BIOME_MEADOW, NULL), LRV_ERR_ARG);
    {
        sim_texture_t t;
        memset(&t, 0, sizeof t);
        assert_int_equal(sim_texture_generate(&t, SIM_MAT_NONE, SIM_BIOME_MEADOW, NULL), LRV_ERR_ARG);
        assert_int_equal(sim_texture_generate(&t, SIM_MAT_COUNT, SIM_BIOME_MEADOW, NULL), LRV_ERR_ARG);
        assert_int_equal(sim_texture_generate(&t, SIM_MAT_GRASS, SIM_BIOME_COUNT, NULL), LRV_ERR_ARG);
        assert_int_equal(sim_texture_contrast(&t, 8, NULL, NULL, NULL), LRV_ERR_ARG);
        assert_int_equal(sim_texture_contrast(NULL, 8, NULL, NULL, NULL), LRV_ERR_ARG);
    }
    /* Freeing is idempotent and NULL-safe. */
    sim_world_free(NULL);
    memset(&w, 0, sizeof w);
    sim_world_free(&w);
    sim_world_free(&w);
    sim_scene_free(NULL);
}

/* ---- determinism ----------------------------------------------------------- */

static void test_world_deterministic(void **state)
{
    sim_world_t a, b;
    sim_scene_t sa, sb;
    (void)state;
    assert_int_equal(sim_world_generate(&a, SIM_BIOME_FOREST, 42), LRV_OK);
    assert_int_equal(sim_world_generate(&b, SIM_BIOME_FOREST, 42), LRV_OK);
    assert_int_equal(crc_world(&a), crc_world(&b));
    assert_int_equal(a.n_obstacles, b.n_obstacles);
    assert_int_equal(sim_world_build_scene(&a, &sa), LRV_OK);
    assert_int_equal(sim_world_build_scene(&b, &sb), LRV_OK);
    assert_int_equal(sa.n_vertices, sb.n_vertices);
    assert_int_equal(sa.n_indices, sb.n_indices);
    assert_int_equal(crc_scene(&sa), crc_scene(&sb));
    assert_memory_equal(&sa.light, &sb.light, sizeof sa.light);
    /* The cached seed-1 worlds match a fresh generation too. */
    sim_scene_free(&sb);
    sim_world_free(&b);
    assert_int_equal(sim_world_generate(&b, SIM_BIOME_PARK, 1), LRV_OK);
    assert_int_equal(crc_world(&b), crc_world(&g_world[SIM_BIOME_PARK][0]));
    print_message("forest/42 world crc %08x scene crc %08x (%u vertices, %u triangles)\n", crc_world(&a), crc_scene(&sa),
                  sa.n_vertices, sa.n_indices / 3u);
    sim_scene_free(&sa);
    sim_world_free(&a);
    sim_world_free(&b);
}

static void test_world_seeds_differ(void **state)
{
    int b;
    static const uint64_t extreme[2] = { 0u, UINT64_MAX };
    (void)state;
    /* Any 64-bit seed makes a world. */
    for (b = 0; b < 2; b++) {
        sim_world_t w;
        assert_int_equal(sim_world_generate(&w, (sim_biome_t)(3 * b), extreme[b]), LRV_OK);
        assert_int_equal(w.n_courses, 3);
        assert_true(w.n_obstacles > 300u);
        sim_world_free(&w);
    }
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        const sim_world_t *w1 = &g_world[b][0], *w2 = &g_world[b][1];
        assert_int_not_equal(crc_world(w1), crc_world(w2));
        assert_memory_not_equal(w1->height, w2->height, sizeof(float) * SIM_WORLD_VERTS * SIM_WORLD_VERTS);
        assert_true(w1->courses[0].start_x != w2->courses[0].start_x || w1->courses[0].start_y != w2->courses[0].start_y ||
                    w1->courses[0].route[20] != w2->courses[0].route[20]);
        assert_memory_not_equal(&w1->light, &w2->light, sizeof w1->light);
    }
}

/* ---- every biome ------------------------------------------------------------- */

static void test_world_every_biome(void **state)
{
    int b;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        const sim_world_t *w = &g_world[b][0];
        const sim_scene_t *s = &g_scene[b];
        uint32_t kinds[SIM_OBJ_KIND_COUNT] = { 0 }, k, terrain = 0;
        float hmin = 1e30f, hmax = -1e30f;
        for (k = 0; k < w->n_obstacles; k++) kinds[w->obstacles[k].kind]++;
        for (k = 0; k < s->n_batches; k++) if (s->batches[k].object_id == 0) terrain += s->batches[k].count / 3u;
        for (k = 0; k < (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS); k++) {
            hmin = fminf(hmin, w->height[k]);
            hmax = fmaxf(hmax, w->height[k]);
        }
        print_message("%-7s generate %.2f s, scene %.2f s: %u triangles (terrain %u), %u obstacles, relief %.1f m\n",
                      sim_biome_name((sim_biome_t)b), g_gen_s[b], g_scene_s[b], s->n_indices / 3u, terrain, w->n_obstacles, hmax - hmin);
        assert_int_equal(w->biome, b);
        assert_int_equal(sim_world_course_count(w), 3);
        assert_true(w->n_obstacles > 300u);
        assert_true(s->n_indices / 3u < 600000u);
        assert_true(w->light.sun_dir[2] >= sinf(19.9f * 3.14159265f / 180.0f));
        assert_true(w->light.sun_dir[2] <= sinf(65.1f * 3.14159265f / 180.0f));
        assert_true(w->light.haze_m > 100.0f);
        /* What makes each biome itself. */
        switch (b) {
        case SIM_BIOME_MEADOW: assert_true(kinds[SIM_OBJ_FENCE] >= 1 && kinds[SIM_OBJ_TREE] >= 30); break;
        case SIM_BIOME_FOREST: assert_true(kinds[SIM_OBJ_TREE] >= 250 && kinds[SIM_OBJ_SCRUB] >= 250 && kinds[SIM_OBJ_LOG] >= 20); break;
        case SIM_BIOME_SCRUB: assert_true(kinds[SIM_OBJ_SCRUB] >= 400 && kinds[SIM_OBJ_TALL_GRASS] >= 8); break;
        case SIM_BIOME_PARK: assert_true(kinds[SIM_OBJ_BUILDING] >= 5 && kinds[SIM_OBJ_VEHICLE] >= 10); break;
        case SIM_BIOME_HILLS: assert_true(kinds[SIM_OBJ_ROCK] >= 120 && hmax - hmin > 15.0f); break;
        default: break;
        }
        /* Flat to hilly: the hills have the most relief, the park the least. */
        if (b == SIM_BIOME_PARK) assert_true(hmax - hmin < 12.0f);
    }
}

/* ---- terrain against the mesh -------------------------------------------------- */

static void test_world_height_matches_mesh(void **state)
{
    int b;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        const sim_world_t *w = &g_world[b][0];
        const sim_scene_t *s = &g_scene[b];
        uint32_t k, bt, checked = 0;
        for (k = 0; k < (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS); k++) {
            const sim_vertex_t *v = &s->vertices[k];
            assert_float_equal(sim_world_height(w, v->pos[0], v->pos[1]), v->pos[2], 1e-5);
        }
        /* Inside the terrain's triangles the query is the triangle's plane and
         * the normal its normal; the material is the batch's. */
        for (bt = 0; bt < s->n_batches; bt++) {
            const sim_batch_t *ba = &s->batches[bt];
            if (ba->object_id != 0 || ba->first >= (uint32_t)0xffffffffu) continue;
            for (k = 0; k < ba->count / 3u; k += 97u) {
                const uint32_t *t = &s->indices[ba->first + 3u * k];
                const float *p0 = s->vertices[t[0]].pos, *p1 = s->vertices[t[1]].pos, *p2 = s->vertices[t[2]].pos;
                float a = 0.15f + 0.008f * (float)(k % 37u), bb = 0.15f + 0.01f * (float)(k % 23u), c = 1.0f - a - bb;
                float x = a * p0[0] + bb * p1[0] + c * p2[0], y = a * p0[1] + bb * p1[1] + c * p2[1];
                float z = a * p0[2] + bb * p1[2] + c * p2[2], e1[3], e2[3], n[3], q[3], L;
                int i;
                if (t[0] >= (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS) || t[1] >= (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS) ||
                    t[2] >= (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS))
                    continue;   /* the skirt */
                assert_float_equal(sim_world_height(w, x, y), z, 2e-4);
                assert_int_equal(w->tri_mat[sim_world_tri_index(w, x, y)], ba->material);
                for (i = 0; i < 3; i++) { e1[i] = p1[i] - p0[i]; e2[i] = p2[i] - p0[i]; }
                n[0] = e1[1] * e2[2] - e1[2] * e2[1];
                n[1] = e1[2] * e2[0] - e1[0] * e2[2];
                n[2] = e1[0] * e2[1] - e1[1] * e2[0];
                L = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                assert_true(n[2] > 0.0f);   /* counter-clockwise from above */
                sim_world_normal(w, x, y, q);
                assert_true((n[0] * q[0] + n[1] * q[1] + n[2] * q[2]) / L > 0.99999f);
                checked++;
            }
        }
        assert_true(checked > 1500u);
        /* Path ribbons lie 2-4 cm above the terrain, which is level under them,
         * and are what sim_world_material_at reports. */
        {
            uint32_t ribbon = 0;
            for (bt = 0; bt < s->n_batches; bt++) {
                const sim_batch_t *ba = &s->batches[bt];
                uint32_t q;
                if (ba->object_id != 0) continue;
                for (q = 0; q < ba->count; q += 7u) {
                    const sim_vertex_t *v = &s->vertices[s->indices[ba->first + q]];
                    float lift;
                    if (s->indices[ba->first + q] < (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS) || !sim_world_contains(w, v->pos[0], v->pos[1]) ||
                        fabsf(v->pos[0]) > SIM_WORLD_HALF_M - 0.5f || fabsf(v->pos[1]) > SIM_WORLD_HALF_M - 0.5f)
                        continue;
                    lift = v->pos[2] - sim_world_height(w, v->pos[0], v->pos[1]);
                    assert_true(lift > 0.015f && lift < 0.045f);
                    ribbon++;
                }
            }
            assert_true(ribbon > 1000u);
            for (k = 0; k < w->n_paths; k++) {
                const sim_path_t *pa = &w->paths[k];
                uint32_t q, same = 0, total = 0;
                for (q = 0; q < pa->n; q += 3u) {
                    float x = pa->xy[2 * q], y = pa->xy[2 * q + 1];
                    sim_material_t mm = sim_world_material_at(w, x, y);
                    if (!sim_world_contains(w, x, y) || q + 1u >= pa->n) continue;
                    /* On the centreline: the path's (or its centre strip's); a
                     * path crossing on top may cover a few points. */
                    same += mm == (pa->centre_material ? pa->centre_material : pa->material);
                    total++;
                }
                if (!(total == 0 || same * 10u >= total * 9u))
                    fail_msg("%s path %u (material %d centre %d, %u points, on course %d): %u of %u on the centreline", sim_biome_name(w->biome), k, pa->material, pa->centre_material, pa->n, pa->on_course, same, total);
            }
        }
    }
    /* Outside the world the queries clamp to the edge. */
    {
        const sim_world_t *w = &g_world[0][0];
        assert_float_equal(sim_world_height(w, 500.0f, 10.0f), sim_world_height(w, SIM_WORLD_HALF_M, 10.0f), 1e-6);
        assert_float_equal(sim_world_height(w, -1e6f, -1e6f), w->height[0], 1e-6);
        assert_true(sim_world_contains(w, 0.0f, 0.0f));
        assert_false(sim_world_contains(w, 0.0f, 160.5f));
    }
}

/* ---- routes ----------------------------------------------------------------------- */

static void check_route(const sim_world_t *w, const sim_course_t *c)
{
    uint32_t i;
    float d_goal = hypotf(c->goal_x - c->start_x, c->goal_y - c->start_y), s = 0.0f, min_clear = 1e30f, max_slope = 0.0f;
    assert_true(c->n_route >= 100u);
    assert_true(d_goal >= 100.0f && d_goal <= 200.0f);
    assert_true(c->route[0] == c->start_x && c->route[1] == c->start_y);
    assert_true(c->route[2 * c->n_route - 2] == c->goal_x && c->route[2 * c->n_route - 1] == c->goal_y);
    assert_float_equal(c->start_yaw, atan2f(c->route[3] - c->route[1], c->route[2] - c->route[0]), 1e-6);
    for (i = 0; i + 1 < c->n_route; i++) {
        float x0 = c->route[2 * i], y0 = c->route[2 * i + 1], x1 = c->route[2 * i + 2], y1 = c->route[2 * i + 3];
        float L = hypotf(x1 - x0, y1 - y0), yaw = atan2f(y1 - y0, x1 - x0), t;
        assert_true(L > 0.2f && L < 1.5f);
        assert_true(fabsf(x0) < SIM_WORLD_HALF_M - 5.0f && fabsf(y0) < SIM_WORLD_HALF_M - 5.0f);
        for (t = 0.0f; t < L; t += 0.25f) {
            float x = x0 + (x1 - x0) * t / L, y = y0 + (y1 - y0) * t / L, d;
            int a, bq;
            d = sim_world_clearance(w, x, y, yaw, SIM_ROBOT_LENGTH_M, SIM_ROBOT_WIDTH_M, 4.0f, NULL);
            if (d < min_clear) min_clear = d;
            /* Every triangle under the footprint is drivable. */
            for (a = -5; a <= 5; a++)
                for (bq = -3; bq <= 3; bq++) {
                    float lu = 0.1f * (float)a, lv = 0.1167f * (float)bq, n[3], sl;
                    sim_world_normal(w, x + cosf(yaw) * lu - sinf(yaw) * lv, y + sinf(yaw) * lu + cosf(yaw) * lv, n);
                    sl = sqrtf(1.0f - n[2] * n[2]) / n[2];
                    if (sl > max_slope) max_slope = sl;
                }
        }
        /* Independent check every 3 m. */
        if (i % 3u == 0u) assert_true(brute_clearance(w, x0, y0, yaw, SIM_ROBOT_LENGTH_M, SIM_ROBOT_WIDTH_M) >= SIM_COURSE_CLEARANCE_M);
        s += L;
    }
    assert_float_equal(s, c->length_m, 0.05);
    assert_true(min_clear >= SIM_COURSE_CLEARANCE_M);
    assert_true(max_slope <= SIM_COURSE_MAX_SLOPE);
    print_message("  %-7s %-10s %5.1f m to the goal, route %5.1f m, clearance >= %.2f m, slope <= %.3f\n", sim_biome_name(w->biome),
                  c->name, d_goal, c->length_m, min_clear, max_slope);
}

static void test_world_routes_clear_and_drivable(void **state)
{
    int b, s;
    uint32_t i;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++)
        for (s = 0; s < N_SEEDS; s++) {
            const sim_world_t *w = &g_world[b][s];
            const sim_course_t *c;
            for (i = 0; i < sim_course_name_count(); i++) {
                assert_int_equal(sim_world_find_course(w, sim_course_name(i), &c), LRV_OK);
                assert_ptr_equal(c, sim_world_course(w, i));
                check_route(w, c);
            }
        }
}

/* ---- structures ----------------------------------------------------------------- */

/* 4-connected flood over a square grid, cells free when a 0.7 m disc fits
 * (the robot's width: a robot that cannot pass sideways cannot pass). */
typedef struct {
    float x0, y0, step;
    int n;
    uint8_t *state;       /* 0 unknown, 1 blocked, 2 free, 3 reached */
} flood_t;

static int flood_free(const sim_world_t *w, float x, float y)
{
    return sim_world_clearance(w, x, y, 0.0f, 0.0f, 0.0f, 1.0f, NULL) >= 0.5f * SIM_ROBOT_WIDTH_M;
}

static int seg_cross(float ax, float ay, float bx, float by, const float g[4])
{
    float d1 = (bx - ax) * (g[1] - ay) - (by - ay) * (g[0] - ax), d2 = (bx - ax) * (g[3] - ay) - (by - ay) * (g[2] - ax);
    float d3 = (g[2] - g[0]) * (ay - g[1]) - (g[3] - g[1]) * (ax - g[0]), d4 = (g[2] - g[0]) * (by - g[1]) - (g[3] - g[1]) * (bx - g[0]);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

static void test_course_cul_de_sac_is_closed(void **state)
{
    int b, s;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++)
        for (s = 0; s < N_SEEDS; s++) {
            const sim_world_t *w = &g_world[b][s];
            const sim_course_t *c;
            flood_t f;
            int *queue, head = 0, tail = 0, i, j, reached = 0;
            float dseg, area, bound, ax, ay, bx, by, t, L;
            assert_int_equal(sim_world_find_course(w, SIM_COURSE_CUL_DE_SAC, &c), LRV_OK);
            assert_true(c->trap_r > 5.0f);
            /* The trap lies on the straight way to the goal ... */
            ax = c->start_x; ay = c->start_y; bx = c->goal_x; by = c->goal_y;
            L = hypotf(bx - ax, by - ay);
            t = ((c->trap_x - ax) * (bx - ax) + (c->trap_y - ay) * (by - ay)) / (L * L);
            dseg = hypotf(ax + t * (bx - ax) - c->trap_x, ay + t * (by - ay) - c->trap_y);
            assert_true(t > 0.2f && t < 0.8f && dseg < c->trap_r);
            /* ... the route never enters it ... */
            for (i = 0; i < (int)c->n_route; i++)
                assert_true(hypotf(c->route[2 * i] - c->trap_x, c->route[2 * i + 1] - c->trap_y) > c->trap_r + 5.0f);
            /* ... and it is closed: from its centre, with the mouth walled off,
             * the reachable ground is no more than the clearing and its path. */
            f.step = 0.25f;
            f.n = 520;
            f.x0 = c->trap_x - 0.5f * f.step * (float)f.n;
            f.y0 = c->trap_y - 0.5f * f.step * (float)f.n;
            f.state = calloc((size_t)f.n * (size_t)f.n, 1);
            queue = malloc(sizeof(int) * (size_t)f.n * (size_t)f.n);
            assert_non_null(f.state);
            assert_non_null(queue);
            i = f.n / 2; j = f.n / 2;
            f.state[j * f.n + i] = 3;
            queue[tail++] = j * f.n + i;
            while (head < tail) {
                int cur = queue[head++], ci = cur % f.n, cj = cur / f.n, d;
                static const int di[4] = { 1, -1, 0, 0 }, dj[4] = { 0, 0, 1, -1 };
                float cx = f.x0 + f.step * (float)ci, cy = f.y0 + f.step * (float)cj;
                reached++;
                for (d = 0; d < 4; d++) {
                    int ni = ci + di[d], nj = cj + dj[d], nb;
                    float nx = f.x0 + f.step * (float)ni, ny = f.y0 + f.step * (float)nj;
                    if (ni < 0 || nj < 0 || ni >= f.n || nj >= f.n) continue;
                    nb = nj * f.n + ni;
                    if (f.state[nb] == 1 || f.state[nb] == 3) continue;
                    if (seg_cross(cx, cy, nx, ny, c->gate)) continue;
                    if (f.state[nb] == 0) f.state[nb] = flood_free(w, nx, ny) ? 2 : 1;
                    if (f.state[nb] != 2) continue;
                    f.state[nb] = 3;
                    queue[tail++] = nb;
                }
            }
            area = (float)reached * f.step * f.step;
            bound = 3.14159f * (c->trap_r + 2.5f) * (c->trap_r + 2.5f) +
                    hypotf(0.5f * (c->gate[0] + c->gate[2]) - c->trap_x, 0.5f * (c->gate[1] + c->gate[3]) - c->trap_y) *
                        (2.0f * c->trap_path_half_width + 4.0f);
            print_message("  %-7s seed %d cul-de-sac: r %.1f m, reachable %.0f m2 (bound %.0f m2)\n", sim_biome_name(w->biome), s + 1, c->trap_r,
                          area, bound);
            assert_true(area > 300.0f);
            assert_true(area < bound);
            free(f.state);
            free(queue);
        }
}

static void test_course_barrier_blocks(void **state)
{
    int b, s;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++)
        for (s = 0; s < N_SEEDS; s++) {
            const sim_world_t *w = &g_world[b][s];
            const sim_course_t *c;
            float L = 0.0f, half, x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f, step = 0.25f, t;
            uint32_t k;
            int nx, ny, i, j, hits = 0, leaks = 0, *queue, head = 0, tail = 0;
            uint8_t *st;
            float *off, *arc;
            assert_int_equal(sim_world_find_course(w, SIM_COURSE_BARRIER, &c), LRV_OK);
            assert_true(c->n_barrier >= 2u && c->barrier_depth >= 4.0f);
            for (k = 0; k + 1 < c->n_barrier; k++) L += hypotf(c->barrier[2 * k + 2] - c->barrier[2 * k], c->barrier[2 * k + 3] - c->barrier[2 * k + 1]);
            assert_true(L > 50.0f);
            /* The straight line from start to goal runs into tall grass. */
            for (t = 0.0f; t <= 1.0f; t += 0.002f) {
                float x = c->start_x + t * (c->goal_x - c->start_x), y = c->start_y + t * (c->goal_y - c->start_y);
                for (k = 0; k < w->n_shapes; k++) {
                    const sim_obstacle_t *o = sim_world_obstacle(w, w->shapes[k].object_id);
                    if (o->kind == SIM_OBJ_TALL_GRASS && point_in_shape(x, y, &w->shapes[k])) { hits++; break; }
                }
            }
            assert_true(hits > 0);
            /* No way through the band: flood from one side within the band,
             * away from its ends, never reaches the other side. */
            half = 0.5f * c->barrier_depth + 3.0f;
            for (k = 0; k < c->n_barrier; k++) {
                x0 = fminf(x0, c->barrier[2 * k]); x1 = fmaxf(x1, c->barrier[2 * k]);
                y0 = fminf(y0, c->barrier[2 * k + 1]); y1 = fmaxf(y1, c->barrier[2 * k + 1]);
            }
            x0 -= half; y0 -= half; x1 += half; y1 += half;
            nx = (int)((x1 - x0) / step) + 1;
            ny = (int)((y1 - y0) / step) + 1;
            st = calloc((size_t)nx * (size_t)ny, 1);
            off = malloc(sizeof(float) * (size_t)nx * (size_t)ny);
            arc = malloc(sizeof(float) * (size_t)nx * (size_t)ny);
            queue = malloc(sizeof(int) * (size_t)nx * (size_t)ny);
            assert_true(st && off && arc && queue);
            for (j = 0; j < ny; j++)
                for (i = 0; i < nx; i++) {
                    float px = x0 + step * (float)i, py = y0 + step * (float)j, best = 1e30f, bo = 0.0f, ba = 0.0f, acc = 0.0f;
                    for (k = 0; k + 1 < c->n_barrier; k++) {
                        float ax = c->barrier[2 * k], ay = c->barrier[2 * k + 1], dx = c->barrier[2 * k + 2] - ax, dy = c->barrier[2 * k + 3] - ay;
                        float l2 = dx * dx + dy * dy, sl = sqrtf(l2), u = fminf(1.0f, fmaxf(0.0f, ((px - ax) * dx + (py - ay) * dy) / l2));
                        float qx = ax + u * dx - px, qy = ay + u * dy - py, d = hypotf(qx, qy);
                        if (d < best) { best = d; bo = (dx * (py - ay) - dy * (px - ax)) / sl; ba = acc + u * sl; }
                        acc += sl;
                    }
                    off[j * nx + i] = best <= half ? bo : 1e30f;
                    arc[j * nx + i] = ba;
                    if (best <= half && ba > 1.5f && ba < L - 1.5f && bo < -(0.5f * c->barrier_depth + 1.5f) && flood_free(w, px, py)) {
                        st[j * nx + i] = 3;
                        queue[tail++] = j * nx + i;
                    }
                }
            while (head < tail) {
                int cur = queue[head++], ci = cur % nx, cj = cur / nx, d;
                static const int di[4] = { 1, -1, 0, 0 }, dj[4] = { 0, 0, 1, -1 };
                if (off[cur] > 0.5f * c->barrier_depth + 1.5f && off[cur] < 1e29f) leaks++;
                for (d = 0; d < 4; d++) {
                    int ni = ci + di[d], nj = cj + dj[d], nb;
                    if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
                    nb = nj * nx + ni;
                    if (st[nb] != 0 || off[nb] > 1e29f || arc[nb] <= 1.5f || arc[nb] >= L - 1.5f) continue;
                    st[nb] = flood_free(w, x0 + step * (float)ni, y0 + step * (float)nj) ? 3 : 1;
                    if (st[nb] == 3) queue[tail++] = nb;
                }
            }
            print_message("  %-7s seed %d barrier: %.0f m long, %.1f m deep, flood %d cells, %d leaks\n", sim_biome_name(w->biome), s + 1, L,
                          c->barrier_depth, tail, leaks);
            assert_true(tail > 100);
            assert_int_equal(leaks, 0);
            free(st);
            free(off);
            free(arc);
            free(queue);
        }
}

/* ---- obstacles -------------------------------------------------------------------- */

static void test_world_obstacles_on_ground(void **state)
{
    int b, s;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++)
        for (s = 0; s < N_SEEDS; s++) {
            const sim_world_t *w = &g_world[b][s];
            uint32_t k;
            float worst_gap = -1e30f, worst_sink = 0.0f;
            for (k = 0; k < w->n_shapes; k++) {
                const sim_shape_t *sh = &w->shapes[k];
                float bottom = sh->c[2] - sh->half[2], g = lowest_ground(w, sh);
                assert_true(sh->half[0] > 0.0f && sh->half[1] > 0.0f && sh->half[2] > 0.0f);
                assert_true(fabsf(sh->c[0]) < SIM_WORLD_HALF_M && fabsf(sh->c[1]) < SIM_WORLD_HALF_M);
                if (bottom - g > worst_gap) worst_gap = bottom - g;
                if (g - bottom > worst_sink) worst_sink = g - bottom;
                /* No gap under any solid, and none buried more than 1 m. */
                if (bottom > g + 0.01f)
                    fail_msg("shape %u of object %u (kind %d) floats %.3f m", k, sh->object_id, sim_world_obstacle(w, sh->object_id)->kind, bottom - g);
                assert_true(bottom >= g - 1.0f);
                /* Something stands above the ground. */
                assert_true(sh->c[2] + sh->half[2] > g + 0.05f);
            }
            for (k = 0; k < w->n_obstacles; k++) {
                const sim_obstacle_t *o = &w->obstacles[k];
                if (o->kind == SIM_OBJ_TALL_GRASS || o->kind == SIM_OBJ_FENCE) continue;
                assert_true(o->z <= sim_world_height(w, o->x, o->y) + 0.01f);
            }
            if (s == 0) print_message("  %-7s shapes %u: highest bottom %.3f m above lowest ground, deepest %.2f m below\n", sim_biome_name(w->biome),
                                      w->n_shapes, worst_gap, worst_sink);
        }
}

static int cmp_u16(const void *a, const void *b)
{
    return (int)*(const uint16_t *)a - (int)*(const uint16_t *)b;
}

static void test_world_object_ids(void **state)
{
    int b;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        const sim_world_t *w = &g_world[b][0];
        const sim_scene_t *sc = &g_scene[b];
        uint16_t *ids = malloc(sizeof(uint16_t) * (w->n_obstacles + 1u));
        uint32_t k, parts = 0;
        assert_non_null(ids);
        assert_true(w->n_obstacles >= 1u && w->n_obstacles <= 65535u);
        for (k = 0; k < w->n_obstacles; k++) {
            const sim_obstacle_t *o = &w->obstacles[k];
            ids[k] = o->id;
            assert_true(o->id >= 1u);
            assert_int_equal(o->cls, SIM_CLASS_LETHAL);
            assert_true(o->kind >= SIM_OBJ_TREE && o->kind < SIM_OBJ_KIND_COUNT);
            assert_true(o->n_shapes >= 1u);
            assert_ptr_equal(sim_world_obstacle(w, o->id), o);
        }
        qsort(ids, w->n_obstacles, sizeof *ids, cmp_u16);
        for (k = 1; k < w->n_obstacles; k++) assert_true(ids[k] != ids[k - 1]);
        for (k = 0; k < w->n_shapes; k++) {
            const sim_obstacle_t *o = sim_world_obstacle(w, w->shapes[k].object_id);
            assert_non_null(o);
            assert_true(k >= o->first_shape && k < o->first_shape + o->n_shapes);
            assert_true(w->shapes[k].kind == SIM_SHAPE_BOX || w->shapes[k].kind == SIM_SHAPE_CYLINDER);
        }
        /* Every obstacle is drawn, lethal, in batches of its own id. */
        memset(ids, 0, sizeof(uint16_t) * (w->n_obstacles + 1u));
        for (k = 0; k < sc->n_batches; k++) {
            const sim_batch_t *ba = &sc->batches[k];
            if (ba->object_id == 0) {
                assert_int_equal(ba->alpha_test, 0);
                assert_true(ba->material >= SIM_MAT_GRASS && ba->material <= SIM_MAT_MUD);
                continue;
            }
            assert_true(ba->object_id <= w->n_obstacles);
            assert_int_equal(ba->cls, SIM_CLASS_LETHAL);
            ids[ba->object_id] = 1;
            parts++;
        }
        for (k = 1; k <= w->n_obstacles; k++) assert_int_equal(ids[k], 1);
        assert_true(parts >= w->n_obstacles);
        free(ids);
    }
}

static void test_world_clearance_geometry(void **state)
{
    const sim_world_t *w = &g_world[SIM_BIOME_FOREST][0];
    uint32_t k, n = 0;
    (void)state;
    /* Near obstacles of every kind, the indexed clearance matches brute force. */
    for (k = 0; k < w->n_shapes && n < 400; k += 7) {
        const sim_shape_t *s = &w->shapes[k];
        float x = s->c[0] + 1.3f * cosf((float)k), y = s->c[1] + 1.3f * sinf((float)k), yaw = 0.37f * (float)k;
        float d = sim_world_clearance(w, x, y, yaw, 1.0f, 0.7f, 5.0f, NULL), e = brute_clearance(w, x, y, yaw, 1.0f, 0.7f);
        if (e > 5.0f) e = 5.0f;
        assert_float_equal(d, e, 0.015);
        n++;
    }
    {
        uint16_t id = 0;
        const sim_shape_t *s = &w->shapes[0];
        assert_true(sim_world_clearance(w, s->c[0], s->c[1], 0.0f, 1.0f, 0.7f, 3.0f, &id) == 0.0f);
        assert_int_equal(id, s->object_id);
        assert_true(sim_world_clearance(w, 0.0f, 0.0f, 0.0f, 1.0f, 0.7f, 0.0f, &id) == 0.0f);
    }
}

/* ---- scene ------------------------------------------------------------------------- */

static int is_pow2(unsigned v) { return v && !(v & (v - 1u)); }

static void test_scene_buffers_in_range(void **state)
{
    int b, m;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        const sim_scene_t *s = &g_scene[b];
        uint32_t k, next = 0, used[SIM_MAT_COUNT] = { 0 };
        assert_true(s->n_vertices > (uint32_t)(SIM_WORLD_VERTS * SIM_WORLD_VERTS));
        assert_int_equal(s->n_indices % 3u, 0);
        for (k = 0; k < s->n_indices; k++) assert_true(s->indices[k] < s->n_vertices);
        for (k = 0; k < s->n_batches; k++) {
            const sim_batch_t *ba = &s->batches[k];
            assert_int_equal(ba->first, next);
            assert_true(ba->count > 0u && ba->count % 3u == 0u);
            assert_true(ba->material > SIM_MAT_NONE && ba->material < SIM_MAT_COUNT);
            assert_true(ba->cls == SIM_CLASS_TRAVERSABLE || ba->cls == SIM_CLASS_LETHAL);
            assert_true(ba->alpha_test == (ba->material == SIM_MAT_SCRUB || ba->material == SIM_MAT_TALL_GRASS));
            used[ba->material]++;
            next += ba->count;
        }
        assert_int_equal(next, s->n_indices);
        for (k = 0; k < s->n_vertices; k++) {
            const sim_vertex_t *v = &s->vertices[k];
            float L = sqrtf(v->nrm[0] * v->nrm[0] + v->nrm[1] * v->nrm[1] + v->nrm[2] * v->nrm[2]);
            assert_true(fabsf(L - 1.0f) < 1e-3f);
            assert_true(isfinite(v->pos[0]) && isfinite(v->pos[1]) && isfinite(v->pos[2]) && isfinite(v->uv[0]) && isfinite(v->uv[1]));
        }
        for (m = SIM_MAT_GRASS; m < SIM_MAT_COUNT; m++) {
            const sim_texture_t *t = &s->textures[m];
            if (!used[m]) continue;
            assert_non_null(t->rgba);
            assert_true(is_pow2(t->width) && is_pow2(t->height) && t->width >= 256u && t->width <= 512u);
        }
        assert_null(s->textures[SIM_MAT_NONE].rgba);
        assert_memory_equal(&s->light, &g_world[b][0].light, sizeof s->light);
    }
}

/* ---- textures ------------------------------------------------------------------------ */

static const float k_contrast[SIM_MAT_COUNT][2] = {
    [SIM_MAT_GRASS] = { 10.0f, 28.0f }, [SIM_MAT_DIRT] = { 4.0f, 18.0f }, [SIM_MAT_GRAVEL] = { 15.0f, 38.0f },
    [SIM_MAT_PAVEMENT] = { 4.0f, 12.0f }, [SIM_MAT_LEAF_LITTER] = { 10.0f, 30.0f }, [SIM_MAT_MUD] = { 1.5f, 9.0f },
    [SIM_MAT_BARK] = { 8.0f, 26.0f }, [SIM_MAT_FOLIAGE] = { 7.0f, 26.0f }, [SIM_MAT_SCRUB] = { 8.0f, 28.0f },
    [SIM_MAT_TALL_GRASS] = { 8.0f, 28.0f }, [SIM_MAT_ROCK] = { 6.0f, 22.0f }, [SIM_MAT_LOG_WOOD] = { 8.0f, 26.0f },
    [SIM_MAT_BRICK] = { 8.0f, 24.0f }, [SIM_MAT_CAR_PAINT] = { 0.5f, 7.0f }, [SIM_MAT_FENCE_WOOD] = { 5.0f, 18.0f },
    [SIM_MAT_GLASS] = { 2.0f, 12.0f },
};

static void test_texture_contrast_in_range(void **state)
{
    int b, m;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        char line[512];
        int len = snprintf(line, sizeof line, "  %-7s std8:", sim_biome_name((sim_biome_t)b));
        for (m = SIM_MAT_GRASS; m < SIM_MAT_COUNT; m++) {
            const sim_texture_t *t = &g_scene[b].textures[m];
            float sd8, sd32, luma, op;
            uint32_t distinct = 0, k;
            uint8_t seen[4096] = { 0 };
            assert_int_equal(sim_texture_contrast(t, 8, &sd8, &luma, &op), LRV_OK);
            assert_int_equal(sim_texture_contrast(t, 32, &sd32, NULL, NULL), LRV_OK);
            len += snprintf(line + len, sizeof line - (size_t)len, " %.1f", sd8);
            if (sd8 < k_contrast[m][0] || sd8 > k_contrast[m][1])
                fail_msg("%s material %d: std8 %.2f outside [%.1f, %.1f]", sim_biome_name((sim_biome_t)b), m, sd8, k_contrast[m][0],
                         k_contrast[m][1]);
            /* Not flat at a larger scale either (multi-scale structure). */
            assert_true(sd32 >= 0.8f * sd8);
            assert_true(luma > 20.0f && luma < 220.0f);
            if (m == SIM_MAT_SCRUB || m == SIM_MAT_TALL_GRASS) assert_true(op > 0.15f && op < 0.85f);
            else assert_true(op == 1.0f);
            for (k = 0; k < (uint32_t)t->width * t->height; k++) {
                const uint8_t *p = &t->rgba[4 * k];
                uint32_t key = ((uint32_t)p[0] >> 4) << 8 | ((uint32_t)p[1] >> 4) << 4 | ((uint32_t)p[2] >> 4);
                if (p[3] >= 128 && !seen[key]) { seen[key] = 1; distinct++; }
            }
            assert_true(distinct >= 8u);
        }
        print_message("%s\n", line);
    }
}

/* Tall grass: the card texture has a near-regular blade spacing along u (a
 * clear autocorrelation peak of the mid-height opaque profile at 1/16 m, a
 * trough at 3/4 of it), every clump is several cards deep, and the cards stay
 * near their clump's collision cylinder, so what the class layer calls
 * lethal grass is where the vehicle collides. */
static double profile_autocorr(const double *p, int n, int lag)
{
    double mean = 0.0, num = 0.0, den = 0.0;
    int x;
    for (x = 0; x < n; x++) mean += p[x] / n;
    for (x = 0; x < n; x++) {
        num += (p[x] - mean) * (p[(x + lag) % n] - mean);
        den += (p[x] - mean) * (p[x] - mean);
    }
    return den > 0.0 ? num / den : 0.0;
}

static void test_tall_grass_structure(void **state)
{
    int b;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        const sim_texture_t *t = &g_scene[b].textures[SIM_MAT_TALL_GRASS];
        const sim_world_t *w = &g_world[b][0];
        const sim_scene_t *sc = &g_scene[b];
        double prof[512] = { 0 }, r_spacing, r_off, worst_out = 0.0, min_tris_per_clump = 1e9;
        int n = t->width, x, y;
        uint32_t k, i;
        assert_true(n <= 512);
        for (x = 0; x < n; x++)
            for (y = (int)(0.15 * t->height); y < (int)(0.55 * t->height); y++) prof[x] += t->rgba[4 * ((size_t)y * n + x) + 3] >= 128;
        r_spacing = profile_autocorr(prof, n, n / 16);
        r_off = profile_autocorr(prof, n, 3 * n / 64);
        for (k = 0; k < sc->n_batches; k++) {
            const sim_batch_t *ba = &sc->batches[k];
            const sim_obstacle_t *o;
            if (ba->material != SIM_MAT_TALL_GRASS) continue;
            o = sim_world_obstacle(w, ba->object_id);
            assert_non_null(o);
            assert_int_equal(o->kind, SIM_OBJ_TALL_GRASS);
            assert_int_equal(ba->cls, SIM_CLASS_LETHAL);
            if (ba->count / 3.0 / o->n_shapes < min_tris_per_clump) min_tris_per_clump = ba->count / 3.0 / o->n_shapes;
            for (i = ba->first; i < ba->first + ba->count; i++) {
                const sim_vertex_t *v = &sc->vertices[sc->indices[i]];
                double best = 1e9;
                uint32_t q;
                for (q = o->first_shape; q < o->first_shape + o->n_shapes; q++) {
                    const sim_shape_t *s = &w->shapes[q];
                    double d = hypot(v->pos[0] - s->c[0], v->pos[1] - s->c[1]) - s->half[0];
                    if (d < best) best = d;
                }
                if (best > worst_out) worst_out = best;
            }
        }
        print_message("  %-7s tall grass: autocorrelation %.2f at the blade spacing, %.2f at 3/4 of it; %.0f triangles a clump;"
                      " cards at most %.2f m outside their clump\n",
                      sim_biome_name((sim_biome_t)b), r_spacing, r_off, min_tris_per_clump, worst_out);
        assert_true(r_spacing > 0.2 && r_off < -0.05);
        assert_true(min_tris_per_clump >= 4.0 * 5.0);      /* at least 5 two-sided cards */
        assert_true(worst_out < 0.3);
    }
}

/* Ground colour statistics per biome: material shares, and a 4x4x4 RGB
 * histogram of the ground textures weighted by those shares. */
static void ground_stats(int b, double share[SIM_MAT_COUNT], double hist[64], double mean[3])
{
    const sim_world_t *w = &g_world[b][0];
    uint32_t k, n = (uint32_t)SIM_WORLD_CELLS * SIM_WORLD_CELLS * 2u;
    int m;
    memset(share, 0, sizeof(double) * SIM_MAT_COUNT);
    memset(hist, 0, sizeof(double) * 64);
    mean[0] = mean[1] = mean[2] = 0.0;
    for (k = 0; k < n; k++) share[w->tri_mat[k]] += 1.0 / n;
    for (m = SIM_MAT_GRASS; m <= SIM_MAT_MUD; m++) {
        const sim_texture_t *t = &g_scene[b].textures[m];
        uint32_t np = (uint32_t)t->width * t->height;
        if (share[m] == 0.0) continue;
        for (k = 0; k < np; k++) {
            const uint8_t *p = &t->rgba[4 * k];
            hist[(p[0] >> 6) * 16 + (p[1] >> 6) * 4 + (p[2] >> 6)] += share[m] / np;
            mean[0] += share[m] * p[0] / (255.0 * np);
            mean[1] += share[m] * p[1] / (255.0 * np);
            mean[2] += share[m] * p[2] / (255.0 * np);
        }
    }
}

static void test_biomes_differ(void **state)
{
    double share[SIM_BIOME_COUNT][SIM_MAT_COUNT], hist[SIM_BIOME_COUNT][64], mean[SIM_BIOME_COUNT][3];
    int a, b, k;
    (void)state;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        ground_stats(b, share[b], hist[b], mean[b]);
        print_message("  %-7s ground grass %.2f dirt %.2f gravel %.2f pavement %.2f litter %.2f mud %.2f, mean rgb %.2f %.2f %.2f\n",
                      sim_biome_name((sim_biome_t)b), share[b][1], share[b][2], share[b][3], share[b][4], share[b][5], share[b][6], mean[b][0],
                      mean[b][1], mean[b][2]);
    }
    for (a = 0; a < SIM_BIOME_COUNT; a++)
        for (b = a + 1; b < SIM_BIOME_COUNT; b++) {
            double inter = 0.0, l1 = 0.0, dc;
            for (k = 0; k < 64; k++) inter += fmin(hist[a][k], hist[b][k]);
            for (k = 0; k < SIM_MAT_COUNT; k++) l1 += fabs(share[a][k] - share[b][k]);
            dc = sqrt((mean[a][0] - mean[b][0]) * (mean[a][0] - mean[b][0]) + (mean[a][1] - mean[b][1]) * (mean[a][1] - mean[b][1]) +
                      (mean[a][2] - mean[b][2]) * (mean[a][2] - mean[b][2]));
            print_message("  %s / %s: colour histogram intersection %.2f, material L1 %.2f, mean colour distance %.3f\n",
                          sim_biome_name((sim_biome_t)a), sim_biome_name((sim_biome_t)b), inter, l1, dc);
            /* The ground of two biomes must not look alike in colour. */
            assert_true(inter < 0.75);
            assert_true(dc > 0.02 || l1 > 0.3);
        }
}

/* ---- the lab world (SIM_BIOME_LAB: the closed-loop test course) ----------------------------- */

/* Lab world of seed, generated fresh. */
static void lab_world(sim_world_t *w, uint64_t seed)
{
    assert_int_equal(sim_world_generate(w, SIM_BIOME_LAB, seed), LRV_OK);
}

/* The lab is a biome by name, not one of the counted biomes, and the same
 * (lab, seed) gives the same world and scene, byte for byte. */
static void test_lab_world_deterministic(void **state)
{
    sim_world_t a, b;
    sim_scene_t sa, sb;
    sim_biome_t out = SIM_BIOME_MEADOW;
    const sim_course_t *c = NULL;
    uint32_t k;
    (void)state;
    assert_int_equal(sim_biome_count(), 5u);
    assert_true((uint32_t)SIM_BIOME_LAB >= sim_biome_count());
    assert_int_equal(sim_biome_from_name("lab", &out), LRV_OK);
    assert_int_equal(out, SIM_BIOME_LAB);
    assert_string_equal(sim_biome_name(SIM_BIOME_LAB), "lab");
    assert_non_null(sim_biome_description(SIM_BIOME_LAB));
    assert_null(sim_biome_params((sim_biome_t)(SIM_BIOME_LAB + 1)));
    lab_world(&a, 1);
    lab_world(&b, 1);
    assert_int_equal(crc_world(&a), crc_world(&b));
    assert_int_equal(sim_world_build_scene(&a, &sa), LRV_OK);
    assert_int_equal(sim_world_build_scene(&b, &sb), LRV_OK);
    assert_int_equal(crc_scene(&sa), crc_scene(&sb));
    print_message("lab/1 world crc %08x scene crc %08x (%u triangles)\n", crc_world(&a), crc_scene(&sa), sa.n_indices / 3u);
    sim_scene_free(&sa);
    sim_scene_free(&sb);
    /* One course, "wall"; none of the biomes' courses. */
    assert_int_equal(sim_world_course_count(&a), 1u);
    assert_int_equal(sim_world_find_course(&a, SIM_COURSE_WALL, &c), LRV_OK);
    assert_ptr_equal(c, sim_world_course(&a, 0));
    for (k = 0; k < sim_course_name_count(); k++)
        assert_int_equal(sim_world_find_course(&a, sim_course_name(k), &c), LRV_ERR_NOT_FOUND);
    /* Nothing but the wall stands in it; no paths. */
    assert_int_equal(a.n_obstacles, 6u);
    assert_int_equal(a.n_shapes, 6u);
    assert_int_equal(a.n_paths, 0u);
    for (k = 0; k < a.n_obstacles; k++) assert_int_equal(a.obstacles[k].kind, SIM_OBJ_ROCK);
    /* Another seed, another heading. */
    sim_world_free(&b);
    lab_world(&b, 2);
    assert_true(crc_world(&a) != crc_world(&b));
    assert_true(fabsf(a.courses[0].start_x - b.courses[0].start_x) + fabsf(a.courses[0].start_y - b.courses[0].start_y) > 0.5f);
    sim_world_free(&a);
    sim_world_free(&b);
}

/* The route: 25-30 m start to goal, waypoints about 1 m apart, the robot's
 * footprint everywhere at least the course clearance from every shape (the
 * world's query and the brute-force one), the slope rule, and the wall is
 * what it passes. */
static void test_lab_route_clears_wall(void **state)
{
    uint64_t seed;
    (void)state;
    for (seed = 1; seed <= 4; seed++) {
        sim_world_t w;
        const sim_course_t *c;
        uint32_t i;
        float d_goal, s = 0.0f, min_clear = 1e30f, brute_min = 1e30f, max_slope = 0.0f, bearing, dyaw;
        uint16_t near_id = 0;
        lab_world(&w, seed);
        c = &w.courses[0];
        d_goal = hypotf(c->goal_x - c->start_x, c->goal_y - c->start_y);
        assert_true(d_goal >= 25.0f && d_goal <= 30.0f);
        assert_true(c->route[0] == c->start_x && c->route[1] == c->start_y);
        assert_true(c->route[2 * c->n_route - 2] == c->goal_x && c->route[2 * c->n_route - 1] == c->goal_y);
        /* The start faces the goal (within a degree) and the wall. */
        bearing = atan2f(c->goal_y - c->start_y, c->goal_x - c->start_x);
        dyaw = fabsf(remainderf(c->start_yaw - bearing, 2.0f * 3.14159265f));
        assert_true(dyaw < 0.0175f);
        for (i = 0; i + 1 < c->n_route; i++) {
            float x0 = c->route[2 * i], y0 = c->route[2 * i + 1], x1 = c->route[2 * i + 2], y1 = c->route[2 * i + 3];
            float L = hypotf(x1 - x0, y1 - y0), yaw = atan2f(y1 - y0, x1 - x0), t;
            assert_true(L > 0.2f && L < 1.5f);
            for (t = 0.0f; t < L; t += 0.1f) {
                float x = x0 + (x1 - x0) * t / L, y = y0 + (y1 - y0) * t / L, d, n[3], sl;
                uint16_t id;
                d = sim_world_clearance(&w, x, y, yaw, SIM_ROBOT_LENGTH_M, SIM_ROBOT_WIDTH_M, 6.0f, &id);
                if (d < min_clear) { min_clear = d; near_id = id; }
                d = brute_clearance(&w, x, y, yaw, SIM_ROBOT_LENGTH_M, SIM_ROBOT_WIDTH_M);
                if (d < brute_min) brute_min = d;
                sim_world_normal(&w, x, y, n);
                sl = sqrtf(1.0f - n[2] * n[2]) / n[2];
                if (sl > max_slope) max_slope = sl;
            }
            s += L;
        }
        assert_float_equal(s, c->length_m, 0.05);
        assert_true(c->length_m > d_goal && c->length_m < d_goal + 6.0f);
        assert_true(min_clear >= SIM_COURSE_CLEARANCE_M);
        assert_true(brute_min >= SIM_COURSE_CLEARANCE_M);
        /* ... and not much more: the route goes round the wall's end. */
        assert_true(min_clear < SIM_COURSE_CLEARANCE_M + 1.0f);
        assert_non_null(sim_world_obstacle(&w, near_id));
        assert_int_equal(sim_world_obstacle(&w, near_id)->kind, SIM_OBJ_ROCK);
        assert_true(max_slope <= SIM_COURSE_MAX_SLOPE);
        print_message("  lab seed %llu wall: %.1f m to the goal, route %.1f m, clearance %.2f m (brute %.2f), slope <= %.3f\n",
                      (unsigned long long)seed, d_goal, c->length_m, min_clear, brute_min, max_slope);
        sim_world_free(&w);
    }
}

/* The straight line from start to goal runs into the wall halfway, and the
 * wall is lethal, closed, 6-8 m wide and at least 1 m high. */
static void test_lab_straight_line_hits_wall(void **state)
{
    uint64_t seed;
    (void)state;
    for (seed = 1; seed <= 4; seed++) {
        sim_world_t w;
        const sim_course_t *c;
        float t, t_first = -1.0f, t_last = -1.0f, ux, uy, L, vmin = 1e30f, vmax = -1e30f, wall_len;
        uint32_t k;
        int blocked = 0;
        lab_world(&w, seed);
        c = &w.courses[0];
        L = hypotf(c->goal_x - c->start_x, c->goal_y - c->start_y);
        ux = (c->goal_x - c->start_x) / L;
        uy = (c->goal_y - c->start_y) / L;
        for (t = 0.0f; t <= 1.0f; t += 0.001f) {
            float x = c->start_x + t * (c->goal_x - c->start_x), y = c->start_y + t * (c->goal_y - c->start_y);
            for (k = 0; k < w.n_shapes; k++)
                if (point_in_shape(x, y, &w.shapes[k])) {
                    if (t_first < 0.0f) t_first = t;
                    t_last = t;
                    break;
                }
            /* The robot driving the straight line would collide. */
            if (sim_world_clearance(&w, x, y, atan2f(uy, ux), SIM_ROBOT_LENGTH_M, SIM_ROBOT_WIDTH_M, 1.0f, NULL) == 0.0f) blocked = 1;
        }
        assert_true(t_first > 0.4f && t_last < 0.6f);
        assert_true(blocked);
        /* Extent across the line, height, lethality; neighbours overlap, so no gap. */
        for (k = 0; k < w.n_shapes; k++) {
            const sim_shape_t *sh = &w.shapes[k];
            float v = -uy * (sh->c[0] - c->start_x) + ux * (sh->c[1] - c->start_y);
            float top = sh->c[2] + sh->half[2] - sim_world_height(&w, sh->c[0], sh->c[1]);
            assert_int_equal(sh->kind, SIM_SHAPE_CYLINDER);
            assert_true(top >= 1.0f);
            assert_int_equal(sim_world_obstacle(&w, sh->object_id)->cls, SIM_CLASS_LETHAL);
            vmin = fminf(vmin, v - sh->half[0]);
            vmax = fmaxf(vmax, v + sh->half[0]);
            if (k > 0) {
                const sim_shape_t *p = &w.shapes[k - 1];
                assert_true(hypotf(sh->c[0] - p->c[0], sh->c[1] - p->c[1]) < 0.9f * (sh->half[0] + p->half[0]));
            }
        }
        assert_true(vmax - vmin >= 6.0f && vmax - vmin <= 8.0f);
        assert_true(vmin < 0.0f && vmax > 0.0f);
        /* The course records the wall: its centreline spans the footprint. */
        assert_int_equal(c->n_barrier, 2u);
        wall_len = hypotf(c->barrier[2] - c->barrier[0], c->barrier[3] - c->barrier[1]);
        assert_float_equal(wall_len, vmax - vmin, 0.05);
        assert_true(c->barrier_depth > 1.5f && c->barrier_depth < 2.0f);
        print_message("  lab seed %llu: the straight line meets the wall at %.1f..%.1f m of %.1f m; wall %.1f m wide (%.1f..%.1f m across)\n",
                      (unsigned long long)seed, t_first * L, t_last * L, L, vmax - vmin, vmin, vmax);
        sim_world_free(&w);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_biome_names),
        cmocka_unit_test(test_world_bad_input),
        cmocka_unit_test(test_world_deterministic),
        cmocka_unit_test(test_world_seeds_differ),
        cmocka_unit_test(test_world_every_biome),
        cmocka_unit_test(test_world_height_matches_mesh),
        cmocka_unit_test(test_world_routes_clear_and_drivable),
        cmocka_unit_test(test_course_cul_de_sac_is_closed),
        cmocka_unit_test(test_course_barrier_blocks),
        cmocka_unit_test(test_world_obstacles_on_ground),
        cmocka_unit_test(test_world_object_ids),
        cmocka_unit_test(test_world_clearance_geometry),
        cmocka_unit_test(test_scene_buffers_in_range),
        cmocka_unit_test(test_texture_contrast_in_range),
        cmocka_unit_test(test_tall_grass_structure),
        cmocka_unit_test(test_biomes_differ),
        cmocka_unit_test(test_lab_world_deterministic),
        cmocka_unit_test(test_lab_route_clears_wall),
        cmocka_unit_test(test_lab_straight_line_hits_wall),
    };
    return cmocka_run_group_tests(tests, setup_worlds, teardown_worlds);
}
