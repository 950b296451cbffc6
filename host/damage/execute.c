/* pavedyn — executing the damage plan on a batch of station forces (damage module).
 *
 * Superposition (thesis (4.32)) for a group of histories whose wander offsets fall in the same
 * bracket [o_j, o_j+1]: at vehicle step k (steer axle at model x = k step, step = `step` force
 * stations) and for every row (one slab pass of one history, or its static moving load):
 *     traffic response (row, q, point) = sum_c F_k(row, c) G_k(c, q, point)
 * c = (axle a, bracket end e); G_k row (a, e) = the axle influence at offset o_j+e at axle a's
 * position x = k step - d_a (cubic convolution between the influence stations, which are `refine`
 * times finer than the force stations; zero off the model); F_k = that
 * axle's force at the same position (cubic between its force stations) times the history's
 * bracket weight (1 - mu or mu). This is the product F_k (rows x C) G_k (C x 4P) of a GEMM with
 * an inner dimension C = 5..16; the kernel below computes it fused with what follows, point by
 * point in SIMD lanes, so the 4P responses of a row never go to memory (the product is memory-
 * bound at so small an inner dimension: a cblas_dgemm version of this file ran at ~1 GFLOP/s):
 *   bottom = S0b + traffic, top = S0t - traffic (Kirchhoff bending: a mechanical load's top
 *   components are the negatives of the bottom ones, docs/slab.md);
 *   sigma_1 = (sx + sy)/2 + sqrt(((sx - sy)/2)^2 + txy^2)         (4.12), each surface;
 *   peaks (4.27): running maximum per owner axle (the axle nearest to the point), each candidate
 *   refined on the influence stations around it (polish);
 *   rainflow: the sigma_1 histories are stored and counted (ASTM E1049-85) after the last step.
 * Damage per point: peaks max(1/N(SR_bottom), 1/N(SR_top)), SR = sigma / MR (4.11); rainflow
 * sum count / N((mean + range/2) / MR) per surface, the worse surface (Miner 1945). A history's
 * damage per pass of a point is the mean over its slab passes.
 * This file is compiled for the machine's vector ISA (host/damage/module.cmake), like the simd
 * vehicle backend, with strict IEEE (no FMA contraction) and a fixed summation order: results
 * do not depend on the chunking of histories. With AVX the per-step kernel is row_kernel_avx
 * (intrinsics, 4 points per vector: superposition fused with the principal stresses and the
 * peak tracking, G and the tracking arrays in lane-block layouts, two rows per load of G); else
 * superpose + row_kernel. Both give the same bits (the same operations per point, in order).
 */
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "damage_internal.h"

/* The per-step kernel in AVX (4 doubles per vector) where the compiler targets it (this file is
 * compiled with -march=PAVEDYN_SIMD_ARCH), else the portable loops (superpose, row_kernel);
 * -DPD_DAMAGE_NO_AVX selects the portable loops (the two give the same bits: the same IEEE
 * operations in the same order per point, bench_damage --compare). */
#if defined(__AVX__) && !defined(PD_DAMAGE_NO_AVX)
#include <immintrin.h>
#define PD_DMG_AVX 1
#else
#define PD_DMG_AVX 0
#endif
#define LB 4 /* points per lane block of the AVX kernel (one vector of doubles) */

#define ROWS_PEAKS 64   /* rows per chunk (peaks): G is built once per step for them; tracking stays in L2 */
#define ROWS_RAINFLOW 8 /* rainflow keeps whole histories: fewer rows per chunk */
/* tracking arrays per row: the peaks (bottom, top), their steps, the peak deflection; then per
 * owner axle (the axle nearest to the point at the step) its own peaks and steps */
#define NTRK (5 + 4 * PD_MAX_AXLES)
#define PL_BLK 8 /* points per block of polish_rows' candidate pass (one cache line of a tracking array) */

/* Interpolation of one axle at one position: influence stations (gi, gw) and force stations
 * (fi, fw), cubic convolution (grid_pos). */
typedef struct {
    long gi, fi;
    double gw[4], fw[4];
    long fsd[4], fsm[4]; /* force stations fi - 1 + q split by station_split */
    long fo[4];          /* their element offsets in a history's forces from slab pass 0's (row_forces) */
    long sdlo, sdhi;     /* the least and largest fsd */
    int on;              /* axle_on */
    int nv;              /* stencil stations with influence (weight nonzero, on the model): */
    int vi[4];           /* their indices q4, ascending (point_stress_rows' terms) */
} pos_w;

struct pd_damage_workspace {
    const pd_damage_plan *p;
    pd_context *ctx;
    size_t cap_rows, cap_C, cap_hist, cap_K, cap_n;
    double *F, *G;            /* [rows][C], [C][R] */
    double *buf;              /* [6][P] + 16: one row's responses and principal stresses (L1) */
    /* AVX kernel (PD_DMG_AVX): points in nb = ceil(P / LB) blocks of LB lanes (the lanes past P
     * are padding: zero influence and initial stress, never read back) */
    double *s0k;              /* [nb][6][LB]: condition stress bottom x, y, xy then top x, y, xy
                               * (the plan's s0b, s0t, copied per chunk; padding lanes 0) */
    double *wt;               /* [rows][wt_row]: per owner axle a, block b the LB-lane vectors
                               * peak bottom, peak top, step bottom, step top at (a nb + b) 4 LB;
                               * then the peak deflection [nb][LB]; copied to the TRK arrays after
                               * the last step */
    size_t cap_wt, wt_row;
    size_t *bown;             /* [2][nb]: owner slots of each block's first and last point */
    long *row_h, *row_pass;   /* [rows]: history and slab pass (-1: static) of each row */
    double *row_mu;           /* [rows] */
    double *trk;              /* [rows][ntrk][P], ntrk = T_OWN + 4 A <= NTRK of the current chunk */
    size_t ntrk;
    double *dmg;              /* [rows][P] */
    double *rowmax, *wmax;    /* [rows] */
    long *rowstep;            /* [rows] */
    double *hist;             /* rainflow: [rows][2P][K] */
    double *rfwork;           /* [K] */
    pd_rainflow_cycle *cyc;   /* [K] */
    double *dp, *dsp;         /* [P] */
    /* peak refinement: the interpolation weights of every axle at the positions x = k dstep +
     * m dsi (|m| <= stride refine) around step k, made when first needed in a chunk */
    pos_w *pw;                /* [K][NM][A] */
    unsigned char *pw_ok;     /* [K][NM] */
    size_t cap_pw, cap_pwok;
    double *rref;             /* [rows] the row's largest sampled stress */
    double *pl;               /* [10 + 2 PL_BLK][rows] refinement of one point in every row (polish_rows) */
    size_t *pl_idx;           /* [5][rows] */
    unsigned char *pl_need;   /* [PL_BLK][PD_MAX_AXLES][rows] polish_rows' candidate flags */
    size_t *order;            /* [n] */
    double *mu;               /* [n] */
    pd_damage_ws_stats st;
};

/* tracking array t of row r (rows ntrk arrays apart: the chunk's vehicle's axles only) */
#define TRK(w, P, r, t) ((w)->trk + ((r) * (w)->ntrk + (t)) * (P))
enum { T_PKB = 0, T_PKT, T_KB, T_KT, T_PKW, T_OWN };
#define T_O(a, q) (T_OWN + 4 * (int)(a) + (q)) /* q: 0 peak bottom, 1 peak top, 2 step bottom, 3 step top */

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void ws_free_bufs(pd_damage_workspace *w)
{
    pd_context *ctx = w->ctx;
    pd_free(ctx, w->F);
    pd_free(ctx, w->G);
    pd_free(ctx, w->trk);
    pd_free(ctx, w->dmg);
    pd_free(ctx, w->rowmax);
    pd_free(ctx, w->wmax);
    pd_free(ctx, w->rowstep);
    pd_free(ctx, w->buf);
    pd_free(ctx, w->row_h);
    pd_free(ctx, w->row_pass);
    pd_free(ctx, w->row_mu);
    pd_free(ctx, w->rref);
    pd_free(ctx, w->pl);
    pd_free(ctx, w->pl_idx);
    pd_free(ctx, w->pl_need);
    w->rref = w->pl = NULL;
    w->pl_idx = NULL;
    w->pl_need = NULL;
    w->F = w->G = w->trk = w->dmg = w->rowmax = w->wmax = w->buf = w->row_mu = NULL;
    w->rowstep = w->row_h = w->row_pass = NULL;
    w->cap_rows = w->cap_C = 0;
}

void pd_damage_workspace_destroy(pd_damage_workspace *w)
{
    if (!w) return;
    pd_context *ctx = w->ctx;
    ws_free_bufs(w);
    pd_free(ctx, w->hist);
    pd_free(ctx, w->rfwork);
    pd_free(ctx, w->cyc);
    pd_free(ctx, w->dp);
    pd_free(ctx, w->dsp);
    pd_free(ctx, w->order);
    pd_free(ctx, w->mu);
    pd_free(ctx, w->pw);
    pd_free(ctx, w->pw_ok);
    pd_free(ctx, w->s0k);
    pd_free(ctx, w->wt);
    pd_free(ctx, w->bown);
    pd_free(ctx, w);
}

pd_status pd_damage_workspace_create(const pd_damage_plan *p, pd_damage_workspace **out)
{
    if (out) *out = NULL;
    if (!p || !out) return PD_ERR_INVALID;
    pd_damage_workspace *w = pd_calloc(p->ctx, 1, sizeof *w);
    if (!w) return PD_ERR_NOMEM;
    w->p = p;
    w->ctx = p->ctx;
    w->dp = pd_calloc(p->ctx, p->P, sizeof *w->dp);
    w->dsp = pd_calloc(p->ctx, p->P, sizeof *w->dsp);
    size_t nb = (p->P + LB - 1) / LB;
    w->s0k = pd_calloc(p->ctx, nb * 6 * LB, sizeof *w->s0k);
    w->bown = pd_calloc(p->ctx, 2 * nb, sizeof *w->bown);
    if (!w->dp || !w->dsp || !w->s0k || !w->bown) {
        pd_damage_workspace_destroy(w);
        return PD_ERR_NOMEM;
    }
    *out = w;
    return PD_OK;
}

void pd_damage_workspace_stats(const pd_damage_workspace *w, pd_damage_ws_stats *out)
{
    if (!out) return;
    if (w) *out = w->st;
    else memset(out, 0, sizeof *out);
}

void pd_damage_workspace_reset_stats(pd_damage_workspace *w)
{
    if (w) memset(&w->st, 0, sizeof w->st);
}

/* Doubles per column of G: R (the portable kernel's [nq][P]) or, AVX kernel, [nb][C][nq][LB] with
 * nb = ceil(P / LB) blocks: nb nq LB per column. */
static size_t g_col(const pd_damage_plan *p)
{
    size_t nb = (p->P + LB - 1) / LB;
    return nb * LB * p->nq > p->R ? nb * LB * p->nq : p->R;
}

/* Grow *ptr to hold n elements of size sz (contents not kept). */
static int grow(pd_context *ctx, void **ptr, size_t *cap, size_t n, size_t sz)
{
    if (n <= *cap && *ptr) return PD_OK;
    pd_free(ctx, *ptr);
    *ptr = pd_malloc(ctx, (n ? n : 1) * sz);
    *cap = *ptr ? n : 0;
    return *ptr ? PD_OK : PD_ERR_NOMEM;
}

