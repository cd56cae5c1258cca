/* Lattice object: creation, initial state, time stepping with guards, and
 * access to the state at the current time in either AA parity. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lbm_impl.h"
#include "lbm_mpi.h"
#include "rc_par.h"

void lbm_params_default(lbm_params_t *p) {
  memset(p, 0, sizeof *p);
  p->nx = p->ny = p->nz = 32;
  p->tau = 1.0;
  p->collision = LBM_BGK;
  p->magic = 3.0 / 16.0;
  p->max_velocity = 0.1;
  p->max_density_dev = 0.05;
}

/* Collision rates and moving-wall terms from the parameters. */
static void lattice_rates(lbm_t *lb) {
  const lbm_params_t *p = &lb->p;
  lb->omega_p = 1.0 / p->tau;
  if (p->collision == LBM_TRT)
    lb->omega_m = 1.0 / (0.5 + p->magic / (p->tau - 0.5));
  else
    lb->omega_m = lb->omega_p;
  lb->has_force = p->force[0] != 0 || p->force[1] != 0 || p->force[2] != 0;
  for (int i = 0; i < Q; i++) {
    lb->delta_top[i] = -6.0 * W[i] * CX[i] * p->wall_velocity;
    lb->delta_bot[i] = +6.0 * W[i] * CX[i] * p->wall_velocity;
  }
}

rc_status lbm_create(const lbm_params_t *p, lbm_t **out) {
  *out = NULL;
  if (p->nx < 1 || p->ny < 1 || p->nz < 1 || (p->walls && p->nz < 2))
    return rc_error(RC_EINPUT, "lattice %dx%dx%d: each size must be >= 1 (nz >= 2 with walls)",
                    p->nx, p->ny, p->nz);
  if (!(p->tau > 0.5))
    return rc_error(RC_EINPUT, "tau = %g: must be > 1/2 (viscosity (tau - 1/2)/3 > 0)",
                    p->tau);
  if (p->collision == LBM_TRT && !(p->magic > 0))
    return rc_error(RC_EINPUT, "TRT magic parameter %g: must be > 0", p->magic);
  for (int a = 0; a < 3; a++)
    if (!isfinite(p->force[a]))
      return rc_error(RC_EINPUT, "body force component %d is not finite", a);
  if (!isfinite(p->wall_velocity))
    return rc_error(RC_EINPUT, "wall velocity is not finite");
  lbm_t *lb = calloc(1, sizeof *lb);
  if (!lb) return rc_error(RC_ENOMEM, "lattice: out of memory");
  lb->vel_time = -1;
  lb->p = *p;
  lb->n = (long)p->nx * p->ny * p->nz;
  if (p->distributed) {
    lattice_rates(lb);
    rc_status st = lbm_mpi_create(lb);
    for (int a = 0; a < 3; a++) lb->p.plane_work[a] = NULL; /* the caller's, read once */
    if (st == RC_OK) st = lbm_mpi_init(lb, NULL, NULL);
    if (st != RC_OK) {
      lbm_free(lb);
      return st;
    }
    *out = lb;
    return RC_OK;
  }
  /* Pad each direction array to a whole number of cache lines plus an odd
   * number of lines, so the 19 streams do not map onto the same cache sets
   * when n is a power of two. */
  lb->stride = ((lb->n + 7) / 8) * 8 + 8 * 3;
  size_t bytes = (size_t)lb->stride * Q * sizeof(double);
  lb->mem = aligned_alloc(64, (bytes + 63) / 64 * 64);
  if (!lb->mem) {
    free(lb);
    return rc_error(RC_ENOMEM, "lattice %dx%dx%d: cannot allocate %.1f MiB",
                    p->nx, p->ny, p->nz, (double)bytes / 1048576.0);
  }
  for (int i = 0; i < Q; i++) lb->f[i] = lb->mem + (long)i * lb->stride;
  if (p->force_field) {
    for (int a = 0; a < 3; a++) {
      lb->force[a] = calloc((size_t)lb->n, sizeof(double));
      if (!lb->force[a]) {
        lbm_free(lb);
        return rc_error(RC_ENOMEM, "lattice: cannot allocate the force field");
      }
    }
    lb->frow = calloc((size_t)p->ny * p->nz, 1); /* the field starts at zero */
    if (!lb->frow) {
      lbm_free(lb);
      return rc_error(RC_ENOMEM, "lattice: cannot allocate the force field");
    }
  }
  lattice_rates(lb);
  rc_status st = lbm_init(lb, NULL, NULL);
  if (st != RC_OK) {
    lbm_free(lb);
    return st;
  }
  *out = lb;
  return RC_OK;
}

