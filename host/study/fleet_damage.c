/* pavedyn — the damage stage of a fleet run: batches of station forces through the damage plan
 * (batch module; issue 9, docs/batch.md "Damage stage").
 *
 * Per pd_fleet_run batch: the converged realizations are grouped by vehicle type, in ascending
 * wander offset inside a type (ties: realization index order), and executed by pd_damage_execute on the station forces the batch
 * returned (pointers into the batch: nothing is copied, nothing is written to disk). The group is
 * cut into chunks of DMG_CHUNK histories that worker threads execute with their own workspace;
 * the per-history results land in the history's own row. Accumulation then runs on one thread
 * over the rows in group order (pd_damage_accum_add: exact sums; histogram counts), so nothing
 * depends on the batch size, the chunking or the thread count.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cblas.h>

#include "pavedyn/batch.h"
#include "pavedyn/damage.h"
#include "pavedyn/study.h"
#include "pavedyn/vehicle.h"
#include "pd_internal.h"
#include "study_internal.h"

#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#define DMG_CHUNK 32 /* at most this many histories per pd_damage_execute call of a worker: 64 measured
                      * 1.92 -> 1.66 ms per realization against 16 (row building amortized). A batch's
                      * groups are cut into pieces of at most DMG_CHUNK, and smaller ones (DMG_CHUNK_MIN
                      * at least) when the batch would otherwise give fewer than 2 pieces per thread:
                      * the groups of a 64-realization batch (three types of ~20) were one chunk each,
                      * so one thread did two thirds of the work. Results do not depend on the pieces
                      * (batch_damage_run checks bitwise independence of chunking). */
#define DMG_CHUNK_MIN 8

typedef struct {
    pd_damage_accum *acc;
    long *hist[2]; /* [PD_FLEET_DAMAGE_BINS] dynamic, static */
    long excluded;
    int naxles;
    double offset_m[PD_MAX_AXLES];
} type_acc;

struct pd_fleet_damage {
    pd_context *ctx;
    const pd_study *s;
    pd_damage_plan *plan;
    pd_damage_info info;
    size_t P;
    int ntypes, threads;
    size_t stations, slabs;
    double ds;
    type_acc t[PD_STUDY_MAX_VEHICLES];
    pd_damage_workspace **ws; /* [threads] */
    unsigned char *warm;      /* [types * threads]: workspace already used with this type */
    /* batch buffers, capacity cap histories */
    size_t cap;
    size_t goff[PD_STUDY_MAX_VEHICLES], gm[PD_STUDY_MAX_VEHICLES]; /* each type's group: [goff, goff + gm) */
    size_t *chunk;            /* [3 * cap]: the batch's pieces (type, j0, j1) */
    uint32_t *pos;            /* group member -> batch position */
    const double **fptr;      /* [cap] station forces of each member */
    double *static_n;         /* [cap * PD_MAX_AXLES] */
    double *wander;           /* [cap] */
    pd_damage_result *gres;   /* [cap] group order */
    double *gpoint, *gpoint_s; /* [cap * P] group order */
    /* rows of the last batch, batch order */
    size_t nrows;
    double *r_dpp, *r_dpp_s, *r_total, *r_point, *r_point_s, *r_region, *r_region_s, *r_peak;
    long *r_crit;
    pd_fleet_damage_cost cost;
    /* the sample history of the figure: the realization with the largest dynamic damage per pass
     * (the lowest index among equals; the first converged one when none has damage) */
    struct {
        int have, type;
        uint32_t index;
        double dpp, wander;
        long crit;
        double static_n[PD_MAX_AXLES];
        double *forces;
        size_t nforces;
    } sample;
};

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void pd_fleet_damage_destroy(pd_fleet_damage *d)
{
    if (!d) return;
    pd_context *ctx = d->ctx;
    for (int v = 0; v < d->ntypes; v++) {
        pd_damage_accum_destroy(d->t[v].acc);
        pd_free(ctx, d->t[v].hist[0]);
        pd_free(ctx, d->t[v].hist[1]);
    }
    if (d->ws)
        for (int k = 0; k < d->threads; k++) pd_damage_workspace_destroy(d->ws[k]);
    pd_free(ctx, d->ws);
    pd_free(ctx, d->warm);
    pd_damage_plan_destroy(d->plan);
    pd_free(ctx, d->sample.forces);
    void *bufs[] = { d->chunk, d->pos,    d->fptr,    d->static_n,  d->wander, d->gres,     d->gpoint,
                     d->gpoint_s, d->r_dpp, d->r_dpp_s,   d->r_total, d->r_point, d->r_point_s,
                     d->r_region, d->r_region_s, d->r_peak, d->r_crit };
    for (size_t k = 0; k < sizeof bufs / sizeof bufs[0]; k++) pd_free(ctx, bufs[k]);
    pd_free(ctx, d);
}

