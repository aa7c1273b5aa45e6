/* k_sad_stereo_u8.h - fixed-point SAD block-matching stereo on a rectified
 * grey pair, left view, with a left-right consistency check.
 *
 * Pipeline (every step integer, identical on every target and SIMD path):
 *
 *   1. Prefilter.  Each image goes through StereoBM's x-Sobel,
 *        s = (I[y-1][x+1] - I[y-1][x-1]) + 2 (I[y][x+1] - I[y][x-1])
 *            + (I[y+1][x+1] - I[y+1][x-1]),
 *      rows outside the image reflected (row -1 is row 1, row H is row
 *      H-2, as StereoBM does), s = 0 on columns 0 and W-1; clipped to
 *      [-cap, cap] and stored as u8 s + cap in [0, 2 cap] (cap =
 *      prefilter_cap, 1..63).  s needs 11 bits (|s| <= 4 * 255): int, exact.
 *   2. Cost.  SAD(x, d) = sum over the block x block window centred on (x, y)
 *      of |PL(x+i, y+j) - PR(x+i-d, y+j)|, for d = 0 .. num_disp-1.
 *      Accumulator: u16.  The largest SAD is block^2 * 2 cap
 *      = 21 * 21 * 126 = 55566 < 65536, so every sum fits; the running sums
 *      (column sums over the block's rows updated per row by adding the
 *      entering row and subtracting the leaving one, then a running box sum
 *      over x) are formed modulo 2^16, which is exact because every final
 *      value is in range.  No saturation anywhere.
 *   3. Texture.  T(x, y) = sum over the window of |PL - cap| (u16, at most
 *      21 * 21 * 63 = 27783); T < texture_threshold -> invalid.
 *   4. Best disparity d* = the smallest d with the least SAD (ties to the
 *      smaller d).
 *   5. Uniqueness (uniqueness_pct >= 0): valid only if
 *      SAD(d*) * (100 + pct) < SAD(d) * 100 for every d outside d*-1..d*+1
 *      (u32 products, exact: at most 55566 * 1100 < 2^32).  An equal cost at a distant disparity is
 *      therefore always ambiguous, even at pct = 0.  pct < 0 disables it.
 *   6. Left-right check (lr_max_diff >= 0).  From the same per-row cost
 *      volume, the right view's cost of right pixel xr at disparity d is
 *      SAD(xr + d, d) and dR(xr) its argmin over the left pixels that have a
 *      cost (x in the computed range below).  A left pixel is invalid when
 *      |d* - dR(x - d*)| > lr_max_diff.  Ties of the right view's minimum are
 *      resolved in the left pixel's favour: it passes if any disparity that
 *      attains the right view's minimum lies within lr_max_diff of d*.  This
 *      removes occlusions and most mismatches; it needs no second matching
 *      pass.
 *   7. Sub-pixel.  For 0 < d* < num_disp-1, the parabola through
 *      c0 = SAD(d*-1), c1 = SAD(d*), c2 = SAD(d*+1) has its vertex at
 *      d* + (c0 - c2) / (2 (c0 + c2 - 2 c1)); the offset, which is in
 *      [-1/2, 1/2] since c1 is the least, is rounded to 1/16 px to nearest
 *      with ties away from zero (lrv_fixed.h's rule): q = sign(c0 - c2)
 *      round(8 |c0 - c2| / b) with b = c0 + c2 - 2 c1 > 0 (int32: b <=
 *      2 * 55566), by lrv_udiv_round_u64; b = 0 (a flat minimum) gives
 *      offset 0.  At d* = 0 and d* = num_disp-1 there is no refinement.
 *   8. Speckle filter (speckle_size > 0): k_speckle_s16 with max_size =
 *      speckle_size, max_diff_q11_4 = speckle_diff_q11_4 on the finished map
 *      (cv::filterSpeckles' definition, 4-connected blobs), run once after
 *      any path, so every path stays bit-identical.
 *
 * Output: disp_q11_4[y*W + x] = 16 d* + q (disparity x 16, 0 .. 16 num_disp
 * - 8), or K_DISP_INVALID (k_speckle_s16.h).  Invalid where any check fails
 * and on the borders: rows y < block/2 and y >= H - block/2 (the window
 * does not fit), columns x < num_disp - 1 + block/2 (not the full search
 * range: the right window at d = num_disp-1 would leave the image) and
 * x >= W - block/2.  These are exactly cv::StereoBM's (OpenCV 4)
 * valid-disparity borders.  The "computed range" of the left-right check is
 * the same rectangle.
 *
 * Scratch (ctx->buf, ctx->size): caller-owned, any alignment (the kernel
 * aligns its rows to 64 bytes inside it), at least
 * k_sad_stereo_u8_get_buffer_size(p, dims) bytes; K_SAD_STEREO_U8_BUFFER_SIZE
 * is that with the speckle filter on, for static arrays.  Matching: block +
 * 1 prefiltered rows of each image (a ring: the images are never
 * prefiltered whole), the column sums ((W - nd + 2) x nd u16), one row of
 * window sums (W x nd u16) and a few rows of W: 139584 bytes for 512x384,
 * 64 disparities, block 9; 25408 bytes for 160x120, 32, 9.  The speckle
 * filter then reuses the same bytes (K_SPECKLE_S16_BUFFER_SIZE: 212996 and
 * 35588 bytes for those sizes), so the total is the larger of the two:
 * 212996 and 35588 bytes.  Its contents afterwards are unspecified.
 *
 * Paths (K_SAD_STEREO_U8_PATHS): the prefilter, the cost sweep and the
 * per-pixel minimum search have SSE2 and AVX2 twins on x86 (x86-64, and
 * i686 built with SSE2) and a NEON twin on aarch64.  The kernel runs its
 * best path not above ctx->path (AVX2 > SSE2 > portable on x86, NEON >
 * portable on aarch64; a path of another architecture runs the portable C),
 * chosen by a switch per call: no CPU query.  Every path is bit-identical to
 * the portable C (tests/test_sad_stereo_paths.c).
 *
 * Errors (disp_q11_4 is not written), in this order: LRV_ERR_ARG for a NULL
 * ctx, params, image, map or ctx->buf; LRV_ERR_SIZE for a width or height
 * outside 1..K_SAD_STEREO_MAX_DIM; LRV_ERR_ARG when the map overlaps an
 * image or the scratch overlaps an image or the map; with valid parameters,
 * LRV_ERR_SIZE for width <= num_disp + block, height <= block or ctx->size
 * below k_sad_stereo_u8_get_buffer_size; LRV_ERR_RANGE for ctx->path
 * outside lrv_path_t, num_disp outside 16..128 or not a multiple of 16,
 * block even or outside 5..21, prefilter_cap outside 1..63,
 * texture_threshold outside 0..65535, uniqueness_pct > 1000, lr_max_diff
 * >= num_disp, speckle_size outside 0..K_SPECKLE_MAX_SIZE or
 * speckle_diff_q11_4 outside 0..65535.  left and right may be the same
 * image.  Pure: no state, no I/O, no heap.
 *
 * How the defaults below were chosen: docs/tuning/sad_stereo.md.
 */
