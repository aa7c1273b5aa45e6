/* lrv_timing_selftest.c - entries that check the harness counts the step
 * and nothing else.  Both steps CRC a prefix of a fixed buffer, N and 2N
 * bytes; setup and teardown each CRC the whole buffer, 32 times the larger
 * step.  If callgrind's count is the step alone, Ir(2N) / Ir(N) is 2 within
 * the few instructions of the call; were setup or teardown counted, the
 * ratio would be near 1. */
#include "timing/lrv_timing.h"
#include "timing/lrv_timing_fixture.h"

#include "k_crc32_u8.h"

#include <stdlib.h>

#define ST_N     (64u * 1024u)
#define ST_BYTES (64u * ST_N)

typedef struct {
    uint8_t buf[ST_BYTES];
    volatile uint32_t crc;
} selftest_ctx_t;

static lrv_status_t st_setup(void **ctx)
{
    selftest_ctx_t *c;
    uint32_t i;
    if (!ctx)
        return LRV_ERR_ARG;
    c = malloc(sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    for (i = 0; i < ST_BYTES; i++)
        c->buf[i] = (uint8_t)i ^ (uint8_t)(i >> 9);
    c->crc = k_crc32_u8(0, c->buf, ST_BYTES);
    *ctx = c;
    return LRV_OK;
}

static lrv_status_t st_step_n(void *ctx)
{
    selftest_ctx_t *c = ctx;
    c->crc = k_crc32_u8(0, c->buf, ST_N);
    return LRV_OK;
}

static lrv_status_t st_step_2n(void *ctx)
{
    selftest_ctx_t *c = ctx;
    c->crc = k_crc32_u8(0, c->buf, 2u * ST_N);
    return LRV_OK;
}

static void st_teardown(void *ctx)
{
    selftest_ctx_t *c = ctx;
    c->crc = k_crc32_u8(c->crc, c->buf, ST_BYTES);
    free(c);
}

const lrv_timing_entry_t lrv_timing_selftest[2] = {
    { "selftest_crc_64k",  LRV_LOOP_FAST, 20, "CRC of 64 KiB (harness check)",
      st_setup, st_step_n,  st_teardown, NULL },
    { "selftest_crc_128k", LRV_LOOP_FAST, 20, "CRC of 128 KiB (harness check)",
      st_setup, st_step_2n, st_teardown, NULL },
};
