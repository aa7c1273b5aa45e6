/* lrv-sim - the simulator: worlds, courses, logs and pictures. */
#include "cv/lrv_image_io.h"
#include "log/lrv_log.h"
#include "sim/sim_biome.h"
#include "sim/sim_course.h"
#include "sim/sim_light.h"
#include "sim/sim_run.h"
#include "vis/lrv_vis.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#define HI_W 512
#define HI_H 384
#define HI_N (HI_W * HI_H)

static void usage(FILE *o)
{
    fprintf(o,
        "usage: lrv-sim COMMAND [options]\n"
        "\n"
        "  list                         the biomes, the courses every world has and the lights\n"
        "  log -o FILE [options]        drive a course's reference route and record an lrv\n"
        "                               log: poses and 160x120 pairs of both eyes at 10 Hz,\n"
        "                               512x384 pairs at 2 Hz, and at 2 Hz the ground truth\n"
        "                               of both resolutions\n"
        "      --frames K               2 Hz frames to record (default 20)\n"
        "      --no-low-res             leave out the 10 Hz 160x120 pairs\n"
        "      --at M                   start recording after driving M metres (default 0)\n"
        "  render --png DIR [options]   one frame of both eyes: left, right, depth and class\n"
        "      --at M                   after driving M metres along the route (default 0)\n"
        "\n"
        "common options:\n"
        "      --biome B                meadow, forest, scrub, park or hills (default meadow);\n"
        "                               or lab, the closed-loop test world (not in list)\n"
        "      --seed N                 world seed (default 1)\n"
        "      --course C               default, cul-de-sac or barrier (default default);\n"
        "                               the lab world has one course, wall (its default)\n"
        "      --noise DN               sensor noise sigma in 8-bit DN (default 0.5, 0 = off)\n"
        "      --blur PX                optics blur sigma in pixels at 512x384 (default 1)\n"
        "      --fixed-exposure         keep the exposure constant (the light's auto-exposure\n"
        "                               gain still applies)\n"
        "      --light L                noon, dusk or overcast (default noon: the biome's own\n"
        "                               light); the same world and route under another light\n"
        "\n"
        "The same biome, seed, course, light and options give a byte-identical log.  A\n"
        "lighting crossing is two logs of one world and route: record the first, then\n"
        "the second with --at (the metres the first drove, in its summary) and --light.\n");
}

typedef struct {
    sim_biome_t biome;
    unsigned long long seed;
    const char *course, *out, *png;
    long frames;
    double at_m;
    int low_res;
    sim_run_cfg_t run;
} opts_t;

static sim_run_t sim;
static uint8_t left[HI_N * 3], right[HI_N * 3], mat[HI_N], cls[HI_N], vis[HI_N * 3];
static float depth[HI_N];
static uint16_t oid[HI_N];

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmd_list(void)
{
    int b;
    uint32_t c;
    printf("biomes:\n");
    for (b = 0; b < SIM_BIOME_COUNT; b++)
        printf("  %-8s %s\n", sim_biome_name((sim_biome_t)b), sim_biome_description((sim_biome_t)b));
    printf("courses (every world has all of them):\n");
    for (c = 0; c < sim_course_name_count(); c++)
        printf("  %s\n", sim_course_name(c));
    printf("lights (--light):\n");
    for (c = 0; c < sim_light_count(); c++)
        printf("  %-8s %s\n", sim_light_name((sim_light_preset_t)c), sim_light_description((sim_light_preset_t)c));
    return 0;
}

static int open_sim(const opts_t *o)
{
    lrv_status_t st = sim_run_open(&sim, o->biome, o->seed, o->course, &o->run);
    if (st == LRV_ERR_NOT_FOUND) {
        fprintf(stderr, "lrv-sim: no course '%s' (try: lrv-sim list)\n", o->course);
        return -1;
    }
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-sim: cannot start the %s world of seed %llu: %s\n",
                sim_biome_name(o->biome), o->seed, lrv_status_str(st));
        return -1;
    }
    return 0;
}

static void frame_bufs(sim_eye_frame_t *f, int eye, int res, int gt)
{
    memset(f, 0, sizeof *f);
    f->eye = (uint8_t)eye;
    f->res = (uint8_t)res;
    f->left = left;
    f->right = right;
    if (gt) {
        f->depth_m = depth;
        f->object_id = oid;
        f->material = mat;
        f->cls = cls;
    }
}

/* Renders eye/res now and writes its stereo record and, with gt, its
 * ground-truth record. */
static lrv_status_t record_eye(lrv_log_writer_t *w, uint64_t t_ns, int eye, int res, int gt)
{
    sim_eye_frame_t f;
    lrv_stereo_frame_t sf;
    lrv_gt_frame_t gf;
    lrv_status_t st;
    frame_bufs(&f, eye, res, gt);
    if ((st = sim_run_render(&sim, &f)) != LRV_OK)
        return st;
    sf.eye = f.eye; sf.res = f.res; sf.width = f.width; sf.height = f.height;
    sf.frame = f.frame; sf.exposure = f.exposure; sf.left = f.left; sf.right = f.right;
    if ((st = lrv_log_write_stereo(w, t_ns, &sf)) != LRV_OK || !gt)
        return st;
    gf.eye = f.eye; gf.res = f.res; gf.width = f.width; gf.height = f.height; gf.frame = f.frame;
    gf.depth_m = f.depth_m; gf.object_id = f.object_id; gf.material = f.material; gf.cls = f.cls;
    return lrv_log_write_gt(w, t_ns, &gf);
}

