/* nav_drive_eval.c - the h-polar map against the world's lethal raster
 * (nav_drive.h, "Map accuracy"). */
#include "hpolar_geom.h"
#include "nav/nav_drive_internal.h"

/* The band of range r, -1 beyond the last. */
static int band_of(double r)
{
    for (int b = 0; b < ND_BANDS; b++)
        if (r >= nd_band_lo_m[b] && r < nd_band_lo_m[b + 1]) return b;
    return -1;
}

void nd_eval_map(nd_t *d, nd_result_t *res)
{
    const hp_out_t *m = &d->hp_out;
    const uint8_t unexp = m->cost_unexplored, lethal = m->cost_lethal;
    for (int i = 0; i < HP_ROWS - 1; i++) {
        const int b = band_of(hp_row_radius_m(i));
        if (b < 0) continue;
        nd_acc_t *a = &res->acc[b];
        for (int s = 0; s < HP_SECTORS; s++) {
            const int32_t cell = i * HP_SECTORS + s;
            sim_lethal_count_t n;
            if (sim_lethal_hpolar_cell(&d->truth, m->centre_x_m, m->centre_y_m, cell, &n) != LRV_OK || n.cells == 0)
                continue;
            const uint8_t c = m->cost[cell];
            const int says_lethal = c == lethal || c > unexp, says_free = c < unexp;
            const int is_lethal = n.lethal > 0;
            a->cells++;
            if (is_lethal) a->true_lethal++;
            else a->true_free++;
            if (!says_lethal && !says_free) continue;
            a->known++;
            if (says_lethal == is_lethal) a->correct++;
            if (says_lethal && is_lethal) a->found_lethal++;
            if (says_free && !is_lethal) a->found_free++;
        }
    }
    res->acc_evals++;
}
