/* Glued wall layers, validation (label 'validation', not in CI): in a
 * suspension of spheres between glued layers the wall stress (bounce-back
 * momentum exchange + glue forces, eq_wallstress and the text after it)
 * equals the bulk stress of the slab between the glued layers (eta0 times
 * the mean gradient across it + the shear force the cells carry across
 * the slab's planes, averaged over it) within 2 sigma of their
 * combined error, and the bulk profile is steeper than nominal.  Two
 * suspensions: 45 neo-Hookean-like spheres on a lattice (r = 4, phi 0.24),
 * and a dense random packing (`placement = random`, dry growth, phi_bare
 * 0.5) of capsules with bending, area and volume moduli. */
#include <stdlib.h>
#include <string.h>

#include "rc_cli.h"
#include "rc_test.h"

static char out[16384];

static void suspension(const char *dir, const char *name, double kg, const char *membrane,
                       const char *cells, double strain) {
  char scene[512], args[2048], d[600];
  snprintf(scene, sizeof scene, "%s/%s.ini", dir, name);
  FILE *f = fopen(scene, "w");
  CHECK(f != NULL, "scene");
  if (!f) return;
  fprintf(f, "[box]\nnx = 32\nny = 32\nnz = 48\n[fluid]\ntau = 1.5\n"
             "[walls]\nshear_rate = 0.0005\nglued_layer = 3\nglue_stiffness = %g\n"
             "[capsule]\nshape = sphere\nradius = 4\nsubdivision = 4\n"
             "[membrane]\ncapillary_number = 0.02\n%s\n"
             "[cells]\n%s\nkappa_int = 0.01\n"
             "[run]\nstrain = %g\ntransient_strain = 2\n[output]\nevery = 100\n", kg, membrane,
          cells, strain);
  fclose(f);
  snprintf(d, sizeof d, "%s/%s", dir, name);
  snprintf(args, sizeof args, "run %s -q -o %s", scene, d);
  const int rc = rc_cli_run(args, out, sizeof out);
  CHECK(rc == 0, "%s run: %s", name, out);
  const double w = rc_cli_summary(d, "sigma_xz_wall"), we = rc_cli_summary(d, "sigma_xz_wall_err");
  const double b = rc_cli_summary(d, "sigma_xz_bulk"), be = rc_cli_summary(d, "sigma_xz_bulk_err");
  const double g = rc_cli_summary(d, "shear_rate_bulk"), ge = rc_cli_summary(d, "shear_rate_bulk_err");
  printf("%s: phi_bare %.3f, wall (bounce-back + glue) %.6g +- %.2g, bulk (fluid + free cells) "
         "%.6g +- %.2g, difference %.2f sigma; bulk rate %.6g +- %.2g (nominal 5e-4), "
         "eta_rel_bulk %.4f, eta_rel_stresslet_bulk %.4f, glue part top %.3g, wall seconds %.0f\n",
         name, rc_cli_summary(d, "volume_fraction"), w, we, b, be, (w - b) / hypot(we, be), g, ge,
         rc_cli_summary(d, "eta_rel_bulk"), rc_cli_summary(d, "eta_rel_stresslet_bulk"),
         rc_cli_summary(d, "sigma_xz_glue_top"), rc_cli_summary(d, "wall_seconds"));
  CHECK(fabs(w - b) <= 2 * hypot(we, be), "%s: wall %.6g and bulk %.6g stress within 2 sigma (%.2g)",
        name, w, b, hypot(we, be));
  CHECK(g > 5e-4, "%s: the bulk sees more than the nominal rate (%g)", name, g);
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  char dir[] = "/tmp/rheocap_glue_long_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  suspension(dir, "lattice_phi0.24", 1, "kappa_b = 0\nkappa_a = 0\nkappa_v = 0",
             "count = 45\nplacement = lattice", 6);
  /* packed to phi_bare 0.5 the spheres press on each other: without area
   * and volume moduli a squeezed membrane folds, with kappa_v 0.1 its
   * volume is 1.1 % off (the packer's acceptance refuses both); with
   * kappa_alpha 1 as well the run trips the density guard at strain 2.9;
   * K_g 1 let a glued cell lag 0.5 l.u. (the guard) at strain 1.7.  So:
   * kappa_alpha 0.1, kappa_A = kappa_V = 1, K_g 2.5.  Here the slab's
   * particle stress must come from the momentum balance across its planes
   * (P_bulk_xz): the free cells' stresslets counted whole put it 10 %
   * (6.8 sigma) above the wall stress (docs/dense.md). */
  suspension(dir, "random_phi0.5", 2.5,
             "kappa_b = 0.002\nkappa_alpha = 0.1\nkappa_a = 1\nkappa_v = 1",
             "volume_fraction = 0.5\nplacement = random\nseed = 3", 6);
  char args[700];
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
