/* sim_run.c - see sim_run.h. */
#include "sim/sim_run.h"
#include "sim/sim_course.h"
#include "sim/sim_map.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double terrain_height(const void *ctx, double x, double y)
{
    return (double)sim_world_height((const sim_world_t *)ctx, (float)x, (float)y);
}

lrv_status_t sim_run_open(sim_run_t *s, sim_biome_t biome, uint64_t seed, const char *course,
                          const sim_run_cfg_t *cfg)
{
    static const sim_run_cfg_t def = SIM_RUN_CFG_DEFAULT;
    sim_scene_t scene;
    lrv_status_t st;
    uint32_t i;
    int e;
    if (!s)
        return LRV_ERR_ARG;
    memset(s, 0, sizeof *s);
    s->cfg = cfg ? *cfg : def;
    s->seed = seed;
    if ((unsigned)s->cfg.light >= SIM_LIGHT_COUNT)
        return LRV_ERR_RANGE;
    if ((st = sim_world_generate(&s->world, biome, seed)) != LRV_OK)
        return st;
    s->exposure_gain = 1.0f;
    if (s->cfg.light != SIM_LIGHT_NOON &&
        (st = sim_light_apply(s->cfg.light, &s->world.light, &s->world.light, &s->exposure_gain)) != LRV_OK) {
        sim_world_free(&s->world);
        return st;
    }
    st = sim_world_find_course(&s->world, course ? course : SIM_COURSE_DEFAULT, &s->course);
    if (st == LRV_ERR_NOT_FOUND && !course && sim_world_course_count(&s->world) > 0) {
        s->course = sim_world_course(&s->world, 0);     /* the lab world: its one course */
        st = LRV_OK;
    }
    if (st != LRV_OK) {
        sim_world_free(&s->world);
        return st;
    }
    memset(&scene, 0, sizeof scene);
    if ((st = sim_world_build_scene(&s->world, &scene)) != LRV_OK) {
        sim_world_free(&s->world);
        return st;
    }
    sim_map_colours_from_scene(&scene, s->map_rgb);
    st = sim_render_init(&s->ren, 512, 384);
    if (st == LRV_OK)
        st = sim_render_upload(&s->ren, &scene);
    sim_scene_free(&scene);
    if (st != LRV_OK) {
        sim_render_shutdown(&s->ren);
        sim_world_free(&s->world);
        return st;
    }
    s->route = malloc(sizeof *s->route * s->course->n_route);
    s->blur_tmp = malloc(sizeof(float) * 512u * 384u * 3u);
    if (!s->route || !s->blur_tmp) {
        sim_run_close(s);
        return LRV_ERR_SIZE;
    }
    for (i = 0; i < s->course->n_route; i++) {
        s->route[i][0] = s->course->route[2 * i];
        s->route[i][1] = s->course->route[2 * i + 1];
    }
    s->open = 1;
    s->terrain.height = terrain_height;
    s->terrain.ctx = &s->world;
    s->terrain.obstacles = s->world.shapes;
    s->terrain.n_obstacles = s->world.n_shapes;
    if ((st = sim_vehicle_init(&s->veh, &s->terrain, s->course->start_x, s->course->start_y,
                               s->course->start_yaw)) != LRV_OK
        || (st = sim_follow_init(&s->follow, (const double (*)[2])s->route, s->course->n_route,
                                 s->cfg.speed_mps)) != LRV_OK) {
        sim_run_close(s);
        return st;
    }
    lrv_log_default_rig(&s->rig);
    if (s->cfg.light == SIM_LIGHT_NOON)
        snprintf(s->rig.description, sizeof s->rig.description, "lrv-sim %s seed %llu course %s",
                 sim_biome_name(biome), (unsigned long long)seed, s->course->name);
    else
        snprintf(s->rig.description, sizeof s->rig.description, "lrv-sim %s seed %llu course %s light %s",
                 sim_biome_name(biome), (unsigned long long)seed, s->course->name, sim_light_name(s->cfg.light));
    sim_pose_noise_init(&s->pnoise, NULL, seed ^ 0x5eed5eedull);
    s->exp_rng = seed * 0x9e3779b97f4a7c15ull + 17u;
    for (e = 0; e < LRV_EYE_COUNT; e++)
        s->exposure[e] = 1.0f;
    return sim_run_step(s, 1e-3, 0.0, 0.0);   /* settle, fill the first pose */
}

lrv_status_t sim_run_step(sim_run_t *s, double dt, double cmd_l, double cmd_r)
{
    lrv_status_t st;
    int e;
    if (!s || !s->open)
        return LRV_ERR_STATE;
    if ((st = sim_vehicle_step(&s->veh, &s->terrain, dt, cmd_l, cmd_r)) != LRV_OK)
        return st;
    s->t += dt;
    s->step++;
    sim_vehicle_pose(&s->veh, &s->pose.truth);
    sim_pose_noise_apply(&s->pnoise, dt, &s->pose.truth, &s->pose.measured);
    s->pose.flags = LRV_POSE_F_TRUTH;
    if (s->cfg.vary_exposure)
        for (e = 0; e < LRV_EYE_COUNT; e++) {
            /* log-exposure random walk pulled back towards 1 (Ornstein-Uhlenbeck,
             * tau 8 s, stationary spread about 12%) */
            double le = log(s->exposure[e]), a = exp(-dt / 8.0);
            le = a * le + 0.12 * sqrt(1.0 - a * a) * sim_gauss(&s->exp_rng);
            if (le > 0.25) le = 0.25;
            if (le < -0.25) le = -0.25;
            s->exposure[e] = (float)exp(le);
        }
    return LRV_OK;
}

