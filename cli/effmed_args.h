/* What `rheocap predict` and `rheocap compare` share: the option syntax,
 * the model options, the default single-cell tables and the '#' lines that
 * say which model and table made a number. */
#ifndef CLI_EFFMED_ARGS_H
#define CLI_EFFMED_ARGS_H

#include <stddef.h>
#include <stdio.h>

#include "effmed.h"
#include "rc_status.h"

/* argv[*i] is "--name=value" or "--name" followed by its value (then *i
 * advances).  `cmd` names the command in messages. */
rc_status cli_opt_split(int argc, char **argv, int *i, const char *cmd, char *name,
                        size_t nname, const char **value);

rc_status cli_parse_double(const char *opt, const char *v, double *out);

/* One model option into p: --rtol, --method, --phim, --c, --vc,
 * --max-steps.  *used = 0 (and RC_OK) when `name` is none of them;
 * method_given (may be NULL) is set by --method. */
rc_status cli_effmed_option(const char *name, const char *v, effmed_params_t *p,
                            int *method_given, int *used);

/* The help lines of those options, as predict and compare print them. */
void cli_effmed_option_help(FILE *fp);

/* The table a model uses without --table: the simulated single-cell tables
 * of this repository at r = 9, data/eta_in/rbc_perpendicular_r9.csv
 * (dilute, krieger) or rbc_confined_r9.csv (confined).  RC_EINPUT if
 * absent. */
rc_status cli_effmed_default_table(effmed_model m, const char *cmd, char *buf, size_t n);

/* '# model: ...', '# table: ...', the table's provenance, the
 * interpolation and the solver. */
void cli_effmed_header(FILE *fp, const effmed_params_t *p, const effmed_table_info_t *ti);

#endif
