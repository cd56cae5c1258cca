/* Exact triangle-triangle overlap (mem_intersect): the predicate on
 * hand-made cases (separated, crossing, touching at a vertex, edge on edge,
 * coplanar, piercing, 1e-17 either side of a face), against an
 * independent edge-against-triangle test on integer coordinates (full of
 * degeneracies, where plain double arithmetic is exact) and on vertices
 * exactly on, or one grid step off, the other plane (where it is not; the
 * truth from 128-bit integers); capsule pairs
 * 0.2 l.u. apart, 0.1 l.u. into each other and a single node pushed through
 * a foreign triangle with every node-node distance above 0.5; periodic
 * images across the x boundary; the wall check; identical reports for 1, 2
 * and 3 threads and the brute-force double loop on random sphere packings;
 * bad input; a timing print for a lattice of RBCs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mem_intersect.h"
#include "mem_mesh.h"
#include "rc_test.h"

/* splitmix64: deterministic, portable. */
static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;
static double urand(void) {
  unsigned long long z = (rng_state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---------------------------------------------------------------------- */
/* Reference predicate: two closed triangles of positive area meet iff an
 * edge of one meets the other (where the two intervals on the planes' common
 * line overlap, an end of the overlap is an end of one interval, a point on
 * that triangle's boundary; coplanar: crossing boundaries or containment,
 * where the inner triangle's edges lie in the outer).  Plain double
 * arithmetic: exact for the small integer coordinates it is used with. */

static double o3(const double *a, const double *b, const double *c, const double *d) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; k++) {
    u[k] = a[k] - d[k];
    v[k] = b[k] - d[k];
    w[k] = c[k] - d[k];
  }
  return u[0] * (v[1] * w[2] - v[2] * w[1]) + u[1] * (v[2] * w[0] - v[0] * w[2]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

static int sgn(double v) { return (v > 0) - (v < 0); }

static double o2(const double *a, const double *b, const double *c) {
  return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
}

static int on_seg2(const double *a, const double *b, const double *c) {
  for (int k = 0; k < 2; k++)
    if (c[k] < fmin(a[k], b[k]) || c[k] > fmax(a[k], b[k])) return 0;
  return 1;
}

static int seg_seg2(const double *a, const double *b, const double *c, const double *d) {
  const int s1 = sgn(o2(a, b, c)), s2 = sgn(o2(a, b, d)), s3 = sgn(o2(c, d, a)),
            s4 = sgn(o2(c, d, b));
  if (s1 * s2 < 0 && s3 * s4 < 0) return 1;
  return (s1 == 0 && on_seg2(a, b, c)) || (s2 == 0 && on_seg2(a, b, d)) ||
         (s3 == 0 && on_seg2(c, d, a)) || (s4 == 0 && on_seg2(c, d, b));
}

/* Closed segment [a, b] against closed triangle (p, q, r). */
static int seg_tri(const double *a, const double *b, const double *p, const double *q,
                   const double *r) {
  const int sa = sgn(o3(p, q, r, a)), sb = sgn(o3(p, q, r, b));
  if (sa * sb > 0) return 0;
  if (sa == 0 && sb == 0) { /* in the plane: 2-D, dropping the normal's largest axis */
    double n[3], u[3], v[3];
    for (int k = 0; k < 3; k++) {
      u[k] = q[k] - p[k];
      v[k] = r[k] - p[k];
    }
    n[0] = fabs(u[1] * v[2] - u[2] * v[1]);
    n[1] = fabs(u[2] * v[0] - u[0] * v[2]);
    n[2] = fabs(u[0] * v[1] - u[1] * v[0]);
    const int drop = n[0] >= n[1] && n[0] >= n[2] ? 0 : (n[1] >= n[2] ? 1 : 2);
    const int i = (drop + 1) % 3, j = (drop + 2) % 3;
    const double A[2] = {a[i], a[j]}, B[2] = {b[i], b[j]}, P[2] = {p[i], p[j]},
                 Q[2] = {q[i], q[j]}, R[2] = {r[i], r[j]};
    if (seg_seg2(A, B, P, Q) || seg_seg2(A, B, Q, R) || seg_seg2(A, B, R, P)) return 1;
    const int t0 = sgn(o2(P, Q, A)), t1 = sgn(o2(Q, R, A)), t2 = sgn(o2(R, P, A));
    return !((t0 < 0 || t1 < 0 || t2 < 0) && (t0 > 0 || t1 > 0 || t2 > 0));
  }
  /* The line ab crosses the plane inside [a, b]: inside the triangle iff the
   * three orientations have no two opposite signs. */
  const int t0 = sgn(o3(a, b, p, q)), t1 = sgn(o3(a, b, q, r)), t2 = sgn(o3(a, b, r, p));
  return !((t0 < 0 || t1 < 0 || t2 < 0) && (t0 > 0 || t1 > 0 || t2 > 0));
}

static int tri_ref(const double *t1[3], const double *t2[3]) {
  for (int e = 0; e < 3; e++) {
    if (seg_tri(t1[e], t1[(e + 1) % 3], t2[0], t2[1], t2[2])) return 1;
    if (seg_tri(t2[e], t2[(e + 1) % 3], t1[0], t1[1], t1[2])) return 1;
  }
  return 0;
}

static int zero_area(const double *a, const double *b, const double *c) {
  double u[3], v[3];
  for (int k = 0; k < 3; k++) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
  }
  return u[1] * v[2] - u[2] * v[1] == 0 && u[2] * v[0] - u[0] * v[2] == 0 &&
         u[0] * v[1] - u[1] * v[0] == 0;
}

/* The predicate must not depend on the order of vertices or triangles. */
static int tt_all_orders(const double *a[3], const double *b[3], int *consistent) {
  static const int perm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  const int ref = mem_tri_tri_intersect(a[0], a[1], a[2], b[0], b[1], b[2]);
  *consistent = 1;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      const int *P = perm[i], *Q = perm[j];
      if (mem_tri_tri_intersect(a[P[0]], a[P[1]], a[P[2]], b[Q[0]], b[Q[1]], b[Q[2]]) != ref ||
          mem_tri_tri_intersect(b[Q[0]], b[Q[1]], b[Q[2]], a[P[0]], a[P[1]], a[P[2]]) != ref)
        *consistent = 0;
    }
  return ref;
}

