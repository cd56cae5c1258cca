/* The single GSL multifit_nlinear driver behind every jamming fit.
 *
 * Models give residuals and the Jacobian in their physical parameters; this
 * file maps bounded parameters to unconstrained ones (ecosystem.md 2.1:
 * multifit_nlinear has no bounds), holds fixed ones, runs the trust-region
 * Levenberg-Marquardt solver from several starting points (the fits are
 * not convex: HB with small sigma_y, phi_c near the data) and computes the
 * covariance in the physical parameters, so errors never depend on the
 * mapping. */
#include "jam_nlfit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

typedef struct {
  const jam_nlproblem *pb;
  int nfree;
  int idx[JAM_NL_MAXP]; /* physical index of free parameter j */
  double theta[JAM_NL_MAXP];
  double dtdu[JAM_NL_MAXP];
  double *f, *J; /* scratch n and n*p */
} drv_t;

static double logistic(double u) {
  return u >= 0 ? 1.0 / (1.0 + exp(-u)) : exp(u) / (1.0 + exp(u));
}

/* theta(u) and dtheta/du for one mapped parameter. */
static void map_fwd(const jam_nlpar *q, double u, double *t, double *d) {
  switch (q->map) {
    case JAM_MAP_UPPER:
      *d = -exp(u);
      *t = q->hi + *d;
      break;
    case JAM_MAP_INTERVAL: {
      double s = logistic(u);
      *t = q->lo + (q->hi - q->lo) * s;
      *d = (q->hi - q->lo) * s * (1.0 - s);
      break;
    }
    default:
      *t = u;
      *d = 1.0;
  }
}

/* u(theta), with a start on or beyond a bound pulled just inside. */
static double map_inv(const jam_nlpar *q, double t) {
  switch (q->map) {
    case JAM_MAP_UPPER: {
      double e = q->hi - t;
      return log(e > 0 ? e : 1e-12 * (fabs(q->hi) + 1.0));
    }
    case JAM_MAP_INTERVAL: {
      double s = (t - q->lo) / (q->hi - q->lo);
      if (!(s > 1e-9)) s = 1e-9;
      if (!(s < 1.0 - 1e-9)) s = 1.0 - 1e-9;
      return log(s / (1.0 - s));
    }
    default:
      return t;
  }
}

static void set_theta(drv_t *dv, const gsl_vector *u) {
  for (int j = 0; j < dv->nfree; j++) {
    int k = dv->idx[j];
    map_fwd(&dv->pb->par[k], gsl_vector_get(u, (size_t)j), &dv->theta[k],
            &dv->dtdu[j]);
  }
}

static int cb_f(const gsl_vector *u, void *params, gsl_vector *f) {
  drv_t *dv = params;
  set_theta(dv, u);
  if (dv->pb->eval(dv->theta, dv->f, NULL, dv->pb->ctx)) return GSL_EDOM;
  for (size_t i = 0; i < dv->pb->n; i++) {
    if (!isfinite(dv->f[i])) return GSL_EDOM;
    gsl_vector_set(f, i, dv->f[i]);
  }
  return GSL_SUCCESS;
}

static int cb_df(const gsl_vector *u, void *params, gsl_matrix *J) {
  drv_t *dv = params;
  size_t p = dv->pb->p;
  set_theta(dv, u);
  if (dv->pb->eval(dv->theta, dv->f, dv->J, dv->pb->ctx)) return GSL_EDOM;
  for (size_t i = 0; i < dv->pb->n; i++)
    for (int j = 0; j < dv->nfree; j++) {
      double v = dv->J[i * p + (size_t)dv->idx[j]] * dv->dtdu[j];
      if (!isfinite(v)) return GSL_EDOM;
      gsl_matrix_set(J, i, (size_t)j, v);
    }
  return GSL_SUCCESS;
}

