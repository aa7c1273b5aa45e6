/* lrv_log_read.c - the streaming log reader.
 *
 * The reader holds one record at a time in buffers sized at open, so its
 * memory is bounded by the configuration, never by the file.  A damaged
 * region is reported once, with its offset and reason, and the reader
 * resynchronizes on the next byte position that starts a record whose header
 * CRC holds: every intact record after the damage is still read.  Resync
 * scans from one byte past the bad record's start, never from its claimed
 * end, because a damaged length must not hide the records behind it. */
#include "log/lrv_log.h"
#include "log/lrv_log_bytes.h"
#include "log/lrv_log_internal.h"
#include "k_crc32_u8.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <zstd.h>

#define SCAN_CHUNK 65536u
/* Upper bound of a zstd decompression context (ZSTD_sizeof_DCtx is ~95 KiB
 * for zstd 1.5 single-shot use; the tests check this bound). */
#define LRV_LOG_DCTX_BOUND (256u * 1024u)

static void set_err(lrv_log_reader_t *r, lrv_status_t st, uint64_t off, const char *fmt, ...)
{
    va_list ap;
    r->err.status = st;
    r->err.offset = off;
    r->err.skipped = 0;
    va_start(ap, fmt);
    vsnprintf(r->err.reason, sizeof r->err.reason, fmt, ap);
    va_end(ap);
}

static int seek_to(lrv_log_reader_t *r, uint64_t off)
{
    return fseeko(r->f, (off_t)off, SEEK_SET) == 0;
}

/* Reads up to n bytes at off; returns the count read. */
static size_t read_at(lrv_log_reader_t *r, uint64_t off, uint8_t *buf, size_t n)
{
    if (off >= r->file_size || !seek_to(r, off))
        return 0;
    return fread(buf, 1, n, r->f);
}

static int header_ok(const uint8_t *h)
{
    return get_u32(h) == LRV_REC_SYNC && get_u32(h + 28) == k_crc32_u8(0, h, 28);
}

/* Offset of the first valid record header at or after from, or file_size.
 * Reads in SCAN_CHUNK pieces through r->stored (free between records); each
 * step advances by at least one byte, so it ends after file_size steps. */
static uint64_t find_header(lrv_log_reader_t *r, uint64_t from)
{
    uint64_t off = from;
    while (off + LRV_REC_HEAD_BYTES <= r->file_size) {
        size_t got = read_at(r, off, r->stored, SCAN_CHUNK), i;
        if (got < LRV_REC_HEAD_BYTES)
            break;
        for (i = 0; i + LRV_REC_HEAD_BYTES <= got; i++) {
            const uint8_t *p = memchr(r->stored + i, 0x4c, got - LRV_REC_HEAD_BYTES + 1 - i);
            if (!p)
                break;
            i = (size_t)(p - r->stored);
            if (header_ok(p))
                return off + i;
        }
        /* Restart where a header could begin that did not fit in this chunk. */
        off += got - LRV_REC_HEAD_BYTES + 1;
    }
    return r->file_size;
}

/* Reports the damaged region starting at bad and moves to the next header. */
static lrv_status_t resync(lrv_log_reader_t *r, lrv_status_t st, uint64_t bad)
{
    uint64_t next = find_header(r, bad + 1);
    r->err.status = st;
    r->err.offset = bad;
    r->err.skipped = next - bad;
    r->pos = next;
    r->records_bad++;
    return st;
}

static void reader_free(lrv_log_reader_t *r)
{
    free(r->stored);
    free(r->raw);
    ZSTD_freeDCtx((ZSTD_DCtx *)r->dctx);
    r->stored = r->raw = NULL;
    r->dctx = NULL;
}

size_t lrv_log_reader_mem_bound(const lrv_log_reader_cfg_t *cfg)
{
    static const lrv_log_reader_cfg_t def = LRV_LOG_READER_CFG_DEFAULT;
    const lrv_log_reader_cfg_t *c = cfg ? cfg : &def;
    size_t stored = ZSTD_compressBound(c->max_payload) + 4u;
    if (stored < SCAN_CHUNK) stored = SCAN_CHUNK;
    return sizeof(lrv_log_reader_t) + stored + c->max_payload + LRV_LOG_DCTX_BOUND;
}

