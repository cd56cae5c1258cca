/* Icosahedral meshes of edge frequency n (10n^2+2 nodes, 20n^2 faces,
 * physics.md §1.2: n = 9 gives the paper's 812/1620 mesh), projected on the
 * unit sphere and mapped to the capsule shapes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_impl.h"

/* Evans & Fung (1972), physics.md §1.1: z = ±(r/2) sqrt(1 - s) (C0 + C2 s +
 * C4 s^2), s = rho^2/r^2. */
static const double EF_C0 = 0.207161, EF_C2 = 2.002558, EF_C4 = -1.122762;

mem_mesh_params_t mem_mesh_params_default(void) {
  mem_mesh_params_t p;
  memset(&p, 0, sizeof p);
  p.shape = MEM_SHAPE_RBC;
  p.subdivision = 9;
  p.radius = 1.0;
  p.axes[0] = p.axes[1] = p.axes[2] = 1.0;
  return p;
}

rc_status mem_shape_from_name(const char *name, mem_shape_kind *out) {
  static const char *names[] = {"sphere", "rbc", "ellipsoid"};
  for (int k = 0; k < 3; k++)
    if (!strcmp(name, names[k])) {
      *out = (mem_shape_kind)k;
      return RC_OK;
    }
  return rc_error(RC_EINPUT, "unknown shape '%s' (allowed: sphere|rbc|ellipsoid)",
                  name);
}

const char *mem_shape_name(mem_shape_kind k) {
  switch (k) {
    case MEM_SHAPE_SPHERE: return "sphere";
    case MEM_SHAPE_RBC: return "rbc";
    case MEM_SHAPE_ELLIPSOID: return "ellipsoid";
  }
  return "?";
}

/* The icosahedron with vertices at the poles (so an RBC's dimples and a
 * squeezed sphere's contact points are nodes), faces oriented outward. */
static void icosahedron(double v[12][3], int f[20][3]) {
  const double zr = 1.0 / sqrt(5.0), rr = 2.0 / sqrt(5.0);
  v[0][0] = v[0][1] = 0;
  v[0][2] = 1;
  v[11][0] = v[11][1] = 0;
  v[11][2] = -1;
  for (int k = 0; k < 5; k++) {
    double pu = 2 * M_PI * k / 5, pl = pu + M_PI / 5;
    v[1 + k][0] = rr * cos(pu);
    v[1 + k][1] = rr * sin(pu);
    v[1 + k][2] = zr;
    v[6 + k][0] = rr * cos(pl);
    v[6 + k][1] = rr * sin(pl);
    v[6 + k][2] = -zr;
  }
  int nf = 0;
  for (int k = 0; k < 5; k++) {
    int u0 = 1 + k, u1 = 1 + (k + 1) % 5, l0 = 6 + k, l1 = 6 + (k + 1) % 5;
    int t[4][3] = {{0, u0, u1}, {u0, l0, u1}, {l0, l1, u1}, {11, l1, l0}};
    for (int q = 0; q < 4; q++) memcpy(f[nf++], t[q], sizeof t[q]);
  }
  for (int q = 0; q < 20; q++) {
    double d1[3], d2[3], n[3], c[3];
    mem_sub3_(v[f[q][1]], v[f[q][0]], d1);
    mem_sub3_(v[f[q][2]], v[f[q][0]], d2);
    mem_cross3_(d1, d2, n);
    for (int d = 0; d < 3; d++)
      c[d] = v[f[q][0]][d] + v[f[q][1]][d] + v[f[q][2]][d];
    if (mem_dot3_(n, c) < 0) {
      int t = f[q][1];
      f[q][1] = f[q][2];
      f[q][2] = t;
    }
  }
}

typedef struct {
  int n;
  int eid[12][12]; /* icosahedron edge id, -1 if none */
} ico_index_t;

/* Node on icosahedron edge P-Q, k steps (1..n-1) from P. */
static int edge_node(const ico_index_t *ix, int p, int q, int k) {
  int e = ix->eid[p][q], n = ix->n;
  int base = 12 + e * (n - 1);
  return p < q ? base + k - 1 : base + (n - k) - 1;
}

static int grid_node(const ico_index_t *ix, const int *fc, int face, int i,
                     int j) {
  int n = ix->n;
  if (i == 0 && j == 0) return fc[0];
  if (i == n) return fc[1];
  if (j == n) return fc[2];
  if (j == 0) return edge_node(ix, fc[0], fc[1], i);
  if (i == 0) return edge_node(ix, fc[0], fc[2], j);
  if (i + j == n) return edge_node(ix, fc[1], fc[2], j);
  /* Interior: rows j = 1..n-2, i = 1..n-1-j. */
  int per_face = (n - 1) * (n - 2) / 2;
  int off = 0;
  for (int jj = 1; jj < j; jj++) off += n - 1 - jj;
  return 12 + 30 * (n - 1) + face * per_face + off + (i - 1);
}

