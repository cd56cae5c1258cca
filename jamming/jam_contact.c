/* Contact-elasticity model of the yield stress (sec_yieldstress,
 * fig_yieldstress): sigma_y = c dE(delta)/r^3 dphi^m, with the compression
 * delta/r = 1 - (phi_c/phi)^(1/3) and dphi = phi - phi_c; the paper finds
 * c ~ 4.7.
 *
 * The exponent m: the paper's text derives sigma_y = G gamma_y with
 * G ~ dE/dphi^1.5 and gamma_y ~ dphi, i.e. sigma_y ~ dE/dphi^0.5, so
 * m = -0.5 by default; the figure caption's "c dE/r^3 dphi^0.5" reads the
 * same way.  `dphi_exp` sets any other m (+0.5 for the product reading).
 *
 * Units: with dE in lattice energy units and r the capsule radius, c dE/r^3
 * is a stress in lattice units; in reduced units (sigma-hat_y =
 * sigma_y r/kappa_S, as eq_HB produces) the model is c dE/(r^2 kappa_S)
 * dphi^m.  A free phi_c is held in the interval where every row's delta
 * lies inside the table, so the spline is never extrapolated. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "jam_nlfit.h"

enum { C_C, C_PHIC, C_NP };

typedef struct {
  jam_pts p;
  const jam_etable *t;
  double scale; /* 1/r^3 or 1/(r^2 kappa_S) */
  double m;
} contact_t;

/* g_i(phi_c) and dg_i/dphi_c. */
static int basis(const contact_t *c, double phic, int i, double *g,
                 double *dg) {
  double phi = c->p.x[i], dp = phi - phic;
  if (!(dp > 0) || !(phic > 0)) return 1;
  double q = cbrt(phic / phi), delta = 1.0 - q, e, s;
  if (jam_etable_eval(c->t, delta, &e, &s)) return 1;
  double pw = pow(dp, c->m);
  *g = c->scale * e * pw;
  if (dg) {
    double ddelta = -q / (3.0 * phic); /* d/dphi_c of 1-(phi_c/phi)^(1/3) */
    *dg = *g * (s * ddelta / delta - c->m / dp);
  }
  return 0;
}

static int contact_eval(const double *t, double *f, double *J, void *ctx) {
  const contact_t *c = ctx;
  for (int i = 0; i < c->p.n; i++) {
    double g, dg;
    if (basis(c, t[C_PHIC], i, &g, J ? &dg : NULL)) return 1;
    f[i] = (t[C_C] * g - c->p.y[i]) / c->p.s[i];
    if (J) {
      J[(size_t)i * C_NP + C_C] = g / c->p.s[i];
      J[(size_t)i * C_NP + C_PHIC] = t[C_C] * dg / c->p.s[i];
    }
  }
  return 0;
}

/* Weighted linear least squares for c at fixed phi_c (the model is linear
 * in c), used for the starting points. */
static int best_c(const contact_t *c, double phic, double *cval) {
  double num = 0, den = 0;
  for (int i = 0; i < c->p.n; i++) {
    double g, w = 1.0 / (c->p.s[i] * c->p.s[i]);
    if (basis(c, phic, i, &g, NULL)) return 1;
    num += w * g * c->p.y[i];
    den += w * g * g;
  }
  if (!(den > 0)) return 1;
  *cval = num / den;
  return 0;
}

