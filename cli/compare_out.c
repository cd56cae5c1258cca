/* rheocap compare: the per-point CSV and the JSON summary per model and
 * phi range, both made in memory and written only when complete. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "compare.h"
#include "effmed_args.h"
#include "rc_output.h"
#include "rc_version.h"

/* A model holds in a range where this share of its points is within
 * 2 sigma (95 % would be expected of exact errors; 80 % leaves room for
 * one outlier in five). */
static const double HOLDS_FRACTION = 0.8;

/* The ranges of the summary: each [edge_k, edge_k+1), then all points. */
static int nranges(const cmp_opts_t *o) { return o->nedges; }

static void range_bounds(const cmp_opts_t *o, int k, double *lo, double *hi) {
  if (k < o->nedges - 1) {
    *lo = o->edges[k];
    *hi = o->edges[k + 1];
  } else {
    *lo = -HUGE_VAL;
    *hi = HUGE_VAL;
  }
}

static int holds(const effmed_cmp_range_t *r) {
  return r->n > 0 && r->frac_within_2sigma >= HOLDS_FRACTION;
}

static void csv_header(FILE *fp, const cmp_opts_t *o, const cmp_points_t *pts,
                       const cmp_model_t *m, int nmodels) {
  fprintf(fp, "# rheocap %s (commit %s) compare %s\n", RHEOCAP_VERSION, RHEOCAP_GIT_COMMIT,
          o->data);
  for (int i = 0; i < pts->ncomments; i++) fprintf(fp, "# data provenance: %s\n", pts->comments[i]);
  if (pts->eta_auto)
    fprintf(fp, "# columns: phi_eff = %s, ca = %s, eta_sim = eta_rel_bulk (%d points with "
            "cells_glued > 0) or eta_rel (%d points), errors from the _err columns\n",
            pts->cols[0], pts->cols[1], pts->n_bulk, pts->n - pts->n_bulk);
  else
    fprintf(fp, "# columns: phi_eff = %s, ca = %s, eta_sim = %s, eta_sim_err = %s\n",
            pts->cols[0], pts->cols[1], pts->cols[2], pts->cols[3]);
  fprintf(fp, "# dev_pct = 100 (eta_model - eta_sim)/eta_sim; dev_sigma = (eta_model - "
          "eta_sim)/sqrt(eta_sim_err^2 + (%g %% eta_model ln eta_model)^2), %g %% the error of "
          "eta_in\n", o->table_err_pct, o->table_err_pct);
  for (int k = 0; k < nmodels; k++) {
    fprintf(fp, "# --- %s\n", effmed_model_name(m[k].p.model));
    effmed_table_info_t ti;
    effmed_table_info(m[k].t, &ti);
    cli_effmed_header(fp, &m[k].p, &ti);
  }
}

static void csv_rows(FILE *fp, const cmp_points_t *pts, const cmp_model_t *m, int nmodels) {
  fprintf(fp, "line,model,phi_eff,ca,eta_sim,eta_sim_err,eta_model,ca_eff_model,chi,dev_pct,"
          "dev_sigma,within_2sigma\n");
  for (int i = 0; i < pts->n; i++)
    for (int k = 0; k < nmodels; k++) {
      const effmed_sim_point_t *q = &pts->pt[i];
      const effmed_cmp_t *r = &m[k].res[i];
      fprintf(fp, "%d,%s,%.10g,%.10g,%.10g,%.6g,%.10g,%.10g,%.10g,%.6g,%.6g,%d\n",
              pts->line[i], effmed_model_name(m[k].p.model), q->phi, q->ca, q->eta, q->eta_err,
              r->eta_model, r->ca_eff_model, r->chi, r->dev_pct, r->dev_sigma,
              fabs(r->dev_sigma) <= 2.0);
    }
}