static int ws_reserve(pd_damage_workspace *w, size_t rows, size_t C, size_t K, int rainflow)
{
    const pd_damage_plan *p = w->p;
    pd_context *ctx = w->ctx;
    if (rows > w->cap_rows || C > w->cap_C || !w->F) {
        size_t r = rows > w->cap_rows ? rows : w->cap_rows, c = C > w->cap_C ? C : w->cap_C;
        ws_free_bufs(w);
        w->F = pd_malloc(ctx, r * c * sizeof *w->F);
        w->G = pd_malloc(ctx, c * g_col(p) * sizeof *w->G);
        w->trk = pd_malloc(ctx, r * NTRK * p->P * sizeof *w->trk);
        w->dmg = pd_malloc(ctx, r * p->P * sizeof *w->dmg);
        w->rowmax = pd_malloc(ctx, r * sizeof *w->rowmax);
        w->wmax = pd_malloc(ctx, r * sizeof *w->wmax);
        w->rowstep = pd_malloc(ctx, r * sizeof *w->rowstep);
        w->buf = pd_malloc(ctx, (6 * p->P + 4 * LB) * sizeof *w->buf);
        w->row_h = pd_malloc(ctx, r * sizeof *w->row_h);
        w->row_pass = pd_malloc(ctx, r * sizeof *w->row_pass);
        w->row_mu = pd_malloc(ctx, r * sizeof *w->row_mu);
        w->rref = pd_malloc(ctx, r * sizeof *w->rref);
        w->pl = pd_malloc(ctx, (10 + 2 * PL_BLK) * r * sizeof *w->pl);
        w->pl_idx = pd_malloc(ctx, 5 * r * sizeof *w->pl_idx);
        w->pl_need = pd_malloc(ctx, PL_BLK * PD_MAX_AXLES * r * sizeof *w->pl_need);
        if (!w->rref || !w->pl || !w->pl_idx || !w->pl_need || !w->F || !w->G || !w->trk || !w->dmg || !w->rowmax || !w->wmax || !w->rowstep || !w->buf || !w->row_h ||
            !w->row_pass || !w->row_mu) {
            ws_free_bufs(w);
            return PD_ERR_NOMEM;
        }
        w->cap_rows = r;
        w->cap_C = c;
    }
    if (PD_DMG_AVX) {
        size_t nb = (p->P + LB - 1) / LB;
        w->wt_row = (PD_MAX_AXLES * 4 + 1) * nb * LB;
        if (grow(ctx, (void **)&w->wt, &w->cap_wt, rows * w->wt_row, sizeof *w->wt)) return PD_ERR_NOMEM;
    }
    {
        size_t nm = 2 * p->stride * p->refine + 1;
        if (grow(ctx, (void **)&w->pw, &w->cap_pw, K * nm * PD_MAX_AXLES, sizeof *w->pw)) return PD_ERR_NOMEM;
        if (grow(ctx, (void **)&w->pw_ok, &w->cap_pwok, K * nm, sizeof *w->pw_ok)) return PD_ERR_NOMEM;
        memset(w->pw_ok, 0, K * nm);
    }
    if (rainflow) {
        if (grow(ctx, (void **)&w->hist, &w->cap_hist, rows * 2 * p->P * K, sizeof(double))) return PD_ERR_NOMEM;
        if (K > w->cap_K || !w->rfwork || !w->cyc) {
            pd_free(ctx, w->rfwork);
            pd_free(ctx, w->cyc);
            w->rfwork = pd_malloc(ctx, K * sizeof *w->rfwork);
            w->cyc = pd_malloc(ctx, K * sizeof *w->cyc);
            w->cap_K = w->rfwork && w->cyc ? K : 0;
            if (!w->cap_K) return PD_ERR_NOMEM;
        }
    }
    return PD_OK;
}

/* ------------------------------------------------------------------ geometry of a batch */

typedef struct {
    size_t A, npass, K, C, nside, ns, slabs;
    double dmax;
} run_geo;

static int batch_geometry(const pd_damage_plan *p, const pd_damage_batch *b, run_geo *g, int report)
{
    pd_context *ctx = report ? p->ctx : NULL;
    memset(g, 0, sizeof *g);
    if (b->naxles < 1 || b->naxles > PD_MAX_AXLES || !b->axle_offset_m)
        return pd_error(ctx, PD_ERR_INVALID, "damage execute: 1..%d axles with their offsets (got %zu)",
                        PD_MAX_AXLES, b->naxles);
    if (!(fabs(b->station_spacing_m - p->ds) <= 1e-9 * p->ds))
        return pd_error(ctx, PD_ERR_INVALID, "damage execute: force stations %g m apart, the plan's are %g m",
                        b->station_spacing_m, p->ds);
    if (b->stations != p->ns_slab)
        return pd_error(ctx, PD_ERR_INVALID,
                        "damage execute: %zu stations per slab, the plan has %zu (slab length %g m, spacing %g m)",
                        b->stations, p->ns_slab, p->L, p->ds);
    if (b->forces_n && b->slabs < p->M)
        return pd_error(ctx, PD_ERR_INVALID, "damage execute: %zu analysed slabs, the pavement model needs at least %zu",
                        b->slabs, p->M);
    g->A = b->naxles;
    for (size_t a = 0; a < g->A; a++) {
        double d = b->axle_offset_m[a];
        if (!isfinite(d) || d < 0.0)
            return pd_error(ctx, PD_ERR_INVALID, "damage execute: axle %zu offset %g m must be finite and >= 0", a, d);
        if (d > g->dmax) g->dmax = d;
    }
    g->npass = b->forces_n ? b->slabs - p->M + 1 : 0;
    /* steps of ds (the force stations): steer axle from x = 0 until the last axle has left the model */
    g->K = (size_t)ceil(((double)(p->n_st - 1) * p->dsi + g->dmax) / p->dstep) + 1;
    g->nside = p->nw > 1 ? 2 : 1;
    g->C = g->A * g->nside;
    g->ns = b->stations;
    g->slabs = b->slabs;
    return PD_OK;
}

static double flops_row_step(const pd_damage_plan *p, size_t C)
{
    /* per point: nq sums of C products (2 flops each; C = the columns of the axles on the model at
     * the step); per surface 3 adds for the totals and (4.12) 7 flops + sqrt; with s0t = -s0b
     * (row_kernel) 3 adds and (4.12) 10 flops + one sqrt for both surfaces */
    return (double)p->P * (2.0 * (double)C * (double)p->nq + (p->s0_antisym ? 13.0 : 2.0 * 11.0));
}

static void grid_pos(double x, double h, long *i0, double w[4]);
static int axle_on(const pd_damage_plan *p, long i0, const double wt[4]);

double pd_damage_flops_per_history(const pd_damage_plan *p, const pd_damage_batch *b)
{
    if (!p || !b) return NAN;
    run_geo g;
    if (batch_geometry(p, b, &g, 0)) return NAN;
    double f = 0.0;
    for (size_t k = 0; k < g.K; k++) {
        size_t non = 0;
        for (size_t a = 0; a < g.A; a++) {
            long gi;
            double gw[4];
            grid_pos((double)k * p->dstep - b->axle_offset_m[a], p->dsi, &gi, gw);
            non += (size_t)axle_on(p, gi, gw);
        }
        f += flops_row_step(p, non * g.nside);
    }
    return (double)(g.npass + 1) * f;
}

/* ------------------------------------------------------------------ one chunk */

typedef struct {
    const pd_damage_plan *p;
    pd_damage_workspace *w;
    const pd_damage_batch *b;
    const run_geo *g;
    size_t j;             /* wander bracket */
    const size_t *hist;   /* history indices of the chunk */
    const double *mu;     /* their bracket weights */
    size_t nb;
    /* tap (pd_damage_history): row `tap_row` copied out at every step when tap is set */
    int tap;
    size_t tap_row;
    double *t_pos, *t_bottom, *t_pb, *t_pt, *t_w;
} chunk;

/* Cubic convolution weights (Keys 1981, a = -1/2: Catmull-Rom) of the samples i0 - 1 .. i0 + 2
 * for a position t in [0, 1) after sample i0: third-order accurate for smooth functions, exact
 * at the samples (t = 0: 0, 1, 0, 0). */
static void cubic_weights(double t, double w[4])
{
    double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
    w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
    w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
}

/* Position x (model m) in units of a grid spacing h: sample index i0 and weights. */
static void grid_pos(double x, double h, long *i0, double w[4])
{
    double t = x / h, f = floor(t);
    /* a position on a sample up to rounding is on it (offsets given in feet and inches) */
    if (t - f > 1.0 - 1e-9) f += 1.0;
    double u = t - f;
    if (u < 1e-9) u = 0.0;
    *i0 = (long)f;
    cubic_weights(u, w);
}

/* Whether an axle at influence-station position (i0, wt) has influence: some stencil station on
 * the model with a nonzero weight (else its G row is zero: an axle off the model). */
static int axle_on(const pd_damage_plan *p, long i0, const double wt[4])
{
    for (int m = 0; m < 4; m++) {
        long s = i0 - 1 + m;
        if (wt[m] != 0.0 && s >= 0 && (size_t)s < p->n_st) return 1;
    }
    return 0;
}

/* G rows (q, e), q-th axle of `on` (the axles with influence at the step, ascending): axle
 * influence at offset j + e. The axles off the model have zero rows and are left out of G and F:
 * their terms f * 0 would add exact zeros to the sums. */
static void build_G(const pd_damage_plan *p, const run_geo *g, size_t j, const long *i0, const double (*wt)[4],
                    const size_t *on, size_t non, double *G)
{
    size_t R = p->R, per = p->n_st * R;
    for (size_t qa = 0; qa < non; qa++)
        for (size_t e = 0; e < g->nside; e++) {
            size_t a = on[qa];
            double *row = G + (qa * g->nside + e) * R;
            const double *Aj = p->A + (j + e) * per;
            const double *src[4];
            double w[4];
            int n = 0;
            for (int m = 0; m < 4; m++) {
                long s = i0[a] - 1 + m;
                if (wt[a][m] == 0.0 || s < 0 || (size_t)s >= p->n_st) continue;
                src[n] = Aj + (size_t)s * R;
                w[n] = wt[a][m];
                n++;
            }
            if (n == 1 && w[0] == 1.0) {
                memcpy(row, src[0], R * sizeof *row);
            } else if (n == 4) {
                /* one pass, the sums in the order of the general form: ((w0 s0 + w1 s1) + w2 s2) + w3 s3 */
                const double *restrict s0 = src[0], *restrict s1 = src[1], *restrict s2 = src[2], *restrict s3 = src[3];
                const double w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3];
                double *restrict o = row;
                for (size_t r = 0; r < R; r++) o[r] = w0 * s0[r] + w1 * s1[r] + w2 * s2[r] + w3 * s3[r];
            } else {
                for (size_t r = 0; r < R; r++) row[r] = w[0] * src[0][r];
                for (int q = 1; q < n; q++) {
                    const double *sq = src[q];
                    double wq = w[q];
                    for (size_t r = 0; r < R; r++) row[r] += wq * sq[r];
                }
            }
        }
}

/* Model force station s as slab offset and station in the slab: s = sd ns + sm, 0 <= sm < ns. */
static void station_split(const run_geo *g, long s, long *sd, long *sm)
{
    long ns = (long)g->ns, d = s >= 0 ? s / ns : -((-s + ns - 1) / ns);
    *sd = d;
    *sm = s - d * ns;
}

