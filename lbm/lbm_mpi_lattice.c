/* The decomposed lattice: storage with ghosts, time stepping, walls,
 * guards and the gathered state (see lbm_mpi.h). */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "lbm_balance.h"
#include "lbm_mpi.h"

/* Index of grid position c in rank_at. */
static int grid_index(const lbm_dist_t *d, const int c[3]) {
  return (c[0] * d->dims[1] + c[1]) * d->dims[2] + c[2];
}

rc_status lbm_mpi_create(lbm_t *lb) {
  const lbm_params_t *p = &lb->p;
  lbm_dist_t *d = calloc(1, sizeof *d);
  if (!d) return rc_error(RC_ENOMEM, "lattice: out of memory");
  lb->dist = d;
  d->nranks = rc_par_size();
  d->rank = rc_par_rank();
  const int box[3] = {p->nx, p->ny, p->nz};
  RC_TRY(lbm_mpi_choose_dims(box, d->nranks, p->dims, d->dims));
  const int periodic[3] = {1, 1, !p->walls};
  RC_TRY(rc_cart_create(d->dims, periodic, &d->cart));
  rc_cart_coords(d->cart, d->rank, d->coords);
  for (int a = 0; a < 3; a++) {
    d->cut[a] = malloc(sizeof(int) * (size_t)(d->dims[a] + 1));
    if (!d->cut[a]) return rc_error(RC_ENOMEM, "lattice: out of memory");
    RC_TRY(lbm_mpi_axis_cuts(box, a, d->dims, p->plane_work[a], d->cut[a]));
    d->lo[a] = d->cut[a][d->coords[a]];
    d->n[a] = d->cut[a][d->coords[a] + 1] - d->lo[a];
    d->a[a] = d->n[a] + 2;
  }
  /* the rank at each grid position, for lbm_point_rank */
  d->rank_at = malloc(sizeof(int) * (size_t)d->nranks);
  if (!d->rank_at) return rc_error(RC_ENOMEM, "lattice: out of memory");
  for (int r = 0; r < d->nranks; r++) {
    int c[3];
    rc_cart_coords(d->cart, r, c);
    d->rank_at[grid_index(d, c)] = r;
  }
  d->a[0] = (LBM_MPI_X0 + d->n[0] + 1 + 7) / 8 * 8;
  d->nloc = (long)d->a[0] * d->a[1] * d->a[2];
  /* the serial lattice's padding against cache-set aliasing */
  d->stride = ((d->nloc + 7) / 8) * 8 + 8 * 3;
  size_t bytes = (size_t)d->stride * Q * sizeof(double);
  d->mem = aligned_alloc(64, (bytes + 63) / 64 * 64);
  if (!d->mem)
    return rc_error(RC_ENOMEM, "subdomain %dx%dx%d: cannot allocate %.1f MiB", d->n[0], d->n[1],
                    d->n[2], (double)bytes / 1048576.0);
  /* ghosts never read are NaN: a wrong link shows at once */
  for (size_t k = 0; k < (size_t)d->stride * Q; k++) d->mem[k] = NAN;
  for (int i = 0; i < Q; i++) d->f[i] = d->mem + (long)i * d->stride;
  d->wall_lo = p->walls && d->lo[2] == 0;
  d->wall_hi = p->walls && d->lo[2] + d->n[2] == p->nz;
  if (p->force_field) RC_TRY(lbm_mpi_field_create(lb));
  return lbm_mpi_halo_create(lb);
}

void lbm_mpi_free(lbm_dist_t *d) {
  if (!d) return;
  lbm_mpi_halo_free(d);
  lbm_mpi_field_free(d);
  rc_cart_free(d->cart);
  for (int a = 0; a < 3; a++) free(d->cut[a]);
  free(d->rank_at);
  free(d->mem);
  free(d);
}

int lbm_point_rank(const lbm_t *lb, const double x[3]) {
  const lbm_dist_t *d = lb->dist;
  if (!d) return 0;
  const int box[3] = {lb->p.nx, lb->p.ny, lb->p.nz};
  int c[3];
  for (int a = 0; a < 3; a++) {
    const int i = lbm_balance_plane(x[a], box[a]);
    int lo = 0, hi = d->dims[a] - 1; /* the slab whose planes hold i */
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (d->cut[a][mid] <= i) lo = mid;
      else hi = mid - 1;
    }
    c[a] = lo;
  }
  return d->rank_at[grid_index(d, c)];
}

