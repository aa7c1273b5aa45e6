/* nav_drive_pics.c - the closed loop's pictures: the per-frame figure (seed
 * figures 6.5-6.10: both input frames with the classifier's output, the
 * short-range map with the arcs, the h-polar cost map with the route and
 * the goal) and the top-down plot of driven paths (figures 6.11-6.14). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cv/lrv_cv_ref.h"
#include "cv/lrv_image_io.h"
#include "eval/lrv_replay_eval.h"
#include "eval/lrv_sup_eval.h"
#include "hpolar_geom.h"
#include "lrv_math.h"
#include "nav/nav_drive_internal.h"
#include "sim/sim_course.h"
#include "sim/sim_map.h"

#define FIG_W    (2 * ND_HI_W)          /* 1024 */
#define MAP_PX   512                    /* each map panel */
#define CAP_H    44                     /* two caption lines */
#define FIG_H    (ND_HI_H + MAP_PX + CAP_H)
#define SR_HALF_M 12.0f                 /* the short-range panel: the 20 cm grid's 24 m */
#define HP_HALF_M 100.0f                /* the h-polar panel: 200 m across */

static const float k_white[3] = { 1.0f, 1.0f, 1.0f };
static const float k_yellow[3] = { 1.0f, 0.85f, 0.1f };
static const float k_cyan[3] = { 0.1f, 0.9f, 1.0f };
static const float k_magenta[3] = { 1.0f, 0.2f, 0.9f };
static const float k_red[3] = { 0.9f, 0.1f, 0.1f };
static const float k_grey[3] = { 0.55f, 0.55f, 0.55f };

/* ---- panels ---------------------------------------------------------------------- */

static void blit(uint8_t *fig, int x0, int y0, const uint8_t *rgb, int w, int h)
{
    for (int y = 0; y < h; y++) memcpy(&fig[((size_t)(y0 + y) * FIG_W + x0) * 3], &rgb[(size_t)y * w * 3], (size_t)w * 3);
}

/* The eye's high-resolution left image with its slow loop's classes. */
static void eye_panel(const nd_t *d, int eye, uint8_t *fig, uint8_t *cls_img, uint8_t *wcls, uint8_t *rgb)
{
    const sl_state_t *s = &d->sl[eye];
    const sl_out_t *o = &d->sl_out[eye];
    int n = d->have_sl[eye] && o->pyr_status == LRV_OK ? s->pyr_out.n_windows : 0;
    if (n != o->n_points) n = 0;
    for (int i = 0; i < n; i++) wcls[i] = o->pts[i].cls;
    lrv_rp_paint(n ? s->pyr_out.win : NULL, wcls, n, ND_HI_W, ND_HI_H, cls_img);
    lrv_sup_vis_classes(cls_img, d->hi[eye].left, ND_HI_W * ND_HI_H, rgb);
    blit(fig, eye * ND_HI_W, 0, rgb, ND_HI_W, ND_HI_H);
    lrv_cv_put_text(fig, FIG_W, FIG_H, eye * ND_HI_W + 6, 18, 0.5, eye == 0 ? "left eye: classifier" : "right eye: classifier");
}

static void grid_fill(sim_map_image_t *im, const nav_grid_t *g, float dim)
{
    static const float col[3][3] = { { 0.16f, 0.16f, 0.16f }, { 0.25f, 0.6f, 0.25f }, { 0.9f, 0.15f, 0.1f } };
    const float c = (float)g->cell_mm * 1e-3f;
    for (int j = 0; j < g->n; j++)
        for (int i = 0; i < g->n; i++) {
            const uint8_t st = g->state[j * NAV_GRID_MAX_N + i];
            if (st > NAV_CELL_OBSTACLE || (st == NAV_CELL_UNKNOWN && dim < 1.0f)) continue;
            const float x = (float)g->x0_mm * 1e-3f + (float)i * c, y = (float)g->y0_mm * 1e-3f + (float)j * c;
            const float rgb[3] = { col[st][0] * dim, col[st][1] * dim, col[st][2] * dim };
            sim_map_fill_box(im, x, y, x + c, y + c, rgb, 1.0f);
        }
}

/* An arc of curvature k and length L from the pose, as a polyline. */
static uint32_t arc_points(double x, double y, double yaw, double k, double len, double *xy, uint32_t cap)
{
    uint32_t n = 0;
    for (uint32_t j = 0; j < cap; j++) {
        const double s = len * (double)j / (double)(cap - 1);
        double u, v;
        if (fabs(k) < 1e-6) {
            u = s;
            v = 0.0;
        } else {
            double sn, cs;
            lrv_sincos_det(k * s, &sn, &cs);
            u = sn / k;
            v = (1.0 - cs) / k;
        }
        double sy, cy;
        lrv_sincos_det(yaw, &sy, &cy);
        xy[2 * n] = x + cy * u - sy * v;
        xy[2 * n + 1] = y + sy * u + cy * v;
        n++;
    }
    return n;
}

