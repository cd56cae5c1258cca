/* `rheocap run`: the scene drivers.  The scene decides which one runs:
 * a [squeeze] section means the fluid-free capsule compression, otherwise
 * the lattice Boltzmann driver (with or without cells). */
#ifndef CLI_RUN_H
#define CLI_RUN_H

#include "rc_scene.h"
#include "rc_stop.h"

typedef struct {
  const char *outdir; /* -o DIR, or [output] dir, or "out" */
  int quiet;          /* -q: no progress line */
  const char *command_line;
  const char *restart; /* --restart CHECKPOINT.h5 */
  rc_stop_t *stop;     /* the signal handlers' request, or NULL */
} run_opts_t;

/* Registers every key any scene may use. */
rc_status run_register_specs(rc_scene_t *s);
rc_status run_fluid(rc_scene_t *s, const run_opts_t *o);
rc_status run_squeeze(rc_scene_t *s, const run_opts_t *o);

#endif
