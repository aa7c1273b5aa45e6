/* lrv-objrender - one object on a plain background from every view of a
 * viewing half-sphere under several lights, with lrv's OSMesa renderer: the
 * data set of the seed's section 2.3.4 (NORB's airplane) for
 * scripts/drlim/rendered.py.
 *
 * The object is an airplane built from boxes (fuselage, nose, wings,
 * tailplane, fin), about 12 m long with a 14 m span, untextured (0.5 grey),
 * casting shadows on itself.  The camera looks at its centre from DIST_M at
 * 18 azimuths (0..340 degrees every 20) and 9 elevations (30..70 every 5);
 * the 6 lights are one sun each (direction, intensity) and an ambient level.
 * Pixels that see no surface are set to a constant grey.
 *
 * Output, in the folder of -o: object.u8, the images as raw 8-bit grey
 * (mean of R, G, B), SIZE x SIZE each, row-major, in the order light, then
 * elevation, then azimuth (index = (light * 9 + elevation) * 18 + azimuth);
 * object.txt, one line per image: index azimuth_deg elevation_deg light;
 * and object_sheet.png, every azimuth at elevation 50 under each light. */
#include "cv/lrv_image_io.h"
#include "sim/sim_render.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define N_AZ 18
#define N_EL 9
#define N_LIGHT 6
#define N_IMG (N_AZ * N_EL * N_LIGHT)
#define MAX_SIZE 256
#define N_BOX 7
#define DIST_M 34.0
#define BACKGROUND 48
#define PI_D 3.14159265358979323846

typedef struct {
    float c[3];      /* centre, m */
    float h[3];      /* half extents, m */
} box_t;

/* x forward (nose), y left, z up. */
static const box_t plane[N_BOX] = {
    { {  0.0f, 0.0f,  0.0f }, { 5.0f, 0.65f, 0.65f } },  /* fuselage */
    { {  5.6f, 0.0f, -0.1f }, { 0.6f, 0.45f, 0.40f } },  /* nose */
    { {  0.8f, 0.0f, -0.2f }, { 1.4f, 7.0f,  0.12f } },  /* wings */
    { { -4.4f, 0.0f,  0.3f }, { 0.6f, 2.6f,  0.08f } },  /* tailplane */
    { { -4.3f, 0.0f,  1.6f }, { 0.7f, 0.08f, 1.1f  } },  /* fin */
    { {  1.2f, 3.2f, -0.75f }, { 0.9f, 0.3f, 0.3f } },   /* engine, left */
    { {  1.2f, -3.2f, -0.75f }, { 0.9f, 0.3f, 0.3f } },  /* engine, right */
};

/* Sun direction (towards the sun, world), sun intensity, ambient. */
static const float lights[N_LIGHT][5] = {
    {  0.5f,  0.5f, 0.7f, 1.6f, 0.20f },   /* bright, high */
    { -0.6f,  0.3f, 0.5f, 0.6f, 0.05f },   /* dim, from the side */
    {  0.0f, -0.8f, 0.4f, 1.2f, 0.05f },   /* low, hard shadows */
    {  0.0f,  0.0f, 1.0f, 0.25f, 0.10f },  /* dark, overhead */
    {  0.9f, -0.2f, 0.2f, 2.0f, 0.05f },   /* grazing */
    { -0.3f, -0.4f, 0.8f, 0.8f, 0.60f },   /* bright and flat */
};

static void box_mesh(const box_t *b, sim_vertex_t *v, uint32_t *idx, uint32_t base)
{
    int f, k, a;
    for (f = 0; f < 6; f++) {
        int ax = f / 2, s = (f % 2) ? -1 : 1;
        int u = (ax + 1) % 3, w = (ax + 2) % 3;
        static const int corner[4][2] = { { -1, -1 }, { 1, -1 }, { 1, 1 }, { -1, 1 } };
        for (k = 0; k < 4; k++) {
            sim_vertex_t *p = &v[f * 4 + k];
            memset(p, 0, sizeof *p);
            for (a = 0; a < 3; a++) p->pos[a] = b->c[a];
            p->pos[ax] += (float)s * b->h[ax];
            /* counter-clockwise seen from outside: flip the winding on the - side */
            p->pos[u] += (float)(corner[k][0] * s) * b->h[u];
            p->pos[w] += (float)corner[k][1] * b->h[w];
            p->nrm[ax] = (float)s;
        }
        {
            uint32_t q = base + (uint32_t)f * 4u;
            uint32_t t[6] = { q, q + 1, q + 2, q, q + 2, q + 3 };
            memcpy(&idx[f * 6], t, sizeof t);
        }
    }
}

