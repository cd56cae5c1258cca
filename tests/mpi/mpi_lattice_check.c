/* Run under mpirun on 1-4 ranks (ctest label mpi): the lattice cut over
 * the ranks against the serial lattice on the same non-uniform state,
 * for every process grid the rank count allows.  Populations after each
 * chunk of steps (odd and even parity, walls, TRT, body force, uneven
 * cuts) must be bitwise the serial ones; the exact sums must match the
 * serial double sums to rounding; a tripped guard must stop both at the
 * same step with the same line.  With immersed-boundary points (2-, 3-
 * and 4-point stencils, few points and many, some on integer coordinates,
 * across the periodic wraps and next to the walls): the populations after
 * spreading and stepping, and the interpolated velocities every rank gets,
 * must be bitwise the serial ones (mpi.md test U4). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lbm.h"
#include "lbm_ibm.h"
#include "rc_par.h"

static int fails = 0;

static void check(int ok, const char *what, const int dims[3]) {
  int bad = !ok;
  rc_par_max_int(&bad, 1);
  if (bad) {
    fails++;
    if (rc_par_is_root())
      printf("FAIL %s (grid %d x %d x %d)\n", what, dims[0], dims[1], dims[2]);
  }
}

static void state(const lbm_params_t *p, double *rho, double *u) {
  const double tp = 2 * M_PI;
  for (int z = 0; z < p->nz; z++)
    for (int y = 0; y < p->ny; y++)
      for (int x = 0; x < p->nx; x++) {
        const long k = x + (long)p->nx * (y + (long)p->ny * z);
        rho[k] = 1 + 0.002 * cos(tp * (x + 2 * y) / p->nx) * sin(tp * z / p->nz);
        u[3 * k] = 0.02 * sin(tp * y / p->ny) * cos(tp * (z + 0.5) / p->nz) + 0.001 * x / p->nx;
        u[3 * k + 1] = 0.015 * cos(tp * x / p->nx) * sin(tp * z / p->nz);
        u[3 * k + 2] = 0.01 * sin(tp * x / p->nx) * sin(tp * y / p->ny) * sin(M_PI * (z + 0.5) / p->nz);
      }
}

static int close_rel(double a, double b, double tol) {
  return fabs(a - b) <= tol * (fabs(a) + fabs(b) + 1e-300) || a == b;
}

static void one(const lbm_params_t *base, const int dims[3], const char *name, int trips) {
  lbm_params_t ps = *base, pd = *base;
  pd.distributed = 1;
  for (int a = 0; a < 3; a++) pd.dims[a] = dims[a];
  lbm_t *s = NULL, *d = NULL;
  const long n = (long)ps.nx * ps.ny * ps.nz;
  double *rho = malloc(sizeof(double) * n), *u = malloc(sizeof(double) * 3 * n);
  double *bs = malloc(sizeof(double) * 19 * n), *bd = malloc(sizeof(double) * 19 * n);
  char what[2400];
  int tripped = 0;
  state(&ps, rho, u);
  rc_status st = lbm_create(&ps, &s);
  rc_status sd = lbm_create(&pd, &d);
  snprintf(what, sizeof what, "%s: create (%s)", name, rc_last_error());
  check(st == RC_OK && sd == RC_OK, what, dims);
  if (st != RC_OK || sd != RC_OK) goto out;
  lbm_init(s, rho, u);
  lbm_init(d, rho, u);
  static const int chunks[] = {1, 1, 2, 3, 7, 16};
  for (int c = 0; c < 6; c++) {
    lbm_wall_reset(s);
    lbm_wall_reset(d);
    rc_status a = lbm_step(s, chunks[c]);
    char ms[1024];
    snprintf(ms, sizeof ms, "%s", rc_last_error());
    rc_status b = lbm_step(d, chunks[c]);
    snprintf(what, sizeof what, "%s: step status after chunk %d (%d vs %d)", name, c, a, b);
    check(a == b, what, dims);
    if (a != RC_OK || b != RC_OK) {
      snprintf(what, sizeof what, "%s: guard message '%s' vs '%s'", name, ms, rc_last_error());
      check(!strcmp(ms, rc_last_error()), what, dims);
      snprintf(what, sizeof what, "%s: guard step %ld vs %ld", name, lbm_time(s), lbm_time(d));
      check(lbm_time(s) == lbm_time(d), what, dims);
      snprintf(what, sizeof what, "%s: tripped %s", name, trips ? "as it must" : "unexpectedly");
      check(trips && a == RC_EUNSTABLE, what, dims);
      tripped = 1;
      goto out;
    }
    lbm_state_get(s, bs);
    lbm_state_get(d, bd);
    snprintf(what, sizeof what, "%s: populations at step %ld", name, lbm_time(d));
    check(!rc_par_is_root() || !memcmp(bs, bd, sizeof(double) * 19 * n), what, dims);
    const double ms0 = lbm_mass(s), md0 = lbm_mass(d);
    snprintf(what, sizeof what, "%s: mass %.17g vs %.17g at step %ld", name, ms0, md0, lbm_time(d));
    check(close_rel(ms0, md0, 1e-13), what, dims);
    double p1[3], p2[3], t1[3], b1[3], t2[3], b2[3], sg1[9], sg2[9];
    long n1, n2;
    lbm_momentum(s, p1);
    lbm_momentum(d, p2);
    lbm_wall_momentum(s, t1, b1, &n1);
    lbm_wall_momentum(d, t2, b2, &n2);
    lbm_fluid_stress(s, sg1);
    lbm_fluid_stress(d, sg2);
    double ep = 0, ew = 0, es = 0;
    for (int k = 0; k < 3; k++) {
      ep = fmax(ep, fabs(p1[k] - p2[k]));
      ew = fmax(ew, fmax(fabs(t1[k] - t2[k]), fabs(b1[k] - b2[k])));
    }
    for (int k = 0; k < 9; k++) es = fmax(es, fabs(sg1[k] - sg2[k]));
    /* the serial sums round at every term; the exact ones once */
    int ok = n1 == n2 && ep < 1e-11 && ew < 1e-12 && es < 1e-15;
    snprintf(what, sizeof what, "%s: momentum %.3g, wall momentum %.3g, stress %.3g apart at "
             "step %ld", name, ep, ew, es, lbm_time(d));
    check(ok, what, dims);
    double *f1 = malloc(sizeof(double) * ps.nz), *f2 = malloc(sizeof(double) * ps.nz);
    lbm_profile_ux(s, f1);
    lbm_profile_ux(d, f2);
    ok = 1;
    for (int z = 0; z < ps.nz; z++) ok = ok && fabs(f1[z] - f2[z]) < 1e-15;
    free(f1);
    free(f2);
    snprintf(what, sizeof what, "%s: profile at step %ld", name, lbm_time(d));
    check(ok, what, dims);
  }
  /* a restart on this grid from the serial state continues bitwise */
  lbm_state_get(s, bs);
  rc_par_bcast(bs, sizeof(double) * 19 * n, 0);
  lbm_state_set(d, bs, lbm_time(s));
  lbm_step(s, 5);
  lbm_step(d, 5);
  lbm_state_get(s, bs);
  lbm_state_get(d, bd);
  snprintf(what, sizeof what, "%s: populations after a restart at odd step", name);
  check(!rc_par_is_root() || !memcmp(bs, bd, sizeof(double) * 19 * n), what, dims);
