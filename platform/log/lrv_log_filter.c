/* lrv_log_filter.c - see lrv_log_filter.h. */
#include "log/lrv_log_filter.h"
#include "log/lrv_log_bytes.h"
#include "log/lrv_log_internal.h"

#include <string.h>

static uint8_t paeth(uint8_t a, uint8_t b, uint8_t c)
{
    int p = (int)a + (int)b - (int)c;
    int pa = p > a ? p - a : a - p, pb = p > b ? p - b : b - p, pc = p > c ? p - c : c - p;
    if (pa <= pb && pa <= pc) return a;
    return pb <= pc ? b : c;
}

/* The predictor of byte i of row y from already known bytes of img. */
static uint8_t predict(const uint8_t *img, size_t stride, uint32_t x, uint32_t y, size_t i)
{
    uint8_t a = x ? img[i - 3] : 0, b = y ? img[i - stride] : 0, c = (x && y) ? img[i - stride - 3] : 0;
    return paeth(a, b, c);
}

/* Per pixel: Paeth residuals dR, dG, dB of the three channels, stored as
 * (dR - dG, dG, dB - dG): the channels' residuals are correlated (an edge
 * shows in all three), so the differences are smaller. */
void lrv_log_filter_rgb(const uint8_t *in, uint8_t *out, uint32_t width, uint32_t height)
{
    size_t stride = (size_t)width * 3u, i = 0;
    uint32_t x, y;
    for (y = 0; y < height; y++)
        for (x = 0; x < width; x++, i += 3) {
            uint8_t dr = (uint8_t)(in[i] - predict(in, stride, x, y, i));
            uint8_t dg = (uint8_t)(in[i + 1] - predict(in, stride, x, y, i + 1));
            uint8_t db = (uint8_t)(in[i + 2] - predict(in, stride, x, y, i + 2));
            out[i] = (uint8_t)(dr - dg);
            out[i + 1] = dg;
            out[i + 2] = (uint8_t)(db - dg);
        }
}

void lrv_log_unfilter_rgb(uint8_t *io, uint32_t width, uint32_t height)
{
    size_t stride = (size_t)width * 3u, i = 0;
    uint32_t x, y;
    for (y = 0; y < height; y++)
        for (x = 0; x < width; x++, i += 3) {
            uint8_t dg = io[i + 1];
            io[i] = (uint8_t)(io[i] + dg + predict(io, stride, x, y, i));
            io[i + 1] = (uint8_t)(dg + predict(io, stride, x, y, i + 1));
            io[i + 2] = (uint8_t)(io[i + 2] + dg + predict(io, stride, x, y, i + 2));
        }
}

void lrv_log_filter_f32(const uint8_t *in, uint8_t *out, size_t n)
{
    uint32_t prev = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        uint32_t v = get_u32(in + 4 * i), d = v - prev;
        prev = v;
        out[i] = (uint8_t)d;
        out[n + i] = (uint8_t)(d >> 8);
        out[2 * n + i] = (uint8_t)(d >> 16);
        out[3 * n + i] = (uint8_t)(d >> 24);
    }
}

void lrv_log_unfilter_f32(const uint8_t *in, uint8_t *out, size_t n)
{
    uint32_t prev = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        uint32_t d = (uint32_t)in[i] | ((uint32_t)in[n + i] << 8) | ((uint32_t)in[2 * n + i] << 16)
                   | ((uint32_t)in[3 * n + i] << 24);
        prev += d;
        put_u32(out + 4 * i, prev);
    }
}

/* Pixels of a stereo or GT payload whose head matches its length, else 0. */
static size_t payload_pixels(uint16_t type, const uint8_t *p, uint32_t len)
{
    size_t n, per = type == LRV_REC_STEREO ? 6u : 8u;
    if ((type != LRV_REC_STEREO && type != LRV_REC_GT) || len < LRV_STEREO_HEAD)
        return 0;
    n = (size_t)get_u16(p + 4) * get_u16(p + 6);
    return n && LRV_STEREO_HEAD + n * per == len ? n : 0;
}

int lrv_log_filter_payload(uint16_t type, const uint8_t *in, uint8_t *out, uint32_t len)
{
    size_t n = payload_pixels(type, in, len);
    uint32_t w, h;
    if (n == 0)
        return 0;
    w = get_u16(in + 4);
    h = get_u16(in + 6);
    memcpy(out, in, LRV_STEREO_HEAD);
    if (type == LRV_REC_STEREO) {
        lrv_log_filter_rgb(in + LRV_STEREO_HEAD, out + LRV_STEREO_HEAD, w, h);
        lrv_log_filter_rgb(in + LRV_STEREO_HEAD + 3 * n, out + LRV_STEREO_HEAD + 3 * n, w, h);
    } else {
        lrv_log_filter_f32(in + LRV_GT_HEAD, out + LRV_GT_HEAD, n);
        memcpy(out + LRV_GT_HEAD + 4 * n, in + LRV_GT_HEAD + 4 * n, 4 * n);
    }
    return 1;
}

lrv_status_t lrv_log_unfilter_payload(uint16_t type, uint8_t *io, uint32_t len, uint8_t *scratch, size_t cap)
{
    size_t n = payload_pixels(type, io, len);
    uint32_t w, h;
    if (n == 0)
        return LRV_ERR_FORMAT;
    w = get_u16(io + 4);
    h = get_u16(io + 6);
    if (type == LRV_REC_STEREO) {
        lrv_log_unfilter_rgb(io + LRV_STEREO_HEAD, w, h);
        lrv_log_unfilter_rgb(io + LRV_STEREO_HEAD + 3 * n, w, h);
        return LRV_OK;
    }
    if (cap < 4 * n)
        return LRV_ERR_SIZE;
    lrv_log_unfilter_f32(io + LRV_GT_HEAD, scratch, n);
    memcpy(io + LRV_GT_HEAD, scratch, 4 * n);
    return LRV_OK;
}