static void robot_box(sim_map_image_t *im, const lrv_vehicle_pose_t *p, const float rgb[3])
{
    double s, c;
    lrv_sincos_det(p->att_rad[2], &s, &c);
    const double hl = 0.5, hw = 0.35, x = p->pos_m[0], y = p->pos_m[1];
    const double xy[8] = { x + c * hl - s * hw, y + s * hl + c * hw, x - c * hl - s * hw, y - s * hl + c * hw,
                           x - c * hl + s * hw, y - s * hl - c * hw, x + c * hl + s * hw, y + s * hl - c * hw };
    sim_map_fill_polygon(im, xy, 4, rgb, 0.9f);
}

static void short_range_panel(const nd_t *d, uint8_t *fig)
{
    const lrv_vehicle_pose_t *p = &d->sm_out.pose;
    sim_map_image_t im;
    if (sim_map_image_init(&im, (float)p->pos_m[0], (float)p->pos_m[1], SR_HALF_M, MAP_PX / (2.0f * SR_HALF_M)))
        return;
    const float bg[3] = { 0.08f, 0.08f, 0.08f };
    sim_map_clear(&im, bg);
    grid_fill(&im, &d->sm_out.far, 0.75f);
    grid_fill(&im, &d->sm_out.near, 1.0f);
    for (uint32_t a = 0; a < d->sp_out.n_arcs && a < SP_MAX_ARCS; a++) {
        const sp_arc_t *arc = &d->sp_out.arcs[a];
        double xy[2 * 16];
        const double len = arc->blocked ? arc->free_m : arc->length_m;
        const uint32_t n = arc_points(p->pos_m[0], p->pos_m[1], p->att_rad[2], arc->curv_inv_m, len, xy, 16);
        sim_map_polyline(&im, xy, n, 0.6f, arc->blocked ? k_red : k_grey);
    }
    if (d->sp_out.chosen >= 0 && (uint32_t)d->sp_out.chosen < d->sp_out.n_arcs) {
        const sp_arc_t *arc = &d->sp_out.arcs[d->sp_out.chosen];
        double xy[2 * 16];
        const uint32_t n = arc_points(p->pos_m[0], p->pos_m[1], p->att_rad[2], arc->curv_inv_m, arc->length_m, xy, 16);
        sim_map_polyline(&im, xy, n, 1.6f, k_yellow);
    }
    robot_box(&im, p, k_white);
    blit(fig, 0, ND_HI_H, im.rgb, im.w, im.h);
    sim_map_image_free(&im);
    lrv_cv_put_text(fig, FIG_W, FIG_H, 6, ND_HI_H + 18, 0.5, "short range: 10 cm 0-5 m, 20 cm 4-12 m; arcs");
}

static void cost_rgb(uint8_t c, const hp_out_t *m, uint8_t out[3])
{
    if (c >= m->cost_lethal) {
        out[0] = 200; out[1] = 20; out[2] = 20;
        return;
    }
    double t;
    if (c <= m->cost_unexplored) {   /* green at cost_min to grey at unexplored */
        t = (double)(c - m->cost_min) / (double)(m->cost_unexplored - m->cost_min);
        out[0] = (uint8_t)(40 + t * 70);
        out[1] = (uint8_t)(170 - t * 60);
        out[2] = (uint8_t)(60 + t * 50);
    } else {                         /* grey to orange toward lethal */
        t = (double)(c - m->cost_unexplored) / (double)(m->cost_lethal - m->cost_unexplored);
        out[0] = (uint8_t)(110 + t * 140);
        out[1] = (uint8_t)(110 - t * 20);
        out[2] = (uint8_t)(110 - t * 90);
    }
}

