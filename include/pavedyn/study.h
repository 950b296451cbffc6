/* pavedyn — fleet study files and reproducible random fleets (batch module).
 *
 * A study file describes a fleet of vehicle passes: vehicle types with their
 * shares (each refers to a data/vehicles/NAME.ini file), the road/slab geometry
 * the passes are analysed on, and distributions of the random parameters.
 * Realization i draws every parameter from Philox4x32-10 keyed by
 * (seed, i) (kernels/pd_rng.h), one stream per parameter, so realization i is
 * reproducible alone and its draws do not depend on batch size, thread count,
 * backend or on which other realizations run.
 *
 * Streams used (pd_rng stream numbers, documented for other modules):
 *   PD_STUDY_STREAM_BASE + p   parameter p (pd_study_param) other than PD_PARAM_WANDER, draw 0
 *   PD_STUDY_STREAM_VEHICLE    vehicle type, draw 0
 *   PD_STUDY_STREAM_FAULT      fault height of joint j, draw j
 *   PD_STUDY_STREAM_WANDER     lateral wander of the wheel paths (PD_PARAM_WANDER), draw 0
 * The road's own roughness noise uses the road module's streams.
 */
#ifndef PAVEDYN_STUDY_H
#define PAVEDYN_STUDY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "pavedyn/context.h"
#include "pavedyn/input.h"
#include "pavedyn/damage.h"
#include "pavedyn/slab.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PD_STUDY_STREAM_BASE 0x53540000u    /* "ST" + parameter */
#define PD_STUDY_STREAM_VEHICLE 0x53540100u
#define PD_STUDY_STREAM_FAULT 0x53540101u
#define PD_STUDY_STREAM_WANDER 0x53540102u

#define PD_STUDY_MAX_VEHICLES 8
#define PD_DIST_TABLE_MAX 64
#define PD_STUDY_MAX_JOINTS 512

/* ---- distributions */
typedef enum pd_dist_kind {
    PD_DIST_FIXED = 0,     /* value */
    PD_DIST_UNIFORM = 1,   /* min, max */
    PD_DIST_NORMAL = 2,    /* mean, sd; optional min, max (truncation by inverse CDF) */
    PD_DIST_LOGNORMAL = 3, /* mean, cov (of the variable itself); optional min, max */
    PD_DIST_TABLE = 4      /* values, weights (discrete table) */
} pd_dist_kind;

typedef struct pd_dist {
    pd_dist_kind kind;
    double p1, p2;  /* fixed: value,-; uniform: min,max; normal: mean,sd; lognormal: mu,sigma of ln x (SI) */
    double lo, hi;  /* truncation (normal, lognormal) in SI; -HUGE_VAL / HUGE_VAL when absent */
    size_t n;       /* table entries */
    double value[PD_DIST_TABLE_MAX]; /* table values, SI */
    double cdf[PD_DIST_TABLE_MAX];   /* cumulative normalized weights, cdf[n-1] = 1 */
} pd_dist;

/* Inverse CDF: the value of quantile u in (0,1). */
double pd_dist_quantile(const pd_dist *d, double u);
/* Mean of the (truncated) distribution, SI (closed forms; used by tests and summaries). */
double pd_dist_mean(const pd_dist *d);
/* Standard normal CDF Phi(x) and its inverse (Newton-refined, |error| < 1e-14 absolute in x for u in [1e-300, 1-1e-16]). */
double pd_normal_cdf(double x);
double pd_normal_quantile(double u);

/* ---- random parameters of one realization */
typedef enum pd_study_param {
    PD_PARAM_SPEED = 0,          /* m/s                         [dist.speed]           default fixed 35 mph (thesis Table 3) */
    PD_PARAM_PAYLOAD_SCALE,      /* 1, scales payload mass      [dist.payload_scale]   default fixed 1 */
    PD_PARAM_TIRE_PRESSURE,      /* Pa                          [dist.tire_pressure]   default: the vehicle file's value */
    PD_PARAM_LEAF_BETA,          /* m, leaf-spring beta (eq 2.16) [dist.leaf_beta]     default: the vehicle file's value */
    PD_PARAM_LEAF_STIFFNESS_SCALE, /* 1, scales k1, k2          [dist.leaf_stiffness_scale] default fixed 1 */
    PD_PARAM_ROCKER_FRICTION_SCALE, /* 1, scales rocker/pivot Coulomb torque [dist.rocker_friction_scale] default 1 */
    PD_PARAM_FAULT_HEIGHT,       /* m, per joint (eq 2.7 h)     [dist.fault_height]    default fixed 0.5 in (Table 3) */
    PD_PARAM_ROUGHNESS_SV,       /* slope variance (eq 2.5), as the road module defines it [dist.roughness_sv] default fixed 10e-6 */
    PD_PARAM_WARPING,            /* m, mid-slab warping deflection delta (eq 2.8) [dist.warping] default fixed 0 */
    PD_PARAM_WANDER,             /* m, lateral offset of both wheel paths (+: away from the lane's outer edge, +y)
                                    [dist.wander] (needs [pavement]) default normal mean 0, sd 10 in; drawn on
                                    PD_STUDY_STREAM_WANDER; 0 in a study without [pavement] */
    PD_PARAM_COUNT
} pd_study_param;

/* Section-name suffix of a parameter ("speed", ...) and its SI unit text ("m/s", "1", ...). */
const char *pd_study_param_name(pd_study_param p);
const char *pd_study_param_unit(pd_study_param p);

typedef struct pd_realization {
    uint32_t index;     /* realization index i */
    int vehicle;        /* vehicle type index */
    double value[PD_PARAM_COUNT]; /* SI; NaN where the vehicle file's own value applies; value[FAULT_HEIGHT] =
                                     mean fault of the joints at the downstream ends of the analysed slabs */
    size_t njoints;     /* joints drawn into the caller's fault array */
} pd_realization;

/* ---- the study */
/* Study and vehicle-type names are identifiers: [A-Za-z_][A-Za-z0-9_-]*, at most
 * PD_STUDY_NAME_MAX characters (they become file names, HDF5 groups, CSV columns
 * and gnuplot titles). pd_study_name_ok: 1 when `name` is one. The loader reports
 * any other name as a file:line error. */
