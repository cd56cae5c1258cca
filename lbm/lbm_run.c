/* Scene driver of the fluid (see lbm_run.h). */
#include "lbm_run.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "lbm.h"
#include "lbm_balance.h"
#include "lbm_bulk.h"
#include "lbm_scene.h"
#include "lbm_cells.h"
#include "lbm_derive.h"
#include "lbm_glue.h"
#include "lbm_snapshot.h"
#include "rc_clock.h"
#include "rc_h5.h"
#include "rc_output.h"
#include "rc_par.h"
#include "rc_progress.h"
#include "rc_provenance.h"
#include "rc_series.h"
#include "rc_stats.h"

typedef lbm_derived_t derived_t;

/* How the split axes were cut: [parallel] balance, and each axis's slab
 * work max / mean for those cuts and for even ones. */
typedef struct {
  int balanced;
  double imb[3], imb_even[3];
} cuts_note_t;

static void print_derived(const lbm_t *lb, const derived_t *d, int threads,
                          const cuts_note_t *cn) {
  const lbm_params_t *p = lbm_params(lb);
  printf("rheocap run: D3Q19 %s, lattice %d x %d x %d (%s), %d thread%s\n",
         p->collision == LBM_TRT ? "TRT" : "BGK", p->nx, p->ny, p->nz,
         p->walls ? "moving walls in z" : "periodic", threads, threads > 1 ? "s" : "");
  int dims[3];
  if (lbm_distributed(lb, dims)) {
    printf("  cut over %d MPI rank%s, process grid %d x %d x %d (threads per rank)\n",
           rc_par_size(), rc_par_size() > 1 ? "s" : "", dims[0], dims[1], dims[2]);
    for (int a = 0; a < 3; a++) {
      if (dims[a] == 1) continue;
      const int *cut = lbm_distributed_cuts(lb, a);
      printf("  %c cut at", "xyz"[a]);
      for (int r = 1; r < dims[a]; r++) printf(" %d", cut[r]);
      printf(" of %d", a == 0 ? p->nx : a == 1 ? p->ny : p->nz);
      if (cn->balanced)
        printf(" (balanced: fluid + membrane work per slab max/mean %.3f; even cuts %.3f)",
               cn->imb[a], cn->imb_even[a]);
      printf("\n");
    }
  }
  printf("  %-28s %12.6g  %s\n", "eta0 = (tau - 1/2)/3", d->eta0, "l.u.");
  printf("  %-28s %12.6g  %s\n", "shear rate 2u/nz", d->shear_rate, "1/step");
  printf("  %-28s %12.6g  %s\n", "wall speed u", d->wall_u, "l.u./step");
  if (p->force[0] != 0)
    printf("  %-28s %12.6g  %s\n", "body force x", p->force[0], "l.u.");
  printf("  %-28s %12.6g  %s\n", "Re = u_max nz / eta0", d->re, "");
  printf("  %-28s %12.6g  %s\n", "Mach = u_max / c_s", d->mach, "(limit 0.17)");
  printf("  %-28s %12.6g  %s\n", "strain per step", d->shear_rate, "");
  printf("  %-28s %12ld  %s\n", "steps", d->steps, "");
  printf("  %-28s %12ld  %s\n", "averaging from step", d->transient, "");
  fflush(stdout);
}

typedef struct {
  int velocity, density, cells_all, cells_final;
  long snap_every, ckpt_every;
  char dir[2048], h5[2100], xmf[2100], cxmf[2100], summary[2100], ckpt[2100];
} outputs_t;

static rc_status outputs_setup(const rc_scene_t *s, const lbm_run_opts_t *o,
                               outputs_t *out) {
  memset(out, 0, sizeof *out);
  const char *dir = o->outdir;
  if (!dir && rc_scene_has(s, "output", "dir")) RC_TRY(rc_scene_get_string(s, "output", "dir", &dir));
  if (!dir) dir = "out";
  snprintf(out->dir, sizeof out->dir, "%s", dir);
  if (rc_scene_has_section(s, "output")) {
    const char *fields;
    RC_TRY(rc_scene_get_string(s, "output", "fields", &fields));
    out->velocity = strstr(fields, "velocity") != NULL;
    out->density = strstr(fields, "density") != NULL;
    RC_TRY(rc_scene_get_int(s, "output", "snapshot_every", &out->snap_every));
    RC_TRY(rc_scene_get_int(s, "output", "checkpoint_every", &out->ckpt_every));
  }
  out->cells_final = 1;
  if (rc_scene_has(s, "output", "cells")) {
    const char *cs;
    RC_TRY(rc_scene_get_string(s, "output", "cells", &cs));
    out->cells_all = !strcmp(cs, "all");
    out->cells_final = strcmp(cs, "none") != 0;
  }
  RC_TRY(rc_mkdir_p(out->dir));
  rc_remove_stale_tmp(out->dir); /* what a killed run left half-written */
  RC_TRY(rc_path_join(out->h5, sizeof out->h5, out->dir, "run.h5"));
  RC_TRY(rc_path_join(out->xmf, sizeof out->xmf, out->dir, "run.xmf"));
  RC_TRY(rc_path_join(out->cxmf, sizeof out->cxmf, out->dir, "cells.xmf"));
  RC_TRY(rc_path_join(out->summary, sizeof out->summary, out->dir, "summary.json"));
  RC_TRY(rc_path_join(out->ckpt, sizeof out->ckpt, out->dir, "checkpoint.h5"));
  return RC_OK;
}