rc_status mem_mesh_create(const mem_mesh_params_t *p, mem_mesh_t **out) {
  *out = NULL;
  int n = p->subdivision;
  if (n < 1 || n > 200)
    return rc_error(RC_EINPUT, "mesh subdivision %d out of range (1..200)", n);
  if (p->shape != MEM_SHAPE_ELLIPSOID && !(p->radius > 0 && isfinite(p->radius)))
    return rc_error(RC_EINPUT, "mesh radius %g must be positive", p->radius);
  if (p->shape == MEM_SHAPE_ELLIPSOID)
    for (int d = 0; d < 3; d++)
      if (!(p->axes[d] > 0 && isfinite(p->axes[d])))
        return rc_error(RC_EINPUT, "ellipsoid semi-axis %c = %g must be "
                        "positive", "abc"[d], p->axes[d]);
  double v[12][3];
  int f[20][3];
  icosahedron(v, f);
  ico_index_t ix;
  ix.n = n;
  memset(ix.eid, -1, sizeof ix.eid);
  int ne = 0;
  for (int q = 0; q < 20; q++)
    for (int k = 0; k < 3; k++) {
      int a = f[q][k], b = f[q][(k + 1) % 3];
      if (ix.eid[a][b] < 0) {
        ix.eid[a][b] = ix.eid[b][a] = ne++;
      }
    }
  int nn = 10 * n * n + 2, nf = 20 * n * n;
  mem_mesh_t *m;
  RC_TRY(mem_mesh_alloc_(nn, nf, &m));
  m->cell_id = p->cell_id;
  char *set = calloc((size_t)nn, 1);
  if (!set) {
    mem_mesh_free(m);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  int it = 0;
  for (int q = 0; q < 20; q++) {
    const double *A = v[f[q][0]], *B = v[f[q][1]], *C = v[f[q][2]];
    for (int j = 0; j <= n; j++)
      for (int i = 0; i + j <= n; i++) {
        int g = grid_node(&ix, f[q], q, i, j);
        if (set[g]) continue;
        set[g] = 1;
        double pt[3], r2 = 0;
        for (int d = 0; d < 3; d++) {
          pt[d] = A[d] + (double)i / n * (B[d] - A[d]) +
                  (double)j / n * (C[d] - A[d]);
          r2 += pt[d] * pt[d];
        }
        for (int d = 0; d < 3; d++) m->x0[3 * g + d] = pt[d] / sqrt(r2);
      }
    for (int j = 0; j < n; j++)
      for (int i = 0; i + j < n; i++) {
        int *t = m->tri + 3 * it++;
        t[0] = grid_node(&ix, f[q], q, i, j);
        t[1] = grid_node(&ix, f[q], q, i + 1, j);
        t[2] = grid_node(&ix, f[q], q, i, j + 1);
        if (i + j < n - 1) {
          t = m->tri + 3 * it++;
          t[0] = grid_node(&ix, f[q], q, i + 1, j);
          t[1] = grid_node(&ix, f[q], q, i + 1, j + 1);
          t[2] = grid_node(&ix, f[q], q, i, j + 1);
        }
      }
  }
  free(set);
  /* Map the unit sphere to the shape. */
  for (int k = 0; k < nn; k++) {
    double *y = m->x0 + 3 * k;
    double r = p->radius;
    switch (p->shape) {
      case MEM_SHAPE_SPHERE:
        y[0] *= r;
        y[1] *= r;
        y[2] *= r;
        break;
      case MEM_SHAPE_RBC: {
        /* (x, y, z) -> (r x, r y, sign(z) z_EF(rho)); sqrt(1 - s) = |z|. */
        double s = y[0] * y[0] + y[1] * y[1];
        y[2] = 0.5 * r * y[2] * (EF_C0 + EF_C2 * s + EF_C4 * s * s);
        y[0] *= r;
        y[1] *= r;
        break;
      }
      case MEM_SHAPE_ELLIPSOID:
        for (int d = 0; d < 3; d++) y[d] *= p->axes[d];
        break;
    }
    for (int d = 0; d < 3; d++) y[d] += p->center[d];
  }
  rc_status st = mem_mesh_finish_(m, "generated mesh");
  if (st != RC_OK) {
    mem_mesh_free(m);
    return st;
  }
  *out = m;
  return RC_OK;
}
