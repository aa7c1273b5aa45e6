/* k_sad_stereo_u8.h - fixed-point SAD block-matching stereo on a rectified
 * grey pair, left view, with a left-right consistency check.
 *
 * Pipeline (every step integer, identical on every target and SIMD path):
 *
 *   1. Prefilter.  Each image goes through StereoBM's x-Sobel,
 *        s = (I[y-1][x+1] - I[y-1][x-1]) + 2 (I[y][x+1] - I[y][x-1])
 *            + (I[y+1][x+1] - I[y+1][x-1]),
 *      rows outside the image reflected (row -1 is row 1, row H is row
 *      H-2, as StereoBM does), s = 0 on columns 0 and W-1; clipped to [-cap, cap] and stored as u8 s + cap in
 *      [0, 2 cap] (cap = prefilter_cap, 1..63).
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
 *      (u32 products, exact).  An equal cost at a distant disparity is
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
 *      with ties away from zero (lrv_fixed.h's rule), in integer arithmetic:
 *      q = (2 |n| + m) / (2 m) with n = 16 (c0 - c2), m = 2 (c0 + c2 - 2 c1),
 *      sign of n; m = 0 (a flat minimum) gives offset 0.  At d* = 0 and
 *      d* = num_disp-1 there is no refinement.
 *
 *   8. Speckle filter (speckle_size > 0): k_speckle_s16 with max_size =
 *      speckle_size, max_diff_q11_4 = speckle_diff_q11_4 on the finished map
 *      (cv::filterSpeckles' definition, 4-connected blobs), run once by the
 *      driver after any path, so every path stays bit-identical.
 *
 * Output: disp_q11_4[y*W + x] = 16 d* + q (disparity x 16, 0 .. 16 num_disp
 * - 8), or K_DISP_INVALID.  Invalid where any check fails and on the
 * borders: rows y < block/2 and y >= H - block/2 (the window does not fit),
 * columns x < num_disp - 1 + block/2 (not the full search range: the right
 * window at d = num_disp-1 would leave the image) and x >= W - block/2.
 * These are exactly cv::StereoBM's (OpenCV 4) valid-disparity borders.
 * The "computed range" of the left-right check is the same rectangle.
 *
 * Scratch: caller-owned, K_SAD_STEREO_U8_BUFFER_SIZE(w, h, nd, blk) bytes (what
 * k_sad_stereo_u8_get_buffer_size returns when the speckle filter is on; with
 * speckle_size 0 it returns, and the kernel needs, only the matching part);
 * no alignment needed.  Matching: block + 1 prefiltered rows of each image
 * (a ring: the images are never prefiltered whole), the column sums
 * ((W - nd + 2) x nd u16), one row of window sums (W x nd u16) and a few
 * rows of W: for 512x384, 64 disparities, block 9: 139584 bytes; 160x120,
 * 32, 9: 25408 bytes.  The speckle filter then reuses the same bytes
 * (K_SPECKLE_S16_BUFFER_SIZE(w, h): 212996 for 512x384, 35588 for 160x120),
 * so the total is the larger of the two: 212996 and 35588 bytes.
 *
 * Speed: on x86 (x86-64, and i686 built with SSE2) the prefilter, the cost
 * sweep and the per-pixel minimum search run with AVX2 when the CPU has it
 * (runtime check), SSE2 otherwise; aarch64 with NEON; elsewhere portable C.
 * Every path is bit-identical to the portable C one (tests/test_sad_stereo.c).
 *
 * Errors (disp_q11_4 is not written): LRV_ERR_ARG for a NULL pointer;
 * LRV_ERR_RANGE for num_disp outside 16..128 or not a multiple of 16, block
 * even or outside 5..21, prefilter_cap outside 1..63, texture_threshold
 * outside 0..65535, uniqueness_pct > 1000, lr_max_diff >= num_disp,
 * speckle_size outside 0..K_SPECKLE_MAX_SIZE or speckle_diff_q11_4 outside
 * 0..65535;
 * LRV_ERR_SIZE when width <= num_disp + block, height <= block, either is
 * above K_SAD_STEREO_MAX_DIM, or scratch_bytes is too small.  left, right,
 * scratch and disp_q11_4 must not overlap.  Pure: no state, no I/O, no heap.
 */
#ifndef K_SAD_STEREO_U8_H
#define K_SAD_STEREO_U8_H

#include <stddef.h>
#include <stdint.h>

#include "k_speckle_s16.h"
#include "lrv_status.h"

#define K_DISP_FRAC_BITS 4                 /* disp_q11_4: disparity * 16 */
#define K_DISP_INVALID   ((int16_t)-16)    /* any negative value means invalid */

