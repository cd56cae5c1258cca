/* mem_forces_batch (MEM_BATCH cells, one per SIMD lane) equals mem_forces
 * cell by cell: forces to 1e-12 of the largest nodal force, energies to
 * 1e-12, for Skalak and neo-Hookean, with and without bending (the two
 * ways to the area/volume totals), and pack/unpack round trips; a cell
 * that breaks down is named. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_forces.h"
#include "rc_test.h"

static unsigned long long rng = 0x9E3779B97F4A7C15ULL;
static double urand(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) / 4503599627370496.0 - 1.0;
}

static void compare(mem_mesh_t *m, const mem_moduli_t *k, const char *what) {
  const int n = mem_mesh_nnodes(m), L = MEM_BATCH;
  const size_t s = 3 * (size_t)n;
  double *x = malloc(sizeof(double) * s * L), *f = malloc(sizeof(double) * s * L);
  double *xb = malloc(sizeof(double) * s * L), *fb = malloc(sizeof(double) * s * L);
  double *back = malloc(sizeof(double) * s * L);
  const double *xc[MEM_BATCH];
  double *fc[MEM_BATCH], *bc[MEM_BATCH], e[MEM_BATCH], eb[MEM_BATCH];
  const double *x0 = mem_mesh_reference_positions(m);
  for (int c = 0; c < L; c++) {
    for (size_t i = 0; i < s; i++)
      x[c * s + i] = x0[i] * (1 + 0.02 * c) + 0.05 * urand() + (i % 3 ? 0 : 3.0 * c);
    xc[c] = x + c * s;
    fc[c] = f + c * s;
    bc[c] = back + c * s;
    CHECK(mem_forces(m, k, xc[c], fc[c], NULL, NULL, &e[c]) == RC_OK, "%s",
          rc_last_error());
  }
  mem_batch_pack(m, xc, xb);
  mem_batch_unpack(m, xb, bc);
  CHECK(!memcmp(back, x, sizeof(double) * s * L), "%s: pack/unpack", what);
  CHECK(mem_forces_batch(m, k, xb, fb, eb) == RC_OK, "%s: %s", what,
        rc_last_error());
  mem_batch_unpack(m, fb, bc);
  double fm = 0, dmax = 0, emax = 0;
  for (size_t i = 0; i < s * L; i++) {
    fm = fmax(fm, fabs(f[i]));
    dmax = fmax(dmax, fabs(back[i] - f[i]));
  }
  for (int c = 0; c < L; c++) emax = fmax(emax, fabs(eb[c] - e[c]) / fabs(e[c]));
  printf("%-28s max |f| %.3e, batch - single %.2e (rel), energies %.2e\n", what,
         fm, dmax / fm, emax);
  CHECK(dmax <= 1e-12 * fm, "%s: batch forces differ by %g", what, dmax / fm);
  CHECK(emax <= 1e-12, "%s: batch energies differ by %g", what, emax);
  /* A collapsed triangle in cell 5 of the batch is reported. */
  if (k->kappa_b != 0) {
    const int *t = mem_mesh_triangles(m);
    for (int d = 0; d < 3; d++)
      xb[(3 * t[1] + d) * L + 5] = xb[(3 * t[0] + d) * L + 5];
    CHECK(mem_forces_batch(m, k, xb, fb, eb) == RC_EUNSTABLE &&
              strstr(rc_last_error(), "lane 5"), "%s: %s", what, rc_last_error());
  }
  free(x);
  free(f);
  free(xb);
  free(fb);
  free(back);
}

int main(void) {
  mem_mesh_params_t p = mem_mesh_params_default();
  p.radius = 9;
  mem_mesh_t *m;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  mem_moduli_t k = mem_moduli_default();
  compare(m, &k, "rbc n=9, all terms");
  k.kappa_b = 0;
  compare(m, &k, "rbc n=9, no bending");
  k = mem_moduli_default();
  k.law = MEM_LAW_NEOHOOKEAN;
  compare(m, &k, "rbc n=9, neo-Hookean");
  mem_mesh_free(m);
  p.shape = MEM_SHAPE_SPHERE;
  p.subdivision = 3;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  k = mem_moduli_default();
  k.kappa_a = 0;
  compare(m, &k, "sphere n=3, no area term");
  mem_mesh_free(m);
  RC_TEST_END();
}
