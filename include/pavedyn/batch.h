/* pavedyn — batch backends: many vehicle realizations at once (batch module).
 *
 * A backend is an ops table chosen at run time (the SUNDIALS N_Vector /
 * libsodium implementation-picker pattern). The `scalar` backend (one lane, the
 * reference oracle) is always compiled and always available; `simd`
 * (lane-blocked structure-of-arrays C with OpenMP), `opencl` (PoCL on the CPU
 * or any OpenCL device) and `cuda` are compiled when the build enables them and
 * are usable when the machine has the device. Every backend runs the same
 * physics source from kernels/.
 *
 * Lifetime: pd_backend_create() once (device discovery, program builds), many
 * launches, pd_backend_destroy(). A backend belongs to one pd_context and one
 * thread of use. Nothing here prints; failures are status codes with a message
 * in the context (the raw cl_int / cudaError_t is kept in that message).
 */
#ifndef PAVEDYN_BATCH_H
#define PAVEDYN_BATCH_H

#include <stddef.h>
#include <stdint.h>
#include "pavedyn/context.h"
#include "pavedyn/study.h"
#include "pavedyn/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pd_backend_kind {
    PD_BACKEND_AUTO = 0,   /* choose: cuda if a GPU is present, else an OpenCL GPU, else simd */
    PD_BACKEND_SCALAR = 1, /* reference oracle, one lane, one thread */
    PD_BACKEND_SIMD = 2,   /* lane-blocked x[NDOF][W], omp simd over lanes, OpenMP threads over blocks */
    PD_BACKEND_OPENCL = 3, /* OpenCL C kernel: a lane block per work-item (CPUs) or one realization (GPUs) */
    PD_BACKEND_CUDA = 4    /* CUDA kernel, one thread per realization */
} pd_backend_kind;
#define PD_BACKEND_KIND_COUNT 5

/* Backend options. Defaults from pd_backend_config_default(). */
typedef struct pd_backend_config {
    pd_backend_kind kind; /* default PD_BACKEND_AUTO */
    int threads;          /* simd: OpenMP threads; 0 (default) = the context's setting, else OpenMP's default */
    int device;           /* opencl: device index in discovery order over all platforms (pd_opencl_devices);
                             cuda: device ordinal; -1 (default) = first GPU, else first device */
    int fast_math;        /* 0 (default): strict IEEE double (no contraction, no relaxed math);
                             1: -cl-fast-relaxed-math / fast device intrinsics (deviation: docs/batch.md) */
    int opencl_form;      /* opencl vehicle kernel: PD_OPENCL_FORM_AUTO (default: block form on CPU devices, one
                             lane per work-item on GPUs), PD_OPENCL_FORM_BLOCK or PD_OPENCL_FORM_LANE */
} pd_backend_config;

#define PD_OPENCL_FORM_AUTO 0
#define PD_OPENCL_FORM_BLOCK 1 /* one work-item integrates a block of PD_OPENCL_BLOCK_LANES lanes */
#define PD_OPENCL_FORM_LANE 2  /* one work-item per lane */
#define PD_OPENCL_BLOCK_LANES 32

void pd_backend_config_default(pd_backend_config *cfg);

/* "auto", "scalar", "simd", "opencl", "cuda"; "unknown" otherwise. */
const char *pd_backend_name(pd_backend_kind kind);
/* Parse a backend name. PD_OK or PD_ERR_INVALID (message lists the names). ctx may be NULL. */
pd_status pd_backend_parse(pd_context *ctx, const char *name, pd_backend_kind *out);
/* 1 when the backend is compiled into this library (scalar: always). */
int pd_backend_compiled(pd_backend_kind kind);
/* Whether the backend can run on this machine now: PD_OK and a device
 * description in device[0..len) ("" allowed), or PD_ERR_UNAVAILABLE with the
 * reason in ctx (not compiled in, no OpenCL platform, no CUDA device, ...). */
pd_status pd_backend_probe(pd_context *ctx, pd_backend_kind kind, char *device, size_t len);

typedef struct pd_backend pd_backend;

/* Create a backend (cfg NULL = defaults). AUTO resolves to a concrete kind.
 * PD_ERR_UNAVAILABLE when the requested backend cannot run here,
 * PD_ERR_BACKEND when its runtime fails (message holds the runtime's code). */