void lbm_free(lbm_t *lb) {
  if (!lb) return;
  lbm_mpi_free(lb->dist);
  free(lb->mem);
  for (int a = 0; a < 3; a++) {
    free(lb->force[a]);
    free(lb->vel[a]);
  }
  free(lb->vel_stamp);
  free(lb->frow);
  free(lb);
}

rc_status lbm_init(lbm_t *lb, const double *rho, const double *u) {
  if (lb->dist) return lbm_mpi_init(lb, rho, u);
  for (long k = 0; k < lb->n; k++) {
    const double r = rho ? rho[k] : 1.0;
    const double v[3] = {u ? u[3 * k] : 0, u ? u[3 * k + 1] : 0, u ? u[3 * k + 2] : 0};
    if (!isfinite(r) || !(r > 0) || !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
      return rc_error(RC_EINPUT, "initial state at node %ld: rho = %g, u = (%g, %g, %g) not allowed",
                      k, r, v[0], v[1], v[2]);
    for (int i = 0; i < Q; i++) lb->f[i][k] = lbm_feq(i, r, v);
  }
  lb->t = 0;
  lb->vel_time = -1;
  lbm_wall_reset(lb);
  return RC_OK;
}

long lbm_time(const lbm_t *lb) { return lb->t; }
long lbm_nodes(const lbm_t *lb) { return lb->n; }
const lbm_params_t *lbm_params(const lbm_t *lb) { return &lb->p; }
double lbm_viscosity(const lbm_t *lb) { return (lb->p.tau - 0.5) / 3.0; }
double lbm_bytes_per_update(const lbm_t *lb) {
  (void)lb;
  return Q * 2 * sizeof(double);
}

double *lbm_force_field(lbm_t *lb, int component) {
  lb->vel_time = -1; /* the caller may write the field, anywhere */
  if (lb->frow) memset(lb->frow, 1, (size_t)lb->p.ny * lb->p.nz);
  return component >= 0 && component < 3 ? lb->force[component] : NULL;
}

void lbm_node_populations(const lbm_t *lb, int x, int y, int z, double f[Q]) {
  if (lb->dist) { /* own sites only (global coordinates), else NaN */
    const lbm_dist_t *d = lb->dist;
    const int l[3] = {x - d->lo[0], y - d->lo[1], z - d->lo[2]};
    for (int a = 0; a < 3; a++)
      if (l[a] < 0 || l[a] >= d->n[a]) {
        for (int i = 0; i < Q; i++) f[i] = NAN;
        return;
      }
    lbm_mpi_node_populations(lb, l[0], l[1], l[2], f);
    return;
  }
  const int nx = lb->p.nx, ny = lb->p.ny, nz = lb->p.nz;
  const long k = lbm_idx(lb, x, y, z);
  if (!(lb->t & 1)) {
    for (int i = 0; i < Q; i++) f[i] = lb->f[i][k];
    return;
  }
  /* Odd time: f_i(x) is the post-collision f_i of x - c_i, in slot opp(i);
   * across a wall it is the bounced population of x itself plus the
   * moving-wall term, not yet added. */
  for (int i = 0; i < Q; i++) {
    int zz = z - CZ[i];
    if (lb->p.walls && (zz < 0 || zz >= nz)) {
      const double *delta = zz < 0 ? lb->delta_bot : lb->delta_top;
      f[i] = lb->f[i][k] + delta[lbm_opp(i)];
      continue;
    }
    const int xx = (x - CX[i] + nx) % nx, yy = (y - CY[i] + ny) % ny;
    zz = (zz + nz) % nz;
    f[i] = lb->f[lbm_opp(i)][lbm_idx(lb, xx, yy, zz)];
  }
}

static void force_at(const lbm_t *lb, long k, double F[3]) {
  for (int a = 0; a < 3; a++)
    F[a] = lb->p.force[a] + (lb->force[a] && !lb->dist ? lb->force[a][k] : 0.0);
}

void lbm_moments_of(const double f[Q], const double F[3], double *rho, double u[3]) {
  lbm_guo_moments(f, F, rho, u);
}

void lbm_node_moments(const lbm_t *lb, int x, int y, int z, double *rho,
                      double u[3]) {
  double f[Q], F[3];
  lbm_node_populations(lb, x, y, z, f);
  force_at(lb, lbm_idx(lb, x, y, z), F);
  lbm_guo_moments(f, F, rho, u);
}

void lbm_moments(const lbm_t *lb, double *rho, double *u) {
  if (lb->dist) { /* rho and u on rank 0; failures are agreed inside */
    lbm_mpi_moments(lb, rho, u);
    return;
  }
  const int nx = lb->p.nx, ny = lb->p.ny, nz = lb->p.nz;
#pragma omp parallel for schedule(static)
  for (int z = 0; z < nz; z++)
    for (int y = 0; y < ny; y++)
      for (int x = 0; x < nx; x++) {
        const long k = lbm_idx(lb, x, y, z);
        double r, v[3];
        lbm_node_moments(lb, x, y, z, &r, v);
        if (rho) rho[k] = r;
        if (u) {
          u[3 * k] = v[0];
          u[3 * k + 1] = v[1];
          u[3 * k + 2] = v[2];
        }
      }
}

rc_status lbm_moments_block_file(const lbm_t *lb, const char *path, long long off_u,
                                 long long off_rho, const int lo[3], const int n[3],
                                 lbm_site_moments_fn site) {
  const long m = (long)n[0] * n[1] * n[2];
  float *u = malloc(sizeof(float) * (size_t)(3 * m + 1));
  float *rho = malloc(sizeof(float) * (size_t)(m + 1));
  rc_status st = rc_par_agree(u && rho ? RC_OK : rc_error(RC_ENOMEM, "snapshot: out of memory"));
  long k = 0;
  for (int z = 0; st == RC_OK && z < n[2]; z++)
    for (int y = 0; y < n[1]; y++)
      for (int x = 0; x < n[0]; x++, k++) {
        double r, v[3];
        site(lb, x, y, z, &r, v);
        rho[k] = (float)r;
        for (int a = 0; a < 3; a++) u[3 * k + a] = (float)v[a];
      }
  /* the velocity's components make x three times as long */
  const long fu[3] = {lb->p.nz, lb->p.ny, 3L * lb->p.nx}, su[3] = {lo[2], lo[1], 3L * lo[0]},
             cu[3] = {n[2], n[1], 3L * n[0]};
  const long fr[3] = {lb->p.nz, lb->p.ny, lb->p.nx}, sr[3] = {lo[2], lo[1], lo[0]},
             cr[3] = {n[2], n[1], n[0]};
  rc_par_file_t *f = NULL;
  if (st == RC_OK) st = rc_par_agree(rc_par_file_open(path, 1, &f));
  if (st == RC_OK && off_u >= 0)
    st = rc_par_agree(rc_par_file_block(f, 1, off_u, sizeof(float), fu, su, cu, u));
  if (st == RC_OK && off_rho >= 0)
    st = rc_par_agree(rc_par_file_block(f, 1, off_rho, sizeof(float), fr, sr, cr, rho));
  const rc_status sc = f ? rc_par_agree(rc_par_file_close(f)) : RC_OK;
  free(u);
  free(rho);
  return st != RC_OK ? st : sc;
}

rc_status lbm_moments_file(const lbm_t *lb, const char *path, long long off_u, long long off_rho) {
  if (lb->dist) return lbm_mpi_moments_file(lb, path, off_u, off_rho);
  const int lo[3] = {0, 0, 0}, n[3] = {lb->p.nx, lb->p.ny, lb->p.nz};
  return lbm_moments_block_file(lb, path, off_u, off_rho, lo, n, lbm_node_moments);
}

double lbm_mass(const lbm_t *lb) {
  if (lb->dist) return lbm_mpi_mass(lb);
  double m = 0;
  for (int z = 0; z < lb->p.nz; z++)
    for (int y = 0; y < lb->p.ny; y++)
      for (int x = 0; x < lb->p.nx; x++) {
        double f[Q];
        lbm_node_populations(lb, x, y, z, f);
        for (int i = 0; i < Q; i++) m += f[i];
      }
  return m;
}

void lbm_momentum(const lbm_t *lb, double p[3]) {
  if (lb->dist) {
    lbm_mpi_momentum(lb, p);
    return;
  }
  p[0] = p[1] = p[2] = 0;
  for (int z = 0; z < lb->p.nz; z++)
    for (int y = 0; y < lb->p.ny; y++)
      for (int x = 0; x < lb->p.nx; x++) {
        double f[Q];
        lbm_node_populations(lb, x, y, z, f);
        for (int i = 0; i < Q; i++) {
          p[0] += f[i] * CX[i];
          p[1] += f[i] * CY[i];
          p[2] += f[i] * CZ[i];
        }
      }
}

void lbm_wall_momentum(const lbm_t *lb, double top[3], double bottom[3],
                       long *steps) {
  if (lb->dist) {
    lbm_mpi_wall_momentum(lb, top, bottom);
    *steps = lb->wall_steps;
    return;
  }
  for (int a = 0; a < 3; a++) {
    top[a] = lb->wall_top[a];
    bottom[a] = lb->wall_bot[a];
  }
  *steps = lb->wall_steps;
}

void lbm_wall_reset(lbm_t *lb) {
  if (lb->dist) lbm_mpi_wall_reset(lb);
  for (int a = 0; a < 3; a++) lb->wall_top[a] = lb->wall_bot[a] = 0;
  lb->wall_steps = 0;
}

rc_status lbm_guard_node(const lbm_t *lb, int x, int y, int z, double rho, const double u[3]) {
  const double umax = lb->p.max_velocity, dmax = lb->p.max_density_dev;
  const double un = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (!isfinite(rho) || !isfinite(un))
    return rc_error(RC_EUNSTABLE,
                    "unstable: NaN check tripped at step %ld, node (%d, %d, %d) "
                    "(rho = %g); lower [walls] velocity / shear_rate or the forces, "
                    "or raise [fluid] tau",
                    lb->t, x, y, z, rho);
  if (un > umax)
    return rc_error(RC_EUNSTABLE,
                    "unstable: velocity check tripped at step %ld, node (%d, %d, %d): "
                    "|u| = %.4g > %g (Mach %.3g); lower [walls] velocity / shear_rate "
                    "or [fluid] body_force_x",
                    lb->t, x, y, z, un, umax, un * sqrt(3.0));
  if (fabs(rho - 1.0) > dmax)
    return rc_error(RC_EUNSTABLE,
                    "unstable: density check tripped at step %ld, node (%d, %d, %d): "
                    "rho = %.6g deviates more than %g%% from 1; lower the driving "
                    "([walls] velocity, [fluid] body_force_x) or raise [fluid] tau",
                    lb->t, x, y, z, rho, 100 * dmax);
  return RC_OK;
}

/* Finds the first node that violates a guard and describes it. */
static rc_status guard_trip(const lbm_t *lb) {
  const int nx = lb->p.nx, ny = lb->p.ny, nz = lb->p.nz;
  for (int z = 0; z < nz; z++)
    for (int y = 0; y < ny; y++)
      for (int x = 0; x < nx; x++) {
        double rho, u[3];
        lbm_node_moments(lb, x, y, z, &rho, u);
        const rc_status st = lbm_guard_node(lb, x, y, z, rho, u);
        if (st != RC_OK) return st;
      }
  return rc_error(RC_EUNSTABLE,
                  "unstable at step %ld: the lattice sum of rho is not finite; "
                  "lower the driving or raise [fluid] tau", lb->t);
}

rc_status lbm_step(lbm_t *lb, long n) {
  if (lb->dist) return lbm_mpi_step(lb, n);
  const double u2 = lb->p.max_velocity * lb->p.max_velocity;
  for (long s = 0; s < n; s++) {
    lbm_reduce_t r;
    /* the last step of the call leaves the velocity field if IBM wants it */
    const int fuse = lb->vel_fused && lb->vel[0] && s == n - 1;
    lbm_walls_before(lb);
    if (fuse)
      lbm_kernel_step_velocity(lb, &r, lb->vel[0], lb->vel[1], lb->vel[2]);
    else
      lbm_kernel_step(lb, &r);
    lbm_walls_after(lb);
    lb->wall_steps++;
    lb->t++;
    lb->last = r;
    lbm_peaks_note(lb, &r);
    lb->vel_time = -1;
    if (fuse) {
      lbm_velocity_walls(lb, lb->vel[0], lb->vel[1], lb->vel[2]);
      lb->vel_time = lb->t;
    }
    /* The reductions describe the state the kernel read; the message
     * names the first bad node of the state now held.  NaN fails every
     * comparison, so test for the good case. */
    if (!(isfinite(r.mass) && r.umax2 <= u2 && r.drhomax <= lb->p.max_density_dev)) {
      return guard_trip(lb);
    }
  }
  return RC_OK;
}

rc_status lbm_peaks_take(lbm_t *lb, double *drho, double *speed) {
  double v[2] = {lb->peak_drho, lb->peak_u2}; /* never NaN: lbm_peaks_note compares */
  lb->peak_drho = lb->peak_u2 = 0;
  if (lb->dist) RC_TRY(rc_par_max_double(v, 2));
  *drho = v[0];
  *speed = sqrt(v[1]);
  return RC_OK;
}

rc_status lbm_state_get(const lbm_t *lb, double *buf) {
  if (lb->dist) return lbm_mpi_state_get(lb, buf);
  for (int i = 0; i < Q; i++) memcpy(buf + (long)i * lb->n, lb->f[i], (size_t)lb->n * sizeof(double));
  return RC_OK;
}

/* The populations are those of `time`: no velocity field, no wall sums yet. */
static rc_status after_set(lbm_t *lb, long time) {
  if (lb->dist) return lbm_mpi_state_after_set(lb, time);
  lb->t = time;
  lb->vel_time = -1;
  lbm_wall_reset(lb);
  return RC_OK;
}

rc_status lbm_state_set(lbm_t *lb, const double *buf, long time) {
  if (lb->dist) return lbm_mpi_state_set(lb, buf, time);
  for (int i = 0; i < Q; i++) memcpy(lb->f[i], buf + (long)i * lb->n, (size_t)lb->n * sizeof(double));
  return after_set(lb, time);
}

/* One block per population: its n doubles are the whole box. */
static rc_status state_file(lbm_t *lb, const char *path, long long offset, int write) {
  if (lb->dist) return lbm_mpi_state_file(lb, path, offset, write);
  const long full[3] = {lb->p.nz, lb->p.ny, lb->p.nx}, start[3] = {0, 0, 0};
  rc_par_file_t *f = NULL;
  rc_status st = rc_par_file_open(path, write, &f);
  for (int i = 0; st == RC_OK && i < Q; i++)
    st = rc_par_file_block(f, write, offset + (long long)sizeof(double) * i * lb->n,
                           sizeof(double), full, start, full, lb->f[i]);
  const rc_status sc = rc_par_file_close(f);
  return st != RC_OK ? st : sc;
}

rc_status lbm_state_write_file(const lbm_t *lb, const char *path, long long offset) {
  return state_file((lbm_t *)lb, path, offset, 1); /* writing leaves lb as it is */
}

rc_status lbm_state_read_file(lbm_t *lb, const char *path, long long offset, long time) {
  RC_TRY(state_file(lb, path, offset, 0));
  return after_set(lb, time);
}

rc_status lbm_profile_ux(const lbm_t *lb, double *prof) {
  if (lb->dist) return lbm_mpi_profile_ux(lb, prof);
  const lbm_params_t *p = &lb->p;
  for (int z = 0; z < p->nz; z++) {
    double sum = 0;
    for (int y = 0; y < p->ny; y++)
      for (int x = 0; x < p->nx; x++) {
        double rho, u[3];
        lbm_node_moments(lb, x, y, z, &rho, u);
        sum += u[0];
      }
    prof[z] = sum / ((double)p->nx * p->ny);
  }
  return RC_OK;
}

int lbm_distributed(const lbm_t *lb, int dims[3]) {
  for (int a = 0; a < 3; a++) dims[a] = lb->dist ? lb->dist->dims[a] : 1;
  return lb->dist != NULL;
}

const int *lbm_distributed_cuts(const lbm_t *lb, int a) {
  return lb->dist ? lb->dist->cut[a] : NULL;
}

void lbm_halo_size(const lbm_t *lb, long *doubles, int *messages) {
  *doubles = lb->dist ? lb->dist->halo_doubles : 0;
  *messages = lb->dist ? lb->dist->nmsg : 0;
}
