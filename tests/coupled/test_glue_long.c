/* Glued wall layers, validation (label 'validation', not in CI): in a
 * suspension of 45 spheres (r = 4, phi = 0.24, 9 glued to each wall) the
 * wall stress (bounce-back momentum exchange + glue forces, eq_wallstress
 * and the text after it) equals the bulk stress of the slab between the
 * glued layers (eta0 times the mean gradient across it + the stresslets of
 * the cells that are not glued over the slab volume, eq_stresslet) within
 * the error bars; the bulk profile is linear and steeper than nominal. */
#include <stdlib.h>
#include <string.h>

#include "rc_cli.h"
#include "rc_test.h"

static char out[16384];

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  char dir[] = "/tmp/rheocap_glue_long_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char scene[512], args[2048], d[600];
  snprintf(scene, sizeof scene, "%s/suspension.ini", dir);
  FILE *f = fopen(scene, "w");
  CHECK(f != NULL, "scene");
  if (!f) RC_TEST_END();
  fprintf(f, "[box]\nnx = 32\nny = 32\nnz = 48\n[fluid]\ntau = 1.5\n"
             "[walls]\nshear_rate = 0.0005\nglued_layer = 3\nglue_stiffness = 1\n"
             "[capsule]\nshape = sphere\nradius = 4\nsubdivision = 4\n"
             "[membrane]\ncapillary_number = 0.02\nkappa_b = 0\nkappa_a = 0\nkappa_v = 0\n"
             "[cells]\ncount = 45\nplacement = lattice\nkappa_int = 0.01\n"
             "[run]\nstrain = 6\ntransient_strain = 2\n[output]\nevery = 100\n");
  fclose(f);
  snprintf(d, sizeof d, "%s/out", dir);
  snprintf(args, sizeof args, "run %s -q -o %s", scene, d);
  const int rc = rc_cli_run(args, out, sizeof out);
  CHECK(rc == 0, "run: %s", out);
  const double w = rc_cli_summary(d, "sigma_xz_wall"), we = rc_cli_summary(d, "sigma_xz_wall_err");
  const double b = rc_cli_summary(d, "sigma_xz_bulk"), be = rc_cli_summary(d, "sigma_xz_bulk_err");
  const double g = rc_cli_summary(d, "shear_rate_bulk"), ge = rc_cli_summary(d, "shear_rate_bulk_err");
  printf("wall (bounce-back + glue) %.6g +- %.2g, bulk (fluid + free cells) %.6g +- %.2g, "
         "difference %.2f sigma; bulk rate %.6g +- %.2g (nominal 5e-4), eta_rel_bulk %.4f, "
         "eta_rel_stresslet_bulk %.4f, glue part top %.3g, wall seconds %.0f\n",
         w, we, b, be, (w - b) / hypot(we, be), g, ge, rc_cli_summary(d, "eta_rel_bulk"),
         rc_cli_summary(d, "eta_rel_stresslet_bulk"), rc_cli_summary(d, "sigma_xz_glue_top"),
         rc_cli_summary(d, "wall_seconds"));
  CHECK(fabs(w - b) <= 2 * hypot(we, be), "wall %.6g and bulk %.6g stress within 2 sigma (%.2g)",
        w, b, hypot(we, be));
  CHECK(g > 5e-4, "the bulk sees more than the nominal rate (%g)", g);
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