typedef struct {
  double mean, err;
} avg_t;

static avg_t average(const double *x, long n) {
  avg_t a;
  rc_block_average(x, n, 10, &a.mean, &a.err);
  return a;
}

static void add_avg(cJSON *o, const char *name, avg_t a) {
  char buf[96];
  rc_json_number_or_null(o, name, a.mean);
  snprintf(buf, sizeof buf, "%s_err", name);
  rc_json_number_or_null(o, buf, a.err);
}

/* Block average of one time-series column from row `first`. */
static avg_t column_avg(const rc_series_t *ts, const char *name, long first) {
  avg_t a = {NAN, NAN};
  const int col = rc_series_col(ts, name);
  const long n = ts->n - first;
  double *v = col >= 0 && n > 0 ? malloc(sizeof(double) * (size_t)n) : NULL;
  if (!v) return a;
  rc_series_column(ts, col, first, v);
  a = average(v, n);
  free(v);
  return a;
}

static void glue_summary(const lbm_glue_t *g, const rc_series_t *ts, long first, cJSON *root) {
  int nb, nt;
  lbm_glue_counts(g, &nb, &nt);
  cJSON *arr = cJSON_AddArrayToObject(root, "cells_glued");
  cJSON_AddItemToArray(arr, cJSON_CreateNumber(nb));
  cJSON_AddItemToArray(arr, cJSON_CreateNumber(nt));
  cJSON_AddNumberToObject(root, "glued_layer", lbm_glue_params(g)->layer);
  cJSON_AddNumberToObject(root, "glue_stiffness", lbm_glue_params(g)->stiffness);
  cJSON_AddNumberToObject(root, "glue_lag_max", lbm_glue_lag_max(g));
  add_avg(root, "sigma_xz_glue_top", column_avg(ts, "glue_xz_top", first));
  add_avg(root, "sigma_xz_glue_bottom", column_avg(ts, "glue_xz_bottom", first));
  cJSON *u = cJSON_GetObjectItem(root, "units");
  if (u) {
    cJSON_AddStringToObject(u, "cells_glued", "cells glued to the bottom and to the top wall");
    cJSON_AddStringToObject(u, "glue_lag_max",
                            "largest |C - (C0 + U_w t x)| of a glued cell over the run (l.u.)");
    cJSON_AddStringToObject(u, "sigma_xz_glue_top",
                            "the part of sigma_xz_top (and _bottom) the glue forces carry");
  }
}

/* eq_Ca with the bulk rate when glued (else the nominal one), and eq_Caeff
 * = eta_rel Ca with the matching viscosity. */
static void capillary_summary(cJSON *root, double nominal, int glued, avg_t rel,
                              const lbm_bulk_result_t *br) {
  const cJSON *cn = cJSON_GetObjectItem(root, "capillary_number");
  if (!cJSON_IsNumber(cn) || nominal == 0) return;
  const double ca0 = cn->valuedouble;
  double ca = ca0, ca_err = 0, eta = rel.mean, eta_err = rel.err;
  if (glued) {
    ca = ca0 * fabs(br->rate / nominal);
    ca_err = ca0 * fabs(br->rate_err / nominal);
    eta = br->eta_rel;
    eta_err = br->eta_rel_err;
  }
  rc_json_number_or_null(root, "ca", ca);
  rc_json_number_or_null(root, "ca_err", ca_err);
  rc_json_number_or_null(root, "ca_eff", eta * ca);
  rc_json_number_or_null(root, "ca_eff_err", fabs(eta * ca) * hypot(eta_err / eta, ca_err / ca));
  cJSON *u = cJSON_GetObjectItem(root, "units");
  if (u) {
    cJSON_AddStringToObject(u, "ca",
                            glued ? "eta0 shear_rate_bulk r / kappa_s (eq_Ca with the bulk rate)"
                                  : "eta0 shear_rate r / kappa_s (eq_Ca; = capillary_number)");
    cJSON_AddStringToObject(u, "ca_eff",
                            glued ? "eta_rel_bulk ca (eq_Caeff)" : "eta_rel ca (eq_Caeff)");
  }
}

