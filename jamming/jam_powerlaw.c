/* Shear-thinning power law eta = A Ca^q on a window of Ca.  The paper
 * finds q ~ -0.5 for the suspension (fig_visc) and, in the critical
 * jamming scenario, q ~ p - 1 with p the eq_HB exponent. */
#include <math.h>
#include <stdio.h>

#include "jam_nlfit.h"

enum { P_A, P_Q, P_NP };

static int pl_eval(const double *t, double *f, double *J, void *ctx) {
  const jam_pts *d = ctx;
  for (int i = 0; i < d->n; i++) {
    double pw = pow(d->x[i], t[P_Q]);
    f[i] = (t[P_A] * pw - d->y[i]) / d->s[i];
    if (J) {
      J[(size_t)i * P_NP + P_A] = pw / d->s[i];
      J[(size_t)i * P_NP + P_Q] = t[P_A] * pw * log(d->x[i]) / d->s[i];
    }
  }
  return 0;
}

rc_status jam_fit_powerlaw(const jam_data *d, const jam_fit_opts *o,
                           jam_fit *out) {
  *out = (jam_fit){.kind = "powerlaw", .model = "eta = A*ca^q"};
  const char *src = d->source ? d->source : "data";
  jam_sel sel;
  RC_TRY(jam_select(d, o, JAM_NEED_XPOS | JAM_NEED_YPOS, P_NP + 1,
                    "powerlaw", &sel, out));
  jam_pts pts;
  rc_status st = jam_pts_make(d, &sel, &pts);
  jam_sel_free(&sel);
  RC_TRY(st);
  /* The log-log straight line is the exact answer for noise-free data and
   * an excellent start otherwise; the nonlinear refinement then weights
   * the residuals as asked (sigma column or relative). */
  double a, b, start[P_NP];
  st = jam_loglog_line(pts.n, pts.x, pts.y, &a, &b);
  if (st) {
    jam_pts_free(&pts);
    return rc_error(RC_EINPUT, "%s: powerlaw fit: Ca values must differ",
                    src);
  }
  start[P_A] = exp(a);
  start[P_Q] = b;
  const jam_nlpar par[P_NP] = {{.name = "A"}, {.name = "q"}};
  char what[1200];
  snprintf(what, sizeof what, "%s: powerlaw fit", src);
  jam_nlproblem pb = {.n = (size_t)pts.n, .p = P_NP, .par = par,
                      .eval = pl_eval, .ctx = &pts, .what = what};
  return jam_fit_points(&pb, 1, start, &pts, out);
}
