/* The contact-energy table dE(delta/r) of the squeeze scene (a capsule
 * pressed between two walls, inset of fig_yieldstress), interpolated with
 * GSL's Steffen spline in (ln delta/r, ln dE).  Why log-log: the paper
 * finds dE ~ (delta/r)^1.4 at small compression, so power-law stretches
 * are reproduced exactly; Steffen is monotone (no overshoot, so dE stays
 * increasing where the table is) and C^1, which keeps the contact fit's
 * Jacobian continuous. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#include "jam.h"
#include "rc_csv.h"

struct jam_etable_s {
  gsl_spline *sp;
  double lo, hi; /* delta_r range */
  double radius, kappa_s;
  int skipped; /* leading rows without compression or energy */
  char source[1024];
};

void jam_etable_free(jam_etable *t) {
  if (!t) return;
  gsl_spline_free(t->sp);
  free(t);
}

static void at(char *buf, size_t n, const char *src, const int *line,
               int i) {
  if (line)
    snprintf(buf, n, "%s:%d", src, line[i]);
  else
    snprintf(buf, n, "%s: row %d", src, i + 1);
}

static rc_status build(int n, const double *d, const double *e,
                       const int *line, const char *src, double radius,
                       double kappa_s, jam_etable **out) {
  char where[1200];
  *out = NULL;
  double *lx = malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
  double *ly = malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
  jam_etable *t = calloc(1, sizeof *t);
  rc_status st = RC_OK;
  if (!lx || !ly || !t) st = rc_error(RC_ENOMEM, "out of memory");
  int m = 0;
  for (int i = 0; i < n && !st; i++) {
    at(where, sizeof where, src, line, i);
    if (!isfinite(d[i]) || !isfinite(e[i])) {
      st = rc_error(RC_EINPUT, "%s: delta_r and dE must be finite", where);
    } else if (m == 0 && (!(d[i] > 0) || !(e[i] > 0))) {
      /* Leading rows of the unstressed reference (0,0), or where the
       * squeeze has not yet resolved a compression (the measured delta/r
       * of a penalty wall can be <= 0 at the smallest nominal one): no
       * logarithm, no information.  Counted, not hidden. */
      t->skipped++;
      continue;
    } else if (!(d[i] > 0) || !(e[i] > 0)) {
      st = rc_error(RC_EINPUT,
                    "%s: delta_r = %g, dE = %g: both must be > 0 (only "
                    "leading rows may have no compression; the table is "
                    "interpolated in log-log)",
                    where, d[i], e[i]);
    } else if (m > 0 && !(log(d[i]) > lx[m - 1])) {
      st = rc_error(RC_EINPUT,
                    "%s: delta_r = %g is not larger than the previous row's "
                    "(delta_r must increase strictly)",
                    where, d[i]);
    } else {
      lx[m] = log(d[i]);
      ly[m] = log(e[i]);
      if (m == 0) t->lo = d[i];
      t->hi = d[i];
      m++;
    }
  }
  if (!st && m < 3)
    st = rc_error(RC_EINPUT,
                  "%s: %d usable dE rows, the Steffen spline needs at least 3",
                  src, m);
  if (!st && !(radius > 0) && !isnan(radius))
    st = rc_error(RC_EINPUT, "%s: radius = %g must be > 0", src, radius);
  if (!st && !(kappa_s > 0) && !isnan(kappa_s))
    st = rc_error(RC_EINPUT, "%s: kappa_s = %g must be > 0", src, kappa_s);
  if (!st) {
    t->sp = gsl_spline_alloc(gsl_interp_steffen, (size_t)m);
    if (!t->sp) st = rc_error(RC_ENOMEM, "out of memory");
  }
  if (!st) {
    int gs = gsl_spline_init(t->sp, lx, ly, (size_t)m);
    if (gs)
      st = rc_error(RC_EINPUT, "%s: spline: %s", src, gsl_strerror(gs));
  }
  free(lx);
  free(ly);
  if (st) {
    jam_etable_free(t);
    return st;
  }
  t->radius = radius;
  t->kappa_s = kappa_s;
  snprintf(t->source, sizeof t->source, "%s", src);
  *out = t;
  return RC_OK;
}

