/* rheocap run SCENE.ini [-o DIR] [--set section.key=value]... [-q] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "run.h"

static void help(FILE *fp) {
  fprintf(fp,
          "usage: rheocap run SCENE.ini [-o DIR] [--set section.key=value]... [-q]\n"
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
          "                    as an uninterrupted run.\n\n"
          "Sections that are absent are parts the scene does not need: no [walls]\n"
          "means z is periodic, no [fluid] means no lattice at all.\n"
          "Lattice units throughout unless a key says otherwise.\n");
}

int cmd_run(int argc, char **argv) {
  const char *scene_path = NULL, *outdir = NULL, *restart = NULL;
  int quiet = 0, list_keys = 0;
  const char **sets = calloc((size_t)argc + 1, sizeof *sets);
  int nsets = 0;
  if (!sets) return 1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      help(stdout);
      free(sets);
      return 0;
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
      quiet = 1;
    } else if (!strcmp(a, "--keys")) {
      list_keys = 1;
    } else if (!strcmp(a, "-o") || !strcmp(a, "--set") || !strcmp(a, "--restart")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "rheocap run: %s needs a value\n", a);
        free(sets);
        return 2;
      }
      if (!strcmp(a, "-o"))
        outdir = argv[++i];
      else if (!strcmp(a, "--restart"))
        restart = argv[++i];
      else
        sets[nsets++] = argv[++i];
    } else if (!strncmp(a, "--set=", 6)) {
      sets[nsets++] = a + 6;
    } else if (a[0] == '-') {
      fprintf(stderr, "rheocap run: unknown option '%s' (see rheocap run --help)\n", a);
      free(sets);
      return 2;
    } else if (!scene_path) {
      scene_path = a;
    } else {
      fprintf(stderr, "rheocap run: one scene file only ('%s' is extra)\n", a);
      free(sets);
      return 2;
    }
  }
  rc_scene_t *scene = NULL;
  rc_status st = rc_scene_create(&scene);
  if (st == RC_OK) st = run_register_specs(scene);
  if (st == RC_OK && list_keys) {
    rc_scene_print_keys(scene, stdout);
    rc_scene_free(scene);
    free(sets);
    return 0;
  }
  if (st == RC_OK && !scene_path) {
    free(sets);
    rc_scene_free(scene);
    fprintf(stderr, "rheocap run: no scene file given\n");
    help(stderr);
    return 2;
  }
  if (st == RC_OK) st = rc_scene_read_file(scene, scene_path);
  for (int i = 0; st == RC_OK && i < nsets; i++) st = rc_scene_set(scene, sets[i]);
  if (st == RC_OK) st = rc_scene_resolve(scene);
  free(sets);
  if (st != RC_OK) {
    rc_scene_free(scene);
    return cli_fail(st);
  }
  /* the command line, echoed into the outputs */
  char cmdline[4096] = "rheocap";
  size_t len = strlen(cmdline);
  for (int i = 0; i < argc && len + 2 < sizeof cmdline; i++)
    len += (size_t)snprintf(cmdline + len, sizeof cmdline - len, " %s", argv[i]);
  run_opts_t opts = {.outdir = outdir, .quiet = quiet, .command_line = cmdline,
                     .restart = restart};
  if (rc_scene_has_section(scene, "squeeze"))
    st = run_squeeze(scene, &opts);
  else
    st = run_fluid(scene, &opts);
  rc_scene_free(scene);
  return st == RC_OK ? 0 : cli_fail(st);
}
