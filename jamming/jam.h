/* jamming/: nonlinear least-squares fits of the jamming picture of dense
 * capsule suspensions (Gross, Krueger & Varnik 2014, sections
 * "Yield stress" (sec_yieldstress) and "Critical jamming scenario").
 *
 * This header is the whole public face of the module.  Every fit takes a
 * jam_data (borrowed column pointers plus the file lines for messages), a
 * jam_fit_opts and fills a jam_fit; all return an rc_status and leave one
 * line in rc_last_error() on failure.  Fits use GSL multifit_nlinear
 * (trust region, Levenberg-Marquardt); standard errors are the square roots
 * of the covariance diagonal (J^T W J)^-1 scaled by chi^2/dof.
 *
 * Every GSL call goes through status returns: callers (the CLI, the tests)
 * must have called gsl_set_error_handler_off(). */
#ifndef JAM_H
#define JAM_H

#include <cjson/cJSON.h>

#include "rc_status.h"

/* ---- Input data ------------------------------------------------------- */

/* One table of n rows.  Pointers are borrowed (not freed by the module).
 * x, y are required; err (one-sigma error of y) and aux (a third column:
 * phi for the collapse) may be NULL.  line[i] is the file line of row i
 * (NULL: messages say "row i"), source names the file in messages. */
typedef struct {
  int n;
  const double *x, *y, *err, *aux;
  const int *line;
  const char *source;
  const char *xname, *yname, *errname, *auxname;
} jam_data;

/* ---- Options ---------------------------------------------------------- */

typedef enum {
  JAM_WEIGHT_AUTO = 0, /* the err column if present, else relative */
  JAM_WEIGHT_SIGMA,    /* residual (model - y)/err: needs the err column */
  JAM_WEIGHT_RELATIVE, /* residual (model - y)/|y|: multiplicative noise */
  JAM_WEIGHT_NONE      /* residual model - y */
} jam_weighting;

typedef enum {
  JAM_UNITS_REDUCED = 0, /* sigma_y in units of kappa_S/r (sigma-hat) */
  JAM_UNITS_LATTICE      /* sigma_y in the energy/length^3 units of dE */
} jam_units;

typedef struct {
  jam_weighting weighting;
  double window_lo, window_hi; /* only rows with lo <= x <= hi are fitted */
  int fix_phic;                /* yield, contact, collapse: phi_c fixed */
  double phic;                 /* its value when fixed */
  /* contact: sigma_y = c dE(delta)/r^3 * dphi^dphi_exp; see jam_contact.c
   * for why the default is -0.5 */
  double dphi_exp;
  jam_units units;
  double radius, kappa_s; /* NAN: take them from the dE table comments */
  int degree;             /* collapse: polynomial degree of each branch */
} jam_fit_opts;

jam_fit_opts jam_fit_opts_default(void);

/* ---- Results ---------------------------------------------------------- */

enum { JAM_MAX_PARAMS = 4, JAM_MAX_EXTRA = 8 };

/* Strings point to static text or to the jam_data's names, so a result is
 * valid as long as the data it came from. */
typedef struct {
  const char *kind;  /* "hb", "yield", ... */
  const char *model; /* the formula, for humans */
  int nparams;
  const char *name[JAM_MAX_PARAMS];
  double value[JAM_MAX_PARAMS], err[JAM_MAX_PARAMS];
  int fixed[JAM_MAX_PARAMS];
  double chi2, chi2_dof; /* sum of squared weighted residuals, / dof */
  int n, dof;            /* points fitted, n - free parameters */
  int n_excluded;        /* rows outside the window (or below phi_c) */
  const char *x_name;
  double x_min, x_max; /* the data range actually fitted */
  const char *weighting;
  const char *errors; /* how the errors were computed */
  int iterations, starts;
  const char *stop; /* why the solver stopped */
  int nextra;       /* kind-specific numbers (collapse residual, ...) */
  const char *extra_name[JAM_MAX_EXTRA];
  double extra[JAM_MAX_EXTRA];
} jam_fit;

/* The result as a JSON object (params, errors, chi2, range, ...). */
rc_status jam_fit_json(const jam_fit *f, cJSON **out);
/* Index of the parameter called `name`, -1 if none. */
int jam_fit_param(const jam_fit *f, const char *name);

/* ---- dE(delta/r) table of the squeeze scene ----------------------------- */

/* Opaque: a monotone (Steffen) spline of ln dE against ln(delta/r). */
typedef struct jam_etable_s jam_etable;

/* CSV with header delta_r,dE and comment lines "# radius = R" and
 * "# kappa_s = K" (either may be absent: then NAN; other comments are
 * provenance).  Leading rows with delta_r <= 0 or dE <= 0 (no compression
 * yet) are skipped and counted; after them both must be > 0 and delta_r
 * strictly increasing. */
rc_status jam_etable_read(const char *path, jam_etable **out);
/* From arrays, with the same rules. */
rc_status jam_etable_create(int n, const double *delta_r, const double *dE,
                            double radius, double kappa_s, jam_etable **out);
void jam_etable_free(jam_etable *t); /* NULL-safe */
/* dE at delta_r and dlnE/dln(delta_r); RC_EINPUT outside the table. */
rc_status jam_etable_eval(const jam_etable *t, double delta_r, double *dE,
                          double *slope);
void jam_etable_range(const jam_etable *t, double *lo, double *hi);
double jam_etable_radius(const jam_etable *t);
int jam_etable_skipped(const jam_etable *t); /* leading rows skipped */
double jam_etable_kappa_s(const jam_etable *t);
const char *jam_etable_source(const jam_etable *t);

/* ---- Fits ------------------------------------------------------------- */

/* Herschel-Bulkley eq_HB: sigma-hat = sigma_y + k Ca^p; x = Ca, y = sigma-hat
 * (= sigma r / kappa_S).  Parameters sigma_y, k, p. */
rc_status jam_fit_hb(const jam_data *d, const jam_fit_opts *o, jam_fit *out);

/* Yield stress power law sigma_y = A (phi - phi_c)^n; x = phi, y = sigma_y.
 * phi_c free (kept below min phi) or fixed (rows with phi <= phi_c are
 * excluded).  Parameters A, phi_c, n. */
rc_status jam_fit_yield(const jam_data *d, const jam_fit_opts *o,
                        jam_fit *out);

/* Contact model of sec_yieldstress: sigma_y = c dE(delta)/r^3 dphi^m with
 * delta/r = 1 - (phi_c/phi)^(1/3), dphi = phi - phi_c; x = phi, y = sigma_y.
 * Parameters c, phi_c. */
rc_status jam_fit_contact(const jam_data *d, const jam_etable *t,
                          const jam_fit_opts *o, jam_fit *out);

/* Shear thinning eta = A Ca^q on the window; x = Ca, y = eta.
 * Parameters A, q. */
rc_status jam_fit_powerlaw(const jam_data *d, const jam_fit_opts *o,
                           jam_fit *out);

/* Olsson-Teitel collapse (physics.md 4g): x = Ca, y = sigma, aux = phi.
 * Fits ln(sigma/|dphi|^Delta) = g_pm(ln(Ca/|dphi|^(beta+Delta))) with one
 * polynomial master curve per branch.  Parameters phi_c, beta, Delta;
 * extras collapse_rms, p_critical (= Delta/(beta+Delta)), p_critical_err,
 * n_below, n_above, degree, phi_gap_lo, phi_gap_hi. */
rc_status jam_fit_collapse(const jam_data *d, const jam_fit_opts *o,
                           jam_fit *out);

#endif