static const char *stop_reason(int st, int info) {
  if (st == GSL_ENOPROG) return "no further progress (at the minimum to "
                                "machine precision)";
  if (info == 1) return "small step (xtol)";
  if (info == 2) return "small gradient (gtol)";
  return "converged";
}

/* One solve from `start`; chi2 and theta on success. */
static int solve_one(drv_t *dv, gsl_multifit_nlinear_workspace *w,
                     gsl_multifit_nlinear_fdf *fdf, const double *start,
                     double *theta, double *chi2, int *niter,
                     const char **stop) {
  const jam_nlproblem *pb = dv->pb;
  gsl_vector *u0 = gsl_vector_alloc((size_t)dv->nfree);
  if (!u0) return GSL_ENOMEM;
  memcpy(dv->theta, start, pb->p * sizeof(double));
  for (int j = 0; j < dv->nfree; j++)
    gsl_vector_set(u0, (size_t)j,
                   map_inv(&pb->par[dv->idx[j]], start[dv->idx[j]]));
  int st = gsl_multifit_nlinear_init(u0, fdf, w);
  int info = 0;
  if (!st)
    st = gsl_multifit_nlinear_driver(2000, 1e-11, 1e-11, 0.0, NULL, NULL,
                                     &info, w);
  gsl_vector_free(u0);
  /* ENOPROG: the trust region cannot lower the cost any more, which at a
   * well-determined minimum is the usual end in double precision.  The
   * driver reports the same on its first iteration as EMAXITER with
   * info = ENOPROG: the start was already the minimum (linear parameters
   * solved exactly by the caller). */
  if (st == GSL_EMAXITER && info == GSL_ENOPROG) st = GSL_ENOPROG;
  if (st && st != GSL_ENOPROG) return st;
  set_theta(dv, gsl_multifit_nlinear_position(w));
  gsl_vector *r = gsl_multifit_nlinear_residual(w);
  double c2;
  gsl_blas_ddot(r, r, &c2);
  if (!isfinite(c2)) return GSL_EDOM;
  memcpy(theta, dv->theta, pb->p * sizeof(double));
  *chi2 = c2;
  *niter = (int)gsl_multifit_nlinear_niter(w);
  *stop = stop_reason(st, info);
  return GSL_SUCCESS;
}

/* Covariance (J^T J)^-1 in the physical free parameters at theta, into
 * cov (nfree x nfree, row-major). */
static rc_status covariance(drv_t *dv, const double *theta, double *cov) {
  const jam_nlproblem *pb = dv->pb;
  size_t n = pb->n, p = pb->p, m = (size_t)dv->nfree;
  if (pb->eval(theta, dv->f, dv->J, pb->ctx))
    return rc_error(RC_ESOLVER, "%s: model undefined at the optimum",
                    pb->what);
  gsl_matrix *J = gsl_matrix_alloc(n, m), *C = gsl_matrix_alloc(m, m);
  if (!J || !C) {
    gsl_matrix_free(J);
    gsl_matrix_free(C);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < m; j++)
      gsl_matrix_set(J, i, j, dv->J[i * p + (size_t)dv->idx[j]]);
  /* epsrel: columns that are linearly dependent to ~1e-13 give a zero
   * variance, which is reported below instead of a meaningless number. */
  int st = gsl_multifit_nlinear_covar(J, 1e-13, C);
  rc_status rs = RC_OK;
  for (size_t j = 0; j < m && !st; j++)
    for (size_t l = 0; l < m; l++) cov[j * m + l] = gsl_matrix_get(C, j, l);
  for (size_t j = 0; j < m && !st && !rs; j++) {
    double var = cov[j * m + j];
    if (!(var > 0) || !isfinite(var))
      rs = rc_error(RC_ESOLVER,
                    "%s: parameter '%s' is not determined by the data "
                    "(singular Jacobian: the rows cannot tell it apart from "
                    "the other parameters; add rows or fix a parameter)",
                    pb->what, pb->par[dv->idx[j]].name);
  }
  if (st && !rs)
    rs = rc_error(RC_ESOLVER, "%s: covariance failed: %s", pb->what,
                  gsl_strerror(st));
  gsl_matrix_free(J);
  gsl_matrix_free(C);
  return rs;
}

