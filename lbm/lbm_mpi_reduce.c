/* Sums over the decomposed lattice, exact and so independent of the rank
 * count: every term is converted to fixed point where it is computed and
 * the integers are added across ranks (rc_fixsum.h).  The terms are the
 * serial lattice's; the serial lattice adds them in doubles, so the two
 * builds agree to rounding, and all rank counts agree to the bit. */
#include <math.h>
#include <stdlib.h>

#include "lbm_mpi.h"

double lbm_mpi_mass(const lbm_t *lb) {
  const lbm_dist_t *d = lb->dist;
  rc_fixsum_t m;
  rc_fixsum_zero(&m);
  for (int z = 0; z < d->n[2]; z++)
    for (int y = 0; y < d->n[1]; y++)
      for (int x = 0; x < d->n[0]; x++) {
        double f[Q];
        lbm_mpi_node_populations(lb, x, y, z, f);
        for (int i = 0; i < Q; i++) rc_fixsum_add(&m, f[i]);
      }
  if (rc_par_sum_fix(&m, 1) != RC_OK) return NAN;
  return rc_fixsum_value(&m);
}

void lbm_mpi_momentum(const lbm_t *lb, double p[3]) {
  const lbm_dist_t *d = lb->dist;
  rc_fixsum_t s[3];
  for (int a = 0; a < 3; a++) rc_fixsum_zero(&s[a]);
  for (int z = 0; z < d->n[2]; z++)
    for (int y = 0; y < d->n[1]; y++)
      for (int x = 0; x < d->n[0]; x++) {
        double f[Q];
        lbm_mpi_node_populations(lb, x, y, z, f);
        for (int i = 0; i < Q; i++) {
          if (CX[i]) rc_fixsum_add(&s[0], CX[i] * f[i]);
          if (CY[i]) rc_fixsum_add(&s[1], CY[i] * f[i]);
          if (CZ[i]) rc_fixsum_add(&s[2], CZ[i] * f[i]);
        }
      }
  const int ok = rc_par_sum_fix(s, 3) == RC_OK;
  for (int a = 0; a < 3; a++) p[a] = ok ? rc_fixsum_value(&s[a]) : NAN;
}

/* lbm_stress.c's per-node terms, each node's nine sums added exactly. */
void lbm_mpi_fluid_stress(const lbm_t *lb, double sigma[9]) {
  const lbm_dist_t *d = lb->dist;
  const double pref = 1.0 - 0.5 * lb->omega_p;
  rc_fixsum_t acc[9];
  for (int a = 0; a < 9; a++) rc_fixsum_zero(&acc[a]);
  for (int z = 0; z < d->n[2]; z++)
    for (int y = 0; y < d->n[1]; y++)
      for (int x = 0; x < d->n[0]; x++) {
        double f[Q], F[3], s[9] = {0};
        lbm_mpi_node_populations(lb, x, y, z, f);
        lbm_mpi_site_force(lb, lbm_mpi_idx(d, x, y, z), F);
        lbm_node_stress_sub(f, F, pref, s);
        for (int a = 0; a < 9; a++) rc_fixsum_add(&acc[a], s[a]);
      }
  const int ok = rc_par_sum_fix(acc, 9) == RC_OK;
  for (int a = 0; a < 9; a++) sigma[a] = ok ? rc_fixsum_value(&acc[a]) / (double)lb->n : NAN;
  const double tr = (sigma[0] + sigma[4] + sigma[8]) / 3.0;
  sigma[0] -= tr;
  sigma[4] -= tr;
  sigma[8] -= tr;
}

rc_status lbm_mpi_profile_ux(const lbm_t *lb, double *prof) {
  const lbm_dist_t *d = lb->dist;
  const int nz = lb->p.nz;
  rc_fixsum_t *s = calloc((size_t)nz, sizeof *s);
  if (!s) return rc_par_agree(rc_error(RC_ENOMEM, "profile: out of memory"));
  RC_TRY(rc_par_agree(RC_OK));
  for (int z = 0; z < d->n[2]; z++)
    for (int y = 0; y < d->n[1]; y++)
      for (int x = 0; x < d->n[0]; x++) {
        double f[Q], F[3], rho, u[3];
        lbm_mpi_node_populations(lb, x, y, z, f);
        lbm_mpi_site_force(lb, lbm_mpi_idx(d, x, y, z), F);
        lbm_moments_of(f, F, &rho, u);
        rc_fixsum_add(&s[d->lo[2] + z], u[0]);
      }
  rc_status st = rc_par_sum_fix(s, nz);
  for (int z = 0; z < nz; z++) prof[z] = rc_fixsum_value(&s[z]) / ((double)lb->p.nx * lb->p.ny);
  free(s);
  return st;
}

void lbm_mpi_wall_momentum(const lbm_t *lb, double top[3], double bottom[3]) {
  rc_fixsum_t w[6];
  for (int a = 0; a < 3; a++) {
    w[a] = lb->dist->wall[0][a];
    w[3 + a] = lb->dist->wall[1][a];
  }
  const int ok = rc_par_sum_fix(w, 6) == RC_OK;
  for (int a = 0; a < 3; a++) {
    bottom[a] = ok ? rc_fixsum_value(&w[a]) : NAN;
    top[a] = ok ? rc_fixsum_value(&w[3 + a]) : NAN;
  }
}

void lbm_mpi_wall_reset(lbm_t *lb) {
  for (int s = 0; s < 2; s++)
    for (int a = 0; a < 3; a++) rc_fixsum_zero(&lb->dist->wall[s][a]);
}