static int annotate(lrv_log_writer_t *w, uint64_t t_ns, const char *tag, const char *text)
{
    lrv_annotation_t a;
    a.tag = tag;
    a.tag_len = (uint32_t)strlen(tag);
    a.text = text;
    a.text_len = (uint32_t)strlen(text);
    return lrv_log_write_annotation(w, t_ns, &a) == LRV_OK ? 0 : -1;
}

static int cmd_log(const opts_t *o)
{
    lrv_log_writer_t w;
    lrv_status_t st = LRV_OK;
    char text[256];
    long hi = 0;
    uint64_t step = 0, t_ns = 0;
    double t0 = now_s(), last = t0;
    int e;
    if (!o->out) {
        fprintf(stderr, "lrv-sim: log needs -o FILE\n");
        return 2;
    }
    if (open_sim(o) != 0)
        return 1;
    if (lrv_log_writer_open(&w, o->out, &sim.rig, NULL) != LRV_OK) {
        fprintf(stderr, "lrv-sim: cannot write %s: %s\n", o->out, strerror(errno));
        sim_run_close(&sim);
        return 1;
    }
    {   /* --at: drive unrecorded to the start */
        long guard = 0;
        while (sim.veh.odometer_m < o->at_m && !sim_run_route_done(&sim) && guard++ < 100000) {
            double cl, cr;
            sim_run_route_command(&sim, &cl, &cr);
            if (sim_run_step(&sim, 0.1, cl, cr) != LRV_OK) break;
        }
    }
    snprintf(text, sizeof text, "biome %s seed %llu course %s route %.1f m goal (%.1f, %.1f) noise %.2f DN",
             sim_biome_name(o->biome), o->seed, sim.course->name, (double)sim.course->length_m,
             (double)sim.course->goal_x, (double)sim.course->goal_y, (double)o->run.noise_dn);
    if (o->run.light != SIM_LIGHT_NOON) {   /* noon: the text logs had before there were presets */
        size_t n = strlen(text);
        snprintf(text + n, sizeof text - n, " light %s at %.1f m exposure gain %.3f", sim_light_name(o->run.light),
                 sim.veh.odometer_m, (double)sim.exposure_gain);
    }
    if (annotate(&w, 0, "world", text) != 0)
        st = LRV_ERR_IO;
    fprintf(stderr, "lrv-sim: %s -> %s, %ld frames at 2 Hz\n", text, o->out, o->frames);
    /* 10 Hz: pose and low-resolution pairs; every fifth step the 2 Hz pairs. */
    while (st == LRV_OK && hi < o->frames) {
        double cl, cr;
        if (step % 5 == 0) {
            for (e = 0; e < LRV_EYE_COUNT && st == LRV_OK; e++)
                st = record_eye(&w, t_ns, e, LRV_RES_HIGH, 1);
            hi++;
        }
        for (e = 0; o->low_res && e < LRV_EYE_COUNT && st == LRV_OK; e++)
            st = record_eye(&w, t_ns, e, LRV_RES_LOW, step % 5 == 0);
        if (st == LRV_OK)
            st = lrv_log_write_pose(&w, t_ns, &sim.pose);
        if (st != LRV_OK)
            break;
        if (now_s() - last > 2.0 || hi == o->frames) {
            last = now_s();
            fprintf(stderr, "lrv-sim: frame %ld/%ld  t=%.1f s  %.1f m driven  %.2f frames/s  %.1f MB\n",
                    hi, o->frames, (double)t_ns * 1e-9, sim.veh.odometer_m, (double)hi / (last - t0),
                    (double)w.bytes / 1e6);
        }
        sim_run_route_command(&sim, &cl, &cr);
        if ((st = sim_run_step(&sim, 0.1, cl, cr)) != LRV_OK)
            break;
        step++;
        t_ns = step * 100000000ull;
    }
    if (st == LRV_OK) {
        snprintf(text, sizeof text, "%ld frames, %.1f m driven, %u collisions, goal %s", hi,
                 sim.veh.odometer_m, (unsigned)sim.veh.collisions, sim_run_route_done(&sim) ? "reached" : "not reached");
        if (annotate(&w, t_ns, "summary", text) != 0)
            st = LRV_ERR_IO;
    }
    if (lrv_log_writer_close(&w) != LRV_OK && st == LRV_OK)
        st = LRV_ERR_IO;
    sim_run_close(&sim);
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-sim: recording %s failed: %s\n", o->out, lrv_status_str(st));
        return 1;
    }
    fprintf(stderr, "lrv-sim: wrote %s: %ld frames in %.1f s (%s)\n", o->out, hi, now_s() - t0, text);
    return 0;
}

