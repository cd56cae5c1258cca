/* Placeholder until the module this benchmark measures lands. */
#include <stdio.h>

#include "bench.h"

int bench_coupled(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "rheocap bench coupled: not available in this build yet\n");
  return 1;
}
