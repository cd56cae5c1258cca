/* Pair repulsion between capsules from a neighbour list (paper
 * eq_mem_force_int, eq_partStresslet_int).  See mem_pairs.h for the
 * formulas and conventions.
 *
 * The list (Verlet list) holds, for every node, the nodes of OTHER capsules
 * within cutoff + skin.  It is kept while no node has moved more than skin/2
 * since it was built, so no pair can come within the cutoff unseen; at wall
 * speeds of 0.01 l.u. per step that is tens of steps.  A build, O(N + grid
 * cells):
 *   1. bin every candidate node into a grid of cells of width >= cutoff +
 *      skin (counting sort; coordinates wrapped into the box in periodic
 *      directions, clamped to the edge layer in bounded ones);
 *   2. for every grid cell c, visit the deduplicated set of its <= 27
 *      neighbours c' >= c (every unordered pair of grid cells once, even
 *      with only two cells in a periodic direction), skipping runs of
 *      nodes of one capsule at once;
 *   3. store both directions of each pair found, each node's row sorted.
 * A call then sums, for each node, its row in order: the pairs within the
 * cutoff give the force on that node only.  Every pair is evaluated twice
 * (once per side) but nothing is written by two threads, the sum of a node
 * has one order whatever the thread count, the grid or the age of the
 * list, so forces and stresslets are the same bits for any of them; the
 * OpenMP loop runs over capsules.  Before the list, the linked-cell loop
 * ran every step: 93 ms of a 151 ms step of 286 cells at phi_eff 0.9
 * (docs/dense.md).  The buffers live in the handle and only grow. */
#include "mem_pairs.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Grids larger than this are refused: the box is then far too large for the
 * cutoff (or the cutoff far too small), which is an input mistake. */
#define MEM_PAIRS_MAX_GRID ((size_t)1 << 28)

struct mem_pairs_s {
  mem_pairs_params_t par;
  int ng[3];                /* grid cells per direction */
  double w[3];              /* grid cell widths, >= cutoff */
  size_t ncg;               /* ng[0] * ng[1] * ng[2] */
  int *start;               /* ncg + 1: first sorted node of each grid cell */
  int *cursor;              /* ncg: scatter cursor */
  size_t cap;               /* capacity of the node buffers */
  int *gcell;               /* grid cell of each (local) node */
  int *sidx;                /* sorted -> global node index */
  int *scap;                /* sorted -> capsule index */
  int *srun;                /* sorted -> one past the end of its run of nodes of
                               the same capsule within its grid cell */
  double *sx, *sy, *sz;     /* sorted, wrapped positions relative to origin */
  double *wbuf;             /* 3 * cap: wrapped positions in input order */
  mem_pairs_stats_t *tstat; /* 2 per thread: pairs and guard (OpenMP path) */
  unsigned char *cand;      /* cap: node may have a partner (prefilter) */
  double *cbox;             /* 6 per capsule: bounding-box centre, half extent */
  int cbox_cap;
  int tstat_cap;            /* threads tstat has room for */
  /* The neighbour list (Verlet list): valid while no node has moved more
   * than half the skin since it was built from the positions xb. */
  double skin;              /* the skin used (params', clamped to the box) */
  int listed;               /* a list exists for the cells in boff */
  int base;                 /* off[0] of the listed cells */
  int *boff;                /* ncell + 1 of the listed cells */
  int lncell, boff_cap;
  int lall;                 /* the list's rows are complete for every cell, */
  unsigned char *lsel;      /* else for the cells k with lsel[k] (sel_cap) */
  unsigned char *want;      /* sel_cap: the cells of the current call */
  int *selbuf;              /* sel_cap: a range's cells, as a selection */
  int sel_cap;
  unsigned char *gown;      /* ncg, during a build for some cells: the grid cell holds one of their nodes */
  double *xb;               /* 3 * cap: positions at the build */
  int *row;                 /* cap + 1: first neighbour of each local node */
  int *ccap;                /* cap: capsule of each local node */
  int *col;                 /* neighbours (local node indices), rows sorted */
  size_t colcap;
  int *act;                 /* cap: the local nodes with a non-empty row */
  int *act_off;             /* ncell + 1: each capsule's range of act */
  int *bp;                  /* 2 per candidate pair found by the build */
  size_t nbp, bpcap;
  long nbuild;              /* builds so far (for tests and timings) */
  unsigned char *partner;   /* partner_n cells: may be a partner (NULL: every cell) */
  int partner_n;
};

mem_pairs_params_t mem_pairs_params_default(void) {
  mem_pairs_params_t p;
  for (int d = 0; d < 3; d++) {
    p.box[d] = 0.0;
    p.origin[d] = 0.0;
  }
  p.periodic[0] = 1;
  p.periodic[1] = 1;
  p.periodic[2] = 0;
  p.cutoff = 1.0;
  p.kappa_int = 1.0;
  p.d_min = 1e-6;
  p.f_cap = 0.0;
  p.nthreads = 0;
  p.skin = 0.3;
  return p;
}

static rc_status check_params(const mem_pairs_params_t *p) {
  static const char axis[3] = {'x', 'y', 'z'};
  if (p == NULL) return rc_error(RC_EINPUT, "mem_pairs: params is NULL");
  if (!(isfinite(p->cutoff) && p->cutoff > 0.0))
    return rc_error(RC_EINPUT,
                    "mem_pairs: cutoff = %g must be finite and > 0 (the "
                    "paper uses 1 lattice unit)",
                    p->cutoff);
  if (!(isfinite(p->kappa_int) && p->kappa_int >= 0.0))
    return rc_error(RC_EINPUT, "mem_pairs: kappa_int = %g must be >= 0",
                    p->kappa_int);
  if (!(isfinite(p->d_min) && p->d_min >= 0.0 && p->d_min < p->cutoff))
    return rc_error(RC_EINPUT,
                    "mem_pairs: d_min = %g must be in [0, cutoff = %g)",
                    p->d_min, p->cutoff);
  if (p->nthreads < 0)
    return rc_error(RC_EINPUT,
                    "mem_pairs: nthreads = %d must be >= 0 (0: OpenMP default)",
                    p->nthreads);
  if (!(isfinite(p->skin) && p->skin >= 0.0))
    return rc_error(RC_EINPUT, "mem_pairs: skin = %g must be >= 0 (0: a new list every call)",
                    p->skin);
  if (!(isfinite(p->f_cap) && p->f_cap >= 0.0))
    return rc_error(RC_EINPUT, "mem_pairs: f_cap = %g must be >= 0 (0: off)",
                    p->f_cap);
  for (int d = 0; d < 3; d++) {
    if (!(isfinite(p->box[d]) && p->box[d] > 0.0))
      return rc_error(RC_EINPUT,
                      "mem_pairs: box length L_%c = %g must be finite and > 0",
                      axis[d], p->box[d]);
    if (!isfinite(p->origin[d]))
      return rc_error(RC_EINPUT, "mem_pairs: origin_%c = %g is not finite",
                      axis[d], p->origin[d]);
    if (p->periodic[d] != 0 && p->periodic[d] != 1)
      return rc_error(RC_EINPUT, "mem_pairs: periodic[%d] = %d must be 0 or 1",
                      d, p->periodic[d]);
    /* Below 2 r_c a pair could interact through two images at once and the
     * minimum image would not be the whole story. */
    if (p->periodic[d] && p->box[d] < 2.0 * p->cutoff)
      return rc_error(
          RC_EINPUT, "mem_pairs: periodic L_%c = %g must be >= 2 * cutoff = %g",
          axis[d], p->box[d], 2.0 * p->cutoff);
  }
  return RC_OK;
}

