/* Per-cell stresslets (paper eq_partStresslet_el) and the per-mechanism
 * accumulator: analytic tensor of a force pair, independence of the centre
 * for force-free cells (node mean, arbitrary point, volume centroid), the
 * exact shift F (x) dc otherwise, periodic wrapping of a cell straddling the
 * box corner, symmetry for torque-free forces, the sign for a membrane under
 * tension, the derived sigma_xz, Pi, N1, N2 (paper axes) and bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_shape.h"
#include "mem_stresslet.h"
#include "rc_test.h"

static unsigned long long rng_state = 0x243F6A8885A308D3ULL;
static double urand(void) {
  unsigned long long z = (rng_state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static double maxabs(const double *v, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
  return m;
}
static double maxdiff(const double *a, const double *b, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(a[i] - b[i]));
  return m;
}

/* Two forces F and -F at p1 and p2 (plus force-free bystander nodes that
 * move the node mean): S = -F (x) (p1 - p2). */
static void test_force_pair(void) {
  double x[3 * 5] = {1.0, 2.0, 3.0,  1.7, 1.1, 2.2, 0.0, 0.0,
                     0.0, 5.0, -1.0, 2.0, 3.0, 3.0, 3.0};
  double f[3 * 5] = {0};
  double F[3] = {0.3, -1.2, 0.7};
  for (int a = 0; a < 3; a++) {
    f[a] = F[a];
    f[3 + a] = -F[a];
  }
  int off[2] = {0, 5};
  double s[9] = {0};
  CHECK(mem_stresslet_cells(1, off, x, f, NULL, NULL, s) == RC_OK, "%s",
        rc_last_error());
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double want = -F[a] * (x[b] - x[3 + b]);
      CHECK_ABS(s[3 * a + b], want, 1e-14 * 2.0, "S = -F (x) (p1 - p2)");
    }
}

/* Force-free (and torque-free) forces: linear springs between random node
 * pairs.  Net force and torque vanish, so S is symmetric and independent of
 * the centre. */
static void spring_forces(int n, const double *x, double *f) {
  for (int q = 0; q < 3 * n; q++) f[q] = 0.0;
  for (int e = 0; e < 4 * n; e++) {
    int i = (int)(urand() * n), j = (int)(urand() * n);
    if (i == j) continue;
    double k = 0.5 + urand(), l0 = 0.3 * urand();
    double r[3], d = 0.0;
    for (int a = 0; a < 3; a++) {
      r[a] = x[3 * j + a] - x[3 * i + a];
      d += r[a] * r[a];
    }
    d = sqrt(d);
    for (int a = 0; a < 3; a++) {
      double fa = k * (d - l0) * r[a] / d;
      f[3 * i + a] += fa;
      f[3 * j + a] -= fa;
    }
  }
}

/* A closed octahedron (6 nodes, 8 outward faces), randomly perturbed. */
static const int octa_tri[24] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};

