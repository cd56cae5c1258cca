/* The lattice Boltzmann scene driver behind `rheocap run`. */
#include "lbm_run.h"
#include "run.h"

rc_status run_fluid(rc_scene_t *s, const run_opts_t *o) {
  if (!rc_scene_has_section(s, "fluid"))
    return rc_error(RC_EINPUT,
                    "%s: nothing to run: the scene has neither [fluid] (lattice "
                    "Boltzmann) nor [squeeze] (capsule between plates)",
                    rc_scene_source(s));
  lbm_run_opts_t lo = {.outdir = o->outdir, .quiet = o->quiet,
                       .command_line = o->command_line, .restart = o->restart,
                       .stop = o->stop};
  return lbm_run_scene(s, &lo);
}
