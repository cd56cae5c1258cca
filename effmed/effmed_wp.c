/* The closed-form suite behind `rheocap predict --check` and
 * `--work-precision` (issue items 3 and 4). */
#include <math.h>
#include <stddef.h>

#include "effmed_internal.h"

static const effmed_suite_case_t cases[EFFMED_SUITE_NCASES] = {
    {"eq_lim_visceff1", EFFMED_DILUTE, {2.8, 0.0, 0.0}},
    {"eq_lim_visceff2", EFFMED_KRIEGER, {2.8, 0.0, 0.0}},
    {"eq_lim2_visceff1_n0", EFFMED_DILUTE, {2.8, 0.5, 0.0}},
    {"eq_lim2_visceff1_n1/3", EFFMED_CONFINED, {2.8, 0.2, 1.0 / 3.0}},
    {"kinked_100x", EFFMED_DILUTE, {0, 0, 0}},
};

rc_status effmed_kinked_table(effmed_table_t **out) {
  /* A hundredfold change per decade, alternating in sign: every node is a
   * kink of slope +-2 in log-log, the hardest case for error control. */
  enum { M = 11 };
  double ca[M], eta[M];
  for (int i = 0; i < M; i++) {
    ca[i] = pow(10.0, -7 + i);
    eta[i] = i % 2 ? 0.03 : 3.0;
  }
  return effmed_table_create(M, ca, NULL, eta, "kinked_100x", out);
}

rc_status effmed_suite_case(int i, effmed_suite_case_t *c) {
  if (i < 0 || i >= EFFMED_SUITE_NCASES)
    return rc_error(RC_EINTERNAL, "suite case %d", i);
  *c = cases[i];
  return RC_OK;
}

rc_status effmed_suite_run(effmed_method m, double rtol,
                           effmed_err_report_t per_case[EFFMED_SUITE_NCASES],
                           effmed_err_report_t *total) {
  enum { NPHI = 20, NCA = 8 };
  double phi[NPHI], ca[NCA];
  for (int j = 0; j < NPHI; j++) phi[j] = 0.05 * j;
  for (int i = 0; i < NCA; i++) ca[i] = pow(10.0, -6.0 + 7.0 * i / (NCA - 1));
  *total = (effmed_err_report_t){0};
  for (int c = 0; c < EFFMED_SUITE_NCASES; c++) {
    effmed_params_t p = effmed_params_default();
    p.model = cases[c].model;
    p.method = m;
    p.rtol = rtol;
    effmed_err_report_t r;
    if (c == 4) {
      effmed_table_t *t = NULL;
      RC_TRY(effmed_kinked_table(&t));
      rc_status st = effmed_table_error_1d(t, &p, NCA, ca, NPHI, phi, &r);
      effmed_table_free(t);
      RC_TRY(st);
    } else {
      RC_TRY(effmed_toy_error(&cases[c].toy, &p, NCA, ca, NPHI, phi, &r));
    }
    if (per_case) per_case[c] = r;
    if (!(r.max_rel_err <= total->max_rel_err)) {
      total->max_rel_err = r.max_rel_err;
      total->at_ca = r.at_ca;
      total->at_phi = r.at_phi;
    }
    total->wall_s += r.wall_s;
    total->stats.rhs_evals += r.stats.rhs_evals;
    total->stats.jac_evals += r.stats.jac_evals;
    total->stats.steps += r.stats.steps;
    total->stats.err_test_fails += r.stats.err_test_fails;
    total->stats.solves += r.stats.solves;
  }
  return RC_OK;
}
