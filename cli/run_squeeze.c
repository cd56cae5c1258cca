/* `rheocap run` for scenes with a [squeeze] section: the fluid-free capsule
 * compression (mem_squeeze.h).  Writes DIR/summary.json (table, exponent,
 * resolved scene, version) and DIR/contact.csv (delta_r,dE with radius and
 * moduli as '#' comments, the format `rheocap fit contact` reads). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mem.h"
#include "mem_scene.h"
#include "rc_clock.h"
#include "rc_output.h"
#include "rc_par.h"
#include "rc_progress.h"
#include "rc_version.h"
#include "run.h"

static void progress_cb(int done, int total, void *ud) {
  rc_progress_t *p = ud;
  (void)total;
  double el = rc_wtime() - p->t0;
  rc_progress_update(p, done, "points/min", el > 0 ? 60.0 * done / el : 0);
}

static cJSON *table_json(const mem_squeeze_result_t *r) {
  cJSON *a = cJSON_CreateArray();
  for (int q = 0; q < r->npoints; q++) {
    const mem_squeeze_point_t *pt = r->pt + q;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "delta_r", pt->delta_r);
    cJSON_AddNumberToObject(o, "delta_r_nominal", pt->delta_r_nominal);
    cJSON_AddNumberToObject(o, "H", pt->H);
    cJSON_AddNumberToObject(o, "dE", pt->dE);
    for (int t = 0; t < MEM_NTERMS; t++) {
      char key[32];
      snprintf(key, sizeof key, "dE_%s", mem_term_name((mem_term)t));
      cJSON_AddNumberToObject(o, key, pt->e_term[t]);
    }
    /* d ln dE / d ln delta to the previous point: the local exponent. */
    double loc = NAN;
    if (q > 0 && pt->dE > 0 && pt[-1].dE > 0 && pt->delta_r > pt[-1].delta_r)
      loc = log(pt->dE / pt[-1].dE) / log(pt->delta_r / pt[-1].delta_r);
    if (isfinite(loc)) cJSON_AddNumberToObject(o, "local_exponent", loc);
    else cJSON_AddNullToObject(o, "local_exponent");
    cJSON_AddNumberToObject(o, "wall_energy", pt->wall_energy);
    cJSON_AddNumberToObject(o, "plate_force", pt->plate_force);
    cJSON_AddNumberToObject(o, "grad_max", pt->grad_max);
    cJSON_AddNumberToObject(o, "iterations", pt->iterations);
    cJSON_AddBoolToObject(o, "converged", pt->converged);
    cJSON_AddItemToArray(a, o);
  }
  return a;
}

static rc_status write_csv(const char *path, const rc_scene_t *s,
                           const mem_squeeze_result_t *r,
                           const mem_moduli_t *k, int nodes) {
  size_t cap = 4096 + 64 * (size_t)r->npoints;
  char *buf = malloc(cap);
  if (!buf) return rc_error(RC_ENOMEM, "out of memory");
  int len = snprintf(buf, cap,
                     "# rheocap %s (commit %s): capsule squeezed between two "
                     "plates, contact energy dE(delta/r), delta = r - H/2\n"
                     "# scene = %s\n"
                     "# radius = %.17g\n"
                     "# kappa_s = %.17g\n"
                     "# kappa_alpha = %.17g\n"
                     "# kappa_b = %.17g\n"
                     "# kappa_a = %.17g\n"
                     "# kappa_v = %.17g\n"
                     "# law = %s\n"
                     "# nodes = %d\n"
                     "# exponent = %.6g +- %.2g (delta/r <= fit window, "
                     "%d points)\n"
                     "# delta_r is measured from the minimised shape; dE in "
                     "lattice energy units\n"
                     "delta_r,dE\n",
                     RHEOCAP_VERSION, RHEOCAP_GIT_COMMIT, rc_scene_source(s),
                     r->radius, k->kappa_s, k->kappa_alpha, k->kappa_b,
                     k->kappa_a, k->kappa_v,
                     k->law == MEM_LAW_SKALAK ? "skalak" : "neohookean", nodes,
                     r->exponent, r->exponent_err, r->fit_points);
  for (int q = 0; q < r->npoints && len < (int)cap; q++)
    len += snprintf(buf + len, cap - (size_t)len, "%.10g,%.10g\n",
                    r->pt[q].delta_r, r->pt[q].dE);
  rc_status st = rc_file_write_atomic(path, buf);
  free(buf);
  return st;
}

