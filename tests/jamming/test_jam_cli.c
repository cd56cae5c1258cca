/* `rheocap fit` end to end (env RHEOCAP = the built executable): every
 * kind on synthetic CSV files gives exit 0 and JSON with the truth inside
 * 2 sigma; bad input (missing column, NaN, too few rows, negative stress,
 * phi <= phi_c everywhere, delta outside the dE table, unknown option or
 * kind, missing --table) gives one message naming the file:line or option
 * and exit status 2; --help documents every option. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "jam.h"
#include "rc_output.h"
#include "rc_test.h"

static char dir[512], errtxt[8192], outtxt[65536];
static const char *exe;

static void slurp(const char *path, char *buf, size_t n) {
  FILE *fp = fopen(path, "r");
  size_t m = fp ? fread(buf, 1, n - 1, fp) : 0;
  buf[m] = '\0';
  if (fp) fclose(fp);
}

/* Runs `rheocap ARGS`, returns the exit status; stdout/stderr captured. */
static int run(const char *args) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s >out.txt 2>err.txt", dir, exe,
           args);
  int st = system(cmd);
  char p[1024];
  snprintf(p, sizeof p, "%s/out.txt", dir);
  slurp(p, outtxt, sizeof outtxt);
  snprintf(p, sizeof p, "%s/err.txt", dir);
  slurp(p, errtxt, sizeof errtxt);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static FILE *create(const char *name) {
  char p[1024];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return fopen(p, "w");
}

static void expect_fail(const char *args, const char *fragment) {
  int rc = run(args);
  CHECK(rc == 2, "'%s': exit %d, expected 2 (stderr: %s)", args, rc, errtxt);
  CHECK(strstr(errtxt, fragment) != NULL, "'%s': stderr '%s' lacks '%s'",
        args, errtxt, fragment);
  CHECK(strchr(errtxt, '\n') == errtxt + strlen(errtxt) - 1,
        "'%s': one line expected: %s", args, errtxt);
}

/* The JSON parameter `name` of the last run's stdout, within 2 sigma of
 * `truth`. */
static void expect_param(const char *what, const char *name, double truth) {
  cJSON *j = cJSON_Parse(outtxt);
  CHECK(j != NULL, "%s: stdout is not JSON: %.200s", what, outtxt);
  cJSON *p = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "params"), name);
  double v = cJSON_GetNumberValue(cJSON_GetObjectItem(p, "value"));
  double e = cJSON_GetNumberValue(cJSON_GetObjectItem(p, "err"));
  CHECK(p && e > 0 && fabs(v - truth) <= 2 * e,
        "%s: %s = %g +- %g, truth %g", what, name, v, e, truth);
  CHECK(cJSON_GetObjectItem(j, "input") && cJSON_GetObjectItem(j, "options") &&
            cJSON_GetObjectItem(j, "chi2_dof") &&
            cJSON_GetObjectItem(j, "data_range"),
        "%s: input/options/chi2_dof/data_range echoed", what);
  cJSON_Delete(j);
}

