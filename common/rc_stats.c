#include "rc_stats.h"

#include <math.h>

void rc_block_average(const double *x, long n, int nblocks, double *mean,
                      double *err) {
  double s = 0;
  for (long i = 0; i < n; i++) s += x[i];
  *mean = n > 0 ? s / (double)n : NAN;
  if (nblocks > n) nblocks = (int)n;
  if (nblocks < 2) {
    *err = NAN;
    return;
  }
  const long len = n / nblocks;
  double sb = 0, sbb = 0;
  for (int b = 0; b < nblocks; b++) {
    double m = 0;
    for (long i = b * len; i < (b + 1) * len; i++) m += x[i];
    m /= (double)len;
    sb += m;
    sbb += m * m;
  }
  const double mb = sb / nblocks;
  double var = (sbb / nblocks - mb * mb) * nblocks / (nblocks - 1.0);
  if (var < 0) var = 0;
  *err = sqrt(var / nblocks);
}
