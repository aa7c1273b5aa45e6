/* bands.h - SPEC 4's seven distance bands: the one table the long-range
 * pyramid (pyramid.c: one row per band) and the stereo supervisor
 * (sup_labels.c: the window size of a ground range, sup_band_of_range and
 * sup_band_window) both read, so the rows the classifier sees and the
 * windows the supervisor labels are cut by the same numbers.
 *
 * Band k (0 nearest .. 6 farthest) covers [near_m, far_m):
 *     4-11, 11-17.5, 17.5-27.8, 27.8-44.2, 44.2-70.4, 70.4-112, 112-inf m
 * (far_m of band 6 is 1e30, standing for +inf; band k's far_m is band
 * k + 1's near_m).  They are SPEC 4's ground ranges: the supervisor reads
 * them so, the pyramid as camera depths (pyramid.h).  sub is the band's
 * subsampling, image pixels per pyramid pixel,
 * s_k = 6.7^((6-k)/6) as the nearest float: 6.7, 4.8797286, 3.5539927,
 * 2.5884358, 1.8852036, 1.3730272, 1.0 (exactly 6.7f and 1.0f at the ends).
 *
 * A const table in flight memory: no state, nothing to initialise. */
#ifndef LRV_BANDS_H
#define LRV_BANDS_H

#define BAND_COUNT 7

typedef struct {
    float near_m;   /* near edge of the band, m */
    float far_m;    /* far edge, m (1e30 for the last band) */
    float sub;      /* subsampling s_k, image px per pyramid px */
} band_t;

/* band_table[k] is band k, k = 0 .. BAND_COUNT - 1. */
extern const band_t band_table[BAND_COUNT];

#endif
