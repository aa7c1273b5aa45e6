/* lrv-log - look inside lrv logs: info, verify, extract. */
#include "log/lrv_log.h"
#include "cv/lrv_cv_ref.h"
#include "cv/lrv_image_io.h"
#include "vis/lrv_vis.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void usage(FILE *o)
{
    fprintf(o,
        "usage: lrv-log COMMAND LOG [options]\n"
        "\n"
        "  info LOG                 header, calibration, record counts and time span\n"
        "  verify LOG               check every record; one line per bad record;\n"
        "                           exit status 1 if anything is corrupt\n"
        "  extract LOG --png DIR    write images and ground-truth layers as PNG, poses as\n"
        "                           DIR/poses.csv, annotations as DIR/annotations.txt\n"
        "      [--every N]          only every Nth image/ground-truth record (default 1)\n"
        "      [--max K]            at most K image records (default all)\n"
        "  sheet LOG -o FILE.png    contact sheet: left, right, depth and class of a few\n"
        "      [--frames N]         high-resolution frames of the left eye (default 4)\n"
        "      [--eye left|right]\n"
        "\n"
        "Damaged records are reported with their byte offset and skipped; every intact\n"
        "record is still read.\n");
}

static lrv_log_reader_t reader;   /* ~8 MiB of buffers behind pointers; one per process */

static int open_log(const char *path, int salvage)
{
    lrv_log_reader_cfg_t cfg = LRV_LOG_READER_CFG_DEFAULT;
    lrv_status_t st;
    cfg.salvage = salvage;
    st = lrv_log_reader_open(&reader, path, &cfg);
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-log: %s: %s\n", path, reader.err.reason);
        return -1;
    }
    if (!reader.header_valid)
        fprintf(stderr, "lrv-log: %s: %s\n", path, reader.err.reason);
    return 0;
}

static void report_bad(const char *path)
{
    fprintf(stderr, "%s: offset %" PRIu64 ": %s (%s; skipped %" PRIu64 " bytes)\n", path,
            reader.err.offset, reader.err.reason, lrv_status_str(reader.err.status),
            reader.err.skipped);
}

static int cmd_info(const char *path)
{
    uint64_t count[LRV_REC_TYPE_MAX + 1] = { 0 }, bytes[LRV_REC_TYPE_MAX + 1] = { 0 };
    uint64_t t0 = 0, t1 = 0, n = 0;
    lrv_log_record_t rec;
    lrv_status_t st;
    int e, r;
    if (open_log(path, 1) != 0)
        return 2;
    printf("file        %s (%" PRIu64 " bytes)\n", path, reader.file_size);
    if (reader.header_valid) {
        const lrv_log_header_t *h = &reader.header;
        printf("format      lrv log version %u\n", (unsigned)h->version);
        printf("rig         %s\n", h->rig);
        printf("description %s\n", h->description);
        printf("start       %" PRIu64 " ns\n", h->start_ns);
        printf("calibration eye   res      size     fx      fy      cx      cy    base_m   t_body_cam (m)\n");
        for (e = 0; e < LRV_EYE_COUNT; e++)
            for (r = 0; r < LRV_RES_COUNT; r++) {
                const lrv_cam_calib_t *c = &h->cam[e][r];
                printf("            %-5s %-5s %4ux%-4u %7.2f %7.2f %7.2f %7.2f %6.3f  (%.3f, %.3f, %.3f)\n",
                       e == LRV_EYE_LEFT ? "left" : "right", r == LRV_RES_HIGH ? "high" : "low",
                       c->width, c->height, c->fx, c->fy, c->cx, c->cy, c->baseline_m,
                       c->t_body_cam[0], c->t_body_cam[1], c->t_body_cam[2]);
            }
    } else {
        printf("header      damaged: %s\n", reader.err.reason);
    }
    while ((st = lrv_log_next(&reader, &rec)) != LRV_END) {
        if (st != LRV_OK) {
            report_bad(path);
            continue;
        }
        if (n == 0 || rec.t_ns < t0) t0 = rec.t_ns;
        if (n == 0 || rec.t_ns > t1) t1 = rec.t_ns;
        n++;
        count[rec.type]++;
        bytes[rec.type] += rec.stored_len + LRV_REC_FRAMING;
    }
    printf("records     %" PRIu64 " valid, %" PRIu64 " bad, %" PRIu64 " missing by sequence number\n",
           reader.records_ok, reader.records_bad, reader.seq_gaps);
    for (e = 1; e <= LRV_REC_TYPE_MAX; e++)
        if (count[e])
            printf("  %-12s %8" PRIu64 " records %12" PRIu64 " bytes\n", lrv_rec_type_name((uint16_t)e),
                   count[e], bytes[e]);
    if (n)
        printf("time span   %.3f s (%" PRIu64 " .. %" PRIu64 " ns)\n", (double)(t1 - t0) * 1e-9, t0, t1);
    lrv_log_reader_close(&reader);
    return 0;
}

