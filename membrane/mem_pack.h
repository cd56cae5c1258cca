/* Dense, overlap-free packings of capsules without fluid (packing.md §5).
 *
 *   1. seed: random sequential addition of the cells' bounding spheres at
 *      a reduced linear scale s0, uniform random orientations (Shoemake
 *      quaternions), all from one seeded generator (gsl mt19937);
 *   2. grow: `stages` stages equally spaced in s^3 (equal steps in phi);
 *      at each stage the reference state is the template scaled by s
 *      (mem_mesh_scaled_copy) and the nodes relax by FIRE (Bitzek et al.
 *      2006) under the production membrane forces plus a packing-strength
 *      node-node repulsion and a node-wall repulsion, every node's step
 *      capped so that no node can tunnel through a neighbour, and its
 *      membrane force capped below what the repulsion holds; the exact
 *      triangle-triangle test (mem_intersect) and a fold test run every
 *      check_every stages, and a stage that ends with an intersection or
 *      a folded membrane is undone and
 *      the rest of the schedule refined (half the step in s^3);
 *   3. polish at full size, without the force cap (it starts near
 *      equilibrium), in chunks checked for folds and intersections (a
 *      chunk that fails is undone and the rest run capped), with the
 *      packing's repulsion (the production one,
 *      weaker, would let compressed cells push nodes through each
 *      other's triangles; the run then starts with gaps >= min_gap), then
 *      accept:
 *      zero intersections between cells, every node at least wall_gap
 *      from a wall, node-node gap at least min_gap, each cell's volume and
 *      area within vol_tol and area_tol of the reference, no collapsed or
 *      folded triangle.
 *
 * Coordinates are those of the lattice: x, y periodic with periods
 * box[0], box[1]; walls (walls = 1) at z = z_lo and z_hi.  Every cell's
 * nodes are continuous (one periodic image per cell, not wrapped).
 * Deterministic: the same parameters and seed give the same packing, bit
 * for bit at a given thread count. */
#ifndef MEM_PACK_H
#define MEM_PACK_H

#include "mem_forces.h"
#include "mem_intersect.h"
#include "mem_mesh.h"

typedef struct {
  double box[3];       /* L_x, L_y (periodic), L_z (l.u.) */
  int walls;           /* 1: walls at z_lo, z_hi; 0: z periodic with period box[2] */
  double z_lo, z_hi;   /* wall planes (default -0.5, box[2] - 0.5) */
  int ncell;
  unsigned long seed;
  double s0;           /* initial linear scale (0.45) */
  int stages;          /* growth stages (40) */
  int stage_iter;      /* FIRE iterations per stage, at most (600) */
  int polish_iter;     /* FIRE iterations at full size, at most (3000) */
  int polish_chunk;    /* ... checked for folds and intersections every this many
                          (250); a chunk that fails is undone and the rest capped */
  double fold_deg;     /* a fold: normals across an edge more than this apart (150);
                          checked with the intersections while growing (undone
                          like them), in the polish and at acceptance */
  double stage_ftol;   /* a stage ends when max |F_i| < this (1e-4) */
  double ftol;         /* the polish ends when max |F_i| < this (1e-5) */
  double dt_max;       /* FIRE time step bound (0.3; unit node mass) */
  double max_disp;     /* per-iteration node displacement cap (0.05 l.u.) */
  double pack_cutoff;  /* repulsion cutoff while packing (2 l.u.) */
  double pack_kappa;   /* repulsion strength while packing (0.002) */
  double force_cap;    /* while growing, the membrane force per node is capped at
                          force_cap * pack_kappa (2; 0: no cap): with edges ~1 l.u.
                          and the range 2, the
                          three nodes of a foreign triangle hold ~2.5 pack_kappa
                          across its middle, so no node is pushed through */
  double face_range;   /* node-triangle repulsion range, strength pack_kappa (0: none,
                          the default; 0.5 l.u. is a sensible value): diverges on
                          the face, so no node passes a triangle
                          (mem_pack_faces.c, a Verlet list of candidates) */
  double face_from;    /* ... from this scale on, and in the polish (0.9: before,
                          the cells are far apart and it would only cost) */
  double cutoff;       /* production repulsion range: a cell must not meet its
                          own periodic image (1 l.u.) */
  double kappa_wall;   /* node-wall repulsion strength (1e-2) */
  double wall_gap;     /* acceptance: node-wall distance >= this (0.5 l.u.) */
  double min_gap;      /* acceptance: node-node distance >= this (0.3 l.u.) */
  double vol_tol;      /* acceptance: |V/V0 - 1| <= this (0.005) */
  double area_tol;     /* acceptance: |A/A0 - 1| <= this (0.01) */
  int check_every;     /* intersection test every N stages (5) */
  int max_refine;      /* refinements of the schedule before giving up (4) */
  int quiet;           /* no progress line on stderr */
} mem_pack_params_t;

typedef struct {
  int ncell, nper;
  double phi_bare;               /* sum of the cells' mesh volumes / box volume */
  long iterations;               /* FIRE iterations, all stages */
  int stages_done, refinements;
  int fold_undos;                /* of the refinements, those undoing a fold */
  int polish_undos;              /* polish chunks undone for a fold or an intersection (0-2) */
  double max_force;              /* max |F_i| at the end */
  double vol_err_max, area_err_max; /* max |V/V0 - 1|, |A/A0 - 1| over cells */
  int vol_err_cell, area_err_cell;
  mem_intersect_report_t isect;  /* the final acceptance test */
  double seconds, seconds_seed, seconds_grow, seconds_polish, seconds_check;
  double seconds_faces; /* of grow and polish: the node-triangle repulsion */
  long face_rebuilds;   /* its candidate lists built */
  int accepted;                  /* 1: every acceptance test passed */
} mem_pack_report_t;

mem_pack_params_t mem_pack_params_default(void);

/* Seeds, grows and polishes p->ncell copies of the template `tmpl`
 * (moduli k) and writes their nodes to x (3 * ncell * nnodes doubles).
 * Returns RC_EINPUT (one line) when the box cannot hold one cell, the
 * seeding cannot place the cells, intersections persist after
 * max_refine refinements or the final packing fails acceptance; the
 * report is filled as far as the packer got.  RC_EUNSTABLE for a
 * non-finite force. */
rc_status mem_pack_run(const mem_pack_params_t *p, const mem_mesh_t *tmpl,
                       const mem_moduli_t *k, double *x, mem_pack_report_t *r);

/* The exact intersection test's geometry for the box and walls of p
 * (wall_gap p->wall_gap): the packer's acceptance test, and the check of
 * a packing read from a file. */
mem_intersect_params_t mem_pack_intersect_params(const mem_pack_params_t *p);

/* Packing statistics (mem_pack_stats.c).
 * phi(z): the cells' volume in slabs [z_lo + i dz, z_lo + (i+1) dz) over
 * the slab volume, exact for the triangulated surfaces (divergence
 * theorem with the field (x, 0, 0), whose flux through the cut planes is
 * zero); nslab values. */
rc_status mem_pack_phi_profile(int ncell, int nper, const double *x, int nface,
                               const int *tri, const double box[3], double z_lo,
                               double dz, int nslab, double *phi);
/* Orientation order S_e = <P2(n . e)> over the cells for e = x, y, z,
 * with n the axis of each cell's largest principal moment of inertia (an
 * RBC's symmetry axis); 0 for random orientations, 1 when all n are
 * along e, -1/2 when all are normal to it. */
rc_status mem_pack_order(int ncell, int nper, const double *x, int nface, const int *tri,
                         double S[3]);

#endif
