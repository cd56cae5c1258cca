/* Exact triangle-triangle overlap between capsule meshes (see
 * mem_intersect.h for the contract).
 *
 * 1. Orientation predicates.  orient3d / orient2d first evaluate the
 *    determinant in double and accept its sign when it exceeds Shewchuk's
 *    a-priori error bound (Shewchuk, "Adaptive precision floating-point
 *    arithmetic and fast robust geometric predicates", DCG 18, 1997); only
 *    near-degenerate configurations (touching, coplanar) fall through to the
 *    exact evaluation with floating-point expansions (two_sum / two_prod),
 *    which is slow but rare.  The bound stays valid if the compiler fuses a
 *    multiply-add (a fused operation only removes a rounding).
 * 2. Guigue-Devillers: both triangles against the other's plane (early
 *    exits), a cyclic permutation that puts the vertex alone on its side
 *    first, then two orientation tests decide whether the two intervals on
 *    the planes' intersection line overlap.  The coplanar case is an exact
 *    2-D test: the closed triangles meet iff two edges meet or a vertex of
 *    one lies in the other.
 * 3. The cell scan: counting sort of triangles (and separately of nodes)
 *    into a uniform grid, a static OpenMP loop over bins, each unordered pair
 *    of neighbouring bins visited once. */
#include "mem_intersect.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* A grid with more bins than this gets wider bins (still correct, only more
 * candidates per bin): it bounds the memory of the bin index. */
#define ISECT_MAX_BINS ((size_t)1 << 22)

/* ---------------------------------------------------------------------- */
/* Exact arithmetic: expansions are arrays of doubles of increasing
 * magnitude, nonoverlapping, whose exact sum is the value (Shewchuk 1997).
 * Zero components are eliminated; zero itself is the 1-term {0}. */

static inline void two_sum(double a, double b, double *x, double *y) {
  const double s = a + b, bv = s - a, av = s - bv;
  *x = s;
  *y = (a - av) + (b - bv);
}

static inline void two_diff(double a, double b, double *x, double *y) {
  const double s = a - b, bv = a - s, av = s + bv;
  *x = s;
  *y = (a - av) + (bv - b);
}

/* fma() is exact for the error of a product (a correctly rounded fused
 * multiply-add, in hardware or in libm). */
static inline void two_prod(double a, double b, double *x, double *y) {
  const double p = a * b;
  *x = p;
  *y = fma(a, b, -p);
}

/* h = e + b (Shewchuk's grow_expansion_zeroelim); h may be e; h holds
 * elen + 1. */
static int grow(int elen, const double *e, double b, double *h) {
  double q = b;
  int n = 0;
  for (int i = 0; i < elen; i++) {
    double s, t;
    two_sum(q, e[i], &s, &t);
    if (t != 0.0) h[n++] = t;
    q = s;
  }
  if (q != 0.0 || n == 0) h[n++] = q;
  return n;
}

/* h += f, in place; h has room for hlen + flen.  O(hlen flen), which is
 * fine for the short expansions of a 3x3 determinant. */
static int add_into(int hlen, double *h, int flen, const double *f) {
  for (int j = 0; j < flen; j++) hlen = grow(hlen, h, f[j], h);
  return hlen;
}

/* h = b e (scale_expansion_zeroelim, with two_sum for fast_two_sum); h holds
 * 2 elen. */
static int scale(int elen, const double *e, double b, double *h) {
  double q, t;
  int n = 0;
  two_prod(e[0], b, &q, &t);
  if (t != 0.0) h[n++] = t;
  for (int i = 1; i < elen; i++) {
    double p1, p0, s;
    two_prod(e[i], b, &p1, &p0);
    two_sum(q, p0, &s, &t);
    if (t != 0.0) h[n++] = t;
    two_sum(p1, s, &q, &t);
    if (t != 0.0) h[n++] = t;
  }
  if (q != 0.0 || n == 0) h[n++] = q;
  return n;
}

/* h = e f with elen <= 16, flen <= 2; h holds 2 elen flen. */
static int mul(int elen, const double *e, int flen, const double *f, double *h) {
  double t[32];
  int n = scale(elen, e, f[0], h);
  for (int j = 1; j < flen; j++) {
    const int m = scale(elen, e, f[j], t);
    n = add_into(n, h, m, t);
  }
  return n;
}

/* a - b as an expansion of 1 or 2 terms. */
static int diff2(double a, double b, double *h) {
  double x, y;
  two_diff(a, b, &x, &y);
  if (y != 0.0) {
    h[0] = y;
    h[1] = x;
    return 2;
  }
  h[0] = x;
  return 1;
}

/* a1 b2 - a2 b1 for 2-term expansions; h holds 16. */
static int minor2(int na1, const double *a1, int nb2, const double *b2, int na2,
                  const double *a2, int nb1, const double *b1, double *h) {
  double t[8];
  int n = mul(na1, a1, nb2, b2, h);
  const int m = mul(na2, a2, nb1, b1, t);
  for (int i = 0; i < m; i++) t[i] = -t[i];
  return add_into(n, h, m, t);
}

