/* pavedyn — influence functions for moving loads (slab module; thesis sec. 4.3).
 *
 * Plan (once per mesh, response set and station set): the response r (a
 * deflection or a bottom stress component at a node) to a unit force at load
 * station l is  I[l][r] = g_r^T K^-1 f_l  with f_l the consistent load vector
 * of the footprint (4.7c) and g_r the recovery row of the response. Two
 * equivalent evaluations:
 *   DIRECT  — U = K^-1 F, one right-hand side per station, I = G U;
 *   ADJOINT — Z = K^-1 G^T, one right-hand side per response (Maxwell-Betti
 *             reciprocity, K symmetric), I = Z^T F.
 * AUTO takes the one with fewer right-hand sides. Both go through CHOLMOD in
 * blocks of many right-hand sides per call. The foundation is the full-contact
 * Winkler model (linear superposition needs a linear model).
 * Execute: the superposition (4.32) for moving wheels, with the influence
 * interpolated linearly between stations (kernels/slab_influence.h).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <cblas.h>
#include <hdf5.h>

#include "pavedyn/io.h"
#include "pavedyn/version.h"
#include "slab_influence.h"
#include "slab_internal.h"

#define RHS_BLOCK 64

struct pd_influence_plan {
    pd_context *ctx;
    size_t n_paths, n_stations, n_nodes, nq, nr;
    unsigned quantities;
    double path_y[PD_INFLUENCE_MAX_PATHS];
    double x0, ds;
    double *station_x;
    long *nodes;
    double *data; /* [n_paths * n_stations][nr] */
    int method;
    size_t n_rhs;
    double t_build, t_solve, t_recover, berr;
    size_t model_nodes;
    pd_slab_load footprint;
};

void pd_influence_spec_from_pavement(const pd_slab_model *m, pd_influence_spec *s)
{
    memset(s, 0, sizeof *s);
    if (!m) return;
    const pd_influence_defaults *d = &m->pav.influence;
    s->n_paths = 2;
    s->path_y_m[0] = d->path_offset_m;
    s->path_y_m[1] = d->path_offset_m + d->track_width_m;
    s->station_start_m = 0.0;
    s->station_spacing_m = d->station_spacing_m;
    s->n_stations = 0;
    if (d->load_radius_m > 0) {
        s->footprint.shape = PD_LOAD_CIRCLE;
        s->footprint.radius_m = d->load_radius_m;
    } else {
        s->footprint.shape = PD_LOAD_RECT;
        s->footprint.length_m = d->load_length_m;
        s->footprint.width_m = d->load_width_m;
    }
    s->quantities = PD_INFL_ALL;
    s->method = d->method;
}

void pd_influence_plan_destroy(pd_influence_plan *p)
{
    if (!p) return;
    pd_context *ctx = p->ctx;
    pd_free(ctx, p->station_x);
    pd_free(ctx, p->nodes);
    pd_free(ctx, p->data);
    pd_free(ctx, p);
}

/* Sparse rows (CSR) of the response operator G. */
typedef struct {
    size_t *ptr;
    long *col;
    double *val;
} csr;

static void csr_free(pd_context *ctx, csr *g)
{
    pd_free(ctx, g->ptr);
    pd_free(ctx, g->col);
    pd_free(ctx, g->val);
}

static int build_responses(pd_slab_model *m, pd_influence_plan *p, csr *g)
{
    pd_context *ctx = m->ctx;
    size_t cap = 0;
    for (size_t k = 0; k < p->n_nodes; k++) cap += (p->quantities & PD_INFL_DEFLECTION ? 1 : 0) + 3 * 48;
    g->ptr = pd_calloc(ctx, p->nr + 1, sizeof *g->ptr);
    g->col = pd_calloc(ctx, cap, sizeof *g->col);
    g->val = pd_calloc(ctx, cap, sizeof *g->val);
    if (!g->ptr || !g->col || !g->val) return PD_ERR_NOMEM;
    size_t nz = 0, r = 0;
    for (size_t k = 0; k < p->n_nodes; k++) {
        long n = p->nodes[k];
        for (int q = 0; q < 4; q++) {
            if (!(p->quantities & (1u << q))) continue;
            g->ptr[r] = nz;
            if (q == 0) {
                g->col[nz] = 3 * n;
                g->val[nz] = 1.0;
                nz++;
            } else {
                nz += pd_slab_stress_operator(m, n, q - 1, g->col + nz, g->val + nz, 48);
            }
            r++;
        }
    }
    g->ptr[r] = nz;
    return PD_OK;
}

static int build_loads(pd_slab_model *m, pd_influence_plan *p, csr *f)
{
    pd_context *ctx = m->ctx;
    size_t nl = p->n_paths * p->n_stations, nd = m->n_dof;
    double *scratch = pd_calloc(ctx, nd, sizeof *scratch);
    f->ptr = pd_calloc(ctx, nl + 1, sizeof *f->ptr);
    size_t cap = 256 * nl + 1;
    f->col = pd_malloc(ctx, cap * sizeof *f->col);
    f->val = pd_malloc(ctx, cap * sizeof *f->val);
    if (!scratch || !f->ptr || !f->col || !f->val) {
        pd_free(ctx, scratch);
        return PD_ERR_NOMEM;
    }
    size_t nz = 0;
    int rc = PD_OK;
    for (size_t l = 0; l < nl && rc == PD_OK; l++) {
        pd_slab_load ld = p->footprint;
        ld.x_m = p->station_x[l % p->n_stations];
        ld.y_m = p->path_y[l / p->n_stations];
        ld.force_n = 1.0;
        f->ptr[l] = nz;
        size_t d0 = 0, d1 = 0; /* the DOFs written: the rest of scratch stayed 0 */
        if (pd_slab_load_vector_span(m, &ld, scratch, &d0, &d1) <= 0.0) {
            rc = pd_error(ctx, PD_ERR_RANGE, "load station at x = %g m, y = %g m is off the pavement", ld.x_m, ld.y_m);
            break;
        }
        for (size_t i = d0; i < d1 && i < nd; i++) {
            if (scratch[i] == 0.0) continue;
            if (!(m->fixed && m->fixed[i])) {
                if (nz == cap) {
                    size_t nc = 2 * cap;
                    long *c2 = pd_realloc(ctx, f->col, nc * sizeof *c2);
                    if (!c2) {
                        rc = PD_ERR_NOMEM;
                        break;
                    }
                    f->col = c2;
                    double *v2 = pd_realloc(ctx, f->val, nc * sizeof *v2);
                    if (!v2) {
                        rc = PD_ERR_NOMEM;
                        break;
                    }
                    f->val = v2;
                    cap = nc;
                }
                f->col[nz] = (long)i;
                f->val[nz] = scratch[i];
                nz++;
            }
            scratch[i] = 0.0;
        }
    }
    f->ptr[nl] = nz;
    pd_free(ctx, scratch);
    return rc;
}

