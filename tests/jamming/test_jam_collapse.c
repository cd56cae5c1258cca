/* Olsson-Teitel collapse (fig_critscal, physics.md 4g) on synthetic data
 * from the critical-jamming ansatz with phi_c = 0.66, Delta = 2.5 (the
 * paper's yield exponent n) and p = Delta/(beta + Delta) = 0.55 (its HB
 * exponent), so beta = Delta (1 - p)/p = 2.045:
 *   above phi_c  sigma/dphi^Delta = 1 + x^p          (HB, as the figure's
 *                                                      dotted 1 + x^p)
 *   below phi_c  sigma/dphi^Delta = x/(1 + x^(1-p))   (Newtonian -> critical)
 * with x = Ca/dphi^(beta+Delta).  Checks: master curves that are exactly
 * polynomial in log-log are recovered exactly; the smooth ansatz with 2 %
 * noise within 2 sigma and with >= 80 % 2-sigma coverage over 50 seeds,
 * free and fixed phi_c; messages for unusable data. */
#include <math.h>
#include <string.h>

#include "jam_synth.h"

enum { NPHI = 10, NCA = 12, N = NPHI * NCA };
static const double PHI[NPHI] = {0.50,  0.55, 0.60, 0.63, 0.645,
                                 0.675, 0.69, 0.72, 0.76, 0.80};
static const double T_PC = 0.66, T_D = 2.5, T_P = 0.55, REL = 0.02;
static double phi[N], ca[N], sig[N];

/* shape 0: the ansatz above; shape 1: log-log quadratics (exact for K>=2) */
static void make(unsigned long seed, double rel, int shape) {
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  double z = T_D / T_P;
  int k = 0;
  for (int a = 0; a < NPHI; a++)
    for (int i = 0; i < NCA; i++, k++) {
      double c = 1e-5 * pow(1e5, i / (NCA - 1.0)), dp = fabs(PHI[a] - T_PC);
      double x = c / pow(dp, z), F, X = log(x);
      if (shape == 0)
        F = PHI[a] < T_PC ? x / (1 + pow(x, 1 - T_P)) : 1 + pow(x, T_P);
      else
        F = PHI[a] < T_PC ? exp(0.9 * X - 0.01 * X * X)
                          : exp(0.2 + 0.3 * X + 0.008 * X * X);
      phi[k] = PHI[a];
      ca[k] = c;
      sig[k] = pow(dp, T_D) * F;
      if (rel > 0) sig[k] = noisy(r, sig[k], rel);
    }
  gsl_rng_free(r);
}

static jam_data data(void) {
  return (jam_data){.n = N, .x = ca, .y = sig, .aux = phi,
                    .source = "synthetic", .xname = "ca", .yname = "sigma",
                    .auxname = "phi"};
}

static rc_status fit_free(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL, 0);
  jam_data d = data();
  jam_fit_opts o = jam_fit_opts_default();
  return jam_fit_collapse(&d, &o, f);
}

static rc_status fit_fixed(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL, 0);
  jam_data d = data();
  jam_fit_opts o = jam_fit_opts_default();
  o.fix_phic = 1;
  o.phic = T_PC;
  return jam_fit_collapse(&d, &o, f);
}

int main(void) {
  gsl_set_error_handler_off();
  /* p_critical = Delta/(beta+Delta), its error by the delta method with
   * the full covariance, is checked like a parameter. */
  static const char *const names[] = {"phi_c", "beta", "Delta", "p_critical"};
  const double truth[] = {T_PC, T_D * (1 - T_P) / T_P, T_D, T_P};
  jam_fit f;
  jam_data d = data();
  jam_fit_opts o = jam_fit_opts_default();

  /* Exactly polynomial master curves: zero residual, exact exponents. */
  make(1, 0.0, 1);
  CHECK(jam_fit_collapse(&d, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK_REL(f.value[0], T_PC, 1e-6, "exact phi_c");
  CHECK_REL(f.value[1], truth[1], 1e-5, "exact beta");
  CHECK_REL(f.value[2], T_D, 1e-5, "exact Delta");
  CHECK(f.extra[0] < 1e-6, "collapse residual %g", f.extra[0]);

  /* The smooth ansatz with noise. */
  CHECK(fit_free(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("collapse", &f, names, truth, 4);
  int jr = -1, jb = -1, jp = -1;
  for (int k = 0; k < f.nextra; k++) {
    if (!strcmp(f.extra_name[k], "collapse_rms")) jr = k;
    if (!strcmp(f.extra_name[k], "n_below")) jb = k;
    if (!strcmp(f.extra_name[k], "p_critical")) jp = k;
  }
  CHECK(jr >= 0 && f.extra[jr] > 0.5 * REL && f.extra[jr] < 2 * REL,
        "collapse rms %g should be ~ the 2 %% noise", jr >= 0 ? f.extra[jr] : -1);
  CHECK(jb >= 0 && f.extra[jb] == 5 * NCA, "rows below phi_c");
  CHECK(jp >= 0 && fabs(f.extra[jp] - T_P) < 0.03, "p = Delta/(beta+Delta)");
  jam_fit g;
  CHECK(fit_fixed(1, NULL, &g) == RC_OK, "%s", rc_last_error());
  printf("  fixed phi_c: beta %.6g +- %.3g, Delta %.6g +- %.3g (free: "
         "%.6g, %.6g)\n",
         g.value[1], g.err[1], g.value[2], g.err[2], f.value[1], f.value[2]);
  CHECK(g.fixed[0] && g.value[0] == T_PC && g.err[0] == 0 &&
            g.value[1] != f.value[1],
        "fixed phi_c held");
  check_coverage("collapse free", fit_free, NULL, names, truth, 4, 50);
  check_coverage("collapse fixed", fit_fixed, NULL, names + 1, truth + 1, 2,
                 50);

  /* Unusable data. */
  make(1, 0.0, 0);
  d.n = 4 * NCA; /* four phi, all below phi_c... */
  o = jam_fit_opts_default();
  o.fix_phic = 1;
  o.phic = 0.7;
  CHECK(jam_fit_collapse(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "no split of the rows into two branches"),
        "one side only: %s", rc_last_error());
  d.n = N;
  o.phic = 0.60;
  CHECK(jam_fit_collapse(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "row 25: phi = phi_c = 0.6"),
        "phi on phi_c: %s", rc_last_error());
  d.aux = NULL;
  CHECK(jam_fit_collapse(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "without the phi column"),
        "no phi: %s", rc_last_error());
  d.aux = phi;
  o = jam_fit_opts_default();
  o.degree = 12;
  CHECK(jam_fit_collapse(&d, &o, &f) == RC_EINPUT, "degree 12");
  sig[7] = -1;
  o = jam_fit_opts_default();
  CHECK(jam_fit_collapse(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "row 8: sigma = -1 must be > 0"),
        "negative stress: %s", rc_last_error());
  RC_TEST_END();
}
