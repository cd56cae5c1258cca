/* Capsules in the lattice: placement, the coupled step, rheometry.
 *
 * Step order (physics.md section 3, Krueger 2011): membrane forces at x(t)
 * (eq_mem_force_el) plus pair repulsion (eq_mem_force_int); spread them
 * with the IBM stencil; one collide-and-stream step with Guo forcing;
 * interpolate the Guo velocity at the nodes; x(t+1) = x(t) + u (explicit
 * Euler).  The stresslets of eq_partStresslet_el/_int are accumulated at
 * every step from the same forces and positions, per mechanism, and
 * averaged over each sample interval: sigma^P = S / V with V = nx ny nz. */
#include "lbm_cells.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lbm_balance.h"
#include "lbm_glue.h"
#include "lbm_ibm.h"
#include "lbm_ibm_impl.h" /* lbm_ibm_mpi_bbox */
#include "lbm_placement.h"
#include "mem.h"
#include "mem_pairs.h"
#include "mem_scene.h"
#include "mem_shape.h"
#include "mem_stresslet.h"
#include "mem_wall.h"
#include "rc_fixsum.h"
#include "rc_output.h"
#include "rc_par.h"
#include "rc_provenance.h"
#include "rc_clock.h"
#include "rc_stats.h"

enum { PER_CELL_COLUMNS_MAX = 8 };
/* columns after the stresslets: taylor_mean, taylor_xz_mean, incl_xz_mean,
 * max_node_speed, volume_rel_mean (lbm_cells_sample writes them in order) */
enum { SCALAR_COLUMNS = 5 };

static const rc_key_spec specs[] = {
    {"cells", "kappa_int", RC_KEY_REAL, "0.001", 0, 1e3, 0, NULL, "l.u.",
     "node-node repulsion between cells (eq_mem_force_int); 0: none"},
    {"cells", "kappa_wall", RC_KEY_REAL, "0.001", 0, 1e3, 0, NULL, "l.u.",
     "node-wall repulsion (the law of eq_mem_force_int with the distance to the wall, "
     "cutoff 1 l.u.); needed when the walls are closer than a cell's diameter; 0: none"},
    {"cells", "pair_guard", RC_KEY_REAL, "1e-6", 0, 1, RC_KEY_MIN_OPEN, NULL, "l.u.",
     "repulsion guard: two nodes of different cells closer than this stop the run (exit 3; "
     "the d^-2 repulsion diverges); raise it to stop where the cells begin to overlap"},
    {"cells", "check_every", RC_KEY_INT, "10", 1, 1e9, 0, NULL, "steps",
     "interval of the collapsed/folded-triangle check"},
    {"cells", "force_every", RC_KEY_INT, "1", 1, 100, 0, NULL, "steps",
     "membrane and repulsion forces recomputed every N steps and held in between "
     "(1: every step, the paper's; more is faster and less accurate, docs/cells.md)"},
    {"membrane", "capillary_number", RC_KEY_REAL, NULL, 0, 1e6, RC_KEY_MIN_OPEN, NULL, "",
     "Ca = eta0 shear_rate r / kappa_s (eq_Ca): sets kappa_s, and kappa_b = 2.47e-3 r^2 "
     "kappa_s (tab_param; kappa_s/5 at r = 9) unless kappa_b is given"},
    {"membrane", "ramp_strain", RC_KEY_REAL, "0", 0, 1e9, 0, NULL, "strain",
     "kappa_s and kappa_b rise (or fall) geometrically from ramp_start times their values to "
     "them over this strain, so that a packing made at other moduli relaxes without a shock; "
     "must end within [run] transient_strain; 0: no ramp"},
    {"membrane", "ramp_start", RC_KEY_REAL, "1", 0, 1e6, RC_KEY_MIN_OPEN, NULL, "",
     "kappa_s and kappa_b at step 0 over their values (ramp_strain > 0); e.g. the packing's "
     "kappa_s over the run's, Ca / Ca_packing"},
    {"ibm", "stencil", RC_KEY_INT, "2", 2, 4, 0, NULL, "points",
     "immersed-boundary stencil: 2 (the paper's), 3 or 4 points per direction"},
};

rc_status lbm_cells_add_specs(rc_scene_t *s) {
  int n;
  const rc_key_spec *k = lbm_placement_specs(&n);
  RC_TRY(rc_scene_add_specs(s, k, n));
  return rc_scene_add_specs(s, specs, (int)(sizeof specs / sizeof specs[0]));
}

struct lbm_cells_s {
  mem_mesh_t *mesh;
  mem_moduli_t k;        /* the moduli of the current step */
  mem_moduli_t k_target; /* the scene's: k after the ramp */
  long ramp_steps;       /* 0: no ramp */
  double ramp_start;
  int ncell, nper, nface, nnode;
  int *off;
  int *tri_all; /* all cells' triangles with node offsets, for output */
  double *x, *f, *u;
  /* the per-term forces of the cells on the one-cell path (a scene of
   * fewer than MEM_BATCH / 2 cells; from node fterm0 on), whose stresslets
   * come from them; batched cells get theirs in the batch's work area */
  double *fterm[MEM_NTERMS];
  long fterm0;
  int nbatch;       /* batches of MEM_BATCH cells (mem_forces_batch_split), the last may be part-filled */
  int bthreads;     /* threads with a batch work area */
  size_t bstride;   /* doubles of one thread's work area */
  double *bwork;    /* packed positions, forces and scratch, per thread */
  /* Under MPI each cell is owned by the rank whose sites hold its
   * centroid: that rank computes its membrane forces, repulsion and guards
   * and sums its stresslets.  Owners change only at the first step after a
   * sample, when every rank's sums are zero (owners_due). */
  int *owner;        /* ncell */
  int *owned;        /* this rank's cells, ascending */
  int nowned, owners_due;
  long *share;       /* 2 ncell: the runs of f the ranks' cells fill (rc_par_share_runs) */
  int *share_by_rank; /* size + 1: rank r's runs are share[2q], share[2q + 1] for q in [by[r], by[r + 1]) */
  double *share_work; /* 3 nnode: the exchange's buffer */
  lbm_ibm_route_t *route; /* each cell's forces to the ranks that spread it */
  lbm_ibm_route_t *uroute; /* each cell's velocities to the ranks that keep it */
  /* Under MPI a rank keeps exact only the cells near it: near[k P + q]
   * where rank q's copy of cell k is moved every step (its owner, the
   * ranks its stencils reach and those whose cells' repulsion it enters,
   * with a margin of 4 near_skin); the other copies are refreshed from
   * the owners (lbm_cells_refresh) before any could have moved
   * near_skin, and at every sample. */
  unsigned char *near;
  unsigned char *near_me; /* ncell: near[k P + this rank] */
  unsigned char *near_old; /* ncell * P: the sets before a partial refresh */
  double *summ;            /* 8 ncell: the owners' cell boxes (6 ncell), hashes, finite flags */
  unsigned char *fin;      /* ncell: the finite flags as bytes */
  lbm_ibm_route_t *proute; /* positions to the ranks that newly keep a cell */
  int near_due, fresh; /* near to be recomputed; every copy exact */
  double near_skin, disp; /* the largest node displacement summed since the refresh */
  double cutoff;                 /* the pair repulsion's (0: none) */
  long refreshes, mpi_steps; /* refreshes, and steps on more than one rank */
  double kept_sum; /* the cells this rank kept exact, summed over the near updates */
  long near_updates;
  uint64_t *chash; /* per cell: the hash its kept copy must have (the refresh's check) */
  long routed, routed_gather; /* exchanges routed, and the doubles an allgather would send */
  double *s_int;
  int use_term[MEM_NTERMS];
  mem_pairs_t *pairs;
  mem_wall_params_t wall;
  int use_wall;
  int spread_before; /* the force field holds only the plan's last spread */
  int marked;        /* the marked node: the one farthest from the vorticity axis at the start */
  lbm_stencil stencil;
  lbm_ibm_plan_t *plan;
  long check_every, force_every, steps;
  mem_stress_t *acc; /* per cell, summed over the steps since the last sample */
  long nacc;
  double max_speed;
  mem_phase_t *phase;
  double box[3];
  int periodic[3];
  double radius, cell_volume, box_volume, phi, ca;
  int ncol, ncell_cols;
  double timing[LBM_CELLS_NPHASES]; /* wall seconds per phase, summed */
  double cpu[LBM_CELLS_NPHASES];    /* the process's CPU seconds per phase */
  long work_steps, work_spread;      /* steps, and the nodes this rank spread in them */
  lbm_placement_t placed;            /* how the cells were placed, the packer's report */
  char (*colnames)[32];
  lbm_glue_t *glue; /* not owned: glued wall layers (lbm_glue.c), or NULL */
};

/* The cells in the SIMD batches (the last batch may be part-filled). */
static int batched_cells(const lbm_cells_t *c) {
  return c->nbatch * MEM_BATCH < c->ncell ? c->nbatch * MEM_BATCH : c->ncell;
}

