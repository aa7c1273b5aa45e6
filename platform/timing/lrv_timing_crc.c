/* lrv_timing_crc.c - k_crc32_u8 over 1 MiB of fixed hashed bytes, about the
 * stored size of one compressed 512x384 stereo record (the log writer and
 * reader checksum every record). */
#include "timing/lrv_timing_entries.h"
#include "timing/lrv_timing_fixture.h"

#include "k_crc32_u8.h"

#include <stdlib.h>

#define CRC_BYTES (1024u * 1024u)

typedef struct {
    uint8_t buf[CRC_BYTES];
    uint32_t crc;                     /* the step's result, kept so it is not dead */
} crc_ctx_t;

lrv_status_t lrv_tm_crc32_setup(void **ctx)
{
    crc_ctx_t *c;
    uint32_t i;
    if (!ctx)
        return LRV_ERR_ARG;
    c = malloc(sizeof *c);
    if (!c)
        return LRV_ERR_SIZE;
    for (i = 0; i < CRC_BYTES; i++)
        c->buf[i] = (uint8_t)(lrv_fixture_hash32(i) >> 24);
    c->crc = 0;
    *ctx = c;
    return LRV_OK;
}

lrv_status_t lrv_tm_crc32_step(void *ctx)
{
    crc_ctx_t *c = ctx;
    c->crc = k_crc32_u8(0, c->buf, CRC_BYTES);
    return LRV_OK;
}

void lrv_tm_crc32_teardown(void *ctx)
{
    free(ctx);
}
