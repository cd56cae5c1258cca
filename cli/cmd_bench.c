/* rheocap bench lbm|membrane|coupled|dense|effmed|mpi */
#include <stdio.h>
#include <string.h>

#include "bench.h"
#include "commands.h"

typedef struct {
  const char *name;
  int (*fn)(int, char **);
  const char *what;
} bench_t;

static const bench_t benches[] = {
    {"lbm", bench_lbm, "fluid kernel MLUPS against the memory-bandwidth roof"},
    {"membrane", bench_membrane, "membrane forces per node, in fluid-update equivalents"},
    {"coupled", bench_coupled, "coupled LB-IBM step against the fluid-only step"},
    {"dense", bench_dense, "packed dense box (phi_eff 0.9, glued walls) against its fluid-only step"},
    {"effmed", bench_effmed, "confined effective-medium model on a 200x91 grid"},
    {"mpi", bench_mpi, "fluid MLUPS on 1 and 2 MPI ranks against the OpenMP lattice (MPI build)"},
};

int cmd_bench(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    FILE *fp = argc < 2 ? stderr : stdout;
    fprintf(fp,
            "usage: rheocap bench NAME [options]\n\n"
            "Benchmarks print lines \"name value\"; the last line is\n"
            "\"<bench>_ratio value\" (measured against a limit or a peer timed\n"
            "in the same run).  Run on an otherwise idle machine.\n\n");
    for (size_t i = 0; i < sizeof benches / sizeof benches[0]; i++)
      fprintf(fp, "  %-9s %s\n", benches[i].name, benches[i].what);
    return argc < 2 ? 2 : 0;
  }
  for (size_t i = 0; i < sizeof benches / sizeof benches[0]; i++)
    if (!strcmp(argv[1], benches[i].name)) return benches[i].fn(argc - 1, argv + 1);
  fprintf(stderr, "rheocap bench: unknown benchmark '%s'\n", argv[1]);
  return 2;
}