static rc_status check_cells(int ncell, const int *off, const double *x,
                             const double *f) {
  if (ncell < 0)
    return rc_error(RC_EINPUT, "mem_pairs: ncell = %d must be >= 0", ncell);
  if (ncell <= 1) return RC_OK;
  if (off == NULL || x == NULL || f == NULL)
    return rc_error(RC_EINPUT, "mem_pairs: off, x and f must not be NULL");
  if (off[0] < 0)
    return rc_error(RC_EINPUT, "mem_pairs: off[0] = %d must be >= 0", off[0]);
  for (int k = 0; k < ncell; k++)
    if (off[k + 1] < off[k])
      return rc_error(RC_EINPUT,
                      "mem_pairs: cell %d has off[%d] = %d > off[%d] = %d", k,
                      k, off[k], k + 1, off[k + 1]);
  return RC_OK;
}

static rc_status bad_position(int k, int i, const int *off, const double *x) {
  return rc_error(RC_EINPUT,
                  "mem_pairs: node %d of cell %d (global node %d) has a "
                  "non-finite position (%g, %g, %g)",
                  i - off[k], k, i, x[3 * i], x[3 * i + 1], x[3 * i + 2]);
}

static rc_status too_close(const mem_pairs_stats_t *bad, const int *off, double d_min) {
  const int k0 = bad->min_cell[0], k1 = bad->min_cell[1];
  const int i0 = bad->min_node[0], i1 = bad->min_node[1];
  return rc_error(RC_EUNSTABLE,
                  "mem_pairs: nodes of two cells overlap: node %d of cell %d "
                  "(global node %d) and node %d of cell %d (global node %d) "
                  "are %.3g apart, below the guard d_min %.3g; the repulsion "
                  "diverges as d^-2 (reduce the time step or raise kappa_int)",
                  i0 - off[k0], k0, i0, i1 - off[k1], k1, i1, bad->min_dist, d_min);
}

static void stats_reset(mem_pairs_stats_t *s) {
  s->min_dist = INFINITY;
  s->min_cell[0] = s->min_cell[1] = -1;
  s->min_node[0] = s->min_node[1] = -1;
  s->npairs = 0;
}

rc_status mem_pairs_create(const mem_pairs_params_t *params,
                           mem_pairs_t **out) {
  if (out == NULL) return rc_error(RC_EINPUT, "mem_pairs_create: out is NULL");
  *out = NULL;
  RC_TRY(check_params(params));
  /* The list reaches cutoff + skin; a periodic box shorter than twice
   * that gets a thinner skin (the minimum image must stay unique). */
  double skin = params->skin;
  for (int d = 0; d < 3; d++)
    if (params->periodic[d] && 2.0 * (params->cutoff + skin) > params->box[d])
      skin = 0.5 * params->box[d] - params->cutoff;
  if (skin < 0.0) skin = 0.0;
  const double range = params->cutoff + skin;
  size_t ncg = 1;
  int ng[3];
  double w[3];
  for (int d = 0; d < 3; d++) {
    double n = floor(params->box[d] / range);
    if (n < 1.0) n = 1.0;
    if (n > (double)MEM_PAIRS_MAX_GRID)
      return rc_error(RC_EINPUT,
                      "mem_pairs: box %g x %g x %g with cutoff %g needs too "
                      "many grid cells",
                      params->box[0], params->box[1], params->box[2],
                      params->cutoff);
    ng[d] = (int)n;
    w[d] = params->box[d] / n;
    ncg *= (size_t)ng[d];
    if (ncg > MEM_PAIRS_MAX_GRID)
      return rc_error(RC_EINPUT,
                      "mem_pairs: box %g x %g x %g with cutoff %g needs more "
                      "than %zu grid cells",
                      params->box[0], params->box[1], params->box[2],
                      params->cutoff, MEM_PAIRS_MAX_GRID);
  }
  mem_pairs_t *p = calloc(1, sizeof *p);
  if (p == NULL) return rc_error(RC_ENOMEM, "mem_pairs_create: out of memory");
  p->par = *params;
  for (int d = 0; d < 3; d++) {
    p->ng[d] = ng[d];
    p->w[d] = w[d];
  }
  p->ncg = ncg;
  p->skin = skin;
  *out = p;
  return RC_OK;
}

/* The per-node buffers, sized by reserve(). */
static void free_node_buffers(mem_pairs_t *p) {
  free(p->gcell);
  free(p->sidx);
  free(p->scap);
  free(p->srun);
  free(p->sx);
  free(p->sy);
  free(p->sz);
  free(p->wbuf);
  free(p->cand);
  free(p->xb);
  free(p->row);
  free(p->ccap);
  free(p->act);
}

void mem_pairs_free(mem_pairs_t *p) {
  if (p == NULL) return;
  free(p->start);
  free(p->cursor);
  free(p->gown);
  free_node_buffers(p);
  free(p->tstat);
  free(p->cbox);
  free(p->boff);
  free(p->act_off);
  free(p->lsel);
  free(p->want);
  free(p->selbuf);
  free(p->partner);
  free(p->col);
  free(p->bp);
  free(p);
}

