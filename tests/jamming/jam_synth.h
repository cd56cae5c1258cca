/* Shared by the jamming fit tests: synthetic data with a deterministic GSL
 * RNG (mt19937, explicit seeds) and the two statistical checks every fit
 * must pass:
 *   - recovery: on one seed, every free parameter within 2 standard errors
 *     of the truth;
 *   - coverage: over 50 seeds, the 2-sigma interval covers the truth in at
 *     least 80 % of them (nominal 95 % for Gaussian errors, so 80 % leaves
 *     room for the non-linearity of small samples, not for wrong errors),
 *     and the rms of the pulls (value - truth)/err lies in [0.6, 1.5], so
 *     inflated errors cannot buy the coverage. */
#ifndef JAM_SYNTH_H
#define JAM_SYNTH_H

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "jam.h"
#include "rc_test.h"

/* Generates the data of one seed and fits it. */
typedef rc_status (*synth_fit_fn)(unsigned long seed, void *ctx,
                                  jam_fit *res);

static void check_recovery(const char *what, const jam_fit *f,
                           const char *const *names, const double *truth,
                           int np) {
  for (int k = 0; k < np; k++) {
    int j = jam_fit_param(f, names[k]);
    CHECK(j >= 0, "%s: no parameter %s", what, names[k]);
    if (j < 0) continue;
    double dev = fabs(f->value[j] - truth[k]);
    printf("  %s %-8s = %.6g +- %.3g (truth %.6g, %.2f sigma)\n", what,
           names[k], f->value[j], f->err[j], truth[k],
           f->err[j] > 0 ? dev / f->err[j] : 0.0);
    CHECK(f->err[j] > 0 && dev <= 2.0 * f->err[j],
          "%s: %s = %g +- %g is not within 2 sigma of %g", what, names[k],
          f->value[j], f->err[j], truth[k]);
  }
}

static void check_coverage(const char *what, synth_fit_fn fn, void *ctx,
                           const char *const *names, const double *truth,
                           int np, int nseeds) {
  int cover[8] = {0}, ok = 0;
  double pull2[8] = {0};
  for (int s = 0; s < nseeds; s++) {
    jam_fit f;
    rc_status st = fn(1000 + (unsigned long)s, ctx, &f);
    CHECK(st == RC_OK, "%s seed %d: %s", what, s, rc_last_error());
    if (st) continue;
    ok++;
    for (int k = 0; k < np; k++) {
      int j = jam_fit_param(&f, names[k]);
      if (j < 0) continue;
      double z = (f.value[j] - truth[k]) / f.err[j];
      cover[k] += fabs(z) <= 2.0;
      pull2[k] += z * z;
    }
  }
  for (int k = 0; k < np; k++) {
    double frac = (double)cover[k] / nseeds;
    printf("  %s %-8s: 2-sigma coverage %d/%d = %.0f %%, rms pull %.2f\n",
           what, names[k], cover[k], nseeds, 100 * frac,
           ok ? sqrt(pull2[k] / ok) : 0.0);
    CHECK(frac >= 0.8, "%s: %s coverage %.2f < 0.80", what, names[k], frac);
    double rp = ok ? sqrt(pull2[k] / ok) : 0.0;
    CHECK(rp >= 0.6 && rp <= 1.5, "%s: %s rms pull %.2f outside [0.6, 1.5]",
          what, names[k], rp);
  }
}

/* Multiplicative noise: y (1 + rel N(0,1)). */
static double noisy(gsl_rng *r, double y, double rel) {
  return y * (1.0 + rel * gsl_ran_gaussian(r, 1.0));
}

#endif
