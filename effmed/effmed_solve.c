/* One integration per Ca over the whole phi column, with CVODE (BDF or
 * Adams, Newton iteration, dense 1x1 linear solver, analytic Jacobian) or
 * GSL's explicit rk8pd.  The solver memory is created once and reused with
 * CVodeReInit for every Ca (ecosystem.md §1.2). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "effmed_internal.h"
#include "sun_compat.h"

/* The user's rtol is the relative error of eta, i.e. the absolute error of
 * y = ln(eta/eta0); it is handed to the integrators as a pure absolute
 * tolerance on y (relative tolerance 0), scaled by this factor because the
 * integrators control the local error and the problem can amplify it: on a
 * table piece of log-log slope sigma a perturbation of y grows like
 * exp(sigma dy) (d delta/d t = sigma f delta and f dt = dy), so a table
 * rising a hundredfold per decade (sigma = 2) multiplies errors made below
 * a node by up to 100 across one decade of Ca_eff.  With 0.1 the BDF error
 * on such a table (krieger, rtol 1e-8) was 40 rtol, with 0.01 it is below
 * 10 rtol; measured by tests/effmed/test_effmed_extreme.c and
 * `rheocap predict --work-precision` (docs/effmed.md). */
#define EFFMED_TOL_SAFETY 0.01

struct effmed_solver_s {
  effmed_params_t p;
  const effmed_table_t *t;
  effmed_rhs_t rhs;
  effmed_stats_t st;
  /* CVODE */
  SUNContext ctx;
  void *cv;
  N_Vector y;
  SUNMatrix A;
  SUNLinearSolver LS;
  effmed_sun_log_t log;
  /* Kinks of the interpolant.  Linear interpolation makes the right-hand
   * side only C0 at every table node, and a multistep method whose history
   * spans a kink mis-estimates its error (ecosystem.md §1.5: "BDF takes
   * many error-test failures"; measured here: 40 rtol on a 100x-per-decade
   * table).  So CVODE never steps across one: a root function stops it
   * where ln Ca_eff reaches the next Ca node (any block), a stop time where
   * chi reaches the next chi node (confined), and it restarts there. */
  double *knots; /* sorted distinct ln Ca nodes */
  int nknots, kidx;
  /* GSL */
  gsl_odeiv2_system sys;
  gsl_odeiv2_driver *drv;
};

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud) {
  effmed_solver_t *s = ud;
  double f;
  int rc = effmed_rhs(&s->rhs, t, NV_Ith_S(y, 0), &f, NULL);
  NV_Ith_S(ydot, 0) = f;
  return rc;
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud,
                  N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy;
  (void)t1;
  (void)t2;
  (void)t3;
  effmed_solver_t *s = ud;
  double f, d;
  int rc = effmed_rhs(&s->rhs, t, NV_Ith_S(y, 0), &f, &d);
  SM_ELEMENT_D(J, 0, 0) = d;
  return rc;
}

/* Root where ln Ca_eff = ln Ca + y crosses the next node above; y only
 * grows (eta_in > 0), so the nodes are met in increasing order. */
