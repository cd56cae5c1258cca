/* Linked-cell pair repulsion between capsules (paper eq_mem_force_int,
 * eq_partStresslet_int).  See mem_pairs.h for the formulas and conventions.
 *
 * Algorithm per call, O(N + number of grid cells):
 *   1. bin every node into a grid of cells of width >= r_c (counting sort;
 *      coordinates wrapped into the box in periodic directions, clamped to
 *      the edge layer in bounded ones), copying positions into sorted
 *      structure-of-arrays buffers together with the node's capsule id;
 *   2. for every grid cell c, visit the deduplicated set of its <= 27
 *      neighbours c' with c' >= c, so every unordered pair of grid cells is
 *      visited exactly once even when a periodic direction has only two
 *      cells (where the -1 and +1 neighbours coincide);
 *   3. for node pairs of different capsules within r_c: force, virial,
 *      closest approach.
 * The buffers live in the handle and only grow, so a steady run does not
 * allocate.
 *
 * Threads: the z layers of the grid are processed in three phases (even
 * layers, odd layers, then layer 0 if z is periodic) such that no two layers
 * of a phase write to the same node, so OpenMP splits each phase over
 * layers without atomics; the interaction stresslet goes to one buffer per
 * thread (a capsule spans several layers) summed at the end.  The serial
 * loop runs the same phases, so the forces are identical bit for bit for
 * every thread count, and the stresslets for a given thread count.  Useful
 * parallelism is at most about nz/2 threads. */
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
  double *tbuf;             /* per-thread stresslet buffers (OpenMP path) */
  size_t tcap;              /* capacity of tbuf in doubles */
  mem_pairs_stats_t *tstat; /* 2 per thread: pairs and guard (OpenMP path) */
  int *layers;              /* nz: z layers in phase order */
  unsigned char *cand;      /* cap: node may have a partner (prefilter) */
  double *cbox;             /* 6 per capsule: bounding-box centre, half extent */
  int cbox_cap;
  int tstat_cap;            /* threads tstat has room for */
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