static rc_status alloc_arrays(lbm_cells_t *c) {
  const size_t n3 = 3 * (size_t)c->nnode;
  c->x = calloc(n3, sizeof(double));
  c->f = calloc(n3, sizeof(double));
  c->u = calloc(n3, sizeof(double));
  int bad = !c->x || !c->f || !c->u;
  /* Dense scenes: the membrane forces of whole batches of cells in the
   * SIMD layout (bench coupled: 13.8 -> 4 ms per step at 233 cells).  A
   * lane costs about half a cell on the one-cell path, so a scene of at
   * least MEM_BATCH / 2 cells puts every cell in a batch, the last one
   * padded with copies, and fewer cells take the one-cell path.  One path
   * for all the cells of a scene, whatever a rank holds: a cell's batched
   * forces do not depend on its lane or its batch-mates
   * (test_forces_batch), while the one-cell path's differ in the last
   * bits, so cells may change rank (ownership by centroid, docs/scaling.md)
   * without changing the run's bits. */
  c->nbatch = c->ncell >= MEM_BATCH / 2 ? (c->ncell + MEM_BATCH - 1) / MEM_BATCH : 0;
  c->fterm0 = (long)batched_cells(c) * c->nper;
  const size_t nt = 3 * ((size_t)c->nnode - (size_t)c->fterm0);
  for (int t = 0; t < MEM_NTERMS; t++)
    if (c->use_term[t] && nt > 0) bad |= !(c->fterm[t] = calloc(nt, sizeof(double)));
  if (c->nbatch > 0) {
    c->bthreads = omp_get_max_threads();
    c->bstride = 6 * MEM_BATCH * (size_t)c->nper + mem_forces_batch_work(c->mesh);
    c->bwork = malloc(sizeof(double) * c->bstride * (size_t)c->bthreads);
    bad |= !c->bwork;
  }
  c->s_int = calloc(9 * (size_t)c->ncell, sizeof(double));
  c->owner = calloc((size_t)c->ncell, sizeof(int));
  c->owned = malloc(sizeof(int) * (size_t)c->ncell);
  c->owners_due = 1;
  c->near_due = c->fresh = 1;
  bad |= !c->owner || !c->owned;
  if (rc_par_size() > 1) {
    c->share = malloc(sizeof(long) * 2 * (size_t)c->ncell);
    c->share_by_rank = malloc(sizeof(int) * ((size_t)rc_par_size() + 1));
    c->share_work = malloc(sizeof(double) * 3 * (size_t)c->nnode);
    bad |= !c->share || !c->share_by_rank || !c->share_work;
    bad |= lbm_ibm_route_create(&c->route) != RC_OK;
    bad |= lbm_ibm_route_create(&c->uroute) != RC_OK;
    c->near = calloc((size_t)c->ncell * (size_t)rc_par_size(), 1);
    c->near_me = calloc((size_t)c->ncell, 1);
    c->near_old = calloc((size_t)c->ncell * (size_t)rc_par_size(), 1);
    c->summ = malloc(sizeof(double) * 8 * (size_t)c->ncell);
    c->fin = malloc((size_t)c->ncell);
    bad |= !c->near_old || !c->summ || !c->fin || lbm_ibm_route_create(&c->proute) != RC_OK;
    c->chash = malloc(sizeof(uint64_t) * (size_t)c->ncell);
    bad |= !c->near || !c->near_me || !c->chash;
  }
  c->phase = calloc((size_t)c->ncell, sizeof(mem_phase_t));
  c->acc = calloc((size_t)c->ncell, sizeof(mem_stress_t));
  c->off = malloc(sizeof(int) * (size_t)(c->ncell + 1));
  c->tri_all = malloc(sizeof(int) * 3 * (size_t)c->nface * (size_t)c->ncell);
  bad |= !c->s_int || !c->phase || !c->off || !c->tri_all || !c->acc;
  return bad ? rc_error(RC_ENOMEM, "cells: cannot allocate %d cells of %d nodes",
                        c->ncell, c->nper)
             : RC_OK;
}

void lbm_cells_free(lbm_cells_t *c) {
  if (!c) return;
  mem_mesh_free(c->mesh);
  mem_pairs_free(c->pairs);
  lbm_ibm_plan_free(c->plan);
  free(c->off);
  free(c->tri_all);
  free(c->x);
  free(c->f);
  free(c->u);
  for (int t = 0; t < MEM_NTERMS; t++) free(c->fterm[t]);
  free(c->bwork);
  free(c->owner);
  free(c->owned);
  free(c->share);
  free(c->share_by_rank);
  free(c->share_work);
  lbm_ibm_route_free(c->route);
  lbm_ibm_route_free(c->uroute);
  free(c->near);
  free(c->near_me);
  free(c->near_old);
  free(c->summ);
  free(c->fin);
  lbm_ibm_route_free(c->proute);
  free(c->chash);
  free(c->s_int);
  free(c->phase);
  free(c->acc);
  free(c->colnames);
  free(c);
}

static void add_column(lbm_cells_t *c, const char *name) {
  snprintf(c->colnames[c->ncol++], 32, "%s", name);
}

rc_status lbm_cells_moduli(const rc_scene_t *s, double shear_rate, double eta0, mem_moduli_t *k,
                           double *radius, double *ca, int *stencil) {
  RC_TRY(mem_scene_moduli(s, k));
  long v = 2;
  if (rc_scene_has_section(s, "ibm")) RC_TRY(rc_scene_get_int(s, "ibm", "stencil", &v));
  *stencil = (int)v;
  *radius = 9;
  if (rc_scene_has(s, "capsule", "radius")) RC_TRY(rc_scene_get_real(s, "capsule", "radius", radius));
  RC_TRY(rc_scene_exclusive(s, "membrane", "kappa_s", "capillary_number"));
  if (rc_scene_has(s, "membrane", "capillary_number")) {
    RC_TRY(rc_scene_get_real(s, "membrane", "capillary_number", ca));
    if (shear_rate == 0)
      return rc_scene_key_error(s, "membrane", "capillary_number",
                                "needs a sheared scene ([walls] with a shear rate); give kappa_s");
    k->kappa_s = eta0 * fabs(shear_rate) * *radius / *ca;
    /* the paper keeps kappa_b / (kappa_s r^2) fixed (tab_param), so a
     * resolution change keeps the same cell */
    if (!rc_scene_is_given(s, "membrane", "kappa_b"))
      k->kappa_b = LBM_CELLS_KB_RATIO * *radius * *radius * k->kappa_s;
  } else {
    *ca = k->kappa_s > 0 ? eta0 * fabs(shear_rate) * *radius / k->kappa_s : INFINITY;
  }
  return RC_OK;
}

/* The moduli ramp: kappa_s and kappa_b scaled by ramp_start^(1 - t/T)
 * until step T, a function of the step alone (restarts continue bitwise).
 * Geometric, because a packing's moduli and a run's differ by decades
 * (81x at Ca 0.001 in the campaign, docs/dense.md). */
static rc_status ramp_from_scene(const rc_scene_t *s, double shear_rate, lbm_cells_t *c) {
  c->k_target = c->k;
  c->ramp_start = 1;
  double strain = 0;
  if (rc_scene_has_section(s, "membrane")) {
    RC_TRY(rc_scene_get_real(s, "membrane", "ramp_strain", &strain));
    RC_TRY(rc_scene_get_real(s, "membrane", "ramp_start", &c->ramp_start));
  }
  if (strain == 0) {
    if (rc_scene_is_given(s, "membrane", "ramp_start"))
      return rc_scene_key_error(s, "membrane", "ramp_start", "needs [membrane] ramp_strain > 0");
    return RC_OK;
  }
  if (shear_rate == 0)
    return rc_scene_key_error(s, "membrane", "ramp_strain",
                              "needs a sheared scene ([walls] with a shear rate)");
  c->ramp_steps = (long)ceil(strain / fabs(shear_rate));
  return RC_OK;
}

static void ramp_apply(lbm_cells_t *c, long t) {
  const double f = t >= c->ramp_steps ? 1 : pow(c->ramp_start, 1 - (double)t / (double)c->ramp_steps);
  c->k.kappa_s = c->k_target.kappa_s * f;
  c->k.kappa_b = c->k_target.kappa_b * f;
}

long lbm_cells_ramp_steps(const lbm_cells_t *c) { return c->ramp_steps; }