static long global_idx(const lbm_t *lb, int x, int y, int z) {
  const lbm_dist_t *d = lb->dist;
  return (d->lo[0] + x) + (long)lb->p.nx * ((d->lo[1] + y) + (long)lb->p.ny * (d->lo[2] + z));
}

rc_status lbm_mpi_init(lbm_t *lb, const double *rho, const double *u) {
  lbm_dist_t *d = lb->dist;
  rc_status st = RC_OK;
  for (int z = 0; z < d->n[2] && st == RC_OK; z++)
    for (int y = 0; y < d->n[1] && st == RC_OK; y++)
      for (int x = 0; x < d->n[0]; x++) {
        const long k = global_idx(lb, x, y, z), l = lbm_mpi_idx(d, x, y, z);
        const double r = rho ? rho[k] : 1.0;
        const double v[3] = {u ? u[3 * k] : 0, u ? u[3 * k + 1] : 0, u ? u[3 * k + 2] : 0};
        if (!isfinite(r) || !(r > 0) || !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2])) {
          st = rc_error(RC_EINPUT,
                        "initial state at node %ld: rho = %g, u = (%g, %g, %g) not allowed", k, r,
                        v[0], v[1], v[2]);
          break;
        }
        for (int i = 0; i < Q; i++) d->f[i][l] = lbm_feq(i, r, v);
      }
  st = rc_par_agree(st);
  lb->t = 0;
  lb->vel_time = -1;
  lb->wall_steps = 0;
  lbm_mpi_wall_reset(lb);
  return st;
}

int lbm_mpi_threads(const lbm_t *lb) {
  const lbm_dist_t *d = lb->dist;
  const long n = (long)d->n[0] * d->n[1] * d->n[2];
  return lb->p.nthreads > 0 ? lb->p.nthreads : (n < 16384 ? 1 : omp_get_max_threads());
}

/* Read pointers of row (y, z): the serial kernel's addressing, with the
 * ghosts in place of the periodic wrap and bounce-back where the global
 * z leaves a walled box. */
void lbm_mpi_row_setup(const lbm_t *lb, int odd, int y, int z, double *q[Q]) {
  const lbm_dist_t *d = lb->dist;
  const long row = lbm_mpi_idx(d, 0, y, z);
  const int gz = d->lo[2] + z, nz = lb->p.nz;
  for (int i = 0; i < Q; i++) {
    if (!odd) {
      q[i] = d->f[i] + row;
      continue;
    }
    const int zz = gz - CZ[i];
    if (lb->p.walls && (zz < 0 || zz >= nz)) {
      q[i] = d->f[i] + row;
      continue;
    }
    q[i] = d->f[lbm_opp(i)] + lbm_mpi_idx(d, -CX[i], y - CY[i], z - CZ[i]);
  }
}

static void kernel(lbm_t *lb, lbm_reduce_t *out) {
  const lbm_dist_t *d = lb->dist;
  const int odd = (int)(lb->t & 1);
  lbm_kparams_t kp;
  int fmode;
  lbm_kernel_setup(lb, &kp, &fmode);
  double mass = 0, umax2 = 0, dmax = 0;
  const long rows = (long)d->n[1] * d->n[2];
  const int nt = lbm_mpi_threads(lb);
#pragma omp parallel for schedule(static) reduction(+ : mass) \
    reduction(max : umax2, dmax) num_threads(nt)
  for (long rz = 0; rz < rows; rz++) {
    lbm_reduce_t r = {0, 0, 0};
    double *q[Q];
    const int y = (int)(rz % d->n[1]), z = (int)(rz / d->n[1]);
    lbm_mpi_row_setup(lb, odd, y, z, q);
    /* a row the cells' forces reach takes the field, as in the serial kernel */
    if (d->force[0] && d->frow[rz]) {
      const long row = lbm_mpi_idx(d, 0, y, z);
      lbm_kernel_run_field(q, d->n[0], &kp, d->force[0] + row, d->force[1] + row,
                           d->force[2] + row, &r);
    } else {
      lbm_kernel_run(q, d->n[0], &kp, fmode, &r);
    }
    mass += r.mass;
    umax2 = r.umax2 > umax2 ? r.umax2 : umax2;
    dmax = r.drhomax > dmax ? r.drhomax : dmax;
  }
  /* mass only feeds the NaN test; it is this rank's and never reported */
  out->mass = mass;
  out->umax2 = umax2;
  out->drhomax = dmax;
}

/* lbm_walls.c's pass on this rank's wall planes, the momentum summed
 * exactly: the same slots, the same moving-wall term. */
