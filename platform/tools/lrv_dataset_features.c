/* lrv_dataset_features.c - lrv-dataset --features-rbf and --features-conv:
 * the features of training inputs computed by the robot's own kernels, so
 * the features that train W0 are the robot's (scripts/train_weights.py and
 * scripts/train_conv.py call these); see lrv_dataset.h, usage() for the
 * file formats. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "k_convfeat_s16.h"
#include "k_rbf_u8.h"
#include "lrv_dataset.h"
#include "lrv_npy.h"

#define PROG DS_PROG

/* ---- --features-rbf ------------------------------------------------------------ */

/* The inputs' dtypes and shapes, as usage() states them; 0 if good. */
static int rbf_check(const lrv_npy_in_t *c, const lrv_npy_in_t *b, const lrv_npy_in_t *p, const char *cpath,
                     const char *bpath, const char *ppath)
{
    if (c->descr[1] != 'u' || c->descr[2] != '1' || c->shape[0] != K_RBF_CENTRES ||
        c->count != K_RBF_CENTRES * K_RBF_DIM) {
        fprintf(stderr, PROG ": %s: centres must be uint8 (100, 300) or (100, 3, 10, 10)\n", cpath);
        return -1;
    }
    if (strcmp(b->descr, "<u4") || b->ndim != 1 || b->shape[0] != K_RBF_CENTRES) {
        fprintf(stderr, PROG ": %s: beta must be uint32 (100,) Q0.32\n", bpath);
        return -1;
    }
    if (p->descr[1] != 'u' || p->descr[2] != '1' || p->ndim < 1 || (p->shape[0] && p->count / p->shape[0] != K_RBF_DIM)) {
        fprintf(stderr, PROG ": %s: patches must be uint8 (N, 3, 10, 10) or (N, 300)\n", ppath);
        return -1;
    }
    return 0;
}

/* The model of the centres and widths read. */
static int rbf_model(const lrv_npy_in_t *c, const lrv_npy_in_t *b, k_rbf_model_t *model)
{
    static uint8_t centres[K_RBF_CENTRES][K_RBF_DIM];
    uint32_t beta[K_RBF_CENTRES];
    memcpy(centres, c->data, sizeof centres);
    for (int j = 0; j < K_RBF_CENTRES; j++) beta[j] = lrv_le_get_u32(b->data + 4 * j);
    if (k_rbf_model_init((const uint8_t(*)[K_RBF_DIM])centres, beta, model) != LRV_OK) {
        fprintf(stderr, PROG ": k_rbf_model_init failed\n");
        return -1;
    }
    return 0;
}

/* k_rbf_u8 on every patch into opath. */
static int rbf_write(const k_rbf_model_t *model, const lrv_npy_in_t *p, const char *opath)
{
    static const lrv_npy_type_t t_feat = { "<i2", 2, 1, { K_RBF_CENTRES, 0, 0 } };
    lrv_npy_t o;
    k_ctx_t kctx;
    if (k_ctx_init(&kctx, NULL, 0) != LRV_OK) return -1;
    if (lrv_npy_create(&o, opath, &t_feat)) return -1;
    for (long i = 0; i < p->shape[0]; i++) {
        const uint8_t *x = p->data + (size_t)i * K_RBF_DIM;
        int16_t feat[K_RBF_CENTRES];
        uint8_t row[2 * K_RBF_CENTRES];
        /* One patch is a 10x10 image of three planes, stride 10. */
        const k_rbf_planes_t img = { x, x + 100, x + 200, K_RBF_WIN };
        lrv_status_t st = k_rbf_u8(&kctx, model, (k_dims_t){ K_RBF_WIN, K_RBF_WIN }, &img, (k_rbf_window_t){ 0, 0 },
                                   feat);
        if (st != LRV_OK) {
            fprintf(stderr, PROG ": k_rbf_u8 failed on patch %ld: %s\n", i, lrv_status_str(st));
            lrv_npy_close(&o);
            return -1;
        }
        for (int j = 0; j < K_RBF_CENTRES; j++) lrv_le_put_u16(row + 2 * j, (uint16_t)feat[j]);
        if (lrv_npy_row(&o, row)) { lrv_npy_close(&o); return -1; }
    }
    return lrv_npy_close(&o);
}

int ds_features_rbf(const char *cpath, const char *bpath, const char *ppath, const char *opath)
{
    static k_rbf_model_t model;
    lrv_npy_in_t c, b, p;
    if (lrv_npy_read(cpath, &c)) return 1;
    if (lrv_npy_read(bpath, &b)) { lrv_npy_in_free(&c); return 1; }
    if (lrv_npy_read(ppath, &p)) { lrv_npy_in_free(&c); lrv_npy_in_free(&b); return 1; }
    const int bad = rbf_check(&c, &b, &p, cpath, bpath, ppath) || rbf_model(&c, &b, &model) ||
                    rbf_write(&model, &p, opath);
    lrv_npy_in_free(&c);
    lrv_npy_in_free(&b);
    lrv_npy_in_free(&p);
    return bad ? 1 : 0;
}

