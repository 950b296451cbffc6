/* pavedyn — a damage plan follows its model through the pavement life (damage module; issue 10).
 *
 * pd_damage_plan_refresh: after pd_slab_model_update the influence functions and the condition's
 * static stress belong to the old model; they are computed again on the refactorized model into
 * the plan's own buffers (same response points, stations and wander grid: the mesh did not
 * change), and the standard axle's damage follows. The values are those of a fresh
 * pd_damage_plan_create on the updated model (same code path). When the model has not been
 * refactorized since the influence was built (nothing changed), refresh does nothing.
 *
 * pd_damage_plan_set_condition: the full-contact Winkler model is linear, so the influence
 * functions (the response to a unit load) do not depend on the environmental condition (thermal
 * gradient (4.7b), moisture warping (4.19), self-weight), which enters the histories only as the
 * static stress S0 (4.32, docs/damage.md). Switching the condition re-solves S0 (one static
 * solve on the existing factor) and the standard axle's damage, nothing else. The plan keeps the
 * last PD_DAMAGE_COND_CACHE conditions it solved, each with the model's numeric factorization
 * count: a condition set again on an unchanged model (the life loop's seasons repeat their day and
 * night conditions every year) copies the stored S0 and standard axle back instead of solving
 * again: the same values bit for bit (the same solve on the same factor gave them). Only solves
 * that left the model's factorization as it was are stored (a tensionless foundation refactorizes).
 */
#include <math.h>
#include <string.h>

#include "damage_internal.h"

pd_status pd_damage_plan_refresh(pd_damage_plan *p)
{
    if (!p || !p->model) return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "pd_damage_plan_refresh: no plan/model");
    pd_slab_model *m = p->model;
    const pd_pavement *pav = pd_slab_model_pavement(m);
    if (pav->rupture_pa != p->mr)
        return pd_error(p->ctx, PD_ERR_INVALID, "pd_damage_plan_refresh: the model's pavement changed");
    /* every change of the model (pd_slab_model_update) refactorizes it: an unchanged count means
     * the plan is current (a tensionless static solve also refactorizes: then it recomputes) */
    size_t numeric = 0;
    pd_slab_model_factor_counts(m, &numeric, NULL);
    if (p->n_influence_builds > 0 && numeric == p->model_numeric) return PD_OK;
    int rc = pd_damage_build_influence(m, p);
    if (rc == PD_OK) rc = pd_damage_condition_stress(m, p);
    if (rc == PD_OK) rc = pd_damage_standard_axle(p);
    return rc;
}

static int same_condition(const pd_damage_condition *a, const pd_damage_condition *b)
{
    return a->gradient_k_per_m == b->gradient_k_per_m && a->warping == b->warping && a->self_weight == b->self_weight;
}

/* the plan's condition arrays <-> a cache entry (to = 1: into the entry) */
static void cond_copy(pd_damage_plan *p, pd_damage_cond_entry *e, int to)
{
    size_t P = p->P;
    double *arr[6] = { p->s0b, p->s0t, p->s0b_aos, p->s0t_aos, p->s0pb, p->s0pt };
    size_t len[6] = { 3 * P, 3 * P, 3 * P, 3 * P, P, P }, off = 0;
    for (int k = 0; k < 6; k++) {
        if (to) memcpy(e->s0 + off, arr[k], len[k] * sizeof(double));
        else memcpy(arr[k], e->s0 + off, len[k] * sizeof(double));
        off += len[k];
    }
    if (to) {
        e->s0_max = p->s0_max;
        e->std_damage = p->std_damage;
        e->std_peak = p->std_peak;
    } else {
        p->s0_max = e->s0_max;
        p->std_damage = e->std_damage;
        p->std_peak = e->std_peak;
    }
}

