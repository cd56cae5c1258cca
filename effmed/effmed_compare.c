/* Model versus simulation: the effective-medium eta at each simulated
 * (phi, Ca) and the deviation of the model from the simulation, per point
 * and summarised over a phi range (sec_effmed: the dilute and Krieger forms
 * eq_effmed_visc_unconf, eq_effmed2_visc_unconf deviate "already at small
 * volume fractions", the confined one eq_effmed_visc agrees "over a wide
 * range"; these statistics say where that holds for a data set). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "effmed.h"

static rc_status check_point(const effmed_params_t *p, const effmed_sim_point_t *q,
                             const char *label, int line) {
  char at[1100];
  if (label) snprintf(at, sizeof at, "%s:%d", label, line);
  else snprintf(at, sizeof at, "point %d", line);
  const char *where = at;
  const double phi_hi = p->model == EFFMED_KRIEGER ? p->phi_m : 1.0;
  if (!isfinite(q->phi) || !isfinite(q->ca) || !isfinite(q->eta) || !isfinite(q->eta_err))
    return rc_error(RC_EINPUT, "%s: phi, Ca, eta and its error must be finite numbers",
                    where);
  if (!(q->phi >= 0 && q->phi < phi_hi))
    return rc_error(RC_EINPUT, "%s: phi_eff = %g; allowed: 0 <= phi_eff < %g%s", where,
                    q->phi, phi_hi, p->model == EFFMED_KRIEGER ? " (phi_m of krieger)" : "");
  if (!(q->ca > 0))
    return rc_error(RC_EINPUT, "%s: Ca = %g; allowed: Ca > 0", where, q->ca);
  if (!(q->eta > 0))
    return rc_error(RC_EINPUT, "%s: eta_rel = %g; allowed: eta_rel > 0", where, q->eta);
  if (!(q->eta_err > 0))
    return rc_error(RC_EINPUT, "%s: eta_rel error = %g; allowed: > 0 (a measured "
                    "point has an error bar)", where, q->eta_err);
  return RC_OK;
}

rc_status effmed_compare_points(effmed_solver_t *s, const effmed_params_t *p,
                                int n, const effmed_sim_point_t *pts,
                                const char *label, const int *line, double table_err,
                                effmed_cmp_t *res) {
  if (!s || !p || (n > 0 && (!pts || !res)))
    return rc_error(RC_EINTERNAL, "effmed_compare_points: NULL argument");
  if (n < 1) return rc_error(RC_EINPUT, "no simulated points to compare");
  if (!(table_err >= 0 && isfinite(table_err)))
    return rc_error(RC_EINPUT, "model error %g; allowed: a finite relative error >= 0",
                    table_err);
  /* Every point is checked before any is integrated: a bad row is reported
   * as such, not as a solver failure halfway through. */
  for (int i = 0; i < n; i++) RC_TRY(check_point(p, &pts[i], label, line ? line[i] : i + 1));
  for (int i = 0; i < n; i++) {
    const effmed_sim_point_t *q = &pts[i];
    effmed_cmp_t *r = &res[i];
    RC_TRY(effmed_solve(s, q->ca, 1, &q->phi, &r->eta_model, &r->ca_eff_model));
    effmed_stats_t st;
    RC_TRY(effmed_solver_stats(s, &st));
    r->continuation = st.continuation;
    r->chi = NAN;
    if (p->model == EFFMED_CONFINED) RC_TRY(effmed_chi(p, q->phi, &r->chi));
    const double d = r->eta_model - q->eta;
    r->sigma = hypot(q->eta_err, table_err * r->eta_model * log(r->eta_model));
    r->dev_pct = 100.0 * d / q->eta;
    r->dev_sigma = d / r->sigma;
  }
  return RC_OK;
}

rc_status effmed_compare_range(int n, const effmed_sim_point_t *pts,
                               const effmed_cmp_t *res, double lo, double hi,
                               effmed_cmp_range_t *out) {
  if (!out || (n > 0 && (!pts || !res)))
    return rc_error(RC_EINTERNAL, "effmed_compare_range: NULL argument");
  *out = (effmed_cmp_range_t){.lo = lo, .hi = hi, .mean_abs_pct = NAN, .max_abs_pct = NAN,
                              .max_at_phi = NAN, .max_at_ca = NAN, .mean_pct = NAN,
                              .rms_sigma = NAN, .frac_within_2sigma = NAN};
  double sum_abs = 0, sum = 0, sum_s2 = 0, max_abs = -1;
  for (int i = 0; i < n; i++) {
    if (!(pts[i].phi >= lo && pts[i].phi < hi)) continue;
    const double a = fabs(res[i].dev_pct);
    out->n++;
    sum_abs += a;
    sum += res[i].dev_pct;
    sum_s2 += res[i].dev_sigma * res[i].dev_sigma;
    out->n_within_2sigma += fabs(res[i].dev_sigma) <= 2.0;
    if (a > max_abs) {
      max_abs = a;
      out->max_at_phi = pts[i].phi;
      out->max_at_ca = pts[i].ca;
    }
  }
  if (out->n) {
    out->mean_abs_pct = sum_abs / out->n;
    out->max_abs_pct = max_abs;
    out->mean_pct = sum / out->n;
    out->rms_sigma = sqrt(sum_s2 / out->n);
    out->frac_within_2sigma = (double)out->n_within_2sigma / out->n;
  }
  return RC_OK;
}
