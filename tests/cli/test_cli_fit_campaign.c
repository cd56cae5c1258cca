/* `rheocap fit` reads a campaign table as it is (data/rheology_tiny.csv:
 * TEST DATA in the format of docs/dense.md, made by
 * data/make_rheology_tiny.py; its phi 0.75 and 0.85 rows follow
 * Herschel-Bulkley sigma-hat = ca_eff = s_y + 2 Ca^0.56 with s_y = 0.05 and
 * 0.12 times a fixed +-1.2 % pattern):
 *  - columns chosen by name (--columns), rows by --where, one fit per value
 *    of --group, with a --group-table CSV of the parameters per group;
 *  - text columns of the table (commit, summary, motion_cell0) are no
 *    obstacle, but a text or NaN in a column a fit uses is exit 2 naming
 *    FILE:LINE, and so are bad conditions and a group too small to fit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "rc_cli.h"
#include "rc_csv.h"
#include "rc_test.h"

static char out[1 << 17];
static char dir[] = "/tmp/rheocap_fitcamp_XXXXXX";

static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

static const cJSON *param(const cJSON *fit, const char *name, const char *what) {
  return cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(fit, "params"), name), what);
}

/* value within 2 err of truth (and err > 0) */
static void expect_param(const cJSON *fit, const char *name, double truth, const char *what) {
  const cJSON *v = param(fit, name, "value"), *e = param(fit, name, "err");
  CHECK(cJSON_IsNumber(v) && cJSON_IsNumber(e) && e->valuedouble > 0 &&
            fabs(v->valuedouble - truth) <= 2 * e->valuedouble,
        "%s: %s = %g +- %g, truth %g", what, name, v ? v->valuedouble : NAN,
        e ? e->valuedouble : NAN, truth);
}

