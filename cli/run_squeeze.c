/* Placeholder until the membrane module provides the squeeze driver. */
#include "run.h"

rc_status run_squeeze(rc_scene_t *s, const run_opts_t *o) {
  (void)s;
  (void)o;
  return rc_error(RC_EINPUT, "squeeze scenes are not available in this build yet");
}
