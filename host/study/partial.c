/* pavedyn — partial results: the exact state of a fleet run over an index range (batch module;
 * issue 11, docs/batch.md "Partial results").
 *
 * One versioned byte format serves the MPI reduction (a rank's message to rank 0), scheduler
 * shards (`--shard K/N`, inside an HDF5 file) and checkpoints (`--checkpoint`). Layout, native
 * byte order:
 *   header   magic "PDPARTL1", byte-order mark 0x01020304, format version, build id (64 bytes),
 *            study hash, seed, the study's realizations, the range [first, next), stats_block,
 *            stations per slab, response points, flags (damage, forces, rows), ranks, the
 *            counters (vehicle steps, kernel seconds, flops, wall seconds), the pavements of the
 *            damage stage and each one's response points (format version 3)
 *   rows     u64 length, then batches: u64 n (0 ends), n per-realization rows in index order (the
 *            rows of STEM.h5 /realizations, the forces with --save-forces, then the damage rows of
 *            every pavement in pavement order)
 *   state    u64 length, then the accumulators: fleet statistics (exact sums in canonical form,
 *            sparse histograms, the first diverged), then per pavement in pavement order its
 *            damage accumulators (exact sums, sparse histograms, the sample history's realization
 *            and forces) and its statistics blocks (one set of blocks without a damage stage).
 * A file's /partial may hold several such partials back to back (format version 2): the segments of
 * a shard run with the stop rule, one per round of blocks, that pavedyn merge takes one by one.
 * Merging the states of consecutive ranges in increasing order gives bitwise the accumulators of
 * one run over their union: the sums are exact, the histograms integer, and the index-ordered
 * lists (diverged, block records) are concatenated in range order. Version 3 (several pavements,
 * [pavement.NAME]) refuses the files of version 2, which held the first pavement only.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pavedyn/study.h"
#include "pavedyn/version.h"
#include "pd_internal.h"
#include "study_internal.h"

#ifndef PD_BUILD_ID
#define PD_BUILD_ID "unknown"
#endif

#define MAGIC "PDPARTL1"
#define BOM 0x01020304u

/* ---------------------------------------------------------------- byte streams */

void pd_bytes_put(pd_bytes *b, const void *x, size_t n)
{
    if (b->bad || n == 0) return;
    if (b->n + n > b->cap) {
        size_t nc = b->cap ? b->cap : 4096;
        while (nc < b->n + n) nc *= 2;
        unsigned char *q = pd_realloc(b->ctx, b->p, nc);
        if (!q) {
            b->bad = 1;
            return;
        }
        b->p = q;
        b->cap = nc;
    }
    memcpy(b->p + b->n, x, n);
    b->n += n;
}
void pd_bytes_u64(pd_bytes *b, uint64_t v) { pd_bytes_put(b, &v, sizeof v); }
void pd_bytes_i64(pd_bytes *b, int64_t v) { pd_bytes_put(b, &v, sizeof v); }
void pd_bytes_f64(pd_bytes *b, double v) { pd_bytes_put(b, &v, sizeof v); }
void pd_bytes_free(pd_bytes *b)
{
    if (!b) return;
    pd_free(b->ctx, b->p);
    b->p = NULL;
    b->n = b->cap = 0;
}

void pd_bytes_xsum(pd_bytes *b, const pd_xsum *x)
{
    int lo = 0, hi = PD_XSUM_LIMBS - 1;
    while (lo < PD_XSUM_LIMBS && x->limb[lo] == 0) lo++;
    while (hi >= lo && x->limb[hi] == 0) hi--;
    int32_t span[2] = { lo, hi }; /* lo > hi: zero */
    pd_bytes_put(b, span, sizeof span);
    if (lo <= hi) pd_bytes_put(b, &x->limb[lo], (size_t)(hi - lo + 1) * sizeof(int64_t));
}

void pd_bytes_hist(pd_bytes *b, const long *h, size_t n)
{
    uint64_t nz = 0;
    for (size_t k = 0; k < n; k++) nz += h[k] != 0;
    pd_bytes_u64(b, n);
    pd_bytes_u64(b, nz);
    for (size_t k = 0; k < n; k++)
        if (h[k]) {
            uint32_t bin = (uint32_t)k;
            int64_t c = h[k];
            pd_bytes_put(b, &bin, sizeof bin);
            pd_bytes_put(b, &c, sizeof c);
        }
}

void pd_reader_get(pd_reader *r, void *x, size_t n)
{
    if (r->bad || n > r->n - r->off) {
        r->bad = 1;
        memset(x, 0, n);
        return;
    }
    memcpy(x, r->p + r->off, n);
    r->off += n;
}
uint64_t pd_reader_u64(pd_reader *r)
{
    uint64_t v;
    pd_reader_get(r, &v, sizeof v);
    return v;
}
int64_t pd_reader_i64(pd_reader *r)
{
    int64_t v;
    pd_reader_get(r, &v, sizeof v);
    return v;
}
double pd_reader_f64(pd_reader *r)
{
    double v;
    pd_reader_get(r, &v, sizeof v);
    return v;
}

void pd_reader_xsum(pd_reader *r, pd_xsum *x)
{
    memset(x, 0, sizeof *x);
    int32_t span[2];
    pd_reader_get(r, span, sizeof span);
    if (r->bad) return;
    if (span[0] > span[1]) return;
    if (span[0] < 0 || span[1] >= PD_XSUM_LIMBS) {
        r->bad = 1;
        return;
    }
    pd_reader_get(r, &x->limb[span[0]], (size_t)(span[1] - span[0] + 1) * sizeof(int64_t));
}

void pd_reader_hist_add(pd_reader *r, long *h, size_t n)
{
    uint64_t nn = pd_reader_u64(r), nz = pd_reader_u64(r);
    if (r->bad || nn != n || nz > n) {
        r->bad = 1;
        return;
    }
    for (uint64_t k = 0; k < nz && !r->bad; k++) {
        uint32_t bin;
        int64_t c;
        pd_reader_get(r, &bin, sizeof bin);
        pd_reader_get(r, &c, sizeof c);
        if (bin >= n) r->bad = 1;
        else h[bin] += (long)c;
    }
}

