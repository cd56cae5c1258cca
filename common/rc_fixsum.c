/* Exact fixed-point sums (see rc_fixsum.h). */
#include "rc_fixsum.h"

#include <math.h>

/* 2^K and its inverse as doubles: scaling by a power of two is exact. */
static const double scale = 0x1p80, unscale = 0x1p-80;
/* |sum| < 2^126 keeps a + b from overflowing 2^127 before it is checked */
static const double limit = 0x1p125;

void rc_fixsum_add(rc_fixsum_t *a, double d) {
  const double s = d * scale;
  if (!(fabs(s) < limit)) { /* NaN fails too */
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

void rc_fixsum_merge(rc_fixsum_t *a, const rc_fixsum_t *b) {
  rc_i128 r;
  if (b->bad || __builtin_add_overflow(a->v, b->v, &r)) {
    a->bad = 1;
    return;
  }
  a->v = r;
}

double rc_fixsum_value(const rc_fixsum_t *a) {
  if (a->bad) return NAN;
  /* one correctly rounded conversion (libgcc __floattidf), then an exact
   * power-of-two scaling */
  return (double)a->v * unscale;
}
