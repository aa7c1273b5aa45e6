/* lrv_dataset_pairs.c - lrv-dataset --pairs: co-located and non-co-located
 * pairs of the windows written (rule: PAIR_RULE below, usage() in
 * lrv_dataset_main.c); see lrv_dataset.h. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eval/lrv_quadtree.h"
#include "lrv_dataset.h"
#include "lrv_npy.h"

#define PROG DS_PROG
#define PAIR_RULE \
    "world point of a window = measured pose (LRV_REC_POSE .measured, the pose of its frame) applied to " \
    "centre_m: w = pos + Rz(yaw) Ry(pitch) Rx(roll) c, x east, y north; ground truth never read. Windows " \
    "of frames without a pose take no part. All windows enter a quad-tree over world (x, y). Co-located " \
    "(similar 1): world points at most pair_radius_m apart (2-D), the same log (each log is its own " \
    "world), different frame-eyes whose stereo times are at least pair_min_dt_s apart (so the left and " \
    "right views of one instant never pair); of all such i < j, the pairs (option) with the smallest " \
    "splitmix64(min(key) << 32 | max(key)), key = FNV-1a of log name, frame, eye, row, col, so the choice " \
    "does not depend on the order or set of the logs. Non-co-located (similar 0): as many, drawn by " \
    "splitmix64 of the draw number (first window uniform over all rows, second uniform over its log's " \
    "rows), same log and frame rules, world points more than pair_far_m apart, repeats dropped, at most " \
    "200 draws per pair wanted."
#define OOM() fprintf(stderr, PROG ": out of memory (--pairs)\n")

/* One written window, for pairing: row i of the window arrays is g_pw[i]. */
typedef struct {
    double x, y;                /* world x east, y north (m) of centre_m under the measured pose */
    int64_t t_ns;               /* the frame's stereo record time */
    int32_t fidx;               /* frame-eye row */
    int32_t log;                /* log index: a log is one world, whose frame is its own */
    uint32_t key;               /* hash of log name, frame, eye, row, col: names the window */
    int valid;                  /* the frame had a measured pose */
} pair_win_t;

typedef struct {
    long valid, candidates, similar, dissimilar, dissimilar_tries;
} pair_counts_t;

typedef struct {
    uint64_t score;
    int32_t i, j;
} pair_t;

/* A growable array of pairs. */
typedef struct {
    pair_t *v;
    long n, cap;
} pair_list_t;

static pair_win_t *g_pw;
static size_t g_n_pw, g_cap_pw;
static pair_counts_t g_pairct;
static long g_log_lo[DS_MAX_LOGS], g_log_hi[DS_MAX_LOGS];   /* log li's windows are rows [lo, hi) */
static lrv_npy_t g_pair_out[2];                            /* pairs.npy, pairs_similar.npy */

/* Body point b (x forward, y left, z up) to world (x east, y north) under
 * pose pos, att = roll, pitch, yaw (Z-Y-X, yaw counter-clockwise from east):
 * w = pos + Rz(yaw) Ry(pitch) Rx(roll) b. */
static void body_to_world(const lrv_pose_state_t *m, const float b[3], double *wx, double *wy)
{
    const double cr = cos(m->att[0]), sr = sin(m->att[0]), cp = cos(m->att[1]), sp = sin(m->att[1]);
    const double cy = cos(m->att[2]), sy = sin(m->att[2]);
    const double bx = b[0], by = b[1], bz = b[2];
    *wx = m->pos[0] + cy * cp * bx + (cy * sp * sr - sy * cr) * by + (cy * sp * cr + sy * sr) * bz;
    *wy = m->pos[1] + sy * cp * bx + (sy * sp * sr + cy * cr) * by + (sy * sp * cr - cy * sr) * bz;
}

static uint32_t window_key(uint32_t name_hash, uint32_t frame, int eye, int row, int col)
{
    uint8_t k[9];
    lrv_le_put_u32(k, frame);
    k[4] = (uint8_t)eye;
    k[5] = (uint8_t)row;
    lrv_le_put_u16(k + 6, (uint16_t)col);
    k[8] = 0xc3;
    return ds_fnv1a(name_hash, k, sizeof k);
}