static void build_scene(sim_scene_t *sc, sim_vertex_t *v, uint32_t *idx, sim_batch_t *bt, int light)
{
    int i;
    const float *L = lights[light];
    float n = sqrtf(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
    memset(sc, 0, sizeof *sc);
    for (i = 0; i < N_BOX; i++)
        box_mesh(&plane[i], &v[i * 24], &idx[i * 36], (uint32_t)i * 24u);
    memset(bt, 0, sizeof *bt);
    bt->first = 0;
    bt->count = N_BOX * 36;
    bt->object_id = 1;
    bt->material = SIM_MAT_CAR_PAINT;
    bt->cls = SIM_CLASS_LETHAL;
    bt->casts_shadow = 1;
    sc->vertices = v;
    sc->n_vertices = N_BOX * 24;
    sc->indices = idx;
    sc->n_indices = N_BOX * 36;
    sc->batches = bt;
    sc->n_batches = 1;
    for (i = 0; i < 3; i++) {
        sc->light.sun_dir[i] = L[i] / n;
        sc->light.sun_rgb[i] = L[3];
        sc->light.ambient_rgb[i] = L[4];
        sc->light.sky_zenith_rgb[i] = 0.5f;
        sc->light.sky_horizon_rgb[i] = 0.5f;
    }
    sc->light.haze_m = 0.0f;
}

/* Camera on the half-sphere looking at the origin; columns of R are the
 * camera's x (right), y (down), z (forward) axes in the world. */
static void camera_pose(double az_deg, double el_deg, double R[9], double t[3])
{
    double az = az_deg * PI_D / 180.0, el = el_deg * PI_D / 180.0;
    double c[3] = { DIST_M * cos(el) * cos(az), DIST_M * cos(el) * sin(az), DIST_M * sin(el) };
    double f[3] = { -c[0] / DIST_M, -c[1] / DIST_M, -c[2] / DIST_M };
    double r[3] = { f[1], -f[0], 0.0 };          /* f x (0, 0, 1) */
    double rn = sqrt(r[0] * r[0] + r[1] * r[1]);
    double d[3];
    int i;
    r[0] /= rn;
    r[1] /= rn;
    d[0] = f[1] * r[2] - f[2] * r[1];            /* f x r: down */
    d[1] = f[2] * r[0] - f[0] * r[2];
    d[2] = f[0] * r[1] - f[1] * r[0];
    for (i = 0; i < 3; i++) {
        R[i * 3 + 0] = r[i];
        R[i * 3 + 1] = d[i];
        R[i * 3 + 2] = f[i];
        t[i] = c[i];
    }
}

static uint8_t rgb[MAX_SIZE * MAX_SIZE * 3];
static uint16_t oid[MAX_SIZE * MAX_SIZE];
static uint8_t *images;

static int render_all(sim_renderer_t *r, int size, double fov_m)
{
    sim_vertex_t v[N_BOX * 24];
    uint32_t idx[N_BOX * 36];
    sim_batch_t bt;
    sim_scene_t sc;
    sim_view_t view;
    sim_frame_t fr;
    int l, e, a, p, np = size * size;
    for (l = 0; l < N_LIGHT; l++) {
        build_scene(&sc, v, idx, &bt, l);
        if (sim_render_upload(r, &sc) != LRV_OK) return -1;
        for (e = 0; e < N_EL; e++) {
            for (a = 0; a < N_AZ; a++) {
                uint8_t *out = images + (size_t)((l * N_EL + e) * N_AZ + a) * (size_t)np;
                memset(&view, 0, sizeof view);
                view.cal.width = (uint16_t)size;
                view.cal.height = (uint16_t)size;
                view.cal.fx = view.cal.fy = (float)(size * DIST_M / fov_m);
                view.cal.cx = view.cal.cy = 0.5f * (float)(size - 1);
                camera_pose(20.0 * a, 30.0 + 5.0 * e, view.R_world_cam, view.t_world_cam);
                view.exposure = 1.0f;
                view.near_m = 1.0f;
                view.far_m = 100.0f;
                memset(&fr, 0, sizeof fr);
                fr.rgb = rgb;
                fr.object_id = oid;
                if (sim_render_view(r, &view, &fr) != LRV_OK) return -1;
                for (p = 0; p < np; p++)
                    out[p] = oid[p] ? (uint8_t)((rgb[3 * p] + rgb[3 * p + 1] + rgb[3 * p + 2] + 1) / 3)
                                    : BACKGROUND;
            }
        }
        fprintf(stderr, "lrv-objrender: light %d of %d done\n", l + 1, N_LIGHT);
    }
    return 0;
}

static int write_outputs(const char *dir, int size)
{
    char path[4096];
    FILE *f;
    int i, l, a, np = size * size, sw = N_AZ * size, sh = N_LIGHT * size;
    uint8_t *sheet;
    snprintf(path, sizeof path, "%s/object.u8", dir);
    if (!(f = fopen(path, "wb")) || fwrite(images, (size_t)np, N_IMG, f) != N_IMG || fclose(f)) {
        fprintf(stderr, "lrv-objrender: cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    snprintf(path, sizeof path, "%s/object.txt", dir);
    if (!(f = fopen(path, "w"))) {
        fprintf(stderr, "lrv-objrender: cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "# index azimuth_deg elevation_deg light  (%dx%d u8 images in object.u8)\n", size, size);
    for (i = 0; i < N_IMG; i++)
        fprintf(f, "%d %d %d %d\n", i, 20 * (i % N_AZ), 30 + 5 * ((i / N_AZ) % N_EL), i / (N_AZ * N_EL));
    if (fclose(f)) return -1;
    sheet = malloc((size_t)sw * (size_t)sh);
    if (!sheet) return -1;
    for (l = 0; l < N_LIGHT; l++)
        for (a = 0; a < N_AZ; a++) {
            const uint8_t *im = images + (size_t)((l * N_EL + 4) * N_AZ + a) * (size_t)np;
            for (i = 0; i < size; i++)
                memcpy(sheet + (size_t)(l * size + i) * (size_t)sw + (size_t)(a * size), im + (size_t)i * (size_t)size,
                       (size_t)size);
        }
    snprintf(path, sizeof path, "%s/object_sheet.png", dir);
    i = lrv_png_write_gray8(path, sw, sh, sheet) == LRV_OK ? 0 : -1;
    free(sheet);
    return i;
}

static void usage(FILE *o)
{
    fprintf(o,
        "usage: lrv-objrender -o DIR [--size N]\n"
        "  Renders an airplane made of boxes at 18 azimuths x 9 elevations x 6 lights\n"
        "  (972 images, seed section 2.3.4) with lrv's OSMesa renderer into DIR:\n"
        "  object.u8 (raw 8-bit grey, N x N each, index (light*9 + elevation)*18 + azimuth),\n"
        "  object.txt (index azimuth elevation light) and object_sheet.png.\n"
        "  --size N   image side in pixels, 16..%d (default 32)\n", MAX_SIZE);
}

int main(int argc, char **argv)
{
    const char *dir = NULL;
    int i, size = 32, rc;
    sim_renderer_t r;
    sim_render_cfg_t cfg = SIM_RENDER_CFG_DEFAULT;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-o") && i + 1 < argc) dir = argv[++i];
        else if (!strcmp(argv[i], "--size") && i + 1 < argc) size = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) { usage(stdout); return 0; }
        else { usage(stderr); return 2; }
    }
    if (!dir || size < 16 || size > MAX_SIZE) { usage(stderr); return 2; }
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "lrv-objrender: cannot create %s: %s\n", dir, strerror(errno));
        return 1;
    }
    images = malloc((size_t)N_IMG * (size_t)size * (size_t)size);
    if (!images) return 1;
    cfg.max_width = cfg.max_height = size;
    cfg.shadow_half_m = 50.0f;   /* the camera is DIST_M from the object */
    cfg.shadow_snap_m = 1.0f;
    if (sim_render_init_cfg(&r, &cfg) != LRV_OK) {
        fprintf(stderr, "lrv-objrender: %s\n", sim_render_last_error(&r));
        free(images);
        return 1;
    }
    rc = render_all(&r, size, 17.0);
    if (rc) fprintf(stderr, "lrv-objrender: %s\n", sim_render_last_error(&r));
    sim_render_shutdown(&r);
    if (!rc) rc = write_outputs(dir, size);
    if (!rc) fprintf(stderr, "lrv-objrender: %d images of %dx%d in %s\n", N_IMG, size, size, dir);
    free(images);
    return rc ? 1 : 0;
}
