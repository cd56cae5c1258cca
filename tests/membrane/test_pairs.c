/* Pair repulsion (paper eq_mem_force_int) and its stresslet
 * (eq_partStresslet_int): the linked-cell search against the O(N^2) brute
 * force on random configurations (periodic wrap, boundary-straddling cells,
 * two-cell periodic grids, nodes outside a bounded box), the force law,
 * momentum and angular-momentum conservation, the virial identity that ties
 * the interaction stresslet to eq_partStresslet_el, buffer reuse, the
 * one-cell case, the overlap guard and bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "mem_pairs.h"
#include "mem_stresslet.h"
#include "rc_test.h"

/* splitmix64: deterministic, portable. */
static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;
static double urand(void) {
  unsigned long long z = (rng_state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

typedef struct {
  int ncell, n;
  int *off;
  double *x;
} config_t;

/* ncell blobs of npc nodes uniformly in a ball of radius rad around centres
 * uniform in [lo, hi] per direction (so blobs straddle the box faces when
 * lo..hi reaches them); positions are NOT wrapped. */
static config_t make_blobs(int ncell, int npc, double rad, const double *lo,
                           const double *hi) {
  config_t c;
  c.ncell = ncell;
  c.n = ncell * npc;
  c.off = malloc((size_t)(ncell + 1) * sizeof(int));
  c.x = malloc((size_t)c.n * 3 * sizeof(double));
  for (int k = 0; k <= ncell; k++) c.off[k] = k * npc;
  for (int k = 0; k < ncell; k++) {
    double ctr[3];
    for (int a = 0; a < 3; a++) ctr[a] = lo[a] + (hi[a] - lo[a]) * urand();
    for (int i = c.off[k]; i < c.off[k + 1]; i++) {
      double v[3], r2;
      do {
        for (int a = 0; a < 3; a++) v[a] = 2.0 * urand() - 1.0;
        r2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
      } while (r2 > 1.0);
      for (int a = 0; a < 3; a++) c.x[3 * i + a] = ctr[a] + rad * v[a];
    }
  }
  return c;
}

static void config_free(config_t *c) {
  free(c->off);
  free(c->x);
}

static double maxabs(const double *v, size_t n) {
  double m = 0.0;
  for (size_t i = 0; i < n; i++)
    if (fabs(v[i]) > m) m = fabs(v[i]);
  return m;
}

static double maxdiff(const double *a, const double *b, size_t n) {
  double m = 0.0;
  for (size_t i = 0; i < n; i++)
    if (fabs(a[i] - b[i]) > m) m = fabs(a[i] - b[i]);
  return m;
}

/* Runs cell list and brute force on c and compares forces, stresslets,
 * pair counts and closest approach.  Returns the number of pairs. */
static long compare_with_brute(const mem_pairs_params_t *par, mem_pairs_t *h,
                               const config_t *c, const char *what) {
  size_t nf = 3 * (size_t)c->n, ns = 9 * (size_t)c->ncell;
  double *f1 = calloc(nf, sizeof(double)), *f2 = calloc(nf, sizeof(double));
  double *s1 = calloc(ns, sizeof(double)), *s2 = calloc(ns, sizeof(double));
  mem_pairs_stats_t st1, st2;
  rc_status r1 = mem_pairs_compute(h, c->ncell, c->off, c->x, f1, s1, &st1);
  rc_status r2 = mem_pairs_brute(par, c->ncell, c->off, c->x, f2, s2, &st2);
  CHECK(r1 == RC_OK && r2 == RC_OK, "%s: status %d %d (%s)", what, r1, r2,
        rc_last_error());
  double fs = maxabs(f2, nf), ss = maxabs(s2, ns);
  double ef = maxdiff(f1, f2, nf) / (fs > 0 ? fs : 1.0);
  double es = maxdiff(s1, s2, ns) / (ss > 0 ? ss : 1.0);
  CHECK(ef <= 1e-12,
        "%s: cell-list forces differ from brute force by %.3g "
        "(relative to max |f|)",
        what, ef);
  CHECK(es <= 1e-12,
        "%s: cell-list stresslets differ from brute force by "
        "%.3g (relative to max |s|)",
        what, es);
  CHECK(st1.npairs == st2.npairs, "%s: %ld pairs vs %ld (brute)", what,
        st1.npairs, st2.npairs);
  if (st2.npairs > 0) {
    CHECK_REL(st1.min_dist, st2.min_dist, 1e-12, "closest approach");
    CHECK(st1.min_cell[0] != st1.min_cell[1], "%s: closest pair in one cell",
          what);
  } else {
    CHECK(isinf(st1.min_dist), "%s: no pairs, min_dist inf", what);
  }
  printf("  %-34s %6d nodes %7ld pairs  d_min %.4f  err f %.1e  s %.1e\n", what,
         c->n, st1.npairs, st1.min_dist, ef, es);
  /* The serial loop and the OpenMP loop with 2 and 3 threads: all equal to
   * brute force, and the forces identical bit for bit (the same z-layer
   * phases run in every case, each node summing in the same order). */
  double *fg[3] = {NULL, NULL, NULL};
  const int thr[3] = {1, 2, 3};
  for (int t = 0; t < 3; t++) {
    mem_pairs_params_t pt = *par;
    pt.nthreads = thr[t];
    mem_pairs_t *ht = NULL;
    CHECK(mem_pairs_create(&pt, &ht) == RC_OK, "create: %s", rc_last_error());
    double *ft = calloc(nf, sizeof(double)), *stt = calloc(ns, sizeof(double));
    mem_pairs_stats_t sn;
    CHECK(mem_pairs_compute(ht, c->ncell, c->off, c->x, ft, stt, &sn) == RC_OK,
          "%s", rc_last_error());
    double eft = maxdiff(ft, f2, nf) / (fs > 0 ? fs : 1.0);
    double est = maxdiff(stt, s2, ns) / (ss > 0 ? ss : 1.0);
    CHECK(eft <= 1e-12 && est <= 1e-12,
          "%s, nthreads %d: f err %.3g, s err %.3g", what, thr[t], eft, est);
    CHECK(sn.npairs == st2.npairs && sn.min_dist == st1.min_dist,
          "%s, nthreads %d: %ld pairs, d_min %.17g vs %.17g", what, thr[t],
          sn.npairs, sn.min_dist, st1.min_dist);
    fg[t] = ft;
    free(stt);
    mem_pairs_free(ht);
  }
  CHECK(memcmp(fg[0], fg[1], nf * sizeof(double)) == 0 &&
            memcmp(fg[1], fg[2], nf * sizeof(double)) == 0,
        "%s: forces identical for 1, 2 and 3 threads", what);
  /* Cell ranges computed one by one (MPI ranks taking their cells): each
   * range's nodes and stresslets bitwise those of the whole call, the
   * others' untouched, the pair counts adding up to the whole's */
  if (c->ncell >= 3) {
    /* a fresh handle: the first list is then searched for one range only */
    mem_pairs_t *hr = NULL;
    CHECK(mem_pairs_create(par, &hr) == RC_OK, "create: %s", rc_last_error());
    double *fr = calloc(nf, sizeof(double)), *sr = calloc(ns, sizeof(double));
    const int cut[4] = {0, c->ncell / 3, c->ncell / 3 + 1, c->ncell};
    long npr = 0;
    for (int r = 0; r < 3; r++) {
      mem_pairs_stats_t sn;
      CHECK(mem_pairs_compute_range(hr, c->ncell, c->off, c->x, fr, sr, cut[r], cut[r + 1], &sn) ==
                RC_OK, "%s, range %d: %s", what, r, rc_last_error());
      npr += sn.npairs;
      const size_t a = 3 * (size_t)c->off[cut[r + 1]];
      int rest_zero = 1;
      for (size_t i = a; i < nf; i++) rest_zero &= fr[i] == 0.0;
      CHECK(rest_zero, "%s: range %d wrote past its cells", what, r);
    }
    CHECK(memcmp(fr, f1, nf * sizeof(double)) == 0 && memcmp(sr, s1, ns * sizeof(double)) == 0,
          "%s: forces and stresslets of 3 cell ranges bitwise the whole call's", what);
    CHECK(npr == st1.npairs, "%s: %ld pairs over the ranges, %ld in the whole call", what, npr,
          st1.npairs);
    CHECK(mem_pairs_compute_range(hr, c->ncell, c->off, c->x, fr, sr, 2, 1, NULL) == RC_EINPUT,
          "%s: a reversed range is refused", what);
    /* a list searched for one range only is not reused for all cells */
    memset(fr, 0, nf * sizeof(double));
    memset(sr, 0, ns * sizeof(double));
    CHECK(mem_pairs_compute(hr, c->ncell, c->off, c->x, fr, sr, NULL) == RC_OK, "%s: %s", what,
          rc_last_error());
    CHECK(memcmp(fr, f1, nf * sizeof(double)) == 0 && memcmp(sr, s1, ns * sizeof(double)) == 0,
          "%s: the whole call after range calls bitwise the first whole call", what);
    CHECK(mem_pairs_builds(hr) == 4, "%s: %ld list builds for 3 ranges and the whole (4 expected)",
          what, mem_pairs_builds(hr));
    /* Scattered sets (ranks owning cells by centroid): the even cells, then
     * the odd ones, on a fresh handle, bitwise the whole call; the odd
     * cells' call needs a new list, and a subset of the last set's cells
     * (every third odd cell) reuses it */
    mem_pairs_t *hs = NULL;
    CHECK(mem_pairs_create(par, &hs) == RC_OK, "create: %s", rc_last_error());
    memset(fr, 0, nf * sizeof(double));
    memset(sr, 0, ns * sizeof(double));
    int *sel = malloc(sizeof(int) * (size_t)c->ncell);
    long nps = 0;
    for (int parity = 0; parity < 2; parity++) {
      int nsel = 0;
      for (int k = parity; k < c->ncell; k += 2) sel[nsel++] = k;
      mem_pairs_stats_t sn;
      CHECK(mem_pairs_compute_cells(hs, c->ncell, c->off, c->x, fr, sr, nsel, sel, &sn) == RC_OK,
            "%s, parity %d: %s", what, parity, rc_last_error());
      nps += sn.npairs;
      int others_zero = 1; /* the other parity's nodes untouched so far */
      for (int k = 1 - parity; k < c->ncell && parity == 0; k += 2)
        for (int i = 3 * c->off[k]; i < 3 * c->off[k + 1]; i++) others_zero &= fr[i] == 0.0;
      CHECK(others_zero, "%s: the even cells' call wrote to an odd cell", what);
    }
    CHECK(memcmp(fr, f1, nf * sizeof(double)) == 0 && memcmp(sr, s1, ns * sizeof(double)) == 0,
          "%s: forces and stresslets of the even and the odd cells bitwise the whole call's", what);
    CHECK(nps == st1.npairs, "%s: %ld pairs over even and odd cells, %ld in the whole call", what,
          nps, st1.npairs);
    CHECK(mem_pairs_builds(hs) == 2, "%s: %ld list builds for even then odd cells (2 expected)",
          what, mem_pairs_builds(hs));
    /* the same odd cells again: reused unless the skin is clamped to 0 (a
     * box too small for it), where every call builds */
    double *fsub = calloc(nf, sizeof(double)), *ssub = calloc(ns, sizeof(double));
    CHECK(mem_pairs_compute_cells(hs, c->ncell, c->off, c->x, fsub, ssub, (c->ncell) / 2, sel, NULL) ==
              RC_OK, "%s: %s", what, rc_last_error());
    const long reuse = mem_pairs_builds(hs) == 2, builds = mem_pairs_builds(hs);
    memset(fsub, 0, nf * sizeof(double));
    memset(ssub, 0, ns * sizeof(double));
    int nsub = 0;
    for (int k = 1; k < c->ncell; k += 6) sel[nsub++] = k;
    CHECK(mem_pairs_compute_cells(hs, c->ncell, c->off, c->x, fsub, ssub, nsub, sel, NULL) ==
              RC_OK, "%s: %s", what, rc_last_error());
    CHECK(!reuse || mem_pairs_builds(hs) == builds,
          "%s: a subset of the listed cells rebuilt the list", what);
    int sub_same = 1;
    for (int q = 0; q < nsub; q++) {
      const int k = sel[q];
      sub_same &= memcmp(fsub + 3 * c->off[k], f1 + 3 * c->off[k],
                         sizeof(double) * 3 * (size_t)(c->off[k + 1] - c->off[k])) == 0 &&
                  memcmp(ssub + 9 * k, s1 + 9 * k, sizeof(double) * 9) == 0;
    }
    CHECK(sub_same, "%s: a subset from the reused list bitwise the whole call", what);
    const int unsorted[2] = {2, 1}, outside[1] = {c->ncell};
    CHECK(mem_pairs_compute_cells(hs, c->ncell, c->off, c->x, fsub, ssub, 2, unsorted, NULL) ==
              RC_EINPUT && strstr(rc_last_error(), "ascend") != NULL,
          "%s: a selection out of order is refused (%s)", what, rc_last_error());
    CHECK(mem_pairs_compute_cells(hs, c->ncell, c->off, c->x, fsub, ssub, 1, outside, NULL) ==
              RC_EINPUT, "%s: a cell past the last is refused", what);
    /* Partners (MPI: the cells a rank keeps exact): the first third's
     * forces from the cells within reach of them only, the others'
     * positions made NaN (they must not be read): bitwise the whole call;
     * a selected cell outside the partners is refused */
    {
      const int k1 = c->ncell / 3 > 0 ? c->ncell / 3 : 1;
      unsigned char *pm = calloc((size_t)c->ncell, 1);
      double *xp = malloc(sizeof(double) * nf);
      memcpy(xp, c->x, sizeof(double) * nf);
      const double reach = par->cutoff + 0.5;
      for (int k = 0; k < c->ncell; k++) {
        pm[k] = k < k1;
        for (int i = c->off[k]; i < c->off[k + 1] && !pm[k]; i++)
          for (int j = c->off[0]; j < c->off[k1] && !pm[k]; j++) {
            double d2 = 0;
            for (int a = 0; a < 3; a++) {
              double d = c->x[3 * i + a] - c->x[3 * j + a];
              if (par->periodic[a]) d -= par->box[a] * nearbyint(d / par->box[a]);
              d2 += d * d;
            }
            pm[k] = d2 < reach * reach;
          }
      }
      int npart = 0;
      for (int k = 0; k < c->ncell; k++) {
        npart += pm[k];
        for (int i = 3 * c->off[k]; i < 3 * c->off[k + 1] && !pm[k]; i++) xp[i] = NAN;
      }
      mem_pairs_t *hp = NULL;
      CHECK(mem_pairs_create(par, &hp) == RC_OK, "create: %s", rc_last_error());
      CHECK(mem_pairs_set_partners(hp, c->ncell, pm) == RC_OK, "%s", rc_last_error());
      double *fp = calloc(nf, sizeof(double)), *sp = calloc(ns, sizeof(double));
      int nsp = 0;
      for (int k = 0; k < k1; k++) sel[nsp++] = k;
      CHECK(mem_pairs_compute_cells(hp, c->ncell, c->off, xp, fp, sp, nsp, sel, NULL) == RC_OK,
            "%s, partners: %s", what, rc_last_error());
      CHECK(memcmp(fp, f1, sizeof(double) * 3 * (size_t)c->off[k1]) == 0 &&
                memcmp(sp, s1, sizeof(double) * 9 * (size_t)k1) == 0,
            "%s: %d cells' forces from %d partners (the rest NaN) bitwise the whole call's", what,
            k1, npart);
      printf("  %-34s %d cells from %d partners of %d\n", what, k1, npart, c->ncell);
      const int last[1] = {c->ncell - 1};
      CHECK(pm[c->ncell - 1] ||
                mem_pairs_compute_cells(hp, c->ncell, c->off, xp, fp, sp, 1, last, NULL) ==
                    RC_EINPUT,
            "%s: a selected cell outside the partners is refused", what);
      free(fp);
      free(sp);
      free(xp);
      free(pm);
      mem_pairs_free(hp);
    }
    free(fsub);
    free(ssub);
    free(sel);
    mem_pairs_free(hs);
    mem_pairs_free(hr);
    free(fr);
    free(sr);
  }
  for (int t = 0; t < 3; t++) free(fg[t]);
  free(f1);
  free(f2);
  free(s1);
  free(s2);
  return st1.npairs;
}

static void test_force_law(void) {
  mem_pairs_params_t par = mem_pairs_params_default();
  par.box[0] = par.box[1] = par.box[2] = 10.0;
  par.kappa_int = 0.7;
  const double ds[] = {0.5, 0.25, 0.9, 0.999, 1.0, 1.2, 3.0};
  for (size_t q = 0; q < sizeof ds / sizeof ds[0]; q++) {
    double d = ds[q];
    /* Tilted direction inside the cutoff; along x (exact distance) at and
     * beyond it, so that d = 1.0 is exactly the cutoff. */
    double e[3] = {0.48, -0.6, 0.64};
    if (d >= 1.0) e[0] = 1.0, e[1] = e[2] = 0.0;
    int off[3] = {0, 1, 2};
    double x[6] = {5.0,           5.0, 5.0, 5.0 - d * e[0], 5.0 - d * e[1],
                   5.0 - d * e[2]};
    /* Expected values from the distance actually represented, since
     * d^-2 - 1 loses digits near the cutoff. */
    d = sqrt((x[0] - x[3]) * (x[0] - x[3]) + (x[1] - x[4]) * (x[1] - x[4]) +
             (x[2] - x[5]) * (x[2] - x[5]));
    for (int a = 0; a < 3; a++) e[a] = (x[a] - x[3 + a]) / d;
    double f[6] = {0}, s[18] = {0};
    mem_pairs_t *h = NULL;
    CHECK(mem_pairs_create(&par, &h) == RC_OK, "create: %s", rc_last_error());
    CHECK(mem_pairs_compute(h, 2, off, x, f, s, NULL) == RC_OK, "compute: %s",
          rc_last_error());
    /* r = x_0 - x_1 = d e: node 0 is pushed along +e (repulsion). */
    double mag = d < 1.0 ? par.kappa_int * (1.0 / (d * d) - 1.0) : 0.0;
    double fm;
    CHECK(mem_pairs_force_magnitude(&par, d, &fm) == RC_OK, "magnitude");
    if (mag > 0) {
      CHECK_REL(fm, mag, 1e-14, "|F|(d)");
      for (int a = 0; a < 3; a++) {
        CHECK_REL(f[a], mag * e[a], 1e-13, "F on node 0 = kappa (d^-2 - 1) e");
        CHECK_REL(f[3 + a], -mag * e[a], 1e-13, "F on node 1 = -F on node 0");
      }
      /* W = -F_0 (x) r = -mag d e e, half to each cell. */
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
          double w = -0.5 * mag * d * e[a] * e[b];
          CHECK_REL(s[3 * a + b], w, 1e-13, "stresslet of cell 0");
          CHECK_REL(s[9 + 3 * a + b], w, 1e-13, "stresslet of cell 1");
        }
      mem_stress_derived_t dv;
      mem_stress_derived(s, &dv);
      CHECK(dv.pi > 0.0, "repulsion gives a positive particle pressure: %g",
            dv.pi);
    } else {
      CHECK(fm == 0.0, "no force at d = %g >= cutoff: %g", d, fm);
      CHECK(maxabs(f, 6) == 0.0 && maxabs(s, 18) == 0.0,
            "zero force and stresslet beyond the cutoff (d = %g)", d);
    }
    mem_pairs_free(h);
  }
  /* Other cutoff: force-shifted, F(r_c) = 0. */
  par.cutoff = 1.5;
  double fm;
  mem_pairs_force_magnitude(&par, 0.6, &fm);
  CHECK_REL(fm, 0.7 * (1.0 / 0.36 - 1.0 / 2.25), 1e-14, "|F|(0.6), r_c 1.5");
  mem_pairs_force_magnitude(&par, 1.5 * (1 - 1e-9), &fm);
  CHECK(fm < 1e-8, "force vanishes continuously at r_c: %g", fm);
  /* Cap. */
  par.cutoff = 1.0;
  par.f_cap = 2.0;
  mem_pairs_force_magnitude(&par, 0.1, &fm);
  CHECK_REL(fm, 2.0, 1e-15, "capped force");
}

static void test_vs_brute(void) {
  printf("cell list vs brute force:\n");
  /* a. x, y periodic, z bounded; blobs straddle every face. */
  {
    mem_pairs_params_t par = mem_pairs_params_default();
    par.box[0] = 12.0;
    par.box[1] = 10.0;
    par.box[2] = 8.0;
    par.kappa_int = 0.3;
    double lo[3] = {-0.5, -0.5, 0.5}, hi[3] = {12.5, 10.5, 7.5};
    config_t c = make_blobs(40, 30, 1.5, lo, hi);
    mem_pairs_t *h = NULL;
    mem_pairs_create(&par, &h);
    long np = compare_with_brute(&par, h, &c, "xy periodic, unwrapped");
    CHECK(np > 200, "enough pairs to be a test: %ld", np);
    /* Same configuration, every node shifted by random whole periods in x
     * and y: forces and stresslets must not change. */
    size_t nf = 3 * (size_t)c.n;
    double *f0 = calloc(nf, sizeof(double)), *f1 = calloc(nf, sizeof(double));
    double *s0 = calloc(9 * 40, sizeof(double)),
           *s1 = calloc(9 * 40, sizeof(double));
    mem_pairs_compute(h, c.ncell, c.off, c.x, f0, s0, NULL);
    for (int i = 0; i < c.n; i++) {
      c.x[3 * i] += par.box[0] * (double)((int)(urand() * 5.0) - 2);
      c.x[3 * i + 1] += par.box[1] * (double)((int)(urand() * 5.0) - 2);
    }
    compare_with_brute(&par, h, &c, "xy periodic, random images");
    mem_pairs_compute(h, c.ncell, c.off, c.x, f1, s1, NULL);
    CHECK(maxdiff(f0, f1, nf) <= 1e-12 * maxabs(f0, nf),
          "forces invariant under periodic images: %.3g",
          maxdiff(f0, f1, nf) / maxabs(f0, nf));
    CHECK(maxdiff(s0, s1, 360) <= 1e-12 * maxabs(s0, 360),
          "stresslets invariant under periodic images");
    free(f0);
    free(f1);
    free(s0);
    free(s1);
    mem_pairs_free(h);
    config_free(&c);
  }
  /* b. Fully periodic, tiny box: 2 and 3 grid cells per direction, where
   * the -1/+1 neighbours coincide (deduplication). */
  {
    mem_pairs_params_t par = mem_pairs_params_default();
    par.box[0] = 2.5;
    par.box[1] = 3.5;
    par.box[2] = 2.0;
    par.periodic[2] = 1;
    double lo[3] = {0, 0, 0}, hi[3] = {2.5, 3.5, 2.0};
    config_t c = make_blobs(6, 12, 0.8, lo, hi);
    mem_pairs_t *h = NULL;
    mem_pairs_create(&par, &h);
    compare_with_brute(&par, h, &c, "xyz periodic, 2x3x2 grid");
    mem_pairs_free(h);
    config_free(&c);
  }
  /* c. Nothing periodic, shifted origin, cutoff 1.3, nodes outside the box
   * (binned into the edge layer). */
  {
    mem_pairs_params_t par = mem_pairs_params_default();
    par.box[0] = 9.0;
    par.box[1] = 7.0;
    par.box[2] = 6.0;
    par.origin[0] = -3.0;
    par.origin[1] = 1.0;
    par.origin[2] = 0.5;
    par.periodic[0] = par.periodic[1] = 0;
    par.cutoff = 1.3;
    double lo[3] = {-4.0, 0.0, -0.5}, hi[3] = {7.0, 9.0, 7.5};
    config_t c = make_blobs(30, 25, 1.4, lo, hi);
    mem_pairs_t *h = NULL;
    mem_pairs_create(&par, &h);
    compare_with_brute(&par, h, &c, "bounded, origin, r_c 1.3, outside");
    mem_pairs_free(h);
    config_free(&c);
  }
  /* d. Fully periodic, shifted origin, denser. */
  {
    mem_pairs_params_t par = mem_pairs_params_default();
    par.box[0] = 7.3;
    par.box[1] = 6.1;
    par.box[2] = 5.2;
    par.origin[0] = 100.0;
    par.origin[2] = -7.0;
    par.periodic[2] = 1;
    double lo[3] = {90, -10, -20}, hi[3] = {110, 10, 10};
    config_t c = make_blobs(25, 40, 1.2, lo, hi);
    mem_pairs_t *h = NULL;
    mem_pairs_create(&par, &h);
    compare_with_brute(&par, h, &c, "xyz periodic, far images");
    mem_pairs_free(h);
    config_free(&c);
  }
}

/* Newton's third law, zero net torque (central forces), symmetric
 * stresslets, and the virial identity: summed over cells, the interaction
 * stresslet equals -sum_i f_i (x) x_i with absolute positions, i.e. what
 * eq_partStresslet_el gives for these forces; and that again equals the sum
 * of mem_stresslet_cells (about node means) plus -F_k (x) x_c,k. */
static void test_conservation(void) {
  mem_pairs_params_t par = mem_pairs_params_default();
  par.box[0] = par.box[1] = par.box[2] = 10.0;
  par.periodic[0] = par.periodic[1] = 0;
  par.kappa_int = 1.0;
  double lo[3] = {1.5, 1.5, 1.5}, hi[3] = {8.5, 8.5, 8.5};
  config_t c = make_blobs(30, 30, 1.5, lo, hi);
  size_t nf = 3 * (size_t)c.n;
  double *f = calloc(nf, sizeof(double));
  double *s = calloc(9 * (size_t)c.ncell, sizeof(double));
  mem_pairs_t *h = NULL;
  mem_pairs_create(&par, &h);
  CHECK(mem_pairs_compute(h, c.ncell, c.off, c.x, f, s, NULL) == RC_OK, "%s",
        rc_last_error());
  double fscale = maxabs(f, nf), xmax = maxabs(c.x, nf);
  double net[3] = {0, 0, 0}, tq[3] = {0, 0, 0}, vir[9] = {0}, ssum[9] = {0};
  for (int i = 0; i < c.n; i++) {
    const double *xi = c.x + 3 * i, *fi = f + 3 * i;
    for (int a = 0; a < 3; a++) net[a] += fi[a];
    tq[0] += xi[1] * fi[2] - xi[2] * fi[1];
    tq[1] += xi[2] * fi[0] - xi[0] * fi[2];
    tq[2] += xi[0] * fi[1] - xi[1] * fi[0];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) vir[3 * a + b] -= fi[a] * xi[b];
  }
  CHECK(maxabs(net, 3) <= 1e-12 * fscale, "net force %.3g (max |f| %.3g)",
        maxabs(net, 3), fscale);
  CHECK(maxabs(tq, 3) <= 1e-12 * fscale * xmax, "net torque %.3g (scale %.3g)",
        maxabs(tq, 3), fscale * xmax);
  double asym = 0.0;
  for (int k = 0; k < c.ncell; k++) {
    const double *sk = s + 9 * k;
    for (int q = 0; q < 9; q++) ssum[q] += sk[q];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        asym = fmax(asym, fabs(sk[3 * a + b] - sk[3 * b + a]));
  }
  double smax = maxabs(ssum, 9);
  CHECK(asym <= 1e-14 * smax, "per-cell stresslets symmetric: %.3g", asym);
  CHECK(maxdiff(ssum, vir, 9) <= 1e-12 * smax,
        "sum of interaction stresslets = -sum f (x) x: %.3g",
        maxdiff(ssum, vir, 9) / smax);
  /* Through mem_stresslet (node-mean centres). */
  double *sc = calloc(9 * (size_t)c.ncell, sizeof(double)), alt[9] = {0};
  CHECK(mem_stresslet_cells(c.ncell, c.off, c.x, f, NULL, NULL, sc) == RC_OK,
        "%s", rc_last_error());
  for (int k = 0; k < c.ncell; k++) {
    double xc[3], fk[3] = {0, 0, 0};
    int nk = c.off[k + 1] - c.off[k];
    mem_stresslet_centre(nk, c.x + 3 * c.off[k], NULL, NULL, xc);
    for (int i = c.off[k]; i < c.off[k + 1]; i++)
      for (int a = 0; a < 3; a++) fk[a] += f[3 * i + a];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        alt[3 * a + b] += sc[9 * k + 3 * a + b] - fk[a] * xc[b];
  }
  CHECK(maxdiff(alt, vir, 9) <= 1e-12 * smax,
        "mem_stresslet of the pair forces + centre terms = virial: %.3g",
        maxdiff(alt, vir, 9) / smax);
  free(sc);
  free(f);
  free(s);
  mem_pairs_free(h);
  config_free(&c);
}

