/* Node-wall repulsion (mem_wall): the force law against its formula at
 * both walls, zero beyond the cutoff, its stresslet W_zz = -F_z r_z
 * (compressive, no shear part), the agreement with a mirror-image node
 * pair of mem_pairs at distance 2d, the guard for a node past a wall
 * (names cell and node, all other forces still applied) and bad input. */
#include <math.h>
#include <string.h>

#include "mem_pairs.h"
#include "mem_wall.h"
#include "rc_test.h"

int main(void) {
  mem_wall_params_t p = mem_wall_params_default();
  p.z_lo = -0.5;
  p.z_hi = 9.5;
  p.kappa_wall = 0.02;
  CHECK(mem_wall_params_check(&p) == RC_OK, "defaults with walls are valid");

  /* two cells: cell 0 near the bottom wall, cell 1 near the top one */
  const int off[3] = {0, 3, 6};
  const double x[18] = {1, 1, -0.2, 2, 2, 0.3, 3, 3, 4.0,   /* d = 0.3, 0.8, far */
                        1, 1, 9.0,  2, 2, 9.4, 3, 3, 8.49}; /* d = 0.5, 0.1, 1.01 */
  double f[18] = {0}, s[18] = {0};
  mem_wall_stats_t ws;
  CHECK(mem_wall_compute(&p, 2, off, x, f, s, &ws) == RC_OK, "%s", rc_last_error());
  const double d[6] = {0.3, 0.8, 5.5, 0.5, 0.1, 1.01}, sign[6] = {1, 1, 1, -1, -1, -1};
  double wzz[2] = {0, 0};
  for (int n = 0; n < 6; n++) {
    const double fz = d[n] < 1 ? sign[n] * p.kappa_wall * (1 / (d[n] * d[n]) - 1) : 0;
    CHECK_ABS(f[3 * n + 2], fz, 1e-13 * (1 + fabs(fz)), "F_z of a node (away from its wall)");
    CHECK(f[3 * n] == 0 && f[3 * n + 1] == 0, "frictionless: node %d has F_x = %g, F_y = %g", n,
          f[3 * n], f[3 * n + 1]);
    wzz[n / 3] -= fz * sign[n] * d[n];
  }
  for (int k = 0; k < 2; k++) {
    CHECK_ABS(s[9 * k + 8], wzz[k], 1e-14, "stresslet W_zz = -F_z r_z");
    CHECK(s[9 * k + 8] < 0, "wall contact is compressive: W_zz = %g", s[9 * k + 8]);
    for (int j = 0; j < 8; j++) CHECK(s[9 * k + j] == 0, "no other component (%d: %g)", j, s[9 * k + j]);
  }
  CHECK(ws.nnear == 4 && ws.min_cell == 1 && ws.min_node == 1, "stats: %ld near, closest %d/%d",
        ws.nnear, ws.min_cell, ws.min_node);
  CHECK_ABS(ws.min_dist, 0.1, 1e-12, "closest approach");

  /* the same law as the node-node repulsion with r = the distance to the wall */
  mem_pairs_params_t pp = mem_pairs_params_default();
  pp.kappa_int = p.kappa_wall;
  pp.box[0] = pp.box[1] = pp.box[2] = 10;
  for (int n = 0; n < 6; n++) {
    if (d[n] >= 1) continue;
    double fm;
    CHECK(mem_pairs_force_magnitude(&pp, d[n], &fm) == RC_OK, "pair law");
    CHECK_ABS(fabs(f[3 * n + 2]), fm, 1e-13 * (1 + fm), "wall law = pair law at the same distance");
  }

  /* guard: a node past the bottom wall is named, the others still pushed */
  double xb[9] = {0, 0, 0.2, 0, 0, -0.7, 0, 0, 0.3}, fb[9] = {0};
  const int offb[2] = {0, 3};
  rc_status st = mem_wall_compute(&p, 1, offb, xb, fb, NULL, NULL);
  CHECK(st == RC_EUNSTABLE, "past the wall: status %d", (int)st);
  CHECK(strstr(rc_last_error(), "cell 0, node 1") != NULL, "message names the node: %s",
        rc_last_error());
  CHECK(fb[2] > 0 && fb[8] > 0 && fb[5] == 0, "other nodes keep their forces");

  /* bad input */
  mem_wall_params_t q = p;
  q.z_hi = q.z_lo;
  CHECK(mem_wall_params_check(&q) == RC_EINPUT, "z_hi <= z_lo refused");
  q = p;
  q.kappa_wall = NAN;
  CHECK(mem_wall_params_check(&q) == RC_EINPUT, "NaN kappa refused");
  CHECK(strstr(rc_last_error(), "kappa_wall") != NULL, "names the key: %s", rc_last_error());
  q = p;
  q.d_min = 2;
  CHECK(mem_wall_params_check(&q) == RC_EINPUT, "d_min >= cutoff refused");
  RC_TEST_END();
}
