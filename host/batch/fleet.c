/* pavedyn — fleet runs: the realizations of a study through a backend, in bounded batches (batch module).
 *
 * Geometry (docs/batch.md "Geometry"): the road starts at x = 0; slab k spans [k L, (k + 1) L) and
 * ends at joint k + 1; the rear axle of every vehicle starts near x = 0, the analysed slabs are
 * [A0, A1) = [(slabs - slabs_analysed) L, slabs L), and each run stops when the last axle has
 * passed A1. The road extends beyond A1 far enough for the steer axle's footprint at the end.
 *
 * Per realization i (pure functions of (study, i)): parameters and joint faults from
 * pd_study_draw (once per realization and run); its road from the road module's plan (one per
 * fleet: pd_road_plan_synthesize with the drawn slope variance (2.5), warping deflection (2.8) and
 * per-slab faults (2.7)), written straight into the backend's road layout; the vehicle variation of
 * the draw packed by pd_vehicle_pack.
 *
 * Space stepping (kernels/vehicle_space.h, docs/batch.md "Space steps"): a realization of speed V
 * with the vehicle's time step dt advances DX = dx 2^e per step, e = round(log2(V dt / dx)) (dx the
 * road spacing), so its own step dt_l = DX / V lies within [dt / sqrt 2, dt sqrt 2]; e depends on
 * the realization alone. A launch holds the lanes of one vehicle type and one e: all start at the
 * type's start position and stand at the same road position every step. For e < 0 the road of the
 * lane is resampled onto dx 2^e (the same piecewise-linear profile), so that DX is always a whole
 * number K of samples.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cblas.h>

#include "pavedyn/batch.h"
#include "pavedyn/road.h"
#include "pavedyn/vehicle.h"
#include "pd_batch_internal.h"
#include "pd_batch_variants.h"
#include "pd_batch_vehicle.h"
#include "pd_internal.h"
#include "pd_vehicle_pack.h"

#define FLEET_MAX_JOINTS PD_STUDY_MAX_JOINTS
/* Runaway limits of the divergence flag: the criterion of pd_vehicle_simulate (|q| > 10 m or
 * 10 rad) and a tire force above 100 MN (a thousand times any axle load). */
#define FLEET_QMAX 10.0
#define FLEET_FMAX 1.0e8
/* Space-step exponents: DX = dx 2^e, e in [FLEET_EMIN, FLEET_EMAX] (a road resampled at most 16-fold) */
#define FLEET_EMIN (-4)
#define FLEET_EMAX 20

/* Launch order of a batch: vehicle type, then speed (equal step counts within a SIMD block), then
 * index; a total order, so the grouping is deterministic. */
typedef struct order_key {
    int vehicle, e;
    double speed;
    uint32_t index, pos;
} order_key;

typedef struct {
    pd_vehicle *v;
    pd_fleet_type_info info;
    double g[PD_BG_N];
    size_t np; /* recorded forces per lane */
    double beta_ref;
} fleet_type;

struct pd_fleet {
    pd_context *ctx;
    pd_backend *b;
    pd_study s;
    int ntypes;
    fleet_type t[PD_STUDY_MAX_VEHICLES];
    pd_road_config road;
    pd_road_plan *plan;
    pd_fleet_geometry geo;
    size_t cap, np_max, nst, nj;
    pd_realization *par;
    double *faults; /* [cap][nj]: the drawn fault heights of each realization of the batch */
    pd_realization_result *res;
    double *agg, *forces;
    uint32_t *order;
    order_key *keys;
    pd_fleet_run_stats last;
};

/* ---------------------------------------------------------------- flop count */

/* Counted model flops of one pd_veh_step (kernels/vehicle_step.h, tire.h, leaf.h) for a vehicle
 * with n DOF, nl leaf springs, na axles of ns footprint springs, nd dampers and nf friction joints:
 * every +, -, * and / of the source as written, exp counted as one; fmin, fmax, floor, fabs,
 * comparisons, selects, loads and index arithmetic not counted. docs/batch.md "Flop count" derives
 * each term. */
