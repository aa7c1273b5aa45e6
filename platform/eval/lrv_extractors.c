/* lrv_extractors.c - the extractor table (see lrv_extractors.h). */
#include "eval/lrv_extractors.h"

#include <string.h>

#include "rbf_centres.h"
#include "w0_rbf.h"

#include "conv_ae.h"
#include "conv_ae_ft.h"
#include "conv_drlim.h"
#include "conv_drlim_ft.h"
#include "conv_sup.h"
#include "w0_conv.h"
#include "w0_conv_ae.h"
#include "w0_conv_ae_ft.h"
#include "w0_conv_drlim.h"
#include "w0_conv_drlim_ft.h"

static const lrv_extractor_t k_extractors[] = {
    { "rbf", "100 k-means RBF centres on the central 10x10 patch (weights/rbf_centres.c)", SL_FEATURES_RBF, NULL,
      &lrv_w0_rbf },
    { "cnn", "the convnet trained supervised, temporary 5-way layer (weights/conv_sup.c)", SL_FEATURES_CONV,
      &lrv_conv_sup, &lrv_w0_conv },
    { "ae", "the convnet as a layer-wise convolutional auto-encoder (weights/conv_ae.c)", SL_FEATURES_CONV,
      &lrv_conv_ae, &lrv_w0_conv_ae },
    { "ae-ft", "the auto-encoder fine-tuned with labels (weights/conv_ae_ft.c)", SL_FEATURES_CONV, &lrv_conv_ae_ft,
      &lrv_w0_conv_ae_ft },
    { "drlim", "the convnet trained by DrLIM on co-located pairs (weights/conv_drlim.c)", SL_FEATURES_CONV,
      &lrv_conv_drlim, &lrv_w0_conv_drlim },
    { "drlim-ft", "DrLIM fine-tuned with labels (weights/conv_drlim_ft.c)", SL_FEATURES_CONV, &lrv_conv_drlim_ft,
      &lrv_w0_conv_drlim_ft },
};
#define N_EXTRACTORS ((int)(sizeof k_extractors / sizeof k_extractors[0]))
_Static_assert(LRV_EXTRACTOR_DEFAULT >= 0 && LRV_EXTRACTOR_DEFAULT < N_EXTRACTORS, "default extractor in the table");

int lrv_extractor_count(void) { return N_EXTRACTORS; }

const lrv_extractor_t *lrv_extractor_at(int i)
{
    return i >= 0 && i < N_EXTRACTORS ? &k_extractors[i] : NULL;
}

int lrv_extractor_find(const char *name)
{
    if (!name) return -1;
    if (!strcmp(name, "conv")) name = "cnn";
    for (int i = 0; i < N_EXTRACTORS; i++)
        if (!strcmp(name, k_extractors[i].name)) return i;
    return -1;
}

void lrv_extractors_help(FILE *f, const char *indent)
{
    for (int i = 0; i < N_EXTRACTORS; i++) fprintf(f, "%s%-9s %s\n", indent, k_extractors[i].name, k_extractors[i].what);
}

void lrv_extractors_names(FILE *f)
{
    for (int i = 0; i < N_EXTRACTORS; i++) fprintf(f, "%s%s", i ? " " : "", k_extractors[i].name);
}

lrv_status_t lrv_extractor_setup(const lrv_extractor_t *ex, k_rbf_model_t *rbf, sl_cfg_t *cfg)
{
    if (!ex || !rbf || !cfg) return LRV_ERR_ARG;
    cfg->features = ex->kind;
    cfg->w0 = ex->w0;
    cfg->conv = NULL;
    cfg->rbf = NULL;
    if (ex->kind == SL_FEATURES_RBF) {
        if (k_rbf_model_init(lrv_rbf_centres, lrv_rbf_beta_uq0_32, rbf) != LRV_OK) return LRV_ERR_STATE;
        cfg->rbf = rbf;
    } else {
        cfg->conv = ex->conv;
    }
    return LRV_OK;
}
