/* pavedyn CLI — `pavedyn bench`: throughput of every compiled backend (command-line tool).
 *
 * Measures in one run: the OpenBLAS DGEMM reference rate (cblas_dgemm, with the OpenBLAS kernel
 * that ran) with 1 thread and with the backend threads, BEFORE and AFTER the backends (a shared
 * machine's load changes during a run: each fraction uses the mean of the two), and for each backend
 * that is compiled and finds its device, for each vehicle of the default study (data/vehicles:
 * single, walking_beam, four_spring; adaptive tire): vehicle-steps/s of the batch vehicle kernel
 * (kernel time only), realizations/s of the whole fleet run (wall clock of pd_fleet_run: draws, road
 * synthesis, packing, kernel, results) and of the kernel alone, the counted model flops per step
 * (docs/batch.md "Flop count"), the achieved flop rate and its fraction of the DGEMM rate with the
 * same number of CPU threads. Also the Philox4x32-10 blocks/s of the RNG kernel (integer work).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "pd_bench.h"

const char pd_cli_help_bench[] = "throughput of every compiled backend vs the DGEMM rate of this machine";

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define BENCH_VEHICLES 3
static const char *const VEHICLES[BENCH_VEHICLES] = { "single", "walking_beam", "four_spring" };

typedef struct {
    int ok;
    char why[320];
    double steps_per_s, steps_per_cpu_s, realizations_per_s, realizations_per_s_kernel, flops_per_step, fpops_per_step, realizations,
        seconds, kernel_seconds, kernel_cpu_seconds;
    int variant;
} vehicle_row;

typedef struct {
    pd_backend_kind kind;
    int ok;
    char device[320];
    char why[256];
    int lanes, threads;
    double rng_blocks_per_s;
    vehicle_row veh[BENCH_VEHICLES];
} bench_row;

/* A one-vehicle study for the benchmark: 55 mph, the baseline road, 5 slabs of which the last is
 * analysed (about 3700 steps per realization). */
static int bench_study(pd_context *ctx, const char *data_dir, const char *vehicle, pd_study *s)
{
    char text[2048];
    snprintf(text, sizeof text,
             "[study]\nname = bench_%s\nseed = 2024\nrealizations = 1000000\nslabs = 5\nslabs_analysed = 1\n"
             "[vehicle.%s]\nfile = %s/vehicles/%s.ini\nshare = 1\n"
             "[dist.speed]\nkind = fixed\nvalue = 55 mph\n[dist.roughness_sv]\nkind = fixed\nvalue = 10e-6\n",
             vehicle, vehicle, data_dir, vehicle);
    pd_ini *ini = NULL;
    int rc = pd_ini_load_string(ctx, "bench.ini", text, &ini);
    if (rc) return rc;
    pd_study_from_ini(ctx, ini, NULL, s);
    rc = pd_ini_finish(ini);
    pd_ini_destroy(ini);
    return rc;
}

/* One backend's measurement of one vehicle: fleet batches of `batch` realizations after one warm-up
 * batch (program builds, first touch); the backends of a run take turns (bench_vehicles). */
typedef struct {
    pd_fleet *f;
    size_t batch;
    uint32_t next;
    int rc;
    char why[320]; /* the failure's message, taken when it happened (the backends share ctx) */
    double steps, kern, cpu, wall, n;
} vehicle_run;

static void vehicle_run_start(pd_context *ctx, pd_backend *b, const pd_study *s, size_t batch, vehicle_run *m)
{
    memset(m, 0, sizeof *m);
    m->batch = batch;
    m->rc = pd_fleet_create(ctx, s, b, batch, &m->f);
    if (!m->rc) m->rc = pd_fleet_run(m->f, 0, batch, NULL, NULL);
    if (m->rc) snprintf(m->why, sizeof m->why, "%s", pd_context_last_error(ctx));
    m->next = (uint32_t)batch;
}

