/* k_gauss.h - what the Gaussian family shares: the taps' format and bounds,
 * the flag bits k_gauss_window3_u8 weighs, and the taps' sum.
 *
 *   k_gauss_taps_u16.h     quantized taps that sum exactly to one
 *   k_gauss_window3_u8.h   weighted G/F/O fractions of one window (seed 4.4.3)
 *   k_gauss_sep_u8.h       dense separable blur of a u8 image
 *
 * Taps are UQ1.15: uint16_t holding weight * 32768, so one is 32768
 * (K_GAUSS_ONE_UQ1_15).  Unsigned because a one-tap kernel, or a narrow
 * sigma, puts the whole 32768 in the centre tap, which int16_t cannot hold.
 */
#ifndef K_GAUSS_H
#define K_GAUSS_H

#include <stdint.h>

#define K_GAUSS_MAX_TAPS    255            /* longest kernel (and window side) */
#define K_GAUSS_ONE_UQ1_15  32768          /* one in UQ1.15 */
#define K_GAUSS_MAX_DIM     8192           /* bound on the images' width and height */

/* Flag bits of the map k_gauss_window3_u8 weighs (one fraction each). */
#define K_GAUSS_FLAG_GROUND   0x01u
#define K_GAUSS_FLAG_FOOTLINE 0x02u
#define K_GAUSS_FLAG_OBSTACLE 0x04u

/* Sum of n UQ1.15 taps, 0 <= n <= K_GAUSS_MAX_TAPS: at most 255 * 65535 <
 * 2^24, so it cannot wrap.  The kernels check it against
 * K_GAUSS_ONE_UQ1_15, which is what bounds their accumulators. */
static inline uint32_t k_gauss_taps_sum(const uint16_t *taps_uq1_15, int32_t n)
{
    uint32_t s = 0;
    int32_t i;
    for (i = 0; i < n; i++)
        s += taps_uq1_15[i];
    return s;
}

#endif