/* ---------------------------------------------------------------- identity: study hash, build */

typedef struct {
    uint64_t h;
} fnv;
static void fnv_add(fnv *f, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t k = 0; k < n; k++) {
        f->h ^= c[k];
        f->h *= 0x100000001b3ULL; /* FNV-1a 64 (Fowler, Noll, Vo) */
    }
}
static void fnv_d(fnv *f, double x) { fnv_add(f, &x, sizeof x); }
static void fnv_i(fnv *f, int64_t x) { fnv_add(f, &x, sizeof x); }
static void fnv_s(fnv *f, const char *s) { fnv_add(f, s, strlen(s) + 1); }
static int fnv_file(pd_context *ctx, fnv *f, const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return pd_error(ctx, PD_ERR_IO, "%s: cannot read for the study hash", path);
    unsigned char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0) fnv_add(f, buf, n);
    int bad = ferror(fp);
    fclose(fp);
    return bad ? pd_error(ctx, PD_ERR_IO, "%s: read error for the study hash", path) : PD_OK;
}

/* A pavement's damage settings: its pavement and curve files by content, and every key of [damage]
 * the results depend on (the first pavement and each of [pavement.NAME] alike). */
static int fnv_damage(pd_context *ctx, fnv *f, const pd_study_damage *dm)
{
    int rc = fnv_file(ctx, f, dm->pavement_path);
    if (!rc && dm->fatigue_is_file) rc = fnv_file(ctx, f, dm->fatigue);
    else fnv_s(f, dm->fatigue);
    fnv_d(f, dm->pavement.warping_strain);
    fnv_d(f, dm->mepdg_c1);
    fnv_d(f, dm->mepdg_c2);
    fnv_i(f, dm->cycles);
    fnv_i(f, dm->responses);
    fnv_d(f, dm->gradient_k_per_m);
    fnv_i(f, dm->warping);
    fnv_d(f, dm->warping_strain);
    fnv_i(f, dm->self_weight);
    fnv_i(f, (int64_t)dm->n_wander);
    for (size_t k = 0; k < dm->n_wander && k < PD_STUDY_MAX_WANDER; k++) fnv_d(f, dm->wander_m[k]);
    return rc;
}

pd_status pd_study_hash(pd_context *ctx, const pd_study *s, uint64_t *out)
{
    if (!s || !out) return pd_error(ctx, PD_ERR_INVALID, "pd_study_hash: NULL argument");
    fnv f = { 0xcbf29ce484222325ULL };
    /* everything the results depend on; not the batch size (results do not), not the paths (a
     * shard may run elsewhere): the contents of the vehicle, pavement and curve files instead */
    fnv_s(&f, s->name);
    fnv_i(&f, (int64_t)s->seed);
    fnv_i(&f, s->realizations);
    fnv_i(&f, pd_study_stats_block(s));
    fnv_d(&f, s->slab_length_m);
    fnv_i(&f, s->slabs);
    fnv_i(&f, s->slabs_analysed);
    fnv_d(&f, s->station_spacing_m);
    fnv_i(&f, s->nvehicles);
    int rc = PD_OK;
    for (int v = 0; v < s->nvehicles && !rc; v++) {
        fnv_s(&f, s->vehicle[v].name);
        fnv_d(&f, s->vehicle[v].share);
        rc = fnv_file(ctx, &f, s->vehicle[v].path);
    }
    for (int p = 0; p < PD_PARAM_COUNT; p++) {
        const pd_dist *d = &s->dist[p];
        fnv_i(&f, d->kind);
        fnv_d(&f, d->p1);
        fnv_d(&f, d->p2);
        fnv_d(&f, d->lo);
        fnv_d(&f, d->hi);
        fnv_i(&f, (int64_t)d->n);
        for (size_t k = 0; k < d->n && k < PD_DIST_TABLE_MAX; k++) {
            fnv_d(&f, d->value[k]);
            fnv_d(&f, d->cdf[k]);
        }
        fnv_i(&f, s->given[p]);
    }
    /* per-type distributions and load spectra (docs/inputs.md "Traffic"): hashed only when present,
     * so a study without them keeps its hash */
    for (int v = 0; v < s->nvehicles; v++) {
        const pd_study_vehicle *V = &s->vehicle[v];
        for (int p = 0; p < PD_PARAM_COUNT; p++)
            if (V->dist_override[p]) {
                const pd_dist *d = &s->type_dist[V->dist_override[p] - 1];
                fnv_i(&f, 1000 + 100 * v + p);
                fnv_i(&f, d->kind);
                fnv_d(&f, d->p1);
                fnv_d(&f, d->p2);
                fnv_d(&f, d->lo);
                fnv_d(&f, d->hi);
                fnv_i(&f, (int64_t)d->n);
                for (size_t k = 0; k < d->n && k < PD_DIST_TABLE_MAX; k++) {
                    fnv_d(&f, d->value[k]);
                    fnv_d(&f, d->cdf[k]);
                }
            }
        const pd_study_spectrum *sp = &V->spectrum;
        if (sp->enabled) {
            fnv_i(&f, 2000 + v);
            fnv_i(&f, sp->group);
            fnv_i(&f, (int64_t)sp->weight.n);
            for (size_t k = 0; k < sp->weight.n && k < PD_DIST_TABLE_MAX; k++) {
                fnv_d(&f, sp->weight.value[k]);
                fnv_d(&f, sp->weight.cdf[k]);
            }
        }
    }
    const pd_study_damage *dm = &s->damage;
    fnv_i(&f, dm->enabled);
    if (dm->enabled && !rc) rc = fnv_damage(ctx, &f, dm);
    /* several pavements (issue 11): hashed only when there are several, so a study with one keeps its
     * hash; then the first pavement's name too (it names the outputs: `pavements`, /pavements/NAME) */
    if (s->npavements > 1) fnv_s(&f, s->pavement_name[0]);
    for (int k = 1; k < s->npavements && k < PD_STUDY_MAX_PAVEMENTS && !rc; k++) {
        const pd_study_damage *e = &s->pavement_extra[k - 1];
        fnv_s(&f, s->pavement_name[k]);
        rc = fnv_damage(ctx, &f, e);
    }
    *out = f.h;
    return rc;
}

