/* pavedyn — the damage plan: response points, influence functions of a unit axle force at every
 * wander offset, the static stress of the condition, the standard axle (damage module).
 *
 * Plan (once): influence functions of the response points for a unit force on each wheel path
 * (pd_influence_plan_create, one plan per wander offset, stations every ds / refine over the whole
 * model), averaged over the two paths into the influence of a unit AXLE force (each axle load
 * splits into two equal wheel loads, one per path); the static stress S0 of the environmental
 * condition (pd_slab_solve with no tire load: gradient (4.7b), warping (4.19), self-weight) at the
 * response points, bottom and top; the damage per pass of the standard 18-kip single axle (the
 * equivalency factors' reference) through the same execute path. Execution: execute.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "damage_internal.h"


static const char *const RESPONSES[] = { "wheel_paths", "all", NULL };
static const char *const CYCLES[] = { "peaks", "rainflow", NULL };
const char *const *pd_damage_responses_names(void) { return RESPONSES; }
const char *const *pd_damage_cycles_names(void) { return CYCLES; }

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

pd_status pd_damage_options_default(pd_context *ctx, pd_damage_options *o)
{
    if (!o) return pd_error(ctx, PD_ERR_INVALID, "pd_damage_options_default: NULL");
    memset(o, 0, sizeof *o);
    o->responses = PD_DAMAGE_WHEEL_PATHS;
    o->cycles = PD_CYCLES_PEAKS;
    o->condition.gradient_k_per_m = PD_DAMAGE_DEFAULT_GRADIENT_K_PER_M;
    o->condition.warping = 1;
    o->condition.self_weight = 1;
    o->station_spacing_m = 0.0;
    o->n_wander = 1;
    o->wander_m[0] = 0.0;
    o->deflection = 1;
    o->refine = 0;
    o->step = 0;
    return pd_fatigue_builtin(ctx, "zmd", &o->fatigue);
}

pd_status pd_damage_condition_from_ini(pd_ini *ini, const char *section, pd_damage_condition *c)
{
    static const char *const YESNO[] = { "no", "yes", NULL };
    if (!ini || !section || !c) return PD_ERR_INVALID;
    int bad = 0;
    double g = c->gradient_k_per_m;
    /* bounds: |g| <= 10 degF/in (~ 220 K/m), far beyond measured slab gradients (~3-4 degF/in) */
    bad |= pd_ini_get_quantity(ini, section, "gradient", PD_DIM_TEMP_GRADIENT, PD_RANGE(-220.0, 220.0), &g,
                               &c->gradient_k_per_m);
    int v = c->warping ? 1 : 0;
    bad |= pd_ini_get_choice(ini, section, "warping", YESNO, v, &c->warping);
    v = c->self_weight ? 1 : 0;
    bad |= pd_ini_get_choice(ini, section, "self_weight", YESNO, v, &c->self_weight);
    return bad ? PD_ERR_PARSE : PD_OK;
}

pd_status pd_damage_wander_grid(double sd, size_t n, double *off)
{
    if (!off || n < 1 || n > PD_DAMAGE_MAX_WANDER || n % 2 == 0 || !(sd >= 0.0) || !isfinite(sd))
        return PD_ERR_INVALID;
    if (n == 1 || sd == 0.0) {
        for (size_t k = 0; k < n; k++) off[k] = 0.0;
        if (sd == 0.0 && n > 1) return PD_ERR_INVALID; /* offsets must ascend */
        return PD_OK;
    }
    size_t h = n / 2;
    for (size_t k = 0; k < n; k++) off[k] = 2.5 * sd * ((double)k - (double)h) / (double)h;
    off[h] = 0.0;
    return PD_OK;
}

void pd_damage_plan_destroy(pd_damage_plan *p)
{
    if (!p) return;
    pd_context *ctx = p->ctx;
    pd_free(ctx, p->node);
    pd_free(ctx, p->px);
    pd_free(ctx, p->py);
    pd_free(ctx, p->region);
    pd_free(ctx, p->A);
    pd_free(ctx, p->s0b);
    pd_free(ctx, p->s0t);
    pd_free(ctx, p->s0b_aos);
    pd_free(ctx, p->s0t_aos);
    pd_free(ctx, p->s0pb);
    pd_free(ctx, p->s0pt);
    if (p->cond_cache)
        for (int k = 0; k < PD_DAMAGE_COND_CACHE; k++) pd_free(ctx, p->cond_cache[k].s0);
    pd_free(ctx, p->cond_cache);
    pd_free(ctx, p);
}

