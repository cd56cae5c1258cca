/* The time series the fluid driver samples (internal to lbm/). */
#ifndef LBM_SERIES_H
#define LBM_SERIES_H

#include "rc_status.h"

typedef struct {
  long *step;
  double *strain, *top, *bot;
  long n, cap;
} series_t;

rc_status series_add(series_t *s, long step, double strain, double top,
                     double bot);
void series_free(series_t *s);

#endif
