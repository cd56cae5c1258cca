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
 *
 * Cost: a search of all triangles near every node costs ~10 times a
 * packer iteration of a dense box (~80 candidates per node).  So the
 * search builds a Verlet list of (node, triangle) candidates whose
 * centroid lies within range + reach + skin (reach: the largest
 * centroid-vertex distance), kept until some node has moved more than
 * skin/4 since (a node-centroid distance and the reach each change by at
 * most twice the largest displacement); each call then visits only the
 * candidates.  Nodes are split among threads in contiguous blocks; each
 * thread adds to its own nodes and records the reactions, which are added
 * afterwards in node order, so the forces do not depend on the thread
 * count. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "mem_pack_faces.h"

#define SKIN 0.4

typedef struct { /* one thread's candidates and reactions */
  long *cand;    /* global face index per candidate, node by node */
  long ncand, capc;
  long *start;   /* candidates of node n0 + k: cand[start[k] .. start[k + 1]) */
  double *react; /* 4 per reaction: global node index, force */
  long nreact, capr;
  long bad_node, bad_face; /* the first node that touches a triangle, or -1 */
} worker_t;

struct mem_pack_faces_s {
  int ncell, nper, nface;
  const int *tri;
  double box[3], origin[3];
  int periodic[3];
  double range, kappa;
  int n[3];
  double w[3];
  long nnode, nf;
  double *cen;       /* 3 per face, all cells */
  double *nrm;       /* 4 per face: unit normal (0 if degenerate), own reach */
  double *xlist;     /* positions when the list was built */
  int *bstart, *bface; /* faces sorted by bin: bface[bstart[b] .. bstart[b + 1]) */
  int nbins, have_list, nthr;
  long rebuilds;
  worker_t *wk;
};

/* The thread's block of nodes [*n0, *n1). */
static void block(const mem_pack_faces_t *F, int t, long *n0, long *n1) {
  *n0 = F->nnode * t / F->nthr;
  *n1 = F->nnode * (t + 1) / F->nthr;
}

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
  F->nnode = (long)ncell * nper;
  F->nf = (long)ncell * nface;
  F->nthr = omp_get_max_threads();
  F->cen = malloc(sizeof(double) * 3 * (size_t)F->nf);
  F->nrm = malloc(sizeof(double) * 4 * (size_t)F->nf);
  F->xlist = malloc(sizeof(double) * 3 * (size_t)F->nnode);
  F->bface = malloc(sizeof(int) * (size_t)F->nf);
  F->wk = calloc((size_t)F->nthr, sizeof(worker_t));
  int fail = !F->cen || !F->nrm || !F->xlist || !F->bface || !F->wk;
  for (int t = 0; t < F->nthr && !fail; t++) { /* the node blocks are fixed */
    long n0, n1;
    block(F, t, &n0, &n1);
    F->wk[t].start = malloc(sizeof(long) * (size_t)(n1 - n0 + 1));
    fail = !F->wk[t].start;
  }
  if (fail) {
    mem_pack_faces_free(F);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  *out = F;
  return RC_OK;
}

void mem_pack_faces_free(mem_pack_faces_t *F) {
  if (!F) return;
  if (F->wk)
    for (int t = 0; t < F->nthr; t++) {
      free(F->wk[t].cand);
      free(F->wk[t].start);
      free(F->wk[t].react);
    }
  free(F->wk);
  free(F->cen);
  free(F->nrm);
  free(F->xlist);
  free(F->bstart);
  free(F->bface);
  free(F);
}

long mem_pack_faces_rebuilds(const mem_pack_faces_t *F) { return F ? F->rebuilds : 0; }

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

/* Face centroids at x; returns the largest centroid-vertex distance. */
/* Centroids, unit normals and each face's reach (largest centroid-vertex
 * distance) at x; returns the largest reach. */
static double centroids(mem_pack_faces_t *F, const double *x) {
  const int nper = F->nper, nface = F->nface;
  double reach2 = 0;
#pragma omp parallel for schedule(static) reduction(max : reach2)
  for (long t = 0; t < F->nf; t++) {
    const int *v = F->tri + 3 * (t % nface);
    const double *xc = x + 3 * (size_t)(t / nface) * nper;
    const double *A = xc + 3 * v[0], *B = xc + 3 * v[1], *C = xc + 3 * v[2];
    double *g = F->cen + 3 * t, *n = F->nrm + 4 * t;
    for (int a = 0; a < 3; a++) g[a] = (A[a] + B[a] + C[a]) / 3;
    double own2 = 0;
    for (int k = 0; k < 3; k++) {
      const double *p = xc + 3 * v[k];
      const double d2 = (p[0] - g[0]) * (p[0] - g[0]) + (p[1] - g[1]) * (p[1] - g[1]) +
                        (p[2] - g[2]) * (p[2] - g[2]);
      if (d2 > own2) own2 = d2;
    }
    const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]},
                 w[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    const double cl = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    for (int a = 0; a < 3; a++) n[a] = cl > 0 ? c[a] / cl : 0;
    n[3] = sqrt(own2);
    if (own2 > reach2) reach2 = own2;
  }
  return sqrt(reach2);
}

