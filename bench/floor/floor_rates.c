/* pavedyn benchmark — the machine's achievable floating-point rates for issue 11's floor
 * (bench/floor; not part of the library).
 *
 * Compiled as the simd kernel is (bench/CMakeLists.txt): -O2 -march=native -ffp-contract=off, 256-bit
 * AVX vectors (the kernel's 8-lane blocks are two of them on AVX2 machines), no FMA: every
 * multiply and add is its own instruction, as in the shipped kernel (kernels/pd_kernel_defs.h, strict
 * IEEE for bitwise-identical backends). Each loop is written with intrinsics, so the instruction
 * stream does not depend on the bench compiler's vectorizer:
 *   muladd   12 independent chains x = x * a + b (vmulpd + vaddpd): the balanced mix, 8 flop / iteration / chain
 *   add      12 chains x = x + b;  mul: 12 chains x = x * a (a = 1 from a volatile, not folded)
 *   div, sqrt 12 independent chains (vdivpd, vsqrtpd)
 *   spring   the footprint-spring loop of pd_space_measure_shared_block (kernels/vehicle_space.h) as
 *            clang compiles it for the shipped kernel (objdump of pd_batch_cpu_v1.o, its fast form):
 *            per spring the scalar contact-bound test (2 loads, add, sub, compare, branch), 3
 *            broadcasts, 4 vector road loads, 10 vector add/sub, 4 vector mul, 2 vmaxpd, for 8
 *            lanes: 56 flop per spring, 50 springs per axle, a road of 256 samples x 8 lanes (in L1)
 *   matvec   acc = M q per lane as pd_veh_damp_acc_block (10 x 10 per-lane matrix streamed from
 *            memory, [k][lane] layout, 8 lanes): a load per multiply-add
 *   exp      pd_exp (kernels/pd_exp.h) of 8 lanes at a time in AVX2 intrinsics (the same operations),
 *            independent arguments (one add each): 34 + 1 flop per lane; the sum of the results adds
 *            one more per lane (counted: 36)
 * on 1 and 2 threads (OpenMP, each thread its own data), beside OpenBLAS DGEMM (pd_dgemm_measure,
 * n = 1024) on 1 and 2 threads in the same run. Rates in Gflop/s (spring: also springs/s).
 */
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "floor_rates.h"
#include "pavedyn/pavedyn.h"
#include "pd_bench.h"
#include "pd_exp.h"

#if defined(__AVX__)
#include <immintrin.h>

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static volatile double V_ONE = 1.0, V_A = 0.999999999, V_B = 1e-9, V_SQ = 2.0, V_ZERO = 0.0;

#define CH 12
typedef __m256d v4;

static double k_muladd(long n)
{
    v4 x[CH], a = _mm256_set1_pd(V_A), b = _mm256_set1_pd(V_B);
    for (int c = 0; c < CH; c++) x[c] = _mm256_set1_pd(1.0 + c);
    for (long i = 0; i < n; i++)
        for (int c = 0; c < CH; c++) x[c] = _mm256_add_pd(_mm256_mul_pd(x[c], a), b);
    v4 s = x[0];
    for (int c = 1; c < CH; c++) s = _mm256_add_pd(s, x[c]);
    return s[0] + s[3];
}

static double k_add(long n)
{
    v4 x[CH], b = _mm256_set1_pd(V_B);
    for (int c = 0; c < CH; c++) x[c] = _mm256_set1_pd(1.0 + c);
    for (long i = 0; i < n; i++)
        for (int c = 0; c < CH; c++) x[c] = _mm256_add_pd(x[c], b);
    v4 s = x[0];
    for (int c = 1; c < CH; c++) s = _mm256_add_pd(s, x[c]);
    return s[0] + s[3];
}

static double k_mul(long n)
{
    v4 x[CH], a = _mm256_set1_pd(V_ONE);
    for (int c = 0; c < CH; c++) x[c] = _mm256_set1_pd(1.0 + c);
    for (long i = 0; i < n; i++)
        for (int c = 0; c < CH; c++) x[c] = _mm256_mul_pd(x[c], a);
    v4 s = x[0];
    for (int c = 1; c < CH; c++) s = _mm256_add_pd(s, x[c]);
    return s[0] + s[3];
}

