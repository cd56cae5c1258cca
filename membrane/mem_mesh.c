/* Mesh topology, validation and the reference state (physics.md §1.2:
 * the reference values are those of the mesh itself, not of the
 * continuum shape). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_impl.h"

/* Cotangent sums below this are clamped: an edge whose opposite angles
 * sum to pi or more (non-Delaunay) would get a huge or negative bending
 * weight, i.e. a hinge far stiffer than its neighbours (bad for explicit
 * time stepping).  The floor 1/sqrt(3) is half the equilateral value, so
 * no weight exceeds twice the equilateral sqrt(3)/2.  Sphere meshes never
 * reach it; the n = 9 RBC has 520 of its 2430 edges capped (the rim). */
#define MEM_COT_FLOOR 0.57735026918962573

rc_status mem_mesh_alloc_(int nn, int nf, mem_mesh_t **out) {
  *out = NULL;
  mem_mesh_t *m = calloc(1, sizeof *m);
  if (!m) return rc_error(RC_ENOMEM, "out of memory for a mesh");
  m->nn = nn;
  m->nf = nf;
  m->x = malloc(sizeof(double) * 3 * (size_t)nn);
  m->x0 = malloc(sizeof(double) * 3 * (size_t)nn);
  m->tri = malloc(sizeof(int) * 3 * (size_t)nf);
  m->fref = malloc(sizeof *m->fref * (size_t)nf);
  if (!m->x || !m->x0 || !m->tri || !m->fref) {
    mem_mesh_free(m);
    return rc_error(RC_ENOMEM, "out of memory for a mesh of %d nodes", nn);
  }
  *out = m;
  return RC_OK;
}

void mem_mesh_free(mem_mesh_t *m) {
  if (!m) return;
  free(m->x);
  free(m->x0);
  free(m->tri);
  free(m->edge);
  free(m->fref);
  free(m->eref);
  free(m);
}

int mem_mesh_nnodes(const mem_mesh_t *m) { return m->nn; }
int mem_mesh_nfaces(const mem_mesh_t *m) { return m->nf; }
int mem_mesh_nedges(const mem_mesh_t *m) { return m->ne; }
int mem_mesh_cell_id(const mem_mesh_t *m) { return m->cell_id; }
double *mem_mesh_positions(mem_mesh_t *m) { return m->x; }
const double *mem_mesh_positions_const(const mem_mesh_t *m) { return m->x; }
const double *mem_mesh_reference_positions(const mem_mesh_t *m) {
  return m->x0;
}
const int *mem_mesh_triangles(const mem_mesh_t *m) { return m->tri; }
const int *mem_mesh_edges(const mem_mesh_t *m) { return m->edge; }
double mem_mesh_area0(const mem_mesh_t *m) { return m->area0; }
int mem_mesh_clamped_bending_weights(const mem_mesh_t *m) {
  return m->clamped_weights;
}
double mem_mesh_volume0(const mem_mesh_t *m) { return m->volume0; }

/* One directed edge of a face, for matching the two sides of each edge. */
typedef struct {
  int lo, hi;     /* sorted node pair */
  int from, to;   /* direction in the face */
  int face, opp;  /* face and the node opposite the edge in it */
} half_edge_t;

static int half_edge_cmp(const void *pa, const void *pb) {
  const half_edge_t *a = pa, *b = pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  return (a->face > b->face) - (a->face < b->face);
}

static double face_area(const double *x, const int *t, double *n) {
  double d1[3], d2[3], nn[3];
  mem_sub3_(x + 3 * t[1], x + 3 * t[0], d1);
  mem_sub3_(x + 3 * t[2], x + 3 * t[0], d2);
  mem_cross3_(d1, d2, nn);
  if (n) memcpy(n, nn, sizeof nn);
  return 0.5 * sqrt(mem_dot3_(nn, nn));
}

/* Signed volume enclosed by the faces, relative to node 0 (exact for a
 * closed surface whatever the origin; the shift limits round-off). */
static double signed_volume(const double *x, const int *tri, int nf) {
  const double *o = x;
  double v = 0;
  for (int f = 0; f < nf; f++) {
    double a[3], b[3], c[3], bc[3];
    mem_sub3_(x + 3 * tri[3 * f], o, a);
    mem_sub3_(x + 3 * tri[3 * f + 1], o, b);
    mem_sub3_(x + 3 * tri[3 * f + 2], o, c);
    mem_cross3_(b, c, bc);
    v += mem_dot3_(a, bc);
  }
  return v / 6.0;
}

