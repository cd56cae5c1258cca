/* The lattice object, shared by the lbm/ source files (not public). */
#ifndef LBM_IMPL_H
#define LBM_IMPL_H

#include "lbm.h"
#include "lbm_d3q19.h"

/* Reductions the kernel returns for the stability guards. */
typedef struct {
  double mass;    /* sum of rho: NaN anywhere makes it NaN */
  double umax2;   /* max |u|^2 */
  double drhomax; /* max |rho - 1| */
} lbm_reduce_t;

typedef struct lbm_dist_s lbm_dist_t;

struct lbm_s {
  lbm_params_t p;
  long n;          /* nodes */
  long stride;     /* doubles between two direction arrays */
  double *mem;
  double *f[Q];    /* f[i] = mem + i * stride */
  double *force[3];
  unsigned char *frow; /* per row (y, z) of the force field: 0 if it is all zero there */
  double *vel[3];  /* velocity field for IBM interpolation, allocated lazily */
  unsigned *vel_stamp; /* per node: the epoch vel[] was computed in (sparse interpolation) */
  unsigned vel_epoch;
  int vel_fused;   /* 1: lbm_step leaves the whole field in vel[] (IBM asked for it) */
  long vel_time;   /* the time vel[] holds the whole field for, or -1 */
  long t;          /* completed steps; its parity selects the addressing */
  double omega_p, omega_m;
  int has_force;   /* uniform force non-zero */
  /* Moving-wall term of halfway bounce-back for a population i leaving
   * towards the wall: -6 w_i rho0 c_i . u_wall. */
  double delta_bot[Q], delta_top[Q];
  double wall_top[3], wall_bot[3];
  long wall_steps;
  lbm_reduce_t last;
  double peak_drho, peak_u2; /* the guards' largest |rho - 1|, |u|^2 since lbm_peaks_take */
  lbm_dist_t *dist; /* NULL unless the lattice is cut over MPI ranks */
};

/* Density and velocity of site (x, y, z) of a block, in the block's own
 * coordinates (a whole lattice: global; a subdomain: local). */
typedef void (*lbm_site_moments_fn)(const lbm_t *lb, int x, int y, int z, double *rho,
                                    double u[3]);
/* Collective: lbm_moments_file for the block lo[3], n[3] (x, y, z) of the
 * box, whose sites `site` gives: floats packed z, y, x into the datasets'
 * blocks, one collective transfer per field. */
rc_status lbm_moments_block_file(const lbm_t *lb, const char *path, long long off_u,
                                 long long off_rho, const int lo[3], const int n[3],
                                 lbm_site_moments_fn site);

/* A step's reductions into the peaks lbm_peaks_take reports. */
static inline void lbm_peaks_note(lbm_t *lb, const lbm_reduce_t *r) {
  if (r->drhomax > lb->peak_drho) lb->peak_drho = r->drhomax;
  if (r->umax2 > lb->peak_u2) lb->peak_u2 = r->umax2;
}

static inline long lbm_idx(const lbm_t *lb, int x, int y, int z) {
  return x + (long)lb->p.nx * (y + (long)lb->p.ny * z);
}

/* Second-order equilibrium of direction i (the lattice's initial state,
 * serial and cut over ranks alike). */
static inline double lbm_feq(int i, double rho, const double u[3]) {
  const double cu = CX[i] * u[0] + CY[i] * u[1] + CZ[i] * u[2];
  const double usq = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  return W[i] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * usq);
}

/* Density and Guo velocity u = (sum_i f_i c_i + F/2)/rho of one node; the
 * lattice's moments and the stress terms below share it. */
static inline void lbm_guo_moments(const double f[Q], const double F[3], double *rho,
                                   double u[3]) {
  double r = 0, j[3] = {0, 0, 0};
  for (int i = 0; i < Q; i++) {
    r += f[i];
    j[0] += f[i] * CX[i];
    j[1] += f[i] * CY[i];
    j[2] += f[i] * CZ[i];
  }
  *rho = r;
  for (int a = 0; a < 3; a++) u[a] = (j[a] + 0.5 * F[a]) / r;
}

