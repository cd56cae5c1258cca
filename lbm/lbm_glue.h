/* Glued wall layers (internal to lbm/): the paper's "layer of cells glued
 * to the wall ... moving with the wall by means of a force proportional to
 * the difference between the expected and actual particle position"
 * (Simulation setup; packing.md section 4, option A).
 *
 * After placement, every cell with a node within [walls] glued_layer of a
 * wall plane is glued to that wall; its centroid C_k0 is the reference.
 * On each force step the spring F_k = -K_g [C_k(t) - (C_k0 + U_w t x)]
 * (minimum image in x and y; U_w = -u bottom, +u top) is spread uniformly
 * as F_k/N_k on the cell's nodes, on top of the membrane and repulsion
 * forces, and held with them for [cells] force_every steps.  The force the
 * glue puts into the fluid is the wall's (eq_wallstress and the text after
 * it): sigma_xz of a wall = (bounce-back momentum + sum of its cells' glue
 * forces) / area.  A lag |C - target| above 0.5 l.u. stops the run. */
#ifndef LBM_GLUE_H
#define LBM_GLUE_H

#include "lbm.h"
#include "rc_h5.h"
#include "rc_scene.h"

typedef struct lbm_glue_s lbm_glue_t;
typedef struct lbm_cells_s lbm_cells_t;

/* The keys [walls] glued_layer and glue_stiffness are declared with the
 * other [walls] keys in lbm_scene.c. */
#define LBM_GLUE_STIFFNESS_DEFAULT 0.3
#define LBM_GLUE_LAG_MAX 0.5

enum { LBM_GLUE_NONE = 0, LBM_GLUE_BOTTOM = 1, LBM_GLUE_TOP = 2 };

typedef struct {
  double layer;     /* l.u. from the wall plane; > 0 */
  double stiffness; /* K_g, l.u. */
  double u[2];      /* target velocity along x: [0] bottom, [1] top */
} lbm_glue_params_t;

/* *on = 0 when the scene asks for no glue (no [walls] glued_layer, or 0);
 * else the parameters, checked (glued_layer <= nz/2, needs [cells]);
 * glue_stiffness without glued_layer is refused. */
rc_status lbm_glue_params_from_scene(const rc_scene_t *s, const lbm_params_t *lp,
                                     int has_cells, lbm_glue_params_t *gp, int *on);

/* Selects the glued cells from the cells' current positions (lattice time
 * t0: the targets move from there) and stores their centroids. */
rc_status lbm_glue_create(const lbm_glue_params_t *gp, const lbm_params_t *lp,
                          const lbm_cells_t *cells, long t0, lbm_glue_t **out);
/* From the scene: *out = NULL when it asks for no glue. */
rc_status lbm_glue_from_scene(const rc_scene_t *s, const lbm_params_t *lp,
                              const lbm_cells_t *cells, lbm_glue_t **out);
void lbm_glue_free(lbm_glue_t *g); /* NULL-safe */
void lbm_glue_print(const lbm_glue_t *g);

/* One coupled step at lattice time t: if `compute`, the spring forces at
 * the positions x are recomputed (guard on the lag) and added to the node
 * forces f; in every step the glue force given to the fluid is added to the
 * per-wall sums (the forces are held between force steps).  The slab's
 * shear force is summed over the cells own[0 .. nown), whose forces this
 * rank holds (under MPI the cells it owns, every cell once over the
 * ranks): each cell's sum in node order, the cells' sums exactly, over
 * the ranks (collective), so its bits do not depend on the rank count. */
rc_status lbm_glue_step(lbm_glue_t *g, long t, const double *x, double *f, int compute,
                        int nown, const int *own);

int lbm_glue_side(const lbm_glue_t *g, int cell); /* LBM_GLUE_NONE/BOTTOM/TOP */
void lbm_glue_counts(const lbm_glue_t *g, int *bottom, int *top);
const lbm_glue_params_t *lbm_glue_params(const lbm_glue_t *g);
/* The current spring force of cell k (zero for a free cell). */
void lbm_glue_cell_force(const lbm_glue_t *g, int k, double F[3]);
/* Sum of the glue forces given to the fluid per wall since the last
 * sample (or creation), and the number of steps summed. */
void lbm_glue_force_sums(const lbm_glue_t *g, double bottom[3], double top[3], long *steps);
/* Largest lag |C - target| over the run (l.u.). */
double lbm_glue_lag_max(const lbm_glue_t *g);

/* Time-series columns of the glue: the glue tractions of each wall
 * (glue_xz_bottom, glue_xz_top: the part of sigma_xz_bottom/top the glue
 * carries), the slab between the glued layers (glue_zlo: the largest node
 * z of the bottom glued cells, glue_zhi: the smallest of the top ones),
 * the largest lag since the last sample, and the stresslet sums of the
 * cells that are not glued (S_bulk_ab = sum over those cells and
 * mechanisms of -sum f_a (x - x_c)_b, mean over the interval, l.u.; divide
 * by the slab volume for a stress; cells that straddle the slab's edges
 * count whole), and P_bulk_xz: the same shear component by the momentum
 * balance across planes (every node weighted by its height in the slab,
 * exact for straddling cells; divide by the slab volume). */
int lbm_glue_ncolumns(void);
const char *lbm_glue_column(int i);
/* Row entries (lbm_glue_ncolumns of them) for the interval since the last
 * sample; call before lbm_cells_sample (which resets the stresslets). */
rc_status lbm_glue_sample(lbm_glue_t *g, const lbm_cells_t *cells, double area, double *row);

/* Checkpoint state (inside /cells): the selection, the references, the
 * largest lag. */
rc_status lbm_glue_state_write(const lbm_glue_t *g, rc_h5_t *h);
rc_status lbm_glue_state_read(lbm_glue_t *g, rc_h5_t *h);

#endif