static int cmd_verify(const char *path)
{
    lrv_log_record_t rec;
    lrv_status_t st;
    int bad_header;
    if (open_log(path, 1) != 0)
        return 1;
    bad_header = !reader.header_valid;
    while ((st = lrv_log_next(&reader, &rec)) != LRV_END)
        if (st != LRV_OK)
            report_bad(path);
    printf("%s: %" PRIu64 " records ok, %" PRIu64 " bad%s, %" PRIu64 " missing by sequence number: %s\n",
           path, reader.records_ok, reader.records_bad, bad_header ? ", header damaged" : "",
           reader.seq_gaps, (reader.records_bad || bad_header) ? "CORRUPT" : "OK");
    st = (reader.records_bad || bad_header) ? LRV_ERR_CRC : LRV_OK;
    lrv_log_reader_close(&reader);
    return st == LRV_OK ? 0 : 1;
}

/* Display images for people: 8-bit inverse depth (near bright), class colours. */
static uint8_t depth_img[LRV_LOG_MAX_WIDTH * 512];
static uint8_t rgb_img[LRV_LOG_MAX_WIDTH * 512 * 3];

static int write_gt(const char *dir, const lrv_gt_frame_t *g)
{
    static const uint8_t cls_rgb[4][3] = { { 60, 170, 60 }, { 200, 40, 40 }, { 120, 170, 235 }, { 0, 0, 0 } };
    size_t n = (size_t)g->width * g->height, i;
    char p[1024];
    int rc = 0;
    if (n > sizeof depth_img) {
        fprintf(stderr, "lrv-log: ground truth %ux%u too large to extract\n", g->width, g->height);
        return -1;
    }
    for (i = 0; i < n; i++) {
        float d = g->depth_m[i];
        depth_img[i] = d <= 0.0f ? 0 : d < 1.0f ? 255 : (uint8_t)(255.0f / d + 0.5f);
    }
    snprintf(p, sizeof p, "%s/gt_e%u_r%u_f%06u_depth.png", dir, g->eye, g->res, (unsigned)g->frame);
    rc |= lrv_png_write_gray8(p, g->width, g->height, depth_img) != LRV_OK;
    for (i = 0; i < n; i++) {
        unsigned c = g->cls[i] <= LRV_GT_SKY ? g->cls[i] : 3u;
        memcpy(rgb_img + 3 * i, cls_rgb[c], 3);
    }
    snprintf(p, sizeof p, "%s/gt_e%u_r%u_f%06u_class.png", dir, g->eye, g->res, (unsigned)g->frame);
    rc |= lrv_png_write_rgb8(p, g->width, g->height, rgb_img) != LRV_OK;
    for (i = 0; i < n; i++) {   /* object ids in false colour: hash to a hue-ish triple */
        uint32_t h = (uint32_t)g->object_id[i] * 2654435761u;
        rgb_img[3 * i] = g->object_id[i] ? (uint8_t)(64 + (h >> 24) % 192) : 0;
        rgb_img[3 * i + 1] = g->object_id[i] ? (uint8_t)(64 + (h >> 16) % 192) : 0;
        rgb_img[3 * i + 2] = g->object_id[i] ? (uint8_t)(64 + (h >> 8) % 192) : 0;
    }
    snprintf(p, sizeof p, "%s/gt_e%u_r%u_f%06u_object.png", dir, g->eye, g->res, (unsigned)g->frame);
    rc |= lrv_png_write_rgb8(p, g->width, g->height, rgb_img) != LRV_OK;
    if (rc) fprintf(stderr, "lrv-log: cannot write PNGs into %s\n", dir);
    return rc ? -1 : 0;
}