static void test_centre_invariance(void) {
  const int n = 6;
  double x[18] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  for (int q = 0; q < 18; q++) x[q] = 3.0 * x[q] + 0.4 * (urand() - 0.5) + 7.0;
  double f[18];
  spring_forces(n, x, f);
  double vol, cen[3];
  CHECK(mem_shape_volume(n, x, 8, octa_tri, NULL, NULL, &vol, cen) == RC_OK,
        "octahedron volume: %s", rc_last_error());
  double mean[3];
  mem_stresslet_centre(n, x, NULL, NULL, mean);
  double pt[3] = {-40.0, 12.0, 3.5};
  double s_mean[9] = {0}, s_vol[9] = {0}, s_pt[9] = {0};
  int off[2] = {0, n};
  mem_stresslet_cells(1, off, x, f, NULL, NULL, s_mean);
  mem_stresslet_about(n, x, f, cen, NULL, NULL, s_vol);
  mem_stresslet_about(n, x, f, pt, NULL, NULL, s_pt);
  double sc = maxabs(s_mean, 9);
  CHECK(maxdiff(s_mean, s_vol, 9) <= 1e-12 * sc,
        "force-free: node mean vs volume centroid %.3g",
        maxdiff(s_mean, s_vol, 9) / sc);
  CHECK(maxdiff(s_mean, s_pt, 9) <= 1e-12 * sc,
        "force-free: node mean vs a far point %.3g",
        maxdiff(s_mean, s_pt, 9) / sc);
  double asym = 0.0;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      asym = fmax(asym, fabs(s_mean[3 * a + b] - s_mean[3 * b + a]));
  CHECK(asym <= 1e-13 * sc, "torque-free: S symmetric, %.3g", asym / sc);
  CHECK(fabs(cen[0] - mean[0]) > 1e-3 || fabs(cen[1] - mean[1]) > 1e-3 ||
            fabs(cen[2] - mean[2]) > 1e-3,
        "the test distinguishes the two centres");

  /* With a net force F the centre matters: S(c1) - S(c2) = F (x) (c1 - c2). */
  double F[3] = {0.2, -0.5, 0.9};
  f[0] += F[0];
  f[1] += F[1];
  f[2] += F[2];
  double s1[9] = {0}, s2[9] = {0};
  mem_stresslet_about(n, x, f, cen, NULL, NULL, s1);
  mem_stresslet_about(n, x, f, mean, NULL, NULL, s2);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      CHECK_ABS(s1[3 * a + b] - s2[3 * a + b], F[a] * (cen[b] - mean[b]),
                1e-12 * sc, "S(c1) - S(c2) = F (x) (c1 - c2)");
}

/* A cell straddling the corner x = L_x, y = 0 of an x-y periodic box: the
 * tensor from wrapped coordinates equals the unwrapped one; several cells
 * through mem_stresslet_cells. */
static void test_periodic(void) {
  const double box[3] = {20.0, 15.0, 30.0};
  const int per[3] = {1, 1, 0};
  const int npc = 60, ncell = 3;
  int off[4] = {0, npc, 2 * npc, 3 * npc};
  double ctr[3][3] = {{19.6, 0.2, 5.0}, {10.0, 14.9, 12.0}, {0.1, 7.0, 20.0}};
  double *xu = malloc(sizeof(double) * 3 * npc * ncell);
  double *xw = malloc(sizeof(double) * 3 * npc * ncell);
  double *f = malloc(sizeof(double) * 3 * npc * ncell);
  for (int k = 0; k < ncell; k++) {
    for (int i = 0; i < npc; i++)
      for (int a = 0; a < 3; a++)
        xu[3 * (k * npc + i) + a] = ctr[k][a] + 3.0 * (urand() - 0.5);
    spring_forces(npc, xu + 3 * k * npc, f + 3 * k * npc);
    /* plus a net force, so the centre (and its unwrap) matters */
    f[3 * k * npc] += 0.7;
    f[3 * k * npc + 2] -= 0.4;
  }
  int straddle = 0;
  for (int i = 0; i < npc * ncell; i++)
    for (int a = 0; a < 3; a++) {
      double v = xu[3 * i + a];
      if (per[a]) {
        double w = v - box[a] * floor(v / box[a]);
        straddle += (w != v);
        v = w;
      }
      xw[3 * i + a] = v;
    }
  CHECK(straddle > 20, "cells straddle the boundary (%d wrapped coords)",
        straddle);
  double su[27] = {0}, sw[27] = {0};
  CHECK(mem_stresslet_cells(ncell, off, xu, f, NULL, NULL, su) == RC_OK, "%s",
        rc_last_error());
  CHECK(mem_stresslet_cells(ncell, off, xw, f, box, per, sw) == RC_OK, "%s",
        rc_last_error());
  for (int k = 0; k < ncell; k++) {
    double sc = maxabs(su + 9 * k, 9);
    CHECK(maxdiff(su + 9 * k, sw + 9 * k, 9) <= 1e-12 * sc,
          "cell %d: wrapped = unwrapped, %.3g", k,
          maxdiff(su + 9 * k, sw + 9 * k, 9) / sc);
    double cu[3], cw[3];
    mem_stresslet_centre(npc, xu + 3 * k * npc, NULL, NULL, cu);
    mem_stresslet_centre(npc, xw + 3 * k * npc, box, per, cw);
    for (int a = 0; a < 3; a++) {
      double d = cu[a] - cw[a];
      if (per[a]) d -= box[a] * nearbyint(d / box[a]);
      CHECK_ABS(d, 0.0, 1e-12, "unwrapped centre = wrapped centre mod L");
    }
  }
  /* Without the box the wrapped cell 0 is torn apart: a different tensor. */
  double sbad[27] = {0};
  mem_stresslet_cells(ncell, off, xw, f, NULL, NULL, sbad);
  CHECK(maxdiff(su, sbad, 9) > 1e-3, "ignoring periodicity would be wrong");
  free(xu);
  free(xw);
  free(f);
}

