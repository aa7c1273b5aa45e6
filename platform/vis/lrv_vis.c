/* lrv_vis.c - see lrv_vis.h. */
#include "vis/lrv_vis.h"

#include <math.h>
#include <string.h>

void lrv_vis_ramp(double t, uint8_t out[3])
{
    static const double k[6][3] = { { 48, 18, 59 }, { 40, 140, 250 }, { 30, 220, 160 },
                                    { 190, 240, 50 }, { 250, 140, 30 }, { 130, 10, 5 } };
    double u = (t < 0 ? 0 : t > 1 ? 1 : t) * 5.0, f;
    int i = (int)u, c;
    if (i > 4) i = 4;
    f = u - i;
    for (c = 0; c < 3; c++) out[c] = (uint8_t)(k[i][c] + f * (k[i + 1][c] - k[i][c]) + 0.5);
}

void lrv_vis_depth(const float *depth_m, size_t n, double max_m, uint8_t *rgb)
{
    size_t i;
    double lmax = log(max_m > 1.0 ? max_m : 2.0);
    for (i = 0; i < n; i++) {
        double d = depth_m[i];
        if (!(d > 0.0)) memset(rgb + 3 * i, 0, 3);
        else lrv_vis_ramp(log(d < 1.0 ? 1.0 : d) / lmax, rgb + 3 * i);
    }
}

void lrv_vis_classes(const uint8_t *cls, const uint8_t *base, size_t n, uint8_t *rgb)
{
    static const uint8_t tint[3][3] = { { 40, 200, 40 }, { 230, 30, 30 }, { 90, 150, 255 } };
    size_t i;
    unsigned k;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            unsigned b = base ? base[3 * i + k] : 0u;
            if (cls[i] > 2) rgb[3 * i + k] = (uint8_t)b;
            else rgb[3 * i + k] = base ? (uint8_t)((b + 2u * tint[cls[i]][k]) / 3u) : tint[cls[i]][k];
        }
}