/* The sign of det[a-d; b-d; c-d], exactly (the value's top component). */
static double orient3d_exact(const double *a, const double *b, const double *c,
                             const double *d) {
  double u[3][2], v[3][2], w[3][2];
  int nu[3], nv[3], nw[3];
  for (int k = 0; k < 3; k++) {
    nu[k] = diff2(a[k], d[k], u[k]);
    nv[k] = diff2(b[k], d[k], v[k]);
    nw[k] = diff2(c[k], d[k], w[k]);
  }
  /* det = u_x (v_y w_z - v_z w_y) + u_y (v_z w_x - v_x w_z) + u_z (v_x w_y - v_y w_x) */
  double m[3][16], t[3][64], det[192];
  int nm[3], nt[3];
  for (int k = 0; k < 3; k++) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    nm[k] = minor2(nv[i], v[i], nw[j], w[j], nv[j], v[j], nw[i], w[i], m[k]);
    nt[k] = mul(nm[k], m[k], nu[k], u[k], t[k]);
  }
  int n = 0;
  for (int i = 0; i < nt[0]; i++) det[n++] = t[0][i];
  n = add_into(n, det, nt[1], t[1]);
  n = add_into(n, det, nt[2], t[2]);
  return det[n - 1];
}

/* det[a-d; b-d; c-d]: > 0 if d lies below the plane through a, b, c seen
 * counterclockwise from above (Shewchuk's orient3d); its sign is exact. */
static double orient3d(const double *a, const double *b, const double *c,
                       const double *d) {
  static const double bound = (7.0 + 56.0 * DBL_EPSILON / 2) * DBL_EPSILON / 2;
  const double adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) +
                     cdz * (adxbdy - bdxady);
  const double perm = (fabs(bdxcdy) + fabs(cdxbdy)) * fabs(adz) +
                      (fabs(cdxady) + fabs(adxcdy)) * fabs(bdz) +
                      (fabs(adxbdy) + fabs(bdxady)) * fabs(cdz);
  const double err = bound * perm;
  if (det > err || -det > err) return det;
  return orient3d_exact(a, b, c, d);
}

/* Guigue-Devillers' orientation: ((a - c) x (b - c)) . (d - c). */
static inline int gd(const double *a, const double *b, const double *c, const double *d) {
  const double s = orient3d(a, b, d, c);
  return (s > 0) - (s < 0);
}

/* The sign of (a - c) x (b - c) in 2-D (> 0: a, b, c counterclockwise). */
static int orient2d(const double *a, const double *b, const double *c) {
  static const double bound = (3.0 + 16.0 * DBL_EPSILON / 2) * DBL_EPSILON / 2;
  const double l = (a[0] - c[0]) * (b[1] - c[1]);
  const double r = (a[1] - c[1]) * (b[0] - c[0]);
  const double det = l - r, err = bound * (fabs(l) + fabs(r));
  if (det > err) return 1;
  if (-det > err) return -1;
  double ax[2], ay[2], bx[2], by[2], h[16];
  const int nax = diff2(a[0], c[0], ax), nay = diff2(a[1], c[1], ay);
  const int nbx = diff2(b[0], c[0], bx), nby = diff2(b[1], c[1], by);
  const int n = minor2(nax, ax, nby, by, nay, ay, nbx, bx, h);
  return (h[n - 1] > 0) - (h[n - 1] < 0);
}

/* ---------------------------------------------------------------------- */
/* Coplanar triangles, projected on a coordinate plane (exact 2-D tests). */

/* c on the closed segment [a, b], given that the three are collinear. */
static int on_segment(const double *a, const double *b, const double *c) {
  for (int k = 0; k < 2; k++) {
    const double lo = a[k] < b[k] ? a[k] : b[k], hi = a[k] < b[k] ? b[k] : a[k];
    if (c[k] < lo || c[k] > hi) return 0;
  }
  return 1;
}

/* The closed segments [a, b] and [c, d] share a point. */
static int segments_meet(const double *a, const double *b, const double *c,
                         const double *d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return 1;
  if (o1 == 0 && on_segment(a, b, c)) return 1;
  if (o2 == 0 && on_segment(a, b, d)) return 1;
  if (o3 == 0 && on_segment(c, d, a)) return 1;
  if (o4 == 0 && on_segment(c, d, b)) return 1;
  return 0;
}

/* p in the closed triangle t (of either orientation, positive area). */
static int point_in_triangle(const double *p, const double *a, const double *b,
                             const double *c) {
  const int s0 = orient2d(a, b, p), s1 = orient2d(b, c, p), s2 = orient2d(c, a, p);
  const int neg = s0 < 0 || s1 < 0 || s2 < 0, pos = s0 > 0 || s1 > 0 || s2 > 0;
  return !(neg && pos);
}

static int coplanar(const double *p1, const double *q1, const double *r1,
                    const double *p2, const double *q2, const double *r2) {
  /* Drop the coordinate of the normal's largest component: the projection
   * is then one-to-one on the common plane, so it keeps the answer. */
  double u[3], v[3], nrm[3];
  for (int k = 0; k < 3; k++) {
    u[k] = q1[k] - p1[k];
    v[k] = r1[k] - p1[k];
  }
  nrm[0] = fabs(u[1] * v[2] - u[2] * v[1]);
  nrm[1] = fabs(u[2] * v[0] - u[0] * v[2]);
  nrm[2] = fabs(u[0] * v[1] - u[1] * v[0]);
  const int drop = nrm[0] >= nrm[1] && nrm[0] >= nrm[2] ? 0 : (nrm[1] >= nrm[2] ? 1 : 2);
  const int i = (drop + 1) % 3, j = (drop + 2) % 3;
  const double *src[2][3] = {{p1, q1, r1}, {p2, q2, r2}};
  double t[2][3][2];
  for (int s = 0; s < 2; s++)
    for (int a = 0; a < 3; a++) {
      t[s][a][0] = src[s][a][i];
      t[s][a][1] = src[s][a][j];
    }
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      if (segments_meet(t[0][a], t[0][(a + 1) % 3], t[1][b], t[1][(b + 1) % 3]))
        return 1;
  /* No boundary crossing: they meet only if one contains the other. */
  return point_in_triangle(t[0][0], t[1][0], t[1][1], t[1][2]) ||
         point_in_triangle(t[1][0], t[0][0], t[0][1], t[0][2]);
}

