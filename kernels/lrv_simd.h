/* lrv_simd.h - the one SIMD path enum of every kernel, what this build and
 * CPU offer, and the compile-time switches the dispatchers use.
 *
 * The scheme (README "Adding a kernel"):
 *   - k_x.c checks the arguments and dispatches on ctx->path (k_ctx_t,
 *     lrv_kernel.h); k_x_portable.c is the plain C of every step that has
 *     SIMD twins; k_x_sse2.c, k_x_avx2.c, k_x_neon.c hold those twins and
 *     are compiled only for their target (the Makefile picks them by the
 *     compiler's target machine; LRV_BUILD_X86 / LRV_BUILD_NEON below say
 *     the same thing to the C).  Shared code of the paths lives in
 *     k_x_internal.h as static inline functions: a path file never calls
 *     back into the dispatcher file.
 *   - The path is resolved once, at init: a module's x_init calls
 *     k_ctx_init(), which asks lrv_path_best() (the CPU check runs there and
 *     nowhere else).  ctx->path is the highest instruction set a kernel may
 *     use; each kernel runs its best path not above it (AVX2 > SSE2 >
 *     portable on x86; NEON > portable on aarch64), and K_X_PATHS says which
 *     paths a kernel has in this build.  Every path of a kernel gives
 *     bit-identical results; the choice changes speed only.
 *
 *   SSE2  compiled for x86 with SSE2 (x86-64 always; i686 with -msse2)
 *   AVX2  SSE2 as above and the CPU reports AVX2; the AVX2 files are
 *         compiled with per-function target("avx2") attributes, so the
 *         rest of the build stays baseline x86
 *   NEON  compiled for aarch64 (NEON is part of the base ISA)
 */
#ifndef LRV_SIMD_H
#define LRV_SIMD_H

#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
#define LRV_BUILD_X86 1
#else
#define LRV_BUILD_X86 0
#endif
#if defined(__aarch64__)
#define LRV_BUILD_NEON 1
#else
#define LRV_BUILD_NEON 0
#endif

typedef enum {
    LRV_PATH_PORTABLE = 0,
    LRV_PATH_SSE2 = 1,
    LRV_PATH_AVX2 = 2,
    LRV_PATH_NEON = 3,
    LRV_PATH_COUNT = 4
} lrv_path_t;

/* Bit of a path in a kernel's K_X_PATHS mask. */
#define LRV_PATH_BIT(p) (1u << (unsigned)(p))

/* 1 if this build was compiled with the path and this CPU can run it.  The
 * AVX2 answer asks the CPU (cpuid through __builtin_cpu_supports): call it
 * at init, not per frame. */
int lrv_path_offered(lrv_path_t path);

/* The fastest path this build and CPU offer: AVX2, else SSE2 on x86; NEON
 * on aarch64; else portable. */
lrv_path_t lrv_path_best(void);

/* "portable", "sse2", "avx2", "neon"; "?" for anything else.  Never NULL. */
const char *lrv_path_name(lrv_path_t path);

#endif