out:
  if (s && d && trips && !tripped) check(0, "guard case did not trip", dims);
  lbm_free(s);
  lbm_free(d);
  free(rho);
  free(u);
  free(bs);
  free(bd);
}

/* Points spread over the box (a golden-ratio sequence), every 7th on an
 * integer coordinate, z within the walls' half cells. */
static void points(const lbm_params_t *p, long n, double *x, double *f) {
  for (long k = 0; k < n; k++) {
    const double g = 0.6180339887498949 * (double)(k + 1);
    x[3 * k] = p->nx * (g - floor(g)) - 0.5;
    x[3 * k + 1] = p->ny * (3 * g - floor(3 * g));
    x[3 * k + 2] = (p->nz - 0.02) * (7 * g - floor(7 * g)) - 0.49;
    if (k % 7 == 0) x[3 * k] = floor(x[3 * k]);
    f[3 * k] = 1e-4 * sin(1.3 * (double)k);
    f[3 * k + 1] = 1e-4 * cos(0.7 * (double)k);
    f[3 * k + 2] = -5e-5 * sin(0.3 * (double)k);
  }
}

/* Groups of 4 points (cells) clustered within 0.6 l.u. of centres spread
 * like points(): small enough that many groups are out of a rank's reach. */
static void clusters(const lbm_params_t *p, long n, double *x, double *f) {
  points(p, n / 4, x, f);
  for (long g = n / 4 - 1; g >= 0; g--)
    for (int j = 3; j >= 0; j--) {
      const long k = 4 * g + j;
      for (int a = 0; a < 3; a++) {
        x[3 * k + a] = x[3 * g + a] + 0.6 * sin(1.7 * (double)(k + 3 * a));
        f[3 * k + a] = f[3 * g + a] * (1 + 0.1 * j);
      }
    }
  for (long k = 0; k < n; k++) /* within the walls' half cells */
    x[3 * k + 2] = fmin(fmax(x[3 * k + 2], -0.49), p->nz - 0.51);
}

