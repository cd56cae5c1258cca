/* Yield-stress power law sigma_y = A (phi - phi_c)^n (sec_yieldstress, the
 * paper's A ~ 4.7 with n ~ 2.5, phi_c ~ 0.66) on synthetic data: free and
 * fixed phi_c, 2-sigma recovery and coverage, exclusions and messages. */
#include <math.h>
#include <string.h>

#include "jam_synth.h"

enum { N = 16 };
static const double T_A = 4.7, T_PC = 0.66, T_N = 2.5, REL = 0.05;
static double phi[N], sy[N];

static void make(unsigned long seed, double rel) {
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  for (int i = 0; i < N; i++) {
    phi[i] = 0.68 + 0.27 * i / (N - 1.0);
    double y = T_A * pow(phi[i] - T_PC, T_N);
    sy[i] = rel > 0 ? noisy(r, y, rel) : y;
  }
  gsl_rng_free(r);
}

static jam_data data(void) {
  return (jam_data){.n = N, .x = phi, .y = sy, .source = "synthetic",
                    .xname = "phi", .yname = "sigma_y"};
}

static rc_status fit_free(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL);
  jam_data d = data();
  jam_fit_opts o = jam_fit_opts_default();
  return jam_fit_yield(&d, &o, f);
}

static rc_status fit_fixed(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL);
  jam_data d = data();
  jam_fit_opts o = jam_fit_opts_default();
  o.fix_phic = 1;
  o.phic = T_PC;
  return jam_fit_yield(&d, &o, f);
}

int main(void) {
  gsl_set_error_handler_off();
  static const char *const names[] = {"A", "phi_c", "n"};
  static const double truth[] = {4.7, 0.66, 2.5};
  jam_fit f;
  jam_fit_opts o = jam_fit_opts_default();
  jam_data d = data();

  make(1, 0.0);
  CHECK(jam_fit_yield(&d, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK_REL(f.value[0], T_A, 1e-6, "exact A");
  CHECK_REL(f.value[1], T_PC, 1e-8, "exact phi_c");
  CHECK_REL(f.value[2], T_N, 1e-7, "exact n");

  CHECK(fit_free(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("yield", &f, names, truth, 3);
  static const char *const names2[] = {"A", "n"};
  static const double truth2[] = {4.7, 2.5};
  CHECK(fit_fixed(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("yield fixed", &f, names2, truth2, 2);
  CHECK(f.fixed[1] && f.err[1] == 0 && f.value[1] == T_PC && f.dof == N - 2,
        "fixed phi_c: value %g err %g dof %d", f.value[1], f.err[1], f.dof);

  check_coverage("yield free", fit_free, NULL, names, truth, 3, 50);
  check_coverage("yield fixed", fit_fixed, NULL, names2, truth2, 2, 50);

  /* Fixed phi_c above some rows: they are excluded and counted. */
  make(1, 0.0);
  o.fix_phic = 1;
  o.phic = 0.75;
  CHECK(jam_fit_yield(&d, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK(f.n_excluded > 0 && f.x_min > 0.75, "excluded %d, min phi %g",
        f.n_excluded, f.x_min);
  /* ... and every row at or below it is an error. */
  o.phic = 0.96;
  CHECK(jam_fit_yield(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "every phi is <= phi_c = 0.96"),
        "all below: %s", rc_last_error());
  /* Negative yield stress: logs are needed for the start and the model is
   * positive. */
  o = jam_fit_opts_default();
  sy[4] = -0.1;
  CHECK(jam_fit_yield(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "row 5: sigma_y = -0.1 must be > 0"),
        "negative: %s", rc_last_error());
  RC_TEST_END();
}
