/* rheocap predict: effective-medium viscosity eta(phi, Ca) (effmed/). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "effmed.h"
#include "effmed_args.h"
#include "rc_clock.h"
#include "rc_output.h"
#include "rc_range.h"
#include "rc_version.h"

static void help(FILE *fp) {
  fprintf(fp,
"usage: rheocap predict --model dilute|krieger|confined [--table FILE]\n"
"                       --ca LIST|a:b:n --phi LIST|a:b:n [options]   -> CSV\n"
"       rheocap predict --check [--rtol R] [--method M]\n"
"       rheocap predict --work-precision [--out FILE]\n"
"\n"
"Integrates the effective-medium viscosity of a capsule suspension from\n"
"eta(phi = 0) = eta0, one integration per Ca giving the whole phi column\n"
"(paper section \"Effective medium models\"):\n"
"  dilute    d eta/d phi = eta eta_in(Ca eta/eta0)                 (eq_effmed_visc_unconf)\n"
"  krieger   d eta/d phi = eta eta_in(Ca eta/eta0)/(1 - phi/phi_m) (eq_effmed2_visc_unconf)\n"
"  confined  d eta/d phi = eta eta_in(Ca eta/eta0, chi(phi)),\n"
"            chi = 2 c r (phi/v_c)^(1/3)                 (eq_effmed_visc, eq_conf_mapping)\n"
"\n"
"options:\n"
"  --model M        dilute | krieger | confined (required for a prediction)\n"
"  --table FILE     single-cell intrinsic viscosity table, see below; default:\n"
"                   data/eta_in/rbc_perpendicular_r9.csv (dilute, krieger;\n"
"                   r = 9, the paper's resolution) or\n"
"                   data/eta_in/rbc_confined_r9.csv (confined; r = 9), the\n"
"                   simulated tables of this repository\n"
"                   (scripts/eta_in_table.py); the r = 6 tables stay for\n"
"                   comparison: --table data/eta_in/rbc_perpendicular_r6.csv,\n"
"                   --table data/eta_in/rbc_confined_r6.csv\n"
"  --ca SPEC        bare capillary numbers: a comma list (0.01,0.1,1) or a:b:n,\n"
"                   n points LOGARITHMICALLY spaced from a to b (a, b > 0)\n"
"  --phi SPEC       volume fractions, nondecreasing: a comma list or a:b:n,\n"
"                   n points LINEARLY spaced from a to b (phi >= 0;\n"
"                   krieger: phi < phi_m).  With the default tables phi is\n"
"                   the EFFECTIVE volume fraction (the paper's: phi_bare\n"
"                   times phi_eff/phi_bare of the immersed boundary,\n"
"                   data/eta_in/ibm_volume_factor.csv)\n");
  cli_effmed_option_help(fp);
  fprintf(fp,
"  --out FILE       write the CSV (or the work-precision table) to FILE,\n"
"                   atomically; default standard output\n"
"  --check          integrate the closed-form suite (eq_lim_visceff1,\n"
"                   eq_lim_visceff2, eq_lim2_visceff1 with n = 0 and n = 1/3,\n"
"                   a kinked 100x-per-decade table) at --rtol with --method\n"
"                   (default: all three methods) and report the maximum\n"
"                   relative errors; exit 1 if any exceeds 10 rtol\n"
"  --work-precision the same suite for rtol = 1e-2 ... 1e-12 and every method:\n"
"                   CSV of rtol, achieved error, RHS evaluations, steps, wall s\n"
"  -h, --help       this text\n"
"\n"
"table formats (CSV; '#' lines are provenance and are echoed in the output):\n"
"  ca,eta_in        for dilute and krieger: eta_in(Ca)\n"
"  ca,chi,eta_in    for confined: eta_in(Ca, chi), chi = 2r/H\n"
"  Rules: finite values, Ca > 0, eta_in > 0, chi >= 0; rows grouped in blocks\n"
"  of equal chi in increasing chi; Ca strictly increasing within a block and\n"
"  at least two points per block.  Blocks may have different Ca grids.\n"
"  Interpolation is linear in (ln Ca, ln eta_in) (power laws are exact) and\n"
"  linear in chi; beyond each end of the table eta_in is held constant (the\n"
"  paper's continuation), and the output header says where that was used.\n"
"\n"
"output CSV: phi,ca,eta_rel,ca_eff[,chi] (eta_rel = eta/eta0, ca_eff =\n"
"  Ca eta/eta0, chi for confined), after '#' lines echoing every input.\n"
"\n"
"exit status: 0 ok, 2 bad input (message names FILE:LINE or the option),\n"
"  1 solver failure (the message gives the phi reached) or failed --check\n");
}

typedef struct {
  const char *model, *table, *ca, *phi, *out;
  effmed_params_t p; /* the model options; .model is set from `model` */
  int check, wp, method_given;
} opts_t;

