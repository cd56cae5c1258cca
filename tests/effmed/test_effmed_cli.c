/* rheocap predict through the executable (env RHEOCAP): exit statuses,
 * messages, the CSV and its header, --check, --help. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "effmed.h"
#include "rc_test.h"

static char out[1 << 20];

/* Runs `rheocap ARGS` (stderr merged), returns the exit status. */
static int run(const char *args) {
  const char *exe = getenv("RHEOCAP");
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "%s %s 2>&1", exe ? exe : "rheocap", args);
  FILE *p = popen(cmd, "r");
  if (!p) return -1;
  size_t n = fread(out, 1, sizeof out - 1, p);
  out[n] = '\0';
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect(const char *args, int code, const char *phrase) {
  int rc = run(args);
  CHECK(rc == code, "'%s': exit %d, expected %d; output: %s", args, rc, code, out);
  CHECK(strstr(out, phrase) != NULL, "'%s': output lacks '%s': %s", args, phrase,
        out);
}

int main(void) {
  if (!getenv("RHEOCAP")) {
    printf("RHEOCAP not set (ctest sets it)\n");
    return 1;
  }
  /* Malformed tables: exit 2 and the FILE:LINE of the defect. */
  const char *bad[][2] = {
      {"bad_one_point.csv", "bad_one_point.csv:4"},
      {"bad_nan.csv", "bad_nan.csv:5"},
      {"bad_negative_eta.csv", "bad_negative_eta.csv:5"},
      {"bad_duplicate_ca.csv", "bad_duplicate_ca.csv:6"},
      {"bad_unsorted.csv", "bad_unsorted.csv:6"},
      {"bad_missing_column.csv", "bad_missing_column.csv:3"},
      {"bad_zero_ca.csv", "bad_zero_ca.csv:4"},
      {"bad_extra_column.csv", "bad_extra_column.csv:3"},
  };
  char args[1024];
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(args, sizeof args, "predict --model dilute --table %s --ca 0.1 --phi 0.5",
             bad[i][0]);
    expect(args, 2, bad[i][1]);
  }
  expect("predict --model confined --table bad_chi_unsorted.csv --ca 0.1 --phi 0.5", 2,
         "bad_chi_unsorted.csv:6");
  expect("predict --model confined --table bad_negative_chi.csv --ca 0.1 --phi 0.5", 2,
         "bad_negative_chi.csv:4");

  /* Bad options: exit 2 with what is allowed. */
  /* Without --table the simulated table in data/eta_in is used. */
  expect("predict --model dilute --ca 0.1 --phi 0.5", 0, "data/eta_in/rbc_perpendicular_r9.csv");
  expect("predict --model viscous --table rbc_like_toy.csv --ca 0.1 --phi 0.5", 2,
         "allowed: dilute, krieger, confined");
  expect("predict --model dilute --table rbc_like_toy.csv --ca 0:1:3 --phi 0.5", 2,
         "a > 0");
  expect("predict --model krieger --table rbc_like_toy.csv --ca 0.1 --phi 0.5,1", 2,
         "phi < phi_m");
  expect("predict --model confined --table rbc_like_toy.csv --ca 0.1 --phi 0.5", 2,
         "ca,chi,eta_in");
  expect("predict --model dilute --table rbc_like_toy.csv --ca 0.1 --phi 0.5 --rtol 0",
         2, "rtol");
  expect("predict --model dilute --table rbc_like_toy.csv --ca 0.1 --phi 0.5 --bogus 1",
         2, "unknown option '--bogus'");
  expect("predict --model dilute --table rbc_like_toy.csv --ca 0.1 --phi 0.5,0.3", 2,
         "nondecreasing");

  /* Solver failure: exit 1, the phi reached in the message. */
  expect("predict --model dilute --table steep_100x.csv --ca 1e-5 --phi 0.95 "
         "--rtol 1e-12 --max-steps 10", 1, "stopped at phi = ");

  /* --help documents every option and both table formats. */
  int rc = run("predict --help");
  CHECK(rc == 0, "--help exit %d", rc);
  const char *opts[] = {"--model", "--table", "--ca", "--phi", "--rtol", "--method",
                        "--phim", "--c ", "--vc", "--max-steps", "--out", "--check",
                        "--work-precision", "ca,eta_in", "ca,chi,eta_in",
                        "LOGARITHMICALLY", "LINEARLY", "continuation"};
  for (size_t i = 0; i < sizeof opts / sizeof opts[0]; i++)
    CHECK(strstr(out, opts[i]) != NULL, "--help lacks '%s'", opts[i]);

  /* A confined prediction against eq_lim2_visceff1 (n = 1/3), written with
   * --out and read back. */
  char outfile[256], cmd[1024];
  snprintf(outfile, sizeof outfile, "/tmp/rheocap_effmed_cli_%d.csv", (int)getpid());
  remove(outfile);
  snprintf(cmd, sizeof cmd, "predict --model confined --table confined_toy.csv "
           "--ca 1e-4:10:3 --phi 0:0.9:10 --rtol 1e-8 --out %s", outfile);
  rc = run(cmd);
  CHECK(rc == 0, "confined prediction exit %d: %s", rc, out);
  FILE *fp = fopen(outfile, "r");
  CHECK(fp != NULL, "--out wrote %s", outfile);
  if (fp) {
    char line[4096];
    int rows = 0, header = 0;
    const char *need[] = {"# model: confined", "c = 1.15", "v_c = 1.6",
                          "# table: confined_toy.csv", "# table provenance: confined_toy",
                          "rtol = 1e-08", "bdf (CVODE BDF", "# continuation used:",
                          "chi below", "# ca: 1e-4:10:3", "# phi: 0:0.9:10", "# rheocap "};
    int found[12] = {0};
    while (fgets(line, sizeof line, fp)) {
      for (int k = 0; k < 12; k++)
        if (strstr(line, need[k])) found[k] = 1;
      if (line[0] == '#') continue;
      if (!header) {
        header = 1;
        CHECK(!strcmp(line, "phi,ca,eta_rel,ca_eff,chi\n"), "CSV header '%s'", line);
        continue;
      }
      double ph, ca, eta, cae, chi, ex;
      CHECK(sscanf(line, "%lf,%lf,%lf,%lf,%lf", &ph, &ca, &eta, &cae, &chi) == 5,
            "row '%s'", line);
      effmed_closed_powerlaw(2.8, 0.2, 1.0 / 3, ca, ph, &ex);
      CHECK_REL(eta, ex, 1e-7, "CLI eta_rel vs eq_lim2_visceff1");
      CHECK_REL(cae, ca * ex, 1e-7, "ca_eff = Ca eta/eta0");
      CHECK_ABS(chi, 2 * 1.15 * cbrt(ph / 1.6), 1e-12, "chi = eq_conf_mapping");
      rows++;
    }
    fclose(fp);
    CHECK(rows == 30, "30 rows (3 Ca x 10 phi), got %d", rows);
    for (int k = 0; k < 12; k++) CHECK(found[k], "header lacks '%s'", need[k]);
    remove(outfile);
  }

  /* Continuation reported in the header for Ca = 1e-12 and 1e6. */
  expect("predict --model dilute --table rbc_like_toy.csv --ca 1e-12,1e6 --phi 0.5", 0,
         "below the table (Ca < 0.0001) for 1 of 2 Ca values, above it "
         "(Ca_eff > 10) for 1");
  /* krieger: phi_m echoed, adams selectable. */
  expect("predict --model krieger --table rbc_like_toy.csv --ca 0.1 --phi 0:0.999:4 "
         "--method adams --phim 1", 0, "phi_m = 1");
  CHECK(strstr(out, "adams (CVODE Adams") != NULL, "method echoed");

  /* --check passes at rtol 1e-6 for every method. */
  rc = run("predict --check --rtol 1e-6");
  CHECK(rc == 0 && strstr(out, "FAIL") == NULL && strstr(out, "rk8pd,kinked_100x"),
        "--check: exit %d: %s", rc, out);

  /* --work-precision: 3 methods x 11 tolerances, each within 10 rtol. */
  rc = run("predict --work-precision");
  CHECK(rc == 0, "--work-precision exit %d", rc);
  {
    int rows = 0;
    char *save = NULL;
    for (char *l = strtok_r(out, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
      char m[16];
      double rt, err;
      if (sscanf(l, "%15[a-z0-9],%lf,%lf,", m, &rt, &err) != 3) continue;
      rows++;
      CHECK(err <= 10 * rt, "work-precision %s rtol %g: error %g", m, rt, err);
    }
    CHECK(rows == 33, "33 work-precision rows, got %d", rows);
  }

  /* bench effmed: the contract's line format, and the achieved error at
   * rtol 1e-8 (wall time is not asserted: the machine is shared). */
  rc = run("bench effmed");
  CHECK(rc == 0, "bench effmed exit %d: %s", rc, out);
  {
    char *last = NULL, *save = NULL;
    double err = 1;
    for (char *l = strtok_r(out, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
      last = l;
      sscanf(l, "effmed_max_rel_error %lf", &err);
    }
    CHECK(last && !strncmp(last, "effmed_ratio ", 13), "last line '%s'",
          last ? last : "");
    CHECK(err <= 1e-7, "bench error %g <= 10 rtol", err);
  }
  RC_TEST_END();
}
