/* lrv-simcheck - is the simulator hard enough?  Measures, per biome, what
 * the acceptance asks of the simulated world:
 *   stereo     OpenCV StereoBM (512x384, 64 disparities, block 9) against the
 *              ground-truth disparity f*B/Z, by surface kind, beside StereoBM
 *              on the real Middlebury pairs;
 *   histogram  a colour-histogram classifier (nearest class mean of a 4x4x4
 *              RGB histogram of 16x16 patches) trained on one biome's near
 *              range, evaluated near and far on every biome.
 * Writes a Markdown report (default build/simcheck.md). */
#include "cv/lrv_cv_ref.h"
#include "eval/lrv_middlebury.h"
#include "eval/lrv_stereo_eval.h"
#include "sim/sim_biome.h"
#include "sim/sim_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define W 512
#define H 384
#define N (W * H)
#define FRAMES 4            /* per course and eye, spaced along its route */
#define SPACING_M 30.0
#define COURSES 3
#define VIEWS (FRAMES * COURSES * 2)
#define PATCH 16
#define NEAR_M 12.0

static sim_run_t sim;
static uint8_t left[N * 3], right[N * 3], mat[N], cls[N];
static float depth[N], gtd[N];
static uint16_t oid[N], disp16[N];
static lrv_mb_pair_t mb;

typedef struct {
    lrv_stereo_score_t all, ground, grass, obstacle;
    uint64_t sky, sky_matched;
} stereo_row_t;

/* Patch samples for the histogram classifier: 64-bin normalised histogram,
 * binary class, distance band. */
typedef struct {
    float h[64];
    uint8_t lethal, far;
} patch_t;

#define MAX_PATCHES (VIEWS * (W / PATCH) * (H / PATCH))
static patch_t patches[SIM_BIOME_COUNT][MAX_PATCHES];
static uint32_t n_patches[SIM_BIOME_COUNT];

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void collect_patches(sim_biome_t b)
{
    int px, py, x, y;
    for (py = 0; py + PATCH <= H; py += PATCH)
        for (px = 0; px + PATCH <= W; px += PATCH) {
            patch_t *p;
            int lethal = 0, trav = 0, other = 0, k;
            double dsum = 0;
            if (n_patches[b] >= MAX_PATCHES)
                return;
            p = &patches[b][n_patches[b]];
            memset(p, 0, sizeof *p);
            for (y = py; y < py + PATCH; y++)
                for (x = px; x < px + PATCH; x++) {
                    size_t i = (size_t)y * W + x;
                    const uint8_t *c = left + 3 * i;
                    p->h[(c[0] >> 6) * 16 + (c[1] >> 6) * 4 + (c[2] >> 6)] += 1.0f / (PATCH * PATCH);
                    if (cls[i] == SIM_CLASS_LETHAL) lethal++;
                    else if (cls[i] == SIM_CLASS_TRAVERSABLE) trav++;
                    else other++;
                    if (cls[i] != SIM_CLASS_SKY) dsum += depth[i];
                }
            /* only patches that are three-quarters one class and not sky */
            if (other > 0 || (lethal < PATCH * PATCH * 3 / 4 && trav < PATCH * PATCH * 3 / 4))
                continue;
            p->lethal = lethal > trav;
            p->far = dsum / (double)(lethal + trav) > NEAR_M;
            for (k = 0; k < 64; k++)
                if (p->h[k] < 0) p->h[k] = 0;
            n_patches[b]++;
        }
}

static void score_frame(stereo_row_t *row, const sim_run_t *s)
{
    float fb = s->rig.cam[0][0].fx * s->rig.cam[0][0].baseline_m;
    static float g[N];
    static uint8_t m_ground[N], m_grass[N], m_obst[N];
    size_t i;
    for (i = 0; i < N; i++) {
        float d = depth[i] > 0 ? fb / depth[i] : 0.0f;
        gtd[i] = d > 0 && d < 64.0f ? d : 0.0f;
        m_ground[i] = m_grass[i] = m_obst[i] = 0;
        if (cls[i] == SIM_CLASS_SKY) {
            row->sky++;
            row->sky_matched += disp16[i] != 0;
            continue;
        }
        if (oid[i] == 0) m_ground[i] = 1;
        else {
            const sim_obstacle_t *o = sim_world_obstacle(&s->world, oid[i]);
            if (o && o->kind == SIM_OBJ_TALL_GRASS) m_grass[i] = 1;
            else m_obst[i] = 1;
        }
    }
    memcpy(g, gtd, sizeof g);
    lrv_stereo_score_add(&row->all, disp16, g, NULL, W, H);
    lrv_stereo_score_add(&row->ground, disp16, g, m_ground, W, H);
    lrv_stereo_score_add(&row->grass, disp16, g, m_grass, W, H);
    lrv_stereo_score_add(&row->obstacle, disp16, g, m_obst, W, H);
}