void sim_run_route_command(sim_run_t *s, double *cmd_l, double *cmd_r)
{
    sim_follow_step(&s->follow, &s->veh, cmd_l, cmd_r);
}

int sim_run_route_done(const sim_run_t *s)
{
    return s->follow.done;
}

/* splitmix64 finaliser: decorrelates nearby seeds */
static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static void add_noise(uint8_t *rgb, size_t n, float sigma, uint64_t seed)
{
    uint64_t rng = mix64(seed);
    size_t i;
    for (i = 0; i < n; i++) {
        double v = rgb[i] + sigma * sim_gauss(&rng);
        rgb[i] = v <= 0 ? 0 : v >= 255 ? 255 : (uint8_t)(v + 0.5);
    }
}

/* Separable Gaussian blur of an RGB image in place, radius 3 sigma (at most
 * 4 px), edges clamped. */
static void blur_rgb(uint8_t *rgb, float *tmp, int w, int h, float sigma)
{
    float k[9], sum = 0.0f;
    int r = (int)ceilf(3.0f * sigma), x, y, c, i;
    if (r > 4) r = 4;
    if (r < 1) return;
    for (i = -r; i <= r; i++) sum += k[i + r] = expf(-0.5f * (float)(i * i) / (sigma * sigma));
    for (i = 0; i <= 2 * r; i++) k[i] /= sum;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (c = 0; c < 3; c++) {
                float a = 0.0f;
                for (i = -r; i <= r; i++) {
                    int xx = x + i < 0 ? 0 : x + i >= w ? w - 1 : x + i;
                    a += k[i + r] * rgb[((size_t)y * w + xx) * 3 + c];
                }
                tmp[((size_t)y * w + x) * 3 + c] = a;
            }
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (c = 0; c < 3; c++) {
                float a = 0.0f;
                for (i = -r; i <= r; i++) {
                    int yy = y + i < 0 ? 0 : y + i >= h ? h - 1 : y + i;
                    a += k[i + r] * tmp[((size_t)yy * w + x) * 3 + c];
                }
                rgb[((size_t)y * w + x) * 3 + c] = (uint8_t)(a + 0.5f);
            }
}

lrv_status_t sim_run_render(sim_run_t *s, sim_eye_frame_t *out)
{
    sim_view_t v;
    sim_frame_t f;
    lrv_status_t st;
    const lrv_cam_calib_t *cal;
    size_t n;
    int cam;
    if (!s || !s->open || !out || !out->left || !out->right)
        return LRV_ERR_ARG;
    if (out->eye >= LRV_EYE_COUNT || out->res >= LRV_RES_COUNT)
        return LRV_ERR_RANGE;
    cal = &s->rig.cam[out->eye][out->res];
    out->width = cal->width;
    out->height = cal->height;
    out->frame = s->frames[out->eye][out->res]++;
    out->exposure = s->exposure[out->eye];
    if (s->cfg.light != SIM_LIGHT_NOON)
        out->exposure *= s->exposure_gain;
    n = (size_t)cal->width * cal->height * 3u;
    for (cam = 0; cam < 2; cam++) {
        memset(&v, 0, sizeof v);
        v.cal = *cal;
        sim_camera_pose(&s->pose.truth, cal, cam, v.R_world_cam, v.t_world_cam);
        v.exposure = out->exposure;
        v.near_m = 0.1f;
        v.far_m = 1500.0f;
        memset(&f, 0, sizeof f);
        f.rgb = cam ? out->right : out->left;
        if (cam == 0) {
            f.depth_m = out->depth_m;
            f.object_id = out->object_id;
            f.material = out->material;
            f.cls = out->cls;
        }
        if ((st = sim_render_view(&s->ren, &v, &f)) != LRV_OK)
            return st;
        if (f.depth_m) {
            /* ground-truth depth on a 1/1024 m grid: far finer than any use of it,
             * and the zero low mantissa bits make the log's depth planes compress */
            size_t i, np = (size_t)cal->width * cal->height;
            for (i = 0; i < np; i++)
                f.depth_m[i] = rintf(f.depth_m[i] * 1024.0f) * (1.0f / 1024.0f);
        }
        if (s->cfg.blur_px > 0.0f)
            blur_rgb(f.rgb, s->blur_tmp, cal->width, cal->height,
                     s->cfg.blur_px * (float)cal->width / 512.0f);
        if (s->cfg.noise_dn > 0.0f)
            add_noise(f.rgb, n, s->cfg.noise_dn,
                      mix64(s->seed) ^ (s->step << 8) ^ (uint64_t)(out->eye * 4 + out->res * 2 + cam + 1));
    }
    return LRV_OK;
}

void sim_run_close(sim_run_t *s)
{
    if (!s)
        return;
    sim_render_shutdown(&s->ren);
    sim_world_free(&s->world);
    free(s->route);
    free(s->blur_tmp);
    s->route = NULL;
    s->blur_tmp = NULL;
    s->open = 0;
}