lrv_status_t lrv_log_reader_open_stream(lrv_log_reader_t *r, FILE *f, const lrv_log_reader_cfg_t *cfg)
{
    static const lrv_log_reader_cfg_t def = LRV_LOG_READER_CFG_DEFAULT;
    uint8_t head[LRV_LOG_HEADER_BYTES];
    char why[sizeof r->err.reason];
    size_t got;
    off_t end;
    lrv_status_t st;
    if (!r || !f)
        return LRV_ERR_ARG;
    memset(r, 0, sizeof *r);
    r->cfg = cfg ? *cfg : def;
    r->f = f;
    if (r->cfg.max_payload == 0) {
        set_err(r, LRV_ERR_ARG, 0, "reader configured with max_payload 0");
        return LRV_ERR_ARG;
    }
    if (fseeko(f, 0, SEEK_END) != 0 || (end = ftello(f)) < 0 || fseeko(f, 0, SEEK_SET) != 0) {
        set_err(r, LRV_ERR_IO, 0, "log is not a seekable file");
        return LRV_ERR_IO;
    }
    r->file_size = (uint64_t)end;
    if (r->file_size == 0) {
        set_err(r, LRV_ERR_FORMAT, 0, "empty file (0 bytes): not an lrv log");
        return LRV_ERR_FORMAT;
    }
    got = fread(head, 1, sizeof head, f);
    if (got < LRV_LOG_MAGIC_BYTES || memcmp(head, LRV_LOG_MAGIC, LRV_LOG_MAGIC_BYTES) != 0) {
        set_err(r, LRV_ERR_FORMAT, 0, "not an lrv log: bad magic");
        return LRV_ERR_FORMAT;
    }
    if (got < sizeof head && !r->cfg.salvage) {
        set_err(r, LRV_ERR_TRUNCATED, got, "file header truncated: %u of %u bytes",
                (unsigned)got, (unsigned)LRV_LOG_HEADER_BYTES);
        return LRV_ERR_TRUNCATED;
    }
    st = got < sizeof head ? LRV_ERR_TRUNCATED : lrv_log_header_decode(head, &r->header, why, sizeof why);
    if (st == LRV_ERR_VERSION || (st != LRV_OK && !r->cfg.salvage)) {
        set_err(r, st, 0, "%s", why);
        return st;
    }
    r->stored_cap = ZSTD_compressBound(r->cfg.max_payload) + 4u;
    if (r->stored_cap < SCAN_CHUNK) r->stored_cap = SCAN_CHUNK;
    r->stored = malloc(r->stored_cap);
    r->raw = malloc(r->cfg.max_payload);
    r->dctx = ZSTD_createDCtx();
    if (!r->stored || !r->raw || !r->dctx) {
        reader_free(r);
        set_err(r, LRV_ERR_SIZE, 0, "cannot allocate the reader's %u-byte buffers",
                (unsigned)lrv_log_reader_mem_bound(&r->cfg));
        return LRV_ERR_SIZE;
    }
    if (st == LRV_OK) {
        r->header_valid = 1;
        r->pos = LRV_LOG_HEADER_BYTES;
    } else {
        /* Salvage: keep the error for the caller, find the first record. */
        if (st == LRV_ERR_TRUNCATED)
            snprintf(why, sizeof why, "file header truncated: %u of %u bytes",
                     (unsigned)got, (unsigned)LRV_LOG_HEADER_BYTES);
        set_err(r, st, 0, "%s; salvaging records", why);
        r->pos = find_header(r, LRV_LOG_MAGIC_BYTES);
    }
    return LRV_OK;
}

lrv_status_t lrv_log_reader_open(lrv_log_reader_t *r, const char *path, const lrv_log_reader_cfg_t *cfg)
{
    FILE *f;
    lrv_status_t st;
    if (!r || !path)
        return LRV_ERR_ARG;
    f = fopen(path, "rb");
    if (!f) {
        memset(r, 0, sizeof *r);
        set_err(r, LRV_ERR_IO, 0, "cannot open %.150s", path);
        return LRV_ERR_IO;
    }
    st = lrv_log_reader_open_stream(r, f, cfg);
    if (st != LRV_OK) {
        fclose(f);
        r->f = NULL;
        return st;
    }
    r->own_file = 1;
    return LRV_OK;
}

