/* lrv_log_internal.h - functions shared inside platform/log/ only. */
#ifndef LRV_LOG_INTERNAL_H
#define LRV_LOG_INTERNAL_H

#include "log/lrv_log.h"

void lrv_log_header_encode(const lrv_log_header_t *h, uint8_t out[LRV_LOG_HEADER_BYTES]);
/* Checks magic, CRC, version and length, in that order; why gets a sentence. */
lrv_status_t lrv_log_header_decode(const uint8_t in[LRV_LOG_HEADER_BYTES], lrv_log_header_t *h,
                                   char *why, size_t why_len);
/* Checks a decompressed payload of a known type for internal consistency. */
lrv_status_t lrv_log_validate_payload(uint16_t type, const uint8_t *p, uint32_t len,
                                      char *why, size_t why_len);

/* Filters a typed payload for storage (stereo: RGB planes, GT: depth plane)
 * from in to out (same length); returns 1 if the type has a filter, else 0
 * and out untouched. */
int lrv_log_filter_payload(uint16_t type, const uint8_t *in, uint8_t *out, uint32_t len);
/* Undoes it in place, with scratch of at least len bytes; LRV_ERR_FORMAT if
 * the payload's head does not describe its length. */
lrv_status_t lrv_log_unfilter_payload(uint16_t type, uint8_t *io, uint32_t len, uint8_t *scratch, size_t cap);

#endif