const char *pd_build_id(void)
{
    /* the version, the source revision (configure time) and the layout constants of the state */
    static const char id[] = PAVEDYN_VERSION_STRING "+" PD_BUILD_ID;
    return id;
}

/* ---------------------------------------------------------------- the partial */

struct pd_partial {
    pd_context *ctx;
    const pd_study *s;
    int save_forces, damage;
    size_t nst;
    int npav;                          /* pavements with a damage stage (0 without [pavement]) */
    size_t P[PD_STUDY_MAX_PAVEMENTS];  /* response points of each pavement's damage plan */
    pd_bytes rows, out;
    int finished;
};

pd_status pd_partial_create(pd_context *ctx, const pd_study *s, int save_forces, size_t n_points, pd_partial **out)
{
    return pd_partial_create_n(ctx, s, save_forces, 1, &n_points, out);
}

pd_status pd_partial_create_n(pd_context *ctx, const pd_study *s, int save_forces, int npav, const size_t *n_points,
                              pd_partial **out)
{
    if (!ctx || !s || !out || (s->damage.enabled && !n_points))
        return pd_error(ctx, PD_ERR_INVALID, "pd_partial_create: NULL argument");
    if (s->damage.enabled && (npav < 1 || npav > PD_STUDY_MAX_PAVEMENTS || npav > (s->npavements > 1 ? s->npavements : 1)))
        return pd_error(ctx, PD_ERR_INVALID, "pd_partial_create: %d pavements, the study has %d", npav, s->npavements);
    pd_partial *p = pd_calloc(ctx, 1, sizeof *p);
    if (!p) return PD_ERR_NOMEM;
    p->ctx = ctx;
    p->s = s;
    p->save_forces = save_forces;
    p->damage = s->damage.enabled;
    p->nst = (size_t)pd_study_stations_per_slab(s);
    p->npav = p->damage ? npav : 0;
    for (int k = 0; k < p->npav; k++) p->P[k] = n_points[k];
    p->rows.ctx = p->out.ctx = ctx;
    *out = p;
    return PD_OK;
}

void pd_partial_destroy(pd_partial *p)
{
    if (!p) return;
    pd_bytes_free(&p->rows);
    pd_bytes_free(&p->out);
    pd_free(p->ctx, p);
}

pd_status pd_partial_add_rows(pd_partial *p, const pd_realization_result *res, const pd_realization *par, size_t n,
                              const pd_fleet_damage_rows *dr)
{
    if (!p || (n && (!res || !par))) return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "pd_partial_add_rows: NULL argument");
    if (n == 0) return PD_OK;
    for (int q = 0; q < p->npav; q++)
        if (!dr || dr[q].n != n || dr[q].n_points != p->P[q])
            return pd_error(p->ctx, PD_ERR_INVALID, "pd_partial_add_rows: damage rows of another batch (pavement %d)", q + 1);
    pd_bytes *b = &p->rows;
    pd_bytes_u64(b, n);
    for (size_t k = 0; k < n; k++) {
        const pd_realization_result *r = &res[k];
        int32_t h[4] = { (int32_t)r->index, r->vehicle, r->naxles, r->diverged };
        pd_bytes_put(b, h, sizeof h);
        pd_bytes_i64(b, r->diverged_step);
        pd_bytes_put(b, r->dlc, sizeof r->dlc);
        pd_bytes_put(b, r->peak_n, sizeof r->peak_n);
        pd_bytes_put(b, r->mean_n, sizeof r->mean_n);
        pd_bytes_put(b, r->static_n, sizeof r->static_n);
        pd_bytes_put(b, par[k].value, sizeof par[k].value);
        pd_bytes_u64(b, par[k].njoints);
        for (size_t j = 0; j < p->nst; j++) pd_bytes_f64(b, r->aggregate ? r->aggregate[j] : NAN);
        if (p->save_forces) {
            size_t nf = r->forces_n ? (size_t)p->s->slabs_analysed * (size_t)r->naxles * p->nst : 0;
            pd_bytes_u64(b, nf);
            pd_bytes_put(b, r->forces_n, nf * sizeof(double));
        }
        /* the damage rows of every pavement, in pavement order (format version 3) */
        for (int q = 0; q < p->npav; q++) {
            const pd_fleet_damage_rows *w = &dr[q];
            size_t P = p->P[q];
            pd_bytes_f64(b, w->damage_per_pass[k]);
            pd_bytes_f64(b, w->damage_per_pass_static[k]);
            pd_bytes_f64(b, w->damage_total[k]);
            pd_bytes_f64(b, w->peak_stress_pa[k]);
            pd_bytes_i64(b, w->critical_point[k]);
            pd_bytes_put(b, w->point + k * P, P * sizeof(double));
            pd_bytes_put(b, w->point_static + k * P, P * sizeof(double));
            pd_bytes_put(b, w->region + k * PD_DAMAGE_REGIONS, PD_DAMAGE_REGIONS * sizeof(double));
            pd_bytes_put(b, w->region_static + k * PD_DAMAGE_REGIONS, PD_DAMAGE_REGIONS * sizeof(double));
        }
    }
    return b->bad ? PD_ERR_NOMEM : PD_OK;
}

typedef struct {
    char magic[8];
    uint32_t bom, version;
    char build[64];
    uint64_t study_hash, seed, realizations, first, next;
    int64_t stats_block, nst, P;
    int32_t damage, save_forces, has_rows, ranks;
    double steps, kernel_s, flops, seconds;
    /* format version 3: the pavements of the damage stage (0 without one) and their points;
     * rows_only (0 in every file before it was used): 1 for the rows of a checkpoint interval
     * (pd_partial_finish_rows), whose state section is empty */
    int32_t npav, rows_only;
    int64_t Pk[PD_STUDY_MAX_PAVEMENTS];
} header;

