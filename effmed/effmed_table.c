/* eta_in tables: reading, validation, interpolation.
 *
 * Interpolation is linear in (ln Ca, ln eta_in): single-cell viscosities
 * are plotted and behave as power laws over decades of Ca (fig_visc_sc_conf),
 * and a power law is then reproduced exactly.  In chi it is linear in
 * eta_in itself, as the paper does below eq_effmed_visc ("linearly
 * interpolated over the missing intermediate confinement values").  Beyond
 * each end the value is held constant (the paper's continuation,
 * fig_visc_sc_conf caption and the footnote in sec_effmed). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "effmed_internal.h"
#include "rc_csv.h"

void effmed_table_free(effmed_table_t *t) {
  if (!t) return;
  for (int i = 0; i < t->ncomments; i++) free(t->comments[i]);
  free(t->comments);
  free(t->chi);
  free(t->off);
  free(t->lca);
  free(t->leta);
  free(t->slope);
  free(t);
}

/* Validates rows in file order and builds the table.  line[i] is the file
 * line of row i for messages. */
static rc_status build(int n, const double *ca, const double *chi,
                       const double *eta, const int *line, const char *path,
                       effmed_table_t **out) {
  *out = NULL;
  const char *layout = chi ? "ca,chi,eta_in" : "ca,eta_in";
  if (n < 2)
    return rc_error(RC_EINPUT,
                    "%s:%d: the table has %d data row%s; a %s table needs at "
                    "least two Ca points (per chi block)",
                    path, n ? line[0] : 0, n, n == 1 ? "" : "s", layout);
  for (int i = 0; i < n; i++) {
    if (!isfinite(ca[i]) || !isfinite(eta[i]) || (chi && !isfinite(chi[i])))
      return rc_error(RC_EINPUT, "%s:%d: value is not finite; allowed: finite "
                      "numbers", path, line[i]);
    if (ca[i] <= 0)
      return rc_error(RC_EINPUT, "%s:%d: ca = %g; allowed: ca > 0", path,
                      line[i], ca[i]);
    if (eta[i] <= 0)
      return rc_error(RC_EINPUT, "%s:%d: eta_in = %g; allowed: eta_in > 0 "
                      "(it is interpolated in log)", path, line[i], eta[i]);
    if (chi && chi[i] < 0)
      return rc_error(RC_EINPUT, "%s:%d: chi = %g; allowed: chi >= 0", path,
                      line[i], chi[i]);
  }
  /* Blocks of equal chi, in increasing chi, Ca strictly increasing inside. */
  int nb = 1;
  for (int i = 1; i < n; i++) {
    if (chi && chi[i] != chi[i - 1]) {
      if (chi[i] < chi[i - 1])
        return rc_error(RC_EINPUT,
                        "%s:%d: chi = %g after chi = %g: rows are not sorted; "
                        "allowed: blocks of equal chi in increasing chi, Ca "
                        "increasing within each block",
                        path, line[i], chi[i], chi[i - 1]);
      nb++;
      continue;
    }
    if (ca[i] == ca[i - 1])
      return rc_error(RC_EINPUT, "%s:%d: duplicate ca = %g (also on line %d)%s",
                      path, line[i], ca[i], line[i - 1],
                      chi ? " in the same chi block" : "");
    if (ca[i] < ca[i - 1])
      return rc_error(RC_EINPUT,
                      "%s:%d: ca = %g after ca = %g: rows are not sorted; "
                      "allowed: ca strictly increasing%s",
                      path, line[i], ca[i], ca[i - 1],
                      chi ? " within each chi block" : "");
  }
  effmed_table_t *t = calloc(1, sizeof *t);
  if (!t) return rc_error(RC_ENOMEM, "out of memory");
  snprintf(t->path, sizeof t->path, "%s", path);
  t->has_chi = chi != NULL;
  t->nblocks = nb;
  t->npoints = n;
  t->chi = calloc((size_t)nb, sizeof *t->chi);
  t->off = calloc((size_t)nb + 1, sizeof *t->off);
  t->lca = malloc((size_t)n * sizeof *t->lca);
  t->leta = malloc((size_t)n * sizeof *t->leta);
  t->slope = calloc((size_t)n, sizeof *t->slope);
  if (!t->chi || !t->off || !t->lca || !t->leta || !t->slope) {
    effmed_table_free(t);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  int b = 0;
  for (int i = 0; i < n; i++) {
    if (i > 0 && chi && chi[i] != chi[i - 1]) t->off[++b] = i;
    t->chi[b] = chi ? chi[i] : 0.0;
    t->lca[i] = log(ca[i]);
    t->leta[i] = log(eta[i]);
  }
  t->off[nb] = n;
  t->ca_min = 0;
  t->ca_max = INFINITY;
  for (b = 0; b < nb; b++) {
    int lo = t->off[b], hi = t->off[b + 1];
    if (hi - lo < 2) {
      rc_status st = rc_error(
          RC_EINPUT,
          "%s:%d: the block chi = %g has one Ca point; allowed: at least two "
          "Ca points per chi block",
          path, line[lo], t->chi[b]);
      effmed_table_free(t);
      return st;
    }
    for (int i = lo; i + 1 < hi; i++)
      t->slope[i] = (t->leta[i + 1] - t->leta[i]) / (t->lca[i + 1] - t->lca[i]);
    t->ca_min = fmax(t->ca_min, ca[lo]);
    t->ca_max = fmin(t->ca_max, ca[hi - 1]);
  }
  *out = t;
  return RC_OK;
}

rc_status effmed_table_create(int n, const double *ca, const double *chi,
                              const double *eta_in, const char *label,
                              effmed_table_t **out) {
  if (!ca || !eta_in || !out || n < 0)
    return rc_error(RC_EINTERNAL, "effmed_table_create: NULL argument");
  int *line = malloc((size_t)(n > 0 ? n : 1) * sizeof *line);
  if (!line) return rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < n; i++) line[i] = i + 1;
  rc_status st = build(n, ca, chi, eta_in, line, label ? label : "table",
                       out);
  free(line);
  return st;
}

