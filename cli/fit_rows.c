/* --where and --group of `rheocap fit` (see fit_rows.h). */
#include "fit_rows.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

rc_status fit_where_parse(const char *s, fit_where_t *w) {
  static const struct {
    const char *tok;
    fit_op op;
  } ops[] = {{"!=", FIT_NE}, {"<=", FIT_LE}, {">=", FIT_GE},
             {"=", FIT_EQ},  {"<", FIT_LT},  {">", FIT_GT}};
  const char *at = NULL;
  size_t toklen = 0;
  /* the first operator character splits the name from the value */
  for (const char *p = s; *p && !at; p++)
    for (size_t k = 0; k < sizeof ops / sizeof ops[0]; k++)
      if (!strncmp(p, ops[k].tok, strlen(ops[k].tok))) {
        at = p;
        toklen = strlen(ops[k].tok);
        w->op = ops[k].op;
        break;
      }
  size_t n = at ? (size_t)(at - s) : 0;
  if (!at || !n || n >= sizeof w->col)
    return rc_error(RC_EINPUT, "option --where '%s': expected COLUMN OP VALUE with OP one of "
                    "= != < <= > >= (e.g. phi_eff_nominal>=0.66)", s);
  memcpy(w->col, s, n);
  w->col[n] = '\0';
  char *end;
  const char *v = at + toklen;
  w->value = strtod(v, &end);
  if (!*v || *end || !isfinite(w->value))
    return rc_error(RC_EINPUT, "option --where '%s': '%s' is not a finite number", s, v);
  w->text = s;
  return RC_OK;
}

static int meets(const fit_where_t *w, double x) {
  switch (w->op) {
    case FIT_EQ: return x == w->value;
    case FIT_NE: return x != w->value;
    case FIT_LT: return x < w->value;
    case FIT_LE: return x <= w->value;
    case FIT_GT: return x > w->value;
    default: return x >= w->value;
  }
}

rc_status fit_rows_select(const rc_csv_t *t, const fit_where_t *w, int nw, int *rows,
                          int *nsel) {
  int cols[FIT_MAX_WHERE];
  for (int k = 0; k < nw; k++) {
    cols[k] = rc_csv_col(t, w[k].col);
    if (cols[k] < 0)
      return rc_error(RC_EINPUT, "%s: missing column '%s' (named by --where %s)", t->path,
                      w[k].col, w[k].text);
    RC_TRY(rc_csv_check_finite(t, cols[k]));
  }
  *nsel = 0;
  for (int i = 0; i < t->nrows; i++) {
    int ok = 1;
    for (int k = 0; k < nw && ok; k++) ok = meets(&w[k], rc_csv_get(t, i, cols[k]));
    if (ok) rows[(*nsel)++] = i;
  }
  if (!*nsel && nw)
    return rc_error(RC_EINPUT, "%s: no row meets --where %s%s", t->path, w[0].text,
                    nw > 1 ? " and the other conditions" : "");
  return RC_OK;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

rc_status fit_rows_groups(const rc_csv_t *t, int col, const int *rows, int n, double **vals,
                          int *nvals) {
  double *v = malloc((size_t)(n > 0 ? n : 1) * sizeof *v);
  if (!v) return rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < n; i++) {
    rc_status st = rc_csv_finite(t, rows[i], col, &v[i]);
    if (st) {
      free(v);
      return st;
    }
  }
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  int m = 0;
  for (int i = 0; i < n; i++)
    if (!m || v[i] != v[m - 1]) v[m++] = v[i];
  *vals = v;
  *nvals = m;
  return RC_OK;
}