static double flops_per_step(int n, int nl, int na, int ns, int nd, int nf)
{
    double kicks = 2.0 * (2.0 * n + nf * (4.0 * n + 2.0)); /* two half kicks: v += h a; friction projection */
    double drift = 4.0 * n + 3.0;                          /* q += dt v, vp = v + hh a, X += dt V, hh */
    double leaf = nl * (4.0 * n + 25.0);                   /* deflection row, (2.16) law 19, commit 6 */
    double tire = na * (4.0 * n + 11.0 + 13.0 * ns);       /* centre row, table 5, per spring 13 */
    double damp = nd * (4.0 * n + 1.0);
    double minv = 2.0 * n * (double)n;                     /* accelerations M^-1 Q */
    return kicks + drift + leaf + tire + damp + minv;
}

/* The vehicle module's count of the same step (docs/vehicle.md "Kernel interface"): also every
 * compare, select, fmin, fmax and floor as one operation, exp not counted:
 * F = 2 D^2 + D (8 + 8R + 4L + 4A + 4P) + 3 + 8R + 26L + 15A + P + 21 A N. */
static double fpops_per_step(int n, int nl, int na, int ns, int nd, int nf)
{
    double D = n;
    return 2.0 * D * D + D * (8.0 + 8.0 * nf + 4.0 * nl + 4.0 * na + 4.0 * nd) + 3.0 + 8.0 * nf + 26.0 * nl +
           15.0 * na + nd + 21.0 * na * (double)ns;
}

/* ---------------------------------------------------------------- setup */

static int load_vehicle(pd_context *ctx, const char *path, pd_vehicle **out)
{
    pd_vehicle_config cfg;
    int rc = pd_vehicle_load(ctx, path, &cfg);
    if (rc) return rc;
    return pd_vehicle_create(ctx, &cfg, out);
}

/* Active counts from a nominal packed lane (the vehicle module orders active entries first). */
static void active_counts(const double *par, fleet_type *T)
{
    int nl = 0, nd = 0, nf = 0;
    for (int e = 0; e < PD_VEH_NLEAF_MAX; e++) {
        int on = par[PD_VP_LEAF + e * PD_VL_N + PD_VL_K1] != 0.0;
        for (int k = 0; k < PD_VEH_NDOF_MAX; k++) on |= par[PD_VP_JL + e * PD_VEH_NDOF_MAX + k] != 0.0;
        if (on) nl = e + 1;
    }
    for (int d = 0; d < PD_VEH_NDAMP_MAX; d++) {
        int on = par[PD_VP_CD + d] != 0.0;
        for (int k = 0; k < PD_VEH_NDOF_MAX; k++) on |= par[PD_VP_JD + d * PD_VEH_NDOF_MAX + k] != 0.0;
        if (on) nd = d + 1;
    }
    for (int f = 0; f < PD_VEH_NFRIC_MAX; f++) {
        int on = par[PD_VP_FRIC + f * PD_VF_N + PD_VF_TAU] != 0.0;
        for (int k = 0; k < PD_VEH_NDOF_MAX; k++) on |= par[PD_VP_JF + f * PD_VEH_NDOF_MAX + k] != 0.0;
        if (on) nf = f + 1;
    }
    T->info.nleaf = nl;
    T->info.ndamp = nd;
    T->info.nfric = nf;
}

static int pick_variant(const pd_fleet_type_info *i)
{
#define PD_BV_ROW(K, ndof, nleaf, naxle, ndamp, nfric) { ndof, nleaf, naxle, ndamp, nfric },
    static const int B[PD_BV_NVARIANTS][5] = { PD_BV_LIST(PD_BV_ROW) };
#undef PD_BV_ROW
    for (int k = 0; k < PD_BV_NVARIANTS; k++)
        if (i->ndof <= B[k][0] && i->nleaf <= B[k][1] && i->naxles <= B[k][2] && i->ndamp <= B[k][3] &&
            i->nfric <= B[k][4])
            return k;
    return PD_BV_NVARIANTS - 1;
}

void pd_fleet_destroy(pd_fleet *f)
{
    if (!f) return;
    for (int t = 0; t < f->ntypes; t++) pd_vehicle_destroy(f->t[t].v);
    pd_free(f->ctx, f->par);
    pd_free(f->ctx, f->res);
    pd_free(f->ctx, f->agg);
    pd_free(f->ctx, f->forces);
    pd_free(f->ctx, f->order);
    pd_free(f->ctx, f->keys);
    pd_free(f->ctx, f->faults);
    pd_road_plan_destroy(f->plan);
    pd_free(f->ctx, f);
}