/* Topology: edges of a closed oriented 2-manifold, Euler characteristic. */
static rc_status build_edges(mem_mesh_t *m, const char *what) {
  const char *src = what ? what : "mesh";
  int nh = 3 * m->nf;
  half_edge_t *h = malloc(sizeof *h * (size_t)nh);
  if (!h) return rc_error(RC_ENOMEM, "out of memory building edges");
  for (int f = 0; f < m->nf; f++)
    for (int k = 0; k < 3; k++) {
      int a = m->tri[3 * f + k], b = m->tri[3 * f + (k + 1) % 3];
      half_edge_t *e = h + 3 * f + k;
      e->lo = a < b ? a : b;
      e->hi = a < b ? b : a;
      e->from = a;
      e->to = b;
      e->face = f;
      e->opp = m->tri[3 * f + (k + 2) % 3];
    }
  qsort(h, (size_t)nh, sizeof *h, half_edge_cmp);
  rc_status st = RC_OK;
  int ne = 0;
  for (int i = 0; i < nh && st == RC_OK;) {
    int j = i;
    while (j < nh && h[j].lo == h[i].lo && h[j].hi == h[i].hi) j++;
    if (j - i == 1)
      st = rc_error(RC_EINPUT,
                    "%s: cell %d: edge (%d,%d) of triangle %d has no "
                    "neighbour: the surface is not closed",
                    src, m->cell_id, h[i].lo, h[i].hi, h[i].face);
    else if (j - i > 2)
      st = rc_error(RC_EINPUT,
                    "%s: cell %d: edge (%d,%d) is shared by %d triangles "
                    "(%d, %d, %d...): the mesh is not a 2-manifold",
                    src, m->cell_id, h[i].lo, h[i].hi, j - i, h[i].face,
                    h[i + 1].face, h[i + 2].face);
    else if (h[i].from == h[i + 1].from)
      st = rc_error(RC_EINPUT,
                    "%s: cell %d: triangles %d and %d run through edge "
                    "(%d,%d) in the same direction: inconsistent orientation",
                    src, m->cell_id, h[i].face, h[i + 1].face, h[i].lo,
                    h[i].hi);
    ne++;
    i = j;
  }
  if (st == RC_OK) {
    m->ne = ne;
    m->edge = malloc(sizeof(int) * 4 * (size_t)ne);
    m->eref = malloc(sizeof *m->eref * (size_t)ne);
    if (!m->edge || !m->eref) st = rc_error(RC_ENOMEM, "out of memory");
  }
  for (int i = 0, e = 0; st == RC_OK && i < nh; i += 2, e++) {
    /* h[i], h[i+1] are the two sides; v1->v2 is the side in face A. */
    const half_edge_t *sa = h + i, *sb = h + i + 1;
    m->edge[4 * e] = sa->from;
    m->edge[4 * e + 1] = sa->to;
    m->edge[4 * e + 2] = sa->opp;
    m->edge[4 * e + 3] = sb->opp;
  }
  free(h);
  if (st != RC_OK) return st;
  int chi = m->nn - m->ne + m->nf;
  if (chi != 2)
    return rc_error(RC_EINPUT,
                    "%s: cell %d: Euler characteristic V - E + F = %d - %d + "
                    "%d = %d, expected 2 (a closed surface of sphere "
                    "topology)",
                    src, m->cell_id, m->nn, m->ne, m->nf, chi);
  return RC_OK;
}

/* Reference shape functions per triangle, reference dihedral angles and
 * cotangent weights per edge, reference area and volume. */
