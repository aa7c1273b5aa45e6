/* lrv_bench_log.c - log write and read throughput on one 512x384 stereo
 * record of the value-noise fixture (16-byte head + two 589 824-byte RGB
 * images = 1 179 664 raw payload bytes).
 *
 * Write: lrv_log_write_stereo (payload assembly, zstd at the writer's
 * default level, two CRCs, fwrite to an anonymous temporary file in the page
 * cache) against ZSTD_compress2 alone at the same level on the same payload,
 * so the ratio is the log's overhead over its codec.  Every lrv run first
 * seeks the stream back to the first record, so the file stays one record
 * long whatever the run count (a seek is microseconds against milliseconds).
 *
 * Read: lrv_log_next + lrv_log_decode_stereo of that record (the reader
 * rewound through its public pos field) against ZSTD_decompressDCtx alone on
 * the same compressed bytes. */
#include "bench/lrv_bench.h"
#include "timing/lrv_timing_fixture.h"

#include <stdlib.h>
#include <string.h>
#include <zstd.h>

#define STEREO_HEAD LRV_STEREO_HEAD
#define PAYLOAD     (STEREO_HEAD + 2u * LRV_FIXTURE_RGB_BYTES)

/* Inputs both directions share: the pair, and the payload exactly as the
 * writer lays it out (eye 0, res 0, 512x384, frame 0, exposure 1.0f). */
typedef struct {
    uint8_t left[LRV_FIXTURE_RGB_BYTES], right[LRV_FIXTURE_RGB_BYTES];
    uint8_t payload[PAYLOAD];
    int level;                        /* the writer's default zstd level */
} frame_in_t;

static void frame_in_init(frame_in_t *in)
{
    static const lrv_log_writer_cfg_t wcfg = LRV_LOG_WRITER_CFG_DEFAULT;
    static const uint8_t head[STEREO_HEAD] = {
        0, 0, 0, 0, 0x00, 0x02, 0x80, 0x01,   /* eye, res, reserved, width 512, height 384 */
        0, 0, 0, 0, 0x00, 0x00, 0x80, 0x3f,   /* frame 0, exposure 1.0f */
    };
    lrv_fixture_stereo_pair(in->left, in->right, 1u);
    memcpy(in->payload, head, STEREO_HEAD);
    memcpy(in->payload + STEREO_HEAD, in->left, LRV_FIXTURE_RGB_BYTES);
    memcpy(in->payload + STEREO_HEAD + LRV_FIXTURE_RGB_BYTES, in->right, LRV_FIXTURE_RGB_BYTES);
    in->level = wcfg.zstd_level;
}

/* ---- write ------------------------------------------------------------------ */

typedef struct {
    frame_in_t in;
    FILE *f;
    lrv_log_writer_t w;
    lrv_stereo_frame_t fr;
    uint64_t rec_bytes;               /* stored size of the last record, framing included */
    ZSTD_CCtx *cctx;
    uint8_t *dst;
    size_t dst_cap, zstd_len;
} write_ctx_t;

void lrv_bench_log_write_teardown(void *ctx)
{
    write_ctx_t *c = ctx;
    if (!c)
        return;
    if (c->w.f)
        (void)lrv_log_writer_close(&c->w);
    if (c->f)
        fclose(c->f);
    ZSTD_freeCCtx(c->cctx);
    free(c->dst);
    free(c);
}