/* npts points, one after the other as groups of 4 if `grouped` (the
 * distributed plan then leaves out the groups out of each rank's reach) */
static void ibm(const lbm_params_t *base, const int dims[3], lbm_stencil sten, long npts,
                int grouped) {
  lbm_params_t ps = *base, pd = *base;
  ps.force_field = pd.force_field = 1;
  pd.distributed = 1;
  for (int a = 0; a < 3; a++) pd.dims[a] = dims[a];
  const long n = (long)ps.nx * ps.ny * ps.nz;
  lbm_t *s = NULL, *d = NULL;
  lbm_ibm_plan_t *qs = NULL, *qd = NULL;
  double *x = malloc(sizeof(double) * 3 * npts), *f = malloc(sizeof(double) * 3 * npts);
  double *us = malloc(sizeof(double) * 3 * npts), *ud = malloc(sizeof(double) * 3 * npts);
  double *rho = malloc(sizeof(double) * n), *u = malloc(sizeof(double) * 3 * n);
  double *bs = malloc(sizeof(double) * 19 * n), *bd = malloc(sizeof(double) * 19 * n);
  char what[512];
  state(&ps, rho, u);
  int *goff = malloc(sizeof(int) * (size_t)(npts / 4 + 1));
  for (long g = 0; g <= npts / 4; g++) goff[g] = (int)(4 * g);
  if (grouped) clusters(&ps, npts, x, f);
  else points(&ps, npts, x, f);
  long skipped = 0;
  rc_status st = lbm_create(&ps, &s);
  if (st == RC_OK) st = lbm_create(&pd, &d);
  if (st == RC_OK) st = lbm_ibm_plan_create(sten, &qs);
  if (st == RC_OK) st = lbm_ibm_plan_create(sten, &qd);
  if (st == RC_OK) st = lbm_ibm_prepare(d, sten);
  if (st == RC_OK && grouped) {
    lbm_ibm_plan_groups(qs, (int)(npts / 4), goff); /* the serial lattice ignores them */
    lbm_ibm_plan_groups(qd, (int)(npts / 4), goff);
  }
  snprintf(what, sizeof what, "ibm %d points, stencil %d: create (%s)", (int)npts, (int)sten,
           rc_last_error());
  check(st == RC_OK, what, dims);
  if (st == RC_OK) {
    lbm_init(s, rho, u);
    lbm_init(d, rho, u);
  }
  for (int step = 0; step < 5 && st == RC_OK; step++) {
    /* the last spread's sites cleared, then the new stencils (lbm_cells_step) */
    rc_status a = step ? lbm_ibm_clear_plan(s, qs) : lbm_ibm_clear(s);
    rc_status b = step ? lbm_ibm_clear_plan(d, qd) : lbm_ibm_clear(d);
    if (a == RC_OK) a = lbm_ibm_plan_update(qs, s, x, npts);
    if (b == RC_OK) b = lbm_ibm_plan_update(qd, d, x, npts);
    skipped += lbm_ibm_plan_skipped(qd, NULL);
    check(lbm_ibm_plan_skipped(qs, NULL) == 0, "the serial lattice leaves no group out", dims);
    if (a == RC_OK) a = lbm_ibm_spread_plan(s, qs, f);
    if (b == RC_OK) b = lbm_ibm_spread_plan(d, qd, f);
    if (a == RC_OK) a = lbm_step(s, 1);
    if (b == RC_OK) b = lbm_step(d, 1);
    if (a == RC_OK) a = lbm_ibm_interpolate_plan(s, qs, us);
    if (b == RC_OK) b = lbm_ibm_interpolate_plan(d, qd, ud);
    snprintf(what, sizeof what, "ibm %d points, stencil %d, step %d: status %d vs %d (%s)",
             (int)npts, (int)sten, step, a, b, rc_last_error());
    check(a == RC_OK && b == RC_OK, what, dims);
    if (a != RC_OK || b != RC_OK) break;
    lbm_state_get(s, bs);
    lbm_state_get(d, bd);
    snprintf(what, sizeof what, "ibm %d points, stencil %d: populations at step %ld", (int)npts,
             (int)sten, lbm_time(d));
    check(!rc_par_is_root() || !memcmp(bs, bd, sizeof(double) * 19 * n), what, dims);
    snprintf(what, sizeof what, "ibm %d points, stencil %d: velocities at step %ld on every rank",
             (int)npts, (int)sten, lbm_time(d));
    check(!memcmp(us, ud, sizeof(double) * 3 * npts), what, dims);
    for (long k = 0; k < 3 * npts; k++) x[k] += 200 * us[k]; /* move them across sites */
  }
  /* the groups' reach is tested: with 150 groups a cut grid leaves some
   * out somewhere (with 10, a 5-site cut may reach them all) */
  if (grouped && st == RC_OK && npts >= 600) {
    int cut = 0;
    for (int a = 0; a < 3; a++) cut |= dims[a] > 1;
    long any = skipped;
    rc_par_min_long(&any, 1); /* the fewest any rank left out */
    long most = -skipped;
    rc_par_min_long(&most, 1);
    snprintf(what, sizeof what, "ibm %d grouped points, stencil %d: groups left out per rank "
             "%ld .. %ld over 5 steps (some expected on a cut grid)", (int)npts, (int)sten, any,
             -most);
    check(cut ? -most > 0 : skipped == 0, what, dims);
  }
  free(goff);
  lbm_ibm_plan_free(qs);
  lbm_ibm_plan_free(qd);
  lbm_free(s);
  lbm_free(d);
  free(x);
  free(f);
  free(us);
  free(ud);
  free(rho);
  free(u);
  free(bs);
  free(bd);
}