/* The plan of the study's damage stage on its pavement model. */
static int make_plan(pd_fleet_damage *d, double station_spacing_m)
{
    const pd_study_damage *sd = &d->s->damage;
    pd_slab_model *m = NULL;
    int rc = pd_slab_model_create(d->ctx, &sd->pavement, &m);
    if (rc) return rc;
    pd_damage_options o;
    rc = pd_damage_options_default(d->ctx, &o);
    if (!rc) {
        o.responses = sd->responses;
        o.cycles = sd->cycles;
        o.fatigue = sd->curve;
        o.condition.gradient_k_per_m = sd->gradient_k_per_m;
        o.condition.warping = sd->warping;
        o.condition.self_weight = sd->self_weight;
        o.station_spacing_m = station_spacing_m;
        o.n_wander = sd->n_wander;
        for (size_t k = 0; k < sd->n_wander; k++) o.wander_m[k] = sd->wander_m[k];
        /* the study reports no deflection (pd_damage_result.peak_deflection_m is not used): without
         * it the plan needs a quarter fewer adjoint solves and the superposition a quarter fewer
         * columns; the stresses, and so every damage, are the same bits either way */
        o.deflection = 0;
        rc = pd_damage_plan_create(m, &o, &d->plan);
    }
    pd_slab_model_destroy(m);
    return rc;
}

static int grow(pd_fleet_damage *d, size_t n)
{
    if (n <= d->cap) return PD_OK;
    pd_context *ctx = d->ctx;
    size_t P = d->P, R = PD_DAMAGE_REGIONS;
#define GROW(ptr, count)                                                   \
    do {                                                                   \
        void *q_ = pd_realloc(ctx, (void *)(ptr), (count) * sizeof *(ptr)); \
        if (!q_) return PD_ERR_NOMEM;                                      \
        (ptr) = q_;                                                        \
    } while (0)
    GROW(d->pos, n);
    GROW(d->chunk, 3 * n);
    GROW(d->fptr, n);
    GROW(d->static_n, n * PD_MAX_AXLES);
    GROW(d->wander, n);
    GROW(d->gres, n);
    GROW(d->gpoint, n * P);
    GROW(d->gpoint_s, n * P);
    GROW(d->r_dpp, n);
    GROW(d->r_dpp_s, n);
    GROW(d->r_total, n);
    GROW(d->r_point, n * P);
    GROW(d->r_point_s, n * P);
    GROW(d->r_region, n * R);
    GROW(d->r_region_s, n * R);
    GROW(d->r_peak, n);
    GROW(d->r_crit, n);
#undef GROW
    d->cap = n;
    return PD_OK;
}

pd_status pd_fleet_damage_create(pd_context *ctx, const pd_study *s, const struct pd_fleet *f, int threads,
                                 pd_fleet_damage **out)
{
    if (!ctx || !s || !f || !out) return pd_error(ctx, PD_ERR_INVALID, "pd_fleet_damage_create: NULL argument");
    *out = NULL;
    if (!s->damage.enabled)
        return pd_error(ctx, PD_ERR_INVALID, "study '%s' has no [pavement]: no damage stage", s->name);
    pd_fleet_damage *d = pd_calloc(ctx, 1, sizeof *d);
    if (!d) return PD_ERR_NOMEM;
    d->ctx = ctx;
    d->s = s;
    double t0 = now_s();
    pd_fleet_geometry g;
    pd_fleet_geometry_of(f, &g);
    d->stations = (size_t)g.stations;
    d->slabs = (size_t)g.slabs_analysed;
    d->ds = g.station_spacing_m;
    int rc = make_plan(d, g.station_spacing_m);
    if (!rc) rc = pd_damage_plan_info(d->plan, &d->info);
    if (!rc) {
        d->P = d->info.n_points;
        d->ntypes = s->nvehicles;
        if (threads <= 0) threads = pd_context_get_threads(ctx);
#ifdef _OPENMP
        if (threads <= 0) threads = omp_get_max_threads();
#endif
        d->threads = threads > 0 ? threads : 1;
    }
    for (int v = 0; v < d->ntypes && !rc; v++) {
        type_acc *t = &d->t[v];
        pd_fleet_type_info ti;
        rc = pd_fleet_type(f, v, &ti);
        if (rc) break;
        t->naxles = ti.naxles;
        for (int a = 0; a < ti.naxles; a++) t->offset_m[a] = pd_vehicle_axle_position_m(ti.vehicle, (size_t)a);
        rc = pd_damage_accum_create(d->plan, &t->acc);
        if (!rc) {
            t->hist[0] = pd_calloc(ctx, PD_FLEET_DAMAGE_BINS, sizeof(long));
            t->hist[1] = pd_calloc(ctx, PD_FLEET_DAMAGE_BINS, sizeof(long));
            if (!t->hist[0] || !t->hist[1]) rc = PD_ERR_NOMEM;
        }
    }
    if (!rc) {
        d->ws = pd_calloc(ctx, (size_t)d->threads, sizeof *d->ws);
        d->warm = pd_calloc(ctx, (size_t)d->threads * PD_STUDY_MAX_VEHICLES, 1);
        if (!d->ws || !d->warm) rc = PD_ERR_NOMEM;
        for (int k = 0; k < d->threads && !rc; k++) rc = pd_damage_workspace_create(d->plan, &d->ws[k]);
    }
    if (rc) {
        pd_fleet_damage_destroy(d);
        return rc;
    }
    d->cost.seconds_plan = now_s() - t0;
    d->cost.threads = d->threads;
    *out = d;
    return PD_OK;
}

void pd_fleet_damage_reset(pd_fleet_damage *d)
{
    if (!d) return;
    for (int v = 0; v < d->ntypes; v++) {
        type_acc *t = &d->t[v];
        pd_damage_accum_reset(t->acc);
        memset(t->hist[0], 0, PD_FLEET_DAMAGE_BINS * sizeof(long));
        memset(t->hist[1], 0, PD_FLEET_DAMAGE_BINS * sizeof(long));
        t->excluded = 0;
    }
    d->sample.have = 0;
    d->sample.type = 0;
    d->sample.index = 0;
    d->sample.dpp = 0.0;
    d->nrows = 0;
    d->cost.histories = 0.0;
    d->cost.flops = 0.0;
    d->cost.seconds = 0.0;
}

