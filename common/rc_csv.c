#include "rc_csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rc_csv_free(rc_csv_t *t) {
  if (!t) return;
  for (int i = 0; i < t->ncols; i++) free(t->names[i]);
  for (int i = 0; i < t->ncomments; i++) free(t->comments[i]);
  free(t->names);
  free(t->comments);
  if (t->text)
    for (long i = 0; i < (long)t->text_rows * t->ncols; i++) free(t->text[i]);
  free(t->text);
  free(t->data);
  free(t->lines);
  for (int i = 0; i < t->nsrc; i++) free(t->srcs[i]);
  free(t->srcs);
  free(t->src);
  free(t);
}

const char *rc_csv_row_source(const rc_csv_t *t, int row) {
  return t->src ? t->srcs[t->src[row]] : t->path;
}

static char *trim(char *s) {
  while (*s == ' ' || *s == '\t') s++;
  char *e = s + strlen(s);
  while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' ||
                   e[-1] == '\n'))
    *--e = '\0';
  return s;
}

static rc_status fail(rc_csv_t *t, FILE *fp, char *line, rc_status st) {
  rc_csv_free(t);
  if (fp) fclose(fp);
  free(line);
  return st;
}

/* mixed: a field that is not a finite number is kept as text (value NaN)
 * instead of failing the read. */
