/* lrv_test_paths.h - what every SIMD path test shares (README "Adding a
 * kernel"): which paths a kernel must have on this build's architecture,
 * a context lowered to one path, and the tests' xorshift32 generator. */
#ifndef LRV_TEST_PATHS_H
#define LRV_TEST_PATHS_H

#include <stdint.h>

#include "lrv_kernel.h"
#include "lrv_simd.h"

/* 1 if a kernel whose expected paths are x86_mask on x86 and neon_mask on
 * aarch64 (LRV_PATH_BIT masks) must have path p in this build. */
static inline int lrv_test_path_expected(unsigned x86_mask, unsigned neon_mask, lrv_path_t p)
{
#if LRV_BUILD_X86
    (void)neon_mask;
    return (x86_mask & LRV_PATH_BIT(p)) != 0;
#elif LRV_BUILD_NEON
    (void)x86_mask;
    return (neon_mask & LRV_PATH_BIT(p)) != 0;
#else
    (void)x86_mask;
    (void)neon_mask;
    (void)p;
    return 0;
#endif
}

/* A copy of base lowered (or raised) to path p; 0 when this build and CPU
 * do not offer p (k_ctx_set_path refuses it). */
static inline int lrv_test_ctx_on(const k_ctx_t *base, lrv_path_t p, k_ctx_t *out)
{
    *out = *base;
    return k_ctx_set_path(out, p) == LRV_OK;
}

/* Marsaglia's xorshift32 (13, 17, 5); *s must be non-zero. */
static inline uint32_t lrv_test_xorshift32(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return *s = x;
}

#endif