/* One handle through small, large and small systems: buffers grow, results
 * stay exact. */
static void test_reuse(void) {
  mem_pairs_params_t par = mem_pairs_params_default();
  par.box[0] = par.box[1] = 15.0;
  par.box[2] = 10.0;
  mem_pairs_t *h = NULL;
  mem_pairs_create(&par, &h);
  const int nc[3] = {5, 120, 8}, npc[3] = {20, 40, 15};
  for (int t = 0; t < 3; t++) {
    /* The last system is packed near the z wall to have pairs. */
    double lo[3] = {0, 0, 1}, hi[3] = {15, 15, 9};
    if (t == 2)
      lo[0] = 12.0, hi[0] = 17.0, lo[1] = 6.0, hi[1] = 9.0, hi[2] = 3.0;
    config_t c = make_blobs(nc[t], npc[t], 1.3, lo, hi);
    char what[64];
    snprintf(what, sizeof what, "reuse %d: %d cells", t, nc[t]);
    compare_with_brute(&par, h, &c, what);
    config_free(&c);
  }
  mem_pairs_free(h);
}

/* No allocation in steady state: after the first call, further calls with
 * the same or fewer nodes leave the heap untouched (glibc mallinfo2; under
 * the sanitizers the count may read 0, which passes trivially). */
