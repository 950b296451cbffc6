/* pavedyn — statistics of a fleet run (issue 11): standard errors, confidence intervals, the
 * statistics blocks (batch quantiles, convergence trace) on synthetic results with known answers
 * (tests, batch module; docs/batch.md "Statistics").
 *
 * Targets: Student t points from Abramowitz & Stegun Table 26.10; means, sds and ses of fixed
 * sequences in closed form; the coverage of the 95 % intervals, which must be near 0.95 for
 * normal data (the definition of the interval) — a statistical check with a band wide enough
 * for 2000 replicates (binomial sd 0.005): the mean in [0.935, 0.965]; the batch quantiles in
 * [0.90, 0.97] (they are known to cover a little below nominal at moderate block sizes: 0.93 here).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pavedyn/pavedyn.h"
#include "pd_test.h"

/* a two-type hand-made study (no vehicle files are read by the statistics) */
static void make_study(pd_study *s, long block)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "synthetic");
    s->nvehicles = 2;
    snprintf(s->vehicle[0].name, sizeof s->vehicle[0].name, "a");
    snprintf(s->vehicle[1].name, sizeof s->vehicle[1].name, "b");
    s->vehicle[0].share = 0.25;
    s->vehicle[1].share = 0.75;
    s->slab_length_m = 8.0;
    s->station_spacing_m = 2.0;
    s->slabs = 2;
    s->slabs_analysed = 1;
    s->stats_block = block;
}

/* xorshift64* uniform in (0,1) and a Box-Muller normal: the test's own generator */
static double unif(uint64_t *x)
{
    *x ^= *x >> 12;
    *x ^= *x << 25;
    *x ^= *x >> 27;
    return ((double)((*x * 2685821657736338717ULL) >> 11) + 0.5) / 9007199254740992.0;
}
static double normal(uint64_t *x) { return sqrt(-2.0 * log(unif(x))) * cos(2.0 * 3.14159265358979323846 * unif(x)); }

static void result(pd_realization_result *r, uint32_t i, int type, double dlc0, double dlc1, const double *agg)
{
    memset(r, 0, sizeof *r);
    r->index = i;
    r->vehicle = type;
    r->naxles = 2;
    r->diverged_step = -1;
    r->dlc[0] = dlc0;
    r->dlc[1] = dlc1;
    r->peak_n[0] = 1000.0 + 10.0 * dlc0;
    r->peak_n[1] = 2000.0 + 10.0 * dlc1;
    r->static_n[0] = 1000.0;
    r->static_n[1] = 2000.0;
    r->aggregate = agg;
}

static void test_t975(void)
{
    /* A&S Table 26.10, Q = 0.025 (two-sided 95 %) */
    pd_test_close(pd_student_t975(1), 12.706, 0, 5e-4, "t975(1)");
    pd_test_close(pd_student_t975(10), 2.228, 0, 5e-4, "t975(10)");
    pd_test_close(pd_student_t975(30), 2.042, 0, 5e-4, "t975(30)");
    pd_test_close(pd_student_t975(40), 2.021, 0, 1e-3, "t975(40) (series)");
    pd_test_close(pd_student_t975(60), 2.000, 0, 1e-3, "t975(60) (series)");
    pd_test_close(pd_student_t975(120), 1.980, 0, 1e-3, "t975(120) (series)");
    pd_test_close(pd_student_t975(INFINITY), 1.959964, 0, 1e-6, "t975(inf) = normal");
    pd_test_check(isnan(pd_student_t975(0.5)), "t975(0.5) is NaN");
    double ci[2];
    pd_ci95(1.0, 0.5, INFINITY, ci);
    pd_test_close(ci[0], 1.0 - 0.5 * 1.959964, 0, 1e-6, "ci95 low");
    pd_test_close(ci[1], 1.0 + 0.5 * 1.959964, 0, 1e-6, "ci95 high");
}

/* Means, sds and ses of a fixed sequence against their closed forms; exact sums: any split of the
 * realizations over accumulators and any order gives bitwise the same. */
