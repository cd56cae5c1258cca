/* Immersed-boundary coupling: spreading Lagrangian forces onto the lattice
 * force field and interpolating the Guo velocity at Lagrangian points,
 * with the 2-point (trilinear, the paper's), 3-point or 4-point (Peskin)
 * discrete delta.  Positions are in lattice coordinates (node (i, j, k) at
 * (i, j, k)) and may be unwrapped: the stencil wraps in periodic
 * directions.  Every stencil has unit weight sum and zero first moment, so
 * spreading conserves the total force exactly and interpolation is exact
 * for linear velocity fields.  Next to a wall the z-weights of nodes beyond
 * it are dropped and the rest renormalised, which keeps the force exact. */
#ifndef LBM_IBM_H
#define LBM_IBM_H

#include "lbm.h"

typedef enum { LBM_STENCIL_2 = 2, LBM_STENCIL_3 = 3, LBM_STENCIL_4 = 4 } lbm_stencil;

/* The 1D kernel phi(r) of a stencil (for tests and documentation). */
double lbm_ibm_kernel(lbm_stencil s, double r);

/* Readies lattice lb for stencil s before the first step: on a lattice
 * cut over MPI ranks, the velocity halo the stencil reaches (collective;
 * RC_EINPUT naming the axis where a subdomain is thinner than it). */
rc_status lbm_ibm_prepare(lbm_t *lb, lbm_stencil s);
/* Zeroes the lattice force field (needs force_field = 1). */
rc_status lbm_ibm_clear(lbm_t *lb);
/* Adds the forces f[3n] at positions x[3n] to the force field. */
rc_status lbm_ibm_spread(lbm_t *lb, lbm_stencil s, const double *x,
                         const double *f, long n);
/* Guo velocity at positions x[3n] into u[3n]. */
rc_status lbm_ibm_interpolate(lbm_t *lb, lbm_stencil s, const double *x,
                              double *u, long n);

/* A plan holds the stencils of n points so that spreading (before the
 * lattice step) and interpolation (after it) at the same positions compute
 * them once. */
typedef struct lbm_ibm_plan_s lbm_ibm_plan_t;
rc_status lbm_ibm_plan_create(lbm_stencil s, lbm_ibm_plan_t **out);
void lbm_ibm_plan_free(lbm_ibm_plan_t *p); /* NULL-safe */
rc_status lbm_ibm_plan_update(lbm_ibm_plan_t *p, const lbm_t *lb, const double *x, long n);
/* The lowest point the last update failed on (non-finite, or outside the
 * walls), or -1: callers name the cell and node. */
long lbm_ibm_plan_first_bad(const lbm_ibm_plan_t *p);
/* The points come in groups (the cells): group g is points [off[g],
 * off[g + 1]) of every update, off[ngroup] = n; off stays the caller's
 * (NULL, 0: none, the default).  On a lattice cut over MPI ranks an
 * update then leaves out each group none of whose stencils can reach this
 * rank's sites (by the group's bounding box): this rank neither spreads
 * nor interpolates those points (their velocity here is +0.0 until the
 * merge hands every rank the owner's), so its work follows the cells near
 * it instead of all of them.  The sums are unchanged: a left-out point
 * adds nothing to this rank's sites, and its velocity is another rank's. */
void lbm_ibm_plan_groups(lbm_ibm_plan_t *p, int ngroup, const int *off);
/* Groups the last update left out on this rank (0 without MPI), and in
 * *points (may be NULL) the points they hold. */
long lbm_ibm_plan_skipped(const lbm_ibm_plan_t *p, long *points);
rc_status lbm_ibm_spread_plan(lbm_t *lb, const lbm_ibm_plan_t *p, const double *f);
rc_status lbm_ibm_interpolate_plan(lbm_t *lb, const lbm_ibm_plan_t *p, double *u);
/* Under MPI, interpolation by this plan leaves each point's velocity on
 * the rank that interpolated it (+0.0 on the others) instead of merging
 * them on every rank: the caller routes them (lbm_ibm_route_velocities). */
