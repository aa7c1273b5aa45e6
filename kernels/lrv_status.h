/* lrv_status.h - the project-wide status enum.
 *
 * Every lrv function that can fail returns an lrv_status_t.  Zero is success,
 * negative values are errors, positive values are non-error conditions that a
 * caller must still look at (end of a stream).  Platform code translates OS,
 * file, zstd and DDS errors into these at the boundary; their own error types
 * never reach src/ or kernels/.
 *
 * One status per kind of error, in every kernel and module:
 *   LRV_ERR_ARG    a NULL pointer, overlapping or misaligned buffers
 *   LRV_ERR_SIZE   a dimension, count or length out of its bounds, or a
 *                  buffer (scratch, output capacity) too small
 *   LRV_ERR_RANGE  a parameter or input value outside its domain (a params
 *                  field, a shift, a probability above 1, a non-finite float)
 *   LRV_ERR_STATE  an object used before its successful init
 *   LRV_ERR_UNSUPPORTED  a path or feature this build or CPU does not offer
 * A check for each kind comes in that order (ARG, SIZE, RANGE), so an
 * argument list with several faults gives the same status everywhere.
 */
#ifndef LRV_STATUS_H
#define LRV_STATUS_H

typedef enum {
    LRV_END              =   1,  /* a stream has no more items; not an error */
    LRV_OK               =   0,
    LRV_ERR_ARG          =  -1,  /* NULL pointer or argument out of its domain */
    LRV_ERR_SIZE         =  -2,  /* a buffer or dimension is too small or too large */
    LRV_ERR_RANGE        =  -3,  /* a value outside its representable or legal range */
    LRV_ERR_STATE        =  -4,  /* call not valid in the object's current state */
    LRV_ERR_IO           =  -5,  /* the OS refused a read, write, open or seek */
    LRV_ERR_FORMAT       =  -6,  /* input is not of the expected format (bad magic, bad sync) */
    LRV_ERR_VERSION      =  -7,  /* input is of a newer format version than this code */
    LRV_ERR_CRC          =  -8,  /* checksum mismatch */
    LRV_ERR_TRUNCATED    =  -9,  /* input ends in the middle of an item */
    LRV_ERR_UNKNOWN_TYPE = -10,  /* a well-formed item of a type this code does not know */
    LRV_ERR_CODEC        = -11,  /* compression or decompression failed */
    LRV_ERR_TIMEOUT      = -12,  /* a bounded wait ran out */
    LRV_ERR_NOT_FOUND    = -13,  /* a named thing does not exist */
    LRV_ERR_UNSUPPORTED  = -14   /* this build or CPU cannot do it (a SIMD path it does not offer) */
} lrv_status_t;

/* Short, static, human-readable name of a status ("crc mismatch").  Never NULL. */
const char *lrv_status_str(lrv_status_t s);

#endif