#define PD_STUDY_NAME_MAX 40 /* inih keeps 49 characters of a section name: "vehicle." + 41; a 41st is refused, so a
                                longer name is never silently truncated into an accepted one */
int pd_study_name_ok(const char *name);

/* A vehicle type's load spectrum ([spectrum.TYPE]; docs/inputs.md "Traffic"): the weigh-in-motion form,
 * a table of static loads of one axle group with their frequencies. Realization i of the type draws
 * a group load W from the table (stream PD_STUDY_STREAM_BASE + PD_PARAM_PAYLOAD_SCALE, the payload's)
 * and its payload_scale is the one that gives the group that static load. The static axle loads are
 * affine in payload_scale (the statics A f = -Qg of the vehicle module with Qg affine in the trailer
 * mass ps m_t, host/vehicle/vehicle_model.c build_mass), so
 *     payload_scale = 1 + (W - load_nominal_n) / load_per_scale_n,
 * with load_nominal_n the group's static load at payload_scale 1 and load_per_scale_n its change per
 * unit payload_scale (from the statics at payload_scale 1 and 1/2; W = load_nominal_n gives exactly 1). */
#define PD_SPECTRUM_FREQ_TOL 1e-3 /* frequencies must sum to 1 within this; then they are divided by their sum */
typedef struct pd_study_spectrum {
    int enabled;            /* 1: the type has [spectrum.TYPE]; it replaces [dist.payload_scale] for the type */
    int group;              /* axle group: 0 steer, 1 drive, 2 rear (PD_VEHICLE_GROUPS) */
    pd_dist weight;         /* PD_DIST_TABLE of group loads W (N) and normalized frequencies */
    double load_nominal_n;  /* static load of the group at payload_scale 1, N */
    double load_per_scale_n;/* d(group static load)/d(payload_scale), N (> 0) */
} pd_study_spectrum;

typedef struct pd_study_vehicle {
    char name[PD_STUDY_NAME_MAX + 1]; /* from the section name [vehicle.NAME], an identifier */
    char file[512];     /* path as written in the file */
    char path[1024];    /* resolved against the study file's directory */
    double share;       /* fraction of the fleet (shares sum to 1) */
    int dist_override[PD_PARAM_COUNT]; /* 0: the study-wide [dist.<param>]; k > 0: [dist.<param>.NAME] is
                                          pd_study.type_dist[k - 1] */
    pd_study_spectrum spectrum;        /* [spectrum.NAME] */
} pd_study_vehicle;

/* Per-type distributions [dist.<param>.TYPE] (docs/inputs.md "Traffic"): the vehicle's own parameters
 * only (speed, payload_scale, tire_pressure, leaf_beta, leaf_stiffness_scale, rocker_friction_scale,
 * wander); the road's (fault_height, roughness_sv, warping) stay study-wide. */
#define PD_STUDY_MAX_TYPE_DISTS 32

/* The damage stage of a study ([pavement] + [damage] + [dist.wander]; docs/batch.md "Damage stage").
 * Present when the study file has a [pavement] section; [damage] and [dist.wander] need it. */
#define PD_STUDY_MAX_WANDER PD_DAMAGE_MAX_WANDER
typedef struct pd_study_damage {
    int enabled;               /* 1: the study has [pavement]: every realization's damage is computed */
    char pavement_file[512];   /* [pavement] file, as written */
    char pavement_path[1024];  /* resolved against the study file's directory */
    pd_pavement pavement;      /* read from pavement_path; its [environment] warping_strain replaced by
                                  [damage] warping_strain when given */
    char fatigue[1024];        /* [damage] fatigue: a built-in curve name, or the resolved path of a curve file */
    char fatigue_file[512];    /* ... as written */
    int fatigue_is_file;       /* 1: fatigue names a curve file */
    pd_fatigue_curve curve;    /* the curve loaded (MEPDG: with mepdg_c1, mepdg_c2) */
    double mepdg_c1, mepdg_c2; /* MEPDG coefficients (fatigue = mepdg only): log10 N = C1 (1/SR)^C2 */
    int cycles;                /* 0 peaks (thesis 4.27), 1 rainflow (ASTM E1049-85): pd_damage_cycles */
    int responses;             /* 0 wheel_paths, 1 all: pd_damage_responses */
    double gradient_k_per_m;   /* condition: thermal gradient (T_top - T_bottom)/h, K/m */
    int warping;               /* condition: 1 adds the moisture warping of warping_strain (4.19) */
    double warping_strain;     /* e_s of (4.19) used when warping = 1 */
    int self_weight;           /* condition: 1 adds the slab's self-weight */
    size_t n_wander;           /* wander grid of the influence functions ([damage] wander_offsets, default 7):
                                  ascending offsets, one exactly 0, from the 2.5 sd quantiles of
                                  [dist.wander] clipped to the lane slab */
    double wander_m[PD_STUDY_MAX_WANDER];
} pd_study_damage;

/* Several pavements (issue 11; docs/batch.md "Several pavements"): [pavement.NAME] sections besides or
 * instead of [pavement], each with `file` and an optional [damage.NAME] whose keys replace those of
 * [damage] for that pavement. Every pavement sees the same realizations and forces. */
#define PD_STUDY_MAX_PAVEMENTS 4
typedef struct pd_study {
    char name[128];
    uint64_t seed;
    long realizations;
    long batch_size;        /* realizations per backend launch (bounded memory) */
    double slab_length_m;   /* joint spacing L (eq 2.7) */
    int slabs;              /* slabs simulated (the first slabs - slabs_analysed are lead-in) */
    int slabs_analysed;     /* slabs whose stations record tire forces */
    double station_spacing_m; /* spacing of force stations along a slab (eq 3.1) */
    int nvehicles;
    pd_study_vehicle vehicle[PD_STUDY_MAX_VEHICLES];
    double vehicle_cdf[PD_STUDY_MAX_VEHICLES];
    pd_dist dist[PD_PARAM_COUNT];
    int given[PD_PARAM_COUNT]; /* 1 when the file has [dist.<param>] */
    int ntype_dists;           /* per-type overrides held in type_dist (pd_study_vehicle.dist_override) */
    pd_dist type_dist[PD_STUDY_MAX_TYPE_DISTS];
    pd_study_damage damage;    /* the damage stage ([pavement], [damage]): of the first pavement */
    int npavements;            /* pavements of the damage stage (0 without one): [pavement] (named "default")
                                  first, then each [pavement.NAME] in file order; pavement 0 is `damage` */
    char pavement_name[PD_STUDY_MAX_PAVEMENTS][PD_STUDY_NAME_MAX + 1];
    pd_study_damage pavement_extra[PD_STUDY_MAX_PAVEMENTS - 1]; /* pavements 1 .. npavements - 1 */
    int pavement_index;        /* 0; k in the view of pavement k (pd_study_for_pavement): its outputs are
                                  named <stem>_<pavement>_<suffix> */
    long stats_block;          /* realizations per statistics block ([study] stats_block, default
                                  PD_STUDY_STATS_BLOCK_DEFAULT; 0 in a hand-made study: the default) */
} pd_study;

