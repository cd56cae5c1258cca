/* Exact fixed-point sums for results that must not depend on the order of
 * the terms: the number of MPI ranks, the process grid or the threads.
 *
 * A term d becomes the integer round(d 2^K) (exact whenever d has no bits
 * below 2^-K, i.e. |d| >= 2^(52-K) for a normal double) and integers add
 * associatively, so every partition of the terms gives the same bits.
 * Floating-point sums (MPI_SUM, OpenMP reduction(+)) do not.  K is chosen
 * per quantity; overflow and non-finite terms are flagged, never wrapped
 * silently. */
#ifndef RC_FIXSUM_H
#define RC_FIXSUM_H

#include <math.h>

__extension__ typedef __int128 rc_i128;

typedef struct {
  rc_i128 v;
  int bad; /* a term was NaN/Inf or the sum left the range 2^(126-K) */
} rc_fixsum_t;

/* Scale of the sums the fluid reports: |terms| <= 1 and 1e9 of them fit
 * in 2^(126-80) = 7e13 with 28 bits to spare. */
enum { RC_FIX_K = 80 };

static inline void rc_fixsum_zero(rc_fixsum_t *a) {
  a->v = 0;
  a->bad = 0;
}
/* Adds d (scale RC_FIX_K); inline: the wall pass calls it per link. */
static inline void rc_fixsum_add(rc_fixsum_t *a, double d) {
  const double s = d * 0x1p80; /* 2^K: scaling by a power of two is exact */
  /* |sum| < 2^125 keeps a + b from overflowing before it is checked */
  if (!(fabs(s) < 0x1p125)) { /* NaN fails too */
    a->bad = 1;
    return;
  }
  /* nearbyint of a double below 2^125 is an integer, kept exactly as two
   * int64 halves (h 2^62 + l, both exact in double) rather than through
   * libgcc's slow double-to-__int128 conversion; the rounding depends on
   * d alone */
  const double q = nearbyint(s);
  const double h = trunc(q * 0x1p-62);
  const double l = q - h * 0x1p62;
  const rc_i128 t = (rc_i128)(long long)h * ((rc_i128)1 << 62) + (long long)l;
  rc_i128 r;
  if (__builtin_add_overflow(a->v, t, &r)) {
    a->bad = 1;
    return;
  }
  a->v = r;
}

/* Adds another accumulator of the same scale. */
void rc_fixsum_merge(rc_fixsum_t *a, const rc_fixsum_t *b);
/* The sum rounded once to the nearest double; NaN if flagged. */
double rc_fixsum_value(const rc_fixsum_t *a);

#endif