/* Line number of the header (first line neither blank nor '#'), for
 * messages about columns; rc_csv keeps the line numbers of rows only. */
static int header_line(const char *path) {
  FILE *fp = fopen(path, "r");
  if (!fp) return 0;
  char buf[4096];
  int n = 0, found = 0;
  while (!found && fgets(buf, sizeof buf, fp)) {
    n++;
    const char *c = buf;
    while (*c == ' ' || *c == '\t') c++;
    found = *c && *c != '#' && *c != '\n' && *c != '\r';
  }
  fclose(fp);
  return found ? n : 0;
}

rc_status effmed_table_read(const char *path, effmed_table_t **out) {
  *out = NULL;
  rc_csv_t *csv = NULL;
  RC_TRY(rc_csv_read(path, &csv));
  int ica = rc_csv_col(csv, "ca"), ichi = rc_csv_col(csv, "chi"),
      ieta = rc_csv_col(csv, "eta_in");
  int expected = 2 + (ichi >= 0);
  rc_status st = RC_OK;
  if (ica < 0 || ieta < 0 || csv->ncols != expected) {
    char hdr[512] = "";
    for (int i = 0; i < csv->ncols; i++) {
      size_t len = strlen(hdr);
      snprintf(hdr + len, sizeof hdr - len, "%s%s", i ? "," : "", csv->names[i]);
    }
    st = rc_error(RC_EINPUT,
                  "%s:%d: header '%s': %s; allowed headers: 'ca,eta_in' or "
                  "'ca,chi,eta_in' (any order)",
                  path, header_line(path), hdr,
                  ica < 0    ? "missing column 'ca'"
                  : ieta < 0 ? "missing column 'eta_in'"
                             : "unknown extra column");
    rc_csv_free(csv);
    return st;
  }
  int n = csv->nrows;
  double *v = malloc((size_t)(3 * (n > 0 ? n : 1)) * sizeof *v);
  if (!v) {
    rc_csv_free(csv);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  double *ca = v, *chi = v + n, *eta = v + 2 * n;
  for (int i = 0; i < n; i++) {
    ca[i] = rc_csv_get(csv, i, ica);
    eta[i] = rc_csv_get(csv, i, ieta);
    chi[i] = ichi >= 0 ? rc_csv_get(csv, i, ichi) : 0.0;
  }
  st = build(n, ca, ichi >= 0 ? chi : NULL, eta, csv->lines, path, out);
  free(v);
  if (st == RC_OK && csv->ncomments > 0) {
    effmed_table_t *t = *out;
    t->comments = calloc((size_t)csv->ncomments, sizeof *t->comments);
    if (!t->comments) st = rc_error(RC_ENOMEM, "out of memory");
    for (int i = 0; st == RC_OK && i < csv->ncomments; i++) {
      t->comments[i] = strdup(csv->comments[i]);
      if (!t->comments[i]) st = rc_error(RC_ENOMEM, "out of memory");
      t->ncomments = i + 1;
    }
    if (st != RC_OK) {
      effmed_table_free(t);
      *out = NULL;
    }
  }
  rc_csv_free(csv);
  return st;
}

rc_status effmed_table_info(const effmed_table_t *t, effmed_table_info_t *info) {
  if (!t || !info) return rc_error(RC_EINTERNAL, "effmed_table_info: NULL");
  info->path = t->path;
  info->has_chi = t->has_chi;
  info->nblocks = t->nblocks;
  info->npoints = t->npoints;
  info->chi_min = t->chi[0];
  info->chi_max = t->chi[t->nblocks - 1];
  info->ca_min = t->ca_min;
  info->ca_max = t->ca_max;
  info->ncomments = t->ncomments;
  info->comments = (const char *const *)t->comments;
  return RC_OK;
}

double effmed_block_eval(const effmed_table_t *t, int b, double l,
                         double *slope, int *hint) {
  int lo = t->off[b], hi = t->off[b + 1] - 1;
  const double *x = t->lca;
  if (l <= x[lo]) {
    *slope = 0;
    return t->leta[lo];
  }
  if (l >= x[hi]) {
    *slope = 0;
    return t->leta[hi];
  }
  /* Segment i with x[i] <= l < x[i+1]; successive RHS calls move little in
   * ln Ca, so the cached segment usually still holds. */
  int i = *hint;
  if (i < lo || i >= hi || l < x[i] || l >= x[i + 1]) {
    int a = lo, c = hi; /* x[a] <= l < x[c] */
    while (c - a > 1) {
      int m = (a + c) / 2;
      if (x[m] <= l) a = m; else c = m;
    }
    i = a;
    *hint = i;
  }
  *slope = t->slope[i];
  return t->leta[i] + t->slope[i] * (l - x[i]);
}

double effmed_table_eval_fast(const effmed_table_t *t, double l, double chi,
                              double *deta_dl, int *hints) {
  int nb = t->nblocks;
  if (nb == 1 || chi <= t->chi[0] || chi >= t->chi[nb - 1]) {
    double s;
    int b = (nb == 1 || chi <= t->chi[0]) ? 0 : nb - 1;
    double e = exp(effmed_block_eval(t, b, l, &s, &hints[b]));
    *deta_dl = e * s;
    return e;
  }
  int a = 0, c = nb - 1; /* chi[a] <= chi < chi[c] */
  while (c - a > 1) {
    int m = (a + c) / 2;
    if (t->chi[m] <= chi) a = m; else c = m;
  }
  double w = (chi - t->chi[a]) / (t->chi[a + 1] - t->chi[a]);
  double sa, sb;
  double ea = exp(effmed_block_eval(t, a, l, &sa, &hints[a]));
  double eb = exp(effmed_block_eval(t, a + 1, l, &sb, &hints[a + 1]));
  *deta_dl = (1 - w) * ea * sa + w * eb * sb;
  return (1 - w) * ea + w * eb;
}

rc_status effmed_table_eval(const effmed_table_t *t, double ca, double chi,
                            double *eta_in, double *dlog_dlogca) {
  if (!t || !eta_in) return rc_error(RC_EINTERNAL, "effmed_table_eval: NULL");
  if (!(ca > 0) || !isfinite(ca))
    return rc_error(RC_EINPUT, "eta_in(Ca = %g): allowed: finite Ca > 0", ca);
  if (t->has_chi && (!(chi >= 0) || !isfinite(chi)))
    return rc_error(RC_EINPUT, "eta_in(chi = %g): allowed: finite chi >= 0",
                    chi);
  int *hints = calloc((size_t)t->nblocks, sizeof *hints);
  if (!hints) return rc_error(RC_ENOMEM, "out of memory");
  double d;
  *eta_in = effmed_table_eval_fast(t, log(ca), chi, &d, hints);
  if (dlog_dlogca) *dlog_dlogca = d / *eta_in;
  free(hints);
  return RC_OK;
}