#define PD_STUDY_STATS_BLOCK_DEFAULT 100
/* The block size of a study: s->stats_block, or the default where it is 0. */
long pd_study_stats_block(const pd_study *s);

/* Read a study from a parsed INI file: every key is read (diagnostics into ini),
 * `base_dir` resolves relative vehicle paths (NULL: the directory of the INI's
 * name). Returns PD_OK or PD_ERR_PARSE; the caller runs pd_ini_finish(). */
pd_status pd_study_from_ini(pd_context *ctx, pd_ini *ini, const char *base_dir, pd_study *out);
/* `pavedyn check` entry: validates a [study] file (KINDS table of cmd_check.c). */
pd_status pd_study_ini_check(pd_context *ctx, pd_ini *ini);
/* Load + read + finish in one call; on PD_ERR_PARSE the first diagnostic is in ctx. */
pd_status pd_study_load(pd_context *ctx, const char *path, pd_study *out);

/* The default study embedded at build time (the text of data/studies/baseline.ini). */
const char *pd_study_default_text(void);
/* The data directory the default study's vehicle files are resolved in: the first of
 * $PAVEDYN_DATA_DIR, the installed <datadir>/pavedyn and the build's source data/ that holds
 * vehicles/single.ini. PD_ERR_IO when none does. */
pd_status pd_study_data_dir(pd_context *ctx, char *dir, size_t len);
/* Load the embedded default study with its vehicle paths resolved in pd_study_data_dir()/studies;
 * the directory used goes to data_dir (may be NULL). */
pd_status pd_study_load_default(pd_context *ctx, pd_study *out, char *data_dir, size_t len);

/* Stations per slab (floor(L / station_spacing)) and joints up to the end of the analysed slabs
 * (slabs + 1, joint 0 at the road start; a fleet run draws more: pd_fleet_geometry). */
int pd_study_stations_per_slab(const pd_study *s);
int pd_study_joints(const pd_study *s);
/* Slab-length of the stations: L / stations per slab (the exact spacing used, eq 3.1). */
double pd_study_station_spacing(const pd_study *s);

/* The distribution of parameter p for vehicle type v: its [dist.<param>.TYPE] when given, else the
 * study-wide s->dist[p]. *given (may be NULL): 1 when either section is in the file. */
const pd_dist *pd_study_type_dist(const pd_study *s, int v, pd_study_param p, int *given);

/* The damage stage of pavement k (0 <= k < npavements; 0 is s->damage), NULL when out of range. */
const pd_study_damage *pd_study_pavement(const pd_study *s, int k);
/* The study as seen by pavement k: a copy of s whose `damage` is pavement k's and which has that
 * one pavement (npavements = 1), for pd_fleet_damage_create and the outputs of that pavement. */
pd_status pd_study_for_pavement(const pd_study *s, int k, pd_study *out);

/* Draw realization i: vehicle type, parameters, and the fault heights of the first `max_joints`
 * joints after the road start into fault_m (fault_m[k]: the joint at x = (k + 1) L, the
 * downstream end of slab k; Philox stream PD_STUDY_STREAM_FAULT, draw k). May be NULL when
 * max_joints = 0. Pure function of (study, i). */
pd_status pd_study_draw(const pd_study *s, uint32_t i, pd_realization *r, double *fault_m, size_t max_joints);


/* ---- per-realization results (what a batch returns for each realization; PD_MAX_AXLES: vehicle.h) */

typedef struct pd_realization_result {
    uint32_t index;        /* realization index */
    int vehicle;           /* vehicle type */
    int naxles;            /* axles of that vehicle type */
    int diverged;          /* 1: NaN or runaway state; the values below are then not used in statistics */
    long diverged_step;    /* integration step at which divergence was detected (-1 when none) */
    double dlc[PD_MAX_AXLES];          /* dynamic load coefficient = sd/mean of the tire force over the analysed slabs */
    double peak_n[PD_MAX_AXLES];       /* largest tire force, N */
    double mean_n[PD_MAX_AXLES];       /* mean tire force, N */
    double static_n[PD_MAX_AXLES];     /* static axle load, N */
    const double *aggregate; /* [stations per slab]: eq 3.2 mean aggregate force over the analysed slabs,
                              normalized by the static vehicle load (borrowed, owned by the batch) */
    const double *forces_n;  /* [(slab * naxles + axle) * stations + k]: tire force at station k of analysed
                              slab `slab` (N), the layout of pd_vehicle_station_forces (borrowed; may be NULL) */
} pd_realization_result;

/* ---- streaming fleet statistics (init / accumulate / finalize): bounded memory.
 * Means and standard deviations are summed in realization order, so given the
 * same results they are bitwise independent of batch size and thread count.
 * Percentiles come from fixed-bin histograms (aggregate: 0..3 in 1/1000 steps;
 * DLC: 0..1 in 1/2000 steps), linear within a bin. */
typedef struct pd_fleet_stats pd_fleet_stats;

pd_status pd_fleet_stats_create(pd_context *ctx, const pd_study *s, pd_fleet_stats **out);
void pd_fleet_stats_destroy(pd_fleet_stats *st);
/* Add n results (in increasing realization index). Diverged realizations are
 * counted and listed (first 1000 kept with their parameters), never averaged. */
