#include "lbm_ibm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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

typedef struct {
  int ix[4], iy[4], iz[4];
  double wx[4], wy[4], wz[4];
  int width;
} stencil_t;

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
  if (!lb->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  for (int a = 0; a < 3; a++) memset(lb->force[a], 0, sizeof(double) * (size_t)lb->n);
  return RC_OK;
}

struct lbm_ibm_plan_s {
  lbm_stencil s;
  long n, cap;
  long first_bad; /* lowest point whose stencil failed in the last update, or -1 */
  stencil_t *st;
};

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
  free(p);
}

rc_status lbm_ibm_plan_update(lbm_ibm_plan_t *p, const lbm_t *lb, const double *x, long n) {
  if (n > p->cap) {
    stencil_t *st = realloc(p->st, sizeof(stencil_t) * (size_t)n);
    if (!st) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
    p->st = st;
    p->cap = n;
  }
  p->n = n;
  long first = n;
#pragma omp parallel for schedule(static) reduction(min : first) if (n > 20000)
  for (long m = 0; m < n; m++)
    if (stencil_at(lb, p->s, x + 3 * m, m, &p->st[m]) != RC_OK && m < first) first = m;
  p->first_bad = first < n ? first : -1;
  /* the message of the lowest failing point, whatever the thread order */
  return first < n ? stencil_at(lb, p->s, x + 3 * first, first, &p->st[first]) : RC_OK;
}

long lbm_ibm_plan_first_bad(const lbm_ibm_plan_t *p) { return p->first_bad;
}

static inline void spread_point(lbm_t *lb, const stencil_t *st, const double *fm) {
  double *restrict F0 = lb->force[0], *restrict F1 = lb->force[1], *restrict F2 = lb->force[2];
  const double F[3] = {fm[0], fm[1], fm[2]};
  for (int c = 0; c < st->width; c++)
    for (int b = 0; b < st->width; b++) {
      const double wyz = st->wy[b] * st->wz[c];
      if (wyz == 0) continue;
      const long row = lbm_idx(lb, 0, st->iy[b], st->iz[c]);
      for (int a = 0; a < st->width; a++) {
        const double w = st->wx[a] * wyz;
        const long k = row + st->ix[a];
        F0[k] += w * F[0];
        F1[k] += w * F[1];
        F2[k] += w * F[2];
      }
    }
}

rc_status lbm_ibm_spread_plan(lbm_t *lb, const lbm_ibm_plan_t *p, const double *f) {
  if (!lb->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  /* serial: a slab-parallel scatter (even z slabs, then odd) measured
   * slower here (bench coupled: 9.9 against 8.4 ms per step) */
  for (long m = 0; m < p->n; m++) spread_point(lb, &p->st[m], f + 3 * m);
  return RC_OK;
}

rc_status lbm_ibm_clear_plan(lbm_t *lb, const lbm_ibm_plan_t *p) {
  if (!lb->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  const double width = (double)p->s;
  if ((double)p->n * width * width * width > 0.25 * (double)lb->n) return lbm_ibm_clear(lb);
  double *restrict F0 = lb->force[0], *restrict F1 = lb->force[1], *restrict F2 = lb->force[2];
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
static inline void node_velocity_cached(lbm_t *lb, long k, int x, int y, int z, double un[3]) {
  if (lb->vel_stamp[k] != lb->vel_epoch) {
    double rho, v[3];
    lbm_node_moments(lb, x, y, z, &rho, v);
    lb->vel[0][k] = v[0];
    lb->vel[1][k] = v[1];
    lb->vel[2][k] = v[2];
    lb->vel_stamp[k] = lb->vel_epoch;
  }
  un[0] = lb->vel[0][k];
  un[1] = lb->vel[1][k];
  un[2] = lb->vel[2][k];
}

static void interpolate_point(lbm_t *lb, const stencil_t *st, int whole_field, double *u) {
  double v[3] = {0, 0, 0};
  for (int c = 0; c < st->width; c++)
    for (int b = 0; b < st->width; b++) {
      const double wyz = st->wy[b] * st->wz[c];
      if (wyz == 0) continue;
      const long row = lbm_idx(lb, 0, st->iy[b], st->iz[c]);
      for (int a = 0; a < st->width; a++) {
        const long k = row + st->ix[a];
        double un[3];
        if (whole_field) {
          un[0] = lb->vel[0][k];
          un[1] = lb->vel[1][k];
          un[2] = lb->vel[2][k];
        } else {
          node_velocity_cached(lb, k, st->ix[a], st->iy[b], st->iz[c], un);
        }
        const double w = st->wx[a] * wyz;
        v[0] += w * un[0];
        v[1] += w * un[1];
        v[2] += w * un[2];
      }
    }
  u[0] = v[0];
  u[1] = v[1];
  u[2] = v[2];
}

rc_status lbm_ibm_interpolate_plan(lbm_t *lb, const lbm_ibm_plan_t *p, double *u) {
  for (int a = 0; a < 3; a++) {
    if (!lb->vel[a]) lb->vel[a] = malloc(sizeof(double) * (size_t)lb->n);
    if (!lb->vel[a]) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
  }
  /* Many points: one pass computing the whole velocity field beats
   * gathering 19 populations for the stencil nodes. */
  const double width = (double)p->s;
  if ((double)p->n * width * width * width > 0.25 * (double)lb->n) {
    lbm_velocity_field(lb, lb->vel[0], lb->vel[1], lb->vel[2]);
#pragma omp parallel for schedule(static) if (p->n > 20000)
    for (long m = 0; m < p->n; m++) interpolate_point(lb, &p->st[m], 1, u + 3 * m);
    return RC_OK;
  }
  if (!lb->vel_stamp) {
    lb->vel_stamp = calloc((size_t)lb->n, sizeof(unsigned));
    if (!lb->vel_stamp) return rc_error(RC_ENOMEM, "immersed boundary: out of memory");
    lb->vel_epoch = 0;
  }
  if (++lb->vel_epoch == 0) { /* wrapped: every stamp is stale again */
    memset(lb->vel_stamp, 0, sizeof(unsigned) * (size_t)lb->n);
    lb->vel_epoch = 1;
  }
  for (long m = 0; m < p->n; m++) interpolate_point(lb, &p->st[m], 0, u + 3 * m);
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
  if (!lb->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  return one_shot(lb, s, x, n, f, NULL);
}

rc_status lbm_ibm_interpolate(lbm_t *lb, lbm_stencil s, const double *x, double *u, long n) {
  return one_shot(lb, s, x, n, NULL, u);
}