static int push(long **a, long *n, long *cap, long v) {
  if (*n == *cap) {
    const long c = *cap ? 2 * *cap : 4096;
    long *b = realloc(*a, sizeof(long) * (size_t)c);
    if (!b) return -1;
    *a = b;
    *cap = c;
  }
  (*a)[(*n)++] = v;
  return 0;
}

/* The Verlet list: faces binned by centroid (counting sort, in face order
 * inside a bin), then every node's foreign faces within range + reach +
 * skin of it. */
static rc_status build_list(mem_pack_faces_t *F, const double *x, double reach) {
  const int nface = F->nface;
  const double width = F->range + reach + SKIN;
  int nb = 1;
  for (int a = 0; a < 3; a++) {
    F->n[a] = (int)floor(F->box[a] / width);
    if (F->n[a] < 1) F->n[a] = 1;
    F->w[a] = F->box[a] / F->n[a];
    nb *= F->n[a];
  }
  if (nb != F->nbins) {
    free(F->bstart);
    F->bstart = malloc(sizeof(int) * (size_t)(nb + 1));
    if (!F->bstart) return rc_error(RC_ENOMEM, "out of memory");
    F->nbins = nb;
  }
  int *bin = malloc(sizeof(int) * (size_t)F->nf);
  if (!bin) return rc_error(RC_ENOMEM, "out of memory");
  memset(F->bstart, 0, sizeof(int) * (size_t)(nb + 1));
  for (long t = 0; t < F->nf; t++) {
    const double *g = F->cen + 3 * t;
    bin[t] = (bin_of(F, g, 2) * F->n[1] + bin_of(F, g, 1)) * F->n[0] + bin_of(F, g, 0);
    F->bstart[bin[t] + 1]++;
  }
  for (int b = 0; b < nb; b++) F->bstart[b + 1] += F->bstart[b];
  for (long t = 0; t < F->nf; t++) F->bface[F->bstart[bin[t]]++] = (int)t;
  for (int b = nb; b > 0; b--) F->bstart[b] = F->bstart[b - 1];
  F->bstart[0] = 0;
  free(bin);
  const double cut2 = width * width;
  int oom = 0;
#pragma omp parallel num_threads(F->nthr)
  {
    const int th = omp_get_thread_num();
    worker_t *W = F->wk + th;
    long n0, n1;
    block(F, th, &n0, &n1);
    W->ncand = 0;
    int fail = 0;
    for (long gi = n0; gi < n1 && !fail; gi++) {
      W->start[gi - n0] = W->ncand;
      const int c = (int)(gi / F->nper);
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
            for (int k = F->bstart[b]; k < F->bstart[b + 1] && !fail; k++) {
              const long t = F->bface[k];
              if (t / nface == c) continue;
              const double *g = F->cen + 3 * t;
              double d2 = 0;
              for (int a = 0; a < 3; a++) {
                double e = g[a] - p[a];
                if (F->periodic[a]) e -= F->box[a] * nearbyint(e / F->box[a]);
                d2 += e * e;
              }
              if (d2 <= cut2) fail = push(&W->cand, &W->ncand, &W->capc, t);
            }
          }
    }
    W->start[n1 - n0] = W->ncand;
    if (fail) {
#pragma omp atomic write
      oom = 1;
    }
  }
  if (oom) return rc_error(RC_ENOMEM, "out of memory");
  memcpy(F->xlist, x, sizeof(double) * 3 * (size_t)F->nnode);
  F->have_list = 1;
  F->rebuilds++;
  return RC_OK;
}

/* The largest node displacement since the list was built. */
static double moved(const mem_pack_faces_t *F, const double *x) {
  double m2 = 0;
#pragma omp parallel for schedule(static) reduction(max : m2)
  for (long i = 0; i < F->nnode; i++) {
    double d2 = 0;
    for (int a = 0; a < 3; a++) {
      const double d = x[3 * i + a] - F->xlist[3 * i + a];
      d2 += d * d;
    }
    if (d2 > m2) m2 = d2;
  }
  return sqrt(m2);
}