static void hpolar_panel(const nd_t *d, uint8_t *fig)
{
    const hp_out_t *m = &d->hp_out;
    sim_map_image_t im;
    if (!d->have_map || sim_map_image_init(&im, (float)m->centre_x_m, (float)m->centre_y_m, HP_HALF_M,
                                           MAP_PX / (2.0f * HP_HALF_M)))
        return;
    for (int j = 0; j < im.h; j++)
        for (int i = 0; i < im.w; i++) {
            const double wx = im.x0 + (i + 0.5) / im.scale, wy = im.y0 - (j + 0.5) / im.scale;
            const int32_t cell = hp_cell_of_world(m->centre_x_m, m->centre_y_m, wx, wy);
            cost_rgb(cell >= 0 ? m->cost[cell] : m->cost_unexplored, m, &im.rgb[((size_t)j * im.w + i) * 3]);
        }
    if (d->have_plan && d->lp_out.n_route > 0) {
        static double xy[2 * LP_MAX_ROUTE];
        uint32_t n = 0;
        for (int32_t k = 0; k < d->lp_out.n_route && k < LP_MAX_ROUTE; k++)
            if (hp_cell_centre_world(m->centre_x_m, m->centre_y_m, d->lp_out.route[k], &xy[2 * n], &xy[2 * n + 1]) == 0)
                n++;
        sim_map_polyline(&im, xy, n, 1.2f, k_cyan);
    }
    sim_map_marker(&im, (float)d->goal_x, (float)d->goal_y, SIM_MAP_MARK_RING, 6.0f, k_magenta);
    robot_box(&im, &m->pose, k_white);
    sim_map_marker(&im, (float)m->pose.pos_m[0], (float)m->pose.pos_m[1], SIM_MAP_MARK_RING, 4.0f, k_white);
    blit(fig, MAP_PX, ND_HI_H, im.rgb, im.w, im.h);
    sim_map_image_free(&im);
    lrv_cv_put_text(fig, FIG_W, FIG_H, MAP_PX + 6, ND_HI_H + 18, 0.5,
                    "h-polar cost, 200 m across: green free, grey unexplored, red lethal; route cyan, goal magenta");
}

static const char *k_reason[8] = { "drive", "goal", "recover", "stuck", "no pose", "stale pose", "stale map", "bad input" };

lrv_status_t nd_picture(nd_t *d, nd_result_t *res)
{
    uint8_t *fig = calloc((size_t)FIG_W * FIG_H * 3, 1);
    uint8_t *cls_img = malloc((size_t)ND_HI_W * ND_HI_H), *rgb = malloc((size_t)ND_HI_W * ND_HI_H * 3);
    uint8_t *wcls = malloc(SL_MAX_POINTS);
    lrv_status_t st = LRV_ERR_SIZE;
    if (fig && cls_img && rgb && wcls) {
        for (int eye = 0; eye < ND_EYES; eye++) eye_panel(d, eye, fig, cls_img, wcls, rgb);
        short_range_panel(d, fig);
        hpolar_panel(d, fig);
        char cap[256], path[1024];
        snprintf(cap, sizeof cap, "%s seed %llu course %s, long range %s, t = %.1f s, %.1f m driven, %.1f m to goal",
                 sim_biome_name(d->cfg.biome), (unsigned long long)d->cfg.seed, res->course,
                 d->cfg.long_range ? "on" : "off", (double)d->t_ns * 1e-9, d->sim.veh.odometer_m, res->goal_dist_m);
        lrv_cv_put_text(fig, FIG_W, FIG_H, 6, ND_HI_H + MAP_PX + 18, 0.5, cap);
        snprintf(cap, sizeof cap, "planner: %s, v %.2f m/s, w %.2f rad/s; plan %s; interventions %u",
                 d->sp_out.reason < 8 ? k_reason[d->sp_out.reason] : "?", (double)d->sp_out.cmd.v_mps,
                 (double)d->sp_out.cmd.w_radps, d->have_plan && d->lp_out.reachable ? "reaches the goal" : "none",
                 res->interventions);
        lrv_cv_put_text(fig, FIG_W, FIG_H, 6, ND_HI_H + MAP_PX + 38, 0.5, cap);
        snprintf(path, sizeof path, "%s/frame_%05u.png", d->cfg.png_dir, res->slow_frames - 1);
        st = lrv_png_write_rgb8(path, FIG_W, FIG_H, fig);
        if (st != LRV_OK) snprintf(res->err, sizeof res->err, "cannot write %.140s", path);
        d->png_frames++;
    }
    free(fig);
    free(cls_img);
    free(rgb);
    free(wcls);
    return st;
}

/* ---- the path plot ------------------------------------------------------------------ */