/* ---- --features-conv ----------------------------------------------------------- */

/* Reads WEIGHTS.bin (layout in usage()) into w; 0 on success. */
static int conv_weights_read(const char *path, k_convfeat_weights_t *w)
{
    static uint8_t buf[DS_CONV_BIN_BYTES + 1];
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, PROG ": cannot open %s: %s\n", path, strerror(errno));
        return -1;
    }
    const size_t got = fread(buf, 1, sizeof buf, f);
    fclose(f);
    if (got != DS_CONV_BIN_BYTES || memcmp(buf, DS_CONV_MAGIC, 8)) {
        fprintf(stderr, PROG ": %s: not a conv weights file (%zu bytes, want %d starting \"" DS_CONV_MAGIC "\")\n",
                path, got, DS_CONV_BIN_BYTES);
        return -1;
    }
    const uint8_t *p = buf + 8;
    memset(w, 0, sizeof *w);
    w->w1_frac = (int)lrv_le_get_s32(p);
    w->w2_frac = (int)lrv_le_get_s32(p + 4);
    p += 8;
    memcpy(w->w1, p, sizeof w->w1);   /* int8: no byte order */
    p += sizeof w->w1;
    for (int m = 0; m < K_CONVFEAT_MAPS1; m++, p += 4) w->b1[m] = lrv_le_get_s32(p);
    memcpy(w->w2, p, sizeof w->w2);
    p += sizeof w->w2;
    for (int o = 0; o < K_CONVFEAT_FEATURES; o++, p += 4) w->b2[o] = lrv_le_get_s32(p);
    return 0;
}

/* k_convfeat_s16 on every window (a pyramid row of width 25: one feature
 * vector) into opath. */
static int conv_write(const k_convfeat_weights_t *wt, const lrv_npy_in_t *x, const char *opath)
{
    static int16_t win[K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * K_CONVFEAT_WIN_W];
    static int16_t scratch[K_CONVFEAT_S16_BUFFER_SIZE(K_CONVFEAT_WIN_W) / sizeof(int16_t)];
    static const lrv_npy_type_t t_feat = { "<i2", 2, 1, { K_CONVFEAT_FEATURES, 0, 0 } };
    const long per = K_CONVFEAT_IN_C * K_CONVFEAT_IN_H * K_CONVFEAT_WIN_W;
    lrv_npy_t o;
    k_ctx_t kctx;
    if (k_ctx_init(&kctx, scratch, sizeof scratch) != LRV_OK) return -1;
    if (lrv_npy_create(&o, opath, &t_feat)) return -1;
    for (long i = 0; i < x->shape[0]; i++) {
        const uint8_t *q = x->data + (size_t)i * (size_t)per * 2;
        int16_t feat[K_CONVFEAT_FEATURES];
        uint8_t row[2 * K_CONVFEAT_FEATURES];
        int32_t n_out = 0;
        for (long k = 0; k < per; k++) win[k] = lrv_le_get_s16(q + 2 * k);
        /* One window is a pyramid row of width 25: one feature vector. */
        lrv_status_t st = k_convfeat_s16(&kctx, wt, (k_dims_t){ K_CONVFEAT_WIN_W, K_CONVFEAT_IN_H }, win, feat, &n_out);
        if (st != LRV_OK || n_out != 1) {
            fprintf(stderr, PROG ": k_convfeat_s16 failed on window %ld: %s\n", i, lrv_status_str(st));
            lrv_npy_close(&o);
            return -1;
        }
        for (int j = 0; j < K_CONVFEAT_FEATURES; j++) lrv_le_put_u16(row + 2 * j, (uint16_t)feat[j]);
        if (lrv_npy_row(&o, row)) { lrv_npy_close(&o); return -1; }
    }
    return lrv_npy_close(&o);
}

int ds_features_conv(const char *wpath, const char *xpath, const char *opath)
{
    static k_convfeat_weights_t wt;
    lrv_npy_in_t x;
    if (conv_weights_read(wpath, &wt)) return 1;
    if (lrv_npy_read(xpath, &x)) return 1;
    int bad = 0;
    if (strcmp(x.descr, "<i2") || x.ndim != 4 || x.shape[1] != K_CONVFEAT_IN_C || x.shape[2] != K_CONVFEAT_IN_H ||
        x.shape[3] != K_CONVFEAT_WIN_W) {
        fprintf(stderr, PROG ": %s: windows must be int16 (N, 3, 12, 25) Q5.10\n", xpath);
        bad = 1;
    }
    if (!bad && conv_write(&wt, &x, opath)) bad = 1;
    lrv_npy_in_free(&x);
    return bad;
}
