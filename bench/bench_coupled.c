/* rheocap bench coupled: one coupled LB-IBM-membrane step against the
 * fluid-only step, in the same run.  A 96^3 box with moving walls and
 * red blood cells (Evans-Fung, 812 nodes, r = 9) at volume fraction 0.3,
 * placed on a lattice without overlap; each phase of the step is timed.
 * Last line: coupled_ratio <time per coupled step / fluid-only step>. */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "bench_util.h"
#include "lbm.h"
#include "lbm_cells.h"
#include "lbm_scene.h"
#include "mem_scene.h"
#include "rc_clock.h"

static const char *scene_fmt =
    "[box]\nnx = %d\nny = %d\nnz = %d\n"
    "[fluid]\ntau = 1\n"
    "[walls]\nshear_rate = 1e-4\n"
    "[capsule]\nshape = rbc\nradius = %g\nsubdivision = 9\n"
    "[membrane]\ncapillary_number = 0.1\n"
    "[cells]\nvolume_fraction = %g\nplacement = lattice\naxis = z\nkappa_int = 0.001\n"
    "force_every = %ld\n";

/* Times `steps` coupled steps of the scene `text` against the fluid-only
 * step of the same box (text NULL: the scene file `source`; sets: --set
 * style overrides); every line starts with `name`. */
int bench_coupled_scene(const char *name, const char *source, const char *text,
                        const char *const *sets, int nsets, long steps, int distributed,
                        double *ms) {
  rc_scene_t *s = NULL;
  rc_status st = rc_scene_create(&s);
  int nk;
  const rc_key_spec *k = lbm_scene_specs(&nk);
  if (st == RC_OK) st = rc_scene_add_specs(s, k, nk);
  if (st == RC_OK) st = lbm_cells_add_specs(s);
  k = mem_scene_specs(&nk);
  if (st == RC_OK) st = rc_scene_add_specs(s, k, nk);
  if (st == RC_OK) st = text ? rc_scene_read_string(s, source, text) : rc_scene_read_file(s, source);
  for (int i = 0; st == RC_OK && i < nsets; i++) st = rc_scene_set(s, sets[i]);
  if (st == RC_OK) st = rc_scene_resolve(s);
  lbm_params_t p;
  double rate = 0;
  if (st == RC_OK) st = lbm_params_from_scene(s, &p, &rate);
  p.distributed = distributed;
  lbm_cells_t *cells = NULL;
  if (st == RC_OK) st = lbm_cells_create(s, &p, rate, (p.tau - 0.5) / 3, &cells);
  /* under MPI both lattices are cut as `rheocap run` cuts the scene */
  double *work[3] = {NULL, NULL, NULL};
  if (st == RC_OK && cells) st = lbm_cells_balance(cells, s, &p, NULL, work);
  lbm_t *fluid = NULL;
  lbm_t *coupled = NULL;
  if (st == RC_OK) st = lbm_create(&p, &fluid); /* fluid only: no force field */
  p.force_field = 1;
  if (st == RC_OK) st = lbm_create(&p, &coupled);
  for (int a = 0; a < 3; a++) {
    free(work[a]);
    p.plane_work[a] = NULL; /* read by lbm_create only */
  }
  if (st != RC_OK) {
    fprintf(stderr, "rheocap bench %s: %s\n", name, rc_last_error());
    lbm_cells_free(cells);
    lbm_free(fluid);
    rc_scene_free(s);
    return rc_status_exit_code(st);
  }
  printf("%s_box %d %d %d\n", name, p.nx, p.ny, p.nz);
  printf("%s_threads %d\n", name, omp_get_max_threads());
  printf("%s_force_every %ld\n", name, lbm_cells_force_every(cells));
  printf("%s_cells %d\n", name, lbm_cells_count(cells));
  printf("%s_membrane_nodes %d\n", name, lbm_cells_nodes(cells));
  printf("%s_volume_fraction %.4f\n", name, lbm_cells_volume_fraction(cells));
  const double tf = bench_fluid_time(fluid, steps, 3, NULL) / (double)steps;
  for (int i = 0; i < 2 && st == RC_OK; i++) st = lbm_cells_step(cells, coupled); /* warm-up */
  double before[LBM_CELLS_NPHASES], after[LBM_CELLS_NPHASES];
  double cbefore[LBM_CELLS_NPHASES], cafter[LBM_CELLS_NPHASES];
  lbm_cells_timings(cells, before);
  lbm_cells_cpu_timings(cells, cbefore);
  const double t0 = rc_wtime();
  for (long i = 0; i < steps && st == RC_OK; i++) st = lbm_cells_step(cells, coupled);
  const double tc = (rc_wtime() - t0) / (double)steps;
  lbm_cells_timings(cells, after);
  lbm_cells_cpu_timings(cells, cafter);
  if (st != RC_OK) fprintf(stderr, "rheocap bench %s: %s\n", name, rc_last_error());
  printf("fluid_only_ms_per_step %.3f\n", 1e3 * tf);
  printf("fluid_only_mlups %.1f\n", (double)lbm_nodes(fluid) / tf / 1e6);
  for (int ph = 0; ph < LBM_CELLS_NPHASES; ph++)
    printf("%s_%s_ms_per_step %.3f\n", name, lbm_cells_phase_name(ph),
           1e3 * (after[ph] - before[ph]) / (double)steps);
  /* CPU time: the work a phase does, whatever else holds the cores */
  for (int ph = 0; ph < LBM_CELLS_NPHASES; ph++)
    printf("%s_%s_cpu_ms_per_step %.3f\n", name, lbm_cells_phase_name(ph),
           1e3 * (cafter[ph] - cbefore[ph]) / (double)steps);
  double share_f, share_s;
  lbm_cells_rank_work(cells, &share_f, &share_s);
  /* the work that divides, counted (not timed): the cells whose forces
   * this rank computes, the nodes within its reach */
  printf("%s_forces_share %.4f\n", name, share_f);
  printf("%s_spread_share %.4f\n", name, share_s);
  double sent = 0, gather = 0;
  if (lbm_cells_force_traffic(cells, &sent, &gather) == RC_OK && gather > 0) {
    /* the forces all ranks send: routed, against an allgather's */
    printf("%s_force_doubles_sent_per_step %.0f\n", name, sent);
    printf("%s_force_doubles_allgather_per_step %.0f\n", name, gather);
  }
  double usent = 0, umerge = 0, every = 0;
  if (lbm_cells_velocity_traffic(cells, &usent, &umerge, &every) == RC_OK && umerge > 0) {
    /* the velocities all ranks send: routed to the ranks that keep each
     * cell, against an allreduce of the whole array */
    printf("%s_velocity_doubles_sent_per_step %.0f\n", name, usent);
    printf("%s_velocity_doubles_allreduce_per_step %.0f\n", name, umerge);
    printf("%s_kept_share %.4f\n", name, lbm_cells_kept_share(cells));
    printf("%s_steps_per_refresh %.1f\n", name, every);
  }
  printf("%s_ms_per_step %.3f\n", name, 1e3 * tc);
  if (ms) *ms = 1e3 * tc;
  printf("%s_ratio %.3f\n", name, tc / tf);
  lbm_cells_free(cells);
  lbm_free(coupled);
  lbm_free(fluid);
  rc_scene_free(s);
  return st == RC_OK ? 0 : rc_status_exit_code(st);
}

