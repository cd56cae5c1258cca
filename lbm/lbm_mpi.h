/* The lattice cut over MPI ranks (internal to lbm/).
 *
 * A rectilinear Cartesian grid of subdomains (lbm_mpi_decomp.c), each held
 * with a ghost layer of width 1 on all six sides; the AA pattern keeps its
 * in-place update: even steps touch only their own site, odd steps read
 * from and write into the ghosts.  So after an even step the populations
 * the neighbours' odd step will read are copied into their ghosts (forward
 * exchange), and after an odd step what the odd step wrote into the ghosts
 * goes back to the sites it belongs to (reverse exchange): 5 populations
 * per face site, 1 per edge site, none at corners, 18 messages
 * (lbm_mpi_halo.c).  Moving-wall bounce-back runs only on the ranks that
 * hold the wall planes.
 *
 * Every site is updated by the same kernel arithmetic as in the serial
 * lattice, and every reported sum is an exact fixed-point sum
 * (lbm_mpi_reduce.c), so results are bitwise the same for any rank count
 * and process grid.
 *
 * With cells (slice 2) each rank also holds a force field on its own sites
 * and a velocity field with a high-side ghost layer (lbm_mpi_field.c), for
 * the immersed boundary's decomposed passes (lbm_ibm_mpi.c). */
#ifndef LBM_MPI_H
#define LBM_MPI_H

#include "lbm_impl.h"
#include "rc_fixsum.h"
#include "rc_par.h"

/* Thinnest subdomain along a cut axis: the fluid alone needs 1 site, the
 * 2-point stencil's velocity halo (0, 1) needs it to lie in one
 * neighbour (wider stencils are checked against their own halo,
 * lbm_mpi_field.c). */
enum { LBM_MPI_MIN_EXTENT = 2 };

enum { LBM_MPI_NDIR = 18 }; /* 6 faces + 12 edges */

/* x = 0 sits at this offset of a row and rows are whole cache lines, so
 * the kernel's vector loads along x are aligned as in the serial lattice
 * (x = -1 is the ghost just before it). */
enum { LBM_MPI_X0 = 8 };

struct lbm_dist_s {
  rc_cart_t *cart;
  int nranks, rank;
  int dims[3], coords[3];
  int *cut[3];     /* dims[a] + 1 planes per axis, the same on every rank */
  int *rank_at;    /* the rank at grid position (c0 dims1 + c1) dims2 + c2 */
  int lo[3], n[3]; /* this rank's interior [lo, lo + n) in global sites */
  int a[3];        /* allocated extents: n + 2 in y and z, a padded row in x */
  long nloc;       /* a[0] a[1] a[2] */
  long stride;     /* doubles between two direction arrays */
  double *mem;
  double *f[Q];
  int wall_lo, wall_hi; /* holds z = 0 / z = nz - 1 of a walled box */
  rc_fixsum_t wall[2][3]; /* momentum to the bottom and top walls */
  /* halo, one entry per direction that has a neighbour */
  int nmsg;
  int dir[LBM_MPI_NDIR], peer[LBM_MPI_NDIR], stag[LBM_MPI_NDIR], rtag[LBM_MPI_NDIR];
  long count[LBM_MPI_NDIR];
  long *inner[LBM_MPI_NDIR]; /* slots (q stride + site) of own sites toward d */
  long *ghost[LBM_MPI_NDIR]; /* slots of ghost sites in region d */
  double *sbuf[LBM_MPI_NDIR], *rbuf[LBM_MPI_NDIR];
  long halo_doubles;         /* sent per exchange, all messages */
  /* a message to this rank itself (periodic axis of one rank) is a copy
   * from the message whose send tag is its receive tag; the others go
   * through MPI, compacted here */
  int self_from[LBM_MPI_NDIR];
  int nmpi, mpi_of[LBM_MPI_NDIR];
  int mpeer[LBM_MPI_NDIR], mstag[LBM_MPI_NDIR], mrtag[LBM_MPI_NDIR];
  long mcount[LBM_MPI_NDIR];
  double *msbuf[LBM_MPI_NDIR], *mrbuf[LBM_MPI_NDIR];
  /* immersed boundary (lbm_mpi_field.c): the force density the cells
   * spread into own sites (the populations' layout, ghosts unused), with a
   * flag per own row (y, z) where the serial lattice's frow would be set */
  double *force[3];
  unsigned char *frow;
  /* the Guo velocity of own sites and of a ghost layer of width vw above
   * them along each axis, the neighbours' own sites (vw = 0: not made yet) */
  int vw, va[3];
  double *vel[3];
  int vmsg; /* one per direction with a high-side ghost: 7 */
  int vpeer[7], vrpeer[7], vtag[7];
  long vcount[7];
  long *vsend[7], *vrecv[7]; /* site indices into vel */
  double *vsbuf[7], *vrbuf[7];
};