static void test_means(pd_context *ctx)
{
    pd_study s;
    make_study(&s, 10);
    const int n = 200;
    pd_realization_result *r = calloc((size_t)n, sizeof *r);
    double agg[4] = { 1.0, 2.0, 3.0, 4.0 };
    /* type 0: dlc0 = k/n for k = 0..n-1 (mean (n-1)/(2n), sd sqrt(n(n+1)/12)/n) */
    for (int k = 0; k < n; k++) result(&r[k], (uint32_t)k, 0, (double)k / n, 0.1, agg);
    pd_fleet_stats *a = NULL, *b = NULL;
    pd_test_status(pd_fleet_stats_create(ctx, &s, &a), PD_OK, "stats a");
    pd_test_status(pd_fleet_stats_create(ctx, &s, &b), PD_OK, "stats b");
    pd_fleet_stats_accumulate(a, r, NULL, (size_t)n);
    /* b: backwards, in pieces (order and split independent) */
    for (int k = n - 1; k >= 0; k -= 7) {
        int k0 = k - 6 < 0 ? 0 : k - 6;
        for (int q = k; q >= k0; q--) pd_fleet_stats_accumulate(b, &r[q], NULL, 1);
    }
    double mean = (n - 1.0) / (2.0 * n), sd = sqrt((double)n * (n + 1.0) / 12.0) / n;
    pd_test_close(pd_fleet_stats_dlc_mean(a, 0, 0), mean, PD_TOL_TIGHT, 0, "dlc mean (closed form)");
    pd_test_close(pd_fleet_stats_dlc_sd(a, 0, 0), sd, 1e-12, 0, "dlc sd (closed form)");
    pd_test_close(pd_fleet_stats_dlc_se(a, 0, 0), sd / sqrt((double)n), 1e-12, 0, "dlc se = sd / sqrt(n)");
    pd_test_close(pd_fleet_stats_peak_se(a, 0, 0), 10.0 * sd / sqrt((double)n), 1e-9, 0, "peak se = 10 dlc se");
    pd_test_close(pd_fleet_stats_static_se(a, 0, 0), 0.0, 0, 1e-9, "static se of a constant = 0");
    pd_test_close(pd_fleet_stats_aggregate_se(a, 0, 2), 0.0, 0, 1e-12, "aggregate se of a constant = 0");
    pd_test_check(pd_fleet_stats_dlc_mean(a, 0, 0) == pd_fleet_stats_dlc_mean(b, 0, 0) &&
                      pd_fleet_stats_dlc_se(a, 0, 0) == pd_fleet_stats_dlc_se(b, 0, 0) &&
                      pd_fleet_stats_peak_se(a, 0, 1) == pd_fleet_stats_peak_se(b, 0, 1),
                  "exact sums: reversed, split accumulation is bitwise the same");
    double m, se;
    pd_fleet_stats_dlc_bar(a, 0, &m, &se);
    pd_test_close(m, 0.5 * (mean + 0.1), PD_TOL_TIGHT, 0, "axle-mean DLC");
    pd_test_close(se, 0.5 * sd / sqrt((double)n), 1e-12, 0, "axle-mean DLC se");
    pd_test_check(isnan(pd_fleet_stats_dlc_se(a, 1, 0)), "a type without histories: se NaN");
    pd_fleet_stats_destroy(a);
    pd_fleet_stats_destroy(b);
    free(r);
}