static int write_png(const char *dir, const char *name, int eye, const uint8_t *rgb)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s_%s.png", dir, eye == LRV_EYE_LEFT ? "eye-left" : "eye-right", name);
    if (lrv_png_write_rgb8(p, HI_W, HI_H, rgb) != LRV_OK) {
        fprintf(stderr, "lrv-sim: cannot write %s\n", p);
        return -1;
    }
    printf("%s\n", p);
    return 0;
}

static int cmd_render(const opts_t *o)
{
    int e, rc = 0, guard = 0;
    if (!o->png) {
        fprintf(stderr, "lrv-sim: render needs --png DIR\n");
        return 2;
    }
    if (mkdir(o->png, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "lrv-sim: cannot create %s: %s\n", o->png, strerror(errno));
        return 1;
    }
    if (open_sim(o) != 0)
        return 1;
    while (sim.veh.odometer_m < o->at_m && !sim_run_route_done(&sim) && guard++ < 100000) {
        double cl, cr;
        sim_run_route_command(&sim, &cl, &cr);
        if (sim_run_step(&sim, 0.1, cl, cr) != LRV_OK)
            break;
    }
    for (e = 0; e < LRV_EYE_COUNT && rc == 0; e++) {
        sim_eye_frame_t f;
        frame_bufs(&f, e, LRV_RES_HIGH, 1);
        if (sim_run_render(&sim, &f) != LRV_OK) {
            fprintf(stderr, "lrv-sim: render failed: %s\n", sim_render_last_error(&sim.ren));
            rc = 1;
            break;
        }
        rc |= write_png(o->png, "left", e, left);
        rc |= write_png(o->png, "right", e, right);
        lrv_vis_depth(depth, HI_N, 200.0, vis);
        rc |= write_png(o->png, "depth", e, vis);
        lrv_vis_classes(cls, left, HI_N, vis);
        rc |= write_png(o->png, "class", e, vis);
    }
    sim_run_close(&sim);
    return rc ? 1 : 0;
}

int main(int argc, char **argv)
{
    opts_t o;
    int i;
    memset(&o, 0, sizeof o);
    o.biome = SIM_BIOME_MEADOW;
    o.seed = 1;
    o.frames = 20;
    o.low_res = 1;
    {
        sim_run_cfg_t def = SIM_RUN_CFG_DEFAULT;
        o.run = def;
    }
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    for (i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (!strcmp(a, "--no-low-res")) { o.low_res = 0; continue; }
        if (!strcmp(a, "--fixed-exposure")) { o.run.vary_exposure = 0; continue; }
        if (!strcmp(a, "--help")) { usage(stdout); return 0; }
        if (!v) {
            fprintf(stderr, "lrv-sim: %s needs a value (see lrv-sim --help)\n", a);
            return 2;
        }
        i++;
        if (!strcmp(a, "--biome")) {
            if (sim_biome_from_name(v, &o.biome) != LRV_OK) {
                fprintf(stderr, "lrv-sim: unknown biome '%s' (meadow, forest, scrub, park, hills, lab)\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--seed")) {
            o.seed = strtoull(v, &end, 10);
            if (!end || *end) { fprintf(stderr, "lrv-sim: --seed wants a number, not '%s'\n", v); return 2; }
        } else if (!strcmp(a, "--frames")) {
            o.frames = strtol(v, &end, 10);
            if (!end || *end || o.frames < 1 || o.frames > 100000) {
                fprintf(stderr, "lrv-sim: --frames wants 1..100000, not '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--light")) {
            if (sim_light_from_name(v, &o.run.light) != LRV_OK) {
                fprintf(stderr, "lrv-sim: unknown light '%s' (noon, dusk, overcast; see lrv-sim list)\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--course")) o.course = v;
        else if (!strcmp(a, "-o")) o.out = v;
        else if (!strcmp(a, "--png")) o.png = v;
        else if (!strcmp(a, "--at")) o.at_m = strtod(v, NULL);
        else if (!strcmp(a, "--blur")) {
            o.run.blur_px = strtof(v, &end);
            if (!end || *end || !(o.run.blur_px >= 0.0f && o.run.blur_px <= 1.3f)) {
                fprintf(stderr, "lrv-sim: --blur wants 0..1.3 px, not '%s'\n", v);
                return 2;
            }
        }
        else if (!strcmp(a, "--noise")) {
            o.run.noise_dn = strtof(v, &end);
            if (!end || *end || !(o.run.noise_dn >= 0.0f && o.run.noise_dn <= 50.0f)) {
                fprintf(stderr, "lrv-sim: --noise wants 0..50 DN, not '%s'\n", v);
                return 2;
            }
        } else {
            fprintf(stderr, "lrv-sim: unknown option %s (see lrv-sim --help)\n", a);
            return 2;
        }
    }
    if (!strcmp(argv[1], "list")) return cmd_list();
    if (!strcmp(argv[1], "log")) return cmd_log(&o);
    if (!strcmp(argv[1], "render")) return cmd_render(&o);
    fprintf(stderr, "lrv-sim: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