/* ---------------------------------------------------------------------- */
/* Guigue-Devillers in 3-D.  In the canonical form p1 is alone on its side
 * of plane 2 and p2 alone on its side of plane 1 (both on the positive
 * side after the permutations); the segments of the two triangles on the
 * line where the planes meet overlap iff neither of these two
 * orientations is positive. */
static int check_min_max(const double *p1, const double *q1, const double *r1,
                         const double *p2, const double *q2, const double *r2) {
  if (gd(p2, p1, q1, q2) > 0) return 0;
  if (gd(p2, r1, p1, r2) > 0) return 0;
  return 1;
}

/* Permutes T2 into the canonical form (dp2, dq2, dr2: signs of T2's
 * vertices against plane 1, already permuted along with T1). */
static int tri_tri_3d(const double *p1, const double *q1, const double *r1,
                      const double *p2, const double *q2, const double *r2, int dp2,
                      int dq2, int dr2) {
  if (dp2 > 0) {
    if (dq2 > 0) return check_min_max(p1, r1, q1, r2, p2, q2);
    if (dr2 > 0) return check_min_max(p1, r1, q1, q2, r2, p2);
    return check_min_max(p1, q1, r1, p2, q2, r2);
  }
  if (dp2 < 0) {
    if (dq2 < 0) return check_min_max(p1, q1, r1, r2, p2, q2);
    if (dr2 < 0) return check_min_max(p1, q1, r1, q2, r2, p2);
    return check_min_max(p1, r1, q1, p2, q2, r2);
  }
  if (dq2 < 0) {
    if (dr2 >= 0) return check_min_max(p1, r1, q1, q2, r2, p2);
    return check_min_max(p1, q1, r1, p2, q2, r2);
  }
  if (dq2 > 0) {
    if (dr2 > 0) return check_min_max(p1, r1, q1, p2, q2, r2);
    return check_min_max(p1, q1, r1, q2, r2, p2);
  }
  if (dr2 > 0) return check_min_max(p1, q1, r1, r2, p2, q2);
  if (dr2 < 0) return check_min_max(p1, r1, q1, r2, p2, q2);
  /* T2 in plane 1 but T1 not in plane 2: only for a zero-area triangle. */
  return coplanar(p1, q1, r1, p2, q2, r2);
}

int mem_tri_tri_intersect(const double p1[3], const double q1[3], const double r1[3],
                          const double p2[3], const double q2[3], const double r2[3]) {
  /* T1's vertices against plane 2: all strictly on one side, no contact. */
  const int dp1 = gd(p2, q2, r2, p1), dq1 = gd(p2, q2, r2, q1), dr1 = gd(p2, q2, r2, r1);
  if (dp1 * dq1 > 0 && dp1 * dr1 > 0) return 0;
  const int dp2 = gd(p1, q1, r1, p2), dq2 = gd(p1, q1, r1, q2), dr2 = gd(p1, q1, r1, r2);
  if (dp2 * dq2 > 0 && dp2 * dr2 > 0) return 0;
  /* Permute T1 so that p1 is alone on its side (swapping T2's q2, r2 flips
   * the sense so that p1's side counts as positive). */
  if (dp1 > 0) {
    if (dq1 > 0) return tri_tri_3d(r1, p1, q1, p2, r2, q2, dp2, dr2, dq2);
    if (dr1 > 0) return tri_tri_3d(q1, r1, p1, p2, r2, q2, dp2, dr2, dq2);
    return tri_tri_3d(p1, q1, r1, p2, q2, r2, dp2, dq2, dr2);
  }
  if (dp1 < 0) {
    if (dq1 < 0) return tri_tri_3d(r1, p1, q1, p2, q2, r2, dp2, dq2, dr2);
    if (dr1 < 0) return tri_tri_3d(q1, r1, p1, p2, q2, r2, dp2, dq2, dr2);
    return tri_tri_3d(p1, q1, r1, p2, r2, q2, dp2, dr2, dq2);
  }
  if (dq1 < 0) {
    if (dr1 >= 0) return tri_tri_3d(q1, r1, p1, p2, r2, q2, dp2, dr2, dq2);
    return tri_tri_3d(p1, q1, r1, p2, q2, r2, dp2, dq2, dr2);
  }
  if (dq1 > 0) {
    if (dr1 > 0) return tri_tri_3d(p1, q1, r1, p2, r2, q2, dp2, dr2, dq2);
    return tri_tri_3d(q1, r1, p1, p2, q2, r2, dp2, dq2, dr2);
  }
  if (dr1 > 0) return tri_tri_3d(r1, p1, q1, p2, q2, r2, dp2, dq2, dr2);
  if (dr1 < 0) return tri_tri_3d(r1, p1, q1, p2, r2, q2, dp2, dr2, dq2);
  return coplanar(p1, q1, r1, p2, q2, r2);
}

/* ---------------------------------------------------------------------- */
/* The cell scan. */

mem_intersect_params_t mem_intersect_params_default(void) {
  mem_intersect_params_t p;
  for (int d = 0; d < 3; d++) {
    p.box[d] = 0.0;
    p.origin[d] = 0.0;
  }
  p.periodic[0] = 1;
  p.periodic[1] = 1;
  p.periodic[2] = 0;
  p.walls = 0;
  p.wall_gap = 0.5;
  p.nthreads = 0;
  return p;
}

