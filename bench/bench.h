/* Benchmarks behind `rheocap bench NAME`; each returns an exit status. */
#ifndef BENCH_H
#define BENCH_H

int bench_lbm(int argc, char **argv);
int bench_membrane(int argc, char **argv);
int bench_coupled(int argc, char **argv);
int bench_effmed(int argc, char **argv);
int bench_dense(int argc, char **argv);
int bench_mpi(int argc, char **argv);
/* The coupled-step timing of bench coupled for any scene text; with
 * distributed, on the lattice cut over the MPI ranks (bench mpi --scene);
 * the time per coupled step in *ms unless ms is NULL. */
int bench_coupled_scene(const char *name, const char *source, const char *text,
                        const char *const *sets, int nsets, long steps, int distributed,
                        double *ms);

#endif
