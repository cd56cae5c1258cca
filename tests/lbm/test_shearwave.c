/* A decaying shear wave u_x = A sin(k z) in a periodic box measures the
 * viscosity: A(t) = A exp(-nu k^2 t), nu = (tau - 1/2)/3. */
#include "lbm_test_util.h"
#include "rc_test.h"

static double amplitude(const lbm_t *lb, int nz) {
  double ux[256], s = 0;
  lbm_test_profile(lb, ux);
  for (int z = 0; z < nz; z++) s += ux[z] * sin(2 * M_PI * z / nz);
  return 2 * s / nz;
}

static void wave(double tau, lbm_collision coll) {
  const int nz = 128; /* k^2 dispersion of BGK at tau = 2 is 0.65 % at nz = 64 */
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = 2;
  p.ny = 1;
  p.nz = nz;
  p.tau = tau;
  p.collision = coll;
  p.nthreads = 1;
  lbm_t *lb;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  double u[3 * 2 * 128] = {0};
  for (int z = 0; z < nz; z++)
    for (int x = 0; x < 2; x++) u[3 * (x + 2 * z)] = 0.01 * sin(2 * M_PI * z / nz);
  lbm_init(lb, NULL, u);
  const double nu = (tau - 0.5) / 3.0, k = 2 * M_PI / nz;
  const long t1 = (long)(0.1 / (nu * k * k)), t2 = (long)(1.0 / (nu * k * k));
  CHECK(lbm_step(lb, t1) == RC_OK, "%s", rc_last_error());
  const double a1 = amplitude(lb, nz);
  CHECK(lbm_step(lb, t2 - t1) == RC_OK, "%s", rc_last_error());
  const double a2 = amplitude(lb, nz);
  const double nu_meas = log(a1 / a2) / (k * k * (t2 - t1));
  char what[96];
  snprintf(what, sizeof what, "shear-wave viscosity tau=%g %s", tau,
           coll == LBM_TRT ? "trt" : "bgk");
  printf("%s: nu = %.6f (expected %.6f)\n", what, nu_meas, nu);
  CHECK_REL(nu_meas, nu, 0.005, what);
  lbm_free(lb);
}

int main(void) {
  wave(0.6, LBM_BGK);
  wave(1.0, LBM_BGK);
  wave(2.0, LBM_BGK);
  wave(1.0, LBM_TRT);
  RC_TEST_END();
}