static void wall_pass(lbm_t *lb, int add, int count) {
  lbm_dist_t *d = lb->dist;
  for (int side = 0; side < 2; side++) {
    if (!(side ? d->wall_hi : d->wall_lo)) continue;
    const int z = side ? d->n[2] - 1 : 0, cz = side ? 1 : -1;
    const double *delta = side ? lb->delta_top : lb->delta_bot;
    for (int i = 1; i < Q; i++) {
      if (CZ[i] != cz) continue;
      const double dl = delta[i];
      /* one exact sum per direction, then +-1 times it per component: the
       * same integers as converting c_a t term by term (rounding is
       * symmetric), at one conversion per link */
      rc_fixsum_t sum;
      rc_fixsum_zero(&sum);
      for (int y = 0; y < d->n[1]; y++) {
        double *slot = d->f[lbm_opp(i)] + lbm_mpi_idx(d, 0, y, z);
        for (int x = 0; x < d->n[0]; x++) {
          if (count) rc_fixsum_add(&sum, 2.0 * slot[x] + dl);
          if (add) slot[x] += dl;
        }
      }
      if (!count) continue;
      const int c[3] = {CX[i], CY[i], CZ[i]};
      for (int a = 0; a < 3; a++) {
        if (!c[a]) continue;
        rc_fixsum_t v = sum;
        if (c[a] < 0) v.v = -v.v;
        rc_fixsum_merge(&d->wall[side][a], &v);
      }
    }
  }
}

void lbm_mpi_node_populations(const lbm_t *lb, int x, int y, int z, double f[Q]) {
  const lbm_dist_t *d = lb->dist;
  const long k = lbm_mpi_idx(d, x, y, z);
  if (!(lb->t & 1)) {
    for (int i = 0; i < Q; i++) f[i] = d->f[i][k];
    return;
  }
  const int gz = d->lo[2] + z, nz = lb->p.nz;
  for (int i = 0; i < Q; i++) {
    const int zz = gz - CZ[i];
    if (lb->p.walls && (zz < 0 || zz >= nz)) {
      const double *delta = zz < 0 ? lb->delta_bot : lb->delta_top;
      f[i] = d->f[i][k] + delta[lbm_opp(i)];
      continue;
    }
    f[i] = d->f[lbm_opp(i)][lbm_mpi_idx(d, x - CX[i], y - CY[i], z - CZ[i])];
  }
}

static void node_moments(const lbm_t *lb, int x, int y, int z, double *rho, double u[3]) {
  double f[Q], F[3];
  lbm_mpi_node_populations(lb, x, y, z, f);
  lbm_mpi_site_force(lb, lbm_mpi_idx(lb->dist, x, y, z), F);
  lbm_moments_of(f, F, rho, u);
}

/* The first node of the lattice (global x fastest) that fails a guard
 * names the stop on every rank. */
static rc_status guard_trip(const lbm_t *lb) {
  const lbm_dist_t *d = lb->dist;
  long first = -1;
  int fx = 0, fy = 0, fz = 0;
  for (int z = 0; z < d->n[2] && first < 0; z++)
    for (int y = 0; y < d->n[1] && first < 0; y++)
      for (int x = 0; x < d->n[0]; x++) {
        double rho, u[3];
        node_moments(lb, x, y, z, &rho, u);
        if (lbm_guard_node(lb, d->lo[0] + x, d->lo[1] + y, d->lo[2] + z, rho, u) != RC_OK) {
          first = global_idx(lb, x, y, z);
          fx = x;
          fy = y;
          fz = z;
          break;
        }
      }
  long g = first >= 0 ? first : lbm_nodes(lb);
  RC_TRY(rc_par_min_long(&g, 1));
  rc_status st;
  if (g == lbm_nodes(lb)) {
    st = rc_error(RC_EUNSTABLE,
                  "unstable at step %ld: the lattice sum of rho is not finite; "
                  "lower the driving or raise [fluid] tau", lb->t);
    return st;
  }
  /* the owner of that node says it */
  int owner = g == first ? d->rank : d->nranks;
  double rho, u[3];
  if (g == first) {
    node_moments(lb, fx, fy, fz, &rho, u);
    st = lbm_guard_node(lb, d->lo[0] + fx, d->lo[1] + fy, d->lo[2] + fz, rho, u);
  } else {
    st = RC_EUNSTABLE;
  }
  int who = -owner;
  RC_TRY(rc_par_max_int(&who, 1));
  return rc_par_bcast_status(st, -who);
}