static int check_options(pd_context *ctx, const pd_damage_options *o)
{
    if (o->responses != PD_DAMAGE_WHEEL_PATHS && o->responses != PD_DAMAGE_ALL)
        return pd_error(ctx, PD_ERR_INVALID, "damage: unknown response set %d", o->responses);
    if (o->cycles != PD_CYCLES_PEAKS && o->cycles != PD_CYCLES_RAINFLOW)
        return pd_error(ctx, PD_ERR_INVALID, "damage: unknown cycles method %d", o->cycles);
    if (!isfinite(o->condition.gradient_k_per_m))
        return pd_error(ctx, PD_ERR_INVALID, "damage: the condition's gradient must be finite");
    if (!(o->station_spacing_m >= 0.0) || !isfinite(o->station_spacing_m))
        return pd_error(ctx, PD_ERR_INVALID, "damage: station spacing must be >= 0 (0: the pavement's)");
    if (o->n_wander < 1 || o->n_wander > PD_DAMAGE_MAX_WANDER)
        return pd_error(ctx, PD_ERR_INVALID, "damage: 1..%d wander offsets (got %zu)", PD_DAMAGE_MAX_WANDER,
                        o->n_wander);
    int zero = 0;
    for (size_t k = 0; k < o->n_wander; k++) {
        if (!isfinite(o->wander_m[k])) return pd_error(ctx, PD_ERR_INVALID, "damage: wander offset %zu is not finite", k);
        if (k && !(o->wander_m[k] > o->wander_m[k - 1]))
            return pd_error(ctx, PD_ERR_INVALID, "damage: wander offsets must ascend");
        if (o->wander_m[k] == 0.0) zero = 1;
    }
    if (!zero) return pd_error(ctx, PD_ERR_INVALID, "damage: the wander grid must contain the offset 0 exactly");
    if (o->refine < 0 || o->refine > 16) return pd_error(ctx, PD_ERR_INVALID, "damage: refine must be 0..16");
    if (o->step < 0 || o->step > 8) return pd_error(ctx, PD_ERR_INVALID, "damage: step must be 0..8");
    return pd_fatigue_check(ctx, &o->fatigue);
}

/* Response points: middle slab (lane strip) nodes; on the two wheel-path node lines or all. */
static int pick_points(pd_slab_model *m, pd_damage_plan *p)
{
    pd_context *ctx = p->ctx;
    pd_slab_info si;
    pd_slab_model_info(m, &si);
    const double *nx = pd_slab_model_node_x(m), *ny = pd_slab_model_node_y(m);
    const int *part = pd_slab_model_node_slab(m);
    int mid = (int)(p->M / 2);
    double yl[2] = { NAN, NAN };
    for (int w = 0; w < 2; w++) {
        long n = pd_slab_model_nearest_node(m, p->x0 + 0.5 * p->L, p->path_y[w]);
        if (n < 0) return pd_error(ctx, PD_ERR_INVALID, "damage: the model has no nodes");
        yl[w] = ny[n];
    }
    size_t cnt = 0;
    for (size_t n = 0; n < si.n_nodes; n++)
        if (part[n] == mid && (p->opt.responses == PD_DAMAGE_ALL || ny[n] == yl[0] || ny[n] == yl[1])) cnt++;
    if (cnt == 0) return pd_error(ctx, PD_ERR_INVALID, "damage: no response node on the middle slab");
    p->P = cnt;
    p->node = pd_calloc(ctx, cnt, sizeof *p->node);
    p->px = pd_calloc(ctx, cnt, sizeof *p->px);
    p->py = pd_calloc(ctx, cnt, sizeof *p->py);
    p->region = pd_calloc(ctx, cnt, sizeof *p->region);
    if (!p->node || !p->px || !p->py || !p->region) return PD_ERR_NOMEM;
    cnt = 0;
    for (size_t n = 0; n < si.n_nodes; n++)
        if (part[n] == mid && (p->opt.responses == PD_DAMAGE_ALL || ny[n] == yl[0] || ny[n] == yl[1]))
            p->node[cnt++] = (long)n;
    /* ascending x, then y (execute assigns points to their nearest axle by x ranges) */
    for (size_t a = 1; a < cnt; a++)
        for (size_t q = a; q > 0; q--) {
            long u = p->node[q - 1], v = p->node[q];
            if (nx[u] < nx[v] || (nx[u] == nx[v] && ny[u] <= ny[v])) break;
            p->node[q - 1] = v;
            p->node[q] = u;
        }
    for (size_t k = 0; k < cnt; k++) {
        long n = p->node[k];
        p->px[k] = nx[n];
        p->py[k] = ny[n];
        double u = (nx[n] - p->x0) / p->L;
        int r = (int)floor(u * PD_DAMAGE_REGIONS);
        if (r < 0) r = 0;
        if (r >= PD_DAMAGE_REGIONS) r = PD_DAMAGE_REGIONS - 1;
        p->region[k] = r + 1;
        p->region_points[r]++;
    }
    return PD_OK;
}