static void fill_header(const pd_partial *p, const pd_partial_info *info, long stats_block, header *hp)
{
    header h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, MAGIC, 8);
    h.bom = BOM;
    h.version = PD_PARTIAL_VERSION;
    snprintf(h.build, sizeof h.build, "%s", pd_build_id());
    h.study_hash = info->study_hash;
    h.seed = info->seed;
    h.realizations = info->realizations;
    h.first = info->first;
    h.next = info->next;
    h.stats_block = stats_block;
    h.nst = (int64_t)p->nst;
    h.P = (int64_t)p->P[0];
    h.npav = p->npav;
    for (int k = 0; k < p->npav; k++) h.Pk[k] = (int64_t)p->P[k];
    h.damage = p->damage;
    h.save_forces = p->save_forces;
    h.has_rows = info->has_rows;
    h.ranks = info->ranks;
    h.steps = info->vehicle_steps;
    h.kernel_s = info->kernel_seconds;
    h.flops = info->flops;
    h.seconds = info->seconds;
    *hp = h;
}

pd_status pd_partial_finish(pd_partial *p, const pd_partial_info *info, const pd_fleet_stats *st, const pd_fleet_damage *d,
                            const pd_fleet_blocks *bl)
{
    return pd_partial_finish_n(p, info, st, &d, &bl, 1);
}

pd_status pd_partial_finish_n(pd_partial *p, const pd_partial_info *info, const pd_fleet_stats *st,
                              const pd_fleet_damage *const *d, const pd_fleet_blocks *const *bl, int n)
{
    if (!p || !info || !st || !bl || n < 1 || (p->damage && !d))
        return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "pd_partial_finish: NULL argument");
    if (p->damage && n != p->npav)
        return pd_error(p->ctx, PD_ERR_INVALID, "pd_partial_finish: %d pavements, the partial has %d", n, p->npav);
    if (!p->damage && n != 1) return pd_error(p->ctx, PD_ERR_INVALID, "pd_partial_finish: blocks of one trace without damage");
    for (int k = 0; k < n; k++)
        if (!bl[k] || (p->damage && !d[k])) return pd_error(p->ctx, PD_ERR_INVALID, "pd_partial_finish: NULL argument");
    header h;
    fill_header(p, info, pd_fleet_blocks_size(bl[0]), &h);
    pd_bytes *o = &p->out;
    o->n = 0;
    pd_bytes_put(o, &h, sizeof h);
    pd_bytes_u64(o, info->has_rows ? p->rows.n + sizeof(uint64_t) : sizeof(uint64_t));
    if (info->has_rows) pd_bytes_put(o, p->rows.p, p->rows.n);
    pd_bytes_u64(o, 0); /* end of the row batches */
    size_t at = o->n;
    pd_bytes_u64(o, 0); /* state length, filled below */
    int rc = pd_fleet_stats_pack(st, o);
    /* per pavement, in pavement order: its damage accumulators, then its statistics blocks */
    for (int k = 0; k < n && !rc; k++) {
        if (p->damage) rc = pd_fleet_damage_pack(d[k], o);
        if (!rc) rc = pd_fleet_blocks_pack(bl[k], o);
    }
    if (rc || o->bad) return rc ? rc : PD_ERR_NOMEM;
    uint64_t len = o->n - at - sizeof(uint64_t);
    memcpy(o->p + at, &len, sizeof len);
    p->finished = 1;
    return PD_OK;
}

pd_status pd_partial_finish_rows(pd_partial *p, const pd_partial_info *info)
{
    if (!p || !info) return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "pd_partial_finish_rows: NULL argument");
    pd_partial_info in = *info;
    in.has_rows = 1;
    header h;
    fill_header(p, &in, pd_study_stats_block(p->s), &h);
    h.rows_only = 1;
    pd_bytes *o = &p->out;
    o->n = 0;
    pd_bytes_put(o, &h, sizeof h);
    pd_bytes_u64(o, p->rows.n + sizeof(uint64_t));
    pd_bytes_put(o, p->rows.p, p->rows.n);
    pd_bytes_u64(o, 0); /* end of the row batches */
    pd_bytes_u64(o, 0); /* no state */
    if (o->bad) return PD_ERR_NOMEM;
    p->finished = 1;
    return PD_OK;
}

uint64_t pd_partial_hash(const unsigned char *data, size_t len)
{
    fnv f = { 0xcbf29ce484222325ULL };
    fnv_add(&f, data, len);
    return f.h;
}

const unsigned char *pd_partial_bytes(const pd_partial *p, size_t *len)
{
    if (len) *len = p && p->finished ? p->out.n : 0;
    return p && p->finished ? p->out.p : NULL;
}

void pd_partial_clear_rows(pd_partial *p)
{
    if (p) p->rows.n = 0;
}

pd_status pd_partial_read_info(pd_context *ctx, const unsigned char *data, size_t len, pd_partial_info *info)
{
    if (!data || !info) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_read_info: NULL argument");
    header h;
    /* magic, byte order and version first: they sit at the same place in every version */
    const size_t lead = offsetof(header, build);
    if (len < lead) return pd_error(ctx, PD_ERR_PARSE, "not a pavedyn partial results file (too short)");
    memcpy(&h, data, lead);
    if (memcmp(h.magic, MAGIC, 8) != 0) return pd_error(ctx, PD_ERR_PARSE, "not a pavedyn partial results file");
    if (h.bom != BOM) return pd_error(ctx, PD_ERR_PARSE, "partial results of a machine of another byte order");
    if (h.version != PD_PARTIAL_VERSION)
        return pd_error(ctx, PD_ERR_PARSE,
                        "partial results format version %u (%s pavedyn), this build reads version %d only: rerun the "
                        "shard or the checkpointed run with this build",
                        h.version, h.version < PD_PARTIAL_VERSION ? "an older" : "a newer", PD_PARTIAL_VERSION);
    if (len < sizeof h) return pd_error(ctx, PD_ERR_PARSE, "not a pavedyn partial results file (too short)");
    memcpy(&h, data, sizeof h);
    if (h.npav < 0 || h.npav > PD_STUDY_MAX_PAVEMENTS || (h.damage != 0) != (h.npav > 0))
        return pd_error(ctx, PD_ERR_PARSE, "partial results: corrupt header (%d pavements)", (int)h.npav);
    for (int k = 0; k < h.npav; k++)
        if (h.Pk[k] < 0 || h.Pk[k] > ((int64_t)1 << 24))
            return pd_error(ctx, PD_ERR_PARSE, "partial results: corrupt header (response points)");
    memset(info, 0, sizeof *info);
    h.build[sizeof h.build - 1] = '\0';
    snprintf(info->build, sizeof info->build, "%s", h.build);
    info->study_hash = h.study_hash;
    info->seed = h.seed;
    info->realizations = h.realizations;
    info->first = h.first;
    info->next = h.next;
    info->stats_block = (long)h.stats_block;
    info->has_rows = h.has_rows;
    info->save_forces = h.save_forces;
    info->damage = h.damage;
    info->npavements = h.npav;
    info->ranks = h.ranks;
    info->vehicle_steps = h.steps;
    info->kernel_seconds = h.kernel_s;
    info->flops = h.flops;
    info->seconds = h.seconds;
    info->has_state = !h.rows_only;
    return PD_OK;
}

