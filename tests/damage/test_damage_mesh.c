/* pavedyn tests — convergence of the damage per pass in the FE mesh (validation, label `slow`).
 *
 * Issue 10's closing note: the damage stage's own grids are checked by damage_convergence, the
 * slab module's mesh order against closed forms (slab_westergaard, observed order 2.00), but not
 * the damage per pass in the mesh. This test runs the thesis vehicle four_spring.ini over the
 * baseline road (seed 1) at 55 mph through the reference integrator, station forces over 6 slabs
 * at 6 in (60 per slab: the baseline [influence] station_spacing, the default study's 0.5 ft),
 * and moves them over the baseline pavement (data/pavements/baseline.ini; wheel-path response
 * points, default condition +1.5 degF/in with self-weight, ZMD, peaks) meshed at node spacings
 * h, 2h/3 and h/2 (default h = 6 in, the baseline: 6, 4, 3 in). Only node_spacing changes; the
 * force and influence stations stay the same physical positions (1.5 in influence stations).
 *
 * Compared: the largest damage per pass over the response points (dynamic, static) and the peak
 * stress (all three meshes share the wheel-path node lines y = 24 in and 96 in; the finer meshes
 * add points along x between the coarse ones, so the maximum is also taken over the points
 * common to all three: x a multiple of 12 in for 6/4/3 in), and the damage at the coarse mesh's
 * most damaged common point (the same x, y on every mesh; printed, not checked). Richardson extrapolation f = f0 + C h^p with the
 * observed order p from the three meshes (ratios 1.5 and 1.33 are not equal: p by bisection).
 *
 * Checked (a convergence check of the discretization, not a comparison with an outside value),
 * for the dynamic and the static moving load:
 * - the observed order p of the damage per pass (largest over the points) lies in [1.5, 3.5]: the
 *   ACM element converges at order 2 in nodal stress (slab_westergaard: 2.00) and the damage is a
 *   smooth function of the stress, so the three meshes must be in the asymptotic range (the 12 in
 *   mesh is not: 12/8/6 in give 2.44e-8, 2.49e-8, 2.20e-8, not monotone);
 * - the Richardson error of the damage per pass at h, (d(h) - d0) / d0, lies in [0, 75 %] dynamic
 *   and [0, 50 %] static. This is the documented accuracy of the baseline mesh, not a target: the
 *   6 in mesh OVERESTIMATES the damage per pass (measured +61.5 % dynamic, +39.2 % static; 6 vs 3
 *   in: +37.1 %, +28.3 %), because ZMD turns the +1.6 % of peak stress into d ln D = 17.61 ln 10
 *   dSR (docs/validation.md "Mesh convergence of the damage per pass"). The bounds are the
 *   measured errors plus a quarter, so that a change of the element, the footprint load or the
 *   stress recovery that makes the mesh error worse fails here, and one that removes the error
 *   has to update the documentation;
 * - the peak stress at h within 2.5 % of the h/2 one (measured 1.53 % dynamic, 1.18 % static), and
 *   the static peak stress in the asymptotic range with a Richardson error <= 2.5 % (p 1.86, 1.64 %).
 * Mutations tried: h = 12 in (`damage_mesh 12`, a mesh twice as coarse): fails (order not defined,
 * the damage is not monotone in h); the footprint load by the midpoint rule instead of 3x3 Gauss
 * (element.c): fails (errors +91.9 %, +59.1 %); the nodal stress from one element instead of the
 * node's average (stress.c): survives (+60.4 %, +40.0 %: the test bounds the mesh error, it does
 * not pin the recovery). Argument: h in inches (default 6).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pd_test.h"

#define NMESH 3
#define IN_M 0.0254

static pd_context *ctx;

typedef struct mesh_result {
    double h_in;
    size_t P;
    double dyn, sta;               /* largest damage per pass over all points */
    double dyn_common, sta_common; /* largest over the points common to all meshes */
    double dyn_at, sta_at;         /* at the coarse mesh's critical point */
    double peak_dyn, peak_sta;     /* peak stress (Pa), all points */
    double x_crit, y_crit;         /* critical point of this mesh (m) */
} mesh_result;

