/* pavedyn — slab model, load stage: the consistent nodal load of a tire
 * footprint, rectangle (exact sub-rectangle integration, 4.7c) or circle (polar
 * Gauss-Legendre product rule), clipped to the pavement (slab module).
 */
#include <math.h>

#include "slab_internal.h"

/* span[0..1]: the lowest and highest node written so far (NULL: not tracked) */
static void scatter(const pd_slab_model *m, long e, const double fe[12], double *f, long *span)
{
    for (int q = 0; q < 4; q++) {
        long n = m->elems[4 * e + q];
        for (int k = 0; k < 3; k++) f[3 * n + k] += fe[3 * q + k];
        if (span && n < span[0]) span[0] = n;
        if (span && n > span[1]) span[1] = n;
    }
}

/* Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_n
 * (n <= 32); the standard construction (Davis & Rabinowitz 1984, sec. 2.7). */
static void gauss_legendre(int n, double *x, double *w)
{
    for (int i = 0; i < (n + 1) / 2; i++) {
        double z = cos(PD_PI * (i + 0.75) / (n + 0.5)), pp = 0.0;
        for (int it = 0; it < 100; it++) {
            double p1 = 1.0, p2 = 0.0;
            for (int j = 1; j <= n; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
            }
            pp = n * (z * p1 - p2) / (z * z - 1.0);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-15) break;
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = w[n - 1 - i] = 2.0 / ((1.0 - z * z) * pp * pp);
    }
}

#define CIRCLE_NR 16
#define CIRCLE_NT 64

static double load_vector(const pd_slab_model *m, const pd_slab_load *ld, double *f, long *span);

double pd_slab_load_vector(const pd_slab_model *m, const pd_slab_load *ld, double *f)
{
    return load_vector(m, ld, f, NULL);
}

double pd_slab_load_vector_span(const pd_slab_model *m, const pd_slab_load *ld, double *f, size_t *d0, size_t *d1)
{
    long span[2] = { (long)m->n_nodes, -1 };
    double area = load_vector(m, ld, f, span);
    *d0 = span[1] >= 0 ? 3 * (size_t)span[0] : 0;
    *d1 = span[1] >= 0 ? 3 * (size_t)span[1] + 3 : 0;
    return area;
}

static double load_vector(const pd_slab_model *m, const pd_slab_load *ld, double *f, long *span)
{
    double lx = m->col_x0[m->n_cols], ly = m->strip_y0[m->n_strips];
    if (ld->shape == PD_LOAD_RECT) {
        double xa = fmax(ld->x_m - 0.5 * ld->length_m, 0.0), xb = fmin(ld->x_m + 0.5 * ld->length_m, lx);
        double ya = fmax(ld->y_m - 0.5 * ld->width_m, 0.0), yb = fmin(ld->y_m + 0.5 * ld->width_m, ly);
        if (!(xb > xa && yb > ya)) return 0.0;
        double area = (xb - xa) * (yb - ya), p = ld->force_n / area;
        for (size_t pi = 0; pi < m->n_parts; pi++) {
            const pd_slab_part *pt = &m->parts[pi];
            double px0 = fmax(xa, pt->xl[0]), px1 = fmin(xb, pt->xl[pt->nx - 1]);
            double py0 = fmax(ya, pt->yl[0]), py1 = fmin(yb, pt->yl[pt->ny - 1]);
            if (!(px1 > px0 && py1 > py0)) continue;
            size_t i0 = pd_slab_bracket(pt->xl, pt->nx, px0), i1 = pd_slab_bracket(pt->xl, pt->nx, px1);
            size_t j0 = pd_slab_bracket(pt->yl, pt->ny, py0), j1 = pd_slab_bracket(pt->yl, pt->ny, py1);
            for (size_t j = j0; j <= j1; j++)
                for (size_t i = i0; i <= i1; i++) {
                    double ex0 = fmax(px0, pt->xl[i]), ex1 = fmin(px1, pt->xl[i + 1]);
                    double ey0 = fmax(py0, pt->yl[j]), ey1 = fmin(py1, pt->yl[j + 1]);
                    if (!(ex1 > ex0 && ey1 > ey0)) continue;
                    long e = (long)(pt->elem0 + j * (pt->nx - 1) + i);
                    double xc, yc, ha, hb, fe[12] = { 0 };
                    pd_slab_elem_geom(m, e, &xc, &yc, &ha, &hb);
                    pd_acm_pressure_load(&m->ref, ha, hb, (ex0 - xc) / ha, (ex1 - xc) / ha, (ey0 - yc) / hb,
                                         (ey1 - yc) / hb, p, fe);
                    scatter(m, e, fe, f, span);
                }
        }
        return area;
    }
    /* circle: polar product rule (Gauss-Legendre in r with weight r, uniform in angle) */
    double gx[CIRCLE_NR], gw[CIRCLE_NR], r0 = ld->radius_m;
    gauss_legendre(CIRCLE_NR, gx, gw);
    double area = 0.0;
    for (int pass = 0; pass < 2; pass++) {
        double p = pass ? ld->force_n / area : 0.0;
        if (pass && !(area > 0.0)) return 0.0;
        for (int ir = 0; ir < CIRCLE_NR; ir++) {
            double r = 0.5 * r0 * (1.0 + gx[ir]), wr = 0.5 * r0 * gw[ir] * r;
            for (int it = 0; it < CIRCLE_NT; it++) {
                double th = 2.0 * PD_PI * (it + 0.5) / CIRCLE_NT, wt = wr * 2.0 * PD_PI / CIRCLE_NT;
                double x = ld->x_m + r * cos(th), y = ld->y_m + r * sin(th);
                if (x < 0.0 || x > lx || y < 0.0 || y > ly) continue;
                if (!pass) {
                    area += wt;
                    continue;
                }
                double xi, eta, n[12], xc, yc, ha, hb;
                long e = pd_slab_locate(m, x, y, &xi, &eta);
                if (e < 0) continue;
                pd_slab_elem_geom(m, e, &xc, &yc, &ha, &hb);
                pd_acm_shape(&m->ref, ha, hb, xi, eta, n);
                for (int k = 0; k < 12; k++) n[k] *= p * wt;
                scatter(m, e, n, f, span);
            }
        }
    }
    return area;
}