static int solve_direct(pd_slab_model *m, pd_influence_plan *p, const csr *g, const csr *f)
{
    pd_context *ctx = m->ctx;
    size_t nd = m->n_dof, nl = p->n_paths * p->n_stations, nr = p->nr;
    double *b = pd_malloc(ctx, nd * RHS_BLOCK * sizeof *b), *x = pd_malloc(ctx, nd * RHS_BLOCK * sizeof *x);
    if (!b || !x) {
        pd_free(ctx, b);
        pd_free(ctx, x);
        return PD_ERR_NOMEM;
    }
    int rc = PD_OK, nt = pd_slab_threads(ctx);
    for (size_t l0 = 0; l0 < nl && rc == PD_OK; l0 += RHS_BLOCK) {
        if ((rc = pd_check_interrupt(ctx)) != PD_OK) break; /* pd_context_set_interrupt: stop between blocks */
        size_t nc = nl - l0 < RHS_BLOCK ? nl - l0 : RHS_BLOCK;
        memset(b, 0, nd * nc * sizeof *b);
        for (size_t c = 0; c < nc; c++)
            for (size_t q = f->ptr[l0 + c]; q < f->ptr[l0 + c + 1]; q++) b[c * nd + (size_t)f->col[q]] += f->val[q];
        double t0 = pd_slab_now(), berr = 0.0;
        rc = pd_slab_solve_multi(m, b, nc, x, &berr);
        p->t_solve += pd_slab_now() - t0;
        if (berr > p->berr) p->berr = berr;
        if (rc) break;
        t0 = pd_slab_now();
#pragma omp parallel for schedule(static) num_threads(nt)
        for (size_t c = 0; c < nc; c++) {
            const double *u = x + c * nd;
            double *out = p->data + (l0 + c) * nr;
            for (size_t r = 0; r < nr; r++) {
                double s = 0.0;
                for (size_t q = g->ptr[r]; q < g->ptr[r + 1]; q++) s += g->val[q] * u[g->col[q]];
                out[r] = s;
            }
        }
        p->t_recover += pd_slab_now() - t0;
    }
    p->n_rhs = nl;
    pd_free(ctx, b);
    pd_free(ctx, x);
    return rc;
}

/* The right-hand sides of adjoint block r0..r0+nc: the recovery rows of g, dense in b[nd][nc]. */
static void adjoint_rhs(const csr *g, size_t nd, size_t r0, size_t nc, double *b)
{
    memset(b, 0, nd * nc * sizeof *b);
    for (size_t c = 0; c < nc; c++)
        for (size_t q = g->ptr[r0 + c]; q < g->ptr[r0 + c + 1]; q++) b[c * nd + (size_t)g->col[q]] += g->val[q];
}

/* Plan k's columns r0..r0+nc: I[l][r0 + c] = f_l . z_c, from z[nd][nc] (column-major) copied
 * row-major into zt (the nc sums of a load then run side by side over contiguous memory; each
 * sum adds the same products in the same order as a column-by-column loop, no contraction:
 * the same values). nt > 1: OpenMP threads over the loads. */
static void adjoint_recover(pd_influence_plan *const *ps, const csr *fs, size_t n, size_t nd, size_t r0, size_t nc,
                            const double *z, double *zt, int nt)
{
    for (size_t i = 0; i < nd; i++)
        for (size_t c = 0; c < nc; c++) zt[i * nc + c] = z[c * nd + i];
    for (size_t k = 0; k < n; k++) {
        pd_influence_plan *p = ps[k];
        const csr *f = &fs[k];
        size_t nl = p->n_paths * p->n_stations, nr = p->nr;
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
        for (size_t l = 0; l < nl; l++) {
            double acc[RHS_BLOCK];
            for (size_t c = 0; c < nc; c++) acc[c] = 0.0;
            for (size_t q = f->ptr[l]; q < f->ptr[l + 1]; q++) {
                const double v = f->val[q], *row = zt + (size_t)f->col[q] * nc;
                for (size_t c = 0; c < nc; c++) acc[c] += v * row[c];
            }
            double *out = p->data + l * nr + r0;
            for (size_t c = 0; c < nc; c++) out[c] = acc[c];
        }
    }
}

/* The blocks of the adjoint solve side by side, one block per OpenMP thread at a time, each thread
 * with its own CHOLMOD common on the one factor (pd_slab_solve_core) and recovering its own block:
 * the same blocks, solves and sums as the serial loop, so the same values bit for bit. Only when
 * OpenBLAS runs one thread (CHOLMOD's supernodal BLAS would otherwise start its own threads from
 * every block: oversubscription, and the BLAS partition is the thread count's). */
