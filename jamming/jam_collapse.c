/* Critical jamming collapse (sec "Critical jamming scenario", fig_critscal;
 * Olsson & Teitel 2007, physics.md 4g).  The ansatz
 *     sigma/|dphi|^Delta = F_pm( Ca/|dphi|^(beta+Delta) ),  dphi = phi-phi_c,
 * with one branch F_- below and one F_+ above phi_c.  In logarithms,
 * Y = ln sigma - Delta L and X = ln Ca - (beta+Delta) L with L = ln|dphi|;
 * each branch's master curve is a polynomial of degree K in X (scaled to
 * [-1, 1] over the branch at the start), and the residual is the vertical
 * distance Y - g_pm(X), i.e. the relative deviation of sigma from the
 * collapsed curve.
 *
 * Why a joint least-squares fit rather than Nelder-Mead on a master-curve
 * distance: the cost is then smooth in (phi_c, beta, Delta) for a fixed
 * split of the rows into the two branches, the trust-region solver of
 * jam_nlfit.c applies, and the covariance of the exponents includes their
 * correlation with the master curves.  The only discontinuity, a row
 * changing branch, is removed by fitting every split between consecutive
 * distinct phi separately (phi_c confined to that gap) and keeping the
 * lowest chi^2.  Starting points come from a fixed grid screened by the
 * variable-projection cost (the curves solved linearly), so the result is
 * deterministic. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

#include "jam_nlfit.h"

enum { K_PHIC, K_BETA, K_DELTA, K_NHEAD, K_MAXDEG = 8 };

typedef struct {
  jam_pts p;       /* x = Ca, y = sigma, aux = phi, s = log-residual scale */
  int deg;         /* polynomial degree K */
  int *above;      /* 1 for rows on the phi > phi_c branch */
  double x0[2], xs[2]; /* per-branch centre and half-width of X */
} coll_t;

static int ncoef(const coll_t *c) { return c->deg + 1; }

/* X, Y and L of row i at (phi_c, beta, Delta). */
static int xyl(const coll_t *c, const double *t, int i, double *X, double *Y,
               double *L) {
  double dp = fabs(c->p.aux[i] - t[K_PHIC]);
  if (!(dp > 0)) return 1;
  *L = log(dp);
  *X = log(c->p.x[i]) - (t[K_BETA] + t[K_DELTA]) * *L;
  *Y = log(c->p.y[i]) - t[K_DELTA] * *L;
  return 0;
}

static int coll_eval(const double *t, double *f, double *J, void *ctx) {
  const coll_t *c = ctx;
  int nc = ncoef(c);
  size_t p = K_NHEAD + 2 * (size_t)nc;
  for (int i = 0; i < c->p.n; i++) {
    double X, Y, L;
    if (xyl(c, t, i, &X, &Y, &L)) return 1;
    int b = c->above[i];
    const double *a = t + K_NHEAD + b * nc;
    double u = (X - c->x0[b]) / c->xs[b], g = 0, dg = 0, pk = 1;
    /* Horner would be faster; the explicit powers are reused for J. */
    double pw[K_MAXDEG + 1];
    for (int k = 0; k < nc; k++) {
      pw[k] = pk;
      g += a[k] * pk;
      pk *= u;
    }
    for (int k = 1; k < nc; k++) dg += k * a[k] * pw[k - 1];
    dg /= c->xs[b]; /* dg/dX */
    double w = c->p.s[i];
    f[i] = (Y - g) / w;
    if (J) {
      double *row = J + (size_t)i * p;
      double dL = -1.0 / (c->p.aux[i] - t[K_PHIC]); /* dL/dphi_c */
      memset(row, 0, p * sizeof(double));
      row[K_PHIC] = dL * ((t[K_BETA] + t[K_DELTA]) * dg - t[K_DELTA]) / w;
      row[K_BETA] = dg * L / w;
      row[K_DELTA] = (dg - 1.0) * L / w;
      for (int k = 0; k < nc; k++) row[K_NHEAD + b * nc + k] = -pw[k] / w;
    }
  }
  return 0;
}

/* Sets the per-branch scaling of X at the start t. */
static int set_scaling(coll_t *c, const double *t) {
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  for (int i = 0; i < c->p.n; i++) {
    double X, Y, L;
    if (xyl(c, t, i, &X, &Y, &L)) return 1;
    int b = c->above[i];
    if (X < lo[b]) lo[b] = X;
    if (X > hi[b]) hi[b] = X;
  }
  for (int b = 0; b < 2; b++) {
    c->x0[b] = 0.5 * (lo[b] + hi[b]);
    c->xs[b] = hi[b] > lo[b] ? 0.5 * (hi[b] - lo[b]) : 1.0;
  }
  return 0;
}

/* Variable projection: at fixed (phi_c, beta, Delta) the master curves are
 * linear least squares; fills their coefficients into t and returns the
 * cost (HUGE_VAL if undefined).  Normal equations are adequate: u is in
 * [-1, 1] and K <= 8. */