static rc_status csv_read(const char *path, int mixed, rc_csv_t **out) {
  FILE *fp = fopen(path, "r");
  if (!fp)
    return rc_error(RC_EINPUT, "%s: cannot open table: %s", path,
                    strerror(errno));
  rc_csv_t *t = calloc(1, sizeof *t);
  if (!t) {
    fclose(fp);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  snprintf(t->path, sizeof t->path, "%s", path);
  char *line = NULL;
  size_t cap = 0;
  int lineno = 0, rowcap = 0;
  while (getline(&line, &cap, fp) >= 0) {
    lineno++;
    char *s = trim(line);
    if (!*s) continue;
    if (*s == '#') {
      char **c = realloc(t->comments, (size_t)(t->ncomments + 1) * sizeof *c);
      if (!c) return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
      t->comments = c;
      c[t->ncomments] = strdup(trim(s + 1));
      if (!c[t->ncomments])
        return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
      t->ncomments++;
      continue;
    }
    if (!t->names) { /* header */
      int n = 1;
      for (char *p = s; *p; p++) n += *p == ',';
      t->names = calloc((size_t)n, sizeof *t->names);
      if (!t->names) return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
      char *save = NULL, *tok = strtok_r(s, ",", &save);
      for (; tok; tok = strtok_r(NULL, ",", &save)) {
        char *name = trim(tok);
        char *endp;
        strtod(name, &endp);
        if (*name && *endp == '\0')
          return fail(t, fp, line,
                      rc_error(RC_EINPUT,
                               "%s:%d: expected a header of column names, "
                               "found the number '%s'",
                               path, lineno, name));
        t->names[t->ncols] = strdup(name);
        if (!t->names[t->ncols])
          return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
        t->ncols++;
      }
      if (t->ncols != n)
        return fail(t, fp, line,
                    rc_error(RC_EINPUT, "%s:%d: empty column name in header",
                             path, lineno));
      continue;
    }
    if (t->nrows == rowcap) {
      rowcap = rowcap ? 2 * rowcap : 64;
      double *d = realloc(t->data, (size_t)rowcap * (size_t)t->ncols * sizeof *d);
      if (!d) return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
      t->data = d;
      if (mixed) {
        const size_t old = (size_t)t->nrows * (size_t)t->ncols;
        const size_t cells = (size_t)rowcap * (size_t)t->ncols;
        char **x = realloc(t->text, cells * sizeof *x);
        if (!x) return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
        memset(x + old, 0, (cells - old) * sizeof *x);
        t->text = x;
        t->text_rows = rowcap;
      }
      int *l = realloc(t->lines, (size_t)rowcap * sizeof *l);
      if (!l) return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
      t->lines = l;
    }
    double *row = t->data + (long)t->nrows * t->ncols;
    int col = 0;
    char *p = s;
    for (;;) {
      char *comma = strchr(p, ',');
      if (comma) *comma = '\0';
      char *field = trim(p);
      if (col >= t->ncols)
        return fail(t, fp, line,
                    rc_error(RC_EINPUT, "%s:%d: more than the %d columns of "
                             "the header", path, lineno, t->ncols));
      char *endp;
      errno = 0;
      double v = strtod(field, &endp);
      const int number = *field && *endp == '\0' && errno != ERANGE && isfinite(v);
      if (mixed && !number) {
        char **x = &t->text[(long)t->nrows * t->ncols + col];
        if (!(*x = strdup(field)))
          return fail(t, fp, line, rc_error(RC_ENOMEM, "out of memory"));
        row[col++] = NAN;
        if (!comma) break;
        p = comma + 1;
        continue;
      }
      if (!*field || *endp != '\0' || errno == ERANGE)
        return fail(t, fp, line,
                    rc_error(RC_EINPUT, "%s:%d: column '%s': '%s' is not a "
                             "number", path, lineno, t->names[col], field));
      if (!isfinite(v))
        return fail(t, fp, line,
                    rc_error(RC_EINPUT, "%s:%d: column '%s': '%s' is not "
                             "finite", path, lineno, t->names[col], field));
      row[col++] = v;
      if (!comma) break;
      p = comma + 1;
    }
    if (col != t->ncols)
      return fail(t, fp, line,
                  rc_error(RC_EINPUT, "%s:%d: %d values, the header has %d "
                           "columns", path, lineno, col, t->ncols));
    t->lines[t->nrows++] = lineno;
  }
  free(line);
  fclose(fp);
  if (!t->names) {
    rc_csv_free(t);
    return rc_error(RC_EINPUT, "%s: no header line (expected column names)",
                    path);
  }
  *out = t;
  return RC_OK;
}

rc_status rc_csv_read(const char *path, rc_csv_t **out) {
  return csv_read(path, 0, out);
}

rc_status rc_csv_read_mixed(const char *path, rc_csv_t **out) {
  return csv_read(path, 1, out);
}

/* Moves the rows and comments of `m` (file number k) to the end of `t`. */
static rc_status append(rc_csv_t *t, rc_csv_t *m, int k) {
  if (m->ncols != t->ncols)
    return rc_error(RC_EINPUT, "%s: %d columns, but %s has %d: tables read together need "
                    "the same header", m->path, m->ncols, t->srcs[0], t->ncols);
  for (int c = 0; c < t->ncols; c++)
    if (strcmp(m->names[c], t->names[c]))
      return rc_error(RC_EINPUT, "%s: column %d is '%s', but '%s' in %s: tables read together "
                      "need the same header", m->path, c + 1, m->names[c], t->names[c],
                      t->srcs[0]);
  const size_t nc = (size_t)t->ncols, n = (size_t)t->nrows + (size_t)m->nrows;
  const size_t cap = n ? n : 1;
  double *d = realloc(t->data, cap * nc * sizeof *d);
  if (d) t->data = d;
  char **x = d ? realloc(t->text, cap * nc * sizeof *x) : NULL;
  if (x) t->text = x;
  int *l = x ? realloc(t->lines, cap * sizeof *l) : NULL;
  if (l) t->lines = l;
  int *sr = l ? realloc(t->src, cap * sizeof *sr) : NULL;
  if (sr) t->src = sr;
  char **cm = sr ? realloc(t->comments, ((size_t)t->ncomments + (size_t)m->ncomments + 1) *
                                            sizeof *cm)
                 : NULL;
  if (!cm) return rc_error(RC_ENOMEM, "out of memory");
  t->comments = cm;
  const size_t at = (size_t)t->nrows * nc, add = (size_t)m->nrows * nc;
  if (add) memcpy(t->data + at, m->data, add * sizeof *t->data);
  for (size_t i = 0; i < add; i++) { /* the texts change owner */
    t->text[at + i] = m->text ? m->text[i] : NULL;
    if (m->text) m->text[i] = NULL;
  }
  for (int r = 0; r < m->nrows; r++) {
    t->lines[t->nrows + r] = m->lines[r];
    t->src[t->nrows + r] = k;
  }
  for (int i = 0; i < m->ncomments; i++) t->comments[t->ncomments++] = m->comments[i];
  m->ncomments = 0;
  t->nrows += m->nrows;
  t->text_rows = t->nrows;
  return RC_OK;
}

rc_status rc_csv_read_mixed_many(const char *const *paths, int n, rc_csv_t **out) {
  if (n < 1) return rc_error(RC_EINPUT, "no table given");
  rc_csv_t *t = NULL;
  RC_TRY(csv_read(paths[0], 1, &t));
  if (n == 1) {
    *out = t;
    return RC_OK;
  }
  rc_status st = RC_OK;
  t->srcs = calloc((size_t)n, sizeof *t->srcs);
  t->src = calloc((size_t)(t->nrows > 0 ? t->nrows : 1), sizeof *t->src);
  if (!t->srcs || !t->src || !(t->srcs[0] = strdup(paths[0])))
    st = rc_error(RC_ENOMEM, "out of memory");
  else
    t->nsrc = 1;
  for (int k = 1; k < n && st == RC_OK; k++) {
    rc_csv_t *m = NULL;
    st = csv_read(paths[k], 1, &m);
    if (st == RC_OK && !(t->srcs[k] = strdup(paths[k]))) st = rc_error(RC_ENOMEM, "out of memory");
    if (st == RC_OK) {
      t->nsrc = k + 1;
      st = append(t, m, k);
    }
    rc_csv_free(m);
  }
  if (st != RC_OK) {
    rc_csv_free(t);
    return st;
  }
  size_t len = 0;
  for (int k = 0; k < n && len + 1 < sizeof t->path; k++)
    len += (size_t)snprintf(t->path + len, sizeof t->path - len, "%s%s", k ? " + " : "", paths[k]);
  *out = t;
  return RC_OK;
}

const char *rc_csv_text(const rc_csv_t *t, int row, int col) {
  return t->text ? t->text[(long)row * t->ncols + col] : NULL;
}

rc_status rc_csv_finite(const rc_csv_t *t, int row, int col, double *v) {
  *v = rc_csv_get(t, row, col);
  if (isfinite(*v)) return RC_OK;
  const char *x = rc_csv_text(t, row, col);
  return rc_error(RC_EINPUT, "%s:%d: column '%s': '%s' is not a finite number",
                  rc_csv_row_source(t, row), t->lines[row], t->names[col], x ? x : "nan");
}

rc_status rc_csv_check_finite(const rc_csv_t *t, int col) {
  double v;
  for (int i = 0; i < t->nrows; i++) RC_TRY(rc_csv_finite(t, i, col, &v));
  return RC_OK;
}

int rc_csv_col(const rc_csv_t *t, const char *name) {
  for (int i = 0; i < t->ncols; i++)
    if (!strcmp(t->names[i], name)) return i;
  return -1;
}

rc_status rc_csv_require(const rc_csv_t *t, const char *name, int *col) {
  *col = rc_csv_col(t, name);
  if (*col < 0)
    return rc_error(RC_EINPUT, "%s: missing column '%s'", t->path, name);
  return RC_OK;
}
