/* pavedyn — outputs of the damage stage of a fleet run: HDF5 rows and summary, CSV files,
 * gnuplot figures (batch module; issue 9, docs/batch.md "Results file" and "Damage stage").
 *
 * Kept apart from results.c: the HDF5 datasets go into the run's open file (pd_results_h5file)
 * and are created on the first append, opened and closed on every call, so results.c holds no
 * damage state and a study without [pavement] writes exactly what it did before. Every HDF5 call
 * is checked, each by name (ck: the first failing call, "dataset 'damage_point' row write", is
 * recorded in the results' checked-close state, pd_results_h5check, and reported); every
 * text file is staged in the run's set (pd_results_stage_of) and renamed with it by
 * pd_results_commit; the figures are staged as jobs the application renders
 * (pd_results_figure_add: the library spawns no process); every string that
 * reaches a gnuplot script is quoted by pd_gnuplot_quote.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "pavedyn/damage.h"
#include "pavedyn/io.h"
#include "pavedyn/study.h"
#include "pavedyn/version.h"
#include "pd_internal.h"
#include "study_internal.h"
#include "study_h5.h"

#define NREG PD_DAMAGE_REGIONS

/* ---------------------------------------------------------------- HDF5 helpers (checked) */

/* A check that records nothing (pd_study_h5_attr_str / _scalar: partial.c reports the file). */
static int ck_plain(void *user, int failed, const char *kind, const char *name, const char *call)
{
    (void)user;
    (void)kind;
    (void)name;
    (void)call;
    return failed ? -1 : 0;
}

int pd_study_h5_attr_str_ck(hid_t obj, const char *name, const char *val, pd_study_h5_ck ck, void *user)
{
    if (!ck) ck = ck_plain;
    hid_t t = H5Tcopy(H5T_C_S1);
    if (ck(user, t < 0, "attribute", name, "string type")) return -1;
    int bad = ck(user, H5Tset_size(t, strlen(val) + 1) < 0, "attribute", name, "string type size");
    hid_t sp = H5Screate(H5S_SCALAR);
    bad |= ck(user, sp < 0, "attribute", name, "dataspace");
    hid_t a = sp < 0 || bad ? -1 : H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (!bad) bad |= ck(user, a < 0, "attribute", name, "creation");
    if (a >= 0) {
        bad |= ck(user, H5Awrite(a, t, val) < 0, "attribute", name, "write");
        bad |= ck(user, H5Aclose(a) < 0, "attribute", name, "close");
    }
    if (sp >= 0) H5Sclose(sp); /* dataspaces and types hold no file data */
    H5Tclose(t);
    return bad ? -1 : 0;
}

int pd_study_h5_attr_scalar_ck(hid_t obj, const char *name, hid_t type, const void *val, pd_study_h5_ck ck, void *user)
{
    if (!ck) ck = ck_plain;
    hid_t sp = H5Screate(H5S_SCALAR);
    int bad = ck(user, sp < 0, "attribute", name, "dataspace");
    hid_t a = sp < 0 ? -1 : H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (!bad) bad |= ck(user, a < 0, "attribute", name, "creation");
    if (a >= 0) {
        bad |= ck(user, H5Awrite(a, type, val) < 0, "attribute", name, "write");
        bad |= ck(user, H5Aclose(a) < 0, "attribute", name, "close");
    }
    if (sp >= 0) H5Sclose(sp);
    return bad ? -1 : 0;
}

int pd_study_h5_attr_str(hid_t obj, const char *name, const char *val)
{
    return pd_study_h5_attr_str_ck(obj, name, val, NULL, NULL);
}

int pd_study_h5_attr_scalar(hid_t obj, const char *name, hid_t type, const void *val)
{
    return pd_study_h5_attr_scalar_ck(obj, name, type, val, NULL, NULL);
}

/* The damage outputs' check: the first failing call is recorded in the results (pd_results_h5check,
 * with the errno HDF5 met) as "KIND 'NAME' CALL", which pd_results_h5fail reports with the file. */
static int ck(void *user, int failed, const char *kind, const char *name, const char *call)
{
    if (!failed) return 0;
    char what[200];
    snprintf(what, sizeof what, "%s '%s' %s", kind, name, call);
    return pd_results_h5check(user, 1, what);
}

static int a_str(pd_results *r, hid_t obj, const char *name, const char *val)
{
    return pd_study_h5_attr_str_ck(obj, name, val, ck, r);
}

static int a_num(pd_results *r, hid_t obj, const char *name, double v)
{
    return pd_study_h5_attr_scalar_ck(obj, name, H5T_NATIVE_DOUBLE, &v, ck, r);
}