static void case_tt(const char *what, const double b0[3], const double b1[3],
                    const double b2[3], int expect) {
  static const double A0[3] = {0, 0, 0}, A1[3] = {1, 0, 0}, A2[3] = {0, 1, 0};
  const double *a[3] = {A0, A1, A2}, *b[3] = {b0, b1, b2};
  int consistent;
  const int got = tt_all_orders(a, b, &consistent);
  CHECK(got == expect, "%s: got %d, expected %d", what, got, expect);
  CHECK(consistent, "%s: the answer depends on vertex or triangle order", what);
}

/* Exact orientation of integer points (|coordinates| < 2^38, so every
 * product fits in 128 bits): the sign of det[a-d; b-d; c-d]. */
__extension__ typedef __int128 i128;
static int side128(const long long *a, const long long *b, const long long *c,
                   const long long *d) {
  i128 u[3], v[3], w[3];
  for (int k = 0; k < 3; k++) {
    u[k] = a[k] - d[k];
    v[k] = b[k] - d[k];
    w[k] = c[k] - d[k];
  }
  const i128 det = u[0] * (v[1] * w[2] - v[2] * w[1]) + u[1] * (v[2] * w[0] - v[0] * w[2]) +
                   u[2] * (v[0] * w[1] - v[1] * w[0]);
  return (det > 0) - (det < 0);
}

static long long irand(long long lo, long long hi) {
  return lo + (long long)(urand() * (double)(hi - lo));
}

/* A vertex exactly on the other triangle's plane (its centroid, with
 * coordinates of 38 bits so that products of differences round in double)
 * or one grid step off it: the answer hangs on a determinant that plain
 * double arithmetic gets wrong; the exact sign comes from 128-bit integers. */
static void test_near_coplanar(void) {
  const double s = 0x1p-38;
  long n = 0, bad = 0, naive_wrong = 0;
  for (int it = 0; it < 20000; it++) {
    long long A[3], B[3], C[3], P[3], Q1[3], Q2[3];
    for (int k = 0; k < 3; k++) {
      const long long u = irand(-(1LL << 34), 1LL << 34), v = irand(-(1LL << 34), 1LL << 34);
      A[k] = irand(0, 1LL << 36);
      B[k] = A[k] + 3 * u;
      C[k] = A[k] + 3 * v;
      P[k] = A[k] + u + v; /* the centroid, exactly on the plane */
    }
    if (it % 2) { /* one grid step off the plane, to either side */
      const int k = (int)(urand() * 3);
      P[k] += urand() < 0.5 ? -1 : 1;
    }
    int sq;
    do {
      for (int k = 0; k < 3; k++) {
        Q1[k] = P[k] + irand(-(1LL << 34), 1LL << 34);
        Q2[k] = P[k] + irand(-(1LL << 34), 1LL << 34);
      }
      sq = side128(A, B, C, Q1);
    } while (sq == 0 || side128(A, B, C, Q2) != sq);
    const int sp = side128(A, B, C, P);
    /* P near the centroid, Q1 and Q2 strictly on one side: T2 meets T1 iff
     * P is on the plane or across it. */
    const int expect = sp * sq <= 0;
    double a[3], b[3], c[3], pp[3], q1[3], q2[3];
    for (int k = 0; k < 3; k++) {
      a[k] = (double)A[k] * s;
      b[k] = (double)B[k] * s;
      c[k] = (double)C[k] * s;
      pp[k] = (double)P[k] * s;
      q1[k] = (double)Q1[k] * s;
      q2[k] = (double)Q2[k] * s;
    }
    naive_wrong += sgn(o3(a, b, c, pp)) != sp;
    n++;
    const int got1 = mem_tri_tri_intersect(a, b, c, pp, q1, q2);
    const int got2 = mem_tri_tri_intersect(q2, pp, q1, b, c, a);
    if (got1 != expect || got2 != expect) bad++;
  }
  printf("  near-coplanar pairs: %ld, plain double orientation wrong in %ld, %ld mismatches\n", n,
         naive_wrong, bad);
  CHECK(bad == 0, "%ld of %ld near-coplanar pairs decided wrongly", bad, n);
  CHECK(naive_wrong > n / 10, "the sample defeats plain double arithmetic (%ld of %ld)",
        naive_wrong, n);
}

