/* lrv_log.h - the lrv log: the recording format for everything the robot and
 * the simulator produce.
 *
 * A log is a file header followed by a stream of records.  All integers are
 * little-endian, floats are IEEE-754 binary32/binary64 bit patterns stored as
 * little-endian integers, so a log written on any target reads the same on
 * every other.
 *
 * File header (LRV_LOG_HEADER_BYTES = 420 bytes, version 1):
 *     0  magic "\x89LRVLOG\n"          8 bytes
 *     8  u16 version                    LRV_LOG_VERSION
 *    10  u16 reserved (0)
 *    12  u32 header_len                 bytes of the whole header, CRC included
 *    16  u32 flags                      LRV_LOG_F_*
 *    20  u32 reserved (0)
 *    24  u64 start_ns                   writer's clock when the log started
 *    32  char rig[32]                   NUL-padded rig name
 *    64  char description[64]           NUL-padded free text (world, seed, ...)
 *   128  4 x camera calibration, 72 bytes each, [eye][res] order (see below)
 *   416  u32 CRC-32 of bytes 0..415
 *
 * Camera calibration (72 bytes): u16 width, u16 height, f32 fx, fy, cx, cy
 * (pixels, rectified pinhole; the same for both cameras of the pair), f32
 * baseline (m, left to right optical centre along the camera x axis),
 * f32 R[9] (row-major rotation camera -> body), f32 t[3] (left optical centre
 * in the body frame, m).
 *
 * Record (36 bytes of framing around the payload):
 *     0  u32 sync 0x5256524c ("LRVR" in file order)
 *     4  u16 type                        lrv_rec_type_t
 *     6  u16 flags                       LRV_REC_F_ZSTD: payload is one zstd frame;
 *                                        LRV_REC_F_FILTER: its image and depth planes
 *                                        were predicted first (lrv_log_filter.h)
 *     8  u32 stored_len                  payload bytes as stored
 *    12  u32 raw_len                     payload bytes after decompression
 *    16  u32 seq                         writer's record counter, from 0
 *    20  u64 t_ns                        timestamp of the data, ns
 *    28  u32 header CRC-32 of bytes 0..27
 *    32  payload                         stored_len bytes
 *    32+stored_len  u32 CRC-32 of bytes 0 .. 31+stored_len (header and payload)
 * The header CRC lets a reader trust a record's length before reading it; the
 * sync word lets it find the next record after damage.
 *
 * Frames.  Body frame: origin on the ground under the vehicle centre, x
 * forward, y left, z up.  Camera frame: x right, y down, z along the optical
 * axis.  World frame: x east, y north, z up, metres.  Attitude: roll, pitch,
 * yaw in radians (Z-Y-X), yaw counter-clockwise from east.
 *
 * Ownership.  Writers and readers are caller-owned structs.  Opening one
 * allocates its fixed buffers once (init); writing and reading records never
 * allocate afterwards.  The reader's memory bound is
 * lrv_log_reader_mem_bound(cfg), whatever the file.
 */
#ifndef LRV_LOG_H
#define LRV_LOG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "lrv_status.h"

#define LRV_LOG_MAGIC        "\x89LRVLOG\n"
#define LRV_LOG_MAGIC_BYTES  8u
#define LRV_LOG_VERSION      1u
#define LRV_LOG_HEADER_BYTES 420u
#define LRV_LOG_CALIB_BYTES  72u
#define LRV_REC_SYNC         0x5256524cu
#define LRV_REC_HEAD_BYTES   32u      /* framing before the payload */
#define LRV_REC_FRAMING      36u      /* framing before and after the payload */
#define LRV_REC_F_ZSTD       0x0001u
#define LRV_REC_F_FILTER     0x0002u  /* image/depth planes predicted before zstd (lrv_log_filter.h) */

/* Largest decompressed payload the default reader and writer accept: a
 * 512x384 ground-truth record is 1.57 MB, a stereo pair 1.18 MB. */
#define LRV_LOG_MAX_PAYLOAD  (4u * 1024u * 1024u)
#define LRV_LOG_MAX_WIDTH    2048u
#define LRV_LOG_MAX_HEIGHT   2048u

/* Fixed parts of the typed payloads (layouts below). */
#define LRV_STEREO_HEAD      16u
#define LRV_GT_HEAD          16u
#define LRV_POSE_BYTES       200u

enum { LRV_EYE_LEFT = 0, LRV_EYE_RIGHT = 1, LRV_EYE_COUNT = 2 };
enum { LRV_RES_HIGH = 0, LRV_RES_LOW = 1, LRV_RES_COUNT = 2 }; /* 512x384, 160x120 */

typedef enum {
    LRV_REC_STEREO     = 1,  /* one eye's rectified left+right RGB pair */
    LRV_REC_POSE       = 2,  /* vehicle pose, true and measured */
    LRV_REC_GT         = 3,  /* ground-truth layers of one eye's left view */
    LRV_REC_ANNOTATION = 4,  /* free-form tagged text */
    LRV_REC_TYPE_MAX   = 4
} lrv_rec_type_t;

