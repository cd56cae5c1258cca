/* Toy tables that realise the closed forms of sec_effmed, and the error of
 * an integration against them. */
#include <math.h>
#include <stdlib.h>

#include "effmed_internal.h"
#include "rc_clock.h"

static int is_third(double n) { return fabs(n - 1.0 / 3.0) < 1e-12; }

static rc_status check_toy(const effmed_toy_t *toy, const effmed_params_t *p) {
  if (!toy || !p) return rc_error(RC_EINTERNAL, "toy: NULL");
  if (!(toy->k > 0) || !isfinite(toy->k) || !isfinite(toy->x))
    return rc_error(RC_EINPUT, "toy k = %g, x = %g; allowed: k > 0, finite x",
                    toy->k, toy->x);
  if (p->model == EFFMED_CONFINED ? !(toy->n == 0 || is_third(toy->n))
                                  : toy->n != 0)
    return rc_error(RC_EINPUT, "toy n = %g with the %s model; allowed: n = 0%s",
                    toy->n, effmed_model_name(p->model),
                    p->model == EFFMED_CONFINED ? " or 1/3 (through chi)"
                                                : " (phi^n needs chi: confined)");
  return RC_OK;
}

rc_status effmed_toy_table(const effmed_toy_t *toy, const effmed_params_t *p,
                           double ca_lo, double ca_hi, effmed_table_t **out) {
  *out = NULL;
  RC_TRY(check_toy(toy, p));
  if (!(ca_lo > 0 && ca_hi > ca_lo))
    return rc_error(RC_EINPUT, "toy Ca range [%g, %g]; allowed: 0 < lo < hi",
                    ca_lo, ca_hi);
  /* One point per decade: a power law is exact under log-log interpolation
   * with any number of points; several keep the segment search honest. */
  int m = (int)ceil(log10(ca_hi / ca_lo)) + 1;
  int nb = p->model == EFFMED_CONFINED ? 2 : 1;
  double *v = malloc((size_t)(3 * m * nb) * sizeof *v);
  if (!v) return rc_error(RC_ENOMEM, "out of memory");
  double *ca = v, *chi = v + m * nb, *eta = v + 2 * m * nb;
  /* Confined: phi^n = (v_c^(1/3) chi / (2c))^(3n) by eq_conf_mapping; for
   * n = 1/3 that is linear in chi, so blocks at chi(phi = 1e-18) and
   * chi(phi = 1) reproduce it exactly under linear interpolation in chi
   * (see effmed.h for why there is no chi = 0 block). */
  double chi1 = 2.0 * p->c / cbrt(p->v_c);
  double chib[2] = {1e-6 * chi1, chi1};
  for (int b = 0; b < nb; b++)
    for (int i = 0; i < m; i++) {
      int j = b * m + i;
      ca[j] = i == m - 1 ? ca_hi : ca_lo * pow(10.0, i);
      chi[j] = chib[b];
      double phin = 1.0;
      if (nb == 2 && is_third(toy->n)) phin = chib[b] / chi1;
      eta[j] = toy->k * pow(ca[j], -toy->x) * phin;
    }
  rc_status st = effmed_table_create(m * nb, ca, nb == 2 ? chi : NULL, eta,
                                     "toy table", out);
  free(v);
  return st;
}

rc_status effmed_toy_exact(const effmed_toy_t *toy, const effmed_params_t *p,
                           double ca, double phi, double *eta_rel) {
  RC_TRY(check_toy(toy, p));
  if (p->model != EFFMED_KRIEGER)
    return effmed_closed_powerlaw(toy->k, toy->x, toy->n, ca, phi, eta_rel);
  if (toy->x == 0) return effmed_closed_kd(toy->k, phi, p->phi_m, eta_rel);
  if (!(phi < p->phi_m))
    return rc_error(RC_EINPUT, "phi = %g >= phi_m = %g", phi, p->phi_m);
  /* Same integration as eq_lim2_visceff1 with d tau = d phi/(1 - phi/phi_m). */
  double tau = -p->phi_m * log1p(-phi / p->phi_m);
  double a = toy->x * toy->k * tau * pow(ca, -toy->x);
  if (!(a > -1)) return rc_error(RC_EINPUT, "toy diverges before phi = %g", phi);
  *eta_rel = exp(log1p(a) / toy->x);
  return RC_OK;
}

typedef rc_status (*ref_fn)(const void *ud, const effmed_params_t *p,
                            double ca, double phi, double *eta_rel);

static rc_status toy_ref(const void *ud, const effmed_params_t *p, double ca,
                         double phi, double *eta_rel) {
  return effmed_toy_exact(ud, p, ca, phi, eta_rel);
}
static rc_status table_ref(const void *ud, const effmed_params_t *p, double ca,
                           double phi, double *eta_rel) {
  return effmed_exact_1d(ud, p, ca, phi, eta_rel);
}

static rc_status grid_error(const effmed_table_t *t, const effmed_params_t *p,
                            ref_fn ref, const void *ud, int nca,
                            const double *ca, int nphi, const double *phi,
                            effmed_err_report_t *rep) {
  *rep = (effmed_err_report_t){0};
  effmed_solver_t *s = NULL;
  RC_TRY(effmed_solver_create(p, t, &s));
  rc_status st = RC_OK;
  double *eta = malloc((size_t)nphi * sizeof *eta);
  if (!eta) st = rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < nca && st == RC_OK; i++) {
    double t0 = rc_wtime();
    st = effmed_solve(s, ca[i], nphi, phi, eta, NULL);
    rep->wall_s += rc_wtime() - t0;
    for (int j = 0; j < nphi && st == RC_OK; j++) {
      double ex;
      st = ref(ud, p, ca[i], phi[j], &ex);
      double e = fabs(eta[j] - ex) / ex;
      if (st == RC_OK && !(e <= rep->max_rel_err)) {
        rep->max_rel_err = e;
        rep->at_ca = ca[i];
        rep->at_phi = phi[j];
      }
    }
  }
  effmed_solver_stats(s, &rep->stats);
  free(eta);
  effmed_solver_free(s);
  return st;
}

rc_status effmed_table_error_1d(const effmed_table_t *t,
                                const effmed_params_t *p, int nca,
                                const double *ca, int nphi, const double *phi,
                                effmed_err_report_t *rep) {
  if (nca < 1 || nphi < 1) return rc_error(RC_EINPUT, "empty grid");
  return grid_error(t, p, table_ref, t, nca, ca, nphi, phi, rep);
}

rc_status effmed_toy_error(const effmed_toy_t *toy, const effmed_params_t *p,
                           int nca, const double *ca, int nphi,
                           const double *phi, effmed_err_report_t *rep) {
  *rep = (effmed_err_report_t){0};
  if (nca < 1 || nphi < 1)
    return rc_error(RC_EINPUT, "toy grid is empty");
  double cmin = ca[0], cmax = ca[0];
  for (int i = 1; i < nca; i++) {
    cmin = fmin(cmin, ca[i]);
    cmax = fmax(cmax, ca[i]);
  }
  /* The table must cover every Ca_eff = Ca eta/eta0 on the way, or the
   * constant continuation (correctly) departs from the closed form. */
  double umax;
  RC_TRY(effmed_toy_exact(toy, p, cmax, phi[nphi - 1], &umax));
  effmed_table_t *t = NULL;
  RC_TRY(effmed_toy_table(toy, p, cmin / 10, cmax * umax * 10, &t));
  rc_status st = grid_error(t, p, toy_ref, toy, nca, ca, nphi, phi, rep);
  effmed_table_free(t);
  return st;
}
