/* Couette flow between walls moving at -u and +u: halfway bounce-back makes
 * the linear profile exact for any tau, and the wall stress from momentum
 * exchange (eq_wallstress) equals eta0 * shear_rate on both walls. */
#include <stdlib.h>

#include "lbm_test_util.h"
#include "rc_test.h"

static void couette(double tau, int nz, lbm_collision coll) {
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = 4;
  p.ny = 1;
  p.nz = nz;
  p.tau = tau;
  p.collision = coll;
  p.walls = 1;
  p.wall_velocity = 0.02;
  p.nthreads = 1;
  lbm_t *lb;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  const double nu = (tau - 0.5) / 3.0, rate = 2 * p.wall_velocity / nz;
  CHECK(lbm_step(lb, lbm_test_relax_steps(nz, nu, 1e-14)) == RC_OK, "%s",
        rc_last_error());
  double *ux = malloc(sizeof(double) * (size_t)nz), err = 0;
  lbm_test_profile(lb, ux);
  for (int z = 0; z < nz; z++) {
    const double exact = -p.wall_velocity + rate * (z + 0.5);
    err = fmax(err, fabs(ux[z] - exact) / p.wall_velocity);
  }
  char what[128];
  snprintf(what, sizeof what, "Couette tau=%g nz=%d %s: max profile error / u",
           tau, nz, coll == LBM_TRT ? "trt" : "bgk");
  CHECK(err <= 1e-9, "%s = %.3g", what, err);
  lbm_wall_reset(lb);
  CHECK(lbm_step(lb, 10) == RC_OK, "%s", rc_last_error());
  double top[3], bot[3];
  long steps;
  lbm_wall_momentum(lb, top, bot, &steps);
  const double area = (double)p.nx * p.ny, expect = nu * rate;
  snprintf(what, sizeof what, "tau=%g nz=%d top wall sigma_xz", tau, nz);
  CHECK_REL(-top[0] / (steps * area), expect, 1e-9, what);
  snprintf(what, sizeof what, "tau=%g nz=%d bottom wall sigma_xz", tau, nz);
  CHECK_REL(bot[0] / (steps * area), expect, 1e-9, what);
  double sig[9];
  lbm_fluid_stress(lb, sig);
  snprintf(what, sizeof what, "tau=%g nz=%d fluid sigma_xz", tau, nz);
  CHECK_REL(sig[2], expect, 1e-9, what);
  CHECK_REL(sig[6], expect, 1e-9, what);
  free(ux);
  lbm_free(lb);
}

int main(void) {
  const double taus[] = {0.6, 1.0, 2.0};
  const int nzs[] = {8, 33};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 2; j++) couette(taus[i], nzs[j], LBM_BGK);
  couette(0.8, 16, LBM_TRT);
  RC_TEST_END();
}
