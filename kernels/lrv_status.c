/* lrv_status.c - names of the status codes. */
#include "lrv_status.h"

const char *lrv_status_str(lrv_status_t s)
{
    switch (s) {
    case LRV_END:              return "end of stream";
    case LRV_OK:               return "ok";
    case LRV_ERR_ARG:          return "invalid argument";
    case LRV_ERR_SIZE:         return "size out of bounds";
    case LRV_ERR_RANGE:        return "value out of range";
    case LRV_ERR_STATE:        return "invalid state";
    case LRV_ERR_IO:           return "i/o error";
    case LRV_ERR_FORMAT:       return "bad format";
    case LRV_ERR_VERSION:      return "unsupported version";
    case LRV_ERR_CRC:          return "crc mismatch";
    case LRV_ERR_TRUNCATED:    return "truncated";
    case LRV_ERR_UNKNOWN_TYPE: return "unknown type";
    case LRV_ERR_CODEC:        return "codec error";
    case LRV_ERR_TIMEOUT:      return "timeout";
    case LRV_ERR_NOT_FOUND:    return "not found";
    case LRV_ERR_UNSUPPORTED:  return "not supported by this build or cpu";
    }
    return "unknown status";
}
