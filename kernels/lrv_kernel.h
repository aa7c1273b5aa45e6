/* lrv_kernel.h - the types every kernel's signature is made of
 * (README "Adding a kernel" has the whole convention).
 *
 *   lrv_status_t k_<op>_<storage>(const k_ctx_t *ctx,           scratch + path
 *                                 const k_<op>_params_t *params, settings
 *                                 k_dims_t dims,                 image size
 *                                 <inputs>,                      const
 *                                 <outputs>,                     written
 *                                 <in/out>);                     updated in place
 * Each group is left out when a kernel has none; ctx is there exactly when
 * the kernel needs scratch or has SIMD paths.
 */
#ifndef LRV_KERNEL_H
#define LRV_KERNEL_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_simd.h"
#include "lrv_status.h"

/* An image's (or map's) width and height in pixels; rows are packed
 * (stride = w elements) unless a kernel says otherwise. */
typedef struct {
    int32_t w, h;
} k_dims_t;

/* A kernel's context: caller-owned scratch and the SIMD path.  buf may be
 * NULL when size is 0 (kernels with paths but no scratch).  Made once at
 * init by k_ctx_init, then passed to every call; a kernel never writes it.
 * The scratch's contents after a call are unspecified. */
typedef struct {
    void *buf;            /* scratch, at least the kernel's _get_buffer_size() bytes */
    size_t size;          /* bytes at buf */
    lrv_path_t path;      /* highest SIMD path the kernel may use (lrv_simd.h) */
} k_ctx_t;

/* ctx = { buf, size, lrv_path_best() }.  LRV_ERR_ARG on NULL ctx, or NULL
 * buf with size > 0. */
lrv_status_t k_ctx_init(k_ctx_t *ctx, void *buf, size_t size);

/* Lowers (or raises) ctx->path, for tests and benchmarks that compare
 * paths.  LRV_ERR_UNSUPPORTED when this build and CPU do not offer it
 * (ctx unchanged), LRV_ERR_ARG on NULL. */
lrv_status_t k_ctx_set_path(k_ctx_t *ctx, lrv_path_t path);

/* Checks shared by every kernel, in the status order of lrv_status.h: NULL
 * ctx, or NULL scratch or scratch not aligned to align bytes (a power of
 * two; 1 for none) when need > 0 -> LRV_ERR_ARG; fewer than need bytes ->
 * LRV_ERR_SIZE; a path outside the enum -> LRV_ERR_RANGE. */
static inline lrv_status_t k_ctx_check(const k_ctx_t *ctx, size_t need, size_t align)
{
    if (!ctx)
        return LRV_ERR_ARG;
    if (need > 0u) {
        if (!ctx->buf)
            return LRV_ERR_ARG;
        if (align > 1u && ((uintptr_t)ctx->buf & (uintptr_t)(align - 1u)) != 0u)
            return LRV_ERR_ARG;
        if (ctx->size < need)
            return LRV_ERR_SIZE;
    }
    if ((unsigned)ctx->path >= (unsigned)LRV_PATH_COUNT)
        return LRV_ERR_RANGE;
    return LRV_OK;
}

/* 1 if 1 <= w, h <= max_dim. */
static inline int k_dims_ok(k_dims_t d, int32_t max_dim)
{
    return d.w >= 1 && d.h >= 1 && d.w <= max_dim && d.h <= max_dim;
}

#endif