static void paths_box(const sim_course_t *c, const nd_path_t *paths, int n, float box[4])
{
    box[0] = box[2] = c->start_x;
    box[1] = box[3] = c->start_y;
    for (uint32_t k = 0; k < c->n_route; k++) {
        box[0] = fminf(box[0], c->route[2 * k]); box[2] = fmaxf(box[2], c->route[2 * k]);
        box[1] = fminf(box[1], c->route[2 * k + 1]); box[3] = fmaxf(box[3], c->route[2 * k + 1]);
    }
    for (int p = 0; p < n; p++)
        for (uint32_t k = 0; k < paths[p].n_path; k++) {
            box[0] = fminf(box[0], paths[p].path_xy[2 * k]); box[2] = fmaxf(box[2], paths[p].path_xy[2 * k]);
            box[1] = fminf(box[1], paths[p].path_xy[2 * k + 1]); box[3] = fmaxf(box[3], paths[p].path_xy[2 * k + 1]);
        }
    const float lim = SIM_WORLD_HALF_M;
    box[0] = fmaxf(box[0] - 15.0f, -lim); box[1] = fmaxf(box[1] - 15.0f, -lim);
    box[2] = fminf(box[2] + 15.0f, lim); box[3] = fminf(box[3] + 15.0f, lim);
}

/* The path plot is at least this wide, so its legend lines fit. */
#define ND_PLOT_MIN_W_PX 600.0f

static void draw_paths(sim_map_image_t *im, const sim_course_t *c, const nd_path_t *paths, int n)
{
    static const float col[4][3] = { { 0.1f, 0.35f, 1.0f }, { 1.0f, 0.5f, 0.0f }, { 0.9f, 0.1f, 0.9f }, { 0.0f, 0.8f, 0.8f } };
    const float route[3] = { 0.95f, 0.95f, 0.95f };
    sim_map_polyline_f(im, c->route, c->n_route, 0.7f, route);
    for (int p = 0; p < n; p++) {
        sim_map_polyline_f(im, paths[p].path_xy, paths[p].n_path, 1.3f, col[p % 4]);
        for (uint32_t k = 0; k < paths[p].n_marks; k++)
            sim_map_marker(im, (float)paths[p].marks[k].x, (float)paths[p].marks[k].y, SIM_MAP_MARK_CROSS, 6.0f,
                           col[p % 4]);
        char text[160];
        snprintf(text, sizeof text, "%s", paths[p].label);
        const float y = 20.0f + 20.0f * (float)p;
        const float x0 = im->x0 + 8.0f / im->scale, x1 = im->x0 + 30.0f / im->scale, wy = im->y0 - (y - 5.0f) / im->scale;
        sim_map_line(im, x0, wy, x1, wy, 2.0f, col[p % 4]);
        lrv_cv_put_text(im->rgb, im->w, im->h, 36, (int)y, 0.5, text);
    }
    const float start[3] = { 0.1f, 0.9f, 0.1f };
    sim_map_marker(im, c->start_x, c->start_y, SIM_MAP_MARK_DISC, 6.0f, start);
    sim_map_marker(im, c->goal_x, c->goal_y, SIM_MAP_MARK_RING, 8.0f, k_magenta);
    (void)k_white;
}

lrv_status_t nd_plot_paths(sim_biome_t biome, uint64_t seed, const char *course, const nd_path_t *paths, int n,
                           const char *png_path, char *err, size_t err_len)
{
    sim_world_t w;
    float matc[SIM_MAT_COUNT][3], box[4];
    sim_map_image_t im;
    const sim_course_t *c = NULL;
    lrv_status_t st = sim_world_generate(&w, biome, seed);
    if (st != LRV_OK) {
        snprintf(err, err_len, "cannot generate the %s world of seed %llu", sim_biome_name(biome), (unsigned long long)seed);
        return st;
    }
    if ((st = sim_world_find_course(&w, course, &c)) != LRV_OK) {
        snprintf(err, err_len, "the %s world has no course '%s'", sim_biome_name(biome), course);
    } else if ((st = sim_map_colours_from_world(&w, matc)) != LRV_OK) {
        snprintf(err, err_len, "cannot make the world's colours");
    } else {
        paths_box(c, paths, n, box);
        const float ext = fmaxf(box[2] - box[0], box[3] - box[1]);
        const float scale = fmaxf(2.0f, fminf(12.0f, 900.0f / ext));   /* 900 px or so across */
        const float min_w = ND_PLOT_MIN_W_PX / scale;                     /* room for the legend */
        if (box[2] - box[0] < min_w) {
            const float grow = 0.5f * (min_w - (box[2] - box[0]));
            box[0] -= grow;
            box[2] += grow;
        }
        if ((st = sim_map_image_init_box(&im, box[0], box[1], box[2], box[3], scale)) != LRV_OK) {
            snprintf(err, err_len, "cannot make the plot's image");
        } else {
            sim_map_draw_ground(&im, &w, matc);
            sim_map_draw_obstacles(&im, &w);
            draw_paths(&im, c, paths, n);
            if ((st = sim_map_write_png(&im, png_path)) != LRV_OK) snprintf(err, err_len, "cannot write %s", png_path);
            sim_map_image_free(&im);
        }
    }
    sim_world_free(&w);
    return st;
}