static double k_div(long n)
{
    v4 x[CH], a = _mm256_set1_pd(V_ONE);
    for (int c = 0; c < CH; c++) x[c] = _mm256_set1_pd(1.0 + c);
    for (long i = 0; i < n; i++)
        for (int c = 0; c < CH; c++) x[c] = _mm256_div_pd(x[c], a);
    v4 s = x[0];
    for (int c = 1; c < CH; c++) s = _mm256_add_pd(s, x[c]);
    return s[0] + s[3];
}

static double k_sqrt(long n)
{
    /* independent square roots of a fixed argument (the result is not fed back: sqrt(sqrt(..))
     * would converge to 1 and may take a faster path); 12 in flight per iteration */
    v4 x[CH], acc = _mm256_setzero_pd(), z = _mm256_set1_pd(V_ZERO);
    for (int c = 0; c < CH; c++) x[c] = _mm256_set1_pd(V_SQ + 0.123456789 * c);
    for (long i = 0; i < n; i++) {
        v4 r[CH];
        for (int c = 0; c < CH; c++) r[c] = _mm256_sqrt_pd(x[c]);
        for (int c = 0; c < CH; c++) x[c] = _mm256_or_pd(x[c], _mm256_and_pd(r[c], z));
        acc = _mm256_or_pd(acc, r[0]);
    }
    return acc[0] + x[0][0];
}

/* footprint springs: road [256][8], springs' sample indices spread over 64 samples, weights and
 * heights such that every spring is in contact (the bound never skips) */
#define NS 256
#define NJ 50
typedef struct {
    double road[NS * 8] __attribute__((aligned(64)));
    double fr[NJ], on[NJ], h[NJ], zc[NS];
    int32_t i0[NJ];
    double base[8] __attribute__((aligned(64)));
} spring_data;

static void spring_init(spring_data *d)
{
    for (int i = 0; i < NS * 8; i++) d->road[i] = 1e-3 * sin(0.01 * i);
    for (int j = 0; j < NJ; j++) {
        d->fr[j] = 0.37 + 0.005 * j;
        d->on[j] = 1.0;
        d->h[j] = -0.01 - 1e-4 * j;
        d->i0[j] = j;
    }
    for (int i = 0; i < NS; i++) d->zc[i] = 1e-3;
    for (int l = 0; l < 8; l++) d->base[l] = 0.02 + 1e-3 * l;
}

static double k_spring(const spring_data *d, long n)
{
    const v4 base0 = _mm256_load_pd(d->base), base1 = _mm256_load_pd(d->base + 4);
    v4 tot = _mm256_setzero_pd();
    double bmax = 0.027;
    for (long it = 0; it < n; it++) {
        int shift = (int)(it & 127);
        v4 s0 = _mm256_setzero_pd(), s1 = _mm256_setzero_pd();
        const double *rn = d->road + shift * 8;
        for (int j = 0; j < NJ; j++) {
            double hj = d->h[j];
            if (d->zc[(d->i0[j] + shift) >> 1] + bmax - hj < -1e-9) continue;
            const double *r0 = rn + d->i0[j] * 8;
            v4 f = _mm256_broadcast_sd(&d->fr[j]), w = _mm256_broadcast_sd(&d->on[j]), hv = _mm256_set1_pd(hj);
            v4 z00 = _mm256_loadu_pd(r0), z01 = _mm256_loadu_pd(r0 + 4);
            v4 z10 = _mm256_loadu_pd(r0 + 8), z11 = _mm256_loadu_pd(r0 + 12);
            v4 d0 = _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(z00, _mm256_mul_pd(f, _mm256_sub_pd(z10, z00))), base0), hv);
            v4 d1 = _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(z01, _mm256_mul_pd(f, _mm256_sub_pd(z11, z01))), base1), hv);
            s0 = _mm256_add_pd(s0, _mm256_mul_pd(w, _mm256_max_pd(d0, _mm256_setzero_pd())));
            s1 = _mm256_add_pd(s1, _mm256_mul_pd(w, _mm256_max_pd(d1, _mm256_setzero_pd())));
        }
        tot = _mm256_add_pd(tot, _mm256_add_pd(s0, s1));
    }
    return tot[0] + tot[1] + tot[2] + tot[3];
}

