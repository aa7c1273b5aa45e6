/* test_hpolar_geom.c - the h-polar map's geometry against its formulas
 * (hpolar_geom.h, SPEC 4): the row radii, the row of every range at and
 * between the edges, sectors, the cell of a point at a known range and
 * bearing, and cell centres that map back to their own cells. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>

#include "hpolar_geom.h"
#include "lrv_math.h"

#define PI 3.14159265358979323846

static void test_hp_row_radii(void **state)
{
    (void)state;
    assert_true(hp_row_radius_m(0) == 0.0);
    assert_true(fabs(hp_row_radius_m(75) - 15.0) < 1e-12);
    assert_true(fabs(hp_row_radius_m(76) - 15.2) < 1e-9);        /* r_76 - r_75 = 0.2 */
    assert_true(hp_row_radius_m(150) == 200.0);
    assert_true(hp_row_radius_m(151) > 1e29);
    assert_true(hp_row_radius_m(-1) < 0.0 && hp_row_radius_m(152) < 0.0);
    /* the formula of SPEC 4 with its rounded constants, within its rounding */
    for (int j = 0; j <= 75; j++) {
        const double spec = -1.1 + 1313.1 / (81.53 - j);
        assert_true(fabs(hp_row_radius_m(75 + j) - spec) < 0.01 * hp_row_radius_m(75 + j));
    }
    for (int i = 0; i < 75; i++) assert_true(fabs(hp_row_radius_m(i + 1) - hp_row_radius_m(i) - 0.2) < 1e-12);
    for (int i = 0; i < 150; i++) assert_true(hp_row_radius_m(i + 1) > hp_row_radius_m(i));
    for (int i = 75; i < 149; i++)   /* depths grow */
        assert_true(hp_row_radius_m(i + 2) - hp_row_radius_m(i + 1) > hp_row_radius_m(i + 1) - hp_row_radius_m(i));
    const double last = hp_row_radius_m(150) - hp_row_radius_m(149);
    print_message("row 149 is %.2f m deep (SPEC: about 25 m)\n", last);
    assert_true(last > 20.0 && last < 30.0);
}

static void test_hp_row_of_range(void **state)
{
    (void)state;
    for (int i = 0; i < 150; i++) {
        const double a = hp_row_radius_m(i), b = hp_row_radius_m(i + 1);
        assert_int_equal(hp_row_of_range(a), i);
        assert_int_equal(hp_row_of_range(0.5 * (a + b)), i);
        assert_int_equal(hp_row_of_range(nextafter(b, 0.0)), i);
    }
    assert_int_equal(hp_row_of_range(200.0), 150);
    assert_int_equal(hp_row_of_range(1e9), 150);
    assert_int_equal(hp_row_of_range(-0.001), -1);
    assert_int_equal(hp_row_of_range(NAN), -1);
}

static void test_hp_sectors_and_cells(void **state)
{
    (void)state;
    assert_int_equal(hp_sector_of_bearing(0.0), 0);
    assert_int_equal(hp_sector_of_bearing(0.5 * PI / 180.0), 0);
    assert_int_equal(hp_sector_of_bearing(1.5 * PI / 180.0), 1);
    assert_int_equal(hp_sector_of_bearing(-0.5 * PI / 180.0), 359);
    assert_int_equal(hp_sector_of_bearing(2.0 * PI + 10.5 * PI / 180.0), 10);
    assert_int_equal(hp_sector_of_bearing(-720.5 * PI / 180.0), 359);
    assert_int_equal(hp_sector_of_bearing(NAN), -1);
    /* a point at 37.3 m, bearing 123.4 degrees from a centre at (1000, -2000) */
    const double cx = 1000.0, cy = -2000.0, r = 37.3, b = 123.4 * PI / 180.0;
    double sn, cs;
    lrv_sincos_det(b, &sn, &cs);
    const int32_t c = hp_cell_of_world(cx, cy, cx + r * cs, cy + r * sn);
    assert_int_equal(c / HP_SECTORS, hp_row_of_range(37.3));
    assert_int_equal(c % HP_SECTORS, 123);
    assert_int_equal(hp_cell_of_world(cx, cy, cx, cy), 0);
    assert_int_equal(hp_cell_of_world(cx, cy, NAN, cy), -1);
    /* every cell's centre lies in the cell */
    for (int32_t k = 0; k < HP_CELLS; k++) {
        double wx, wy;
        assert_int_equal(hp_cell_centre_world(cx, cy, k, &wx, &wy), 0);
        assert_int_equal(hp_cell_of_world(cx, cy, wx, wy), k);
    }
    assert_int_equal(hp_cell_centre(151, 0, NULL, NULL), -1);
    assert_int_equal(hp_cell_centre(0, 360, NULL, NULL), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hp_row_radii),
        cmocka_unit_test(test_hp_row_of_range),
        cmocka_unit_test(test_hp_sectors_and_cells),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
