/* Stiff and extreme cases (issue item 5), through the library. */
#include <math.h>
#include <string.h>

#include "effmed.h"
#include "rc_test.h"

/* Confined model with a Ca-independent table, piecewise linear in chi with
 * constant ends: y(phi) = int_0^chi(phi) eta_in(chi') (dphi/dchi') dchi',
 * dphi/dchi = P chi^2, P = 3 v_c/(2c)^3 -- a polynomial on each piece. */
static double confined_exact(int nb, const double *chib, const double *etab,
                             double phi) {
  double c = 1.15, vc = 1.6, P = 3 * vc / pow(2 * c, 3);
  double chi = 2 * c * cbrt(phi / vc), y = 0, a = 0;
  /* pieces: [0, chi0] constant etab[0]; [chi_b, chi_b+1] linear; beyond
   * constant etab[nb-1]. F(u) = antiderivative of P u^2 (e0 + s (u - u0)). */
  for (int b = -1; b < nb && a < chi; b++) {
    double lo = b < 0 ? 0 : chib[b], hi = b + 1 < nb ? chib[b + 1] : INFINITY;
    double e0 = b < 0 ? etab[0] : etab[b];
    double sl = (b < 0 || b + 1 >= nb) ? 0 : (etab[b + 1] - etab[b]) / (hi - lo);
    double u1 = fmin(chi, hi);
#define F(u) (P * ((e0 - sl * lo) * (u) * (u) * (u) / 3 + sl * (u) * (u) * (u) * (u) / 4))
    y += F(u1) - F(lo);
#undef F
    a = u1;
  }
  return exp(y);
}

static effmed_params_t params(effmed_model model, effmed_method m, double rtol) {
  effmed_params_t p = effmed_params_default();
  p.model = model;
  p.method = m;
  p.rtol = rtol;
  return p;
}