static int push_reaction(worker_t *W, long node, const double fa[3]) {
  if (W->nreact + 4 > W->capr) {
    const long c = W->capr ? 2 * W->capr : 16384;
    double *b = realloc(W->react, sizeof(double) * (size_t)c);
    if (!b) return -1;
    W->react = b;
    W->capr = c;
  }
  double *r = W->react + W->nreact;
  r[0] = (double)node;
  r[1] = fa[0];
  r[2] = fa[1];
  r[3] = fa[2];
  W->nreact += 4;
  return 0;
}

rc_status mem_pack_faces_compute(mem_pack_faces_t *F, const double *x, double *f, long *npairs) {
  const int nper = F->nper, nface = F->nface;
  const double reach = centroids(F, x);
  if (!F->have_list || 4 * moved(F, x) > SKIN) RC_TRY(build_list(F, x, reach));
  const double r2 = F->range * F->range, irc2 = 1 / r2, cut = F->range + reach,
               cut2 = cut * cut;
  long pairs = 0;
  int oom = 0;
#pragma omp parallel num_threads(F->nthr) reduction(+ : pairs)
  {
    const int th = omp_get_thread_num();
    worker_t *W = F->wk + th;
    long n0, n1;
    block(F, th, &n0, &n1);
    W->nreact = 0;
    W->bad_node = W->bad_face = -1;
    for (long gi = n0; gi < n1 && W->bad_node < 0; gi++) {
      const double *p = x + 3 * gi;
      double fi[3] = {0, 0, 0};
      for (long k = W->start[gi - n0]; k < W->start[gi - n0 + 1]; k++) {
        const long t = W->cand[k];
        const double *g = F->cen + 3 * t;
        double sh[3], d2 = 0;
        for (int a = 0; a < 3; a++) {
          const double d = g[a] - p[a];
          sh[a] = F->periodic[a] ? -F->box[a] * nearbyint(d / F->box[a]) : 0;
          const double e = d + sh[a];
          d2 += e * e;
        }
        if (d2 > cut2) continue;
        /* cheap rejections before the closest point: the face's own
         * reach, and its plane (the face is no nearer than its plane);
         * the margin keeps rounding from rejecting a pair in range */
        const double *n = F->nrm + 4 * t, rt = F->range + n[3];
        if (d2 > rt * rt) continue;
        const double hp = n[0] * (g[0] + sh[0] - p[0]) + n[1] * (g[1] + sh[1] - p[1]) +
                          n[2] * (g[2] + sh[2] - p[2]);
        if (fabs(hp) > F->range * (1 + 1e-9)) continue;
        const long ct = t / nface;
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
        if (!(dd > 1e-24)) {
          W->bad_node = gi;
          W->bad_face = t;
          break;
        }
        const double d = sqrt(dd), mag = F->kappa * (1 / dd - irc2) / d;
        const double fa[3] = {mag * r[0], mag * r[1], mag * r[2]};
        for (int a = 0; a < 3; a++) fi[a] += fa[a];
        for (int kk = 0; kk < 3; kk++) {
          const double fr[3] = {-wt[kk] * fa[0], -wt[kk] * fa[1], -wt[kk] * fa[2]};
          if (push_reaction(W, ct * nper + v[kk], fr)) {
#pragma omp atomic write
            oom = 1;
          }
        }
        pairs++;
      }
      for (int a = 0; a < 3; a++) f[3 * gi + a] += fi[a];
    }
  }
  if (oom) return rc_error(RC_ENOMEM, "out of memory");
  for (int th = 0; th < F->nthr; th++) /* in node order, whatever the thread count */
    if (F->wk[th].bad_node >= 0) {
      const worker_t *W = F->wk + th;
      return rc_error(RC_EUNSTABLE, "pack: cell %ld node %ld touches a triangle of cell %ld",
                      W->bad_node / nper, W->bad_node % nper, W->bad_face / nface);
    }
  for (int th = 0; th < F->nthr; th++) {
    const worker_t *W = F->wk + th;
    for (long k = 0; k < W->nreact; k += 4) {
      double *fj = f + 3 * (long)W->react[k];
      fj[0] += W->react[k + 1];
      fj[1] += W->react[k + 2];
      fj[2] += W->react[k + 3];
    }
  }
  if (npairs) *npairs = pairs;
  return RC_OK;
}