/* per-lane 10 x 10 matrix times vector, [k][lane] layout as the kernel's par (8 lanes) */
typedef struct {
    double m[100 * 8] __attribute__((aligned(64)));
    double q[10 * 8] __attribute__((aligned(64)));
} matvec_data;

static double k_matvec(matvec_data *d, long n)
{
    v4 tot = _mm256_setzero_pd();
    for (long it = 0; it < n; it++) {
        for (int r = 0; r < 10; r++) {
            v4 a0 = _mm256_setzero_pd(), a1 = _mm256_setzero_pd();
            for (int c = 0; c < 10; c++) {
                const double *mp = d->m + (r * 10 + c) * 8, *qp = d->q + c * 8;
                a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_load_pd(mp), _mm256_load_pd(qp)));
                a1 = _mm256_add_pd(a1, _mm256_mul_pd(_mm256_load_pd(mp + 4), _mm256_load_pd(qp + 4)));
            }
            tot = _mm256_add_pd(tot, _mm256_add_pd(a0, a1));
        }
        /* keep q changing a little so nothing is hoisted */
        d->q[it & 79] += 1e-300;
    }
    return tot[0] + tot[3];
}

/* pd_exp (kernels/pd_exp.h) on 4 lanes, written out in AVX2 intrinsics with the same operations in
 * the same order (the shipped kernel's clang vectorizes the leaf loop's pd_exp this way; the bench
 * compiler's vectorizer is not relied on): clamps as max/min, floor, the two-constant reduction,
 * 13 Horner steps, the two exponent-bit scale factors, the NaN select */
#if defined(__AVX2__)
static inline v4 exp4(v4 x)
{
    v4 xc = _mm256_max_pd(x, _mm256_set1_pd(-746.0));
    xc = _mm256_min_pd(xc, _mm256_set1_pd(711.0));
    v4 fn = _mm256_floor_pd(_mm256_add_pd(_mm256_mul_pd(xc, _mm256_set1_pd(1.4426950408889634)), _mm256_set1_pd(0.5)));
    __m128i n = _mm256_cvttpd_epi32(fn);
    v4 r = _mm256_sub_pd(_mm256_sub_pd(xc, _mm256_mul_pd(fn, _mm256_set1_pd(0.693145751953125))),
                         _mm256_mul_pd(fn, _mm256_set1_pd(1.4286068203094173e-06)));
    static const double C[13] = { 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0, 1.0 / 362880.0,
                                  1.0 / 40320.0, 1.0 / 5040.0, 1.0 / 720.0, 1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0, 1.0 };
    v4 p = _mm256_set1_pd(1.0 / 6227020800.0);
    for (int k = 0; k < 13; k++) p = _mm256_add_pd(_mm256_set1_pd(C[k]), _mm256_mul_pd(r, p));
    __m128i n1 = _mm_srai_epi32(_mm_add_epi32(n, _mm_srli_epi32(n, 31)), 1); /* n / 2, truncated */
    __m128i n2 = _mm_sub_epi32(n, n1);
    __m128i bias = _mm_set1_epi32(1023);
    v4 s1 = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm_add_epi32(n1, bias)), 52));
    v4 s2 = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm_add_epi32(n2, bias)), 52));
    v4 y = _mm256_mul_pd(_mm256_mul_pd(p, s1), s2);
    return _mm256_blendv_pd(y, x, _mm256_cmp_pd(x, x, _CMP_UNORD_Q));
}

/* 8 lanes (two vectors) per iteration, arguments advanced by one add (independent exps: the
 * leaves' exps of a step do not depend on each other): 34 + 1 flop per lane */
