/* lrv_drive_main.c - lrv-drive: the closed loop in one process
 * (platform/nav/nav_drive.h): drives a course of a simulated world with the
 * fast and slow loops of both eyes, the short-range maps, the h-polar map,
 * the planners and the controller, lock-stepped on simulated time, and
 * reports time to goal, distance, interventions, collisions, the loops'
 * compute against their periods and the map's accuracy; or, with
 * --plot-paths, draws several runs' driven paths over the world's map. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "eval/lrv_extractors.h"
#include "nav/nav_drive.h"
#include "sim/sim_biome.h"

#define PROG "lrv-drive"
#define MAX_PLOT 4

static void usage(FILE *f)
{
    nd_cfg_t d;
    nd_cfg_default(&d);
    fprintf(f,
            "usage: " PROG " --biome B --seed S [--course C] --long-range on|off [options]\n"
            "       " PROG " --plot-paths OUT.png RUN.json [RUN.json ...]\n"
            "\n"
            "Drives a course of a simulated world closed-loop: both eyes' fast loops (160x120 stereo,\n"
            "10 Hz) and slow loops (supervisor and long-range classifier, 512x384, 2 Hz), the short-range\n"
            "maps, the h-polar map and Dijkstra to the goal (2 Hz), the short-range planner (arcs checked\n"
            "with libccd) and the controller (10 Hz), lock-stepped on simulated time: the same arguments\n"
            "give the same trajectory.  Runs until the true position is within 2 m of the goal or the time\n"
            "limit.  An operator with ground truth intervenes when the robot collides or has moved less\n"
            "than 1 m in 30 s: it is put back on the course's reference route at the nearest point.\n"
            "\n"
            "  --biome B        meadow, forest, scrub, park, hills, or lab (the test world; default lab)\n"
            "  --seed S         world seed (held-out worlds: 9000 and up; default 1)\n"
            "  --course C       default, cul-de-sac, barrier (lab: wall); default: the world's first\n"
            "  --long-range on|off  the long-range classifier feeds the h-polar map (off: stereo only,\n"
            "                   cells beyond the short-range grids unexplored); required\n"
            "  --features F     the slow loop's feature extractor (default %s):\n",
            lrv_extractor_at(LRV_EXTRACTOR_DEFAULT)->name);
    lrv_extractors_help(f, "                     ");
    fprintf(f,
            "  --time-limit S   simulated seconds before giving up (default %.0f)\n"
            "  --json F         one JSON object: reached_goal, time_s, distance_m, interventions,\n"
            "                   collisions, the loops, the map accuracy, the driven path\n"
            "  --png DIR        a figure every N slow frames: both eyes with the classifier, the\n"
            "                   short-range map with the arcs, the h-polar cost map with route and goal\n"
            "  --png-every N    (default %d)\n"
            "  --log F          an lrv log of the drive (stereo at both resolutions, ground truth,\n"
            "                   poses), readable by lrv-log and lrv-replay\n"
            "  --no-map-accuracy  skip scoring the map against the world's ground truth\n"
            "  --quiet          no progress lines\n"
            "  --plot-paths OUT.png A.json [B.json ...]  the driven paths of up to %d runs of one\n"
            "                   world and course over its map (the route white, interventions crosses)\n",
            d.time_limit_s, d.png_every, MAX_PLOT);
}

typedef struct {
    nd_cfg_t cfg;
    const char *json;
    int have_lr, have_biome;
    const char *plot_out;
    const char *plot_in[MAX_PLOT];
    int n_plot;
} opts_t;

static int parse_value(opts_t *o, const char *a, const char *v)
{
    char *end;
    errno = 0;
    if (!strcmp(a, "--biome")) {
        if (sim_biome_from_name(v, &o->cfg.biome) != LRV_OK) {
            fprintf(stderr, PROG ": no biome '%s' (meadow, forest, scrub, park, hills, lab)\n", v);
            return -1;
        }
        o->have_biome = 1;
    } else if (!strcmp(a, "--seed")) {
        const unsigned long long s = strtoull(v, &end, 10);
        if (errno || *end || end == v || v[0] == '-') { fprintf(stderr, PROG ": --seed needs an integer, not '%s'\n", v); return -1; }
        o->cfg.seed = s;
    } else if (!strcmp(a, "--course")) o->cfg.course = v;
    else if (!strcmp(a, "--long-range")) {
        if (strcmp(v, "on") && strcmp(v, "off")) { fprintf(stderr, PROG ": --long-range must be on or off, not '%s'\n", v); return -1; }
        o->cfg.long_range = !strcmp(v, "on");
        o->have_lr = 1;
    } else if (!strcmp(a, "--features")) {
        o->cfg.extractor = lrv_extractor_find(v);
        if (o->cfg.extractor < 0) {
            fprintf(stderr, PROG ": --features must be one of ");
            lrv_extractors_names(stderr);
            fprintf(stderr, ", not '%s'\n", v);
            return -1;
        }
    } else if (!strcmp(a, "--time-limit")) {
        const double t = strtod(v, &end);
        if (errno || *end || end == v || !(t > 0.0 && t <= ND_MAX_TIME_S)) {
            fprintf(stderr, PROG ": --time-limit needs seconds in (0, %.0f], not '%s'\n", ND_MAX_TIME_S, v);
            return -1;
        }
        o->cfg.time_limit_s = t;
    } else if (!strcmp(a, "--png-every")) {
        const long n = strtol(v, &end, 10);
        if (errno || *end || end == v || n < 1 || n > 100000) { fprintf(stderr, PROG ": --png-every needs a positive integer, not '%s'\n", v); return -1; }
        o->cfg.png_every = (int)n;
    } else if (!strcmp(a, "--json")) o->json = v;
    else if (!strcmp(a, "--png")) o->cfg.png_dir = v;
    else if (!strcmp(a, "--log")) o->cfg.log_path = v;
    return 0;
}

static int parse_args(int argc, char **argv, opts_t *o)
{
    memset(o, 0, sizeof *o);
    nd_cfg_default(&o->cfg);
    o->cfg.progress = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); exit(0); }
        else if (!strcmp(a, "--quiet")) o->cfg.progress = 0;
        else if (!strcmp(a, "--no-map-accuracy")) o->cfg.map_accuracy = 0;
        else if (!strcmp(a, "--plot-paths")) {
            if (!v) { fprintf(stderr, PROG ": --plot-paths needs OUT.png and run JSONs\n"); return -1; }
            o->plot_out = v;
            for (i += 2; i < argc; i++) {
                if (o->n_plot == MAX_PLOT) { fprintf(stderr, PROG ": --plot-paths takes at most %d runs\n", MAX_PLOT); return -1; }
                o->plot_in[o->n_plot++] = argv[i];
            }
            if (!o->n_plot) { fprintf(stderr, PROG ": --plot-paths needs at least one run JSON\n"); return -1; }
        } else if (!strcmp(a, "--biome") || !strcmp(a, "--seed") || !strcmp(a, "--course") || !strcmp(a, "--long-range") ||
                   !strcmp(a, "--features") || !strcmp(a, "--time-limit") || !strcmp(a, "--png-every") ||
                   !strcmp(a, "--json") || !strcmp(a, "--png") || !strcmp(a, "--log")) {
            if (!v) { fprintf(stderr, PROG ": %s needs a value\n", a); return -1; }
            if (parse_value(o, a, v)) return -1;
            i++;
        } else {
            fprintf(stderr, PROG ": unknown option '%s' (see --help)\n", a);
            return -1;
        }
    }
    if (!o->plot_out && !o->have_lr) {
        fprintf(stderr, PROG ": say --long-range on or --long-range off (see --help)\n");
        return -1;
    }
    return 0;
}

/* ---- reports ---------------------------------------------------------------------- */