lrv_status_t lrv_bench_log_write_setup(void **ctx)
{
    write_ctx_t *c;
    lrv_log_header_t hdr;
    lrv_status_t st;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    frame_in_init(&c->in);
    c->fr.eye = LRV_EYE_LEFT;
    c->fr.res = LRV_RES_HIGH;
    c->fr.width = (uint16_t)LRV_FIXTURE_W;
    c->fr.height = (uint16_t)LRV_FIXTURE_H;
    c->fr.exposure = 1.0f;
    c->fr.left = c->in.left;
    c->fr.right = c->in.right;
    c->dst_cap = ZSTD_compressBound(PAYLOAD);
    c->dst = malloc(c->dst_cap);
    c->cctx = ZSTD_createCCtx();
    c->f = tmpfile();
    if (!c->dst || !c->cctx || !c->f) {
        lrv_bench_log_write_teardown(c);
        return c->f ? LRV_ERR_SIZE : LRV_ERR_IO;
    }
    if (ZSTD_isError(ZSTD_CCtx_setParameter(c->cctx, ZSTD_c_compressionLevel, c->in.level))
        || ZSTD_isError(ZSTD_CCtx_setParameter(c->cctx, ZSTD_c_checksumFlag, 0))) {
        lrv_bench_log_write_teardown(c);
        return LRV_ERR_CODEC;
    }
    lrv_log_default_rig(&hdr);
    st = lrv_log_writer_open_stream(&c->w, c->f, &hdr, NULL);
    if (st != LRV_OK) {
        lrv_bench_log_write_teardown(c);
        return st;
    }
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_bench_log_write_lrv(void *ctx)
{
    write_ctx_t *c = ctx;
    uint64_t before = c->w.bytes;
    lrv_status_t st;
    if (fseeko(c->w.f, (off_t)LRV_LOG_HEADER_BYTES, SEEK_SET) != 0)
        return LRV_ERR_IO;
    st = lrv_log_write_stereo(&c->w, 0, &c->fr);
    c->rec_bytes = c->w.bytes - before;
    return st;
}

lrv_status_t lrv_bench_log_write_zstd(void *ctx)
{
    write_ctx_t *c = ctx;
    size_t n = ZSTD_compress2(c->cctx, c->dst, c->dst_cap, c->in.payload, PAYLOAD);
    if (ZSTD_isError(n))
        return LRV_ERR_CODEC;
    c->zstd_len = n;
    return LRV_OK;
}

/* The reference is bare zstd on the raw payload at the writer's general
 * level; the log stores the same payload Paeth-filtered at the image level,
 * so the sizes differ by design: the check reports both. */
lrv_status_t lrv_bench_log_write_check(void *ctx, char *note, size_t note_len)
{
    write_ctx_t *c = ctx;
    if (c->rec_bytes <= LRV_REC_FRAMING || c->zstd_len == 0) {
        snprintf(note, note_len, "MISMATCH: no record (%llu B) or no zstd frame (%llu B)",
                 (unsigned long long)c->rec_bytes, (unsigned long long)c->zstd_len);
        return LRV_ERR_CODEC;
    }
    snprintf(note, note_len, "%llu B stored per stereo frame (%.1f%% of %u raw: filtered, zstd -1, "
             "%u B framing); bare zstd -%d of the raw payload: %llu B",
             (unsigned long long)c->rec_bytes, 100.0 * (double)c->rec_bytes / (double)PAYLOAD,
             (unsigned)PAYLOAD, (unsigned)LRV_REC_FRAMING, c->in.level, (unsigned long long)c->zstd_len);
    return LRV_OK;
}

/* ---- read ------------------------------------------------------------------- */

typedef struct {
    frame_in_t in;
    FILE *f;
    lrv_log_reader_t r;
    int r_open;
    uint64_t first_off, rec_bytes;
    const uint8_t *lrv_payload;       /* the last lrv read's payload (the reader's buffer) */
    uint32_t lrv_len;
    ZSTD_DCtx *dctx;
    uint8_t *comp, *out;
    size_t comp_len, out_len;
} read_ctx_t;

void lrv_bench_log_read_teardown(void *ctx)
{
    read_ctx_t *c = ctx;
    if (!c)
        return;
    if (c->r_open)
        lrv_log_reader_close(&c->r);
    if (c->f)
        fclose(c->f);
    ZSTD_freeDCtx(c->dctx);
    free(c->comp);
    free(c->out);
    free(c);
}

lrv_status_t lrv_bench_log_read_setup(void **ctx)
{
    read_ctx_t *c;
    lrv_status_t st;
    size_t cap = ZSTD_compressBound(PAYLOAD);
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    frame_in_init(&c->in);
    c->comp = malloc(cap);
    c->out = malloc(PAYLOAD);
    c->dctx = ZSTD_createDCtx();
    if (!c->comp || !c->out || !c->dctx) {
        lrv_bench_log_read_teardown(c);
        return LRV_ERR_SIZE;
    }
    c->comp_len = ZSTD_compress(c->comp, cap, c->in.payload, PAYLOAD, c->in.level);
    if (ZSTD_isError(c->comp_len)) {
        lrv_bench_log_read_teardown(c);
        return LRV_ERR_CODEC;
    }
    st = lrv_fixture_log_tmp(&c->f, c->in.left, c->in.right, 1u, &c->rec_bytes);
    if (st == LRV_OK)
        st = lrv_log_reader_open_stream(&c->r, c->f, NULL);
    if (st != LRV_OK) {
        lrv_bench_log_read_teardown(c);
        return st;
    }
    c->r_open = 1;
    c->first_off = c->r.pos;
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_bench_log_read_lrv(void *ctx)
{
    read_ctx_t *c = ctx;
    lrv_log_record_t rec;
    lrv_stereo_frame_t fr;
    lrv_status_t st;
    c->r.pos = c->first_off;
    st = lrv_log_next(&c->r, &rec);
    if (st != LRV_OK)
        return st == LRV_END ? LRV_ERR_TRUNCATED : st;
    st = lrv_log_decode_stereo(&rec, &fr);
    if (st != LRV_OK)
        return st;
    c->lrv_payload = rec.payload;
    c->lrv_len = rec.len;
    return LRV_OK;
}

lrv_status_t lrv_bench_log_read_zstd(void *ctx)
{
    read_ctx_t *c = ctx;
    size_t n = ZSTD_decompressDCtx(c->dctx, c->out, PAYLOAD, c->comp, c->comp_len);
    if (ZSTD_isError(n))
        return LRV_ERR_CODEC;
    c->out_len = n;
    return LRV_OK;
}

lrv_status_t lrv_bench_log_read_check(void *ctx, char *note, size_t note_len)
{
    read_ctx_t *c = ctx;
    int lrv_same = c->lrv_payload && c->lrv_len == PAYLOAD
                   && memcmp(c->lrv_payload, c->in.payload, PAYLOAD) == 0;
    if (!lrv_same || c->out_len != PAYLOAD || memcmp(c->out, c->in.payload, PAYLOAD) != 0) {
        snprintf(note, note_len, "MISMATCH: %s does not give back the written payload",
                 lrv_same ? "zstd" : "the log reader");
        return LRV_ERR_FORMAT;
    }
    snprintf(note, note_len, "%llu B stored per stereo frame; both read the payload back exact",
             (unsigned long long)c->rec_bytes);
    return LRV_OK;
}