/* observed order p of f(h) = f0 + C h^p from three meshes h1 > h2 > h3 (bisection on p in
 * [0.2, 8]; NaN when the differences are not monotone) and the extrapolated f0 */
static void richardson(const double h[3], const double f[3], double *p_out, double *f0_out)
{
    *p_out = NAN;
    *f0_out = NAN;
    double d12 = f[0] - f[1], d23 = f[1] - f[2];
    if (d12 == 0 || d23 == 0 || (d12 > 0) != (d23 > 0)) return;
    double r = d12 / d23, lo = 0.2, hi = 8;
    /* g(p) = (h1^p - h2^p) / (h2^p - h3^p) - r is increasing in p for h1 > h2 > h3 */
    for (int it = 0; it < 200; it++) {
        double p = 0.5 * (lo + hi);
        double g = (pow(h[0], p) - pow(h[1], p)) / (pow(h[1], p) - pow(h[2], p)) - r;
        if (g > 0)
            hi = p;
        else
            lo = p;
    }
    double p = 0.5 * (lo + hi);
    if (p <= 0.21 || p >= 7.99) return;
    double C = d23 / (pow(h[1], p) - pow(h[2], p));
    *p_out = p;
    *f0_out = f[2] - C * pow(h[2], p);
}

static int common_x(double x_rel_m, double step_in)
{
    double q = x_rel_m / (step_in * IN_M);
    return fabs(q - floor(q + 0.5)) < 1e-6;
}