static double pct(uint64_t num, uint64_t den) { return den ? 100.0 * (double)num / (double)den : 0.0; }

static void print_summary(const opts_t *o, const nd_result_t *r)
{
    printf("%s seed %llu course %s, long range %s: %s in %.1f s, %.1f m driven (route %.1f m, straight %.1f m), "
           "%u interventions (%u collisions, %u stuck), %.1f m from the goal at the end; %.1f s wall\n",
           sim_biome_name(o->cfg.biome), (unsigned long long)o->cfg.seed, r->course, o->cfg.long_range ? "on" : "off",
           r->reached_goal ? "reached the goal" : "did not reach the goal", r->time_s, r->distance_m, r->route_m,
           r->straight_m, r->interventions, r->collisions, r->stuck, r->goal_dist_m, r->wall_s);
    printf("  wall: rendering %.1f s, map scoring %.1f s, figures %.1f s, log %.1f s, the rest %.1f s\n", r->render_s,
           r->eval_s, r->picture_s, r->log_s, r->wall_s - r->render_s - r->eval_s - r->picture_s - r->log_s);
    printf("  loop            period   steps   worst ms    mean ms  missed periods  step errors\n");
    for (int l = 0; l < ND_LOOPS; l++) {
        const nd_loop_stats_t *s = &r->loops[l];
        printf("  %-14s %5.0f ms %7u %10.3f %10.3f %15u %12u\n", nd_loop_name(l), (double)s->period_ns * 1e-6, s->steps,
               (double)s->worst_ns * 1e-6, s->steps ? s->total_ns * 1e-6 / s->steps : 0.0, s->overruns, r->step_errors[l]);
    }
    if (!r->acc_evals) return;
    printf("  map accuracy (%u maps; a cell is lethal when any of its footprint is):\n"
           "  band m        cells/map  known %%  correct %%  lethal found %%  free found %%\n", r->acc_evals);
    for (int b = 0; b < ND_BANDS; b++) {
        const nd_acc_t *a = &r->acc[b];
        printf("  %5.0f-%-5.0f %11.0f %8.1f %10.1f %15.1f %13.1f\n", nd_band_lo_m[b], nd_band_lo_m[b + 1],
               (double)a->cells / r->acc_evals, pct(a->known, a->cells), pct(a->correct, a->known),
               pct(a->found_lethal, a->true_lethal), pct(a->found_free, a->true_free));
    }
}

