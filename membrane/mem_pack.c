/* The dry packer: seed, grow, polish, accept (see mem_pack.h).
 *
 * Why dry: with the immersed boundary a cell moves with an almost
 * divergence-free interpolated velocity, so it cannot gain volume except
 * by leakage; growing the cells in the fluid takes hours (packing.md §0).
 * Why a displacement cap and a stronger repulsion while growing: at
 * phi_bare ~ 0.75 the mean gap is about 1 l.u., the repulsion range, and
 * node-node forces alone hold at most ~3 kappa (r^-2 - rc^-2) across the
 * middle of a foreign triangle; a node that moves far in one iteration
 * could pass through one before any force stops it. */
#include "mem_pack.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mem_pack_faces.h"
#include "mem_pairs.h"
#include "mem_wall.h"
#include "rc_clock.h"
#include "rc_progress.h"

mem_pack_params_t mem_pack_params_default(void) {
  mem_pack_params_t p = {
      .box = {0, 0, 0},
      .walls = 1,
      .z_lo = -0.5,
      .z_hi = 0,
      .ncell = 1,
      .seed = 1,
      .s0 = 0.45,
      .stages = 40,
      .stage_iter = 600,
      .polish_iter = 3000,
      .polish_chunk = 250,
      .fold_deg = 150,
      .stage_ftol = 1e-4,
      .ftol = 1e-5,
      .dt_max = 0.3,
      .max_disp = 0.05,
      .pack_cutoff = 2.0,
      .pack_kappa = 0.002,
      .force_cap = 2.0,
      .face_range = 0,
      .face_from = 0.9,
      .cutoff = 1.0,
      .kappa_wall = 1e-2,
      .wall_gap = 0.5,
      .min_gap = 0.3,
      .vol_tol = 0.005,
      .area_tol = 0.01,
      .check_every = 5,
      .max_refine = 4,
      .quiet = 0,
  };
  return p;
}

/* The packer's state: all cells' nodes, forces and FIRE velocities. */
typedef struct {
  const mem_pack_params_t *p;
  const mem_moduli_t *k;
  int ncell, nper, nface;
  const int *tri;
  int *off;
  double *x, *f, *v;
  int nbatch, nthreads;
  size_t bstride;
  double *bwork; /* per thread: packed positions and forces of one batch */
  mem_pairs_t *pairs;
  mem_pack_faces_t *faces; /* node-triangle repulsion, or NULL */
  int faces_on;            /* it acts from scale face_from on */
  double seconds_faces;    /* spent in it */
  mem_wall_params_t wall;
  int use_wall;
  double box_volume;
} packer_t;

static void packer_free(packer_t *P) {
  free(P->off);
  free(P->x);
  free(P->f);
  free(P->v);
  free(P->bwork);
  mem_pairs_free(P->pairs);
  mem_pack_faces_free(P->faces);
}

static rc_status check_params(const mem_pack_params_t *p) {
  if (!(p->box[0] > 0 && p->box[1] > 0 && p->box[2] > 0))
    return rc_error(RC_EINPUT, "pack: the box %g x %g x %g must have positive sides", p->box[0],
                    p->box[1], p->box[2]);
  if (p->ncell < 1) return rc_error(RC_EINPUT, "pack: %d cells: at least one is needed", p->ncell);
  if (!(p->s0 > 0 && p->s0 <= 1)) return rc_error(RC_EINPUT, "pack: s0 = %g: allowed 0 < s0 <= 1", p->s0);
  if (p->stages < 1 || p->stage_iter < 1 || p->polish_iter < 0 || p->check_every < 1 ||
      p->polish_chunk < 1)
    return rc_error(RC_EINPUT, "pack: stages, stage_iter, check_every, polish_chunk must be >= 1");
  if (!(p->fold_deg > 0 && p->fold_deg < 180))
    return rc_error(RC_EINPUT, "pack: fold_deg %g: allowed 0 < fold_deg < 180", p->fold_deg);
  if (!(p->dt_max > 0 && p->max_disp > 0 && p->pack_cutoff > 0 && p->cutoff > 0))
    return rc_error(RC_EINPUT, "pack: dt_max, max_disp and the cutoffs must be > 0");
  if (p->walls && !(p->z_hi > p->z_lo))
    return rc_error(RC_EINPUT, "pack: wall planes z_lo %g, z_hi %g: need z_lo < z_hi", p->z_lo,
                    p->z_hi);
  return RC_OK;
}

