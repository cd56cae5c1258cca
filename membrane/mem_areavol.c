/* Global area (eq_area_energy) and volume (eq_volume_energy) penalties:
 *   E_A = kA (A - A0)^2 / (2 A0),   f_i = -kA (A - A0)/A0 dA/dx_i,
 *   E_V = kV (V - V0)^2 / (2 V0),   f_i = -kV (V - V0)/V0 dV/dx_i,
 * with dA_f/dx_a = n_f x (x_c - x_b) / 2 (a, b, c cyclic, n_f outward) and
 * V = sum_f (x_a - o).((x_b - o) x (x_c - o))/6, dV/dx_a = (x_b - o) x
 * (x_c - o)/6 per face.  The origin o (node 0) only limits round-off: V is
 * origin independent on a closed surface.  Both need the totals first, so
 * each is two passes over the faces; mem_areavol_forces_ does both terms
 * in the same two passes. */
#include <math.h>

#include "mem_forces.h"
#include "mem_impl.h"

/* First pass: total area and volume. */
static void totals(const mem_mesh_t *m, const double *x, double *area,
                   double *volume) {
  const double *o = x;
  double at = 0, vt = 0;
  for (int t = 0; t < m->nf; t++) {
    const int *v = m->tri + 3 * t;
    double a[3], b[3], c[3], d1[3], d2[3], n[3], bc[3];
    mem_sub3_(x + 3 * v[0], o, a);
    mem_sub3_(x + 3 * v[1], o, b);
    mem_sub3_(x + 3 * v[2], o, c);
    mem_sub3_(b, a, d1);
    mem_sub3_(c, a, d2);
    mem_cross3_(d1, d2, n);
    at += sqrt(mem_dot3_(n, n));
    mem_cross3_(b, c, bc);
    vt += mem_dot3_(a, bc);
  }
  *area = 0.5 * at;
  *volume = vt / 6.0;
}

/* Second pass: f += -ca dA/dx - cv dV/dx (either coefficient may be 0). */
static void apply(const mem_mesh_t *m, const double *x, double ca, double cv,
                  double *f) {
  const double *o = x;
  const double ha = -0.5 * ca, hv = -cv / 6.0;
  for (int t = 0; t < m->nf; t++) {
    const int *v = m->tri + 3 * t;
    const int i0 = 3 * v[0], i1 = 3 * v[1], i2 = 3 * v[2];
    double p[3][3];
    mem_sub3_(x + i0, o, p[0]);
    mem_sub3_(x + i1, o, p[1]);
    mem_sub3_(x + i2, o, p[2]);
    const int idx[3] = {i0, i1, i2};
    if (ca != 0) {
      double d1[3], d2[3], n[3];
      mem_sub3_(p[1], p[0], d1);
      mem_sub3_(p[2], p[0], d2);
      mem_cross3_(d1, d2, n);
      const double s = ha / sqrt(mem_dot3_(n, n));
      for (int q = 0; q < 3; q++) {
        double e[3], g[3];
        mem_sub3_(p[(q + 2) % 3], p[(q + 1) % 3], e);
        mem_cross3_(n, e, g);
        for (int d = 0; d < 3; d++) f[idx[q] + d] += s * g[d];
      }
    }
    if (cv != 0) {
      for (int q = 0; q < 3; q++) {
        double g[3];
        mem_cross3_(p[(q + 1) % 3], p[(q + 2) % 3], g);
        for (int d = 0; d < 3; d++) f[idx[q] + d] += hv * g[d];
      }
    }
  }
}

/* Both penalties; energies to ea/ev (may be NULL).  fa, fv: where each
 * term's forces go (may be the same array, or NULL to skip the forces). */
rc_status mem_areavol_forces_(const mem_mesh_t *m, const mem_moduli_t *k,
                              const double *x, double *fa, double *fv,
                              double *ea, double *ev) {
  const double kA = k->kappa_a, kV = k->kappa_v;
  if (ea) *ea = 0;
  if (ev) *ev = 0;
  if (kA == 0 && kV == 0) return RC_OK;
  if ((kA != 0 && !(m->area0 > 0)) || (kV != 0 && !(m->volume0 > 0)))
    return rc_error(RC_EINPUT, "cell %d: the reference %s is zero: the %s "
                    "penalty is undefined (set its modulus to 0)",
                    m->cell_id, kV != 0 && !(m->volume0 > 0) ? "volume" : "area",
                    kV != 0 && !(m->volume0 > 0) ? "volume" : "area");
  double area, vol;
  totals(m, x, &area, &vol);
  const double dA = area - m->area0, dV = vol - m->volume0;
  if (ea && kA != 0) *ea = 0.5 * kA * dA * dA / m->area0;
  if (ev && kV != 0) *ev = 0.5 * kV * dV * dV / m->volume0;
  const double ca = kA * dA / m->area0, cv = kV * dV / m->volume0;
  if (fa && fa == fv)
    apply(m, x, ca, cv, fa);
  else {
    if (fa && ca != 0) apply(m, x, ca, 0, fa);
    if (fv && cv != 0) apply(m, x, 0, cv, fv);
  }
  return RC_OK;
}

rc_status mem_area_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                          const double *x, double *f, double *energy) {
  mem_moduli_t kk = *k;
  kk.kappa_v = 0;
  return mem_areavol_forces_(m, &kk, x, f, NULL, energy, NULL);
}

rc_status mem_volume_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                            const double *x, double *f, double *energy) {
  mem_moduli_t kk = *k;
  kk.kappa_a = 0;
  return mem_areavol_forces_(m, &kk, x, NULL, f, NULL, energy);
}