/* 1-D or 2-D dataset [n0][n1] (n1 = 0: 1-D) of `type` with a unit attribute. */
static int w_data(pd_results *r, hid_t g, const char *name, hid_t type, hsize_t n0, hsize_t n1, const void *v,
                  const char *unit)
{
    hsize_t dims[2] = { n0, n1 };
    hid_t sp = H5Screate_simple(n1 ? 2 : 1, dims, NULL);
    int bad = ck(r, sp < 0, "dataset", name, "dataspace");
    hid_t d = sp < 0 ? -1 : H5Dcreate2(g, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (!bad) bad |= ck(r, d < 0, "dataset", name, "creation");
    if (d >= 0) {
        if (n0 > 0) bad |= ck(r, H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0, "dataset", name, "write");
        if (unit) bad |= a_str(r, d, "unit", unit);
        bad |= ck(r, H5Dclose(d) < 0, "dataset", name, "close");
    }
    if (sp >= 0) H5Sclose(sp);
    return bad ? -1 : 0;
}

/* Group `name` of parent, opened or created; -1 on failure (recorded). */
static hid_t group_open_or_create(pd_results *r, hid_t parent, const char *name)
{
    htri_t e = H5Lexists(parent, name, H5P_DEFAULT);
    if (ck(r, e < 0, "group", name, "lookup")) return -1;
    hid_t g = e ? H5Gopen2(parent, name, H5P_DEFAULT) : H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (ck(r, g < 0, "group", name, e ? "open" : "creation")) return -1;
    return g;
}

static int group_close(pd_results *r, hid_t g, const char *name)
{
    return ck(r, H5Gclose(g) < 0, "group", name, "close");
}

/* The parent of a pavement's damage outputs: the file itself for the first pavement (pavement NULL:
 * /damage, /realizations/damage_*), /pavements/NAME for another of a study with several. pv_close
 * closes what pv_open opened; pv_open returns -1 on failure (recorded). */
typedef struct {
    hid_t all, one;
} pv_parent;
static hid_t pv_open(pd_results *r, hid_t file, const char *pavement, pv_parent *pv)
{
    pv->all = pv->one = -1;
    if (!pavement) return file;
    pv->all = group_open_or_create(r, file, "pavements");
    if (pv->all < 0) return -1;
    pv->one = group_open_or_create(r, pv->all, pavement);
    return pv->one;
}
static int pv_close(pd_results *r, pv_parent *pv, const char *pavement)
{
    int bad = 0;
    if (pv->one >= 0) bad |= group_close(r, pv->one, pavement);
    if (pv->all >= 0) bad |= group_close(r, pv->all, "pavements");
    return bad;
}
/* The name of the pavement of view s (pd_study_for_pavement) for pv_open: NULL for the first. */
static const char *pv_name(const pd_study *s) { return s && s->pavement_index > 0 ? s->pavement_name[0] : NULL; }

/* Append n rows of width w (w = 0: scalars) to the extendible dataset `name` of group g,
 * creating it (chunks of `chunk` rows, deflate 1) when absent. */
static int rows_append(pd_results *r, hid_t g, const char *name, hid_t type, hsize_t w, hsize_t n, hsize_t chunk,
                       const void *data, const char *unit)
{
    int rank = w ? 2 : 1;
    htri_t e = H5Lexists(g, name, H5P_DEFAULT);
    if (ck(r, e < 0, "dataset", name, "lookup")) return -1;
    hid_t d;
    if (!e) {
        hsize_t dims[2] = { 0, w }, maxd[2] = { H5S_UNLIMITED, w }, ch[2] = { chunk, w };
        hid_t sp = H5Screate_simple(rank, dims, maxd);
        hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
        int bad = ck(r, sp < 0 || pl < 0, "dataset", name, "dataspace / property list");
        if (!bad) bad |= ck(r, H5Pset_chunk(pl, rank, ch) < 0, "dataset", name, "chunk setting");
        if (!bad) bad |= ck(r, H5Pset_deflate(pl, 1) < 0, "dataset", name, "deflate setting");
        d = bad ? -1 : H5Dcreate2(g, name, type, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
        if (pl >= 0) H5Pclose(pl);
        if (sp >= 0) H5Sclose(sp);
        if (bad || ck(r, d < 0, "dataset", name, "creation")) return -1;
        if (unit && a_str(r, d, "unit", unit)) {
            H5Dclose(d);
            return -1;
        }
    } else {
        d = H5Dopen2(g, name, H5P_DEFAULT);
        if (ck(r, d < 0, "dataset", name, "open")) return -1;
    }
    hsize_t cur[2] = { 0, 0 };
    hid_t fs0 = H5Dget_space(d);
    int bad = ck(r, fs0 < 0 || H5Sget_simple_extent_dims(fs0, cur, NULL) < 0, "dataset", name, "extent query");
    if (fs0 >= 0) H5Sclose(fs0);
    if (!bad && n > 0) {
        hsize_t ext[2] = { cur[0] + n, w }, start[2] = { cur[0], 0 }, cnt[2] = { n, w };
        bad |= ck(r, H5Dset_extent(d, ext) < 0, "dataset", name, "extension");
        hid_t fs = bad ? -1 : H5Dget_space(d);
        if (!bad) bad |= ck(r, fs < 0, "dataset", name, "file dataspace");
        if (!bad) bad |= ck(r, H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) < 0, "dataset", name,
                            "row selection");
        hid_t ms = bad ? -1 : H5Screate_simple(rank, cnt, NULL);
        if (!bad) bad |= ck(r, ms < 0, "dataset", name, "memory dataspace");
        if (!bad) bad |= ck(r, H5Dwrite(d, type, ms, fs, H5P_DEFAULT, data) < 0, "dataset", name, "row write");
        if (ms >= 0) H5Sclose(ms);
        if (fs >= 0) H5Sclose(fs);
    }
    bad |= ck(r, H5Dclose(d) < 0, "dataset", name, "close");
    return bad ? -1 : 0;
}

/* ---------------------------------------------------------------- HDF5 rows and summary */

pd_status pd_results_damage_append(pd_results *r, const pd_fleet_damage *d)
{
    pd_context *ctx = pd_fleet_damage_context(d);
    if (!r || !d) return pd_error(ctx, PD_ERR_INVALID, "pd_results_damage_append: no open results file");
    pd_fleet_damage_rows w;
    pd_fleet_damage_last_rows(d, &w);
    return pd_results_damage_append_rows_of(r, pv_name(pd_fleet_damage_study(d)), &w);
}

pd_status pd_results_damage_append_rows(pd_results *r, const pd_fleet_damage_rows *wp)
{
    return pd_results_damage_append_rows_of(r, NULL, wp);
}

pd_status pd_results_damage_append_rows_of(pd_results *r, const char *pavement, const pd_fleet_damage_rows *wp)
{
    pd_context *ctx = r ? pd_results_context(r) : NULL;
    hid_t file = r ? (hid_t)pd_results_h5file(r) : -1;
    if (!r || !wp || file < 0) return pd_error(ctx, PD_ERR_INVALID, "pd_results_damage_append: no open results file");
    const pd_fleet_damage_rows w = *wp;
    if (w.n == 0) return PD_OK;
    hsize_t P = (hsize_t)w.n_points, n = (hsize_t)w.n;
    /* chunks of at most ~1 MB of point rows, 1024 rows of scalars */
    hsize_t ch = (hsize_t)(1u << 17) / (P ? P : 1);
    if (ch < 1) ch = 1;
    if (ch > 1024) ch = 1024;
    int64_t *crit = pd_malloc(ctx, w.n * sizeof *crit);
    if (!crit) return PD_ERR_NOMEM;
    for (size_t k = 0; k < w.n; k++) crit[k] = w.critical_point[k];
    pv_parent pv;
    hid_t parent = pv_open(r, file, pavement, &pv);
    hid_t g = parent < 0 ? -1 : group_open_or_create(r, parent, "realizations");
    int bad = g < 0;
    const char *u_pass = "1 (Miner damage per pass)", *u_reg = "1 (sum over the region's points, per pass)";
    if (!bad) {
        bad |= rows_append(r, g, "damage_per_pass", H5T_NATIVE_DOUBLE, 0, n, 1024, w.damage_per_pass, u_pass);
        bad |= rows_append(r, g, "damage_per_pass_static", H5T_NATIVE_DOUBLE, 0, n, 1024, w.damage_per_pass_static, u_pass);
        bad |= rows_append(r, g, "damage_total", H5T_NATIVE_DOUBLE, 0, n, 1024, w.damage_total, "1 (sum over the points, per pass)");
        bad |= rows_append(r, g, "damage_peak_stress_pa", H5T_NATIVE_DOUBLE, 0, n, 1024, w.peak_stress_pa, "Pa");
        bad |= rows_append(r, g, "damage_critical_point", H5T_NATIVE_INT64, 0, n, 1024, crit, "1 (point index, -1: none)");
        bad |= rows_append(r, g, "damage_point", H5T_NATIVE_DOUBLE, P, n, ch, w.point, u_pass);
        bad |= rows_append(r, g, "damage_point_static", H5T_NATIVE_DOUBLE, P, n, ch, w.point_static, u_pass);
        bad |= rows_append(r, g, "damage_region", H5T_NATIVE_DOUBLE, NREG, n, 1024, w.region, u_reg);
        bad |= rows_append(r, g, "damage_region_static", H5T_NATIVE_DOUBLE, NREG, n, 1024, w.region_static, u_reg);
        bad |= group_close(r, g, "realizations");
    }
    bad |= pv_close(r, &pv, pavement);
    pd_free(ctx, crit);
    /* harden-io's pattern: the failure is recorded in r (its close then frees the temporary's
     * blocks before H5Fclose) and reported with the results file's name */
    if (bad) return pd_results_h5fail(r, "appending a batch of damage rows"); /* the failing call: recorded by ck */
    return PD_OK;
}

static int write_stats_group(pd_results *r, hid_t g, const pd_fleet_damage *d, int type, size_t P, double *buf)
{
    pd_fleet_damage_stats st;
    if (pd_fleet_damage_stats_of(d, type, &st)) return -1;
    int bad = 0;
    bad |= a_num(r, g, "count", (double)st.count);
    bad |= a_num(r, g, "excluded", (double)st.excluded);
    bad |= a_num(r, g, "damage_per_pass_mean", st.mean);
    bad |= a_num(r, g, "damage_per_pass_sd", st.sd);
    bad |= a_num(r, g, "damage_per_pass_se", st.se);
    bad |= a_num(r, g, "damage_per_pass_q05", st.q05);
    bad |= a_num(r, g, "damage_per_pass_q50", st.q50);
    bad |= a_num(r, g, "damage_per_pass_q95", st.q95);
    bad |= a_num(r, g, "static_damage_per_pass", st.static_mean);
    bad |= a_num(r, g, "static_damage_per_pass_sd", st.static_sd);
    bad |= a_num(r, g, "static_damage_per_pass_se", st.static_se);
    bad |= a_num(r, g, "dynamic_to_static", st.dynamic_to_static);
    bad |= a_num(r, g, "equivalency_factor", st.equivalency_factor);
    bad |= a_num(r, g, "equivalency_factor_static", st.equivalency_factor_static);
    bad |= a_num(r, g, "critical_point", (double)st.critical_point);
    bad |= a_num(r, g, "critical_x_m", st.critical_x_m);
    bad |= a_num(r, g, "critical_y_m", st.critical_y_m);
    bad |= a_num(r, g, "critical_damage_per_pass", st.critical_damage);
    const char *u = "1 (mean Miner damage per pass)";
    if (pd_fleet_damage_map(d, type, 0, buf)) return -1;
    bad |= w_data(r, g, "mean_map", H5T_NATIVE_DOUBLE, P, 0, buf, u);
    if (pd_fleet_damage_map(d, type, 1, buf)) return -1;
    bad |= w_data(r, g, "mean_map_static", H5T_NATIVE_DOUBLE, P, 0, buf, u);
    bad |= w_data(r, g, "region_mean", H5T_NATIVE_DOUBLE, NREG, 0, st.region, u);
    bad |= w_data(r, g, "region_mean_static", H5T_NATIVE_DOUBLE, NREG, 0, st.region_static, u);
    return bad ? -1 : 0;
}

pd_status pd_results_damage_summary(pd_results *r, const pd_fleet_damage *d)
{
    pd_context *ctx = pd_fleet_damage_context(d);
    hid_t file = (hid_t)pd_results_h5file(r);
    if (!r || !d || file < 0) return pd_error(ctx, PD_ERR_INVALID, "pd_results_damage_summary: no open results file");
    const pd_study *s = pd_fleet_damage_study(d);
    pd_damage_info info;
    int rc = pd_damage_plan_info(pd_fleet_damage_plan(d), &info);
    if (rc) return rc;
    size_t P = info.n_points;
    double *buf = pd_malloc(ctx, (P ? P : 1) * sizeof *buf);
    int64_t *ibuf = pd_malloc(ctx, (P ? P : 1) * sizeof *ibuf);
    if (!buf || !ibuf) {
        pd_free(ctx, buf);
        pd_free(ctx, ibuf);
        return PD_ERR_NOMEM;
    }
    pv_parent pv;
    const char *pav = pv_name(s);
    hid_t parent = pv_open(r, file, pav, &pv);
    hid_t g = parent < 0 ? -1 : group_open_or_create(r, parent, "damage");
    int bad = g < 0;
    if (!bad) {
        const pd_study_damage *sd = &s->damage;
        if (pav) bad |= a_str(r, g, "pavement", pav);
        bad |= a_str(r, g, "pavement_file", sd->pavement_path);
        bad |= a_str(r, g, "fatigue_model", info.fatigue->name);
        bad |= a_str(r, g, "fatigue_citation", info.fatigue->citation);
        bad |= a_str(r, g, "cycles_method", pd_damage_cycles_names()[info.cycles]);
        bad |= a_str(r, g, "responses", pd_damage_responses_names()[info.responses]);
        bad |= a_num(r, g, "response_points", (double)P);
        bad |= a_num(r, g, "rupture_pa", info.rupture_pa);
        bad |= a_num(r, g, "gradient_k_per_m", sd->gradient_k_per_m);
        bad |= a_num(r, g, "warping_strain", sd->warping ? sd->warping_strain : 0.0);
        bad |= a_num(r, g, "self_weight", sd->self_weight);
        bad |= a_num(r, g, "slab_x0_m", info.slab_x0_m);
        bad |= a_num(r, g, "slab_length_m", info.slab_length_m);
        bad |= a_num(r, g, "model_slabs", (double)info.model_slabs);
        bad |= a_num(r, g, "station_spacing_m", info.station_spacing_m);
        bad |= a_num(r, g, "standard_axle_n", info.standard_axle_n);
        bad |= a_num(r, g, "standard_damage_per_pass", info.standard_damage_per_pass);
        bad |= a_num(r, g, "standard_peak_stress_pa", info.standard_peak_stress_pa);
        bad |= a_num(r, g, "static_principal_max_pa", info.static_principal_max_pa);
        bad |= w_data(r, g, "wander_grid_m", H5T_NATIVE_DOUBLE, info.n_wander, 0, info.wander_m, "m");
        hid_t gp = group_open_or_create(r, g, "points");
        bad |= gp < 0;
        if (gp >= 0) {
            for (size_t k = 0; k < P; k++) buf[k] = info.point_x_m[k] - info.slab_x0_m;
            bad |= w_data(r, gp, "x_m", H5T_NATIVE_DOUBLE, P, 0, buf, "m (from the middle slab's approach joint)");
            bad |= w_data(r, gp, "model_x_m", H5T_NATIVE_DOUBLE, P, 0, info.point_x_m, "m (pavement model x)");
            bad |= w_data(r, gp, "y_m", H5T_NATIVE_DOUBLE, P, 0, info.point_y_m, "m (from the lane's outer edge)");
            for (size_t k = 0; k < P; k++) ibuf[k] = info.point_region[k];
            bad |= w_data(r, gp, "region", H5T_NATIVE_INT64, P, 0, ibuf, "1 (1..5, 1 at the approach joint)");
            for (size_t k = 0; k < P; k++) ibuf[k] = info.point_node[k];
            bad |= w_data(r, gp, "node", H5T_NATIVE_INT64, P, 0, ibuf, "1 (model node index)");
            bad |= group_close(r, gp, "points");
        }
        hid_t gf = group_open_or_create(r, g, "fleet");
        bad |= gf < 0;
        if (gf >= 0) {
            bad |= write_stats_group(r, gf, d, -1, P, buf);
            bad |= group_close(r, gf, "fleet");
        }
        hid_t gv = group_open_or_create(r, g, "vehicles");
        bad |= gv < 0;
        for (int v = 0; gv >= 0 && v < s->nvehicles; v++) {
            hid_t gt = group_open_or_create(r, gv, s->vehicle[v].name);
            bad |= gt < 0;
            if (gt < 0) continue;
            bad |= a_num(r, gt, "share", s->vehicle[v].share);
            bad |= write_stats_group(r, gt, d, v, P, buf);
            bad |= group_close(r, gt, s->vehicle[v].name);
        }
        if (gv >= 0) bad |= group_close(r, gv, "vehicles");
        bad |= group_close(r, g, "damage");
    }
    bad |= pv_close(r, &pv, pav);
    pd_free(ctx, buf);
    pd_free(ctx, ibuf);
    if (bad) return pd_results_h5fail(r, pav ? "writing a pavement's damage summary (/pavements/NAME/damage)"
                                             : "writing the damage summary (/damage)"); /* the failing call: recorded by ck */
    return PD_OK;
}

/* ---------------------------------------------------------------- CSV files */

/* Stage <dir>/<stem>_<suffix>.csv in r's set (committed with it); for pavement k > 0 of a study with
 * several (s the pavement's view, pd_study_for_pavement): <dir>/<stem>_<pavement>_<suffix>.csv. */
static int csv_open(pd_results *r, const pd_study *s, const char *suffix, pd_outfile **of, FILE **fp)
{
    char suf[128];
    if (s && s->pavement_index > 0) snprintf(suf, sizeof suf, "_%s_%s.csv", s->pavement_name[0], suffix);
    else snprintf(suf, sizeof suf, "_%s.csv", suffix);
    return pd_results_stage_of(r, suf, fp, of);
}

/* Column label of type v (-1: "fleet"). */
static const char *label(const pd_study *s, int v) { return v < 0 ? "fleet" : s->vehicle[v].name; }

static int write_history(pd_results *r, const pd_study *s, const pd_fleet_damage *d, const pd_damage_info *info);

pd_status pd_results_damage_csv(pd_results *r, const pd_fleet_damage *d)
{
    if (!r || !d) return pd_error(d ? pd_fleet_damage_context(d) : NULL, PD_ERR_INVALID, "pd_results_damage_csv: NULL argument");
    pd_context *ctx = pd_results_context(r);
    const pd_study *s = pd_fleet_damage_study(d);
    pd_damage_info info;
    int rc = pd_damage_plan_info(pd_fleet_damage_plan(d), &info);
    if (rc) return rc;
    const int nv = s->nvehicles;
    const size_t P = info.n_points;
    pd_outfile *of;
    FILE *fp;

    /* <stem>_damage.csv: one row per vehicle type, then the fleet mix */
    rc = csv_open(r, s, "damage", &of, &fp);
    if (rc) return rc;
    fprintf(fp, "vehicle,count,excluded,damage_per_pass_mean,damage_per_pass_sd,damage_per_pass_se,damage_per_pass_q05,"
                "damage_per_pass_q50,damage_per_pass_q95,static_damage_per_pass,static_damage_per_pass_sd,"
                "static_damage_per_pass_se,dynamic_to_static,equivalency_factor,equivalency_factor_static,"
                "critical_point,critical_x_m,critical_y_m,critical_damage_per_pass");
    for (int k = 1; k <= NREG; k++) fprintf(fp, ",region%d_dynamic,region%d_static,region%d_dynamic_to_static", k, k, k);
    fputc('\n', fp);
    for (int v = 0; v <= nv && !rc; v++) {
        int type = v < nv ? v : -1;
        pd_fleet_damage_stats st;
        rc = pd_fleet_damage_stats_of(d, type, &st);
        if (rc) break;
        fprintf(fp, "%s,%ld,%ld,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%ld,%.6g,%.6g,%.10g",
                label(s, type), st.count, st.excluded, st.mean, st.sd, st.se, st.q05, st.q50, st.q95, st.static_mean,
                st.static_sd, st.static_se, st.dynamic_to_static, st.equivalency_factor, st.equivalency_factor_static,
                st.critical_point, st.critical_x_m, st.critical_y_m, st.critical_damage);
        for (int k = 0; k < NREG; k++)
            fprintf(fp, ",%.10g,%.10g,%.10g", st.region[k], st.region_static[k],
                    st.region_static[k] > 0.0 ? st.region[k] / st.region_static[k] : NAN);
        fputc('\n', fp);
    }
    if (rc) return rc; /* the caller aborts the whole set */
    rc = pd_outfile_close(of);
    if (rc) return rc;

    /* <stem>_damage_map.csv: per point, the mean damage per pass of the fleet and of every type */
    double *map = pd_malloc(ctx, (size_t)(nv + 1) * 2 * (P ? P : 1) * sizeof *map);
    if (!map) return PD_ERR_NOMEM;
    for (int v = 0; v <= nv && !rc; v++)
        for (int w = 0; w < 2 && !rc; w++)
            rc = pd_fleet_damage_map(d, v < nv ? v : -1, w, map + ((size_t)v * 2 + (size_t)w) * P);
    if (!rc) rc = csv_open(r, s, "damage_map", &of, &fp);
    if (!rc) {
        fprintf(fp, "point,x_m,y_m,model_x_m,region,fleet_dynamic,fleet_static");
        for (int v = 0; v < nv; v++) fprintf(fp, ",%s_dynamic,%s_static", s->vehicle[v].name, s->vehicle[v].name);
        fputc('\n', fp);
        for (size_t k = 0; k < P; k++) {
            fprintf(fp, "%zu,%.6g,%.6g,%.6g,%d,%.10g,%.10g", k, info.point_x_m[k] - info.slab_x0_m, info.point_y_m[k],
                    info.point_x_m[k], info.point_region[k], map[((size_t)nv * 2) * P + k],
                    map[((size_t)nv * 2 + 1) * P + k]);
            for (int v = 0; v < nv; v++)
                fprintf(fp, ",%.10g,%.10g", map[((size_t)v * 2) * P + k], map[((size_t)v * 2 + 1) * P + k]);
            fputc('\n', fp);
        }
        rc = pd_outfile_close(of);
    }
    pd_free(ctx, map);
    if (rc) return rc;

    /* <stem>_damage_regions.csv: mean region damage per pass, static and dynamic */
    pd_fleet_damage_stats st[PD_STUDY_MAX_VEHICLES + 1];
    for (int v = 0; v <= nv && !rc; v++) rc = pd_fleet_damage_stats_of(d, v < nv ? v : -1, &st[v]);
    if (!rc) rc = csv_open(r, s, "damage_regions", &of, &fp);
    if (rc) return rc;
    fprintf(fp, "region,x_from_m,x_to_m");
    for (int v = 0; v <= nv; v++)
        fprintf(fp, ",%s_dynamic,%s_static,%s_dynamic_to_static", label(s, v < nv ? v : -1), label(s, v < nv ? v : -1),
                label(s, v < nv ? v : -1));
    fputc('\n', fp);
    for (int k = 0; k < NREG; k++) {
        fprintf(fp, "%d,%.6g,%.6g", k + 1, k * info.slab_length_m / NREG, (k + 1) * info.slab_length_m / NREG);
        for (int v = 0; v <= nv; v++)
            fprintf(fp, ",%.10g,%.10g,%.10g", st[v].region[k], st[v].region_static[k],
                    st[v].region_static[k] > 0.0 ? st[v].region[k] / st[v].region_static[k] : NAN);
        fputc('\n', fp);
    }
    rc = pd_outfile_close(of);
    if (rc) return rc;

    /* <stem>_damage_ecdf.csv: F(x) of damage per pass at the upper edge of every histogram bin
     * that holds a history of some type (first row: x = 0, the share of zero damage) */
    rc = csv_open(r, s, "damage_ecdf", &of, &fp);
    if (rc) return rc;
    fprintf(fp, "damage_per_pass");
    for (int v = 0; v < nv; v++) fprintf(fp, ",%s_dynamic,%s_static", s->vehicle[v].name, s->vehicle[v].name);
    fprintf(fp, ",fleet_dynamic,fleet_static\n");
    double cum[PD_STUDY_MAX_VEHICLES][2] = { { 0 } }, w[PD_STUDY_MAX_VEHICLES];
    double wt = 0.0;
    for (int v = 0; v < nv; v++) {
        w[v] = st[v].count > 0 ? s->vehicle[v].share : 0.0;
        wt += w[v];
    }
    for (int b = 0; b < PD_FLEET_DAMAGE_BINS; b++) {
        int any = b == 0;
        for (int v = 0; v < nv; v++)
            for (int q = 0; q < 2; q++) {
                const long *h = pd_fleet_damage_hist(d, v, q);
                if (h && h[b]) {
                    any = 1;
                    cum[v][q] += (double)h[b];
                }
            }
        if (!any) continue;
        /* bin 0 holds exact zeros (x = 0); bin 1 everything below 1e-30; log bins: upper edge */
        fprintf(fp, "%.6g", b == 0 ? 0.0 : pd_fleet_damage_bin_edge(b + 1));
        double fl[2] = { 0.0, 0.0 };
        for (int v = 0; v < nv; v++)
            for (int q = 0; q < 2; q++) {
                double F = st[v].count > 0 ? cum[v][q] / (double)st[v].count : NAN;
                fprintf(fp, ",%.10g", F);
                if (w[v] > 0.0) fl[q] += w[v] / wt * F;
            }
        fprintf(fp, ",%.10g,%.10g\n", wt > 0 ? fl[0] : NAN, wt > 0 ? fl[1] : NAN);
    }
    rc = pd_outfile_close(of);
    if (rc) return rc;
    return write_history(r, s, d, &info);
}

/* <stem>_stress_history.csv and <stem>_stress_cycles.csv: the sample history of
 * pd_fleet_damage_sample_history on the surface with the larger peak, and its ASTM E1049-85
 * rainflow cycles, each placed at the position of the reversal that is its maximum. */
static int write_history(pd_results *r, const pd_study *s, const pd_fleet_damage *d, const pd_damage_info *info)
{
    pd_context *ctx = pd_results_context(r);
    pd_fleet_damage_history h;
    int rc = pd_fleet_damage_sample_history(d, &h);
    if (rc) return rc;
    size_t n = h.n;
    double mb = -HUGE_VAL, mt = -HUGE_VAL;
    for (size_t k = 0; k < n; k++) {
        mb = fmax(mb, h.bottom_pa[k]);
        mt = fmax(mt, h.top_pa[k]);
    }
    int top = mt > mb;
    const double *x = top ? h.top_pa : h.bottom_pa;
    double *work = pd_malloc(ctx, (n ? n : 1) * sizeof *work);
    pd_rainflow_cycle *cyc = pd_malloc(ctx, (n ? n : 1) * sizeof *cyc);
    size_t *rev = pd_malloc(ctx, (n ? n : 1) * sizeof *rev);
    size_t nc = 0, nr = 0;
    if (!work || !cyc || !rev) rc = PD_ERR_NOMEM;
    if (!rc && n) rc = pd_rainflow_count(x, n, work, cyc, &nc, NULL, NULL);
    /* reversal positions (ASTM E1049-85 3.2.9-3.2.10: ends and slope sign changes, plateaus once) */
    if (!rc && n) {
        rev[nr++] = 0;
        int dir0 = 0;
        for (size_t k = 1; k < n; k++) {
            int dk = x[k] > x[k - 1] ? 1 : x[k] < x[k - 1] ? -1 : 0;
            if (dk == 0) continue;
            if (dir0 != 0 && dk != dir0) rev[nr++] = k - 1;
            dir0 = dk;
        }
        if (rev[nr - 1] != n - 1) rev[nr++] = n - 1;
    }
    pd_outfile *of = NULL;
    FILE *fp = NULL;
    if (!rc) rc = csv_open(r, s, "stress_history", &of, &fp);
    if (!rc) {
        fprintf(fp, "# realization %u (%s), response point %ld (x = %.4f m, y = %.4f m), slab pass %ld, wander %.4f m, "
                    "damage per pass %.6g, surface %s; modulus of rupture %.6g Pa\n",
                h.index, n ? s->vehicle[h.type].name : "", h.point,
                n ? info->point_x_m[h.point] - info->slab_x0_m : NAN, n ? info->point_y_m[h.point] : NAN, h.pass,
                h.wander_m, h.damage_per_pass, top ? "top" : "bottom", info->rupture_pa);
        fprintf(fp, "steer_x_m,principal_bottom_pa,principal_top_pa,stress_pa,reversal\n");
        size_t ri = 0;
        for (size_t k = 0; k < n; k++) {
            int is_rev = ri < nr && rev[ri] == k;
            if (is_rev) ri++;
            fprintf(fp, "%.6g,%.8g,%.8g,%.8g,%d\n", h.position_m[k] - info->slab_x0_m, h.bottom_pa[k], h.top_pa[k], x[k],
                    is_rev);
        }
        rc = pd_outfile_close(of);
    }
    if (!rc) rc = csv_open(r, s, "stress_cycles", &of, &fp);
    if (!rc) {
        fprintf(fp, "steer_x_m,min_pa,max_pa,range_pa,mean_pa,count,stress_ratio,damage\n");
        for (size_t c = 0; c < nc; c++) {
            double mx = cyc[c].mean + 0.5 * cyc[c].range, mn = cyc[c].mean - 0.5 * cyc[c].range;
            double xc = NAN;
            for (size_t q = 0; q < nr; q++)
                if (x[rev[q]] == mx || fabs(x[rev[q]] - mx) <= 1e-9 * fabs(mx)) {
                    xc = h.position_m[rev[q]] - info->slab_x0_m;
                    break;
                }
            double sr = mx / info->rupture_pa;
            fprintf(fp, "%.6g,%.8g,%.8g,%.8g,%.8g,%g,%.6g,%.6g\n", xc, mn, mx, cyc[c].range, cyc[c].mean, cyc[c].count, sr,
                    pd_fatigue_damage(info->fatigue, sr, cyc[c].count));
        }
        rc = pd_outfile_close(of);
    }
    pd_free(ctx, work);
    pd_free(ctx, cyc);
    pd_free(ctx, rev);
    pd_fleet_damage_history_clear(d, &h);
    return rc;
}

/* ---------------------------------------------------------------- figures */

/* Tile half-sizes of the damage map: half the smallest spacing of the points in x and in y
 * (y: the x value when the points lie on lines farther apart than 3 spacings, the wheel paths). */
static void tile_size(const pd_damage_info *info, double *hx, double *hy)
{
    double gx = HUGE_VAL, gy = HUGE_VAL;
    for (size_t a = 0; a < info->n_points; a++)
        for (size_t b = a + 1; b < info->n_points && b < a + 64; b++) {
            double dx = fabs(info->point_x_m[b] - info->point_x_m[a]), dy = fabs(info->point_y_m[b] - info->point_y_m[a]);
            if (dx > 1e-9 && dx < gx) gx = dx;
            if (dy > 1e-9 && dy < gy) gy = dy;
        }
    if (!isfinite(gx)) gx = info->station_spacing_m;
    if (!isfinite(gy) || gy > 3.0 * gx) gy = gx;
    *hx = 0.5 * gx;
    *hy = 0.5 * gy;
}

pd_status pd_results_damage_figures(pd_results *r, const pd_fleet_damage *d, char *note, size_t len)
{
    if (!r || !d)
        return pd_error(d ? pd_fleet_damage_context(d) : NULL, PD_ERR_INVALID, "pd_results_damage_figures: NULL argument");
    pd_context *ctx = pd_results_context(r);
    const pd_study *s = pd_fleet_damage_study(d);
    const char *stem = pd_results_stem(r);
    if (note && len) note[0] = '\0';
    /* pavement k > 0 of a study with several: <stem>_<pavement>_damage_*.png from its own CSV files */
    char pfx[PD_STUDY_NAME_MAX + 2] = "";
    if (pv_name(s)) snprintf(pfx, sizeof pfx, "_%s", pv_name(s));
    char map_suf[96];
    snprintf(map_suf, sizeof map_suf, "%s_damage_map.csv", pfx);
    if (!pd_results_finished(r) || !pd_results_staged(r, map_suf))
        return pd_error(ctx, PD_ERR_INVALID, "pd_results_damage_figures: call pd_results_finish and pd_results_damage_csv first");
    pd_damage_info info;
    int rc = pd_damage_plan_info(pd_fleet_damage_plan(d), &info);
    if (rc) return rc;
    const int nv = s->nvehicles;
#define NFIG 4
    static const char *const NAMES[NFIG] = { "damage_map", "damage_regions", "damage_ecdf", "stress_history" };
    /* every string of the scripts, quoted (pd_gnuplot_quote): the final CSV and PNG names relative
     * to the output folder (the defaults of pd_data / pd_cycles / pd_output, which the run sets to
     * the temporaries), titles with names */
    char q_csv[NFIG][700], q_png[NFIG][700], q_name[PD_STUDY_MAX_VEHICLES + 1][200], q_study[300], q_cyc[700];
    char csv_suf[NFIG][96], gp_suf[NFIG][96], png_suf[NFIG][96], cyc_suf[96];
    char title[200];
    /* the titles name the pavement of a study with several (the first's stay as they were) */
    if (pfx[0]) snprintf(title, sizeof title, "%s, pavement %s", s->name, pv_name(s));
    else snprintf(title, sizeof title, "%s", s->name);
    snprintf(cyc_suf, sizeof cyc_suf, "%s_stress_cycles.csv", pfx);
    int bad = pd_gnuplot_quote(title, q_study, sizeof q_study);
    for (int v = 0; v <= nv; v++)
        bad |= pd_gnuplot_quote(v < nv ? s->vehicle[v].name : "fleet", q_name[v], sizeof q_name[v]);
    {
        char cyc[600];
        snprintf(cyc, sizeof cyc, "%s%s", stem, cyc_suf);
        bad |= pd_gnuplot_quote(cyc, q_cyc, sizeof q_cyc);
    }
    for (int f = 0; f < NFIG; f++) {
        char csv[600], png[600];
        snprintf(csv_suf[f], sizeof csv_suf[f], "%s_%s.csv", pfx, NAMES[f]);
        snprintf(gp_suf[f], sizeof gp_suf[f], "%s_%s.gp", pfx, NAMES[f]);
        snprintf(png_suf[f], sizeof png_suf[f], "%s_%s.png", pfx, NAMES[f]);
        snprintf(csv, sizeof csv, "%s%s", stem, csv_suf[f]);
        snprintf(png, sizeof png, "%s%s", stem, png_suf[f]);
        bad |= pd_gnuplot_quote(csv, q_csv[f], sizeof q_csv[f]);
        bad |= pd_gnuplot_quote(png, q_png[f], sizeof q_png[f]);
    }
    if (bad) {
        if (note && len)
            snprintf(note, len, "damage figures skipped: the stem or a name holds a control character (cannot be quoted for gnuplot)");
        return PD_OK;
    }
    double hx, hy;
    tile_size(&info, &hx, &hy);
    /* data ranges the scripts need to know about: gnuplot fails on a log axis without valid points */
    double fleet_max = 0.0, ecdf_hi = 0.0;
    int hist_type = -1;
    unsigned hist_index = 0;
    {
        pd_fleet_damage_history h;
        rc = pd_fleet_damage_sample_history(d, &h);
        if (rc) return rc;
        if (h.n) {
            hist_type = h.type;
            hist_index = h.index;
        }
        pd_fleet_damage_history_clear(d, &h);
    }
    int panel_pos[PD_STUDY_MAX_VEHICLES + 1];
    {
        double *m = pd_malloc(ctx, (info.n_points ? info.n_points : 1) * sizeof *m);
        if (!m) return PD_ERR_NOMEM;
        rc = pd_fleet_damage_map(d, -1, 0, m);
        for (size_t k = 0; !rc && k < info.n_points; k++)
            if (m[k] > fleet_max) fleet_max = m[k];
        pd_free(ctx, m);
        if (rc) return rc;
        for (int v = 0; v <= nv && !rc; v++) {
            pd_fleet_damage_stats st;
            rc = pd_fleet_damage_stats_of(d, v < nv ? v : -1, &st);
            panel_pos[v] = 0;
            for (int k = 0; k < NREG; k++) panel_pos[v] |= st.region[k] > 0.0 || st.region_static[k] > 0.0;
        }
        if (rc) return rc;
        for (int v = 0; v < nv; v++)
            for (int q = 0; q < 2; q++) {
                const long *h = pd_fleet_damage_hist(d, v, q);
                for (int b = 1; h && b < PD_FLEET_DAMAGE_BINS; b++)
                    if (h[b]) ecdf_hi = 1.0;
            }
    }
    for (int f = 0; f < NFIG; f++) {
        pd_outfile *of;
        FILE *fp;
        rc = pd_results_stage_of(r, gp_suf[f], &fp, &of);
        if (rc) return rc;
        fprintf(fp, "# generated by pavedyn %s: %s of study %s\n", pd_version(), NAMES[f], q_study);
        fprintf(fp, "# Re-run in this folder: gnuplot %s%s (reads %s%s, writes %s%s).\n", stem, gp_suf[f], stem,
                csv_suf[f], stem, png_suf[f]);
        fprintf(fp, "if (!exists(\"pd_data\")) pd_data = %s\n", q_csv[f]);
        if (f == 3) fprintf(fp, "if (!exists(\"pd_cycles\")) pd_cycles = %s\n", q_cyc);
        fprintf(fp, "if (!exists(\"pd_output\")) pd_output = %s\n", q_png[f]);
        fprintf(fp, "set terminal pngcairo size %s noenhanced\nset output pd_output\n",
                f == 0 ? "1400,500" : f == 1 ? "1500,600" : f == 2 ? "1000,700" : "1200,600");
        fprintf(fp, "set datafile separator ','\nset grid\nset datafile missing 'nan'\nset datafile columnheaders\n");
        if (f == 0) {
            /* heat map: one tile per response point, colour = log10 of the fleet's mean dynamic damage */
            fprintf(fp, "set title sprintf('Mean dynamic damage per pass over the middle slab, fleet mix of study %%s "
                        "(log10; grey: no damage)', %s)\n", q_study);
            fprintf(fp, "set xlabel 'x from the approach joint (m), traffic ->'\nset ylabel 'y from the lane edge (m)'\n");
            fprintf(fp, "set xrange [%.6g:%.6g]\nset yrange [%.6g:%.6g]\nset size ratio -1\n", -hx, info.slab_length_m + hx,
                    0.0, s->damage.pavement.strip[0].width_m);
            fprintf(fp, "set cblabel 'log10 damage per pass'\nset palette rgbformulae 22,13,10\nset key off\n");
            if (!(fleet_max > 0.0)) /* nothing to colour: fixed range, a note (gnuplot needs a valid range) */
                fprintf(fp, "set cbrange [-12:-11]\nset label 1 'no damage in this sample' at graph 0.5, graph 0.5 center front\n");
            for (int k = 1; k < NREG; k++)
                fprintf(fp, "set arrow from %.6g, graph 0 to %.6g, graph 1 nohead dt 2 lw 1.5 lc rgb 'black' front\n",
                        k * info.slab_length_m / NREG, k * info.slab_length_m / NREG);
            fprintf(fp, "plot %s using 2:3:(%.6g):(%.6g) with boxxyerror fs solid 1.0 lc rgb '#c0c0c0', \\\n"
                        "     %s using 2:($6 > 0 ? $3 : 1/0):(%.6g):(%.6g):($6 > 0 ? log10($6) : 0) with boxxyerror fs solid 1.0 lc palette\n",
                    "pd_data", hx, hy, "pd_data", hx, hy);
        } else if (f == 1) {
            /* one panel per vehicle type and the fleet: region damage, static vs dynamic (log scale) */
            fprintf(fp, "set multiplot layout 1,%d title sprintf('Mean damage per pass by region (thesis Fig. 5.62b: 1 at "
                        "the approach joint, 5 at the leave joint), study %%s', %s)\n", nv + 1, q_study);
            fprintf(fp, "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
                        "set logscale y\nset xlabel 'region'\nset ylabel 'damage per pass'\nset key top left\n");
            fprintf(fp, "set xrange [-0.5:%d.5]\n", NREG - 1);
            for (int v = 0; v <= nv; v++) {
                int col = 4 + 3 * v;
                /* a panel without positive values has no log range: fixed range and a note */
                if (panel_pos[v]) fprintf(fp, "unset label 1\nset yrange [*:*]\n");
                else fprintf(fp, "set yrange [1e-12:1e-11]\nset label 1 'no damage' at graph 0.5, graph 0.5 center\n");
                fprintf(fp, "set title %s\nplot %s using %d:xtic(1) title 'static', '' using %d title 'dynamic'\n",
                        q_name[v], "pd_data", col + 1, col);
            }
            fprintf(fp, "unset multiplot\n");
        } else if (f == 3) {
            /* the sample history with its reversals and rainflow cycles (bars from min to max at the
             * cycle's maximum; full cycles solid, half cycles dashed) */
            char q_veh[200] = "''";
            if (hist_type >= 0 && pd_gnuplot_quote(s->vehicle[hist_type].name, q_veh, sizeof q_veh)) snprintf(q_veh, sizeof q_veh, "''");
            fprintf(fp, "set title sprintf('Stress history of realization %u (%%s) at its critical point, with its "
                        "ASTM E1049 rainflow cycles (study %%s)', %s, %s)\n", hist_index, q_veh, q_study);
            fprintf(fp, "set xlabel 'steer axle from the middle slab approach joint (m)'\nset ylabel 'major principal stress (MPa)'\n"
                        "set key outside right top\n");
            if (info.fatigue->endurance_limit > 0.0)
                fprintf(fp, "set arrow from graph 0, first %.6g to graph 1, first %.6g nohead dt 3 lc rgb 'red'\n"
                            "set label 2 'endurance limit SR = %.3g' at graph 0.02, first %.6g offset 0,0.6 tc rgb 'red'\n",
                        info.fatigue->endurance_limit * info.rupture_pa * 1e-6,
                        info.fatigue->endurance_limit * info.rupture_pa * 1e-6, info.fatigue->endurance_limit,
                        info.fatigue->endurance_limit * info.rupture_pa * 1e-6);
            fprintf(fp, "plot %s using 1:($2*1e-6) with lines lw 1 lc rgb '#8080ff' title 'bottom', \\\n"
                        "     %s using 1:($3*1e-6) with lines lw 1 lc rgb '#ff9060' title 'top', \\\n"
                        "     %s using 1:($4*1e-6) with lines lw 2 lc rgb 'black' title 'counted surface', \\\n"
                        "     %s using 1:($5 > 0 ? $4*1e-6 : 1/0) with points pt 7 ps 0.8 lc rgb 'black' title 'reversals', \\\n"
                        "     %s using 1:($6 == 1 ? ($2+$3)*0.5e-6 : 1/0):($2*1e-6):($3*1e-6) with yerrorbars lw 3 lc rgb 'dark-green' pt 0 title 'full cycles', \\\n"
                        "     %s using 1:($6 < 1 ? ($2+$3)*0.5e-6 : 1/0):($2*1e-6):($3*1e-6) with yerrorbars lw 2 dt 2 lc rgb 'magenta' pt 0 title 'half cycles'\n",
                    "pd_data", "pd_data", "pd_data", "pd_data", "pd_cycles", "pd_cycles");
        } else {
            fprintf(fp, "set title sprintf('Distribution of damage per pass (ECDF; at x = 0 the share of passes without "
                        "damage), study %%s', %s)\n", q_study);
            fprintf(fp, "set logscale x\nset format x '1e%%L'\nset xlabel 'damage per pass (Miner)'\n"
                        "set ylabel 'cumulative probability'\nset yrange [0:1]\nset key bottom right\n");
            if (!(ecdf_hi > 0.0))
                fprintf(fp, "set xrange [1e-12:1]\nset label 1 'no damage in this sample' at graph 0.5, graph 0.5 center\n");
            fprintf(fp, "plot ");
            for (int v = 0; v <= nv; v++) {
                int col = 2 + 2 * v;
                fprintf(fp, "%s%s using 1:%d with steps lw %d title %s", v ? ", \\\n     " : "", "pd_data", col,
                        v < nv ? 2 : 3, q_name[v]);
            }
            fprintf(fp, ", \\\n     %s using 1:%d with steps lw 2 dt 2 lc rgb 'black' title 'fleet, static loads'\n",
                    "pd_data", 3 + 2 * nv);
        }
        fprintf(fp, "set output\n");
        rc = pd_outfile_close(of);
        if (rc) return rc;
        /* the figure job: gnuplot in the output folder on the staged temporaries, run by the
         * application (pd_results_figure_get) */
        static const char *const VARS[2] = { "pd_data", "pd_cycles" };
        pd_outfile *data[2] = { pd_results_staged(r, csv_suf[f]), pd_results_staged(r, cyc_suf) };
        if (!data[0] || !data[1])
            return pd_error(ctx, PD_ERR_INVALID, "pd_results_damage_figures: %s%s not staged", stem, csv_suf[f]);
        rc = pd_results_figure_add(r, of, png_suf[f], f == 3 ? 2 : 1, VARS, data, note, len);
        if (rc) return rc;
    }
    return PD_OK;
}