pd_status pd_partial_segment(pd_context *ctx, const unsigned char *data, size_t len, size_t *seg_len)
{
    if (!data || !seg_len) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_segment: NULL argument");
    pd_partial_info info;
    int rc = pd_partial_read_info(ctx, data, len, &info);
    if (rc) return rc;
    pd_reader rd = { data, len, sizeof(header), 0 };
    uint64_t rows_len = pd_reader_u64(&rd);
    if (rd.bad || rows_len > len - rd.off) return pd_error(ctx, PD_ERR_PARSE, "partial results: truncated rows");
    rd.off += (size_t)rows_len;
    uint64_t state_len = pd_reader_u64(&rd);
    if (rd.bad || state_len > len - rd.off) return pd_error(ctx, PD_ERR_PARSE, "partial results: truncated state");
    *seg_len = rd.off + (size_t)state_len;
    return PD_OK;
}

pd_status pd_partial_read_range(pd_context *ctx, const unsigned char *data, size_t len, pd_partial_info *info, int *segments)
{
    int n = 0;
    size_t off = 0;
    pd_partial_info last;
    while (off < len) {
        size_t one = 0;
        int rc = pd_partial_segment(ctx, data + off, len - off, &one);
        if (rc) return rc;
        rc = pd_partial_read_info(ctx, data + off, one, n ? &last : info);
        if (rc) return rc;
        if (n) {
            if (last.first != info->next || strcmp(last.build, info->build) != 0 || last.study_hash != info->study_hash)
                return pd_error(ctx, PD_ERR_PARSE, "partial results: segment %d does not continue the ones before", n + 1);
            info->next = last.next;
            info->vehicle_steps += last.vehicle_steps;
            info->kernel_seconds += last.kernel_seconds;
            info->flops += last.flops;
        }
        off += one;
        n++;
    }
    if (!n) return pd_error(ctx, PD_ERR_PARSE, "not a pavedyn partial results file (empty)");
    if (segments) *segments = n;
    return PD_OK;
}

pd_status pd_partial_check(pd_context *ctx, const pd_study *s, const pd_partial_info *info, const char *what)
{
    uint64_t hs;
    int rc = pd_study_hash(ctx, s, &hs);
    if (rc) return rc;
    if (strcmp(info->build, pd_build_id()) != 0)
        return pd_error(ctx, PD_ERR_PARSE, "%s was written by pavedyn build %s, this is build %s", what, info->build,
                        pd_build_id());
    if (info->study_hash != hs)
        return pd_error(ctx, PD_ERR_PARSE, "%s belongs to another study (hash %016llx, this study %016llx)", what,
                        (unsigned long long)info->study_hash, (unsigned long long)hs);
    if (info->seed != s->seed) return pd_error(ctx, PD_ERR_PARSE, "%s has seed %llu, this study %llu", what,
                                               (unsigned long long)info->seed, (unsigned long long)s->seed);
    return PD_OK;
}

/* Decode one batch of rows and append it to r: the realizations' rows, then each pavement's damage
 * rows (pavement k into its HDF5 rows, pd_results_damage_append_rows_of). */