static void build_reference(mem_mesh_t *m) {
  const double *x = m->x0;
  m->area0 = 0;
  for (int f = 0; f < m->nf; f++) {
    const int *t = m->tri + 3 * f;
    double d1[3], d2[3], n[3];
    mem_sub3_(x + 3 * t[1], x + 3 * t[0], d1);
    mem_sub3_(x + 3 * t[2], x + 3 * t[0], d2);
    mem_cross3_(d1, d2, n);
    double l1 = sqrt(mem_dot3_(d1, d1));
    double twoa = sqrt(mem_dot3_(n, n));
    double c = mem_dot3_(d2, d1) / l1; /* l_ac cos phi */
    /* M = (l1, c; 0, s) with s = l_ac sin phi = 2 A0 / l1: det M = 2 A0. */
    m->fref[f].a0 = 0.5 * twoa;
    m->fref[f].b00 = 1.0 / l1;
    m->fref[f].b01 = -c / twoa;
    m->fref[f].b11 = l1 / twoa;
    m->area0 += 0.5 * twoa;
  }
  m->volume0 = signed_volume(x, m->tri, m->nf);
  m->clamped_weights = 0;
  for (int e = 0; e < m->ne; e++) {
    const int *v = m->edge + 4 * e;
    const double *x1 = x + 3 * v[0], *x2 = x + 3 * v[1], *xa = x + 3 * v[2],
                 *xb = x + 3 * v[3];
    double ed[3], ta[3], tb[3], na[3], nb[3], c[3];
    mem_sub3_(x2, x1, ed);
    mem_sub3_(xa, x1, ta);
    mem_sub3_(xb, x2, tb);
    mem_cross3_(ed, ta, na);   /* face (v1, v2, a), outward */
    mem_cross3_(tb, ed, nb);   /* face (v2, v1, b): (x1-x2) x (xb-x2) */
    double inv = 1.0 / sqrt(mem_dot3_(na, na) * mem_dot3_(nb, nb));
    mem_cross3_(na, nb, c);
    m->eref[e].cos0 = mem_dot3_(na, nb) * inv;
    m->eref[e].sin0 = mem_dot3_(c, ed) * inv / sqrt(mem_dot3_(ed, ed));
    /* Cotangents of the reference angles at a and b opposite the edge. */
    double u1[3], u2[3], cr[3];
    mem_sub3_(x1, xa, u1);
    mem_sub3_(x2, xa, u2);
    mem_cross3_(u1, u2, cr);
    double cota = mem_dot3_(u1, u2) / sqrt(mem_dot3_(cr, cr));
    mem_sub3_(x1, xb, u1);
    mem_sub3_(x2, xb, u2);
    mem_cross3_(u1, u2, cr);
    double cotb = mem_dot3_(u1, u2) / sqrt(mem_dot3_(cr, cr));
    double cs = cota + cotb;
    if (cs < MEM_COT_FLOOR) {
      cs = MEM_COT_FLOOR;
      m->clamped_weights++;
    }
    m->eref[e].w = 1.0 / cs;
  }
}

rc_status mem_mesh_finish_(mem_mesh_t *m, const char *what) {
  const char *src = what ? what : "mesh";
  if (m->nn < 3 || m->nf < 2)
    return rc_error(RC_EINPUT,
                    "%s: cell %d: %d nodes and %d triangles cannot close a "
                    "surface",
                    src, m->cell_id, m->nn, m->nf);
  for (int k = 0; k < 3 * m->nn; k++)
    if (!isfinite(m->x0[k]))
      return rc_error(RC_EINPUT, "%s: cell %d: node %d has a non-finite "
                      "coordinate (%c = %g)",
                      src, m->cell_id, k / 3, "xyz"[k % 3], m->x0[k]);
  int *used = calloc((size_t)m->nn, sizeof *used);
  if (!used) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = RC_OK;
  for (int f = 0; f < m->nf && st == RC_OK; f++) {
    const int *t = m->tri + 3 * f;
    for (int k = 0; k < 3; k++)
      if (t[k] < 0 || t[k] >= m->nn) {
        st = rc_error(RC_EINPUT, "%s: cell %d: triangle %d refers to node "
                      "%d, valid are 0..%d",
                      src, m->cell_id, f, t[k], m->nn - 1);
        break;
      }
    if (st != RC_OK) break;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      st = rc_error(RC_EINPUT, "%s: cell %d: triangle %d (%d %d %d) is "
                    "degenerate: a node is repeated",
                    src, m->cell_id, f, t[0], t[1], t[2]);
      break;
    }
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  for (int k = 0; k < m->nn && st == RC_OK; k++)
    if (!used[k])
      st = rc_error(RC_EINPUT, "%s: cell %d: node %d belongs to no triangle",
                    src, m->cell_id, k);
  free(used);
  if (st != RC_OK) return st;
  /* Zero area, relative to the mean so that units do not matter. */
  double amean = 0;
  for (int f = 0; f < m->nf; f++) amean += face_area(m->x0, m->tri + 3 * f, NULL);
  amean /= m->nf;
  for (int f = 0; f < m->nf; f++) {
    double a = face_area(m->x0, m->tri + 3 * f, NULL);
    if (!(a > 1e-10 * amean))
      return rc_error(RC_EINPUT, "%s: cell %d: triangle %d (nodes %d %d %d) "
                      "has zero area (%g; mean %g)",
                      src, m->cell_id, f, m->tri[3 * f], m->tri[3 * f + 1],
                      m->tri[3 * f + 2], a, amean);
  }
  RC_TRY(build_edges(m, what));
  const double vol = signed_volume(m->x0, m->tri, m->nf);
  if (vol < 0) {
    /* Inward orientation: flip every face, then rebuild the edges. */
    for (int f = 0; f < m->nf; f++) {
      int t = m->tri[3 * f + 1];
      m->tri[3 * f + 1] = m->tri[3 * f + 2];
      m->tri[3 * f + 2] = t;
    }
    free(m->edge);
    free(m->eref);
    m->edge = NULL;
    m->eref = NULL;
    RC_TRY(build_edges(m, what));
  }
  memcpy(m->x, m->x0, sizeof(double) * 3 * (size_t)m->nn);
  build_reference(m);
  return RC_OK;
}