rc_status lbm_cells_create(const rc_scene_t *s, const lbm_params_t *lp,
                           double shear_rate, double eta0, lbm_cells_t **out) {
  *out = NULL;
  if (!rc_scene_has_section(s, "cells")) return RC_OK;
  lbm_cells_t *c = calloc(1, sizeof *c);
  if (!c) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = mem_scene_mesh(s, 0, &c->mesh);
  int stencil = 2;
  if (st == RC_OK) st = lbm_cells_moduli(s, shear_rate, eta0, &c->k, &c->radius, &c->ca, &stencil);
  c->stencil = stencil == 3 ? LBM_STENCIL_3 : (stencil == 4 ? LBM_STENCIL_4 : LBM_STENCIL_2);
  if (st == RC_OK) st = rc_scene_get_int(s, "cells", "check_every", &c->check_every);
  if (st == RC_OK) st = rc_scene_get_int(s, "cells", "force_every", &c->force_every);
  if (st == RC_OK) st = ramp_from_scene(s, shear_rate, c);
  if (st != RC_OK) {
    lbm_cells_free(c);
    return st;
  }
  c->nper = mem_mesh_nnodes(c->mesh);
  c->nface = mem_mesh_nfaces(c->mesh);
  c->cell_volume = mem_mesh_volume0(c->mesh);
  c->box_volume = (double)lp->nx * lp->ny * lp->nz;
  double *xp = NULL;
  if (st == RC_OK)
    st = lbm_placement_run(s, lp, c->mesh, &c->k, c->radius, (int)c->stencil, &xp, &c->placed);
  c->ncell = c->placed.ncell;
  c->phi = c->ncell * c->cell_volume / c->box_volume;
  c->nnode = c->ncell * c->nper;
  c->use_term[MEM_TERM_SHEAR] = c->k.kappa_s > 0 || c->k.kappa_alpha > 0;
  c->use_term[MEM_TERM_BENDING] = c->k.kappa_b > 0;
  c->use_term[MEM_TERM_AREA] = c->k.kappa_a > 0;
  c->use_term[MEM_TERM_VOLUME] = c->k.kappa_v > 0;
  if (st == RC_OK) st = alloc_arrays(c);
  if (st == RC_OK) st = lbm_ibm_plan_create(c->stencil, &c->plan);
  /* under MPI a rank spreads and interpolates only the cells near it */
  if (st == RC_OK) lbm_ibm_plan_groups(c->plan, c->ncell, c->off);
  /* each velocity goes only to the ranks that keep its cell (uroute) */
  if (st == RC_OK && rc_par_size() > 1) {
    lbm_ibm_plan_set_local(c->plan);
    lbm_ibm_plan_keep(c->plan, c->near_me); /* far cells are neither tested nor read */
  }
  if (st == RC_OK) {
    memcpy(c->x, xp, sizeof(double) * 3 * (size_t)c->nnode);
    /* every MPI rank holds every cell and moves it by the same arithmetic:
     * they start from rank 0's placement, whatever the packer's threads */
    st = rc_par_bcast(c->x, sizeof(double) * 3 * (size_t)c->nnode, 0);
  }
  if (st == RC_OK) {
    /* a node near the y axis through the centre has no well-defined angle
     * about it (an RBC's pole when its axis is y): mark the node of cell 0
     * farthest from that axis */
    double mean[3] = {0, 0, 0}, far = -1;
    for (int i = 0; i < c->nper; i++)
      for (int a = 0; a < 3; a++) mean[a] += c->x[3 * i + a] / c->nper;
    for (int i = 0; i < c->nper; i++) {
      const double dx = c->x[3 * i] - mean[0], dz = c->x[3 * i + 2] - mean[2];
      if (dx * dx + dz * dz > far) {
        far = dx * dx + dz * dz;
        c->marked = i;
      }
    }
    const int *tri = mem_mesh_triangles(c->mesh);
    for (int k = 0; k <= c->ncell; k++) c->off[k] = k * c->nper;
    for (int k = 0; k < c->ncell; k++) {
      for (int j = 0; j < 3 * c->nface; j++) c->tri_all[3 * c->nface * k + j] = tri[j] + c->off[k];
      mem_phase_reset(&c->phase[k]);
    }
  }
  free(xp);
  c->box[0] = lp->nx;
  c->box[1] = lp->ny;
  c->box[2] = lp->nz;
  c->periodic[0] = c->periodic[1] = 1;
  c->periodic[2] = !lp->walls;
  double kint = 0;
  if (st == RC_OK) st = rc_scene_get_real(s, "cells", "kappa_int", &kint);
  if (st == RC_OK && c->ncell > 1 && kint > 0) { /* one cell: no pair search at all */
    mem_pairs_params_t pp = mem_pairs_params_default();
    for (int a = 0; a < 3; a++) {
      pp.box[a] = c->box[a];
      pp.periodic[a] = c->periodic[a];
    }
    pp.origin[2] = -0.5;
    pp.kappa_int = kint;
    st = rc_scene_get_real(s, "cells", "pair_guard", &pp.d_min);
    pp.nthreads = c->nnode >= 32768 ? 0 : 1;
    if (st == RC_OK) st = mem_pairs_create(&pp, &c->pairs);
    c->cutoff = pp.cutoff;
  }
  if (st == RC_OK && lp->walls) { /* no walls: no wall pass */
    c->wall = mem_wall_params_default();
    c->wall.z_lo = -0.5;
    c->wall.z_hi = lp->nz - 0.5;
    st = rc_scene_get_real(s, "cells", "kappa_wall", &c->wall.kappa_wall);
    c->use_wall = c->wall.kappa_wall > 0;
    if (st == RC_OK && c->use_wall) st = mem_wall_params_check(&c->wall);
  }
  c->near_skin = LBM_CELLS_NEAR_SKIN;
  if (st == RC_OK && rc_scene_has(s, "parallel", "near_skin"))
    st = rc_scene_get_real(s, "parallel", "near_skin", &c->near_skin);
  /* time-series columns */
  c->ncell_cols = c->ncell < PER_CELL_COLUMNS_MAX ? c->ncell : PER_CELL_COLUMNS_MAX;
  const int ncols = MEM_NMECH * 9 + SCALAR_COLUMNS + 3 * c->ncell_cols;
  c->colnames = calloc((size_t)ncols, sizeof *c->colnames);
  if (st == RC_OK && !c->colnames) st = rc_error(RC_ENOMEM, "out of memory");
  if (st == RC_OK) {
    const char *comp[9] = {"xx", "xy", "xz", "yx", "yy", "yz", "zx", "zy", "zz"};
    char name[32];
    for (int m = 0; m < MEM_NMECH; m++)
      for (int j = 0; j < 9; j++) {
        snprintf(name, sizeof name, "sp_%s_%s", mem_mech_name((mem_mech_t)m), comp[j]);
        add_column(c, name);
      }
    add_column(c, "taylor_mean");
    add_column(c, "taylor_xz_mean");
    add_column(c, "incl_xz_mean");
    add_column(c, "max_node_speed");
    add_column(c, "volume_rel_mean");
    for (int k = 0; k < c->ncell_cols; k++) {
      snprintf(name, sizeof name, "taylor_%d", k);
      add_column(c, name);
      snprintf(name, sizeof name, "incl_xz_%d", k);
      add_column(c, name);
      snprintf(name, sizeof name, "phase_%d", k);
      add_column(c, name);
    }
  }
  if (st != RC_OK) {
    lbm_cells_free(c);
    return st;
  }
  *out = c;
  return RC_OK;
}

void lbm_cells_print(const lbm_cells_t *c) {
  printf("  %-28s %12d  %s\n", "cells", c->ncell, "");
  printf("  %-28s %12d  %s\n", "nodes per cell", c->nper, "");
  printf("  %-28s %12.6g  %s\n", "cell radius r", c->radius, "l.u.");
  printf("  %-28s %12.6g  %s\n", "cell volume (mesh)", c->cell_volume, "l.u.^3");
  printf("  %-28s %12.6g  %s\n", "volume fraction (bare)", c->phi, "");
  printf("  %-28s %12.6g  %s\n", "capillary number Ca", c->ca, "eta0 rate r / kappa_s");
  printf("  %-28s %12.6g  %s\n", "kappa_s", c->k_target.kappa_s, "l.u.");
  printf("  %-28s %12.6g  %s\n", "kappa_b", c->k_target.kappa_b, c->use_term[MEM_TERM_BENDING] ? "l.u." : "(off)");
  if (c->ramp_steps > 0)
    printf("  %-28s %12ld  %s%g%s\n", "moduli ramp", c->ramp_steps, "steps, kappa_s and kappa_b from ",
           c->ramp_start, "x (geometric)");
  printf("  %-28s %12.6g  %s\n", "kappa_alpha", c->k.kappa_alpha, "l.u.");
  printf("  %-28s %12.6g  %s\n", "kappa_a", c->k.kappa_a, c->use_term[MEM_TERM_AREA] ? "l.u." : "(off)");
  printf("  %-28s %12.6g  %s\n", "kappa_v", c->k.kappa_v, c->use_term[MEM_TERM_VOLUME] ? "l.u." : "(off)");
  printf("  %-28s %12d  %s\n", "IBM stencil", (int)c->stencil, "points");
  printf("  %-28s %12ld  %s\n", "forces recomputed every", c->force_every,
         c->force_every > 1 ? "steps (held in between)" : "step");
  printf("  %-28s %12.6g  %s\n", "kappa_wall (node-wall)", c->use_wall ? c->wall.kappa_wall : 0.0,
         c->use_wall ? "l.u." : "(off)");
  printf("  %-28s %12s  %s\n", "pair repulsion", c->pairs ? "on" : "off",
         c->ncell > 1 ? "" : "(one cell: no pair search)");
  fflush(stdout);
}

int lbm_cells_ncolumns(const lbm_cells_t *c) { return c->ncol; }
long lbm_cells_force_every(const lbm_cells_t *c) { return c->force_every; }
const char *lbm_cells_column(const lbm_cells_t *c, int i) { return c->colnames[i]; }

static const mem_mech_t term_mech[MEM_NTERMS] = {MEM_MECH_SHEAR, MEM_MECH_BENDING, MEM_MECH_AREA,
                                                 MEM_MECH_VOLUME};

/* One cell: forces per term, and the stresslets per mechanism while the
 * cell's forces are in cache. */
static rc_status cell_forces(lbm_cells_t *c, int k) {
  double *ft[MEM_NTERMS];
  for (int m = 0; m < MEM_NTERMS; m++)
    ft[m] = c->fterm[m] ? c->fterm[m] + 3 * (c->off[k] - c->fterm0) : NULL;
  const double *xk = c->x + 3 * c->off[k];
  RC_TRY(mem_forces(c->mesh, &c->k, xk, c->f + 3 * c->off[k], ft, NULL, NULL));
  const int own[2] = {0, c->nper};
  for (int m = 0; m < MEM_NTERMS; m++)
    if (ft[m])
      RC_TRY(mem_stress_add_cells(&c->acc[k], term_mech[m], 1, own, xk, ft[m], c->box,
                                  c->periodic));
  return RC_OK;
}

/* The `used` (1..MEM_BATCH) cells cells[0..used) as one batch in the SIMD
 * layout, in the calling thread's work area; lanes past the last cell
 * repeat it and are dropped. */
