/* rheocap fit hb|yield|contact|powerlaw|collapse DATA.csv [options] -> JSON
 *
 * Reads the table, hands the columns to jamming/ and prints the result
 * (or writes it atomically with -o) with the input file and the options
 * echoed, so a JSON file says how it was made. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "fit_rows.h"
#include "jam.h"
#include "rc_csv.h"
#include "rc_output.h"
#include "rc_version.h"

typedef struct {
  const char *name;
  const char *cols[4]; /* x, y, err, aux (defaults) */
  const char *expect;  /* the columns as the user writes them */
  const char *summary;
  const char *help;
} kind_t;

enum { OPT_PHIC = 1, OPT_CONTACT = 2, OPT_DEGREE = 4 };

static const kind_t kinds[] = {
    {"hb",
     {"ca", "sigma", "sigma_err", NULL},
     "ca,sigma[,sigma_err]",
     "Herschel-Bulkley sigma = sigma_y + k*Ca^p (eq_HB)",
     "Fits sigma-hat = sigma_y + k*Ca^p (eq_HB) with sigma-hat = sigma r/kappa_S\n"
     "(= Ca_eff).  Parameters sigma_y, k, p.  The paper finds p = 0.56 +- 0.05.\n"
     "Data columns: ca,sigma[,sigma_err]; ca > 0.  --window applies to ca.\n"},
    {"yield",
     {"phi", "sigma_y", "sigma_y_err", NULL},
     "phi,sigma_y[,sigma_y_err]",
     "yield stress sigma_y = A*(phi - phi_c)^n",
     "Fits sigma_y = A*(phi - phi_c)^n (sec_yieldstress; the paper: n ~ 2.5,\n"
     "phi_c ~ 0.66).  Parameters A, phi_c, n.  A free phi_c is kept below the\n"
     "smallest phi fitted; with --phic the rows with phi <= phi_c are left out\n"
     "(reported as n_excluded).  Data columns: phi,sigma_y[,sigma_y_err];\n"
     "sigma_y > 0.  --window applies to phi.\n"},
    {"contact",
     {"phi", "sigma_y", "sigma_y_err", NULL},
     "phi,sigma_y[,sigma_y_err]",
     "contact model sigma_y = c*dE(delta)/r^3*dphi^m, delta/r = 1-(phi_c/phi)^(1/3)",
     "Fits sigma_y = c*dE(delta)/r^3*(phi - phi_c)^m with delta/r =\n"
     "1 - (phi_c/phi)^(1/3) (sec_yieldstress; the paper: c ~ 4.7).  Parameters\n"
     "c, phi_c.  dE(delta/r) comes from --table (the squeeze scene's CSV:\n"
     "header delta_r,dE, comment lines '# radius = R' and '# kappa_s = K', dE\n"
     "in lattice energy units; leading rows with delta_r <= 0 or dE <= 0 are\n"
     "skipped and counted as table_rows_skipped), interpolated by a\n"
     "Steffen spline in (ln delta/r, ln dE); a delta/r outside the table is an\n"
     "error (a free phi_c is confined so that every row stays inside).\n"
     "m = -0.5 by default: the paper's sigma_y = G*gamma_y ~ dE/dphi^0.5.\n"
     "Units: 'reduced' (default) compares sigma_y r/kappa_S, i.e. the model is\n"
     "c*dE/(r^2 kappa_S)*dphi^m; 'lattice' compares sigma_y in dE/r^3 units.\n"
     "Data columns: phi,sigma_y[,sigma_y_err].  --window applies to phi.\n"},
    {"powerlaw",
     {"ca", "eta", "eta_err", NULL},
     "ca,eta[,eta_err]",
     "shear-thinning eta = A*Ca^q on a Ca window",
     "Fits eta = A*Ca^q (fig_visc; the paper: q ~ -0.5) to the rows with Ca in\n"
     "--window A:B.  Parameters A, q.  Data columns: ca,eta[,eta_err]; ca > 0,\n"
     "eta > 0.\n"},
    {"collapse",
     {"ca", "sigma", "sigma_err", "phi"},
     "phi,ca,sigma[,sigma_err]",
     "Olsson-Teitel collapse: phi_c, beta, Delta",
     "Critical jamming collapse (fig_critscal; Olsson & Teitel 2007):\n"
     "  sigma/|phi-phi_c|^Delta = F_pm(Ca/|phi-phi_c|^(beta+Delta)),\n"
     "one branch below and one above phi_c.  Each branch's master curve is a\n"
     "polynomial of degree --degree in log-log; phi_c, beta, Delta and both\n"
     "curves are fitted jointly (least squares in ln sigma, every split of the\n"
     "rows between consecutive distinct phi tried, the best kept).  Errors:\n"
     "covariance of that joint fit scaled by chi2/dof.  Reports collapse_rms\n"
     "(rms deviation of ln sigma from the master curves) and p_critical =\n"
     "Delta/(beta+Delta).  Needs at least two distinct phi on each side.\n"
     "Data columns: phi,ca,sigma[,sigma_err]; ca, sigma > 0.  --window applies\n"
     "to ca.\n"},
};
enum { NKINDS = sizeof kinds / sizeof kinds[0] };