static size_t heap_in_use(void) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 33)
  struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
#else
  return 0;
#endif
}

static void test_no_steady_allocation(void) {
  const int thr[2] = {1, 2};
  for (int t = 0; t < 2; t++) {
    mem_pairs_params_t par = mem_pairs_params_default();
    par.box[0] = par.box[1] = 12.0;
    par.box[2] = 8.0;
    par.nthreads = thr[t];
    double lo[3] = {0, 0, 1}, hi[3] = {12, 12, 7};
    config_t c = make_blobs(30, 40, 1.5, lo, hi);
    double *f = calloc(3 * (size_t)c.n, sizeof(double));
    double *s = calloc(9 * (size_t)c.ncell, sizeof(double));
    mem_pairs_t *h = NULL;
    mem_pairs_create(&par, &h);
    /* one round of both sizes first: the OpenMP team of each parallel
     * region is allocated and freed per call, and glibc's per-thread cache
     * can shift the in-use count by one chunk the first time that cycles
     * (seen after the cell-set tests above; no call of ours allocated) */
    mem_pairs_compute(h, c.ncell, c.off, c.x, f, s, NULL);
    mem_pairs_compute(h, c.ncell / 2, c.off, c.x, f, s, NULL);
    mem_pairs_compute(h, c.ncell, c.off, c.x, f, s, NULL);
    size_t before = heap_in_use();
    for (int rep = 0; rep < 3; rep++) {
      CHECK(mem_pairs_compute(h, c.ncell, c.off, c.x, f, s, NULL) == RC_OK,
            "%s", rc_last_error());
      /* fewer cells: still no allocation */
      CHECK(mem_pairs_compute(h, c.ncell / 2, c.off, c.x, f, s, NULL) == RC_OK,
            "%s", rc_last_error());
    }
    size_t after = heap_in_use();
    CHECK(after == before,
          "nthreads %d: steady-state calls allocate (%zu -> %zu bytes)", thr[t],
          before, after);
    free(f);
    free(s);
    mem_pairs_free(h);
    config_free(&c);
  }
}

