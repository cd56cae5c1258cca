/* Herschel-Bulkley fit, eq_HB: sigma-hat = sigma-hat_y + k Ca^p, where
 * sigma-hat = sigma r/kappa_S = Ca_eff (sec_yieldstress).  The paper finds
 * p = 0.56 +- 0.05 (simulation) and 0.61 (experiment). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "jam_nlfit.h"

enum { HB_SY, HB_K, HB_P, HB_NP };

static int hb_eval(const double *t, double *f, double *J, void *ctx) {
  const jam_pts *d = ctx;
  for (int i = 0; i < d->n; i++) {
    double cp = pow(d->x[i], t[HB_P]);
    f[i] = (t[HB_SY] + t[HB_K] * cp - d->y[i]) / d->s[i];
    if (J) {
      double *row = J + (size_t)i * HB_NP;
      row[HB_SY] = 1.0 / d->s[i];
      row[HB_K] = cp / d->s[i];
      row[HB_P] = t[HB_K] * cp * log(d->x[i]) / d->s[i];
    }
  }
  return 0;
}

rc_status jam_fit_hb(const jam_data *d, const jam_fit_opts *o, jam_fit *out) {
  *out = (jam_fit){.kind = "hb", .model = "sigma = sigma_y + k*ca^p"};
  jam_sel sel;
  RC_TRY(jam_select(d, o, JAM_NEED_XPOS, HB_NP + 1, "hb", &sel, out));
  jam_pts pts;
  rc_status st = jam_pts_make(d, &sel, &pts);
  jam_sel_free(&sel);
  RC_TRY(st);
  const jam_nlpar par[HB_NP] = {{.name = "sigma_y"}, {.name = "k"},
                                {.name = "p"}};
  /* Starts: straight lines through ln(sigma - s0) against ln Ca for a few
   * trial yield stresses s0 below the smallest stress; the cost has
   * separate valleys for sigma_y ~ 0 and sigma_y ~ min(sigma). */
  double ymin = HUGE_VAL;
  for (int i = 0; i < pts.n; i++)
    if (pts.y[i] < ymin) ymin = pts.y[i];
  static const double frac[] = {0.0, 0.5, 0.9};
  double starts[3 * HB_NP], *tmp = malloc((size_t)pts.n * sizeof(double));
  int ns = 0;
  for (int s = 0; s < 3 && tmp; s++) {
    double s0 = ymin > 0 ? frac[s] * ymin : 0.0, a, b;
    for (int i = 0; i < pts.n; i++) tmp[i] = pts.y[i] - s0;
    if (jam_loglog_line(pts.n, pts.x, tmp, &a, &b)) continue;
    starts[ns * HB_NP + HB_SY] = s0;
    starts[ns * HB_NP + HB_K] = exp(a);
    starts[ns * HB_NP + HB_P] = b;
    ns++;
  }
  free(tmp);
  if (ns == 0) {
    jam_pts_free(&pts);
    return rc_error(RC_EINPUT,
                    "%s: hb fit: no starting point (need at least two rows "
                    "with sigma above the smallest one and distinct Ca)",
                    d->source ? d->source : "data");
  }
  char what[1200];
  snprintf(what, sizeof what, "%s: hb fit", d->source ? d->source : "data");
  jam_nlproblem pb = {.n = (size_t)pts.n, .p = HB_NP, .par = par,
                      .eval = hb_eval, .ctx = &pts, .what = what};
  return jam_fit_points(&pb, ns, starts, &pts, out);
}
