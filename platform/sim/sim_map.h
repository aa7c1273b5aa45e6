/* sim_map.h - top-down pictures of a world and overlays on them (host only).
 *
 * The drawing of lrv-simmap as a library: the ground in its materials' mean
 * texture colours with hill shading, obstacle footprints and tree canopies,
 * the courses' routes, starts and goals; and overlays for the closed loop's
 * figures (seed figures 6.11-6.14: driven paths, the route, the long- and
 * short-range plans, markers for start, goal and interventions, map cells
 * filled in a colour).  lrv-simmap draws through these functions, so its
 * PNGs are what they always were, byte for byte.
 *
 * Image: RGB, 3 bytes a pixel, row-major, row 0 at the top (north), north
 * up and east right; pixel (i, j) covers world x in [x0 + i / scale,
 * x0 + (i + 1) / scale) and y in (y0 - (j + 1) / scale, y0 - j / scale].
 * Colours are sRGB triples in 0..1.  Everything drawn off the image is
 * clipped; a polyline or polygon may leave and re-enter it.
 *
 * Ownership: sim_map_image_init* allocate the pixels (not cleared: draw the
 * ground, or clear them); sim_map_image_free releases them.  Drawing never
 * allocates, except sim_map_colours_from_world (one texture at a time).
 * Deterministic: the same calls give the same pixels.
 */
#ifndef SIM_MAP_H
#define SIM_MAP_H

#include <stdint.h>

#include "lrv_status.h"
#include "sim/sim_scene.h"
#include "sim/sim_world.h"

typedef struct {
    uint8_t *rgb;           /* w * h * 3 */
    int w, h;
    float x0, y0;           /* world position of the top-left corner of pixel (0, 0), m */
    float scale;            /* pixels per metre */
} sim_map_image_t;

/* Marker shapes for sim_map_marker. */
typedef enum {
    SIM_MAP_MARK_DISC = 0,  /* filled disc */
    SIM_MAP_MARK_RING,      /* circle, 2 px thick */
    SIM_MAP_MARK_CROSS,     /* an x, 2 px thick */
    SIM_MAP_MARK_SQUARE     /* filled square */
} sim_map_mark_t;

/* A square image of 2 half_m metres a side centred on (cx, cy), scale pixels
 * per metre: (int)(2 half_m scale) pixels a side (lrv-simmap's --crop).
 * LRV_ERR_ARG on NULL, LRV_ERR_RANGE for a non-finite or non-positive size
 * or scale, LRV_ERR_SIZE beyond 16384 pixels a side or without memory; *im
 * zeroed on error. */
lrv_status_t sim_map_image_init(sim_map_image_t *im, float cx, float cy, float half_m, float scale);
/* An image of [x_min, x_max] x [y_min, y_max]: (int)((x_max - x_min) scale)
 * by (int)((y_max - y_min) scale) pixels, top-left corner (x_min, y_max).
 * Errors as sim_map_image_init. */
lrv_status_t sim_map_image_init_box(sim_map_image_t *im, float x_min, float y_min, float x_max, float y_max, float scale);
/* Frees and zeroes; NULL and a zeroed image are fine. */
void sim_map_image_free(sim_map_image_t *im);
/* Sets every pixel to rgb. */
void sim_map_clear(sim_map_image_t *im, const float rgb[3]);

/* World (x, y) to pixel coordinates (continuous: pixel (i, j) spans
 * [i, i + 1) x [j, j + 1)). */
void sim_map_world_to_px(const sim_map_image_t *im, float x, float y, float *px, float *py);

/* The materials' colours: the mean of each material's texture, 0.5 grey
 * for a material without one.  From a built scene (what lrv-simmap uses;
 * a sim_run_t keeps them from its scene as map_rgb, sim_run.h), or from the
 * world itself, generating the ground materials' textures one at a time
 * (about 2 s; the same colours as the scene's for the ground materials,
 * SIM_MAT_GRASS..SIM_MAT_MUD, the only ones the ground drawing uses; the
 * others stay grey).  LRV_ERR_ARG on NULL; the texture generator's status
 * otherwise. */
void sim_map_colours_from_scene(const sim_scene_t *sc, float matc[SIM_MAT_COUNT][3]);
lrv_status_t sim_map_colours_from_world(const sim_world_t *w, float matc[SIM_MAT_COUNT][3]);

/* The world under the whole image: ground material at each pixel centre in
 * matc's colour times a hill shading from the north-west, black off the
 * world. */
void sim_map_draw_ground(sim_map_image_t *im, const sim_world_t *w, const float matc[SIM_MAT_COUNT][3]);
/* Tree canopies (translucent dark green discs), then every collision
 * shape's footprint in its obstacle kind's colour. */
void sim_map_draw_obstacles(sim_map_image_t *im, const sim_world_t *w);
/* Every course's route (red, orange, magenta by course slot, 1 px), its
 * start (green disc of 3 m) and goal (blue disc of 3 m). */
void sim_map_draw_courses(sim_map_image_t *im, const sim_world_t *w);
/* The three above: ground, obstacles, courses (lrv-simmap's picture). */
void sim_map_draw_world(sim_map_image_t *im, const sim_world_t *w, const float matc[SIM_MAT_COUNT][3]);

/* A segment wpx pixels wide on either side of its centre line (a round
 * brush of radius wpx stamped every half pixel), opaque. */
void sim_map_line(sim_map_image_t *im, float xa, float ya, float xb, float yb, float wpx, const float rgb[3]);
/* Polylines of n (x, y) pairs (double for driven paths and plans, float for
 * routes); n < 2 draws nothing but a single point's brush. */
void sim_map_polyline(sim_map_image_t *im, const double *xy, uint32_t n, float wpx, const float rgb[3]);
void sim_map_polyline_f(sim_map_image_t *im, const float *xy, uint32_t n, float wpx, const float rgb[3]);
/* A disc of radius r_m metres (at least 0.7 px), blended with alpha. */
void sim_map_disc(sim_map_image_t *im, float x, float y, float r_m, const float rgb[3], float alpha);
/* A marker of radius size_px pixels at world (x, y), opaque. */
void sim_map_marker(sim_map_image_t *im, float x, float y, sim_map_mark_t kind, float size_px, const float rgb[3]);
/* A polygon of n (x, y) pairs filled by the even-odd rule at pixel centres,
 * blended with alpha (0..1); n < 3 or more than 64 vertices draws nothing. */
void sim_map_fill_polygon(sim_map_image_t *im, const double *xy, uint32_t n, const float rgb[3], float alpha);
/* An axis-aligned world box filled at pixel centres, blended with alpha. */
void sim_map_fill_box(sim_map_image_t *im, float x_min, float y_min, float x_max, float y_max, const float rgb[3], float alpha);

/* Writes the image as an RGB PNG (platform/cv/lrv_image_io.h).  LRV_ERR_ARG
 * on NULL or an image without pixels; the writer's status otherwise. */
lrv_status_t sim_map_write_png(const sim_map_image_t *im, const char *path);

#endif
