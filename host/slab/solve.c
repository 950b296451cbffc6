/* pavedyn — slab model, solver stage: the CHOLMOD common block in the context,
 * analyze -> factorize per foundation contact state -> multi-RHS solve with a
 * backward-error check and one step of refinement (slab module).
 *
 * CHOLMOD (SuiteSparse 5.x): cholmod_analyze once per mesh (fill-reducing
 * ordering + symbolic factor), cholmod_factorize per foundation contact state
 * (supernodal LL'), cholmod_solve with many right-hand sides per call. The
 * common block lives in the context (created lazily, released with it).
 * CHOLMOD allocates through SuiteSparse_config (process-wide), not through the
 * context's hooks: pavedyn does not change that global.
 */
#include <math.h>
#include <string.h>

#include "slab_internal.h"

/* ---------------------------------------------------------------- CHOLMOD common in the context */

static void slab_cholmod_release(pd_context *ctx)
{
    cholmod_common *c = ctx->cholmod_common;
    if (c) {
        cholmod_finish(c);
        pd_free(ctx, c);
    }
    ctx->cholmod_common = NULL;
    ctx->cholmod_release = NULL;
}

cholmod_common *pd_slab_cholmod(pd_context *ctx)
{
    if (ctx->cholmod_common) return ctx->cholmod_common;
    cholmod_common *c = pd_malloc(ctx, sizeof *c);
    if (!c) return NULL;
    if (!cholmod_start(c)) {
        pd_free(ctx, c);
        pd_error(ctx, PD_ERR_CHOLMOD, "cholmod_start failed");
        return NULL;
    }
    c->print = 0;                        /* the library never prints */
    c->error_handler = NULL;
    c->supernodal = CHOLMOD_SUPERNODAL;  /* supernodal LL' (BLAS-3) */
    c->final_ll = 1;
    ctx->cholmod_common = c;
    ctx->cholmod_release = slab_cholmod_release;
    return c;
}

pd_status pd_slab_cholmod_fail(pd_context *ctx, cholmod_common *c, const char *what)
{
    if (c->status == CHOLMOD_OUT_OF_MEMORY)
        return pd_error(ctx, PD_ERR_NOMEM, "%s: CHOLMOD out of memory (status %d)", what, c->status);
    return pd_error(ctx, PD_ERR_CHOLMOD, "%s failed (CHOLMOD status %d)", what, c->status);
}

/* ---------------------------------------------------------------- factorization and solves */

pd_status pd_slab_factorize_contact(pd_slab_model *m, const unsigned char *contact)
{
    pd_context *ctx = m->ctx;
    cholmod_common *c = pd_slab_cholmod(ctx);
    if (!c) return PD_ERR_NOMEM;
    double *ax = m->a->x;
    for (size_t n = 0; n < m->n_nodes; n++) {
        size_t d = 3 * n;
        double k = (contact ? contact[n] : 1) && !pd_slab_is_fixed(m, (long)d) ? m->node_spring[n] : 0.0;
        ax[m->diag_pos[d]] = m->diag_base[d] + k;
        m->factor_contact[n] = contact ? contact[n] : 1;
    }
    m->factor_valid = 0;
    if (!m->l) {
        double t0 = pd_slab_now();
        m->l = cholmod_analyze(m->a, c);
        m->t_analyze = pd_slab_now() - t0;
        if (!m->l) return pd_slab_cholmod_fail(ctx, c, "cholmod_analyze");
        m->n_analyses++;
    }
    double t0 = pd_slab_now();
    int ok = cholmod_factorize(m->a, m->l, c);
    m->t_factorize = pd_slab_now() - t0;
    m->n_factorizations++;
    if (!ok || c->status < CHOLMOD_OK) return pd_slab_cholmod_fail(ctx, c, "cholmod_factorize");
    if (c->status == CHOLMOD_NOT_POSDEF || m->l->minor < m->l->n) {
        size_t col = m->l->minor;
        const int *perm = m->l->Perm;
        size_t orig = perm && col < m->l->n ? (size_t)perm[col] : col;
        size_t node = orig / 3;
        static const char *const DOFN[3] = { "w", "theta_x", "theta_y" };
        if (node < m->n_nodes)
            return pd_error(ctx, PD_ERR_NOT_POSDEF,
                            "stiffness matrix is not positive definite: CHOLMOD stopped at column %zu of %zu "
                            "(node %zu at x = %.4g m, y = %.4g m, DOF %s); the slab is not supported there "
                            "(voids, lift-off of a tensionless foundation, or k = 0?)",
                            col, (size_t)m->l->n, node, m->node_x[node], m->node_y[node], DOFN[orig % 3]);
        return pd_error(ctx, PD_ERR_NOT_POSDEF, "stiffness matrix is not positive definite (CHOLMOD column %zu)", col);
    }
    m->anorm_inf = cholmod_norm_sparse(m->a, 0, c);
    m->factor_valid = 1;
    return PD_OK;
}

pd_status pd_slab_model_factorize(pd_slab_model *m)
{
    if (!m) return PD_ERR_INVALID;
    if (m->factor_valid) {
        size_t n;
        for (n = 0; n < m->n_nodes; n++)
            if (!m->factor_contact[n]) break;
        if (n == m->n_nodes) return PD_OK;
    }
    return pd_slab_factorize_contact(m, NULL);
}