/* Type setup: vehicle, counts, variant, start and end positions. */
static int setup_type(pd_fleet *f, int t, double *par1, double *x1, const double *flat, size_t nflat)
{
    fleet_type *T = &f->t[t];
    const pd_study *s = &f->s;
    int rc = load_vehicle(f->ctx, s->vehicle[t].path, &T->v);
    if (rc) return rc;
    pd_fleet_type_info *ti = &T->info;
    ti->name = s->vehicle[t].name;
    ti->vehicle = T->v;
    ti->naxles = (int)pd_vehicle_axle_count(T->v);
    ti->ndof = (int)pd_vehicle_dof_count(T->v);
    ti->dt_s = pd_vehicle_time_step_s(T->v);
    if (ti->naxles > PD_MAX_AXLES || ti->naxles > PD_VEH_NAXLE_MAX)
        return pd_error(f->ctx, PD_ERR_RANGE, "vehicle '%s': %d axles, at most %d", ti->name, ti->naxles, PD_MAX_AXLES);
    const pd_vehicle_config *vc = pd_vehicle_get_config(T->v);
    T->beta_ref = vc->group[1].leaf.beta_m;
    /* nominal pack on a flat road: active counts and the footprint springs */
    pd_vehicle_road vr = { flat, nflat, 0.0, f->geo.road_dx_m };
    double ahead, behind;
    pd_vehicle_footprint_extent(T->v, &ahead, &behind);
    pd_vehicle_variation var;
    pd_vehicle_variation_default(&var);
    rc = pd_vehicle_pack(f->ctx, T->v, &var, &vr, behind + 0.05, 0, 1, par1, x1, NULL);
    if (rc) return rc;
    active_counts(par1, T);
    ti->springs = (int)pd_vehicle_tire_data(T->v)[PD_TS_NACT];
    ti->variant = pick_variant(ti);
    ti->flops_per_step = flops_per_step(ti->ndof, ti->nleaf, ti->naxles, ti->springs, ti->ndamp, ti->nfric);
    ti->fp_ops_per_step = fpops_per_step(ti->ndof, ti->nleaf, ti->naxles, ti->springs, ti->ndamp, ti->nfric);
    /* start: every footprint on the road, two samples of margin; end: the last axle past A1 */
    ti->start_m = behind + 2.0 * f->geo.road_dx_m;
    double s_last = pd_vehicle_axle_position_m(T->v, (size_t)ti->naxles - 1);
    ti->end_m = f->geo.analysed_to_m + s_last + 0.01;
    if (!(ti->start_m < f->geo.analysed_from_m))
        return pd_error(f->ctx, PD_ERR_RANGE,
                        "study: the %d lead-in slab(s) before the analysed ones (%.3g m) are shorter than vehicle '%s' "
                        "needs to start on the road (%.3g m): raise slabs or lower slabs_analysed",
                        s->slabs - s->slabs_analysed, f->geo.analysed_from_m, ti->name, ti->start_m);
    T->np = (size_t)s->slabs_analysed * (size_t)ti->naxles * f->nst;
    double *g = T->g;
    g[PD_BG_DT] = ti->dt_s;
    g[PD_BG_A0] = f->geo.analysed_from_m;
    g[PD_BG_A1] = f->geo.analysed_to_m;
    g[PD_BG_INV_DS] = 1.0 / f->geo.station_spacing_m;
    g[PD_BG_DS] = f->geo.station_spacing_m;
    g[PD_BG_NST] = (double)f->nst;
    g[PD_BG_NTOT] = (double)((size_t)s->slabs_analysed * f->nst);
    g[PD_BG_NAXLE] = (double)ti->naxles;
    g[PD_BG_NP] = (double)T->np;
    g[PD_BG_QMAX] = FLEET_QMAX;
    g[PD_BG_FMAX] = FLEET_FMAX;
    return PD_OK;
}

