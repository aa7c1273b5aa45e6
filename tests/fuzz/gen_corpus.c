/* gen_corpus.c - writes small valid lrv logs as a fuzzing seed corpus:
 * gen_corpus DIR.  Each log mixes every record type with tiny images. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "log/lrv_log.h"

static int write_one(const char *dir, unsigned k)
{
    uint8_t l[8 * 6 * 3], rt[8 * 6 * 3], mat[48], cls[48];
    float depth[48];
    uint16_t id[48];
    char path[512], text[64];
    lrv_log_header_t h;
    lrv_log_writer_t w;
    lrv_log_writer_cfg_t cfg = LRV_LOG_WRITER_CFG_DEFAULT;
    unsigned i, n = 2 + k;
    lrv_status_t st = LRV_OK;
    for (i = 0; i < sizeof l; i++) { l[i] = (uint8_t)(i * 7 + k); rt[i] = (uint8_t)(i * 5 + k); }
    for (i = 0; i < 48; i++) {
        depth[i] = (float)i * 0.5f; id[i] = (uint16_t)(i / 8); mat[i] = (uint8_t)i; cls[i] = (uint8_t)(i % 3);
    }
    lrv_log_default_rig(&h);
    snprintf(h.description, sizeof h.description, "fuzz seed %u", k);
    snprintf(path, sizeof path, "%s/seed-%u.lrv", dir, k);
    cfg.max_payload = 64u * 1024u;
    if (lrv_log_writer_open(&w, path, &h, &cfg) != LRV_OK)
        return -1;
    for (i = 0; i < n; i++) {
        lrv_stereo_frame_t f = { (uint8_t)(i % 2), (uint8_t)(k % 2), 8, 6, i, 1.0f, l, rt };
        lrv_gt_frame_t g = { (uint8_t)(i % 2), (uint8_t)(k % 2), 8, 6, i, depth, id, mat, cls };
        lrv_pose_t p;
        lrv_annotation_t a;
        memset(&p, 0, sizeof p);
        p.flags = LRV_POSE_F_TRUTH;
        p.truth.pos[0] = i;
        snprintf(text, sizeof text, "record %u of seed %u", i, k);
        a.tag = "seed"; a.tag_len = 4; a.text = text; a.text_len = (uint32_t)strlen(text);
        if (st == LRV_OK) st = lrv_log_write_stereo(&w, 1000u * i, &f);
        if (st == LRV_OK) st = lrv_log_write_pose(&w, 1000u * i + 1, &p);
        if (st == LRV_OK) st = lrv_log_write_gt(&w, 1000u * i + 2, &g);
        if (st == LRV_OK) st = lrv_log_write_annotation(&w, 1000u * i + 3, &a);
    }
    if (lrv_log_writer_close(&w) != LRV_OK || st != LRV_OK)
        return -1;
    return 0;
}

int main(int argc, char **argv)
{
    unsigned k;
    if (argc != 2 || !strcmp(argv[1], "--help")) {
        fprintf(argc == 2 ? stdout : stderr, "usage: gen_corpus DIR   (writes seed-*.lrv)\n");
        return argc == 2 ? 0 : 2;
    }
    for (k = 0; k < 4; k++)
        if (write_one(argv[1], k) != 0) {
            fprintf(stderr, "gen_corpus: cannot write into %s\n", argv[1]);
            return 1;
        }
    return 0;
}
