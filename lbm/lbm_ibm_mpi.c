/* Spreading and interpolation on the decomposed lattice (see
 * lbm_ibm_impl.h), bitwise those of the serial lattice for any process
 * grid.
 *
 * Every rank holds every point, and the stencils in global indices of
 * the points within its reach (groups out of reach are left out by the
 * plan's update, lbm_ibm_mpi_reaches).  Spreading: each rank walks the points
 * in the serial scatter's order (those within one z half in point order,
 * then those that straddle it) and adds only into its own sites, so each
 * site's sum has the serial terms in the serial order; no partial sum
 * crosses ranks.  Interpolation: the rank that owns the first site of a
 * point's stencil computes its velocity from its own sites and the ghost
 * layer above them (lbm_mpi_field.c), in the serial stencil order; every
 * other rank leaves +0.0, and one bitwise-OR reduction hands every value
 * to every rank (the cells' state is replicated). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lbm_ibm_impl.h"
#include "lbm_mpi.h"

rc_status lbm_ibm_mpi_clear(lbm_t *lb) {
  if (!lb->dist->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  lb->vel_time = -1;
  lbm_mpi_force_clear(lb);
  return RC_OK;
}

/* Local offset of global coordinate g along axis a if it is an own site,
 * else -1. */
static inline int own(const lbm_dist_t *d, int a, int g) {
  const int l = g - d->lo[a];
  return l >= 0 && l < d->n[a] ? l : -1;
}

/* The serial mark_rows on own rows: every (y, z) row a stencil touches,
 * zero weights included. */
static void mark_rows(const lbm_t *lb, const lbm_ibm_plan_t *p) {
  lbm_dist_t *d = lb->dist;
  const long nx = lb->p.nx, ny = lb->p.ny;
  if (lbm_ibm_plan_covers(p, lb)) {
    memset(d->frow, 1, (size_t)d->n[1] * d->n[2]);
    return;
  }
  for (long m = 0; m < p->n; m++) {
    if (p->part[m] == PART_AWAY) continue;
    const int w = p->s == LBM_STENCIL_2 ? 2 : p->st[m].width;
    for (int c = 0; c < w; c++)
      for (int b = 0; b < w; b++) {
        int gy, gz;
        if (p->s == LBM_STENCIL_2) {
          const long row = p->s2[m].row[2 * c + b];
          gy = (int)((row / nx) % ny);
          gz = (int)(row / (nx * ny));
        } else {
          gy = p->st[m].iy[b];
          gz = p->st[m].iz[c];
        }
        const int ly = own(d, 1, gy), lz = own(d, 2, gz);
        if (ly >= 0 && lz >= 0) d->frow[(long)lz * d->n[1] + ly] = 1;
      }
  }
}

/* Does [a0, a1] (global sites along an axis of N, wrapped when periodic,
 * else clamped into the walls' [0, N)) meet the interior [lo, lo + n)? */
static int meets(long a0, long a1, int N, int periodic, int lo, int n) {
  const long hi = lo + n;
  if (!periodic) {
    if (a0 < 0) a0 = 0;
    if (a1 > N - 1) a1 = N - 1;
    return a0 < hi && a1 >= lo;
  }
  if (a1 - a0 + 1 >= N) return 1;
  const long s = ((a0 % N) + N) % N, e = s + (a1 - a0);
  return (s < hi && e >= lo) || e - N >= lo;
}

int lbm_ibm_mpi_bbox(const double *x, long n, double lo[3], double hi[3]) {
  for (int a = 0; a < 3; a++) lo[a] = hi[a] = n > 0 ? x[a] : 0;
  for (long m = 0; m < n; m++)
    for (int a = 0; a < 3; a++) {
      const double v = x[3 * m + a];
      if (!isfinite(v)) return 0;
      if (v < lo[a]) lo[a] = v;
      if (v > hi[a]) hi[a] = v;
    }
  return 1;
}

