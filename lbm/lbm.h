/* D3Q19 lattice Boltzmann fluid: the whole public face of lbm/.
 *
 * Lattice units: dx = dt = 1, rho0 = 1, cs^2 = 1/3, P = rho/3,
 * eta0 = rho0 (tau - 1/2)/3.  x and y are periodic; z is periodic or bounded
 * by two walls at z = -1/2 and z = nz - 1/2 (halfway bounce-back) moving at
 * -u (bottom) and +u (top) along x, so the shear rate is 2u/nz.
 *
 * Guo forcing throughout: rho u = sum_i f_i c_i + F/2 is the velocity used in
 * the equilibrium, reported as the macroscopic velocity, and to be used for
 * immersed-boundary interpolation.
 *
 * Streaming is in place (the AA pattern): one array of 19 populations per
 * node, read and written once per update. */
#ifndef LBM_H
#define LBM_H

#include <stddef.h>

#include "rc_status.h"

typedef enum { LBM_BGK = 0, LBM_TRT = 1 } lbm_collision;

typedef struct {
  int nx, ny, nz;
  double tau;              /* > 1/2; for TRT the symmetric (viscous) rate */
  lbm_collision collision;
  double magic;            /* TRT Lambda = (tau+ - 1/2)(tau- - 1/2) */
  int walls;               /* 1: moving walls bound z */
  double wall_velocity;    /* top +u, bottom -u along x */
  double force[3];         /* uniform body-force density */
  int force_field;         /* 1: allocate a per-node force density (IBM) */
  int nthreads;            /* OpenMP threads; 0: the OpenMP default */
  double max_velocity;     /* guard: |u| above this stops the run (0.1) */
  double max_density_dev;  /* guard: |rho - 1| above this stops it (0.05) */
  /* MPI build: 1 cuts the lattice over the ranks (a Cartesian grid, dims
   * 0 = chosen from the box), with results independent of the rank count
   * (lbm_mpi.h); with force_field, each rank's field covers its own sites. */
  int distributed;
  int dims[3];
  /* MPI build: the work each plane along axis a adds to its sites' (in
   * fluid-site updates, nx/ny/nz entries, e.g. the membrane nodes of the
   * cells whose centroid it holds): a cut axis is then cut into slabs of
   * about equal work (lbm_balance.h) instead of evenly.  NULL: even cuts.
   * Read by lbm_create only; no result depends on the cuts. */
  const double *plane_work[3];
} lbm_params_t;

void lbm_params_default(lbm_params_t *p);

typedef struct lbm_s lbm_t;

rc_status lbm_create(const lbm_params_t *p, lbm_t **out);
void lbm_free(lbm_t *lb); /* NULL-safe */

/* Equilibrium at density rho and velocity u (arrays of nx*ny*nz and
 * 3*nx*ny*nz, node index x + nx*(y + ny*z), u as ux,uy,uz per node); NULL
 * gives rho = 1, u = 0.  Resets time and wall accumulators. */
rc_status lbm_init(lbm_t *lb, const double *rho, const double *u);

/* Advances n steps.  Checks every step for NaN, |u| > max_velocity and
 * |rho - 1| > max_density_dev: RC_EUNSTABLE with a message naming the check,
 * step, node and the parameter to change; the state is left as it is. */
rc_status lbm_step(lbm_t *lb, long n);

/* Collective: the largest |rho - 1| and |u| the step guards met since the
 * previous call (or creation), over all ranks; then reset.  What a run
 * that finished had left of the limits max_density_dev, max_velocity. */
rc_status lbm_peaks_take(lbm_t *lb, double *drho, double *speed);

long lbm_time(const lbm_t *lb);
long lbm_nodes(const lbm_t *lb);
const lbm_params_t *lbm_params(const lbm_t *lb);
double lbm_viscosity(const lbm_t *lb); /* eta0 = (tau - 1/2)/3 */
/* Threads the kernel uses (nthreads, or 1 for small lattices). */
int lbm_threads(const lbm_t *lb);

