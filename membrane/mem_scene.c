/* Placeholder: no membrane keys until the membrane module lands. */
#include "mem_scene.h"

const rc_key_spec *mem_scene_specs(int *n) {
  *n = 0;
  return NULL;
}
