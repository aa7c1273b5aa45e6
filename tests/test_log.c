/* test_log.c - the lrv log format: round trips, corruption, truncation,
 * versions, bounds, determinism and heap use. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "k_crc32_u8.h"
#include "log/lrv_log.h"
#include "log/lrv_log_filter.h"
#include "lrv_heap_guard.h"

/* Size and FNV-1a hash of test_log_deterministic_golden's log, measured on x86-64. */
#define LOG_GOLDEN_SIZE 53066u
#define LOG_GOLDEN_FNV 0xbdb224710ad9c55dull

/* ---- deterministic content --------------------------------------------- */

static uint32_t rng_next(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13; x ^= x >> 17; x ^= x << 5;
    return *s = x;
}

static void fill(uint8_t *p, size_t n, uint32_t seed)
{
    uint32_t s = seed * 2654435761u + 1u;
    size_t i;
    for (i = 0; i < n; i++) p[i] = (uint8_t)(rng_next(&s) >> 24);
}

/* The record i of a mixed test log, described by what the writer is given. */
typedef struct {
    uint16_t type;
    uint64_t t_ns;
    uint16_t w, h;
    uint8_t eye, res;
    uint8_t left[40 * 30 * 3], right[40 * 30 * 3];
    float depth[40 * 30];
    uint16_t id[40 * 30];
    uint8_t mat[40 * 30], cls[40 * 30];
    lrv_pose_t pose;
    char tag[16], text[300];
    uint32_t tag_len, text_len;
} item_t;

static void make_item(item_t *it, unsigned i)
{
    uint32_t s = i + 7u;
    size_t n, k;
    memset(it, 0, sizeof *it);
    it->type = (uint16_t)(1u + i % 4u);
    it->t_ns = 1000000000ull + 50000000ull * i;
    it->w = (uint16_t)(1 + rng_next(&s) % 40);
    it->h = (uint16_t)(1 + rng_next(&s) % 30);
    it->eye = (uint8_t)(i % 2u);
    it->res = (uint8_t)((i / 2u) % 2u);
    n = (size_t)it->w * it->h;
    fill(it->left, n * 3, i * 3u);
    fill(it->right, n * 3, i * 3u + 1u);
    for (k = 0; k < n; k++) {
        it->depth[k] = (float)(rng_next(&s) % 100000u) * 0.001f;
        it->id[k] = (uint16_t)rng_next(&s);
        it->mat[k] = (uint8_t)rng_next(&s);
        it->cls[k] = (uint8_t)(rng_next(&s) % 3u);
    }
    it->pose.flags = LRV_POSE_F_TRUTH;
    for (k = 0; k < 3; k++) {
        it->pose.truth.pos[k] = 100.0 * i + 0.125 * (double)k;
        it->pose.truth.att[k] = -0.01 * (double)i;
        it->pose.truth.vel[k] = 1.2;
        it->pose.truth.rate[k] = 1e-3 * (double)k;
        it->pose.measured.pos[k] = it->pose.truth.pos[k] + 0.03;
        it->pose.measured.att[k] = 3.14159;
        it->pose.measured.vel[k] = -0.5;
        it->pose.measured.rate[k] = (double)i;
    }
    it->tag_len = (uint32_t)snprintf(it->tag, sizeof it->tag, "note%u", i % 5u);
    it->text_len = rng_next(&s) % 300u;
    for (k = 0; k < it->text_len; k++) it->text[k] = (char)('a' + k % 26u);
}

static lrv_status_t write_item(lrv_log_writer_t *w, const item_t *it)
{
    switch (it->type) {
    case LRV_REC_STEREO: {
        lrv_stereo_frame_t f = { it->eye, it->res, it->w, it->h, (uint32_t)it->t_ns, 0.75f,
                                 it->left, it->right };
        return lrv_log_write_stereo(w, it->t_ns, &f);
    }
    case LRV_REC_POSE:
        return lrv_log_write_pose(w, it->t_ns, &it->pose);
    case LRV_REC_GT: {
        lrv_gt_frame_t g = { it->eye, it->res, it->w, it->h, 42u, it->depth, it->id, it->mat, it->cls };
        return lrv_log_write_gt(w, it->t_ns, &g);
    }
    default: {
        lrv_annotation_t a = { it->tag, it->tag_len, it->text, it->text_len };
        return lrv_log_write_annotation(w, it->t_ns, &a);
    }
    }
}