const pd_damage_plan *pd_fleet_damage_plan(const pd_fleet_damage *d) { return d ? d->plan : NULL; }
pd_context *pd_fleet_damage_context(const pd_fleet_damage *d) { return d ? d->ctx : NULL; }
const pd_study *pd_fleet_damage_study(const pd_fleet_damage *d) { return d ? d->s : NULL; }

/* histogram bin of a damage value */
static int dmg_bin(double x)
{
    if (!(x > 0.0)) return 0;
    double l = log10(x);
    if (l < PD_FLEET_DAMAGE_DECADE_LO) return 1;
    long b = (long)floor((l - PD_FLEET_DAMAGE_DECADE_LO) * PD_FLEET_DAMAGE_BINS_PER_DECADE);
    if (b > PD_FLEET_DAMAGE_BINS - 3) b = PD_FLEET_DAMAGE_BINS - 3;
    return 2 + (int)b;
}

double pd_fleet_damage_bin_edge(int b)
{
    if (b <= 0) return 0.0;
    if (b == 1) return 0.0;
    return pow(10.0, PD_FLEET_DAMAGE_DECADE_LO + (double)(b - 2) / PD_FLEET_DAMAGE_BINS_PER_DECADE);
}

/* One chunk of a group: histories [j0, j1) of type `type`, on workspace `worker`. */
static void fill_batch(const pd_fleet_damage *d, int type, pd_damage_batch *b)
{
    const type_acc *t = &d->t[type];
    memset(b, 0, sizeof *b);
    b->naxles = (size_t)t->naxles;
    b->axle_offset_m = t->offset_m;
    b->station_spacing_m = d->ds;
    b->stations = d->stations;
    b->slabs = d->slabs;
}

static int run_chunk(pd_fleet_damage *d, int type, size_t j0, size_t j1, int worker)
{
    type_acc *t = &d->t[type];
    pd_damage_batch b;
    fill_batch(d, type, &b);
    b.n = j1 - j0;
    b.forces_n = d->fptr + j0;
    b.static_n = d->static_n + d->goff[type] * PD_MAX_AXLES + (j0 - d->goff[type]) * (size_t)t->naxles;
    b.wander_m = d->wander + j0;
    return pd_damage_execute(d->plan, d->ws[worker], &b, d->gres + j0, d->gpoint + j0 * d->P, d->gpoint_s + j0 * d->P,
                             NULL);
}

/* Every group of the batch, in pieces (type, j0, j1) run by the worker threads together (one
 * parallel loop over the pieces of all types: a batch of few histories per type still keeps every
 * thread busy). Pieces: at most DMG_CHUNK histories, fewer when the batch has fewer than 2 pieces
 * per thread, each group cut into pieces of nearly equal size. */
static int run_groups(pd_fleet_damage *d)
{
    size_t total = 0, npc = 0;
    for (int v = 0; v < d->ntypes; v++) total += d->gm[v];
    if (!total) return PD_OK;
    size_t want = 2 * (size_t)d->threads, c = (total + want - 1) / want;
    if (c > DMG_CHUNK) c = DMG_CHUNK;
    if (c < DMG_CHUNK_MIN) c = DMG_CHUNK_MIN;
    for (int v = 0; v < d->ntypes; v++) {
        size_t m = d->gm[v];
        if (!m) continue;
        size_t pieces = (m + c - 1) / c;
        for (size_t q = 0; q < pieces; q++) {
            d->chunk[3 * npc] = (size_t)v;
            d->chunk[3 * npc + 1] = d->goff[v] + q * m / pieces;
            d->chunk[3 * npc + 2] = d->goff[v] + (q + 1) * m / pieces;
            npc++;
        }
    }
    int threads = d->threads;
    if ((size_t)threads > npc) threads = (int)npc;
    if (threads <= 1) {
        for (size_t k = 0; k < npc; k++) {
            int rc = run_chunk(d, (int)d->chunk[3 * k], d->chunk[3 * k + 1], d->chunk[3 * k + 2], 0);
            if (rc) return rc;
        }
        return PD_OK;
    }
    /* A workspace allocates on its first use with a vehicle type (pd_damage_execute); that first
     * use runs here, on this thread, with the group's first history (its row is recomputed,
     * bitwise the same, by the parallel pass). */
    for (int v = 0; v < d->ntypes; v++) {
        if (!d->gm[v]) continue;
        for (int w = 0; w < threads; w++) {
            unsigned char *warm = &d->warm[(size_t)v * (size_t)d->threads + (size_t)w];
            if (*warm) continue;
            int rc = run_chunk(d, v, d->goff[v], d->goff[v] + 1, w);
            if (rc) return rc;
            *warm = 1;
        }
    }
    long bad = -1;
    /* one BLAS thread per worker: the workers are the parallelism (as pd_fleet_run does) */
    int blas_threads = openblas_get_num_threads();
    if (blas_threads > 1) openblas_set_num_threads(1);
#pragma omp parallel num_threads(threads)
    {
#ifdef _OPENMP
        int w = omp_get_thread_num();
#else
        int w = 0;
#endif
#pragma omp for schedule(dynamic, 1)
        for (size_t k = 0; k < npc; k++) {
            if (run_chunk(d, (int)d->chunk[3 * k], d->chunk[3 * k + 1], d->chunk[3 * k + 2], w)) {
#pragma omp critical(pd_fleet_damage_fail)
                if (bad < 0 || (long)k < bad) bad = (long)k;
            }
        }
    }
    if (blas_threads > 1) openblas_set_num_threads(blas_threads);
    if (bad >= 0) {
        /* rerun the lowest failing piece alone: its status and message, written by one thread */
        size_t k = (size_t)bad;
        int rc = run_chunk(d, (int)d->chunk[3 * k], d->chunk[3 * k + 1], d->chunk[3 * k + 2], 0);
        return rc ? rc : pd_error(d->ctx, PD_ERR_BACKEND, "damage stage: piece %ld failed in a worker thread", bad);
    }
    return PD_OK;
}

