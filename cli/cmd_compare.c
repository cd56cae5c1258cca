/* rheocap compare DATA.csv: the effective-medium models against simulated
 * suspensions (the design card's third use).  Reads the points, integrates
 * each model at every point's phi_eff and Ca (effmed_compare.c) and writes
 * the per-point CSV and a JSON summary per model and phi range
 * (compare_out.c).  Nothing is written unless every point was compared. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "compare.h"
#include "effmed_args.h"
#include "rc_csv.h"

static void help(FILE *fp) {
  fprintf(fp,
"usage: rheocap compare DATA.csv [--model dilute|krieger|confined|all]\n"
"                       [--table FILE]... [--table-err PCT] [--ranges E1,E2,...]\n"
"                       [--columns PHI,CA,ETA[,ERR]] [--csv FILE] [-o FILE.json]\n"
"\n"
"For every simulated point of DATA.csv, the effective-medium viscosity at the\n"
"same phi_eff and Ca (paper section sec_effmed; the models of rheocap\n"
"predict), and the deviation of the model from the simulation:\n"
"  dev_pct   = 100 (eta_model - eta_sim)/eta_sim                    (percent)\n"
"  dev_sigma = (eta_model - eta_sim)/sigma,\n"
"  sigma     = sqrt(eta_sim_err^2 + (table_err eta_model ln eta_model)^2)\n"
"              (units of the error; table_err: relative error of eta_in,\n"
"              propagated exactly for a constant eta_in)\n"
"Then, per model and per phi_eff range, the mean and largest |dev_pct|, the\n"
"signed mean (the model's bias), the rms of dev_sigma and the fraction of\n"
"points within 2 sigma; a model 'holds' in a range where at least 80 %% of\n"
"its points lie within 2 sigma.\n"
"\n"
"DATA.csv: the campaign format of docs/dense.md (data/dense/rheology.csv):\n"
"  '#' lines, a header of column names, one row per simulated point; text\n"
"  columns (commit, summary, motion_cell0) are allowed, the columns read\n"
"  must hold finite numbers.  Read by default:\n"
"    phi_eff          effective volume fraction (the tables' phi)\n"
"    ca               bare capillary number eta0 rate r/kappa_S (eq_Ca) at\n"
"                     the rate eta refers to: the bulk rate with glued walls\n"
"    eta_rel_bulk, eta_rel_bulk_err   where the column cells_glued is > 0,\n"
"    eta_rel, eta_rel_err             elsewhere (and without cells_glued):\n"
"                     eta/eta0 and its one-sigma error, dimensionless\n"
"\n"
"options:\n"
"  --model M        dilute (eq_effmed_visc_unconf) | krieger\n"
"                   (eq_effmed2_visc_unconf) | confined (eq_effmed_visc,\n"
"                   eq_conf_mapping) | all (default: the three)\n"
"  --table FILE     single-cell table (formats: rheocap predict --help); a\n"
"                   ca,eta_in table serves dilute and krieger, a ca,chi,eta_in\n"
"                   table confined; give at most one of each.  Default:\n"
"                   data/eta_in/rbc_perpendicular_r9.csv and\n"
"                   data/eta_in/rbc_confined_r9.csv (r = 9, the paper's\n"
"                   resolution), per effective phi\n"
"  --table-err PCT  relative error of the table's eta_in in percent (default\n"
"                   0; e.g. 18, an r = 6 table's resolution error against\n"
"                   r = 9); the model's error it makes is added to the\n"
"                   simulated error in quadrature\n"
"  --ranges LIST    phi_eff edges of the summary ranges (default 0.2,0.66:\n"
"                   [0, 0.2) dilute, [0.2, 0.66), [0.66, 1) jammed); the\n"
"                   summary also covers all points\n"
"  --columns P,C,E[,ERR]  column names of phi_eff, Ca and eta_rel (and its\n"
"                   error, default E_err) instead of the defaults above\n"
"  --csv FILE       write the per-point CSV to FILE (atomically), not stdout\n"
"  -o, --output FILE  write the JSON summary to FILE (atomically)\n");
  cli_effmed_option_help(fp);
  fprintf(fp,
"  -h, --help       this text\n"
"\n"
"output CSV (stdout): '#' lines echoing the inputs, models and tables, then\n"
"  line,model,phi_eff,ca,eta_sim,eta_sim_err,eta_model,ca_eff_model,chi,\n"
"  dev_pct,dev_sigma,within_2sigma   (one row per point and model; line: of\n"
"  DATA.csv; ca_eff_model = Ca eta_model, eq_Caeff; chi: eq_conf_mapping,\n"
"  nan for dilute and krieger), then '# summary' lines per model and range.\n"
"\n"
"exit status: 0 ok, 2 bad input (a missing column, a value that is not a\n"
"  finite number or out of range, named by FILE:LINE; an unknown option),\n"
"  1 a solver failure; nothing is written unless every point was compared\n");
}

static rc_status parse_ranges(const char *s, cmp_opts_t *o) {
  char buf[512];
  if (snprintf(buf, sizeof buf, "%s", s) >= (int)sizeof buf)
    return rc_error(RC_EINPUT, "--ranges: '%s' too long", s);
  o->nedges = 0;
  o->edges[o->nedges++] = 0;
  char *save = NULL;
  for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    double e;
    if (o->nedges >= CMP_MAX_EDGES - 1)
      return rc_error(RC_EINPUT, "--ranges: at most %d edges", CMP_MAX_EDGES - 2);
    RC_TRY(cli_parse_double("--ranges", t, &e));
    if (!(e > o->edges[o->nedges - 1] && e < 1))
      return rc_error(RC_EINPUT, "--ranges '%s': edges must increase strictly inside (0, 1)",
                      s);
    o->edges[o->nedges++] = e;
  }
  o->edges[o->nedges++] = 1;
  return RC_OK;
}

static rc_status parse_args(int argc, char **argv, cmp_opts_t *o) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (a[0] != '-') {
      if (o->data)
        return rc_error(RC_EINPUT, "compare: one data file expected, got '%s' and '%s'",
                        o->data, a);
      o->data = a;
      continue;
    }
    if (!strcmp(a, "-o")) {
      if (i + 1 >= argc) return rc_error(RC_EINPUT, "-o needs a value (FILE.json)");
      o->json = argv[++i];
      continue;
    }
    char name[32];
    const char *v;
    int used;
    RC_TRY(cli_opt_split(argc, argv, &i, "compare", name, sizeof name, &v));
    RC_TRY(cli_effmed_option(name, v, &o->p, NULL, &used));
    if (used) continue;
    if (!strcmp(name, "--model")) {
      o->model = v;
    } else if (!strcmp(name, "--table")) {
      if (o->ntables == 2)
        return rc_error(RC_EINPUT, "--table: at most two (one ca,eta_in and one "
                        "ca,chi,eta_in)");
      o->tables[o->ntables++] = v;
    } else if (!strcmp(name, "--table-err")) {
      RC_TRY(cli_parse_double(name, v, &o->table_err_pct));
      if (!(o->table_err_pct >= 0))
        return rc_error(RC_EINPUT, "--table-err %s; allowed: a percentage >= 0", v);
    } else if (!strcmp(name, "--ranges")) {
      RC_TRY(parse_ranges(v, o));
    } else if (!strcmp(name, "--columns")) {
      o->columns = v;
    } else if (!strcmp(name, "--csv")) {
      o->csv = v;
    } else if (!strcmp(name, "--output")) {
      o->json = v;
    } else {
      return rc_error(RC_EINPUT, "compare: unknown option '%s' (see rheocap compare --help)",
                      name);
    }
  }
  if (!o->data)
    return rc_error(RC_EINPUT, "compare: no data file (rheocap compare DATA.csv, see --help)");
  return RC_OK;
}

int cmd_compare(int argc, char **argv) {
  cmp_opts_t o = {.p = effmed_params_default(), .model = "all", .nedges = 4,
                  .edges = {0, 0.2, 0.66, 1}};
  /* --help anywhere wins over everything else, as in the other commands */
  for (int i = 1; i < argc; i++)
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      help(stdout);
      return 0;
    }
  rc_status st = parse_args(argc, argv, &o);
  if (st) return cli_fail(st);
  cmp_points_t pts = {0};
  cmp_model_t models[3];
  memset(models, 0, sizeof models);
  int nmodels = 0;
  st = cmp_points_read(&o, &pts);
  if (!st) st = cmp_models_setup(&o, models, &nmodels);
  for (int m = 0; !st && m < nmodels; m++)
    st = cmp_model_run(&o, &pts, &models[m]);
  if (!st) st = cmp_write(&o, &pts, models, nmodels);
  cmp_models_free(models, nmodels);
  cmp_points_free(&pts);
  return st ? cli_fail(st) : 0;
}