/* Asserts that rec holds exactly what it was written from. */
static void check_item(const lrv_log_record_t *rec, const item_t *it)
{
    size_t n = (size_t)it->w * it->h;
    assert_int_equal(rec->type, it->type);
    assert_true(rec->t_ns == it->t_ns);
    switch (it->type) {
    case LRV_REC_STEREO: {
        lrv_stereo_frame_t f;
        assert_int_equal(lrv_log_decode_stereo(rec, &f), LRV_OK);
        assert_int_equal(f.width, it->w);
        assert_int_equal(f.height, it->h);
        assert_int_equal(f.eye, it->eye);
        assert_int_equal(f.res, it->res);
        assert_true(f.exposure == 0.75f);
        assert_memory_equal(f.left, it->left, n * 3);
        assert_memory_equal(f.right, it->right, n * 3);
        break;
    }
    case LRV_REC_POSE: {
        lrv_pose_t p;
        memset(&p, 0, sizeof p);   /* padding compares equal too */
        assert_int_equal(lrv_log_decode_pose(rec, &p), LRV_OK);
        assert_memory_equal(&p, &it->pose, sizeof p);
        break;
    }
    case LRV_REC_GT: {
        lrv_gt_frame_t g;
        assert_int_equal(lrv_log_decode_gt(rec, &g), LRV_OK);
        assert_int_equal(g.frame, 42u);
        assert_memory_equal(g.depth_m, it->depth, n * 4);
        assert_memory_equal(g.object_id, it->id, n * 2);
        assert_memory_equal(g.material, it->mat, n);
        assert_memory_equal(g.cls, it->cls, n);
        break;
    }
    default: {
        lrv_annotation_t a;
        assert_int_equal(lrv_log_decode_annotation(rec, &a), LRV_OK);
        assert_int_equal(a.tag_len, it->tag_len);
        assert_int_equal(a.text_len, it->text_len);
        assert_memory_equal(a.tag, it->tag, a.tag_len);
        if (a.text_len) assert_memory_equal(a.text, it->text, a.text_len);
        break;
    }
    }
}

/* ---- in-memory logs ----------------------------------------------------- */

typedef struct {
    uint8_t *data;
    size_t size;
    uint64_t offset[64];   /* record start offsets, for the first 64 records */
    uint64_t end[64];
    unsigned count;
} memlog_t;

static item_t items_a, items_b;   /* large: keep off the stack */

static lrv_log_header_t test_header(void)
{
    lrv_log_header_t h;
    lrv_log_default_rig(&h);
    snprintf(h.description, sizeof h.description, "test_log");
    h.start_ns = 123456789ull;
    return h;
}

/* Writes records 0..n-1 into an in-memory log. */
static void build_log(memlog_t *m, unsigned n, int zstd_level)
{
    lrv_log_header_t h = test_header();
    lrv_log_writer_cfg_t cfg = LRV_LOG_WRITER_CFG_DEFAULT;
    lrv_log_writer_t w;
    char *buf = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&buf, &size);
    unsigned i;
    assert_non_null(f);
    cfg.zstd_level = zstd_level;
    cfg.max_payload = 64u * 1024u;
    memset(m, 0, sizeof *m);
    assert_int_equal(lrv_log_writer_open_stream(&w, f, &h, &cfg), LRV_OK);
    for (i = 0; i < n; i++) {
        if (i < 64) m->offset[i] = w.bytes;
        make_item(&items_a, i);
        assert_int_equal(write_item(&w, &items_a), LRV_OK);
        if (i < 64) m->end[i] = w.bytes;
    }
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    assert_int_equal(fclose(f), 0);
    m->data = (uint8_t *)buf;
    m->size = size;
    m->count = n;
}