rc_status jam_nlfit_run(const jam_nlproblem *pb, int nstarts,
                        const double *starts, jam_nlsol *out) {
  if (pb->p > JAM_NL_MAXP)
    return rc_error(RC_EINTERNAL, "%s: %zu parameters > %d", pb->what, pb->p,
                    (int)JAM_NL_MAXP);
  drv_t dv = {.pb = pb};
  for (size_t k = 0; k < pb->p; k++)
    if (!pb->par[k].fixed) dv.idx[dv.nfree++] = (int)k;
  if (dv.nfree == 0)
    return rc_error(RC_EINPUT, "%s: every parameter is fixed", pb->what);
  if ((long)pb->n <= dv.nfree)
    return rc_error(RC_EINPUT,
                    "%s: %zu points for %d free parameters (need at least "
                    "%d)",
                    pb->what, pb->n, dv.nfree, dv.nfree + 1);
  dv.f = malloc(pb->n * sizeof(double));
  dv.J = malloc(pb->n * pb->p * sizeof(double));
  gsl_multifit_nlinear_parameters prm =
      gsl_multifit_nlinear_default_parameters();
  prm.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace *w =
      dv.f && dv.J ? gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust,
                                                &prm, pb->n,
                                                (size_t)dv.nfree)
                   : NULL;
  if (!w) {
    free(dv.f);
    free(dv.J);
    return rc_error(RC_ENOMEM, "%s: out of memory", pb->what);
  }
  gsl_multifit_nlinear_fdf fdf = {.f = cb_f, .df = cb_df, .fvv = NULL,
                                  .n = pb->n, .p = (size_t)dv.nfree,
                                  .params = &dv};
  double best = HUGE_VAL, theta[JAM_NL_MAXP];
  int last_err = GSL_SUCCESS;
  out->best_start = -1;
  for (int s = 0; s < nstarts; s++) {
    double c2;
    int it;
    const char *stop;
    int st = solve_one(&dv, w, &fdf, starts + (size_t)s * pb->p, theta, &c2,
                       &it, &stop);
    if (st) {
      last_err = st;
      continue;
    }
    /* strict '<': ties keep the earlier start, so results are
     * deterministic whatever the platform's rounding of equal costs. */
    if (c2 < best) {
      best = c2;
      memcpy(out->theta, theta, pb->p * sizeof(double));
      out->chi2 = c2;
      out->niter = it;
      out->stop = stop;
      out->best_start = s;
    }
  }
  gsl_multifit_nlinear_free(w);
  rc_status rs = RC_OK;
  if (out->best_start < 0) {
    rs = rc_error(RC_ESOLVER, "%s: the solver failed from all %d starting "
                  "points (%s)", pb->what, nstarts,
                  gsl_strerror(last_err));
  } else {
    double cov[JAM_NL_MAXP * JAM_NL_MAXP];
    size_t m = (size_t)dv.nfree, p = pb->p;
    out->dof = (int)pb->n - dv.nfree;
    rs = covariance(&dv, out->theta, cov);
    if (!rs) {
      double scale = out->chi2 / out->dof;
      for (size_t k = 0; k < p; k++) out->err[k] = 0.0;
      for (size_t k = 0; k < p * p; k++) out->cov[k] = 0.0;
      for (size_t j = 0; j < m; j++)
        for (size_t l = 0; l < m; l++)
          out->cov[(size_t)dv.idx[j] * p + (size_t)dv.idx[l]] =
              cov[j * m + l] * scale;
      for (size_t j = 0; j < m; j++)
        out->err[dv.idx[j]] = sqrt(cov[j * m + j] * scale);
    }
  }
  free(dv.f);
  free(dv.J);
  return rs;
}