int main(int argc, char **argv)
{
    double h0 = argc > 1 ? atof(argv[1]) : 6.0;
    if (!(h0 > 0 && h0 <= 24)) {
        fprintf(stderr, "usage: test_damage_mesh [H_INCHES]\n");
        return 2;
    }
    const double h_in[NMESH] = { h0, h0 * 2.0 / 3.0, h0 / 2.0 };
    const double common_in = 2 * h0; /* x positions shared by h, 2h/3, h/2 */
    pd_context_create(&ctx);

    /* the vehicle pass: forces at 60 stations per slab over 6 slabs (as damage_convergence) */
    char path[1024];
    snprintf(path, sizeof path, "%s/vehicles/four_spring.ini", PD_DATA_DIR);
    pd_ini *ini = NULL;
    pd_vehicle_config cfg;
    pd_vehicle *v = NULL;
    if (pd_ini_load(ctx, path, &ini) || pd_vehicle_config_from_ini(ctx, ini, &cfg) || pd_ini_finish(ini) ||
        pd_vehicle_create(ctx, &cfg, &v)) {
        pd_test_check(0, "vehicle: %s", pd_context_last_error(ctx));
        pd_ini_destroy(ini);
        pd_context_destroy(ctx);
        return pd_test_done();
    }
    pd_ini_destroy(ini);
    pd_road_config rc;
    pd_road_config_default(&rc);
    pd_road_profile *prof = NULL;
    pd_test_status(pd_road_synthesize(ctx, &rc, 1, 0, &prof), PD_OK, "road");
    size_t na = pd_vehicle_axle_count(v);
    double off[PD_MAX_AXLES];
    for (size_t a = 0; a < na; a++) off[a] = pd_vehicle_axle_position_m(v, a);
    const size_t first = 10, nslab = 6, ns = 60;
    pd_vehicle_road road = { prof->z_m, prof->n, prof->x0_m, prof->dx_m };
    pd_vehicle_run run;
    pd_vehicle_run_default(&run);
    run.speed_mps = 55 * 0.44704;
    run.x_end_m = prof->joint_x_m[first + nslab] + off[na - 1] + 1.0;
    pd_vehicle_history *hist = NULL;
    pd_test_status(pd_vehicle_simulate(ctx, v, NULL, &road, &run, &hist), PD_OK, "simulate");
    double *F = malloc(nslab * na * ns * sizeof *F);
    pd_test_check(F != NULL, "allocation");
    pd_vehicle_stations st = { prof->joint_x_m + first, nslab, ns };
    if (F && hist) pd_test_status(pd_vehicle_station_forces(ctx, hist, &st, F), PD_OK, "station forces");

    pd_pavement pav;
    snprintf(path, sizeof path, "%s/pavements/baseline.ini", PD_DATA_DIR);
    pd_test_status(pd_pavement_load(ctx, path, &pav), PD_OK, "baseline pavement");
    mesh_result res[NMESH];
    memset(res, 0, sizeof res);
    double xc = NAN, yc = NAN; /* the coarse mesh's critical point (dynamic) */
    int ok = F != NULL && hist != NULL && pd_test_failures() == 0;
    for (int c = 0; ok && c < NMESH; c++) {
        pd_pavement pm = pav;
        pm.node_spacing_m = h_in[c] * IN_M;
        pd_slab_model *m = NULL;
        pd_damage_plan *plan = NULL;
        pd_damage_workspace *w = NULL;
        pd_damage_options o;
        pd_damage_options_default(ctx, &o);
        o.station_spacing_m = pav.slab_length_m / (double)ns;
        if (pd_slab_model_create(ctx, &pm, &m) || pd_damage_plan_create(m, &o, &plan) ||
            pd_damage_workspace_create(plan, &w)) {
            pd_test_check(0, "mesh %g in: %s", h_in[c], pd_context_last_error(ctx));
            ok = 0;
        } else {
            pd_damage_info info;
            pd_damage_plan_info(plan, &info);
            double *pd = malloc(info.n_points * sizeof *pd), *ps = malloc(info.n_points * sizeof *ps);
            const double *Fp[1] = { F };
            pd_damage_batch b = { 1, na, off, info.station_spacing_m, ns, nslab, Fp, hist->static_load_n, NULL };
            pd_damage_result r;
            if (!pd || !ps || pd_damage_execute(plan, w, &b, &r, pd, ps, NULL) != PD_OK) {
                pd_test_check(0, "mesh %g in: execute: %s", h_in[c], pd_context_last_error(ctx));
                ok = 0;
            } else {
                mesh_result *q = &res[c];
                q->h_in = h_in[c];
                q->P = info.n_points;
                q->dyn = r.dynamic.damage_per_pass;
                q->sta = r.static_load.damage_per_pass;
                q->peak_dyn = r.dynamic.peak_stress_pa;
                q->peak_sta = r.static_load.peak_stress_pa;
                long k = r.dynamic.critical_point;
                q->x_crit = k >= 0 ? info.point_x_m[k] : NAN;
                q->y_crit = k >= 0 ? info.point_y_m[k] : NAN;
                if (c == 0) { /* the coarse mesh's most damaged point among the common ones */
                    double best = -1;
                    for (size_t i = 0; i < info.n_points; i++)
                        if (common_x(info.point_x_m[i] - info.slab_x0_m, common_in) && pd[i] > best) {
                            best = pd[i];
                            xc = info.point_x_m[i];
                            yc = info.point_y_m[i];
                        }
                }
                q->dyn_at = q->sta_at = NAN;
                for (size_t i = 0; i < info.n_points; i++) {
                    double xr = info.point_x_m[i] - info.slab_x0_m;
                    if (common_x(xr, common_in)) {
                        if (pd[i] > q->dyn_common) q->dyn_common = pd[i];
                        if (ps[i] > q->sta_common) q->sta_common = ps[i];
                    }
                    if (fabs(info.point_x_m[i] - xc) < 1e-6 && fabs(info.point_y_m[i] - yc) < 1e-6) {
                        q->dyn_at = pd[i];
                        q->sta_at = ps[i];
                    }
                }
                printf("  h = %4.2f in: %4zu points, damage per pass dynamic %.6g static %.6g (common points "
                       "%.6g %.6g; at x = %.4f m, y = %.4f m: %.6g %.6g), peak stress %.6g / %.6g Pa, critical "
                       "point x = %.4f m y = %.4f m\n",
                       q->h_in, q->P, q->dyn, q->sta, q->dyn_common, q->sta_common, xc, yc, q->dyn_at, q->sta_at,
                       q->peak_dyn, q->peak_sta, q->x_crit, q->y_crit);
                fflush(stdout);
            }
            free(pd);
            free(ps);
        }
        pd_damage_workspace_destroy(w);
        pd_damage_plan_destroy(plan);
        pd_slab_model_destroy(m);
    }
    if (ok) {
        static const char *const names[] = { "dynamic damage per pass", "static damage per pass",
                                             "dynamic, common points", "static, common points",
                                             "dynamic at the critical point", "static at the critical point",
                                             "peak stress dynamic", "peak stress static" };
        for (int qi = 0; qi < 8; qi++) {
            double f[NMESH];
            for (int c = 0; c < NMESH; c++) {
                const mesh_result *q = &res[c];
                const double all[8] = { q->dyn, q->sta, q->dyn_common, q->sta_common,
                                        q->dyn_at, q->sta_at, q->peak_dyn, q->peak_sta };
                f[c] = all[qi];
            }
            double p, f0;
            richardson(h_in, f, &p, &f0);
            printf("  %-30s %.6g %.6g %.6g: h vs h/2 %+.3f %%, observed order %.2f, Richardson %.6g, error at h "
                   "%+.3f %%\n",
                   names[qi], f[0], f[1], f[2], 100 * (f[0] - f[2]) / f[2], p, f0, 100 * (f[0] - f0) / f0);
        }
        /* the checks (header): order in the asymptotic range, error at h within the documented bound */
        for (int qi = 0; qi < 2; qi++) {
            const char *what = qi ? "static" : "dynamic";
            double f[NMESH], s[NMESH], p, f0, ps, s0;
            for (int c = 0; c < NMESH; c++) {
                f[c] = qi ? res[c].sta : res[c].dyn;
                s[c] = qi ? res[c].peak_sta : res[c].peak_dyn;
            }
            richardson(h_in, f, &p, &f0);
            pd_test_check(p >= 1.5 && p <= 3.5,
                          "%s damage per pass: observed order %.2f from %g/%g/%g in within [1.5, 3.5] (asymptotic range "
                          "of the order-2 element)",
                          what, p, h_in[0], h_in[1], h_in[2]);
            double e = (f[0] - f0) / f0, emax = qi ? 0.50 : 0.75;
            pd_test_check(f0 > 0 && e >= 0 && e <= emax,
                          "%s damage per pass: Richardson error at %g in %+.1f %% within [0, %.0f %%] (docs/validation.md)",
                          what, h_in[0], 100 * e, 100 * emax);
            pd_test_check(s[2] > 0 && fabs(s[0] - s[2]) <= 0.025 * s[2],
                          "%s peak stress: %g in vs %g in differ by %.2f %% (<= 2.5 %%)", what, h_in[0], h_in[2],
                          100 * fabs(s[0] - s[2]) / s[2]);
            if (qi) {
                richardson(h_in, s, &ps, &s0);
                pd_test_check(ps >= 1.5 && ps <= 3.5 && fabs(s[0] - s0) <= 0.025 * s0,
                              "static peak stress: observed order %.2f within [1.5, 3.5], Richardson error at %g in "
                              "%+.2f %% (<= 2.5 %%)",
                              ps, h_in[0], 100 * (s[0] - s0) / s0);
            }
        }
    }
    free(F);
    pd_vehicle_history_destroy(hist);
    pd_road_profile_destroy(prof);
    pd_vehicle_destroy(v);
    pd_context_destroy(ctx);
    return pd_test_done();
}