static void test_predicate(void) {
  /* T = (0,0,0), (1,0,0), (0,1,0) against: */
  case_tt("separated (parallel, 1 above)", (double[3]){0, 0, 1}, (double[3]){1, 0, 1},
          (double[3]){0, 1, 1}, 0);
  case_tt("separated (beside, same height)", (double[3]){2, 2, -1}, (double[3]){3, 2, 1},
          (double[3]){2, 3, 0}, 0);
  case_tt("crossing (plane x = 0.25)", (double[3]){0.25, -1, -1}, (double[3]){0.25, -1, 1},
          (double[3]){0.25, 0.5, 0}, 1);
  case_tt("touching at a shared vertex", (double[3]){0, 0, 0}, (double[3]){-1, 0, 0.5},
          (double[3]){0, -1, 0.5}, 1);
  case_tt("vertex on the face", (double[3]){0.25, 0.25, 0}, (double[3]){1, 1, 1},
          (double[3]){0, 1, 1}, 1);
  case_tt("vertex 1e-17 above the face", (double[3]){0.25, 0.25, 1e-17}, (double[3]){1, 1, 1},
          (double[3]){0, 1, 1}, 0);
  case_tt("vertex 1e-17 below the face", (double[3]){0.25, 0.25, -1e-17}, (double[3]){1, 1, 1},
          (double[3]){0, 1, 1}, 1);
  /* An edge of the second crosses the hypotenuse at (0.5, 0.5, 0); the rest
   * of it meets z = 0 on x = y beyond the hypotenuse. */
  case_tt("edge on edge", (double[3]){0.7, 0.7, -0.4}, (double[3]){0.3, 0.3, 0.4},
          (double[3]){1.5, 1.5, 0.4}, 1);
  case_tt("edge 1e-12 beside the edge", (double[3]){0.7 + 1e-12, 0.7, -0.4},
          (double[3]){0.3 + 1e-12, 0.3, 0.4}, (double[3]){1.5 + 1e-12, 1.5, 0.4}, 0);
  case_tt("edge 1e-12 across the edge", (double[3]){0.7 - 1e-12, 0.7, -0.4},
          (double[3]){0.3 - 1e-12, 0.3, 0.4}, (double[3]){1.5 - 1e-12, 1.5, 0.4}, 1);
  case_tt("collinear edges overlapping", (double[3]){0.5, 0, 0}, (double[3]){2, 0, 0},
          (double[3]){1, 0, 1}, 1);
  case_tt("coplanar overlapping", (double[3]){0.2, 0.2, 0}, (double[3]){1, 0.2, 0},
          (double[3]){0.2, 1, 0}, 1);
  case_tt("coplanar, contained", (double[3]){0.1, 0.1, 0}, (double[3]){0.2, 0.1, 0},
          (double[3]){0.1, 0.2, 0}, 1);
  case_tt("coplanar, containing", (double[3]){-1, -1, 0}, (double[3]){3, -1, 0},
          (double[3]){-1, 3, 0}, 1);
  case_tt("coplanar, vertex on the hypotenuse", (double[3]){0.5, 0.5, 0}, (double[3]){1, 1, 0},
          (double[3]){0.5, 1, 0}, 1);
  case_tt("coplanar disjoint", (double[3]){0.6, 0.6, 0}, (double[3]){1, 0.6, 0},
          (double[3]){0.6, 1, 0}, 0);
  case_tt("piercing through the middle", (double[3]){0.25, 0.25, -1}, (double[3]){0.3, 0.25, 1},
          (double[3]){0.25, 0.3, 1}, 1);

  /* Integer coordinates in {-2..2}^3, scaled by 1/8 and offset by 1000 (both
   * exact): coplanar pairs, shared vertices and edges, vertices on edges,
   * everything the filter cannot decide.  The reference is exact there. */
  long n = 0, hits = 0, bad = 0, coplanar = 0;
  for (int it = 0; it < 100000; it++) {
    double v[6][3];
    const double off = it % 2 ? 1000.0 : 0.0;
    for (int i = 0; i < 6; i++)
      for (int k = 0; k < 3; k++) v[i][k] = off + 0.125 * (double)((int)(urand() * 5.0) - 2);
    if (zero_area(v[0], v[1], v[2]) || zero_area(v[3], v[4], v[5])) continue;
    const double *a[3] = {v[0], v[1], v[2]}, *b[3] = {v[3], v[4], v[5]};
    const int ref = tri_ref(a, b), got = mem_tri_tri_intersect(v[0], v[1], v[2], v[3], v[4], v[5]);
    coplanar += o3(v[0], v[1], v[2], v[3]) == 0 && o3(v[0], v[1], v[2], v[4]) == 0 &&
                o3(v[0], v[1], v[2], v[5]) == 0;
    n++;
    hits += ref;
    if (got != ref) {
      if (bad < 5)
        printf("  mismatch: (%g %g %g) (%g %g %g) (%g %g %g) | (%g %g %g) (%g %g %g) (%g %g %g): "
               "got %d, reference %d\n",
               v[0][0], v[0][1], v[0][2], v[1][0], v[1][1], v[1][2], v[2][0], v[2][1], v[2][2],
               v[3][0], v[3][1], v[3][2], v[4][0], v[4][1], v[4][2], v[5][0], v[5][1], v[5][2],
               got, ref);
      bad++;
    }
  }
  printf("  integer-grid pairs: %ld (%ld meet, %ld coplanar), %ld mismatches\n", n, hits,
         coplanar, bad);
  CHECK(bad == 0, "%ld of %ld degenerate pairs differ from the reference", bad, n);
  CHECK(hits > n / 10 && hits < n - n / 10 && coplanar > 100,
        "the sample exercises both answers and the coplanar case (%ld, %ld)", hits, coplanar);

  /* General position (random doubles): the reference rounds, but a wrong
   * sign there needs a pair within ~1e-15 of touching. */
  bad = 0;
  hits = 0;
  for (int it = 0; it < 50000; it++) {
    double v[6][3];
    for (int i = 0; i < 6; i++)
      for (int k = 0; k < 3; k++) v[i][k] = urand() + (i >= 3 ? 0.4 : 0.0);
    const double *a[3] = {v[0], v[1], v[2]}, *b[3] = {v[3], v[4], v[5]};
    const int ref = tri_ref(a, b);
    hits += ref;
    bad += mem_tri_tri_intersect(v[0], v[1], v[2], v[3], v[4], v[5]) != ref;
  }
  printf("  random pairs: 50000 (%ld meet), %ld mismatches\n", hits, bad);
  CHECK(bad == 0, "%ld random pairs differ from the reference", bad);
}

/* ---------------------------------------------------------------------- */
/* Cells: copies of one mesh, each rotated (3x3, row-major) and moved. */

typedef struct {
  int ncell, nper, nface;
  int *off;
  double *x;
  const int *tri;
} cells_t;