static int append_batch(pd_context *ctx, pd_reader *rd, const header *h, size_t n, pd_fleet_damage *const *d,
                        pd_results *r)
{
    size_t nst = (size_t)h->nst, R = PD_DAMAGE_REGIONS;
    const int np = h->npav;
    pd_realization_result *res = pd_calloc(ctx, n, sizeof *res);
    pd_realization *par = pd_calloc(ctx, n, sizeof *par);
    double *agg = pd_calloc(ctx, n * (nst ? nst : 1), sizeof *agg);
    double *dm[PD_STUDY_MAX_PAVEMENTS] = { NULL };
    long *crit[PD_STUDY_MAX_PAVEMENTS] = { NULL };
    double **forces = h->save_forces ? pd_calloc(ctx, n, sizeof *forces) : NULL;
    int rc = res && par && agg && (!h->save_forces || forces) ? PD_OK : PD_ERR_NOMEM;
    for (int q = 0; q < np && !rc; q++) {
        size_t P = (size_t)h->Pk[q];
        dm[q] = pd_calloc(ctx, n * (4 + 2 * P + 2 * R), sizeof *dm[q]);
        crit[q] = pd_calloc(ctx, n, sizeof *crit[q]);
        if (!dm[q] || !crit[q]) rc = PD_ERR_NOMEM;
    }
    for (size_t k = 0; k < n && !rc && !rd->bad; k++) {
        pd_realization_result *x = &res[k];
        int32_t hh[4];
        pd_reader_get(rd, hh, sizeof hh);
        x->index = (uint32_t)hh[0];
        x->vehicle = hh[1];
        x->naxles = hh[2];
        x->diverged = hh[3];
        x->diverged_step = (long)pd_reader_i64(rd);
        pd_reader_get(rd, x->dlc, sizeof x->dlc);
        pd_reader_get(rd, x->peak_n, sizeof x->peak_n);
        pd_reader_get(rd, x->mean_n, sizeof x->mean_n);
        pd_reader_get(rd, x->static_n, sizeof x->static_n);
        par[k].index = x->index;
        par[k].vehicle = x->vehicle;
        pd_reader_get(rd, par[k].value, sizeof par[k].value);
        par[k].njoints = (size_t)pd_reader_u64(rd);
        pd_reader_get(rd, agg + k * nst, nst * sizeof(double));
        x->aggregate = agg + k * nst;
        if (h->save_forces) {
            size_t nf = (size_t)pd_reader_u64(rd);
            if (rd->bad || nf > (rd->n - rd->off) / sizeof(double)) {
                rd->bad = 1;
                break;
            }
            if (nf) {
                forces[k] = pd_malloc(ctx, nf * sizeof(double));
                if (!forces[k]) {
                    rc = PD_ERR_NOMEM;
                    break;
                }
                pd_reader_get(rd, forces[k], nf * sizeof(double));
            }
            x->forces_n = forces[k];
        }
        for (int q = 0; q < np; q++) {
            size_t P = (size_t)h->Pk[q];
            double *row = dm[q] + k * 4;
            for (int i = 0; i < 4; i++) row[i] = pd_reader_f64(rd);
            crit[q][k] = (long)pd_reader_i64(rd);
            double *base = dm[q] + n * 4;
            pd_reader_get(rd, base + k * P, P * sizeof(double));
            pd_reader_get(rd, base + n * P + k * P, P * sizeof(double));
            pd_reader_get(rd, base + 2 * n * P + k * R, R * sizeof(double));
            pd_reader_get(rd, base + 2 * n * P + n * R + k * R, R * sizeof(double));
        }
    }
    if (!rc && rd->bad) rc = pd_error(ctx, PD_ERR_PARSE, "partial results: truncated rows");
    if (!rc) rc = pd_results_append(r, res, par, n);
    double *sc = !rc && np ? pd_malloc(ctx, n * 4 * sizeof *sc) : NULL;
    if (!rc && np && !sc) rc = PD_ERR_NOMEM;
    for (int q = 0; q < np && !rc; q++) {
        /* scalars are interleaved per row above: gather them into the row arrays */
        size_t P = (size_t)h->Pk[q];
        for (size_t k = 0; k < n; k++)
            for (int i = 0; i < 4; i++) sc[(size_t)i * n + k] = dm[q][k * 4 + (size_t)i];
        double *base = dm[q] + n * 4;
        pd_fleet_damage_rows w;
        memset(&w, 0, sizeof w);
        w.n = n;
        w.n_points = P;
        w.damage_per_pass = sc;
        w.damage_per_pass_static = sc + n;
        w.damage_total = sc + 2 * n;
        w.peak_stress_pa = sc + 3 * n;
        w.critical_point = crit[q];
        w.point = base;
        w.point_static = base + n * P;
        w.region = base + 2 * n * P;
        w.region_static = base + 2 * n * P + n * R;
        /* pavement q's view names its rows (the first's: /realizations/damage_*) */
        const pd_study *v = d && d[q] ? pd_fleet_damage_study(d[q]) : NULL;
        rc = pd_results_damage_append_rows_of(r, v && v->pavement_index > 0 ? v->pavement_name[0] : NULL, &w);
    }
    pd_free(ctx, sc);
    if (forces)
        for (size_t k = 0; k < n; k++) pd_free(ctx, forces[k]);
    pd_free(ctx, forces);
    pd_free(ctx, res);
    pd_free(ctx, par);
    pd_free(ctx, agg);
    for (int q = 0; q < np; q++) {
        pd_free(ctx, dm[q]);
        pd_free(ctx, crit[q]);
    }
    return rc;
}

/* Every row batch from rd (at the start of the rows) into r, up to the batches' terminator. */
static int append_rows(pd_context *ctx, pd_reader *rd, const header *h, pd_fleet_damage *const *d, pd_results *r)
{
    for (;;) {
        uint64_t nb = pd_reader_u64(rd);
        if (rd->bad) return pd_error(ctx, PD_ERR_PARSE, "partial results: truncated rows");
        if (nb == 0) return PD_OK;
        if (nb > ((uint64_t)1 << 24)) return pd_error(ctx, PD_ERR_PARSE, "partial results: corrupt row batch");
        int rc = append_batch(ctx, rd, h, (size_t)nb, d, r);
        if (rc) return rc;
    }
}

pd_status pd_partial_append_rows(pd_context *ctx, const unsigned char *data, size_t len, pd_fleet_damage *const *d, int n,
                                 pd_results *r)
{
    pd_partial_info info;
    int rc = pd_partial_read_info(ctx, data, len, &info);
    if (rc) return rc;
    if (!r) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_append_rows: NULL argument");
    header h;
    memcpy(&h, data, sizeof h);
    if (!h.has_rows) return pd_error(ctx, PD_ERR_INVALID, "partial results without rows");
    if (h.damage && (!d || (h.damage ? h.npav : 1) != n))
        return pd_error(ctx, PD_ERR_INVALID, "partial results of %d pavement(s), appended into %d", (int)h.npav, d ? n : 0);
    for (int k = 0; h.damage && k < n; k++)
        if (!d[k]) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_append_rows: NULL argument");
    pd_reader rd = { data, len, sizeof h, 0 };
    uint64_t rows_len = pd_reader_u64(&rd);
    if (rd.bad || rows_len > len - rd.off) return pd_error(ctx, PD_ERR_PARSE, "partial results: truncated rows");
    return append_rows(ctx, &rd, &h, h.damage ? d : NULL, r);
}

pd_status pd_partial_merge(pd_context *ctx, const unsigned char *data, size_t len, pd_fleet_stats *st, pd_fleet_damage *d,
                           pd_fleet_blocks *bl, pd_results *r)
{
    return pd_partial_merge_n(ctx, data, len, st, &d, &bl, 1, r);
}

