/* Run under mpirun on 1-4 ranks (ctest label mpi): rc_par_share_runs, the
 * exchange of the cells' forces once each rank owns cells wherever they
 * lie in the arrays.  Scattered runs of one array, of every length from 0
 * up, given to the ranks out of position order (a later rank's run before
 * an earlier one's, a rank with none), hold rank-coded bits (-0.0 and a
 * NaN payload among them); afterwards every rank must hold every run's
 * bits and its own values outside the runs. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_par.h"

static uint64_t bits(double d) {
  uint64_t u;
  memcpy(&u, &d, sizeof u);
  return u;
}

/* the value rank `r` computes at index i of a run */
static double value(long i, int r) {
  if (i % 17 == 3) return -0.0;
  if (i % 23 == 5) {
    const uint64_t nan = 0x7ff8000000000000ULL | (uint64_t)(i * 7 + r);
    double d;
    memcpy(&d, &nan, sizeof d);
    return d;
  }
  return sin(0.1 * (double)i) * (r + 1);
}

int main(int argc, char **argv) {
  if (rc_par_init(&argc, &argv) != RC_OK) return 1;
  const int P = rc_par_size(), me = rc_par_rank();
  enum { N = 2000, NRUN = 40 };
  /* runs: lengths 0, 1, 2, ... 39 (mod 37), separated by gaps of 3 */
  long runs[2 * NRUN], at = 5;
  int owner[NRUN];
  for (int q = 0; q < NRUN; q++) {
    runs[2 * q] = at;
    runs[2 * q + 1] = (q * 7) % 37;
    at += runs[2 * q + 1] + 3;
    /* out of position order; on 3 or more ranks, rank 1 owns none */
    owner[q] = P < 3 ? (q * 5 + 1) % P : (int[]){0, 2, 0, 2, 2}[q % 5] % P;
  }
  if (at > N) return 2;
  /* the runs grouped by rank, as the call wants them */
  long byr[2 * NRUN];
  int by_rank[5] = {0}, n = 0;
  for (int r = 0; r < P; r++) {
    by_rank[r] = n;
    for (int q = 0; q < NRUN; q++)
      if (owner[q] == r) {
        byr[2 * n] = runs[2 * q];
        byr[2 * n + 1] = runs[2 * q + 1];
        n++;
      }
  }
  by_rank[P] = n;
  double *v = malloc(sizeof(double) * N), *work = malloc(sizeof(double) * N);
  for (long i = 0; i < N; i++) v[i] = 1000.0 + me; /* this rank's own, everywhere */
  for (int q = 0; q < NRUN; q++)
    if (owner[q] == me)
      for (long i = runs[2 * q]; i < runs[2 * q] + runs[2 * q + 1]; i++) v[i] = value(i, me);
  int bad = rc_par_share_runs(v, byr, by_rank, work) != RC_OK;
  long wrong_run = 0, wrong_gap = 0;
  for (long i = 0; i < N; i++) {
    int run = -1;
    for (int q = 0; q < NRUN; q++)
      if (i >= runs[2 * q] && i < runs[2 * q] + runs[2 * q + 1]) run = q;
    if (run >= 0) wrong_run += bits(v[i]) != bits(value(i, owner[run]));
    else wrong_gap += v[i] != 1000.0 + me;
  }
  bad |= wrong_run > 0 || wrong_gap > 0;
  rc_par_max_int(&bad, 1);
  if (rc_par_is_root())
    printf("%s: share_runs on %d ranks: %d runs, %ld values wrong in runs, %ld outside (rank 0)\n",
           bad ? "FAIL" : "ok", P, NRUN, wrong_run, wrong_gap);
  free(v);
  free(work);
  rc_par_finalize();
  return bad ? 1 : 0;
}