/* Blocks: block quantiles and the batch-quantile se in closed form; the trace's running mean. */
static void test_blocks(pd_context *ctx)
{
    pd_study s;
    make_study(&s, 10);
    const int B = 6, n = 10 * B;
    pd_realization_result *r = calloc((size_t)n, sizeof *r);
    double agg[4] = { 0 };
    /* block j: type 0 only, dlc0 = (j + 1) * {0, 1, ..., 9} / 100 -> block p95 (definition 7:
     * h = 9 * 0.95 = 8.55 -> 8.55 (j+1)/100) */
    for (int k = 0; k < n; k++) result(&r[k], (uint32_t)k, 0, (double)((k / 10 + 1) * (k % 10)) / 100.0, 0.2, agg);
    pd_fleet_blocks *b = NULL;
    pd_test_status(pd_fleet_blocks_create(ctx, &s, &b), PD_OK, "blocks create");
    /* fed in uneven batches that cross block ends */
    int cuts[] = { 0, 3, 17, 18, 41, 60 };
    for (int c = 0; c + 1 < (int)(sizeof cuts / sizeof cuts[0]); c++)
        pd_test_status(pd_fleet_blocks_add(b, r + cuts[c], (size_t)(cuts[c + 1] - cuts[c]), NULL), PD_OK, "blocks add");
    pd_fleet_blocks_close(b);
    pd_test_int(pd_fleet_blocks_count(b), B, "6 blocks");
    /* block quantiles q_j = 0.0855 (j + 1), j = 0..5: mean 0.29925, sd = 0.0855 sd(1..6) = 0.0855 sqrt(3.5) */
    double se, ci[2];
    long nb;
    pd_fleet_blocks_quantile_ci(b, 0, PD_FLEET_BLOCK_DLC_P95(0), 0.3, &se, ci, &nb);
    double se_exp = 0.0855 * sqrt(3.5) / sqrt(6.0);
    pd_test_int(nb, B, "every block has a p95");
    pd_test_close(se, se_exp, 1e-12, 0, "batch-quantile se (closed form)");
    pd_test_close(ci[1] - 0.3, 2.571 * se_exp, 1e-12, 0, "interval half width t975(5) se");
    pd_fleet_blocks_quantile_ci(b, 0, PD_FLEET_BLOCK_DLC_P95(1), 0.2, &se, ci, &nb);
    pd_test_close(se, 0.0, 0, 1e-15, "a constant axle: se 0");
    pd_fleet_blocks_quantile_ci(b, 1, PD_FLEET_BLOCK_DLC_P95(0), 0.2, &se, ci, &nb);
    pd_test_check(nb == 0 && isnan(se) && isnan(ci[0]), "a type without histories: no interval");
    /* trace: the running mean of the axle-mean DLC of the type (the only type with histories) */
    pd_fleet_trace_point tp[6];
    pd_fleet_blocks_trace_all(b, tp);
    double sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < 30; k++) {
        double x = 0.5 * (r[k].dlc[0] + r[k].dlc[1]);
        sum += x;
        sum2 += x * x;
    }
    pd_test_int(tp[2].realizations, 30, "trace point 3: 30 realizations");
    pd_test_close(tp[2].mean, sum / 30.0, 1e-12, 0, "trace running mean after 3 blocks");
    pd_test_close(tp[2].se, sqrt((sum2 - sum * sum / 30.0) / 29.0 / 30.0), 1e-9, 0, "trace se after 3 blocks");
    pd_test_close(tp[2].ci95[1] - tp[2].mean, 1.959964 * tp[2].se, 1e-6, 0, "trace normal interval");
    /* a realization of an earlier block after a later one is refused */
    pd_test_check(pd_fleet_blocks_add(b, r, 1, NULL) != PD_OK, "out-of-order block refused");
    pd_fleet_blocks_destroy(b);
    free(r);
}

/* Coverage of the intervals on normal data: the mean's t interval and the batch-quantile interval
 * of the p95 (true value 0.5 + 0.1 z_0.95 = 0.664485) must hold the truth in about 95 % of runs. */
static void test_coverage(pd_context *ctx)
{
    pd_study s;
    make_study(&s, 100);
    const int runs = 2000, n = 2000; /* binomial sd of a coverage: 0.005 */
    pd_realization_result *r = calloc((size_t)n, sizeof *r);
    double agg[4] = { 0 };
    uint64_t x = 0x9E3779B97F4A7C15ULL;
    const double mu = 0.5, sig = 0.1, q95 = mu + sig * 1.6448536269514722;
    int cover_m = 0, cover_q = 0;
    for (int run = 0; run < runs; run++) {
        for (int k = 0; k < n; k++) result(&r[k], (uint32_t)k, 0, mu + sig * normal(&x), 0.2, agg);
        pd_fleet_stats *st = NULL;
        pd_fleet_blocks *b = NULL;
        pd_fleet_stats_create(ctx, &s, &st);
        pd_fleet_blocks_create(ctx, &s, &b);
        pd_fleet_stats_accumulate(st, r, NULL, (size_t)n);
        pd_fleet_blocks_add(b, r, (size_t)n, NULL);
        pd_fleet_blocks_close(b);
        double ci[2], se;
        long nb;
        pd_ci95(pd_fleet_stats_dlc_mean(st, 0, 0), pd_fleet_stats_dlc_se(st, 0, 0), n - 1.0, ci);
        cover_m += ci[0] <= mu && mu <= ci[1];
        double q = pd_fleet_stats_dlc_quantile(st, 0, 0, 0.95);
        pd_fleet_blocks_quantile_ci(b, 0, PD_FLEET_BLOCK_DLC_P95(0), q, &se, ci, &nb);
        cover_q += ci[0] <= q95 && q95 <= ci[1];
        pd_fleet_stats_destroy(st);
        pd_fleet_blocks_destroy(b);
    }
    double cm = (double)cover_m / runs, cq = (double)cover_q / runs;
    printf("coverage of the 95 %% intervals over %d runs: mean %.3f, p95 %.3f\n", runs, cm, cq);
    pd_test_check(cm >= 0.935 && cm <= 0.965, "mean interval coverage %.3f in [0.935, 0.965]", cm);
    /* batch quantiles of 100-realization blocks cover slightly below nominal (measured 0.93) */
    pd_test_check(cq >= 0.90 && cq <= 0.97, "p95 batch-quantile interval coverage %.3f in [0.90, 0.97]", cq);
    free(r);
}