static rc_status batch_forces(lbm_cells_t *c, const int *cells, int used) {
  const int t = omp_get_thread_num();
  if (t >= c->bthreads) return rc_error(RC_EINTERNAL, "cells: thread %d has no work area", t);
  double *xb = c->bwork + c->bstride * (size_t)t, *fb = xb + 3 * MEM_BATCH * (size_t)c->nper;
  double *work = fb + 3 * MEM_BATCH * (size_t)c->nper;
  const double *xs[MEM_BATCH];
  double *fs[MEM_BATCH];
  for (int j = 0; j < MEM_BATCH; j++) {
    const int k = cells[j < used ? j : used - 1];
    xs[j] = c->x + 3 * c->off[k];
    fs[j] = j < used ? c->f + 3 * c->off[k] : work; /* the scratch is free again by then */
  }
  mem_batch_pack(c->mesh, xs, xb);
  double s[MEM_BATCH][MEM_NTERMS][9];
  rc_status st = mem_forces_batch_split(c->mesh, &c->k, xb, fb, work, s);
  if (st != RC_OK)
    return rc_error(st, "cells %d..%d (a batch): %s", cells[0], cells[used - 1], rc_last_error());
  mem_batch_unpack(c->mesh, fb, fs);
  for (int j = 0; j < used; j++)
    for (int m = 0; m < MEM_NTERMS; m++)
      if (c->use_term[m]) RC_TRY(mem_stress_add_tensor(&c->acc[cells[j]], term_mech[m], s[j][m]));
  return RC_OK;
}

rc_status lbm_cells_prepare(const lbm_cells_t *c, lbm_t *lb) {
  return lbm_ibm_prepare(lb, c->stencil);
}

/* The work items of this rank's cells: batches of MEM_BATCH owned cells
 * (the last padded) in a scene that batches, else one cell each. */
static int own_items(const lbm_cells_t *c) {
  return c->nbatch > 0 ? (c->nowned + MEM_BATCH - 1) / MEM_BATCH : c->nowned;
}

static rc_status item_forces(lbm_cells_t *c, int it) {
  if (c->nbatch == 0) return cell_forces(c, c->owned[it]);
  const int left = c->nowned - it * MEM_BATCH;
  return batch_forces(c, c->owned + it * MEM_BATCH, left < MEM_BATCH ? left : MEM_BATCH);
}

/* Where cell k's nodes are: the mean of their minimum images about its
 * first node, wrapped into the box. */
static void centroid_of(const lbm_cells_t *c, const double *x, int k, double g[3]) {
  const double *x0 = x + 3 * c->off[k];
  double s[3] = {0, 0, 0};
  for (int i = c->off[k]; i < c->off[k + 1]; i++)
    for (int a = 0; a < 3; a++) {
      double d = x[3 * i + a] - x0[a];
      if (c->periodic[a]) d -= c->box[a] * nearbyint(d / c->box[a]);
      s[a] += d;
    }
  for (int a = 0; a < 3; a++) {
    g[a] = x0[a] + s[a] / (c->off[k + 1] - c->off[k]);
    if (c->periodic[a]) g[a] -= c->box[a] * floor(g[a] / c->box[a]);
  }
}

static void cell_centroid(const lbm_cells_t *c, int k, double g[3]) {
  centroid_of(c, c->x, k, g);
}

void lbm_cells_plane_work(const lbm_cells_t *c, const double *x, const int box[3],
                          double node_work, double *work[3]) {
  for (int a = 0; a < 3; a++)
    for (int i = 0; i < box[a]; i++) work[a][i] = 0;
  for (int k = 0; k < c->ncell; k++) {
    double g[3];
    centroid_of(c, x ? x : c->x, k, g);
    for (int a = 0; a < 3; a++)
      work[a][lbm_balance_plane(g[a], box[a])] += node_work * (c->off[k + 1] - c->off[k]);
  }
}

/* The node positions of a restart's checkpoint (NULL when it cannot be
 * read as one: the restart itself then says why). */
static double *checkpoint_positions(const lbm_cells_t *c, const char *path) {
  rc_h5_t *h = NULL;
  size_t n = 0;
  double *x = NULL;
  if (rc_h5_open_read_all(path, &h) == RC_OK && rc_h5_size(h, "/cells/positions", &n) == RC_OK &&
      n == 3 * (size_t)c->nnode && (x = malloc(sizeof(double) * n)) != NULL &&
      rc_h5_read_double(h, "/cells/positions", x, n) != RC_OK) {
    free(x);
    x = NULL;
  }
  rc_h5_close(h);
  rc_error_clear();
  /* every rank balances alike or none does */
  int none = x == NULL;
  if (rc_par_max_int(&none, 1) != RC_OK || none) {
    free(x);
    return NULL;
  }
  return x;
}

rc_status lbm_cells_balance(const lbm_cells_t *c, const rc_scene_t *s, lbm_params_t *p,
                            const char *restart, double *work[3]) {
  if (!p->distributed || rc_par_size() == 1) return RC_OK;
  const char *how = "cells";
  if (rc_scene_has(s, "parallel", "balance"))
    RC_TRY(rc_scene_get_string(s, "parallel", "balance", &how));
  if (strcmp(how, "cells")) return RC_OK;
  const int box[3] = {p->nx, p->ny, p->nz};
  for (int a = 0; a < 3; a++) {
    work[a] = malloc(sizeof(double) * (size_t)box[a]);
    if (!work[a]) return rc_error(RC_ENOMEM, "out of memory");
  }
  /* a restart balances for where the cells are now */
  double *x = restart ? checkpoint_positions(c, restart) : NULL;
  lbm_cells_plane_work(c, x, box, LBM_BALANCE_NODE_WORK, work);
  free(x);
  for (int a = 0; a < 3; a++) p->plane_work[a] = work[a];
  return RC_OK;
}

/* Each cell to the rank whose sites hold its centroid (every rank decides
 * the same from the replicated positions), this rank's list, and the runs
 * of f each rank then fills. */
static void assign_owners(lbm_cells_t *c, const lbm_t *lb) {
  const int nr = rc_par_size(), me = rc_par_rank();
  c->nowned = 0;
  for (int k = 0; k < c->ncell; k++) {
    if (nr > 1) {
      double g[3];
      cell_centroid(c, k, g);
      c->owner[k] = lbm_point_rank(lb, g);
    }
    if (c->owner[k] == me) c->owned[c->nowned++] = k;
  }
  if (nr == 1) return;
  int n = 0;
  for (int r = 0; r < nr; r++) {
    c->share_by_rank[r] = n;
    for (int k = 0; k < c->ncell; k++) {
      if (c->owner[k] != r) continue;
      /* a cell right after this rank's last run extends it */
      if (n > c->share_by_rank[r] && c->share[2 * (n - 1)] + c->share[2 * (n - 1) + 1] == 3L * c->off[k]) {
        c->share[2 * (n - 1) + 1] += 3L * (c->off[k + 1] - c->off[k]);
        continue;
      }
      c->share[2 * n] = 3L * c->off[k];
      c->share[2 * n + 1] = 3L * (c->off[k + 1] - c->off[k]);
      n++;
    }
  }
  c->share_by_rank[nr] = n;
}

