/* lrv_quadtree.c - point quad-tree over world x, y (see lrv_quadtree.h).
 *
 * Nodes and points live in two growing arrays; a leaf's points form a singly
 * linked list through next[].  The four children of a node are contiguous
 * (first child index in `child`, -1 for a leaf), quadrant q = east + 2 north. */
#include "eval/lrv_quadtree.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double x0, y0, x1, y1;
    int32_t child;              /* first of four children, -1: leaf */
    int32_t head;               /* leaf: first point, -1 none */
    int32_t count;              /* leaf: points in the list */
    int32_t depth;
} qt_node_t;

struct lrv_qt {
    qt_node_t *node;
    size_t n_node, cap_node;
    double *px, *py;
    int32_t *id, *next;
    size_t n_pt, cap_pt;
    int max_depth, leaf_cap, deepest;
};

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap : 64;
    while (c < need) {
        if (c > ((size_t)INT32_MAX) / 2) return -1;
        c *= 2;
    }
    void *q = realloc(*p, c * elem);
    if (!q) return -1;
    *p = q;
    *cap = c;
    return 0;
}

lrv_status_t lrv_qt_create(double x0, double y0, double x1, double y1, int max_depth, int leaf_cap, lrv_qt_t **out)
{
    if (!out) return LRV_ERR_ARG;
    *out = NULL;
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1) || x1 < x0 || y1 < y0 || max_depth < 1 ||
        max_depth > LRV_QT_MAX_DEPTH || leaf_cap < 1)
        return LRV_ERR_ARG;
    lrv_qt_t *t = calloc(1, sizeof *t);
    if (!t) return LRV_ERR_SIZE;
    t->max_depth = max_depth;
    t->leaf_cap = leaf_cap;
    if (grow((void **)&t->node, &t->cap_node, 1, sizeof *t->node)) {
        free(t);
        return LRV_ERR_SIZE;
    }
    t->node[0] = (qt_node_t){ x0, y0, x1, y1, -1, -1, 0, 0 };
    t->n_node = 1;
    *out = t;
    return LRV_OK;
}

void lrv_qt_destroy(lrv_qt_t *qt)
{
    if (!qt) return;
    free(qt->node);
    free(qt->px);
    free(qt->py);
    free(qt->id);
    free(qt->next);
    free(qt);
}

static int quadrant(const qt_node_t *n, double x, double y)
{
    const double mx = n->x0 + (n->x1 - n->x0) * 0.5, my = n->y0 + (n->y1 - n->y0) * 0.5;
    return (x >= mx) + 2 * (y >= my);
}

/* Splits leaf k into four, moves its points, and splits any child still
 * over capacity (recursion bounded by max_depth). */
static int split(lrv_qt_t *t, int32_t k)
{
    if (grow((void **)&t->node, &t->cap_node, t->n_node + 4, sizeof *t->node)) return -1;
    qt_node_t *n = &t->node[k];
    const double mx = n->x0 + (n->x1 - n->x0) * 0.5, my = n->y0 + (n->y1 - n->y0) * 0.5;
    const int32_t c0 = (int32_t)t->n_node;
    for (int q = 0; q < 4; q++) {
        qt_node_t *c = &t->node[c0 + q];
        c->x0 = (q & 1) ? mx : n->x0;
        c->x1 = (q & 1) ? n->x1 : mx;
        c->y0 = (q & 2) ? my : n->y0;
        c->y1 = (q & 2) ? n->y1 : my;
        c->child = -1;
        c->head = -1;
        c->count = 0;
        c->depth = n->depth + 1;
    }
    t->n_node += 4;
    if (n->depth + 1 > t->deepest) t->deepest = n->depth + 1;
    int32_t p = n->head;
    while (p >= 0) {
        const int32_t nx = t->next[p];
        qt_node_t *c = &t->node[c0 + quadrant(n, t->px[p], t->py[p])];
        t->next[p] = c->head;
        c->head = p;
        c->count++;
        p = nx;
    }
    n->child = c0;
    n->head = -1;
    n->count = 0;
    for (int q = 0; q < 4; q++) {
        const qt_node_t *c = &t->node[c0 + q];
        if (c->count > t->leaf_cap && c->depth < t->max_depth && split(t, c0 + q)) return -1;
    }
    return 0;
}

