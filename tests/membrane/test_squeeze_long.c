/* Validation (label "validation", ~10-60 s): the default squeeze scene of
 * data/scenes/squeeze.ini through the library, for kB/kS = 0.2 (the
 * paper's ratio) and 1.  Asserts what our model gives (docs/membrane.md):
 * every separation converged, dE increasing, and the small-delta exponent
 * x = 2.0 +- 0.1 (linear thin-shell response; the paper reports 1.4). */
#include <math.h>

#include "mem.h"
#include "rc_test.h"

static void run(double ratio) {
  mem_mesh_params_t p = mem_mesh_params_default();
  p.shape = MEM_SHAPE_SPHERE;
  p.radius = 9;
  p.subdivision = 12;
  mem_mesh_t *m;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  mem_moduli_t k = mem_moduli_default();
  k.kappa_b = ratio * k.kappa_s;
  mem_squeeze_params_t sp = mem_squeeze_params_default();
  mem_squeeze_result_t r;
  CHECK(mem_squeeze_run(m, &k, &sp, NULL, NULL, &r) == RC_OK, "%s",
        rc_last_error());
  CHECK_REL(r.radius, 9.0, 1e-12, "radius = half height of the sphere mesh");
  for (int q = 0; q < r.npoints; q++) {
    CHECK(r.pt[q].converged, "point %d converged (|f|max %g)", q, r.pt[q].grad_max);
    CHECK(fabs(r.pt[q].delta_r - r.pt[q].delta_r_nominal) < 1e-3,
          "measured delta %g vs nominal %g", r.pt[q].delta_r, r.pt[q].delta_r_nominal);
    if (q) CHECK(r.pt[q].dE > r.pt[q - 1].dE, "dE increases");
  }
  printf("kB/kS = %g: x = %.4f +- %.4f (%d points), %.1f s\n", ratio,
         r.exponent, r.exponent_err, r.fit_points, r.seconds);
  CHECK(fabs(r.exponent - 2.0) < 0.1, "exponent %g", r.exponent);
  mem_squeeze_result_free(&r);
  mem_mesh_free(m);
}

int main(void) {
  run(0.2);
  run(1.0);
  RC_TEST_END();
}