#ifndef K_SAD_STEREO_U8_H
#define K_SAD_STEREO_U8_H

#include <stddef.h>
#include <stdint.h>

#include "k_speckle_s16.h"
#include "lrv_kernel.h"

#define K_DISP_FRAC_BITS 4                 /* disp_q11_4: disparity * 16 */

#define K_SAD_STEREO_MAX_DIM 4096          /* width and height limit */

typedef struct {
    int num_disp;          /* disparities searched 0..num_disp-1; 16..128, multiple of 16 */
    int block;             /* odd SAD window side, 5..21 */
    int prefilter_cap;     /* x-Sobel prefilter clipped to +-cap, 1..63 (StereoBM: 31) */
    int texture_threshold; /* min sum over the window of |prefiltered left|, else invalid; 0..65535 */
    int uniqueness_pct;    /* best SAD * (100 + pct) must be < second best outside d-1..d+1; <0 off; <= 1000 */
    int lr_max_diff;       /* left-right check tolerance, pixels, < num_disp; < 0 disables */
    int speckle_size;      /* step 8: blobs of at most this many pixels invalidated; 0 off, 0..K_SPECKLE_MAX_SIZE */
    int speckle_diff_q11_4;   /* step 8: neighbours within this (0..65535) are one blob */
} k_sad_stereo_params_t;

/* Texture threshold and uniqueness ratio chosen on simulator frames with
 * ground truth (never on the Middlebury pairs). */
#define K_SAD_STEREO_TEXTURE_DEFAULT    100
#define K_SAD_STEREO_UNIQUENESS_DEFAULT 7
/* Speckle filter: 200 px at num_disp >= 64 (512x384), 20 px below (160x120:
 * scaled by the pixel count), tolerance 1 px (16 in disp_q11_4). */
