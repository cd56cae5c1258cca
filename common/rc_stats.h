/* Averages of correlated time series. */
#ifndef RC_STATS_H
#define RC_STATS_H

/* Mean of x[0..n) and its standard error from block averaging: the series
 * is cut into `nblocks` equal blocks (fewer if n is small) and the error is
 * the standard deviation of the block means over sqrt(nblocks).  With fewer
 * than two blocks the error is NaN (unknown). */
void rc_block_average(const double *x, long n, int nblocks, double *mean,
                      double *err);

#endif
