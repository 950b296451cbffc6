/* pavedyn benchmark — issue 11's floor: the executed work of the simd vehicle kernel for the
 * default study, the machine's achievable rates, the host-side shares (bench/floor; not a test).
 *
 *   bench_floor count [N]        N realizations (default 400) of the embedded default study on the
 *                                simd backend, one thread, every block run twice: by the shipped
 *                                kernel entry pd_cpu_veh_block_K and by the counted copy of the same
 *                                source (floor_count_kernel.c); the two must agree bit for bit
 *                                (state, recording state, station forces: exit 1 otherwise). Prints
 *                                per vehicle type the lane loops' iteration counts, the footprint
 *                                springs evaluated (those the block-uniform contact bound skips
 *                                excluded), the exps and the executed operations per pass: mul,
 *                                add (+ and -), div, sqrt, exp, and the other floating-point
 *                                operations (compare, select, min/max, abs, floor, conversions).
 *   bench_floor rates [S]        throughput of vectorized non-FMA multiply+add, add, mul, div, sqrt
 *                                and of the footprint-spring mix on 1 and 2 threads, S seconds each
 *                                (default 1), beside OpenBLAS DGEMM (n = 1024) in the same run
 *                                (floor_rates.c).
 *   bench_floor host [N]         the host side of a fleet run: road synthesis (pd_fleet_road) per
 *                                realization in thread CPU time, and pd_fleet_run's wall and kernel
 *                                time on 1 and 2 threads for N realizations (default 400).
 *
 * The operations of each lane loop (SITES below) are counted from the kernel source by hand, one
 * entry per loop, found by the loop's function and a piece of its text; a loop that ran and has no
 * entry, or an entry that matches twice, stops the program (so an edit of kernels/ cannot be
 * miscounted silently). The scalar (per-block, not per-lane) operations are counted from the loop
 * counts that bracket them (see scalar_ops). Results: bench/RESULTS.md, section "floor".
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pavedyn/pavedyn.h"
#include "pd_batch_cpu.h"
#include "pd_batch_internal.h"
#include "pd_batch_launch.h"
#include "pd_batch_variants.h"
#include "pd_batch_vehicle.h"
#include "floor_count.h"
#include "floor_rates.h"

#ifndef PD_FLOOR_KERNEL_DIR
#error "PD_FLOOR_KERNEL_DIR: the kernels/ directory (bench/CMakeLists.txt)"
#endif

_Static_assert(PD_BV_NVARIANTS == 3, "bench_floor knows three kernel variants (kernels/pd_batch_variants.h)");

#define NTYPE 3

static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double process_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double wall_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---------------------------------------------------------------- lane-loop counters
 * One process-wide table (the counting run is one thread): key (file, line) of a PD_VEH_LANES loop,
 * entries per vehicle type. cur_type: the type of the block being counted. */
#define HT 4096
typedef struct {
    const char *file;
    int line;
    double n[NTYPE];
} hit_entry;
static hit_entry hits[HT];
static int cur_type;

void floor_hit(const char *file, int line)
{
    uint64_t h = ((uint64_t)(uintptr_t)file >> 3) * 0x9E3779B97F4A7C15ull ^ (uint64_t)line * 2654435761ull;
    for (size_t k = (size_t)(h % HT);; k = (k + 1) % HT) {
        hit_entry *e = &hits[k];
        if (e->file == file && e->line == line) {
            e->n[cur_type] += 1.0;
            return;
        }
        if (!e->file) {
            e->file = file;
            e->line = line;
            e->n[cur_type] = 1.0;
            return;
        }
    }
}

/* ---------------------------------------------------------------- operations of each lane loop
 * Per lane iteration, counted from the source (the kernels/ headers) with exp as a call (its own operations:
 * EXP_* below). add counts + and -, other: compare, select, fmin/fmax, fabs, unary minus, floor,
 * conversions. must: text in the loop's statement; not: text it must not contain. */
typedef struct {
    const char *fn, *must, *not_;
    double mul, add, div, sqrt, exp, other;
} site_ops;

