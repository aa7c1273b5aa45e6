/* lrv_sup_set.c - see lrv_sup_set.h. */
#include "eval/lrv_sup_set.h"

#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const struct {
    const char *k;
    size_t off;
    int is_int;   /* 1: an int field, 0: int32_t */
} k_fields[] = {
    { "ground_thresh_mm", offsetof(sup_cfg_t, ground_thresh_mm), 0 },
    { "low_mean_mm", offsetof(sup_cfg_t, low_mean_mm), 0 },
    { "high_mean_mm", offsetof(sup_cfg_t, high_mean_mm), 0 },
    { "low_var_mm2", offsetof(sup_cfg_t, low_var_mm2), 0 },
    { "high_var_mm2", offsetof(sup_cfg_t, high_var_mm2), 0 },
    { "region_min_points", offsetof(sup_cfg_t, region_min_points), 0 },
    { "foot_min_per_px", offsetof(sup_cfg_t, foot_min_per_px), 0 },
    { "foot_cell", offsetof(sup_cfg_t, foot_cell), 1 },
    { "foot_rows", offsetof(sup_cfg_t, foot_rows), 0 },
    { "min_cover_uq1_15", offsetof(sup_cfg_t, min_cover_uq1_15), 0 },
    { "min_plane0_pct", offsetof(sup_cfg_t, min_plane0_pct), 0 },
    { "min_facet_permille", offsetof(sup_cfg_t, min_facet_permille), 0 },
    { "facet_join_mm", offsetof(sup_cfg_t, facet_join_mm), 0 },
    { "facet_join_pct", offsetof(sup_cfg_t, facet_join_pct), 0 },
    { "facet_margin_mm", offsetof(sup_cfg_t, facet_margin_mm), 0 },
    { "facet_near_pct", offsetof(sup_cfg_t, facet_near_pct), 0 },
    { "face_rise_mm", offsetof(sup_cfg_t, face_rise_mm), 0 },
    { "face_rows", offsetof(sup_cfg_t, face_rows), 1 },
    { "moments_filter", offsetof(sup_cfg_t, moments_filter), 1 },
};

int lrv_sup_cfg_set(sup_cfg_t *c, const char *kv, long v, FILE *err, const char *prog)
{
    const char *eq = strchr(kv, '=');
    const size_t klen = eq ? (size_t)(eq - kv) : strlen(kv);
    for (size_t i = 0; i < sizeof k_fields / sizeof k_fields[0]; i++) {
        if (strlen(k_fields[i].k) != klen || strncmp(k_fields[i].k, kv, klen)) continue;
        if (k_fields[i].is_int) *(int *)((char *)c + k_fields[i].off) = (int)v;
        else *(int32_t *)((char *)c + k_fields[i].off) = (int32_t)v;
        return 0;
    }
    if (err) fprintf(err, "%s: --set: unknown parameter in '%s' (see --help)\n", prog, kv);
    return -1;
}

int lrv_sup_cfg_set_parse(const char *kv, long *v, FILE *err, const char *prog)
{
    const char *eq = kv ? strchr(kv, '=') : NULL;
    char *end;
    if (!eq) {
        if (err) fprintf(err, "%s: --set needs KEY=VALUE\n", prog);
        return -1;
    }
    errno = 0;
    const long n = strtol(eq + 1, &end, 10);
    if (errno || *end || end == eq + 1 || n < INT32_MIN || n > INT32_MAX) {
        if (err) fprintf(err, "%s: --set %s: the value must be an integer\n", prog, kv);
        return -1;
    }
    sup_cfg_t probe;
    sup_cfg_default(&probe);
    if (lrv_sup_cfg_set(&probe, kv, n, err, prog)) return -1;
    *v = n;
    return 0;
}

const char *lrv_sup_cfg_set_names(void)
{
    return "ground_thresh_mm, low_mean_mm, high_mean_mm, low_var_mm2, high_var_mm2, region_min_points, "
           "foot_min_per_px, foot_cell, foot_rows, min_cover_uq1_15, min_plane0_pct, min_facet_permille, facet_join_mm, "
           "facet_join_pct, facet_margin_mm, facet_near_pct, face_rise_mm, face_rows, moments_filter";
}