rc_status lbm_mpi_step(lbm_t *lb, long n) {
  const double u2 = lb->p.max_velocity * lb->p.max_velocity;
  for (long s = 0; s < n; s++) {
    const int odd = (int)(lb->t & 1);
    lbm_reduce_t r;
    if (lb->p.walls && odd) wall_pass(lb, 1, 0);
    kernel(lb, &r);
    if (lb->p.walls) wall_pass(lb, odd, 1);
    /* an even step leaves what the neighbours' odd step reads in our own
     * sites; an odd step leaves theirs in our ghosts */
    rc_status st = odd ? lbm_mpi_halo_reverse(lb) : lbm_mpi_halo_forward(lb);
    lb->wall_steps++;
    lb->t++;
    lb->last = r;
    lbm_peaks_note(lb, &r);
    lb->vel_time = -1;
    /* one reduction a step decides for all ranks at the same step: a
     * failed exchange (bit 1) or a tripped guard (bit 0) anywhere */
    int bad = !(isfinite(r.mass) && r.umax2 <= u2 && r.drhomax <= lb->p.max_density_dev);
    bad |= (st != RC_OK) << 1;
    RC_TRY(rc_par_max_int(&bad, 1));
    if (bad & 2) return rc_par_agree(st); /* the failed rank's line, on every rank */
    if (bad) return guard_trip(lb);
  }
  return RC_OK;
}

void lbm_mpi_rank_box(const lbm_dist_t *d, int r, int lo[3], int n[3]) {
  int c[3];
  rc_cart_coords(d->cart, r, c);
  for (int a = 0; a < 3; a++) {
    lo[a] = d->cut[a][c[a]];
    n[a] = d->cut[a][c[a] + 1] - lo[a];
  }
}

/* Gathers `per` doubles per own site (from pack) into `out` on rank 0,
 * laid out [j][global node] for j < per. */
static rc_status gather_sites(const lbm_t *lb, int per,
                              void (*pack)(const lbm_t *, int, int, int, double *),
                              double *out) {
  const lbm_dist_t *d = lb->dist;
  const long nown = (long)d->n[0] * d->n[1] * d->n[2];
  double *send = malloc(sizeof(double) * (size_t)(per * nown + 1));
  long *counts = NULL;
  double *recv = NULL;
  const long total = lbm_nodes(lb) * per;
  rc_status st = send ? RC_OK : rc_error(RC_ENOMEM, "gather: out of memory");
  if (st == RC_OK && d->rank == 0) {
    counts = malloc(sizeof(long) * (size_t)d->nranks);
    recv = malloc(sizeof(double) * (size_t)total);
    if (!counts || !recv) st = rc_error(RC_ENOMEM, "gather to rank 0: out of memory");
  }
  st = rc_par_agree(st);
  if (st == RC_OK) {
    long m = 0;
    for (int z = 0; z < d->n[2]; z++)
      for (int y = 0; y < d->n[1]; y++)
        for (int x = 0; x < d->n[0]; x++, m++) {
          double v[Q];
          pack(lb, x, y, z, v);
          for (int j = 0; j < per; j++) send[(long)j * nown + m] = v[j];
        }
    if (d->rank == 0)
      for (int r = 0; r < d->nranks; r++) {
        int lo[3], n[3];
        lbm_mpi_rank_box(d, r, lo, n);
        counts[r] = (long)per * n[0] * n[1] * n[2];
      }
    st = rc_par_gather_double(send, per * nown, recv, counts);
  }
  if (st == RC_OK && d->rank == 0) {
    const long N = lbm_nodes(lb);
    long at = 0;
    for (int r = 0; r < d->nranks; r++) {
      int lo[3], n[3];
      lbm_mpi_rank_box(d, r, lo, n);
      const long nr = (long)n[0] * n[1] * n[2];
      for (int j = 0; j < per; j++)
        for (int z = 0; z < n[2]; z++)
          for (int y = 0; y < n[1]; y++)
            for (int x = 0; x < n[0]; x++) {
              const long g = (lo[0] + x) + (long)lb->p.nx * ((lo[1] + y) + (long)lb->p.ny * (lo[2] + z));
              out[(long)j * N + g] = recv[at + (long)j * nr + x + (long)n[0] * (y + (long)n[1] * z)];
            }
      at += per * nr;
    }
  }
  free(send);
  free(counts);
  free(recv);
  return st;
}

static void pack_slots(const lbm_t *lb, int x, int y, int z, double *v) {
  const long k = lbm_mpi_idx(lb->dist, x, y, z);
  for (int i = 0; i < Q; i++) v[i] = lb->dist->f[i][k];
}