/* Grows the node buffers to hold n nodes; allocates the grid on first use. */
static rc_status reserve(mem_pairs_t *p, size_t n) {
  if (p->start == NULL) {
    p->start = malloc((p->ncg + 1) * sizeof *p->start);
    p->cursor = malloc(p->ncg * sizeof *p->cursor);
    p->gown = malloc(p->ncg);
    if (p->start == NULL || p->cursor == NULL || p->gown == NULL)
      return rc_error(RC_ENOMEM, "mem_pairs: no memory for a grid of %zu cells",
                      p->ncg);
  }
  if (n <= p->cap) return RC_OK;
  size_t cap = p->cap ? p->cap : 1024;
  while (cap < n) cap *= 2;
  free_node_buffers(p);
  p->cand = malloc(cap);
  p->srun = malloc(cap * sizeof(int));
  p->wbuf = malloc(3 * cap * sizeof(double));
  p->gcell = malloc(cap * sizeof(int));
  p->sidx = malloc(cap * sizeof(int));
  p->scap = malloc(cap * sizeof(int));
  p->sx = malloc(cap * sizeof(double));
  p->sy = malloc(cap * sizeof(double));
  p->sz = malloc(cap * sizeof(double));
  p->xb = malloc(3 * cap * sizeof(double));
  p->row = malloc((cap + 1) * sizeof(int));
  p->ccap = malloc(cap * sizeof(int));
  p->act = malloc(cap * sizeof(int));
  p->listed = 0;
  if (!p->gcell || !p->sidx || !p->scap || !p->sx || !p->sy || !p->sz ||
      !p->wbuf || !p->srun || !p->cand || !p->xb || !p->row || !p->ccap || !p->act) {
    p->cap = 0;
    return rc_error(RC_ENOMEM, "mem_pairs: no memory for %zu nodes", n);
  }
  p->cap = cap;
  return RC_OK;
}

/* Coordinate relative to the origin, wrapped into [0, L) if periodic, and its
 * grid index (clamped to the edge layer if bounded).  inv_L = 1/L and
 * inv_w = 1/w avoid divisions in this per-node loop. */
static inline double bin_coord(double xv, double o, double L, double inv_L,
                               double inv_w, int n, int per, int *ic) {
  double u = xv - o;
  if (per) {
    u -= L * floor(u * inv_L);
    if (u >= L) u -= L;
    if (u < 0.0) u = 0.0; /* only after rounding at the boundary */
  }
  double c = floor(u * inv_w);
  *ic = c < 0.0 ? 0 : (c >= (double)n ? n - 1 : (int)c);
  return u;
}

/* The distinct neighbour indices of grid index i in one direction (1 to 3
 * of them: with one or two periodic cells the -1 and +1 neighbours
 * coincide).  The 3D neighbour set is the product of these sets, hence
 * free of duplicates. */
static inline int neighbours_1d(int i, int n, int per, int out[3]) {
  int cnt = 0;
  for (int d = -1; d <= 1; d++) {
    int j = i + d;
    if (j < 0 || j >= n) {
      if (!per) continue;
      j = (j + n) % n;
    }
    int dup = 0;
    for (int q = 0; q < cnt; q++) dup |= (out[q] == j);
    if (!dup) out[cnt++] = j;
  }
  return cnt;
}

static inline double min_image(double d, double L, int per) {
  if (per) {
    if (d > 0.5 * L)
      d -= L;
    else if (d < -0.5 * L)
      d += L;
  }
  return d;
}

static inline double image(double d, double L, int per) {
  return per ? d - L * floor(d / L + 0.5) : d;
}

/* The pair force coefficient a such that F_i = a * r_ij (r_ij = x_i - x_j),
 * given r2 = d^2 with d_min <= d < r_c. */
static inline double pair_coef(double kappa, double inv_rc2, double f_cap, double r2, double d) {
  double g = kappa * (1.0 / r2 - inv_rc2);
  if (f_cap > 0.0 && g > f_cap) g = f_cap;
  return g / d;
}

/* Applies one pair: r = x_i - x_j (minimum image), 0 <= |r| < r_c.  A pair
 * below the guard d_min is recorded in `bad` and gets no force. */
static inline void apply_pair(const mem_pairs_params_t *par, int gi, int gj,
                              int ki, int kj, double rx, double ry, double rz,
                              double r2, double *f, double *s_int,
                              mem_pairs_stats_t *st, mem_pairs_stats_t *bad) {
  double d = sqrt(r2);
  st->npairs++;
  if (d < st->min_dist) {
    st->min_dist = d;
    st->min_cell[0] = ki;
    st->min_cell[1] = kj;
    st->min_node[0] = gi;
    st->min_node[1] = gj;
  }
  if (d < par->d_min) {
    if (d < bad->min_dist) {
      bad->min_dist = d;
      bad->min_cell[0] = ki;
      bad->min_cell[1] = kj;
      bad->min_node[0] = gi;
      bad->min_node[1] = gj;
    }
    bad->npairs++;
    return;
  }
  double a = pair_coef(par->kappa_int, 1.0 / (par->cutoff * par->cutoff), par->f_cap, r2, d);
  double fx = a * rx, fy = a * ry, fz = a * rz;
  f[3 * gi] += fx;
  f[3 * gi + 1] += fy;
  f[3 * gi + 2] += fz;
  f[3 * gj] -= fx;
  f[3 * gj + 1] -= fy;
  f[3 * gj + 2] -= fz;
  if (s_int != NULL) {
    /* W_ab = -F_i,a r_b = -a r_a r_b, half to each cell. */
    double h = -0.5 * a;
    double w6[6] = {h * rx * rx, h * rx * ry, h * rx * rz,
                    h * ry * ry, h * ry * rz, h * rz * rz};
    double *si = s_int + 9 * (size_t)ki, *sj = s_int + 9 * (size_t)kj;
    si[0] += w6[0];
    si[1] += w6[1];
    si[2] += w6[2];
    si[3] += w6[1];
    si[4] += w6[3];
    si[5] += w6[4];
    si[6] += w6[2];
    si[7] += w6[4];
    si[8] += w6[5];
    sj[0] += w6[0];
    sj[1] += w6[1];
    sj[2] += w6[2];
    sj[3] += w6[1];
    sj[4] += w6[3];
    sj[5] += w6[4];
    sj[6] += w6[2];
    sj[7] += w6[4];
    sj[8] += w6[5];
  }
}