int ds_pairs_begin(const ds_opts_t *o)
{
    char path[LRV_NPY_PATH_MAX];
    if (!o->pairs) {   /* no stale pairs from an earlier run in DIR */
        snprintf(path, sizeof path, "%s/pairs.npy", o->out);
        remove(path);
        snprintf(path, sizeof path, "%s/pairs_similar.npy", o->out);
        remove(path);
        return 0;
    }
    static const lrv_npy_type_t t_pairs = { "<i4", 4, 1, { 2, 0, 0 } }, t_sim = { "|u1", 1, 0, { 0, 0, 0 } };
    snprintf(path, sizeof path, "%s/pairs.npy", o->out);
    if (lrv_npy_create(&g_pair_out[0], path, &t_pairs)) return -1;
    snprintf(path, sizeof path, "%s/pairs_similar.npy", o->out);
    return lrv_npy_create(&g_pair_out[1], path, &t_sim);
}

int ds_pairs_add(const ds_frame_id_t *id, const pyr_window_t *w, const ds_pose_t *pose)
{
    if (g_n_pw == g_cap_pw) {
        const size_t c = g_cap_pw ? 2 * g_cap_pw : 65536;
        pair_win_t *q = realloc(g_pw, c * sizeof *q);
        if (!q) { OOM(); return -1; }
        g_pw = q;
        g_cap_pw = c;
    }
    pair_win_t *p = &g_pw[g_n_pw++];
    memset(p, 0, sizeof *p);
    p->t_ns = (int64_t)id->t_ns;
    p->fidx = id->fidx;
    p->log = id->log;
    p->key = window_key(id->name_hash, id->frame, id->eye, w->row, w->col);
    p->valid = pose->have && isfinite(w->centre[0]) && isfinite(w->centre[1]) && isfinite(w->centre[2]);
    if (p->valid) {
        body_to_world(&pose->m, w->centre, &p->x, &p->y);
        p->valid = isfinite(p->x) && isfinite(p->y);
    }
    return 0;
}

/* splitmix64 finaliser */
static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static int pair_less(const pair_t *a, const pair_t *b)
{
    if (a->score != b->score) return a->score < b->score;
    if (a->i != b->i) return a->i < b->i;
    return a->j < b->j;
}

static int cmp_pair_ij(const void *pa, const void *pb)
{
    const pair_t *a = pa, *b = pb;
    if (a->i != b->i) return a->i < b->i ? -1 : 1;
    return (a->j > b->j) - (a->j < b->j);
}

/* Max-heap of the n smallest pairs seen (by pair_less). */
static void heap_offer(pair_t *h, long *n, long cap, const pair_t *c)
{
    long k;
    if (*n < cap) {
        k = (*n)++;
        while (k > 0 && pair_less(&h[(k - 1) / 2], c)) { h[k] = h[(k - 1) / 2]; k = (k - 1) / 2; }
        h[k] = *c;
        return;
    }
    if (!pair_less(c, &h[0])) return;
    k = 0;
    for (;;) {
        long m = 2 * k + 1;
        if (m >= *n) break;
        if (m + 1 < *n && pair_less(&h[m], &h[m + 1])) m++;
        if (!pair_less(c, &h[m])) break;
        h[k] = h[m];
        k = m;
    }
    h[k] = *c;
}

/* Windows a, b may pair: both posed, the same log (world coordinates of two
 * logs are of two worlds), different frame-eyes, >= min_dt apart. */
static int pair_ok(const ds_opts_t *o, const pair_win_t *a, const pair_win_t *b)
{
    if (!a->valid || !b->valid || a->log != b->log || a->fidx == b->fidx) return 0;
    const int64_t dt = a->t_ns > b->t_ns ? a->t_ns - b->t_ns : b->t_ns - a->t_ns;
    return (double)dt >= o->pair_dt * 1e9;
}

/* The posed windows' counts, each log's row range, and a quad-tree of the
 * posed windows (*qt NULL when there are none); 0 on success. */
static int build_tree(lrv_qt_t **qt)
{
    const long n = (long)g_n_pw;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    long nv = 0;
    *qt = NULL;
    for (long i = 0; i < n; i++) {
        const pair_win_t *p = &g_pw[i];
        if (!p->valid) continue;
        if (!nv || p->x < x0) x0 = p->x;
        if (!nv || p->x > x1) x1 = p->x;
        if (!nv || p->y < y0) y0 = p->y;
        if (!nv || p->y > y1) y1 = p->y;
        nv++;
    }
    g_pairct.valid = nv;
    for (long i = n - 1; i >= 0; i--) g_log_lo[g_pw[i].log] = i;   /* logs are written one after another */
    for (long i = 0; i < n; i++) g_log_hi[g_pw[i].log] = i + 1;
    if (!nv) return 0;
    lrv_status_t st = lrv_qt_create(x0, y0, x1, y1, DS_QT_DEPTH, DS_QT_LEAF, qt);
    for (long i = 0; i < n && st == LRV_OK; i++)
        if (g_pw[i].valid) st = lrv_qt_insert(*qt, g_pw[i].x, g_pw[i].y, (int32_t)i);
    if (st != LRV_OK) {
        fprintf(stderr, PROG ": quad-tree: %s\n", lrv_status_str(st));
        return -1;
    }
    return 0;
}

