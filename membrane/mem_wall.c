/* Node-wall repulsion (see mem_wall.h).  Only nodes within r_c of a wall
 * do any work; the loop is a streaming pass over z. */
#include "mem_wall.h"

#include <math.h>
#include <stddef.h>

mem_wall_params_t mem_wall_params_default(void) {
  mem_wall_params_t p = {.z_lo = 0, .z_hi = 0, .cutoff = 1.0, .kappa_wall = 1e-3, .d_min = 1e-3};
  return p;
}

rc_status mem_wall_params_check(const mem_wall_params_t *p) {
  if (!(p->z_hi > p->z_lo))
    return rc_error(RC_EINPUT, "wall repulsion: walls at z = %g and %g; need z_lo < z_hi",
                    p->z_lo, p->z_hi);
  if (!(p->cutoff > 0) || !isfinite(p->cutoff))
    return rc_error(RC_EINPUT, "wall repulsion: cutoff %g; allowed: > 0", p->cutoff);
  if (!(p->kappa_wall >= 0) || !isfinite(p->kappa_wall))
    return rc_error(RC_EINPUT, "wall repulsion: kappa_wall %g; allowed: >= 0", p->kappa_wall);
  if (!(p->d_min > 0) || !(p->d_min < p->cutoff))
    return rc_error(RC_EINPUT, "wall repulsion: d_min %g; allowed: 0 < d_min < cutoff %g",
                    p->d_min, p->cutoff);
  return RC_OK;
}

rc_status mem_wall_compute(const mem_wall_params_t *p, int ncell, const int *off,
                           const double *x, double *f, double *s_wall,
                           mem_wall_stats_t *stats) {
  const double rc = p->cutoff, irc2 = 1.0 / (rc * rc), k = p->kappa_wall;
  mem_wall_stats_t s = {.min_dist = INFINITY, .min_cell = -1, .min_node = -1, .nnear = 0};
  int bad_cell = -1, bad_node = -1;
  double bad_z = 0;
  for (int c = 0; c < ncell; c++) {
    double wzz = 0;
    for (int n = off[c]; n < off[c + 1]; n++) {
      const double z = x[3 * n + 2];
      const double dlo = z - p->z_lo, dhi = p->z_hi - z;
      const double d = dlo < dhi ? dlo : dhi;
      if (!(d < rc)) continue; /* also skips NaN: the lattice guards report those */
      s.nnear++;
      if (d < s.min_dist) {
        s.min_dist = d;
        s.min_cell = c;
        s.min_node = n - off[c];
      }
      if (d < p->d_min) {
        if (bad_cell < 0) {
          bad_cell = c;
          bad_node = n - off[c];
          bad_z = z;
        }
        continue;
      }
      const double mag = k * (1.0 / (d * d) - irc2);
      const double fz = dlo < dhi ? mag : -mag, rz = dlo < dhi ? dlo : -dhi;
      f[3 * n + 2] += fz;
      wzz -= fz * rz;
    }
    if (s_wall) s_wall[9 * c + 8] += wzz;
  }
  if (stats) *stats = s;
  if (bad_cell >= 0)
    return rc_error(RC_EUNSTABLE,
                    "wall repulsion: cell %d, node %d at z = %.6g is within %.3g l.u. of a wall "
                    "(walls at z = %g and %g) or past it",
                    bad_cell, bad_node, bad_z, p->d_min, p->z_lo, p->z_hi);
  return RC_OK;
}