/* Ground-truth class per pixel. */
enum {
    LRV_GT_TRAVERSABLE = 0,
    LRV_GT_LETHAL      = 1,
    LRV_GT_SKY         = 2,
    LRV_GT_UNKNOWN     = 255
};

typedef struct {
    uint16_t width, height;
    float fx, fy, cx, cy;
    float baseline_m;
    float R_body_cam[9];
    float t_body_cam[3];
} lrv_cam_calib_t;

typedef struct {
    uint16_t version;                 /* set by the reader; the writer writes LRV_LOG_VERSION */
    uint32_t flags;
    uint64_t start_ns;
    char rig[32];                     /* NUL-terminated */
    char description[64];             /* NUL-terminated */
    lrv_cam_calib_t cam[LRV_EYE_COUNT][LRV_RES_COUNT];
} lrv_log_header_t;

/* LRV_REC_STEREO payload: 16-byte head (u8 eye, u8 res, u16 reserved,
 * u16 width, u16 height, u32 frame, f32 exposure) then left RGB then right
 * RGB, each width*height*3 bytes, row-major, top row first. */
typedef struct {
    uint8_t eye, res;
    uint16_t width, height;
    uint32_t frame;                   /* frame counter of this eye and resolution */
    float exposure;                   /* relative exposure the images were taken at */
    const uint8_t *left, *right;      /* width*height*3 bytes each */
} lrv_stereo_frame_t;

/* One pose estimate.  pos in the world frame (m), att roll/pitch/yaw (rad),
 * vel in the world frame (m/s), rate = body angular rates (rad/s). */
typedef struct {
    double pos[3], att[3], vel[3], rate[3];
} lrv_pose_state_t;

#define LRV_POSE_F_TRUTH 0x1u         /* truth is valid (simulated logs) */
/* LRV_REC_POSE payload: u32 flags, u32 reserved, then truth and measured as
 * 12 f64 each (pos, att, vel, rate): 200 bytes. */
typedef struct {
    uint32_t flags;
    lrv_pose_state_t truth, measured;
} lrv_pose_t;

/* LRV_REC_GT payload: 16-byte head (u8 eye, u8 res, u16 reserved, u16 width,
 * u16 height, u32 frame, u32 reserved) then, per pixel of the left view:
 * f32 depth (m along the optical axis, 0 = no surface), u16 object id
 * (0 = none/terrain), u8 material id, u8 class (LRV_GT_*), as four planes. */
typedef struct {
    uint8_t eye, res;
    uint16_t width, height;
    uint32_t frame;
    const float *depth_m;             /* width*height */
    const uint16_t *object_id;        /* width*height */
    const uint8_t *material;          /* width*height */
    const uint8_t *cls;               /* width*height */
} lrv_gt_frame_t;

/* LRV_REC_ANNOTATION payload: u8 tag length, tag bytes, then text bytes. */
#define LRV_ANNOT_MAX_TAG 255u
typedef struct {
    const char *tag;  uint32_t tag_len;
    const char *text; uint32_t text_len;
} lrv_annotation_t;

/* ---- writer ---------------------------------------------------------------- */

typedef struct {
    int zstd_level;                   /* 1..19, ground truth and raw records */
    uint32_t max_payload;             /* largest raw payload accepted */
    int image_zstd_level;             /* 1..19, filtered camera images: their Paeth
                                       * residuals are noise-like, and level 1 codes
                                       * them closest to their entropy (level 3's
                                       * short matches cost more than they save) */
} lrv_log_writer_cfg_t;

#define LRV_LOG_WRITER_CFG_DEFAULT { 3, LRV_LOG_MAX_PAYLOAD, 1 }

typedef struct {
    FILE *f;
    int own_file;
    lrv_log_writer_cfg_t cfg;
    uint32_t seq;                     /* next record's sequence number */
    uint64_t bytes;                   /* bytes written so far */
    uint64_t records;
    uint8_t *raw;                     /* cfg.max_payload bytes: payload assembly */
    uint8_t *filt;                    /* cfg.max_payload bytes: filtered payload */
    uint8_t *stored;                  /* compress bound of max_payload: zstd output */
    size_t stored_cap;
    void *cctx;                       /* ZSTD_CCtx, created at open */
    lrv_status_t failed;              /* sticky: first write error */
} lrv_log_writer_t;

/* Creates (truncates) path and writes the file header.  On error nothing is
 * left open.  open_stream takes an already open binary stream (not closed by
 * the writer). */
lrv_status_t lrv_log_writer_open(lrv_log_writer_t *w, const char *path,
                                 const lrv_log_header_t *hdr, const lrv_log_writer_cfg_t *cfg);
lrv_status_t lrv_log_writer_open_stream(lrv_log_writer_t *w, FILE *f,
                                        const lrv_log_header_t *hdr, const lrv_log_writer_cfg_t *cfg);
