/* pavedyn — the OpenCL backend: platform/device discovery, program build with
 * -D options, an in-memory program cache per device + options, and cl_int
 * error names in the context's messages (batch module).
 *
 * The kernel source is the build-time preprocessed kernels/pd_batch.cl
 * (pd_cl_src_pd_batch, cmake/kernels.cmake): self-contained, so it builds on
 * any OpenCL 1.2 device with cl_khr_fp64. PoCL keeps its own on-disk cache of
 * compiled programs in POCL_CACHE_DIR (set by the tests).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <CL/cl.h>

#include "pavedyn/batch.h"
#include "pd_batch_internal.h"
#include "pd_internal.h"
#include "pd_batch_vehicle.h"
#include "pd_batch_variants.h"
#include "pd_opencl.h"

extern const char pd_cl_src_pd_batch[];
/* the embedded vehicle kernels of every variant K (kernels/pd_batch_variants.h): lane form
 * pd_batch_vehK.cl and block form pd_batch_vblkK.cl, stubs written by cmake/kernels.cmake */
#define PD_BV_CL_DECLARE(K, ...) extern const char pd_cl_src_pd_batch_veh##K[], pd_cl_src_pd_batch_vblk##K[];
PD_BV_LIST(PD_BV_CL_DECLARE)
#undef PD_BV_CL_DECLARE