static void report_reset(mem_intersect_report_t *r) {
  r->intersections = 0;
  r->min_gap = INFINITY;
  r->min_wall_gap = INFINITY;
  r->wall_cell = r->wall_node = -1;
  r->wall_violations = 0;
  for (int s = 0; s < 2; s++) r->tri_cell[s] = r->tri_face[s] = r->gap_cell[s] = r->gap_node[s] = -1;
}

static const char axis_name[3] = {'x', 'y', 'z'};

static rc_status check_params(const mem_intersect_params_t *p) {
  for (int d = 0; d < 3; d++) {
    if (!(isfinite(p->box[d]) && p->box[d] > 0.0))
      return rc_error(RC_EINPUT, "mem_intersect: box length L_%c = %g must be finite and > 0",
                      axis_name[d], p->box[d]);
    if (!isfinite(p->origin[d]))
      return rc_error(RC_EINPUT, "mem_intersect: origin_%c = %g is not finite", axis_name[d],
                      p->origin[d]);
    if (p->periodic[d] != 0 && p->periodic[d] != 1)
      return rc_error(RC_EINPUT, "mem_intersect: periodic[%d] = %d must be 0 or 1", d,
                      p->periodic[d]);
  }
  if (p->walls != 0 && p->walls != 1)
    return rc_error(RC_EINPUT, "mem_intersect: walls = %d must be 0 or 1", p->walls);
  if (p->walls && p->periodic[2])
    return rc_error(RC_EINPUT,
                    "mem_intersect: walls = 1 needs a bounded z (periodic[2] = 0), "
                    "the walls are the z faces of the box");
  if (!(isfinite(p->wall_gap) && p->wall_gap >= 0.0))
    return rc_error(RC_EINPUT, "mem_intersect: wall_gap = %g must be finite and >= 0",
                    p->wall_gap);
  if (p->nthreads < 0)
    return rc_error(RC_EINPUT, "mem_intersect: nthreads = %d must be >= 0 (0: OpenMP default)",
                    p->nthreads);
  return RC_OK;
}

/* Everything about the cells except the periodic-length condition, which
 * needs the triangle extents.  Also returns the largest |coordinate|. */
static rc_status check_cells(int ncell, const int *off, const double *x, int nface,
                             const int *tri, double *maxabs) {
  if (ncell < 1) return rc_error(RC_EINPUT, "mem_intersect: ncell = %d must be >= 1", ncell);
  if (nface < 1) return rc_error(RC_EINPUT, "mem_intersect: nface = %d must be >= 1", nface);
  if (off == NULL || x == NULL || tri == NULL)
    return rc_error(RC_EINPUT, "mem_intersect: off, x and tri must not be NULL");
  if ((long long)ncell * nface > INT_MAX)
    return rc_error(RC_EINPUT, "mem_intersect: %d cells x %d triangles is more than %d",
                    ncell, nface, INT_MAX);
  int maxidx = 0;
  for (int f = 0; f < 3 * nface; f++) {
    if (tri[f] < 0)
      return rc_error(RC_EINPUT, "mem_intersect: triangle %d has node index %d < 0", f / 3,
                      tri[f]);
    if (tri[f] > maxidx) maxidx = tri[f];
  }
  if (off[0] < 0) return rc_error(RC_EINPUT, "mem_intersect: off[0] = %d must be >= 0", off[0]);
  for (int k = 0; k < ncell; k++)
    if (off[k + 1] < off[k] || off[k + 1] - off[k] <= maxidx)
      return rc_error(RC_EINPUT,
                      "mem_intersect: cell %d has off[%d] = %d, off[%d] = %d, i.e. %d nodes; "
                      "the triangles need at least %d",
                      k, k, off[k], k + 1, off[k + 1], off[k + 1] - off[k], maxidx + 1);
  double m = 0.0;
  for (int k = 0; k < ncell; k++)
    for (int i = off[k]; i < off[k + 1]; i++) {
      const double *xi = x + 3 * (size_t)i;
      if (!(isfinite(xi[0]) && isfinite(xi[1]) && isfinite(xi[2])))
        return rc_error(RC_EINPUT,
                        "mem_intersect: node %d of cell %d (global node %d) has a "
                        "non-finite position (%g, %g, %g)",
                        i - off[k], k, i, xi[0], xi[1], xi[2]);
      for (int d = 0; d < 3; d++)
        if (fabs(xi[d]) > m) m = fabs(xi[d]);
    }
  *maxabs = m;
  return RC_OK;
}

typedef struct {
  int n[3];      /* bins per direction */
  double w[3];   /* bin widths L / n */
  size_t nbin;
  int *start;    /* nbin + 1 */
} grid_t;

/* Bins of width >= want (wider if the grid would be too large). */
static rc_status grid_init(grid_t *g, const mem_intersect_params_t *p, double want) {
  double w = want > 0.0 ? want : DBL_MIN;
  for (;;) {
    size_t nb = 1;
    for (int d = 0; d < 3; d++) {
      const double q = floor(p->box[d] / w);
      g->n[d] = q < 1.0 ? 1 : (q > (double)(1 << 20) ? (1 << 20) : (int)q);
      g->w[d] = p->box[d] / g->n[d];
      nb *= (size_t)g->n[d];
      if (nb > ISECT_MAX_BINS) break;
    }
    if (nb <= ISECT_MAX_BINS) {
      g->nbin = nb;
      break;
    }
    w *= 1.25;
  }
  g->start = calloc(g->nbin + 1, sizeof(int));
  if (g->start == NULL) return rc_error(RC_ENOMEM, "mem_intersect: out of memory (grid)");
  return RC_OK;
}

