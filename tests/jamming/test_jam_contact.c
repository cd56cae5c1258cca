/* Contact model sigma_y = c dE(delta)/r^3 dphi^m (sec_yieldstress, c ~ 4.7)
 * with a dE(delta/r) table like the squeeze scene's: table reading and
 * log-log Steffen interpolation (power laws exact, out-of-range rejected),
 * fits with free and fixed phi_c (exact, 2 sigma, 50-seed coverage),
 * lattice against reduced units, and messages. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "jam_synth.h"

enum { N = 14, NT = 41 };
static const double T_C = 4.7, T_PC = 0.66, R = 9.0, KS = 0.02, REL = 0.05;
static double phi[N], sy[N];
static jam_etable *tab;

/* A contact energy like the paper's inset: ~delta^1.4 at small compression,
 * steeper at large (incompressibility). */
static double energy(double dr) {
  return 0.8 * (pow(dr, 1.4) + 40.0 * pow(dr, 4.0));
}

static void make(unsigned long seed, double rel, int lattice) {
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  for (int i = 0; i < N; i++) {
    phi[i] = 0.68 + 0.26 * i / (N - 1.0);
    double dr = 1.0 - cbrt(T_PC / phi[i]);
    double y = T_C * energy(dr) / (R * R * R) * pow(phi[i] - T_PC, -0.5);
    if (!lattice) y *= R / KS;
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
  make(seed, REL, 0);
  jam_data d = data();
  jam_fit_opts o = jam_fit_opts_default();
  return jam_fit_contact(&d, tab, &o, f);
}

static rc_status fit_fixed(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL, 0);
  jam_data d = data();
  jam_fit_opts o = jam_fit_opts_default();
  o.fix_phic = 1;
  o.phic = T_PC;
  return jam_fit_contact(&d, tab, &o, f);
}

static void write_file(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  fputs(text, fp);
  fclose(fp);
}

static void table_tests(const char *dir) {
  char path[512];
  snprintf(path, sizeof path, "%s/jam_etable_%ld.csv", dir, (long)getpid());
  jam_etable *t = NULL;
  /* A pure power law: exact in log-log; comments give r and kappa_S. */
  char text[512];
  snprintf(text, sizeof text,
           "# squeeze scene, synthetic\n# radius = 6\n# kappa_s = 0.5\n"
           "delta_r,dE\n0,0\n0.01,%.17g\n0.02,%.17g\n0.05,%.17g\n"
           "0.1,%.17g\n",
           2e-3, 2e-3 * pow(2, 1.4), 2e-3 * pow(5, 1.4), 2e-3 * pow(10, 1.4));
  write_file(path, text);
  CHECK(jam_etable_read(path, &t) == RC_OK, "%s", rc_last_error());
  if (t) {
    double e, s, lo, hi;
    CHECK(jam_etable_radius(t) == 6 && jam_etable_kappa_s(t) == 0.5,
          "radius %g kappa_s %g", jam_etable_radius(t),
          jam_etable_kappa_s(t));
    jam_etable_range(t, &lo, &hi);
    CHECK(lo == 0.01 && hi == 0.1, "range %g %g (0,0 row skipped)", lo, hi);
    CHECK(jam_etable_eval(t, 0.03, &e, &s) == RC_OK, "eval");
    CHECK_REL(e, 2e-3 * pow(3.0, 1.4), 1e-6, "power law in log-log");
    CHECK_REL(s, 1.4, 1e-5, "log-log slope");
    CHECK(jam_etable_eval(t, 0.2, &e, &s) == RC_EINPUT &&
              strstr(rc_last_error(), "outside the dE table range"),
          "out of range: %s", rc_last_error());
    CHECK(jam_etable_eval(t, 0.005, &e, &s) == RC_EINPUT, "below range");
  }
  jam_etable_free(t);
  t = NULL;
  write_file(path, "delta_r,E\n0.1,1\n");
  CHECK(jam_etable_read(path, &t) == RC_EINPUT &&
            strstr(rc_last_error(), "missing column 'dE'"),
        "missing column: %s", rc_last_error());
  write_file(path, "delta_r,dE\n0.1,1\n0.05,2\n0.2,3\n");
  CHECK(jam_etable_read(path, &t) == RC_EINPUT &&
            strstr(rc_last_error(), ":3: delta_r = 0.05 is not larger"),
        "unsorted: %s", rc_last_error());
  /* Leading rows without compression (as a penalty wall can measure) are
   * skipped and counted. */
  write_file(path, "delta_r,dE\n0,0\n-1e-4,1e-9\n0.01,1e-6\n0.1,1\n"
                   "0.15,2\n0.2,3\n");
  CHECK(jam_etable_read(path, &t) == RC_OK && jam_etable_skipped(t) == 2,
        "leading rows: %s", rc_last_error());
  jam_etable_free(t);
  t = NULL;
  write_file(path, "delta_r,dE\n0.1,1\n0.15,-2\n0.2,3\n");
  CHECK(jam_etable_read(path, &t) == RC_EINPUT &&
            strstr(rc_last_error(), ":3: delta_r = 0.15, dE = -2"),
        "negative: %s", rc_last_error());
  write_file(path, "delta_r,dE\n0.1,1\n0.2,3\n");
  CHECK(jam_etable_read(path, &t) == RC_EINPUT &&
            strstr(rc_last_error(), "at least 3"),
        "two rows: %s", rc_last_error());
  write_file(path, "# radius = nine\ndelta_r,dE\n0.1,1\n0.2,3\n0.3,4\n");
  CHECK(jam_etable_read(path, &t) == RC_EINPUT &&
            strstr(rc_last_error(), "is not 'KEY = NUMBER'"),
        "bad comment: %s", rc_last_error());
  CHECK(t == NULL, "no table on failure");
  remove(path);
}