pd_status pd_partial_merge_n(pd_context *ctx, const unsigned char *data, size_t len, pd_fleet_stats *st,
                             pd_fleet_damage *const *d, pd_fleet_blocks *const *bl, int n, pd_results *r)
{
    pd_partial_info info;
    int rc = pd_partial_read_info(ctx, data, len, &info);
    if (rc) return rc;
    header h;
    memcpy(&h, data, sizeof h);
    if (h.rows_only)
        return pd_error(ctx, PD_ERR_PARSE, "partial results of realizations [%llu, %llu): the rows of a checkpoint interval, "
                                           "without the accumulators",
                        (unsigned long long)h.first, (unsigned long long)h.next);
    if (h.damage && (!d || !d[0])) return pd_error(ctx, PD_ERR_INVALID, "partial results with damage, but no damage stage here");
    /* the pavements of the writer and of this run: the study hash covers them, so a mismatch is a
     * caller's error (a study with several pavements merged through pd_partial_merge) */
    if ((h.damage ? h.npav : 1) != n)
        return pd_error(ctx, PD_ERR_INVALID, "partial results of %d pavement(s), merged into %d", h.damage ? (int)h.npav : 0,
                        h.damage ? n : 0);
    for (int k = 0; k < n; k++)
        if (!bl[k] || (h.damage && !d[k])) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_merge: NULL argument");
    pd_reader rd = { data, len, sizeof h, 0 };
    uint64_t rows_len = pd_reader_u64(&rd);
    if (rd.bad || rows_len > len - rd.off) return pd_error(ctx, PD_ERR_PARSE, "partial results: truncated rows");
    size_t rows_end = rd.off + (size_t)rows_len;
    if (r && !h.has_rows) return pd_error(ctx, PD_ERR_INVALID, "partial results without rows");
    if (r) rc = append_rows(ctx, &rd, &h, h.damage ? d : NULL, r);
    if (rc) return rc;
    rd.off = rows_end;
    uint64_t state_len = pd_reader_u64(&rd);
    if (rd.bad || state_len > len - rd.off) return pd_error(ctx, PD_ERR_PARSE, "partial results: truncated state");
    rc = pd_fleet_stats_merge_packed(st, &rd);
    /* per pavement, in pavement order (pd_partial_finish_n) */
    for (int k = 0; k < n && !rc; k++) {
        if (h.damage) rc = pd_fleet_damage_merge_packed(d[k], &rd);
        if (!rc) rc = pd_fleet_blocks_merge_packed(bl[k], &rd);
    }
    return rc;
}

/* ---------------------------------------------------------------- partial results files (HDF5) */

#include <hdf5.h>
#include "pavedyn/io.h"
#include "study_h5.h"

static int h5_attr_str(hid_t obj, const char *name, const char *val) { return pd_study_h5_attr_str(obj, name, val); }

static int h5_attr_u64(hid_t obj, const char *name, uint64_t v)
{
    return pd_study_h5_attr_scalar(obj, name, H5T_NATIVE_UINT64, &v);
}

static int h5_read_attr_str(hid_t obj, const char *name, char *out, size_t len)
{
    out[0] = '\0';
    if (H5Aexists(obj, name) <= 0) return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0) return -1;
    hid_t t = H5Aget_type(a);
    size_t n = t >= 0 ? H5Tget_size(t) : 0;
    int bad = t < 0 || n == 0;
    char *buf = bad ? NULL : malloc(n + 1);
    if (!buf) bad = 1;
    hid_t mt = -1;
    if (!bad) {
        mt = H5Tcopy(H5T_C_S1);
        bad = mt < 0 || H5Tset_size(mt, n) < 0 || H5Aread(a, mt, buf) < 0;
    }
    if (!bad) {
        buf[n] = '\0';
        snprintf(out, len, "%s", buf);
    }
    free(buf);
    if (mt >= 0) H5Tclose(mt);
    if (t >= 0) H5Tclose(t);
    H5Aclose(a);
    return bad ? -1 : 0;
}

/* A text as the scalar fixed-length string dataset `name` of f (h5dump prints it as text). */
static int h5_text_dataset(hid_t f, const char *name, const char *text)
{
    size_t n = strlen(text);
    hid_t t = H5Tcopy(H5T_C_S1);
    int bad = t < 0 || H5Tset_size(t, n ? n : 1) < 0;
    hid_t sp = bad ? -1 : H5Screate(H5S_SCALAR);
    hid_t d = sp < 0 ? -1 : H5Dcreate2(f, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= d < 0;
    if (d >= 0) {
        bad |= H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, n ? text : "") < 0;
        bad |= H5Dclose(d) < 0;
    }
    if (sp >= 0) H5Sclose(sp);
    if (t >= 0) H5Tclose(t);
    return bad;
}

pd_status pd_partial_write_file(pd_context *ctx, const char *path, const unsigned char *data, size_t len,
                                const pd_partial_meta *meta)
{
    return pd_partial_write_checkpoint(ctx, path, data, len, meta, NULL);
}