/* The stop rule's metric over several pavements (pd_study_stop_metric; docs/batch.md "Stop rule"):
 * the largest relative standard error over the pavements' damage traces. Two accumulators fed the
 * same 40 realizations (type 0 only) with damage per pass x_k = c + a (k mod 10): mean and se in
 * closed form (se = sd / sqrt(n)); the metric is the larger rse whichever order they are given in. */
static double rse_closed(double c, double a, int n)
{
    double sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < n; k++) {
        double x = c + a * (double)(k % 10);
        sum += x;
        sum2 += x * x;
    }
    double mean = sum / n, se = sqrt((sum2 - sum * sum / n) / (n - 1) / n);
    return se / mean;
}

static void test_stop_metric(pd_context *ctx)
{
    pd_study s;
    make_study(&s, 10);
    s.damage.enabled = 1;
    const int n = 40;
    pd_realization_result *r = calloc((size_t)n, sizeof *r);
    double *xa = calloc((size_t)n, sizeof *xa), *xb = calloc((size_t)n, sizeof *xb);
    double agg[4] = { 0 };
    for (int k = 0; k < n; k++) {
        result(&r[k], (uint32_t)k, 0, 0.1, 0.2, agg);
        xa[k] = 1.0 + 0.01 * (double)(k % 10); /* small spread: rse ~ 4e-3 */
        xb[k] = 1.0 + 0.5 * (double)(k % 10);  /* large spread: rse ~ 7e-2 */
    }
    pd_fleet_blocks *a = NULL, *b = NULL;
    pd_test_status(pd_fleet_blocks_create(ctx, &s, &a), PD_OK, "blocks a");
    pd_test_status(pd_fleet_blocks_create(ctx, &s, &b), PD_OK, "blocks b");
    const pd_fleet_blocks *ab[2] = { a, b }, *ba[2] = { b, a }, *one[1] = { a };
    /* one closed block: no metric yet (NaN never meets a target) */
    pd_fleet_blocks_add(a, r, 10, xa);
    pd_fleet_blocks_add(b, r, 10, xb);
    pd_fleet_blocks_close(a);
    pd_fleet_blocks_close(b);
    pd_test_check(isnan(pd_study_stop_metric(ab, 2)), "one block: metric NaN");
    pd_fleet_blocks_add(a, r + 10, (size_t)(n - 10), xa + 10);
    pd_fleet_blocks_add(b, r + 10, (size_t)(n - 10), xb + 10);
    pd_fleet_blocks_close(a);
    pd_fleet_blocks_close(b);
    pd_test_str_contains(pd_fleet_blocks_quantity(a), "damage_per_pass", "trace quantity: damage per pass");
    double ra = rse_closed(1.0, 0.01, n), rb = rse_closed(1.0, 0.5, n);
    pd_test_check(ra < rb, "the second pavement has the larger rse (%.4g < %.4g)", ra, rb);
    pd_test_close(pd_study_stop_metric(one, 1), ra, 1e-9, 0, "one pavement: its rse (closed form)");
    pd_test_close(pd_study_stop_metric(ab, 2), rb, 1e-9, 0, "two pavements: the larger rse (closed form)");
    pd_test_check(pd_study_stop_metric(ab, 2) == pd_study_stop_metric(ba, 2), "the largest whatever the order");
    pd_fleet_blocks_destroy(a);
    pd_fleet_blocks_destroy(b);
    free(xa);
    free(xb);
    free(r);
}

int main(void)
{
    pd_context *ctx = NULL;
    if (pd_context_create(&ctx)) return 1;
    test_t975();
    test_means(ctx);
    test_blocks(ctx);
    test_coverage(ctx);
    test_stop_metric(ctx);
    pd_context_destroy(ctx);
    return pd_test_done();
}
