/* Statistics of a packing: phi(z) in slabs and the orientation order. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_pack.h"
#include "mem_shape.h"

enum { POLY_MAX = 8 };

/* Sutherland-Hodgman: keeps the part of polygon p (n vertices) with
 * sign * (z - z0) >= 0; returns the new vertex count. */
static int clip(const double (*p)[3], int n, double z0, double sign, double (*out)[3]) {
  int m = 0;
  for (int i = 0; i < n; i++) {
    const double *a = p[i], *b = p[(i + 1) % n];
    const double da = sign * (a[2] - z0), db = sign * (b[2] - z0);
    if (da >= 0) memcpy(out[m++], a, sizeof(double) * 3);
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      for (int c = 0; c < 3; c++) out[m][c] = a[c] + t * (b[c] - a[c]);
      out[m][2] = z0; /* exactly on the plane */
      m++;
    }
  }
  return m;
}

/* int x n_x dA over a planar polygon (fan from vertex 0). */
static double flux_x(const double (*p)[3], int n) {
  double s = 0;
  for (int i = 1; i + 1 < n; i++) {
    const double *a = p[0], *b = p[i], *c = p[i + 1];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double nx = u[1] * v[2] - u[2] * v[1]; /* twice the area times n_x */
    s += 0.5 * nx * (a[0] + b[0] + c[0]) / 3;
  }
  return s;
}

rc_status mem_pack_phi_profile(int ncell, int nper, const double *x, int nface,
                               const int *tri, const double box[3], double z_lo,
                               double dz, int nslab, double *phi) {
  if (ncell < 0 || nper < 1 || nface < 1 || !(dz > 0) || nslab < 1)
    return rc_error(RC_EINPUT, "phi profile: bad arguments");
  for (int i = 0; i < nslab; i++) phi[i] = 0;
  for (int c = 0; c < ncell; c++) {
    const double *xc = x + 3 * (size_t)c * (size_t)nper;
    for (int f = 0; f < nface; f++) {
      double t[3][3], zmin = INFINITY, zmax = -INFINITY;
      for (int v = 0; v < 3; v++) {
        memcpy(t[v], xc + 3 * tri[3 * f + v], sizeof(double) * 3);
        zmin = fmin(zmin, t[v][2]);
        zmax = fmax(zmax, t[v][2]);
      }
      const long i0 = (long)floor((zmin - z_lo) / dz), i1 = (long)floor((zmax - z_lo) / dz);
      for (long i = i0; i <= i1; i++) {
        double a[POLY_MAX][3], b[POLY_MAX][3];
        const double z1 = z_lo + (double)i * dz;
        int n = clip((const double(*)[3])t, 3, z1, +1, a);
        n = clip((const double(*)[3])a, n, z1 + dz, -1, b);
        if (n < 3) continue;
        /* slabs beyond the range wrap (periodic z); with walls none is */
        const long w = ((i % nslab) + nslab) % nslab;
        phi[w] += flux_x((const double(*)[3])b, n);
      }
    }
  }
  const double vslab = box[0] * box[1] * dz;
  for (int i = 0; i < nslab; i++) phi[i] /= vslab;
  return RC_OK;
}

rc_status mem_pack_order(int ncell, int nper, const double *x, int nface, const int *tri,
                         double S[3]) {
  S[0] = S[1] = S[2] = 0;
  if (ncell < 1) return RC_OK;
  for (int c = 0; c < ncell; c++) {
    mem_shape_t sh;
    RC_TRY(mem_shape_compute(nper, x + 3 * (size_t)c * (size_t)nper, nface, tri, NULL, NULL, &sh));
    for (int e = 0; e < 3; e++) {
      const double ne = sh.rot[3 * e + 2]; /* column 2: the smallest semi-axis */
      S[e] += 1.5 * ne * ne - 0.5;
    }
  }
  for (int e = 0; e < 3; e++) S[e] /= ncell;
  return RC_OK;
}