static double k_exp(long n)
{
    v4 x0 = _mm256_set_pd(-1e-3, -2e-3, -3e-3, -4e-3), x1 = _mm256_set_pd(-5e-3, -6e-3, -7e-3, -8e-3);
    v4 dx = _mm256_set1_pd(-1e-12), acc = _mm256_setzero_pd();
    for (long it = 0; it < n; it++) {
        acc = _mm256_add_pd(acc, _mm256_add_pd(exp4(x0), exp4(x1)));
        x0 = _mm256_add_pd(x0, dx);
        x1 = _mm256_add_pd(x1, dx);
    }
    return acc[0] + acc[3];
}
#else
static double k_exp(long n)
{
    double x[8], acc = 0.0;
    for (int l = 0; l < 8; l++) x[l] = -1e-3 * (l + 1);
    for (long it = 0; it < n; it++)
        for (int l = 0; l < 8; l++) {
            acc += pd_exp(x[l]);
            x[l] += -1e-12;
        }
    return acc;
}
#endif

enum { K_MULADD, K_ADD, K_MUL, K_DIV, K_SQRT, K_SPRING, K_MATVEC, K_EXP, K_N };
static const char *const KNAME[K_N] = { "muladd", "add", "mul", "div", "sqrt", "spring", "matvec", "exp" };
/* flops per iteration of each kernel (div, sqrt: operations) */
static const double KFLOP[K_N] = { CH * 8.0, CH * 4.0, CH * 4.0, CH * 4.0, CH * 4.0, NJ * 56.0, 100 * 16.0 + 10 * 8.0, 8 * 36.0 };

static double run_kernel(int k, long n)
{
    switch (k) {
    case K_MULADD: return k_muladd(n);
    case K_ADD: return k_add(n);
    case K_MUL: return k_mul(n);
    case K_DIV: return k_div(n);
    case K_SQRT: return k_sqrt(n);
    case K_SPRING: {
        spring_data *d = aligned_alloc(64, sizeof *d);
        if (!d) return 0.0;
        spring_init(d);
        double r = k_spring(d, n);
        free(d);
        return r;
    }
    case K_MATVEC: {
        matvec_data *d = aligned_alloc(64, sizeof *d);
        if (!d) return 0.0;
        for (int i = 0; i < 800; i++) d->m[i] = 1e-3 * (i % 17);
        for (int i = 0; i < 80; i++) d->q[i] = 1e-2 * (i % 7);
        double r = k_matvec(d, n);
        free(d);
        return r;
    }
    default: return k_exp(n);
    }
}

static double thread_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Gflop/s of kernel k on T threads, about `seconds` long: by the wall clock (the return value) and
 * per CPU second of the threads (*cpu_rate: the sum over the threads of flops / thread CPU time, the
 * rate T whole cores give; not inflated by other jobs on a shared machine) */
static double rate(int k, int T, double seconds, double *sink, double *cpu_rate)
{
    long n = 1000;
    double t = 0.0;
    for (;;) { /* calibrate on one thread */
        double t0 = now_s();
        *sink += run_kernel(k, n);
        t = now_s() - t0;
        if (t > 0.05) break;
        n *= 4;
    }
    n = (long)((double)n * seconds / t) + 1;
    double best = 0.0;
    *cpu_rate = 0.0;
    for (int rep = 0; rep < 2; rep++) {
        double t0 = now_s(), s = 0.0, rc = 0.0;
#pragma omp parallel num_threads(T) reduction(+ : s, rc)
        {
            double c0 = thread_cpu_s();
            s += run_kernel(k, n);
            rc += (double)n * KFLOP[k] / (thread_cpu_s() - c0) * 1e-9;
        }
        double w = now_s() - t0;
        *sink += s;
        double r = (double)T * (double)n * KFLOP[k] / w * 1e-9;
        if (r > best) best = r;
        if (rc > *cpu_rate) *cpu_rate = rc;
    }
    return best;
}

static double process_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* DGEMM on T threads: the wall rate into *d, the rate per CPU second x T (OpenBLAS's threads'
 * spinning counts as CPU time, so this one is a lower bound) as the return value */
static double dgemm(pd_context *ctx, int T, double seconds, pd_dgemm_rate *d)
{
    double c0 = process_cpu_s();
    if (pd_dgemm_measure(ctx, 1024, T, seconds, d)) return -1.0;
    double c = process_cpu_s() - c0;
    /* the warm-up call is inside c too: count it as one more repetition */
    double fl = d->flops_per_s * d->seconds * (double)(d->repetitions + 1) / (double)d->repetitions;
    return fl / c * (double)T * 1e-9;
}

