/* pavedyn — an exponential the lane loops can vectorize (kernels; C / OpenCL C / CUDA C).
 *
 * The leaf-spring law (vehicle_leaf.h, thesis eq 2.15-2.16) takes one exp per leaf and step. libm's
 * exp is a library call: clang's -fveclib=libmvec did not vectorize the leaf loop of the block
 * kernel (every lane called the scalar exp, and each call spilled the vector registers), and gcc
 * never vectorizes it. pd_exp is plain arithmetic (multiplies, adds, floor, selects, one integer
 * shift per scale factor), so it inlines into every lane loop and every backend runs the same
 * operations: the scalar oracle, the simd blocks, OpenCL and CUDA compute the same bits (with
 * -ffp-contract=off / FP_CONTRACT OFF / --fmad=false, the project's strict mode).
 *
 * Method: Cody & Waite additive range reduction (W. J. Cody and W. Waite, "Software Manual for the
 * Elementary Functions", Prentice-Hall 1980, ch. 6; J.-M. Muller, "Elementary Functions: Algorithms
 * and Implementation", 2nd ed. 2006, §11.2):
 *     n = floor(x / ln2 + 1/2),   r = (x - n C1) - n C2,   |r| <= ln2 / 2 (+ rounding),
 * with C1 = 0.693145751953125 (15 significant bits, so n C1 is exact for |n| < 2^38) and
 * C2 = ln2 - C1 rounded to double (C1 + C2 - ln2 = 2.3e-23); then
 *     exp(x) = 2^n exp(r),   exp(r) = sum_{k=0}^{13} r^k / k!   (Horner),
 * the Taylor remainder r^14/14! <= 4.3e-18 for |r| <= 0.3466, below half an ulp of 1. 2^n is
 * applied as two factors 2^n1 2^n2 (n1 = n/2, n2 = n - n1), each a normal number built from its
 * exponent bits, so results in the subnormal range and overflow to +inf come out without a special
 * case; x is clamped to [-746, 711] first (exp(-746) rounds to 0, exp(711) overflows, so the clamp
 * changes no result: -inf gives 0, +inf gives +inf) and a NaN x is returned as it is.
 *
 * Accuracy against glibc's exp (tests/vehicle/test_vehicle_leaf.c, measured on 2e6 arguments over
 * [-745, 0], [-1, 0] and [-1e-3, 0]): at most 1 ulp apart in the normal range (93 % of the
 * arguments bit-identical); stated bound in the test: 2 ulp, i.e. relative 4.5e-16. exp(0) = 1
 * exactly. A float build (PD_REAL_FLOAT) keeps the math library's exp.
 */
#ifndef PD_EXP_H
#define PD_EXP_H

#include "pd_kernel_defs.h"

#if defined(PD_REAL_FLOAT) && PD_REAL_FLOAT
PD_FN pd_real pd_exp(pd_real x) { return exp(x); }
#else

/* 2^n for an integer n in [-1022, 1023] (a normal double): the exponent field n + 1023. */
PD_FN double pd_exp_pow2(pd_i32 n)
{
#if defined(PD_KERNEL_LANG_OPENCL)
    return as_double((long)(n + 1023) << 52);
#elif defined(PD_KERNEL_LANG_CUDA)
    return __longlong_as_double((long long)(n + 1023) << 52);
#else
    union {
        int64_t i;
        double d;
    } u;
    u.i = (int64_t)(n + 1023) << 52;
    return u.d;
#endif
}

PD_FN double pd_exp(double x)
{
    /* the clamped argument (a NaN x maps to -746 here, so no NaN reaches the integer cast; the NaN is
     * returned by the last select) */
    double xc = PD_SELECT(x > -746.0, x, -746.0);
    xc = PD_SELECT(xc < 711.0, xc, 711.0);
    double fn = floor(xc * 1.4426950408889634 + 0.5); /* 1/ln2 */
    pd_i32 n = (pd_i32)fn;
    double r = (xc - fn * 0.693145751953125) - fn * 1.4286068203094173e-06;
    double p = 1.0 / 6227020800.0; /* 1/13! */
    p = 1.0 / 479001600.0 + r * p;
    p = 1.0 / 39916800.0 + r * p;
    p = 1.0 / 3628800.0 + r * p;
    p = 1.0 / 362880.0 + r * p;
    p = 1.0 / 40320.0 + r * p;
    p = 1.0 / 5040.0 + r * p;
    p = 1.0 / 720.0 + r * p;
    p = 1.0 / 120.0 + r * p;
    p = 1.0 / 24.0 + r * p;
    p = 1.0 / 6.0 + r * p;
    p = 0.5 + r * p;
    p = 1.0 + r * p;
    p = 1.0 + r * p;
    pd_i32 n1 = n / 2;
    double y = (p * pd_exp_pow2(n1)) * pd_exp_pow2(n - n1);
    return PD_SELECT(x != x, x, y);
}
#endif

#endif
