/* Scene keys of the fluid: [box], [fluid], [walls]. */
#ifndef LBM_SCENE_H
#define LBM_SCENE_H

#include "rc_scene.h"

#include "lbm.h"

const rc_key_spec *lbm_scene_specs(int *n);

/* Lattice parameters from a resolved scene with a [fluid] section; checks
 * keys that contradict each other.  `shear_rate` gets 2u/nz (0 without
 * walls). */
rc_status lbm_params_from_scene(const rc_scene_t *s, lbm_params_t *p,
                                double *shear_rate);

#endif
