/* k_hough_table.c - the Hough table and the plane of a cell; see
 * k_hough_table.h. */
#include "k_hough_table.h"

#include "lrv_fixed.h"

lrv_status_t k_hough_table_init(k_hough_table_t *t, float slope_max,
                                int32_t off_min_mm, int32_t off_max_mm)
{
    int i, j, c;
    uint32_t u, range;
    if (!t)
        return LRV_ERR_ARG;
    t->off_range_mm = 0u;
    if (!(slope_max > 0.0f && slope_max <= K_HOUGH_SLOPE_MAX_LIMIT))   /* NaN too */
        return LRV_ERR_RANGE;
    if (off_min_mm < -K_HOUGH_OFF_LIMIT_MM || off_min_mm > K_HOUGH_OFF_LIMIT_MM ||
        off_max_mm < -K_HOUGH_OFF_LIMIT_MM || off_max_mm > K_HOUGH_OFF_LIMIT_MM ||   /* no overflow below */
        off_max_mm - off_min_mm < K_HOUGH_OFF_RANGE_MIN_MM ||
        off_max_mm - off_min_mm > K_HOUGH_OFF_RANGE_MAX_MM)
        return LRV_ERR_RANGE;
    t->slope_max = slope_max;
    t->off_min_mm = off_min_mm;
    t->off_max_mm = off_max_mm;
    for (i = 0; i < K_HOUGH_BINS; i++)
        for (j = 0; j < K_HOUGH_BINS; j++) {
            double n[3];
            k_hough_normal_get(slope_max, i, j, n);
            for (c = 0; c < 3; c++)       /* |n * 2^14| <= 2^14: exact, no saturation */
                t->n_q1_14[i * K_HOUGH_BINS + j][c] = (int16_t)lrv_round_f64_s32(n[c] * 16384.0);
        }
    range = (uint32_t)(off_max_mm - off_min_mm);
    for (u = 0; u < range; u++)
        t->off_bin[u] = (uint8_t)((u * (uint32_t)K_HOUGH_BINS) / range);   /* < 2^21: exact */
    for (; u <= (uint32_t)K_HOUGH_OFF_RANGE_MAX_MM; u++)
        t->off_bin[u] = (uint8_t)K_HOUGH_BINS;
    /* 8191 - off_min_mm * 2^14, |off_min_mm| <= 65535: formed in uint32_t */
    t->off_bias = 8191u - (uint32_t)off_min_mm * 16384u;
    t->off_range_mm = range;                /* last: marks the table usable */
    return LRV_OK;
}

lrv_status_t k_hough_cell_plane(const k_hough_table_t *t, int i_pitch, int j_roll, int k_off,
                                k_plane_t *plane)
{
    double n[3], centre_mm;
    if (!t || !plane)
        return LRV_ERR_ARG;
    if (i_pitch < 0 || i_pitch >= K_HOUGH_BINS || j_roll < 0 || j_roll >= K_HOUGH_BINS || k_off < 0 ||
        k_off >= K_HOUGH_BINS)
        return LRV_ERR_RANGE;
    if (!k_hough_table_ready(t))
        return LRV_ERR_STATE;
    k_hough_normal_get(t->slope_max, i_pitch, j_roll, n);
    centre_mm = (double)t->off_min_mm +
                ((double)k_off + 0.5) * (double)t->off_range_mm / (double)K_HOUGH_BINS;
    plane->n[0] = (float)n[0];
    plane->n[1] = (float)n[1];
    plane->n[2] = (float)n[2];
    plane->d = (float)(centre_mm / 1000.0);
    return LRV_OK;
}
