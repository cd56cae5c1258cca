/* rheocap bench lbm: the fluid kernel against the memory-bandwidth roof.
 *
 * In one run: the machine's bandwidth from a triad (with write-allocate),
 * then MLUPS of the kernel on an N^3 periodic box and an N^3 box with
 * moving walls, on one thread and on all threads.  The roof is
 * bandwidth / 304 B, the least traffic of any double-precision D3Q19
 * update (19 populations read once and written once). */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "bench_util.h"
#include "lbm.h"

int bench_lbm(int argc, char **argv) {
  int n = 128;
  long steps = 10;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--size") && i + 1 < argc) {
      n = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--steps") && i + 1 < argc) {
      steps = atol(argv[++i]);
    } else {
      printf("usage: rheocap bench lbm [--size N (128)] [--steps S (10, even)]\n"
             "Prints bandwidth, the roof bandwidth/304 B, MLUPS of the kernel on an\n"
             "N^3 periodic box and an N^3 box with moving walls on 1 and all threads,\n"
             "and the measured/roof ratios.  Last line: lbm_roof_ratio <1 thread, walls>.\n");
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  if (bench_size_steps("lbm", n, &steps)) return 2;
  const int all = omp_get_max_threads();
  const double bytes = BENCH_D3Q19_BYTES;
  printf("lbm_box %d\n", n);
  printf("lbm_threads_all %d\n", all);
  printf("lbm_bytes_per_update_min %.0f\n", bytes);
  {
    lbm_params_t p;
    lbm_params_default(&p);
    p.nx = p.ny = p.nz = 8;
    lbm_t *lb;
    if (lbm_create(&p, &lb) == RC_OK) {
      printf("lbm_bytes_per_update_scheme %.0f\n", lbm_bytes_per_update(lb));
      lbm_free(lb);
    }
  }
  double ratio_1t_walls = 0;
  const int threads[2] = {1, all};
  for (int t = 0; t < (all > 1 ? 2 : 1); t++) {
    const double bw = bench_triad_bandwidth(threads[t]);
    const double roof = bw / bytes / 1e6;
    const char *tag = t == 0 ? "1t" : "all";
    printf("triad_bandwidth_GBs_%s %.2f\n", tag, bw / 1e9);
    printf("lbm_roof_mlups_%s %.1f\n", tag, roof);
    const double mp = bench_lbm_mlups(n, 0, threads[t], steps, 3);
    const double mw = bench_lbm_mlups(n, 1, threads[t], steps, 3);
    printf("lbm_mlups_periodic_%s %.1f\n", tag, mp);
    printf("lbm_mlups_walls_%s %.1f\n", tag, mw);
    printf("lbm_roof_ratio_periodic_%s %.3f\n", tag, mp / roof);
    printf("lbm_roof_ratio_walls_%s %.3f\n", tag, mw / roof);
    printf("lbm_effective_bytes_per_update_walls_%s %.0f\n", tag, bw / (mw * 1e6));
    if (t == 0) ratio_1t_walls = mw / roof;
    fflush(stdout);
  }
  printf("lbm_roof_ratio %.3f\n", ratio_1t_walls);
  return ratio_1t_walls > 0 ? 0 : 1;
}