int main(int argc, char **argv) {
  if (rc_par_init(&argc, &argv) != RC_OK) return 1;
  const int P = rc_par_size();
  typedef struct {
    const char *name;
    int nx, ny, nz, walls, trt;
    double uw, fx, umax;
    int trips;
  } case_t;
  static const case_t cases[] = {
      {"walls, shear, BGK", 14, 10, 12, 1, 0, 0.03, 0, 0.1, 0},
      {"periodic, TRT, body force", 11, 9, 10, 0, 1, 0, 2e-5, 0.1, 0},
      {"walls at rest, body force, TRT", 10, 12, 9, 1, 1, 0, 1e-5, 0.1, 0},
      {"guard trips (|u| > 0.02)", 12, 8, 10, 1, 0, 0.01, 0, 0.02, 1},
  };
  int grids = 0;
  for (unsigned c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    lbm_params_t p;
    lbm_params_default(&p);
    p.nx = cases[c].nx;
    p.ny = cases[c].ny;
    p.nz = cases[c].nz;
    p.walls = cases[c].walls;
    p.tau = 0.7;
    p.collision = cases[c].trt ? LBM_TRT : LBM_BGK;
    p.wall_velocity = cases[c].uw;
    p.force[0] = cases[c].fx;
    p.max_velocity = cases[c].umax;
    /* every grid of P ranks */
    for (int dx = 1; dx <= P; dx++)
      for (int dy = 1; dy <= P / dx; dy++) {
        if (P % (dx * dy)) continue;
        const int dims[3] = {dx, dy, P / dx / dy};
        if ((dims[0] > 1 && p.nx / dims[0] < 2) || (dims[1] > 1 && p.ny / dims[1] < 2) ||
            (dims[2] > 1 && p.nz / dims[2] < 2))
          continue;
        one(&p, dims, cases[c].name, cases[c].trips);
        grids++;
      }
    const int zero[3] = {0, 0, 0};
    one(&p, zero, cases[c].name, cases[c].trips); /* the chosen grid */
  }
  /* immersed-boundary points on the walled and the periodic box, every
   * grid the stencil's halo allows; 5 points use the per-node velocity,
   * 600 the whole field (lbm_ibm.c's switch) */
  for (int c = 0; c < 2; c++) {
    lbm_params_t p;
    lbm_params_default(&p);
    p.nx = 12;
    p.ny = 10;
    p.nz = 12;
    p.walls = c == 0;
    p.wall_velocity = c == 0 ? 0.02 : 0;
    p.force[0] = c == 0 ? 0 : 1e-5;
    p.tau = 0.8;
    static const lbm_stencil stens[] = {LBM_STENCIL_2, LBM_STENCIL_3, LBM_STENCIL_4};
    for (int k = 0; k < 3; k++)
      for (int dx = 1; dx <= P; dx++)
        for (int dy = 1; dy <= P / dx; dy++) {
          if (P % (dx * dy)) continue;
          const int dims[3] = {dx, dy, P / dx / dy};
          const int w = (int)stens[k] - 1 > 2 ? (int)stens[k] - 1 : 2;
          if ((dims[0] > 1 && p.nx / dims[0] < w) || (dims[1] > 1 && p.ny / dims[1] < w) ||
              (dims[2] > 1 && p.nz / dims[2] < w))
            continue;
          ibm(&p, dims, stens[k], 5, 0);
          ibm(&p, dims, stens[k], 600, 0);
          ibm(&p, dims, stens[k], 40, 1);
          ibm(&p, dims, stens[k], 600, 1);
          grids += 4;
        }
  }
  if (rc_par_is_root())
    printf("%d cases x grids on %d rank%s: %s (%d failed)\n", grids, P, P > 1 ? "s" : "",
           fails ? "FAILED" : "all bitwise as the serial lattice", fails);
  rc_par_finalize();
  return fails ? 1 : 0;
}
