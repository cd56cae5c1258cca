#include "lbm_ibm.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "lbm_ibm_impl.h"
#include "lbm_impl.h"

double lbm_ibm_kernel(lbm_stencil s, double r) {
  const double a = fabs(r);
  switch (s) {
    case LBM_STENCIL_2:
      return a < 1 ? 1 - a : 0;
    case LBM_STENCIL_3:
      if (a < 0.5) return (1 + sqrt(1 - 3 * a * a)) / 3;
      if (a < 1.5) return (5 - 3 * a - sqrt(fmax(0, -2 + 6 * a - 3 * a * a))) / 6;
      return 0;
    case LBM_STENCIL_4:
      if (a < 1) return (3 - 2 * a + sqrt(1 + 4 * a - 4 * a * a)) / 8;
      if (a < 2) return (5 - 2 * a - sqrt(fmax(0, -7 + 12 * a - 4 * a * a))) / 8;
      return 0;
  }
  return 0;
}

/* First node and weights of the 1D stencil around coordinate c. */
static int weights(lbm_stencil s, double c, double w[4]) {
  const int width = (int)s;
  if (s == LBM_STENCIL_2) { /* the paper's, and the common case: no kernel calls */
    const double fl = floor(c), r = c - fl;
    w[0] = 1 - r;
    w[1] = r;
    return (int)fl;
  }
  /* 2 and 4 points: nodes floor(c) - (w/2 - 1) ...; 3 points: round(c) - 1 */
  const int first = width == 3 ? (int)floor(c + 0.5) - 1 : (int)floor(c) - width / 2 + 1;
  for (int k = 0; k < width; k++) w[k] = lbm_ibm_kernel(s, c - (first + k));
  return first;
}

/* Points stay within a box length or so of the box: one conditional
 * shift, with the division only for points far outside. */
static inline int wrap(int i, int n) {
  if (i >= n) i -= n;
  else if (i < 0) i += n;
  if (i < 0 || i >= n) {
    i %= n;
    if (i < 0) i += n;
  }
  return i;
}

static rc_status stencil_at(const lbm_t *lb, lbm_stencil s, const double *x,
                            long node, stencil_t *st) {
  const lbm_params_t *p = &lb->p;
  if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
    return rc_error(RC_EUNSTABLE, "immersed boundary: point %ld has a non-finite position", node);
  st->width = (int)s;
  const int fx = weights(s, x[0], st->wx), fy = weights(s, x[1], st->wy),
            fz = weights(s, x[2], st->wz);
  double zsum = 0;
  for (int k = 0; k < st->width; k++) {
    st->ix[k] = wrap(fx + k, p->nx);
    st->iy[k] = wrap(fy + k, p->ny);
    const int z = fz + k;
    if (p->walls) {
      if (z < 0 || z >= p->nz) st->wz[k] = 0;
      st->iz[k] = z < 0 ? 0 : (z >= p->nz ? p->nz - 1 : z);
    } else {
      st->iz[k] = wrap(z, p->nz);
    }
    zsum += st->wz[k];
  }
  if (!(zsum > 0))
    return rc_error(RC_EUNSTABLE,
                    "immersed boundary: point %ld at z = %g is outside the walls "
                    "(fluid nodes 0..%d)",
                    node, x[2], p->nz - 1);
  for (int k = 0; k < st->width; k++) st->wz[k] /= zsum;
  return RC_OK;
}

