/* Exact fixed-point sums (common/rc_fixsum.c): the same bits for any order
 * and partition of the terms (what makes MPI results independent of the
 * rank count), the exact conversion, and flagged overflow and NaN. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "rc_fixsum.h"
#include "rc_test.h"

static unsigned long long rng = 88172645463325252ULL;
static double urand(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) * 0x1p-53;
}

int main(void) {
  enum { N = 100000 };
  double *x = malloc(sizeof(double) * N);
  long double ref = 0;
  for (int i = 0; i < N; i++) {
    /* wall-momentum-like terms and a spread of magnitudes and signs */
    x[i] = (urand() - 0.3) * pow(10.0, -6 * urand());
    ref += x[i];
  }
  rc_fixsum_t a;
  rc_fixsum_zero(&a);
  for (int i = 0; i < N; i++) rc_fixsum_add(&a, x[i]);
  /* reversed, strided, and in 7 uneven parts merged in another order */
  rc_fixsum_t b, c, part[7], m;
  rc_fixsum_zero(&b);
  for (int i = N - 1; i >= 0; i--) rc_fixsum_add(&b, x[i]);
  rc_fixsum_zero(&c);
  for (int s = 0; s < 13; s++)
    for (int i = s; i < N; i += 13) rc_fixsum_add(&c, x[i]);
  for (int p = 0; p < 7; p++) rc_fixsum_zero(&part[p]);
  for (int i = 0; i < N; i++) rc_fixsum_add(&part[(int)((long)i * i % 7)], x[i]);
  rc_fixsum_zero(&m);
  for (int p = 6; p >= 0; p--) rc_fixsum_merge(&m, &part[p]);
  CHECK(a.v == b.v && a.v == c.v && a.v == m.v, "orders and partitions give other bits");
  CHECK(!a.bad && !m.bad, "flagged without cause");
  const double va = rc_fixsum_value(&a);
  /* the terms are rounded to 2^-80 each: the sum is within N 2^-81 of the
   * exact one, and rounded once */
  CHECK(fabsl((long double)va - ref) <= N * 0x1p-81 + fabs(va) * 0x1p-52, "sum %.17g vs %.17Lg",
        va, ref);
  /* the split conversion is the exact integer */
  for (int i = 0; i < 1000; i++) {
    const double d = (urand() - 0.5) * pow(2.0, 40 * urand() - 20);
    rc_fixsum_t one;
    rc_fixsum_zero(&one);
    rc_fixsum_add(&one, d);
    CHECK(one.v == (rc_i128)nearbyint(d * 0x1p80), "conversion of %.17g", d);
  }
  /* NaN and a term out of range are flagged, and so is a merge with them */
  rc_fixsum_t bad;
  rc_fixsum_zero(&bad);
  rc_fixsum_add(&bad, NAN);
  CHECK(bad.bad && isnan(rc_fixsum_value(&bad)), "NaN not flagged");
  rc_fixsum_zero(&bad);
  rc_fixsum_add(&bad, 1e30);
  CHECK(bad.bad, "1e30 not flagged");
  rc_fixsum_merge(&m, &bad);
  CHECK(m.bad, "merge with a flagged sum not flagged");
  /* a sum that leaves the range overflows loudly, not wrapping */
  rc_fixsum_t big;
  rc_fixsum_zero(&big);
  for (int i = 0; i < 64 && !big.bad; i++) rc_fixsum_add(&big, 0x1p44);
  CHECK(big.bad, "overflow not flagged");
  free(x);
  RC_TEST_END();
}