static void json_loops(FILE *f, const nd_result_t *r)
{
    fprintf(f, "  \"loops\": {");
    for (int l = 0; l < ND_LOOPS; l++) {
        const nd_loop_stats_t *s = &r->loops[l];
        fprintf(f, "%s\n    \"%s\": {\"period_ms\": %.1f, \"steps\": %u, \"worst_ms\": %.4f, \"mean_ms\": %.4f, "
                "\"missed_periods\": %u, \"step_errors\": %u}", l ? "," : "", nd_loop_name(l), (double)s->period_ns * 1e-6,
                s->steps, (double)s->worst_ns * 1e-6, s->steps ? s->total_ns * 1e-6 / s->steps : 0.0, s->overruns,
                r->step_errors[l]);
    }
    fprintf(f, "\n  },\n  \"map_accuracy\": {\"maps\": %u, \"bands\": [", r->acc_evals);
    for (int b = 0; b < ND_BANDS; b++) {
        const nd_acc_t *a = &r->acc[b];
        fprintf(f, "%s\n    {\"lo_m\": %.0f, \"hi_m\": %.0f, \"cells\": %llu, \"known\": %llu, \"correct\": %llu, "
                "\"true_lethal\": %llu, \"found_lethal\": %llu, \"true_free\": %llu, \"found_free\": %llu, "
                "\"known_pct\": %.2f, \"correct_pct\": %.2f}", b ? "," : "", nd_band_lo_m[b], nd_band_lo_m[b + 1],
                (unsigned long long)a->cells, (unsigned long long)a->known, (unsigned long long)a->correct,
                (unsigned long long)a->true_lethal, (unsigned long long)a->found_lethal,
                (unsigned long long)a->true_free, (unsigned long long)a->found_free, pct(a->known, a->cells),
                pct(a->correct, a->known));
    }
    fprintf(f, "\n  ]},\n");
}

