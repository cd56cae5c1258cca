/* Scene keys of the membrane module ([capsule], [membrane], [squeeze], ...). */
#ifndef MEM_SCENE_H
#define MEM_SCENE_H

#include "rc_scene.h"

const rc_key_spec *mem_scene_specs(int *n);

#endif