static const site_ops SITES[] = {
    /* vehicle_space.h */
    { "pd_space_measure_shared_block", "base[l] = dc0[l] - z_axle[l]", NULL, 0, 1, 0, 0, 0, 0 },
    /* the footprint spring that the contact bound did not skip: z1 - z0, f *, z0 +, + base, - hj,
     * (d > 0 ? d : 0), w *, sum += */
    { "pd_space_measure_shared_block", "sum[l] += w * PD_SELECT", "dm", 2, 5, 0, 0, 0, 2 },
    /* the general form (index clamps, the max chain): + dm select, mx compare + select */
    { "pd_space_measure_shared_block", "mx[l] = PD_SELECT(dm", NULL, 2, 5, 0, 0, 0, 6 },
    { "pd_space_measure_shared_block", "delta[l] = ts[PD_TS_WSUM]", NULL, 2, 1, 0, 0, 0, 2 },
    { "pd_space_measure_lanes_block", "xa0[l] = xs0 -", NULL, 0, 3, 0, 0, 0, 1 },
    { "pd_space_measure_lanes_block", "pd_space_spring(xa0[l]", NULL, 4, 9, 0, 0, 0, 14 },
    { "pd_space_measure_lanes_block", "delta[l] = ts[PD_TS_WSUM]", NULL, 2, 1, 0, 0, 0, 2 },
    { "pd_space_dt_block", "dt[l] = dx /", NULL, 0, 0, 1, 0, 0, 0 },
    { "pd_space_init_block", "vp[k][l] = x[(PD_VS_V", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_space_init_block", "x[PD_VS_X * xs + l] = xs0", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_space_init_block", "x[(PD_VS_A + k) * xs + l] = acc[k][l]", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_space_step_block", "hh[l] = PD_R(0.5) * dt[l]", NULL, 1, 0, 0, 0, 0, 0 },
    /* drift: q += dt v, vp = v + hh a */
    { "pd_space_step_block", "x[(PD_VS_Q + q) * xs + l] += dt[l]", NULL, 2, 2, 0, 0, 0, 0 },
    { "pd_space_step_block", "x[PD_VS_X * xs + l] = xn", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_space_step_block", "x[(PD_VS_A + q) * xs + l] = acc[q][l]", NULL, 0, 0, 0, 0, 0, 0 },
    /* vehicle_step.h */
    { "pd_veh_leaf_forces_block", "qf[k][l] = par[(PD_VP_QG", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_veh_leaf_forces_block", "d[l] = par[(lp + PD_VL_D0)", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_veh_leaf_forces_block", "d[l] += par[(jl + k)", NULL, 1, 1, 0, 0, 0, 0 },
    /* exp(-|d - d_prev| inv_beta): -, fabs, unary -, *, exp */
    { "pd_veh_leaf_forces_block", "ex[l] = pd_leaf_decay", NULL, 1, 1, 0, 0, 1, 2 },
    /* pd_leaf_force_e (6 mul, 11 add, up: compare + select) and the two commits (1 mul, 2 add each) */
    { "pd_veh_leaf_forces_block", "pd_leaf_force_e(d[l]", NULL, 8, 15, 0, 0, 0, 2 },
    { "pd_veh_leaf_forces_block", "qf[k][l] -= f[l] * par[(jl", NULL, 1, 1, 0, 0, 0, 0 },
    { "pd_veh_axle_begin_block", "z[l] = PD_R(0.0)", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_veh_axle_begin_block", "z[l] += par[(jt + k)", NULL, 1, 1, 0, 0, 0, 0 },
    /* fs * pd_tire_table: select, * inv_step, floor, two clamps, cvt, u - fl, t0 + f (t1 - t0) */
    { "pd_veh_axle_end_block", "f[l] = fs_[l] * pd_tire_table", NULL, 3, 3, 0, 0, 0, 8 },
    { "pd_veh_axle_end_block", "fout[a * fs + l] = f[l]", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_veh_axle_end_block", "qf[k][l] += f[l] * par[(jt", NULL, 1, 1, 0, 0, 0, 0 },
    { "pd_veh_damp_acc_block", "r[l] = PD_R(0.0)", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_veh_damp_acc_block", "r[l] += par[(jd + k)", NULL, 1, 1, 0, 0, 0, 0 },
    { "pd_veh_damp_acc_block", "r[l] *= par[(PD_VP_CD", NULL, 1, 0, 0, 0, 0, 0 },
    { "pd_veh_damp_acc_block", "qf[k][l] -= r[l] * par[(jd", NULL, 1, 1, 0, 0, 0, 0 },
    { "pd_veh_damp_acc_block", "acc[rr][l] = PD_R(0.0)", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_veh_damp_acc_block", "acc[rr][l] += par[(PD_VP_MINV", NULL, 1, 1, 0, 0, 0, 0 },
    { "pd_veh_kick_lanes_block", "x[(PD_VS_V + k) * xs + l] += h[l]", NULL, 1, 1, 0, 0, 0, 0 },
    { "pd_veh_kick_lanes_block", "r[l] = PD_R(0.0)", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_veh_kick_lanes_block", "r[l] += par[(jf + k)", NULL, 1, 1, 0, 0, 0, 0 },
    /* lim = h tau; clamp(r inv_w, -lim, lim): 2 mul, unary -, fmax, fmin */
    { "pd_veh_kick_lanes_block", "pd_real lim = h[l]", NULL, 2, 0, 0, 0, 0, 3 },
    { "pd_veh_kick_lanes_block", "x[(PD_VS_V + k) * xs + l] -= par[(gf", NULL, 1, 1, 0, 0, 0, 0 },
    /* pd_batch_vehicle.h */
    /* a station crossed: live compare, fp + t (f - fp), index select */
    { "pd_bv_record_axle_shared", "P[l * pstride + PD_SELECT(live", NULL, 1, 2, 0, 0, 0, 2 },
    /* in the window: w select, d = f - F_static, S1 += w d, S2 += w d d, cnt += w, max */
    { "pd_bv_record_axle_shared", "rs[(PD_BR_S1 + a)", NULL, 3, 4, 0, 0, 0, 5 },
    { "pd_bv_record_axle_shared", "rs[(PD_BR_FPREV + a) * xs + l] = fout", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_bv_after_step", "pd_bv_record_axle(a, sv", NULL, 11, 16, 2, 0, 0, 20 },
    { "pd_bv_after_step", "pd_bv_record_end(x + l", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_bv_after_step", "bad[l] = PD_R(0.0)", NULL, 0, 0, 0, 0, 0, 0 },
    { "pd_bv_after_step", "fabs(fout[a * xs + l])", NULL, 0, 0, 0, 0, 0, 3 },
    { "pd_bv_after_step", "fabs(x[(PD_VS_Q + k)", NULL, 0, 0, 0, 0, 0, 3 },
    { "pd_bv_after_step", "pd_real div = rs[PD_BR_DIV", NULL, 0, 0, 0, 0, 0, 6 },
    { "pd_bv_run_block", "pd_bv_begin(x + l", NULL, 0, 0, 0, 0, 0, 0 },
};
#define NSITES (sizeof SITES / sizeof SITES[0])

/* pd_exp (kernels/pd_exp.h): x / ln2 + 1/2, the two-constant reduction, 13 Horner steps, two
 * scale factors; two clamps, floor, cvt, the NaN select */
#define EXP_MUL 18.0
#define EXP_ADD 16.0
#define EXP_OTHER 8.0

/* ---------------------------------------------------------------- kernel source lookup */
typedef struct {
    char name[64];
    char *text;     /* whole file */
    char **line;    /* line starts (1-based) */
    int nlines;
} src_file;
static src_file srcs[8];
static int nsrcs;

static src_file *source_of(const char *path)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    for (int i = 0; i < nsrcs; i++)
        if (!strcmp(srcs[i].name, base)) return &srcs[i];
    if (nsrcs == 8) return NULL;
    char full[512];
    snprintf(full, sizeof full, "%s/%s", PD_FLOOR_KERNEL_DIR, base);
    FILE *fp = fopen(full, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    src_file *s = &srcs[nsrcs];
    s->text = malloc((size_t)n + 1);
    s->line = malloc(((size_t)n + 2) * sizeof *s->line);
    if (!s->text || !s->line || fread(s->text, 1, (size_t)n, fp) != (size_t)n) {
        fclose(fp);
        return NULL;
    }
    fclose(fp);
    s->text[n] = '\0';
    snprintf(s->name, sizeof s->name, "%s", base);
    s->nlines = 0;
    s->line[++s->nlines] = s->text;
    for (long i = 0; i < n; i++)
        if (s->text[i] == '\n') {
            s->text[i] = '\0';
            if (i + 1 < n) s->line[++s->nlines] = s->text + i + 1;
        }
    nsrcs++;
    return s;
}

/* The statement of the lane loop at `line` (the loop body: up to the first ';' when it has no
 * braces, else to the matching brace) into buf, and the name of the PD_FN function around it. */
static int loop_text(src_file *s, int line, char *buf, size_t len, char *fn, size_t fnlen)
{
    buf[0] = '\0';
    fn[0] = '\0';
    for (int k = line; k >= 1; k--) {
        const char *p = strstr(s->line[k], "PD_FN ");
        if (p == s->line[k]) {
            const char *b = strchr(p, '(');
            const char *a = b;
            while (a > p && a[-1] != ' ' && a[-1] != '*') a--;
            snprintf(fn, fnlen, "%.*s", (int)(b - a), a);
            break;
        }
    }
    const char *start = strstr(s->line[line], "PD_VEH_LANES");
    if (!start) return -1;
    start += strlen("PD_VEH_LANES");
    int depth = 0, braced = 0;
    size_t o = 0;
    for (int k = line; k <= s->nlines && k < line + 40; k++) {
        const char *c = k == line ? start : s->line[k];
        for (; *c; c++) {
            if (o + 2 < len) buf[o++] = *c;
            if (*c == '{') {
                depth++;
                braced = 1;
            } else if (*c == '}') {
                if (--depth == 0 && braced) goto done;
            } else if (*c == ';' && !braced && depth == 0) goto done;
        }
        if (o + 2 < len) buf[o++] = '\n';
    }
    return -1;
done:
    buf[o] = '\0';
    return 0;
}

/* ---------------------------------------------------------------- counting backend */
typedef struct {
    double passes, useful_steps, block_steps, lane_steps_exec, pad_lanes, blocks, road_lane_samples;
} type_tally;

typedef struct {
    int ndof[NTYPE];
    int ntypes;
    type_tally t[NTYPE];
    long mismatches;
} count_state;
static count_state CS;

static const pd_cpu_veh_fn SHIPPED[3] = { pd_cpu_veh_block_0, pd_cpu_veh_block_1, pd_cpu_veh_block_2 };
static const pd_cpu_veh_fn COUNTED[3] = { floor_count_block_0, floor_count_block_1, floor_count_block_2 };

static void *xalloc(size_t n)
{
    void *p = aligned_alloc(64, (n + 63) / 64 * 64);
    if (!p) {
        fprintf(stderr, "bench_floor: out of memory\n");
        exit(1);
    }
    return p;
}

static pd_status count_vehicle(pd_backend *b, pd_bv_job *job)
{
    const size_t W = (size_t)pd_cpu_veh_width_0();
    const size_t nb = (job->n + W - 1) / W;
    size_t nx = (size_t)PD_VEH_NSTATE * W, np = (size_t)PD_VEH_NPAR * W, na = (size_t)PD_BA_N * W;
    size_t nr = (size_t)PD_BR_N * W, nf = (size_t)PD_VEH_NAXLE_MAX * W, nP = job->pstride * W;
    double *x = xalloc(nx * 8), *x2 = xalloc(nx * 8), *par = xalloc(np * 8), *aux = xalloc(na * 8);
    double *rs = xalloc(nr * 8), *rs2 = xalloc(nr * 8), *fo = xalloc(nf * 8), *fo2 = xalloc(nf * 8);
    double *P = xalloc(nP * 8), *P2 = xalloc(nP * 8), *road = xalloc(job->nroad * W * 8);
    pd_status rc = PD_OK;
    job->lane_steps = 0.0;
    for (size_t blk = 0; blk < nb && !rc; blk++) {
        size_t j0 = blk * W, nl = job->n - j0 < W ? job->n - j0 : W;
        for (size_t l = 0; l < nl && !rc; l++) rc = job->prepare(job, b->ctx, j0 + l, W, l, par, x, aux, road + l, W);
        if (rc) break;
        for (size_t l = nl; l < W; l++) { /* as simd_vehicle (host/batch/be_cpu.c): pad with lane 0 */
            for (size_t q = 0; q < PD_VEH_NPAR; q++) par[q * W + l] = par[q * W];
            for (size_t q = 0; q < PD_VEH_NSTATE; q++) x[q * W + l] = x[q * W];
            for (size_t q = 0; q < PD_BA_N; q++) aux[q * W + l] = aux[q * W];
            for (size_t i = 0; i < job->nroad; i++) road[i * W + l] = road[i * W];
        }
        memset(rs, 0xff, nr * 8);
        memset(fo, 0xff, nf * 8);
        memset(P, 0xff, nP * 8);
        memcpy(x2, x, nx * 8);
        memcpy(rs2, rs, nr * 8);
        memcpy(fo2, fo, nf * 8);
        memcpy(P2, P, nP * 8);
        double smax = 0.0, useful = 0.0;
        for (size_t l = 0; l < W; l++) smax = aux[PD_BA_NSTEPS * W + l] > smax ? aux[PD_BA_NSTEPS * W + l] : smax;
        for (size_t l = 0; l < nl; l++) useful += aux[PD_BA_NSTEPS * W + l];
        /* the vehicle type: its active DOF (non-zero diagonal of M^-1, lane 0) */
        int ndof = 0, ty = -1;
        for (int k = 0; k < PD_VEH_NDOF_MAX; k++) ndof += par[(PD_VP_MINV + k * PD_VEH_NDOF_MAX + k) * W] != 0.0;
        for (int t = 0; t < CS.ntypes; t++)
            if (CS.ndof[t] == ndof) ty = t;
        if (ty < 0) {
            fprintf(stderr, "bench_floor: a block of %d DOF matches no vehicle type\n", ndof);
            exit(1);
        }
        pd_bv_launch a;
        memset(&a, 0, sizeof a);
        a.n = (int)W;
        a.W = (int)W;
        a.par = par;
        a.aux = aux;
        a.tire = job->tire;
        a.tire_n = job->tire_n;
        a.road = road;
        a.rls = (int)job->nroad;
        a.pstride = (int)job->pstride;
        a.g = job->g;
        a.nsteps = (long)smax;
        pd_bv_launch a2 = a;
        a2.x = x2;
        a2.rs = rs2;
        a2.fout = fo2;
        a2.P = P2;
        SHIPPED[job->variant](&a2);
        a.x = x;
        a.rs = rs;
        a.fout = fo;
        a.P = P;
        cur_type = ty;
        COUNTED[job->variant](&a);
        if (memcmp(x, x2, nx * 8) || memcmp(rs, rs2, nr * 8) || memcmp(P, P2, nP * 8) || memcmp(fo, fo2, nf * 8))
            CS.mismatches++;
        type_tally *tt = &CS.t[ty];
        tt->passes += (double)nl;
        tt->useful_steps += useful;
        tt->block_steps += smax;
        tt->lane_steps_exec += smax * (double)W;
        tt->pad_lanes += (double)(W - nl);
        tt->blocks += 1.0;
        tt->road_lane_samples += (double)job->nroad * (double)W;
        job->lane_steps += useful;
        for (size_t l = 0; l < nl && !rc; l++) rc = job->finish(job, b->ctx, j0 + l, W, l, rs2, P2 + l * job->pstride);
    }
    free(x), free(x2), free(par), free(aux), free(rs), free(rs2), free(fo), free(fo2), free(P), free(P2), free(road);
    return rc;
}

/* The lane-loop count of the site whose function is fn and whose text contains must, type t. */
typedef struct {
    const site_ops *op;
    const char *file;
    int line;
    double n[NTYPE];
} site_count;

static double site_n(const site_count *sc, int nsc, const char *fn, const char *must, int t)
{
    double n = 0.0;
    for (int i = 0; i < nsc; i++)
        if (!strcmp(sc[i].op->fn, fn) && !strcmp(sc[i].op->must, must)) n += sc[i].n[t];
    return n;
}

static int cmd_count(size_t N)
{
    pd_context *ctx = NULL;
    pd_context_create(&ctx);
    pd_study *st = malloc(sizeof *st);
    if (!st || pd_study_load_default(ctx, st, NULL, 0)) {
        fprintf(stderr, "study: %s\n", pd_context_last_error(ctx));
        return 1;
    }
    pd_backend_config bc;
    pd_backend_config_default(&bc);
    bc.kind = PD_BACKEND_SIMD;
    bc.threads = 1;
    pd_backend *be = NULL;
    pd_fleet *fl = NULL;
    size_t batch = st->batch_size > 0 && (size_t)st->batch_size < N ? (size_t)st->batch_size : N; /* the run's launches */
    if (pd_backend_create(ctx, &bc, &be) || pd_fleet_create(ctx, st, be, batch, &fl)) {
        fprintf(stderr, "fleet: %s\n", pd_context_last_error(ctx));
        return 1;
    }
    const int W = pd_cpu_veh_width_0();
    if (floor_count_width_0() != W || floor_count_width_1() != W || floor_count_width_2() != W) {
        fprintf(stderr, "bench_floor: counted kernel has %d lanes, the shipped one %d\n", floor_count_width_0(), W);
        return 1;
    }
    pd_fleet_type_info ti[NTYPE];
    CS.ntypes = st->nvehicles < NTYPE ? st->nvehicles : NTYPE;
    for (int t = 0; t < CS.ntypes; t++) {
        if (pd_fleet_type(fl, t, &ti[t])) return 1;
        CS.ndof[t] = ti[t].ndof;
        for (int u = 0; u < t; u++)
            if (CS.ndof[u] == CS.ndof[t]) {
                fprintf(stderr, "bench_floor: types %d and %d have the same DOF count\n", u, t);
                return 1;
            }
    }
    pd_backend_ops cops = *be->ops;
    cops.vehicle = count_vehicle;
    be->ops = &cops;
    double c0 = cpu_s();
    for (size_t first = 0; first < N; first += batch) {
        size_t n = N - first < batch ? N - first : batch;
        const pd_realization_result *res = NULL;
        const pd_realization *par = NULL;
        if (pd_fleet_run(fl, (uint32_t)first, n, &res, &par)) {
            fprintf(stderr, "run: %s\n", pd_context_last_error(ctx));
            return 1;
        }
    }
    double cpu = cpu_s() - c0;
    printf("bench_floor count: %zu realizations of the default study, W = %d lanes, %.1f s CPU (both kernels)\n", N,
           W, cpu);
    printf("bitwise check against the shipped pd_cpu_veh_block_K: %s (%ld blocks differ)\n",
           CS.mismatches ? "FAILED" : "identical", CS.mismatches);

    /* sites: collect, look up their text, match the table */
    site_count sc[256];
    int nsc = 0, bad = 0;
    int matched[NSITES];
    memset(matched, 0, sizeof matched);
    for (size_t k = 0; k < HT; k++) {
        if (!hits[k].file) continue;
        src_file *s = source_of(hits[k].file);
        char txt[4096], fn[64];
        if (!s || loop_text(s, hits[k].line, txt, sizeof txt, fn, sizeof fn)) {
            fprintf(stderr, "bench_floor: cannot read the loop at %s:%d\n", hits[k].file, hits[k].line);
            return 1;
        }
        const site_ops *op = NULL;
        for (size_t i = 0; i < NSITES; i++) {
            if (strcmp(SITES[i].fn, fn) || !strstr(txt, SITES[i].must) || (SITES[i].not_ && strstr(txt, SITES[i].not_)))
                continue;
            if (op) {
                fprintf(stderr, "bench_floor: %s:%d matches two site entries\n", hits[k].file, hits[k].line);
                bad = 1;
            }
            op = &SITES[i];
            matched[i]++;
        }
        if (!op) {
            fprintf(stderr, "bench_floor: no site entry for the lane loop at %s:%d (%s):\n%s\n", s->name, hits[k].line,
                    fn, txt);
            bad = 1;
            continue;
        }
        /* several (file, line) keys of one loop (string literals not merged) add up */
        int j = 0;
        for (; j < nsc; j++)
            if (sc[j].op == op && sc[j].line == hits[k].line) break;
        if (j == nsc) {
            sc[nsc].op = op;
            sc[nsc].file = s->name;
            sc[nsc].line = hits[k].line;
            memset(sc[nsc].n, 0, sizeof sc[nsc].n);
            nsc++;
        }
        for (int t = 0; t < NTYPE; t++) sc[j].n[t] += hits[k].n[t];
    }
    for (size_t i = 0; i < NSITES; i++)
        if (matched[i] > 1) {
            fprintf(stderr, "bench_floor: site entry %s / %s matches %d loops\n", SITES[i].fn, SITES[i].must, matched[i]);
            bad = 1;
        }
    if (bad) return 1;

    printf("\nlane loops (iterations = entries x %d lanes) per pass:\n%-34s %-22s %12s %12s %12s\n", W, "function",
           "site", ti[0].name, CS.ntypes > 1 ? ti[1].name : "", CS.ntypes > 2 ? ti[2].name : "");
    for (int i = 0; i < nsc; i++) {
        char where[64];
        snprintf(where, sizeof where, "%s:%d", sc[i].file, sc[i].line);
        printf("%-34s %-22s", sc[i].op->fn, where);
        for (int t = 0; t < CS.ntypes; t++) printf(" %12.1f", sc[i].n[t] * W / (CS.t[t].passes > 0 ? CS.t[t].passes : 1));
        printf("\n");
    }

    printf("\nper pass, by vehicle type (executed: every lane of a block runs the block's longest lane, "
           "padding lanes included)\n");
    double mix_tot[6] = { 0 }, mix_passes = 0.0;
    for (int t = 0; t < CS.ntypes; t++) {
        const type_tally *tt = &CS.t[t];
        if (tt->passes <= 0) continue;
        double ops[6] = { 0 }; /* mul add div sqrt exp other, lane iterations x body */
        for (int i = 0; i < nsc; i++) {
            double it = sc[i].n[t] * W;
            ops[0] += it * sc[i].op->mul;
            ops[1] += it * sc[i].op->add;
            ops[2] += it * sc[i].op->div;
            ops[3] += it * sc[i].op->sqrt;
            ops[4] += it * sc[i].op->exp;
            ops[5] += it * sc[i].op->other;
        }
        /* scalar operations (once per block, not per lane), from the loop counts around them:
         *   step: X_n = XS + n DX (1 mul, 1 add);
         *   shared measure, fast form: max of the lanes' base (W compare + select) and, per spring,
         *     the bound zc + bmax - h_j < -1e-9 (2 add, 1 compare);
         *   shared record, per axle: xa, xp, (xa - A0) / DS, fmin, fmax, floor, xst = A0 + kc DS,
         *     4 compares (crossing) + 2 (window): 2 mul, 4 add, 9 other; per crossing: t (2 add, 1 div,
         *     fmax), slab (1 add, 1 div, floor), kk (1 mul, 1 add), idx (2 mul, 2 add, 2 cvt);
         *   start of a block: the spring table (per axle and spring 2 mul, 4 add, 8 other) and the
         *     chunk maxima (per road sample and lane 3 other). */
        double bsteps = site_n(sc, nsc, "pd_space_step_block", "hh[l] = PD_R(0.5) * dt[l]", t);
        double meas = site_n(sc, nsc, "pd_space_measure_shared_block", "base[l] = dc0[l] - z_axle[l]", t);
        double gen = site_n(sc, nsc, "pd_space_measure_shared_block", "mx[l] = PD_SELECT(dm", t);
        double fast_springs = site_n(sc, nsc, "pd_space_measure_shared_block", "sum[l] += w * PD_SELECT", t);
        double fast = meas - gen / PD_TIRE_NMAX;
        double rec = site_n(sc, nsc, "pd_bv_record_axle_shared", "rs[(PD_BR_FPREV + a) * xs + l] = fout", t);
        double cross = site_n(sc, nsc, "pd_bv_record_axle_shared", "P[l * pstride + PD_SELECT(live", t);
        double lanes_meas = site_n(sc, nsc, "pd_space_measure_lanes_block", "xa0[l] = xs0 -", t);
        double blocks = tt->blocks;
        int nax = ti[t].naxles, variant = ti[t].variant;
        int bound_axles = variant == 0 ? PD_BV0_NAXLE : PD_BV1_NAXLE;
        (void)nax;
        double sc_mul = bsteps * 1 + rec * 2 + cross * 3 + blocks * bound_axles * PD_TIRE_NMAX * 2;
        double sc_add = bsteps * 1 + fast * PD_TIRE_NMAX * 2 + rec * 4 + cross * 6 + blocks * bound_axles * PD_TIRE_NMAX * 4;
        double sc_div = cross * 2;
        double sc_other = fast * (2.0 * W + PD_TIRE_NMAX) + rec * 9 + cross * 4 + blocks * bound_axles * PD_TIRE_NMAX * 8 +
                          tt->road_lane_samples * 3.0;
        double nexp = ops[4];
        double p = tt->passes;
        double lane_steps = tt->lane_steps_exec;
        double springs_eval = (fast_springs + gen) * W; /* lane-spring evaluations */
        double springs_all = meas * W * PD_TIRE_NMAX;
        printf("\n[%s] variant %d (bounds: %s), %.0f passes in %.0f blocks (%.1f padding lanes per block)\n", ti[t].name,
               variant, variant == 0 ? "6 DOF, 3 leaves, 3 axles, 3 dampers, 0 friction" : "10 DOF, 5 leaves, 5 axles, 3 dampers, 2 friction",
               p, blocks, tt->pad_lanes / blocks);
        printf("  steps per pass: useful %.1f, executed %.1f (x %.4f: lanes run their block's longest lane)\n",
               tt->useful_steps / p, lane_steps / p, lane_steps / tt->useful_steps);
        printf("  footprint springs per executed lane-step: %.2f of %d evaluated (%.1f %%; %.2f per axle of %d); "
               "skipped by the contact bound %.1f %%; general (clamped) form %.2f %% of the evaluations; "
               "per-lane form (no shared table) %.0f calls\n",
               springs_eval / lane_steps, bound_axles * PD_TIRE_NMAX, 100.0 * springs_eval / springs_all,
               springs_eval / lane_steps / bound_axles, PD_TIRE_NMAX, 100.0 * (1.0 - springs_eval / springs_all),
               springs_eval > 0 ? 100.0 * gen * W / springs_eval : 0.0, lanes_meas);
        double em = ops[0] + nexp * EXP_MUL, ea = ops[1] + nexp * EXP_ADD;
        printf("  per executed lane-step (lane loops): mul %.1f, add %.1f, div %.4f, sqrt %.0f, exp %.2f (each %g mul + "
               "%g add inside), other %.1f\n",
               ops[0] / lane_steps, ops[1] / lane_steps, ops[2] / lane_steps, ops[3] / lane_steps, nexp / lane_steps,
               EXP_MUL, EXP_ADD, ops[5] / lane_steps);
        printf("  per pass: mul %.4g, add %.4g, div %.4g, sqrt %.4g, exp %.4g -> with exp's own operations "
               "mul %.4g + add %.4g = %.4g flop (%.1f per executed lane-step, %.1f per useful step); other fp %.4g\n",
               ops[0] / p, ops[1] / p, ops[2] / p, ops[3] / p, nexp / p, em / p, ea / p, (em + ea + ops[2]) / p,
               (em + ea + ops[2]) / lane_steps, (em + ea + ops[2]) / tt->useful_steps, (ops[5] + nexp * EXP_OTHER) / p);
        printf("  scalar (per block, not per lane) per pass: mul %.4g, add %.4g, div %.4g (%.2f %% of the lane flops), "
               "other %.4g\n",
               sc_mul / p, sc_add / p, sc_div / p, 100.0 * (sc_mul + sc_add + sc_div) / (em + ea + ops[2]), sc_other / p);
        printf("  model flops of docs/batch.md: %.0f per step x %.1f useful steps = %.4g per pass\n",
               ti[t].flops_per_step, tt->useful_steps / p, ti[t].flops_per_step * tt->useful_steps / p);
        printf("  COUNT type=%s passes=%.0f useful_steps=%.2f exec_steps=%.2f springs_per_step=%.3f springs_frac=%.4f "
               "mul=%.6g add=%.6g div=%.6g sqrt=%.6g exp=%.6g exp_mul=%.6g exp_add=%.6g other=%.6g "
               "scalar_mul=%.6g scalar_add=%.6g scalar_div=%.6g model=%.6g\n",
               ti[t].name, p, tt->useful_steps / p, lane_steps / p, springs_eval / lane_steps, springs_eval / springs_all,
               ops[0] / p, ops[1] / p, ops[2] / p, ops[3] / p, nexp / p, nexp * EXP_MUL / p, nexp * EXP_ADD / p,
               (ops[5] + nexp * EXP_OTHER) / p, sc_mul / p, sc_add / p, sc_div / p,
               ti[t].flops_per_step * tt->useful_steps / p);
        mix_tot[0] += em + sc_mul;
        mix_tot[1] += ea + sc_add;
        mix_tot[2] += ops[2] + sc_div;
        mix_tot[3] += ops[3];
        mix_tot[4] += nexp;
        mix_tot[5] += ti[t].flops_per_step * tt->useful_steps;
        mix_passes += p;
    }
    printf("\nthis run's mix, per pass (lane + scalar, exp's operations included): mul %.4g, add %.4g, div %.4g, "
           "sqrt %.4g, exp %.4g; flop %.4g (model %.4g)\n",
           mix_tot[0] / mix_passes, mix_tot[1] / mix_passes, mix_tot[2] / mix_passes, mix_tot[3] / mix_passes,
           mix_tot[4] / mix_passes, (mix_tot[0] + mix_tot[1] + mix_tot[2]) / mix_passes, mix_tot[5] / mix_passes);
    pd_fleet_destroy(fl);
    pd_backend_destroy(be);
    pd_context_destroy(ctx);
    free(st);
    return CS.mismatches ? 1 : 0;
}

/* ---------------------------------------------------------------- host side */
static int cmd_host(size_t N)
{
    pd_context *ctx = NULL;
    pd_context_create(&ctx);
    pd_study *st = malloc(sizeof *st);
    if (!st || pd_study_load_default(ctx, st, NULL, 0)) {
        fprintf(stderr, "study: %s\n", pd_context_last_error(ctx));
        return 1;
    }
    for (int threads = 1; threads <= 2; threads++) {
        pd_backend_config bc;
        pd_backend_config_default(&bc);
        bc.kind = PD_BACKEND_SIMD;
        bc.threads = threads;
        pd_backend *be = NULL;
        pd_fleet *fl = NULL;
        if (pd_backend_create(ctx, &bc, &be) || pd_fleet_create(ctx, st, be, N, &fl)) {
            fprintf(stderr, "fleet: %s\n", pd_context_last_error(ctx));
            return 1;
        }
        if (threads == 1) {
            pd_fleet_geometry g;
            pd_fleet_geometry_of(fl, &g);
            double *z = malloc(g.road_samples * sizeof *z);
            if (!z) return 1;
            pd_fleet_road(fl, 0, z, g.road_samples); /* warm-up */
            double c0 = cpu_s(), w0 = wall_s();
            for (size_t i = 0; i < N; i++)
                if (pd_fleet_road(fl, (uint32_t)i, z, g.road_samples)) return 1;
            double c = cpu_s() - c0, w = wall_s() - w0;
            printf("road synthesis (pd_fleet_road, %zu samples of %.4g m): %.3f ms CPU per realization (wall %.3f ms)\n",
                   g.road_samples, g.road_dx_m, 1e3 * c / (double)N, 1e3 * w / (double)N);
            free(z);
        }
        const pd_realization_result *res = NULL;
        const pd_realization *par = NULL;
        pd_fleet_run(fl, 0, N < 16 ? N : 16, &res, &par); /* warm-up */
        double w0 = wall_s(), p0 = process_cpu_s();
        if (pd_fleet_run(fl, 0, N, &res, &par)) return 1;
        double w = wall_s() - w0, pc = process_cpu_s() - p0;
        pd_fleet_run_stats rs;
        pd_fleet_last_run(fl, &rs);
        printf("pd_fleet_run, %d thread(s), %zu realizations: wall %.3f s, process CPU %.3f s, kernel CPU %.3f s: "
               "per realization %.3f ms CPU, of which kernel %.3f ms and host side (draws, roads, packing, "
               "recording, OpenMP) %.3f ms (%.1f %%)\n",
               threads, N, w, pc, rs.cpu_seconds_kernel, 1e3 * pc / (double)N, 1e3 * rs.cpu_seconds_kernel / (double)N,
               1e3 * (pc - rs.cpu_seconds_kernel) / (double)N, 100.0 * (pc - rs.cpu_seconds_kernel) / pc);
        pd_fleet_destroy(fl);
        pd_backend_destroy(be);
    }
    pd_context_destroy(ctx);
    free(st);
    return 0;
}

int main(int argc, char **argv)
{
    const char *cmd = argc > 1 ? argv[1] : "count";
    if (!strcmp(cmd, "count")) return cmd_count(argc > 2 ? (size_t)atol(argv[2]) : 400);
    if (!strcmp(cmd, "host")) return cmd_host(argc > 2 ? (size_t)atol(argv[2]) : 400);
    if (!strcmp(cmd, "rates")) return floor_rates(argc > 2 ? atof(argv[2]) : 1.0);
    fprintf(stderr, "usage: bench_floor count [N] | rates [seconds] | host [N]\n");
    return 2;
}