pd_status pd_damage_plan_set_condition(pd_damage_plan *p, const pd_damage_condition *c)
{
    if (!p || !c || !p->model)
        return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "pd_damage_plan_set_condition: NULL argument");
    if (!isfinite(c->gradient_k_per_m))
        return pd_error(p->ctx, PD_ERR_INVALID, "damage: the condition's gradient must be finite");
    size_t numeric = 0;
    pd_slab_model_factor_counts(p->model, &numeric, NULL);
    if (!p->cond_cache) {
        p->cond_cache = pd_calloc(p->ctx, PD_DAMAGE_COND_CACHE, sizeof *p->cond_cache);
        if (!p->cond_cache) return PD_ERR_NOMEM;
    }
    pd_damage_cond_entry *hit = NULL, *lru = &p->cond_cache[0];
    for (int k = 0; k < PD_DAMAGE_COND_CACHE; k++) {
        pd_damage_cond_entry *e = &p->cond_cache[k];
        if (e->used && e->numeric == numeric && same_condition(&e->c, c)) hit = e;
        if (!e->used || (lru->used && e->tick < lru->tick)) lru = e;
    }
    /* the influence built on this very factorization (refresh done): the stored values stand */
    if (hit && p->model_numeric == numeric) {
        p->opt.condition = *c;
        cond_copy(p, hit, 0);
        hit->tick = ++p->cond_tick;
        return PD_OK;
    }
    pd_damage_condition old = p->opt.condition;
    p->opt.condition = *c;
    int rc = pd_damage_condition_stress(p->model, p);
    if (rc == PD_OK) rc = pd_damage_standard_axle(p);
    if (rc) {
        /* keep the plan consistent: back to the old condition */
        p->opt.condition = old;
        if (pd_damage_condition_stress(p->model, p) == PD_OK) pd_damage_standard_axle(p);
        return rc;
    }
    size_t after = 0;
    pd_slab_model_factor_counts(p->model, &after, NULL);
    if (after == numeric && p->model_numeric == numeric) {
        if (!lru->s0) lru->s0 = pd_malloc(p->ctx, 14 * p->P * sizeof(double));
        if (!lru->s0) return PD_ERR_NOMEM;
        lru->used = 1;
        lru->c = *c;
        lru->numeric = numeric;
        lru->tick = ++p->cond_tick;
        cond_copy(p, lru, 1);
    }
    return rc;
}

pd_status pd_damage_point_node(const pd_damage_plan *p, size_t point, size_t *node)
{
    if (!p || !node || point >= p->P)
        return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "pd_damage_point_node: no response point %zu", point);
    *node = (size_t)p->node[point];
    return PD_OK;
}

size_t pd_damage_plan_influence_builds(const pd_damage_plan *p) { return p ? p->n_influence_builds : 0; }

pd_status pd_damage_point_sr_max(const pd_damage_plan *p, pd_damage_workspace *w, const pd_damage_batch *b, int which,
                                 double *sr_max)
{
    if (!p || !w || !b || !sr_max || (which != 0 && which != 1))
        return pd_error(p ? p->ctx : NULL, PD_ERR_INVALID, "pd_damage_point_sr_max: bad argument");
    if (which == 0 && !b->forces_n)
        return pd_error(p->ctx, PD_ERR_INVALID, "pd_damage_point_sr_max: dynamic SR needs the batch's forces");
    if (b->slabs < p->M) return pd_error(p->ctx, PD_ERR_INVALID, "pd_damage_point_sr_max: fewer slabs than the model");
    size_t K = pd_damage_history_steps(p, b), P = p->P;
    if (K == 0) return pd_error(p->ctx, PD_ERR_INVALID, "pd_damage_point_sr_max: the batch does not fit the plan");
    double *pb = pd_malloc(p->ctx, 2 * K * P * sizeof *pb);
    if (!pb) return PD_ERR_NOMEM;
    double *pt = pb + K * P;
    long npass = which == 0 ? (long)(b->slabs - p->M) + 1 : 1;
    int rc = PD_OK;
    for (size_t h = 0; h < b->n && rc == PD_OK; h++)
        for (long s = 0; s < npass && rc == PD_OK; s++) {
            rc = pd_damage_history(p, w, b, h, which == 0 ? s : -1, NULL, NULL, pb, pt, NULL);
            for (size_t k = 0; k < K && rc == PD_OK; k++)
                for (size_t q = 0; q < P; q++) {
                    /* (4.11) SR = sigma_1 / MR, the worse surface */
                    double sr = fmax(pb[k * P + q], pt[k * P + q]) / p->mr;
                    if (sr > sr_max[q]) sr_max[q] = sr;
                }
        }
    pd_free(p->ctx, pb);
    return rc;
}