static int write_json(const opts_t *o, const nd_result_t *r)
{
    FILE *f = fopen(o->json, "w");
    if (!f) {
        fprintf(stderr, PROG ": cannot write %s: %s\n", o->json, strerror(errno));
        return -1;
    }
    fprintf(f, "{\n  \"biome\": \"%s\", \"seed\": %llu, \"course\": \"%s\", \"long_range\": %s, \"features\": \"%s\",\n",
            sim_biome_name(o->cfg.biome), (unsigned long long)o->cfg.seed, r->course, o->cfg.long_range ? "true" : "false",
            lrv_extractor_at(o->cfg.extractor)->name);
    fprintf(f, "  \"reached_goal\": %s, \"time_s\": %.1f, \"distance_m\": %.3f, \"interventions\": %u, "
            "\"collisions\": %u, \"stuck\": %u,\n", r->reached_goal ? "true" : "false", r->time_s, r->distance_m,
            r->interventions, r->collisions, r->stuck);
    fprintf(f, "  \"goal_dist_m\": %.3f, \"route_m\": %.3f, \"straight_m\": %.3f, \"time_limit_s\": %.1f, "
            "\"ticks\": %u, \"slow_frames\": %u, \"plan_reachable\": %u,\n  \"wall_s\": %.2f, \"render_s\": %.2f, "
            "\"map_scoring_s\": %.2f, \"figures_s\": %.2f, \"log_s\": %.2f,\n", r->goal_dist_m, r->route_m, r->straight_m,
            o->cfg.time_limit_s, r->ticks, r->slow_frames, r->plan_reachable, r->wall_s, r->render_s, r->eval_s,
            r->picture_s, r->log_s);
    fprintf(f, "  \"planner_reasons\": [%u, %u, %u, %u, %u, %u, %u, %u], \"wheel_states\": [%u, %u, %u, %u, %u],\n",
            r->sp_reason[0], r->sp_reason[1], r->sp_reason[2], r->sp_reason[3], r->sp_reason[4], r->sp_reason[5],
            r->sp_reason[6], r->sp_reason[7], r->ctl_stop[0], r->ctl_stop[1], r->ctl_stop[2], r->ctl_stop[3], r->ctl_stop[4]);
    json_loops(f, r);
    fprintf(f, "  \"marks\": [");
    for (uint32_t k = 0; k < r->n_marks; k++)
        fprintf(f, "%s[%.3f, %.3f, %.1f, %u]", k ? ", " : "", r->marks[k].x, r->marks[k].y, r->marks[k].t_s,
                r->marks[k].collision);
    fprintf(f, "],\n  \"path_xy\": [");
    for (uint32_t k = 0; k < r->n_path; k++)
        fprintf(f, "%s%.3f, %.3f", k ? (k % 8 ? ", " : ",\n    ") : "", (double)r->path_xy[2 * k], (double)r->path_xy[2 * k + 1]);
    fprintf(f, "]\n}\n");
    if (fclose(f)) {
        fprintf(stderr, PROG ": cannot write %s\n", o->json);
        return -1;
    }
    return 0;
}

/* ---- --plot-paths: read back what write_json wrote -------------------------------------- */

typedef struct {
    char *text;
    char biome[32], course[32];
    unsigned long long seed;
    int long_range;
    float *xy;
    uint32_t n;
    nd_mark_t marks[ND_MAX_MARKS];
    uint32_t n_marks;
    char label[160];
} run_file_t;

static const char *after_key(const char *t, const char *key)
{
    char k[64];
    snprintf(k, sizeof k, "\"%s\":", key);
    const char *p = strstr(t, k);
    if (!p) return NULL;
    p += strlen(k);
    while (*p == ' ') p++;
    return p;
}

static int read_string(const char *t, const char *key, char *out, size_t cap)
{
    const char *p = after_key(t, key);
    if (!p || *p != '"') return -1;
    const char *e = strchr(++p, '"');
    if (!e || (size_t)(e - p) >= cap) return -1;
    memcpy(out, p, (size_t)(e - p));
    out[e - p] = 0;
    return 0;
}

/* Every number of the (possibly nested) array after key, flattened. */
static int read_numbers(const char *t, const char *key, float *xy, uint32_t cap, uint32_t *n)
{
    const char *p = after_key(t, key);
    if (!p || *p != '[') return -1;
    int depth = 0;
    *n = 0;
    for (; *p; p++) {
        if (*p == '[') depth++;
        else if (*p == ']') {
            if (--depth == 0) return 0;
        } else if (*p == '-' || (*p >= '0' && *p <= '9')) {
            char *end;
            const double v = strtod(p, &end);
            if (end == p || *n == cap) return -1;
            xy[(*n)++] = (float)v;
            p = end - 1;
        }
    }
    return -1;
}

