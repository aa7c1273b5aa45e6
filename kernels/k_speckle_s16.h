/* k_speckle_s16.h - speckle filter for a disparity map (disp_q11_4): small
 * blobs of similar disparity are invalidated (cv::filterSpeckles' definition).
 *
 * Definition.  Two pixels are neighbours when they share an edge
 * (4-connectivity: diagonals are not neighbours), both are valid (>= 0;
 * any negative value is invalid and never part of a blob) and their values
 * differ by at most max_diff_q11_4 (|a - b| <= max_diff_q11_4, in int: exact).
 * A blob is a connected component of that graph.  Every pixel of a blob of
 * at most max_size pixels becomes K_DISP_INVALID; everything else is left
 * as it is.  This is cv::filterSpeckles(img, newVal = -16, max_size,
 * max_diff_q11_4) on CV_16S when the map's only invalid value is -16 (OpenCV
 * skips exactly the pixels equal to newVal; here every negative pixel is
 * skipped).  The result does not depend on the traversal order: blobs are
 * defined on the input and are disjoint.  max_size 0 changes nothing (a
 * blob has at least one pixel).
 *
 * Fixed point: the values are only compared (one int difference of two
 * int16, exact); nothing is rounded or saturated.
 *
 * Algorithm (integer only): a raster scan seeds a breadth-first flood fill
 * at each valid pixel not yet visited.  The fill keeps its pixels in a queue
 * of at most max_size + 1 entries and stops as soon as the blob is known to
 * be large: when it has max_size + 1 pixels or it reaches a pixel of a blob
 * already found large.  A large blob's visited pixels are marked large; a
 * small blob (the fill ran dry with at most max_size pixels) is invalidated
 * from the queue.  Every pixel is pushed at most once in the whole call, so
 * the work is bounded by 4 neighbour tests per pixel plus the scan.  Pixels
 * of a large blob found in several partial fills are all marked large: a
 * later fill in the same blob either exceeds max_size itself or, being
 * connected to the rest, reaches a pixel marked large before it runs dry.  A
 * pixel joined to a large-marked left or upper neighbour is marked large at
 * once, without a fill (it is in that blob).  Measured costs:
 * docs/tuning/speckle.md.
 *
 * Scratch (ctx->buf, ctx->size): caller-owned, any alignment, at least
 * K_SPECKLE_S16_BUFFER_SIZE(w, h) bytes (= k_speckle_s16_get_buffer_size):
 * one state byte per pixel and the queue (uint32 (y << 16 | x),
 * min(w h, K_SPECKLE_MAX_SIZE + 1) entries).  ctx->path is not used (no SIMD
 * paths).  The scratch's contents afterwards are unspecified.
 *
 * Errors (disp_q11_4 is not written), in this order: LRV_ERR_ARG for a NULL
 * ctx, params, map or ctx->buf; LRV_ERR_SIZE for a width or height outside
 * 1..K_SPECKLE_MAX_DIM; LRV_ERR_ARG for a scratch that overlaps the map;
 * LRV_ERR_SIZE for ctx->size too small; LRV_ERR_RANGE for ctx->path outside
 * lrv_path_t, max_size outside 0..K_SPECKLE_MAX_SIZE or max_diff_q11_4
 * outside 0..65535.  Pure: no state, no I/O, no heap.
 */
#ifndef K_SPECKLE_S16_H
#define K_SPECKLE_S16_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_kernel.h"

/* The invalid disparity every lrv disparity map uses (disp_q11_4; any
 * negative value means invalid, and this is the one lrv writes). */
#define K_DISP_INVALID ((int16_t)-16)

#define K_SPECKLE_MAX_DIM  4096            /* width and height limit */
#define K_SPECKLE_MAX_SIZE 4095            /* largest max_size */

typedef struct {
    int max_size;        /* blobs of at most this many pixels are invalidated; 0..K_SPECKLE_MAX_SIZE */
    int max_diff_q11_4;  /* neighbours whose disparities differ by at most this are one blob; 0..65535 */
} k_speckle_params_t;

/* Scratch bytes for a w x h map (valid sizes only); a constant expression. */
#define K_SPECKLE__QLEN(w, h)                                                           \
    ((size_t)(w) * (size_t)(h) < (size_t)K_SPECKLE_MAX_SIZE + 1u ? (size_t)(w) * (size_t)(h) \
                                                                : (size_t)K_SPECKLE_MAX_SIZE + 1u)
#define K_SPECKLE_S16_BUFFER_SIZE(w, h) \
    ((size_t)(w) * (size_t)(h) + 4u + 4u * K_SPECKLE__QLEN(w, h))

/* K_SPECKLE_S16_BUFFER_SIZE(dims.w, dims.h), or 0 for a NULL p, a parameter
 * out of its range or a size out of bounds. */
size_t k_speckle_s16_get_buffer_size(const k_speckle_params_t *p, k_dims_t dims);

/* Filters disp_q11_4 (dims.w x dims.h, packed rows) in place.  Every valid
 * pixel either keeps its value or becomes K_DISP_INVALID; negative pixels
 * are never written. */
lrv_status_t k_speckle_s16(const k_ctx_t *ctx, const k_speckle_params_t *p, k_dims_t dims,
                           int16_t *disp_q11_4);

/* Simple twin, for tests: for every valid pixel not yet labelled, a full
 * breadth-first labelling of its whole blob (no early stop), then the
 * blob's size decides.  The same result as k_speckle_s16.  Needs more
 * scratch: K_SPECKLE_S16_REF_BUFFER_SIZE(w, h) bytes, any alignment (a w h
 * entry queue and a w h byte map).  The same errors, in the same order. */
#define K_SPECKLE_S16_REF_BUFFER_SIZE(w, h) ((size_t)(w) * (size_t)(h) * 5u + 4u)
lrv_status_t k_speckle_s16_ref(const k_ctx_t *ctx, const k_speckle_params_t *p, k_dims_t dims,
                               int16_t *disp_q11_4);

#endif