static int solve_adjoint_blocks(pd_slab_model *m, pd_influence_plan *const *ps, const csr *fs, size_t n, const csr *g,
                                int nt, double *t_solve, double *t_recover, double *worst)
{
    pd_context *ctx = m->ctx;
    size_t nd = m->n_dof, nr = ps[0]->nr, nb = (nr + RHS_BLOCK - 1) / RHS_BLOCK, per = nd * RHS_BLOCK;
    double *buf = pd_malloc(ctx, (size_t)nt * 3 * per * sizeof *buf);
    cholmod_common *cc = pd_calloc(ctx, (size_t)nt, sizeof *cc);
    pd_slab_solve_fail *fail = pd_calloc(ctx, (size_t)nt, sizeof *fail);
    double *tb = pd_calloc(ctx, 3 * (size_t)nt, sizeof *tb); /* per thread slot: solve s, recover s, berr */
    int *bad = pd_calloc(ctx, (size_t)nt, sizeof *bad), started = 0, rc = PD_OK;
    if (!buf || !cc || !fail || !tb || !bad) rc = PD_ERR_NOMEM;
    for (; rc == PD_OK && started < nt; started++) {
        if (!cholmod_start(&cc[started])) rc = pd_error(ctx, PD_ERR_CHOLMOD, "cholmod_start failed");
        cc[started].print = 0; /* the library never prints */
        cc[started].error_handler = NULL;
    }
    for (size_t k0 = 0; k0 < nb && rc == PD_OK; k0 += (size_t)nt) {
        if ((rc = pd_check_interrupt(ctx)) != PD_OK) break; /* pd_context_set_interrupt: stop between rounds */
        size_t k1 = k0 + (size_t)nt < nb ? k0 + (size_t)nt : nb;
        double t0 = pd_slab_now();
#pragma omp parallel for schedule(static, 1) num_threads(nt)
        for (size_t k = k0; k < k1; k++) {
            size_t i = k - k0, r0 = k * RHS_BLOCK, nc = nr - r0 < RHS_BLOCK ? nr - r0 : RHS_BLOCK;
            double *b = buf + 3 * i * per, *z = b + per, *r = z + per, berr = 0.0;
            double ta = pd_slab_now();
            adjoint_rhs(g, nd, r0, nc, b);
            bad[i] = pd_slab_solve_core(m, &cc[i], b, nc, z, r, &berr, &fail[i]);
            double tc = pd_slab_now();
            if (!bad[i]) adjoint_recover(ps, fs, n, nd, r0, nc, z, b, 1); /* b is free after the solve */
            tb[3 * i] = tc - ta;
            tb[3 * i + 1] = pd_slab_now() - tc;
            tb[3 * i + 2] = berr;
        }
        /* the round's wall time, split by the threads' solve and recovery times */
        double wall = pd_slab_now() - t0, ts = 0.0, tr = 0.0;
        for (size_t i = 0; i < k1 - k0; i++) {
            ts += tb[3 * i];
            tr += tb[3 * i + 1];
            if (tb[3 * i + 2] > *worst) *worst = tb[3 * i + 2];
        }
        *t_solve += ts + tr > 0.0 ? wall * ts / (ts + tr) : 0.0;
        *t_recover += ts + tr > 0.0 ? wall * tr / (ts + tr) : 0.0;
        for (size_t i = 0; i < k1 - k0 && rc == PD_OK; i++)
            if (bad[i]) rc = pd_slab_solve_report(ctx, &fail[i]);
    }
    for (int t = 0; t < started; t++) cholmod_finish(&cc[t]);
    pd_free(ctx, buf);
    pd_free(ctx, cc);
    pd_free(ctx, fail);
    pd_free(ctx, tb);
    pd_free(ctx, bad);
    return rc;
}

/* Adjoint solves Z = K^-1 G^T (one per response, blocks of RHS_BLOCK per CHOLMOD call) shared by
 * n plans with the same response operator g; plan k's values are Z^T F_k. */
static int solve_adjoint(pd_slab_model *m, pd_influence_plan *const *ps, const csr *fs, size_t n, const csr *g)
{
    pd_context *ctx = m->ctx;
    size_t nd = m->n_dof, nr = ps[0]->nr;
    int rc = PD_OK, nt = pd_slab_threads(ctx);
    double t_solve = 0.0, t_recover = 0.0, worst = 0.0;
    if (nt > 1 && nr > RHS_BLOCK && openblas_get_num_threads() == 1) {
        if (!m->factor_valid) return pd_error(ctx, PD_ERR_INVALID, "internal: solve without a valid factorization");
        if (nt > (int)((nr + RHS_BLOCK - 1) / RHS_BLOCK)) nt = (int)((nr + RHS_BLOCK - 1) / RHS_BLOCK);
        rc = solve_adjoint_blocks(m, ps, fs, n, g, nt, &t_solve, &t_recover, &worst);
    } else {
        double *b = pd_malloc(ctx, nd * RHS_BLOCK * sizeof *b), *z = pd_malloc(ctx, nd * RHS_BLOCK * sizeof *z);
        if (!b || !z) rc = PD_ERR_NOMEM;
        for (size_t r0 = 0; r0 < nr && rc == PD_OK; r0 += RHS_BLOCK) {
            if ((rc = pd_check_interrupt(ctx)) != PD_OK) break; /* pd_context_set_interrupt: stop between blocks */
            size_t nc = nr - r0 < RHS_BLOCK ? nr - r0 : RHS_BLOCK;
            adjoint_rhs(g, nd, r0, nc, b);
            double t0 = pd_slab_now(), berr = 0.0;
            rc = pd_slab_solve_multi(m, b, nc, z, &berr);
            t_solve += pd_slab_now() - t0;
            if (berr > worst) worst = berr;
            if (rc) break;
            t0 = pd_slab_now();
            adjoint_recover(ps, fs, n, nd, r0, nc, z, b, nt); /* b is free after the solve */
            t_recover += pd_slab_now() - t0;
        }
        pd_free(ctx, b);
        pd_free(ctx, z);
    }
    for (size_t k = 0; k < n; k++) {
        ps[k]->n_rhs = nr;
        ps[k]->t_solve += t_solve;
        ps[k]->t_recover += t_recover;
        if (worst > ps[k]->berr) ps[k]->berr = worst;
    }
    return rc;
}

