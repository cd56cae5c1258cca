/* Model parameters and the right-hand sides of eq_effmed_visc_unconf,
 * eq_effmed2_visc_unconf and eq_effmed_visc. */
#include <math.h>
#include <string.h>

#include "effmed_internal.h"

effmed_params_t effmed_params_default(void) {
  return (effmed_params_t){
      .model = EFFMED_DILUTE,
      .method = EFFMED_BDF,
      .rtol = 1e-6,
      .phi_m = 1.0,   /* deformable cells pack to ~1 (sec_effmed) */
      .c = 1.15,      /* fitted in the paper, below eq_conf_mapping */
      .v_c = 1.6,     /* RBC volume ~1.6 r^3 (eq_conf_mapping) */
      .max_steps = 200000,
  };
}

rc_status effmed_params_check(const effmed_params_t *p) {
  if (!p) return rc_error(RC_EINTERNAL, "effmed_params_check: NULL");
  if ((unsigned)p->model > EFFMED_CONFINED)
    return rc_error(RC_EINPUT, "model %d; allowed: dilute, krieger, confined",
                    (int)p->model);
  if ((unsigned)p->method > EFFMED_RK8PD)
    return rc_error(RC_EINPUT, "method %d; allowed: bdf, adams, rk8pd",
                    (int)p->method);
  if (!(p->rtol >= 1e-14 && p->rtol <= 0.1))
    return rc_error(RC_EINPUT, "rtol = %g; allowed: 1e-14 <= rtol <= 0.1",
                    p->rtol);
  if (!(p->phi_m > 0 && p->phi_m <= 1))
    return rc_error(RC_EINPUT, "phi_m = %g; allowed: 0 < phi_m <= 1", p->phi_m);
  if (!(p->c > 0 && isfinite(p->c)))
    return rc_error(RC_EINPUT, "c = %g; allowed: finite c > 0", p->c);
  if (!(p->v_c > 0 && isfinite(p->v_c)))
    return rc_error(RC_EINPUT, "v_c = %g; allowed: finite v_c > 0 (units of r^3)",
                    p->v_c);
  if (p->max_steps < 10)
    return rc_error(RC_EINPUT, "max_steps = %ld; allowed: >= 10", p->max_steps);
  return RC_OK;
}

static const char *model_names[] = {"dilute", "krieger", "confined"};
static const char *method_names[] = {"bdf", "adams", "rk8pd"};

const char *effmed_model_name(effmed_model m) {
  return (unsigned)m <= EFFMED_CONFINED ? model_names[m] : "?";
}
const char *effmed_method_name(effmed_method m) {
  return (unsigned)m <= EFFMED_RK8PD ? method_names[m] : "?";
}

rc_status effmed_model_parse(const char *s, effmed_model *m) {
  for (int i = 0; i < 3; i++)
    if (s && !strcmp(s, model_names[i])) {
      *m = (effmed_model)i;
      return RC_OK;
    }
  return rc_error(RC_EINPUT, "--model '%s'; allowed: dilute, krieger, confined",
                  s ? s : "");
}

rc_status effmed_method_parse(const char *s, effmed_method *m) {
  for (int i = 0; i < 3; i++)
    if (s && !strcmp(s, method_names[i])) {
      *m = (effmed_method)i;
      return RC_OK;
    }
  return rc_error(RC_EINPUT, "--method '%s'; allowed: bdf, adams, rk8pd",
                  s ? s : "");
}

rc_status effmed_chi(const effmed_params_t *p, double phi, double *chi) {
  if (!(phi >= 0))
    return rc_error(RC_EINPUT, "chi(phi = %g): allowed: phi >= 0", phi);
  /* eq_conf_mapping with d^3 = v_c/phi and H = d: chi = 2r/H. */
  *chi = 2.0 * p->c * cbrt(phi / p->v_c);
  return RC_OK;
}

void effmed_rhs_init(effmed_rhs_t *m, const effmed_params_t *p,
                     const effmed_table_t *t, int *hints) {
  double two_c = 2.0 * p->c;
  *m = (effmed_rhs_t){.t = t, .model = p->model, .phi_m = p->phi_m,
                      .two_c = two_c, .v_c = p->v_c,
                      .dphi_dchi_pref = 3.0 * p->v_c / (two_c * two_c * two_c),
                      .hints = hints};
}

double effmed_t_of_phi(const effmed_rhs_t *m, double phi) {
  switch (m->model) {
    case EFFMED_KRIEGER: return -m->phi_m * log1p(-phi / m->phi_m);
    case EFFMED_CONFINED: return m->two_c * cbrt(phi / m->v_c);
    default: return phi;
  }
}

double effmed_phi_of_t(const effmed_rhs_t *m, double t) {
  switch (m->model) {
    case EFFMED_KRIEGER: return -m->phi_m * expm1(-t / m->phi_m);
    case EFFMED_CONFINED: {
      double q = t / m->two_c;
      return m->v_c * q * q * q;
    }
    default: return t;
  }
}

int effmed_rhs(effmed_rhs_t *m, double t, double y, double *f, double *dfdy) {
  double g = 1.0, chi = 0.0;
  if (m->model == EFFMED_CONFINED) {
    chi = t;
    g = m->dphi_dchi_pref * t * t;
  }
  double d;
  double e = effmed_table_eval_fast(m->t, m->lnca + y, chi, &d, m->hints);
  *f = g * e;
  if (dfdy) *dfdy = g * d; /* d/dy = d/d ln Ca_eff at fixed t */
  return isfinite(*f) ? 0 : 1;
}
