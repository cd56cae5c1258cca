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

/* data/rheology_tiny.csv as two files, its comments and the rows up to
 * the first phi 0.85 row in part1.csv, the header and the rest in
 * part2.csv; and short.csv, a table of two other columns. */
static void split_table(const char *d) {
  char p[700], line[8192], header[8192] = "";
  FILE *in = fopen("data/rheology_tiny.csv", "r"), *o1, *o2, *o3;
  snprintf(p, sizeof p, "%s/part1.csv", d);
  o1 = fopen(p, "w");
  snprintf(p, sizeof p, "%s/part2.csv", d);
  o2 = fopen(p, "w");
  snprintf(p, sizeof p, "%s/short.csv", d);
  o3 = fopen(p, "w");
  CHECK(in && o1 && o2 && o3, "split the tiny table");
  if (!in || !o1 || !o2 || !o3) exit(1);
  int second = 0;
  while (fgets(line, sizeof line, in)) {
    if (line[0] != '#' && !header[0]) {
      snprintf(header, sizeof header, "%s", line);
      fputs(line, o1);
      fputs(line, o2);
      continue;
    }
    if (header[0] && !strncmp(line, "0.85,", 5)) second = 1;
    fputs(line, second ? o2 : o1);
  }
  fputs("a,b\n1,2\n", o3);
  fclose(in);
  fclose(o1);
  fclose(o2);
  fclose(o3);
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

  /* one table kept as two files (a series per file): read as one, the
   * same fits bit for bit; rows keep their own file and line in messages */
  split_table(dir);
  snprintf(args, sizeof args, "fit hb %s/part1.csv %s/part2.csv --columns ca,ca_eff,ca_eff_err "
           "--where 'phi_eff_nominal>=0.66' --group phi_eff_nominal -o %s/two.json", dir, dir, dir);
  CHECK(run(args) == 0, "fit hb on two files: %s", out);
  char two[600];
  snprintf(two, sizeof two, "%s/two.json", dir);
  cJSON *j1 = NULL, *j2 = NULL;
  if (rc_json_read_file(json, &j1) == RC_OK && rc_json_read_file(two, &j2) == RC_OK) {
    const cJSON *g1 = cJSON_GetObjectItem(j1, "groups"), *g2 = cJSON_GetObjectItem(j2, "groups");
    CHECK(cJSON_GetArraySize(g1) == 2 && cJSON_GetArraySize(g2) == 2, "two groups from two files");
    for (int i = 0; i < 2; i++)
      for (const char *const *pn = (const char *const[]){"sigma_y", "k", "p", NULL}; *pn; pn++) {
        const cJSON *a = param(cJSON_GetArrayItem(g1, i), *pn, "value"),
                    *b = param(cJSON_GetArrayItem(g2, i), *pn, "value");
        CHECK(a && b && a->valuedouble == b->valuedouble, "group %d %s: one file %g, two %g", i,
              *pn, a ? a->valuedouble : NAN, b ? b->valuedouble : NAN);
      }
    const cJSON *in = cJSON_GetObjectItem(j2, "inputs");
    CHECK(cJSON_GetArraySize(in) == 2 && strstr(cJSON_GetArrayItem(in, 1)->valuestring, "part2"),
          "both files echoed under inputs");
  }
  cJSON_Delete(j1);
  cJSON_Delete(j2);
  snprintf(args, sizeof args, "fit hb %s/part1.csv %s/part2.csv --columns ca,motion_cell0 "
           "--where phi_eff_nominal=0.85", dir, dir);
  char frag[700];
  snprintf(frag, sizeof frag, "rheocap: %s/part2.csv:2: column 'motion_cell0'", dir);
  expect_fail(args, frag); /* its own file, not "part1.csv + part2.csv" */
  snprintf(args, sizeof args, "fit hb %s/part1.csv data/rheology_tiny.csv %s/short.csv", dir, dir);
  expect_fail(args, "short.csv: 2 columns, but");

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