static double vp_cost(coll_t *c, double *t) {
  if (set_scaling(c, t)) return HUGE_VAL;
  int nc = ncoef(c);
  double cost = 0;
  for (int b = 0; b < 2; b++) {
    double A[(K_MAXDEG + 1) * (K_MAXDEG + 1)] = {0}, r[K_MAXDEG + 1] = {0};
    for (int i = 0; i < c->p.n; i++) {
      if (c->above[i] != b) continue;
      double X, Y, L, pw[K_MAXDEG + 1], pk = 1, w2;
      if (xyl(c, t, i, &X, &Y, &L)) return HUGE_VAL;
      double u = (X - c->x0[b]) / c->xs[b];
      w2 = 1.0 / (c->p.s[i] * c->p.s[i]);
      for (int k = 0; k < nc; k++, pk *= u) pw[k] = pk;
      for (int k = 0; k < nc; k++) {
        r[k] += w2 * pw[k] * Y;
        for (int l = 0; l < nc; l++) A[k * nc + l] += w2 * pw[k] * pw[l];
      }
    }
    gsl_matrix_view Av = gsl_matrix_view_array(A, (size_t)nc, (size_t)nc);
    gsl_vector_view rv = gsl_vector_view_array(r, (size_t)nc);
    gsl_vector_view av = gsl_vector_view_array(t + K_NHEAD + b * nc,
                                               (size_t)nc);
    if (gsl_linalg_cholesky_decomp1(&Av.matrix) ||
        gsl_linalg_cholesky_solve(&Av.matrix, &rv.vector, &av.vector))
      return HUGE_VAL;
  }
  for (int i = 0; i < c->p.n; i++) {
    double X, Y, L, g = 0, pk = 1;
    if (xyl(c, t, i, &X, &Y, &L)) return HUGE_VAL;
    int b = c->above[i];
    double u = (X - c->x0[b]) / c->xs[b];
    for (int k = 0; k < nc; k++, pk *= u) g += t[K_NHEAD + b * nc + k] * pk;
    double e = (Y - g) / c->p.s[i];
    cost += e * e;
  }
  return isfinite(cost) ? cost : HUGE_VAL;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

rc_status jam_fit_collapse(const jam_data *d, const jam_fit_opts *o,
                           jam_fit *out) {
  *out = (jam_fit){
      .kind = "collapse",
      .model = "ln(sigma/|phi-phi_c|^Delta) = g_pm(ln(ca/|phi-phi_c|^(beta+"
               "Delta))), g_pm polynomials of degree K"};
  const char *src = d->source ? d->source : "data";
  char where[1200], what[1200];
  snprintf(what, sizeof what, "%s: collapse fit", src);
  int K = o->degree;
  if (K < 1 || K > K_MAXDEG)
    return rc_error(RC_EINPUT, "collapse fit: degree %d not in 1..%d", K,
                    (int)K_MAXDEG);
  int nc = K + 1, np = K_NHEAD + 2 * nc;
  int nfree = np - (o->fix_phic ? 1 : 0);
  jam_sel sel;
  RC_TRY(jam_select(d, o, JAM_NEED_XPOS | JAM_NEED_YPOS | JAM_NEED_AUX,
                    nfree + 1, "collapse", &sel, out));
  coll_t c = {.deg = K};
  rc_status st = jam_pts_make(d, &sel, &c.p);
  /* Residuals are in ln sigma: an error column becomes err/sigma; the
   * relative and unit weightings are both a unit scale in logarithms. */
  for (int j = 0; j < c.p.n; j++)
    c.p.s[j] = !strcmp(sel.weighting, "sigma") ? c.p.s[j] / c.p.y[j] : 1.0;
  out->weighting = !strcmp(sel.weighting, "sigma") ? "sigma (err/sigma in ln "
                                                     "sigma)"
                                                   : "unit in ln sigma";
  c.above = malloc((size_t)(c.p.n > 0 ? c.p.n : 1) * sizeof(int));
  double *u = malloc((size_t)(c.p.n > 0 ? c.p.n : 1) * sizeof(double));
  if (!st && (!c.above || !u)) st = rc_error(RC_ENOMEM, "out of memory");
  int nu = 0;
  for (int j = 0; j < c.p.n && !st; j++) {
    if (o->fix_phic && c.p.aux[j] == o->phic)
      st = rc_error(RC_EINPUT,
                    "%s: phi = phi_c = %g: |phi - phi_c| = 0 cannot be "
                    "rescaled (leave the row out or move phi_c)",
                    jam_loc(d, sel.idx[j], where, sizeof where), o->phic);
    u[j] = c.p.aux[j];
  }
  if (!st) {
    qsort(u, (size_t)c.p.n, sizeof *u, cmp_double);
    for (int j = 0; j < c.p.n; j++)
      if (nu == 0 || u[j] > u[nu - 1]) u[nu++] = u[j];
  }
  /* Splits: phi_c in the gap (u[k], u[k+1]), or the fixed phi_c. */
  double best = HUGE_VAL;
  jam_nlsol bsol;
  int tried = 0, nstarts = 0;
  double bsplit[2] = {0, 0};
  int nb_best = 0;
  for (int k = 0; k + 1 < nu && !st; k++) {
    double glo = u[k], ghi = u[k + 1];
    if (o->fix_phic && !(o->phic > glo && o->phic < ghi)) continue;
    /* Two distinct phi per branch: one curve alone says nothing about the
     * exponents. */
    if (k + 1 < 2 || nu - (k + 1) < 2) continue;
    int nb = 0;
    for (int j = 0; j < c.p.n; j++) {
      c.above[j] = c.p.aux[j] > glo;
      nb += !c.above[j];
    }
    if (nb < nc + 1 || c.p.n - nb < nc + 1) continue;
    tried++;
    /* Screening grid for the start. */
    static const double fpos[] = {0.25, 0.5, 0.75};
    static const double gD[] = {0.5, 1.0, 2.0, 3.0, 4.5};
    static const double gp[] = {0.3, 0.45, 0.6, 0.75, 0.9};
    double t[JAM_NL_MAXP], tb[JAM_NL_MAXP], cb = HUGE_VAL;
    for (int a = 0; a < (o->fix_phic ? 1 : 3); a++)
      for (int i = 0; i < 5; i++)
        for (int m = 0; m < 5; m++) {
          memset(t, 0, sizeof t);
          t[K_PHIC] = o->fix_phic ? o->phic : glo + fpos[a] * (ghi - glo);
          t[K_DELTA] = gD[i];
          t[K_BETA] = gD[i] * (1.0 / gp[m] - 1.0);
          double cv = vp_cost(&c, t);
          if (cv < cb) {
            cb = cv;
            memcpy(tb, t, sizeof t);
          }
        }
    if (!(cb < HUGE_VAL)) continue;
    set_scaling(&c, tb);
    vp_cost(&c, tb); /* coefficients for the scaling just set */
    jam_nlpar par[JAM_NL_MAXP];
    memset(par, 0, sizeof par);
    par[K_PHIC] = (jam_nlpar){.name = "phi_c", .map = JAM_MAP_INTERVAL,
                              .lo = glo, .hi = ghi, .fixed = o->fix_phic};
    par[K_BETA].name = "beta";
    par[K_DELTA].name = "Delta";
    for (int j = K_NHEAD; j < np; j++) par[j].name = "master-curve coefficient";
    jam_nlproblem pb = {.n = (size_t)c.p.n, .p = (size_t)np, .par = par,
                        .eval = coll_eval, .ctx = &c, .what = what};
    jam_nlsol sol;
    nstarts++;
    if (jam_nlfit_run(&pb, 1, tb, &sol)) continue;
    if (sol.chi2 < best) {
      best = sol.chi2;
      bsol = sol;
      bsplit[0] = glo;
      bsplit[1] = ghi;
      nb_best = nb;
    }
  }
  if (!st && tried == 0)
    st = rc_error(RC_EINPUT,
                  "%s: no split of the rows into two branches with at least "
                  "two distinct phi and %d rows each%s (phi values: %d "
                  "distinct)",
                  what, nc + 1,
                  o->fix_phic ? " around the fixed phi_c" : "", nu);
  if (!st && !(best < HUGE_VAL))
    st = rc_error(RC_ESOLVER,
                  "%s: no branch split gave a determined fit (%s)", what,
                  rc_last_error());
  if (!st) {
    jam_nlpar par[K_NHEAD] = {
        {.name = "phi_c", .fixed = o->fix_phic}, {.name = "beta"},
        {.name = "Delta"}};
    jam_fit_fill(out, &bsol, K_NHEAD, par);
    out->starts = nstarts;
    double b = bsol.theta[K_BETA], D = bsol.theta[K_DELTA];
    jam_fit_extra(out, "collapse_rms", sqrt(bsol.chi2 / bsol.dof));
    /* p = Delta/(beta+Delta) and its error by the delta method with the
     * full covariance (beta and Delta are strongly correlated). */
    size_t P = (size_t)np;
    double z = b + D, gb = -D / (z * z), gd = b / (z * z);
    double vp = gb * gb * bsol.cov[K_BETA * P + K_BETA] +
                2 * gb * gd * bsol.cov[K_BETA * P + K_DELTA] +
                gd * gd * bsol.cov[K_DELTA * P + K_DELTA];
    jam_fit_extra(out, "p_critical", D / z);
    jam_fit_extra(out, "p_critical_err", vp > 0 ? sqrt(vp) : 0.0);
    jam_fit_extra(out, "n_below", nb_best);
    jam_fit_extra(out, "n_above", c.p.n - nb_best);
    jam_fit_extra(out, "degree", K);
    jam_fit_extra(out, "phi_gap_lo", bsplit[0]);
    jam_fit_extra(out, "phi_gap_hi", bsplit[1]);
    out->errors = "sqrt(diag((J^T W J)^-1) * chi2/dof) of the joint fit of "
                  "(phi_c, beta, Delta) and both master curves at the optimum "
                  "(covariance, not bootstrap)";
  }
  free(u);
  free(c.above);
  jam_pts_free(&c.p);
  jam_sel_free(&sel);
  return st;
}
