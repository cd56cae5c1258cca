/* The command line shared by the commands that take a scene (run, pack):
 *   SCENE.ini [-o DIR] [--set section.key=value]... [-q] [--keys] [--overwrite]
 * plus --restart FILE where the command allows it. */
#ifndef CLI_SCENE_ARGS_H
#define CLI_SCENE_ARGS_H

#include "rc_scene.h"

typedef struct {
  const char *scene_path, *outdir, *restart;
  int quiet, list_keys, overwrite;
  int argc;
  char **argv; /* as given (argv[0] the command), to say how to restart */
  const char **sets;
  int nsets;
  char command_line[4096]; /* echoed into the outputs */
} scene_args_t;

/* Parses argv (argv[0] is the command name).  Returns -1 to go on, or the
 * exit status to return at once (0 after --help, 2 for a bad option);
 * help(fp) prints the command's usage. */
int scene_args_parse(int argc, char **argv, int allow_restart, void (*help)(FILE *),
                     scene_args_t *a);
/* The resolved scene (every key registered, file read, --set applied), or
 * *out = NULL after --keys has been printed. */
rc_status scene_args_load(const scene_args_t *a, void (*help)(FILE *), rc_scene_t **out);
void scene_args_free(scene_args_t *a);

#endif