static rc_status parse_args(int argc, char **argv, opts_t *o, int *want_help) {
  *o = (opts_t){.p = effmed_params_default()};
  *want_help = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      *want_help = 1;
      return RC_OK;
    }
    if (!strcmp(a, "--check")) {
      o->check = 1;
      continue;
    }
    if (!strcmp(a, "--work-precision")) {
      o->wp = 1;
      continue;
    }
    /* Options with a value: "--opt value" or "--opt=value". */
    char name[32];
    const char *v;
    int used;
    RC_TRY(cli_opt_split(argc, argv, &i, "predict", name, sizeof name, &v));
    RC_TRY(cli_effmed_option(name, v, &o->p, &o->method_given, &used));
    if (used) continue;
    if (!strcmp(name, "--model")) o->model = v;
    else if (!strcmp(name, "--table")) o->table = v;
    else if (!strcmp(name, "--ca")) o->ca = v;
    else if (!strcmp(name, "--phi")) o->phi = v;
    else if (!strcmp(name, "--out")) o->out = v;
    else
      return rc_error(RC_EINPUT, "predict: unknown option '%s' (see rheocap "
                      "predict --help)", name);
  }
  return RC_OK;
}

static int run_check(const opts_t *o) {
  effmed_method m0 = EFFMED_BDF, m1 = EFFMED_RK8PD;
  if (o->method_given) m0 = m1 = o->p.method;
  effmed_params_t p = effmed_params_default();
  p.rtol = o->p.rtol;
  rc_status st = effmed_params_check(&p);
  if (st) return cli_fail(st);
  int failed = 0;
  printf("# rheocap predict --check: maximum relative error against the closed "
         "forms, limit 10 rtol = %g\n", 10 * o->p.rtol);
  printf("method,case,rtol,max_rel_err,at_ca,at_phi,rhs_evals,steps,result\n");
  for (int m = (int)m0; m <= (int)m1; m++) {
    effmed_err_report_t pc[EFFMED_SUITE_NCASES], tot;
    st = effmed_suite_run((effmed_method)m, o->p.rtol, pc, &tot);
    if (st) return cli_fail(st);
    for (int c = 0; c < EFFMED_SUITE_NCASES; c++) {
      effmed_suite_case_t sc;
      effmed_suite_case(c, &sc);
      int ok = pc[c].max_rel_err <= 10 * o->p.rtol;
      failed += !ok;
      printf("%s,%s,%g,%.3e,%g,%g,%ld,%ld,%s\n", effmed_method_name(m), sc.name,
             o->p.rtol, pc[c].max_rel_err, pc[c].at_ca, pc[c].at_phi,
             pc[c].stats.rhs_evals, pc[c].stats.steps, ok ? "pass" : "FAIL");
    }
  }
  if (failed) fprintf(stderr, "rheocap predict --check: %d case(s) above 10 rtol\n", failed);
  return failed ? 1 : 0;
}