static rc_status make_pairs(const packer_t *P, double cutoff, double kappa, mem_pairs_t **out) {
  *out = NULL;
  if (P->ncell < 2 || !(kappa > 0)) return RC_OK; /* one cell: no pair search */
  mem_pairs_params_t pp = mem_pairs_params_default();
  for (int a = 0; a < 3; a++) pp.box[a] = P->p->box[a];
  pp.periodic[2] = !P->p->walls;
  pp.origin[2] = P->p->walls ? P->p->z_lo : 0;
  pp.cutoff = cutoff;
  pp.kappa_int = kappa;
  pp.nthreads = 0;
  return mem_pairs_create(&pp, out);
}

static rc_status packer_init(packer_t *P, const mem_pack_params_t *p, const mem_mesh_t *tmpl,
                             const mem_moduli_t *k) {
  memset(P, 0, sizeof *P);
  P->p = p;
  P->k = k;
  P->ncell = p->ncell;
  P->nper = mem_mesh_nnodes(tmpl);
  P->nface = mem_mesh_nfaces(tmpl);
  P->tri = mem_mesh_triangles(tmpl);
  const size_t n3 = 3 * (size_t)P->ncell * (size_t)P->nper;
  P->off = malloc(sizeof(int) * (size_t)(P->ncell + 1));
  P->x = calloc(n3, sizeof(double));
  P->f = calloc(n3, sizeof(double));
  P->v = calloc(n3, sizeof(double));
  P->nbatch = (P->ncell + MEM_BATCH - 1) / MEM_BATCH;
  P->nthreads = omp_get_max_threads();
  P->bstride = 6 * MEM_BATCH * (size_t)P->nper + 3 * (size_t)P->nper;
  P->bwork = malloc(sizeof(double) * P->bstride * (size_t)P->nthreads);
  if (!P->off || !P->x || !P->f || !P->v || !P->bwork)
    return rc_error(RC_ENOMEM, "pack: cannot allocate %d cells of %d nodes", P->ncell, P->nper);
  for (int c = 0; c <= P->ncell; c++) P->off[c] = c * P->nper;
  P->box_volume = p->box[0] * p->box[1] * p->box[2];
  RC_TRY(make_pairs(P, p->pack_cutoff, p->pack_kappa, &P->pairs));
  if (P->ncell > 1 && p->face_range > 0 && p->pack_kappa > 0) {
    const mem_intersect_params_t g = mem_pack_intersect_params(p); /* the same box */
    RC_TRY(mem_pack_faces_create(P->ncell, P->nper, P->nface, P->tri, g.box, g.origin, g.periodic,
                                 p->face_range, p->pack_kappa, &P->faces));
  }
  if (p->walls && p->kappa_wall > 0) {
    /* the wall force acts from planes wall_gap/2 inside the walls, so a
     * node pressed against a wall stays at least ~wall_gap from it */
    P->wall = mem_wall_params_default();
    P->wall.z_lo = p->z_lo + 0.5 * p->wall_gap;
    P->wall.z_hi = p->z_hi - 0.5 * p->wall_gap;
    P->wall.kappa_wall = p->kappa_wall;
    RC_TRY(mem_wall_params_check(&P->wall));
    P->use_wall = 1;
  }
  return RC_OK;
}

/* All forces at the packer's positions on reference mesh m: membrane
 * forces of batches of MEM_BATCH cells in the SIMD layout (the last batch
 * padded with copies of its last cell), each node's capped at `cap` (if
 * > 0), then repulsion.  *fmax: max |F_i|. */