static int kind_opts(const kind_t *k) {
  if (!strcmp(k->name, "yield")) return OPT_PHIC;
  if (!strcmp(k->name, "contact")) return OPT_PHIC | OPT_CONTACT;
  if (!strcmp(k->name, "collapse")) return OPT_PHIC | OPT_DEGREE;
  return 0;
}

static void usage(FILE *fp) {
  fprintf(fp,
          "usage: rheocap fit KIND DATA.csv [MORE.csv ...] [options]   -> JSON\n"
          "       rheocap fit KIND --help\n\nkinds:\n");
  for (int i = 0; i < NKINDS; i++)
    fprintf(fp, "  %-9s %s\n", kinds[i].name, kinds[i].summary);
  fprintf(fp,
          "\nDATA.csv: '#' comment lines, a header of column names, then rows (see\n"
          "each kind's --help for its columns).  The columns a fit reads must hold\n"
          "finite numbers in the rows it uses; other columns may hold text (the\n"
          "campaign table data/dense/rheology.csv, docs/dense.md, is read as it\n"
          "is: e.g. fit hb rheology.csv --columns ca,ca_eff,ca_eff_err --where\n"
          "'phi_eff_nominal>=0.66' --group phi_eff_nominal).  An error column,\n"
          "when present, weights the residuals.  Several files with the same\n"
          "header are read as one table, their rows in the order given (a record\n"
          "kept as series, e.g. the campaign's kappa_alpha series).\n\n"
          "Every fit: GSL multifit_nlinear (trust region, Levenberg-Marquardt)\n"
          "from several starting points; standard errors are\n"
          "sqrt(diag((J^T W J)^-1) * chi2/dof).  The JSON holds params.NAME.value,\n"
          ".err and .fixed, chi2, chi2_dof, n, dof, n_excluded, data_range, the\n"
          "weighting, how errors were computed, the input file and the options.\n\n"
          "options (all kinds):\n"
          "  -o, --output FILE   write the JSON to FILE (atomically), not stdout\n"
          "  --window A:B        fit only rows with A <= x <= B (x is ca for hb,\n"
          "                      powerlaw, collapse and phi for yield, contact);\n"
          "                      either end may be left empty (':0.1')\n"
          "  --weights W         auto (default: sigma if the error column is\n"
          "                      present, else relative) | sigma ((model-y)/err)\n"
          "                      | relative ((model-y)/|y|) | none (model-y);\n"
          "                      collapse residuals are in ln sigma: sigma gives\n"
          "                      err/sigma, the others a unit weight\n"
          "  --columns X,Y[,E]   column names instead of the defaults (collapse:\n"
          "                      PHI,CA,SIGMA[,E])\n"
          "  --where COND        fit only the rows where COND holds: COLUMN OP VALUE,\n"
          "                      OP one of = != < <= > >= (quote it for the shell);\n"
          "                      repeat for more conditions (all must hold)\n"
          "  --group COLUMN      one fit per distinct value of COLUMN (after --where);\n"
          "                      the JSON holds \"groups\": [{..., \"group_value\"}]\n"
          "  --group-table FILE  with --group: also a CSV, one row per group\n"
          "                      (COLUMN,n,P,P_err,...,chi2_dof), written atomically,\n"
          "                      that the next fit reads (e.g. yield on hb's sigma_y)\n"
          "  -h, --help          this text, or the kind's with KIND\n"
          "options (yield, contact, collapse):\n"
          "  --phic V            hold phi_c fixed at V (default: fitted)\n"
          "options (contact):\n"
          "  --table FILE        dE(delta/r) table (required)\n"
          "  --units U           reduced (default; sigma_y r/kappa_S) | lattice\n"
          "  --radius R          capsule radius (default: '# radius' of the table)\n"
          "  --kappa-s K         shear modulus (default: '# kappa_s' of the table)\n"
          "  --dphi-exp M        exponent m of dphi (default -0.5)\n"
          "options (collapse):\n"
          "  --degree K          polynomial degree of each master curve, 1..8\n"
          "                      (default 4)\n\n"
          "exit status: 0 ok, 2 bad input, 1 the fit failed\n");
}