int bench_coupled(int argc, char **argv) {
  int n = 96;
  double phi = 0.3, radius = 9;
  long steps = 20, force_every = 1;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--size") && i + 1 < argc) n = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--phi") && i + 1 < argc) phi = atof(argv[++i]);
    else if (!strcmp(argv[i], "--radius") && i + 1 < argc) radius = atof(argv[++i]);
    else if (!strcmp(argv[i], "--steps") && i + 1 < argc) steps = atol(argv[++i]);
    else if (!strcmp(argv[i], "--force-every") && i + 1 < argc) force_every = atol(argv[++i]);
    else {
      printf("usage: rheocap bench coupled [--size N (96)] [--phi F (0.3)] [--radius R (9)]\n"
             "                             [--steps S (20)] [--force-every N (1)]\n"
             "Times the coupled step (membrane forces with their stresslets, pairs,\n"
             "spreading, fluid, interpolation, node update) against the fluid-only step of the\n"
             "same box.  --force-every N: membrane and repulsion forces every N steps\n"
             "([cells] force_every).  Last line: coupled_ratio <coupled / fluid-only time per step>.\n");
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  char text[2048];
  snprintf(text, sizeof text, scene_fmt, n, n, n, radius, phi, force_every);
  return bench_coupled_scene("coupled", "bench coupled", text, NULL, 0, steps, 0, NULL);
}