static int run_course(sim_biome_t b, uint64_t seed, const char *course, stereo_row_t *row)
{
    sim_eye_frame_t f;
    int k, e, guard = 0;
    if (sim_run_open(&sim, b, seed, course, NULL) != LRV_OK) {
        fprintf(stderr, "lrv-simcheck: cannot open the %s world\n", sim_biome_name(b));
        return -1;
    }
    for (k = 0; k < FRAMES; k++) {
        while (sim.veh.odometer_m < SPACING_M * k && !sim_run_route_done(&sim) && guard++ < 20000) {
            double l, r;
            sim_run_route_command(&sim, &l, &r);
            if (sim_run_step(&sim, 0.1, l, r) != LRV_OK)
                break;
        }
        for (e = 0; e < LRV_EYE_COUNT; e++) {
            memset(&f, 0, sizeof f);
            f.eye = (uint8_t)e;
            f.res = LRV_RES_HIGH;
            f.left = left; f.right = right; f.depth_m = depth; f.object_id = oid; f.material = mat; f.cls = cls;
            if (sim_run_render(&sim, &f) != LRV_OK || lrv_cv_stereobm(left, right, W, H, 64, 9, disp16) != LRV_OK) {
                sim_run_close(&sim);
                return -1;
            }
            score_frame(row, &sim);
            collect_patches(b);
        }
    }
    sim_run_close(&sim);
    return 0;
}

static int run_biome(sim_biome_t b, uint64_t seed, stereo_row_t *row)
{
    static const char *courses[COURSES] = { "default", "cul-de-sac", "barrier" };
    int c;
    for (c = 0; c < COURSES; c++)
        if (run_course(b, seed, courses[c], row) != 0)
            return -1;
    return 0;
}

static void print_score(FILE *o, const char *what, const lrv_stereo_score_t *s)
{
    if (s->evaluated == 0) fprintf(o, " %s: - |", what);
    else fprintf(o, " %.1f%% / %.1f%% |", 100.0 * lrv_stereo_density(s), 100.0 * lrv_stereo_bad2(s));
}

/* Nearest class mean (L1) trained on the near patches of biome t; balanced:
 * report the mean of the two classes' error rates instead of the error. */
static void histogram_table(FILE *o, int balanced)
{
    int t, b, k;
    if (!balanced)
        fprintf(o, "\n## Colour-histogram classifier\n\n"
               "Nearest class mean (L1 distance) on 4x4x4 RGB histograms of 16x16 patches, trained on the"
               " near range (< %.0f m) of one biome, binarized error on patches of every biome (patches at"
               " least 75%% one class, no sky), near and far.  Rows: training biome (traversable + lethal"
               " training patches); columns: test biome, near / far error.\n\n| trained on |", NEAR_M);
    else
        fprintf(o, "\nThe same, balanced error (mean of the traversable and the lethal patches' error rates),"
               " since most patches are traversable:\n\n| trained on |");
    for (b = 0; b < SIM_BIOME_COUNT; b++) fprintf(o, " %s |", sim_biome_name((sim_biome_t)b));
    fprintf(o, "\n|---|");
    for (b = 0; b < SIM_BIOME_COUNT; b++) fprintf(o, "---|");
    fprintf(o, "\n");
    for (t = 0; t < SIM_BIOME_COUNT; t++) {
        double mean[2][64] = { { 0 } };
        uint32_t cnt[2] = { 0, 0 }, i;
        for (i = 0; i < n_patches[t]; i++) {
            const patch_t *p = &patches[t][i];
            if (p->far) continue;
            cnt[p->lethal]++;
            for (k = 0; k < 64; k++) mean[p->lethal][k] += p->h[k];
        }
        fprintf(o, "| %s (%u+%u) |", sim_biome_name((sim_biome_t)t), cnt[0], cnt[1]);
        if (!cnt[0] || !cnt[1]) {
            for (b = 0; b < SIM_BIOME_COUNT; b++) fprintf(o, " n/a |");
            fprintf(o, "\n");
            continue;
        }
        for (k = 0; k < 64; k++) { mean[0][k] /= cnt[0]; mean[1][k] /= cnt[1]; }
        for (b = 0; b < SIM_BIOME_COUNT; b++) {
            uint32_t err[2][2] = { { 0, 0 }, { 0, 0 } }, tot[2][2] = { { 0, 0 }, { 0, 0 } };
            double e[2];
            int f;
            for (i = 0; i < n_patches[b]; i++) {
                const patch_t *p = &patches[b][i];
                double d0 = 0, d1 = 0;
                for (k = 0; k < 64; k++) { d0 += fabs(p->h[k] - mean[0][k]); d1 += fabs(p->h[k] - mean[1][k]); }
                tot[p->far][p->lethal]++;
                err[p->far][p->lethal] += (d1 < d0) != p->lethal;
            }
            for (f = 0; f < 2; f++) {
                uint32_t t0 = tot[f][0], t1 = tot[f][1];
                if (!balanced) e[f] = t0 + t1 ? (double)(err[f][0] + err[f][1]) / (t0 + t1) : 0.0;
                else e[f] = 0.5 * ((t0 ? (double)err[f][0] / t0 : 0.0) + (t1 ? (double)err[f][1] / t1 : 0.0));
            }
            fprintf(o, " %.1f%% / %.1f%% |", 100.0 * e[0], 100.0 * e[1]);
        }
        fprintf(o, "\n");
    }
}

