/* pavedyn — damage module internals shared by plan.c and accum.c (not installed). */
#ifndef PAVEDYN_DAMAGE_INTERNAL_H
#define PAVEDYN_DAMAGE_INTERNAL_H

#include "pavedyn/damage.h"
#include "pd_internal.h"

/* One condition's static stress and standard-axle reference on the model at one numeric
 * factorization (pd_damage_plan_set_condition reuses it when the model has not changed since). */
#define PD_DAMAGE_COND_CACHE 8
typedef struct pd_damage_cond_entry {
    int used;
    unsigned tick;           /* last use (the least recently used entry is replaced) */
    pd_damage_condition c;
    size_t numeric;          /* the model's numeric factorization count it was solved at */
    double *s0;              /* [14 P]: s0b, s0t, s0b_aos, s0t_aos (3P each), s0pb, s0pt (P each) */
    double s0_max, std_damage, std_peak;
} pd_damage_cond_entry;

struct pd_damage_plan {
    pd_context *ctx;
    pd_damage_options opt;
    size_t P;              /* response points */
    size_t nq;             /* quantities per point in the influence rows: sx, sy, txy (+ w) */
    size_t R;              /* nq * P: length of one influence row */
    long *node;            /* [P] */
    double *px, *py;       /* [P] */
    int *region;           /* [P] 1..5 */
    size_t region_points[PD_DAMAGE_REGIONS];
    double x0, L;          /* middle slab start, slab length */
    size_t M;              /* model slabs */
    double ds;             /* force station spacing */
    size_t ns_slab;        /* force stations per slab (L / ds) */
    size_t refine;         /* influence stations per force station */
    double dsi;            /* influence station spacing = ds / refine */
    size_t stride;         /* force stations per vehicle step */
    double dstep;          /* vehicle step = stride ds */
    size_t n_st;           /* influence stations x = k dsi, k < n_st (= M ns_slab refine + 1) */
    double path_y[2];
    size_t nw;             /* wander offsets */
    double *A;             /* [nw][n_st][R]: axle influence = mean of the two wheel paths, per N of axle
                              force; row layout [q][p] (q = sx, sy, txy, w) */
    double *s0b, *s0t;     /* [3][P] condition stress bottom, top (SoA: sx[P], sy[P], txy[P]) */
    double *s0b_aos, *s0t_aos; /* [P][3] for the info struct */
    double *s0pb, *s0pt;   /* [P] major principal stress of the condition, bottom and top */
    double s0_max;
    int s0_antisym;        /* s0t == -s0b at every point and component (Kirchhoff: the slab module's
                              condition stress always is): the kernel takes one square root per
                              point for both surfaces (execute.c, row_kernel) */
    double mr;             /* modulus of rupture */
    double std_damage, std_peak;
    double t_plan;
    /* life loop (plan_update.c): the model the plan was made from (refresh reads it again) and how
     * often the influence functions were computed */
    pd_slab_model *model;
    size_t n_influence_builds;
    size_t model_numeric;  /* the model's numeric factorization count when the influence was built */
    /* conditions already solved on the model as it stands (plan_update.c, set_condition) */
    pd_damage_cond_entry *cond_cache; /* [PD_DAMAGE_COND_CACHE] */
    unsigned cond_tick;
};

/* plan.c pieces that pd_damage_plan_refresh / _set_condition re-run (buffers reused when present) */
pd_status pd_damage_build_influence(pd_slab_model *m, pd_damage_plan *p);
pd_status pd_damage_condition_stress(pd_slab_model *m, pd_damage_plan *p);
pd_status pd_damage_standard_axle(pd_damage_plan *p);

#endif