pd_status pd_fleet_create(pd_context *ctx, const pd_study *s, pd_backend *b, size_t batch, pd_fleet **out)
{
    if (!ctx || !s || !b || !out) return pd_error(ctx, PD_ERR_INVALID, "pd_fleet_create: NULL argument");
    *out = NULL;
    if (!b->ops->vehicle) return pd_error(ctx, PD_ERR_UNAVAILABLE, "backend '%s' has no vehicle kernel", b->ops->name);
    if (s->nvehicles < 1 || s->nvehicles > PD_STUDY_MAX_VEHICLES)
        return pd_error(ctx, PD_ERR_INVALID, "study has %d vehicle types", s->nvehicles);
    if (batch == 0) batch = s->batch_size > 0 ? (size_t)s->batch_size : 1024;
    if (batch > (size_t)1 << 20) return pd_error(ctx, PD_ERR_RANGE, "batch of %zu realizations is too large", batch);
    pd_fleet *f = pd_calloc(ctx, 1, sizeof *f);
    if (!f) return PD_ERR_NOMEM;
    f->ctx = ctx;
    f->b = b;
    f->s = *s;
    f->cap = batch;

    pd_road_config_default(&f->road);
    pd_fleet_geometry *G = &f->geo;
    G->slab_length_m = s->slab_length_m;
    G->stations = pd_study_stations_per_slab(s);
    f->nst = (size_t)G->stations;
    G->station_spacing_m = pd_study_station_spacing(s);
    G->slabs_analysed = s->slabs_analysed;
    G->analysed_from_m = (double)(s->slabs - s->slabs_analysed) * s->slab_length_m;
    G->analysed_to_m = (double)s->slabs * s->slab_length_m;
    G->road_dx_m = f->road.dx_m;

    size_t nflat = 0;
    double *par1 = pd_malloc(ctx, PD_VEH_NPAR * sizeof *par1), *x1 = pd_malloc(ctx, PD_VEH_NSTATE * sizeof *x1);
    double *flat = NULL;
    int rc = par1 && x1 ? PD_OK : PD_ERR_NOMEM;
    if (!rc) {
        nflat = (size_t)ceil((G->analysed_to_m + 100.0) / G->road_dx_m);
        flat = pd_calloc(ctx, nflat, sizeof *flat);
        if (!flat) rc = PD_ERR_NOMEM;
    }
    double end = 0.0;
    for (int t = 0; t < s->nvehicles && !rc; t++) {
        f->ntypes = t + 1;
        rc = setup_type(f, t, par1, x1, flat, nflat);
        if (!rc) {
            double ahead, behind;
            pd_vehicle_footprint_extent(f->t[t].v, &ahead, &behind);
            double e = f->t[t].info.end_m + ahead;
            end = e > end ? e : end;
            if (f->t[t].np > f->np_max) f->np_max = f->t[t].np;
        }
    }
    pd_free(ctx, par1);
    pd_free(ctx, x1);
    pd_free(ctx, flat);
    if (!rc) {
        /* 1 m beyond the last footprint covers the last step (DX < the station spacing) */
        G->road_length_m = end + 1.0 + G->station_spacing_m;
        f->road.length_m = G->road_length_m;
        f->road.components = PD_ROAD_COMP_ALL; /* roughness, the drawn faults (2.7), warping */
        f->road.method = PD_ROAD_METHOD_FILTER;
        f->road.roughness = PD_ROAD_ROUGHNESS_SLOPE_VARIANCE;
        f->road.n_joint_spacing = 1;
        f->road.joint_spacing_m[0] = s->slab_length_m;
        f->road.fault_dist = PD_ROAD_FAULT_CONSTANT;
        f->road.fault_m = 0.0;
        G->road_samples = (size_t)floor(f->road.length_m / f->road.dx_m * (1.0 + 1e-12)) + 1;
        G->joints = (int)ceil(G->road_length_m / s->slab_length_m) + 1;
        if (G->joints > FLEET_MAX_JOINTS)
            rc = pd_error(ctx, PD_ERR_RANGE, "study: the road (%.4g m) has more than %d joints", G->road_length_m,
                          FLEET_MAX_JOINTS);
    }
    if (!rc) rc = pd_road_plan_create(ctx, &f->road, &f->plan); /* checks the road once */
    if (!rc && pd_road_plan_samples(f->plan) != G->road_samples)
        rc = pd_error(ctx, PD_ERR_INVALID, "fleet road: %zu samples planned, %zu expected",
                      pd_road_plan_samples(f->plan), G->road_samples);
    if (!rc) {
        f->nj = (size_t)G->joints;
        f->par = pd_calloc(ctx, f->cap, sizeof *f->par);
        f->res = pd_calloc(ctx, f->cap, sizeof *f->res);
        f->agg = pd_calloc(ctx, f->cap * f->nst, sizeof *f->agg);
        f->forces = pd_calloc(ctx, f->cap * (f->np_max ? f->np_max : 1), sizeof *f->forces);
        f->order = pd_calloc(ctx, f->cap, sizeof *f->order);
        f->keys = pd_calloc(ctx, f->cap, sizeof *f->keys);
        f->faults = pd_calloc(ctx, f->cap * f->nj, sizeof *f->faults);
        if (!f->par || !f->res || !f->agg || !f->forces || !f->order || !f->keys || !f->faults) rc = PD_ERR_NOMEM;
    }
    if (rc) {
        pd_fleet_destroy(f);
        return rc;
    }
    *out = f;
    return PD_OK;
}