/* Timed batches until this backend's fleet time reaches `until` seconds. */
static void vehicle_run_until(pd_context *ctx, vehicle_run *m, double until)
{
    while (!m->rc && m->wall < until) {
        m->rc = pd_fleet_run(m->f, m->next, m->batch, NULL, NULL);
        pd_fleet_run_stats st;
        pd_fleet_last_run(m->f, &st);
        m->steps += st.lane_steps;
        m->kern += st.seconds_kernel;
        m->cpu += st.cpu_seconds_kernel;
        m->wall += st.seconds;
        m->n += (double)m->batch;
        m->next += (uint32_t)m->batch;
    }
    if (m->rc && !m->why[0]) snprintf(m->why, sizeof m->why, "%s", pd_context_last_error(ctx));
}

static void vehicle_run_finish(vehicle_run *m, vehicle_row *r)
{
    memset(r, 0, sizeof *r);
    if (m->rc) {
        snprintf(r->why, sizeof r->why, "%s", m->why);
    } else {
        pd_fleet_type_info ti;
        pd_fleet_type(m->f, 0, &ti);
        r->ok = 1;
        r->flops_per_step = ti.flops_per_step;
        r->fpops_per_step = ti.fp_ops_per_step;
        r->variant = ti.variant;
        r->steps_per_s = m->steps / m->kern;
        r->steps_per_cpu_s = m->cpu > 0.0 ? m->steps / m->cpu : NAN; /* per core-second */
        r->realizations_per_s = m->n / m->wall;
        r->realizations_per_s_kernel = m->n / m->kern;
        r->realizations = m->n;
        r->seconds = m->wall;
        r->kernel_seconds = m->kern;
        r->kernel_cpu_seconds = m->cpu;
    }
    pd_fleet_destroy(m->f);
    m->f = NULL;
}

/* Slices per measurement: the backends of a run measure a vehicle in turns of seconds / BENCH_SLICES
 * each (every backend warmed up first), so a shared machine's load swings reach all of them alike. */
#define BENCH_SLICES 4

/* Vehicle v on every backend of the run that opened, interleaved (see BENCH_SLICES). */
static void bench_vehicles(pd_context *ctx, pd_backend *const *bk, bench_row *rows, int nrows, const size_t *batch,
                           const pd_study *s, int v, double seconds)
{
    vehicle_run m[PD_BACKEND_KIND_COUNT];
    for (int k = 0; k < nrows; k++)
        if (rows[k].ok) vehicle_run_start(ctx, bk[k], s, batch[k], &m[k]);
    for (int q = 1; q <= BENCH_SLICES; q++)
        for (int k = 0; k < nrows; k++)
            if (rows[k].ok) vehicle_run_until(ctx, &m[k], seconds * q / BENCH_SLICES);
    for (int k = 0; k < nrows; k++)
        if (rows[k].ok) vehicle_run_finish(&m[k], &rows[k].veh[v]);
}

/* The damage stage beside the vehicle integration, same run (issue 9): the embedded default study
 * (its pavement, curve, wander and condition) on the simd backend (scalar when simd cannot run), in
 * batches of 64 realizations after one warm-up batch, until `seconds` have passed; the vehicle time
 * is the wall time of pd_fleet_run (road synthesis, packing and integration), the damage time that
 * of pd_fleet_damage_add (grouping, superposition, cycles, fatigue, accumulation). The plan is built
 * once before (its time reported apart). */
typedef struct {
    int ok;
    char why[320];
    const char *backend;
    int threads;
    double realizations, vehicle_s, kernel_s, damage_s, damage_flops, vehicle_flops, plan_s;
    size_t points;
} damage_row;

#define BENCH_DAMAGE_TARGET 0.25 /* issue 9: damage stage <= 25 % of the vehicle integration per realization */

