/* Every key a scene may use: the fluid's, the membrane's, and the driver's
 * own [run] and [output]. */
#include "lbm_cells.h"
#include "lbm_scene.h"
#include "mem_scene.h"
#include "run.h"

static const rc_key_spec run_specs[] = {
    {"run", "steps", RC_KEY_INT, NULL, 1, 1e12, 0, NULL, "steps",
     "number of time steps (alternative to strain)"},
    {"run", "strain", RC_KEY_REAL, NULL, 0, 1e9, RC_KEY_MIN_OPEN, NULL, "",
     "total strain shear_rate * steps (needs [walls])"},
    {"run", "transient_strain", RC_KEY_REAL, "0", 0, 1e9, 0, NULL, "",
     "strain discarded before averaging (needs shear; without it the second half of the run is averaged)"},
    {"output", "dir", RC_KEY_STRING, NULL, 0, 0, 0, NULL, "",
     "output directory (-o overrides)"},
    {"output", "every", RC_KEY_INT, "0", 0, 1e12, 0, NULL, "steps",
     "time-series sampling interval (0: about 200 samples per run)"},
    {"output", "fields", RC_KEY_CHOICE, "none", 0, 0, 0,
     "none|velocity|density|velocity,density", "",
     "lattice snapshots written to run.h5 (+ XDMF sidecar)"},
    {"output", "snapshot_every", RC_KEY_INT, "0", 0, 1e12, 0, NULL, "steps",
     "snapshot interval (0: only at the end)"},
    {"output", "cells", RC_KEY_CHOICE, "final", 0, 0, 0, "none|final|all", "",
     "cell meshes into run.h5 + cells.xmf: none, the final state, or at every snapshot"},
    {"output", "checkpoint_every", RC_KEY_INT, "0", 0, 1e12, 0, NULL, "steps",
     "checkpoint interval (0: none); written at samples: at the first [output] every step at or "
     "after each multiple"},
};

rc_status run_register_specs(rc_scene_t *s) {
  int n;
  const rc_key_spec *k = lbm_scene_specs(&n);
  RC_TRY(rc_scene_add_specs(s, k, n));
  RC_TRY(lbm_cells_add_specs(s));
  k = mem_scene_specs(&n);
  if (n > 0) RC_TRY(rc_scene_add_specs(s, k, n));
  return rc_scene_add_specs(s, run_specs,
                            (int)(sizeof run_specs / sizeof run_specs[0]));
}