/* Bin index along d of a (wrapped, in periodic directions) coordinate. */
static inline int bin_of(const grid_t *g, const mem_intersect_params_t *p, int d, double u) {
  const double t = floor((u - p->origin[d]) / g->w[d]);
  if (!(t > 0.0)) return 0;
  return t >= g->n[d] - 1 ? g->n[d] - 1 : (int)t;
}

/* The deduplicated neighbours of bin i along an axis (1 to 3 of them). */
static int axis_neighbours(int i, int n, int per, int out[3]) {
  int m = 0;
  for (int s = -1; s <= 1; s++) {
    int j = i + s;
    if (per)
      j = (j + n) % n;
    else if (j < 0 || j >= n)
      continue;
    int dup = 0;
    for (int q = 0; q < m; q++) dup |= out[q] == j;
    if (!dup) out[m++] = j;
  }
  return m;
}

/* Neighbouring bins b' >= b of bin b (each unordered pair once). */
static int bin_neighbours(const grid_t *g, const mem_intersect_params_t *p, size_t b,
                          size_t out[27]) {
  const int ix = (int)(b % (size_t)g->n[0]), iy = (int)(b / (size_t)g->n[0] % (size_t)g->n[1]),
            iz = (int)(b / ((size_t)g->n[0] * g->n[1]));
  int nx[3], ny[3], nz[3];
  const int mx = axis_neighbours(ix, g->n[0], p->periodic[0], nx);
  const int my = axis_neighbours(iy, g->n[1], p->periodic[1], ny);
  const int mz = axis_neighbours(iz, g->n[2], p->periodic[2], nz);
  int m = 0;
  for (int c = 0; c < mz; c++)
    for (int bb = 0; bb < my; bb++)
      for (int a = 0; a < mx; a++) {
        const size_t q = ((size_t)nz[c] * g->n[1] + ny[bb]) * g->n[0] + nx[a];
        if (q >= b) out[m++] = q;
      }
  return m;
}

/* A triangle in the grid: box centre wrapped into the periodic box, half
 * extents, cell and face.  The whole periods the wrap subtracted are
 * recomputed (identically) for the few pairs whose boxes overlap, which
 * keeps the record at 56 bytes. */
typedef struct {
  double c[3], h[3];
  int cell, face;
} tri_rec_t;

typedef struct {
  double u[3]; /* wrapped position */
  int cell, node;
} node_rec_t;

/* Coordinates are finite (checked), so plain comparisons will do; libm's
 * fmin/fmax are calls that handle NaN. */
static inline double min2(double a, double b) { return a < b ? a : b; }
static inline double max2(double a, double b) { return a > b ? a : b; }

static inline void tri_box(const double *x, const int *off, const int *tri, int k, int f,
                           double lo[3], double hi[3]) {
  const double *a = x + 3 * (size_t)(off[k] + tri[3 * f]);
  const double *b = x + 3 * (size_t)(off[k] + tri[3 * f + 1]);
  const double *c = x + 3 * (size_t)(off[k] + tri[3 * f + 2]);
  for (int d = 0; d < 3; d++) {
    lo[d] = min2(a[d], min2(b[d], c[d]));
    hi[d] = max2(a[d], max2(b[d], c[d]));
  }
}

/* Whole periods to subtract from u to bring it into [origin, origin + L)
 * (up to rounding; what matters is that the same u always gives the same
 * answer). */
static inline double periods(const mem_intersect_params_t *p, int d, double u) {
  return p->periodic[d] ? floor((u - p->origin[d]) / p->box[d]) : 0.0;
}

/* Box centre, half extents and wrap periods of triangle f of cell k. */
static inline void tri_wrap(const mem_intersect_params_t *p, const double *x, const int *off,
                            const int *tri, int k, int f, double c[3], double h[3],
                            double kw[3]) {
  double lo[3], hi[3];
  tri_box(x, off, tri, k, f, lo, hi);
  for (int d = 0; d < 3; d++) {
    const double cd = 0.5 * (lo[d] + hi[d]);
    kw[d] = periods(p, d, cd);
    c[d] = cd - kw[d] * p->box[d];
    h[d] = 0.5 * (hi[d] - lo[d]);
  }
}

static void tri_record(const mem_intersect_params_t *p, const double *x, const int *off,
                       const int *tri, int k, int f, tri_rec_t *t) {
  double kw[3];
  tri_wrap(p, x, off, tri, k, f, t->c, t->h, kw);
  t->cell = k;
  t->face = f;
}

/* Lexicographic (a0, a1, a2, a3) < (b0, ...). */
static int key_less(const int *a, const int *b) {
  for (int i = 0; i < 4; i++)
    if (a[i] != b[i]) return a[i] < b[i];
  return 0;
}

typedef struct {
  long count;
  int key[4]; /* cell_a, face_a, cell_b, face_b of the first pair; INT_MAX if none */
} tri_acc_t;

/* The exact test of a candidate pair: a = the lower cell, b shifted by m
 * whole periods (m = 0 leaves its coordinates untouched). */
