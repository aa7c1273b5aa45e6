/* lrv_test_stereo.h - deterministic stereo inputs shared by the
 * k_sad_stereo_u8 suites (test_sad_stereo.c, test_sad_stereo_paths.c):
 * hashed noise texture, a random pair with blocky disparities and flat
 * spots, and random valid parameters.  Integer arithmetic only, so every
 * target sees the same bytes. */
#ifndef LRV_TEST_STEREO_H
#define LRV_TEST_STEREO_H

#include <stdint.h>

#include "k_sad_stereo_u8.h"
#include "lrv_test_maps.h"

/* Grey level of texture t at world column u (any int), row y. */
static inline uint8_t lrv_test_stereo_noise(uint32_t t, int u, int y)
{
    return (uint8_t)(lrv_test_hash32(t * 0x9e3779b9u ^ (uint32_t)(u + 4096) * 0x85ebca6bu ^
                                     (uint32_t)y * 0xc2b2ae35u) >> 24);
}

/* A w x h pair into L, R: blocky disparity field 0..maxd-1, noise texture
 * with a few flat spots. */
static inline void lrv_test_stereo_scene(uint8_t *L, uint8_t *R, int w, int h, uint32_t seed, int maxd)
{
    int x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int d = (int)(lrv_test_hash32(seed + (uint32_t)(x / 23) * 31u + (uint32_t)(y / 17) * 977u) %
                          (uint32_t)maxd);
            int flat = (lrv_test_hash32(seed ^ (uint32_t)(x / 13) ^ (uint32_t)(y / 11) << 8) & 7u) == 0;
            L[y * w + x] = flat ? 77 : lrv_test_stereo_noise(seed, x, y);
            R[y * w + x] = flat ? 77 : lrv_test_stereo_noise(seed, x + d, y);
        }
}

/* Random valid parameters from seed s: every num_disp, several blocks,
 * caps 1..63, uniqueness and left-right check on and off, speckle filter
 * on and off. */
static inline void lrv_test_stereo_params(k_sad_stereo_params_t *p, uint32_t s)
{
    static const int blocks[] = { 5, 7, 9, 11, 15, 21 };
    p->num_disp = 16 * (int)(1u + lrv_test_hash32(s) % 8u);
    p->block = blocks[lrv_test_hash32(s + 1u) % 6u];
    p->prefilter_cap = 1 + (int)(lrv_test_hash32(s + 2u) % 63u);
    p->texture_threshold = (int)(lrv_test_hash32(s + 3u) % 200u);
    p->uniqueness_pct = (int)(lrv_test_hash32(s + 4u) % 40u) - 5;
    p->lr_max_diff = (int)(lrv_test_hash32(s + 5u) % 4u) - 1;
    p->speckle_size = lrv_test_hash32(s + 6u) % 3u == 0 ? 0 : (int)(lrv_test_hash32(s + 7u) % 30u);
    p->speckle_diff_q11_4 = (int)(lrv_test_hash32(s + 8u) % 40u);
}

/* FNV-1a of a w x h map (lrv_test_maps.h). */
static inline uint32_t lrv_test_stereo_hash(const int16_t *disp, int w, int h)
{
    return lrv_test_fnv1a_s16(disp, (size_t)w * (size_t)h);
}

#endif