static int cmd_extract(const char *path, const char *dir, long every, long max)
{
    lrv_log_record_t rec;
    lrv_status_t st;
    FILE *poses, *notes;
    char p[1024];
    long images = 0, seen = 0, gts = 0;
    int rc = 0;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "lrv-log: cannot create %s: %s\n", dir, strerror(errno));
        return 2;
    }
    if (open_log(path, 1) != 0)
        return 2;
    snprintf(p, sizeof p, "%s/poses.csv", dir);
    poses = fopen(p, "w");
    snprintf(p, sizeof p, "%s/annotations.txt", dir);
    notes = fopen(p, "w");
    if (!poses || !notes) {
        fprintf(stderr, "lrv-log: cannot write into %s\n", dir);
        if (poses) fclose(poses);
        if (notes) fclose(notes);
        lrv_log_reader_close(&reader);
        return 2;
    }
    fprintf(poses, "t_ns,seq,truth_valid,x,y,z,roll,pitch,yaw,vx,vy,vz,mx,my,mz,mroll,mpitch,myaw\n");
    while ((st = lrv_log_next(&reader, &rec)) != LRV_END) {
        if (st != LRV_OK) {
            report_bad(path);
            continue;
        }
        if (rec.type == LRV_REC_STEREO) {
            lrv_stereo_frame_t f;
            if (seen++ % every != 0 || (max >= 0 && images >= max) || lrv_log_decode_stereo(&rec, &f) != LRV_OK)
                continue;
            snprintf(p, sizeof p, "%s/stereo_e%u_r%u_f%06u_left.png", dir, f.eye, f.res, (unsigned)f.frame);
            rc |= lrv_png_write_rgb8(p, f.width, f.height, f.left) != LRV_OK;
            snprintf(p, sizeof p, "%s/stereo_e%u_r%u_f%06u_right.png", dir, f.eye, f.res, (unsigned)f.frame);
            rc |= lrv_png_write_rgb8(p, f.width, f.height, f.right) != LRV_OK;
            images++;
        } else if (rec.type == LRV_REC_GT) {
            lrv_gt_frame_t g;
            if (gts++ % every != 0 || (max >= 0 && images > max) || lrv_log_decode_gt(&rec, &g) != LRV_OK)
                continue;
            rc |= write_gt(dir, &g) != 0;
        } else if (rec.type == LRV_REC_POSE) {
            lrv_pose_t q;
            if (lrv_log_decode_pose(&rec, &q) != LRV_OK) continue;
            fprintf(poses, "%" PRIu64 ",%u,%u,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f,"
                    "%.4f,%.4f,%.4f,%.5f,%.5f,%.5f\n", rec.t_ns, (unsigned)rec.seq,
                    (unsigned)(q.flags & LRV_POSE_F_TRUTH), q.truth.pos[0], q.truth.pos[1],
                    q.truth.pos[2], q.truth.att[0], q.truth.att[1], q.truth.att[2], q.truth.vel[0],
                    q.truth.vel[1], q.truth.vel[2], q.measured.pos[0], q.measured.pos[1],
                    q.measured.pos[2], q.measured.att[0], q.measured.att[1], q.measured.att[2]);
        } else if (rec.type == LRV_REC_ANNOTATION) {
            lrv_annotation_t a;
            if (lrv_log_decode_annotation(&rec, &a) != LRV_OK) continue;
            fprintf(notes, "%" PRIu64 " [%.*s] %.*s\n", rec.t_ns, (int)a.tag_len, a.tag,
                    (int)a.text_len, a.text);
        }
    }
    fclose(poses);
    fclose(notes);
    printf("%s: wrote %ld stereo pairs, ground truth, poses.csv and annotations.txt into %s\n",
           path, images, dir);
    lrv_log_reader_close(&reader);
    return rc ? 1 : 0;
}

