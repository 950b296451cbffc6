/* pavedyn tests — a damage plan follows its model through the pavement life (issue 10):
 * pd_damage_plan_refresh, pd_damage_plan_set_condition, pd_damage_point_node (validation).
 *
 * Model: the baseline pavement at 12 in node spacing (6 in stations), a 5-offset wander grid
 * (the offsets' influence plans share their adjoint solves; ±5 in), the default condition. The model is
 * updated as a life season would: cracked elements (E x 0.4) and fatigued ones (x 0.8) on the
 * middle slab, a pumping void at the approach corner (support 0), LTE 0.55 / 0.8 at the joints.
 * Checks (consistency: the reference is a fresh pd_damage_plan_create, itself validated in
 * damage_plan against static solves), tolerance 1e-12 of the largest value:
 *  - refresh == a fresh plan on the updated model: static stresses of the condition (bottom, top),
 *    the stress and deflection history of a 2-axle vehicle with varying forces and wander (every
 *    point, step, component), damage per pass (dynamic, static), the standard axle's damage;
 *  - the refreshed plan differs from the plan before the update (the update reached it); a second
 *    refresh without an update recomputes nothing (influence builds unchanged);
 *  - set_condition (night gradient -20 K/m, no warping) == a fresh plan with that condition
 *    (same checks), without recomputing the influence functions: pd_damage_plan_influence_builds
 *    unchanged and no numeric factorization of the model; switching back reproduces the day plan;
 *  - the condition cache: night set again on the unchanged model reproduces the night plan bit for
 *    bit; after a second model update and refresh, night equals a fresh night plan on the updated
 *    model (1e-12; caught: the cache keyed without the model's factorization count);
 *  - the wander offsets' influence plans are made together (shared adjoint solves): the history at
 *    grid offset o_j equals that of a one-offset plan on a pavement with the wheel paths moved by
 *    o_j (its own influence plan), 1e-12;
 *  - pd_damage_point_sr_max of the static moving load (sampled on the vehicle steps) against execute's
 *    refined peaks (consistency): fatigue damage of the sampled SR <= execute's per-point damage
 *    (1e-9), the largest sampled SR <= the refined peak / MR and >= 0.9 of it;
 *  - pd_damage_point_node = info.point_node; errors: NULL -> PD_ERR_INVALID.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pd_test.h"

#define IN 0.0254
#define FT 0.3048

static pd_context *ctx;

enum { NH = 4, NAX = 2, SLABS = 5 };

typedef struct run {
    size_t K, P;
    double *bot, *defl;        /* history of row 0, pass 1 */
    pd_damage_result r[NH];
    double std_damage;
    double *s0b, *s0t;
} run;

static double *F[NH];
static const double *Fp[NH];
static double st[NH * NAX], wander[NH] = { 0.0, 4 * IN, -7 * IN, 12 * IN }, dax[NAX] = { 0.0, 4.5 * FT };

static void make_forces(double ds, size_t ns)
{
    for (int h = 0; h < NH; h++) {
        F[h] = malloc((size_t)SLABS * NAX * ns * sizeof *F[h]);
        for (size_t s = 0; s < SLABS; s++)
            for (size_t a = 0; a < NAX; a++)
                for (size_t k = 0; k < ns; k++) {
                    double x = (double)(s * ns + k) * ds;
                    F[h][(s * NAX + a) * ns + k] = 80e3 * (1.0 + 0.25 * sin(0.6 * x + h + 2 * a));
                }
        st[NAX * h] = 78e3;
        st[NAX * h + 1] = 80e3;
        Fp[h] = F[h];
    }
}

