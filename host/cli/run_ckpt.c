/* pavedyn CLI — checkpoints of `pavedyn run` with row files, and their resume (command-line tool;
 * issue 11, docs/batch.md "Checkpoint and resume").
 *
 * Cost per checkpoint: the rows of the interval since the last one, written once into a new row
 * file, plus the state (accumulators: bounded by the histograms, not by the run length) and the
 * index (one line per row file) rewritten in FILE. The process keeps in memory only the rows since
 * the last checkpoint. Order of a checkpoint at realization `next`:
 *   1. FILE.rows.LAST-NEXT: temporary, fsync, rename (pd_outfile), then fsync of the folder;
 *   2. FILE: temporary with the state of [0, next) and the index listing 1., fsync, rename.
 * A kill before 1.'s rename leaves a temporary (removed by the next run as a dead process's); one
 * between 1. and 2. leaves a complete row file that FILE does not list: FILE stays the previous,
 * complete checkpoint, and the next run with --checkpoint FILE removes the unlisted file. A resume
 * reads only the files FILE lists, each checked for its range, identity, length and hash.
 */
/* realpath(3) (X/Open) */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "cli.h"
#include "run_ckpt.h"

#define ROWS_KIND "checkpoint_rows"

static void list_free(pd_ck_list *l)
{
    for (size_t k = 0; k < l->n; k++) free(l->e[k].path);
    free(l->e);
    memset(l, 0, sizeof *l);
}

static int list_push(pd_ck_list *l, uint64_t first, uint64_t next, uint64_t bytes, uint64_t hash, const char *path)
{
    if (l->n == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 16;
        pd_ck_entry *q = realloc(l->e, nc * sizeof *q);
        if (!q) return PD_ERR_NOMEM;
        l->e = q;
        l->cap = nc;
    }
    char *p = strdup(path);
    if (!p) return PD_ERR_NOMEM;
    l->e[l->n++] = (pd_ck_entry){ first, next, bytes, hash, p };
    return PD_OK;
}

/* path's folder (realpath) and name; -1 when the folder cannot be resolved (errno set). */
static int split_path(const char *path, char *dir, size_t dlen, char *base, size_t blen)
{
    const char *slash = strrchr(path, '/');
    char d[PATH_MAX];
    if (!slash) snprintf(d, sizeof d, ".");
    else if (slash == path) snprintf(d, sizeof d, "/");
    else snprintf(d, sizeof d, "%.*s", (int)(slash - path), path);
    snprintf(base, blen, "%s", slash ? slash + 1 : path);
    char r[PATH_MAX];
    if (!realpath(d, r)) return -1;
    if (strlen(r) >= dlen) {
        errno = ENAMETOOLONG;
        return -1;
    }
    snprintf(dir, dlen, "%s", r);
    return 0;
}

/* Make the renames in dir durable (their order is what a crash must keep). Best effort. */
static void sync_dir(const char *dir)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

/* Read the row file of entry e and check it against the entry and the study: 0 with its bytes, or
 * an exit code (2: refused, 1: out of memory) with the reason in err. */
static int read_row_file(pd_context *ctx, const pd_study *s, const pd_ck_entry *e, unsigned char **bytes, size_t *len,
                         char *err, size_t errlen)
{
    *bytes = NULL;
    *len = 0;
    pd_partial_meta meta;
    int rc = pd_partial_read_file(ctx, e->path, bytes, len, &meta);
    if (rc) {
        snprintf(err, errlen, "%.900s", pd_context_last_error(ctx));
        return rc == PD_ERR_NOMEM ? PD_EXIT_FAIL : PD_EXIT_INPUT;
    }
    pd_partial_info pi;
    int code = PD_EXIT_INPUT;
    if (strcmp(meta.kind, ROWS_KIND) != 0)
        snprintf(err, errlen, "%s: a %s, not a row file of a checkpoint", e->path, meta.kind[0] ? meta.kind : "file of unknown kind");
    else if (pd_partial_read_info(ctx, *bytes, *len, &pi) || pd_partial_check(ctx, s, &pi, e->path))
        snprintf(err, errlen, "%.900s", pd_context_last_error(ctx));
    else if (pi.has_state || !pi.has_rows)
        snprintf(err, errlen, "%s: not a row file of a checkpoint (it holds accumulators)", e->path);
    else if (pi.first != e->first || pi.next != e->next)
        snprintf(err, errlen, "%s holds realizations [%llu, %llu), the checkpoint lists it for [%llu, %llu)", e->path,
                 (unsigned long long)pi.first, (unsigned long long)pi.next, (unsigned long long)e->first,
                 (unsigned long long)e->next);
    else if ((uint64_t)*len != e->bytes)
        snprintf(err, errlen, "%s: %llu bytes of rows, the checkpoint recorded %llu (truncated or replaced)", e->path,
                 (unsigned long long)*len, (unsigned long long)e->bytes);
    else if (pd_partial_hash(*bytes, *len) != e->hash)
        snprintf(err, errlen, "%s: its content differs from the checkpoint's record (hash %016llx, recorded %016llx)",
                 e->path, (unsigned long long)pd_partial_hash(*bytes, *len), (unsigned long long)e->hash);
    else
        code = PD_EXIT_OK;
    if (code) {
        pd_partial_free_bytes(ctx, *bytes);
        *bytes = NULL;
        *len = 0;
    }
    return code;
}

