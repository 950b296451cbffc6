/* pavedyn — the CPU backends: `scalar` (the reference oracle: one lane, one
 * thread) and `simd` (lane-blocked structure of arrays, `omp simd` over the W
 * lanes of a block, OpenMP threads over blocks) (batch module).
 *
 * Both run the same kernel bodies from the kernels/ headers; only the loop around them
 * differs. This file is compiled with the machine's vector ISA
 * (PAVEDYN_SIMD_ARCH, host/batch/module.cmake); W follows from it.
 */
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "pavedyn/batch.h"
#include "pd_batch_cpu.h"
#include "pd_batch_internal.h"
#include "pd_batch_kat.h"
#include "pd_batch_variants.h"
#include "pd_batch_vehicle.h"
#include "pd_internal.h"

#ifndef PAVEDYN_SIMD_COMPILER_NAME
#define PAVEDYN_SIMD_COMPILER_NAME "cc"
#endif

/* Lanes per block: one vector register of doubles. */
#if defined(__AVX512F__)
#define PD_SIMD_W 8
#define PD_SIMD_ISA "AVX-512"
#elif defined(__AVX__)
#define PD_SIMD_W 4
#define PD_SIMD_ISA "AVX"
#else
#define PD_SIMD_W 2
#define PD_SIMD_ISA "SSE2"
#endif

int pd_batch_cpu_threads(pd_context *ctx, const pd_backend_config *cfg)
{
    int t = cfg && cfg->threads > 0 ? cfg->threads : pd_context_get_threads(ctx);
    if (t <= 0) t = omp_get_max_threads();
    return t > 0 ? t : 1;
}

/* "Intel(R) Xeon(R) ..." from /proc/cpuinfo, or "CPU". */
static void cpu_model(char *buf, size_t len)
{
    snprintf(buf, len, "CPU");
    FILE *fp = fopen("/proc/cpuinfo", "r");
    if (!fp) return;
    char line[512];
    while (fgets(line, sizeof line, fp)) {
        if (strncmp(line, "model name", 10) == 0) {
            char *c = strchr(line, ':');
            if (c) {
                c++;
                while (*c == ' ' || *c == '\t') c++;
                c[strcspn(c, "\n")] = '\0';
                snprintf(buf, len, "%s", c);
            }
            break;
        }
    }
    fclose(fp);
}

/* The entry points of every kernel variant (kernels/pd_batch_variants.h), in variant order. */
#define PD_BV_WIDTH_ENTRY(K, ...) pd_cpu_veh_width_##K,
#define PD_BV_BLOCK_ENTRY(K, ...) pd_cpu_veh_block_##K,
#define PD_BV_LANE_ENTRY(K, ...) pd_cpu_veh_lane_##K,
static int (*const WIDTH_FN[PD_BV_NVARIANTS])(void) = { PD_BV_LIST(PD_BV_WIDTH_ENTRY) };
static const pd_cpu_veh_fn BLOCK_FN[PD_BV_NVARIANTS] = { PD_BV_LIST(PD_BV_BLOCK_ENTRY) };
static const pd_cpu_veh_fn LANE_FN[PD_BV_NVARIANTS] = { PD_BV_LIST(PD_BV_LANE_ENTRY) };
#undef PD_BV_WIDTH_ENTRY
#undef PD_BV_BLOCK_ENTRY
#undef PD_BV_LANE_ENTRY

static int cpu_probe(pd_context *ctx, const pd_backend_config *cfg, char *device, size_t len, int simd)
{
    char model[200];
    cpu_model(model, sizeof model);
    for (int k = 1; k < PD_BV_NVARIANTS; k++)
        if (WIDTH_FN[k]() != WIDTH_FN[0]())
            return pd_error(ctx, PD_ERR_BACKEND, "CPU kernels built for different lane counts (variant %d: %d, variant 0: %d)",
                            k, WIDTH_FN[k](), WIDTH_FN[0]());
    if (simd)
        snprintf(device, len, "%s, %d threads, %d lanes (%s, kernel by %s)", model, pd_batch_cpu_threads(ctx, cfg),
                 WIDTH_FN[0](), PD_SIMD_ISA, PAVEDYN_SIMD_COMPILER_NAME);
    else snprintf(device, len, "%s, 1 thread, 1 lane (kernel by %s)", model, PAVEDYN_SIMD_COMPILER_NAME);
    return PD_OK;
}

static pd_status scalar_probe(pd_context *ctx, const pd_backend_config *cfg, char *device, size_t len)
{
    return cpu_probe(ctx, cfg, device, len, 0);
}

static pd_status simd_probe(pd_context *ctx, const pd_backend_config *cfg, char *device, size_t len)
{
    return cpu_probe(ctx, cfg, device, len, 1);
}