static rc_status write_summary(const outputs_t *out, const rc_scene_t *s,
                               const lbm_run_opts_t *o, const lbm_t *lb,
                               const derived_t *d, const rc_series_t *ts,
                               long first, double seconds, int threads,
                               const double sig[9], double mass_drift, double pois_err,
                               const lbm_cells_t *cells, const lbm_glue_t *glue,
                               const lbm_bulk_t *bulk, const lbm_checkpoint_info_t *restart) {
  const long n = ts->n - first;
  double *top_s = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  double *bot_s = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  double *mid = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  if (!top_s || !bot_s || !mid) {
    free(top_s);
    free(bot_s);
    free(mid);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  rc_series_column(ts, rc_series_col(ts, "sigma_xz_top"), first, top_s);
  rc_series_column(ts, rc_series_col(ts, "sigma_xz_bottom"), first, bot_s);
  for (long i = 0; i < n; i++) mid[i] = 0.5 * (top_s[i] + bot_s[i]);
  const int walls = lbm_params(lb)->walls;
  avg_t wall = average(mid, n), top = average(top_s, n), bot = average(bot_s, n);
  free(mid);
  free(top_s);
  free(bot_s);
  if (!walls) wall.mean = wall.err = top.mean = top.err = bot.mean = bot.err = NAN;
  const double ref = d->eta0 * d->shear_rate;
  avg_t rel = {ref != 0 ? wall.mean / ref : NAN, ref != 0 ? wall.err / fabs(ref) : NAN};

  cJSON *root = cJSON_CreateObject();
  if (!root) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = rc_provenance_json(root, s, o->command_line);
  cJSON_AddNumberToObject(root, "steps", (double)lbm_time(lb));
  cJSON_AddNumberToObject(root, "wall_seconds", seconds);
  cJSON_AddNumberToObject(root, "mlups", (double)d->steps_run * lbm_nodes(lb) / seconds / 1e6);
  cJSON_AddNumberToObject(root, "steps_this_run", (double)d->steps_run);
  cJSON_AddNumberToObject(root, "threads", threads);
  int dims[3];
  if (lbm_distributed(lb, dims)) { /* how, not what: differs between runs that agree */
    cJSON *par = cJSON_AddObjectToObject(root, "parallel");
    cJSON_AddNumberToObject(par, "ranks", rc_par_size());
    cJSON *dv = cJSON_AddArrayToObject(par, "dims");
    for (int a = 0; a < 3; a++) cJSON_AddItemToArray(dv, cJSON_CreateNumber(dims[a]));
    cJSON *cv = cJSON_AddObjectToObject(par, "cuts"); /* the inner planes of each split axis */
    for (int a = 0; a < 3; a++) {
      if (dims[a] == 1) continue;
      const int *cut = lbm_distributed_cuts(lb, a);
      const char name[2] = {"xyz"[a], 0};
      cJSON *ca = cJSON_AddArrayToObject(cv, name);
      for (int r = 1; r < dims[a]; r++) cJSON_AddItemToArray(ca, cJSON_CreateNumber(cut[r]));
    }
    if (cells) { /* the far copies' refreshes, and the cells rank 0 moved */
      cJSON_AddNumberToObject(par, "cell_refreshes", (double)lbm_cells_refreshes(cells));
      cJSON_AddNumberToObject(par, "cells_kept_rank0", lbm_cells_kept_share(cells));
    }
  }
  if (restart) { /* the result is of two binaries when the commits differ */
    cJSON *r = cJSON_AddObjectToObject(root, "restarted_from");
    cJSON_AddStringToObject(r, "file", o->restart);
    cJSON_AddNumberToObject(r, "step", (double)restart->step);
    cJSON_AddStringToObject(r, "commit", restart->commit);
  }
  cJSON_AddNumberToObject(root, "shear_rate", d->shear_rate);
  cJSON_AddNumberToObject(root, "eta0", d->eta0);
  cJSON_AddNumberToObject(root, "reynolds", d->re);
  cJSON_AddNumberToObject(root, "mach", d->mach);
  cJSON_AddNumberToObject(root, "averaged_from_step", (double)d->transient);
  cJSON_AddNumberToObject(root, "samples_averaged", (double)n);
  add_avg(root, "sigma_xz_wall", wall);
  add_avg(root, "sigma_xz_top", top);
  add_avg(root, "sigma_xz_bottom", bot);
  add_avg(root, "eta_rel", rel);
  rc_json_number_or_null(root, "sigma_xz_fluid_final", sig[2]);
  rc_json_number_or_null(root, "mass_relative_drift", mass_drift);
  /* how close the run came to its guards' limits, over every step */
  cJSON *peaks = cJSON_AddObjectToObject(root, "guard_peaks");
  const char *const peak_col[2] = {"max_density_dev", "max_speed"};
  const double limit[2] = {lbm_params(lb)->max_density_dev, lbm_params(lb)->max_velocity};
  const char *const peak_name[2] = {"density_deviation", "speed"};
  for (int k = 0; k < 2; k++) {
    const int c = rc_series_col(ts, peak_col[k]);
    double m = 0;
    for (long i = 0; c >= 0 && i < ts->n; i++)
      if (rc_series_get(ts, i, c) > m) m = rc_series_get(ts, i, c);
    char lim[48];
    snprintf(lim, sizeof lim, "%s_limit", peak_name[k]);
    cJSON_AddNumberToObject(peaks, peak_name[k], m);
    cJSON_AddNumberToObject(peaks, lim, limit[k]);
  }
  if (isfinite(pois_err)) cJSON_AddNumberToObject(root, "poiseuille_l2_error", pois_err);
  cJSON *units = cJSON_AddObjectToObject(root, "units");
  cJSON_AddStringToObject(units, "all", "lattice units: dx = dt = rho0 = 1");
  cJSON_AddStringToObject(units, "sigma_xz_wall",
                          glue ? "mean of top and bottom wall tractions: momentum exchange plus "
                                 "the glue forces on the wall's glued cells (glue_xz_top/bottom "
                                 "in the time series), over nx ny"
                               : "mean of top and bottom wall tractions from momentum exchange");
  cJSON_AddStringToObject(units, "eta_rel", "sigma_xz_wall / (eta0 shear_rate)");
  cJSON_AddStringToObject(units, "_err", "standard error from 10-block averaging");
  cJSON_AddStringToObject(units, "guard_peaks",
                          "largest |rho - 1| and |u| (l.u.) over every step's sites, the "
                          "limits of the checks that stop a run beside them");
  if (isfinite(pois_err))
    cJSON_AddStringToObject(units, "poiseuille_l2_error",
                            "relative L2 distance of the final mean profile from the parabola");
  if (st == RC_OK && cells)
    st = lbm_cells_summary(cells, ts, first, d->eta0, d->shear_rate, rel.mean, rel.err, root);
  if (st == RC_OK && glue) glue_summary(glue, ts, first, root);
  lbm_bulk_result_t br = {NAN, NAN, NAN, NAN};
  if (st == RC_OK && bulk) {
    const cJSON *cr = cJSON_GetObjectItem(root, "cell_radius");
    lbm_bulk_input_t in = {d->eta0, d->shear_rate, cJSON_IsNumber(cr) ? cr->valuedouble : 0,
                           {0, 0}, wall.mean, wall.err, (double)lbm_params(lb)->nx *
                           lbm_params(lb)->ny};
    if (glue) lbm_glue_counts(glue, &in.glued[0], &in.glued[1]);
    st = lbm_bulk_summary(bulk, ts, first, &in, root, &br);
  }
  if (st == RC_OK && cells && bulk) capillary_summary(root, d->shear_rate, glue != NULL, rel, &br);
  if (st == RC_OK) st = rc_json_write_file(out->summary, root);
  if (st == RC_OK) {
    if (isfinite(pois_err)) printf("Poiseuille profile: relative L2 error %.4e\n", pois_err);
    if (isfinite(rel.mean))
      printf("eta_rel = %.6f +- %.2g  (wall stress %.6g, eta0 * shear rate %.6g)\n",
             rel.mean, rel.err, wall.mean, ref);
    const cJSON *es = cJSON_GetObjectItem(root, "eta_rel_stresslet");
    const cJSON *ee = cJSON_GetObjectItem(root, "eta_rel_stresslet_err");
    if (cJSON_IsNumber(es) && cJSON_IsNumber(ee))
      printf("eta_rel_stresslet = %.6f +- %.2g  (1 + particle stress / eta0 shear rate)\n",
             es->valuedouble, ee->valuedouble);
    if ((cells || glue) && isfinite(br.rate))
      printf("bulk shear rate = %.6g +- %.2g (nominal %.6g); eta_rel_bulk = %.6f +- %.2g\n",
             br.rate, br.rate_err, d->shear_rate, br.eta_rel, br.eta_rel_err);
    const cJSON *sb = cJSON_GetObjectItem(root, "sigma_xz_bulk");
    const cJSON *sbe = cJSON_GetObjectItem(root, "sigma_xz_bulk_err");
    if (cJSON_IsNumber(sb) && cJSON_IsNumber(sbe))
      printf("bulk stress = %.6g +- %.2g (fluid + free cells over the slab; walls + glue %.6g)\n",
             sb->valuedouble, sbe->valuedouble, wall.mean);
    printf("%ld steps in %.2f s, %.1f MLUPS\n", d->steps_run, seconds,
           (double)d->steps_run * lbm_nodes(lb) / seconds / 1e6);
    const int cx = cells && (out->cells_final || out->cells_all);
    printf("outputs: %s, %s%s%s%s%s\n", out->summary, out->h5,
           (out->velocity || out->density) ? ", " : "",
           (out->velocity || out->density) ? out->xmf : "", cx ? ", " : "", cx ? out->cxmf : "");
  }
  cJSON_Delete(root);
  return st;
}

/* Mean x-velocity across the gap, averaged over x and y. */
static double *profile_ux(const lbm_t *lb) {
  const lbm_params_t *p = lbm_params(lb);
  double *prof = calloc((size_t)p->nz, sizeof(double));
  /* collective on a decomposed lattice: every rank calls it */
  if (rc_par_agree(prof ? RC_OK : rc_error(RC_ENOMEM, "out of memory")) != RC_OK ||
      lbm_profile_ux(lb, prof) != RC_OK) {
    free(prof);
    return NULL;
  }
  return prof;
}

/* Relative L2 distance of the profile from the Poiseuille parabola
 * u(z) = F/(2 eta0) (z + 1/2)(nz - 1/2 - z), for walls at rest and a body
 * force; NaN otherwise. */
static double poiseuille_error(const lbm_t *lb, const double *prof) {
  const lbm_params_t *p = lbm_params(lb);
  if (!p->walls || p->wall_velocity != 0 || p->force[0] == 0) return NAN;
  const double eta = lbm_viscosity(lb);
  double num = 0, den = 0;
  for (int z = 0; z < p->nz; z++) {
    const double ua = p->force[0] / (2 * eta) * (z + 0.5) * (p->nz - 0.5 - z);
    num += (prof[z] - ua) * (prof[z] - ua);
    den += ua * ua;
  }
  return sqrt(num / den);
}

static rc_status write_h5_series(rc_h5_t *h, const rc_series_t *ts, const lbm_t *lb,
                                 const double *prof) {
  rc_status st = rc_series_write_h5(ts, h, "/timeseries");
  (void)lb;
  if (st == RC_OK)
    st = rc_h5_attr_string(h, "/timeseries", "description",
                           "each sample averages the steps since the previous one; "
                           "sigma_xz from momentum exchange on each wall; sp_MECH_ab: "
                           "particle stress -(1/V) sum f_a r_b per mechanism (l.u.)");
  /* final x-velocity profile across the gap */
  const size_t nz = (size_t)lbm_params(lb)->nz;
  if (st == RC_OK) st = rc_h5_write_double(h, "/profile/ux", 1, &nz, prof, 0);
  return st;
}

/* rho = 1 and the linear wall-driven profile u_x = -u + 2u (z + 1/2)/nz. */
static rc_status init_couette(lbm_t *lb) {
  const lbm_params_t *p = lbm_params(lb);
  const long n = lbm_nodes(lb);
  double *u = calloc(3 * (size_t)n, sizeof(double));
  if (!u) return rc_error(RC_ENOMEM, "out of memory");
  for (int z = 0; z < p->nz; z++) {
    const double ux = p->wall_velocity * (2 * (z + 0.5) / p->nz - 1);
    for (long k = (long)z * p->nx * p->ny; k < (long)(z + 1) * p->nx * p->ny; k++) u[3 * k] = ux;
  }
  rc_status st = lbm_init(lb, NULL, u);
  free(u);
  return st;
}

/* 1 if both paths name the same existing file. */
static int same_file(const char *a, const char *b) {
  struct stat sa, sb;
  return !stat(a, &sa) && !stat(b, &sb) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

static rc_status add_snapshot(long **snaps, int *n, int *cap, long t) {
  if (*n == *cap) {
    *cap = *cap ? 2 * *cap : 16;
    long *ns = realloc(*snaps, sizeof(long) * (size_t)*cap);
    if (!ns) return rc_error(RC_ENOMEM, "out of memory");
    *snaps = ns;
  }
  (*snaps)[(*n)++] = t;
  return RC_OK;
}

/* The note's figures, once the lattice has its cuts. */
static void note_cuts(const lbm_t *lb, double *const work[3], cuts_note_t *cn) {
  int dims[3];
  if (!cn->balanced || !lbm_distributed(lb, dims)) return;
  const lbm_params_t *p = lbm_params(lb);
  const int box[3] = {p->nx, p->ny, p->nz};
  for (int a = 0; a < 3; a++) {
    int *even = malloc(sizeof(int) * (size_t)(dims[a] + 1));
    if (!even) continue;
    const double site = (double)box[(a + 1) % 3] * box[(a + 2) % 3];
    lbm_balance_even_cuts(box[a], dims[a], even);
    cn->imb[a] = lbm_balance_imbalance(dims[a], work[a], site, lbm_distributed_cuts(lb, a));
    cn->imb_even[a] = lbm_balance_imbalance(dims[a], work[a], site, even);
    free(even);
  }
}

rc_status lbm_run_scene(const rc_scene_t *s, const lbm_run_opts_t *o) {
  lbm_params_t p;
  double rate;
  derived_t d;
  outputs_t out;
  RC_TRY(lbm_params_from_scene(s, &p, &rate));
  RC_TRY(lbm_derive(s, &p, rate, &d));
  lbm_cells_t *cells = NULL;
  RC_TRY(lbm_cells_create(s, &p, rate, d.eta0, &cells));
  /* glued wall layers: selected from the placed cells, before any step */
  lbm_glue_t *glue = NULL;
  rc_status sg = lbm_glue_from_scene(s, &p, cells, &glue);
  if (sg != RC_OK) {
    lbm_cells_free(cells);
    return sg;
  }
  if (glue) lbm_cells_set_glue(cells, glue);
  /* the averages are over the scene's moduli only */
  if (cells && lbm_cells_ramp_steps(cells) > d.transient) {
    const long ramp = lbm_cells_ramp_steps(cells);
    lbm_cells_free(cells);
    lbm_glue_free(glue);
    return rc_scene_key_error(s, "membrane", "ramp_strain",
                              "ends at step %ld, after the transient (step %ld): raise [run] "
                              "transient_strain or shorten the ramp", ramp, d.transient);
  }
  p.force_field = cells != NULL;
  /* the MPI build cuts the fluid over the ranks (also on one rank, so that
   * one rank and many give the same bits); the cells' state is replicated
   * on every rank, which spreads into and interpolates from its own sites
   * only (lbm_ibm_mpi.c) */
  p.distributed = rc_par_available();
  if (!p.distributed && p.dims[0] * p.dims[1] * p.dims[2] > 1) {
    lbm_cells_free(cells);
    lbm_glue_free(glue);
    return rc_scene_key_error(s, "parallel", "dims", "asks for %d ranks, but this build has no "
                              "MPI (scripts/build.sh --mpi)", p.dims[0] * p.dims[1] * p.dims[2]);
  }
  /* Held forces: every sample, the end of the transient and of the run
   * (and so every checkpoint) fall on steps where the forces are computed,
   * so each sample holds a stress evaluation and a restart needs no held
   * forces. */
  const long fe = cells ? lbm_cells_force_every(cells) : 1;
  if (fe > 1) {
    long given = 0; /* 0: the interval is derived, and rounded here */
    if (rc_scene_has_section(s, "output")) RC_TRY(rc_scene_get_int(s, "output", "every", &given));
    if (given > 0 && given % fe != 0) {
      lbm_cells_free(cells);
      lbm_glue_free(glue);
      return rc_scene_key_error(s, "output", "every",
                                "must be a multiple of [cells] force_every = %ld", fe);
    }
    d.every = (d.every + fe - 1) / fe * fe;
    d.transient = (d.transient + fe - 1) / fe * fe;
    d.steps = (d.steps + fe - 1) / fe * fe;
    if (d.transient >= d.steps) {
      lbm_cells_free(cells);
      lbm_glue_free(glue);
      return rc_scene_key_error(s, "cells", "force_every",
                                "= %ld leaves nothing to average after the transient", fe);
    }
  }
  rc_status st = outputs_setup(s, o, &out);
  double *work[3] = {NULL, NULL, NULL};
  cuts_note_t cuts = {0};
  if (st == RC_OK && cells) st = lbm_cells_balance(cells, s, &p, o->restart, work);
  cuts.balanced = work[0] != NULL;
  lbm_t *lb = NULL;
  lbm_bulk_t *bulk = NULL;
  if (st == RC_OK) st = lbm_create(&p, &lb);
  if (st == RC_OK) note_cuts(lb, work, &cuts);
  for (int a = 0; a < 3; a++) {
    free(work[a]);
    p.plane_work[a] = NULL; /* read by lbm_create only */
  }
  if (st == RC_OK) st = lbm_bulk_create(&p, &bulk);
  if (st == RC_OK && cells) st = lbm_cells_prepare(cells, lb);
  /* with glue the fluid starts with the wall-driven linear profile: from
   * rest the glued cells would be dragged through still fluid at the wall
   * speed, a lag of about 6 pi eta0 r u / K_g */
  if (st == RC_OK && glue && !o->restart) st = init_couette(lb);
  if (st != RC_OK) {
    lbm_bulk_free(bulk);
    lbm_free(lb);
    lbm_cells_free(cells);
    lbm_glue_free(glue);
    return st;
  }
  const int threads = lbm_threads(lb);

  /* time-series columns: the walls', the glue's, then the cells' */
  const int nglue = glue ? lbm_glue_ncolumns() : 0;
  const int nbase = 4 + nglue, ncell_cols = cells ? lbm_cells_ncolumns(cells) : 0;
  const int npeak = nbase + ncell_cols, ncol = npeak + 2; /* the guards' peaks last */
  const char **names = malloc(sizeof(char *) * (size_t)ncol);
  double *row = malloc(sizeof(double) * (size_t)ncol);
  rc_series_t ts = {0};
  if (!names || !row) st = rc_error(RC_ENOMEM, "out of memory");
  if (st == RC_OK) {
    names[0] = "step";
    names[1] = "strain";
    names[2] = "sigma_xz_top";
    names[3] = "sigma_xz_bottom";
    for (int i = 0; i < nglue; i++) names[4 + i] = lbm_glue_column(i);
    for (int i = 0; i < ncell_cols; i++) names[nbase + i] = lbm_cells_column(cells, i);
    names[npeak] = "max_density_dev";
    names[npeak + 1] = "max_speed";
    st = rc_series_init(&ts, ncol, names);
  }
  rc_h5_t *h = NULL;
  long *snaps = NULL, *csnaps = NULL;
  int nsnap = 0, snapcap = 0, ncsnap = 0, csnapcap = 0;
  long ckpt_step = -1;
  if (st == RC_OK) st = rc_h5_create(out.h5, &h);
  if (st == RC_OK) st = rc_provenance_h5(h, s, o->command_line);
  if (st == RC_OK && cells) st = lbm_cells_topology(cells, h);
  long first_avg = -1;
  lbm_checkpoint_info_t rinfo = {0, 0, ""};
  /* the restart read is collective: every rank enters it or none */
  if (o->restart) st = rc_par_agree(st);
  if (st == RC_OK && o->restart) {
    st = lbm_checkpoint_read(lb, o->restart, s, &ts, cells, bulk, &rinfo);
    /* continuing in place: the file restarted from is the last good one */
    if (st == RC_OK && same_file(o->restart, out.ckpt)) ckpt_step = lbm_time(lb);
    /* at the last step: the run was killed while writing its results, and
     * the checkpoint holds all they are made of */
    if (st == RC_OK && lbm_time(lb) > d.steps)
      st = rc_error(RC_EINPUT, "%s: the checkpoint is at step %ld, the scene ends at step %ld; "
                    "ask for more [run] steps or strain", o->restart, lbm_time(lb), d.steps);
    for (long i = 0; st == RC_OK && i < ts.n && first_avg < 0; i++)
      if (rc_series_get(&ts, i, 0) > d.transient) first_avg = i;
  }
  /* after the checkpoint is known good: a refused one is one line */
  if (st == RC_OK) {
    print_derived(lb, &d, threads, &cuts);
    if (cells) lbm_cells_print(cells);
    lbm_glue_print(glue);
    if (o->restart && !o->quiet)
      printf("restarted from %s at step %ld\n", o->restart, lbm_time(lb));
  }
  /* set-up failed on one rank (rank 0's files): all stop before the steps */
  st = rc_par_agree(st);
  /* the drift is from step 0, also across restarts */
  const double m0 = o->restart && st == RC_OK ? rinfo.mass0 : lbm_mass(lb);
  const int restarted = o->restart && st == RC_OK; /* the restart file is a good state */
  rc_progress_t prog;
  rc_progress_start(&prog, d.steps, o->quiet);
  const double t0 = rc_wtime();
  const long t_start = lbm_time(lb);
  if (o->stop) o->stop->polled = 1; /* from here a signal stops at a sample */
  while (st == RC_OK && lbm_time(lb) < d.steps) {
    long chunk = d.every;
    if (lbm_time(lb) + chunk > d.steps) chunk = d.steps - lbm_time(lb);
    /* keep the transient boundary on a sample boundary */
    if (lbm_time(lb) < d.transient && lbm_time(lb) + chunk > d.transient)
      chunk = d.transient - lbm_time(lb);
    lbm_wall_reset(lb);
    if (cells)
      for (long k = 0; st == RC_OK && k < chunk; k++) st = lbm_cells_step(cells, lb);
    else
      st = lbm_step(lb, chunk);
    if (st == RC_OK && cells) st = lbm_cells_replicas_sync(cells, lbm_time(lb));
    if (st != RC_OK) break;
    double top[3], bot[3];
    long n;
    lbm_wall_momentum(lb, top, bot, &n);
    const double area = (double)p.nx * p.ny;
    const long t = lbm_time(lb);
    if (t > d.transient && first_avg < 0) first_avg = ts.n;
    row[0] = (double)t;
    row[1] = (double)t * fabs(rate);
    row[2] = -top[0] / (n * area);
    row[3] = bot[0] / (n * area);
    if (glue) { /* the glue forces are the walls' too (eq_wallstress) */
      st = lbm_glue_sample(glue, cells, area, row + 4);
      row[2] += row[5];
      row[3] += row[4];
    }
    if (st == RC_OK && cells) st = lbm_cells_sample(cells, row + nbase);
    if (st == RC_OK && bulk) st = lbm_bulk_sample(bulk, lb);
    if (st == RC_OK) st = lbm_peaks_take(lb, &row[npeak], &row[npeak + 1]);
    if (st == RC_OK) st = rc_series_append(&ts, row);
    const int final = t == d.steps;
    const int snap_now = final || (out.snap_every > 0 && t % out.snap_every < chunk);
    if (st == RC_OK && (out.velocity || out.density) && snap_now) {
      st = lbm_snapshot_write(lb, h, out.velocity, out.density);
      if (st == RC_OK) st = add_snapshot(&snaps, &nsnap, &snapcap, t);
    }
    if (st == RC_OK && cells && ((out.cells_all && snap_now) || (out.cells_final && final))) {
      st = lbm_cells_snapshot(cells, h, t);
      if (st == RC_OK) st = add_snapshot(&csnaps, &ncsnap, &csnapcap, t);
    }
    if (st == RC_OK && out.ckpt_every > 0 && (t % out.ckpt_every < chunk || final)) {
      st = lbm_checkpoint_write(lb, out.ckpt, s, &ts, cells, bulk, m0);
      if (st == RC_OK) ckpt_step = t;
    }
    /* a stop request: only at a sample, where a checkpoint restarts bitwise
     * (no partial sums or held forces in flight); a finished run finishes */
    /* every rank stops at the same sample, whichever got the signal */
    int stop_req = o->stop ? (int)o->stop->requested : 0;
    if (rc_par_max_int(&stop_req, 1) != RC_OK) stop_req = SIGTERM;
    if (st == RC_OK && stop_req && !final) {
      if (ckpt_step != t) st = lbm_checkpoint_write(lb, out.ckpt, s, &ts, cells, bulk, m0);
      if (st == RC_OK)
        st = rc_error(RC_ESTOPPED, "stopped by %s at step %ld of %ld; checkpoint: %s",
                      rc_stop_signal_name(stop_req), t, d.steps, out.ckpt);
      else
        st = rc_error(st, "stopped by %s, but the checkpoint could not be written: %s",
                      rc_stop_signal_name(stop_req), rc_last_error());
    }
    /* rank 0 writes the files: its failure is every rank's */
    st = rc_par_agree(st);
    const double el = rc_wtime() - t0;
    rc_progress_update(&prog, t, "MLUPS",
                       el > 0 ? (double)(t - t_start) * lbm_nodes(lb) / el / 1e6 : 0);
  }
  if (o->stop) o->stop->polled = 0; /* the final outputs are not interrupted cleanly */
  if (st == RC_OK && t_start == d.steps) { /* restarted at the end: the final snapshots */
    if (out.velocity || out.density) {
      st = lbm_snapshot_write(lb, h, out.velocity, out.density);
      if (st == RC_OK) st = add_snapshot(&snaps, &nsnap, &snapcap, d.steps);
    }
    if (st == RC_OK && cells && (out.cells_all || out.cells_final)) {
      st = lbm_cells_snapshot(cells, h, d.steps);
      if (st == RC_OK) st = add_snapshot(&csnaps, &ncsnap, &csnapcap, d.steps);
    }
  }
  st = rc_par_agree(st);
  rc_progress_end(&prog);
  const double seconds = rc_wtime() - t0;
  d.steps_run = lbm_time(lb) - t_start;
  /* a run that fails half way says what it leaves to restart from */
  if (st != RC_OK && st != RC_ESTOPPED && st != RC_EINPUT) {
    /* every rank found it, at the same step (the guards' decisions are
     * global): one line says so */
    if (rc_par_size() > 1)
      rc_error(st, "%s; all %d ranks stopped at this step", rc_last_error(), rc_par_size());
    if (ckpt_step >= 0)
      rc_error(st, "%s; last good checkpoint: %s (step %ld)", rc_last_error(), out.ckpt, ckpt_step);
    else if (restarted)
      rc_error(st, "%s; no checkpoint was written since the restart: the last good state is "
               "the restart file %s (step %ld)", rc_last_error(), o->restart, t_start);
    else
      rc_error(st, "%s; no checkpoint was written%s", rc_last_error(),
               out.ckpt_every > 0 ? "" : " (set [output] checkpoint_every)");
  }
  double *prof = st == RC_OK ? profile_ux(lb) : NULL;
  if (st == RC_OK && !prof) st = rc_error(RC_ENOMEM, "out of memory");
  /* the collective sums before rank 0 alone writes */
  double sig[9] = {0}, mass_end = NAN;
  if (st == RC_OK) {
    lbm_fluid_stress(lb, sig);
    mass_end = lbm_mass(lb);
  }
  if (st == RC_OK) st = write_h5_series(h, &ts, lb, prof);
  const long first = first_avg < 0 ? ts.n : first_avg;
  if (st == RC_OK && bulk) {
    char csv[2100];
    st = rc_path_join(csv, sizeof csv, out.dir, "profile.csv");
    if (st == RC_OK) st = lbm_bulk_write(bulk, ts.n, first, h, csv);
  }
  if (st == RC_OK) {
    st = rc_h5_commit(h);
    h = NULL;
  }
  if (st == RC_OK && nsnap > 0)
    st = lbm_snapshot_xdmf(lb, out.xmf, "run.h5", snaps, nsnap, out.velocity, out.density);
  if (st == RC_OK && ncsnap > 0)
    st = lbm_cells_xdmf(cells, out.cxmf, "run.h5", csnaps, ncsnap);
  if (st == RC_OK)
    st = write_summary(&out, s, o, lb, &d, &ts, first, seconds, threads, sig,
                       (mass_end - m0) / m0, poiseuille_error(lb, prof), cells, glue, bulk,
                       o->restart ? &rinfo : NULL);
  st = rc_par_agree(st);
  free(prof);
  rc_h5_abort(h);
  free(snaps);
  free(csnaps);
  free(names);
  free(row);
  rc_series_free(&ts);
  lbm_cells_free(cells);
  lbm_glue_free(glue);
  lbm_bulk_free(bulk);
  lbm_free(lb);
  return st;
}
