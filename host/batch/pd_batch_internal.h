/* pavedyn — batch backends: the private ops table (batch module, not installed).
 *
 * One pd_backend_ops per backend, picked at run time by host/batch/backend.c
 * (the SUNDIALS N_Vector ops / libsodium picker pattern). The scalar table is
 * always linked; the others only when their runtime is compiled in.
 */
#ifndef PD_BATCH_INTERNAL_H
#define PD_BATCH_INTERNAL_H

#include <stddef.h>
#include <stdint.h>
#include "pavedyn/batch.h"

/* One launch of the batch vehicle kernel (kernels/pd_batch_vehicle.h) over n lanes of ONE vehicle
 * type and ONE space step (g[PD_BG_DX]: every lane advances the same distance per step), in lane
 * order j = 0..n-1. The backend lays the lanes out in blocks of its width and calls back for each lane:
 *   prepare: write lane j's parameters par[k*W + lane] and initial state x[k*W + lane]
 *            (pd_vehicle_pack), per-lane inputs aux[k*W + lane] and its road, sample i at
 *            road[i*rstride] for i < nroad (the backend's layout: rstride = W for the interleaved
 *            roads of a block, 1 for one lane's own road);
 *   finish:  read lane j's recording state rs[k*W + lane] and its station forces P[0 .. pstride).
 * Callbacks may run concurrently on different lanes, each with its own context (errors there are
 * copied into the backend's context, lowest failing lane first). */
typedef struct pd_bv_job pd_bv_job;
struct pd_bv_job {
    size_t n;            /* lanes */
    int variant;         /* kernel specialization (kernels/pd_batch_variants.h) */
    const double *tire;  /* shared tire data of the vehicle type */
    size_t tire_n;
    const double *g;     /* geometry g[PD_BG_N] */
    size_t nroad;        /* road samples per lane */
    size_t pstride;      /* P entries per lane (PD_BG_NP + 1: the trash slot) */
    pd_status (*prepare)(const pd_bv_job *job, pd_context *ctx, size_t j, size_t W, size_t lane, double *par, double *x,
                         double *aux, double *road, size_t rstride);
    pd_status (*finish)(const pd_bv_job *job, pd_context *ctx, size_t j, size_t W, size_t lane, const double *rs,
                        const double *P);
    void *user;
    /* out */
    double lane_steps;   /* useful lane-steps integrated (sum of aux NSTEPS over the n lanes) */
    double seconds_kernel; /* wall time of the integration itself (no prepare / finish) */
    double cpu_seconds_kernel; /* CPU time of the integration, all threads summed (0: not measured) */
};

typedef struct pd_backend_ops {
    pd_backend_kind kind;
    const char *name;
    /* PD_OK + device text, or PD_ERR_UNAVAILABLE with the reason in ctx. */
    pd_status (*probe)(pd_context *ctx, const pd_backend_config *cfg, char *device, size_t len);
    /* Fill b->impl, b->device, b->lanes, b->threads. On failure release what it took. */
    pd_status (*open)(pd_backend *b);
    void (*close)(pd_backend *b);
    pd_status (*philox4x32)(pd_backend *b, unsigned rounds, size_t n, const uint32_t *ctr, const uint32_t *key,
                            uint32_t *out);
    pd_status (*vehicle)(pd_backend *b, pd_bv_job *job);
} pd_backend_ops;

struct pd_backend {
    pd_context *ctx;
    const pd_backend_ops *ops;
    pd_backend_config cfg;
    char device[320];
    int lanes, threads;
    long builds, cache_hits; /* device programs built / found in the in-memory cache */
    void *impl;              /* the backend's own state */
    pd_backend_check check;  /* the device self-check (selfcheck.c) */
    int fault;               /* test hook (pd_selfcheck.h): PD_CHECK_FAULT_* perturbs the checked results */
    char skipped[768];       /* auto: the devices skipped before this one */
};

extern const pd_backend_ops pd_backend_ops_scalar;
extern const pd_backend_ops pd_backend_ops_simd;
#ifdef PAVEDYN_HAVE_OPENCL
extern const pd_backend_ops pd_backend_ops_opencl;
#endif
#ifdef PAVEDYN_HAVE_CUDA
extern const pd_backend_ops pd_backend_ops_cuda;
#endif

/* Threads the CPU backends use for cfg (cfg->threads, else the context's, else OpenMP's maximum). */
int pd_batch_cpu_threads(pd_context *ctx, const pd_backend_config *cfg);

/* Run a job's lane callbacks [j0, j1) (prepare or finish, chosen by the caller's fn) on `threads`
 * host threads, each with a worker context using the backend context's allocator; the error of the
 * lowest failing lane is copied into b->ctx. fn(user, ctx, j) returns a status. */
pd_status pd_batch_host_parallel(pd_backend *b, int threads, size_t j0, size_t j1,
                                 pd_status (*fn)(void *user, pd_context *ctx, size_t j), void *user);
/* A worker context sharing ctx's allocator (NULL on failure). */
pd_context *pd_batch_worker_context(pd_context *ctx);
/* Copy the error of worker context w into ctx (returns its status). */
pd_status pd_batch_forward_error(pd_context *ctx, pd_context *w, int status);
/* Monotonic wall clock (s). */
double pd_batch_now(void);
/* CPU time (s) of the calling thread, and of the whole process. */
double pd_batch_thread_cpu(void);
double pd_batch_process_cpu(void);

/* Host staging of a device vehicle launch (OpenCL, CUDA): every array holds the n lanes, padded to
 * W = a multiple of the road block width rbw (the padding lanes copies of lane 0, their results
 * never read), at lane stride W, laid out as the kernel reads them (kernels/pd_batch_vehicle.h); the
 * roads in blocks of rbw interleaved lanes: lane j's sample i at road[(j / rbw) * nroad * rbw +
 * i * rbw + j % rbw] (rbw = 1: one contiguous road per lane). pd_bv_stage_prepare allocates them and
 * runs job->prepare for every lane on the host threads (summing the lane steps); pd_bv_stage_finish
 * runs job->finish on the device's rs / P and sets job->lane_steps; pd_bv_stage_free releases
 * everything (also after a failure). */
typedef struct pd_bv_stage {
    pd_bv_job *job;
    size_t W, rbw;
    int threads;
    double steps;
    double *x, *par, *aux, *road, *rs, *P;
} pd_bv_stage;
pd_status pd_bv_stage_prepare(pd_backend *b, pd_bv_job *job, size_t rbw, pd_bv_stage *s);
pd_status pd_bv_stage_finish(pd_backend *b, pd_bv_stage *s);
void pd_bv_stage_free(pd_context *ctx, pd_bv_stage *s);

#endif
