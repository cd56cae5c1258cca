/* Node-node repulsion between different capsules, from a neighbour list
 * kept across calls and rebuilt with a linked-cell grid in O(N) when nodes
 * have moved half its skin (paper eq_mem_force_int; physics.md section 2.4).
 *
 * For two nodes i, j of DIFFERENT cells at separation r_ij = x_i - x_j
 * (minimum image in periodic directions), d = |r_ij| < r_c:
 *
 *     F_i = +kappa_int (d^-2 - r_c^-2) r_ij / d ,   F_j = -F_i
 *
 * i.e. repulsive, central and force-shifted (F(r_c) = 0).  With the default
 * r_c = 1 this is the paper's  f_ij = -kappa_int (d^-2 - 1) d_ij/d  with
 * d_ij = x_j - x_i (the vector from i to j).  Central pair forces conserve
 * linear and angular momentum.
 *
 * Interaction stresslet (eq_partStresslet_int), not divided by any volume:
 * each pair contributes  W_ab = -F_i,a r_ij,b  (row a = force component,
 * column b = separation component), half to each of the two cells.  This is
 * exactly what eq_partStresslet_el, -sum_n f_n,a x_n,b, gives for the pair
 * forces with unwrapped positions, so elastic and interaction stresslets
 * carry the same sign convention; repulsion gives W negative semi-definite,
 * i.e. a positive particle pressure Pi = -tr(sigma)/3.
 *
 * Data layout: positions x[3n] and forces f[3n] interleaved xyz; cell k
 * owns nodes [off[k], off[k+1]), off has ncell+1 entries, off[0] >= 0.
 *
 * A scene with one cell has no pairs: callers must not create a pair finder
 * for it.  Creation only copies the parameters (no allocation beyond the
 * handle); the grid buffers are allocated on the first call with two or more
 * cells and only grown afterwards, so steady-state calls do not allocate. */
#ifndef MEM_PAIRS_H
#define MEM_PAIRS_H

#include "rc_status.h"

typedef struct mem_pairs_s mem_pairs_t;

typedef struct {
  double box[3];    /* box lengths L_x, L_y, L_z (l.u.), > 0 */
  double origin[3]; /* lower corner of the box (default 0) */
  int periodic[3];  /* 1: periodic (minimum image), 0: bounded */
  double cutoff;    /* r_c (default 1 l.u.); periodic L must be >= 2 r_c */
  double kappa_int; /* kappa_int of eq_mem_force_int (default 1) */
  double d_min;     /* stability guard: a pair closer than this is an
                       error, RC_EUNSTABLE (default 1e-6) */
  double f_cap;     /* if > 0, the pair force magnitude is capped at this
                       value (default 0: no cap) */
  int nthreads;     /* OpenMP threads for the pair loop: 0 = OpenMP's
                       default (omp_get_max_threads), 1 = serial; the
                       forces and stresslets are identical for any value */
  double skin;      /* neighbour-list skin (default 0.3 l.u.): the list holds
                       the pairs within cutoff + skin and is rebuilt when a
                       node has moved skin/2 since; 0: every call.  The
                       results do not depend on it (clamped so that a
                       periodic L >= 2 (cutoff + skin)) */
} mem_pairs_params_t;

/* Closest approach seen in one call (pairs with d < r_c only). */
typedef struct {
  double min_dist; /* INFINITY if no pair is within the cutoff */
  int min_cell[2]; /* the two cells of the closest pair (-1 if none) */
  int min_node[2]; /* their global node indices (-1 if none) */
  long npairs;     /* number of interacting pairs (d < r_c) */
} mem_pairs_stats_t;

/* Defaults: box 0 (must be set), origin 0, periodic x and y, bounded z,
 * cutoff 1, kappa_int 1, d_min 1e-6, no cap, nthreads 0, skin 0.3. */
mem_pairs_params_t mem_pairs_params_default(void);

