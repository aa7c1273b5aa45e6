/* lrv_log_write.c - the log writer: typed records framed, checksummed and,
 * for images and ground truth, zstd-compressed.  Buffers are allocated once at
 * open; a write assembles the payload in w->raw, compresses it into w->stored
 * and hands both to stdio (whose buffer is bounded). */
#include "log/lrv_log.h"
#include "log/lrv_log_bytes.h"
#include "log/lrv_log_internal.h"
#include "k_crc32_u8.h"

#include <stdlib.h>
#include <string.h>
#include <zstd.h>

/* Releases the buffers; the stream is the caller's to close. */
static void writer_free(lrv_log_writer_t *w)
{
    w->f = NULL;
    free(w->raw);
    free(w->filt);
    free(w->stored);
    ZSTD_freeCCtx((ZSTD_CCtx *)w->cctx);
    w->raw = w->filt = w->stored = NULL;
    w->cctx = NULL;
}

static lrv_status_t put_bytes(lrv_log_writer_t *w, const void *p, size_t n)
{
    if (n && fwrite(p, 1, n, w->f) != n) {
        if (w->failed == LRV_OK) w->failed = LRV_ERR_IO;
        return LRV_ERR_IO;
    }
    w->bytes += n;
    return LRV_OK;
}

lrv_status_t lrv_log_writer_open_stream(lrv_log_writer_t *w, FILE *f,
                                        const lrv_log_header_t *hdr, const lrv_log_writer_cfg_t *cfg)
{
    static const lrv_log_writer_cfg_t def = LRV_LOG_WRITER_CFG_DEFAULT;
    uint8_t head[LRV_LOG_HEADER_BYTES];
    if (!w || !f || !hdr)
        return LRV_ERR_ARG;
    memset(w, 0, sizeof *w);
    w->cfg = cfg ? *cfg : def;
    if (w->cfg.zstd_level < 1 || w->cfg.zstd_level > ZSTD_maxCLevel() || w->cfg.max_payload == 0
        || w->cfg.image_zstd_level < 1 || w->cfg.image_zstd_level > ZSTD_maxCLevel())
        return LRV_ERR_ARG;
    w->f = f;
    w->stored_cap = ZSTD_compressBound(w->cfg.max_payload);
    w->raw = malloc(w->cfg.max_payload);
    w->filt = malloc(w->cfg.max_payload);
    w->stored = malloc(w->stored_cap);
    w->cctx = ZSTD_createCCtx();
    if (!w->raw || !w->filt || !w->stored || !w->cctx) {
        writer_free(w);
        return LRV_ERR_SIZE;
    }
    if (ZSTD_isError(ZSTD_CCtx_setParameter((ZSTD_CCtx *)w->cctx, ZSTD_c_compressionLevel, w->cfg.zstd_level))
        || ZSTD_isError(ZSTD_CCtx_setParameter((ZSTD_CCtx *)w->cctx, ZSTD_c_checksumFlag, 0))) {
        writer_free(w);
        return LRV_ERR_CODEC;
    }
    lrv_log_header_encode(hdr, head);
    if (put_bytes(w, head, sizeof head) != LRV_OK) {
        writer_free(w);
        return LRV_ERR_IO;
    }
    return LRV_OK;
}

lrv_status_t lrv_log_writer_open(lrv_log_writer_t *w, const char *path,
                                 const lrv_log_header_t *hdr, const lrv_log_writer_cfg_t *cfg)
{
    FILE *f;
    lrv_status_t st;
    if (!w || !path || !hdr)
        return LRV_ERR_ARG;
    f = fopen(path, "wb");
    if (!f)
        return LRV_ERR_IO;
    st = lrv_log_writer_open_stream(w, f, hdr, cfg);
    if (st != LRV_OK) {
        fclose(f);
        return st;
    }
    w->own_file = 1;
    return LRV_OK;
}

/* Frames payload (len raw bytes; stored as a zstd frame when compress, the
 * bytes as given otherwise) and writes it; extra_flags are recorded as is. */
