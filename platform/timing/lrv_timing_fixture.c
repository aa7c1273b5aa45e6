/* lrv_timing_fixture.c - deterministic fixtures; see lrv_timing_fixture.h. */
#include "timing/lrv_timing_fixture.h"

#include "lrv_fixed.h"

#include <math.h>

#include <string.h>

#define HORIZON_ROW 134u              /* 0.35 of 384 */
#define MAX_DISP    48u               /* disparity at the bottom row, px */

uint32_t lrv_fixture_hash32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* Lattice value 0..255 of octave oct at cell (ix, iy). */
static uint32_t lattice(uint32_t ix, uint32_t iy, uint32_t oct, uint32_t seed)
{
    return lrv_fixture_hash32(ix * 0x9e3779b1u ^ lrv_fixture_hash32(iy ^ (oct << 24) ^ seed)) & 0xffu;
}

/* Value noise 0..255 at integer pixel (x, y) with cells of 2^k pixels:
 * bilinear in smoothstep weights, all in Q8. */
static uint32_t value_noise(uint32_t x, uint32_t y, uint32_t k, uint32_t seed)
{
    uint32_t ix = x >> k, iy = y >> k;
    uint32_t wx = ((x & ((1u << k) - 1u)) << 8) >> k, wy = ((y & ((1u << k) - 1u)) << 8) >> k;
    uint32_t sx = (wx * wx * (768u - 2u * wx)) >> 16, sy = (wy * wy * (768u - 2u * wy)) >> 16;
    uint32_t top = lattice(ix, iy, k, seed) * (256u - sx) + lattice(ix + 1u, iy, k, seed) * sx;
    uint32_t bot = lattice(ix, iy + 1u, k, seed) * (256u - sx) + lattice(ix + 1u, iy + 1u, k, seed) * sx;
    return (top * (256u - sy) + bot * sy) >> 16;
}

/* Scene texture at world column u (pixels, offset positive) and row y. */
static void texture_rgb(uint32_t u, uint32_t y, uint32_t seed, int32_t rgb[3])
{
    uint32_t t = (value_noise(u, y, 6, seed) * 16u + value_noise(u, y, 5, seed) * 8u
                  + value_noise(u, y, 4, seed) * 4u + value_noise(u, y, 3, seed) * 2u
                  + value_noise(u, y, 2, seed) * 2u) >> 5;
    int32_t c = (int32_t)value_noise(u, y, 7, seed ^ 0x5bd1e995u) - 128;
    int32_t v = 128 + ((int32_t)t - 128) * 3 / 2;      /* stretch contrast */
    rgb[0] = v + c / 4 + 10;
    rgb[1] = v * 7 / 8 + 16;
    rgb[2] = v * 5 / 8 - c / 4 + 24;
}

static uint8_t with_noise(int32_t v, uint32_t x, uint32_t y, uint32_t ch, uint32_t view, uint32_t seed)
{
    uint32_t h = lrv_fixture_hash32((y * LRV_FIXTURE_W + x) * 8u + ch * 2u + view + seed * 0x27d4eb2du);
    return lrv_sat_s32_to_u8(v + (int32_t)(h % 5u) - 2);
}

void lrv_fixture_stereo_pair(uint8_t *left, uint8_t *right, uint32_t seed)
{
    const uint32_t off = 1024u;       /* keeps world columns positive */
    uint32_t x, y, ch;
    int32_t rgb[3];
    for (y = 0; y < LRV_FIXTURE_H; y++) {
        uint32_t d = y <= HORIZON_ROW ? 1u
                   : 1u + (y - HORIZON_ROW) * (MAX_DISP - 1u) / (LRV_FIXTURE_H - 1u - HORIZON_ROW);
        for (x = 0; x < LRV_FIXTURE_W; x++) {
            size_t i = ((size_t)y * LRV_FIXTURE_W + x) * 3u;
            texture_rgb(off + x, y, seed, rgb);
            for (ch = 0; ch < 3u; ch++)
                left[i + ch] = with_noise(rgb[ch], x, y, ch, 0u, seed);
            /* A scene point at left column x + d appears at right column x. */
            texture_rgb(off + x + d, y, seed, rgb);
            for (ch = 0; ch < 3u; ch++)
                right[i + ch] = with_noise(rgb[ch], x, y, ch, 1u, seed);
        }
    }
}

void lrv_fixture_pose(lrv_pose_t *p)
{
    const double yaw = 20.0 * 3.14159265358979323846 / 180.0;
    memset(p, 0, sizeof *p);
    p->flags = LRV_POSE_F_TRUTH;
    p->truth.pos[0] = 3.0 * cos(yaw);
    p->truth.pos[1] = 3.0 * sin(yaw);
    p->truth.att[0] = 0.01;
    p->truth.att[1] = -0.02;
    p->truth.att[2] = yaw;
    p->truth.vel[0] = 1.0 * cos(yaw);
    p->truth.vel[1] = 1.0 * sin(yaw);
    p->truth.rate[2] = 0.05;
    p->measured = p->truth;
    p->measured.pos[0] += 0.12;
    p->measured.pos[1] -= 0.07;
    p->measured.att[2] += 0.004;
}

lrv_status_t lrv_fixture_log_tmp(FILE **out, const uint8_t *left, const uint8_t *right,
                                 uint32_t frames, uint64_t *stored_bytes)
{
    lrv_log_header_t hdr;
    lrv_log_writer_t w;
    lrv_stereo_frame_t fr;
    lrv_pose_t pose;
    lrv_status_t st;
    uint32_t k;
    uint64_t before = 0;
    FILE *f;
    if (!out || !left || !right || frames == 0)
        return LRV_ERR_ARG;
    *out = NULL;
    f = tmpfile();
    if (!f)
        return LRV_ERR_IO;
    lrv_log_default_rig(&hdr);
    snprintf(hdr.description, sizeof hdr.description, "timing fixture: value-noise stereo");
    st = lrv_log_writer_open_stream(&w, f, &hdr, NULL);
    if (st != LRV_OK) {
        fclose(f);
        return st;
    }
    memset(&fr, 0, sizeof fr);
    fr.eye = LRV_EYE_LEFT;
    fr.res = LRV_RES_HIGH;
    fr.width = (uint16_t)LRV_FIXTURE_W;
    fr.height = (uint16_t)LRV_FIXTURE_H;
    fr.exposure = 1.0f;
    fr.left = left;
    fr.right = right;
    for (k = 0; k < frames && st == LRV_OK; k++) {
        fr.frame = k;
        before = w.bytes;
        st = lrv_log_write_stereo(&w, 100000000ull * k, &fr);
        if (k == 0 && stored_bytes)
            *stored_bytes = w.bytes - before;
    }
    if (st == LRV_OK) {
        lrv_fixture_pose(&pose);
        st = lrv_log_write_pose(&w, 100000000ull * frames, &pose);
    }
    {
        lrv_status_t cst = lrv_log_writer_close(&w);   /* flushes; f stays open */
        if (st == LRV_OK) st = cst;
    }
    if (st != LRV_OK) {
        fclose(f);
        return st;
    }
    *out = f;
    return LRV_OK;
}