/* Checks a spec and allocates its plan with stations and response nodes (no solve yet). */
static int plan_shell(pd_slab_model *m, const pd_influence_spec *spec, pd_influence_plan **out)
{
    pd_context *ctx = m->ctx;
    *out = NULL;
    double lx = m->col_x0[m->n_cols], ly = m->strip_y0[m->n_strips];
    if (spec->n_paths < 1 || spec->n_paths > PD_INFLUENCE_MAX_PATHS)
        return pd_error(ctx, PD_ERR_INVALID, "influence: 1..%d wheel paths (got %zu)", PD_INFLUENCE_MAX_PATHS,
                        spec->n_paths);
    for (size_t k = 0; k < spec->n_paths; k++)
        if (!(spec->path_y_m[k] >= 0.0 && spec->path_y_m[k] <= ly))
            return pd_error(ctx, PD_ERR_RANGE, "influence: wheel path %zu at y = %g m is off the %g m wide pavement",
                            k + 1, spec->path_y_m[k], ly);
    if (!(spec->station_spacing_m > 0.0) || !(spec->station_start_m >= 0.0 && spec->station_start_m <= lx))
        return pd_error(ctx, PD_ERR_RANGE, "influence: stations need spacing > 0 and a start on the pavement [0, %g] m",
                        lx);
    const pd_slab_load *fp = &spec->footprint;
    if (!(fp->shape == PD_LOAD_CIRCLE ? fp->radius_m > 0 : fp->shape == PD_LOAD_RECT && fp->length_m > 0 &&
                                                               fp->width_m > 0))
        return pd_error(ctx, PD_ERR_INVALID, "influence: the unit-load footprint needs a positive size");
    unsigned qm = spec->quantities ? spec->quantities : PD_INFL_ALL;
    if (qm & ~PD_INFL_ALL) return pd_error(ctx, PD_ERR_INVALID, "influence: unknown quantity bits 0x%x", qm);
    if (spec->nodes)
        for (size_t k = 0; k < spec->n_nodes; k++)
            if (spec->nodes[k] < 0 || (size_t)spec->nodes[k] >= m->n_nodes)
                return pd_error(ctx, PD_ERR_RANGE, "influence: response node %ld does not exist (0..%zu)",
                                spec->nodes[k], m->n_nodes - 1);
    if (spec->nodes && spec->n_nodes == 0) return pd_error(ctx, PD_ERR_INVALID, "influence: empty response set");
    if (spec->method < PD_INFLUENCE_AUTO || spec->method > PD_INFLUENCE_ADJOINT)
        return pd_error(ctx, PD_ERR_INVALID, "influence: unknown method %d", spec->method);

    pd_influence_plan *p = pd_calloc(ctx, 1, sizeof *p);
    if (!p) return PD_ERR_NOMEM;
    p->ctx = ctx;
    p->model_nodes = m->n_nodes;
    p->n_paths = spec->n_paths;
    memcpy(p->path_y, spec->path_y_m, sizeof p->path_y);
    p->x0 = spec->station_start_m;
    p->ds = spec->station_spacing_m;
    p->n_stations = spec->n_stations ? spec->n_stations : (size_t)floor((lx - p->x0) / p->ds + 1e-9) + 1;
    p->footprint = *fp;
    p->quantities = qm;
    p->nq = 0;
    for (int q = 0; q < 4; q++)
        if (qm & (1u << q)) p->nq++;
    p->n_nodes = spec->nodes ? spec->n_nodes : m->n_nodes;
    p->nr = p->n_nodes * p->nq;
    size_t nl = p->n_paths * p->n_stations;
    int rc = PD_OK;
    p->station_x = pd_calloc(ctx, p->n_stations, sizeof *p->station_x);
    p->nodes = pd_calloc(ctx, p->n_nodes, sizeof *p->nodes);
    p->data = pd_calloc(ctx, nl * p->nr, sizeof *p->data);
    if (!p->station_x || !p->nodes || !p->data) rc = PD_ERR_NOMEM;
    if (rc) {
        pd_influence_plan_destroy(p);
        return rc;
    }
    for (size_t s = 0; s < p->n_stations; s++) p->station_x[s] = p->x0 + (double)s * p->ds;
    for (size_t k = 0; k < p->n_nodes; k++) p->nodes[k] = spec->nodes ? spec->nodes[k] : (long)k;
    p->t_build = 0.0;
    *out = p;
    return PD_OK;
}

pd_status pd_influence_plan_create(pd_slab_model *m, const pd_influence_spec *spec, pd_influence_plan **out)
{
    if (!m || !spec || !out) return pd_error(m ? m->ctx : NULL, PD_ERR_INVALID, "pd_influence_plan_create: NULL argument");
    pd_context *ctx = m->ctx;
    double t0 = pd_slab_now();
    pd_influence_plan *p = NULL;
    int rc = plan_shell(m, spec, &p);
    if (rc) return rc;
    size_t nl = p->n_paths * p->n_stations;
    csr g = { 0 }, f = { 0 };
    if ((rc = build_responses(m, p, &g)) != PD_OK) goto fail;
    if ((rc = build_loads(m, p, &f)) != PD_OK) goto fail;
    if ((rc = pd_slab_model_factorize(m)) != PD_OK) goto fail;
    p->t_build = pd_slab_now() - t0;
    p->method = spec->method;
    if (p->method == PD_INFLUENCE_AUTO) p->method = p->nr < nl ? PD_INFLUENCE_ADJOINT : PD_INFLUENCE_DIRECT;
    rc = p->method == PD_INFLUENCE_DIRECT ? solve_direct(m, p, &g, &f) : solve_adjoint(m, &p, &f, 1, &g);
    if (rc) goto fail;
    csr_free(ctx, &g);
    csr_free(ctx, &f);
    *out = p;
    return PD_OK;
fail:
    csr_free(ctx, &g);
    csr_free(ctx, &f);
    pd_influence_plan_destroy(p);
    return rc;
}

/* Several plans sharing one response set (the same nodes and quantities; paths, stations and
 * footprints may differ): with the adjoint method the solves Z = K^-1 G^T are done once for all
 * plans (the damage plan's wander offsets, pd_damage_plan_refresh). The values are those of
 * pd_influence_plan_create per spec (same arithmetic per value). Method: the specs' common method;
 * AUTO takes ADJOINT when the responses are fewer than all the plans' load stations together. */
