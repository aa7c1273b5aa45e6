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

#endif