/* Force of axle a of history h in slab pass `pass` at model force station s = sd ns + sm, the
 * global station pass ns + s clamped to the data (the same element as the clamp-then-divide
 * form, without a division per row). */
static size_t station_offset(const run_geo *g, size_t pass, size_t a, long sd, long sm)
{
    long slab = (long)pass + sd, k = sm;
    if (slab < 0) {
        slab = 0;
        k = 0;
    } else if (slab >= (long)g->slabs) {
        slab = (long)g->slabs - 1;
        k = (long)g->ns - 1;
    }
    return ((size_t)slab * g->A + a) * g->ns + (size_t)k;
}

static double station_force(const pd_damage_batch *b, const run_geo *g, size_t h, size_t pass, size_t a, long sd,
                            long sm)
{
    return b->forces_n[h][station_offset(g, pass, a, sd, sm)];
}

/* Superposition of one row: o[q][i] = sum_c f_c G[c][q][i], c = 0 .. C-1 in order, each term a
 * product then a sum (strict IEEE, no contraction): the same operations in the same order as C
 * axpy passes over o, so the result is bitwise that of the plain form. Points are taken in
 * blocks of PB whose NQ x PB partial sums stay in registers for the whole c loop (one store per
 * output instead of C loads and stores: the axpy form was bound by its stores). */
#define PB 4
#define SUPERPOSE_BODY(NQ)                                                              \
    do {                                                                                \
        for (; i0 + PB <= P; i0 += PB) {                                                \
            double acc[NQ][PB];                                                         \
            const double f0 = fr[0];                                                    \
            for (int q = 0; q < (NQ); q++)                                              \
                for (int u = 0; u < PB; u++) acc[q][u] = f0 * G[(size_t)q * P + i0 + (size_t)u]; \
            for (size_t c = 1; c < C; c++) {                                            \
                const double f = fr[c];                                                 \
                const double *restrict g = G + c * R + i0;                              \
                for (int q = 0; q < (NQ); q++)                                          \
                    for (int u = 0; u < PB; u++) acc[q][u] += f * g[(size_t)q * P + (size_t)u]; \
            }                                                                           \
            for (int q = 0; q < (NQ); q++)                                              \
                for (int u = 0; u < PB; u++) o[(size_t)q * P + i0 + (size_t)u] = acc[q][u]; \
        }                                                                               \
    } while (0)

static void superpose(const double *restrict G, const double *restrict fr, size_t C, size_t P, size_t nq,
                      double *restrict o)
{
    const size_t R = nq * P;
    size_t i0 = 0;
    if (C == 0) { /* no axle on the model */
        memset(o, 0, R * sizeof *o);
        return;
    }
    if (nq == 4) SUPERPOSE_BODY(4);
    else SUPERPOSE_BODY(3);
    for (; i0 < P; i0++)
        for (size_t q = 0; q < nq; q++) {
            double s = fr[0] * G[q * P + i0];
            for (size_t c = 1; c < C; c++) s += fr[c] * G[c * R + q * P + i0];
            o[q * P + i0] = s;
        }
}

/* Running peak of point i: pk[i] = max(pk[i], s) and ks[i] = the step kk of that peak; loaded once,
 * stored unconditionally (blends, not masked stores: those are slow on some x86 cores). */
static inline void track_peak(double *restrict pk, double *restrict ks, size_t i, double s, double kk)
{
    const double p0 = pk[i], k0 = ks[i];
    const int nw = s > p0;
    ks[i] = nw ? kk : k0;
    pk[i] = nw ? s : p0;
}

/* Major principal stress (4.12) on the bottom (s1b) and top (s1t) of a point whose top components
 * are the exact negatives of the bottom ones (xb, yb, zb): see row_kernel's s0_antisym branch. */
static inline void principal_antisym(double xb, double yb, double zb, double *s1b, double *s1t)
{
    double db = 0.5 * (xb - yb), mb = 0.5 * (xb + yb);
    double sq = sqrt(db * db + zb * zb);
    *s1b = mb + sq;
    *s1t = sq - mb;
}

/* The kernel for one row at step k: responses (superpose, into an L1 buffer), principal stresses
 * (4.12) on both surfaces, running peaks with their steps, rainflow history. */
static void row_kernel(const pd_damage_plan *p, pd_damage_workspace *w, size_t r, size_t k, size_t K, size_t C,
                       size_t Cs, int rainflow, size_t A, const size_t *seg)
{
    const size_t P = p->P;
    const double *fr = w->F + r * C;
    double *restrict o = w->buf;
    superpose(w->G, fr, Cs, P, p->nq, o);
    const double *restrict ox = o, *restrict oy = o + P, *restrict oz = o + 2 * P;
    const double *restrict bx = p->s0b, *restrict by = p->s0b + P, *restrict bt = p->s0b + 2 * P;
    const double *restrict tx = p->s0t, *restrict ty = p->s0t + P, *restrict tt = p->s0t + 2 * P;
    double *restrict sv = w->buf + 4 * P;
    const double kk = (double)k;
    /* points sorted by x: axle a owns the points [seg[a], seg[a + 1]) nearest to it */
    if (p->s0_antisym) {
        /* top = -bottom in every component (s0t = -s0b, and a mechanical load's top components are
         * the negatives of the bottom ones): xt = fl(-bx - ox) = -fl(bx + ox) = -xb, likewise yt
         * and zt (round to nearest is symmetric), so dt = -db, dt dt = db db and the square root of
         * the general form below is the same number on both surfaces; mt = 0.5 (xt + yt) = -mb
         * and s1t = fl(-mb + sq) = fl(sq - mb). One square root per point instead of two, every
         * value bitwise the general form's (a zero's sign cannot reach s1: sq >= +0). */
        for (size_t a = 0; a < A; a++) {
            double *restrict pkb = TRK(w, P, r, T_O(a, 0)), *restrict pkt = TRK(w, P, r, T_O(a, 1));
            double *restrict kb = TRK(w, P, r, T_O(a, 2)), *restrict kt = TRK(w, P, r, T_O(a, 3));
            if (rainflow) {
#pragma omp simd
                for (size_t i = seg[a]; i < seg[a + 1]; i++) {
                    double s1b, s1t;
                    principal_antisym(bx[i] + ox[i], by[i] + oy[i], bt[i] + oz[i], &s1b, &s1t);
                    track_peak(pkb, kb, i, s1b, kk);
                    track_peak(pkt, kt, i, s1t, kk);
                    sv[i] = s1b;
                    sv[P + i] = s1t;
                }
            } else { /* peaks: no history to keep */
#pragma omp simd
                for (size_t i = seg[a]; i < seg[a + 1]; i++) {
                    double s1b, s1t;
                    principal_antisym(bx[i] + ox[i], by[i] + oy[i], bt[i] + oz[i], &s1b, &s1t);
                    track_peak(pkb, kb, i, s1b, kk);
                    track_peak(pkt, kt, i, s1t, kk);
                }
            }
        }
    } else
    for (size_t a = 0; a < A; a++) {
        double *restrict pkb = TRK(w, P, r, T_O(a, 0)), *restrict pkt = TRK(w, P, r, T_O(a, 1));
        double *restrict kb = TRK(w, P, r, T_O(a, 2)), *restrict kt = TRK(w, P, r, T_O(a, 3));
        /* elementwise selects only (no reductions): the loop vectorizes under strict IEEE */
#pragma omp simd
        for (size_t i = seg[a]; i < seg[a + 1]; i++) {
            double xb = bx[i] + ox[i], yb = by[i] + oy[i], zb = bt[i] + oz[i];
            double xt = tx[i] - ox[i], yt = ty[i] - oy[i], zt = tt[i] - oz[i];
            double db = 0.5 * (xb - yb), dt = 0.5 * (xt - yt);
            double s1b = 0.5 * (xb + yb) + sqrt(db * db + zb * zb);
            double s1t = 0.5 * (xt + yt) + sqrt(dt * dt + zt * zt);
            track_peak(pkb, kb, i, s1b, kk);
            track_peak(pkt, kt, i, s1t, kk);
            sv[i] = s1b;
            sv[P + i] = s1t;
        }
    }
    if (p->opt.deflection) {
        const double *restrict dw = o + 3 * P;
        double *restrict pw = TRK(w, P, r, T_PKW);
        for (size_t i = 0; i < P; i++) pw[i] = dw[i] > pw[i] ? dw[i] : pw[i];
    }
    if (rainflow) {
        double *hb = w->hist + r * 2 * P * K;
        for (size_t i = 0; i < 2 * P; i++) hb[i * K + k] = sv[i];
    }
}

#if PD_DMG_AVX
/* build_G in the AVX kernel's layout: element (point i, column c, component q) of the step's Cs
 * columns at ((i / LB) Cs + c) nq LB + q LB + i % LB, so that one row's pass over a block of LB
 * points reads its columns one after the other; the padding lanes (i >= P) are zero. The values
 * are build_G's, by the same operations: ((w0 s0 + w1 s1) + w2 s2) + w3 s3 over the stencil
 * stations with influence (a one-station row of weight 1 is the station's row: 1 x = x). */
static void build_G_avx(const pd_damage_plan *p, const run_geo *g, size_t j, const long *i0, const double (*wt)[4],
                        const size_t *on, size_t non, double *G)
{
    const size_t P = p->P, R = p->R, per = p->n_st * R, nq = p->nq, nb = (P + LB - 1) / LB;
    const size_t Cs = non * g->nside, nfull = P / LB;
    for (size_t qa = 0; qa < non; qa++)
        for (size_t e = 0; e < g->nside; e++) {
            size_t a = on[qa], col = qa * g->nside + e;
            const double *Aj = p->A + (j + e) * per;
            const double *src[4];
            double wv[4];
            int n = 0;
            for (int m = 0; m < 4; m++) {
                long s = i0[a] - 1 + m;
                if (wt[a][m] == 0.0 || s < 0 || (size_t)s >= p->n_st) continue;
                src[n] = Aj + (size_t)s * R;
                wv[n] = wt[a][m];
                n++;
            }
            const int copy = n == 1 && wv[0] == 1.0;
            for (size_t q = 0; q < nq; q++) {
                double *d = G + col * nq * LB + q * LB;
                const size_t o = q * P, step = Cs * nq * LB;
                size_t b = 0;
                if (copy) {
                    for (; b < nfull; b++) _mm256_storeu_pd(d + b * step, _mm256_loadu_pd(src[0] + o + b * LB));
                } else if (n == 4) {
                    const __m256d w0 = _mm256_set1_pd(wv[0]), w1 = _mm256_set1_pd(wv[1]), w2 = _mm256_set1_pd(wv[2]),
                                  w3 = _mm256_set1_pd(wv[3]);
                    for (; b < nfull; b++) {
                        size_t x = o + b * LB;
                        __m256d v = _mm256_add_pd(_mm256_mul_pd(w0, _mm256_loadu_pd(src[0] + x)),
                                                  _mm256_mul_pd(w1, _mm256_loadu_pd(src[1] + x)));
                        v = _mm256_add_pd(v, _mm256_mul_pd(w2, _mm256_loadu_pd(src[2] + x)));
                        v = _mm256_add_pd(v, _mm256_mul_pd(w3, _mm256_loadu_pd(src[3] + x)));
                        _mm256_storeu_pd(d + b * step, v);
                    }
                }
                for (; b < nb; b++) /* the general stencil and the padded last block */
                    for (size_t u = 0; u < LB; u++) {
                        size_t i = b * LB + u;
                        double v = 0.0;
                        if (i < P) {
                            v = copy ? src[0][o + i] : wv[0] * src[0][o + i];
                            for (int m = 1; m < n && !copy; m++) v += wv[m] * src[m][o + i];
                        }
                        d[b * step + u] = v;
                    }
            }
        }
}