static int load_run(const char *path, run_file_t *r)
{
    memset(r, 0, sizeof *r);
    FILE *f = fopen(path, "rb");
    if (!f) { fprintf(stderr, PROG ": cannot read %s: %s\n", path, strerror(errno)); return -1; }
    fseek(f, 0, SEEK_END);
    const long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    r->text = len > 0 ? malloc((size_t)len + 1) : NULL;
    if (!r->text || fread(r->text, 1, (size_t)len, f) != (size_t)len) { fclose(f); fprintf(stderr, PROG ": cannot read %s\n", path); return -1; }
    fclose(f);
    r->text[len] = 0;
    const char *s = after_key(r->text, "seed"), *lr = after_key(r->text, "long_range");
    if (read_string(r->text, "biome", r->biome, sizeof r->biome) || read_string(r->text, "course", r->course, sizeof r->course) ||
        !s || !lr) {
        fprintf(stderr, PROG ": %s is not an lrv-drive --json file (no biome, seed, course, long_range)\n", path);
        return -1;
    }
    r->seed = strtoull(s, NULL, 10);
    r->long_range = !strncmp(lr, "true", 4);
    uint32_t cap = (uint32_t)(len / 4) + 2;
    r->xy = malloc((size_t)cap * sizeof *r->xy);
    float mk[4 * ND_MAX_MARKS];
    uint32_t nm = 0;
    if (!r->xy || read_numbers(r->text, "path_xy", r->xy, cap, &r->n) || read_numbers(r->text, "marks", mk, 4 * ND_MAX_MARKS, &nm)) {
        fprintf(stderr, PROG ": %s: cannot read its path_xy and marks\n", path);
        return -1;
    }
    r->n /= 2;
    for (uint32_t k = 0; k + 3 < nm && r->n_marks < ND_MAX_MARKS; k += 4) {
        r->marks[r->n_marks].x = mk[k];
        r->marks[r->n_marks].y = mk[k + 1];
        r->marks[r->n_marks].t_s = mk[k + 2];
        r->marks[r->n_marks].collision = mk[k + 3] != 0.0f;
        r->n_marks++;
    }
    const char *rg = after_key(r->text, "reached_goal"), *ts = after_key(r->text, "time_s"), *iv = after_key(r->text, "interventions");
    snprintf(r->label, sizeof r->label, "long range %s: %s %.0f s, %ld interventions", r->long_range ? "on" : "off",
             rg && !strncmp(rg, "true", 4) ? "goal in" : "no goal after", ts ? strtod(ts, NULL) : 0.0, iv ? strtol(iv, NULL, 10) : 0L);
    return 0;
}

static int plot_paths(const opts_t *o)
{
    run_file_t runs[MAX_PLOT];
    nd_path_t paths[MAX_PLOT];
    int rc = 0;
    memset(runs, 0, sizeof runs);
    for (int i = 0; i < o->n_plot && !rc; i++) {
        if (load_run(o->plot_in[i], &runs[i])) rc = 1;
        else if (i && (strcmp(runs[i].biome, runs[0].biome) || strcmp(runs[i].course, runs[0].course) || runs[i].seed != runs[0].seed)) {
            fprintf(stderr, PROG ": %s is %s-%llu %s, not %s-%llu %s like %s\n", o->plot_in[i], runs[i].biome, runs[i].seed,
                    runs[i].course, runs[0].biome, runs[0].seed, runs[0].course, o->plot_in[0]);
            rc = 1;
        }
        paths[i] = (nd_path_t){ runs[i].label, runs[i].xy, runs[i].n, runs[i].marks, runs[i].n_marks, runs[i].long_range };
    }
    sim_biome_t b;
    if (!rc && sim_biome_from_name(runs[0].biome, &b) != LRV_OK) {
        fprintf(stderr, PROG ": %s: no biome '%s'\n", o->plot_in[0], runs[0].biome);
        rc = 1;
    }
    char err[256];
    if (!rc && nd_plot_paths(b, runs[0].seed, runs[0].course, paths, o->n_plot, o->plot_out, err, sizeof err) != LRV_OK) {
        fprintf(stderr, PROG ": %s\n", err);
        rc = 1;
    }
    for (int i = 0; i < o->n_plot; i++) {
        free(runs[i].text);
        free(runs[i].xy);
    }
    if (!rc) printf(PROG ": %s\n", o->plot_out);
    return rc;
}

int main(int argc, char **argv)
{
    opts_t o;
    if (parse_args(argc, argv, &o)) return 2;
    if (o.plot_out) return plot_paths(&o);
    if (o.cfg.png_dir && mkdir(o.cfg.png_dir, 0777) && errno != EEXIST) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", o.cfg.png_dir, strerror(errno));
        return 1;
    }
    nd_result_t r;
    const lrv_status_t st = nd_run(&o.cfg, &r);
    if (st != LRV_OK) {
        fprintf(stderr, PROG ": %s\n", r.err);
        nd_result_free(&r);
        return 1;
    }
    print_summary(&o, &r);
    const int rc = o.json && write_json(&o, &r) ? 1 : 0;
    nd_result_free(&r);
    return rc;
}
