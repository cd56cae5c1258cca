/* The guards' peaks (lbm_peaks_take) are exactly what the step guards
 * compare with their limits: a wall-driven box from a random state runs
 * 400 steps and reports its largest |rho - 1| and |u|; the same run with
 * max_density_dev (max_velocity) set to that peak finishes, and with the
 * next double below it stops with RC_EUNSTABLE.  A take resets: a second
 * take right after the first reports 0.  The peaks are positive and below
 * the defaults' limits (0.05, 0.1). */
#include <math.h>
#include <stdlib.h>

#include "lbm_test_util.h"
#include "rc_test.h"

/* 400 steps with the given limits: the step's status and the peaks. */
static rc_status run(double dmax, double umax, double *drho, double *speed) {
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = 10;
  p.ny = 8;
  p.nz = 12;
  p.tau = 0.7;
  p.walls = 1;
  p.wall_velocity = 0.04;
  p.max_density_dev = dmax;
  p.max_velocity = umax;
  lbm_t *lb;
  if (lbm_create(&p, &lb) != RC_OK) return RC_EINTERNAL;
  lbm_test_random_state(lb, 3, 0.004, 0.02);
  const rc_status st = lbm_step(lb, 400);
  lbm_peaks_take(lb, drho, speed);
  lbm_free(lb);
  return st;
}

int main(void) {
  double d0, s0, d, s;
  CHECK(run(0.05, 0.1, &d0, &s0) == RC_OK, "%s", rc_last_error());
  printf("peaks: |rho - 1| %.6g, |u| %.6g\n", d0, s0);
  CHECK(d0 > 0 && d0 < 0.05 && s0 > 0 && s0 < 0.1, "peaks inside the limits");
  CHECK(run(d0, 0.1, &d, &s) == RC_OK && d == d0, "the density peak as the limit: finishes");
  CHECK(run(nextafter(d0, 0), 0.1, &d, &s) == RC_EUNSTABLE, "just below it: the density check");
  /* the velocity guard compares |u|^2 with the square of its limit */
  CHECK(run(0.05, nextafter(s0, 0) * (1 - 1e-12), &d, &s) == RC_EUNSTABLE,
        "just below the speed peak: the velocity check");
  CHECK(run(0.05, s0 * (1 + 1e-12), &d, &s) == RC_OK, "the speed peak as the limit: finishes");
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = p.ny = p.nz = 6;
  lbm_t *lb;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  lbm_test_random_state(lb, 5, 0.004, 0.02);
  CHECK(lbm_step(lb, 20) == RC_OK, "%s", rc_last_error());
  lbm_peaks_take(lb, &d, &s);
  CHECK(d > 0 && s > 0, "a periodic box has peaks");
  lbm_peaks_take(lb, &d, &s);
  CHECK(d == 0 && s == 0, "a take resets them");
  lbm_free(lb);
  RC_TEST_END();
}
