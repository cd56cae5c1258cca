/* rheocap bench mpi: the decomposed fluid on 1 and 2 MPI ranks next to
 * the shared-memory (OpenMP) lattice, in one run.
 *
 * This process is not an MPI process: it times the OpenMP lattice itself
 * (the kernel the serial build runs) and starts `mpirun -np 1` and
 * `mpirun -np 2` of `rheocap bench mpi --worker` (one thread per rank),
 * which print their MLUPS and halo.  Last line: mpi_ratio = MLUPS of 2
 * ranks over the OpenMP lattice on 2 threads.  Then the peer the issue
 * names, Palabos (Debian's libplb-dev 1.5r1, bench/peers/palabos_couette.cpp,
 * built on request), on the same box on 2 MPI processes in the same run:
 * mpi_palabos_ratio = rheocap's 2 ranks over Palabos's 2 processes, the
 * last line.  Without the peer built, a line says how to build it and
 * mpi_ratio stays the last.
 *
 * With --scene FILE (a scene with [cells]): bench coupled's per-phase
 * step timing of that scene, in this process on the OpenMP lattice, then
 * under mpirun on 1 and 2 ranks (rank 0's phases; the cells replicated,
 * their membrane forces split).  Last line: mpi_cells_ratio = ms per step
 * of the OpenMP run over that of 2 ranks. */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"
#include "bench_util.h"
#include "lbm.h"
#include "rc_clock.h"
#include "rc_par.h"

/* Under mpirun: MLUPS of the walled box (the slowest rank's time), its
 * grid and the largest halo of a rank; with halo_only no step is taken
 * (the halo of the paper's box on many ranks, e.g. 64). */
static int worker(const int box[3], long steps, int halo_only) {
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = box[0];
  p.ny = box[1];
  p.nz = box[2];
  p.walls = 1;
  p.wall_velocity = 0.01;
  p.nthreads = 1;
  p.distributed = 1;
  lbm_t *lb = NULL;
  rc_status st = lbm_create(&p, &lb);
  if (st == RC_OK && !halo_only) st = lbm_step(lb, 2); /* first touch */
  double best = 1e300;
  for (int r = 0; r < 3 && st == RC_OK && !halo_only; r++) {
    int sync = 0;
    rc_par_max_int(&sync, 1);
    const double t0 = rc_wtime();
    st = lbm_step(lb, steps);
    /* the slowest rank's time: negated for the min reduction */
    long us = -(long)((rc_wtime() - t0) * 1e6);
    rc_par_min_long(&us, 1);
    const double t = -us * 1e-6;
    if (t < best) best = t;
  }
  if (st != RC_OK) {
    if (rc_par_is_root()) fprintf(stderr, "rheocap bench mpi --worker: %s\n", rc_last_error());
    lbm_free(lb);
    return 1;
  }
  long halo;
  int msgs, dims[3];
  lbm_halo_size(lb, &halo, &msgs);
  lbm_distributed(lb, dims);
  long hmax = halo;
  long neg = -hmax;
  rc_par_min_long(&neg, 1);
  hmax = -neg;
  long hmin = halo;
  rc_par_min_long(&hmin, 1);
  int mmax = msgs;
  rc_par_max_int(&mmax, 1);
  if (rc_par_is_root() && halo_only)
    printf("worker_box %d %d %d on %d ranks\nworker_dims %d %d %d\n"
           "worker_halo_doubles_min %ld\nworker_halo_doubles_max %ld\n"
           "worker_halo_MB_max %.3f\nworker_messages_max %d\n",
           box[0], box[1], box[2], rc_par_size(), dims[0], dims[1], dims[2], hmin, hmax,
           8e-6 * hmax, mmax);
  else if (rc_par_is_root())
    printf("worker_mlups %.3f\nworker_dims %d %d %d\nworker_halo_doubles_max %ld\n"
           "worker_messages_max %d\n",
           (double)steps * lbm_nodes(lb) / best / 1e6, dims[0], dims[1], dims[2], hmax, mmax);
  lbm_free(lb);
  return 0;
}

#ifdef RHEOCAP_MPIEXEC
/* popen of `exe args` under mpirun on np one-thread ranks, oversubscribed,
 * allowed as root; unbound: --bind-to none (2 ranks may then use the 2
 * cores the OpenMP run uses).  NULL if the command does not fit. */
static FILE *mpirun_open(const char *mpiexec, int np, int unbound, const char *exe,
                         const char *args) {
  char cmd[20000];
  const int len = snprintf(cmd, sizeof cmd,
                           "OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 "
                           "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '%s' -q --oversubscribe%s -np %d "
                           "'%s' %s",
                           mpiexec, unbound ? " --bind-to none" : "", np, exe, args);
  return len < (int)sizeof cmd ? popen(cmd, "r") : NULL;
}

