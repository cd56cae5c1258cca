/* rheocap bench effmed: the confined model (eq_effmed_visc with
 * eq_conf_mapping) on 200 Ca (log-spaced in [1e-6, 10]) x 91 phi
 * (0, 0.01, ..., 0.9) at rtol 1e-8 with the default BDF method, on the
 * closed-form toy eta_in = 2.8 Ca^-0.2 phi^(1/3) (eq_lim2_visceff1), so the
 * achieved error is known exactly.  The limit is 0.2 s on one core. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "bench_util.h"
#include "effmed.h"

enum { NCA = 200, NPHI = 91 };
#define EFFMED_BENCH_LIMIT_S 0.2

typedef struct {
  effmed_params_t p;
  const effmed_table_t *t;
  double ca[NCA], phi[NPHI], eta[NCA][NPHI];
  effmed_stats_t stats;
  rc_status st;
} job_t;

static void run(void *ud) {
  job_t *j = ud;
  effmed_solver_t *s = NULL;
  j->st = effmed_solver_create(&j->p, j->t, &s);
  for (int i = 0; j->st == RC_OK && i < NCA; i++)
    j->st = effmed_solve(s, j->ca[i], NPHI, j->phi, j->eta[i], NULL);
  if (s) effmed_solver_stats(s, &j->stats);
  effmed_solver_free(s);
}

int bench_effmed(int argc, char **argv) {
  effmed_method method = EFFMED_BDF;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      printf("usage: rheocap bench effmed [--method bdf|adams|rk8pd]\n"
             "Confined model, 200 Ca x 91 phi, rtol 1e-8, toy table with a "
             "closed form;\nlast line effmed_ratio = wall seconds / %g s.\n",
             EFFMED_BENCH_LIMIT_S);
      return 0;
    }
    if (!strcmp(argv[i], "--method") && i + 1 < argc) {
      rc_status st = effmed_method_parse(argv[++i], &method);
      if (st) {
        fprintf(stderr, "rheocap bench effmed: %s\n", rc_last_error());
        return 2;
      }
      continue;
    }
    fprintf(stderr, "rheocap bench effmed: unknown argument '%s'\n", argv[i]);
    return 2;
  }
  job_t *j = calloc(1, sizeof *j);
  if (!j) return 1;
  j->p = effmed_params_default();
  j->p.model = EFFMED_CONFINED;
  j->p.method = method;
  j->p.rtol = 1e-8;
  const effmed_toy_t toy = {2.8, 0.2, 1.0 / 3.0};
  for (int i = 0; i < NCA; i++) j->ca[i] = pow(10.0, -6.0 + 7.0 * i / (NCA - 1));
  for (int k = 0; k < NPHI; k++) j->phi[k] = 0.01 * k;
  double umax;
  effmed_table_t *t = NULL;
  rc_status st = effmed_toy_exact(&toy, &j->p, j->ca[NCA - 1], 0.9, &umax);
  if (!st) st = effmed_toy_table(&toy, &j->p, 1e-7, 100 * umax * j->ca[NCA - 1], &t);
  if (st) {
    fprintf(stderr, "rheocap bench effmed: %s\n", rc_last_error());
    free(j);
    return 1;
  }
  j->t = t;
  /* Best of 5: the machine may be shared; counts are the same every run. */
  double wall = bench_best_time(run, j, 5);
  if (j->st) {
    fprintf(stderr, "rheocap bench effmed: %s\n", rc_last_error());
    effmed_table_free(t);
    free(j);
    return 1;
  }
  double err = 0;
  for (int i = 0; i < NCA; i++)
    for (int k = 0; k < NPHI; k++) {
      double ex;
      effmed_toy_exact(&toy, &j->p, j->ca[i], j->phi[k], &ex);
      err = fmax(err, fabs(j->eta[i][k] - ex) / ex);
    }
  printf("effmed_method %s\n", effmed_method_name(method));
  printf("effmed_grid_points %d\n", NCA * NPHI);
  printf("effmed_rtol %g\n", j->p.rtol);
  printf("effmed_wall_seconds %.6f\n", wall);
  printf("effmed_rhs_evals %ld\n", j->stats.rhs_evals);
  printf("effmed_jac_evals %ld\n", j->stats.jac_evals);
  printf("effmed_steps %ld\n", j->stats.steps);
  printf("effmed_max_rel_error %.3e\n", err);
  printf("effmed_ratio %.4f\n", wall / EFFMED_BENCH_LIMIT_S);
  effmed_table_free(t);
  free(j);
  return 0;
}