lrv_status_t lrv_qt_insert(lrv_qt_t *qt, double x, double y, int32_t id)
{
    if (!qt) return LRV_ERR_ARG;
    const qt_node_t *r = &qt->node[0];
    if (!isfinite(x) || !isfinite(y) || x < r->x0 || x > r->x1 || y < r->y0 || y > r->y1) return LRV_ERR_RANGE;
    if (qt->n_pt >= (size_t)INT32_MAX) return LRV_ERR_SIZE;
    const size_t need = qt->n_pt + 1;
    size_t c1 = qt->cap_pt, c2 = qt->cap_pt, c3 = qt->cap_pt, c4 = qt->cap_pt;
    if (grow((void **)&qt->px, &c1, need, sizeof *qt->px) || grow((void **)&qt->py, &c2, need, sizeof *qt->py) ||
        grow((void **)&qt->id, &c3, need, sizeof *qt->id) || grow((void **)&qt->next, &c4, need, sizeof *qt->next))
        return LRV_ERR_SIZE;   /* the arrays that grew keep working: capacities only ever rise */
    qt->cap_pt = c1 < c2 ? c1 : c2;
    if (c3 < qt->cap_pt) qt->cap_pt = c3;
    if (c4 < qt->cap_pt) qt->cap_pt = c4;
    const int32_t p = (int32_t)qt->n_pt;
    qt->px[p] = x;
    qt->py[p] = y;
    qt->id[p] = id;
    int32_t k = 0;
    for (int d = 0; d <= LRV_QT_MAX_DEPTH && qt->node[k].child >= 0; d++)
        k = qt->node[k].child + quadrant(&qt->node[k], x, y);
    qt_node_t *n = &qt->node[k];
    qt->next[p] = n->head;
    n->head = p;
    n->count++;
    qt->n_pt++;
    if (n->count > qt->leaf_cap && n->depth < qt->max_depth && split(qt, k)) return LRV_ERR_SIZE;
    return LRV_OK;
}

lrv_status_t lrv_qt_query(const lrv_qt_t *qt, double x, double y, double r, int32_t *ids, size_t cap,
                          size_t *n_found)
{
    if (n_found) *n_found = 0;
    if (!qt || !n_found || (!ids && cap) || !isfinite(x) || !isfinite(y) || !isfinite(r) || r < 0.0)
        return LRV_ERR_ARG;
    int32_t stack[4 * (LRV_QT_MAX_DEPTH + 1)];
    int sp = 0;
    size_t n = 0;
    const double r2 = r * r;
    stack[sp++] = 0;
    while (sp > 0) {
        const qt_node_t *nd = &qt->node[stack[--sp]];
        const double dx = x < nd->x0 ? nd->x0 - x : x > nd->x1 ? x - nd->x1 : 0.0;
        const double dy = y < nd->y0 ? nd->y0 - y : y > nd->y1 ? y - nd->y1 : 0.0;
        if (dx * dx + dy * dy > r2) continue;
        if (nd->child >= 0) {
            for (int q = 0; q < 4; q++) stack[sp++] = nd->child + q;   /* <= 3 per level + 4: fits */
            continue;
        }
        for (int32_t p = nd->head; p >= 0; p = qt->next[p]) {
            const double ex = qt->px[p] - x, ey = qt->py[p] - y;
            if (ex * ex + ey * ey <= r2) {
                if (n < cap) ids[n] = qt->id[p];
                n++;
            }
        }
    }
    *n_found = n;
    return n > cap ? LRV_ERR_SIZE : LRV_OK;
}

size_t lrv_qt_count(const lrv_qt_t *qt) { return qt ? qt->n_pt : 0; }
size_t lrv_qt_nodes(const lrv_qt_t *qt) { return qt ? qt->n_node : 0; }
int lrv_qt_depth(const lrv_qt_t *qt) { return qt ? qt->deepest : 0; }
