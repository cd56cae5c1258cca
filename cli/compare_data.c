/* rheocap compare: the simulated points of DATA.csv and the models that
 * are compared with them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare.h"
#include "effmed_args.h"
#include "rc_csv.h"

void cmp_points_free(cmp_points_t *pts) {
  for (int i = 0; i < pts->ncomments; i++) free(pts->comments[i]);
  free(pts->comments);
  free(pts->pt);
  free(pts->line);
  *pts = (cmp_points_t){0};
}

static rc_status column(const rc_csv_t *csv, const char *name, const char *why, int *col) {
  *col = rc_csv_col(csv, name);
  if (*col < 0)
    return rc_error(RC_EINPUT, "%s: missing column '%s' (%s; --columns renames, see rheocap "
                    "compare --help)", csv->path, name, why);
  return RC_OK;
}

/* --columns P,C,E[,ERR] into pts->cols; default phi_eff,ca,auto. */
static rc_status column_names(const cmp_opts_t *o, cmp_points_t *pts) {
  const char *def[3] = {"phi_eff", "ca", "auto"};
  for (int k = 0; k < 3; k++) snprintf(pts->cols[k], sizeof pts->cols[k], "%s", def[k]);
  pts->cols[3][0] = '\0';
  pts->eta_auto = 1;
  if (!o->columns) return RC_OK;
  char buf[256];
  if (snprintf(buf, sizeof buf, "%s", o->columns) >= (int)sizeof buf)
    return rc_error(RC_EINPUT, "--columns: '%s' too long", o->columns);
  int n = 0;
  char *save = NULL;
  for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    if (n == 4 || strlen(t) >= sizeof pts->cols[0])
      return rc_error(RC_EINPUT, "--columns '%s': expected PHI,CA,ETA[,ERR]", o->columns);
    snprintf(pts->cols[n++], sizeof pts->cols[0], "%s", t);
  }
  if (n < 3) return rc_error(RC_EINPUT, "--columns '%s': expected PHI,CA,ETA[,ERR]", o->columns);
  pts->eta_auto = 0;
  if (n == 3) snprintf(pts->cols[3], sizeof pts->cols[3], "%.58s_err", pts->cols[2]);
  return RC_OK;
}

static rc_status fill(const rc_csv_t *csv, cmp_points_t *pts) {
  int cphi, cca, ceta[2] = {-1, -1}, cerr[2] = {-1, -1}, cglued = -1;
  RC_TRY(column(csv, pts->cols[0], "the effective volume fraction", &cphi));
  RC_TRY(column(csv, pts->cols[1], "the capillary number", &cca));
  if (pts->eta_auto) {
    /* With glued walls ca is taken at the bulk rate, and so must eta be
     * (docs/dense.md, campaign data format); columns are looked up only
     * where some row needs them. */
    cglued = rc_csv_col(csv, "cells_glued");
  } else {
    RC_TRY(column(csv, pts->cols[2], "the simulated eta_rel", &ceta[0]));
    RC_TRY(column(csv, pts->cols[3], "the error of eta_rel", &cerr[0]));
  }
  for (int i = 0; i < csv->nrows; i++) {
    effmed_sim_point_t *q = &pts->pt[i];
    int bulk = 0;
    if (pts->eta_auto) {
      double g = 0;
      if (cglued >= 0) RC_TRY(rc_csv_finite(csv, i, cglued, &g));
      bulk = g > 0;
      if (ceta[bulk] < 0) {
        const char *e = bulk ? "eta_rel_bulk" : "eta_rel";
        const char *why = bulk ? "eta at the bulk rate, for the rows with cells_glued > 0"
                               : "the simulated eta_rel";
        char en[64];
        snprintf(en, sizeof en, "%s_err", e);
        RC_TRY(column(csv, e, why, &ceta[bulk]));
        RC_TRY(column(csv, en, "its one-sigma error", &cerr[bulk]));
      }
      pts->n_bulk += bulk;
    }
    RC_TRY(rc_csv_finite(csv, i, cphi, &q->phi));
    RC_TRY(rc_csv_finite(csv, i, cca, &q->ca));
    RC_TRY(rc_csv_finite(csv, i, ceta[bulk], &q->eta));
    RC_TRY(rc_csv_finite(csv, i, cerr[bulk], &q->eta_err));
    pts->line[i] = csv->lines[i];
  }
  return RC_OK;
}