int lbm_ibm_mpi_box_reaches(const lbm_t *lb, lbm_stencil s, const double lo[3],
                            const double hi[3], int finite, const int blo[3], const int bn[3]) {
  const int N[3] = {lb->p.nx, lb->p.ny, lb->p.nz};
  if (bn[0] == N[0] && bn[1] == N[1] && bn[2] == N[2]) return 1; /* one rank: all */
  if (!finite) return 1;
  for (int a = 0; a < 3; a++) {
    const int periodic = a < 2 || !lb->p.walls;
    /* a stencil's failure (every weight beyond a wall: z <= -1 or z >= N
     * for 2 points, further out for 3 and 4) is every rank's */
    if (!periodic && (lo[a] <= -1 || hi[a] >= N[a])) return 1;
    /* a stencil's sites: floor(x), floor(x) + 1 for 2 points; within
     * floor(x) - 1 .. floor(x) + 2 for 3 (round(x) -+ 1) and 4 */
    const long below = s == LBM_STENCIL_2 ? 0 : 1, above = s == LBM_STENCIL_2 ? 1 : 2;
    if (!meets((long)floor(lo[a]) - below, (long)floor(hi[a]) + above, N[a], periodic, blo[a],
               bn[a]))
      return 0;
  }
  return 1;
}

int lbm_ibm_mpi_reaches(const lbm_t *lb, lbm_stencil s, const double *x, long n) {
  if (!lb->dist || n <= 0) return 1;
  double lo[3], hi[3];
  const int finite = lbm_ibm_mpi_bbox(x, n, lo, hi);
  return lbm_ibm_mpi_box_reaches(lb, s, lo, hi, finite, lb->dist->lo, lb->dist->n);
}

static inline void add(lbm_dist_t *d, int gx, int ly, int lz, double w, const double *f) {
  const int lx = own(d, 0, gx);
  if (lx < 0) return;
  const long k = lbm_mpi_idx(d, lx, ly, lz);
  d->force[0][k] += w * f[0];
  d->force[1][k] += w * f[1];
  d->force[2][k] += w * f[2];
}

/* spread_point2 / spread_point of lbm_ibm.c, into own sites only */
static void spread_one(const lbm_t *lb, const lbm_ibm_plan_t *p, long m, const double *f) {
  lbm_dist_t *d = lb->dist;
  if (p->s == LBM_STENCIL_2) {
    const stencil2_t *st = &p->s2[m];
    const long nx = lb->p.nx, ny = lb->p.ny;
    for (int q = 0; q < 4; q++) {
      const double wyz = st->wyz[q];
      if (wyz == 0) continue;
      const int ly = own(d, 1, (int)((st->row[q] / nx) % ny)), lz = own(d, 2, (int)(st->row[q] / (nx * ny)));
      if (ly < 0 || lz < 0) continue;
      for (int a = 0; a < 2; a++) add(d, st->ix[a], ly, lz, st->wx[a] * wyz, f);
    }
    return;
  }
  const stencil_t *st = &p->st[m];
  for (int c = 0; c < st->width; c++)
    for (int b = 0; b < st->width; b++) {
      const double wyz = st->wy[b] * st->wz[c];
      if (wyz == 0) continue;
      const int ly = own(d, 1, st->iy[b]), lz = own(d, 2, st->iz[c]);
      if (ly < 0 || lz < 0) continue;
      for (int a = 0; a < st->width; a++) add(d, st->ix[a], ly, lz, st->wx[a] * wyz, f);
    }
}

rc_status lbm_ibm_mpi_spread(lbm_t *lb, const lbm_ibm_plan_t *p, const double *f) {
  if (!lb->dist->force[0])
    return rc_error(RC_EINTERNAL, "immersed boundary needs a lattice with force_field = 1");
  lb->vel_time = -1;
  mark_rows(lb, p);
  /* a site lies in one z half: it sums that half's points in point order,
   * then the straddling ones, whichever threads ran the halves */
  for (int split = 0; split < 2; split++)
    for (long m = 0; m < p->n; m++)
      if (p->part[m] != PART_AWAY && (p->part[m] == PART_SPLIT) == split)
        spread_one(lb, p, m, f + 3 * m);
  return RC_OK;
}

/* Offset into our velocity block of global coordinate g along axis a,
 * where g is at most vw sites above an own site (periodic axes wrap). */
static inline int vlocal(const lbm_dist_t *d, int a, int g, int n) {
  int l = g - d->lo[a];
  if (l < 0) l += n;
  return l;
}

/* interpolate_point2 / interpolate_point of lbm_ibm.c from our block: 1;
 * 0 (and u = +0.0) when the first stencil site is not ours; -1 when a site
 * lies outside the block (a bug, never the input). */
