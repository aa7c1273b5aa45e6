/* lrv_kernel.c - kernel contexts and the SIMD path the build and CPU offer;
 * see lrv_kernel.h and lrv_simd.h. */
#include "lrv_kernel.h"

int lrv_path_offered(lrv_path_t path)
{
    switch (path) {
    case LRV_PATH_PORTABLE:
        return 1;
    case LRV_PATH_SSE2:
        return LRV_BUILD_X86;
    case LRV_PATH_AVX2:
#if LRV_BUILD_X86
        return __builtin_cpu_supports("avx2") ? 1 : 0;
#else
        return 0;
#endif
    case LRV_PATH_NEON:
        return LRV_BUILD_NEON;
    case LRV_PATH_COUNT:
        break;
    }
    return 0;
}

lrv_path_t lrv_path_best(void)
{
    if (lrv_path_offered(LRV_PATH_AVX2)) return LRV_PATH_AVX2;
    if (lrv_path_offered(LRV_PATH_SSE2)) return LRV_PATH_SSE2;
    if (lrv_path_offered(LRV_PATH_NEON)) return LRV_PATH_NEON;
    return LRV_PATH_PORTABLE;
}

const char *lrv_path_name(lrv_path_t path)
{
    switch (path) {
    case LRV_PATH_PORTABLE: return "portable";
    case LRV_PATH_SSE2:     return "sse2";
    case LRV_PATH_AVX2:     return "avx2";
    case LRV_PATH_NEON:     return "neon";
    case LRV_PATH_COUNT:    break;
    }
    return "?";
}

lrv_status_t k_ctx_init(k_ctx_t *ctx, void *buf, size_t size)
{
    if (!ctx || (!buf && size > 0u))
        return LRV_ERR_ARG;
    ctx->buf = buf;
    ctx->size = size;
    ctx->path = lrv_path_best();
    return LRV_OK;
}

lrv_status_t k_ctx_set_path(k_ctx_t *ctx, lrv_path_t path)
{
    if (!ctx)
        return LRV_ERR_ARG;
    if ((unsigned)path >= (unsigned)LRV_PATH_COUNT || !lrv_path_offered(path))
        return LRV_ERR_UNSUPPORTED;
    ctx->path = path;
    return LRV_OK;
}