/* The index text: one line per row file, "FIRST NEXT BYTES HASH NAME" (hash in hex; NAME relative to
 * the checkpoint's folder when the file is there, else absolute). */
static int parse_index(const char *text, const char *dir, pd_ck_list *l, int *bad_line)
{
    int line = 0;
    for (const char *p = text; p && *p;) {
        const char *eol = strchr(p, '\n');
        size_t n = eol ? (size_t)(eol - p) : strlen(p);
        line++;
        char buf[PATH_MAX + 128], path[2 * PATH_MAX + 2];
        if (n >= sizeof buf) {
            *bad_line = line;
            return PD_ERR_PARSE;
        }
        memcpy(buf, p, n);
        buf[n] = '\0';
        unsigned long long a, b, len, h;
        int at = 0;
        if (sscanf(buf, "%llu %llu %llu %16llx %n", &a, &b, &len, &h, &at) != 4 || at <= 0 || !buf[at] || a >= b) {
            *bad_line = line;
            return PD_ERR_PARSE;
        }
        const char *name = buf + at;
        if (name[0] == '/') snprintf(path, sizeof path, "%s", name);
        else snprintf(path, sizeof path, "%s/%s", dir, name);
        int rc = list_push(l, a, b, len, h, path);
        if (rc) return rc;
        p = eol ? eol + 1 : NULL;
    }
    return PD_OK;
}

int pd_run_resume_load(pd_context *ctx, const pd_study *s, const char *path, pd_run_resume *r)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    pd_partial_meta meta;
    int rc = pd_partial_read_file(ctx, path, &r->bytes, &r->len, &meta);
    if (!rc) rc = pd_partial_read_info(ctx, r->bytes, r->len, &r->info);
    if (rc) return pd_cli_fail(rc == PD_ERR_NOMEM ? PD_EXIT_FAIL : PD_EXIT_INPUT, "run", "--resume: %s", pd_context_last_error(ctx));
    if (strcmp(meta.kind, "checkpoint") != 0)
        return pd_cli_fail(PD_EXIT_INPUT, "run", "--resume %s: a %s, not a checkpoint of pavedyn run --checkpoint", path,
                           meta.kind[0] ? meta.kind : "file of unknown kind");
    char what[1200];
    snprintf(what, sizeof what, "checkpoint %s", path);
    if (pd_partial_check(ctx, s, &r->info, what)) return pd_cli_fail(PD_EXIT_INPUT, "run", "--resume: %s", pd_context_last_error(ctx));
    if (r->info.first != 0 || r->info.next > (uint64_t)s->realizations || !r->info.has_state)
        return pd_cli_fail(PD_EXIT_INPUT, "run", "--resume %s: realizations [%llu, %llu) do not start this run", path,
                           (unsigned long long)r->info.first, (unsigned long long)r->info.next);
    char *index = NULL;
    rc = pd_partial_read_row_files(ctx, path, &index);
    if (rc) return pd_cli_fail(rc == PD_ERR_NOMEM ? PD_EXIT_FAIL : PD_EXIT_INPUT, "run", "--resume: %s", pd_context_last_error(ctx));
    char dir[PATH_MAX], base[PATH_MAX];
    int bad_line = 0;
    if (split_path(path, dir, sizeof dir, base, sizeof base)) rc = PD_ERR_IO;
    else if (index) rc = parse_index(index, dir, &r->rows, &bad_line);
    pd_partial_free_bytes(ctx, (unsigned char *)index);
    if (rc == PD_ERR_NOMEM) return pd_cli_fail(PD_EXIT_FAIL, "run", "out of memory");
    if (rc == PD_ERR_IO) return pd_cli_fail(PD_EXIT_INPUT, "run", "--resume %s: its folder: %s", path, strerror(errno));
    if (rc) return pd_cli_fail(PD_EXIT_INPUT, "run", "--resume %s: corrupt index of row files (/row_files line %d)", path, bad_line);
    /* the rows of [0, next) in order: in the checkpoint itself (none) or in its row files */
    uint64_t at = r->info.has_rows ? r->info.next : 0;
    for (size_t k = 0; k < r->rows.n; k++) {
        const pd_ck_entry *e = &r->rows.e[k];
        if (e->first != at)
            return pd_cli_fail(PD_EXIT_INPUT, "run", "--resume %s: its row files %s realizations [%llu, %llu) (at %s)", path,
                               e->first > at ? "leave out" : "repeat", (unsigned long long)(e->first > at ? at : e->first),
                               (unsigned long long)(e->first > at ? e->first : at), e->path);
        at = e->next;
    }
    if (at != r->info.next)
        return pd_cli_fail(PD_EXIT_INPUT, "run", "--resume %s: its row files hold realizations [0, %llu), the checkpoint [0, %llu)",
                           path, (unsigned long long)at, (unsigned long long)r->info.next);
    /* every row file before anything is written */
    for (size_t k = 0; k < r->rows.n; k++) {
        unsigned char *b = NULL;
        size_t n = 0;
        char err[1400];
        int code = read_row_file(ctx, s, &r->rows.e[k], &b, &n, err, sizeof err);
        pd_partial_free_bytes(ctx, b);
        if (code) return pd_cli_fail(code, "run", "--resume %s: row file %s", path, err);
    }
    return PD_EXIT_OK;
}