/* The group's members in ascending wander offset (stable: equal offsets keep the batch order).
 * pd_damage_execute superposes the histories of one wander bracket together, building the
 * influence rows G once per step for all of them; sorted, a chunk of DMG_CHUNK histories falls in
 * one or two brackets instead of spreading over all of them (7 offsets: ~5 histories per bracket
 * and call), so G is built once for 2-3 times more rows. Nothing else depends on the order: a
 * history's results do not depend on the other histories of its call, the accumulators' sums are
 * exact, the histogram counts and the sample's total order neither. */
static void sort_by_wander(pd_fleet_damage *d, int type)
{
    const size_t na = (size_t)d->t[type].naxles, m = d->gm[type], o = d->goff[type];
    double *wander = d->wander + o, *static_n = d->static_n + o * PD_MAX_AXLES;
    uint32_t *pos = d->pos + o;
    const double **fptr = d->fptr + o;
    for (size_t j = 1; j < m; j++) {
        double wj = wander[j];
        if (!(wj < wander[j - 1])) continue;
        uint32_t pj = pos[j];
        const double *fj = fptr[j];
        double sj[PD_MAX_AXLES];
        memcpy(sj, static_n + j * na, na * sizeof *sj);
        size_t q = j;
        while (q > 0 && wj < wander[q - 1]) {
            wander[q] = wander[q - 1];
            pos[q] = pos[q - 1];
            fptr[q] = fptr[q - 1];
            memcpy(static_n + q * na, static_n + (q - 1) * na, na * sizeof *sj);
            q--;
        }
        wander[q] = wj;
        pos[q] = pj;
        fptr[q] = fj;
        memcpy(static_n + q * na, sj, na * sizeof *sj);
    }
}

static int keep_sample(pd_fleet_damage *d, int type, const pd_realization_result *r, const pd_realization *par,
                       const pd_damage_result *g)
{
    size_t nf = d->slabs * (size_t)r->naxles * d->stations;
    if (nf > d->sample.nforces) {
        double *q = pd_realloc(d->ctx, d->sample.forces, nf * sizeof *q);
        if (!q) return PD_ERR_NOMEM;
        d->sample.forces = q;
        d->sample.nforces = nf;
    }
    memcpy(d->sample.forces, r->forces_n, nf * sizeof(double));
    for (int a = 0; a < r->naxles; a++) d->sample.static_n[a] = r->static_n[a];
    d->sample.have = 1;
    d->sample.type = type;
    d->sample.index = r->index;
    d->sample.dpp = g->dynamic.damage_per_pass;
    d->sample.crit = g->dynamic.critical_point;
    d->sample.wander = par->value[PD_PARAM_WANDER];
    return PD_OK;
}

