/* lrv_bench_crc.c - CRC-32 of the same 4 MiB: lrv's byte-table k_crc32_u8
 * against zlib's crc32() (which slices several bytes per step). */
#include "bench/lrv_bench.h"
#include "timing/lrv_timing_fixture.h"

#include "k_crc32_u8.h"

#include <stdio.h>
#include <stdlib.h>
#include <zlib.h>

typedef struct {
    uint8_t buf[LRV_BENCH_CRC_BYTES];
    uint32_t lrv, zlib;               /* each implementation's latest result */
} crc_ctx_t;

lrv_status_t lrv_bench_crc_setup(void **ctx)
{
    crc_ctx_t *c;
    uint32_t i;
    if (!ctx)
        return LRV_ERR_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    for (i = 0; i < LRV_BENCH_CRC_BYTES; i++)
        c->buf[i] = (uint8_t)(lrv_fixture_hash32(i) >> 24);
    *ctx = c;
    return LRV_OK;
}

void lrv_bench_crc_teardown(void *ctx)
{
    free(ctx);
}

lrv_status_t lrv_bench_crc_lrv(void *ctx)
{
    crc_ctx_t *c = ctx;
    c->lrv = k_crc32_u8(0, c->buf, LRV_BENCH_CRC_BYTES);
    return LRV_OK;
}

lrv_status_t lrv_bench_crc_zlib(void *ctx)
{
    crc_ctx_t *c = ctx;
    c->zlib = (uint32_t)crc32(0uL, c->buf, (uInt)LRV_BENCH_CRC_BYTES);
    return LRV_OK;
}

lrv_status_t lrv_bench_crc_check(void *ctx, char *note, size_t note_len)
{
    crc_ctx_t *c = ctx;
    if (c->lrv != c->zlib) {
        snprintf(note, note_len, "MISMATCH: lrv 0x%08x, zlib 0x%08x", (unsigned)c->lrv,
                 (unsigned)c->zlib);
        return LRV_ERR_CRC;
    }
    snprintf(note, note_len, "results equal (0x%08x)", (unsigned)c->lrv);
    return LRV_OK;
}
