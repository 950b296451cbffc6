/* pavedyn CLI — `pavedyn run [STUDY.ini]`: a fleet study (command-line tool).
 *
 * Runs every realization of the study through the chosen backend in bounded batches
 * (pd_fleet_run), accumulates the fleet statistics in bounded memory, and writes the results
 * atomically: <stem>.h5 (per-realization rows, summary), <stem>_summary.csv, <stem>_aggregate.csv,
 * <stem>_dlc.csv, <stem>_summary.json and the gnuplot figures <stem>_aggregate.png /
 * <stem>_dlc.png; with a [pavement] section the damage stage runs on every batch (pd_fleet_damage,
 * docs/batch.md "Damage stage") and adds its rows, summaries, CSV files, figures and the JSON key
 * `damage`. Without a file it runs the default study embedded at build time
 * (data/studies/baseline.ini). A progress bar with rate and ETA goes to stderr on a terminal.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "cli_units.h"
#include "run_ckpt.h"
#include "run_scale.h"

const char pd_cli_help_run[] = "run a fleet study (default: the embedded baseline study); HDF5, CSV, JSON, figures";

typedef struct {
    const pd_study *s;
    const pd_fleet_stats *st;
    const pd_fleet *f;
    const char *backend, *device;
    int lanes, threads;
    double seconds, steps, kernel_seconds, flops;
    const char *dir, *stem, *study_file;
    int figures;
    const char *fig_note;
    int save_forces;
    const pd_fleet_damage *dmg; /* NULL: the study has no [pavement] */
    const pd_fleet_blocks *blk; /* the statistics blocks (intervals of quantiles, convergence) */
    long realizations_done;
    int ranks, shards;
    const char *stopped_by;     /* "count" or "target_rse" */
    pd_backend_check check;     /* the backend's device self-check (ran = 0: none) */
    const char *skipped;        /* auto: devices skipped, "" when none */
    const struct extra_pavements *xp; /* pavements 2.. of a study with several (NULL: none) */
} run_summary;

/* Pavements 2.. of a study with several ([pavement.NAME], issue 11): each its own damage stage and
 * statistics blocks on the same realizations as the first's (docs/batch.md "Several pavements"). */
typedef struct extra_pavements {
    int n;
    pd_study *s[PD_STUDY_MAX_PAVEMENTS - 1]; /* pd_study_for_pavement(s, k + 1) */
    pd_fleet_damage *d[PD_STUDY_MAX_PAVEMENTS - 1];
    pd_fleet_blocks *b[PD_STUDY_MAX_PAVEMENTS - 1];
} extra_pavements;

static void extra_destroy(extra_pavements *x)
{
    for (int k = 0; k < x->n; k++) {
        pd_fleet_blocks_destroy(x->b[k]);
        pd_fleet_damage_destroy(x->d[k]);
        free(x->s[k]);
    }
    memset(x, 0, sizeof *x);
}

static int extra_create(pd_context *ctx, const pd_study *s, const pd_fleet *f, int threads, extra_pavements *x)
{
    memset(x, 0, sizeof *x);
    int rc = PD_OK;
    for (int k = 1; k < s->npavements && !rc; k++) {
        pd_study *sk = calloc(1, sizeof *sk);
        if (!sk) return PD_ERR_NOMEM;
        x->s[x->n] = sk;
        x->n++;
        rc = pd_study_for_pavement(s, k, sk);
        if (!rc) rc = pd_fleet_damage_create(ctx, sk, f, threads, &x->d[x->n - 1]);
        if (!rc) rc = pd_fleet_blocks_create(ctx, sk, &x->b[x->n - 1]);
    }
    return rc;
}

/* One batch through every extra pavement's damage stage and blocks; res (rank 0's outputs, else
 * NULL): its rows into /pavements/NAME/realizations. */
static int extra_add(extra_pavements *x, const pd_realization_result *rr, const pd_realization *pp, size_t n,
                     pd_results *res)
{
    int rc = PD_OK;
    for (int k = 0; k < x->n && !rc; k++) {
        rc = pd_fleet_damage_add(x->d[k], rr, pp, n);
        pd_fleet_damage_rows dr;
        if (!rc) pd_fleet_damage_last_rows(x->d[k], &dr);
        if (!rc) rc = pd_fleet_blocks_add(x->b[k], rr, n, dr.damage_per_pass);
        if (!rc && res) rc = pd_results_damage_append(res, x->d[k]);
    }
    return rc;
}

/* A new round of a rank > 0 or a shard under the stop rule: every extra pavement's accumulators
 * and blocks start empty, like the first's. */
static int extra_reset(pd_context *ctx, extra_pavements *x)
{
    int rc = PD_OK;
    for (int k = 0; k < x->n; k++) {
        pd_fleet_damage_reset(x->d[k]);
        pd_fleet_blocks_destroy(x->b[k]);
        x->b[k] = NULL;
        int rc2 = pd_fleet_blocks_create(ctx, x->s[k], &x->b[k]);
        if (!rc) rc = rc2;
    }
    return rc;
}

/* Every pavement's damage stage and blocks in pavement order (the first's, then xp's), for the
 * partial results (pd_partial_finish_n, pd_partial_merge_n); the count (1 without a damage stage). */
static int all_pavements(pd_fleet_damage *dmg, pd_fleet_blocks *blk, const extra_pavements *xp, pd_fleet_damage **d,
                         pd_fleet_blocks **b)
{
    int n = 1;
    d[0] = dmg;
    b[0] = blk;
    for (int k = 0; xp && k < xp->n; k++, n++) {
        d[n] = xp->d[k];
        b[n] = xp->b[k];
    }
    return n;
}

static int extra_close(extra_pavements *x)
{
    int rc = PD_OK;
    for (int k = 0; k < x->n && !rc; k++) rc = pd_fleet_blocks_close(x->b[k]);
    return rc;
}

/* `KEY_se` and `KEY_ci95` ([low, high]) of a reported mean or quantile (issue 11 contract):
 * ci = estimate -+ t975(df) se; df = INFINITY for the normal interval. */
static void json_se_ci(pd_json *j, const char *key, double est, double se, double df)
{
    char k[96];
    double ci[2];
    pd_ci95(est, se, df, ci);
    snprintf(k, sizeof k, "%s_se", key);
    pd_json_num(j, k, se);
    snprintf(k, sizeof k, "%s_ci95", key);
    pd_json_num_array(j, k, ci, 2);
}

/* The same per axle: KEY_se [na] and KEY_ci95 [na][2]. */
static void json_se_ci_axles(pd_json *j, const char *key, const double *est, const double *se, double df, int na)
{
    char k[96];
    snprintf(k, sizeof k, "%s_se", key);
    pd_json_num_array(j, k, se, (size_t)na);
    snprintf(k, sizeof k, "%s_ci95", key);
    pd_json_arr_begin(j, k);
    for (int a = 0; a < na; a++) {
        double ci[2];
        pd_ci95(est[a], se[a], df, ci);
        pd_json_num_array(j, NULL, ci, 2);
    }
    pd_json_arr_end(j);
}

/* A quantile's batch-quantile interval over the statistics blocks (pd_fleet_blocks_quantile_ci). */
static void json_quantile_ci(pd_json *j, const char *key, const pd_fleet_blocks *b, int type, int which, double est)
{
    char k[96];
    double se, ci[2];
    long nb;
    pd_fleet_blocks_quantile_ci(b, type, which, est, &se, ci, &nb);
    snprintf(k, sizeof k, "%s_se", key);
    pd_json_num(j, k, se);
    snprintf(k, sizeof k, "%s_ci95", key);
    pd_json_num_array(j, k, ci, 2);
}

/* The `damage` object of one pavement (issue 9 contract): damage stage d, its blocks blk. */
static void write_damage_obj(pd_json *j, const char *key, const pd_study *s, const pd_fleet_damage *d,
                             const pd_fleet_blocks *blk)
{
    pd_damage_info info;
    pd_damage_plan_info(pd_fleet_damage_plan(d), &info);
    pd_fleet_damage_stats st;
    pd_json_obj_begin(j, key);
    pd_json_str(j, "fatigue_model", info.fatigue->name);
    pd_json_str(j, "cycles_method", pd_damage_cycles_names()[info.cycles]);
    pd_json_int(j, "response_points", (long long)info.n_points);
    pd_fleet_damage_stats_of(d, -1, &st);
    pd_json_obj_begin(j, "fleet");
    pd_json_num(j, "damage_per_pass_mean", st.mean);
    pd_json_num(j, "damage_per_pass_se", st.se);
    /* the fleet mix is stratified over the types: a normal interval */
    json_se_ci(j, "damage_per_pass_mean", st.mean, st.se, INFINITY);
    pd_json_num(j, "dynamic_to_static", st.dynamic_to_static);
    pd_json_obj_end(j);
    pd_json_arr_begin(j, "vehicle_types");
    for (int v = 0; v < s->nvehicles; v++) {
        pd_fleet_damage_stats_of(d, v, &st);
        pd_json_obj_begin(j, NULL);
        pd_json_str(j, "name", s->vehicle[v].name);
        double df = (double)st.count - 1.0, sd_std = info.standard_damage_per_pass;
        pd_json_num(j, "damage_per_pass_mean", st.mean);
        pd_json_num(j, "damage_per_pass_se", st.se);
        json_se_ci(j, "damage_per_pass_mean", st.mean, st.se, df);
        pd_json_num(j, "damage_per_pass_q05", st.q05);
        json_quantile_ci(j, "damage_per_pass_q05", blk, v, PD_FLEET_BLOCK_DAMAGE_Q05, st.q05);
        pd_json_num(j, "damage_per_pass_q50", st.q50);
        json_quantile_ci(j, "damage_per_pass_q50", blk, v, PD_FLEET_BLOCK_DAMAGE_Q50, st.q50);
        pd_json_num(j, "damage_per_pass_q95", st.q95);
        json_quantile_ci(j, "damage_per_pass_q95", blk, v, PD_FLEET_BLOCK_DAMAGE_Q95, st.q95);
        pd_json_num(j, "static_damage_per_pass", st.static_mean);
        json_se_ci(j, "static_damage_per_pass", st.static_mean, st.static_se, df);
        pd_json_num(j, "dynamic_to_static", st.dynamic_to_static);
        /* the equivalency factors are means over the standard axle's fixed damage */
        pd_json_num(j, "equivalency_factor", st.equivalency_factor);
        json_se_ci(j, "equivalency_factor", st.equivalency_factor, sd_std > 0.0 ? st.se / sd_std : NAN, df);
        pd_json_num(j, "equivalency_factor_static", st.equivalency_factor_static);
        json_se_ci(j, "equivalency_factor_static", st.equivalency_factor_static,
                   sd_std > 0.0 ? st.static_se / sd_std : NAN, df);
        pd_json_arr_begin(j, "regions");
        for (int k = 0; k < PD_DAMAGE_REGIONS; k++) {
            pd_json_obj_begin(j, NULL);
            pd_json_int(j, "region", k + 1);
            pd_json_num(j, "dynamic", st.region[k]);
            pd_json_num(j, "static", st.region_static[k]);
            pd_json_obj_end(j);
        }
        pd_json_arr_end(j);
        pd_json_obj_end(j);
    }
    pd_json_arr_end(j);
    pd_json_obj_end(j);
}

