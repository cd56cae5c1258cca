/* Helpers shared by the lbm tests. */
#ifndef LBM_TEST_UTIL_H
#define LBM_TEST_UTIL_H

#include <math.h>
#include <stdlib.h>

#include "lbm.h"

/* An equilibrium state of random density 1 +- drho/2 and velocity
 * components +- du/2 at every node (srand(seed), then rand in node order). */
static inline void lbm_test_random_state(lbm_t *lb, unsigned seed, double drho, double du) {
  const long n = lbm_nodes(lb);
  double *rho = malloc(sizeof(double) * (size_t)n), *u = malloc(sizeof(double) * 3 * (size_t)n);
  srand(seed);
  for (long k = 0; k < n; k++) {
    rho[k] = 1.0 + drho * ((double)rand() / RAND_MAX - 0.5);
    for (int a = 0; a < 3; a++) u[3 * k + a] = du * ((double)rand() / RAND_MAX - 0.5);
  }
  lbm_init(lb, rho, u);
  free(rho);
  free(u);
}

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