pd_status pd_fleet_damage_add(pd_fleet_damage *d, const pd_realization_result *res, const pd_realization *par, size_t n)
{
    if (!d || (n && (!res || !par))) return pd_error(d ? d->ctx : NULL, PD_ERR_INVALID, "pd_fleet_damage_add: NULL argument");
    double t0 = now_s();
    int rc = grow(d, n);
    if (rc) return rc;
    const size_t P = d->P, R = PD_DAMAGE_REGIONS;
    d->nrows = n;
    /* NaN rows; converged rows are overwritten below */
    for (size_t p = 0; p < n; p++) {
        d->r_dpp[p] = d->r_dpp_s[p] = d->r_total[p] = d->r_peak[p] = NAN;
        d->r_crit[p] = -1;
        for (size_t k = 0; k < P; k++) d->r_point[p * P + k] = d->r_point_s[p * P + k] = NAN;
        for (size_t k = 0; k < R; k++) d->r_region[p * R + k] = d->r_region_s[p * R + k] = NAN;
    }
    /* each type's converged members, the groups one after the other, sorted by wander offset */
    size_t off = 0;
    for (int v = 0; v < d->ntypes; v++) {
        type_acc *t = &d->t[v];
        size_t m = 0;
        d->goff[v] = off;
        for (size_t p = 0; p < n; p++) {
            const pd_realization_result *r = &res[p];
            if (r->vehicle != v) continue;
            if (r->diverged) {
                t->excluded++;
                continue;
            }
            if (!r->forces_n || r->naxles != t->naxles)
                return pd_error(d->ctx, PD_ERR_INVALID, "realization %u: no station forces / %d axles (type has %d)",
                                r->index, r->naxles, t->naxles);
            size_t q = off + m;
            d->pos[q] = (uint32_t)p;
            d->fptr[q] = r->forces_n;
            for (int a = 0; a < t->naxles; a++)
                d->static_n[off * PD_MAX_AXLES + m * (size_t)t->naxles + (size_t)a] = r->static_n[a];
            d->wander[q] = par[p].value[PD_PARAM_WANDER];
            m++;
        }
        d->gm[v] = m;
        off += m;
        if (m) sort_by_wander(d, v);
    }
    rc = run_groups(d);
    if (rc) return rc;
    for (int v = 0; v < d->ntypes; v++) {
        type_acc *t = &d->t[v];
        size_t m = d->gm[v], o = d->goff[v];
        if (m == 0) continue;
        /* rows (batch order) and accumulation in group order (exact sums: any order gives the same bits), on this thread */
        for (size_t j = o; j < o + m; j++) {
            size_t p = d->pos[j];
            const pd_damage_result *g = &d->gres[j];
            d->r_dpp[p] = g->dynamic.damage_per_pass;
            d->r_dpp_s[p] = g->static_load.damage_per_pass;
            d->r_total[p] = g->dynamic.damage_total;
            d->r_peak[p] = g->dynamic.peak_stress_pa;
            d->r_crit[p] = g->dynamic.critical_point;
            memcpy(d->r_point + p * P, d->gpoint + j * P, P * sizeof(double));
            memcpy(d->r_point_s + p * P, d->gpoint_s + j * P, P * sizeof(double));
            memcpy(d->r_region + p * R, g->dynamic.region, R * sizeof(double));
            memcpy(d->r_region_s + p * R, g->static_load.region, R * sizeof(double));
            rc = pd_damage_accum_add(t->acc, d->gpoint + j * P, d->gpoint_s + j * P, g);
            if (rc) return rc;
            t->hist[0][dmg_bin(g->dynamic.damage_per_pass)]++;
            t->hist[1][dmg_bin(g->static_load.damage_per_pass)]++;
            /* a total order (damage, then lower index): independent of the batches and the type order */
            double dv = g->dynamic.damage_per_pass;
            if (!d->sample.have || dv > d->sample.dpp || (dv == d->sample.dpp && res[p].index < d->sample.index)) {
                rc = keep_sample(d, v, &res[p], &par[p], g);
                if (rc) return rc;
            }
        }
        d->cost.histories += (double)m;
        pd_damage_batch fb;
        fill_batch(d, v, &fb);
        /* with forces: the flop count covers the dynamic slab passes too (NULL forces = static
         * row only, which undercounted the stage 5x in `pavedyn bench`) */
        fb.forces_n = d->fptr + o;
        d->cost.flops += (double)m * pd_damage_flops_per_history(d->plan, &fb);
    }
    d->cost.seconds += now_s() - t0;
    return PD_OK;
}

void pd_fleet_damage_last_rows(const pd_fleet_damage *d, pd_fleet_damage_rows *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    if (!d) return;
    o->n = d->nrows;
    o->n_points = d->P;
    o->damage_per_pass = d->r_dpp;
    o->damage_per_pass_static = d->r_dpp_s;
    o->damage_total = d->r_total;
    o->point = d->r_point;
    o->point_static = d->r_point_s;
    o->region = d->r_region;
    o->region_static = d->r_region_s;
    o->peak_stress_pa = d->r_peak;
    o->critical_point = d->r_crit;
}

void pd_fleet_damage_cost_of(const pd_fleet_damage *d, pd_fleet_damage_cost *out)
{
    if (!out) return;
    memset(out, 0, sizeof *out);
    if (d) *out = d->cost;
}

/* ---------------------------------------------------------------- statistics */

const long *pd_fleet_damage_hist(const pd_fleet_damage *d, int type, int which)
{
    if (!d || type < 0 || type >= d->ntypes || which < 0 || which > 1) return NULL;
    return d->t[type].hist[which];
}

/* Weights of the fleet mix: the study's shares over the types with histories, renormalized. */
static int mix_weights(const pd_fleet_damage *d, double *w)
{
    double tot = 0.0;
    for (int v = 0; v < d->ntypes; v++) {
        w[v] = pd_damage_accum_count(d->t[v].acc) > 0 ? d->s->vehicle[v].share : 0.0;
        tot += w[v];
    }
    if (!(tot > 0.0)) return 0;
    for (int v = 0; v < d->ntypes; v++) w[v] /= tot;
    return 1;
}

/* Mixture CDF at bin b's upper edge: sum_v w_v F_v. */
double pd_fleet_damage_quantile(const pd_fleet_damage *d, int type, int which, double q)
{
    if (!d || type < -1 || type >= d->ntypes || which < 0 || which > 1 || !(q >= 0.0 && q <= 1.0)) return NAN;
    double w[PD_STUDY_MAX_VEHICLES] = { 0 };
    if (type >= 0) {
        if (pd_damage_accum_count(d->t[type].acc) <= 0) return NAN;
        w[type] = 1.0;
    } else if (!mix_weights(d, w)) {
        return NAN;
    }
    double inv_n[PD_STUDY_MAX_VEHICLES];
    for (int v = 0; v < d->ntypes; v++) {
        long c = pd_damage_accum_count(d->t[v].acc);
        inv_n[v] = c > 0 ? 1.0 / (double)c : 0.0;
    }
    /* probability mass of each bin summed over the types, in bin order */
    double F = 0.0;
    for (int b = 0; b < PD_FLEET_DAMAGE_BINS; b++) {
        double mass = 0.0;
        for (int v = 0; v < d->ntypes; v++)
            if (w[v] > 0.0) mass += w[v] * (double)d->t[v].hist[which][b] * inv_n[v];
        if (mass <= 0.0) continue;
        if (F + mass >= q * (1.0 - 1e-12)) {
            if (b <= 1) return b == 0 ? 0.0 : pow(10.0, PD_FLEET_DAMAGE_DECADE_LO); /* zero / underflow bin */
            double frac = fmin(1.0, fmax(0.0, (q - F) / mass));
            double l0 = PD_FLEET_DAMAGE_DECADE_LO + (double)(b - 2) / PD_FLEET_DAMAGE_BINS_PER_DECADE;
            return pow(10.0, l0 + frac / PD_FLEET_DAMAGE_BINS_PER_DECADE); /* log-linear inside the bin */
        }
        F += mass;
    }
    return pow(10.0, PD_FLEET_DAMAGE_DECADE_HI);
}

