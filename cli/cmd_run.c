/* rheocap run SCENE.ini [-o DIR] [--set section.key=value]... [-q]
 *             [--restart CKPT] [--overwrite] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "out_guard.h"
#include "rc_output.h"
#include "rc_par.h"
#include "run.h"
#include "scene_args.h"
#include "signals.h"

static void help(FILE *fp) {
  fprintf(fp,
          "usage: rheocap run SCENE.ini [-o DIR] [--set section.key=value]... [-q]\n"
          "                   [--restart CKPT.h5] [--overwrite]\n"
          "       rheocap run --keys        list every scene key with its default\n\n"
          "Runs the scene and writes DIR/summary.json (averages, derived\n"
          "quantities, the resolved scene) and DIR/run.h5 (resolved scene,\n"
          "provenance, time series, snapshots; XDMF sidecar for ParaView).\n\n"
          "  -o DIR            output directory (default: [output] dir, else out)\n"
          "  --set SEC.KEY=V   override one scene key (repeatable)\n"
          "  -q                no progress line on stderr\n"
          "  --restart FILE    continue from a checkpoint (DIR/checkpoint.h5) written\n"
          "                    by a run of the same box, fluid and walls; [run] may\n"
          "                    ask for more steps.  The result is bitwise the same\n"
          "                    as an uninterrupted run.  The file is refused (exit 2)\n"
          "                    when damaged, truncated, or of another scene or format.\n"
          "  --overwrite       replace the results of an earlier run in DIR; without\n"
          "                    it a DIR holding summary.json, run.h5 or an unfinished\n"
          "                    run's checkpoint.h5 is refused (exit 2), except when\n"
          "                    restarting from DIR/checkpoint.h5 itself.\n\n"
          "SIGINT, SIGTERM or SIGUSR1 (Ctrl-C, kill) stops the run at the next sample\n"
          "with a checkpoint in DIR/checkpoint.h5 and says how to continue (exit 4);\n"
          "a second signal stops at once.  Under mpirun send SIGUSR1 to mpirun\n"
          "(kill -USR1 PID): OpenMPI forwards it to every rank, while SIGINT and\n"
          "SIGTERM it follows with a kill before the ranks reach a sample.\n"
          "exit status: 0 ok, 2 bad input, 3 numerical instability, 4 stopped by a\n"
          "signal (checkpoint written), 1 anything else (e.g. output not writable).\n\n"
          "Sections that are absent are parts the scene does not need: no [walls]\n"
          "means z is periodic, no [fluid] means no lattice at all.\n"
          "Lattice units throughout unless a key says otherwise.\n");
}

/* Appends ARG to buf, single-quoted unless it is plain. */
static size_t add_arg(char *buf, size_t n, size_t len, const char *arg) {
  const int plain = arg[0] && strspn(arg, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_./=:,+-@%") == strlen(arg);
  if (len + 1 >= n) return len;
  if (plain) return len + (size_t)snprintf(buf + len, n - len, " %s", arg);
  len += (size_t)snprintf(buf + len, n - len, " '");
  for (const char *c = arg; *c && len + 5 < n; c++)
    len += (size_t)snprintf(buf + len, n - len, *c == '\'' ? "'\\''" : "%c", *c);
  return len < n ? len + (size_t)snprintf(buf + len, n - len, "'") : len;
}

/* The command that continues a stopped run: the same arguments, with
 * --restart CKPT in place of any earlier one and no --overwrite. */
static void restart_command(const scene_args_t *a, const char *ckpt, char *buf, size_t n) {
  /* a run cut over ranks continues on ranks (any count: the checkpoint
   * does not depend on it) */
  size_t len = rc_par_size() > 1 ? (size_t)snprintf(buf, n, "mpirun -np %d rheocap", rc_par_size())
                                 : (size_t)snprintf(buf, n, "rheocap");
  for (int i = 0; i < a->argc; i++) {
    if (!strcmp(a->argv[i], "--restart")) {
      i++;
      continue;
    }
    if (!strcmp(a->argv[i], "--overwrite")) continue;
    len = add_arg(buf, n, len, a->argv[i]);
  }
  len = add_arg(buf, n, len, "--restart");
  add_arg(buf, n, len, ckpt);
}

int cmd_run(int argc, char **argv) {
  scene_args_t a;
  int rc = scene_args_parse(argc, argv, 1, help, &a);
  rc_scene_t *scene = NULL;
  rc_status st = rc < 0 ? scene_args_load(&a, help, &scene) : RC_OK;
  if (rc >= 0 || st != RC_OK || !scene) {
    scene_args_free(&a);
    return rc >= 0 ? rc : (st != RC_OK ? cli_fail(st) : 0);
  }
  const char *dir = NULL;
  st = out_guard_dir(scene, a.outdir, &dir);
  if (st == RC_OK) st = out_guard_check(dir, a.restart, a.overwrite, "run");
  run_opts_t opts = {.outdir = a.outdir, .quiet = a.quiet, .command_line = a.command_line,
                     .restart = a.restart};
  if (st == RC_OK && rc_scene_has_section(scene, "squeeze")) {
    st = run_squeeze(scene, &opts);
  } else if (st == RC_OK) {
    /* the lattice run is long: a signal asks it to stop with a checkpoint */
    opts.stop = signals_install();
    st = run_fluid(scene, &opts);
    signals_restore();
  }
  char ckpt[4200], cmd[8192];
  if (st == RC_ESTOPPED && rc_path_join(ckpt, sizeof ckpt, dir, "checkpoint.h5") == RC_OK) {
    restart_command(&a, ckpt, cmd, sizeof cmd);
    rc_error(RC_ESTOPPED, "%s; continue with: %s", rc_last_error(), cmd);
  }
  rc_scene_free(scene);
  scene_args_free(&a);
  return st == RC_OK ? 0 : cli_fail(st);
}