int main(void) {
  const effmed_method methods[] = {EFFMED_BDF, EFFMED_ADAMS, EFFMED_RK8PD};
  effmed_table_t *rbc = NULL, *steep = NULL;
  CHECK(effmed_table_read("rbc_like_toy.csv", &rbc) == RC_OK, "%s", rc_last_error());
  CHECK(effmed_table_read("steep_100x.csv", &steep) == RC_OK, "%s", rc_last_error());
  if (!rbc || !steep) RC_TEST_END();

  /* Krieger phi -> 0.999: eta/eta0 ~ 1e8 with the RBC-like table, against
   * the exact piecewise solution (effmed_exact_1d). */
  for (int im = 0; im < 3; im++)
    for (double rt = 1e-6; rt >= 1e-10; rt *= 1e-4) {
      effmed_params_t p = params(EFFMED_KRIEGER, methods[im], rt);
      effmed_solver_t *s = NULL;
      CHECK(effmed_solver_create(&p, rbc, &s) == RC_OK, "%s", rc_last_error());
      double phi[] = {0.5, 0.9, 0.99, 0.999}, eta[4], cae[4];
      double cas[] = {1e-12, 1e-3, 1.0};
      for (int i = 0; i < 3; i++) {
        rc_status st = effmed_solve(s, cas[i], 4, phi, eta, cae);
        CHECK(st == RC_OK, "krieger 0.999: %s", rc_last_error());
        for (int j = 0; st == RC_OK && j < 4; j++) {
          double ex;
          effmed_exact_1d(rbc, &p, cas[i], phi[j], &ex);
          CHECK_REL(eta[j], ex, 10 * rt, "krieger near phi_m");
          CHECK_REL(cae[j], cas[i] * ex, 10 * rt, "Ca_eff = Ca eta/eta0");
        }
        if (i == 0) CHECK(eta[3] > 1e8, "eta/eta0 = %g at phi = 0.999", eta[3]);
      }
      effmed_solver_free(s);
    }

  /* phi >= phi_m is rejected, with the rule in the message. */
  {
    effmed_params_t p = params(EFFMED_KRIEGER, EFFMED_BDF, 1e-6);
    p.phi_m = 0.64;
    effmed_solver_t *s = NULL;
    effmed_solver_create(&p, rbc, &s);
    double phi[] = {0.3, 0.64}, eta[2];
    CHECK(effmed_solve(s, 0.1, 2, phi, eta, NULL) == RC_EINPUT &&
              strstr(rc_last_error(), "phi < phi_m"),
          "phi = phi_m rejected: %s", rc_last_error());
    phi[1] = 0.6399;
    CHECK(effmed_solve(s, 0.1, 2, phi, eta, NULL) == RC_OK, "%s", rc_last_error());
    double ex;
    effmed_exact_1d(rbc, &p, 0.1, 0.6399, &ex);
    CHECK_REL(eta[1], ex, 1e-5, "krieger phi_m = 0.64 just below phi_m");
    double back[] = {0.5, 0.4};
    CHECK(effmed_solve(s, 0.1, 2, back, eta, NULL) == RC_EINPUT,
          "decreasing phi rejected");
    CHECK(effmed_solve(s, 0.0, 2, phi, eta, NULL) == RC_EINPUT, "Ca = 0 rejected");
    effmed_solver_free(s);
    p.phi_m = 1.5;
    CHECK(effmed_solver_create(&p, rbc, &s) == RC_EINPUT, "phi_m > 1 rejected");
  }

  /* Ca = 1e-12 and 1e6 lie beyond the table (1e-4 .. 10): the constant
   * continuation makes eta = exp(eta_in(end) phi) (eq_lim_visceff1). */
  {
    double lo, hi;
    effmed_table_eval(rbc, 1e-4, 0, &lo, NULL);
    effmed_table_eval(rbc, 10, 0, &hi, NULL);
    for (int im = 0; im < 3; im++) {
      effmed_params_t p = params(EFFMED_DILUTE, methods[im], 1e-8);
      effmed_solver_t *s = NULL;
      effmed_solver_create(&p, rbc, &s);
      double phi[] = {0, 0.45, 0.95}, eta[3];
      effmed_stats_t st;
      CHECK(effmed_solve(s, 1e-12, 3, phi, eta, NULL) == RC_OK, "%s", rc_last_error());
      effmed_solver_stats(s, &st);
      CHECK(st.continuation == EFFMED_CONT_CA_LOW, "Ca = 1e-12 flags %d",
            st.continuation);
      CHECK_REL(eta[2], exp(lo * 0.95), 1e-7, "Ca = 1e-12: exp(eta_in(Ca_min) phi)");
      CHECK(eta[0] == 1.0, "eta(0) = eta0");
      CHECK(effmed_solve(s, 1e6, 3, phi, eta, NULL) == RC_OK, "%s", rc_last_error());
      effmed_solver_stats(s, &st);
      CHECK(st.continuation == EFFMED_CONT_CA_HIGH, "Ca = 1e6 flags %d",
            st.continuation);
      CHECK_REL(eta[1], exp(hi * 0.45), 1e-7, "Ca = 1e6: exp(eta_in(Ca_max) phi)");
      CHECK(effmed_solve(s, 0.01, 3, phi, eta, NULL) == RC_OK, "%s", rc_last_error());
      effmed_solver_stats(s, &st);
      CHECK(st.continuation == 0, "Ca = 0.01 stays inside (flags %d)",
            st.continuation);
      effmed_solver_free(s);
    }
  }

  /* A table changing a hundredfold per decade (kinks of slope +-2 at every
   * node) meets the tolerance, dilute and krieger, against the exact
   * piecewise solution. */
  for (int im = 0; im < 3; im++)
    for (int model = EFFMED_DILUTE; model <= EFFMED_KRIEGER; model++)
      for (double rt = 1e-4; rt >= 1e-8; rt *= 1e-4) {
        effmed_params_t p = params((effmed_model)model, methods[im], rt);
        enum { NCA = 15, NPHI = 39 };
        double ca[NCA], phi[NPHI];
        for (int i = 0; i < NCA; i++) ca[i] = pow(10.0, -6.0 + 7.0 * i / (NCA - 1));
        for (int j = 0; j < NPHI; j++) phi[j] = 0.025 * j;
        effmed_err_report_t r;
        CHECK(effmed_table_error_1d(steep, &p, NCA, ca, NPHI, phi, &r) == RC_OK, "%s",
              rc_last_error());
        CHECK(r.max_rel_err <= 10 * rt,
              "steep table %s %s rtol %g: err %.3g at Ca %g phi %g",
              effmed_model_name(p.model), effmed_method_name(p.method), rt,
              r.max_rel_err, r.at_ca, r.at_phi);
      }

  /* Solver failures are messages with the phi reached, never aborts. */
  for (int im = 0; im < 3; im++) {
    effmed_params_t p = params(EFFMED_DILUTE, methods[im], 1e-12);
    p.max_steps = 10;
    effmed_solver_t *s = NULL;
    effmed_solver_create(&p, steep, &s);
    double phi[] = {0.95}, eta[1];
    rc_status st = effmed_solve(s, 1e-5, 1, phi, eta, NULL);
    CHECK(st == RC_ESOLVER, "%s: too few steps gives RC_ESOLVER (%d)",
          effmed_method_name(p.method), (int)st);
    CHECK(strstr(rc_last_error(), "stopped at phi = ") != NULL,
          "message gives the phi reached: %s", rc_last_error());
    effmed_solver_free(s);
  }
  /* eta/eta0 beyond double range: a message, not inf. */
  {
    double ca[] = {1e-3, 1e3}, eta_in[] = {1000, 1000};
    effmed_table_t *t = NULL;
    effmed_table_create(2, ca, NULL, eta_in, "huge", &t);
    effmed_params_t p = params(EFFMED_DILUTE, EFFMED_BDF, 1e-6);
    effmed_solver_t *s = NULL;
    effmed_solver_create(&p, t, &s);
    double phi[] = {0.5, 0.9}, eta[2];
    CHECK(effmed_solve(s, 1, 2, phi, eta, NULL) == RC_ESOLVER &&
              strstr(rc_last_error(), "overflows"),
          "overflow reported: %s", rc_last_error());
    effmed_solver_free(s);
    effmed_table_free(t);
  }
  /* Table and model must match. */
  {
    effmed_table_t *conf = NULL;
    effmed_table_read("confined_toy.csv", &conf);
    effmed_solver_t *s = NULL;
    effmed_params_t p = params(EFFMED_CONFINED, EFFMED_BDF, 1e-6);
    CHECK(effmed_solver_create(&p, rbc, &s) == RC_EINPUT &&
              strstr(rc_last_error(), "needs a table 'ca,chi,eta_in'"),
          "confined needs chi: %s", rc_last_error());
    p.model = EFFMED_DILUTE;
    CHECK(effmed_solver_create(&p, conf, &s) == RC_EINPUT, "dilute refuses chi");
    p.rtol = 0;
    CHECK(effmed_solver_create(&p, rbc, &s) == RC_EINPUT, "rtol = 0 rejected");
    effmed_table_free(conf);
  }
  /* Repeated phi values and phi = 0 entries are outputs like any other,
   * for every method and model (a kinked table forces restarts). */
  for (int im = 0; im < 3; im++)
    for (int model = EFFMED_DILUTE; model <= EFFMED_KRIEGER; model++) {
      effmed_params_t p = params((effmed_model)model, methods[im], 1e-8);
      effmed_solver_t *s = NULL;
      effmed_solver_create(&p, steep, &s);
      double phi[] = {0, 0, 0.3, 0.3, 0.6, 0.9, 0.9}, eta[7];
      CHECK(effmed_solve(s, 0.02, 7, phi, eta, NULL) == RC_OK, "repeats: %s",
            rc_last_error());
      for (int j = 0; j < 7; j++) {
        double ex;
        effmed_exact_1d(steep, &p, 0.02, phi[j], &ex);
        CHECK_REL(eta[j], ex, 1e-7, "repeated phi");
      }
      effmed_solver_free(s);
    }
  /* Confined with three chi blocks: CVODE stops at each chi node.  Against
   * the analytic integral for a Ca-independent table, and (Ca-dependent,
   * ragged, kinked) BDF/Adams against rk8pd at rtol 1e-13. */
  {
    double chib[] = {0.5, 1.0, 1.8}, etab[] = {3.0, 5.0, 12.0};
    double ca[6], chi[6], eta[6];
    for (int b = 0; b < 3; b++) {
      ca[2 * b] = 1e-3;
      ca[2 * b + 1] = 1e3;
      chi[2 * b] = chi[2 * b + 1] = chib[b];
      eta[2 * b] = eta[2 * b + 1] = etab[b];
    }
    effmed_table_t *t = NULL;
    effmed_table_create(6, ca, chi, eta, "three blocks", &t);
    double phi[] = {0.01, 0.0234, 0.1, 0.1883, 0.3, 0.5, 0.9, 0.95}, out[8];
    /* chi(0.0234) ~ 0.5 and chi(0.1883) ~ 1.0: outputs next to the nodes. */
    for (int im = 0; im < 3; im++)
      for (double rt = 1e-4; rt >= 1e-8; rt *= 1e-4) {
        effmed_params_t p = params(EFFMED_CONFINED, methods[im], rt);
        effmed_solver_t *s = NULL;
        effmed_solver_create(&p, t, &s);
        CHECK(effmed_solve(s, 0.1, 8, phi, out, NULL) == RC_OK, "%s", rc_last_error());
        for (int j = 0; j < 8; j++)
          CHECK_REL(out[j], confined_exact(3, chib, etab, phi[j]), 10 * rt,
                    "confined, chi piecewise linear (analytic)");
        effmed_stats_t st;
        effmed_solver_stats(s, &st);
        CHECK(st.continuation == (EFFMED_CONT_CHI_LOW | EFFMED_CONT_CHI_HIGH),
              "chi below 0.5 and above 1.8 reported (%d)", st.continuation);
        effmed_solver_free(s);
      }
    effmed_table_free(t);
    /* Ragged and kinked: different Ca grids per block. */
    double rca[] = {1e-4, 1e-2, 1, 1e-3, 0.1, 10, 1e3, 1e-2, 1},
           rchi[] = {0.5, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0, 1.8, 1.8},
           reta[] = {3, 0.3, 0.2, 6, 1, 0.5, 0.4, 14, 2};
    effmed_table_create(9, rca, rchi, reta, "ragged", &t);
    effmed_params_t p = params(EFFMED_CONFINED, EFFMED_RK8PD, 1e-13);
    effmed_solver_t *s = NULL;
    effmed_solver_create(&p, t, &s);
    double ref[8];
    CHECK(effmed_solve(s, 1e-3, 8, phi, ref, NULL) == RC_OK, "%s", rc_last_error());
    effmed_solver_free(s);
    for (int im = 0; im < 2; im++) {
      p = params(EFFMED_CONFINED, methods[im], 1e-8);
      effmed_solver_create(&p, t, &s);
      CHECK(effmed_solve(s, 1e-3, 8, phi, out, NULL) == RC_OK, "%s", rc_last_error());
      for (int j = 0; j < 8; j++)
        CHECK_REL(out[j], ref[j], 1e-7, "ragged confined vs rk8pd at 1e-13");
      effmed_solver_free(s);
    }
    effmed_table_free(t);
  }
  effmed_solver_free(NULL);
  effmed_table_free(rbc);
  effmed_table_free(steep);
  RC_TEST_END();
}