#define K_SAD_STEREO__SPK_HI 200
#define K_SAD_STEREO__SPK_LO 20
#define K_SAD_STEREO__SPK_DIFF 16
#define K_SAD_STEREO_SPECKLE_SIZE_DEFAULT(nd) ((nd) >= 64 ? K_SAD_STEREO__SPK_HI : K_SAD_STEREO__SPK_LO)
#define K_SAD_STEREO_SPECKLE_DIFF_DEFAULT K_SAD_STEREO__SPK_DIFF
#define K_SAD_STEREO_PARAMS_DEFAULT(nd, blk) \
    { (nd), (blk), 31, K_SAD_STEREO_TEXTURE_DEFAULT, K_SAD_STEREO_UNIQUENESS_DEFAULT, 1, \
      K_SAD_STEREO_SPECKLE_SIZE_DEFAULT(nd), K_SAD_STEREO_SPECKLE_DIFF_DEFAULT }

/* Scratch bytes for width w, height h, nd disparities and block blk with the
 * speckle filter on (enough with it off too); valid arguments only.  A
 * constant expression, usable for static arrays.  __MATCH_BYTES is the
 * matching's part alone (what the kernel needs with speckle_size 0). */
#define K_SAD_STEREO__AL(n) ((((size_t)(n)) + 63u) / 64u * 64u)
#define K_SAD_STEREO__MATCH_BYTES(w, nd, blk)                              \
    ((size_t)64u                                                       \
     + K_SAD_STEREO__AL((size_t)(w) + 64u) * 2u * ((size_t)(blk) + 1u)          \
     + K_SAD_STEREO__AL((size_t)(w) + 64u)                                      \
     + K_SAD_STEREO__AL(((size_t)(w) - (size_t)(nd) + 2u) * (size_t)(nd) * 2u)  \
     + K_SAD_STEREO__AL((size_t)(w) * (size_t)(nd) * 2u)                        \
     + K_SAD_STEREO__AL(((size_t)(nd) + 16u) * 2u)                              \
     + 4u * K_SAD_STEREO__AL((size_t)(w) * 2u))
/* The speckle filter runs after the matching and reuses the same scratch. */
#define K_SAD_STEREO__MAX(a, b) ((a) > (b) ? (a) : (b))
#define K_SAD_STEREO_U8_BUFFER_SIZE(w, h, nd, blk) \
    K_SAD_STEREO__MAX(K_SAD_STEREO__MATCH_BYTES(w, nd, blk), K_SPECKLE_S16_BUFFER_SIZE(w, h))

/* The paths compiled into this build (lrv_simd.h's LRV_PATH_BIT mask). */
#define K_SAD_STEREO_U8_PATHS                                                                    \
    (LRV_PATH_BIT(LRV_PATH_PORTABLE) |                                                           \
     (LRV_BUILD_X86 ? LRV_PATH_BIT(LRV_PATH_SSE2) | LRV_PATH_BIT(LRV_PATH_AVX2) : 0u) |          \
     (LRV_BUILD_NEON ? LRV_PATH_BIT(LRV_PATH_NEON) : 0u))

/* The scratch bytes k_sad_stereo_u8 (and _ref) needs for p and dims: the
 * matching's, or with speckle_size > 0 the larger of it and the speckle
 * filter's.  0 for a NULL p, a parameter out of its range or a size out of
 * bounds (the kernel's LRV_ERR_SIZE and LRV_ERR_RANGE cases). */
size_t k_sad_stereo_u8_get_buffer_size(const k_sad_stereo_params_t *p, k_dims_t dims);

/* Matches left against right (dims.w x dims.h grey, packed rows) and writes
 * the whole left-view map disp_q11_4 (dims.w x dims.h), steps 1-8 above. */
lrv_status_t k_sad_stereo_u8(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                             const uint8_t *left, const uint8_t *right, int16_t *disp_q11_4);

/* Float twin: the same definition computed directly (every window summed
 * in float, no running sums, no SIMD; ctx->path is not used); slow, for
 * tests.  Its output equals the kernel's exactly (all intermediate values
 * are integers below 2^24, exact in float, and the sub-pixel offset is
 * rounded from a double quotient whose ties are exact).  The same
 * arguments, scratch size and errors; the scratch is used only by step 8
 * (the same k_speckle_s16 call: blobs are integer data). */
lrv_status_t k_sad_stereo_u8_ref(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                                 const uint8_t *left, const uint8_t *right, int16_t *disp_q11_4);

#endif
