/* pavedyn CLI — checkpoints of `pavedyn run` with row files (run_ckpt.c; issue 11, docs/batch.md
 * "Checkpoint and resume").
 *
 * A checkpoint FILE holds the accumulators of [0, next) without rows (partial results, has_rows 0)
 * and the index /row_files of the row files that hold the rows: one per checkpoint interval
 * [a, b), FILE.rows.A-B (partial results, rows only: pd_partial_finish_rows), each created once,
 * atomically, and never rewritten; the index records each one's range, length and content hash.
 * Only FILE is rewritten at each checkpoint (temporary + rename), after the interval's row file is
 * in place, so a kill at any moment leaves FILE and every file it lists complete. */
#ifndef PAVEDYN_CLI_RUN_CKPT_H
#define PAVEDYN_CLI_RUN_CKPT_H

#include <stddef.h>
#include <stdint.h>
#include "pavedyn/pavedyn.h"

/* One row file of a checkpoint: realizations [first, next), its /partial's length and FNV-1a 64
 * (pd_partial_hash), its path (its folder resolved by realpath). */
typedef struct pd_ck_entry {
    uint64_t first, next, bytes, hash;
    char *path;
} pd_ck_entry;

typedef struct pd_ck_list {
    size_t n, cap;
    pd_ck_entry *e;
} pd_ck_list;

/* --resume FILE, read and checked. */
typedef struct pd_run_resume {
    const char *path;
    unsigned char *bytes; /* the checkpoint's partial results (the state of [0, next)) */
    size_t len;
    pd_partial_info info;
    pd_ck_list rows; /* its row files in index order, each checked */
} pd_run_resume;

/* Read the checkpoint `path` and every row file it lists, and check them against the study s before
 * anything is written: a file that is no checkpoint, of another study, seed or build, row files that
 * do not cover [0, next) in order, a row file missing, truncated, of another range, study or build, or
 * whose content differs from the checkpoint's record. PD_EXIT_OK, or the exit code (2 for those,
 * 1 out of memory) with the message printed (naming the file). */
int pd_run_resume_load(pd_context *ctx, const pd_study *s, const char *path, pd_run_resume *r);
/* Merge the checkpoint's accumulators (d[k], b[k]: pavement k's, k < n) and append the rows of every
 * row file to res in index order (each read again and its hash checked again: a file changed since
 * the check fails with its message in err, else the context has it). */
pd_status pd_run_resume_apply(pd_context *ctx, pd_run_resume *r, pd_fleet_stats *st, pd_fleet_damage **d,
                              pd_fleet_blocks **b, int n, pd_results *res, char *err, size_t errlen);
void pd_run_resume_free(pd_context *ctx, pd_run_resume *r);

/* --checkpoint FILE of a running process. */
typedef struct pd_run_ckpt {
    const char *path;
    char dir[1024];   /* realpath of FILE's folder */
    char base[512];   /* FILE's name */
    pd_ck_list rows;  /* the row files of [0, last): a resumed checkpoint's, then this run's */
    uint64_t last;    /* the first realization whose rows are in no row file yet */
    pd_outlock *lock; /* FILE.lock: one process writes FILE at a time */
    uint64_t bytes_written; /* row files and checkpoints written by this process */
} pd_run_ckpt;

/* Take FILE.lock (PD_ERR_BUSY while another process checkpoints into FILE), start from the resumed
 * checkpoint `from` (NULL: none; its row files are kept and listed again), and remove the stale files
 * named FILE.rows.* that no such checkpoint lists: row files of an interval whose checkpoint a kill
 * never wrote, and temporaries of dead processes (*removed counts them). A folder that cannot be
 * resolved: PD_ERR_IO with the message in err; else the context has it. */
pd_status pd_run_ckpt_begin(pd_context *ctx, const char *path, const pd_run_resume *from, pd_run_ckpt *ck,
                            size_t *removed, char *err, size_t errlen);
/* The rows of [ck->last, next) (encoded by pd_partial_finish_rows) into the new row file
 * FILE.rows.LAST-NEXT (atomic), listed from now on. */
pd_status pd_run_ckpt_rows(pd_context *ctx, pd_run_ckpt *ck, const unsigned char *bytes, size_t len, uint64_t next);
/* FILE rewritten atomically: the state of [0, next) (encoded without rows) and the index. */
pd_status pd_run_ckpt_commit(pd_context *ctx, pd_run_ckpt *ck, const unsigned char *bytes, size_t len);
/* The end of the run: done = 1 (the outputs are committed) removes FILE, then the row files named
 * after it; done = 0 keeps them (the run can be resumed). Releases the lock, frees the list. */
void pd_run_ckpt_end(pd_run_ckpt *ck, int done);

#endif