/* Validates the parameters (RC_EINPUT with a message otherwise).  Cheap:
 * allocates only the handle. */
rc_status mem_pairs_create(const mem_pairs_params_t *params, mem_pairs_t **out);
void mem_pairs_free(mem_pairs_t *p);

/* Adds the repulsion forces to f (3 * off[ncell] doubles).  If s_int is not
 * NULL it must hold 9 * ncell doubles: cell k's interaction stresslet
 * (row-major, [9k + 3a + b]) is ADDED to s_int + 9k.  stats may be NULL.
 * Positions may be wrapped or not (any image) in periodic directions; in
 * bounded directions nodes outside the box are binned into the edge layer
 * (still exact, only slower if many are far out).
 *
 * Errors: RC_EINPUT for a non-finite position (names cell and node) or a bad
 * off[]; RC_EUNSTABLE if two nodes of different cells are closer than d_min
 * (names both cells and nodes); that pair then gets no force, all others do,
 * so f stays finite.  ncell <= 1 returns RC_OK at once. */
rc_status mem_pairs_compute(mem_pairs_t *p, int ncell, const int *off,
                            const double *x, double *f, double *s_int,
                            mem_pairs_stats_t *stats);

/* mem_pairs_compute for the nodes of cells [k0, k1) only: their forces
 * and stresslets (the other cells' f and s_int are not touched), their
 * pairs in the stats and errors.  The list is searched for the partners
 * of those nodes only (every cell's nodes are binned: any can be a
 * partner), and rebuilt when a call asks for cells beyond the listed
 * ones; each node sums its own partners in sorted order, so a cell's
 * results are bitwise those of the whole call, whatever range holds it.  Under MPI a
 * rank takes the cells whose membrane forces it computes.  0 <= k0 <= k1
 * <= ncell. */
rc_status mem_pairs_compute_range(mem_pairs_t *p, int ncell, const int *off, const double *x,
                                  double *f, double *s_int, int k0, int k1,
                                  mem_pairs_stats_t *stats);

/* The same for any set of cells: the nsel cells sel[0] < sel[1] < ...
 * (ascending, distinct, in [0, ncell)); RC_EINPUT otherwise.  A cell's
 * forces, stresslet and pairs are bitwise those of the whole call whatever
 * set holds it, so a rank may take the cells it owns wherever they lie in
 * the arrays.  The list is reused while it was searched for a superset of
 * the cells asked for. */
rc_status mem_pairs_compute_cells(mem_pairs_t *p, int ncell, const int *off, const double *x,
                                  double *f, double *s_int, int nsel, const int *sel,
                                  mem_pairs_stats_t *stats);

/* The cells that may be partners: mask[k] != 0 for cell k (ncell of
 * them), NULL for every cell (the default).  The others' nodes are never
 * read, binned or given forces, so their positions may be stale (under
 * MPI: the cells far from a rank).  Every cell a call selects must be a
 * partner (RC_EINPUT otherwise), and a partner set must hold every cell
 * within the cutoff of a selected one for the forces to be the whole
 * call's.  A changed set rebuilds the list at the next call. */
rc_status mem_pairs_set_partners(mem_pairs_t *p, int ncell, const unsigned char *mask);

/* How many times the neighbour list has been built (0 for NULL). */
long mem_pairs_builds(const mem_pairs_t *p);

/* The same result by the O(N^2) double loop over all node pairs, with the
 * same conventions and errors.  A test oracle, not for production. */
rc_status mem_pairs_brute(const mem_pairs_params_t *params, int ncell,
                          const int *off, const double *x, double *f,
                          double *s_int, mem_pairs_stats_t *stats);

/* The force magnitude |F|(d) of one pair (0 for d >= r_c), for tests and
 * for time-step checks (physics.md section 6).  d must be > 0. */
rc_status mem_pairs_force_magnitude(const mem_pairs_params_t *params, double d,
                                    double *fmag);

#endif
