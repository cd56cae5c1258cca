/* Shift cuts of one axis (see lbm_balance.h): the cut nearest the
 * prefix-sum targets, the even cut and the smallest largest slab, the
 * best of the three. */
#include "lbm_balance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void lbm_balance_even_cuts(int n, int d, int *cut) {
  for (int r = 0; r <= d; r++) cut[r] = (int)((long)r * n / d);
}

int lbm_balance_plane(double x, int n) {
  long i = (long)floor(x + 0.5) % n;
  if (i < 0) i += n; /* a walled z never leaves [0, n) by more than a site */
  return (int)i;
}

static double plane_cost(const double *work, double site_work, int i) {
  return site_work + (work ? work[i] : 0.0);
}

static double largest_slab(int d, const double *work, double site_work, const int *cut) {
  double most = 0;
  for (int r = 0; r < d; r++) {
    double s = 0;
    for (int i = cut[r]; i < cut[r + 1]; i++) s += plane_cost(work, site_work, i);
    if (s > most) most = s;
  }
  return most;
}

/* Each inner cut at the plane boundary whose prefix cost is nearest r / d
 * of the total, clamped to keep the minimum slabs. */
static void nearest_cuts(int n, int d, const double *work, double site_work, int m, int *cut) {
  double total = 0;
  for (int i = 0; i < n; i++) total += plane_cost(work, site_work, i);
  cut[0] = 0;
  cut[d] = n;
  int j = 0; /* the boundary scanned to, with prefix cost W */
  double W = 0;
  for (int r = 1; r < d; r++) {
    const double target = total * r / d;
    while (j < n && W + plane_cost(work, site_work, j) <= target)
      W += plane_cost(work, site_work, j++);
    /* W(j) <= target < W(j + 1): the nearer of the two boundaries */
    int c = j;
    if (j < n && W + plane_cost(work, site_work, j) - target < target - W) c = j + 1;
    const int lo = cut[r - 1] + m, hi = n - (d - r) * m;
    cut[r] = c < lo ? lo : c > hi ? hi : c;
  }
}

/* Slabs of at least m planes and at most cost T each, each as long as it
 * can be while leaving m planes per slab still to come: 1 when that
 * covers the axis (then no cut of largest slab <= T is missed: a slab
 * that ends later leaves its successors a subset of their planes). */
static int fits_under(int n, int d, const double *work, double site_work, int m, double T,
                      int *cut) {
  int start = 0;
  cut[0] = 0;
  for (int r = 0; r < d; r++) {
    const int limit = n - (d - 1 - r) * m;
    int end = start;
    double s = 0;
    while (end < start + m) s += plane_cost(work, site_work, end++);
    if (s > T) return 0;
    while (end < limit && s + plane_cost(work, site_work, end) <= T)
      s += plane_cost(work, site_work, end++);
    if (r == d - 1 && end < n) return 0;
    cut[r + 1] = end;
    start = end;
  }
  return 1;
}

static void minimax_cuts(int n, int d, const double *work, double site_work, int m, int *cut) {
  double hi = 0, lo = 0;
  for (int i = 0; i < n; i++) hi += plane_cost(work, site_work, i);
  lo = hi / d;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; it++) {
    const double mid = 0.5 * (lo + hi);
    if (fits_under(n, d, work, site_work, m, mid, cut)) hi = mid;
    else lo = mid;
  }
  fits_under(n, d, work, site_work, m, hi, cut); /* hi always fits: the total does */
}

rc_status lbm_balance_cuts(int n, int d, const double *work, double site_work, int min_extent,
                           int *cut) {
  if (d < 1 || min_extent < 1 || (long)min_extent * d > n)
    return rc_error(RC_EINPUT, "cannot cut %d planes into %d slabs of at least %d", n, d,
                    min_extent);
  int *cand = malloc(sizeof(int) * 2 * (size_t)(d + 1));
  if (!cand) return rc_error(RC_ENOMEM, "out of memory (balanced cuts)");
  nearest_cuts(n, d, work, site_work, min_extent, cut);
  double best = largest_slab(d, work, site_work, cut);
  lbm_balance_even_cuts(n, d, cand); /* its thinnest, n / d, keeps the minimum */
  minimax_cuts(n, d, work, site_work, min_extent, cand + d + 1);
  for (int c = 0; c < 2; c++) {
    const int *k = cand + c * (d + 1);
    const double s = largest_slab(d, work, site_work, k);
    if (s < best) {
      best = s;
      memcpy(cut, k, sizeof(int) * (size_t)(d + 1));
    }
  }
  free(cand);
  return RC_OK;
}

double lbm_balance_imbalance(int d, const double *work, double site_work, const int *cut) {
  double total = 0;
  for (int i = 0; i < cut[d]; i++) total += plane_cost(work, site_work, i);
  return total > 0 ? largest_slab(d, work, site_work, cut) * d / total : 1.0;
}