pd_status pd_backend_create(pd_context *ctx, const pd_backend_config *cfg, pd_backend **out);
/* Release everything the backend holds. Accepts NULL. */
void pd_backend_destroy(pd_backend *b);

pd_backend_kind pd_backend_kind_of(const pd_backend *b);
/* Human-readable device that runs the kernels, e.g. "CPU, 2 threads, 8 lanes (AVX-512)",
 * "Portable Computing Language: pthread-skylake-avx512 (OpenCL 3.0 PoCL ...)", "NVIDIA H100 (sm_90)". */
const char *pd_backend_device(const pd_backend *b);
/* Lanes per block (simd W; 1 for scalar; work-group size hint for devices). */
int pd_backend_lanes(const pd_backend *b);
/* Worker threads used (1 for scalar and devices' host side). */
int pd_backend_threads(const pd_backend *b);
/* Device programs built and in-memory cache hits so far (OpenCL; 0 elsewhere). */
void pd_backend_program_stats(const pd_backend *b, long *builds, long *cache_hits);

/* ---- device self-check (docs/batch.md "Device self-check"). `auto` takes CUDA or an OpenCL GPU
 * only after the device passed it, once per backend object, when auto creates it: the Philox4x32
 * known answers (Random123 kat_vectors, R = 7 and 10) bit for bit through the device's own kernel,
 * then a short fleet (PD_BACKEND_CHECK_REALIZATIONS realizations of the embedded default study on
 * a 4-slab road, every vehicle type in it) against the scalar oracle within the documented
 * tolerance (PD_BACKEND_CHECK_TOL, PD_BACKEND_CHECK_TOL_FAST with fast_math): DLC, peak and mean
 * tire forces, aggregate loading, station forces (relative to the realization's largest). A
 * device that fails is skipped (pd_backend_skipped says which and why) and auto goes on with the
 * next candidate, at last simd. */
#define PD_BACKEND_CHECK_REALIZATIONS 24
#define PD_BACKEND_CHECK_TOL 1e-10      /* strict mode: docs/batch.md "Validation", full runs vs scalar */
#define PD_BACKEND_CHECK_TOL_FAST 1e-6  /* fast_math: the stated fast-mode bound */
typedef struct pd_backend_check {
    int ran;              /* 1 when a check ran on this backend object */
    int passed;           /* philox and max_rel_err <= tolerance */
    int philox;           /* 1: every known answer matched bit for bit */
    double max_rel_err;   /* largest relative deviation of the short fleet from scalar (NaN: not run) */
    double tolerance;
    long realizations;    /* of the short fleet */
    char message[256];    /* why it failed ("" when it passed) */
} pd_backend_check;
/* Run the check on b now (any kind; scalar compares with itself) and record it in b. PD_OK when it
 * ran (out->passed says how it went), else the status of what kept it from running (no data dir
 * for the default study's vehicle files, no memory). */
pd_status pd_backend_self_check(pd_backend *b, pd_backend_check *out);
/* The recorded check of b (ran = 0 when none ran: an explicitly chosen backend, or auto's simd). */
void pd_backend_check_of(const pd_backend *b, pd_backend_check *out);
/* The devices auto tried and skipped before b, "" when none: "DEVICE: reason; ..." */
const char *pd_backend_skipped(const pd_backend *b);


/* ---- OpenCL device discovery (works when the opencl backend is compiled in) */
typedef struct pd_opencl_device_info {
    char platform[128];
    char name[128];
    char version[96];
    int is_gpu;
    int has_fp64;
    unsigned compute_units;
} pd_opencl_device_info;
/* List OpenCL devices over all platforms (index = pd_backend_config.device).
 * *n receives the count (at most max written). PD_ERR_UNAVAILABLE when OpenCL
 * is not compiled in or no platform exists. */
pd_status pd_opencl_devices(pd_context *ctx, pd_opencl_device_info *out, size_t max, size_t *n);