static lrv_status_t write_framed(lrv_log_writer_t *w, uint16_t type, uint16_t extra_flags, uint64_t t_ns,
                                 const uint8_t *payload, uint32_t len, int compress, int level)
{
    uint8_t head[LRV_REC_HEAD_BYTES], tail[4];
    const uint8_t *stored = payload;
    uint32_t stored_len = len, crc;
    uint16_t flags = extra_flags;
    if (!w || !w->f || (!payload && len))
        return LRV_ERR_ARG;
    if (w->failed != LRV_OK)
        return w->failed;
    if (len > w->cfg.max_payload)
        return LRV_ERR_SIZE;
    if (compress) {
        size_t n;
        if (ZSTD_isError(ZSTD_CCtx_setParameter((ZSTD_CCtx *)w->cctx, ZSTD_c_compressionLevel, level)))
            return LRV_ERR_CODEC;
        n = ZSTD_compress2((ZSTD_CCtx *)w->cctx, w->stored, w->stored_cap, payload, len);
        if (ZSTD_isError(n))
            return LRV_ERR_CODEC;
        stored = w->stored;
        stored_len = (uint32_t)n;
        flags |= LRV_REC_F_ZSTD;
    }
    put_u32(head, LRV_REC_SYNC);
    put_u16(head + 4, type);
    put_u16(head + 6, flags);
    put_u32(head + 8, stored_len);
    put_u32(head + 12, len);
    put_u32(head + 16, w->seq);
    put_u64(head + 20, t_ns);
    put_u32(head + 28, k_crc32_u8(0, head, 28));
    crc = k_crc32_u8(k_crc32_u8(0, head, sizeof head), stored, stored_len);
    put_u32(tail, crc);
    if (put_bytes(w, head, sizeof head) || put_bytes(w, stored, stored_len) || put_bytes(w, tail, 4))
        return LRV_ERR_IO;
    w->seq++;
    w->records++;
    return LRV_OK;
}

lrv_status_t lrv_log_write_record(lrv_log_writer_t *w, uint16_t type, uint64_t t_ns,
                                  const uint8_t *payload, uint32_t len, int compress)
{
    return write_framed(w, type, 0, t_ns, payload, len, compress, w ? w->cfg.zstd_level : 0);
}

lrv_status_t lrv_log_write_payload(lrv_log_writer_t *w, uint16_t type, uint64_t t_ns,
                                   const uint8_t *payload, uint32_t len)
{
    lrv_status_t st;
    if (!w || !w->filt || (!payload && len))
        return LRV_ERR_ARG;
    if (len > w->cfg.max_payload)
        return LRV_ERR_SIZE;
    if ((st = lrv_log_validate_payload(type, payload, len, NULL, 0)) != LRV_OK)
        return st == LRV_ERR_UNKNOWN_TYPE ? LRV_ERR_ARG : st;
    if (type == LRV_REC_POSE || type == LRV_REC_ANNOTATION)
        return write_framed(w, type, 0, t_ns, payload, len, 0, 0);
    if (!lrv_log_filter_payload(type, payload, w->filt, len))
        return LRV_ERR_ARG;
    return write_framed(w, type, LRV_REC_F_FILTER, t_ns, w->filt, len, 1,
                        type == LRV_REC_STEREO ? w->cfg.image_zstd_level : w->cfg.zstd_level);
}

static int image_dims_ok(uint16_t wd, uint16_t ht, uint8_t eye, uint8_t res)
{
    return wd > 0 && ht > 0 && wd <= LRV_LOG_MAX_WIDTH && ht <= LRV_LOG_MAX_HEIGHT
        && eye < LRV_EYE_COUNT && res < LRV_RES_COUNT;
}

lrv_status_t lrv_log_write_stereo(lrv_log_writer_t *w, uint64_t t_ns, const lrv_stereo_frame_t *fr)
{
    size_t img, len;
    if (!w || !fr || !fr->left || !fr->right || !w->raw)
        return LRV_ERR_ARG;
    if (!image_dims_ok(fr->width, fr->height, fr->eye, fr->res))
        return LRV_ERR_RANGE;
    img = (size_t)fr->width * fr->height * 3u;
    len = LRV_STEREO_HEAD + 2 * img;
    if (len > w->cfg.max_payload)
        return LRV_ERR_SIZE;
    memset(w->raw, 0, LRV_STEREO_HEAD);
    w->raw[0] = fr->eye;
    w->raw[1] = fr->res;
    put_u16(w->raw + 4, fr->width);
    put_u16(w->raw + 6, fr->height);
    put_u32(w->raw + 8, fr->frame);
    put_f32(w->raw + 12, fr->exposure);
    memcpy(w->raw + LRV_STEREO_HEAD, fr->left, img);
    memcpy(w->raw + LRV_STEREO_HEAD + img, fr->right, img);
    return lrv_log_write_payload(w, LRV_REC_STEREO, t_ns, w->raw, (uint32_t)len);
}