pd_status pd_fleet_stats_accumulate(pd_fleet_stats *st, const pd_realization_result *res, const pd_realization *par, size_t n);
long pd_fleet_stats_count(const pd_fleet_stats *st, int vehicle);    /* converged realizations of a type */
long pd_fleet_stats_diverged(const pd_fleet_stats *st);              /* diverged realizations (all types) */
/* Diverged realization k (k < min(diverged, 1000)): its parameters. */
const pd_realization *pd_fleet_stats_diverged_item(const pd_fleet_stats *st, long k, long *step);
int pd_fleet_stats_naxles(const pd_fleet_stats *st, int vehicle);   /* 0 until a result of that type arrived */
double pd_fleet_stats_dlc_mean(const pd_fleet_stats *st, int vehicle, int axle);
double pd_fleet_stats_dlc_sd(const pd_fleet_stats *st, int vehicle, int axle);
double pd_fleet_stats_dlc_quantile(const pd_fleet_stats *st, int vehicle, int axle, double q);
double pd_fleet_stats_peak_mean(const pd_fleet_stats *st, int vehicle, int axle);  /* N */
double pd_fleet_stats_peak_max(const pd_fleet_stats *st, int vehicle, int axle);   /* N */
double pd_fleet_stats_static(const pd_fleet_stats *st, int vehicle, int axle);     /* N, mean static load */
double pd_fleet_stats_aggregate_mean(const pd_fleet_stats *st, int vehicle, int station);
double pd_fleet_stats_aggregate_quantile(const pd_fleet_stats *st, int vehicle, int station, double q);
/* Histogram of DLC of one axle: PD_FLEET_DLC_BINS counts over [0, 1); returns NULL when out of range. */
#define PD_FLEET_DLC_BINS 2000
#define PD_FLEET_AGG_BINS 3000
const long *pd_fleet_stats_dlc_hist(const pd_fleet_stats *st, int vehicle, int axle);
/* Monte Carlo standard errors sd / sqrt(n) of the means above (NaN below 2 histories). */
double pd_fleet_stats_dlc_se(const pd_fleet_stats *st, int vehicle, int axle);
double pd_fleet_stats_peak_se(const pd_fleet_stats *st, int vehicle, int axle);   /* N */
double pd_fleet_stats_static_se(const pd_fleet_stats *st, int vehicle, int axle); /* N */
double pd_fleet_stats_aggregate_se(const pd_fleet_stats *st, int vehicle, int station);
/* Mean and standard error of the axle-mean DLC of a realization ((1/naxles) sum_a DLC_a), type v. */
pd_status pd_fleet_stats_dlc_bar(const pd_fleet_stats *st, int vehicle, double *mean, double *se);

/* ---- confidence intervals (docs/batch.md "Statistics") */
/* 97.5 % point of Student's t with df degrees of freedom (A&S Table 26.10 up to 30, the
 * Cornish-Fisher expansion A&S 26.7.5 above; df = INFINITY: the normal 1.95996); NaN for df < 1. */
double pd_student_t975(double df);
/* ci = estimate -+ t975(df) se (NaN where any input is not finite). */
void pd_ci95(double estimate, double se, double df, double ci[2]);

/* ---- fixed realization blocks (host/study/blocks.c): realization i is in block i / stats_block.
 * Every closed block keeps a record: per vehicle type its count, the sums of the trace quantity
 * (damage per pass with [pavement], else the axle-mean DLC) and the block's own sample quantiles,
 * which give the batch-quantile intervals of the reported quantiles and the convergence trace. */
#define PD_FLEET_BLOCK_QUANTITIES (PD_MAX_AXLES + 3) /* DLC p95 of axle 0..7; damage q05, q50, q95 */
#define PD_FLEET_BLOCK_DLC_P95(axle) (axle)
#define PD_FLEET_BLOCK_DAMAGE_Q05 (PD_MAX_AXLES + 0)
#define PD_FLEET_BLOCK_DAMAGE_Q50 (PD_MAX_AXLES + 1)
#define PD_FLEET_BLOCK_DAMAGE_Q95 (PD_MAX_AXLES + 2)
typedef struct pd_fleet_blocks pd_fleet_blocks;
pd_status pd_fleet_blocks_create(pd_context *ctx, const pd_study *s, pd_fleet_blocks **out);
void pd_fleet_blocks_destroy(pd_fleet_blocks *b); /* accepts NULL */
/* Add n results in increasing index (a batch as pd_fleet_run returned it); damage_per_pass: the
 * batch's damage rows (pd_fleet_damage_last_rows) in a study with [pavement], else NULL. A result
 * in a new block closes the open one. */
pd_status pd_fleet_blocks_add(pd_fleet_blocks *b, const pd_realization_result *res, size_t n, const double *damage_per_pass);
/* Close the open block (the end of a run, of a rank's range or of a shard). */
pd_status pd_fleet_blocks_close(pd_fleet_blocks *b);
long pd_fleet_blocks_count(const pd_fleet_blocks *b); /* closed blocks */
long pd_fleet_blocks_size(const pd_fleet_blocks *b);  /* realizations per block */
const char *pd_fleet_blocks_quantity(const pd_fleet_blocks *b); /* "damage_per_pass" or "dlc" */
/* Batch-quantile standard error and 95 % interval (estimate -+ t975(b - 1) se) of quantity
 * `which` (PD_FLEET_BLOCK_*) of a type, over the nblocks blocks with >= 2 histories of it. */
pd_status pd_fleet_blocks_quantile_ci(const pd_fleet_blocks *b, int type, int which, double estimate, double *se,
                                      double ci[2], long *nblocks);
/* The convergence trace: after each closed block (in block order) the running fleet mean of the
 * trace quantity (shares of the study over the types with histories), its se and normal 95 % CI. */
typedef struct pd_fleet_trace_point {
    long block;         /* index of the block just closed */
    long blocks;        /* blocks so far */
    long realizations;  /* realizations so far (converged and diverged) */
    long count;         /* converged histories so far */
    double mean, se, ci95[2];
} pd_fleet_trace_point;
pd_status pd_fleet_blocks_trace(const pd_fleet_blocks *b, long k, pd_fleet_trace_point *out);
/* Every point at once: out[pd_fleet_blocks_count(b)]. */
pd_status pd_fleet_blocks_trace_all(const pd_fleet_blocks *b, pd_fleet_trace_point *out);
/* The stop rule's metric (--target-rse, issue 11) over several pavements: the largest relative
 * standard error se / |mean| of the fleet's mean trace quantity (damage per pass) after the last
 * closed block of each of blk[0 .. n) (one accumulator per pavement, all fed the same realizations;
 * n = 1: the single pavement's, or the DLC's without one). NaN when one has fewer than 2 blocks or a
 * zero mean (the rule then goes on). */
