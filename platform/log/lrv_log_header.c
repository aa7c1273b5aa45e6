/* lrv_log_header.c - file header encoding and the default LAGR rig. */
#include "log/lrv_log.h"
#include "log/lrv_log_internal.h"
#include "log/lrv_log_bytes.h"
#include "k_crc32_u8.h"

#include <math.h>
#include <string.h>

static void put_calib(uint8_t *p, const lrv_cam_calib_t *c)
{
    int i;
    put_u16(p, c->width); put_u16(p + 2, c->height);
    put_f32(p + 4, c->fx); put_f32(p + 8, c->fy); put_f32(p + 12, c->cx); put_f32(p + 16, c->cy);
    put_f32(p + 20, c->baseline_m);
    for (i = 0; i < 9; i++) put_f32(p + 24 + 4 * i, c->R_body_cam[i]);
    for (i = 0; i < 3; i++) put_f32(p + 60 + 4 * i, c->t_body_cam[i]);
}

static void get_calib(const uint8_t *p, lrv_cam_calib_t *c)
{
    int i;
    c->width = get_u16(p); c->height = get_u16(p + 2);
    c->fx = get_f32(p + 4); c->fy = get_f32(p + 8); c->cx = get_f32(p + 12); c->cy = get_f32(p + 16);
    c->baseline_m = get_f32(p + 20);
    for (i = 0; i < 9; i++) c->R_body_cam[i] = get_f32(p + 24 + 4 * i);
    for (i = 0; i < 3; i++) c->t_body_cam[i] = get_f32(p + 60 + 4 * i);
}

static void put_text(uint8_t *p, const char *s, size_t cap)
{
    size_t n = s ? strnlen(s, cap - 1) : 0;
    memset(p, 0, cap);
    if (n) memcpy(p, s, n);
}

void lrv_log_header_encode(const lrv_log_header_t *h, uint8_t out[LRV_LOG_HEADER_BYTES])
{
    int e, r;
    memset(out, 0, LRV_LOG_HEADER_BYTES);
    memcpy(out, LRV_LOG_MAGIC, LRV_LOG_MAGIC_BYTES);
    put_u16(out + 8, LRV_LOG_VERSION);
    put_u32(out + 12, LRV_LOG_HEADER_BYTES);
    put_u32(out + 16, h->flags);
    put_u64(out + 24, h->start_ns);
    put_text(out + 32, h->rig, 32);
    put_text(out + 64, h->description, 64);
    for (e = 0; e < LRV_EYE_COUNT; e++)
        for (r = 0; r < LRV_RES_COUNT; r++)
            put_calib(out + 128 + LRV_LOG_CALIB_BYTES * (unsigned)(e * LRV_RES_COUNT + r), &h->cam[e][r]);
    put_u32(out + 416, k_crc32_u8(0, out, 416));
}

lrv_status_t lrv_log_header_decode(const uint8_t in[LRV_LOG_HEADER_BYTES], lrv_log_header_t *h,
                                   char *why, size_t why_len)
{
    int e, r;
    uint16_t version = get_u16(in + 8);
    uint32_t len = get_u32(in + 12);
    uint32_t crc = get_u32(in + 416), want = k_crc32_u8(0, in, 416);
    memset(h, 0, sizeof *h);
    if (memcmp(in, LRV_LOG_MAGIC, LRV_LOG_MAGIC_BYTES) != 0) {
        snprintf(why, why_len, "not an lrv log: bad magic");
        return LRV_ERR_FORMAT;
    }
    if (crc != want) {
        snprintf(why, why_len, "file header CRC mismatch (stored 0x%08x, computed 0x%08x): "
                 "header and calibration cannot be trusted", (unsigned)crc, (unsigned)want);
        return LRV_ERR_CRC;
    }
    if (version > LRV_LOG_VERSION) {
        snprintf(why, why_len, "log format version %u is newer than this reader (version %u): "
                 "use a newer lrv", (unsigned)version, (unsigned)LRV_LOG_VERSION);
        return LRV_ERR_VERSION;
    }
    if (version == 0 || len != LRV_LOG_HEADER_BYTES) {
        snprintf(why, why_len, "bad file header: version %u, header length %u (want %u)",
                 (unsigned)version, (unsigned)len, (unsigned)LRV_LOG_HEADER_BYTES);
        return LRV_ERR_FORMAT;
    }
    h->version = version;
    h->flags = get_u32(in + 16);
    h->start_ns = get_u64(in + 24);
    memcpy(h->rig, in + 32, 31);
    memcpy(h->description, in + 64, 63);
    for (e = 0; e < LRV_EYE_COUNT; e++)
        for (r = 0; r < LRV_RES_COUNT; r++)
            get_calib(in + 128 + LRV_LOG_CALIB_BYTES * (unsigned)(e * LRV_RES_COUNT + r), &h->cam[e][r]);
    return LRV_OK;
}

/* SPEC section 2: each eye yawed 22 deg outward, pitched 12 deg down, optical
 * centres 1.0 m above the ground, baseline 0.12 m; the eyes sit 0.35 m ahead
 * of the body centre, 0.08 m either side of the centre line. */
void lrv_log_default_rig(lrv_log_header_t *h)
{
    const double deg = 3.14159265358979323846 / 180.0;
    int e, r, i;
    memset(h, 0, sizeof *h);
    h->version = LRV_LOG_VERSION;
    snprintf(h->rig, sizeof h->rig, "lagr-sim");
    for (e = 0; e < LRV_EYE_COUNT; e++) {
        double yaw = (e == LRV_EYE_LEFT ? 22.0 : -22.0) * deg, pitch = 12.0 * deg;
        /* camera axes in body coordinates: z forward-down, x right, y = z cross x */
        double z[3] = { cos(pitch) * cos(yaw), cos(pitch) * sin(yaw), -sin(pitch) };
        double x[3] = { sin(yaw), -cos(yaw), 0.0 };
        double y[3] = { z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0] };
        double mid[3] = { 0.35, e == LRV_EYE_LEFT ? 0.08 : -0.08, 1.0 };
        for (r = 0; r < LRV_RES_COUNT; r++) {
            lrv_cam_calib_t *c = &h->cam[e][r];
            c->width = r == LRV_RES_HIGH ? 512 : 160;
            c->height = r == LRV_RES_HIGH ? 384 : 120;
            c->fx = c->fy = r == LRV_RES_HIGH ? 390.0f : 122.0f;
            c->cx = (float)(c->width - 1) * 0.5f;
            c->cy = (float)(c->height - 1) * 0.5f;
            c->baseline_m = 0.12f;
            for (i = 0; i < 3; i++) {
                c->R_body_cam[3 * i + 0] = (float)x[i];
                c->R_body_cam[3 * i + 1] = (float)y[i];
                c->R_body_cam[3 * i + 2] = (float)z[i];
                c->t_body_cam[i] = (float)(mid[i] - 0.06 * x[i]);  /* left camera of the pair */
            }
        }
    }
}

const char *lrv_rec_type_name(uint16_t type)
{
    switch (type) {
    case LRV_REC_STEREO:     return "stereo";
    case LRV_REC_POSE:       return "pose";
    case LRV_REC_GT:         return "ground-truth";
    case LRV_REC_ANNOTATION: return "annotation";
    default:                 return "unknown";
    }
}
