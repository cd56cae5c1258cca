/* Volume-averaged deviatoric fluid stress from the non-equilibrium
 * populations, with the Guo correction:
 *   sigma'_ab = -(1 - w+/2) sum_i f_i^neq c_ia c_ib
 *               - (1/2)(1 - w+/2)(F_a u_b + u_a F_b),
 * where f^neq = f - f^eq(rho, u) and u is the Guo velocity.  Only the even
 * moments enter, so for TRT the symmetric rate w+ = 1/tau applies. */
#include "lbm_impl.h"
#include "lbm_mpi.h"

void lbm_fluid_stress(const lbm_t *lb, double sigma[9]) {
  if (lb->dist) {
    lbm_mpi_fluid_stress(lb, sigma);
    return;
  }
  const double pref = 1.0 - 0.5 * lb->omega_p;
  double s[9] = {0};
  for (int z = 0; z < lb->p.nz; z++)
    for (int y = 0; y < lb->p.ny; y++)
      for (int x = 0; x < lb->p.nx; x++) {
        double f[Q], F[3];
        const long k = lbm_idx(lb, x, y, z);
        lbm_node_populations(lb, x, y, z, f);
        for (int a = 0; a < 3; a++)
          F[a] = lb->p.force[a] + (lb->force[a] ? lb->force[a][k] : 0.0);
        lbm_node_stress_sub(f, F, pref, s);
      }
  for (int a = 0; a < 9; a++) sigma[a] = s[a] / (double)lb->n;
  /* deviatoric part */
  const double tr = (sigma[0] + sigma[4] + sigma[8]) / 3.0;
  sigma[0] -= tr;
  sigma[4] -= tr;
  sigma[8] -= tr;
}
