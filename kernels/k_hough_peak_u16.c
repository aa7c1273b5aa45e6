/* k_hough_peak_u16.c - the strongest Hough cell; see k_hough_peak_u16.h. */
#include "k_hough_peak_u16.h"

#include <stddef.h>

lrv_status_t k_hough_peak_u16(const k_hough_table_t *t, const k_hough_votes_t *votes,
                              k_hough_peak_t *peak)
{
    uint32_t best_c = 0u, c, k;
    uint16_t best_v = 0u;
    const uint16_t *row;
    k_hough_peak_t pk;
    lrv_status_t st;
    if (!t || !votes || !peak)
        return LRV_ERR_ARG;
    if (!k_hough_table_ready(t))
        return LRV_ERR_STATE;
    /* the first row whose maximum beats every earlier row's holds the first
     * cell of the global maximum; the row maxima vectorise */
    for (c = 0; c < (uint32_t)K_HOUGH_NORMALS; c++) {
        uint16_t m = 0u;
        row = votes->v + (size_t)c * K_HOUGH_BINS;
        for (k = 0; k < (uint32_t)K_HOUGH_BINS; k++)
            m = row[k] > m ? row[k] : m;
        if (m > best_v) {                        /* strict: the first maximum wins */
            best_v = m;
            best_c = c;
        }
    }
    row = votes->v + (size_t)best_c * K_HOUGH_BINS;
    for (k = 0; k + 1u < (uint32_t)K_HOUGH_BINS && row[k] != best_v; k++)
        ;
    pk.i_pitch = (int)(best_c / K_HOUGH_BINS);
    pk.j_roll = (int)(best_c % K_HOUGH_BINS);
    pk.k_off = (int)k;
    pk.votes = best_v;
    st = k_hough_cell_plane(t, pk.i_pitch, pk.j_roll, pk.k_off, &pk.plane);
    if (st != LRV_OK)
        return st;
    *peak = pk;
    return LRV_OK;
}