rc_status jam_etable_create(int n, const double *delta_r, const double *dE,
                            double radius, double kappa_s, jam_etable **out) {
  return build(n, delta_r, dE, NULL, "dE table", radius, kappa_s, out);
}

/* "# radius = 9" (spaces optional) -> 9; other comments are provenance. */
static int comment_value(const char *c, const char *key, double *v) {
  size_t k = strlen(key);
  while (*c == ' ') c++;
  if (strncmp(c, key, k)) return 0;
  c += k;
  while (*c == ' ') c++;
  if (*c != '=' && *c != ':') return 0;
  char *end;
  double x = strtod(c + 1, &end);
  while (*end == ' ') end++;
  if (end == c + 1 || *end) return -1;
  *v = x;
  return 1;
}

rc_status jam_etable_read(const char *path, jam_etable **out) {
  rc_csv_t *csv;
  *out = NULL;
  RC_TRY(rc_csv_read(path, &csv));
  int cd, ce;
  rc_status st = rc_csv_require(csv, "delta_r", &cd);
  if (!st) st = rc_csv_require(csv, "dE", &ce);
  double radius = NAN, kappa_s = NAN;
  for (int i = 0; i < csv->ncomments && !st; i++) {
    int r = comment_value(csv->comments[i], "radius", &radius);
    if (!r) r = comment_value(csv->comments[i], "kappa_s", &kappa_s);
    if (r < 0)
      st = rc_error(RC_EINPUT, "%s: comment '# %s' is not 'KEY = NUMBER'",
                    path, csv->comments[i]);
  }
  double *d = NULL, *e = NULL;
  if (!st) {
    d = malloc((size_t)(csv->nrows > 0 ? csv->nrows : 1) * sizeof(double));
    e = malloc((size_t)(csv->nrows > 0 ? csv->nrows : 1) * sizeof(double));
    if (!d || !e) st = rc_error(RC_ENOMEM, "out of memory");
  }
  if (!st) {
    for (int i = 0; i < csv->nrows; i++) {
      d[i] = rc_csv_get(csv, i, cd);
      e[i] = rc_csv_get(csv, i, ce);
    }
    st = build(csv->nrows, d, e, csv->lines, path, radius, kappa_s, out);
  }
  free(d);
  free(e);
  rc_csv_free(csv);
  return st;
}

rc_status jam_etable_eval(const jam_etable *t, double delta_r, double *dE,
                          double *slope) {
  if (!(delta_r >= t->lo && delta_r <= t->hi))
    return rc_error(RC_EINPUT,
                    "delta/r = %g is outside the dE table range [%g, %g] "
                    "(%s)",
                    delta_r, t->lo, t->hi, t->source);
  /* Clamp: ln(t->hi) may round one ulp beyond the last knot. */
  double x = log(delta_r), x0 = t->sp->x[0], x1 = t->sp->x[t->sp->size - 1];
  if (x < x0) x = x0;
  if (x > x1) x = x1;
  double ly, dly;
  /* A NULL accelerator makes evaluation read-only (bisection), so one
   * table can serve several fits at once. */
  int s1 = gsl_spline_eval_e(t->sp, x, NULL, &ly);
  int s2 = gsl_spline_eval_deriv_e(t->sp, x, NULL, &dly);
  if (s1 || s2)
    return rc_error(RC_ESOLVER, "%s: spline evaluation failed at %g",
                    t->source, delta_r);
  *dE = exp(ly);
  if (slope) *slope = dly;
  return RC_OK;
}

void jam_etable_range(const jam_etable *t, double *lo, double *hi) {
  *lo = t->lo;
  *hi = t->hi;
}
double jam_etable_radius(const jam_etable *t) { return t->radius; }
int jam_etable_skipped(const jam_etable *t) { return t->skipped; }
double jam_etable_kappa_s(const jam_etable *t) { return t->kappa_s; }
const char *jam_etable_source(const jam_etable *t) { return t->source; }
