/* Shear elasticity on linear triangles (eq_shear_energy), Skalak in
 * Krueger's convention or neo-Hookean (physics.md §2.1).
 *
 * With the precomputed reference shape functions B = M^-1 (mem_impl.h),
 * F = X B (3x2), C = F^T F, I1 = tr C - 2, I2 = det C - 1 and
 *   dw/dC = w1 Id + w2 adj(C),  dw/dF = 2 F dw/dC,  dw/dX = (dw/dF) B^T,
 * the forces are f_b = -A0 dw/dX[:,0], f_c = -A0 dw/dX[:,1],
 * f_a = -f_b - f_c: exactly -grad of E_S = sum A0 w. */
#include <math.h>

#include "mem_forces.h"
#include "mem_impl.h"

rc_status mem_shear_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                           const double *x, double *f, double *energy) {
  const double ks = k->kappa_s, ka = k->kappa_alpha;
  const int nh = k->law == MEM_LAW_NEOHOOKEAN;
  double etot = 0;
  if (ks == 0 && (nh || ka == 0)) {
    if (energy) *energy = 0;
    return RC_OK;
  }
  const int *tri = m->tri;
  const mem_face_ref_t *ref = m->fref;
  const int nf = m->nf;
  for (int t = 0; t < nf; t++) {
    const int ia = 3 * tri[3 * t], ib = 3 * tri[3 * t + 1],
              ic = 3 * tri[3 * t + 2];
    const mem_face_ref_t r = ref[t];
    double d1[3], d2[3], F0[3], F1[3];
    for (int d = 0; d < 3; d++) {
      d1[d] = x[ib + d] - x[ia + d];
      d2[d] = x[ic + d] - x[ia + d];
      F0[d] = r.b00 * d1[d];
      F1[d] = r.b01 * d1[d] + r.b11 * d2[d];
    }
    const double c11 = F0[0] * F0[0] + F0[1] * F0[1] + F0[2] * F0[2];
    const double c12 = F0[0] * F1[0] + F0[1] * F1[1] + F0[2] * F1[2];
    const double c22 = F1[0] * F1[0] + F1[1] * F1[1] + F1[2] * F1[2];
    const double i1 = c11 + c22 - 2.0, i2 = c11 * c22 - c12 * c12 - 1.0;
    double w1, w2, w;
    if (nh) {
      const double j2 = i2 + 1.0;
      w = ks / 6.0 * (i1 + 1.0 / j2 - 1.0);
      w1 = ks / 6.0;
      w2 = -ks / (6.0 * j2 * j2);
    } else {
      w = ks / 12.0 * (i1 * i1 + 2.0 * i1 - 2.0 * i2) + ka / 12.0 * i2 * i2;
      w1 = ks / 6.0 * (i1 + 1.0);
      w2 = (-ks + ka * i2) / 6.0;
    }
    etot += r.a0 * w;
    if (!f) continue;
    /* S = dw/dC; P = dw/dF = 2 F S; g = -A0 dw/dX. */
    const double s11 = w1 + w2 * c22, s12 = -w2 * c12, s22 = w1 + w2 * c11;
    const double sc = -2.0 * r.a0;
    for (int d = 0; d < 3; d++) {
      const double p0 = F0[d] * s11 + F1[d] * s12;
      const double p1 = F0[d] * s12 + F1[d] * s22;
      const double fb = sc * (p0 * r.b00 + p1 * r.b01);
      const double fc = sc * (p1 * r.b11);
      f[ib + d] += fb;
      f[ic + d] += fc;
      f[ia + d] -= fb + fc;
    }
  }
  if (energy) *energy = etot;
  return RC_OK;
}