pd_status pd_fleet_damage_map(const pd_fleet_damage *d, int type, int which, double *out)
{
    if (!d || !out || type < -1 || type >= d->ntypes || which < 0 || which > 1)
        return pd_error(d ? d->ctx : NULL, PD_ERR_INVALID, "pd_fleet_damage_map: bad argument");
    if (type >= 0) return pd_damage_accum_point_mean(d->t[type].acc, which, out);
    double w[PD_STUDY_MAX_VEHICLES];
    for (size_t k = 0; k < d->P; k++) out[k] = 0.0;
    if (!mix_weights(d, w)) {
        for (size_t k = 0; k < d->P; k++) out[k] = NAN;
        return PD_OK;
    }
    double *tmp = pd_malloc(d->ctx, d->P * sizeof *tmp);
    if (!tmp) return PD_ERR_NOMEM;
    int rc = PD_OK;
    for (int v = 0; v < d->ntypes && !rc; v++) {
        if (!(w[v] > 0.0)) continue;
        rc = pd_damage_accum_point_mean(d->t[v].acc, which, tmp);
        for (size_t k = 0; !rc && k < d->P; k++) out[k] += w[v] * tmp[k];
    }
    pd_free(d->ctx, tmp);
    return rc;
}

static void critical_of(const pd_fleet_damage *d, const double *map, pd_fleet_damage_stats *o)
{
    o->critical_point = -1;
    o->critical_x_m = o->critical_y_m = o->critical_damage = NAN;
    double best = 0.0;
    for (size_t k = 0; k < d->P; k++)
        if (map[k] > best) {
            best = map[k];
            o->critical_point = (long)k;
        }
    if (o->critical_point >= 0) {
        o->critical_damage = best;
        o->critical_x_m = d->info.point_x_m[o->critical_point] - d->info.slab_x0_m;
        o->critical_y_m = d->info.point_y_m[o->critical_point];
    }
}

pd_status pd_fleet_damage_stats_of(const pd_fleet_damage *d, int type, pd_fleet_damage_stats *o)
{
    if (!d || !o || type < -1 || type >= d->ntypes)
        return pd_error(d ? d->ctx : NULL, PD_ERR_INVALID, "pd_fleet_damage_stats_of: bad argument");
    memset(o, 0, sizeof *o);
    double std = d->info.standard_damage_per_pass;
    double *map = pd_malloc(d->ctx, (d->P ? d->P : 1) * sizeof *map);
    if (!map) return PD_ERR_NOMEM;
    int rc = PD_OK;
    if (type >= 0) {
        const type_acc *t = &d->t[type];
        o->count = pd_damage_accum_count(t->acc);
        o->excluded = t->excluded;
        rc = pd_damage_accum_pass_stats(t->acc, 0, &o->mean, &o->sd);
        if (!rc) rc = pd_damage_accum_pass_stats(t->acc, 1, &o->static_mean, &o->static_sd);
        if (!rc) rc = pd_damage_accum_region_mean(t->acc, 0, o->region);
        if (!rc) rc = pd_damage_accum_region_mean(t->acc, 1, o->region_static);
        double sn = o->count > 0 ? sqrt((double)o->count) : NAN;
        o->se = o->sd / sn;
        o->static_se = o->static_sd / sn;
    } else {
        double w[PD_STUDY_MAX_VEHICLES];
        int any = mix_weights(d, w);
        double var = 0.0, var_s = 0.0;
        for (int v = 0; v < d->ntypes && !rc; v++) {
            o->excluded += d->t[v].excluded;
            long c = pd_damage_accum_count(d->t[v].acc);
            o->count += c;
            if (!(w[v] > 0.0)) continue;
            pd_fleet_damage_stats tv;
            rc = pd_fleet_damage_stats_of(d, v, &tv);
            if (rc) break;
            o->mean += w[v] * tv.mean;
            o->static_mean += w[v] * tv.static_mean;
            /* a type with one history has no sd: it adds no variance term (se then underestimates) */
            if (isfinite(tv.sd)) var += w[v] * w[v] * tv.sd * tv.sd / (double)c;
            if (isfinite(tv.static_sd)) var_s += w[v] * w[v] * tv.static_sd * tv.static_sd / (double)c;
            for (int k = 0; k < PD_DAMAGE_REGIONS; k++) {
                o->region[k] += w[v] * tv.region[k];
                o->region_static[k] += w[v] * tv.region_static[k];
            }
        }
        if (!any) {
            o->mean = o->static_mean = NAN;
            for (int k = 0; k < PD_DAMAGE_REGIONS; k++) o->region[k] = o->region_static[k] = NAN;
        }
        o->se = any ? sqrt(var) : NAN;
        o->static_se = any ? sqrt(var_s) : NAN;
        /* sd of the mixture: E[X^2] - E[X]^2 over the types (population form) */
        o->sd = o->static_sd = NAN;
        if (any) {
            double m2 = 0.0, m2s = 0.0;
            for (int v = 0; v < d->ntypes && !rc; v++) {
                if (!(w[v] > 0.0)) continue;
                pd_fleet_damage_stats tv;
                rc = pd_fleet_damage_stats_of(d, v, &tv);
                double sdv = isfinite(tv.sd) ? tv.sd : 0.0, sds = isfinite(tv.static_sd) ? tv.static_sd : 0.0;
                m2 += w[v] * (sdv * sdv + tv.mean * tv.mean);
                m2s += w[v] * (sds * sds + tv.static_mean * tv.static_mean);
            }
            o->sd = sqrt(fmax(0.0, m2 - o->mean * o->mean));
            o->static_sd = sqrt(fmax(0.0, m2s - o->static_mean * o->static_mean));
        }
    }
    if (!rc) {
        o->q05 = pd_fleet_damage_quantile(d, type, 0, 0.05);
        o->q50 = pd_fleet_damage_quantile(d, type, 0, 0.50);
        o->q95 = pd_fleet_damage_quantile(d, type, 0, 0.95);
        o->static_q50 = pd_fleet_damage_quantile(d, type, 1, 0.50);
        o->dynamic_to_static = o->static_mean > 0.0 ? o->mean / o->static_mean : NAN;
        o->equivalency_factor = std > 0.0 ? o->mean / std : NAN;
        o->equivalency_factor_static = std > 0.0 ? o->static_mean / std : NAN;
        rc = pd_fleet_damage_map(d, type, 0, map);
    }
    if (!rc) critical_of(d, map, o);
    pd_free(d->ctx, map);
    return rc;
}

