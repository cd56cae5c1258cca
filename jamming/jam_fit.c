/* What every fit shares besides the solver: options, validation and
 * selection of rows, weights, starting lines, and the JSON of a result. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>

#include "jam_nlfit.h"

jam_fit_opts jam_fit_opts_default(void) {
  jam_fit_opts o = {
      .weighting = JAM_WEIGHT_AUTO,
      .window_lo = -HUGE_VAL,
      .window_hi = HUGE_VAL,
      .fix_phic = 0,
      .phic = NAN,
      .dphi_exp = -0.5,
      .units = JAM_UNITS_REDUCED,
      .radius = NAN,
      .kappa_s = NAN,
      .degree = 4,
  };
  return o;
}

const char *jam_loc(const jam_data *d, int i, char *buf, size_t n) {
  const char *src = d->source ? d->source : "data";
  if (d->line)
    snprintf(buf, n, "%s:%d", src, d->line[i]);
  else
    snprintf(buf, n, "%s: row %d", src, i + 1);
  return buf;
}

void jam_sel_free(jam_sel *sel) {
  free(sel->idx);
  free(sel->s);
  sel->idx = NULL;
  sel->s = NULL;
  sel->n = 0;
}

static const char *nm(const char *s, const char *dflt) {
  return s ? s : dflt;
}

/* What is wrong with row i, or NULL; *col and *v name the culprit. */
static const char *row_problem(const jam_data *d, int i, int need,
                               jam_weighting w, const char **col, double *v) {
  const char *xn = nm(d->xname, "x"), *yn = nm(d->yname, "y"),
             *en = nm(d->errname, "err"), *an = nm(d->auxname, "aux");
  static const char *const nonfinite = "is not finite";
  static const char *const nolog = "must be > 0 (its logarithm is used)";
  struct {
    int bad;
    const char *col;
    double v;
    const char *why;
  } t[] = {
      {!isfinite(d->x[i]), xn, d->x[i], nonfinite},
      {!isfinite(d->y[i]), yn, d->y[i], nonfinite},
      {d->err && !isfinite(d->err[i]), en, d->err ? d->err[i] : 0, nonfinite},
      {d->aux && !isfinite(d->aux[i]), an, d->aux ? d->aux[i] : 0, nonfinite},
      {(need & JAM_NEED_XPOS) && !(d->x[i] > 0), xn, d->x[i], nolog},
      {(need & JAM_NEED_YPOS) && !(d->y[i] > 0), yn, d->y[i], nolog},
      {w == JAM_WEIGHT_SIGMA && !(d->err[i] > 0), en,
       d->err ? d->err[i] : 0, "must be > 0 (it weights the residual)"},
      {w == JAM_WEIGHT_RELATIVE && d->y[i] == 0, yn, d->y[i],
       "is 0, which relative weighting cannot use (give an error column or "
       "--weights none)"},
  };
  for (size_t k = 0; k < sizeof t / sizeof t[0]; k++)
    if (t[k].bad) {
      *col = t[k].col;
      *v = t[k].v;
      return t[k].why;
    }
  return NULL;
}