/* Owner axle of point i (points sorted by x: axle slot a owns [seg[a], seg[a + 1])). */
static size_t owner_of(const size_t *seg, size_t i)
{
    size_t a = 0;
    while (seg[a + 1] <= i) a++;
    return a;
}

/* What follows the superposition of one row at block b (ax .. aw: its responses): see
 * row_kernel_avx. T: the row's tracking (wt), sv: its rainflow values [2][nb LB]. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void block_tail(const pd_damage_plan *p, const pd_damage_workspace *w, double *restrict T,
                              double *restrict sv, size_t b, size_t A, const size_t *seg, size_t a0, size_t a1,
                              int rainflow, __m256d kk, __m256d ax, __m256d ay, __m256d az, __m256d aw)
{
    const size_t nb = (p->P + LB - 1) / LB;
    const __m256d half = _mm256_set1_pd(0.5);
    if (p->nq == 4) { /* peak deflection */
        double *restrict pw = T + (4 * A * nb + b) * LB;
        const __m256d pv = _mm256_loadu_pd(pw);
        _mm256_storeu_pd(pw, _mm256_blendv_pd(pv, aw, _mm256_cmp_pd(aw, pv, _CMP_GT_OQ)));
    }
    const double *s0 = w->s0k + b * 6 * LB;
    const __m256d xb = _mm256_add_pd(_mm256_loadu_pd(s0), ax), yb = _mm256_add_pd(_mm256_loadu_pd(s0 + LB), ay),
                  zb = _mm256_add_pd(_mm256_loadu_pd(s0 + 2 * LB), az);
    const __m256d db = _mm256_mul_pd(half, _mm256_sub_pd(xb, yb)), mb = _mm256_mul_pd(half, _mm256_add_pd(xb, yb));
    const __m256d arg = _mm256_add_pd(_mm256_mul_pd(db, db), _mm256_mul_pd(zb, zb));
    double *restrict t = T + (a0 * nb + b) * 4 * LB;
    __m256d pb = _mm256_loadu_pd(t), pt = _mm256_loadu_pd(t + LB);
    __m256d s1b, s1t;
    if (p->s0_antisym) {
        const __m256d sq = _mm256_sqrt_pd(arg);
        s1b = _mm256_add_pd(mb, sq);
        s1t = _mm256_sub_pd(sq, mb);
    } else {
        const __m256d xt = _mm256_sub_pd(_mm256_loadu_pd(s0 + 3 * LB), ax), yt = _mm256_sub_pd(_mm256_loadu_pd(s0 + 4 * LB), ay),
                      zt = _mm256_sub_pd(_mm256_loadu_pd(s0 + 5 * LB), az);
        const __m256d dt = _mm256_mul_pd(half, _mm256_sub_pd(xt, yt));
        s1b = _mm256_add_pd(mb, _mm256_sqrt_pd(arg));
        s1t = _mm256_add_pd(_mm256_mul_pd(half, _mm256_add_pd(xt, yt)),
                            _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dt, dt), _mm256_mul_pd(zt, zt))));
    }
    if (rainflow) {
        _mm256_storeu_pd(sv + b * LB, s1b);
        _mm256_storeu_pd(sv + (nb + b) * LB, s1t);
    }
    if (a0 == a1) {
        const __m256d nwb = _mm256_cmp_pd(s1b, pb, _CMP_GT_OQ), nwt = _mm256_cmp_pd(s1t, pt, _CMP_GT_OQ);
        _mm256_storeu_pd(t, _mm256_blendv_pd(pb, s1b, nwb));
        _mm256_storeu_pd(t + LB, _mm256_blendv_pd(pt, s1t, nwt));
        _mm256_storeu_pd(t + 2 * LB, _mm256_blendv_pd(_mm256_loadu_pd(t + 2 * LB), kk, nwb));
        _mm256_storeu_pd(t + 3 * LB, _mm256_blendv_pd(_mm256_loadu_pd(t + 3 * LB), kk, nwt));
        return;
    }
    const double i0 = (double)(b * LB);
    const __m256d lane = _mm256_set_pd(i0 + 3.0, i0 + 2.0, i0 + 1.0, i0);
    for (size_t a = a0; a <= a1; a++) {
        t = T + (a * nb + b) * 4 * LB;
        pb = _mm256_loadu_pd(t);
        pt = _mm256_loadu_pd(t + LB);
        const __m256d in = _mm256_and_pd(_mm256_cmp_pd(lane, _mm256_set1_pd((double)seg[a]), _CMP_GE_OQ),
                                         _mm256_cmp_pd(lane, _mm256_set1_pd((double)seg[a + 1]), _CMP_LT_OQ));
        const __m256d nwb = _mm256_and_pd(in, _mm256_cmp_pd(s1b, pb, _CMP_GT_OQ)),
                      nwt = _mm256_and_pd(in, _mm256_cmp_pd(s1t, pt, _CMP_GT_OQ));
        _mm256_storeu_pd(t, _mm256_blendv_pd(pb, s1b, nwb));
        _mm256_storeu_pd(t + LB, _mm256_blendv_pd(pt, s1t, nwt));
        _mm256_storeu_pd(t + 2 * LB, _mm256_blendv_pd(_mm256_loadu_pd(t + 2 * LB), kk, nwb));
        _mm256_storeu_pd(t + 3 * LB, _mm256_blendv_pd(_mm256_loadu_pd(t + 3 * LB), kk, nwt));
    }
}

/* row_kernel in AVX, points in blocks of LB lanes, superposition fused with what follows (the
 * responses stay in registers): per block, the Cs columns o = f_0 G_0 + f_1 G_1 + ... (in order),
 * bottom = s0b + o, top = s0t - o, (4.12) on both surfaces, the running peaks and their steps of
 * the points' owner axles (blo[b] .. bhi[b]: the owners of the block's first and last point; a
 * block of several owners updates each owner's lanes only, by a lane mask in the blend), the
 * sigma_1 values of a rainflow row (buf: [2][nb LB] per row), the peak deflection. Rows r and
 * r + 1 (nr = 2) share each load of G (the superposition of one row was bound by its loads). The
 * operations per point are row_kernel's (superpose + principal_antisym / the general form +
 * track_peak), so the results are its bits. */
static void row_kernel_avx(const pd_damage_plan *p, pd_damage_workspace *w, size_t r, size_t nr, size_t k, size_t C,
                           size_t Cs, int rainflow, size_t A, const size_t *seg, const size_t *blo, const size_t *bhi)
{
    const size_t P = p->P, nb = (P + LB - 1) / LB, nq = p->nq, gstep = nq * LB;
    const double *fr0 = w->F + r * C, *fr1 = fr0 + (nr > 1 ? C : 0);
    double *restrict T0 = w->wt + r * w->wt_row, *restrict T1 = T0 + (nr > 1 ? w->wt_row : 0);
    double *restrict sv0 = w->buf, *restrict sv1 = w->buf + 2 * nb * LB;
    const int defl = nq == 4;
    const __m256d kk = _mm256_set1_pd((double)k), zero = _mm256_setzero_pd();
    const double *g = w->G;
    for (size_t b = 0; b < nb; b++) {
        __m256d ax = zero, ay = zero, az = zero, aw = zero, bx = zero, by = zero, bz = zero, bw = zero;
        if (Cs) { /* else no axle on the model: o = +0 (superpose's memset) */
            const double *gend = g + Cs * gstep;
            __m256d f = _mm256_broadcast_sd(fr0), h = _mm256_broadcast_sd(fr1);
            __m256d gx = _mm256_loadu_pd(g), gy = _mm256_loadu_pd(g + LB), gz = _mm256_loadu_pd(g + 2 * LB);
            ax = _mm256_mul_pd(f, gx);
            ay = _mm256_mul_pd(f, gy);
            az = _mm256_mul_pd(f, gz);
            bx = _mm256_mul_pd(h, gx);
            by = _mm256_mul_pd(h, gy);
            bz = _mm256_mul_pd(h, gz);
            if (defl) {
                __m256d gw = _mm256_loadu_pd(g + 3 * LB);
                aw = _mm256_mul_pd(f, gw);
                bw = _mm256_mul_pd(h, gw);
            }
            const double *f0 = fr0 + 1, *f1 = fr1 + 1;
            for (g += gstep; g < gend; g += gstep, f0++, f1++) {
                f = _mm256_broadcast_sd(f0);
                h = _mm256_broadcast_sd(f1);
                gx = _mm256_loadu_pd(g);
                gy = _mm256_loadu_pd(g + LB);
                gz = _mm256_loadu_pd(g + 2 * LB);
                ax = _mm256_add_pd(ax, _mm256_mul_pd(f, gx));
                ay = _mm256_add_pd(ay, _mm256_mul_pd(f, gy));
                az = _mm256_add_pd(az, _mm256_mul_pd(f, gz));
                bx = _mm256_add_pd(bx, _mm256_mul_pd(h, gx));
                by = _mm256_add_pd(by, _mm256_mul_pd(h, gy));
                bz = _mm256_add_pd(bz, _mm256_mul_pd(h, gz));
                if (defl) {
                    __m256d gw = _mm256_loadu_pd(g + 3 * LB);
                    aw = _mm256_add_pd(aw, _mm256_mul_pd(f, gw));
                    bw = _mm256_add_pd(bw, _mm256_mul_pd(h, gw));
                }
            }
        }
        block_tail(p, w, T0, sv0, b, A, seg, blo[b], bhi[b], rainflow, kk, ax, ay, az, aw);
        if (nr > 1) block_tail(p, w, T1, sv1, b, A, seg, blo[b], bhi[b], rainflow, kk, bx, by, bz, bw);
    }
}
#endif

/* The interpolation weights of every axle at x = k dstep + m dsi (made once per chunk and
 * position: they do not depend on the row). */
static const pos_w *pos_weights(const pd_damage_plan *p, pd_damage_workspace *w, const pd_damage_batch *b,
                                const run_geo *g, size_t k, long m)
{
    size_t lim = p->stride * p->refine, nm = 2 * lim + 1, slot = k * nm + (size_t)(m + (long)lim);
    pos_w *e = w->pw + slot * PD_MAX_AXLES;
    if (!w->pw_ok[slot]) {
        double x = (double)k * p->dstep + (double)m * p->dsi;
        for (size_t a = 0; a < g->A; a++) {
            double xa = x - b->axle_offset_m[a];
            grid_pos(xa, p->dsi, &e[a].gi, e[a].gw);
            grid_pos(xa, p->ds, &e[a].fi, e[a].fw);
            for (int q = 0; q < 4; q++) station_split(g, e[a].fi - 1 + q, &e[a].fsd[q], &e[a].fsm[q]);
            e[a].sdlo = e[a].sdhi = e[a].fsd[0];
            for (int q = 0; q < 4; q++) {
                e[a].fo[q] = (e[a].fsd[q] * (long)g->A + (long)a) * (long)g->ns + e[a].fsm[q];
                if (e[a].fsd[q] < e[a].sdlo) e[a].sdlo = e[a].fsd[q];
                if (e[a].fsd[q] > e[a].sdhi) e[a].sdhi = e[a].fsd[q];
            }
            e[a].on = axle_on(p, e[a].gi, e[a].gw);
            e[a].nv = 0;
            for (int q4 = 0; q4 < 4; q4++) {
                long st = e[a].gi - 1 + q4;
                if (e[a].gw[q4] == 0.0 || st < 0 || (size_t)st >= p->n_st) continue;
                e[a].vi[e[a].nv++] = q4;
            }
        }
        w->pw_ok[slot] = 1;
    }
    return e;
}

