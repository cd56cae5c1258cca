/* A time series of named columns of doubles, one row per sample: what a
 * run averages, writes to run.h5 and carries through checkpoints. */
#ifndef RC_SERIES_H
#define RC_SERIES_H

#include "rc_h5.h"
#include "rc_status.h"

typedef struct {
  int ncol;
  char **names;
  double *data; /* row-major, n rows of ncol */
  long n, cap;
} rc_series_t;

rc_status rc_series_init(rc_series_t *s, int ncol, const char *const *names);
void rc_series_free(rc_series_t *s); /* NULL-safe */
rc_status rc_series_append(rc_series_t *s, const double *row);
int rc_series_col(const rc_series_t *s, const char *name); /* -1 if absent */
static inline double rc_series_get(const rc_series_t *s, long row, int col) {
  return s->data[row * s->ncol + col];
}
/* Column `col` from row `first` on into out[n - first]. */
void rc_series_column(const rc_series_t *s, int col, long first, double *out);
/* One dataset per column under `group` (e.g. "/timeseries"). */
rc_status rc_series_write_h5(const rc_series_t *s, rc_h5_t *h, const char *group);
/* Appends the rows stored under `group`; every column of s must be there. */
rc_status rc_series_read_h5(rc_series_t *s, rc_h5_t *h, const char *group);

#endif
