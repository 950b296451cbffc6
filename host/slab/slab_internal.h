/* pavedyn — slab module internals: model layout, element kernels, CHOLMOD
 * wrapper (slab module; not installed). White-box tests include this file. */
#ifndef PAVEDYN_SLAB_INTERNAL_H
#define PAVEDYN_SLAB_INTERNAL_H

#include <stddef.h>

#include <cholmod.h>

#include "pavedyn/slab.h"
#include "pd_internal.h"

#define PD_SLAB_NDOF 3 /* per node: w, theta_x = dw/dy, theta_y = -dw/dx */

/* ---------------------------------------------------------------- element kernels (element.c) */

/* Constant data of the 12-DOF non-conforming rectangle (Adini-Clough-Melosh;
 * Zienkiewicz 1977 [thesis ref. 17], sec. 10.3): q = inverse of the matrix that
 * maps the 12 polynomial coefficients to the scaled nodal DOFs. */
typedef struct pd_acm_ref {
    double q[12][12];
} pd_acm_ref;

pd_status pd_acm_ref_init(pd_acm_ref *ref);

/* Material of one strip: bending rigidities D (3x3, N*m), the plane-stress
 * matrix C (3x3, Pa) of (4.3)-(4.5), thickness h, the thermal moment per unit
 * gradient m_t (N*m/m per K/m; R_T = g int B^T m_t dA) and weight per area. */
typedef struct pd_slab_material {
    double d[3][3];
    double c[3][3];
    double h_m;
    double ex_pa, ey_pa, mux, muy;
    double mt[3];
    double weight_pa; /* rho g h */
} pd_slab_material;

void pd_slab_material_init(const pd_pavement *pav, int strip, pd_slab_material *mat);

/* Shape functions N[12] (deflection) at natural point (xi, eta) of an element
 * of half sizes ha (x) and hb (y). */
void pd_acm_shape(const pd_acm_ref *ref, double ha, double hb, double xi, double eta, double n[12]);
/* Curvature matrix B (3x12): kappa = -(w_xx, w_yy, 2 w_xy) = B u. */
void pd_acm_bmatrix(const pd_acm_ref *ref, double ha, double hb, double xi, double eta, double b[3][12]);
/* Element stiffness (12x12, row-major) of an element of half sizes ha, hb. */
void pd_acm_stiffness(const pd_acm_ref *ref, double ha, double hb, const double d[3][3], double k[144]);
/* Consistent load of a uniform pressure p on the natural sub-rectangle
 * [xi0, xi1] x [eta0, eta1] of the element (4.7c): f += p int N^T dA. */
void pd_acm_pressure_load(const pd_acm_ref *ref, double ha, double hb, double xi0, double xi1, double eta0,
                          double eta1, double p, double f[12]);
/* Initial-stress load of a uniform moment field m (4.7b): f += int B^T m dA. */
void pd_acm_moment_load(const pd_acm_ref *ref, double ha, double hb, const double m[3], double f[12]);

/* Dowel element (Fig. 4.51): one bar across a joint, condensed to 4x4 on
 * (w_a, phi_a, w_b, phi_b) where phi = dw/ds is the slope along the bar axis s
 * (from slab a to slab b). Embedded parts: semi-infinite beams on the elastic
 * support k_f = K d (Timoshenko & Lessels 1925; Friberg 1940); free span over
 * the joint opening: Timoshenko beam (shear coefficient of a solid circle,
 * Cowper 1966). k4 row-major. */
void pd_dowel_stiffness(const pd_joint *j, double k4[16]);


/* ---------------------------------------------------------------- model (model.c and its stages) */

typedef struct pd_slab_update_state pd_slab_update_state; /* update.c */

typedef struct pd_slab_part {
    int col, strip;       /* position in the slab grid */
    size_t nx, ny;        /* node lines */
    size_t node0, elem0;  /* first node and element */
    const double *xl;     /* [nx] node line x (points into model storage) */
    const double *yl;     /* [ny] */
} pd_slab_part;