/* Palabos on np processes (its own one-thread ranks); its MLUPS, or 0. */
static double palabos(const char *mpiexec, int np, int n, long steps) {
  char args[64];
  snprintf(args, sizeof args, "%d %ld", n, steps);
  FILE *fp = mpirun_open(mpiexec, np, 1, RHEOCAP_PALABOS_PEER, args);
  if (!fp) return 0;
  char line[512];
  double mlups = 0;
  while (fgets(line, sizeof line, fp)) sscanf(line, "palabos_mlups %lf", &mlups);
  return pclose(fp) == 0 ? mlups : 0;
}

/* This executable's path into self[cap], for mpirun to start it again as
 * the worker; 0, or 1 when /proc does not say. */
static int self_exe(char *self, size_t cap) {
  const ssize_t len = readlink("/proc/self/exe", self, cap - 1);
  if (len <= 0) return 1;
  self[len] = '\0';
  return 0;
}

/* Runs `bench mpi --worker --scene` on np ranks, forwards its lines with
 * the prefix npN_ and reads its ms per step. */
static int launch_scene(const char *mpiexec, int np, const char *scene, const char *const *sets,
                        int nsets, long steps, double *ms) {
  char self[4096];
  if (self_exe(self, sizeof self)) return 1;
  char args[12000];
  int at = snprintf(args, sizeof args, "bench mpi --worker --scene '%s' --steps %ld", scene, steps);
  for (int i = 0; i < nsets && at < (int)sizeof args; i++)
    at += snprintf(args + at, sizeof args - (size_t)at, " --set '%s'", sets[i]);
  if (at >= (int)sizeof args) return 1;
  FILE *fp = mpirun_open(mpiexec, np, 0, self, args);
  if (!fp) return 1;
  char line[512];
  *ms = 0;
  while (fgets(line, sizeof line, fp)) {
    printf("np%d_%s", np, line);
    sscanf(line, "cells_ms_per_step %lf", ms);
  }
  const int rc = pclose(fp);
  return rc != 0 || *ms <= 0;
}

typedef struct {
  double mlups;
  int dims[3];
  long halo;
  int msgs;
} result_t;

/* Runs the worker under mpirun on np ranks and reads its lines. */
static int launch(const char *mpiexec, int np, int n, long steps, result_t *r) {
  char self[4096];
  if (self_exe(self, sizeof self)) return 1;
  char args[128];
  snprintf(args, sizeof args, "bench mpi --worker --size %d --steps %ld", n, steps);
  /* one thread per rank: 2 ranks fill the 2 cores the OpenMP run uses */
  FILE *fp = mpirun_open(mpiexec, np, 1, self, args);
  if (!fp) return 1;
  char line[512];
  memset(r, 0, sizeof *r);
  while (fgets(line, sizeof line, fp)) {
    sscanf(line, "worker_mlups %lf", &r->mlups);
    sscanf(line, "worker_dims %d %d %d", &r->dims[0], &r->dims[1], &r->dims[2]);
    sscanf(line, "worker_halo_doubles_max %ld", &r->halo);
    sscanf(line, "worker_messages_max %d", &r->msgs);
  }
  const int rc = pclose(fp);
  return rc != 0 || r->mlups <= 0;
}
#endif