rc_status lbm_ibm_clear(lbm_t *lb) {
  if (lb->dist) return lbm_ibm_mpi_clear(lb);
  if (!lb->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  lb->vel_time = -1;
  memset(lb->frow, 0, (size_t)lb->p.ny * lb->p.nz);
  const long n = lb->n, chunk = 1 << 16;
#pragma omp parallel for schedule(static) if (n > 4 * chunk)
  for (long b = 0; b < n; b += chunk)
    for (int a = 0; a < 3; a++)
      memset(lb->force[a] + b, 0, sizeof(double) * (size_t)(b + chunk < n ? chunk : n - b));
  return RC_OK;
}

static unsigned char part_of(const int *iz, int width, int nz) {
  const int h = nz / 2;
  int lo = 1, hi = 1;
  for (int k = 0; k < width; k++) {
    lo &= iz[k] < h;
    hi &= iz[k] >= h;
  }
  return lo ? PART_LOW : (hi ? PART_HIGH : PART_SPLIT);
}

/* The 2-point stencil straight into the compact form: the arithmetic of
 * weights() and stencil_at() for width 2 (the same weights bit for bit)
 * without their loops over a run-time width.  0 if the point is not
 * finite or outside the walls (stencil_at then words the message). */
static int stencil2_at(const lbm_t *lb, const double *x, stencil2_t *s2, unsigned char *part) {
  const lbm_params_t *p = &lb->p;
  if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2])) return 0;
  const double flx = floor(x[0]), fly = floor(x[1]), flz = floor(x[2]);
  const double rx = x[0] - flx, ry = x[1] - fly, rz = x[2] - flz;
  const int fx = (int)flx, fy = (int)fly, fz = (int)flz;
  double wz[2] = {1 - rz, rz}, wy[2] = {1 - ry, ry};
  int iz[2];
  for (int k = 0; k < 2; k++) {
    const int z = fz + k;
    if (p->walls) {
      if (z < 0 || z >= p->nz) wz[k] = 0;
      iz[k] = z < 0 ? 0 : (z >= p->nz ? p->nz - 1 : z);
    } else {
      iz[k] = wrap(z, p->nz);
    }
  }
  const double zsum = 0 + wz[0] + wz[1];
  if (!(zsum > 0)) return 0;
  wz[0] /= zsum;
  wz[1] /= zsum;
  const int iy[2] = {wrap(fy, p->ny), wrap(fy + 1, p->ny)};
  for (int c = 0; c < 2; c++)
    for (int b = 0; b < 2; b++) {
      s2->row[2 * c + b] = lbm_idx(lb, 0, iy[b], iz[c]);
      s2->wyz[2 * c + b] = wy[b] * wz[c];
    }
  s2->wx[0] = 1 - rx;
  s2->wx[1] = rx;
  s2->ix[0] = wrap(fx, p->nx);
  s2->ix[1] = wrap(fx + 1, p->nx);
  *part = part_of(iz, 2, p->nz);
  return 1;
}

rc_status lbm_ibm_plan_create(lbm_stencil s, lbm_ibm_plan_t **out) {
  lbm_ibm_plan_t *p = calloc(1, sizeof *p);
  if (!p) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
  p->s = s;
  p->first_bad = -1;
  *out = p;
  return RC_OK;
}

void lbm_ibm_plan_free(lbm_ibm_plan_t *p) {
  if (!p) return;
  free(p->st);
  free(p->s2);
  free(p->part);
  free(p);
}

rc_status lbm_ibm_plan_update(lbm_ibm_plan_t *p, const lbm_t *lb, const double *x, long n) {
  const int two = p->s == LBM_STENCIL_2;
  if (p->ngroup > 0 && p->goff[p->ngroup] != n)
    return rc_error(RC_EINTERNAL, "immersed boundary: %ld points, but the groups hold %d", n,
                    p->goff[p->ngroup]);
  if (n > p->cap) {
    if (two) {
      stencil2_t *s2 = realloc(p->s2, sizeof(stencil2_t) * (size_t)n);
      if (!s2) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
      p->s2 = s2;
    } else {
      stencil_t *st = realloc(p->st, sizeof(stencil_t) * (size_t)n);
      if (!st) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
      p->st = st;
    }
    unsigned char *part = realloc(p->part, (size_t)n);
    if (!part) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
    p->part = part;
    p->cap = n;
  }
  p->n = n;
  /* groups out of this rank's reach: their points marked away first (the
   * others' marks cleared; the loop below sets every part it reaches) */
  long skipped = 0, skipped_points = 0;
  const int grouped = lb->dist && p->ngroup > 0;
  if (grouped) {
#pragma omp parallel for schedule(static) reduction(+ : skipped, skipped_points) if (n > 20000)
    for (int g = 0; g < p->ngroup; g++) {
      const long m0 = p->goff[g], m1 = p->goff[g + 1];
      /* a group this rank does not keep cannot reach it (the caller's
       * promise, lbm_ibm_plan_keep): no test, and its points are not read */
      const int away = (p->keep && !p->keep[g]) || !lbm_ibm_mpi_reaches(lb, p->s, x + 3 * m0, m1 - m0);
      skipped += away;
      skipped_points += away ? m1 - m0 : 0;
      memset(p->part + m0, away ? PART_AWAY : PART_LOW, (size_t)(m1 - m0));
    }
  }
  p->skipped = skipped;
  p->skipped_points = skipped_points;
  long first = n;
#pragma omp parallel for schedule(static) reduction(min : first) if (n > 20000)
  for (long m = 0; m < n; m++) {
    if (grouped && p->part[m] == PART_AWAY) continue;
    if (two) {
      if (!stencil2_at(lb, x + 3 * m, &p->s2[m], &p->part[m])) {
        if (m < first) first = m;
        p->part[m] = PART_SPLIT;
      }
      continue;
    }
    if (stencil_at(lb, p->s, x + 3 * m, m, &p->st[m]) != RC_OK) {
      if (m < first) first = m;
      p->part[m] = PART_SPLIT;
      continue;
    }
    p->part[m] = part_of(p->st[m].iz, p->st[m].width, lb->p.nz);
  }
  p->first_bad = first < n ? first : -1;
  /* the message of the lowest failing point, whatever the thread order */
  stencil_t tmp;
  return first < n ? stencil_at(lb, p->s, x + 3 * first, first, &tmp) : RC_OK;
}