#define K_SAD_STEREO_MAX_DIM 4096          /* width and height limit */

typedef struct {
    int num_disp;          /* disparities searched 0..num_disp-1; 16..128, multiple of 16 */
    int block;             /* odd SAD window side, 5..21 */
    int prefilter_cap;     /* x-Sobel prefilter clipped to +-cap, 1..63 (StereoBM: 31) */
    int texture_threshold; /* min sum over the window of |prefiltered left|, else invalid */
    int uniqueness_pct;    /* best SAD * (100 + pct) must be < second best outside d-1..d+1; <0 off */
    int lr_max_diff;       /* left-right check tolerance, pixels; < 0 disables */
    int speckle_size;      /* step 8: blobs of at most this many pixels invalidated; 0 off, 0..K_SPECKLE_MAX_SIZE */
    int speckle_diff_q11_4;   /* step 8: neighbours within this (Q12.4, 0..65535) are one blob */
} k_sad_stereo_params_t;

/* Defaults chosen on simulator frames with ground truth, never on the
 * Middlebury test pairs.  Tuning set: the views lrv-simcheck samples (every
 * biome, its three courses, four frames 30 m apart, both eyes) for world
 * seeds 1001 and 7, at 512x384 with 64 disparities and 160x120 with 32;
 * ground truth f*B/Z.  Rule: the acceptance applied to the
 * simulator - of texture thresholds {10, 100} and uniqueness ratios 4..12 %
 * (lr_max_diff 1), the pair with the largest smaller-of-the-two-resolutions
 * density gain over cv::StereoBM (block 9, OpenCV's defaults) whose bad-2
 * is no worse than StereoBM's at both resolutions.  Result: texture 100,
 * uniqueness 7 % (each seed alone gives the same).  On that set: 512x384
 * density 80.22% / bad-1 1.33% / bad-2 0.536% against StereoBM's 79.54% /
 * 1.26% / 0.546%; 160x120 62.48% / 0.354% / 0.120% against 62.33% / 0.375% /
 * 0.137%.  The texture threshold 100 (a mean |x-Sobel| of 1.2 over a 9x9
 * window) rejects the sky's sensor noise that StereoBM's 10 lets through. */
#define K_SAD_STEREO_TEXTURE_DEFAULT    100
#define K_SAD_STEREO_UNIQUENESS_DEFAULT 7
/* Speckle filter defaults, chosen on the same simulator set after the
 * matching's defaults were fixed.  Grid: sizes 0..400 px, tolerances 8..32
 * (Q12.4) at both resolutions; rule: of the sizes 50..200 px at 512x384
 * (OpenCV's usual range; larger blobs would start to be real objects, which
 * the pixel scores cannot see, and the bad-2 gain flattens: 100 -> 200 px
 * gains 0.007 points, 200 -> 400 px 0.002) and tolerances of 1..2 px, the
 * one with the least bad-2 whose density stays at least StereoBM's at both
 * resolutions and for each seed alone.  Result: 200 px, 1 px (16); the
 * 160x120 loop (num_disp 32) gets the size scaled by the pixel count,
 * 200 * 19200 / 196608 = 19.5 -> 20 px, same tolerance.  On that set:
 * 512x384 density 79.92% / bad-1 1.07% / bad-2 0.313% (speckle off: 80.22%
 * / 1.33% / 0.536%; StereoBM 79.54% / 1.26% / 0.546%); 160x120 62.45% /
 * 0.312% / 0.081% (off: 62.48% / 0.354% / 0.120%; StereoBM 62.33% / 0.375%
 * / 0.137%).  Sizes are by num_disp: >= 64 -> 200, below -> 20. */
#define K_SAD_STEREO__SPK_HI 200
#define K_SAD_STEREO__SPK_LO 20
#define K_SAD_STEREO__SPK_DIFF 16
#define K_SAD_STEREO_SPECKLE_SIZE_DEFAULT(nd) ((nd) >= 64 ? K_SAD_STEREO__SPK_HI : K_SAD_STEREO__SPK_LO)
#define K_SAD_STEREO_SPECKLE_DIFF_DEFAULT K_SAD_STEREO__SPK_DIFF
#define K_SAD_STEREO_PARAMS_DEFAULT(nd, blk) \
    { (nd), (blk), 31, K_SAD_STEREO_TEXTURE_DEFAULT, K_SAD_STEREO_UNIQUENESS_DEFAULT, 1, \
      K_SAD_STEREO_SPECKLE_SIZE_DEFAULT(nd), K_SAD_STEREO_SPECKLE_DIFF_DEFAULT }

/* Scratch bytes for width w, height h, nd disparities and block blk, the
 * speckle filter on or off; valid arguments only.  A constant
 * expression, usable for static arrays. */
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