static void kind_usage(FILE *fp, const kind_t *k) {
  fprintf(fp, "usage: rheocap fit %s DATA.csv [MORE.csv ...] [options]   -> JSON\n\n%s\n",
          k->name, k->help);
  fprintf(fp,
          "options:\n"
          "  -o, --output FILE   write the JSON to FILE (atomically), not stdout\n"
          "  --window A:B        fit only rows with A <= %s <= B (an end may be\n"
          "                      empty)\n"
          "  --weights W         auto | sigma | relative | none (default auto:\n"
          "                      sigma if column %s exists, else relative)\n"
          "  --columns LIST      column names (default %s)\n"
          "  --where COND        only rows with COLUMN OP VALUE (= != < <= > >=);\n"
          "                      repeatable, all must hold\n"
          "  --group COLUMN      one fit per distinct value of COLUMN\n"
          "  --group-table FILE  with --group: CSV of the parameters per group\n",
          k->cols[0], k->cols[2], k->expect);
  int ko = kind_opts(k);
  if (ko & OPT_PHIC)
    fprintf(fp, "  --phic V            hold phi_c fixed at V (default: fitted)\n");
  if (ko & OPT_CONTACT)
    fprintf(fp,
            "  --table FILE        dE(delta/r) table (required)\n"
            "  --units U           reduced (default) | lattice\n"
            "  --radius R          capsule radius (default: the table's)\n"
            "  --kappa-s K         shear modulus (default: the table's)\n"
            "  --dphi-exp M        exponent m of dphi (default -0.5)\n");
  if (ko & OPT_DEGREE)
    fprintf(fp,
            "  --degree K          master-curve polynomial degree 1..8 "
            "(default 4)\n");
  fprintf(fp, "  -h, --help          this text\n");
}

static rc_status parse_num(const char *opt, const char *s, double *v) {
  char *end;
  if (!s || !*s) return rc_error(RC_EINPUT, "option %s needs a number", opt);
  *v = strtod(s, &end);
  if (*end || !isfinite(*v))
    return rc_error(RC_EINPUT, "option %s: '%s' is not a finite number", opt,
                    s);
  return RC_OK;
}

/* "A:B", either end empty for unbounded. */
static rc_status parse_window(const char *s, double *lo, double *hi) {
  const char *colon = s ? strchr(s, ':') : NULL;
  if (!colon || strchr(colon + 1, ':'))
    return rc_error(RC_EINPUT, "option --window: '%s' is not A:B",
                    s ? s : "");
  char a[128];
  size_t n = (size_t)(colon - s);
  if (n >= sizeof a)
    return rc_error(RC_EINPUT, "option --window: '%s' too long", s);
  memcpy(a, s, n);
  a[n] = '\0';
  *lo = -HUGE_VAL;
  *hi = HUGE_VAL;
  if (n) RC_TRY(parse_num("--window", a, lo));
  if (colon[1]) RC_TRY(parse_num("--window", colon + 1, hi));
  if (!(*lo <= *hi))
    return rc_error(RC_EINPUT, "option --window: %s is empty (A > B)", s);
  return RC_OK;
}

