/* Numeric CSV tables: '#' lines are provenance comments (kept), then one
 * header line of column names, then rows of finite numbers.  Errors name
 * the file and line. */
#ifndef RC_CSV_H
#define RC_CSV_H

#include "rc_status.h"

typedef struct {
  int ncols, nrows;
  char **names;     /* ncols column names */
  double *data;     /* nrows * ncols, row-major */
  int *lines;       /* file line of each row, for messages */
  char **comments;  /* '#' lines without the '#', in order */
  int ncomments;
  char path[1024];
} rc_csv_t;

rc_status rc_csv_read(const char *path, rc_csv_t **out);
void rc_csv_free(rc_csv_t *t); /* NULL-safe */
/* Column index by name, -1 if absent. */
int rc_csv_col(const rc_csv_t *t, const char *name);
/* RC_EINPUT naming the file and the missing column if absent. */
rc_status rc_csv_require(const rc_csv_t *t, const char *name, int *col);
static inline double rc_csv_get(const rc_csv_t *t, int row, int col) {
  return t->data[(long)row * t->ncols + col];
}

#endif