static int pair_hits(const mem_intersect_params_t *p, const double *x, const int *off,
                     const int *tri, const tri_rec_t *a, const tri_rec_t *b, const double m[3]) {
  const double *va[3];
  double vb[3][3];
  for (int v = 0; v < 3; v++) {
    va[v] = x + 3 * (size_t)(off[a->cell] + tri[3 * a->face + v]);
    const double *xb = x + 3 * (size_t)(off[b->cell] + tri[3 * b->face + v]);
    for (int d = 0; d < 3; d++) vb[v][d] = m[d] != 0.0 ? xb[d] + m[d] * p->box[d] : xb[d];
  }
  return mem_tri_tri_intersect(va[0], va[1], va[2], vb[0], vb[1], vb[2]);
}

/* All candidate pairs of triangle i (in bin b) with the triangles after it
 * in its own bin and all those of the neighbouring bins b' > b. */
static void tri_pairs_of(const mem_intersect_params_t *p, const double *x, const int *off,
                         const int *tri, const grid_t *g, const tri_rec_t *rec, size_t b,
                         const size_t *nb, int nnb, int i, double slack, tri_acc_t *acc) {
  const tri_rec_t *ti = rec + i;
  for (int q = 0; q < nnb; q++) {
    const int j0 = nb[q] == b ? i + 1 : g->start[nb[q]], j1 = g->start[nb[q] + 1];
    for (int j = j0; j < j1; j++) {
      const tri_rec_t *tj = rec + j;
      if (tj->cell == ti->cell) continue;
      double n[3];
      int apart = 0;
      for (int d = 0; d < 3 && !apart; d++) {
        double dd = tj->c[d] - ti->c[d];
        n[d] = 0.0;
        if (p->periodic[d]) {
          if (dd > 0.5 * p->box[d]) {
            dd -= p->box[d];
            n[d] = 1.0;
          } else if (dd < -0.5 * p->box[d]) {
            dd += p->box[d];
            n[d] = -1.0;
          }
        }
        apart = fabs(dd) > ti->h[d] + tj->h[d] + slack;
      }
      if (apart) continue;
      /* tj's image nearest ti, in ti's own frame: shift by (k_i - k_j - n) L. */
      const int i_first = ti->cell < tj->cell;
      const tri_rec_t *a = i_first ? ti : tj, *bb = i_first ? tj : ti;
      double m[3], ki[3], kj[3], cw[3], hw[3];
      tri_wrap(p, x, off, tri, ti->cell, ti->face, cw, hw, ki);
      tri_wrap(p, x, off, tri, tj->cell, tj->face, cw, hw, kj);
      for (int d = 0; d < 3; d++) {
        const double mij = ki[d] - kj[d] - n[d];
        m[d] = i_first ? mij : -mij;
      }
      if (!pair_hits(p, x, off, tri, a, bb, m)) continue;
      acc->count++;
      const int key[4] = {a->cell, a->face, bb->cell, bb->face};
      if (key_less(key, acc->key))
        for (int s = 0; s < 4; s++) acc->key[s] = key[s];
    }
  }
}

typedef struct {
  double d2;
  int key[4]; /* cell_a, node_a, cell_b, node_b; INT_MAX if none */
} gap_acc_t;

static void gap_pairs_of(const mem_intersect_params_t *p, const grid_t *g,
                         const node_rec_t *rec, size_t b, const size_t *nb, int nnb, int i,
                         gap_acc_t *acc) {
  const node_rec_t *ni = rec + i;
  for (int q = 0; q < nnb; q++) {
    const int j0 = nb[q] == b ? i + 1 : g->start[nb[q]], j1 = g->start[nb[q] + 1];
    for (int j = j0; j < j1; j++) {
      const node_rec_t *nj = rec + j;
      if (nj->cell == ni->cell) continue;
      /* The same arithmetic whichever node comes first: a is the lower cell. */
      const node_rec_t *a = ni->cell < nj->cell ? ni : nj, *c = ni->cell < nj->cell ? nj : ni;
      double d2 = 0.0;
      for (int d = 0; d < 3; d++) {
        double dd = c->u[d] - a->u[d];
        if (p->periodic[d]) {
          if (dd > 0.5 * p->box[d])
            dd -= p->box[d];
          else if (dd < -0.5 * p->box[d])
            dd += p->box[d];
        }
        d2 += dd * dd;
      }
      const int key[4] = {a->cell, a->node, c->cell, c->node};
      if (d2 < acc->d2 || (d2 == acc->d2 && key_less(key, acc->key))) {
        acc->d2 = d2;
        for (int s = 0; s < 4; s++) acc->key[s] = key[s];
      }
    }
  }
}

/* Counting sort of n items into g by their bin (given in bin[]): g->start
 * becomes the prefix sums, order[] the items by bin (stable). */
static rc_status bin_sort(grid_t *g, int n, const int *bin, int *order) {
  int *cur = malloc(g->nbin * sizeof(int));
  if (cur == NULL) return rc_error(RC_ENOMEM, "mem_intersect: out of memory (bins)");
  for (int t = 0; t < n; t++) g->start[bin[t] + 1]++;
  for (size_t c = 0; c < g->nbin; c++) {
    g->start[c + 1] += g->start[c];
    cur[c] = g->start[c];
  }
  for (int t = 0; t < n; t++) order[cur[bin[t]]++] = t;
  free(cur);
  return RC_OK;
}

static int thread_count(const mem_intersect_params_t *p) {
#ifdef _OPENMP
  return p->nthreads > 0 ? p->nthreads : omp_get_max_threads();
#else
  (void)p;
  return 1;
#endif
}