int floor_rates(double seconds)
{
    pd_context *ctx = NULL;
    if (pd_context_create(&ctx)) return 1;
    double sink = 0.0;
    double r[K_N][2], rc[K_N][2];
    pd_dgemm_rate d1, d2, d1b, d2b;
    double dc1 = dgemm(ctx, 1, seconds, &d1), dc2 = dgemm(ctx, 2, seconds, &d2);
    if (dc1 < 0 || dc2 < 0) {
        fprintf(stderr, "DGEMM: %s\n", pd_context_last_error(ctx));
        return 1;
    }
    for (int k = 0; k < K_N; k++)
        for (int T = 1; T <= 2; T++) r[k][T - 1] = rate(k, T, seconds, &sink, &rc[k][T - 1]);
    double dc1b = dgemm(ctx, 1, seconds, &d1b), dc2b = dgemm(ctx, 2, seconds, &d2b);
    if (dc1b < 0 || dc2b < 0) return 1;
    printf("bench_floor rates (%.2f s each, best of 2; 256-bit AVX, no FMA; Gflop/s; div, sqrt: Gop/s; exp: Gflop/s "
           "at 34 + 2 flop per lane)\n",
           seconds);
    printf("%-8s %10s %10s %14s %14s\n", "kernel", "1 thread", "2 threads", "1 thr per CPU", "2 thr per CPU");
    for (int k = 0; k < K_N; k++)
        printf("%-8s %10.2f %10.2f %14.2f %14.2f\n", KNAME[k], r[k][0], r[k][1], rc[k][0], rc[k][1]);
    printf("%-8s %10.2f %10.2f %14.2f %14.2f   (before the kernels: %.2f / %.2f, per CPU %.2f / %.2f; OpenBLAS core %s)\n",
           "dgemm", d1b.flops_per_s * 1e-9, d2b.flops_per_s * 1e-9, dc1b, dc2b, d1.flops_per_s * 1e-9,
           d2.flops_per_s * 1e-9, dc1, dc2, d2.corename);
    printf("spring: %.3g / %.3g lane-springs per second (7 flop each)\n", r[K_SPRING][0] / 7.0 * 1e9,
           r[K_SPRING][1] / 7.0 * 1e9);
    printf("RATES");
    for (int k = 0; k < K_N; k++) printf(" %s=%.4g,%.4g cpu_%s=%.4g,%.4g", KNAME[k], r[k][0], r[k][1], KNAME[k], rc[k][0], rc[k][1]);
    printf(" dgemm=%.4g,%.4g cpu_dgemm=%.4g,%.4g dgemm_before=%.4g,%.4g cpu_dgemm_before=%.4g,%.4g\n",
           d1b.flops_per_s * 1e-9, d2b.flops_per_s * 1e-9, dc1b, dc2b, d1.flops_per_s * 1e-9, d2.flops_per_s * 1e-9, dc1,
           dc2);
    if (sink == 12345.678) printf("#\n");
    pd_context_destroy(ctx);
    return 0;
}

#else
static double process_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* DGEMM on T threads: the wall rate into *d, the rate per CPU second x T (OpenBLAS's threads'
 * spinning counts as CPU time, so this one is a lower bound) as the return value */
static double dgemm(pd_context *ctx, int T, double seconds, pd_dgemm_rate *d)
{
    double c0 = process_cpu_s();
    if (pd_dgemm_measure(ctx, 1024, T, seconds, d)) return -1.0;
    double c = process_cpu_s() - c0;
    /* the warm-up call is inside c too: count it as one more repetition */
    double fl = d->flops_per_s * d->seconds * (double)(d->repetitions + 1) / (double)d->repetitions;
    return fl / c * (double)T * 1e-9;
}

int floor_rates(double seconds)
{
    (void)seconds;
    fprintf(stderr, "bench_floor rates: needs AVX (the kernel's vector width on the machine this was measured on)\n");
    return 1;
}
#endif