static rc_status too_close(const mem_pairs_stats_t *bad, const int *off) {
  const int k0 = bad->min_cell[0], k1 = bad->min_cell[1];
  const int i0 = bad->min_node[0], i1 = bad->min_node[1];
  return rc_error(RC_EUNSTABLE,
                  "mem_pairs: nodes of two cells overlap: node %d of cell %d "
                  "(global node %d) and node %d of cell %d (global node %d) "
                  "are %.3g apart, below the guard d_min; the repulsion "
                  "diverges as d^-2 (reduce the time step or raise kappa_int)",
                  i0 - off[k0], k0, i0, i1 - off[k1], k1, i1, bad->min_dist);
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
  size_t ncg = 1;
  int ng[3];
  double w[3];
  for (int d = 0; d < 3; d++) {
    double n = floor(params->box[d] / params->cutoff);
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
}

void mem_pairs_free(mem_pairs_t *p) {
  if (p == NULL) return;
  free(p->start);
  free(p->cursor);
  free_node_buffers(p);
  free(p->tbuf);
  free(p->tstat);
  free(p->layers);
  free(p->cbox);
  free(p);
}

/* Grows the node buffers to hold n nodes; allocates the grid on first use. */
static rc_status reserve(mem_pairs_t *p, size_t n) {
  if (p->start == NULL) {
    p->start = malloc((p->ncg + 1) * sizeof *p->start);
    p->cursor = malloc(p->ncg * sizeof *p->cursor);
    if (p->start == NULL || p->cursor == NULL)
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
  if (!p->gcell || !p->sidx || !p->scap || !p->sx || !p->sy || !p->sz ||
      !p->wbuf || !p->srun || !p->cand) {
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

/* The pair force coefficient a such that F_i = a * r_ij (r_ij = x_i - x_j),
 * given r2 = d^2 with d_min <= d < r_c. */
static inline double pair_coef(const mem_pairs_params_t *par, double r2,
                               double d) {
  double g = par->kappa_int * (1.0 / r2 - 1.0 / (par->cutoff * par->cutoff));
  if (par->f_cap > 0.0 && g > par->f_cap) g = par->f_cap;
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
  double a = pair_coef(par, r2, d);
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

/* Keeps the closer of two candidate closest pairs (ties: lower node). */
static void stats_merge(mem_pairs_stats_t *into,
                        const mem_pairs_stats_t *from) {
  into->npairs += from->npairs;
  if (from->min_dist < into->min_dist ||
      (from->min_dist == into->min_dist && from->min_node[0] >= 0 &&
       (into->min_node[0] < 0 || from->min_node[0] < into->min_node[0]))) {
    into->min_dist = from->min_dist;
    into->min_cell[0] = from->min_cell[0];
    into->min_cell[1] = from->min_cell[1];
    into->min_node[0] = from->min_node[0];
    into->min_node[1] = from->min_node[1];
  }
}

/* All pairs found from the grid cells of layer iz (half stencil: neighbour
 * cells cc >= c only, so each unordered pair of grid cells once). */
static void pair_layer(const mem_pairs_t *p, int iz, double *f, double *s,
                       mem_pairs_stats_t *st, mem_pairs_stats_t *bad) {
  const mem_pairs_params_t *par = &p->par;
  const int nx = p->ng[0], ny = p->ng[1], nz = p->ng[2];
  const int *start = p->start;
  const double rc2 = par->cutoff * par->cutoff;
  const double Lx = par->box[0], Ly = par->box[1], Lz = par->box[2];
  const int px = par->periodic[0], py = par->periodic[1], pz = par->periodic[2];
  const double *sx = p->sx, *sy = p->sy, *sz = p->sz;
  const int *sidx = p->sidx, *scap = p->scap, *srun = p->srun;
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
        for (int a = start[c]; a < start[c + 1]; a++) {
          const double xa = sx[a], ya = sy[a], za = sz[a];
          const int ka = scap[a];
          const int b0 = (cc == c) ? a + 1 : start[cc];
          for (int b = b0; b < start[cc + 1]; b++) {
            if (scap[b] == ka) {
              b = srun[b] - 1;
              continue;
            }
            double rx = min_image(xa - sx[b], Lx, px);
            double ry = min_image(ya - sy[b], Ly, py);
            double rz = min_image(za - sz[b], Lz, pz);
            double r2 = rx * rx + ry * ry + rz * rz;
            if (r2 >= rc2) continue;
            apply_pair(par, sidx[a], sidx[b], ka, scap[b], rx, ry, rz, r2, f, s,
                       st, bad);
          }
        }
      }
    }
  }
}

/* Layers of z-slab phase ph (0, 1, 2) in order, written to out; returns
 * their number.  Layer iz writes forces only to nodes of layers iz and iz+1
 * (the half stencil has jz >= iz), and layer 0 of a periodic z also to layer
 * nz-1.  So the layers of one phase never write the same node:
 *   phase 0: even layers (without layer 0 if z is periodic),
 *   phase 1: odd layers,
 *   phase 2: layer 0 if z is periodic.
 * The serial loop runs the same phases, so forces are identical, bit for
 * bit, for any thread count. */
static int phase_layers(int ph, int nz, int pz, int *out) {
  int cnt = 0;
  if (ph == 2) {
    if (pz) out[cnt++] = 0;
    return cnt;
  }
  for (int iz = ph; iz < nz; iz += 2)
    if (!(pz && iz == 0)) out[cnt++] = iz;
  return cnt;
}

/* The pair loop: serial, or OpenMP over the layers of each phase with a
 * stresslet buffer per thread (capsules span many layers). */
static rc_status pairs_loop(mem_pairs_t *p, int ncell, double *f, double *s_int,
                            int nthr, mem_pairs_stats_t *st,
                            mem_pairs_stats_t *bad) {
  const int nz = p->ng[2], pz = p->par.periodic[2];
  if (p->layers == NULL) {
    p->layers = malloc((size_t)nz * sizeof *p->layers);
    if (p->layers == NULL)
      return rc_error(RC_ENOMEM, "mem_pairs: no memory for %d layers", nz);
  }
  int *layers = p->layers;
  if (nthr > (nz + 1) / 2) nthr = (nz + 1) / 2;
  if (nthr < 1) nthr = 1;
  if (nthr == 1) {
    for (int ph = 0; ph < 3; ph++) {
      int nl = phase_layers(ph, nz, pz, layers);
      for (int l = 0; l < nl; l++) pair_layer(p, layers[l], f, s_int, st, bad);
    }
    return RC_OK;
  }
  const size_t per = 9 * (size_t)ncell;
  if (s_int != NULL && p->tcap < per * (size_t)nthr) {
    free(p->tbuf);
    p->tcap = 0;
    p->tbuf = malloc(per * (size_t)nthr * sizeof(double));
    if (p->tbuf == NULL)
      return rc_error(RC_ENOMEM, "mem_pairs: no memory for %d x %zu stresslets",
                      nthr, per);
    p->tcap = per * (size_t)nthr;
  }
  if (p->tstat_cap < nthr) {
    free(p->tstat);
    p->tstat_cap = 0;
    p->tstat = malloc(2 * (size_t)nthr * sizeof *p->tstat);
    if (p->tstat == NULL)
      return rc_error(RC_ENOMEM, "mem_pairs: no memory for %d threads", nthr);
    p->tstat_cap = nthr;
  }
  double *tbuf = p->tbuf;
  mem_pairs_stats_t *tst = p->tstat, *tbad = p->tstat + nthr;
  int nl[3], *lay[3];
  lay[0] = layers;
  nl[0] = phase_layers(0, nz, pz, lay[0]);
  lay[1] = lay[0] + nl[0];
  nl[1] = phase_layers(1, nz, pz, lay[1]);
  lay[2] = lay[1] + nl[1];
  nl[2] = phase_layers(2, nz, pz, lay[2]);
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
    double *sb = s_int ? tbuf + per * (size_t)tid : NULL;
    if (sb)
      for (size_t q = 0; q < per; q++) sb[q] = 0.0;
    for (int ph = 0; ph < 3; ph++) {
      /* The implicit barrier at the end of each loop separates phases. */
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
      for (int l = 0; l < nl[ph]; l++)
        pair_layer(p, lay[ph][l], f, sb, &lst, &lbad);
    }
    tst[tid] = lst;
    tbad[tid] = lbad;
  }
  for (int t = 0; t < nthr; t++) {
    stats_merge(st, &tst[t]);
    stats_merge(bad, &tbad[t]);
  }
  if (s_int)
    for (size_t q = 0; q < per; q++) {
      double sum = 0.0;
      for (int t = 0; t < nthr; t++) sum += tbuf[per * (size_t)t + q];
      s_int[q] += sum;
    }
  return RC_OK;
}

static inline double image(double d, double L, int per) {
  return per ? d - L * floor(d / L + 0.5) : d;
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

/* Prefilter: a node can only have a partner if it lies inside the bounding
 * box, grown by the cutoff, of another capsule whose grown box overlaps its
 * own.  Only those nodes are binned; the result is the same as binning
 * all.  Boxes are taken in unwrapped coordinates per capsule, so this is
 * used only when every capsule is smaller than half the box (else all
 * nodes are candidates). */
static rc_status candidates(mem_pairs_t *p, int ncell, const int *off,
                            const double *x, int *all) {
  const mem_pairs_params_t *par = &p->par;
  const int base = off[0];
  const double g = par->cutoff;
  if (ncell > p->cbox_cap) {
    double *b = realloc(p->cbox, sizeof(double) * 6 * (size_t)ncell);
    if (!b) return rc_error(RC_ENOMEM, "mem_pairs: out of memory");
    p->cbox = b;
    p->cbox_cap = ncell;
  }
  *all = ncell > 4096; /* the O(ncell^2) box test would cost more */
  for (int k = 0; k < ncell && !*all; k++) {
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
      for (int l = k + 1; l < ncell; l++) {
        if (boxes_overlap(par, p->cbox + 6 * k, p->cbox + 6 * l, g)) tests += (size_t)(off[k + 1] - off[k] + off[l + 1] - off[l]);
      }
    *all = tests > 4 * n;
  }
  memset(cand, *all ? 1 : 0, n);
  if (*all) return RC_OK;
  for (int k = 0; k < ncell; k++)
    for (int l = k + 1; l < ncell; l++) {
      const double *bk = p->cbox + 6 * k, *bl = p->cbox + 6 * l;
      if (!boxes_overlap(par, bk, bl, g)) continue;
      for (int i = off[k]; i < off[k + 1]; i++)
        if (!cand[i - base] && in_grown_box(par, x + 3 * (size_t)i, bl, g)) cand[i - base] = 1;
      for (int i = off[l]; i < off[l + 1]; i++)
        if (!cand[i - base] && in_grown_box(par, x + 3 * (size_t)i, bk, g)) cand[i - base] = 1;
    }
  return RC_OK;
}

rc_status mem_pairs_compute(mem_pairs_t *p, int ncell, const int *off,
                            const double *x, double *f, double *s_int,
                            mem_pairs_stats_t *stats) {
  if (p == NULL)
    return rc_error(RC_EINPUT, "mem_pairs_compute: handle is NULL");
  mem_pairs_stats_t st, bad;
  stats_reset(&st);
  stats_reset(&bad);
  if (stats) *stats = st;
  RC_TRY(check_cells(ncell, off, x, f));
  if (ncell <= 1) return RC_OK;

  const mem_pairs_params_t *par = &p->par;
  const int base = off[0];
  const size_t n = (size_t)(off[ncell] - base);
  RC_TRY(reserve(p, n));
  int all = 1;
  RC_TRY(candidates(p, ncell, off, x, &all));
  const unsigned char *cand = p->cand;

  const int nx = p->ng[0], ny = p->ng[1];
  const size_t ncg = p->ncg;
  int *start = p->start, *cursor = p->cursor, *gcell = p->gcell;

  /* 1. Bin: count, prefix sum, stable scatter. */
  double inv_L[3], inv_w[3];
  for (int d = 0; d < 3; d++) {
    inv_L[d] = 1.0 / par->box[d];
    inv_w[d] = 1.0 / p->w[d];
  }
  double *wb = p->wbuf;
  for (size_t c = 0; c <= ncg; c++) start[c] = 0;
  for (int k = 0; k < ncell; k++) {
    for (int i = off[k]; i < off[k + 1]; i++) {
      const double *xi = x + 3 * (size_t)i;
      if (!(isfinite(xi[0]) && isfinite(xi[1]) && isfinite(xi[2])))
        return bad_position(k, i, off, x);
      if (!cand[i - base]) continue;
      int ic[3];
      double *wi = wb + 3 * (size_t)(i - base);
      for (int d = 0; d < 3; d++)
        wi[d] = bin_coord(xi[d], par->origin[d], par->box[d], inv_L[d],
                          inv_w[d], p->ng[d], par->periodic[d], &ic[d]);
      int c = ic[0] + nx * (ic[1] + ny * ic[2]);
      gcell[i - base] = c;
      start[c + 1]++;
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
   * grid cell the nodes of one capsule are contiguous: the pair loop skips
   * a whole run of same-capsule nodes at once (in a dense suspension most
   * neighbours of a node belong to its own capsule). */
  for (size_t c = 0; c < ncg; c++) {
    const int e = start[c + 1];
    for (int t = e - 1; t >= start[c]; t--)
      p->srun[t] =
          (t + 1 < e && p->scap[t + 1] == p->scap[t]) ? p->srun[t + 1] : t + 1;
  }

  /* 2.-3. Pairs. */
  int nthr = 1;
#ifdef _OPENMP
  nthr = par->nthreads > 0 ? par->nthreads : omp_get_max_threads();
#endif
  RC_TRY(pairs_loop(p, ncell, f, s_int, nthr, &st, &bad));
  if (stats) *stats = st;
  if (bad.npairs > 0) return too_close(&bad, off);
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
  if (bad.npairs > 0) return too_close(&bad, off);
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
  if (d < params->cutoff) *fmag = pair_coef(params, d * d, d) * d;
  return RC_OK;
}