static lrv_status_t open_mem(lrv_log_reader_t *r, FILE **f, const uint8_t *data, size_t size, int salvage)
{
    lrv_log_reader_cfg_t cfg = LRV_LOG_READER_CFG_DEFAULT;
    cfg.max_payload = 64u * 1024u;
    cfg.salvage = salvage;
    *f = fmemopen((void *)(uintptr_t)data, size, "rb");
    assert_non_null(*f);
    return lrv_log_reader_open_stream(r, *f, &cfg);
}

/* Reads the whole log; records whose seq matches are checked against their
 * items.  Returns the count of valid records; *errors the bad ones, *first
 * the offset of the first error. */
static unsigned read_all(lrv_log_reader_t *r, unsigned *errors, uint64_t *first, uint32_t *seqs, unsigned cap)
{
    lrv_log_record_t rec;
    lrv_status_t st;
    unsigned ok = 0, guard = 0;
    *errors = 0;
    *first = UINT64_MAX;
    while ((st = lrv_log_next(r, &rec)) != LRV_END) {
        assert_true(++guard < 100000u);
        if (st != LRV_OK) {
            assert_true(st < 0);
            assert_true(strlen(r->err.reason) > 0);
            if (*errors == 0) *first = r->err.offset;
            (*errors)++;
            continue;
        }
        make_item(&items_b, rec.seq);
        check_item(&rec, &items_b);
        if (ok < cap) seqs[ok] = rec.seq;
        ok++;
    }
    return ok;
}

/* ---- tests -------------------------------------------------------------- */

static void test_log_round_trip_1000_mixed(void **state)
{
    memlog_t m, m2;
    lrv_log_reader_t r;
    lrv_log_writer_t w;
    lrv_log_record_t rec;
    lrv_log_header_t h = test_header();
    lrv_log_writer_cfg_t wcfg = LRV_LOG_WRITER_CFG_DEFAULT;
    FILE *f, *out;
    char *buf = NULL;
    size_t size = 0;
    unsigned n = 0;
    lrv_status_t st;
    (void)state;
    build_log(&m, 1000, 3);
    assert_int_equal(open_mem(&r, &f, m.data, m.size, 0), LRV_OK);
    assert_true(r.header_valid);
    assert_string_equal(r.header.description, "test_log");
    assert_memory_equal(&r.header.cam, &h.cam, sizeof h.cam);
    assert_true(r.header.start_ns == 123456789ull);
    /* Copy every record into a second log as raw records: byte-identical. */
    wcfg.max_payload = 64u * 1024u;
    out = open_memstream(&buf, &size);
    assert_int_equal(lrv_log_writer_open_stream(&w, out, &r.header, &wcfg), LRV_OK);
    while ((st = lrv_log_next(&r, &rec)) == LRV_OK) {
        assert_int_equal(rec.seq, n);
        make_item(&items_b, n);
        check_item(&rec, &items_b);
        assert_int_equal(lrv_log_write_payload(&w, rec.type, rec.t_ns, rec.payload, rec.len), LRV_OK);
        n++;
    }
    assert_int_equal(st, LRV_END);
    assert_int_equal(n, 1000);
    assert_true(r.records_bad == 0 && r.seq_gaps == 0);
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    fclose(out);
    m2.data = (uint8_t *)buf;
    m2.size = size;
    assert_int_equal(m2.size, m.size);
    assert_memory_equal(m2.data, m.data, m.size);
    lrv_log_reader_close(&r);
    fclose(f);
    free(m.data);
    free(m2.data);
}

/* FNV-1a, 64 bit.  Not CRC-32: every block of a log ends with its own
 * CRC-32, and the CRC of a message followed by its CRC is a constant, so a
 * CRC of the whole file would only see its layout. */