/* Axle influence at every wander offset: A[j][s][q*P + k] = (I(path1 + o_j) + I(path2 + o_j)) / 2.
 * The offsets share the response points, so their influence plans are made together
 * (pd_influence_plan_create_many: one adjoint solve per response for all offsets). */
pd_status pd_damage_build_influence(pd_slab_model *m, pd_damage_plan *p)
{
    pd_context *ctx = p->ctx;
    const pd_pavement *pav = pd_slab_model_pavement(m);
    double lane = pav->strip[0].width_m;
    pd_influence_spec spec[PD_DAMAGE_MAX_WANDER];
    pd_influence_plan *ips[PD_DAMAGE_MAX_WANDER] = { NULL };
    for (size_t j = 0; j < p->nw; j++) {
        pd_influence_spec_from_pavement(m, &spec[j]);
        spec[j].n_paths = 2;
        spec[j].station_start_m = 0.0;
        spec[j].station_spacing_m = p->dsi;
        spec[j].n_stations = p->n_st;
        spec[j].nodes = p->node;
        spec[j].n_nodes = p->P;
        spec[j].quantities = PD_INFL_SX | PD_INFL_SY | PD_INFL_TXY | (p->opt.deflection ? PD_INFL_DEFLECTION : 0u);
        /* AUTO picks DIRECT or ADJOINT by the number of right-hand sides: same values either way */
        for (int w = 0; w < 2; w++) {
            /* a wheel path pushed past the lane edge by wander is placed at the edge (docs/damage.md) */
            double y = p->path_y[w] + p->opt.wander_m[j];
            spec[j].path_y_m[w] = y < 0.0 ? 0.0 : (y > lane ? lane : y);
        }
    }
    size_t row = p->R, per = p->n_st * row;
    if (!p->A) p->A = pd_calloc(ctx, p->nw * per, sizeof *p->A);
    if (!p->A) return PD_ERR_NOMEM;
    int rc = pd_influence_plan_create_many(m, spec, p->nw, ips);
    if (rc) return rc;
    p->n_influence_builds++;
    pd_slab_model_factor_counts(m, &p->model_numeric, NULL);
    for (size_t j = 0; j < p->nw && rc == PD_OK; j++) {
        pd_influence_info ii;
        pd_influence_plan_info(ips[j], &ii);
        if (ii.n_stations != p->n_st || ii.n_nodes != p->P) {
            rc = pd_error(ctx, PD_ERR_INVALID, "damage: influence plan has an unexpected shape");
            break;
        }
        /* quantity order in the plan's rows: deflection, sx, sy, txy (those present) */
        size_t nqp = ii.n_quantities, off = p->opt.deflection ? 1 : 0;
        double *Aj = p->A + j * per;
        for (size_t s = 0; s < p->n_st; s++) {
            const double *r1 = ii.data + (0 * p->n_st + s) * ii.n_responses;
            const double *r2 = ii.data + (1 * p->n_st + s) * ii.n_responses;
            double *dst = Aj + s * row;
            for (size_t k = 0; k < p->P; k++) {
                for (size_t q = 0; q < 3; q++)
                    dst[q * p->P + k] = 0.5 * (r1[k * nqp + off + q] + r2[k * nqp + off + q]);
                if (p->opt.deflection) dst[3 * p->P + k] = 0.5 * (r1[k * nqp] + r2[k * nqp]);
            }
        }
    }
    for (size_t j = 0; j < p->nw; j++) pd_influence_plan_destroy(ips[j]);
    return rc;
}

