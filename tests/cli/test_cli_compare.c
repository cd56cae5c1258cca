/* `rheocap compare` on stored data (data/rheology_tiny.csv: TEST DATA in the
 * campaign format, made up from closed forms by data/make_rheology_tiny.py):
 *  - with the constant table eta_in = 2.5 every model value is a closed form
 *    (eq_lim_visceff1: exp(2.5 phi); eq_lim_visceff2: (1 - phi)^-2.5), so
 *    each deviation is known exactly: the phi = 0.05 points lie 1, -0.5,
 *    0.5 % off the dilute model, the phi = 0.3 points are Krieger's;
 *  - the summary says where each model holds: dilute and krieger at
 *    phi < 0.2, krieger but not dilute in [0.2, 0.66), neither at
 *    phi >= 0.66 (Herschel-Bulkley data there), as the construction says;
 *  - eta_rel_bulk is read where cells_glued > 0, eta_rel elsewhere;
 *  - with the shipped tables compare gives what predict gives at the same
 *    (phi, Ca): one code path;
 *  - a stored direct simulation at phi_eff 0.06 (data/lowphi_r4.5.csv) agrees
 *    with the dilute and Krieger models within its error plus the tables'
 *    resolution error (the model-versus-simulation test on stored data;
 *    test_compare_long reruns the simulation);
 *  - bad input is exit 2 with one line, and nothing is written. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "rc_cli.h"
#include "rc_csv.h"
#include "rc_output.h"
#include "rc_test.h"

static char out[1 << 17];
static char dir[] = "/tmp/rheocap_compare_XXXXXX";

static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

static const char *TABLES = "--table data/eta_in_const.csv --table data/eta_in_const_chi.csv";

/* ranges[k] of model m in the JSON summary */
static const cJSON *range(const cJSON *js, const char *model, int k) {
  const cJSON *m = cJSON_GetObjectItem(cJSON_GetObjectItem(js, "models"), model);
  return k < 0 ? cJSON_GetObjectItem(m, "all")
               : cJSON_GetArrayItem(cJSON_GetObjectItem(m, "ranges"), k);
}

