/* k_sad_stereo_u8_internal.h - the steps of k_sad_stereo_u8 that have SIMD
 * twins (prefilter, cost sweep, choice), their argument structs, the inline
 * code the paths share, and what the float twin shares with the driver.
 * For k_sad_stereo_u8*.c only: callers and tests use k_sad_stereo_u8.h.
 *
 * Files: k_sad_stereo_u8.c checks the arguments, dispatches on ctx->path
 * and runs the path-independent row driver (ring of prefiltered rows,
 * left-right check, sub-pixel, speckle step); k_sad_stereo_u8_portable.c is
 * the plain C of the three steps; k_sad_stereo_u8_{sse2,avx2,neon}.c their
 * twins, each built only for its target; k_sad_stereo_u8_ref.c the float
 * twin.  A path file calls nothing in k_sad_stereo_u8.c.
 */
#ifndef K_SAD_STEREO_U8_INTERNAL_H
#define K_SAD_STEREO_U8_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "k_sad_stereo_u8.h"

#define K_SAD_STEREO__U16_INF 0xffffu

/* One row of the cost sweep.  Column sums of x live at
 * col + (x - (nd - 2)) * nd for x in nd-2 .. w-1 (column nd-2 is all zero);
 * each column x in nd-1 .. w-1 gets |l_in[x] - r_in[w-1-x+d]| added and
 * |l_out[x] - r_out[w-1-x+d]| subtracted (r_* are prefiltered right rows
 * stored reversed, so d runs forward in memory), and texcol[x] gets
 * |l_in[x] - cap| - |l_out[x] - cap|, all modulo 2^16.  With sad == NULL
 * that is all.  Otherwise the window sums of x in x0..x1 go to
 * sad + (x - x0) * nd, the window texture to tex[x], and the right view's
 * least cost of xr in x0-nd .. x1 to rmin[xr], through rm (nd + 16 lanes:
 * 16 lanes of 0xffff, then the running minima of xr = x - d at lane 16 + d).
 * All buffers 32-byte aligned, rows readable 64 bytes past w. */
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

/* One row of the prefilter (k_sad_stereo_u8.h, step 1) from the grey rows
 * above, at and below it: out[x], or out[w-1-x] if reversed. */
typedef struct {
    int w, cap, reversed;
    const uint8_t *above, *row, *below;
    uint8_t *out;
} k_sad_stereo_prefilter_t;

void k_sad_stereo_sweep_portable(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_portable(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_portable(const k_sad_stereo_prefilter_t *a);
#if LRV_BUILD_X86
void k_sad_stereo_sweep_sse2(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_sse2(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_sse2(const k_sad_stereo_prefilter_t *a);
void k_sad_stereo_sweep_avx2(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_avx2(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_avx2(const k_sad_stereo_prefilter_t *a);
#endif
#if LRV_BUILD_NEON
void k_sad_stereo_sweep_neon(const k_sad_stereo_sweep_t *a);
void k_sad_stereo_select_neon(const k_sad_stereo_select_t *a);
void k_sad_stereo_prefilter_neon(const k_sad_stereo_prefilter_t *a);
#endif

/* ---- inline code every path shares ---------------------------------------- */

/* |v - cap|: a prefiltered pixel's texture. */
static inline int k_sad_stereo_tex_of(int v, int cap)
{
    return v > cap ? v - cap : cap - v;
}

/* Prefilter columns x .. w-2 of a row one by one (the portable row, and the
 * SIMD rows' tail); columns 0 and w-1 are the caller's. */
static inline void k_sad_stereo_prefilter_tail(const k_sad_stereo_prefilter_t *a, int x)
{
    const uint8_t *u = a->above, *m = a->row, *v = a->below;
    const int w = a->w, cap = a->cap;
    for (; x < w - 1; x++) {
        int s = (u[x + 1] - u[x - 1]) + 2 * (m[x + 1] - m[x - 1]) + (v[x + 1] - v[x - 1]);
        s = s < -cap ? -cap : s > cap ? cap : s;
        a->out[a->reversed ? w - 1 - x : x] = (uint8_t)(s + cap);
    }
}

/* ---- shared by the driver and the float twin (k_sad_stereo_u8.c) ---------- */

/* The checks of k_sad_stereo_u8.h's Errors paragraph, in that order. */
lrv_status_t k_sad_stereo_args_check(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                                     const uint8_t *left, const uint8_t *right, const int16_t *disp);

/* Step 8 on a finished map (a no-op when speckle_size is 0), in ctx's
 * scratch; the arguments already checked. */
lrv_status_t k_sad_stereo_speckle_apply(const k_ctx_t *ctx, const k_sad_stereo_params_t *p, k_dims_t dims,
                                        int16_t *disp);

#endif