const char *pd_cl_error_name(cl_int e)
{
    switch (e) {
#define C(x) case x: return #x;
        C(CL_SUCCESS) C(CL_DEVICE_NOT_FOUND) C(CL_DEVICE_NOT_AVAILABLE) C(CL_COMPILER_NOT_AVAILABLE)
        C(CL_MEM_OBJECT_ALLOCATION_FAILURE) C(CL_OUT_OF_RESOURCES) C(CL_OUT_OF_HOST_MEMORY)
        C(CL_PROFILING_INFO_NOT_AVAILABLE) C(CL_MEM_COPY_OVERLAP) C(CL_IMAGE_FORMAT_MISMATCH)
        C(CL_IMAGE_FORMAT_NOT_SUPPORTED) C(CL_BUILD_PROGRAM_FAILURE) C(CL_MAP_FAILURE)
        C(CL_MISALIGNED_SUB_BUFFER_OFFSET) C(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
        C(CL_COMPILE_PROGRAM_FAILURE) C(CL_LINKER_NOT_AVAILABLE) C(CL_LINK_PROGRAM_FAILURE)
        C(CL_DEVICE_PARTITION_FAILED) C(CL_KERNEL_ARG_INFO_NOT_AVAILABLE) C(CL_INVALID_VALUE)
        C(CL_INVALID_DEVICE_TYPE) C(CL_INVALID_PLATFORM) C(CL_INVALID_DEVICE) C(CL_INVALID_CONTEXT)
        C(CL_INVALID_QUEUE_PROPERTIES) C(CL_INVALID_COMMAND_QUEUE) C(CL_INVALID_HOST_PTR)
        C(CL_INVALID_MEM_OBJECT) C(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR) C(CL_INVALID_IMAGE_SIZE)
        C(CL_INVALID_SAMPLER) C(CL_INVALID_BINARY) C(CL_INVALID_BUILD_OPTIONS) C(CL_INVALID_PROGRAM)
        C(CL_INVALID_PROGRAM_EXECUTABLE) C(CL_INVALID_KERNEL_NAME) C(CL_INVALID_KERNEL_DEFINITION)
        C(CL_INVALID_KERNEL) C(CL_INVALID_ARG_INDEX) C(CL_INVALID_ARG_VALUE) C(CL_INVALID_ARG_SIZE)
        C(CL_INVALID_KERNEL_ARGS) C(CL_INVALID_WORK_DIMENSION) C(CL_INVALID_WORK_GROUP_SIZE)
        C(CL_INVALID_WORK_ITEM_SIZE) C(CL_INVALID_GLOBAL_OFFSET) C(CL_INVALID_EVENT_WAIT_LIST)
        C(CL_INVALID_EVENT) C(CL_INVALID_OPERATION) C(CL_INVALID_GL_OBJECT) C(CL_INVALID_BUFFER_SIZE)
        C(CL_INVALID_MIP_LEVEL) C(CL_INVALID_GLOBAL_WORK_SIZE) C(CL_INVALID_PROPERTY)
        C(CL_INVALID_IMAGE_DESCRIPTOR) C(CL_INVALID_COMPILER_OPTIONS) C(CL_INVALID_LINKER_OPTIONS)
        C(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef C
    case -1001: return "CL_PLATFORM_NOT_FOUND_KHR";
    default: return "unknown cl_int";
    }
}

pd_status pd_cl_fail(pd_context *ctx, cl_int e, const char *what)
{
    return pd_error(ctx, e == CL_OUT_OF_HOST_MEMORY ? PD_ERR_NOMEM : PD_ERR_BACKEND, "OpenCL %s failed: %s (%d)", what,
                    pd_cl_error_name(e), (int)e);
}

/* ---------------------------------------------------------------- discovery */

#define PD_CL_MAX_PLATFORMS 16
#define PD_CL_MAX_DEVICES 64

typedef struct {
    cl_platform_id platform;
    cl_device_id device;
} cl_pair;

/* Every device of every platform, in discovery order. */
static int list_devices(pd_context *ctx, cl_pair *pairs, size_t max, size_t *n)
{
    cl_platform_id plats[PD_CL_MAX_PLATFORMS];
    cl_uint np = 0;
    *n = 0;
    cl_int e = clGetPlatformIDs(PD_CL_MAX_PLATFORMS, plats, &np);
    if (e == -1001 || (e == CL_SUCCESS && np == 0))
        return pd_error(ctx, PD_ERR_UNAVAILABLE, "no OpenCL platform found (install an ICD, e.g. pocl-opencl-icd)");
    if (e != CL_SUCCESS) return pd_cl_fail(ctx, e, "clGetPlatformIDs");
    if (np > PD_CL_MAX_PLATFORMS) np = PD_CL_MAX_PLATFORMS;
    for (cl_uint p = 0; p < np; p++) {
        cl_device_id devs[PD_CL_MAX_DEVICES];
        cl_uint nd = 0;
        e = clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, PD_CL_MAX_DEVICES, devs, &nd);
        if (e == CL_DEVICE_NOT_FOUND) continue;
        if (e != CL_SUCCESS) return pd_cl_fail(ctx, e, "clGetDeviceIDs");
        if (nd > PD_CL_MAX_DEVICES) nd = PD_CL_MAX_DEVICES;
        for (cl_uint d = 0; d < nd && *n < max; d++) {
            pairs[*n].platform = plats[p];
            pairs[*n].device = devs[d];
            (*n)++;
        }
    }
    if (*n == 0) return pd_error(ctx, PD_ERR_UNAVAILABLE, "OpenCL platforms exist but have no device");
    return PD_OK;
}

static void device_info(cl_pair pr, pd_opencl_device_info *info)
{
    memset(info, 0, sizeof *info);
    clGetPlatformInfo(pr.platform, CL_PLATFORM_NAME, sizeof info->platform - 1, info->platform, NULL);
    clGetDeviceInfo(pr.device, CL_DEVICE_NAME, sizeof info->name - 1, info->name, NULL);
    clGetDeviceInfo(pr.device, CL_DEVICE_VERSION, sizeof info->version - 1, info->version, NULL);
    cl_device_type t = 0;
    clGetDeviceInfo(pr.device, CL_DEVICE_TYPE, sizeof t, &t, NULL);
    info->is_gpu = (t & CL_DEVICE_TYPE_GPU) != 0;
    cl_device_fp_config fp = 0;
    clGetDeviceInfo(pr.device, CL_DEVICE_DOUBLE_FP_CONFIG, sizeof fp, &fp, NULL);
    info->has_fp64 = fp != 0;
    cl_uint cu = 0;
    clGetDeviceInfo(pr.device, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof cu, &cu, NULL);
    info->compute_units = cu;
}

pd_status pd_opencl_devices(pd_context *ctx, pd_opencl_device_info *out, size_t max, size_t *n)
{
    cl_pair pairs[PD_CL_MAX_DEVICES];
    size_t np = 0;
    if (n) *n = 0;
    int rc = list_devices(ctx, pairs, PD_CL_MAX_DEVICES, &np);
    if (rc) return rc;
    for (size_t i = 0; i < np && i < max; i++) device_info(pairs[i], &out[i]);
    if (n) *n = np;
    return PD_OK;
}

/* Index of the device cfg asks for, or -1 with the reason in ctx. */
static int pick_device(pd_context *ctx, const pd_backend_config *cfg, cl_pair *chosen, pd_opencl_device_info *info)
{
    cl_pair pairs[PD_CL_MAX_DEVICES];
    size_t np = 0;
    int rc = list_devices(ctx, pairs, PD_CL_MAX_DEVICES, &np);
    if (rc) return rc;
    int pick = -1;
    if (cfg->device >= 0) {
        if ((size_t)cfg->device >= np)
            return pd_error(ctx, PD_ERR_UNAVAILABLE, "OpenCL device %d requested but only %zu device(s) exist",
                            cfg->device, np);
        pick = cfg->device;
    } else {
        for (int pass = 0; pass < 2 && pick < 0; pass++)
            for (size_t i = 0; i < np; i++) {
                device_info(pairs[i], info);
                if (info->has_fp64 && (pass == 1 || info->is_gpu)) {
                    pick = (int)i;
                    break;
                }
            }
        if (pick < 0) return pd_error(ctx, PD_ERR_UNAVAILABLE, "no OpenCL device with double precision (cl_khr_fp64)");
    }
    device_info(pairs[pick], info);
    if (!info->has_fp64)
        return pd_error(ctx, PD_ERR_UNAVAILABLE, "OpenCL device %d (%s) has no double precision (cl_khr_fp64)", pick,
                        info->name);
    *chosen = pairs[pick];
    return PD_OK;
}

/* ---------------------------------------------------------------- state, program cache */

#define PD_CL_CACHE_MAX 16

typedef struct {
    const char *source; /* identity of the embedded source (pointer) */
    char *options;
    cl_program program;
} cl_cached;

typedef struct pd_cl_state {
    cl_platform_id platform;
    cl_device_id device;
    cl_context context;
    cl_command_queue queue;
    cl_cached cache[PD_CL_CACHE_MAX];
    int ncache;
    int is_gpu;
} pd_cl_state;

static pd_status ocl_probe(pd_context *ctx, const pd_backend_config *cfg, char *device, size_t len)
{
    cl_pair pr;
    pd_opencl_device_info info;
    int rc = pick_device(ctx, cfg, &pr, &info);
    if (rc) return rc;
    snprintf(device, len, "%.100s: %.100s (%.90s, %u compute units)", info.platform, info.name, info.version, info.compute_units);
    return PD_OK;
}

static void ocl_close(pd_backend *b)
{
    pd_cl_state *s = b->impl;
    if (!s) return;
    for (int i = 0; i < s->ncache; i++) {
        clReleaseProgram(s->cache[i].program);
        pd_free(b->ctx, s->cache[i].options);
    }
    if (s->queue) clReleaseCommandQueue(s->queue);
    if (s->context) clReleaseContext(s->context);
    pd_free(b->ctx, s);
    b->impl = NULL;
}

static pd_status ocl_open(pd_backend *b)
{
    pd_cl_state *s = pd_calloc(b->ctx, 1, sizeof *s);
    if (!s) return PD_ERR_NOMEM;
    b->impl = s;
    cl_pair pr;
    pd_opencl_device_info info;
    int rc = pick_device(b->ctx, &b->cfg, &pr, &info);
    if (rc) {
        ocl_close(b);
        return rc;
    }
    s->platform = pr.platform;
    s->device = pr.device;
    s->is_gpu = info.is_gpu;
    snprintf(b->device, sizeof b->device, "%.100s: %.100s (%.90s, %u compute units)", info.platform, info.name, info.version,
             info.compute_units);
    cl_int e;
    cl_context_properties props[] = { CL_CONTEXT_PLATFORM, (cl_context_properties)s->platform, 0 };
    s->context = clCreateContext(props, 1, &s->device, NULL, NULL, &e);
    if (e != CL_SUCCESS) {
        s->context = NULL;
        rc = pd_cl_fail(b->ctx, e, "clCreateContext");
        ocl_close(b);
        return rc;
    }
    s->queue = clCreateCommandQueue(s->context, s->device, 0, &e);
    if (e != CL_SUCCESS) {
        s->queue = NULL;
        rc = pd_cl_fail(b->ctx, e, "clCreateCommandQueue");
        ocl_close(b);
        return rc;
    }
    b->lanes = 1;
    b->threads = 1;
    return PD_OK;
}

pd_status pd_cl_program(pd_backend *b, const char *source, const char *extra_options, cl_program *out)
{
    pd_cl_state *s = b->impl;
    char options[1024];
    snprintf(options, sizeof options, "-cl-std=CL1.2%s%s%s", b->cfg.fast_math ? " -cl-fast-relaxed-math" : "",
             extra_options && *extra_options ? " " : "", extra_options ? extra_options : "");
    for (int i = 0; i < s->ncache; i++)
        if (s->cache[i].source == source && strcmp(s->cache[i].options, options) == 0) {
            b->cache_hits++;
            *out = s->cache[i].program;
            return PD_OK;
        }
    if (s->ncache == PD_CL_CACHE_MAX) {
        /* evict the oldest entry (a study uses a handful of option sets) */
        clReleaseProgram(s->cache[0].program);
        pd_free(b->ctx, s->cache[0].options);
        memmove(&s->cache[0], &s->cache[1], (PD_CL_CACHE_MAX - 1) * sizeof s->cache[0]);
        s->ncache--;
    }
    char *opt_copy = pd_strdup(b->ctx, options);
    if (!opt_copy) return PD_ERR_NOMEM;
    cl_int e;
    cl_program p = clCreateProgramWithSource(s->context, 1, &source, NULL, &e);
    if (e != CL_SUCCESS) {
        pd_free(b->ctx, opt_copy);
        return pd_cl_fail(b->ctx, e, "clCreateProgramWithSource");
    }
    e = clBuildProgram(p, 1, &s->device, options, NULL, NULL);
    if (e != CL_SUCCESS) {
        char log[PD_ERRMSG_MAX / 2];
        size_t got = 0;
        log[0] = '\0';
        clGetProgramBuildInfo(p, s->device, CL_PROGRAM_BUILD_LOG, sizeof log - 1, log, &got);
        log[sizeof log - 1] = '\0';
        clReleaseProgram(p);
        pd_free(b->ctx, opt_copy);
        return pd_error(b->ctx, PD_ERR_BACKEND, "OpenCL clBuildProgram failed: %s (%d), options '%s'; build log: %s",
                        pd_cl_error_name(e), (int)e, options, log[0] ? log : "(empty)");
    }
    s->cache[s->ncache].source = source;
    s->cache[s->ncache].options = opt_copy;
    s->cache[s->ncache].program = p;
    s->ncache++;
    b->builds++;
    *out = p;
    return PD_OK;
}

pd_status pd_cl_kernel(pd_backend *b, const char *source, const char *options, const char *name, cl_kernel *out)
{
    cl_program p;
    int rc = pd_cl_program(b, source, options, &p);
    if (rc) return rc;
    cl_int e;
    *out = clCreateKernel(p, name, &e);
    if (e != CL_SUCCESS) {
        *out = NULL;
        return pd_error(b->ctx, PD_ERR_BACKEND, "OpenCL clCreateKernel(%s) failed: %s (%d)", name, pd_cl_error_name(e),
                        (int)e);
    }
    return PD_OK;
}

cl_context pd_cl_context(pd_backend *b) { return ((pd_cl_state *)b->impl)->context; }
cl_command_queue pd_cl_queue(pd_backend *b) { return ((pd_cl_state *)b->impl)->queue; }

pd_status pd_cl_buffer(pd_backend *b, cl_mem_flags flags, size_t bytes, void *host, cl_mem *out)
{
    cl_int e;
    *out = clCreateBuffer(pd_cl_context(b), flags | (host ? CL_MEM_COPY_HOST_PTR : 0), bytes ? bytes : 1, host, &e);
    if (e != CL_SUCCESS) {
        *out = NULL;
        return pd_cl_fail(b->ctx, e, "clCreateBuffer");
    }
    return PD_OK;
}

pd_status pd_cl_poison(pd_backend *b, cl_mem buf, size_t bytes)
{
    /* all-ones bytes: a NaN in every double, 0xffffffff in every word */
    unsigned char pattern = 0xff;
    cl_int e = clEnqueueFillBuffer(pd_cl_queue(b), buf, &pattern, 1, 0, bytes, 0, NULL, NULL);
    return e == CL_SUCCESS ? PD_OK : pd_cl_fail(b->ctx, e, "clEnqueueFillBuffer (poison)");
}

static pd_status ocl_philox(pd_backend *b, unsigned rounds, size_t n, const uint32_t *ctr, const uint32_t *key,
                            uint32_t *out)
{
    cl_kernel k = NULL;
    cl_mem dc = NULL, dk = NULL, dout = NULL;
    int rc = pd_cl_kernel(b, pd_cl_src_pd_batch, "", "pd_cl_philox4x32", &k);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, 4 * n * sizeof *ctr, (void *)ctr, &dc);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, 2 * n * sizeof *key, (void *)key, &dk);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_WRITE_ONLY, 4 * n * sizeof *out, NULL, &dout);
    if (!rc) rc = pd_cl_poison(b, dout, 4 * n * sizeof *out);
    if (!rc) {
        cl_uint r = rounds;
        cl_ulong nn = n;
        cl_int e = clSetKernelArg(k, 0, sizeof r, &r);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 1, sizeof nn, &nn);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 2, sizeof dc, &dc);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 3, sizeof dk, &dk);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 4, sizeof dout, &dout);
        if (e != CL_SUCCESS) rc = pd_cl_fail(b->ctx, e, "clSetKernelArg");
    }
    if (!rc) {
        size_t global = n;
        cl_int e = clEnqueueNDRangeKernel(pd_cl_queue(b), k, 1, NULL, &global, NULL, 0, NULL, NULL);
        if (e != CL_SUCCESS) rc = pd_cl_fail(b->ctx, e, "clEnqueueNDRangeKernel");
    }
    if (!rc) {
        cl_int e = clEnqueueReadBuffer(pd_cl_queue(b), dout, CL_TRUE, 0, 4 * n * sizeof *out, out, 0, NULL, NULL);
        if (e != CL_SUCCESS) rc = pd_cl_fail(b->ctx, e, "clEnqueueReadBuffer");
    }
    if (dc) clReleaseMemObject(dc);
    if (dk) clReleaseMemObject(dk);
    if (dout) clReleaseMemObject(dout);
    if (k) clReleaseKernel(k);
    return rc;
}

