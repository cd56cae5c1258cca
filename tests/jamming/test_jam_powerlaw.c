/* Shear-thinning power law eta = A Ca^q (fig_visc, q ~ -0.5) fitted on a
 * window of Ca: synthetic data with a Newtonian plateau below the window,
 * exact recovery inside it, 2-sigma recovery and coverage with noise, and
 * the window's effect and messages. */
#include <math.h>
#include <string.h>

#include "jam_synth.h"

enum { N = 31 };
static const double T_A = 3.0, T_Q = -0.5, REL = 0.04;
static double ca[N], eta[N];

static void make(unsigned long seed, double rel) {
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  for (int i = 0; i < N; i++) {
    ca[i] = 1e-4 * pow(1e5, i / (N - 1.0)); /* 1e-4 .. 10 */
    /* plateau eta = 30 below Ca = 1e-2, the power law above */
    double y = ca[i] < 1e-2 ? T_A * pow(1e-2, T_Q) : T_A * pow(ca[i], T_Q);
    eta[i] = rel > 0 ? noisy(r, y, rel) : y;
  }
  gsl_rng_free(r);
}

static rc_status fit(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL);
  jam_data d = {.n = N, .x = ca, .y = eta, .source = "synthetic",
                .xname = "ca", .yname = "eta"};
  jam_fit_opts o = jam_fit_opts_default();
  o.window_lo = 1e-2;
  o.window_hi = 10;
  return jam_fit_powerlaw(&d, &o, f);
}

int main(void) {
  gsl_set_error_handler_off();
  static const char *const names[] = {"A", "q"};
  static const double truth[] = {3.0, -0.5};
  jam_fit f;
  make(1, 0.0);
  jam_data d = {.n = N, .x = ca, .y = eta, .source = "synthetic",
                .xname = "ca", .yname = "eta"};
  jam_fit_opts o = jam_fit_opts_default();
  o.window_lo = 1e-2;
  o.window_hi = 10;
  CHECK(jam_fit_powerlaw(&d, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK_REL(f.value[0], T_A, 1e-9, "exact A");
  CHECK_REL(f.value[1], T_Q, 1e-9, "exact q");
  CHECK(f.n == 19 && f.n_excluded == 12 && f.x_min >= 1e-2 &&
            fabs(f.x_max - 10) < 1e-9,
        "window: n %d excluded %d range %g %g", f.n, f.n_excluded, f.x_min,
        f.x_max);
  /* Without the window the plateau biases q well away from -0.5. */
  jam_fit_opts all = jam_fit_opts_default();
  CHECK(jam_fit_powerlaw(&d, &all, &f) == RC_OK, "%s", rc_last_error());
  CHECK(f.value[1] > -0.4, "whole range q = %g", f.value[1]);

  CHECK(fit(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("powerlaw", &f, names, truth, 2);
  check_coverage("powerlaw", fit, NULL, names, truth, 2, 50);

  /* A window holding too few rows, and a non-positive viscosity. */
  o.window_lo = 5;
  CHECK(jam_fit_powerlaw(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "rows inside the window ca = 5:10"),
        "narrow window: %s", rc_last_error());
  o.window_lo = 2;
  o.window_hi = 1;
  CHECK(jam_fit_powerlaw(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "empty window"),
        "inverted window: %s", rc_last_error());
  eta[3] = 0;
  CHECK(jam_fit_powerlaw(&d, &all, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "row 4: eta = 0 must be > 0"),
        "zero eta: %s", rc_last_error());
  RC_TEST_END();
}