pd_status pd_run_resume_apply(pd_context *ctx, pd_run_resume *r, pd_fleet_stats *st, pd_fleet_damage **d,
                              pd_fleet_blocks **b, int n, pd_results *res, char *err, size_t errlen)
{
    int rc = pd_partial_merge_n(ctx, r->bytes, r->len, st, d, b, n, r->info.has_rows ? res : NULL);
    for (size_t k = 0; k < r->rows.n && !rc; k++) {
        const pd_ck_entry *e = &r->rows.e[k];
        unsigned char *bytes = NULL;
        size_t len = 0;
        /* read again (the check held one file at a time): a file changed since is refused too */
        rc = pd_partial_read_file(ctx, e->path, &bytes, &len, NULL);
        if (!rc && ((uint64_t)len != e->bytes || pd_partial_hash(bytes, len) != e->hash)) {
            snprintf(err, errlen, "--resume %s: row file %s changed since it was checked", r->path, e->path);
            rc = PD_ERR_PARSE;
        }
        if (!rc) rc = pd_partial_append_rows(ctx, bytes, len, d, n, res);
        pd_partial_free_bytes(ctx, bytes);
    }
    return rc;
}

void pd_run_resume_free(pd_context *ctx, pd_run_resume *r)
{
    pd_partial_free_bytes(ctx, r->bytes);
    r->bytes = NULL;
    list_free(&r->rows);
}

/* NAME is BASE.rows.A-B or a temporary of one (BASE.rows.A-B.tmp.PID: *pid set, else 0). */
static int is_row_file(const char *name, const char *base, long *pid)
{
    size_t nb = strlen(base);
    *pid = 0;
    if (strncmp(name, base, nb) != 0 || strncmp(name + nb, ".rows.", 6) != 0) return 0;
    const char *p = name + nb + 6;
    char *end;
    strtoull(p, &end, 10);
    if (end == p || *end != '-') return 0;
    p = end + 1;
    strtoull(p, &end, 10);
    if (end == p) return 0;
    if (!*end) return 1;
    if (strncmp(end, ".tmp.", 5) != 0) return 0;
    p = end + 5;
    long v = strtol(p, &end, 10);
    if (end == p || *end || v <= 0) return 0;
    *pid = v;
    return 1;
}

pd_status pd_run_ckpt_begin(pd_context *ctx, const char *path, const pd_run_resume *from, pd_run_ckpt *ck, size_t *removed,
                            char *err, size_t errlen)
{
    memset(ck, 0, sizeof *ck);
    ck->path = path;
    *removed = 0;
    if (split_path(path, ck->dir, sizeof ck->dir, ck->base, sizeof ck->base) || !ck->base[0]) {
        snprintf(err, errlen, "--checkpoint %s: %s", path, ck->base[0] ? strerror(errno) : "no file name");
        return PD_ERR_IO;
    }
    /* FILE is replaced by rename at every checkpoint: a directory (or a device, a FIFO) in its place
     * would fail only at the first checkpoint, mid-run; refuse it before anything runs */
    struct stat sb;
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        snprintf(err, errlen, "--checkpoint %s: %s, not a file", path, S_ISDIR(sb.st_mode) ? "a directory" : "exists");
        return PD_ERR_INVALID;
    }
    char lock[PATH_MAX + 600];
    snprintf(lock, sizeof lock, "%s/%s.lock", ck->dir, ck->base);
    int rc = pd_outlock_acquire(ctx, lock, &ck->lock);
    if (rc) return rc;
    for (size_t k = 0; from && k < from->rows.n && !rc; k++) {
        const pd_ck_entry *e = &from->rows.e[k];
        rc = list_push(&ck->rows, e->first, e->next, e->bytes, e->hash, e->path);
    }
    ck->last = from ? from->info.next : 0;
    if (rc) return rc;
    /* stale row files of FILE: listed by no checkpoint this run continues, or temporaries of the dead */
    DIR *dp = opendir(ck->dir);
    if (!dp) return PD_OK;
    for (struct dirent *de; (de = readdir(dp));) {
        long pid = 0;
        if (!is_row_file(de->d_name, ck->base, &pid)) continue;
        char full[PATH_MAX + 600];
        snprintf(full, sizeof full, "%s/%s", ck->dir, de->d_name);
        if (pid > 0) {
            if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* a live process's */
        } else {
            int listed = 0;
            for (size_t k = 0; k < ck->rows.n && !listed; k++) listed = strcmp(ck->rows.e[k].path, full) == 0;
            if (listed) continue;
        }
        if (unlink(full) == 0) (*removed)++;
    }
    closedir(dp);
    return PD_OK;
}