static void test_one_cell(void) {
  mem_pairs_params_t par = mem_pairs_params_default();
  par.box[0] = par.box[1] = par.box[2] = 5.0;
  mem_pairs_t *h = NULL;
  CHECK(mem_pairs_create(&par, &h) == RC_OK, "create");
  int off[2] = {0, 3};
  double x[9] = {1, 1, 1, 1.1, 1, 1, 1, 1.2, 1}, f[9] = {0};
  mem_pairs_stats_t st;
  CHECK(mem_pairs_compute(h, 1, off, x, f, NULL, &st) == RC_OK, "one cell");
  CHECK(maxabs(f, 9) == 0.0 && st.npairs == 0 && isinf(st.min_dist),
        "one cell: no pairs, no force (nodes of one cell never repel)");
  CHECK(mem_pairs_compute(h, 0, NULL, NULL, NULL, NULL, &st) == RC_OK,
        "zero cells");
  mem_pairs_free(h);
  mem_pairs_free(NULL); /* NULL-safe */
}

static void test_guard_and_input(void) {
  mem_pairs_params_t par = mem_pairs_params_default();
  par.box[0] = par.box[1] = par.box[2] = 5.0;
  mem_pairs_t *h = NULL;
  mem_pairs_create(&par, &h);
  /* Cell 1's node 1 sits on cell 2's node 0; another pair is normal. */
  int off[4] = {0, 2, 4, 6};
  double x[18] = {1.0, 1.0, 1.0, 3.0, 3.0, 3.0, 1.5, 1.0, 1.0,
                  2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.5, 4.5, 4.5};
  double f[18] = {0};
  mem_pairs_stats_t st;
  rc_status r = mem_pairs_compute(h, 3, off, x, f, NULL, &st);
  CHECK(r == RC_EUNSTABLE, "overlapping nodes: status %d", r);
  CHECK(strstr(rc_last_error(), "node 1 of cell 1 (global node 3)") != NULL &&
            strstr(rc_last_error(), "node 0 of cell 2 (global node 4)") != NULL,
        "message names both cells and nodes: %s", rc_last_error());
  CHECK(st.min_dist == 0.0, "closest approach reported: %g", st.min_dist);
  int finite = 1;
  for (int q = 0; q < 18; q++) finite &= isfinite(f[q]);
  CHECK(finite, "forces stay finite after the guard trips");
  CHECK_REL(f[0], -3.0, 1e-14, "the other pair still gets its force");
  double fb[18] = {0};
  r = mem_pairs_brute(&par, 3, off, x, fb, NULL, NULL);
  CHECK(r == RC_EUNSTABLE, "brute force guard too: %d", r);

  /* Non-finite position. */
  x[3 * 5 + 1] = NAN;
  x[3] = 3.0;
  r = mem_pairs_compute(h, 3, off, x, f, NULL, NULL);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "node 1 of cell 2"),
        "NaN position: %d %s", r, rc_last_error());
  /* Bad off[]. */
  int boff[4] = {0, 3, 2, 6};
  x[3 * 5 + 1] = 4.5;
  r = mem_pairs_compute(h, 3, boff, x, f, NULL, NULL);
  CHECK(r == RC_EINPUT, "decreasing off[]: %d", r);
  mem_pairs_free(h);

  /* Bad parameters. */
  mem_pairs_params_t bp = par;
  bp.cutoff = -1.0;
  h = (mem_pairs_t *)&bp; /* must be reset to NULL on failure */
  r = mem_pairs_create(&bp, &h);
  CHECK(r == RC_EINPUT && h == NULL && strstr(rc_last_error(), "cutoff"),
        "negative cutoff: %d %s", r, rc_last_error());
  bp = par;
  bp.box[1] = 1.5;
  r = mem_pairs_create(&bp, &h);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "L_y"),
        "periodic box below 2 r_c: %s", rc_last_error());
  bp = par;
  bp.box[2] = 0.0;
  CHECK(mem_pairs_create(&bp, &h) == RC_EINPUT, "zero box length");
  bp = par;
  bp.cutoff = NAN;
  CHECK(mem_pairs_create(&bp, &h) == RC_EINPUT, "NaN cutoff");
  CHECK(mem_pairs_create(NULL, &h) == RC_EINPUT, "NULL params");
}

