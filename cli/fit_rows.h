/* Which rows of a table `rheocap fit` uses: --where conditions on named
 * columns and --group, one fit per distinct value of a column, so that a
 * campaign table (data/dense/rheology.csv, docs/dense.md) is fitted as it
 * is, without intermediate files. */
#ifndef CLI_FIT_ROWS_H
#define CLI_FIT_ROWS_H

#include "rc_csv.h"
#include "rc_status.h"

enum { FIT_MAX_WHERE = 8, FIT_MAX_FILES = 16 };

typedef enum { FIT_EQ, FIT_NE, FIT_LT, FIT_LE, FIT_GT, FIT_GE } fit_op;

typedef struct {
  char col[64];
  fit_op op;
  double value;
  const char *text; /* as given, for messages and the JSON echo */
} fit_where_t;

/* "COL=V", "COL!=V", "COL<V", "COL<=V", "COL>V", "COL>=V" (V a number). */
rc_status fit_where_parse(const char *s, fit_where_t *w);

/* The rows that meet every condition, in file order, into rows[] (nrows
 * entries allocated by the caller); a condition's column must exist and
 * hold a finite number in every row.  No row left is an error naming the
 * conditions. */
rc_status fit_rows_select(const rc_csv_t *t, const fit_where_t *w, int nw, int *rows,
                          int *nsel);

/* The distinct values of column `col` over rows[0..n-1], ascending, into
 * vals (malloc'd). */
rc_status fit_rows_groups(const rc_csv_t *t, int col, const int *rows, int n, double **vals,
                          int *nvals);

#endif