pd_status pd_influence_plan_create_many(pd_slab_model *m, const pd_influence_spec *specs, size_t n, pd_influence_plan **out)
{
    if (!m || !specs || !out || n == 0)
        return pd_error(m ? m->ctx : NULL, PD_ERR_INVALID, "pd_influence_plan_create_many: NULL argument");
    pd_context *ctx = m->ctx;
    for (size_t k = 0; k < n; k++) out[k] = NULL;
    if (n == 1) return pd_influence_plan_create(m, specs, out);
    double t0 = pd_slab_now();
    int rc = PD_OK;
    size_t nl_all = 0;
    csr g = { 0 };
    csr *fs = pd_calloc(ctx, n, sizeof *fs);
    if (!fs) return PD_ERR_NOMEM;
    for (size_t k = 0; k < n && rc == PD_OK; k++) {
        const pd_influence_spec *a = &specs[0], *b = &specs[k];
        unsigned qa = a->quantities ? a->quantities : PD_INFL_ALL, qb = b->quantities ? b->quantities : PD_INFL_ALL;
        int same = qa == qb && b->method == a->method && (a->nodes == NULL) == (b->nodes == NULL) &&
                   (!a->nodes || (a->n_nodes == b->n_nodes && !memcmp(a->nodes, b->nodes, a->n_nodes * sizeof *a->nodes)));
        if (!same) {
            rc = pd_error(ctx, PD_ERR_INVALID, "influence: plans created together need the same response set and method");
            break;
        }
        if ((rc = plan_shell(m, b, &out[k])) != PD_OK) break;
        nl_all += out[k]->n_paths * out[k]->n_stations;
        rc = build_loads(m, out[k], &fs[k]);
    }
    if (rc == PD_OK) rc = build_responses(m, out[0], &g);
    if (rc == PD_OK) rc = pd_slab_model_factorize(m);
    if (rc == PD_OK) {
        int method = specs[0].method;
        if (method == PD_INFLUENCE_AUTO) method = out[0]->nr < nl_all ? PD_INFLUENCE_ADJOINT : PD_INFLUENCE_DIRECT;
        double tb = pd_slab_now() - t0;
        for (size_t k = 0; k < n; k++) {
            out[k]->method = method;
            out[k]->t_build = tb;
        }
        if (method == PD_INFLUENCE_ADJOINT) rc = solve_adjoint(m, out, fs, n, &g);
        else
            for (size_t k = 0; k < n && rc == PD_OK; k++) rc = solve_direct(m, out[k], &g, &fs[k]);
    }
    csr_free(ctx, &g);
    for (size_t k = 0; k < n; k++) csr_free(ctx, &fs[k]);
    pd_free(ctx, fs);
    if (rc)
        for (size_t k = 0; k < n; k++) {
            pd_influence_plan_destroy(out[k]);
            out[k] = NULL;
        }
    return rc;
}

pd_status pd_influence_plan_info(const pd_influence_plan *p, pd_influence_info *info)
{
    if (!p || !info) return PD_ERR_INVALID;
    memset(info, 0, sizeof *info);
    info->n_paths = p->n_paths;
    info->n_stations = p->n_stations;
    info->n_nodes = p->n_nodes;
    info->n_quantities = p->nq;
    info->n_responses = p->nr;
    info->quantities = p->quantities;
    info->path_y_m = p->path_y;
    info->station_x_m = p->station_x;
    info->nodes = p->nodes;
    info->data = p->data;
    info->method = p->method;
    info->n_rhs = p->n_rhs;
    info->time_build_s = p->t_build;
    info->time_solve_s = p->t_solve;
    info->time_recover_s = p->t_recover;
    info->backward_error = p->berr;
    return PD_OK;
}

pd_status pd_influence_execute(const pd_influence_plan *p, const pd_influence_run *run, const double *forces, double *out)
{
    if (!p || !run || !out || (run->n_wheels && (!run->wheels || !forces))) return PD_ERR_INVALID;
    for (size_t a = 0; a < run->n_wheels; a++)
        if (run->wheels[a].path >= p->n_paths || !isfinite(run->wheels[a].offset_m))
            return pd_error(p->ctx, PD_ERR_INVALID, "influence execute: wheel %zu has path %zu of %zu or a bad offset",
                            a, run->wheels[a].path, p->n_paths);
    if (!isfinite(run->x_start_m) || !isfinite(run->dx_m))
        return pd_error(p->ctx, PD_ERR_INVALID, "influence execute: x_start and dx must be finite");
    size_t nr = p->nr, ns = p->n_stations, na = run->n_wheels, nk = run->n_steps;
    double last = (double)(ns - 1);
    for (size_t b = 0; b < run->n_batch; b++)
        for (size_t k = 0; k < nk; k++) {
            double *o = out + (b * nk + k) * nr;
            for (size_t r = 0; r < nr; r++) o[r] = 0.0;
            for (size_t a = 0; a < na; a++) {
                double x = run->x_start_m + (double)k * run->dx_m - run->wheels[a].offset_m;
                double t = (x - p->x0) / p->ds;
                if (!(t >= -1e-9 && t <= last + 1e-9)) continue; /* the wheel is off the modelled pavement */
                double fa = forces[(b * na + a) * nk + k];
                size_t s0 = t <= 0.0 ? 0 : (size_t)floor(t);
                if (s0 >= ns - 1) s0 = ns > 1 ? ns - 2 : 0;
                double lam = ns > 1 ? t - (double)s0 : 0.0;
                if (lam < 0.0) lam = 0.0;
                if (lam > 1.0) lam = 1.0;
                const double *row0 = p->data + (run->wheels[a].path * ns + s0) * nr;
                const double *row1 = ns > 1 ? row0 + nr : row0;
                pd_influence_accumulate((pd_i32)nr, fa * (1.0 - lam), row0, fa * lam, row1, o);
            }
        }
    return PD_OK;
}

/* ---------------------------------------------------------------- cos^2 fit (4.25) */