/* Throughput on a suspension-like configuration: 256 spheres of 812 nodes
 * (radius 3.9, spacing ~0.5) on a jittered lattice of pitch 8, so that
 * neighbouring surfaces come within the cutoff. Printed, not asserted. */
static void test_timing(void) {
  const int nside[3] = {8, 8, 4}, npc = 812;
  int ncell = nside[0] * nside[1] * nside[2];
  mem_pairs_params_t par = mem_pairs_params_default();
  par.box[0] = 8.0 * nside[0];
  par.box[1] = 8.0 * nside[1];
  par.box[2] = 8.0 * nside[2];
  config_t c;
  c.ncell = ncell;
  c.n = ncell * npc;
  c.off = malloc((size_t)(ncell + 1) * sizeof(int));
  c.x = malloc((size_t)c.n * 3 * sizeof(double));
  int k = 0;
  for (int iz = 0; iz < nside[2]; iz++)
    for (int iy = 0; iy < nside[1]; iy++)
      for (int ix = 0; ix < nside[0]; ix++, k++) {
        c.off[k] = k * npc;
        double ctr[3] = {8.0 * ix + 4.0 + 0.3 * (urand() - 0.5),
                         8.0 * iy + 4.0 + 0.3 * (urand() - 0.5),
                         8.0 * iz + 4.0 + 0.3 * (urand() - 0.5)};
        for (int i = 0; i < npc; i++) {
          /* Fibonacci sphere. */
          double zz = 1.0 - (2.0 * i + 1.0) / npc, rr = sqrt(1.0 - zz * zz);
          double ph = 2.399963229728653 * i;
          double *xi = c.x + 3 * ((size_t)k * npc + i);
          xi[0] = ctr[0] + 3.9 * rr * cos(ph);
          xi[1] = ctr[1] + 3.9 * rr * sin(ph);
          xi[2] = ctr[2] + 3.9 * zz;
        }
      }
  c.off[ncell] = c.n;
  double *f = calloc(3 * (size_t)c.n, sizeof(double));
  double *s = calloc(9 * (size_t)ncell, sizeof(double));
  const int thr[2] = {1, 0};
  for (int t = 0; t < 2; t++) {
    par.nthreads = thr[t];
    mem_pairs_t *h = NULL;
    mem_pairs_create(&par, &h);
    mem_pairs_stats_t st;
    /* Wall time, and the process CPU time (all threads), which is less
     * disturbed by other jobs on a shared machine. */
    double best = INFINITY, best_cpu = INFINITY;
    for (int rep = 0; rep < 5; rep++) {
      struct timespec t0, t1, c0, c1;
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
      clock_gettime(CLOCK_MONOTONIC, &t0);
      rc_status r = mem_pairs_compute(h, ncell, c.off, c.x, f, s, &st);
      clock_gettime(CLOCK_MONOTONIC, &t1);
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
      CHECK(r == RC_OK, "timing run: %s", rc_last_error());
      double dt = (double)(t1.tv_sec - t0.tv_sec) +
                  1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
      double dc = (double)(c1.tv_sec - c0.tv_sec) +
                  1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
      if (dt < best) best = dt;
      if (dc < best_cpu) best_cpu = dc;
    }
    CHECK(st.npairs > 0, "the timing configuration has pairs");
    printf(
        "timing: %d cells x %d nodes, %ld pairs, nthreads %s: best of 5 "
        "wall %.2f ms = %.1f ns/node, cpu %.1f ns/node (with stresslets)\n",
        ncell, npc, st.npairs, thr[t] ? "1 (serial)" : "0 (OpenMP default)",
        1e3 * best, 1e9 * best / c.n, 1e9 * best_cpu / c.n);
    mem_pairs_free(h);
  }
  free(f);
  free(s);
  config_free(&c);
}

