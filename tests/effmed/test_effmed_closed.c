/* Integrations against the closed forms of sec_effmed (issue item 3):
 * phi in [0, 0.95], Ca in [1e-6, 10], k in {2.5, 2.8}, x in {0.2, 0.5},
 * n in {0, 1/3}, rtol in {1e-4, 1e-8}, for BDF, Adams and rk8pd: the
 * maximum relative error of eta must be <= 10 rtol.
 *
 * How phi^n is realised: n = 0 through a ca,eta_in table (dilute) and a
 * chi-independent ca,chi,eta_in table (confined); n = 1/3 through the
 * confined model, where eq_conf_mapping gives phi^(1/3) = v_c^(1/3) chi/(2c),
 * linear in chi, so a two-block table (chi = 1e-6 chi1 and chi1 = chi(phi=1))
 * holding k Ca^-x chi/chi1 is reproduced exactly by the linear interpolation
 * in chi, and the power law in Ca exactly by the log-log interpolation
 * (effmed_toy_table).  The continuation below chi = 1e-6 chi1 (phi < 1e-18)
 * changes ln eta by < 1e-20. */
#include <math.h>
#include <string.h>

#include "effmed.h"
#include "rc_test.h"

enum { NPHI = 39, NCA = 15 };
static double phi[NPHI], ca[NCA];

static void grid_check(effmed_model model, effmed_method m, double rtol,
                       effmed_toy_t toy, const char *what) {
  effmed_params_t p = effmed_params_default();
  p.model = model;
  p.method = m;
  p.rtol = rtol;
  effmed_err_report_t r;
  rc_status st = effmed_toy_error(&toy, &p, NCA, ca, NPHI, phi, &r);
  CHECK(st == RC_OK, "%s: %s", what, rc_last_error());
  CHECK(r.max_rel_err <= 10 * rtol,
        "%s %s %s k=%g x=%g n=%g rtol=%g: max rel err %.3g at Ca=%g phi=%g",
        what, effmed_model_name(model), effmed_method_name(m), toy.k, toy.x,
        toy.n, rtol, r.max_rel_err, r.at_ca, r.at_phi);
  CHECK(r.stats.solves == NCA && r.stats.steps > 0, "%s: one integration per Ca",
        what);
}

int main(void) {
  for (int j = 0; j < NPHI; j++) phi[j] = 0.025 * j; /* 0 .. 0.95 */
  for (int i = 0; i < NCA; i++) ca[i] = pow(10.0, -6.0 + 7.0 * i / (NCA - 1));

  /* The closed forms themselves, against independent expressions. */
  double v;
  effmed_closed_exp(2.8, 0.5, &v);
  CHECK_REL(v, exp(1.4), 1e-15, "eq_lim_visceff1");
  effmed_closed_kd(2.8, 0.95, 1.0, &v);
  CHECK_REL(v, pow(0.05, -2.8), 1e-13, "eq_lim_visceff2");
  effmed_closed_kd(2.5, 0.5, 0.64, &v);
  CHECK_REL(v, pow(1 - 0.5 / 0.64, -2.5 * 0.64), 1e-13, "Krieger-Dougherty, phi_m");
  effmed_closed_powerlaw(2.8, 0.5, 1.0 / 3, 0.01, 0.6, &v);
  CHECK_REL(v, pow(1 + 2.8 * 0.5 * pow(0.6, 4.0 / 3) / (4.0 / 3) * 10.0, 2.0), 1e-13,
            "eq_lim2_visceff1");
  double v0;
  effmed_closed_powerlaw(2.8, 1e-9, 0, 0.3, 0.7, &v);
  effmed_closed_exp(2.8, 0.7, &v0);
  CHECK_REL(v, v0, 1e-7, "eq_lim2_visceff1 -> eq_lim_visceff1 as x -> 0, n = 0");
  CHECK(effmed_closed_kd(2.8, 1.0, 1.0, &v) == RC_EINPUT, "phi = phi_m rejected");

  /* The exact 1-D solution reproduces the closed forms on toy tables. */
  {
    effmed_params_t p = effmed_params_default();
    effmed_toy_t toy = {2.8, 0.5, 0};
    effmed_table_t *t = NULL;
    effmed_toy_table(&toy, &p, 1e-8, 1e5, &t);
    double e1, e2;
    effmed_exact_1d(t, &p, 1e-4, 0.8, &e1);
    effmed_closed_powerlaw(2.8, 0.5, 0, 1e-4, 0.8, &e2);
    CHECK_REL(e1, e2, 1e-12, "exact_1d = eq_lim2_visceff1 (dilute)");
    p.model = EFFMED_KRIEGER;
    effmed_exact_1d(t, &p, 1e-4, 0.8, &e1);
    effmed_toy_exact(&toy, &p, 1e-4, 0.8, &e2);
    CHECK_REL(e1, e2, 1e-12, "exact_1d = toy closed form (krieger)");
    effmed_table_free(t);
  }

  const effmed_method methods[] = {EFFMED_BDF, EFFMED_ADAMS, EFFMED_RK8PD};
  const double rtols[] = {1e-4, 1e-8}, ks[] = {2.5, 2.8}, xs[] = {0.2, 0.5};
  for (int im = 0; im < 3; im++)
    for (int ir = 0; ir < 2; ir++)
      for (int ik = 0; ik < 2; ik++) {
        effmed_method m = methods[im];
        double rt = rtols[ir], k = ks[ik];
        /* Constant eta_in = k: eq_lim_visceff1 and eq_lim_visceff2. */
        grid_check(EFFMED_DILUTE, m, rt, (effmed_toy_t){k, 0, 0}, "eq_lim_visceff1");
        grid_check(EFFMED_KRIEGER, m, rt, (effmed_toy_t){k, 0, 0}, "eq_lim_visceff2");
        for (int ix = 0; ix < 2; ix++) {
          double x = xs[ix];
          grid_check(EFFMED_DILUTE, m, rt, (effmed_toy_t){k, x, 0},
                     "eq_lim2_visceff1 n=0");
          grid_check(EFFMED_CONFINED, m, rt, (effmed_toy_t){k, x, 0},
                     "eq_lim2_visceff1 n=0 via chi");
          grid_check(EFFMED_CONFINED, m, rt, (effmed_toy_t){k, x, 1.0 / 3},
                     "eq_lim2_visceff1 n=1/3 via chi");
          /* krieger with a power law: same integration in
           * tau = -ln(1 - phi) (derived, not in the paper). */
          grid_check(EFFMED_KRIEGER, m, rt, (effmed_toy_t){k, x, 0},
                     "krieger power law");
        }
      }

  /* The check can fail: a deliberately wrong closed form (n = 1/3 toy
   * integrated, compared with n = 0) is far off. */
  {
    effmed_params_t p = effmed_params_default();
    p.model = EFFMED_CONFINED;
    effmed_toy_t toy = {2.8, 0.2, 1.0 / 3};
    effmed_table_t *t = NULL;
    effmed_solver_t *s = NULL;
    effmed_toy_table(&toy, &p, 1e-8, 1e5, &t);
    effmed_solver_create(&p, t, &s);
    double ph = 0.9, eta, ref;
    effmed_solve(s, 0.01, 1, &ph, &eta, NULL);
    effmed_closed_powerlaw(2.8, 0.2, 0, 0.01, 0.9, &ref);
    CHECK(fabs(eta / ref - 1) > 0.01, "n = 1/3 differs from n = 0 (%g vs %g)", eta,
          ref);
    effmed_solver_free(s);
    effmed_table_free(t);
  }
  RC_TEST_END();
}