/* The `damage` key (issue 9 contract; the first pavement's): null when the study has no damage
 * stage; with several pavements also `pavements`: [{name, damage}] for all of them (issue 11). */
static void write_damage_json(pd_json *j, const run_summary *R)
{
    if (!R->dmg) {
        pd_json_num(j, "damage", NAN); /* null */
        return;
    }
    write_damage_obj(j, "damage", R->s, R->dmg, R->blk);
    if (!R->xp || R->xp->n == 0) return;
    pd_json_arr_begin(j, "pavements");
    for (int k = 0; k <= R->xp->n; k++) {
        pd_json_obj_begin(j, NULL);
        pd_json_str(j, "name", R->s->pavement_name[k]);
        if (k == 0) write_damage_obj(j, "damage", R->s, R->dmg, R->blk);
        else write_damage_obj(j, "damage", R->xp->s[k - 1], R->xp->d[k - 1], R->xp->b[k - 1]);
        pd_json_obj_end(j);
    }
    pd_json_arr_end(j);
}

/* Text lines of the damage stage. */
static void print_damage(const run_summary *R)
{
    const pd_fleet_damage *d = R->dmg;
    const pd_study *s = R->s;
    pd_damage_info info;
    pd_damage_plan_info(pd_fleet_damage_plan(d), &info);
    printf("  damage (%s curve, %s, %zu response points; standard 18-kip axle %.4g per pass):\n", info.fatigue->name,
           pd_damage_cycles_names()[info.cycles], info.n_points, info.standard_damage_per_pass);
    for (int v = 0; v <= s->nvehicles; v++) {
        int type = v < s->nvehicles ? v : -1;
        pd_fleet_damage_stats st;
        if (pd_fleet_damage_stats_of(d, type, &st)) continue;
        printf("  %-14s per pass %.4g +- %.2g (se), 5/50/95 %%: %.3g / %.3g / %.3g; static %.4g; dyn/static %.3f; EF %.3g "
               "(static %.3g)\n",
               type >= 0 ? s->vehicle[v].name : "fleet mix", st.mean, st.se, st.q05, st.q50, st.q95, st.static_mean,
               st.dynamic_to_static, st.equivalency_factor, st.equivalency_factor_static);
        if (st.critical_point >= 0)
            printf("  %-14s most damaged point: x = %.3f m from the approach joint, y = %.3f m from the lane edge\n", "",
                   st.critical_x_m, st.critical_y_m);
    }
}

static void write_summary(pd_json *j, const run_summary *R)
{
    const pd_study *s = R->s;
    long total = 0;
    for (int v = 0; v < s->nvehicles; v++) total += pd_fleet_stats_count(R->st, v);
    long div = pd_fleet_stats_diverged(R->st);
    pd_json_obj_begin(j, NULL);
    pd_json_str(j, "study", s->name);
    pd_json_str(j, "study_file", R->study_file);
    pd_json_int(j, "seed", (long long)s->seed);
    pd_json_int(j, "realizations", s->realizations);
    pd_json_int(j, "realizations_done", R->realizations_done);
    pd_json_str(j, "stopped_by", R->stopped_by);
    pd_json_int(j, "ranks", R->ranks);
    pd_json_int(j, "shards", R->shards);
    pd_json_int(j, "stats_block", pd_fleet_blocks_size(R->blk));
    pd_json_int(j, "stats_blocks", pd_fleet_blocks_count(R->blk));
    pd_json_int(j, "converged", total);
    pd_json_int(j, "diverged", div);
    pd_json_str(j, "backend", R->backend);
    pd_json_str(j, "device", R->device);
    /* the device and its self-check (docs/cli.md "pavedyn run --json: the backend keys") */
    pd_json_str(j, "backend_device", R->device);
    if (R->check.ran) {
        pd_json_obj_begin(j, "backend_self_check");
        pd_json_bool(j, "passed", R->check.passed);
        pd_json_bool(j, "philox", R->check.philox);
        pd_json_num(j, "max_rel_err", R->check.max_rel_err);
        pd_json_num(j, "tolerance", R->check.tolerance);
        pd_json_int(j, "realizations", R->check.realizations);
        pd_json_obj_end(j);
    } else {
        pd_json_num(j, "backend_self_check", NAN); /* null: no check ran (an explicit backend, simd) */
    }
    pd_json_str(j, "backend_skipped", R->skipped);
    pd_json_int(j, "lanes", R->lanes);
    pd_json_int(j, "threads", R->threads);
    pd_json_int(j, "batch_size", s->batch_size);
    pd_json_num(j, "wall_time_s", R->seconds);
    pd_json_num(j, "realizations_per_s", R->seconds > 0 ? (double)R->realizations_done / R->seconds : NAN);
    pd_json_num(j, "vehicle_steps", R->steps);
    pd_json_num(j, "vehicle_steps_per_s", R->kernel_seconds > 0 ? R->steps / R->kernel_seconds : NAN);
    pd_json_num(j, "model_flops_per_s", R->kernel_seconds > 0 ? R->flops / R->kernel_seconds : NAN);
    if (R->dmg) {
        /* cost of the damage stage beside the vehicle integration (pavedyn bench measures both) */
        pd_fleet_damage_cost c;
        pd_fleet_damage_cost_of(R->dmg, &c);
        pd_json_num(j, "damage_plan_s", c.seconds_plan);
        pd_json_num(j, "damage_stage_s", c.seconds);
        pd_json_num(j, "damage_flops", c.flops);
    }
    pd_fleet_geometry g;
    pd_fleet_geometry_of(R->f, &g);
    pd_json_obj_begin(j, "geometry");
    pd_json_num(j, "slab_length_m", g.slab_length_m);
    pd_json_int(j, "stations_per_slab", g.stations);
    pd_json_num(j, "station_spacing_m", g.station_spacing_m);
    pd_json_int(j, "slabs", s->slabs);
    pd_json_int(j, "slabs_analysed", g.slabs_analysed);
    pd_json_num(j, "analysed_from_m", g.analysed_from_m);
    pd_json_num(j, "analysed_to_m", g.analysed_to_m);
    pd_json_num(j, "road_length_m", g.road_length_m);
    pd_json_num(j, "road_dx_m", g.road_dx_m);
    pd_json_obj_end(j);
    pd_json_arr_begin(j, "vehicle_types");
    for (int v = 0; v < s->nvehicles; v++) {
        int na = pd_fleet_stats_naxles(R->st, v);
        pd_fleet_type_info ti;
        pd_fleet_type(R->f, v, &ti);
        double a[PD_MAX_AXLES];
        pd_json_obj_begin(j, NULL);
        pd_json_str(j, "name", s->vehicle[v].name);
        pd_json_str(j, "file", s->vehicle[v].path);
        pd_json_num(j, "share", s->vehicle[v].share);
        pd_json_int(j, "count", pd_fleet_stats_count(R->st, v));
        pd_json_int(j, "axles", ti.naxles);
        pd_json_num(j, "model_flops_per_step", ti.flops_per_step);
        double e[PD_MAX_AXLES];
        double df = (double)pd_fleet_stats_count(R->st, v) - 1.0;
        for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_dlc_mean(R->st, v, k);
        pd_json_num_array(j, "dlc_mean", a, (size_t)na);
        for (int k = 0; k < na; k++) e[k] = pd_fleet_stats_dlc_se(R->st, v, k);
        json_se_ci_axles(j, "dlc_mean", a, e, df, na);
        for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_dlc_sd(R->st, v, k);
        pd_json_num_array(j, "dlc_sd", a, (size_t)na);
        for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_dlc_quantile(R->st, v, k, 0.95);
        pd_json_num_array(j, "dlc_p95", a, (size_t)na);
        {
            /* batch-quantile intervals over the statistics blocks */
            double qse[PD_MAX_AXLES], qci[PD_MAX_AXLES][2];
            long nb;
            for (int k = 0; k < na; k++)
                pd_fleet_blocks_quantile_ci(R->blk, v, PD_FLEET_BLOCK_DLC_P95(k), a[k], &qse[k], qci[k], &nb);
            pd_json_num_array(j, "dlc_p95_se", qse, (size_t)na);
            pd_json_arr_begin(j, "dlc_p95_ci95");
            for (int k = 0; k < na; k++) pd_json_num_array(j, NULL, qci[k], 2);
            pd_json_arr_end(j);
        }
        for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_static(R->st, v, k);
        pd_json_num_array(j, "static_mean_n", a, (size_t)na);
        for (int k = 0; k < na; k++) e[k] = pd_fleet_stats_static_se(R->st, v, k);
        json_se_ci_axles(j, "static_mean_n", a, e, df, na);
        for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_peak_mean(R->st, v, k);
        pd_json_num_array(j, "peak_mean_n", a, (size_t)na);
        for (int k = 0; k < na; k++) e[k] = pd_fleet_stats_peak_se(R->st, v, k);
        json_se_ci_axles(j, "peak_mean_n", a, e, df, na);
        for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_peak_max(R->st, v, k);
        pd_json_num_array(j, "peak_max_n", a, (size_t)na);
        double amax = -HUGE_VAL, xmax = NAN;
        int kmax = -1;
        for (int k = 0; k < g.stations; k++) {
            double m = pd_fleet_stats_aggregate_mean(R->st, v, k);
            if (m > amax) {
                amax = m;
                xmax = k * g.station_spacing_m;
                kmax = k;
            }
        }
        pd_json_num(j, "aggregate_mean_max", pd_fleet_stats_count(R->st, v) ? amax : NAN);
        /* the se of the mean at the station of the maximum */
        json_se_ci(j, "aggregate_mean_max", pd_fleet_stats_count(R->st, v) ? amax : NAN,
                   kmax >= 0 ? pd_fleet_stats_aggregate_se(R->st, v, kmax) : NAN, df);
        pd_json_num(j, "aggregate_mean_max_x_m", xmax);
        pd_json_obj_end(j);
    }
    pd_json_arr_end(j);
    pd_json_arr_begin(j, "diverged_realizations");
    for (long k = 0; k < div && k < 20; k++) {
        long step = -1;
        const pd_realization *r = pd_fleet_stats_diverged_item(R->st, k, &step);
        if (!r) break;
        pd_json_obj_begin(j, NULL);
        pd_json_int(j, "index", r->index);
        pd_json_str(j, "vehicle", r->vehicle >= 0 && r->vehicle < s->nvehicles ? s->vehicle[r->vehicle].name : "");
        pd_json_int(j, "step", step);
        for (int p = 0; p < PD_PARAM_COUNT; p++) {
            char key[80];
            const char *u = pd_study_param_unit((pd_study_param)p);
            snprintf(key, sizeof key, "%s%s%s", pd_study_param_name((pd_study_param)p), strcmp(u, "1") ? "_" : "",
                     strcmp(u, "1") == 0 ? "" : strcmp(u, "m/s") == 0 ? "m_per_s" : strcmp(u, "Pa") == 0 ? "pa" : "m");
            pd_json_num(j, key, r->value[p]);
        }
        pd_json_obj_end(j);
    }
    pd_json_arr_end(j);
    write_damage_json(j, R);
    {
        /* the stop rule's quantity after the last block (the last row of STEM_convergence.csv) */
        pd_fleet_trace_point tp;
        long nb = pd_fleet_blocks_count(R->blk);
        pd_json_obj_begin(j, "convergence");
        pd_json_str(j, "quantity", pd_fleet_blocks_quantity(R->blk));
        if (nb > 0 && pd_fleet_blocks_trace(R->blk, nb - 1, &tp) == PD_OK) {
            pd_json_num(j, "mean", tp.mean);
            json_se_ci(j, "mean", tp.mean, tp.se, INFINITY);
            pd_json_num(j, "rse", tp.mean != 0.0 ? tp.se / fabs(tp.mean) : NAN);
        } else {
            pd_json_num(j, "mean", NAN);
            json_se_ci(j, "mean", NAN, NAN, INFINITY);
            pd_json_num(j, "rse", NAN);
        }
        pd_json_obj_end(j);
    }
    pd_json_obj_begin(j, "files");
    char p[1400];
    const char *suf[6] = { ".h5", "_summary.csv", "_aggregate.csv", "_dlc.csv", "_summary.json", "_convergence.csv" };
    const char *key[6] = { "hdf5", "summary_csv", "aggregate_csv", "dlc_csv", "summary_json", "convergence_csv" };
    for (int k = 0; k < 6; k++) {
        snprintf(p, sizeof p, "%s/%s%s", R->dir, R->stem, suf[k]);
        pd_json_str(j, key[k], p);
    }
    if (R->dmg) {
        const char *dsuf[4] = { "_damage.csv", "_damage_map.csv", "_damage_regions.csv", "_damage_ecdf.csv" };
        const char *dkey[4] = { "damage_csv", "damage_map_csv", "damage_regions_csv", "damage_ecdf_csv" };
        for (int k = 0; k < 4; k++) {
            snprintf(p, sizeof p, "%s/%s%s", R->dir, R->stem, dsuf[k]);
            pd_json_str(j, dkey[k], p);
        }
    }
    pd_json_int(j, "figures", R->figures);
    pd_json_str(j, "figures_note", R->fig_note ? R->fig_note : "");
    pd_json_bool(j, "forces_saved", R->save_forces);
    pd_json_obj_end(j);
    pd_json_obj_end(j);
}

