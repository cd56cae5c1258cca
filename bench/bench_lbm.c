/* Placeholder until the module this benchmark measures lands. */
#include <stdio.h>

#include "bench.h"

int bench_lbm(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "rheocap bench lbm: not available in this build yet\n");
  return 1;
}
