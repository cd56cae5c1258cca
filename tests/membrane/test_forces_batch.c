/* mem_forces_batch (MEM_BATCH cells, one per SIMD lane) equals mem_forces
 * cell by cell: forces to 1e-12 of the largest nodal force, energies to
 * 1e-12, for Skalak and neo-Hookean, with and without bending (the two
 * ways to the area/volume totals), and pack/unpack round trips; a cell
 * that breaks down is named.  mem_forces_batch_split gives the same total
 * force and, per term, the stresslet of mem_stresslet_cells over that
 * term's own forces (area and volume by their closed forms) to 1e-12 of
 * sum |f||x - x0| of the term (what the sum's round-off scales with).
 * A cell's split forces and stresslets are bitwise independent of its lane
 * and of the other cells in its batch. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_forces.h"
#include "mem_stresslet.h"
#include "rc_test.h"

static unsigned long long rng = 0x9E3779B97F4A7C15ULL;
static double urand(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) / 4503599627370496.0 - 1.0;
}

/* The split form against mem_forces with per-term arrays and
 * mem_stresslet_cells, cell by cell. */
static void split(mem_mesh_t *m, const mem_moduli_t *k, const double *x, const double *xb,
                  double *fb, const double *f, const char *what) {
  const int n = mem_mesh_nnodes(m), L = MEM_BATCH;
  const size_t s = 3 * (size_t)n;
  double *work = malloc(sizeof(double) * mem_forces_batch_work(m));
  double *ft = malloc(sizeof(double) * s * MEM_NTERMS), *fc = malloc(sizeof(double) * s);
  static double sb[MEM_BATCH][MEM_NTERMS][9];
  CHECK(mem_forces_batch_split(m, k, xb, fb, work, sb) == RC_OK, "%s: %s", what,
        rc_last_error());
  double fm = 0, dmax = 0, worst = 0;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++)
      for (int c = 0; c < L; c++) {
        const double a = f[c * s + 3 * i + d], b = fb[(3 * i + d) * L + c];
        fm = fmax(fm, fabs(a));
        dmax = fmax(dmax, fabs(a - b));
      }
  CHECK(dmax <= 1e-12 * fm, "%s: split total forces differ by %g", what, dmax / fm);
  const int off[2] = {0, n};
  for (int c = 0; c < L; c++) {
    double *const fp[MEM_NTERMS] = {ft, ft + s, ft + 2 * s, ft + 3 * s};
    CHECK(mem_forces(m, k, x + c * s, fc, fp, NULL, NULL) == RC_OK, "%s", rc_last_error());
    for (int t = 0; t < MEM_NTERMS; t++) {
      double ref[9] = {0}, big = 0, diff = 0;
      CHECK(mem_stresslet_cells(1, off, x + c * s, fp[t], NULL, NULL, ref) == RC_OK, "%s",
            rc_last_error());
      for (int q = 0; q < 9; q++) {
        big = fmax(big, fabs(ref[q]));
        diff = fmax(diff, fabs(ref[q] - sb[c][t][q]));
      }
      /* the scale of the sum: a penalty near its reference value has a
       * tensor that is round-off of terms this large */
      double scale = 0;
      for (int i = 0; i < n; i++) {
        const double *xi = x + c * s + 3 * i, *x0 = x + c * s, *g = fp[t] + 3 * i;
        scale += sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) *
                 sqrt(pow(xi[0] - x0[0], 2) + pow(xi[1] - x0[1], 2) + pow(xi[2] - x0[2], 2));
      }
      /* and a penalty's coefficient kappa (X - X0)/X0 comes from two
       * computations of X (here and in mem_forces) that agree to round-off
       * of X: a tensor error of ~1e-16 kappa X */
      if (t == MEM_TERM_AREA) scale += k->kappa_a * mem_mesh_area0(m);
      if (t == MEM_TERM_VOLUME) scale += k->kappa_v * mem_mesh_volume0(m);
      if (scale > 0) worst = fmax(worst, diff / scale);
      CHECK(diff <= 1e-12 * scale, "%s: cell %d, %s stresslet differs by %g (entries up to "
            "%g, sum scale %g)", what, c, mem_term_name((mem_term)t), diff, big, scale);
    }
  }
  printf("%-28s split: forces %.2e, stresslets %.2e of sum |f||x - x0|\n", what, dmax / fm, worst);
  free(work);
  free(ft);
  free(fc);
}

/* A cell's forces and stresslets do not depend on its lane or on the
 * other cells of its batch, to the bit: the lanes reversed, and a batch of
 * 3 cells whose unused lanes repeat the last (lbm_cells' part-filled
 * batch), give each cell the bits it has in the full batch in cell order.
 * Cells owned by position (mpi.md sec. 4) need this: a rank then batches
 * whichever cells it owns, and the results must not depend on P. */