static uint64_t fnv1a64(const uint8_t *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    size_t i;
    for (i = 0; i < n; i++) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

/* The same content written twice is the same bytes; the golden hash makes
 * the x86-64, aarch64 and i686 builds agree byte for byte, zstd included. */
static void test_log_deterministic_golden(void **state)
{
    memlog_t a, b;
    (void)state;
    build_log(&a, 40, 3);
    build_log(&b, 40, 3);
    assert_int_equal(a.size, b.size);
    assert_memory_equal(a.data, b.data, a.size);
    printf("# golden: size %u fnv1a64 0x%016llx\n", (unsigned)a.size,
           (unsigned long long)fnv1a64(a.data, a.size));
    assert_int_equal(a.size, LOG_GOLDEN_SIZE);
    assert_true(fnv1a64(a.data, a.size) == LOG_GOLDEN_FNV);
    free(a.data);
    free(b.data);
}

/* Full-size LAGR frames: a 512x384 stereo pair and its ground truth. */
static void test_log_full_size_frames(void **state)
{
    enum { W = 512, H = 384, N = W * H };
    static uint8_t left[N * 3], right[N * 3], mat[N], cls[N];
    static float depth[N];
    static uint16_t id[N];
    lrv_log_header_t h = test_header();
    lrv_log_writer_t w;
    lrv_log_reader_t r;
    lrv_log_record_t rec;
    lrv_stereo_frame_t f = { 1, LRV_RES_HIGH, W, H, 7, 1.0f, left, right }, g2;
    lrv_gt_frame_t g = { 1, LRV_RES_HIGH, W, H, 7, depth, id, mat, cls }, gt2;
    char *buf = NULL;
    size_t size = 0, i;
    FILE *out = open_memstream(&buf, &size), *in;
    lrv_log_reader_cfg_t rcfg = LRV_LOG_READER_CFG_DEFAULT;
    (void)state;
    for (i = 0; i < N; i++) {   /* smooth texture, like a rendered image */
        unsigned x = (unsigned)(i % W), y = (unsigned)(i / W);
        left[3 * i] = (uint8_t)(x ^ y); left[3 * i + 1] = (uint8_t)(x + y); left[3 * i + 2] = (uint8_t)y;
        right[3 * i] = (uint8_t)((x + 3) ^ y); right[3 * i + 1] = (uint8_t)(x * 2); right[3 * i + 2] = 9;
        depth[i] = y < 150 ? 0.0f : 400.0f / (float)(y - 149);
        id[i] = (uint16_t)(x / 64); mat[i] = (uint8_t)(y / 48); cls[i] = y < 150 ? LRV_GT_SKY : (uint8_t)(x > 400);
    }
    assert_int_equal(lrv_log_writer_open_stream(&w, out, &h, NULL), LRV_OK);
    assert_int_equal(lrv_log_write_stereo(&w, 5, &f), LRV_OK);
    assert_int_equal(lrv_log_write_gt(&w, 5, &g), LRV_OK);
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    fclose(out);
    in = fmemopen(buf, size, "rb");
    assert_int_equal(lrv_log_reader_open_stream(&r, in, &rcfg), LRV_OK);
    /* Reading allocates nothing after open. */
    lrv_heap_guard_arm();
    assert_int_equal(lrv_log_next(&r, &rec), LRV_OK);
    assert_int_equal(lrv_log_decode_stereo(&rec, &g2), LRV_OK);
    assert_int_equal(lrv_heap_guard_count(), 0);
    lrv_heap_guard_disarm();
    assert_memory_equal(g2.left, left, sizeof left);
    assert_memory_equal(g2.right, right, sizeof right);
    assert_int_equal(lrv_log_next(&r, &rec), LRV_OK);
    assert_int_equal(lrv_log_decode_gt(&rec, &gt2), LRV_OK);
    assert_memory_equal(gt2.depth_m, depth, sizeof depth);
    assert_memory_equal(gt2.cls, cls, sizeof cls);
    assert_int_equal(lrv_log_next(&r, &rec), LRV_END);
    assert_true(lrv_log_reader_mem_bound(&rcfg) < 16u * 1024u * 1024u);
    lrv_log_reader_close(&r);
    fclose(in);
    free(buf);
}

/* Every bit of every byte flipped in turn: the damage is reported, nothing
 * crashes, and every record that does not hold the flipped bit is read
 * intact, in order. */
static void test_log_bit_flip_every_bit(void **state)
{
    memlog_t m;
    uint8_t *copy;
    size_t o;
    unsigned bit, flips = 0;
    (void)state;
    build_log(&m, 8, 3);
    copy = malloc(m.size);
    assert_non_null(copy);
    for (o = 0; o < m.size; o++) {
        for (bit = 0; bit < 8; bit++) {
            lrv_log_reader_t r;
            FILE *f;
            unsigned errors, ok, k, hit = UINT32_MAX, j = 0;
            uint64_t first;
            uint32_t seqs[16];
            lrv_status_t st;
            memcpy(copy, m.data, m.size);
            copy[o] ^= (uint8_t)(1u << bit);
            flips++;
            for (k = 0; k < m.count; k++)
                if (o >= m.offset[k] && o < m.end[k]) hit = k;
            if (o < LRV_LOG_HEADER_BYTES) {
                st = open_mem(&r, &f, copy, m.size, 0);
                assert_true(st == (o < LRV_LOG_MAGIC_BYTES ? LRV_ERR_FORMAT : LRV_ERR_CRC));
                assert_true(strlen(r.err.reason) > 0);
                fclose(f);
                st = open_mem(&r, &f, copy, m.size, 1);
                if (o < LRV_LOG_MAGIC_BYTES) {
                    assert_int_equal(st, LRV_ERR_FORMAT);
                    fclose(f);
                    continue;
                }
                assert_int_equal(st, LRV_OK);
                assert_false(r.header_valid);
            } else {
                assert_int_equal(open_mem(&r, &f, copy, m.size, 0), LRV_OK);
            }
            ok = read_all(&r, &errors, &first, seqs, 16);
            if (hit == UINT32_MAX) {
                assert_int_equal(ok, m.count);
                assert_int_equal(errors, 0);
            } else {
                assert_int_equal(ok, m.count - 1);
                assert_true(errors >= 1);
                assert_true(first == m.offset[hit]);
            }
            for (k = 0; k < m.count; k++)
                if (k != hit) assert_int_equal(seqs[j++], k);
            lrv_log_reader_close(&r);
            fclose(f);
        }
    }
    assert_int_equal(flips, m.size * 8);
    free(copy);
    free(m.data);
}

/* Truncation at every byte offset: refused with a reason while the header is
 * incomplete, then every complete record is read and a partial one reported. */
static void test_log_truncate_every_offset(void **state)
{
    memlog_t m;
    size_t len;
    (void)state;
    build_log(&m, 8, 3);
    for (len = 1; len < m.size; len++) {
        lrv_log_reader_t r;
        FILE *f;
        unsigned errors, ok, k, whole = 0, partial = 0;
        uint64_t first;
        uint32_t seqs[16];
        lrv_status_t st = open_mem(&r, &f, m.data, len, 0);
        if (len < LRV_LOG_MAGIC_BYTES) {
            assert_int_equal(st, LRV_ERR_FORMAT);
            fclose(f);
            continue;
        }
        if (len < LRV_LOG_HEADER_BYTES) {
            assert_int_equal(st, LRV_ERR_TRUNCATED);
            assert_non_null(strstr(r.err.reason, "truncated"));
            fclose(f);
            continue;
        }
        assert_int_equal(st, LRV_OK);
        for (k = 0; k < m.count; k++) {
            if (m.end[k] <= len) whole++;
            else if (m.offset[k] < len) partial++;
        }
        ok = read_all(&r, &errors, &first, seqs, 16);
        assert_int_equal(ok, whole);
        assert_int_equal(errors, partial);
        for (k = 0; k < ok; k++) assert_int_equal(seqs[k], k);
        lrv_log_reader_close(&r);
        fclose(f);
    }
    free(m.data);
}

static const char *tmp_path(const char *name)
{
    static char p[512];
    const char *d = getenv("LRV_TEST_TMP");
    snprintf(p, sizeof p, "%s/%s", d ? d : "/tmp", name);
    return p;
}

static void test_log_zero_length_file(void **state)
{
    lrv_log_reader_t r;
    const char *p = tmp_path("empty.lrv");
    FILE *f = fopen(p, "wb");
    (void)state;
    assert_non_null(f);
    fclose(f);
    assert_int_equal(lrv_log_reader_open(&r, p, NULL), LRV_ERR_FORMAT);
    assert_non_null(strstr(r.err.reason, "empty"));
    assert_int_equal(lrv_log_reader_open(&r, tmp_path("does-not-exist.lrv"), NULL), LRV_ERR_IO);
    assert_non_null(strstr(r.err.reason, "cannot open"));
}

/* A file written by a newer lrv is refused, even in salvage mode. */
static void test_log_newer_version_refused(void **state)
{
    memlog_t m;
    lrv_log_reader_t r;
    FILE *f;
    uint32_t crc;
    (void)state;
    build_log(&m, 4, 3);
    m.data[8] = 2;   /* version 2, header CRC recomputed: a genuine newer file */
    crc = k_crc32_u8(0, m.data, 416);
    m.data[416] = (uint8_t)crc; m.data[417] = (uint8_t)(crc >> 8);
    m.data[418] = (uint8_t)(crc >> 16); m.data[419] = (uint8_t)(crc >> 24);
    assert_int_equal(open_mem(&r, &f, m.data, m.size, 0), LRV_ERR_VERSION);
    assert_non_null(strstr(r.err.reason, "newer"));
    fclose(f);
    assert_int_equal(open_mem(&r, &f, m.data, m.size, 1), LRV_ERR_VERSION);
    fclose(f);
    free(m.data);
}

static void test_log_bad_magic_refused(void **state)
{
    static const uint8_t text[] = "this is not an lrv log at all, just some text of some length";
    lrv_log_reader_t r;
    FILE *f;
    (void)state;
    assert_int_equal(open_mem(&r, &f, text, sizeof text, 1), LRV_ERR_FORMAT);
    assert_non_null(strstr(r.err.reason, "magic"));
    fclose(f);
}

/* Unknown types, inconsistent payloads and records over the reader's bound
 * are reported and skipped; the records around them still read. */
static void test_log_unknown_and_malformed_records(void **state)
{
    lrv_log_header_t h = test_header();
    lrv_log_writer_t w;
    lrv_log_reader_t r;
    lrv_log_record_t rec;
    lrv_log_reader_cfg_t rcfg = LRV_LOG_READER_CFG_DEFAULT;
    static uint8_t big[100000];
    uint8_t junk[40];
    char *buf = NULL;
    size_t size = 0;
    FILE *out = open_memstream(&buf, &size), *in;
    lrv_status_t expect[] = { LRV_OK, LRV_ERR_UNKNOWN_TYPE, LRV_OK, LRV_ERR_FORMAT, LRV_OK,
                              LRV_ERR_SIZE, LRV_OK, LRV_ERR_FORMAT, LRV_OK, LRV_END };
    unsigned i;
    (void)state;
    memset(junk, 7, sizeof junk);
    assert_int_equal(lrv_log_writer_open_stream(&w, out, &h, NULL), LRV_OK);
    make_item(&items_a, 1);   /* a pose */
    assert_int_equal(write_item(&w, &items_a), LRV_OK);
    assert_int_equal(lrv_log_write_record(&w, 99, 1, junk, sizeof junk, 0), LRV_OK);
    assert_int_equal(write_item(&w, &items_a), LRV_OK);
    assert_int_equal(lrv_log_write_record(&w, LRV_REC_STEREO, 2, junk, sizeof junk, 1), LRV_OK);
    assert_int_equal(write_item(&w, &items_a), LRV_OK);
    assert_int_equal(lrv_log_write_record(&w, LRV_REC_ANNOTATION, 3, big, sizeof big, 1), LRV_OK);
    assert_int_equal(write_item(&w, &items_a), LRV_OK);
    junk[0] = 200;            /* annotation tag longer than the payload */
    assert_int_equal(lrv_log_write_record(&w, LRV_REC_ANNOTATION, 4, junk, 10, 0), LRV_OK);
    assert_int_equal(write_item(&w, &items_a), LRV_OK);
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    fclose(out);
    in = fmemopen(buf, size, "rb");
    rcfg.max_payload = 64u * 1024u;
    assert_int_equal(lrv_log_reader_open_stream(&r, in, &rcfg), LRV_OK);
    for (i = 0; i < sizeof expect / sizeof expect[0]; i++) {
        lrv_status_t st = lrv_log_next(&r, &rec);
        assert_int_equal(st, expect[i]);
        if (st == LRV_OK) check_item(&rec, &items_a);
    }
    assert_int_equal(r.records_ok, 5);
    assert_int_equal(r.records_bad, 4);
    lrv_log_reader_close(&r);
    fclose(in);
    free(buf);
}

/* Garbage spliced between records: reported once, nothing after it lost. */
static void test_log_garbage_between_records(void **state)
{
    memlog_t m;
    uint8_t *spliced;
    size_t cut, n = 777;
    lrv_log_reader_t r;
    FILE *f;
    unsigned errors, ok;
    uint64_t first;
    uint32_t seqs[16];
    (void)state;
    build_log(&m, 8, 3);
    cut = (size_t)m.offset[3];
    spliced = malloc(m.size + n);
    assert_non_null(spliced);
    memcpy(spliced, m.data, cut);
    fill(spliced + cut, n, 99);
    memcpy(spliced + cut + n, m.data + cut, m.size - cut);
    assert_int_equal(open_mem(&r, &f, spliced, m.size + n, 0), LRV_OK);
    ok = read_all(&r, &errors, &first, seqs, 16);
    assert_int_equal(ok, 8);
    assert_int_equal(errors, 1);
    assert_true(first == cut);
    assert_true(r.err.skipped == n);
    lrv_log_reader_close(&r);
    fclose(f);
    free(spliced);
    free(m.data);
}

static void test_log_writer_rejects_bad_input(void **state)
{
    lrv_log_header_t h = test_header();
    lrv_log_writer_t w;
    uint8_t px[12] = { 0 };
    char tag[300];
    char *buf = NULL;
    size_t size = 0;
    FILE *out = open_memstream(&buf, &size);
    lrv_stereo_frame_t f = { 0, 0, 2, 2, 0, 1.0f, px, px };
    lrv_annotation_t a = { tag, 256, "x", 1 };
    lrv_log_writer_cfg_t bad = { 0, 1024, 1 };
    (void)state;
    memset(tag, 'a', sizeof tag);
    assert_int_equal(lrv_log_writer_open_stream(&w, out, &h, &bad), LRV_ERR_ARG);
    assert_int_equal(lrv_log_writer_open_stream(NULL, out, &h, NULL), LRV_ERR_ARG);
    assert_int_equal(lrv_log_writer_open_stream(&w, out, &h, NULL), LRV_OK);
    f.eye = 2;
    assert_int_equal(lrv_log_write_stereo(&w, 0, &f), LRV_ERR_RANGE);
    f.eye = 0; f.width = 0;
    assert_int_equal(lrv_log_write_stereo(&w, 0, &f), LRV_ERR_RANGE);
    f.width = 2; f.left = NULL;
    assert_int_equal(lrv_log_write_stereo(&w, 0, &f), LRV_ERR_ARG);
    assert_int_equal(lrv_log_write_annotation(&w, 0, &a), LRV_ERR_RANGE);
    assert_int_equal(lrv_log_write_record(&w, 4, 0, NULL, 5, 0), LRV_ERR_ARG);
    assert_true(w.records == 0);
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    fclose(out);
    assert_int_equal(size, LRV_LOG_HEADER_BYTES);
    free(buf);
}

/* The default rig is SPEC section 2: rotations orthonormal, optical axes
 * yawed +-22 deg and pitched 12 deg down, centres 1 m up, baseline 0.12 m. */
static void test_log_default_rig_geometry(void **state)
{
    lrv_log_header_t h;
    int e, r, i, j, k;
    (void)state;
    lrv_log_default_rig(&h);
    for (e = 0; e < LRV_EYE_COUNT; e++)
        for (r = 0; r < LRV_RES_COUNT; r++) {
            const lrv_cam_calib_t *c = &h.cam[e][r];
            const float *R = c->R_body_cam;
            double yaw = atan2(R[5], R[2]) * 180.0 / 3.14159265358979;
            double pitch = -asin(R[8]) * 180.0 / 3.14159265358979;
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++) {
                    double d = 0;
                    for (k = 0; k < 3; k++) d += (double)R[3 * k + i] * R[3 * k + j];
                    assert_true(fabs(d - (i == j)) < 1e-6);
                }
            assert_true(fabs(yaw - (e == LRV_EYE_LEFT ? 22.0 : -22.0)) < 1e-4);
            assert_true(fabs(pitch - 12.0) < 1e-4);
            assert_true(fabs(c->t_body_cam[2] - 1.0f) < 1e-6);
            assert_true(c->baseline_m == 0.12f);
            assert_int_equal(c->width, r == LRV_RES_HIGH ? 512 : 160);
            assert_true(c->fx == (r == LRV_RES_HIGH ? 390.0f : 122.0f));
        }
}