/* ---------------------------------------------------------------- vehicle kernel */

static pd_status ocl_vehicle(pd_backend *b, pd_bv_job *job)
{
#define PD_BV_CL_LANE(K, ...) pd_cl_src_pd_batch_veh##K,
#define PD_BV_CL_BLK_SRC(K, ...) pd_cl_src_pd_batch_vblk##K,
    static const char *const SRC[PD_BV_NVARIANTS] = { PD_BV_LIST(PD_BV_CL_LANE) };
    static const char *const SRC_BLOCK[PD_BV_NVARIANTS] = { PD_BV_LIST(PD_BV_CL_BLK_SRC) };
#undef PD_BV_CL_LANE
#undef PD_BV_CL_BLK_SRC
    if (job->variant < 0 || job->variant >= PD_BV_NVARIANTS) return pd_error(b->ctx, PD_ERR_INVALID, "bad kernel variant");
    job->lane_steps = 0.0;
    job->seconds_kernel = 0.0;
    job->cpu_seconds_kernel = 0.0;
    if (job->n == 0) return PD_OK;
    const pd_cl_state *st = b->impl;
    /* block form on CPU devices (one work-item runs a lane block with the C backend's block
     * functions, which the device compiler vectorizes), one lane per work-item on GPUs */
    const int block = b->cfg.opencl_form == PD_OPENCL_FORM_BLOCK ||
                      (b->cfg.opencl_form == PD_OPENCL_FORM_AUTO && !st->is_gpu);
    const size_t rbw = block ? PD_OPENCL_BLOCK_LANES : 1;
    if (job->n > 0x7fffffffu / PD_VEH_NPAR - rbw || (job->n + rbw) * job->nroad > 0x7fffffffu ||
        (job->n + rbw) * job->pstride > 0x7fffffffu)
        return pd_error(b->ctx, PD_ERR_RANGE, "OpenCL vehicle launch of %zu lanes exceeds 32-bit indexing: lower the batch size",
                        job->n);
    pd_context *ctx = b->ctx;
    pd_bv_stage h;
    int rc = pd_bv_stage_prepare(b, job, rbw, &h);
    const size_t W = h.W;
    const size_t bx = PD_VEH_NSTATE * W * sizeof(double), bp = PD_VEH_NPAR * W * sizeof(double);
    const size_t ba = PD_BA_N * W * sizeof(double), br = PD_BR_N * W * sizeof(double);
    const size_t broad = W * job->nroad * sizeof(double);
    const size_t bP = W * job->pstride * sizeof(double);
    cl_kernel k = NULL;
    cl_mem m[8] = { NULL };
    if (!rc) rc = pd_cl_kernel(b, block ? SRC_BLOCK[job->variant] : SRC[job->variant], "",
                               block ? "pd_cl_vehicle_block" : "pd_cl_vehicle", &k);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, bx, h.x, &m[0]);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, bp, h.par, &m[1]);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, job->tire_n * sizeof(double), (void *)job->tire, &m[2]);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, broad, h.road, &m[3]);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, ba, h.aux, &m[4]);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_WRITE, br, NULL, &m[5]);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_WRITE, bP, NULL, &m[6]);
    if (!rc) rc = pd_cl_buffer(b, CL_MEM_READ_ONLY, PD_BG_N * sizeof(double), (void *)job->g, &m[7]);
    if (!rc) rc = pd_cl_poison(b, m[5], br);
    if (!rc) rc = pd_cl_poison(b, m[6], bP);
    const size_t items = block ? W / rbw : job->n;
    if (!rc) {
        /* (n, W, x, par, tire, road, nroad, aux, rs, P, pstride, g): kernels/pd_batch_vehicle_cl.h; n counts
         * work-items (lanes, or lane blocks in the block form) */
        cl_int nn = (cl_int)items, ww = (cl_int)W, rls = (cl_int)job->nroad, ps = (cl_int)job->pstride;
        cl_int e = clSetKernelArg(k, 0, sizeof nn, &nn);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 1, sizeof ww, &ww);
        for (int q = 0; q < 4 && e == CL_SUCCESS; q++) e = clSetKernelArg(k, (cl_uint)(2 + q), sizeof m[q], &m[q]);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 6, sizeof rls, &rls);
        for (int q = 4; q < 7 && e == CL_SUCCESS; q++) e = clSetKernelArg(k, (cl_uint)(3 + q), sizeof m[q], &m[q]);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 10, sizeof ps, &ps);
        if (e == CL_SUCCESS) e = clSetKernelArg(k, 11, sizeof m[7], &m[7]);
        if (e != CL_SUCCESS) rc = pd_cl_fail(ctx, e, "clSetKernelArg (vehicle)");
    }
    if (!rc) {
        cl_int e = clFinish(pd_cl_queue(b));
        /* CPU time of the whole process over the launch: on a CPU device (PoCL) the worker threads'
         * time, the host thread waits in clFinish */
        double t0 = pd_batch_now(), c0 = pd_batch_process_cpu();
        /* block form: one block per work-group, so the device's threads share the blocks */
        size_t local = block ? 1 : 64, global = (items + local - 1) / local * local;
        if (e == CL_SUCCESS) e = clEnqueueNDRangeKernel(pd_cl_queue(b), k, 1, NULL, &global, &local, 0, NULL, NULL);
        if (e == CL_INVALID_WORK_GROUP_SIZE) {
            /* the device takes smaller work-groups only: let it choose */
            global = items;
            e = clEnqueueNDRangeKernel(pd_cl_queue(b), k, 1, NULL, &global, NULL, 0, NULL, NULL);
        }
        if (e == CL_SUCCESS) e = clFinish(pd_cl_queue(b));
        job->seconds_kernel = pd_batch_now() - t0;
        job->cpu_seconds_kernel = pd_batch_process_cpu() - c0;
        if (e != CL_SUCCESS) rc = pd_cl_fail(ctx, e, "vehicle kernel (clEnqueueNDRangeKernel / clFinish)");
    }
    if (!rc) {
        cl_int e = clEnqueueReadBuffer(pd_cl_queue(b), m[5], CL_TRUE, 0, br, h.rs, 0, NULL, NULL);
        if (e == CL_SUCCESS) e = clEnqueueReadBuffer(pd_cl_queue(b), m[6], CL_TRUE, 0, bP, h.P, 0, NULL, NULL);
        if (e != CL_SUCCESS) rc = pd_cl_fail(ctx, e, "clEnqueueReadBuffer (vehicle)");
    }
    for (int q = 0; q < 8; q++)
        if (m[q]) clReleaseMemObject(m[q]);
    if (k) clReleaseKernel(k);
    if (!rc) rc = pd_bv_stage_finish(b, &h);
    pd_bv_stage_free(ctx, &h);
    return rc;
}

const pd_backend_ops pd_backend_ops_opencl = {
    PD_BACKEND_OPENCL, "opencl", ocl_probe, ocl_open, ocl_close, ocl_philox, ocl_vehicle,
};