/* Force of a row's axle at an interpolated position (cubic between the force stations; static
 * rows: the load). */
static double row_force(const pd_damage_workspace *w, const pd_damage_batch *b, const run_geo *g, size_t r, size_t a,
                        const pos_w *e)
{
    long h = w->row_h[r], pass = w->row_pass[r];
    if (pass < 0) return b->static_n[(size_t)h * g->A + a];
    double f = 0.0;
    for (int q = 0; q < 4; q++)
        if (e->fw[q] != 0.0) f += e->fw[q] * station_force(b, g, (size_t)h, (size_t)pass, a, e->fsd[q], e->fsm[q]);
    return f;
}

/* Row r's forces of the axles on[0..non) at the position e, into f[q * fs] (q = 0 .. non - 1):
 * row_force's values. A dynamic row whose 4 stencil slabs pass + fsd all hold data needs no clamp:
 * the element of station_force is then forces + pass A ns + fo[q], and the terms of zero weight
 * can be summed too (forces are finite, check_batch: fw x F = +-0 then, and f, which starts at
 * +0 and is a sum of products, is never -0, so f + (+-0) = f), which makes the sum branch-free;
 * other rows and positions take row_force. */
static inline void row_forces(const pd_damage_workspace *w, const pd_damage_batch *b, const run_geo *g, size_t r,
                       const pos_w *e, const size_t *on, size_t non, double *f, size_t fs)
{
    const long h = w->row_h[r], pass = w->row_pass[r], slabs = (long)g->slabs;
    if (pass < 0) {
        for (size_t q = 0; q < non; q++) f[q * fs] = b->static_n[(size_t)h * g->A + on[q]];
        return;
    }
    const double *fb = b->forces_n[h] + (size_t)pass * g->A * g->ns;
    for (size_t q = 0; q < non; q++) {
        const pos_w *ea = &e[on[q]];
        if (pass + ea->sdlo >= 0 && pass + ea->sdhi < slabs) {
            double v = 0.0;
            for (int s = 0; s < 4; s++) v += ea->fw[s] * fb[ea->fo[s]];
            f[q * fs] = v;
        } else {
            f[q * fs] = row_force(w, b, g, r, on[q], ea);
        }
    }
}

/* Major principal stress of rows rows[0..n) at point i and surface `top` with the steer axle at
 * x = k dstep + m dsi: per row the sum over the axles on the model, the wheel-path offsets j, j + 1
 * (weights 1 - mu, mu) and the 4 cubic stencil stations of force x weight x influence, in that
 * order (term by term: c = (force x bracket weight) x stencil weight, then sum += c x influence,
 * from +0). The stencil terms (their weights and influence values) are the same for every row:
 * they are gathered once per call; the rows are then taken PSR_B at a time (the rest 2 and 1 at a
 * time: a quarter of the calls have one row, climbing), side by side in SIMD lanes, their sums in registers (each lane's operations and their order are those of the row
 * alone: lanes are independent), and (4.12) on each lane with the expression of
 * pd_slab_principal (same operations, so the same value). */
#define PSR_B 4
typedef double pd_v2 __attribute__((vector_size(16)));
#define PSR_NT (2 * 4 * PD_MAX_AXLES) /* terms: axles x wheel-path offsets x stencil stations */
typedef struct {
    const double *v0, *v1, *v2, *wq; /* [nt] the terms' influence values (sx, sy, txy) and stencil weights */
    const unsigned char *tf;         /* [nt] their columns of fe */
    size_t nt;
    const size_t *on;                /* [non] the axles on the model */
    size_t non;
    double s0x, s0y, s0z;            /* condition stress of the point on the surface */
    int top;
} psr_terms;

/* L rows side by side (L = PSR_B, 2 or 1, a constant where it is inlined: no idle lanes). */
static inline void psr_lanes(const pd_damage_workspace *w, const pd_damage_batch *b, const run_geo *g, const pos_w *e,
                             const psr_terms *tm, const size_t *rows, const size_t L, double *out)
{
    const size_t nside = g->nside, non = tm->non;
    /* fe[column][lane]: the row's axle force times the bracket weight of the offset */
    double fe[2 * PD_MAX_AXLES][PSR_B];
    for (size_t u = 0; u < L; u++) {
        const size_t r = rows[u];
        if (nside == 1) {
            row_forces(w, b, g, r, e, tm->on, non, &fe[0][u], PSR_B);
            continue;
        }
        const double mu = w->row_mu[r];
        double fa[PD_MAX_AXLES];
        row_forces(w, b, g, r, e, tm->on, non, fa, 1);
        for (size_t qa = 0; qa < non; qa++) {
            fe[2 * qa][u] = (1.0 - mu) * fa[qa];
            fe[2 * qa + 1][u] = mu * fa[qa];
        }
    }
    double ax[PSR_B], ay[PSR_B], az[PSR_B];
    if (L == PSR_B) {
        /* two pairs of lanes in 128-bit vectors (GNU vector extension: lane-wise IEEE operations,
         * the same products and sums as the scalar form; no contraction under -ffp-contract=off) */
        pd_v2 x0 = { 0.0, 0.0 }, x1 = x0, y0 = x0, y1 = x0, z0 = x0, z1 = x0;
        for (size_t q = 0; q < tm->nt; q++) {
            pd_v2 f0, f1;
            memcpy(&f0, &fe[tm->tf[q]][0], sizeof f0);
            memcpy(&f1, &fe[tm->tf[q]][2], sizeof f1);
            const pd_v2 wv = { tm->wq[q], tm->wq[q] }, g0 = { tm->v0[q], tm->v0[q] }, g1 = { tm->v1[q], tm->v1[q] },
                        g2 = { tm->v2[q], tm->v2[q] };
            const pd_v2 c0 = f0 * wv, c1 = f1 * wv;
            x0 += c0 * g0;
            x1 += c1 * g0;
            y0 += c0 * g1;
            y1 += c1 * g1;
            z0 += c0 * g2;
            z1 += c1 * g2;
        }
        memcpy(&ax[0], &x0, sizeof x0);
        memcpy(&ax[2], &x1, sizeof x1);
        memcpy(&ay[0], &y0, sizeof y0);
        memcpy(&ay[2], &y1, sizeof y1);
        memcpy(&az[0], &z0, sizeof z0);
        memcpy(&az[2], &z1, sizeof z1);
    } else if (L == 2) {
        pd_v2 x0 = { 0.0, 0.0 }, y0 = x0, z0 = x0;
        for (size_t q = 0; q < tm->nt; q++) {
            pd_v2 f0;
            memcpy(&f0, &fe[tm->tf[q]][0], sizeof f0);
            const pd_v2 wv = { tm->wq[q], tm->wq[q] }, g0 = { tm->v0[q], tm->v0[q] }, g1 = { tm->v1[q], tm->v1[q] },
                        g2 = { tm->v2[q], tm->v2[q] };
            const pd_v2 c0 = f0 * wv;
            x0 += c0 * g0;
            y0 += c0 * g1;
            z0 += c0 * g2;
        }
        memcpy(&ax[0], &x0, sizeof x0);
        memcpy(&ay[0], &y0, sizeof y0);
        memcpy(&az[0], &z0, sizeof z0);
    } else {
        for (size_t u = 0; u < L; u++) ax[u] = ay[u] = az[u] = 0.0;
        for (size_t q = 0; q < tm->nt; q++) {
            const double *fq = fe[tm->tf[q]];
            const double wv = tm->wq[q], g0 = tm->v0[q], g1 = tm->v1[q], g2 = tm->v2[q];
            for (size_t u = 0; u < L; u++) {
                const double c = fq[u] * wv;
                ax[u] += c * g0;
                ay[u] += c * g1;
                az[u] += c * g2;
            }
        }
    }
    for (size_t u = 0; u < L; u++) {
        double sx, sy, sz;
        if (tm->top) {
            sx = tm->s0x - ax[u];
            sy = tm->s0y - ay[u];
            sz = tm->s0z - az[u];
        } else {
            sx = tm->s0x + ax[u];
            sy = tm->s0y + ay[u];
            sz = tm->s0z + az[u];
        }
        /* (4.12), written as pd_slab_principal writes it */
        const double c = 0.5 * (sx + sy), rr = sqrt(0.25 * (sx - sy) * (sx - sy) + sz * sz);
        out[u] = c + rr;
    }
}

static void point_stress_rows(const pd_damage_plan *p, pd_damage_workspace *w, const pd_damage_batch *b,
                              const run_geo *g, size_t j, const size_t *rows, size_t n, size_t i, int top, size_t k,
                              long m, double *out)
{
    const size_t P = p->P, R = p->R, per = p->n_st * R, nside = g->nside;
    const pos_w *e = pos_weights(p, w, b, g, k, m);
    double v0[PSR_NT], v1[PSR_NT], v2[PSR_NT], wq[PSR_NT];
    unsigned char tf[PSR_NT]; /* the term's (axle, offset) column of fe */
    size_t on[PD_MAX_AXLES], non = 0, nt = 0;
    for (size_t a = 0; a < g->A; a++) {
        if (!e[a].on) continue;
        for (size_t s = 0; s < nside; s++) {
            const double *Aj = p->A + (j + s) * per + i;
            for (int v = 0; v < e[a].nv; v++) { /* the stencil stations with influence, as listed */
                const int q4 = e[a].vi[v];
                const long st = e[a].gi - 1 + q4;
                const double *row = Aj + (size_t)st * R;
                v0[nt] = row[0];
                v1[nt] = row[P];
                v2[nt] = row[2 * P];
                wq[nt] = e[a].gw[q4];
                tf[nt] = (unsigned char)(non * nside + s);
                nt++;
            }
        }
        on[non++] = a;
    }
    const double s0x = top ? p->s0t[i] : p->s0b[i], s0y = top ? p->s0t[P + i] : p->s0b[P + i],
                 s0z = top ? p->s0t[2 * P + i] : p->s0b[2 * P + i];
    const psr_terms tm = { v0, v1, v2, wq, tf, nt, on, non, s0x, s0y, s0z, top };
    size_t t0 = 0;
    for (; t0 + PSR_B <= n; t0 += PSR_B) psr_lanes(w, b, g, e, &tm, rows + t0, PSR_B, out + t0);
    if (n - t0 >= 2) {
        psr_lanes(w, b, g, e, &tm, rows + t0, 2, out + t0);
        t0 += 2;
    }
    if (t0 < n) psr_lanes(w, b, g, e, &tm, rows + t0, 1, out + t0);
}

