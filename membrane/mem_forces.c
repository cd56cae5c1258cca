/* The total membrane force (eq_energy_tot, eq_mem_force_el) and the
 * per-term dispatcher. */
#include <string.h>

#include "mem_forces.h"
#include "mem_impl.h"

mem_moduli_t mem_moduli_default(void) {
  mem_moduli_t k;
  k.kappa_s = 0.1;
  k.kappa_alpha = 1.0;
  k.kappa_b = 0.02;
  k.kappa_a = 1.0;
  k.kappa_v = 1.0;
  k.law = MEM_LAW_SKALAK;
  k.bending_law = MEM_BENDING_COSINE;
  return k;
}

const char *mem_term_name(mem_term t) {
  static const char *names[MEM_NTERMS] = {"shear", "bending", "area", "volume"};
  return (int)t >= 0 && t < MEM_NTERMS ? names[t] : "?";
}

rc_status mem_term_forces(mem_term t, const mem_mesh_t *m,
                          const mem_moduli_t *k, const double *x, double *f,
                          double *energy) {
  switch (t) {
    case MEM_TERM_SHEAR: return mem_shear_forces(m, k, x, f, energy);
    case MEM_TERM_BENDING: return mem_bending_forces(m, k, x, f, energy);
    case MEM_TERM_AREA: return mem_area_forces(m, k, x, f, energy);
    case MEM_TERM_VOLUME: return mem_volume_forces(m, k, x, f, energy);
    default: break;
  }
  return rc_error(RC_EINTERNAL, "unknown membrane term %d", (int)t);
}

static rc_status sum_energies(const double *e, double *e_term,
                              double *e_total) {
  double sum = 0;
  for (int t = 0; t < MEM_NTERMS; t++) {
    if (e_term) e_term[t] = e[t];
    sum += e[t];
  }
  if (e_total) *e_total = sum;
  return RC_OK;
}

/* Shear, area and volume in one pass over the faces (after the pass that
 * gives the totals A, V): the triangle kernel of the single-term routines,
 * loading each triangle once and scattering once. */
static rc_status fused_faces(const mem_mesh_t *m, const mem_moduli_t *k,
                             const double *restrict x, double *restrict f,
                             const double *totals, double *e) {
  const double ks = k->kappa_s, ka = k->kappa_alpha;
  const int nh = k->law == MEM_LAW_NEOHOOKEAN;
  const int shear = !(ks == 0 && (nh || ka == 0));
  double ca = 0, cv = 0;
  if (k->kappa_a != 0 || k->kappa_v != 0) {
    if ((k->kappa_a != 0 && !(m->area0 > 0)) ||
        (k->kappa_v != 0 && !(m->volume0 > 0)))
      return mem_areavol_forces_(m, k, x, f, f, NULL, NULL); /* the message */
    double area, vol;
    if (totals) {
      area = totals[0];
      vol = totals[1];
    } else {
      mem_areavol_totals_(m, x, &area, &vol);
    }
    const double dA = area - m->area0, dV = vol - m->volume0;
    e[MEM_TERM_AREA] = 0.5 * k->kappa_a * dA * dA / m->area0;
    e[MEM_TERM_VOLUME] = 0.5 * k->kappa_v * dV * dV / m->volume0;
    ca = k->kappa_a * dA / m->area0;
    cv = k->kappa_v * dV / m->volume0;
  }
  if (!shear && ca == 0 && cv == 0) return RC_OK;
  double es = 0;
  mem_face_forces_(m, k, shear, ca, cv, x, f, &es);
  e[MEM_TERM_SHEAR] = es;
  return RC_OK;
}

rc_status mem_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                     const double *x, double *f_total,
                     double *const f_term[MEM_NTERMS],
                     double e_term[MEM_NTERMS], double *e_total) {
  const size_t bytes = sizeof(double) * 3 * (size_t)m->nn;
  double e[MEM_NTERMS] = {0};
  double *ft[MEM_NTERMS] = {NULL};
  int split = 0;
  for (int t = 0; t < MEM_NTERMS; t++)
    if (f_term && f_term[t]) {
      ft[t] = f_term[t];
      memset(ft[t], 0, bytes);
      split = 1;
    }
  if (f_total) memset(f_total, 0, bytes);
  if (!split && f_total) {
    /* Bending first: it yields A and V for the penalties on the way. */
    double tot[2];
    if (k->kappa_b != 0) {
      RC_TRY(mem_bending_kernel_(m, k, x, f_total, &e[MEM_TERM_BENDING],
                                 &tot[0], &tot[1]));
      RC_TRY(fused_faces(m, k, x, f_total, tot, e));
    } else {
      RC_TRY(fused_faces(m, k, x, f_total, NULL, e));
    }
    return sum_energies(e, e_term, e_total);
  }
  if (!split) /* energies only */
    for (int t = 0; t < MEM_NTERMS; t++) ft[t] = f_total;
  RC_TRY(mem_shear_forces(m, k, x, ft[MEM_TERM_SHEAR], &e[MEM_TERM_SHEAR]));
  RC_TRY(mem_bending_forces(m, k, x, ft[MEM_TERM_BENDING],
                            &e[MEM_TERM_BENDING]));
  RC_TRY(mem_areavol_forces_(m, k, x, ft[MEM_TERM_AREA], ft[MEM_TERM_VOLUME],
                             &e[MEM_TERM_AREA], &e[MEM_TERM_VOLUME]));
  if (split && f_total) {
    /* Terms without an array of their own were not computed into any;
     * do them into the total now, then add the split ones. */
    for (int t = 0; t < MEM_NTERMS; t++)
      if (!ft[t]) {
        double dummy;
        RC_TRY(mem_term_forces((mem_term)t, m, k, x, f_total, &dummy));
      }
    for (int t = 0; t < MEM_NTERMS; t++)
      if (ft[t])
        for (int i = 0; i < 3 * m->nn; i++) f_total[i] += ft[t][i];
  }
  return sum_energies(e, e_term, e_total);
}