static void progress(long done, long total, double elapsed, int final)
{
    double rate = elapsed > 0 ? (double)done / elapsed : 0.0;
    double eta = rate > 0 ? (double)(total - done) / rate : 0.0;
    int width = 30, fill = total > 0 ? (int)((double)width * (double)done / (double)total) : width;
    char bar[64];
    for (int k = 0; k < width; k++) bar[k] = k < fill ? '#' : '.';
    bar[width] = '\0';
    long e = (long)(eta + 0.5);
    fprintf(stderr, "\r[%s] %3d%% %ld/%ld  %.0f realizations/s  ETA %ld:%02ld ", bar,
            total > 0 ? (int)(100.0 * (double)done / (double)total) : 100, done, total, rate, e / 60, e % 60);
    if (final) fputc('\n', stderr);
    fflush(stderr);
}

static int has_control(const char *v)
{
    for (; *v; v++)
        if ((unsigned char)*v < 0x20 || *v == 0x7f) return 1;
    return 0;
}

static const char RUN_USAGE[] =
    "usage: pavedyn run [STUDY.ini] [--realizations N] [--backend auto|scalar|simd|opencl|cuda]\n"
    "                   [--threads N] [--batch N] [--device N] [--seed S] [--out-dir DIR] [--stem NAME]\n"
    "                   [--save-forces] [--no-figures] [--fast-math] [--self-check] [--set section.key=value]...\n"
    "                   [--units si|us] [--quiet] [--json] [--shard K/N] [--checkpoint FILE]\n"
    "                   [--checkpoint-every T] [--resume FILE] [--target-rse X] [--stop-round N]\n\n"
    "Runs a fleet study: every realization (vehicle type, speed, load, tire pressure, suspension,\n"
    "joint faults, roughness, warping drawn from Philox keyed by (seed, index)) through the batch\n"
    "backend, in bounded batches. Without STUDY.ini: the embedded default study (the three thesis\n"
    "vehicles, data/studies/baseline.ini; vehicle files from $PAVEDYN_DATA_DIR or the data dir).\n"
    "A study with [pavement] also runs the damage stage on every batch (issue 9: stresses by\n"
    "influence functions, Miner damage per pass, static vs dynamic, equivalency factors):\n"
    "STEM_damage*.csv, STEM_stress_*.csv, their figures, /damage and /realizations/damage_* in\n"
    "STEM.h5, JSON key damage. Several pavements ([pavement.NAME]): the same for each, the first's\n"
    "names unchanged, the others' STEM_NAME_damage*.csv, STEM_NAME_stress_*.csv, their figures and\n"
    "/pavements/NAME/damage, /pavements/NAME/realizations/damage_* (JSON key pavements); every mode\n"
    "(--shard + merge, --checkpoint/--resume, mpirun) carries all of them.\n\n"
    "Options:\n"
    "  STUDY.ini             the study file (docs/inputs.md); default: the embedded baseline study\n";

static const char RUN_EPILOG[] =
    "  under mpirun (mpirun -n N pavedyn run ...) the realizations are split over the MPI ranks\n"
    "  (whole statistics blocks; with --target-rse the blocks of each round); the outputs are\n"
    "  bitwise those of one process\n"
    "\nOutput files (written atomically into DIR; a rerun with the same DIR and STEM replaces them):\n"
    "  STEM.h5              HDF5: /realizations/{index,vehicle,parameters,dlc,peak_force_n,\n"
    "                       mean_force_n,static_force_n,aggregate,diverged,diverged_step} one row\n"
    "                       per realization; /stations/x_m; /summary/<vehicle>/{dlc_mean,dlc_sd,\n"
    "                       peak_mean_n,peak_max_n,static_n,aggregate_mean,aggregate_p05/p50/p95};\n"
    "                       /diverged; every dataset has a `unit` attribute (SI)\n"
    "  STEM_summary.csv     one row per vehicle type and axle: count, static_n, DLC mean/sd/p05/\n"
    "                       p50/p95, peak_mean_n, peak_max_n\n"
    "  STEM_aggregate.csv   x_m (station from the joint) and per vehicle type the mean aggregate\n"
    "                       loading (3.2) and its p05/p50/p95 over the realizations (x static load)\n"
    "  STEM_dlc.csv         DLC histograms: bin centre, then counts per vehicle type and axle\n"
    "  STEM_summary.json    the run summary (keys: docs/batch.md \"Command line\")\n"
    "  STEM_convergence.csv running fleet mean +- 95 % CI per statistics block ([study] stats_block),\n"
    "                       with STEM_convergence.gp/.png\n"
    "  STEM_aggregate.gp/.png, STEM_dlc.gp/.png   gnuplot scripts and figures (PNG when gnuplot\n"
    "                       is on PATH)\n"
    "Exit status: 0 ok, 1 runtime failure, 2 bad input (nothing written).\n";

/* The realizations [*first, *end) of part `part` of `parts`: whole statistics blocks, split evenly
 * (MPI ranks, shards). */
static void part_range(const pd_study *s, int part, int parts, long *first, long *end)
{
    long bs = pd_study_stats_block(s), nb = (s->realizations + bs - 1) / bs;
    /* integer split: block floor(nb k / parts) starts part k */
    long b0 = (long)(((long long)nb * part) / parts), b1 = (long)(((long long)nb * (part + 1)) / parts);
    *first = b0 * bs;
    *end = b1 * bs < s->realizations ? b1 * bs : s->realizations;
}

static int run_main(int argc, char **argv, pd_run_scale *sc);

int pd_cli_cmd_run(int argc, char **argv)
{
    pd_run_scale sc;
    pd_run_scale_default(&sc);
    int code = pd_run_mpi_init(&argc, &argv, &sc);
    if (code == PD_EXIT_OK) code = run_main(argc, argv, &sc);
    pd_run_mpi_finalize(&sc);
    return code;
}

int pd_cli_run_with(int argc, char **argv, pd_run_scale *sc) { return run_main(argc, argv, sc); }

/* The result-relevant options of this run, one per line, for the shard file (merge reruns them). */
static void run_args_of(char *out, size_t len, const pd_study *s, const char *const *sets, int nsets, int save_forces,
                        const char *backend, const char *stem, const pd_run_scale *sc)
{
    size_t n = (size_t)snprintf(out, len, "--realizations\n%ld\n--seed\n%llu\n--backend\n%s\n--stem\n%s\n",
                                s->realizations, (unsigned long long)s->seed, backend, stem);
    if (save_forces && n < len) n += (size_t)snprintf(out + n, len - n, "--save-forces\n");
    /* the stop rule: pavedyn merge applies it over the shards' segments (%.17g: the same double) */
    if (sc->target_rse > 0.0 && n < len)
        n += (size_t)snprintf(out + n, len - n, "--target-rse\n%.17g\n--stop-round\n%ld\n", sc->target_rse,
                              sc->stop_round);
    for (int k = 0; k < nsets && n < len; k++) n += (size_t)snprintf(out + n, len - n, "--set\n%s\n", sets[k]);
}

