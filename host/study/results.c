/* pavedyn — fleet study results: HDF5 file, CSV summaries, gnuplot figure scripts (batch module).
 *
 * Layout (docs/batch.md "Results file"): root attributes describe the run;
 * the group /realizations holds chunked, extendible datasets with one row per
 * realization appended batch by batch; /stations/x_m the station positions;
 * /summary/VEHICLE the fleet statistics; /diverged the flagged realizations.
 *
 * Every output of a run is staged as a temporary (pd_outfile) and the whole set
 * is renamed into place only when every file was written, flushed, synced and
 * closed without error (pd_outfile_commit_set): a failed or interrupted run
 * leaves the previous run's files as they were. The run holds <stem>.lock
 * (pd_outlock) from create to commit/abort. Pattern for a new output: write it
 * in pd_results_finish (HDF5: every call through h5ck, closes included; CSV:
 * stage() then pd_outfile_close()) or from outside with pd_results_stage, and add
 * its suffix to OUT_SUFFIX. HDF5's automatic error printing is turned off (the
 * library never prints); its failures become PD_ERR_HDF5 messages with the
 * system error HDF5 met (pd_h5_errno).
 *
 * Figures: the library writes the gnuplot scripts and stages the PNG temporaries as
 * figure jobs (pd_results_figure_get: script, PNG, data files, the gnuplot command
 * line); it never spawns a process (docs/architecture.md). The application renders
 * each job (the CLI runs gnuplot, host/cli/figures.c) and reports it with
 * pd_results_figure_done, which checks that the PNG is complete before it joins the
 * set; commit refuses a set with a figure job not reported.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <hdf5.h>

#include "pavedyn/io.h"
#include "pavedyn/study.h"
#include "pavedyn/version.h"
#include "pd_internal.h"
#include "study_internal.h"

enum { D_INDEX, D_VEHICLE, D_DIVERGED, D_DIVSTEP, D_PARAMS, D_DLC, D_PEAK, D_MEAN, D_STATIC, D_AGG, D_FORCES, D_COUNT };

/* Every file of one run: staged as temporaries, committed together. */
enum { F_H5, F_SUMMARY, F_AGGREGATE, F_DLC, F_GP_AGG, F_GP_DLC, F_EXTRA0 };
/* extra slots: the 2 PNG figures (pd_results_figure_add), _summary.json (CLI) + the damage
 * stage's 6 CSV files, 4 scripts and 4 PNG figures (results_damage.c) = 17, + the convergence
 * trace's _convergence.csv, .gp and .png (results_stats.c) = 20; one spare */
/* 21 for one pavement's outputs, 14 more (6 CSV files, 4 scripts, 4 PNG figures) for each other
 * pavement of a study with several */
#define R_MAXFILES (F_EXTRA0 + 21 + 14 * (PD_STUDY_MAX_PAVEMENTS - 1))
/* figure jobs: aggregate, DLC, the damage stage's 4, the convergence trace; one spare; 4 more for
 * each other pavement */
#define R_MAXFIG (8 + 4 * (PD_STUDY_MAX_PAVEMENTS - 1))

/* One staged figure: its script (closed), its PNG temporary (written by the application),
 * the data temporaries the script reads, the gnuplot command line. */
typedef struct {
    pd_outfile *gp, *png, *data[PD_RESULTS_FIGURE_MAX_DATA];
    const char *var[PD_RESULTS_FIGURE_MAX_DATA];
    size_t ndata;
    char *cmd;
    int state; /* 0: staged, not yet reported; 1: made; 2: not made (PNG dropped) */
} r_figure;

/* Output names (after the stem) of a run, for the stale-temporary cleaning: every
 * file pd_results writes or stages. A new output adds its suffix here. */
static const char *const OUT_SUFFIX[] = { ".h5",          "_summary.csv", "_aggregate.csv", "_dlc.csv",
                                          "_aggregate.gp", "_dlc.gp",     "_aggregate.png", "_dlc.png",
                                          "_summary.json",
                                          /* the damage stage (results_damage.c) */
                                          "_damage.csv", "_damage_map.csv", "_damage_regions.csv", "_damage_ecdf.csv",
                                          "_stress_history.csv", "_stress_cycles.csv", "_damage_map.gp",
                                          "_damage_regions.gp", "_damage_ecdf.gp", "_stress_history.gp",
                                          "_damage_map.png", "_damage_regions.png", "_damage_ecdf.png",
                                          "_stress_history.png",
                                          /* statistics (results_stats.c) */
                                          "_convergence.csv", "_convergence.gp", "_convergence.png" };
#define N_OUT_SUFFIX (sizeof OUT_SUFFIX / sizeof OUT_SUFFIX[0])

/* Every output name (after the stem) of a run of study s: OUT_SUFFIX, then for each pavement k > 0
 * of a study with several the damage stage's names as _<pavement><suffix> (results_damage.c names
 * them so); their number, at most R_ALL_SUFFIX. */
#define R_ALL_SUFFIX (N_OUT_SUFFIX * PD_STUDY_MAX_PAVEMENTS)
typedef char r_suffix[PD_STUDY_NAME_MAX + 40];
static size_t all_suffixes(const pd_study *s, r_suffix *out)
{
    size_t n = 0;
    for (size_t k = 0; k < N_OUT_SUFFIX; k++) snprintf(out[n++], sizeof out[0], "%s", OUT_SUFFIX[k]);
    for (int p = 1; s && p < s->npavements && p < PD_STUDY_MAX_PAVEMENTS; p++)
        for (size_t k = 0; k < N_OUT_SUFFIX; k++)
            if (strncmp(OUT_SUFFIX[k], "_damage", 7) == 0 || strncmp(OUT_SUFFIX[k], "_stress_", 8) == 0)
                snprintf(out[n++], sizeof out[0], "_%s%s", s->pavement_name[p], OUT_SUFFIX[k]);
    return n;
}

struct pd_results {
    pd_context *ctx;
    const pd_study *s;
    pd_outlock *lock;
    pd_outfile *of[R_MAXFILES]; /* staged outputs, NULL where not (yet) written */
    char *dir, *stem;
    hid_t file;
    hid_t dset[D_COUNT];
    hsize_t rows;
    int nst, nforce; /* stations per slab; stations over the analysed slabs */
    int save_forces;
    int finished;    /* pd_results_finish done: HDF5 closed, CSVs staged */
    size_t stale_removed, stale_kept;
    /* first failed HDF5 call (h5ck): what it was and the system errno HDF5 recorded */
    int h5bad, h5errno;
    char h5what[200]; /* a copy: callers may name the object in a buffer of their own */
    r_figure fig[R_MAXFIG];
    size_t nfig;
    double *buf;     /* staging for one batch */
    float *fbuf;
    size_t cap;
};