static double cos2_model(double x, double la, double b, double *da, double *db)
{
    /* rho = cos^2(pi/2 u), u = t / (1 + t), t = a x^b = exp(la + b ln x) */
    double lx = log(x), t = exp(la + b * lx), u = t / (1.0 + t);
    double c = cos(0.5 * PD_PI * u), rho = c * c;
    double drdu = -0.5 * PD_PI * sin(PD_PI * u), dudt = 1.0 / ((1.0 + t) * (1.0 + t));
    if (da) *da = drdu * dudt * t;
    if (db) *db = drdu * dudt * t * lx;
    return rho;
}

pd_status pd_influence_fit_cos2(pd_context *ctx, const double *x, const double *rho, size_t n, double *a, double *b,
                                double *rms)
{
    if (!x || !rho || !a || !b) return pd_error(ctx, PD_ERR_INVALID, "cos^2 fit: NULL argument");
    /* start: ln(u / (1 - u)) = ln a + b ln x is linear, u = (2/pi) acos(sqrt(rho)) */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t m = 0, used = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(x[i] > 0.0) || !isfinite(rho[i])) continue;
        used++;
        if (!(rho[i] > 0.02 && rho[i] < 0.98)) continue;
        double u = 2.0 / PD_PI * acos(sqrt(rho[i]));
        double yy = log(u / (1.0 - u)), xx = log(x[i]);
        sx += xx;
        sy += yy;
        sxx += xx * xx;
        sxy += xx * yy;
        m++;
    }
    if (m < 2 || used < 3) return pd_error(ctx, PD_ERR_INVALID, "cos^2 fit: fewer than 3 usable samples");
    double den = (double)m * sxx - sx * sx;
    double p1 = fabs(den) > 0 ? ((double)m * sxy - sx * sy) / den : 1.0;
    double p0 = (sy - p1 * sx) / (double)m;
    /* Levenberg-Marquardt on (ln a, b) (Marquardt 1963) */
    double lambda = 1e-3, sse = 0.0;
    for (size_t i = 0; i < n; i++)
        if (x[i] > 0.0 && isfinite(rho[i])) {
            double r = cos2_model(x[i], p0, p1, NULL, NULL) - rho[i];
            sse += r * r;
        }
    for (int it = 0; it < 200; it++) {
        double jtj[3] = { 0, 0, 0 }, jtr[2] = { 0, 0 };
        for (size_t i = 0; i < n; i++) {
            if (!(x[i] > 0.0) || !isfinite(rho[i])) continue;
            double ja, jb, r = cos2_model(x[i], p0, p1, &ja, &jb) - rho[i];
            jtj[0] += ja * ja;
            jtj[1] += ja * jb;
            jtj[2] += jb * jb;
            jtr[0] += ja * r;
            jtr[1] += jb * r;
        }
        int improved = 0;
        for (int tries = 0; tries < 30 && !improved; tries++) {
            double a11 = jtj[0] * (1 + lambda), a22 = jtj[2] * (1 + lambda), a12 = jtj[1];
            double det = a11 * a22 - a12 * a12;
            if (!(fabs(det) > 0)) {
                lambda *= 10;
                continue;
            }
            double d0 = -(a22 * jtr[0] - a12 * jtr[1]) / det, d1 = -(a11 * jtr[1] - a12 * jtr[0]) / det;
            double s2 = 0.0;
            for (size_t i = 0; i < n; i++)
                if (x[i] > 0.0 && isfinite(rho[i])) {
                    double r = cos2_model(x[i], p0 + d0, p1 + d1, NULL, NULL) - rho[i];
                    s2 += r * r;
                }
            if (s2 < sse) {
                double rel = (sse - s2) / (sse + 1e-300);
                p0 += d0;
                p1 += d1;
                sse = s2;
                lambda = fmax(lambda / 10, 1e-12);
                improved = 1;
                if (rel < 1e-12) it = 1000;
            } else {
                lambda *= 10;
            }
        }
        if (!improved) break;
    }
    *a = exp(p0);
    *b = p1;
    if (rms) *rms = sqrt(sse / (double)used);
    return PD_OK;
}

/* ---------------------------------------------------------------- HDF5 output */

typedef struct {
    H5E_auto2_t func;
    void *data;
} h5_quiet;

/* The library never prints: silence HDF5's automatic error stack printing
 * while we write, and restore the caller's handler afterwards. */
static void h5_quiet_begin(h5_quiet *q)
{
    H5Eget_auto2(H5E_DEFAULT, &q->func, &q->data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}
static void h5_quiet_end(const h5_quiet *q) { H5Eset_auto2(H5E_DEFAULT, q->func, q->data); }

/* A failed HDF5 call: keep the system errno behind the first one (*sys), read from
 * HDF5's error stack before the next call clears it. Returns -1 when failed. */
static int h5_bad(int *sys, int failed)
{
    if (failed && *sys == 0) *sys = pd_h5_errno();
    return failed ? -1 : 0;
}

static int h5_attr_str(int *sys, hid_t loc, const char *name, const char *val)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return -1;
    H5Tset_size(t, strlen(val) + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = h5_bad(sys, !(a >= 0 && H5Awrite(a, t, val) >= 0));
    if (a >= 0 && h5_bad(sys, H5Aclose(a) < 0)) rc = -1;
    H5Sclose(sp);
    H5Tclose(t);
    return rc;
}

static int h5_attr_num(int *sys, hid_t loc, const char *name, double v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = h5_bad(sys, !(a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, &v) >= 0));
    if (a >= 0 && h5_bad(sys, H5Aclose(a) < 0)) rc = -1;
    H5Sclose(sp);
    return rc;
}