/* Up to 4 comma-separated names into buf/names. */
static rc_status parse_columns(const char *s, char *buf, size_t n,
                               const char **names, int *count) {
  if (!s || snprintf(buf, n, "%s", s) >= (int)n)
    return rc_error(RC_EINPUT, "option --columns: missing or too long");
  *count = 0;
  char *save = NULL;
  for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    if (*count == 4)
      return rc_error(RC_EINPUT, "option --columns: more than 4 names in '%s'",
                      s);
    names[(*count)++] = t;
  }
  return RC_OK;
}

typedef struct {
  const kind_t *kind;
  const char *files[FIT_MAX_FILES]; /* DATA.csv [MORE.csv ...]: one table */
  int nfiles;
  char data[1024]; /* their names, for messages: "A + B" */
  const char *output, *table, *weights_s, *units_s, *columns_s;
  const char *window_s, *group, *group_table;
  fit_where_t where[FIT_MAX_WHERE];
  int nwhere;
  jam_fit_opts o;
} args_t;

static rc_status parse_args(int argc, char **argv, args_t *a, int *help) {
  *help = 0;
  a->o = jam_fit_opts_default();
  int ko = kind_opts(a->kind);
  for (int i = 2; i < argc; i++) {
    char *arg = argv[i], *val = NULL, name[64];
    if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) {
      *help = 1;
      return RC_OK;
    }
    if (arg[0] != '-' || !arg[1]) {
      if (a->nfiles == FIT_MAX_FILES)
        return rc_error(RC_EINPUT, "fit %s: at most %d data files, got more ('%s')",
                        a->kind->name, FIT_MAX_FILES, arg);
      const size_t len = strlen(a->data);
      snprintf(a->data + len, sizeof a->data - len, "%s%s", len ? " + " : "", arg);
      a->files[a->nfiles++] = arg;
      continue;
    }
    /* --opt=value or --opt value */
    const char *eq = strchr(arg, '=');
    size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
    if (len >= sizeof name)
      return rc_error(RC_EINPUT, "fit %s: unknown option '%s'", a->kind->name,
                      arg);
    memcpy(name, arg, len);
    name[len] = '\0';
    static const char *const known[] = {
        "-o", "--output", "--window", "--weights", "--columns", "--phic",
        "--table", "--units", "--radius", "--kappa-s", "--dphi-exp",
        "--degree", "--where", "--group", "--group-table"};
    int found = 0;
    for (size_t k = 0; k < sizeof known / sizeof known[0]; k++)
      found |= !strcmp(name, known[k]);
    if (!found)
      return rc_error(RC_EINPUT,
                      "fit %s: unknown option '%s' (see rheocap fit %s --help)",
                      a->kind->name, name, a->kind->name);
    int needs = !strcmp(name, "--phic")       ? OPT_PHIC
                : !strcmp(name, "--degree")   ? OPT_DEGREE
                : !strcmp(name, "--table") || !strcmp(name, "--units") ||
                        !strcmp(name, "--radius") ||
                        !strcmp(name, "--kappa-s") ||
                        !strcmp(name, "--dphi-exp")
                    ? OPT_CONTACT
                    : 0;
    if (needs && !(ko & needs))
      return rc_error(RC_EINPUT,
                      "fit %s: option %s does not apply to this kind (see "
                      "rheocap fit %s --help)",
                      a->kind->name, name, a->kind->name);
    if (eq)
      val = (char *)eq + 1;
    else if (i + 1 < argc)
      val = argv[++i];
    else
      return rc_error(RC_EINPUT, "fit %s: option %s needs a value",
                      a->kind->name, name);
    if (!strcmp(name, "-o") || !strcmp(name, "--output")) {
      a->output = val;
    } else if (!strcmp(name, "--window")) {
      a->window_s = val;
      RC_TRY(parse_window(val, &a->o.window_lo, &a->o.window_hi));
    } else if (!strcmp(name, "--weights")) {
      a->weights_s = val;
      if (!strcmp(val, "auto")) a->o.weighting = JAM_WEIGHT_AUTO;
      else if (!strcmp(val, "sigma")) a->o.weighting = JAM_WEIGHT_SIGMA;
      else if (!strcmp(val, "relative")) a->o.weighting = JAM_WEIGHT_RELATIVE;
      else if (!strcmp(val, "none")) a->o.weighting = JAM_WEIGHT_NONE;
      else
        return rc_error(RC_EINPUT,
                        "option --weights: '%s' is not one of "
                        "auto|sigma|relative|none",
                        val);
    } else if (!strcmp(name, "--columns")) {
      a->columns_s = val;
    } else if (!strcmp(name, "--where")) {
      if (a->nwhere == FIT_MAX_WHERE)
        return rc_error(RC_EINPUT, "option --where: at most %d conditions", FIT_MAX_WHERE);
      RC_TRY(fit_where_parse(val, &a->where[a->nwhere++]));
    } else if (!strcmp(name, "--group")) {
      a->group = val;
    } else if (!strcmp(name, "--group-table")) {
      a->group_table = val;
    } else if (!strcmp(name, "--phic")) {
      RC_TRY(parse_num(name, val, &a->o.phic));
      a->o.fix_phic = 1;
    } else if (!strcmp(name, "--table")) {
      a->table = val;
    } else if (!strcmp(name, "--units")) {
      a->units_s = val;
      if (!strcmp(val, "reduced")) a->o.units = JAM_UNITS_REDUCED;
      else if (!strcmp(val, "lattice")) a->o.units = JAM_UNITS_LATTICE;
      else
        return rc_error(RC_EINPUT,
                        "option --units: '%s' is not reduced|lattice", val);
    } else if (!strcmp(name, "--radius")) {
      RC_TRY(parse_num(name, val, &a->o.radius));
    } else if (!strcmp(name, "--kappa-s")) {
      RC_TRY(parse_num(name, val, &a->o.kappa_s));
    } else if (!strcmp(name, "--dphi-exp")) {
      RC_TRY(parse_num(name, val, &a->o.dphi_exp));
    } else if (!strcmp(name, "--degree")) {
      double d;
      RC_TRY(parse_num(name, val, &d));
      if (d != floor(d) || d < 1 || d > 8)
        return rc_error(RC_EINPUT, "option --degree: '%s' is not 1..8", val);
      a->o.degree = (int)d;
    }
  }
  if (!a->nfiles)
    return rc_error(RC_EINPUT, "fit %s: no data file (rheocap fit %s "
                    "DATA.csv, see --help)", a->kind->name, a->kind->name);
  if (a->group_table && !a->group)
    return rc_error(RC_EINPUT, "fit %s: --group-table needs --group COLUMN", a->kind->name);
  if ((ko & OPT_CONTACT) && !a->table)
    return rc_error(RC_EINPUT,
                    "fit contact: --table FILE (the dE(delta/r) table of the "
                    "squeeze scene) is required");
  return RC_OK;
}

