/* Private to jamming/: the one GSL multifit_nlinear driver every fit uses,
 * and the row selection / weighting / result helpers they share.
 * Not part of the public face (jam.h). */
#ifndef JAM_NLFIT_H
#define JAM_NLFIT_H

#include <stddef.h>

#include "jam.h"

enum { JAM_NL_MAXP = 32 };

/* multifit_nlinear has no bounds, so bounded parameters are fitted in an
 * unconstrained variable u (ecosystem.md 2.1): */
typedef enum {
  JAM_MAP_FREE = 0, /* theta = u */
  JAM_MAP_UPPER,    /* theta = hi - e^u        (theta < hi) */
  JAM_MAP_INTERVAL  /* theta = lo + (hi - lo)/(1 + e^-u) */
} jam_map;

typedef struct {
  const char *name;
  jam_map map;
  double lo, hi;
  int fixed; /* held at its start value */
} jam_nlpar;

/* Weighted residuals f[i] of the model at physical parameters theta[0..p),
 * and, when J != NULL, J[i*p + k] = df_i/dtheta_k (row-major, every k; the
 * columns of fixed parameters are ignored).  Returns 0, or nonzero when
 * theta is outside the model's domain. */
typedef int (*jam_nleval)(const double *theta, double *f, double *J,
                          void *ctx);

typedef struct {
  size_t n, p;
  const jam_nlpar *par;
  jam_nleval eval;
  void *ctx;
  const char *what; /* "hb fit of data.csv", for messages */
} jam_nlproblem;

typedef struct {
  double theta[JAM_NL_MAXP], err[JAM_NL_MAXP];
  /* scaled covariance cov[k*p + l] in the physical parameters (p = the
   * problem's p; rows and columns of fixed parameters are 0), for errors of
   * derived quantities */
  double cov[JAM_NL_MAXP * JAM_NL_MAXP];
  double chi2;
  int dof, niter, best_start;
  const char *stop;
} jam_nlsol;

/* Runs the trust-region solver from each of nstarts starting points
 * (starts[s*p + k], physical values) and keeps the lowest chi^2.  Errors:
 * sqrt(cov_kk chi^2/dof) with cov = (J^T J)^-1 in the physical parameters
 * at the optimum (fixed parameters get err 0).  A start that fails is
 * skipped; RC_ESOLVER when all fail or the covariance is singular. */
rc_status jam_nlfit_run(const jam_nlproblem *pb, int nstarts,
                        const double *starts, jam_nlsol *out);

/* ---- Shared helpers (jam_fit.c) ---------------------------------------- */

/* "file.csv:12" or "file.csv: row 12" for messages. */
const char *jam_loc(const jam_data *d, int i, char *buf, size_t n);

enum { JAM_NEED_XPOS = 1, JAM_NEED_YPOS = 2, JAM_NEED_AUX = 4 };

/* Rows selected for a fit and their residual scales s[i] (residual =
 * (model - y)/s).  idx/s are malloc'ed; jam_sel_free releases them. */
typedef struct {
  int n;
  int *idx;
  double *s;
  const char *weighting;
} jam_sel;

/* Validates every row (finite; x > 0, y > 0 when asked; err > 0 where
 * used), keeps the rows in the x window, and fills the weights, range and
 * exclusion count of `res`.  min_rows is the number of free parameters + 1.
 */
rc_status jam_select(const jam_data *d, const jam_fit_opts *o, int need,
                     int min_rows, const char *kind, jam_sel *sel,
                     jam_fit *res);
void jam_sel_free(jam_sel *sel);

/* The selected rows copied out contiguously, for the model callbacks. */
typedef struct {
  int n;
  double *x, *y, *s, *aux; /* aux NULL unless the data has it */
} jam_pts;
rc_status jam_pts_make(const jam_data *d, const jam_sel *sel, jam_pts *p);
void jam_pts_free(jam_pts *p);

/* Straight line ln y = a + b ln x through rows idx (for starting points). */
rc_status jam_loglog_line(int n, const double *x, const double *y,
                          double *a, double *b);

/* Copies the solution into the result. */
void jam_fit_fill(jam_fit *res, const jam_nlsol *sol, int np,
                  const jam_nlpar *par);
void jam_fit_extra(jam_fit *res, const char *name, double v);

/* The end of the fits whose model reads the points pts (hb, yield,
 * powerlaw): the multistart fit of pb, pts freed whatever it gave, and on
 * success the solution and the number of starts in res. */
rc_status jam_fit_points(const jam_nlproblem *pb, int nstarts, const double *starts,
                         jam_pts *pts, jam_fit *res);

#endif
