/* Helpers shared by the lbm tests. */
#ifndef LBM_TEST_UTIL_H
#define LBM_TEST_UTIL_H

#include <math.h>

#include "lbm.h"

/* Steps needed for the slowest diffusive mode of a gap H to decay by
 * `factor` (e.g. 1e-13): ln(1/factor) H^2 / (pi^2 nu). */
static inline long lbm_test_relax_steps(double H, double nu, double factor) {
  long s = (long)(log(1.0 / factor) * H * H / (M_PI * M_PI * nu)) + 1;
  return s + (s & 1);
}

/* x-velocity profile along z, averaged over x and y. */
static inline void lbm_test_profile(const lbm_t *lb, double *ux) {
  const lbm_params_t *p = lbm_params(lb);
  for (int z = 0; z < p->nz; z++) {
    double s = 0;
    for (int y = 0; y < p->ny; y++)
      for (int x = 0; x < p->nx; x++) {
        double rho, u[3];
        lbm_node_moments(lb, x, y, z, &rho, u);
        s += u[0];
      }
    ux[z] = s / (p->nx * p->ny);
  }
}

#endif