static cJSON *num_or_null(double v) {
  return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static rc_status add_echo(cJSON *root, const args_t *a, const char *const *cn,
                          int ncn) {
  cJSON_AddStringToObject(root, "input", a->data);
  cJSON *in = cJSON_AddArrayToObject(root, "inputs");
  for (int i = 0; in && i < a->nfiles; i++) cJSON_AddItemToArray(in, cJSON_CreateString(a->files[i]));
  cJSON_AddStringToObject(root, "rheocap_version", RHEOCAP_VERSION);
  cJSON *o = cJSON_AddObjectToObject(root, "options");
  if (!o) return rc_error(RC_ENOMEM, "out of memory");
  cJSON *w = cJSON_AddArrayToObject(o, "window");
  if (w) {
    cJSON_AddItemToArray(w, num_or_null(a->o.window_lo));
    cJSON_AddItemToArray(w, num_or_null(a->o.window_hi));
  }
  cJSON_AddStringToObject(o, "weights", a->weights_s ? a->weights_s : "auto");
  cJSON *c = cJSON_AddArrayToObject(o, "columns");
  for (int i = 0; c && i < ncn; i++)
    cJSON_AddItemToArray(c, cJSON_CreateString(cn[i]));
  int ko = kind_opts(a->kind);
  if (ko & OPT_PHIC)
    cJSON_AddItemToObject(o, "phic",
                          a->o.fix_phic ? cJSON_CreateNumber(a->o.phic)
                                        : cJSON_CreateString("free"));
  if (ko & OPT_CONTACT) {
    cJSON_AddStringToObject(o, "table", a->table);
    cJSON_AddStringToObject(o, "units",
                            a->o.units == JAM_UNITS_LATTICE ? "lattice"
                                                            : "reduced");
    cJSON_AddItemToObject(o, "radius", num_or_null(a->o.radius));
    cJSON_AddItemToObject(o, "kappa_s", num_or_null(a->o.kappa_s));
    cJSON_AddNumberToObject(o, "dphi_exp", a->o.dphi_exp);
    cJSON_AddStringToObject(o, "interpolation",
                            "steffen in (ln delta_r, ln dE)");
  }
  if (ko & OPT_DEGREE) cJSON_AddNumberToObject(o, "degree", a->o.degree);
  cJSON *wh = cJSON_AddArrayToObject(o, "where");
  for (int i = 0; wh && i < a->nwhere; i++)
    cJSON_AddItemToArray(wh, cJSON_CreateString(a->where[i].text));
  if (a->group) cJSON_AddStringToObject(o, "group", a->group);
  return RC_OK;
}

/* The columns one fit reads, by name and index. */
typedef struct {
  const char *xn, *yn, *an, *en; /* x, y, aux (collapse: phi), err */
  int cx, cy, ca, ce;
} cols_t;

/* One fit on rows[0..n-1] of the table; the columns used must hold finite
 * numbers there (other columns and other rows may hold anything). */
static rc_status fit_subset(const args_t *a, const rc_csv_t *csv, const cols_t *c,
                            const jam_etable *t, const int *rows, int n, jam_fit *f,
                            cJSON **json) {
  const kind_t *k = a->kind;
  size_t m = (size_t)(n > 0 ? n : 1);
  double *x = malloc(m * sizeof *x), *y = malloc(m * sizeof *y);
  double *e = c->ce >= 0 ? malloc(m * sizeof *e) : NULL;
  double *aux = c->ca >= 0 ? malloc(m * sizeof *aux) : NULL;
  int *line = malloc(m * sizeof *line);
  rc_status st = RC_OK;
  if (!x || !y || !line || (c->ce >= 0 && !e) || (c->ca >= 0 && !aux))
    st = rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < n && !st; i++) {
    const int r = rows[i];
    line[i] = csv->lines[r]; /* of its own file: named by rc_csv_row_source */
    st = rc_csv_finite(csv, r, c->cx, &x[i]);
    if (!st) st = rc_csv_finite(csv, r, c->cy, &y[i]);
    if (!st && e) st = rc_csv_finite(csv, r, c->ce, &e[i]);
    if (!st && aux) st = rc_csv_finite(csv, r, c->ca, &aux[i]);
  }
  /* rows from several files: the fit's messages count rows, not lines */
  jam_data d = {.n = n, .x = x, .y = y, .err = e, .aux = aux, .line = a->nfiles > 1 ? NULL : line,
                .source = a->data, .xname = c->xn, .yname = c->yn,
                .errname = c->ce >= 0 ? c->en : NULL, .auxname = c->an};
  if (!st) {
    if (!strcmp(k->name, "hb")) st = jam_fit_hb(&d, &a->o, f);
    else if (!strcmp(k->name, "yield")) st = jam_fit_yield(&d, &a->o, f);
    else if (!strcmp(k->name, "powerlaw")) st = jam_fit_powerlaw(&d, &a->o, f);
    else if (!strcmp(k->name, "collapse")) st = jam_fit_collapse(&d, &a->o, f);
    else st = jam_fit_contact(&d, t, &a->o, f);
  }
  if (!st) st = jam_fit_json(f, json);
  free(x);
  free(y);
  free(e);
  free(aux);
  free(line);
  return st;
}