double pd_study_stop_metric(const pd_fleet_blocks *const *blk, size_t n);

/* ---- the damage stage of a fleet run (issue 9; docs/batch.md "Damage stage").
 * Made once per run from a study with [pavement] and its fleet: the pavement's FE model, the
 * damage plan (pd_damage_plan_create: influence functions of the response points at the wander
 * grid, the condition's static stress, the standard axle), accumulators per vehicle type. Each
 * pd_fleet_run batch is handed to pd_fleet_damage_add: its converged realizations are grouped by
 * vehicle type (index order inside a type) and executed with their station forces straight from
 * the batch (no force file: memory is bounded by the batch); diverged realizations are excluded
 * and counted. The per-realization results do not depend on the batch size or thread count, and
 * the accumulated sums are exact (pd_damage_accum), so every statistic is bitwise independent of
 * both. Quantiles come from a log-spaced histogram of damage per pass (PD_FLEET_DAMAGE_BINS_PER_DECADE
 * bins per decade over [1e-30, 1e3); zero damage has its own bin), log-linear inside a bin. */
typedef struct pd_fleet_damage pd_fleet_damage;

#define PD_FLEET_DAMAGE_DECADE_LO (-30)
#define PD_FLEET_DAMAGE_DECADE_HI 3
#define PD_FLEET_DAMAGE_BINS_PER_DECADE 1000
/* histogram bins: [0] zero damage, [1] below 1e-30, then the log bins, the last also holds >= 1e3 */
#define PD_FLEET_DAMAGE_BINS \
    (2 + (PD_FLEET_DAMAGE_DECADE_HI - PD_FLEET_DAMAGE_DECADE_LO) * PD_FLEET_DAMAGE_BINS_PER_DECADE)

/* threads: worker threads of the stage (<= 0: the context's setting, else OpenMP's default). The
 * study and the fleet must outlive the object. PD_ERR_INVALID when the study has no [pavement]. */
struct pd_fleet; /* batch.h */
pd_status pd_fleet_damage_create(pd_context *ctx, const pd_study *s, const struct pd_fleet *f, int threads,
                                 pd_fleet_damage **out);
void pd_fleet_damage_destroy(pd_fleet_damage *d); /* accepts NULL */
/* Clear the accumulators (sums, histograms, excluded counts, the sample history, the stage's
 * cost counters) and keep the plan: the object then holds no realization, as just created (an
 * MPI rank sends the state of each round of the stop rule and starts the next one empty). */
void pd_fleet_damage_reset(pd_fleet_damage *d); /* accepts NULL */
/* Execute the stage on one batch (res/par as pd_fleet_run returned them, n entries). */
pd_status pd_fleet_damage_add(pd_fleet_damage *d, const pd_realization_result *res, const pd_realization *par, size_t n);
/* The plan (pd_damage_plan_info: response points, regions, wander grid, curve, standard axle). */
const pd_damage_plan *pd_fleet_damage_plan(const pd_fleet_damage *d);

/* Per-realization rows of the last pd_fleet_damage_add, in the order of its results; rows of
 * diverged realizations are NaN (critical_point -1). Borrowed until the next add. */
typedef struct pd_fleet_damage_rows {
    size_t n, n_points;
    const double *damage_per_pass;        /* [n] largest per-point Miner damage, mean over slab passes */
    const double *damage_per_pass_static; /* [n] the same with every axle at its static load */
    const double *damage_total;           /* [n] sum over the points (dynamic) */
    const double *point;                  /* [n][n_points] per-point damage per pass, dynamic */
    const double *point_static;           /* [n][n_points] static moving load */
    const double *region;                 /* [n][PD_DAMAGE_REGIONS] region sums, dynamic */
    const double *region_static;          /* [n][PD_DAMAGE_REGIONS] */
    const double *peak_stress_pa;         /* [n] largest major principal stress (condition included) */
    const long *critical_point;           /* [n] point of damage_per_pass (-1: no damage) */
} pd_fleet_damage_rows;
void pd_fleet_damage_last_rows(const pd_fleet_damage *d, pd_fleet_damage_rows *out);

/* Statistics of vehicle type `type`, or of the fleet mix for type = -1: the shares of the study
 * over the types that have histories (stratified: mean = sum w_v mean_v, se = sqrt(sum w_v^2 sd_v^2
 * / n_v), quantiles of the mixture sum w_v F_v). */
typedef struct pd_fleet_damage_stats {
    long count;                 /* histories (converged realizations) */
    long excluded;              /* diverged realizations left out */
    double mean, sd, se;        /* damage per pass (dynamic): mean, sd (n - 1), Monte Carlo standard error sd/sqrt(n) */
    double q05, q50, q95;       /* quantiles of damage per pass (histogram) */
    double static_mean, static_sd, static_se, static_q50;
    double dynamic_to_static;   /* mean / static_mean (NaN when static_mean is 0) */
    double equivalency_factor;  /* mean / the standard axle's damage per pass */
    double equivalency_factor_static;
    double region[PD_DAMAGE_REGIONS];        /* mean region damage (sum over its points), dynamic */
    double region_static[PD_DAMAGE_REGIONS];
    long critical_point;        /* point of the largest mean dynamic damage (mean damage map; -1: none) */
    double critical_x_m;        /* its x from the middle slab's approach joint */
    double critical_y_m;        /* its y from the lane's outer edge */
    double critical_damage;     /* its mean damage per pass */
} pd_fleet_damage_stats;
pd_status pd_fleet_damage_stats_of(const pd_fleet_damage *d, int type, pd_fleet_damage_stats *out);
/* Mean damage map over the response points [n_points] (which: 0 dynamic, 1 static), type -1: the mix. */
pd_status pd_fleet_damage_map(const pd_fleet_damage *d, int type, int which, double *out);
/* Quantile q of damage per pass (which: 0 dynamic, 1 static), type -1: the mix. */
double pd_fleet_damage_quantile(const pd_fleet_damage *d, int type, int which, double q);
/* Histogram of damage per pass of a type (PD_FLEET_DAMAGE_BINS counts; which 0/1); NULL when out of range.
 * Lower edge of bin b >= 2: pd_fleet_damage_bin_edge(b). */