lrv_status_t lrv_log_write_stereo(lrv_log_writer_t *w, uint64_t t_ns, const lrv_stereo_frame_t *fr);
lrv_status_t lrv_log_write_pose(lrv_log_writer_t *w, uint64_t t_ns, const lrv_pose_t *p);
lrv_status_t lrv_log_write_gt(lrv_log_writer_t *w, uint64_t t_ns, const lrv_gt_frame_t *gt);
lrv_status_t lrv_log_write_annotation(lrv_log_writer_t *w, uint64_t t_ns, const lrv_annotation_t *a);
/* A typed payload (stereo, pose, ground truth, annotation) encoded as the
 * typed writers encode it: validated, then images and depth filtered and
 * compressed.  Writing back what a reader returned reproduces the record. */
lrv_status_t lrv_log_write_payload(lrv_log_writer_t *w, uint16_t type, uint64_t t_ns,
                                   const uint8_t *payload, uint32_t len);
/* Any record type, payload as given (compress: store it as a zstd frame). */
lrv_status_t lrv_log_write_record(lrv_log_writer_t *w, uint16_t type, uint64_t t_ns,
                                  const uint8_t *payload, uint32_t len, int compress);
/* Flushes and closes; returns the first error of the writer's life, if any. */
lrv_status_t lrv_log_writer_close(lrv_log_writer_t *w);

/* ---- reader ---------------------------------------------------------------- */

typedef struct {
    uint32_t max_payload;             /* records with a larger payload are reported and skipped */
    int salvage;                      /* open a file whose header CRC fails, calibration untrusted */
} lrv_log_reader_cfg_t;

#define LRV_LOG_READER_CFG_DEFAULT { LRV_LOG_MAX_PAYLOAD, 0 }

/* What was wrong and where: one per bad record or header. */
typedef struct {
    lrv_status_t status;
    uint64_t offset;                  /* byte offset of the bad item in the file */
    uint64_t skipped;                 /* bytes passed over to reach the next valid record */
    char reason[192];
} lrv_log_error_t;

typedef struct {
    uint16_t type, flags;
    uint32_t seq;
    uint64_t t_ns;
    uint64_t offset;                  /* byte offset of the record's sync word */
    uint32_t stored_len;
    uint32_t len;                     /* decompressed payload length */
    const uint8_t *payload;           /* decompressed payload; valid until the next call */
} lrv_log_record_t;

typedef struct {
    FILE *f;
    int own_file;
    lrv_log_reader_cfg_t cfg;
    lrv_log_header_t header;
    int header_valid;                 /* 0: salvage-opened with a bad header */
    uint64_t pos;                     /* offset of the next record to parse */
    uint64_t file_size;
    uint8_t *stored;                  /* stored bytes of one record (payload + CRC) */
    size_t stored_cap;
    uint8_t *raw;                     /* decompressed payload */
    void *dctx;                       /* ZSTD_DCtx, created at open */
    lrv_log_error_t err;              /* the most recent error */
    uint64_t records_ok, records_bad;
    int have_seq;
    uint32_t last_seq;
    uint64_t seq_gaps;                /* records missing according to seq */
} lrv_log_reader_t;

/* Opens path and reads the header.  Refuses (and leaves nothing open) a file
 * that is empty, has a wrong magic, is of a newer version, or, unless
 * cfg->salvage, has a header whose CRC fails; r->err says why. */
lrv_status_t lrv_log_reader_open(lrv_log_reader_t *r, const char *path, const lrv_log_reader_cfg_t *cfg);
/* The same on an open, seekable binary stream (not closed by the reader). */
lrv_status_t lrv_log_reader_open_stream(lrv_log_reader_t *r, FILE *f, const lrv_log_reader_cfg_t *cfg);
/* Next valid record into *rec: LRV_OK, LRV_END at the end of the file, or a
 * negative status for a bad, truncated or unknown record, described in
 * r->err; the reader has then already moved past it, so calling again goes
 * on with the next valid record.  Never allocates. */
lrv_status_t lrv_log_next(lrv_log_reader_t *r, lrv_log_record_t *rec);
void lrv_log_reader_close(lrv_log_reader_t *r);
size_t lrv_log_reader_mem_bound(const lrv_log_reader_cfg_t *cfg);

/* ---- payload decoding (also validates; views point into rec->payload) ------ */
lrv_status_t lrv_log_decode_stereo(const lrv_log_record_t *rec, lrv_stereo_frame_t *out);
lrv_status_t lrv_log_decode_pose(const lrv_log_record_t *rec, lrv_pose_t *out);
lrv_status_t lrv_log_decode_gt(const lrv_log_record_t *rec, lrv_gt_frame_t *out);
lrv_status_t lrv_log_decode_annotation(const lrv_log_record_t *rec, lrv_annotation_t *out);

const char *lrv_rec_type_name(uint16_t type);   /* "stereo", ..., "unknown" */

/* Default LAGR rig calibration of SPEC section 2 (both eyes, both resolutions). */
void lrv_log_default_rig(lrv_log_header_t *hdr);

#endif