typedef struct pd_slab_dowel {
    long node[4];  /* a1, a2 (slab a), b1, b2 (slab b) */
    double wgt[2]; /* interpolation weights along the joint (a1,b1) and (a2,b2) */
    int slope_dof; /* DOF index of the slope along the bar: 2 (theta_y) or 1 (theta_x) */
    double slope_sign; /* phi = sign * theta */
    double k4[16];
} pd_slab_dowel;
/* a dowel's global DOFs g and transformation tm (assemble.c; used again by update.c) */
void pd_slab_dowel_map(const pd_slab_dowel *dw, long g[8], double tm[4][8]);

typedef struct pd_slab_spring {
    long a, b;
    double k; /* N/m on w_a - w_b */
} pd_slab_spring;

typedef struct pd_slab_joint {
    int orientation;  /* 0 transverse (constant x), 1 longitudinal (constant y) */
    int type;
    double position_m;
    size_t n_pairs;
    long *node_a, *node_b; /* facing node pairs along the joint */
} pd_slab_joint;

struct pd_slab_model {
    pd_context *ctx;
    pd_pavement pav;
    pd_acm_ref ref;
    pd_slab_material mat[2];
    /* mesh */
    size_t n_cols, n_strips, n_parts;
    pd_slab_part *parts;        /* [n_parts], index strip * n_cols + col */
    double *xlines, *ylines;    /* storage for the node lines */
    double *col_x0;             /* [n_cols + 1] slab boundaries along x */
    double *strip_y0;           /* [n_strips + 1] strip boundaries along y */
    size_t n_nodes, n_elems, n_dof;
    double *node_x, *node_y;
    int *node_slab;
    double *node_area;          /* tributary area (m^2) */
    double *node_spring;        /* k * area (N/m), 0 in voids */
    int *elems;                 /* [n_elems][4] */
    int *elem_part;             /* [n_elems] */
    /* joints */
    size_t n_joints;
    pd_slab_joint *joints;
    size_t n_dowels, n_springs;
    pd_slab_dowel *dowels;
    pd_slab_spring *springs;
    /* constant load vectors */
    double *rhs_thermal;        /* [n_dof] per unit gradient (K/m) */
    double *rhs_weight;         /* [n_dof] self-weight */
    /* constraints (white-box tests): 1 = DOF fixed at zero */
    unsigned char *fixed;
    /* matrix and factor */
    cholmod_sparse *a;          /* lower triangle, sorted, with every diagonal entry */
    double *diag_base;          /* [n_dof] diagonal without foundation springs */
    size_t *diag_pos;           /* [n_dof] position of the diagonal entry in a->x */
    cholmod_factor *l;
    unsigned char *factor_contact; /* [n_nodes] contact state of the current factor */
    int factor_valid;
    double anorm_inf;           /* inf-norm of the matrix of the current factor */
    /* statistics */
    double t_assemble, t_analyze, t_factorize;
    size_t n_analyses, n_factorizations;
    /* model updates (update.c): E/E0 per element, NULL = all 1 (the stress recovery scales each
     * element's contribution by it); base values and the LTE cache of pd_slab_model_update */
    double *elem_scale;
    pd_slab_update_state *upd;
};

/* Release elem_scale and upd (update.c; pd_slab_model_destroy calls it). */
void pd_slab_update_release(pd_slab_model *m);

/* Mesh lines: an optional override used by the white-box tests (graded
 * meshes). xl[c] holds nx[c] increasing node lines of slab column c spanning
 * exactly [col_x0[c], col_x0[c+1]]; same for strips. NULL = uniform lines from
 * node_spacing. */
typedef struct pd_slab_mesh_lines {
    const double *const *xl;
    const size_t *nx;
    const double *const *yl;
    const size_t *ny;
} pd_slab_mesh_lines;

pd_status pd_slab_model_create_lines(pd_context *ctx, const pd_pavement *pav, const pd_slab_mesh_lines *lines,
                                     pd_slab_model **out);
/* Fix DOFs (homogeneous constraints) before the first factorization: mask
 * [n_dof], copied. Re-assembles the matrix. */
pd_status pd_slab_model_fix_dofs(pd_slab_model *m, const unsigned char *mask);

/* Stages of pd_slab_model_create_lines (model.c), in order; each fills its part
 * of a model whose pavement, materials and element basis are set, and returns
 * a pd_status (the caller destroys the half-built model on failure).
 * mesh.c: slab boundaries, node lines, parts, nodes, elements, areas, foundation springs. */
