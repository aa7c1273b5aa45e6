/* k_crc32_u8.h - CRC-32 (IEEE 802.3, the zlib/PNG/gzip CRC) of a byte buffer.
 *
 * Reflected polynomial 0xEDB88320, initial value and final XOR 0xFFFFFFFF, so
 * k_crc32_u8(0, "123456789", 9) == 0xCBF43926 and the result equals zlib's
 * crc32().  Chaining: pass the previous result as crc to continue a running
 * checksum over several buffers.  Table-driven, one byte per step; pure, no
 * state, the table is const.  Notes: docs/tuning/crc32.md.
 */
#ifndef K_CRC32_U8_H
#define K_CRC32_U8_H

#include <stddef.h>
#include <stdint.h>

/* The CRC of len bytes at data, continuing from crc (0 to start).  The one
 * kernel that returns a value rather than an lrv_status_t: it has no
 * failure mode, and the value chains (k_crc32_u8(k_crc32_u8(0, a, n), b, m)
 * is the CRC of a then b).  len == 0 returns crc unchanged, and so does a
 * NULL data with any len (no bytes are read: a defined result instead of a
 * crash).  No scratch, no allocation, no SIMD paths. */
uint32_t k_crc32_u8(uint32_t crc, const uint8_t *data, size_t len);

#endif