/* --group-table: a row per group, the parameters with their errors, so a
 * fit of the groups' results (yield on hb's sigma_y) reads it directly. */
static void group_table_row(FILE *fp, const args_t *a, const jam_fit *f, double g, int first) {
  if (first) {
    fprintf(fp, "# rheocap %s fit %s %s --group %s: one row per group\n", RHEOCAP_VERSION,
            a->kind->name, a->data, a->group);
    fprintf(fp, "%s,n", a->group);
    for (int p = 0; p < f->nparams; p++) fprintf(fp, ",%s,%s_err", f->name[p], f->name[p]);
    fprintf(fp, ",chi2_dof\n");
  }
  fprintf(fp, "%.10g,%d", g, f->n);
  for (int p = 0; p < f->nparams; p++) fprintf(fp, ",%.10g,%.10g", f->value[p], f->err[p]);
  fprintf(fp, ",%.10g\n", f->chi2_dof);
}

/* One fit per distinct value of --group among the selected rows. */
static rc_status fit_groups(const args_t *a, const rc_csv_t *csv, const cols_t *c,
                            const jam_etable *t, const int *sel, int nsel, cJSON **out) {
  int cg = rc_csv_col(csv, a->group), ng = 0;
  if (cg < 0)
    return rc_error(RC_EINPUT, "%s: missing column '%s' (named by --group)", a->data, a->group);
  double *g = NULL;
  RC_TRY(fit_rows_groups(csv, cg, sel, nsel, &g, &ng));
  int *rows = malloc((size_t)nsel * sizeof *rows);
  cJSON *root = cJSON_CreateObject();
  char *text = NULL;
  size_t len = 0;
  FILE *fp = a->group_table ? open_memstream(&text, &len) : NULL;
  cJSON *arr = root ? cJSON_AddArrayToObject(root, "groups") : NULL;
  rc_status st = rows && arr && (fp || !a->group_table) ? RC_OK
                                                         : rc_error(RC_ENOMEM, "out of memory");
  if (!st) {
    cJSON_AddStringToObject(root, "kind", a->kind->name);
    cJSON_AddStringToObject(root, "group_by", a->group);
  }
  for (int j = 0; j < ng && !st; j++) {
    int n = 0;
    for (int i = 0; i < nsel; i++)
      if (rc_csv_get(csv, sel[i], cg) == g[j]) rows[n++] = sel[i];
    jam_fit f;
    cJSON *one = NULL;
    st = fit_subset(a, csv, c, t, rows, n, &f, &one);
    if (st) {
      st = rc_error(st, "group %s = %g: %s", a->group, g[j], rc_last_error());
      break;
    }
    cJSON_AddNumberToObject(one, "group_value", g[j]);
    cJSON_AddItemToArray(arr, one);
    if (fp) group_table_row(fp, a, &f, g[j], j == 0);
  }
  if (fp) fclose(fp);
  if (!st && a->group_table) st = rc_file_write_atomic(a->group_table, text);
  free(text);
  free(rows);
  free(g);
  if (st) cJSON_Delete(root);
  else *out = root;
  return st;
}