/* ---------------------------------------------------------------- the sample history */

pd_status pd_fleet_damage_sample_history(const pd_fleet_damage *d, pd_fleet_damage_history *out)
{
    if (!d || !out) return PD_ERR_INVALID;
    memset(out, 0, sizeof *out);
    if (!d->sample.have) return PD_OK;
    const size_t P = d->P;
    pd_damage_batch b;
    fill_batch(d, d->sample.type, &b);
    const double *fp = d->sample.forces;
    double w = d->sample.wander;
    b.n = 1;
    b.forces_n = &fp;
    b.static_n = d->sample.static_n;
    b.wander_m = &w;
    size_t K = pd_damage_history_steps(d->plan, &b);
    if (K == 0) return pd_error(d->ctx, PD_ERR_INVALID, "sample history: no steps");
    long point = d->sample.crit >= 0 ? d->sample.crit : 0;
    double *x = pd_malloc(d->ctx, K * sizeof *x), *pb = pd_malloc(d->ctx, K * P * sizeof *pb);
    double *pt = pd_malloc(d->ctx, K * P * sizeof *pt);
    out->position_m = pd_malloc(d->ctx, K * sizeof(double));
    out->bottom_pa = pd_malloc(d->ctx, K * sizeof(double));
    out->top_pa = pd_malloc(d->ctx, K * sizeof(double));
    int rc = x && pb && pt && out->position_m && out->bottom_pa && out->top_pa ? PD_OK : PD_ERR_NOMEM;
    /* the slab pass with the largest stress at the critical point */
    long npass = (long)(d->slabs - d->info.model_slabs) + 1;
    double best = -HUGE_VAL;
    for (long ps = 0; !rc && ps < npass; ps++) {
        rc = pd_damage_history(d->plan, d->ws[0], &b, 0, ps, x, NULL, pb, pt, NULL);
        double m = -HUGE_VAL;
        for (size_t k = 0; !rc && k < K; k++) m = fmax(m, fmax(pb[k * P + (size_t)point], pt[k * P + (size_t)point]));
        if (!rc && m > best) {
            best = m;
            out->pass = ps;
            for (size_t k = 0; k < K; k++) {
                out->position_m[k] = x[k];
                out->bottom_pa[k] = pb[k * P + (size_t)point];
                out->top_pa[k] = pt[k * P + (size_t)point];
            }
        }
    }
    pd_free(d->ctx, x);
    pd_free(d->ctx, pb);
    pd_free(d->ctx, pt);
    if (rc) {
        pd_fleet_damage_history_clear(d, out);
        return rc;
    }
    out->n = K;
    out->index = d->sample.index;
    out->type = d->sample.type;
    out->point = point;
    out->damage_per_pass = d->sample.dpp;
    out->wander_m = w;
    return PD_OK;
}

void pd_fleet_damage_history_clear(const pd_fleet_damage *d, pd_fleet_damage_history *h)
{
    if (!d || !h) return;
    pd_free(d->ctx, h->position_m);
    pd_free(d->ctx, h->bottom_pa);
    pd_free(d->ctx, h->top_pa);
    memset(h, 0, sizeof *h);
}

/* ---------------------------------------------------------------- exact state (partial results) */

#define DMG_TAG 0x50444d4753540001ULL /* "PDMGST" v1 */

