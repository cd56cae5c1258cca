/* The scene driver of the fluid: builds the lattice a scene asks for, runs
 * it with progress and guards, averages the wall stress after the transient
 * and writes DIR/summary.json, DIR/run.h5 (+ DIR/run.xmf for snapshots) and
 * optional checkpoints. */
#ifndef LBM_RUN_H
#define LBM_RUN_H

#include "rc_scene.h"
#include "rc_stop.h"

typedef struct {
  const char *outdir;       /* NULL: [output] dir, else "out" */
  int quiet;                /* no progress line */
  const char *command_line; /* echoed into the outputs */
  const char *restart;      /* checkpoint to continue from, or NULL */
  rc_stop_t *stop;          /* polled at every sample: NULL, or a stop request
                               (then a checkpoint is written and the run
                               returns RC_ESTOPPED) */
} lbm_run_opts_t;

rc_status lbm_run_scene(const rc_scene_t *s, const lbm_run_opts_t *o);

#endif