static pd_status scalar_open(pd_backend *b)
{
    b->lanes = 1;
    b->threads = 1;
    return cpu_probe(b->ctx, &b->cfg, b->device, sizeof b->device, 0);
}

static pd_status simd_open(pd_backend *b)
{
    b->lanes = WIDTH_FN[0]();
    b->threads = pd_batch_cpu_threads(b->ctx, &b->cfg);
    return cpu_probe(b->ctx, &b->cfg, b->device, sizeof b->device, 1);
}

static void cpu_close(pd_backend *b) { (void)b; }

static pd_status scalar_philox(pd_backend *b, unsigned rounds, size_t n, const uint32_t *ctr, const uint32_t *key,
                               uint32_t *out)
{
    (void)b;
    for (size_t i = 0; i < n; i++) pd_kat_philox4x32_lane(rounds, i, ctr, key, out);
    return PD_OK;
}

static pd_status simd_philox(pd_backend *b, unsigned rounds, size_t n, const uint32_t *ctr, const uint32_t *key,
                             uint32_t *out)
{
    long nblocks = (long)((n + PD_SIMD_W - 1) / PD_SIMD_W);
#pragma omp parallel for num_threads(b->threads) schedule(static)
    for (long blk = 0; blk < nblocks; blk++) {
        size_t i0 = (size_t)blk * PD_SIMD_W;
        size_t w = n - i0 < PD_SIMD_W ? n - i0 : PD_SIMD_W;
#pragma omp simd
        for (size_t l = 0; l < w; l++) pd_kat_philox4x32_lane(rounds, i0 + l, ctr, key, out);
    }
    return PD_OK;
}

/* ---------------------------------------------------------------- host-side helpers */