static void csv_summary(FILE *fp, const cmp_opts_t *o, const cmp_points_t *pts,
                        const cmp_model_t *m, int nmodels) {
  for (int k = 0; k < nmodels; k++)
    for (int j = 0; j < nranges(o); j++) {
      double lo, hi;
      effmed_cmp_range_t r;
      range_bounds(o, j, &lo, &hi);
      effmed_compare_range(pts->n, pts->pt, m[k].res, lo, hi, &r);
      char what[64];
      if (isfinite(lo)) snprintf(what, sizeof what, "phi_eff in [%g, %g)", lo, hi);
      else snprintf(what, sizeof what, "all points");
      if (!r.n) {
        fprintf(fp, "# summary %s, %s: no points\n", effmed_model_name(m[k].p.model), what);
        continue;
      }
      fprintf(fp, "# summary %s, %s: %d points, mean |dev| %.3g %%, max %.3g %% (phi_eff %g, "
              "Ca %g), bias %+.3g %%, rms dev/sigma %.3g, within 2 sigma %d of %d: %s\n",
              effmed_model_name(m[k].p.model), what, r.n, r.mean_abs_pct, r.max_abs_pct,
              r.max_at_phi, r.max_at_ca, r.mean_pct, r.rms_sigma, r.n_within_2sigma, r.n,
              holds(&r) ? "holds" : "does not hold");
    }
}