int main(int argc, char **argv)
{
    const char *out = "build/simcheck.md", *mbdir;
    static stereo_row_t rows[SIM_BIOME_COUNT];
    static const char *mbn[2] = { "cones", "Adirondack" };
    uint64_t seed = 1001;
    FILE *o;
    int b, i;
    double t0 = now_s();
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
        else {
            fprintf(argc > 1 && !strcmp(argv[i], "--help") ? stdout : stderr,
                    "usage: lrv-simcheck [-o REPORT.md] [--seed N]\n"
                    "  renders %d views (both eyes, along the three courses) of every biome\n"
                    "  (world seed N, default 1001) and writes the stereo and colour-histogram\n"
                    "  realism figures (default build/simcheck.md)\n", VIEWS);
            return strcmp(argv[i], "--help") ? 2 : 0;
        }
    }
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        fprintf(stderr, "lrv-simcheck: %s (seed %llu): %d views...\n", sim_biome_name((sim_biome_t)b),
                (unsigned long long)seed, VIEWS);
        if (run_biome((sim_biome_t)b, seed, &rows[b]) != 0)
            return 1;
    }
    if (!(o = fopen(out, "w"))) {
        fprintf(stderr, "lrv-simcheck: cannot write %s\n", out);
        return 1;
    }
    fprintf(o, "# Simulator realism check\n\nWorld seed %llu: per biome %d views at 512x384, both eyes, %d frames"
               " %.0f m apart along each of the three courses; %.0f s.\n\n## Stereo: OpenCV StereoBM\n\n"
               "StereoBM, 64 disparities, block 9, OpenCV defaults otherwise, against the ground-truth"
               " disparity f*B/Z (pixels whose true disparity is below 64).  Each cell: density"
               " (share of pixels that got a disparity) / bad-2 (share of those off by more than 2 px)."
               "  Sky: share of sky pixels that got a (necessarily false) disparity.\n\n"
               "| data | all | textured ground | tall grass | other obstacles | sky matched |\n"
               "|---|---|---|---|---|---|\n", (unsigned long long)seed, VIEWS, FRAMES, SPACING_M, now_s() - t0);
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        fprintf(o, "| sim %s |", sim_biome_name((sim_biome_t)b));
        print_score(o, "all", &rows[b].all);
        print_score(o, "ground", &rows[b].ground);
        print_score(o, "grass", &rows[b].grass);
        print_score(o, "obstacle", &rows[b].obstacle);
        fprintf(o, " %.1f%% |\n", rows[b].sky ? 100.0 * rows[b].sky_matched / rows[b].sky : 0.0);
    }
    if ((mbdir = lrv_mb_dir()) != NULL) {
        for (i = 0; i < 2; i++) {
            lrv_stereo_score_t s;
            memset(&s, 0, sizeof s);
            if (lrv_mb_load(mbdir, mbn[i], &mb) != LRV_OK) continue;
            if (lrv_cv_stereobm(mb.left, mb.right, mb.width, mb.height, 64, 9, disp16) != LRV_OK) continue;
            lrv_stereo_score_add(&s, disp16, mb.gt_disp, mb.mask, mb.width, mb.height);
            fprintf(o, "| real Middlebury %s (%dx%d, its mask) |", mbn[i], mb.width, mb.height);
            print_score(o, "all", &s);
            fprintf(o, " - | - | - | - |\n");
        }
    } else {
        fprintf(o, "| real Middlebury | not found (set LRV_DATA or run from the repository) | | | | |\n");
    }
    histogram_table(o, 0);
    histogram_table(o, 1);
    fclose(o);
    fprintf(stderr, "lrv-simcheck: wrote %s in %.0f s\n", out, now_s() - t0);
    return 0;
}