static inline int thread_id(void) {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

/* The largest extent of a triangle's bounding box along any axis. */
static double max_extent(int ncell, const int *off, const double *x, int nface, const int *tri,
                         int nthr) {
  double ext = 0.0;
  const int nt = ncell * nface;
  (void)nthr;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nthr) reduction(max : ext)
#endif
  for (int t = 0; t < nt; t++) {
    double lo[3], hi[3];
    tri_box(x, off, tri, t / nface, t % nface, lo, hi);
    for (int d = 0; d < 3; d++) ext = max2(ext, hi[d] - lo[d]);
  }
  return ext;
}

static rc_status scan_triangles(const mem_intersect_params_t *p, int ncell, const int *off,
                                const double *x, int nface, const int *tri, double maxabs,
                                double ext, int nthr, mem_intersect_report_t *r) {
  const int nt = ncell * nface;
  /* Rounding of the wrapped centres and of the shifts: a few ulps of the
   * largest coordinate; the box test is made that much more generous so
   * that it never drops a pair the exact test would accept. */
  double lmax = 0.0;
  for (int d = 0; d < 3; d++) lmax = max2(lmax, fabs(p->origin[d]) + p->box[d]);
  const double slack = 64.0 * DBL_EPSILON * (1.0 + maxabs + lmax);

  /* Boxes that overlap (within slack) have centres within ext + slack per
   * axis; the margin keeps the binning's own rounding harmless. */
  const double want = (ext + slack) * (1.0 + 1e-9) + 4.0 * slack;
  for (int d = 0; d < 3; d++)
    if (p->periodic[d] && p->box[d] < 2.0 * want)
      return rc_error(RC_EINPUT,
                      "mem_intersect: periodic L_%c = %g is less than twice the largest "
                      "triangle extent %g: a triangle pair could meet in two images",
                      axis_name[d], p->box[d], ext);

  grid_t g;
  RC_TRY(grid_init(&g, p, want));
  int *bin = calloc((size_t)nt, sizeof(int)), *order = malloc((size_t)nt * sizeof(int));
  tri_rec_t *rec = malloc((size_t)nt * sizeof(tri_rec_t));
  tri_acc_t *acc = malloc((size_t)nthr * sizeof(tri_acc_t));
  rc_status rc = RC_OK;
  if (bin == NULL || order == NULL || rec == NULL || acc == NULL) {
    rc = rc_error(RC_ENOMEM, "mem_intersect: out of memory (%d triangles)", nt);
    goto done;
  }
  /* The records are computed twice (for the bin, then in sorted order),
   * identically, rather than moved: both passes are parallel. */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nthr)
#endif
  for (int t = 0; t < nt; t++) {
    tri_rec_t tr;
    tri_record(p, x, off, tri, t / nface, t % nface, &tr);
    const int bx = bin_of(&g, p, 0, tr.c[0]), by = bin_of(&g, p, 1, tr.c[1]),
              bz = bin_of(&g, p, 2, tr.c[2]);
    bin[t] = (int)(((size_t)bz * g.n[1] + by) * g.n[0] + bx);
  }
  if ((rc = bin_sort(&g, nt, bin, order)) != RC_OK) goto done;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nthr)
#endif
  for (int s = 0; s < nt; s++) {
    const int t = order[s];
    tri_record(p, x, off, tri, t / nface, t % nface, rec + s);
  }
  for (int t = 0; t < nthr; t++) {
    acc[t].count = 0;
    for (int s = 0; s < 4; s++) acc[t].key[s] = INT_MAX;
  }
  const long nbin = (long)g.nbin;
#ifdef _OPENMP
#pragma omp parallel num_threads(nthr)
#endif
  {
    tri_acc_t loc;
    loc.count = 0;
    for (int s = 0; s < 4; s++) loc.key[s] = INT_MAX;
#ifdef _OPENMP
#pragma omp for schedule(static, 64)
#endif
    for (long b = 0; b < nbin; b++) {
      if (g.start[b] == g.start[b + 1]) continue;
      size_t nb[27];
      const int nnb = bin_neighbours(&g, p, (size_t)b, nb);
      for (int i = g.start[b]; i < g.start[b + 1]; i++)
        tri_pairs_of(p, x, off, tri, &g, rec, (size_t)b, nb, nnb, i, slack, &loc);
    }
    acc[thread_id()] = loc;
  }
  int first[4] = {INT_MAX, INT_MAX, INT_MAX, INT_MAX};
  for (int t = 0; t < nthr; t++) {
    r->intersections += acc[t].count;
    if (key_less(acc[t].key, first))
      for (int q = 0; q < 4; q++) first[q] = acc[t].key[q];
  }
  if (r->intersections > 0) {
    r->tri_cell[0] = first[0];
    r->tri_face[0] = first[1];
    r->tri_cell[1] = first[2];
    r->tri_face[1] = first[3];
  }
done:
  free(bin);
  free(order);
  free(rec);
  free(acc);
  free(g.start);
  return rc;
}

/* Bin width of the node grid: the gap is exact below it. */
#define ISECT_GAP_WIDTH 1.5

static rc_status scan_gap(const mem_intersect_params_t *p, int ncell, const int *off,
                          const double *x, double ext, int nthr, mem_intersect_report_t *r) {
  grid_t g;
  RC_TRY(grid_init(&g, p, fmax(ISECT_GAP_WIDTH, ext)));
  const int n0 = off[0], nn = off[ncell] - off[0];
  int *bin = calloc((size_t)nn, sizeof(int)), *order = malloc((size_t)nn * sizeof(int));
  node_rec_t *rec = malloc((size_t)nn * sizeof(node_rec_t));
  gap_acc_t *acc = malloc((size_t)nthr * sizeof(gap_acc_t));
  int *cell_of = malloc((size_t)nn * sizeof(int));
  rc_status rc = RC_OK;
  if (bin == NULL || order == NULL || rec == NULL || acc == NULL || cell_of == NULL) {
    rc = rc_error(RC_ENOMEM, "mem_intersect: out of memory (%d nodes)", nn);
    goto done;
  }
  for (int k = 0; k < ncell; k++)
    for (int i = off[k]; i < off[k + 1]; i++) cell_of[i - n0] = k;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nthr)