pd_status pd_damage_condition_stress(pd_slab_model *m, pd_damage_plan *p)
{
    pd_context *ctx = p->ctx;
    size_t P = p->P;
    if (!p->s0b) p->s0b = pd_calloc(ctx, 3 * P, sizeof *p->s0b);
    if (!p->s0t) p->s0t = pd_calloc(ctx, 3 * P, sizeof *p->s0t);
    if (!p->s0b_aos) p->s0b_aos = pd_calloc(ctx, 3 * P, sizeof *p->s0b_aos);
    if (!p->s0t_aos) p->s0t_aos = pd_calloc(ctx, 3 * P, sizeof *p->s0t_aos);
    if (!p->s0pb) p->s0pb = pd_calloc(ctx, P, sizeof *p->s0pb);
    if (!p->s0pt) p->s0pt = pd_calloc(ctx, P, sizeof *p->s0pt);
    if (!p->s0b || !p->s0t || !p->s0b_aos || !p->s0t_aos || !p->s0pb || !p->s0pt) return PD_ERR_NOMEM;
    pd_slab_case c;
    pd_slab_case_default(m, &c);
    c.loads = NULL;
    c.n_loads = 0;
    c.gradient_k_per_m = p->opt.condition.gradient_k_per_m;
    c.warping = p->opt.condition.warping;
    c.self_weight = p->opt.condition.self_weight;
    pd_slab_result res;
    memset(&res, 0, sizeof res);
    int rc = pd_slab_solve(m, &c, &res);
    if (rc == PD_WARN_NOT_CONVERGED) rc = PD_OK; /* tensionless: last iteration's stresses */
    if (rc) {
        pd_slab_result_clear(m, &res);
        return rc;
    }
    p->s0_max = -HUGE_VAL;
    p->s0_antisym = 1;
    for (size_t k = 0; k < P; k++) {
        long n = p->node[k];
        for (int q = 0; q < 3; q++) {
            p->s0b[q * P + k] = p->s0b_aos[3 * k + q] = res.stress_bottom_pa[3 * n + q];
            p->s0t[q * P + k] = p->s0t_aos[3 * k + q] = res.stress_top_pa[3 * n + q];
            if (!(p->s0t[q * P + k] == -p->s0b[q * P + k])) p->s0_antisym = 0;
        }
        double a, b;
        pd_slab_principal(p->s0b_aos[3 * k], p->s0b_aos[3 * k + 1], p->s0b_aos[3 * k + 2], &a, NULL);
        pd_slab_principal(p->s0t_aos[3 * k], p->s0t_aos[3 * k + 1], p->s0t_aos[3 * k + 2], &b, NULL);
        p->s0pb[k] = a;
        p->s0pt[k] = b;
        if (a > p->s0_max) p->s0_max = a;
        if (b > p->s0_max) p->s0_max = b;
    }
    pd_slab_result_clear(m, &res);
    return PD_OK;
}

pd_status pd_damage_plan_create(pd_slab_model *m, const pd_damage_options *o, pd_damage_plan **out)
{
    if (out) *out = NULL;
    const pd_pavement *pav = m ? pd_slab_model_pavement(m) : NULL;
    pd_slab_info si;
    if (!m || !o || !out || !pav || pd_slab_model_info(m, &si) != PD_OK)
        return pd_error(NULL, PD_ERR_INVALID, "pd_damage_plan_create: NULL argument");
    double t0 = now_s();
    /* the model's context: the slab module records its errors there, and so does the plan */
    pd_context *ctx = pd_slab_model_context(m);
    pd_damage_plan *p = NULL;
    int rc = check_options(ctx, o);
    if (rc) return rc;
    p = pd_calloc(ctx, 1, sizeof *p);
    if (!p) return PD_ERR_NOMEM;
    p->ctx = ctx;
    p->opt = *o;
    p->M = (size_t)pav->n_slabs;
    p->L = pav->slab_length_m;
    p->x0 = (double)(p->M / 2) * p->L;
    p->ds = o->station_spacing_m > 0.0 ? o->station_spacing_m : pav->influence.station_spacing_m;
    p->mr = pav->rupture_pa;
    p->nw = o->n_wander;
    p->nq = o->deflection ? 4 : 3;
    p->path_y[0] = pav->influence.path_offset_m;
    p->path_y[1] = pav->influence.path_offset_m + pav->influence.track_width_m;
    double lane = pav->strip[0].width_m;
    if (!(p->mr > 0.0)) {
        rc = pd_error(ctx, PD_ERR_INVALID, "damage: the pavement's modulus of rupture must be > 0");
        goto fail;
    }
    if (!(p->path_y[0] >= 0.0 && p->path_y[1] <= lane + 1e-12 && p->path_y[1] >= p->path_y[0])) {
        rc = pd_error(ctx, PD_ERR_RANGE,
                      "damage: the wheel paths at y = %g m and %g m are not both on the %g m wide lane slab", p->path_y[0],
                      p->path_y[1], lane);
        goto fail;
    }
    double nsd = p->L / p->ds;
    p->ns_slab = (size_t)floor(nsd + 0.5);
    if (p->ns_slab < 2 || fabs((double)p->ns_slab * p->ds - p->L) > 1e-9 * p->L) {
        rc = pd_error(ctx, PD_ERR_INVALID, "damage: the station spacing %g m must divide the slab length %g m", p->ds,
                      p->L);
        goto fail;
    }
    if (p->M < 1) {
        rc = pd_error(ctx, PD_ERR_INVALID, "damage: the model has no slabs");
        goto fail;
    }
    p->refine = o->refine > 0 ? (size_t)o->refine : 4;
    p->dsi = p->ds / (double)p->refine;
    p->stride = o->step > 0 ? (size_t)o->step : 2;
    p->dstep = (double)p->stride * p->ds;
    p->n_st = p->M * p->ns_slab * p->refine + 1;
    if ((rc = pick_points(m, p)) != PD_OK) goto fail;
    p->R = p->nq * p->P;
    if ((rc = pd_damage_build_influence(m, p)) != PD_OK) goto fail;
    if ((rc = pd_damage_condition_stress(m, p)) != PD_OK) goto fail;
    if ((rc = pd_damage_standard_axle(p)) != PD_OK) goto fail;
    p->model = m;
    p->t_plan = now_s() - t0;
    *out = p;
    return PD_OK;
fail:
    pd_damage_plan_destroy(p);
    return rc;
}