/* FNV-1a over the bytes of cell k's positions. */
static uint64_t cell_hash(const lbm_cells_t *c, int k) {
  const unsigned char *b = (const unsigned char *)(c->x + 3 * (size_t)c->off[k]);
  const size_t n = sizeof(double) * 3 * (size_t)(c->off[k + 1] - c->off[k]);
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

/* This rank's column of the near sets, to the pair finder and the stats. */
static rc_status near_apply(lbm_cells_t *c) {
  const int P = rc_par_size(), me = rc_par_rank();
  long kept = 0;
  for (int k = 0; k < c->ncell; k++) kept += c->near_me[k] = c->near[(size_t)k * P + me];
  /* the repulsion reads only the cells this rank keeps */
  if (c->pairs) RC_TRY(mem_pairs_set_partners(c->pairs, c->ncell, c->near_me));
  c->kept_sum += (double)kept / c->ncell;
  c->near_updates++;
  c->near_due = 0;
  return RC_OK;
}

/* Which ranks keep which cells exact until the next refresh, from the
 * exact positions every rank holds now (the same answer on every rank).
 * Cell k is near rank q when q owns it, or its node box grown by 4 s
 * meets q's sites with the stencil's reach (lbm_ibm_mpi_box_reaches), or
 * (with pair repulsion) grown by cutoff + 4 s it meets the hull of the
 * boxes of q's own cells; s is near_skin.  Until a copy could have moved
 * s (the refresh comes first), a cell whose stencils reach q's sites was
 * within 2 s of doing so, and a node of another cell within the cutoff
 * of a node of a cell q owns was within cutoff + 2 s of that cell's box.
 * So every rank that reads a cell's positions in a step keeps it exact. */
static rc_status near_update(lbm_cells_t *c, const lbm_t *lb) {
  const double s4 = 4 * c->near_skin;
  RC_TRY(lbm_ibm_near(lb, c->stencil, c->ncell, c->off, c->owner, c->x, s4,
                      c->cutoff > 0 ? c->cutoff + s4 : -1, c->near));
  return near_apply(c);
}

/* The promise checked: every copy this rank kept exact (near, not its
 * own) hashes to c->chash[k], its owner's; RC_EINTERNAL on every rank if
 * one does not.  Collective. */
static rc_status check_kept(const lbm_cells_t *c, long step) {
  const int me = rc_par_rank();
  long bad = c->ncell;
  for (int k = 0; k < c->ncell && bad == c->ncell; k++)
    if (c->near_me[k] && c->owner[k] != me && cell_hash(c, k) != c->chash[k]) bad = k;
  RC_TRY(rc_par_min_long(&bad, 1));
  if (bad < c->ncell)
    return rc_error(RC_EINTERNAL, "after step %ld a rank's copy of cell %ld differs from its "
                    "owner's (a bug: please report it with the scene)", step, bad);
  return RC_OK;
}

rc_status lbm_cells_refresh(lbm_cells_t *c, long step) {
  const int P = rc_par_size(), me = rc_par_rank();
  if (P == 1 || c->fresh) return RC_OK;
  for (int k = 0; k < c->ncell; k++)
    if (c->near_me[k] && c->owner[k] != me) c->chash[k] = cell_hash(c, k);
  RC_TRY(rc_par_share_runs(c->x, c->share, c->share_by_rank, c->share_work));
  RC_TRY(check_kept(c, step)); /* the owners' bits are the kept copies' */
  c->fresh = 1;
  c->disp = 0;
  c->near_due = 1;
  c->refreshes++;
  return RC_OK;
}

/* Between samples: the far copies stay as they are.  Each owner's
 * cells' boxes and hashes go to every rank (an exact merge of 8 doubles a
 * cell), every rank checks the copies it kept against the hashes, the
 * near sets are recomputed from the boxes, and each cell's positions go
 * only to the ranks that keep it now and did not before. */
static rc_status refresh_partial(lbm_cells_t *c, lbm_t *lb, long step) {
  const int P = rc_par_size();
  const size_t n = (size_t)c->ncell;
  double *box = c->summ, *hash = c->summ + 6 * n, *finite = c->summ + 7 * n;
  memset(c->summ, 0, sizeof(double) * 8 * n);
  for (int q = 0; q < c->nowned; q++) {
    const int k = c->owned[q];
    finite[k] = lbm_ibm_mpi_bbox(c->x + 3 * (size_t)c->off[k], c->off[k + 1] - c->off[k],
                                 box + 6 * (size_t)k, box + 6 * (size_t)k + 3);
    const uint64_t h = cell_hash(c, k);
    memcpy(hash + k, &h, sizeof h);
  }
  RC_TRY(rc_par_merge_owned(c->summ, 8L * c->ncell));
  memcpy(c->chash, hash, sizeof(uint64_t) * n);
  RC_TRY(check_kept(c, step));
  for (size_t k = 0; k < n; k++) c->fin[k] = finite[k] != 0;
  memcpy(c->near_old, c->near, n * P);
  const double s4 = 4 * c->near_skin;
  RC_TRY(lbm_ibm_near_boxes(lb, c->stencil, c->ncell, c->owner, box, c->fin, s4,
                            c->cutoff > 0 ? c->cutoff + s4 : -1, c->near));
  RC_TRY(lbm_ibm_route_newly_near(c->proute, lb, c->ncell, c->off, c->owner, c->near_old,
                                  c->near, c->x));
  RC_TRY(near_apply(c));
  c->disp = 0;
  c->refreshes++;
  return RC_OK;
}

/* A failure some ranks found at one step (each its lowest bad index, or
 * `none`): every rank returns the line of a rank that found the lowest,
 * so the message is the one-rank run's whatever the ranks' copies. */
static rc_status agree_first(rc_status st, long bad, long none) {
  if (rc_par_size() == 1) return st;
  long first = bad;
  RC_TRY(rc_par_min_long(&first, 1));
  if (first >= none) return RC_OK;
  return rc_par_agree(bad == first ? st : RC_OK);
}

/* The forces each rank computed (its cells, fixed between two samples)
 * to the ranks that need them. */
static rc_status share_forces(lbm_cells_t *c, lbm_t *lb) {
  if (rc_par_size() == 1) return RC_OK;
  /* held forces (force_every > 1) are spread for several steps, also by
   * ranks a cell moves into meanwhile: every rank gets them all */
  if (c->force_every > 1)
    return rc_par_share_runs(c->f, c->share, c->share_by_rank, c->share_work);
  /* else each cell's to the ranks its stencils reach this step */
  c->routed++;
  for (int q = 0; q < c->nowned; q++) {
    const int k = c->owned[q];
    c->routed_gather += 3L * (c->off[k + 1] - c->off[k]) * (rc_par_size() - 1);
  }
  return lbm_ibm_route_forces(c->route, lb, c->stencil, c->ncell, c->off, c->owner, c->near, c->x,
                              c->f);
}

/* Pair and wall repulsion on the nodes of the cells cells[0..n), with
 * their stresslets into s_int (eq_mem_force_int). */
static rc_status repulsion(lbm_cells_t *c, int n, const int *cells, long t) {
  rc_status st = RC_OK;
  if (c->pairs) {
    st = mem_pairs_compute_cells(c->pairs, c->ncell, c->off, c->x, c->f, c->s_int, n, cells, NULL);
    if (st != RC_OK)
      return rc_error(st, "unstable: %s at step %ld; lower [walls] shear_rate or raise [cells] "
                      "kappa_int ([cells] pair_guard is the guard's distance)", rc_last_error(), t);
  }
  for (int q = 0; c->use_wall && q < n && st == RC_OK; q++) {
    const int k = cells[q];
    st = mem_wall_compute(&c->wall, 1, c->off + k, c->x, c->f, c->s_int + 9 * (size_t)k, NULL);
    if (st != RC_OK)
      return rc_error(st, "unstable: %s at step %ld; raise [cells] kappa_wall or lower "
                      "[walls] shear_rate", rc_last_error(), t);
  }
  return RC_OK;
}

rc_status lbm_cells_step(lbm_cells_t *c, lbm_t *lb) {
  rc_status st = RC_OK;
  const long t = lbm_time(lb);
  double t0 = rc_wtime(), t1, u0 = rc_cputime(), u1;
#define PHASE(ph)                                                                        \
  (t1 = rc_wtime(), u1 = rc_cputime(), c->timing[ph] += t1 - t0, c->cpu[ph] += u1 - u0, \
   t0 = t1, u0 = u1)
  const int nr = rc_par_size(), r = rc_par_rank();
  if (c->owners_due && c->nacc == 0) { /* no rank holds sums: owners may change */
    RC_TRY(lbm_cells_refresh(c, t)); /* from every cell's exact centroid */
    assign_owners(c, lb);
    c->owners_due = 0;
    c->near_due = 1;
  }
  if (nr > 1 && c->near_due) RC_TRY(near_update(c, lb));
  const int nitems = own_items(c);
  /* forces held for force_every steps: the stresslets are sampled when
   * they are computed (nacc counts those steps) */
  if (c->steps % c->force_every == 0) {
    if (c->ramp_steps > 0) ramp_apply(c, t);
    /* Under MPI each rank computes the forces on the nodes of its cells
     * (c->owned): membrane, then repulsion (each node sums its own
     * partners, from the replicated positions), as one rank would.  The
     * others' forces arrive in one allgather of the ranks' runs
     * (share_forces), their stresslet sums in an exact merge at samples
     * (lbm_cells_replicas_sync).  What follows the exchange (the glue, the
     * move) runs on every rank on the whole state. */
/* threads only pay off for many nodes: a parallel region per step costs
 * tens of microseconds, and far more on a loaded machine */
#pragma omp parallel for schedule(dynamic) if (c->nnode >= 16384 && nitems > 1)
    for (int it = 0; it < nitems; it++) {
      rc_status sk = item_forces(c, it);
      if (sk != RC_OK) {
#pragma omp critical
        st = sk;
      }
    }
    PHASE(LBM_CELLS_MEMBRANE);
    rc_status sr = RC_OK;
    if (st == RC_OK && (c->pairs || c->use_wall)) {
      for (int q = 0; q < c->nowned; q++) memset(c->s_int + 9 * (size_t)c->owned[q], 0, sizeof(double) * 9);
      sr = repulsion(c, c->nowned, c->owned, t);
    }
    PHASE(LBM_CELLS_PAIRS);
    /* one collective tells every rank of a failure anywhere (and none
     * waits in the merge for a rank that stopped) */
    int failed[2] = {st != RC_OK, sr != RC_OK};
    if (nr > 1) RC_TRY(rc_par_max_int(failed, 2));
    if (failed[0]) {
      /* a cell's membrane failure is found on its rank only: the line names it */
      if (st != RC_OK && nr > 1) st = rc_error(st, "rank %d: %s", r, rc_last_error());
      return rc_par_agree(st); /* the lowest failing rank's line */
    }
    if (failed[1]) {
      /* a rank sees only its cells' pairs: every rank takes them all again
       * for the one-rank message (the run stops here) */
      if (nr > 1) {
        RC_TRY(lbm_cells_refresh(c, t)); /* every copy exact for it */
        RC_TRY(mem_pairs_set_partners(c->pairs, c->ncell, NULL));
        int *all = malloc(sizeof(int) * (size_t)c->ncell);
        if (!all) return rc_error(RC_ENOMEM, "out of memory (after a repulsion failure on a rank)");
        for (int k = 0; k < c->ncell; k++) all[k] = k;
        sr = repulsion(c, c->ncell, all, t);
        free(all);
      }
      return sr != RC_OK ? sr : rc_error(RC_EINTERNAL, "the repulsion failed on a rank but not on "
                                         "all cells (a bug: please report it with the scene)");
    }
    RC_TRY(share_forces(c, lb));
    PHASE(LBM_CELLS_EXCHANGE);
    /* each cell's interaction stresslet is summed by its rank alone */
    for (int q = 0; (c->pairs || c->use_wall) && q < c->nowned; q++)
      RC_TRY(mem_stress_add_tensors(c->acc + c->owned[q], MEM_MECH_INT, 1,
                                    c->s_int + 9 * (size_t)c->owned[q]));
    c->nacc++;
  }
  if (c->glue)
    RC_TRY(lbm_glue_step(c->glue, t, c->x, c->f, c->steps % c->force_every == 0, c->nowned,
                         c->owned));
  PHASE(LBM_CELLS_PAIRS);
  /* the field holds only the previous step's stencils: zero just those */
  RC_TRY(c->spread_before ? lbm_ibm_clear_plan(lb, c->plan) : lbm_ibm_clear(lb));
  c->spread_before = 1;
  st = lbm_ibm_plan_update(c->plan, lb, c->x, c->nnode);
  /* a node past a wall is seen by the ranks that keep its cell: the
   * lowest such node over the ranks is named, and every rank stops */
  long pbad = st == RC_OK ? c->nnode : lbm_ibm_plan_first_bad(c->plan);
  if (st != RC_OK && pbad >= 0) {
    const int k = (int)(pbad / c->nper);
    st = rc_error(st, "unstable: %s: cell %d, node %ld, step %ld; raise [cells] kappa_wall, "
                  "or lower [walls] shear_rate", rc_last_error(), k, pbad - c->off[k], t);
  }
  RC_TRY(agree_first(st, pbad, c->nnode));
  RC_TRY(lbm_ibm_spread_plan(lb, c->plan, c->f));
  long away;
  lbm_ibm_plan_skipped(c->plan, &away);
  c->work_spread += c->nnode - away;
  c->work_steps++;
  PHASE(LBM_CELLS_SPREAD);
  st = lbm_step(lb, 1);
  PHASE(LBM_CELLS_FLUID);
  if (st == RC_EUNSTABLE) {
    char held[96] = ""; /* held forces are one more cause */
    if (c->force_every > 1)
      snprintf(held, sizeof held, "lower [cells] force_every (now %ld), or ", c->force_every);
    /* a wider stencil lowers a node's mobility per step: the dense box at
     * r = 9 whose node oscillated with 2 points ran with 3 (docs/dense.md) */
    const char *wider = c->stencil == LBM_STENCIL_2 ? ", or a wider [ibm] stencil (3)" : "";
    return rc_error(st, "%s (with cells, also %sa membrane too stiff for the explicit coupling: "
                    "%slower [membrane] kappa_s / kappa_alpha or raise capillary_number%s)",
                    rc_last_error(), c->force_every > 1 ? "forces held too long or " : "", held,
                    wider);
  }
  RC_TRY(st);
  RC_TRY(lbm_ibm_interpolate_plan(lb, c->plan, c->u));
  /* each velocity from the rank that interpolated it to those that keep its cell */
  if (nr > 1)
    RC_TRY(lbm_ibm_route_velocities(c->uroute, lb, c->stencil, c->ncell, c->off, c->near, c->x,
                                    c->u));
  PHASE(LBM_CELLS_INTERPOLATE);
  /* the guard names the lowest node that trips it, whatever the threads;
   * a rank moves only the cells it keeps exact */
  long bad = c->nnode;
  double vmax = 0;
  const unsigned char *keep = nr > 1 ? c->near_me : NULL;
#pragma omp parallel for schedule(static) reduction(min : bad) reduction(max : vmax) \
    if (c->nnode >= 16384)
  for (int k = 0; k < c->ncell; k++) {
    if (keep && !keep[k]) continue;
    for (long i = c->off[k]; i < c->off[k + 1]; i++) {
      double *u = c->u + 3 * i, *x = c->x + 3 * i;
      const double v = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      if (!(v <= 0.5)) {
        if (i < bad) bad = i;
        continue;
      }
      if (v > vmax) vmax = v;
      x[0] += u[0];
      x[1] += u[1];
      x[2] += u[2];
    }
  }
  long gbad = bad;
  if (nr > 1) { /* the step's largest speed and lowest bad node over the ranks */
    double v[2] = {vmax, -(double)bad};
    RC_TRY(rc_par_max_double(v, 2));
    vmax = v[0];
    gbad = (long)-v[1];
  }
  if (vmax > c->max_speed) c->max_speed = vmax;
  if (gbad < c->nnode) {
    rc_status e = RC_OK;
    if (bad == gbad) {
      const double *u = c->u + 3 * bad;
      const int k = (int)(bad / c->nper);
      e = rc_error(RC_EUNSTABLE,
                   "unstable: node jump check tripped at step %ld: cell %d, node %ld moved "
                   "%.3g l.u. in one step (limit 0.5); lower [walls] velocity/shear_rate or "
                   "the membrane moduli ([membrane] kappa_s, kappa_alpha)",
                   t, k, bad - c->off[k], sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
    }
    return rc_par_agree(e);
  }
  if (nr > 1) { /* the far copies are refreshed before any could have moved near_skin */
    c->fresh = 0;
    c->disp += vmax;
    c->mpi_steps++;
    if (c->disp >= c->near_skin) RC_TRY(refresh_partial(c, lb, t + 1));
  }
  c->steps++;
  if (c->steps % c->check_every == 0) {
    /* each rank its cells; the lowest failing cell over the ranks, worded
     * by its owner, whose copy is exact */
    long first = c->ncell;
#pragma omp parallel for schedule(static) reduction(min : first) if (c->nnode >= 16384)
    for (int q = 0; q < c->nowned; q++) {
      const int k = c->owned[q];
      if (mem_mesh_check_state(c->mesh, c->x + 3 * c->off[k], 0, k) != RC_OK && k < first) first = k;
    }
    st = RC_OK;
    if (first < c->ncell) {
      st = mem_mesh_check_state(c->mesh, c->x + 3 * c->off[first], 0, (int)first);
      st = rc_error(st,
                    "unstable: triangle check tripped at step %ld, %s; lower "
                    "[walls] shear_rate or raise the moduli / lower [membrane] "
                    "capillary_number",
                    t + 1, rc_last_error());
    }
    RC_TRY(agree_first(st, first, c->ncell));
  }
  PHASE(LBM_CELLS_MOVE);
#undef PHASE
  return RC_OK;
}

void lbm_cells_timings(const lbm_cells_t *c, double t[LBM_CELLS_NPHASES]) {
  for (int i = 0; i < LBM_CELLS_NPHASES; i++) t[i] = c->timing[i];
}

void lbm_cells_cpu_timings(const lbm_cells_t *c, double t[LBM_CELLS_NPHASES]) {
  for (int i = 0; i < LBM_CELLS_NPHASES; i++) t[i] = c->cpu[i];
}

void lbm_cells_rank_work(const lbm_cells_t *c, double *forces, double *spread) {
  *forces = c->ncell > 0 ? (double)c->nowned / c->ncell : 0;
  *spread = c->work_steps > 0 ? (double)c->work_spread / ((double)c->work_steps * c->nnode) : 0;
}

rc_status lbm_cells_velocity_traffic(const lbm_cells_t *c, double *sent, double *merge,
                                     double *refresh_every) {
  rc_fixsum_t v;
  rc_fixsum_zero(&v);
  const double steps = (double)c->mpi_steps;
  if (steps > 0) rc_fixsum_add(&v, (double)lbm_ibm_route_sent(c->uroute) / steps);
  RC_TRY(rc_par_sum_fix(&v, 1));
  *sent = rc_fixsum_value(&v);
  /* an allreduce of the whole array: each rank sends and receives it once */
  *merge = rc_par_size() > 1 ? 3.0 * c->nnode * rc_par_size() : 0;
  *refresh_every = c->refreshes > 0 ? steps / (double)c->refreshes : 0;
  return RC_OK;
}

long lbm_cells_refreshes(const lbm_cells_t *c) { return c->refreshes; }
double lbm_cells_kept_share(const lbm_cells_t *c) {
  return c->near_updates > 0 ? c->kept_sum / (double)c->near_updates : 1;
}

rc_status lbm_cells_force_traffic(const lbm_cells_t *c, double *sent, double *gather) {
  rc_fixsum_t v[2];
  rc_fixsum_zero(&v[0]);
  rc_fixsum_zero(&v[1]);
  if (c->routed > 0) {
    rc_fixsum_add(&v[0], (double)lbm_ibm_route_sent(c->route) / c->routed);
    rc_fixsum_add(&v[1], (double)c->routed_gather / c->routed);
  }
  RC_TRY(rc_par_sum_fix(v, 2));
  *sent = rc_fixsum_value(&v[0]);
  *gather = rc_fixsum_value(&v[1]);
  return RC_OK;
}

const char *lbm_cells_phase_name(int phase) {
  static const char *names[LBM_CELLS_NPHASES] = {"membrane", "pairs", "spread", "fluid",
                                                 "interpolate", "move", "exchange"};
  return phase >= 0 && phase < LBM_CELLS_NPHASES ? names[phase] : "?";
}

int lbm_cells_count(const lbm_cells_t *c) { return c->ncell; }
double *lbm_cells_stress_sums(lbm_cells_t *c, long *n) {
  *n = (long)c->ncell * (long)(sizeof(mem_stress_t) / sizeof(double));
  return &c->acc[0].s[0][0];
}
void lbm_cells_set_glue(lbm_cells_t *c, lbm_glue_t *g) { c->glue = g; }
const double *lbm_cells_positions(const lbm_cells_t *c) { return c->x; }
const int *lbm_cells_offsets(const lbm_cells_t *c) { return c->off; }

rc_status lbm_cells_stresslet(const lbm_cells_t *c, const int *skip, double S[9]) {
  const double norm = c->nacc > 0 ? 1.0 / (double)c->nacc : 0;
  for (int a = 0; a < 9; a++) {
    double sum = 0;
    for (int k = 0; k < c->ncell; k++)
      if (!skip || !skip[k])
        for (int m = 0; m < MEM_NMECH; m++) sum += c->acc[k].s[m][a];
    S[a] = sum * norm;
  }
  return RC_OK;
}
int lbm_cells_nodes(const lbm_cells_t *c) { return c->nnode; }
double lbm_cells_volume_fraction(const lbm_cells_t *c) { return c->phi; }

rc_status lbm_cells_sample(lbm_cells_t *c, double *row) {
  int j = 0;
  const double norm = c->nacc > 0 ? 1.0 / ((double)c->nacc * c->box_volume) : 0;
  for (int m = 0; m < MEM_NMECH; m++)
    for (int a = 0; a < 9; a++) {
      double sum = 0;
      for (int k = 0; k < c->ncell; k++) sum += c->acc[k].s[m][a];
      row[j++] = sum * norm;
    }
  double dsum = 0, dxz = 0, isum = 0, vsum = 0;
  double *per = row + j + SCALAR_COLUMNS;
  for (int k = 0; k < c->ncell; k++) {
    mem_shape_t sh;
    rc_status st = mem_shape_compute(c->nper, c->x + 3 * c->off[k], c->nface,
                                     mem_mesh_triangles(c->mesh), c->box, c->periodic, &sh);
    if (st != RC_OK) {
      /* a cell that turned inside out is a breakdown of the run, not input */
      return rc_error(RC_EUNSTABLE,
                      "unstable: shape check tripped after %ld coupled steps, cell %d: %s; "
                      "raise the membrane moduli ([membrane] kappa_s, kappa_alpha, kappa_v) "
                      "or lower [membrane] capillary_number",
                      c->steps, k, rc_last_error());
    }
    double psi;
    RC_TRY(mem_shape_node_angle(c->x + 3 * (c->off[k] + c->marked), sh.centroid, c->box,
                                c->periodic, &psi));
    RC_TRY(mem_phase_update(&c->phase[k], psi));
    dsum += sh.taylor;
    dxz += sh.taylor_xz;
    isum += sh.incl_xz;
    vsum += sh.volume / c->cell_volume;
    if (k < c->ncell_cols) {
      per[3 * k] = sh.taylor;
      per[3 * k + 1] = sh.incl_xz;
      per[3 * k + 2] = c->phase[k].phase;
    }
  }
  row[j++] = dsum / c->ncell;
  row[j++] = dxz / c->ncell;
  row[j++] = isum / c->ncell;
  row[j++] = c->max_speed;
  row[j++] = vsum / c->ncell;
  for (int k = 0; k < c->ncell; k++) mem_stress_zero(&c->acc[k]);
  c->nacc = 0;
  c->owners_due = 1;
  c->max_speed = 0;
  return RC_OK;
}

/* Block average of sum_c w_c column_c after row `first`. */
static void combo(const rc_series_t *ts, long first, int n, const char *const *names,
                  const double *w, double *mean, double *err) {
  const long len = ts->n - first;
  *mean = *err = NAN;
  if (len <= 0) return;
  double *v = calloc((size_t)len, sizeof(double));
  if (!v) return;
  for (int i = 0; i < n; i++) {
    const int col = rc_series_col(ts, names[i]);
    if (col < 0) continue;
    for (long r = 0; r < len; r++) v[r] += w[i] * rc_series_get(ts, first + r, col);
  }
  rc_block_average(v, len, 10, mean, err);
  free(v);
}

static void put(cJSON *o, const char *name, double mean, double err) {
  char buf[96];
  rc_json_number_or_null(o, name, mean);
  snprintf(buf, sizeof buf, "%s_err", name);
  rc_json_number_or_null(o, buf, err);
}

/* Names of component `comp` of every mechanism. */
static void all_mech(const char *comp, char names[MEM_NMECH][32], const char *ptr[MEM_NMECH]) {
  for (int m = 0; m < MEM_NMECH; m++) {
    snprintf(names[m], 32, "sp_%s_%s", mem_mech_name((mem_mech_t)m), comp);
    ptr[m] = names[m];
  }
}

const char *lbm_cells_motion(double node_rate, double body_rate) {
  if (!(fabs(node_rate) >= 0.01)) return "static";
  const double q = body_rate / node_rate;
  return q >= 0.75 ? "tumbling" : (q <= 0.25 ? "tank-treading" : "intermediate");
}

rc_status lbm_cells_summary(const lbm_cells_t *c, const rc_series_t *ts, long first,
                            double eta0, double shear_rate, double eta_rel_wall,
                            double eta_rel_wall_err, cJSON *root) {
  const double ref = eta0 * shear_rate;
  /* how the cells started: the packer's acceptance figures, or the file */
  if (c->placed.packed || c->placed.file[0]) {
    cJSON *pk = cJSON_AddObjectToObject(root, "placement");
    const mem_pack_report_t *r = &c->placed.pack;
    if (!pk) return rc_error(RC_ENOMEM, "out of memory");
    if (c->placed.file[0]) {
      char crc[16];
      snprintf(crc, sizeof crc, "%08lx", c->placed.file_crc32);
      cJSON_AddStringToObject(pk, "file", c->placed.file);
      cJSON_AddStringToObject(pk, "file_positions_crc32", crc);
      cJSON_AddStringToObject(pk, "file_commit", c->placed.file_commit);
      cJSON_AddStringToObject(pk, "file_command", c->placed.file_command);
      cJSON_AddNumberToObject(pk, "file_min_gap", c->placed.file_min_gap);
    }
    if (c->placed.packed) {
      cJSON_AddNumberToObject(pk, "phi_bare", r->phi_bare);
      cJSON_AddNumberToObject(pk, "intersections", (double)r->isect.intersections);
      cJSON_AddNumberToObject(pk, "min_gap", r->isect.min_gap);
      cJSON_AddNumberToObject(pk, "iterations", (double)r->iterations);
      cJSON_AddNumberToObject(pk, "wall_seconds", r->seconds);
    }
  }
  rc_json_number_or_null(root, "phi_eff", c->phi * c->placed.ibm_factor);
  char nb[3 * MEM_NMECH][32];
  const char *p[3 * MEM_NMECH];
  double w[3 * MEM_NMECH];
  double mean, err;
  /* shear stress sigma^P_xz and eta_rel from the stresslet (eq_stresslet, eq_visc) */
  all_mech("xz", nb, p);
  for (int m = 0; m < MEM_NMECH; m++) w[m] = 1;
  combo(ts, first, MEM_NMECH, p, w, &mean, &err);
  put(root, "particle_stress_xz", mean, err);
  put(root, "eta_rel_stresslet", ref != 0 ? 1 + mean / ref : NAN, ref != 0 ? err / fabs(ref) : NAN);
  put(root, "eta_in_stresslet", ref != 0 ? mean / ref / c->phi : NAN,
      ref != 0 ? err / fabs(ref) / c->phi : NAN);
  put(root, "eta_in_wall", (eta_rel_wall - 1) / c->phi, eta_rel_wall_err / c->phi);
  cJSON *mech = cJSON_AddObjectToObject(root, "particle_stress_xz_by_mechanism");
  for (int m = 0; m < MEM_NMECH; m++) {
    double wm = 1;
    combo(ts, first, 1, &p[m], &wm, &mean, &err);
    put(mech, mem_mech_name((mem_mech_t)m), mean, err);
  }
  /* Pi = -tr/3, N1 = xx - zz, N2 = zz - yy (eq_normstress) */
  all_mech("xx", nb, p);
  all_mech("yy", nb + MEM_NMECH, p + MEM_NMECH);
  all_mech("zz", nb + 2 * MEM_NMECH, p + 2 * MEM_NMECH);
  for (int m = 0; m < 3 * MEM_NMECH; m++) w[m] = -1.0 / 3;
  combo(ts, first, 3 * MEM_NMECH, p, w, &mean, &err);
  put(root, "particle_pressure", mean, err);
  for (int m = 0; m < MEM_NMECH; m++) {
    w[m] = 1;
    w[MEM_NMECH + m] = 0;
    w[2 * MEM_NMECH + m] = -1;
  }
  combo(ts, first, 3 * MEM_NMECH, p, w, &mean, &err);
  put(root, "N1", mean, err);
  for (int m = 0; m < MEM_NMECH; m++) {
    w[m] = 0;
    w[MEM_NMECH + m] = -1;
    w[2 * MEM_NMECH + m] = 1;
  }
  combo(ts, first, 3 * MEM_NMECH, p, w, &mean, &err);
  put(root, "N2", mean, err);
  const double one = 1;
  const char *dn = "taylor_mean", *dxn = "taylor_xz_mean", *in = "incl_xz_mean",
             *vn = "volume_rel_mean";
  combo(ts, first, 1, &dn, &one, &mean, &err);
  put(root, "taylor_D", mean, err);
  combo(ts, first, 1, &dxn, &one, &mean, &err);
  put(root, "taylor_D_xz", mean, err);
  combo(ts, first, 1, &in, &one, &mean, &err);
  put(root, "inclination_xz", mean, err);
  combo(ts, first, 1, &vn, &one, &mean, &err);
  put(root, "cell_volume_rel", mean, err);
  cJSON_AddNumberToObject(root, "cells", c->ncell);
  cJSON_AddNumberToObject(root, "nodes_per_cell", c->nper);
  cJSON_AddNumberToObject(root, "volume_fraction", c->phi);
  cJSON_AddNumberToObject(root, "cell_volume", c->cell_volume);
  cJSON_AddNumberToObject(root, "cell_area", mem_mesh_area0(c->mesh));
  cJSON_AddNumberToObject(root, "cell_radius", c->radius);
  rc_json_number_or_null(root, "capillary_number", c->ca);
  cJSON_AddNumberToObject(root, "kappa_s", c->k_target.kappa_s);
  cJSON_AddNumberToObject(root, "kappa_b", c->k_target.kappa_b);
  cJSON_AddNumberToObject(root, "moduli_ramp_steps", (double)c->ramp_steps);
  /* the echoed scene shows the moduli the run used, not the defaults that
   * capillary_number replaced */
  cJSON *mem = cJSON_GetObjectItem(cJSON_GetObjectItem(root, "scene"), "membrane");
  if (mem && cJSON_GetObjectItem(mem, "capillary_number")) {
    cJSON_ReplaceItemInObject(mem, "kappa_s", cJSON_CreateNumber(c->k_target.kappa_s));
    cJSON_ReplaceItemInObject(mem, "kappa_b", cJSON_CreateNumber(c->k_target.kappa_b));
  }
  cJSON_AddNumberToObject(root, "ibm_stencil", (int)c->stencil);
  cJSON_AddNumberToObject(root, "marked_node", c->marked);
  /* rotation of the marked node (node 0 of each cell) about y, in units of
   * the shear rate, over the averaged window */
  const int col = rc_series_col(ts, "phase_0"), cs = rc_series_col(ts, "step");
  if (col >= 0 && ts->n - first >= 2 && shear_rate != 0) {
    const double dphi = rc_series_get(ts, ts->n - 1, col) - rc_series_get(ts, first, col);
    const double dt = rc_series_get(ts, ts->n - 1, cs) - rc_series_get(ts, first, cs);
    const double node_rate = dphi / dt / fabs(shear_rate);
    cJSON_AddNumberToObject(root, "marked_node_rate_cell0", node_rate);
    /* rotation of the body: the x-z major axis, unwrapped modulo pi (a
     * sample interval must stay below a quarter turn); positive in the
     * sense of the flow's rotation, like the marked node */
    const int ci = rc_series_col(ts, "incl_xz_0");
    double turn = 0;
    for (long r = first + 1; r < ts->n; r++) {
      double d = rc_series_get(ts, r, ci) - rc_series_get(ts, r - 1, ci);
      d -= M_PI * floor(d / M_PI + 0.5);
      turn += d;
    }
    const double body_rate = -turn / dt / fabs(shear_rate);
    cJSON_AddNumberToObject(root, "body_rotation_rate_cell0", body_rate);
    cJSON_AddStringToObject(root, "motion_cell0", lbm_cells_motion(node_rate, body_rate));
  }
  cJSON *u = cJSON_GetObjectItem(root, "units");
  if (u) {
    cJSON_AddStringToObject(u, "particle_stress_xz",
                            "sigma^P_xz = -(1/V) sum f_a r_b over nodes and pairs, V = nx ny nz");
    cJSON_AddStringToObject(u, "eta_rel_stresslet", "1 + sigma^P_xz / (eta0 shear_rate)");
    cJSON_AddStringToObject(u, "eta_in_wall", "(eta_rel - 1) / volume_fraction");
    cJSON_AddStringToObject(u, "particle_pressure", "-tr(sigma^P)/3 (l.u.); N1 = xx - zz, N2 = zz - yy");
    cJSON_AddStringToObject(u, "taylor_D",
                            "(a - c)/(a + c), largest and smallest axes of the equivalent "
                            "inertia ellipsoid (the paper's); taylor_D_xz: (L - B)/(L + B) "
                            "in the shear plane x-z (small-deformation theory)");
    cJSON_AddStringToObject(u, "cell_volume_rel",
                            "enclosed volume / reference volume (cell_volume), mean over the "
                            "cells: the immersed boundary conserves it only approximately, "
                            "[membrane] kappa_v holds it");
    cJSON_AddStringToObject(u, "marked_node_rate_cell0",
                            "d(phase of the marked node about y)/dt / shear_rate; the marked "
                            "node is the one farthest from the vorticity axis at the start");
    cJSON_AddStringToObject(u, "body_rotation_rate_cell0",
                            "-d(inclination of the x-z major axis, unwrapped mod pi)/dt / shear_rate");
    cJSON_AddStringToObject(u, "motion_cell0",
                            "tumbling: body rate >= 0.75 marked-node rate; tank-treading: body "
                            "rate <= 0.25 of it; static: |marked-node rate| < 0.01; else "
                            "intermediate");
  }
  return RC_OK;
}

rc_status lbm_cells_topology(const lbm_cells_t *c, rc_h5_t *h) {
  const size_t td[2] = {(size_t)c->nface * (size_t)c->ncell, 3};
  return rc_h5_write_int(h, "/cells/triangles", 2, td, c->tri_all);
}

rc_status lbm_cells_snapshot(const lbm_cells_t *c, rc_h5_t *h, long step) {
  char path[128];
  /* each cell shifted by whole periods so that its node mean is in the box */
  double *y = malloc(sizeof(double) * 3 * (size_t)c->nnode);
  if (!y) return rc_error(RC_ENOMEM, "out of memory");
  for (int k = 0; k < c->ncell; k++) {
    double m[3] = {0, 0, 0};
    for (int i = c->off[k]; i < c->off[k + 1]; i++)
      for (int a = 0; a < 3; a++) m[a] += c->x[3 * i + a] / c->nper;
    for (int a = 0; a < 3; a++) {
      const double shift = c->periodic[a] ? -floor((m[a] + 0.5) / c->box[a]) * c->box[a] : 0;
      for (int i = c->off[k]; i < c->off[k + 1]; i++) y[3 * i + a] = c->x[3 * i + a] + shift;
    }
  }
  const size_t pd[2] = {(size_t)c->nnode, 3};
  snprintf(path, sizeof path, "/cells/%010ld/positions", step);
  rc_status st = rc_h5_write_double(h, path, 2, pd, y, 1);
  free(y);
  return st;
}

rc_status lbm_cells_xdmf(const lbm_cells_t *c, const char *path, const char *h5_name,
                         const long *steps, int n) {
  size_t cap = 1024 + (size_t)n * 1024, len = 0;
  char *x = malloc(cap);
  if (!x) return rc_error(RC_ENOMEM, "out of memory");
#define OUT(...) len += (size_t)snprintf(x + len, cap - len, __VA_ARGS__)
  OUT("<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      "<Grid Name=\"cells\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (int i = 0; i < n; i++) {
    OUT("<Grid Name=\"cells%ld\" GridType=\"Uniform\">\n<Time Value=\"%ld\"/>\n"
        "<Topology TopologyType=\"Triangle\" NumberOfElements=\"%d\">\n"
        "<DataItem Dimensions=\"%d 3\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
        "%s:/cells/triangles</DataItem>\n</Topology>\n<Geometry GeometryType=\"XYZ\">\n"
        "<DataItem Dimensions=\"%d 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        "%s:/cells/%010ld/positions</DataItem>\n</Geometry>\n</Grid>\n",
        steps[i], steps[i], c->nface * c->ncell, c->nface * c->ncell, h5_name, c->nnode,
        h5_name, steps[i]);
  }
  OUT("</Grid>\n</Domain>\n</Xdmf>\n");
#undef OUT
  rc_status st = rc_file_write_atomic(path, x);
  free(x);
  return st;
}

rc_status lbm_cells_state_write(const lbm_cells_t *c, rc_h5_t *h) {
  const size_t pd[2] = {(size_t)c->nnode, 3};
  RC_TRY(rc_h5_write_double(h, "/cells/positions", 2, pd, c->x, 0));
  double *ph = malloc(sizeof(double) * 3 * (size_t)c->ncell);
  if (!ph) return rc_error(RC_ENOMEM, "out of memory");
  for (int k = 0; k < c->ncell; k++) {
    ph[3 * k] = c->phase[k].phase;
    ph[3 * k + 1] = c->phase[k].last;
    ph[3 * k + 2] = (double)c->phase[k].nupdate;
  }
  const size_t qd[2] = {(size_t)c->ncell, 3};
  rc_status st = rc_h5_write_double(h, "/cells/phase", 2, qd, ph, 0);
  free(ph);
  if (st == RC_OK) st = rc_h5_attr_double(h, "/cells", "coupled_steps", (double)c->steps);
  if (st == RC_OK && c->glue) st = lbm_glue_state_write(c->glue, h);
  return st;
}

rc_status lbm_cells_state_read(lbm_cells_t *c, rc_h5_t *h) {
  size_t n = 0;
  RC_TRY(rc_h5_size(h, "/cells/positions", &n));
  if (n != 3 * (size_t)c->nnode)
    return rc_error(RC_EINPUT, "checkpoint has %zu cell nodes, the scene builds %d",
                    n / 3, c->nnode);
  RC_TRY(rc_h5_read_double(h, "/cells/positions", c->x, n));
  c->fresh = c->near_due = 1; /* every rank read every cell */
  double *ph = malloc(sizeof(double) * 3 * (size_t)c->ncell);
  if (!ph) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = rc_h5_read_double(h, "/cells/phase", ph, 3 * (size_t)c->ncell);
  for (int k = 0; st == RC_OK && k < c->ncell; k++) {
    c->phase[k].phase = ph[3 * k];
    c->phase[k].last = ph[3 * k + 1];
    c->phase[k].nupdate = (long)ph[3 * k + 2];
  }
  free(ph);
  double steps = 0;
  if (st == RC_OK) st = rc_h5_read_attr_double(h, "/cells", "coupled_steps", &steps);
  c->steps = (long)steps;
  if (st == RC_OK && c->glue) st = lbm_glue_state_read(c->glue, h);
  return st;
}