static int interpolate_one(const lbm_t *lb, const lbm_ibm_plan_t *p, long m, double *u) {
  const lbm_dist_t *d = lb->dist;
  const int N[3] = {lb->p.nx, lb->p.ny, lb->p.nz};
  const long nx = N[0], ny = N[1];
  int ix[4] = {0}, iy[4] = {0}, iz[4] = {0}, w;
  double wx[4] = {0}, wy[4] = {0}, wz[4] = {0}, wyz2[4] = {0};
  if (p->s == LBM_STENCIL_2) {
    const stencil2_t *st = &p->s2[m];
    w = 2;
    for (int k = 0; k < 2; k++) {
      ix[k] = st->ix[k];
      wx[k] = st->wx[k];
      iy[k] = (int)((st->row[k] / nx) % ny);
      iz[k] = (int)(st->row[2 * k] / (nx * ny));
    }
    for (int q = 0; q < 4; q++) wyz2[q] = st->wyz[q];
  } else {
    const stencil_t *st = &p->st[m];
    w = st->width;
    for (int k = 0; k < w; k++) {
      ix[k] = st->ix[k];
      iy[k] = st->iy[k];
      iz[k] = st->iz[k];
      wx[k] = st->wx[k];
      wy[k] = st->wy[k];
      wz[k] = st->wz[k];
    }
  }
  if (own(d, 0, ix[0]) < 0 || own(d, 1, iy[0]) < 0 || own(d, 2, iz[0]) < 0) {
    u[0] = u[1] = u[2] = 0.0;
    return 0;
  }
  double v[3] = {0, 0, 0};
  for (int c = 0; c < w; c++)
    for (int b = 0; b < w; b++) {
      /* the 2-point form keeps the products wy[b] wz[c]; the same bits */
      const double wyz = p->s == LBM_STENCIL_2 ? wyz2[2 * c + b] : wy[b] * wz[c];
      if (wyz == 0) continue;
      const int ly = vlocal(d, 1, iy[b], N[1]), lz = vlocal(d, 2, iz[c], N[2]);
      if (ly >= d->va[1] || lz >= d->va[2]) return -1;
      for (int a = 0; a < w; a++) {
        const int lx = vlocal(d, 0, ix[a], N[0]);
        if (lx >= d->va[0]) return -1;
        const long k = lbm_mpi_vidx(d, lx, ly, lz);
        const double wa = wx[a] * wyz;
        v[0] += wa * d->vel[0][k];
        v[1] += wa * d->vel[1][k];
        v[2] += wa * d->vel[2][k];
      }
    }
  u[0] = v[0];
  u[1] = v[1];
  u[2] = v[2];
  return 1;
}

rc_status lbm_ibm_prepare(lbm_t *lb, lbm_stencil s) {
  if (!lb->dist) return RC_OK;
  return lbm_mpi_velocity(lb, (int)s - 1, 0);
}

rc_status lbm_ibm_mpi_interpolate(lbm_t *lb, const lbm_ibm_plan_t *p, double *u) {
  RC_TRY(lbm_mpi_velocity(lb, (int)p->s - 1, lbm_ibm_plan_covers(p, lb)));
  long mine = 0, bad = 0;
  for (long m = 0; m < p->n; m++) {
    if (p->part[m] == PART_AWAY) { /* another rank's */
      u[3 * m] = u[3 * m + 1] = u[3 * m + 2] = 0.0;
      continue;
    }
    const int r = interpolate_one(lb, p, m, u + 3 * m);
    mine += r > 0;
    bad += r < 0;
  }
  /* every point has exactly one owner (the cuts tile the box): one exact
   * sum checks it, and tells every rank of a failure at once */
  rc_fixsum_t t[2];
  rc_fixsum_zero(&t[0]);
  rc_fixsum_zero(&t[1]);
  rc_fixsum_add(&t[0], (double)mine);
  rc_fixsum_add(&t[1], (double)bad);
  RC_TRY(rc_par_sum_fix(t, 2));
  const double owned = rc_fixsum_value(&t[0]), past = rc_fixsum_value(&t[1]);
  if (past > 0 || owned != (double)p->n)
    return rc_error(RC_EINTERNAL, "interpolation at step %ld: %.0f of %ld points found the rank "
                    "owning their first stencil site, %.0f reached past its velocity halo (a "
                    "bug: please report it with the scene)", lb->t, owned, p->n, past);
  return p->local ? RC_OK : rc_par_merge_owned(u, 3 * p->n);
}
