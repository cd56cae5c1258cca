/* effmed: effective-medium viscosity of capsule suspensions (paper section
 * "Effective medium models", \label{sec_effmed}).
 *
 * This header is the module's whole public face.  Three pieces:
 *
 *  - effmed_table_t: the single-cell intrinsic viscosity eta_in(Ca) or
 *    eta_in(Ca, chi), read from CSV and validated, interpolated linearly in
 *    (ln Ca, ln eta_in) and linearly in chi, continued as a constant beyond
 *    each end (the paper's choice, footnote to fig_effmed_unconf).
 *  - effmed_solver_t: integrates one of the three models in phi from
 *    eta(0) = eta0 with CVODE (BDF or Adams, Newton + dense) or, as an
 *    explicit baseline, GSL's rk8pd:
 *      dilute    eq_effmed_visc_unconf   d eta/d phi = eta eta_in(Ca eta/eta0)
 *      krieger   eq_effmed2_visc_unconf  ... divided by (1 - phi/phi_m)
 *      confined  eq_effmed_visc          eta_in(Ca eta/eta0, chi(phi)),
 *                eq_conf_mapping         chi = 2 c r (phi/v_c)^(1/3)
 *    One call integrates one Ca over the whole phi column.
 *  - closed forms (eq_lim_visceff1, eq_lim_visceff2, eq_lim2_visceff1), an
 *    exact solution for any one-dimensional table, toy tables realising the
 *    closed forms, and the accuracy/work-precision suite behind
 *    `rheocap predict --check` and `--work-precision`.
 *
 * Every function returns rc_status; on failure rc_last_error() holds one
 * line saying what, where (FILE:LINE for tables) and what is allowed.
 * Viscosities are relative, eta_rel = eta/eta0; r (the cell's large radius)
 * is the length unit, so v_c is given in units of r^3. */
#ifndef EFFMED_H
#define EFFMED_H

#include "rc_status.h"

/* ------------------------------------------------------------------ */
/* Tables                                                             */

typedef struct effmed_table_s effmed_table_t;

/* Reads `ca,eta_in` (one-dimensional) or `ca,chi,eta_in` (confinement
 * resolved).  '#' lines are provenance, kept for the output header.  Rules
 * (each violation names FILE:LINE): every value finite, Ca > 0, eta_in > 0,
 * chi >= 0; rows grouped by chi in increasing chi (a block per chi value);
 * within a block Ca strictly increasing and at least two points.  Blocks
 * may have different Ca grids (each is interpolated on its own grid before
 * the linear interpolation in chi), so both a common rectangular grid and
 * ragged grids are supported.  Columns may come in any order; other columns
 * are an error (so a typo is not silently ignored). */
rc_status effmed_table_read(const char *path, effmed_table_t **out);

/* The same from arrays (n rows; chi == NULL for a one-dimensional table).
 * `label` stands in for the file name in messages (line = row index + 1). */
rc_status effmed_table_create(int n, const double *ca, const double *chi,
                              const double *eta_in, const char *label,
                              effmed_table_t **out);
void effmed_table_free(effmed_table_t *t); /* NULL-safe */

typedef struct {
  const char *path;      /* file name or label */
  int has_chi;           /* 1 for ca,chi,eta_in */
  int nblocks;           /* chi values (1 without chi) */
  int npoints;
  double chi_min, chi_max;
  /* Range where no block continues: [max of block minima, min of block
   * maxima].  Outside it at least one block uses its constant end value. */
  double ca_min, ca_max;
  int ncomments;
  const char *const *comments; /* provenance lines without '#' */
} effmed_table_info_t;

rc_status effmed_table_info(const effmed_table_t *t, effmed_table_info_t *info);

/* eta_in at (ca, chi) and its log-log slope d ln eta_in / d ln Ca (0 where
 * continued).  chi is ignored by one-dimensional tables. */
rc_status effmed_table_eval(const effmed_table_t *t, double ca, double chi,
                            double *eta_in, double *dlog_dlogca);

/* ------------------------------------------------------------------ */
/* Models and solver                                                  */

