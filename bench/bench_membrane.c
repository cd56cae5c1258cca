/* rheocap bench membrane [--cells N] [--reps R] [--threads T]
 *
 * Membrane forces of N RBCs (default 1000) of 812 nodes (n = 9) on one
 * shared reference mesh, in the batched form (mem_forces_batch: 16 cells
 * per SIMD lane group, OpenMP over batches; N is padded to whole
 * batches): ns per node per evaluation for each term alone and for all
 * terms together, and the same in fluid-update equivalents; plus the
 * one-cell-at-a-time mem_forces for comparison.  One fluid update is the
 * time per node of the fluid kernel (128^3, periodic, same threads) timed
 * in the same run; the update at the memory roof (304 B at the triad
 * bandwidth) is printed beside it.  Last line: membrane_ratio = all terms,
 * in fluid-update equivalents (of the kernel) per membrane node. */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "bench_util.h"
#include "mem.h"

typedef struct {
  const mem_mesh_t *m;
  const mem_moduli_t *k;
  int ncells, nn, nthreads;
  double *x, *f;   /* per-cell layout */
  double *xb, *fb; /* batched layout, nbatch batches of MEM_BATCH cells */
  int nbatch;
  int term; /* MEM_NTERMS: all, through mem_forces */
} bench_ctx_t;

/* The production path: batches of MEM_BATCH cells, OpenMP over batches.
 * ctx->k carries the moduli of the term(s) being timed. */
static void run_batches(void *ud) {
  bench_ctx_t *c = ud;
  const size_t stride = 3 * (size_t)c->nn * MEM_BATCH;
#pragma omp parallel for schedule(static) num_threads(c->nthreads)
  for (int b = 0; b < c->nbatch; b++)
    mem_forces_batch(c->m, c->k, c->xb + stride * (size_t)b,
                     c->fb + stride * (size_t)b, NULL);
}

static void run_forces(void *ud) {
  bench_ctx_t *c = ud;
  const size_t stride = 3 * (size_t)c->nn;
#pragma omp parallel for schedule(static) num_threads(c->nthreads)
  for (int q = 0; q < c->ncells; q++) {
    const double *x = c->x + stride * (size_t)q;
    double *f = c->f + stride * (size_t)q;
    if (c->term == MEM_NTERMS)
      mem_forces(c->m, c->k, x, f, NULL, NULL, NULL);
    else
      mem_term_forces((mem_term)c->term, c->m, c->k, x, f, NULL);
  }
}

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int usage(const char *msg) {
  fprintf(stderr, "rheocap bench membrane: %s\nusage: rheocap bench membrane "
          "[--cells N] [--reps R] [--threads T]\n", msg);
  return 2;
}