/* The neighbour list (skin 0.3): reused while every node has moved less
 * than skin/2, rebuilt after.  Reused or new, the forces and stresslets are
 * the same bits (sorted rows), and always the brute-force ones: blobs
 * drifting through each other and across the periodic faces, each step
 * checked, including pairs that came from beyond cutoff + skin. */
static void test_list(void) {
  printf("neighbour list reuse:\n");
  mem_pairs_params_t par = mem_pairs_params_default();
  par.box[0] = 10.0;
  par.box[1] = 9.0;
  par.box[2] = 8.0;
  par.kappa_int = 0.2;
  CHECK(par.skin == 0.3, "default skin 0.3: %g", par.skin);
  double lo[3] = {0, 0, 1.5}, hi[3] = {10, 9, 6.5};
  config_t c = make_blobs(24, 25, 1.2, lo, hi);
  const size_t nf = 3 * (size_t)c.n, ns = 9 * (size_t)c.ncell;
  double *f1 = malloc(nf * sizeof(double)), *f2 = malloc(nf * sizeof(double));
  double *fb = malloc(nf * sizeof(double)), *s1 = malloc(ns * sizeof(double));
  double *s2 = malloc(ns * sizeof(double)), *sb = malloc(ns * sizeof(double));
  double *vel = malloc(3 * (size_t)c.ncell * sizeof(double));
  for (int k = 0; k < 3 * c.ncell; k++) vel[k] = 0.04 * (2.0 * urand() - 1.0);
  mem_pairs_t *h = NULL;
  CHECK(mem_pairs_create(&par, &h) == RC_OK, "create");
  long reused = 0, bad = 0, mism = 0, pairs = 0;
  for (int step = 0; step < 120; step++) {
    long b0 = mem_pairs_builds(h);
    memset(f1, 0, nf * sizeof(double));
    memset(s1, 0, ns * sizeof(double));
    memset(f2, 0, nf * sizeof(double));
    memset(s2, 0, ns * sizeof(double));
    memset(fb, 0, nf * sizeof(double));
    memset(sb, 0, ns * sizeof(double));
    mem_pairs_stats_t st1, stb;
    rc_status r1 = mem_pairs_compute(h, c.ncell, c.off, c.x, f1, s1, &st1);
    reused += mem_pairs_builds(h) == b0;
    mem_pairs_t *fresh = NULL;
    mem_pairs_create(&par, &fresh);
    rc_status r2 = mem_pairs_compute(fresh, c.ncell, c.off, c.x, f2, s2, NULL);
    mem_pairs_free(fresh);
    rc_status rb = mem_pairs_brute(&par, c.ncell, c.off, c.x, fb, sb, &stb);
    if (r1 != RC_OK || r2 != RC_OK || rb != RC_OK) {
      bad++;
      break;
    }
    mism += memcmp(f1, f2, nf * sizeof(double)) != 0 || memcmp(s1, s2, ns * sizeof(double)) != 0;
    double fs = maxabs(fb, nf), ss = maxabs(sb, ns);
    if (maxdiff(f1, fb, nf) > 1e-12 * (fs > 0 ? fs : 1) ||
        maxdiff(s1, sb, ns) > 1e-12 * (ss > 0 ? ss : 1) || st1.npairs != stb.npairs)
      bad++;
    pairs += st1.npairs;
    for (int k = 0; k < c.ncell; k++) /* rigid drifts, unwrapped */
      for (int i = c.off[k]; i < c.off[k + 1]; i++)
        for (int a = 0; a < 3; a++) c.x[3 * i + a] += vel[3 * k + a];
  }
  printf("  120 steps: %ld pairs in all, list reused on %ld steps, %ld builds\n", pairs,
         reused, mem_pairs_builds(h));
  CHECK(bad == 0, "%ld steps differ from brute force", bad);
  CHECK(mism == 0, "%ld steps: a reused list gives other bits than a new one", mism);
  CHECK(reused > 60 && mem_pairs_builds(h) > 10, "the list is reused (%ld) and rebuilt (%ld)",
        reused, mem_pairs_builds(h));
  CHECK(pairs > 1000, "enough pairs to be a test: %ld", pairs);
  /* skin 0: a new list every call, the same bits */
  par.skin = 0.0;
  mem_pairs_t *h0 = NULL;
  mem_pairs_create(&par, &h0);
  memset(f2, 0, nf * sizeof(double));
  memset(f1, 0, nf * sizeof(double));
  mem_pairs_compute(h0, c.ncell, c.off, c.x, f2, NULL, NULL);
  mem_pairs_compute(h, c.ncell, c.off, c.x, f1, NULL, NULL);
  mem_pairs_compute(h0, c.ncell, c.off, c.x, f1, NULL, NULL);
  CHECK(mem_pairs_builds(h0) == 2, "skin 0 rebuilds every call: %ld", mem_pairs_builds(h0));
  for (size_t q = 0; q < nf; q++) f2[q] *= 2.0;
  CHECK(memcmp(f1, f2, nf * sizeof(double)) == 0, "skin 0 and skin 0.3: the same forces");
  par.skin = -1.0;
  mem_pairs_t *hb = NULL;
  CHECK(mem_pairs_create(&par, &hb) == RC_EINPUT && hb == NULL, "negative skin refused");
  mem_pairs_free(h0);
  mem_pairs_free(h);
  free(f1);
  free(f2);
  free(fb);
  free(s1);
  free(s2);
  free(sb);
  free(vel);
  config_free(&c);
}

int main(void) {
  test_force_law();
  test_list();
  test_vs_brute();
  test_conservation();
  test_reuse();
  test_no_steady_allocation();
  test_one_cell();
  test_guard_and_input();
  test_timing();
  RC_TEST_END();
}
