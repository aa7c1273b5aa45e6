/* lrv_timing_log.c - the log reader on one 512x384 stereo record.
 *
 * Setup writes a fixture log (one value-noise stereo record and a pose
 * record) to an anonymous temporary file, opens a reader on it and reads the
 * stereo record once, which checks the log and sizes stdio's buffer.  A step
 * rewinds the reader to that record through its public pos field and reads
 * it: header and payload read, two CRCs, zstd decompression of 1.18 MB,
 * payload validation and decoding of the stereo view.  The file is in the
 * page cache after setup, so the step measures CPU work, not the disk. */
#include "timing/lrv_timing_entries.h"
#include "timing/lrv_timing_fixture.h"

#include <stdlib.h>

typedef struct {
    uint8_t left[LRV_FIXTURE_RGB_BYTES], right[LRV_FIXTURE_RGB_BYTES];
    FILE *f;
    lrv_log_reader_t r;
    uint64_t first_off;               /* offset of the stereo record */
    uint32_t sink;                    /* folds in decoded pixels: the step's output */
} log_ctx_t;

static lrv_status_t read_stereo(log_ctx_t *c, lrv_log_record_t *rec)
{
    lrv_stereo_frame_t fr;
    lrv_status_t st = lrv_log_next(&c->r, rec);
    if (st != LRV_OK)
        return st == LRV_END ? LRV_ERR_TRUNCATED : st;
    st = lrv_log_decode_stereo(rec, &fr);
    if (st != LRV_OK)
        return st;
    if (fr.width != LRV_FIXTURE_W || fr.height != LRV_FIXTURE_H)
        return LRV_ERR_FORMAT;
    c->sink += fr.left[0] + fr.right[LRV_FIXTURE_RGB_BYTES - 1u];
    return LRV_OK;
}

lrv_status_t lrv_tm_log_read_setup(void **ctx)
{
    log_ctx_t *c;
    lrv_log_record_t rec;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    lrv_fixture_stereo_pair(c->left, c->right, 1u);
    st = lrv_fixture_log_tmp(&c->f, c->left, c->right, 1u, NULL);
    if (st != LRV_OK) {
        free(c);
        return st;
    }
    st = lrv_log_reader_open_stream(&c->r, c->f, NULL);
    if (st != LRV_OK) {
        fclose(c->f);
        free(c);
        return st;
    }
    st = read_stereo(c, &rec);
    if (st == LRV_OK)
        c->first_off = rec.offset;
    if (st != LRV_OK) {
        lrv_log_reader_close(&c->r);
        fclose(c->f);
        free(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_log_read_step(void *ctx)
{
    log_ctx_t *c = ctx;
    lrv_log_record_t rec;
    c->r.pos = c->first_off;
    return read_stereo(c, &rec);
}

void lrv_tm_log_read_teardown(void *ctx)
{
    log_ctx_t *c = ctx;
    if (!c)
        return;
    lrv_log_reader_close(&c->r);   /* does not close a stream it was given */
    fclose(c->f);
    free(c);
}