/* Local index of interior coordinates (x, y, z), -1 .. n allowed. */
static inline long lbm_mpi_idx(const lbm_dist_t *d, int x, int y, int z) {
  return (x + LBM_MPI_X0) + d->a[0] * ((long)(y + 1) + (long)d->a[1] * (z + 1));
}

/* Force density on own site l (local index): the uniform force plus the
 * field, as the serial lattice's force_at. */
static inline void lbm_mpi_site_force(const lbm_t *lb, long l, double F[3]) {
  const lbm_dist_t *d = lb->dist;
  for (int a = 0; a < 3; a++) F[a] = lb->p.force[a] + (d->force[a] ? d->force[a][l] : 0.0);
}

/* lbm_mpi_decomp.c */
/* The process grid for `nranks` over the box: `want` (all 0: the one with
 * the least halo, z split first on ties) or checked as given.  RC_EINPUT,
 * one line naming the smallest allowed subdomain, when a subdomain would be
 * thinner than LBM_MPI_MIN_EXTENT. */
rc_status lbm_mpi_choose_dims(const int box[3], int nranks, const int want[3], int dims[3]);
/* The cuts of axis a: even without `work` (lbm_params_t plane_work),
 * else balanced over fluid plus work (lbm_balance.h). */
rc_status lbm_mpi_axis_cuts(const int box[3], int a, const int dims[3], const double *work,
                            int *cut);

/* lbm_mpi_halo.c */
rc_status lbm_mpi_halo_create(lbm_t *lb);
void lbm_mpi_halo_free(lbm_dist_t *d);
/* after an even step: own sites -> neighbours' ghosts */
rc_status lbm_mpi_halo_forward(lbm_t *lb);
/* after an odd step: ghosts -> the neighbours' own sites */
rc_status lbm_mpi_halo_reverse(lbm_t *lb);

/* lbm_mpi_lattice.c */
/* Rank r's interior [lo, lo + n) in global sites (own sites of r's box,
 * in (i, z, y, x) order, are at the global index of the internal layout). */
void lbm_mpi_rank_box(const lbm_dist_t *d, int r, int lo[3], int n[3]);
rc_status lbm_mpi_create(lbm_t *lb);
void lbm_mpi_free(lbm_dist_t *d);
rc_status lbm_mpi_init(lbm_t *lb, const double *rho, const double *u);
rc_status lbm_mpi_step(lbm_t *lb, long n);
int lbm_mpi_threads(const lbm_t *lb);
/* populations of own site (x, y, z) (local coordinates) at the current time */
void lbm_mpi_node_populations(const lbm_t *lb, int x, int y, int z, double f[Q]);
rc_status lbm_mpi_state_get(const lbm_t *lb, double *buf);
rc_status lbm_mpi_state_set(lbm_t *lb, const double *buf, long time);
/* Collective: own sites to (write) or from a file (lbm_state_write_file);
 * after a read, lbm_mpi_state_after_set. */
rc_status lbm_mpi_state_file(lbm_t *lb, const char *path, long long offset, int write);
/* The populations just set are those of `time` (the halo it needs). */
rc_status lbm_mpi_state_after_set(lbm_t *lb, long time);
rc_status lbm_mpi_moments(const lbm_t *lb, double *rho, double *u);
/* Collective: own sites' moments into the file (lbm_moments_file). */
rc_status lbm_mpi_moments_file(const lbm_t *lb, const char *path, long long off_u,
                               long long off_rho);

/* The kernel's read pointers of own row (y, z) at parity `odd`. */
void lbm_mpi_row_setup(const lbm_t *lb, int odd, int y, int z, double *q[Q]);

/* lbm_mpi_field.c */
rc_status lbm_mpi_field_create(lbm_t *lb);
void lbm_mpi_field_free(lbm_dist_t *d);
void lbm_mpi_force_clear(lbm_t *lb);
/* Collective: the Guo velocity of own sites at the current time, by the
 * serial lattice's whole-field arithmetic (dense = 1) or its per-node one
 * (lbm_velocity_run vs lbm_moments_of), then the ghost layer of width
 * `width` from the neighbours.  RC_EINPUT (on every rank) when a
 * subdomain is thinner than the layer. */
rc_status lbm_mpi_velocity(lbm_t *lb, int width, int dense);
/* Index into vel[] of local coordinates (x, y, z), 0 .. n + vw - 1. */
static inline long lbm_mpi_vidx(const lbm_dist_t *d, int x, int y, int z) {
  return x + (long)d->va[0] * (y + (long)d->va[1] * z);
}

/* lbm_mpi_reduce.c: exact sums over all ranks (collective) */
double lbm_mpi_mass(const lbm_t *lb);
void lbm_mpi_momentum(const lbm_t *lb, double p[3]);
void lbm_mpi_fluid_stress(const lbm_t *lb, double sigma[9]);
rc_status lbm_mpi_profile_ux(const lbm_t *lb, double *prof);
void lbm_mpi_wall_momentum(const lbm_t *lb, double top[3], double bottom[3]);
void lbm_mpi_wall_reset(lbm_t *lb);

#endif