typedef enum {
  EFFMED_DILUTE = 0, /* eq_effmed_visc_unconf */
  EFFMED_KRIEGER,    /* eq_effmed2_visc_unconf, with phi_m */
  EFFMED_CONFINED    /* eq_effmed_visc + eq_conf_mapping */
} effmed_model;

typedef enum {
  EFFMED_BDF = 0, /* CVODE BDF, Newton, dense linear solver (default) */
  EFFMED_ADAMS,   /* CVODE Adams-Moulton, Newton, dense */
  EFFMED_RK8PD    /* GSL odeiv2 explicit Runge-Kutta Prince-Dormand 8(9) */
} effmed_method;

typedef struct {
  effmed_model model;
  effmed_method method;
  double rtol;     /* relative error of eta wanted (default 1e-6) */
  double phi_m;    /* krieger: divergence packing, default 1 (paper) */
  double c;        /* confined: eq_conf_mapping prefactor, default 1.15 */
  double v_c;      /* confined: cell volume in r^3, default 1.6 */
  long max_steps;  /* between two output points, default 200000 */
} effmed_params_t;

effmed_params_t effmed_params_default(void);
/* RC_EINPUT if a parameter is out of its allowed range (message says it). */
rc_status effmed_params_check(const effmed_params_t *p);

const char *effmed_model_name(effmed_model m);   /* "dilute", ... */
const char *effmed_method_name(effmed_method m); /* "bdf", ... */
rc_status effmed_model_parse(const char *s, effmed_model *m);
rc_status effmed_method_parse(const char *s, effmed_method *m);

/* chi(phi) of eq_conf_mapping: 2 c (phi / v_c)^(1/3) (r = 1). */
rc_status effmed_chi(const effmed_params_t *p, double phi, double *chi);

/* Continuation flags: which ends of the table one integration went past. */
enum {
  EFFMED_CONT_CA_LOW = 1,   /* Ca_eff below the table's Ca range */
  EFFMED_CONT_CA_HIGH = 2,  /* Ca_eff above it */
  EFFMED_CONT_CHI_LOW = 4,  /* chi(phi) below the smallest table chi */
  EFFMED_CONT_CHI_HIGH = 8  /* chi(phi) above the largest table chi */
};

typedef struct {
  long rhs_evals;      /* right-hand-side evaluations */
  long jac_evals;      /* Jacobian evaluations (analytic; 0 for rk8pd) */
  long steps;          /* accepted steps */
  long err_test_fails; /* rejected steps */
  long solves;         /* integrations (one per Ca) */
  int continuation;    /* EFFMED_CONT_* bits of the last solve */
} effmed_stats_t;

typedef struct effmed_solver_s effmed_solver_t;

/* The table must match the model: confined needs a chi column, dilute and
 * krieger a table without one.  The solver keeps a pointer to the table,
 * which must outlive it.  CVODE/GSL memory is allocated once and reused. */
rc_status effmed_solver_create(const effmed_params_t *p, const effmed_table_t *t,
                               effmed_solver_t **out);
void effmed_solver_free(effmed_solver_t *s); /* NULL-safe */

/* Integrates from phi = 0 for one Ca > 0 and writes eta/eta0 at the nphi
 * nondecreasing points phi[] (0 <= phi, and phi < phi_m for krieger) into
 * eta_rel[].  ca_eff (may be NULL) receives Ca eta/eta0 (eq_Caeff).  A
 * solver failure (step too small, too much work, overflow of eta) returns
 * RC_ESOLVER with a message giving the phi reached and the reason. */
rc_status effmed_solve(effmed_solver_t *s, double ca, int nphi,
                       const double *phi, double *eta_rel, double *ca_eff);

/* Cumulative counters since creation (continuation: of the last solve). */
rc_status effmed_solver_stats(const effmed_solver_t *s, effmed_stats_t *st);

/* ------------------------------------------------------------------ */
/* Closed forms and exact references                                   */

/* eq_lim_visceff1: exp(k phi) (dilute, constant eta_in = k). */
rc_status effmed_closed_exp(double k, double phi, double *eta_rel);
/* eq_lim_visceff2 generalised to phi_m: (1 - phi/phi_m)^(-k phi_m); the
 * paper's form (1 - phi)^(-k) for phi_m = 1 (krieger, eta_in = k). */