/* One node's deviatoric-stress terms (lbm_stress.c), subtracted from s:
 * pref sum_i f_i^neq c_ia c_ib + (pref/2)(F_a u_b + u_a F_b), with the
 * Guo velocity; the serial sum and the ranks' exact sums share it. */
static inline void lbm_node_stress_sub(const double f[Q], const double F[3], double pref,
                                       double s[9]) {
  double rho, u[3];
  lbm_guo_moments(f, F, &rho, u);
  const double usq = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  for (int i = 0; i < Q; i++) {
    const int c[3] = {CX[i], CY[i], CZ[i]};
    const double cu = c[0] * u[0] + c[1] * u[1] + c[2] * u[2];
    const double fneq = f[i] - W[i] * rho * (1 + 3 * cu + 4.5 * cu * cu - 1.5 * usq);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) s[3 * a + b] -= pref * fneq * c[a] * c[b];
  }
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) s[3 * a + b] -= 0.5 * pref * (F[a] * u[b] + u[a] * F[b]);
}

/* The kernel's collision parameters and one run of n nodes, read through
 * q[i] and written through q[opp(i)] (lbm_kernel.c), for the decomposed
 * lattice's own row loop (lbm_mpi_lattice.c). */
typedef struct {
  double omp, omm;     /* relaxation rates of the even and odd moments */
  double sp, sm;       /* forcing weights 1 - omega/2 */
  double F[3];         /* uniform force */
} lbm_kparams_t;
void lbm_kernel_setup(const lbm_t *lb, lbm_kparams_t *kp, int *fmode);
void lbm_kernel_run(double *const *q, long n, const lbm_kparams_t *kp, int fmode,
                    lbm_reduce_t *r);
/* The same run with a force field along it (F = uniform + field), as the
 * serial kernel runs a row whose field is flagged. */
void lbm_kernel_run_field(double *const *q, long n, const lbm_kparams_t *kp, const double *fx,
                          const double *fy, const double *fz, lbm_reduce_t *r);
/* lbm_velocity_field's arithmetic along a run of n nodes read through q
 * (kernel addressing): F0 the uniform force, fx..fz the field or NULL,
 * jx0, jy0 the moving-wall momentum of a wall row at odd time (see
 * lbm_wall_momenta), written to ux..uz.  Its reciprocal and sums differ
 * from lbm_moments_of in the last bits, so a decomposed lattice uses
 * whichever the serial one would. */
void lbm_velocity_run(const double *const *q, long n, const double *F0, const double *fx,
                      const double *fy, const double *fz, double jx0, double jy0, double *ux,
                      double *uy, double *uz);
/* At odd time the momentum a wall row's crossed populations still lack:
 * jbot for z = 0, jtop for z = nz - 1. */
void lbm_wall_momenta(const lbm_t *lb, double jbot[3], double jtop[3]);
/* rho and the Guo velocity from 19 populations and the force density. */
void lbm_moments_of(const double f[Q], const double F[3], double *rho, double u[3]);
/* RC_OK if the node's rho and u pass the guards, else the stop message
 * (the same text for the serial and the decomposed lattice). */
rc_status lbm_guard_node(const lbm_t *lb, int x, int y, int z, double rho, const double u[3]);

/* One time step over the whole lattice: collide and stream in place. */
void lbm_kernel_step(lbm_t *lb, lbm_reduce_t *r);
/* Guo velocity of every node at the current time (SoA). */
void lbm_velocity_field(const lbm_t *lb, double *ux, double *uy, double *uz);
/* lbm_kernel_step that also writes the velocity field of the new state,
 * but for the wall planes: lbm_velocity_walls after the wall pass and the
 * time increment adds those. */
void lbm_kernel_step_velocity(lbm_t *lb, lbm_reduce_t *r, double *ux, double *uy, double *uz);
void lbm_velocity_walls(const lbm_t *lb, double *ux, double *uy, double *uz);
/* Bounce-back passes on the wall rows around the kernel (lbm_walls.c). */
void lbm_walls_before(lbm_t *lb);
void lbm_walls_after(lbm_t *lb);

#endif