/* The candidate pairs found from the grid cells of layer iz (half stencil:
 * neighbour cells cc >= c only, so each unordered pair of grid cells once):
 * nodes of different capsules closer than the list range rl, appended to
 * the build buffer as local node indices.  Unless `whole`, only the pairs
 * with a node of a wanted cell (p->want, mem_pairs_compute_cells): those
 * nodes' rows are then the whole build's; grid cell pairs without one of
 * them (gown) are skipped. */
static rc_status build_layer(mem_pairs_t *p, int iz, double rl2, int whole) {
  const mem_pairs_params_t *par = &p->par;
  const int nx = p->ng[0], ny = p->ng[1], nz = p->ng[2];
  const int *start = p->start;
  const double Lx = par->box[0], Ly = par->box[1], Lz = par->box[2];
  const int px = par->periodic[0], py = par->periodic[1], pz = par->periodic[2];
  const double *sx = p->sx, *sy = p->sy, *sz = p->sz;
  const int *sidx = p->sidx, *scap = p->scap, *srun = p->srun;
  const unsigned char *gown = p->gown, *want = p->want;
  int jz[3] = {0, 0, 0};
  const int mz = neighbours_1d(iz, nz, pz, jz);
  for (int iy = 0; iy < ny; iy++) {
    int jy[3] = {0, 0, 0};
    const int my = neighbours_1d(iy, ny, py, jy);
    for (int ix = 0; ix < nx; ix++) {
      const int c = ix + nx * (iy + ny * iz);
      if (start[c] == start[c + 1]) continue;
      int nb[27], nnb = 0, jx[3] = {0, 0, 0};
      const int mx = neighbours_1d(ix, nx, px, jx);
      for (int qz = 0; qz < mz; qz++)
        for (int qy = 0; qy < my; qy++)
          for (int qx = 0; qx < mx; qx++) {
            int cc = jx[qx] + nx * (jy[qy] + ny * jz[qz]);
            if (cc >= c) nb[nnb++] = cc;
          }
      for (int q = 0; q < nnb; q++) {
        const int cc = nb[q];
        if (!whole && !gown[c] && !gown[cc]) continue;
        for (int a = start[c]; a < start[c + 1]; a++) {
          const double xa = sx[a], ya = sy[a], za = sz[a];
          const int ka = scap[a];
          const int mine = whole || want[ka];
          const int b0 = (cc == c) ? a + 1 : start[cc];
          for (int b = b0; b < start[cc + 1]; b++) {
            if (scap[b] == ka) {
              b = srun[b] - 1;
              continue;
            }
            if (!mine && !want[scap[b]]) continue;
            double rx = min_image(xa - sx[b], Lx, px);
            double ry = min_image(ya - sy[b], Ly, py);
            double rz = min_image(za - sz[b], Lz, pz);
            if (rx * rx + ry * ry + rz * rz >= rl2) continue;
            if (p->nbp == p->bpcap) {
              size_t cap = p->bpcap ? 2 * p->bpcap : 4096;
              int *q2 = realloc(p->bp, 2 * cap * sizeof(int));
              if (q2 == NULL) return rc_error(RC_ENOMEM, "mem_pairs: no memory for %zu pairs", cap);
              p->bp = q2;
              p->bpcap = cap;
            }
            p->bp[2 * p->nbp] = sidx[a] - p->base;
            p->bp[2 * p->nbp + 1] = sidx[b] - p->base;
            p->nbp++;
          }
        }
      }
    }
  }
  return RC_OK;
}

/* The neighbour list from the build buffer: every node's foreign partners
 * within rl, both directions, each row sorted.  Sorted rows make the
 * order in which a node sums its pair forces independent of when the list
 * was built and of how the grid binned the nodes: the forces are the same
 * bits whether the list is new or reused, so restarts and thread counts
 * do not change them. */
static rc_status build_rows(mem_pairs_t *p, size_t n) {
  int *row = p->row;
  for (size_t i = 0; i <= n; i++) row[i] = 0;
  for (size_t q = 0; q < p->nbp; q++) {
    row[p->bp[2 * q] + 1]++;
    row[p->bp[2 * q + 1] + 1]++;
  }
  for (size_t i = 0; i < n; i++) row[i + 1] += row[i];
  const size_t need = (size_t)row[n];
  if (need > p->colcap) {
    size_t cap = p->colcap ? p->colcap : 4096;
    while (cap < need) cap *= 2;
    free(p->col);
    p->col = malloc(cap * sizeof(int));
    p->colcap = p->col ? cap : 0;
    if (p->col == NULL) return rc_error(RC_ENOMEM, "mem_pairs: no memory for %zu neighbours", need);
  }
  int *fill = p->gcell; /* the binning's grid cells are not needed past the scatter */
  for (size_t i = 0; i < n; i++) fill[i] = row[i];
  for (size_t q = 0; q < p->nbp; q++) {
    const int i = p->bp[2 * q], j = p->bp[2 * q + 1];
    p->col[fill[i]++] = j;
    p->col[fill[j]++] = i;
  }
  for (size_t i = 0; i < n; i++) /* insertion sort: rows are short */
    for (int a = row[i] + 1; a < row[i + 1]; a++) {
      const int v = p->col[a];
      int b = a - 1;
      while (b >= row[i] && p->col[b] > v) {
        p->col[b + 1] = p->col[b];
        b--;
      }
      p->col[b + 1] = v;
    }
  return RC_OK;
}

/* Keeps the closer of two candidate closest pairs; ties go to the lower
 * node pair, so the result does not depend on which thread saw which. */
static void closest_merge(mem_pairs_stats_t *into, const mem_pairs_stats_t *from) {
  into->npairs += from->npairs;
  if (from->min_node[0] < 0) return;
  if (into->min_node[0] < 0 || from->min_dist < into->min_dist ||
      (from->min_dist == into->min_dist &&
       (from->min_node[0] < into->min_node[0] ||
        (from->min_node[0] == into->min_node[0] && from->min_node[1] < into->min_node[1])))) {
    into->min_dist = from->min_dist;
    into->min_cell[0] = from->min_cell[0];
    into->min_cell[1] = from->min_cell[1];
    into->min_node[0] = from->min_node[0];
    into->min_node[1] = from->min_node[1];
  }
}

