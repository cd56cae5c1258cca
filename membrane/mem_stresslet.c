/* Per-cell, per-mechanism stresslets (eq_partStresslet_el) and the derived
 * quantities of eq_normstress.  See mem_stresslet.h for the conventions. */
#include "mem_stresslet.h"

#include <math.h>
#include <stddef.h>

static inline double mimage(double d, const double *box, const int *per,
                            int a) {
  if (box != NULL && per != NULL && per[a]) d -= box[a] * nearbyint(d / box[a]);
  return d;
}

static rc_status check_box(const double *box, const int *periodic) {
  if (box == NULL || periodic == NULL) return RC_OK;
  for (int a = 0; a < 3; a++)
    if (periodic[a] && !(isfinite(box[a]) && box[a] > 0.0))
      return rc_error(
          RC_EINPUT, "mem_stresslet: periodic box length %d is %g, must be > 0",
          a, box[a]);
  return RC_OK;
}

/* One pass over the cell: with d_i = mimage(x_i - x_0), accumulates
 * sum f (x) d, sum f and sum d, from which the tensor about any centre
 * follows: -sum f (x) (d - c) = -(sum f (x) d) + F (x) c. */
typedef struct {
  double fd[9], fsum[3], dsum[3];
} moments_t;

static rc_status cell_moments(int cell, int n, const double *x, const double *f,
                              const double *box, const int *per, moments_t *m) {
  for (int q = 0; q < 9; q++) m->fd[q] = 0.0;
  for (int a = 0; a < 3; a++) m->fsum[a] = m->dsum[a] = 0.0;
  if (n <= 0)
    return rc_error(RC_EINPUT, "mem_stresslet: cell %d has %d nodes", cell, n);
  const double *x0 = x;
  for (int i = 0; i < n; i++) {
    const double *xi = x + 3 * (size_t)i, *fi = f + 3 * (size_t)i;
    double d[3];
    for (int a = 0; a < 3; a++) {
      if (!isfinite(xi[a]) || !isfinite(fi[a]))
        return rc_error(RC_EINPUT,
                        "mem_stresslet: node %d of cell %d has a non-finite "
                        "position or force (x = %g %g %g, f = %g %g %g)",
                        i, cell, xi[0], xi[1], xi[2], fi[0], fi[1], fi[2]);
      d[a] = mimage(xi[a] - x0[a], box, per, a);
    }
    for (int a = 0; a < 3; a++) {
      m->fsum[a] += fi[a];
      m->dsum[a] += d[a];
      for (int b = 0; b < 3; b++) m->fd[3 * a + b] += fi[a] * d[b];
    }
  }
  return RC_OK;
}

/* s += -(sum f (x) d) + F (x) c, c relative to x_0. */
static void add_about(const moments_t *m, const double *c, double *s) {
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      s[3 * a + b] += -m->fd[3 * a + b] + m->fsum[a] * c[b];
}

/* Adds cell k's stresslet about its node mean to dst + k * stride (in
 * doubles): the per-cell loop of mem_stresslet_cells and
 * mem_stress_add_cells, which differ only in where the tensors go. */
static rc_status add_cells(int ncell, const int *off, const double *x,
                           const double *f, const double *box,
                           const int *periodic, double *dst, size_t stride) {
  RC_TRY(check_box(box, periodic));
  for (int k = 0; k < ncell; k++) {
    int n = off[k + 1] - off[k];
    moments_t m;
    RC_TRY(cell_moments(k, n, x + 3 * (size_t)off[k], f + 3 * (size_t)off[k],
                        box, periodic, &m));
    double c[3] = {m.dsum[0] / n, m.dsum[1] / n, m.dsum[2] / n};
    add_about(&m, c, dst + stride * (size_t)k);
  }
  return RC_OK;
}

rc_status mem_stresslet_cells(int ncell, const int *off, const double *x,
                              const double *f, const double *box,
                              const int *periodic, double *s) {
  if (ncell < 0)
    return rc_error(RC_EINPUT, "mem_stresslet: ncell = %d < 0", ncell);
  if (ncell == 0) return RC_OK;
  if (!off || !x || !f || !s)
    return rc_error(RC_EINPUT, "mem_stresslet_cells: NULL argument");
  return add_cells(ncell, off, x, f, box, periodic, s, 9);
}

rc_status mem_stresslet_about(int n, const double *x, const double *f,
                              const double *xc, const double *box,
                              const int *periodic, double *s) {
  if (!x || !f || !xc || !s)
    return rc_error(RC_EINPUT, "mem_stresslet_about: NULL argument");
  RC_TRY(check_box(box, periodic));
  moments_t m;
  RC_TRY(cell_moments(0, n, x, f, box, periodic, &m));
  double c[3];
  for (int a = 0; a < 3; a++) {
    if (!isfinite(xc[a]))
      return rc_error(RC_EINPUT, "mem_stresslet_about: centre is not finite");
    c[a] = mimage(xc[a] - x[a], box, periodic, a);
  }
  add_about(&m, c, s);
  return RC_OK;
}