rc_status run_squeeze(rc_scene_t *s, const run_opts_t *o) {
  const char *dir = o->outdir;
  if (!dir && rc_scene_has(s, "output", "dir"))
    RC_TRY(rc_scene_get_string(s, "output", "dir", &dir));
  if (!dir) dir = "out";
  mem_moduli_t k;
  mem_squeeze_params_t sp;
  RC_TRY(mem_scene_moduli(s, &k));
  RC_TRY(mem_scene_squeeze(s, &sp));
  mem_mesh_t *m;
  RC_TRY(mem_scene_mesh(s, 0, &m));
  /* Under MPI every rank runs the whole sequence (each separation starts
   * from the previous one's shape, so it does not divide), and rank 0
   * alone writes: the same files for any rank count.  A fluid-free scene
   * of seconds has no lattice to cut. */
  const int is_root = rc_par_is_root();
  rc_status st = is_root ? rc_mkdir_p(dir) : RC_OK;
  rc_progress_t prog;
  rc_progress_start(&prog, sp.points, o->quiet);
  mem_squeeze_result_t res;
  memset(&res, 0, sizeof res);
  if (st == RC_OK) st = mem_squeeze_run(m, &k, &sp, progress_cb, &prog, &res);
  rc_progress_end(&prog);
  char path[4200];
  if (st == RC_OK) st = rc_path_join(path, sizeof path, dir, "contact.csv");
  if (st == RC_OK && is_root) st = write_csv(path, s, &res, &k, mem_mesh_nnodes(m));
  if (st == RC_OK && is_root) {
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "scene_kind", "squeeze");
    cJSON_AddStringToObject(root, "version", RHEOCAP_VERSION);
    cJSON_AddStringToObject(root, "commit", RHEOCAP_GIT_COMMIT);
    cJSON_AddStringToObject(root, "scene_file", rc_scene_source(s));
    char *ini = rc_scene_resolved_ini(s);
    cJSON_AddStringToObject(root, "scene", ini ? ini : "");
    free(ini);
    cJSON_AddNumberToObject(root, "radius", res.radius);
    cJSON_AddNumberToObject(root, "nodes", mem_mesh_nnodes(m));
    cJSON_AddNumberToObject(root, "faces", mem_mesh_nfaces(m));
    cJSON_AddNumberToObject(root, "kappa_b_over_kappa_s",
                            k.kappa_s > 0 ? k.kappa_b / k.kappa_s : NAN);
    cJSON_AddNumberToObject(root, "exponent", res.exponent);
    cJSON_AddNumberToObject(root, "exponent_err", res.exponent_err);
    cJSON_AddNumberToObject(root, "prefactor", res.prefactor);
    cJSON_AddNumberToObject(root, "fit_points", res.fit_points);
    cJSON_AddNumberToObject(root, "fit_max", sp.fit_max);
    cJSON_AddStringToObject(root, "fit",
                            "least squares of ln dE on ln(delta_r) over "
                            "delta_r_nominal <= fit_max; exponent_err is the "
                            "standard error of the slope");
    cJSON_AddStringToObject(
        root, "convergence",
        sp.minimizer == MEM_MIN_CG ? "GSL conjugate_fr until max nodal force "
                                     "< gtol * kappa_s * mean edge"
                                   : "GSL vector_bfgs2 until max nodal force "
                                     "< gtol * kappa_s * mean edge");
    int all = 1;
    for (int q = 0; q < res.npoints; q++) all &= res.pt[q].converged;
    cJSON_AddBoolToObject(root, "converged", all);
    cJSON_AddNumberToObject(root, "wall_seconds", res.seconds);
    cJSON_AddItemToObject(root, "table", table_json(&res));
    st = rc_path_join(path, sizeof path, dir, "summary.json");
    if (st == RC_OK) st = rc_json_write_file(path, root);
    cJSON_Delete(root);
    if (!o->quiet && st == RC_OK)
      fprintf(stderr, "squeeze: exponent x = %.3f +- %.3f over %d points "
              "(delta/r <= %g)%s; %s/summary.json, %s/contact.csv (%.1f s)\n",
              res.exponent, res.exponent_err, res.fit_points, sp.fit_max,
              all ? "" : " [NOT all converged]", dir, dir, res.seconds);
  }
  mem_squeeze_result_free(&res);
  mem_mesh_free(m);
  return rc_par_agree(st); /* rank 0's write failures are every rank's */
}