static double rnum(const cJSON *r, const char *key) {
  const cJSON *x = cJSON_GetObjectItem(r, key);
  return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

static int rholds(const cJSON *r) { return cJSON_IsTrue(cJSON_GetObjectItem(r, "holds")); }

/* The per-point CSV row of `model` at DATA.csv line `line`: column `col`. */
static double point(const rc_csv_t *t, int line, const char *model, const char *col) {
  int cl = rc_csv_col(t, "line"), cm = rc_csv_col(t, "model"), c = rc_csv_col(t, col);
  for (int i = 0; c >= 0 && i < t->nrows; i++) {
    const char *m = rc_csv_text(t, i, cm);
    if (rc_csv_get(t, i, cl) == line && m && !strcmp(m, model)) return rc_csv_get(t, i, c);
  }
  return NAN;
}

static void expect_fail(const char *args, const char *fragment) {
  char json[600];
  snprintf(json, sizeof json, "%s/fail.json", dir);
  unlink(json);
  char a[2048];
  snprintf(a, sizeof a, "%s -o %s", args, json);
  int rc = run(a);
  RC_CLI_CHECK_REFUSED(rc, out, args, fragment);
  CHECK(access(json, F_OK) != 0, "'%s': nothing written on failure", args);
}

static void write_file(const char *name, const char *text) {
  char p[600];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *fp = fopen(p, "w");
  if (fp) {
    fputs(text, fp);
    fclose(fp);
  }
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char args[4096], json[600], csv[600];
  snprintf(json, sizeof json, "%s/cmp.json", dir);
  snprintf(csv, sizeof csv, "%s/cmp.csv", dir);

  /* ---- closed forms: every deviation known ---- */
  snprintf(args, sizeof args, "compare data/rheology_tiny.csv %s -o %s --csv %s", TABLES, json,
           csv);
  CHECK(run(args) == 0, "compare on the tiny data: %s", out);
  rc_csv_t *t = NULL;
  CHECK(rc_csv_read_mixed(csv, &t) == RC_OK, "the per-point CSV reads back: %s", rc_last_error());
  if (t) {
    CHECK(t->nrows == 3 * 18, "18 points x 3 models: %d rows", t->nrows);
    /* line 5: phi 0.05, Ca 1e-3, eta = exp(0.125) * 1.01, error 1 % */
    CHECK_REL(point(t, 5, "dilute", "eta_model"), exp(2.5 * 0.05), 1e-5, "dilute = exp(2.5 phi)");
    CHECK_REL(point(t, 5, "dilute", "dev_pct"), 100 * (1 / 1.01 - 1), 1e-4, "dev_pct -0.990 %");
    CHECK_REL(point(t, 5, "dilute", "dev_sigma"), (1 / 1.01 - 1) / 0.01, 1e-4, "dev in sigma");
    CHECK_REL(point(t, 5, "krieger", "eta_model"), pow(0.95, -2.5), 1e-5, "krieger (1-phi)^-2.5");
    CHECK_REL(point(t, 5, "confined", "eta_model"), exp(2.5 * 0.05), 1e-5,
              "confined = dilute for a table constant in chi");
    CHECK_REL(point(t, 5, "confined", "chi"), 2 * 1.15 * cbrt(0.05 / 1.6), 1e-9,
              "chi of eq_conf_mapping");
    CHECK(isnan(point(t, 5, "dilute", "chi")), "no chi for dilute");
    /* line 8: phi 0.3 glued: eta_rel_bulk = (0.7)^-2.5 * 0.99, not eta_rel */
    CHECK_REL(point(t, 8, "krieger", "eta_sim"), pow(0.7, -2.5) * 0.99, 1e-9,
              "eta_rel_bulk read for a glued point");
    CHECK_REL(point(t, 8, "krieger", "dev_pct"), 100 * (1 / 0.99 - 1), 1e-4, "krieger +1.01 %");
    CHECK(point(t, 8, "dilute", "within_2sigma") == 0, "dilute 13 %% off at phi 0.3");
    rc_csv_free(t);
  }
  cJSON *js = NULL;
  CHECK(rc_json_read_file(json, &js) == RC_OK, "the JSON summary reads back");
  if (js) {
    const cJSON *d0 = range(js, "dilute", 0), *d1 = range(js, "dilute", 1);
    const cJSON *k1 = range(js, "krieger", 1), *d2 = range(js, "dilute", 2);
    CHECK(rnum(d0, "n") == 3 && rnum(d0, "phi_lo") == 0 && rnum(d0, "phi_hi") == 0.2,
          "dilute range [0, 0.2): 3 points");
    CHECK_REL(rnum(d0, "mean_abs_dev_pct"), 100 * (1 - 1 / 1.01 + 1 / 0.995 - 1 + 1 - 1 / 1.005) / 3,
              1e-4, "mean |dev| of the dilute points");
    CHECK_REL(rnum(d0, "max_abs_dev_pct"), 100 * (1 - 1 / 1.01), 1e-4, "max |dev|");
    CHECK(rnum(d0, "max_at_ca") == 0.001, "the worst point named");
    CHECK(rholds(d0) && rholds(range(js, "krieger", 0)), "both hold at phi < 0.2");
    CHECK(!rholds(d1) && rnum(d1, "frac_within_2sigma") == 0, "dilute fails in [0.2, 0.66)");
    CHECK(rholds(k1) && rnum(k1, "n_within_2sigma") == 3, "krieger holds in [0.2, 0.66)");
    CHECK(rnum(d2, "n") == 12 && !rholds(d2), "HB data at phi >= 0.66: no model holds");
    CHECK(rnum(range(js, "confined", -1), "n") == 18, "'all' covers every point");
    CHECK(rnum(cJSON_GetObjectItem(js, "columns"), "points_bulk") == 15, "15 glued points");
    cJSON_Delete(js);
  }
  /* --table-err widens sigma in quadrature: dilute at phi 0.3 (13 % below) within 2 sigma
   * when eta_in may be 20 % off (sigma_model = 0.2 eta ln eta = 0.32 against 0.05) */
  snprintf(args, sizeof args, "compare data/rheology_tiny.csv %s --model dilute --table-err 20 "
           "-o %s --csv %s", TABLES, json, csv);
  CHECK(run(args) == 0 && !strstr(out, "line,model"), "--table-err, the CSV to --csv: %.300s", out);
  if (rc_json_read_file(json, &js) == RC_OK) {
    CHECK(rholds(range(js, "dilute", 1)), "with a 20 %% model error dilute holds at phi 0.3");
    if (rc_csv_read_mixed(csv, &t) == RC_OK) {
      int said = 0;
      for (int i = 0; i < t->ncomments; i++)
        said |= strstr(t->comments[i], "sqrt(eta_sim_err^2 + (20 % eta_model ln eta_model)^2)") != 0;
      CHECK(said, "the CSV header states sigma");
      const double em = exp(0.75), es = pow(0.7, -2.5) * 0.99;
      CHECK_REL(point(t, 8, "dilute", "dev_sigma"),
                (em - es) / hypot(0.02 * es, 0.2 * em * log(em)), 1e-4,
                "sigma = sqrt(err^2 + (0.2 eta ln eta)^2)");
      rc_csv_free(t);
    }
    CHECK(cJSON_GetObjectItem(cJSON_GetObjectItem(js, "models"), "krieger") == NULL,
          "--model dilute: one model");
    cJSON_Delete(js);
  }
  /* --ranges and --columns */
  snprintf(args, sizeof args, "compare data/rheology_tiny.csv %s --model krieger --ranges "
           "0.1,0.5 --columns phi_eff,ca,eta_rel_stresslet -o %s", TABLES, json);
  CHECK(run(args) == 0, "--ranges --columns: %s", out);
  if (rc_json_read_file(json, &js) == RC_OK) {
    const cJSON *r1 = range(js, "krieger", 1), *r2 = range(js, "krieger", 2);
    CHECK(rnum(r1, "phi_lo") == 0.1 && rnum(r1, "phi_hi") == 0.5 && rnum(r1, "n") == 3,
          "range [0.1, 0.5)");
    CHECK(rnum(r2, "phi_lo") == 0.5 && rnum(r2, "n") == 12, "range [0.5, 1)");
    CHECK(!strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(cJSON_GetObjectItem(js, "columns"),
                                                           "eta_sim_err")),
                  "eta_rel_stresslet_err"), "the error column follows ETA");
    cJSON_Delete(js);
  }

  /* ---- the shipped tables: compare = predict at the same point ---- */
  CHECK(run("compare data/rheology_tiny.csv --model krieger") == 0, "default table: %.300s", out);
  char *row = strstr(out, "\n8,krieger,");
  double cmp_eta = NAN, pred_eta = NAN;
  if (row) sscanf(row, "\n8,krieger,%*[^,],%*[^,],%*[^,],%*[^,],%lf", &cmp_eta);
  CHECK(strstr(out, "rbc_perpendicular_r9.csv"), "the default table (r = 9) is named");
  CHECK(run("predict --model krieger --ca 0.001 --phi 0.3") == 0, "predict: %.200s", out);
  row = strstr(out, "\n0.3,0.001,");
  if (row) sscanf(row, "\n0.3,0.001,%lf", &pred_eta);
  CHECK(isfinite(cmp_eta) && fabs(cmp_eta - pred_eta) <= 1e-9 * pred_eta,
        "compare %.12g = predict %.12g", cmp_eta, pred_eta);

  /* ---- a stored direct simulation (data/lowphi_r4.5.csv: ten RBCs at phi_eff 0.0626, r = 4.5,
   * Ca 0.01, eta_rel 1.2868 +- 0.0045, made by test_compare_long's scene) against the shipped
   * r = 6 tables: dilute and krieger agree within 2 sigma when sigma holds the simulated error
   * and the tables' stated resolution error, 18 % of eta_in (docs/eta_in.md), propagated as
   * 0.18 eta ln eta (0.045 here, ten times the simulated error: without it neither agrees).
   * Measured: dilute -4.5 % (-1.28 sigma), krieger -3.9 % (-1.06 sigma).  The r = 6 tables are
   * named: they are the resolution nearest the simulation's (the default r = 9 one has eta_in
   * 15-18 % lower, so it sits about 5 % lower in eta here, a resolution difference, not a model
   * one). */
  snprintf(args, sizeof args,
           "compare data/lowphi_r4.5.csv --table ../../data/eta_in/rbc_perpendicular_r6.csv "
           "--table-err 18 -o %s --csv %s", json, csv);
  CHECK(run(args) == 0, "compare on the stored simulation: %s", out);
  if (rc_csv_read_mixed(csv, &t) == RC_OK) {
    for (int k = 0; k < 2; k++) {
      const char *m = k ? "krieger" : "dilute";
      double dv = point(t, 7, m, "dev_sigma"), dp = point(t, 7, m, "dev_pct");
      printf("stored simulation vs %s: %+.2f %% = %+.2f sigma\n", m, dp, dv);
      CHECK(fabs(dv) <= 2 && fabs(dp) < 10, "%s within 2 sigma of the simulation", m);
    }
    rc_csv_free(t);
  }
  snprintf(args, sizeof args, "compare data/lowphi_r4.5.csv -o %s", json);
  CHECK(run(args) == 0, "compare without the table error: %s", out);
  if (rc_json_read_file(json, &js) == RC_OK) {
    CHECK(!rholds(range(js, "dilute", 0)) && !rholds(range(js, "krieger", 0)),
          "without the table's error neither model is within 2 sigma of the simulation");
    cJSON_Delete(js);
  }

  /* ---- bad input: exit 2, one line, nothing written ---- */
  write_file("nan.csv", "# test\nphi_eff,ca,eta_rel,eta_rel_err,commit\n0.1,0.01,1.3,0.01,abc\n"
                        "0.1,0.1,nan,0.01,abc\n");
  write_file("phi.csv", "phi_eff,ca,eta_rel,eta_rel_err\n0.1,0.01,1.3,0.01\n1.2,0.01,9,0.1\n");
  write_file("noerr.csv", "phi_eff,ca,eta_rel,eta_rel_err\n0.1,0.01,1.3,0\n");
  write_file("empty.csv", "phi_eff,ca,eta_rel,eta_rel_err\n");
  write_file("glued.csv", "phi_eff,ca,cells_glued,eta_rel,eta_rel_err\n0.5,0.01,4,3,0.1\n");
  char a[1024];
  snprintf(a, sizeof a, "compare %s/nan.csv %s", dir, TABLES);
  expect_fail(a, "nan.csv:4: column 'eta_rel': 'nan' is not a finite number");
  snprintf(a, sizeof a, "compare %s/phi.csv %s", dir, TABLES);
  expect_fail(a, "phi.csv:3: phi_eff = 1.2; allowed: 0 <= phi_eff < 1");
  snprintf(a, sizeof a, "compare %s/noerr.csv %s", dir, TABLES);
  expect_fail(a, "noerr.csv:2: eta_rel error = 0; allowed: > 0");
  snprintf(a, sizeof a, "compare %s/empty.csv %s", dir, TABLES);
  expect_fail(a, "empty.csv: no data rows");
  snprintf(a, sizeof a, "compare %s/glued.csv %s", dir, TABLES);
  expect_fail(a, "missing column 'eta_rel_bulk'");
  expect_fail("compare data/rheology_tiny.csv --columns phi_eff,ca,eta", "missing column 'eta'");
  expect_fail("compare data/rheology_tiny.csv --columns phi,ca", "expected PHI,CA,ETA[,ERR]");
  expect_fail("compare data/rheology_tiny.csv --model stokes", "--model 'stokes'; allowed:");
  expect_fail("compare data/rheology_tiny.csv --bogus 1", "unknown option '--bogus'");
  expect_fail("compare data/rheology_tiny.csv --model confined --table data/eta_in_const.csv",
              "model confined needs a ca,chi,eta_in table");
  expect_fail("compare data/rheology_tiny.csv --table data/eta_in_const.csv --table "
              "data/eta_in_const.csv", "give at most one of each kind");
  expect_fail("compare data/rheology_tiny.csv --ranges 0.5,0.2", "--ranges '0.5,0.2'");
  expect_fail("compare data/rheology_tiny.csv --table-err -1", "--table-err -1");
  expect_fail("compare data/rheology_tiny.csv --rtol 1", "rtol = 1; allowed");
  expect_fail("compare data/no_such_file.csv", "no_such_file.csv: cannot open");
  expect_fail("compare", "no data file");

  CHECK(run("help compare") == 0 && strstr(out, "dev_sigma") && strstr(out, "eta_rel_bulk") &&
            strstr(out, "--table-err") && strstr(out, "dimensionless") &&
            strstr(out, "exit status"), "help compare documents columns, units, options");
  CHECK(run("compare --help") == 0 && strstr(out, "--ranges"), "compare --help");
  RC_TEST_END();
}