rc_status mem_mesh_create_from_arrays(int nnodes, const double *x, int nfaces,
                                      const int *tri, int cell_id,
                                      const char *what, mem_mesh_t **out) {
  *out = NULL;
  if (nnodes < 0 || nfaces < 0 || (nnodes && !x) || (nfaces && !tri))
    return rc_error(RC_EINPUT, "%s: cell %d: bad mesh arrays",
                    what ? what : "mesh", cell_id);
  mem_mesh_t *m;
  RC_TRY(mem_mesh_alloc_(nnodes > 0 ? nnodes : 1, nfaces > 0 ? nfaces : 1, &m));
  m->nn = nnodes;
  m->nf = nfaces;
  m->cell_id = cell_id;
  if (nnodes) memcpy(m->x0, x, sizeof(double) * 3 * (size_t)nnodes);
  if (nfaces) memcpy(m->tri, tri, sizeof(int) * 3 * (size_t)nfaces);
  rc_status st = mem_mesh_finish_(m, what);
  if (st != RC_OK) {
    mem_mesh_free(m);
    return st;
  }
  *out = m;
  return RC_OK;
}

rc_status mem_mesh_geometry(const mem_mesh_t *m, const double *x,
                            mem_geometry_t *g) {
  memset(g, 0, sizeof *g);
  for (int k = 0; k < m->nn; k++)
    for (int d = 0; d < 3; d++) g->centroid[d] += x[3 * k + d] / m->nn;
  for (int f = 0; f < m->nf; f++) g->area += face_area(x, m->tri + 3 * f, NULL);
  g->volume = signed_volume(x, m->tri, m->nf);
  g->min_edge = INFINITY;
  for (int e = 0; e < m->ne; e++) {
    double d[3];
    mem_sub3_(x + 3 * m->edge[4 * e + 1], x + 3 * m->edge[4 * e], d);
    double l = sqrt(mem_dot3_(d, d));
    if (l < g->min_edge) g->min_edge = l;
    if (l > g->max_edge) g->max_edge = l;
    g->mean_edge += l / m->ne;
  }
  return RC_OK;
}

/* The first defect of a state, or 0: 1 a non-finite coordinate (*where =
 * its index), 2 a collapsed triangle (*where = the face, *val its area),
 * 3 a fold (*where = the edge, *val the angle in degrees). */
static int state_defect(const mem_mesh_t *m, const double *x, double max_fold_deg,
                        int *where, double *val) {
  for (int k = 0; k < 3 * m->nn; k++)
    if (!isfinite(x[k])) {
      *where = k;
      *val = x[k];
      return 1;
    }
  for (int f = 0; f < m->nf; f++) {
    double a = face_area(x, m->tri + 3 * f, NULL);
    if (!(a >= 1e-6 * m->fref[f].a0)) {
      *where = f;
      *val = a;
      return 2;
    }
  }
  double cmin = cos((max_fold_deg > 0 ? max_fold_deg : 150.0) * M_PI / 180.0);
  for (int e = 0; e < m->ne; e++) {
    const int *v = m->edge + 4 * e;
    double ed[3], ta[3], tb[3], na[3], nb[3];
    mem_sub3_(x + 3 * v[1], x + 3 * v[0], ed);
    mem_sub3_(x + 3 * v[2], x + 3 * v[0], ta);
    mem_sub3_(x + 3 * v[3], x + 3 * v[1], tb);
    mem_cross3_(ed, ta, na);
    mem_cross3_(tb, ed, nb);
    double c = mem_dot3_(na, nb) / sqrt(mem_dot3_(na, na) * mem_dot3_(nb, nb));
    if (c < cmin) {
      *where = e;
      *val = acos(c) * 180.0 / M_PI;
      return 3;
    }
  }
  return 0;
}