static int exec(pd_damage_plan *p, run *o)
{
    pd_damage_info info;
    pd_damage_plan_info(p, &info);
    size_t ns = (size_t)lround(info.slab_length_m / info.station_spacing_m);
    pd_damage_batch b = { NH, NAX, dax, info.station_spacing_m, ns, SLABS, Fp, st, wander };
    pd_damage_workspace *w = NULL;
    int rc = pd_damage_workspace_create(p, &w);
    o->P = info.n_points;
    o->K = pd_damage_history_steps(p, &b);
    o->bot = malloc(o->K * o->P * 3 * sizeof *o->bot);
    o->defl = malloc(o->K * o->P * sizeof *o->defl);
    o->s0b = malloc(3 * o->P * sizeof *o->s0b);
    o->s0t = malloc(3 * o->P * sizeof *o->s0t);
    memcpy(o->s0b, info.static_bottom_pa, 3 * o->P * sizeof *o->s0b);
    memcpy(o->s0t, info.static_top_pa, 3 * o->P * sizeof *o->s0t);
    o->std_damage = info.standard_damage_per_pass;
    if (rc == PD_OK) rc = pd_damage_history(p, w, &b, 2, 1, NULL, o->bot, NULL, NULL, o->defl);
    if (rc == PD_OK) rc = pd_damage_execute(p, w, &b, o->r, NULL, NULL, NULL);
    pd_damage_workspace_destroy(w);
    return rc;
}

static void run_free(run *o)
{
    free(o->bot);
    free(o->defl);
    free(o->s0b);
    free(o->s0t);
}

static double rel_diff(const double *a, const double *b, size_t n)
{
    double d = 0.0, s = 0.0;
    for (size_t i = 0; i < n; i++) {
        d = fmax(d, fabs(a[i] - b[i]));
        s = fmax(s, fabs(b[i]));
    }
    return s > 0.0 ? d / s : d;
}

static void compare(const run *a, const run *b, double tol, const char *what)
{
    char buf[200];
    pd_test_int((long)a->K, (long)b->K, what);
    if (a->K != b->K || a->P != b->P) return;
    snprintf(buf, sizeof buf, "%s: condition stress, bottom", what);
    pd_test_close(rel_diff(a->s0b, b->s0b, 3 * a->P), 0.0, 0.0, tol, buf);
    snprintf(buf, sizeof buf, "%s: condition stress, top", what);
    pd_test_close(rel_diff(a->s0t, b->s0t, 3 * a->P), 0.0, 0.0, tol, buf);
    snprintf(buf, sizeof buf, "%s: stress history (every point, step, component)", what);
    pd_test_close(rel_diff(a->bot, b->bot, a->K * a->P * 3), 0.0, 0.0, tol, buf);
    snprintf(buf, sizeof buf, "%s: deflection history", what);
    pd_test_close(rel_diff(a->defl, b->defl, a->K * a->P), 0.0, 0.0, tol, buf);
    for (int h = 0; h < NH; h++) {
        snprintf(buf, sizeof buf, "%s: history %d damage per pass (dynamic)", what, h);
        pd_test_close(a->r[h].dynamic.damage_per_pass, b->r[h].dynamic.damage_per_pass, tol, 0.0, buf);
        snprintf(buf, sizeof buf, "%s: history %d damage per pass (static)", what, h);
        pd_test_close(a->r[h].static_load.damage_per_pass, b->r[h].static_load.damage_per_pass, tol, 0.0, buf);
        snprintf(buf, sizeof buf, "%s: history %d peak stress", what, h);
        pd_test_close(a->r[h].dynamic.peak_stress_pa, b->r[h].dynamic.peak_stress_pa, tol, 0.0, buf);
    }
    snprintf(buf, sizeof buf, "%s: standard axle damage", what);
    pd_test_close(a->std_damage, b->std_damage, tol, 0.0, buf);
}

