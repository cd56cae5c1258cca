/* One triangle (a flat two-sided "pillow": the triangle and its reverse,
 * the smallest closed mesh) under uniaxial and isotropic stretch: energy =
 * analytic Skalak (eq_shear_energy) / neo-Hookean density x reference area
 * to 1e-12, and the small-strain moduli Gs = kS/3, K = (kS + 2 ka)/3
 * (neo-Hookean: K = kS) from second differences of the energy. */
#include <math.h>
#include <string.h>

#include "mem_forces.h"
#include "rc_test.h"

static const double X0[9] = {0.3, -0.2, 0.1, 1.4, 0.1, 0.1, 0.6, 0.9, 0.1};
static const int TRI[6] = {0, 1, 2, 0, 2, 1};

/* Energy density w = E / A0 after x -> (lx x, ly y) in the plane, the
 * pillow then rotated out of the xy plane (w must not see the rotation). */
static double density(const mem_mesh_t *m, const mem_moduli_t *k, double lx,
                      double ly) {
  double x[9];
  const double c = cos(0.4), s = sin(0.4);
  for (int i = 0; i < 3; i++) {
    double p0 = lx * X0[3 * i], p1 = ly * X0[3 * i + 1], p2 = X0[3 * i + 2];
    x[3 * i] = p0;
    x[3 * i + 1] = c * p1 - s * p2;
    x[3 * i + 2] = s * p1 + c * p2;
  }
  double e;
  mem_shear_forces(m, k, x, NULL, &e);
  return e / mem_mesh_area0(m); /* area0 counts both sides */
}

static double skalak(double ks, double ka, double l1, double l2) {
  double i1 = l1 * l1 + l2 * l2 - 2, i2 = l1 * l1 * l2 * l2 - 1;
  return ks / 12 * (i1 * i1 + 2 * i1 - 2 * i2) + ka / 12 * i2 * i2;
}
static double neohooke(double ks, double l1, double l2) {
  double i1 = l1 * l1 + l2 * l2 - 2, i2 = l1 * l1 * l2 * l2 - 1;
  return ks / 6 * (i1 + 1 / (i2 + 1) - 1);
}

int main(void) {
  mem_mesh_t *m;
  CHECK(mem_mesh_create_from_arrays(3, X0, 2, TRI, 0, "pillow", &m) == RC_OK,
        "%s", rc_last_error());
  CHECK_REL(mem_mesh_area0(m), 2 * 0.5 * fabs(1.1 * 1.1 - 0.3 * 0.3), 1e-14,
            "pillow area");
  const double ks = 0.37, ka = 2.9;
  mem_moduli_t k = {.kappa_s = ks, .kappa_alpha = ka, .law = MEM_LAW_SKALAK};
  mem_moduli_t kn = {.kappa_s = ks, .law = MEM_LAW_NEOHOOKEAN};
  const double lam[] = {0.5, 0.9, 1.0, 1.1, 1.7, 2.5};
  for (int q = 0; q < 6; q++) {
    double l = lam[q];
    double wu = density(m, &k, l, 1.0), wi = density(m, &k, l, l);
    double eu = skalak(ks, ka, l, 1.0), ei = skalak(ks, ka, l, l);
    CHECK(fabs(wu - eu) <= 1e-12 * fmax(fabs(eu), ks), "uniaxial %g: %.17g vs %.17g", l, wu, eu);
    CHECK(fabs(wi - ei) <= 1e-12 * fmax(fabs(ei), ks), "isotropic %g: %.17g vs %.17g", l, wi, ei);
    /* Uniaxial has I1 = I2 = l^2 - 1: w = (kS + ka)/12 (l^2 - 1)^2. */
    CHECK(fabs(eu - (ks + ka) / 12 * pow(l * l - 1, 2)) < 1e-14, "closed form");
    double nu = density(m, &kn, l, 1.0), ni = density(m, &kn, l, l);
    CHECK(fabs(nu - neohooke(ks, l, 1)) <= 1e-12 * ks, "NH uniaxial %g", l);
    CHECK(fabs(ni - neohooke(ks, l, l)) <= 1e-12 * ks, "NH isotropic %g", l);
  }
  /* Small-strain moduli: isotropic w = 2 K eps^2, pure shear (l, 1/l)
   * w = 2 Gs eps^2, so modulus = w''(0)/4 by a second difference. */
  const double eps = 1e-4;
  double K = (density(m, &k, 1 + eps, 1 + eps) + density(m, &k, 1 - eps, 1 - eps)) /
             (4 * eps * eps);
  double G = (density(m, &k, 1 + eps, 1 / (1 + eps)) +
              density(m, &k, 1 - eps, 1 / (1 - eps))) / (4 * eps * eps);
  printf("Skalak: Gs = %.10f (kS/3 = %.10f), K = %.10f ((kS+2ka)/3 = %.10f)\n",
         G, ks / 3, K, (ks + 2 * ka) / 3);
  CHECK_REL(G, ks / 3, 1e-6, "Skalak Gs = kS/3");
  CHECK_REL(K, (ks + 2 * ka) / 3, 1e-6, "Skalak K = (kS + 2 ka)/3");
  K = (density(m, &kn, 1 + eps, 1 + eps) + density(m, &kn, 1 - eps, 1 - eps)) /
      (4 * eps * eps);
  G = (density(m, &kn, 1 + eps, 1 / (1 + eps)) +
       density(m, &kn, 1 - eps, 1 / (1 - eps))) / (4 * eps * eps);
  printf("neo-Hookean: Gs = %.10f, K = %.10f\n", G, K);
  CHECK_REL(G, ks / 3, 1e-6, "NH Gs = kS/3");
  CHECK_REL(K, ks, 1e-6, "NH K = kS = 3 Gs");
  mem_mesh_free(m);
  RC_TEST_END();
}