const long *pd_fleet_damage_hist(const pd_fleet_damage *d, int type, int which);
double pd_fleet_damage_bin_edge(int b);

/* The sample stress history of the figures: the realization with the largest dynamic damage per
 * pass (lowest index among equals; the first converged realization when none has damage), at its
 * critical point, on its slab pass with the largest stress (pd_damage_history: condition included).
 * Arrays owned by the caller: pd_fleet_damage_history_clear. n = 0 when no realization converged. */
typedef struct pd_fleet_damage_history {
    size_t n;              /* vehicle steps */
    uint32_t index;        /* realization */
    int type;              /* its vehicle type */
    long point, pass;      /* response point, slab pass */
    double damage_per_pass, wander_m;
    double *position_m;    /* [n] steer-axle model x */
    double *bottom_pa;     /* [n] major principal stress (4.12) at the slab bottom */
    double *top_pa;        /* [n] at the top */
} pd_fleet_damage_history;
pd_status pd_fleet_damage_sample_history(const pd_fleet_damage *d, pd_fleet_damage_history *out);
/* Release the arrays of h (filled by pd_fleet_damage_sample_history from d) and zero it, as
 * pd_slab_result_clear does for a slab result. Accepts NULL. */
void pd_fleet_damage_history_clear(const pd_fleet_damage *d, pd_fleet_damage_history *h);

/* Cost of the stage so far (pavedyn bench, run summary). */
typedef struct pd_fleet_damage_cost {
    double seconds;      /* wall time inside pd_fleet_damage_add */
    double histories;    /* histories executed */
    double flops;        /* counted flops (pd_damage_execute's count) */
    double seconds_plan; /* building the model and the plan */
    int threads;
} pd_fleet_damage_cost;
void pd_fleet_damage_cost_of(const pd_fleet_damage *d, pd_fleet_damage_cost *out);

/* ---- partial results (issue 11; host/study/partial.c, docs/batch.md "Partial results"): the exact
 * state of a run over the realization range [first, next) — every accumulator (fleet statistics,
 * damage, blocks) and, optionally, the per-realization rows of STEM.h5 — as one versioned byte
 * format, used for the MPI reduction, `--shard` files and checkpoints alike. Merging the partials
 * of consecutive ranges in increasing order gives bitwise the state of one run over their union. */
/* 2: a file may hold several partials back to back (segments); 3: the damage rows, accumulators and
 * statistics blocks of every pavement of a study with several ([pavement.NAME]) */
#define PD_PARTIAL_VERSION 3
typedef struct pd_partial_info {
    uint64_t study_hash;    /* pd_study_hash */
    char build[64];         /* pd_build_id of the writer */
    uint64_t seed, realizations;
    uint64_t first, next;   /* realization range [first, next) */
    long stats_block;
    int has_rows, save_forces, damage;
    int npavements;         /* pavements whose damage the partial holds (0 without a damage stage) */
    int ranks;              /* MPI ranks of the writer */
    double vehicle_steps, kernel_seconds, flops, seconds; /* counters of the range */
    int has_state;          /* 0: the rows of a checkpoint interval alone (pd_partial_finish_rows) */
} pd_partial_info;
/* Hash (FNV-1a 64) of everything a study's results depend on: its keys and the contents of its
 * vehicle, pavement and curve files (not their paths, not the batch size). */
pd_status pd_study_hash(pd_context *ctx, const pd_study *s, uint64_t *out);
/* "VERSION+REVISION" of this build (the source revision at configure time). */
const char *pd_build_id(void);
typedef struct pd_partial pd_partial;
/* n_points: the damage plan's response points (0 without [pavement]). */
pd_status pd_partial_create(pd_context *ctx, const pd_study *s, int save_forces, size_t n_points, pd_partial **out);
/* The same for the npav pavements of a study with several (npav = s->npavements; n_points[k]:
 * pavement k's points; pd_partial_create is npav = 1). */
pd_status pd_partial_create_n(pd_context *ctx, const pd_study *s, int save_forces, int npav, const size_t *n_points,
                              pd_partial **out);
void pd_partial_destroy(pd_partial *p);
/* Keep one batch's rows (dr: its damage rows, NULL without [pavement]; with npav pavements
 * (pd_partial_create_n) an array of npav: dr[k] the rows of pavement k). */
pd_status pd_partial_add_rows(pd_partial *p, const pd_realization_result *res, const pd_realization *par, size_t n,
                              const pd_fleet_damage_rows *dr);
void pd_partial_clear_rows(pd_partial *p);
/* Keep the rows of encoded bytes (a checkpoint being resumed) before the rows added after them. */
pd_status pd_partial_add_rows_from(pd_partial *p, const unsigned char *data, size_t len);
/* Encode header, rows (info->has_rows) and the accumulators' state (d NULL without [pavement]; the
 * blocks must be closed); the bytes: pd_partial_bytes, valid until the next finish or destroy. */
pd_status pd_partial_finish(pd_partial *p, const pd_partial_info *info, const pd_fleet_stats *st, const pd_fleet_damage *d,
                            const pd_fleet_blocks *b);
/* The same with every pavement: d[k], b[k] of pavement k, k < n (n = npav; 1 without [pavement]). */
pd_status pd_partial_finish_n(pd_partial *p, const pd_partial_info *info, const pd_fleet_stats *st,
                              const pd_fleet_damage *const *d, const pd_fleet_blocks *const *b, int n);
/* Encode header and rows alone, without the accumulators (the rows of a checkpoint interval:
 * docs/batch.md "Checkpoint and resume"): info's range, identity and counters; the header says
 * has_state = 0, and pd_partial_merge refuses such bytes (pd_partial_append_rows takes them). */