#endif
  for (int i = 0; i < nn; i++) {
    const double *xi = x + 3 * (size_t)(n0 + i);
    int bb[3];
    for (int d = 0; d < 3; d++) bb[d] = bin_of(&g, p, d, xi[d] - periods(p, d, xi[d]) * p->box[d]);
    bin[i] = (int)(((size_t)bb[2] * g.n[1] + bb[1]) * g.n[0] + bb[0]);
  }
  if ((rc = bin_sort(&g, nn, bin, order)) != RC_OK) goto done;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nthr)
#endif
  for (int s = 0; s < nn; s++) {
    const int i = order[s], k = cell_of[i];
    const double *xi = x + 3 * (size_t)(n0 + i);
    for (int d = 0; d < 3; d++) rec[s].u[d] = xi[d] - periods(p, d, xi[d]) * p->box[d];
    rec[s].cell = k;
    rec[s].node = n0 + i - off[k];
  }
  for (int t = 0; t < nthr; t++) {
    acc[t].d2 = INFINITY;
    for (int s = 0; s < 4; s++) acc[t].key[s] = INT_MAX;
  }
  const long nbin = (long)g.nbin;
#ifdef _OPENMP
#pragma omp parallel num_threads(nthr)
#endif
  {
    gap_acc_t loc;
    loc.d2 = INFINITY;
    for (int s = 0; s < 4; s++) loc.key[s] = INT_MAX;
#ifdef _OPENMP
#pragma omp for schedule(static, 64)
#endif
    for (long b = 0; b < nbin; b++) {
      if (g.start[b] == g.start[b + 1]) continue;
      size_t nb[27];
      const int nnb = bin_neighbours(&g, p, (size_t)b, nb);
      for (int i = g.start[b]; i < g.start[b + 1]; i++)
        gap_pairs_of(p, &g, rec, (size_t)b, nb, nnb, i, &loc);
    }
    acc[thread_id()] = loc;
  }
  gap_acc_t best = acc[0];
  for (int t = 1; t < nthr; t++)
    if (acc[t].d2 < best.d2 || (acc[t].d2 == best.d2 && key_less(acc[t].key, best.key)))
      best = acc[t];
  /* Every pair closer than the narrowest bin along a direction with more
   * bins than a neighbourhood spans has been seen (less a hair for the
   * rounding of the bin index); along the other directions all pairs are. */
  double reach = INFINITY;
  for (int d = 0; d < 3; d++)
    if (g.n[d] > (p->periodic[d] ? 3 : 2)) reach = fmin(reach, g.w[d] * (1.0 - 1e-9));
  const double dmin = sqrt(best.d2);
  if (best.key[0] != INT_MAX && dmin <= reach) {
    r->min_gap = dmin;
    r->gap_cell[0] = best.key[0];
    r->gap_node[0] = best.key[1];
    r->gap_cell[1] = best.key[2];
    r->gap_node[1] = best.key[3];
  } else {
    r->min_gap = reach; /* a lower bound (mem_intersect.h) */
  }
done:
  free(bin);
  free(order);
  free(rec);
  free(acc);
  free(cell_of);
  free(g.start);
  return rc;
}

static void scan_walls(const mem_intersect_params_t *p, int ncell, const int *off,
                       const double *x, mem_intersect_report_t *r) {
  const double zlo = p->origin[2], zhi = p->origin[2] + p->box[2];
  for (int k = 0; k < ncell; k++)
    for (int i = off[k]; i < off[k + 1]; i++) {
      const double z = x[3 * (size_t)i + 2];
      const double d = min2(z - zlo, zhi - z);
      if (d < p->wall_gap) r->wall_violations++;
      if (d < r->min_wall_gap) { /* strict: the lowest cell, then node, wins ties */
        r->min_wall_gap = d;
        r->wall_cell = k;
        r->wall_node = i - off[k];
      }
    }
}

rc_status mem_intersect_cells(const mem_intersect_params_t *p, int ncell, const int *off,
                              const double *x, int nface, const int *tri,
                              mem_intersect_report_t *r) {
  if (r == NULL) return rc_error(RC_EINPUT, "mem_intersect: report is NULL");
  report_reset(r);
  if (p == NULL) return rc_error(RC_EINPUT, "mem_intersect: params is NULL");
  RC_TRY(check_params(p));
  double maxabs = 0.0;
  RC_TRY(check_cells(ncell, off, x, nface, tri, &maxabs));
  const int nthr = thread_count(p);
  rc_status rc = RC_OK;
  if (ncell > 1) {
    const double ext = max_extent(ncell, off, x, nface, tri, nthr);
    rc = scan_triangles(p, ncell, off, x, nface, tri, maxabs, ext, nthr, r);
    if (rc == RC_OK) rc = scan_gap(p, ncell, off, x, ext, nthr, r);
  }
  if (rc == RC_OK && p->walls) scan_walls(p, ncell, off, x, r);
  if (rc != RC_OK) report_reset(r);
  return rc;
}
