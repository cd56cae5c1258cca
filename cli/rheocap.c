/* rheocap: one executable, one sub-command per task. */
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "commands.h"
#include "rc_h5.h"
#include "rc_par.h"
#include "rc_provenance.h"
#include "rc_status.h"
#include "rc_version.h"

typedef struct {
  const char *name;
  int (*fn)(int, char **);
  const char *summary;
} command_t;

static const command_t commands[] = {
    {"run", cmd_run, "run a scene (lattice Boltzmann shear flow, capsules, squeeze)"},
    {"mesh", cmd_mesh, "build a capsule mesh and print its geometry as JSON"},
    {"predict", cmd_predict, "effective-medium viscosity eta(phi, Ca) with CVODE"},
    {"compare", cmd_compare, "effective-medium models against simulated eta_rel, per point and phi range"},
    {"fit", cmd_fit, "fit Herschel-Bulkley, yield stress, contact, power law, collapse"},
    {"pack", cmd_pack, "pack cells densely without fluid (packing.h5 for placement = file)"},
    {"bench", cmd_bench, "benchmarks: lbm | membrane | coupled | dense | effmed | mpi"},
};
enum { NCOMMANDS = sizeof commands / sizeof commands[0] };

int cli_fail(rc_status s) {
  fprintf(stderr, "rheocap: %s\n", rc_last_error()[0] ? rc_last_error()
                                                      : rc_status_name(s));
  return rc_status_exit_code(s);
}

static void usage(FILE *fp) {
  fprintf(fp,
          "rheocap %s (%s): rheology of dense suspensions of elastic capsules\n\n"
          "usage: rheocap COMMAND [options]     (rheocap help COMMAND for details)\n\n"
          "commands:\n",
          RHEOCAP_VERSION, RHEOCAP_GIT_COMMIT);
  for (int i = 0; i < NCOMMANDS; i++)
    fprintf(fp, "  %-8s %s\n", commands[i].name, commands[i].summary);
  fprintf(fp,
          "  help     this text, or `help COMMAND`\n\n"
          "exit status: 0 ok, 2 bad input, 3 numerical instability stopped "
          "the run, 4 a signal stopped the run\n"
          "(a checkpoint was written), 1 anything else (e.g. output not writable)\n");
}

static int run_command(int argc, char **argv);

int main(int argc, char **argv) {
  /* `bench mpi` starts mpirun itself and must not be an MPI process */
  const int mpi = !(argc >= 3 && !strcmp(argv[1], "bench") && !strcmp(argv[2], "mpi") &&
                    !(argc >= 4 && !strcmp(argv[3], "--worker")));
  if (mpi) {
    rc_status st = rc_par_init(&argc, &argv);
    if (st != RC_OK) {
      int rc = cli_fail(st);
      rc_par_finalize();
      return rc;
    }
  }
  int rc = run_command(argc, argv);
  if (mpi) rc_par_finalize();
  return rc;
}

static int run_command(int argc, char **argv) {
  /* GSL's default handler aborts; library code reports through statuses. */
  gsl_set_error_handler_off();
  rc_h5_init();
  /* on several ranks every rank would do the whole job and write the same
   * files: only what is decomposed runs there */
  if (rc_par_size() > 1 && argc >= 2 && strcmp(argv[1], "run") &&
      !(argc >= 4 && !strcmp(argv[1], "bench") && !strcmp(argv[3], "--worker"))) {
    fprintf(stderr, "rheocap: '%s' does not run on more than one MPI rank (%d started); only "
            "`rheocap run` is decomposed: run it without mpirun\n",
            argv[1], rc_par_size());
    return 2;
  }
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--version") || !strcmp(cmd, "version")) {
    /* The exact build identity, one "key: value" a line; --json: as JSON. */
    if (argc >= 3 && !strcmp(argv[2], "--json")) {
      cJSON *b = rc_build_json();
      char *text = b ? cJSON_Print(b) : NULL;
      cJSON_Delete(b);
      if (!text) return 1;
      printf("%s\n", text);
      cJSON_free(text);
    } else {
      rc_build_print(stdout);
    }
    return 0;
  }
  if (!strcmp(cmd, "help") || !strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
    if (argc >= 3) {
      for (int i = 0; i < NCOMMANDS; i++)
        if (!strcmp(argv[2], commands[i].name)) {
          char *av[] = {argv[2], "--help", NULL};
          return commands[i].fn(2, av);
        }
      fprintf(stderr, "rheocap: unknown command '%s'\n", argv[2]);
      return 2;
    }
    usage(stdout);
    return 0;
  }
  for (int i = 0; i < NCOMMANDS; i++)
    if (!strcmp(cmd, commands[i].name)) return commands[i].fn(argc - 1, argv + 1);
  fprintf(stderr, "rheocap: unknown command '%s'\n\n", cmd);
  usage(stderr);
  return 2;
}