void lbm_ibm_plan_set_local(lbm_ibm_plan_t *p) { p->local = 1; }
void lbm_ibm_plan_keep(lbm_ibm_plan_t *p, const unsigned char *keep) { p->keep = keep; }

void lbm_ibm_plan_groups(lbm_ibm_plan_t *p, int ngroup, const int *off) {
  p->ngroup = off ? ngroup : 0;
  p->goff = off;
}

long lbm_ibm_plan_skipped(const lbm_ibm_plan_t *p, long *points) {
  if (points) *points = p->skipped_points;
  return p->skipped;
}

long lbm_ibm_plan_first_bad(const lbm_ibm_plan_t *p) { return p->first_bad; }

/* F(node k) += w f; the field pointers are loaded once per spread (a
 * store through them could otherwise alias lb). */
typedef struct {
  double *restrict x, *restrict y, *restrict z;
} field_t;

static inline void scatter_node(field_t F, long k, double w, const double f[3]) {
  F.x[k] += w * f[0];
  F.y[k] += w * f[1];
  F.z[k] += w * f[2];
}

static inline void spread_point(const lbm_t *lb, field_t F, const stencil_t *st, const double *f) {
  for (int c = 0; c < st->width; c++)
    for (int b = 0; b < st->width; b++) {
      const double wyz = st->wy[b] * st->wz[c];
      if (wyz == 0) continue;
      const long row = lbm_idx(lb, 0, st->iy[b], st->iz[c]);
      for (int a = 0; a < st->width; a++) scatter_node(F, row + st->ix[a], st->wx[a] * wyz, f);
    }
}

static inline void spread_point2(field_t F, const stencil2_t *st, const double *f) {
  for (int q = 0; q < 4; q++) {
    const double wyz = st->wyz[q];
    if (wyz == 0) continue;
    for (int a = 0; a < 2; a++) scatter_node(F, st->row[q] + st->ix[a], st->wx[a] * wyz, f);
  }
}

/* Flags the rows (y, z) the plan's stencils write (lbm_t frow), so that
 * the lattice step skips the field where it is zero. */
static void mark_rows(lbm_t *lb, const lbm_ibm_plan_t *p) {
  unsigned char *fr = lb->frow;
  const long nx = lb->p.nx;
  if (lbm_ibm_plan_covers(p, lb)) { /* dense: few rows stay empty, and flagging costs a pass */
    memset(fr, 1, (size_t)lb->p.ny * lb->p.nz);
    return;
  }
  if (p->s == LBM_STENCIL_2) {
    for (long m = 0; m < p->n; m++)
      for (int q = 0; q < 4; q++) fr[p->s2[m].row[q] / nx] = 1;
    return;
  }
  for (long m = 0; m < p->n; m++) {
    const stencil_t *st = &p->st[m];
    for (int c = 0; c < st->width; c++)
      for (int b = 0; b < st->width; b++) fr[(long)st->iz[c] * lb->p.ny + st->iy[b]] = 1;
  }
}

/* The scatter and the gather wait on the memory of their stencil rows:
 * the rows of the point PREFETCH_AHEAD further on are requested early. */
enum { PREFETCH_AHEAD = 16 };
#define PREFETCH_ROWS(a, b, c, st, rw)              \
  for (int q_ = 0; q_ < 4; q_++) {                  \
    const long k_ = (st)->row[q_] + (st)->ix[0];    \
    __builtin_prefetch((a) + k_, rw, 3);            \
    __builtin_prefetch((b) + k_, rw, 3);            \
    __builtin_prefetch((c) + k_, rw, 3);            \
  }

/* Point m of the plan; `two` (the 2-point form) is hoisted by the caller. */
static inline __attribute__((always_inline)) void spread_one(const lbm_t *lb, field_t F,
                                                             const lbm_ibm_plan_t *p, int two,
                                                             long m, const double *f) {
  if (two) spread_point2(F, &p->s2[m], f + 3 * m);
  else spread_point(lb, F, &p->st[m], f + 3 * m);
}

