/* lrv_npy.h - NumPy .npy files for lrv-dataset: a row-at-a-time writer and a
 * whole-file reader, and the little-endian byte encoders the files (and the
 * tool's hashes) use.
 *
 * Writer.  Format 1.0, C order, one row per lrv_npy_row call; the header is
 * always LRV_NPY_HEADER_BYTES (128) bytes, written first with shape (0, ...)
 * and rewritten in place by lrv_npy_close with the final row count, so a
 * file is complete only after a successful close.  The caller gives rows
 * already encoded (little-endian for multi-byte types: the dtype strings say
 * '<', whatever the host).
 *
 * Reader.  What this writer and numpy.save write: versions 1.0, 2.0, 3.0,
 * C order, dtypes '|u1' ('<u1', 'u1'), '<u4' and '<i2', up to 4 dimensions,
 * at most 2^40 elements.  The data is malloc'd and owned by the caller
 * (free it with lrv_npy_in_free).
 *
 * Errors.  Every function returns 0 on success, -1 on failure, and says why
 * on stderr prefixed "lrv-dataset: " (the one program that links this). */
#ifndef LRV_NPY_H
#define LRV_NPY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define LRV_NPY_HEADER_BYTES 128
#define LRV_NPY_PATH_MAX 4096

/* The element type and the shape after the row count: (n, t[0], .., t[nt-1]). */
typedef struct {
    const char *descr;          /* numpy dtype string: '<i2', '|u1', '<f4', ... */
    size_t elem;                /* bytes of one element */
    int nt;                     /* dimensions after the row count, 0..3 */
    int t[3];                   /* their sizes */
} lrv_npy_type_t;

/* One file being written; caller-owned, filled by lrv_npy_create. */
typedef struct {
    FILE *f;
    char path[LRV_NPY_PATH_MAX];
    lrv_npy_type_t type;
    size_t item_bytes;          /* bytes of one row */
    long n;                     /* rows written */
} lrv_npy_t;

/* Creates (truncates) path, writes the header of an empty array of type;
 * type->descr must outlive a.  On failure a->f may be open: close it. */
int lrv_npy_create(lrv_npy_t *a, const char *path, const lrv_npy_type_t *type);
/* Appends one row of a->item_bytes bytes. */
int lrv_npy_row(lrv_npy_t *a, const void *row);
/* Rewrites the header with the final row count and closes (also after a
 * failed create or row, to release the file). */
int lrv_npy_close(lrv_npy_t *a);

/* A file read whole. */
typedef struct {
    char descr[16];
    int ndim;
    long shape[4];
    long count;                 /* product of shape */
    uint8_t *data;              /* malloc'd, count elements, as stored (little-endian) */
} lrv_npy_in_t;

/* Reads path into a (a->data NULL on failure). */
int lrv_npy_read(const char *path, lrv_npy_in_t *a);
void lrv_npy_in_free(lrv_npy_in_t *a);

/* ---- little-endian encoders ------------------------------------------------ */

static inline void lrv_le_put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static inline void lrv_le_put_u32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (uint8_t)(v >> (8 * i));
}

static inline void lrv_le_put_u64(uint8_t *p, uint64_t v)
{
    for (int i = 0; i < 8; i++) p[i] = (uint8_t)(v >> (8 * i));
}

static inline void lrv_le_put_f32(uint8_t *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    lrv_le_put_u32(p, u);
}

static inline void lrv_le_put_f64(uint8_t *p, double d)
{
    uint64_t u;
    memcpy(&u, &d, 8);
    lrv_le_put_u64(p, u);
}

static inline uint32_t lrv_le_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline int32_t lrv_le_get_s32(const uint8_t *p)
{
    return (int32_t)lrv_le_get_u32(p);
}

static inline int16_t lrv_le_get_s16(const uint8_t *p)
{
    return (int16_t)(uint16_t)((unsigned)p[0] | (unsigned)p[1] << 8);
}

#endif
