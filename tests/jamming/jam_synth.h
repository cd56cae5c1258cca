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

#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "jam.h"
#include "rc_test.h"

/* Generates the data of one seed and fits it. */
typedef rc_status (*synth_fit_fn)(unsigned long seed, void *ctx,
                                  jam_fit *res);

/* Value and error of a parameter, or of a derived number reported as the
 * extras NAME and NAME_err (e.g. the collapse's p_critical). */
static int lookup(const jam_fit *f, const char *name, double *v, double *e) {
  int j = jam_fit_param(f, name);
  if (j >= 0) {
    *v = f->value[j];
    *e = f->err[j];
    return 1;
  }
  char en[64];
  snprintf(en, sizeof en, "%s_err", name);
  int jv = -1, je = -1;
  for (int k = 0; k < f->nextra; k++) {
    if (!strcmp(f->extra_name[k], name)) jv = k;
    if (!strcmp(f->extra_name[k], en)) je = k;
  }
  if (jv < 0 || je < 0) return 0;
  *v = f->extra[jv];
  *e = f->extra[je];
  return 1;
}

static void check_recovery(const char *what, const jam_fit *f,
                           const char *const *names, const double *truth,
                           int np) {
  for (int k = 0; k < np; k++) {
    double v, e;
    int found = lookup(f, names[k], &v, &e);
    CHECK(found, "%s: no parameter %s", what, names[k]);
    if (!found) continue;
    double dev = fabs(v - truth[k]);
    printf("  %s %-8s = %.6g +- %.3g (truth %.6g, %.2f sigma)\n", what,
           names[k], v, e, truth[k], e > 0 ? dev / e : 0.0);
    CHECK(e > 0 && dev <= 2.0 * e,
          "%s: %s = %g +- %g is not within 2 sigma of %g", what, names[k], v,
          e, truth[k]);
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
      double v, e;
      if (!lookup(&f, names[k], &v, &e)) continue;
      double z = (v - truth[k]) / e;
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
