/* lrv_log_payload.c - validation and zero-copy decoding of typed payloads.
 *
 * Image and ground-truth views point into the reader's payload buffer.  The
 * GT depth and id planes are read in place, which needs a little-endian host
 * with IEEE floats: every lrv target (x86-64, aarch64, i686) is one, and the
 * build refuses any other. */
#include "log/lrv_log.h"
#include "log/lrv_log_bytes.h"
#include "log/lrv_log_internal.h"

#include <stdio.h>
#include <string.h>

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "lrv log payload views assume a little-endian target"
#endif

static lrv_status_t bad(char *why, size_t n, const char *fmt, unsigned a, unsigned b)
{
    if (why && n) snprintf(why, n, fmt, a, b);
    return LRV_ERR_FORMAT;
}

static lrv_status_t check_image_head(const uint8_t *p, uint32_t len, uint32_t head,
                                     uint32_t bytes_per_px, char *why, size_t n)
{
    uint32_t wd, ht;
    uint64_t want;
    if (len < head)
        return bad(why, n, "payload of %u bytes is shorter than its %u-byte head", len, head);
    if (p[0] >= LRV_EYE_COUNT || p[1] >= LRV_RES_COUNT)
        return bad(why, n, "bad eye %u or resolution %u", p[0], p[1]);
    wd = get_u16(p + 4);
    ht = get_u16(p + 6);
    if (wd == 0 || ht == 0 || wd > LRV_LOG_MAX_WIDTH || ht > LRV_LOG_MAX_HEIGHT)
        return bad(why, n, "bad image size %ux%u", wd, ht);
    want = head + (uint64_t)wd * ht * bytes_per_px;
    if (want != len)
        return bad(why, n, "payload is %u bytes, its %u-pixel image needs more or fewer",
                   len, wd * ht);
    return LRV_OK;
}

lrv_status_t lrv_log_validate_payload(uint16_t type, const uint8_t *p, uint32_t len,
                                      char *why, size_t why_len)
{
    switch (type) {
    case LRV_REC_STEREO:
        return check_image_head(p, len, LRV_STEREO_HEAD, 6, why, why_len);
    case LRV_REC_GT: {
        lrv_status_t st = check_image_head(p, len, LRV_GT_HEAD, 8, why, why_len);
        uint32_t i, npx;
        const uint8_t *cls;
        if (st != LRV_OK) return st;
        npx = (uint32_t)get_u16(p + 4) * get_u16(p + 6);
        for (i = 0; i < npx; i++) {
            float d = get_f32(p + LRV_GT_HEAD + 4u * i);
            if (!(d >= 0.0f && d <= 1e9f))
                return bad(why, why_len, "ground-truth depth at pixel %u is not a distance%.0u", i, 0);
        }
        cls = p + LRV_GT_HEAD + 7u * npx;
        for (i = 0; i < npx; i++)
            if (cls[i] > LRV_GT_SKY && cls[i] != LRV_GT_UNKNOWN)
                return bad(why, why_len, "ground-truth class %u at pixel %u is not a class", cls[i], i);
        return LRV_OK;
    }
    case LRV_REC_POSE:
        if (len != LRV_POSE_BYTES)
            return bad(why, why_len, "pose payload is %u bytes, want %u", len, LRV_POSE_BYTES);
        return LRV_OK;
    case LRV_REC_ANNOTATION:
        if (len < 1u || (uint32_t)p[0] + 1u > len)
            return bad(why, why_len, "annotation of %u bytes with a %u-byte tag", len, len ? p[0] : 0u);
        return LRV_OK;
    default:
        if (why && why_len) snprintf(why, why_len, "unknown record type %u", (unsigned)type);
        return LRV_ERR_UNKNOWN_TYPE;
    }
}

static lrv_status_t check_rec(const lrv_log_record_t *rec, uint16_t type)
{
    if (!rec || (!rec->payload && rec->len))
        return LRV_ERR_ARG;
    if (rec->type != type)
        return LRV_ERR_ARG;
    return lrv_log_validate_payload(type, rec->payload, rec->len, NULL, 0);
}

lrv_status_t lrv_log_decode_stereo(const lrv_log_record_t *rec, lrv_stereo_frame_t *out)
{
    lrv_status_t st = check_rec(rec, LRV_REC_STEREO);
    const uint8_t *p;
    size_t img;
    if (st != LRV_OK || !out) return st != LRV_OK ? st : LRV_ERR_ARG;
    p = rec->payload;
    out->eye = p[0];
    out->res = p[1];
    out->width = get_u16(p + 4);
    out->height = get_u16(p + 6);
    out->frame = get_u32(p + 8);
    out->exposure = get_f32(p + 12);
    img = (size_t)out->width * out->height * 3u;
    out->left = p + LRV_STEREO_HEAD;
    out->right = p + LRV_STEREO_HEAD + img;
    return LRV_OK;
}

static void get_state(const uint8_t *p, lrv_pose_state_t *s)
{
    int i;
    for (i = 0; i < 3; i++) {
        s->pos[i] = get_f64(p + 8 * i);
        s->att[i] = get_f64(p + 24 + 8 * i);
        s->vel[i] = get_f64(p + 48 + 8 * i);
        s->rate[i] = get_f64(p + 72 + 8 * i);
    }
}

lrv_status_t lrv_log_decode_pose(const lrv_log_record_t *rec, lrv_pose_t *out)
{
    lrv_status_t st = check_rec(rec, LRV_REC_POSE);
    if (st != LRV_OK || !out) return st != LRV_OK ? st : LRV_ERR_ARG;
    out->flags = get_u32(rec->payload);
    get_state(rec->payload + 8, &out->truth);
    get_state(rec->payload + 104, &out->measured);
    return LRV_OK;
}

lrv_status_t lrv_log_decode_gt(const lrv_log_record_t *rec, lrv_gt_frame_t *out)
{
    lrv_status_t st = check_rec(rec, LRV_REC_GT);
    const uint8_t *p;
    size_t n;
    if (st != LRV_OK || !out) return st != LRV_OK ? st : LRV_ERR_ARG;
    p = rec->payload;
    if (((uintptr_t)p & 3u) != 0)
        return LRV_ERR_ARG;           /* the reader's buffer is always aligned */
    out->eye = p[0];
    out->res = p[1];
    out->width = get_u16(p + 4);
    out->height = get_u16(p + 6);
    out->frame = get_u32(p + 8);
    n = (size_t)out->width * out->height;
    p += LRV_GT_HEAD;
    out->depth_m = (const float *)(const void *)p;
    out->object_id = (const uint16_t *)(const void *)(p + 4 * n);
    out->material = p + 6 * n;
    out->cls = p + 7 * n;
    return LRV_OK;
}

lrv_status_t lrv_log_decode_annotation(const lrv_log_record_t *rec, lrv_annotation_t *out)
{
    lrv_status_t st = check_rec(rec, LRV_REC_ANNOTATION);
    if (st != LRV_OK || !out) return st != LRV_OK ? st : LRV_ERR_ARG;
    out->tag_len = rec->payload[0];
    out->tag = (const char *)rec->payload + 1;
    out->text = (const char *)rec->payload + 1 + out->tag_len;
    out->text_len = rec->len - 1u - out->tag_len;
    return LRV_OK;
}