static double col_berr(size_t n, const double *r, const double *x, const double *b, double anorm)
{
    double rn = 0.0, xn = 0.0, bn = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (fabs(r[i]) > rn) rn = fabs(r[i]);
        if (fabs(x[i]) > xn) xn = fabs(x[i]);
        if (fabs(b[i]) > bn) bn = fabs(b[i]);
    }
    double den = anorm * xn + bn;
    return den > 0.0 ? rn / den : 0.0;
}

/* r = b - A x, all n x ncol column-major (0 when cholmod_sdmult failed). */
static int residual(const pd_slab_model *m, cholmod_common *c, const double *b, double *x, double *r, size_t ncol)
{
    size_t n = m->n_dof;
    memcpy(r, b, n * ncol * sizeof *r);
    cholmod_dense X = { n, ncol, n * ncol, n, x, NULL, CHOLMOD_REAL, CHOLMOD_DOUBLE };
    cholmod_dense R = { n, ncol, n * ncol, n, r, NULL, CHOLMOD_REAL, CHOLMOD_DOUBLE };
    double alpha[2] = { -1.0, 0.0 }, beta[2] = { 1.0, 0.0 };
    return cholmod_sdmult(m->a, 0, alpha, beta, &X, &R, c);
}

/* The solve with its check, touching neither the context nor the model (so that threads with
 * their own CHOLMOD common may run it on one model side by side): 0 or the failure in *fail. */
int pd_slab_solve_core(const pd_slab_model *m, cholmod_common *c, double *b, size_t ncol, double *x, double *r,
                       double *berr, pd_slab_solve_fail *fail)
{
    size_t n = m->n_dof;
    memset(fail, 0, sizeof *fail);
    if (m->fixed)
        for (size_t k = 0; k < ncol; k++)
            for (size_t i = 0; i < n; i++)
                if (m->fixed[i]) b[k * n + i] = 0.0;
    cholmod_dense B = { n, ncol, n * ncol, n, b, NULL, CHOLMOD_REAL, CHOLMOD_DOUBLE };
    cholmod_dense *X = cholmod_solve(CHOLMOD_A, m->l, &B, c);
    if (!X) {
        fail->what = "cholmod_solve";
        fail->cholmod_status = c->status;
        return 1;
    }
    memcpy(x, X->x, n * ncol * sizeof *x);
    cholmod_free_dense(&X, c);
    int ok = residual(m, c, b, x, r, ncol);
    double worst = 0.0;
    /* Backward error per column (Rigal & Gaches 1967, normwise):
     * |r|_inf / (|A|_inf |x|_inf + |b|_inf). One step of iterative refinement
     * when it exceeds 1e-13; fail above 1e-9. */
    for (size_t k = 0; k < ncol && ok; k++) {
        double e = col_berr(n, r + k * n, x + k * n, b + k * n, m->anorm_inf);
        if (e > worst) worst = e;
    }
    if (ok && worst > 1e-13) {
        cholmod_dense R = { n, ncol, n * ncol, n, r, NULL, CHOLMOD_REAL, CHOLMOD_DOUBLE };
        cholmod_dense *D = cholmod_solve(CHOLMOD_A, m->l, &R, c);
        if (!D) {
            fail->what = "cholmod_solve (refinement)";
            fail->cholmod_status = c->status;
            return 1;
        }
        const double *dx = D->x;
        for (size_t i = 0; i < n * ncol; i++) x[i] += dx[i];
        cholmod_free_dense(&D, c);
        ok = residual(m, c, b, x, r, ncol);
        worst = 0.0;
        for (size_t k = 0; k < ncol && ok; k++) {
            double e = col_berr(n, r + k * n, x + k * n, b + k * n, m->anorm_inf);
            if (e > worst) worst = e;
        }
    }
    if (!ok) {
        fail->what = "cholmod_sdmult";
        fail->cholmod_status = c->status;
        return 1;
    }
    if (berr) *berr = worst;
    if (!(worst <= 1e-9)) {
        fail->berr = worst;
        return 1;
    }
    return 0;
}

pd_status pd_slab_solve_report(pd_context *ctx, const pd_slab_solve_fail *fail)
{
    if (fail->what) {
        cholmod_common c;
        c.status = fail->cholmod_status;
        return pd_slab_cholmod_fail(ctx, &c, fail->what);
    }
    return pd_error(ctx, PD_ERR_NUMERIC, "solution check failed: backward error %.3g > 1e-9 after refinement",
                    fail->berr);
}

pd_status pd_slab_solve_multi(pd_slab_model *m, double *b, size_t ncol, double *x, double *berr)
{
    pd_context *ctx = m->ctx;
    if (!m->factor_valid) return pd_error(ctx, PD_ERR_INVALID, "internal: solve without a valid factorization");
    cholmod_common *c = pd_slab_cholmod(ctx);
    if (!c) return PD_ERR_NOMEM;
    double *r = pd_malloc(ctx, m->n_dof * ncol * sizeof *r);
    if (!r) return PD_ERR_NOMEM;
    pd_slab_solve_fail fail;
    double worst = 0.0;
    int bad = pd_slab_solve_core(m, c, b, ncol, x, r, &worst, &fail);
    pd_free(ctx, r);
    if (berr && (!bad || !fail.what)) *berr = worst;
    return bad ? pd_slab_solve_report(ctx, &fail) : PD_OK;
}
