/* lrplan.c - the long-range planner: Dijkstra over the h-polar costs; see
 * lrplan.h. */
#include "lrplan.h"

#include <math.h>
#include <string.h>

#include "lrv_assert.h"
#include "lrv_math.h"

#define LP_PI 3.14159265358979323846
#define LP_NOT_QUEUED (-1)
#define LP_SETTLED (-2)

void lp_cfg_default(lp_cfg_t *cfg)
{
    if (!cfg) return;
    memset(cfg, 0, sizeof *cfg);
    cfg->max_map_age_ns = INT64_C(2000000000);
    cfg->period_ns = LP_PERIOD_NS;
}

const char *lp_cfg_check(const lp_cfg_t *cfg)
{
    if (!cfg) return "cfg";
    if (cfg->max_map_age_ns < 0 || cfg->max_map_age_ns > INT64_C(3600000000000)) return "max_map_age_ns";
    if (cfg->period_ns < 0) return "period_ns";
    return NULL;
}

static uint32_t len_mm(double m)
{
    const int32_t v = lrv_round_f64_s32(m * 1000.0);
    return v < 1 ? 1u : (uint32_t)v;
}

static void build_lengths(lp_state_t *s)
{
    double sh, ch, s1, c1;
    lrv_sincos_det(LP_PI / 360.0, &sh, &ch);   /* half a sector */
    lrv_sincos_det(LP_PI / 180.0, &s1, &c1);   /* one sector */
    for (int i = 0; i < HP_ROWS; i++) {
        double r = 0.0;
        (void)hp_cell_centre(i, 0, &r, NULL);
        s->row_centre_m[i] = r;
    }
    for (int k = 0; k < HP_SECTORS; k++) {
        double b = 0.0;
        (void)hp_cell_centre(0, k, NULL, &b);
        lrv_sincos_det(b, &s->sec_sin[k], &s->sec_cos[k]);
    }
    for (int i = 0; i < HP_ROWS; i++) {
        const double a = s->row_centre_m[i];
        s->lat_mm[i] = len_mm(2.0 * a * sh);
        s->rad_mm[i] = s->diag_mm[i] = 0u;
        if (i + 1 < HP_ROWS) {
            const double b = s->row_centre_m[i + 1];
            s->rad_mm[i] = len_mm(b - a);
            s->diag_mm[i] = len_mm(sqrt(a * a + b * b - 2.0 * a * b * c1));
        }
    }
}

lrv_status_t lp_init(lp_state_t *s, const lp_cfg_t *cfg)
{
    if (!s || !cfg) return LRV_ERR_ARG;
    s->ready = 0;
    if (lp_cfg_check(cfg)) return LRV_ERR_RANGE;
    s->cfg = *cfg;
    build_lengths(s);
    s->n_heap = 0;
    s->last_t_ns = INT64_MIN;
    lrv_telemetry_init(&s->tel, cfg->period_ns);
    s->ready = 1;
    return LRV_OK;
}

uint32_t lp_edge_len_mm(const lp_state_t *s, int32_t a, int32_t b)
{
    if (!s || !s->ready || a < 0 || b < 0 || a > LP_HUB || b > LP_HUB || a == b) return 0u;
    if (a == LP_HUB || b == LP_HUB) return (a == LP_HUB ? b : a) < HP_SECTORS ? LP_HUB_MM : 0u;
    const int32_t ia = a / HP_SECTORS, ib = b / HP_SECTORS;
    int32_t ds = (b % HP_SECTORS - a % HP_SECTORS + HP_SECTORS) % HP_SECTORS;
    if (ds > HP_SECTORS / 2) ds = HP_SECTORS - ds;
    const int32_t di = ib - ia;
    if (ds > 1 || di < -1 || di > 1) return 0u;
    if (di == 0) return s->lat_mm[ia];
    return ds == 0 ? s->rad_mm[ia < ib ? ia : ib] : s->diag_mm[ia < ib ? ia : ib];
}