static int cv_root(sunrealtype t, N_Vector y, sunrealtype *g, void *ud) {
  (void)t;
  effmed_solver_t *s = ud;
  g[0] = s->kidx < s->nknots
             ? s->rhs.lnca + NV_Ith_S(y, 0) - s->knots[s->kidx]
             : -1.0;
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The nodes where the log-log slope changes in some block (the ends count:
 * the continuation has slope 0).  Nodes inside a pure power law are not
 * kinks and cost no restart. */
static rc_status make_knots(effmed_solver_t *s) {
  const effmed_table_t *t = s->t;
  s->knots = malloc((size_t)t->npoints * sizeof *s->knots);
  if (!s->knots) return rc_error(RC_ENOMEM, "out of memory");
  int n = 0;
  for (int b = 0; b < t->nblocks; b++) {
    int lo = t->off[b], hi = t->off[b + 1] - 1;
    for (int i = lo; i <= hi; i++) {
      double left = i == lo ? 0.0 : t->slope[i - 1];
      double right = i == hi ? 0.0 : t->slope[i];
      if (fabs(left - right) > 1e-12 * fmax(1.0, fabs(left) + fabs(right)))
        s->knots[n++] = t->lca[i];
    }
  }
  qsort(s->knots, (size_t)n, sizeof *s->knots, cmp_double);
  int m = 0;
  for (int i = 0; i < n; i++)
    if (m == 0 || s->knots[i] > s->knots[m - 1]) s->knots[m++] = s->knots[i];
  s->nknots = m;
  return RC_OK;
}

static int gsl_rhs(double t, const double y[], double dydt[], void *ud) {
  effmed_solver_t *s = ud;
  s->rhs.nfe++;
  return effmed_rhs(&s->rhs, t, y[0], &dydt[0], NULL) ? GSL_EBADFUNC
                                                       : GSL_SUCCESS;
}

void effmed_solver_free(effmed_solver_t *s) {
  if (!s) return;
  if (s->cv) CVodeFree(&s->cv);
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->A) SUNMatDestroy(s->A);
  if (s->y) N_VDestroy(s->y);
  if (s->ctx) SUNContext_Free(&s->ctx);
  if (s->drv) gsl_odeiv2_driver_free(s->drv);
  free(s->rhs.hints);
  free(s->knots);
  free(s);
}

#define CV_CHECK(call)                                                       \
  do {                                                                       \
    int cv_flag_ = (call);                                                   \
    if (cv_flag_ < 0) {                                                      \
      char name_[64];                                                        \
      effmed_cv_flag_name(cv_flag_, name_, sizeof name_);                    \
      rc_status st_ = rc_error(RC_ESOLVER, "%s failed: %s %s", #call, name_, \
                               s->log.msg);                                  \
      effmed_solver_free(s);                                                 \
      return st_;                                                            \
    }                                                                        \
  } while (0)

static rc_status create_cvode(effmed_solver_t *s) {
  RC_TRY(effmed_sun_context_create(&s->ctx));
  s->y = N_VNew_Serial(1, s->ctx);
  s->A = s->y ? SUNDenseMatrix(1, 1, s->ctx) : NULL;
  s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->ctx) : NULL;
  s->cv = CVodeCreate(s->p.method == EFFMED_ADAMS ? CV_ADAMS : CV_BDF, s->ctx);
  if (!s->y || !s->A || !s->LS || !s->cv)
    return rc_error(RC_ENOMEM, "CVODE allocation failed");
  NV_Ith_S(s->y, 0) = 0.0;
  RC_TRY(effmed_sun_errors_to(s->ctx, s->cv, &s->log));
  return RC_OK;
}