double pd_batch_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double pd_batch_thread_cpu(void)
{
    struct timespec t;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) != 0) return 0.0;
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double pd_batch_process_cpu(void)
{
    struct timespec t;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

pd_context *pd_batch_worker_context(pd_context *ctx)
{
    pd_context *w = NULL;
    if (pd_context_create_with_allocator(&ctx->alloc, &w) != PD_OK) return NULL;
    return w;
}

pd_status pd_batch_forward_error(pd_context *ctx, pd_context *w, int status)
{
    const char *m = w ? pd_context_last_error(w) : "";
    return pd_error(ctx, status, "%s", m[0] ? m : "worker failed without a message");
}

/* First failure (lowest lane) over the threads of a parallel region. */
typedef struct {
    size_t lane;
    int status;
    char msg[PD_ERRMSG_MAX];
} lane_failure;

static void note_failure(lane_failure *f, size_t lane, int status, pd_context *w)
{
    if (f->status && f->lane <= lane) return;
    f->lane = lane;
    f->status = status;
    snprintf(f->msg, sizeof f->msg, "%s", w ? pd_context_last_error(w) : "out of memory");
}

static int report_failures(pd_context *ctx, lane_failure *f, int n)
{
    int best = -1;
    for (int t = 0; t < n; t++)
        if (f[t].status && (best < 0 || f[t].lane < f[best].lane)) best = t;
    if (best < 0) return PD_OK;
    return pd_error(ctx, f[best].status, "%s", f[best].msg[0] ? f[best].msg : "lane failed");
}

pd_status pd_batch_host_parallel(pd_backend *b, int threads, size_t j0, size_t j1,
                                 pd_status (*fn)(void *user, pd_context *ctx, size_t j), void *user)
{
    if (j1 <= j0) return PD_OK;
    if (threads < 1) threads = 1;
    if ((size_t)threads > j1 - j0) threads = (int)(j1 - j0);
    if (threads == 1) {
        for (size_t j = j0; j < j1; j++) {
            int rc = fn(user, b->ctx, j);
            if (rc) return rc;
        }
        return PD_OK;
    }
    lane_failure *fail = pd_calloc(b->ctx, (size_t)threads, sizeof *fail);
    if (!fail) return PD_ERR_NOMEM;
#pragma omp parallel num_threads(threads)
    {
        int t = omp_get_thread_num();
        pd_context *w = pd_batch_worker_context(b->ctx);
        if (!w) note_failure(&fail[t], j0, PD_ERR_NOMEM, NULL);
#pragma omp for schedule(dynamic, 16)
        for (size_t j = j0; j < j1; j++) {
            if (!w) continue;
            int rc = fn(user, w, j);
            if (rc) note_failure(&fail[t], j, rc, w);
        }
        pd_context_destroy(w);
    }
    int rc = report_failures(b->ctx, fail, threads);
    pd_free(b->ctx, fail);
    return rc;
}

/* ---------------------------------------------------------------- vehicle kernel */

/* Scratch of one block of W lanes; the roads interleaved road[i*W + l], 64-byte aligned (one
 * AVX-512 vector per sample row: the footprint springs' reads are aligned vector loads). */
typedef struct {
    double *x, *par, *aux, *rs, *fout, *P, *road, *road_raw;
} cpu_block;

static void block_free(pd_context *ctx, cpu_block *k)
{
    pd_free(ctx, k->x);
    pd_free(ctx, k->par);
    pd_free(ctx, k->aux);
    pd_free(ctx, k->rs);
    pd_free(ctx, k->fout);
    pd_free(ctx, k->P);
    pd_free(ctx, k->road_raw);
    memset(k, 0, sizeof *k);
}

static int block_alloc(pd_context *ctx, const pd_bv_job *job, size_t W, cpu_block *k)
{
    memset(k, 0, sizeof *k);
    k->x = pd_malloc(ctx, (size_t)PD_VEH_NSTATE * W * sizeof *k->x);
    k->par = pd_malloc(ctx, (size_t)PD_VEH_NPAR * W * sizeof *k->par);
    k->aux = pd_malloc(ctx, (size_t)PD_BA_N * W * sizeof *k->aux);
    k->rs = pd_malloc(ctx, (size_t)PD_BR_N * W * sizeof *k->rs);
    k->fout = pd_malloc(ctx, (size_t)PD_VEH_NAXLE_MAX * W * sizeof *k->fout);
    k->P = pd_malloc(ctx, job->pstride * W * sizeof *k->P);
    k->road_raw = pd_malloc(ctx, (job->nroad * W + 8) * sizeof *k->road);
    if (k->road_raw) k->road = k->road_raw + ((64 - (uintptr_t)k->road_raw % 64) % 64) / sizeof(double);
    if (!k->x || !k->par || !k->aux || !k->rs || !k->fout || !k->P || !k->road) {
        block_free(ctx, k);
        return PD_ERR_NOMEM;
    }
    return PD_OK;
}

/* The launch record of block k (W lanes at stride W), nsteps steps. */
static pd_bv_launch block_launch(const pd_bv_job *job, size_t W, cpu_block *k, long nsteps)
{
    pd_bv_launch a;
    memset(&a, 0, sizeof a);
    a.n = (int)W;
    a.W = (int)W;
    a.x = k->x;
    a.par = k->par;
    a.aux = k->aux;
    a.rs = k->rs;
    a.fout = k->fout;
    a.tire = job->tire;
    a.tire_n = job->tire_n;
    a.road = k->road;
    a.rls = (int)job->nroad;
    a.P = k->P;
    a.pstride = (int)job->pstride;
    a.g = job->g;
    a.nsteps = nsteps;
    return a;
}

/* Poison the outputs: all-ones bytes are NaN doubles, so anything the kernel fails to write shows. */
static void block_poison(const pd_bv_job *job, size_t W, cpu_block *k)
{
    memset(k->rs, 0xff, (size_t)PD_BR_N * W * sizeof *k->rs);
    memset(k->fout, 0xff, (size_t)PD_VEH_NAXLE_MAX * W * sizeof *k->fout);
    memset(k->P, 0xff, job->pstride * W * sizeof *k->P);
}

static pd_status scalar_vehicle(pd_backend *b, pd_bv_job *job)
{
    if (job->variant < 0 || job->variant >= PD_BV_NVARIANTS) return pd_error(b->ctx, PD_ERR_INVALID, "bad kernel variant");
    cpu_block k;
    int rc = block_alloc(b->ctx, job, 1, &k);
    if (rc) return rc;
    double steps = 0.0, tk = 0.0, tc = 0.0;
    for (size_t j = 0; j < job->n && !rc; j++) {
        rc = job->prepare(job, b->ctx, j, 1, 0, k.par, k.x, k.aux, k.road, 1);
        if (rc) break;
        block_poison(job, 1, &k);
        steps += k.aux[PD_BA_NSTEPS];
        double t0 = pd_batch_now(), c0 = pd_batch_thread_cpu();
        const pd_bv_launch a = block_launch(job, 1, &k, (long)k.aux[PD_BA_NSTEPS]);
        LANE_FN[job->variant](&a);
        tk += pd_batch_now() - t0;
        tc += pd_batch_thread_cpu() - c0;
        rc = job->finish(job, b->ctx, j, 1, 0, k.rs, k.P);
    }
    block_free(b->ctx, &k);
    job->lane_steps = steps;
    job->seconds_kernel = tk;
    job->cpu_seconds_kernel = tc;
    return rc;
}

static pd_status simd_vehicle(pd_backend *b, pd_bv_job *job)
{
    if (job->variant < 0 || job->variant >= PD_BV_NVARIANTS) return pd_error(b->ctx, PD_ERR_INVALID, "bad kernel variant");
    const size_t W = (size_t)WIDTH_FN[0](); /* lanes per block of the C kernel */
    const size_t nb = (job->n + W - 1) / W;
    if (nb == 0) {
        job->lane_steps = 0.0;
        job->seconds_kernel = 0.0;
        return PD_OK;
    }
    int threads = b->threads < 1 ? 1 : b->threads;
    if ((size_t)threads > nb) threads = (int)nb;
    lane_failure *fail = pd_calloc(b->ctx, (size_t)threads, sizeof *fail);
    double *tsteps = pd_calloc(b->ctx, (size_t)threads, sizeof *tsteps);
    double *tkern = pd_calloc(b->ctx, 2 * (size_t)threads, sizeof *tkern); /* wall [t], CPU [threads + t] */
    if (!fail || !tsteps || !tkern) {
        pd_free(b->ctx, fail);
        pd_free(b->ctx, tsteps);
        pd_free(b->ctx, tkern);
        return PD_ERR_NOMEM;
    }
    const pd_cpu_veh_fn run = BLOCK_FN[job->variant];
#pragma omp parallel num_threads(threads)
    {
        int t = omp_get_thread_num();
        /* one thread: the backend's own context (allocation-failure tests count every allocation) */
        pd_context *w = threads == 1 ? b->ctx : pd_batch_worker_context(b->ctx);
        cpu_block k;
        int ok = w && block_alloc(w, job, W, &k) == PD_OK;
        if (!ok) note_failure(&fail[t], 0, PD_ERR_NOMEM, w);
#pragma omp for schedule(dynamic, 1)
        for (size_t blk = 0; blk < nb; blk++) {
            if (!ok) continue;
            size_t j0 = blk * W, nl = job->n - j0 < W ? job->n - j0 : W;
            int rc = PD_OK;
            size_t l = 0;
            for (; l < nl && !rc; l++) rc = job->prepare(job, w, j0 + l, W, l, k.par, k.x, k.aux, k.road + l, W);
            if (rc) {
                note_failure(&fail[t], j0 + l - 1, rc, w);
                continue;
            }
            /* pad a partial block with copies of its lane 0 (their results are dropped) */
            for (l = nl; l < W; l++) {
                for (size_t q = 0; q < PD_VEH_NPAR; q++) k.par[q * W + l] = k.par[q * W];
                for (size_t q = 0; q < PD_VEH_NSTATE; q++) k.x[q * W + l] = k.x[q * W];
                for (size_t q = 0; q < PD_BA_N; q++) k.aux[q * W + l] = k.aux[q * W];
                for (size_t i = 0; i < job->nroad; i++) k.road[i * W + l] = k.road[i * W];
            }
            block_poison(job, W, &k);
            double smax = 0.0;
            for (l = 0; l < W; l++) smax = k.aux[PD_BA_NSTEPS * W + l] > smax ? k.aux[PD_BA_NSTEPS * W + l] : smax;
            for (l = 0; l < nl; l++) tsteps[t] += k.aux[PD_BA_NSTEPS * W + l];
            double t0 = pd_batch_now(), c0 = pd_batch_thread_cpu();
            const pd_bv_launch a = block_launch(job, W, &k, (long)smax);
            run(&a);
            tkern[t] += pd_batch_now() - t0;
            tkern[threads + t] += pd_batch_thread_cpu() - c0;
            for (l = 0; l < nl && !rc; l++) rc = job->finish(job, w, j0 + l, W, l, k.rs, k.P + l * job->pstride);
            if (rc) note_failure(&fail[t], j0 + l - 1, rc, w);
        }
        if (ok) block_free(w, &k);
        if (w != b->ctx) pd_context_destroy(w);
    }
    int rc = report_failures(b->ctx, fail, threads);
    double steps = 0.0, tk = 0.0, tc = 0.0;
    for (int t = 0; t < threads; t++) {
        steps += tsteps[t];
        tk += tkern[t];
        tc += tkern[threads + t];
    }
    job->lane_steps = steps;
    job->seconds_kernel = tk / threads;
    job->cpu_seconds_kernel = tc;
    pd_free(b->ctx, fail);
    pd_free(b->ctx, tsteps);
    pd_free(b->ctx, tkern);
    return rc;
}

const pd_backend_ops pd_backend_ops_scalar = {
    PD_BACKEND_SCALAR, "scalar", scalar_probe, scalar_open, cpu_close, scalar_philox, scalar_vehicle,
};

const pd_backend_ops pd_backend_ops_simd = {
    PD_BACKEND_SIMD, "simd", simd_probe, simd_open, cpu_close, simd_philox, simd_vehicle,
};