lrv_status_t lrv_log_next(lrv_log_reader_t *r, lrv_log_record_t *rec)
{
    uint8_t h[LRV_REC_HEAD_BYTES];
    uint64_t off;
    size_t got, need;
    uint32_t stored_len, raw_len, crc;
    uint16_t type, flags;
    lrv_status_t st;
    if (!r || !rec || !r->f || !r->stored)
        return LRV_ERR_ARG;
    memset(rec, 0, sizeof *rec);
    off = r->pos;
    if (off >= r->file_size)
        return LRV_END;
    got = read_at(r, off, h, sizeof h);
    if (got < sizeof h) {
        set_err(r, LRV_ERR_TRUNCATED, off, "record header truncated at end of file: %u of %u bytes",
                (unsigned)got, (unsigned)LRV_REC_HEAD_BYTES);
        r->err.skipped = r->file_size - off;
        r->pos = r->file_size;
        r->records_bad++;
        return LRV_ERR_TRUNCATED;
    }
    if (!header_ok(h)) {
        set_err(r, LRV_ERR_FORMAT, off, get_u32(h) != LRV_REC_SYNC
                ? "no record sync word" : "record header CRC mismatch");
        return resync(r, LRV_ERR_FORMAT, off);
    }
    type = get_u16(h + 4);
    flags = get_u16(h + 6);
    stored_len = get_u32(h + 8);
    raw_len = get_u32(h + 12);
    if (raw_len > r->cfg.max_payload || (uint64_t)stored_len + 4u > r->stored_cap) {
        set_err(r, LRV_ERR_SIZE, off, "%s record of %u bytes (stored %u) is over this reader's "
                "bound of %u", lrv_rec_type_name(type), (unsigned)raw_len, (unsigned)stored_len,
                (unsigned)r->cfg.max_payload);
        return resync(r, LRV_ERR_SIZE, off);
    }
    need = (size_t)stored_len + 4u;
    got = read_at(r, off + LRV_REC_HEAD_BYTES, r->stored, need);
    if (got < need) {
        set_err(r, LRV_ERR_TRUNCATED, off, "%s record seq %u truncated: %u of %u bytes",
                lrv_rec_type_name(type), (unsigned)get_u32(h + 16),
                (unsigned)(got + LRV_REC_HEAD_BYTES), (unsigned)(need + LRV_REC_HEAD_BYTES));
        return resync(r, LRV_ERR_TRUNCATED, off);
    }
    crc = k_crc32_u8(k_crc32_u8(0, h, sizeof h), r->stored, stored_len);
    if (crc != get_u32(r->stored + stored_len)) {
        set_err(r, LRV_ERR_CRC, off, "%s record seq %u: CRC mismatch", lrv_rec_type_name(type),
                (unsigned)get_u32(h + 16));
        return resync(r, LRV_ERR_CRC, off);
    }
    /* From here the record is intact: a problem with it is the writer's, and
     * the next record starts right after it. */
    r->pos = off + LRV_REC_FRAMING + stored_len;
    if (type == 0 || type > LRV_REC_TYPE_MAX) {
        set_err(r, LRV_ERR_UNKNOWN_TYPE, off, "unknown record type %u (seq %u), skipped",
                (unsigned)type, (unsigned)get_u32(h + 16));
        r->records_bad++;
        return LRV_ERR_UNKNOWN_TYPE;
    }
    if (flags & LRV_REC_F_ZSTD) {
        size_t n = ZSTD_decompressDCtx((ZSTD_DCtx *)r->dctx, r->raw, r->cfg.max_payload,
                                       r->stored, stored_len);
        if (ZSTD_isError(n) || n != raw_len) {
            set_err(r, LRV_ERR_CODEC, off, "%s record seq %u: zstd: %s", lrv_rec_type_name(type),
                    (unsigned)get_u32(h + 16),
                    ZSTD_isError(n) ? ZSTD_getErrorName(n) : "decompressed length differs");
            r->records_bad++;
            return LRV_ERR_CODEC;
        }
        rec->payload = r->raw;
    } else {
        if (raw_len != stored_len) {
            set_err(r, LRV_ERR_FORMAT, off, "uncompressed record with stored %u != raw %u bytes",
                    (unsigned)stored_len, (unsigned)raw_len);
            r->records_bad++;
            return LRV_ERR_FORMAT;
        }
        memcpy(r->raw, r->stored, stored_len);  /* aligned for the typed views */
        rec->payload = r->raw;
    }
    if (flags & LRV_REC_F_FILTER) {
        /* r->stored has been consumed: it is the scratch of the unfilter */
        st = lrv_log_unfilter_payload(type, r->raw, raw_len, r->stored, r->stored_cap);
        if (st != LRV_OK) {
            set_err(r, LRV_ERR_FORMAT, off, "%s record seq %u: filtered payload of %u bytes does not "
                    "match its image size", lrv_rec_type_name(type), (unsigned)get_u32(h + 16),
                    (unsigned)raw_len);
            memset(rec, 0, sizeof *rec);
            r->records_bad++;
            return LRV_ERR_FORMAT;
        }
    }
    {
        char why[160];
        st = lrv_log_validate_payload(type, rec->payload, raw_len, why, sizeof why);
        if (st != LRV_OK) {
            set_err(r, st, off, "%s record seq %u: %s", lrv_rec_type_name(type),
                    (unsigned)get_u32(h + 16), why);
            memset(rec, 0, sizeof *rec);
            r->records_bad++;
            return st;
        }
    }
    rec->type = type;
    rec->flags = flags;
    rec->seq = get_u32(h + 16);
    rec->t_ns = get_u64(h + 20);
    rec->offset = off;
    rec->stored_len = stored_len;
    rec->len = raw_len;
    if (r->have_seq) {
        uint32_t step = rec->seq - r->last_seq;   /* modulo 2^32: wrap-safe */
        if (step > 1u && step < 0x80000000u)
            r->seq_gaps += step - 1u;
    }
    r->have_seq = 1;
    r->last_seq = rec->seq;
    r->records_ok++;
    return LRV_OK;
}

void lrv_log_reader_close(lrv_log_reader_t *r)
{
    if (!r)
        return;
    if (r->f && r->own_file)
        fclose(r->f);
    r->f = NULL;
    reader_free(r);
}
