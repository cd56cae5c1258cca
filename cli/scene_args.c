#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_progress.h"
#include "run.h"
#include "scene_args.h"

int scene_args_parse(int argc, char **argv, int allow_restart, void (*help)(FILE *),
                     scene_args_t *a) {
  memset(a, 0, sizeof *a);
  a->argc = argc;
  a->argv = argv;
  const char *cmd = argv[0];
  a->sets = calloc((size_t)argc + 1, sizeof *a->sets);
  if (!a->sets) return 1;
  for (int i = 1; i < argc; i++) {
    const char *s = argv[i];
    if (!strcmp(s, "-h") || !strcmp(s, "--help")) {
      help(stdout);
      return 0;
    } else if (!strcmp(s, "-q") || !strcmp(s, "--quiet")) {
      a->quiet = 1;
    } else if (!strcmp(s, "--keys")) {
      a->list_keys = 1;
    } else if (!strcmp(s, "--overwrite")) {
      a->overwrite = 1;
    } else if (!strcmp(s, "-o") || !strcmp(s, "--set") ||
               (allow_restart && !strcmp(s, "--restart"))) {
      if (i + 1 >= argc) {
        fprintf(stderr, "rheocap %s: %s needs a value\n", cmd, s);
        return 2;
      }
      if (!strcmp(s, "-o"))
        a->outdir = argv[++i];
      else if (!strcmp(s, "--restart"))
        a->restart = argv[++i];
      else
        a->sets[a->nsets++] = argv[++i];
    } else if (!strncmp(s, "--set=", 6)) {
      a->sets[a->nsets++] = s + 6;
    } else if (s[0] == '-') {
      fprintf(stderr, "rheocap %s: unknown option '%s' (see rheocap %s --help)\n", cmd, s, cmd);
      return 2;
    } else if (!a->scene_path) {
      a->scene_path = s;
    } else {
      fprintf(stderr, "rheocap %s: one scene file only ('%s' is extra)\n", cmd, s);
      return 2;
    }
  }
  rc_progress_set_quiet(a->quiet);
  size_t len = (size_t)snprintf(a->command_line, sizeof a->command_line, "rheocap");
  for (int i = 0; i < argc && len + 2 < sizeof a->command_line; i++)
    len += (size_t)snprintf(a->command_line + len, sizeof a->command_line - len, " %s", argv[i]);
  return -1;
}

rc_status scene_args_load(const scene_args_t *a, void (*help)(FILE *), rc_scene_t **out) {
  *out = NULL;
  rc_scene_t *scene = NULL;
  rc_status st = rc_scene_create(&scene);
  if (st == RC_OK) st = run_register_specs(scene);
  if (st == RC_OK && a->list_keys) {
    rc_scene_print_keys(scene, stdout);
    rc_scene_free(scene);
    return RC_OK;
  }
  if (st == RC_OK && !a->scene_path) {
    rc_scene_free(scene);
    help(stderr);
    return rc_error(RC_EINPUT, "no scene file given");
  }
  if (st == RC_OK) st = rc_scene_read_file(scene, a->scene_path);
  for (int i = 0; st == RC_OK && i < a->nsets; i++) st = rc_scene_set(scene, a->sets[i]);
  if (st == RC_OK) st = rc_scene_resolve(scene);
  if (st != RC_OK) {
    rc_scene_free(scene);
    return st;
  }
  *out = scene;
  return RC_OK;
}

void scene_args_free(scene_args_t *a) {
  free(a->sets);
  a->sets = NULL;
}
