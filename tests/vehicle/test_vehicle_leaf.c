/* pavedyn — leaf-spring hysteresis of the kernel (tests, vehicle module).
 *
 * References (closed forms of the thesis's laws, §2.5):
 *  - (2.15)/(2.16) with dd = 0 leave the force unchanged (exp(0) = 1).
 *  - O'Connell (2.16): the gap g = F - Fenv(d) obeys g_i = g_{i-1} exp(-|dd|/beta) along one
 *    envelope, so after a monotone excursion D the gap is g0 exp(-D/beta) for ANY subdivision.
 *  - Fancher (2.15) under steady loading with steps h: g_i = (g_{i-1} - k h) e, e = exp(-h/beta),
 *    steady gap g* = -k h e / (1 - e) (-> -k beta as h -> 0: the steady-state error O'Connell removed).
 *  - Loops of amplitude A about d0 >> beta stay between the envelopes (2.17)-(2.18); as A/beta grows
 *    the dissipated energy per cycle tends to the area between the envelopes, 2A [(k1-k2) d0 + P - Q]
 *    (0.5 % at A = 1000 beta).
 *  - k1 = k2, P = Q, O'Connell: the spring is exactly linear F = k d + P for any path.
 *  - The same with nonzero intercepts P != Q (upper 2 kip above, lower 1.5 kip below the origin):
 *    loops stay within k1 d + P and k2 d + Q, and the energy tends to 2A [(k1-k2) d0 + P - Q].
 *  - Closed-form steady loop of (2.16) under d = d0 + A sin: with B(d) = (k1-k2) d + P - Q and
 *    e = exp(-2A/beta), the gaps at the turning points are u = (e B(d0+A) - B(d0-A))/(1 - e^2)
 *    (below the upper envelope at d0 - A) and w = B(d0+A) + e u (above the lower one at d0 + A), and
 *    E = 2A B(d0) + beta (1 - e) (u - w) (integrating F = Fenv + gap exp(-|dd|/beta) along each
 *    branch). The kernel law, 4000 steps per cycle after the start transient, matches it to 1e-5
 *    for A/beta = 0.2 .. 100 (the linear model's equivalent damping uses this energy).
 *  - pd_exp (kernels/pd_exp.h, the law's exponential in every backend) against glibc's exp, taken as
 *    the reference (correctly rounded in practice: glibc documents < 1 ulp): 2e6 pseudo-random
 *    arguments over [-745, 0], [-1, 0] and [-1e-3, 0] (the law's arguments -|dd|/beta are tiny per
 *    step), at most 2 ulp apart in the normal range (measured 1 ulp); exp(0) = 1 exactly, exp(-inf) = 0,
 *    exp(-746) = 0 and exp(-745.1) = the smallest subnormal as glibc, exp(710) = inf, NaN stays NaN.
 * Spring: the Table 3 single-axle drive spring (k1 = 2 x 76,800 lbf/ft, k2 = 2 x 51,200 lbf/ft,
 * beta = 4e-3 ft) at its static deflection (static force 15.55 kip). Tolerances in each check.
 */
#include <math.h>
#include <stdio.h>

#include "pd_test.h"
#include "vehicle_kernel.h"
#include "vtest.h"

static const double K1 = 2.0 * 76800.0 * VT_LBF / VT_FT, K2 = 2.0 * 51200.0 * VT_LBF / VT_FT;
static const double BETA = 4e-3 * VT_FT;

static double leaf(double d, double f, double dp, double p, double q, double form)
{
    return pd_leaf_force(d, f, dp, K1, K2, p, q, 1.0 / BETA, form);
}

/* distance of a from b in units of b's ulp (b > 0, normal) */
static double ulps(double a, double b) { return fabs(a - b) / (nextafter(b, INFINITY) - b); }

static void check_exp(void)
{
    const double lo[3] = {-745.0, -1.0, -1e-3};
    unsigned long long s = 88172645463325252ull; /* xorshift64 (Marsaglia 2003) */
    double worst = 0.0, at = 0.0;
    long same = 0, total = 0;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 666667; i++) {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            double x = lo[k] * ((double)(s >> 11) * 0x1.0p-53);
            double a = pd_exp(x), b = exp(x);
            total++;
            same += a == b;
            if (b >= 2.2250738585072014e-308 && ulps(a, b) > worst) {
                worst = ulps(a, b);
                at = x;
            }
        }
    pd_test_check(worst <= 2.0, "pd_exp within 2 ulp of libm's exp (worst %.2f ulp at x = %.17g; %ld of %ld identical)",
                  worst, at, same, total);
    pd_test_check(pd_exp(0.0) == 1.0 && pd_exp(-0.0) == 1.0, "pd_exp(0) = 1 exactly");
    pd_test_check(pd_exp(-INFINITY) == 0.0 && pd_exp(-746.0) == 0.0 && pd_exp(-1e6) == 0.0, "pd_exp: underflow to 0");
    pd_test_check(pd_exp(-745.1) == exp(-745.1) && pd_exp(-740.0) == exp(-740.0), "pd_exp: subnormal results as libm");
    pd_test_check(isinf(pd_exp(710.0)) && isinf(pd_exp(INFINITY)), "pd_exp: overflow to inf");
    pd_test_check(isnan(pd_exp(NAN)), "pd_exp: NaN stays NaN");
}