static inline void closest_note(mem_pairs_stats_t *st, double d, int gi, int gj, int ki, int kj) {
  const mem_pairs_stats_t one = {d, {ki, kj}, {gi, gj}, 0};
  closest_merge(st, &one);
}

/* The forces of cell k's nodes from the list: each node sums its row in
 * order (both nodes of a pair do, each for itself), then adds the sum to
 * f; the cell's half of each pair's stresslet goes to s9.  Pairs are
 * counted once, from their lower node. */
static void cell_forces_from_list(const mem_pairs_t *p, int k, const double *x,
                                  double *f, double *s9, mem_pairs_stats_t *st,
                                  mem_pairs_stats_t *bad) {
  const mem_pairs_params_t *par = &p->par;
  const double rc2 = par->cutoff * par->cutoff, inv_rc2 = 1.0 / rc2;
  const double kappa = par->kappa_int, f_cap = par->f_cap, d_min = par->d_min;
  const int base = p->base;
  for (int q = p->act_off[k]; q < p->act_off[k + 1]; q++) {
    const int li = p->act[q], i = li + base;
    const double *xi = x + 3 * (size_t)i;
    double fx = 0.0, fy = 0.0, fz = 0.0;
    const int a0 = p->row[li], a1 = p->row[li + 1];
    for (int a = a0; a < a1; a++) {
      const int e = p->col[a], lj = e < 0 ? ~e : e, j = lj + base;
      const double *xj = x + 3 * (size_t)j;
      double rx = xi[0] - xj[0], ry = xi[1] - xj[1], rz = xi[2] - xj[2];
      if (e < 0) {
        rx = image(rx, par->box[0], par->periodic[0]);
        ry = image(ry, par->box[1], par->periodic[1]);
        rz = image(rz, par->box[2], par->periodic[2]);
      }
      const double r2 = rx * rx + ry * ry + rz * rz;
      if (r2 >= rc2) continue;
      const double d = sqrt(r2);
      const int kj = p->ccap[lj];
      if (i < j) {
        st->npairs++;
        if (d <= st->min_dist) closest_note(st, d, i, j, k, kj);
      }
      if (d < d_min) {
        if (i < j) {
          bad->npairs++;
          closest_note(bad, d, i, j, k, kj);
        }
        continue;
      }
      const double c = pair_coef(kappa, inv_rc2, f_cap, r2, d);
      fx += c * rx;
      fy += c * ry;
      fz += c * rz;
      if (s9 != NULL) {
        /* W_ab = -F_i,a r_b = -c r_a r_b, half to each cell */
        const double h = -0.5 * c;
        s9[0] += h * rx * rx;
        s9[1] += h * rx * ry;
        s9[2] += h * rx * rz;
        s9[4] += h * ry * ry;
        s9[5] += h * ry * rz;
        s9[8] += h * rz * rz;
      }
    }
    f[3 * (size_t)i] += fx;
    f[3 * (size_t)i + 1] += fy;
    f[3 * (size_t)i + 2] += fz;
  }
}

/* The pair forces from the list, OpenMP over cells (a node's row is summed
 * by one thread, in order: the same bits for every thread count). */
