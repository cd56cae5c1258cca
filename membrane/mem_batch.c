/* Batched membrane forces: MEM_BATCH cells of one reference mesh in one
 * pass, a cell per SIMD lane (layout in mem_forces.h).  The same element
 * kernels as mem_forces (mem_bending.c, mem_skalak.c); what changes is
 * that the positions of a node for all cells of the batch are contiguous,
 * so gathers and scatters become vector loads and stores. */
#include <string.h>

#include "mem_forces.h"
#include "mem_impl.h"

void mem_batch_pack(const mem_mesh_t *m, const double *const x[MEM_BATCH],
                    double *xb) {
  const int n = m->nn;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++)
      for (int c = 0; c < MEM_BATCH; c++)
        xb[(3 * i + d) * MEM_BATCH + c] = x[c][3 * i + d];
}

void mem_batch_unpack(const mem_mesh_t *m, const double *fb,
                      double *const f[MEM_BATCH]) {
  const int n = m->nn;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++)
      for (int c = 0; c < MEM_BATCH; c++)
        f[c][3 * i + d] = fb[(3 * i + d) * MEM_BATCH + c];
}

rc_status mem_forces_batch(const mem_mesh_t *m, const mem_moduli_t *k,
                           const double *x, double *f,
                           double energy[MEM_BATCH]) {
  const int L = MEM_BATCH;
  memset(f, 0, sizeof(double) * 3 * (size_t)L * (size_t)m->nn);
  double eb[MEM_BATCH] = {0}, es[MEM_BATCH] = {0}, area[MEM_BATCH],
         vol[MEM_BATCH], cal[MEM_BATCH] = {0}, cvl[MEM_BATCH] = {0};
  const int nh = k->law == MEM_LAW_NEOHOOKEAN;
  const int shear = !(k->kappa_s == 0 && (nh || k->kappa_alpha == 0));
  const int av = k->kappa_a != 0 || k->kappa_v != 0;
  if ((k->kappa_a != 0 && !(m->area0 > 0)) ||
      (k->kappa_v != 0 && !(m->volume0 > 0)))
    return rc_error(RC_EINPUT, "cell %d: the reference area or volume is "
                    "zero: the penalty is undefined (set its modulus to 0)",
                    m->cell_id);
  /* Bending first: it yields each cell's A and V on the way. */
  if (k->kappa_b != 0)
    RC_TRY(mem_bending_batch_(m, k, x, f, eb, area, vol));
  else if (av)
    mem_areavol_totals_batch_(m, x, area, vol);
  double ea[MEM_BATCH] = {0}, ev[MEM_BATCH] = {0};
  if (av)
    for (int c = 0; c < L; c++) {
      const double dA = area[c] - m->area0, dV = vol[c] - m->volume0;
      ea[c] = 0.5 * k->kappa_a * dA * dA / m->area0;
      ev[c] = 0.5 * k->kappa_v * dV * dV / m->volume0;
      cal[c] = k->kappa_a * dA / m->area0;
      cvl[c] = k->kappa_v * dV / m->volume0;
    }
  if (shear || av) mem_face_batch_(m, k, shear, cal, cvl, av, x, f, es);
  if (energy)
    for (int c = 0; c < L; c++) energy[c] = eb[c] + es[c] + ea[c] + ev[c];
  return RC_OK;
}
