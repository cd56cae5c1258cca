/* Nothing overwritten by surprise: a command refuses an output directory
 * that holds the results of an earlier one unless told --overwrite. */
#ifndef CLI_OUT_GUARD_H
#define CLI_OUT_GUARD_H

#include "rc_scene.h"
#include "rc_status.h"

/* The output directory a command writes: -o DIR, else [output] dir, else
 * "out" (the rule lbm_run and pack apply). */
rc_status out_guard_dir(const rc_scene_t *s, const char *outdir, const char **dir);

/* RC_EINPUT, one line saying what DIR holds and what to do, if DIR holds
 * a finished run or pack (summary.json, run.h5, packing.h5) or the
 * checkpoint of an unfinished run, unless `overwrite`.  A restart whose
 * checkpoint is DIR/checkpoint.h5 continues the run in place and is let
 * through (`restart` may be NULL). */
rc_status out_guard_check(const char *dir, const char *restart, int overwrite, const char *cmd);

#endif
