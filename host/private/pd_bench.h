/* pavedyn — measurement hooks of the library for `pavedyn bench`, the bench/ programs and the
 * tests (batch module; internal, not installed): the OpenBLAS DGEMM reference rate and the
 * backends' Philox4x32 kernel (the RNG known-answer check of every backend, tests/kernels/),
 * and the OpenBLAS thread pin of the CLI's OpenMP commands.
 * They are tools of this project, not part of the public API (issue 13 item 4).
 */
#ifndef PAVEDYN_BENCH_HOOKS_H
#define PAVEDYN_BENCH_HOOKS_H

#include <stddef.h>
#include <stdint.h>

#include "pavedyn/batch.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Philox4x32-R (Random123) for n independent (counter, key) pairs, computed by
 * the backend's own kernel (the RNG known-answer check of every backend).
 * ctr[4n], key[2n], out[4n]; rounds 1..16 (10 is Philox4x32-10). */
pd_status pd_backend_philox4x32(pd_backend *b, unsigned rounds, size_t n, const uint32_t *ctr, const uint32_t *key,
                                uint32_t *out);

/* ---- DGEMM reference rate (OpenBLAS cblas_dgemm), measured in the same run */
typedef struct pd_dgemm_rate {
    int n;                /* matrix order used */
    int threads;          /* OpenBLAS threads used */
    int repetitions;      /* timed calls */
    double seconds;       /* total timed wall time, s */
    double flops_per_s;   /* 2 n^3 repetitions / seconds */
    char corename[64];    /* openblas_get_corename(): the kernel family that ran (e.g. "SkylakeX", "Haswell") */
    char coretype_env[64]; /* value of OPENBLAS_CORETYPE in the environment ("" when unset) */
} pd_dgemm_rate;
/* Time C = A*B for n x n doubles until at least min_seconds elapse (after one
 * warm-up call). threads <= 0 keeps OpenBLAS's own setting. */
pd_status pd_dgemm_measure(pd_context *ctx, int n, int threads, double min_seconds, pd_dgemm_rate *out);

/* ---- OpenBLAS thread count of the process
 * Sets OpenBLAS (and so CHOLMOD's supernodal BLAS calls) to one thread for the rest of the
 * process and returns the count it had (OPENBLAS_NUM_THREADS, else one per core). For the
 * commands that parallelize with OpenMP themselves (`pavedyn run`, `merge`, `life`, `damage`):
 * OpenBLAS's own pool on top of the OpenMP threads oversubscribes the cores (it spins in
 * sched_yield), and CHOLMOD partitions its BLAS calls by OpenBLAS's thread count, so without the
 * pin the results' last bits depend on the machine's core count. The library never calls this (it
 * changes process state); the CLI does, before the subcommand (host/cli/main.c, docs/cli.md). */
int pd_blas_pin_single_thread(void);

#ifdef __cplusplus
}
#endif
#endif
