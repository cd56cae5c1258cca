/* Placeholder: the lattice Boltzmann driver lands with the fluid issue. */
#include "run.h"

rc_status run_fluid(rc_scene_t *s, const run_opts_t *o) {
  (void)s;
  (void)o;
  return rc_error(RC_EINPUT, "fluid scenes are not available in this build yet");
}