/* Offers the co-located pair (i, j) to the heap of the o->pairs smallest by
 * a hash of the two windows' keys, growing it up to o->pairs. */
static int offer_similar(const ds_opts_t *o, pair_list_t *sim, long i, long j)
{
    const uint32_t ki = g_pw[i].key, kj = g_pw[j].key;
    const uint32_t ka = ki < kj ? ki : kj, kb = ki < kj ? kj : ki;
    const pair_t c = { mix64((uint64_t)ka << 32 | kb), (int32_t)i, (int32_t)j };
    g_pairct.candidates++;
    if (sim->n == sim->cap && sim->cap < o->pairs) {
        const long c2 = 2 * sim->cap < o->pairs ? 2 * sim->cap : o->pairs;
        pair_t *q = realloc(sim->v, (size_t)c2 * sizeof *q);
        if (!q) { OOM(); return -1; }
        sim->v = q;
        sim->cap = c2;
    }
    heap_offer(sim->v, &sim->n, o->pairs, &c);
    return 0;
}

/* Co-located: every i < j within the radius that may pair (pair_ok). */
static int find_similar(const ds_opts_t *o, lrv_qt_t *qt, pair_list_t *sim)
{
    size_t cap_ids = 4096;
    int32_t *ids = malloc(cap_ids * sizeof *ids);
    int rc = -1;
    if (!ids) { OOM(); return -1; }
    for (long i = 0; i < (long)g_n_pw && qt; i++) {
        const pair_win_t *a = &g_pw[i];
        if (!a->valid) continue;
        size_t nf = 0;
        lrv_status_t st = lrv_qt_query(qt, a->x, a->y, o->pair_r, ids, cap_ids, &nf);
        if (st == LRV_ERR_SIZE) {
            int32_t *q = realloc(ids, nf * sizeof *ids);
            if (!q) { OOM(); goto out; }
            ids = q;
            cap_ids = nf;
            st = lrv_qt_query(qt, a->x, a->y, o->pair_r, ids, cap_ids, &nf);
        }
        if (st != LRV_OK) { fprintf(stderr, PROG ": quad-tree query: %s\n", lrv_status_str(st)); goto out; }
        for (size_t k = 0; k < nf; k++) {
            const long j = ids[k];
            if (j <= i || !pair_ok(o, a, &g_pw[j])) continue;
            if (offer_similar(o, sim, i, j)) goto out;
        }
    }
    rc = 0;
out:
    free(ids);
    return rc;
}

/* Non-co-located: want pairs drawn by a hash of the attempt number, world
 * points more than pair_far apart, the same log and frame rules, repeats
 * dropped; at most 200 tries per pair wanted (dense-tree logs may give
 * fewer).  dis->v holds want + 1 pairs. */
static void draw_dissimilar(const ds_opts_t *o, long want, pair_list_t *dis)
{
    const long n = (long)g_n_pw, tries = 200 * want + 1000;
    long t = 0;
    while (dis->n < want && t < tries && n > 1) {
        while (dis->n < want && t < tries) {
            const uint64_t h = mix64(0x6c72765061697273ull ^ (uint64_t)t++);
            long i = (long)((h >> 32) % (uint64_t)n);
            const long lo = g_log_lo[g_pw[i].log], span = g_log_hi[g_pw[i].log] - lo;
            long j = lo + (long)((h & 0xffffffffu) % (uint64_t)span);
            if (i == j || !pair_ok(o, &g_pw[i], &g_pw[j])) continue;
            const double dx = g_pw[i].x - g_pw[j].x, dy = g_pw[i].y - g_pw[j].y;
            if (!(dx * dx + dy * dy > o->pair_far * o->pair_far)) continue;
            if (i > j) { long s = i; i = j; j = s; }
            dis->v[dis->n++] = (pair_t){ 0, (int32_t)i, (int32_t)j };
        }
        qsort(dis->v, (size_t)dis->n, sizeof *dis->v, cmp_pair_ij);   /* drop repeats, then draw more */
        long u = 0;
        for (long k = 0; k < dis->n; k++)
            if (!u || cmp_pair_ij(&dis->v[u - 1], &dis->v[k])) dis->v[u++] = dis->v[k];
        dis->n = u;
    }
    g_pairct.dissimilar_tries = t;
}