pd_status pd_partial_write_checkpoint(pd_context *ctx, const char *path, const unsigned char *data, size_t len,
                                      const pd_partial_meta *meta, const char *row_files)
{
    if (!ctx || !path || !data || !meta) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_write_file: NULL argument");
    pd_partial_info info;
    int segments = 0;
    int rc = pd_partial_read_range(ctx, data, len, &info, &segments);
    if (rc) return rc;
    pd_outfile *of = NULL;
    rc = pd_outfile_open(ctx, path, &of, NULL);
    if (rc) return rc;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t f = H5Fcreate(pd_outfile_tmp_path(of), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    int bad = f < 0;
    if (!bad) {
        char hash[32];
        snprintf(hash, sizeof hash, "%016llx", (unsigned long long)info.study_hash);
        bad |= h5_attr_str(f, "format", "pavedyn partial results (docs/batch.md \"Partial results\")");
        bad |= h5_attr_u64(f, "format_version", PD_PARTIAL_VERSION);
        bad |= h5_attr_str(f, "build", info.build);
        bad |= h5_attr_str(f, "study_hash", hash);
        bad |= h5_attr_u64(f, "seed", info.seed);
        bad |= h5_attr_u64(f, "first", info.first);
        bad |= h5_attr_u64(f, "next", info.next);
        bad |= h5_attr_u64(f, "realizations", info.realizations);
        bad |= h5_attr_str(f, "kind", meta->kind);
        bad |= h5_attr_str(f, "study_file", meta->study_file);
        bad |= h5_attr_str(f, "run_args", meta->run_args);
        bad |= h5_attr_u64(f, "shard", (uint64_t)meta->shard_k);
        bad |= h5_attr_u64(f, "shards", (uint64_t)meta->shard_n);
        bad |= h5_attr_u64(f, "segments", (uint64_t)segments);
        hsize_t n = (hsize_t)len;
        hid_t sp = H5Screate_simple(1, &n, NULL);
        hid_t d = sp < 0 ? -1 : H5Dcreate2(f, "partial", H5T_NATIVE_UINT8, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad |= d < 0;
        if (d >= 0) {
            bad |= H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0;
            bad |= H5Dclose(d) < 0;
        }
        if (sp >= 0) H5Sclose(sp);
        if (row_files) bad |= h5_text_dataset(f, "row_files", row_files);
        if (bad) (void)truncate(pd_outfile_tmp_path(of), 0); /* room for the close on a full disk */
        bad |= H5Fclose(f) < 0;
    }
    if (bad) {
        int e = pd_h5_errno();
        pd_outfile_abort(of);
        return pd_error(ctx, PD_ERR_HDF5, "%s: writing the partial results failed%s%s", path, e ? ": " : "",
                        e ? strerror(e) : "");
    }
    return pd_outfile_commit(of);
}

pd_status pd_partial_read_file(pd_context *ctx, const char *path, unsigned char **data, size_t *len, pd_partial_meta *meta)
{
    if (!ctx || !path || !data || !len) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_read_file: NULL argument");
    *data = NULL;
    *len = 0;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    FILE *probe = pd_open_input(ctx, path, "partial results file");
    if (!probe) return PD_ERR_IO;
    fclose(probe);
    if (H5Fis_hdf5(path) <= 0) return pd_error(ctx, PD_ERR_PARSE, "%s: not a pavedyn partial results file (not HDF5)", path);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) return pd_error(ctx, PD_ERR_IO, "%s: cannot open", path);
    int rc = PD_OK;
    hid_t d = H5Lexists(f, "partial", H5P_DEFAULT) > 0 ? H5Dopen2(f, "partial", H5P_DEFAULT) : -1;
    if (d < 0) rc = pd_error(ctx, PD_ERR_PARSE, "%s: not a pavedyn partial results file (no /partial)", path);
    if (!rc) {
        hid_t sp = H5Dget_space(d);
        hssize_t n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
        if (sp >= 0) H5Sclose(sp);
        unsigned char *p = n > 0 ? pd_malloc(ctx, (size_t)n) : NULL;
        if (!p) rc = n > 0 ? PD_ERR_NOMEM : pd_error(ctx, PD_ERR_PARSE, "%s: empty /partial", path);
        else if (H5Dread(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, p) < 0) {
            pd_free(ctx, p);
            rc = pd_error(ctx, PD_ERR_IO, "%s: reading /partial failed", path);
        } else {
            *data = p;
            *len = (size_t)n;
        }
    }
    if (d >= 0) H5Dclose(d);
    if (!rc && meta) {
        memset(meta, 0, sizeof *meta);
        h5_read_attr_str(f, "kind", meta->kind, sizeof meta->kind);
        h5_read_attr_str(f, "study_file", meta->study_file, sizeof meta->study_file);
        h5_read_attr_str(f, "run_args", meta->run_args, sizeof meta->run_args);
    }
    H5Fclose(f);
    if (!rc) {
        pd_partial_info info;
        rc = pd_partial_read_range(ctx, *data, *len, &info, NULL);
        if (rc) {
            char msg[PD_ERRMSG_MAX];
            snprintf(msg, sizeof msg, "%s", pd_context_last_error(ctx));
            pd_free(ctx, *data);
            *data = NULL;
            *len = 0;
            rc = pd_error(ctx, rc, "%s: %.900s", path, msg);
        }
    }
    return rc;
}

void pd_partial_free_bytes(pd_context *ctx, unsigned char *data) { pd_free(ctx, data); }

pd_status pd_partial_read_row_files(pd_context *ctx, const char *path, char **text)
{
    if (!ctx || !path || !text) return pd_error(ctx, PD_ERR_INVALID, "pd_partial_read_row_files: NULL argument");
    *text = NULL;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) return pd_error(ctx, PD_ERR_IO, "%s: cannot open", path);
    int rc = PD_OK;
    if (H5Lexists(f, "row_files", H5P_DEFAULT) > 0) {
        hid_t d = H5Dopen2(f, "row_files", H5P_DEFAULT);
        hid_t t = d >= 0 ? H5Dget_type(d) : -1;
        size_t n = t >= 0 && H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t) ? H5Tget_size(t) : 0;
        char *buf = n ? pd_malloc(ctx, n + 1) : NULL;
        hid_t mt = buf ? H5Tcopy(H5T_C_S1) : -1;
        if (!n) rc = pd_error(ctx, PD_ERR_PARSE, "%s: /row_files is no text", path);
        else if (!buf) rc = PD_ERR_NOMEM;
        else if (mt < 0 || H5Tset_size(mt, n) < 0 || H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
            rc = pd_error(ctx, PD_ERR_IO, "%s: reading /row_files failed", path);
        if (!rc) {
            buf[n] = '\0';
            *text = buf;
        } else {
            pd_free(ctx, buf);
        }
        if (mt >= 0) H5Tclose(mt);
        if (t >= 0) H5Tclose(t);
        if (d >= 0) H5Dclose(d);
    }
    H5Fclose(f);
    return rc;
}


pd_status pd_partial_add_rows_from(pd_partial *p, const unsigned char *data, size_t len)
{
    if (!p || !data) return PD_ERR_INVALID;
    header h;
    if (len < sizeof h + sizeof(uint64_t)) return pd_error(p->ctx, PD_ERR_PARSE, "partial results: too short");
    memcpy(&h, data, sizeof h);
    if (!h.has_rows) return pd_error(p->ctx, PD_ERR_INVALID, "partial results without rows");
    uint64_t rows_len;
    memcpy(&rows_len, data + sizeof h, sizeof rows_len);
    if (rows_len < sizeof(uint64_t) || rows_len > len - sizeof h - sizeof rows_len)
        return pd_error(p->ctx, PD_ERR_PARSE, "partial results: truncated rows");
    /* the batches without their terminator: the rows of this partial continue them */
    pd_bytes_put(&p->rows, data + sizeof h + sizeof rows_len, (size_t)rows_len - sizeof(uint64_t));
    return p->rows.bad ? PD_ERR_NOMEM : PD_OK;
}
