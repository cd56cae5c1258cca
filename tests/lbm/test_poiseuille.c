/* Body-force driven Poiseuille flow between walls at rest.
 * Exact profile u(z) = F/(2 eta) (z + 1/2)(nz - 1/2 - z).  BGK with halfway
 * bounce-back has an O(h^2) slip error; TRT with Lambda = 3/16 puts the
 * wall exactly half way and reproduces the parabola to round-off. */
#include <stdlib.h>

#include "lbm_test_util.h"
#include "rc_test.h"

static double l2_error(int nz, double tau, lbm_collision coll, double magic) {
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = 4;
  p.ny = 1;
  p.nz = nz;
  p.tau = tau;
  p.collision = coll;
  p.magic = magic;
  p.walls = 1;
  p.nthreads = 1;
  const double nu = (tau - 0.5) / 3.0;
  p.force[0] = 0.01 * 8 * nu / ((double)nz * nz); /* u_max = 0.01 */
  lbm_t *lb;
  if (lbm_create(&p, &lb) != RC_OK) return NAN;
  if (lbm_step(lb, lbm_test_relax_steps(nz, nu, 1e-15)) != RC_OK) {
    lbm_free(lb);
    return NAN;
  }
  double *ux = malloc(sizeof(double) * (size_t)nz), num = 0, den = 0;
  lbm_test_profile(lb, ux);
  for (int z = 0; z < nz; z++) {
    const double exact = p.force[0] / (2 * nu) * (z + 0.5) * (nz - 0.5 - z);
    num += (ux[z] - exact) * (ux[z] - exact);
    den += exact * exact;
  }
  free(ux);
  lbm_free(lb);
  return sqrt(num / den);
}

int main(void) {
  const int nzs[] = {8, 16, 32, 64};
  double e[4];
  for (int i = 0; i < 4; i++) {
    e[i] = l2_error(nzs[i], 1.0, LBM_BGK, 0);
    printf("bgk tau=1 nz=%d L2 error %.4e\n", nzs[i], e[i]);
  }
  CHECK(e[2] <= 1e-3, "L2 error at nz=32, tau=1: %.3g > 1e-3", e[2]);
  /* least-squares slope of log e against log nz */
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < 4; i++) {
    const double lx = log(nzs[i]), ly = log(e[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double order = -(4 * sxy - sx * sy) / (4 * sxx - sx * sx);
  printf("observed order %.3f\n", order);
  CHECK(order >= 1.8 && order <= 2.2, "observed order %.3f not in [1.8, 2.2]",
        order);
  for (int i = 0; i < 3; i++) {
    const double et = l2_error(nzs[i], 1.0, LBM_TRT, 3.0 / 16.0);
    printf("trt magic 3/16 nz=%d L2 error %.3e\n", nzs[i], et);
    CHECK(et <= 1e-10, "TRT 3/16 nz=%d: L2 error %.3g > 1e-10", nzs[i], et);
  }
  /* BGK at tau = 1/2 + sqrt(3/16) is the same exact case */
  const double eb = l2_error(16, 0.5 + sqrt(3.0 / 16.0), LBM_BGK, 0);
  CHECK(eb <= 1e-10, "BGK at tau = 1/2 + sqrt(3/16): L2 error %.3g", eb);
  RC_TEST_END();
}