static rc_status pack_forces(packer_t *P, const mem_mesh_t *m, double cap, double *fmax) {
  mem_pairs_t *pairs = P->pairs;
  rc_status st = RC_OK;
  const int nper = P->nper;
#pragma omp parallel for schedule(dynamic) if (P->nbatch > 1)
  for (int b = 0; b < P->nbatch; b++) {
    const int t = omp_get_thread_num();
    double *xb = P->bwork + P->bstride * (size_t)t, *fb = xb + 3 * MEM_BATCH * (size_t)nper;
    double *scratch = fb + 3 * MEM_BATCH * (size_t)nper;
    const int k0 = b * MEM_BATCH, used = P->ncell - k0 < MEM_BATCH ? P->ncell - k0 : MEM_BATCH;
    const double *xs[MEM_BATCH];
    double *fs[MEM_BATCH];
    for (int j = 0; j < MEM_BATCH; j++) {
      const int c = k0 + (j < used ? j : used - 1);
      xs[j] = P->x + 3 * (size_t)P->off[c];
      fs[j] = j < used ? P->f + 3 * (size_t)P->off[c] : scratch;
    }
    mem_batch_pack(m, xs, xb);
    rc_status sb = mem_forces_batch(m, P->k, xb, fb, NULL);
    if (sb == RC_OK) mem_batch_unpack(m, fb, fs);
    if (sb != RC_OK) {
#pragma omp critical
      st = sb;
    }
  }
  RC_TRY(st);
  const long n = (long)P->ncell * nper;
  /* the membrane force on a node is capped where repulsion can always
   * stop it: below what three foreign nodes hold across the middle of
   * their triangle, so no growth transient pushes a node through */
  const double cap2 = cap * cap;
  if (cap > 0) {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; i++) {
      double *fi = P->f + 3 * i;
      const double q = fi[0] * fi[0] + fi[1] * fi[1] + fi[2] * fi[2];
      if (q > cap2) {
        const double sc = sqrt(cap2 / q);
        fi[0] *= sc;
        fi[1] *= sc;
        fi[2] *= sc;
      }
    }
  }
  if (pairs) RC_TRY(mem_pairs_compute(pairs, P->ncell, P->off, P->x, P->f, NULL, NULL));
  if (P->faces && P->faces_on) {
    const double t0 = rc_wtime();
    RC_TRY(mem_pack_faces_compute(P->faces, P->x, P->f, NULL));
    P->seconds_faces += rc_wtime() - t0;
  }
  if (P->use_wall) RC_TRY(mem_wall_compute(&P->wall, P->ncell, P->off, P->x, P->f, NULL, NULL));
  double f2 = 0;
#pragma omp parallel for schedule(static) reduction(max : f2)
  for (long i = 0; i < n; i++) {
    const double *fi = P->f + 3 * i;
    const double q = fi[0] * fi[0] + fi[1] * fi[1] + fi[2] * fi[2];
    if (!(q <= f2)) f2 = isnan(q) ? INFINITY : q; /* NaN makes it infinite */
  }
  *fmax = sqrt(f2);
  if (!isfinite(*fmax))
    return rc_error(RC_EUNSTABLE, "pack: a node force is not finite; lower [cells] pack_kappa or "
                    "raise stages");
  return RC_OK;
}

/* FIRE's adaptive state, kept across calls so that a relaxation can be
 * run in chunks (the polish checks folds between them) along the same
 * trajectory as in one go. */
typedef struct {
  double dt, alpha;
  int npos;
} fire_state_t;

static const double fire_alpha0 = 0.1;

/* A relaxation starts at rest with a short step. */
static void fire_start(packer_t *P, fire_state_t *fs) {
  memset(P->v, 0, sizeof(double) * 3 * (size_t)P->ncell * (size_t)P->nper);
  fs->dt = 0.1 * P->p->dt_max;
  fs->alpha = fire_alpha0;
  fs->npos = 0;
}

/* FIRE (Bitzek et al., PRL 97, 170201, 2006) with unit masses: at most
 * `iters` iterations from state fs, until max |F| < ftol.  Adds the
 * iterations run to *done. */
static rc_status fire(packer_t *P, const mem_mesh_t *m, double cap, int iters, double ftol,
                      fire_state_t *fs, long *done, double *fmax) {
  const double finc = 1.1, fdec = 0.5, falpha = 0.99;
  const int nmin = 5;
  const long n3 = 3L * P->ncell * P->nper;
  const double cap2 = P->p->max_disp * P->p->max_disp;
  double dt = fs->dt, alpha = fs->alpha;
  int npos = fs->npos;
  long it = 0;
  for (; it < iters; it++) {
    RC_TRY(pack_forces(P, m, cap, fmax));
    if (*fmax < ftol) break;
    double pw = 0, v2 = 0, f2 = 0;
#pragma omp parallel for schedule(static) reduction(+ : pw, v2, f2)
    for (long i = 0; i < n3; i++) {
      pw += P->f[i] * P->v[i];
      v2 += P->v[i] * P->v[i];
      f2 += P->f[i] * P->f[i];
    }
    double mix_v = 1, mix_f = 0;
    if (pw > 0) {
      mix_v = 1 - alpha;
      mix_f = f2 > 0 ? alpha * sqrt(v2 / f2) : 0;
      if (++npos > nmin) {
        dt = fmin(dt * finc, P->p->dt_max);
        alpha *= falpha;
      }
    } else {
      mix_v = 0; /* uphill: stop, shorten the step, restart the mixing */
      dt *= fdec;
      alpha = fire_alpha0;
      npos = 0;
    }
    const long n = n3 / 3;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; i++) {
      double *vi = P->v + 3 * i, *xi = P->x + 3 * i;
      const double *fi = P->f + 3 * i;
      double d[3];
      for (int a = 0; a < 3; a++) {
        vi[a] = mix_v * vi[a] + mix_f * fi[a] + dt * fi[a];
        d[a] = dt * vi[a];
      }
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double sc = d2 > cap2 ? sqrt(cap2 / d2) : 1;
      for (int a = 0; a < 3; a++) xi[a] += sc * d[a];
    }
  }
  *done += it;
  fs->dt = dt;
  fs->alpha = alpha;
  fs->npos = npos;
  return RC_OK;
}