void lbm_ibm_plan_set_local(lbm_ibm_plan_t *p);
/* Under MPI with groups: keep[g] == 0 (the caller's, read at each
 * update; NULL: every group) marks a group whose positions this rank does
 * not keep and whose stencils cannot reach its sites: it is left out
 * without a test, and its points are not read. */
void lbm_ibm_plan_keep(lbm_ibm_plan_t *p, const unsigned char *keep);
/* Zeroes the force field where the plan's stencils touch it (all of it
 * when they cover much of the lattice): after the step that used the
 * spread forces, it leaves the field as lbm_ibm_clear does. */
rc_status lbm_ibm_clear_plan(lbm_t *lb, const lbm_ibm_plan_t *p);

/* Under MPI, the forces f of each group g (points off[g] .. off[g + 1]),
 * computed by rank owner[g] alone, copied bit for bit to the ranks whose
 * sites the group's stencils may reach (the plan update's test, on the
 * positions x), and to no other: afterwards every rank holds the forces of
 * every group it spreads.  near (NULL: every rank keeps every group)
 * says which ranks keep which groups exact: near[g * P + q] != 0 where
 * rank q's x holds group g's positions of this step; a rank's copy of any
 * other group may be stale and is not read.  A group must be near its
 * owner and near every rank its stencils reach.  Collective; every rank
 * passes the same off, owner and near.  Nothing on one rank or without
 * MPI. */
typedef struct lbm_ibm_route_s lbm_ibm_route_t;
rc_status lbm_ibm_route_create(lbm_ibm_route_t **out);
void lbm_ibm_route_free(lbm_ibm_route_t *r); /* NULL-safe */
rc_status lbm_ibm_route_forces(lbm_ibm_route_t *r, lbm_t *lb, lbm_stencil s, int ngroup,
                               const int *off, const int *owner, const unsigned char *near,
                               const double *x, double *f);
/* The velocities u a local interpolation left (lbm_ibm_plan_set_local:
 * each point's on the rank that interpolated it, +0.0 on every other),
 * OR-ed bit for bit into every rank that keeps the group (near, as
 * above): afterwards each rank holds the exact velocities of its near
 * groups (of all groups if near is NULL), and those of the others are not
 * defined.  Collective, as above. */
rc_status lbm_ibm_route_velocities(lbm_ibm_route_t *r, lbm_t *lb, lbm_stencil s, int ngroup,
                                   const int *off, const unsigned char *near, const double *x,
                                   double *u);
/* Under MPI, near[g * P + q] = 1 where q is owner[g], or group g's box
 * of points x, grown by `grow` l.u. on every side, meets rank q's sites
 * with the stencil's reach (the plan update's test), or (pair_grow >= 0)
 * grown by pair_grow it meets the hull of the boxes of q's own groups
 * (minimum image); else 0.  Every rank gets the same answer from the same
 * x.  Nothing without MPI. */
rc_status lbm_ibm_near(const lbm_t *lb, lbm_stencil s, int ngroup, const int *off,
                       const int *owner, const double *x, double grow, double pair_grow,
                       unsigned char *near);
/* The same from the groups' boxes (lo[3], hi[3] per group, 6 doubles)
 * and finite flags instead of their points. */
rc_status lbm_ibm_near_boxes(const lbm_t *lb, lbm_stencil s, int ngroup, const int *owner,
                             const double *box, const unsigned char *fin, double grow,
                             double pair_grow, unsigned char *near);
/* Each group's points x from its owner to the ranks that keep it in
 * near_new but did not in near_old (copied bit for bit): afterwards every
 * rank's copies of its near_new groups are its owners'.  Collective. */
rc_status lbm_ibm_route_newly_near(lbm_ibm_route_t *r, lbm_t *lb, int ngroup, const int *off,
                                   const int *owner, const unsigned char *near_old,
                                   const unsigned char *near_new, double *x);
/* Doubles this rank has sent over all calls. */
long lbm_ibm_route_sent(const lbm_ibm_route_t *r);

#endif