static int h5_dset(int *sys, hid_t loc, const char *name, hid_t mem, hid_t file, int rank, const hsize_t *dims,
                   const void *data, const char *units, hid_t dcpl)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    if (sp < 0) return -1;
    hid_t d = H5Dcreate2(loc, name, file, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    int rc = h5_bad(sys, !(d >= 0 && H5Dwrite(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0));
    if (rc == 0 && units) rc = h5_attr_str(sys, d, "units", units);
    if (d >= 0 && h5_bad(sys, H5Dclose(d) < 0)) rc = -1; /* the close writes the cached data: checked */
    H5Sclose(sp);
    return rc;
}

void pd_influence_h5_options_default(pd_influence_h5_options *o)
{
    if (!o) return;
    o->derived = PD_H5_ALL;
    o->float32 = 0;
    o->deflate = 0;
}

static int quantity_index(const pd_influence_plan *p, int q)
{
    if (!(p->quantities & (1u << q))) return -1;
    int k = 0;
    for (int i = 0; i < q; i++)
        if (p->quantities & (1u << i)) k++;
    return k;
}

static int write_h5(int *sys, const pd_slab_model *m, const pd_influence_plan *p, const pd_influence_h5_options *o, hid_t f,
                    double *buf)
{
    int bad = 0;
    hsize_t nn = m->n_nodes, ne = m->n_elems;
    const pd_pavement *pav = &m->pav;
    double vcr = pd_slab_critical_velocity(pav->strip[0].modulus_pa, pav->poisson, pav->strip[0].thickness_m,
                                           pav->density_kg_m3, pav->subgrade_k_pa_per_m);
    bad |= h5_attr_str(sys, f, "creator", "pavedyn " PAVEDYN_VERSION_STRING " (slab module)");
    bad |= h5_attr_str(sys, f, "description", pav->description);
    bad |= h5_attr_str(sys, f, "coordinates",
                       "x along the lane from the start of slab 1, y across from the lane's outer edge (m); "
                       "deflection positive downward; tension positive");
    bad |= h5_attr_str(sys, f, "method", p->method == PD_INFLUENCE_DIRECT ? "direct" : "adjoint");
    bad |= h5_attr_num(sys, f, "critical_velocity_m_per_s", vcr);
    bad |= h5_attr_num(sys, f, "radius_of_relative_stiffness_m", pd_pavement_radius_of_stiffness(pav));
    bad |= h5_attr_num(sys, f, "dof", (double)m->n_dof);
    bad |= h5_attr_str(sys, f, "influence_precision", o->float32 ? "IEEE 32-bit float" : "IEEE 64-bit float");
    const char *derived = "none (top = -bottom; principal from the components, (4.12))";
    if ((o->derived & PD_H5_ALL) == PD_H5_ALL) derived = "top components, principal stresses";
    else if (o->derived & PD_H5_TOP) derived = "top components";
    else if (o->derived & PD_H5_PRINCIPAL) derived = "principal stresses";
    bad |= h5_attr_str(sys, f, "influence_derived", derived);
    hid_t g = H5Gcreate2(f, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad |= h5_dset(sys, g, "node_x_m", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &nn, m->node_x, "m", H5P_DEFAULT);
    bad |= h5_dset(sys, g, "node_y_m", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &nn, m->node_y, "m", H5P_DEFAULT);
    bad |= h5_dset(sys, g, "node_slab", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &nn, m->node_slab, NULL, H5P_DEFAULT);
    hsize_t ed[2] = { ne, 4 };
    bad |= h5_dset(sys, g, "element_nodes", H5T_NATIVE_INT, H5T_STD_I32LE, 2, ed, m->elems, NULL, H5P_DEFAULT);
    if (H5Gclose(g) < 0) bad = -1;
    hsize_t ns = p->n_stations, np = p->n_paths, nk = p->n_nodes;
    bad |= h5_dset(sys, f, "station_x_m", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &ns, p->station_x, "m", H5P_DEFAULT);
    bad |= h5_dset(sys, f, "path_y_m", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &np, p->path_y, "m", H5P_DEFAULT);
    bad |= h5_dset(sys, f, "response_node", H5T_NATIVE_LONG, H5T_STD_I64LE, 1, &nk, p->nodes, NULL, H5P_DEFAULT);
    hid_t gi = H5Gcreate2(f, "influence", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (gi < 0) return -1;
    bad |= h5_attr_str(sys, gi, "layout", "[path][station][response_node]: response to 1 N at the station");
    hsize_t dims[3] = { np, ns, nk };
    /* influence datasets: optional 32-bit storage (HDF5 converts on write) and
     * shuffle + deflate in chunks of one path x up to 64 stations x all nodes */
    hid_t ft = o->float32 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (dcpl < 0) {
        H5Gclose(gi);
        return -1;
    }
    if (o->deflate > 0) {
        hsize_t chunk[3] = { 1, ns < 64 ? ns : 64, nk };
        if (H5Pset_chunk(dcpl, 3, chunk) < 0 || H5Pset_shuffle(dcpl) < 0 ||
            H5Pset_deflate(dcpl, (unsigned)(o->deflate > 9 ? 9 : o->deflate)) < 0)
            bad = -1;
    }
    size_t nl = p->n_paths * p->n_stations, tot = nl * p->n_nodes;
    static const char *const NAME[4] = { "deflection_m_per_n", "stress_bottom_x_pa_per_n", "stress_bottom_y_pa_per_n",
                                         "stress_bottom_xy_pa_per_n" };
    static const char *const TOP[4] = { NULL, "stress_top_x_pa_per_n", "stress_top_y_pa_per_n",
                                        "stress_top_xy_pa_per_n" };
    for (int q = 0; q < 4 && !bad; q++) {
        int qi = quantity_index(p, q);
        if (qi < 0) continue;
        for (size_t l = 0; l < nl; l++)
            for (size_t k = 0; k < p->n_nodes; k++) buf[l * p->n_nodes + k] = p->data[l * p->nr + k * p->nq + qi];
        bad |= h5_dset(sys, gi, NAME[q], H5T_NATIVE_DOUBLE, ft, 3, dims, buf, q == 0 ? "m/N" : "Pa/N", dcpl);
        if (TOP[q] && (o->derived & PD_H5_TOP)) {
            for (size_t i = 0; i < tot; i++) buf[i] = -buf[i];
            bad |= h5_dset(sys, gi, TOP[q], H5T_NATIVE_DOUBLE, ft, 3, dims, buf, "Pa/N", dcpl);
        }
    }
    int ix = quantity_index(p, 1), iy = quantity_index(p, 2), ixy = quantity_index(p, 3);
    if (ix >= 0 && iy >= 0 && ixy >= 0 && (o->derived & PD_H5_PRINCIPAL))
        for (int side = 0; side < 2 && !bad; side++) {
            double sg = side ? -1.0 : 1.0;
            for (size_t l = 0; l < nl; l++)
                for (size_t k = 0; k < p->n_nodes; k++) {
                    const double *d = p->data + l * p->nr + k * p->nq;
                    pd_slab_principal(sg * d[ix], sg * d[iy], sg * d[ixy], &buf[l * p->n_nodes + k], NULL);
                }
            bad |= h5_dset(sys, gi, side ? "principal_top_pa_per_n" : "principal_bottom_pa_per_n", H5T_NATIVE_DOUBLE, ft,
                           3, dims, buf, "Pa/N", dcpl);
        }
    H5Pclose(dcpl);
    if (H5Gclose(gi) < 0) bad = -1;
    return bad ? -1 : 0;
}

pd_status pd_influence_write_hdf5(const pd_slab_model *m, const pd_influence_plan *p, const char *path)
{
    return pd_influence_write_hdf5_opts(m, p, path, NULL);
}

pd_status pd_influence_write_hdf5_opts(const pd_slab_model *m, const pd_influence_plan *p, const char *path,
                                       const pd_influence_h5_options *opt)
{
    if (!m || !p || !path) return PD_ERR_INVALID;
    pd_context *ctx = m->ctx;
    if (p->model_nodes != m->n_nodes) return pd_error(ctx, PD_ERR_INVALID, "influence plan belongs to another model");
    pd_influence_h5_options o;
    pd_influence_h5_options_default(&o);
    if (opt) o = *opt;
    if ((o.derived & ~PD_H5_ALL) || o.deflate < 0 || o.deflate > 9)
        return pd_error(ctx, PD_ERR_INVALID, "HDF5 options: derived mask 0x%x or deflate level %d out of range",
                        o.derived, o.deflate);
    if (o.deflate > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0)
        return pd_error(ctx, PD_ERR_HDF5, "%s: this HDF5 library has no deflate filter", path);
    double *buf = pd_malloc(ctx, p->n_paths * p->n_stations * p->n_nodes * sizeof *buf);
    if (!buf) return PD_ERR_NOMEM;
    pd_outfile *of;
    int rc = pd_outfile_open(ctx, path, &of, NULL);
    if (rc) {
        pd_free(ctx, buf);
        return rc;
    }
    h5_quiet q;
    h5_quiet_begin(&q);
    hid_t f = H5Fcreate(pd_outfile_tmp_path(of), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    int sys = 0; /* errno behind the first failed HDF5 call */
    int bad = f < 0 ? h5_bad(&sys, 1) : write_h5(&sys, m, p, &o, f, buf);
    if (f >= 0 && !bad) bad = h5_bad(&sys, H5Fflush(f, H5F_SCOPE_LOCAL) < 0);
    if (f >= 0) {
        if (bad) {
            /* HDF5 1.10 must not see H5Fclose fail (a half-closed handle crashes the
             * process at exit): free the discarded file's blocks and retry the flush
             * first, as in host/study/results.c close_all */
            (void)truncate(pd_outfile_tmp_path(of), 0); /* best effort: the temporary is removed below */
            for (int k = 0; k < 3 && H5Fflush(f, H5F_SCOPE_LOCAL) < 0; k++) (void)truncate(pd_outfile_tmp_path(of), 0);
        }
        if (h5_bad(&sys, H5Fclose(f) < 0)) bad = -1;
    }
    h5_quiet_end(&q);
    pd_free(ctx, buf);
    if (bad) {
        pd_outfile_abort(of);
        if (sys) return pd_error(ctx, PD_ERR_HDF5, "%s: writing the HDF5 file failed: %s", path, strerror(sys));
        return pd_error(ctx, PD_ERR_HDF5, "%s: writing the HDF5 file failed", path);
    }
    return pd_outfile_commit(of);
}

pd_status pd_influence_write_csv(const pd_slab_model *m, const pd_influence_plan *p, const char *path)
{
    if (!m || !p || !path) return PD_ERR_INVALID;
    pd_context *ctx = m->ctx;
    if (p->model_nodes != m->n_nodes) return pd_error(ctx, PD_ERR_INVALID, "influence plan belongs to another model");
    pd_outfile *of;
    FILE *fp;
    int rc = pd_outfile_open(ctx, path, &of, &fp);
    if (rc) return rc;
    static const char *const NAME[4] = { "deflection_m_per_n", "sx_bottom_pa_per_n", "sy_bottom_pa_per_n",
                                         "txy_bottom_pa_per_n" };
    fprintf(fp, "path,path_y_m,station,station_x_m,node,node_x_m,node_y_m");
    for (int q = 0; q < 4; q++)
        if (p->quantities & (1u << q)) fprintf(fp, ",%s", NAME[q]);
    int ix = quantity_index(p, 1), iy = quantity_index(p, 2), ixy = quantity_index(p, 3);
    int prin = ix >= 0 && iy >= 0 && ixy >= 0;
    if (prin) fprintf(fp, ",principal_bottom_pa_per_n,principal_top_pa_per_n");
    fputc('\n', fp);
    for (size_t pa = 0; pa < p->n_paths; pa++)
        for (size_t s = 0; s < p->n_stations; s++)
            for (size_t k = 0; k < p->n_nodes; k++) {
                long n = p->nodes[k];
                const double *d = p->data + ((pa * p->n_stations + s) * p->nr) + k * p->nq;
                fprintf(fp, "%zu,%.9g,%zu,%.9g,%ld,%.9g,%.9g", pa, p->path_y[pa], s, p->station_x[s], n,
                        m->node_x[n], m->node_y[n]);
                for (size_t q = 0; q < p->nq; q++) fprintf(fp, ",%.9g", d[q]);
                if (prin) {
                    double s1, s2;
                    pd_slab_principal(d[ix], d[iy], d[ixy], &s1, NULL);
                    pd_slab_principal(-d[ix], -d[iy], -d[ixy], &s2, NULL);
                    fprintf(fp, ",%.9g,%.9g", s1, s2);
                }
                fputc('\n', fp);
            }
    return pd_outfile_commit(of);
}