rc_status mem_stresslet_centre(int n, const double *x, const double *box,
                               const int *periodic, double xc[3]) {
  if (!x || !xc)
    return rc_error(RC_EINPUT, "mem_stresslet_centre: NULL argument");
  if (n <= 0) return rc_error(RC_EINPUT, "mem_stresslet_centre: %d nodes", n);
  RC_TRY(check_box(box, periodic));
  double sum[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < n; i++)
    for (int a = 0; a < 3; a++) {
      double v = x[3 * (size_t)i + a];
      if (!isfinite(v))
        return rc_error(RC_EINPUT,
                        "mem_stresslet_centre: node %d has a non-finite "
                        "position",
                        i);
      sum[a] += mimage(v - x[a], box, periodic, a);
    }
  for (int a = 0; a < 3; a++) xc[a] = x[a] + sum[a] / n;
  return RC_OK;
}

rc_status mem_stress_zero(mem_stress_t *st) {
  if (!st) return rc_error(RC_EINPUT, "mem_stress_zero: NULL");
  for (int m = 0; m < MEM_NMECH; m++)
    for (int q = 0; q < 9; q++) st->s[m][q] = 0.0;
  return RC_OK;
}

rc_status mem_stress_add(mem_stress_t *dst, const mem_stress_t *src) {
  if (!dst || !src) return rc_error(RC_EINPUT, "mem_stress_add: NULL");
  for (int m = 0; m < MEM_NMECH; m++)
    for (int q = 0; q < 9; q++) dst->s[m][q] += src->s[m][q];
  return RC_OK;
}

rc_status mem_stress_add_tensor(mem_stress_t *st, mem_mech_t m,
                                const double *t) {
  if (!st || !t) return rc_error(RC_EINPUT, "mem_stress_add_tensor: NULL");
  if ((int)m < 0 || m >= MEM_NMECH)
    return rc_error(RC_EINPUT, "mem_stress_add_tensor: mechanism %d unknown",
                    (int)m);
  for (int q = 0; q < 9; q++) st->s[m][q] += t[q];
  return RC_OK;
}

rc_status mem_stress_scale(mem_stress_t *st, double factor) {
  if (!st) return rc_error(RC_EINPUT, "mem_stress_scale: NULL");
  if (!isfinite(factor))
    return rc_error(RC_EINPUT, "mem_stress_scale: factor %g", factor);
  for (int m = 0; m < MEM_NMECH; m++)
    for (int q = 0; q < 9; q++) st->s[m][q] *= factor;
  return RC_OK;
}

rc_status mem_stress_volume_average(mem_stress_t *st, double volume) {
  if (!(isfinite(volume) && volume > 0.0))
    return rc_error(RC_EINPUT,
                    "mem_stress_volume_average: volume %g must be > 0", volume);
  return mem_stress_scale(st, 1.0 / volume);
}

rc_status mem_stress_total(const mem_stress_t *st, double *tot) {
  if (!st || !tot) return rc_error(RC_EINPUT, "mem_stress_total: NULL");
  for (int q = 0; q < 9; q++) {
    tot[q] = 0.0;
    for (int m = 0; m < MEM_NMECH; m++) tot[q] += st->s[m][q];
  }
  return RC_OK;
}

rc_status mem_stress_derived(const double *t, mem_stress_derived_t *out) {
  if (!t || !out) return rc_error(RC_EINPUT, "mem_stress_derived: NULL");
  out->sxz = t[0 * 3 + 2];
  out->szx = t[2 * 3 + 0];
  out->pi = -(t[0] + t[4] + t[8]) / 3.0;
  out->n1 = t[0] - t[8];
  out->n2 = t[8] - t[4];
  return RC_OK;
}

rc_status mem_stress_add_cells(mem_stress_t *st, mem_mech_t m, int ncell,
                               const int *off, const double *x, const double *f,
                               const double *box, const int *periodic) {
  if (!st) return rc_error(RC_EINPUT, "mem_stress_add_cells: NULL");
  if ((int)m < 0 || m >= MEM_NMECH)
    return rc_error(RC_EINPUT, "mem_stress_add_cells: mechanism %d unknown",
                    (int)m);
  if (ncell < 0 || (ncell > 0 && (!off || !x || !f)))
    return rc_error(RC_EINPUT, "mem_stress_add_cells: bad arguments");
  RC_TRY(add_cells(ncell, off, x, f, box, periodic, st[0].s[m],
                   sizeof(mem_stress_t) / sizeof(double)));
  return RC_OK;
}

rc_status mem_stress_add_tensors(mem_stress_t *st, mem_mech_t m, int ncell,
                                 const double *t) {
  if (!st || (ncell > 0 && !t) || ncell < 0)
    return rc_error(RC_EINPUT, "mem_stress_add_tensors: bad arguments");
  if ((int)m < 0 || m >= MEM_NMECH)
    return rc_error(RC_EINPUT, "mem_stress_add_tensors: mechanism %d unknown",
                    (int)m);
  for (int k = 0; k < ncell; k++)
    for (int q = 0; q < 9; q++) st[k].s[m][q] += t[9 * (size_t)k + q];
  return RC_OK;
}

const char *mem_mech_name(mem_mech_t m) {
  static const char *names[MEM_NMECH] = {"shear", "bending", "area", "volume",
                                         "int"};
  if ((int)m < 0 || m >= MEM_NMECH) return "unknown";
  return names[m];
}