/* ---- contact sheet --------------------------------------------------------- */

#define TILE_W 256
#define TILE_H 192
#define SHEET_MAX_ROWS 12

static uint8_t sheet_rgb[SHEET_MAX_ROWS * TILE_H * 4 * TILE_W * 3];
static uint8_t held_left[512 * 384 * 3], held_right[512 * 384 * 3];

/* Box-filters a w x h RGB image by 2 into tile (col, row) of the sheet. */
static void put_tile(int row, int col, const uint8_t *rgb, int w, int h)
{
    int x, y, c, sx = w / TILE_W, sy = h / TILE_H;
    if (sx < 1) sx = 1;
    if (sy < 1) sy = 1;
    for (y = 0; y < TILE_H && y * sy < h; y++)
        for (x = 0; x < TILE_W && x * sx < w; x++)
            for (c = 0; c < 3; c++) {
                int acc = 0, n = 0, dx, dy;
                for (dy = 0; dy < sy; dy++)
                    for (dx = 0; dx < sx; dx++) {
                        acc += rgb[((size_t)(y * sy + dy) * w + (size_t)(x * sx + dx)) * 3 + c];
                        n++;
                    }
                sheet_rgb[((size_t)(row * TILE_H + y) * 4 * TILE_W + (size_t)(col * TILE_W + x)) * 3 + c] =
                    (uint8_t)((acc + n / 2) / n);
            }
}

static int cmd_sheet(const char *path, const char *out, long frames, int eye)
{
    lrv_log_record_t rec;
    lrv_status_t st;
    long total = 0, seen = 0, rows = 0;
    uint32_t held = UINT32_MAX;
    int held_w = 0, held_h = 0;
    char label[96];
    if (frames < 1 || frames > SHEET_MAX_ROWS) {
        fprintf(stderr, "lrv-log: --frames must be 1..%d\n", SHEET_MAX_ROWS);
        return 2;
    }
    /* pass 1: how many ground-truth frames of this eye at high resolution */
    if (open_log(path, 1) != 0)
        return 2;
    while ((st = lrv_log_next(&reader, &rec)) != LRV_END) {
        lrv_gt_frame_t g;
        if (st == LRV_OK && rec.type == LRV_REC_GT && lrv_log_decode_gt(&rec, &g) == LRV_OK
            && g.eye == eye && g.res == LRV_RES_HIGH)
            total++;
    }
    lrv_log_reader_close(&reader);
    if (total == 0) {
        fprintf(stderr, "lrv-log: %s has no high-resolution ground truth for the %s eye\n", path,
                eye == LRV_EYE_LEFT ? "left" : "right");
        return 1;
    }
    if (frames > total) frames = total;
    memset(sheet_rgb, 0, sizeof sheet_rgb);
    if (open_log(path, 1) != 0)
        return 2;
    while (rows < frames && (st = lrv_log_next(&reader, &rec)) != LRV_END) {
        if (st != LRV_OK) {
            report_bad(path);
            continue;
        }
        if (rec.type == LRV_REC_STEREO) {
            lrv_stereo_frame_t f;
            if (lrv_log_decode_stereo(&rec, &f) == LRV_OK && f.eye == eye && f.res == LRV_RES_HIGH
                && (size_t)f.width * f.height * 3u <= sizeof held_left) {
                memcpy(held_left, f.left, (size_t)f.width * f.height * 3u);
                memcpy(held_right, f.right, (size_t)f.width * f.height * 3u);
                held = f.frame;
                held_w = f.width;
                held_h = f.height;
            }
        } else if (rec.type == LRV_REC_GT) {
            lrv_gt_frame_t g;
            size_t n;
            if (lrv_log_decode_gt(&rec, &g) != LRV_OK || g.eye != eye || g.res != LRV_RES_HIGH)
                continue;
            /* evenly spaced frames: take frame index seen when it crosses row * total / frames */
            if (seen++ != rows * total / frames || g.frame != held || g.width != held_w || g.height != held_h)
                continue;
            n = (size_t)g.width * g.height;
            put_tile((int)rows, 0, held_left, g.width, g.height);
            put_tile((int)rows, 1, held_right, g.width, g.height);
            lrv_vis_depth(g.depth_m, n, 200.0, rgb_img);
            put_tile((int)rows, 2, rgb_img, g.width, g.height);
            lrv_vis_classes(g.cls, held_left, n, rgb_img);
            put_tile((int)rows, 3, rgb_img, g.width, g.height);
            snprintf(label, sizeof label, "frame %u  t=%.1fs", (unsigned)g.frame, (double)rec.t_ns * 1e-9);
            lrv_cv_put_text(sheet_rgb, 4 * TILE_W, SHEET_MAX_ROWS * TILE_H, 6, (int)rows * TILE_H + 16, 0.45, label);
            if (rows == 0) {
                lrv_cv_put_text(sheet_rgb, 4 * TILE_W, SHEET_MAX_ROWS * TILE_H, TILE_W + 6, 16, 0.45, "right");
                lrv_cv_put_text(sheet_rgb, 4 * TILE_W, SHEET_MAX_ROWS * TILE_H, 2 * TILE_W + 6, 16, 0.45,
                                "depth 1-200 m (log)");
                lrv_cv_put_text(sheet_rgb, 4 * TILE_W, SHEET_MAX_ROWS * TILE_H, 3 * TILE_W + 6, 16, 0.45,
                                "traversable / lethal / sky");
            }
            rows++;
        }
    }
    lrv_log_reader_close(&reader);
    if (rows == 0) {
        fprintf(stderr, "lrv-log: %s: no stereo frame matched its ground truth\n", path);
        return 1;
    }
    if (lrv_png_write_rgb8(out, 4 * TILE_W, (int)rows * TILE_H, sheet_rgb) != LRV_OK) {
        fprintf(stderr, "lrv-log: cannot write %s\n", out);
        return 1;
    }
    printf("%s: contact sheet of %ld frames -> %s\n", path, rows, out);
    return 0;
}