pd_status pd_slab_mesh_build(pd_slab_model *m, const pd_slab_mesh_lines *lines);
/* joints.c: the joints between the slabs and their springs / dowels. */
pd_status pd_slab_joints_build(pd_slab_model *m);
/* assemble.c: the lower triangle of K (plates + joints, no foundation) and the
 * constant load vectors; fixed DOFs become scaled identity rows. */
pd_status pd_slab_assemble(pd_slab_model *m);

/* 1 if DOF `dof` is fixed at zero (pd_slab_model_fix_dofs). */
static inline int pd_slab_is_fixed(const pd_slab_model *m, long dof) { return m->fixed && m->fixed[dof]; }

/* solve.c: the context's CHOLMOD common block, created on first use (NULL on
 * failure, with the error recorded), and the error of a failed CHOLMOD call. */
cholmod_common *pd_slab_cholmod(pd_context *ctx);
pd_status pd_slab_cholmod_fail(pd_context *ctx, cholmod_common *c, const char *what);

/* locate.c: index i with l[i] <= v < l[i+1] of n increasing lines, clamped to [0, n-2]. */
size_t pd_slab_bracket(const double *l, size_t n, double v);
/* Element lookup: element containing (x, y) and its natural coordinates; -1 if outside. */
long pd_slab_locate(const pd_slab_model *m, double x, double y, double *xi, double *eta);
/* Half sizes and centre of element e. */
void pd_slab_elem_geom(const pd_slab_model *m, long e, double *xc, double *yc, double *ha, double *hb);

/* Consistent nodal load of a footprint with total force `force_n` (clipped to
 * the pavement, the force is kept: pressure = force / area on the pavement).
 * Adds into f[n_dof]. Returns the footprint's area on the pavement (m^2); 0 if none. */
double pd_slab_load_vector(const pd_slab_model *m, const pd_slab_load *ld, double *f);
/* The same, and the DOFs it wrote lie in [*d0, *d1) (both 0 when none). */
double pd_slab_load_vector_span(const pd_slab_model *m, const pd_slab_load *ld, double *f, size_t *d0, size_t *d1);

/* Factorize for a contact state (NULL = full contact). */
pd_status pd_slab_factorize_contact(pd_slab_model *m, const unsigned char *contact);
/* Solve K X = B for ncol right-hand sides (column-major n_dof x ncol) in one
 * CHOLMOD call, check the backward error (worst column returned in *berr),
 * refine once if needed. b (zeroed at fixed DOFs in place) and x: n_dof x ncol. */
pd_status pd_slab_solve_multi(pd_slab_model *m, double *b, size_t ncol, double *x, double *berr);
/* The solve of pd_slab_solve_multi (fixed DOFs zeroed in b, backward-error check, one refinement
 * step) on a given CHOLMOD common and residual buffer r[n_dof * ncol], without touching the
 * context: threads with a common each may solve on one factorized model at once (the values are
 * those of pd_slab_solve_multi). Nonzero on failure, described in *fail; pd_slab_solve_report
 * turns that into the error pd_slab_solve_multi would have recorded. */
typedef struct {
    const char *what;   /* the CHOLMOD call that failed, or NULL: the backward-error check failed */
    int cholmod_status;
    double berr;
} pd_slab_solve_fail;
int pd_slab_solve_core(const pd_slab_model *m, cholmod_common *c, double *b, size_t ncol, double *x, double *r,
                       double *berr, pd_slab_solve_fail *fail);
pd_status pd_slab_solve_report(pd_context *ctx, const pd_slab_solve_fail *fail);

/* Nodal stress-recovery operator of node n: for component c (sx, sy, txy at
 * the BOTTOM), fills up to `cap` (dof, coefficient) pairs with sigma_c =
 * sum coef * u[dof] (mechanical part only). Returns the count. */
size_t pd_slab_stress_operator(const pd_slab_model *m, long node, int comp, long *dof, double *coef, size_t cap);
/* Thermal (initial) bottom stress per unit gradient at a node: sigma_bot,T =
 * -(6/h^2) m_t (so sigma_bot = mechanical + g * this). */
void pd_slab_thermal_stress_unit(const pd_slab_model *m, long node, double s[3]);

/* Wall clock (s). */
double pd_slab_now(void);
/* OpenMP threads for library loops: the context's count, else the OpenMP default. */
int pd_slab_threads(const pd_context *ctx);

#endif