rc_status jam_select(const jam_data *d, const jam_fit_opts *o, int need,
                     int min_rows, const char *kind, jam_sel *sel,
                     jam_fit *res) {
  char at[1200];
  const char *xn = nm(d->xname, "x"), *en = nm(d->errname, "err"),
             *an = nm(d->auxname, "aux");
  memset(sel, 0, sizeof *sel);
  if (!d->x || !d->y || d->n < 0)
    return rc_error(RC_EINTERNAL, "%s fit: data without x or y", kind);
  if ((need & JAM_NEED_AUX) && !d->aux)
    return rc_error(RC_EINPUT, "%s fit: data without the %s column", kind,
                    an);
  jam_weighting w = o->weighting;
  if (w == JAM_WEIGHT_AUTO) w = d->err ? JAM_WEIGHT_SIGMA : JAM_WEIGHT_RELATIVE;
  if (w == JAM_WEIGHT_SIGMA && !d->err)
    return rc_error(RC_EINPUT,
                    "%s: weighting 'sigma' needs an error column '%s'",
                    nm(d->source, "data"), en);
  if (!(o->window_lo <= o->window_hi))
    return rc_error(RC_EINPUT, "%s fit: empty window %g:%g", kind,
                    o->window_lo, o->window_hi);
  sel->idx = malloc((size_t)(d->n > 0 ? d->n : 1) * sizeof(int));
  sel->s = malloc((size_t)(d->n > 0 ? d->n : 1) * sizeof(double));
  if (!sel->idx || !sel->s) {
    jam_sel_free(sel);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  res->x_min = HUGE_VAL;
  res->x_max = -HUGE_VAL;
  res->n_excluded = 0;
  for (int i = 0; i < d->n; i++) {
    double x = d->x[i], y = d->y[i];
    const char *col = NULL;
    double v = 0;
    const char *bad = row_problem(d, i, need, w, &col, &v);
    if (bad) {
      rc_status st = rc_error(RC_EINPUT, "%s: %s = %g %s",
                              jam_loc(d, i, at, sizeof at), col, v, bad);
      jam_sel_free(sel);
      return st;
    }
    if (x < o->window_lo || x > o->window_hi) {
      res->n_excluded++;
      continue;
    }
    sel->idx[sel->n] = i;
    sel->s[sel->n] = w == JAM_WEIGHT_SIGMA      ? d->err[i]
                     : w == JAM_WEIGHT_RELATIVE ? fabs(y)
                                               : 1.0;
    sel->n++;
    if (x < res->x_min) res->x_min = x;
    if (x > res->x_max) res->x_max = x;
  }
  sel->weighting = w == JAM_WEIGHT_SIGMA      ? "sigma"
                   : w == JAM_WEIGHT_RELATIVE ? "relative"
                                             : "none";
  res->weighting = sel->weighting;
  res->x_name = xn;
  res->n = sel->n;
  if (sel->n < min_rows) {
    rc_status st;
    if (d->n >= min_rows)
      st = rc_error(RC_EINPUT,
                    "%s: %d rows inside the window %s = %g:%g, the %s fit "
                    "needs at least %d",
                    nm(d->source, "data"), sel->n, xn, o->window_lo,
                    o->window_hi, kind, min_rows);
    else
      st = rc_error(RC_EINPUT,
                    "%s: %d data rows, the %s fit needs at least %d "
                    "(one more than its free parameters)",
                    nm(d->source, "data"), d->n, kind, min_rows);
    jam_sel_free(sel);
    return st;
  }
  return RC_OK;
}

rc_status jam_pts_make(const jam_data *d, const jam_sel *sel, jam_pts *p) {
  size_t m = (size_t)(sel->n > 0 ? sel->n : 1);
  memset(p, 0, sizeof *p);
  p->x = malloc(m * sizeof(double));
  p->y = malloc(m * sizeof(double));
  p->s = malloc(m * sizeof(double));
  if (d->aux) p->aux = malloc(m * sizeof(double));
  if (!p->x || !p->y || !p->s || (d->aux && !p->aux)) {
    jam_pts_free(p);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  for (int j = 0; j < sel->n; j++) {
    int i = sel->idx[j];
    p->x[j] = d->x[i];
    p->y[j] = d->y[i];
    p->s[j] = sel->s[j];
    if (p->aux) p->aux[j] = d->aux[i];
  }
  p->n = sel->n;
  return RC_OK;
}

void jam_pts_free(jam_pts *p) {
  free(p->x);
  free(p->y);
  free(p->s);
  free(p->aux);
  memset(p, 0, sizeof *p);
}

rc_status jam_loglog_line(int n, const double *x, const double *y, double *a,
                          double *b) {
  double *lx = malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
  double *ly = malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
  if (!lx || !ly) {
    free(lx);
    free(ly);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  int m = 0;
  for (int i = 0; i < n; i++)
    if (x[i] > 0 && y[i] > 0) {
      lx[m] = log(x[i]);
      ly[m] = log(y[i]);
      m++;
    }
  double c00, c01, c11, ss;
  int st = m >= 2 ? gsl_fit_linear(lx, 1, ly, 1, (size_t)m, a, b, &c00, &c01,
                                   &c11, &ss)
                  : GSL_EINVAL;
  free(lx);
  free(ly);
  if (st || !isfinite(*a) || !isfinite(*b))
    return rc_error(RC_ESOLVER, "no straight line through the log-log data");
  return RC_OK;
}

void jam_fit_fill(jam_fit *res, const jam_nlsol *sol, int np,
                  const jam_nlpar *par) {
  res->nparams = np;
  for (int k = 0; k < np; k++) {
    res->name[k] = par[k].name;
    res->value[k] = sol->theta[k];
    res->err[k] = sol->err[k];
    res->fixed[k] = par[k].fixed;
  }
  res->chi2 = sol->chi2;
  res->dof = sol->dof;
  res->chi2_dof = sol->chi2 / sol->dof;
  res->iterations = sol->niter;
  res->stop = sol->stop;
  res->errors = "sqrt(diag((J^T W J)^-1) * chi2/dof) at the optimum "
                "(GSL multifit_nlinear covariance)";
}

rc_status jam_fit_points(const jam_nlproblem *pb, int nstarts, const double *starts,
                         jam_pts *pts, jam_fit *res) {
  jam_nlsol sol;
  const rc_status st = jam_nlfit_run(pb, nstarts, starts, &sol);
  jam_pts_free(pts);
  RC_TRY(st);
  jam_fit_fill(res, &sol, (int)pb->p, pb->par);
  res->starts = nstarts;
  return RC_OK;
}

void jam_fit_extra(jam_fit *res, const char *name, double v) {
  if (res->nextra >= JAM_MAX_EXTRA) return;
  res->extra_name[res->nextra] = name;
  res->extra[res->nextra++] = v;
}

int jam_fit_param(const jam_fit *f, const char *name) {
  for (int k = 0; k < f->nparams; k++)
    if (f->name[k] && !strcmp(f->name[k], name)) return k;
  return -1;
}

static cJSON *num(double v) {
  /* JSON has no inf/nan: cJSON would print null anyway, say so. */
  return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

rc_status jam_fit_json(const jam_fit *f, cJSON **out) {
  cJSON *o = cJSON_CreateObject();
  if (!o) return rc_error(RC_ENOMEM, "out of memory");
  cJSON_AddStringToObject(o, "kind", f->kind ? f->kind : "");
  cJSON_AddStringToObject(o, "model", f->model ? f->model : "");
  cJSON *ps = cJSON_AddObjectToObject(o, "params");
  for (int k = 0; ps && k < f->nparams; k++) {
    cJSON *p = cJSON_AddObjectToObject(ps, f->name[k]);
    if (!p) break;
    cJSON_AddItemToObject(p, "value", num(f->value[k]));
    cJSON_AddItemToObject(p, "err", num(f->err[k]));
    cJSON_AddBoolToObject(p, "fixed", f->fixed[k]);
  }
  cJSON_AddItemToObject(o, "chi2", num(f->chi2));
  cJSON_AddItemToObject(o, "chi2_dof", num(f->chi2_dof));
  cJSON_AddNumberToObject(o, "n", f->n);
  cJSON_AddNumberToObject(o, "dof", f->dof);
  cJSON_AddNumberToObject(o, "n_excluded", f->n_excluded);
  cJSON *r = cJSON_AddObjectToObject(o, "data_range");
  if (r) {
    cJSON_AddStringToObject(r, "column", f->x_name ? f->x_name : "x");
    cJSON_AddItemToObject(r, "min", num(f->x_min));
    cJSON_AddItemToObject(r, "max", num(f->x_max));
  }
  cJSON_AddStringToObject(o, "weighting", f->weighting ? f->weighting : "");
  cJSON_AddStringToObject(o, "errors", f->errors ? f->errors : "");
  cJSON_AddNumberToObject(o, "iterations", f->iterations);
  cJSON_AddNumberToObject(o, "starts", f->starts);
  cJSON_AddStringToObject(o, "stop", f->stop ? f->stop : "");
  for (int k = 0; k < f->nextra; k++)
    cJSON_AddItemToObject(o, f->extra_name[k], num(f->extra[k]));
  /* cJSON's Add* return NULL on allocation failure; one check at the end
   * covers them, since a missing member is as bad as any other. */
  if (!ps || !r || !cJSON_GetObjectItem(o, "stop")) {
    cJSON_Delete(o);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  *out = o;
  return RC_OK;
}