/* ---- the indexed binary heap on (dist, node) -------------------------------- */

static int heap_less(const lp_state_t *s, int32_t a, int32_t b)
{
    return s->dist[a] < s->dist[b] || (s->dist[a] == s->dist[b] && a < b);
}

static void heap_swap(lp_state_t *s, int32_t i, int32_t j)
{
    const int32_t t = s->heap[i];
    s->heap[i] = s->heap[j];
    s->heap[j] = t;
    s->pos[s->heap[i]] = i;
    s->pos[s->heap[j]] = j;
}

static void heap_up(lp_state_t *s, int32_t i)
{
    while (i > 0 && heap_less(s, s->heap[i], s->heap[(i - 1) / 2])) {   /* depth <= 17 */
        heap_swap(s, i, (i - 1) / 2);
        i = (i - 1) / 2;
    }
}

static void heap_down(lp_state_t *s, int32_t i)
{
    for (;;) {   /* each pass moves i at least one level down: at most 17 */
        const int32_t l = 2 * i + 1, r = l + 1;
        int32_t m = i;
        if (l < s->n_heap && heap_less(s, s->heap[l], s->heap[m])) m = l;
        if (r < s->n_heap && heap_less(s, s->heap[r], s->heap[m])) m = r;
        if (m == i) return;
        heap_swap(s, i, m);
        i = m;
    }
}

/* Inserts node v, or moves it up after its dist fell. */
static void heap_update(lp_state_t *s, int32_t v)
{
    if (s->pos[v] == LP_NOT_QUEUED) {
        s->heap[s->n_heap] = v;
        s->pos[v] = s->n_heap++;
    }
    heap_up(s, s->pos[v]);
}

static int32_t heap_pop(lp_state_t *s)
{
    const int32_t top = s->heap[0];
    heap_swap(s, 0, --s->n_heap);
    s->pos[top] = LP_SETTLED;
    if (s->n_heap > 0) heap_down(s, 0);
    return top;
}

/* ---- Dijkstra ------------------------------------------------------------ */

typedef struct {
    const uint8_t *cost;          /* the map's, HP_CELLS */
    uint8_t lethal;               /* its cost_lethal */
} lp_map_t;

static int is_lethal(const lp_map_t *m, int32_t v)
{
    return v < HP_CELLS && m->cost[v] >= m->lethal;
}

/* The neighbours of cell u (not LP_HUB): up to 8 cells, plus LP_HUB in row 0. */
static int neighbours(int32_t u, int32_t nb[9])
{
    const int32_t i = u / HP_SECTORS, k = u % HP_SECTORS;
    const int32_t kl = k == 0 ? HP_SECTORS - 1 : k - 1, kr = k == HP_SECTORS - 1 ? 0 : k + 1;
    int n = 0;
    nb[n++] = i * HP_SECTORS + kl;
    nb[n++] = i * HP_SECTORS + kr;
    for (int d = -1; d <= 1; d += 2) {
        const int32_t j = i + d;
        if (j < 0 || j >= HP_ROWS) continue;
        nb[n++] = j * HP_SECTORS + kl;
        nb[n++] = j * HP_SECTORS + k;
        nb[n++] = j * HP_SECTORS + kr;
    }
    if (i == 0) nb[n++] = LP_HUB;
    return n;
}

/* (cost_a + cost_b) * len; the hub takes the other end's cost */
static uint64_t edge_cost(const lp_state_t *s, const lp_map_t *m, int32_t a, int32_t b)
{
    const uint32_t ca = m->cost[a == LP_HUB ? b : a], cb = m->cost[b == LP_HUB ? a : b];
    return (uint64_t)(ca + cb) * (uint64_t)lp_edge_len_mm(s, a, b);
}

