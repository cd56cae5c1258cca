/* Scene keys of the membrane module and their translation into the
 * module's parameter structs:
 *   [capsule]   shape, radius, subdivision, axis_a/b/c, mesh_file
 *   [membrane]  law, kappa_s, kappa_alpha, kappa_b, kappa_a, kappa_v,
 *               bending_reference
 *   [squeeze]   delta_min, delta_max, points, spacing, wall_stiffness,
 *               gtol, max_iter, minimizer, fit_max */
#ifndef MEM_SCENE_H
#define MEM_SCENE_H

#include "mem_mesh.h"
#include "mem_forces.h"
#include "mem_squeeze.h"
#include "rc_scene.h"

const rc_key_spec *mem_scene_specs(int *n);

/* The capsule mesh of [capsule] (+ [membrane] bending_reference). */
rc_status mem_scene_mesh(const rc_scene_t *s, int cell_id, mem_mesh_t **out);
rc_status mem_scene_moduli(const rc_scene_t *s, mem_moduli_t *k);
rc_status mem_scene_squeeze(const rc_scene_t *s, mem_squeeze_params_t *p);

#endif