static void bench_damage(pd_context *ctx, int threads, double seconds, damage_row *r)
{
    memset(r, 0, sizeof *r);
    pd_study *s = malloc(sizeof *s);
    pd_backend *b = NULL;
    pd_fleet *f = NULL;
    pd_fleet_damage *d = NULL;
    int rc = s ? pd_study_load_default(ctx, s, NULL, 0) : PD_ERR_NOMEM;
    pd_backend_config cfg;
    pd_backend_config_default(&cfg);
    cfg.threads = threads;
    cfg.kind = PD_BACKEND_SIMD;
    if (!rc && pd_backend_create(ctx, &cfg, &b) != PD_OK) {
        cfg.kind = PD_BACKEND_SCALAR;
        rc = pd_backend_create(ctx, &cfg, &b);
    }
    const size_t batch = 64;
    if (!rc) rc = pd_fleet_create(ctx, s, b, batch, &f);
    if (!rc) rc = pd_fleet_damage_create(ctx, s, f, pd_backend_threads(b), &d);
    const pd_realization_result *rr;
    const pd_realization *pp;
    if (!rc) rc = pd_fleet_run(f, 0, batch, &rr, &pp);
    if (!rc) rc = pd_fleet_damage_add(d, rr, pp, batch); /* warm-up: workspaces, first touch */
    pd_fleet_damage_cost c0, c1;
    pd_fleet_damage_cost_of(d, &c0);
    uint32_t next = (uint32_t)batch;
    double wall = 0.0;
    while (!rc && wall < seconds) {
        rc = pd_fleet_run(f, next, batch, &rr, &pp);
        pd_fleet_run_stats st;
        pd_fleet_last_run(f, &st);
        r->vehicle_s += st.seconds;
        r->kernel_s += st.seconds_kernel;
        r->vehicle_flops += st.flops;
        double t0 = now_s();
        if (!rc) rc = pd_fleet_damage_add(d, rr, pp, batch);
        wall += st.seconds + (now_s() - t0);
        r->realizations += (double)batch;
        next += (uint32_t)batch;
    }
    if (rc) {
        snprintf(r->why, sizeof r->why, "%s", pd_context_last_error(ctx));
    } else {
        pd_fleet_damage_cost_of(d, &c1);
        pd_damage_info info;
        pd_damage_plan_info(pd_fleet_damage_plan(d), &info);
        r->ok = 1;
        r->backend = pd_backend_name(pd_backend_kind_of(b));
        r->threads = c1.threads;
        r->damage_s = c1.seconds - c0.seconds;
        r->damage_flops = c1.flops - c0.flops;
        r->plan_s = c1.seconds_plan;
        r->points = info.n_points;
    }
    pd_fleet_damage_destroy(d);
    pd_fleet_destroy(f);
    pd_backend_destroy(b);
    free(s);
}

/* Philox blocks/s: repeat batches of n pairs until `seconds` have passed. */
static int bench_rng(pd_context *ctx, pd_backend *b, double seconds, double *rate)
{
    const size_t n = 1u << 20;
    uint32_t *ctr = malloc(4 * n * sizeof *ctr), *key = malloc(2 * n * sizeof *key), *out = malloc(4 * n * sizeof *out);
    if (!ctr || !key || !out) {
        free(ctr);
        free(key);
        free(out);
        return PD_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        ctr[4 * i] = (uint32_t)i;
        ctr[4 * i + 1] = ctr[4 * i + 2] = ctr[4 * i + 3] = 0;
        key[2 * i] = 1;
        key[2 * i + 1] = (uint32_t)(i >> 3);
    }
    int rc = pd_backend_philox4x32(b, 10, n, ctr, key, out); /* warm-up: program build, first touch */
    double t0 = now_s(), t = 0;
    long reps = 0;
    while (!rc && t < seconds) {
        rc = pd_backend_philox4x32(b, 10, n, ctr, key, out);
        reps++;
        t = now_s() - t0;
    }
    (void)ctx;
    *rate = rc ? NAN : (double)n * (double)reps / t;
    free(ctr);
    free(key);
    free(out);
    return rc;
}

static const char BENCH_USAGE[] =
    "usage: pavedyn bench [--json] [--backend NAME[,NAME...]] [--threads N] [--seconds S]\n"
    "                     [--dgemm-n N] [--native-blas] [--no-damage]\n\n"
    "Measures the OpenBLAS DGEMM rate and the throughput of every compiled backend\n"
    "that finds its device, in the same run. A backend that cannot run is listed\n"
    "with the reason.\n";