/* The standard 18-kip single axle: static, zero wander (the equivalency factor's reference). */
pd_status pd_damage_standard_axle(pd_damage_plan *p)
{
    int rc;
    {
        pd_damage_workspace *w = NULL;
        if ((rc = pd_damage_workspace_create(p, &w)) != PD_OK) return rc;
        double d0 = 0.0, st = PD_DAMAGE_STANDARD_AXLE_N;
        pd_damage_batch b;
        memset(&b, 0, sizeof b);
        b.n = 1;
        b.naxles = 1;
        b.axle_offset_m = &d0;
        b.station_spacing_m = p->ds;
        b.stations = p->ns_slab;
        b.slabs = p->M;
        b.static_n = &st;
        pd_damage_result r;
        p->std_damage = -1.0; /* execute: no equivalency factor while building the reference */
        rc = pd_damage_execute(p, w, &b, &r, NULL, NULL, NULL);
        pd_damage_workspace_destroy(w);
        if (rc) return rc;
        p->std_damage = r.static_load.damage_per_pass;
        p->std_peak = r.static_load.peak_stress_pa;
    }
    return PD_OK;
}

pd_status pd_damage_plan_info(const pd_damage_plan *p, pd_damage_info *i)
{
    if (!p || !i) return PD_ERR_INVALID;
    memset(i, 0, sizeof *i);
    i->n_points = p->P;
    i->point_node = p->node;
    i->point_x_m = p->px;
    i->point_y_m = p->py;
    i->point_region = p->region;
    memcpy(i->region_points, p->region_points, sizeof i->region_points);
    i->slab_x0_m = p->x0;
    i->slab_length_m = p->L;
    i->model_slabs = p->M;
    i->station_spacing_m = p->ds;
    i->n_stations = p->n_st;
    i->path_y_m[0] = p->path_y[0];
    i->path_y_m[1] = p->path_y[1];
    i->n_wander = p->nw;
    i->wander_m = p->opt.wander_m;
    i->rupture_pa = p->mr;
    i->static_bottom_pa = p->s0b_aos;
    i->static_top_pa = p->s0t_aos;
    i->static_principal_max_pa = p->s0_max;
    i->fatigue = &p->opt.fatigue;
    i->cycles = p->opt.cycles;
    i->responses = p->opt.responses;
    i->deflection = p->opt.deflection;
    i->standard_axle_n = PD_DAMAGE_STANDARD_AXLE_N;
    i->standard_damage_per_pass = p->std_damage;
    i->standard_peak_stress_pa = p->std_peak;
    i->time_plan_s = p->t_plan;
    i->influence_spacing_m = p->dsi;
    i->refine = p->refine;
    i->step_m = p->dstep;
    return PD_OK;
}