size_t pd_fleet_batch_capacity(const pd_fleet *f) { return f ? f->cap : 0; }

pd_status pd_fleet_type(const pd_fleet *f, int type, pd_fleet_type_info *out)
{
    if (!f || !out || type < 0 || type >= f->ntypes) return PD_ERR_INVALID;
    *out = f->t[type].info;
    return PD_OK;
}

void pd_fleet_geometry_of(const pd_fleet *f, pd_fleet_geometry *out)
{
    if (f && out) *out = f->geo;
}

void pd_fleet_last_run(const pd_fleet *f, pd_fleet_run_stats *out)
{
    if (f && out) *out = f->last;
}

/* ---------------------------------------------------------------- realizations */

pd_status pd_fleet_variation(const pd_fleet *f, const pd_realization *r, pd_vehicle_variation *var)
{
    if (!f || !r || !var || r->vehicle < 0 || r->vehicle >= f->ntypes) return PD_ERR_INVALID;
    const fleet_type *T = &f->t[r->vehicle];
    pd_vehicle_variation_default(var);
    var->speed_mps = r->value[PD_PARAM_SPEED];
    var->payload_scale = r->value[PD_PARAM_PAYLOAD_SCALE];
    double p = r->value[PD_PARAM_TIRE_PRESSURE];
    var->tire_pressure_pa = isnan(p) ? 0.0 : p;
    double beta = r->value[PD_PARAM_LEAF_BETA];
    /* an absolute beta replaces the drive group's; every other spring keeps its ratio to it */
    var->leaf_beta_scale = isnan(beta) ? 1.0 : beta / T->beta_ref;
    var->leaf_stiffness_scale = r->value[PD_PARAM_LEAF_STIFFNESS_SCALE];
    var->friction_scale = r->value[PD_PARAM_ROCKER_FRICTION_SCALE];
    return PD_OK;
}

/* Space-step exponent of a realization: DX = dx 2^e with e = round(log2(V dt / dx)) (docs/batch.md
 * "Space steps"). */
static int space_exponent(double v, double dt, double dx)
{
    double r = log2(v * dt / dx);
    if (!(r > FLEET_EMIN)) return FLEET_EMIN; /* also NaN: the checks of space_step reject it */
    if (!(r < FLEET_EMAX)) return FLEET_EMAX;
    return (int)lround(r);
}

typedef struct {
    int e;          /* exponent */
    double dx;      /* DX (m) */
    double dt;      /* dt_l = DX / V (s) */
    size_t q;       /* road resampling factor (e < 0: 2^-e, else 1) */
    size_t k;       /* road samples per step (e > 0: 2^e, else 1) */
} space_step;

/* The space step of realization r, checked: DX below the station spacing (at most one station per
 * step), dt_l at most twice the vehicle's step. */
