#include "lbm_series.h"

#include <stdlib.h>

rc_status series_add(series_t *s, long step, double strain, double top,
                            double bot) {
  if (s->n == s->cap) {
    long cap = s->cap ? 2 * s->cap : 256;
    long *a = realloc(s->step, sizeof(long) * (size_t)cap);
    if (a) s->step = a;
    double *b = realloc(s->strain, sizeof(double) * (size_t)cap);
    if (b) s->strain = b;
    double *c = realloc(s->top, sizeof(double) * (size_t)cap);
    if (c) s->top = c;
    double *d = realloc(s->bot, sizeof(double) * (size_t)cap);
    if (d) s->bot = d;
    if (!a || !b || !c || !d) return rc_error(RC_ENOMEM, "time series: out of memory");
    s->cap = cap;
  }
  s->step[s->n] = step;
  s->strain[s->n] = strain;
  s->top[s->n] = top;
  s->bot[s->n] = bot;
  s->n++;
  return RC_OK;
}

void series_free(series_t *s) {
  free(s->step);
  free(s->strain);
  free(s->top);
  free(s->bot);
}