static void relax(lp_state_t *s, const lp_map_t *m, int32_t u, int32_t v)
{
    if (s->pos[v] == LP_SETTLED || is_lethal(m, v)) return;
    const uint64_t d = s->dist[u] + edge_cost(s, m, u, v);
    if (d < s->dist[v]) {
        s->dist[v] = d;
        heap_update(s, v);
    }
}

static void dijkstra(lp_state_t *s, const lp_map_t *m, int32_t target)
{
    for (int32_t v = 0; v < LP_NODES; v++) {
        s->dist[v] = UINT64_MAX;
        s->pos[v] = LP_NOT_QUEUED;
    }
    s->n_heap = 0;
    if (target < 0) return;
    s->dist[target] = 0;
    heap_update(s, target);
    for (int32_t it = 0; it < LP_NODES && s->n_heap > 0; it++) {   /* each node is popped once */
        const int32_t u = heap_pop(s);
        if (u == LP_HUB) {
            for (int32_t k = 0; k < HP_SECTORS; k++) relax(s, m, u, k);
            continue;
        }
        int32_t nb[9];
        const int n = neighbours(u, nb);
        for (int j = 0; j < n; j++) relax(s, m, u, nb[j]);
    }
}

/* ---- goal and route ------------------------------------------------------ */

/* The non-lethal cell whose centre is nearest (gx, gy), relative to the map
 * centre in metres; -1 if every cell is lethal. */
static int32_t nearest_open(const lp_state_t *s, const lp_map_t *m, double gx, double gy)
{
    int32_t best = -1;
    double bd = 0.0;
    for (int32_t c = 0; c < HP_CELLS; c++) {
        if (is_lethal(m, c)) continue;
        const double r = s->row_centre_m[c / HP_SECTORS];
        const double dx = r * s->sec_cos[c % HP_SECTORS] - gx, dy = r * s->sec_sin[c % HP_SECTORS] - gy;
        const double d = dx * dx + dy * dy;
        if (best < 0 || d < bd) {
            best = c;
            bd = d;
        }
    }
    return best;
}

static int32_t sector_gap(int32_t a, int32_t b)
{
    const int32_t d = (a - b + HP_SECTORS) % HP_SECTORS;
    return d > HP_SECTORS / 2 ? HP_SECTORS - d : d;
}

/* route[0]: the row-0 cell the robot leaves by (lrplan.h), -1 if none */
static int32_t first_cell(const lp_state_t *s, const lp_map_t *m, float yaw)
{
    const int32_t hs = hp_sector_of_bearing((double)yaw);
    int32_t best = -1;
    uint64_t bv = UINT64_MAX;
    for (int32_t k = 0; k < HP_SECTORS; k++) {
        if (s->dist[k] == UINT64_MAX) continue;
        const uint64_t v = s->dist[k] + edge_cost(s, m, LP_HUB, k);
        if (best < 0 || v < bv || (v == bv && sector_gap(k, hs) < sector_gap(best, hs))) {
            best = k;
            bv = v;
        }
    }
    return best;
}

/* The next cell of the route after u (lrplan.h), -1 at the target. */
static int32_t next_cell(const lp_state_t *s, const lp_map_t *m, int32_t u)
{
    int32_t nb[9], best = -1;
    uint64_t bv = UINT64_MAX;
    const int n = neighbours(u, nb);
    for (int j = 0; j < n; j++) {
        const int32_t v = nb[j];
        if (v == LP_HUB || s->dist[v] >= s->dist[u]) continue;
        const uint64_t e = s->dist[v] + edge_cost(s, m, u, v);
        if (best < 0 || e < bv || (e == bv && (s->dist[v] < s->dist[best] ||
                                              (s->dist[v] == s->dist[best] && v < best)))) {
            best = v;
            bv = e;
        }
    }
    return best;
}

