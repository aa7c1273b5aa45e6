/* lrv_timing_fixed.c - microbenchmarks of the lrv_fixed.h helpers.
 *
 * One step = LRV_TM_FIXED_N (64K) helper calls over fixed hashed tables, the
 * results stored to output arrays in the context (memory the compiler must
 * assume is read later, so the loops cannot be deleted).  The tables mix
 * in-range and saturating operands, so both sides of every clamp run.  One
 * setup serves all four steps. */
#include "timing/lrv_timing_entries.h"
#include "timing/lrv_timing_fixture.h"

#include "lrv_fixed.h"

#include <stdlib.h>

#define N        LRV_TM_FIXED_N
#define MAC_TAPS 256u                 /* N MACs = N / MAC_TAPS dot products */

typedef struct {
    int32_t a[N], b[N];               /* full int32 range: a quarter of a + b saturate */
    int8_t shift[N];                  /* 0..23 */
    int32_t small[N];                 /* -384..639: a third saturates to u8 */
    lrv_q0_15_t x[N], w[MAC_TAPS];      /* full Q15 range, -1.0 included */
    int32_t out[N];
    lrv_q0_15_t dot[N / MAC_TAPS];
    uint8_t u8[N];
} fixed_ctx_t;

lrv_status_t lrv_tm_fixed_setup(void **ctx)
{
    fixed_ctx_t *c;
    uint32_t i;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    for (i = 0; i < N; i++) {
        c->a[i] = (int32_t)lrv_fixture_hash32(i);
        c->b[i] = (int32_t)lrv_fixture_hash32(i ^ 0x10000000u);
        c->shift[i] = (int8_t)(lrv_fixture_hash32(i ^ 0x20000000u) % 24u);
        c->small[i] = (int32_t)(lrv_fixture_hash32(i ^ 0x30000000u) % 1024u) - 384;
        c->x[i] = (lrv_q0_15_t)(lrv_fixture_hash32(i ^ 0x40000000u) & 0xffffu);
    }
    for (i = 0; i < MAC_TAPS; i++)
        c->w[i] = (lrv_q0_15_t)(lrv_fixture_hash32(i ^ 0x50000000u) & 0xffffu);
    *ctx = c;
    return LRV_OK;
}

void lrv_tm_fixed_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_tm_fixed_sat_add_s32_step(void *ctx)
{
    fixed_ctx_t *c = ctx;
    uint32_t i;
    for (i = 0; i < N; i++)
        c->out[i] = lrv_sat_add_s32(c->a[i], c->b[i]);
    return LRV_OK;
}

lrv_status_t lrv_tm_fixed_rshift_round_s32_step(void *ctx)
{
    fixed_ctx_t *c = ctx;
    uint32_t i;
    for (i = 0; i < N; i++)
        c->out[i] = lrv_rshift_round_s32(c->a[i], c->shift[i]);
    return LRV_OK;
}

/* Q15 dot products of MAC_TAPS taps: each product rounded to Q15 by
 * lrv_qmul_q0_15, accumulated in int32 with lrv_sat_add_s32 (never saturates
 * at 256 taps: |sum| <= 2^23), narrowed to Q15 once with saturation. */
lrv_status_t lrv_tm_fixed_qmul_q15_mac_step(void *ctx)
{
    fixed_ctx_t *c = ctx;
    uint32_t j, k;
    for (j = 0; j < N / MAC_TAPS; j++) {
        const lrv_q0_15_t *x = c->x + (size_t)j * MAC_TAPS;
        int32_t acc = 0;
        for (k = 0; k < MAC_TAPS; k++)
            acc = lrv_sat_add_s32(acc, lrv_qmul_q0_15(x[k], c->w[k]));
        c->dot[j] = lrv_sat_s32_to_s16(acc);
    }
    return LRV_OK;
}

lrv_status_t lrv_tm_fixed_sat_s32_to_u8_step(void *ctx)
{
    fixed_ctx_t *c = ctx;
    uint32_t i;
    for (i = 0; i < N; i++)
        c->u8[i] = lrv_sat_s32_to_u8(c->small[i]);
    return LRV_OK;
}