static cells_t cells_alloc(const mem_mesh_t *m, int ncell) {
  cells_t c;
  c.ncell = ncell;
  c.nper = mem_mesh_nnodes(m);
  c.nface = mem_mesh_nfaces(m);
  c.tri = mem_mesh_triangles(m);
  c.off = malloc((size_t)(ncell + 1) * sizeof(int));
  c.x = malloc((size_t)ncell * c.nper * 3 * sizeof(double));
  for (int k = 0; k <= ncell; k++) c.off[k] = k * c.nper;
  return c;
}

static void cells_free(cells_t *c) {
  free(c->off);
  free(c->x);
}

static const double ID[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
/* Cyclic permutation x <- z, y <- x, z <- y: a rotation taking the mesh's
 * poles (z) to the x axis. */
static const double POLES_X[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};

static void place(cells_t *c, const mem_mesh_t *m, int k, const double R[9],
                  double cx, double cy, double cz) {
  const double *x0 = mem_mesh_reference_positions(m);
  const double ctr[3] = {cx, cy, cz};
  for (int i = 0; i < c->nper; i++) {
    double *xi = c->x + 3 * (size_t)(k * c->nper + i);
    for (int a = 0; a < 3; a++)
      xi[a] = R[3 * a] * x0[3 * i] + R[3 * a + 1] * x0[3 * i + 1] + R[3 * a + 2] * x0[3 * i + 2] +
              ctr[a];
  }
}

static void random_rotation(double R[9]) {
  double q[4], n = 0;
  do {
    n = 0;
    for (int i = 0; i < 4; i++) {
      q[i] = 2 * urand() - 1;
      n += q[i] * q[i];
    }
  } while (n > 1 || n < 1e-3);
  for (int i = 0; i < 4; i++) q[i] /= sqrt(n);
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double M[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                       2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                       2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  memcpy(R, M, sizeof M);
}

static mem_mesh_t *make_mesh(mem_shape_kind shape, double radius, int sub) {
  mem_mesh_params_t mp = mem_mesh_params_default();
  mp.shape = shape;
  mp.radius = radius;
  mp.subdivision = sub;
  mem_mesh_t *m = NULL;
  CHECK(mem_mesh_create(&mp, &m) == RC_OK, "mesh: %s", rc_last_error());
  return m;
}

static mem_intersect_report_t scan(const mem_intersect_params_t *p, const cells_t *c,
                                   const char *what) {
  mem_intersect_report_t r;
  const rc_status s = mem_intersect_cells(p, c->ncell, c->off, c->x, c->nface, c->tri, &r);
  CHECK(s == RC_OK, "%s: %s", what, rc_last_error());
  return r;
}

static int reports_equal(const mem_intersect_report_t *a, const mem_intersect_report_t *b) {
  return a->intersections == b->intersections && a->tri_cell[0] == b->tri_cell[0] &&
         a->tri_cell[1] == b->tri_cell[1] && a->tri_face[0] == b->tri_face[0] &&
         a->tri_face[1] == b->tri_face[1] && a->min_gap == b->min_gap &&
         a->gap_cell[0] == b->gap_cell[0] && a->gap_cell[1] == b->gap_cell[1] &&
         a->gap_node[0] == b->gap_node[0] && a->gap_node[1] == b->gap_node[1] &&
         (a->min_wall_gap == b->min_wall_gap ||
          (isinf(a->min_wall_gap) && isinf(b->min_wall_gap))) &&
         a->wall_cell == b->wall_cell && a->wall_node == b->wall_node &&
         a->wall_violations == b->wall_violations;
}

/* ---------------------------------------------------------------------- */

static void test_sphere_pairs(void) {
  mem_mesh_t *m = make_mesh(MEM_SHAPE_SPHERE, 4.0, 6);
  cells_t c = cells_alloc(m, 2);
  mem_intersect_params_t p = mem_intersect_params_default();
  for (int d = 0; d < 3; d++) {
    p.box[d] = 40;
    p.origin[d] = -20;
  }
  /* Stacked along z, pole on pole: the meshes lie inside their spheres, so
   * 2r + 0.2 apart they are >= 0.2 apart (exactly 0.2 at the poles). */
  place(&c, m, 0, ID, 0, 0, 0);
  place(&c, m, 1, ID, 0, 0, 8.2);
  mem_intersect_report_t r = scan(&p, &c, "spheres 0.2 apart");
  CHECK(r.intersections == 0, "spheres 0.2 apart: %ld intersections", r.intersections);
  CHECK(r.tri_cell[0] == -1 && r.tri_face[1] == -1, "no pair named");
  CHECK_ABS(r.min_gap, 0.2, 1e-9, "min gap of spheres 0.2 apart (poles)");
  CHECK(r.gap_cell[0] == 0 && r.gap_cell[1] == 1, "gap cells %d %d", r.gap_cell[0], r.gap_cell[1]);
  CHECK(isinf(r.min_wall_gap) && r.wall_cell == -1 && r.wall_violations == 0,
        "no walls, no wall report");
  /* 0.1 l.u. into each other: B's pole is inside A (A's faces are >= 3.97
   * from its centre), so B's connected surface crosses A's. */
  place(&c, m, 1, ID, 0, 0, 7.9);
  r = scan(&p, &c, "spheres 0.1 into each other");
  printf("  spheres r = 4 (720 faces) 0.1 into each other: %ld intersecting pairs, first "
         "(%d,%d)-(%d,%d)\n",
         r.intersections, r.tri_cell[0], r.tri_face[0], r.tri_cell[1], r.tri_face[1]);
  CHECK(r.intersections > 0, "spheres 0.1 into each other: no intersection found");
  CHECK(r.tri_cell[0] == 0 && r.tri_cell[1] == 1 && r.tri_face[0] >= 0 && r.tri_face[1] >= 0,
        "first pair (%d,%d)-(%d,%d)", r.tri_cell[0], r.tri_face[0], r.tri_cell[1], r.tri_face[1]);
  {
    const int *t = c.tri;
    const double *x = c.x;
    const int fa = r.tri_face[0], fb = r.tri_face[1];
    CHECK(mem_tri_tri_intersect(x + 3 * t[3 * fa], x + 3 * t[3 * fa + 1], x + 3 * t[3 * fa + 2],
                                x + 3 * (c.nper + t[3 * fb]), x + 3 * (c.nper + t[3 * fb + 1]),
                                x + 3 * (c.nper + t[3 * fb + 2])),
          "the reported first pair intersects");
  }
  cells_free(&c);
  mem_mesh_free(m);
}

/* Two RBCs stacked face to face, rims 0.7 l.u. apart; one node of the upper
 * one pushed 0.05 l.u. through the middle of a large, flat triangle on the
 * lower one's rim (every node-node distance stays above 0.5 l.u.). */
static void test_rbc_push_through(void) {
  mem_mesh_t *m = make_mesh(MEM_SHAPE_RBC, 9.0, 9);
  cells_t c = cells_alloc(m, 2);
  const double *x0 = mem_mesh_reference_positions(m);
  double tmax = 0;
  for (int i = 0; i < c.nper; i++) tmax = fmax(tmax, x0[3 * i + 2]);
  const double H = 2 * tmax + 0.7;
  mem_intersect_params_t p = mem_intersect_params_default();
  for (int d = 0; d < 3; d++) {
    p.box[d] = 60;
    p.origin[d] = -30;
  }
  place(&c, m, 0, ID, 0, 0, 0);
  place(&c, m, 1, ID, 0, 0, H);
  mem_intersect_report_t r = scan(&p, &c, "RBCs rim to rim");
  CHECK(r.intersections == 0, "RBCs 0.7 apart: %ld intersections", r.intersections);
  CHECK(r.min_gap > 0.6, "RBCs 0.7 apart: min gap %g", r.min_gap);

  /* The lower cell's upward rim triangle whose centroid is farthest from
   * its own vertices. */
  int best = -1;
  double best_d = 0, cen[3] = {0, 0, 0}, nrm[3] = {0, 0, 0};
  for (int f = 0; f < c.nface; f++) {
    const double *a = x0 + 3 * c.tri[3 * f], *b = x0 + 3 * c.tri[3 * f + 1],
                 *e = x0 + 3 * c.tri[3 * f + 2];
    double u[3], v[3], n[3], g[3];
    for (int k = 0; k < 3; k++) {
      u[k] = b[k] - a[k];
      v[k] = e[k] - a[k];
      g[k] = (a[k] + b[k] + e[k]) / 3;
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    const double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (n[2] / nn < 0.99 || g[2] < tmax - 0.15) continue;
    double dmin = INFINITY;
    const double *vs[3] = {a, b, e};
    for (int q = 0; q < 3; q++)
      dmin = fmin(dmin, sqrt((vs[q][0] - g[0]) * (vs[q][0] - g[0]) +
                             (vs[q][1] - g[1]) * (vs[q][1] - g[1]) +
                             (vs[q][2] - g[2]) * (vs[q][2] - g[2])));
    if (dmin > best_d) {
      best_d = dmin;
      best = f;
      for (int k = 0; k < 3; k++) {
        cen[k] = g[k];
        nrm[k] = n[k] / nn;
      }
    }
  }
  CHECK(best >= 0 && best_d > 0.55, "a rim triangle with centroid-vertex distance %g", best_d);
  /* The upper cell's bottom node nearest to above that centroid. */
  int node = -1;
  double nd = INFINITY;
  for (int i = 0; i < c.nper; i++) {
    const double *xi = c.x + 3 * (size_t)(c.nper + i);
    if (xi[2] > H) continue;
    const double d = hypot(xi[0] - cen[0], xi[1] - cen[1]);
    if (d < nd) {
      nd = d;
      node = i;
    }
  }
  double *xn = c.x + 3 * (size_t)(c.nper + node);
  const double keep[3] = {xn[0], xn[1], xn[2]};
  /* 0.05 above the triangle: close, but nothing crosses. */
  for (int k = 0; k < 3; k++) xn[k] = cen[k] + 0.05 * nrm[k];
  r = scan(&p, &c, "node 0.05 above a foreign triangle");
  CHECK(r.intersections == 0, "node 0.05 above the triangle: %ld intersections", r.intersections);
  /* 0.05 through it. */
  for (int k = 0; k < 3; k++) xn[k] = cen[k] - 0.05 * nrm[k];
  r = scan(&p, &c, "node pushed through a foreign triangle");
  printf("  RBC node pushed through face %d (centroid-vertex %.3f): %ld intersecting pairs, "
         "min node gap %.3f (cells %d/%d, nodes %d/%d)\n",
         best, best_d, r.intersections, r.min_gap, r.gap_cell[0], r.gap_cell[1], r.gap_node[0],
         r.gap_node[1]);
  CHECK(r.intersections > 0, "node pushed through a triangle: no intersection found");
  CHECK(r.min_gap > 0.5, "node distances stay above 0.5 (%g), so they alone would miss it",
        r.min_gap);
  CHECK(r.tri_cell[0] == 0 && r.tri_cell[1] == 1, "first pair between cells %d and %d",
        r.tri_cell[0], r.tri_cell[1]);
  for (int k = 0; k < 3; k++) xn[k] = keep[k];
  cells_free(&c);
  mem_mesh_free(m);
}

static void test_periodic(void) {
  mem_mesh_t *m = make_mesh(MEM_SHAPE_SPHERE, 4.0, 6);
  cells_t c = cells_alloc(m, 2);
  mem_intersect_params_t p = mem_intersect_params_default();
  for (int d = 0; d < 3; d++) p.box[d] = 30;
  /* The reference: poles along x, 0.1 into each other mid-box. */
  place(&c, m, 0, POLES_X, 10, 15, 15);
  place(&c, m, 1, POLES_X, 17.9, 15, 15);
  const mem_intersect_report_t r0 = scan(&p, &c, "overlap mid-box");
  CHECK(r0.intersections > 0, "overlap mid-box: none found");
  /* The same pair, shifted by a whole box length of x. */
  place(&c, m, 1, POLES_X, 17.9 + 30, 15, 15);
  mem_intersect_report_t r = scan(&p, &c, "one cell shifted by +L_x");
  CHECK(r.intersections == r0.intersections, "one cell shifted by +L_x: %ld vs %ld",
        r.intersections, r0.intersections);
  CHECK_ABS(r.min_gap, r0.min_gap, 1e-12, "min gap, one cell shifted by +L_x");
  /* Across the x boundary: A's pole at x = 30 = L_x, B straddling it (in
   * either image). */
  const double xb[3] = {26 + 7.9, 26 + 7.9 - 30, 26 + 7.9 + 60};
  for (int s = 0; s < 3; s++) {
    place(&c, m, 0, POLES_X, 26, 15, 15);
    place(&c, m, 1, POLES_X, xb[s], 15, 15);
    r = scan(&p, &c, "overlap across the x boundary");
    CHECK(r.intersections == r0.intersections,
          "overlap across the x boundary (B at x = %g): %ld intersections, %ld mid-box", xb[s],
          r.intersections, r0.intersections);
    place(&c, m, 1, POLES_X, xb[s] + 0.3, 15, 15);
    r = scan(&p, &c, "apart across the x boundary");
    CHECK(r.intersections == 0, "0.2 apart across the x boundary (B at x = %g): %ld", xb[s] + 0.3,
          r.intersections);
    CHECK_ABS(r.min_gap, 0.2, 1e-9, "min gap across the x boundary");
  }
  /* Not periodic in x: the image across the boundary does not count. */
  p.periodic[0] = 0;
  place(&c, m, 1, POLES_X, xb[1], 15, 15);
  r = scan(&p, &c, "bounded x");
  CHECK(r.intersections == 0, "bounded x: the periodic image must not count (%ld)",
        r.intersections);
  cells_free(&c);
  mem_mesh_free(m);
}

static void test_walls(void) {
  mem_mesh_t *m = make_mesh(MEM_SHAPE_SPHERE, 4.0, 6);
  cells_t c = cells_alloc(m, 2);
  mem_intersect_params_t p = mem_intersect_params_default();
  for (int d = 0; d < 3; d++) p.box[d] = 20;
  p.walls = 1;
  p.wall_gap = 0.5;
  /* cell 0's bottom pole (node) 0.3 above z = 0; cell 1 mid-box. */
  place(&c, m, 0, ID, 5, 5, 4.3);
  place(&c, m, 1, ID, 15, 15, 10);
  mem_intersect_report_t r = scan(&p, &c, "0.3 from the wall");
  CHECK(r.wall_violations > 0, "0.3 from the wall, wall_gap 0.5: no violation");
  CHECK_ABS(r.min_wall_gap, 0.3, 1e-9, "min wall gap");
  CHECK(r.wall_cell == 0 && r.wall_node >= 0, "wall cell %d node %d", r.wall_cell, r.wall_node);
  const double *xw = c.x + 3 * (size_t)(r.wall_cell * c.nper + r.wall_node);
  CHECK_ABS(xw[2], 0.3, 1e-9, "the named node is the one 0.3 from the wall");
  place(&c, m, 0, ID, 5, 5, 4.6);
  r = scan(&p, &c, "0.6 from the wall");
  CHECK(r.wall_violations == 0, "0.6 from the wall: %ld violations", r.wall_violations);
  CHECK_ABS(r.min_wall_gap, 0.6, 1e-9, "min wall gap 0.6");
  /* cell 1 through the top wall (z = 20) by 0.1: negative distance. */
  place(&c, m, 1, ID, 15, 15, 16.1);
  r = scan(&p, &c, "through the top wall");
  CHECK(r.wall_violations > 0 && r.wall_cell == 1, "through the top wall: %ld violations, cell %d",
        r.wall_violations, r.wall_cell);
  CHECK_ABS(r.min_wall_gap, -0.1, 1e-9, "min wall gap beyond the wall");
  /* Walls with a periodic z are a contradiction. */
  p.periodic[2] = 1;
  mem_intersect_report_t rb;
  CHECK(mem_intersect_cells(&p, c.ncell, c.off, c.x, c.nface, c.tri, &rb) == RC_EINPUT,
        "walls with periodic z must be refused");
  cells_free(&c);
  mem_mesh_free(m);
}

/* Brute force: every triangle pair of different cells, the second shifted
 * to its image nearest the first (by bounding-box centres), as the scan. */
static void brute(const mem_intersect_params_t *p, const cells_t *c, long *count, int first[4],
                  double *gap) {
  *count = 0;
  for (int s = 0; s < 4; s++) first[s] = -1;
  for (int k = 0; k < c->ncell; k++)
    for (int l = k + 1; l < c->ncell; l++)
      for (int f = 0; f < c->nface; f++)
        for (int g = 0; g < c->nface; g++) {
          const double *a[3], *b0[3];
          double b[3][3], ca[3], cb[3];
          for (int v = 0; v < 3; v++) {
            a[v] = c->x + 3 * (size_t)(c->off[k] + c->tri[3 * f + v]);
            b0[v] = c->x + 3 * (size_t)(c->off[l] + c->tri[3 * g + v]);
          }
          for (int d = 0; d < 3; d++) {
            ca[d] = 0.5 * (fmin(a[0][d], fmin(a[1][d], a[2][d])) +
                           fmax(a[0][d], fmax(a[1][d], a[2][d])));
            cb[d] = 0.5 * (fmin(b0[0][d], fmin(b0[1][d], b0[2][d])) +
                           fmax(b0[0][d], fmax(b0[1][d], b0[2][d])));
            const double sh = p->periodic[d] ? -round((cb[d] - ca[d]) / p->box[d]) : 0.0;
            for (int v = 0; v < 3; v++)
              b[v][d] = sh != 0.0 ? b0[v][d] + sh * p->box[d] : b0[v][d];
          }
          if (mem_tri_tri_intersect(a[0], a[1], a[2], b[0], b[1], b[2])) {
            /* the first in the order (cell, face, other cell, other face) */
            const int key[4] = {k, f, l, g};
            int less = *count == 0;
            for (int s = 0; s < 4 && !less; s++) {
              if (key[s] != first[s]) {
                less = key[s] < first[s];
                break;
              }
            }
            if (less) memcpy(first, key, sizeof key);
            (*count)++;
          }
        }
  double g2 = INFINITY;
  for (int i = 0; i < c->off[c->ncell]; i++)
    for (int j = i + 1; j < c->off[c->ncell]; j++) {
      if (i / c->nper == j / c->nper) continue;
      double d2 = 0;
      for (int d = 0; d < 3; d++) {
        double dd = c->x[3 * j + d] - c->x[3 * i + d];
        if (p->periodic[d]) dd -= p->box[d] * round(dd / p->box[d]);
        d2 += dd * dd;
      }
      g2 = fmin(g2, d2);
    }
  *gap = sqrt(g2);
}

static void test_threads_and_brute(void) {
  mem_mesh_t *m = make_mesh(MEM_SHAPE_SPHERE, 2.0, 3);
  cells_t c = cells_alloc(m, 8);
  mem_intersect_params_t p = mem_intersect_params_default();
  for (int d = 0; d < 3; d++) p.box[d] = 11;
  long total = 0;
  for (int conf = 0; conf < 8; conf++) {
    for (int k = 0; k < c.ncell; k++) {
      double R[9];
      random_rotation(R);
      /* any image in x, y: some cells far outside the box, some straddling */
      const double cx = 11 * urand() + 11 * (double)((int)(urand() * 3) - 1);
      const double cy = 11 * urand() + 11 * (double)((int)(urand() * 3) - 1);
      place(&c, m, k, R, cx, cy, 2.5 + 6 * urand());
    }
    mem_intersect_report_t rt[3];
    for (int t = 0; t < 3; t++) {
      p.nthreads = t + 1;
      rt[t] = scan(&p, &c, "random spheres");
    }
    CHECK(reports_equal(&rt[0], &rt[1]) && reports_equal(&rt[0], &rt[2]),
          "config %d: reports differ between 1, 2 and 3 threads (%ld %ld %ld)", conf,
          rt[0].intersections, rt[1].intersections, rt[2].intersections);
    long nb;
    int first[4];
    double gap;
    brute(&p, &c, &nb, first, &gap);
    total += nb;
    printf("  config %d: %ld intersecting pairs (brute %ld), first (%d,%d)-(%d,%d), gap %.4f "
           "(brute %.4f)\n",
           conf, rt[0].intersections, nb, rt[0].tri_cell[0], rt[0].tri_face[0], rt[0].tri_cell[1],
           rt[0].tri_face[1], rt[0].min_gap, gap);
    CHECK(rt[0].intersections == nb, "config %d: %ld intersections, brute force %ld", conf,
          rt[0].intersections, nb);
    CHECK(rt[0].tri_cell[0] == first[0] && rt[0].tri_face[0] == first[1] &&
              rt[0].tri_cell[1] == first[2] && rt[0].tri_face[1] == first[3],
          "config %d: first pair (%d,%d)-(%d,%d), brute force (%d,%d)-(%d,%d)", conf,
          rt[0].tri_cell[0], rt[0].tri_face[0], rt[0].tri_cell[1], rt[0].tri_face[1], first[0],
          first[1], first[2], first[3]);
    if (gap < 1.5) {
      CHECK_ABS(rt[0].min_gap, gap, 1e-12, "min gap against brute force");
    } else {
      CHECK(rt[0].min_gap <= gap * (1 + 1e-12), "min gap %g must not exceed brute force %g",
            rt[0].min_gap, gap);
    }
  }
  CHECK(total > 0, "the random configurations have overlaps (%ld)", total);
  cells_free(&c);
  mem_mesh_free(m);
}

static void test_bad_input(void) {
  mem_mesh_t *m = make_mesh(MEM_SHAPE_SPHERE, 2.0, 2);
  cells_t c = cells_alloc(m, 2);
  place(&c, m, 0, ID, 3, 3, 5);
  place(&c, m, 1, ID, 8, 3, 5);
  mem_intersect_params_t p = mem_intersect_params_default();
  for (int d = 0; d < 3; d++) p.box[d] = 12;
  mem_intersect_report_t r;
  CHECK(mem_intersect_cells(&p, 2, c.off, c.x, c.nface, c.tri, &r) == RC_OK, "%s",
        rc_last_error());
  CHECK(mem_intersect_cells(NULL, 2, c.off, c.x, c.nface, c.tri, &r) == RC_EINPUT, "NULL params");
  CHECK(mem_intersect_cells(&p, 2, c.off, c.x, c.nface, c.tri, NULL) == RC_EINPUT, "NULL report");
  CHECK(mem_intersect_cells(&p, 2, NULL, c.x, c.nface, c.tri, &r) == RC_EINPUT, "NULL off");
  CHECK(mem_intersect_cells(&p, 2, c.off, NULL, c.nface, c.tri, &r) == RC_EINPUT, "NULL x");
  CHECK(mem_intersect_cells(&p, 2, c.off, c.x, c.nface, NULL, &r) == RC_EINPUT, "NULL tri");
  CHECK(mem_intersect_cells(&p, 0, c.off, c.x, c.nface, c.tri, &r) == RC_EINPUT, "ncell 0");
  CHECK(mem_intersect_cells(&p, 2, c.off, c.x, 0, c.tri, &r) == RC_EINPUT, "nface 0");
  c.x[3 * (c.nper + 7) + 1] = NAN;
  CHECK(mem_intersect_cells(&p, 2, c.off, c.x, c.nface, c.tri, &r) == RC_EINPUT &&
            strstr(rc_last_error(), "node 7 of cell 1") != NULL,
        "a NaN names cell and node: '%s'", rc_last_error());
  CHECK(r.intersections == 0 && r.tri_cell[0] == -1 && isinf(r.min_gap),
        "the report is reset on error");
  c.x[3 * (c.nper + 7) + 1] = 3.0;
  const int off_bad[3] = {0, c.nper, c.nper - 1};
  CHECK(mem_intersect_cells(&p, 2, off_bad, c.x, c.nface, c.tri, &r) == RC_EINPUT,
        "decreasing off: '%s'", rc_last_error());
  const int off_short[3] = {0, c.nper - 1, 2 * c.nper};
  CHECK(mem_intersect_cells(&p, 2, off_short, c.x, c.nface, c.tri, &r) == RC_EINPUT,
        "a cell too short for the triangles: '%s'", rc_last_error());
  mem_intersect_params_t q = p;
  q.box[1] = 0;
  CHECK(mem_intersect_cells(&q, 2, c.off, c.x, c.nface, c.tri, &r) == RC_EINPUT, "box 0");
  q = p;
  q.nthreads = -1;
  CHECK(mem_intersect_cells(&q, 2, c.off, c.x, c.nface, c.tri, &r) == RC_EINPUT, "nthreads -1");
  q = p;
  q.box[0] = 1.0; /* below twice a triangle's extent */
  CHECK(mem_intersect_cells(&q, 2, c.off, c.x, c.nface, c.tri, &r) == RC_EINPUT,
        "periodic box too small: '%s'", rc_last_error());
  /* One cell: nothing to intersect, no gap. */
  CHECK(mem_intersect_cells(&p, 1, c.off, c.x, c.nface, c.tri, &r) == RC_OK &&
            r.intersections == 0 && isinf(r.min_gap) && r.gap_cell[0] == -1,
        "one cell");
  cells_free(&c);
  mem_mesh_free(m);
}

/* A lattice of RBCs (r = 9, 1620 faces), rims about 0.5 l.u. apart, between
 * walls; RHEOCAP_INTERSECT_CELLS sets the number of cells (default 100). */
static void test_timing(void) {
  mem_mesh_t *m = make_mesh(MEM_SHAPE_RBC, 9.0, 9);
  const double *x0 = mem_mesh_reference_positions(m);
  double tmax = 0, rmax = 0;
  for (int i = 0; i < mem_mesh_nnodes(m); i++) {
    tmax = fmax(tmax, x0[3 * i + 2]);
    rmax = fmax(rmax, hypot(x0[3 * i], x0[3 * i + 1]));
  }
  int ncell = 100;
  const char *env = getenv("RHEOCAP_INTERSECT_CELLS");
  if (env != NULL && atoi(env) > 0) ncell = atoi(env);
  const int nxy = 5, nz = (ncell + nxy * nxy - 1) / (nxy * nxy);
  const double sxy = 2 * rmax + 0.5, sz = 2 * tmax + 0.5;
  cells_t c = cells_alloc(m, ncell);
  mem_intersect_params_t p = mem_intersect_params_default();
  p.box[0] = p.box[1] = nxy * sxy;
  p.box[2] = nz * sz + 1.0;
  p.walls = 1;
  for (int k = 0; k < ncell; k++) {
    /* every other cell turned by 90 degrees about z: different meshes meet */
    static const double RZ[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    const int ix = k % nxy, iy = k / nxy % nxy, iz = k / (nxy * nxy);
    place(&c, m, k, (ix + iy + iz) % 2 ? RZ : ID, (ix + 0.5) * sxy, (iy + 0.5) * sxy,
          0.5 + (iz + 0.5) * sz);
  }
  mem_intersect_report_t r1, r2;
  p.nthreads = 1;
  double t0 = now();
  r1 = scan(&p, &c, "lattice, 1 thread");
  const double t1 = now() - t0;
  p.nthreads = 0;
  t0 = now();
  r2 = scan(&p, &c, "lattice, default threads");
  const double t2 = now() - t0;
  printf("  timing: %d RBCs (%d triangles, %d nodes): %.3f s on 1 thread, %.3f s with the "
         "OpenMP default; %ld intersections, min gap %.3f, min wall gap %.3f\n",
         ncell, ncell * c.nface, ncell * c.nper, t1, t2, r1.intersections, r1.min_gap,
         r1.min_wall_gap);
  CHECK(reports_equal(&r1, &r2), "lattice: 1 thread and the default differ");
  CHECK(r1.intersections == 0 && r1.wall_violations == 0, "lattice: %ld intersections, %ld "
        "wall violations", r1.intersections, r1.wall_violations);
  CHECK(r1.min_gap > 0.45 && r1.min_gap < 0.6, "lattice: min gap %g", r1.min_gap);
  cells_free(&c);
  mem_mesh_free(m);
}

int main(void) {
  printf("predicate\n");
  test_predicate();
  test_near_coplanar();
  printf("sphere pairs\n");
  test_sphere_pairs();
  printf("RBC node through a triangle\n");
  test_rbc_push_through();
  printf("periodic\n");
  test_periodic();
  printf("walls\n");
  test_walls();
  printf("threads and brute force\n");
  test_threads_and_brute();
  printf("bad input\n");
  test_bad_input();
  printf("timing\n");
  test_timing();
  RC_TEST_END();
}
