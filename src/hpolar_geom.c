/* hpolar_geom.c - the h-polar map's rows, sectors and cells; see
 * hpolar_geom.h. */
#include "hpolar_geom.h"

#include <math.h>

#include "lrv_math.h"

#define HP_B (69300.0 / 850.0)
#define HP_A (0.2 * HP_B * (HP_B - 1.0))
#define HP_C (HP_NEAR_RANGE_M - HP_A / HP_B)
#define HP_TWO_PI 6.28318530717958647692
#define HP_SECTOR_RAD (HP_TWO_PI / HP_SECTORS)

double hp_row_radius_m(int i)
{
    if (i < 0 || i > HP_ROWS) return -1.0;
    if (i == HP_ROWS) return 1e30;
    if (i <= HP_NEAR_ROWS) return HP_NEAR_DEPTH_M * (double)i;
    if (i == HP_ROWS - 1) return HP_FAR_RANGE_M;        /* exact, not the formula's rounding */
    return HP_C + HP_A / (HP_B - (double)(i - HP_NEAR_ROWS));
}

int hp_row_of_range(double r)
{
    if (!(r >= 0.0)) return -1;
    if (r >= HP_FAR_RANGE_M) return HP_ROWS - 1;
    if (r < HP_NEAR_RANGE_M) {
        int i = (int)(r / HP_NEAR_DEPTH_M);             /* 0 <= r / 0.2 < 75: the cast is in range */
        if (i > HP_NEAR_ROWS - 1) i = HP_NEAR_ROWS - 1;
        /* the division may land one row off at an edge: settle on r_i <= r < r_{i+1} */
        if (i > 0 && r < hp_row_radius_m(i)) i--;
        else if (i < HP_NEAR_ROWS - 1 && r >= hp_row_radius_m(i + 1)) i++;
        return i;
    }
    /* invert r = C + A / (B - j): j = B - A / (r - C), then settle */
    {
        double jd = HP_B - HP_A / (r - HP_C);
        int j = jd < 0.0 ? 0 : jd > 74.0 ? 74 : (int)jd;
        int i = HP_NEAR_ROWS + j;
        while (i > HP_NEAR_ROWS && r < hp_row_radius_m(i)) i--;
        while (i < HP_ROWS - 2 && r >= hp_row_radius_m(i + 1)) i++;
        return i;
    }
}

int hp_sector_of_bearing(double b)
{
    if (b != b) return -1;
    if (!(b > -1e6 && b < 1e6)) return 0;               /* not a real bearing: any sector */
    b -= (double)(long)(b / HP_TWO_PI) * HP_TWO_PI;    /* |b / 2 pi| < 2^18: the cast is exact */
    if (b < 0.0) b += HP_TWO_PI;
    if (b >= HP_TWO_PI) b -= HP_TWO_PI;
    int s = (int)(b / HP_SECTOR_RAD);
    return s >= HP_SECTORS ? HP_SECTORS - 1 : s;
}

int32_t hp_cell_of_world(double cx, double cy, double wx, double wy)
{
    const double dx = wx - cx, dy = wy - cy;
    if (!(dx == dx && dy == dy) || !(dx > -1e12 && dx < 1e12 && dy > -1e12 && dy < 1e12)) return -1;
    const int i = hp_row_of_range(sqrt(dx * dx + dy * dy));
    const int s = (dx == 0.0 && dy == 0.0) ? 0 : hp_sector_of_bearing(lrv_atan2_det(dy, dx));
    if (i < 0 || s < 0) return -1;
    return (int32_t)i * HP_SECTORS + s;
}

int hp_cell_centre(int i, int s, double *range_m, double *bearing_rad)
{
    if (i < 0 || i >= HP_ROWS || s < 0 || s >= HP_SECTORS) return -1;
    if (range_m)
        *range_m = i == HP_ROWS - 1 ? HP_LAST_ROW_CENTRE_M : 0.5 * (hp_row_radius_m(i) + hp_row_radius_m(i + 1));
    if (bearing_rad) *bearing_rad = ((double)s + 0.5) * HP_SECTOR_RAD;
    return 0;
}

int hp_cell_centre_world(double cx, double cy, int32_t cell, double *wx, double *wy)
{
    double r, b, sn, cs;
    if (cell < 0 || cell >= HP_CELLS) return -1;
    if (hp_cell_centre((int)(cell / HP_SECTORS), (int)(cell % HP_SECTORS), &r, &b) != 0) return -1;
    lrv_sincos_det(b, &sn, &cs);
    if (wx) *wx = cx + r * cs;
    if (wy) *wy = cy + r * sn;
    return 0;
}
