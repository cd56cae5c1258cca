/* Glued wall layers (see lbm_glue.h). */
#include "lbm_glue.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lbm_cells.h"
#include "rc_fixsum.h"
#include "rc_par.h"

struct lbm_glue_s {
  lbm_glue_params_t p;
  int ncell, count[2];
  int *off;        /* node offsets of the cells (ncell + 1) */
  int *side;       /* per cell: LBM_GLUE_NONE/BOTTOM/TOP */
  double *ref;     /* C_k0 per cell (3) */
  double *F;       /* current spring force per cell (3) */
  double *merge;   /* 4 per glued cell, in cell order: F and the lag (the MPI merge) */
  unsigned char *mine; /* per cell: this rank owns it (set each step from own) */
  double box[3];
  long t0;
  double sum[2][3]; /* glue force into the fluid per wall, since the last sample */
  long nsum;
  double lag_sample, lag_run; /* largest lag since the last sample, over the run */
  double plane_xz;  /* sum over force steps of the slab's particle shear force (below) */
  long nplane;
};

rc_status lbm_glue_params_from_scene(const rc_scene_t *s, const lbm_params_t *lp,
                                     int has_cells, lbm_glue_params_t *gp, int *on) {
  memset(gp, 0, sizeof *gp);
  *on = 0;
  if (!lp->walls) return RC_OK; /* [walls] absent: its keys cannot be given */
  const int given = rc_scene_has(s, "walls", "glued_layer");
  if (!given) {
    if (rc_scene_has(s, "walls", "glue_stiffness"))
      return rc_scene_key_error(s, "walls", "glue_stiffness",
                                "only used with [walls] glued_layer; remove it or give glued_layer");
    return RC_OK;
  }
  RC_TRY(rc_scene_get_real(s, "walls", "glued_layer", &gp->layer));
  gp->stiffness = LBM_GLUE_STIFFNESS_DEFAULT;
  if (rc_scene_has(s, "walls", "glue_stiffness"))
    RC_TRY(rc_scene_get_real(s, "walls", "glue_stiffness", &gp->stiffness));
  if (gp->layer == 0) return RC_OK;
  if (gp->layer > 0.5 * lp->nz)
    return rc_scene_key_error(s, "walls", "glued_layer",
                              "is more than half the gap (nz = %d); allowed: 0 .. %g l.u.", lp->nz,
                              0.5 * lp->nz);
  if (!has_cells)
    return rc_scene_key_error(s, "walls", "glued_layer", "glues cells: the scene needs [cells]");
  gp->u[0] = -lp->wall_velocity;
  gp->u[1] = lp->wall_velocity;
  *on = 1;
  return RC_OK;
}

void lbm_glue_free(lbm_glue_t *g) {
  if (!g) return;
  free(g->off);
  free(g->side);
  free(g->ref);
  free(g->F);
  free(g->merge);
  free(g->mine);
  free(g);
}

static void centroid(const lbm_glue_t *g, int k, const double *x, double c[3]) {
  c[0] = c[1] = c[2] = 0;
  const int n = g->off[k + 1] - g->off[k];
  for (int i = g->off[k]; i < g->off[k + 1]; i++)
    for (int a = 0; a < 3; a++) c[a] += x[3 * i + a];
  for (int a = 0; a < 3; a++) c[a] /= n;
}