pd_status pd_run_ckpt_rows(pd_context *ctx, pd_run_ckpt *ck, const unsigned char *bytes, size_t len, uint64_t next)
{
    char path[PATH_MAX + 600];
    snprintf(path, sizeof path, "%s/%s.rows.%llu-%llu", ck->dir, ck->base, (unsigned long long)ck->last,
             (unsigned long long)next);
    pd_partial_meta meta;
    memset(&meta, 0, sizeof meta);
    snprintf(meta.kind, sizeof meta.kind, ROWS_KIND);
    int rc = pd_partial_write_file(ctx, path, bytes, len, &meta);
    if (rc) return rc;
    sync_dir(ck->dir); /* the row file's rename before the checkpoint's that lists it */
    rc = list_push(&ck->rows, ck->last, next, (uint64_t)len, pd_partial_hash(bytes, len), path);
    if (rc) {
        unlink(path);
        return rc;
    }
    ck->last = next;
    ck->bytes_written += len;
    return PD_OK;
}

pd_status pd_run_ckpt_commit(pd_context *ctx, pd_run_ckpt *ck, const unsigned char *bytes, size_t len)
{
    size_t dl = strlen(ck->dir), cap = 64 + ck->rows.n * 96;
    for (size_t k = 0; k < ck->rows.n; k++) cap += strlen(ck->rows.e[k].path);
    char *idx = malloc(cap);
    if (!idx) return PD_ERR_NOMEM;
    size_t at = 0;
    idx[0] = '\0';
    for (size_t k = 0; k < ck->rows.n; k++) {
        const pd_ck_entry *e = &ck->rows.e[k];
        /* a file in the checkpoint's folder by its name (the folder may move), others absolute */
        const char *name = strncmp(e->path, ck->dir, dl) == 0 && e->path[dl] == '/' && !strchr(e->path + dl + 1, '/')
                               ? e->path + dl + 1
                               : e->path;
        at += (size_t)snprintf(idx + at, cap - at, "%llu %llu %llu %016llx %s\n", (unsigned long long)e->first,
                               (unsigned long long)e->next, (unsigned long long)e->bytes, (unsigned long long)e->hash, name);
    }
    pd_partial_meta meta;
    memset(&meta, 0, sizeof meta);
    snprintf(meta.kind, sizeof meta.kind, "checkpoint");
    int rc = pd_partial_write_checkpoint(ctx, ck->path, bytes, len, &meta, idx);
    free(idx);
    if (!rc) {
        sync_dir(ck->dir);
        ck->bytes_written += len + at;
    }
    return rc;
}

void pd_run_ckpt_end(pd_run_ckpt *ck, int done)
{
    if (done && ck->lock) {
        /* the outputs hold every row: FILE first (a kill after it leaves unlisted row files, which
         * the next run with --checkpoint FILE removes), then the row files named after FILE; those
         * of another checkpoint this run resumed stay with it */
        char full[PATH_MAX + 600];
        snprintf(full, sizeof full, "%s/%s", ck->dir, ck->base);
        unlink(full);
        sync_dir(ck->dir);
        size_t dl = strlen(ck->dir);
        for (size_t k = 0; k < ck->rows.n; k++) {
            const char *p = ck->rows.e[k].path;
            long pid;
            if (strncmp(p, ck->dir, dl) == 0 && p[dl] == '/' && is_row_file(p + dl + 1, ck->base, &pid) && pid == 0)
                unlink(p);
        }
        sync_dir(ck->dir);
    }
    pd_outlock_release(ck->lock);
    ck->lock = NULL;
    list_free(&ck->rows);
}
