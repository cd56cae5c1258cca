/* Shared pieces of the benchmarks. */
#ifndef BENCH_UTIL_H
#define BENCH_UTIL_H

#include <stddef.h>

#include "lbm.h"

/* Memory bandwidth in bytes/s from a STREAM-like triad a = b + s c on
 * arrays far larger than the caches, counting write-allocate traffic
 * (4 x 8 bytes per element: two reads, the read-for-ownership of a, the
 * write of a), the way the hardware moves it.  `nthreads` <= 0: all. */
double bench_triad_bandwidth(int nthreads);

/* Best-of-`reps` wall seconds of fn(ud). */
double bench_best_time(void (*fn)(void *), void *ud, int reps);

/* Best-of-`reps` wall seconds of `steps` steps of lb, after two untimed
 * steps (first touch of the pages, warm caches); the first failed step's
 * status in *st unless st is NULL (the steps after it are not taken). */
double bench_fluid_time(lbm_t *lb, long steps, int reps, rc_status *st);

/* MLUPS of the fluid kernel on an n^3 box (periodic, or with moving
 * walls), best of `reps` runs of `steps` steps; 0 on failure. */
double bench_lbm_mlups(int n, int walls, int threads, long steps, int reps);

/* The bounds of --size N and --steps S (bench lbm, bench mpi): 0, or 2
 * with a line on stderr naming `bench`.  S is rounded up to even, so that
 * every timed repetition starts on an even step like the first: the AA
 * pattern's odd and even steps take other row pointers. */
int bench_size_steps(const char *bench, int n, long *steps);

/* The scene file `path` without its [run] and [output] sections (a bench
 * sets the steps itself) into text[cap]; 0, or 1 with a line on stderr
 * naming `bench` when the file cannot be read. */
int bench_scene_text(const char *bench, const char *path, char *text, size_t cap);

/* The least traffic of one double-precision D3Q19 update: 19 populations
 * read once and written once. */
#define BENCH_D3Q19_BYTES 304.0

#endif