int bench_mpi(int argc, char **argv) {
  int n = 64, is_worker = 0, halo_only = 0, box[3] = {0, 0, 0}, nsets = 0;
  long steps = 20;
  const char *scene = NULL, *sets[32];
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--scene") && i + 1 < argc) {
      scene = argv[++i];
    } else if (!strcmp(argv[i], "--set") && i + 1 < argc && nsets < 32) {
      sets[nsets++] = argv[++i];
    } else if (!strcmp(argv[i], "--size") && i + 1 < argc) {
      n = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--steps") && i + 1 < argc) {
      steps = atol(argv[++i]);
    } else if (!strcmp(argv[i], "--worker")) {
      is_worker = 1;
    } else if (!strcmp(argv[i], "--halo-only")) {
      halo_only = 1;
    } else if (!strcmp(argv[i], "--box") && i + 3 < argc) {
      for (int a = 0; a < 3; a++) box[a] = atoi(argv[++i]);
    } else {
      printf("usage: rheocap bench mpi [--size N (64)] [--steps S (20, even)]\n"
             "MLUPS of an N^3 box with moving walls: the OpenMP lattice on 1 and all\n"
             "threads, then the decomposed lattice under mpirun on 1 and 2 ranks (one\n"
             "thread each), halo doubles and messages per rank.  Needs the MPI build.\n"
             "mpi_ratio <2 ranks / OpenMP on 2 threads>; then Palabos on 2 MPI processes\n"
             "(bench/peers/palabos_couette.cpp, if built: scripts/setup.sh --palabos,\n"
             "cmake --build build-mpi --target palabos_couette); last line\n"
             "mpi_palabos_ratio <rheocap 2 ranks / Palabos 2 processes>.\n"
             "mpirun -np P rheocap bench mpi --worker --box NX NY NZ --halo-only: the\n"
             "process grid and the largest halo per rank of that box, no steps.\n"
             "rheocap bench mpi --scene FILE [--set SECTION.KEY=VALUE]... [--steps S]: a\n"
             "scene with [cells], bench coupled's phases on the OpenMP lattice and on 1\n"
             "and 2 ranks; last line: mpi_cells_ratio <OpenMP ms / 2 ranks ms per step>.\n");
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  if (bench_size_steps("mpi", n, &steps)) return 2;
  if (box[0] <= 0) box[0] = box[1] = box[2] = n;
  static char text[65536];
  if (scene && bench_scene_text("mpi", scene, text, sizeof text)) return 2;
  if (is_worker && scene)
    return bench_coupled_scene("cells", scene, text, sets, nsets, steps, 1, NULL);
  if (is_worker) return worker(box, steps, halo_only);
#ifndef RHEOCAP_MPIEXEC
  fprintf(stderr, "rheocap bench mpi: this build has no MPI (build it with scripts/build.sh "
          "--mpi and run build-mpi/rheocap bench mpi)\n");
  return 2;
#else
  const char *mpiexec = getenv("RHEOCAP_MPIEXEC") ? getenv("RHEOCAP_MPIEXEC") : RHEOCAP_MPIEXEC;
  if (scene) {
    printf("mpi_scene %s\n", scene);
    fflush(stdout);
    /* rank 0's timing lines name the run "cells": the OpenMP one likewise */
    double ms0 = 0, ms1 = 0, ms2 = 0;
    const int rc = bench_coupled_scene("cells", scene, text, sets, nsets, steps, 0, &ms0);
    fflush(stdout);
    if (rc != 0) return rc;
    if (launch_scene(mpiexec, 1, scene, sets, nsets, steps, &ms1) ||
        launch_scene(mpiexec, 2, scene, sets, nsets, steps, &ms2)) {
      fprintf(stderr, "rheocap bench mpi: the mpirun of the worker failed (%s)\n", mpiexec);
      return 1;
    }
    printf("mpi_cells_ms_per_step_1rank %.3f\n", ms1);
    printf("mpi_cells_ms_per_step_2ranks %.3f\n", ms2);
    printf("mpi_cells_strong_efficiency_2ranks %.3f\n", ms1 / (2 * ms2));
    printf("mpi_cells_ratio %.3f\n", ms0 / ms2);
    return 0;
  }
  const int all = omp_get_max_threads();
  printf("mpi_box %d (moving walls)\n", n);
  printf("mpi_steps %ld\n", steps);
  const double omp1 = bench_lbm_mlups(n, 1, 1, steps, 3);
  const double ompa = all > 1 ? bench_lbm_mlups(n, 1, all, steps, 3) : omp1;
  printf("mpi_openmp_mlups_1t %.2f\n", omp1);
  printf("mpi_openmp_mlups_%dt %.2f\n", all, ompa);
  result_t r1, r2;
  if (launch(mpiexec, 1, n, steps, &r1) || launch(mpiexec, 2, n, steps, &r2)) {
    fprintf(stderr, "rheocap bench mpi: the mpirun of the worker failed (%s)\n", mpiexec);
    return 1;
  }
  printf("mpi_mlups_1rank %.2f\n", r1.mlups);
  printf("mpi_mlups_2ranks %.2f\n", r2.mlups);
  printf("mpi_grid_2ranks %d %d %d\n", r2.dims[0], r2.dims[1], r2.dims[2]);
  printf("mpi_halo_doubles_per_rank_step_2ranks %ld\n", r2.halo);
  printf("mpi_halo_bytes_per_rank_step_2ranks %ld\n", 8 * r2.halo);
  printf("mpi_messages_per_rank_step_2ranks %d\n", r2.msgs);
  printf("mpi_messages_per_rank_step_1rank_self %d\n", r1.msgs); /* periodic x, y: to itself */
  printf("mpi_1rank_vs_openmp_1t %.3f\n", r1.mlups / omp1);
  printf("mpi_strong_efficiency_2ranks %.3f\n", r2.mlups / (2 * r1.mlups));
  printf("mpi_ratio %.3f\n", r2.mlups / ompa);
  if (access(RHEOCAP_PALABOS_PEER, X_OK) != 0) {
    printf("mpi_palabos not built: scripts/setup.sh --palabos, then cmake --build build-mpi "
           "--target palabos_couette (%s)\n", RHEOCAP_PALABOS_PEER);
    return 0;
  }
  const double plb2 = palabos(mpiexec, 2, n, steps);
  if (plb2 <= 0) {
    fprintf(stderr, "rheocap bench mpi: the Palabos peer failed (%s)\n", RHEOCAP_PALABOS_PEER);
    return 1;
  }
  printf("mpi_palabos_mlups_2procs %.2f\n", plb2);
  printf("mpi_palabos_ratio %.3f\n", r2.mlups / plb2);
  return 0;
#endif
}
