/* k_crc32_u8.h - CRC-32 (IEEE 802.3, the zlib/PNG/gzip CRC) of a byte buffer.
 *
 * Reflected polynomial 0xEDB88320, initial value and final XOR 0xFFFFFFFF, so
 * k_crc32_u8(0, "123456789", 9) == 0xCBF43926 and the result equals zlib's
 * crc32().  Chaining: pass the previous result as crc to continue a running
 * checksum over several buffers.  Table-driven, one byte per step; pure, no
 * state, the table is const.
 */
#ifndef K_CRC32_U8_H
#define K_CRC32_U8_H

#include <stddef.h>
#include <stdint.h>

uint32_t k_crc32_u8(uint32_t crc, const uint8_t *data, size_t len);

#endif