static rc_status run_fit(const args_t *a) {
  const kind_t *k = a->kind;
  const char *cn[4];
  int ncn = 0;
  char cbuf[512];
  int is_coll = k->cols[3] != NULL;
  /* Columns in user order: x,y[,err], or for collapse phi,ca,sigma[,err]. */
  if (a->columns_s) {
    RC_TRY(parse_columns(a->columns_s, cbuf, sizeof cbuf, cn, &ncn));
    if (ncn < (is_coll ? 3 : 2) || ncn > (is_coll ? 4 : 3))
      return rc_error(RC_EINPUT, "option --columns: '%s' must be %s",
                      a->columns_s, is_coll ? "PHI,CA,SIGMA[,ERR]" : "X,Y[,ERR]");
  } else if (is_coll) {
    cn[0] = k->cols[3];
    cn[1] = k->cols[0];
    cn[2] = k->cols[1];
    cn[3] = k->cols[2];
    ncn = 4;
  } else {
    for (ncn = 0; ncn < 3; ncn++) cn[ncn] = k->cols[ncn];
  }
  cols_t c = {.xn = is_coll ? cn[1] : cn[0], .yn = is_coll ? cn[2] : cn[1],
              .an = is_coll ? cn[0] : NULL,
              .en = ncn == (is_coll ? 4 : 3) ? cn[ncn - 1] : NULL};

  /* Text columns (a commit, a summary path) are allowed: only the columns
   * a fit uses must be numbers, in the rows it uses. */
  rc_csv_t *csv = NULL;
  RC_TRY(rc_csv_read_mixed_many(a->files, a->nfiles, &csv));
  c.cx = rc_csv_col(csv, c.xn);
  c.cy = rc_csv_col(csv, c.yn);
  c.ca = c.an ? rc_csv_col(csv, c.an) : -1;
  c.ce = c.en ? rc_csv_col(csv, c.en) : -1;
  /* The default error column is optional; one named by --columns is not. */
  const char *missing = c.cx < 0                            ? c.xn
                        : c.cy < 0                          ? c.yn
                        : (c.an && c.ca < 0)                ? c.an
                        : (a->columns_s && c.en && c.ce < 0) ? c.en
                                                            : NULL;
  if (missing) {
    rc_status st = rc_error(RC_EINPUT,
                            "%s: missing column '%s' (fit %s reads %s; "
                            "--columns renames)",
                            a->data, missing, k->name, k->expect);
    rc_csv_free(csv);
    return st;
  }
  if (c.ce < 0 && c.en) ncn--; /* echo only the columns actually read */
  int *sel = malloc((size_t)(csv->nrows > 0 ? csv->nrows : 1) * sizeof *sel), nsel = 0;
  rc_status st = sel ? fit_rows_select(csv, a->where, a->nwhere, sel, &nsel)
                     : rc_error(RC_ENOMEM, "out of memory");
  jam_fit f;
  jam_etable *t = NULL;
  cJSON *root = NULL;
  if (!st && !strcmp(k->name, "contact")) st = jam_etable_read(a->table, &t);
  if (!st && a->group) st = fit_groups(a, csv, &c, t, sel, nsel, &root);
  else if (!st) st = fit_subset(a, csv, &c, t, sel, nsel, &f, &root);
  if (!st) st = add_echo(root, a, cn, ncn);
  if (!st && a->output) st = rc_json_write_file(a->output, root);
  if (!st && !a->output) {
    char *text = cJSON_Print(root);
    if (!text) st = rc_error(RC_ENOMEM, "out of memory");
    else {
      printf("%s\n", text);
      cJSON_free(text);
    }
  }
  cJSON_Delete(root);
  jam_etable_free(t);
  free(sel);
  rc_csv_free(csv);
  return st;
}

int cmd_fit(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const kind_t *kind = NULL;
  for (int i = 0; i < NKINDS; i++)
    if (!strcmp(argv[1], kinds[i].name)) kind = &kinds[i];
  if (!kind) {
    fprintf(stderr,
            "rheocap: fit: unknown kind '%s' (hb|yield|contact|powerlaw|"
            "collapse; see rheocap fit --help)\n",
            argv[1]);
    return 2;
  }
  args_t a = {.kind = kind};
  int help;
  rc_status st = parse_args(argc, argv, &a, &help);
  if (st) return cli_fail(st);
  if (help) {
    kind_usage(stdout, kind);
    return 0;
  }
  st = run_fit(&a);
  return st ? cli_fail(st) : 0;
}
