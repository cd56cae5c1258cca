/* Moving-wall halfway bounce-back and momentum exchange (eq_wallstress).
 *
 * A population f_i* leaving a wall node towards the wall returns to the
 * same node as f_opp(i) = f_i* + delta_i, delta_i = -6 w_i rho0 c_i.u_w
 * (Ladd).  In the AA layout it sits in f[opp(i)][x] both after an even step
 * (written there by the collision) and after an odd step (the kernel's
 * write for direction i lands in the slot of the bounced read).  So the
 * moving-wall term is added in that slot: before an odd step for what the
 * even step left, after an odd step for what it wrote.  The momentum given
 * to the wall per link and step is c_i (f_i* + f_opp(i)) = c_i (2 f_i* +
 * delta_i), counted in the step that produced f_i*.  rho0 = 1 keeps mass
 * exactly conserved: the terms of the two links x+ and x- of a node cancel. */
#include "lbm_impl.h"

/* Applies `add` (0/1) of the moving-wall term and, if `count`, the momentum
 * exchange, on the wall rows z = 0 (dir = -1) and z = nz - 1 (dir = +1). */
static void wall_pass(lbm_t *lb, int add, int count) {
  const int nx = lb->p.nx, ny = lb->p.ny, nz = lb->p.nz;
  for (int side = 0; side < 2; side++) {
    const int z = side ? nz - 1 : 0, cz = side ? 1 : -1;
    const double *delta = side ? lb->delta_top : lb->delta_bot;
    double *acc = side ? lb->wall_top : lb->wall_bot;
    double px = 0, py = 0, pz = 0;
    for (int i = 1; i < Q; i++) {
      if (CZ[i] != cz) continue;
      double *slot = lb->f[lbm_opp(i)] + lbm_idx(lb, 0, 0, z);
      const double d = delta[i];
      double sum = 0;
      for (long k = 0; k < (long)nx * ny; k++) {
        if (count) sum += 2.0 * slot[k] + d;
        if (add) slot[k] += d;
      }
      px += CX[i] * sum;
      py += CY[i] * sum;
      pz += CZ[i] * sum;
    }
    if (count) {
      acc[0] += px;
      acc[1] += py;
      acc[2] += pz;
    }
  }
}

void lbm_walls_before(lbm_t *lb) {
  if (lb->p.walls && (lb->t & 1)) wall_pass(lb, 1, 0);
}

void lbm_walls_after(lbm_t *lb) {
  /* lb->t is the parity of the step just done (not yet incremented). */
  if (!lb->p.walls) return;
  if (lb->t & 1)
    wall_pass(lb, 1, 1);
  else
    wall_pass(lb, 0, 1);
}
