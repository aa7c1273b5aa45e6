/* lrv_math.h - deterministic elementary functions for init-time tables and
 * float twins: the same bits on every IEEE target whatever its libm.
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

#endif
