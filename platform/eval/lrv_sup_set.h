/* lrv_sup_set.h - KEY=VALUE overrides of the supervisor's integer
 * parameters (sup.h sup_cfg_t) for the host tools' --set (lrv-supervise,
 * lrv-replay): one table, so every tool takes the same names. */
#ifndef LRV_SUP_SET_H
#define LRV_SUP_SET_H

#include <stdio.h>

#include "sup.h"

/* Sets the parameter named by kv's part before '=' to v; 0, or -1 (and a
 * line on err, when not NULL, naming prog) for an unknown name. */
int lrv_sup_cfg_set(sup_cfg_t *c, const char *kv, long v, FILE *err, const char *prog);
/* Parses one --set argument kv ("KEY=VALUE", VALUE a whole int32) into *v,
 * checking that KEY is a parameter's name; 0, or -1 with a line on err
 * naming prog and what was wrong. */
int lrv_sup_cfg_set_parse(const char *kv, long *v, FILE *err, const char *prog);
/* The names, comma-separated, for a --help text. */
const char *lrv_sup_cfg_set_names(void);

#endif