/* A membrane under tension pulls its nodes inward: f_i = -T n_i on a
 * sphere gives S = T R sum n (x) n, positive definite, Pi < 0. */
static void test_tension_sign(void) {
  const int n = 200;
  const double R = 2.0, T = 0.1;
  double *x = malloc(sizeof(double) * 3 * n),
         *f = malloc(sizeof(double) * 3 * n);
  for (int i = 0; i < n; i++) {
    double zz = 1.0 - (2.0 * i + 1.0) / n, rr = sqrt(1.0 - zz * zz);
    double ph = 2.399963229728653 * i;
    double nv[3] = {rr * cos(ph), rr * sin(ph), zz};
    for (int a = 0; a < 3; a++) {
      x[3 * i + a] = 5.0 + R * nv[a];
      f[3 * i + a] = -T * nv[a];
    }
  }
  int off[2] = {0, n};
  double s[9] = {0};
  mem_stresslet_cells(1, off, x, f, NULL, NULL, s);
  mem_stress_derived_t d;
  mem_stress_derived(s, &d);
  CHECK_REL(s[0] + s[4] + s[8], T * R * n, 1e-3, "tr S = T R n");
  CHECK(d.pi < 0.0 && s[0] > 0 && s[4] > 0 && s[8] > 0,
        "tension: positive diagonal, Pi = %g < 0", d.pi);
  free(x);
  free(f);
}

static void test_accumulator(void) {
  const double t[9] = {1, 2, 3, 4, 5, 6, 7, 8, 10};
  mem_stress_derived_t d;
  CHECK(mem_stress_derived(t, &d) == RC_OK, "derived");
  CHECK(d.sxz == 3.0 && d.szx == 7.0, "sigma_xz = row x, column z");
  CHECK_REL(d.pi, -16.0 / 3.0, 1e-15, "Pi = -tr/3");
  CHECK(d.n1 == -9.0 && d.n2 == 5.0, "N1 = xx - zz, N2 = zz - yy");

  mem_stress_t a, b;
  mem_stress_zero(&a);
  mem_stress_zero(&b);
  for (int m = 0; m < MEM_NMECH; m++) {
    double tm[9];
    for (int q = 0; q < 9; q++) tm[q] = (m + 1) * t[q];
    CHECK(mem_stress_add_tensor(&a, (mem_mech_t)m, tm) == RC_OK, "add tensor");
  }
  mem_stress_add(&b, &a);
  mem_stress_add(&b, &a);
  CHECK(mem_stress_volume_average(&b, 4.0) == RC_OK, "volume average");
  double tot[9];
  mem_stress_total(&b, tot);
  /* 2 * (1+2+3+4+5) / 4 = 7.5 times t */
  for (int q = 0; q < 9; q++) CHECK_REL(tot[q], 7.5 * t[q], 1e-15, "total");
  CHECK_REL(b.s[MEM_MECH_INT][2], 2.0 * 5.0 * 3.0 / 4.0, 1e-15,
            "interaction slot");
  mem_stress_scale(&b, 2.0);
  CHECK_REL(b.s[MEM_MECH_SHEAR][0], 1.0, 1e-15, "scale");
  CHECK(strcmp(mem_mech_name(MEM_MECH_BENDING), "bending") == 0 &&
            strcmp(mem_mech_name(MEM_MECH_INT), "int") == 0,
        "mechanism names");
  CHECK(mem_stress_volume_average(&b, 0.0) == RC_EINPUT, "zero volume");
  CHECK(mem_stress_volume_average(&b, NAN) == RC_EINPUT, "NaN volume");
  CHECK(mem_stress_add_tensor(&b, MEM_NMECH, t) == RC_EINPUT, "bad mechanism");
}