int main(void)
{
    check_exp();
    double F0 = 15545.8 * VT_LBF;
    double d0 = F0 / (0.5 * (K1 + K2));

    /* zero increment */
    for (int form = 0; form <= 1; form++) {
        double f = leaf(d0, F0 * 1.03, d0, 0.0, 0.0, form);
        pd_test_close(f, F0 * 1.03, 0.0, 0.0, form ? "O'Connell: dd = 0 keeps the force" : "Fancher: dd = 0 keeps the force");
    }

    /* O'Connell gap decay is exact for any subdivision */
    {
        double f = F0, d = d0, D = 3.0 * BETA;
        int n = 37;
        for (int i = 1; i <= n; i++) {
            double dn = d0 + D * i / n;
            f = leaf(dn, f, d, 0.0, 0.0, 1.0);
            d = dn;
        }
        double g0 = F0 - K1 * d0, g = f - K1 * d;
        pd_test_close(g, g0 * exp(-D / BETA), 1e-10, 0.0, "O'Connell: gap to the upper envelope decays as exp(-D/beta)");
    }

    /* Fancher steady lag */
    {
        double h = 0.01 * BETA, f = K1 * d0, d = d0;
        for (int i = 0; i < 5000; i++) {
            f = leaf(d + h, f, d, 0.0, 0.0, 0.0);
            d += h;
        }
        double e = exp(-h / BETA);
        double gstar = -K1 * h * e / (1.0 - e);
        pd_test_close(f - K1 * d, gstar, 1e-9, 0.0, "Fancher: steady lag -k1 h e/(1-e) (2.15)");
        pd_test_close(gstar, -K1 * BETA, 0.01, 0.0, "Fancher: lag tends to -k1 beta for h << beta");
    }

    /* loops stay within the envelopes, both forms, amplitudes 0.5 beta .. 0.5 d0, varied step sizes */
    for (int form = 0; form <= 1; form++) {
        double f = F0, d = d0, worst = 0.0;
        const double amps[] = { 0.5 * BETA, 3.0 * BETA, 20.0 * BETA, 0.5 * d0, 0.1 * d0 };
        for (int c = 0; c < 5; c++) {
            int nstep = 50 + 97 * c;
            for (int i = 1; i <= 3 * nstep; i++) {
                double dn = d0 + amps[c] * sin(2.0 * 3.14159265358979323846 * i / nstep);
                f = leaf(dn, f, d, 0.0, 0.0, form);
                d = dn;
                double up = K1 * d, lo = K2 * d;
                worst = fmax(worst, fmax(f - up, lo - f) / F0);
            }
        }
        pd_test_check(worst <= 1e-12, "%s: loops stay between the envelopes (worst excursion %.3g of F0)",
                      form ? "O'Connell" : "Fancher", worst);
    }

    /* energy per cycle tends to the area between the envelopes as A / beta grows (A = d0/2, beta
     * varied) */
    {
        double prev_ratio = 0.0;
        const double ratios[] = { 10.0, 100.0, 1000.0 };
        for (int c = 0; c < 3; c++) {
            double A = 0.5 * d0, beta = A / ratios[c];
            int nper = 20000;
            double f = F0, d = d0, E = 0.0;
            for (int i = 1; i <= 3 * nper; i++) {
                double dn = d0 + A * sin(2.0 * 3.14159265358979323846 * i / nper);
                double fn = pd_leaf_force(dn, f, d, K1, K2, 0.0, 0.0, 1.0 / beta, 1.0);
                if (i > 2 * nper) E += 0.5 * (f + fn) * (dn - d);
                f = fn;
                d = dn;
            }
            double area = 2.0 * A * (K1 - K2) * d0;
            double ratio = E / area;
            printf("INFO: A = %.4g m (A/beta = %.1f): E/area = %.5f\n", A, A / beta, ratio);
            pd_test_check(ratio > 0 && ratio <= 1.0 + 1e-9, "cycle energy positive and below the envelope area (A/beta %.0f)",
                          A / beta);
            pd_test_check(ratio > prev_ratio, "cycle energy ratio grows with A/beta (%.4f > %.4f)", ratio, prev_ratio);
            if (c == 2) pd_test_close(ratio, 1.0, 0.005, 0.0, "A = 1000 beta: energy = area between envelopes within 0.5 %");
            prev_ratio = ratio;
        }
    }

    /* nonzero intercepts P != Q: loops within the envelopes, energy -> 2A [(k1-k2) d0 + P - Q] */
    {
        const double P = 2000.0 * VT_LBF, Q = -1500.0 * VT_LBF;
        for (int form = 0; form <= 1; form++) {
            double f0 = 0.5 * (K1 + K2) * d0 + 0.5 * (P + Q), f = f0, d = d0, worst = 0.0;
            const double amps[] = { 0.5 * BETA, 3.0 * BETA, 20.0 * BETA, 0.5 * d0 };
            for (int c = 0; c < 4; c++) {
                int nstep = 60 + 89 * c;
                for (int i = 1; i <= 3 * nstep; i++) {
                    double dn = d0 + amps[c] * sin(2.0 * 3.14159265358979323846 * i / nstep);
                    f = leaf(dn, f, d, P, Q, form);
                    d = dn;
                    worst = fmax(worst, fmax(f - (K1 * d + P), (K2 * d + Q) - f) / F0);
                }
            }
            pd_test_check(worst <= 1e-12, "%s, P = 2 kip, Q = -1.5 kip: loops stay between k1 d + P and k2 d + Q "
                          "(worst excursion %.3g of F0)", form ? "O'Connell" : "Fancher", worst);
        }
        double A = 0.5 * d0, beta = A / 1000.0, f = 0.5 * (K1 + K2) * d0 + 0.5 * (P + Q), d = d0, E = 0.0;
        int nper = 20000;
        for (int i = 1; i <= 3 * nper; i++) {
            double dn = d0 + A * sin(2.0 * 3.14159265358979323846 * i / nper);
            double fn = pd_leaf_force(dn, f, d, K1, K2, P, Q, 1.0 / beta, 1.0);
            if (i > 2 * nper) E += 0.5 * (f + fn) * (dn - d);
            f = fn;
            d = dn;
        }
        pd_test_close(E, 2.0 * A * ((K1 - K2) * d0 + P - Q), 0.005, 0.0,
                      "P != Q, A = 1000 beta: energy = 2A [(k1-k2) d0 + P - Q] within 0.5 %");
    }

    /* closed-form steady loop energy of (2.16) */
    {
        const double P = 2000.0 * VT_LBF, Q = -1500.0 * VT_LBF;
        const double ab[] = { 0.2, 1.0, 5.2, 20.0, 100.0 };
        double worst = 0.0;
        for (int pq = 0; pq <= 1; pq++) {
            double p = pq ? P : 0.0, q = pq ? Q : 0.0;
            for (int c = 0; c < 5; c++) {
                double A = ab[c] * BETA, e = exp(-2.0 * A / BETA);
                double B0 = (K1 - K2) * d0 + p - q, Bmax = B0 + (K1 - K2) * A, Bmin = B0 - (K1 - K2) * A;
                double u = (e * Bmax - Bmin) / (1.0 - e * e), w = Bmax + e * u;
                double Ecf = 2.0 * A * B0 + BETA * (1.0 - e) * (u - w);
                int nper = 4000, ncyc = 2 + (int)ceil(5.2 / ab[c]);
                double f = 0.5 * (K1 + K2) * d0 + 0.5 * (p + q), d = d0, E = 0.0;
                for (int i = 1; i <= ncyc * nper; i++) {
                    double dn = d0 + A * sin(2.0 * 3.14159265358979323846 * (i % nper) / nper);
                    double fn = leaf(dn, f, d, p, q, 1.0);
                    if (i > (ncyc - 1) * nper) E += 0.5 * (f + fn) * (dn - d);
                    f = fn;
                    d = dn;
                }
                printf("INFO: A/beta = %5.1f, P - Q = %5.0f N: loop energy %.6g J (closed form %.6g J)\n", ab[c], p - q,
                       E, Ecf);
                worst = fmax(worst, fabs(E - Ecf) / Ecf);
            }
        }
        pd_test_check(worst < 1e-5, "kernel loop energy = closed-form steady loop of (2.16) (worst %.2e)", worst);
    }

    /* coincident envelopes with O'Connell's form: exactly linear */
    {
        double k = 0.5 * (K1 + K2), p = 123.0, f = k * d0 + p, d = d0, worst = 0.0;
        for (int i = 1; i < 3000; i++) {
            double dn = d0 + 0.3 * d0 * sin(0.01 * i) * cos(0.0037 * i);
            f = pd_leaf_force(dn, f, d, k, k, p, p, 1.0 / BETA, 1.0);
            d = dn;
            worst = fmax(worst, fabs(f - (k * d + p)) / (k * d0));
        }
        pd_test_check(worst < 1e-13, "k1 = k2, P = Q, O'Connell: linear spring (worst %.3g)", worst);
        f = k * d0 + p;
        d = d0;
        double lag = 0.0;
        for (int i = 1; i < 1000; i++) {
            f = pd_leaf_force(d + 1e-5, f, d, k, k, p, p, 1.0 / BETA, 0.0);
            d += 1e-5;
            lag = k * d + p - f;
        }
        pd_test_check(lag > 0.5 * k * BETA, "k1 = k2, Fancher: lags the envelope (%.1f N, k beta = %.1f N)", lag,
                      k * BETA);
    }
    return pd_test_done();
}
