/* lrv_dataset.h - what the parts of lrv-dataset share: the options, the
 * measured-pose cache, the name hash, and each part's entry points.
 *
 * The parts, one job a file:
 *   lrv_dataset_main.c      usage, argument parsing, dispatch
 *   lrv_dataset_windows.c   logs -> window arrays (*.npy) and meta.json
 *   lrv_dataset_pairs.c     --pairs: co-located window pairs
 *   lrv_dataset_features.c  --features-rbf, --features-conv
 *   lrv_npy.h               the .npy writer and reader
 * Host tool code: it may allocate and print; the flight modules it runs
 * (sup, pyramid, slow loop, k_rbf_u8, k_convfeat_s16) are the robot's. */
#ifndef LRV_DATASET_H
#define LRV_DATASET_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "k_convfeat_s16.h"
#include "log/lrv_log.h"
#include "pyramid.h"

#define DS_PROG "lrv-dataset"
#define DS_W 512                    /* the long-range stereo pair's size */
#define DS_H 384
#define DS_MAX_LOGS 4096
#define DS_MAX_SUP_SET 16
#define DS_DEFAULT_UNLABELLED_EVERY 8
#define DS_DEFAULT_MAX_WINDOWS 1000000L
#define DS_DEFAULT_PAIR_RADIUS_M 0.5
#define DS_DEFAULT_PAIR_FAR_M 5.0
#define DS_DEFAULT_PAIR_MIN_DT_S 1.0
#define DS_QT_DEPTH 24              /* quad-tree depth limit and leaf size for --pairs */
#define DS_QT_LEAF 16

/* --features-conv WEIGHTS.bin: k_convfeat_weights_t, layout in usage(). */
#define DS_CONV_MAGIC "LRVCONV1"
#define DS_CONV_BIN_BYTES (8 + 4 + 4 + K_CONVFEAT_MAPS1 * K_CONVFEAT_K1_H * K_CONVFEAT_K1_W + 4 * K_CONVFEAT_MAPS1 \
                           + K_CONVFEAT_KERNELS2 * K_CONVFEAT_K2_H * K_CONVFEAT_K2_W + 4 * K_CONVFEAT_FEATURES)

/* The command line (lrv_dataset_main.c parses and checks it). */
typedef struct {
    const char *logs[DS_MAX_LOGS];
    int n_logs;
    const char *out;
    int eye_mask;               /* bit 0 left, bit 1 right */
    int every, unl_every, quiet;
    long max_windows;
    long pairs;                 /* --pairs N: at most N co-located and N non-co-located pairs; 0 off */
    double pair_r, pair_far, pair_dt;
    const char *feat_rbf[3];    /* --features-rbf C B P */
    const char *feat_conv[2];   /* --features-conv W X */
    const char *sup_set[DS_MAX_SUP_SET];   /* --set K=V: supervisor parameters (lrv_sup_set.h) */
    long sup_val[DS_MAX_SUP_SET];
    int n_sup_set;
} ds_opts_t;

/* The measured pose a frame is given (never the truth). */
typedef struct {
    int have;                   /* 0: no pose yet in this log */
    uint64_t t_ns;
    lrv_pose_state_t m;
} ds_pose_t;

/* What names a written window's frame-eye, for the pairs. */
typedef struct {
    uint32_t name_hash;         /* ds_fnv1a of the log's base name */
    uint32_t frame;
    int eye;
    int log;                    /* log index */
    int32_t fidx;               /* frame-eye row of the frame_* arrays */
    uint64_t t_ns;              /* stereo record time */
} ds_frame_id_t;

/* FNV-1a over n bytes, from h (2166136261 to start). */
static inline uint32_t ds_fnv1a(uint32_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 16777619u;
    }
    return h;
}

/* Logs -> DIR (lrv_dataset_windows.c): every file, pairs with o->pairs,
 * meta.json last; the exit status (0, 1 on any failure). */
int ds_windows_run(const ds_opts_t *o);

/* --pairs (lrv_dataset_pairs.c), all no-ops without o->pairs.
 * ds_pairs_begin creates DIR/pairs.npy and pairs_similar.npy (without
 * --pairs it removes stale ones instead); ds_pairs_add is called for every
 * window written, in order (row i of the window arrays is the i-th added);
 * ds_pairs_end, given the run's status so far (0 good), finds the pairs
 * (rule in usage()) if it is good, writes and closes the two files, prints
 * the summary line, frees everything and returns the status (1 on a
 * failure).  ds_pairs_meta_rule / ds_pairs_meta_files print the pair parts
 * of meta.json (after ds_pairs_end). */
int ds_pairs_begin(const ds_opts_t *o);
int ds_pairs_add(const ds_frame_id_t *id, const pyr_window_t *w, const ds_pose_t *pose);
int ds_pairs_end(const ds_opts_t *o, int rc);
void ds_pairs_meta_rule(FILE *f);
void ds_pairs_meta_files(FILE *f);

/* CLOCK_MONOTONIC, s */
double ds_now_s(void);
/* s as a JSON string, quotes included (", \\ and control characters escaped). */
void ds_json_str(FILE *f, const char *s);

/* --features-rbf / --features-conv (lrv_dataset_features.c): exit status. */
int ds_features_rbf(const char *centres, const char *beta, const char *patches, const char *out);
int ds_features_conv(const char *weights, const char *windows, const char *out);

#endif
