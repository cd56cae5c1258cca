/* Yield stress power law of sec_yieldstress / fig_yieldstress:
 * sigma_y = A (phi - phi_c)^n; the paper finds n ~ 2.5 +- 0.5 and
 * phi_c ~ 0.66.  A free phi_c is kept below the smallest phi fitted
 * (phi_c = min(phi) - e^u) so that the power never sees a negative base. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "jam_nlfit.h"

enum { Y_A, Y_PHIC, Y_N, Y_NP };

static int yield_eval(const double *t, double *f, double *J, void *ctx) {
  const jam_pts *d = ctx;
  for (int i = 0; i < d->n; i++) {
    double dp = d->x[i] - t[Y_PHIC];
    if (!(dp > 0)) return 1;
    double pw = pow(dp, t[Y_N]), m = t[Y_A] * pw;
    f[i] = (m - d->y[i]) / d->s[i];
    if (J) {
      double *row = J + (size_t)i * Y_NP;
      row[Y_A] = pw / d->s[i];
      row[Y_PHIC] = -t[Y_N] * m / dp / d->s[i];
      row[Y_N] = m * log(dp) / d->s[i];
    }
  }
  return 0;
}

rc_status jam_fit_yield(const jam_data *d, const jam_fit_opts *o,
                        jam_fit *out) {
  *out = (jam_fit){.kind = "yield", .model = "sigma_y = A*(phi - phi_c)^n"};
  const char *src = d->source ? d->source : "data";
  jam_fit_opts oo = *o;
  if (o->fix_phic) {
    if (!isfinite(o->phic))
      return rc_error(RC_EINPUT, "yield fit: fixed phi_c is not finite");
    /* Below phi_c the yield stress vanishes (sec_yieldstress): such rows
     * carry no information on A, n and are left out, but not silently. */
    if (oo.window_lo <= o->phic)
      oo.window_lo = nextafter(o->phic, HUGE_VAL);
  }
  int nfree = o->fix_phic ? 2 : 3;
  jam_sel sel;
  rc_status st = jam_select(d, &oo, JAM_NEED_YPOS, nfree + 1, "yield", &sel,
                            out);
  if (st && o->fix_phic) {
    int above = 0;
    for (int i = 0; i < d->n; i++) above += d->x[i] > o->phic;
    if (above == 0)
      return rc_error(RC_EINPUT,
                      "%s: every phi is <= phi_c = %g: no yield stress to "
                      "fit (rows must have phi > phi_c)",
                      src, o->phic);
  }
  RC_TRY(st);
  jam_pts pts;
  st = jam_pts_make(d, &sel, &pts);
  jam_sel_free(&sel);
  RC_TRY(st);
  double pmin = HUGE_VAL, pmax = -HUGE_VAL;
  for (int i = 0; i < pts.n; i++) {
    if (pts.x[i] < pmin) pmin = pts.x[i];
    if (pts.x[i] > pmax) pmax = pts.x[i];
  }
  jam_nlpar par[Y_NP] = {
      {.name = "A"},
      {.name = "phi_c", .map = JAM_MAP_UPPER, .hi = pmin,
       .fixed = o->fix_phic},
      {.name = "n"}};
  if (!o->fix_phic && !(pmax > pmin)) {
    jam_pts_free(&pts);
    return rc_error(RC_EINPUT,
                    "%s: yield fit with free phi_c needs rows at more than "
                    "one phi", src);
  }
  /* Starts: for trial phi_c at a few distances below min(phi), a straight
   * line through ln sigma_y against ln(phi - phi_c). */
  static const double frac[] = {0.01, 0.05, 0.2, 0.6, 1.5};
  int ntrial = o->fix_phic ? 1 : 5;
  double starts[5 * Y_NP];
  double *dp = malloc((size_t)pts.n * sizeof(double));
  int ns = 0;
  for (int s = 0; s < ntrial && dp; s++) {
    double pc = o->fix_phic ? o->phic : pmin - frac[s] * (pmax - pmin), a, b;
    for (int i = 0; i < pts.n; i++) dp[i] = pts.x[i] - pc;
    if (jam_loglog_line(pts.n, dp, pts.y, &a, &b)) continue;
    starts[ns * Y_NP + Y_A] = exp(a);
    starts[ns * Y_NP + Y_PHIC] = pc;
    starts[ns * Y_NP + Y_N] = b;
    ns++;
  }
  free(dp);
  char what[1200];
  snprintf(what, sizeof what, "%s: yield fit", src);
  if (ns == 0) {
    jam_pts_free(&pts);
    return rc_error(RC_EINPUT, "%s: no starting point (phi all equal?)",
                    what);
  }
  jam_nlproblem pb = {.n = (size_t)pts.n, .p = Y_NP, .par = par,
                      .eval = yield_eval, .ctx = &pts, .what = what};
  return jam_fit_points(&pb, ns, starts, &pts, out);
}
