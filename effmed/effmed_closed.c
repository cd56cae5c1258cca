/* Closed forms of sec_effmed and the exact solution of the dilute and
 * krieger models for any one-dimensional table: the references every
 * accuracy test and the work-precision report compare against. */
#include <math.h>

#include "effmed_internal.h"

rc_status effmed_closed_exp(double k, double phi, double *eta_rel) {
  if (!(phi >= 0) || !isfinite(k))
    return rc_error(RC_EINPUT, "eq_lim_visceff1: k = %g, phi = %g; allowed: "
                    "finite k, phi >= 0", k, phi);
  *eta_rel = exp(k * phi); /* eq_lim_visceff1 */
  return RC_OK;
}

rc_status effmed_closed_kd(double k, double phi, double phi_m, double *eta_rel) {
  if (!(phi >= 0 && phi < phi_m) || !isfinite(k))
    return rc_error(RC_EINPUT, "eq_lim_visceff2: k = %g, phi = %g, phi_m = %g; "
                    "allowed: finite k, 0 <= phi < phi_m", k, phi, phi_m);
  /* eq_lim_visceff2 (phi_m = 1): (1 - phi)^-k; log1p keeps small phi exact. */
  *eta_rel = exp(-k * phi_m * log1p(-phi / phi_m));
  return RC_OK;
}

rc_status effmed_closed_powerlaw(double k, double x, double n, double ca,
                                 double phi, double *eta_rel) {
  if (!(phi >= 0) || !(ca > 0) || !(n > -1) || !isfinite(k) || !isfinite(x))
    return rc_error(RC_EINPUT, "eq_lim2_visceff1: k = %g, x = %g, n = %g, "
                    "Ca = %g, phi = %g; allowed: finite k and x, n > -1, "
                    "Ca > 0, phi >= 0", k, x, n, ca, phi);
  double p = pow(phi, 1.0 + n) / (1.0 + n);
  if (x == 0) {
    *eta_rel = exp(k * p);
    return RC_OK;
  }
  double a = x * k * p * pow(ca, -x); /* eq_lim2_visceff1 */
  if (!(a > -1))
    return rc_error(RC_EINPUT, "eq_lim2_visceff1 diverges before phi = %g "
                    "(x = %g < 0)", phi, x);
  *eta_rel = exp(log1p(a) / x);
  return RC_OK;
}

/* Integrates dy/dtau = eta_in(ln Ca + y) exactly through the pieces of the
 * log-log-linear interpolant: on a piece of slope sigma with eta_in = E0 at
 * the piece's entry, exp(-sigma y) falls linearly in tau. */
static double exact_1d_y(const effmed_table_t *t, double lnca, double tau) {
  const double *l = t->lca, *e = t->leta;
  int m = t->off[1];
  /* seg -1: below l[0]; 0..m-2: [l[seg], l[seg+1]); m-1: above l[m-1].
   * The piece is tracked by index, not recomputed from y, so that rounding
   * at a node cannot send the walk back into the piece it left. */
  double lc = lnca;
  int seg = lc < l[0] ? -1 : m - 1;
  for (int i = 0; seg == m - 1 && i + 1 < m; i++)
    if (lc < l[i + 1]) seg = i;
  double y = 0.0, tau0 = 0.0;
  for (;;) {
    double sigma, E0, lnext;
    lc = lnca + y;
    if (seg < 0) {
      sigma = 0;
      E0 = exp(e[0]);
      lnext = l[0];
    } else if (seg >= m - 1) {
      sigma = 0;
      E0 = exp(e[m - 1]);
      lnext = INFINITY;
    } else {
      sigma = t->slope[seg];
      E0 = exp(e[seg] + sigma * (lc - l[seg]));
      lnext = l[seg + 1];
    }
    double dtau = tau - tau0;
    double ds_b = fmax(0.0, lnext - lc); /* y to the next node */
    double dtau_b = INFINITY;
    if (isfinite(ds_b))
      dtau_b = sigma == 0 ? ds_b / E0 : -expm1(-sigma * ds_b) / (sigma * E0);
    if (dtau <= dtau_b)
      return y + (sigma == 0 ? E0 * dtau : -log1p(-sigma * E0 * dtau) / sigma);
    tau0 += dtau_b;
    y = lnext - lnca;
    seg++;
  }
}

rc_status effmed_exact_1d(const effmed_table_t *t, const effmed_params_t *p,
                          double ca, double phi, double *eta_rel) {
  if (!t || !p || !eta_rel)
    return rc_error(RC_EINTERNAL, "effmed_exact_1d: NULL");
  if (t->has_chi || p->model == EFFMED_CONFINED)
    return rc_error(RC_EINPUT, "effmed_exact_1d: only the dilute and krieger "
                    "models with a 'ca,eta_in' table have this solution");
  if (!(ca > 0) || !(phi >= 0))
    return rc_error(RC_EINPUT, "effmed_exact_1d: Ca = %g, phi = %g; allowed: "
                    "Ca > 0, phi >= 0", ca, phi);
  double tau = phi;
  if (p->model == EFFMED_KRIEGER) {
    if (!(phi < p->phi_m))
      return rc_error(RC_EINPUT, "phi = %g >= phi_m = %g", phi, p->phi_m);
    tau = -p->phi_m * log1p(-phi / p->phi_m); /* d tau = d phi/(1 - phi/phi_m) */
  }
  *eta_rel = exp(exact_1d_y(t, log(ca), tau));
  return RC_OK;
}