size_t k_sad_stereo_u8_get_buffer_size(const k_sad_stereo_params_t *p, int width, int height);

lrv_status_t k_sad_stereo_u8(const k_sad_stereo_params_t *p, int width, int height,
                             const uint8_t *left, const uint8_t *right,
                             void *scratch, size_t scratch_bytes,
                             int16_t *disp_q11_4);

/* Float twin: the same definition computed directly (every window summed
 * in float, no running sums, no SIMD); slow, for tests.  Its output equals
 * the kernel's exactly (all intermediate values are integers below 2^24,
 * exact in float, and the sub-pixel offset is rounded from a double
 * quotient whose ties are exact).  Same arguments; the scratch is used
 * only by step 8 (the same k_speckle_s16 call: blobs are integer data). */
lrv_status_t k_sad_stereo_u8_ref(const k_sad_stereo_params_t *p, int width, int height,
                                 const uint8_t *left, const uint8_t *right,
                                 void *scratch, size_t scratch_bytes,
                                 int16_t *disp_q11_4);

/* ---- internal: the SIMD paths, for k_sad_stereo_u8*.c and the tests ------ */

typedef enum {
    K_SAD_STEREO_PATH_AUTO = 0,       /* the fastest available (what k_sad_stereo_u8 uses) */
    K_SAD_STEREO_PATH_PORTABLE,
    K_SAD_STEREO_PATH_SSE2,
    K_SAD_STEREO_PATH_AVX2,
    K_SAD_STEREO_PATH_NEON,
    K_SAD_STEREO_PATH_COUNT
} k_sad_stereo_path_t;

/* 1 if this build and CPU can run the path. */
int k_sad_stereo_path_available(k_sad_stereo_path_t path);
/* Which path AUTO resolves to here. */
k_sad_stereo_path_t k_sad_stereo_path_auto(void);
/* k_sad_stereo_u8 on a chosen path; LRV_ERR_STATE if it is not available. */
lrv_status_t k_sad_stereo_u8_path(k_sad_stereo_path_t path, const k_sad_stereo_params_t *p,
                                  int width, int height, const uint8_t *left, const uint8_t *right,
                                  void *scratch, size_t scratch_bytes, int16_t *disp_q11_4);

/* One row of the cost sweep.  Column sums of x live at
 * col + (x - (nd - 2)) * nd for x in nd-2 .. w-1 (column nd-2 is all zero);
 * each column x in nd-1 .. w-1 gets |l_in[x] - r_in[w-1-x+d]| added and
 * |l_out[x] - r_out[w-1-x+d]| subtracted (r_* are prefiltered right rows
 * stored reversed, so d runs forward in memory), and texcol[x] gets
 * |l_in[x] - cap| - |l_out[x] - cap|.  With sad == NULL that is all.
 * Otherwise the window sums of x in x0..x1 go to sad + (x - x0) * nd, the
 * window texture to tex[x], and the right view's least cost of xr in
 * x0-nd .. x1 to rmin[xr], through rm (nd + 16 lanes: 16 lanes of 0xffff,
 * then the running minima of xr = x - d at lane 16 + d).  All buffers
 * 32-byte aligned, rows readable 64 bytes past w. */
typedef struct {
    int nd, r, w, x0, x1, cap;
    const uint8_t *l_in, *l_out, *r_in, *r_out;
    uint16_t *col, *sad, *rm, *rmin, *texcol, *tex;
} k_sad_stereo_sweep_t;

/* One row of the choice: for x in x0..x1, dsel[x] = the best disparity, or
 * -1 if tex[x] < tex_thr or the uniqueness test fails (uniq_pct < 0: off). */
typedef struct {
    int nd, x0, x1, tex_thr, uniq_pct;
    const uint16_t *sad, *tex;
    int16_t *dsel;
} k_sad_stereo_select_t;

/* One row of the prefilter (see the top of this file) from the grey rows
 * above, at and below it: out[x], or out[w-1-x] if reversed. */
typedef struct {
    int w, cap, reversed;
    const uint8_t *above, *row, *below;
    uint8_t *out;
} k_sad_stereo_prefilter_t;

void k_sad_stereo_sweep_portable(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_portable(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_portable(const k_sad_stereo_prefilter_t *a);
void k_sad_stereo_sweep_sse2(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_sse2(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_sse2(const k_sad_stereo_prefilter_t *a);
void k_sad_stereo_sweep_avx2(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_avx2(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_avx2(const k_sad_stereo_prefilter_t *a);
void k_sad_stereo_sweep_neon(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_neon(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_neon(const k_sad_stereo_prefilter_t *a);

#endif