/* Checked HDF5 call: `failed` is the call's own test (id < 0, herr_t < 0). The
 * first failure is kept with the errno of the system call behind it, read from
 * HDF5's error stack at once (the next API call clears the stack). Returns
 * -1 on failure, 0 otherwise, for `bad |= h5ck(...)`. */
static int h5ck(pd_results *r, int failed, const char *what)
{
    if (failed && !r->h5bad) {
        r->h5bad = 1;
        snprintf(r->h5what, sizeof r->h5what, "%s", what);
        r->h5errno = pd_h5_errno();
    }
    return failed ? -1 : 0;
}

/* The recorded HDF5 failure as a PD_ERR_HDF5 message naming the file. */
static int h5fail(pd_results *r, const char *stage)
{
    const char *path = r->of[F_H5] ? pd_outfile_path(r->of[F_H5]) : r->stem;
    if (r->h5errno)
        return pd_error(r->ctx, PD_ERR_HDF5, "%s: %s: HDF5 %s failed: %s", path, stage, r->h5what[0] ? r->h5what : "call",
                        strerror(r->h5errno));
    return pd_error(r->ctx, PD_ERR_HDF5, "%s: %s: HDF5 %s failed", path, stage, r->h5what[0] ? r->h5what : "call");
}

static int attr_str(pd_results *r, hid_t obj, const char *name, const char *val)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (h5ck(r, t < 0, "string type")) return -1;
    int bad = h5ck(r, H5Tset_size(t, strlen(val) + 1) < 0, "string type");
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    bad |= h5ck(r, a < 0, "attribute creation");
    if (a >= 0) {
        bad |= h5ck(r, H5Awrite(a, t, val) < 0, "attribute write");
        bad |= h5ck(r, H5Aclose(a) < 0, "attribute close");
    }
    if (sp >= 0) H5Sclose(sp); /* dataspaces and types hold no file data */
    H5Tclose(t);
    return bad;
}

static int attr_num(pd_results *r, hid_t obj, const char *name, double v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int bad = h5ck(r, a < 0, "attribute creation");
    if (a >= 0) {
        bad |= h5ck(r, H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0, "attribute write");
        bad |= h5ck(r, H5Aclose(a) < 0, "attribute close");
    }
    if (sp >= 0) H5Sclose(sp);
    return bad;
}

/* extendible dataset [0 x d1 x d2] chunked by `chunk` rows; 0 on failure (recorded) */
static hid_t make_rows(pd_results *r, hid_t g, const char *name, hid_t type, int rank, hsize_t d1, hsize_t d2,
                       hsize_t chunk, const char *unit)
{
    hsize_t dims[3] = { 0, d1, d2 }, maxd[3] = { H5S_UNLIMITED, d1, d2 }, ch[3] = { chunk, d1, d2 };
    hid_t sp = H5Screate_simple(rank, dims, maxd);
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    int bad = h5ck(r, sp < 0 || pl < 0, "dataspace creation");
    if (!bad) bad |= h5ck(r, H5Pset_chunk(pl, rank, ch) < 0, "chunk setting");
    if (!bad && type != H5T_NATIVE_FLOAT) bad |= h5ck(r, H5Pset_deflate(pl, 1) < 0, "deflate setting");
    hid_t d = bad ? -1 : H5Dcreate2(g, name, type, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    h5ck(r, d < 0, "dataset creation");
    if (pl >= 0) H5Pclose(pl);
    if (sp >= 0) H5Sclose(sp);
    if (d < 0) return 0;
    if (unit && attr_str(r, d, "unit", unit)) {
        H5Dclose(d); /* already failed: the run is aborted */
        return 0;
    }
    return d;
}

static int append(pd_results *r, hid_t d, hid_t type, int rank, hsize_t row0, hsize_t n, hsize_t d1, hsize_t d2,
                  const void *data)
{
    hsize_t ext[3] = { row0 + n, d1, d2 }, start[3] = { row0, 0, 0 }, cnt[3] = { n, d1, d2 };
    if (h5ck(r, H5Dset_extent(d, ext) < 0, "dataset extension")) return -1;
    hid_t fs = H5Dget_space(d);
    hid_t ms = H5Screate_simple(rank, cnt, NULL);
    int bad = h5ck(r, fs < 0 || ms < 0, "dataspace");
    if (!bad) bad = h5ck(r, H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) < 0, "selection");
    if (!bad) bad = h5ck(r, H5Dwrite(d, type, ms, fs, H5P_DEFAULT, data) < 0, "dataset write");
    if (ms >= 0) H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    return bad;
}