static void pairs_from_list(mem_pairs_t *p, int nsel, const int *sel, const double *x,
                            double *f, double *s_int, int nthr, mem_pairs_stats_t *st,
                            mem_pairs_stats_t *bad) {
  mem_pairs_stats_t *tst = p->tstat, *tbad = p->tstat + nthr;
#ifdef _OPENMP
#pragma omp parallel num_threads(nthr)
#endif
  {
#ifdef _OPENMP
    const int tid = omp_get_thread_num();
#else
    const int tid = 0;
#endif
    mem_pairs_stats_t lst, lbad;
    stats_reset(&lst);
    stats_reset(&lbad);
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (int q = 0; q < nsel; q++) {
      const int k = sel[q];
      double s9[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      cell_forces_from_list(p, k, x, f, s_int ? s9 : NULL, &lst, &lbad);
      if (s_int) {
        double *sk = s_int + 9 * (size_t)k;
        s9[3] = s9[1];
        s9[6] = s9[2];
        s9[7] = s9[5];
        for (int m = 0; m < 9; m++) sk[m] += s9[m];
      }
    }
    tst[tid] = lst;
    tbad[tid] = lbad;
  }
  for (int t = 0; t < nthr; t++) {
    closest_merge(st, &tst[t]);
    closest_merge(bad, &tbad[t]);
  }
}


static inline int in_grown_box(const mem_pairs_params_t *par, const double *q,
                               const double *b, double g) {
  for (int d = 0; d < 3; d++)
    if (fabs(image(q[d] - b[d], par->box[d], par->periodic[d])) > b[3 + d] + g) return 0;
  return 1;
}

/* Do the bounding boxes (centre, half extent) of two capsules, grown by g,
 * overlap (minimum image)? */
static inline int boxes_overlap(const mem_pairs_params_t *par, const double *bk,
                                const double *bl, double g) {
  for (int d = 0; d < 3; d++)
    if (fabs(image(bk[d] - bl[d], par->box[d], par->periodic[d])) > bk[3 + d] + bl[3 + d] + g)
      return 0;
  return 1;
}

static rc_status candidates_all(mem_pairs_t *p, int ncell, const int *off,
                                const double *x, int *all);

/* Prefilter: a node can only have a partner if it lies inside the bounding
 * box, grown by the cutoff, of another capsule whose grown box overlaps its
 * own.  Only those nodes are binned; the result is the same as binning
 * all.  Boxes are taken in unwrapped coordinates per capsule, so this is
 * used only when every capsule is smaller than half the box (else all
 * nodes are candidates). */
static rc_status candidates(mem_pairs_t *p, int ncell, const int *off,
                            const double *x, int *all) {
  RC_TRY(candidates_all(p, ncell, off, x, all));
  if (!p->partner) return RC_OK;
  /* the others' positions are not read (under MPI they may be stale) */
  for (int k = 0; k < ncell; k++)
    if (!p->partner[k]) memset(p->cand + (off[k] - off[0]), 0, (size_t)(off[k + 1] - off[k]));
  *all = 0;
  return RC_OK;
}

/* Is cell k a possible partner (mem_pairs_set_partners)? */
static inline int partner(const mem_pairs_t *p, int k) { return !p->partner || p->partner[k]; }

static rc_status candidates_all(mem_pairs_t *p, int ncell, const int *off,
                                const double *x, int *all) {
  const mem_pairs_params_t *par = &p->par;
  const int base = off[0];
  const double g = par->cutoff + p->skin;
  if (ncell > p->cbox_cap) {
    double *b = realloc(p->cbox, sizeof(double) * 6 * (size_t)ncell);
    if (!b) return rc_error(RC_ENOMEM, "mem_pairs: out of memory");
    p->cbox = b;
    p->cbox_cap = ncell;
  }
  *all = ncell > 4096; /* the O(ncell^2) box test would cost more */
  for (int k = 0; k < ncell && !*all; k++) {
    if (!partner(p, k)) continue;
    double lo[3], hi[3];
    const double *x0 = x + 3 * (size_t)off[k];
    for (int d = 0; d < 3; d++) lo[d] = hi[d] = x0[d];
    for (int i = off[k]; i < off[k + 1]; i++)
      for (int d = 0; d < 3; d++) {
        const double v = x[3 * (size_t)i + d];
        lo[d] = v < lo[d] ? v : lo[d];
        hi[d] = v > hi[d] ? v : hi[d];
      }
    for (int d = 0; d < 3; d++) {
      p->cbox[6 * k + d] = 0.5 * (lo[d] + hi[d]);
      p->cbox[6 * k + 3 + d] = 0.5 * (hi[d] - lo[d]);
      if (par->periodic[d] && 2 * (hi[d] - lo[d] + 2 * g) > par->box[d]) *all = 1;
    }
  }
  unsigned char *cand = p->cand;
  const size_t n = (size_t)(off[ncell] - base);
  if (!*all) {
    /* In a dense suspension nearly every node is a candidate and the node
     * tests below (serial, one per node of each overlapping pair) would
     * cost more than binning them all: count the overlapping pairs first. */
    size_t tests = 0;
    for (int k = 0; k < ncell; k++)
      for (int l = k + 1; partner(p, k) && l < ncell; l++) {
        if (partner(p, l) && boxes_overlap(par, p->cbox + 6 * k, p->cbox + 6 * l, g))
          tests += (size_t)(off[k + 1] - off[k] + off[l + 1] - off[l]);
      }
    *all = tests > 4 * n;
  }
  memset(cand, *all ? 1 : 0, n);
  if (*all) return RC_OK;
  for (int k = 0; k < ncell; k++)
    for (int l = k + 1; partner(p, k) && l < ncell; l++) {
      const double *bk = p->cbox + 6 * k, *bl = p->cbox + 6 * l;
      if (!partner(p, l) || !boxes_overlap(par, bk, bl, g)) continue;
      for (int i = off[k]; i < off[k + 1]; i++)
        if (!cand[i - base] && in_grown_box(par, x + 3 * (size_t)i, bl, g)) cand[i - base] = 1;
      for (int i = off[l]; i < off[l + 1]; i++)
        if (!cand[i - base] && in_grown_box(par, x + 3 * (size_t)i, bk, g)) cand[i - base] = 1;
    }
  return RC_OK;
}

/* Is the list still good for these cells and positions?  It is while the
 * cells are the listed ones and no node has moved more than skin/2 since
 * the build (then no pair can have come from beyond cutoff + skin to
 * within the cutoff).  Also the check for non-finite positions. */
static rc_status list_current(const mem_pairs_t *p, int ncell, const int *off, const double *x,
                              int nsel, const int *sel, int *ok) {
  const size_t n = (size_t)(off[ncell] - off[0]);
  int same = p->listed && ncell == p->lncell &&
             memcmp(off, p->boff, (size_t)(ncell + 1) * sizeof *off) == 0;
  for (int q = 0; q < nsel && same && !p->lall; q++) same = p->lsel[sel[q]];
  const double lim = 0.25 * p->skin * p->skin;
  double worst = 0.0;
  int finite = 1;
  const double *xs = x + 3 * (size_t)off[0];
  for (size_t i = 0, k = 0; i < n; i++) {
    while (i >= (size_t)(off[k + 1] - off[0])) k++;
    if (!partner(p, (int)k)) continue;
    const double *xi = xs + 3 * i;
    finite &= isfinite(xi[0]) & isfinite(xi[1]) & isfinite(xi[2]);
    if (same) {
      const double dx = xi[0] - p->xb[3 * i], dy = xi[1] - p->xb[3 * i + 1],
                   dz = xi[2] - p->xb[3 * i + 2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      worst = d2 > worst ? d2 : worst;
    }
  }
  if (!finite)
    for (int k = 0; k < ncell; k++)
      for (int i = off[k]; partner(p, k) && i < off[k + 1]; i++) {
        const double *xi = x + 3 * (size_t)i;
        if (!(isfinite(xi[0]) && isfinite(xi[1]) && isfinite(xi[2])))
          return bad_position(k, i, off, x);
      }
  *ok = same && worst < lim;
  return RC_OK;
}

/* A new list whose rows are complete for the nodes of the wanted cells
 * (p->want, nsel of them): bin the candidate nodes (count, prefix sum,
 * stable scatter), collect the pairs within cutoff + skin, sort them into
 * rows. */
static rc_status list_build(mem_pairs_t *p, int ncell, const int *off, const double *x,
                            int nsel) {
  const mem_pairs_params_t *par = &p->par;
  const int base = off[0];
  const size_t n = (size_t)(off[ncell] - base);
  const int whole = nsel == ncell;
  int all = 1;
  RC_TRY(candidates(p, ncell, off, x, &all));
  const unsigned char *cand = p->cand;
  const int nx = p->ng[0], ny = p->ng[1];
  const size_t ncg = p->ncg;
  int *start = p->start, *cursor = p->cursor, *gcell = p->gcell;
  double inv_L[3], inv_w[3];
  for (int d = 0; d < 3; d++) {
    inv_L[d] = 1.0 / par->box[d];
    inv_w[d] = 1.0 / p->w[d];
  }
  double *wb = p->wbuf;
  for (size_t c = 0; c <= ncg; c++) start[c] = 0;
  if (!whole) memset(p->gown, 0, ncg);
  for (int k = 0; k < ncell; k++) {
    for (int i = off[k]; i < off[k + 1]; i++) {
      p->ccap[i - base] = k;
      if (!cand[i - base]) continue;
      const double *xi = x + 3 * (size_t)i;
      int ic[3];
      double *wi = wb + 3 * (size_t)(i - base);
      for (int d = 0; d < 3; d++)
        wi[d] = bin_coord(xi[d], par->origin[d], par->box[d], inv_L[d],
                          inv_w[d], p->ng[d], par->periodic[d], &ic[d]);
      int c = ic[0] + nx * (ic[1] + ny * ic[2]);
      gcell[i - base] = c;
      start[c + 1]++;
      if (!whole && p->want[k]) p->gown[c] = 1;
    }
  }
  for (size_t c = 0; c < ncg; c++) {
    start[c + 1] += start[c];
    cursor[c] = start[c];
  }
  for (int k = 0; k < ncell; k++) {
    for (int i = off[k]; i < off[k + 1]; i++) {
      if (!cand[i - base]) continue;
      const double *wi = wb + 3 * (size_t)(i - base);
      int t = cursor[gcell[i - base]]++;
      p->sx[t] = wi[0];
      p->sy[t] = wi[1];
      p->sz[t] = wi[2];
      p->sidx[t] = i;
      p->scap[t] = k;
    }
  }
  /* The scatter is stable and the input is ordered by capsule, so within a
   * grid cell the nodes of one capsule are contiguous: the pair search
   * skips a whole run of same-capsule nodes at once (in a dense suspension
   * most neighbours of a node belong to its own capsule). */
  for (size_t c = 0; c < ncg; c++) {
    const int e = start[c + 1];
    for (int t = e - 1; t >= start[c]; t--)
      p->srun[t] =
          (t + 1 < e && p->scap[t + 1] == p->scap[t]) ? p->srun[t + 1] : t + 1;
  }
  p->base = base;
  p->nbp = 0;
  const double rl = par->cutoff + p->skin;
  for (int iz = 0; iz < p->ng[2]; iz++) RC_TRY(build_layer(p, iz, rl * rl, whole));
  RC_TRY(build_rows(p, n));
  /* An entry whose plain difference is already the minimum image (all but
   * the pairs across a periodic face, for unwrapped cells) is used without
   * the image arithmetic, a division and a floor per direction: it stays
   * the minimum image while the list lives, for every pair that comes
   * within the cutoff, because L >= 2 (cutoff + skin).  Others are stored
   * as ~j (negative). */
  for (size_t i = 0; i < n; i++) {
    const double *xi = x + 3 * ((size_t)base + i);
    for (int a = p->row[i]; a < p->row[i + 1]; a++) {
      const double *xj = x + 3 * ((size_t)base + (size_t)p->col[a]);
      int plain = 1;
      for (int d = 0; d < 3; d++)
        plain &= !par->periodic[d] || fabs(xi[d] - xj[d]) <= 0.5 * par->box[d];
      if (!plain) p->col[a] = ~p->col[a];
    }
  }
  if (ncell + 1 > p->boff_cap) {
    int *b = realloc(p->boff, (size_t)(ncell + 1) * sizeof *b);
    if (b == NULL) return rc_error(RC_ENOMEM, "mem_pairs: out of memory");
    p->boff = b;
    b = realloc(p->act_off, (size_t)(ncell + 1) * sizeof *b);
    if (b == NULL) return rc_error(RC_ENOMEM, "mem_pairs: out of memory");
    p->act_off = b;
    p->boff_cap = ncell + 1;
  }
  /* most nodes have no foreign partner: the calls visit only the others */
  int na = 0;
  for (int k = 0; k < ncell; k++) {
    p->act_off[k] = na;
    for (int i = off[k] - base; i < off[k + 1] - base; i++)
      if (p->row[i + 1] > p->row[i]) p->act[na++] = i;
  }
  p->act_off[ncell] = na;
  memcpy(p->boff, off, (size_t)(ncell + 1) * sizeof *off);
  memcpy(p->xb, x + 3 * (size_t)base, 3 * n * sizeof(double));
  p->lncell = ncell;
  p->lall = whole;
  if (!whole) memcpy(p->lsel, p->want, (size_t)ncell);
  p->listed = 1;
  p->nbuild++;
  return RC_OK;
}

rc_status mem_pairs_compute(mem_pairs_t *p, int ncell, const int *off,
                            const double *x, double *f, double *s_int,
                            mem_pairs_stats_t *stats) {
  return mem_pairs_compute_range(p, ncell, off, x, f, s_int, 0, ncell > 0 ? ncell : 0, stats);
}

/* Room for the selection masks of ncell cells (kept: no steady-state
 * allocation). */
static rc_status reserve_sel(mem_pairs_t *p, int ncell) {
  if (ncell <= p->sel_cap) return RC_OK;
  free(p->lsel);
  free(p->want);
  free(p->selbuf);
  p->lsel = malloc((size_t)ncell);
  p->want = malloc((size_t)ncell);
  p->selbuf = malloc(sizeof(int) * (size_t)ncell);
  p->listed = 0; /* the old list's cell mask is gone */
  if (!p->lsel || !p->want || !p->selbuf) {
    p->sel_cap = 0;
    return rc_error(RC_ENOMEM, "mem_pairs: out of memory for %d cells", ncell);
  }
  p->sel_cap = ncell;
  return RC_OK;
}

rc_status mem_pairs_compute_range(mem_pairs_t *p, int ncell, const int *off, const double *x,
                                  double *f, double *s_int, int k0, int k1,
                                  mem_pairs_stats_t *stats) {
  if (p == NULL)
    return rc_error(RC_EINPUT, "mem_pairs_compute: handle is NULL");
  if (k0 < 0 || k1 < k0 || k1 > (ncell > 0 ? ncell : 0))
    return rc_error(RC_EINPUT, "mem_pairs_compute: cell range [%d, %d) outside [0, %d)", k0, k1,
                    ncell);
  RC_TRY(reserve_sel(p, ncell));
  for (int k = k0; k < k1; k++) p->selbuf[k - k0] = k;
  return mem_pairs_compute_cells(p, ncell, off, x, f, s_int, k1 - k0, p->selbuf, stats);
}

rc_status mem_pairs_compute_cells(mem_pairs_t *p, int ncell, const int *off, const double *x,
                                  double *f, double *s_int, int nsel, const int *sel,
                                  mem_pairs_stats_t *stats) {
  if (p == NULL)
    return rc_error(RC_EINPUT, "mem_pairs_compute: handle is NULL");
  mem_pairs_stats_t st, bad;
  stats_reset(&st);
  stats_reset(&bad);
  if (stats) *stats = st;
  if (nsel < 0 || nsel > (ncell > 0 ? ncell : 0) || (nsel > 0 && sel == NULL))
    return rc_error(RC_EINPUT, "mem_pairs_compute: %d cells selected of %d", nsel, ncell);
  for (int q = 0; q < nsel; q++)
    if (sel[q] < 0 || sel[q] >= ncell || (q > 0 && sel[q] <= sel[q - 1]))
      return rc_error(RC_EINPUT, "mem_pairs_compute: selected cell %d (entry %d) is not in [0, %d) "
                      "above the one before it (the selection must ascend)", sel[q], q, ncell);
  if (p->partner && p->partner_n != ncell)
    return rc_error(RC_EINPUT, "mem_pairs_compute: partners set for %d cells, called with %d",
                    p->partner_n, ncell);
  for (int q = 0; q < nsel; q++)
    if (!partner(p, sel[q]))
      return rc_error(RC_EINPUT, "mem_pairs_compute: selected cell %d is not among the partners",
                      sel[q]);
  RC_TRY(check_cells(ncell, off, x, f));
  if (ncell <= 1) return RC_OK;
  const size_t n = (size_t)(off[ncell] - off[0]);
  RC_TRY(reserve(p, n));
  RC_TRY(reserve_sel(p, ncell));
  int ok = 0;
  RC_TRY(list_current(p, ncell, off, x, nsel, sel, &ok));
  if (!ok) {
    memset(p->want, 0, (size_t)ncell);
    for (int q = 0; q < nsel; q++) p->want[sel[q]] = 1;
    RC_TRY(list_build(p, ncell, off, x, nsel));
  }
  int nthr = 1;
#ifdef _OPENMP
  nthr = p->par.nthreads > 0 ? p->par.nthreads : omp_get_max_threads();
#endif
  if (nthr > nsel) nthr = nsel > 0 ? nsel : 1;
  if (p->tstat_cap < nthr) {
    free(p->tstat);
    p->tstat_cap = 0;
    p->tstat = malloc(2 * (size_t)nthr * sizeof *p->tstat);
    if (p->tstat == NULL)
      return rc_error(RC_ENOMEM, "mem_pairs: no memory for %d threads", nthr);
    p->tstat_cap = nthr;
  }
  pairs_from_list(p, nsel, sel, x, f, s_int, nthr, &st, &bad);
  if (stats) *stats = st;
  if (bad.npairs > 0) return too_close(&bad, off, p->par.d_min);
  return RC_OK;
}

long mem_pairs_builds(const mem_pairs_t *p) { return p ? p->nbuild : 0; }

rc_status mem_pairs_set_partners(mem_pairs_t *p, int ncell, const unsigned char *mask) {
  if (p == NULL) return rc_error(RC_EINPUT, "mem_pairs_set_partners: handle is NULL");
  if (!mask) {
    if (p->partner) p->listed = 0;
    free(p->partner);
    p->partner = NULL;
    p->partner_n = 0;
    return RC_OK;
  }
  if (ncell < 0) return rc_error(RC_EINPUT, "mem_pairs_set_partners: %d cells", ncell);
  if (p->partner && p->partner_n == ncell) {
    int same = 1;
    for (int k = 0; k < ncell && same; k++) same = !p->partner[k] == !mask[k];
    if (same) return RC_OK; /* the list stays good */
  }
  if (!p->partner || p->partner_n != ncell) {
    unsigned char *m = realloc(p->partner, (size_t)ncell + 1);
    if (!m) return rc_error(RC_ENOMEM, "mem_pairs: out of memory for %d cells", ncell);
    p->partner = m;
    p->partner_n = ncell;
  }
  for (int k = 0; k < ncell; k++) p->partner[k] = mask[k] != 0;
  p->listed = 0; /* searched for other partners */
  return RC_OK;
}

rc_status mem_pairs_brute(const mem_pairs_params_t *params, int ncell,
                          const int *off, const double *x, double *f,
                          double *s_int, mem_pairs_stats_t *stats) {
  mem_pairs_stats_t st, bad;
  stats_reset(&st);
  stats_reset(&bad);
  if (stats) *stats = st;
  RC_TRY(check_params(params));
  RC_TRY(check_cells(ncell, off, x, f));
  if (ncell <= 1) return RC_OK;
  for (int k = 0; k < ncell; k++)
    for (int i = off[k]; i < off[k + 1]; i++)
      for (int d = 0; d < 3; d++)
        if (!isfinite(x[3 * (size_t)i + d])) return bad_position(k, i, off, x);
  const double rc2 = params->cutoff * params->cutoff;
  for (int k = 0; k < ncell; k++) {
    for (int l = k + 1; l < ncell; l++) {
      for (int i = off[k]; i < off[k + 1]; i++) {
        for (int j = off[l]; j < off[l + 1]; j++) {
          double r[3];
          for (int d = 0; d < 3; d++) {
            r[d] = x[3 * (size_t)i + d] - x[3 * (size_t)j + d];
            if (params->periodic[d])
              r[d] -= params->box[d] * nearbyint(r[d] / params->box[d]);
          }
          double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
          if (r2 >= rc2) continue;
          apply_pair(params, i, j, k, l, r[0], r[1], r[2], r2, f, s_int, &st,
                     &bad);
        }
      }
    }
  }
  if (stats) *stats = st;
  if (bad.npairs > 0) return too_close(&bad, off, params->d_min);
  return RC_OK;
}

rc_status mem_pairs_force_magnitude(const mem_pairs_params_t *params, double d,
                                    double *fmag) {
  RC_TRY(check_params(params));
  if (fmag == NULL)
    return rc_error(RC_EINPUT, "mem_pairs_force_magnitude: fmag is NULL");
  if (!(isfinite(d) && d > 0.0))
    return rc_error(RC_EINPUT, "mem_pairs_force_magnitude: d = %g must be > 0",
                    d);
  *fmag = 0.0;
  if (d < params->cutoff)
    *fmag = pair_coef(params->kappa_int, 1.0 / (params->cutoff * params->cutoff), params->f_cap, d * d, d) * d;
  return RC_OK;
}
