/* lrv_test_maps.h - deterministic test inputs shared by suites: a 32-bit
 * integer hash, FNV-1a over int16 maps, and a disparity-like map with blobs of
 * every size (the speckle filter's tests, portable and against OpenCV). */
#ifndef LRV_TEST_MAPS_H
#define LRV_TEST_MAPS_H

#include <stddef.h>
#include <stdint.h>

static inline uint32_t lrv_test_hash32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

#define LRV_TEST_FNV_INIT 2166136261u

/* FNV-1a of n bytes, continuing from h (LRV_TEST_FNV_INIT to start). */
static inline uint32_t lrv_test_fnv1a(uint32_t h, const void *data, size_t n)
{
    const uint8_t *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 16777619u;
    }
    return h;
}

/* FNV-1a over the little-endian bytes of n int16 values. */
static inline uint32_t lrv_test_fnv1a_s16(const int16_t *v, size_t n)
{
    uint32_t hsh = 2166136261u;
    for (size_t i = 0; i < n; i++) {
        const uint16_t u = (uint16_t)v[i];
        hsh = (hsh ^ (u & 0xffu)) * 16777619u;
        hsh = (hsh ^ (uint32_t)(u >> 8)) * 16777619u;
    }
    return hsh;
}

/* A disparity-like map (Q11.4): 12x12 tiles of a hashed level (0..1023) plus
 * a horizontal ramp and 0..5 noise, 12 % invalid (-16), 6 % hashed outliers
 * and 3x2 outlier patches: blobs of every size from 1 px up. */
static inline void lrv_test_speckle_map(int16_t *d, int w, int h, uint32_t seed)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            const uint32_t t = lrv_test_hash32(seed * 0x9e3779b9u ^ (uint32_t)(x / 12) * 0x85ebca6bu ^
                                               (uint32_t)(y / 12) * 0xc2b2ae35u);
            const uint32_t u = lrv_test_hash32(seed * 0x27d4eb2fu ^ (uint32_t)x * 0x165667b1u ^
                                               (uint32_t)y * 0xd3a2646cu);
            const uint32_t v = lrv_test_hash32(seed * 0x61c88647u ^ (uint32_t)(x / 3) * 0x85ebca6bu ^
                                               (uint32_t)(y / 2) * 0x27d4eb2fu);
            int val = (int)(t & 1023u) + ((int)(t >> 10) & 1 ? x : 0) + (int)((u >> 8) % 6u);
            if ((u & 255u) < 31u)
                val = -16;
            else if ((u & 255u) < 46u)
                val = (int)((u >> 16) & 2047u);
            else if ((v & 255u) < 8u)
                val = (int)((v >> 12) & 2047u);
            d[y * w + x] = (int16_t)val;
        }
}

#endif
