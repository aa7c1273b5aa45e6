/* lrv_extractors.h - the six feature extractors of seed figure 6.2 by name,
 * each with its own default regression weights W0 (weights/), for the
 * programs that run the slow loop (lrv-replay, lrv-drive).
 *
 * All but "rbf" share the SPEC-4 network (k_convfeat_s16) and differ only in
 * how its weights were learnt (scripts/train_conv.py --method ...). */
#ifndef LRV_EXTRACTORS_H
#define LRV_EXTRACTORS_H

#include <stdio.h>

#include "slowloop.h"

typedef struct {
    const char *name;                      /* the --features value */
    const char *what;                      /* one line for --help */
    int kind;                              /* sl_features_t */
    const k_convfeat_weights_t *conv;      /* SL_FEATURES_CONV, else NULL */
    const k_logreg_weights_t *w0;          /* the extractor's W0 */
} lrv_extractor_t;

/* The default: the extractor with the lowest held-out error in make eval
 * ("ae": 13.44% overall, against 14.05-14.73% for the others). */
#define LRV_EXTRACTOR_DEFAULT 2

int lrv_extractor_count(void);
/* Extractor i (0 .. count - 1), NULL outside. */
const lrv_extractor_t *lrv_extractor_at(int i);
/* The index of the extractor called name ("conv", the name before issue 6,
 * is "cnn"), -1 if none. */
int lrv_extractor_find(const char *name);
/* The --help lines: one per extractor, each after indent. */
void lrv_extractors_help(FILE *f, const char *indent);
/* The names, space-separated, for an error message. */
void lrv_extractors_names(FILE *f);
/* Fills cfg's features, conv, rbf and w0 for extractor ex; an RBF model is
 * built into *rbf (which must outlive the slow loop using cfg).
 * LRV_ERR_ARG on NULL, LRV_ERR_STATE if the RBF model in weights/ does not
 * build. */
lrv_status_t lrv_extractor_setup(const lrv_extractor_t *ex, k_rbf_model_t *rbf, sl_cfg_t *cfg);

#endif