/* Seconds since t0 on the monotonic clock. */
static double now_since(double t0)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec - t0;
}

/* The quantity of the stop rule --target-rse after the last closed block: the relative standard
 * error se / |mean| of the fleet's mean trace quantity (damage per pass with [pavement], else the
 * DLC), from the block records alone (bitwise the same however the blocks were distributed); NaN
 * before 2 blocks or at a zero mean, which never meets a target. The one place the rule's metric
 * is computed (the rounds of a run, pavedyn merge of shards). */
static double stop_metric(const pd_fleet_blocks *blk, const extra_pavements *xp)
{
    /* with several pavements ([pavement.NAME]) the largest over them: pd_study_stop_metric */
    const pd_fleet_blocks *all[PD_STUDY_MAX_PAVEMENTS] = { blk };
    size_t n = 1;
    for (int k = 0; xp && k < xp->n; k++) all[n++] = xp->b[k];
    return pd_study_stop_metric(all, n);
}

/* The identity, range [first, next) and counters of a partial of this study. */
static int part_info(pd_context *ctx, const pd_study *s, long first, long next, int ranks, double steps, double kern,
                     double flops, double seconds, pd_partial_info *pi)
{
    memset(pi, 0, sizeof *pi);
    pi->seed = s->seed;
    pi->realizations = (uint64_t)s->realizations;
    pi->first = (uint64_t)first;
    pi->next = (uint64_t)next;
    pi->has_rows = 1;
    pi->ranks = ranks;
    pi->vehicle_steps = steps;
    pi->kernel_seconds = kern;
    pi->flops = flops;
    pi->seconds = seconds;
    return pd_study_hash(ctx, s, &pi->study_hash);
}

/* Finish part as the partial results of [first, next) with the counters of that range and every
 * accumulator (rows included, unless rows = 0: a checkpoint, whose rows are in its row files). */
static int finish_part_rows(pd_context *ctx, const pd_study *s, pd_partial *part, long first, long next, int ranks,
                            int rows, double steps, double kern, double flops, double seconds, const pd_fleet_stats *st,
                            pd_fleet_damage *dmg, pd_fleet_blocks *blk, const extra_pavements *xp)
{
    pd_partial_info pi;
    int rc = part_info(ctx, s, first, next, ranks, steps, kern, flops, seconds, &pi);
    pi.has_rows = rows;
    pd_fleet_damage *d[PD_STUDY_MAX_PAVEMENTS];
    pd_fleet_blocks *b[PD_STUDY_MAX_PAVEMENTS];
    int n = all_pavements(dmg, blk, xp, d, b);
    return rc ? rc
              : pd_partial_finish_n(part, &pi, st, (const pd_fleet_damage *const *)d, (const pd_fleet_blocks *const *)b, n);
}

static int finish_part(pd_context *ctx, const pd_study *s, pd_partial *part, long first, long next, int ranks,
                       double steps, double kern, double flops, double seconds, const pd_fleet_stats *st,
                       pd_fleet_damage *dmg, pd_fleet_blocks *blk, const extra_pavements *xp)
{
    return finish_part_rows(ctx, s, part, first, next, ranks, 1, steps, kern, flops, seconds, st, dmg, blk, xp);
}

/* --checkpoint at realization next (a block boundary): the rows since the last checkpoint into a new
 * row file, then the checkpoint itself (the accumulators of [0, next) and the index of the row files)
 * rewritten; the rows leave memory (docs/batch.md "Checkpoint and resume"). */
static int write_checkpoint(pd_context *ctx, pd_run_ckpt *ck, const pd_study *s, pd_partial *part, long next,
                            double steps, double kern, double flops, double seconds, const pd_fleet_stats *st,
                            pd_fleet_damage *dmg, pd_fleet_blocks *blk, const extra_pavements *xp)
{
    int rc = PD_OK;
    size_t len = 0;
    if ((uint64_t)next > ck->last) {
        pd_partial_info pi;
        rc = part_info(ctx, s, (long)ck->last, next, 1, 0.0, 0.0, 0.0, 0.0, &pi);
        if (!rc) rc = pd_partial_finish_rows(part, &pi);
        const unsigned char *bytes = rc ? NULL : pd_partial_bytes(part, &len);
        if (!rc) rc = pd_run_ckpt_rows(ctx, ck, bytes, len, (uint64_t)next);
        if (!rc) pd_partial_clear_rows(part);
    }
    if (!rc) rc = finish_part_rows(ctx, s, part, 0, next, 1, 0, steps, kern, flops, seconds, st, dmg, blk, xp);
    const unsigned char *bytes = rc ? NULL : pd_partial_bytes(part, &len);
    if (!rc) rc = pd_run_ckpt_commit(ctx, ck, bytes, len);
    return rc;
}

/* Encoded partial results (one finished part, or segments back to back) into the partial results
 * file path (kind "checkpoint" or "shard"), atomically. */
static int write_part(pd_context *ctx, const char *path, const unsigned char *bytes, size_t len, const char *kind,
                      const char *study_file, const char *run_args, int shard_k, int shard_n)
{
    pd_partial_meta meta;
    memset(&meta, 0, sizeof meta);
    snprintf(meta.kind, sizeof meta.kind, "%s", kind);
    snprintf(meta.study_file, sizeof meta.study_file, "%s", study_file);
    snprintf(meta.run_args, sizeof meta.run_args, "%s", run_args);
    meta.shard_k = shard_k;
    meta.shard_n = shard_n;
    return pd_partial_write_file(ctx, path, bytes, len, &meta);
}

/* A rank > 0's rows on their way to rank 0 (docs/batch.md "Distributed runs"): every batch's rows,
 * encoded as the rows of [from, next) (pd_partial_finish_rows), go at once into an unlinked
 * temporary file in the output folder, each with its length before it; the rank keeps one batch in
 * memory. */
typedef struct rank_spill {
    FILE *fp;   /* NULL until the first batch */
    long from;  /* the first realization not yet spilled */
    uint64_t bytes;
} rank_spill;

/* The rows of part (those of [sp->from, next)) to the spill file; part's rows cleared. */
static int spill_rows(pd_context *ctx, const pd_study *s, const char *out_dir, const char *stem, int rank, pd_partial *part,
                      rank_spill *sp, long next, char *err, size_t errlen)
{
    if (next <= sp->from) return PD_OK;
    if (!sp->fp) {
        char path[1400];
        int rc = pd_mkdir_p(ctx, out_dir);
        if (rc) return rc;
        snprintf(path, sizeof path, "%s/.%s.rank%d.XXXXXX", out_dir, stem, rank);
        int fd = mkstemp(path);
        if (fd < 0 || unlink(path) != 0 || !(sp->fp = fdopen(fd, "w+b"))) {
            snprintf(err, errlen, "rank %d: cannot create its temporary rows file in %s: %s", rank, out_dir, strerror(errno));
            if (fd >= 0 && !sp->fp) close(fd);
            return PD_ERR_IO;
        }
    }
    pd_partial_info pi;
    int rc = part_info(ctx, s, sp->from, next, 1, 0.0, 0.0, 0.0, 0.0, &pi);
    if (!rc) rc = pd_partial_finish_rows(part, &pi);
    size_t len = 0;
    const unsigned char *bytes = rc ? NULL : pd_partial_bytes(part, &len);
    uint64_t n = (uint64_t)len;
    if (!rc && (fwrite(&n, sizeof n, 1, sp->fp) != 1 || fwrite(bytes, 1, len, sp->fp) != len)) {
        snprintf(err, errlen, "rank %d: writing its temporary rows file in %s failed: %s", rank, out_dir, strerror(errno));
        rc = PD_ERR_IO;
    }
    if (!rc) {
        pd_partial_clear_rows(part);
        sp->from = next;
        sp->bytes += sizeof n + len;
    }
    return rc;
}

/* A rank > 0: its spilled rows to rank 0, one message per batch, then the state of its range
 * [first, next) without rows (a message of its own); or its failure rc with the context's message
 * (err when set) instead of what is left (rank 0 reports it). The spill file is emptied. */
static void send_part(pd_context *ctx, pd_run_scale *sc, const pd_study *s, pd_partial *part, rank_spill *sp, int rc,
                      long first, long next, double steps, double kern, double flops, double seconds,
                      const pd_fleet_stats *st, pd_fleet_damage *dmg, pd_fleet_blocks *blk, const extra_pavements *xp,
                      char *err, size_t errlen)
{
    if (!rc && sp->fp) {
        if (fflush(sp->fp) != 0 || fseek(sp->fp, 0, SEEK_SET) != 0) {
            snprintf(err, errlen, "rank %d: reading back its temporary rows file failed: %s", sc->rank, strerror(errno));
            rc = PD_ERR_IO;
        }
        for (uint64_t at = 0; !rc && at < sp->bytes;) {
            uint64_t n = 0;
            unsigned char *b = NULL;
            if (fread(&n, sizeof n, 1, sp->fp) != 1 || n > sp->bytes - at || !(b = malloc(n ? (size_t)n : 1)) ||
                fread(b, 1, (size_t)n, sp->fp) != (size_t)n) {
                snprintf(err, errlen, "rank %d: reading back its temporary rows file failed", sc->rank);
                rc = PD_ERR_IO;
            } else if (pd_run_mpi_send(sc, 0, b, (size_t)n)) {
                rc = PD_ERR_IO; /* the transport failed: rank 0 sees it too */
            }
            free(b);
            at += sizeof n + n;
        }
        if (ftruncate(fileno(sp->fp), 0) != 0 || fseek(sp->fp, 0, SEEK_SET) != 0) rc = rc ? rc : PD_ERR_IO;
        sp->bytes = 0;
    }
    if (!rc) rc = finish_part_rows(ctx, s, part, first, next, sc->ranks, 0, steps, kern, flops, seconds, st, dmg, blk, xp);
    size_t len = 0;
    const unsigned char *bytes = rc ? NULL : pd_partial_bytes(part, &len);
    const char *msg = err && err[0] ? err : pd_context_last_error(ctx);
    if (rc) pd_run_mpi_send(sc, pd_cli_exit_for(rc) == PD_EXIT_OK ? PD_EXIT_FAIL : pd_cli_exit_for(rc), msg,
                            strlen(msg) + 1);
    else pd_run_mpi_send(sc, 0, bytes, len);
}

