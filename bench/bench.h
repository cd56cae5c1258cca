/* Benchmarks behind `rheocap bench NAME`; each returns an exit status. */
#ifndef BENCH_H
#define BENCH_H

int bench_lbm(int argc, char **argv);
int bench_membrane(int argc, char **argv);
int bench_coupled(int argc, char **argv);
int bench_effmed(int argc, char **argv);

#endif
