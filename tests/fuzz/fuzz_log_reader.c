/* fuzz_log_reader.c - libFuzzer target: the log reader on arbitrary bytes.
 *
 * Opens the input as a log in salvage mode and reads every record to the end,
 * decoding and touching each typed payload.  Any crash, sanitizer report,
 * hang (the loop is bounded) or a record view outside the payload is a bug. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "log/lrv_log.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static uint32_t touch(const uint8_t *p, size_t n)
{
    uint32_t s = 0;
    size_t i;
    for (i = 0; i < n; i++) s = s * 31u + p[i];
    return s;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static lrv_log_reader_t r;
    lrv_log_reader_cfg_t cfg = LRV_LOG_READER_CFG_DEFAULT;
    lrv_log_record_t rec;
    lrv_status_t st;
    volatile uint32_t sink = 0;
    size_t steps = 0;
    FILE *f;
    if (size == 0)
        return 0;
    f = fmemopen((void *)(uintptr_t)data, size, "rb");
    if (!f)
        return 0;
    cfg.max_payload = 256u * 1024u;
    cfg.salvage = 1;
    if (lrv_log_reader_open_stream(&r, f, &cfg) == LRV_OK) {
        while ((st = lrv_log_next(&r, &rec)) != LRV_END) {
            if (++steps > size + 16u)
                abort();   /* every step must consume input */
            if (st != LRV_OK)
                continue;
            if (rec.type == LRV_REC_STEREO) {
                lrv_stereo_frame_t fr;
                if (lrv_log_decode_stereo(&rec, &fr) == LRV_OK)
                    sink += touch(fr.left, (size_t)fr.width * fr.height * 3u)
                          + touch(fr.right, (size_t)fr.width * fr.height * 3u);
            } else if (rec.type == LRV_REC_GT) {
                lrv_gt_frame_t g;
                if (lrv_log_decode_gt(&rec, &g) == LRV_OK)
                    sink += touch(g.cls, (size_t)g.width * g.height)
                          + touch(g.material, (size_t)g.width * g.height)
                          + (uint32_t)g.depth_m[(size_t)g.width * g.height - 1u]
                          + g.object_id[(size_t)g.width * g.height - 1u];
            } else if (rec.type == LRV_REC_POSE) {
                lrv_pose_t p;
                if (lrv_log_decode_pose(&rec, &p) == LRV_OK)
                    sink += (uint32_t)p.flags;
            } else if (rec.type == LRV_REC_ANNOTATION) {
                lrv_annotation_t a;
                if (lrv_log_decode_annotation(&rec, &a) == LRV_OK)
                    sink += touch((const uint8_t *)a.tag, a.tag_len)
                          + touch((const uint8_t *)a.text, a.text_len);
            }
        }
        lrv_log_reader_close(&r);
    }
    fclose(f);
    (void)sink;
    return 0;
}