/* The co-located pairs, then the others, each sorted by (i, j). */
static int write_rows(const pair_list_t *sim, const pair_list_t *dis)
{
    for (int pass = 0; pass < 2; pass++) {
        const pair_list_t *l = pass ? dis : sim;
        for (long k = 0; k < l->n; k++) {
            uint8_t b[8];
            lrv_le_put_u32(b, (uint32_t)l->v[k].i);
            lrv_le_put_u32(b + 4, (uint32_t)l->v[k].j);
            if (lrv_npy_row(&g_pair_out[0], b)) return -1;
            b[0] = pass ? 0 : 1;
            if (lrv_npy_row(&g_pair_out[1], b)) return -1;
        }
    }
    return 0;
}

/* Finds the pairs and writes their rows; 0 on success. */
static int write_pairs(const ds_opts_t *o)
{
    pair_list_t sim = { NULL, 0, o->pairs < 65536 ? o->pairs : 65536 };   /* grows up to o->pairs */
    pair_list_t dis = { NULL, 0, 0 };
    lrv_qt_t *qt = NULL;
    int rc = -1;
    sim.v = malloc((size_t)sim.cap * sizeof *sim.v);
    if (!sim.v) { OOM(); goto out; }
    if (build_tree(&qt) || find_similar(o, qt, &sim)) goto out;
    dis.cap = sim.n + 1;
    dis.v = malloc((size_t)dis.cap * sizeof *dis.v);
    if (!dis.v) { OOM(); goto out; }
    draw_dissimilar(o, sim.n, &dis);
    qsort(sim.v, (size_t)sim.n, sizeof *sim.v, cmp_pair_ij);
    g_pairct.similar = sim.n;
    g_pairct.dissimilar = dis.n;
    rc = write_rows(&sim, &dis);
out:
    lrv_qt_destroy(qt);
    free(sim.v);
    free(dis.v);
    return rc;
}

int ds_pairs_end(const ds_opts_t *o, int rc)
{
    if (!o->pairs) return rc;
    const double tp = ds_now_s();
    if (!rc && write_pairs(o)) rc = 1;
    for (int k = 0; k < 2; k++)
        if (lrv_npy_close(&g_pair_out[k])) rc = 1;
    if (!rc)
        fprintf(stderr,
                PROG ": pairs: %ld of %ld windows posed; %ld co-located candidates (<= %g m, frames >= %g s "
                "apart), %ld kept; %ld non-co-located (> %g m) from %ld draws; %.1f s\n",
                g_pairct.valid, (long)g_n_pw, g_pairct.candidates, o->pair_r, o->pair_dt, g_pairct.similar,
                g_pairct.dissimilar, o->pair_far, g_pairct.dissimilar_tries, ds_now_s() - tp);
    free(g_pw);
    g_pw = NULL;
    return rc;
}

void ds_pairs_meta_rule(FILE *f)
{
    fprintf(f, "  \"pair_rule\": ");
    ds_json_str(f, PAIR_RULE);
    fprintf(f, ",\n  \"pair_counts\": {\"windows\": %ld, \"posed\": %ld, \"co_located_candidates\": %ld, "
               "\"co_located\": %ld, \"non_co_located\": %ld, \"non_co_located_draws\": %ld, "
               "\"quadtree\": {\"max_depth\": %d, \"leaf\": %d}},\n",
            (long)g_n_pw, g_pairct.valid, g_pairct.candidates, g_pairct.similar, g_pairct.dissimilar,
            g_pairct.dissimilar_tries, DS_QT_DEPTH, DS_QT_LEAF);
}

void ds_pairs_meta_files(FILE *f)
{
    const long m = g_pairct.similar + g_pairct.dissimilar;
    fprintf(f, "    \"pairs.npy\": {\"dtype\": \"<i4\", \"shape\": [%ld, 2], \"what\": \"two row indices "
               "into the window arrays, i < j; the co-located pairs first, then the non-co-located, each sorted "
               "by (i, j); see pair_rule\"},\n", m);
    fprintf(f, "    \"pairs_similar.npy\": {\"dtype\": \"|u1\", \"shape\": [%ld], \"what\": \"1 co-located "
               "(the same world spot), 0 not\"}\n", m);
}