int main(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    long every = 1, max = -1, frames = 4;
    int eye = LRV_EYE_LEFT;
    int i;
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (argc < 3) {
        fprintf(stderr, "lrv-log: %s needs a LOG file\n", argv[1]);
        usage(stderr);
        return 2;
    }
    for (i = 3; i < argc; i++) {
        if (!strcmp(argv[i], "--png") && i + 1 < argc) dir = argv[++i];
        else if (!strcmp(argv[i], "--every") && i + 1 < argc) every = strtol(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--max") && i + 1 < argc) max = strtol(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--frames") && i + 1 < argc) frames = strtol(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--eye") && i + 1 < argc) {
            i++;
            if (!strcmp(argv[i], "left")) eye = LRV_EYE_LEFT;
            else if (!strcmp(argv[i], "right")) eye = LRV_EYE_RIGHT;
            else {
                fprintf(stderr, "lrv-log: --eye is left or right, not %s\n", argv[i]);
                return 2;
            }
        }
        else {
            fprintf(stderr, "lrv-log: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    if (every < 1) {
        fprintf(stderr, "lrv-log: --every must be at least 1\n");
        return 2;
    }
    if (!strcmp(argv[1], "info")) return cmd_info(argv[2]);
    if (!strcmp(argv[1], "verify")) return cmd_verify(argv[2]);
    if (!strcmp(argv[1], "extract")) {
        if (!dir) {
            fprintf(stderr, "lrv-log: extract needs --png DIR\n");
            return 2;
        }
        return cmd_extract(argv[2], dir, every, max);
    }
    if (!strcmp(argv[1], "sheet")) {
        if (!out) {
            fprintf(stderr, "lrv-log: sheet needs -o FILE.png\n");
            return 2;
        }
        return cmd_sheet(argv[2], out, frames, eye);
    }
    fprintf(stderr, "lrv-log: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