static int space_step_of(const pd_fleet *f, pd_context *ctx, const pd_realization *r, space_step *out)
{
    const fleet_type *T = &f->t[r->vehicle];
    const double v = r->value[PD_PARAM_SPEED], dt = T->info.dt_s, dx = f->geo.road_dx_m;
    space_step st;
    st.e = space_exponent(v, dt, dx);
    st.dx = ldexp(dx, st.e);
    st.dt = st.dx / v;
    st.q = st.e < 0 ? (size_t)1 << -st.e : 1;
    st.k = st.e > 0 ? (size_t)1 << st.e : 1;
    if (!(v > 0.0) || !(st.dx < f->geo.station_spacing_m))
        return pd_error(ctx, PD_ERR_RANGE,
                        "realization %u: speed %g m/s with time step %g s moves %g m per step, not in (0, %g m) "
                        "(the station spacing): lower the time step or widen station_spacing",
                        r->index, v, dt, st.dx, f->geo.station_spacing_m);
    if (!(st.dt <= 2.0 * dt))
        return pd_error(ctx, PD_ERR_RANGE,
                        "realization %u: speed %g m/s is too slow for the road spacing: its space step %g m (the "
                        "spacing / %zu) takes %g s, more than twice the vehicle's time step %g s",
                        r->index, v, st.dx, st.q, st.dt, dt);
    *out = st;
    return PD_OK;
}

pd_status pd_fleet_step(const pd_fleet *f, const pd_realization *r, double *dx_m, double *dt_s)
{
    if (!f || !r || r->vehicle < 0 || r->vehicle >= f->ntypes) return PD_ERR_INVALID;
    space_step st = { 0, 0.0, 0.0, 1, 1 };
    int rc = space_step_of(f, f->ctx, r, &st);
    if (rc) return rc;
    if (dx_m) *dx_m = st.dx;
    if (dt_s) *dt_s = st.dt;
    return PD_OK;
}

/* The road of realization r (faults: its drawn fault heights) into z[i*stride], i < road_samples. */
static int make_road(const pd_fleet *f, pd_context *ctx, const pd_realization *r, const double *fault, double *z,
                     size_t stride)
{
    pd_road_draw d;
    pd_road_draw_default(&d);
    d.slope_variance = r->value[PD_PARAM_ROUGHNESS_SV];
    d.warp_deflection_m = r->value[PD_PARAM_WARPING];
    d.fault_m = fault; /* slab k rises to the fault of joint k + 1 (2.7): the road module's convention */
    d.n_fault = f->nj;
    return pd_road_plan_synthesize(ctx, f->plan, f->s.seed, r->index, &d, z, stride);
}

pd_status pd_fleet_road(pd_fleet *f, uint32_t index, double *z_m, size_t n)
{
    if (!f || !z_m) return pd_error(f ? f->ctx : NULL, PD_ERR_INVALID, "pd_fleet_road: NULL argument");
    if (n < f->geo.road_samples)
        return pd_error(f->ctx, PD_ERR_INVALID, "pd_fleet_road: %zu samples given, %zu needed", n, f->geo.road_samples);
    pd_realization r;
    double fault[FLEET_MAX_JOINTS];
    pd_study_draw(&f->s, index, &r, fault, f->nj);
    return make_road(f, f->ctx, &r, fault, z_m, 1);
}

typedef struct {
    pd_fleet *f;
    int type;
    const uint32_t *pos; /* batch positions of the job's lanes */
    space_step st;       /* the job's space step */
    double nsteps;       /* steps of every lane of the job */
} run_user;