rc_status effmed_closed_kd(double k, double phi, double phi_m, double *eta_rel);
/* eq_lim2_visceff1: (1 + k x phi^(1+n) Ca^(-x) / (1+n))^(1/x) for the toy
 * eta_in = k Ca^-x phi^n in the dilute/confined models; x = 0 gives
 * exp(k phi^(1+n)/(1+n)), i.e. eq_lim_visceff1 for n = 0. */
rc_status effmed_closed_powerlaw(double k, double x, double n, double ca,
                                 double phi, double *eta_rel);

/* Exact eta/eta0 of the dilute or krieger model for ANY one-dimensional
 * table: the interpolant is a piecewise power law in Ca_eff, on each piece
 * d(eta^x)/d tau is constant with tau = phi (dilute) or
 * -phi_m ln(1 - phi/phi_m) (krieger), so the solution is a chain of
 * closed-form pieces, joined where Ca_eff crosses a table node. */
rc_status effmed_exact_1d(const effmed_table_t *t, const effmed_params_t *p,
                          double ca, double phi, double *eta_rel);

/* ------------------------------------------------------------------ */
/* Toy tables, accuracy checks and work-precision                      */

/* eta_in = k Ca^-x phi^n realised as a table for a model:
 *  - dilute/krieger: n must be 0; a ca,eta_in table, log-spaced over
 *    [ca_lo, ca_hi] (power laws are exact under log-log interpolation);
 *  - confined: n = 0 or 1/3.  With eq_conf_mapping, phi^(1/3) =
 *    v_c^(1/3) chi / (2c) is LINEAR in chi, so two chi blocks, chi1 =
 *    chi(phi = 1) = 2c/v_c^(1/3) and 1e-6 chi1, holding k Ca^-x chi/chi1
 *    reproduce it exactly under the linear interpolation in chi.  eta_in > 0
 *    forbids a chi = 0 block; below 1e-6 chi1 (phi < 1e-18) the constant
 *    continuation changes ln eta by less than k Ca^-x 1e-24, far below any
 *    rtol.
 * closed form: effmed_closed_powerlaw (dilute, confined), and for krieger
 * (n = 0) (1 + x k Ca^-x L)^(1/x), L = -phi_m ln(1 - phi/phi_m). */
typedef struct {
  double k, x, n;
} effmed_toy_t;

rc_status effmed_toy_table(const effmed_toy_t *toy, const effmed_params_t *p,
                           double ca_lo, double ca_hi, effmed_table_t **out);
rc_status effmed_toy_exact(const effmed_toy_t *toy, const effmed_params_t *p,
                           double ca, double phi, double *eta_rel);

typedef struct {
  double max_rel_err;   /* over every (Ca, phi) of the grid */
  double at_ca, at_phi; /* where it occurred */
  effmed_stats_t stats; /* summed over the Ca values */
  double wall_s;        /* wall seconds of the integrations only */
} effmed_err_report_t;

/* Integrates the toy on the grid (nca Ca values x nphi phi values) and
 * compares with its closed form. */
rc_status effmed_toy_error(const effmed_toy_t *toy, const effmed_params_t *p,
                           int nca, const double *ca, int nphi,
                           const double *phi, effmed_err_report_t *rep);

/* The suite of --check and --work-precision, on phi = 0, 0.05, ..., 0.95
 * and 8 Ca log-spaced in [1e-6, 10]:
 *   0 eq_lim_visceff1       dilute, eta_in = 2.8
 *   1 eq_lim_visceff2       krieger (phi_m = 1), eta_in = 2.8
 *   2 eq_lim2_visceff1_n0   dilute, eta_in = 2.8 Ca^-0.5
 *   3 eq_lim2_visceff1_n1/3 confined, eta_in = 2.8 Ca^-0.2 phi^(1/3)
 *   4 kinked_100x           dilute, a table zigzagging between 3 and 0.03
 *                           (a hundredfold per decade, 1e-7 <= Ca <= 1e3)
 *                           against effmed_exact_1d
 * Returns each case's error and the worst, with stats summed. */