int main(void) {
  gsl_set_error_handler_off();
  const char *dir = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
  table_tests(dir);

  double dr[NT], de[NT];
  for (int i = 0; i < NT; i++) {
    dr[i] = 0.002 * pow(100.0, i / (NT - 1.0)); /* 0.002 .. 0.2 */
    de[i] = energy(dr[i]);
  }
  CHECK(jam_etable_create(NT, dr, de, R, KS, &tab) == RC_OK, "%s",
        rc_last_error());

  static const char *const names[] = {"c", "phi_c"};
  static const double truth[] = {4.7, 0.66};
  jam_fit f;
  jam_fit_opts o = jam_fit_opts_default();
  jam_data d = data();

  /* Exact data: only the spline's interpolation error remains. */
  make(1, 0.0, 0);
  CHECK(jam_fit_contact(&d, tab, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK_REL(f.value[0], T_C, 2e-3, "exact c");
  CHECK_REL(f.value[1], T_PC, 2e-4, "exact phi_c");
  /* Lattice units: same c from sigma_y in dE/r^3 units. */
  make(1, 0.0, 1);
  o.units = JAM_UNITS_LATTICE;
  CHECK(jam_fit_contact(&d, tab, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK_REL(f.value[0], T_C, 2e-3, "lattice-units c");
  o = jam_fit_opts_default();

  CHECK(fit_free(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("contact", &f, names, truth, 2);
  CHECK(fit_fixed(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("contact fixed", &f, names, truth, 1);
  check_coverage("contact free", fit_free, NULL, names, truth, 2, 50);
  check_coverage("contact fixed", fit_fixed, NULL, names, truth, 1, 50);

  /* Fixed phi_c putting a row's compression beyond the table. */
  make(1, 0.0, 0);
  o.fix_phic = 1;
  o.phic = 0.45;
  CHECK(jam_fit_contact(&d, tab, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "outside the dE table range"),
        "delta beyond table: %s", rc_last_error());
  o.phic = 0.99;
  CHECK(jam_fit_contact(&d, tab, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "every phi is <= phi_c"),
        "all below: %s", rc_last_error());
  /* Reduced units without kappa_S. */
  jam_etable *t2 = NULL;
  CHECK(jam_etable_create(NT, dr, de, R, NAN, &t2) == RC_OK, "create");
  o = jam_fit_opts_default();
  CHECK(jam_fit_contact(&d, t2, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "reduced units need kappa_S"),
        "no kappa_s: %s", rc_last_error());
  jam_etable_free(t2);
  jam_etable_free(tab);
  jam_etable_free(NULL);
  RC_TEST_END();
}