static void make_route(const lp_state_t *s, const lp_map_t *m, float yaw, lp_out_t *out)
{
    out->n_route = 0;
    int32_t u = first_cell(s, m, yaw);
    while (u >= 0 && out->n_route < LP_MAX_ROUTE) {   /* dist falls strictly at every step */
        out->route[out->n_route++] = u;
        u = s->dist[u] == 0 ? -1 : next_cell(s, m, u);
    }
    for (int32_t i = out->n_route; i < LP_MAX_ROUTE; i++) out->route[i] = -1;
}

/* ---- the step -------------------------------------------------------------- */

static int finite_in(double x, double lim)
{
    return x >= -lim && x <= lim;
}

static lrv_status_t check_in(const lp_state_t *s, const lp_in_t *in)
{
    const hp_out_t *map = in->map;
    if (in->stamp.t_ns <= s->last_t_ns) return LRV_ERR_RANGE;
    if (!finite_in(in->goal_x_m, LP_MAX_GOAL_M) || !finite_in(in->goal_y_m, LP_MAX_GOAL_M)) return LRV_ERR_RANGE;
    if (map->stamp.t_ns > in->stamp.t_ns ||
        (uint64_t)in->stamp.t_ns - (uint64_t)map->stamp.t_ns > (uint64_t)s->cfg.max_map_age_ns)
        return LRV_ERR_RANGE;
    if (!finite_in(map->centre_x_m, HP_MAX_POS_M) || !finite_in(map->centre_y_m, HP_MAX_POS_M)) return LRV_ERR_RANGE;
    if (map->cost_lethal == 0) return LRV_ERR_RANGE;
    return LRV_OK;
}

static void write_costs(const lp_state_t *s, lp_out_t *out)
{
    for (int32_t c = 0; c < HP_CELLS; c++)
        out->cost_to_goal[c] = s->dist[c] >= (uint64_t)LP_UNREACHABLE ? (s->dist[c] == UINT64_MAX ? LP_UNREACHABLE
                                                                                              : LP_UNREACHABLE - 1u)
                                                                       : (uint32_t)s->dist[c];
}

lrv_status_t lp_step(lp_state_t *s, const lp_in_t *in, lp_out_t *out)
{
    if (!s || !in || !out || !in->map) return LRV_ERR_ARG;
    if (!s->ready) return LRV_ERR_STATE;
    const lrv_status_t st = check_in(s, in);
    if (st != LRV_OK) return st;
    const int64_t t0 = lrv_telemetry_start(&s->cfg.clock);
    const hp_out_t *map = in->map;
    const lp_map_t m = { map->cost, map->cost_lethal };
    s->last_t_ns = in->stamp.t_ns;
    out->stamp = map->stamp;
    out->pose = map->pose;
    out->centre_x_m = map->centre_x_m;
    out->centre_y_m = map->centre_y_m;
    out->goal_x_m = in->goal_x_m;
    out->goal_y_m = in->goal_y_m;
    out->reserved = 0;
    out->goal_cell = hp_cell_of_world(map->centre_x_m, map->centre_y_m, in->goal_x_m, in->goal_y_m);
    int32_t target = out->goal_cell;
    (void)LRV_ASSERT(&s->tel, target >= 0 && target < HP_CELLS);
    out->goal_blocked = (uint8_t)(target >= 0 && is_lethal(&m, target));
    if (target < 0 || out->goal_blocked)
        target = nearest_open(s, &m, in->goal_x_m - map->centre_x_m, in->goal_y_m - map->centre_y_m);
    dijkstra(s, &m, target);
    out->reachable = (uint8_t)(s->dist[LP_HUB] != UINT64_MAX);
    write_costs(s, out);
    make_route(s, &m, map->pose.att_rad[2], out);
    if (!out->reachable) out->n_route = 0;
    lrv_telemetry_stop(&s->tel, &s->cfg.clock, t0);
    return LRV_OK;
}

lrv_status_t lp_telemetry(const lp_state_t *s, lrv_telemetry_t *out)
{
    if (!s || !out) return LRV_ERR_ARG;
    *out = s->tel;
    return LRV_OK;
}