int mem_mesh_state_ok(const mem_mesh_t *m, const double *x, double max_fold_deg) {
  int where;
  double val;
  return state_defect(m, x, max_fold_deg, &where, &val) == 0;
}

rc_status mem_mesh_check_state(const mem_mesh_t *m, const double *x,
                               double max_fold_deg, int cell) {
  const int id = cell >= 0 ? cell : m->cell_id;
  int w = 0;
  double val = 0;
  switch (state_defect(m, x, max_fold_deg, &w, &val)) {
  case 1:
    return rc_error(RC_EUNSTABLE, "cell %d: node %d has a non-finite "
                    "position (%c = %g): the membrane blew up",
                    id, w / 3, "xyz"[w % 3], val);
  case 2:
    return rc_error(RC_EUNSTABLE, "cell %d: triangle %d (nodes %d %d %d) "
                    "collapsed: area %g, reference %g",
                    id, w, m->tri[3 * w], m->tri[3 * w + 1],
                    m->tri[3 * w + 2], val, m->fref[w].a0);
  case 3:
    return rc_error(RC_EUNSTABLE, "cell %d: the triangles on both sides of "
                    "edge %d (nodes %d-%d) are folded onto each other "
                    "(normals %.0f degrees apart): a triangle inverted",
                    id, w, m->edge[4 * w], m->edge[4 * w + 1], val);
  default:
    return RC_OK;
  }
}

rc_status mem_mesh_set_flat_bending_reference(mem_mesh_t *m) {
  for (int e = 0; e < m->ne; e++) {
    m->eref[e].cos0 = 1.0;
    m->eref[e].sin0 = 0.0;
  }
  return RC_OK;
}

rc_status mem_mesh_set_uniform_bending_weights(mem_mesh_t *m) {
  for (int e = 0; e < m->ne; e++) m->eref[e].w = 0.86602540378443865;
  return RC_OK;
}

rc_status mem_mesh_scaled_copy(const mem_mesh_t *m, double s, mem_mesh_t **out) {
  *out = NULL;
  if (!(s > 0) || !isfinite(s)) return rc_error(RC_EINPUT, "mesh scale %g: must be > 0", s);
  mem_mesh_t *c;
  RC_TRY(mem_mesh_alloc_(m->nn, m->nf, &c));
  c->cell_id = m->cell_id;
  c->ne = m->ne;
  c->clamped_weights = m->clamped_weights;
  c->edge = malloc(sizeof(int) * 4 * (size_t)m->ne);
  c->eref = malloc(sizeof *c->eref * (size_t)m->ne);
  if (!c->edge || !c->eref) {
    mem_mesh_free(c);
    return rc_error(RC_ENOMEM, "out of memory for a mesh of %d nodes", m->nn);
  }
  memcpy(c->tri, m->tri, sizeof(int) * 3 * (size_t)m->nf);
  memcpy(c->edge, m->edge, sizeof(int) * 4 * (size_t)m->ne);
  /* angles and cotangent weights are scale-free, so the bending reference
   * (the shape's, flat or uniform, whichever m has) is kept as it is */
  memcpy(c->eref, m->eref, sizeof *c->eref * (size_t)m->ne);
  for (int i = 0; i < 3 * m->nn; i++) {
    c->x0[i] = s * m->x0[i];
    c->x[i] = s * m->x[i];
  }
  for (int f = 0; f < m->nf; f++) {
    c->fref[f].a0 = s * s * m->fref[f].a0;
    c->fref[f].b00 = m->fref[f].b00 / s;
    c->fref[f].b01 = m->fref[f].b01 / s;
    c->fref[f].b11 = m->fref[f].b11 / s;
  }
  c->area0 = s * s * m->area0;
  c->volume0 = s * s * s * m->volume0;
  *out = c;
  return RC_OK;
}
