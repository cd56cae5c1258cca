/* Validation (label "validation"): a neo-Hookean spherical capsule (no
 * bending, no area or volume penalty) of radius 9 in shear, the scene of
 * test_capsule_long (72^3 between walls, chi = 0.25, particle Re 0.1),
 * steady Taylor deformation D_xz against verified references, Ca = mu gd a
 * / E_s with E_s = 3 Gs = kappa_s here (small-deformation D = 25/4 Ca in
 * both conventions):
 *   Ramanujan & Pozrikidis (1998), boundary integral: the reference;
 *   Huet & Wachs (2022), immersed boundary at high resolution, raw output
 *     in comphy-lab/basilisk-C, basilisk-wiki/sandbox/huet/tests/
 *     lagrangian_caps/data/nh_shear_3d/ (used where 1998 has no value);
 *   Doddi & Bagchi (2008), front-tracking immersed boundary (printed).
 * Tolerance and its reason: the regularised 2-point delta makes the
 * capsule hydrodynamically larger than r (r_h = 9.54 at r = 9, measured by
 * the quasi-rigid sphere: data/eta_in/ibm_volume_factor.csv), so an
 * immersed-boundary capsule deforms MORE than the boundary-integral one at
 * the same nominal Ca (Doddi & Bagchi sit 1-6 % above it too).  The test
 * asks for a relative excess D/D_ref - 1 in [-2 %, +10 %]: positive up to
 * 10 % is that known effect at r = 9, a deficit beyond 2 % would be a
 * solver error.  The last column compares with Huet & Wachs at the
 * hydrodynamic capillary number Ca r_h / r (their curve interpolated in
 * ln Ca), to show how much of the excess r_h explains.  The
 * strain is 12 (6 discarded): at Ca = 0.2 the capsule relaxes over a few
 * strain units.  The band of physics.md section 4a this test used before
 * (0.0775, 0.145, 0.25, 0.37) was wrong, not the solver (docs/cells.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rc_cli.h"
#include "rc_test.h"

#define NCA 5
static const double cas[NCA] = {0.0125, 0.025, 0.05, 0.1, 0.2};
static const double rp98[NCA] = {NAN, 0.150, 0.262, 0.385, 0.500};
static const double hw22[NCA] = {0.0803, 0.1517, 0.2626, 0.3817, 0.4959};
static const double db08[NCA] = {0.083, 0.162, 0.278, 0.392, 0.495};
static const double r_cell = 9, r_h = 9.54;

/* The Huet & Wachs curve at capillary number ca, linear in ln Ca between
 * (and beyond the last of) its points. */
static double hw22_at(double ca) {
  int i = 0;
  while (i < NCA - 2 && ca > cas[i + 1]) i++;
  const double t = log(ca / cas[i]) / log(cas[i + 1] / cas[i]);
  return hw22[i] + t * (hw22[i + 1] - hw22[i]);
}

static char out[16384];

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  char dir[] = "/tmp/rheocap_nh_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char args[2048], d[300];
  printf("%-7s %-8s %-8s %-8s %-8s %-9s %-10s %s\n", "Ca", "D_xz", "RP1998", "HW2022", "DB2008",
         "excess", "HW(Ca_h)", "excess over HW(Ca_h)");
  for (int i = 0; i < NCA; i++) {
    snprintf(d, sizeof d, "%s/nh%g", dir, cas[i]);
    snprintf(args, sizeof args,
             "run scene_capsule_r9.ini -q -o %s --set membrane.law=neohookean "
             "--set membrane.capillary_number=%g --set run.strain=12 --set run.transient_strain=6",
             d, cas[i]);
    CHECK(rc_cli_run(args, out, sizeof out) == 0, "NH capsule Ca = %g: %s", cas[i], out);
    const double D = rc_cli_summary(d, "taylor_D_xz");
    const double ref = isnan(rp98[i]) ? hw22[i] : rp98[i];
    const double ref_h = hw22_at(cas[i] * r_h / r_cell);
    printf("%-7g %-8.4f %-8.3f %-8.4f %-8.3f %+-9.3f %-10.4f %+.3f  (inclination %.3f rad, "
           "volume %.5f)\n", cas[i], D, rp98[i], hw22[i], db08[i], D / ref - 1, ref_h,
           D / ref_h - 1, rc_cli_summary(d, "inclination_xz"), rc_cli_summary(d, "cell_volume_rel"));
    CHECK(D / ref - 1 <= 0.10 && D / ref - 1 >= -0.02,
          "NH Ca = %g: D_xz %.4f is %+.1f %% off the reference %.4f (allowed -2 %% .. +10 %%)",
          cas[i], D, 100 * (D / ref - 1), ref);
  }
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
