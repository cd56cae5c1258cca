/* Exact fixed-point sums (see rc_fixsum.h). */
#include "rc_fixsum.h"

#include <math.h>

static const double unscale = 0x1p-80;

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
