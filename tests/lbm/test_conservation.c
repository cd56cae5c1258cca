/* Mass is conserved exactly (to round-off) with moving walls and a body
 * force; with periodic boundaries the total momentum grows by exactly the
 * applied body force per node and step (Guo forcing). */
#include <stdlib.h>
#include <string.h>

#include "lbm_test_util.h"
#include "rc_test.h"

int main(void) {
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = 12;
  p.ny = 10;
  p.nz = 9;
  p.tau = 0.8;
  p.walls = 1;
  p.wall_velocity = 0.03;
  p.force[0] = 1e-6;
  p.force[1] = -2e-7;
  lbm_t *lb;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  lbm_test_random_state(lb, 7, 0.001, 0.01);
  const double m0 = lbm_mass(lb);
  CHECK(lbm_step(lb, 10000) == RC_OK, "%s", rc_last_error());
  CHECK_REL(lbm_mass(lb), m0, 1e-12, "mass after 1e4 steps with walls");
  lbm_free(lb);

  p.walls = 0;
  p.wall_velocity = 0;
  p.collision = LBM_TRT;
  p.force[2] = 3e-7;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  lbm_test_random_state(lb, 11, 0.001, 0.01);
  double p0[3], p1[3];
  lbm_momentum(lb, p0);
  const double m1 = lbm_mass(lb);
  const long steps = 10000;
  CHECK(lbm_step(lb, steps) == RC_OK, "%s", rc_last_error());
  lbm_momentum(lb, p1);
  const long n = lbm_nodes(lb);
  const char *names[3] = {"momentum gain x", "momentum gain y", "momentum gain z"};
  for (int a = 0; a < 3; a++)
    CHECK_REL(p1[a] - p0[a], (double)steps * n * p.force[a], 1e-10, names[a]);
  CHECK_REL(lbm_mass(lb), m1, 1e-12, "mass after 1e4 periodic steps");
  lbm_free(lb);

  /* the guards: a wall faster than the limit stops with the velocity check */
  lbm_params_default(&p);
  p.nx = p.ny = 4;
  p.nz = 8;
  p.walls = 1;
  p.wall_velocity = 0.3;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  rc_status st = lbm_step(lb, 100);
  CHECK(st == RC_EUNSTABLE, "a 0.3 wall speed must trip the velocity guard");
  CHECK(strstr(rc_last_error(), "velocity check tripped") != NULL, "%s", rc_last_error());
  lbm_free(lb);
  RC_TEST_END();
}