int bench_membrane(int argc, char **argv) {
  int ncells = 1000, reps = 10, nthreads = omp_get_max_threads();
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      printf("usage: rheocap bench membrane [--cells N] [--reps R] [--threads T]\n"
             "Membrane force cost per node (812-node RBCs, batched, all terms and\n"
             "each term alone), in ns and in fluid-update equivalents of the\n"
             "fluid kernel timed in the same run (128^3, same threads).\n");
      return 0;
    }
    if (i + 1 >= argc) return usage("option needs a value");
    int v = atoi(argv[i + 1]);
    if (v < 1) return usage("values must be positive integers");
    if (!strcmp(argv[i], "--cells")) ncells = v;
    else if (!strcmp(argv[i], "--reps")) reps = v;
    else if (!strcmp(argv[i], "--threads")) nthreads = v;
    else return usage("unknown option");
    i++;
  }
  mem_mesh_params_t p = mem_mesh_params_default();
  p.radius = 9.0;
  mem_mesh_t *m;
  if (mem_mesh_create(&p, &m) != RC_OK) {
    fprintf(stderr, "rheocap bench membrane: %s\n", rc_last_error());
    return 1;
  }
  const int nn = mem_mesh_nnodes(m);
  const size_t stride = 3 * (size_t)nn, total = stride * (size_t)ncells;
  double *x = malloc(total * sizeof *x), *f = malloc(total * sizeof *f);
  if (!x || !f) {
    free(x);
    free(f);
    mem_mesh_free(m);
    fprintf(stderr, "rheocap bench membrane: out of memory\n");
    return 1;
  }
  /* Each cell: the reference shifted and perturbed (~2 % of an edge), so
   * that every term does real work.  First touch by the same threads. */
  const double *x0 = mem_mesh_reference_positions(m);
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (int q = 0; q < ncells; q++) {
    unsigned s = 12345u + 977u * (unsigned)q;
    for (size_t i = 0; i < stride; i++) {
      s = s * 1664525u + 1013904223u;
      double u = (double)(s >> 8) / 16777216.0 - 0.5;
      x[stride * (size_t)q + i] = x0[i] + 20.0 * (q % 50) * (i % 3 == 0) + 0.02 * u;
      f[stride * (size_t)q + i] = 0;
    }
  }
  /* The same cells in the batched layout (padded with copies of the last
   * cell to a whole number of batches). */
  const int nbatch = (ncells + MEM_BATCH - 1) / MEM_BATCH;
  const size_t bstride = stride * MEM_BATCH;
  double *xb = malloc(bstride * (size_t)nbatch * sizeof *xb);
  double *fb = malloc(bstride * (size_t)nbatch * sizeof *fb);
  if (!xb || !fb) {
    free(x);
    free(f);
    free(xb);
    free(fb);
    mem_mesh_free(m);
    fprintf(stderr, "rheocap bench membrane: out of memory\n");
    return 1;
  }
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (int b = 0; b < nbatch; b++) {
    const double *cells[MEM_BATCH];
    for (int c = 0; c < MEM_BATCH; c++) {
      int q = b * MEM_BATCH + c;
      cells[c] = x + stride * (size_t)(q < ncells ? q : ncells - 1);
    }
    mem_batch_pack(m, cells, xb + bstride * (size_t)b);
    memset(fb + bstride * (size_t)b, 0, bstride * sizeof *fb);
  }
  mem_moduli_t k = mem_moduli_default(); /* all terms on (tab_param) */
  double bw = bench_triad_bandwidth(nthreads);
  double roof_ns = BENCH_D3Q19_BYTES / bw * 1e9;
  const double fluid_mlups = bench_lbm_mlups(128, 0, nthreads, 10, 3);
  double fu_ns = fluid_mlups > 0 ? 1e3 / fluid_mlups : roof_ns;
  printf("membrane_cells %d\n", ncells);
  printf("membrane_nodes_per_cell %d\n", nn);
  printf("membrane_threads %d\n", nthreads);
  printf("triad_bandwidth_GBps %.3f\n", bw * 1e-9);
  printf("fluid_update_ns_triad_roof %.3f\n", roof_ns);
  printf("fluid_kernel_mlups %.1f\n", fluid_mlups);
  printf("fluid_update_ns_kernel %.3f\n", fu_ns);
  bench_ctx_t c = {m, &k, ncells, nn, nthreads, x, f, xb, fb, nbatch, 0};
  /* Batched: each term alone (its modulus only), then all terms. */
  const double bnodes = (double)nbatch * MEM_BATCH * nn;
  double ns[MEM_NTERMS + 1], cpu_all = 0;
  for (int t = 0; t <= MEM_NTERMS; t++) {
    mem_moduli_t kt = k;
    if (t < MEM_NTERMS) {
      kt.kappa_s = t == MEM_TERM_SHEAR ? k.kappa_s : 0;
      kt.kappa_alpha = t == MEM_TERM_SHEAR ? k.kappa_alpha : 0;
      kt.kappa_b = t == MEM_TERM_BENDING ? k.kappa_b : 0;
      kt.kappa_a = t == MEM_TERM_AREA ? k.kappa_a : 0;
      kt.kappa_v = t == MEM_TERM_VOLUME ? k.kappa_v : 0;
    }
    c.k = &kt;
    run_batches(&c); /* warm-up */
    double cpu0 = cpu_seconds();
    double sec = bench_best_time(run_batches, &c, reps);
    if (t == MEM_NTERMS) cpu_all = (cpu_seconds() - cpu0) / reps;
    ns[t] = sec / bnodes * 1e9;
  }
  c.k = &k;
  /* One cell at a time (mem_forces on plain 3n arrays), for comparison. */
  c.term = MEM_NTERMS;
  run_forces(&c);
  double ns_single = bench_best_time(run_forces, &c, reps) /
                     ((double)ncells * nn) * 1e9;
  for (int t = 0; t < MEM_NTERMS; t++)
    printf("membrane_%s_ns_per_node %.3f\n", mem_term_name((mem_term)t), ns[t]);
  printf("membrane_all_ns_per_node %.3f\n", ns[MEM_NTERMS]);
  printf("membrane_all_unbatched_ns_per_node %.3f\n", ns_single);
  /* CPU time (all threads, mean over the repetitions): on a shared
   * machine the wall-clock figures include time the threads waited. */
  printf("membrane_all_cpu_ns_per_node %.3f\n",
         cpu_all / ((double)ncells * nn) * 1e9);
  for (int t = 0; t < MEM_NTERMS; t++)
    printf("membrane_%s_fluid_updates_per_node %.3f\n",
           mem_term_name((mem_term)t), ns[t] / fu_ns);
  for (int t = 0; t < MEM_NTERMS; t++)
    printf("membrane_%s_roof_updates_per_node %.3f\n", mem_term_name((mem_term)t),
           ns[t] / roof_ns);
  printf("membrane_all_roof_updates_per_node %.3f\n", ns[MEM_NTERMS] / roof_ns);
  fprintf(stderr, "(fluid update = the fluid kernel, %.1f MLUPS on %d threads; at the triad "
          "roof it would be %.3f ns.  Best of %d)\n", fluid_mlups, nthreads, roof_ns, reps);
  printf("membrane_ratio %.3f\n", ns[MEM_NTERMS] / fu_ns);
  free(x);
  free(f);
  free(xb);
  free(fb);
  mem_mesh_free(m);
  return 0;
}