rc_status lbm_glue_create(const lbm_glue_params_t *gp, const lbm_params_t *lp,
                          const lbm_cells_t *cells, long t0, lbm_glue_t **out) {
  *out = NULL;
  if (!(gp->stiffness > 0) || !(gp->layer > 0))
    return rc_error(RC_EINPUT, "glue: stiffness %g and layer %g must be positive", gp->stiffness,
                    gp->layer);
  lbm_glue_t *g = calloc(1, sizeof *g);
  if (!g) return rc_error(RC_ENOMEM, "out of memory");
  g->p = *gp;
  g->ncell = lbm_cells_count(cells);
  g->t0 = t0;
  g->box[0] = lp->nx;
  g->box[1] = lp->ny;
  g->box[2] = lp->nz;
  g->off = malloc(sizeof(int) * (size_t)(g->ncell + 1));
  g->side = calloc((size_t)g->ncell, sizeof(int));
  g->ref = calloc(3 * (size_t)g->ncell, sizeof(double));
  g->F = calloc(3 * (size_t)g->ncell, sizeof(double));
  g->merge = calloc(4 * (size_t)g->ncell + 1, sizeof(double));
  g->mine = calloc((size_t)g->ncell + 1, 1);
  if (!g->off || !g->side || !g->ref || !g->F || !g->merge || !g->mine) {
    lbm_glue_free(g);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  memcpy(g->off, lbm_cells_offsets(cells), sizeof(int) * (size_t)(g->ncell + 1));
  const double *x = lbm_cells_positions(cells);
  const double zb = -0.5, zt = lp->nz - 0.5;
  for (int k = 0; k < g->ncell; k++) {
    double lo = INFINITY, hi = -INFINITY;
    for (int i = g->off[k]; i < g->off[k + 1]; i++) {
      lo = fmin(lo, x[3 * i + 2]);
      hi = fmax(hi, x[3 * i + 2]);
    }
    const int bot = lo - zb <= gp->layer, top = zt - hi <= gp->layer;
    if (bot && top) {
      lbm_glue_free(g);
      return rc_error(RC_EINPUT,
                      "[walls] glued_layer = %g: cell %d (z %.3g .. %.3g) is within it of both "
                      "walls; lower glued_layer",
                      gp->layer, k, lo, hi);
    }
    g->side[k] = bot ? LBM_GLUE_BOTTOM : (top ? LBM_GLUE_TOP : LBM_GLUE_NONE);
    if (g->side[k] != LBM_GLUE_NONE) g->count[g->side[k] - 1]++;
    centroid(g, k, x, g->ref + 3 * k);
  }
  if (g->count[0] + g->count[1] == 0) {
    double best = INFINITY;
    for (int i = 0; i < g->off[g->ncell]; i++)
      best = fmin(best, fmin(x[3 * i + 2] - zb, zt - x[3 * i + 2]));
    lbm_glue_free(g);
    return rc_error(RC_EINPUT,
                    "[walls] glued_layer = %g glues no cell: the nearest node is %.3g l.u. from a "
                    "wall; raise glued_layer or place cells near the walls",
                    gp->layer, best);
  }
  *out = g;
  return RC_OK;
}

rc_status lbm_glue_from_scene(const rc_scene_t *s, const lbm_params_t *lp,
                              const lbm_cells_t *cells, lbm_glue_t **out) {
  *out = NULL;
  lbm_glue_params_t gp;
  int on;
  RC_TRY(lbm_glue_params_from_scene(s, lp, cells != NULL, &gp, &on));
  return on ? lbm_glue_create(&gp, lp, cells, 0, out) : RC_OK;
}

void lbm_glue_print(const lbm_glue_t *g) {
  if (!g) return;
  char buf[32];
  snprintf(buf, sizeof buf, "%d, %d", g->count[0], g->count[1]);
  printf("  %-28s %12s  %s\n", "cells glued (bottom, top)", buf, "");
  printf("  %-28s %12.6g  %s\n", "glued layer", g->p.layer, "l.u. from each wall plane");
  printf("  %-28s %12.6g  %s\n", "glue stiffness K_g", g->p.stiffness, "l.u.");
  fflush(stdout);
}

/* The slab between the glued layers: from the highest node of the
 * bottom glued cells to the lowest of the top ones (the walls' planes on
 * a side with none glued), over the cells own[0 .. nown) (all if own is
 * NULL). */
static void slab(const lbm_glue_t *g, const double *x, int nown, const int *own, double *zlo,
                 double *zhi) {
  *zlo = g->count[0] ? -INFINITY : -0.5;
  *zhi = g->count[1] ? INFINITY : g->box[2] - 0.5;
  const int n = own ? nown : g->ncell;
  for (int q = 0; q < n; q++) {
    const int k = own ? own[q] : q;
    for (int i = g->off[k]; i < g->off[k + 1]; i++) {
      if (g->side[k] == LBM_GLUE_BOTTOM) *zlo = fmax(*zlo, x[3 * i + 2]);
      if (g->side[k] == LBM_GLUE_TOP) *zhi = fmin(*zhi, x[3 * i + 2]);
    }
  }
}

/* The slab from each rank's own cells (a rank's copies of the others may
 * be stale under MPI): the extremes over the ranks, exact in any order. */
static rc_status slab_owned(const lbm_glue_t *g, const double *x, int nown, const int *own,
                            double *zlo, double *zhi) {
  slab(g, x, nown, own, zlo, zhi);
  if (rc_par_size() == 1) return RC_OK;
  double v[2] = {*zlo, -*zhi};
  RC_TRY(rc_par_max_double(v, 2));
  *zlo = v[0];
  *zhi = -v[1];
  return RC_OK;
}

/* The particle shear stress of the slab by the momentum balance across
 * planes: the stress the cells carry across the plane z is -sum f_x over
 * the nodes above it, per area; its mean over the slab [z0, z0 + H] is
 * -sum_i f_i,x clamp(z_i - z0, 0, H) / (A H), over every node of every
 * cell (glued ones too: they lie outside the slab, weight 0 or H) with
 * the forces before the glue's.  For a cell inside the slab this is its
 * stresslet S_xz (its forces sum to zero); unlike counting the free
 * cells' stresslets whole, it is exact for cells that straddle the slab's
 * edges.  Returns the slab's mean times A H, like a stresslet (divided,
 * as S_bulk is, by the slab volume of the time-mean bounds). */
static rc_status slab_shear_force(const lbm_glue_t *g, const double *x, const double *f,
                                  int nown, const int *own, double *out) {
  double zlo, zhi;
  RC_TRY(slab_owned(g, x, nown, own, &zlo, &zhi));
  const double H = zhi - zlo;
  /* each cell's sum in node order, by the rank that holds its forces,
   * and the cells' sums exactly: the same bits for every rank count */
  rc_fixsum_t sum;
  rc_fixsum_zero(&sum);
  for (int q = 0; H > 0 && q < nown; q++) {
    const int k = own[q];
    double part = 0;
    for (int i = g->off[k]; i < g->off[k + 1]; i++)
      part -= f[3 * i] * fmin(fmax(x[3 * i + 2] - zlo, 0), H);
    rc_fixsum_add(&sum, part);
  }
  RC_TRY(rc_par_sum_fix(&sum, 1));
  *out = rc_fixsum_value(&sum);
  return RC_OK;
}

rc_status lbm_glue_step(lbm_glue_t *g, long t, const double *x, double *f, int compute,
                        int nown, const int *own) {
  if (compute) {
    double plane;
    RC_TRY(slab_shear_force(g, x, f, nown, own, &plane));
    g->plane_xz += plane;
    g->nplane++;
    const double dt = (double)(t - g->t0);
    /* each glued cell's spring by its owner, from its exact positions
     * (under MPI a rank's copies of the cells far from it may be stale),
     * merged bit for bit: every rank then adds the same forces and sums */
    const int nr = rc_par_size();
    if (nr > 1) {
      memset(g->mine, 0, (size_t)g->ncell);
      for (int q = 0; q < nown; q++) g->mine[own[q]] = 1;
    }
    long nm = 0;
    for (int k = 0; k < g->ncell; k++) {
      if (g->side[k] == LBM_GLUE_NONE) continue;
      double *m = g->merge + 4 * nm++;
      if (nr > 1 && !g->mine[k]) {
        m[0] = m[1] = m[2] = m[3] = 0.0;
        continue;
      }
      double c[3], d[3];
      centroid(g, k, x, c);
      const double *r = g->ref + 3 * k;
      d[0] = c[0] - (r[0] + g->p.u[g->side[k] - 1] * dt);
      d[1] = c[1] - r[1];
      d[2] = c[2] - r[2];
      for (int a = 0; a < 2; a++) d[a] -= g->box[a] * floor(d[a] / g->box[a] + 0.5);
      for (int a = 0; a < 3; a++) m[a] = -g->p.stiffness * d[a];
      m[3] = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    if (nr > 1) RC_TRY(rc_par_merge_owned(g->merge, 4 * nm));
    int worst = -1;
    double lagmax = 0;
    nm = 0;
    for (int k = 0; k < g->ncell; k++) {
      if (g->side[k] == LBM_GLUE_NONE) continue;
      const double *m = g->merge + 4 * nm++, lag = m[3];
      double *F = g->F + 3 * k;
      if (!(lag <= lagmax)) {
        lagmax = lag;
        worst = k;
      }
      const int n = g->off[k + 1] - g->off[k];
      for (int a = 0; a < 3; a++) F[a] = m[a];
      for (int i = g->off[k]; i < g->off[k + 1]; i++)
        for (int a = 0; a < 3; a++) f[3 * i + a] += F[a] / n;
    }
    if (worst >= 0 && !(lagmax <= LBM_GLUE_LAG_MAX))
      return rc_error(RC_EUNSTABLE,
                      "unstable: glue lag check tripped at step %ld: cell %d (glued to the %s "
                      "wall) lags its target by %.4g l.u. (limit %g); raise [walls] "
                      "glue_stiffness or lower the shear rate",
                      t, worst, g->side[worst] == LBM_GLUE_BOTTOM ? "bottom" : "top", lagmax,
                      LBM_GLUE_LAG_MAX);
    g->lag_sample = fmax(g->lag_sample, lagmax);
    g->lag_run = fmax(g->lag_run, lagmax);
  }
  for (int k = 0; k < g->ncell; k++)
    if (g->side[k] != LBM_GLUE_NONE)
      for (int a = 0; a < 3; a++) g->sum[g->side[k] - 1][a] += g->F[3 * k + a];
  g->nsum++;
  return RC_OK;
}

int lbm_glue_side(const lbm_glue_t *g, int cell) { return g->side[cell]; }
void lbm_glue_counts(const lbm_glue_t *g, int *bottom, int *top) {
  *bottom = g->count[0];
  *top = g->count[1];
}
const lbm_glue_params_t *lbm_glue_params(const lbm_glue_t *g) { return &g->p; }
void lbm_glue_cell_force(const lbm_glue_t *g, int k, double F[3]) {
  for (int a = 0; a < 3; a++) F[a] = g->F[3 * k + a];
}
void lbm_glue_force_sums(const lbm_glue_t *g, double bottom[3], double top[3], long *steps) {
  for (int a = 0; a < 3; a++) {
    bottom[a] = g->sum[0][a];
    top[a] = g->sum[1][a];
  }
  *steps = g->nsum;
}
double lbm_glue_lag_max(const lbm_glue_t *g) { return g->lag_run; }

static const char *columns[] = {"glue_xz_bottom", "glue_xz_top", "glue_zlo", "glue_zhi",
                                "glue_lag_max",   "S_bulk_xx",   "S_bulk_yy", "S_bulk_zz",
                                "S_bulk_xz",      "P_bulk_xz"};
int lbm_glue_ncolumns(void) { return (int)(sizeof columns / sizeof columns[0]); }
const char *lbm_glue_column(int i) { return columns[i]; }

rc_status lbm_glue_sample(lbm_glue_t *g, const lbm_cells_t *cells, double area, double *row) {
  const double n = g->nsum > 0 ? (double)g->nsum : 1;
  /* sign of sigma_xz_bottom/top: the force on the fluid is -sigma A at the
   * bottom, +sigma A at the top */
  row[0] = -g->sum[0][0] / (n * area);
  row[1] = g->sum[1][0] / (n * area);
  double zlo, zhi;
  slab(g, lbm_cells_positions(cells), 0, NULL, &zlo, &zhi);
  row[2] = zlo;
  row[3] = zhi;
  row[4] = g->lag_sample;
  double S[9];
  RC_TRY(lbm_cells_stresslet(cells, g->side, S));
  row[5] = S[0];
  row[6] = S[4];
  row[7] = S[8];
  row[8] = S[2];
  row[9] = g->nplane > 0 ? g->plane_xz / g->nplane : 0;
  g->plane_xz = 0;
  g->nplane = 0;
  memset(g->sum, 0, sizeof g->sum);
  g->nsum = 0;
  g->lag_sample = 0;
  return RC_OK;
}

rc_status lbm_glue_state_write(const lbm_glue_t *g, rc_h5_t *h) {
  const size_t d1 = (size_t)g->ncell, d2[2] = {(size_t)g->ncell, 3};
  double *side = malloc(sizeof(double) * d1);
  if (!side) return rc_error(RC_ENOMEM, "out of memory");
  for (int k = 0; k < g->ncell; k++) side[k] = g->side[k];
  rc_status st = rc_h5_write_double(h, "/cells/glue_side", 1, &d1, side, 0);
  free(side);
  if (st == RC_OK) st = rc_h5_write_double(h, "/cells/glue_reference", 2, d2, g->ref, 0);
  if (st == RC_OK) st = rc_h5_attr_double(h, "/cells", "glue_lag_max", g->lag_run);
  if (st == RC_OK) st = rc_h5_attr_double(h, "/cells", "glue_t0", (double)g->t0);
  return st;
}

rc_status lbm_glue_state_read(lbm_glue_t *g, rc_h5_t *h) {
  size_t n = 0;
  if (rc_h5_size(h, "/cells/glue_side", &n) != RC_OK || n != (size_t)g->ncell)
    return rc_error(RC_EINPUT, "the checkpoint has no glue state for %d cells; a restart needs "
                    "the same [walls] glued_layer", g->ncell);
  double *side = malloc(sizeof(double) * n);
  if (!side) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = rc_h5_read_double(h, "/cells/glue_side", side, n);
  g->count[0] = g->count[1] = 0;
  for (size_t k = 0; st == RC_OK && k < n; k++) {
    g->side[k] = (int)side[k];
    if (g->side[k] != LBM_GLUE_NONE) g->count[g->side[k] - 1]++;
  }
  free(side);
  if (st == RC_OK) st = rc_h5_read_double(h, "/cells/glue_reference", g->ref, 3 * n);
  double t0 = 0;
  if (st == RC_OK) st = rc_h5_read_attr_double(h, "/cells", "glue_lag_max", &g->lag_run);
  if (st == RC_OK) st = rc_h5_read_attr_double(h, "/cells", "glue_t0", &t0);
  g->t0 = (long)t0;
  memset(g->F, 0, sizeof(double) * 3 * n);
  return st;
}