/* The per-cell helpers put each mechanism in its slot and agree with
 * mem_stresslet_cells. */
static void test_per_cell_helpers(void) {
  const int ncell = 3, npc = 10;
  int off[4] = {0, npc, 2 * npc, 3 * npc};
  double x[3 * 30], f[3 * 30], s[27] = {0}, tint[27];
  for (int q = 0; q < 90; q++) {
    x[q] = 10.0 * urand();
    f[q] = urand() - 0.5;
  }
  for (int q = 0; q < 27; q++) tint[q] = q + 1.0;
  mem_stress_t st[3];
  for (int k = 0; k < ncell; k++) mem_stress_zero(&st[k]);
  CHECK(mem_stress_add_cells(st, MEM_MECH_BENDING, ncell, off, x, f, NULL,
                             NULL) == RC_OK,
        "%s", rc_last_error());
  CHECK(mem_stress_add_tensors(st, MEM_MECH_INT, ncell, tint) == RC_OK, "%s",
        rc_last_error());
  mem_stresslet_cells(ncell, off, x, f, NULL, NULL, s);
  for (int k = 0; k < ncell; k++) {
    CHECK(maxdiff(st[k].s[MEM_MECH_BENDING], s + 9 * k, 9) == 0.0,
          "cell %d: bending slot = mem_stresslet_cells", k);
    CHECK(maxdiff(st[k].s[MEM_MECH_INT], tint + 9 * k, 9) == 0.0,
          "cell %d: interaction slot", k);
    CHECK(maxabs(st[k].s[MEM_MECH_SHEAR], 9) == 0.0, "cell %d: other slots", k);
  }
  CHECK(mem_stress_add_cells(st, MEM_NMECH, ncell, off, x, f, NULL, NULL) ==
            RC_EINPUT,
        "bad mechanism");
}

static void test_bad_input(void) {
  double x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  double f[12] = {0};
  int off[3] = {0, 2, 4};
  double s[18] = {0};
  f[3 * 3 + 1] = NAN;
  rc_status r = mem_stresslet_cells(2, off, x, f, NULL, NULL, s);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "node 1 of cell 1"),
        "NaN force named: %d %s", r, rc_last_error());
  f[3 * 3 + 1] = 0.0;
  int off_empty[3] = {0, 4, 4};
  r = mem_stresslet_cells(2, off_empty, x, f, NULL, NULL, s);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "cell 1"), "empty cell: %s",
        rc_last_error());
  const double box[3] = {0, 1, 1};
  const int per[3] = {1, 0, 0};
  CHECK(mem_stresslet_cells(2, off, x, f, box, per, s) == RC_EINPUT,
        "zero periodic box length");
}

int main(void) {
  test_force_pair();
  test_centre_invariance();
  test_periodic();
  test_tension_sign();
  test_accumulator();
  test_per_cell_helpers();
  test_bad_input();
  RC_TEST_END();
}