rc_status effmed_solver_create(const effmed_params_t *p, const effmed_table_t *t,
                               effmed_solver_t **out) {
  *out = NULL;
  RC_TRY(effmed_params_check(p));
  if (!t) return rc_error(RC_EINTERNAL, "effmed_solver_create: NULL table");
  if (p->model == EFFMED_CONFINED && !t->has_chi)
    return rc_error(RC_EINPUT, "%s: the confined model needs a table "
                    "'ca,chi,eta_in'; this one has no chi column", t->path);
  if (p->model != EFFMED_CONFINED && t->has_chi)
    return rc_error(RC_EINPUT, "%s: the %s model takes a table 'ca,eta_in'; "
                    "this one has a chi column (use --model confined)",
                    t->path, effmed_model_name(p->model));
  effmed_solver_t *s = calloc(1, sizeof *s);
  if (!s) return rc_error(RC_ENOMEM, "out of memory");
  s->p = *p;
  s->t = t;
  int *hints = calloc((size_t)t->nblocks, sizeof *hints);
  effmed_rhs_init(&s->rhs, p, t, hints);
  if (!hints) {
    effmed_solver_free(s);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  double atol = p->rtol * EFFMED_TOL_SAFETY;
  if (p->method == EFFMED_RK8PD) {
    /* GSL's default error handler aborts (ecosystem.md §2) and library code
     * never aborts: statuses are returned and turned into messages.  The
     * handler is process-global; the CLI turns it off at start as well. */
    gsl_set_error_handler_off();
    s->sys = (gsl_odeiv2_system){.function = gsl_rhs, .jacobian = NULL,
                                 .dimension = 1, .params = s};
    s->drv = gsl_odeiv2_driver_alloc_y_new(&s->sys, gsl_odeiv2_step_rk8pd,
                                           1e-4, atol, 0.0);
    if (!s->drv) {
      effmed_solver_free(s);
      return rc_error(RC_ENOMEM, "gsl_odeiv2_driver_alloc_y_new failed");
    }
    gsl_odeiv2_driver_set_nmax(s->drv, (unsigned long)p->max_steps);
    *out = s;
    return RC_OK;
  }
  rc_status st = create_cvode(s);
  if (st == RC_OK) st = make_knots(s);
  if (st != RC_OK) {
    effmed_solver_free(s);
    return st;
  }
  CV_CHECK(CVodeInit(s->cv, cv_rhs, 0.0, s->y));
  CV_CHECK(CVodeSStolerances(s->cv, 0.0, atol));
  CV_CHECK(CVodeSetUserData(s->cv, s));
  CV_CHECK(CVodeSetLinearSolver(s->cv, s->LS, s->A));
  CV_CHECK(CVodeSetJacFn(s->cv, cv_jac));
  CV_CHECK(CVodeSetMaxNumSteps(s->cv, p->max_steps));
  CV_CHECK(CVodeRootInit(s->cv, 1, cv_root));
  CV_CHECK(CVodeSetNoInactiveRootWarn(s->cv));
  *out = s;
  return RC_OK;
}

static rc_status check_args(const effmed_solver_t *s, double ca, int nphi,
                            const double *phi) {
  if (!(ca > 0) || !isfinite(ca))
    return rc_error(RC_EINPUT, "Ca = %g; allowed: finite Ca > 0", ca);
  if (nphi < 1 || !phi)
    return rc_error(RC_EINPUT, "no phi values; allowed: one or more");
  for (int i = 0; i < nphi; i++) {
    if (!(phi[i] >= 0) || !isfinite(phi[i]))
      return rc_error(RC_EINPUT, "phi = %g; allowed: finite phi >= 0", phi[i]);
    if (i && phi[i] < phi[i - 1])
      return rc_error(RC_EINPUT, "phi = %g after %g; allowed: nondecreasing "
                      "phi values", phi[i], phi[i - 1]);
  }
  if (s->p.model == EFFMED_KRIEGER && phi[nphi - 1] >= s->p.phi_m)
    return rc_error(RC_EINPUT, "phi = %g >= phi_m = %g: the krieger model "
                    "diverges at phi_m; allowed: phi < phi_m",
                    phi[nphi - 1], s->p.phi_m);
  return RC_OK;
}

/* ln(DBL_MAX): eta/eta0 beyond it is not representable. */
#define EFFMED_YMAX 709.0

static rc_status store(double ca, double phi, double y,
                       double *eta, double *ca_eff) {
  if (!(y < EFFMED_YMAX))
    return rc_error(RC_ESOLVER, "eta/eta0 = exp(%g) overflows at phi = %g "
                    "(Ca = %g)", y, phi, ca);
  *eta = exp(y);
  if (ca_eff) *ca_eff = ca * *eta;
  return RC_OK;
}

static void add_cvode_stats(effmed_solver_t *s) {
  long nst = 0, nfe = 0, nje = 0, netf = 0;
  CVodeGetNumSteps(s->cv, &nst);
  CVodeGetNumRhsEvals(s->cv, &nfe);
  CVodeGetNumJacEvals(s->cv, &nje);
  CVodeGetNumErrTestFails(s->cv, &netf);
  s->st.steps += nst;
  s->st.rhs_evals += nfe;
  s->st.jac_evals += nje;
  s->st.err_test_fails += netf;
}

/* (Re)starts CVODE at (t0, y0), stopping at the next chi node or tend. */
static int restart(effmed_solver_t *s, double t0, double y0, double tend) {
  NV_Ith_S(s->y, 0) = y0;
  int flag = CVodeReInit(s->cv, t0, s->y);
  double stop = tend;
  if (s->p.model == EFFMED_CONFINED)
    for (int b = 0; b < s->t->nblocks; b++)
      if (s->t->chi[b] > t0 * (1 + 1e-14) && s->t->chi[b] < stop) {
        stop = s->t->chi[b];
        break;
      }
  if (flag >= 0) flag = CVodeSetStopTime(s->cv, stop);
  return flag;
}

/* The integrators see t (effmed_internal.h); tv[i] = t(phi[i]). */
static rc_status solve_cvode(effmed_solver_t *s, double ca, int nphi,
                             const double *phi, const double *tv, double *eta,
                             double *ca_eff, double *yend) {
  s->log.msg[0] = '\0';
  double lnca = s->rhs.lnca, tend = tv[nphi - 1];
  s->kidx = 0;
  while (s->kidx < s->nknots && s->knots[s->kidx] <= lnca) s->kidx++;
  int flag = restart(s, 0.0, 0.0, tend);
  double y = 0.0, tlast = 0.0; /* eta(0) = eta0 */
  rc_status st = RC_OK;
  for (int i = 0; i < nphi && st == RC_OK && flag >= 0;) {
    if (tv[i] == tlast) { /* phi = 0 or a repeated phi */
      st = store(ca, phi[i], y, &eta[i], ca_eff ? &ca_eff[i] : NULL);
      i++;
      continue;
    }
    sunrealtype t;
    flag = CVode(s->cv, tv[i], s->y, &t, CV_NORMAL);
    if (flag < 0) break;
    double yt = NV_Ith_S(s->y, 0);
    if (flag == CV_ROOT_RETURN) {
      /* At a Ca node: restart exactly on it, aim at the next one. */
      add_cvode_stats(s);
      yt = s->knots[s->kidx] - lnca;
      s->kidx++;
      flag = restart(s, t, yt, tend);
      if (t < tv[i]) continue;
    } else if (flag == CV_TSTOP_RETURN && t < tend) { /* at a chi node */
      add_cvode_stats(s);
      flag = restart(s, t, yt, tend);
      if (t < tv[i]) continue;
    }
    y = yt;
    tlast = tv[i];
    st = store(ca, phi[i], y, &eta[i], ca_eff ? &ca_eff[i] : NULL);
    i++;
  }
  if (flag < 0 && st == RC_OK) {
    /* On an error return CVODE leaves the last internal step's t and y. */
    char name[64];
    sunrealtype tcur = 0;
    CVodeGetCurrentTime(s->cv, &tcur);
    effmed_cv_flag_name(flag, name, sizeof name);
    double ycur = NV_Ith_S(s->y, 0);
    st = rc_error(RC_ESOLVER,
                  "CVODE (%s) stopped at phi = %.10g of %.10g (Ca = %g, "
                  "eta/eta0 = %.6g there): %s (CVODE, in its variable t: %s); "
                  "a looser --rtol or a larger --max-steps may help",
                  effmed_method_name(s->p.method),
                  effmed_phi_of_t(&s->rhs, (double)tcur), phi[nphi - 1], ca,
                  isfinite(ycur) && ycur < EFFMED_YMAX ? exp(ycur) : HUGE_VAL,
                  name, s->log.msg);
  }
  add_cvode_stats(s);
  *yend = y;
  return st;
}

static rc_status solve_gsl(effmed_solver_t *s, double ca, int nphi,
                           const double *phi, const double *tv, double *eta,
                           double *ca_eff, double *yend) {
  gsl_odeiv2_driver_reset_hstart(s->drv, fmin(1e-4, tv[nphi - 1]));
  s->rhs.nfe = 0;
  double t = 0.0, y[1] = {0.0};
  rc_status st = RC_OK;
  for (int i = 0; i < nphi && st == RC_OK; i++) {
    if (tv[i] > t) {
      int rc = gsl_odeiv2_driver_apply(s->drv, &t, tv[i], y);
      if (rc != GSL_SUCCESS) {
        st = rc_error(RC_ESOLVER,
                      "GSL rk8pd stopped at phi = %.10g of %.10g "
                      "(Ca = %g, eta/eta0 = %.4g there): %s; a looser --rtol "
                      "or a larger --max-steps may help",
                      effmed_phi_of_t(&s->rhs, t), phi[nphi - 1], ca, exp(y[0]),
                      rc == GSL_EMAXITER ? "too many steps" : gsl_strerror(rc));
        break;
      }
    }
    st = store(ca, phi[i], y[0], &eta[i], ca_eff ? &ca_eff[i] : NULL);
  }
  s->st.steps += (long)s->drv->e->count;
  s->st.err_test_fails += (long)s->drv->e->failed_steps;
  s->st.rhs_evals += s->rhs.nfe;
  *yend = y[0];
  return st;
}

rc_status effmed_solve(effmed_solver_t *s, double ca, int nphi,
                       const double *phi, double *eta_rel, double *ca_eff) {
  if (!s || !eta_rel) return rc_error(RC_EINTERNAL, "effmed_solve: NULL");
  RC_TRY(check_args(s, ca, nphi, phi));
  double *tv = calloc((size_t)nphi, sizeof *tv);
  if (!tv) return rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < nphi; i++) tv[i] = effmed_t_of_phi(&s->rhs, phi[i]);
  s->rhs.lnca = log(ca);
  s->st.solves++;
  double yend = 0.0;
  rc_status st;
  if (tv[nphi - 1] == 0.0) { /* nothing to integrate: eta(0) = eta0 */
    for (int i = 0; i < nphi; i++) {
      eta_rel[i] = 1.0;
      if (ca_eff) ca_eff[i] = ca;
    }
    st = RC_OK;
  } else if (s->p.method == EFFMED_RK8PD) {
    st = solve_gsl(s, ca, nphi, phi, tv, eta_rel, ca_eff, &yend);
  } else {
    st = solve_cvode(s, ca, nphi, phi, tv, eta_rel, ca_eff, &yend);
  }
  /* eta grows monotonically (eta_in > 0), so Ca_eff spans [Ca, Ca e^yend]
   * and chi spans [0, chi(phi_end)]: compare with the table's ends. */
  const effmed_table_t *t = s->t;
  int c = 0;
  if (ca < t->ca_min) c |= EFFMED_CONT_CA_LOW;
  if (ca * exp(yend) > t->ca_max) c |= EFFMED_CONT_CA_HIGH;
  if (s->p.model == EFFMED_CONFINED) {
    if (t->chi[0] > 0) c |= EFFMED_CONT_CHI_LOW;
    if (tv[nphi - 1] > t->chi[t->nblocks - 1]) c |= EFFMED_CONT_CHI_HIGH;
  }
  s->st.continuation = c;
  free(tv);
  return st;
}

rc_status effmed_solver_stats(const effmed_solver_t *s, effmed_stats_t *st) {
  if (!s || !st) return rc_error(RC_EINTERNAL, "effmed_solver_stats: NULL");
  *st = s->st;
  return RC_OK;
}
