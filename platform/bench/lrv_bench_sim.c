/* lrv_bench_sim.c - the simulator's throughput: stereo frames rendered per
 * second at 512x384 (both eyes, left and right camera, with the ground truth
 * of the left views), and the log bytes one recorded 2 Hz frame costs.
 *
 * One run renders both eyes at the current pose and then drives the robot
 * 0.5 s along the reference route, as lrv-sim log does between 2 Hz frames
 * (so shadow maps are redrawn as often as they are in a log). */
#include "bench/lrv_bench.h"
#include "log/lrv_log.h"
#include "sim/sim_run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HW 512
#define HH 384
#define HN (HW * HH)

typedef struct {
    sim_run_t sim;
    uint8_t left[HN * 3], right[HN * 3], mat[HN], cls[HN];
    float depth[HN];
    uint16_t oid[HN];
    unsigned runs;
} sim_ctx_t;

lrv_status_t lrv_bench_sim_setup(void **ctx)
{
    sim_ctx_t *c = calloc(1, sizeof *c);
    lrv_status_t st;
    if (!c)
        return LRV_ERR_SIZE;
    if ((st = sim_run_open(&c->sim, SIM_BIOME_MEADOW, 1, "default", NULL)) != LRV_OK) {
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

void lrv_bench_sim_teardown(void *ctx)
{
    sim_ctx_t *c = ctx;
    sim_run_close(&c->sim);
    free(c);
}

static lrv_status_t render_eye(sim_ctx_t *c, int eye, int res, int gt, sim_eye_frame_t *f)
{
    memset(f, 0, sizeof *f);
    f->eye = (uint8_t)eye;
    f->res = (uint8_t)res;
    f->left = c->left;
    f->right = c->right;
    if (gt) {
        f->depth_m = c->depth;
        f->object_id = c->oid;
        f->material = c->mat;
        f->cls = c->cls;
    }
    return sim_run_render(&c->sim, f);
}

lrv_status_t lrv_bench_sim_lrv(void *ctx)
{
    sim_ctx_t *c = ctx;
    sim_eye_frame_t f;
    lrv_status_t st;
    int e, k;
    for (e = 0; e < LRV_EYE_COUNT; e++)
        if ((st = render_eye(c, e, LRV_RES_HIGH, 1, &f)) != LRV_OK)
            return st;
    for (k = 0; k < 5; k++) {
        double l, r;
        sim_run_route_command(&c->sim, &l, &r);
        if ((st = sim_run_step(&c->sim, 0.1, l, r)) != LRV_OK)
            return st;
    }
    c->runs++;
    return LRV_OK;
}

/* Bytes of one 2 Hz frame as lrv-sim log writes it: both eyes' 512x384
 * pairs with ground truth, five 160x120 pairs per eye (one with ground
 * truth), five poses. */
lrv_status_t lrv_bench_sim_check(void *ctx, char *note, size_t note_len)
{
    sim_ctx_t *c = ctx;
    lrv_log_writer_t w;
    sim_eye_frame_t f;
    char *buf = NULL;
    size_t size = 0;
    uint64_t start;
    FILE *mem = open_memstream(&buf, &size);
    lrv_status_t st;
    int e, k;
    if (!mem)
        return LRV_ERR_IO;
    if ((st = lrv_log_writer_open_stream(&w, mem, &c->sim.rig, NULL)) != LRV_OK) {
        fclose(mem);
        free(buf);
        return st;
    }
    start = w.bytes;
    for (k = 0; k < 5 && st == LRV_OK; k++) {
        for (e = 0; e < LRV_EYE_COUNT && st == LRV_OK; e++) {
            int res;
            for (res = (k == 0 ? LRV_RES_HIGH : LRV_RES_LOW); res <= LRV_RES_LOW && st == LRV_OK; res++) {
                int gt = k == 0;
                lrv_stereo_frame_t sf;
                if ((st = render_eye(c, e, res, gt, &f)) != LRV_OK)
                    break;
                sf.eye = f.eye; sf.res = f.res; sf.width = f.width; sf.height = f.height;
                sf.frame = f.frame; sf.exposure = f.exposure; sf.left = f.left; sf.right = f.right;
                st = lrv_log_write_stereo(&w, 0, &sf);
                if (st == LRV_OK && gt) {
                    lrv_gt_frame_t gf = { f.eye, f.res, f.width, f.height, f.frame, f.depth_m, f.object_id,
                                          f.material, f.cls };
                    st = lrv_log_write_gt(&w, 0, &gf);
                }
            }
        }
        if (st == LRV_OK)
            st = lrv_log_write_pose(&w, 0, &c->sim.pose);
    }
    snprintf(note, note_len, "%u runs along the meadow route; one recorded 2 Hz frame (both eyes, both "
             "resolutions, ground truth) costs %.2f MB of log, %.0f MB per 200 frames",
             c->runs, (double)(w.bytes - start) / 1e6, (double)(w.bytes - start) * 200.0 / 1e6);
    if (lrv_log_writer_close(&w) != LRV_OK && st == LRV_OK)
        st = LRV_ERR_IO;
    fclose(mem);
    free(buf);
    return st;
}
