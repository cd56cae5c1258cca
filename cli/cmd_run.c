/* rheocap run SCENE.ini [-o DIR] [--set section.key=value]... [-q] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "run.h"
#include "scene_args.h"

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
  scene_args_t a;
  int rc = scene_args_parse(argc, argv, 1, help, &a);
  rc_scene_t *scene = NULL;
  rc_status st = rc < 0 ? scene_args_load(&a, help, &scene) : RC_OK;
  if (rc >= 0 || st != RC_OK || !scene) {
    scene_args_free(&a);
    return rc >= 0 ? rc : (st != RC_OK ? cli_fail(st) : 0);
  }
  run_opts_t opts = {.outdir = a.outdir, .quiet = a.quiet, .command_line = a.command_line,
                     .restart = a.restart};
  if (rc_scene_has_section(scene, "squeeze"))
    st = run_squeeze(scene, &opts);
  else
    st = run_fluid(scene, &opts);
  rc_scene_free(scene);
  scene_args_free(&a);
  return st == RC_OK ? 0 : cli_fail(st);
}