int main(void) {
  exe = getenv("RHEOCAP");
  if (!exe) {
    printf("RHEOCAP not set (run through ctest)\n");
    return 1;
  }
  const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
  snprintf(dir, sizeof dir, "%s/rheocap_fit_cli_%ld", tmp, (long)getpid());
  CHECK(rc_mkdir_p(dir) == RC_OK, "%s", rc_last_error());
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 7);

  /* hb: ca,sigma,sigma_err */
  FILE *fp = create("hb.csv");
  fprintf(fp, "# synthetic Herschel-Bulkley, sigma_y=0.05 k=2 p=0.56\n"
              "ca,sigma,sigma_err\n");
  for (int i = 0; i < 20; i++) {
    double c = 1e-4 * pow(1e4, i / 19.0), s = 0.05 + 2 * pow(c, 0.56);
    fprintf(fp, "%.10g,%.10g,%.10g\n", c,
            s * (1 + 0.03 * gsl_ran_gaussian(r, 1)), 0.03 * s);
  }
  fclose(fp);
  CHECK(run("fit hb hb.csv") == 0, "hb: %s", errtxt);
  expect_param("hb", "p", 0.56);
  expect_param("hb", "sigma_y", 0.05);
  CHECK(run("fit hb hb.csv -o res/hb.json --window 1e-3:1") != 0,
        "-o into a missing folder fails");
  CHECK(run("fit hb hb.csv -o hb.json --window=1e-3:") == 0, "%s", errtxt);
  {
    char p[1024];
    snprintf(p, sizeof p, "%s/hb.json", dir);
    slurp(p, outtxt, sizeof outtxt);
    expect_param("hb -o", "k", 2.0);
    cJSON *j = cJSON_Parse(outtxt);
    cJSON *dr = cJSON_GetObjectItem(j, "data_range");
    CHECK(cJSON_GetNumberValue(cJSON_GetObjectItem(dr, "min")) >= 1e-3,
          "window echoed in data_range");
    CHECK(!strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(j, "weighting")),
                  "sigma"),
          "the sigma_err column weights");
    cJSON_Delete(j);
  }

  /* yield: phi,sigma_y */
  fp = create("yield.csv");
  fprintf(fp, "phi,sigma_y\n");
  for (int i = 0; i < 16; i++) {
    double phi = 0.68 + 0.27 * i / 15.0, s = 4.7 * pow(phi - 0.66, 2.5);
    fprintf(fp, "%.10g,%.10g\n", phi, s * (1 + 0.05 * gsl_ran_gaussian(r, 1)));
  }
  fclose(fp);
  CHECK(run("fit yield yield.csv") == 0, "yield: %s", errtxt);
  expect_param("yield", "n", 2.5);
  expect_param("yield", "phi_c", 0.66);
  CHECK(run("fit yield yield.csv --phic 0.66") == 0, "yield fixed: %s",
        errtxt);
  expect_param("yield fixed", "A", 4.7);

  /* contact: table and data */
  fp = create("squeeze.csv");
  fprintf(fp, "# squeeze scene (synthetic)\n# radius = 9\n# kappa_s = 0.02\n"
              "delta_r,dE\n0,0\n");
  for (int i = 0; i < 41; i++) {
    double d = 0.002 * pow(100.0, i / 40.0);
    fprintf(fp, "%.12g,%.12g\n", d, 0.8 * (pow(d, 1.4) + 40 * pow(d, 4)));
  }
  fclose(fp);
  fp = create("contact.csv");
  fprintf(fp, "phi,sigma_y\n");
  for (int i = 0; i < 14; i++) {
    double phi = 0.68 + 0.26 * i / 13.0, d = 1 - cbrt(0.66 / phi);
    double s = 4.7 * 0.8 * (pow(d, 1.4) + 40 * pow(d, 4)) / (81 * 0.02) *
               pow(phi - 0.66, -0.5);
    fprintf(fp, "%.10g,%.10g\n", phi, s * (1 + 0.05 * gsl_ran_gaussian(r, 1)));
  }
  fclose(fp);
  CHECK(run("fit contact contact.csv --table squeeze.csv") == 0, "contact: %s",
        errtxt);
  expect_param("contact", "c", 4.7);
  expect_param("contact", "phi_c", 0.66);

  /* powerlaw: ca,eta with a window */
  fp = create("eta.csv");
  fprintf(fp, "ca,eta\n");
  for (int i = 0; i < 31; i++) {
    double c = 1e-4 * pow(1e5, i / 30.0);
    double e = c < 1e-2 ? 30.0 : 3.0 / sqrt(c);
    fprintf(fp, "%.10g,%.10g\n", c, e * (1 + 0.04 * gsl_ran_gaussian(r, 1)));
  }
  fclose(fp);
  CHECK(run("fit powerlaw eta.csv --window 1e-2:10") == 0, "powerlaw: %s",
        errtxt);
  expect_param("powerlaw", "q", -0.5);

  /* collapse: phi,ca,sigma */
  fp = create("flow.csv");
  fprintf(fp, "phi,ca,sigma\n");
  static const double PHI[10] = {0.50,  0.55, 0.60, 0.63, 0.645,
                                 0.675, 0.69, 0.72, 0.76, 0.80};
  for (int a = 0; a < 10; a++)
    for (int i = 0; i < 12; i++) {
      double c = 1e-5 * pow(1e5, i / 11.0), dp = fabs(PHI[a] - 0.66);
      double x = c / pow(dp, 2.5 / 0.55);
      double F = PHI[a] < 0.66 ? x / (1 + pow(x, 0.45)) : 1 + pow(x, 0.55);
      fprintf(fp, "%.6g,%.10g,%.10g\n", PHI[a], c,
              pow(dp, 2.5) * F * (1 + 0.02 * gsl_ran_gaussian(r, 1)));
    }
  fclose(fp);
  CHECK(run("fit collapse flow.csv") == 0, "collapse: %s", errtxt);
  expect_param("collapse", "phi_c", 0.66);
  expect_param("collapse", "Delta", 2.5);
  expect_param("collapse", "beta", 2.5 * 0.45 / 0.55);
  CHECK(strstr(outtxt, "\"collapse_rms\""), "collapse_rms reported");

  /* Bad input: one line, exit 2. */
  fp = create("nan.csv");
  fprintf(fp, "ca,sigma\n1e-3,0.1\n1e-2,nan\n1e-1,0.5\n1,2\n");
  fclose(fp);
  fp = create("few.csv");
  fprintf(fp, "# three rows\nca,sigma\n1e-3,0.1\n1e-2,0.2\n1e-1,0.5\n");
  fclose(fp);
  fp = create("neg.csv");
  fprintf(fp, "phi,sigma_y\n0.7,0.01\n0.75,-0.02\n0.8,0.1\n0.85,0.2\n");
  fclose(fp);
  expect_fail("fit hb yield.csv", "yield.csv: missing column 'ca'");
  expect_fail("fit hb nan.csv", "nan.csv:3: column 'sigma': 'nan' is not");
  expect_fail("fit hb few.csv", "few.csv: 3 data rows, the hb fit needs at "
                                "least 4");
  expect_fail("fit yield neg.csv", "neg.csv:3: sigma_y = -0.02 must be > 0");
  expect_fail("fit yield yield.csv --phic 0.99", "every phi is <= phi_c");
  expect_fail("fit contact contact.csv --table squeeze.csv --phic 0.4",
              "outside the dE table range");
  expect_fail("fit contact contact.csv", "--table FILE");
  expect_fail("fit contact contact.csv --table nofile.csv",
              "nofile.csv: cannot open");
  expect_fail("fit hb hb.csv --bogus 1", "unknown option '--bogus'");
  expect_fail("fit hb hb.csv --phic 0.6", "option --phic does not apply");
  expect_fail("fit hb hb.csv --window 1:0.1", "--window");
  expect_fail("fit hb hb.csv --weights heavy", "--weights: 'heavy'");
  expect_fail("fit hb", "no data file");
  expect_fail("fit flow hb.csv", "unknown kind 'flow'");
  expect_fail("fit collapse hb.csv", "missing column 'phi'");
  expect_fail("fit hb hb.csv --columns ca,sigma,err", "missing column 'err'");
  expect_fail("fit hb hb.csv --columns ca", "--columns: 'ca' must be");
  CHECK(run("fit hb hb.csv --columns ca,sigma --weights none") == 0, "%s",
        errtxt);
  CHECK(strstr(outtxt, "\"weighting\":\t\"none\""), "weights none: %.300s",
        outtxt);
  expect_fail("fit powerlaw eta.csv --window 5:10", "rows inside the window");

  /* Help: every option and the formats. */
  CHECK(run("fit --help") == 0, "fit --help");
  static const char *const opts[] = {
      "--output", "--window", "--weights", "--columns", "--phic", "--table",
      "--units", "--radius", "--kappa-s", "--dphi-exp", "--degree", "--help"};
  for (size_t i = 0; i < sizeof opts / sizeof opts[0]; i++)
    CHECK(strstr(outtxt, opts[i]), "fit --help lacks %s", opts[i]);
  static const char *const kinds[] = {"hb", "yield", "contact", "powerlaw",
                                      "collapse"};
  for (int i = 0; i < 5; i++) {
    char a[64];
    snprintf(a, sizeof a, "fit %s --help", kinds[i]);
    CHECK(run(a) == 0 && strstr(outtxt, "Data columns:") &&
              strstr(outtxt, "--window"),
          "%s", a);
  }
  CHECK(run("help fit") == 0 && strstr(outtxt, "collapse"), "help fit");

  gsl_rng_free(r);
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  CHECK(system(cmd) == 0, "cleanup");
  RC_TEST_END();
}