/* The peak of the continuous history near the sampled peak at step k0, for the rows grp[0..n)
 * whose candidate (point i, surface `top`, one owner axle) was sampled there (values v). The
 * vehicle steps by the force station spacing ds, and an axle whose offset is not a multiple of it
 * passes a point between two steps, where the footprint's influence peaks sharply (9 % down 3 in
 * off the centre of the baseline's 9.5 in footprint, docs/damage.md). Each row climbs the
 * influence stations x = k0 step + m dsi, |m| <= stride refine (the true peak lies within one
 * vehicle step of the sampled one), then takes the vertex of the parabola through the local
 * maximum and its neighbours. The rows climb side by side: those that ask for the same station
 * are evaluated together (point_stress_rows); each row's sequence of values and decisions is
 * that of a row climbing alone. sc: scratch [5][n]; ix: [3][n]; out: [n]. */
static void polish_group(const pd_damage_plan *p, pd_damage_workspace *w, const pd_damage_batch *b,
                         const run_geo *g, size_t j, const size_t *grp, size_t n, size_t i, int top, size_t k0,
                         const double *v, double *sc, size_t *ix, double *out)
{
    long lim = (long)(p->stride * p->refine);
    double *sm = sc, *sp = sc + n, *s0 = sc + 2 * n, *mm = sc + 3 * n, *dir = sc + 4 * n;
    double *nx = out; /* the climb's new values land in out until the end */
    size_t *act = ix, *sub = ix + n, *rows = ix + 2 * n;
    point_stress_rows(p, w, b, g, j, grp, n, i, top, k0, -1, sm);
    point_stress_rows(p, w, b, g, j, grp, n, i, top, k0, 1, sp);
    for (size_t t = 0; t < n; t++) {
        s0[t] = v[t];
        mm[t] = 0.0;
        dir[t] = sp[t] > s0[t] ? 1.0 : (sm[t] > s0[t] ? -1.0 : 0.0);
    }
    for (;;) {
        /* rows still climbing: a direction, room left, and the next station still higher */
        size_t na = 0;
        for (size_t t = 0; t < n; t++) {
            long m = (long)mm[t], d = (long)dir[t];
            if (!d || labs(m + d) >= lim) continue;
            if (d > 0 ? !(sp[t] > s0[t]) : !(sm[t] > s0[t])) {
                dir[t] = 0.0; /* stopped */
                continue;
            }
            act[na++] = t;
        }
        if (!na) break;
        while (na) {
            long target = (long)mm[act[0]] + 2 * (long)dir[act[0]];
            size_t ns = 0, keep = 0;
            for (size_t u = 0; u < na; u++) {
                size_t t = act[u];
                if ((long)mm[t] + 2 * (long)dir[t] == target) {
                    sub[ns] = t;
                    rows[ns] = grp[t];
                    ns++;
                } else {
                    act[keep++] = t;
                }
            }
            na = keep;
            point_stress_rows(p, w, b, g, j, rows, ns, i, top, k0, target, nx);
            for (size_t u = 0; u < ns; u++) {
                size_t t = sub[u];
                if (dir[t] > 0.0) {
                    sm[t] = s0[t];
                    s0[t] = sp[t];
                    sp[t] = nx[u];
                } else {
                    sp[t] = s0[t];
                    s0[t] = sm[t];
                    sm[t] = nx[u];
                }
                mm[t] += dir[t];
            }
        }
    }
    for (size_t t = 0; t < n; t++) {
        double sampled = v[t], a0 = s0[t], am = sm[t], ap = sp[t];
        double best = a0 > sampled ? a0 : sampled, c = 2.0 * a0 - am - ap, d = ap - am;
        if (a0 >= am && a0 >= ap && c > 0.0 && fabs(d) <= c) best = a0 + d * d / (8.0 * c);
        out[t] = best > sampled ? best : sampled;
    }
}

/* N(SR) is unlimited for certain (the first tests of pd_fatigue_cycles, without its equations):
 * a cheap exact pre-test. */
static int surely_unlimited(const pd_fatigue_curve *c, double sr)
{
    return !(sr > 0.0) || !isfinite(sr) || sr < c->endurance_limit || (c->endurance_inclusive && sr <= c->endurance_limit);
}

static double fatigue_damage1(const pd_fatigue_curve *c, double sr)
{
    return surely_unlimited(c, sr) ? 0.0 : pd_fatigue_damage(c, sr, 1.0);
}

/* Polish the peaks of every row: peaks, every point that could do damage (and the row's largest
 * stress); rainflow, the same, the largest sample of each history replaced by its polished value
 * before counting. Points outermost, rows inside (each row still sees its points in ascending
 * order): the candidates of one point in the rows of a chunk read the same influence stations. */
static void polish_rows(const pd_damage_plan *p, pd_damage_workspace *w, const pd_damage_batch *b, const run_geo *g,
                        size_t j, size_t nrow, int rainflow)
{
    size_t P = p->P, K = g->K, A = g->A;
    for (size_t r = 0; r < nrow; r++) {
        /* the row's largest sampled stress (always refined: the reported peak); only compared with
         * (>=), so four partial maxima serve (stresses are finite: the same maximum, up to the sign
         * of a zero, which no comparison sees) */
        double rm[4] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
        for (size_t a = 0; a < A; a++)
            for (int top = 0; top < 2; top++) {
                const double *pk = TRK(w, P, r, T_O(a, top));
                size_t i = 0;
                for (; i + 4 <= P; i += 4)
                    for (int u = 0; u < 4; u++) rm[u] = pk[i + (size_t)u] > rm[u] ? pk[i + (size_t)u] : rm[u];
                for (; i < P; i++) rm[0] = pk[i] > rm[0] ? pk[i] : rm[0];
            }
        double rmax = rm[0] > rm[1] ? rm[0] : rm[1], rmax2 = rm[2] > rm[3] ? rm[2] : rm[3];
        w->rref[r] = rmax > rmax2 ? rmax : rmax2;
        w->rowmax[r] = -HUGE_VAL;
        w->rowstep[r] = -1;
    }
    /* per row: refined peak, its step, the best sample's step; per group member: the sampled value and
     * the refined one; then polish_group's scratch; the candidate pass's best samples and their steps */
    double *o_out = w->pl, *o_ok = w->pl + nrow, *o_bk = w->pl + 2 * nrow, *o_v = w->pl + 3 * nrow,
           *o_pv = w->pl + 4 * nrow, *o_sc = w->pl + 5 * nrow; /* o_sc: polish_group's [5][nrow] */
    double *c_best = w->pl + 10 * nrow, *c_bk = c_best + PL_BLK * nrow; /* [PL_BLK][nrow] */
    unsigned char *c_need = w->pl_need;                                  /* [PL_BLK][A][nrow] */
    /* a stress below sr_lo is below the endurance limit as a stress ratio for certain: for reach <
     * lo = fl(fl(el MR) (1 - d)), d = 2^-30, the quotient reach / MR is < el (1 + u)^2 (1 - d) (u =
     * 2^-53) and its rounding fl(reach / MR) <= (1 + u) of that < el, or it is <= 0: surely_unlimited
     * either way, so the candidate pass needs neither the division nor the curve there */
    const double el = p->opt.fatigue.endurance_limit;
    const double sr_lo = p->mr > 0.0 && isfinite(p->mr) && el >= 0.0 && isfinite(el) ? el * p->mr * (1.0 - 0x1p-30)
                                                                                       : -HUGE_VAL;
    size_t *cand = w->pl_idx, *grp = w->pl_idx + nrow;
    for (int top = 0; top < 2; top++)
        for (size_t i0 = 0; i0 < P; i0 += PL_BLK) {
            const size_t ni = P - i0 < PL_BLK ? P - i0 : PL_BLK;
            /* candidate pass over the tracking arrays in their order (PL_BLK points of a row are one
             * cache line): per point and row the largest sample over the owner axles and its step
             * (the first axle's among equals), and per axle whether its sample is a candidate: one
             * that could still do damage or carry the row's peak (need), and whose reach is not below
             * the row's best sample (reach < best implies reach < the refined best, which only grows:
             * the refinement loop below would skip it) */
            for (size_t r = 0; r < nrow; r++) {
                double bb[PL_BLK], kb[PL_BLK];
                for (size_t u = 0; u < ni; u++) {
                    bb[u] = -HUGE_VAL;
                    kb[u] = 0.0;
                }
                for (size_t a = 0; a < A; a++) {
                    const double *pk = TRK(w, P, r, T_O(a, top)) + i0, *ks = TRK(w, P, r, T_O(a, top + 2)) + i0;
                    if (ni == PL_BLK) { /* a whole block: selects of fixed length (no masked loads) */
                        for (size_t u = 0; u < PL_BLK; u++) {
                            const int nw = pk[u] > bb[u];
                            kb[u] = nw ? ks[u] : kb[u];
                            bb[u] = nw ? pk[u] : bb[u];
                        }
                    } else {
                        for (size_t u = 0; u < ni; u++)
                            if (pk[u] > bb[u]) {
                                bb[u] = pk[u];
                                kb[u] = ks[u];
                            }
                    }
                }
                for (size_t u = 0; u < ni; u++) {
                    c_best[u * nrow + r] = bb[u];
                    c_bk[u * nrow + r] = kb[u];
                }
                for (size_t a = 0; a < A; a++) {
                    const double *pk = TRK(w, P, r, T_O(a, top)) + i0;
                    for (size_t u = 0; u < ni; u++) {
                        const double v = pk[u], s0 = top ? p->s0pt[i0 + u] : p->s0pb[i0 + u];
                        int c = 0;
                        if (v > -HUGE_VAL) {
                            const double reach = v + 0.5 * fabs(v - s0);
                            if (!(reach < bb[u])) { /* the division and the curve only where they decide */
                                if (reach >= w->rref[r]) c = 1;
                                else if (!(reach < sr_lo)) {
                                    const double sr = reach / p->mr;
                                    c = !surely_unlimited(&p->opt.fatigue, sr) &&
                                        isfinite(pd_fatigue_cycles(&p->opt.fatigue, sr));
                                }
                            }
                        }
                        c_need[(u * A + a) * nrow + r] = (unsigned char)c;
                    }
                }
            }
            for (size_t u = 0; u < ni; u++) {
                const size_t i = i0 + u;
                const double s0 = top ? p->s0pt[i] : p->s0pb[i];
                /* the sampled peak of every owner axle is a candidate: a step of the vehicle can sample
                 * a footprint's sharp peak up to a third low (docs/damage.md), so the largest sample
                 * need not belong to the largest peak */
                for (size_t r = 0; r < nrow; r++) {
                    o_out[r] = c_best[u * nrow + r];
                    o_ok[r] = o_bk[r] = c_bk[u * nrow + r];
                }
                /* refine the candidates, axle by axle (in each row in axle order, as a row alone
                 * would); the rows whose candidate sits at the same step are evaluated together
                 * around it */
                for (size_t a = 0; a < A; a++) {
                    size_t nc = 0;
                    const unsigned char *need = c_need + (u * A + a) * nrow;
                    for (size_t r = 0; r < nrow; r++) {
                        if (!need[r]) continue;
                        double v = TRK(w, P, r, T_O(a, top))[i];
                        double reach = v + 0.5 * fabs(v - s0);
                        if (reach < o_out[r]) continue;
                        cand[nc++] = r;
                    }
                    while (nc) {
                        /* the group of the first candidate's step */
                        size_t k0 = (size_t)TRK(w, P, cand[0], T_O(a, top + 2))[i], ng = 0, keep = 0;
                        for (size_t t = 0; t < nc; t++) {
                            size_t r = cand[t];
                            if ((size_t)TRK(w, P, r, T_O(a, top + 2))[i] == k0) grp[ng++] = r;
                            else cand[keep++] = r;
                        }
                        nc = keep;
                        for (size_t t = 0; t < ng; t++) o_v[t] = TRK(w, P, grp[t], T_O(a, top))[i];
                        polish_group(p, w, b, g, j, grp, ng, i, top, k0, o_v, o_sc, w->pl_idx + 2 * nrow, o_pv);
                        for (size_t t = 0; t < ng; t++) {
                            size_t r = grp[t];
                            if (o_pv[t] > o_out[r]) {
                                o_out[r] = o_pv[t];
                                o_ok[r] = (double)k0;
                            }
                        }
                    }
                }
                for (size_t r = 0; r < nrow; r++) {
                    double *pkf = TRK(w, P, r, top ? T_PKT : T_PKB), *kkf = TRK(w, P, r, top ? T_KT : T_KB);
                    double out = o_out[r];
                    if (rainflow && (size_t)o_bk[r] < K) w->hist[(r * 2 * P + (size_t)top * P + i) * K + (size_t)o_bk[r]] = out;
                    pkf[i] = out;
                    kkf[i] = o_ok[r];
                    if (out > w->rowmax[r]) {
                        w->rowmax[r] = out;
                        w->rowstep[r] = (long)o_ok[r];
                    }
                }
            }
        }
    for (size_t r = 0; r < nrow && p->opt.deflection; r++) {
        const double *pw = TRK(w, P, r, T_PKW);
        double wm = -HUGE_VAL;
        for (size_t i = 0; i < P; i++) wm = pw[i] > wm ? pw[i] : wm;
        w->wmax[r] = wm;
    }
}

