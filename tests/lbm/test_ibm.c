/* Immersed-boundary stencils: unit sum and zero first moment of each 1D
 * kernel; spreading conserves the total force (and its moment) exactly,
 * also across the periodic wrap; interpolation reproduces a linear
 * velocity field exactly. */
#include <stdlib.h>

#include "lbm_ibm.h"
#include "rc_test.h"

static double urand(void) { return (double)rand() / RAND_MAX; }

int main(void) {
  const lbm_stencil st[3] = {LBM_STENCIL_2, LBM_STENCIL_3, LBM_STENCIL_4};
  srand(3);
  for (int s = 0; s < 3; s++) {
    for (int t = 0; t < 50; t++) {
      const double c = 10 * urand() - 5;
      double w0 = 0, w1 = 0;
      for (int j = -10; j <= 10; j++) {
        const double w = lbm_ibm_kernel(st[s], c - j);
        w0 += w;
        w1 += w * (c - j);
      }
      CHECK(fabs(w0 - 1) < 1e-14 && fabs(w1) < 1e-14,
            "stencil %d at %g: sum %.17g, first moment %.3g", (int)st[s], c, w0, w1);
    }
  }

  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = 12;
  p.ny = 10;
  p.nz = 14;
  p.walls = 1;
  p.force_field = 1;
  lbm_t *lb;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  const long n = 200, nodes = lbm_nodes(lb);
  double *x = malloc(sizeof(double) * 3 * n), *f = malloc(sizeof(double) * 3 * n),
         *u = malloc(sizeof(double) * 3 * n);
  for (int s = 0; s < 3; s++) {
    lbm_ibm_clear(lb);
    double ftot[3] = {0, 0, 0};
    for (long m = 0; m < n; m++) {
      /* unwrapped positions, some beyond the periodic ends, inside the walls */
      x[3 * m] = 30 * urand() - 9;
      x[3 * m + 1] = 30 * urand() - 9;
      x[3 * m + 2] = 0.2 + (p.nz - 1.4) * urand();
      for (int a = 0; a < 3; a++) {
        f[3 * m + a] = urand() - 0.5;
        ftot[a] += f[3 * m + a];
      }
    }
    CHECK(lbm_ibm_spread(lb, st[s], x, f, n) == RC_OK, "%s", rc_last_error());
    for (int a = 0; a < 3; a++) {
      const double *field = lbm_force_field(lb, a);
      double sum = 0;
      for (long k = 0; k < nodes; k++) sum += field[k];
      CHECK(fabs(sum - ftot[a]) <= 1e-13 * n, "stencil %d: spread force %d: %.15g vs %.15g",
            (int)st[s], a, sum, ftot[a]);
    }
  }
  /* linear field u = a + B x in the interior, x-velocity varying along z */
  lbm_free(lb);
  p.walls = 0;
  p.nx = p.ny = p.nz = 16;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  double *uf = malloc(sizeof(double) * 3 * (size_t)lbm_nodes(lb));
  const double a0[3] = {0.01, -0.004, 0.002};
  const double B[3][3] = {{1e-3, 2e-4, -5e-4}, {-3e-4, 4e-4, 1e-4}, {2e-4, -1e-4, 3e-4}};
  for (int z = 0; z < 16; z++)
    for (int y = 0; y < 16; y++)
      for (int xx = 0; xx < 16; xx++) {
        const double r[3] = {xx, y, z};
        const long k = xx + 16 * (y + 16 * z);
        for (int a = 0; a < 3; a++)
          uf[3 * k + a] = a0[a] + B[a][0] * r[0] + B[a][1] * r[1] + B[a][2] * r[2];
      }
  lbm_init(lb, NULL, uf);
  for (int s = 0; s < 3; s++) {
    for (long m = 0; m < n; m++)
      for (int a = 0; a < 3; a++) x[3 * m + a] = 3 + 9 * urand(); /* away from the wrap */
    CHECK(lbm_ibm_interpolate(lb, st[s], x, u, n) == RC_OK, "%s", rc_last_error());
    double err = 0;
    for (long m = 0; m < n; m++)
      for (int a = 0; a < 3; a++) {
        const double e = a0[a] + B[a][0] * x[3 * m] + B[a][1] * x[3 * m + 1] + B[a][2] * x[3 * m + 2];
        err = fmax(err, fabs(u[3 * m + a] - e));
      }
    CHECK(err < 1e-14, "stencil %d: linear-field interpolation error %.3g", (int)st[s], err);
  }
  /* many points take the velocity-field path: same values as the gather,
   * at both time parities and next to moving walls */
  lbm_free(lb);
  p.walls = 1;
  p.wall_velocity = 0.02;
  p.nx = 8;
  p.ny = 6;
  p.nz = 10;
  p.force[0] = 1e-5;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  for (int parity = 0; parity < 2; parity++) {
    lbm_step(lb, 7 + parity);
    const long many = 400;
    double *xm = malloc(sizeof(double) * 3 * many), *um = malloc(sizeof(double) * 3 * many);
    for (long m = 0; m < many; m++) {
      xm[3 * m] = 8 * urand();
      xm[3 * m + 1] = 6 * urand();
      xm[3 * m + 2] = 0.1 + 8.8 * urand();
    }
    CHECK(lbm_ibm_interpolate(lb, LBM_STENCIL_2, xm, um, many) == RC_OK, "%s", rc_last_error());
    double err = 0;
    for (long m = 0; m < 5; m++) { /* one at a time: the gather path */
      double u1[3];
      lbm_ibm_interpolate(lb, LBM_STENCIL_2, xm + 3 * m, u1, 1);
      for (int a = 0; a < 3; a++) err = fmax(err, fabs(u1[a] - um[3 * m + a]));
    }
    CHECK(err < 1e-15, "velocity field vs gather (t = %ld): %.3g", lbm_time(lb), err);
    free(xm);
    free(um);
  }
  /* Many points: spreading through a plan equals point-by-point spreading
   * to round-off (walls, periodic z), and clearing through the plan leaves
   * a zero field. */
  lbm_free(lb);
  const int nzs[3] = {20, 16, 12};
  const int walls[3] = {1, 0, 0};
  for (int c = 0; c < 3; c++) {
    lbm_params_default(&p);
    p.nx = 16;
    p.ny = 12;
    p.nz = nzs[c];
    p.walls = walls[c];
    p.force_field = 1;
    CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
    const long big = 25000, nn = lbm_nodes(lb);
    double *xb = malloc(sizeof(double) * 3 * big), *fb = malloc(sizeof(double) * 3 * big);
    double *ref[3];
    for (long m = 0; m < big; m++) {
      xb[3 * m] = 40 * urand() - 12;
      xb[3 * m + 1] = 40 * urand() - 12;
      xb[3 * m + 2] = walls[c] ? 0.3 + (p.nz - 1.6) * urand() : 3 * p.nz * urand() - p.nz;
      for (int a = 0; a < 3; a++) fb[3 * m + a] = urand() - 0.5;
    }
    lbm_ibm_clear(lb);
    for (long m = 0; m < big; m++) lbm_ibm_spread(lb, LBM_STENCIL_2, xb + 3 * m, fb + 3 * m, 1);
    for (int a = 0; a < 3; a++) {
      ref[a] = malloc(sizeof(double) * (size_t)nn);
      for (long k = 0; k < nn; k++) ref[a][k] = lbm_force_field(lb, a)[k];
    }
    lbm_ibm_plan_t *plan;
    CHECK(lbm_ibm_plan_create(LBM_STENCIL_2, &plan) == RC_OK, "plan");
    lbm_ibm_clear(lb);
    CHECK(lbm_ibm_plan_update(plan, lb, xb, big) == RC_OK, "%s", rc_last_error());
    CHECK(lbm_ibm_spread_plan(lb, plan, fb) == RC_OK, "%s", rc_last_error());
    double err = 0, scale = 0;
    for (int a = 0; a < 3; a++)
      for (long k = 0; k < nn; k++) {
        err = fmax(err, fabs(lbm_force_field(lb, a)[k] - ref[a][k]));
        scale = fmax(scale, fabs(ref[a][k]));
      }
    CHECK(err <= 1e-13 * scale, "slab spreading (nz %d, walls %d): max diff %.3g of %.3g", p.nz,
          walls[c], err, scale);
    CHECK(lbm_ibm_clear_plan(lb, plan) == RC_OK, "clear");
    double left = 0;
    for (int a = 0; a < 3; a++)
      for (long k = 0; k < nn; k++) left = fmax(left, fabs(lbm_force_field(lb, a)[k]));
    CHECK(left == 0, "sparse clear leaves %.3g", left);
    lbm_ibm_plan_free(plan);
    for (int a = 0; a < 3; a++) free(ref[a]);
    free(xb);
    free(fb);
    lbm_free(lb);
  }
  lbm_params_default(&p);
  p.nx = 8;
  p.ny = 6;
  p.nz = 10;
  p.walls = 1;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  double bad[3] = {1, 2, NAN};
  CHECK(lbm_ibm_interpolate(lb, LBM_STENCIL_2, bad, u, 1) == RC_EUNSTABLE, "NaN position");
  free(uf);
  free(x);
  free(f);
  free(u);
  lbm_free(lb);
  RC_TEST_END();
}