rc_status cmp_points_read(const cmp_opts_t *o, cmp_points_t *pts) {
  *pts = (cmp_points_t){0};
  RC_TRY(column_names(o, pts));
  rc_csv_t *csv = NULL;
  RC_TRY(rc_csv_read_mixed(o->data, &csv));
  rc_status st = RC_OK;
  if (csv->nrows < 1) st = rc_error(RC_EINPUT, "%s: no data rows", o->data);
  if (!st) {
    pts->n = csv->nrows;
    pts->pt = calloc((size_t)pts->n, sizeof *pts->pt);
    pts->line = calloc((size_t)pts->n, sizeof *pts->line);
    pts->comments = calloc((size_t)csv->ncomments + 1, sizeof *pts->comments);
    if (!pts->pt || !pts->line || !pts->comments) st = rc_error(RC_ENOMEM, "out of memory");
  }
  if (!st) st = fill(csv, pts);
  /* the provenance of the data, echoed in the output */
  for (int i = 0; !st && i < csv->ncomments; i++) {
    pts->comments[i] = strdup(csv->comments[i]);
    if (!pts->comments[i]) st = rc_error(RC_ENOMEM, "out of memory");
    else pts->ncomments++;
  }
  rc_csv_free(csv);
  if (st) cmp_points_free(pts);
  return st;
}

void cmp_models_free(cmp_model_t *m, int nmodels) {
  for (int i = 0; i < nmodels; i++) {
    effmed_solver_free(m[i].s);
    effmed_table_free(m[i].t);
    free(m[i].res);
    m[i] = (cmp_model_t){0};
  }
}

/* The table of model `m`: a --table of its kind (ca,chi,eta_in for
 * confined, ca,eta_in otherwise), else the default. */
static rc_status pick_table(const cmp_opts_t *o, effmed_model m, int asked_alone,
                            cmp_model_t *out) {
  const int want_chi = m == EFFMED_CONFINED;
  const char *other = NULL;
  for (int i = 0; i < o->ntables; i++) {
    effmed_table_t *t = NULL;
    effmed_table_info_t ti;
    RC_TRY(effmed_table_read(o->tables[i], &t));
    rc_status st = effmed_table_info(t, &ti);
    if (!st && ti.has_chi == want_chi) {
      out->t = t;
      snprintf(out->table, sizeof out->table, "%s", o->tables[i]);
      return RC_OK;
    }
    effmed_table_free(t);
    if (st) return st;
    other = o->tables[i];
  }
  /* A table given for this very model but of the wrong kind is a mistake;
   * with --model all the other models keep their defaults. */
  if (other && asked_alone)
    return rc_error(RC_EINPUT, "--table %s: model %s needs a %s table (see rheocap predict "
                    "--help)", other, effmed_model_name(m),
                    want_chi ? "ca,chi,eta_in" : "ca,eta_in");
  RC_TRY(cli_effmed_default_table(m, "compare", out->table, sizeof out->table));
  return effmed_table_read(out->table, &out->t);
}

rc_status cmp_models_setup(const cmp_opts_t *o, cmp_model_t *m, int *nmodels) {
  *nmodels = 0;
  effmed_model list[3] = {EFFMED_DILUTE, EFFMED_KRIEGER, EFFMED_CONFINED};
  int n = 3;
  if (strcmp(o->model, "all")) {
    n = 1;
    rc_status st = effmed_model_parse(o->model, &list[0]);
    if (st) return rc_error(RC_EINPUT, "--model '%s'; allowed: dilute, krieger, confined, all",
                            o->model);
  }
  if (o->ntables == 2) {
    effmed_table_t *a = NULL, *b = NULL;
    effmed_table_info_t ia, ib;
    rc_status st = effmed_table_read(o->tables[0], &a);
    if (!st) st = effmed_table_read(o->tables[1], &b);
    if (!st) st = effmed_table_info(a, &ia);
    if (!st) st = effmed_table_info(b, &ib);
    if (!st && ia.has_chi == ib.has_chi)
      st = rc_error(RC_EINPUT, "--table %s and --table %s are both %s tables; give at most "
                    "one of each kind", o->tables[0], o->tables[1],
                    ia.has_chi ? "ca,chi,eta_in" : "ca,eta_in");
    effmed_table_free(a);
    effmed_table_free(b);
    RC_TRY(st);
  }
  rc_status st = RC_OK;
  for (int i = 0; !st && i < n; i++) {
    cmp_model_t *x = &m[i];
    x->p = o->p;
    x->p.model = list[i];
    (*nmodels)++;
    st = effmed_params_check(&x->p);
    if (!st) st = pick_table(o, list[i], n == 1, x);
    if (!st) st = effmed_solver_create(&x->p, x->t, &x->s);
  }
  return st;
}

rc_status cmp_model_run(const cmp_opts_t *o, const cmp_points_t *pts, cmp_model_t *m) {
  m->res = calloc((size_t)pts->n, sizeof *m->res);
  if (!m->res) return rc_error(RC_ENOMEM, "out of memory");
  RC_TRY(effmed_compare_points(m->s, &m->p, pts->n, pts->pt, o->data, pts->line,
                               o->table_err_pct / 100.0, m->res));
  effmed_stats_t st;
  RC_TRY(effmed_solver_stats(m->s, &st));
  m->rhs_evals = st.rhs_evals;
  return RC_OK;
}
