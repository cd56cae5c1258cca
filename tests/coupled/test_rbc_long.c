/* Validation (label "validation"): one RBC (r = 6, 812 nodes, the scene of
 * the eta_in tables, data/scenes/rbc_single.ini, strain 24 after 6) with
 * its major plane perpendicular to the shear plane, at Ca = 1e-3 ... 0.3
 * (about 20 min on 2 cores):
 *  - tumbling at Ca = 1e-3 and tank-treading at Ca = 0.3, told apart by the
 *    marked node against the body's x-z major axis (motion_cell0);
 *  - the Taylor deformation D linear in Ca at small Ca (the paper's inset
 *    to fig_singlecell_visc, "for Ca <~ 0.1"): the chord slopes
 *    (D(Ca) - D(1e-3)) / (Ca - 1e-3) at Ca = 2.5e-3 and 0.01 agree within
 *    15 %, and D still grows to Ca = 0.05.  At this resolution the growth
 *    is sublinear beyond Ca ~ 0.02 (the eta_in tables: chord slope 0.39 at
 *    0.01, 0.20 at 0.05) and D drops at Ca = 0.1, where the motion
 *    changes; docs/eta_in.md;
 *  - wall and stresslet viscosity agree within 2 % at every Ca;
 *  - eta_in(Ca -> 0) against the paper's 2.8 at the paper's resolution
 *    (r = 9, 812 nodes; box 72^3, Ca = 1e-3), per effective volume fraction
 *    as in the paper: phi_eff/phi_bare = eta_in/2.5 of a quasi-rigid sphere
 *    in the same box (data/scenes/sphere_rigid.ini); within 15 % (the
 *    walls at H = 8r are not removed). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "rc_cli.h"
#include "rc_output.h"
#include "rc_test.h"

static char out[16384];

static int motion_is(const char *dir, const char *want, char *got, size_t n) {
  char path[512];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  cJSON *js = NULL;
  snprintf(got, n, "?");
  if (rc_json_read_file(path, &js) != RC_OK) return 0;
  const cJSON *it = cJSON_GetObjectItem(js, "motion_cell0");
  if (cJSON_IsString(it)) snprintf(got, n, "%s", it->valuestring);
  cJSON_Delete(js);
  return strcmp(got, want) == 0;
}

int main(void) {
  const char *src = getenv("RHEOCAP_SOURCE");
  if (!getenv("RHEOCAP") || !src) return 1;
  char dir[] = "/tmp/rheocap_rbc_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  const double cas[5] = {1e-3, 2.5e-3, 0.01, 0.05, 0.3};
  double D[5], ein[5];
  char args[4096], d[5][256], motion[32];
  for (int i = 0; i < 5; i++) {
    snprintf(d[i], sizeof d[i], "%s/ca%g", dir, cas[i]);
    snprintf(args, sizeof args,
             "run '%s/data/scenes/rbc_single.ini' -q -o %s --set run.strain=24 "
             "--set run.transient_strain=6 --set membrane.capillary_number=%g",
             src, d[i], cas[i]);
    CHECK(rc_cli_run(args, out, sizeof out) == 0, "RBC run Ca = %g: %s", cas[i], out);
    D[i] = rc_cli_summary(d[i], "taylor_D");
    ein[i] = rc_cli_summary(d[i], "eta_in_wall");
    const double ew = rc_cli_summary(d[i], "eta_rel"), es = rc_cli_summary(d[i], "eta_rel_stresslet");
    motion_is(d[i], "", motion, sizeof motion);
    printf("Ca = %-6g eta_in %.4f (stresslet %.4f)  D %.5f  marked node %.4f  body %.4f  %s\n",
           cas[i], ein[i], rc_cli_summary(d[i], "eta_in_stresslet"), D[i],
           rc_cli_summary(d[i], "marked_node_rate_cell0"),
           rc_cli_summary(d[i], "body_rotation_rate_cell0"), motion);
    CHECK_REL(es - 1, ew - 1, 0.02, "stresslet against wall particle viscosity");
  }
  CHECK(motion_is(d[0], "tumbling", motion, sizeof motion), "Ca = 1e-3 tumbles: %s", motion);
  CHECK(motion_is(d[4], "tank-treading", motion, sizeof motion), "Ca = 0.3 tank-treads: %s",
        motion);
  double slope[3];
  for (int i = 1; i <= 3; i++) slope[i - 1] = (D[i] - D[0]) / (cas[i] - cas[0]);
  printf("D chord slopes from Ca = 1e-3: %.4f (2.5e-3) %.4f (0.01) %.4f (0.05)\n", slope[0],
         slope[1], slope[2]);
  CHECK_REL(slope[0], slope[1], 0.15, "D linear in Ca for Ca <= 0.01");
  CHECK(D[3] > D[2] && D[2] > D[1] && D[1] > D[0], "D grows with Ca up to 0.05: %.5f %.5f %.5f %.5f",
        D[0], D[1], D[2], D[3]);
  /* the paper's resolution: r = 9 in (8r)^3 at particle Re 0.1 */
  const char *r9 = "--set capsule.radius=9 --set box.nx=72 --set box.ny=72 --set box.nz=72 "
                   "--set walls.shear_rate=0.000204444";
  char drbc[300], dsph[300];
  snprintf(drbc, sizeof drbc, "%s/rbc_r9", dir);
  snprintf(args, sizeof args,
           "run '%s/data/scenes/rbc_single.ini' -q -o %s %s --set run.strain=24 "
           "--set run.transient_strain=6 --set membrane.capillary_number=0.001",
           src, drbc, r9);
  CHECK(rc_cli_run(args, out, sizeof out) == 0, "RBC r = 9: %s", out);
  snprintf(dsph, sizeof dsph, "%s/sphere_r9", dir);
  snprintf(args, sizeof args,
           "run '%s/data/scenes/sphere_rigid.ini' -q -o %s %s --set capsule.subdivision=14", src,
           dsph, r9);
  CHECK(rc_cli_run(args, out, sizeof out) == 0, "sphere r = 9: %s", out);
  const double bare = rc_cli_summary(drbc, "eta_in_wall");
  const double factor = rc_cli_summary(dsph, "eta_in_wall") / 2.5, e0 = bare / factor;
  printf("r = 9, Ca = 1e-3: eta_in bare %.4f, phi_eff/phi_bare %.4f (sphere), effective %.4f "
         "(paper 2.8); r = 6 bare %.4f\n", bare, factor, e0, ein[0]);
  CHECK_REL(e0, 2.8, 0.15, "eta_in(Ca -> 0) per effective volume fraction at r = 9");
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