pd_status pd_fleet_damage_pack(const pd_fleet_damage *d, pd_bytes *b)
{
    if (!d || !b) return PD_ERR_INVALID;
    pd_bytes_u64(b, DMG_TAG);
    pd_bytes_u64(b, (uint64_t)d->ntypes);
    pd_bytes_u64(b, (uint64_t)d->P);
    for (int v = 0; v < d->ntypes; v++) {
        const type_acc *t = &d->t[v];
        pd_bytes_i64(b, t->excluded);
        pd_bytes_i64(b, pd_damage_accum_count(t->acc));
        size_t ns = pd_damage_accum_nsums(t->acc);
        pd_bytes_u64(b, ns);
        for (size_t k = 0; k < ns; k++) {
            pd_xsum x;
            pd_damage_accum_sum_state(t->acc, k, &x);
            pd_bytes_xsum(b, &x);
        }
        pd_bytes_hist(b, t->hist[0], PD_FLEET_DAMAGE_BINS);
        pd_bytes_hist(b, t->hist[1], PD_FLEET_DAMAGE_BINS);
    }
    /* the sample of the figures and its station forces */
    pd_bytes_i64(b, d->sample.have);
    if (d->sample.have) {
        pd_bytes_i64(b, d->sample.type);
        pd_bytes_u64(b, d->sample.index);
        pd_bytes_f64(b, d->sample.dpp);
        pd_bytes_f64(b, d->sample.wander);
        pd_bytes_i64(b, d->sample.crit);
        for (int a = 0; a < PD_MAX_AXLES; a++) pd_bytes_f64(b, d->sample.static_n[a]);
        size_t nf = d->slabs * (size_t)d->t[d->sample.type].naxles * d->stations;
        pd_bytes_u64(b, nf);
        pd_bytes_put(b, d->sample.forces, nf * sizeof(double));
    }
    pd_bytes_f64(b, d->cost.histories);
    pd_bytes_f64(b, d->cost.flops);
    pd_bytes_f64(b, d->cost.seconds);
    return b->bad ? PD_ERR_NOMEM : PD_OK;
}

pd_status pd_fleet_damage_merge_packed(pd_fleet_damage *d, pd_reader *r)
{
    if (!d || !r) return PD_ERR_INVALID;
    if (pd_reader_u64(r) != DMG_TAG || pd_reader_u64(r) != (uint64_t)d->ntypes || pd_reader_u64(r) != (uint64_t)d->P ||
        r->bad)
        return pd_error(d->ctx, PD_ERR_INVALID, "partial results: damage accumulators of another plan");
    pd_xsum *xs = NULL;
    int rc = PD_OK;
    for (int v = 0; v < d->ntypes && !rc && !r->bad; v++) {
        type_acc *t = &d->t[v];
        t->excluded += (long)pd_reader_i64(r);
        long count = (long)pd_reader_i64(r);
        size_t ns = (size_t)pd_reader_u64(r);
        if (r->bad || ns != pd_damage_accum_nsums(t->acc)) {
            rc = pd_error(d->ctx, PD_ERR_INVALID, "partial results: damage accumulator of %zu sums", ns);
            break;
        }
        if (!xs) xs = pd_malloc(d->ctx, (ns ? ns : 1) * sizeof *xs);
        if (!xs) return PD_ERR_NOMEM;
        for (size_t k = 0; k < ns; k++) pd_reader_xsum(r, &xs[k]);
        if (!r->bad) rc = pd_damage_accum_merge_state(t->acc, count, xs, ns);
        pd_reader_hist_add(r, t->hist[0], PD_FLEET_DAMAGE_BINS);
        pd_reader_hist_add(r, t->hist[1], PD_FLEET_DAMAGE_BINS);
    }
    pd_free(d->ctx, xs);
    if (rc) return rc;
    if (pd_reader_i64(r) && !r->bad) {
        int type = (int)pd_reader_i64(r);
        uint32_t index = (uint32_t)pd_reader_u64(r);
        double dpp = pd_reader_f64(r), wander = pd_reader_f64(r);
        long crit = (long)pd_reader_i64(r);
        double sn[PD_MAX_AXLES];
        for (int a = 0; a < PD_MAX_AXLES; a++) sn[a] = pd_reader_f64(r);
        size_t nf = (size_t)pd_reader_u64(r);
        if (r->bad || type < 0 || type >= d->ntypes || nf != d->slabs * (size_t)d->t[type].naxles * d->stations)
            return pd_error(d->ctx, PD_ERR_INVALID, "partial results: corrupt damage sample");
        /* the same total order as pd_fleet_damage_add: larger damage, then lower index */
        if (!d->sample.have || dpp > d->sample.dpp || (dpp == d->sample.dpp && index < d->sample.index)) {
            if (nf > d->sample.nforces) {
                double *q = pd_realloc(d->ctx, d->sample.forces, nf * sizeof *q);
                if (!q) return PD_ERR_NOMEM;
                d->sample.forces = q;
                d->sample.nforces = nf;
            }
            pd_reader_get(r, d->sample.forces, nf * sizeof(double));
            d->sample.have = 1;
            d->sample.type = type;
            d->sample.index = index;
            d->sample.dpp = dpp;
            d->sample.wander = wander;
            d->sample.crit = crit;
            memcpy(d->sample.static_n, sn, sizeof sn);
        } else {
            r->off += nf * sizeof(double) <= r->n - r->off ? nf * sizeof(double) : (r->bad = 1, 0);
        }
    }
    d->cost.histories += pd_reader_f64(r);
    d->cost.flops += pd_reader_f64(r);
    d->cost.seconds += pd_reader_f64(r);
    return r->bad ? pd_error(d->ctx, PD_ERR_INVALID, "partial results: truncated damage accumulators") : PD_OK;
}
