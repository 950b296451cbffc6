/* pavedyn — DGEMM reference rate (batch module).
 *
 * The benchmark states kernel speed as counted model flops over the rate of
 * OpenBLAS cblas_dgemm measured in the same run (design overview, "Performance
 * facts"). The rate depends on which OpenBLAS kernel family runs
 * (openblas_get_corename(); OPENBLAS_CORETYPE forces one), so both are reported.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cblas.h>

#include "pavedyn/batch.h"
#include "pd_internal.h"
#include "pd_bench.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

pd_status pd_dgemm_measure(pd_context *ctx, int n, int threads, double min_seconds, pd_dgemm_rate *out)
{
    if (!ctx || !out) return pd_error(ctx, PD_ERR_INVALID, "pd_dgemm_measure: NULL argument");
    if (n < 16 || n > 8192) return pd_error(ctx, PD_ERR_INVALID, "DGEMM order %d not in 16..8192", n);
    if (!(min_seconds > 0.0) || min_seconds > 600.0)
        return pd_error(ctx, PD_ERR_INVALID, "DGEMM timing %g s not in (0, 600]", min_seconds);
    memset(out, 0, sizeof *out);
    size_t nn = (size_t)n * (size_t)n;
    double *a = pd_malloc(ctx, nn * sizeof *a), *bm = pd_malloc(ctx, nn * sizeof *bm), *c = pd_calloc(ctx, nn, sizeof *c);
    if (!a || !bm || !c) {
        pd_free(ctx, a);
        pd_free(ctx, bm);
        pd_free(ctx, c);
        return PD_ERR_NOMEM;
    }
    /* deterministic, well-scaled operands (values in [-0.5, 0.5)) */
    for (size_t i = 0; i < nn; i++) {
        a[i] = (double)((i * 2654435761u) % 1000u) / 1000.0 - 0.5;
        bm[i] = (double)((i * 40503u + 17u) % 1000u) / 1000.0 - 0.5;
    }
    if (threads > 0) openblas_set_num_threads(threads);
    out->threads = openblas_get_num_threads();
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, a, n, bm, n, 0.0, c, n); /* warm-up */
    int reps = 0;
    double t0 = now_s(), t;
    do {
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, a, n, bm, n, 0.0, c, n);
        reps++;
        t = now_s() - t0;
    } while (t < min_seconds);
    int finite = isfinite(c[0]) && isfinite(c[nn - 1]);
    pd_free(ctx, a);
    pd_free(ctx, bm);
    pd_free(ctx, c);
    if (!finite) return pd_error(ctx, PD_ERR_NUMERIC, "DGEMM produced a non-finite result");
    out->n = n;
    out->repetitions = reps;
    out->seconds = t;
    out->flops_per_s = 2.0 * (double)n * (double)n * (double)n * reps / t;
    const char *core = openblas_get_corename();
    snprintf(out->corename, sizeof out->corename, "%s", core ? core : "unknown");
    const char *env = getenv("OPENBLAS_CORETYPE");
    snprintf(out->coretype_env, sizeof out->coretype_env, "%s", env ? env : "");
    return PD_OK;
}

int pd_blas_pin_single_thread(void)
{
    int before = openblas_get_num_threads();
    if (before != 1) openblas_set_num_threads(1);
    return before;
}