/* Encoded partial results (a shard, a rank's message) checked against the study and merged after
 * the ranges merged so far: accumulators, rows into res, counters cnt {steps, kernel s, flops}. */
static int merge_part(pd_context *ctx, const pd_study *s, const unsigned char *bytes, size_t len, const char *what,
                      pd_fleet_stats *st, pd_fleet_damage *dmg, pd_fleet_blocks *blk, const extra_pavements *xp,
                      pd_results *res, double cnt[3])
{
    pd_partial_info pi;
    int rc = pd_partial_read_info(ctx, bytes, len, &pi);
    if (!rc) rc = pd_partial_check(ctx, s, &pi, what);
    pd_fleet_damage *d[PD_STUDY_MAX_PAVEMENTS];
    pd_fleet_blocks *b[PD_STUDY_MAX_PAVEMENTS];
    int n = all_pavements(dmg, blk, xp, d, b);
    if (!rc) rc = pd_partial_merge_n(ctx, bytes, len, st, d, b, n, pi.has_rows ? res : NULL);
    if (!rc) {
        cnt[0] += pi.vehicle_steps;
        cnt[1] += pi.kernel_seconds;
        cnt[2] += pi.flops;
    }
    return rc;
}

/* Rank 0: the partial results of ranks 1 .. N-1 in rank (= index) order, merged (merge_part); a
 * rank's failure or a failed transfer: its status with the message in err. */
static int gather_ranks(pd_context *ctx, pd_run_scale *sc, const pd_study *s, pd_fleet_stats *st, pd_fleet_damage *dmg,
                        pd_fleet_blocks *blk, const extra_pavements *xp, pd_results *res, double cnt[3], char *err,
                        size_t errlen)
{
    int rc = PD_OK;
    pd_fleet_damage *d[PD_STUDY_MAX_PAVEMENTS];
    pd_fleet_blocks *bb[PD_STUDY_MAX_PAVEMENTS];
    const int np = all_pavements(dmg, blk, xp, d, bb);
    long from = -1, at = -1; /* the rows received from the current rank */
    for (int k = 1; k < sc->ranks && !rc; k++) {
        unsigned char *bytes = NULL;
        size_t len = 0;
        int status = 0;
        if (pd_run_mpi_recv(sc, k, &status, &bytes, &len)) {
            snprintf(err, errlen, "MPI: receiving the results of rank %d failed", k);
            rc = PD_ERR_IO;
        } else if (status) {
            if (len) bytes[len - 1] = '\0';
            snprintf(err, errlen, "rank %d: %.900s", k, len ? (const char *)bytes : "failed");
            rc = status == PD_EXIT_INPUT ? PD_ERR_PARSE : PD_ERR_IO;
        } else {
            pd_partial_info pi;
            rc = pd_partial_read_info(ctx, bytes, len, &pi);
            if (!rc) rc = pd_partial_check(ctx, s, &pi, "the results of an MPI rank");
            if (!rc && !pi.has_state) {
                /* one batch of the rank's rows: appended, the next message awaited */
                if (at >= 0 && (long)pi.first != at) {
                    snprintf(err, errlen, "MPI: rank %d sent the rows of [%llu, %llu) after those up to %ld", k,
                             (unsigned long long)pi.first, (unsigned long long)pi.next, at);
                    rc = PD_ERR_IO;
                }
                if (!rc) rc = pd_partial_append_rows(ctx, bytes, len, d, np, res);
                if (at < 0) from = (long)pi.first;
                at = (long)pi.next;
                free(bytes);
                if (!rc) k--; /* the same rank again */
                continue;
            }
            /* the rank's state (and rows, when it sent them with it): its rows must be those received */
            if (!rc && !pi.has_rows && pi.next > pi.first && (at < 0 || from != (long)pi.first || at != (long)pi.next)) {
                snprintf(err, errlen, "MPI: rank %d sent rows up to %ld for its part [%llu, %llu)", k, at,
                         (unsigned long long)pi.first, (unsigned long long)pi.next);
                rc = PD_ERR_IO;
            }
            if (!rc) rc = merge_part(ctx, s, bytes, len, "the results of an MPI rank", st, dmg, blk, xp, res, cnt);
            at = from = -1;
        }
        free(bytes);
    }
    return rc;
}

/* Every object of a run, in reverse order of creation (each destroy accepts NULL). */
static void run_release(pd_partial *part, extra_pavements *xp, pd_fleet_blocks *blk, pd_fleet_damage *dmg,
                        pd_fleet_stats *st, pd_fleet *f, pd_backend *b)
{
    pd_partial_destroy(part);
    extra_destroy(xp);
    pd_fleet_blocks_destroy(blk);
    pd_fleet_damage_destroy(dmg);
    pd_fleet_stats_destroy(st);
    pd_fleet_destroy(f);
    pd_backend_destroy(b);
}