static int write_vec(pd_results *r, hid_t g, const char *name, const double *v, hsize_t n, const char *unit)
{
    hid_t sp = H5Screate_simple(1, &n, NULL);
    hid_t d = sp < 0 ? -1 : H5Dcreate2(g, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int bad = h5ck(r, d < 0, "dataset creation");
    if (d >= 0) {
        bad |= h5ck(r, H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0, "dataset write");
        if (unit) bad |= attr_str(r, d, "unit", unit);
        bad |= h5ck(r, H5Dclose(d) < 0, "dataset close");
    }
    if (sp >= 0) H5Sclose(sp);
    return bad;
}

/* Release the disk blocks of the HDF5 temporary (it is being discarded). */
static void discard_h5_data(pd_results *r)
{
    if (r->of[F_H5]) (void)truncate(pd_outfile_tmp_path(r->of[F_H5]), 0); /* best effort: the file is removed anyway */
}

/* Close every dataset and the file, checking each: a close flushes cached data,
 * so on a full disk this is where writes fail. Returns 0 or -1 (recorded).
 * HDF5 1.10 must never see H5Fclose fail: the handle then survives half torn
 * down, and touching it again (a retry, or the library's own cleanup at exit)
 * crashes. So once anything failed, or when the file is discarded anyway
 * (`discard`), the temporary is truncated first: its blocks are freed and the
 * flush inside H5Fclose finds room on a full disk. */
static int close_all(pd_results *r, int discard)
{
    int bad = 0;
    if (discard) discard_h5_data(r);
    for (int k = 0; k < D_COUNT; k++)
        if (r->dset[k] > 0) bad |= h5ck(r, H5Dclose(r->dset[k]) < 0, "dataset close");
    for (int k = 0; k < D_COUNT; k++) r->dset[k] = 0;
    if (r->file > 0) {
        if (!bad && !discard) bad |= h5ck(r, H5Fflush(r->file, H5F_SCOPE_LOCAL) < 0, "file flush");
        if (bad || r->h5bad || discard) {
            /* Measured with HDF5 1.10.8 on a full tmpfs: after a failed flush, H5Fclose
             * still fails (and the process crashes at exit) unless the blocks are freed
             * AND a flush is tried again first; that flush may report failure itself,
             * the close then succeeds. A few tries; their results do not matter. */
            discard_h5_data(r);
            for (int k = 0; k < 3 && H5Fflush(r->file, H5F_SCOPE_LOCAL) < 0; k++) discard_h5_data(r);
        }
        bad |= h5ck(r, H5Fclose(r->file) < 0, "file close");
    }
    r->file = 0;
    return bad;
}

static void results_free(pd_results *r)
{
    pd_context *ctx = r->ctx;
    pd_outlock_release(r->lock);
    for (size_t k = 0; k < r->nfig; k++) pd_free(ctx, r->fig[k].cmd);
    pd_free(ctx, r->dir);
    pd_free(ctx, r->stem);
    pd_free(ctx, r->buf);
    pd_free(ctx, r->fbuf);
    pd_free(ctx, r);
}

void pd_results_abort(pd_results *r)
{
    if (!r) return;
    close_all(r, 1);
    for (int k = 0; k < R_MAXFILES; k++) pd_outfile_abort(r->of[k]);
    results_free(r);
}

/* <dir>/<stem><suffix> */
static char *out_path(pd_results *r, const char *suffix)
{
    size_t n = strlen(r->dir) + strlen(r->stem) + strlen(suffix) + 2;
    char *p = pd_malloc(r->ctx, n);
    if (p) snprintf(p, n, "%s/%s%s", r->dir, r->stem, suffix);
    return p;
}

/* Stage <dir>/<stem><suffix> in slot k (fp NULL: written by name). */
static int stage(pd_results *r, int k, const char *suffix, FILE **fp)
{
    char *p = out_path(r, suffix);
    if (!p) return PD_ERR_NOMEM;
    int rc = pd_outfile_open(r->ctx, p, &r->of[k], fp);
    pd_free(r->ctx, p);
    return rc;
}

pd_status pd_results_create(pd_context *ctx, const pd_study *s, const char *dir, const char *stem, const pd_results_info *info,
                            pd_results **out)
{
    if (!ctx || !s || !dir || !stem || !out) return pd_error(ctx, PD_ERR_INVALID, "pd_results_create: NULL argument");
    *out = NULL;
    if (!*stem || strchr(stem, '/'))
        return pd_error(ctx, PD_ERR_INVALID, "output stem '%s': needs a file name without '/'", stem);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    pd_results *r = pd_calloc(ctx, 1, sizeof *r);
    if (!r) return PD_ERR_NOMEM;
    r->ctx = ctx;
    r->s = s;
    r->dir = pd_strdup(ctx, dir);
    r->stem = pd_strdup(ctx, stem);
    if (!r->dir || !r->stem) {
        results_free(r);
        return PD_ERR_NOMEM;
    }
    r->nst = pd_study_stations_per_slab(s);
    r->nforce = r->nst * s->slabs_analysed;
    r->save_forces = info && info->save_forces;
    /* one writer per output stem: the lock first, then the leftovers of killed runs */
    char *lp = out_path(r, ".lock");
    int rc = lp ? pd_outlock_acquire(ctx, lp, &r->lock) : PD_ERR_NOMEM;
    pd_free(ctx, lp);
    if (rc) {
        results_free(r);
        return rc;
    }
    {
        const char *names[R_ALL_SUFFIX];
        char *buf[R_ALL_SUFFIX] = { NULL };
        r_suffix suf[R_ALL_SUFFIX];
        size_t ns = all_suffixes(s, suf), nn = 0;
        for (size_t k = 0; k < ns; k++) {
            size_t len = strlen(stem) + strlen(suf[k]) + 1;
            buf[k] = pd_malloc(ctx, len);
            if (!buf[k]) break;
            snprintf(buf[k], len, "%s%s", stem, suf[k]);
            names[nn++] = buf[k];
        }
        rc = nn == ns ? pd_outfile_clean_stale(ctx, dir, names, nn, &r->stale_removed, &r->stale_kept) : PD_ERR_NOMEM;
        for (size_t k = 0; k < ns; k++) pd_free(ctx, buf[k]);
        if (rc) {
            results_free(r);
            return rc;
        }
    }
    rc = stage(r, F_H5, ".h5", NULL);
    if (rc) {
        results_free(r);
        return rc;
    }
    r->file = H5Fcreate(pd_outfile_tmp_path(r->of[F_H5]), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (h5ck(r, r->file < 0, "file creation")) {
        r->file = 0;
        rc = h5fail(r, "creating the results file");
        pd_results_abort(r);
        return rc;
    }
    int bad = 0;
    bad |= attr_str(r, r->file, "pavedyn_version", pd_version());
    bad |= attr_str(r, r->file, "study_name", s->name);
    bad |= attr_num(r, r->file, "seed", (double)s->seed);
    bad |= attr_num(r, r->file, "realizations", (double)s->realizations);
    bad |= attr_num(r, r->file, "slab_length_m", s->slab_length_m);
    bad |= attr_num(r, r->file, "station_spacing_m", s->station_spacing_m);
    bad |= attr_num(r, r->file, "slabs", s->slabs);
    bad |= attr_num(r, r->file, "slabs_analysed", s->slabs_analysed);
    bad |= attr_str(r, r->file, "backend", info && info->backend ? info->backend : "");
    bad |= attr_str(r, r->file, "device", info && info->device ? info->device : "");
    hid_t g = H5Gcreate2(r->file, "realizations", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (h5ck(r, g < 0, "group creation")) {
        rc = h5fail(r, "creating the results file");
        pd_results_abort(r);
        return rc;
    }
    hsize_t ch = (hsize_t)(s->batch_size < 4096 ? s->batch_size : 4096);
    r->dset[D_INDEX] = make_rows(r, g, "index", H5T_NATIVE_UINT32, 1, 0, 0, ch, "1");
    r->dset[D_VEHICLE] = make_rows(r, g, "vehicle", H5T_NATIVE_INT32, 1, 0, 0, ch, "1");
    r->dset[D_DIVERGED] = make_rows(r, g, "diverged", H5T_NATIVE_INT8, 1, 0, 0, ch, "1");
    r->dset[D_DIVSTEP] = make_rows(r, g, "diverged_step", H5T_NATIVE_INT64, 1, 0, 0, ch, "1");
    r->dset[D_PARAMS] = make_rows(r, g, "parameters", H5T_NATIVE_DOUBLE, 2, PD_PARAM_COUNT, 0, ch, "SI, see columns");
    r->dset[D_DLC] = make_rows(r, g, "dlc", H5T_NATIVE_DOUBLE, 2, PD_MAX_AXLES, 0, ch, "1");
    r->dset[D_PEAK] = make_rows(r, g, "peak_force_n", H5T_NATIVE_DOUBLE, 2, PD_MAX_AXLES, 0, ch, "N");
    r->dset[D_MEAN] = make_rows(r, g, "mean_force_n", H5T_NATIVE_DOUBLE, 2, PD_MAX_AXLES, 0, ch, "N");
    r->dset[D_STATIC] = make_rows(r, g, "static_force_n", H5T_NATIVE_DOUBLE, 2, PD_MAX_AXLES, 0, ch, "N");
    r->dset[D_AGG] =
        make_rows(r, g, "aggregate", H5T_NATIVE_DOUBLE, 2, (hsize_t)r->nst, 0, ch, "1 (x static vehicle load)");
    if (r->save_forces)
        r->dset[D_FORCES] = make_rows(r, g, "forces_n", H5T_NATIVE_FLOAT, 3, PD_MAX_AXLES, (hsize_t)r->nforce,
                                      ch < 64 ? ch : 64, "N");
    for (int k = 0; k < D_COUNT; k++)
        if (r->dset[k] == 0 && (k != D_FORCES || r->save_forces)) bad = 1;
    if (r->dset[D_PARAMS] > 0) {
        char cols[1024] = "";
        for (int p = 0; p < PD_PARAM_COUNT; p++) {
            size_t u = strlen(cols);
            snprintf(cols + u, sizeof cols - u, "%s%s[%s]", p ? "," : "", pd_study_param_name((pd_study_param)p),
                     pd_study_param_unit((pd_study_param)p));
        }
        bad |= attr_str(r, r->dset[D_PARAMS], "columns", cols);
    }
    bad |= h5ck(r, H5Gclose(g) < 0, "group close");
    hid_t gs = H5Gcreate2(r->file, "stations", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= h5ck(r, gs < 0, "group creation");
    double *x = pd_malloc(ctx, (size_t)r->nst * sizeof *x);
    if (!x) bad = 2;
    else if (gs >= 0) {
        for (int j = 0; j < r->nst; j++) x[j] = j * pd_study_station_spacing(s);
        bad |= write_vec(r, gs, "x_m", x, (hsize_t)r->nst, "m");
    }
    pd_free(ctx, x);
    if (gs >= 0) bad |= h5ck(r, H5Gclose(gs) < 0, "group close");
    if (bad) {
        rc = bad == 2 ? PD_ERR_NOMEM : h5fail(r, "creating the results file");
        pd_results_abort(r);
        return rc;
    }
    *out = r;
    return PD_OK;
}

void pd_results_stale(const pd_results *r, size_t *removed, size_t *kept)
{
    if (removed) *removed = r ? r->stale_removed : 0;
    if (kept) *kept = r ? r->stale_kept : 0;
}

pd_status pd_results_append(pd_results *r, const pd_realization_result *res, const pd_realization *par, size_t n)
{
    if (!r || (n && (!res || !par))) return PD_ERR_INVALID;
    if (r->finished) return pd_error(r->ctx, PD_ERR_INVALID, "pd_results_append after pd_results_finish");
    if (n == 0) return PD_OK;
    size_t need = n * (size_t)(PD_PARAM_COUNT > r->nst ? (PD_PARAM_COUNT > PD_MAX_AXLES ? PD_PARAM_COUNT : PD_MAX_AXLES)
                                                       : (r->nst > PD_MAX_AXLES ? r->nst : PD_MAX_AXLES));
    if (need > r->cap) {
        double *nb = pd_realloc(r->ctx, r->buf, need * sizeof *nb);
        if (!nb) return PD_ERR_NOMEM;
        r->buf = nb;
        if (r->save_forces) {
            float *fb = pd_realloc(r->ctx, r->fbuf, n * PD_MAX_AXLES * (size_t)r->nforce * sizeof *fb);
            if (!fb) return PD_ERR_NOMEM;
            r->fbuf = fb;
        }
        r->cap = need;
    }
    hsize_t r0 = r->rows;
    int bad = 0;
    uint32_t *u = (uint32_t *)r->buf;
    for (size_t k = 0; k < n; k++) u[k] = res[k].index;
    bad |= append(r, r->dset[D_INDEX], H5T_NATIVE_UINT32, 1, r0, n, 0, 0, u);
    int32_t *v = (int32_t *)r->buf;
    for (size_t k = 0; k < n; k++) v[k] = res[k].vehicle;
    bad |= append(r, r->dset[D_VEHICLE], H5T_NATIVE_INT32, 1, r0, n, 0, 0, v);
    int8_t *dv = (int8_t *)r->buf;
    for (size_t k = 0; k < n; k++) dv[k] = (int8_t)res[k].diverged;
    bad |= append(r, r->dset[D_DIVERGED], H5T_NATIVE_INT8, 1, r0, n, 0, 0, dv);
    int64_t *ds = (int64_t *)r->buf;
    for (size_t k = 0; k < n; k++) ds[k] = res[k].diverged_step;
    bad |= append(r, r->dset[D_DIVSTEP], H5T_NATIVE_INT64, 1, r0, n, 0, 0, ds);
    for (size_t k = 0; k < n; k++)
        for (int p = 0; p < PD_PARAM_COUNT; p++) r->buf[k * PD_PARAM_COUNT + (size_t)p] = par[k].value[p];
    bad |= append(r, r->dset[D_PARAMS], H5T_NATIVE_DOUBLE, 2, r0, n, PD_PARAM_COUNT, 0, r->buf);
    const int which[4] = { D_DLC, D_PEAK, D_MEAN, D_STATIC };
    for (int w = 0; w < 4; w++) {
        for (size_t k = 0; k < n; k++)
            for (int a = 0; a < PD_MAX_AXLES; a++) {
                const pd_realization_result *q = &res[k];
                double val = NAN;
                if (a < q->naxles)
                    val = w == 0 ? q->dlc[a] : w == 1 ? q->peak_n[a] : w == 2 ? q->mean_n[a] : q->static_n[a];
                r->buf[k * PD_MAX_AXLES + (size_t)a] = val;
            }
        bad |= append(r, r->dset[which[w]], H5T_NATIVE_DOUBLE, 2, r0, n, PD_MAX_AXLES, 0, r->buf);
    }
    for (size_t k = 0; k < n; k++)
        for (int j = 0; j < r->nst; j++)
            r->buf[k * (size_t)r->nst + (size_t)j] = res[k].aggregate ? res[k].aggregate[j] : NAN;
    bad |= append(r, r->dset[D_AGG], H5T_NATIVE_DOUBLE, 2, r0, n, (hsize_t)r->nst, 0, r->buf);
    if (r->save_forces) {
        /* file layout [realization][axle][slab * stations + k] from the kernel's [(slab * naxles + axle) * stations + k] */
        size_t per = PD_MAX_AXLES * (size_t)r->nforce, nst = (size_t)r->nst;
        for (size_t k = 0; k < n; k++)
            for (size_t q = 0; q < per; q++) {
                size_t a = q / (size_t)r->nforce, rem = q % (size_t)r->nforce, slab = rem / nst, j = rem % nst;
                size_t na = (size_t)res[k].naxles;
                r->fbuf[k * per + q] =
                    res[k].forces_n && a < na ? (float)res[k].forces_n[(slab * na + a) * nst + j] : NAN;
            }
        bad |= append(r, r->dset[D_FORCES], H5T_NATIVE_FLOAT, 3, r0, n, PD_MAX_AXLES, (hsize_t)r->nforce, r->fbuf);
    }
    if (bad) return h5fail(r, "appending a batch of results");
    r->rows += n;
    return PD_OK;
}

/* The open HDF5 file (the damage outputs of results_damage.c write into it; -1 when closed). */
int64_t pd_results_h5file(const pd_results *r) { return r && r->file > 0 ? (int64_t)r->file : -1; }

/* ---------------------------------------------------------------- summaries */

static const double QS[3] = { 0.05, 0.50, 0.95 };

static int write_summary_group(pd_results *r, const pd_fleet_stats *st)
{
    const pd_study *s = r->s;
    int bad = 0;
    hid_t g = H5Gcreate2(r->file, "summary", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (h5ck(r, g < 0, "group creation")) return -1;
    bad |= attr_num(r, g, "diverged", (double)pd_fleet_stats_diverged(st));
    for (int v = 0; v < s->nvehicles && !bad; v++) {
        hid_t gv = H5Gcreate2(g, s->vehicle[v].name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (h5ck(r, gv < 0, "group creation")) {
            bad = -1;
            break;
        }
        int na = pd_fleet_stats_naxles(st, v);
        bad |= attr_num(r, gv, "count", (double)pd_fleet_stats_count(st, v));
        bad |= attr_num(r, gv, "share", s->vehicle[v].share);
        bad |= attr_num(r, gv, "naxles", na);
        bad |= attr_str(r, gv, "file", s->vehicle[v].file);
        double a[PD_MAX_AXLES];
        if (na > 0) {
            for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_dlc_mean(st, v, k);
            bad |= write_vec(r, gv, "dlc_mean", a, (hsize_t)na, "1");
            for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_dlc_sd(st, v, k);
            bad |= write_vec(r, gv, "dlc_sd", a, (hsize_t)na, "1");
            for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_peak_mean(st, v, k);
            bad |= write_vec(r, gv, "peak_mean_n", a, (hsize_t)na, "N");
            for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_peak_max(st, v, k);
            bad |= write_vec(r, gv, "peak_max_n", a, (hsize_t)na, "N");
            for (int k = 0; k < na; k++) a[k] = pd_fleet_stats_static(st, v, k);
            bad |= write_vec(r, gv, "static_n", a, (hsize_t)na, "N");
        }
        double *agg = r->buf; /* pd_results_finish made room for nst values */
        for (int j = 0; j < r->nst; j++) agg[j] = pd_fleet_stats_aggregate_mean(st, v, j);
        bad |= write_vec(r, gv, "aggregate_mean", agg, (hsize_t)r->nst, "1");
        const char *qn[3] = { "aggregate_p05", "aggregate_p50", "aggregate_p95" };
        for (int q = 0; q < 3; q++) {
            for (int j = 0; j < r->nst; j++) agg[j] = pd_fleet_stats_aggregate_quantile(st, v, j, QS[q]);
            bad |= write_vec(r, gv, qn[q], agg, (hsize_t)r->nst, "1");
        }
        bad |= h5ck(r, H5Gclose(gv) < 0, "group close");
    }
    bad |= h5ck(r, H5Gclose(g) < 0, "group close");
    long nd = pd_fleet_stats_diverged(st);
    if (nd > 0 && !bad) {
        hid_t gd = H5Gcreate2(r->file, "diverged", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (h5ck(r, gd < 0, "group creation")) return -1;
        long keep = nd < 1000 ? nd : 1000;
        double *idx = pd_malloc(r->ctx, (size_t)keep * sizeof *idx);
        if (!idx) bad = -1;
        else {
            for (long k = 0; k < keep; k++) idx[k] = pd_fleet_stats_diverged_item(st, k, NULL)->index;
            bad |= write_vec(r, gd, "index", idx, (hsize_t)keep, "1");
            bad |= attr_num(r, gd, "count", (double)nd);
        }
        pd_free(r->ctx, idx);
        bad |= h5ck(r, H5Gclose(gd) < 0, "group close");
    }
    return bad ? -1 : 0;
}

/* The CSV summaries, each staged and closed (flush, fsync, close checked). The
 * stream's error flag catches every failed fprintf; pd_outfile_close reports it. */
static int write_csvs(pd_results *r, const pd_fleet_stats *st)
{
    const pd_study *s = r->s;
    FILE *fp;
    int rc = stage(r, F_SUMMARY, "_summary.csv", &fp);
    if (rc) return rc;
    fprintf(fp, "vehicle,axle,count,static_n,dlc_mean,dlc_sd,dlc_p05,dlc_p50,dlc_p95,peak_mean_n,peak_max_n\n");
    for (int v = 0; v < s->nvehicles; v++)
        for (int a = 0; a < pd_fleet_stats_naxles(st, v); a++)
            fprintf(fp, "%s,%d,%ld,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g\n", s->vehicle[v].name, a + 1,
                    pd_fleet_stats_count(st, v), pd_fleet_stats_static(st, v, a), pd_fleet_stats_dlc_mean(st, v, a),
                    pd_fleet_stats_dlc_sd(st, v, a), pd_fleet_stats_dlc_quantile(st, v, a, 0.05),
                    pd_fleet_stats_dlc_quantile(st, v, a, 0.5), pd_fleet_stats_dlc_quantile(st, v, a, 0.95),
                    pd_fleet_stats_peak_mean(st, v, a), pd_fleet_stats_peak_max(st, v, a));
    rc = pd_outfile_close(r->of[F_SUMMARY]);
    if (rc) return rc;

    rc = stage(r, F_AGGREGATE, "_aggregate.csv", &fp);
    if (rc) return rc;
    fprintf(fp, "x_m");
    for (int v = 0; v < s->nvehicles; v++)
        fprintf(fp, ",%s_mean,%s_p05,%s_p50,%s_p95", s->vehicle[v].name, s->vehicle[v].name, s->vehicle[v].name,
                s->vehicle[v].name);
    fputc('\n', fp);
    for (int j = 0; j < r->nst; j++) {
        fprintf(fp, "%.6g", j * pd_study_station_spacing(s));
        for (int v = 0; v < s->nvehicles; v++) {
            fprintf(fp, ",%.6g", pd_fleet_stats_aggregate_mean(st, v, j));
            for (int q = 0; q < 3; q++) fprintf(fp, ",%.6g", pd_fleet_stats_aggregate_quantile(st, v, j, QS[q]));
        }
        fputc('\n', fp);
    }
    rc = pd_outfile_close(r->of[F_AGGREGATE]);
    if (rc) return rc;

    /* DLC densities on 100 bins of 0.005 over [0, 0.5) (rebinned from the 2000-bin histogram) */
    rc = stage(r, F_DLC, "_dlc.csv", &fp);
    if (rc) return rc;
    fprintf(fp, "dlc");
    for (int v = 0; v < s->nvehicles; v++)
        for (int a = 0; a < pd_fleet_stats_naxles(st, v); a++) fprintf(fp, ",%s_axle%d", s->vehicle[v].name, a + 1);
    fputc('\n', fp);
    const int group = PD_FLEET_DLC_BINS / 2000 * 10; /* 10 fine bins of 1/2000 per coarse bin */
    for (int b = 0; b < 100; b++) {
        fprintf(fp, "%.4f", (b + 0.5) * 0.005);
        for (int v = 0; v < s->nvehicles; v++)
            for (int a = 0; a < pd_fleet_stats_naxles(st, v); a++) {
                const long *h = pd_fleet_stats_dlc_hist(st, v, a);
                long c = 0;
                for (int f = 0; f < group; f++) c += h[b * group + f];
                long n = pd_fleet_stats_count(st, v);
                fprintf(fp, ",%.6g", n ? (double)c / ((double)n * 0.005) : 0.0);
            }
        fputc('\n', fp);
    }
    return pd_outfile_close(r->of[F_DLC]);
}

pd_status pd_results_finish(pd_results *r, const pd_fleet_stats *st, const pd_results_info *info)
{
    if (!r || !st) return PD_ERR_INVALID;
    if (r->finished) return PD_OK;
    pd_context *ctx = r->ctx;
    int rc = pd_check_interrupt(ctx);
    if (rc) return rc;
    if (r->cap < (size_t)r->nst) {
        double *nb = pd_realloc(ctx, r->buf, (size_t)r->nst * sizeof *nb);
        if (!nb) return PD_ERR_NOMEM;
        r->buf = nb;
        r->cap = (size_t)r->nst;
    }
    int bad = write_summary_group(r, st);
    bad |= attr_num(r, r->file, "realizations_written", (double)r->rows);
    bad |= attr_num(r, r->file, "wall_time_s", info ? info->seconds : NAN);
    /* the checked close: every dataset, the flush, the file */
    bad |= close_all(r, bad);
    if (bad) return h5fail(r, "writing the results file");
    rc = pd_outfile_close(r->of[F_H5]);
    if (!rc) rc = write_csvs(r, st);
    if (!rc) r->finished = 1;
    return rc;
}

pd_status pd_results_stage(pd_results *r, const char *suffix, FILE **fp)
{
    if (!r || !suffix || !*suffix || strchr(suffix, '/') || !fp)
        return pd_error(r ? r->ctx : NULL, PD_ERR_INVALID, "pd_results_stage: a suffix without '/' and a stream");
    *fp = NULL;
    for (int k = F_EXTRA0; k < R_MAXFILES; k++)
        if (!r->of[k]) return stage(r, k, suffix, fp);
    return pd_error(r->ctx, PD_ERR_INVALID, "pd_results_stage: more than %d extra outputs", R_MAXFILES - F_EXTRA0);
}

/* ---- internal staging for the damage stage (study_internal.h) */

pd_status pd_results_stage_of(pd_results *r, const char *suffix, FILE **fp, pd_outfile **of)
{
    if (!r || !suffix || !*suffix || strchr(suffix, '/') || !of)
        return pd_error(r ? r->ctx : NULL, PD_ERR_INVALID, "pd_results_stage_of: bad argument");
    *of = NULL;
    if (fp) *fp = NULL;
    for (int k = F_EXTRA0; k < R_MAXFILES; k++)
        if (!r->of[k]) {
            int rc = stage(r, k, suffix, fp);
            if (!rc) *of = r->of[k];
            return rc;
        }
    return pd_error(r->ctx, PD_ERR_INVALID, "pd_results: more than %d extra outputs", R_MAXFILES - F_EXTRA0);
}

void pd_results_drop(pd_results *r, pd_outfile *of)
{
    if (!r || !of) return;
    for (int k = 0; k < R_MAXFILES; k++)
        if (r->of[k] == of) {
            pd_outfile_abort(of);
            r->of[k] = NULL;
            return;
        }
}

pd_outfile *pd_results_staged(pd_results *r, const char *suffix)
{
    char *p = out_path(r, suffix);
    pd_outfile *f = NULL;
    for (int k = 0; p && !f && k < R_MAXFILES; k++)
        if (r->of[k] && strcmp(pd_outfile_path(r->of[k]), p) == 0) f = r->of[k];
    pd_free(r->ctx, p);
    return f;
}

pd_context *pd_results_context(const pd_results *r) { return r->ctx; }
const char *pd_results_stem(const pd_results *r) { return r->stem; }
int pd_results_finished(const pd_results *r) { return r->finished; }

int pd_results_h5check(pd_results *r, int failed, const char *what) { return h5ck(r, failed, what); }
pd_status pd_results_h5fail(pd_results *r, const char *stage_name) { return h5fail(r, stage_name); }

static const char *base_name(const char *p);

pd_status pd_results_figure_add(pd_results *r, pd_outfile *gp, const char *png_suffix, size_t nvar, const char *const *var,
                                pd_outfile *const *data, char *note, size_t len)
{
    pd_context *ctx = r->ctx;
    char qdir[2200], cmd[8000], q[700];
    if (nvar > PD_RESULTS_FIGURE_MAX_DATA || r->nfig == R_MAXFIG)
        return pd_error(ctx, PD_ERR_INVALID, "pd_results_figure_add: too many figures or data files");
    if (pd_gnuplot_quote(r->dir, qdir, sizeof qdir)) {
        if (note && len)
            snprintf(note, len, "figures skipped: the output directory name holds a control character or is too long");
        return PD_OK;
    }
    pd_outfile *png = NULL;
    int rc = pd_results_stage_of(r, png_suffix, NULL, &png);
    if (rc) return rc;
    /* gnuplot runs in the output folder on the staged files: the data temporaries as
     * the script's variables, the PNG temporary as pd_output, the script temporary loaded */
    size_t n = (size_t)snprintf(cmd, sizeof cmd, "cd %s; ", qdir);
    for (size_t k = 0; k < nvar; k++) {
        if (pd_gnuplot_quote(base_name(pd_outfile_tmp_path(data[k])), q, sizeof q))
            return pd_error(ctx, PD_ERR_INVALID, "%s: file names too long for gnuplot", r->stem);
        n += (size_t)snprintf(cmd + n, n < sizeof cmd ? sizeof cmd - n : 0, "%s = %s; ", var[k], q);
    }
    if (pd_gnuplot_quote(base_name(pd_outfile_tmp_path(png)), q, sizeof q))
        return pd_error(ctx, PD_ERR_INVALID, "%s: file names too long for gnuplot", r->stem);
    n += (size_t)snprintf(cmd + n, n < sizeof cmd ? sizeof cmd - n : 0, "pd_output = %s; ", q);
    if (pd_gnuplot_quote(base_name(pd_outfile_tmp_path(gp)), q, sizeof q))
        return pd_error(ctx, PD_ERR_INVALID, "%s: file names too long for gnuplot", r->stem);
    n += (size_t)snprintf(cmd + n, n < sizeof cmd ? sizeof cmd - n : 0, "load %s", q);
    if (n >= sizeof cmd) return pd_error(ctx, PD_ERR_INVALID, "%s: file names too long for gnuplot", r->stem);
    r_figure *f = &r->fig[r->nfig];
    memset(f, 0, sizeof *f);
    f->cmd = pd_malloc(ctx, n + 1);
    if (!f->cmd) return PD_ERR_NOMEM;
    memcpy(f->cmd, cmd, n + 1);
    f->gp = gp;
    f->png = png;
    f->ndata = nvar;
    for (size_t k = 0; k < nvar; k++) {
        f->var[k] = var[k];
        f->data[k] = data[k];
    }
    r->nfig++;
    return PD_OK;
}

size_t pd_results_figure_count(const pd_results *r) { return r ? r->nfig : 0; }

pd_status pd_results_figure_get(const pd_results *r, size_t k, pd_results_figure *out)
{
    if (!r || !out || k >= r->nfig)
        return pd_error(r ? r->ctx : NULL, PD_ERR_INVALID, "pd_results_figure_get: no figure %zu", k);
    const r_figure *f = &r->fig[k];
    memset(out, 0, sizeof *out);
    out->script = pd_outfile_path(f->gp);
    out->script_tmp = pd_outfile_tmp_path(f->gp);
    out->png = pd_outfile_path(f->png);
    out->png_tmp = pd_outfile_tmp_path(f->png);
    out->n_data = f->ndata;
    for (size_t d = 0; d < f->ndata; d++) {
        out->data_var[d] = f->var[d];
        out->data_tmp[d] = pd_outfile_tmp_path(f->data[d]);
    }
    out->gnuplot_command = f->cmd;
    return PD_OK;
}

static int png_complete(pd_context *ctx, const char *path, const char *final);

pd_status pd_results_figure_done(pd_results *r, size_t k, int made)
{
    if (!r || k >= r->nfig || r->fig[k].state)
        return pd_error(r ? r->ctx : NULL, PD_ERR_INVALID, "pd_results_figure_done: no figure %zu to report", k);
    r_figure *f = &r->fig[k];
    /* the renderer may have been stopped by the signal: the interruption comes first */
    int rc = pd_check_interrupt(r->ctx);
    if (rc) return rc;
    if (!made) {
        /* not made: its PNG leaves the set (commit then removes an earlier run's PNG of this name) */
        pd_results_drop(r, f->png);
        f->png = NULL;
        f->state = 2;
        return PD_OK;
    }
    /* a renderer may exit 0 without a complete PNG (measured with gnuplot: a full tmpfs gives a
     * truncated file and status 0): check the file's end before it joins the set */
    rc = png_complete(r->ctx, pd_outfile_tmp_path(f->png), pd_outfile_path(f->png));
    if (rc) return rc;
    f->state = 1;
    return PD_OK;
}

pd_status pd_results_commit(pd_results *r, const pd_fleet_stats *st, const pd_results_info *info)
{
    if (!r) return PD_ERR_INVALID;
    int rc = PD_OK;
    if (!r->finished)
        rc = st ? pd_results_finish(r, st, info) : pd_error(r->ctx, PD_ERR_INVALID, "pd_results_commit: no statistics");
    /* a staged PNG that nobody rendered would be committed empty */
    for (size_t k = 0; !rc && k < r->nfig; k++)
        if (!r->fig[k].state)
            rc = pd_error(r->ctx, PD_ERR_INVALID, "pd_results_commit: figure %s was not reported (pd_results_figure_done)",
                          pd_outfile_path(r->fig[k].png));
    /* all or nothing: every staged file closed cleanly before any is renamed */
    int staged[R_ALL_SUFFIX] = { 0 };
    r_suffix suf[R_ALL_SUFFIX];
    const size_t ns = all_suffixes(r->s, suf);
    for (size_t k = 0; !rc && k < ns; k++) {
        char *p = out_path(r, suf[k]);
        if (!p) rc = PD_ERR_NOMEM;
        for (int j = 0; p && j < R_MAXFILES; j++)
            if (r->of[j] && strcmp(pd_outfile_path(r->of[j]), p) == 0) staged[k] = 1;
        pd_free(r->ctx, p);
    }
    if (!rc) rc = pd_outfile_commit_set(r->ctx, r->of, R_MAXFILES);
    if (rc) {
        pd_results_abort(r);
        return rc;
    }
    /* An output of this stem that this run did not make (figures skipped or failed)
     * would describe an earlier run: remove it, so that the folder never mixes two
     * runs (the stem's lock is still held). */
    for (size_t k = 0; k < ns; k++) {
        if (staged[k]) continue;
        char *p = out_path(r, suf[k]);
        if (p && unlink(p) != 0 && errno != ENOENT && !rc)
            rc = pd_error(r->ctx, PD_ERR_IO, "%s: cannot remove the previous run's file: %s", p, strerror(errno));
        pd_free(r->ctx, p);
    }
    results_free(r);
    return rc;
}

/* ---------------------------------------------------------------- figures */

/* A PNG ends with the IEND chunk: length 0, "IEND", CRC AE 42 60 82 (PNG spec,
 * ISO/IEC 15948 5.6 and 11.2.5); a truncated file does not. PD_ERR_IO when
 * the file is not a complete PNG. */
static int png_complete(pd_context *ctx, const char *path, const char *final)
{
    static const unsigned char SIG[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    static const unsigned char END[12] = { 0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82 };
    unsigned char a[8] = { 0 }, b[12] = { 0 };
    int e = 0;
    FILE *fp = fopen(path, "rb");
    int ok = fp && fread(a, 1, 8, fp) == 8 && memcmp(a, SIG, 8) == 0 && fseek(fp, -12, SEEK_END) == 0 &&
             fread(b, 1, 12, fp) == 12 && memcmp(b, END, 12) == 0;
    if (!fp) e = errno;
    if (fp) fclose(fp);
    if (ok) return PD_OK;
    /* the usual cause is a full disk: say so when the file system has no block left */
    struct statvfs sv;
    char dir[1400];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    if (!e && statvfs(slash ? dir : ".", &sv) == 0 && sv.f_bavail == 0) e = ENOSPC;
    return pd_error(ctx, PD_ERR_IO, "%s: the figure renderer wrote an incomplete PNG: %s", final,
                    e ? strerror(e) : "the write failed");
}

static const char *base_name(const char *p)
{
    const char *b = strrchr(p, '/');
    return b ? b + 1 : p;
}

/* The .gp script of figure f (0 aggregate, 1 DLC), re-runnable by hand in its
 * folder: file names relative to it; pd_data / pd_output default to the final
 * CSV and PNG names (the run sets them to the temporaries). Every string in it
 * is quoted by pd_gnuplot_quote. Returns -1 when a name cannot be quoted. */
static int write_script(pd_results *r, const pd_fleet_stats *st, int f, FILE *fp)
{
    const pd_study *s = r->s;
    static const char *const WHAT[2] = { "aggregate loading along the slab", "DLC distributions" };
    static const char *const SUF[2] = { "_aggregate", "_dlc" };
    char qstudy[600], qcsv[700], qpng[700], gp[600], csv[600], png[600], qname[200];
    snprintf(gp, sizeof gp, "%s%s.gp", r->stem, SUF[f]);
    snprintf(csv, sizeof csv, "%s%s.csv", r->stem, SUF[f]);
    snprintf(png, sizeof png, "%s%s.png", r->stem, SUF[f]);
    if (pd_gnuplot_quote(s->name, qstudy, sizeof qstudy) || pd_gnuplot_quote(csv, qcsv, sizeof qcsv) ||
        pd_gnuplot_quote(png, qpng, sizeof qpng))
        return -1;
    /* the comment carries names only quoted, and never at the end of a line (a
     * trailing backslash would continue the comment onto the next command) */
    fprintf(fp, "# generated by pavedyn %s: %s of study %s (data %s)\n", pd_version(), WHAT[f], qstudy, qcsv);
    fprintf(fp, "# Re-run in this folder: gnuplot %s (reads %s, writes %s).\n", gp, csv, png);
    fprintf(fp, "if (!exists(\"pd_data\")) pd_data = %s\n", qcsv);
    fprintf(fp, "if (!exists(\"pd_output\")) pd_output = %s\n", qpng);
    fprintf(fp, "set terminal pngcairo size %s noenhanced\nset output pd_output\n", f == 0 ? "1200,700" : "1500,600");
    fprintf(fp, "set datafile separator ','\nset key outside right top\nset grid\n");
    if (f == 0) {
        fprintf(fp, "set title 'Aggregate loading along the slab (thesis eq. 3.2), mean and 5-95 %% band'\n");
        fprintf(fp, "set xlabel 'distance from the transverse joint (m)'\nset ylabel 'aggregate load / static load'\n");
        fprintf(fp, "plot ");
        for (int v = 0; v < s->nvehicles; v++) {
            int c = 2 + 4 * v;
            char t1[300], t2[300];
            snprintf(t1, sizeof t1, "%s 5-95 %%", s->vehicle[v].name);
            snprintf(t2, sizeof t2, "%s mean", s->vehicle[v].name);
            char q1[700], q2[700];
            if (pd_gnuplot_quote(t1, q1, sizeof q1) || pd_gnuplot_quote(t2, q2, sizeof q2)) return -1;
            fprintf(fp,
                    "%spd_data using 1:%d:%d with filledcurves fs transparent solid 0.2 lc %d title %s, \\\n"
                    "     pd_data using 1:%d with lines lw 2 lc %d title %s",
                    v ? ", \\\n     " : "", c + 1, c + 3, v + 1, q1, c, v + 1, q2);
        }
        if (s->nvehicles == 0) fprintf(fp, "0 notitle");
    } else {
        /* one panel per vehicle type, one curve per axle */
        int nv = s->nvehicles;
        fprintf(fp,
                "set multiplot layout 1,%d title 'Distribution of the dynamic load coefficient per axle (DLC = sd / "
                "mean of the tire force)'\n",
                nv > 0 ? nv : 1);
        fprintf(fp, "set xlabel 'DLC'\nset ylabel 'probability density'\nset key inside right top\nset xrange [0:0.5]\n");
        int col = 2;
        for (int v = 0; v < nv; v++) {
            char t[300];
            snprintf(t, sizeof t, "%s (%ld passes)", s->vehicle[v].name, pd_fleet_stats_count(st, v));
            if (pd_gnuplot_quote(t, qname, sizeof qname)) return -1;
            fprintf(fp, "set title %s\nplot ", qname);
            int na = pd_fleet_stats_naxles(st, v);
            for (int a = 0; a < na; a++, col++)
                fprintf(fp, "%spd_data using 1:%d with steps lw 2 title 'axle %d'", a ? ", \\\n     " : "", col, a + 1);
            if (na == 0) fprintf(fp, "0 notitle");
            fputc('\n', fp);
        }
        fprintf(fp, "unset multiplot");
    }
    fprintf(fp, "\nset output\n");
    return 0;
}

pd_status pd_results_figures(pd_results *r, const pd_fleet_stats *st, char *note, size_t len)
{
    if (!r || !st) return pd_error(r ? r->ctx : NULL, PD_ERR_INVALID, "pd_results_figures: NULL argument");
    pd_context *ctx = r->ctx;
    if (note && len) note[0] = '\0';
    if (!r->finished) return pd_error(ctx, PD_ERR_INVALID, "pd_results_figures: call pd_results_finish first");
    static const char *const GP[2] = { "_aggregate.gp", "_dlc.gp" }, *const PNG[2] = { "_aggregate.png", "_dlc.png" };
    static const char *const VAR[1] = { "pd_data" };
    const int CSV[2] = { F_AGGREGATE, F_DLC };
    char qdir[2200];
    if (pd_gnuplot_quote(r->dir, qdir, sizeof qdir)) {
        if (note && len)
            snprintf(note, len, "figures skipped: the output directory name holds a control character or is too long");
        return PD_OK;
    }
    for (int f = 0; f < 2; f++) {
        FILE *fp;
        int rc = stage(r, F_GP_AGG + f, GP[f], &fp);
        if (rc) return rc;
        if (write_script(r, st, f, fp)) {
            pd_outfile_abort(r->of[F_GP_AGG + f]);
            r->of[F_GP_AGG + f] = NULL;
            if (note && len)
                snprintf(note, len, "figures skipped: the stem or a name holds a control character (cannot be quoted for gnuplot)");
            return PD_OK;
        }
        rc = pd_outfile_close(r->of[F_GP_AGG + f]);
        if (rc) return rc;
        /* the PNG: pd_data is the CSV temporary */
        rc = pd_results_figure_add(r, r->of[F_GP_AGG + f], PNG[f], 1, VAR, &r->of[CSV[f]], note, len);
        if (rc) return rc;
    }
    return PD_OK;
}