static int run_wp(const opts_t *o) {
  char *text = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&text, &len);
  if (!fp) return cli_fail(rc_error(RC_ENOMEM, "open_memstream failed"));
  fprintf(fp, "# rheocap %s (commit %s) predict --work-precision\n",
          RHEOCAP_VERSION, RHEOCAP_GIT_COMMIT);
  fprintf(fp, "# suite: phi = 0:0.95 step 0.05, 8 Ca log-spaced in [1e-6, 10];"
              " max_rel_err over all cases; counts and wall_s summed\n");
  fprintf(fp, "method,rtol,max_rel_err,rhs_evals,jac_evals,steps,"
              "err_test_fails,wall_s");
  for (int c = 0; c < EFFMED_SUITE_NCASES; c++) {
    effmed_suite_case_t sc;
    effmed_suite_case(c, &sc);
    fprintf(fp, ",err_%s", sc.name);
  }
  fprintf(fp, "\n");
  rc_status st = RC_OK;
  for (int m = 0; m < 3 && st == RC_OK; m++)
    for (int e = 2; e <= 12 && st == RC_OK; e++) {
      double rtol = pow(10.0, -e);
      effmed_err_report_t pc[EFFMED_SUITE_NCASES], tot, best;
      /* Best of 3 wall times: the machine is shared, the counts are exact. */
      for (int rep = 0; rep < 3 && st == RC_OK; rep++) {
        st = effmed_suite_run((effmed_method)m, rtol, pc, &tot);
        if (rep == 0 || tot.wall_s < best.wall_s) best = tot;
      }
      if (st) break;
      fprintf(fp, "%s,%g,%.3e,%ld,%ld,%ld,%ld,%.6f", effmed_method_name(m), rtol,
              best.max_rel_err, best.stats.rhs_evals, best.stats.jac_evals,
              best.stats.steps, best.stats.err_test_fails, best.wall_s);
      for (int c = 0; c < EFFMED_SUITE_NCASES; c++)
        fprintf(fp, ",%.3e", pc[c].max_rel_err);
      fprintf(fp, "\n");
    }
  fclose(fp);
  if (st == RC_OK) {
    if (o->out) st = rc_file_write_atomic(o->out, text);
    else fputs(text, stdout);
  }
  free(text);
  return st ? cli_fail(st) : 0;
}

/* The '#' header: every input, and where the continuation was used. */
static void header(FILE *fp, const opts_t *o, const effmed_params_t *p,
                   const effmed_table_info_t *ti, int nca, int ncont[4],
                   double chi_end, const effmed_stats_t *sst, double wall) {
  fprintf(fp, "# rheocap %s (commit %s) predict\n", RHEOCAP_VERSION,
          RHEOCAP_GIT_COMMIT);
  cli_effmed_header(fp, p, ti);
  fprintf(fp, "# ca: %s\n# phi: %s\n", o->ca, o->phi);
  fprintf(fp, "# continuation used: Ca_eff below the table (Ca < %g) for %d of "
          "%d Ca values, above it (Ca_eff > %g) for %d",
          ti->ca_min, ncont[0], nca, ti->ca_max, ncont[1]);
  if (p->model == EFFMED_CONFINED) {
    double q0 = ti->chi_min / (2 * p->c), q1 = ti->chi_max / (2 * p->c);
    if (ti->chi_min > 0)
      fprintf(fp, "; chi below %g for phi < %.6g", ti->chi_min,
              p->v_c * q0 * q0 * q0);
    if (chi_end > ti->chi_max)
      fprintf(fp, "; chi above %g for phi > %.6g", ti->chi_max,
              p->v_c * q1 * q1 * q1);
  }
  fprintf(fp, "\n# stats: %ld integrations, %ld rhs evaluations, %ld steps, "
          "%.4f wall s\n", sst->solves, sst->rhs_evals, sst->steps, wall);
}