int main(void)
{
    if (pd_context_create(&ctx) != PD_OK) return 1;
    pd_pavement pav;
    pd_pavement_default(&pav);
    pav.node_spacing_m = 12 * IN;
    pd_slab_model *m = NULL;
    pd_test_status(pd_slab_model_create(ctx, &pav, &m), PD_OK, "model");
    pd_damage_options o;
    pd_damage_options_default(ctx, &o);
    o.n_wander = 5;
    pd_damage_wander_grid(2 * IN, 5, o.wander_m); /* +-5 in: the wheel paths stay nearest to the same node lines */
    pd_damage_plan *p = NULL, *f = NULL, *fn = NULL;
    pd_test_status(pd_damage_plan_create(m, &o, &p), PD_OK, "plan");
    if (!m || !p) return pd_test_done();
    pd_damage_info info;
    pd_damage_plan_info(p, &info);
    make_forces(info.station_spacing_m, (size_t)lround(info.slab_length_m / info.station_spacing_m));
    pd_test_int((long)pd_damage_plan_influence_builds(p), 1, "influence built once by create");
    int bad = 0;
    for (size_t k = 0; k < info.n_points; k++) {
        size_t n = 0;
        if (pd_damage_point_node(p, k, &n) != PD_OK || (long)n != info.point_node[k]) bad++;
    }
    pd_test_int(bad, 0, "pd_damage_point_node = info.point_node");
    size_t nn;
    pd_test_status(pd_damage_point_node(p, info.n_points, &nn), PD_ERR_INVALID, "point out of range");
    pd_test_status(pd_damage_plan_refresh(NULL), PD_ERR_INVALID, "refresh(NULL)");
    pd_test_status(pd_damage_plan_set_condition(p, NULL), PD_ERR_INVALID, "set_condition(NULL)");
    run before = { 0 }, refreshed = { 0 }, fresh = { 0 }, night = { 0 }, night_fresh = { 0 }, back = { 0 };
    pd_test_status(exec(p, &before), PD_OK, "execute before the update");

    /* the offsets' shared adjoint solves: the history at grid offset o_j equals a one-offset plan on
     * a pavement whose wheel paths are moved by o_j (independent plans, one influence plan each) */
    for (size_t j = 0; j < o.n_wander; j++) {
        if (o.wander_m[j] == 0.0) continue;
        pd_pavement pj = pav;
        pj.influence.path_offset_m += o.wander_m[j];
        pd_slab_model *mj = NULL;
        pd_damage_plan *pl = NULL;
        pd_damage_options oj = o;
        oj.n_wander = 1;
        oj.wander_m[0] = 0.0;
        int ok = pd_slab_model_create(ctx, &pj, &mj) == PD_OK && pd_damage_plan_create(mj, &oj, &pl) == PD_OK;
        pd_test_check(ok, "plan with wheel paths moved by %g m", o.wander_m[j]);
        if (ok) {
            size_t ns = (size_t)lround(info.slab_length_m / info.station_spacing_m);
            double wj[1] = { o.wander_m[j] };
            const double *f1[1] = { Fp[0] };
            pd_damage_batch bj = { 1, NAX, dax, info.station_spacing_m, ns, SLABS, f1, st, wj };
            pd_damage_batch b0 = bj;
            b0.wander_m = NULL;
            size_t K = pd_damage_history_steps(p, &bj), P = info.n_points;
            double *h1 = malloc(K * P * 3 * sizeof *h1), *h2 = malloc(K * P * 3 * sizeof *h2);
            pd_damage_workspace *w1 = NULL, *w2 = NULL;
            pd_damage_workspace_create(p, &w1);
            pd_damage_workspace_create(pl, &w2);
            int r1 = pd_damage_history(p, w1, &bj, 0, 1, NULL, h1, NULL, NULL, NULL);
            int r2 = pd_damage_history(pl, w2, &b0, 0, 1, NULL, h2, NULL, NULL, NULL);
            pd_test_check(r1 == PD_OK && r2 == PD_OK, "histories at offset %zu", j);
            char buf[128];
            snprintf(buf, sizeof buf, "wander offset %g m (shared adjoint) == moved wheel paths (own plan)", o.wander_m[j]);
            if (r1 == PD_OK && r2 == PD_OK) pd_test_close(rel_diff(h1, h2, K * P * 3), 0.0, 0.0, 1e-12, buf);
            pd_damage_workspace_destroy(w1);
            pd_damage_workspace_destroy(w2);
            free(h1);
            free(h2);
        }
        pd_damage_plan_destroy(pl);
        pd_slab_model_destroy(mj);
    }

    /* per-point worst SR of the static moving load (sampled histories) against execute's refined
     * peaks: the sampled SR cannot exceed the refined one (damage from it <= execute's per-point
     * damage, largest SR <= the refined peak / MR) and lies within 10 % of it at the worst point */
    {
        size_t ns = (size_t)lround(info.slab_length_m / info.station_spacing_m), P = info.n_points;
        pd_damage_batch bs = { NH, NAX, dax, info.station_spacing_m, ns, SLABS, Fp, st, wander };
        pd_damage_workspace *w = NULL;
        pd_damage_workspace_create(p, &w);
        double *sr = calloc(P, sizeof *sr), *dst = malloc(NH * P * sizeof *dst);
        pd_damage_result rr[NH];
        pd_test_status(pd_damage_point_sr_max(p, w, &bs, 1, sr), PD_OK, "per-point SR max (static)");
        pd_test_status(pd_damage_execute(p, w, &bs, rr, NULL, dst, NULL), PD_OK, "execute for the SR check");
        int over = 0;
        double srm = 0.0, peak = 0.0;
        for (size_t q = 0; q < P; q++) {
            double dmax = 0.0;
            for (int h = 0; h < NH; h++) dmax = fmax(dmax, dst[h * P + q]);
            if (pd_fatigue_damage(&o.fatigue, sr[q], 1.0) > dmax * (1.0 + 1e-9)) over++;
            srm = fmax(srm, sr[q]);
        }
        for (int h = 0; h < NH; h++) peak = fmax(peak, rr[h].static_load.peak_stress_pa / info.rupture_pa);
        pd_test_int(over, 0, "damage of the sampled SR <= execute's per-point damage");
        pd_test_check(srm <= peak * (1.0 + 1e-12) && srm >= 0.9 * peak, "largest sampled SR %.5f vs refined %.5f", srm,
                      peak);
        pd_test_status(pd_damage_point_sr_max(p, w, &bs, 2, sr), PD_ERR_INVALID, "SR max: bad `which`");
        free(sr);
        free(dst);
        pd_damage_workspace_destroy(w);
    }

    /* a season's state */
    pd_slab_info si;
    pd_slab_model_info(m, &si);
    double *es = malloc(si.n_elements * sizeof *es), *ss = malloc(si.n_nodes * sizeof *ss);
    for (size_t e = 0; e < si.n_elements; e++) {
        size_t nd[4];
        pd_slab_element_nodes(m, e, nd);
        double x, y;
        int slab;
        pd_slab_node_xy(m, nd[0], &x, &y, &slab);
        es[e] = 1.0;
        if (slab == 1 && fabs(x - 45 * FT) < 2 * FT) es[e] = 0.4;               /* a transverse crack */
        else if (slab == 1 && fabs(x - 40 * FT) < 3 * FT && y < 5 * FT) es[e] = 0.8; /* fatigued */
    }
    for (size_t n = 0; n < si.n_nodes; n++) {
        double x, y;
        int slab;
        pd_slab_node_xy(m, n, &x, &y, &slab);
        ss[n] = slab == 1 && x < 30 * FT + 2.5 * FT && y < 2.5 * FT ? 0.0 : 1.0;
    }
    double lte[2] = { 0.55, 0.8 };
    pd_slab_update u = { es, ss, lte, PD_LTE_CALIBRATED };
    pd_test_status(pd_slab_model_update(m, &u), PD_OK, "model update");
    pd_test_status(pd_damage_plan_refresh(p), PD_OK, "refresh");
    pd_test_int((long)pd_damage_plan_influence_builds(p), 2, "refresh rebuilt the influence");
    pd_test_status(pd_damage_plan_refresh(p), PD_OK, "refresh again, model unchanged");
    pd_test_int((long)pd_damage_plan_influence_builds(p), 2, "an unchanged model is not recomputed");
    pd_test_status(exec(p, &refreshed), PD_OK, "execute refreshed");
    pd_test_status(pd_damage_plan_create(m, &o, &f), PD_OK, "fresh plan on the updated model");
    if (f) {
        pd_test_status(exec(f, &fresh), PD_OK, "execute fresh");
        compare(&refreshed, &fresh, 1e-12, "refresh == fresh plan");
        double d = rel_diff(before.bot, fresh.bot, before.K * before.P * 3);
        pd_test_check(d > 1e-3, "the update changed the stress history (%.3g of the largest value)", d);
    }

    /* night condition */
    pd_damage_condition cn = { -20.0, 0, 1 };
    size_t num0, num1;
    pd_slab_model_factor_counts(m, &num0, NULL);
    pd_test_status(pd_damage_plan_set_condition(p, &cn), PD_OK, "set_condition night");
    pd_slab_model_factor_counts(m, &num1, NULL);
    pd_test_int((long)pd_damage_plan_influence_builds(p), 2, "set_condition: influence not recomputed");
    pd_test_int((long)(num1 - num0), 0, "set_condition: no factorization");
    pd_test_status(exec(p, &night), PD_OK, "execute night");
    pd_damage_options on = o;
    on.condition = cn;
    pd_test_status(pd_damage_plan_create(m, &on, &fn), PD_OK, "fresh night plan");
    if (fn) {
        pd_test_status(exec(fn, &night_fresh), PD_OK, "execute fresh night");
        compare(&night, &night_fresh, 1e-12, "set_condition == fresh plan with that condition");
        double d = rel_diff(night.s0b, refreshed.s0b, 3 * night.P);
        pd_test_check(d > 0.1, "the night condition changed the static stress (%.3g)", d);
    }
    pd_test_status(pd_damage_plan_set_condition(p, &o.condition), PD_OK, "set_condition back to day");
    pd_test_status(exec(p, &back), PD_OK, "execute day again");
    compare(&back, &fresh, 1e-12, "back to the day condition == fresh day plan");

    /* the plan's condition cache (plan_update.c): night again on the unchanged model is the stored
     * solve, bit for bit, without a solve; after a model update and refresh the stored night is
     * not reused: the night condition then equals a fresh night plan on the updated model */
    run again = { 0 }, night2 = { 0 }, night2_fresh = { 0 };
    pd_test_status(pd_damage_plan_set_condition(p, &cn), PD_OK, "set_condition night again");
    pd_test_status(exec(p, &again), PD_OK, "execute night again");
    compare(&again, &night, 0.0, "night again == night (bitwise)");
    for (size_t e = 0; e < si.n_elements; e++)
        if (es[e] == 0.8) es[e] = 0.6; /* the fatigued elements soften further */
    pd_test_status(pd_slab_model_update(m, &u), PD_OK, "second model update");
    pd_test_status(pd_damage_plan_refresh(p), PD_OK, "second refresh");
    pd_test_status(pd_damage_plan_set_condition(p, &cn), PD_OK, "set_condition night on the updated model");
    pd_test_status(exec(p, &night2), PD_OK, "execute night, updated model");
    pd_damage_plan *fn2 = NULL;
    pd_test_status(pd_damage_plan_create(m, &on, &fn2), PD_OK, "fresh night plan, updated model");
    if (fn2) {
        pd_test_status(exec(fn2, &night2_fresh), PD_OK, "execute fresh night, updated model");
        compare(&night2, &night2_fresh, 1e-12, "night after the second update == fresh night plan");
        double d = rel_diff(night2.bot, night.bot, night.K * night.P * 3);
        pd_test_check(d > 1e-6, "the second update changed the night history (%.3g)", d);
    }
    run_free(&again);
    run_free(&night2);
    run_free(&night2_fresh);
    pd_damage_plan_destroy(fn2);

    run_free(&before);
    run_free(&refreshed);
    run_free(&fresh);
    run_free(&night);
    run_free(&night_fresh);
    run_free(&back);
    for (int h = 0; h < NH; h++) free(F[h]);
    free(es);
    free(ss);
    pd_damage_plan_destroy(p);
    pd_damage_plan_destroy(f);
    pd_damage_plan_destroy(fn);
    pd_slab_model_destroy(m);
    pd_context_destroy(ctx);
    return pd_test_done();
}