rc_status lbm_ibm_spread_plan(lbm_t *lb, const lbm_ibm_plan_t *p, const double *f) {
  if (lb->dist) return lbm_ibm_mpi_spread(lb, p, f);
  if (!lb->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  lb->vel_time = -1; /* the field's F/2 term changes */
  const field_t F = {lb->force[0], lb->force[1], lb->force[2]};
  const int two = p->s == LBM_STENCIL_2;
  const unsigned char *part = p->part;
  mark_rows(lb, p);
  /* two halves of rows, whatever the threads (the sums do not depend on
   * them); never more threads than asked: a second one started under
   * OMP_NUM_THREADS=1 spins in the runtime and takes a core from the job
   * beside it */
  const int nthr = omp_get_max_threads() >= 2 ? 2 : 1;
#pragma omp parallel num_threads(nthr) if (p->n > 20000)
  {
    const int nt = omp_get_num_threads();
    for (int half = omp_get_thread_num(); half < 2; half += nt)
      for (long m = 0; m < p->n; m++) {
        if (two && m + PREFETCH_AHEAD < p->n && part[m + PREFETCH_AHEAD] == half)
          PREFETCH_ROWS(F.x, F.y, F.z, &p->s2[m + PREFETCH_AHEAD], 1);
        if (part[m] == half) spread_one(lb, F, p, two, m, f);
      }
  }
  for (long m = 0; m < p->n; m++)
    if (part[m] == PART_SPLIT) spread_one(lb, F, p, two, m, f);
  return RC_OK;
}

rc_status lbm_ibm_clear_plan(lbm_t *lb, const lbm_ibm_plan_t *p) {
  if (lb->dist) return lbm_ibm_mpi_clear(lb);
  if (!lb->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  lb->vel_time = -1;
  if (lbm_ibm_plan_covers(p, lb)) return lbm_ibm_clear(lb);
  /* all that the last spread wrote is zeroed below: no row holds a force */
  memset(lb->frow, 0, (size_t)lb->p.ny * lb->p.nz);
  double *restrict F0 = lb->force[0], *restrict F1 = lb->force[1], *restrict F2 = lb->force[2];
  if (p->s == LBM_STENCIL_2) {
    for (long m = 0; m < p->n; m++)
      for (int q = 0; q < 4; q++)
        for (int a = 0; a < 2; a++) {
          const long k = p->s2[m].row[q] + p->s2[m].ix[a];
          F0[k] = F1[k] = F2[k] = 0;
        }
    return RC_OK;
  }
  for (long m = 0; m < p->n; m++) {
    const stencil_t *st = &p->st[m];
    for (int c = 0; c < st->width; c++)
      for (int b = 0; b < st->width; b++) {
        const long row = lbm_idx(lb, 0, st->iy[b], st->iz[c]);
        for (int a = 0; a < st->width; a++) F0[row + st->ix[a]] = F1[row + st->ix[a]] = F2[row + st->ix[a]] = 0;
      }
  }
  return RC_OK;
}

/* Few points: the velocity of each stencil node is computed once per call
 * (a stencil node is shared by about four membrane nodes) and kept in the
 * field arrays, marked with the call's epoch. */
static inline void node_velocity_cached(lbm_t *lb, long k, double un[3]) {
  if (lb->vel_stamp[k] != lb->vel_epoch) {
    double rho, v[3];
    const long nx = lb->p.nx, ny = lb->p.ny;
    lbm_node_moments(lb, (int)(k % nx), (int)((k / nx) % ny), (int)(k / (nx * ny)), &rho, v);
    lb->vel[0][k] = v[0];
    lb->vel[1][k] = v[1];
    lb->vel[2][k] = v[2];
    lb->vel_stamp[k] = lb->vel_epoch;
  }
  un[0] = lb->vel[0][k];
  un[1] = lb->vel[1][k];
  un[2] = lb->vel[2][k];
}

/* v += w u(node k), from the field or the per-call cache. */
static inline void gather_node(lbm_t *lb, long k, int whole_field, double w, double v[3]) {
  double un[3];
  if (whole_field) {
    un[0] = lb->vel[0][k];
    un[1] = lb->vel[1][k];
    un[2] = lb->vel[2][k];
  } else {
    node_velocity_cached(lb, k, un);
  }
  v[0] += w * un[0];
  v[1] += w * un[1];
  v[2] += w * un[2];
}

static void interpolate_point(lbm_t *lb, const stencil_t *st, int whole_field, double *u) {
  double v[3] = {0, 0, 0};
  for (int c = 0; c < st->width; c++)
    for (int b = 0; b < st->width; b++) {
      const double wyz = st->wy[b] * st->wz[c];
      if (wyz == 0) continue;
      const long row = lbm_idx(lb, 0, st->iy[b], st->iz[c]);
      for (int a = 0; a < st->width; a++)
        gather_node(lb, row + st->ix[a], whole_field, st->wx[a] * wyz, v);
    }
  u[0] = v[0];
  u[1] = v[1];
  u[2] = v[2];
}

static void interpolate_point2(lbm_t *lb, const stencil2_t *st, int whole_field, double *u) {
  double v[3] = {0, 0, 0};
  for (int q = 0; q < 4; q++) {
    const double wyz = st->wyz[q];
    if (wyz == 0) continue;
    for (int a = 0; a < 2; a++) gather_node(lb, st->row[q] + st->ix[a], whole_field, st->wx[a] * wyz, v);
  }
  u[0] = v[0];
  u[1] = v[1];
  u[2] = v[2];
}

static void interpolate_points(lbm_t *lb, const lbm_ibm_plan_t *p, int whole_field, double *u) {
  if (p->s == LBM_STENCIL_2) {
#pragma omp parallel for schedule(static) if (whole_field && p->n > 20000)
    for (long m = 0; m < p->n; m++) {
      if (whole_field && m + PREFETCH_AHEAD < p->n)
        PREFETCH_ROWS(lb->vel[0], lb->vel[1], lb->vel[2], &p->s2[m + PREFETCH_AHEAD], 0);
      interpolate_point2(lb, &p->s2[m], whole_field, u + 3 * m);
    }
  } else {
#pragma omp parallel for schedule(static) if (whole_field && p->n > 20000)
    for (long m = 0; m < p->n; m++) interpolate_point(lb, &p->st[m], whole_field, u + 3 * m);
  }
}

rc_status lbm_ibm_interpolate_plan(lbm_t *lb, const lbm_ibm_plan_t *p, double *u) {
  if (lb->dist) return lbm_ibm_mpi_interpolate(lb, p, u);
  for (int a = 0; a < 3; a++) {
    if (!lb->vel[a]) lb->vel[a] = malloc(sizeof(double) * (size_t)lb->n);
    if (!lb->vel[a]) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
  }
  /* Many points: one pass computing the whole velocity field beats
   * gathering 19 populations for the stencil nodes. */
  /* From now on the lattice step computes that field in its own sweep
   * (lbm_step): the planes are still in cache there. */
  if (lbm_ibm_plan_covers(p, lb)) {
    lb->vel_fused = 1;
    if (lb->vel_time != lb->t) lbm_velocity_field(lb, lb->vel[0], lb->vel[1], lb->vel[2]);
    interpolate_points(lb, p, 1, u);
    return RC_OK;
  }
  lb->vel_fused = 0;
  if (!lb->vel_stamp) {
    lb->vel_stamp = calloc((size_t)lb->n, sizeof(unsigned));
    if (!lb->vel_stamp) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
    lb->vel_epoch = 0;
  }
  if (++lb->vel_epoch == 0) { /* wrapped: every stamp is stale again */
    memset(lb->vel_stamp, 0, sizeof(unsigned) * (size_t)lb->n);
    lb->vel_epoch = 1;
  }
  interpolate_points(lb, p, 0, u); /* serial: the cache is shared */
  return RC_OK;
}

/* One-shot forms: a plan for this call only. */
static rc_status one_shot(lbm_t *lb, lbm_stencil s, const double *x, long n, const double *f,
                          double *u) {
  lbm_ibm_plan_t *p = NULL;
  RC_TRY(lbm_ibm_plan_create(s, &p));
  rc_status st = lbm_ibm_plan_update(p, lb, x, n);
  if (st == RC_OK) st = f ? lbm_ibm_spread_plan(lb, p, f) : lbm_ibm_interpolate_plan(lb, p, u);
  lbm_ibm_plan_free(p);
  return st;
}

rc_status lbm_ibm_spread(lbm_t *lb, lbm_stencil s, const double *x, const double *f, long n) {
  if (!lb->force[0] && !lb->dist)
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  return one_shot(lb, s, x, n, f, NULL);
}

rc_status lbm_ibm_interpolate(lbm_t *lb, lbm_stencil s, const double *x, double *u, long n) {
  return one_shot(lb, s, x, n, NULL, u);
}
