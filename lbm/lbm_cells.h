/* Capsules immersed in the lattice (internal to lbm/): the cells of a scene
 * with [cells], their membrane forces (membrane/), the immersed-boundary
 * coupling step, and the particle rheometry (stresslets per mechanism,
 * shape, marked-node phase) of eq_stresslet .. eq_normstress. */
#ifndef LBM_CELLS_H
#define LBM_CELLS_H

#include <cjson/cJSON.h>

#include "lbm.h"
#include "mem_forces.h"
#include "lbm_glue.h"
#include "rc_h5.h"
#include "rc_scene.h"
#include "rc_series.h"

typedef struct lbm_cells_s lbm_cells_t;

/* kappa_b / (kappa_s r^2) of the paper (tab_param: kappa_b = kappa_s/5 at
 * r = 9 l.u.), used when [membrane] capillary_number sets the moduli. */
#define LBM_CELLS_KB_RATIO 2.47e-3

/* Phases of a coupled step, timed separately. */
enum {
  LBM_CELLS_MEMBRANE = 0, /* membrane forces and the stresslet of each term */
  LBM_CELLS_PAIRS,        /* pair and wall repulsion, with their stresslets */
  LBM_CELLS_SPREAD,       /* clear + spread the force field */
  LBM_CELLS_FLUID,        /* the lattice step (dense scenes: with the velocity field) */
  LBM_CELLS_INTERPOLATE,  /* velocity at the nodes (gather) */
  LBM_CELLS_MOVE,         /* advect nodes, guards */
  LBM_CELLS_EXCHANGE,     /* MPI: the membrane forces' merge (and the wait for it) */
  LBM_CELLS_NPHASES
};

/* Registers the keys of [cells] (placement included), [membrane] capillary_number, [ibm]. */
rc_status lbm_cells_add_specs(rc_scene_t *s);

/* The moduli of [membrane] (capillary_number turned into kappa_s with
 * the shear rate and eta0), the cell radius, the Ca it gives and the
 * [ibm] stencil (2 when absent). */
rc_status lbm_cells_moduli(const rc_scene_t *s, double shear_rate, double eta0, mem_moduli_t *k,
                           double *radius, double *ca, int *stencil);

/* Builds the cells of [cells] in a lattice of parameters lp; *out = NULL
 * when the scene has no [cells].  `shear_rate` and `eta0` turn a
 * [membrane] capillary_number into kappa_s. */
rc_status lbm_cells_create(const rc_scene_t *s, const lbm_params_t *lp,
                           double shear_rate, double eta0, lbm_cells_t **out);
void lbm_cells_free(lbm_cells_t *c); /* NULL-safe */
void lbm_cells_print(const lbm_cells_t *c);

/* Columns the cells add to each time-series row. */
int lbm_cells_ncolumns(const lbm_cells_t *c);
const char *lbm_cells_column(const lbm_cells_t *c, int i);

/* The owners' membrane work per plane along each axis (box[a] entries
 * each, overwritten): each cell's nodes times node_work, on the plane that
 * holds its centroid as lbm_point_rank decides it, for the node positions
 * x (NULL: the cells' own) (lbm_params_t plane_work: balanced cuts). */
void lbm_cells_plane_work(const lbm_cells_t *c, const double *x, const int box[3],
                          double node_work, double *work[3]);

/* [parallel] balance = cells (the default) on more than one rank of the
 * MPI build: work[a] (allocated here, the caller frees; left NULL
 * otherwise) gets lbm_cells_plane_work with LBM_BALANCE_NODE_WORK, and
 * p->plane_work points at it, for lbm_create's balanced cuts.  For the
 * cells as placed, or, with `restart` (a checkpoint path, or NULL), as
 * that checkpoint holds them (as placed when it cannot be read: the
 * restart says why).  Collective. */
rc_status lbm_cells_balance(const lbm_cells_t *c, const rc_scene_t *s, lbm_params_t *p,
                            const char *restart, double *work[3]);

/* Readies lattice lb for the cells' stencil (lbm_ibm_prepare): call once,
 * before the first step. */
rc_status lbm_cells_prepare(const lbm_cells_t *c, lbm_t *lb);
/* One coupled step: membrane (+ pair) forces at x(t), spread, one lattice
 * step, interpolate the velocity, move the nodes; guards for node jumps,
 * NaN and (every check_every steps) collapsed or folded triangles. */
rc_status lbm_cells_step(lbm_cells_t *c, lbm_t *lb);
/* Wall seconds spent in each phase since creation. */
void lbm_cells_timings(const lbm_cells_t *c, double t[LBM_CELLS_NPHASES]);
/* The process's CPU seconds in each phase (threads summed; under MPI a
 * rank's busy wait in a collective counts too). */
void lbm_cells_cpu_timings(const lbm_cells_t *c, double t[LBM_CELLS_NPHASES]);
const char *lbm_cells_phase_name(int phase);
/* This rank's share of the cell work (1 and 1 on one rank): the cells
 * whose membrane forces and repulsion it computes, over all; and the
 * nodes it spread and interpolated (the cells within its reach), over all,
 * averaged over the steps since creation. */
