/* Node-wall repulsion for the flat walls of the shear cell (walls normal
 * to z).  The paper's short-range repulsion (eq_mem_force_int) acts between
 * nodes of different cells; with walls closer than a cell's diameter
 * (confinement chi = 2r/H > 1) a cell is also pressed against the walls,
 * and without a wall force its nodes are carried through them (the
 * immersed-boundary velocity next to a halfway bounce-back wall is that of
 * the first fluid layer, which is not zero along z).  The same
 * force-shifted law is used with d the distance of a node to the wall
 * plane:
 *
 *     F_z = +-kappa_wall (d^-2 - r_c^-2)   for d < r_c, 0 otherwise,
 *
 * pointing away from the wall (frictionless: no x, y component).
 *
 * Stresslet (eq_partStresslet_int with the wall as the partner): a node at
 * distance d from the wall, separation r = (0, 0, z_n - z_wall), adds
 * W_zz = -F_z r_z (< 0, compressive, the sign of mem_pairs) to its cell.
 * The wall force has no xz component, so the shear stress from the walls'
 * momentum exchange and from the stresslets stay comparable. */
#ifndef MEM_WALL_H
#define MEM_WALL_H

#include "rc_status.h"

typedef struct {
  double z_lo, z_hi;  /* wall planes, z_lo < z_hi (l.u.) */
  double cutoff;      /* r_c (default 1 l.u.) */
  double kappa_wall;  /* strength (default 1e-3 l.u., as kappa_int) */
  double d_min;       /* guard: a node closer than this to a wall, or beyond
                         it, is an error RC_EUNSTABLE (default 1e-3) */
} mem_wall_params_t;

typedef struct {
  double min_dist; /* closest approach of any node to a wall (INFINITY if none within r_c) */
  int min_cell, min_node; /* the cell and its local node of that approach (-1 if none) */
  long nnear;             /* nodes within r_c of a wall */
} mem_wall_stats_t;

mem_wall_params_t mem_wall_params_default(void);
/* RC_EINPUT with a message for a bad parameter set. */
rc_status mem_wall_params_check(const mem_wall_params_t *p);

/* Adds the wall forces to f (3 * off[ncell] doubles, positions x likewise,
 * cell k owning nodes [off[k], off[k+1])).  If s_wall is not NULL, cell k's
 * wall stresslet (row-major, 9 doubles) is ADDED at s_wall + 9k.  stats may
 * be NULL.  A node closer than d_min to a wall or past it: RC_EUNSTABLE
 * naming cell, node and position; the other nodes still get their forces. */
rc_status mem_wall_compute(const mem_wall_params_t *p, int ncell, const int *off,
                           const double *x, double *f, double *s_wall,
                           mem_wall_stats_t *stats);

#endif
