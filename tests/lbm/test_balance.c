/* Balanced cuts of an axis (lbm_balance.h): the bound of a prefix-sum
 * cut, the minimum slab, and the balance against the best possible cut. */
#include <stdlib.h>

#include "lbm_balance.h"
#include "rc_test.h"

static double slab(const double *w, double site, int a, int b) {
  double s = 0;
  for (int i = a; i < b; i++) s += site + w[i];
  return s;
}

/* The smallest largest slab over every cut of n planes into d slabs of at
 * least m planes (exhaustive: small n). */
static double best_max(const double *w, double site, int n, int d, int m, int from) {
  if (d == 1) return slab(w, site, from, n);
  double best = -1;
  for (int c = from + m; c <= n - (d - 1) * m; c++) {
    const double here = slab(w, site, from, c), rest = best_max(w, site, n, d - 1, m, c);
    const double worst = here > rest ? here : rest;
    if (best < 0 || worst < best) best = worst;
  }
  return best;
}

static unsigned long lcg = 12345;
static double uniform01(void) {
  lcg = lcg * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

int main(void) {
  int cut[9];
  lbm_balance_even_cuts(120, 4, cut);
  CHECK(cut[0] == 0 && cut[1] == 30 && cut[2] == 60 && cut[3] == 90 && cut[4] == 120,
        "even cuts of 120 in 4: %d %d %d", cut[1], cut[2], cut[3]);
  lbm_balance_even_cuts(10, 3, cut);
  CHECK(cut[1] == 3 && cut[2] == 6 && cut[3] == 10, "even cuts of 10 in 3: %d %d", cut[1], cut[2]);

  /* A box of 60 x 60 x 120 whose cells crowd the upper half: 200 cells of
   * 812 nodes on planes z 60..119, none below. */
  enum { N = 120 };
  double w[N] = {0};
  for (int k = 0; k < 200; k++) w[60 + (int)(60 * uniform01())] += LBM_BALANCE_NODE_WORK * 812;
  const double site = 3600, total = slab(w, site, 0, N);
  double wmax = 0;
  for (int i = 0; i < N; i++)
    if (site + w[i] > wmax) wmax = site + w[i];
  for (int d = 2; d <= 8; d++) {
    CHECK(lbm_balance_cuts(N, d, w, site, 4, cut) == RC_OK, "d = %d", d);
    int ok = cut[0] == 0 && cut[d] == N;
    double most = 0;
    for (int r = 0; r < d; r++) {
      ok &= cut[r + 1] - cut[r] >= 4;
      const double s = slab(w, site, cut[r], cut[r + 1]);
      if (s > most) most = s;
    }
    CHECK(ok, "d = %d: cuts ascend with slabs of >= 4 planes", d);
    CHECK(most <= total / d + wmax, "d = %d: largest slab %.6g > total/d + largest plane %.6g",
          d, most, total / d + wmax);
    int even[9];
    lbm_balance_even_cuts(N, d, even);
    const double ib = lbm_balance_imbalance(d, w, site, cut);
    const double ie = lbm_balance_imbalance(d, w, site, even);
    CHECK_REL(ib, most * d / total, 1e-12, "imbalance is max/mean of the slabs");
    CHECK(ib < ie, "d = %d: balanced %.4f not below even cuts' %.4f", d, ib, ie);
    if (d == 2) CHECK(ie > 1.5 && ib < 1.02, "d = 2: even %.4f, balanced %.4f", ie, ib);
  }

  /* Every cut that keeps the minimum: none has a smaller largest slab
   * (random profiles, exhaustive search). */
  for (int trial = 0; trial < 40; trial++) {
    enum { M = 14 };
    double v[M];
    for (int i = 0; i < M; i++) v[i] = uniform01() < 0.3 ? 50 * uniform01() : 0;
    const int d = 2 + trial % 3, m = 1 + trial % 2;
    CHECK(lbm_balance_cuts(M, d, v, 1.0, m, cut) == RC_OK, "trial %d", trial);
    double most = 0;
    for (int r = 0; r < d; r++) {
      const double s = slab(v, 1.0, cut[r], cut[r + 1]);
      if (s > most) most = s;
    }
    const double best = best_max(v, 1.0, M, d, m, 0);
    CHECK(most <= best * (1 + 1e-9), "trial %d: largest slab %.9g, the best cut's %.9g", trial,
          most, best);
  }

  /* All the work in the first plane: the minimum slab decides every cut. */
  double one[16] = {1e9};
  CHECK(lbm_balance_cuts(16, 4, one, 1.0, 4, cut) == RC_OK, "clamped");
  CHECK(cut[1] == 4 && cut[2] == 8 && cut[3] == 12 && cut[4] == 16,
        "clamped cuts %d %d %d (expected 4 8 12)", cut[1], cut[2], cut[3]);
  /* No work: the nearest boundaries to r n / d. */
  CHECK(lbm_balance_cuts(12, 3, NULL, 1.0, 1, cut) == RC_OK, "uniform");
  CHECK(cut[1] == 4 && cut[2] == 8, "uniform cuts %d %d (expected 4 8)", cut[1], cut[2]);
  /* heavy planes: the prefix cut can be worse than the even one, which is
   * then kept (a profile like 12 cells in two layers on 4 slabs) */
  double two[33] = {0};
  two[9] = two[10] = 6e4;
  two[22] = two[23] = 6e4;
  int even[5];
  lbm_balance_even_cuts(33, 4, even);
  CHECK(lbm_balance_cuts(33, 4, two, 600, 2, cut) == RC_OK, "two layers");
  CHECK(lbm_balance_imbalance(4, two, 600, cut) <= lbm_balance_imbalance(4, two, 600, even),
        "two layers: balanced %.4f above even %.4f", lbm_balance_imbalance(4, two, 600, cut),
        lbm_balance_imbalance(4, two, 600, even));
  CHECK(lbm_balance_cuts(10, 4, NULL, 1.0, 3, cut) == RC_EINPUT, "an impossible minimum refused");
  RC_TEST_END();
}
