/* lrv_math.h - deterministic elementary functions for init-time tables,
 * float twins and per-frame geometry: the same bits on every IEEE target
 * whatever its libm.
 *
 * lrv_exp_det(x), x <= 0: exp(x) in double arithmetic only (+ - * /): range
 * reduction by ln 2 (Cody-Waite, fdlibm's two-constant split), then a
 * degree-13 Taylor polynomial of exp(r), |r| <= ln2 / 2, by Horner, scaled
 * by 2^-k built from its bit pattern.  Relative error below 1e-15 for
 * x >= -700 (tests/test_gauss_taps.c checks it against libm); 0 below -745.2, 1
 * at x = 0; x > 0 and NaN give 1.  Used by the Gaussian taps
 * (k_gauss_taps_u16), the RBF exp table (k_rbf_model_init), the logistic
 * sigmoid table (k_logreg_s16) and their float twins, so no flight object
 * links libm's exp.  Pure; no state.
 */
#ifndef LRV_MATH_H
#define LRV_MATH_H

double lrv_exp_det(double x);

/* lrv_sincos_det(x, &s, &c): sin and cos of x radians for |x| <
 * LRV_MATH_ANGLE_MAX (2^19 pi/2, plenty for headings), in double + - * /
 * only: reduction by pi/2 (Cody-Waite, fdlibm's two-constant split), Taylor
 * series to the 17th/18th power on |r| <= pi/4.  Within 2e-16 absolute of
 * libm (tests/test_math.c).  Outside the domain s = 0, c = 1; NaN gives
 * NaN. */
#define LRV_MATH_ANGLE_MAX 823549.6554193263   /* 2^19 * pi / 2 */
void lrv_sincos_det(double x, double *s, double *c);

/* atan2(y, x) in radians, (-pi, pi], in double + - * / only: octant
 * reduction, one pi/6 step, a Taylor series on |u| <= tan(pi/12).  Within
 * 4e-16 of libm (tests/test_math.c); atan2(0, 0) = 0, atan2(0, -1) = pi,
 * NaN in gives NaN. */
double lrv_atan2_det(double y, double x);

#endif