rc_status jam_fit_contact(const jam_data *d, const jam_etable *t,
                          const jam_fit_opts *o, jam_fit *out) {
  *out = (jam_fit){.kind = "contact",
                   .model = "sigma_y = c*dE(delta)/r^3*(phi - phi_c)^m, "
                            "delta/r = 1 - (phi_c/phi)^(1/3)"};
  const char *src = d->source ? d->source : "data";
  char where[1200];
  if (!t) return rc_error(RC_EINPUT, "contact fit: no dE table given");
  double r = isfinite(o->radius) ? o->radius : jam_etable_radius(t);
  double ks = isfinite(o->kappa_s) ? o->kappa_s : jam_etable_kappa_s(t);
  if (!(r > 0))
    return rc_error(RC_EINPUT,
                    "%s: no capsule radius ('# radius = R' comment or "
                    "--radius R > 0)",
                    jam_etable_source(t));
  if (o->units == JAM_UNITS_REDUCED && !(ks > 0))
    return rc_error(RC_EINPUT,
                    "%s: reduced units need kappa_S ('# kappa_s = K' comment "
                    "or --kappa-s K > 0), or use --units lattice",
                    jam_etable_source(t));
  if (!isfinite(o->dphi_exp))
    return rc_error(RC_EINPUT, "contact fit: dphi exponent is not finite");
  jam_fit_opts oo = *o;
  if (o->fix_phic) {
    if (!(o->phic > 0) || !isfinite(o->phic))
      return rc_error(RC_EINPUT, "contact fit: fixed phi_c = %g must be > 0",
                      o->phic);
    if (oo.window_lo <= o->phic) oo.window_lo = nextafter(o->phic, HUGE_VAL);
  }
  int nfree = o->fix_phic ? 1 : 2;
  jam_sel sel;
  rc_status st = jam_select(d, &oo, JAM_NEED_XPOS | JAM_NEED_YPOS, nfree + 1,
                            "contact", &sel, out);
  if (st && o->fix_phic) {
    int above = 0;
    for (int i = 0; i < d->n; i++) above += d->x[i] > o->phic;
    if (above == 0)
      return rc_error(RC_EINPUT,
                      "%s: every phi is <= phi_c = %g: no compression, no "
                      "yield stress to fit (rows must have phi > phi_c)",
                      src, o->phic);
  }
  RC_TRY(st);
  contact_t c = {.t = t, .m = o->dphi_exp};
  c.scale = o->units == JAM_UNITS_REDUCED ? 1.0 / (r * r * ks)
                                          : 1.0 / (r * r * r);
  st = jam_pts_make(d, &sel, &c.p);
  double dlo, dhi;
  jam_etable_range(t, &dlo, &dhi);
  double pmin = HUGE_VAL, pmax = -HUGE_VAL;
  for (int j = 0; j < c.p.n; j++) {
    if (c.p.x[j] < pmin) pmin = c.p.x[j];
    if (c.p.x[j] > pmax) pmax = c.p.x[j];
  }
  /* delta_i in [dlo, dhi] for all i <=> phi_c in [pmax (1-dhi)^3,
   * pmin (1-dlo)^3]. */
  double lo = pmax * pow(1.0 - dhi, 3), hi = pmin * pow(1.0 - dlo, 3);
  for (int j = 0; j < c.p.n && !st && o->fix_phic; j++) {
    double delta = 1.0 - cbrt(o->phic / c.p.x[j]);
    if (delta < dlo || delta > dhi)
      st = rc_error(RC_EINPUT,
                    "%s: phi = %g with phi_c = %g gives delta/r = %g, outside "
                    "the dE table range [%g, %g] (%s); extend the table or "
                    "narrow --window",
                    jam_loc(d, sel.idx[j], where, sizeof where), c.p.x[j],
                    o->phic, delta, dlo, dhi, jam_etable_source(t));
  }
  if (!st && !o->fix_phic && !(lo < hi))
    st = rc_error(RC_EINPUT,
                  "%s: no phi_c keeps delta/r = 1-(phi_c/phi)^(1/3) of every "
                  "row (phi in [%g, %g]) inside the dE table range [%g, %g] "
                  "(%s); extend the table, narrow --window or fix --phic",
                  src, pmin, pmax, dlo, dhi, jam_etable_source(t));
  jam_sel_free(&sel);
  jam_nlpar par[C_NP] = {{.name = "c"},
                         {.name = "phi_c", .map = JAM_MAP_INTERVAL, .lo = lo,
                          .hi = hi, .fixed = o->fix_phic}};
  static const double frac[] = {0.1, 0.3, 0.5, 0.7, 0.9};
  double starts[5 * C_NP];
  int ns = 0;
  for (int s = 0; s < (o->fix_phic ? 1 : 5) && !st; s++) {
    double pc = o->fix_phic ? o->phic : lo + frac[s] * (hi - lo), cv;
    if (best_c(&c, pc, &cv)) continue;
    starts[ns * C_NP + C_C] = cv;
    starts[ns * C_NP + C_PHIC] = pc;
    ns++;
  }
  if (!st && ns == 0)
    st = rc_error(RC_EINPUT, "%s: contact fit: no starting point", src);
  if (!st) {
    char what[1200];
    snprintf(what, sizeof what, "%s: contact fit", src);
    jam_nlproblem pb = {.n = (size_t)c.p.n, .p = C_NP, .par = par,
                        .eval = contact_eval, .ctx = &c, .what = what};
    jam_nlsol sol;
    st = jam_nlfit_run(&pb, ns, starts, &sol);
    if (!st) {
      jam_fit_fill(out, &sol, C_NP, par);
      out->starts = ns;
      jam_fit_extra(out, "radius", r);
      jam_fit_extra(out, "kappa_s", o->units == JAM_UNITS_REDUCED ? ks : NAN);
      jam_fit_extra(out, "dphi_exp", o->dphi_exp);
      jam_fit_extra(out, "delta_r_min", 1.0 - cbrt(sol.theta[C_PHIC] / pmin));
      jam_fit_extra(out, "delta_r_max", 1.0 - cbrt(sol.theta[C_PHIC] / pmax));
      jam_fit_extra(out, "table_rows_skipped", jam_etable_skipped(t));
    }
  }
  jam_pts_free(&c.p);
  return st;
}