static int run_predict(const opts_t *o) {
  if (!o->model)
    return cli_fail(rc_error(RC_EINPUT, "predict: --model is required "
                             "(dilute, krieger or confined; see --help)"));
  effmed_params_t p = o->p;
  rc_status st = effmed_model_parse(o->model, &p.model);
  if (st) return cli_fail(st);
  /* the tables the direct simulator produced (data/eta_in, with
   * provenance) are the default */
  char deftable[1024];
  const char *table = o->table;
  if (!table) {
    st = cli_effmed_default_table(p.model, "predict", deftable, sizeof deftable);
    if (st) return cli_fail(st);
    table = deftable;
  }
  if (!o->ca || !o->phi)
    return cli_fail(rc_error(RC_EINPUT, "predict: --%s is required (a comma "
                             "list or a:b:n)", o->ca ? "phi" : "ca"));
  st = effmed_params_check(&p);
  if (st) return cli_fail(st);
  double *ca = NULL, *phi = NULL, *eta = NULL, *cae = NULL;
  int nca = 0, nphi = 0;
  effmed_table_t *t = NULL;
  effmed_solver_t *s = NULL;
  char *text = NULL, *body = NULL;
  size_t tlen = 0, blen = 0;
  FILE *fb = NULL, *fp = NULL;
  st = rc_range_parse(o->ca, RC_RANGE_LOG, "--ca", &ca, &nca);
  for (int i = 0; st == RC_OK && i < nca; i++)
    if (!(ca[i] > 0)) st = rc_error(RC_EINPUT, "--ca: %g; allowed: Ca > 0", ca[i]);
  if (!st) st = rc_range_parse(o->phi, RC_RANGE_LIN, "--phi", &phi, &nphi);
  if (!st) st = effmed_table_read(table, &t);
  if (!st) st = effmed_solver_create(&p, t, &s);
  if (!st) {
    eta = malloc((size_t)nphi * sizeof *eta);
    cae = malloc((size_t)nphi * sizeof *cae);
    fb = open_memstream(&body, &blen);
    if (!eta || !cae || !fb) st = rc_error(RC_ENOMEM, "out of memory");
  }
  int ncont[4] = {0};
  double chi_end = 0, wall = 0;
  if (!st && p.model == EFFMED_CONFINED) st = effmed_chi(&p, phi[nphi - 1], &chi_end);
  if (!st)
    fprintf(fb, "phi,ca,eta_rel,ca_eff%s\n", p.model == EFFMED_CONFINED ? ",chi" : "");
  for (int i = 0; st == RC_OK && i < nca; i++) {
    double t0 = rc_wtime();
    st = effmed_solve(s, ca[i], nphi, phi, eta, cae);
    wall += rc_wtime() - t0;
    effmed_stats_t ss;
    effmed_solver_stats(s, &ss);
    ncont[0] += !!(ss.continuation & EFFMED_CONT_CA_LOW);
    ncont[1] += !!(ss.continuation & EFFMED_CONT_CA_HIGH);
    for (int j = 0; st == RC_OK && j < nphi; j++) {
      fprintf(fb, "%.12g,%.12g,%.15g,%.15g", phi[j], ca[i], eta[j], cae[j]);
      if (p.model == EFFMED_CONFINED) {
        double chi;
        effmed_chi(&p, phi[j], &chi);
        fprintf(fb, ",%.15g", chi);
      }
      fputc('\n', fb);
    }
  }
  if (fb) fclose(fb);
  if (!st) {
    effmed_table_info_t ti;
    effmed_stats_t sst;
    effmed_table_info(t, &ti);
    effmed_solver_stats(s, &sst);
    fp = open_memstream(&text, &tlen);
    if (!fp) {
      st = rc_error(RC_ENOMEM, "out of memory");
    } else {
      header(fp, o, &p, &ti, nca, ncont, chi_end, &sst, wall);
      fputs(body, fp);
      fclose(fp);
      if (o->out) st = rc_file_write_atomic(o->out, text);
      else fputs(text, stdout);
    }
  }
  free(text);
  free(body);
  free(eta);
  free(cae);
  free(ca);
  free(phi);
  effmed_solver_free(s);
  effmed_table_free(t);
  return st ? cli_fail(st) : 0;
}

int cmd_predict(int argc, char **argv) {
  opts_t o;
  int want_help;
  rc_status st = parse_args(argc, argv, &o, &want_help);
  if (st) return cli_fail(st);
  if (want_help) {
    help(stdout);
    return 0;
  }
  if (o.check) return run_check(&o);
  if (o.wp) return run_wp(&o);
  if (argc < 2) {
    help(stderr);
    return 2;
  }
  return run_predict(&o);
}