rc_status lbm_mpi_state_get(const lbm_t *lb, double *buf) {
  /* either parity keeps a site's 19 slots at the site itself (the odd
   * step's writes into ghosts went home in the reverse exchange), which
   * is the serial lattice's internal layout */
  return gather_sites(lb, Q, pack_slots, buf);
}

rc_status lbm_mpi_state_set(lbm_t *lb, const double *buf, long time) {
  lbm_dist_t *d = lb->dist;
  const long N = lbm_nodes(lb);
  for (int z = 0; z < d->n[2]; z++)
    for (int y = 0; y < d->n[1]; y++)
      for (int x = 0; x < d->n[0]; x++) {
        const long g = global_idx(lb, x, y, z), l = lbm_mpi_idx(d, x, y, z);
        for (int i = 0; i < Q; i++) d->f[i][l] = buf[(long)i * N + g];
      }
  return lbm_mpi_state_after_set(lb, time);
}

rc_status lbm_mpi_state_after_set(lbm_t *lb, long time) {
  lb->t = time;
  lb->vel_time = -1;
  lb->wall_steps = 0;
  lbm_mpi_wall_reset(lb);
  /* at odd time the next step reads the neighbours' slots from our ghosts */
  return rc_par_agree((time & 1) ? lbm_mpi_halo_forward(lb) : RC_OK);
}

/* Population i of every own site, packed (z, y, x) row-major: the rank's
 * block of the [nz][ny][nx] array the file holds for i. */
static void own_block(lbm_t *lb, int i, double *buf, int to_lattice) {
  lbm_dist_t *d = lb->dist;
  long m = 0;
  for (int z = 0; z < d->n[2]; z++)
    for (int y = 0; y < d->n[1]; y++)
      for (int x = 0; x < d->n[0]; x++, m++) {
        double *slot = &d->f[i][lbm_mpi_idx(d, x, y, z)];
        if (to_lattice)
          *slot = buf[m];
        else
          buf[m] = *slot;
      }
}

rc_status lbm_mpi_state_file(lbm_t *lb, const char *path, long long offset, int write) {
  lbm_dist_t *d = lb->dist;
  const long nown = (long)d->n[0] * d->n[1] * d->n[2];
  const long full[3] = {lb->p.nz, lb->p.ny, lb->p.nx}, start[3] = {d->lo[2], d->lo[1], d->lo[0]},
             count[3] = {d->n[2], d->n[1], d->n[0]};
  double *buf = malloc(sizeof(double) * (size_t)(nown + 1));
  rc_status st = rc_par_agree(buf ? RC_OK : rc_error(RC_ENOMEM, "checkpoint: out of memory"));
  rc_par_file_t *f = NULL;
  if (st == RC_OK) st = rc_par_agree(rc_par_file_open(path, write, &f));
  for (int i = 0; st == RC_OK && i < Q; i++) {
    if (write) own_block(lb, i, buf, 0);
    st = rc_par_file_block(f, write, offset + (long long)sizeof(double) * i * lbm_nodes(lb),
                           sizeof(double), full, start, count, buf);
    st = rc_par_agree(st);
    if (st == RC_OK && !write) own_block(lb, i, buf, 1);
  }
  const rc_status sc = f ? rc_par_agree(rc_par_file_close(f)) : RC_OK;
  free(buf);
  return st != RC_OK ? st : sc;
}

static void pack_moments(const lbm_t *lb, int x, int y, int z, double *v) {
  node_moments(lb, x, y, z, &v[0], v + 1);
}

rc_status lbm_mpi_moments(const lbm_t *lb, double *rho, double *u) {
  const long N = lbm_nodes(lb);
  double *all = NULL;
  rc_status st = RC_OK;
  if (lb->dist->rank == 0) {
    all = malloc(sizeof(double) * 4 * (size_t)N);
    if (!all) st = rc_error(RC_ENOMEM, "moments: out of memory");
  }
  st = rc_par_agree(st);
  if (st == RC_OK) st = gather_sites(lb, 4, pack_moments, all);
  if (st == RC_OK && all)
    for (long k = 0; k < N; k++) {
      if (rho) rho[k] = all[k];
      if (u)
        for (int a = 0; a < 3; a++) u[3 * k + a] = all[(long)(a + 1) * N + k];
    }
  free(all);
  return st;
}

rc_status lbm_mpi_moments_file(const lbm_t *lb, const char *path, long long off_u,
                               long long off_rho) {
  return lbm_moments_block_file(lb, path, off_u, off_rho, lb->dist->lo, lb->dist->n,
                                node_moments);
}