/* ---- fleet runs: a study's realizations through a backend, in bounded batches.
 *
 * pd_fleet_create loads the study's vehicle files, fixes the geometry (docs/batch.md "Geometry")
 * and allocates the buffers of one batch. pd_fleet_run integrates realizations [first, first + n)
 * (n <= the batch capacity) on the backend and returns their results in index order, borrowed
 * until the next run. For each realization i: parameters from pd_study_draw (Philox keyed by
 * (seed, i)); its own road from pd_road_synthesize(seed, i) with the drawn slope variance and
 * warping plus the drawn joint faults (eq 2.7); the vehicle packed into the kernel layout with the
 * drawn variation, at rest in static equilibrium at the start; integrated by the backend's kernel
 * until its last axle has crossed the analysed slabs. The results of realization i do not depend
 * on n, on `first`, on the thread count or on the order of the lanes (bitwise for one backend
 * and build). Lanes of a launch are grouped by vehicle type and sorted by speed (equal step counts
 * in a SIMD block); that order never reaches the results. */
typedef struct pd_fleet pd_fleet;

/* batch = realizations per run (0: the study's batch_size). The backend stays owned by the
 * caller and must outlive the fleet. PD_ERR_PARSE when a vehicle file is invalid (message:
 * "file:line: ..."), PD_ERR_RANGE when the geometry cannot hold a vehicle. */
pd_status pd_fleet_create(pd_context *ctx, const pd_study *s, pd_backend *b, size_t batch, pd_fleet **out);
void pd_fleet_destroy(pd_fleet *f); /* accepts NULL */
size_t pd_fleet_batch_capacity(const pd_fleet *f);
pd_status pd_fleet_run(pd_fleet *f, uint32_t first, size_t n, const pd_realization_result **res,
                       const pd_realization **par);

/* What a vehicle type of the fleet runs. */
typedef struct pd_fleet_type_info {
    const char *name;       /* the study's [vehicle.NAME] */
    const pd_vehicle *vehicle;
    int naxles, ndof, nleaf, ndamp, nfric, springs; /* active element counts (springs: footprint springs per tire) */
    int variant;            /* kernel specialization used (kernels/pd_batch_variants.h) */
    double dt_s;            /* integration step */
    double start_m, end_m;  /* steer-axle positions at the start and at the end of the run */
    double flops_per_step;  /* counted model flops per vehicle step: + - * / and exp (docs/batch.md "Flop count") */
    double fp_ops_per_step; /* the vehicle module's count: also compare/select/fmin/fmax/floor, no exp */
} pd_fleet_type_info;
pd_status pd_fleet_type(const pd_fleet *f, int type, pd_fleet_type_info *out);

typedef struct pd_fleet_geometry {
    double slab_length_m, station_spacing_m; /* spacing = L / stations (eq 3.1) */
    int stations;            /* per slab */
    int slabs_analysed;
    double analysed_from_m, analysed_to_m; /* A0, A1 on the road */
    double road_length_m, road_dx_m;
    size_t road_samples;
    int joints;              /* joints on the road (faults drawn), at x = k L, k = 1..joints */
} pd_fleet_geometry;
void pd_fleet_geometry_of(const pd_fleet *f, pd_fleet_geometry *out);

/* The road of realization `index` (road_samples values at x = k * road_dx_m) and the variation
 * its vehicle is packed with: what pd_fleet_run integrates (tests, `pavedyn run --dump`). */
pd_status pd_fleet_road(pd_fleet *f, uint32_t index, double *z_m, size_t n);
/* The space step of realization r (every lane of a launch advances the same distance per step,
 * docs/batch.md "Space steps"): dx_m, and its own time step dt_s = dx_m / speed (either may be NULL).
 * PD_ERR_RANGE (message in the fleet's context) when the speed does not fit the geometry. */
pd_status pd_fleet_step(const pd_fleet *f, const pd_realization *r, double *dx_m, double *dt_s);
pd_status pd_fleet_variation(const pd_fleet *f, const pd_realization *r, pd_vehicle_variation *out);

/* Counters of the last pd_fleet_run. */
typedef struct pd_fleet_run_stats {
    double lane_steps;     /* vehicle steps integrated (each realization's own step count, summed) */
    double seconds;        /* wall time of pd_fleet_run */
    double seconds_kernel; /* of which in the integration kernel (per thread, averaged) */
    double cpu_seconds_kernel; /* CPU time of the integration kernel, all threads summed (simd: each thread's CPU
                                  time inside the block calls; opencl: the process's CPU time over the launch;
                                  0 where not measured): unlike seconds_kernel, not inflated by other jobs */
    double flops;          /* counted model flops of those steps */
} pd_fleet_run_stats;
void pd_fleet_last_run(const pd_fleet *f, pd_fleet_run_stats *out);


#ifdef __cplusplus
}
#endif
#endif