/* Uniform random rotation (Shoemake 1992), row-major. */
static void random_rotation(gsl_rng *g, double R[9]) {
  const double u1 = gsl_rng_uniform(g), u2 = 2 * M_PI * gsl_rng_uniform(g),
               u3 = 2 * M_PI * gsl_rng_uniform(g);
  const double a = sqrt(1 - u1), b = sqrt(u1);
  const double w = a * sin(u2), x = a * cos(u2), y = b * sin(u3), z = b * cos(u3);
  const double M[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                       2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                       2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  memcpy(R, M, sizeof M);
}

static double min_image(double d, double L, int periodic) {
  return periodic ? d - L * round(d / L) : d;
}

/* Can one full-size cell fit the box in some axis-aligned orientation?
 * Periodic sides need the extent plus the repulsion range (a cell must
 * not meet its own image), the wall gap the extent plus both wall gaps. */
static rc_status check_fits(const mem_pack_params_t *p, const double ext[3]) {
  static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const double gapz = p->walls ? p->z_hi - p->z_lo - 2 * p->wall_gap : p->box[2] - p->cutoff;
  for (int q = 0; q < 6; q++)
    if (ext[perm[q][0]] <= p->box[0] - p->cutoff && ext[perm[q][1]] <= p->box[1] - p->cutoff &&
        ext[perm[q][2]] <= gapz)
      return RC_OK;
  return rc_error(RC_EINPUT,
                  "pack: the box %g x %g x %g is too small for one cell (extents %.3g x %.3g x "
                  "%.3g l.u., plus %.3g l.u. to its periodic image and %.3g to each wall)",
                  p->box[0], p->box[1], p->box[2], ext[0], ext[1], ext[2], p->cutoff,
                  p->walls ? p->wall_gap : 0.0);
}

/* Random sequential addition of bounding spheres of radius s0 r_max +
 * 0.5 (minimum image in x, y), each cell a randomly rotated copy of the
 * centred template scaled by s0. */
static rc_status seed_cells(packer_t *P, const double *shape, double rmax) {
  const mem_pack_params_t *p = P->p;
  const double R = p->s0 * rmax + 0.5;
  const double zmin = p->walls ? p->z_lo + p->wall_gap + R : 0,
               zmax = p->walls ? p->z_hi - p->wall_gap - R : p->box[2];
  if (zmax < zmin)
    return rc_error(RC_EINPUT, "pack: the wall gap %g is too small for a cell at scale %g (%.3g l.u.)",
                    p->z_hi - p->z_lo, p->s0, 2 * R);
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  if (!g) return rc_error(RC_ENOMEM, "out of memory");
  gsl_rng_set(g, p->seed);
  double *cen = malloc(sizeof(double) * 3 * (size_t)P->ncell);
  if (!cen) {
    gsl_rng_free(g);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  const long max_attempts = 1000000;
  long attempts = 0;
  rc_status st = RC_OK;
  for (int c = 0; c < P->ncell && st == RC_OK; c++) {
    for (;;) {
      if (++attempts > max_attempts) {
        st = rc_error(RC_EINPUT,
                      "pack: random seeding placed %d of %d cells in %ld attempts (bounding "
                      "spheres at scale %g fill %.3g of the box); lower the cell count or "
                      "[cells] pack_scale",
                      c, P->ncell, max_attempts, p->s0,
                      P->ncell * 4.0 / 3 * M_PI * R * R * R / P->box_volume);
        break;
      }
      const double q[3] = {gsl_rng_uniform(g) * p->box[0], gsl_rng_uniform(g) * p->box[1],
                           zmin + gsl_rng_uniform(g) * (zmax - zmin)};
      int ok = 1;
      for (int o = 0; o < c && ok; o++) {
        double d2 = 0;
        for (int a = 0; a < 3; a++) {
          const double d = min_image(q[a] - cen[3 * o + a], p->box[a], a < 2 || !p->walls);
          d2 += d * d;
        }
        ok = d2 >= 4 * R * R;
      }
      if (!ok) continue;
      memcpy(cen + 3 * c, q, sizeof q);
      double Rm[9];
      random_rotation(g, Rm);
      double *xc = P->x + 3 * (size_t)P->off[c];
      for (int i = 0; i < P->nper; i++)
        for (int a = 0; a < 3; a++) {
          double y = 0;
          for (int b = 0; b < 3; b++) y += Rm[3 * a + b] * shape[3 * i + b];
          xc[3 * i + a] = q[a] + p->s0 * y;
        }
      break;
    }
  }
  free(cen);
  gsl_rng_free(g);
  return st;
}

mem_intersect_params_t mem_pack_intersect_params(const mem_pack_params_t *p) {
  mem_intersect_params_t ip = mem_intersect_params_default();
  for (int a = 0; a < 3; a++) ip.box[a] = p->box[a];
  if (p->walls) ip.box[2] = p->z_hi - p->z_lo;
  ip.origin[2] = p->walls ? p->z_lo : 0;
  ip.periodic[2] = !p->walls;
  ip.walls = p->walls;
  ip.wall_gap = p->wall_gap;
  return ip;
}

static rc_status intersect(const packer_t *P, mem_intersect_report_t *rep) {
  const mem_intersect_params_t ip = mem_pack_intersect_params(P->p);
  return mem_intersect_cells(&ip, P->ncell, P->off, P->x, P->nface, P->tri, rep);
}

/* Volumes, areas and triangle sanity against the full-size template. */
static rc_status shape_errors(const packer_t *P, const mem_mesh_t *tmpl, mem_pack_report_t *r) {
  r->vol_err_max = r->area_err_max = 0;
  r->vol_err_cell = r->area_err_cell = -1;
  double vsum = 0;
  for (int c = 0; c < P->ncell; c++) {
    const double *xc = P->x + 3 * (size_t)P->off[c];
    mem_geometry_t g;
    RC_TRY(mem_mesh_geometry(tmpl, xc, &g));
    if (mem_mesh_check_state(tmpl, xc, P->p->fold_deg, c) != RC_OK)
      return rc_error(RC_EINPUT, "pack: acceptance failed: %s", rc_last_error());
    vsum += g.volume;
    const double ev = fabs(g.volume / mem_mesh_volume0(tmpl) - 1),
                 ea = fabs(g.area / mem_mesh_area0(tmpl) - 1);
    if (ev > r->vol_err_max) {
      r->vol_err_max = ev;
      r->vol_err_cell = c;
    }
    if (ea > r->area_err_max) {
      r->area_err_max = ea;
      r->area_err_cell = c;
    }
  }
  r->phi_bare = vsum / P->box_volume;
  return RC_OK;
}

static rc_status accept(const packer_t *P, const mem_pack_report_t *r) {
  const mem_pack_params_t *p = P->p;
  const mem_intersect_report_t *q = &r->isect;
  if (q->intersections > 0)
    return rc_error(RC_EINPUT,
                    "pack: acceptance failed: %ld triangle pairs of different cells intersect "
                    "(first: cell %d face %d with cell %d face %d); phi_bare %.4f may be out of "
                    "reach, or raise [cells] pack_stages",
                    q->intersections, q->tri_cell[0], q->tri_face[0], q->tri_cell[1],
                    q->tri_face[1], r->phi_bare);
  if (q->wall_violations > 0)
    return rc_error(RC_EINPUT,
                    "pack: acceptance failed: %ld nodes closer than %g l.u. to a wall (cell %d node "
                    "%d at %.3g)",
                    q->wall_violations, p->wall_gap, q->wall_cell, q->wall_node, q->min_wall_gap);
  if (q->min_gap < p->min_gap)
    return rc_error(RC_EINPUT,
                    "pack: acceptance failed: cells %d and %d come %.3g l.u. close (nodes %d, %d; "
                    "at least %g needed)",
                    q->gap_cell[0], q->gap_cell[1], q->min_gap, q->gap_node[0], q->gap_node[1],
                    p->min_gap);
  if (r->vol_err_max > p->vol_tol)
    return rc_error(RC_EINPUT,
                    "pack: acceptance failed: cell %d's volume is %.3g %% off its reference "
                    "(allowed %.3g %%); the packing is too dense for these moduli",
                    r->vol_err_cell, 100 * r->vol_err_max, 100 * p->vol_tol);
  if (r->area_err_max > p->area_tol)
    return rc_error(RC_EINPUT,
                    "pack: acceptance failed: cell %d's area is %.3g %% off its reference "
                    "(allowed %.3g %%)",
                    r->area_err_cell, 100 * r->area_err_max, 100 * p->area_tol);
  return RC_OK;
}

/* Cells whose membrane has folded or collapsed a triangle on mesh m
 * (mem_mesh_state_ok at p->fold_deg); *first: the lowest such cell. */
static long fold_scan(const packer_t *P, const mem_mesh_t *m, int *first) {
  long n = 0;
  int lo = P->ncell;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : n) reduction(min : lo)
  for (int c = 0; c < P->ncell; c++)
    if (!mem_mesh_state_ok(m, P->x + 3 * (size_t)P->off[c], P->p->fold_deg)) {
      n++;
      if (c < lo) lo = c;
    }
  *first = lo;
  return n;
}

/* The largest volume deficit 1 - V/V_ref over the cells, against mesh
 * m's reference volume: a cell the neighbours squash shows here first. */
static double worst_squash(const packer_t *P, const mem_mesh_t *m) {
  double w = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(max : w)
  for (int c = 0; c < P->ncell; c++) {
    mem_geometry_t g;
    if (mem_mesh_geometry(m, P->x + 3 * (size_t)P->off[c], &g) == RC_OK)
      w = fmax(w, 1 - g.volume / mem_mesh_volume0(m));
  }
  return w;
}

/* The membrane force cap while growing (and in the polish after an undo).
 * Without the node-triangle repulsion it is force_cap pack_kappa: what
 * three foreign nodes hold across the middle of their triangle.  With it
 * on, a face itself holds kappa (d^-2 - range^-2) at distance d, so a node
 * pushed by F stops where that balances F; the cap keeps that distance at
 * 2 max_disp or more, so one step of at most max_disp never crosses the
 * face.  The larger cap lets a squeezed cell keep its volume: at r = 6,
 * phi_bare 0.695, the fixed cap left cells 45 % below it (docs/dense.md). */
static double growth_cap(const packer_t *P) {
  const mem_pack_params_t *p = P->p;
  const double fixed = p->force_cap * p->pack_kappa;
  if (!(P->faces && P->faces_on) || !(p->force_cap > 0)) return fixed;
  const double d = 2 * p->max_disp;
  const double held = p->pack_kappa * (1 / (d * d) - 1 / (p->face_range * p->face_range));
  return held > fixed ? held : fixed;
}

/* A copy of the current nodes: the last clean state to undo to. */
static double *clean_copy(const packer_t *P, size_t *n3) {
  *n3 = 3 * (size_t)P->ncell * (size_t)P->nper;
  double *good = malloc(sizeof(double) * *n3);
  if (good) memcpy(good, P->x, sizeof(double) * *n3);
  return good;
}

static rc_status grow(packer_t *P, const mem_mesh_t *tmpl, mem_pack_report_t *r) {
  const mem_pack_params_t *p = P->p;
  size_t n3;
  double *good = clean_copy(P, &n3);
  if (!good) return rc_error(RC_ENOMEM, "out of memory");
  const double s3_0 = p->s0 * p->s0 * p->s0;
  double s3 = s3_0, s3_good = s3_0, ds3 = (1 - s3_0) / p->stages;
  int since_check = 0;
  rc_progress_t prog;
  rc_progress_start(&prog, p->stages + 1, p->quiet);
  rc_status st = RC_OK;
  while (st == RC_OK && s3 < 1) {
    s3 = fmin(1.0, s3 + ds3);
    if (1 - s3 < 1e-12) s3 = 1;
    const double s = cbrt(s3);
    P->faces_on = s >= p->face_from;
    mem_mesh_t *m = NULL;
    st = mem_mesh_scaled_copy(tmpl, s, &m);
    double fmax = 0;
    fire_state_t fs;
    fire_start(P, &fs);
    if (st == RC_OK)
      st = fire(P, m, growth_cap(P), p->stage_iter, p->stage_ftol, &fs,
                &r->iterations, &fmax);
    if (st != RC_OK) {
      mem_mesh_free(m);
      break;
    }
    r->stages_done++;
    char what[160];
    snprintf(what, sizeof what,
             "pack: grow  scale %.3f  phi_bare %.3f  iterations %ld  max|F| %.1e  squash %.1f %%",
             s, s3 * P->ncell * mem_mesh_volume0(tmpl) / P->box_volume, r->iterations, fmax,
             100 * worst_squash(P, m));
    rc_progress_update_text(&prog, (long)((s3 - s3_0) / (1 - s3_0) * p->stages), what);
    if (++since_check < p->check_every && s3 < 1) {
      mem_mesh_free(m);
      continue;
    }
    since_check = 0;
    const double t0 = rc_wtime();
    mem_intersect_report_t q;
    st = intersect(P, &q);
    int fold_cell = -1;
    const long folds = st == RC_OK ? fold_scan(P, m, &fold_cell) : 0;
    mem_mesh_free(m);
    r->seconds_check += rc_wtime() - t0;
    if (st != RC_OK) break;
    if (q.intersections == 0 && folds == 0) {
      memcpy(good, P->x, sizeof(double) * n3);
      s3_good = s3;
      continue;
    }
    /* undo to the last clean state; the rest of the way in half steps */
    r->fold_undos += folds > 0;
    if (++r->refinements > p->max_refine) {
      if (q.intersections > 0)
        st = rc_error(RC_EINPUT,
                      "pack: phi_bare %.4f cannot be reached: cells still intersect at scale "
                      "%.3f after %d refinements of the growth schedule (%ld triangle pairs); "
                      "lower the volume fraction",
                      P->ncell * mem_mesh_volume0(tmpl) / P->box_volume, s, p->max_refine,
                      q.intersections);
      else
        st = rc_error(RC_EINPUT,
                      "pack: phi_bare %.4f cannot be reached: membranes still fold at scale "
                      "%.3f after %d refinements of the growth schedule (%ld cells, first cell "
                      "%d); lower the volume fraction or raise [cells] pack_stiffen",
                      P->ncell * mem_mesh_volume0(tmpl) / P->box_volume, s, p->max_refine, folds,
                      fold_cell);
      break;
    }
    if (!p->quiet && !rc_progress_quiet()) {
      if (q.intersections > 0)
        fprintf(stderr, "\npack: %ld triangle pairs intersect at scale %.3f (cells %d, %d); undone "
                "to scale %.3f, the rest in half steps (refinement %d of %d)\n",
                q.intersections, s, q.tri_cell[0], q.tri_cell[1], cbrt(s3_good), r->refinements,
                p->max_refine);
      else
        fprintf(stderr, "\npack: %ld membranes folded at scale %.3f (first cell %d); undone to "
                "scale %.3f, the rest in half steps (refinement %d of %d)\n",
                folds, s, fold_cell, cbrt(s3_good), r->refinements, p->max_refine);
    }
    memcpy(P->x, good, sizeof(double) * n3);
    s3 = s3_good;
    ds3 *= 0.5;
  }
  rc_progress_end(&prog);
  free(good);
  return st;
}

/* The polish at full size, without the growth's force cap, in chunks of
 * polish_chunk iterations along one FIRE trajectory.  A chunk that folds
 * a membrane or makes cells intersect (the exact test) is undone: the
 * uncapped area and volume forces (kappa_A, kappa_V ~ 1) can crease a
 * soft (small kappa_s), squeezed cell in a few iterations, and uncapped
 * stiff (pack_stiffen) membranes push nodes through their neighbours'
 * triangles where no node-triangle repulsion stops them (r = 6, phi_bare
 * 0.695: 17 079 intersecting pairs after 3000 iterations); neither relaxes
 * back.
 * After the first fold the rest runs with the cap; after a second, the
 * last clean state is kept and acceptance judges it. */
static rc_status polish(packer_t *P, const mem_mesh_t *tmpl, mem_pack_report_t *r) {
  const mem_pack_params_t *p = P->p;
  size_t n3;
  double *good = clean_copy(P, &n3);
  if (!good) return rc_error(RC_ENOMEM, "out of memory");
  fire_state_t fs;
  fire_start(P, &fs);
  double cap = 0;
  rc_status st = RC_OK;
  for (int left = p->polish_iter; st == RC_OK && left > 0;) {
    const int n = left < p->polish_chunk ? left : p->polish_chunk;
    const long before = r->iterations;
    st = fire(P, tmpl, cap, n, p->ftol, &fs, &r->iterations, &r->max_force);
    if (st != RC_OK) break;
    left -= n;
    int cell;
    const long folds = fold_scan(P, tmpl, &cell);
    const double t0 = rc_wtime();
    mem_intersect_report_t q;
    st = intersect(P, &q);
    r->seconds_check += rc_wtime() - t0;
    if (st != RC_OK) break;
    if (folds == 0 && q.intersections == 0) {
      memcpy(good, P->x, sizeof(double) * n3);
      if (r->iterations - before < n) break; /* converged */
      continue;
    }
    memcpy(P->x, good, sizeof(double) * n3);
    r->polish_undos++;
    if (!p->quiet && !rc_progress_quiet()) {
      if (folds)
        fprintf(stderr, "pack: polish folded cell %d; undone, %s\n", cell,
                cap > 0 ? "the last clean state kept" : "the rest with the force cap");
      else
        fprintf(stderr, "pack: polish made %ld triangle pairs intersect (cells %d, %d); undone, %s\n",
                q.intersections, q.tri_cell[0], q.tri_cell[1],
                cap > 0 ? "the last clean state kept" : "the rest with the force cap");
    }
    if (cap > 0) break;
    cap = growth_cap(P);
    fire_start(P, &fs);
  }
  free(good);
  return st;
}

rc_status mem_pack_run(const mem_pack_params_t *p, const mem_mesh_t *tmpl,
                       const mem_moduli_t *k, double *x, mem_pack_report_t *r) {
  memset(r, 0, sizeof *r);
  r->isect.min_gap = INFINITY;
  const double t_start = rc_wtime();
  RC_TRY(check_params(p));
  const int nper = mem_mesh_nnodes(tmpl);
  r->ncell = p->ncell;
  r->nper = nper;
  /* the centred template, its bounding radius and extents */
  const double *ref = mem_mesh_reference_positions(tmpl);
  double *shape = malloc(sizeof(double) * 3 * (size_t)nper);
  if (!shape) return rc_error(RC_ENOMEM, "out of memory");
  double mean[3] = {0, 0, 0}, rmax = 0, lo[3] = {INFINITY, INFINITY, INFINITY},
         hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < nper; i++)
    for (int a = 0; a < 3; a++) mean[a] += ref[3 * i + a] / nper;
  for (int i = 0; i < nper; i++) {
    double d2 = 0;
    for (int a = 0; a < 3; a++) {
      shape[3 * i + a] = ref[3 * i + a] - mean[a];
      d2 += shape[3 * i + a] * shape[3 * i + a];
      lo[a] = fmin(lo[a], shape[3 * i + a]);
      hi[a] = fmax(hi[a], shape[3 * i + a]);
    }
    rmax = fmax(rmax, sqrt(d2));
  }
  const double ext[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  packer_t P;
  rc_status st = check_fits(p, ext);
  if (st == RC_OK) st = packer_init(&P, p, tmpl, k);
  else memset(&P, 0, sizeof P);
  double t0 = rc_wtime();
  if (st == RC_OK) st = seed_cells(&P, shape, rmax);
  free(shape);
  r->seconds_seed = rc_wtime() - t0;
  t0 = rc_wtime();
  if (st == RC_OK) st = grow(&P, tmpl, r);
  r->seconds_grow = rc_wtime() - t0;
  t0 = rc_wtime();
  if (st == RC_OK) {
    P.faces_on = 1;
    st = polish(&P, tmpl, r);
    if (!p->quiet && !rc_progress_quiet()) fprintf(stderr, "pack: polish done, %ld iterations in all, max|F| %.2e\n",
                           r->iterations, r->max_force);
  }
  r->seconds_polish = rc_wtime() - t0;
  r->seconds_faces = P.seconds_faces;
  r->face_rebuilds = mem_pack_faces_rebuilds(P.faces);
  if (st == RC_OK) {
    t0 = rc_wtime();
    st = intersect(&P, &r->isect);
    r->seconds_check += rc_wtime() - t0;
  }
  if (st == RC_OK) st = shape_errors(&P, tmpl, r);
  if (st == RC_OK) {
    memcpy(x, P.x, sizeof(double) * 3 * (size_t)P.ncell * (size_t)nper);
    st = accept(&P, r);
    r->accepted = st == RC_OK;
  }
  packer_free(&P);
  r->seconds = rc_wtime() - t_start;
  return st;
}