int pd_cli_cmd_bench(int argc, char **argv)
{
    int json = 0, native_blas = 0, no_damage = 0;
    long long threads_ll = 0, dgemm_ll = 1024;
    double seconds = 1.0;
    const char *only = NULL;
    const pd_cli_option opts[] = {
        PD_CLI_STR_OPT("--backend", &only, "NAME[,NAME...]", "backends to measure (default: scalar,simd,opencl,cuda)"),
        PD_CLI_INT_OPT("--threads", &threads_ll, 1, 4096, "N",
                       "threads of the simd backend and of OpenBLAS (default: OpenMP's)"),
        PD_CLI_NUM_OPT("--seconds", &seconds, ((pd_range){ 0.0, 600.0, PD_LO_OPEN }), "S",
                       "time per measurement (default 1)"),
        PD_CLI_INT_OPT("--dgemm-n", &dgemm_ll, 16, 8192, "N", "DGEMM matrix order (default 1024)"),
        PD_CLI_FLAG_OPT("--no-damage", &no_damage, "skip the damage stage measurement (default study, simd)"),
        PD_CLI_FLAG_OPT("--native-blas", &native_blas,
                        "unset OPENBLAS_CORETYPE and restart, so OpenBLAS picks its\n"
                        "kernel for this CPU (the output says it was unset)"),
        PD_CLI_FLAG_OPT("--json", &json,
                        "print {dgemm, backends, ratios, rng, damage} on stdout (SI units); backends:\n"
                        "[{name, vehicle, vehicle_steps_per_s, fraction_of_dgemm, ...}]; damage:\n"
                        "{vehicle_ms_per_realization, damage_ms_per_realization, damage_to_vehicle, ...}"),
        PD_CLI_END,
    };
    const pd_cli_spec spec = { .sub = "bench", .usage = BENCH_USAGE, .opts = opts };
    PD_CLI_PARSE_OR_RETURN(&spec, argc, argv, NULL);
    int threads = (int)threads_ll, dgemm_n = (int)dgemm_ll, damage = !no_damage;
    const char *coretype = getenv("OPENBLAS_CORETYPE");
    int unset_note = getenv("PD_BENCH_UNSET_CORETYPE") != NULL;
    if (native_blas && coretype && !unset_note) {
        /* OpenBLAS reads OPENBLAS_CORETYPE when it is loaded: restart without it */
        setenv("PD_BENCH_UNSET_CORETYPE", coretype, 1);
        unsetenv("OPENBLAS_CORETYPE");
        execv("/proc/self/exe", argv - 1);
        return pd_cli_fail(PD_EXIT_FAIL, "bench", "--native-blas: cannot restart /proc/self/exe");
    }
    pd_context *ctx = pd_cli_context("bench", 0);
    if (!ctx) return PD_EXIT_FAIL;
    if (threads) pd_context_set_threads(ctx, threads);

    /* DGEMM before the backends, with 1 thread (the scalar backend's reference) and with the simd
     * backend's threads (the others' reference: its default is OpenMP's, as the backend's) */
    int nthr = threads;
    if (!nthr) {
        pd_backend_config c0;
        pd_backend_config_default(&c0);
        c0.kind = PD_BACKEND_SIMD;
        pd_backend *b0 = NULL;
        if (pd_backend_create(ctx, &c0, &b0) == PD_OK) nthr = pd_backend_threads(b0);
        pd_backend_destroy(b0);
    }
    if (nthr < 1) nthr = (int)sysconf(_SC_NPROCESSORS_ONLN);
    if (nthr < 1) nthr = 1;
    pd_dgemm_rate dgb, dgb1, dg, dg1;
    {
        int rc = pd_dgemm_measure(ctx, dgemm_n, 1, seconds, &dgb1);
        if (!rc) rc = pd_dgemm_measure(ctx, dgemm_n, nthr, seconds, &dgb);
        if (rc) {
            int code = pd_cli_fail(PD_EXIT_FAIL, "bench", "DGEMM: %s", pd_context_last_error(ctx));
            pd_context_destroy(ctx);
            return code;
        }
    }

    bench_row rows[PD_BACKEND_KIND_COUNT];
    int nrows = 0;
    char data_dir[1024] = "", data_why[320] = "";
    int have_data = pd_study_data_dir(ctx, data_dir, sizeof data_dir) == PD_OK;
    if (!have_data) snprintf(data_why, sizeof data_why, "%s", pd_context_last_error(ctx));
    pd_backend *bk[PD_BACKEND_KIND_COUNT] = { NULL };
    size_t batch[PD_BACKEND_KIND_COUNT] = { 0 };
    for (int k = PD_BACKEND_SCALAR; k < PD_BACKEND_KIND_COUNT; k++) {
        if (only) {
            const char *nm = pd_backend_name((pd_backend_kind)k);
            const char *p = strstr(only, nm);
            size_t l = strlen(nm);
            if (!p || (p != only && p[-1] != ',') || (p[l] != '\0' && p[l] != ',')) continue;
        }
        bench_row *r = &rows[nrows];
        pd_backend **b = &bk[nrows++];
        memset(r, 0, sizeof *r);
        r->kind = (pd_backend_kind)k;
        r->rng_blocks_per_s = NAN;
        pd_backend_config cfg;
        pd_backend_config_default(&cfg);
        cfg.kind = r->kind;
        cfg.threads = threads;
        int rc = pd_backend_create(ctx, &cfg, b);
        if (rc) {
            snprintf(r->why, sizeof r->why, "%s", pd_context_last_error(ctx));
            continue;
        }
        r->ok = 1;
        snprintf(r->device, sizeof r->device, "%s", pd_backend_device(*b));
        r->lanes = pd_backend_lanes(*b);
        r->threads = pd_backend_threads(*b);
        if (bench_rng(ctx, *b, seconds, &r->rng_blocks_per_s)) {
            r->ok = 0;
            snprintf(r->why, sizeof r->why, "%s", pd_context_last_error(ctx));
        }
        /* launch size: whole SIMD blocks on every thread; devices get enough work-items to fill them */
        batch[nrows - 1] = r->kind == PD_BACKEND_SCALAR ? 1
                           : r->kind == PD_BACKEND_SIMD ? (size_t)(r->lanes * r->threads * 2)
                           : r->kind == PD_BACKEND_OPENCL ? 256 : 4096;
    }
    /* the vehicles one after another, the backends taking turns on each (bench_vehicles) */
    for (int v = 0; v < BENCH_VEHICLES; v++) {
        pd_study *st = have_data ? malloc(sizeof *st) : NULL;
        const char *why = !have_data ? data_why : NULL;
        if (have_data && (!st || bench_study(ctx, data_dir, VEHICLES[v], st) != PD_OK))
            why = st ? pd_context_last_error(ctx) : "out of memory";
        if (why) {
            for (int k = 0; k < nrows; k++) snprintf(rows[k].veh[v].why, sizeof rows[k].veh[v].why, "%s", why);
        } else {
            bench_vehicles(ctx, bk, rows, nrows, batch, st, v, seconds);
        }
        free(st);
    }
    for (int k = 0; k < nrows; k++) pd_backend_destroy(bk[k]);
    if (only && nrows == 0) {
        pd_context_destroy(ctx);
        return pd_cli_fail(PD_EXIT_INPUT, "bench", "--backend %s: no known backend named (auto is not measured)", only);
    }
    damage_row dmg;
    memset(&dmg, 0, sizeof dmg);
    if (damage) {
        if (have_data) bench_damage(ctx, threads, seconds, &dmg);
        else snprintf(dmg.why, sizeof dmg.why, "%s", data_why);
    } else {
        snprintf(dmg.why, sizeof dmg.why, "skipped (--no-damage)");
    }
    /* DGEMM after the backends (OpenBLAS keeps the last thread count, so give it) */
    int rc = pd_dgemm_measure(ctx, dgemm_n, 1, seconds, &dg1);
    if (!rc) rc = pd_dgemm_measure(ctx, dgemm_n, nthr, seconds, &dg);
    if (rc) {
        int code = pd_cli_fail(PD_EXIT_FAIL, "bench", "DGEMM: %s", pd_context_last_error(ctx));
        pd_context_destroy(ctx);
        return code;
    }
    /* the references: mean of the rates before and after */
    const double ref_n = 0.5 * (dgb.flops_per_s + dg.flops_per_s), ref_1 = 0.5 * (dgb1.flops_per_s + dg1.flops_per_s);
    const char *unset_from = getenv("PD_BENCH_UNSET_CORETYPE");
    if (json) {
        pd_json j;
        pd_json_init(&j, stdout);
        pd_json_obj_begin(&j, NULL);
        pd_json_num(&j, "dgemm_gflops_before", dgb.flops_per_s * 1e-9);
        pd_json_num(&j, "dgemm_gflops_after", dg.flops_per_s * 1e-9);
        pd_json_obj_begin(&j, "dgemm");
        pd_json_int(&j, "n", dg.n);
        pd_json_int(&j, "threads", dg.threads);
        pd_json_num(&j, "flops_per_s", ref_n);
        pd_json_num(&j, "flops_per_s_before", dgb.flops_per_s);
        pd_json_num(&j, "flops_per_s_after", dg.flops_per_s);
        pd_json_str(&j, "openblas_core", dg.corename);
        pd_json_str(&j, "openblas_coretype_env", dg.coretype_env);
        pd_json_str(&j, "openblas_coretype_unset", unset_from ? unset_from : "");
        pd_json_num(&j, "flops_per_s_1_thread", ref_1);
        pd_json_num(&j, "flops_per_s_1_thread_before", dgb1.flops_per_s);
        pd_json_num(&j, "flops_per_s_1_thread_after", dg1.flops_per_s);
        pd_json_obj_end(&j);
        pd_json_arr_begin(&j, "backends");
        for (int k = 0; k < nrows; k++) {
            const bench_row *r = &rows[k];
            if (!r->ok) continue;
            for (int v = 0; v < BENCH_VEHICLES; v++) {
                const vehicle_row *vr = &r->veh[v];
                double ref = r->kind == PD_BACKEND_SCALAR ? ref_1 : ref_n;
                pd_json_obj_begin(&j, NULL);
                pd_json_str(&j, "name", pd_backend_name(r->kind));
                pd_json_str(&j, "vehicle", VEHICLES[v]);
                pd_json_bool(&j, "available", vr->ok);
                if (vr->ok) {
                    pd_json_num(&j, "vehicle_steps_per_s", vr->steps_per_s);
                    pd_json_num(&j, "realizations_per_s_wall", vr->realizations_per_s);
                    pd_json_num(&j, "realizations_per_s_kernel", vr->realizations_per_s_kernel);
                    pd_json_num(&j, "realizations_per_s", vr->realizations_per_s);
                    pd_json_num(&j, "model_flops_per_step", vr->flops_per_step);
                    pd_json_num(&j, "model_flops_per_s", vr->steps_per_s * vr->flops_per_step);
                    pd_json_num(&j, "fraction_of_dgemm", vr->steps_per_s * vr->flops_per_step / ref);
                    pd_json_num(&j, "dgemm_reference_flops_per_s", ref);
                    pd_json_num(&j, "fp_ops_per_step", vr->fpops_per_step);
                    pd_json_num(&j, "fraction_of_dgemm_fp_ops", vr->steps_per_s * vr->fpops_per_step / ref);
                    pd_json_int(&j, "kernel_variant", vr->variant);
                    pd_json_num(&j, "realizations", vr->realizations);
                    pd_json_num(&j, "seconds", vr->seconds);
                    pd_json_num(&j, "kernel_seconds", vr->kernel_seconds);
                    pd_json_num(&j, "kernel_cpu_seconds", vr->kernel_cpu_seconds);
                    pd_json_num(&j, "vehicle_steps_per_cpu_s", vr->steps_per_cpu_s);
                } else {
                    pd_json_str(&j, "reason", vr->why);
                }
                pd_json_obj_end(&j);
            }
        }
        pd_json_arr_end(&j);
        pd_json_arr_begin(&j, "ratios");
        for (int v = 0; v < BENCH_VEHICLES; v++) {
            double rate[PD_BACKEND_KIND_COUNT], crate[PD_BACKEND_KIND_COUNT];
            for (int q = 0; q < PD_BACKEND_KIND_COUNT; q++) rate[q] = crate[q] = NAN;
            for (int k = 0; k < nrows; k++)
                if (rows[k].ok && rows[k].veh[v].ok) {
                    rate[rows[k].kind] = rows[k].veh[v].steps_per_s;
                    crate[rows[k].kind] = rows[k].veh[v].steps_per_cpu_s;
                }
            pd_json_obj_begin(&j, NULL);
            pd_json_str(&j, "vehicle", VEHICLES[v]);
            pd_json_num(&j, "simd_over_scalar", rate[PD_BACKEND_SIMD] / rate[PD_BACKEND_SCALAR]);
            pd_json_num(&j, "opencl_over_simd", rate[PD_BACKEND_OPENCL] / rate[PD_BACKEND_SIMD]);
            /* steps per CPU-second: the code's cost, without the share of the cores other jobs took */
            pd_json_num(&j, "opencl_over_simd_cpu", crate[PD_BACKEND_OPENCL] / crate[PD_BACKEND_SIMD]);
            pd_json_num(&j, "cuda_over_simd", rate[PD_BACKEND_CUDA] / rate[PD_BACKEND_SIMD]);
            pd_json_obj_end(&j);
        }
        pd_json_arr_end(&j);
        pd_json_arr_begin(&j, "rng");
        for (int k = 0; k < nrows; k++) {
            pd_json_obj_begin(&j, NULL);
            pd_json_str(&j, "name", pd_backend_name(rows[k].kind));
            pd_json_bool(&j, "available", rows[k].ok);
            if (rows[k].ok) {
                pd_json_str(&j, "device", rows[k].device);
                pd_json_int(&j, "lanes", rows[k].lanes);
                pd_json_int(&j, "threads", rows[k].threads);
                pd_json_num(&j, "philox_blocks_per_s", rows[k].rng_blocks_per_s);
            } else {
                pd_json_str(&j, "reason", rows[k].why);
            }
            pd_json_obj_end(&j);
        }
        pd_json_arr_end(&j);
        pd_json_obj_begin(&j, "damage");
        pd_json_bool(&j, "available", dmg.ok);
        if (dmg.ok) {
            double n = dmg.realizations;
            pd_json_str(&j, "study", "baseline (embedded)");
            pd_json_str(&j, "backend", dmg.backend);
            pd_json_int(&j, "threads", dmg.threads);
            pd_json_num(&j, "realizations", n);
            pd_json_int(&j, "response_points", (long long)dmg.points);
            pd_json_num(&j, "vehicle_ms_per_realization", 1e3 * dmg.vehicle_s / n);
            pd_json_num(&j, "vehicle_kernel_ms_per_realization", 1e3 * dmg.kernel_s / n);
            pd_json_num(&j, "damage_ms_per_realization", 1e3 * dmg.damage_s / n);
            pd_json_num(&j, "damage_to_vehicle", dmg.damage_s / dmg.vehicle_s);
            pd_json_num(&j, "target_damage_to_vehicle", BENCH_DAMAGE_TARGET);
            pd_json_bool(&j, "meets_target", dmg.damage_s <= BENCH_DAMAGE_TARGET * dmg.vehicle_s);
            pd_json_num(&j, "damage_flops_per_realization", dmg.damage_flops / n);
            pd_json_num(&j, "damage_flops_per_s", dmg.damage_flops / dmg.damage_s);
            pd_json_num(&j, "vehicle_flops_per_realization", dmg.vehicle_flops / n);
            pd_json_num(&j, "plan_s", dmg.plan_s);
        } else {
            pd_json_str(&j, "reason", dmg.why);
        }
        pd_json_obj_end(&j);
        pd_json_obj_end(&j);
        pd_json_finish(&j);
    } else {
        printf("DGEMM reference: n=%d, %d thread(s), %.2f GFLOP/s (before %.2f, after %.2f), OpenBLAS kernel %s", dg.n,
               dg.threads, ref_n * 1e-9, dgb.flops_per_s * 1e-9, dg.flops_per_s * 1e-9, dg.corename);
        if (unset_from) printf(" (OPENBLAS_CORETYPE=%s was unset for this run)", unset_from);
        else if (dg.coretype_env[0]) printf(" (forced by OPENBLAS_CORETYPE=%s)", dg.coretype_env);
        printf("\n           1 thread: %.2f GFLOP/s (before %.2f, after %.2f)\n", ref_1 * 1e-9, dgb1.flops_per_s * 1e-9,
               dg1.flops_per_s * 1e-9);
        printf("\n%-8s %-14s %s\n", "backend", "Philox blk/s", "device");
        for (int k = 0; k < nrows; k++) {
            if (rows[k].ok)
                printf("%-8s %-14.4g %s\n", pd_backend_name(rows[k].kind), rows[k].rng_blocks_per_s, rows[k].device);
            else printf("%-8s %-14s unavailable: %s\n", pd_backend_name(rows[k].kind), "-", rows[k].why);
        }
        printf("\nvehicle kernel (adaptive tire, 50 springs, 55 mph; real./s: whole pipeline, wall clock):\n"
               "%-8s %-13s %12s %10s %9s %9s %9s\n",
               "backend", "vehicle", "steps/s", "real./s", "flop/step", "GFLOP/s", "of DGEMM");
        for (int k = 0; k < nrows; k++) {
            if (!rows[k].ok) continue;
            for (int v = 0; v < BENCH_VEHICLES; v++) {
                const vehicle_row *vr = &rows[k].veh[v];
                double ref = rows[k].kind == PD_BACKEND_SCALAR ? ref_1 : ref_n;
                if (vr->ok)
                    printf("%-8s %-13s %12.4g %10.4g %9.0f %9.3f %8.1f%%\n", pd_backend_name(rows[k].kind), VEHICLES[v],
                           vr->steps_per_s, vr->realizations_per_s, vr->flops_per_step,
                           vr->steps_per_s * vr->flops_per_step * 1e-9, 100.0 * vr->steps_per_s * vr->flops_per_step / ref);
                else printf("%-8s %-13s unavailable: %s\n", pd_backend_name(rows[k].kind), VEHICLES[v], vr->why);
            }
        }
        printf("(scalar against the 1-thread DGEMM, the others against DGEMM with the backend's threads; DGEMM = mean of the\n"
               " rates measured before and after the backends)\n");
        if (dmg.ok) {
            double n = dmg.realizations;
            printf("\ndamage stage, embedded default study (%zu response points), %s backend, %d thread(s), %.0f "
                   "realizations:\n  vehicle integration %.3f ms/realization (kernel %.3f), damage stage %.3f "
                   "ms/realization: ratio %.3f (target <= %.2f: %s)\n  damage %.4g flop/realization (%.3f GFLOP/s); "
                   "plan built once in %.1f s\n",
                   dmg.points, dmg.backend, dmg.threads, n, 1e3 * dmg.vehicle_s / n, 1e3 * dmg.kernel_s / n,
                   1e3 * dmg.damage_s / n, dmg.damage_s / dmg.vehicle_s, BENCH_DAMAGE_TARGET,
                   dmg.damage_s <= BENCH_DAMAGE_TARGET * dmg.vehicle_s ? "met" : "NOT met", dmg.damage_flops / n,
                   1e-9 * dmg.damage_flops / dmg.damage_s, dmg.plan_s);
        } else {
            printf("\ndamage stage: %s\n", dmg.why);
        }
    }
    pd_context_destroy(ctx);
    return PD_EXIT_OK;
}