static double series_damage(const pd_damage_plan *p, pd_damage_workspace *w, const double *x, size_t n)
{
    size_t nc = 0;
    pd_rainflow_count(x, n, w->rfwork, w->cyc, &nc, NULL, NULL);
    double d = 0.0;
    for (size_t c = 0; c < nc; c++) d += pd_fatigue_damage(&p->opt.fatigue, w->cyc[c].max / p->mr, w->cyc[c].count);
    return d;
}

/* Summary of rows [r0, r0 + nr) of the chunk with the per-point damage dp. */
static void summarize(const pd_damage_plan *p, const pd_damage_workspace *w, size_t r0, size_t nr, const double *dp,
                      pd_damage_summary *s)
{
    size_t P = p->P;
    memset(s, 0, sizeof *s);
    s->critical_point = -1;
    double best = 0.0, tot = 0.0;
    for (size_t i = 0; i < P; i++) {
        if (dp[i] > best) {
            best = dp[i];
            s->critical_point = (long)i;
        }
        tot += dp[i];
        s->region[p->region[i] - 1] += dp[i];
    }
    s->damage_per_pass = best;
    s->damage_total = tot;
    s->peak_stress_pa = -HUGE_VAL;
    s->peak_point = -1;
    s->peak_deflection_m = p->opt.deflection ? -HUGE_VAL : NAN;
    for (size_t r = r0; r < r0 + nr; r++) {
        if (w->rowmax[r] > s->peak_stress_pa) {
            s->peak_stress_pa = w->rowmax[r];
            s->peak_position_m = (double)w->rowstep[r] * p->dstep;
            const double *b = TRK(w, P, r, T_PKB), *t = TRK(w, P, r, T_PKT);
            for (size_t i = 0; i < P; i++) {
                if (b[i] == w->rowmax[r]) {
                    s->peak_point = (long)i;
                    s->peak_surface = 0;
                    break;
                }
                if (t[i] == w->rowmax[r]) {
                    s->peak_point = (long)i;
                    s->peak_surface = 1;
                    break;
                }
            }
        }
        if (p->opt.deflection && w->wmax[r] > s->peak_deflection_m) s->peak_deflection_m = w->wmax[r];
    }
}

static void tap_step(const pd_damage_plan *p, const pd_damage_workspace *w, const chunk *c, size_t k, size_t Cs)
{
    /* recompute the tapped row's responses (the kernel keeps them in registers) */
    size_t P = p->P, R = p->R, C = Cs;
    const double *fr = w->F + c->tap_row * c->g->C;
    if (c->t_pos) c->t_pos[k] = (double)k * p->dstep;
    for (size_t i = 0; i < P; i++) {
        double a[4] = { 0.0, 0.0, 0.0, 0.0 };
        for (size_t cc = 0; cc < C; cc++)
            for (size_t q = 0; q < p->nq; q++)
                a[q] += fr[cc] * w->G[PD_DMG_AVX ? ((i / LB * C + cc) * p->nq + q) * LB + i % LB : cc * R + q * P + i];
        double xb = p->s0b[i] + a[0], yb = p->s0b[P + i] + a[1], zb = p->s0b[2 * P + i] + a[2];
        double xt = p->s0t[i] - a[0], yt = p->s0t[P + i] - a[1], zt = p->s0t[2 * P + i] - a[2];
        if (c->t_bottom) {
            double *d = c->t_bottom + (k * P + i) * 3;
            d[0] = xb;
            d[1] = yb;
            d[2] = zb;
        }
        if (c->t_pb) pd_slab_principal(xb, yb, zb, &c->t_pb[k * P + i], NULL);
        if (c->t_pt) pd_slab_principal(xt, yt, zt, &c->t_pt[k * P + i], NULL);
        if (c->t_w) c->t_w[k * P + i] = p->opt.deflection ? a[3] : NAN;
    }
}

