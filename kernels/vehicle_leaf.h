/* pavedyn — Fancher leaf-spring hysteresis (vehicle module, kernels; C / OpenCL C / CUDA C).
 *
 * Fancher, Ervin, MacAdam & Winkler, SAE 800905 (1980), as used in the thesis §2.5:
 *   dF/d(delta) = (F_env - F) / beta                                        (2.14)
 * with the digital solutions
 *   Fancher:    F_i = Fenv(d_i) + (F_{i-1} - Fenv(d_i))     exp(-|d_i - d_{i-1}|/beta)   (2.15)
 *   O'Connell:  F_i = Fenv(d_i) + (F_{i-1} - Fenv(d_{i-1})) exp(-|d_i - d_{i-1}|/beta)   (2.16)
 * and linear envelopes, chosen by the direction of the deflection increment:
 *   loading   (d_i >  d_{i-1}): Fenv = k1 d + P                             (2.17)
 *   unloading (d_i <= d_{i-1}): Fenv = k2 d + Q                             (2.18)
 * (the thesis prints "+ P" in (2.18); its text names Q the lower intercept).
 * d is the compression of the spring from its free state, F the compressive force.
 * Branch-free: the envelope is selected arithmetically; the exponential is pd_exp (pd_exp.h: plain
 * arithmetic within 1 ulp of libm's, so the lane loops vectorize and every backend computes the same bits). The state (F_{i-1}, d_{i-1}) is advanced
 * once per time step by the caller.
 */
#ifndef PD_VEHICLE_LEAF_H
#define PD_VEHICLE_LEAF_H

#include "pd_kernel_defs.h"
#include "pd_exp.h"

/* Force at deflection d given the previous state (f_prev, d_prev) and the decay factor
 * e = exp(-|d - d_prev| / beta) (pd_leaf_decay): the law without its exponential, so that a lane loop
 * can take the exponentials of all lanes in a loop of their own (which the compilers vectorize).
 * form: 0 = Fancher (2.15), 1 = O'Connell (2.16) (any value in between blends the two). */
PD_FN pd_real pd_leaf_force_e(pd_real d, pd_real f_prev, pd_real d_prev, pd_real k1, pd_real k2, pd_real p,
                              pd_real q, pd_real form, pd_real e)
{
    pd_real dd = d - d_prev;
    pd_real up = PD_SELECT(dd > PD_R(0.0), PD_R(1.0), PD_R(0.0));
    pd_real k = k2 + up * (k1 - k2);
    pd_real c = q + up * (p - q);
    pd_real env = k * d + c;
    pd_real env_prev = k * d_prev + c;
    pd_real ref = env + form * (env_prev - env);
    return env + (f_prev - ref) * e;
}

/* The decay factor exp(-|d - d_prev| / beta) of (2.15)-(2.16). */
PD_FN pd_real pd_leaf_decay(pd_real d, pd_real d_prev, pd_real inv_beta) { return pd_exp(-fabs(d - d_prev) * inv_beta); }

/* Force at deflection d given the previous state (f_prev, d_prev): (2.15)-(2.18) in one call. */
PD_FN pd_real pd_leaf_force(pd_real d, pd_real f_prev, pd_real d_prev, pd_real k1, pd_real k2, pd_real p,
                            pd_real q, pd_real inv_beta, pd_real form)
{
    return pd_leaf_force_e(d, f_prev, d_prev, k1, k2, p, q, form, pd_leaf_decay(d, d_prev, inv_beta));
}

#endif
