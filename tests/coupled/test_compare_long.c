/* Model versus simulation (the design card's third use), validation: a
 * short direct simulation of a dilute suspension, scene_lowphi.ini (ten
 * RBCs, r = 4.5, random positions and orientations, phi_eff 0.0626, Ca
 * 0.01, Re_p 0.1, 32^3 between walls, strain 24 after 4; ~2 min on one
 * core), against the dilute (eq_effmed_visc_unconf) and Krieger
 * (eq_effmed2_visc_unconf) models of the shipped single-cell tables
 * (data/eta_in/rbc_perpendicular_r6.csv), through `rheocap compare` on the
 * run's row in the campaign format.
 *
 * Tolerance: |eta_model - eta_sim| <= 2 sigma with sigma^2 = err_sim^2 +
 * (0.18 eta_model ln eta_model)^2.  0.18 is the tables' stated resolution
 * error of eta_in (r = 6 against r = 9 at Ca = 0.01, docs/eta_in.md),
 * propagated exactly for a constant eta_in (d ln eta / d ln eta_in =
 * ln eta in both models).  The simulation at r = 4.5 differs from the
 * tables' r = 6 by less (+5 % in eta_in at Ca = 0.01, same file), and
 * its cells are oriented at random where the table's is perpendicular
 * (the paper's choice, sec_effmed): both lie within that budget.  The
 * stored result of this scene (tests/cli/data/lowphi_r4.5.csv: dilute
 * -4.5 %, krieger -3.9 %) is checked by the quick test_cli_compare. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "rc_cli.h"
#include "rc_output.h"
#include "rc_test.h"

static char out[1 << 16];

static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

static double dev(const cJSON *js, const char *model, const char *key) {
  const cJSON *m = cJSON_GetObjectItem(cJSON_GetObjectItem(js, "models"), model);
  const cJSON *x = cJSON_GetObjectItem(cJSON_GetObjectItem(m, "all"), key);
  return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  char dir[] = "/tmp/rheocap_cmp_long_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char args[2048], sim[600], csv[600], json[600];
  snprintf(sim, sizeof sim, "%s/run", dir);
  snprintf(args, sizeof args, "run scene_lowphi.ini -q -o %s", sim);
  CHECK(run(args) == 0, "the low-phi suspension runs: %s", out);
  const double phi = rc_cli_summary(sim, "phi_eff"), ca = rc_cli_summary(sim, "ca");
  const double eta = rc_cli_summary(sim, "eta_rel"), err = rc_cli_summary(sim, "eta_rel_err");
  const double es = rc_cli_summary(sim, "eta_rel_stresslet");
  printf("simulated: phi_eff %.4f, Ca %g, eta_rel %.4f +- %.4f (stresslet %.4f), %g s\n", phi, ca,
         eta, err, es, rc_cli_summary(sim, "wall_seconds"));
  CHECK(phi > 0.05 && phi < 0.1, "phi_eff %g in the dilute range asked", phi);
  CHECK(err > 0 && err < 0.02 * eta, "an error bar under 2 %% (%g)", err);
  CHECK(fabs(eta - es) <= 0.02 * eta, "wall and stresslet viscosity agree (%g, %g)", eta, es);

  /* the row in the campaign format (the columns compare reads) */
  snprintf(csv, sizeof csv, "%s/rheology.csv", dir);
  FILE *fp = fopen(csv, "w");
  CHECK(fp != NULL, "write %s", csv);
  if (fp) {
    fprintf(fp, "# test_compare_long: rheocap run scene_lowphi.ini\n"
                "phi_eff,ca,cells_glued,eta_rel,eta_rel_err,commit\n"
                "%.10g,%.10g,0,%.10g,%.10g,test\n", phi, ca, eta, err);
    fclose(fp);
  }
  snprintf(json, sizeof json, "%s/compare.json", dir);
  /* the r = 6 tables: the resolution nearest the simulation's (the default
   * dilute/krieger table is r = 9, its eta_in 15-18 % lower) */
  snprintf(args, sizeof args,
           "compare %s --model all --table ../../data/eta_in/rbc_perpendicular_r6.csv --table "
           "../../data/eta_in/rbc_confined_r6.csv --table-err 18 -o %s", csv, json);
  CHECK(run(args) == 0, "compare: %s", out);
  cJSON *js = NULL;
  CHECK(rc_json_read_file(json, &js) == RC_OK, "the comparison's JSON");
  if (js) {
    const char *models[] = {"dilute", "krieger", "confined"};
    for (int k = 0; k < 3; k++)
      printf("%-8s %+.2f %%  %+.2f sigma\n", models[k], dev(js, models[k], "mean_dev_pct"),
             dev(js, models[k], "rms_dev_sigma"));
    for (int k = 0; k < 2; k++)
      CHECK(dev(js, models[k], "n_within_2sigma") == 1,
            "%s within 2 sigma (simulated error + 18 %% of eta_in): %+.2f %%, rms %.2f sigma",
            models[k], dev(js, models[k], "mean_dev_pct"), dev(js, models[k], "rms_dev_sigma"));
    cJSON_Delete(js);
  }
  RC_TEST_END();
}
