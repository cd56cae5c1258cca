/* Shared by cmd_predict.c and cmd_compare.c (see effmed_args.h). */
#include "effmed_args.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

rc_status cli_opt_split(int argc, char **argv, int *i, const char *cmd, char *name,
                        size_t nname, const char **value) {
  const char *a = argv[*i];
  const char *eq = strchr(a, '=');
  size_t len = eq ? (size_t)(eq - a) : strlen(a);
  if (strncmp(a, "--", 2) || len >= nname)
    return rc_error(RC_EINPUT, "%s: unexpected argument '%s' (see rheocap %s --help)", cmd, a,
                    cmd);
  memcpy(name, a, len);
  name[len] = '\0';
  if (eq) {
    *value = eq + 1;
    return RC_OK;
  }
  if (*i + 1 >= argc)
    return rc_error(RC_EINPUT, "%s needs a value (see rheocap %s --help)", name, cmd);
  *value = argv[++*i];
  return RC_OK;
}

rc_status cli_parse_double(const char *opt, const char *v, double *out) {
  char *end;
  *out = v ? strtod(v, &end) : NAN;
  if (!v || !*v || *end || !isfinite(*out))
    return rc_error(RC_EINPUT, "%s '%s': expected a finite number", opt, v ? v : "");
  return RC_OK;
}

rc_status cli_effmed_option(const char *name, const char *v, effmed_params_t *p,
                            int *method_given, int *used) {
  *used = 1;
  if (!strcmp(name, "--method")) {
    if (method_given) *method_given = 1;
    return effmed_method_parse(v, &p->method);
  }
  if (!strcmp(name, "--rtol")) return cli_parse_double(name, v, &p->rtol);
  if (!strcmp(name, "--phim")) return cli_parse_double(name, v, &p->phi_m);
  if (!strcmp(name, "--c")) return cli_parse_double(name, v, &p->c);
  if (!strcmp(name, "--vc")) return cli_parse_double(name, v, &p->v_c);
  if (!strcmp(name, "--max-steps")) {
    double x;
    RC_TRY(cli_parse_double(name, v, &x));
    if (x != floor(x) || x < 10 || x > 1e9)
      return rc_error(RC_EINPUT, "--max-steps '%s': allowed: an integer in 10..1e9", v);
    p->max_steps = (long)x;
    return RC_OK;
  }
  *used = 0;
  return RC_OK;
}

void cli_effmed_option_help(FILE *fp) {
  fprintf(fp,
"  --rtol R         relative error wanted in eta (default 1e-6; 1e-14..0.1)\n"
"  --method M       bdf (default: CVODE BDF, Newton, dense) | adams (CVODE\n"
"                   Adams-Moulton) | rk8pd (GSL explicit Runge-Kutta 8(9))\n"
"  --phim X         krieger: packing fraction where eta diverges (default 1)\n"
"  --c X            confined: prefactor of eq_conf_mapping (default 1.15)\n"
"  --vc X           confined: cell volume v_c in units of r^3 (default 1.6)\n"
"  --max-steps N    steps allowed between two output points (default 200000)\n");
}

rc_status cli_effmed_default_table(effmed_model m, const char *cmd, char *buf, size_t n) {
  /* the paper's resolution, r = 9; the r = 6 tables stay for comparison */
  snprintf(buf, n, "%s/eta_in/rbc_%s.csv", RHEOCAP_DATA_DIR,
           m == EFFMED_CONFINED ? "confined_r9" : "perpendicular_r9");
  FILE *fp = fopen(buf, "r");
  if (!fp)
    return rc_error(RC_EINPUT, "%s: no --table FILE given and the default table %s is not "
                    "there (formats: see rheocap predict --help)", cmd, buf);
  fclose(fp);
  return RC_OK;
}

void cli_effmed_header(FILE *fp, const effmed_params_t *p, const effmed_table_info_t *ti) {
  switch (p->model) {
    case EFFMED_DILUTE:
      fprintf(fp, "# model: dilute (eq_effmed_visc_unconf)\n");
      break;
    case EFFMED_KRIEGER:
      fprintf(fp, "# model: krieger (eq_effmed2_visc_unconf), phi_m = %.10g\n", p->phi_m);
      break;
    case EFFMED_CONFINED:
      fprintf(fp, "# model: confined (eq_effmed_visc), chi = 2 c r (phi/v_c)^(1/3)"
              " (eq_conf_mapping), c = %.10g, v_c = %.10g r^3\n", p->c, p->v_c);
      break;
  }
  fprintf(fp, "# table: %s (%s; %d points", ti->path,
          ti->has_chi ? "ca,chi,eta_in" : "ca,eta_in", ti->npoints);
  if (ti->has_chi)
    fprintf(fp, " in %d chi blocks, chi in [%g, %g]", ti->nblocks, ti->chi_min, ti->chi_max);
  fprintf(fp, "; Ca in [%g, %g]%s)\n", ti->ca_min, ti->ca_max,
          ti->nblocks > 1 ? " in every block" : "");
  for (int i = 0; i < ti->ncomments; i++)
    fprintf(fp, "# table provenance: %s\n", ti->comments[i]);
  fprintf(fp, "# interpolation: linear in (ln Ca, ln eta_in)%s; constant "
          "continuation beyond each end of the table\n", ti->has_chi ? ", linear in chi" : "");
  fprintf(fp, "# solver: %s, rtol = %g (relative error of eta), max_steps = %ld\n",
          p->method == EFFMED_BDF     ? "bdf (CVODE BDF, Newton, dense)"
          : p->method == EFFMED_ADAMS ? "adams (CVODE Adams-Moulton, Newton, dense)"
                                      : "rk8pd (GSL odeiv2 explicit Runge-Kutta 8(9))",
          p->rtol, p->max_steps);
}