enum { EFFMED_SUITE_NCASES = 5 };
typedef struct {
  const char *name;
  effmed_model model;
  effmed_toy_t toy; /* unused by kinked_100x */
} effmed_suite_case_t;
rc_status effmed_suite_case(int i, effmed_suite_case_t *c);
/* The zigzag table of case 4 (also shipped as tests/effmed/steep_100x.csv). */
rc_status effmed_kinked_table(effmed_table_t **out);
rc_status effmed_suite_run(effmed_method m, double rtol,
                           effmed_err_report_t per_case[EFFMED_SUITE_NCASES],
                           effmed_err_report_t *total);

/* Error of an integration of `t` on a grid against effmed_exact_1d. */
rc_status effmed_table_error_1d(const effmed_table_t *t,
                                const effmed_params_t *p, int nca,
                                const double *ca, int nphi, const double *phi,
                                effmed_err_report_t *rep);

/* ------------------------------------------------------------------ */
/* Model versus simulation (effmed_compare.c)                          */

/* One simulated point: the suspension's eta_rel at (phi, Ca) with its
 * one-sigma error.  phi is the EFFECTIVE volume fraction when the table is
 * per effective phi (the shipped ones are), Ca the bare capillary number
 * eq_Ca at the shear rate that eta_rel refers to. */
typedef struct {
  double phi, ca;
  double eta, eta_err; /* eta_rel = eta/eta0 and its error, > 0 */
} effmed_sim_point_t;

/* The model at one simulated point.  sigma = hypot(eta_err, sigma_model):
 * the simulated error and, in quadrature, the model's error from a
 * relative error table_err of the table's eta_in (e.g. its resolution
 * error), sigma_model = table_err eta_model ln(eta_model).  That is exact
 * for a constant eta_in in every model (eta = exp(k phi) dilute,
 * (1 - phi/phi_m)^(-k phi_m) krieger: d ln eta / d ln k = ln eta) and the
 * first-order effect of scaling the table otherwise. */
typedef struct {
  double eta_model;    /* eta/eta0 of the model at the point's phi and Ca */
  double ca_eff_model; /* Ca eta_model (eq_Caeff) */
  double chi;          /* eq_conf_mapping at phi (confined), else NaN */
  double dev_pct;      /* 100 (eta_model - eta)/eta */
  double dev_sigma;    /* (eta_model - eta)/sigma */
  double sigma;
  int continuation;    /* EFFMED_CONT_* bits of this point's integration */
} effmed_cmp_t;

/* Integrates the solver's model once per point (phi from 0 to the point's
 * phi at its Ca) and fills res[0..n-1].  Points are checked first: every
 * value finite, Ca > 0, eta > 0, eta_err > 0, 0 <= phi < 1 (and < phi_m for
 * krieger); a violation is RC_EINPUT naming the point ("LABEL:LINE" with
 * the caller's file name and line numbers when both are given, else
 * "point INDEX+1") and the allowed range, before anything is integrated.
 * table_err >= 0 is the relative error of eta_in. */
rc_status effmed_compare_points(effmed_solver_t *s, const effmed_params_t *p,
                                int n, const effmed_sim_point_t *pts,
                                const char *label, const int *line, double table_err,
                                effmed_cmp_t *res);

/* Statistics over the points with lo <= phi < hi. */
typedef struct {
  double lo, hi;
  int n;
  double mean_abs_pct;      /* mean |dev_pct| */
  double max_abs_pct;       /* largest |dev_pct| ... */
  double max_at_phi, max_at_ca; /* ... and where */
  double mean_pct;          /* signed mean: the model's bias */
  double rms_sigma;         /* sqrt(mean dev_sigma^2): ~1 if the model holds */
  int n_within_2sigma;
  double frac_within_2sigma;
} effmed_cmp_range_t;

rc_status effmed_compare_range(int n, const effmed_sim_point_t *pts,
                               const effmed_cmp_t *res, double lo, double hi,
                               effmed_cmp_range_t *out);

#endif
