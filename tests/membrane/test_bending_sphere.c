/* Bending convention (mem_bending.c): with zero spontaneous curvature the
 * discrete energy of a sphere converges to the continuum value of
 * kB/2 int (c1^2 + c2^2) dA = 4 pi kB (Helfrich kB/2 int (c1+c2)^2 dA =
 * 8 pi kB less the force-free Gauss-Bonnet constant 4 pi kB), at O(h^2),
 * for any radius; with the default reference (the shape itself) the
 * energy of the reference sphere is zero. */
#include <math.h>

#include "mem_forces.h"
#include "rc_test.h"

static double sphere_energy(int n, double r, double kb) {
  mem_mesh_params_t p = mem_mesh_params_default();
  p.shape = MEM_SHAPE_SPHERE;
  p.subdivision = n;
  p.radius = r;
  mem_mesh_t *m;
  if (mem_mesh_create(&p, &m) != RC_OK) return NAN;
  mem_moduli_t k = {.kappa_b = kb};
  double e0, e;
  mem_bending_forces(m, &k, mem_mesh_positions(m), NULL, &e0);
  CHECK(fabs(e0) < 1e-12, "reference sphere has zero bending energy: %g", e0);
  mem_mesh_set_flat_bending_reference(m);
  mem_bending_forces(m, &k, mem_mesh_positions(m), NULL, &e);
  mem_mesh_free(m);
  return e;
}

int main(void) {
  const double kb = 0.3, exact = 4 * M_PI * kb;
  int ns[] = {4, 8, 16, 32};
  double err[4];
  for (int q = 0; q < 4; q++) {
    double e = sphere_energy(ns[q], 1.0 + q, kb);
    err[q] = fabs(e / exact - 1);
    printf("n=%2d: E_B/(4 pi kB) = %.6f (error %.2e)\n", ns[q], e / exact, err[q]);
  }
  for (int q = 0; q < 3; q++) {
    double order = log(err[q] / err[q + 1]) / log(2.0);
    printf("order %d->%d: %.3f\n", ns[q], ns[q + 1], order);
    CHECK(order > 1.8, "bending energy convergence order %.3f", order);
  }
  CHECK(err[3] < 1e-3, "n=32 sphere bending energy within 0.1%% (%.2e)", err[3]);
  /* Scale invariance: kB is an energy, so E does not depend on r. */
  CHECK_REL(sphere_energy(8, 7.0, kb), sphere_energy(8, 0.5, kb), 1e-12,
            "radius independence");
  /* Uniform weights sqrt(3)/2 (the plain dihedral energy): the geodesic
   * mesh's irregularity stays, about +1 % at n = 9 (physics.md §2.2:
   * sum theta^2 = 14.64 against 8 pi/sqrt(3) = 14.51). */
  {
    mem_mesh_params_t p = mem_mesh_params_default();
    p.shape = MEM_SHAPE_SPHERE;
    mem_mesh_t *m;
    CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
    CHECK(mem_mesh_clamped_bending_weights(m) == 0, "sphere: no capped weight");
    mem_mesh_set_flat_bending_reference(m);
    mem_mesh_set_uniform_bending_weights(m);
    mem_moduli_t k = {.kappa_b = kb};
    double e;
    mem_bending_forces(m, &k, mem_mesh_positions(m), NULL, &e);
    printf("uniform weights, n = 9: E_B/(4 pi kB) = %.5f\n", e / exact);
    CHECK(e / exact > 1.0 && e / exact < 1.02, "uniform: %g", e / exact);
    mem_mesh_free(m);
  }
  /* The RBC's rim has non-Delaunay edges: their weights are capped. */
  {
    mem_mesh_params_t p = mem_mesh_params_default();
    mem_mesh_t *m;
    CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
    printf("rbc n = 9: %d of %d bending weights capped\n",
           mem_mesh_clamped_bending_weights(m), mem_mesh_nedges(m));
    CHECK(mem_mesh_clamped_bending_weights(m) > 0, "RBC rim weights capped");
    mem_mesh_free(m);
  }
  RC_TEST_END();
}