/* The storage filters are exact on any bytes, including NaN bit patterns. */
static void test_log_filters_are_exact(void **state)
{
    static uint8_t img[37 * 23 * 3], filt[37 * 23 * 3], back[37 * 23 * 3];
    static uint8_t f32[501 * 4], planes[501 * 4], out[501 * 4];
    unsigned k;
    (void)state;
    for (k = 0; k < 20; k++) {
        fill(img, sizeof img, k);
        if (k & 1)   /* smooth images too, where the predictor wins */
            for (size_t i = 0; i < sizeof img; i++) img[i] = (uint8_t)(i / 7 + (img[i] & 3));
        lrv_log_filter_rgb(img, filt, 37, 23);
        memcpy(back, filt, sizeof back);
        lrv_log_unfilter_rgb(back, 37, 23);
        assert_memory_equal(back, img, sizeof img);
        fill(f32, sizeof f32, 100 + k);
        lrv_log_filter_f32(f32, planes, 501);
        lrv_log_unfilter_f32(planes, out, 501);
        assert_memory_equal(out, f32, sizeof f32);
    }
    /* a smooth image filters to small residuals */
    for (k = 0; k < sizeof img; k++) img[k] = (uint8_t)(k % 111);
    lrv_log_filter_rgb(img, filt, 37, 23);
    {
        unsigned small = 0;
        for (k = 3 * 37; k < sizeof img; k++) small += filt[k] <= 1 || filt[k] >= 255;
        assert_true(small > (sizeof img - 3 * 37) * 9 / 10);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_log_round_trip_1000_mixed),
        cmocka_unit_test(test_log_deterministic_golden),
        cmocka_unit_test(test_log_full_size_frames),
        cmocka_unit_test(test_log_bit_flip_every_bit),
        cmocka_unit_test(test_log_truncate_every_offset),
        cmocka_unit_test(test_log_zero_length_file),
        cmocka_unit_test(test_log_newer_version_refused),
        cmocka_unit_test(test_log_bad_magic_refused),
        cmocka_unit_test(test_log_unknown_and_malformed_records),
        cmocka_unit_test(test_log_garbage_between_records),
        cmocka_unit_test(test_log_writer_rejects_bad_input),
        cmocka_unit_test(test_log_default_rig_geometry),
        cmocka_unit_test(test_log_filters_are_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
