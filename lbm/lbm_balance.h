/* Where to cut an axis of the decomposed lattice so that every slab
 * carries about the same work: the fluid's sites plus the membrane work
 * whose owner each plane decides (mpi.md sec. 8, step 1: static shift
 * balancing from the initial placement, as LAMMPS `balance shift`).  The
 * cuts change no result (the MPI build's results are the same on every
 * grid and cut), only how the work divides. */
#ifndef LBM_BALANCE_H
#define LBM_BALANCE_H

#include "rc_status.h"

/* One membrane node's work on its owner, in fluid-site updates: the cost
 * model of docs/scaling.md, t_m / t_f = 203 ns / 9.0 ns (bench coupled). */
#define LBM_BALANCE_NODE_WORK 22.0

/* Slabs of balanced cuts are at least this thick (the widest stencil's
 * velocity halo is 3 sites), or as thick as the even cuts' thinnest when
 * that is thinner. */
enum { LBM_BALANCE_MIN_EXTENT = 4 };

/* The plane of an axis of n planes that holds coordinate x: the nearest
 * site, wrapped into [0, n).  Owners (lbm_point_rank) and the work that
 * balances for them (lbm_cells_plane_work) both take it. */
int lbm_balance_plane(double x, int n);

/* The even cuts cut[r] = floor(r n / d), r = 0 .. d. */
void lbm_balance_even_cuts(int n, int d, int *cut);

/* Cuts cut[0] = 0 < cut[1] < ... < cut[d] = n of an axis of n planes into
 * d slabs of at least min_extent planes (min_extent <= n / d), plane i
 * costing site_work + work[i] (work[i] >= 0, NULL: none), with the
 * smallest largest slab of three: each inner cut at the boundary whose
 * prefix cost is nearest r / d of the total; the even cuts; and the cut
 * of least largest slab (bisection on it, each slab as long as fits).
 * Ties keep that order.  So the largest slab is the least possible (to
 * the bisection's 1e-12), never above the even cut's, and at most
 * total / d + the largest plane's cost.  RC_EINPUT for an impossible
 * minimum, RC_ENOMEM. */
rc_status lbm_balance_cuts(int n, int d, const double *work, double site_work, int min_extent,
                           int *cut);

/* max / mean of the slabs' costs for those cuts: 1 is an even split. */
double lbm_balance_imbalance(int d, const double *work, double site_work, const int *cut);

#endif