static void put_state(uint8_t *p, const lrv_pose_state_t *s)
{
    int i;
    for (i = 0; i < 3; i++) {
        put_f64(p + 8 * i, s->pos[i]);
        put_f64(p + 24 + 8 * i, s->att[i]);
        put_f64(p + 48 + 8 * i, s->vel[i]);
        put_f64(p + 72 + 8 * i, s->rate[i]);
    }
}

lrv_status_t lrv_log_write_pose(lrv_log_writer_t *w, uint64_t t_ns, const lrv_pose_t *p)
{
    uint8_t buf[LRV_POSE_BYTES];
    if (!w || !p)
        return LRV_ERR_ARG;
    memset(buf, 0, sizeof buf);
    put_u32(buf, p->flags);
    put_state(buf + 8, &p->truth);
    put_state(buf + 104, &p->measured);
    return lrv_log_write_payload(w, LRV_REC_POSE, t_ns, buf, sizeof buf);
}

lrv_status_t lrv_log_write_gt(lrv_log_writer_t *w, uint64_t t_ns, const lrv_gt_frame_t *gt)
{
    size_t n, len, i;
    uint8_t *p;
    if (!w || !gt || !gt->depth_m || !gt->object_id || !gt->material || !gt->cls || !w->raw)
        return LRV_ERR_ARG;
    if (!image_dims_ok(gt->width, gt->height, gt->eye, gt->res))
        return LRV_ERR_RANGE;
    n = (size_t)gt->width * gt->height;
    len = LRV_GT_HEAD + n * 8u;
    if (len > w->cfg.max_payload)
        return LRV_ERR_SIZE;
    p = w->raw;
    memset(p, 0, LRV_GT_HEAD);
    p[0] = gt->eye;
    p[1] = gt->res;
    put_u16(p + 4, gt->width);
    put_u16(p + 6, gt->height);
    put_u32(p + 8, gt->frame);
    p += LRV_GT_HEAD;
    for (i = 0; i < n; i++) put_f32(p + 4 * i, gt->depth_m[i]);
    p += 4 * n;
    for (i = 0; i < n; i++) put_u16(p + 2 * i, gt->object_id[i]);
    p += 2 * n;
    memcpy(p, gt->material, n);
    memcpy(p + n, gt->cls, n);
    return lrv_log_write_payload(w, LRV_REC_GT, t_ns, w->raw, (uint32_t)len);
}

lrv_status_t lrv_log_write_annotation(lrv_log_writer_t *w, uint64_t t_ns, const lrv_annotation_t *a)
{
    size_t len;
    if (!w || !a || (!a->tag && a->tag_len) || (!a->text && a->text_len) || !w->raw)
        return LRV_ERR_ARG;
    if (a->tag_len > LRV_ANNOT_MAX_TAG)
        return LRV_ERR_RANGE;
    len = 1u + a->tag_len + a->text_len;
    if (len > w->cfg.max_payload)
        return LRV_ERR_SIZE;
    w->raw[0] = (uint8_t)a->tag_len;
    if (a->tag_len) memcpy(w->raw + 1, a->tag, a->tag_len);
    if (a->text_len) memcpy(w->raw + 1 + a->tag_len, a->text, a->text_len);
    return lrv_log_write_payload(w, LRV_REC_ANNOTATION, t_ns, w->raw, (uint32_t)len);
}

lrv_status_t lrv_log_writer_close(lrv_log_writer_t *w)
{
    lrv_status_t st;
    if (!w || !w->f)
        return LRV_ERR_ARG;
    st = w->failed;
    if (fflush(w->f) != 0 && st == LRV_OK)
        st = LRV_ERR_IO;
    if (w->own_file && fclose(w->f) != 0 && st == LRV_OK)
        st = LRV_ERR_IO;
    writer_free(w);
    return st;
}