static pd_status lane_prepare(const pd_bv_job *job, pd_context *ctx, size_t j, size_t W, size_t lane, double *par, double *x,
                              double *aux, double *road, size_t rstride)
{
    const run_user *u = job->user;
    pd_fleet *f = u->f;
    const fleet_type *T = &f->t[u->type];
    size_t p = u->pos[j];
    const pd_realization *r = &f->par[p];
    pd_realization_result *res = &f->res[p];
    const size_t q = u->st.q, n = f->geo.road_samples;
    /* the road straight into the backend's layout; resampled onto dx / q (e < 0) in place */
    int rc = make_road(f, ctx, r, f->faults + p * f->nj, road, rstride * q);
    if (rc) return rc;
    for (size_t i = 0; i + 1 < n && q > 1; i++) {
        double z0 = road[i * q * rstride], z1 = road[(i + 1) * q * rstride];
        for (size_t m = 1; m < q; m++) road[(i * q + m) * rstride] = z0 + ((double)m / (double)q) * (z1 - z0);
    }
    pd_vehicle_variation var;
    pd_fleet_variation(f, r, &var);
    pd_vehicle_road vr = { road, (n - 1) * q + 1, 0.0, f->geo.road_dx_m / (double)q };
    double st[PD_VEH_NAXLE_MAX];
    rc = pd_vehicle_pack_strided(ctx, T->v, &var, &vr, rstride, T->info.start_m, lane, W, par, x, st);
    if (rc) {
        char msg[PD_ERRMSG_MAX];
        snprintf(msg, sizeof msg, "%s", pd_context_last_error(ctx));
        return pd_error(ctx, rc, "realization %u: %.900s", r->index, msg);
    }
    aux[PD_BA_NSTEPS * W + lane] = u->nsteps;
    for (int a = 0; a < PD_VEH_NAXLE_MAX; a++) aux[(PD_BA_FSTATIC + (size_t)a) * W + lane] = a < T->info.naxles ? st[a] : 0.0;
    for (int a = 0; a < T->info.naxles; a++) res->static_n[a] = st[a];
    return PD_OK;
}

static pd_status lane_finish(const pd_bv_job *job, pd_context *ctx, size_t j, size_t W, size_t lane, const double *rs,
                             const double *P)
{
    const run_user *u = job->user;
    pd_fleet *f = u->f;
    const fleet_type *T = &f->t[u->type];
    size_t p = u->pos[j];
    pd_realization_result *res = &f->res[p];
    const int na = T->info.naxles;
#define RS(k) rs[(size_t)(k) * W + lane]
    double div = RS(PD_BR_DIV);
    if (isnan(div))
        return pd_error(ctx, PD_ERR_BACKEND, "realization %u: the backend did not write the recording state",
                        res->index);
    double *agg = f->agg + p * f->nst;
    double *forces = f->forces + p * f->np_max;
    if (div >= 0.0) {
        res->diverged = 1;
        res->diverged_step = (long)div;
        for (int a = 0; a < na; a++) res->dlc[a] = res->peak_n[a] = res->mean_n[a] = NAN;
        for (size_t k = 0; k < f->nst; k++) agg[k] = NAN;
        for (size_t k = 0; k < T->np; k++) forces[k] = P[k];
        return PD_OK;
    }
    for (int a = 0; a < na; a++) {
        double n = RS(PD_BR_CNT + a);
        if (!(n > 0.0))
            return pd_error(ctx, PD_ERR_BACKEND, "realization %u: axle %d has no sample in the analysed slabs",
                            res->index, a + 1);
        double m1 = RS(PD_BR_S1 + a) / n;
        double var = RS(PD_BR_S2 + a) / n - m1 * m1;
        double mean = res->static_n[a] + m1;
        res->mean_n[a] = mean;
        res->dlc[a] = sqrt(fmax(var, 0.0)) / mean; /* DLC = sd / mean (Sweatman 1983) */
        res->peak_n[a] = RS(PD_BR_MAX + a);
    }
#undef RS
    for (size_t k = 0; k < T->np; k++) {
        if (isnan(P[k]))
            return pd_error(ctx, PD_ERR_BACKEND, "realization %u: station force %zu of %zu was not recorded", res->index, k,
                            T->np);
        forces[k] = P[k];
    }
    int rc = pd_vehicle_aggregate_loading(forces, (size_t)f->s.slabs_analysed, (size_t)na, f->nst, res->static_n, agg);
    if (rc) return pd_error(ctx, rc, "realization %u: aggregate loading failed", res->index);
    return PD_OK;
}


static int cmp_order(const void *pa, const void *pb)
{
    const order_key *a = pa, *b = pb;
    if (a->vehicle != b->vehicle) return a->vehicle < b->vehicle ? -1 : 1;
    if (a->e != b->e) return a->e < b->e ? -1 : 1;
    if (a->speed != b->speed) return a->speed < b->speed ? -1 : 1;
    return a->index < b->index ? -1 : a->index > b->index;
}