static void expect_fail(const char *args, const char *fragment) {
  int rc = run(args);
  RC_CLI_CHECK_REFUSED(rc, out, args, fragment);
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char args[4096], json[600], table[600];
  snprintf(json, sizeof json, "%s/hb.json", dir);
  snprintf(table, sizeof table, "%s/groups.csv", dir);

  /* one phi: --where */
  snprintf(args, sizeof args, "fit hb data/rheology_tiny.csv --columns ca,ca_eff,ca_eff_err "
           "--where phi_eff_nominal=0.75 -o %s", json);
  CHECK(run(args) == 0, "fit hb on the campaign table: %s", out);
  cJSON *js = NULL;
  if (rc_json_read_file(json, &js) == RC_OK) {
    CHECK(cJSON_GetObjectItem(js, "n")->valueint == 6, "six rows at phi 0.75");
    expect_param(js, "sigma_y", 0.05, "phi 0.75");
    expect_param(js, "k", 2.0, "phi 0.75");
    expect_param(js, "p", 0.56, "phi 0.75");
    const cJSON *w = cJSON_GetObjectItem(cJSON_GetObjectItem(js, "options"), "where");
    CHECK(cJSON_GetArraySize(w) == 1 &&
              !strcmp(cJSON_GetArrayItem(w, 0)->valuestring, "phi_eff_nominal=0.75"),
          "the condition is echoed");
    cJSON_Delete(js);
  }

  /* every phi >= phi_c: --group, --group-table */
  snprintf(args, sizeof args, "fit hb data/rheology_tiny.csv --columns ca,ca_eff,ca_eff_err "
           "--where 'phi_eff_nominal>=0.66' --group phi_eff_nominal --group-table %s -o %s",
           table, json);
  CHECK(run(args) == 0, "fit hb --group: %s", out);
  if (rc_json_read_file(json, &js) == RC_OK) {
    const cJSON *g = cJSON_GetObjectItem(js, "groups");
    CHECK(cJSON_GetArraySize(g) == 2, "two groups");
    const cJSON *g0 = cJSON_GetArrayItem(g, 0), *g1 = cJSON_GetArrayItem(g, 1);
    CHECK(g0 && g1 && cJSON_GetObjectItem(g0, "group_value")->valuedouble == 0.75 &&
              cJSON_GetObjectItem(g1, "group_value")->valuedouble == 0.85,
          "groups in ascending order");
    if (g0 && g1) {
      expect_param(g0, "sigma_y", 0.05, "group 0.75");
      expect_param(g1, "sigma_y", 0.12, "group 0.85");
      expect_param(g1, "p", 0.56, "group 0.85");
    }
    CHECK(!strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(js, "group_by")), "phi_eff_nominal"),
          "group_by named");
    cJSON_Delete(js);
  }
  rc_csv_t *t = NULL;
  CHECK(rc_csv_read(table, &t) == RC_OK, "the group table is a numeric CSV: %s", rc_last_error());
  if (t) {
    int cg = rc_csv_col(t, "phi_eff_nominal"), cs = rc_csv_col(t, "sigma_y"),
        ce = rc_csv_col(t, "sigma_y_err"), cn = rc_csv_col(t, "n");
    CHECK(t->nrows == 2 && cg >= 0 && cs >= 0 && ce >= 0 && cn >= 0 &&
              rc_csv_col(t, "p_err") >= 0 && rc_csv_col(t, "chi2_dof") >= 0,
          "group table columns");
    if (t->nrows == 2 && cs >= 0 && ce >= 0)
      CHECK(fabs(rc_csv_get(t, 1, cs) - 0.12) <= 2 * rc_csv_get(t, 1, ce) &&
                rc_csv_get(t, 1, cn) == 6,
            "group table row of phi 0.85");
    rc_csv_free(t);
  }
  /* the groups' table feeds the next fit without editing: column names only */
  snprintf(args, sizeof args, "fit yield %s --columns phi_eff_nominal,sigma_y,sigma_y_err", table);
  CHECK(run(args) == 2 && strstr(out, "2 data rows"),
        "yield reads the group table (two phi are too few to fit, as it says): %s", out);

  /* other kinds, same selection */
  CHECK(run("fit powerlaw data/rheology_tiny.csv --columns ca,eta_rel_bulk,eta_rel_bulk_err "
            "--where phi_eff_nominal=0.85 --where 'ca>=1e-3'") == 0 &&
            strstr(out, "\"n\":\t4"),
        "powerlaw on four rows: %.400s", out);

  /* bad requests */
  expect_fail("fit hb data/rheology_tiny.csv --columns ca,ca_eff,ca_eff_err --group "
              "phi_eff_nominal", "group phi_eff_nominal = 0.05: ");
  expect_fail("fit hb data/rheology_tiny.csv --columns ca,motion_cell0",
              "rheology_tiny.csv:5: column 'motion_cell0': 'tumbling' is not a finite number");
  expect_fail("fit hb data/rheology_tiny.csv --columns ca,ca_eff --where phi=0.75",
              "missing column 'phi' (named by --where phi=0.75)");
  expect_fail("fit hb data/rheology_tiny.csv --columns ca,ca_eff --where 'phi_eff_nominal>0.9'",
              "no row meets --where phi_eff_nominal>0.9");
  expect_fail("fit hb data/rheology_tiny.csv --where phi_eff_nominal", "expected COLUMN OP VALUE");
  expect_fail("fit hb data/rheology_tiny.csv --where phi_eff_nominal=x", "'x' is not a finite");
  expect_fail("fit hb data/rheology_tiny.csv --columns ca,ca_eff --group nope", "missing column "
              "'nope' (named by --group)");
  expect_fail("fit hb data/rheology_tiny.csv --group-table x.csv", "--group-table needs --group");
  CHECK(access("x.csv", F_OK) != 0, "nothing written");
  CHECK(run("fit hb --help") == 0 && strstr(out, "--where") && strstr(out, "--group-table"),
        "fit hb --help documents the selection");
  RC_TEST_END();
}
