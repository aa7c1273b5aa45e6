/* lrv_simd.h - which SIMD instruction sets this build and CPU offer, for the
 * kernels that choose a path at run time (k_sad_stereo_u8, k_convfeat_s16,
 * k_logreg_s16, k_rbf_u8).  Every path of a kernel gives bit-identical
 * results; the choice changes speed only.
 *
 *   SSE2  compiled for x86 with SSE2 (x86-64 always; i686 with -msse2)
 *   AVX2  SSE2 as above and the CPU reports AVX2 (__builtin_cpu_supports; the
 *         AVX2 code is compiled per function with target attributes)
 *   NEON  compiled for aarch64 (NEON is part of the base ISA)
 * The portable C path is always available and is not listed. */
#ifndef LRV_SIMD_H
#define LRV_SIMD_H

typedef enum { LRV_SIMD_SSE2 = 0, LRV_SIMD_AVX2, LRV_SIMD_NEON } lrv_simd_t;

static inline int lrv_simd_available(lrv_simd_t isa)
{
    switch (isa) {
    case LRV_SIMD_SSE2:
#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
        return 1;
#else
        return 0;
#endif
    case LRV_SIMD_AVX2:
#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
        return __builtin_cpu_supports("avx2") ? 1 : 0;
#else
        return 0;
#endif
    case LRV_SIMD_NEON:
#if defined(__aarch64__)
        return 1;
#else
        return 0;
#endif
    default:
        return 0;
    }
}

#endif
