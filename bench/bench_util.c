#include "bench_util.h"

#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lbm.h"
#include "rc_clock.h"

double bench_best_time(void (*fn)(void *), void *ud, int reps) {
  double best = 1e300;
  for (int r = 0; r < reps; r++) {
    double t0 = rc_wtime();
    fn(ud);
    double t = rc_wtime() - t0;
    if (t < best) best = t;
  }
  return best;
}

double bench_triad_bandwidth(int nthreads) {
  const long n = 1L << 25; /* 3 x 256 MiB: far beyond any cache */
  double *a = malloc((size_t)n * sizeof *a), *b = malloc((size_t)n * sizeof *b),
         *c = malloc((size_t)n * sizeof *c);
  if (!a || !b || !c) {
    free(a);
    free(b);
    free(c);
    return 0;
  }
  int nt = nthreads > 0 ? nthreads : omp_get_max_threads();
#pragma omp parallel for num_threads(nt) schedule(static)
  for (long i = 0; i < n; i++) {
    a[i] = 0;
    b[i] = 1.0 + (double)(i & 7);
    c[i] = 0.5;
  }
  double best = 1e300;
  for (int r = 0; r < 5; r++) {
    double t0 = rc_wtime();
#pragma omp parallel for num_threads(nt) schedule(static)
    for (long i = 0; i < n; i++) a[i] = b[i] + 1.5 * c[i];
    double t = rc_wtime() - t0;
    if (t < best) best = t;
  }
  volatile double sink = a[n / 2];
  (void)sink;
  free(a);
  free(b);
  free(c);
  return 4.0 * 8.0 * (double)n / best;
}

typedef struct {
  lbm_t *lb;
  long steps;
  rc_status st;
} lbm_run_t;

static void lbm_steps_fn(void *ud) {
  lbm_run_t *r = ud;
  if (r->st == RC_OK) r->st = lbm_step(r->lb, r->steps);
}

double bench_fluid_time(lbm_t *lb, long steps, int reps, rc_status *st) {
  lbm_run_t r = {.lb = lb, .steps = 2}; /* first touch and warm-up */
  lbm_steps_fn(&r);
  r.steps = steps;
  const double t = bench_best_time(lbm_steps_fn, &r, reps);
  if (st) *st = r.st;
  return t;
}

double bench_lbm_mlups(int n, int walls, int threads, long steps, int reps) {
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = p.ny = p.nz = n;
  p.walls = walls;
  p.wall_velocity = walls ? 0.01 : 0;
  p.nthreads = threads;
  lbm_t *lb;
  if (lbm_create(&p, &lb) != RC_OK) return 0;
  rc_status st;
  const double t = bench_fluid_time(lb, steps, reps, &st);
  const double m = st == RC_OK ? (double)steps * lbm_nodes(lb) / t / 1e6 : 0;
  lbm_free(lb);
  return m;
}

int bench_size_steps(const char *bench, int n, long *steps) {
  if (n < 8 || *steps < 2) {
    fprintf(stderr, "rheocap bench %s: --size >= 8 and --steps >= 2\n", bench);
    return 2;
  }
  *steps += *steps & 1;
  return 0;
}

int bench_scene_text(const char *bench, const char *path, char *text, size_t cap) {
  FILE *fp = fopen(path, "r");
  if (!fp) {
    fprintf(stderr, "rheocap bench %s: cannot read %s\n", bench, path);
    return 1;
  }
  size_t len = 0;
  char line[1024];
  int skip = 0;
  text[0] = '\0';
  while (fgets(line, sizeof line, fp) && len + sizeof line < cap) {
    if (line[0] == '[') skip = !strncmp(line, "[run]", 5) || !strncmp(line, "[output]", 8);
    if (!skip) len += (size_t)snprintf(text + len, cap - len, "%s", line);
  }
  fclose(fp);
  return 0;
}
