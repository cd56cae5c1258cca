/* Node-triangle repulsion for the dry packer (mem_pack.c).
 *
 * Node-node repulsion holds a node pushed at the middle of a foreign
 * triangle with at most ~2.5 kappa (its three nodes are ~0.6 l.u. away),
 * so at phi_bare ~ 0.75, where cells press on each other everywhere, a
 * node can be pushed through.  This force acts between a node and the
 * closest point of every triangle of another cell within `range`,
 *     F = kappa (d^-2 - range^-2) (x - q)/d,
 * and diverges at d -> 0 anywhere on the face, so no node passes a
 * triangle while its step is capped.  The reaction goes to the triangle's
 * nodes with the barycentric weights of q (momentum is conserved).
 * Triangles are binned by centroid in a grid of width range + the largest
 * centroid-vertex distance; one serial pass, so the forces do not depend
 * on the thread count. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_pack_faces.h"

struct mem_pack_faces_s {
  int ncell, nper, nface;
  const int *tri;
  double box[3], origin[3];
  int periodic[3];
  double range, kappa;
  int n[3];
  double w[3];
  double *cen;       /* 3 per face, all cells */
  int *head, *next;  /* grid lists */
};

rc_status mem_pack_faces_create(int ncell, int nper, int nface, const int *tri,
                                const double box[3], const double origin[3],
                                const int periodic[3], double range, double kappa,
                                mem_pack_faces_t **out) {
  *out = NULL;
  if (!(range > 0) || !(kappa > 0)) return rc_error(RC_EINPUT, "face repulsion: range and kappa must be > 0");
  mem_pack_faces_t *F = calloc(1, sizeof *F);
  if (!F) return rc_error(RC_ENOMEM, "out of memory");
  F->ncell = ncell;
  F->nper = nper;
  F->nface = nface;
  F->tri = tri;
  F->range = range;
  F->kappa = kappa;
  for (int a = 0; a < 3; a++) {
    F->box[a] = box[a];
    F->origin[a] = origin[a];
    F->periodic[a] = periodic[a];
  }
  const size_t nf = (size_t)ncell * (size_t)nface;
  F->cen = malloc(sizeof(double) * 3 * nf);
  F->next = malloc(sizeof(int) * nf);
  if (!F->cen || !F->next) {
    mem_pack_faces_free(F);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  *out = F;
  return RC_OK;
}

void mem_pack_faces_free(mem_pack_faces_t *F) {
  if (!F) return;
  free(F->cen);
  free(F->next);
  free(F->head);
  free(F);
}

/* Closest point q of triangle (a, b, c) to p, with its barycentric
 * weights (Ericson, Real-Time Collision Detection, 5.1.5). */
static void closest(const double *p, const double *a, const double *b, const double *c,
                    double q[3], double wt[3]) {
  double ab[3], ac[3], ap[3];
  for (int i = 0; i < 3; i++) {
    ab[i] = b[i] - a[i];
    ac[i] = c[i] - a[i];
    ap[i] = p[i] - a[i];
  }
#define DOT(u, v) (u[0] * v[0] + u[1] * v[1] + u[2] * v[2])
  const double d1 = DOT(ab, ap), d2 = DOT(ac, ap);
  double u = 1, v = 0, w = 0; /* weights of a, b, c */
  if (d1 <= 0 && d2 <= 0) goto done;
  double bp[3], cp[3];
  for (int i = 0; i < 3; i++) {
    bp[i] = p[i] - b[i];
    cp[i] = p[i] - c[i];
  }
  const double d3 = DOT(ab, bp), d4 = DOT(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    u = 0, v = 1, w = 0;
    goto done;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    u = 1 - t, v = t, w = 0;
    goto done;
  }
  const double d5 = DOT(ab, cp), d6 = DOT(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    u = 0, v = 0, w = 1;
    goto done;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    u = 1 - t, v = 0, w = t;
    goto done;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    u = 0, v = 1 - t, w = t;
    goto done;
  }
  {
    const double den = 1 / (va + vb + vc);
    v = vb * den;
    w = vc * den;
    u = 1 - v - w;
  }
done:
#undef DOT
  for (int i = 0; i < 3; i++) q[i] = u * a[i] + v * b[i] + w * c[i];
  wt[0] = u;
  wt[1] = v;
  wt[2] = w;
}

static int bin_of(const mem_pack_faces_t *F, const double *y, int a) {
  double s = (y[a] - F->origin[a]) / F->w[a];
  int i = (int)floor(s);
  if (F->periodic[a]) {
    i %= F->n[a];
    if (i < 0) i += F->n[a];
  } else {
    i = i < 0 ? 0 : (i >= F->n[a] ? F->n[a] - 1 : i);
  }
  return i;
}

rc_status mem_pack_faces_compute(mem_pack_faces_t *F, const double *x, double *f, long *npairs) {
  const int nper = F->nper, nface = F->nface;
  const long nf = (long)F->ncell * nface;
  /* centroids and the largest centroid-vertex distance */
  double reach = 0;
  for (int c = 0; c < F->ncell; c++) {
    const double *xc = x + 3 * (size_t)c * nper;
    for (int t = 0; t < nface; t++) {
      const int *v = F->tri + 3 * t;
      double *g = F->cen + 3 * ((size_t)c * nface + t);
      for (int a = 0; a < 3; a++) g[a] = (xc[3 * v[0] + a] + xc[3 * v[1] + a] + xc[3 * v[2] + a]) / 3;
      for (int k = 0; k < 3; k++) {
        const double *p = xc + 3 * v[k];
        const double d2 = (p[0] - g[0]) * (p[0] - g[0]) + (p[1] - g[1]) * (p[1] - g[1]) +
                          (p[2] - g[2]) * (p[2] - g[2]);
        if (d2 > reach) reach = d2;
      }
    }
  }
  const double width = F->range + sqrt(reach);
  int nb = 1;
  for (int a = 0; a < 3; a++) {
    F->n[a] = (int)floor(F->box[a] / width);
    if (F->n[a] < 1) F->n[a] = 1;
    F->w[a] = F->box[a] / F->n[a];
    nb *= F->n[a];
  }
  free(F->head);
  F->head = malloc(sizeof(int) * (size_t)nb);
  if (!F->head) return rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < nb; i++) F->head[i] = -1;
  for (long t = nf - 1; t >= 0; t--) { /* lists in increasing face order */
    const double *g = F->cen + 3 * t;
    const int b = (bin_of(F, g, 2) * F->n[1] + bin_of(F, g, 1)) * F->n[0] + bin_of(F, g, 0);
    F->next[t] = F->head[b];
    F->head[b] = (int)t;
  }
  const double r2 = F->range * F->range, cut2 = width * width, irc2 = 1 / r2;
  long pairs = 0;
  for (int c = 0; c < F->ncell; c++)
    for (int i = 0; i < nper; i++) {
      const long gi = (long)c * nper + i;
      const double *p = x + 3 * gi;
      int bi[3];
      for (int a = 0; a < 3; a++) bi[a] = bin_of(F, p, a);
      int seen[27], ns = 0;
      for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
          for (int dx = -1; dx <= 1; dx++) {
            int j[3] = {bi[0] + dx, bi[1] + dy, bi[2] + dz}, skip = 0;
            for (int a = 0; a < 3; a++) {
              if (F->periodic[a]) j[a] = (j[a] + F->n[a]) % F->n[a];
              else if (j[a] < 0 || j[a] >= F->n[a]) skip = 1;
            }
            if (skip) continue;
            const int b = (j[2] * F->n[1] + j[1]) * F->n[0] + j[0];
            int dup = 0;
            for (int s = 0; s < ns; s++) dup |= seen[s] == b;
            if (dup) continue;
            seen[ns++] = b;
            for (int t = F->head[b]; t >= 0; t = F->next[t]) {
              const int ct = t / nface;
              if (ct == c) continue;
              const double *g = F->cen + 3 * (size_t)t;
              double sh[3], d2 = 0;
              for (int a = 0; a < 3; a++) {
                const double d = g[a] - p[a];
                sh[a] = F->periodic[a] ? -F->box[a] * nearbyint(d / F->box[a]) : 0;
                const double e = d + sh[a];
                d2 += e * e;
              }
              if (d2 > cut2) continue;
              const int *v = F->tri + 3 * (t % nface);
              const double *xc = x + 3 * (size_t)ct * nper;
              double A[3], B[3], C[3], q[3], wt[3];
              for (int a = 0; a < 3; a++) {
                A[a] = xc[3 * v[0] + a] + sh[a];
                B[a] = xc[3 * v[1] + a] + sh[a];
                C[a] = xc[3 * v[2] + a] + sh[a];
              }
              closest(p, A, B, C, q, wt);
              const double r[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
              const double dd = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
              if (!(dd < r2)) continue;
              if (!(dd > 1e-24))
                return rc_error(RC_EUNSTABLE, "pack: cell %d node %d touches a triangle of cell %d",
                                c, i, ct);
              const double d = sqrt(dd), mag = F->kappa * (1 / dd - irc2) / d;
              for (int a = 0; a < 3; a++) {
                const double fa = mag * r[a];
                f[3 * gi + a] += fa;
                for (int k = 0; k < 3; k++) f[3 * ((size_t)ct * nper + v[k]) + a] -= wt[k] * fa;
              }
              pairs++;
            }
          }
    }
  if (npairs) *npairs = pairs;
  return RC_OK;
}