static cJSON *num(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static cJSON *range_json(const effmed_cmp_range_t *r) {
  cJSON *j = cJSON_CreateObject();
  if (!j) return NULL;
  cJSON_AddItemToObject(j, "phi_lo", num(r->lo));
  cJSON_AddItemToObject(j, "phi_hi", num(r->hi));
  cJSON_AddNumberToObject(j, "n", r->n);
  cJSON_AddItemToObject(j, "mean_abs_dev_pct", num(r->mean_abs_pct));
  cJSON_AddItemToObject(j, "max_abs_dev_pct", num(r->max_abs_pct));
  cJSON_AddItemToObject(j, "max_at_phi", num(r->max_at_phi));
  cJSON_AddItemToObject(j, "max_at_ca", num(r->max_at_ca));
  cJSON_AddItemToObject(j, "mean_dev_pct", num(r->mean_pct));
  cJSON_AddItemToObject(j, "rms_dev_sigma", num(r->rms_sigma));
  cJSON_AddNumberToObject(j, "n_within_2sigma", r->n_within_2sigma);
  cJSON_AddItemToObject(j, "frac_within_2sigma", num(r->frac_within_2sigma));
  cJSON_AddItemToObject(j, "holds", r->n ? cJSON_CreateBool(holds(r)) : cJSON_CreateNull());
  return j;
}

static rc_status model_json(const cmp_opts_t *o, const cmp_points_t *pts, const cmp_model_t *m,
                            cJSON *models) {
  cJSON *j = cJSON_AddObjectToObject(models, effmed_model_name(m->p.model));
  if (!j) return rc_error(RC_ENOMEM, "out of memory");
  effmed_table_info_t ti;
  RC_TRY(effmed_table_info(m->t, &ti));
  cJSON_AddStringToObject(j, "table", m->table);
  cJSON *prov = cJSON_AddArrayToObject(j, "table_provenance");
  for (int i = 0; prov && i < ti.ncomments; i++)
    cJSON_AddItemToArray(prov, cJSON_CreateString(ti.comments[i]));
  cJSON *par = cJSON_AddObjectToObject(j, "params");
  if (par) {
    if (m->p.model == EFFMED_KRIEGER) cJSON_AddNumberToObject(par, "phi_m", m->p.phi_m);
    if (m->p.model == EFFMED_CONFINED) {
      cJSON_AddNumberToObject(par, "c", m->p.c);
      cJSON_AddNumberToObject(par, "v_c", m->p.v_c);
    }
    cJSON_AddStringToObject(par, "method", effmed_method_name(m->p.method));
    cJSON_AddNumberToObject(par, "rtol", m->p.rtol);
  }
  cJSON_AddNumberToObject(j, "rhs_evals", (double)m->rhs_evals);
  int ncont = 0;
  for (int i = 0; i < pts->n; i++) ncont += m->res[i].continuation != 0;
  cJSON_AddNumberToObject(j, "points_with_continuation", ncont);
  cJSON *rs = cJSON_AddArrayToObject(j, "ranges");
  for (int k = 0; rs && k < nranges(o); k++) {
    double lo, hi;
    effmed_cmp_range_t r;
    range_bounds(o, k, &lo, &hi);
    RC_TRY(effmed_compare_range(pts->n, pts->pt, m->res, lo, hi, &r));
    cJSON *x = range_json(&r);
    if (!x) return rc_error(RC_ENOMEM, "out of memory");
    if (k == nranges(o) - 1) cJSON_AddItemToObject(j, "all", x);
    else cJSON_AddItemToArray(rs, x);
  }
  return RC_OK;
}

static rc_status summary_json(const cmp_opts_t *o, const cmp_points_t *pts, const cmp_model_t *m,
                              int nmodels, cJSON **out) {
  cJSON *root = cJSON_CreateObject();
  if (!root) return rc_error(RC_ENOMEM, "out of memory");
  cJSON_AddStringToObject(root, "input", o->data);
  cJSON_AddStringToObject(root, "rheocap_version", RHEOCAP_VERSION);
  cJSON_AddStringToObject(root, "commit", RHEOCAP_GIT_COMMIT);
  cJSON_AddNumberToObject(root, "points", pts->n);
  cJSON *cols = cJSON_AddObjectToObject(root, "columns");
  if (cols) {
    cJSON_AddStringToObject(cols, "phi_eff", pts->cols[0]);
    cJSON_AddStringToObject(cols, "ca", pts->cols[1]);
    if (pts->eta_auto) {
      cJSON_AddStringToObject(cols, "eta_sim", "eta_rel_bulk where cells_glued > 0, else eta_rel");
      cJSON_AddNumberToObject(cols, "points_bulk", pts->n_bulk);
    } else {
      cJSON_AddStringToObject(cols, "eta_sim", pts->cols[2]);
      cJSON_AddStringToObject(cols, "eta_sim_err", pts->cols[3]);
    }
  }
  cJSON_AddNumberToObject(root, "table_err_pct", o->table_err_pct);
  cJSON_AddStringToObject(root, "dev_pct", "100 (eta_model - eta_sim)/eta_sim");
  cJSON_AddStringToObject(root, "dev_sigma",
                          "(eta_model - eta_sim)/sqrt(eta_sim_err^2 + (table_err eta_model "
                          "ln eta_model)^2), table_err: relative error of eta_in");
  cJSON_AddStringToObject(root, "holds", "n > 0 and frac_within_2sigma >= 0.8");
  cJSON *models = cJSON_AddObjectToObject(root, "models");
  rc_status st = models ? RC_OK : rc_error(RC_ENOMEM, "out of memory");
  for (int k = 0; !st && k < nmodels; k++) st = model_json(o, pts, &m[k], models);
  if (st) {
    cJSON_Delete(root);
    return st;
  }
  *out = root;
  return RC_OK;
}

rc_status cmp_write(const cmp_opts_t *o, const cmp_points_t *pts, const cmp_model_t *m,
                    int nmodels) {
  char *text = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&text, &len);
  if (!fp) return rc_error(RC_ENOMEM, "open_memstream failed");
  csv_header(fp, o, pts, m, nmodels);
  csv_rows(fp, pts, m, nmodels);
  csv_summary(fp, o, pts, m, nmodels);
  fclose(fp);
  cJSON *root = NULL;
  rc_status st = o->json ? summary_json(o, pts, m, nmodels, &root) : RC_OK;
  /* JSON first: a failure there leaves no CSV behind either. */
  if (!st && o->json) st = rc_json_write_file(o->json, root);
  if (!st && o->csv) st = rc_file_write_atomic(o->csv, text);
  if (!st && !o->csv) fputs(text, stdout);
  cJSON_Delete(root);
  free(text);
  return st;
}