static void lanes(mem_mesh_t *m, const mem_moduli_t *k, const double *const *xc,
                  const char *what) {
  const int n = mem_mesh_nnodes(m), L = MEM_BATCH;
  const size_t s = 3 * (size_t)n;
  double *xb = malloc(sizeof(double) * s * L), *fb = malloc(sizeof(double) * s * L);
  double *fr = malloc(sizeof(double) * s * L), *back = malloc(sizeof(double) * s * L);
  double *work = malloc(sizeof(double) * mem_forces_batch_work(m));
  static double s0[MEM_BATCH][MEM_NTERMS][9], s1[MEM_BATCH][MEM_NTERMS][9];
  const double *xs[MEM_BATCH];
  double *fs[MEM_BATCH];
  for (int j = 0; j < L; j++) {
    xs[j] = xc[j];
    fs[j] = back + j * s;
  }
  mem_batch_pack(m, xs, xb);
  CHECK(mem_forces_batch_split(m, k, xb, fb, work, s0) == RC_OK, "%s", rc_last_error());
  mem_batch_unpack(m, fb, fs);
  for (int pass = 0; pass < 2; pass++) {
    /* pass 0: lane j holds cell L-1-j; pass 1: cells 7, 2, 11 and then 11 repeated */
    const int part[3] = {7, 2, 11};
    for (int j = 0; j < L; j++) {
      const int c = pass == 0 ? L - 1 - j : part[j < 3 ? j : 2];
      xs[j] = xc[c];
      fs[j] = fr + c * s;
    }
    mem_batch_pack(m, xs, xb);
    CHECK(mem_forces_batch_split(m, k, xb, fb, work, s1) == RC_OK, "%s", rc_last_error());
    mem_batch_unpack(m, fb, fs);
    int same = 1;
    for (int j = 0; j < (pass == 0 ? L : 3); j++) {
      const int c = pass == 0 ? L - 1 - j : part[j];
      same &= !memcmp(fr + c * s, back + c * s, sizeof(double) * s);
      same &= !memcmp(s1[j], s0[c], sizeof s0[c]);
    }
    CHECK(same, "%s: a cell's forces or stresslets depend on its lane (%s)", what,
          pass == 0 ? "lanes reversed" : "a batch of 3 cells");
  }
  free(xb);
  free(fb);
  free(fr);
  free(back);
  free(work);
}

static void compare(mem_mesh_t *m, const mem_moduli_t *k, const char *what) {
  const int n = mem_mesh_nnodes(m), L = MEM_BATCH;
  const size_t s = 3 * (size_t)n;
  double *x = malloc(sizeof(double) * s * L), *f = malloc(sizeof(double) * s * L);
  double *xb = malloc(sizeof(double) * s * L), *fb = malloc(sizeof(double) * s * L);
  double *back = malloc(sizeof(double) * s * L);
  const double *xc[MEM_BATCH];
  double *fc[MEM_BATCH], *bc[MEM_BATCH], e[MEM_BATCH], eb[MEM_BATCH];
  const double *x0 = mem_mesh_reference_positions(m);
  for (int c = 0; c < L; c++) {
    for (size_t i = 0; i < s; i++)
      x[c * s + i] = x0[i] * (1 + 0.02 * c) + 0.05 * urand() + (i % 3 ? 0 : 3.0 * c);
    xc[c] = x + c * s;
    fc[c] = f + c * s;
    bc[c] = back + c * s;
    CHECK(mem_forces(m, k, xc[c], fc[c], NULL, NULL, &e[c]) == RC_OK, "%s",
          rc_last_error());
  }
  mem_batch_pack(m, xc, xb);
  mem_batch_unpack(m, xb, bc);
  CHECK(!memcmp(back, x, sizeof(double) * s * L), "%s: pack/unpack", what);
  CHECK(mem_forces_batch(m, k, xb, fb, eb) == RC_OK, "%s: %s", what,
        rc_last_error());
  mem_batch_unpack(m, fb, bc);
  double fm = 0, dmax = 0, emax = 0;
  for (size_t i = 0; i < s * L; i++) {
    fm = fmax(fm, fabs(f[i]));
    dmax = fmax(dmax, fabs(back[i] - f[i]));
  }
  for (int c = 0; c < L; c++) emax = fmax(emax, fabs(eb[c] - e[c]) / fabs(e[c]));
  printf("%-28s max |f| %.3e, batch - single %.2e (rel), energies %.2e\n", what,
         fm, dmax / fm, emax);
  CHECK(dmax <= 1e-12 * fm, "%s: batch forces differ by %g", what, dmax / fm);
  CHECK(emax <= 1e-12, "%s: batch energies differ by %g", what, emax);
  split(m, k, x, xb, fb, f, what);
  lanes(m, k, xc, what);
  /* A collapsed triangle in cell 5 of the batch is reported. */
  if (k->kappa_b != 0) {
    const int *t = mem_mesh_triangles(m);
    for (int d = 0; d < 3; d++)
      xb[(3 * t[1] + d) * L + 5] = xb[(3 * t[0] + d) * L + 5];
    CHECK(mem_forces_batch(m, k, xb, fb, eb) == RC_EUNSTABLE &&
              strstr(rc_last_error(), "lane 5"), "%s: %s", what, rc_last_error());
  }
  free(x);
  free(f);
  free(xb);
  free(fb);
  free(back);
}

int main(void) {
  mem_mesh_params_t p = mem_mesh_params_default();
  p.radius = 9;
  mem_mesh_t *m;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  mem_moduli_t k = mem_moduli_default();
  compare(m, &k, "rbc n=9, all terms");
  k.kappa_b = 0;
  compare(m, &k, "rbc n=9, no bending");
  k = mem_moduli_default();
  k.law = MEM_LAW_NEOHOOKEAN;
  compare(m, &k, "rbc n=9, neo-Hookean");
  mem_mesh_free(m);
  p.shape = MEM_SHAPE_SPHERE;
  p.subdivision = 3;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  k = mem_moduli_default();
  k.kappa_a = 0;
  compare(m, &k, "sphere n=3, no area term");
  mem_mesh_free(m);
  RC_TEST_END();
}