static int run_chunk(const chunk *c, pd_damage_result *results, double *point_dyn, double *point_static,
                     pd_damage_accum *acc)
{
    const pd_damage_plan *p = c->p;
    pd_damage_workspace *w = c->w;
    const pd_damage_batch *b = c->b;
    const run_geo *g = c->g;
    size_t P = p->P, nb = c->nb, npass = g->npass, C = g->C, A = g->A, K = g->K;
    size_t nrow = nb * (npass + 1), ndyn = nb * npass;
    int rainflow = p->opt.cycles == PD_CYCLES_RAINFLOW;
    int rc = ws_reserve(w, nrow, C, K, rainflow);
    if (rc) return rc;
    /* tracking arrays of the axles this vehicle has (owner slots of axles >= A would never be read) */
    w->ntrk = (size_t)T_OWN + 4 * A;
    const size_t nbk = (P + LB - 1) / LB; /* AVX kernel: blocks of LB points */
#if PD_DMG_AVX
    (void)build_G; /* the portable kernel: compiled (and warned about) everywhere, used without AVX */
    (void)row_kernel;
#endif
    if (PD_DMG_AVX) {
        /* the condition stress in blocks, from the plan at every chunk: a refresh or a condition
         * switch of the plan (plan_update.c) keeps its workspaces */
        for (size_t i = 0; i < P; i++)
            for (size_t q = 0; q < 3; q++) {
                w->s0k[((i / LB) * 6 + q) * LB + i % LB] = p->s0b[q * P + i];
                w->s0k[((i / LB) * 6 + 3 + q) * LB + i % LB] = p->s0t[q * P + i];
            }
        w->wt_row = (4 * A + 1) * nbk * LB;
        for (size_t r = 0; r < nrow; r++) {
            double *t = w->wt + r * w->wt_row;
            for (size_t ab = 0; ab < A * nbk; ab++)
                for (size_t q = 0; q < 4 * LB; q++) t[ab * 4 * LB + q] = q < 2 * LB ? -HUGE_VAL : 0.0;
            for (size_t i = 0; i < nbk * LB; i++) t[4 * A * nbk * LB + i] = -HUGE_VAL;
        }
    }
    for (size_t r = 0; r < nrow; r++) {
        for (int t = 0; t < (int)w->ntrk; t++) {
            double *a = TRK(w, P, r, t), v = (t == T_KB || t == T_KT) ? 0.0 : -HUGE_VAL;
            for (size_t i = 0; i < P; i++) a[i] = v;
        }
        size_t hi = r < ndyn ? r / (npass ? npass : 1) : r - ndyn;
        w->row_h[r] = (long)c->hist[hi];
        w->row_pass[r] = r < ndyn ? (long)(r % npass) : -1;
        w->row_mu[r] = c->mu[hi];
        w->rowmax[r] = -HUGE_VAL;
        w->wmax[r] = -HUGE_VAL;
        w->rowstep[r] = -1;
    }
    long gi[PD_MAX_AXLES], fi[PD_MAX_AXLES];
    double gw[PD_MAX_AXLES][4], fw[PD_MAX_AXLES][4];
    long fsd[PD_MAX_AXLES][4], fsm[PD_MAX_AXLES][4];
    double tk = 0.0, trows = 0.0;
    size_t ord[PD_MAX_AXLES]; /* axles by descending offset (ascending position) */
    for (size_t a = 0; a < A; a++) ord[a] = a;
    for (size_t a = 1; a < A; a++)
        for (size_t q = a; q > 0 && b->axle_offset_m[ord[q]] > b->axle_offset_m[ord[q - 1]]; q--) {
            size_t t = ord[q];
            ord[q] = ord[q - 1];
            ord[q - 1] = t;
        }
    for (size_t k = 0; k < K; k++) {
        for (size_t a = 0; a < A; a++) {
            double x = (double)k * p->dstep - b->axle_offset_m[a];
            grid_pos(x, p->dsi, &gi[a], gw[a]);
            grid_pos(x, p->ds, &fi[a], fw[a]);
            for (int q = 0; q < 4; q++) station_split(g, fi[a] - 1 + q, &fsd[a][q], &fsm[a][q]);
        }
        double tr0 = now_s();
        size_t on[PD_MAX_AXLES], non = 0;
        for (size_t a = 0; a < A; a++)
            if (axle_on(p, gi[a], gw[a])) on[non++] = a;
        const size_t Cs = non * g->nside; /* columns of this step */
#if PD_DMG_AVX
        build_G_avx(p, g, c->j, gi, (const double(*)[4])gw, on, non, w->G);
#else
        build_G(p, g, c->j, gi, (const double(*)[4])gw, on, non, w->G);
#endif
        /* F: dynamic rows (history i, pass) then static rows. Per (pass, axle) the stencil's
         * force elements (station_offset: the same for every history) are found once; each
         * history then sums its terms in stencil order from 0.0, skipping zero weights: the
         * operations of the per-history form, so the same bits. */
        for (size_t pass = 0; pass < npass; pass++)
            for (size_t qa = 0; qa < non; qa++) {
                size_t a = on[qa], off[4];
                double wq[4];
                int nt = 0;
                for (int q = 0; q < 4; q++) {
                    if (fw[a][q] == 0.0) continue;
                    off[nt] = station_offset(g, pass, a, fsd[a][q], fsm[a][q]);
                    wq[nt++] = fw[a][q];
                }
                for (size_t i = 0; i < nb; i++) {
                    const double *fh = b->forces_n[c->hist[i]];
                    double f = 0.0, mu = c->mu[i];
                    for (int t = 0; t < nt; t++) f += wq[t] * fh[off[t]];
                    double *fr = w->F + (i * npass + pass) * C;
                    if (g->nside == 1) fr[qa] = f;
                    else {
                        fr[2 * qa] = (1.0 - mu) * f;
                        fr[2 * qa + 1] = mu * f;
                    }
                }
            }
        for (size_t i = 0; i < nb; i++) {
            size_t h = c->hist[i];
            double mu = c->mu[i];
            double *fs = w->F + (ndyn + i) * C;
            for (size_t qa = 0; qa < non; qa++) {
                double f = b->static_n[h * A + on[qa]];
                if (g->nside == 1) fs[qa] = f;
                else {
                    fs[2 * qa] = (1.0 - mu) * f;
                    fs[2 * qa + 1] = mu * f;
                }
            }
        }
        /* owner slots: slot s is the axle with the s-th largest offset (ascending position); it
         * owns the points (ascending x) nearer to it than to its neighbours */
        size_t sg[PD_MAX_AXLES + 1];
        sg[0] = 0;
        for (size_t q = 0; q + 1 < A; q++) {
            double mid = (double)k * p->dstep - 0.5 * (b->axle_offset_m[ord[q]] + b->axle_offset_m[ord[q + 1]]);
            size_t lo = sg[q], hi = P;
            while (lo < hi) {
                size_t md = (lo + hi) / 2;
                if (p->px[md] < mid) lo = md + 1;
                else hi = md;
            }
            sg[q + 1] = lo;
        }
        sg[A] = P;
#if PD_DMG_AVX
        /* owners of each block's first and last point */
        size_t *blo = w->bown, *bhi = w->bown + nbk;
        for (size_t bk = 0; bk < nbk; bk++) {
            size_t i1 = (bk + 1) * LB < P ? (bk + 1) * LB : P;
            blo[bk] = owner_of(sg, bk * LB);
            bhi[bk] = owner_of(sg, i1 - 1);
        }
#endif
        double t0 = now_s();
        trows += t0 - tr0;
#if PD_DMG_AVX
        for (size_t r = 0; r < nrow; r += 2) {
            size_t nr = nrow - r < 2 ? nrow - r : 2;
            row_kernel_avx(p, w, r, nr, k, C, Cs, rainflow, A, sg, blo, bhi);
            for (size_t u = 0; u < nr && rainflow; u++) {
                double *hb = w->hist + (r + u) * 2 * P * K;
                const double *sv = w->buf + u * 2 * nbk * LB;
                for (size_t i = 0; i < P; i++) {
                    hb[i * K + k] = sv[i];
                    hb[(P + i) * K + k] = sv[nbk * LB + i];
                }
            }
        }
#else
        for (size_t r = 0; r < nrow; r++) row_kernel(p, w, r, k, K, C, Cs, rainflow, A, sg);
#endif
        tk += now_s() - t0;
        if (c->tap) tap_step(p, w, c, k, Cs);
        w->st.flops += (double)nrow * flops_row_step(p, Cs);
    }
    w->st.seconds_gemm += tk;
    w->st.seconds_rows += trows;
    if (PD_DMG_AVX) /* the AVX kernel's tracking into the TRK arrays */
        for (size_t r = 0; r < nrow; r++) {
            const double *t = w->wt + r * w->wt_row;
            for (size_t a = 0; a < A; a++)
                for (int q = 0; q < 4; q++) {
                    double *d = TRK(w, P, r, T_O(a, q));
                    for (size_t i = 0; i < P; i++) d[i] = t[((a * nbk + i / LB) * 4 + (size_t)q) * LB + i % LB];
                }
            if (p->opt.deflection) {
                double *d = TRK(w, P, r, T_PKW);
                for (size_t i = 0; i < P; i++) d[i] = t[4 * A * nbk * LB + i];
            }
        }
    double tp0 = now_s();
    polish_rows(p, w, b, g, c->j, nrow, rainflow);
    w->st.seconds_refine += now_s() - tp0;
    /* damage per row and point */
    for (size_t r = 0; r < nrow; r++) {
        double *d = w->dmg + r * P;
        if (!rainflow) {
            const double *pb = TRK(w, P, r, T_PKB), *pt = TRK(w, P, r, T_PKT);
            for (size_t i = 0; i < P; i++) {
                double db = fatigue_damage1(&p->opt.fatigue, pb[i] / p->mr);
                double dt = fatigue_damage1(&p->opt.fatigue, pt[i] / p->mr);
                d[i] = db > dt ? db : dt;
            }
        } else {
            const double *hr = w->hist + r * 2 * P * K;
            for (size_t i = 0; i < P; i++) {
                double db = series_damage(p, w, hr + i * K, K), dt = series_damage(p, w, hr + (P + i) * K, K);
                d[i] = db > dt ? db : dt;
            }
        }
    }
    /* per history: means over slab passes, summaries, outputs */
    for (size_t i = 0; i < nb; i++) {
        size_t h = c->hist[i];
        size_t srow = ndyn + i;
        const double *dstat = w->dmg + srow * P;
        for (size_t q = 0; q < P; q++) w->dsp[q] = dstat[q];
        if (npass) {
            for (size_t q = 0; q < P; q++) {
                double s = 0.0;
                for (size_t pass = 0; pass < npass; pass++) s += w->dmg[(i * npass + pass) * P + q];
                w->dp[q] = s / (double)npass;
            }
        } else {
            for (size_t q = 0; q < P; q++) w->dp[q] = w->dsp[q];
        }
        pd_damage_result res;
        summarize(p, w, srow, 1, w->dsp, &res.static_load);
        if (npass) summarize(p, w, i * npass, npass, w->dp, &res.dynamic);
        else res.dynamic = res.static_load;
        double sd = res.static_load.damage_per_pass, dd = res.dynamic.damage_per_pass;
        res.dynamic_to_static = sd > 0.0 ? dd / sd : NAN;
        res.equivalency_factor = p->std_damage > 0.0 ? dd / p->std_damage : NAN;
        res.equivalency_factor_static = p->std_damage > 0.0 ? sd / p->std_damage : NAN;
        if (results) results[h] = res;
        if (point_dyn) memcpy(point_dyn + h * P, w->dp, P * sizeof *w->dp);
        if (point_static) memcpy(point_static + h * P, w->dsp, P * sizeof *w->dsp);
        if (acc && (rc = pd_damage_accum_add(acc, w->dp, w->dsp, &res)) != PD_OK) return rc;
    }
    return PD_OK;
}

/* Wander bracket of an offset: o_j <= o < o_j+1 (clamped to the grid) and the weight mu. */
static size_t bracket(const pd_damage_plan *p, double o, double *mu)
{
    *mu = 0.0;
    if (p->nw < 2) return 0;
    const double *off = p->opt.wander_m;
    if (!isfinite(o)) o = 0.0;
    if (o < off[0]) o = off[0];
    if (o > off[p->nw - 1]) o = off[p->nw - 1];
    size_t j = 0;
    while (j + 2 < p->nw && o >= off[j + 1]) j++;
    *mu = (o - off[j]) / (off[j + 1] - off[j]);
    return j;
}

static int check_batch(const pd_damage_plan *p, const pd_damage_batch *b, const run_geo *g)
{
    if (!b->static_n) return pd_error(p->ctx, PD_ERR_INVALID, "damage execute: static axle loads are required");
    for (size_t i = 0; i < b->n * g->A; i++)
        if (!isfinite(b->static_n[i]) || b->static_n[i] < 0.0)
            return pd_error(p->ctx, PD_ERR_INVALID, "damage execute: static load %zu is %g N", i, b->static_n[i]);
    if (b->forces_n) {
        size_t nf = g->slabs * g->A * g->ns;
        for (size_t h = 0; h < b->n; h++) {
            if (!b->forces_n[h]) return pd_error(p->ctx, PD_ERR_INVALID, "damage execute: forces of history %zu missing", h);
            for (size_t q = 0; q < nf; q++)
                if (!isfinite(b->forces_n[h][q]))
                    return pd_error(p->ctx, PD_ERR_INVALID, "damage execute: history %zu has a non-finite force", h);
        }
    }
    return PD_OK;
}

pd_status pd_damage_execute(const pd_damage_plan *p, pd_damage_workspace *w, const pd_damage_batch *b,
                            pd_damage_result *results, double *point_dyn, double *point_static, pd_damage_accum *acc)
{
    if (!p || !w || !b || w->p != p) return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "damage execute: bad arguments");
    if (b->n == 0) return PD_OK;
    double t0 = now_s();
    run_geo g;
    int rc = batch_geometry(p, b, &g, 1);
    if (rc || (rc = check_batch(p, b, &g)) != PD_OK) return rc;
    size_t dummy = w->cap_n;
    if (grow(w->ctx, (void **)&w->order, &dummy, b->n, sizeof *w->order)) return PD_ERR_NOMEM;
    dummy = w->cap_n;
    if (grow(w->ctx, (void **)&w->mu, &dummy, b->n, sizeof *w->mu)) return PD_ERR_NOMEM;
    w->cap_n = dummy;
    size_t nbr = p->nw > 1 ? p->nw - 1 : 1;
    size_t rows_target = p->opt.cycles == PD_CYCLES_RAINFLOW ? ROWS_RAINFLOW : ROWS_PEAKS;
    size_t per_chunk = rows_target / (g.npass + 1);
    if (per_chunk < 1) per_chunk = 1;
    for (size_t j = 0; j < nbr && rc == PD_OK; j++) {
        size_t cnt = 0;
        for (size_t h = 0; h < b->n; h++) {
            double mu;
            if (bracket(p, b->wander_m ? b->wander_m[h] : 0.0, &mu) != j) continue;
            w->order[cnt] = h;
            w->mu[cnt] = mu;
            cnt++;
        }
        for (size_t c0 = 0; c0 < cnt && rc == PD_OK; c0 += per_chunk) {
            chunk c = { p, w, b, &g, j, w->order + c0, w->mu + c0, cnt - c0 < per_chunk ? cnt - c0 : per_chunk, 0, 0,
                        NULL, NULL, NULL, NULL, NULL };
            rc = run_chunk(&c, results, point_dyn, point_static, acc);
        }
    }
    w->st.histories += (double)b->n;
    w->st.seconds += now_s() - t0;
    return rc;
}

size_t pd_damage_history_steps(const pd_damage_plan *p, const pd_damage_batch *b)
{
    run_geo g;
    if (!p || !b || batch_geometry(p, b, &g, 0)) return 0;
    return g.K;
}

pd_status pd_damage_history(const pd_damage_plan *p, pd_damage_workspace *w, const pd_damage_batch *b, size_t h, long pass,
                            double *position_m, double *bottom_pa, double *principal_bottom_pa, double *principal_top_pa,
                            double *deflection_m)
{
    if (!p || !w || !b || w->p != p || h >= b->n || !b->static_n)
        return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "damage history: bad arguments");
    run_geo g;
    int rc = batch_geometry(p, b, &g, 1);
    if (rc || (rc = check_batch(p, b, &g)) != PD_OK) return rc;
    if (pass < -1 || (pass >= 0 && (size_t)pass >= g.npass))
        return pd_error(p->ctx, PD_ERR_INVALID, "damage history: slab pass %ld of %zu", pass, g.npass);
    size_t hh = h;
    double mu;
    size_t jh = bracket(p, b->wander_m ? b->wander_m[h] : 0.0, &mu);
    chunk c = { p, w, b, &g, jh, &hh, &mu, 1, 1, pass >= 0 ? (size_t)pass : g.npass, position_m, bottom_pa,
                principal_bottom_pa, principal_top_pa, deflection_m };
    return run_chunk(&c, NULL, NULL, NULL, NULL);
}