/* Density and Guo velocity at one node, at the current time. */
void lbm_node_moments(const lbm_t *lb, int x, int y, int z, double *rho,
                      double u[3]);
/* Whole fields (rho: nodes, u: 3 per node, as in lbm_init). */
void lbm_moments(const lbm_t *lb, double *rho, double *u);
/* Collective: the same fields as floats into two contiguous datasets of
 * the file at `path` (velocity [nz][ny][nx][3] at byte off_u, density
 * [nz][ny][nx] at off_rho; an offset of -1: not written).  A decomposed
 * lattice writes each rank's own sites (MPI-IO under mpirun), so no rank
 * ever holds the whole field: the field snapshots of lbm_snapshot_write. */
rc_status lbm_moments_file(const lbm_t *lb, const char *path, long long off_u, long long off_rho);
/* Populations at one node at the current time (pre-collision). */
void lbm_node_populations(const lbm_t *lb, int x, int y, int z, double f[19]);

/* Sum over nodes of rho, and of sum_i f_i c_i (without the F/2 shift). */
double lbm_mass(const lbm_t *lb);
void lbm_momentum(const lbm_t *lb, double p[3]);

/* Momentum given by the fluid to each wall, summed over the steps since
 * lbm_init or the last reset (eq_wallstress).  Divide by steps and by the
 * wall area nx*ny for a traction. */
void lbm_wall_momentum(const lbm_t *lb, double top[3], double bottom[3],
                       long *steps);
void lbm_wall_reset(lbm_t *lb);

/* Volume-averaged deviatoric fluid stress from the non-equilibrium
 * populations with the Guo correction (row-major 3x3). */
void lbm_fluid_stress(const lbm_t *lb, double sigma[9]);

/* Per-node force density (3 arrays of nodes: fx, fy, fz), or NULL when the
 * lattice was created without force_field.  Added to the uniform force. */
double *lbm_force_field(lbm_t *lb, int component);

/* Bytes one node update moves in this scheme (for the roofline). */
double lbm_bytes_per_update(const lbm_t *lb);

/* Mean u_x over each plane z (nz values), for profiles and the bulk
 * rate.  Collective when distributed. */
rc_status lbm_profile_ux(const lbm_t *lb, double *prof);

/* 1 when the lattice is cut over MPI ranks; its process grid in dims. */
int lbm_distributed(const lbm_t *lb, int dims[3]);
/* The dims[a] + 1 planes where axis a is cut (0 .. n); NULL when not cut. */
const int *lbm_distributed_cuts(const lbm_t *lb, int a);
/* The rank whose own sites hold the point x (l.u.; site i covers
 * [i - 0.5, i + 0.5), wrapped into the box along every axis); 0 on a
 * lattice that is not cut.  The same answer on every rank. */
int lbm_point_rank(const lbm_t *lb, const double x[3]);
/* This rank's halo: doubles sent per exchange (one exchange per step) and
 * messages (neighbours across faces and edges, self included); 0 when not
 * distributed. */
void lbm_halo_size(const lbm_t *lb, long *doubles, int *messages);

/* Raw state for checkpoints: 19 * nodes doubles in the internal layout,
 * valid together with lbm_time().  Distributed: collective; get fills buf
 * on rank 0 only (buf may be NULL elsewhere), set reads the whole buf on
 * every rank. */
rc_status lbm_state_get(const lbm_t *lb, double *buf);
rc_status lbm_state_set(lbm_t *lb, const double *buf, long time);
/* The same state straight into (out of) a file, for checkpoints of any
 * size: a contiguous [19][nodes] dataset of doubles at byte `offset` of
 * `path` (rc_h5_reserve_double, rc_h5_offset), the layout of
 * lbm_state_get.  Distributed: collective, every rank moves only its own
 * sites (MPI-IO), so no rank holds the whole state. */
rc_status lbm_state_write_file(const lbm_t *lb, const char *path, long long offset);
rc_status lbm_state_read_file(lbm_t *lb, const char *path, long long offset, long time);

#endif