void lbm_cells_rank_work(const lbm_cells_t *c, double *forces, double *spread);
/* MPI, collective: the force doubles all ranks sent per routed exchange
 * (each cell's to the ranks that spread it), and what an allgather of
 * their cells' forces would have sent; 0, 0 without exchanges. */
rc_status lbm_cells_force_traffic(const lbm_cells_t *c, double *sent, double *gather);
int lbm_cells_count(const lbm_cells_t *c);
/* Glued wall layers: the step adds g's spring forces to the node forces
 * (on force steps, held with them) and the checkpoint holds its state; g
 * stays the caller's.  NULL: none. */
void lbm_cells_set_glue(lbm_cells_t *c, lbm_glue_t *g);
/* Node positions (3 per node, cells one after the other) and the node
 * offset of each cell (ncell + 1 entries). */
const double *lbm_cells_positions(const lbm_cells_t *c);
const int *lbm_cells_offsets(const lbm_cells_t *c);
/* Sum over the cells k with !skip[k] (skip may be NULL) and over the
 * mechanisms of the stresslet -sum f_a (x - x_c)_b, averaged over the
 * force steps since the last sample (row-major; not divided by a volume).
 * Call before lbm_cells_sample, which resets the sums. */
rc_status lbm_cells_stresslet(const lbm_cells_t *c, const int *skip, double S[9]);
/* [cells] force_every: the forces are recomputed on steps that are multiples of it. */
long lbm_cells_force_every(const lbm_cells_t *c);
/* Steps of the [membrane] ramp_strain moduli ramp (0: none). */
long lbm_cells_ramp_steps(const lbm_cells_t *c);
int lbm_cells_nodes(const lbm_cells_t *c);
double lbm_cells_volume_fraction(const lbm_cells_t *c);
/* Averages since the previous sample into row[ncolumns]; resets. */
rc_status lbm_cells_sample(lbm_cells_t *c, double *row);
/* Averages of the rheometry after row `first` into the summary. */
rc_status lbm_cells_summary(const lbm_cells_t *c, const rc_series_t *ts, long first,
                            double eta0, double shear_rate, double eta_rel_wall,
                            double eta_rel_wall_err, cJSON *root);
/* The rotational state of a cell from the rotation rates (units of the
 * shear rate, over the same window) of a marked membrane node and of the
 * body's x-z major axis: "tumbling" when the body turns with the node
 * (ratio >= 0.75), "tank-treading" when the membrane circulates around a
 * body that keeps its inclination (ratio <= 0.25), "intermediate" between,
 * "static" when the node does not turn (|rate| < 0.01). */
const char *lbm_cells_motion(double node_rate, double body_rate);
/* /cells/triangles: every cell's faces with global node indices. */
rc_status lbm_cells_topology(const lbm_cells_t *c, rc_h5_t *h);
/* Positions at `step` under /cells/STEP/positions (each cell shifted by
 * whole periods into the box). */
rc_status lbm_cells_snapshot(const lbm_cells_t *c, rc_h5_t *h, long step);
/* XDMF temporal collection of the cell snapshots. */
rc_status lbm_cells_xdmf(const lbm_cells_t *c, const char *path, const char *h5_name,
                         const long *steps, int n);
/* Under MPI every rank holds a copy of every cell (lbm_cells_par.c) but
 * moves only the cells near it: those it computes forces for, spreads or
 * interpolates, or whose nodes its cells' repulsion can reach.  Collective,
 * after the steps and before a sample (lbm_cells_stresslet,
 * lbm_cells_sample, the snapshots and checkpoints): hands every rank the
 * stresslet sums of the others' cells and every cell's exact positions
 * (lbm_cells_refresh). */
rc_status lbm_cells_replicas_sync(lbm_cells_t *c, long step);
/* Collective: every rank's copy of every cell made its owner's, and
 * RC_EINTERNAL on every rank if a copy the rank kept exact differs from
 * it (a broken promise: a missed message, a margin too small).  Nothing
 * on one rank or where every copy is exact already. */
rc_status lbm_cells_refresh(lbm_cells_t *c, long step);
/* The margin of the near cells (l.u.): a rank's far copies are refreshed
 * whenever the largest node displacement since the last refresh reaches
 * it ([parallel] near_skin). */
#define LBM_CELLS_NEAR_SKIN 1.0
/* MPI, collective: the velocity doubles all ranks sent per step (each
 * cell's from the ranks that interpolated it to those that keep it), what
 * an allreduce of the whole array moves (each rank sends it once), and the
 * mean steps between refreshes (0 before the first). */
rc_status lbm_cells_velocity_traffic(const lbm_cells_t *c, double *sent, double *merge,
                                     double *refresh_every);
/* Refreshes so far (the same on every rank), and the share of the cells
 * this rank kept exact, averaged over the refreshes (1 on one rank). */
long lbm_cells_refreshes(const lbm_cells_t *c);
double lbm_cells_kept_share(const lbm_cells_t *c);
/* The stresslet sums of all cells as n doubles (for the merge). */
double *lbm_cells_stress_sums(lbm_cells_t *c, long *n);
/* Checkpoint state: positions and marked-node phases. */
rc_status lbm_cells_state_write(const lbm_cells_t *c, rc_h5_t *h);
rc_status lbm_cells_state_read(lbm_cells_t *c, rc_h5_t *h);

#endif