pd_status pd_partial_finish_rows(pd_partial *p, const pd_partial_info *info);
const unsigned char *pd_partial_bytes(const pd_partial *p, size_t *len);
/* FNV-1a 64 of bytes (the content hash a checkpoint keeps of each of its row files). */
uint64_t pd_partial_hash(const unsigned char *data, size_t len);
/* The header of encoded bytes (PD_ERR_PARSE: not a partial, another byte order or version). */
pd_status pd_partial_read_info(pd_context *ctx, const unsigned char *data, size_t len, pd_partial_info *info);
/* Bytes that hold several partials back to back (the segments of a shard run with the stop rule,
 * each a range continuing the one before): *seg_len = the length of the first one; the whole range
 * [first of the first, next of the last] with the summed counters, and the number of segments. */
pd_status pd_partial_segment(pd_context *ctx, const unsigned char *data, size_t len, size_t *seg_len);
pd_status pd_partial_read_range(pd_context *ctx, const unsigned char *data, size_t len, pd_partial_info *info, int *segments);
/* PD_ERR_PARSE with a message naming `what` unless info was written by this build for study s. */
pd_status pd_partial_check(pd_context *ctx, const pd_study *s, const pd_partial_info *info, const char *what);
/* Merge encoded bytes into the accumulators (the next range after those merged so far) and, when
 * r is not NULL, append their rows to r (pd_results_append, pd_results_damage_append_rows). */
struct pd_results;
pd_status pd_partial_merge(pd_context *ctx, const unsigned char *data, size_t len, pd_fleet_stats *st, pd_fleet_damage *d,
                           pd_fleet_blocks *b, struct pd_results *r);
/* The same with every pavement (d[k], b[k]: pavement k's, k < n; PD_ERR_INVALID when the partial
 * holds another number of pavements); pavement k > 0's rows go to /pavements/NAME/realizations. */
pd_status pd_partial_merge_n(pd_context *ctx, const unsigned char *data, size_t len, pd_fleet_stats *st,
                             pd_fleet_damage *const *d, pd_fleet_blocks *const *b, int n, struct pd_results *r);

/* Append the rows of encoded bytes (with or without state) to r, nothing merged (d[k]: pavement k's
 * damage stage, k < n, naming its rows; NULL / n = 1 without [pavement]). */
pd_status pd_partial_append_rows(pd_context *ctx, const unsigned char *data, size_t len, pd_fleet_damage *const *d, int n,
                                 struct pd_results *r);

/* Partial results files (`--shard`, `--checkpoint`): HDF5 with the bytes in /partial (uint8) and the
 * root attributes format, format_version, build, study_hash (hex), seed, first, next,
 * realizations, kind, study_file, run_args, shard, shards; written atomically (pd_outfile). */
typedef struct pd_partial_meta {
    char kind[32];          /* "shard" or "checkpoint" */
    char study_file[2200];  /* absolute path of the study file, "" for the embedded study */
    char run_args[4096];    /* the run's result-relevant options, one per line (merge reruns them) */
    int shard_k, shard_n;
} pd_partial_meta;
pd_status pd_partial_write_file(pd_context *ctx, const char *path, const unsigned char *data, size_t len,
                                const pd_partial_meta *meta);
/* The same with the text row_files (NULL: none) as the scalar string dataset /row_files (a
 * checkpoint's index of its row files: docs/batch.md "Checkpoint and resume"). */
pd_status pd_partial_write_checkpoint(pd_context *ctx, const char *path, const unsigned char *data, size_t len,
                                      const pd_partial_meta *meta, const char *row_files);
/* /row_files of a partial results file: *text from the context's allocator (free with
 * pd_partial_free_bytes), NULL when the file has none. */
pd_status pd_partial_read_row_files(pd_context *ctx, const char *path, char **text);
/* *data from the context's allocator (free with pd_partial_free_bytes). */
pd_status pd_partial_read_file(pd_context *ctx, const char *path, unsigned char **data, size_t *len, pd_partial_meta *meta);
void pd_partial_free_bytes(pd_context *ctx, unsigned char *data);

/* ---- results files. Layout of the HDF5 file: docs/batch.md "Results file". */
typedef struct pd_results_info {
    const char *backend;   /* backend name that ran */
    const char *device;    /* its device text */
    double seconds;        /* wall time of the run */
    int save_forces;       /* 1: write /realizations/forces_n (large) */
} pd_results_info;

typedef struct pd_results pd_results;
/* The outputs of one run, <dir>/<stem>.h5, <stem>_summary.csv, _aggregate.csv,
 * _dlc.csv, the figures and any file staged with pd_results_stage, are written
 * as temporaries ("<file>.tmp.<pid>") and renamed into place together by
 * pd_results_commit, only when every one was written, flushed, synced and closed
 * without error; any failure or interruption (pd_context_set_interrupt) removes
 * every temporary and leaves an earlier run's files untouched. The sequence:
 *   create -> append... -> finish -> [figures, render each figure job] -> [stage...] -> commit
 * (commit alone also finishes), or abort at any point.
 *
 * Create: takes the lock <dir>/<stem>.lock (PD_ERR_BUSY while another process
 * writes the same stem there; the lock file stays, empty), removes the
 * temporaries of this stem's outputs left by dead processes (counts:
 * pd_results_stale), opens the HDF5 temporary. */
pd_status pd_results_create(pd_context *ctx, const pd_study *s, const char *dir, const char *stem, const pd_results_info *info,
                            pd_results **out);
/* Stale temporaries removed (their process is dead) and kept (their pid is alive) by create. */
void pd_results_stale(const pd_results *r, size_t *removed, size_t *kept);
/* Append one batch of results and their parameters (rows in realization order). */
pd_status pd_results_append(pd_results *r, const pd_realization_result *res, const pd_realization *par, size_t n);
/* Write the summary group from st, close the HDF5 file (every close checked) and
 * write the three CSV summaries, all still temporaries. On failure call abort. */
pd_status pd_results_finish(pd_results *r, const pd_fleet_stats *st, const pd_results_info *info);
/* Stage one more output <dir>/<stem><suffix> (the CLI's _summary.json) into the
 * set; write it through *fp (do not close it: commit does, checked). */
pd_status pd_results_stage(pd_results *r, const char *suffix, FILE **fp);