static int run_main(int argc, char **argv, pd_run_scale *sc)
{
    const char *file = NULL, *out_dir = ".", *stem = NULL;
    const char *backend = "auto";
    long long nreal = -1, threads = 0, batch = 0, device = -1, stop_round = 0;
    uint64_t seed = UINT64_MAX; /* above the option's range: not given */
    int json = 0, quiet = 0, no_figures = 0, save_forces = 0, fast = 0, units = PD_CLI_SI, self_check = 0;
    pd_cli_sets sets = { .n = 0 };
    const char *shard_kn = NULL, *every = NULL, *target_rse = NULL;
    const pd_cli_option opts[] = {
        PD_CLI_INT_OPT("--realizations", &nreal, 1, 4294967295.0, "N",
                       "override [study] realizations (number of vehicle passes simulated)"),
        PD_CLI_STR_OPT("--backend", &backend, "NAME",
                       "batch backend: auto (default: cuda, else an OpenCL GPU, else simd),\n"
                       "scalar (reference, one lane), simd (lane-blocked C, OpenMP threads),\n"
                       "opencl (PoCL on the CPU or any OpenCL device), cuda"),
        PD_CLI_INT_OPT("--threads", &threads, 1, 4096, "N",
                       "CPU threads (simd backend, host side of devices; default: all cores)"),
        PD_CLI_INT_OPT("--batch", &batch, 1, 1048576, "N",
                       "realizations per launch (default [study] batch_size); bounds memory"),
        PD_CLI_INT_OPT("--device", &device, 0, 2147483647.0, "N", "OpenCL device index / CUDA ordinal"),
        PD_CLI_U64_OPT("--seed", &seed, INT64_MAX, "S",
                       "override [study] seed (results are a function of seed and index only)"),
        PD_CLI_PATH_OPT("--out-dir", &out_dir, "DIR", "directory of the output files (default: the current directory)"),
        PD_CLI_STR_OPT("--stem", &stem, "NAME", "output file stem (default: the study name, e.g. baseline)"),
        PD_CLI_FLAG_OPT("--save-forces", &save_forces,
                        "also store every station force in STEM.h5 (/realizations/forces_n; large)"),
        PD_CLI_FLAG_OPT("--no-figures", &no_figures, "skip the gnuplot figures (STEM_*.gp and STEM_*.png)"),
        PD_CLI_FLAG_OPT("--self-check", &self_check,
                        "check the backend first (Philox known answers, a short fleet against scalar at\n"
                        "the documented tolerance; auto does it for every GPU): a failure exits 1"),
        PD_CLI_FLAG_OPT("--fast-math", &fast,
                        "relaxed device math (OpenCL -cl-fast-relaxed-math; deviation: docs/batch.md)"),
        PD_CLI_SET_OPT(&sets, "override a key of the study file, e.g. --set study.seed=7 or\n"
                              "--set dist.speed.mean=45mph (repeatable)"),
        PD_CLI_UNITS_OPT(&units, "units of the text summary (default si: N, m; us: lbf, ft); files and\n"
                                 "--json stay SI"),
        PD_CLI_FLAG_OPT("--quiet", &quiet, "no progress bar (it is shown on a terminal's stderr only)"),
        PD_CLI_FLAG_OPT("--json", &json, "print the summary JSON (STEM_summary.json) on stdout instead of the text"),
        /* scale-out (issue 11; values checked by pd_run_scale_values, run_scale.c) */
        PD_CLI_STR_OPT("--shard", &shard_kn, "K/N",
                       "run only part K of N (whole statistics blocks) into DIR/STEM_shard_K_of_N.h5,\n"
                       "partial results for `pavedyn merge` (any scheduler, e.g. a Slurm job array)"),
        PD_CLI_PATH_OPT("--checkpoint", &sc->checkpoint, "FILE",
                        "every --checkpoint-every T (default 60 s) at a block boundary: the rows since\n"
                        "the last one into FILE.rows.A-B (once), the state and their index into FILE\n"
                        "(atomic); --resume FILE continues such a run exactly; removed after the run"),
        PD_CLI_STR_OPT("--checkpoint-every", &every, "T",
                       "checkpoint interval: a time with its unit or seconds (default 60 s)"),
        PD_CLI_PATH_OPT("--resume", &sc->resume, "FILE",
                        "continue from a checkpoint of this study and build (else exit 2)"),
        PD_CLI_STR_OPT("--target-rse", &target_rse, "X",
                       "stop at the first round end (--stop-round) where the relative standard\n"
                       "error of the fleet's damage per pass (DLC without [pavement]) is below X\n"
                       "(e.g. 0.01); realizations is the cap; JSON realizations_done, stopped_by;\n"
                       "under mpirun too (the same stop and outputs for every rank count)"),
        PD_CLI_INT_OPT("--stop-round", &stop_round, 1, 1048576, "N",
                       "statistics blocks per round of --target-rse (default 10): the rule is checked\n"
                       "after each round, whose blocks are split over the MPI ranks"),
        PD_CLI_END,
    };
    const pd_cli_spec spec = { .sub = "run", .usage = RUN_USAGE, .opts = opts, .epilog = RUN_EPILOG, .pos = &file,
                               .max_pos = 1, .pos_name = "study file" };
    PD_CLI_PARSE_OR_RETURN(&spec, argc, argv, NULL);
    if (pd_run_scale_values(sc, shard_kn, every, target_rse)) return PD_EXIT_INPUT;
    if (stop_round > 0) sc->stop_round = (long)stop_round;
    if (stem && (!*stem || strchr(stem, '/') || has_control(stem)))
        return pd_cli_fail(PD_EXIT_INPUT, "run", "--stem needs a file name without '/' or control characters");
    int figures = !no_figures;
    pd_backend_config cfg;
    pd_backend_config_default(&cfg);
    if (pd_backend_parse(NULL, backend, &cfg.kind) != PD_OK)
        return pd_cli_fail(PD_EXIT_INPUT, "run", "unknown backend '%s' (expected auto, scalar, simd, opencl or cuda)",
                           backend);
    if (threads == 0 && sc->ranks > 1) {
        /* ranks on one node share its cores (OpenMPI binds one core per rank by default) */
        long ncpu = sysconf(_SC_NPROCESSORS_ONLN), per = ncpu / (sc->local_ranks > 0 ? sc->local_ranks : 1);
        threads = per > 0 ? per : 1;
    }
    cfg.threads = (int)threads;
    cfg.device = (int)device;
    cfg.fast_math = fast;

    pd_context *ctx = pd_cli_context("run", 1); /* writes files: catches the signals */
    if (!ctx) return PD_EXIT_FAIL;
    if (threads) pd_context_set_threads(ctx, (int)threads);
    pd_study *s = calloc(1, sizeof *s);
    if (!s) {
        pd_context_destroy(ctx);
        return pd_cli_fail(PD_EXIT_FAIL, "run", "out of memory");
    }
    int code = PD_EXIT_OK, rc;
    pd_run_resume ck_in; /* --resume: the checkpoint and its row files */
    memset(&ck_in, 0, sizeof ck_in);
    char data_dir[1024] = "", study_file[1100];
    pd_ini *ini = NULL;
    rc = pd_cli_load_ini_or_default(ctx, "run", file, sets.v, sets.n, "baseline.ini (embedded)", pd_study_default_text(),
                                    data_dir, sizeof data_dir, &ini);
    if (file) snprintf(study_file, sizeof study_file, "%s", file);
    else snprintf(study_file, sizeof study_file, "(embedded baseline.ini, vehicles from %s)", data_dir);
    if (rc) {
        code = pd_cli_exit_for(rc) == PD_EXIT_OK ? PD_EXIT_INPUT : pd_cli_exit_for(rc);
        goto done;
    }
    {
        char base[1100];
        snprintf(base, sizeof base, "%s/studies", data_dir);
        pd_study_from_ini(ctx, ini, file ? NULL : base, s);
        rc = pd_ini_finish(ini);
        if (rc) {
            pd_cli_print_diags(ini);
            code = PD_EXIT_INPUT;
            goto done;
        }
    }
    if (sc->shard_n > 0 && sc->ranks > 1) {
        code = pd_cli_fail(PD_EXIT_INPUT, "run", "--shard runs one process: not under mpirun");
        goto done;
    }
    if ((sc->checkpoint || sc->resume) && (sc->ranks > 1 || sc->shard_n > 0)) {
        code = pd_cli_fail(PD_EXIT_INPUT, "run", "--checkpoint / --resume run one whole study: not under mpirun, "
                                                 "not with --shard");
        goto done;
    }
    if (nreal > 0) s->realizations = nreal;
    if (seed != UINT64_MAX) s->seed = seed;
    if (batch > 0) s->batch_size = batch;
    if (!stem) stem = s->name[0] ? s->name : "study";
    if (sc->checkpoint && has_control(sc->checkpoint)) {
        code = pd_cli_fail(PD_EXIT_INPUT, "run", "--checkpoint needs a file name without control characters");
        goto done;
    }
    if (sc->resume) {
        /* refused before anything is written: not a checkpoint, another study or build, a row file
         * missing, truncated or not the one the checkpoint recorded */
        code = pd_run_resume_load(ctx, s, sc->resume, &ck_in);
        if (code) goto done;
    }
    for (int k = 0; k < sc->nparts; k++) {
        /* pavedyn merge: every part of this study and build, before anything is written */
        pd_partial_info pi;
        rc = pd_partial_read_info(ctx, sc->part_bytes[k], sc->part_len[k], &pi);
        if (!rc) rc = pd_partial_check(ctx, s, &pi, sc->part_name[k]);
        if (rc) {
            code = pd_cli_fail(PD_EXIT_INPUT, "merge", "%s", pd_context_last_error(ctx));
            goto done;
        }
    }
    {
        pd_backend *b = NULL;
        pd_fleet *f = NULL;
        pd_fleet_stats *st = NULL;
        pd_results *res = NULL;
        pd_fleet_damage *dmg = NULL;
        pd_fleet_blocks *blk = NULL;
        rc = pd_backend_create(ctx, &cfg, &b);
        if (rc) {
            code = pd_cli_fail(rc == PD_ERR_UNAVAILABLE ? PD_EXIT_INPUT : PD_EXIT_FAIL, "run", "backend %s: %s",
                               backend, pd_context_last_error(ctx));
            goto done;
        }
        if (pd_backend_skipped(b)[0] && sc->rank == 0)
            fprintf(stderr, "pavedyn run: auto skipped a device that failed its self-check: %s\n", pd_backend_skipped(b));
        if (self_check) {
            /* --self-check: the chosen backend proves itself before the study (docs/batch.md) */
            pd_backend_check chk;
            rc = pd_backend_self_check(b, &chk);
            if (rc || !chk.passed) {
                code = pd_cli_fail(PD_EXIT_FAIL, "run", "backend %s (%s) failed its self-check: %s", backend,
                                   pd_backend_device(b), rc ? pd_context_last_error(ctx) : chk.message);
                pd_backend_destroy(b);
                goto done;
            }
        }
        rc = pd_fleet_create(ctx, s, b, 0, &f);
        if (!rc) rc = pd_fleet_stats_create(ctx, s, &st);
        if (!rc && s->damage.enabled) rc = pd_fleet_damage_create(ctx, s, f, (int)threads, &dmg);
        if (!rc) rc = pd_fleet_blocks_create(ctx, s, &blk);
        extra_pavements xp;
        memset(&xp, 0, sizeof xp);
        if (!rc && s->npavements > 1) rc = extra_create(ctx, s, f, (int)threads, &xp);
        /* this process's part of the realizations: all of them, or an MPI rank's whole blocks */
        long first = 0, end = s->realizations;
        if (sc->shard_n > 0) part_range(s, sc->shard_k - 1, sc->shard_n, &first, &end);
        else part_range(s, sc->rank, sc->ranks, &first, &end);
        if (sc->nparts > 0) first = end = 0; /* pavedyn merge: everything comes from the parts */
        const int shard = sc->shard_n > 0;
        const int root = sc->rank == 0 && !shard; /* writes the outputs */
        pd_partial *part = NULL; /* the rows and the state a rank > 0 sends to rank 0, or a shard's */
        if (!rc && (!root || sc->checkpoint)) {
            /* every pavement's response points (its damage rows in the partial) */
            size_t P[PD_STUDY_MAX_PAVEMENTS] = { 0 };
            int np = 1;
            for (int k = 0; dmg && k < 1 + xp.n; k++) {
                pd_damage_info di;
                const pd_fleet_damage *dk = k ? xp.d[k - 1] : dmg;
                if (pd_damage_plan_info(pd_fleet_damage_plan(dk), &di) == PD_OK) P[k] = di.n_points;
                np = k + 1;
            }
            rc = pd_partial_create_n(ctx, s, save_forces, np, P, &part);
        }
        pd_results_info info = { pd_backend_name(pd_backend_kind_of(b)), pd_backend_device(b), 0.0, save_forces };
        /* the output folder (mkdir -p) only now that the input is known to be good;
         * an output that cannot be written is a runtime failure: exit 1 */
        char dir_err[1200] = "";
        if (!rc && (root || shard)) {
            rc = pd_mkdir_p(ctx, out_dir);
            if (!rc && access(out_dir, W_OK) != 0) {
                snprintf(dir_err, sizeof dir_err, "--out-dir %s: not writable: %s", out_dir, strerror(errno));
                rc = PD_ERR_IO;
            }
        }
        if (!rc && root) rc = pd_results_create(ctx, s, out_dir, stem, &info, &res);
        if (!rc && root) {
            size_t removed = 0, kept = 0;
            pd_results_stale(res, &removed, &kept);
            if (removed)
                fprintf(stderr, "pavedyn run: removed %zu stale temporary file(s) of killed runs (%s/%s*.tmp.PID)\n",
                        removed, out_dir, stem);
            if (kept)
                fprintf(stderr, "pavedyn run: note: %zu temporary file(s) %s/%s*.tmp.PID belong to running processes; "
                                "left in place\n",
                        kept, out_dir, stem);
        }
        pd_run_ckpt ck; /* --checkpoint FILE: its lock, row files and index */
        memset(&ck, 0, sizeof ck);
        if (!rc && root && sc->checkpoint) {
            size_t removed = 0;
            rc = pd_run_ckpt_begin(ctx, sc->checkpoint, sc->resume ? &ck_in : NULL, &ck, &removed, dir_err, sizeof dir_err);
            if (rc == PD_ERR_BUSY)
                snprintf(dir_err, sizeof dir_err, "--checkpoint %s: another running process checkpoints into it (%s)",
                         sc->checkpoint, pd_context_last_error(ctx));
            if (removed)
                fprintf(stderr, "pavedyn run: removed %zu stale row file(s) %s.rows.* that no checkpoint lists (a killed "
                                "checkpoint interval)\n",
                        removed, sc->checkpoint);
        }
        if (rc) {
            code = pd_cli_fail(pd_cli_exit_for(rc) == PD_EXIT_OK ? PD_EXIT_FAIL : pd_cli_exit_for(rc), "run", "%s",
                               dir_err[0] ? dir_err : pd_context_last_error(ctx));
            pd_run_ckpt_end(&ck, 0);
            if (res) pd_results_abort(res);
            run_release(part, &xp, blk, dmg, st, f, b);
            if (!root) pd_run_mpi_send(sc, code, pd_context_last_error(ctx), strlen(pd_context_last_error(ctx)) + 1);
            else pd_run_mpi_abort(sc, code);
            goto done;
        }
        int bar = root && !quiet && isatty(STDERR_FILENO);
        double t0 = 0.0, steps = 0.0, kern = 0.0, flops = 0.0;
        {
            struct timespec ts;
            clock_gettime(CLOCK_MONOTONIC, &ts);
            t0 = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
        }
        double elapsed = 0.0, last_ck = 0.0;
        char mpi_err[1100] = "";
        if (!rc && sc->resume) {
            /* --resume: the checkpoint's accumulators merged, the rows of its row files into the
             * outputs (in index order); on from its end */
            pd_fleet_damage *dk[PD_STUDY_MAX_PAVEMENTS];
            pd_fleet_blocks *bk[PD_STUDY_MAX_PAVEMENTS];
            int nk = all_pavements(dmg, blk, &xp, dk, bk);
            rc = pd_run_resume_apply(ctx, &ck_in, st, dk, bk, nk, res, mpi_err, sizeof mpi_err);
            first = (long)ck_in.info.next;
            steps += ck_in.info.vehicle_steps;
            kern += ck_in.info.kernel_seconds;
            flops += ck_in.info.flops;
        }
        pd_run_resume_free(ctx, &ck_in);
        size_t cap = pd_fleet_batch_capacity(f);
        /* batches end on block boundaries (a block is then never split over two launches' ends) */
        long bs = pd_study_stats_block(s);
        if ((long)cap >= bs) cap -= cap % (size_t)bs;
        /* --target-rse: the realizations run in rounds of sc->stop_round whole blocks (a number fixed
         * by the options, never by the rank count); a round's blocks are split over the ranks like
         * the whole study otherwise; after each round rank 0 has merged every rank's part of it in
         * index order and decides for all whether the rule holds (docs/batch.md "Stop rule") */
        const int rounds = sc->target_rse > 0.0 && sc->nparts == 0;
        if (rounds && sc->ranks > 1) {
            /* every rank takes its part of every round, not one range */
            first = 0;
            end = s->realizations;
        }
        const long nblocks = (s->realizations + bs - 1) / bs, rb = sc->stop_round;
        long round = rounds ? (first / bs) / rb : 0;
        long span = rounds && sc->ranks > 1 ? s->realizations : end - first;
        if (bar) progress(0, span, 0.0, 0);
        const char *stopped_by = "count";
        long done_total = s->realizations; /* realizations in the outputs */
        long progressed = 0;               /* realizations this process has run (the bar) */
        int sent = 0;                      /* a rank > 0 sent its rounds already (nothing left at the end) */
        rank_spill spill = { NULL, first, 0 }; /* a rank > 0: its rows on their way to rank 0 */
        const int spilling = sc->ranks > 1 && !root && !shard && part;
        unsigned char *segs = NULL;        /* --shard with --target-rse: the segments of the rounds */
        size_t nsegs = 0;
        for (int more = 1; more && !rc;) {
            long lo = first, hi = end, round_end = end;
            if (rounds) {
                long b0 = round * rb, b1 = b0 + rb < nblocks ? b0 + rb : nblocks, m = b1 - b0;
                if (b0 >= nblocks) break;
                /* this rank's blocks of the round: the split of part_range over the round's m blocks */
                long c0 = b0 + (long)(((long long)m * sc->rank) / sc->ranks);
                long c1 = b0 + (long)(((long long)m * (sc->rank + 1)) / sc->ranks);
                round_end = b1 * bs < s->realizations ? b1 * bs : s->realizations;
                lo = c0 * bs > first ? c0 * bs : first;
                hi = c1 * bs < round_end ? c1 * bs : round_end;
                if (hi > end) hi = end;
                if (hi < lo) hi = lo;
            }
            spill.from = lo;
            for (long next = lo; next < hi && !rc;) {
                size_t n = (size_t)(hi - next) < cap ? (size_t)(hi - next) : cap;
                const pd_realization_result *rr;
                const pd_realization *pp;
                rc = pd_fleet_run(f, (uint32_t)next, n, &rr, &pp);
                if (!rc) rc = pd_fleet_stats_accumulate(st, rr, pp, n);
                if (!rc && root) rc = pd_results_append(res, rr, pp, n);
                if (!rc && dmg) rc = pd_fleet_damage_add(dmg, rr, pp, n);
                if (!rc && dmg && root) rc = pd_results_damage_append(res, dmg);
                pd_fleet_damage_rows dr[PD_STUDY_MAX_PAVEMENTS];
                if (!rc) {
                    pd_fleet_damage_last_rows(dmg, &dr[0]);
                    rc = pd_fleet_blocks_add(blk, rr, n, dmg ? dr[0].damage_per_pass : NULL);
                }
                if (!rc && xp.n) rc = extra_add(&xp, rr, pp, n, root ? res : NULL);
                /* the partial: every pavement's damage rows (pavement order) */
                for (int k = 0; !rc && k < xp.n; k++) pd_fleet_damage_last_rows(xp.d[k], &dr[k + 1]);
                if (!rc && part) rc = pd_partial_add_rows(part, rr, pp, n, dmg ? dr : NULL);
                pd_fleet_run_stats rs;
                pd_fleet_last_run(f, &rs);
                steps += rs.lane_steps;
                kern += rs.seconds_kernel;
                flops += rs.flops;
                next += (long)n;
                progressed += (long)n;
                /* a rank > 0 keeps no rows: each batch's go to its spill file at once */
                if (!rc && spilling) rc = spill_rows(ctx, s, out_dir, stem, sc->rank, part, &spill, next, mpi_err, sizeof mpi_err);
                if (!rc && (next % bs == 0 || next == hi)) rc = pd_fleet_blocks_close(blk);
                if (!rc && xp.n && (next % bs == 0 || next == hi)) rc = extra_close(&xp);
                elapsed = now_since(t0);
                if (!rc && sc->checkpoint && next < end && next % bs == 0 && elapsed - last_ck >= sc->checkpoint_every_s) {
                    /* --checkpoint: the interval's rows once, then every accumulator and the next index */
                    rc = write_checkpoint(ctx, &ck, s, part, next, steps, kern, flops, elapsed, st, dmg, blk, &xp);
                    last_ck = elapsed;
                }
                if (bar) progress(root && sc->ranks > 1 && rounds ? next : progressed, span, elapsed, 0);
            }
            if (!rc) rc = pd_fleet_blocks_close(blk);
            if (!rc && xp.n) rc = extra_close(&xp);
            if (!rounds) break;
            /* the end of a round: every rank's part of it at rank 0, the rule decided there */
            int stop = 0;
            if ((sc->ranks > 1 && !root) || shard) {
                if (shard) {
                    /* --shard: this round's part of the shard, a segment of its file (pavedyn merge
                     * applies the rule at the round ends: docs/batch.md "Stop rule") */
                    if (!rc) rc = finish_part(ctx, s, part, lo, hi, 1, steps, kern, flops, elapsed, st, dmg, blk, &xp);
                    if (!rc) {
                        size_t len = 0;
                        const unsigned char *bytes = pd_partial_bytes(part, &len);
                        unsigned char *q = realloc(segs, nsegs + len);
                        if (!q) {
                            snprintf(mpi_err, sizeof mpi_err, "out of memory (shard segments)");
                            rc = PD_ERR_NOMEM;
                        } else {
                            memcpy(q + nsegs, bytes, len);
                            segs = q;
                            nsegs += len;
                        }
                    }
                } else {
                    send_part(ctx, sc, s, part, &spill, rc, lo, hi, steps, kern, flops, elapsed, st, dmg, blk, &xp, mpi_err,
                              sizeof mpi_err);
                    sent = 1;
                }
                /* the next round starts empty: its state and rows are sent on their own */
                pd_partial_clear_rows(part);
                steps = kern = flops = 0.0;
                pd_fleet_damage_reset(dmg);
                pd_fleet_stats_destroy(st);
                pd_fleet_blocks_destroy(blk);
                st = NULL;
                blk = NULL;
                int rc2 = pd_fleet_stats_create(ctx, s, &st);
                if (!rc2) rc2 = pd_fleet_blocks_create(ctx, s, &blk);
                if (!rc2) rc2 = extra_reset(ctx, &xp);
                if (!rc) rc = rc2;
            } else if (sc->ranks > 1 && !rc) {
                double cnt[3] = { steps, kern, flops };
                rc = gather_ranks(ctx, sc, s, st, dmg, blk, &xp, res, cnt, mpi_err, sizeof mpi_err);
                steps = cnt[0];
                kern = cnt[1];
                flops = cnt[2];
            }
            if (root) stop = rc ? -1 : stop_metric(blk, &xp) < sc->target_rse;
            if (pd_run_mpi_bcast_int(sc, &stop)) {
                if (!rc) snprintf(mpi_err, sizeof mpi_err, "MPI: the stop rule's broadcast failed");
                rc = rc ? rc : PD_ERR_IO;
            }
            if (stop == 1) {
                stopped_by = "target_rse";
                done_total = round_end;
            }
            /* a rank > 0 ends only on rank 0's word (it reports its failure at the round end) */
            if (stop || round_end >= end || (rc && sc->ranks == 1)) more = 0;
            round++;
        }
        if (bar) progress(rounds && sc->ranks > 1 ? done_total : progressed, span, elapsed, 1);
        if (!rc) rc = pd_fleet_blocks_close(blk);
        if (!rc && xp.n) rc = extra_close(&xp);
        if (shard) {
            /* --shard K/N: the partial results file instead of the outputs */
            char path[1400], sfile[2200] = "", args[4096];
            snprintf(path, sizeof path, "%s/%s_shard_%d_of_%d.h5", out_dir, stem, sc->shard_k, sc->shard_n);
            if (file) {
                /* absolute: the merge may run in another directory */
                char cwd[1024];
                if (file[0] != '/' && getcwd(cwd, sizeof cwd)) snprintf(sfile, sizeof sfile, "%.1023s/%.1100s", cwd, file);
                else snprintf(sfile, sizeof sfile, "%s", file);
            }
            run_args_of(args, sizeof args, s, sets.v, sets.n, save_forces, backend, stem, sc);
            if (!rc && !rounds) rc = finish_part(ctx, s, part, first, end, 1, steps, kern, flops, elapsed, st, dmg, blk, &xp);
            if (!rc) {
                size_t len = nsegs;
                const unsigned char *bytes = rounds ? segs : pd_partial_bytes(part, &len);
                rc = write_part(ctx, path, bytes, len, "shard", sfile, args, sc->shard_k, sc->shard_n);
            }
            free(segs);
            segs = NULL;
            if (rc) {
                code = pd_cli_fail(pd_cli_exit_for(rc) == PD_EXIT_OK ? PD_EXIT_FAIL : pd_cli_exit_for(rc), "run", "%s",
                                   mpi_err[0] ? mpi_err : pd_context_last_error(ctx));
            } else if (json) {
                pd_json j;
                pd_json_init(&j, stdout);
                pd_json_obj_begin(&j, NULL);
                pd_json_str(&j, "study", s->name);
                pd_json_int(&j, "shard", sc->shard_k);
                pd_json_int(&j, "shards", sc->shard_n);
                pd_json_int(&j, "first", first);
                pd_json_int(&j, "next", end);
                pd_json_int(&j, "realizations_done", end - first);
                pd_json_num(&j, "wall_time_s", elapsed);
                pd_json_str(&j, "file", path);
                pd_json_obj_end(&j);
                pd_json_finish(&j);
            } else {
                printf("study %s: shard %d/%d, realizations [%ld, %ld) in %.1f s -> %s (combine: pavedyn merge)\n",
                       s->name, sc->shard_k, sc->shard_n, first, end, elapsed, path);
            }
        }
        if (!root && !shard) {
            /* a rank > 0: its rows and accumulators to rank 0, or its failure (round by round: sent) */
            if (!sent)
                send_part(ctx, sc, s, part, &spill, rc, first, end, steps, kern, flops, elapsed, st, dmg, blk, &xp, mpi_err,
                          sizeof mpi_err);
            code = rc ? PD_EXIT_FAIL : PD_EXIT_OK;
        }
        if (spill.fp) fclose(spill.fp);
        if (!root) {
            run_release(part, &xp, blk, dmg, st, f, b);
            goto done;
        }
        {
            /* rank 0: pavedyn merge's parts in index order (checked there for gaps and overlaps), the
             * other ranks' partials in rank (= index) order: rows appended, states merged */
            double cnt[3] = { steps, kern, flops };
            /* a part may hold segments (a shard run with the stop rule): one by one, and the rule at
             * every round end they reach, as the single run checks it; what follows the stop is
             * discarded (computed by the shards, never merged) */
            const long round_len = sc->stop_round * bs;
            int stopped = 0;
            for (int k = 0; k < sc->nparts && !rc && !stopped; k++) {
                size_t off = 0;
                while (!rc && !stopped && off < sc->part_len[k]) {
                    size_t one = 0;
                    pd_partial_info pi;
                    rc = pd_partial_segment(ctx, sc->part_bytes[k] + off, sc->part_len[k] - off, &one);
                    if (!rc) rc = pd_partial_read_info(ctx, sc->part_bytes[k] + off, one, &pi);
                    if (!rc)
                        rc = merge_part(ctx, s, sc->part_bytes[k] + off, one, sc->part_name[k], st, dmg, blk, &xp, res, cnt);
                    off += one;
                    long next = (long)pi.next;
                    if (!rc && sc->target_rse > 0.0 && (next % round_len == 0 || next == s->realizations) &&
                        stop_metric(blk, &xp) < sc->target_rse) {
                        stopped = 1;
                        stopped_by = "target_rse";
                        done_total = next;
                    }
                }
            }
            if (!rc && !rounds) rc = gather_ranks(ctx, sc, s, st, dmg, blk, &xp, res, cnt, mpi_err, sizeof mpi_err);
            steps = cnt[0];
            kern = cnt[1];
            flops = cnt[2];
        }
        elapsed = now_since(t0);
        /* every output is staged (finish, figures, the JSON) and committed as one set:
         * a failure or an interruption anywhere leaves the previous run's files intact */
        if (!rc) {
            info.seconds = elapsed;
            rc = dmg ? pd_results_damage_summary(res, dmg) : PD_OK;
            /* several pavements: /pavements/NAME/damage of the others */
            for (int k = 0; k < xp.n && !rc; k++) rc = pd_results_damage_summary(res, xp.d[k]);
            if (!rc) rc = pd_results_finish(res, st, &info);
            if (!rc && dmg) rc = pd_results_damage_csv(res, dmg);
            /* several pavements: STEM_<pavement>_damage*.csv, _stress_*.csv of the others */
            for (int k = 0; k < xp.n && !rc; k++) rc = pd_results_damage_csv(res, xp.d[k]);
            if (!rc) rc = pd_results_convergence_csv(res, blk);
        }
        int made = 0;
        char note[512] = "";
        if (!rc && figures) {
            /* the library stages the scripts and the figure jobs; the tool runs gnuplot on them */
            rc = pd_results_figures(res, st, note, sizeof note);
            if (!rc && dmg) {
                char note2[512] = "";
                rc = pd_results_damage_figures(res, dmg, note2, sizeof note2);
                if (!note[0]) snprintf(note, sizeof note, "%s", note2);
                /* several pavements: STEM_<pavement>_damage_*.png, _stress_history.png of the others */
                for (int k = 0; k < xp.n && !rc; k++) {
                    rc = pd_results_damage_figures(res, xp.d[k], note2, sizeof note2);
                    if (!note[0]) snprintf(note, sizeof note, "%s", note2);
                }
            }
            if (!rc) rc = pd_results_convergence_figure(res, blk, note, sizeof note);
            if (!rc) rc = pd_cli_figures(res, stem, &made, note, sizeof note);
        } else if (!figures) {
            snprintf(note, sizeof note, "figures skipped (--no-figures)");
        }
        run_summary R = { s, st, f, pd_backend_name(pd_backend_kind_of(b)), pd_backend_device(b),
                          pd_backend_lanes(b), pd_backend_threads(b), elapsed, steps, kern, flops, out_dir, stem,
                          study_file, made, note, save_forces, dmg, blk, done_total, sc->ranks,
                          sc->nparts > 0 ? sc->nparts : 1, stopped_by, { 0 }, pd_backend_skipped(b), &xp };
        pd_backend_check_of(b, &R.check);
        if (!rc) {
            FILE *fp = NULL;
            rc = pd_results_stage(res, "_summary.json", &fp);
            if (!rc) {
                pd_json j;
                pd_json_init(&j, fp);
                write_summary(&j, &R);
                pd_json_finish(&j);
            }
        }
        if (!rc) rc = pd_results_commit(res, NULL, NULL);
        else pd_results_abort(res);
        res = NULL;
        /* --checkpoint: once the outputs hold every row, the checkpoint and its row files go; after a
         * failure they stay for --resume */
        pd_run_ckpt_end(&ck, !rc);
        if (rc) {
            if (bar) fputc('\n', stderr);
            code = pd_cli_fail(pd_cli_exit_for(rc) == PD_EXIT_OK ? PD_EXIT_FAIL : pd_cli_exit_for(rc), "run", "%s",
                               mpi_err[0] ? mpi_err : pd_context_last_error(ctx));
            /* the other ranks may still wait to send: end them all */
            pd_run_mpi_abort(sc, code);
        } else {
            if (note[0] && figures && !json) fprintf(stderr, "pavedyn run: %s\n", note);
            if (json) {
                pd_json j;
                pd_json_init(&j, stdout);
                write_summary(&j, &R);
                pd_json_finish(&j);
            } else {
                printf("study %s: %ld realizations on %s (%s) in %.1f s (%.0f realizations/s, %.3g vehicle-steps/s)\n",
                       s->name, done_total, R.backend, R.device, elapsed,
                       elapsed > 0 ? (double)done_total / elapsed : 0.0, kern > 0 ? steps / kern : 0.0);
                for (int v = 0; v < s->nvehicles; v++) {
                    int na = pd_fleet_stats_naxles(st, v);
                    printf("  %-14s %6ld passes  DLC per axle:", s->vehicle[v].name, pd_fleet_stats_count(st, v));
                    for (int a = 0; a < na; a++) printf(" %.3f", pd_fleet_stats_dlc_mean(st, v, a));
                    printf("   peak/static:");
                    for (int a = 0; a < na; a++)
                        printf(" %.2f", pd_fleet_stats_peak_mean(st, v, a) / pd_fleet_stats_static(st, v, a));
                    printf("\n");
                    if (na > 0) {
                        /* mean static axle loads and the largest mean aggregate loading (3.2) and where */
                        printf("  %-14s static axle loads (mean):", "");
                        for (int a = 0; a < na; a++)
                            printf(" %.0f", pd_cli_to_units(units, PD_Q_FORCE, pd_fleet_stats_static(st, v, a)));
                        int nk = pd_study_stations_per_slab(s), km = 0;
                        for (int k = 1; k < nk; k++)
                            if (pd_fleet_stats_aggregate_mean(st, v, k) > pd_fleet_stats_aggregate_mean(st, v, km)) km = k;
                        printf(" %s   aggregate max %.3f at %.2f %s\n", pd_cli_unit_name(units, PD_Q_FORCE),
                               pd_fleet_stats_aggregate_mean(st, v, km),
                               pd_cli_to_units(units, PD_Q_POSITION, km * pd_study_station_spacing(s)),
                               pd_cli_unit_name(units, PD_Q_POSITION));
                    }
                }
                if (dmg) print_damage(&R);
                /* several pavements: each one's fleet damage per pass (all of it in the JSON) */
                for (int k = 0; xp.n && k <= xp.n; k++) {
                    pd_fleet_damage_stats ds;
                    if (pd_fleet_damage_stats_of(k ? xp.d[k - 1] : dmg, -1, &ds)) continue;
                    printf("  pavement %-12s fleet damage per pass %.4g +- %.2g (se)\n", s->pavement_name[k], ds.mean,
                           ds.se);
                }
                long div = pd_fleet_stats_diverged(st);
                if (div) printf("  %ld realization(s) diverged (listed in %s/%s.h5 /diverged and the JSON)\n", div, out_dir, stem);
                printf("  results: %s/%s.h5, %s_summary.csv, %s_aggregate.csv, %s_dlc.csv, %s_summary.json", out_dir, stem,
                       stem, stem, stem, stem);
                if (made) printf(", %d figure(s)", made);
                printf("\n");
            }
            if (pd_fleet_stats_diverged(st) && !json)
                fprintf(stderr, "pavedyn run: warning: %ld realization(s) diverged and are excluded from the statistics\n",
                        pd_fleet_stats_diverged(st));
        }
        run_release(part, &xp, blk, dmg, st, f, b);
    }
done:
    pd_run_resume_free(ctx, &ck_in);
    pd_ini_destroy(ini);
    free(s);
    pd_context_destroy(ctx);
    return code;
}
