/* Scene keys of the fluid: [box], [fluid], [walls]. */
#ifndef LBM_SCENE_H
#define LBM_SCENE_H

#include "rc_scene.h"

const rc_key_spec *lbm_scene_specs(int *n);

#endif
