/* Herschel-Bulkley fit (eq_HB) on synthetic data: exact data recovered
 * exactly, noisy data within 2 sigma, 2-sigma coverage >= 80 % over 50
 * seeds with relative and with sigma weights, window and JSON. */
#include <math.h>
#include <string.h>

#include "jam_synth.h"

enum { N = 24 };
static const double T_SY = 0.05, T_K = 2.0, T_P = 0.56, REL = 0.03;
static const char *const names[] = {"sigma_y", "k", "p"};
static const double truth[] = {0.05, 2.0, 0.56};

static double ca[N], sig[N], err[N];

static void make(unsigned long seed, double rel) {
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  for (int i = 0; i < N; i++) {
    ca[i] = 1e-4 * pow(1e4, i / (N - 1.0));
    double y = T_SY + T_K * pow(ca[i], T_P);
    sig[i] = rel > 0 ? noisy(r, y, rel) : y;
    err[i] = rel * y;
  }
  gsl_rng_free(r);
}

static jam_data data(int with_err) {
  return (jam_data){.n = N, .x = ca, .y = sig, .err = with_err ? err : NULL,
                    .source = "synthetic", .xname = "ca", .yname = "sigma"};
}

static rc_status fit_rel(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL);
  jam_data d = data(0);
  jam_fit_opts o = jam_fit_opts_default();
  return jam_fit_hb(&d, &o, f);
}

static rc_status fit_sigma(unsigned long seed, void *ctx, jam_fit *f) {
  (void)ctx;
  make(seed, REL);
  jam_data d = data(1);
  jam_fit_opts o = jam_fit_opts_default();
  return jam_fit_hb(&d, &o, f);
}

int main(void) {
  gsl_set_error_handler_off();
  jam_fit f;
  jam_fit_opts o = jam_fit_opts_default();

  /* Exact data: the optimum is the truth to solver precision. */
  make(1, 0.0);
  jam_data d = data(0);
  CHECK(jam_fit_hb(&d, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK_REL(f.value[0], T_SY, 1e-7, "exact sigma_y");
  CHECK_REL(f.value[1], T_K, 1e-7, "exact k");
  CHECK_REL(f.value[2], T_P, 1e-7, "exact p");
  CHECK(f.n == N && f.dof == N - 3, "n %d dof %d", f.n, f.dof);
  CHECK(!strcmp(f.weighting, "relative"), "default weighting %s",
        f.weighting);

  /* One noisy seed: within two standard errors. */
  CHECK(fit_rel(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("hb", &f, names, truth, 3);
  CHECK(f.chi2_dof > 0.25 * REL * REL && f.chi2_dof < 4 * REL * REL,
        "chi2/dof %g should be ~ rel^2 = %g for relative weights", f.chi2_dof,
        REL * REL);
  CHECK(fit_sigma(1, NULL, &f) == RC_OK, "%s", rc_last_error());
  check_recovery("hb sigma", &f, names, truth, 3);
  CHECK(f.chi2_dof > 0.3 && f.chi2_dof < 3, "chi2/dof %g should be ~1 with "
        "the true sigma", f.chi2_dof);

  check_coverage("hb relative", fit_rel, NULL, names, truth, 3, 50);
  check_coverage("hb sigma", fit_sigma, NULL, names, truth, 3, 50);

  /* Window: only rows with 1e-3 <= Ca <= 1e-1 are fitted. */
  make(1, 0.0);
  o.window_lo = 1e-3;
  o.window_hi = 1e-1;
  CHECK(jam_fit_hb(&d, &o, &f) == RC_OK, "%s", rc_last_error());
  CHECK(f.x_min >= 1e-3 && f.x_max <= 1e-1 && f.n + f.n_excluded == N &&
            f.n < N,
        "window: range %g..%g n %d excluded %d", f.x_min, f.x_max, f.n,
        f.n_excluded);
  CHECK_REL(f.value[2], T_P, 1e-6, "windowed exact p");

  /* JSON carries values, errors, chi2/dof and the range. */
  cJSON *j = NULL;
  CHECK(jam_fit_json(&f, &j) == RC_OK, "json");
  cJSON *p = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "params"), "p");
  CHECK(p && cJSON_IsNumber(cJSON_GetObjectItem(p, "value")) &&
            cJSON_GetObjectItem(p, "err"),
        "params.p.value/err");
  CHECK(cJSON_GetObjectItem(j, "chi2_dof") &&
            cJSON_GetObjectItem(cJSON_GetObjectItem(j, "data_range"), "min"),
        "chi2_dof, data_range");
  cJSON_Delete(j);

  /* Bad input: too few rows, NaN, sigma weights without a column. */
  o = jam_fit_opts_default();
  d.n = 3;
  CHECK(jam_fit_hb(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "needs at least 4"),
        "too few: %s", rc_last_error());
  d.n = N;
  sig[5] = NAN;
  CHECK(jam_fit_hb(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "synthetic: row 6: sigma = nan"),
        "nan: %s", rc_last_error());
  make(1, 0.0);
  o.weighting = JAM_WEIGHT_SIGMA;
  CHECK(jam_fit_hb(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "needs an error column"),
        "sigma without err: %s", rc_last_error());
  ca[2] = -1;
  o.weighting = JAM_WEIGHT_NONE;
  CHECK(jam_fit_hb(&d, &o, &f) == RC_EINPUT &&
            strstr(rc_last_error(), "row 3: ca = -1 must be > 0"),
        "negative Ca: %s", rc_last_error());
  /* Two distinct Ca for three parameters: the Jacobian is singular and the
   * failure is a message, not an abort or a meaningless error bar. */
  for (int i = 0; i < N; i++) {
    ca[i] = i % 2 ? 0.1 : 0.01;
    sig[i] = T_SY + T_K * pow(ca[i], T_P) * (1 + 0.01 * (i % 3));
  }
  o = jam_fit_opts_default();
  rc_status st = jam_fit_hb(&d, &o, &f);
  printf("  singular: %s\n", rc_last_error());
  CHECK(st == RC_ESOLVER && strstr(rc_last_error(), "synthetic: hb fit:"),
        "singular: status %d, %s", st, rc_last_error());
  RC_TEST_END();
}
