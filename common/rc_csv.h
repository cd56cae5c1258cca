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
  char **text;      /* rc_csv_read_mixed: nrows * ncols, the text of each
                       field that is not a finite number (else NULL) */
  int text_rows;    /* rows allocated in text (internal) */
  int ncomments;
  char path[1024];  /* the file, or "A + B + ..." for several */
  char **srcs;      /* rc_csv_read_mixed_many: the files, in order */
  int *src;         /* ... and the file of each row (NULL: path) */
  int nsrc;
} rc_csv_t;

rc_status rc_csv_read(const char *path, rc_csv_t **out);
/* The same for tables that mix numbers with text columns (a commit, a
 * summary path, a motion label: the campaign's data/dense/rheology.csv).
 * A field that is not a finite number (text, nan, inf, empty) reads as NaN
 * and keeps its text; a reader checks the columns it uses with
 * rc_csv_check_finite, so a NaN where a number is needed is still an error
 * naming FILE:LINE, while other columns may hold anything. */
rc_status rc_csv_read_mixed(const char *path, rc_csv_t **out);
/* Several tables with the same header (the same columns, in the same
 * order) read as one: their rows in the order given, their comments one
 * after another, each row's file and line kept for messages
 * (rc_csv_row_source).  A record kept in several files (the campaign's
 * series, docs/dense.md) is fitted as one without a merged copy. */
rc_status rc_csv_read_mixed_many(const char *const *paths, int n, rc_csv_t **out);
void rc_csv_free(rc_csv_t *t); /* NULL-safe */
/* The file a row came from (its line is t->lines[row]). */
const char *rc_csv_row_source(const rc_csv_t *t, int row);
/* The text of a field that is not a number (mixed tables), else NULL. */
const char *rc_csv_text(const rc_csv_t *t, int row, int col);
/* RC_EINPUT "FILE:LINE: column 'NAME': 'TEXT' is not a finite number" for
 * the first row whose value in `col` is not finite. */
rc_status rc_csv_check_finite(const rc_csv_t *t, int col);
/* The value at (row, col) into *v, or the same error for that row. */
rc_status rc_csv_finite(const rc_csv_t *t, int row, int col, double *v);
/* Column index by name, -1 if absent. */
int rc_csv_col(const rc_csv_t *t, const char *name);
/* RC_EINPUT naming the file and the missing column if absent. */
rc_status rc_csv_require(const rc_csv_t *t, const char *name, int *col);
static inline double rc_csv_get(const rc_csv_t *t, int row, int col) {
  return t->data[(long)row * t->ncols + col];
}

#endif
