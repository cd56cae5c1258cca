#include "rc_series.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

rc_status rc_series_init(rc_series_t *s, int ncol, const char *const *names) {
  memset(s, 0, sizeof *s);
  s->names = calloc((size_t)ncol, sizeof *s->names);
  if (!s->names) return rc_error(RC_ENOMEM, "time series: out of memory");
  s->ncol = ncol;
  for (int c = 0; c < ncol; c++) {
    s->names[c] = strdup(names[c]);
    if (!s->names[c]) return rc_error(RC_ENOMEM, "time series: out of memory");
  }
  return RC_OK;
}

void rc_series_free(rc_series_t *s) {
  if (!s) return;
  for (int c = 0; c < s->ncol && s->names; c++) free(s->names[c]);
  free(s->names);
  free(s->data);
  memset(s, 0, sizeof *s);
}

rc_status rc_series_append(rc_series_t *s, const double *row) {
  if (s->n == s->cap) {
    long cap = s->cap ? 2 * s->cap : 256;
    double *d = realloc(s->data, sizeof(double) * (size_t)cap * (size_t)s->ncol);
    if (!d) return rc_error(RC_ENOMEM, "time series: out of memory");
    s->data = d;
    s->cap = cap;
  }
  memcpy(s->data + s->n * s->ncol, row, sizeof(double) * (size_t)s->ncol);
  s->n++;
  return RC_OK;
}

int rc_series_col(const rc_series_t *s, const char *name) {
  for (int c = 0; c < s->ncol; c++)
    if (!strcmp(s->names[c], name)) return c;
  return -1;
}

void rc_series_column(const rc_series_t *s, int col, long first, double *out) {
  for (long r = first; r < s->n; r++) out[r - first] = rc_series_get(s, r, col);
}

rc_status rc_series_write_h5(const rc_series_t *s, rc_h5_t *h, const char *group) {
  const size_t n = (size_t)s->n;
  double *col = malloc(sizeof(double) * (n ? n : 1));
  if (!col) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = rc_h5_group(h, group);
  for (int c = 0; st == RC_OK && c < s->ncol; c++) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", group, s->names[c]);
    rc_series_column(s, c, 0, col);
    st = rc_h5_write_double(h, path, 1, &n, col, 0);
  }
  free(col);
  return st;
}

rc_status rc_series_read_h5(rc_series_t *s, rc_h5_t *h, const char *group) {
  char path[512];
  size_t n = 0;
  snprintf(path, sizeof path, "%s/%s", group, s->names[0]);
  RC_TRY(rc_h5_size(h, path, &n));
  double *cols = malloc(sizeof(double) * (n ? n : 1) * (size_t)s->ncol);
  double *row = malloc(sizeof(double) * (size_t)s->ncol);
  rc_status st = cols && row ? RC_OK : rc_error(RC_ENOMEM, "out of memory");
  for (int c = 0; st == RC_OK && c < s->ncol; c++) {
    snprintf(path, sizeof path, "%s/%s", group, s->names[c]);
    st = rc_h5_read_double(h, path, cols + (size_t)c * n, n);
  }
  for (size_t r = 0; st == RC_OK && r < n; r++) {
    for (int c = 0; c < s->ncol; c++) row[c] = cols[(size_t)c * n + r];
    st = rc_series_append(s, row);
  }
  free(cols);
  free(row);
  return st;
}