/* ---- damage outputs (docs/batch.md "Results file" and "Damage stage"): kept apart from the
 * functions above so that a study without [pavement] writes exactly what it did before. All of
 * them join the staged set of r (committed or aborted with it):
 *   create -> (append, damage_append)... -> damage_summary -> finish -> damage_csv -> [figures,
 *   damage_figures] -> [stage...] -> commit.
 * pd_results_damage_append after each pd_results_append (rows of pd_fleet_damage_last_rows into
 * /realizations/damage_*), pd_results_damage_summary before pd_results_finish (/damage: points,
 * mean maps, per-type and fleet statistics). On failure call abort. */
pd_status pd_results_damage_append(pd_results *r, const pd_fleet_damage *d);
/* The same from rows held elsewhere (an MPI rank's, a shard's: pd_partial_merge). */
pd_status pd_results_damage_append_rows(pd_results *r, const pd_fleet_damage_rows *rows);
/* The same for pavement `pavement` of a study with several (its name; NULL: the first pavement's
 * /realizations/damage_*, else /pavements/NAME/realizations/damage_*). pd_results_damage_append and
 * pd_results_damage_summary of a pavement's view (pd_study_for_pavement, k > 0) write that
 * pavement's /pavements/NAME/realizations and /pavements/NAME/damage. */
pd_status pd_results_damage_append_rows_of(pd_results *r, const char *pavement, const pd_fleet_damage_rows *rows);
pd_status pd_results_damage_summary(pd_results *r, const pd_fleet_damage *d);
/* After finish: stages <stem>_damage.csv (one row per vehicle type and the fleet),
 * <stem>_damage_map.csv (mean damage per response point), <stem>_damage_regions.csv,
 * <stem>_damage_ecdf.csv, <stem>_stress_history.csv and <stem>_stress_cycles.csv. */
pd_status pd_results_damage_csv(pd_results *r, const pd_fleet_damage *d);
/* Figure scripts from those staged CSV files, staged like pd_results_figures' (relative
 * re-runnable scripts; figure jobs for gnuplot in the output folder on the temporaries):
 * <stem>_damage_map.png (heat map of the fleet's mean damage over the slab),
 * <stem>_damage_regions.png (region damage static vs dynamic), <stem>_damage_ecdf.png (ECDF of
 * damage per pass), <stem>_stress_history.png; scripts <stem>_damage_*.gp / _stress_history.gp
 * always; a figure that cannot be staged has its reason in note. Errors: call abort. */
pd_status pd_results_damage_figures(pd_results *r, const pd_fleet_damage *d, char *note, size_t len);

/* Statistics outputs (after finish; docs/batch.md "Statistics"): <stem>_convergence.csv, one row per
 * closed block: realizations, blocks, histories, quantity, mean, se, ci95_low, ci95_high, rse of the
 * running fleet mean (pd_fleet_blocks_trace_all); its script <stem>_convergence.gp and the figure
 * job of <stem>_convergence.png (running mean with its 95 % band against realizations), staged
 * like pd_results_figures' (the application renders the job; a name that cannot be quoted: no
 * job, the reason in note). Errors: call abort. */
pd_status pd_results_convergence_csv(pd_results *r, const pd_fleet_blocks *b);
pd_status pd_results_convergence_figure(pd_results *r, const pd_fleet_blocks *b, char *note, size_t len);

/* Gnuplot figure scripts from the staged CSV files (after finish): <stem>_aggregate.gp
 * (aggregate loading along the slab, mean and 5-95 % band per vehicle type) and
 * <stem>_dlc.gp (DLC distributions), with relative file names, re-runnable by hand in their
 * folder (`gnuplot STEM_dlc.gp`), and one figure job per PNG (<stem>_aggregate.png,
 * <stem>_dlc.png). The library never runs a program: the application renders each job
 * (pd_results_figure_get) and reports it (pd_results_figure_done) before commit. Every string
 * in a script or in the job's command line is quoted for gnuplot. When a name cannot be
 * quoted: PD_OK, no job, the reason in note[0..len) (nothing is skipped silently). Errors
 * (I/O, interruption): call abort. */
pd_status pd_results_figures(pd_results *r, const pd_fleet_stats *st, char *note, size_t len);

/* One staged figure to render. Strings owned by r (valid until commit or abort). */
#define PD_RESULTS_FIGURE_MAX_DATA 2
typedef struct pd_results_figure {
    const char *script;          /* final name <dir>/<stem>_x.gp (its staged temporary is complete) */
    const char *script_tmp;      /* the script's staged temporary */
    const char *png;             /* final name <dir>/<stem>_x.png */
    const char *png_tmp;         /* the staged temporary the PNG must be written to */
    size_t n_data;               /* data files the script reads */
    const char *data_var[PD_RESULTS_FIGURE_MAX_DATA]; /* their gnuplot variables ("pd_data", "pd_cycles") */
    const char *data_tmp[PD_RESULTS_FIGURE_MAX_DATA]; /* their staged temporaries */
    const char *gnuplot_command; /* argument of `gnuplot -e`: cd to <dir>, the variables and pd_output
                                  * set to the temporaries' names, `load` of the script temporary */
} pd_results_figure;

/* Number of figure jobs staged by pd_results_figures and pd_results_damage_figures. */
size_t pd_results_figure_count(const pd_results *r);
/* Job k (0 <= k < count). */
pd_status pd_results_figure_get(const pd_results *r, size_t k, pd_results_figure *fig);
/* Report job k once rendered: made = 1 when the renderer wrote png_tmp (checked: a PNG that
 * does not end with its IEND chunk is PD_ERR_IO, e.g. on a full disk; call abort); made = 0
 * when it was not made (renderer missing or failing): the PNG leaves the set, and commit removes
 * an earlier run's file of that name. An interruption caught meanwhile: PD_ERR_INTERRUPTED.
 * Commit refuses a set with a job not reported (PD_ERR_INVALID). */
pd_status pd_results_figure_done(pd_results *r, size_t k, int made);
/* Finish if not yet done (st, info are used then, else may be NULL), then move
 * every staged file into place. Frees r, also on failure (every temporary removed). */
pd_status pd_results_commit(pd_results *r, const pd_fleet_stats *st, const pd_results_info *info);
/* Remove every temporary and release the lock. Frees r. Accepts NULL. */
void pd_results_abort(pd_results *r);

#ifdef __cplusplus
}
#endif
#endif