pd_status pd_fleet_run(pd_fleet *f, uint32_t first, size_t n, const pd_realization_result **res_out,
                       const pd_realization **par_out)
{
    if (!f) return PD_ERR_INVALID;
    if (n > f->cap) return pd_error(f->ctx, PD_ERR_INVALID, "pd_fleet_run: %zu realizations exceed the batch of %zu", n, f->cap);
    if ((uint64_t)first + n > (uint64_t)0xffffffffu + 1u)
        return pd_error(f->ctx, PD_ERR_RANGE, "pd_fleet_run: realization index beyond 2^32");
    double t0 = pd_batch_now();
    memset(&f->last, 0, sizeof f->last);
    int rc = PD_OK;
    for (size_t p = 0; p < n && !rc; p++) {
        pd_realization *r = &f->par[p];
        pd_study_draw(&f->s, first + (uint32_t)p, r, f->faults + p * f->nj, f->nj); /* the only draw */
        pd_realization_result *q = &f->res[p];
        memset(q, 0, sizeof *q);
        q->index = r->index;
        q->vehicle = r->vehicle;
        q->naxles = f->t[r->vehicle].info.naxles;
        q->diverged_step = -1;
        q->aggregate = f->agg + p * f->nst;
        q->forces_n = f->forces + p * f->np_max;
        order_key *k = &f->keys[p];
        k->vehicle = r->vehicle;
        k->speed = r->value[PD_PARAM_SPEED];
        k->index = r->index;
        k->pos = (uint32_t)p;
        space_step st = { 0, 0.0, 0.0, 1, 1 };
        rc = space_step_of(f, f->ctx, r, &st);
        k->e = st.e;
    }
    if (rc) return rc;
    qsort(f->keys, n, sizeof *f->keys, cmp_order);
    for (size_t p = 0; p < n; p++) f->order[p] = f->keys[p].pos;
    /* The per-lane packing runs LAPACK (10 x 10 solves of pd_vehicle_pack) inside the backend's
     * worker threads; OpenBLAS's own pool would oversubscribe the cores (measured: 4-6 % of the
     * run spinning in exec_blas_async), so it runs single-threaded during the launch. */
    int blas_threads = openblas_get_num_threads();
    if (blas_threads > 1) openblas_set_num_threads(1);
    size_t i0 = 0;
    while (i0 < n && !rc) {
        /* an interruption (pd_context_set_interrupt) stops between vehicle-type launches */
        if ((rc = pd_check_interrupt(f->ctx)) != PD_OK) break;
        /* one launch per vehicle type and space step */
        int t = f->keys[i0].vehicle, e = f->keys[i0].e;
        size_t i1 = i0;
        while (i1 < n && f->keys[i1].vehicle == t && f->keys[i1].e == e) i1++;
        fleet_type *T = &f->t[t];
        run_user u;
        u.f = f;
        u.type = t;
        u.pos = f->order + i0;
        rc = space_step_of(f, f->ctx, &f->par[f->order[i0]], &u.st);
        if (rc) break;
        u.nsteps = ceil((T->info.end_m - T->info.start_m) / u.st.dx);
        double g[PD_BG_N];
        memcpy(g, T->g, sizeof g);
        g[PD_BG_DX] = u.st.dx;
        g[PD_BG_XS] = T->info.start_m;
        g[PD_BG_K] = (double)u.st.k;
        pd_bv_job job;
        memset(&job, 0, sizeof job);
        job.n = i1 - i0;
        job.variant = T->info.variant;
        job.tire = pd_vehicle_tire_data(T->v);
        job.tire_n = pd_vehicle_tire_data_size();
        job.g = g;
        job.nroad = (f->geo.road_samples - 1) * u.st.q + 1;
        job.pstride = T->np + 1;
        job.prepare = lane_prepare;
        job.finish = lane_finish;
        job.user = &u;
        rc = f->b->ops->vehicle(f->b, &job);
        f->last.lane_steps += job.lane_steps;
        f->last.seconds_kernel += job.seconds_kernel;
        f->last.cpu_seconds_kernel += job.cpu_seconds_kernel;
        f->last.flops += job.lane_steps * T->info.flops_per_step;
        i0 = i1;
    }
    if (blas_threads > 1) openblas_set_num_threads(blas_threads);
    f->last.seconds = pd_batch_now() - t0;
    if (rc) return rc;
    if (res_out) *res_out = f->res;
    if (par_out) *par_out = f->par;
    return PD_OK;
}
